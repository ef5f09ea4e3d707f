//! Ray casting, closest points and inside tests against a triangle mesh.
//!
//! [`TriangleBvh`] takes its tree shape from the `obvhs` PLOC builder (f32 boxes), then
//! refits every node box in f64 from the triangles' own f64 corners and pads it by a
//! relative 1e-9 of the model's size. All queries walk that f64 tree, so f32 rounding never
//! reaches a result and no f64 hit can fall outside the boxes that lead to it. Closest-point
//! searches prune with f32 copies of its boxes, widened so that they never prune a box the
//! f64 test would keep ([`coarse_box`]): cheaper tests, the same exact results.
//!
//! - Rays: watertight test of Woop, Benthin and Wald (2013), see [`ray_triangle`].
//! - Closest points: Ericson's exact point-triangle method with best-first pruning.
//! - Inside test: generalized winding number, hierarchical (Barill et al. 2018).

pub(crate) mod closest_point_triangle;
mod closest_points;
mod coarse_box;
mod nearest_exit;
mod part_orientation;
mod ray_triangle;
mod solid;
mod winding_number;

use closest_point_triangle::{
    closest_point_weights, interpolate, is_degenerate, regular_closest_point_weights,
};
pub use closest_points::POINTS_PER_HINT_CHUNK;
use coarse_box::{CoarseBox, CoarseFrame};
use glam::{DVec3, Vec3A};
use obvhs::{aabb::Aabb, bvh2::builder::build_bvh2, BvhBuildParams};
use ray_triangle::{ShearedRay, TriangleCrossing};
pub use solid::{Solid, SolidError, WINDING_ERROR_BOUND};
use winding_number::{triangle_winding, FarField};

/// The point of the triangle `corners` nearest to `p` (Ericson's exact method), for the
/// contact test of cage faces ([`crate::repair::intersect`]).
pub(crate) fn closest_point_on_triangle(p: DVec3, corners: &[DVec3; 3]) -> DVec3 {
    interpolate(corners, closest_point_weights(p, corners))
}
/// The directions of the rays whose crossings decide inside tests on closed surfaces: one
/// along each axis both ways, tilted off the axes and diagonals that modelled characters line
/// their edges up with. A point takes the one towards the nearest side of the bounding box
/// (a function of the point alone: the same answer on every run and thread count).
const CROSSING_RAYS: [DVec3; 6] = [
    DVec3::new(0.939_692_6, 0.250_380_2, 0.232_937_7),
    DVec3::new(-0.939_692_6, -0.232_937_7, 0.250_380_2),
    DVec3::new(0.250_380_2, 0.939_692_6, 0.232_937_7),
    DVec3::new(-0.232_937_7, -0.939_692_6, 0.250_380_2),
    DVec3::new(0.250_380_2, 0.232_937_7, 0.939_692_6),
    DVec3::new(-0.232_937_7, 0.250_380_2, -0.939_692_6),
];

/// A crossing of a [`CROSSING_RAYS`] ray nearer than this (relative to the model's size) to the
/// ray's origin or to a triangle edge, or a ray within this sine of a triangle's plane, is
/// not counted on: the winding number answers instead.
const RELATIVE_CROSSING_MARGIN: f64 = 1e-7;

/// Box padding relative to the larger of the bounding-box diagonal and the largest
/// coordinate magnitude: far above f64 rounding in the slab tests, far below any feature.
const RELATIVE_BOX_PADDING: f64 = 1e-9;

/// Two crossings of one ray closer than this (relative to the model's size, measured along
/// the ray) and facing the same way are one crossing through a shared edge or vertex.
const RELATIVE_COINCIDENT_HIT: f64 = 1e-12;

/// What is wrong with a triangle mesh handed to [`TriangleBvh::new`].
#[derive(Debug, Clone, PartialEq)]
pub enum RaycastError {
    /// The mesh has no triangles.
    NoTriangles,
    /// A triangle corner names a vertex that does not exist.
    VertexIndexOutOfRange {
        triangle: usize,
        corner: usize,
        index: u32,
        vertex_count: usize,
    },
    /// A vertex used by a triangle has a NaN or infinite coordinate.
    NonFiniteVertex { vertex: usize, position: [f64; 3] },
    /// More triangles than a `u32` face index can name.
    TooManyTriangles { count: usize },
}

impl std::fmt::Display for RaycastError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RaycastError::NoTriangles => write!(f, "the mesh has no triangles to cast rays against"),
            RaycastError::VertexIndexOutOfRange { triangle, corner, index, vertex_count } => write!(
                f,
                "triangle {triangle} corner {corner} uses vertex {index}, but the mesh has only {vertex_count} vertices"
            ),
            RaycastError::NonFiniteVertex { vertex, position } => {
                write!(f, "vertex {vertex} has a non-finite position {position:?}")
            }
            RaycastError::TooManyTriangles { count } => {
                write!(f, "the mesh has {count} triangles, more than a 32-bit face index can name")
            }
        }
    }
}

impl std::error::Error for RaycastError {}

/// A ray's crossing with the surface.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RayHit {
    /// Ray parameter of the hit, in units of the ray direction's length.
    pub t: f64,
    /// Index of the triangle hit, into the triangles given to [`TriangleBvh::new`].
    pub face: u32,
    /// Weights of the triangle's three corners (in its own corner order), summing to 1.
    pub barycentric: [f64; 3],
    /// The hit point: the barycentric interpolation of the corners, so it lies on the triangle.
    pub point: DVec3,
    /// `dot(unit direction, unit face normal)` with the normal of the counter-clockwise corner
    /// order: > 0 when the ray leaves an outward-oriented surface, 0 for degenerate triangles.
    pub facing: f64,
}

/// The point of the surface nearest to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClosestPoint {
    pub point: DVec3,
    /// Index of the triangle the point lies on.
    pub face: u32,
    /// Weights of the triangle's three corners, summing to 1.
    pub barycentric: [f64; 3],
    /// Distance from the query point to `point`.
    pub distance: f64,
}

/// A bounding volume hierarchy over a triangle mesh, answering ray, closest-point and
/// inside queries in f64. Owns copies of the positions and triangles; `Send + Sync`, so one
/// tree serves any number of threads.
#[derive(Debug, Clone)]
pub struct TriangleBvh {
    positions: Vec<DVec3>,
    triangles: Vec<[u32; 3]>,
    /// Node 0 is the root; an inner node's children are `first` and `first + 1`.
    nodes: Vec<Node>,
    /// Far-field data of each node, for the hierarchical winding number.
    far_fields: Vec<FarField>,
    /// Triangle corners in leaf order: a leaf owns `first..first + count`.
    leaf_corners: Vec<[DVec3; 3]>,
    /// Face index of each entry of `leaf_corners`.
    leaf_faces: Vec<u32>,
    /// Whether each entry of `leaf_corners` is degenerate (a segment or a point to the
    /// closest-point method).
    leaf_degenerate: Vec<bool>,
    /// Frame of the coarse boxes below.
    frame: CoarseFrame,
    /// Coarse box of each node, for the pruning tests of closest-point queries.
    node_boxes: Vec<CoarseBox>,
    /// Coarse box of each entry of `leaf_corners`, likewise.
    entry_boxes: Vec<CoarseBox>,
    diagonal: f64,
    /// Size used for relative tolerances: max of diagonal and largest coordinate magnitude.
    scale: f64,
    /// The caller vouched that the triangles form a closed, edge-manifold, consistently
    /// oriented surface ([`Self::of_validated_closed_surface`]): inside tests may count ray crossings.
    closed: bool,
}

#[derive(Debug, Clone, Copy)]
struct Node {
    min: DVec3,
    max: DVec3,
    /// First child (inner node) or first entry of `leaf_corners` (leaf).
    first: u32,
    /// Number of triangles of a leaf; 0 for an inner node.
    count: u32,
}

/// Squared distance between the boxes `min..max` and `lower..upper` (0 when they overlap); a
/// point is the box `p..p`.
fn gap_squared(min: DVec3, max: DVec3, lower: DVec3, upper: DVec3) -> f64 {
    (min - upper)
        .max(lower - max)
        .max(DVec3::ZERO)
        .length_squared()
}

impl Node {
    fn is_leaf(&self) -> bool {
        self.count > 0
    }

    fn entries(&self) -> std::ops::Range<usize> {
        self.first as usize..(self.first + self.count) as usize
    }

    fn children(&self) -> [usize; 2] {
        [self.first as usize, self.first as usize + 1]
    }
}

impl TriangleBvh {
    /// Builds the tree over `triangles` (corner indices into `positions`). Every corner must
    /// name an existing vertex with finite coordinates; there must be at least one triangle.
    /// Degenerate triangles are accepted: rays never hit them, closest points treat them as
    /// segments or points. Vertices no triangle uses are ignored.
    pub fn new(positions: &[DVec3], triangles: &[[u32; 3]]) -> Result<TriangleBvh, RaycastError> {
        check_triangles(positions, triangles)?;
        Ok(TriangleBvh::of_checked_triangles(positions, triangles))
    }

    /// [`Self::new`] for triangles that passed `check_triangles`.
    fn of_checked_triangles(positions: &[DVec3], triangles: &[[u32; 3]]) -> TriangleBvh {
        let corners = |face: usize| triangles[face].map(|v| positions[v as usize]);
        let (nodes, leaf_faces) = build_tree_shape(triangles.len(), corners);
        TriangleBvh::of_shape(positions, triangles, nodes, leaf_faces)
    }

    /// The tree of the same triangles over other positions of their vertices (a deformed
    /// copy of the mesh, e.g. a mapped skin): it keeps this tree's shape and refits its boxes,
    /// several times faster than [`Self::new`]. Closest points and ray hits are exact as on
    /// a tree built anew from `positions` (only where two triangles tie may another one be
    /// named), winding numbers within the same error bound. Like a tree from [`Self::new`]
    /// (the moved surface may fold), its inside test takes the winding number, not counted
    /// ray crossings. Fails as [`Self::new`] does when a triangle names a vertex `positions`
    /// lacks or that is not finite.
    pub fn moved(&self, positions: &[DVec3]) -> Result<TriangleBvh, RaycastError> {
        check_triangles(positions, &self.triangles)?;
        // `of_shape` refits every box, so the old ones are simply overwritten.
        Ok(TriangleBvh::of_shape(
            positions,
            &self.triangles,
            self.nodes.clone(),
            self.leaf_faces.clone(),
        ))
    }

    /// The tree of checked triangles with the shape `nodes` over the leaf entries
    /// `leaf_faces`; the nodes' boxes are fitted here, whatever they held.
    fn of_shape(
        positions: &[DVec3],
        triangles: &[[u32; 3]],
        nodes: Vec<Node>,
        leaf_faces: Vec<u32>,
    ) -> TriangleBvh {
        let corners = |face: usize| triangles[face].map(|v| positions[v as usize]);
        let (lower, upper) = (0..triangles.len())
            .map(|face| bounds_of(&[corners(face)]))
            .fold(
                (DVec3::INFINITY, DVec3::NEG_INFINITY),
                |(lo, hi), (l, h)| (lo.min(l), hi.max(h)),
            );
        let diagonal = lower.distance(upper);
        let scale = diagonal
            .max(lower.abs().max_element())
            .max(upper.abs().max_element());
        let leaf_corners: Vec<[DVec3; 3]> = leaf_faces
            .iter()
            .map(|&face| corners(face as usize))
            .collect();
        let frame = CoarseFrame::of_box(lower, upper);
        let padding = RELATIVE_BOX_PADDING * scale;
        let mut bvh = TriangleBvh {
            positions: positions.to_vec(),
            triangles: triangles.to_vec(),
            far_fields: Vec::new(),
            nodes,
            leaf_degenerate: leaf_corners.iter().map(is_degenerate).collect(),
            frame,
            node_boxes: Vec::new(),
            // Padded like the leaf boxes: a computed closest point may round outside its
            // triangle's exact box, by up to a unit in the last place of the coordinates.
            entry_boxes: leaf_corners
                .iter()
                .map(|corners| {
                    let (min, max) = bounds_of(std::slice::from_ref(corners));
                    frame.box_of(min - DVec3::splat(padding), max + DVec3::splat(padding))
                })
                .collect(),
            leaf_corners,
            leaf_faces,
            diagonal,
            scale,
            closed: false,
        };
        bvh.refit_in_f64(padding);
        bvh.node_boxes = bvh
            .nodes
            .iter()
            .map(|node| frame.box_of(node.min, node.max))
            .collect();
        bvh
    }

    /// The tree of a validated [`crate::mesh::Mesh`]: its triangles are a closed,
    /// edge-manifold, consistently oriented surface over finite vertices, at least one and
    /// fewer than `u32::MAX`, so the checks of [`Self::new`] cannot fail. Its inside test
    /// then counts signed ray crossings, which on such a surface equal the exact winding
    /// number (an integer off the surface), so it answers as [`Self::contains`] does on any
    /// surface, only faster.
    pub(crate) fn of_validated_closed_surface(
        positions: &[DVec3],
        triangles: &[[u32; 3]],
    ) -> TriangleBvh {
        let mut bvh = TriangleBvh::of_checked_triangles(positions, triangles);
        bvh.closed = true;
        bvh
    }

    /// The positions given to [`TriangleBvh::new`].
    pub fn positions(&self) -> &[DVec3] {
        &self.positions
    }

    /// The triangles given to [`TriangleBvh::new`].
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The unit normal of triangle `face` (of its counter-clockwise corner order; zero for a
    /// degenerate triangle). Panics if `face` is out of range.
    pub fn face_normal(&self, face: u32) -> DVec3 {
        let [a, b, c] = self.triangles[face as usize].map(|v| self.positions[v as usize]);
        (b - a).cross(c - a).normalize_or_zero()
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Diagonal of the bounding box of the vertices the triangles use.
    pub fn diagonal(&self) -> f64 {
        self.diagonal
    }

    /// The first crossing of `origin + t * dir` with the surface for `t` in `(0, t_max]`.
    /// `dir` need not be unit length; `t` is in units of it. A ray through an edge or a
    /// vertex hits one of the triangles there (watertight). `None` for a miss, a zero or
    /// non-finite direction, or a non-finite origin. Among crossings at the same `t` (an
    /// edge), which triangle is reported is fixed by the tree, not by thread timing.
    pub fn first_hit(&self, origin: DVec3, dir: DVec3, t_max: f64) -> Option<RayHit> {
        let ray = prepared_ray(origin, dir)?;
        let mut best: Option<(usize, TriangleCrossing)> = None;
        self.walk_ray(&ray, t_max, |entry, corners| {
            let crossing = ray.cross(corners)?;
            let closer = best.is_none_or(|(_, b)| crossing.t < b.t);
            if crossing.t > 0.0 && crossing.t <= t_max && closer {
                best = Some((entry, crossing));
                return Some(crossing.t);
            }
            None
        });
        best.map(|(entry, crossing)| self.ray_hit(&ray, entry, crossing))
    }

    /// Every crossing of `origin + t * dir` with the surface for `t > 0`, sorted by `t`
    /// (then face). Where the ray passes through an edge or vertex, the coincident crossings
    /// that face the same way (same sign of `facing`) are reported once, so for a closed
    /// mesh the count is odd exactly when the origin is inside (barring a ray that runs
    /// within a triangle's plane). Empty for an invalid ray, as for [`Self::first_hit`].
    pub fn all_hits(&self, origin: DVec3, dir: DVec3) -> Vec<RayHit> {
        let Some(ray) = prepared_ray(origin, dir) else {
            return Vec::new();
        };
        let mut hits = Vec::new();
        self.walk_ray(&ray, f64::INFINITY, |entry, corners| {
            if let Some(crossing) = ray.cross(corners).filter(|c| c.t > 0.0) {
                hits.push(self.ray_hit(&ray, entry, crossing));
            }
            None
        });
        hits.sort_by(|a, b| a.t.total_cmp(&b.t).then(a.face.cmp(&b.face)));
        let tolerance = RELATIVE_COINCIDENT_HIT * self.scale / dir.length();
        hits.dedup_by(|later, kept| {
            later.t - kept.t <= tolerance && (later.facing > 0.0) == (kept.facing > 0.0)
        });
        hits
    }

    /// The point of the surface nearest to `p` (exact, Ericson's method per triangle).
    /// `None` only when `p` is not finite. Ties go to the first triangle met by the fixed
    /// traversal order.
    pub fn closest_point(&self, p: DVec3) -> Option<ClosestPoint> {
        self.closest_point_within(p, f64::INFINITY)
    }

    /// Like [`Self::closest_point`], but `None` when no surface point is within
    /// `max_distance` of `p` (a bound on the search, which also makes it faster).
    pub fn closest_point_within(&self, p: DVec3, max_distance: f64) -> Option<ClosestPoint> {
        if !p.is_finite() || max_distance.is_nan() || max_distance < 0.0 {
            return None;
        }
        let (entry, barycentric, _) = self.closest_entry(p, max_distance * max_distance, None)?;
        Some(self.closest_at(p, entry, barycentric))
    }

    /// The leaf entry nearest to `p` within squared distance `limit`, its weights and squared
    /// distance; `hint` (an entry) seeds the bound.
    fn closest_entry(
        &self,
        p: DVec3,
        limit: f64,
        hint: Option<usize>,
    ) -> Option<(usize, [f64; 3], f64)> {
        let q = self.frame.point(p);
        let mut best: Option<(usize, [f64; 3], f64)> = hint
            .and_then(|entry| self.entry_within(p, q, entry, limit))
            .filter(|&(_, _, distance)| distance <= limit);
        let mut bound = best.map_or(limit, |(_, _, d)| d);
        let mut stack: Vec<(usize, f32)> = Vec::with_capacity(64);
        stack.push((0, self.node_boxes[0].gap_squared(q, q)));
        while let Some((index, box_gap)) = stack.pop() {
            if self.frame.exceeds(box_gap, bound) {
                continue;
            }
            let node = self.nodes[index];
            if node.is_leaf() {
                for entry in node.entries() {
                    let Some(found) = self.entry_within(p, q, entry, bound) else {
                        continue;
                    };
                    if found.2 <= limit && best.is_none_or(|(_, _, d)| found.2 < d) {
                        best = Some(found);
                        bound = found.2;
                    }
                }
                continue;
            }
            let [near, far] = node
                .children()
                .map(|child| (child, self.node_boxes[child].gap_squared(q, q)));
            let (near, far) = if near.1 <= far.1 {
                (near, far)
            } else {
                (far, near)
            };
            stack.push(far);
            stack.push(near);
        }
        best
    }

    /// The closest point of leaf entry `entry` to `p` (entry, corner weights, squared
    /// distance), or `None` when the entry's box is already farther than squared distance
    /// `bound` (so the triangle is too); `q` is `p` in the coarse frame.
    #[inline(always)]
    fn entry_within(
        &self,
        p: DVec3,
        q: Vec3A,
        entry: usize,
        bound: f64,
    ) -> Option<(usize, [f64; 3], f64)> {
        if self
            .frame
            .exceeds(self.entry_boxes[entry].gap_squared(q, q), bound)
        {
            return None;
        }
        let corners = &self.leaf_corners[entry];
        let weights = if self.leaf_degenerate[entry] {
            closest_point_weights(p, corners)
        } else {
            regular_closest_point_weights(p, corners)
        };
        Some((
            entry,
            weights,
            p.distance_squared(interpolate(corners, weights)),
        ))
    }

    fn closest_at(&self, p: DVec3, entry: usize, barycentric: [f64; 3]) -> ClosestPoint {
        let point = interpolate(&self.leaf_corners[entry], barycentric);
        ClosestPoint {
            point,
            face: self.leaf_faces[entry],
            barycentric,
            distance: p.distance(point),
        }
    }

    /// Generalized winding number of the surface at `p`: about ±1 inside a closed mesh
    /// (+1 when its triangles are counter-clockwise seen from outside), about 0 outside,
    /// fractional near holes. Triangles near `p` contribute their exact solid angle, BVH nodes
    /// farther than twice their radius a second-order expansion (Barill et al. 2018); the
    /// error against the exact sum stays below [`WINDING_ERROR_BOUND`].
    pub fn winding_number(&self, p: DVec3) -> f64 {
        let mut total = 0.0;
        let mut stack: Vec<usize> = Vec::with_capacity(64);
        stack.push(0);
        while let Some(index) = stack.pop() {
            let far_field = &self.far_fields[index];
            let node = self.nodes[index];
            if far_field.is_far_from(p) {
                total += far_field.winding(p);
            } else if node.is_leaf() {
                total += node
                    .entries()
                    .map(|entry| triangle_winding(p, &self.leaf_corners[entry]))
                    .sum::<f64>();
            } else {
                stack.extend(node.children());
            }
        }
        total
    }

    /// True when `p` is inside the surface: `|winding number| >= 0.5`, whichever way the
    /// mesh is oriented. Robust for points not within a tiny distance of the surface; on the
    /// surface itself the answer is either. Non-finite points are outside.
    ///
    /// On a closed surface ([`Self::of_validated_closed_surface`]) the exact winding number off the
    /// surface is the integer count of signed crossings along any ray, and the hierarchical
    /// one is within [`WINDING_ERROR_BOUND`] of it, so both give the same answer; the count
    /// is taken along one fixed ray, and where that ray passes near an edge, grazes a
    /// triangle or starts on the surface the winding number decides.
    pub fn contains(&self, p: DVec3) -> bool {
        if !p.is_finite() {
            return false;
        }
        let crossings = self.closed.then(|| self.signed_crossings(p)).flatten();
        match crossings {
            Some(count) => count != 0,
            None => self.winding_number(p).abs() >= 0.5,
        }
    }

    /// Crossings of the ray from `p` towards the nearest side of the bounding box (one of
    /// [`CROSSING_RAYS`]) leaving the surface (along its normals) minus those entering it, or `None` when a crossing is too close to an edge,
    /// to `p` or to the triangle's plane for the count to be trusted.
    fn signed_crossings(&self, p: DVec3) -> Option<i64> {
        let root = &self.nodes[0];
        let gaps = [
            root.max.x - p.x,
            p.x - root.min.x,
            root.max.y - p.y,
            p.y - root.min.y,
            root.max.z - p.z,
            p.z - root.min.z,
        ];
        let nearest_side = (0..6).fold(0, |best, k| if gaps[k] < gaps[best] { k } else { best });
        let direction = CROSSING_RAYS[nearest_side];
        let ray = prepared_ray(p, direction)?;
        let near = RELATIVE_CROSSING_MARGIN * self.scale;
        let mut count = 0i64;
        let mut trusted = true;
        self.walk_ray(&ray, f64::INFINITY, |_, corners| {
            let crossing = ray.cross(corners).filter(|c| c.t > -near)?;
            let normal = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
            let facing = direction.dot(normal);
            // Corner k's weight times the triangle's height over the opposite edge.
            let edge_distance = (0..3)
                .map(|k| {
                    let opposite = corners[(k + 1) % 3].distance(corners[(k + 2) % 3]);
                    crossing.barycentric[k] * normal.length() / opposite
                })
                .fold(f64::INFINITY, f64::min);
            if crossing.t <= near
                || edge_distance.is_nan()
                || edge_distance <= near
                || facing.abs() <= RELATIVE_CROSSING_MARGIN * normal.length()
            {
                trusted = false;
            }
            count += if facing > 0.0 { 1 } else { -1 };
            None
        });
        trusted.then_some(count)
    }

    /// Walks the nodes the ray enters within `[0, limit]`, nearer child first, calling
    /// `visit(entry, corners)` for each triangle of the leaves reached; when `visit` returns a
    /// smaller limit, farther nodes are skipped.
    fn walk_ray(
        &self,
        ray: &ShearedRay,
        mut limit: f64,
        mut visit: impl FnMut(usize, &[DVec3; 3]) -> Option<f64>,
    ) {
        let root = &self.nodes[0];
        let Some(root_entry) = ray.enters_box(root.min, root.max, limit) else {
            return;
        };
        let mut stack: Vec<(usize, f64)> = Vec::with_capacity(64);
        stack.push((0, root_entry));
        while let Some((index, entry_t)) = stack.pop() {
            if entry_t > limit {
                continue;
            }
            let node = self.nodes[index];
            if node.is_leaf() {
                for entry in node.entries() {
                    if let Some(new_limit) = visit(entry, &self.leaf_corners[entry]) {
                        limit = limit.min(new_limit);
                    }
                }
                continue;
            }
            let [first, second] = node.children().map(|child| {
                let box_ = &self.nodes[child];
                (child, ray.enters_box(box_.min, box_.max, limit))
            });
            match (first, second) {
                ((a, Some(ta)), (b, Some(tb))) => {
                    let (near, far) = if ta <= tb {
                        ((a, ta), (b, tb))
                    } else {
                        ((b, tb), (a, ta))
                    };
                    stack.push(far);
                    stack.push(near);
                }
                ((a, Some(ta)), (_, None)) | ((_, None), (a, Some(ta))) => stack.push((a, ta)),
                _ => {}
            }
        }
    }

    fn ray_hit(&self, ray: &ShearedRay, entry: usize, crossing: TriangleCrossing) -> RayHit {
        let corners = &self.leaf_corners[entry];
        let normal = (corners[1] - corners[0])
            .cross(corners[2] - corners[0])
            .normalize_or_zero();
        RayHit {
            t: crossing.t,
            face: self.leaf_faces[entry],
            barycentric: crossing.barycentric,
            point: interpolate(corners, crossing.barycentric),
            facing: ray.direction.normalize().dot(normal),
        }
    }

    /// Replaces the f32 boxes of the builder by f64 boxes of the leaves' triangles (padded by
    /// `padding`) and computes each node's far-field data, children before parents.
    fn refit_in_f64(&mut self, padding: f64) {
        self.far_fields = vec![FarField::EMPTY; self.nodes.len()];
        for index in self.parents_first_order().into_iter().rev() {
            let node = self.nodes[index];
            let (min, max, far_field) = if node.is_leaf() {
                let corners = &self.leaf_corners[node.entries()];
                let (min, max) = bounds_of(corners);
                (min, max, FarField::of_triangles(corners, min, max))
            } else {
                let [a, b] = node.children();
                let (left, right) = (self.nodes[a], self.nodes[b]);
                let (min, max) = (left.min.min(right.min), left.max.max(right.max));
                (
                    min,
                    max,
                    FarField::merge(&self.far_fields[a], &self.far_fields[b], min, max),
                )
            };
            // Children are already padded; pad leaves only so padding does not grow per level.
            let pad = if node.is_leaf() { padding } else { 0.0 };
            self.nodes[index].min = min - DVec3::splat(pad);
            self.nodes[index].max = max + DVec3::splat(pad);
            self.far_fields[index] = far_field;
        }
    }

    /// Node indices reachable from the root, each parent before its children.
    fn parents_first_order(&self) -> Vec<usize> {
        let mut order = Vec::with_capacity(self.nodes.len());
        let mut stack = vec![0];
        while let Some(index) = stack.pop() {
            order.push(index);
            if !self.nodes[index].is_leaf() {
                stack.extend(self.nodes[index].children());
            }
        }
        order
    }
}

/// The ray, or `None` when its origin or direction is not finite or the direction is zero.
fn prepared_ray(origin: DVec3, dir: DVec3) -> Option<ShearedRay> {
    (origin.is_finite() && dir.is_finite() && dir != DVec3::ZERO)
        .then(|| ShearedRay::new(origin, dir))
}

/// The corner positions of every triangle, after checking indices and coordinates.
pub(crate) fn triangle_corners(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
) -> Result<Vec<[DVec3; 3]>, RaycastError> {
    check_triangles(positions, triangles)?;
    Ok(triangles
        .iter()
        .map(|t| t.map(|v| positions[v as usize]))
        .collect())
}

/// There is a triangle, not too many, and every corner names a vertex with finite coordinates.
fn check_triangles(positions: &[DVec3], triangles: &[[u32; 3]]) -> Result<(), RaycastError> {
    if triangles.is_empty() {
        return Err(RaycastError::NoTriangles);
    }
    if u32::try_from(triangles.len()).is_err() {
        return Err(RaycastError::TooManyTriangles {
            count: triangles.len(),
        });
    }
    let vertex_count = positions.len();
    for (triangle, indices) in triangles.iter().enumerate() {
        for (corner, &index) in indices.iter().enumerate() {
            let position =
                *positions
                    .get(index as usize)
                    .ok_or(RaycastError::VertexIndexOutOfRange {
                        triangle,
                        corner,
                        index,
                        vertex_count,
                    })?;
            if !position.is_finite() {
                return Err(RaycastError::NonFiniteVertex {
                    vertex: index as usize,
                    position: position.to_array(),
                });
            }
        }
    }
    Ok(())
}

/// Component-wise bounds of a non-empty set of triangles.
fn bounds_of(corners: &[[DVec3; 3]]) -> (DVec3, DVec3) {
    corners
        .iter()
        .flatten()
        .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &c| {
            (lo.min(c), hi.max(c))
        })
}

/// The tree shape from the obvhs PLOC builder over the triangles with these corners: nodes
/// (boxes still to be refitted in f64) and the face index of each leaf entry.
fn build_tree_shape(
    triangle_count: usize,
    corners: impl Fn(usize) -> [DVec3; 3],
) -> (Vec<Node>, Vec<u32>) {
    let boxes: Vec<Aabb> = (0..triangle_count)
        .map(|face| {
            let (min, max) = bounds_of(&[corners(face)]);
            Aabb::new(min.as_vec3a(), max.as_vec3a())
        })
        .collect();
    let bvh = build_bvh2(
        &boxes,
        BvhBuildParams::fast_build(),
        &mut std::time::Duration::default(),
    );
    let nodes = bvh
        .nodes
        .iter()
        .map(|node| Node {
            min: DVec3::ZERO,
            max: DVec3::ZERO,
            first: node.first_index,
            count: node.prim_count,
        })
        .collect();
    (nodes, bvh.primitive_indices)
}

#[cfg(test)]
mod tests;
