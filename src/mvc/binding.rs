//! [`Binding`]: the mean value weights of a point set with respect to a template cage,
//! stored so that the points follow any cage of the same connectivity quickly.

use super::rows::{check_points, for_each_point_group, CagePositions, POINTS_PER_CHUNK};
use super::{MvcCage, MvcError, MvcScratch};
use crate::progress::Progress;
use glam::DVec3;
use rayon::prelude::*;

/// Mean value weights of points bound to a closed triangle cage: one f64 row of
/// `cage_vertex_count` weights per point, row after row.
///
/// Memory: `8 * point_count * cage_vertex_count` bytes (311 MB for 76,561 points and a
/// 508-vertex cage). For point sets too large to store, use [`super::map_points`], which
/// gives the same bits without keeping the weights.
#[derive(Debug, Clone)]
pub struct Binding {
    triangles: Vec<[u32; 3]>,
    cage_vertex_count: usize,
    point_count: usize,
    weights: Vec<f64>,
}

impl Binding {
    /// Computes the weights of `points` with respect to the cage, points in parallel.
    ///
    /// Reports `progress.report("bind", fraction)` at every whole percent of the points,
    /// from worker threads. Errors: the cage errors of [`MvcCage::new`],
    /// [`MvcError::EmptyPoints`], [`MvcError::NonFinitePoint`],
    /// [`MvcError::WeightsUndefined`], [`MvcError::Cancelled`] (nothing is returned then).
    pub fn new(
        cage_positions: &[DVec3],
        cage_triangles: &[[u32; 3]],
        points: &[DVec3],
        progress: Progress<'_>,
    ) -> Result<Binding, MvcError> {
        let cage = MvcCage::new(cage_positions, cage_triangles)?;
        check_points(points)?;
        let vertex_count = cage.vertex_count();
        let mut weights = vec![0.0; points.len() * vertex_count];
        for_each_point_group(
            &mut weights,
            vertex_count,
            "bind",
            progress,
            || MvcScratch::new(&cage),
            |scratch, group, rows| cage.fill_group(&points[group], scratch, rows),
        )?;
        Ok(Binding {
            triangles: cage_triangles.to_vec(),
            cage_vertex_count: vertex_count,
            point_count: points.len(),
            weights,
        })
    }

    /// Moves the bound points with a cage of the same vertex count: `out[p] = sum_i
    /// w_pi cage_positions[i]`, points in parallel. `out` must hold
    /// [`Binding::point_count`] points and is written only on success. The cage's
    /// triangles are assumed to be the bound ones; use [`Binding::deform_with_triangles`] to
    /// have them checked. Errors: [`MvcError::CageVertexCountMismatch`],
    /// [`MvcError::NonFiniteCageVertex`], [`MvcError::OutputLengthMismatch`].
    pub fn deform(&self, cage_positions: &[DVec3], out: &mut [DVec3]) -> Result<(), MvcError> {
        let cage = CagePositions::new(cage_positions, self.cage_vertex_count)?;
        if out.len() != self.point_count {
            return Err(MvcError::OutputLengthMismatch { expected: self.point_count, actual: out.len() });
        }
        out.par_chunks_mut(POINTS_PER_CHUNK)
            .zip(self.weights.par_chunks(POINTS_PER_CHUNK * self.cage_vertex_count))
            .for_each(|(points, rows)| {
                for (point, row) in points.iter_mut().zip(rows.chunks_exact(self.cage_vertex_count)) {
                    *point = cage.apply(row);
                }
            });
        Ok(())
    }

    /// [`Binding::deform`] after checking that `cage_triangles` are exactly the bound
    /// triangles. Extra errors: [`MvcError::CageTriangleCountMismatch`],
    /// [`MvcError::CageTriangleMismatch`] (first differing triangle).
    pub fn deform_with_triangles(
        &self,
        cage_positions: &[DVec3],
        cage_triangles: &[[u32; 3]],
        out: &mut [DVec3],
    ) -> Result<(), MvcError> {
        self.check_connectivity(cage_triangles)?;
        self.deform(cage_positions, out)
    }

    fn check_connectivity(&self, cage_triangles: &[[u32; 3]]) -> Result<(), MvcError> {
        if cage_triangles.len() != self.triangles.len() {
            return Err(MvcError::CageTriangleCountMismatch {
                expected: self.triangles.len(),
                actual: cage_triangles.len(),
            });
        }
        match self.triangles.iter().zip(cage_triangles).position(|(a, b)| a != b) {
            Some(index) => Err(MvcError::CageTriangleMismatch {
                index,
                expected: self.triangles[index],
                actual: cage_triangles[index],
            }),
            None => Ok(()),
        }
    }

    pub fn point_count(&self) -> usize {
        self.point_count
    }

    pub fn cage_vertex_count(&self) -> usize {
        self.cage_vertex_count
    }

    /// The triangles of the cage the points were bound to.
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The weights of point `index` (one per cage vertex), or `None` past the end.
    pub fn weights(&self, index: usize) -> Option<&[f64]> {
        (index < self.point_count).then(|| {
            &self.weights[index * self.cage_vertex_count..(index + 1) * self.cage_vertex_count]
        })
    }

    /// Bytes held by the stored weights.
    pub fn weight_bytes(&self) -> usize {
        self.weights.len() * std::mem::size_of::<f64>()
    }
}
