//! Shared output plumbing: the bundled font, SVG and PNG rendering of one
//! drawing routine, file formats, sizes and colours.

use crate::error::FigureError;
use plotters::coord::Shift;
use plotters::element::{Drawable, PointCollection};
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use plotters::style::FontStyle;
use plotters_backend::{BackendColor, BackendCoord, DrawingErrorKind};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The font family every figure uses: DejaVu Sans for PNG (bundled), the
/// viewer's sans-serif for SVG.
pub(crate) const FONT: &str = "sans-serif";

static FONT_BYTES: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
static FONT_READY: OnceLock<bool> = OnceLock::new();

/// Largest side of a PNG figure, pixels.
pub const MAX_SIDE: u32 = 20_000;
/// Largest side of an SVG figure, pixels (no buffer behind it, but viewers
/// have their limits too).
pub const MAX_SVG_SIDE: u32 = 1_000_000;
/// Largest bitmap area, pixels (the RGB buffer takes three bytes a pixel).
pub const MAX_PIXELS: u64 = 40_000_000;

/// Register the bundled font with the drawing library (once).
pub(crate) fn ensure_font() -> Result<(), FigureError> {
    let ok = *FONT_READY.get_or_init(|| {
        let normal = plotters::style::register_font(FONT, FontStyle::Normal, FONT_BYTES).is_ok();
        // Bold falls back to the regular face.
        let bold = plotters::style::register_font(FONT, FontStyle::Bold, FONT_BYTES).is_ok();
        normal && bold
    });
    if ok {
        Ok(())
    } else {
        Err(FigureError::Font)
    }
}

/// Width and height (pixels) of `text` in the bundled font at `size`; an
/// estimate when the font cannot measure it.
pub(crate) fn text_size(text: &str, size: f64) -> (u32, u32) {
    let estimate = ((text.chars().count() as f64 * size * 0.6).ceil() as u32, size.ceil() as u32);
    if ensure_font().is_err() {
        return estimate;
    }
    (FONT, size).into_font().box_size(text).unwrap_or(estimate)
}

/// An output format.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// Scalable vector graphics (text).
    Svg,
    /// Portable network graphics (RGB, 8 bits).
    Png,
}

impl Format {
    /// The format a file name asks for, by its extension (`.svg`, `.png`).
    pub fn from_path(path: &Path) -> Result<Format, FigureError> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("svg") => Ok(Format::Svg),
            Some("png") => Ok(Format::Png),
            _ => Err(FigureError::Format(path.to_path_buf())),
        }
    }

    /// The file extension, without the dot.
    pub fn extension(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Png => "png",
        }
    }
}

/// What a figure is drawn for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Target {
    /// SVG: text stays text.
    Vector,
    /// PNG: text is rasterised here, with the bundled font.
    Raster,
}

/// A figure: a size and one drawing routine for any backend.
pub(crate) trait Draw {
    /// Width and height, pixels.
    fn size(&self) -> (u32, u32);
    /// Draw on `root` (already white).
    fn draw<DB: DrawingBackend>(
        &self,
        root: &DrawingArea<DB, Shift>,
        target: Target,
    ) -> Result<(), FigureError>;
}

/// A line of text at a point: `<text>` in SVG; in PNG rasterised here with
/// the bundled font, glyph bearings and kerning included (the drawing
/// library's own rasteriser drops the bearings, which spaces letters
/// unevenly at small sizes).
pub(crate) struct Label<C> {
    text: String,
    at: C,
    size: f64,
    colour: RGBColor,
    anchor: Pos,
    target: Target,
}

/// A [`Label`]: `text` at `at`, `size` pixels, anchored by `h` and `v`.
pub(crate) fn label<C>(
    target: Target,
    text: impl Into<String>,
    at: C,
    size: f64,
    colour: RGBColor,
    (h, v): (HPos, VPos),
) -> Label<C> {
    Label { text: text.into(), at, size, colour, anchor: Pos::new(h, v), target }
}

impl<'a, C: 'a> PointCollection<'a, C> for &'a Label<C> {
    type Point = &'a C;
    type IntoIter = std::iter::Once<&'a C>;
    fn point_iter(self) -> Self::IntoIter {
        std::iter::once(&self.at)
    }
}

fn face() -> Option<&'static ab_glyph::FontRef<'static>> {
    static FACE: OnceLock<Option<ab_glyph::FontRef<'static>>> = OnceLock::new();
    FACE.get_or_init(|| ab_glyph::FontRef::try_from_slice(FONT_BYTES).ok()).as_ref()
}

impl<C, DB: DrawingBackend> Drawable<DB> for Label<C> {
    fn draw<I: Iterator<Item = BackendCoord>>(
        &self,
        mut points: I,
        backend: &mut DB,
        _parent: (u32, u32),
    ) -> Result<(), DrawingErrorKind<DB::ErrorType>> {
        let Some((x, y)) = points.next() else { return Ok(()) };
        let face = match (self.target, face()) {
            (Target::Raster, Some(face)) => face,
            _ => {
                let style = (FONT, self.size).into_font().color(&self.colour).pos(self.anchor);
                return backend.draw_text(&self.text, &style, (x, y));
            }
        };
        use ab_glyph::{point, Font, ScaleFont};
        let font = face.as_scaled(self.size as f32);
        let mut pen = 0f32;
        let mut prev = None;
        let mut glyphs = Vec::new();
        for c in self.text.chars() {
            let id = font.glyph_id(c);
            if let Some(p) = prev {
                pen += font.kern(p, id);
            }
            glyphs.push((id, pen));
            pen += font.h_advance(id);
            prev = Some(id);
        }
        let (ascent, descent) = (font.ascent(), font.descent());
        let dx = match self.anchor.h_pos {
            HPos::Left => 0.0,
            HPos::Center => -pen / 2.0,
            HPos::Right => -pen,
        };
        let baseline = match self.anchor.v_pos {
            VPos::Top => ascent,
            VPos::Center => (ascent + descent) / 2.0,
            VPos::Bottom => descent,
        };
        let (x0, y0) = (x as f32 + dx, y as f32 + baseline);
        let rgb = (self.colour.0, self.colour.1, self.colour.2);
        for (id, at) in glyphs {
            let glyph = id.with_scale_and_position(font.scale(), point(x0 + at, y0));
            let Some(outline) = face.outline_glyph(glyph) else { continue };
            let b = outline.px_bounds();
            let (bx, by) = (b.min.x as i32, b.min.y as i32);
            let mut pixels = Vec::new();
            outline.draw(|gx, gy, cover| {
                if cover > 0.02 {
                    pixels.push((bx + gx as i32, by + gy as i32, cover.min(1.0)));
                }
            });
            for (px, py, cover) in pixels {
                backend.draw_pixel((px, py), BackendColor { alpha: f64::from(cover), rgb })?;
            }
        }
        Ok(())
    }
}

fn check_size((w, h): (u32, u32), bitmap: bool) -> Result<(), FigureError> {
    let area = u64::from(w) * u64::from(h);
    let max_side = if bitmap { MAX_SIDE } else { MAX_SVG_SIDE };
    if w == 0 || h == 0 || w > max_side || h > max_side || (bitmap && area > MAX_PIXELS) {
        return Err(FigureError::TooLarge {
            width: u64::from(w),
            height: u64::from(h),
            max_side,
            max_pixels: if bitmap { MAX_PIXELS } else { u64::MAX },
        });
    }
    Ok(())
}

/// The figure as an SVG document.
pub(crate) fn svg_of(fig: &impl Draw) -> Result<String, FigureError> {
    ensure_font()?;
    let size = fig.size();
    check_size(size, false)?;
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, size).into_drawing_area();
        root.fill(&WHITE)?;
        fig.draw(&root, Target::Vector)?;
        root.present()?;
    }
    Ok(out)
}

/// The figure as a PNG file's bytes.
pub(crate) fn png_of(fig: &impl Draw) -> Result<Vec<u8>, FigureError> {
    ensure_font()?;
    let (w, h) = fig.size();
    check_size((w, h), true)?;
    let mut buf = vec![255u8; w as usize * h as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE)?;
        fig.draw(&root, Target::Raster)?;
        root.present()?;
    }
    encode_png(&buf, w, h)
}

/// Encode an RGB buffer (3 bytes a pixel, row by row) as PNG.
pub(crate) fn encode_png(rgb: &[u8], w: u32, h: u32) -> Result<Vec<u8>, FigureError> {
    let png = |e: png::EncodingError| FigureError::Png(e.to_string());
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, w, h);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(png)?;
        writer.write_image_data(rgb).map_err(png)?;
        writer.finish().map_err(png)?;
    }
    Ok(out)
}

/// Write the figure to `path` in the format its extension names.
pub(crate) fn write_file(fig: &impl Draw, path: &Path) -> Result<Format, FigureError> {
    let format = Format::from_path(path)?;
    let bytes = match format {
        Format::Svg => svg_of(fig)?.into_bytes(),
        Format::Png => png_of(fig)?,
    };
    write_bytes(path, &bytes)?;
    Ok(format)
}

/// Write `stem.svg` and `stem.png`.
pub(crate) fn write_both(fig: &impl Draw, stem: &Path) -> Result<[PathBuf; 2], FigureError> {
    let svg = stem.with_extension("svg");
    let png = stem.with_extension("png");
    write_bytes(&svg, svg_of(fig)?.as_bytes())?;
    write_bytes(&png, &png_of(fig)?)?;
    Ok([svg, png])
}

/// Write bytes to a file, naming it in errors.
pub(crate) fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), FigureError> {
    std::fs::write(path, bytes).map_err(|source| FigureError::Io { path: path.into(), source })
}

/// Implements `svg`, `png`, `write` and `write_both` on a figure type.
macro_rules! outputs {
    ($t:ty) => {
        impl $t {
            /// The figure as an SVG document.
            pub fn svg(&self) -> Result<String, $crate::FigureError> {
                $crate::render::svg_of(self)
            }

            /// The figure as PNG bytes (8-bit RGB, text in the bundled DejaVu Sans).
            pub fn png(&self) -> Result<Vec<u8>, $crate::FigureError> {
                $crate::render::png_of(self)
            }

            /// Write the figure to `path`, as SVG or PNG by its extension.
            pub fn write(
                &self,
                path: &std::path::Path,
            ) -> Result<$crate::Format, $crate::FigureError> {
                $crate::render::write_file(self, path)
            }

            /// Write `stem.svg` and `stem.png`; returns both paths.
            pub fn write_both(
                &self,
                stem: &std::path::Path,
            ) -> Result<[std::path::PathBuf; 2], $crate::FigureError> {
                $crate::render::write_both(self, stem)
            }

            /// Width and height in pixels.
            pub fn dimensions(&self) -> (u32, u32) {
                $crate::render::Draw::size(self)
            }
        }
    };
}
pub(crate) use outputs;

/// Linear blend of two colours, `t` in [0, 1] (clamped; NaN gives `a`).
pub(crate) fn lerp(a: RGBColor, b: RGBColor, t: f64) -> RGBColor {
    let t = if t.is_nan() { 0.0 } else { t.clamp(0.0, 1.0) };
    let m = |x: u8, y: u8| (f64::from(x) + (f64::from(y) - f64::from(x)) * t).round() as u8;
    RGBColor(m(a.0, b.0), m(a.1, b.1), m(a.2, b.2))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_by_extension() {
        assert_eq!(Format::from_path(Path::new("a/b.svg")).unwrap(), Format::Svg);
        assert_eq!(Format::from_path(Path::new("B.PNG")).unwrap(), Format::Png);
        assert!(matches!(Format::from_path(Path::new("x.pdf")), Err(FigureError::Format(_))));
        assert!(matches!(Format::from_path(Path::new("noext")), Err(FigureError::Format(_))));
        assert_eq!(Format::Png.extension(), "png");
    }

    #[test]
    fn sizes_are_bounded() {
        assert!(check_size((100, 100), true).is_ok());
        assert!(check_size((0, 100), false).is_err());
        assert!(check_size((MAX_SIDE + 1, 10), true).is_err());
        assert!(check_size((MAX_SIDE + 1, 10), false).is_ok());
        assert!(check_size((MAX_SVG_SIDE + 1, 10), false).is_err());
        assert!(check_size((10_000, 10_000), false).is_ok());
        assert!(matches!(check_size((10_000, 10_000), true), Err(FigureError::TooLarge { .. })));
    }

    #[test]
    fn font_measures_text() {
        ensure_font().unwrap();
        let (w1, h) = text_size("abc", 12.0);
        let (w2, _) = text_size("abcabc", 12.0);
        assert!(w1 > 0 && h > 0 && w2 > w1, "{w1} {w2} {h}");
    }

    #[test]
    fn colour_blend() {
        let (a, b) = (RGBColor(0, 0, 0), RGBColor(200, 100, 50));
        assert_eq!(lerp(a, b, 0.5), RGBColor(100, 50, 25));
        assert_eq!(lerp(a, b, 7.0), b);
        assert_eq!(lerp(a, b, f64::NAN), a);
    }
}
