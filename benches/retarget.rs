//! Retarget figures: binding 76,561 points (the template muscle pack's 61,864 vertices plus
//! 14,697 jittered copies, the paper's muscle-model size) to the template's (8,4,2) cage,
//! deforming them with the fat character's cage, the streaming map, and a whole retarget
//! (both cages, skin + muscles mapped, fit measured), the inside test of the mapped muscles
//! point by point and by surface-free balls, plus peak memory.
//! Goals: bind <= 1.0 s, deform <= 20 ms, whole retarget <= 3 s on 2 cores, measure <= half
//! of map.
//! Run with `cargo bench --bench retarget`.

#[path = "../tests/common/sample_data.rs"]
mod sample_data;

use cagecast::cage::{build_cage_for_rig, CageOptions};
use cagecast::io::obj::read_obj;
use cagecast::metrics::{points_inside, points_inside_skin};
use cagecast::mvc::{map_points, Binding};
use cagecast::progress::Progress;
use cagecast::retarget::{retarget, skin_fit, Character, Timings};
use glam::DVec3;
use sample_data::{character, folder, END_JOINTS};
use std::time::Instant;

/// Whole retargets timed; the median one is printed.
const RETARGET_RUNS: usize = 5;

fn main() {
    let (template_skin, template_rig) = character("template").expect("template");
    let (fat_skin, fat_rig) = character("fat").expect("fat");
    let ends_t = template_rig.find_all(&END_JOINTS).expect("ends");
    let ends_f = fat_rig.find_all(&END_JOINTS).expect("ends");
    let options = CageOptions::with_density(8, 4, 2);
    let (_, cage_t) = build_cage_for_rig(
        &template_skin,
        &template_rig,
        &ends_t,
        &options,
        Progress::none(),
    )
    .expect("cage");
    let (_, cage_f) =
        build_cage_for_rig(&fat_skin, &fat_rig, &ends_f, &options, Progress::none()).expect("cage");
    let muscles = read_obj(&folder().join("template_muscles.obj"))
        .expect("muscles")
        .positions;
    let mut points = muscles.clone();
    let jitter = |i: usize| {
        DVec3::new(
            ((i * 7919) % 1000) as f64,
            ((i * 104_729) % 1000) as f64,
            ((i * 1_299_709) % 1000) as f64,
        ) * 2e-5
            - 0.01
    };
    points
        .extend((0..76_561 - muscles.len()).map(|i| muscles[(i * 4) % muscles.len()] + jitter(i)));
    println!(
        "{} points, cage {} vertices / {} triangles, {} threads",
        points.len(),
        cage_t.positions.len(),
        cage_t.triangles.len(),
        rayon::current_num_threads()
    );
    let started = Instant::now();
    let binding = Binding::new(
        &cage_t.positions,
        &cage_t.triangles,
        &points,
        Progress::none(),
    )
    .expect("bind");
    println!(
        "bind:            {:8.1} ms ({:.1} us per point per core)",
        ms(started),
        2e3 * ms(started) / points.len() as f64
    );
    let mut out = vec![DVec3::ZERO; points.len()];
    let mut deform_times: Vec<f64> = (0..11)
        .map(|_| {
            let started = Instant::now();
            binding.deform(&cage_f.positions, &mut out).expect("deform");
            ms(started)
        })
        .collect();
    deform_times.sort_by(f64::total_cmp);
    println!(
        "deform:          {:8.1} ms (median of 11), weights {:.1} MB",
        deform_times[5],
        binding.weight_bytes() as f64 / 1e6
    );
    let started = Instant::now();
    map_points(
        &cage_t.positions,
        &cage_t.triangles,
        &cage_f.positions,
        &points,
        Progress::none(),
    )
    .expect("map");
    println!("streaming map:   {:8.1} ms", ms(started));
    drop(binding);
    let template = Character {
        skin: &template_skin,
        rig: &template_rig,
        end_joints: &ends_t,
        region_end_joints: &ends_t,
    };
    let target = Character {
        skin: &fat_skin,
        rig: &fat_rig,
        end_joints: &ends_f,
        region_end_joints: &ends_f,
    };
    // Five whole retargets, one at a time (peak memory stays that of one); the run of the
    // median measure / map ratio is printed with the ratio's range, as one run on a shared
    // machine can be off by 10%.
    let run = || {
        let started = Instant::now();
        let r = retarget(
            template,
            target,
            &muscles,
            &options,
            None,
            Some(skin_fit::DEFAULT_RADIUS),
            Progress::none(),
        )
        .expect("retarget");
        (ms(started), r)
    };
    let mut runs: Vec<(f64, Timings)> = (1..RETARGET_RUNS)
        .map(|_| run())
        .map(|(t, r)| (t, r.timings))
        .collect();
    let (last_ms, r) = run();
    runs.push((last_ms, r.timings));
    let ratio = |t: &Timings| t.measure / t.map;
    runs.sort_by(|a, b| ratio(&a.1).total_cmp(&ratio(&b.1)));
    let (lowest, highest) = (ratio(&runs[0].1), ratio(&runs[RETARGET_RUNS - 1].1));
    let (whole_ms, timings) = runs[RETARGET_RUNS / 2];
    println!(
        "whole retarget:  {:8.1} ms (cages {:.1} + {:.1} ms, map {:.1} ms, skin fit {:.1} ms, measure {:.1} ms; the median of {RETARGET_RUNS} runs by measure / map)",
        whole_ms,
        1e3 * timings.template_cage,
        1e3 * timings.target_cage,
        1e3 * timings.map,
        1e3 * timings.skin_fit,
        1e3 * timings.measure
    );
    println!(
        "measure / map:   {:8.2} (median; {lowest:.2}-{highest:.2} over the runs)",
        ratio(&timings)
    );
    let started = Instant::now();
    let one_by_one = points_inside(&r.mapped_embedded, fat_skin.bvh());
    let one_by_one_ms = ms(started);
    let started = Instant::now();
    let by_balls = points_inside_skin(&r.mapped_embedded, &fat_skin);
    println!(
        "inside test:     {:8.1} ms by surface-free balls, {:.1} ms point by point ({} muscle vertices in the fat skin, {})",
        ms(started),
        one_by_one_ms,
        r.mapped_embedded.len(),
        if by_balls == one_by_one { "same answers" } else { "ANSWERS DIFFER" }
    );
    println!("peak memory:     {:8.1} MB (VmHWM)", peak_memory_mb());
}

fn ms(since: Instant) -> f64 {
    since.elapsed().as_secs_f64() * 1e3
}

fn peak_memory_mb() -> f64 {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("VmHWM:"))
                .and_then(|l| l.split_whitespace().nth(1)?.parse::<f64>().ok())
        })
        .map_or(f64::NAN, |kb| kb / 1024.0)
}
