//! Orthographic cameras for the two views the pictures use.
//!
//! The characters stand +Y up and face +Z. The front view looks at them from +Z (their face
//! toward the viewer, their left side on the picture's right); the side view looks from +X (the
//! character's left side toward the viewer, facing the picture's left).

use glam::DVec3;

/// Which way the camera looks at the scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum View {
    /// +Z toward the viewer, +Y up, +X to the right.
    Front,
    /// +X toward the viewer, +Y up, -Z to the right.
    Side,
}

/// An orthographic camera mapping world points to pixel coordinates and a depth.
///
/// Pixel coordinates run right (x) and down (y) from the image's top-left corner, in pixels;
/// pixel `(i, j)` covers `[i, i+1) x [j, j+1)`. Depth is the distance along the viewing
/// direction in world units: smaller is nearer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    right: DVec3,
    up: DVec3,
    toward_viewer: DVec3,
    /// Pixels per world unit.
    scale: f64,
    /// World coordinates (along `right`, `up`) of the image centre.
    centre: (f64, f64),
    /// Image centre in pixels.
    pixel_centre: (f64, f64),
}

impl Camera {
    /// A camera for `view` that fits the box `[bbox_min, bbox_max]` into a `width` x `height`
    /// pixel image, leaving at least `margin` pixels on every side, centred.
    ///
    /// A flat or empty box (zero extent along a screen axis) is fitted along the other axis;
    /// a box with no extent at all gets one pixel per world unit.
    pub fn fit(
        view: View,
        bbox_min: DVec3,
        bbox_max: DVec3,
        width: u32,
        height: u32,
        margin: f64,
    ) -> Camera {
        let (right, up, toward_viewer) = view_axes(view);
        let corners = box_corners(bbox_min, bbox_max);
        let extent = |axis: DVec3| {
            let values = corners.iter().map(|c| c.dot(axis));
            let lo = values.clone().fold(f64::INFINITY, f64::min);
            let hi = values.fold(f64::NEG_INFINITY, f64::max);
            (lo, hi)
        };
        let (x_lo, x_hi) = extent(right);
        let (y_lo, y_hi) = extent(up);
        let usable_w = (f64::from(width) - 2.0 * margin).max(1.0);
        let usable_h = (f64::from(height) - 2.0 * margin).max(1.0);
        let scale = fitting_scale(x_hi - x_lo, usable_w).min(fitting_scale(y_hi - y_lo, usable_h));
        let scale = if scale.is_finite() { scale } else { 1.0 };
        Camera {
            right,
            up,
            toward_viewer,
            scale,
            centre: (0.5 * (x_lo + x_hi), 0.5 * (y_lo + y_hi)),
            pixel_centre: (0.5 * f64::from(width), 0.5 * f64::from(height)),
        }
    }

    /// The pixel position `(x, y)` and depth `z` of a world point.
    pub fn project(&self, point: DVec3) -> DVec3 {
        let x = self.pixel_centre.0 + (point.dot(self.right) - self.centre.0) * self.scale;
        let y = self.pixel_centre.1 - (point.dot(self.up) - self.centre.1) * self.scale;
        DVec3::new(x, y, -point.dot(self.toward_viewer))
    }

    /// Unit vector from the scene toward the viewer.
    pub fn toward_viewer(&self) -> DVec3 {
        self.toward_viewer
    }

    /// Pixels per world unit (for tests).
    #[cfg(test)]
    pub fn pixels_per_unit(&self) -> f64 {
        self.scale
    }

    /// The fixed key light, as a unit world direction toward the light: from the viewer's
    /// upper left, so shapes read the same way in every view.
    pub fn light_direction(&self) -> DVec3 {
        (-0.35 * self.right + 0.55 * self.up + 0.75 * self.toward_viewer).normalize()
    }
}

fn view_axes(view: View) -> (DVec3, DVec3, DVec3) {
    match view {
        View::Front => (DVec3::X, DVec3::Y, DVec3::Z),
        View::Side => (-DVec3::Z, DVec3::Y, DVec3::X),
    }
}

fn fitting_scale(extent: f64, pixels: f64) -> f64 {
    if extent > 0.0 {
        pixels / extent
    } else {
        f64::INFINITY
    }
}

fn box_corners(lo: DVec3, hi: DVec3) -> [DVec3; 8] {
    std::array::from_fn(|i| {
        DVec3::new(
            if i & 1 == 0 { lo.x } else { hi.x },
            if i & 2 == 0 { lo.y } else { hi.y },
            if i & 4 == 0 { lo.z } else { hi.z },
        )
    })
}

/// The axis-aligned bounding box of some point sets, or `None` when they hold no point.
pub fn bounding_box<'a>(
    point_sets: impl IntoIterator<Item = &'a [DVec3]>,
) -> Option<(DVec3, DVec3)> {
    let mut bounds: Option<(DVec3, DVec3)> = None;
    for &p in point_sets.into_iter().flatten() {
        bounds = Some(match bounds {
            None => (p, p),
            Some((lo, hi)) => (lo.min(p), hi.max(p)),
        });
    }
    bounds
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn front_view_maps_box_into_margins_with_y_up() {
        let camera = Camera::fit(
            View::Front,
            DVec3::new(-1.0, 0.0, -5.0),
            DVec3::new(1.0, 4.0, 5.0),
            200,
            200,
            10.0,
        );
        let top_left = camera.project(DVec3::new(-1.0, 4.0, 0.0));
        let bottom_right = camera.project(DVec3::new(1.0, 0.0, 0.0));
        // Height limits: 180 px for 4 units, so 45 px per unit; the 90 px of width centred.
        assert!((camera.pixels_per_unit() - 45.0).abs() < 1e-12);
        assert!((top_left.y - 10.0).abs() < 1e-9 && (bottom_right.y - 190.0).abs() < 1e-9);
        assert!((top_left.x - 55.0).abs() < 1e-9 && (bottom_right.x - 145.0).abs() < 1e-9);
    }

    #[test]
    fn nearer_points_have_smaller_depth_in_both_views() {
        let lo = DVec3::splat(-1.0);
        let hi = DVec3::splat(1.0);
        let front = Camera::fit(View::Front, lo, hi, 64, 64, 0.0);
        assert!(front.project(DVec3::Z).z < front.project(-DVec3::Z).z);
        let side = Camera::fit(View::Side, lo, hi, 64, 64, 0.0);
        assert!(side.project(DVec3::X).z < side.project(-DVec3::X).z);
        // The side view shows the character's front (+Z) on the picture's left.
        assert!(side.project(DVec3::Z).x < side.project(-DVec3::Z).x);
    }

    #[test]
    fn degenerate_boxes_still_give_a_finite_camera() {
        let camera = Camera::fit(View::Front, DVec3::ONE, DVec3::ONE, 10, 10, 2.0);
        let p = camera.project(DVec3::ONE);
        assert_eq!((p.x, p.y), (5.0, 5.0));
        assert!(camera.pixels_per_unit().is_finite());
    }

    #[test]
    fn bounding_box_spans_all_sets() {
        let a = [DVec3::new(1.0, 2.0, 3.0)];
        let b = [DVec3::new(-1.0, 5.0, 0.0), DVec3::new(0.0, 0.0, 9.0)];
        let (lo, hi) = bounding_box([&a[..], &b[..]]).unwrap();
        assert_eq!(lo, DVec3::new(-1.0, 0.0, 0.0));
        assert_eq!(hi, DVec3::new(1.0, 5.0, 9.0));
        assert!(bounding_box([&[][..]]).is_none());
    }
}
