//! Bijective spherical parameterization of a closed genus-0 skin (paper section 4.1).
//!
//! [`SphereMap::new`] puts every skin vertex on the unit sphere so that the geodesic triangles
//! of the skin faces tile the sphere exactly once: every one is positively oriented under an
//! exact orientation test and their areas sum to 4π. Points of a skin face map to the sphere
//! by normalised barycentric interpolation of the face's sphere corners ([`SphereMap::map`]),
//! and [`SphereMap::locate`] inverts that. The cage repair moves cage vertices on the sphere
//! and brings them back to the skin through these two.
//!
//! Method: coarse-to-fine embedding with a symmetric Dirichlet (area and angle) energy,
//! see [`embedding`]. The paper used Saba et al.'s barycentric embedding instead; any
//! bijective map serves the repair, and this one keeps limb and finger triangles at a usable
//! size (the smallest relative area is reported by [`SphereMap::smallest_relative_area`]).
//!
//! Preconditions, checked: a closed, consistently oriented, connected 2-manifold triangle
//! mesh of genus 0 with at least 4 vertices, every vertex used, finite positions. The face
//! orientation of the input is kept: a face counter-clockwise seen from outside the skin is
//! counter-clockwise seen from outside the sphere.
//!
//! Known limits:
//! - It runs on one thread (that is also what makes it independent of the thread count):
//!   about 0.35 s of CPU for a 13k-vertex sample skin (`cargo bench --bench sphere`).
//! - The map is a local optimum of its energy, reached by vertex-by-vertex relaxation: it is
//!   always a bijection, but a tiny change of the input can change it noticeably, and where
//!   the skin is long and thin (neck, toes, fingers) spherical triangles are strongly
//!   stretched one way and squeezed the other. On the samples a face gets between about 1/40
//!   and 200 times its share of 4π by skin area; the smallest relative area (spherical area
//!   over 4π/F) is about 2e-4, set mostly by the smallest skin triangles.
//! - Skin triangles below 1/1000 of the mean skin triangle area are given that much sphere
//!   area instead (a degenerate skin triangle still gets a usable spherical triangle).

mod embedding;
mod geometry;
mod hierarchy;
mod locate;
#[cfg(test)]
mod test_meshes;
mod topology;

pub use geometry::{orientation, spherical_triangle_area};

use crate::progress::{Cancelled, Progress};
use glam::DVec3;
use locate::TriangleLocator;
use std::f64::consts::PI;

/// Largest relative difference between the summed spherical areas and 4π that a finished map
/// may have.
const TOTAL_AREA_TOLERANCE: f64 = 1e-9;

/// What is wrong with a skin that cannot be mapped to the sphere, or why mapping stopped.
#[derive(Debug, Clone, PartialEq)]
pub enum SphereError {
    /// A vertex position has a NaN or infinite coordinate.
    NonFinitePosition { vertex: usize },
    /// A face refers to a vertex that does not exist.
    IndexOutOfRange {
        face: usize,
        index: u32,
        vertex_count: usize,
    },
    /// A face uses one vertex twice.
    DegenerateFace { face: usize },
    /// An edge belongs to one face only: the skin has a hole.
    NotClosed { edge: [u32; 2] },
    /// An edge belongs to more than two faces.
    NonManifoldEdge { edge: [u32; 2], faces: usize },
    /// The two faces of an edge run along it in the same direction.
    InconsistentOrientation { edge: [u32; 2], faces: [u32; 2] },
    /// The faces around a vertex form more than one fan (surfaces touching at a point).
    NonManifoldVertex { vertex: usize },
    /// A vertex is not used by any face.
    UnreferencedVertex { vertex: usize },
    /// The skin has several separate pieces.
    NotConnected { components: usize },
    /// The skin has handles (Euler characteristic `2 - 2·handles`).
    NotGenusZero { handles: usize },
    /// Fewer than the 4 vertices of the smallest closed triangle mesh.
    TooFewVertices { vertices: usize },
    /// The skin could not be simplified below this many vertices (an internal failure; every
    /// closed genus-0 triangle mesh can be simplified to a tetrahedron).
    SimplificationFailed { vertices: usize },
    /// No position inside the star of a vertex restored during the embedding was found
    /// (an internal failure on degenerate input; it never leaves an invalid map behind).
    PlacementFailed { vertex: usize },
    /// The finished map failed its final check (an internal failure, reported rather than
    /// returned as a map that is not bijective).
    DidNotConverge {
        inverted_triangles: usize,
        total_area: f64,
    },
    /// The progress callback asked to stop.
    Cancelled,
}

impl std::fmt::Display for SphereError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use SphereError::*;
        match self {
            NonFinitePosition { vertex } => write!(f, "skin vertex {vertex} has a non-finite coordinate"),
            IndexOutOfRange { face, index, vertex_count } => {
                write!(f, "skin face {face} uses vertex {index}, but there are only {vertex_count} vertices")
            }
            DegenerateFace { face } => write!(f, "skin face {face} uses the same vertex twice"),
            NotClosed { edge: [a, b] } => {
                write!(f, "skin is not closed: edge {a}-{b} has a face on one side only; spherical parameterization needs a closed surface")
            }
            NonManifoldEdge { edge: [a, b], faces } => write!(f, "skin edge {a}-{b} is shared by {faces} faces (a manifold edge has 2)"),
            InconsistentOrientation { edge: [a, b], faces: [x, y] } => {
                write!(f, "skin faces {x} and {y} are oriented inconsistently: both run along edge {a}-{b} in the same direction")
            }
            NonManifoldVertex { vertex } => write!(f, "skin vertex {vertex} is not manifold: its faces form more than one fan"),
            UnreferencedVertex { vertex } => write!(f, "skin vertex {vertex} is not used by any face"),
            NotConnected { components } => write!(f, "skin has {components} separate pieces; spherical parameterization needs one"),
            NotGenusZero { handles } => {
                let plural = if *handles == 1 { "" } else { "s" };
                write!(f, "skin has genus {handles} ({handles} handle{plural}); spherical parameterization needs genus 0")
            }
            TooFewVertices { vertices } => write!(f, "skin has {vertices} vertices; a closed triangle mesh needs at least 4"),
            SimplificationFailed { vertices } => write!(
                f,
                "spherical embedding could not simplify the skin below {vertices} vertices (degenerate skin?)"
            ),
            PlacementFailed { vertex } => write!(f, "spherical embedding found no valid place for skin vertex {vertex} (degenerate skin?)"),
            DidNotConverge { inverted_triangles, total_area } => write!(
                f,
                "spherical embedding failed its check: {inverted_triangles} inverted triangles, total area {total_area} instead of 4π"
            ),
            Cancelled => f.write_str("spherical parameterization cancelled by the progress callback"),
        }
    }
}

impl std::error::Error for SphereError {}

impl From<Cancelled> for SphereError {
    fn from(_: Cancelled) -> Self {
        SphereError::Cancelled
    }
}

/// A bijective map from a closed genus-0 skin to the unit sphere: a unit vector per skin
/// vertex, and per face the area of its geodesic triangle.
#[derive(Debug, Clone)]
pub struct SphereMap {
    vertices: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    areas: Vec<f64>,
    locator: TriangleLocator,
}

impl SphereMap {
    /// Maps the skin (`positions`: #V points, `triangles`: #F counter-clockwise index triples)
    /// to the unit sphere. Reports progress as "sphere: simplify" and "sphere: embed".
    ///
    /// Errors name what makes the skin unsuitable (see [`SphereError`]), or `Cancelled`.
    pub fn new(
        positions: &[DVec3],
        triangles: &[[u32; 3]],
        progress: Progress,
    ) -> Result<SphereMap, SphereError> {
        topology::validate_genus_zero(positions, triangles)?;
        let vertices = embedding::embed_on_sphere(positions, triangles, progress)?;
        let areas: Vec<f64> = triangles
            .iter()
            .map(|f| {
                spherical_triangle_area(
                    vertices[f[0] as usize],
                    vertices[f[1] as usize],
                    vertices[f[2] as usize],
                )
            })
            .collect();
        let map = SphereMap {
            locator: TriangleLocator::new(&vertices, triangles),
            vertices,
            triangles: triangles.to_vec(),
            areas,
        };
        let (inverted_triangles, total_area) = (map.inverted_triangles(), map.total_area());
        if inverted_triangles > 0 || (total_area / (4.0 * PI) - 1.0).abs() > TOTAL_AREA_TOLERANCE {
            return Err(SphereError::DidNotConverge {
                inverted_triangles,
                total_area,
            });
        }
        Ok(map)
    }

    /// Sphere position of skin vertex `i` (a unit vector). Panics if `i` is out of range.
    pub fn vertex(&self, i: usize) -> DVec3 {
        self.vertices[i]
    }

    /// Sphere positions of all skin vertices.
    pub fn vertices(&self) -> &[DVec3] {
        &self.vertices
    }

    /// The skin faces, as given.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// Area of each face's geodesic triangle (steradians, all positive, summing to 4π).
    pub fn triangle_areas(&self) -> &[f64] {
        &self.areas
    }

    /// The sphere point of the skin point with barycentric coordinates `barycentric` in skin
    /// face `face`: the normalised interpolation of the face's sphere corners. `barycentric`
    /// should be non-negative with a positive sum (it need not sum to 1). Panics if `face` is
    /// out of range.
    pub fn map(&self, face: u32, barycentric: [f64; 3]) -> DVec3 {
        let [a, b, c] = self.triangles[face as usize].map(|v| self.vertices[v as usize]);
        (barycentric[0] * a + barycentric[1] * b + barycentric[2] * c).normalize()
    }

    /// Inverse of [`SphereMap::map`]: the skin face whose geodesic triangle contains the
    /// direction of `point_on_sphere` (any non-zero vector) and the barycentric coordinates
    /// (non-negative, summing to 1) that `map` takes back to it. A point on an edge or at a
    /// vertex is reported in one of its faces. `None` only for a zero or non-finite input.
    pub fn locate(&self, point_on_sphere: DVec3) -> Option<(u32, [f64; 3])> {
        let p = point_on_sphere.try_normalize()?;
        let face = self.locator.find(&self.vertices, &self.triangles, p)?;
        let corners = self.triangles[face as usize].map(|v| self.vertices[v as usize]);
        Some((face, locate::barycentric(corners, p)))
    }

    /// Number of faces whose geodesic triangle is not positively oriented (exact orientation
    /// test, or a non-positive area). Zero for every map that `new` returns.
    pub fn inverted_triangles(&self) -> usize {
        self.triangles
            .iter()
            .zip(&self.areas)
            .filter(|(f, &area)| {
                let [a, b, c] = f.map(|v| self.vertices[v as usize]);
                !(orientation(a, b, c) > 0.0 && area > 0.0)
            })
            .count()
    }

    /// Sum of the spherical triangle areas: 4π to within 1e-9 relative.
    pub fn total_area(&self) -> f64 {
        self.areas.iter().sum()
    }

    /// The smallest spherical triangle area divided by the mean, `4π / F`.
    pub fn smallest_relative_area(&self) -> f64 {
        let smallest = self.areas.iter().copied().fold(f64::INFINITY, f64::min);
        smallest * self.triangles.len() as f64 / (4.0 * PI)
    }
}

#[cfg(test)]
mod tests {
    use super::test_meshes::{capsule, icosphere, sphere_with_handles, torus};
    use super::*;

    #[test]
    fn genus_one_meshes_are_refused_with_the_handle_count() {
        let (p, t) = torus(12, 6);
        let error = SphereMap::new(&p, &t, Progress::none()).unwrap_err();
        assert_eq!(error, SphereError::NotGenusZero { handles: 1 });
        assert_eq!(
            error.to_string(),
            "skin has genus 1 (1 handle); spherical parameterization needs genus 0"
        );
        let (p, t) = sphere_with_handles(1);
        assert_eq!(
            SphereMap::new(&p, &t, Progress::none()).unwrap_err(),
            SphereError::NotGenusZero { handles: 1 }
        );
    }

    #[test]
    fn map_and_locate_are_inverse() {
        let (p, t) = capsule(16, 8.0);
        let map = SphereMap::new(&p, &t, Progress::none()).unwrap();
        assert_eq!(map.inverted_triangles(), 0);
        assert!((map.total_area() / (4.0 * PI) - 1.0).abs() < 1e-12);
        for face in (0..t.len() as u32).step_by(7) {
            let weights = [0.15, 0.35, 0.5];
            let (found, back) = map.locate(map.map(face, weights)).unwrap();
            assert_eq!(found, face);
            for k in 0..3 {
                assert!((back[k] - weights[k]).abs() < 1e-9);
            }
            // A corner is found in some face containing it, and maps back onto itself.
            let corner = map.map(face, [1.0, 0.0, 0.0]);
            let (other, weights) = map.locate(corner).unwrap();
            assert!((map.map(other, weights) - corner).length() < 1e-12);
        }
        assert_eq!(map.locate(DVec3::ZERO), None);
        assert!(map.locate(DVec3::new(0.0, 3.0, -4.0)).is_some());
    }

    #[test]
    fn the_checks_detect_a_broken_map() {
        let (p, t) = icosphere(1);
        let mut map = SphereMap::new(&p, &t, Progress::none()).unwrap();
        assert_eq!(map.inverted_triangles(), 0);
        // Swapping two neighbouring vertices folds the faces around them over.
        let [a, b, _] = t[0];
        map.vertices.swap(a as usize, b as usize);
        assert!(map.inverted_triangles() > 0);
    }

    #[test]
    fn errors_say_what_is_wrong_with_the_skin() {
        let messages = [
            (SphereError::NotGenusZero { handles: 2 }, "skin has genus 2 (2 handles); spherical parameterization needs genus 0"),
            (SphereError::NotClosed { edge: [3, 7] }, "skin is not closed: edge 3-7 has a face on one side only; spherical parameterization needs a closed surface"),
            (SphereError::NotConnected { components: 3 }, "skin has 3 separate pieces; spherical parameterization needs one"),
            (SphereError::IndexOutOfRange { face: 4, index: 99, vertex_count: 10 }, "skin face 4 uses vertex 99, but there are only 10 vertices"),
        ];
        for (error, message) in messages {
            assert_eq!(error.to_string(), message);
        }
        let (p, _) = icosphere(0);
        let error = SphereMap::new(&p, &[], Progress::none()).unwrap_err();
        assert_eq!(error, SphereError::TooFewVertices { vertices: 12 });
    }

    #[test]
    fn cancelling_returns_cancelled() {
        let (p, t) = icosphere(2);
        let stop = |_: &str, _: f64| false;
        assert_eq!(
            SphereMap::new(&p, &t, Progress::new(&stop)).unwrap_err(),
            SphereError::Cancelled
        );
    }

    #[test]
    fn smallest_relative_area_of_the_icosphere_is_near_one() {
        let (p, t) = icosphere(2);
        let map = SphereMap::new(&p, &t, Progress::none()).unwrap();
        let smallest = map.smallest_relative_area();
        assert!(smallest > 0.7 && smallest <= 1.0, "{smallest}");
        assert!(map
            .vertices()
            .iter()
            .all(|v| (v.length() - 1.0).abs() < 1e-14));
    }
}
