//! Deterministic, area-uniform surface sampling for Metro-style distances (Cignoni,
//! Rocchini and Scopigno, "Metro: Measuring Error on Simplified Surfaces", 1998).
//!
//! Every vertex used by a triangle is a sample, then each triangle receives its share of
//! the face samples (stratified: floor or ceiling of `area * density`, by cumulative
//! rounding so the total is exact), placed uniformly at random inside it by a generator
//! seeded from `(seed, face)`. The result depends on nothing but the inputs, not on thread
//! count, and each face sample stands for the same area.

use super::MetricsError;
use crate::random::SplitMix64;
use crate::raycast::triangle_corners;
use glam::DVec3;
use rayon::prelude::*;

/// Triangles per parallel work item.
const TRIANGLES_PER_CHUNK: usize = 1024;

/// A point on a mesh surface, with where it lies.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceSample {
    pub point: DVec3,
    /// Triangle the point lies on (for a vertex sample: the first triangle using the vertex).
    pub face: u32,
    /// Weights of that triangle's three corners, summing to 1.
    pub barycentric: [f64; 3],
}

/// How many face samples to draw (vertex samples come on top).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SampleDensity {
    /// This many face samples over the whole surface.
    Total(usize),
    /// This many face samples per unit of area.
    PerArea(f64),
}

/// Samples the surface of `triangles` (corner indices into `positions`): first one sample per
/// vertex used by a triangle, in vertex order, then the face samples in face order. Degenerate
/// triangles have no area and get no face samples. Fails on a corner index out of range, a
/// non-finite vertex, no triangles, or a density that is negative or not finite.
pub fn sample_surface(
    positions: &[DVec3],
    triangles: &[[u32; 3]],
    density: SampleDensity,
    seed: u64,
) -> Result<Vec<SurfaceSample>, MetricsError> {
    let corners = triangle_corners(positions, triangles)?;
    let areas: Vec<f64> = corners
        .iter()
        .map(|[a, b, c]| 0.5 * (*b - *a).cross(*c - *a).length())
        .collect();
    let per_area = samples_per_area(density, areas.iter().sum())?;
    let first_sample = cumulative_sample_counts(&areas, per_area);
    let mut samples = vertex_samples(positions, triangles);
    let vertex_count = samples.len();
    let face_sample_count = first_sample[corners.len()];
    let placeholder = SurfaceSample {
        point: DVec3::ZERO,
        face: 0,
        barycentric: [0.0; 3],
    };
    samples.resize(vertex_count + face_sample_count, placeholder);
    // Each chunk of triangles fills its own range of the output, so no sample is copied twice.
    let mut ranges = Vec::with_capacity(corners.len().div_ceil(TRIANGLES_PER_CHUNK));
    let mut rest = &mut samples[vertex_count..];
    for faces in (0..corners.len()).step_by(TRIANGLES_PER_CHUNK) {
        let end = (faces + TRIANGLES_PER_CHUNK).min(corners.len());
        let (range, tail) = rest.split_at_mut(first_sample[end] - first_sample[faces]);
        ranges.push((faces, range));
        rest = tail;
    }
    ranges.into_par_iter().for_each(|(start, out)| {
        let end = (start + TRIANGLES_PER_CHUNK).min(corners.len());
        let mut out = out.iter_mut();
        for face in start..end {
            let count = first_sample[face + 1] - first_sample[face];
            samples_in_triangle(&corners[face], face as u32, count, seed)
                .zip(out.by_ref())
                .for_each(|(sample, slot)| *slot = sample);
        }
    });
    Ok(samples)
}

/// The points of `samples`.
pub fn sample_points(samples: &[SurfaceSample]) -> Vec<DVec3> {
    samples.iter().map(|s| s.point).collect()
}

/// A per-sample filter from a per-face mask: sample `i` counts when `face_mask[samples[i].face]`.
/// Fails when a sample names a face beyond the mask.
pub fn samples_on_faces(
    samples: &[SurfaceSample],
    face_mask: &[bool],
) -> Result<Vec<bool>, MetricsError> {
    samples
        .iter()
        .enumerate()
        .map(|(index, sample)| {
            face_mask.get(sample.face as usize).copied().ok_or(
                MetricsError::SampleFaceOutsideMask {
                    sample: index,
                    face: sample.face,
                    mask_length: face_mask.len(),
                },
            )
        })
        .collect()
}

fn samples_per_area(density: SampleDensity, total_area: f64) -> Result<f64, MetricsError> {
    match density {
        SampleDensity::Total(count) if total_area > 0.0 => Ok(count as f64 / total_area),
        SampleDensity::Total(_) => Ok(0.0),
        SampleDensity::PerArea(per_area) if per_area.is_finite() && per_area >= 0.0 => Ok(per_area),
        SampleDensity::PerArea(per_area) => Err(MetricsError::InvalidDensity {
            samples_per_area: per_area,
        }),
    }
}

/// `first[f]..first[f + 1]` are the face samples of triangle `f`: the rounded cumulative
/// area times `per_area`, so each triangle gets the floor or ceiling of its share.
fn cumulative_sample_counts(areas: &[f64], per_area: f64) -> Vec<usize> {
    let mut first = Vec::with_capacity(areas.len() + 1);
    let mut cumulative_area = 0.0;
    first.push(0);
    for &area in areas {
        cumulative_area += area;
        first.push((cumulative_area * per_area).round() as usize);
    }
    first
}

/// One sample per vertex used by a triangle, on the first triangle using it. The corner
/// indices must have been checked against `positions`.
fn vertex_samples(positions: &[DVec3], triangles: &[[u32; 3]]) -> Vec<SurfaceSample> {
    let mut first_use: Vec<Option<(u32, usize)>> = vec![None; positions.len()];
    for (face, triangle) in triangles.iter().enumerate() {
        for (corner, &vertex) in triangle.iter().enumerate() {
            first_use[vertex as usize].get_or_insert((face as u32, corner));
        }
    }
    first_use
        .iter()
        .flatten()
        .map(|&(face, corner)| {
            let mut barycentric = [0.0; 3];
            barycentric[corner] = 1.0;
            let point = positions[triangles[face as usize][corner] as usize];
            SurfaceSample {
                point,
                face,
                barycentric,
            }
        })
        .collect()
}

/// `count` points uniform in the triangle, from the generator of `(seed, face)`.
fn samples_in_triangle(
    corners: &[DVec3; 3],
    face: u32,
    count: usize,
    seed: u64,
) -> impl Iterator<Item = SurfaceSample> + '_ {
    let mut random = SplitMix64::for_stream(seed, u64::from(face));
    (0..count).map(move |_| {
        // Osada et al. 2002: sqrt of one uniform variable makes the density uniform in area.
        let s = random.next_unit().sqrt();
        let r = random.next_unit();
        let barycentric = [1.0 - s, s * (1.0 - r), s * r];
        let point =
            corners[0] * barycentric[0] + corners[1] * barycentric[1] + corners[2] * barycentric[2];
        SurfaceSample {
            point,
            face,
            barycentric,
        }
    })
}
