//! Every picture kanesim writes goes through here: drawn once on a plotters drawing area,
//! rendered as SVG text or as a PNG bitmap (chosen by the file name's extension), with
//! the one font the program carries, and written atomically.
//!
//! The font is DejaVu Sans, compiled into the binary (`sim/assets/fonts/`, with its
//! licence), so that a PNG's text needs nothing installed on the machine and a picture's
//! layout is the same on every machine.

use std::path::Path;
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;

use super::PlotError;

/// DejaVu Sans (Bitstream Vera licence, which permits redistribution; see
/// `sim/assets/fonts/LICENSE`).
const FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

/// The font family every chart asks for; it is DejaVu Sans here.
pub const FONT_FAMILY: &str = "sans-serif";

/// The file format of a picture.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum)]
pub enum ImageFormat {
    /// Scalable vector graphics (text).
    #[default]
    Svg,
    /// A PNG bitmap (8-bit RGB).
    Png,
}

impl ImageFormat {
    /// The format a file name asks for by its extension (`.svg` or `.png`, any case).
    pub fn of_path(path: &Path) -> Result<Self, PlotError> {
        let ext = path.extension().and_then(|e| e.to_str()).unwrap_or("");
        if ext.eq_ignore_ascii_case("svg") {
            Ok(Self::Svg)
        } else if ext.eq_ignore_ascii_case("png") {
            Ok(Self::Png)
        } else {
            Err(PlotError::Format(path.to_path_buf()))
        }
    }

    /// The file name extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Self::Svg => "svg",
            Self::Png => "png",
        }
    }

    /// `stem` with this format's extension: how the studies name their pictures.
    pub fn file_name(self, stem: &str) -> String {
        format!("{stem}.{}", self.extension())
    }
}

/// Something that draws itself on a plotters drawing area of any backend: a chart or a
/// heat map, rendered as SVG or PNG by [`render`].
pub trait Drawing {
    /// Draws on `root` (already the picture's full size; the background is not filled).
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> Result<(), PlotError>;
}

impl<E: std::error::Error + Send + Sync> From<DrawingAreaErrorKind<E>> for PlotError {
    fn from(e: DrawingAreaErrorKind<E>) -> Self {
        PlotError::Drawing(e.to_string())
    }
}

/// Makes DejaVu Sans the charts' font (once per process). Text cannot be measured or
/// drawn before this.
pub fn register_font() -> Result<(), PlotError> {
    static REGISTERED: OnceLock<bool> = OnceLock::new();
    let loaded = REGISTERED.get_or_init(|| {
        plotters::style::register_font(FONT_FAMILY, FontStyle::Normal, FONT).is_ok()
    });
    if *loaded {
        Ok(())
    } else {
        Err(PlotError::Font)
    }
}

/// The picture's bytes: SVG text or a PNG file, `size` pixels wide and high, on a white
/// background. A PNG is drawn supersampled ([`super::antialias`]): its lines and text are
/// anti-aliased.
pub fn render(
    drawing: &impl Drawing,
    size: (u32, u32),
    format: ImageFormat,
) -> Result<Vec<u8>, PlotError> {
    register_font()?;
    let (w, h) = size;
    if w == 0 || h == 0 || u64::from(w) * u64::from(h) > MAX_PIXELS {
        return Err(PlotError::Size {
            width: w,
            height: h,
        });
    }
    match format {
        ImageFormat::Svg => {
            let mut svg = String::new();
            {
                let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
                root.fill(&WHITE)?;
                drawing.draw(&root)?;
                root.present()?;
            }
            Ok(svg.into_bytes())
        }
        ImageFormat::Png => {
            // Drawn k times larger and averaged down: anti-aliased lines and text.
            let k = super::antialias::factor(size, MAX_PIXELS);
            let mut large = vec![0u8; 3 * (w * k) as usize * (h * k) as usize];
            {
                let backend = super::antialias::Supersampled::new(&mut large, size, k);
                let root = backend.into_drawing_area();
                root.fill(&WHITE)?;
                drawing.draw(&root)?;
                root.present()?;
            }
            encode_png(&super::antialias::downsample(&large, size, k), size)
        }
    }
}

/// The largest picture, in pixels (a 4096 x 4096 PNG buffer is 48 MiB).
pub const MAX_PIXELS: u64 = 4096 * 4096;

/// An 8-bit RGB buffer as a PNG file.
fn encode_png(rgb: &[u8], (w, h): (u32, u32)) -> Result<Vec<u8>, PlotError> {
    let fail = PlotError::Png;
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(fail)?;
        writer.write_image_data(rgb).map_err(fail)?;
        writer.finish().map_err(fail)?;
    }
    Ok(bytes)
}

/// Renders `drawing` in the format `path`'s extension names and writes it atomically
/// (parent folders are created; nothing is written on an error).
pub fn write_picture(
    path: impl AsRef<Path>,
    drawing: &impl Drawing,
    size: (u32, u32),
) -> Result<(), PlotError> {
    let path = path.as_ref();
    let format = ImageFormat::of_path(path)?;
    let bytes = render(drawing, size, format)?;
    crate::io::write_atomic(path, &bytes).map_err(|source| PlotError::Write {
        path: path.to_path_buf(),
        source,
    })
}

#[cfg(test)]
mod tests;
