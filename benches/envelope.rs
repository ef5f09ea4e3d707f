//! Envelope of the many-part test characters (a)-(d) (`tests/common/envelope_characters.rs`:
//! a robot of boxes, the 13,380-vertex template skin as 40 overlapping shells, the same
//! with 20 shells open, the robot with a hand on its thigh) and of the template and fat
//! skins themselves, at the default resolution (160 voxels along the skeleton's height):
//! median time of 3 runs, the time of each stage in that run, grid and output size.
//! Run with `cargo bench --bench envelope`.

#[path = "../tests/common/envelope_characters.rs"]
mod envelope_characters;
#[path = "../tests/common/sample_data.rs"]
mod sample_data;

use cagecast::envelope::{build_envelope, Envelope, EnvelopeOptions};
use cagecast::skeleton::Skeleton;
use envelope_characters::{hand_on_thigh, robot, sample_rig, skin_shells, Soup};
use glam::DVec3;

fn skin_soup(name: &str) -> (Soup, Skeleton) {
    let (skin, rig) = sample_data::character(name).expect("bundled character");
    let soup = Soup {
        positions: skin.positions().to_vec(),
        triangles: skin.triangles().to_vec(),
        part_starts: vec![0, skin.triangles().len()],
    };
    (soup, rig)
}

/// CPU seconds this process has used so far (user + system, from `/proc/self/stat`; zero
/// where that file does not exist): on a shared machine, the wall time of a run depends on
/// the load, its CPU time much less.
fn cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let after_name = stat.rsplit(')').next().unwrap_or("");
    let fields: Vec<f64> = after_name
        .split_whitespace()
        .skip(11)
        .take(2)
        .map(|f| f.parse().unwrap_or(0.0))
        .collect();
    fields.iter().sum::<f64>() / 100.0
}

fn run(name: &str, positions: &[DVec3], triangles: &[[u32; 3]], joints: &[DVec3]) {
    let cpu_before = cpu_seconds();
    let mut runs: Vec<(f64, Envelope)> = (0..3)
        .map(|_| {
            let envelope =
                build_envelope(positions, triangles, joints, &EnvelopeOptions::default())
                    .expect("envelope");
            (envelope.report.seconds, envelope)
        })
        .collect();
    let cpu = (cpu_seconds() - cpu_before) / 3.0;
    runs.sort_by(|a, b| a.0.total_cmp(&b.0));
    let (seconds, envelope) = &runs[1];
    let r = &envelope.report;
    let s = r.stages;
    println!(
        "{name:<18} {:7.1} ms (median of 3; {:.0} ms CPU per run; solid {:.0}, field {:.0}, topology {:.0}, surface {:.0}, report {:.0} ms), {} input vertices, grid {:?}, {} envelope vertices, {} cut regions",
        1e3 * seconds,
        1e3 * cpu,
        1e3 * s.solid,
        1e3 * s.field,
        1e3 * s.topology,
        1e3 * s.surface,
        1e3 * s.report,
        positions.len(),
        r.grid,
        envelope.mesh.positions().len(),
        r.cuts.len()
    );
}

fn main() {
    let load = std::fs::read_to_string("/proc/loadavg").unwrap_or_default();
    println!(
        "{} threads, load average {}",
        rayon::current_num_threads(),
        load.split_whitespace().next().unwrap_or("?")
    );
    let rig = sample_rig("template");
    let posed = hand_on_thigh(&rig);
    let characters = [
        ("(a) robot", robot(&rig), &rig),
        ("(b) shells", skin_shells(0), &rig),
        ("(c) open shells", skin_shells(20), &rig),
        ("(d) hand on thigh", robot(&posed), &posed),
    ];
    for (name, soup, rig) in &characters {
        run(name, &soup.positions, &soup.triangles, rig.positions());
    }
    for name in ["template", "fat"] {
        let (soup, rig) = skin_soup(name);
        run(name, &soup.positions, &soup.triangles, rig.positions());
    }
}
