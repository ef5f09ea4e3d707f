//! Colour maps: the blue-to-red rainbow of the paper's Figure 11(d) for distances, its
//! inverse (so tests can read values back from pictures), a categorical palette for
//! objects and plot series, and the labelled colour bar.

use super::font::{draw_text, text_height, text_width};
use super::raster::{Image, Rgb};

/// The rainbow's stops, evenly spaced: blue, cyan, green, yellow, red.
const RAINBOW_STOPS: [Rgb; 5] = [
    [0, 0, 255],
    [0, 255, 255],
    [0, 255, 0],
    [255, 255, 0],
    [255, 0, 0],
];

/// Farthest (in 8-bit RGB units) a colour may lie from the rainbow to be read back as a value.
#[cfg(test)]
const RAINBOW_READ_TOLERANCE: f64 = 24.0;

/// Distinct colours for categories (the common "tab10" set), in order.
const CATEGORICAL: [Rgb; 10] = [
    [31, 119, 180],
    [255, 127, 14],
    [44, 160, 44],
    [214, 39, 40],
    [148, 103, 189],
    [140, 86, 75],
    [227, 119, 194],
    [127, 127, 127],
    [188, 189, 34],
    [23, 190, 207],
];

/// The rainbow colour of `t` in `[0, 1]`: 0 is blue, then cyan, green, yellow, 1 is red,
/// linear between neighbouring stops. Values outside are clamped; NaN is treated as 0.
pub fn rainbow(t: f64) -> Rgb {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let position = t * (RAINBOW_STOPS.len() - 1) as f64;
    let segment = (position.floor() as usize).min(RAINBOW_STOPS.len() - 2);
    let local = position - segment as f64;
    let (a, b) = (RAINBOW_STOPS[segment], RAINBOW_STOPS[segment + 1]);
    std::array::from_fn(|k| {
        (f64::from(a[k]) + (f64::from(b[k]) - f64::from(a[k])) * local).round() as u8
    })
}

/// The inverse of [`rainbow`]: the `t` in `[0, 1]` whose rainbow colour is nearest to
/// `colour`, or `None` when `colour` is farther than a quantisation tolerance from every
/// rainbow colour (a background, outline or label pixel). For tests that read pictures back.
#[cfg(test)]
pub fn value_of_colour(colour: Rgb) -> Option<f64> {
    let c = colour.map(f64::from);
    let mut best: Option<(f64, f64)> = None; // (distance, t)
    for segment in 0..RAINBOW_STOPS.len() - 1 {
        let a = RAINBOW_STOPS[segment].map(f64::from);
        let b = RAINBOW_STOPS[segment + 1].map(f64::from);
        let ab: [f64; 3] = std::array::from_fn(|k| b[k] - a[k]);
        let ac: [f64; 3] = std::array::from_fn(|k| c[k] - a[k]);
        let along = (dot(ac, ab) / dot(ab, ab)).clamp(0.0, 1.0);
        let off: [f64; 3] = std::array::from_fn(|k| ac[k] - along * ab[k]);
        let distance = dot(off, off).sqrt();
        let t = (segment as f64 + along) / (RAINBOW_STOPS.len() - 1) as f64;
        if best.is_none_or(|(d, _)| distance < d) {
            best = Some((distance, t));
        }
    }
    best.filter(|&(d, _)| d <= RAINBOW_READ_TOLERANCE)
        .map(|(_, t)| t)
}

#[cfg(test)]
fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The `index`-th categorical colour (repeats after ten).
pub fn categorical(index: usize) -> Rgb {
    CATEGORICAL[index % CATEGORICAL.len()]
}

/// Number of decimals that shows `max` with three significant digits (0 to 6).
pub fn decimals_for(max: f64) -> usize {
    if !(max.is_finite() && max > 0.0) {
        return 2;
    }
    (2 - max.log10().floor() as i64).clamp(0, 6) as usize
}

/// A vertical colour bar: blue at the bottom for 0, red at the top for `max`, with five ticks
/// labelled in the data's unit and in percent of a reference length (the mesh's bounding
/// box diagonal), as in the paper's Figure 11(d).
#[derive(Debug, Clone, PartialEq)]
pub struct ColourBar<'a> {
    pub max: f64,
    pub unit_label: &'a str,
    /// The length that 100% stands for; values are also shown as `value / diagonal` in %.
    pub diagonal: f64,
    /// Text scale (see [`super::font`]).
    pub text_scale: u32,
}

const BAR_TICKS: u32 = 5;
const LABEL_GAP: u32 = 4;
const TEXT_COLOUR: Rgb = [40, 40, 40];

impl ColourBar<'_> {
    fn labels(&self) -> Vec<(String, String)> {
        let value_decimals = decimals_for(self.max);
        let percent_max = 100.0 * self.max / self.diagonal;
        let percent_decimals = decimals_for(percent_max);
        (0..BAR_TICKS)
            .map(|k| {
                let fraction = f64::from(k) / f64::from(BAR_TICKS - 1);
                let value = fraction * self.max;
                (
                    format!("{value:.value_decimals$}"),
                    format!("{:.percent_decimals$}%", fraction * percent_max),
                )
            })
            .collect()
    }

    fn headers(&self) -> (String, &'static str) {
        (format!("({})", self.unit_label), "(% diag)")
    }

    fn column_widths(&self) -> (u32, u32) {
        let s = self.text_scale;
        let labels = self.labels();
        let (unit_header, percent_header) = self.headers();
        let values = labels
            .iter()
            .map(|l| text_width(&l.0, s))
            .chain([text_width(&unit_header, s)])
            .max()
            .unwrap_or(0);
        let percents = labels
            .iter()
            .map(|l| text_width(&l.1, s))
            .chain([text_width(percent_header, s)])
            .max()
            .unwrap_or(0);
        (values, percents)
    }

    /// Width in pixels the bar with its labels takes for a bar `bar_width` wide.
    pub fn total_width(&self, bar_width: u32) -> u32 {
        let (values, percents) = self.column_widths();
        bar_width + 5 * LABEL_GAP * self.text_scale + values + percents
    }

    /// Draws the bar `bar_width` x `bar_height` pixels with its top-left corner at
    /// `(left, top)`, tick labels to its right and the column headers above it (the headers
    /// take `text_height + gap` pixels above `top`).
    pub fn draw(&self, image: &mut Image, left: i64, top: i64, bar_width: u32, bar_height: u32) {
        let (w, h) = (i64::from(bar_width), i64::from(bar_height));
        for row in 0..h {
            let t = 1.0 - row as f64 / (h - 1).max(1) as f64;
            image.fill_rect(left, top + row, left + w, top + row + 1, rainbow(t));
        }
        image.stroke_rect(left - 1, top - 1, left + w + 1, top + h + 1, TEXT_COLOUR);
        let s = self.text_scale;
        let gap = i64::from(LABEL_GAP * s);
        let (values_width, percents_width) = self.column_widths();
        let value_right = left + w + 2 * gap + i64::from(values_width);
        let percent_right = value_right + 3 * gap + i64::from(percents_width);
        let half_text = i64::from(text_height(s)) / 2;
        for (k, (value, percent)) in self.labels().iter().enumerate() {
            let y = top + h - 1 - (k as i64 * (h - 1)) / i64::from(BAR_TICKS - 1);
            image.fill_rect(left + w, y, left + w + gap, y + 1, TEXT_COLOUR);
            let text_top = y - half_text + i64::from(s);
            draw_text(
                image,
                value_right - i64::from(text_width(value, s)),
                text_top,
                value,
                s,
                TEXT_COLOUR,
            );
            draw_text(
                image,
                percent_right - i64::from(text_width(percent, s)),
                text_top,
                percent,
                s,
                TEXT_COLOUR,
            );
        }
        let (unit_header, percent_header) = self.headers();
        let header_top = top - i64::from(text_height(s)) - 2 * gap;
        draw_text(
            image,
            value_right - i64::from(text_width(&unit_header, s)),
            header_top,
            &unit_header,
            s,
            TEXT_COLOUR,
        );
        draw_text(
            image,
            percent_right - i64::from(text_width(percent_header, s)),
            header_top,
            percent_header,
            s,
            TEXT_COLOUR,
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rainbow_runs_blue_cyan_green_yellow_red() {
        assert_eq!(rainbow(0.0), [0, 0, 255]);
        assert_eq!(rainbow(0.25), [0, 255, 255]);
        assert_eq!(rainbow(0.5), [0, 255, 0]);
        assert_eq!(rainbow(0.75), [255, 255, 0]);
        assert_eq!(rainbow(1.0), [255, 0, 0]);
        assert_eq!(rainbow(0.125), [0, 128, 255]);
        assert_eq!(rainbow(-3.0), rainbow(0.0));
        assert_eq!(rainbow(7.0), rainbow(1.0));
        assert_eq!(rainbow(f64::NAN), rainbow(0.0));
    }

    #[test]
    fn value_of_colour_inverts_the_rainbow() {
        for k in 0..=1000 {
            let t = f64::from(k) / 1000.0;
            let back = value_of_colour(rainbow(t)).unwrap();
            // Rounding to 8 bits moves one channel by at most half a step; a segment spans 1/4.
            assert!(
                (back - t).abs() <= 0.5 / 255.0 / 4.0 + 1e-9,
                "{t} -> {back}"
            );
        }
        assert_eq!(value_of_colour([255, 255, 255]), None);
        assert_eq!(value_of_colour([40, 40, 40]), None);
    }

    #[test]
    fn categorical_colours_differ_and_repeat() {
        for i in 0..10 {
            for j in 0..i {
                assert_ne!(categorical(i), categorical(j));
            }
        }
        assert_eq!(categorical(13), categorical(3));
    }

    #[test]
    fn decimals_give_three_significant_digits() {
        assert_eq!(decimals_for(0.85), 3);
        assert_eq!(decimals_for(8.5), 2);
        assert_eq!(decimals_for(120.0), 0);
        assert_eq!(decimals_for(0.0), 2);
    }

    #[test]
    fn colour_bar_ends_are_the_rainbow_ends() {
        let bar = ColourBar {
            max: 0.6,
            unit_label: "dm",
            diagonal: 20.0,
            text_scale: 1,
        };
        let mut image = Image::new(bar.total_width(10) + 20, 120, [255, 255, 255]);
        bar.draw(&mut image, 5, 20, 10, 90);
        assert_eq!(
            image.pixel(10, 20),
            Some(rainbow(1.0)),
            "top is the maximum"
        );
        assert_eq!(image.pixel(10, 109), Some(rainbow(0.0)), "bottom is zero");
        assert_eq!(
            image
                .pixel(10, 65)
                .and_then(value_of_colour)
                .map(|t| (t * 100.0).round()),
            Some(49.0)
        );
        let labels: Vec<(&str, &str)> = vec![
            ("0.000", "0.00%"),
            ("0.150", "0.75%"),
            ("0.300", "1.50%"),
            ("0.450", "2.25%"),
            ("0.600", "3.00%"),
        ];
        let expected: Vec<(String, String)> = labels
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect();
        assert_eq!(bar.labels(), expected);
    }
}
