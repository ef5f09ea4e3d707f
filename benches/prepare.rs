//! Skin preparation figures: `prepare_skin` on the 13,380-vertex template as it is and with
//! each production trait (split seams, eyeballs and eyelashes, open eye sockets and mouth),
//! beside `Mesh::from_polygons` alone (the strict checks, which preparation ends with), and
//! the ray tree that the prepared mesh builds on its first query (the cage build's first
//! step, not part of preparation).
//! Goal: <= 20 ms median for a 13k-vertex character. Run with `cargo bench --bench prepare`.

use cagecast::io::obj::read_obj;
use cagecast::mesh::Mesh;
use cagecast::prepare::{prepare_skin, FaceGroup, PrepareOptions, SkinPolygons};
#[path = "../tests/common/sample_data.rs"]
mod sample_data;

use cagecast::skeleton::CageSkeleton;
use sample_data::{character, END_JOINTS};
use std::path::Path;
use std::time::Instant;

const RUNS: usize = 21;

/// CPU time of this thread in ms (Linux `/proc/thread-self/schedstat`), 0 where unavailable:
/// on a shared machine it shows the work apart from the waiting for a core.
fn thread_cpu_ms() -> f64 {
    std::fs::read_to_string("/proc/thread-self/schedstat")
        .ok()
        .and_then(|s| s.split_whitespace().next()?.parse::<f64>().ok())
        .map_or(0.0, |ns| ns * 1e-6)
}

/// Median wall-clock and median thread CPU time of `RUNS` runs, in ms.
fn median_ms(mut run: impl FnMut()) -> (f64, f64) {
    let (mut wall, mut cpu): (Vec<f64>, Vec<f64>) = (0..RUNS)
        .map(|_| {
            let (started, cpu_started) = (Instant::now(), thread_cpu_ms());
            run();
            (
                started.elapsed().as_secs_f64() * 1e3,
                thread_cpu_ms() - cpu_started,
            )
        })
        .unzip();
    wall.sort_by(f64::total_cmp);
    cpu.sort_by(f64::total_cmp);
    (wall[RUNS / 2], cpu[RUNS / 2])
}

/// Median wall-clock time in ms of `run` on a fresh value from `make` (made outside the
/// timing), over `RUNS` runs.
fn median_of_fresh<T>(make: impl Fn() -> T, run: impl Fn(&T)) -> f64 {
    let mut wall: Vec<f64> = (0..RUNS)
        .map(|_| {
            let value = make();
            let started = Instant::now();
            run(&value);
            started.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    wall.sort_by(f64::total_cmp);
    wall[RUNS / 2]
}

fn main() {
    let (_, rig) = character("template").expect("template rig");
    let ends = rig.find_all(&END_JOINTS).expect("sample end joints");
    let cage_skeleton = CageSkeleton::new(&rig, &ends).expect("cage skeleton");
    let joints: Vec<_> = (0..cage_skeleton.len())
        .map(|n| cage_skeleton.position(n))
        .collect();
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    println!(
        "{} threads; median of {RUNS} runs",
        rayon::current_num_threads()
    );
    for file in [
        "makehuman/template.obj",
        "production/template_seams.obj",
        "production/template_eyes.obj",
        "production/template_holes.obj",
    ] {
        let polygons = read_obj(&data.join(file)).expect("skin");
        let groups = FaceGroup::of_objects(&polygons);
        let skin = SkinPolygons {
            positions: &polygons.positions,
            face_counts: &polygons.face_counts,
            face_indices: &polygons.face_indices,
            groups: &groups,
        };
        let options = PrepareOptions::default();
        let prepare_ms = median_ms(|| {
            prepare_skin(skin, &joints, &options).expect("prepared");
        });
        let prepared = || prepare_skin(skin, &joints, &options).expect("prepared");
        let tree_ms = median_of_fresh(prepared, |skin| {
            skin.mesh.bvh();
        });
        let strict_ms = median_ms(|| {
            let _ = Mesh::from_polygons(
                &polygons.positions,
                &polygons.face_counts,
                &polygons.face_indices,
            );
        });
        println!(
            "{file:32} {:6} vertices {:6} faces  prepare {:6.2} ms wall {:6.2} ms CPU  (Mesh::from_polygons alone {:6.2} ms wall {:6.2} ms CPU; ray tree on first query {:6.2} ms wall)",
            polygons.positions.len(),
            polygons.face_counts.len(),
            prepare_ms.0,
            prepare_ms.1,
            strict_ms.0,
            strict_ms.1,
            tree_ms,
        );
    }
}
