//! Why a chart or a picture could not be made.

use std::path::PathBuf;

use super::picture::MAX_PIXELS;

/// Why a chart could not be made or written.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// A chart was asked for with no series.
    #[error("no series to plot")]
    NoSeries,
    /// No series has a finite point in the shown range.
    #[error("no plottable points")]
    NoPoints,
    /// A series' x and y values differ in number.
    #[error("series `{name}` has {xs} x values and {ys} y values")]
    Lengths {
        /// The series.
        name: String,
        /// Its number of x values.
        xs: usize,
        /// Its number of y values.
        ys: usize,
    },
    /// An axis range that is not finite and increasing.
    #[error("invalid {axis} range [{from}, {to}]")]
    Range {
        /// Which axis (`x`, `y`, `zoom`).
        axis: String,
        /// Its start.
        from: f64,
        /// Its end.
        to: f64,
    },
    /// A heat map with no rows or columns.
    #[error("a heat map of an empty grid")]
    EmptyGrid,
    /// The file name asks for neither SVG nor PNG.
    #[error("{}: a picture is written as SVG or PNG (use a .svg or .png name)", .0.display())]
    Format(PathBuf),
    /// A picture size that is zero or too large.
    #[error("a picture of {width} x {height} pixels (at most {MAX_PIXELS} pixels, neither side 0)")]
    Size {
        /// The width asked for.
        width: u32,
        /// The height asked for.
        height: u32,
    },
    /// The drawing backend failed (plotters' message).
    #[error("drawing failed: {0}")]
    Drawing(String),
    /// The SVG backend produced bytes that are not UTF-8.
    #[error("SVG text is not UTF-8: {0}")]
    NotUtf8(#[source] std::string::FromUtf8Error),
    /// The PNG encoder failed.
    #[error("PNG encoding failed: {0}")]
    Png(#[source] png::EncodingError),
    /// The compiled-in font could not be registered.
    #[error("the compiled-in font DejaVu Sans does not load")]
    Font,
    /// The picture file could not be written.
    #[error("{}: {source}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// The failure.
        #[source]
        source: std::io::Error,
    },
    /// A picture of a study's folder failed; `file` names it.
    #[error("{file}: {source}")]
    InFile {
        /// The picture's file name in its folder.
        file: String,
        /// The failure.
        #[source]
        source: Box<PlotError>,
    },
}
