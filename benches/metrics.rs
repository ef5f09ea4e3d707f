//! Metro-style fit figures: template skin sampled and measured against the fat skin
//! (both 26,756 triangles). Prints samples per second for sampling, one-sided distances,
//! the inside test and the two-sided distance, on all threads and on one.
//! Run with `cargo bench --bench metrics`.

#[path = "../tests/common/sample_data.rs"]
mod sample_data;

use cagecast::metrics::{
    inside_fraction, one_sided_distance, per_vertex_error, sample_points, sample_surface,
    two_sided_distance, SampleDensity, SampledSurface,
};
use cagecast::progress::Progress;
use cagecast::raycast::TriangleBvh;
use glam::DVec3;
use std::time::Instant;

const FACE_SAMPLES: usize = 1_000_000;

fn main() {
    let (template, triangles) = sample_skin("template");
    let (fat, _) = sample_skin("fat");
    let template_bvh = TriangleBvh::new(&template, &triangles).expect("valid template skin");
    let fat_bvh = TriangleBvh::new(&fat, &triangles).expect("valid fat skin");
    println!(
        "template vs fat skin, {} triangles each, {} threads",
        triangles.len(),
        rayon::current_num_threads()
    );
    for threads in [rayon::current_num_threads(), 1] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        pool.install(|| {
            measure(
                &template,
                &fat,
                &triangles,
                &template_bvh,
                &fat_bvh,
                threads,
            )
        });
    }
}

fn measure(
    template: &[DVec3],
    fat: &[DVec3],
    triangles: &[[u32; 3]],
    template_bvh: &TriangleBvh,
    fat_bvh: &TriangleBvh,
    threads: usize,
) {
    println!("-- {threads} thread(s)");
    let start = Instant::now();
    let samples = sample_surface(template, triangles, SampleDensity::Total(FACE_SAMPLES), 1)
        .expect("sampling");
    let points = sample_points(&samples);
    rate("sampling", points.len(), start);

    let start = Instant::now();
    let stats = one_sided_distance(&points, fat_bvh, None, &Progress::none()).expect("distances");
    rate("template -> fat distance", points.len(), start);
    let percent = stats.in_percent_of(fat_bvh.diagonal());
    println!(
        "   mean {:.5} rms {:.5} max {:.5} variance {:.6} (mean {:.3}% max {:.3}% of the fat diagonal {:.3})",
        stats.mean,
        stats.rms,
        stats.max,
        stats.variance,
        percent.mean,
        percent.max,
        fat_bvh.diagonal()
    );

    let start = Instant::now();
    let inside = inside_fraction(&points, fat_bvh);
    rate("inside test", points.len(), start);
    println!(
        "   {:.2}% of template samples inside the fat skin",
        inside * 100.0
    );

    let fat_points = sample_points(
        &sample_surface(fat, triangles, SampleDensity::Total(FACE_SAMPLES), 2).expect("sampling"),
    );
    let start = Instant::now();
    let two_sided = two_sided_distance(
        SampledSurface {
            samples: &points,
            surface: template_bvh,
            filter: None,
        },
        SampledSurface {
            samples: &fat_points,
            surface: fat_bvh,
            filter: None,
        },
        &Progress::none(),
    )
    .expect("two-sided distance");
    rate("two-sided distance", points.len() + fat_points.len(), start);
    println!(
        "   fat -> template mean {:.5} max {:.5}; pooled mean {:.5} max {:.5}",
        two_sided.b_to_a.mean,
        two_sided.b_to_a.max,
        two_sided.combined.mean,
        two_sided.combined.max
    );
    let ground_truth = per_vertex_error(template, fat, None).expect("same topology");
    println!(
        "   per-vertex error mean {:.5} max {:.5}",
        ground_truth.mean, ground_truth.max
    );
}

fn rate(what: &str, count: usize, start: Instant) {
    let seconds = start.elapsed().as_secs_f64();
    println!(
        "{what:<26} {count:>8} samples in {:8.1} ms = {:6.2} M samples/s",
        seconds * 1e3,
        count as f64 / seconds / 1e6
    );
}

fn sample_skin(name: &str) -> (Vec<DVec3>, Vec<[u32; 3]>) {
    let mesh = sample_data::skin(name).expect("sample skin");
    (mesh.positions().to_vec(), mesh.triangles().to_vec())
}
