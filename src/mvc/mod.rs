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
//! Determinism: every point's weights are computed by the same sequential code and written
//! by index, and deformation sums each row in a fixed order, so results are bit-identical
//! for any rayon thread count (`RAYON_NUM_THREADS=1` or `2`; tested with explicit pools).
//!
//! Precision: weights are stored as f64. Measured with `cargo bench --bench mvc` (76,561
//! points, 508-vertex cage): f32 storage would halve the memory (155 MB instead of 311 MB)
//! and deform time, at a reproduction error of about 1e-7 of the cage diagonal; f64 keeps
//! the kernel's 1e-13 and still deforms within the 20 ms goal on two cores (see the
//! figures in `benches/mvc.rs`).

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
pub use weights::{mean_value_weights, MvcScratch};
