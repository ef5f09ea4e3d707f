//! Sphere patches of cage faces: the image on the skin's spherical parameterization of the
//! skin region a cage face stands for.
//!
//! The paper takes a cage face's patch to be the geodesic triangle through its three corners'
//! sphere points. That is exact only where the parameterization is nearly linear across the
//! face; an area-balanced map of a human is strongly anisotropic on the limbs and neck
//! (measured on the template: skin triangles stretched 3:1 at the median and 18:1 at the 90th
//! percentile), so the geodesic triangle of a clean cage face is often inverted (251 of the
//! 1,988 faces of the template's (8,8,4) cage, most of them on plain limb tubes).
//!
//! Here a face is subdivided `n` times per edge. Each grid point is carried to the skin along
//! the interpolation of its corners' rays (from the interpolated ray origin through the
//! interpolated point of the cage face, to where that ray leaves the skin) and from there to
//! the sphere; the patch is the resulting grid of `n²` small geodesic triangles and its signed
//! area their sum. With `n = 1` this is the paper's patch. The patch follows the map across the
//! face, so it is inverted only where the cage's projection onto the skin really runs
//! backwards: on the template's (8,8,4) cage at `n = 4`, 77 faces, most of them inside the
//! pelvis and chest fans.
//!
//! Grid points on an edge are computed from the edge's lower-numbered vertex, so the two faces
//! of an edge see bit-identical points and the patches of a cage tile the sphere exactly.

use crate::mesh::Mesh;
use crate::sphere::{spherical_triangle_area, SphereMap};
use glam::DVec3;

/// A cage face corner as the patch needs it.
#[derive(Debug, Clone, Copy)]
pub struct PatchCorner {
    pub vertex: u32,
    pub ray_origin: DVec3,
    pub position: DVec3,
    pub sphere_point: DVec3,
}

/// The patch corners of a cage's vertices as built: each vertex with its ray origin, its
/// position, and its skin point mapped to the sphere.
pub fn cage_corners(sphere: &SphereMap, cage: &crate::cage::Cage) -> Vec<PatchCorner> {
    (cage.origins.iter().zip(&cage.positions).enumerate())
        .map(|(v, (o, &position))| PatchCorner { vertex: v as u32, ray_origin: o.ray_origin, position, sphere_point: sphere.map(o.face, o.barycentric) })
        .collect()
}

/// Computes patches on one skin and its parameterization.
#[derive(Clone, Copy)]
pub struct Patches<'a> {
    pub skin: &'a Mesh,
    pub sphere: &'a SphereMap,
    /// Subdivisions per face edge, at least 1.
    pub subdivision: usize,
}

impl Patches<'_> {
    /// Signed area of the patch of the face with corners `c` (counter-clockwise from outside).
    pub fn signed_area(&self, c: [PatchCorner; 3]) -> f64 {
        let n = self.subdivision.max(1);
        if n == 1 {
            return spherical_triangle_area(c[0].sphere_point, c[1].sphere_point, c[2].sphere_point);
        }
        // grid[i][j]: weights (i, j, n - i - j) / n of corners 0, 1, 2.
        let mut grid = vec![vec![DVec3::ZERO; n + 1]; n + 1];
        for (i, row) in grid.iter_mut().enumerate() {
            for (j, point) in row.iter_mut().enumerate().take(n + 1 - i) {
                *point = self.grid_point(c, [i, j, n - i - j], n);
            }
        }
        let mut area = 0.0;
        for i in 0..n {
            for j in 0..n - i {
                area += spherical_triangle_area(grid[i + 1][j], grid[i][j + 1], grid[i][j]);
                if i + j + 1 < n {
                    area += spherical_triangle_area(grid[i + 1][j], grid[i + 1][j + 1], grid[i][j + 1]);
                }
            }
        }
        area
    }

    fn grid_point(&self, c: [PatchCorner; 3], weights: [usize; 3], n: usize) -> DVec3 {
        if let Some(k) = weights.iter().position(|&w| w == n) {
            return c[k].sphere_point;
        }
        if let Some(zero) = weights.iter().position(|&w| w == 0) {
            let (a, b) = ((zero + 1) % 3, (zero + 2) % 3);
            let (from, to, steps) = if c[a].vertex < c[b].vertex { (c[a], c[b], weights[b]) } else { (c[b], c[a], weights[a]) };
            let t = steps as f64 / n as f64;
            return self.carry(from.ray_origin.lerp(to.ray_origin, t), from.position.lerp(to.position, t));
        }
        let w = weights.map(|w| w as f64 / n as f64);
        let origin = c[0].ray_origin * w[0] + c[1].ray_origin * w[1] + c[2].ray_origin * w[2];
        let point = c[0].position * w[0] + c[1].position * w[1] + c[2].position * w[2];
        self.carry(origin, point)
    }

    /// The sphere point of where the ray from `origin` through `point` leaves the skin; the
    /// skin point nearest `point` if that ray does not leave it (an origin outside the skin).
    fn carry(&self, origin: DVec3, point: DVec3) -> DVec3 {
        let bvh = self.skin.bvh();
        let exit = bvh.first_hit(origin, point - origin, f64::INFINITY).filter(|h| h.facing > 0.0);
        match exit {
            Some(hit) => self.sphere.map(hit.face, hit.barycentric),
            None => match bvh.closest_point(point) {
                Some(near) => self.sphere.map(near.face, near.barycentric),
                None => point.normalize_or(DVec3::X),
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::progress::Progress;
    use std::f64::consts::PI;

    /// A latitude-longitude sphere of radius 2, outward faces.
    fn globe(rings: u32, around: u32) -> Mesh {
        let mut positions = vec![DVec3::new(0.0, 0.0, 2.0)];
        for r in 1..rings {
            let theta = PI * r as f64 / rings as f64;
            for a in 0..around {
                let phi = 2.0 * PI * a as f64 / around as f64;
                positions.push(2.0 * DVec3::new(theta.sin() * phi.cos(), theta.sin() * phi.sin(), theta.cos()));
            }
        }
        positions.push(DVec3::new(0.0, 0.0, -2.0));
        let at = |r: u32, a: u32| 1 + (r - 1) * around + a % around;
        let south = positions.len() as u32 - 1;
        let mut triangles = Vec::new();
        for a in 0..around {
            triangles.push([0, at(1, a), at(1, a + 1)]);
            triangles.push([south, at(rings - 1, a + 1), at(rings - 1, a)]);
            for r in 1..rings - 1 {
                triangles.push([at(r, a), at(r + 1, a), at(r + 1, a + 1)]);
                triangles.push([at(r, a), at(r + 1, a + 1), at(r, a + 1)]);
            }
        }
        Mesh::from_triangles(&positions, &triangles).unwrap()
    }

    /// The octahedron's six vertices as cage corners placed by rays from the centre.
    fn octahedron_corners(skin: &Mesh, sphere: &SphereMap) -> Vec<PatchCorner> {
        [DVec3::X, DVec3::Y, DVec3::Z, -DVec3::X, -DVec3::Y, -DVec3::Z]
            .iter()
            .enumerate()
            .map(|(v, &d)| {
                let hit = skin.bvh().first_hit(DVec3::new(0.01, 0.02, 0.03), d + DVec3::new(0.011, 0.007, 0.003), f64::INFINITY).unwrap();
                PatchCorner { vertex: v as u32, ray_origin: DVec3::new(0.01, 0.02, 0.03), position: hit.point, sphere_point: sphere.map(hit.face, hit.barycentric) }
            })
            .collect()
    }

    const OCTAHEDRON: [[usize; 3]; 8] = [[0, 1, 2], [1, 3, 2], [3, 4, 2], [4, 0, 2], [1, 0, 5], [3, 1, 5], [4, 3, 5], [0, 4, 5]];

    #[test]
    fn patches_of_a_clean_cage_tile_the_sphere_and_a_flipped_face_is_inverted() {
        let skin = globe(24, 48);
        let sphere = SphereMap::new(skin.positions(), skin.triangles(), Progress::none()).unwrap();
        let corners = octahedron_corners(&skin, &sphere);
        for subdivision in [1, 2, 4, 7] {
            let patches = Patches { skin: &skin, sphere: &sphere, subdivision };
            let areas: Vec<f64> = OCTAHEDRON.iter().map(|f| patches.signed_area(f.map(|v| corners[v]))).collect();
            assert!(areas.iter().all(|&a| a > 0.0), "n = {subdivision}: {areas:?}");
            let total: f64 = areas.iter().sum();
            assert!((total - 4.0 * PI).abs() < 1e-9, "n = {subdivision}: {total}");
            let [a, b, c] = OCTAHEDRON[0].map(|v| corners[v]);
            assert!((patches.signed_area([a, c, b]) + areas[0]).abs() < 1e-9 * areas[0], "a flipped face has the opposite area");
        }
    }
}
