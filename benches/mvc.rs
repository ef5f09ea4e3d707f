//! Mean value coordinates at the paper's scale: 76,561 muscle points bound to a closed
//! cage of 508 vertices / 1,012 triangles. Prints bind, deform and streaming map times,
//! time per point, stored weight memory, and the f64-storage alternative.
//!
//! Run: `cargo bench --bench mvc` (uses all rayon threads; set RAYON_NUM_THREADS to vary);
//! `cargo bench --bench mvc -- --bind-only` runs just one single-threaded bind, for profilers.
//! Points: the 61,864 vertices of `data/makehuman/template_muscles.obj` plus 14,697
//! deterministic jittered copies of them. Cage: an ellipsoid of 23 rings x 22 segments
//! around the muscles' bounding box (a stand-in until real cages exist).

use cagecast::mvc::{map_points, Binding, MvcCage, MvcScratch};
use cagecast::progress::Progress;
use glam::DVec3;
use rayon::prelude::*;
use std::time::Instant;

const EXTRA_POINTS: usize = 14_697;

fn main() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/makehuman/template_muscles.obj");
    let muscles = cagecast::io::obj::read_obj(&path).expect("muscle pack");
    let points = bench_points(&muscles.positions);
    let (low, high) = bounding_box(&points);
    let (cage_positions, cage_triangles) =
        ellipsoid_cage((low + high) * 0.5, (high - low) * 0.5 * 1.8, 23, 22);
    let diagonal = (high - low).length();
    let threads = rayon::current_num_threads();
    println!(
        "points {}  cage {} vertices / {} triangles  threads {threads}",
        points.len(),
        cage_positions.len(),
        cage_triangles.len(),
    );
    println!("(wall times depend on other load on the machine; CPU times are of one thread on a 1-thread pool)");
    if std::env::args().any(|a| a == "--bind-only") {
        // For profilers: one single-threaded bind of all points, nothing else.
        let seconds = single_thread_cpu_seconds(|| {
            Binding::new(&cage_positions, &cage_triangles, &points, Progress::none())
                .expect("bind");
        });
        println!(
            "bind only: CPU {:.2} us per point",
            seconds * 1e6 / points.len() as f64
        );
        return;
    }

    let start = Instant::now();
    let binding =
        Binding::new(&cage_positions, &cage_triangles, &points, Progress::none()).expect("bind");
    let bind_seconds = start.elapsed().as_secs_f64();
    let sample = &points[..8192];
    let bind_cpu = single_thread_cpu_seconds(|| {
        Binding::new(&cage_positions, &cage_triangles, sample, Progress::none()).expect("bind");
    });
    println!(
        "bind: {bind_seconds:.3} s wall, {:.2} us per point wall; CPU {:.2} us per point per thread (goal: 76,561 points <= 1 s on 2 cores = 26 us)",
        bind_seconds * 1e6 / points.len() as f64,
        bind_cpu * 1e6 / sample.len() as f64,
    );
    println!(
        "stored weights: {:.1} MB (f32)",
        binding.weight_bytes() as f64 / 1e6
    );

    let mut out = vec![DVec3::ZERO; points.len()];
    let deform_ms = best_of(10, || {
        binding.deform(&cage_positions, &mut out).expect("deform")
    });
    let reproduction = out
        .iter()
        .zip(&points)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f64::max);
    let deform_cpu_ms =
        single_thread_cpu_seconds(|| binding.deform(&cage_positions, &mut out).expect("deform"))
            * 1e3;
    println!(
        "deform: {deform_ms:.2} ms wall (best of 10), CPU {deform_cpu_ms:.2} ms on one thread; max |deform(template) - p| = {:.1e} of the diagonal",
        reproduction / diagonal
    );

    let target: Vec<DVec3> = cage_positions
        .iter()
        .map(|p| *p * DVec3::new(1.1, 0.95, 1.05))
        .collect();
    let start = Instant::now();
    let mapped = map_points(
        &cage_positions,
        &cage_triangles,
        &target,
        &points,
        Progress::none(),
    )
    .expect("map");
    let map_seconds = start.elapsed().as_secs_f64();
    binding.deform(&target, &mut out).expect("deform");
    println!(
        "streaming map: {map_seconds:.3} s wall  bit-identical to bind+deform: {}",
        mapped == out
    );

    let cage = MvcCage::new(&cage_positions, &cage_triangles).expect("cage");
    f64_storage_figures(&binding, &cage, &points, diagonal);
}

/// Least CPU seconds of three runs of `f` on a one-thread rayon pool, from the worker's
/// scheduler statistics (so waiting for other load on the machine does not count).
fn single_thread_cpu_seconds(mut f: impl FnMut() + Send) -> f64 {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .expect("pool");
    pool.install(|| {
        (0..3)
            .map(|_| {
                let before = thread_cpu_nanoseconds();
                f();
                (thread_cpu_nanoseconds() - before) as f64 * 1e-9
            })
            .fold(f64::INFINITY, f64::min)
    })
}

fn thread_cpu_nanoseconds() -> u64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next().and_then(|n| n.parse().ok()))
        .unwrap_or(0)
}

/// The f64 alternative: memory and deform time of f64 rows (the stored weights widened;
/// the time does not depend on the values), and the reproduction error of exact f64 rows
/// on a sample of the points.
fn f64_storage_figures(binding: &Binding, cage: &MvcCage, points: &[DVec3], diagonal: f64) {
    let n = binding.cage_vertex_count();
    let weights: Vec<f64> = (0..binding.point_count())
        .flat_map(|i| binding.weights(i).unwrap().iter().map(|w| *w as f64))
        .collect();
    let positions = cage.positions();
    let (xs, ys, zs): (Vec<f64>, Vec<f64>, Vec<f64>) = (
        positions.iter().map(|p| p.x).collect(),
        positions.iter().map(|p| p.y).collect(),
        positions.iter().map(|p| p.z).collect(),
    );
    let product = |rows: &[f64], out: &mut [DVec3]| {
        out.par_chunks_mut(64)
            .zip(rows.par_chunks(64 * n))
            .for_each(|(o, rows)| {
                for (p, row) in o.iter_mut().zip(rows.chunks_exact(n)) {
                    let mut s = [[0.0f64; 8]; 3];
                    for (start, w) in (0..n / 8 * 8).step_by(8).zip(row.chunks_exact(8)) {
                        for l in 0..8 {
                            s[0][l] += w[l] * xs[start + l];
                            s[1][l] += w[l] * ys[start + l];
                            s[2][l] += w[l] * zs[start + l];
                        }
                    }
                    let mut tail = DVec3::ZERO;
                    for k in n / 8 * 8..n {
                        tail += DVec3::new(xs[k], ys[k], zs[k]) * row[k];
                    }
                    let t = |a: [f64; 8]| a.iter().sum::<f64>();
                    *p = DVec3::new(t(s[0]), t(s[1]), t(s[2])) + tail;
                }
            })
    };
    let mut out = vec![DVec3::ZERO; points.len()];
    let deform_ms = best_of(10, || product(&weights, &mut out));
    let deform_cpu_ms = single_thread_cpu_seconds(|| product(&weights, &mut out)) * 1e3;
    let sample = &points[..4096];
    let mut exact = vec![0.0f64; sample.len() * n];
    cage.weights_for_points(sample, &mut MvcScratch::new(cage), &mut exact)
        .expect("weights");
    let mut sample_out = vec![DVec3::ZERO; sample.len()];
    product(&exact, &mut sample_out);
    let error = sample_out
        .iter()
        .zip(sample)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f64::max);
    println!(
        "f64 storage alternative: {:.1} MB, deform {deform_ms:.2} ms wall, CPU {deform_cpu_ms:.2} ms on one thread, max reproduction error {:.1e} of the diagonal ({} points)",
        weights.len() as f64 * 8.0 / 1e6,
        error / diagonal,
        sample.len()
    );
}

fn best_of(runs: usize, mut f: impl FnMut()) -> f64 {
    f();
    (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64() * 1e3
        })
        .fold(f64::INFINITY, f64::min)
}

/// The muscle vertices plus deterministic jittered copies of every fourth one.
fn bench_points(muscle_vertices: &[DVec3]) -> Vec<DVec3> {
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    let mut points = muscle_vertices.to_vec();
    for i in 0..EXTRA_POINTS {
        let source = muscle_vertices[(i * 4) % muscle_vertices.len()];
        points.push(source + DVec3::new(next(), next(), next()) * 0.04);
    }
    points
}

fn bounding_box(points: &[DVec3]) -> (DVec3, DVec3) {
    points
        .iter()
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(l, h), p| {
            (l.min(*p), h.max(*p))
        })
}

/// A closed ellipsoid: `rings` latitude rings of `segments` vertices plus two poles,
/// `2 * segments * rings` outward triangles.
fn ellipsoid_cage(
    centre: DVec3,
    radii: DVec3,
    rings: usize,
    segments: usize,
) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut positions = vec![centre + DVec3::new(0.0, radii.y, 0.0)];
    for ring in 0..rings {
        let polar = std::f64::consts::PI * (ring + 1) as f64 / (rings + 1) as f64;
        for segment in 0..segments {
            let azimuth = std::f64::consts::TAU * segment as f64 / segments as f64;
            let unit = DVec3::new(
                polar.sin() * azimuth.cos(),
                polar.cos(),
                -polar.sin() * azimuth.sin(),
            );
            positions.push(centre + unit * radii);
        }
    }
    positions.push(centre - DVec3::new(0.0, radii.y, 0.0));
    let south = positions.len() as u32 - 1;
    let at = |ring: usize, segment: usize| (1 + ring * segments + segment % segments) as u32;
    let mut triangles = Vec::new();
    for s in 0..segments {
        triangles.push([0, at(0, s), at(0, s + 1)]);
        for r in 0..rings - 1 {
            triangles.push([at(r, s), at(r + 1, s), at(r + 1, s + 1)]);
            triangles.push([at(r, s), at(r + 1, s + 1), at(r, s + 1)]);
        }
        triangles.push([at(rings - 1, s), south, at(rings - 1, s + 1)]);
    }
    (positions, triangles)
}
