//! What binding, deforming and streaming share: input checks, the fixed-order row product
//! `sum_i w_i v_i`, and the chunked parallel loop over points with progress, cancellation
//! and deterministic error reporting.

use super::MvcError;
use crate::progress::Progress;
use glam::DVec3;
use rayon::prelude::*;
use super::weights::LANES;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Points per parallel work item (a multiple of the kernel's lane count): small enough to
/// balance two cores, large enough to keep the scheduling cost out of sight.
pub(crate) const POINTS_PER_CHUNK: usize = 64;
const _: () = assert!(POINTS_PER_CHUNK % LANES == 0);

/// Partial sums in [`CagePositions::apply`]; fixed, so results never depend on the thread
/// count.
const PARTIAL_SUMS: usize = 4;

/// `EmptyPoints` or the first non-finite point.
pub(crate) fn check_points(points: &[DVec3]) -> Result<(), MvcError> {
    if points.is_empty() {
        return Err(MvcError::EmptyPoints);
    }
    match points.iter().position(|p| !p.is_finite()) {
        Some(index) => Err(MvcError::NonFinitePoint { index }),
        None => Ok(()),
    }
}

/// Cage positions of a deformation, checked against the bound vertex count and stored by
/// coordinate so that a weight row multiplies them with contiguous loads.
pub(crate) struct CagePositions {
    x: Vec<f64>,
    y: Vec<f64>,
    z: Vec<f64>,
}

impl CagePositions {
    /// `CageVertexCountMismatch` or the first non-finite vertex.
    pub(crate) fn new(positions: &[DVec3], expected_count: usize) -> Result<Self, MvcError> {
        if positions.len() != expected_count {
            return Err(MvcError::CageVertexCountMismatch {
                expected: expected_count,
                actual: positions.len(),
            });
        }
        if let Some(index) = positions.iter().position(|p| !p.is_finite()) {
            return Err(MvcError::NonFiniteCageVertex { index });
        }
        Ok(CagePositions {
            x: positions.iter().map(|p| p.x).collect(),
            y: positions.iter().map(|p| p.y).collect(),
            z: positions.iter().map(|p| p.z).collect(),
        })
    }

    /// `sum_i row[i] * v_i`, with [`PARTIAL_SUMS`] interleaved partial sums added in a fixed order.
    /// `row.len()` must equal the vertex count.
    pub(crate) fn apply(&self, row: &[f64]) -> DVec3 {
        let mut sum = [[0.0f64; PARTIAL_SUMS]; 3];
        let full = row.len() / PARTIAL_SUMS * PARTIAL_SUMS;
        for (start, w) in (0..full).step_by(PARTIAL_SUMS).zip(row.chunks_exact(PARTIAL_SUMS)) {
            let (x, y, z) =
                (&self.x[start..start + PARTIAL_SUMS], &self.y[start..start + PARTIAL_SUMS], &self.z[start..start + PARTIAL_SUMS]);
            for lane in 0..PARTIAL_SUMS {
                sum[0][lane] += w[lane] * x[lane];
                sum[1][lane] += w[lane] * y[lane];
                sum[2][lane] += w[lane] * z[lane];
            }
        }
        for i in full..row.len() {
            sum[0][0] += row[i] * self.x[i];
            sum[1][0] += row[i] * self.y[i];
            sum[2][0] += row[i] * self.z[i];
        }
        let total = |s: [f64; PARTIAL_SUMS]| (s[0] + s[1]) + (s[2] + s[3]);
        DVec3::new(total(sum[0]), total(sum[1]), total(sum[2]))
    }
}

/// Runs `work(state, points, outputs)` over consecutive groups of at most
/// [`super::weights::LANES`] points in parallel, `outputs` being the `outputs_per_point`
/// elements of `out` per point of the group. `work` returns a bit mask of the group's points
/// whose weights are undefined; the call then fails with the lowest such index (all points
/// are still visited, so the index does not depend on scheduling). Reports
/// `progress.report(stage, fraction)` from the workers at every whole percent; a cancel
/// stops the remaining chunks and returns [`MvcError::Cancelled`]. Fractions from several
/// workers may arrive slightly out of order.
pub(crate) fn for_each_point_group<T, S>(
    out: &mut [T],
    outputs_per_point: usize,
    stage: &str,
    progress: Progress<'_>,
    init: impl Fn() -> S + Sync + Send,
    work: impl Fn(&mut S, Range<usize>, &mut [T]) -> u32 + Sync + Send,
) -> Result<(), MvcError>
where
    T: Send,
{
    let point_count = out.len() / outputs_per_point;
    progress.report(stage, 0.0)?;
    let completed = AtomicUsize::new(0);
    let first_undefined = AtomicUsize::new(usize::MAX);
    let cancelled = AtomicBool::new(false);
    let outcome = out.par_chunks_mut(POINTS_PER_CHUNK * outputs_per_point).enumerate().try_for_each_init(
        init,
        |state, (chunk_index, chunk)| {
            if cancelled.load(Ordering::Relaxed) {
                return Err(());
            }
            let chunk_start = chunk_index * POINTS_PER_CHUNK;
            for (group_index, outputs) in chunk.chunks_mut(LANES * outputs_per_point).enumerate() {
                let start = chunk_start + group_index * LANES;
                let points = start..start + outputs.len() / outputs_per_point;
                let undefined = work(state, points, outputs);
                if undefined != 0 {
                    first_undefined.fetch_min(start + undefined.trailing_zeros() as usize, Ordering::Relaxed);
                }
            }
            let points = chunk.len() / outputs_per_point;
            let done = completed.fetch_add(points, Ordering::Relaxed) + points;
            if (done - points) * 100 / point_count != done * 100 / point_count
                && progress.report(stage, done as f64 / point_count as f64).is_err()
            {
                cancelled.store(true, Ordering::Relaxed);
                return Err(());
            }
            Ok(())
        },
    );
    if outcome.is_err() || cancelled.load(Ordering::Relaxed) {
        return Err(MvcError::Cancelled);
    }
    match first_undefined.load(Ordering::Relaxed) {
        usize::MAX => Ok(()),
        index => Err(MvcError::WeightsUndefined { index }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn apply_matches_a_plain_sum_for_every_tail_length() {
        for n in 1..12 {
            let positions: Vec<DVec3> =
                (0..n).map(|i| DVec3::new(i as f64, 2.0 * i as f64 + 1.0, -(i as f64))).collect();
            let row: Vec<f64> = (0..n).map(|i| 0.5 + i as f64 * 0.25).collect();
            let expected: DVec3 = positions.iter().zip(&row).map(|(p, w)| *p * *w).sum();
            let got = CagePositions::new(&positions, n).unwrap().apply(&row);
            assert!((got - expected).length() < 1e-12, "n = {n}: {got} vs {expected}");
        }
    }

    #[test]
    fn cage_positions_are_checked() {
        let positions = [DVec3::ZERO, DVec3::new(0.0, f64::INFINITY, 0.0)];
        assert_eq!(
            CagePositions::new(&positions, 3).err(),
            Some(MvcError::CageVertexCountMismatch { expected: 3, actual: 2 })
        );
        assert_eq!(
            CagePositions::new(&positions, 2).err(),
            Some(MvcError::NonFiniteCageVertex { index: 1 })
        );
    }

    #[test]
    fn points_are_checked() {
        assert_eq!(check_points(&[]), Err(MvcError::EmptyPoints));
        assert_eq!(
            check_points(&[DVec3::ZERO, DVec3::ONE, DVec3::new(f64::NAN, 0.0, 0.0)]),
            Err(MvcError::NonFinitePoint { index: 2 })
        );
    }

    #[test]
    fn groups_cover_every_point_once_and_report_the_lowest_undefined_index() {
        let mut out = vec![0.0; 1001];
        let err = for_each_point_group(&mut out, 1, "t", Progress::none(), || (), |_, points, o| {
            assert!(points.len() <= LANES && points.len() == o.len());
            let mut undefined = 0;
            for (lane, (i, slot)) in points.zip(o.iter_mut()).enumerate() {
                *slot += i as f64;
                if i == 700 || i == 333 {
                    undefined |= 1 << lane;
                }
            }
            undefined
        });
        assert_eq!(err, Err(MvcError::WeightsUndefined { index: 333 }));
        assert!(out.iter().enumerate().all(|(i, v)| *v == i as f64));
    }

    #[test]
    fn a_cancel_stops_with_cancelled() {
        let mut out = vec![0.0; 1000];
        let stop = |_: &str, fraction: f64| fraction < 0.5;
        let err = for_each_point_group(&mut out, 1, "t", Progress::new(&stop), || (), |_, _, _| 0);
        assert_eq!(err, Err(MvcError::Cancelled));
    }
}
