//! Drawing checked triangle meshes through a camera: Lambert-shaded surfaces (flat or
//! Gouraud, uniform or per-face colours), unlit per-vertex scalar fields through
//! the viridis map, and wireframes.
//!
//! Lighting is two-sided (`|n . l|`), so meshes of either winding, or of mixed winding as
//! cages under repair may be, shade alike.

use glam::DVec3;

use super::camera::Camera;
use super::colormap::viridis;
use super::raster::{mix, scale_colour, DepthTest, Image, Rgb};
use super::{MeshRef, RenderError};

/// Share of the base colour lit regardless of the light.
const AMBIENT: f64 = 0.5;
/// Share lit by the key light at normal incidence.
const DIFFUSE: f64 = 0.6;

/// Where lighting is evaluated.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shading {
    /// Once per triangle from its face normal: facets show (cages).
    Flat,
    /// At the vertices from area-weighted vertex normals, interpolated: smooth (skins, muscles).
    Gouraud,
}

/// The base colour of a mesh before lighting.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Colouring<'a> {
    Uniform(Rgb),
    /// One colour per triangle.
    PerFace(&'a [Rgb]),
}

/// Lambert brightness factor for a unit (or zero) normal and a unit light direction.
fn lambert(normal: DVec3, light: DVec3) -> f64 {
    AMBIENT + DIFFUSE * normal.dot(light).abs()
}

/// Unit normal of a triangle (zero when degenerate), following its winding.
fn face_normal(corners: [DVec3; 3]) -> DVec3 {
    (corners[1] - corners[0])
        .cross(corners[2] - corners[0])
        .normalize_or_zero()
}

/// Area-weighted unit vertex normals (zero for vertices of no or only degenerate triangles).
pub fn vertex_normals(mesh: MeshRef) -> Vec<DVec3> {
    let mut sums = vec![DVec3::ZERO; mesh.positions().len()];
    for (t, corners) in mesh.triangles().iter().enumerate() {
        let p = mesh.corners(t);
        let weighted = (p[1] - p[0]).cross(p[2] - p[0]);
        for &i in corners {
            sums[i as usize] += weighted;
        }
    }
    sums.into_iter().map(DVec3::normalize_or_zero).collect()
}

/// Draws `mesh` opaque with depth, lit by the camera's key light.
///
/// Errors when a per-face colour list does not match the mesh.
pub fn draw_shaded(
    image: &mut Image,
    camera: &Camera,
    mesh: MeshRef,
    colouring: Colouring,
    shading: Shading,
) -> Result<(), RenderError> {
    if let Colouring::PerFace(c) = colouring {
        if c.len() != mesh.triangles().len() {
            return Err(RenderError::CountMismatch {
                what: "face colours",
                given: c.len(),
                expected: mesh.triangles().len(),
            });
        }
    }
    let light = camera.light_direction();
    let vertex_light: Vec<f64> = match shading {
        Shading::Gouraud => vertex_normals(mesh)
            .into_iter()
            .map(|n| lambert(n, light))
            .collect(),
        Shading::Flat => Vec::new(),
    };
    let projected: Vec<DVec3> = mesh
        .positions()
        .iter()
        .map(|&p| camera.project(p))
        .collect();
    for (t, corners) in mesh.triangles().iter().enumerate() {
        let screen = corners.map(|i| projected[i as usize]);
        let base: [f64; 3] = match colouring {
            Colouring::Uniform(c) => c.map(f64::from),
            Colouring::PerFace(c) => c[t].map(f64::from),
        };
        match shading {
            Shading::Flat => {
                let brightness = lambert(face_normal(mesh.corners(t)), light);
                image.fill_triangle(screen, |_| lit(base, brightness));
            }
            Shading::Gouraud => {
                let corner_light = corners.map(|i| vertex_light[i as usize]);
                image.fill_triangle(screen, |w| {
                    lit(
                        base,
                        w[0] * corner_light[0] + w[1] * corner_light[1] + w[2] * corner_light[2],
                    )
                });
            }
        }
    }
    Ok(())
}

fn lit(base: [f64; 3], brightness: f64) -> Rgb {
    scale_colour(base.map(|c| c.round().clamp(0.0, 255.0) as u8), brightness)
}

/// The colour the parts of a scalar field outside its measured region fade toward.
pub const FADED_TOWARD: Rgb = [236, 236, 232];
/// How far (0 to 1) those parts fade toward [`FADED_TOWARD`].
pub const FADE: f32 = 0.6;

/// A per-vertex scalar field: one finite value per vertex, and optionally which vertices
/// lie in the region the values were measured on (the rest are drawn faded).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Field<'a> {
    pub values: &'a [f64],
    pub measured: Option<&'a [bool]>,
}

/// Checks a field for [`draw_values`]: one finite value (and one region flag, if given) per
/// vertex, and a finite positive maximum.
pub fn check_values(mesh: MeshRef, field: Field, max: f64) -> Result<(), RenderError> {
    let expected = mesh.positions().len();
    if field.values.len() != expected {
        return Err(RenderError::CountMismatch {
            what: "values",
            given: field.values.len(),
            expected,
        });
    }
    if let Some(measured) = field.measured.filter(|m| m.len() != expected) {
        return Err(RenderError::CountMismatch {
            what: "region flags",
            given: measured.len(),
            expected,
        });
    }
    if let Some(vertex) = field.values.iter().position(|v| !v.is_finite()) {
        return Err(RenderError::NonFiniteValue {
            vertex,
            value: field.values[vertex],
        });
    }
    if !(max.is_finite() && max > 0.0) {
        return Err(RenderError::InvalidMaximum(max));
    }
    Ok(())
}

/// Draws `mesh` unlit with depth, each pixel the viridis colour of the field's values
/// interpolated to it, divided by `max` (0 the dark end, `max` and above the light end, below
/// 0 the dark end), so a pixel's colour reads back as its value through
/// [`super::colormap::value_of_colour`]. Where the field has a measured region, the parts
/// outside it (interpolated between the vertices) fade toward [`FADED_TOWARD`] by [`FADE`].
/// Call [`check_values`] first; a field that does not match is otherwise an error.
pub fn draw_values(
    image: &mut Image,
    camera: &Camera,
    mesh: MeshRef,
    field: Field,
    max: f64,
) -> Result<(), RenderError> {
    check_values(mesh, field, max)?;
    let outside = |i: u32| match field.measured {
        Some(measured) if !measured[i as usize] => 1.0,
        _ => 0.0,
    };
    for corners in mesh.triangles() {
        let screen = corners.map(|i| camera.project(mesh.positions()[i as usize]));
        let v = corners.map(|i| field.values[i as usize]);
        let o = corners.map(outside);
        image.fill_triangle(screen, |w| {
            let colour = viridis((w[0] * v[0] + w[1] * v[1] + w[2] * v[2]) / max);
            let fade = w[0] * o[0] + w[1] * o[1] + w[2] * o[2];
            if fade > 0.0 {
                mix(colour, FADED_TOWARD, FADE * fade as f32)
            } else {
                colour
            }
        });
    }
    Ok(())
}

/// The edges of `triangles`, each once, as sorted vertex pairs in ascending order.
pub fn unique_edges(triangles: &[[u32; 3]]) -> Vec<[u32; 2]> {
    let mut edges: Vec<[u32; 2]> = triangles
        .iter()
        .flat_map(|t| [[t[0], t[1]], [t[1], t[2]], [t[2], t[0]]])
        .map(|[a, b]| [a.min(b), a.max(b)])
        .collect();
    edges.sort_unstable();
    edges.dedup();
    edges
}

/// Draws every edge of `mesh` once as a line of `thickness` pixels.
pub fn draw_wireframe(
    image: &mut Image,
    camera: &Camera,
    mesh: MeshRef,
    thickness: f64,
    colour: Rgb,
    test: DepthTest,
) {
    let projected: Vec<DVec3> = mesh
        .positions()
        .iter()
        .map(|&p| camera.project(p))
        .collect();
    for [a, b] in unique_edges(mesh.triangles()) {
        image.draw_line(
            projected[a as usize],
            projected[b as usize],
            thickness,
            colour,
            test,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::camera::View;
    use crate::render::colormap::value_of_colour;
    use crate::render::tests::unit_quad;

    const WHITE: Rgb = [255, 255, 255];

    fn camera_for(size: u32) -> Camera {
        Camera::fit(
            View::Front,
            DVec3::new(0.0, 0.0, -1.0),
            DVec3::new(1.0, 1.0, 1.0),
            size,
            size,
            0.0,
        )
    }

    #[test]
    fn value_mapped_quad_reads_back_its_interpolated_values() {
        let (positions, triangles) = unit_quad();
        let mesh = MeshRef::new("quad", &positions, &triangles).unwrap();
        // Value = 2 * x: 0 on the left edge, 2 (the maximum) on the right.
        let values: Vec<f64> = positions.iter().map(|p| 2.0 * p.x).collect();
        let camera = camera_for(64);
        let mut image = Image::new(64, 64, WHITE);
        let field = Field {
            values: &values,
            measured: None,
        };
        draw_values(&mut image, &camera, mesh, field, 2.0).unwrap();
        for (x, y) in [(0u32, 0u32), (10, 50), (31, 31), (40, 3), (63, 63)] {
            let world_x = (f64::from(x) + 0.5) / 64.0;
            let read = value_of_colour(image.pixel(x, y).unwrap()).unwrap() * 2.0;
            assert!(
                (read - 2.0 * world_x).abs() < 0.01,
                "pixel ({x}, {y}): read {read}, expected {}",
                2.0 * world_x
            );
        }
    }

    #[test]
    fn parts_outside_the_measured_region_fade_and_the_rest_reads_back() {
        let (positions, triangles) = unit_quad();
        let mesh = MeshRef::new("quad", &positions, &triangles).unwrap();
        let values: Vec<f64> = positions.iter().map(|p| p.x).collect();
        // Vertex 3 (top left) is outside: triangle 1 (0, 2, 3) fades toward it, triangle 0
        // (0, 1, 2, the lower right) is all measured.
        let measured = [true, true, true, false];
        let field = Field {
            values: &values,
            measured: Some(&measured),
        };
        let camera = camera_for(64);
        let mut image = Image::new(64, 64, WHITE);
        draw_values(&mut image, &camera, mesh, field, 1.0).unwrap();
        let lower_right = image.pixel(48, 60).unwrap();
        let read = value_of_colour(lower_right).unwrap();
        assert!((read - 48.5 / 64.0).abs() < 0.01, "{read}");
        let top_left = image.pixel(1, 1).unwrap();
        assert_eq!(value_of_colour(top_left), None, "faded: {top_left:?}");
        // Nearly all the way to vertex 3: about FADE of the way to the faded colour.
        let expected = mix(viridis(1.5 / 64.0), FADED_TOWARD, FADE * 0.95);
        for k in 0..3 {
            assert!(
                top_left[k].abs_diff(expected[k]) <= 3,
                "{top_left:?} vs {expected:?}"
            );
        }
    }

    #[test]
    fn values_are_checked() {
        let (positions, triangles) = unit_quad();
        let mesh = MeshRef::new("quad", &positions, &triangles).unwrap();
        let field =
            |values: &'static [f64], measured: Option<&'static [bool]>| Field { values, measured };
        assert_eq!(
            check_values(mesh, field(&[0.0; 3], None), 1.0),
            Err(RenderError::CountMismatch {
                what: "values",
                given: 3,
                expected: 4
            })
        );
        assert_eq!(
            check_values(mesh, field(&[0.0; 4], Some(&[true; 5])), 1.0),
            Err(RenderError::CountMismatch {
                what: "region flags",
                given: 5,
                expected: 4
            })
        );
        assert!(matches!(
            check_values(mesh, field(&[0.0, f64::NAN, 0.0, 0.0], None), 1.0),
            Err(RenderError::NonFiniteValue { vertex: 1, .. })
        ));
        assert_eq!(
            check_values(mesh, field(&[0.0; 4], None), 0.0),
            Err(RenderError::InvalidMaximum(0.0))
        );
    }

    #[test]
    fn gouraud_lighting_brightens_faces_toward_the_light() {
        let (positions, triangles) = unit_quad();
        let mesh = MeshRef::new("quad", &positions, &triangles).unwrap();
        let camera = camera_for(16);
        let mut image = Image::new(16, 16, WHITE);
        draw_shaded(
            &mut image,
            &camera,
            mesh,
            Colouring::Uniform([100, 100, 100]),
            Shading::Gouraud,
        )
        .unwrap();
        let expected = (100.0 * lambert(DVec3::Z, camera.light_direction())).round() as u8;
        assert_eq!(image.pixel(8, 8), Some([expected; 3]));
        // Reversed winding shades the same (two-sided lighting).
        let flipped: Vec<[u32; 3]> = triangles.iter().map(|t| [t[0], t[2], t[1]]).collect();
        let mesh = MeshRef::new("quad", &positions, &flipped).unwrap();
        let mut other = Image::new(16, 16, WHITE);
        draw_shaded(
            &mut other,
            &camera,
            mesh,
            Colouring::Uniform([100, 100, 100]),
            Shading::Flat,
        )
        .unwrap();
        assert_eq!(other.pixels(), image.pixels());
    }

    #[test]
    fn per_face_colours_are_used_and_checked() {
        let (positions, triangles) = unit_quad();
        let mesh = MeshRef::new("quad", &positions, &triangles).unwrap();
        let camera = camera_for(16);
        let mut image = Image::new(16, 16, WHITE);
        let colours = [[200, 0, 0], [0, 0, 200]];
        draw_shaded(
            &mut image,
            &camera,
            mesh,
            Colouring::PerFace(&colours),
            Shading::Flat,
        )
        .unwrap();
        let lower_right = image.pixel(12, 12).unwrap(); // below the diagonal (0,0)-(1,1) in y-up: triangle 0
        let upper_left = image.pixel(3, 3).unwrap();
        assert!(lower_right[0] > 0 && lower_right[2] == 0, "{lower_right:?}");
        assert!(upper_left[2] > 0 && upper_left[0] == 0, "{upper_left:?}");
        assert!(draw_shaded(
            &mut image,
            &camera,
            mesh,
            Colouring::PerFace(&colours[..1]),
            Shading::Flat
        )
        .is_err());
    }

    #[test]
    fn unique_edges_lists_shared_edges_once() {
        assert_eq!(
            unique_edges(&[[0, 1, 2], [0, 2, 3]]),
            vec![[0, 1], [0, 2], [0, 3], [1, 2], [2, 3]]
        );
    }
}
