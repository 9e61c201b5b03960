//! Painting a frame with plotters: an SVG document, or a PNG drawn at
//! twice the size and averaged down (plotters fills without
//! anti-aliasing), its text rasterised afterwards at the final size.

use super::frame::{Frame, Px};
use super::labels::{draw_text, text_origin, FAMILY};
use super::model::Rgba;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

/// Supersampling of a PNG, per side, up to this many pixels (a larger
/// picture is drawn as it is, to bound the buffer).
const SUPER: u32 = 2;
const SUPER_UP_TO: u64 = 8_000_000;
const LABEL_FILL: Rgba = Rgba::new(1.0, 1.0, 1.0, 0.82);
const LABEL_EDGE: Rgba = Rgba::new(0.6, 0.6, 0.6, 0.9);
const LEADER: Rgba = Rgba::new(0.35, 0.35, 0.35, 0.9);

fn colour(c: Rgba) -> RGBAColor {
    let u = |v: f64| (v.clamp(0.0, 1.0) * 255.0).round() as u8;
    RGBAColor(u(c.r), u(c.g), u(c.b), c.a.clamp(0.0, 1.0))
}

fn err(e: impl std::fmt::Display) -> String {
    format!("drawing failed: {e}")
}

/// Paint everything but the labels' text, every coordinate times `s`.
fn paint<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    f: &Frame,
    s: f64,
) -> Result<(), String> {
    let at = |p: Px| ((p.0 * s).round() as i32, (p.1 * s).round() as i32);
    let stroke = |c: Rgba, w: f64| ShapeStyle {
        color: colour(c),
        filled: false,
        stroke_width: (w * s).round().max(1.0) as u32,
    };
    let fill = |c: Rgba| ShapeStyle { color: colour(c), filled: true, stroke_width: 1 };
    root.fill(&WHITE).map_err(err)?;
    if let Some(floor) = &f.floor {
        root.draw(&Polygon::new(
            floor.pts.iter().map(|&p| at(p)).collect::<Vec<_>>(),
            fill(floor.fill),
        ))
        .map_err(err)?;
    }

    // Each stroke a path of two distinct points: plotters widens a path by
    // mitring its joints, which spikes at a repeated point.
    let segment = |a: (i32, i32), b: (i32, i32), style: ShapeStyle| -> Result<(), String> {
        if a != b {
            root.draw(&PathElement::new(vec![a, b], style)).map_err(err)?;
        }
        Ok(())
    };
    for g in &f.grid {
        segment(at(g.a), at(g.b), stroke(g.colour, g.width))?;
    }
    for p in &f.faces {
        let pts: Vec<(i32, i32)> = p.pts.iter().map(|&q| at(q)).collect();
        root.draw(&Polygon::new(pts.clone(), fill(p.fill))).map_err(err)?;
        for (i, &a) in pts.iter().enumerate() {
            segment(a, pts[(i + 1) % pts.len()], stroke(p.edge, 0.75))?;
        }
    }
    for l in &f.lines {
        segment(at(l.a), at(l.b), stroke(l.colour, l.width))?;
        // Round ends, so that the joints of thick lines (the arm) close.
        let r = l.width * s / 2.0;
        if l.width >= 3.0 {
            for (e, end) in [(l.a, l.ends.0), (l.b, l.ends.1)] {
                if end {
                    root.draw(&Circle::new(at(e), r.round() as i32, fill(l.colour)))
                        .map_err(err)?;
                }
            }
        }
    }
    for p in &f.labels {
        let (l, t, r, b) = p.rect;
        if let Some(to) = p.leader {
            let from = (to.0.clamp(l, r), to.1.clamp(t, b));
            segment(at(from), at(to), stroke(LEADER, 1.0))?;
        }
        root.draw(&Rectangle::new([at((l, t)), at((r, b))], fill(LABEL_FILL))).map_err(err)?;
        root.draw(&Rectangle::new([at((l, t)), at((r, b))], stroke(LABEL_EDGE, 1.0)))
            .map_err(err)?;
    }
    Ok(())
}

/// The frame as an SVG document.
pub(super) fn svg(f: &Frame) -> Result<String, String> {
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (f.width, f.height)).into_drawing_area();
        paint(&root, f, 1.0)?;
        for p in &f.labels {
            let (x, y) = text_origin(p);
            // plotters writes an SVG font size as its size / 1.24 (points to pixels).
            let style = (FAMILY, p.size * 1.24)
                .into_font()
                .color(&colour(p.colour))
                .pos(Pos::new(HPos::Left, VPos::Top));
            root.draw(&Text::new(p.text.clone(), (x.round() as i32, y.round() as i32), style))
                .map_err(err)?;
        }
        root.present().map_err(err)?;
    }
    Ok(out)
}

/// The frame as PNG bytes (8-bit RGB).
pub(super) fn png(f: &Frame) -> Result<Vec<u8>, String> {
    let (w, h) = (f.width as usize, f.height as usize);
    let k = if u64::from(f.width) * u64::from(f.height) <= SUPER_UP_TO { SUPER } else { 1 };
    let (sw, sh) = (f.width * k, f.height * k);
    let mut big = vec![255u8; sw as usize * sh as usize * 3];
    {
        let root = BitMapBackend::with_buffer(&mut big, (sw, sh)).into_drawing_area();
        paint(&root, f, f64::from(k))?;
        root.present().map_err(err)?;
    }
    let k = k as usize;
    let mut rgb = vec![0u8; w * h * 3];
    for y in 0..h {
        for x in 0..w {
            for c in 0..3 {
                let mut sum = 0u32;
                for dy in 0..k {
                    for dx in 0..k {
                        sum += u32::from(big[((y * k + dy) * sw as usize + x * k + dx) * 3 + c]);
                    }
                }
                let n = (k * k) as u32;
                rgb[(y * w + x) * 3 + c] = ((sum + n / 2) / n) as u8;
            }
        }
    }
    draw_text(&mut rgb, f.width, f.height, &f.labels);
    let mut out = Vec::new();
    {
        let mut enc = png::Encoder::new(&mut out, f.width, f.height);
        enc.set_color(png::ColorType::Rgb);
        enc.set_depth(png::BitDepth::Eight);
        let mut writer = enc.write_header().map_err(err)?;
        writer.write_image_data(&rgb).map_err(err)?;
        writer.finish().map_err(err)?;
    }
    Ok(out)
}
