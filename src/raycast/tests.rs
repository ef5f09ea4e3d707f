use super::*;
use crate::test_meshes::{icosphere, sample_joints, sample_skin, unit_cube, TestRng, TriangleMesh};

fn bvh_of(mesh: &TriangleMesh) -> TriangleBvh {
    TriangleBvh::new(&mesh.positions, &mesh.triangles).unwrap()
}

fn brute_force_closest(mesh: &TriangleMesh, p: DVec3) -> f64 {
    mesh.triangles
        .iter()
        .map(|t| {
            let corners = t.map(|i| mesh.positions[i as usize]);
            p.distance(interpolate(&corners, closest_point_weights(p, &corners)))
        })
        .fold(f64::INFINITY, f64::min)
}

/// The hit lies on the ray and its barycentrics are valid weights.
fn assert_consistent_hit(hit: &RayHit, origin: DVec3, dir: DVec3, tolerance: f64) {
    let on_ray = origin + dir * hit.t;
    assert!(
        on_ray.distance(hit.point) < tolerance,
        "hit {hit:?} is {} off the ray",
        on_ray.distance(hit.point)
    );
    assert!((hit.barycentric.iter().sum::<f64>() - 1.0).abs() < 1e-12);
    assert!(
        hit.barycentric
            .iter()
            .all(|&w| (-1e-12..=1.0 + 1e-12).contains(&w)),
        "{hit:?}"
    );
}

#[test]
fn cube_rays_from_inside_always_hit_the_surface() {
    let cube = unit_cube();
    let bvh = bvh_of(&cube);
    let mut rng = TestRng::new(1);
    for _ in 0..2000 {
        let origin = rng.point_in_box(DVec3::splat(-0.4), DVec3::splat(0.4));
        let dir = rng.unit_vector() * (0.1 + rng.unit() * 3.0);
        let hit = bvh
            .first_hit(origin, dir, f64::INFINITY)
            .expect("a ray from inside must hit");
        assert_consistent_hit(&hit, origin, dir, 1e-12);
        assert!(
            (hit.point.abs().max_element() - 0.5).abs() < 1e-12,
            "{hit:?} not on the cube"
        );
        assert!(hit.facing > 0.0, "leaving an outward cube must face out");
    }
}

#[test]
fn rays_exactly_through_cube_vertices_and_edges_hit() {
    let cube = unit_cube();
    let bvh = bvh_of(&cube);
    let mut targets: Vec<DVec3> = cube.positions.clone();
    for [a, b, _] in &cube.triangles {
        for s in [0.5, 0.25, 1.0 / 3.0] {
            targets.push(cube.positions[*a as usize].lerp(cube.positions[*b as usize], s));
        }
        // The diagonal of each face is an edge between its two triangles.
    }
    for [a, _, c] in &cube.triangles {
        targets.push(cube.positions[*a as usize].lerp(cube.positions[*c as usize], 0.5));
    }
    for origin in [DVec3::ZERO, DVec3::new(0.1, -0.2, 0.05)] {
        for &target in &targets {
            let dir = target - origin;
            let hit = bvh
                .first_hit(origin, dir, f64::INFINITY)
                .unwrap_or_else(|| panic!("lost ray to {target}"));
            assert!(
                hit.point.distance(target) < 1e-12,
                "ray to {target} hit {}",
                hit.point
            );
            assert!((hit.t - 1.0).abs() < 1e-12);
            assert_eq!(
                bvh.all_hits(origin, dir).len(),
                1,
                "one crossing through {target}"
            );
        }
    }
}

#[test]
fn icosphere_rays_through_vertices_and_edges_cross_once_from_inside() {
    let sphere = icosphere(3);
    let bvh = bvh_of(&sphere);
    let origin = DVec3::new(0.01, -0.02, 0.03);
    let mut checked = 0;
    for &[a, b, c] in &sphere.triangles {
        let [pa, pb, pc] = [a, b, c].map(|i| sphere.positions[i as usize]);
        for target in [pa, pa.lerp(pb, 0.5), pb.lerp(pc, 0.3)] {
            let dir = target - origin;
            let hit = bvh
                .first_hit(origin, dir, 2.0)
                .unwrap_or_else(|| panic!("lost ray to {target}"));
            assert!(hit.point.distance(target) < 1e-12);
            assert_eq!(
                bvh.all_hits(origin, dir).len(),
                1,
                "one crossing through {target}"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 3 * sphere.triangles.len());
}

#[test]
fn rays_from_outside_cross_twice_and_t_max_clips() {
    let bvh = bvh_of(&icosphere(2));
    let hits = bvh.all_hits(DVec3::new(-3.0, 0.1, 0.2), DVec3::X);
    assert_eq!(hits.len(), 2);
    assert!(hits[0].t < hits[1].t && hits[0].facing < 0.0 && hits[1].facing > 0.0);
    assert_eq!(
        bvh.first_hit(DVec3::new(-3.0, 0.1, 0.2), DVec3::X, hits[0].t)
            .map(|h| h.face),
        Some(hits[0].face)
    );
    assert!(bvh
        .first_hit(DVec3::new(-3.0, 0.1, 0.2), DVec3::X, hits[0].t * 0.999)
        .is_none());
    assert!(bvh
        .first_hit(DVec3::new(-3.0, 0.1, 0.2), -DVec3::X, f64::INFINITY)
        .is_none());
}

#[test]
fn invalid_rays_and_points_give_nothing_instead_of_nan() {
    let bvh = bvh_of(&unit_cube());
    assert!(bvh.first_hit(DVec3::ZERO, DVec3::ZERO, 1.0).is_none());
    assert!(bvh.first_hit(DVec3::NAN, DVec3::X, 1.0).is_none());
    assert!(bvh
        .all_hits(DVec3::ZERO, DVec3::new(f64::INFINITY, 0.0, 0.0))
        .is_empty());
    assert!(bvh.closest_point(DVec3::NAN).is_none());
    assert!(!bvh.contains(DVec3::NAN));
}

#[test]
fn sample_skin_rays_from_the_pelvis_always_hit() {
    let skin = sample_skin("template");
    let bvh = bvh_of(&skin);
    let joints = sample_joints("template");
    let pelvis = joints.iter().find(|(name, _)| name == "pelvis").unwrap().1;
    let mut rng = TestRng::new(7);
    for _ in 0..3000 {
        let dir = rng.unit_vector();
        let hit = bvh
            .first_hit(pelvis, dir, f64::INFINITY)
            .expect("a ray from the pelvis must hit the skin");
        assert_consistent_hit(&hit, pelvis, dir, 1e-12 * bvh.diagonal());
        let closest = bvh.closest_point(hit.point).unwrap();
        assert!(closest.distance < 1e-12 * bvh.diagonal());
    }
}

/// The nearest exit by a scan of every crossing [`TriangleBvh::all_hits`] reports: what
/// [`TriangleBvh::exit_nearest_to_point`] and [`TriangleBvh::exit_nearest_to_depth`] find by a
/// pruned walk.
fn nearest_exit_by_scan(
    bvh: &TriangleBvh,
    origin: DVec3,
    dir: DVec3,
    cost: impl Fn(&RayHit) -> f64,
) -> Option<RayHit> {
    bvh.all_hits(origin, dir)
        .into_iter()
        .filter(|h| h.facing > 0.0)
        .min_by(|a, b| cost(a).total_cmp(&cost(b)))
}

#[test]
fn the_exit_nearest_to_a_point_or_depth_is_the_nearest_of_all_crossings() {
    // Rays from the shoulders and the pelvis cross arms, torso and legs several times.
    let skin = sample_skin("template");
    let bvh = bvh_of(&skin);
    let joints = sample_joints("template");
    let mut rng = TestRng::new(11);
    let (mut several_exits, mut not_first) = (0, 0);
    for name in ["pelvis", "upperarm_l", "clavicle_r", "thigh_l"] {
        let origin = joints.iter().find(|(n, _)| n == name).unwrap().1;
        for _ in 0..500 {
            let dir = rng.unit_vector() * (0.5 + rng.unit());
            let target = origin + rng.unit_vector() * rng.unit() * 0.5 * bvh.diagonal();
            let depth = rng.unit() * bvh.diagonal();
            let exits = bvh
                .all_hits(origin, dir)
                .iter()
                .filter(|h| h.facing > 0.0)
                .count();
            several_exits += usize::from(exits > 1);
            let to_point = bvh.exit_nearest_to_point(origin, dir, target);
            let expected =
                nearest_exit_by_scan(&bvh, origin, dir, |h| h.point.distance_squared(target));
            assert_eq!(to_point.map(|h| h.face), expected.map(|h| h.face));
            assert_eq!(to_point.map(|h| h.point), expected.map(|h| h.point));
            let to_depth = bvh.exit_nearest_to_depth(origin, dir, depth);
            let expected = nearest_exit_by_scan(&bvh, origin, dir, |h| (h.t - depth).abs());
            assert_eq!(
                to_depth.map(|h| (h.face, h.t)),
                expected.map(|h| (h.face, h.t))
            );
            let first_exit = bvh
                .all_hits(origin, dir)
                .into_iter()
                .find(|h| h.facing > 0.0);
            not_first += usize::from(to_depth.map(|h| h.face) != first_exit.map(|h| h.face));
        }
    }
    // The rays do leave the skin several times, and the nearest exit is often not the first.
    assert!(
        several_exits > 50 && not_first > 40,
        "{several_exits} {not_first}"
    );
    let outside = DVec3::splat(10.0 * bvh.diagonal());
    assert!(bvh
        .exit_nearest_to_point(outside, DVec3::X, DVec3::ZERO)
        .is_none());
    assert!(bvh
        .exit_nearest_to_depth(DVec3::ZERO, DVec3::ZERO, 1.0)
        .is_none());
    assert!(bvh
        .exit_nearest_to_depth(DVec3::NAN, DVec3::X, 1.0)
        .is_none());
}

#[test]
fn closest_point_equals_brute_force_scan() {
    for mesh in [icosphere(2), sample_skin("template")] {
        let bvh = bvh_of(&mesh);
        let (min, max) = bounds_of(
            &mesh
                .triangles
                .iter()
                .map(|t| t.map(|i| mesh.positions[i as usize]))
                .collect::<Vec<_>>(),
        );
        let margin = (max - min) * 0.2;
        let mut rng = TestRng::new(3);
        for _ in 0..60 {
            let p = rng.point_in_box(min - margin, max + margin);
            let closest = bvh.closest_point(p).unwrap();
            let expected = brute_force_closest(&mesh, p);
            assert!(
                (closest.distance - expected).abs() <= 1e-12 * (1.0 + expected),
                "{p}: {} vs {expected}",
                closest.distance
            );
            let face = mesh.triangles[closest.face as usize].map(|i| mesh.positions[i as usize]);
            assert!(interpolate(&face, closest.barycentric).distance(closest.point) < 1e-12);
            assert!((p.distance(closest.point) - closest.distance).abs() < 1e-12);
        }
    }
}

/// Points in the orders `closest_points` meets: on the skin's triangles in face order (as
/// surface samples are), pushed off it by up to 3% of the diagonal, then the same points
/// shuffled (no two consecutive ones close), then points anywhere around the skin, then a
/// tight cluster at the centre of its box (far from the surface, so within reach of more
/// leaves than a group may collect).
fn closest_point_queries(mesh: &TriangleMesh, seed: u64) -> Vec<DVec3> {
    let bvh = bvh_of(mesh);
    let mut rng = TestRng::new(seed);
    let mut points = Vec::new();
    for triangle in mesh.triangles.iter().step_by(7) {
        let corners = triangle.map(|i| mesh.positions[i as usize]);
        for _ in 0..3 {
            let (s, r) = (rng.unit().sqrt(), rng.unit());
            let on = interpolate(&corners, [1.0 - s, s * (1.0 - r), s * r]);
            points.push(on + rng.unit_vector() * (rng.unit() * 0.03 * bvh.diagonal()));
        }
    }
    let mut shuffled = points.clone();
    for i in (1..shuffled.len()).rev() {
        shuffled.swap(i, (rng.unit() * (i + 1) as f64) as usize % (i + 1));
    }
    points.extend(shuffled);
    let (min, max) = bounds_of(&[[mesh.positions[0]; 3]]);
    let (min, max) = mesh
        .positions
        .iter()
        .fold((min, max), |(lo, hi), &p| (lo.min(p), hi.max(p)));
    let margin = (max - min) * 0.5;
    points.extend((0..500).map(|_| rng.point_in_box(min - margin, max + margin)));
    let (centre, spread) = ((min + max) * 0.5, (max - min) * 0.002);
    points.extend((0..40).map(|_| rng.point_in_box(centre - spread, centre + spread)));
    points
}

#[test]
fn closest_points_of_many_points_equal_the_closest_point_of_each() {
    let skin = sample_skin("template");
    let bvh = bvh_of(&skin);
    let points = closest_point_queries(&skin, 11);
    let batch = bvh.closest_points(&points);
    assert_eq!(batch.len(), points.len());
    for (&p, found) in points.iter().zip(&batch) {
        let found = found.expect("a finite point has a closest point");
        let alone = bvh.closest_point(p).unwrap();
        // The same exact minimum over all triangles (a tie may name another triangle).
        assert_eq!(found.distance, alone.distance, "{p}");
        let face = skin.triangles[found.face as usize].map(|i| skin.positions[i as usize]);
        assert!(interpolate(&face, found.barycentric).distance(found.point) < 1e-12);
        assert_eq!(p.distance(found.point), found.distance);
    }
    let distances: Vec<f64> = batch.iter().map(|c| c.unwrap().distance).collect();
    assert_eq!(bvh.closest_distances(&points), distances);
}

#[test]
fn closest_points_match_a_brute_force_scan_on_a_coarse_sphere() {
    let sphere = icosphere(1);
    let bvh = bvh_of(&sphere);
    let points = closest_point_queries(&sphere, 5);
    for (&p, found) in points.iter().zip(bvh.closest_points(&points)) {
        let expected = brute_force_closest(&sphere, p);
        let distance = found.unwrap().distance;
        assert!(
            (distance - expected).abs() <= 1e-12 * (1.0 + expected),
            "{p}"
        );
    }
}

#[test]
fn no_entry_is_pruned_at_a_bound_its_own_computed_distance_meets() {
    // Far from the origin the rounding of a computed closest point (a unit in the last
    // place of the coordinates, 2^-20 here) is large against a small mesh, and the computed
    // point may fall outside the triangle's exact box: the pruning box must still hold it.
    let offset = DVec3::new(6.4e9, -3.2e9, 1.0e9);
    for mut mesh in [icosphere(1), unit_cube()] {
        for p in &mut mesh.positions {
            *p = *p * 0.01 + offset;
        }
        let bvh = bvh_of(&mesh);
        let mut rng = TestRng::new(47);
        for triangle in &mesh.triangles {
            let corners = triangle.map(|i| mesh.positions[i as usize]);
            for _ in 0..40 {
                let (s, r) = (rng.unit().sqrt(), rng.unit());
                let on = interpolate(&corners, [1.0 - s, s * (1.0 - r), s * r]);
                let p = on + rng.unit_vector() * (rng.unit() * 4e-6);
                let q = bvh.frame.point(p);
                for entry in 0..bvh.leaf_corners.len() {
                    let (_, _, computed) = bvh.entry_within(p, q, entry, f64::INFINITY).unwrap();
                    let gap = bvh.entry_boxes[entry].gap_squared(q, q);
                    assert!(!bvh.frame.exceeds(gap, computed), "{p}, entry {entry}");
                }
            }
        }
    }
}

#[test]
fn closest_points_are_the_same_on_one_and_two_threads() {
    let skin = sample_skin("template");
    let bvh = bvh_of(&skin);
    let points = closest_point_queries(&skin, 23);
    let on = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| bvh.closest_points(&points))
    };
    assert_eq!(on(1), on(2));
}

#[test]
fn closest_points_skip_non_finite_points_without_disturbing_the_others() {
    let skin = sample_skin("template");
    let bvh = bvh_of(&skin);
    let mut points = closest_point_queries(&skin, 31);
    points.truncate(300);
    let clean = bvh.closest_points(&points);
    for (i, bad) in [
        (0, DVec3::NAN),
        (5, DVec3::INFINITY),
        (150, DVec3::new(0.0, f64::NAN, 1.0)),
    ] {
        points[i] = bad;
    }
    let found = bvh.closest_points(&points);
    for (i, (found, clean)) in found.iter().zip(&clean).enumerate() {
        if !points[i].is_finite() {
            assert!(found.is_none(), "point {i}");
        } else {
            assert_eq!(
                found.unwrap().distance,
                clean.unwrap().distance,
                "point {i}"
            );
        }
    }
    assert_eq!(bvh.closest_distances(&points)[5], f64::INFINITY);
}

/// The template skin twisted about its vertical axis and swollen: a smooth deformation
/// such as a mapping makes.
fn deformed(skin: &TriangleMesh) -> Vec<DVec3> {
    skin.positions
        .iter()
        .map(|p| {
            let (sin, cos) = (0.05 * p.y).sin_cos();
            DVec3::new(p.x * cos - p.z * sin, p.y, p.x * sin + p.z * cos) * (1.0 + 0.02 * p.y)
        })
        .collect()
}

#[test]
fn a_moved_tree_answers_as_a_tree_built_on_the_moved_positions() {
    let skin = sample_skin("template");
    let moved_positions = deformed(&skin);
    // From the tree of a validated closed skin, as the fit measure moves one.
    let closed = TriangleBvh::of_validated_closed_surface(&skin.positions, &skin.triangles);
    let moved = closed.moved(&moved_positions).unwrap();
    let built = TriangleBvh::new(&moved_positions, &skin.triangles).unwrap();
    let moved_skin = TriangleMesh {
        positions: moved_positions,
        triangles: skin.triangles.clone(),
    };
    let points = closest_point_queries(&moved_skin, 41);
    assert_eq!(
        moved.closest_distances(&points),
        built.closest_distances(&points)
    );
    let mut rng = TestRng::new(43);
    let centre = DVec3::new(0.0, 9.0, 0.0);
    for _ in 0..500 {
        let dir = rng.point_in_box(DVec3::splat(-1.0), DVec3::ONE);
        let (a, b) = (
            moved.first_hit(centre, dir, 1e9),
            built.first_hit(centre, dir, 1e9),
        );
        assert_eq!(a.map(|hit| hit.t), b.map(|hit| hit.t), "{dir}");
        assert_eq!(
            moved.contains(centre + dir),
            built.contains(centre + dir),
            "{dir}"
        );
    }
    assert_eq!(moved.diagonal(), built.diagonal());
}

#[test]
fn a_tree_cannot_move_to_missing_or_non_finite_positions() {
    let skin = sample_skin("template");
    let bvh = bvh_of(&skin);
    let short = &skin.positions[..10];
    assert!(matches!(
        bvh.moved(short).unwrap_err(),
        RaycastError::VertexIndexOutOfRange {
            vertex_count: 10,
            ..
        }
    ));
    let mut bad = skin.positions.clone();
    bad[77] = DVec3::new(0.0, f64::INFINITY, 0.0);
    assert!(matches!(
        bvh.moved(&bad).unwrap_err(),
        RaycastError::NonFiniteVertex { vertex: 77, .. }
    ));
}

#[test]
fn closest_point_within_respects_the_bound() {
    let bvh = bvh_of(&unit_cube());
    let p = DVec3::new(0.0, 0.0, 2.0);
    assert!(bvh.closest_point_within(p, 1.4).is_none());
    let found = bvh.closest_point_within(p, 1.6).unwrap();
    assert!((found.distance - 1.5).abs() < 1e-15 && (found.point.z - 0.5).abs() < 1e-15);
    assert!(bvh.closest_point_within(p, -1.0).is_none());
}

#[test]
fn contains_classifies_cube_and_sphere_points() {
    let cube = bvh_of(&unit_cube());
    assert!((cube.winding_number(DVec3::ZERO) - 1.0).abs() < 1e-12);
    assert!(cube.contains(DVec3::new(0.49, -0.49, 0.3)));
    assert!(!cube.contains(DVec3::new(0.51, 0.0, 0.0)));
    assert!(!cube.contains(DVec3::new(5.0, 5.0, 5.0)));
    let sphere = bvh_of(&icosphere(3));
    let mut rng = TestRng::new(11);
    for _ in 0..500 {
        let p = rng.point_in_box(DVec3::splat(-1.5), DVec3::splat(1.5));
        if (p.length() - 1.0).abs() > 0.02 {
            assert_eq!(sphere.contains(p), p.length() < 1.0, "{p}");
        }
    }
}

#[test]
fn reversed_orientation_still_contains() {
    let mut cube = unit_cube();
    cube.triangles.iter_mut().for_each(|t| t.swap(1, 2));
    let bvh = bvh_of(&cube);
    assert!((bvh.winding_number(DVec3::ZERO) + 1.0).abs() < 1e-12);
    assert!(bvh.contains(DVec3::ZERO));
}

#[test]
fn hierarchical_winding_number_is_close_to_the_exact_sum() {
    let skin = sample_skin("template");
    let bvh = bvh_of(&skin);
    let mut rng = TestRng::new(5);
    let (min, max) = (DVec3::new(-5.0, 0.0, -2.0), DVec3::new(5.0, 17.0, 2.0));
    for _ in 0..40 {
        let p = rng.point_in_box(min, max);
        let exact: f64 = skin
            .triangles
            .iter()
            .map(|t| triangle_winding(p, &t.map(|i| skin.positions[i as usize])))
            .sum();
        // Measured worst case over 300 such points: 0.024.
        assert!(
            (bvh.winding_number(p) - exact).abs() < 0.05,
            "{p}: {} vs {exact}",
            bvh.winding_number(p)
        );
    }
}

#[test]
fn template_joints_are_inside_the_skin_and_far_points_outside() {
    let bvh = bvh_of(&sample_skin("template"));
    for (name, position) in sample_joints("template") {
        if !name.ends_with("_end") {
            assert!(
                bvh.contains(position),
                "joint {name} at {position} should be inside"
            );
        }
    }
    for p in [
        DVec3::new(0.0, 20.0, 0.0),
        DVec3::new(10.0, 10.0, 0.0),
        DVec3::new(0.0, 8.0, 5.0),
    ] {
        assert!(!bvh.contains(p), "{p} should be outside");
    }
}

#[test]
fn skin_points_pushed_along_the_normal_flip_inside_outside() {
    let skin = sample_skin("template");
    let bvh = bvh_of(&skin);
    let offset = 1e-3 * bvh.diagonal();
    for (face, t) in skin.triangles.iter().enumerate().step_by(211) {
        let corners = t.map(|i| skin.positions[i as usize]);
        let normal = (corners[1] - corners[0])
            .cross(corners[2] - corners[0])
            .normalize();
        let center = (corners[0] + corners[1] + corners[2]) / 3.0;
        let near_other_sheet = [1.0, -1.0].iter().any(|side| {
            bvh.closest_point(center + normal * (side * offset))
                .unwrap()
                .distance
                < 0.9 * offset
        });
        if near_other_sheet {
            continue; // thin parts (fingers, ears) or a fold: another sheet is nearer than the offset
        }
        assert!(
            !bvh.contains(center + normal * offset),
            "face {face}: outside point taken as inside"
        );
        assert!(
            bvh.contains(center - normal * offset),
            "face {face}: inside point taken as outside"
        );
    }
}

#[test]
fn single_triangle_and_degenerate_triangles_work() {
    let positions = vec![DVec3::ZERO, DVec3::X, DVec3::Y, DVec3::X * 2.0];
    let single = TriangleBvh::new(&positions, &[[0, 1, 2]]).unwrap();
    let hit = single
        .first_hit(DVec3::new(0.2, 0.2, 1.0), -DVec3::Z, 5.0)
        .unwrap();
    assert_eq!(hit.face, 0);
    let with_degenerate = TriangleBvh::new(&positions, &[[0, 1, 3], [0, 1, 2], [2, 2, 2]]).unwrap();
    let hit = with_degenerate
        .first_hit(DVec3::new(0.5, 0.0, 1.0), -DVec3::Z, 5.0)
        .unwrap();
    assert_eq!(hit.face, 1);
    let closest = with_degenerate
        .closest_point(DVec3::new(1.5, -1.0, 0.0))
        .unwrap();
    assert_eq!(closest.face, 0);
    assert!((closest.distance - 1.0).abs() < 1e-15);
    assert!(with_degenerate
        .winding_number(DVec3::new(0.3, 0.3, 0.5))
        .is_finite());
}

#[test]
fn bad_meshes_are_rejected_with_the_offending_index() {
    let positions = vec![DVec3::ZERO, DVec3::X, DVec3::new(f64::NAN, 0.0, 0.0)];
    assert_eq!(
        TriangleBvh::new(&positions, &[]).unwrap_err(),
        RaycastError::NoTriangles
    );
    let out_of_range = TriangleBvh::new(&positions, &[[0, 1, 7]]).unwrap_err();
    assert_eq!(
        out_of_range,
        RaycastError::VertexIndexOutOfRange {
            triangle: 0,
            corner: 2,
            index: 7,
            vertex_count: 3
        }
    );
    assert!(out_of_range.to_string().contains("vertex 7"));
    let non_finite = TriangleBvh::new(&positions, &[[0, 1, 2]]).unwrap_err();
    assert!(matches!(
        non_finite,
        RaycastError::NonFiniteVertex { vertex: 2, .. }
    ));
}

#[test]
fn bvh_is_send_and_sync() {
    fn assert_send_sync<T: Send + Sync>() {}
    assert_send_sync::<TriangleBvh>();
}
