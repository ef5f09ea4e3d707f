//! Mean value coordinates for closed triangle cages (paper section 5): the per-point weight
//! kernel of Ju, Schaefer & Warren 2005 ("Mean value coordinates for closed triangular
//! meshes"), a [`Binding`] that stores the weights of many points for fast re-deformation,
//! and [`map_points`], which streams points through the weights without storing them.
//!
//! The weights of a point `x` with respect to cage vertices `v_i` are continuous in `x`,
//! sum to 1 and reproduce affine maps: `sum_i w_i(x) v_i = x` inside and outside the cage
//! (outside, or near reflex parts of a non-convex cage, some weights are negative). The
//! module is built on plain slices (`&[DVec3]` positions, `&[[u32; 3]]` triangles).
//!
//! Determinism: each point's weights are computed by the same sequential code (points go
//! through the kernel in groups of SIMD lanes, which never interact) and written by index;
//! deformation sums each row in a fixed order. Results are therefore bit-identical for any
//! rayon thread count (`RAYON_NUM_THREADS=1` or `2`; tested with explicit 1- and 2-thread
//! pools), and the AVX2 and portable builds of the hot loops, chosen at run time, perform
//! the same IEEE operations (no fused multiply-adds) and give the same bits (tested).
//!
//! Storage: a [`Binding`] keeps its weights as f32 (computed in f64) so that deforming the
//! paper's 76,561 points with a 508-vertex cage streams 155 MB instead of 311 MB; the
//! product divides by the stored weights' sum, so affine maps stay exact to f64 rounding
//! and the measured reproduction error is 2e-9 of the cage diagonal (budget 1e-6). Single
//! points get full f64 weights from [`MvcCage::weights`].
//!
//! Figures on the two-core development machine (`cargo bench --bench mvc`: 76,561 points,
//! a 508-vertex / 1,012-triangle cage; the machine was shared, so CPU times are the firm
//! figures): binding costs 12 us of CPU per point per thread with the AVX2 build, i.e.
//! 0.47 s on two idle cores (goal 1 s; 1.5 s wall was measured while other jobs held the
//! cores). Deforming streams the 155 MB of weights once and is bound by memory bandwidth:
//! 20 ms wall on two cores with the memory otherwise quiet (goal 20 ms), 33 ms while other
//! jobs used it.
//!
//! Accuracy (tests in `weights_tests.rs`, full sizes with `cargo test --release mvc`):
//! for random points inside a non-convex star-shaped cage and a voxel humanoid,
//! `|sum w_i v_i - x|` stays below 1e-14 of the diagonal and `|sum w_i - 1|` below 1e-14;
//! points from 1e-3 down to 1e-12 edge lengths from faces, edges and vertices reproduce to
//! 1e-12 edge lengths; weights agree with a literal transcription of Ju's pseudocode to
//! 2e-12 where that transcription is itself accurate.
//!
//! Points off every edge of an octahedron and of the star cage by 1e-6 down to 1e-14
//! diagonals, on both sides, reproduce to about 1e-12 of the diagonal and keep the edge's
//! weights to 1e-9 plus their own slope (`points_off_every_edge_reproduce_on_both_sides`).
//!
//! Known limits: the cage must be closed and consistently oriented (checked). Points
//! within 1e-12 of the cage diagonal of a vertex or of a triangle (inside, edge or corner)
//! snap to its interpolation, and a triangle whose plane passes within 1e-15 of a point
//! not on it is skipped, so results may jump by that much. Accuracy decays for points far outside the cage (relative
//! reproduction 1e-12 at 20 diagonals, 1e-9 at 200). Coordinates beyond about 1e150
//! overflow. The single-point [`MvcCage::weights`] runs a whole SIMD group, so batch calls
//! are four times cheaper per point. An AVX-512 build of the kernel was 25% faster but needs
//! Rust 1.89, above the crate's `rust-version` (1.85).

mod binding;
mod cage;
mod error;
mod map;
mod rows;
pub(crate) mod weights;

#[cfg(test)]
pub(crate) mod test_cages;

pub use binding::Binding;
pub use cage::{MvcCage, FACE_SNAP_TOLERANCE, VERTEX_SNAP_TOLERANCE};
pub use error::MvcError;
pub use map::map_points;
pub(crate) use rows::check_points;
pub use weights::{mean_value_weights, MvcScratch};
