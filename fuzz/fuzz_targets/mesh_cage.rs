//! Mesh validation and a cage build on small fuzzed meshes and rigs: an octahedron-like
//! skin whose vertices the input moves, and a rig of up to 12 joints with fuzzed parents,
//! positions and end joints. Never a panic; a built cage has finite vertices and
//! triangles in range.
#![no_main]
use cagecast::cage::{build_cage_for_rig, CageOptions};
use cagecast::mesh::Mesh;
use cagecast::progress::Progress;
use cagecast::skeleton::Skeleton;
use glam::DVec3;
use libfuzzer_sys::fuzz_target;

/// Reads small signed values from the input, zero once it runs out.
struct Bytes<'a>(&'a [u8]);

impl Bytes<'_> {
    fn byte(&mut self) -> u8 {
        let (first, rest) = self.0.split_first().unwrap_or((&0, &[]));
        self.0 = rest;
        *first
    }
    fn signed(&mut self) -> f64 {
        (self.byte() as i8) as f64 / 32.0
    }
}

/// A sphere-like skin: a UV sphere of 6 x 8 quads whose vertices the input perturbs.
fn skin(bytes: &mut Bytes) -> (Vec<DVec3>, Vec<u32>, Vec<u32>) {
    let (rings, segments) = (6u32, 8u32);
    let mut positions = vec![DVec3::new(0.0, 4.0, 0.0)];
    for r in 1..rings {
        let polar = std::f64::consts::PI * r as f64 / rings as f64;
        for s in 0..segments {
            let azimuth = std::f64::consts::TAU * s as f64 / segments as f64;
            let p = DVec3::new(
                2.0 * polar.sin() * azimuth.cos(),
                4.0 * polar.cos(),
                2.0 * polar.sin() * azimuth.sin(),
            );
            positions.push(p + DVec3::new(bytes.signed(), bytes.signed(), bytes.signed()) * 0.2);
        }
    }
    positions.push(DVec3::new(0.0, -4.0, 0.0));
    let ring = |r: u32, s: u32| 1 + (r - 1) * segments + s % segments;
    let (mut counts, mut indices) = (Vec::new(), Vec::new());
    for s in 0..segments {
        counts.push(3);
        indices.extend([0, ring(1, s + 1), ring(1, s)]);
        for r in 1..rings - 1 {
            counts.push(4);
            indices.extend([
                ring(r, s),
                ring(r, s + 1),
                ring(r + 1, s + 1),
                ring(r + 1, s),
            ]);
        }
        counts.push(3);
        let last = positions.len() as u32 - 1;
        indices.extend([ring(rings - 1, s), ring(rings - 1, s + 1), last]);
    }
    (positions, counts, indices)
}

fuzz_target!(|data: &[u8]| {
    let mut bytes = Bytes(data);
    let (positions, counts, indices) = skin(&mut bytes);
    let Ok(skin) = Mesh::from_polygons(&positions, &counts, &indices) else {
        return;
    };
    let joints = 2 + (bytes.byte() % 11) as usize;
    let joint_positions: Vec<DVec3> = (0..joints)
        .map(|_| DVec3::new(bytes.signed(), bytes.signed() * 3.0, bytes.signed()))
        .collect();
    let parents: Vec<i64> = (0..joints)
        .map(|j| {
            if j == 0 {
                -1
            } else {
                (bytes.byte() as usize % j) as i64
            }
        })
        .collect();
    let Ok(rig) = Skeleton::new(&joint_positions, &parents, vec![]) else {
        return;
    };
    let ends: Vec<usize> = (0..1 + bytes.byte() % 5)
        .map(|_| bytes.byte() as usize % joints)
        .collect();
    let options = CageOptions::with_density(4 + 2 * (bytes.byte() % 3) as u32, 1, 1);
    if let Ok((_, cage)) = build_cage_for_rig(&skin, &rig, &ends, &options, Progress::none()) {
        assert!(cage.positions.iter().all(|p| p.is_finite()));
        assert!(cage
            .triangles
            .iter()
            .flatten()
            .all(|&i| (i as usize) < cage.positions.len()));
    }
});
