//! Cage build figures: for the 13,380-vertex template skin, validating and triangulating the
//! polygons, building the BVH and the cage at (8,4,2), (8,8,4) and (12,12,6). Goal: <= 20 ms
//! median at (8,8,4) with the BVH included. Run with `cargo bench --bench cage`.

#[path = "../tests/common/sample_data.rs"]
mod sample_data;

use cagecast::cage::{build_cage_for_rig, CageOptions};
use cagecast::io::obj::read_obj;
use cagecast::mesh::Mesh;
use cagecast::progress::Progress;
use sample_data::{character, folder, END_JOINTS};
use std::time::Instant;

fn main() {
    let polygons = read_obj(&folder().join("template.obj")).expect("template skin");
    let (_, rig) = character("template").expect("template rig");
    let ends = rig.find_all(&END_JOINTS).expect("sample end joints");
    println!(
        "template skin: {} vertices, {} polygons; {} threads",
        polygons.positions.len(),
        polygons.face_counts.len(),
        rayon::current_num_threads()
    );
    for (d_c, d_b, d_r) in [(8, 4, 2), (8, 8, 4), (12, 12, 6)] {
        let options = CageOptions::with_density(d_c, d_b, d_r);
        let mut times = Vec::new();
        let mut vertices = 0;
        for _ in 0..21 {
            let started = Instant::now();
            let skin = Mesh::from_polygons(
                &polygons.positions,
                &polygons.face_counts,
                &polygons.face_indices,
            )
            .expect("valid skin");
            let mesh_ms = started.elapsed().as_secs_f64() * 1e3;
            let (_, cage) =
                build_cage_for_rig(&skin, &rig, &ends, &options, Progress::none()).expect("cage");
            vertices = cage.positions.len();
            times.push((started.elapsed().as_secs_f64() * 1e3, mesh_ms));
        }
        times.sort_by(|a, b| a.0.total_cmp(&b.0));
        let (total, mesh) = times[times.len() / 2];
        println!(
            "({d_c},{d_b},{d_r}): {vertices:5} cage vertices  total {total:7.2} ms median of 21 (mesh validation + BVH {mesh:6.2} ms, cage {:6.2} ms)",
            total - mesh
        );
    }
}
