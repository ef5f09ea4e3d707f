//! Deterministic CPU pictures for the CLI: cages over skins, muscles inside a translucent
//! skin with marked points and a colour key, fit-error heat maps (viridis) with a labelled
//! colour bar, zoomed regions with highlighted cage faces, line plots, and side-by-side
//! compositions, written as PNG.
//!
//! Everything takes plain data (positions, triangles, per-vertex values, point pairs) and
//! draws sequentially with fixed arithmetic, so the same inputs give the same PNG bytes on
//! every run. Text uses a built-in bitmap font: no system fonts are needed.
//!
//! Entry points: [`scenes`] (`render_cage_on_skin`, `render_embedded_in_silhouette`,
//! `render_heatmap`, `render_region`), [`legend::legend`], [`compose::side_by_side`],
//! [`plot::line_plot`], and
//! [`raster::Image::to_png_bytes`]. Meshes come in as [`MeshRef`]s, checked once.

pub mod camera;
pub mod colormap;
pub mod compose;
pub mod font;
pub mod legend;
pub mod mesh_draw;
pub mod plot;
pub mod png_out;
pub mod raster;
#[cfg(test)]
mod sample_pictures;
pub mod scenes;

use glam::DVec3;

/// Smallest and largest accepted picture side, in pixels (scenes draw at twice the size
/// into a few layers of 7 bytes a pixel, so 4096 costs about 1.5 GB at most).
pub const MIN_SIDE: u32 = 32;
pub const MAX_SIDE: u32 = 4096;

/// What is wrong with the data handed to a renderer.
#[derive(Debug, Clone, PartialEq)]
pub enum RenderError {
    /// A vertex position has a NaN or infinite coordinate.
    NonFinitePosition { mesh: String, vertex: usize },
    /// A triangle refers to a vertex that does not exist.
    TriangleIndexOutOfRange {
        mesh: String,
        triangle: usize,
        index: u32,
        vertex_count: usize,
    },
    /// Per-vertex values or per-face colours do not match the mesh.
    CountMismatch {
        /// "values" or "region flags" (one per vertex) or "face colours" (one per triangle).
        what: &'static str,
        given: usize,
        expected: usize,
    },
    /// A per-vertex value is NaN or infinite.
    NonFiniteValue { vertex: usize, value: f64 },
    /// The colour map's maximum must be finite and positive.
    InvalidMaximum(f64),
    /// The reference length for percentages must be finite and positive.
    InvalidDiagonal(f64),
    /// A highlighted face index is beyond the cage's faces.
    FaceOutOfRange { face: usize, face_count: usize },
    /// A region box has a NaN bound or a minimum above its maximum.
    InvalidRegion { min: DVec3, max: DVec3 },
    /// A segment end or joint position is NaN or infinite.
    NonFinitePoint { what: &'static str, index: usize },
    /// The picture size is outside [`MIN_SIDE`]..=[`MAX_SIDE`].
    ImageSize { width: u32, height: u32 },
    /// There is no geometry at all to frame.
    NothingToDraw,
    /// The PNG encoder refused the image.
    Png(String),
}

impl std::fmt::Display for RenderError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RenderError::NonFinitePosition { mesh, vertex } => {
                write!(f, "{mesh}: vertex {vertex} has a non-finite coordinate")
            }
            RenderError::TriangleIndexOutOfRange { mesh, triangle, index, vertex_count } => write!(
                f,
                "{mesh}: triangle {triangle} uses vertex {index}, but the mesh has only {vertex_count} vertices"
            ),
            RenderError::CountMismatch { what, given, expected } => {
                write!(f, "{given} {what} given where the mesh needs {expected}")
            }
            RenderError::NonFiniteValue { vertex, value } => {
                write!(f, "the value of vertex {vertex} is {value}; values must be finite")
            }
            RenderError::InvalidMaximum(max) => {
                write!(f, "the colour map maximum is {max}; it must be finite and positive")
            }
            RenderError::InvalidDiagonal(d) => {
                write!(f, "the reference diagonal is {d}; it must be finite and positive")
            }
            RenderError::FaceOutOfRange { face, face_count } => {
                write!(f, "highlighted face {face} does not exist: the cage has {face_count} faces")
            }
            RenderError::InvalidRegion { min, max } => {
                write!(f, "the region box from {min} to {max} is empty or not finite")
            }
            RenderError::NonFinitePoint { what, index } => write!(f, "{what} {index} has a non-finite coordinate"),
            RenderError::ImageSize { width, height } => write!(
                f,
                "a {width} x {height} picture was asked for; each side must be {MIN_SIDE} to {MAX_SIDE} pixels"
            ),
            RenderError::NothingToDraw => write!(f, "there is no geometry to draw"),
            RenderError::Png(message) => write!(f, "PNG encoding failed: {message}"),
        }
    }
}

impl std::error::Error for RenderError {}

/// A triangle mesh borrowed from its owner, checked once: every position finite, every
/// index in range. Build it with [`MeshRef::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeshRef<'a> {
    positions: &'a [DVec3],
    triangles: &'a [[u32; 3]],
}

impl<'a> MeshRef<'a> {
    /// Checks and wraps a mesh; `name` (e.g. "skin", "cage") is used in error messages.
    pub fn new(
        name: &str,
        positions: &'a [DVec3],
        triangles: &'a [[u32; 3]],
    ) -> Result<MeshRef<'a>, RenderError> {
        if let Some(vertex) = positions.iter().position(|p| !p.is_finite()) {
            return Err(RenderError::NonFinitePosition {
                mesh: name.to_string(),
                vertex,
            });
        }
        for (triangle, corners) in triangles.iter().enumerate() {
            if let Some(&index) = corners.iter().find(|&&i| i as usize >= positions.len()) {
                return Err(RenderError::TriangleIndexOutOfRange {
                    mesh: name.to_string(),
                    triangle,
                    index,
                    vertex_count: positions.len(),
                });
            }
        }
        Ok(MeshRef {
            positions,
            triangles,
        })
    }

    pub fn positions(&self) -> &'a [DVec3] {
        self.positions
    }

    pub fn triangles(&self) -> &'a [[u32; 3]] {
        self.triangles
    }

    /// The same positions with some of this mesh's own triangles (already checked).
    fn with_triangles_of_self<'b>(&self, triangles: &'b [[u32; 3]]) -> MeshRef<'b>
    where
        'a: 'b,
    {
        MeshRef {
            positions: self.positions,
            triangles,
        }
    }

    /// The three corner positions of triangle `t` (a valid index into [`Self::triangles`]).
    pub fn corners(&self, t: usize) -> [DVec3; 3] {
        self.triangles[t].map(|i| self.positions[i as usize])
    }
}

/// Checks a picture size against [`MIN_SIDE`] and [`MAX_SIDE`].
pub fn check_size(width: u32, height: u32) -> Result<(), RenderError> {
    let ok = |side: u32| (MIN_SIDE..=MAX_SIDE).contains(&side);
    if ok(width) && ok(height) {
        Ok(())
    } else {
        Err(RenderError::ImageSize { width, height })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit square in the z = 0 plane, as two triangles sharing its (0,0)-(1,1) diagonal.
    pub(super) fn unit_quad() -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let positions = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(1.0, 0.0, 0.0),
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 1.0, 0.0),
        ];
        (positions, vec![[0, 1, 2], [0, 2, 3]])
    }

    #[test]
    fn mesh_ref_names_the_bad_vertex_and_triangle() {
        let positions = [DVec3::ZERO, DVec3::X, DVec3::new(f64::NAN, 0.0, 0.0)];
        let err = MeshRef::new("skin", &positions, &[]).unwrap_err();
        assert_eq!(
            err,
            RenderError::NonFinitePosition {
                mesh: "skin".into(),
                vertex: 2
            }
        );
        let positions = [DVec3::ZERO, DVec3::X, DVec3::Y];
        let err = MeshRef::new("cage", &positions, &[[0, 1, 2], [0, 1, 7]]).unwrap_err();
        assert_eq!(
            err.to_string(),
            "cage: triangle 1 uses vertex 7, but the mesh has only 3 vertices"
        );
        assert!(MeshRef::new("cage", &positions, &[[0, 1, 2]]).is_ok());
    }

    #[test]
    fn sizes_outside_the_limits_are_refused() {
        assert!(check_size(32, 4096).is_ok());
        assert_eq!(
            check_size(0, 100),
            Err(RenderError::ImageSize {
                width: 0,
                height: 100
            })
        );
        assert!(check_size(100, 4097).is_err());
    }
}
