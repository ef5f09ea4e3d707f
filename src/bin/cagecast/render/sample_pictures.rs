//! Renders the sample characters into PNGs to look at (not a check: an ignored test).
//!
//! `cargo test --release --bin cagecast sample_pictures -- --ignored` writes them to
//! `$RENDER_CHECK_DIR` (default `/tmp/render-check`). No cage exists yet, so a coarse
//! stand-in (every 40th skin face) shows the wireframe overlay.

use std::path::{Path, PathBuf};

use glam::DVec3;

use cagecast::io::obj::read_obj;
use cagecast::io::skeleton_json::read_skeleton_json;

use super::camera::{bounding_box, View};
use super::colormap::{categorical, ColourRange};
use super::compose::side_by_side;
use super::mesh_draw::Field;
use super::plot::line_plot;
use super::raster::{Image, Rgb};
use super::scenes::{
    render_cage_on_skin, render_embedded_in_silhouette, render_heatmap, render_region,
};
use super::{MeshRef, RenderError};

fn data(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("data/makehuman")
        .join(name)
}

/// A closed 8-sided prism of `radius` around the segment `a`-`b`, appended to a mesh.
fn add_tube(
    positions: &mut Vec<DVec3>,
    triangles: &mut Vec<[u32; 3]>,
    a: DVec3,
    b: DVec3,
    radius: f64,
) {
    const SIDES: u32 = 8;
    let axis = (b - a).normalize();
    let u = axis.any_orthonormal_vector();
    let v = axis.cross(u);
    let base = positions.len() as u32;
    for end in [a, b] {
        for k in 0..SIDES {
            let angle = std::f64::consts::TAU * f64::from(k) / f64::from(SIDES);
            positions.push(end + radius * (angle.cos() * u + angle.sin() * v));
        }
    }
    for k in 0..SIDES {
        let (i, j) = (base + k, base + (k + 1) % SIDES);
        triangles.extend([[i, j, j + SIDES], [i, j + SIDES, i + SIDES]]);
    }
    for k in 1..SIDES - 1 {
        triangles.push([base, base + k + 1, base + k]);
        triangles.push([base + SIDES, base + SIDES + k, base + SIDES + k + 1]);
    }
}

fn write(dir: &Path, name: &str, image: &Image) {
    let bytes = image.to_png_bytes().unwrap();
    cagecast::io::write_atomically(&dir.join(name), &bytes).unwrap();
}

/// Writes `scene` from the front (`widths.0` pixels wide, captioned `caption`) beside the
/// same from the side (`widths.1` wide), both 820 pixels high, as `name`.
fn write_front_and_side(
    dir: &Path,
    name: &str,
    caption: &str,
    widths: (u32, u32),
    scene: impl Fn(View, (u32, u32)) -> Result<Image, RenderError>,
) {
    let front = scene(View::Front, (widths.0, 820)).unwrap();
    let side = scene(View::Side, (widths.1, 820)).unwrap();
    write(
        dir,
        name,
        &side_by_side(&[(&front, caption), (&side, "side")]),
    );
}

/// Muscles on both sides share a colour: the name without its `_l` / `_r` suffix picks it.
fn muscle_colour(name: &str, groups: &mut Vec<String>) -> Rgb {
    let group = name
        .trim_end_matches("_l")
        .trim_end_matches("_r")
        .to_string();
    let index = groups.iter().position(|g| *g == group).unwrap_or_else(|| {
        groups.push(group);
        groups.len() - 1
    });
    categorical(index)
}

#[test]
#[ignore = "writes sample pictures to look at; run with --ignored"]
fn sample_pictures() {
    let dir = PathBuf::from(
        std::env::var("RENDER_CHECK_DIR").unwrap_or_else(|_| "/tmp/render-check".into()),
    );
    std::fs::create_dir_all(&dir).unwrap();

    let template = read_obj(&data("template.obj")).unwrap();
    let skin_triangles = template.fan_triangles(0..template.face_counts.len());
    let skin = MeshRef::new("skin", &template.positions, &skin_triangles).unwrap();

    let muscles = read_obj(&data("template_muscles.obj")).unwrap();
    let mut groups = Vec::new();
    let muscle_parts: Vec<(Vec<[u32; 3]>, Rgb)> = muscles
        .objects
        .iter()
        .map(|o| {
            (
                muscles.fan_triangles(o.first_face..o.first_face + o.face_count),
                muscle_colour(&o.name, &mut groups),
            )
        })
        .collect();
    let embedded: Vec<(MeshRef, Rgb)> = muscle_parts
        .iter()
        .map(|(t, c)| (MeshRef::new("muscle", &muscles.positions, t).unwrap(), *c))
        .collect();
    write_front_and_side(
        &dir,
        "muscles_front_side.png",
        "template muscles, front",
        (560, 300),
        |view, size| render_embedded_in_silhouette(skin, &embedded, &[], view, size),
    );

    let skeleton = read_skeleton_json(&data("template.skeleton.json")).unwrap();
    let bones: Vec<[DVec3; 2]> = skeleton
        .parents
        .iter()
        .enumerate()
        .filter_map(|(j, &p)| {
            usize::try_from(p)
                .ok()
                .map(|p| [skeleton.positions[p], skeleton.positions[j]])
        })
        .collect();
    let coarse: Vec<[u32; 3]> = skin_triangles.iter().step_by(80).copied().collect(); // every 40th quad
    let stand_in_cage = MeshRef::new("cage", &template.positions, &coarse).unwrap();
    write_front_and_side(
        &dir,
        "cage_on_skin_sparse.png",
        "skin, every 40th face as cage, skeleton",
        (560, 300),
        |view, size| {
            render_cage_on_skin(skin, stand_in_cage, &bones, &skeleton.positions, view, size)
        },
    );

    // A closed stand-in cage: prisms around the limb and spine bones.
    let (mut tube_positions, mut tube_triangles) = (Vec::new(), Vec::new());
    let tube_radius = |child: &str| match child {
        "spine_02" | "spine_03" | "neck_01" => Some(1.1),
        "head" => Some(0.5),
        "calf_l" | "calf_r" | "foot_l" | "foot_r" => Some(0.6),
        "lowerarm_l" | "lowerarm_r" | "hand_l" | "hand_r" => Some(0.4),
        _ => None,
    };
    for (j, name) in skeleton.names.iter().enumerate() {
        if let (Some(radius), Ok(parent)) =
            (tube_radius(name), usize::try_from(skeleton.parents[j]))
        {
            add_tube(
                &mut tube_positions,
                &mut tube_triangles,
                skeleton.positions[parent],
                skeleton.positions[j],
                radius,
            );
        }
    }
    let tubes = MeshRef::new("cage", &tube_positions, &tube_triangles).unwrap();
    write_front_and_side(
        &dir,
        "cage_on_skin_tubes.png",
        "skin, tube stand-in cage, skeleton",
        (560, 300),
        |view, size| render_cage_on_skin(skin, tubes, &bones, &skeleton.positions, view, size),
    );

    let fat = read_obj(&data("fat.obj")).unwrap();
    let distances: Vec<f64> = template
        .positions
        .iter()
        .zip(&fat.positions)
        .map(|(a, b)| a.distance(*b))
        .collect();
    let max = distances.iter().copied().fold(0.0, f64::max);
    let (lo, hi) = bounding_box([&template.positions[..]]).unwrap();
    write_front_and_side(
        &dir,
        "heatmap_template_to_fat.png",
        "template vs fat, per-vertex distance",
        (760, 500),
        |view, size| {
            let field = Field {
                values: &distances,
                measured: None,
            };
            let range = ColourRange {
                max,
                unit_label: "dm",
                diagonal: (hi - lo).length(),
            };
            render_heatmap(skin, field, range, view, size)
        },
    );

    let shoulder = (DVec3::new(0.6, 3.6, -1.2), DVec3::new(3.6, 6.8, 2.0));
    let faces_in_shoulder: Vec<usize> = (0..tube_triangles.len())
        .filter(|&t| {
            tubes
                .corners(t)
                .iter()
                .all(|p| p.cmpge(shoulder.0).all() && p.cmple(shoulder.1).all())
        })
        .step_by(5)
        .collect();
    let before = render_region(
        skin,
        tubes,
        (&faces_in_shoulder, &[]),
        shoulder,
        View::Front,
        (420, 420),
    )
    .unwrap();
    let after = render_region(skin, tubes, (&[], &[]), shoulder, View::Front, (420, 420)).unwrap();
    write(
        &dir,
        "region_shoulder.png",
        &side_by_side(&[(&before, "before repair"), (&after, "after")]),
    );

    let densities = [4.0, 6.0, 8.0, 10.0, 12.0, 14.0, 16.0];
    let series: Vec<(String, Vec<(f64, f64)>)> = [
        ("d_c (cross-section)", 1.6),
        ("d_b (bone)", 1.2),
        ("d_r (rings)", 0.9),
    ]
    .iter()
    .map(|&(label, scale)| {
        (
            label.to_string(),
            densities.iter().map(|&d| (d, 0.35 + scale / d)).collect(),
        )
    })
    .collect();
    let plot = line_plot(
        &series,
        "density parameter",
        "mean error (% of diagonal)",
        "Fit error vs cage density",
        760,
        480,
    );
    write(&dir, "plot_density.png", &plot);
}
