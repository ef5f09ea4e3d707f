//! Preparation on the production-style template files (each trait alone) and on cases built
//! here from the clean template: a non-manifold edge, degenerate faces, flipped faces,
//! problems listed all at once, joints just outside the skin.

use super::*;
use crate::cage::{build_cage, Cage, CageOptions};
use crate::io::obj::{read_obj, PolygonMesh};
use crate::io::skeleton_json::read_skeleton_json;
use crate::progress::Progress;
use crate::skeleton::{CageSkeleton, Skeleton};
use std::path::Path;
use std::sync::OnceLock;

const ENDS: [&str; 5] = ["hand_l", "hand_r", "foot_l", "foot_r", "head"];

fn data(path: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data")
        .join(path)
}

fn clean_polygons() -> &'static PolygonMesh {
    static CLEAN: OnceLock<PolygonMesh> = OnceLock::new();
    CLEAN.get_or_init(|| read_obj(&data("makehuman/template.obj")).unwrap())
}

fn rig() -> Skeleton {
    let file = read_skeleton_json(&data("makehuman/template.skeleton.json")).unwrap();
    Skeleton::new(&file.positions, &file.parents, file.names).unwrap()
}

fn ends(rig: &Skeleton) -> Vec<usize> {
    rig.find_all(&ENDS).unwrap()
}

fn joints(rig: &Skeleton) -> Vec<DVec3> {
    let cage = CageSkeleton::new(rig, &ends(rig)).unwrap();
    (0..cage.len()).map(|n| cage.position(n)).collect()
}

fn groups(polygons: &PolygonMesh) -> Vec<FaceGroup> {
    polygons
        .objects
        .iter()
        .map(|o| FaceGroup {
            name: o.name.clone(),
            faces: o.first_face..o.first_face + o.face_count,
        })
        .collect()
}

fn prepare(polygons: &PolygonMesh) -> Result<PreparedSkin, crate::Error> {
    let groups = groups(polygons);
    let skin = SkinPolygons {
        positions: &polygons.positions,
        face_counts: &polygons.face_counts,
        face_indices: &polygons.face_indices,
        groups: &groups,
    };
    prepare_skin(skin, &joints(&rig()), &PrepareOptions::default())
}

fn cage_of(mesh: &Mesh, rig: &Skeleton) -> Cage {
    let skeleton = CageSkeleton::new(rig, &ends(rig)).unwrap();
    build_cage(mesh, &skeleton, &CageOptions::default(), Progress::none()).unwrap()
}

fn clean_cage() -> &'static Cage {
    static CAGE: OnceLock<Cage> = OnceLock::new();
    CAGE.get_or_init(|| {
        let p = clean_polygons();
        let mesh = Mesh::from_polygons(&p.positions, &p.face_counts, &p.face_indices).unwrap();
        cage_of(&mesh, &rig())
    })
}

/// Same faces as the clean template's cage, every vertex within `fraction` of the diagonal.
fn assert_cage_matches_clean(cage: &Cage, fraction: f64) {
    let clean = clean_cage();
    assert_eq!(cage.triangles, clean.triangles);
    let p = clean_polygons();
    let (lo, hi) = crate::mesh::bounds(p.positions.iter().copied());
    let worst = cage
        .positions
        .iter()
        .zip(&clean.positions)
        .map(|(a, b)| a.distance(*b))
        .fold(0.0, f64::max);
    assert!(
        worst <= fraction * (hi - lo).length(),
        "a cage vertex is {worst} from the clean cage's"
    );
}

/// The prepared mesh is the clean template itself: same vertices in the same order, same triangles.
fn assert_is_clean_template(mesh: &Mesh) {
    let p = clean_polygons();
    let clean = Mesh::from_polygons(&p.positions, &p.face_counts, &p.face_indices).unwrap();
    assert_eq!(mesh.positions(), clean.positions());
    assert_eq!(mesh.triangles(), clean.triangles());
}

#[test]
fn the_clean_template_is_left_as_it_is() {
    let prepared = prepare(clean_polygons()).unwrap();
    assert!(
        prepared.report.is_unchanged(),
        "{:?}",
        prepared.report.summary()
    );
    assert_is_clean_template(&prepared.mesh);
    assert_eq!(
        prepared.report.vertex_source,
        (0..13_380).collect::<Vec<u32>>()
    );
}

#[test]
fn seams_are_welded_back_to_the_clean_template() {
    let polygons = read_obj(&data("production/template_seams.obj")).unwrap();
    let prepared = prepare(&polygons).unwrap();
    let report = &prepared.report;
    assert_eq!(report.welded_vertices.count, 227);
    assert!(report.welded_vertices.examples.iter().all(|&v| v >= 13_380));
    assert!(report.holes_closed.is_empty() && report.set_aside.is_empty());
    assert_is_clean_template(&prepared.mesh);
    let duplicate = report.welded_vertices.examples[0] as usize;
    let target = report.vertex_target[duplicate] as usize;
    assert!(target < 13_380);
    assert_eq!(
        polygons.positions[duplicate],
        prepared.mesh.positions()[target]
    );
    assert_cage_matches_clean(&cage_of(&prepared.mesh, &rig()), 0.0);
}

#[test]
fn eyeballs_and_eyelashes_are_set_aside_by_name() {
    let polygons = read_obj(&data("production/template_eyes.obj")).unwrap();
    let prepared = prepare(&polygons).unwrap();
    let names: Vec<&str> = prepared
        .report
        .set_aside
        .iter()
        .map(|p| p.name.as_str())
        .collect();
    assert_eq!(names, vec!["eyeball", "eyelashes", "eyeball", "eyelashes"]);
    assert!(
        prepared.report.holes_closed.is_empty(),
        "caps of set-aside parts are not reported"
    );
    assert_is_clean_template(&prepared.mesh);
    assert_cage_matches_clean(&cage_of(&prepared.mesh, &rig()), 0.0);
    assert!(prepared.report.vertex_target[13_380..]
        .iter()
        .all(|&v| v == u32::MAX));
}

#[test]
fn eye_sockets_and_mouth_are_capped_and_the_cage_stays_close() {
    let polygons = read_obj(&data("production/template_holes.obj")).unwrap();
    let prepared = prepare(&polygons).unwrap();
    let report = &prepared.report;
    assert_eq!(report.holes_closed.len(), 3, "{:?}", report.summary());
    let kept: Vec<u32> = report
        .vertex_source
        .iter()
        .copied()
        .filter(|&v| v != u32::MAX)
        .collect();
    assert!(
        kept.windows(2).all(|w| w[0] < w[1]),
        "kept vertices stay in input order"
    );
    assert_eq!(
        report.vertex_source.len() - kept.len(),
        3,
        "one centre per cap"
    );
    for (vertex, &input) in report.vertex_source.iter().enumerate() {
        if input != u32::MAX {
            assert_eq!(
                prepared.mesh.positions()[vertex],
                polygons.positions[input as usize]
            );
            assert_eq!(report.vertex_target[input as usize], vertex as u32);
        }
    }
    let caps: usize = report.holes_closed.iter().map(|h| h.cap_triangles).sum();
    assert_eq!(prepared.mesh.triangles().len(), 2 * 13_306 + caps);
    assert_eq!(prepared.mesh.genus(), 0);
    let cage = cage_of(&prepared.mesh, &rig());
    assert_cage_matches_clean(&cage, 0.005);
}

#[test]
fn strict_keeps_todays_refusal() {
    let polygons = read_obj(&data("production/template_holes.obj")).unwrap();
    let skin = SkinPolygons {
        positions: &polygons.positions,
        face_counts: &polygons.face_counts,
        face_indices: &polygons.face_indices,
        groups: &[],
    };
    let options = PrepareOptions {
        strict: true,
        ..PrepareOptions::default()
    };
    let error = prepare_skin(skin, &[], &options).unwrap_err();
    assert!(
        matches!(
            error,
            crate::Error::Mesh(MeshError::Open {
                boundary_loops: 3,
                ..
            })
        ),
        "{error:?}"
    );
}

#[test]
fn a_fin_on_an_edge_is_split_off_and_set_aside() {
    let mut polygons = clean_polygons().clone();
    let [a, b, c] = [0, 1, 2].map(|k| polygons.face_indices[k]);
    let [pa, pb, pc] = [a, b, c].map(|v| polygons.positions[v as usize]);
    // The fin stands out of the skin, along face 0's outward normal.
    let out = (pa + pb) * 0.5 + (pb - pa).cross(pc - pa).normalize() * 0.1;
    polygons.positions.push(out);
    polygons.face_counts.push(3);
    polygons.face_indices.extend([a, b, 13_380]);
    let prepared = prepare(&polygons).unwrap();
    let report = &prepared.report;
    assert_eq!(report.non_manifold_edges.count, 1);
    assert_eq!(
        report.non_manifold_edges.examples,
        vec![[a.min(b), a.max(b)]]
    );
    assert_eq!(report.set_aside.len(), 1);
    assert_eq!(report.set_aside[0].example_face, 13_378);
    assert_is_clean_template(&prepared.mesh);
}

#[test]
fn degenerate_faces_are_dropped() {
    let mut polygons = clean_polygons().clone();
    let [a, b] = [polygons.face_indices[0], polygons.face_indices[1]];
    // A face that repeats a corner, and a sliver with its third corner on the edge a-b.
    let middle = (polygons.positions[a as usize] + polygons.positions[b as usize]) * 0.5;
    polygons.positions.push(middle);
    polygons.face_counts.extend([3, 3]);
    polygons.face_indices.extend([a, b, b, b, a, 13_380]);
    let prepared = prepare(&polygons).unwrap();
    assert_eq!(
        prepared.report.degenerate_faces.examples,
        vec![13_378, 13_379]
    );
    assert_is_clean_template(&prepared.mesh);
}

#[test]
fn flipped_faces_are_turned_back() {
    let mut polygons = clean_polygons().clone();
    let offsets: Vec<usize> = std::iter::once(0)
        .chain(polygons.face_counts.iter().scan(0usize, |s, &c| {
            *s += c as usize;
            Some(*s)
        }))
        .collect();
    for f in [10usize, 500, 7_000] {
        polygons.face_indices[offsets[f] + 1..offsets[f + 1]].reverse();
    }
    let prepared = prepare(&polygons).unwrap();
    assert_eq!(prepared.report.flipped_faces.examples, vec![10, 500, 7_000]);
    assert_is_clean_template(&prepared.mesh);
}

#[test]
fn every_problem_is_listed_at_once() {
    let mut polygons = clean_polygons().clone();
    for v in [3usize, 40, 900] {
        polygons.positions[v].x = f64::NAN;
    }
    let Err(crate::Error::Prepare(error)) = prepare(&polygons) else {
        panic!("NaN vertices must be refused");
    };
    assert_eq!(
        error.problems,
        [3, 40, 900]
            .map(|vertex| PrepareProblem::Mesh(MeshError::NonFiniteVertex { vertex }))
            .to_vec()
    );
    assert!(error.to_string().starts_with("3 problems"), "{error}");
    let options = PrepareOptions {
        max_problems: 2,
        ..PrepareOptions::default()
    };
    let skin = SkinPolygons {
        positions: &polygons.positions,
        face_counts: &polygons.face_counts,
        face_indices: &polygons.face_indices,
        groups: &[],
    };
    let Err(crate::Error::Prepare(error)) = prepare_skin(skin, &[], &options) else {
        panic!("NaN vertices must be refused");
    };
    assert_eq!((error.problems.len(), error.more), (2, 1));
}

#[test]
fn a_skin_around_no_joint_has_no_body() {
    let polygons = read_obj(&data("production/template_eyes.obj")).unwrap();
    let groups = groups(&polygons);
    let skin = SkinPolygons {
        positions: &polygons.positions,
        face_counts: &polygons.face_counts,
        face_indices: &polygons.face_indices,
        groups: &groups,
    };
    let far = [DVec3::splat(1e3)];
    let Err(crate::Error::Prepare(error)) = prepare_skin(skin, &far, &PrepareOptions::default())
    else {
        panic!("no piece encloses the joint");
    };
    assert_eq!(error.problems, vec![PrepareProblem::NoBody { pieces: 5 }]);
}

/// The template rig with joint `name` moved `fraction` of the diagonal outside the skin,
/// beyond its nearest skin point.
fn rig_with_joint_outside(mesh: &Mesh, name: &str, fraction: f64) -> Skeleton {
    let rig = rig();
    let joint = rig.find(name).unwrap();
    let at = rig.position(joint);
    let nearest = mesh.bvh().closest_point(at).unwrap();
    let out = nearest.point + (nearest.point - at).normalize() * fraction * mesh.diagonal();
    let mut positions = rig.positions().to_vec();
    positions[joint] = out;
    let parents: Vec<i64> = (0..rig.len())
        .map(|j| rig.parent(j).map_or(-1, |p| p as i64))
        .collect();
    let names = (0..rig.len()).map(|j| rig.name(j).to_string()).collect();
    Skeleton::new(&positions, &parents, names).unwrap()
}

#[test]
fn a_joint_one_percent_outside_is_moved_inside() {
    let mesh = prepare(clean_polygons()).unwrap().mesh;
    let rig = rig_with_joint_outside(&mesh, "lowerarm_l", 0.01);
    let (moved_rig, moves) = prepare_joints(&mesh, &rig, &ends(&rig), 20).unwrap();
    assert_eq!(moves.len(), 1);
    assert_eq!(moves[0].joint, "lowerarm_l");
    assert!((moves[0].outside_percent - 1.0).abs() < 0.01, "{moves:?}");
    let joint = rig.find("lowerarm_l").unwrap();
    assert!(mesh.bvh().contains(moved_rig.position(joint)));
    let cage = cage_of(&mesh, &moved_rig);
    assert_eq!(cage.triangles, clean_cage().triangles);
}

#[test]
fn joints_far_outside_are_all_named_with_their_distance() {
    let mesh = prepare(clean_polygons()).unwrap().mesh;
    let rig = rig_with_joint_outside(&mesh, "lowerarm_l", 0.03);
    let rig_file = {
        let joint = rig.find("calf_r").unwrap();
        let at = rig.position(joint);
        let mut positions = rig.positions().to_vec();
        positions[joint] = at + DVec3::Z * mesh.diagonal();
        let parents: Vec<i64> = (0..rig.len())
            .map(|j| rig.parent(j).map_or(-1, |p| p as i64))
            .collect();
        Skeleton::new(
            &positions,
            &parents,
            (0..rig.len()).map(|j| rig.name(j).to_string()).collect(),
        )
        .unwrap()
    };
    let Err(crate::Error::Prepare(error)) = prepare_joints(&mesh, &rig_file, &ends(&rig_file), 20)
    else {
        panic!("joints far outside must be refused");
    };
    let named: Vec<&str> = error
        .problems
        .iter()
        .filter_map(|p| match p {
            PrepareProblem::JointOutside { joint, percent, .. } => {
                assert!(*percent > 2.0);
                Some(joint.as_str())
            }
            _ => None,
        })
        .collect();
    assert_eq!(
        named,
        vec!["calf_r", "lowerarm_l"]
            .into_iter()
            .filter(|n| named.contains(n))
            .collect::<Vec<_>>()
    );
    assert_eq!(named.len(), 2);
    assert!(
        error.to_string().contains("lowerarm_l") && error.to_string().contains("% of the diagonal")
    );
}
