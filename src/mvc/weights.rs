//! The per-point mean value weight kernel for closed triangle cages.
//!
//! Follows Ju, Schaefer & Warren 2005, "Mean value coordinates for closed triangular
//! meshes" (SIGGRAPH), Figure 3 pseudocode, with these changes, each for accuracy:
//!
//! * Per point, the distances `d_i = |v_i - x|`, unit vectors `u_i` and inverse distances
//!   are computed once per cage vertex, and the arc length `theta` of every cage edge once
//!   per edge (`theta = atan2(|u_a x u_b|, u_a . u_b)`, accurate at 0 and pi, evaluated by
//!   [`angle_over_sine`]'s branch-free polynomial to a few ulps), not once per triangle
//!   corner. Points go through the kernel [`LANES`] at a time, one per SIMD lane.
//! * The general case uses the paper's vector form of the same weights (its Section 3.2):
//!   `lambda_i = (n_i . m) / (n_i . u_i)` with the mean vector `m = sum_k theta_k n_k / 2`,
//!   written as `m2 . c_i / det` with `c_i = u_{i+1} x u_{i-1}`, `m2 = sum_k theta_k c_k /
//!   |c_k|` and `det = det[u_0, u_1, u_2]`. It equals the pseudocode's
//!   `(theta_i - c_{i+1} theta_{i-1} - c_{i-1} theta_{i+1}) / (sin theta_{i+1} s_{i-1})`
//!   (`n_{i+1} . n_i = -c_{i-1}`, `sin theta_{i+1} s_{i-1} = det / sin theta_i`) without a
//!   trigonometric call per triangle. The factor 1/2 common to all triangles is dropped.
//! * Ju's on-face test `pi - h < eps` is not used as is: above a face interior at height
//!   `delta` the half perimeter deficit `pi - h` shrinks like `delta^2`, so the test either
//!   snaps points as far as `sqrt(eps)` edge lengths away (error up to `sqrt(eps)`) or never
//!   fires above rounding. One rule says instead whether a point is on the surface: when
//!   the plane of a triangle passes within [`FACE_SNAP_TOLERANCE`](super::FACE_SNAP_TOLERANCE)
//!   times the cage diagonal of the point, the point's closest point on the closed
//!   triangle (inside, on an edge or at a corner) is found; if that is as close, the point
//!   snaps to it and gets its barycentrics, else the point is in the plane outside the
//!   triangle, which is skipped (Ju's `|s_i| <= eps, continue`): its exact contribution
//!   tends to zero linearly with the distance to the plane. A plane test with a projection
//!   test alone is not an on-surface test: next to an edge whose projection falls just
//!   outside both faces it skipped both faces and gave weights wrong by up to 45.
//! * When the spherical triangle is flattened (a corner angle sine `s_i` below 1e-3, the
//!   point near the triangle's plane) and the point is outside the triangle, the numerator
//!   of the general formula is a difference of nearly equal terms and loses accuracy like
//!   `1 / s_i`. There the weights are computed from an exact rearrangement of Ju's formula
//!   in which the small quantity `sin(h - theta_j)` (largest arc `theta_j`) is obtained from
//!   `det^2 = 4 sin h prod_k sin(h - theta_k)` and factors out of every term (see
//!   [`outside_plane_weights`]), so the contribution is accurate to rounding and goes
//!   continuously to zero on the plane. When the point is above the triangle's inside
//!   instead (`sin h` small), the general formula is accurate: its error is a factor common
//!   to the triangle's three weights.
//! * A point within [`VERTEX_SNAP_TOLERANCE`](super::VERTEX_SNAP_TOLERANCE) times the cage
//!   diagonal of a vertex gets that vertex's weight 1; on an edge the snapped face gives the
//!   linear interpolation of the edge's two vertices.
//!
//! The weights are normalised by their sum, computed sequentially in vertex order; the
//! result depends only on the cage and the point, never on threads.

use super::cage::{KernelTriangle, MvcCage, TRIANGLE_BLOCK};
use super::MvcError;
use crate::raycast::closest_point_triangle::{closest_point_weights, interpolate};
use glam::DVec3;
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, FRAC_PI_8, PI};

/// Points evaluated together, one per SIMD lane. Lanes never interact, so a point's
/// weights are the same bits whichever points share its group.
pub(crate) const LANES: usize = 4;
type Lanes = [f64; LANES];

/// A spherical triangle whose smallest corner angle sine is below this counts as flattened.
const FLATTENED_SINE: f64 = 1e-3;
/// A triangle whose plane passes within this fraction of the face tolerance of a point
/// that is not on it is skipped: the point is then at least a thousand times farther from
/// the triangle than from its plane, so the triangle's spherical image, and with it the
/// contribution the skip drops, is a sliver narrower than a thousandth of a radian.
const SKIP_HEIGHT: f64 = 1e-3;
/// The flattened-outside formula is used only when `sin h` and the two other
/// `sin(h - theta_k)` exceed this fraction of the largest arc (they divide).
const OUTSIDE_FORMULA_FLOOR: f64 = 1e-3;

/// One value per lane, each computed by `f(lane)`: written this way, one operation across
/// all lanes at a time, the compiler turns each into one vector instruction.
#[inline(always)]
fn lanes(f: impl FnMut(usize) -> f64) -> Lanes {
    std::array::from_fn(f)
}

/// What the kernel knows about one cage vertex, for each lane's point `x`.
#[derive(Debug, Clone, Copy, Default)]
struct VertexLanes {
    /// `(v - x) / |v - x|`, by coordinate.
    unit: [Lanes; 3],
    /// `1 / |v - x|`.
    inverse_distance: Lanes,
}

/// What the kernel knows about one cage edge `[a, b]`, for each lane's point.
#[derive(Debug, Clone, Copy, Default)]
struct EdgeLanes {
    /// `u_a x u_b`, by coordinate.
    cross: [Lanes; 3],
    /// `|u_a x u_b| = sin theta`.
    sine: Lanes,
    /// `theta / max(sin theta, MIN_POSITIVE)`, `theta` the arc between `u_a` and `u_b`.
    angle_over_sine: Lanes,
}

/// Reusable buffers of the kernel, sized for one cage. One per thread.
#[derive(Debug, Clone, Default)]
pub struct MvcScratch {
    vertices: Vec<VertexLanes>,
    edges: Vec<EdgeLanes>,
    sums: Vec<Lanes>,
}

impl MvcScratch {
    /// Buffers sized for `cage`.
    pub fn new(cage: &MvcCage) -> Self {
        let mut scratch = MvcScratch::default();
        scratch.fit(cage);
        scratch
    }

    fn fit(&mut self, cage: &MvcCage) {
        self.vertices
            .resize(cage.vertex_count(), VertexLanes::default());
        self.edges.resize(cage.edge_count(), EdgeLanes::default());
        self.sums.resize(cage.vertex_count(), [0.0; LANES]);
    }
}

/// Where a lane's point stands once a vertex or a face has captured it.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Capture {
    Free,
    Vertex(usize),
    Face {
        corners: [u32; 3],
        barycentric: [f64; 3],
    },
}

/// How a flattened triangle takes part in the weights of one point.
enum Flattened {
    /// The point is on the triangle: its barycentric coordinates are the weights.
    OnFace([f64; 3]),
    /// The point is in the triangle's plane, outside it: no contribution.
    Skip,
    /// The contribution `2 lambda_i` to the corners (before dividing by `d_i`).
    Weights([f64; 3]),
    /// The general formula is accurate here.
    General,
}

impl MvcCage {
    /// Writes the normalised mean value weights of `point` (one per cage vertex, summing to
    /// 1, negative outside the cage or at reflex parts) into `weights`.
    ///
    /// `weights` must hold [`MvcCage::vertex_count`] values. Errors:
    /// [`MvcError::OutputLengthMismatch`], [`MvcError::NonFinitePoint`] and
    /// [`MvcError::WeightsUndefined`] (both with index 0). The kernel evaluates four
    /// points at once, so for many points [`MvcCage::weights_for_points`] is much faster.
    pub fn weights(
        &self,
        point: DVec3,
        scratch: &mut MvcScratch,
        weights: &mut [f64],
    ) -> Result<(), MvcError> {
        if weights.len() != self.vertex_count() {
            return Err(MvcError::OutputLengthMismatch {
                expected: self.vertex_count(),
                actual: weights.len(),
            });
        }
        if !point.is_finite() {
            return Err(MvcError::NonFinitePoint { index: 0 });
        }
        match self.fill_group(&[point], scratch, weights) {
            0 => Ok(()),
            _ => Err(MvcError::WeightsUndefined { index: 0 }),
        }
    }

    /// [`MvcCage::weights`] for many points: `rows` (`points.len() * vertex_count` values)
    /// receives their weight rows one after the other, the same bits as one call per
    /// point, up to four times faster. Errors: [`MvcError::OutputLengthMismatch`], and
    /// [`MvcError::NonFinitePoint`] / [`MvcError::WeightsUndefined`] with the lowest index
    /// (`rows` is then partly written).
    pub fn weights_for_points(
        &self,
        points: &[DVec3],
        scratch: &mut MvcScratch,
        rows: &mut [f64],
    ) -> Result<(), MvcError> {
        let expected = points.len() * self.vertex_count();
        if rows.len() != expected {
            return Err(MvcError::OutputLengthMismatch {
                expected,
                actual: rows.len(),
            });
        }
        if let Some(index) = points.iter().position(|p| !p.is_finite()) {
            return Err(MvcError::NonFinitePoint { index });
        }
        let group_rows = rows.chunks_mut(LANES * self.vertex_count().max(1));
        for (group, (points, rows)) in points.chunks(LANES).zip(group_rows).enumerate() {
            let undefined = self.fill_group(points, scratch, rows);
            if undefined != 0 {
                return Err(MvcError::WeightsUndefined {
                    index: group * LANES + undefined.trailing_zeros() as usize,
                });
            }
        }
        Ok(())
    }

    /// The kernel for up to [`LANES`] finite points at once: writes their weight rows one
    /// after the other into `rows` (`points.len() * vertex_count` values). Returns a bit
    /// mask of the points whose weights are undefined (sum zero or not finite).
    pub(crate) fn fill_group<W: RowWeight>(
        &self,
        points: &[DVec3],
        scratch: &mut MvcScratch,
        rows: &mut [W],
    ) -> u32 {
        debug_assert!((1..=LANES).contains(&points.len()));
        debug_assert_eq!(rows.len(), points.len() * self.vertex_count());
        let x: [DVec3; LANES] = std::array::from_fn(|l| points[l.min(points.len() - 1)]);
        scratch.fit(self);
        let mut capture = [Capture::Free; LANES];
        self.accumulate(&x, scratch, &mut capture);
        let mut undefined = 0;
        for (lane, row) in rows.chunks_exact_mut(self.vertex_count()).enumerate() {
            if !write_row(capture[lane], &scratch.sums, lane, row) {
                undefined |= 1 << lane;
            }
        }
        undefined
    }

    /// The hot loops, run as the AVX2 build when the CPU has it (checked at run time). Both
    /// builds perform the same IEEE operations in the same order (no fused multiply-adds),
    /// so they give the same bits. (An AVX-512 build measured 25% faster still, but needs
    /// Rust 1.89 for the `avx512f` target feature, above the crate's `rust-version`.)
    fn accumulate(
        &self,
        x: &[DVec3; LANES],
        scratch: &mut MvcScratch,
        capture: &mut [Capture; LANES],
    ) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            unsafe { self.accumulate_avx2(x, scratch, capture) };
            return;
        }
        self.accumulate_portable(x, scratch, capture);
    }

    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn accumulate_avx2(
        &self,
        x: &[DVec3; LANES],
        scratch: &mut MvcScratch,
        capture: &mut [Capture; LANES],
    ) {
        self.accumulate_portable(x, scratch, capture);
    }

    #[inline(always)]
    fn accumulate_portable(
        &self,
        x: &[DVec3; LANES],
        scratch: &mut MvcScratch,
        capture: &mut [Capture; LANES],
    ) {
        self.view_vertices(x, &mut scratch.vertices, capture);
        for sum in scratch.sums.iter_mut() {
            *sum = [0.0; LANES];
        }
        // Edges are numbered by first use, so each block of triangles first views the edges
        // it introduces; they are still in the L1 cache when the block (and, on strip-like
        // cages, the next ring) reads them.
        let mut viewed = 0;
        for (triangles, &frontier) in self
            .kernel_triangles
            .chunks(TRIANGLE_BLOCK)
            .zip(&self.edge_frontier)
        {
            let frontier = frontier as usize;
            view_edges(
                self,
                viewed..frontier,
                x,
                &scratch.vertices,
                &mut scratch.edges,
            );
            viewed = frontier;
            for triangle in triangles {
                self.accumulate_triangle(triangle, x, scratch, capture);
            }
        }
    }

    /// Unit vectors and inverse distances; captures lanes whose point is on a vertex.
    #[inline(always)]
    fn view_vertices(
        &self,
        x: &[DVec3; LANES],
        views: &mut [VertexLanes],
        capture: &mut [Capture; LANES],
    ) {
        let lane_x = lanes(|lane| x[lane].x);
        let lane_y = lanes(|lane| x[lane].y);
        let lane_z = lanes(|lane| x[lane].z);
        for (index, (view, position)) in views.iter_mut().zip(&self.positions).enumerate() {
            let dx = lanes(|lane| position.x - lane_x[lane]);
            let dy = lanes(|lane| position.y - lane_y[lane]);
            let dz = lanes(|lane| position.z - lane_z[lane]);
            let distance = lanes(|lane| {
                (dx[lane] * dx[lane] + dy[lane] * dy[lane] + dz[lane] * dz[lane]).sqrt()
            });
            let inverse_distance = lanes(|lane| 1.0 / distance[lane]);
            view.unit[0] = lanes(|lane| dx[lane] * inverse_distance[lane]);
            view.unit[1] = lanes(|lane| dy[lane] * inverse_distance[lane]);
            view.unit[2] = lanes(|lane| dz[lane] * inverse_distance[lane]);
            view.inverse_distance = inverse_distance;
            if distance.iter().any(|&d| d <= self.vertex_tolerance) {
                self.capture_by_vertex(index, &distance, capture);
            }
        }
    }

    #[cold]
    fn capture_by_vertex(&self, index: usize, distance: &Lanes, capture: &mut [Capture; LANES]) {
        for lane in 0..LANES {
            if distance[lane] <= self.vertex_tolerance
                && self.referenced[index]
                && capture[lane] == Capture::Free
            {
                capture[lane] = Capture::Vertex(index);
            }
        }
    }

    /// Adds one triangle's contribution `2 lambda_k / d_k` to its corners' sums, lane by
    /// lane, with the general formula; flattened lanes go through [`Self::flattened_triangle`].
    #[inline(always)]
    fn accumulate_triangle(
        &self,
        triangle: &KernelTriangle,
        x: &[DVec3; LANES],
        scratch: &mut MvcScratch,
        capture: &mut [Capture; LANES],
    ) {
        let edge = triangle.edges.map(|e| &scratch.edges[e as usize]);
        let corner = triangle.corners.map(|c| &scratch.vertices[c as usize]);
        let mut contribution = [[0.0; LANES]; 3];
        let mut flattened = [false; LANES];
        for lane in 0..LANES {
            let cross = [0, 1, 2].map(|k| {
                DVec3::new(
                    edge[k].cross[0][lane],
                    edge[k].cross[1][lane],
                    edge[k].cross[2][lane],
                )
            });
            let sine = [0, 1, 2].map(|k| edge[k].sine[lane]);
            let unit = DVec3::new(
                corner[0].unit[0][lane],
                corner[0].unit[1][lane],
                corner[0].unit[2][lane],
            );
            // det[u_0, u_1, u_2] up to the sign of the triangle's walk along edge 0.
            let det = unit.dot(cross[0]);
            let bound = FLATTENED_SINE
                * (sine[0] * sine[1])
                    .max(sine[1] * sine[2])
                    .max(sine[2] * sine[0]);
            // Negated so that a NaN determinant (degenerate lanes) also takes the careful path.
            #[allow(clippy::neg_cmp_op_on_partial_ord)]
            let flat = !(det.abs() > bound);
            flattened[lane] = flat;
            let twice_mean = cross[0] * (triangle.edge_sign[0] * edge[0].angle_over_sine[lane])
                + cross[1] * (triangle.edge_sign[1] * edge[1].angle_over_sine[lane])
                + cross[2] * (triangle.edge_sign[2] * edge[2].angle_over_sine[lane]);
            let inverse_det = 1.0 / det;
            for (k, corner_contribution) in contribution.iter_mut().enumerate() {
                corner_contribution[lane] = triangle.corner_sign[k]
                    * twice_mean.dot(cross[k])
                    * inverse_det
                    * corner[k].inverse_distance[lane];
            }
        }
        if flattened.iter().any(|&f| f) {
            let inverse_distance = corner.map(|c| c.inverse_distance);
            let angle_over_sine = edge.map(|e| e.angle_over_sine);
            let sine = edge.map(|e| e.sine);
            self.flattened_lanes(
                triangle,
                x,
                &flattened,
                &inverse_distance,
                &angle_over_sine,
                &sine,
                &mut contribution,
                capture,
            );
        }
        for (corner, corner_contribution) in triangle.corners.iter().zip(&contribution) {
            let sum = &mut scratch.sums[*corner as usize];
            for lane in 0..LANES {
                sum[lane] += corner_contribution[lane];
            }
        }
    }

    /// Replaces the general formula's contribution for flattened lanes of free points.
    #[cold]
    #[allow(clippy::too_many_arguments)]
    fn flattened_lanes(
        &self,
        triangle: &KernelTriangle,
        x: &[DVec3; LANES],
        flattened: &[bool; LANES],
        inverse_distance: &[Lanes; 3],
        angle_over_sine: &[Lanes; 3],
        sine: &[Lanes; 3],
        contribution: &mut [Lanes; 3],
        capture: &mut [Capture; LANES],
    ) {
        for lane in 0..LANES {
            if !flattened[lane] || capture[lane] != Capture::Free {
                continue;
            }
            let lane_sine = [0, 1, 2].map(|k| sine[k][lane]);
            let angle =
                [0, 1, 2].map(|k| angle_over_sine[k][lane] * lane_sine[k].max(f64::MIN_POSITIVE));
            let lane_inverse_distance = [0, 1, 2].map(|k| inverse_distance[k][lane]);
            match self.flattened_triangle(
                triangle,
                x[lane],
                &lane_inverse_distance,
                angle,
                lane_sine,
            ) {
                Flattened::OnFace(barycentric) => {
                    capture[lane] = Capture::Face {
                        corners: triangle.corners,
                        barycentric,
                    }
                }
                Flattened::Skip => (0..3).for_each(|k| contribution[k][lane] = 0.0),
                Flattened::Weights(twice_lambda) => (0..3).for_each(|k| {
                    contribution[k][lane] = twice_lambda[k] * lane_inverse_distance[k]
                }),
                Flattened::General => {}
            }
        }
    }

    /// The rare branch for a triangle whose spherical image is flattened: snap to it, skip
    /// it, or use the accurate outside formula; else keep the general formula.
    fn flattened_triangle(
        &self,
        triangle: &KernelTriangle,
        point: DVec3,
        inverse_distance: &[f64; 3],
        angle: [f64; 3],
        sine: [f64; 3],
    ) -> Flattened {
        let index = triangle.index as usize;
        let normal = self.normals[index];
        let offsets = triangle.corners.map(|c| self.positions[c as usize] - point);
        let height = offsets[0].dot(normal);
        if height.abs() <= self.face_tolerance {
            if let Some(barycentric) = self.snapped(triangle, point) {
                return Flattened::OnFace(barycentric);
            }
            if height.abs() <= SKIP_HEIGHT * self.face_tolerance {
                return Flattened::Skip;
            }
        }
        // det[u_0, u_1, u_2] from positions: 2 area * height / (d_0 d_1 d_2), accurate to
        // rounding even for small or distant triangles.
        let det = self.double_areas[index]
            * height
            * inverse_distance[0]
            * inverse_distance[1]
            * inverse_distance[2];
        match outside_plane_weights(det, angle, sine) {
            Some(twice_lambda) => Flattened::Weights(twice_lambda),
            None => Flattened::General,
        }
    }
}

impl MvcCage {
    /// The one rule for points on the surface: a point within the face tolerance of the
    /// closed triangle (its inside, an edge or a corner) snaps to its closest point there,
    /// whose barycentrics are its weights. The faces at an edge give the same closest point,
    /// so a point near an edge is never "near both planes but on neither face".
    fn snapped(&self, triangle: &KernelTriangle, point: DVec3) -> Option<[f64; 3]> {
        let corners = triangle.corners.map(|c| self.positions[c as usize]);
        let barycentric = closest_point_weights(point, &corners);
        (interpolate(&corners, barycentric).distance(point) <= self.face_tolerance)
            .then_some(barycentric)
    }
}

/// Per edge and lane: `u_a x u_b`, its length `sin theta` and `theta / sin theta`. The
/// cross product is taken as `(v_a - x) x (v_b - v_a) / (d_a d_b)`, which equals
/// `u_a x u_b` but does not cancel when `u_a` and `u_b` nearly coincide (distant edges).
#[inline(always)]
fn view_edges(
    cage: &MvcCage,
    edges: std::ops::Range<usize>,
    x: &[DVec3; LANES],
    vertices: &[VertexLanes],
    views: &mut [EdgeLanes],
) {
    let lane_x = lanes(|lane| x[lane].x);
    let lane_y = lanes(|lane| x[lane].y);
    let lane_z = lanes(|lane| x[lane].z);
    for (view, edge) in views[edges.clone()].iter_mut().zip(edges) {
        let [a, b] = cage.edges[edge];
        let (va, vb) = (&vertices[a as usize], &vertices[b as usize]);
        let origin = cage.positions[a as usize];
        let along = cage.edge_vectors[edge];
        for lane in 0..LANES {
            let ua = DVec3::new(va.unit[0][lane], va.unit[1][lane], va.unit[2][lane]);
            let ub = DVec3::new(vb.unit[0][lane], vb.unit[1][lane], vb.unit[2][lane]);
            let offset = DVec3::new(
                origin.x - lane_x[lane],
                origin.y - lane_y[lane],
                origin.z - lane_z[lane],
            );
            let cross =
                offset.cross(along) * (va.inverse_distance[lane] * vb.inverse_distance[lane]);
            let sine = cross.length();
            view.cross[0][lane] = cross.x;
            view.cross[1][lane] = cross.y;
            view.cross[2][lane] = cross.z;
            view.sine[lane] = sine;
            view.angle_over_sine[lane] = angle_over_sine(sine, ua.dot(ub));
        }
    }
}

const TAN_PI_16: f64 = 0.198912367379658;
const TAN_3PI_16: f64 = 0.6681786379192989;
/// `tan(pi / 8)` rounded; `atan(TAN_PI_8)` still rounds to `FRAC_PI_8` (they differ by
/// 2.4e-17, less than half an ulp), so the reduction about pi/8 loses nothing.
const TAN_PI_8: f64 = 0.41421356237309503;

/// `atan2(sine, cosine) / max(sine, MIN_POSITIVE)` for `sine >= 0`, where the arc length
/// `atan2(sine, cosine)` in [0, pi] between two unit vectors comes from `|u_a x u_b|` and
/// `u_a . u_b`, accurate at 0 and pi; without branches so that lanes vectorize, and with one
/// division for the reduction and the quotient.
///
/// `atan(small / big)` is reduced to `|t| <= tan(pi / 16)` by `atan r = c + atan((r - tan c)
/// / (1 + r tan c))` with `c` in {0, pi/8, pi/4}, then evaluated by [`atan_series`].
#[inline(always)]
fn angle_over_sine(sine: f64, cosine: f64) -> f64 {
    let s = sine.max(f64::MIN_POSITIVE);
    let c = cosine.abs();
    let (small, big) = if s < c { (s, c) } else { (c, s) };
    let (numerator, denominator, base) = if small <= TAN_PI_16 * big {
        (small, big, 0.0)
    } else if small <= TAN_3PI_16 * big {
        (small - TAN_PI_8 * big, big + TAN_PI_8 * small, FRAC_PI_8)
    } else {
        (small - big, big + small, FRAC_PI_4)
    };
    let reciprocal = 1.0 / (denominator * s);
    let t = numerator * s * reciprocal;
    let z = t * t;
    let phi = base + (t + t * z * atan_series(z));
    let angle = if s > c {
        if cosine >= 0.0 {
            FRAC_PI_2 - phi
        } else {
            FRAC_PI_2 + phi
        }
    } else if cosine >= 0.0 {
        phi
    } else {
        PI - phi
    };
    angle * (denominator * reciprocal)
}

/// `P(z)` with `atan t = t + t z P(t^2)` for `t^2 <= tan^2(pi / 16)`: the degree-7
/// interpolant of `(atan(sqrt z) / sqrt z - 1) / z` at the 8 Chebyshev nodes of
/// `[0, tan^2(pi / 16)]`, computed in 50-digit arithmetic by `tools/atan_coefficients.py`;
/// the relative error it adds to `atan t` is below 1e-18. Evaluated by Estrin's scheme
/// (shorter dependency chains than Horner's).
#[inline(always)]
fn atan_series(z: f64) -> f64 {
    const C: [f64; 8] = [
        -0.3333333333333333,
        0.1999999999999729,
        -0.1428571428427355,
        0.11111110818998077,
        -0.0909087995193466,
        0.07690724472468718,
        -0.06618732486766733,
        0.05115745967981171,
    ];
    let z2 = z * z;
    let z4 = z2 * z2;
    let low = (C[0] + C[1] * z) + z2 * (C[2] + C[3] * z);
    let high = (C[4] + C[5] * z) + z2 * (C[6] + C[7] * z);
    low + z4 * high
}

/// A weight as a row stores it: f64 for single points, f32 in bindings and streaming.
pub(crate) trait RowWeight: Copy {
    /// The nearest value of this type.
    fn from_f64(value: f64) -> Self;
}

impl RowWeight for f64 {
    fn from_f64(value: f64) -> Self {
        value
    }
}

impl RowWeight for f32 {
    fn from_f64(value: f64) -> Self {
        value as f32
    }
}

/// Writes one lane's normalised row; false if its weights are undefined.
fn write_row<W: RowWeight>(capture: Capture, sums: &[Lanes], lane: usize, row: &mut [W]) -> bool {
    match capture {
        Capture::Vertex(vertex) => {
            row.fill(W::from_f64(0.0));
            row[vertex] = W::from_f64(1.0);
            true
        }
        Capture::Face {
            corners,
            barycentric,
        } => {
            row.fill(W::from_f64(0.0));
            for k in 0..3 {
                row[corners[k] as usize] = W::from_f64(barycentric[k]);
            }
            true
        }
        Capture::Free => {
            // Summed in vertex order.
            let total: f64 = sums.iter().map(|s| s[lane]).sum();
            if !(total.is_finite() && total != 0.0) {
                return false;
            }
            let mut finite = true;
            for (weight, sum) in row.iter_mut().zip(sums) {
                let value = sum[lane] / total;
                finite &= value.is_finite();
                *weight = W::from_f64(value);
            }
            finite
        }
    }
}

/// `2 lambda_i` of a flattened spherical triangle seen from outside its plane, to rounding.
///
/// Ju's numerator for corner `i` is `N_i = theta_i - cos(alpha_{i+1}) theta_{i-1} -
/// cos(alpha_{i-1}) theta_{i+1}` with corner angles `alpha`, and `2 lambda_i = N_i sin
/// theta_i / det`. Let `theta_j` be the largest arc, `p = j+1`, `q = j+2`, `h` the half
/// perimeter, `S = sin h`, `t_k = sin(h - theta_k)`. The half-angle formulas give, exactly,
/// `cos alpha_j = -1 + t_j E_j`, `cos alpha_p = 1 - t_j E_p`, `cos alpha_q = 1 - t_j E_q`
/// with `E_j = 2 S / (sin theta_p sin theta_q)`, `E_p = 2 t_q / (sin theta_q sin theta_j)`,
/// `E_q = 2 t_p / (sin theta_j sin theta_p)`, and `h - theta_j = asin t_j`, so every
/// `N_i = t_j M_i` with
/// `M_j = -2A + theta_p E_q + theta_q E_p`, `M_p = 2A + theta_j E_q - theta_q E_j`,
/// `M_q = 2A + theta_j E_p - theta_p E_j`, `A = asin(t_j) / t_j`.
/// The small `t_j` comes from `det^2 = 4 S t_j t_p t_q`, so `2 lambda_i = R M_i sin
/// theta_i` with `R = det / (4 S t_p t_q)`: no cancellation. `None` when `S`, `t_p` or
/// `t_q` is too small for this to be well conditioned (then the point is above the
/// triangle's inside, where the general formula is accurate).
fn outside_plane_weights(det: f64, angles: [f64; 3], sines: [f64; 3]) -> Option<[f64; 3]> {
    let j = if angles[0] >= angles[1] && angles[0] >= angles[2] {
        0
    } else if angles[1] >= angles[2] {
        1
    } else {
        2
    };
    let (p, q) = ((j + 1) % 3, (j + 2) % 3);
    let half_perimeter = 0.5 * (angles[0] + angles[1] + angles[2]);
    let s = half_perimeter.sin();
    let t_p = (half_perimeter - angles[p]).sin();
    let t_q = (half_perimeter - angles[q]).sin();
    let floor = OUTSIDE_FORMULA_FLOOR * angles[j];
    if !(s > floor && t_p > floor && t_q > floor) {
        return None;
    }
    let r = det / (4.0 * s * t_p * t_q);
    let t_j = (det * r).min(1.0);
    let a = if t_j > 0.0 { t_j.asin() / t_j } else { 1.0 };
    let e_j = 2.0 * s / (sines[p] * sines[q]);
    let e_p = 2.0 * t_q / (sines[q] * sines[j]);
    let e_q = 2.0 * t_p / (sines[j] * sines[p]);
    let mut twice_lambda = [0.0; 3];
    twice_lambda[j] = r * (-2.0 * a + angles[p] * e_q + angles[q] * e_p) * sines[j];
    twice_lambda[p] = r * (2.0 * a + angles[j] * e_q - angles[q] * e_j) * sines[p];
    twice_lambda[q] = r * (2.0 * a + angles[j] * e_p - angles[p] * e_j) * sines[q];
    twice_lambda
        .iter()
        .all(|w| w.is_finite())
        .then_some(twice_lambda)
}

/// Normalised mean value weights of `point` with respect to a closed triangle cage, written
/// into `weights` (one per cage vertex).
///
/// Convenience form that validates and prepares the cage on every call; for many points
/// build an [`MvcCage`] and an [`MvcScratch`] once and call [`MvcCage::weights`].
pub fn mean_value_weights(
    cage_positions: &[DVec3],
    cage_triangles: &[[u32; 3]],
    point: DVec3,
    weights: &mut [f64],
) -> Result<(), MvcError> {
    let cage = MvcCage::new(cage_positions, cage_triangles)?;
    cage.weights(point, &mut MvcScratch::new(&cage), weights)
}

#[cfg(test)]
#[path = "weights_tests.rs"]
mod tests;
