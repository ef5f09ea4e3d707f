//! Colour maps: viridis (van der Walt and Smith's perceptually uniform map, as in
//! matplotlib) for distances, its inverse (so tests can read values back from pictures), a
//! categorical palette for objects and plot series, and the labelled colour bar.

use super::font::{draw_text, text_height, text_width};
use super::raster::{Image, Rgb};

/// Viridis at t = 0, 0.1, ..., 1 (matplotlib's table, rounded to 8 bits): dark purple through
/// blue and green to yellow, lightness rising evenly, readable in grey and by most colour-blind
/// readers. Linear between neighbouring stops.
const VIRIDIS_STOPS: [Rgb; 11] = [
    [68, 1, 84],
    [72, 36, 117],
    [65, 68, 135],
    [53, 95, 141],
    [42, 120, 142],
    [33, 145, 140],
    [34, 168, 132],
    [68, 191, 112],
    [122, 209, 81],
    [189, 223, 38],
    [253, 231, 37],
];

/// Farthest (in 8-bit RGB units) a colour may lie from the map to be read back as a value.
#[cfg(test)]
const READ_TOLERANCE: f64 = 24.0;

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

/// The viridis colour of `t` in `[0, 1]`: 0 dark purple, 0.5 teal, 1 yellow, linear between
/// neighbouring stops. Values outside are clamped; NaN is treated as 0.
pub fn viridis(t: f64) -> Rgb {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let position = t * (VIRIDIS_STOPS.len() - 1) as f64;
    let segment = (position.floor() as usize).min(VIRIDIS_STOPS.len() - 2);
    let local = position - segment as f64;
    let (a, b) = (VIRIDIS_STOPS[segment], VIRIDIS_STOPS[segment + 1]);
    std::array::from_fn(|k| {
        (f64::from(a[k]) + (f64::from(b[k]) - f64::from(a[k])) * local).round() as u8
    })
}

/// The inverse of [`viridis`]: the `t` in `[0, 1]` whose colour is nearest to `colour`, or
/// `None` when `colour` is farther than a quantisation tolerance from every viridis colour
/// (a background, outline, label or faded pixel). For tests that read pictures back.
#[cfg(test)]
pub fn value_of_colour(colour: Rgb) -> Option<f64> {
    let c = colour.map(f64::from);
    let mut best: Option<(f64, f64)> = None; // (distance, t)
    for segment in 0..VIRIDIS_STOPS.len() - 1 {
        let a = VIRIDIS_STOPS[segment].map(f64::from);
        let b = VIRIDIS_STOPS[segment + 1].map(f64::from);
        let ab: [f64; 3] = std::array::from_fn(|k| b[k] - a[k]);
        let ac: [f64; 3] = std::array::from_fn(|k| c[k] - a[k]);
        let along = (dot(ac, ab) / dot(ab, ab)).clamp(0.0, 1.0);
        let off: [f64; 3] = std::array::from_fn(|k| ac[k] - along * ab[k]);
        let distance = dot(off, off).sqrt();
        let t = (segment as f64 + along) / (VIRIDIS_STOPS.len() - 1) as f64;
        if best.is_none_or(|(d, _)| distance < d) {
            best = Some((distance, t));
        }
    }
    best.filter(|&(d, _)| d <= READ_TOLERANCE).map(|(_, t)| t)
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

/// A vertical colour bar: the map's dark end at the bottom for 0, its light end at the top for
/// `max`, with five ticks labelled in the data's unit and in percent of a reference length
/// (the mesh's bounding box diagonal), as in the paper's Figure 11(d). Percentages have at
/// least [`PERCENT_DECIMALS`] decimals, as the demo's tables print them, so the top label
/// reads as the table's figure the range was taken from.
#[derive(Debug, Clone, PartialEq)]
pub struct ColourBar<'a> {
    pub range: ColourRange<'a>,
    /// Text scale (see [`super::font`]).
    pub text_scale: u32,
}

/// What a heat map's colours stand for: 0 to `max` in `unit_label`, also shown in percent of
/// `diagonal` (the length that 100% stands for, e.g. a mesh's bounding box diagonal).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ColourRange<'a> {
    pub max: f64,
    pub unit_label: &'a str,
    pub diagonal: f64,
}

const BAR_TICKS: u32 = 5;
/// Fewest decimals of the bar's percent labels (the demo's tables print 3).
pub const PERCENT_DECIMALS: usize = 3;
const LABEL_GAP: u32 = 4;
const TEXT_COLOUR: Rgb = [40, 40, 40];

impl ColourBar<'_> {
    fn labels(&self) -> Vec<(String, String)> {
        let ColourRange { max, diagonal, .. } = self.range;
        let value_decimals = decimals_for(max);
        let percent_max = 100.0 * max / diagonal;
        let percent_decimals = decimals_for(percent_max).max(PERCENT_DECIMALS);
        (0..BAR_TICKS)
            .map(|k| {
                let fraction = f64::from(k) / f64::from(BAR_TICKS - 1);
                let value = fraction * max;
                (
                    format!("{value:.value_decimals$}"),
                    format!("{:.percent_decimals$}%", fraction * percent_max),
                )
            })
            .collect()
    }

    fn headers(&self) -> (String, &'static str) {
        (format!("({})", self.range.unit_label), "(% diag)")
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
            image.fill_rect(left, top + row, left + w, top + row + 1, viridis(t));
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
    fn viridis_runs_purple_teal_yellow() {
        assert_eq!(viridis(0.0), [68, 1, 84]);
        assert_eq!(viridis(0.5), [33, 145, 140]);
        assert_eq!(viridis(1.0), [253, 231, 37]);
        assert_eq!(viridis(0.05), [70, 19, 101]);
        assert_eq!(viridis(-3.0), viridis(0.0));
        assert_eq!(viridis(7.0), viridis(1.0));
        assert_eq!(viridis(f64::NAN), viridis(0.0));
    }

    #[test]
    fn viridis_gets_lighter_all_the_way_up() {
        // Relative luminance (Rec. 709 weights on linearised sRGB) rises at every step, so a
        // larger value always reads lighter, also in grey.
        let linear = |c: u8| {
            let c = f64::from(c) / 255.0;
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        };
        let luminance =
            |[r, g, b]: Rgb| 0.2126 * linear(r) + 0.7152 * linear(g) + 0.0722 * linear(b);
        let steps: Vec<f64> = (0..=100)
            .map(|k| luminance(viridis(f64::from(k) / 100.0)))
            .collect();
        for pair in steps.windows(2) {
            assert!(pair[1] > pair[0], "{pair:?}");
        }
    }

    #[test]
    fn value_of_colour_inverts_viridis() {
        for k in 0..=1000 {
            let t = f64::from(k) / 1000.0;
            let back = value_of_colour(viridis(t)).unwrap();
            // Rounding to 8 bits moves a colour by under one unit; the shortest segment is
            // about 27 units long and spans 1/10.
            assert!((back - t).abs() <= 0.004, "{t} -> {back}");
        }
        assert_eq!(value_of_colour([248, 248, 246]), None, "background");
        assert_eq!(value_of_colour([40, 40, 40]), None, "text");
        assert_eq!(value_of_colour([225, 25, 25]), None, "red");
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
    fn colour_bar_ends_are_the_map_ends_and_label_the_range() {
        let bar = ColourBar {
            range: ColourRange {
                max: 0.6,
                unit_label: "dm",
                diagonal: 20.0,
            },
            text_scale: 1,
        };
        let mut image = Image::new(bar.total_width(10) + 20, 120, [255, 255, 255]);
        bar.draw(&mut image, 5, 20, 10, 90);
        assert_eq!(
            image.pixel(10, 20),
            Some(viridis(1.0)),
            "top is the maximum"
        );
        assert_eq!(image.pixel(10, 109), Some(viridis(0.0)), "bottom is zero");
        // Row 45 of 90 from the top: t = 1 - 45/89.
        let middle = image.pixel(10, 65).and_then(value_of_colour).unwrap();
        assert!((middle - (1.0 - 45.0 / 89.0)).abs() < 0.005, "{middle}");
        let labels: Vec<(&str, &str)> = vec![
            ("0.000", "0.000%"),
            ("0.150", "0.750%"),
            ("0.300", "1.500%"),
            ("0.450", "2.250%"),
            ("0.600", "3.000%"),
        ];
        let expected: Vec<(String, String)> = labels
            .iter()
            .map(|(a, b)| (a.to_string(), b.to_string()))
            .collect();
        assert_eq!(bar.labels(), expected);
    }
}
