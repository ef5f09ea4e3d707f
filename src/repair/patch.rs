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
//! Here a patch is the spherical polygon bounded by the images of the face's three edges. An
//! edge is split into `n` steps; each inner point of the straight edge is carried to the skin
//! along the interpolation of its ends' rays (from the interpolated ray origin through the
//! point, to where that ray leaves the skin, following the sheet of skin the previous point
//! lay on) and from there to the sphere. With `n = 1` this is the paper's patch. A face's
//! interior does not enter: for a continuous map, the signed area of a patch depends only on
//! its boundary, and an interior grid carried by first exits jumps where a ray grazes one sheet
//! of skin over another, which made the fold count change with the grid (measured: a cage
//! repaired at a 4 x 4 grid showed 24-32 folds at 8 x 8).
//!
//! Where the straight edge runs outside the skin, across the narrow slot between two fingers,
//! the interpolated ray through a point of it may leave the skin nowhere near the edge's last
//! image point: on the far side of a finger or far along it (measured on slim_female's
//! whole-body cage, an edge from the pinky's wall to the web went 0.25 units out along the
//! pinky in one step of 0.0055). Such an image crosses the web and comes back, and the faces
//! beside it count as folds no move undoes. An exit farther from the last point than a
//! quarter of the edge's length (four steps at the default 16) is taken as a jump, and the
//! skin point nearest the edge point is used instead where it continues the image (as near
//! the last point): it stays on one of the two walls. Where that point jumps too (on the
//! envelope of a hand pushed into the thigh, the nearest skin can be the thigh's), the exit is
//! kept: taking the nearer of the two left that cage 4 folds after 56 s of search, where it
//! repairs clean in 1.7 s. Measured on
//! the five samples' whole-body cages: as built 22-37 folds at (8,4,2) instead of 31-48 and
//! 32-76 at (8,8,4) instead of 41-81, repaired to none within 0.7 s (before, slim_female's
//! took 9.7-12.2 s and left one at (8,8,4)); with the paper's end joints the sample cages'
//! figures barely moved (fat's (12,12,6) cage: 115 -> 116 folds as built).
//!
//! Edge images are computed from the edge's lower-numbered vertex, so the two faces of an edge
//! see bit-identical points and the patches of a cage tile the sphere exactly; a repair keeps
//! them per edge and recomputes only the moving vertex's edges ([`Patches::edge_image`]).
//! On the template's (8,8,4) cage at the default `n = 16`, 17 faces are folded as built. The
//! count still depends on `n`: the sample cages repaired to no fold at 16 steps show 0-3
//! inverted patches at 32 or 64 steps, and their whole-body cages 4-10 at 32 steps and 4-12
//! at 64 or 128 (with the jump bound a number of steps instead of a fraction of the edge,
//! 9-17 and 10-23; with the ray trace that followed jumps, which left folds at 16 steps, 6-14
//! at 32).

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
    /// The skin face the position lies on.
    pub skin_face: u32,
}

/// The patch corners of a cage's vertices as built: each vertex with its ray origin, its
/// position, and its skin point mapped to the sphere (the origin without a sphere map, where
/// no patch reads it).
pub fn cage_corners(sphere: Option<&SphereMap>, cage: &crate::cage::Cage) -> Vec<PatchCorner> {
    (cage.origins.iter().zip(&cage.positions).enumerate())
        .map(|(v, (o, &position))| PatchCorner {
            vertex: v as u32,
            ray_origin: o.ray_origin,
            position,
            sphere_point: sphere.map_or(DVec3::ZERO, |s| s.map(o.face, o.barycentric)),
            skin_face: o.face,
        })
        .collect()
}

/// How far, as a fraction of the straight edge's length, its image may move in one step
/// before the ray's exit counts as a jump off the sheet ([`Patches::edge_image`]): four steps
/// at the default 16. A fixed fraction, not a number of steps, so that a recount at finer
/// steps makes the same choices at the points it shares with the coarser one.
const JUMP_FRACTION: f64 = 0.25;

/// Computes patches on one skin and its parameterization.
#[derive(Clone, Copy)]
pub struct Patches<'a> {
    pub skin: &'a Mesh,
    pub sphere: &'a SphereMap,
    /// Steps per cage edge, at least 1.
    pub subdivision: usize,
}

impl Patches<'_> {
    /// Signed area of the patch of the face with corners `c` (counter-clockwise from outside).
    pub fn signed_area(&self, c: [PatchCorner; 3]) -> f64 {
        let edges = [0, 1, 2].map(|k| self.edge_image(c[k], c[(k + 1) % 3]));
        self.area_within(c, [&edges[0], &edges[1], &edges[2]])
    }

    /// Signed area of the patch of the face with corners `c`, given the images of its edges
    /// `c0 c1`, `c1 c2` and `c2 c0` from [`Patches::edge_image`]: the spherical polygon
    /// through the corners and the edge images, triangulated from its centre.
    pub fn area_within(&self, c: [PatchCorner; 3], edges: [&[DVec3]; 3]) -> f64 {
        if self.subdivision <= 1 {
            return spherical_triangle_area(
                c[0].sphere_point,
                c[1].sphere_point,
                c[2].sphere_point,
            );
        }
        let mut boundary = Vec::with_capacity(3 * self.subdivision);
        for k in 0..3 {
            boundary.push(c[k].sphere_point);
            if c[k].vertex < c[(k + 1) % 3].vertex {
                boundary.extend(edges[k].iter());
            } else {
                boundary.extend(edges[k].iter().rev());
            }
        }
        let centre = boundary
            .iter()
            .sum::<DVec3>()
            .normalize_or(c[0].sphere_point);
        (0..boundary.len())
            .map(|i| {
                spherical_triangle_area(centre, boundary[i], boundary[(i + 1) % boundary.len()])
            })
            .sum()
    }

    /// The image of the cage edge between `a` and `b`: the sphere points of its `n - 1` inner
    /// points, from the lower-numbered vertex to the higher, whichever order they are given
    /// in (so both faces of an edge see bit-identical points). Each inner point of the straight
    /// edge is carried along the interpolation of its ends' rays to the skin.
    pub fn edge_image(&self, a: PatchCorner, b: PatchCorner) -> Vec<DVec3> {
        let (low, high) = if a.vertex < b.vertex { (a, b) } else { (b, a) };
        let n = self.subdivision.max(1);
        let mut previous = low.position;
        let jump = JUMP_FRACTION * low.position.distance(high.position);
        (1..n)
            .map(|step| {
                let t = step as f64 / n as f64;
                let (skin_point, sphere_point) = self.follow(
                    low.ray_origin.lerp(high.ray_origin, t),
                    low.position.lerp(high.position, t),
                    previous,
                    jump,
                );
                previous = skin_point;
                sphere_point
            })
            .collect()
    }

    /// Where the ray from `origin` through `point` leaves the skin nearest to `previous` (the
    /// edge's last point), on the skin and on the sphere: following one sheet of skin keeps
    /// the edge's image continuous where the first exit would jump to another sheet (a ray
    /// grazing the belly over the groin, a cheek over the jaw). Where even that exit is more
    /// than `jump` from `previous`, the skin point nearest `point` if it is within `jump` of
    /// `previous` (see the module doc: an edge across the slot between two fingers), else the
    /// exit; the nearest skin point if the ray does not leave the skin.
    fn follow(&self, origin: DVec3, point: DVec3, previous: DVec3, jump: f64) -> (DVec3, DVec3) {
        let bvh = self.skin.bvh();
        let continues = |hit: &(DVec3, u32, [f64; 3])| hit.0.distance(previous) <= jump;
        let nearest =
            || (bvh.closest_point(point)).map(|near| (near.point, near.face, near.barycentric));
        let exit = (bvh.exit_nearest_to_point(origin, point - origin, previous))
            .map(|hit| (hit.point, hit.face, hit.barycentric));
        let chosen = match exit {
            Some(exit) if continues(&exit) => Some(exit),
            Some(exit) => Some(nearest().filter(continues).unwrap_or(exit)),
            None => nearest(),
        };
        match chosen {
            Some((skin_point, face, barycentric)) => {
                (skin_point, self.sphere.map(face, barycentric))
            }
            None => (point, point.normalize_or(DVec3::X)),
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
                positions.push(
                    2.0 * DVec3::new(
                        theta.sin() * phi.cos(),
                        theta.sin() * phi.sin(),
                        theta.cos(),
                    ),
                );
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
        [
            DVec3::X,
            DVec3::Y,
            DVec3::Z,
            -DVec3::X,
            -DVec3::Y,
            -DVec3::Z,
        ]
        .iter()
        .enumerate()
        .map(|(v, &d)| {
            let hit = skin
                .bvh()
                .first_hit(
                    DVec3::new(0.01, 0.02, 0.03),
                    d + DVec3::new(0.011, 0.007, 0.003),
                    f64::INFINITY,
                )
                .unwrap();
            PatchCorner {
                vertex: v as u32,
                ray_origin: DVec3::new(0.01, 0.02, 0.03),
                position: hit.point,
                sphere_point: sphere.map(hit.face, hit.barycentric),
                skin_face: hit.face,
            }
        })
        .collect()
    }

    const OCTAHEDRON: [[usize; 3]; 8] = [
        [0, 1, 2],
        [1, 3, 2],
        [3, 4, 2],
        [4, 0, 2],
        [1, 0, 5],
        [3, 1, 5],
        [4, 3, 5],
        [0, 4, 5],
    ];

    #[test]
    fn patches_of_a_clean_cage_tile_the_sphere_and_a_flipped_face_is_inverted() {
        let skin = globe(24, 48);
        let sphere = SphereMap::new(skin.positions(), skin.triangles(), Progress::none()).unwrap();
        let corners = octahedron_corners(&skin, &sphere);
        for subdivision in [1, 2, 4, 7, 16] {
            let patches = Patches {
                skin: &skin,
                sphere: &sphere,
                subdivision,
            };
            let areas: Vec<f64> = OCTAHEDRON
                .iter()
                .map(|f| patches.signed_area(f.map(|v| corners[v])))
                .collect();
            assert!(
                areas.iter().all(|&a| a > 0.0),
                "n = {subdivision}: {areas:?}"
            );
            let total: f64 = areas.iter().sum();
            assert!(
                (total - 4.0 * PI).abs() < 1e-9,
                "n = {subdivision}: {total}"
            );
            let [a, b, c] = OCTAHEDRON[0].map(|v| corners[v]);
            assert!(
                (patches.signed_area([a, c, b]) + areas[0]).abs() < 1e-9 * areas[0],
                "a flipped face has the opposite area"
            );
        }
    }
}
