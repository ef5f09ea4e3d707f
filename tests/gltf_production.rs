//! Acceptance of issue 11 on the production glTF files (seams, eyes, holes all at once):
//! `template_prod.glb` and `fat_prod.glb` read directly give the clean characters' cages, and
//! the retarget between them fits as well as the clean one and writes a `.glb` that reads
//! back. Their whole-body cages (issue 13) are the clean ones too and repair to no faces
//! meeting and no sphere fold. Heavy: skipped in debug builds;
//! `cargo test --release --test gltf_production` runs it.
//!
//! The files are in metres, the clean characters (data/makehuman) in decimetres: the clean
//! results are scaled by 0.1 to compare.

#[path = "common/sample_data.rs"]
mod sample_data;

use cagecast::cage::{build_cage_for_rig, Cage, CageOptions};
use cagecast::io::gltf::write::ExtraMesh;
use cagecast::io::gltf::{read_gltf, GltfCharacter, GltfOptions};
use cagecast::io::obj::read_obj;
use cagecast::mesh::Mesh;
use cagecast::prepare::{prepare_character, FaceGroup, PrepareOptions, SkinPolygons};
use cagecast::progress::Progress;
use cagecast::repair::{intersect, repair_cage, RepairOptions};
use cagecast::retarget::{retarget, skin_fit, Character};
use cagecast::skeleton::{whole_body_end_joints, CageSkeleton, Skeleton};
use cagecast::sphere::SphereMap;
use sample_data::{character, END_JOINTS};
use std::path::Path;

const CLEAN_TO_PRODUCTION: f64 = 0.1;

fn production(name: &str) -> GltfCharacter {
    let path =
        Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("data/production/{name}_prod.glb"));
    read_gltf(&path, &GltfOptions::default()).unwrap()
}

/// The skin a cage is built on: the file's polygons through skin preparation (seams welded,
/// eyes and eyelashes set aside, eye sockets and mouth capped), as `cagecast cage` does.
fn prepared_skin(c: &GltfCharacter) -> Mesh {
    let rig = rig(c);
    let ends = rig.find_all(&END_JOINTS).unwrap();
    let groups = FaceGroup::of_objects(&c.skin);
    let polygons = SkinPolygons {
        positions: &c.skin.positions,
        face_counts: &c.skin.face_counts,
        face_indices: &c.skin.face_indices,
        groups: &groups,
    };
    prepare_character(polygons, &rig, &ends, &PrepareOptions::default())
        .unwrap_or_else(|e| panic!("preparation of the production skin failed: {e}"))
        .skin
        .mesh
}

fn rig(c: &GltfCharacter) -> Skeleton {
    let s = &c.skeleton;
    Skeleton::new(&s.positions, &s.parents, s.names.clone()).unwrap()
}

/// The production file's prepared skin and its cage at (8,8,4) with the end joints `ends`
/// picks from the paper's, checked against the clean character's cage: the same faces and
/// every vertex within 0.5% of the diagonal of the clean one (scaled to metres). Also the
/// largest vertex offset, as a fraction of the diagonal.
fn production_cage_matching_the_clean_one(
    name: &str,
    ends: fn(&Skeleton, Vec<usize>) -> Vec<usize>,
) -> (Mesh, Cage, f64) {
    let options = CageOptions::with_density(8, 8, 4);
    let cage_of = |skin: &Mesh, rig: &Skeleton| {
        let ends = ends(rig, rig.find_all(&END_JOINTS).unwrap());
        build_cage_for_rig(skin, rig, &ends, &options, Progress::none())
            .unwrap()
            .1
    };
    let read = production(name);
    let skin = prepared_skin(&read);
    let cage = cage_of(&skin, &rig(&read));
    let (clean_skin, clean_rig) = character(name).unwrap();
    let clean = cage_of(&clean_skin, &clean_rig);
    assert_eq!(cage.triangles, clean.triangles, "{name}");
    let diagonal = CLEAN_TO_PRODUCTION * clean_skin.diagonal();
    let largest = (cage.positions.iter().zip(&clean.positions))
        .map(|(p, q)| p.distance(*q * CLEAN_TO_PRODUCTION))
        .fold(0.0, f64::max);
    assert!(
        largest <= 0.005 * diagonal,
        "{name}: a cage vertex is {largest} from the clean one"
    );
    (skin, cage, largest / diagonal)
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with cargo test --release")]
fn production_glb_cages_match_the_clean_characters() {
    for name in ["template", "fat"] {
        production_cage_matching_the_clean_one(name, |_, paper_ends| paper_ends);
    }
}

/// Whole-body cages (`--whole-body`: fingers, toes, head) of the production files: the
/// clean characters' faces, vertices within 0.5% of the diagonal of theirs, and a repair with
/// the default options that ends clean: no faces meeting, no sphere fold.
#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with cargo test --release")]
fn production_whole_body_cages_match_the_clean_ones_and_repair_clean() {
    for name in ["template", "fat"] {
        let (skin, cage, offset) = production_cage_matching_the_clean_one(name, |rig, ends| {
            whole_body_end_joints(rig, &ends)
        });
        let sphere = SphereMap::new(skin.positions(), skin.triangles(), Progress::none()).unwrap();
        let (fixed, report) = repair_cage(
            &skin,
            Some(&sphere),
            &cage,
            &RepairOptions::default(),
            Progress::none(),
        )
        .unwrap();
        println!(
            "{name}_prod whole body: largest vertex offset {offset:.2e} of the diagonal, pairs {} -> {}, folds {} -> {}, {:.2} s",
            report.before.intersecting_pairs,
            report.after.intersecting_pairs,
            report.before.sphere_folds,
            report.after.sphere_folds,
            report.seconds
        );
        assert!(report.is_clean(), "{name}: {:?}", report.after);
        assert_eq!(
            intersect::intersecting_pairs(&fixed.positions, &fixed.triangles),
            Vec::<[u32; 2]>::new(),
            "{name}: pairs left"
        );
    }
}

#[test]
#[cfg_attr(debug_assertions, ignore = "heavy: run with cargo test --release")]
fn production_retarget_fits_as_well_as_the_clean_one_and_writes_a_glb() {
    let options = CageOptions::with_density(8, 8, 4);
    let muscles = read_obj(&sample_data::folder().join("template_muscles.obj")).unwrap();
    let fit = Some(skin_fit::DEFAULT_RADIUS);

    let (clean_template, clean_template_rig) = character("template").unwrap();
    let (clean_fat, clean_fat_rig) = character("fat").unwrap();
    let (t_ends, f_ends) = (
        clean_template_rig.find_all(&END_JOINTS).unwrap(),
        clean_fat_rig.find_all(&END_JOINTS).unwrap(),
    );
    let clean = retarget(
        Character {
            skin: &clean_template,
            rig: &clean_template_rig,
            end_joints: &t_ends,
            region_end_joints: &t_ends,
        },
        Character {
            skin: &clean_fat,
            rig: &clean_fat_rig,
            end_joints: &f_ends,
            region_end_joints: &f_ends,
        },
        &muscles.positions,
        &options,
        None,
        fit,
        Progress::none(),
    )
    .unwrap();

    let (template, fat) = (production("template"), production("fat"));
    let (template_skin, fat_skin) = (prepared_skin(&template), prepared_skin(&fat));
    let (template_rig, fat_rig) = (rig(&template), rig(&fat));
    let (t_ends, f_ends) = (
        template_rig.find_all(&END_JOINTS).unwrap(),
        fat_rig.find_all(&END_JOINTS).unwrap(),
    );
    let points: Vec<_> = muscles
        .positions
        .iter()
        .map(|p| *p * CLEAN_TO_PRODUCTION)
        .collect();
    let result = retarget(
        Character {
            skin: &template_skin,
            rig: &template_rig,
            end_joints: &t_ends,
            region_end_joints: &t_ends,
        },
        Character {
            skin: &fat_skin,
            rig: &fat_rig,
            end_joints: &f_ends,
            region_end_joints: &f_ends,
        },
        &points,
        &options,
        None,
        fit,
        Progress::none(),
    )
    .unwrap();
    let (ours, theirs) = (
        result.fit.percent(result.fit.mapped_to_target.mean),
        clean.fit.percent(clean.fit.mapped_to_target.mean),
    );
    assert!(
        (ours - theirs).abs() <= 0.02,
        "Metro mean {ours}% against the clean {theirs}%"
    );

    let cage_skeleton = CageSkeleton::new(&fat_rig, &f_ends).unwrap();
    let joints: Vec<usize> = (0..cage_skeleton.len())
        .map(|n| cage_skeleton.joint(n))
        .collect();
    let part = ExtraMesh {
        name: "muscles".into(),
        positions: result.mapped_embedded.clone(),
        triangles: muscles.fan_triangles(0..muscles.face_counts.len()),
        normals: false,
    };
    let glb = fat.with_extra_meshes_glb(&[part], &joints).unwrap();
    let document = gltf::Gltf::from_slice(&glb).unwrap();
    assert_eq!(document.meshes().len(), 2);
}
