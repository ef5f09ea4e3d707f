//! Acceptance of the body layout (issue 12): rigs from other sources on the bundled
//! characters give the same cage connectivity, the joint order does not matter, and long
//! chains and wide stars give a result or a clear error at once (issue 14).
//! Heavy: run with `cargo test --release`.

mod common;

#[path = "common/sample_data.rs"]
mod sample_data;

use cagecast::cage::layout::{BodyLayout, Part, SectionScheme};
use cagecast::cage::{build_cage_for_rig, Cage, CageOptions};
use cagecast::progress::Progress;
use cagecast::skeleton::{CageSkeleton, Skeleton, SkeletonError};
use common::rigs::{self, styled, Style, STYLES};
use glam::DVec3;
use sample_data::{character, CHARACTERS};
use std::time::Instant;

fn cage(skin: &cagecast::mesh::Mesh, rig: &Skeleton, ends: &[usize], d: (u32, u32, u32)) -> Cage {
    build_cage_for_rig(
        skin,
        rig,
        ends,
        &CageOptions::with_density(d.0, d.1, d.2),
        Progress::none(),
    )
    .unwrap()
    .1
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "minutes in a debug build; run with cargo test --release"
)]
fn every_rig_style_gives_the_same_cage_faces_on_every_character() {
    for density in [(8, 4, 2), (8, 8, 4)] {
        let mut reference: Option<Vec<[u32; 3]>> = None;
        for name in CHARACTERS {
            let (skin, game) = character(name).unwrap();
            for style in STYLES {
                let styled = styled(&game, style);
                // The joints added to the game rig (on its bones) stay inside the skin.
                let bvh = skin.bvh();
                let added = (0..styled.rig.len())
                    .filter(|&j| game.find(styled.rig.name(j)).is_none())
                    .map(|j| styled.rig.position(j))
                    .filter(|p| (0..game.len()).all(|k| game.position(k) != *p));
                for p in added {
                    assert!(
                        bvh.contains(p),
                        "{name} {style:?}: joint at {p} inside the skin"
                    );
                }
                let cage = cage(&skin, &styled.rig, &styled.end_joints, density);
                println!(
                    "{name} {style:?} {density:?}: {} vertices, {} triangles",
                    cage.positions.len(),
                    cage.triangles.len()
                );
                match &reference {
                    None => reference = Some(cage.triangles),
                    Some(faces) => assert!(
                        *faces == cage.triangles,
                        "{name} {style:?} at {density:?}: the faces differ from the template's game rig"
                    ),
                }
            }
        }
    }
}

#[test]
fn the_layout_names_the_parts_of_every_rig_style() {
    let (skin, game) = character("template").unwrap();
    for style in STYLES {
        let styled = styled(&game, style);
        let skeleton = CageSkeleton::new(&styled.rig, &styled.end_joints).unwrap();
        let layout = BodyLayout::new(&skeleton, skin.positions(), SectionScheme::Layout);
        assert_eq!(
            layout.parts(),
            [
                Part::LeftLeg,
                Part::RightLeg,
                Part::Spine,
                Part::LeftArm,
                Part::RightArm,
                Part::Neck
            ],
            "{style:?}"
        );
        let ends = rigs::end_joint_names(style);
        let part_of = |joint: &str| {
            let node = skeleton
                .node_of_joint(styled.rig.find(joint).unwrap())
                .unwrap();
            layout.node_parts[node]
        };
        assert_eq!(
            part_of(ends[0]),
            Part::LeftArm,
            "{style:?}: the character's left hand is +x"
        );
        assert_eq!(part_of(ends[3]), Part::RightLeg, "{style:?}");
        assert_eq!(part_of(ends[4]), Part::Neck, "{style:?}");
    }
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "slow in a debug build; run with cargo test --release"
)]
fn permuting_the_joint_list_changes_neither_faces_nor_positions() {
    let (skin, game) = character("muscular").unwrap();
    for style in [Style::Game, Style::Cmu, Style::MakeHumanDefault] {
        let styled = styled(&game, style);
        let names = rigs::end_joint_names(style);
        let base = cage(&skin, &styled.rig, &styled.end_joints, (8, 4, 2));
        for seed in 1..=3 {
            let rig = rigs::permuted(&styled.rig, seed);
            let ends = rig.find_all(&names).unwrap();
            let permuted = cage(&skin, &rig, &ends, (8, 4, 2));
            assert_eq!(base.triangles, permuted.triangles, "{style:?} seed {seed}");
            let worst = base
                .positions
                .iter()
                .zip(&permuted.positions)
                .map(|(a, b)| a.distance(*b))
                .fold(0.0, f64::max);
            assert!(
                worst <= 1e-12,
                "{style:?} seed {seed}: a vertex moved by {worst}"
            );
        }
    }
}

/// The template rig with its left forearm cut into `joints` joints along the bone.
fn long_forearm(joints: usize) -> Skeleton {
    let (_, game) = character("template").unwrap();
    let mut all = rigs::joints_of(&game);
    let names: Vec<String> = (0..joints).map(|k| format!("forearm_{k}")).collect();
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    rigs::insert_between(&mut all, "lowerarm_l", "hand_l", &refs);
    rigs::skeleton_of(&all)
}

/// Runs `f` on a thread with a 256 KB stack.
fn on_small_stack<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    std::thread::Builder::new()
        .stack_size(256 * 1024)
        .spawn(f)
        .unwrap()
        .join()
        .unwrap()
}

#[test]
#[cfg_attr(
    debug_assertions,
    ignore = "seconds in a debug build; run with cargo test --release"
)]
fn a_chain_of_100000_joints_gives_the_usual_cage_on_a_small_stack() {
    let (skin, game) = character("template").unwrap();
    let ends = game.find_all(&rigs::end_joint_names(Style::Game)).unwrap();
    let usual = cage(&skin, &game, &ends, (8, 4, 2));
    let rig = long_forearm(100_000);
    let (triangles, seconds) = on_small_stack(move || {
        let (skin, _) = character("template").unwrap();
        let ends = rig.find_all(&rigs::end_joint_names(Style::Game)).unwrap();
        let started = Instant::now();
        let cage = cage(&skin, &rig, &ends, (8, 4, 2));
        (cage.triangles, started.elapsed().as_secs_f64())
    });
    println!("100,000-joint forearm: cage of the same faces in {seconds:.2} s (256 KB stack)");
    assert_eq!(triangles, usual.triangles);
}

#[test]
fn a_chain_of_100000_joints_with_per_bone_sections_is_refused_by_size() {
    let rig = long_forearm(100_000);
    let (seconds, error) = on_small_stack(move || {
        let (skin, _) = character("template").unwrap();
        let ends = rig.find_all(&rigs::end_joint_names(Style::Game)).unwrap();
        let options = CageOptions {
            sections: SectionScheme::PerBone,
            ..CageOptions::with_density(8, 4, 2)
        };
        let started = Instant::now();
        let result = build_cage_for_rig(&skin, &rig, &ends, &options, Progress::none());
        (
            started.elapsed().as_secs_f64(),
            result.err().map(|e| e.to_string()),
        )
    });
    println!("100,000-joint forearm per bone: {error:?} after {seconds:.2} s");
    let error = error.expect("a cage of millions of vertices is refused");
    assert!(error.contains("vertices"), "{error}");
}

#[test]
fn a_star_of_a_million_joints_gives_a_result_or_a_clear_error_on_a_small_stack() {
    let (seconds, few, all) = on_small_stack(|| {
        let started = Instant::now();
        let n = 1_000_000;
        let positions: Vec<DVec3> = (0..=n)
            .map(|k| match k {
                0 => DVec3::ZERO,
                k => DVec3::new((k as f64).cos(), (k as f64).sin(), 1e-3 * k as f64),
            })
            .collect();
        let parents: Vec<i64> = (0..=n).map(|k| if k == 0 { -1 } else { 0 }).collect();
        let star = Skeleton::new(&positions, &parents, Vec::new()).unwrap();
        println!(
            "1e6-joint star: skeleton validated in {:.2} s",
            started.elapsed().as_secs_f64()
        );
        let few = CageSkeleton::new(&star, &[1, 2, 3]).map(|c| c.len());
        let every: Vec<usize> = (1..=n).collect();
        let all = CageSkeleton::new(&star, &every).map(|c| c.len());
        (started.elapsed().as_secs_f64(), few, all)
    });
    println!("1e6-joint star: {few:?} and {all:?} in {seconds:.2} s (256 KB stack)");
    assert_eq!(few, Ok(4));
    assert!(matches!(
        all,
        Err(SkeletonError::TooManyLinks {
            links: 1_000_000,
            ..
        })
    ));
}
