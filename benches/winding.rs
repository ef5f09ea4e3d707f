//! Inside/outside of the template muscle pack's vertices against the template skin (26,756
//! triangles): the hierarchical winding number (`Solid`, Barill et al.'s far-field
//! expansion) beside the exact sum over every triangle, with the largest difference and the
//! disagreements between the two. Run with `cargo bench --bench winding`.

#[path = "../tests/common/sample_data.rs"]
mod sample_data;

use cagecast::io::obj::read_obj;
use cagecast::raycast::Solid;
use glam::DVec3;
use rayon::prelude::*;
use std::time::Instant;

/// Solid angle of a triangle seen from `p`, over 4π (Van Oosterom and Strackee 1983).
fn triangle_winding(p: DVec3, [a, b, c]: [DVec3; 3]) -> f64 {
    let (a, b, c) = (a - p, b - p, c - p);
    let (la, lb, lc) = (a.length(), b.length(), c.length());
    let numerator = a.dot(b.cross(c));
    let denominator = la * lb * lc + a.dot(b) * lc + a.dot(c) * lb + b.dot(c) * la;
    numerator.atan2(denominator) / (2.0 * std::f64::consts::PI)
}

fn main() {
    let skin = sample_data::skin("template").expect("template skin");
    let muscles =
        read_obj(&sample_data::folder().join("template_muscles.obj")).expect("template muscles");
    let points = muscles.positions;
    let started = Instant::now();
    let solid = Solid::new(skin.positions(), skin.triangles()).expect("template skin");
    let build = started.elapsed().as_secs_f64();
    println!(
        "{} points against {} triangles, {} threads (build {:.1} ms)",
        points.len(),
        skin.triangles().len(),
        rayon::current_num_threads(),
        1e3 * build
    );
    let started = Instant::now();
    let fast: Vec<f64> = points
        .par_iter()
        .map(|&p| solid.winding_number(p))
        .collect();
    let fast_seconds = started.elapsed().as_secs_f64();
    let corners: Vec<[DVec3; 3]> = skin
        .triangles()
        .iter()
        .map(|t| t.map(|v| skin.positions()[v as usize]))
        .collect();
    let started = Instant::now();
    let exact: Vec<f64> = points
        .par_iter()
        .map(|&p| corners.iter().map(|&t| triangle_winding(p, t)).sum())
        .collect();
    let exact_seconds = started.elapsed().as_secs_f64();
    let worst = fast
        .iter()
        .zip(&exact)
        .map(|(f, e)| (f - e).abs())
        .fold(0.0, f64::max);
    let disagree = fast
        .iter()
        .zip(&exact)
        .filter(|(f, e)| (f.abs() >= 0.5) != (e.abs() >= 0.5))
        .count();
    let inside = fast.iter().filter(|f| f.abs() >= 0.5).count();
    println!(
        "hierarchical: {:8.1} ms ({:.2} us per point per core), {:.2}% inside",
        1e3 * fast_seconds,
        1e6 * fast_seconds * rayon::current_num_threads() as f64 / points.len() as f64,
        100.0 * inside as f64 / points.len() as f64
    );
    println!(
        "exact sum:    {:8.1} ms ({:.0}x), largest difference {worst:.2e}, {disagree} points classified differently",
        1e3 * exact_seconds,
        exact_seconds / fast_seconds
    );
}
