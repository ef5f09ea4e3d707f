//! The pictures the demo shows, after the paper's figures: a cage over its skin with the
//! skeleton (Fig. 9), muscles inside a translucent skin (Fig. 11 b, c), a fit-error heat map
//! with its colour bar (Fig. 11 d), and a zoom on a region with some cage faces highlighted
//! (Fig. 10, before and after repair).
//!
//! Each scene is drawn at twice its size and shrunk (2 x 2 supersampling, for smooth
//! silhouettes), then labels are drawn at the final size. Translucent surfaces are separate
//! layers mixed far to near per pixel (see [`Image::blend_layers`]).

use glam::DVec3;

use super::camera::{bounding_box, Camera, View};
use super::colormap::{viridis, ColourBar, ColourRange};
use super::font::{draw_text, scale_for_height, text_height};
use super::mesh_draw::{
    check_values, draw_shaded, draw_values, draw_wireframe, unique_edges, Colouring, Field,
    Shading, FADE, FADED_TOWARD,
};
use super::raster::{mix, DepthTest, Image, Rgb};
use super::{check_size, MeshRef, RenderError};

/// Supersampling factor per axis.
const SUPERSAMPLE: u32 = 2;
/// Light, slightly warm paper colour behind every picture.
pub const BACKGROUND: Rgb = [248, 248, 246];
const SKIN: Rgb = [226, 206, 190];
const SKIN_OUTLINE: Rgb = [110, 100, 95];
const CAGE_FACE: Rgb = [140, 175, 225];
const CAGE_WIRE: Rgb = [20, 50, 120];
const BONE: Rgb = [235, 120, 20];
const JOINT: Rgb = [255, 225, 70];
const JOINT_RIM: Rgb = [90, 50, 10];
const HIGHLIGHT: Rgb = [225, 25, 25];
/// Faces marked less strongly than highlighted ones (e.g. folds seen only on the sphere).
const MARK: Rgb = [245, 170, 40];
const HEAT_OUTLINE: Rgb = [30, 30, 30];
const LABEL: Rgb = [40, 40, 40];
/// Marked points (e.g. muscle vertices outside the skin): a red disc with a dark rim.
pub const POINT_MARK: Rgb = [235, 20, 60];
const POINT_MARK_RIM: Rgb = [60, 0, 10];

/// Opacity of the skin over what lies inside it.
const SKIN_OVER_CAGE: f32 = 0.55;
const SKIN_OVER_MUSCLES: f32 = 0.3;
const CAGE_FACE_ALPHA: f32 = 0.3;
/// A fold of a surface (a part in front of another) shows an outline where the depth jumps
/// by more than this share of the scene's bounding box diagonal.
const FOLD_DEPTH_JUMP: f64 = 0.03;
/// Wireframe lines are drawn over their surface unless behind it by more than this share
/// of the scene's diagonal.
const WIRE_DEPTH_BIAS: f64 = 0.01;

/// A supersampled canvas and the camera that frames the scene on it.
struct Frame {
    camera: Camera,
    width: u32,
    height: u32,
    diagonal: f64,
}

impl Frame {
    /// Frames the box `[lo, hi]` in a `width` x `height` final picture with a margin.
    fn fit(view: View, (lo, hi): (DVec3, DVec3), width: u32, height: u32) -> Frame {
        let margin = (0.04 * f64::from(width.min(height))).max(6.0);
        let (w, h) = (width * SUPERSAMPLE, height * SUPERSAMPLE);
        let s = f64::from(SUPERSAMPLE);
        Frame {
            camera: Camera::fit(view, lo, hi, w, h, margin * s),
            width: w,
            height: h,
            diagonal: (hi - lo).length(),
        }
    }

    fn canvas(&self) -> Image {
        Image::new(self.width, self.height, BACKGROUND)
    }

    /// Final-picture pixels in canvas pixels.
    fn px(&self, pixels: f64) -> f64 {
        pixels * f64::from(SUPERSAMPLE)
    }

    fn project(&self, p: DVec3) -> DVec3 {
        self.camera.project(p)
    }

    fn fold_jump(&self) -> f32 {
        (FOLD_DEPTH_JUMP * self.diagonal) as f32
    }

    fn wire_test(&self) -> DepthTest {
        DepthTest::NotBehindSurface {
            bias: (WIRE_DEPTH_BIAS * self.diagonal) as f32,
        }
    }

    /// An opaque, Gouraud-shaded rendering of one surface, to be blended as a layer.
    fn surface_layer(
        &self,
        mesh: MeshRef,
        colouring: Colouring,
        shading: Shading,
    ) -> Result<Image, RenderError> {
        let mut layer = self.canvas();
        draw_shaded(&mut layer, &self.camera, mesh, colouring, shading)?;
        Ok(layer)
    }

    /// Draws the outline (silhouette and folds) of a surface layer onto `image`, half a
    /// final pixel wide.
    fn outline(&self, image: &mut Image, layer: &Image, colour: Rgb) {
        image.paint_mask(&layer.outline_mask(self.fold_jump(), 1), colour, 0.85);
    }
}

fn check_points(
    what: &'static str,
    points: impl IntoIterator<Item = DVec3>,
) -> Result<(), RenderError> {
    match points.into_iter().position(|p| !p.is_finite()) {
        Some(index) => Err(RenderError::NonFinitePoint { what, index }),
        None => Ok(()),
    }
}

fn scene_box<'a>(
    sets: impl IntoIterator<Item = &'a [DVec3]>,
) -> Result<(DVec3, DVec3), RenderError> {
    bounding_box(sets).ok_or(RenderError::NothingToDraw)
}

/// The cage over its skin with the skeleton, as in the paper's Figure 9(c): the skin as a
/// translucent shaded surface with its outline, the cage as faint translucent facets with
/// its visible edges in dark blue, the bones (`skeleton_lines`, pairs of joint positions) as
/// orange lines and the `joints` as yellow discs on top of everything. The view frames all
/// of it; `size` is `(width, height)` in pixels.
pub fn render_cage_on_skin(
    skin: MeshRef,
    cage: MeshRef,
    skeleton_lines: &[[DVec3; 2]],
    joints: &[DVec3],
    view: View,
    size: (u32, u32),
) -> Result<Image, RenderError> {
    check_size(size.0, size.1)?;
    check_points("bone end", skeleton_lines.iter().flatten().copied())?;
    check_points("joint", joints.iter().copied())?;
    let bone_ends: Vec<DVec3> = skeleton_lines.iter().flatten().copied().collect();
    let frame = Frame::fit(
        view,
        scene_box([skin.positions(), cage.positions(), joints, &bone_ends])?,
        size.0,
        size.1,
    );
    let mut image = frame.canvas();
    let skin_layer = frame.surface_layer(skin, Colouring::Uniform(SKIN), Shading::Gouraud)?;
    let cage_layer = frame.surface_layer(cage, Colouring::Uniform(CAGE_FACE), Shading::Flat)?;
    image.blend_layers(&[
        (&skin_layer, SKIN_OVER_CAGE),
        (&cage_layer, CAGE_FACE_ALPHA),
    ]);
    frame.outline(&mut image, &skin_layer, SKIN_OUTLINE);
    image.merge_depth(&cage_layer);
    draw_wireframe(
        &mut image,
        &frame.camera,
        cage,
        frame.px(1.1),
        CAGE_WIRE,
        frame.wire_test(),
    );
    draw_skeleton(&mut image, &frame, skeleton_lines, joints);
    Ok(image.downsample(SUPERSAMPLE))
}

fn draw_skeleton(
    image: &mut Image,
    frame: &Frame,
    skeleton_lines: &[[DVec3; 2]],
    joints: &[DVec3],
) {
    for [a, b] in skeleton_lines {
        image.draw_line(
            frame.project(*a),
            frame.project(*b),
            frame.px(3.0),
            BONE,
            DepthTest::Off,
        );
    }
    for &joint in joints {
        image.fill_disc(
            frame.project(joint),
            frame.px(4.0),
            JOINT,
            Some((JOINT_RIM, frame.px(1.2))),
            DepthTest::Off,
        );
    }
}

/// Embedded meshes (muscles), each shaded in its own colour, seen through a translucent skin
/// with its outline, as in the paper's Figure 11(b, c), and the `marked` points (e.g. the
/// embedded vertices that lie outside the skin) as small [`POINT_MARK`] discs on top of
/// everything. The view frames skin and meshes.
pub fn render_embedded_in_silhouette(
    skin: MeshRef,
    embedded: &[(MeshRef, Rgb)],
    marked: &[DVec3],
    view: View,
    size: (u32, u32),
) -> Result<Image, RenderError> {
    check_size(size.0, size.1)?;
    check_points("marked point", marked.iter().copied())?;
    let mut sets = vec![skin.positions()];
    sets.extend(embedded.iter().map(|(m, _)| m.positions()));
    let frame = Frame::fit(view, scene_box(sets)?, size.0, size.1);
    let mut image = frame.canvas();
    for (mesh, colour) in embedded {
        draw_shaded(
            &mut image,
            &frame.camera,
            *mesh,
            Colouring::Uniform(*colour),
            Shading::Gouraud,
        )?;
    }
    let skin_layer = frame.surface_layer(skin, Colouring::Uniform(SKIN), Shading::Gouraud)?;
    image.blend_layers(&[(&skin_layer, SKIN_OVER_MUSCLES)]);
    frame.outline(&mut image, &skin_layer, SKIN_OUTLINE);
    for &point in marked {
        image.fill_disc(
            frame.project(point),
            frame.px(2.2),
            POINT_MARK,
            Some((POINT_MARK_RIM, frame.px(0.6))),
            DepthTest::Off,
        );
    }
    Ok(image.downsample(SUPERSAMPLE))
}

/// A mesh coloured by its per-vertex `field` through viridis over the `range` (0 the dark
/// end, `range.max` and above the light end), unlit so every pixel's colour reads back as its
/// value, with dark outlines at the silhouette and folds; the parts outside the field's
/// measured region (if it has one) faded, since the range was taken from the region alone. At
/// the right a colour bar labelled in `range.unit_label` and in percent of `range.diagonal`
/// (as the paper's Table 2 reports errors), as in the paper's Figure 11(d), and under it a
/// key to the faded colour when some part is faded.
pub fn render_heatmap(
    mesh: MeshRef,
    field: Field,
    range: ColourRange,
    view: View,
    size: (u32, u32),
) -> Result<Image, RenderError> {
    check_size(size.0, size.1)?;
    check_values(mesh, field, range.max)?;
    if !(range.diagonal.is_finite() && range.diagonal > 0.0) {
        return Err(RenderError::InvalidDiagonal(range.diagonal));
    }
    let (width, height) = size;
    let text_scale = scale_for_height(height);
    let bar = ColourBar { range, text_scale };
    let bar_width = 10 * text_scale;
    let bar_area = bar.total_width(bar_width) + 12 * text_scale;
    let mesh_width = width
        .saturating_sub(bar_area)
        .max(width / 2)
        .max(super::MIN_SIDE);
    let frame = Frame::fit(view, scene_box([mesh.positions()])?, mesh_width, height);
    let mut canvas = frame.canvas();
    draw_values(&mut canvas, &frame.camera, mesh, field, range.max)?;
    canvas.paint_mask(
        &canvas.outline_mask(frame.fold_jump(), SUPERSAMPLE),
        HEAT_OUTLINE,
        0.75,
    );
    let mut image = Image::new(width, height, BACKGROUND);
    image.paste(&canvas.downsample(SUPERSAMPLE), 0, 0);
    let bar_height = height * 3 / 5;
    let (bar_left, bar_top) = (
        i64::from(mesh_width + 4 * text_scale),
        i64::from((height - bar_height) / 2),
    );
    bar.draw(&mut image, bar_left, bar_top, bar_width, bar_height);
    if field.measured.is_some_and(|m| m.contains(&false)) {
        let key_top = bar_top + i64::from(bar_height + 8 * text_scale);
        draw_faded_key(&mut image, (bar_left, key_top), bar_width, text_scale);
    }
    Ok(image)
}

/// The key to the faded colours at `(left, top)`: a swatch of the faded map beside the lines
/// of [`FADED_KEY`].
fn draw_faded_key(image: &mut Image, (left, top): (i64, i64), swatch_width: u32, scale: u32) {
    let line = i64::from(text_height(scale) + 3 * scale);
    let swatch_height = line * FADED_KEY.len() as i64 - i64::from(3 * scale);
    let w = i64::from(swatch_width);
    for row in 0..swatch_height {
        let t = 1.0 - row as f64 / (swatch_height - 1).max(1) as f64;
        let colour = mix(viridis(t), FADED_TOWARD, FADE);
        image.fill_rect(left, top + row, left + w, top + row + 1, colour);
    }
    image.stroke_rect(
        left - 1,
        top - 1,
        left + w + 1,
        top + swatch_height + 1,
        LABEL,
    );
    for (k, text) in FADED_KEY.iter().enumerate() {
        let text_left = left + w + i64::from(6 * scale);
        draw_text(image, text_left, top + k as i64 * line, text, scale, LABEL);
    }
}

/// What the faded colours mean.
pub const FADED_KEY: [&str; 3] = ["faded: outside", "the measured", "region"];

/// The range of `dot(p, axis)` over the points.
fn extent_along(points: &[DVec3], axis: DVec3) -> (f64, f64) {
    points
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.dot(axis)), hi.max(p.dot(axis)))
        })
}

/// A zoom on the box `region = (min, max)` (a shoulder, the pelvis): the picture frames the
/// box, and only the skin and cage triangles that reach into the box's depth range (along
/// the view) are drawn, so nothing in front of or behind the region hides or clutters it.
/// The cage's `highlighted_faces` (indices into its triangles, e.g. the faces a repair
/// moved, or the ones that pierce the skin) are filled translucent red, seen through the
/// faces in front of them, with their edges drawn red on top of everything; its
/// `marked_faces` that are not highlighted are filled amber, seen through less strongly and
/// without the red edges; the other faces are faint blue with dark blue visible
/// edges, over a translucent skin, as in the paper's Figure 10.
pub fn render_region(
    skin: MeshRef,
    cage: MeshRef,
    (highlighted_faces, marked_faces): (&[usize], &[usize]),
    region: (DVec3, DVec3),
    view: View,
    size: (u32, u32),
) -> Result<Image, RenderError> {
    check_size(size.0, size.1)?;
    let (lo, hi) = region;
    if !(lo.is_finite() && hi.is_finite() && lo.cmple(hi).all()) {
        return Err(RenderError::InvalidRegion { min: lo, max: hi });
    }
    let face_count = cage.triangles().len();
    let flags = |faces: &[usize]| -> Result<Vec<bool>, RenderError> {
        let mut flags = vec![false; face_count];
        for &face in faces {
            *flags
                .get_mut(face)
                .ok_or(RenderError::FaceOutOfRange { face, face_count })? = true;
        }
        Ok(flags)
    };
    let (highlighted, marked) = (flags(highlighted_faces)?, flags(marked_faces)?);
    let frame = Frame::fit(view, region, size.0, size.1);
    let toward = frame.camera.toward_viewer();
    let box_corners: Vec<DVec3> = (0..8)
        .map(|i| DVec3::select(glam::BVec3::new(i & 1 != 0, i & 2 != 0, i & 4 != 0), hi, lo))
        .collect();
    let (slab_lo, slab_hi) = extent_along(&box_corners, toward);
    let near_region = |mesh: MeshRef| -> Vec<usize> {
        (0..mesh.triangles().len())
            .filter(|&t| {
                let (t_lo, t_hi) = extent_along(&mesh.corners(t), toward);
                t_lo <= slab_hi && t_hi >= slab_lo
            })
            .collect()
    };
    let skin_faces: Vec<[u32; 3]> = near_region(skin)
        .into_iter()
        .map(|t| skin.triangles()[t])
        .collect();
    let cage_kept = near_region(cage);
    let cage_faces: Vec<[u32; 3]> = cage_kept.iter().map(|&t| cage.triangles()[t]).collect();
    let cage_colours: Vec<Rgb> = cage_kept
        .iter()
        .map(|&t| {
            if highlighted[t] {
                HIGHLIGHT
            } else if marked[t] {
                MARK
            } else {
                CAGE_FACE
            }
        })
        .collect();
    let kept_where = |keep: &dyn Fn(usize) -> bool| -> Vec<[u32; 3]> {
        cage_kept
            .iter()
            .filter(|&&t| keep(t))
            .map(|&t| cage.triangles()[t])
            .collect()
    };
    let red_faces = kept_where(&|t| highlighted[t]);
    let amber_faces = kept_where(&|t| marked[t] && !highlighted[t]);
    let (skin_near, cage_near) = (
        skin.with_triangles_of_self(&skin_faces),
        cage.with_triangles_of_self(&cage_faces),
    );
    let mut image = frame.canvas();
    let skin_layer = frame.surface_layer(skin_near, Colouring::Uniform(SKIN), Shading::Gouraud)?;
    let cage_layer =
        frame.surface_layer(cage_near, Colouring::PerFace(&cage_colours), Shading::Flat)?;
    // The highlighted and marked faces again on their own, so they show through the cage's
    // front, the marked ones fainter.
    let layer_of = |faces: &[[u32; 3]], colour: Rgb| {
        frame.surface_layer(
            cage.with_triangles_of_self(faces),
            Colouring::Uniform(colour),
            Shading::Flat,
        )
    };
    let (red_layer, amber_layer) = (
        layer_of(&red_faces, HIGHLIGHT)?,
        layer_of(&amber_faces, MARK)?,
    );
    image.blend_layers(&[
        (&skin_layer, SKIN_OVER_CAGE),
        (&cage_layer, 0.5),
        (&amber_layer, 0.6),
        (&red_layer, 0.6),
    ]);
    frame.outline(&mut image, &skin_layer, SKIN_OUTLINE);
    image.merge_depth(&cage_layer);
    draw_wireframe(
        &mut image,
        &frame.camera,
        cage_near,
        frame.px(1.2),
        CAGE_WIRE,
        frame.wire_test(),
    );
    for [a, b] in unique_edges(&red_faces) {
        let (pa, pb) = (cage.positions()[a as usize], cage.positions()[b as usize]);
        image.draw_line(
            frame.project(pa),
            frame.project(pb),
            frame.px(2.0),
            HIGHLIGHT,
            DepthTest::Off,
        );
    }
    Ok(image.downsample(SUPERSAMPLE))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::colormap::value_of_colour;
    use crate::render::tests::unit_quad;

    /// A unit cube around `centre` scaled by `size`, 12 triangles.
    fn cube(centre: DVec3, size: f64) -> (Vec<DVec3>, Vec<[u32; 3]>) {
        let positions = (0..8)
            .map(|i| {
                centre
                    + size
                        * (DVec3::new((i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64)
                            - 0.5)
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
        let triangles = quads
            .iter()
            .flat_map(|q| [[q[0], q[1], q[2]], [q[0], q[2], q[3]]])
            .collect();
        (positions, triangles)
    }

    /// The region tests' picture: the box from -1.2 to 1.2 on each axis, seen from the
    /// front at 80 x 80 pixels.
    fn front_region(
        skin: MeshRef,
        cage: MeshRef,
        faces: (&[usize], &[usize]),
    ) -> Result<Image, RenderError> {
        let region = (DVec3::splat(-1.2), DVec3::splat(1.2));
        render_region(skin, cage, faces, region, View::Front, (80, 80))
    }

    #[test]
    fn cage_on_skin_is_deterministic_and_sized() {
        let (skin_p, skin_t) = cube(DVec3::ZERO, 2.0);
        let (cage_p, cage_t) = cube(DVec3::ZERO, 1.6);
        let skin = MeshRef::new("skin", &skin_p, &skin_t).unwrap();
        let cage = MeshRef::new("cage", &cage_p, &cage_t).unwrap();
        let bones = [[DVec3::new(0.0, -0.5, 0.0), DVec3::new(0.0, 0.5, 0.0)]];
        let joints = [DVec3::new(0.0, -0.5, 0.0), DVec3::new(0.0, 0.5, 0.0)];
        let a = render_cage_on_skin(skin, cage, &bones, &joints, View::Front, (120, 90)).unwrap();
        let b = render_cage_on_skin(skin, cage, &bones, &joints, View::Front, (120, 90)).unwrap();
        assert_eq!((a.width(), a.height()), (120, 90));
        assert_eq!(a.to_png_bytes().unwrap(), b.to_png_bytes().unwrap());
        // The joint disc is drawn on top at the bone's upper end.
        let top = Frame::fit(
            View::Front,
            (DVec3::splat(-1.0), DVec3::splat(1.0)),
            120,
            90,
        )
        .project(joints[1])
            / 2.0;
        assert_eq!(a.pixel(top.x as u32, top.y as u32), Some(JOINT));
        assert_eq!(a.pixel(0, 0), Some(BACKGROUND));
    }

    #[test]
    fn heatmap_pixels_read_back_the_interpolated_values() {
        let (positions, triangles) = unit_quad();
        let mesh = MeshRef::new("quad", &positions, &triangles).unwrap();
        let max = 0.5;
        let values: Vec<f64> = positions.iter().map(|p| max * p.x).collect();
        let field = Field {
            values: &values,
            measured: None,
        };
        let image = render_heatmap(mesh, field, range(max, 1.5), View::Front, (400, 240)).unwrap();
        // Along the middle row, the first run of map pixels from the left is the quad.
        let row = image.height() / 2;
        let read: Vec<Option<f64>> = (0..image.width())
            .map(|x| image.pixel(x, row).and_then(value_of_colour))
            .collect();
        let start = read.iter().position(Option::is_some).unwrap() as u32;
        let end = start
            + read[start as usize..]
                .iter()
                .take_while(|v| v.is_some())
                .count() as u32;
        assert!(end - start > 100, "the quad spans {start}..{end}");
        // Skip the outlined rim; inside, value = max * x with x running 0..1 over the run.
        for x in start + 3..end - 3 {
            let expected = max * (f64::from(x - start) + 0.5) / f64::from(end - start);
            let got = read[x as usize].unwrap() * max;
            assert!(
                (got - expected).abs() < 0.02 * max,
                "pixel {x}: {got} vs {expected}"
            );
        }
    }

    fn range(max: f64, diagonal: f64) -> ColourRange<'static> {
        ColourRange {
            max,
            unit_label: "dm",
            diagonal,
        }
    }

    #[test]
    fn heatmap_rejects_bad_inputs() {
        let (positions, triangles) = unit_quad();
        let mesh = MeshRef::new("quad", &positions, &triangles).unwrap();
        let values = [0.0; 4];
        let field = Field {
            values: &values,
            measured: None,
        };
        let short = Field {
            values: &values[..2],
            measured: None,
        };
        let heatmap = |field, range, size| render_heatmap(mesh, field, range, View::Front, size);
        assert_eq!(
            heatmap(field, range(1.0, 0.0), (100, 100)),
            Err(RenderError::InvalidDiagonal(0.0))
        );
        assert_eq!(
            heatmap(field, range(-1.0, 1.0), (100, 100)),
            Err(RenderError::InvalidMaximum(-1.0))
        );
        assert!(matches!(
            heatmap(short, range(1.0, 1.0), (100, 100)),
            Err(RenderError::CountMismatch { .. })
        ));
        assert!(matches!(
            heatmap(field, range(1.0, 1.0), (10, 100)),
            Err(RenderError::ImageSize { .. })
        ));
    }

    #[test]
    fn the_faded_key_shows_only_when_a_part_is_faded() {
        let (positions, triangles) = unit_quad();
        let mesh = MeshRef::new("quad", &positions, &triangles).unwrap();
        let values: Vec<f64> = positions.iter().map(|p| p.x).collect();
        let draw = |measured: Option<&[bool]>| {
            let field = Field {
                values: &values,
                measured,
            };
            render_heatmap(mesh, field, range(1.0, 2.0), View::Front, (400, 400)).unwrap()
        };
        let (plain, all_in, one_out) = (
            draw(None),
            draw(Some(&[true; 4])),
            draw(Some(&[true, true, true, false])),
        );
        assert!(
            plain == all_in,
            "a region covering everything changes nothing"
        );
        // Beside the mesh (the right third: colour bar and key), only the key differs.
        let keyed = (270..400)
            .flat_map(|x| (0..400).map(move |y| (x, y)))
            .filter(|&(x, y)| plain.pixel(x, y) != one_out.pixel(x, y))
            .count();
        assert!(keyed > 200, "the key is drawn: {keyed} pixels");
        let swatch_colours = (270..400)
            .flat_map(|x| (0..400).map(move |y| (x, y)))
            .filter_map(|(x, y)| one_out.pixel(x, y))
            .filter(|&p| {
                (0..=100).any(|k| p == mix(viridis(f64::from(k) / 100.0), FADED_TOWARD, FADE))
            })
            .count();
        assert!(swatch_colours > 0, "the swatch shows faded colours");
    }

    #[test]
    fn embedded_meshes_show_through_the_skin() {
        let (skin_p, skin_t) = cube(DVec3::ZERO, 2.0);
        let (inner_p, inner_t) = cube(DVec3::ZERO, 1.0);
        let skin = MeshRef::new("skin", &skin_p, &skin_t).unwrap();
        let inner = MeshRef::new("muscle", &inner_p, &inner_t).unwrap();
        let image = render_embedded_in_silhouette(
            skin,
            &[(inner, [200, 0, 0])],
            &[],
            View::Side,
            (100, 100),
        )
        .unwrap();
        let centre = image.pixel(50, 50).unwrap();
        assert!(
            centre[0] > centre[1] + 40 && centre[0] > centre[2] + 40,
            "reddish through the skin: {centre:?}"
        );
        let skin_only = image.pixel(50, 15).unwrap();
        assert!(
            skin_only[0] > 150 && skin_only[0] < 248,
            "skin covers the rest: {skin_only:?}"
        );
    }

    #[test]
    fn marked_points_show_on_top_of_skin_and_meshes() {
        let (skin_p, skin_t) = cube(DVec3::ZERO, 2.0);
        let (inner_p, inner_t) = cube(DVec3::ZERO, 1.0);
        let skin = MeshRef::new("skin", &skin_p, &skin_t).unwrap();
        let inner = MeshRef::new("muscle", &inner_p, &inner_t).unwrap();
        let point = DVec3::new(0.0, 0.3, 0.2);
        let image = render_embedded_in_silhouette(
            skin,
            &[(inner, [200, 0, 0])],
            &[point],
            View::Front,
            (100, 100),
        )
        .unwrap();
        let at = Frame::fit(
            View::Front,
            (DVec3::splat(-1.0), DVec3::splat(1.0)),
            100,
            100,
        )
        .project(point)
            / 2.0;
        assert_eq!(image.pixel(at.x as u32, at.y as u32), Some(POINT_MARK));
        let nan = [DVec3::splat(f64::NAN)];
        assert_eq!(
            render_embedded_in_silhouette(skin, &[], &nan, View::Front, (100, 100)),
            Err(RenderError::NonFinitePoint {
                what: "marked point",
                index: 0
            })
        );
    }

    #[test]
    fn region_highlights_faces_and_checks_indices() {
        let (skin_p, skin_t) = cube(DVec3::ZERO, 2.0);
        let (cage_p, cage_t) = cube(DVec3::ZERO, 1.8);
        let skin = MeshRef::new("skin", &skin_p, &skin_t).unwrap();
        let cage = MeshRef::new("cage", &cage_p, &cage_t).unwrap();
        // Faces 2 and 3 are the cage's +Z side, facing the front camera.
        let image = front_region(skin, cage, (&[2, 3], &[])).unwrap();
        let centre = image.pixel(40, 40).unwrap();
        assert!(centre[0] > centre[2] + 60, "red front face: {centre:?}");
        assert_eq!(
            front_region(skin, cage, (&[12], &[])),
            Err(RenderError::FaceOutOfRange {
                face: 12,
                face_count: 12
            })
        );
        assert!(matches!(
            render_region(
                skin,
                cage,
                (&[], &[]),
                (DVec3::ONE, DVec3::ZERO),
                View::Front,
                (80, 80)
            ),
            Err(RenderError::InvalidRegion { .. })
        ));
    }

    #[test]
    fn marked_faces_are_amber_and_highlighted_ones_win() {
        let (skin_p, skin_t) = cube(DVec3::ZERO, 2.0);
        let (cage_p, cage_t) = cube(DVec3::ZERO, 1.8);
        let skin = MeshRef::new("skin", &skin_p, &skin_t).unwrap();
        let cage = MeshRef::new("cage", &cage_p, &cage_t).unwrap();
        let marked = front_region(skin, cage, (&[], &[2, 3])).unwrap();
        // Off the front face's diagonal edge (x + y = 80 here).
        let [r, g, b] = marked.pixel(25, 35).unwrap();
        assert!(
            r > b + 60 && g > b + 30,
            "amber front face: {:?}",
            [r, g, b]
        );
        let both = front_region(skin, cage, (&[2, 3], &[2, 3])).unwrap();
        let highlighted = front_region(skin, cage, (&[2, 3], &[])).unwrap();
        assert!(
            both == highlighted,
            "a highlighted face is red whether or not it is marked"
        );
        let red = highlighted.pixel(25, 35).unwrap();
        assert!(
            red[0] > red[2] + 60 && g > red[1] + 30,
            "red {red:?} against amber {:?}",
            [r, g, b]
        );
        assert!(matches!(
            front_region(skin, cage, (&[], &[12])),
            Err(RenderError::FaceOutOfRange { face: 12, .. })
        ));
    }

    #[test]
    fn region_leaves_out_what_lies_in_front_of_it() {
        let (mut skin_p, mut skin_t) = cube(DVec3::ZERO, 2.0);
        let (cage_p, cage_t) = cube(DVec3::ZERO, 1.8);
        let cage = MeshRef::new("cage", &cage_p, &cage_t).unwrap();
        let plain = front_region(
            MeshRef::new("skin", &skin_p, &skin_t).unwrap(),
            cage,
            (&[2], &[]),
        )
        .unwrap();
        // A big triangle in front of the region (z = 5, outside its depth range) and one
        // beside it within that range, off the picture: neither changes a pixel.
        skin_p.extend([
            DVec3::new(-9.0, -9.0, 5.0),
            DVec3::new(9.0, -9.0, 5.0),
            DVec3::new(0.0, 9.0, 5.0),
        ]);
        skin_p.extend([
            DVec3::new(20.0, 0.0, 0.0),
            DVec3::new(21.0, 0.0, 0.0),
            DVec3::new(20.0, 1.0, 0.0),
        ]);
        skin_t.extend([[8, 9, 10], [11, 12, 13]]);
        let occluded = front_region(
            MeshRef::new("skin", &skin_p, &skin_t).unwrap(),
            cage,
            (&[2], &[]),
        )
        .unwrap();
        assert!(occluded == plain, "the region picture changed");
    }

    #[test]
    fn empty_scenes_and_bad_points_are_errors() {
        let empty = MeshRef::new("skin", &[], &[]).unwrap();
        assert_eq!(
            render_embedded_in_silhouette(empty, &[], &[], View::Front, (64, 64)),
            Err(RenderError::NothingToDraw)
        );
        let nan = [[DVec3::ZERO, DVec3::splat(f64::NAN)]];
        assert_eq!(
            render_cage_on_skin(empty, empty, &nan, &[], View::Front, (64, 64)),
            Err(RenderError::NonFinitePoint {
                what: "bone end",
                index: 1
            })
        );
    }
}
