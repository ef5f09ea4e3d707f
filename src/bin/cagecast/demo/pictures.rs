//! The demo's pictures, after the paper's figures: the template's cage with its skeleton
//! (Fig. 9), each character's cage on its skin (Fig. 11 b, f), the retargeted muscles inside
//! each skin (Fig. 11 c, g) with a key naming them and the vertices outside the skin marked,
//! the fit error of the mapped template skin as a heat map (Fig. 11 d, h) in viridis over one
//! range for every character, zooms on the cage before and after the repair (Fig. 10) and
//! the density sweep (Fig. 12). Each is rendered in parallel, encoded as PNG and written
//! atomically; the same data always gives the same bytes.

use super::subjects::{Muscles, Subject};
use crate::progress_display::Stage;
use crate::render::camera::View;
use crate::render::colormap::ColourRange;
use crate::render::compose::side_by_side;
use crate::render::legend::{legend, legend_width, Entry, Sample};
use crate::render::mesh_draw::Field;
use crate::render::raster::{Image, Rgb};
use crate::render::scenes::{
    render_cage_on_skin, render_embedded_in_silhouette, render_heatmap, render_region, POINT_MARK,
};
use crate::render::{MeshRef, RenderError};
use cagecast::cage::Cage;
use cagecast::io::write_atomically;
use cagecast::retarget::fit::inside_flags;
use glam::DVec3;
use rayon::prelude::*;
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Panel sizes (width, height) in pixels: a standing character from the front and the side,
/// and the same with room for a colour bar.
const FRONT: (u32, u32) = (560, 820);
const SIDE: (u32, u32) = (300, 820);
const HEAT_FRONT: (u32, u32) = (760, 820);
const HEAT_SIDE: (u32, u32) = (520, 820);
pub const PLOT: (u32, u32) = (900, 560);
/// A zoomed region, before or after the repair.
const REGION: (u32, u32) = (520, 520);
/// The sample characters' length unit.
pub const UNIT: &str = "dm";

/// A picture written to the pictures folder.
#[derive(Debug, Clone, PartialEq)]
pub struct Picture {
    /// File name inside the pictures folder.
    pub file: String,
    /// The part of the page it belongs to (a character's name, "density").
    pub section: String,
    pub title: String,
    pub width: u32,
    pub height: u32,
}

type Render<'a> = Box<dyn Fn() -> Result<Image, String> + Send + Sync + 'a>;
/// A picture's PNG bytes, width and height.
type Encoded = (Vec<u8>, u32, u32);

/// A picture to render: its file name, where it goes on the page, its title and how to draw it.
pub struct Job<'a> {
    pub file: String,
    pub section: String,
    pub title: String,
    render: Render<'a>,
}

impl<'a> Job<'a> {
    pub fn new(
        file: String,
        section: &str,
        title: String,
        render: impl Fn() -> Result<Image, String> + Send + Sync + 'a,
    ) -> Job<'a> {
        Job {
            file,
            section: section.to_string(),
            title,
            render: Box::new(render),
        }
    }
}

/// Renders every job (in parallel, results kept in job order) and writes each PNG to
/// `folder`, reporting the count done to `stage`.
pub fn render_all(jobs: &[Job], folder: &Path, stage: &Stage) -> Result<Vec<Picture>, String> {
    std::fs::create_dir_all(folder).map_err(|e| format!("{}: {e}", folder.display()))?;
    let done = AtomicUsize::new(0);
    stage.count("render", 0, jobs.len());
    let rendered: Vec<Result<Encoded, String>> = jobs
        .par_iter()
        .map(|job| {
            let image = (job.render)().map_err(|e| format!("{}: {e}", job.file))?;
            let bytes = image
                .to_png_bytes()
                .map_err(|e| format!("{}: {e}", job.file))?;
            stage.count(
                "render",
                done.fetch_add(1, Ordering::Relaxed) + 1,
                jobs.len(),
            );
            Ok((bytes, image.width(), image.height()))
        })
        .collect();
    let mut pictures = Vec::with_capacity(jobs.len());
    for (job, outcome) in jobs.iter().zip(rendered) {
        let (bytes, width, height) = outcome?;
        let path = folder.join(&job.file);
        write_atomically(&path, &bytes).map_err(|e| format!("{}: {e}", path.display()))?;
        pictures.push(Picture {
            file: job.file.clone(),
            section: job.section.clone(),
            title: job.title.clone(),
            width,
            height,
        });
    }
    Ok(pictures)
}

/// The front and side views side by side, captioned.
fn front_and_side(
    caption: &str,
    (front, side): ((u32, u32), (u32, u32)),
    render: impl Fn(View, (u32, u32)) -> Result<Image, RenderError>,
) -> Result<Image, String> {
    let front_image = render(View::Front, front).map_err(|e| e.to_string())?;
    let side_image = render(View::Side, side).map_err(|e| e.to_string())?;
    Ok(side_by_side(&[
        (&front_image, &format!("{caption}, front")),
        (&side_image, "side"),
    ]))
}

fn skin_ref(subject: &Subject) -> Result<MeshRef<'_>, RenderError> {
    MeshRef::new("skin", subject.skin.positions(), subject.skin.triangles())
}

/// A cage over its character's skin with the cage skeleton's bones and joints (Fig. 9 c).
pub fn cage_on_skin(subject: &Subject, cage: &Cage) -> Result<Image, String> {
    let (bones, joints) = subject.cage_skeleton_lines()?;
    let caption = format!("{}: {} cage vertices", subject.name, cage.positions.len());
    front_and_side(&caption, (FRONT, SIDE), |view, size| {
        let cage = MeshRef::new("cage", &cage.positions, &cage.triangles)?;
        render_cage_on_skin(skin_ref(subject)?, cage, &bones, &joints, view, size)
    })
}

/// The points of `positions` outside `subject`'s skin, found as the tables' inside shares are.
pub fn outside_skin(subject: &Subject, positions: &[DVec3]) -> Vec<DVec3> {
    inside_flags(positions, &subject.skin)
        .iter()
        .zip(positions)
        .filter(|(inside, _)| !**inside)
        .map(|(_, &p)| p)
        .collect()
}

/// Muscles (at `positions`, the muscle pack's vertex order) inside `subject`'s translucent
/// skin, one colour per muscle (left and right of a pair alike), the `outside` vertices (see
/// [`outside_skin`]) marked, and beside the views a key naming each muscle and counting the
/// marked vertices.
pub fn muscles_in_skin(
    subject: &Subject,
    muscles: &Muscles,
    (positions, outside): (&[DVec3], &[DVec3]),
    caption: &str,
) -> Result<Image, String> {
    let colours = muscle_colours(muscles.objects.iter().map(|(name, _)| name.as_str()));
    let draw = |view, size| {
        let parts = muscles
            .objects
            .iter()
            .zip(&colours)
            .map(|((name, triangles), &colour)| {
                Ok((MeshRef::new(name, positions, triangles)?, colour))
            })
            .collect::<Result<Vec<_>, RenderError>>()?;
        render_embedded_in_silhouette(skin_ref(subject)?, &parts, outside, view, size)
    };
    let front = draw(View::Front, FRONT).map_err(|e| e.to_string())?;
    let side = draw(View::Side, SIDE).map_err(|e| e.to_string())?;
    let mut key = muscle_key(muscles, &colours);
    let outside_entry = |count| Entry {
        sample: Sample::Disc(POINT_MARK),
        label: outside_label(count, positions.len()),
    };
    // As wide as the widest count could make it, so every muscle picture has one size.
    let widest = legend_width("muscles", &[outside_entry(positions.len())], FRONT.1);
    key.push(outside_entry(outside.len()));
    let key = legend("muscles", &key, widest, FRONT.1);
    Ok(side_by_side(&[
        (&front, &format!("{caption}, front")),
        (&side, "side"),
        (&key, "key"),
    ]))
}

/// The key's entry for the vertices outside the skin, also in the picture's title: how
/// many, and their share.
pub fn outside_label(outside: usize, total: usize) -> String {
    let share = 100.0 * outside as f64 / total.max(1) as f64;
    format!("outside the skin: {outside} v ({share:.2}%)")
}

/// One key entry per muscle group, in the pack's order: its colour and its name without the
/// side ("deltoid l+r" for a pair, "trapezius" for a single muscle), underscores as spaces.
pub fn muscle_key(muscles: &Muscles, colours: &[Rgb]) -> Vec<Entry> {
    let mut entries: Vec<(String, Rgb, bool)> = Vec::new();
    for ((name, _), &colour) in muscles.objects.iter().zip(colours) {
        let (group, sided) = match name.strip_suffix("_l").or_else(|| name.strip_suffix("_r")) {
            Some(group) => (group, true),
            None => (name.as_str(), false),
        };
        let group = group.replace('_', " ");
        match entries.iter_mut().find(|e| e.0 == group) {
            Some(entry) => entry.2 |= sided,
            None => entries.push((group, colour, sided)),
        }
    }
    entries
        .into_iter()
        .map(|(group, colour, sided)| Entry {
            sample: Sample::Square(colour),
            label: if sided { format!("{group} l+r") } else { group },
        })
        .collect()
}

/// The mapped template skin (`mapped` positions, `triangles` of the template) coloured by
/// each vertex's distance to the target skin through viridis over `range` (0 to
/// `range.max`), the vertices outside the `measured` region (the template skin's vertices
/// the fit figures cover) faded, with a colour bar in the skin's unit and in % of the
/// target's diagonal (Fig. 11 d).
pub fn fit_heatmap(
    caption: &str,
    (mapped, triangles): (&[DVec3], &[[u32; 3]]),
    distances: &[f64],
    measured: &[bool],
    range: ColourRange,
) -> Result<Image, String> {
    let field = Field {
        values: distances,
        measured: Some(measured),
    };
    front_and_side(caption, (HEAT_FRONT, HEAT_SIDE), |view, size| {
        let mesh = MeshRef::new("mapped skin", mapped, triangles)?;
        render_heatmap(mesh, field, range, view, size)
    })
}

/// A cage, its faces to show red (intersecting) and amber (folded), and its caption.
pub type MarkedCage<'a> = (&'a Cage, (&'a [usize], &'a [usize]), &'a str);

/// A zoom on a region of the body (paper Fig. 10): the cage before the repair and after,
/// side by side, from the front, each with its intersecting faces in red and its folded ones
/// in amber.
pub fn repair_region(
    subject: &Subject,
    region: (DVec3, DVec3),
    before: MarkedCage,
    after: MarkedCage,
) -> Result<Image, String> {
    let draw = |(cage, faces, _): MarkedCage| -> Result<Image, RenderError> {
        let cage = MeshRef::new("cage", &cage.positions, &cage.triangles)?;
        render_region(skin_ref(subject)?, cage, faces, region, View::Front, REGION)
    };
    let (left, right) = (
        draw(before).map_err(|e| e.to_string())?,
        draw(after).map_err(|e| e.to_string())?,
    );
    Ok(side_by_side(&[(&left, before.2), (&right, after.2)]))
}

/// A colour per muscle group (the name without its `_l` / `_r` side, so the two of a pair
/// match): the groups' hues spread evenly round the colour wheel, consecutive groups (in the
/// pack's order, roughly neighbours on the body) about 0.4 of a turn apart, and alternate
/// groups darker.
pub fn muscle_colours<'n>(names: impl Iterator<Item = &'n str>) -> Vec<Rgb> {
    let mut groups: Vec<&str> = Vec::new();
    let group_of: Vec<usize> = names
        .map(|name| {
            let group = name
                .strip_suffix("_l")
                .or_else(|| name.strip_suffix("_r"))
                .unwrap_or(name);
            groups.iter().position(|g| *g == group).unwrap_or_else(|| {
                groups.push(group);
                groups.len() - 1
            })
        })
        .collect();
    let count = groups.len().max(1);
    let step = hue_step(count);
    group_of
        .iter()
        .map(|&g| {
            hue_colour(
                ((g * step) % count) as f64 / count as f64,
                if g % 2 == 0 { 0.92 } else { 0.72 },
            )
        })
        .collect()
}

/// The smallest step of at least 0.4 `count` that is coprime with `count`, so that stepping
/// by it visits every one of `count` evenly spaced hues once.
fn hue_step(count: usize) -> usize {
    let gcd = |mut a: usize, mut b: usize| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    let first = (2 * count).div_ceil(5).max(1);
    (first..).find(|&k| gcd(k, count) == 1).unwrap_or(1)
}

/// A saturated colour of `hue` in [0, 1) (HSV with saturation 0.7 and the given `value`).
fn hue_colour(hue: f64, value: f64) -> Rgb {
    let (s, v) = (0.7, value);
    let h = hue * 6.0;
    let f = h - h.floor();
    let (p, q, t) = (v * (1.0 - s), v * (1.0 - s * f), v * (1.0 - s * (1.0 - f)));
    let (r, g, b) = match h.floor() as u32 % 6 {
        0 => (v, t, p),
        1 => (q, v, p),
        2 => (p, v, t),
        3 => (p, q, v),
        4 => (t, p, v),
        _ => (v, p, q),
    };
    [r, g, b].map(|c| (255.0 * c).round() as u8)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::colormap::value_of_colour;
    use cagecast::mesh::Mesh;
    use cagecast::metrics::distances_to_surface;
    use cagecast::progress::Progress;

    /// The closed box [-1, 1]^3, 12 triangles facing out.
    fn unit_box() -> Mesh {
        let positions: Vec<DVec3> = (0..8)
            .map(|i| {
                DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64) * 2.0 - 1.0
            })
            .collect();
        let quads = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let triangles: Vec<[u32; 3]> = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        Mesh::from_triangles(&positions, &triangles).unwrap()
    }

    /// A 9 x 9 grid over x, y in [-0.9, 0.9] in front of the box, leaning away from its front
    /// face (z = 1) so its distance to the box grows linearly with x: 0.05 at the left edge,
    /// 0.5 at the right.
    fn leaning_grid() -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let n = 9u32;
        let at = |k: u32| -0.9 + 1.8 * f64::from(k) / f64::from(n - 1);
        let positions = (0..n * n)
            .map(|i| (at(i % n), at(i / n)))
            .map(|(x, y)| DVec3::new(x, y, 1.05 + 0.25 * (x + 0.9)))
            .collect();
        let triangles = (0..n - 1)
            .flat_map(|row| (0..n - 1).map(move |col| row * n + col))
            .flat_map(|i| [[i, i + 1, i + n + 1], [i, i + n + 1, i + n]])
            .collect();
        (positions, triangles)
    }

    fn range(max: f64) -> ColourRange<'static> {
        ColourRange {
            max,
            unit_label: UNIT,
            diagonal: 10.0,
        }
    }

    #[test]
    fn heatmap_colours_follow_the_measured_distances() {
        let (grid, triangles) = leaning_grid();
        let distances = distances_to_surface(&grid, unit_box().bvh(), &Progress::none()).unwrap();
        for (p, d) in grid.iter().zip(&distances) {
            assert!((d - (p.z - 1.0)).abs() < 1e-12, "{p}: {d}");
        }
        let max = distances.iter().copied().fold(0.0, f64::max);
        let measured = vec![true; grid.len()];
        let image = fit_heatmap(
            "grid",
            (&grid, &triangles),
            &distances,
            &measured,
            range(max),
        )
        .unwrap();
        // The front panel's middle row: the first run of map pixels is the grid, whose
        // distance runs linearly from 0.05 to 0.5 across it.
        let row = image.height() / 2;
        let read: Vec<Option<f64>> = (0..image.width())
            .map(|x| image.pixel(x, row).and_then(value_of_colour))
            .collect();
        let start = read.iter().position(Option::is_some).unwrap();
        let length = read[start..].iter().take_while(|v| v.is_some()).count();
        assert!(length > 300, "the grid spans {length} pixels");
        let (lo, hi) = (0.05, 0.5);
        for (x, value) in read
            .iter()
            .enumerate()
            .take(start + length - 4)
            .skip(start + 4)
        {
            let expected = lo + (hi - lo) * ((x - start) as f64 + 0.5) / length as f64;
            let shown = value.unwrap() * max;
            assert!(
                (shown - expected).abs() < 0.02 * max,
                "pixel {x}: shows {shown}, the distance there is {expected}"
            );
        }
    }

    #[test]
    fn pictures_render_to_the_same_bytes_twice() {
        let (grid, triangles) = leaning_grid();
        let distances: Vec<f64> = grid.iter().map(|p| p.x + 1.0).collect();
        let measured: Vec<bool> = grid.iter().map(|p| p.y < 0.5).collect();
        let render = || {
            fit_heatmap(
                "grid",
                (&grid, &triangles),
                &distances,
                &measured,
                range(2.0),
            )
            .unwrap()
            .to_png_bytes()
            .unwrap()
        };
        assert_eq!(render(), render());
    }

    #[test]
    fn mirrored_muscles_share_a_colour_and_every_group_has_its_own() {
        let names = [
            "deltoid_l",
            "biceps_l",
            "deltoid_r",
            "trapezius",
            "biceps_r",
        ];
        let colours = muscle_colours(names.into_iter());
        assert_eq!(colours[0], colours[2]);
        assert_eq!(colours[1], colours[4]);
        let muscles = Muscles::load().unwrap();
        let colours = muscle_colours(muscles.objects.iter().map(|(n, _)| n.as_str()));
        let mut distinct = colours.clone();
        distinct.sort_unstable();
        distinct.dedup();
        assert_eq!(
            distinct.len(),
            17,
            "one colour per muscle group of the pack"
        );
    }

    #[test]
    fn the_key_names_every_muscle_of_the_pack_once_with_its_colour() {
        let muscles = Muscles::load().unwrap();
        let colours = muscle_colours(muscles.objects.iter().map(|(n, _)| n.as_str()));
        let key = muscle_key(&muscles, &colours);
        assert_eq!(key.len(), 17, "one entry per group");
        for ((name, _), colour) in muscles.objects.iter().zip(&colours) {
            let group = name
                .strip_suffix("_l")
                .or_else(|| name.strip_suffix("_r"))
                .unwrap_or(name)
                .replace('_', " ");
            let entry = key
                .iter()
                .find(|e| e.label == group || e.label == format!("{group} l+r"))
                .unwrap_or_else(|| panic!("{name} is not in the key"));
            assert_eq!(entry.sample, Sample::Square(*colour), "{name}");
        }
        assert!(key.iter().any(|e| e.label == "deltoid l+r"));
        assert!(key.iter().any(|e| e.label == "rectus abdominis"));
        assert_eq!(outside_label(3, 400), "outside the skin: 3 v (0.75%)");
    }

    #[test]
    fn hue_steps_visit_every_hue_once() {
        for count in 1..40 {
            let step = hue_step(count);
            let mut seen: Vec<usize> = (0..count).map(|g| (g * step) % count).collect();
            seen.sort_unstable();
            assert_eq!(
                seen,
                (0..count).collect::<Vec<_>>(),
                "{count} groups, step {step}"
            );
        }
        assert_eq!(hue_step(17), 7);
    }

    #[test]
    fn hues_run_round_the_colour_wheel() {
        assert_eq!(hue_colour(0.0, 0.9), [230, 69, 69]);
        assert_eq!(hue_colour(1.0 / 3.0, 0.9), [69, 230, 69]);
        assert_eq!(hue_colour(2.0 / 3.0, 0.9), [69, 69, 230]);
    }
}
