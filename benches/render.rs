//! Times the CLI's pictures on the sample character: `cargo bench --bench render`.
//!
//! The renderer lives in the CLI binary, so it is compiled in here from its source. Bench
//! targets build with `cfg(test)` but without the test harness, so the renderer's test
//! modules compile with their tests stripped: hence `unused_imports` besides `dead_code`.

#[allow(dead_code, unused_imports)]
#[path = "../src/bin/cagecast/render/mod.rs"]
mod render;

use std::path::Path;
use std::time::Instant;

use cagecast::io::obj::read_obj;
use glam::DVec3;
use render::camera::View;
use render::colormap::ColourRange;
use render::mesh_draw::Field;
use render::MeshRef;

/// Median wall time of `runs` calls, in milliseconds.
fn median_ms(runs: usize, mut f: impl FnMut()) -> f64 {
    let mut times: Vec<f64> = (0..runs)
        .map(|_| {
            let start = Instant::now();
            f();
            start.elapsed().as_secs_f64() * 1e3
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[runs / 2]
}

fn main() {
    let data = Path::new(env!("CARGO_MANIFEST_DIR")).join("data/makehuman");
    let skin_obj = read_obj(&data.join("template.obj")).expect("template.obj");
    let muscles_obj = read_obj(&data.join("template_muscles.obj")).expect("template_muscles.obj");
    let fat_obj = read_obj(&data.join("fat.obj")).expect("fat.obj");
    let (skin_t, muscle_t) = (
        skin_obj.fan_triangles(0..skin_obj.face_counts.len()),
        muscles_obj.fan_triangles(0..muscles_obj.face_counts.len()),
    );
    let skin = MeshRef::new("skin", &skin_obj.positions, &skin_t).expect("skin");
    let muscles = MeshRef::new("muscles", &muscles_obj.positions, &muscle_t).expect("muscles");
    let coarse: Vec<[u32; 3]> = skin_t.iter().step_by(80).copied().collect();
    let cage = MeshRef::new("cage", &skin_obj.positions, &coarse).expect("cage");
    let values: Vec<f64> = skin_obj
        .positions
        .iter()
        .zip(&fat_obj.positions)
        .map(|(a, b)| a.distance(*b))
        .collect();
    let max = values.iter().copied().fold(0.0, f64::max);
    let bones = [[DVec3::new(0.0, 1.0, 0.0), DVec3::new(0.0, 6.0, 0.0)]];
    let joints = [DVec3::new(0.0, 1.0, 0.0), DVec3::new(0.0, 6.0, 0.0)];
    let size = (560, 820);
    println!(
        "render bench: skin {} triangles, muscles {} triangles, picture {} x {} (drawn at 2x)",
        skin_t.len(),
        muscle_t.len(),
        size.0,
        size.1
    );
    let runs = 5;
    let embedded = [(muscles, [200, 60, 50])];
    let t = median_ms(runs, || {
        drop(render::scenes::render_embedded_in_silhouette(
            skin,
            &embedded,
            &[],
            View::Front,
            size,
        ))
    });
    println!("  muscles in silhouette (front): {t:8.1} ms");
    let t = median_ms(runs, || {
        drop(render::scenes::render_cage_on_skin(
            skin,
            cage,
            &bones,
            &joints,
            View::Front,
            size,
        ))
    });
    println!("  cage on skin (front):          {t:8.1} ms");
    let field = Field {
        values: &values,
        measured: None,
    };
    let range = ColourRange {
        max,
        unit_label: "dm",
        diagonal: 21.22,
    };
    let t = median_ms(runs, || {
        drop(render::scenes::render_heatmap(
            skin,
            field,
            range,
            View::Front,
            size,
        ))
    });
    println!("  heat map (front):              {t:8.1} ms");
    let picture =
        render::scenes::render_heatmap(skin, field, range, View::Front, size).expect("heat map");
    let t = median_ms(runs, || drop(picture.to_png_bytes()));
    let bytes = picture.to_png_bytes().expect("png").len();
    println!("  PNG encoding of the heat map:  {t:8.1} ms ({bytes} bytes)");
}
