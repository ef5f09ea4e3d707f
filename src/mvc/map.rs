//! [`map_points`]: carries points from a template cage to a target cage through their mean
//! value weights, a few points at a time, without storing the weight matrix.

use super::rows::{check_points, for_each_point_group, CagePositions};
use super::weights::LANES;
use super::{MvcCage, MvcError, MvcScratch};
use crate::progress::Progress;
use glam::DVec3;

/// Maps `points`, given relative to the template cage, into the target cage of the same
/// triangles: each point's weights go into a per-worker buffer and are applied at once, so
/// memory stays at the kernel's scratch and four weight rows per worker (about 330 KB for a
/// 508-vertex cage) whatever the number of points. The weights are rounded to f32 before
/// they are applied, exactly as a [`super::Binding`] stores them, so the result is
/// bit-identical to [`super::Binding::new`] followed by [`super::Binding::deform`].
///
/// Reports `progress.report("map", fraction)` at every whole percent, from worker threads.
/// Errors: the cage errors of [`MvcCage::new`] (template), [`MvcError::CageVertexCountMismatch`]
/// and [`MvcError::NonFiniteCageVertex`] (target), [`MvcError::EmptyPoints`],
/// [`MvcError::NonFinitePoint`], [`MvcError::WeightsUndefined`], [`MvcError::Cancelled`].
pub fn map_points(
    template_cage_positions: &[DVec3],
    cage_triangles: &[[u32; 3]],
    target_cage_positions: &[DVec3],
    points: &[DVec3],
    progress: Progress<'_>,
) -> Result<Vec<DVec3>, MvcError> {
    let cage = MvcCage::new(template_cage_positions, cage_triangles)?;
    let target = CagePositions::new(target_cage_positions, cage.vertex_count())?;
    check_points(points)?;
    let mut mapped = vec![DVec3::ZERO; points.len()];
    let row_length = cage.vertex_count();
    for_each_point_group(
        &mut mapped,
        1,
        "map",
        progress,
        || (MvcScratch::new(&cage), vec![0.0f32; LANES * row_length]),
        |(scratch, rows), group, out| {
            let rows = &mut rows[..group.len() * row_length];
            let undefined = cage.fill_group(&points[group], scratch, rows);
            for (point, row) in out.iter_mut().zip(rows.chunks_exact(row_length)) {
                *point = target.apply(row);
            }
            undefined
        },
    )?;
    Ok(mapped)
}
