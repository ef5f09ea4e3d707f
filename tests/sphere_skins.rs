//! Acceptance of the spherical parameterization on the five MakeHuman sample skins.
//! Heavy: ignored in debug builds, run with `cargo test --release --test sphere_skins -- --nocapture`.

#[path = "common/sample_data.rs"]
mod sample_data;

use cagecast::progress::Progress;
use cagecast::sphere::{orientation, spherical_triangle_area, SphereMap};
use glam::DVec3;
use std::f64::consts::PI;

/// Positions and triangles of a sample skin, triangulated as the library does.
fn skin(name: &str) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mesh = sample_data::skin(name).unwrap();
    (mesh.positions().to_vec(), mesh.triangles().to_vec())
}

fn check_map(name: &str, map: &SphereMap, triangles: &[[u32; 3]]) {
    // Independent check of every spherical triangle: exact orientation and positive area.
    let mut inverted = 0;
    let mut total = 0.0;
    for corners in triangles {
        let [a, b, c] = corners.map(|v| map.vertex(v as usize));
        let area = spherical_triangle_area(a, b, c);
        total += area;
        if !(orientation(a, b, c) > 0.0 && area > 0.0) {
            inverted += 1;
        }
    }
    assert_eq!(inverted, 0, "{name}: inverted spherical triangles");
    assert_eq!(map.inverted_triangles(), 0);
    assert!(
        (total / (4.0 * PI) - 1.0).abs() < 1e-9,
        "{name}: total area {total}"
    );
    assert!((map.total_area() / (4.0 * PI) - 1.0).abs() < 1e-9);
    let smallest = map.smallest_relative_area();
    println!("{name}: smallest relative spherical triangle area {smallest:.3e}");
    assert!(
        smallest > 1e-6,
        "{name}: smallest relative area {smallest:e}"
    );
}

fn check_round_trip(name: &str, map: &SphereMap, face_count: usize) {
    let weights = [
        [0.2, 0.3, 0.5],
        [0.6, 0.25, 0.15],
        [1.0 / 3.0; 3],
        [0.98, 0.01, 0.01],
    ];
    for face in (0..face_count as u32).step_by(13) {
        for (k, w) in weights.iter().enumerate() {
            let w = if face % 2 == 0 {
                *w
            } else {
                [w[(k + 1) % 3], w[(k + 2) % 3], w[k % 3]]
            };
            let point = map.map(face, w);
            let (found, back) = map
                .locate(point)
                .unwrap_or_else(|| panic!("{name}: face {face} point not located"));
            if found == face {
                assert!(
                    (0..3).all(|i| (back[i] - w[i]).abs() < 1e-9),
                    "{name}: face {face}: {back:?} vs {w:?}"
                );
            } else {
                assert!(
                    (map.map(found, back) - point).length() < 1e-9,
                    "{name}: face {face} located in {found}"
                );
            }
        }
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with cargo test --release")]
fn sample_skins_map_bijectively_onto_the_sphere() {
    for name in sample_data::CHARACTERS {
        let (positions, triangles) = skin(name);
        let map = SphereMap::new(&positions, &triangles, Progress::none()).unwrap();
        check_map(name, &map, &triangles);
        check_round_trip(name, &map, triangles.len());
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with cargo test --release")]
fn map_does_not_depend_on_the_thread_count() {
    let (positions, triangles) = skin("template");
    let build = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| SphereMap::new(&positions, &triangles, Progress::none()).unwrap())
    };
    let (one, two) = (build(1), build(2));
    let bits = |map: &SphereMap| {
        map.vertices()
            .iter()
            .flat_map(|v| v.to_array().map(f64::to_bits))
            .collect::<Vec<u64>>()
    };
    assert_eq!(bits(&one), bits(&two));
}
