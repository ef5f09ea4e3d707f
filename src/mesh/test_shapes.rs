//! Small closed shapes for the tests of several modules.

use glam::DVec3;

/// The unit cube as 6 outward quads.
pub fn cube_quads() -> (Vec<DVec3>, Vec<u32>, Vec<u32>) {
    let positions = (0..8)
        .map(|i| DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64))
        .collect();
    // Bit 0 = x, bit 1 = y, bit 2 = z; corners listed counter-clockwise seen from outside.
    let indices = vec![
        0, 2, 3, 1, // z = 0
        4, 5, 7, 6, // z = 1
        0, 1, 5, 4, // y = 0
        2, 6, 7, 3, // y = 1
        0, 4, 6, 2, // x = 0
        1, 3, 7, 5, // x = 1
    ];
    (positions, vec![4; 6], indices)
}

/// A torus around the z axis with `major` x `minor` quads split into outward triangles.
pub fn torus(major: u32, minor: u32, radius: f64, tube: f64) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mut positions = Vec::new();
    for i in 0..major {
        let u = std::f64::consts::TAU * i as f64 / major as f64;
        for j in 0..minor {
            let v = std::f64::consts::TAU * j as f64 / minor as f64;
            let r = radius + tube * v.cos();
            positions.push(DVec3::new(r * u.cos(), r * u.sin(), tube * v.sin()));
        }
    }
    let index = |i: u32, j: u32| (i % major) * minor + (j % minor);
    let mut triangles = Vec::new();
    for i in 0..major {
        for j in 0..minor {
            let (a, b, c, d) = (
                index(i, j),
                index(i + 1, j),
                index(i + 1, j + 1),
                index(i, j + 1),
            );
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        }
    }
    (positions, triangles)
}
