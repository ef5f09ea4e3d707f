//! What binding, deforming and streaming share: input checks, the fixed-order row product
//! `sum_i w_i v_i`, and the chunked parallel loop over points with progress, cancellation
//! and deterministic error reporting.

use super::weights::LANES;
use super::MvcError;
use crate::progress::Progress;
use glam::DVec3;
use rayon::prelude::*;
use std::ops::Range;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Points per parallel work item (a multiple of the kernel's lane count): small enough to
/// balance two cores, large enough to keep the scheduling cost out of sight.
pub(crate) const POINTS_PER_CHUNK: usize = 64;
const _: () = assert!(POINTS_PER_CHUNK % LANES == 0);

/// Partial sums per coordinate in [`CagePositions::apply`]; fixed, so results never
/// depend on the thread count or the instruction set.
const PARTIAL_SUMS: usize = 8;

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

    /// `sum_i w_i v_i / sum_i w_i` in f64 for a stored f32 row (`row.len()` = vertex
    /// count). Dividing by the sum of the rounded weights keeps affine maps exact to f64
    /// rounding: only the rounding's effect on the barycentre, about 6e-8 of the point's
    /// distances to the cage vertices, remains. Lane `l` of [`PARTIAL_SUMS`] partial sums
    /// takes the vertices `i = l mod PARTIAL_SUMS` in order, and the lanes are added in a
    /// fixed tree; the AVX2 version, chosen at run time, performs exactly these operations,
    /// so it gives the same bits as the portable one.
    pub(crate) fn apply(&self, row: &[f32]) -> DVec3 {
        debug_assert_eq!(row.len(), self.x.len());
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx2") {
            // SAFETY: the CPU supports AVX2, checked just above.
            return unsafe { self.apply_avx2(row) };
        }
        self.apply_portable(row)
    }

    fn apply_portable(&self, row: &[f32]) -> DVec3 {
        let mut sums = [[0.0f64; PARTIAL_SUMS]; 4];
        let full = self.full_blocks(row) * PARTIAL_SUMS;
        for (i, weight) in row[..full].iter().enumerate() {
            let (lane, weight) = (i % PARTIAL_SUMS, *weight as f64);
            sums[0][lane] += weight * self.x[i];
            sums[1][lane] += weight * self.y[i];
            sums[2][lane] += weight * self.z[i];
            sums[3][lane] += weight;
        }
        self.finish(sums, row, full)
    }

    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn apply_avx2(&self, row: &[f32]) -> DVec3 {
        use std::arch::x86_64::*;
        let blocks = self.full_blocks(row);
        let mut acc = [_mm256_setzero_pd(); 8];
        for block in 0..blocks {
            let i = block * PARTIAL_SUMS;
            // SAFETY: i + PARTIAL_SUMS <= full_blocks * PARTIAL_SUMS <= the length of `row`
            // and of every coordinate array, so all loads are in bounds; AVX2 is present
            // (the caller's contract).
            unsafe {
                let w = [
                    _mm256_cvtps_pd(_mm_loadu_ps(row.as_ptr().add(i))),
                    _mm256_cvtps_pd(_mm_loadu_ps(row.as_ptr().add(i + 4))),
                ];
                for half in 0..2 {
                    let offset = i + 4 * half;
                    let x = _mm256_loadu_pd(self.x.as_ptr().add(offset));
                    let y = _mm256_loadu_pd(self.y.as_ptr().add(offset));
                    let z = _mm256_loadu_pd(self.z.as_ptr().add(offset));
                    acc[half] = _mm256_add_pd(acc[half], _mm256_mul_pd(w[half], x));
                    acc[2 + half] = _mm256_add_pd(acc[2 + half], _mm256_mul_pd(w[half], y));
                    acc[4 + half] = _mm256_add_pd(acc[4 + half], _mm256_mul_pd(w[half], z));
                    acc[6 + half] = _mm256_add_pd(acc[6 + half], w[half]);
                }
            }
        }
        let mut sums = [[0.0f64; PARTIAL_SUMS]; 4];
        for (quantity, lanes) in sums.iter_mut().enumerate() {
            // SAFETY: each half of `lanes` holds exactly four f64; AVX2 is present.
            unsafe {
                _mm256_storeu_pd(lanes.as_mut_ptr(), acc[2 * quantity]);
                _mm256_storeu_pd(lanes.as_mut_ptr().add(4), acc[2 * quantity + 1]);
            }
        }
        self.finish(sums, row, blocks * PARTIAL_SUMS)
    }

    fn full_blocks(&self, row: &[f32]) -> usize {
        row.len().min(self.x.len()) / PARTIAL_SUMS
    }

    /// Adds the vertices from `tail_start` on to the lanes in order, then sums the lanes.
    fn finish(&self, mut sums: [[f64; PARTIAL_SUMS]; 4], row: &[f32], tail_start: usize) -> DVec3 {
        for (lane, i) in (tail_start..row.len().min(self.x.len())).enumerate() {
            let weight = row[i] as f64;
            sums[0][lane] += weight * self.x[i];
            sums[1][lane] += weight * self.y[i];
            sums[2][lane] += weight * self.z[i];
            sums[3][lane] += weight;
        }
        let total = |s: &[f64; PARTIAL_SUMS]| {
            ((s[0] + s[1]) + (s[2] + s[3])) + ((s[4] + s[5]) + (s[6] + s[7]))
        };
        DVec3::new(total(&sums[0]), total(&sums[1]), total(&sums[2])) / total(&sums[3])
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
    let outcome = out
        .par_chunks_mut(POINTS_PER_CHUNK * outputs_per_point)
        .enumerate()
        .try_for_each_init(init, |state, (chunk_index, chunk)| {
            if cancelled.load(Ordering::Relaxed) {
                return Err(());
            }
            let chunk_start = chunk_index * POINTS_PER_CHUNK;
            for (group_index, outputs) in chunk.chunks_mut(LANES * outputs_per_point).enumerate() {
                let start = chunk_start + group_index * LANES;
                let points = start..start + outputs.len() / outputs_per_point;
                let undefined = work(state, points, outputs);
                if undefined != 0 {
                    first_undefined.fetch_min(
                        start + undefined.trailing_zeros() as usize,
                        Ordering::Relaxed,
                    );
                }
            }
            let points = chunk.len() / outputs_per_point;
            let done = completed.fetch_add(points, Ordering::Relaxed) + points;
            if (done - points) * 100 / point_count != done * 100 / point_count
                && progress
                    .report(stage, done as f64 / point_count as f64)
                    .is_err()
            {
                cancelled.store(true, Ordering::Relaxed);
                return Err(());
            }
            Ok(())
        });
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
    fn apply_matches_a_plain_weighted_mean_for_every_tail_length() {
        for n in 1..20 {
            let positions: Vec<DVec3> = (0..n)
                .map(|i| DVec3::new(i as f64, 2.0 * i as f64 + 1.0, -(i as f64)))
                .collect();
            let row: Vec<f32> = (0..n).map(|i| 0.5 + i as f32 * 0.25).collect();
            let total: f64 = row.iter().map(|w| *w as f64).sum();
            let expected: DVec3 = positions
                .iter()
                .zip(&row)
                .map(|(p, w)| *p * (*w as f64 / total))
                .sum();
            let got = CagePositions::new(&positions, n).unwrap().apply(&row);
            assert!(
                (got - expected).length() < 1e-12,
                "n = {n}: {got} vs {expected}"
            );
        }
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn avx2_and_portable_products_give_the_same_bits() {
        let avx2 = std::arch::is_x86_feature_detected!("avx2");
        let mut state = 1u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.3
        };
        for n in [1, 7, 8, 9, 63, 508] {
            let positions: Vec<DVec3> = (0..n)
                .map(|_| DVec3::new(next(), next(), next()) * 10.0)
                .collect();
            let row: Vec<f32> = (0..n).map(|_| next() as f32).collect();
            let cage = CagePositions::new(&positions, n).unwrap();
            let bits = |p: DVec3| p.to_array().map(f64::to_bits);
            let portable = bits(cage.apply_portable(&row));
            if avx2 {
                // SAFETY: AVX2 checked above.
                assert_eq!(bits(unsafe { cage.apply_avx2(&row) }), portable);
            }
        }
    }

    #[test]
    fn cage_positions_are_checked() {
        let positions = [DVec3::ZERO, DVec3::new(0.0, f64::INFINITY, 0.0)];
        assert_eq!(
            CagePositions::new(&positions, 3).err(),
            Some(MvcError::CageVertexCountMismatch {
                expected: 3,
                actual: 2
            })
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
        let err = for_each_point_group(
            &mut out,
            1,
            "t",
            Progress::none(),
            || (),
            |_, points, o| {
                assert!(points.len() <= LANES && points.len() == o.len());
                let mut undefined = 0;
                for (lane, (i, slot)) in points.zip(o.iter_mut()).enumerate() {
                    *slot += i as f64;
                    if i == 700 || i == 333 {
                        undefined |= 1 << lane;
                    }
                }
                undefined
            },
        );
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
