//! Spherical parameterization of the five sample skins: time per skin (wall clock and, on
//! Linux, the CPU time of this thread, which a loaded machine does not inflate), smallest
//! relative spherical triangle area, inverted triangles, area error, and point location speed.
//! Run with `cargo bench --bench sphere`.

#[path = "../tests/common/sample_data.rs"]
mod sample_data;

use cagecast::progress::Progress;
use cagecast::sphere::SphereMap;
use glam::DVec3;
use std::f64::consts::PI;
use std::time::Instant;

const LOCATE_QUERIES: usize = 100_000;

fn skin(name: &str) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mesh = sample_data::skin(name).unwrap_or_else(|e| panic!("{e}"));
    (mesh.positions().to_vec(), mesh.triangles().to_vec())
}

/// CPU time this thread has run, from `/proc/thread-self/schedstat` (Linux), in seconds.
fn thread_cpu_seconds() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let nanoseconds: f64 = text.split_whitespace().next()?.parse().ok()?;
    Some(nanoseconds * 1e-9)
}

/// Deterministic points spread over the sphere (a Fibonacci lattice).
fn query_points(count: usize) -> Vec<DVec3> {
    let golden = PI * (3.0 - 5f64.sqrt());
    (0..count)
        .map(|i| {
            let y = 1.0 - 2.0 * (i as f64 + 0.5) / count as f64;
            let radius = (1.0 - y * y).sqrt();
            let angle = golden * i as f64;
            DVec3::new(radius * angle.cos(), y, radius * angle.sin())
        })
        .collect()
}

fn main() {
    println!(
        "{:<12} {:>8} {:>8} {:>11} {:>15} {:>9} {:>11} {:>10} {:>10}",
        "skin",
        "wall s",
        "cpu s",
        "min rel A",
        "A/share range",
        "inverted",
        "area error",
        "locate µs",
        "locate cpu"
    );
    let queries = query_points(LOCATE_QUERIES);
    for name in sample_data::CHARACTERS {
        let (positions, triangles) = skin(name);
        let (start, cpu_start) = (Instant::now(), thread_cpu_seconds());
        let map = SphereMap::new(&positions, &triangles, Progress::none())
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let (seconds, cpu) = (start.elapsed().as_secs_f64(), cpu_since(cpu_start));
        let (start, cpu_start) = (Instant::now(), thread_cpu_seconds());
        let found = queries.iter().filter(|&&q| map.locate(q).is_some()).count();
        let per_query = 1e6 / queries.len() as f64;
        let locate_micros = start.elapsed().as_secs_f64() * per_query;
        let locate_cpu = cpu_since(cpu_start) * per_query;
        assert_eq!(found, queries.len());
        let area_error = map.total_area() / (4.0 * PI) - 1.0;
        let (low, high) = area_share_range(&map, &positions, &triangles);
        println!(
            "{name:<12} {seconds:>8.3} {cpu:>8.3} {:>11.3e} {low:>7.3}..{high:<6.1} {:>9} {area_error:>11.1e} {locate_micros:>10.2} {locate_cpu:>10.2}",
            map.smallest_relative_area(),
            map.inverted_triangles()
        );
    }
}

/// Smallest and largest ratio of a face's spherical area to its share of 4π by skin area.
fn area_share_range(map: &SphereMap, positions: &[DVec3], triangles: &[[u32; 3]]) -> (f64, f64) {
    let skin: Vec<f64> = triangles
        .iter()
        .map(|f| {
            let [a, b, c] = f.map(|v| positions[v as usize]);
            0.5 * (b - a).cross(c - a).length()
        })
        .collect();
    let total: f64 = skin.iter().sum();
    let ratios = map
        .triangle_areas()
        .iter()
        .zip(&skin)
        .map(|(sphere, skin)| sphere / (4.0 * PI * skin / total));
    ratios.fold((f64::INFINITY, 0.0), |(low, high), r| {
        (low.min(r), high.max(r))
    })
}

/// Thread CPU seconds since `start` (NaN where the platform does not tell).
fn cpu_since(start: Option<f64>) -> f64 {
    match (start, thread_cpu_seconds()) {
        (Some(start), Some(now)) => now - start,
        _ => f64::NAN,
    }
}
