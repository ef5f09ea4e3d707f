use super::*;
use crate::envelope::test_characters::{robot, sample_rig, Soup};
use crate::raycast::winding_number::triangle_winding;
use crate::test_meshes::{sample_skin, unit_cube, TestRng};

/// Inside by ray parity: odd crossing counts along at least two of three fixed directions.
fn parity_inside(bvh: &TriangleBvh, p: DVec3) -> bool {
    let directions = [
        DVec3::new(0.5773, 0.5774, 0.5775),
        DVec3::new(-0.8017, 0.2672, 0.5345),
        DVec3::new(0.1961, -0.9806, 0.0123),
    ];
    let odd = directions
        .iter()
        .filter(|&&d| bvh.all_hits(p, d).len() % 2 == 1)
        .count();
    odd >= 2
}

fn exact_winding(solid: &Solid, p: DVec3) -> f64 {
    let bvh = solid.bvh();
    bvh.triangles()
        .iter()
        .map(|t| triangle_winding(p, &t.map(|v| bvh.positions()[v as usize])))
        .sum()
}

/// A mesh as a soup of one part.
fn whole(mesh: crate::test_meshes::TriangleMesh) -> Soup {
    let count = mesh.triangles.len();
    Soup {
        positions: mesh.positions,
        triangles: mesh.triangles,
        part_starts: vec![0, count],
    }
}

fn template_holes() -> Soup {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data/production/template_holes.obj");
    let polygons = crate::io::obj::read_obj(&path).expect("template_holes.obj");
    let triangles = polygons.fan_triangles(0..polygons.face_counts.len());
    let count = triangles.len();
    Soup {
        positions: polygons.positions,
        triangles,
        part_starts: vec![0, count],
    }
}

/// Points spread over the bounding box, and as many within `offset` (relative to the
/// diagonal) of the surface on either side of a random face.
fn points_near_and_far(positions: &[DVec3], triangles: &[[u32; 3]], count: usize) -> Vec<DVec3> {
    let (lower, upper) = crate::mesh::bounds(positions.iter().copied());
    let diagonal = lower.distance(upper);
    let margin = DVec3::splat(0.05 * diagonal);
    let mut rng = TestRng::new(16);
    let mut points = Vec::with_capacity(count);
    for i in 0..count {
        if i % 2 == 0 {
            points.push(rng.point_in_box(lower - margin, upper + margin));
            continue;
        }
        let face = triangles[(rng.unit() * triangles.len() as f64) as usize % triangles.len()];
        let [a, b, c] = face.map(|v| positions[v as usize]);
        let (s, t) = (rng.unit().sqrt(), rng.unit());
        let on_face = a * (1.0 - s) + b * (s * (1.0 - t)) + c * (s * t);
        let normal = (b - a).cross(c - a).normalize();
        let side = if i % 4 == 1 { 1.0 } else { -1.0 };
        points.push(on_face + normal * (side * 1e-9 * diagonal));
    }
    points
}

#[test]
fn on_a_closed_skin_inside_agrees_with_ray_parity_for_100k_points_near_and_far() {
    let skin = sample_skin("template");
    let solid = Solid::new(&skin.positions, &skin.triangles).unwrap();
    let points = points_near_and_far(&skin.positions, &skin.triangles, 100_000);
    use rayon::prelude::*;
    let disagreeing: Vec<usize> = (0..points.len())
        .into_par_iter()
        .filter(|&i| solid.contains(points[i]) != parity_inside(solid.bvh(), points[i]))
        .collect();
    assert!(
        disagreeing.is_empty(),
        "{} points disagree, first {:?}",
        disagreeing.len(),
        &disagreeing[..disagreeing.len().min(5)]
    );
}

#[test]
fn hierarchical_winding_stays_within_the_error_bound_of_the_exact_sum() {
    let rig = sample_rig("template");
    for (name, soup) in [
        ("template", whole(sample_skin("template"))),
        ("template_holes", template_holes()),
        ("robot", robot(&rig)),
    ] {
        let solid = Solid::new(&soup.positions, &soup.triangles).unwrap();
        let points = points_near_and_far(&soup.positions, &soup.triangles, 1_000);
        let worst = points
            .iter()
            .map(|&p| (solid.winding_number(p) - exact_winding(&solid, p)).abs())
            .fold(0.0, f64::max);
        assert!(worst <= WINDING_ERROR_BOUND, "{name}: error {worst}");
    }
}

#[test]
fn a_head_with_open_eye_sockets_and_mouth_is_inside_and_between_the_legs_is_outside() {
    let soup = template_holes();
    let rig = sample_rig("template");
    let solid = Solid::new(&soup.positions, &soup.triangles).unwrap();
    let joint = |name: &str| rig.position(rig.find(name).unwrap());
    for name in ["head", "neck_01", "spine_03", "pelvis", "calf_l", "hand_r"] {
        assert!(solid.contains(joint(name)), "{name} should be inside");
    }
    // Eyes sit between the head joint and the face; a point halfway is inside the skull.
    let between_eyes = joint("head") + DVec3::new(0.0, 0.4, 0.6);
    assert!(solid.winding_number(between_eyes) > 0.6);
    let between_knees = 0.5 * (joint("calf_l") + joint("calf_r"));
    let between_ankles = 0.5 * (joint("foot_l") + joint("foot_r"));
    assert!(!solid.contains(between_knees));
    assert!(!solid.contains(between_ankles));
}

#[test]
fn overlapping_turned_and_open_parts_are_inside_and_between_the_legs_is_outside() {
    let rig = sample_rig("template");
    let mut soup = robot(&rig);
    let parts = soup.part_ranges();
    // Turn every third part inside out and open every fifth (drop one triangle).
    let mut open = Vec::new();
    for (index, range) in parts.iter().enumerate() {
        if index % 3 == 0 {
            for t in &mut soup.triangles[range.clone()] {
                t.swap(1, 2);
            }
        }
        if index % 5 == 0 {
            open.push(range.start);
        }
    }
    let triangles: Vec<[u32; 3]> = soup
        .triangles
        .iter()
        .enumerate()
        .filter(|(i, _)| !open.contains(i))
        .map(|(_, t)| *t)
        .collect();
    let solid = Solid::new(&soup.positions, &triangles).unwrap();
    assert_eq!(solid.part_count(), parts.len());
    assert!(solid.turned_triangles() > 0);
    for joint in 0..rig.len() {
        if let Some(parent) = rig.parent(joint) {
            let middle = 0.5 * (rig.position(joint) + rig.position(parent));
            if rig.position(joint).distance(rig.position(parent)) >= 0.5 {
                assert!(
                    solid.contains(middle),
                    "bone to {} should be inside",
                    rig.name(joint)
                );
            }
        }
    }
    let joint = |name: &str| rig.position(rig.find(name).unwrap());
    assert!(!solid.contains(0.5 * (joint("calf_l") + joint("calf_r"))));
    assert!(!solid.contains(0.5 * (joint("foot_l") + joint("foot_r"))));
}

#[test]
fn an_empty_soup_a_non_finite_vertex_and_flat_parts_each_have_their_own_error() {
    let cube = unit_cube();
    assert_eq!(
        Solid::new(&cube.positions, &[]).unwrap_err(),
        SolidError::Empty
    );
    let mut positions = cube.positions.clone();
    positions[3].y = f64::NAN;
    assert!(matches!(
        Solid::new(&positions, &cube.triangles),
        Err(SolidError::NonFiniteVertex { vertex: 3, .. })
    ));
    let flat: Vec<DVec3> = cube
        .positions
        .iter()
        .map(|p| DVec3::new(p.x, p.y, 0.0))
        .collect();
    let squares = [[0, 1, 3], [0, 3, 2], [4, 5, 7], [4, 7, 6]];
    assert_eq!(
        Solid::new(&flat, &squares).unwrap_err(),
        SolidError::NoVolume { parts: 1 }
    );
    assert!(SolidError::NoVolume { parts: 2 }
        .to_string()
        .contains("flat"));
}

#[test]
fn on_a_closed_mesh_counted_crossings_answer_as_the_winding_number_for_100k_points() {
    let skin = sample_skin("template");
    let mesh = crate::mesh::Mesh::from_triangles(&skin.positions, &skin.triangles).unwrap();
    let closed = mesh.bvh();
    let points = points_near_and_far(&skin.positions, &skin.triangles, 100_000);
    use rayon::prelude::*;
    let disagreeing: Vec<usize> = (0..points.len())
        .into_par_iter()
        .filter(|&i| closed.contains(points[i]) != (closed.winding_number(points[i]).abs() >= 0.5))
        .collect();
    assert!(
        disagreeing.is_empty(),
        "{} points disagree, first {:?}",
        disagreeing.len(),
        &disagreeing[..disagreeing.len().min(5)]
    );
}
