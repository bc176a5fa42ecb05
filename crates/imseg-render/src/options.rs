//! What a picture looks like: its size, views, supersampling, colours and up axis, and the
//! limits that bound its memory.

use crate::RenderError;

/// Most samples (pixels × supersample²) of one picture over all its views: 2²⁶ =
/// 67,108,864, about 0.6 GB of buffers at most (e.g. one 4096² view or three 2364² views at
/// 2×2 supersampling).
pub const MAX_SAMPLES: u64 = 1 << 26;
/// Largest side of one view, in pixels.
pub(crate) const MAX_SIDE: u32 = 8192;
/// Most views of one picture.
pub(crate) const MAX_VIEWS: u32 = 64;

/// Options of [`crate::render()`].
///
/// The image is `views * width` pixels wide and `height` pixels tall.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub struct RenderOptions {
    /// Width of one view in pixels, 1..=8192. Default 1024.
    pub width: u32,
    /// Height of one view in pixels, 1..=8192. Default 1024.
    pub height: u32,
    /// Number of views side by side, 1..=64, the cameras `360 / views` degrees apart around
    /// the up axis, the first one looking from +z (with y up). Default 3.
    pub views: u32,
    /// Draw dark lines along mesh edges whose two faces carry different labels (only when
    /// labels are given). Default true.
    pub boundary_lines: bool,
    /// Colour where no surface is drawn, RGB. Default white.
    pub background: [u8; 3],
    /// Samples per pixel along each axis, 1..=4: 2 means 2×2 samples averaged into one pixel,
    /// which smooths silhouettes and boundary lines at about twice the cost of 1. Default 2.
    pub supersample: u32,
    /// The model axis drawn upwards, the cameras circling around it. Default [`UpAxis::Y`]
    /// (most OBJ files); the Princeton Segmentation Benchmark models are mostly z-up.
    pub up_axis: UpAxis,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            width: 1024,
            height: 1024,
            views: 3,
            boundary_lines: true,
            background: [255, 255, 255],
            supersample: 2,
            up_axis: UpAxis::Y,
        }
    }
}

impl RenderOptions {
    /// Checks every option against its documented range and the picture against
    /// [`MAX_SAMPLES`]; [`crate::render()`] does the same before allocating anything.
    ///
    /// # Errors
    /// [`RenderError::ViewSize`], [`RenderError::ViewCount`], [`RenderError::Supersample`] or
    /// [`RenderError::TooManySamples`], in that order of checking.
    pub fn validate(&self) -> Result<(), RenderError> {
        if !(1..=MAX_SIDE).contains(&self.width) || !(1..=MAX_SIDE).contains(&self.height) {
            return Err(RenderError::ViewSize {
                width: self.width,
                height: self.height,
                max: MAX_SIDE,
            });
        }
        if !(1..=MAX_VIEWS).contains(&self.views) {
            return Err(RenderError::ViewCount {
                views: self.views,
                max: MAX_VIEWS,
            });
        }
        if !(1..=4).contains(&self.supersample) {
            return Err(RenderError::Supersample {
                supersample: self.supersample,
            });
        }
        let samples = samples(self);
        if samples > MAX_SAMPLES {
            return Err(RenderError::TooManySamples {
                samples,
                max: MAX_SAMPLES,
            });
        }
        Ok(())
    }

    /// Boundary-line width in output pixels: 1 px up to 512 px views, growing to 2 px at 1024.
    pub(crate) fn line_width_px(&self) -> f64 {
        (self.width.min(self.height) as f64 / 512.0).clamp(1.0, 2.0)
    }
}

/// Samples of all views of a picture: `width × height × views × supersample²`, in `u64` so
/// that it never overflows for any options. Memory in flight is about 8 bytes per sample of
/// each view being rendered.
#[must_use]
pub fn samples(o: &RenderOptions) -> u64 {
    let ss = u64::from(o.supersample);
    u64::from(o.width) * u64::from(o.height) * u64::from(o.views) * ss * ss
}

/// The model axis that points up in the pictures.
///
/// The axes are permuted cyclically, so the view stays right-handed: with y up, view 0 looks
/// from +z with x to the right; with z up, from +x with y to the right; with x up, from +y
/// with z to the right.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum UpAxis {
    /// +x is up.
    X,
    /// +y is up.
    #[default]
    Y,
    /// +z is up.
    Z,
}

impl UpAxis {
    /// Index of the up axis in a position.
    pub(crate) fn index(self) -> usize {
        match self {
            UpAxis::X => 0,
            UpAxis::Y => 1,
            UpAxis::Z => 2,
        }
    }
}

/// `--up x|y|z` (the `clap` feature).
#[cfg(feature = "clap")]
impl clap::ValueEnum for UpAxis {
    fn value_variants<'a>() -> &'a [Self] {
        &[UpAxis::X, UpAxis::Y, UpAxis::Z]
    }

    fn to_possible_value(&self) -> Option<clap::builder::PossibleValue> {
        let (name, help) = match self {
            UpAxis::X => ("x", "+x up"),
            UpAxis::Y => ("y", "+y up (most OBJ files)"),
            UpAxis::Z => ("z", "+z up (the Princeton benchmark's models)"),
        };
        Some(clap::builder::PossibleValue::new(name).help(help))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation_names_the_option_out_of_range() {
        let ok = RenderOptions::default();
        assert!(ok.validate().is_ok());
        let with = |f: fn(&mut RenderOptions)| {
            let mut o = ok.clone();
            f(&mut o);
            o.validate().unwrap_err()
        };
        assert!(matches!(
            with(|o| o.width = 0),
            RenderError::ViewSize { width: 0, .. }
        ));
        assert!(matches!(
            with(|o| o.height = MAX_SIDE + 1),
            RenderError::ViewSize { height: 8193, .. }
        ));
        assert!(matches!(
            with(|o| o.views = 65),
            RenderError::ViewCount { views: 65, max: 64 }
        ));
        assert!(matches!(
            with(|o| o.supersample = 5),
            RenderError::Supersample { supersample: 5 }
        ));
        // 4096² at 2×2 is exactly the cap; one more view is over it.
        let mut o = ok.clone();
        (o.width, o.height, o.views) = (4096, 4096, 1);
        assert_eq!(samples(&o), MAX_SAMPLES);
        assert!(o.validate().is_ok());
        o.views = 2;
        assert!(matches!(
            o.validate(),
            Err(RenderError::TooManySamples { samples, max: MAX_SAMPLES }) if samples == 2 * MAX_SAMPLES
        ));
    }

    #[test]
    fn line_width_grows_from_one_to_two_pixels() {
        let mut o = RenderOptions::default();
        assert_eq!(o.line_width_px(), 2.0);
        o.width = 256;
        assert_eq!(o.line_width_px(), 1.0);
        o.width = 768;
        assert_eq!(o.line_width_px(), 1.5);
        o.height = 600;
        assert_eq!(o.line_width_px(), 600.0 / 512.0);
    }
}
