//! Repair figures per bundled character at (8,8,4): spherical parameterization time, repair
//! time, folds and 3D intersecting face pairs before and after. Goal: repair <= 1 s.
//! Run with `cargo bench --bench repair`.

#[path = "../tests/common/sample_data.rs"]
mod sample_data;

use cagecast::cage::{build_cage_for_rig, CageOptions};
use cagecast::progress::Progress;
use cagecast::repair::{repair_cage, RepairOptions};
use cagecast::sphere::SphereMap;
use sample_data::{character, CHARACTERS, END_JOINTS};
use std::time::Instant;

fn main() {
    println!(
        "{:<12} {:>9} {:>9} {:>15} {:>15} {:>7} {:>9}",
        "character", "sphere s", "repair s", "folds b->a", "pairs b->a", "moved", "rounds"
    );
    for density in [(8, 8, 4), (12, 12, 6)] {
        println!("density {density:?}");
        for name in CHARACTERS {
            let (skin, rig) = character(name).expect("character");
            let ends = rig.find_all(&END_JOINTS).expect("ends");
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
            let (_, r) = repair_cage(
                &skin,
                &sphere,
                &cage,
                &RepairOptions::default(),
                Progress::none(),
            )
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
