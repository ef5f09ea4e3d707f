//! Accuracy tests of the mean value weight kernel against linear precision, a literal
//! implementation of Ju et al.'s pseudocode, and points at and near cage features.

use super::super::test_cages::{
    icosphere, point_inside_star, star_cage, test_size, voxel_human, TestCage, TestRng,
};
use super::*;

/// Ju, Schaefer & Warren 2005, Figure 3, transcribed literally (slow; the reference).
fn literal_ju(positions: &[DVec3], triangles: &[[u32; 3]], x: DVec3) -> Vec<f64> {
    let eps = 1e-12;
    let n = positions.len();
    let mut weights = vec![0.0; n];
    let mut d = vec![0.0; n];
    let mut u = vec![DVec3::ZERO; n];
    for j in 0..n {
        d[j] = (positions[j] - x).length();
        if d[j] < eps {
            weights[j] = 1.0;
            return weights;
        }
        u[j] = (positions[j] - x) / d[j];
    }
    let mut total = 0.0;
    for t in triangles {
        let p = t.map(|c| c as usize);
        let theta: [f64; 3] = [0, 1, 2].map(|i| {
            let l = (u[p[(i + 1) % 3]] - u[p[(i + 2) % 3]]).length();
            2.0 * (l / 2.0).asin()
        });
        let h = (theta[0] + theta[1] + theta[2]) / 2.0;
        if std::f64::consts::PI - h < eps {
            let mut on_face = vec![0.0; n];
            for i in 0..3 {
                on_face[p[i]] = theta[i].sin() * d[p[(i + 2) % 3]] * d[p[(i + 1) % 3]];
            }
            let sum: f64 = on_face.iter().sum();
            return on_face.iter().map(|w| w / sum).collect();
        }
        let c: [f64; 3] = [0, 1, 2].map(|i| {
            2.0 * h.sin() * (h - theta[i]).sin()
                / (theta[(i + 1) % 3].sin() * theta[(i + 2) % 3].sin())
                - 1.0
        });
        let sign = u[p[0]].dot(u[p[1]].cross(u[p[2]])).signum();
        let s = c.map(|ci| sign * (1.0 - ci * ci).max(0.0).sqrt());
        if c.iter().any(|ci| ci.abs() >= 1.0) || s.iter().any(|si| si.abs() <= eps) {
            continue;
        }
        for i in 0..3 {
            let (next, prev) = ((i + 1) % 3, (i + 2) % 3);
            let w = (theta[i] - c[next] * theta[prev] - c[prev] * theta[next])
                / (d[p[i]] * theta[next].sin() * s[prev]);
            weights[p[i]] += w;
            total += w;
        }
    }
    weights.iter().map(|w| w / total).collect()
}

fn weights_of(cage: &TestCage, x: DVec3) -> Vec<f64> {
    let mut w = vec![0.0; cage.positions.len()];
    mean_value_weights(&cage.positions, &cage.triangles, x, &mut w).unwrap();
    w
}

struct Evaluator {
    cage: MvcCage,
    scratch: MvcScratch,
    weights: Vec<f64>,
}

impl Evaluator {
    fn new(cage: &TestCage) -> Self {
        let cage = MvcCage::new(&cage.positions, &cage.triangles).unwrap();
        let scratch = MvcScratch::new(&cage);
        let weights = vec![0.0; cage.vertex_count()];
        Evaluator {
            cage,
            scratch,
            weights,
        }
    }

    fn eval(&mut self, x: DVec3) -> &[f64] {
        self.cage
            .weights(x, &mut self.scratch, &mut self.weights)
            .unwrap();
        &self.weights
    }

    /// (|sum w_i v_i - x|, |sum w_i - 1|), all weights checked finite.
    fn errors(&mut self, x: DVec3) -> (f64, f64) {
        let positions = self.cage.positions().to_vec();
        let w = self.eval(x);
        assert!(w.iter().all(|w| w.is_finite()), "non-finite weight at {x}");
        let image: DVec3 = w.iter().zip(&positions).map(|(w, p)| *p * *w).sum();
        let sum: f64 = w.iter().sum();
        ((image - x).length(), (sum - 1.0).abs())
    }
}

/// Whether `p` is inside the star-shaped (about the origin) cage: the ray from the origin
/// through `p` meets the surface beyond `p` (Moller-Trumbore).
fn star_contains(cage: &TestCage, p: DVec3) -> bool {
    let direction = p.normalize();
    for t in 0..cage.triangles.len() {
        let [a, b, c] = cage.corners(t);
        let (e1, e2) = (b - a, c - a);
        let q = direction.cross(e2);
        let det = e1.dot(q);
        if det.abs() < 1e-300 {
            continue;
        }
        let s = -a;
        let r = s.cross(e1);
        let (bu, bv) = (s.dot(q) / det, direction.dot(r) / det);
        let distance = e2.dot(r) / det;
        if bu >= 0.0 && bv >= 0.0 && bu + bv <= 1.0 && distance > 0.0 {
            return p.length() < distance;
        }
    }
    false
}

/// Number of edges where the cage folds inwards (the neighbour's far corner lies on the
/// outer side of a triangle's plane).
fn reflex_edge_count(cage: &TestCage) -> usize {
    let mut by_edge = std::collections::HashMap::new();
    for (t, corners) in cage.triangles.iter().enumerate() {
        for k in 0..3 {
            by_edge.insert(
                [corners[k], corners[(k + 1) % 3]],
                (t, corners[(k + 2) % 3]),
            );
        }
    }
    let mut count = 0;
    for (&[a, b], &(t, _)) in &by_edge {
        let (_, far) = by_edge[&[b, a]];
        let [p, q, r] = cage.corners(t);
        let normal = (q - p).cross(r - p).normalize();
        if (cage.positions[far as usize] - cage.positions[a as usize]).dot(normal) > 1e-9 {
            count += 1;
        }
    }
    count / 2
}

fn check_random_interior(
    cage: &TestCage,
    count: usize,
    mut sample: impl FnMut(&mut TestRng) -> DVec3,
) -> (f64, f64) {
    let mut evaluator = Evaluator::new(cage);
    let diagonal = cage.diagonal();
    let mut rng = TestRng::new(17);
    let (mut worst_reproduction, mut worst_sum) = (0.0f64, 0.0f64);
    for _ in 0..count {
        let x = sample(&mut rng);
        let (reproduction, sum) = evaluator.errors(x);
        worst_reproduction = worst_reproduction.max(reproduction / diagonal);
        worst_sum = worst_sum.max(sum);
    }
    (worst_reproduction, worst_sum)
}

#[test]
fn test_cages_are_non_convex_and_sampled_inside() {
    let cage = star_cage();
    let mut rng = TestRng::new(3);
    for _ in 0..200 {
        assert!(star_contains(&cage, point_inside_star(&cage, &mut rng)));
    }
    assert!(
        reflex_edge_count(&cage) > 100,
        "{}",
        reflex_edge_count(&cage)
    );
    assert!(reflex_edge_count(&voxel_human().cage) > 10);
}

#[test]
fn star_cage_random_interior_points_reproduce_to_1e10_of_the_diagonal() {
    let cage = star_cage();
    let (reproduction, sum) = check_random_interior(&cage, test_size(10_000), |rng| {
        point_inside_star(&cage, rng)
    });
    assert!(
        reproduction <= 1e-10,
        "worst reproduction {reproduction:e} of the diagonal"
    );
    assert!(sum <= 1e-12, "worst |sum w - 1| {sum:e}");
}

#[test]
fn voxel_human_random_interior_points_reproduce_to_1e10_of_the_diagonal() {
    let human = voxel_human();
    let (reproduction, sum) = check_random_interior(&human.cage, test_size(10_000), |rng| {
        human.random_inside(rng)
    });
    assert!(
        reproduction <= 1e-10,
        "worst reproduction {reproduction:e} of the diagonal"
    );
    assert!(sum <= 1e-12, "worst |sum w - 1| {sum:e}");
}

#[test]
fn jittered_voxel_human_reproduces_to_1e10_of_the_diagonal() {
    let human = voxel_human();
    let mut rng = TestRng::new(5);
    let mut cage = TestCage {
        positions: human.cage.positions.clone(),
        triangles: human.cage.triangles.clone(),
    };
    for p in &mut cage.positions {
        *p += rng.in_box(DVec3::splat(-0.05), DVec3::splat(0.05));
    }
    // Voxel interiors shrunk by more than the jitter stay inside.
    let (reproduction, sum) = check_random_interior(&cage, test_size(2_000), |rng| loop {
        let p = human.random_inside(rng);
        let fraction = p - p.floor();
        if fraction.min_element() > 0.1 && fraction.max_element() < 0.9 {
            return p;
        }
    });
    assert!(reproduction <= 1e-10, "worst reproduction {reproduction:e}");
    assert!(sum <= 1e-12, "worst |sum w - 1| {sum:e}");
}

#[test]
fn affine_cage_maps_carry_points_affinely() {
    let cage = star_cage();
    let mut evaluator = Evaluator::new(&cage);
    let linear = glam::DMat3::from_cols_array(&[1.3, 0.2, -0.4, 0.1, 0.7, 0.3, -0.5, 0.25, 1.9]);
    let translation = DVec3::new(4.0, -2.5, 7.0);
    let target: Vec<DVec3> = cage
        .positions
        .iter()
        .map(|p| linear * *p + translation)
        .collect();
    let target_diagonal = TestCage {
        positions: target.clone(),
        triangles: vec![],
    }
    .diagonal();
    let mut rng = TestRng::new(8);
    for _ in 0..test_size(500) {
        let x = point_inside_star(&cage, &mut rng);
        let w = evaluator.eval(x);
        let identity: DVec3 = w.iter().zip(&cage.positions).map(|(w, p)| *p * *w).sum();
        let mapped: DVec3 = w.iter().zip(&target).map(|(w, p)| *p * *w).sum();
        assert!((identity - x).length() <= 1e-9 * cage.diagonal());
        assert!((mapped - (linear * x + translation)).length() <= 1e-9 * target_diagonal);
    }
}

#[test]
fn weights_agree_with_the_literal_pseudocode_at_generic_points() {
    for cage in [star_cage(), voxel_human().cage] {
        let mut evaluator = Evaluator::new(&cage);
        let mut rng = TestRng::new(11);
        let mut worst = 0.0f64;
        for _ in 0..test_size(300) {
            let x = if cage.positions.len() == 642 {
                point_inside_star(&cage, &mut rng)
            } else {
                voxel_human().random_inside(&mut rng)
            };
            let reference = literal_ju(&cage.positions, &cage.triangles, x);
            let fast = evaluator.eval(x);
            for (a, b) in fast.iter().zip(&reference) {
                worst = worst.max((a - b).abs());
            }
        }
        assert!(worst <= 1e-10, "largest difference {worst:e}");
    }
}

/// Points at `fraction` mean edge lengths from a feature point, along `direction`.
fn near_feature_points(cage: &TestCage) -> Vec<(DVec3, DVec3)> {
    let mut features = Vec::new();
    for t in (0..cage.triangles.len()).step_by(37 * 1000 / test_size(1000)) {
        let [a, b, c] = cage.corners(t);
        let normal = (b - a).cross(c - a).normalize();
        let tangent = (b - a).normalize();
        features.push((a * 0.2 + b * 0.3 + c * 0.5, normal)); // face interior
        features.push((a.lerp(b, 0.37), normal)); // edge
        features.push((
            a.lerp(b, 0.37),
            (normal + tangent.cross(normal) * 0.5).normalize(),
        ));
        features.push((a, normal)); // vertex
        features.push((a, (normal - tangent).normalize()));
    }
    features
}

fn check_near_features(cage: &TestCage) -> f64 {
    let mut evaluator = Evaluator::new(cage);
    let length = cage.mean_edge_length();
    let mut worst = 0.0f64;
    for (feature, direction) in near_feature_points(cage) {
        for fraction in [0.0, 1e-12, 1e-9, 1e-6, 1e-3] {
            for side in [1.0, -1.0] {
                let x = feature + direction * (side * fraction * length);
                let (reproduction, sum) = evaluator.errors(x);
                assert!(sum <= 1e-10, "sum off by {sum:e} at {fraction:e} edges");
                worst = worst.max(reproduction / length);
            }
        }
    }
    worst
}

#[test]
fn points_near_and_on_features_stay_finite_and_reproduce() {
    let star = check_near_features(&star_cage());
    let human = check_near_features(&voxel_human().cage);
    assert!(
        star <= 1e-8 && human <= 1e-8,
        "worst reproduction: star {star:e}, human {human:e} edge lengths"
    );
}

#[test]
fn exact_vertex_edge_and_face_points_get_their_interpolation_weights() {
    let cage = star_cage();
    let mut evaluator = Evaluator::new(&cage);
    let [ia, ib, ic] = cage.triangles[100].map(|c| c as usize);
    let (a, b, c) = (cage.positions[ia], cage.positions[ib], cage.positions[ic]);
    let w = evaluator.eval(a).to_vec();
    assert_eq!(w[ia], 1.0);
    assert_eq!(w.iter().filter(|w| **w != 0.0).count(), 1);
    let w = evaluator.eval(a.lerp(b, 0.25)).to_vec();
    assert!(
        (w[ia] - 0.75).abs() < 1e-12 && (w[ib] - 0.25).abs() < 1e-12,
        "{} {}",
        w[ia],
        w[ib]
    );
    let w = evaluator.eval(a * 0.2 + b * 0.3 + c * 0.5).to_vec();
    assert!(
        (w[ia] - 0.2).abs() < 1e-12 && (w[ib] - 0.3).abs() < 1e-12 && (w[ic] - 0.5).abs() < 1e-12
    );
}

/// The planes of the voxel human's shoulder bars (y = 11) and of its crotch (y = 6) cut
/// through the torso: crossing them, the weights must change continuously.
#[test]
fn crossing_the_plane_of_a_face_outside_it_is_continuous() {
    let human = voxel_human();
    let mut evaluator = Evaluator::new(&human.cage);
    for base in [
        DVec3::new(3.3, 11.0, 1.1),
        DVec3::new(2.2, 6.0, 0.7),
        DVec3::new(1.5, 8.25, 1.0),
    ] {
        let on_plane = evaluator.eval(base).to_vec();
        for offset in [1e-15, 1e-13, 1e-11, 1e-9, 1e-7, 1e-5, 1e-3] {
            for side in [1.0, -1.0] {
                let moved = evaluator.eval(base + DVec3::Y * (side * offset)).to_vec();
                let change = moved
                    .iter()
                    .zip(&on_plane)
                    .map(|(a, b)| (a - b).abs())
                    .fold(0.0, f64::max);
                assert!(
                    change <= 2.0 * offset + 1e-13,
                    "weights jump by {change:e} at offset {offset:e} from {base}"
                );
            }
        }
    }
}

#[test]
fn outside_points_are_finite_and_still_reproduce() {
    let cage = star_cage();
    let mut evaluator = Evaluator::new(&cage);
    let mut rng = TestRng::new(21);
    let diagonal = cage.diagonal();
    let mut negative_seen = false;
    for _ in 0..test_size(300) {
        let x = rng.unit_vector() * rng.range(1.5, 10.0);
        assert!(!star_contains(&cage, x));
        let (reproduction, sum) = evaluator.errors(x);
        assert!(
            reproduction <= 1e-9 * x.length().max(diagonal),
            "reproduction {reproduction:e} at {x}"
        );
        assert!(sum <= 1e-12);
        negative_seen |= evaluator.eval(x).iter().any(|w| *w < 0.0);
    }
    assert!(negative_seen);
}

#[test]
fn orientation_and_triangle_order_do_not_change_the_weights() {
    let cage = icosphere(2);
    let flipped: Vec<[u32; 3]> = cage
        .triangles
        .iter()
        .rev()
        .map(|&[a, b, c]| [a, c, b])
        .collect();
    let flipped = TestCage {
        positions: cage.positions.clone(),
        triangles: flipped,
    };
    let x = DVec3::new(0.2, -0.3, 0.1);
    for (a, b) in weights_of(&cage, x).iter().zip(&weights_of(&flipped, x)) {
        assert!((a - b).abs() < 1e-14);
    }
}

/// Gauss-Legendre nodes and weights on [0, 1] (Newton on the Legendre recurrence).
fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    (0..n)
        .map(|i| {
            let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
            loop {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=n {
                    (p0, p1) = (
                        p1,
                        ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64,
                    );
                }
                let derivative = n as f64 * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / derivative;
                x -= step;
                if step.abs() < 1e-16 {
                    let weight = 2.0 / ((1.0 - x * x) * derivative * derivative);
                    return ((1.0 - x) / 2.0, weight / 2.0);
                }
            }
        })
        .collect()
}

/// `2 d_k w_k`, where `w_k = integral over the triangle of phi_k(y) n.(y - x) / |y - x|^4`
/// is the triangle's mean value weight of corner `k` (its projection onto the unit sphere
/// around `x`, weighted by `phi_k / |y - x|`), by a Duffy-mapped Gauss product rule.
fn quadrature_twice_lambda(corners: [DVec3; 3], x: DVec3) -> [f64; 3] {
    let [a, b, c] = corners;
    let area_vector = (b - a).cross(c - a);
    let normal = area_vector.normalize();
    let rule = gauss_legendre(40);
    let mut w = [0.0; 3];
    for &(s, ws) in &rule {
        for &(t, wt) in &rule {
            let y = a + ((b - a) + (c - b) * t) * s;
            let phi = [1.0 - s, s * (1.0 - t), s * t];
            let r = y - x;
            let kernel =
                normal.dot(r) / r.length_squared().powi(2) * area_vector.length() * s * ws * wt;
            for k in 0..3 {
                w[k] += phi[k] * kernel;
            }
        }
    }
    [0, 1, 2].map(|k| 2.0 * (corners[k] - x).length() * w[k])
}

#[test]
fn outside_formula_is_accurate_to_rounding_down_to_the_plane() {
    let corners = [
        DVec3::new(0.0, 0.0, 0.0),
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::new(0.3, 0.8, 0.0),
    ];
    let area_vector = (corners[1] - corners[0]).cross(corners[2] - corners[0]);
    for in_plane in [
        DVec3::new(2.0, 0.5, 0.0),
        DVec3::new(-0.7, -0.9, 0.0),
        DVec3::new(0.5, 1.8, 0.0),
    ] {
        for height in [1e-2, 1e-4, 1e-6, 1e-9, 1e-12, -1e-3, -1e-8] {
            let x = in_plane + DVec3::Z * height;
            let d = corners.map(|c| (c - x).length());
            let u = [0, 1, 2].map(|k| (corners[k] - x) / d[k]);
            let cross = [0, 1, 2].map(|k| u[(k + 1) % 3].cross(u[(k + 2) % 3]));
            let sines = cross.map(|c| c.length());
            let angles = [0, 1, 2].map(|k| sines[k].atan2(u[(k + 1) % 3].dot(u[(k + 2) % 3])));
            let det = area_vector.dot(corners[0] - x) / (d[0] * d[1] * d[2]);
            let outside = outside_plane_weights(det, angles, sines).expect("well conditioned");
            let reference = quadrature_twice_lambda(corners, x);
            for k in 0..3 {
                let error = (outside[k] - reference[k]).abs() / reference[k].abs();
                assert!(
                    error <= 1e-12,
                    "height {height:e}: {outside:?} vs {reference:?}"
                );
            }
        }
    }
}

#[test]
fn errors_name_the_problem() {
    let cage = icosphere(1);
    let mut w = vec![0.0; cage.positions.len()];
    assert_eq!(
        mean_value_weights(
            &cage.positions,
            &cage.triangles,
            DVec3::new(0.0, f64::NAN, 0.0),
            &mut w
        ),
        Err(MvcError::NonFinitePoint { index: 0 })
    );
    let mut short = vec![0.0; 3];
    assert_eq!(
        mean_value_weights(&cage.positions, &cage.triangles, DVec3::ZERO, &mut short),
        Err(MvcError::OutputLengthMismatch {
            expected: cage.positions.len(),
            actual: 3
        })
    );
    assert_eq!(
        mean_value_weights(
            &cage.positions,
            &cage.triangles,
            DVec3::splat(1e300),
            &mut w
        ),
        Err(MvcError::WeightsUndefined { index: 0 })
    );
}

/// The AVX2 and portable builds of the hot loops must give the same bits.
#[cfg(target_arch = "x86_64")]
#[test]
fn avx2_and_portable_kernels_give_the_same_bits() {
    let cage = star_cage();
    let prepared = MvcCage::new(&cage.positions, &cage.triangles).unwrap();
    let mut rng = TestRng::new(123);
    let corners = cage.corners(40);
    let mut groups: Vec<[DVec3; LANES]> = (0..20)
        .map(|_| std::array::from_fn(|_| point_inside_star(&cage, &mut rng)))
        .collect();
    // A group with flattened and captured lanes: on a vertex, on a face, near planes.
    groups.push(std::array::from_fn(|l| match l {
        0 => corners[0],
        1 => (corners[0] + corners[1] + corners[2]) / 3.0,
        _ => corners[0].lerp(corners[1], 0.3 + l as f64 * 0.01) * (1.0 - 1e-7 * l as f64),
    }));
    let run = |avx2: bool, x: &[DVec3; LANES]| {
        let mut scratch = MvcScratch::new(&prepared);
        let mut capture = [Capture::Free; LANES];
        if avx2 {
            // SAFETY: only run when the CPU supports AVX2 (checked below).
            unsafe { prepared.accumulate_avx2(x, &mut scratch, &mut capture) }
        } else {
            prepared.accumulate_portable(x, &mut scratch, &mut capture)
        }
        // Sums of captured lanes are never read (and hold NaNs of any payload).
        let bits: Vec<u64> = scratch
            .sums
            .iter()
            .flat_map(|s| {
                (0..LANES).map(move |l| {
                    if capture[l] == Capture::Free {
                        s[l].to_bits()
                    } else {
                        0
                    }
                })
            })
            .collect();
        (bits, capture)
    };
    if !std::arch::is_x86_feature_detected!("avx2") {
        return;
    }
    for (group, x) in groups.iter().enumerate() {
        let (reference, reference_capture) = run(false, x);
        let (bits, capture) = run(true, x);
        assert_eq!(capture, reference_capture, "group {group}");
        if let Some(first) = bits.iter().zip(&reference).position(|(a, b)| a != b) {
            panic!(
                "group {group}: first difference at vertex {}, lane {}: {} vs {}",
                first / LANES,
                first % LANES,
                f64::from_bits(bits[first]),
                f64::from_bits(reference[first])
            );
        }
    }
}

#[test]
fn arc_length_matches_the_library_atan2_to_a_few_ulps() {
    let mut rng = TestRng::new(77);
    let mut worst_ulps = 0.0f64;
    for i in 0..20_000 {
        // Angles over [0, pi], densest near 0, pi/2 and pi and at the reduction boundaries.
        let angle = match i % 4 {
            0 => rng.range(0.0, std::f64::consts::PI),
            1 => 10f64.powf(rng.range(-12.0, 0.0)),
            2 => std::f64::consts::PI - 10f64.powf(rng.range(-12.0, 0.0)),
            _ => (rng.range(0.0, 8.0).floor() * std::f64::consts::PI / 16.0
                + rng.range(-1e-6, 1e-6))
            .abs(),
        };
        let (sine, cosine) = angle.sin_cos();
        let sine = sine.abs();
        let expected = sine.atan2(cosine);
        let got = angle_over_sine(sine, cosine) * sine;
        let ulp = f64::EPSILON * expected.abs().max(f64::MIN_POSITIVE);
        worst_ulps = worst_ulps.max((got - expected).abs() / ulp);
    }
    // The product by `sine` adds up to an ulp of its own.
    assert!(worst_ulps <= 4.0, "worst error {worst_ulps} ulps");
    assert_eq!(angle_over_sine(0.0, 1.0), 0.0);
    assert!(angle_over_sine(0.0, -1.0).is_finite());
}

#[test]
fn many_points_at_once_give_the_same_bits_as_one_at_a_time() {
    let cage = star_cage();
    let prepared = MvcCage::new(&cage.positions, &cage.triangles).unwrap();
    let mut rng = TestRng::new(6);
    let mut points: Vec<DVec3> = (0..19)
        .map(|_| point_inside_star(&cage, &mut rng))
        .collect();
    points[4] = cage.positions[10];
    let n = prepared.vertex_count();
    let mut scratch = MvcScratch::new(&prepared);
    let mut rows = vec![0.0; points.len() * n];
    prepared
        .weights_for_points(&points, &mut scratch, &mut rows)
        .unwrap();
    for (point, row) in points.iter().zip(rows.chunks_exact(n)) {
        let mut single = vec![0.0; n];
        prepared.weights(*point, &mut scratch, &mut single).unwrap();
        assert_eq!(
            single.iter().map(|w| w.to_bits()).collect::<Vec<_>>(),
            row.iter().map(|w| w.to_bits()).collect::<Vec<_>>()
        );
    }
    points[13].x = f64::NAN;
    assert_eq!(
        prepared.weights_for_points(&points, &mut scratch, &mut rows),
        Err(MvcError::NonFinitePoint { index: 13 })
    );
    points[13] = DVec3::splat(1e300);
    assert_eq!(
        prepared.weights_for_points(&points, &mut scratch, &mut rows),
        Err(MvcError::WeightsUndefined { index: 13 })
    );
    assert_eq!(
        prepared.weights_for_points(&points, &mut scratch, &mut rows[1..]),
        Err(MvcError::OutputLengthMismatch {
            expected: 19 * n,
            actual: 19 * n - 1
        })
    );
}

/// A closed cage with a zero-area triangle: a tetrahedron whose edge 0-1 is split by its
/// exact midpoint 4 on one side only, closed by the collinear triangle (4, 0, 1).
#[test]
fn zero_area_triangles_are_harmless() {
    let positions = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::Z, DVec3::X * 0.5];
    let triangles = vec![
        [0, 2, 1],
        [0, 4, 3],
        [4, 1, 3],
        [0, 3, 2],
        [1, 2, 3],
        [4, 0, 1],
    ];
    let cage = TestCage {
        positions,
        triangles,
    };
    let prepared = MvcCage::new(&cage.positions, &cage.triangles).unwrap();
    assert_eq!(prepared.kernel_triangles.len(), 5);
    let mut evaluator = Evaluator::new(&cage);
    let mut rng = TestRng::new(2);
    for _ in 0..50 {
        let b = [rng.unit(), rng.unit(), rng.unit(), rng.unit()];
        let total: f64 = b.iter().sum();
        let x = (DVec3::X * b[1] + DVec3::Y * b[2] + DVec3::Z * b[3]) / total;
        let (reproduction, sum) = evaluator.errors(x);
        assert!(
            reproduction <= 1e-12 && sum <= 1e-12,
            "{reproduction:e} {sum:e}"
        );
    }
    for x in [
        DVec3::X * 0.5,
        DVec3::X * 0.2,
        DVec3::X * 0.7,
        DVec3::new(0.3, 0.0, 1e-9),
    ] {
        let (reproduction, _) = evaluator.errors(x);
        assert!(reproduction <= 1e-12, "{reproduction:e} at {x}");
    }
}

/// Accuracy decays with distance (the mean vector of a distant triangle is a small
/// difference of larger terms): for the star cage (diagonal 4.4) the measured worst
/// reproduction error relative to the distance is 2e-15 at distance 3, 1e-12 at 100, 1e-9
/// at 1,000 and 4e-7 at 10,000; the weights stay finite and sum to 1.
#[test]
fn far_points_stay_finite() {
    let cage = star_cage();
    let mut evaluator = Evaluator::new(&cage);
    let mut rng = TestRng::new(31);
    for (distance, tolerance) in [
        (3.0, 1e-14),
        (10.0, 1e-13),
        (1e2, 1e-11),
        (1e3, 1e-8),
        (1e4, 1e-5),
        (1e6, 10.0),
    ] {
        for _ in 0..20 {
            let x = rng.unit_vector() * distance;
            let (reproduction, sum) = evaluator.errors(x);
            assert!(
                reproduction <= tolerance * distance && sum <= 1e-9,
                "at {distance:e}: {reproduction:e} {sum:e}"
            );
        }
    }
}

/// Real data: the MakeHuman template skin (13,380 vertices, triangulated quads) as a
/// cage, and muscle vertices, which sit just under it (a thin fat layer).
#[test]
fn template_skin_as_a_cage_reproduces_muscle_points() {
    let skin = crate::test_meshes::sample_skin("template");
    let muscles =
        crate::io::obj::read_obj(&crate::sample_data::folder().join("template_muscles.obj"))
            .unwrap();
    let cage = TestCage {
        positions: skin.positions,
        triangles: skin.triangles,
    };
    let prepared = MvcCage::new(&cage.positions, &cage.triangles).unwrap();
    let step = muscles.positions.len() / test_size(200);
    let points: Vec<DVec3> = muscles.positions.iter().step_by(step).copied().collect();
    let n = prepared.vertex_count();
    let mut rows = vec![0.0; points.len() * n];
    prepared
        .weights_for_points(&points, &mut MvcScratch::new(&prepared), &mut rows)
        .unwrap();
    let diagonal = cage.diagonal();
    let mut worst = 0.0f64;
    for (point, row) in points.iter().zip(rows.chunks_exact(n)) {
        let image: DVec3 = row.iter().zip(&cage.positions).map(|(w, p)| *p * *w).sum();
        worst = worst.max((image - *point).length() / diagonal);
        assert!((row.iter().sum::<f64>() - 1.0).abs() <= 1e-12);
    }
    println!(
        "skin cage: {} points, worst reproduction {worst:e} of the diagonal",
        points.len()
    );
    assert!(
        worst <= 1e-10,
        "worst reproduction {worst:e} of the diagonal"
    );
}

/// The octahedron with its vertices at the unit axis points, in the order +x, -x, +y, -y,
/// +z, -z, its triangles oriented outwards.
fn octahedron() -> TestCage {
    let positions = vec![
        DVec3::X,
        -DVec3::X,
        DVec3::Y,
        -DVec3::Y,
        DVec3::Z,
        -DVec3::Z,
    ];
    let mut triangles = Vec::new();
    for (x, y) in [(0u32, 2u32), (2, 1), (1, 3), (3, 0)] {
        triangles.push([x, y, 4]);
        triangles.push([y, x, 5]);
    }
    TestCage {
        positions,
        triangles,
    }
}

/// Every edge of `cage` with its two triangles' third corners: `(a, b, c_left, c_right)`.
fn edges_with_faces(cage: &TestCage) -> Vec<(usize, usize, DVec3, DVec3)> {
    let mut faces = std::collections::HashMap::new();
    for t in &cage.triangles {
        for k in 0..3 {
            faces.insert((t[k], t[(k + 1) % 3]), t[(k + 2) % 3]);
        }
    }
    let mut edges = Vec::new();
    for (&(a, b), &c) in &faces {
        if a < b {
            let other = faces[&(b, a)];
            edges.push((
                a as usize,
                b as usize,
                cage.positions[c as usize],
                cage.positions[other as usize],
            ));
        }
    }
    edges.sort_by_key(|e| (e.0, e.1));
    edges
}

/// Worst reproduction (fraction of the diagonal) and worst weight error against the edge's
/// interpolation, over points moved off a point `s` along edge `[a, b]` by `offset`
/// diagonals along the bisector of the two faces' outward normals, both sides.
fn worst_near_edges(cage: &TestCage, along: f64, offset: f64) -> (f64, f64) {
    let mut evaluator = Evaluator::new(cage);
    let diagonal = cage.diagonal();
    let (mut reproduction, mut weight) = (0.0f64, 0.0f64);
    for (a, b, left, right) in edges_with_faces(cage) {
        let (pa, pb) = (cage.positions[a], cage.positions[b]);
        let n_left = (pb - pa).cross(left - pa).normalize();
        let n_right = (pa - pb).cross(right - pb).normalize();
        let bisector = (n_left + n_right).normalize();
        let on_edge = pa.lerp(pb, along);
        for side in [1.0, -1.0] {
            let x = on_edge + bisector * (side * offset * diagonal);
            let (error, sum) = evaluator.errors(x);
            assert!(sum <= 1e-12, "weights sum off by {sum:e} at {x}");
            reproduction = reproduction.max(error / diagonal);
            let w = evaluator.eval(x);
            let mut expected = vec![0.0; w.len()];
            expected[a] = 1.0 - along;
            expected[b] = along;
            let off = w
                .iter()
                .zip(&expected)
                .map(|(w, e)| (w - e).abs())
                .fold(0.0, f64::max);
            weight = weight.max(off);
        }
    }
    (reproduction, weight)
}

/// The minimal case: (0.5, 0.5, 0) moved by 3e-12 along (1, 1, 0) / sqrt 2 lies
/// within 1e-12 diagonals of both faces' planes, projecting just outside both faces.
#[test]
fn a_point_just_outside_an_octahedron_edge_gets_the_edge_weights() {
    let cage = octahedron();
    let mut evaluator = Evaluator::new(&cage);
    let outward = DVec3::new(1.0, 1.0, 0.0).normalize();
    for side in [1.0, -1.0] {
        let x = DVec3::new(0.5, 0.5, 0.0) + outward * (side * 3e-12);
        let w = evaluator.eval(x).to_vec();
        let expected = [0.5, 0.0, 0.5, 0.0, 0.0, 0.0];
        for (w, e) in w.iter().zip(expected) {
            assert!((w - e).abs() <= 1e-9, "weights {w:?} at {x}");
        }
    }
}

/// Every edge of the octahedron and of the non-convex star cage (convex and concave
/// edges), points moved off the edge's midpoint along the faces' normal bisector by 1e-6
/// down to 1e-14 diagonals, outside and inside: they reproduce to 1e-9 of the diagonal,
/// and the weights stay within 1e-9 (plus 100 times the offset, the weights' own slope)
/// of the edge's interpolation.
#[test]
fn points_off_every_edge_reproduce_on_both_sides() {
    for (name, cage) in [("octahedron", octahedron()), ("star", star_cage())] {
        for exponent in 6..=14 {
            let offset = 10f64.powi(-exponent);
            let (reproduction, weight) = worst_near_edges(&cage, 0.5, offset);
            assert!(
                reproduction <= 1e-9 && weight <= 1e-9 + 100.0 * offset,
                "{name} at {offset:e} diagonals: reproduction {reproduction:e}, weights off by {weight:e}"
            );
        }
        let (reproduction, weight) = worst_near_edges(&cage, 0.5, 0.0);
        assert!(
            reproduction <= 1e-12 && weight <= 1e-9,
            "{name} on its edges"
        );
    }
}
