//! What can go wrong making a figure.

use std::path::PathBuf;
use thiserror::Error;

/// Why a figure could not be made, checked or written.
#[derive(Debug, Error)]
pub enum FigureError {
    /// The input holds nothing to draw.
    #[error("nothing to draw: {0}")]
    Empty(String),
    /// The input holds a value that cannot be drawn (NaN, out of range...).
    #[error("invalid input: {0}")]
    Invalid(String),
    /// The figure would be too large (for a bitmap: use SVG, or fewer items).
    #[error("figure too large: {width} x {height} pixels (at most {max_side} a side and {max_pixels} pixels)")]
    TooLarge {
        /// Width asked for.
        width: u64,
        /// Height asked for.
        height: u64,
        /// Largest side allowed.
        max_side: u32,
        /// Largest area allowed.
        max_pixels: u64,
    },
    /// The bundled font could not be loaded.
    #[error("the bundled font could not be loaded")]
    Font,
    /// The drawing library failed.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// PNG encoding failed.
    #[error("PNG encoding failed: {0}")]
    Png(String),
    /// The output path names no known format.
    #[error("{}: unknown figure format (use a .svg or .png file name)", .0.display())]
    Format(PathBuf),
    /// A file could not be written.
    #[error("{}: {source}", path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The cause.
        source: std::io::Error,
    },
    /// The scenario does not hold what the figure needs.
    #[error("scenario: {0}")]
    Scenario(String),
    /// A camera or box was rejected by the geometry crate.
    #[error("geometry: {0}")]
    Geometry(#[from] geometry::GeometryError),
    /// A file that should be SVG or PNG is not well-formed.
    #[error("malformed {format}: {message}")]
    Malformed {
        /// "SVG" or "PNG".
        format: &'static str,
        /// What is wrong.
        message: String,
    },
}

impl<E: std::error::Error + Send + Sync> From<plotters::drawing::DrawingAreaErrorKind<E>>
    for FigureError
{
    fn from(e: plotters::drawing::DrawingAreaErrorKind<E>) -> Self {
        FigureError::Draw(e.to_string())
    }
}
