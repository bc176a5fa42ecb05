//! PNG output: 8-bit RGB, the png crate's default compression and filter, so the bytes
//! depend only on the image.

use std::io;

use crate::{Image, RenderError};

/// Writes `image` as an 8-bit RGB PNG to `w`.
///
/// # Errors
/// [`RenderError::ImageShape`] when `image.rgb` does not hold `width × height × 3` bytes or a
/// side is zero (checked before anything is written); [`RenderError::Io`] when the writer
/// fails; [`RenderError::Encoding`] for any other refusal of the encoder.
pub fn write_png(image: &Image, w: &mut dyn io::Write) -> Result<(), RenderError> {
    let need = image.width as usize * image.height as usize * 3;
    if image.width == 0 || image.height == 0 || image.rgb.len() != need {
        return Err(RenderError::ImageShape {
            width: image.width,
            height: image.height,
            len: image.rgb.len(),
        });
    }
    let mut encoder = ::png::Encoder::new(w, image.width, image.height);
    encoder.set_color(::png::ColorType::Rgb);
    encoder.set_depth(::png::BitDepth::Eight);
    let mut writer = encoder.write_header().map_err(encoding)?;
    writer.write_image_data(&image.rgb).map_err(encoding)?;
    writer.finish().map_err(encoding)
}

/// The encoder's error as ours: I/O errors keep their kind.
fn encoding(e: ::png::EncodingError) -> RenderError {
    match e {
        ::png::EncodingError::IoError(e) => RenderError::Io(e),
        other => RenderError::Encoding {
            message: other.to_string(),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_meshes::{options, uv_sphere};
    use crate::{label_colors, render};

    #[test]
    fn png_round_trip() {
        let (pos, tris) = uv_sphere(20, 10);
        let labels: Vec<u32> = (0..tris.len()).map(|f| (f % 5) as u32).collect();
        let img = render(
            &pos,
            &tris,
            &label_colors(&labels),
            Some(&labels),
            &options(37, 23, 2, 2),
        )
        .unwrap();
        let mut bytes = Vec::new();
        write_png(&img, &mut bytes).unwrap();
        let mut reader = ::png::Decoder::new(io::Cursor::new(bytes))
            .read_info()
            .unwrap();
        let mut buf = vec![0; reader.output_buffer_size().unwrap()];
        let info = reader.next_frame(&mut buf).unwrap();
        assert_eq!((info.width, info.height), (74, 23));
        assert_eq!(
            (info.color_type, info.bit_depth),
            (::png::ColorType::Rgb, ::png::BitDepth::Eight)
        );
        assert_eq!(&buf[..info.buffer_size()], &img.rgb[..]);
    }

    /// A writer that fails with `kind` after `budget` bytes.
    struct Failing {
        budget: usize,
        kind: io::ErrorKind,
    }

    impl io::Write for Failing {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if self.budget == 0 {
                return Err(self.kind.into());
            }
            let n = buf.len().min(self.budget);
            self.budget -= n;
            Ok(n)
        }
        fn flush(&mut self) -> io::Result<()> {
            Ok(())
        }
    }

    #[test]
    fn bad_shapes_and_failing_writers_are_errors() {
        let img = Image {
            width: 2,
            height: 1,
            rgb: vec![0; 5],
        };
        let mut out = Vec::new();
        assert!(matches!(
            write_png(&img, &mut out),
            Err(RenderError::ImageShape {
                width: 2,
                height: 1,
                len: 5
            })
        ));
        assert!(out.is_empty(), "nothing is written for a bad shape");
        let empty = Image {
            width: 0,
            height: 3,
            rgb: Vec::new(),
        };
        assert!(matches!(
            write_png(&empty, &mut out),
            Err(RenderError::ImageShape { width: 0, .. })
        ));
        // The writer's error comes back with its kind, in the header or in the data.
        let img = Image {
            width: 2,
            height: 1,
            rgb: vec![7; 6],
        };
        for budget in [0, 40] {
            let mut w = Failing {
                budget,
                kind: io::ErrorKind::StorageFull,
            };
            match write_png(&img, &mut w) {
                Err(RenderError::Io(e)) => assert_eq!(e.kind(), io::ErrorKind::StorageFull),
                other => panic!("budget {budget}: {other:?}"),
            }
        }
    }
}
