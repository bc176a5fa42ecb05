//! The picture as bytes.

use std::fmt;

/// An 8-bit RGB image, rows top to bottom, pixels left to right.
#[derive(Clone, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height * 3` bytes: R, G, B of each pixel in row-major order.
    pub rgb: Vec<u8>,
}

impl fmt::Debug for Image {
    // The pixel bytes are megabytes; print the shape only.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Image")
            .field("width", &self.width)
            .field("height", &self.height)
            .field("rgb_len", &self.rgb.len())
            .finish()
    }
}

impl Image {
    /// The pixel at column `x`, row `y` (0, 0 top left); `None` outside the image.
    #[must_use]
    pub fn pixel(&self, x: u32, y: u32) -> Option<[u8; 3]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let i = (y as usize * self.width as usize + x as usize) * 3;
        let p = self.rgb.get(i..i + 3)?;
        Some([p[0], p[1], p[2]])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pixels_are_row_major_and_debug_shows_the_shape() {
        let img = Image {
            width: 2,
            height: 2,
            rgb: (0..12).collect(),
        };
        assert_eq!(img.pixel(0, 0), Some([0, 1, 2]));
        assert_eq!(img.pixel(1, 0), Some([3, 4, 5]));
        assert_eq!(img.pixel(0, 1), Some([6, 7, 8]));
        assert_eq!(img.pixel(2, 0), None);
        assert_eq!(img.pixel(0, 2), None);
        assert_eq!(
            format!("{img:?}"),
            "Image { width: 2, height: 2, rgb_len: 12 }"
        );
    }
}
