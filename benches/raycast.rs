//! Ray casting figures on the template skin (26,756 triangles): BVH build time, rays per
//! second from the pelvis joint in random directions, closest-point and inside queries per
//! second. Run with `cargo bench --bench raycast`.

#[path = "../tests/common/sample_data.rs"]
mod sample_data;

use cagecast::io::skeleton_json::read_skeleton_json;
use cagecast::raycast::TriangleBvh;
use glam::DVec3;
use std::hint::black_box;
use std::time::{Duration, Instant};

fn main() {
    let (positions, triangles) = sample_skin("template");
    let skeleton = read_skeleton_json(&sample_data::folder().join("template.skeleton.json"))
        .expect("template skeleton");
    let pelvis = skeleton
        .names
        .iter()
        .position(|n| n == "pelvis")
        .map(|i| skeleton.positions[i])
        .expect("pelvis joint");
    println!("template skin: {} triangles", triangles.len());

    let build = median_of(15, || {
        black_box(TriangleBvh::new(&positions, &triangles).expect("valid skin"));
    });
    println!("BVH build:            {:8.3} ms (median of 15)", ms(build));
    let bvh = TriangleBvh::new(&positions, &triangles).expect("valid skin");

    let mut random = SplitMix(42);
    let directions: Vec<DVec3> = (0..3000).map(|_| random.unit_vector()).collect();
    let rays = median_of(15, || {
        for &dir in &directions {
            black_box(
                bvh.first_hit(pelvis, dir, f64::INFINITY)
                    .expect("ray from the pelvis hits"),
            );
        }
    });
    println!(
        "3,000 first hits:     {:8.3} ms  ({:.2} M rays/s, one thread)",
        ms(rays),
        3000.0 / rays.as_secs_f64() / 1e6
    );
    println!("build + 3,000 rays:   {:8.3} ms", ms(build + rays));

    let all = median_of(5, || {
        for &dir in &directions {
            black_box(bvh.all_hits(pelvis, dir));
        }
    });
    println!("3,000 all-hits rays:  {:8.3} ms", ms(all));

    let (low, high) = positions
        .iter()
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(l, h), &p| {
            (l.min(p), h.max(p))
        });
    let points: Vec<DVec3> = (0..10_000)
        .map(|_| random.point_in_box(low, high))
        .collect();
    let closest = median_of(5, || {
        for &p in &points {
            black_box(bvh.closest_point(p));
        }
    });
    println!(
        "closest point:        {:8.3} M queries/s (random points in the bounding box)",
        1e4 / closest.as_secs_f64() / 1e6
    );
    let on_surface: Vec<DVec3> = positions
        .iter()
        .step_by(2)
        .map(|&p| p + DVec3::splat(1e-3))
        .collect();
    let near = median_of(5, || {
        for &p in &on_surface {
            black_box(bvh.closest_point(p));
        }
    });
    println!(
        "closest point:        {:8.3} M queries/s (points 1.7e-3 from the skin)",
        on_surface.len() as f64 / near.as_secs_f64() / 1e6
    );
    let inside = median_of(5, || {
        for &p in &points {
            black_box(bvh.contains(p));
        }
    });
    println!(
        "contains:             {:8.3} M queries/s (random points in the bounding box)",
        1e4 / inside.as_secs_f64() / 1e6
    );
}

fn sample_skin(name: &str) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mesh = sample_data::skin(name).expect("sample skin");
    (mesh.positions().to_vec(), mesh.triangles().to_vec())
}

fn median_of(runs: usize, mut work: impl FnMut()) -> Duration {
    let mut times: Vec<Duration> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            work();
            start.elapsed()
        })
        .collect();
    times.sort();
    times[runs / 2]
}

fn ms(duration: Duration) -> f64 {
    duration.as_secs_f64() * 1e3
}

struct SplitMix(u64);

impl SplitMix {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    fn point_in_box(&mut self, low: DVec3, high: DVec3) -> DVec3 {
        low + (high - low) * DVec3::new(self.next(), self.next(), self.next())
    }

    fn unit_vector(&mut self) -> DVec3 {
        loop {
            let v = self.point_in_box(-DVec3::ONE, DVec3::ONE);
            if (1e-6..=1.0).contains(&v.length_squared()) {
                return v.normalize();
            }
        }
    }
}
