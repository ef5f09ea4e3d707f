//! The pixel canvas: an RGB8 colour buffer with an f32 depth buffer, and the primitives drawn
//! into it (z-buffered triangles, anti-aliased lines and discs, rectangles, translucent layers).
//!
//! Everything is sequential and uses fixed arithmetic, so the same calls give the same pixels
//! on every run and machine. Triangles are rasterized on a fixed-point grid (1/256 pixel) with
//! the top-left fill rule: two triangles sharing an edge never both cover a pixel, and no pixel
//! on the edge is left out.

use glam::{DVec2, DVec3};

/// An 8-bit RGB colour.
pub type Rgb = [u8; 3];

/// Depth of a pixel nothing has been drawn into.
pub const EMPTY_DEPTH: f32 = f32::INFINITY;

/// Subpixel steps per pixel of the triangle rasterizer's fixed-point grid.
const SUBPIXEL_STEPS: f64 = 256.0;
/// Corners farther than this many pixels from the image are not rasterized (keeps the
/// fixed-point products far from overflow; such triangles come only from broken cameras).
const COORDINATE_LIMIT: f64 = 1.0e6;

/// An RGB8 image with a depth buffer (smaller depth is nearer; [`EMPTY_DEPTH`] where empty).
#[derive(Debug, Clone, PartialEq)]
pub struct Image {
    width: u32,
    height: u32,
    colour: Vec<Rgb>,
    depth: Vec<f32>,
}

/// How a line or disc is tested against the depth buffer. Lines and discs never write depth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum DepthTest {
    /// Always drawn, on top of everything (skeleton overlays, labels).
    Off,
    /// Drawn where not farther than the surface already there by more than `bias` world
    /// units (wireframes over their own surface); drawn everywhere nothing was drawn.
    NotBehindSurface { bias: f32 },
}

impl Image {
    /// A `width` x `height` image filled with `background`, its depth buffer empty.
    pub fn new(width: u32, height: u32, background: Rgb) -> Image {
        let count = width as usize * height as usize;
        Image {
            width,
            height,
            colour: vec![background; count],
            depth: vec![EMPTY_DEPTH; count],
        }
    }

    pub fn width(&self) -> u32 {
        self.width
    }

    pub fn height(&self) -> u32 {
        self.height
    }

    /// The colours row after row, top row first.
    pub fn pixels(&self) -> &[Rgb] {
        &self.colour
    }

    /// The colour at `(x, y)`, or `None` outside the image (for tests that read pictures).
    #[cfg(test)]
    pub fn pixel(&self, x: u32, y: u32) -> Option<Rgb> {
        self.index(x, y).map(|i| self.colour[i])
    }

    /// The depth at `(x, y)`, or `None` outside the image (for tests).
    #[cfg(test)]
    pub fn depth(&self, x: u32, y: u32) -> Option<f32> {
        self.index(x, y).map(|i| self.depth[i])
    }

    fn index(&self, x: u32, y: u32) -> Option<usize> {
        (x < self.width && y < self.height).then(|| y as usize * self.width as usize + x as usize)
    }

    /// Whether something was drawn with depth at pixel index `i`.
    fn covered(&self, i: usize) -> bool {
        self.depth[i] != EMPTY_DEPTH
    }

    /// Fills the pixels `x0..x1` x `y0..y1` (clipped to the image) with `colour`.
    pub fn fill_rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, colour: Rgb) {
        let (xa, xb) = (clamp_to(x0, self.width), clamp_to(x1, self.width));
        let (ya, yb) = (clamp_to(y0, self.height), clamp_to(y1, self.height));
        if xa >= xb {
            return;
        }
        for y in ya..yb {
            let row = y as usize * self.width as usize;
            self.colour[row + xa as usize..row + xb as usize].fill(colour);
        }
    }

    /// Draws a one-pixel rectangle outline around `x0..x1` x `y0..y1`.
    pub fn stroke_rect(&mut self, x0: i64, y0: i64, x1: i64, y1: i64, colour: Rgb) {
        self.fill_rect(x0, y0, x1, y0 + 1, colour);
        self.fill_rect(x0, y1 - 1, x1, y1, colour);
        self.fill_rect(x0, y0, x0 + 1, y1, colour);
        self.fill_rect(x1 - 1, y0, x1, y1, colour);
    }

    /// Copies `other` with its top-left corner at `(x, y)` (colour and depth), clipped.
    pub fn paste(&mut self, other: &Image, x: i64, y: i64) {
        for sy in 0..other.height {
            for sx in 0..other.width {
                let (dx, dy) = (x + i64::from(sx), y + i64::from(sy));
                let (Ok(dx), Ok(dy)) = (u32::try_from(dx), u32::try_from(dy)) else {
                    continue;
                };
                if let (Some(d), Some(s)) = (self.index(dx, dy), other.index(sx, sy)) {
                    self.colour[d] = other.colour[s];
                    self.depth[d] = other.depth[s];
                }
            }
        }
    }

    /// Z-buffered triangle fill. `corners` are pixel positions with depth in `z` (as
    /// [`crate::render::camera::Camera::project`] gives them); `shade` turns the barycentric
    /// coordinates of a covered pixel centre (weights of the three corners, summing to 1)
    /// into its colour. A pixel is written only where the triangle is strictly nearer than
    /// what is there, so the first of two coincident triangles wins. Degenerate (zero-area)
    /// triangles cover nothing.
    pub fn fill_triangle(&mut self, corners: [DVec3; 3], mut shade: impl FnMut([f64; 3]) -> Rgb) {
        let flat = corners.map(|c| c.truncate());
        let (width, height) = (self.width, self.height);
        for_each_covered_pixel(width, height, flat, |x, y, weights| {
            let depth = (weights[0] * corners[0].z
                + weights[1] * corners[1].z
                + weights[2] * corners[2].z) as f32;
            let i = y as usize * width as usize + x as usize;
            if depth < self.depth[i] {
                self.depth[i] = depth;
                self.colour[i] = shade(weights);
            }
        });
    }

    /// An anti-aliased line of `thickness` pixels with round ends between two projected points
    /// (pixel x, y and depth z); the depth along it is interpolated for the depth test.
    pub fn draw_line(&mut self, a: DVec3, b: DVec3, thickness: f64, colour: Rgb, test: DepthTest) {
        if !(a.is_finite() && b.is_finite() && thickness > 0.0) || too_far(a) || too_far(b) {
            return;
        }
        let reach = 0.5 * thickness + 0.5;
        let y_lo = clamp_to((a.y.min(b.y) - reach).floor() as i64, self.height);
        let y_hi = clamp_to((a.y.max(b.y) + reach).ceil() as i64 + 1, self.height);
        let along = (b - a).truncate();
        let length_squared = along.length_squared();
        for y in y_lo..y_hi {
            let centre_y = f64::from(y) + 0.5;
            let Some((x_lo, x_hi)) = capsule_row_span(a.truncate(), b.truncate(), centre_y, reach)
            else {
                continue;
            };
            let x_lo = clamp_to(x_lo.floor() as i64, self.width);
            let x_hi = clamp_to(x_hi.ceil() as i64 + 1, self.width);
            for x in x_lo..x_hi {
                let p = DVec2::new(f64::from(x) + 0.5, centre_y);
                let t = if length_squared > 0.0 {
                    ((p - a.truncate()).dot(along) / length_squared).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                let nearest = a + t * (b - a);
                let coverage = (reach - p.distance(nearest.truncate())).clamp(0.0, 1.0) as f32;
                if coverage > 0.0 {
                    self.blend_tested(x, y, nearest.z as f32, colour, coverage, test);
                }
            }
        }
    }

    /// An anti-aliased filled disc of `radius` pixels around a projected point; with an
    /// `outline` (colour, width in pixels) its rim is drawn in that colour.
    pub fn fill_disc(
        &mut self,
        centre: DVec3,
        radius: f64,
        colour: Rgb,
        outline: Option<(Rgb, f64)>,
        test: DepthTest,
    ) {
        if !(centre.is_finite() && radius > 0.0) || too_far(centre) {
            return;
        }
        let reach = radius + 0.5;
        let x_lo = clamp_to((centre.x - reach).floor() as i64, self.width);
        let x_hi = clamp_to((centre.x + reach).ceil() as i64 + 1, self.width);
        let y_lo = clamp_to((centre.y - reach).floor() as i64, self.height);
        let y_hi = clamp_to((centre.y + reach).ceil() as i64 + 1, self.height);
        for y in y_lo..y_hi {
            for x in x_lo..x_hi {
                let p = DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5);
                let distance = p.distance(centre.truncate());
                let coverage = (reach - distance).clamp(0.0, 1.0) as f32;
                if coverage <= 0.0 {
                    continue;
                }
                let pixel_colour = match outline {
                    Some((rim, width)) => mix(
                        colour,
                        rim,
                        (distance - (radius - width) + 0.5).clamp(0.0, 1.0) as f32,
                    ),
                    None => colour,
                };
                self.blend_tested(x, y, centre.z as f32, pixel_colour, coverage, test);
            }
        }
    }

    fn blend_tested(
        &mut self,
        x: u32,
        y: u32,
        depth: f32,
        colour: Rgb,
        alpha: f32,
        test: DepthTest,
    ) {
        let Some(i) = self.index(x, y) else { return };
        let visible = match test {
            DepthTest::Off => true,
            DepthTest::NotBehindSurface { bias } => depth <= self.depth[i] + bias,
        };
        if visible {
            self.colour[i] = mix(self.colour[i], colour, alpha);
        }
    }

    /// Mixes translucent surface layers over this image: each layer is a same-sized image in
    /// which one surface was drawn opaque with depth, paired with its opacity. At every pixel
    /// the layers drawn there and not behind this image's own depth are mixed in from the
    /// farthest to the nearest (ties in the given order), so a skin in front of a cage and a
    /// cage in front of a skin both look right. This image's depth is left as it is. Layers of
    /// another size are ignored.
    pub fn blend_layers(&mut self, layers: &[(&Image, f32)]) {
        let layers: Vec<(&Image, f32)> = layers
            .iter()
            .copied()
            .filter(|(l, _)| (l.width, l.height) == (self.width, self.height))
            .collect();
        let mut present: Vec<(f32, usize)> = Vec::with_capacity(layers.len());
        for i in 0..self.colour.len() {
            present.clear();
            present.extend(
                layers
                    .iter()
                    .enumerate()
                    .filter(|(_, (l, _))| l.covered(i) && l.depth[i] <= self.depth[i])
                    .map(|(k, (l, _))| (l.depth[i], k)),
            );
            present.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
            for &(_, k) in &present {
                let (layer, alpha) = layers[k];
                self.colour[i] = mix(self.colour[i], layer.colour[i], alpha);
            }
        }
    }

    /// Takes the nearer of this image's and a same-sized `layer`'s depth at every pixel, so
    /// later depth-tested lines see the layer's surface (ignored for another size).
    pub fn merge_depth(&mut self, layer: &Image) {
        if (layer.width, layer.height) == (self.width, self.height) {
            for (mine, theirs) in self.depth.iter_mut().zip(&layer.depth) {
                *mine = mine.min(*theirs);
            }
        }
    }

    /// Pixels of this image's drawn area that lie on its outline: drawn pixels within
    /// `radius` pixels (a square neighbourhood, at least 1) of an empty pixel, the image
    /// border, or a pixel whose depth differs by more than `depth_jump` (a fold of the
    /// surface in front of another part). A larger radius gives a thicker outline.
    pub fn outline_mask(&self, depth_jump: f32, radius: u32) -> Vec<bool> {
        let (w, h) = (i64::from(self.width), i64::from(self.height));
        let r = i64::from(radius.max(1));
        let mut mask = vec![false; self.colour.len()];
        for y in 0..h {
            for x in 0..w {
                let i = (y * w + x) as usize;
                if !self.covered(i) {
                    continue;
                }
                mask[i] = (-r..=r).any(|dy| {
                    (-r..=r).any(|dx| {
                        let (nx, ny) = (x + dx, y + dy);
                        if nx < 0 || ny < 0 || nx >= w || ny >= h {
                            return true;
                        }
                        let n = (ny * w + nx) as usize;
                        !self.covered(n) || (self.depth[n] - self.depth[i]).abs() > depth_jump
                    })
                });
            }
        }
        mask
    }

    /// Mixes `colour` with opacity `alpha` into every pixel set in a same-sized `mask`.
    pub fn paint_mask(&mut self, mask: &[bool], colour: Rgb, alpha: f32) {
        for (pixel, &set) in self.colour.iter_mut().zip(mask) {
            if set {
                *pixel = mix(*pixel, colour, alpha);
            }
        }
    }

    /// The image shrunk by an integer `factor` (box filter: each output pixel is the rounded
    /// mean of a `factor` x `factor` block; its depth the block's nearest). Used to
    /// anti-alias renders drawn at a multiple of their final size. Trailing rows and columns
    /// that do not fill a block are dropped; a factor of 0 or 1 returns a copy.
    pub fn downsample(&self, factor: u32) -> Image {
        if factor <= 1 {
            return self.clone();
        }
        let (w, h) = (self.width / factor, self.height / factor);
        let mut out = Image::new(w, h, [0, 0, 0]);
        let block = u32::pow(factor, 2);
        for y in 0..h {
            for x in 0..w {
                let mut sum = [0u32; 3];
                let mut nearest = EMPTY_DEPTH;
                for sy in 0..factor {
                    for sx in 0..factor {
                        let i = (y * factor + sy) as usize * self.width as usize
                            + (x * factor + sx) as usize;
                        for (s, c) in sum.iter_mut().zip(self.colour[i]) {
                            *s += u32::from(c);
                        }
                        nearest = nearest.min(self.depth[i]);
                    }
                }
                let o = y as usize * w as usize + x as usize;
                out.colour[o] = sum.map(|s| ((s + block / 2) / block) as u8);
                out.depth[o] = nearest;
            }
        }
        out
    }
}

/// `a` mixed toward `b` by `t` in `[0, 1]`, rounded.
pub fn mix(a: Rgb, b: Rgb, t: f32) -> Rgb {
    let t = t.clamp(0.0, 1.0);
    std::array::from_fn(|k| {
        (f32::from(a[k]) + (f32::from(b[k]) - f32::from(a[k])) * t).round() as u8
    })
}

/// `colour` scaled by `factor` (lighting), clamped to the 8-bit range.
pub fn scale_colour(colour: Rgb, factor: f64) -> Rgb {
    colour.map(|c| (f64::from(c) * factor).round().clamp(0.0, 255.0) as u8)
}

fn clamp_to(value: i64, limit: u32) -> u32 {
    value.clamp(0, i64::from(limit)) as u32
}

fn too_far(p: DVec3) -> bool {
    p.x.abs() > COORDINATE_LIMIT || p.y.abs() > COORDINATE_LIMIT
}

/// The x-range of pixel centres on row `y` that may lie within `reach` of segment `a`-`b`
/// (a slightly generous bound: the segment's points within `reach` vertically, widened by
/// `reach`).
fn capsule_row_span(a: DVec2, b: DVec2, y: f64, reach: f64) -> Option<(f64, f64)> {
    let dy = b.y - a.y;
    let (t0, t1) = if dy.abs() < 1e-12 {
        if (y - a.y).abs() > reach {
            return None;
        }
        (0.0, 1.0)
    } else {
        let ta = ((y - reach - a.y) / dy).clamp(0.0, 1.0);
        let tb = ((y + reach - a.y) / dy).clamp(0.0, 1.0);
        (ta.min(tb), ta.max(tb))
    };
    let xa = a.x + t0 * (b.x - a.x);
    let xb = a.x + t1 * (b.x - a.x);
    Some((xa.min(xb) - reach, xa.max(xb) + reach))
}

type Fixed = (i64, i64);

fn to_fixed(p: DVec2) -> Fixed {
    (
        (p.x * SUBPIXEL_STEPS).round() as i64,
        (p.y * SUBPIXEL_STEPS).round() as i64,
    )
}

/// Twice the signed area of `(a, b, p)` on the fixed-point grid; positive when `p` lies on the
/// inner side of edge `a -> b` of a positively oriented triangle.
fn edge_function(a: Fixed, b: Fixed, p: Fixed) -> i64 {
    (b.0 - a.0) * (p.1 - a.1) - (b.1 - a.1) * (p.0 - a.0)
}

/// Top-left rule for a positively oriented triangle in y-down pixel space: an edge running
/// up the screen is a left edge, a horizontal edge running right is a top edge.
fn is_top_left(a: Fixed, b: Fixed) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    dy < 0 || (dy == 0 && dx > 0)
}

fn inside_edge(weight: i64, top_left: bool) -> bool {
    weight > 0 || (weight == 0 && top_left)
}

/// Calls `visit(x, y, weights)` for every pixel of a `width` x `height` image whose centre the
/// triangle covers under the top-left rule, row by row; `weights` are the barycentric
/// coordinates of the pixel centre for the corners in the given order. Either winding works;
/// zero-area triangles and corners beyond [`COORDINATE_LIMIT`] visit nothing.
pub fn for_each_covered_pixel(
    width: u32,
    height: u32,
    corners: [DVec2; 3],
    mut visit: impl FnMut(u32, u32, [f64; 3]),
) {
    if corners
        .iter()
        .any(|c| !c.is_finite() || c.x.abs() > COORDINATE_LIMIT || c.y.abs() > COORDINATE_LIMIT)
    {
        return;
    }
    let mut v = corners.map(to_fixed);
    let mut order = [0usize, 1, 2];
    let mut area = edge_function(v[0], v[1], v[2]);
    if area == 0 {
        return;
    }
    if area < 0 {
        v.swap(1, 2);
        order.swap(1, 2);
        area = -area;
    }
    let rules = [
        is_top_left(v[1], v[2]),
        is_top_left(v[2], v[0]),
        is_top_left(v[0], v[1]),
    ];
    let step = SUBPIXEL_STEPS as i64;
    let pixel_range = |lo: i64, hi: i64, limit: u32| {
        // Centres c*step + step/2 within [lo, hi].
        let first = (lo - step / 2).div_euclid(step) + 1;
        let last = (hi - step / 2).div_euclid(step);
        (clamp_to(first.max(0), limit), clamp_to(last + 1, limit))
    };
    let (x0, x1) = pixel_range(
        v.iter().map(|p| p.0).min().unwrap_or(0) - 1,
        v.iter().map(|p| p.0).max().unwrap_or(0),
        width,
    );
    let (y0, y1) = pixel_range(
        v.iter().map(|p| p.1).min().unwrap_or(0) - 1,
        v.iter().map(|p| p.1).max().unwrap_or(0),
        height,
    );
    let area_f = area as f64;
    for y in y0..y1 {
        for x in x0..x1 {
            let p = (
                i64::from(x) * step + step / 2,
                i64::from(y) * step + step / 2,
            );
            let w = [
                edge_function(v[1], v[2], p),
                edge_function(v[2], v[0], p),
                edge_function(v[0], v[1], p),
            ];
            if (0..3).all(|k| inside_edge(w[k], rules[k])) {
                let mut weights = [0.0; 3];
                for k in 0..3 {
                    weights[order[k]] = w[k] as f64 / area_f;
                }
                visit(x, y, weights);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const WHITE: Rgb = [255, 255, 255];
    const RED: Rgb = [255, 0, 0];
    const BLUE: Rgb = [0, 0, 255];

    fn coverage_counts(width: u32, height: u32, triangles: &[[DVec2; 3]]) -> Vec<u32> {
        let mut counts = vec![0; (width * height) as usize];
        for &t in triangles {
            for_each_covered_pixel(width, height, t, |x, y, _| {
                counts[(y * width + x) as usize] += 1
            });
        }
        counts
    }

    #[test]
    fn shared_edges_cover_each_pixel_exactly_once() {
        // A square split on its diagonal (pixel centres lie exactly on it), and a fan of
        // eight triangles around an off-grid centre: every pixel inside is covered once.
        let (a, b, c, d) = (
            DVec2::new(0.0, 0.0),
            DVec2::new(8.0, 0.0),
            DVec2::new(8.0, 8.0),
            DVec2::new(0.0, 8.0),
        );
        let counts = coverage_counts(8, 8, &[[a, b, c], [a, c, d]]);
        assert!(counts.iter().all(|&n| n == 1), "{counts:?}");

        let centre = DVec2::new(4.3, 3.7);
        let ring = [
            a,
            DVec2::new(4.0, 0.0),
            b,
            DVec2::new(8.0, 4.0),
            c,
            DVec2::new(4.0, 8.0),
            d,
            DVec2::new(0.0, 4.0),
        ];
        let fan: Vec<[DVec2; 3]> = (0..8)
            .map(|i| [centre, ring[i], ring[(i + 1) % 8]])
            .collect();
        let counts = coverage_counts(8, 8, &fan);
        assert!(counts.iter().all(|&n| n == 1), "{counts:?}");
    }

    #[test]
    fn barycentric_weights_interpolate_the_corners() {
        let corners = [
            DVec2::new(0.0, 0.0),
            DVec2::new(16.0, 0.0),
            DVec2::new(0.0, 16.0),
        ];
        let mut seen = 0;
        for_each_covered_pixel(16, 16, corners, |x, y, w| {
            seen += 1;
            let p = w[0] * corners[0] + w[1] * corners[1] + w[2] * corners[2];
            assert!((p - DVec2::new(f64::from(x) + 0.5, f64::from(y) + 0.5)).length() < 1e-9);
            assert!((w.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        });
        // Centres strictly inside: x + y <= 14. Those on the hypotenuse (a bottom-right edge) are out.
        assert_eq!(seen, 120);
    }

    #[test]
    fn degenerate_and_offscreen_triangles_draw_nothing() {
        let line = [DVec2::ZERO, DVec2::new(5.0, 5.0), DVec2::new(10.0, 10.0)];
        assert!(coverage_counts(10, 10, &[line]).iter().all(|&n| n == 0));
        let away = [
            DVec2::new(-50.0, -50.0),
            DVec2::new(-40.0, -50.0),
            DVec2::new(-50.0, -40.0),
        ];
        assert!(coverage_counts(10, 10, &[away]).iter().all(|&n| n == 0));
        let huge = [
            DVec2::new(-1e9, 0.0),
            DVec2::new(1e9, 0.0),
            DVec2::new(0.0, 1e9),
        ];
        assert!(coverage_counts(10, 10, &[huge]).iter().all(|&n| n == 0));
    }

    #[test]
    fn nearer_triangle_wins_in_either_drawing_order() {
        let quad = |z: f64| {
            [
                DVec3::new(0.0, 0.0, z),
                DVec3::new(10.0, 0.0, z),
                DVec3::new(0.0, 10.0, z),
            ]
        };
        for near_first in [true, false] {
            let mut image = Image::new(10, 10, WHITE);
            let (first, second) = if near_first {
                ((1.0, RED), (2.0, BLUE))
            } else {
                ((2.0, BLUE), (1.0, RED))
            };
            image.fill_triangle(quad(first.0), |_| first.1);
            image.fill_triangle(quad(second.0), |_| second.1);
            assert_eq!(image.pixel(2, 2), Some(RED));
            assert_eq!(image.depth(2, 2), Some(1.0));
            assert_eq!(image.pixel(9, 9), Some(WHITE));
        }
    }

    #[test]
    fn depth_tested_lines_hide_behind_surfaces() {
        let mut image = Image::new(20, 20, WHITE);
        image.fill_triangle(
            [
                DVec3::new(0.0, 0.0, 1.0),
                DVec3::new(20.0, 0.0, 1.0),
                DVec3::new(0.0, 20.0, 1.0),
            ],
            |_| BLUE,
        );
        let test = DepthTest::NotBehindSurface { bias: 0.01 };
        image.draw_line(
            DVec3::new(2.0, 4.5, 5.0),
            DVec3::new(8.0, 4.5, 5.0),
            1.0,
            RED,
            test,
        );
        assert_eq!(image.pixel(5, 4), Some(BLUE), "behind the surface");
        image.draw_line(
            DVec3::new(2.0, 4.5, 1.0),
            DVec3::new(8.0, 4.5, 1.0),
            1.0,
            RED,
            test,
        );
        assert_eq!(image.pixel(5, 4), Some(RED), "on the surface");
        image.draw_line(
            DVec3::new(2.0, 8.5, 5.0),
            DVec3::new(8.0, 8.5, 5.0),
            1.0,
            RED,
            DepthTest::Off,
        );
        assert_eq!(image.pixel(5, 8), Some(RED), "overlay");
    }

    #[test]
    fn thick_lines_and_discs_cover_their_width() {
        let mut image = Image::new(40, 40, WHITE);
        image.draw_line(
            DVec3::new(5.0, 5.0, 0.0),
            DVec3::new(35.0, 35.0, 0.0),
            4.0,
            RED,
            DepthTest::Off,
        );
        assert_eq!(image.pixel(20, 20), Some(RED));
        assert_eq!(image.pixel(21, 19), Some(RED), "within half the thickness");
        assert_eq!(image.pixel(25, 15), Some(WHITE), "far from the line");
        image.fill_disc(
            DVec3::new(10.0, 30.0, 0.0),
            5.0,
            BLUE,
            Some((RED, 1.5)),
            DepthTest::Off,
        );
        assert_eq!(image.pixel(10, 30), Some(BLUE));
        assert_eq!(image.pixel(12, 33), Some(RED), "rim");
        assert_eq!(image.pixel(10, 37), Some(WHITE), "outside");
    }

    fn flat_layer(width: u32, depth: f64, colour: Rgb) -> Image {
        let mut layer = Image::new(width, 1, [0, 0, 0]);
        let w = f64::from(width);
        layer.fill_triangle(
            [
                DVec3::new(0.0, -1.0, depth),
                DVec3::new(2.0 * w, -1.0, depth),
                DVec3::new(0.0, 2.0 * w, depth),
            ],
            |_| colour,
        );
        layer
    }

    #[test]
    fn layers_blend_only_where_in_front() {
        let mut scene = Image::new(10, 1, WHITE);
        scene.fill_triangle(
            [
                DVec3::new(0.0, -1.0, 5.0),
                DVec3::new(5.0, -1.0, 5.0),
                DVec3::new(0.0, 3.0, 5.0),
            ],
            |_| BLUE,
        );
        let red = flat_layer(10, 1.0, RED);
        scene.blend_layers(&[(&red, 0.5)]);
        assert_eq!(scene.pixel(0, 0), Some([128, 0, 128]));
        assert_eq!(scene.pixel(8, 0), Some([255, 128, 128]));
        let behind = flat_layer(10, 9.0, RED);
        let before = scene.clone();
        scene.blend_layers(&[(&behind, 0.5)]);
        assert_eq!(scene.pixel(0, 0), before.pixel(0, 0));
    }

    #[test]
    fn layers_blend_far_to_near_whatever_their_order() {
        let near_red = flat_layer(4, 1.0, RED);
        let far_blue = flat_layer(4, 2.0, BLUE);
        let mut a = Image::new(4, 1, WHITE);
        a.blend_layers(&[(&near_red, 0.5), (&far_blue, 0.5)]);
        let mut b = Image::new(4, 1, WHITE);
        b.blend_layers(&[(&far_blue, 0.5), (&near_red, 0.5)]);
        assert_eq!(a, b);
        // White, then blue at half, then red at half on top.
        assert_eq!(a.pixel(1, 0), Some([192, 64, 128]));
    }

    #[test]
    fn outline_marks_the_rim_of_the_drawn_area() {
        let mut image = Image::new(10, 10, WHITE);
        image.fill_triangle(
            [
                DVec3::new(2.0, 2.0, 0.0),
                DVec3::new(8.0, 2.0, 0.0),
                DVec3::new(2.0, 8.0, 0.0),
            ],
            |_| RED,
        );
        image.fill_triangle(
            [
                DVec3::new(8.0, 2.0, 0.0),
                DVec3::new(8.0, 8.0, 0.0),
                DVec3::new(2.0, 8.0, 0.0),
            ],
            |_| RED,
        );
        let mask = image.outline_mask(1.0, 1);
        assert!(mask[2 * 10 + 2] && mask[7 * 10 + 7] && mask[5 * 10 + 2]);
        assert!(!mask[5 * 10 + 5] && !mask[3 * 10 + 3] && !mask[0]);
        let thick = image.outline_mask(1.0, 2);
        assert!(thick[3 * 10 + 3] && !thick[5 * 10 + 5]);
        // A step in depth inside the drawn area is a fold.
        image.fill_triangle(
            [
                DVec3::new(5.0, 2.0, -1.0),
                DVec3::new(8.0, 2.0, -1.0),
                DVec3::new(5.0, 8.0, -1.0),
            ],
            |_| RED,
        );
        assert!(image.outline_mask(0.5, 1)[4 * 10 + 4] && !image.outline_mask(5.0, 1)[4 * 10 + 4]);
    }

    #[test]
    fn downsample_averages_blocks() {
        let mut image = Image::new(4, 2, [0, 0, 0]);
        image.fill_rect(0, 0, 1, 2, [255, 255, 255]);
        let small = image.downsample(2);
        assert_eq!((small.width(), small.height()), (2, 1));
        assert_eq!(small.pixel(0, 0), Some([128, 128, 128]));
        assert_eq!(small.pixel(1, 0), Some([0, 0, 0]));
    }

    #[test]
    fn rectangles_clip_and_ignore_reversed_corners() {
        let mut image = Image::new(4, 4, WHITE);
        image.fill_rect(3, 0, 1, 4, RED);
        image.fill_rect(-5, -5, 1, 1, RED);
        image.fill_rect(3, 3, 99, 99, BLUE);
        assert_eq!(image.pixels().iter().filter(|&&p| p == RED).count(), 1);
        assert_eq!(image.pixel(0, 0), Some(RED));
        assert_eq!(image.pixel(3, 3), Some(BLUE));
    }

    #[test]
    fn mixing_rounds_and_clamps() {
        assert_eq!(mix([0, 100, 200], [255, 0, 200], 0.5), [128, 50, 200]);
        assert_eq!(mix([0, 0, 0], [255, 255, 255], 2.0), [255, 255, 255]);
        assert_eq!(scale_colour([200, 100, 0], 1.5), [255, 150, 0]);
    }
}
