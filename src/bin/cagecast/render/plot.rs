//! Line plots like the paper's Figure 12 (fit error against cage density, one line per
//! density parameter): axes with "nice" ticks and grid, axis labels, a title, and a legend,
//! each series in its own categorical colour with markers, all in the built-in font.

use glam::DVec3;

use super::colormap::categorical;
use super::font::{draw_text, draw_text_vertical, scale_for_height, text_height, text_width};
use super::raster::{DepthTest, Image, Rgb};
use super::scenes::BACKGROUND;

const INK: Rgb = [35, 35, 35];
const GRID: Rgb = [225, 225, 225];
const PLOT_FILL: Rgb = [255, 255, 255];
/// Aim for about this many tick intervals per axis.
const TARGET_TICKS: f64 = 5.0;

/// A range of data values with its ticks.
#[derive(Debug, Clone, PartialEq)]
struct Axis {
    lo: f64,
    hi: f64,
    ticks: Vec<f64>,
    decimals: usize,
}

/// A step of 1, 2 or 5 times a power of ten near `raw`.
fn nice_step(raw: f64) -> f64 {
    let power = 10f64.powf(raw.log10().floor());
    let fraction = raw / power;
    let nice = if fraction < 1.5 {
        1.0
    } else if fraction < 3.0 {
        2.0
    } else if fraction < 7.0 {
        5.0
    } else {
        10.0
    };
    nice * power
}

impl Axis {
    /// An axis covering `[min, max]` rounded out to whole ticks; an empty or single-valued
    /// range is widened so the axis always has extent.
    fn covering(min: f64, max: f64) -> Axis {
        let (min, max) = if !(min.is_finite() && max.is_finite()) {
            (0.0, 1.0)
        } else if max - min <= f64::EPSILON * max.abs().max(1.0) {
            let pad = (0.1 * min.abs()).max(0.5);
            (min - pad, max + pad)
        } else {
            (min, max)
        };
        let step = nice_step((max - min) / TARGET_TICKS);
        let first = (min / step + 1e-9).floor() as i64;
        let last = (max / step - 1e-9).ceil() as i64;
        let ticks: Vec<f64> = (first..=last).map(|k| k as f64 * step).collect();
        let decimals = (-step.log10().floor()).max(0.0) as usize;
        Axis {
            lo: first as f64 * step,
            hi: last as f64 * step,
            ticks,
            decimals,
        }
    }

    /// Where `value` falls between `start` (at `lo`) and `end` (at `hi`) pixels.
    fn to_pixel(&self, value: f64, start: f64, end: f64) -> f64 {
        start + (value - self.lo) / (self.hi - self.lo) * (end - start)
    }

    fn label(&self, value: f64) -> String {
        let decimals = self.decimals;
        let text = format!("{value:.decimals$}");
        // "-0.0" reads as a glitch on an axis.
        if text
            .trim_start_matches('-')
            .chars()
            .all(|c| c == '0' || c == '.')
        {
            text.trim_start_matches('-').to_string()
        } else {
            text
        }
    }
}

/// A line plot of `series` (label, points), `width` x `height` pixels (clamped to the
/// accepted picture sizes). Non-finite points are left out; points of a series are joined
/// in the given order. Axes cover all points, rounded out to ticks.
pub fn line_plot<S: AsRef<str>>(
    series: &[(S, Vec<(f64, f64)>)],
    x_label: &str,
    y_label: &str,
    title: &str,
    width: u32,
    height: u32,
) -> Image {
    let width = width.clamp(super::MIN_SIDE, super::MAX_SIDE);
    let height = height.clamp(super::MIN_SIDE, super::MAX_SIDE);
    let finite: Vec<(&str, Vec<(f64, f64)>)> = series
        .iter()
        .map(|(label, points)| {
            (
                label.as_ref(),
                points
                    .iter()
                    .copied()
                    .filter(|(x, y)| x.is_finite() && y.is_finite())
                    .collect(),
            )
        })
        .collect();
    let all = finite.iter().flat_map(|(_, p)| p.iter().copied());
    let (x_min, x_max, y_min, y_max) = all.fold(
        (
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ),
        |(a, b, c, d), (x, y)| (a.min(x), b.max(x), c.min(y), d.max(y)),
    );
    let (x_axis, y_axis) = (Axis::covering(x_min, x_max), Axis::covering(y_min, y_max));

    let s = scale_for_height(height.min(width) * 5 / 4);
    let line = text_height(s);
    let pad = i64::from(8 * s);
    let y_tick_width = y_axis
        .ticks
        .iter()
        .map(|&t| text_width(&y_axis.label(t), s))
        .max()
        .unwrap_or(0);
    let left = pad + i64::from(line) + pad + i64::from(y_tick_width) + pad;
    let right = i64::from(width) - 2 * pad;
    let top = pad + i64::from(line) + 2 * pad;
    let bottom = i64::from(height) - (pad + i64::from(line) + pad + i64::from(line) + pad);

    let mut image = Image::new(width, height, BACKGROUND);
    draw_text(
        &mut image,
        (i64::from(width) - i64::from(text_width(title, s))) / 2,
        pad,
        title,
        s,
        INK,
    );
    if right - left < 8 || bottom - top < 8 {
        return image;
    }
    image.fill_rect(left, top, right, bottom, PLOT_FILL);
    let px = |x: f64| x_axis.to_pixel(x, left as f64, (right - 1) as f64);
    let py = |y: f64| y_axis.to_pixel(y, (bottom - 1) as f64, top as f64);
    draw_grid_and_ticks(
        &mut image,
        &x_axis,
        &y_axis,
        (left, top, right, bottom),
        s,
        &px,
        &py,
    );
    image.stroke_rect(left, top, right, bottom, INK);

    let x_label_left = (left + right - i64::from(text_width(x_label, s))) / 2;
    draw_text(
        &mut image,
        x_label_left,
        i64::from(height) - pad - i64::from(line),
        x_label,
        s,
        INK,
    );
    let y_label_top = (top + bottom - i64::from(text_width(y_label, s))) / 2;
    draw_text_vertical(&mut image, pad, y_label_top, y_label, s, INK);

    for (k, (_, points)) in finite.iter().enumerate() {
        let colour = categorical(k);
        let screen: Vec<DVec3> = points
            .iter()
            .map(|&(x, y)| DVec3::new(px(x) + 0.5, py(y) + 0.5, 0.0))
            .collect();
        for pair in screen.windows(2) {
            image.draw_line(pair[0], pair[1], 2.0 * f64::from(s), colour, DepthTest::Off);
        }
        for &p in &screen {
            image.fill_disc(
                p,
                3.0 * f64::from(s),
                colour,
                Some((PLOT_FILL, 0.8 * f64::from(s))),
                DepthTest::Off,
            );
        }
    }
    let drawn: Vec<Vec<DVec3>> = finite
        .iter()
        .map(|(_, points)| {
            points
                .iter()
                .map(|&(x, y)| DVec3::new(px(x), py(y), 0.0))
                .collect()
        })
        .collect();
    draw_legend(&mut image, &finite, (left, top, right, bottom), &drawn, s);
    image
}

fn draw_grid_and_ticks(
    image: &mut Image,
    x_axis: &Axis,
    y_axis: &Axis,
    (left, top, right, bottom): (i64, i64, i64, i64),
    s: u32,
    px: &dyn Fn(f64) -> f64,
    py: &dyn Fn(f64) -> f64,
) {
    let tick = i64::from(4 * s);
    let line = i64::from(text_height(s));
    for &t in &x_axis.ticks {
        let x = px(t).round() as i64;
        image.fill_rect(x, top, x + 1, bottom, GRID);
        image.fill_rect(x, bottom, x + 1, bottom + tick, INK);
        let label = x_axis.label(t);
        draw_text(
            image,
            x - i64::from(text_width(&label, s)) / 2,
            bottom + tick + i64::from(2 * s),
            &label,
            s,
            INK,
        );
    }
    for &t in &y_axis.ticks {
        let y = py(t).round() as i64;
        image.fill_rect(left, y, right, y + 1, GRID);
        image.fill_rect(left - tick, y, left, y + 1, INK);
        let label = y_axis.label(t);
        draw_text(
            image,
            left - tick - i64::from(2 * s) - i64::from(text_width(&label, s)),
            y - line / 2 + i64::from(s),
            &label,
            s,
            INK,
        );
    }
}

/// Points sampled every few pixels along the polyline through `points`, to test what a
/// box would hide.
fn along_lines(points: &[DVec3], spacing: f64) -> Vec<DVec3> {
    let mut samples: Vec<DVec3> = points.to_vec();
    for pair in points.windows(2) {
        let steps = ((pair[1] - pair[0]).length() / spacing).ceil().max(1.0) as usize;
        samples.extend((1..steps).map(|k| pair[0].lerp(pair[1], k as f64 / steps as f64)));
    }
    samples
}

/// Of the plot's four inner corners, where a `width` x `height` box covers the fewest
/// `samples` (ties go to top-right, top-left, bottom-right, bottom-left, in that order): the
/// box's top-left corner.
fn legend_corner(
    (left, top, right, bottom): (i64, i64, i64, i64),
    (width, height): (i64, i64),
    inset: i64,
    samples: &[DVec3],
) -> (i64, i64) {
    let (x_right, x_left) = (right - width - inset, left + inset);
    let (y_top, y_bottom) = (top + inset, bottom - height - inset);
    let candidates = [
        (x_right, y_top),
        (x_left, y_top),
        (x_right, y_bottom),
        (x_left, y_bottom),
    ];
    let covered = |&(x0, y0): &(i64, i64)| {
        let (x0, y0, x1, y1) = (
            x0 as f64,
            y0 as f64,
            (x0 + width) as f64,
            (y0 + height) as f64,
        );
        samples
            .iter()
            .filter(|p| p.x >= x0 && p.x <= x1 && p.y >= y0 && p.y <= y1)
            .count()
    };
    // min_by_key keeps the first of equal minima, so the order above breaks ties.
    candidates
        .into_iter()
        .min_by_key(covered)
        .unwrap_or((x_right, y_top))
}

/// The legend box, a line sample and the label per series, in the inner corner of the plot
/// area that hides the least of the `drawn` lines (screen positions of each series' points).
fn draw_legend(
    image: &mut Image,
    series: &[(&str, Vec<(f64, f64)>)],
    area: (i64, i64, i64, i64),
    drawn: &[Vec<DVec3>],
    s: u32,
) {
    if series.is_empty() {
        return;
    }
    let s64 = i64::from(s);
    let row = i64::from(text_height(s)) + 4 * s64;
    let sample = 18 * s64;
    let label_width = series
        .iter()
        .map(|(l, _)| i64::from(text_width(l, s)))
        .max()
        .unwrap_or(0);
    let (box_w, box_h) = (
        sample + label_width + 12 * s64,
        row * series.len() as i64 + 4 * s64,
    );
    let samples: Vec<DVec3> = drawn
        .iter()
        .flat_map(|line| along_lines(line, f64::from(s)))
        .collect();
    let (x0, y0) = legend_corner(area, (box_w, box_h), 6 * s64, &samples);
    image.fill_rect(x0, y0, x0 + box_w, y0 + box_h, PLOT_FILL);
    image.stroke_rect(x0, y0, x0 + box_w, y0 + box_h, [160, 160, 160]);
    for (k, (label, _)) in series.iter().enumerate() {
        let colour = categorical(k);
        let y = y0 + 4 * s64 + k as i64 * row;
        let mid = (y + i64::from(text_height(s)) / 2) as f64;
        let (a, b) = (
            DVec3::new((x0 + 4 * s64) as f64, mid, 0.0),
            DVec3::new((x0 + 4 * s64 + sample) as f64, mid, 0.0),
        );
        image.draw_line(a, b, 2.0 * f64::from(s), colour, DepthTest::Off);
        image.fill_disc(
            (a + b) * 0.5,
            3.0 * f64::from(s),
            colour,
            Some((PLOT_FILL, 0.8 * f64::from(s))),
            DepthTest::Off,
        );
        draw_text(image, x0 + 8 * s64 + sample, y, label, s, INK);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn count(image: &Image, colour: Rgb) -> usize {
        image.pixels().iter().filter(|&&p| p == colour).count()
    }

    #[test]
    fn nice_steps_are_one_two_five() {
        assert_eq!(nice_step(0.23), 0.2);
        assert_eq!(nice_step(4.0), 5.0);
        assert_eq!(nice_step(0.011), 0.01);
        assert_eq!(nice_step(80.0), 100.0);
    }

    #[test]
    fn axes_round_out_to_ticks() {
        let axis = Axis::covering(0.013, 0.087);
        assert_eq!((axis.lo, axis.hi), (0.01, 0.09));
        assert_eq!(axis.ticks.len(), 9);
        assert_eq!(axis.label(0.02), "0.02");
        let flat = Axis::covering(3.0, 3.0);
        assert!(flat.lo < 3.0 && flat.hi > 3.0);
        assert_eq!(Axis::covering(f64::INFINITY, f64::NEG_INFINITY).lo, 0.0);
        assert_eq!(Axis::covering(-1.0, 1.0).label(-0.0), "0.0");
    }

    #[test]
    fn each_series_gets_its_own_colour_and_a_legend() {
        let series = vec![
            ("d_c", vec![(4.0, 0.9), (8.0, 0.5), (16.0, 0.4)]),
            ("d_b", vec![(2.0, 0.8), (8.0, 0.45), (16.0, f64::NAN)]),
        ];
        let image = line_plot(&series, "density", "error (%)", "Fit error", 480, 320);
        assert_eq!((image.width(), image.height()), (480, 320));
        assert!(count(&image, categorical(0)) > 100);
        assert!(count(&image, categorical(1)) > 100);
        assert!(count(&image, INK) > 500, "axes, ticks and text");
        assert_eq!(
            image,
            line_plot(&series, "density", "error (%)", "Fit error", 480, 320)
        );
    }

    #[test]
    fn the_legend_moves_off_the_data() {
        let area = (0, 0, 400, 300);
        let box_size = (100, 50);
        // Nothing drawn: top-right.
        assert_eq!(legend_corner(area, box_size, 5, &[]), (295, 5));
        // A line rising to the top-right corner pushes the legend to the top-left.
        let rising = along_lines(
            &[DVec3::new(0.0, 300.0, 0.0), DVec3::new(400.0, 0.0, 0.0)],
            1.0,
        );
        assert_eq!(legend_corner(area, box_size, 5, &rising), (5, 5));
        // A peak under both top corners' boxes too: a bottom corner is freer.
        let mut busy = rising.clone();
        busy.extend(along_lines(
            &[DVec3::new(0.0, 0.0, 0.0), DVec3::new(110.0, 40.0, 0.0)],
            1.0,
        ));
        let (_, y) = legend_corner(area, box_size, 5, &busy);
        assert_eq!(y, 300 - 50 - 5);
    }

    #[test]
    fn empty_and_tiny_plots_do_not_fail() {
        let none: Vec<(&str, Vec<(f64, f64)>)> = Vec::new();
        let image = line_plot(&none, "x", "y", "nothing", 200, 150);
        assert_eq!((image.width(), image.height()), (200, 150));
        let tiny = line_plot(&[("a", vec![(0.0, 0.0)])], "x", "y", "t", 1, 1);
        assert_eq!((tiny.width(), tiny.height()), (32, 32));
    }
}
