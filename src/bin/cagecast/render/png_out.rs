//! PNG output with fixed settings: 8-bit RGB, adaptive row filters, zlib level 6, no
//! ancillary chunks (no time stamp, gamma or text), so equal images give equal bytes.

use super::raster::Image;
use super::RenderError;

/// Deflate level: zlib's default trade-off; fixed so the bytes never change with a default.
const DEFLATE_LEVEL: u8 = 6;

impl Image {
    /// The image as PNG file bytes (colour only; the depth buffer is not stored). The same
    /// image always gives the same bytes. The caller writes them (atomically) where it likes.
    pub fn to_png_bytes(&self) -> Result<Vec<u8>, RenderError> {
        let mut bytes = Vec::new();
        let mut encoder = png::Encoder::new(&mut bytes, self.width(), self.height());
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        encoder.set_deflate_compression(png::DeflateCompression::Level(DEFLATE_LEVEL));
        encoder.set_filter(png::Filter::Adaptive);
        let mut writer = encoder
            .write_header()
            .map_err(|e| RenderError::Png(e.to_string()))?;
        let data: Vec<u8> = self.pixels().iter().flatten().copied().collect();
        writer
            .write_image_data(&data)
            .map_err(|e| RenderError::Png(e.to_string()))?;
        writer
            .finish()
            .map_err(|e| RenderError::Png(e.to_string()))?;
        Ok(bytes)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::raster::Rgb;

    fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
        let decoder = png::Decoder::new(std::io::Cursor::new(bytes));
        let mut reader = decoder.read_info().unwrap();
        let mut buffer = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buffer).unwrap();
        buffer.truncate(info.buffer_size());
        (info.width, info.height, buffer)
    }

    #[test]
    fn png_round_trips_and_is_byte_stable() {
        let mut image = Image::new(7, 5, [10, 20, 30]);
        let red: Rgb = [255, 0, 0];
        image.fill_rect(2, 1, 4, 3, red);
        let bytes = image.to_png_bytes().unwrap();
        assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
        assert_eq!(bytes, image.clone().to_png_bytes().unwrap());
        let (w, h, data) = decode(&bytes);
        assert_eq!((w, h), (7, 5));
        assert_eq!(
            data,
            image
                .pixels()
                .iter()
                .flatten()
                .copied()
                .collect::<Vec<u8>>()
        );
        // No time stamp or text chunk: only IHDR, IDAT and IEND.
        for chunk in [&b"tIME"[..], b"tEXt", b"zTXt", b"iTXt"] {
            assert!(!bytes.windows(4).any(|w| w == chunk));
        }
    }
}
