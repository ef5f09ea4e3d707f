use super::*;
use crate::progress::Progress;
use crate::raycast::TriangleBvh;
use crate::test_meshes::{icosphere, sample_skin, unit_cube, TriangleMesh};
use glam::DVec3;

fn bvh_of(mesh: &TriangleMesh) -> TriangleBvh {
    TriangleBvh::new(&mesh.positions, &mesh.triangles).unwrap()
}

fn transformed(mesh: &TriangleMesh, map: impl Fn(DVec3) -> DVec3) -> TriangleMesh {
    TriangleMesh {
        positions: mesh.positions.iter().map(|&p| map(p)).collect(),
        triangles: mesh.triangles.clone(),
    }
}

fn samples_of(mesh: &TriangleMesh, count: usize) -> Vec<SurfaceSample> {
    sample_surface(
        &mesh.positions,
        &mesh.triangles,
        SampleDensity::Total(count),
        1,
    )
    .unwrap()
}

fn area(mesh: &TriangleMesh, face: usize) -> f64 {
    let [a, b, c] = mesh.triangles[face].map(|i| mesh.positions[i as usize]);
    0.5 * (b - a).cross(c - a).length()
}

#[test]
fn sampling_gives_every_vertex_and_each_face_its_share() {
    let sphere = icosphere(2);
    let samples = samples_of(&sphere, 10_000);
    assert_eq!(samples.len(), sphere.positions.len() + 10_000);
    for (vertex, sample) in samples.iter().take(sphere.positions.len()).enumerate() {
        assert_eq!(sample.point, sphere.positions[vertex]);
    }
    let total_area: f64 = (0..sphere.triangles.len()).map(|f| area(&sphere, f)).sum();
    let mut per_face = vec![0usize; sphere.triangles.len()];
    for sample in &samples[sphere.positions.len()..] {
        per_face[sample.face as usize] += 1;
        let corners = sphere.triangles[sample.face as usize].map(|i| sphere.positions[i as usize]);
        let on_face: DVec3 = (0..3).map(|k| corners[k] * sample.barycentric[k]).sum();
        assert!(on_face.distance(sample.point) < 1e-15);
        assert!(sample.barycentric.iter().all(|w| (0.0..=1.0).contains(w)));
    }
    for (face, &count) in per_face.iter().enumerate() {
        let share = area(&sphere, face) / total_area * 10_000.0;
        assert!(
            (count as f64 - share).abs() < 1.0 + 1e-9,
            "face {face}: {count} samples for share {share}"
        );
    }
}

#[test]
fn sampling_depends_on_the_seed_only() {
    let cube = unit_cube();
    let sample = |seed| {
        sample_surface(
            &cube.positions,
            &cube.triangles,
            SampleDensity::PerArea(50.0),
            seed,
        )
        .unwrap()
    };
    assert_eq!(sample(3), sample(3));
    assert_ne!(sample(3), sample(4));
    assert_eq!(sample(3).len(), 8 + 300);
}

#[test]
fn sphere_to_scaled_sphere_is_one_percent_of_the_radius() {
    let sphere = icosphere(4);
    let scaled = transformed(&sphere, |p| p * 1.01);
    let points = sample_points(&samples_of(&sphere, 50_000));
    let stats = one_sided_distance(&points, &bvh_of(&scaled), None, &Progress::none()).unwrap();
    // Flat faces sit up to 1 - cos(edge / 2) ≈ 8e-4 inside the unit sphere, so the gap
    // between the parallel faces is 0.01 times that depth.
    assert!((stats.mean - 0.01).abs() < 1e-5, "mean {}", stats.mean);
    assert!(
        stats.max <= 0.01 + 1e-12 && stats.max > 0.0099,
        "max {}",
        stats.max
    );
    assert!(stats.variance < 1e-10);
}

#[test]
fn identical_meshes_are_at_distance_zero() {
    let skin = sample_skin("template");
    let points = sample_points(&samples_of(&skin, 20_000));
    let stats = one_sided_distance(&points, &bvh_of(&skin), None, &Progress::none()).unwrap();
    assert_eq!(stats.count, points.len());
    assert!(stats.max < 1e-12, "max {}", stats.max);
}

#[test]
fn cube_to_translated_cube_matches_the_analytic_mean() {
    let cube = unit_cube();
    let shifted = transformed(&cube, |p| p + DVec3::new(0.1, 0.0, 0.0));
    let a_points = sample_points(&samples_of(&cube, 400_000));
    let b_points = sample_points(&samples_of(&shifted, 400_000));
    let (a_bvh, b_bvh) = (bvh_of(&cube), bvh_of(&shifted));
    let result = two_sided_distance(
        SampledSurface {
            samples: &a_points,
            surface: &a_bvh,
            filter: None,
        },
        SampledSurface {
            samples: &b_points,
            surface: &b_bvh,
            filter: None,
        },
        &Progress::none(),
    )
    .unwrap();
    // Over the cube's area 6: the trailing face is 0.1 away everywhere (0.1), the four side
    // faces stick out by a 0.1 strip (4 * 0.1^2 / 2), the leading face lies inside with
    // distance min(0.1, 0.5 - |y|, 0.5 - |z|) (4 * (0.5^3 - 0.4^3) / 3).
    let analytic = (0.1 + 0.02 + 4.0 * (0.125 - 0.064) / 3.0) / 6.0;
    for stats in [result.a_to_b, result.b_to_a, result.combined] {
        assert!(
            (stats.mean - analytic).abs() < 3e-4,
            "mean {} vs {analytic}",
            stats.mean
        );
        assert!((stats.max - 0.1).abs() < 1e-12, "max {}", stats.max);
    }
    assert_eq!(result.combined.count, a_points.len() + b_points.len());
}

#[test]
fn pooled_statistics_weigh_each_sample_once() {
    let cube = unit_cube();
    let bvh = bvh_of(&cube);
    let a = [DVec3::new(0.0, 0.0, 0.7), DVec3::new(0.0, 0.0, 0.9)];
    let b = [DVec3::new(0.0, 0.0, 0.6)];
    let result = two_sided_distance(
        SampledSurface {
            samples: &a,
            surface: &bvh,
            filter: Some(&[true, false]),
        },
        SampledSurface {
            samples: &b,
            surface: &bvh,
            filter: None,
        },
        &Progress::none(),
    )
    .unwrap();
    assert_eq!(result.combined.count, 2);
    assert!((result.combined.mean - 0.15).abs() < 1e-15);
    assert!((result.combined.max - 0.2).abs() < 1e-15);
    assert!((result.a_to_b.mean - 0.2).abs() < 1e-15);
}

#[test]
fn per_vertex_error_has_exact_values() {
    let a = [DVec3::ZERO, DVec3::X, DVec3::Y];
    let b = [
        DVec3::new(0.0, 0.0, 3.0),
        DVec3::new(1.0, 4.0, 0.0),
        DVec3::Y,
    ];
    let stats = per_vertex_error(&a, &b, None).unwrap();
    assert_eq!(
        stats,
        DistanceStats {
            count: 3,
            mean: 7.0 / 3.0,
            rms: (25.0f64 / 3.0).sqrt(),
            variance: 25.0 / 3.0 - 49.0 / 9.0,
            max: 4.0
        }
    );
    let filtered = per_vertex_error(&a, &b, Some(&[true, true, false])).unwrap();
    assert_eq!(
        filtered,
        DistanceStats {
            count: 2,
            mean: 3.5,
            rms: 12.5f64.sqrt(),
            variance: 0.25,
            max: 4.0
        }
    );
    let percent = filtered.in_percent_of(50.0);
    assert_eq!(
        (percent.mean, percent.max, percent.variance),
        (7.0, 8.0, 1.0)
    );
    assert_eq!(
        per_vertex_error(&a, &b, Some(&[false; 3])).unwrap(),
        DistanceStats::EMPTY
    );
}

#[test]
fn inside_fraction_counts_points_in_the_closed_surface() {
    let sphere = bvh_of(&icosphere(3));
    let points = [
        DVec3::ZERO,
        DVec3::new(0.5, 0.2, 0.1),
        DVec3::new(2.0, 0.0, 0.0),
        DVec3::splat(0.9),
    ];
    assert_eq!(
        points_inside(&points, &sphere),
        vec![true, true, false, false]
    );
    assert_eq!(inside_fraction(&points, &sphere), 0.5);
    assert_eq!(inside_fraction(&[], &sphere), 0.0);
}

#[test]
fn template_muscles_lie_inside_the_template_skin() {
    let skin = bvh_of(&sample_skin("template"));
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/makehuman/template_muscles.obj");
    let muscles = crate::io::obj::read_obj(&path).unwrap();
    let step = if cfg!(debug_assertions) { 13 } else { 1 };
    let points: Vec<DVec3> = muscles.positions.iter().step_by(step).copied().collect();
    assert_eq!(inside_fraction(&points, &skin), 1.0);
    let outside: Vec<DVec3> = points
        .iter()
        .map(|p| *p + DVec3::new(0.0, 0.0, 30.0))
        .collect();
    assert_eq!(inside_fraction(&outside, &skin), 0.0);
}

#[test]
fn inside_tests_on_a_skin_answer_point_by_point_near_and_far_from_it() {
    let triangles = sample_skin("template");
    let skin =
        crate::mesh::Mesh::from_triangles(&triangles.positions, &triangles.triangles).unwrap();
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/makehuman/template_muscles.obj");
    let muscles = crate::io::obj::read_obj(&path).unwrap();
    let step = if cfg!(debug_assertions) { 29 } else { 3 };
    // Muscle vertices (inside), skin vertices pushed off the skin both ways by 1e-6 to 1e-2 of
    // the diagonal (either side, in runs as a mesh's vertices come), points far out, a NaN.
    let mut points: Vec<DVec3> = muscles.positions.iter().step_by(step).copied().collect();
    let d = skin.diagonal();
    for (i, &p) in triangles.positions.iter().enumerate().step_by(step) {
        let offset = [1e-6, 1e-4, 1e-2][i % 3] * d;
        let towards = DVec3::new((i as f64).sin(), (i as f64 * 0.7).cos(), 0.3).normalize();
        points.push(p + towards * offset);
        points.push(p - towards * offset);
    }
    points.extend([DVec3::splat(3.0 * d), DVec3::new(f64::NAN, 0.0, 0.0)]);
    let expected = points_inside(&points, skin.bvh());
    let on_threads = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| points_inside_skin(&points, &skin))
    };
    let found = on_threads(2);
    assert_eq!(found, expected);
    assert_eq!(on_threads(1), found);
    let inside = found.iter().filter(|&&f| f).count();
    assert!(inside > points.len() / 3 && inside < points.len() - 2);
    assert!(!found[found.len() - 1] && !found[found.len() - 2]);
}

#[test]
fn results_are_bit_identical_on_one_and_two_threads() {
    let skin = sample_skin("template");
    let fat = sample_skin("fat");
    let fat_bvh = bvh_of(&fat);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let samples = sample_surface(
                &skin.positions,
                &skin.triangles,
                SampleDensity::Total(30_000),
                9,
            )
            .unwrap();
            let points = sample_points(&samples);
            let filter: Vec<bool> = (0..points.len()).map(|i| i % 3 != 0).collect();
            let stats =
                one_sided_distance(&points, &fat_bvh, Some(&filter), &Progress::none()).unwrap();
            let ground_truth = per_vertex_error(&skin.positions, &fat.positions, None).unwrap();
            let inside = points_inside(&points, &fat_bvh);
            (samples, stats, ground_truth, inside)
        })
    };
    let bits = |s: &DistanceStats| [s.mean, s.rms, s.variance, s.max].map(f64::to_bits);
    let (one, two) = (run(1), run(2));
    assert_eq!(one.0, two.0, "samples differ between thread counts");
    assert_eq!(bits(&one.1), bits(&two.1));
    assert_eq!(bits(&one.2), bits(&two.2));
    assert_eq!(one.3, two.3);
    assert!(one.1.mean > 0.0 && one.1.count < one.0.len());
}

#[test]
fn bad_inputs_name_the_offending_element() {
    let cube = unit_cube();
    let bvh = bvh_of(&cube);
    let points = [DVec3::ZERO, DVec3::new(0.0, f64::NAN, 0.0)];
    assert!(matches!(
        one_sided_distance(&points, &bvh, None, &Progress::none()),
        Err(MetricsError::NonFinitePoint { index: 1, .. })
    ));
    assert_eq!(
        one_sided_distance(&points[..1], &bvh, Some(&[true, true]), &Progress::none()),
        Err(MetricsError::FilterLength {
            expected: 1,
            found: 2
        })
    );
    assert_eq!(
        per_vertex_error(&points, &points[..1], None),
        Err(MetricsError::LengthMismatch {
            first: 2,
            second: 1
        })
    );
    assert_eq!(
        sample_surface(
            &cube.positions,
            &cube.triangles,
            SampleDensity::PerArea(-1.0),
            0
        ),
        Err(MetricsError::InvalidDensity {
            samples_per_area: -1.0
        })
    );
    assert!(matches!(
        sample_surface(&cube.positions, &[[0, 1, 9]], SampleDensity::Total(5), 0),
        Err(MetricsError::Mesh(
            crate::raycast::RaycastError::VertexIndexOutOfRange { index: 9, .. }
        ))
    ));
    assert_eq!(
        DistanceStats::from_distances(&[1.0, -2.0], None),
        Err(MetricsError::InvalidDistance {
            index: 1,
            value: -2.0
        })
    );
    let samples = samples_of(&cube, 10);
    let error = samples_on_faces(&samples, &[true; 4]).unwrap_err();
    assert!(matches!(
        error,
        MetricsError::SampleFaceOutsideMask { mask_length: 4, .. }
    ));
    assert!(error.to_string().contains("face mask"));
}

#[test]
fn face_mask_selects_samples_by_face() {
    let cube = unit_cube();
    let samples = samples_of(&cube, 1200);
    let mask: Vec<bool> = (0..12).map(|f| f < 2).collect();
    let filter = samples_on_faces(&samples, &mask).unwrap();
    let selected: Vec<&SurfaceSample> = samples
        .iter()
        .zip(&filter)
        .filter(|(_, &keep)| keep)
        .map(|(s, _)| s)
        .collect();
    assert!(selected.iter().all(|s| s.face < 2));
    assert!(selected.len() >= 200);
}

#[test]
fn cancelling_stops_the_measurement() {
    let bvh = bvh_of(&unit_cube());
    let stop = |_: &str, _: f64| false;
    let result = one_sided_distance(&[DVec3::ZERO], &bvh, None, &Progress::new(&stop));
    assert_eq!(result, Err(MetricsError::Cancelled));
}
