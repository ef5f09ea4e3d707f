//! Side-by-side compositions (before | after, front | side) with a caption over each panel.

use super::font::{draw_text, scale_for_height, text_height, text_width};
use super::raster::{Image, Rgb};
use super::scenes::BACKGROUND;

const CAPTION_COLOUR: Rgb = [30, 30, 30];
const FRAME: Rgb = [200, 200, 200];
/// Panel height from which captions are drawn at least at text scale 2.
const CAPTION_DOUBLE_FROM: u32 = 240;

/// The `panels` in a row, left to right, top-aligned, each under its caption (centred, in
/// the built-in font, sized for the tallest panel), each framed by a thin grey line. An empty
/// list gives a blank 32 x 32 picture.
pub fn side_by_side(panels: &[(&Image, &str)]) -> Image {
    if panels.is_empty() {
        return Image::new(super::MIN_SIDE, super::MIN_SIDE, BACKGROUND);
    }
    let tallest = panels.iter().map(|(p, _)| p.height()).max().unwrap_or(0);
    // Captions stay at least twice the font size once panels are big enough to afford it.
    let scale = if tallest >= CAPTION_DOUBLE_FROM {
        scale_for_height(tallest).max(2)
    } else {
        1
    };
    let gap = 6 * scale;
    let caption_band = text_height(scale) + 2 * gap;
    let width =
        panels.iter().map(|(p, _)| p.width()).sum::<u32>() + gap * (panels.len() as u32 + 1);
    let mut image = Image::new(width, caption_band + tallest + gap, BACKGROUND);
    let mut left = i64::from(gap);
    for (panel, caption) in panels {
        let caption_left =
            left + (i64::from(panel.width()) - i64::from(text_width(caption, scale))) / 2;
        draw_text(
            &mut image,
            caption_left.max(0),
            i64::from(gap),
            caption,
            scale,
            CAPTION_COLOUR,
        );
        image.paste(panel, left, i64::from(caption_band));
        let (right, bottom) = (
            left + i64::from(panel.width()),
            i64::from(caption_band + panel.height()),
        );
        image.stroke_rect(
            left - 1,
            i64::from(caption_band) - 1,
            right + 1,
            bottom + 1,
            FRAME,
        );
        left += i64::from(panel.width() + gap);
    }
    image
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn captions_grow_with_the_panels() {
        let small = Image::new(50, 50, [0, 0, 0]);
        let large = Image::new(50, 300, [0, 0, 0]);
        // The caption band is the text height plus two gaps, all scaled.
        assert_eq!(side_by_side(&[(&small, "a")]).height(), 8 + 12 + 50 + 6);
        assert_eq!(
            side_by_side(&[(&large, "a")]).height(),
            2 * (8 + 12) + 300 + 12
        );
    }

    #[test]
    fn panels_sit_side_by_side_under_their_captions() {
        let red = Image::new(40, 30, [255, 0, 0]);
        let blue = Image::new(20, 50, [0, 0, 255]);
        let image = side_by_side(&[(&red, "before"), (&blue, "after")]);
        let (gap, band) = (6, 8 + 12);
        assert_eq!(
            (image.width(), image.height()),
            (40 + 20 + 3 * gap, band + 50 + gap)
        );
        assert_eq!(image.pixel(gap, band), Some([255, 0, 0]));
        assert_eq!(image.pixel(gap + 40 + gap, band + 49), Some([0, 0, 255]));
        assert_eq!(image.pixel(gap - 1, band + 10), Some(FRAME), "frame");
        assert_eq!(
            image.pixel(gap + 5, band + 40),
            Some(BACKGROUND),
            "below the shorter panel"
        );
        let caption_pixels = (0..image.width())
            .flat_map(|x| (0..band).map(move |y| (x, y)))
            .filter(|&(x, y)| image.pixel(x, y) == Some(CAPTION_COLOUR))
            .count();
        assert!(caption_pixels > 50, "captions drawn: {caption_pixels}");
        assert_eq!(side_by_side(&[]).width(), 32);
    }
}
