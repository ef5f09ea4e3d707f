//! Envelope of a 13,380-vertex character (the template and fat skins, 26,756 triangles) at
//! the default resolution (160 voxels along the skeleton's height): time per stage total,
//! grid, output size. Run with `cargo bench --bench envelope`.

#[path = "../tests/common/sample_data.rs"]
mod sample_data;

use cagecast::envelope::{build_envelope, EnvelopeOptions};
use std::time::Instant;

fn main() {
    println!("{} threads", rayon::current_num_threads());
    for name in ["template", "fat"] {
        let (skin, rig) = sample_data::character(name).expect("bundled character");
        let mut times = Vec::new();
        let mut last = None;
        for _ in 0..3 {
            let started = Instant::now();
            let envelope = build_envelope(
                skin.positions(),
                skin.triangles(),
                rig.positions(),
                &EnvelopeOptions::default(),
            )
            .expect("envelope");
            times.push(started.elapsed().as_secs_f64());
            last = Some(envelope);
        }
        times.sort_by(f64::total_cmp);
        let envelope = last.expect("three runs");
        println!(
            "{name}: {:8.1} ms (median of 3), grid {:?} voxel {:.4}, {} vertices, {} cut regions",
            1e3 * times[1],
            envelope.report.grid,
            envelope.report.voxel_size,
            envelope.mesh.positions().len(),
            envelope.report.cuts.len()
        );
    }
}
