//! Sampled point-to-surface distances (Metro) and ground-truth per-vertex error.
//!
//! Metro weights face samples by the area they stand for; here the samples of
//! [`super::sample_surface`] are uniform in area, so every sample (vertex samples
//! included) counts with the same weight and the mean is a plain mean over samples, as in
//! MeshLab's Hausdorff filter.

use super::{check_filter, DistanceStats, MetricsError, POINTS_PER_CHUNK};
use crate::progress::Progress;
use crate::raycast::TriangleBvh;
use glam::DVec3;
use rayon::prelude::*;

/// Points per progress report of [`distances_to_surface`].
const POINTS_PER_REPORT: usize = 64 * POINTS_PER_CHUNK;

/// Sample points of one surface, the surface itself, and which samples count.
#[derive(Debug, Clone, Copy)]
pub struct SampledSurface<'a> {
    pub samples: &'a [DVec3],
    pub surface: &'a TriangleBvh,
    /// One flag per sample (true counts), or `None` for all.
    pub filter: Option<&'a [bool]>,
}

/// Both directions of a two-sided distance and their combination.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TwoSidedDistance {
    /// Distances from the first surface's samples to the second surface.
    pub a_to_b: DistanceStats,
    /// Distances from the second surface's samples to the first surface.
    pub b_to_a: DistanceStats,
    /// Both sample sets pooled: `max` is the larger maximum (the Hausdorff distance), `mean`,
    /// `rms` and `variance` are over all counted samples of both sides, so a side with more
    /// samples weighs more (draw the same density on both sides for a symmetric measure).
    pub combined: DistanceStats,
}

/// Distance from each point to the nearest point of `surface`, by index. Fails on a
/// non-finite point (the first one) or when `progress` cancels (stage `"distances"`).
pub fn distances_to_surface(
    points: &[DVec3],
    surface: &TriangleBvh,
    progress: &Progress,
) -> Result<Vec<f64>, MetricsError> {
    check_finite(points)?;
    let mut distances = Vec::with_capacity(points.len());
    for (block, block_points) in points.chunks(POINTS_PER_REPORT).enumerate() {
        progress.report(
            "distances",
            (block * POINTS_PER_REPORT) as f64 / points.len() as f64,
        )?;
        distances.extend(surface.closest_distances(block_points));
    }
    progress.report("distances", 1.0)?;
    Ok(distances)
}

/// Metro's one-sided distance from `samples` (points on one surface, e.g. from
/// [`super::sample_surface`]) to `target`, over the samples whose `filter` flag is true.
pub fn one_sided_distance(
    samples: &[DVec3],
    target: &TriangleBvh,
    filter: Option<&[bool]>,
    progress: &Progress,
) -> Result<DistanceStats, MetricsError> {
    check_filter(filter, samples.len())?;
    let Some(flags) = filter else {
        let distances = distances_to_surface(samples, target, progress)?;
        return DistanceStats::from_distances(&distances, None);
    };
    // Only the samples that count are measured; the others keep a distance of 0 that the
    // filter leaves out, so the sums run over the same indices as for a full measure.
    let counted: Vec<usize> = (0..samples.len()).filter(|&i| flags[i]).collect();
    let points: Vec<DVec3> = counted.iter().map(|&i| samples[i]).collect();
    let mut distances = vec![0.0; samples.len()];
    for (&i, d) in counted
        .iter()
        .zip(distances_to_surface(&points, target, progress)?)
    {
        distances[i] = d;
    }
    DistanceStats::from_distances(&distances, filter)
}

/// Two-sided distance between surfaces `a` and `b`: samples of `a` against `b.surface`,
/// samples of `b` against `a.surface`, and both pooled (see [`TwoSidedDistance`]).
pub fn two_sided_distance(
    a: SampledSurface,
    b: SampledSurface,
    progress: &Progress,
) -> Result<TwoSidedDistance, MetricsError> {
    check_filter(a.filter, a.samples.len())?;
    check_filter(b.filter, b.samples.len())?;
    let a_to_b = distances_to_surface(a.samples, b.surface, progress)?;
    let b_to_a = distances_to_surface(b.samples, a.surface, progress)?;
    let pooled: Vec<f64> = a_to_b.iter().chain(&b_to_a).copied().collect();
    let pooled_filter: Option<Vec<bool>> = match (a.filter, b.filter) {
        (None, None) => None,
        _ => Some(
            flags_or_all(a.filter, a.samples.len())
                .chain(flags_or_all(b.filter, b.samples.len()))
                .collect(),
        ),
    };
    Ok(TwoSidedDistance {
        a_to_b: DistanceStats::from_distances(&a_to_b, a.filter)?,
        b_to_a: DistanceStats::from_distances(&b_to_a, b.filter)?,
        combined: DistanceStats::from_distances(&pooled, pooled_filter.as_deref())?,
    })
}

/// Ground-truth error for meshes of shared topology: `|a[i] - b[i]|` over the vertices
/// whose `filter` flag is true. Fails when the lengths differ or a point is not finite.
pub fn per_vertex_error(
    a: &[DVec3],
    b: &[DVec3],
    filter: Option<&[bool]>,
) -> Result<DistanceStats, MetricsError> {
    if a.len() != b.len() {
        return Err(MetricsError::LengthMismatch {
            first: a.len(),
            second: b.len(),
        });
    }
    check_filter(filter, a.len())?;
    check_finite(a)?;
    check_finite(b)?;
    let distances: Vec<f64> = a
        .par_iter()
        .zip(b)
        .with_min_len(1024)
        .map(|(p, q)| p.distance(*q))
        .collect();
    DistanceStats::from_distances(&distances, filter)
}

fn flags_or_all(filter: Option<&[bool]>, count: usize) -> impl Iterator<Item = bool> + '_ {
    (0..count).map(move |i| filter.is_none_or(|flags| flags[i]))
}

/// The first non-finite point is an error.
fn check_finite(points: &[DVec3]) -> Result<(), MetricsError> {
    match points.iter().position(|p| !p.is_finite()) {
        Some(index) => Err(MetricsError::NonFinitePoint {
            index,
            position: points[index].to_array(),
        }),
        None => Ok(()),
    }
}
