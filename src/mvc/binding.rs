//! [`Binding`]: the mean value weights of a point set with respect to a template cage,
//! stored so that the points follow any cage of the same connectivity quickly.

use super::rows::{check_points, for_each_point_group, CagePositions, POINTS_PER_CHUNK};
use super::{MvcCage, MvcError, MvcScratch};
use crate::progress::Progress;
use glam::DVec3;
use rayon::prelude::*;

/// Mean value weights of points bound to a closed triangle cage: one row of
/// `cage_vertex_count` weights per point, row after row, stored as f32 (computed in f64).
///
/// Why f32: deforming streams every weight from memory once, and at the paper's size
/// (76,561 points, 508 cage vertices) f64 rows are 311 MB, which a two-core machine reading
/// ~10 GB/s cannot stream in the 20 ms goal; f32 rows are 155 MB. Deformation divides by
/// the sum of the stored weights, so affine maps stay exact to f64 rounding and the
/// rounding only moves the weighted barycentre: measured 2e-9 of the cage diagonal
/// (`cargo bench --bench mvc`), far inside the 1e-6 budget. The weights of one point at
/// full f64 precision come from [`super::MvcCage::weights`].
///
/// Memory: `4 * point_count * cage_vertex_count` bytes. For point sets too large to
/// store, use [`super::map_points`], which gives the same bits without keeping the weights.
#[derive(Clone)]
pub struct Binding {
    triangles: Vec<[u32; 3]>,
    cage_vertex_count: usize,
    point_count: usize,
    weights: Vec<f32>,
}

impl std::fmt::Debug for Binding {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Binding")
            .field("point_count", &self.point_count)
            .field("cage_vertex_count", &self.cage_vertex_count)
            .field("cage_triangle_count", &self.triangles.len())
            .finish_non_exhaustive()
    }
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
        let mut weights = vec![0.0f32; points.len() * vertex_count];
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
    /// w_pi cage_positions[i] / sum_i w_pi`, points in parallel. `out` must hold
    /// [`Binding::point_count`] points and is written only on success. The cage's
    /// triangles are assumed to be the bound ones; use [`Binding::deform_with_triangles`] to
    /// have them checked. Errors: [`MvcError::CageVertexCountMismatch`],
    /// [`MvcError::NonFiniteCageVertex`], [`MvcError::OutputLengthMismatch`].
    pub fn deform(&self, cage_positions: &[DVec3], out: &mut [DVec3]) -> Result<(), MvcError> {
        let cage = CagePositions::new(cage_positions, self.cage_vertex_count)?;
        if out.len() != self.point_count {
            return Err(MvcError::OutputLengthMismatch {
                expected: self.point_count,
                actual: out.len(),
            });
        }
        out.par_chunks_mut(POINTS_PER_CHUNK)
            .zip(
                self.weights
                    .par_chunks(POINTS_PER_CHUNK * self.cage_vertex_count),
            )
            .for_each(|(points, rows)| {
                for (point, row) in points
                    .iter_mut()
                    .zip(rows.chunks_exact(self.cage_vertex_count))
                {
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
        match self
            .triangles
            .iter()
            .zip(cage_triangles)
            .position(|(a, b)| a != b)
        {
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
    pub fn weights(&self, index: usize) -> Option<&[f32]> {
        (index < self.point_count).then(|| {
            &self.weights[index * self.cage_vertex_count..(index + 1) * self.cage_vertex_count]
        })
    }

    /// Bytes held by the stored weights.
    pub fn weight_bytes(&self) -> usize {
        self.weights.len() * std::mem::size_of::<f32>()
    }
}

#[cfg(test)]
mod tests {
    use super::super::map_points;
    use super::super::test_cages::{
        point_inside_star, star_cage, test_size, voxel_human, TestCage, TestRng,
    };
    use super::*;

    fn star_points(count: usize) -> (TestCage, Vec<DVec3>) {
        let cage = star_cage();
        let mut rng = TestRng::new(99);
        let points = (0..count)
            .map(|_| point_inside_star(&cage, &mut rng))
            .collect();
        (cage, points)
    }

    fn max_distance(a: &[DVec3], b: &[DVec3]) -> f64 {
        a.iter()
            .zip(b)
            .map(|(p, q)| (*p - *q).length())
            .fold(0.0, f64::max)
    }

    #[test]
    fn deforming_with_the_template_cage_reproduces_the_points() {
        for (cage, points) in [star_points(test_size(500)), {
            let human = voxel_human();
            let mut rng = TestRng::new(4);
            let points = (0..test_size(500))
                .map(|_| human.random_inside(&mut rng))
                .collect();
            (human.cage, points)
        }] {
            let binding =
                Binding::new(&cage.positions, &cage.triangles, &points, Progress::none()).unwrap();
            let mut out = vec![DVec3::ZERO; points.len()];
            binding.deform(&cage.positions, &mut out).unwrap();
            assert!(max_distance(&out, &points) <= 1e-6 * cage.diagonal());
        }
    }

    #[test]
    fn affine_cage_motions_move_points_affinely() {
        let (cage, points) = star_points(test_size(300));
        let binding =
            Binding::new(&cage.positions, &cage.triangles, &points, Progress::none()).unwrap();
        let linear = glam::DMat3::from_cols_array(&[0.9, 0.3, 0.0, -0.2, 1.1, 0.1, 0.05, 0.0, 1.4]);
        let shift = DVec3::new(1e3, -250.0, 40.0);
        let target: Vec<DVec3> = cage.positions.iter().map(|p| linear * *p + shift).collect();
        let mut out = vec![DVec3::ZERO; points.len()];
        binding.deform(&target, &mut out).unwrap();
        let expected: Vec<DVec3> = points.iter().map(|p| linear * *p + shift).collect();
        // Far from the origin too: the error is relative to the cage, not to the coordinates.
        assert!(max_distance(&out, &expected) <= 1e-6 * cage.diagonal());
    }

    #[test]
    fn results_are_bit_identical_on_one_and_two_threads() {
        let (cage, points) = star_points(test_size(1000));
        let target: Vec<DVec3> = cage
            .positions
            .iter()
            .map(|p| *p * DVec3::new(1.2, 0.8, 1.0) + DVec3::X)
            .collect();
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap();
            pool.install(|| {
                let binding =
                    Binding::new(&cage.positions, &cage.triangles, &points, Progress::none())
                        .unwrap();
                let mut deformed = vec![DVec3::ZERO; points.len()];
                binding.deform(&target, &mut deformed).unwrap();
                let mapped = map_points(
                    &cage.positions,
                    &cage.triangles,
                    &target,
                    &points,
                    Progress::none(),
                )
                .unwrap();
                (binding.weights.clone(), deformed, mapped)
            })
        };
        let (weights_1, deformed_1, mapped_1) = run(1);
        let (weights_2, deformed_2, mapped_2) = run(2);
        let bits = |v: &[f32]| v.iter().map(|w| w.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&weights_1), bits(&weights_2));
        assert_eq!(deformed_1, deformed_2);
        assert_eq!(mapped_1, mapped_2);
        assert_eq!(
            mapped_1, deformed_1,
            "streaming map must equal bind + deform bit for bit"
        );
    }

    #[test]
    fn connectivity_and_sizes_are_checked() {
        let (cage, points) = star_points(10);
        let binding =
            Binding::new(&cage.positions, &cage.triangles, &points, Progress::none()).unwrap();
        let mut out = vec![DVec3::ZERO; points.len()];
        assert_eq!(
            binding.deform(&cage.positions[1..], &mut out),
            Err(MvcError::CageVertexCountMismatch {
                expected: 642,
                actual: 641
            })
        );
        let mut bad = cage.positions.clone();
        bad[5].z = f64::NAN;
        assert_eq!(
            binding.deform(&bad, &mut out),
            Err(MvcError::NonFiniteCageVertex { index: 5 })
        );
        assert_eq!(
            binding.deform(&cage.positions, &mut out[1..]),
            Err(MvcError::OutputLengthMismatch {
                expected: 10,
                actual: 9
            })
        );
        let mut other = cage.triangles.clone();
        other[7] = [other[7][1], other[7][2], other[7][0]];
        assert_eq!(
            binding.deform_with_triangles(&cage.positions, &other, &mut out),
            Err(MvcError::CageTriangleMismatch {
                index: 7,
                expected: cage.triangles[7],
                actual: other[7]
            })
        );
        assert_eq!(
            binding.deform_with_triangles(&cage.positions, &cage.triangles[1..], &mut out),
            Err(MvcError::CageTriangleCountMismatch {
                expected: 1280,
                actual: 1279
            })
        );
        assert_eq!(
            binding.deform_with_triangles(&cage.positions, &cage.triangles, &mut out),
            Ok(())
        );
        assert_eq!(
            (binding.point_count(), binding.cage_vertex_count()),
            (10, 642)
        );
        assert_eq!(binding.weight_bytes(), 10 * 642 * 4);
        assert!(binding.weights(9).is_some() && binding.weights(10).is_none());
        assert_eq!(binding.triangles(), &cage.triangles[..]);
    }

    #[test]
    fn bad_points_and_cages_are_rejected() {
        let (cage, mut points) = star_points(10);
        let bind = |points: &[DVec3]| {
            Binding::new(&cage.positions, &cage.triangles, points, Progress::none()).err()
        };
        assert_eq!(bind(&[]), Some(MvcError::EmptyPoints));
        points[3] = DVec3::new(0.0, f64::INFINITY, 0.0);
        assert_eq!(bind(&points), Some(MvcError::NonFinitePoint { index: 3 }));
        assert_eq!(
            Binding::new(
                &cage.positions,
                &cage.triangles[1..],
                &points,
                Progress::none()
            )
            .err()
            .map(|e| matches!(e, MvcError::OpenCage { .. })),
            Some(true)
        );
        points[3] = DVec3::ZERO;
        points[6] = DVec3::splat(1e300);
        assert_eq!(bind(&points), Some(MvcError::WeightsUndefined { index: 6 }));
        let map = |target: &[DVec3]| {
            map_points(
                &cage.positions,
                &cage.triangles,
                target,
                &points,
                Progress::none(),
            )
            .err()
        };
        assert_eq!(
            map(&cage.positions[..3]),
            Some(MvcError::CageVertexCountMismatch {
                expected: 642,
                actual: 3
            })
        );
    }

    #[test]
    fn progress_reaches_one_and_cancelling_returns_nothing() {
        // Ten chunks of points: each finishes a tenth, so each reports once.
        let (cage, points) = star_points(10 * POINTS_PER_CHUNK);
        let seen = std::sync::Mutex::new(Vec::new());
        let record = |stage: &str, fraction: f64| {
            seen.lock().unwrap().push((stage.to_string(), fraction));
            true
        };
        Binding::new(
            &cage.positions,
            &cage.triangles,
            &points,
            Progress::new(&record),
        )
        .unwrap();
        let seen = seen.into_inner().unwrap();
        assert!(seen.iter().all(|(stage, _)| stage == "bind"));
        assert_eq!(seen.len(), 11, "{seen:?}");
        assert_eq!(seen.first().map(|s| s.1), Some(0.0));
        let mut fractions: Vec<f64> = seen.iter().map(|s| s.1).collect();
        fractions.sort_by(f64::total_cmp);
        assert_eq!(
            fractions,
            (0..=10).map(|i| i as f64 / 10.0).collect::<Vec<_>>()
        );
        let cancel = |_: &str, fraction: f64| fraction < 0.3;
        assert_eq!(
            Binding::new(
                &cage.positions,
                &cage.triangles,
                &points,
                Progress::new(&cancel)
            )
            .err(),
            Some(MvcError::Cancelled)
        );
        let target = cage.positions.clone();
        assert_eq!(
            map_points(
                &cage.positions,
                &cage.triangles,
                &target,
                &points,
                Progress::new(&cancel)
            )
            .err(),
            Some(MvcError::Cancelled)
        );
    }
}
