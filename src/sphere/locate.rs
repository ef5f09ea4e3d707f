//! Point location on a spherical triangulation: a bounding volume hierarchy over the
//! geodesic triangles, exact containment tests, and the barycentric coordinates that invert
//! [`super::SphereMap::map`].

use super::geometry::orientation;
use glam::DVec3;

/// Faces per leaf.
const LEAF_SIZE: usize = 4;

#[derive(Debug, Clone)]
struct Node {
    min: DVec3,
    max: DVec3,
    /// Leaf: the range `first..first + count` of `order`. Inner node: `count == 0` and the
    /// children are `first` and `first + 1`.
    first: u32,
    count: u32,
}

/// An axis-aligned box hierarchy over the geodesic triangles of a sphere triangulation.
#[derive(Debug, Clone)]
pub(crate) struct TriangleLocator {
    nodes: Vec<Node>,
    order: Vec<u32>,
}

impl TriangleLocator {
    /// Builds the hierarchy over positively oriented geodesic triangles.
    pub fn new(sphere: &[DVec3], triangles: &[[u32; 3]]) -> TriangleLocator {
        let boxes: Vec<(DVec3, DVec3)> = triangles
            .iter()
            .map(|f| geodesic_triangle_box(f.map(|v| sphere[v as usize])))
            .collect();
        let centres: Vec<DVec3> = boxes.iter().map(|(lo, hi)| 0.5 * (*lo + *hi)).collect();
        let mut locator = TriangleLocator {
            nodes: Vec::with_capacity(2 * triangles.len() / LEAF_SIZE + 1),
            order: (0..triangles.len() as u32).collect(),
        };
        locator.nodes.push(Node {
            min: DVec3::ZERO,
            max: DVec3::ZERO,
            first: 0,
            count: 0,
        });
        locator.build(0, 0, triangles.len(), &boxes, &centres);
        locator
    }

    /// Fills node `node` with faces `order[start..end]`, splitting at the median centre along
    /// the widest axis (ties broken by face index, so the tree is deterministic).
    fn build(
        &mut self,
        node: usize,
        start: usize,
        end: usize,
        boxes: &[(DVec3, DVec3)],
        centres: &[DVec3],
    ) {
        let faces = &mut self.order[start..end];
        let (mut min, mut max) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
        let (mut centre_min, mut centre_max) = (min, max);
        for &f in faces.iter() {
            min = min.min(boxes[f as usize].0);
            max = max.max(boxes[f as usize].1);
            centre_min = centre_min.min(centres[f as usize]);
            centre_max = centre_max.max(centres[f as usize]);
        }
        self.nodes[node].min = min;
        self.nodes[node].max = max;
        if faces.len() <= LEAF_SIZE {
            self.nodes[node].first = start as u32;
            self.nodes[node].count = faces.len() as u32;
            return;
        }
        let extent = centre_max - centre_min;
        let axis = if extent.x >= extent.y && extent.x >= extent.z {
            0
        } else if extent.y >= extent.z {
            1
        } else {
            2
        };
        let middle = faces.len() / 2;
        faces.select_nth_unstable_by(middle, |&a, &b| {
            centres[a as usize][axis]
                .total_cmp(&centres[b as usize][axis])
                .then(a.cmp(&b))
        });
        let children = self.nodes.len();
        self.nodes[node].first = children as u32;
        self.nodes[node].count = 0;
        let empty = Node {
            min: DVec3::ZERO,
            max: DVec3::ZERO,
            first: 0,
            count: 0,
        };
        self.nodes.push(empty.clone());
        self.nodes.push(empty);
        self.build(children, start, start + middle, boxes, centres);
        self.build(children + 1, start + middle, end, boxes, centres);
    }

    /// The first face (in tree order) whose closed geodesic triangle contains the unit vector
    /// `p` under the exact orientation test.
    pub fn find(&self, sphere: &[DVec3], triangles: &[[u32; 3]], p: DVec3) -> Option<u32> {
        let mut stack = vec![0usize];
        while let Some(index) = stack.pop() {
            let node = &self.nodes[index];
            if p.cmplt(node.min).any() || p.cmpgt(node.max).any() {
                continue;
            }
            if node.count == 0 {
                stack.push(node.first as usize + 1);
                stack.push(node.first as usize);
                continue;
            }
            let leaf = &self.order[node.first as usize..(node.first + node.count) as usize];
            if let Some(&face) = leaf
                .iter()
                .find(|&&f| contains(triangles[f as usize].map(|v| sphere[v as usize]), p))
            {
                return Some(face);
            }
        }
        None
    }
}

/// A box around the geodesic triangle `a, b, c`: every point of it is `q / |q|` for `q` on
/// the chordal triangle, at most `1 - |q|` from `q`, and `|q| ≥ q·ĉ ≥ min(a·ĉ, b·ĉ, c·ĉ)` for
/// the unit centroid direction `ĉ` (tight for slivers too, unlike the distance to the chordal
/// plane). A small margin covers the rounding of the box itself.
fn geodesic_triangle_box([a, b, c]: [DVec3; 3]) -> (DVec3, DVec3) {
    let centre = (a + b + c).normalize_or_zero();
    let nearest = a.dot(centre).min(b.dot(centre)).min(c.dot(centre));
    let bulge = 1.0 - nearest.clamp(0.0, 1.0);
    let margin = DVec3::splat(bulge + 1e-12);
    (a.min(b).min(c) - margin, a.max(b).max(c) + margin)
}

/// Whether `p` lies in the closed geodesic triangle `a, b, c` (positively oriented), exactly.
fn contains([a, b, c]: [DVec3; 3], p: DVec3) -> bool {
    orientation(a, b, p) >= 0.0 && orientation(b, c, p) >= 0.0 && orientation(c, a, p) >= 0.0
}

/// Barycentric coordinates `λ` of the point of the geodesic triangle `a, b, c` in direction
/// `p`: `normalize(λ₀a + λ₁b + λ₂c) = p`, `λ ≥ 0`, `Σλ = 1`. Computed on the chordal plane
/// from edge vectors so tiny triangles keep their relative precision.
pub(crate) fn barycentric([a, b, c]: [DVec3; 3], p: DVec3) -> [f64; 3] {
    let (ab, ac) = (b - a, c - a);
    let normal = ab.cross(ac);
    // q = p·s on the chordal plane, s = (n·a)/(n·p); q - a = (p - a) + p (s - 1).
    let along = normal.dot(p);
    let offset = (p - a) + p * (normal.dot(a - p) / along);
    let squared = normal.length_squared();
    let lb = offset.cross(ac).dot(normal) / squared;
    let lc = ab.cross(offset).dot(normal) / squared;
    let weights =
        [1.0 - lb - lc, lb, lc].map(|w| if w.is_finite() { w.max(0.0) } else { 1.0 / 3.0 });
    let sum: f64 = weights.iter().sum();
    weights.map(|w| w / sum)
}

#[cfg(test)]
mod tests {
    use super::super::test_meshes::icosphere;
    use super::*;

    #[test]
    fn every_vertex_edge_midpoint_and_centre_is_found() {
        let (sphere, triangles) = icosphere(2);
        let locator = TriangleLocator::new(&sphere, &triangles);
        for (f, corners) in triangles.iter().enumerate() {
            let [a, b, c] = corners.map(|v| sphere[v as usize]);
            for p in [a, b, (a + b).normalize(), (a + b + c).normalize()] {
                let found = locator
                    .find(&sphere, &triangles, p)
                    .expect("every point of the sphere is covered");
                assert!(contains(
                    triangles[found as usize].map(|v| sphere[v as usize]),
                    p
                ));
            }
            let centre = (a + b + c).normalize();
            assert_eq!(locator.find(&sphere, &triangles, centre), Some(f as u32));
        }
    }

    #[test]
    fn barycentric_inverts_normalised_interpolation_on_tiny_triangles() {
        let a = DVec3::new(0.2, 0.9, -0.3).normalize();
        let (e1, e2) = (
            a.any_orthonormal_vector(),
            a.cross(a.any_orthonormal_vector()),
        );
        for size in [1e-1, 1e-4, 1e-7] {
            let b = (a + size * e1).normalize();
            let c = (a + size * (0.3 * e1 + e2)).normalize();
            let weights = [0.2, 0.5, 0.3];
            let p = (weights[0] * a + weights[1] * b + weights[2] * c).normalize();
            let found = barycentric([a, b, c], p);
            for k in 0..3 {
                assert!((found[k] - weights[k]).abs() < 1e-8, "{size}: {found:?}");
            }
        }
    }
}
