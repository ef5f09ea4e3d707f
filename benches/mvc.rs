//! Mean value coordinates at the paper's scale: 76,561 muscle points bound to a closed
//! cage of 508 vertices / 1,012 triangles. Prints bind, deform and streaming map times,
//! time per point, stored weight memory, and the f32-storage alternative.
//!
//! Run: `cargo bench --bench mvc` (uses all rayon threads; set RAYON_NUM_THREADS to vary).
//! Points: the 61,864 vertices of `data/makehuman/template_muscles.obj` plus 14,697
//! deterministic jittered copies of them. Cage: an ellipsoid of 23 rings x 22 segments
//! around the muscles' bounding box (a stand-in until real cages exist).

use cagecast::mvc::{map_points, Binding};
use cagecast::progress::Progress;
use glam::DVec3;
use rayon::prelude::*;
use std::time::Instant;

const EXTRA_POINTS: usize = 14_697;

fn main() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/makehuman/template_muscles.obj");
    let muscles = cagecast::io::obj::read_obj(&path).expect("muscle pack");
    let points = bench_points(&muscles.positions);
    let (low, high) = bounding_box(&points);
    let (cage_positions, cage_triangles) = ellipsoid_cage((low + high) * 0.5, (high - low) * 0.5 * 1.8, 23, 22);
    let diagonal = (high - low).length();
    println!(
        "points {}  cage {} vertices / {} triangles  threads {}",
        points.len(),
        cage_positions.len(),
        cage_triangles.len(),
        rayon::current_num_threads()
    );

    let start = Instant::now();
    let binding = Binding::new(&cage_positions, &cage_triangles, &points, Progress::none()).expect("bind");
    let bind_seconds = start.elapsed().as_secs_f64();
    println!(
        "bind: {:.3} s wall, {:.2} us per point wall, {:.2} us per point per thread",
        bind_seconds,
        bind_seconds * 1e6 / points.len() as f64,
        bind_seconds * 1e6 * rayon::current_num_threads() as f64 / points.len() as f64
    );
    println!("stored weights: {:.1} MB (f64)", binding.weight_bytes() as f64 / 1e6);

    let mut out = vec![DVec3::ZERO; points.len()];
    let deform_ms = best_of(10, || binding.deform(&cage_positions, &mut out).expect("deform"));
    let reproduction = out.iter().zip(&points).map(|(a, b)| (*a - *b).length()).fold(0.0, f64::max);
    println!("deform: {deform_ms:.2} ms (best of 10)  max |deform(template) - p| = {:.1e} of the diagonal", reproduction / diagonal);

    let target: Vec<DVec3> = cage_positions.iter().map(|p| *p * DVec3::new(1.1, 0.95, 1.05)).collect();
    let start = Instant::now();
    let mapped = map_points(&cage_positions, &cage_triangles, &target, &points, Progress::none()).expect("map");
    let map_seconds = start.elapsed().as_secs_f64();
    binding.deform(&target, &mut out).expect("deform");
    println!("streaming map: {map_seconds:.3} s  bit-identical to bind+deform: {}", mapped == out);

    f32_storage_figures(&binding, &cage_positions, &points, diagonal);
}

/// The f32 alternative: memory, deform time and the reproduction error it would cost.
fn f32_storage_figures(binding: &Binding, cage_positions: &[DVec3], points: &[DVec3], diagonal: f64) {
    let n = binding.cage_vertex_count();
    let weights: Vec<f32> =
        (0..binding.point_count()).flat_map(|i| binding.weights(i).unwrap().iter().map(|w| *w as f32)).collect();
    let (xs, ys, zs): (Vec<f64>, Vec<f64>, Vec<f64>) =
        (cage_positions.iter().map(|p| p.x).collect(), cage_positions.iter().map(|p| p.y).collect(), cage_positions.iter().map(|p| p.z).collect());
    let mut out = vec![DVec3::ZERO; points.len()];
    let deform_ms = best_of(10, || {
        out.par_chunks_mut(64).zip(weights.par_chunks(64 * n)).for_each(|(o, rows)| {
            for (p, row) in o.iter_mut().zip(rows.chunks_exact(n)) {
                let mut s = [[0.0f64; 4]; 3];
                for (k, w) in row.iter().enumerate() {
                    let w = *w as f64;
                    s[0][k % 4] += w * xs[k];
                    s[1][k % 4] += w * ys[k];
                    s[2][k % 4] += w * zs[k];
                }
                let t = |a: [f64; 4]| (a[0] + a[1]) + (a[2] + a[3]);
                *p = DVec3::new(t(s[0]), t(s[1]), t(s[2]));
            }
        })
    });
    let error = out.iter().zip(points).map(|(a, b)| (*a - *b).length()).fold(0.0, f64::max);
    println!(
        "f32 storage alternative: {:.1} MB, deform {deform_ms:.2} ms, max reproduction error {:.1e} of the diagonal",
        weights.len() as f64 * 4.0 / 1e6,
        error / diagonal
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
    points.iter().fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(l, h), p| (l.min(*p), h.max(*p)))
}

/// A closed ellipsoid: `rings` latitude rings of `segments` vertices plus two poles,
/// `2 * segments * rings` outward triangles.
fn ellipsoid_cage(centre: DVec3, radii: DVec3, rings: usize, segments: usize) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut positions = vec![centre + DVec3::new(0.0, radii.y, 0.0)];
    for ring in 0..rings {
        let polar = std::f64::consts::PI * (ring + 1) as f64 / (rings + 1) as f64;
        for segment in 0..segments {
            let azimuth = std::f64::consts::TAU * segment as f64 / segments as f64;
            let unit = DVec3::new(polar.sin() * azimuth.cos(), polar.cos(), -polar.sin() * azimuth.sin());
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
