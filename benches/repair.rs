//! Repair figures per bundled character at (8,8,4) and (12,12,6) with the paper's end joints,
//! then whole-body cages (`whole_body_end_joints`: fingers, toes, head) at (8,4,2) and (8,8,4):
//! spherical parameterization time, repair time, folds and 3D intersecting face pairs (contact
//! included) before and after. Goals: repair <= 1 s (paper's end joints), <= 2 s (whole body),
//! 0 pairs after. Every cage is repaired with the default options (as the command line does),
//! the search going on until the sphere folds are gone too. Run with
//! `cargo bench --bench repair` (`-- whole-body` for those cages only).

#[path = "../tests/common/sample_data.rs"]
mod sample_data;

use cagecast::cage::{build_cage_for_rig, CageOptions};
use cagecast::progress::Progress;
use cagecast::repair::{repair_cage, RepairOptions};
use cagecast::skeleton::whole_body_end_joints;
use cagecast::sphere::SphereMap;
use sample_data::{character, CHARACTERS, END_JOINTS};
use std::time::Instant;

fn main() {
    println!(
        "{:<12} {:>9} {:>9} {:>15} {:>15} {:>7} {:>9}",
        "character", "sphere s", "repair s", "folds b->a", "pairs b->a", "moved", "rounds"
    );
    let whole_body_only = std::env::args().any(|a| a == "whole-body");
    let runs = [
        (false, (8, 8, 4)),
        (false, (12, 12, 6)),
        (true, (8, 4, 2)),
        (true, (8, 8, 4)),
    ];
    for (whole_body, density) in runs {
        if whole_body_only && !whole_body {
            continue;
        }
        let which = if whole_body {
            "whole body"
        } else {
            "paper's end joints"
        };
        println!("{which}, density {density:?}");
        for name in CHARACTERS {
            let (skin, rig) = character(name).expect("character");
            let paper_ends = rig.find_all(&END_JOINTS).expect("ends");
            let ends = if whole_body {
                whole_body_end_joints(&rig, &paper_ends)
            } else {
                paper_ends
            };
            let (_, cage) = build_cage_for_rig(
                &skin,
                &rig,
                &ends,
                &CageOptions::with_density(density.0, density.1, density.2),
                Progress::none(),
            )
            .expect("cage");
            let started = Instant::now();
            let sphere = SphereMap::new(skin.positions(), skin.triangles(), Progress::none())
                .expect("sphere");
            let sphere_s = started.elapsed().as_secs_f64();
            let options = RepairOptions::default();
            let (_, r) = repair_cage(&skin, Some(&sphere), &cage, &options, Progress::none())
                .expect("repair");
            println!(
                "{name:<12} {sphere_s:>9.3} {:>9.3} {:>7} -> {:<5} {:>7} -> {:<5} {:>7} {:>9}",
                r.seconds,
                r.before.sphere_folds,
                r.after.sphere_folds,
                r.before.intersecting_pairs,
                r.after.intersecting_pairs,
                r.moved_vertices,
                r.iterations
            );
        }
    }
}
