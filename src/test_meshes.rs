//! Test models shared by the unit tests: closed meshes in a small family (cube, icosphere,
//! the bundled sample skins), a deterministic random source and skeleton joints.

use crate::random::SplitMix64;
use glam::DVec3;
use std::collections::HashMap;

/// A triangle mesh as plain arrays.
pub struct TriangleMesh {
    pub positions: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
}

/// Axis-aligned cube `[-0.5, 0.5]^3`, 12 triangles, counter-clockwise seen from outside.
/// Vertex `i` has coordinates given by its bits (x = bit 0, y = bit 1, z = bit 2).
pub fn unit_cube() -> TriangleMesh {
    let positions = (0..8)
        .map(|i| {
            DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64)
                - DVec3::splat(0.5)
        })
        .collect();
    let triangles = vec![
        [0, 2, 3],
        [0, 3, 1],
        [4, 5, 7],
        [4, 7, 6],
        [0, 1, 5],
        [0, 5, 4],
        [2, 6, 7],
        [2, 7, 3],
        [0, 4, 6],
        [0, 6, 2],
        [1, 3, 7],
        [1, 7, 5],
    ];
    TriangleMesh {
        positions,
        triangles,
    }
}

/// Unit-radius icosphere after `subdivisions` 1-to-4 splits, counter-clockwise from outside.
pub fn icosphere(subdivisions: u32) -> TriangleMesh {
    let t = (1.0 + 5.0_f64.sqrt()) / 2.0;
    let mut positions: Vec<DVec3> = [
        (-1.0, t, 0.0),
        (1.0, t, 0.0),
        (-1.0, -t, 0.0),
        (1.0, -t, 0.0),
        (0.0, -1.0, t),
        (0.0, 1.0, t),
        (0.0, -1.0, -t),
        (0.0, 1.0, -t),
        (t, 0.0, -1.0),
        (t, 0.0, 1.0),
        (-t, 0.0, -1.0),
        (-t, 0.0, 1.0),
    ]
    .iter()
    .map(|&(x, y, z)| DVec3::new(x, y, z).normalize())
    .collect();
    let mut triangles: Vec<[u32; 3]> = vec![
        [0, 11, 5],
        [0, 5, 1],
        [0, 1, 7],
        [0, 7, 10],
        [0, 10, 11],
        [1, 5, 9],
        [5, 11, 4],
        [11, 10, 2],
        [10, 7, 6],
        [7, 1, 8],
        [3, 9, 4],
        [3, 4, 2],
        [3, 2, 6],
        [3, 6, 8],
        [3, 8, 9],
        [4, 9, 5],
        [2, 4, 11],
        [6, 2, 10],
        [8, 6, 7],
        [9, 8, 1],
    ];
    for _ in 0..subdivisions {
        let mut midpoints: HashMap<(u32, u32), u32> = HashMap::new();
        let mut midpoint = |a: u32, b: u32, positions: &mut Vec<DVec3>| {
            *midpoints.entry((a.min(b), a.max(b))).or_insert_with(|| {
                positions.push((positions[a as usize] + positions[b as usize]).normalize());
                positions.len() as u32 - 1
            })
        };
        triangles = triangles
            .iter()
            .flat_map(|&[a, b, c]| {
                let ab = midpoint(a, b, &mut positions);
                let bc = midpoint(b, c, &mut positions);
                let ca = midpoint(c, a, &mut positions);
                [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
            })
            .collect();
    }
    TriangleMesh {
        positions,
        triangles,
    }
}

/// A bundled sample skin (`"template"`, `"fat"`, ...), triangulated as the library does.
pub fn sample_skin(name: &str) -> TriangleMesh {
    let mesh = crate::sample_data::skin(name).expect("bundled sample skin");
    TriangleMesh {
        positions: mesh.positions().to_vec(),
        triangles: mesh.triangles().to_vec(),
    }
}

/// Joints of a bundled sample skeleton as (name, position).
pub fn sample_joints(name: &str) -> Vec<(String, DVec3)> {
    let file = crate::io::skeleton_json::read_skeleton_json(
        &crate::sample_data::folder().join(format!("{name}.skeleton.json")),
    )
    .expect("bundled sample skeleton");
    file.names.into_iter().zip(file.positions).collect()
}

/// A deterministic random source for tests.
pub struct TestRng(SplitMix64);

impl TestRng {
    pub fn new(seed: u64) -> TestRng {
        TestRng(SplitMix64::new(seed))
    }

    /// Uniform in [0, 1).
    pub fn unit(&mut self) -> f64 {
        self.0.next_unit()
    }

    /// Uniform in the box `[min, max]`.
    pub fn point_in_box(&mut self, min: DVec3, max: DVec3) -> DVec3 {
        min + (max - min) * DVec3::new(self.unit(), self.unit(), self.unit())
    }

    /// Uniform on the unit sphere.
    pub fn unit_vector(&mut self) -> DVec3 {
        loop {
            let v = self.point_in_box(-DVec3::ONE, DVec3::ONE);
            let length_squared = v.length_squared();
            if length_squared > 1e-6 && length_squared <= 1.0 {
                return v / length_squared.sqrt();
            }
        }
    }
}
