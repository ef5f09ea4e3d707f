//! A key to a picture's colours: a title, then one row per entry, a colour sample (a square
//! for a surface's colour, a disc for marked points) and its label, in as many columns as the
//! height needs.

use super::font::{draw_text, scale_for_height, text_height, text_width};
use super::raster::{Image, Rgb};
use super::scenes::BACKGROUND;
use glam::DVec3;

const TEXT: Rgb = [40, 40, 40];
const RIM: Rgb = [60, 60, 60];

/// How an entry's colour is shown.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sample {
    /// A filled square: a surface's colour.
    Square(Rgb),
    /// A filled disc: the colour of marked points.
    Disc(Rgb),
}

/// One row of a legend.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Entry {
    pub sample: Sample,
    pub label: String,
}

/// The legend's geometry at a text scale: row pitch, sample side, gaps.
struct Layout {
    scale: u32,
    row: u32,
    sample: u32,
    gap: u32,
}

impl Layout {
    fn new(scale: u32) -> Layout {
        Layout {
            scale,
            row: text_height(scale) + 5 * scale,
            sample: text_height(scale),
            gap: 5 * scale,
        }
    }

    /// Width of a column whose longest label is `label_width` pixels.
    fn column_width(&self, label_width: u32) -> u32 {
        self.sample + self.gap + label_width + 2 * self.gap
    }
}

/// The legend `title` over `entries`, `height` pixels tall (text sized for that height, as
/// the pictures beside it), as narrow as its columns allow but at least `min_width` pixels
/// wide (so pictures whose labels vary keep one size). Entries that do not fit in one column
/// continue in the next.
pub fn legend(title: &str, entries: &[Entry], min_width: u32, height: u32) -> Image {
    let (layout, columns, widths) = arrange(entries, height);
    let width = natural_width(&layout, title, &widths).max(min_width);
    let mut image = Image::new(width, height.max(super::MIN_SIDE), BACKGROUND);
    draw_text(
        &mut image,
        i64::from(layout.gap),
        i64::from(layout.gap),
        title,
        layout.scale,
        TEXT,
    );
    let top = layout.gap + layout.row;
    let mut left = layout.gap;
    for (column, column_width) in columns.iter().zip(&widths) {
        for (k, entry) in column.iter().enumerate() {
            let y = top + k as u32 * layout.row;
            draw_entry(&mut image, &layout, (left, y), entry);
        }
        left += column_width;
    }
    image
}

/// The width [`legend`] gives `title` and `entries` at `height` with no minimum.
pub fn legend_width(title: &str, entries: &[Entry], height: u32) -> u32 {
    let (layout, _, widths) = arrange(entries, height);
    natural_width(&layout, title, &widths)
}

/// The layout for `height`, the entries split into columns, and each column's width.
fn arrange(entries: &[Entry], height: u32) -> (Layout, Vec<&[Entry]>, Vec<u32>) {
    let layout = Layout::new(scale_for_height(height).max(1));
    let top = layout.gap + layout.row;
    let per_column = ((height.saturating_sub(top + layout.gap)) / layout.row).max(1) as usize;
    let columns: Vec<&[Entry]> = entries.chunks(per_column).collect();
    let widths = columns
        .iter()
        .map(|column| {
            let widest = column
                .iter()
                .map(|e| text_width(&e.label, layout.scale))
                .max()
                .unwrap_or(0);
            layout.column_width(widest)
        })
        .collect();
    (layout, columns, widths)
}

fn natural_width(layout: &Layout, title: &str, widths: &[u32]) -> u32 {
    (widths.iter().sum::<u32>() + layout.gap)
        .max(text_width(title, layout.scale) + 2 * layout.gap)
        .max(super::MIN_SIDE)
}

fn draw_entry(image: &mut Image, layout: &Layout, (left, top): (u32, u32), entry: &Entry) {
    let (x, y, side) = (i64::from(left), i64::from(top), i64::from(layout.sample));
    match entry.sample {
        Sample::Square(colour) => {
            image.fill_rect(x, y, x + side, y + side, colour);
            image.stroke_rect(x, y, x + side, y + side, RIM);
        }
        Sample::Disc(colour) => {
            let centre = DVec3::new(
                x as f64 + side as f64 / 2.0,
                y as f64 + side as f64 / 2.0,
                0.0,
            );
            let radius = side as f64 / 2.0 - 1.0;
            let rim = Some((RIM, f64::from(layout.scale)));
            image.fill_disc(centre, radius, colour, rim, super::raster::DepthTest::Off);
        }
    }
    let text_left = x + side + i64::from(layout.gap);
    draw_text(image, text_left, y, &entry.label, layout.scale, TEXT);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(count: usize) -> Vec<Entry> {
        (0..count)
            .map(|k| Entry {
                sample: Sample::Square([10 * k as u8, 0, 200]),
                label: format!("muscle {k}"),
            })
            .collect()
    }

    #[test]
    fn each_entry_shows_its_colour_beside_its_label() {
        let legend = legend("muscles", &entries(3), 0, 200);
        assert_eq!(legend.height(), 200);
        let layout = Layout::new(1);
        let top = layout.gap + layout.row;
        for k in 0..3u32 {
            let centre = (
                layout.gap + layout.sample / 2,
                top + k * layout.row + layout.sample / 2,
            );
            assert_eq!(
                legend.pixel(centre.0, centre.1),
                Some([10 * k as u8, 0, 200]),
                "entry {k}"
            );
        }
        let text = legend.pixels().iter().filter(|&&p| p == TEXT).count();
        assert!(text > 100, "title and labels drawn: {text}");
        assert!(legend.width() >= text_width("muscle 2", 1) + layout.sample);
    }

    #[test]
    fn entries_that_do_not_fit_continue_in_another_column() {
        let one = legend("key", &entries(4), 0, 120);
        let two = legend("key", &entries(12), 0, 120);
        assert!(two.width() > one.width() + text_width("muscle 10", 1));
        assert_eq!(legend("key", &entries(4), 300, 120).width(), 300);
        assert_eq!(legend_width("key", &entries(12), 120), two.width());
        let disc = legend(
            "key",
            &[Entry {
                sample: Sample::Disc([255, 0, 0]),
                label: "outside".into(),
            }],
            0,
            120,
        );
        let layout = Layout::new(1);
        let centre = (
            layout.gap + layout.sample / 2,
            layout.gap + layout.row + layout.sample / 2,
        );
        assert_eq!(disc.pixel(centre.0, centre.1), Some([255, 0, 0]));
    }
}
