//! Billboard labels: measured in the bundled font, placed so that they do
//! not cover each other (a moved one keeps a leader line to its point),
//! and, in a bitmap, rasterised here with bearings and kerning.

use super::frame::Px;
use super::model::Rgba;
use ab_glyph::{point, Font, FontRef, PxScale, ScaleFont};
use std::sync::OnceLock;

/// DejaVu Sans (Bitstream Vera licence, crates/figures/assets), so that a
/// bitmap's text needs no system fonts.
static FONT_BYTES: &[u8] = include_bytes!("../../../figures/assets/DejaVuSans.ttf");
/// The family an SVG names (the viewer's own sans-serif).
pub(super) const FAMILY: &str = "DejaVu Sans, sans-serif";
/// Padding inside a label's box, pixels.
const PAD: (f64, f64) = (4.0, 2.0);

fn face() -> Option<&'static FontRef<'static>> {
    static FACE: OnceLock<Option<FontRef<'static>>> = OnceLock::new();
    FACE.get_or_init(|| FontRef::try_from_slice(FONT_BYTES).ok()).as_ref()
}

/// A label where it is drawn.
#[derive(Clone, Debug)]
pub(super) struct Placed {
    pub text: String,
    pub colour: Rgba,
    /// Font size, pixels.
    pub size: f64,
    /// Its box.
    pub rect: Rect,
    /// The point it names, when it had to move away from it.
    pub leader: Option<Px>,
}

/// Width and height of `text` at `size` pixels (an estimate without the font).
fn measure(text: &str, size: f64) -> (f64, f64) {
    let Some(face) = face() else { return (text.chars().count() as f64 * size * 0.6, size) };
    let font = face.as_scaled(PxScale::from(size as f32));
    let mut pen = 0f32;
    let mut prev = None;
    for c in text.chars() {
        let id = font.glyph_id(c);
        if let Some(p) = prev {
            pen += font.kern(p, id);
        }
        pen += font.h_advance(id);
        prev = Some(id);
    }
    (f64::from(pen), f64::from(font.ascent() - font.descent()))
}

/// A box in the picture: left, top, right, bottom.
pub(super) type Rect = (f64, f64, f64, f64);

fn apart(a: Rect, b: Rect, gap: f64) -> bool {
    a.2 + gap <= b.0 || b.2 + gap <= a.0 || a.3 + gap <= b.1 || b.3 + gap <= a.1
}

/// Whether segment a-b passes through the rectangle (Liang-Barsky).
fn crosses(a: Px, b: Px, (x0, y0, x1, y1): Rect) -> bool {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for (num, den) in [(a.0 - x0, -dx), (x1 - a.0, dx), (a.1 - y0, -dy), (y1 - a.1, dy)] {
        if den == 0.0 {
            if num < 0.0 {
                return false;
            }
        } else if den < 0.0 {
            t0 = t0.max(num / den);
        } else {
            t1 = t1.min(num / den);
        }
    }
    t0 <= t1
}

/// Place labels (point, text, colour, size) in a `w` x `h` picture, in
/// order: each just above its point if it covers neither a label placed
/// before it, nor a small thing (`marks`), nor a thick line (`bars`: ends
/// and half width), else at the nearest such place tried higher up and to
/// the sides (below as a last resort).
pub(super) fn layout(
    labels: &[(Px, &str, Rgba, f64)],
    marks: &[Rect],
    bars: &[(Px, Px, f64)],
    (w, h): (f64, f64),
) -> Vec<Placed> {
    let mut out: Vec<Placed> = Vec::new();
    for &((x, y), text, colour, size) in labels {
        let (tw, th) = measure(text, size);
        let (bw, bh) = (tw + 2.0 * PAD.0, th + 2.0 * PAD.1);
        let step = bh * 0.5;
        // Offsets of the box's middle from the point.
        let mut tries = Vec::new();
        for k in 0..24 {
            let dy = -bh / 2.0 - 2.0 - f64::from(k) * step;
            for j in [0.0, 0.5, -0.5, 1.0, -1.0] {
                tries.push((j * bw, dy));
            }
        }
        for k in 0..8 {
            tries.push((0.0, bh / 2.0 + 2.0 + f64::from(k) * step));
        }
        let boxed = |(dx, dy): (f64, f64)| {
            let l = (x + dx - bw / 2.0).clamp(1.0, (w - bw - 1.0).max(1.0));
            let t = (y + dy - bh / 2.0).clamp(1.0, (h - bh - 1.0).max(1.0));
            (l, t, l + bw, t + bh)
        };
        let free = |r: Rect| {
            out.iter().all(|p| apart(r, p.rect, 2.0))
                && marks.iter().all(|&m| apart(r, m, 1.0))
                && bars
                    .iter()
                    .all(|&(a, b, wd)| !crosses(a, b, (r.0 - wd, r.1 - wd, r.2 + wd, r.3 + wd)))
        };
        let rect =
            tries.iter().map(|&d| boxed(d)).find(|&r| free(r)).unwrap_or_else(|| boxed(tries[0]));
        let off = x < rect.0 - 4.0 || x > rect.2 + 4.0 || y < rect.1 - 4.0 || y > rect.3 + 4.0;
        out.push(Placed {
            text: text.to_string(),
            colour,
            size,
            rect,
            leader: off.then_some((x, y)),
        });
    }
    out
}

/// Where a label's text starts: left edge and top of its line.
pub(super) fn text_origin(p: &Placed) -> Px {
    (p.rect.0 + PAD.0, p.rect.1 + PAD.1)
}

/// Rasterise the labels' text into an RGB buffer `w` pixels wide.
pub(super) fn draw_text(buf: &mut [u8], w: u32, h: u32, labels: &[Placed]) {
    let Some(face) = face() else { return };
    for p in labels {
        let font = face.as_scaled(PxScale::from(p.size as f32));
        let (x0, top) = text_origin(p);
        let (x0, y0) = (x0 as f32, top as f32 + font.ascent());
        let rgb = [p.colour.r, p.colour.g, p.colour.b].map(|c| c * 255.0);
        let mut pen = 0f32;
        let mut prev = None;
        for c in p.text.chars() {
            let id = font.glyph_id(c);
            if let Some(q) = prev {
                pen += font.kern(q, id);
            }
            let glyph = id.with_scale_and_position(font.scale(), point(x0 + pen, y0));
            pen += font.h_advance(id);
            prev = Some(id);
            let Some(outline) = face.outline_glyph(glyph) else { continue };
            let b = outline.px_bounds();
            outline.draw(|gx, gy, cover| {
                let (px, py) = (b.min.x as i64 + i64::from(gx), b.min.y as i64 + i64::from(gy));
                if px < 0 || py < 0 || px >= i64::from(w) || py >= i64::from(h) {
                    return;
                }
                let k = (py as usize * w as usize + px as usize) * 3;
                let a = f64::from(cover.clamp(0.0, 1.0)) * p.colour.a;
                for (i, &c) in rgb.iter().enumerate() {
                    if let Some(v) = buf.get_mut(k + i) {
                        *v = (f64::from(*v) * (1.0 - a) + c * a).round() as u8;
                    }
                }
            });
        }
    }
}
