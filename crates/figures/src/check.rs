//! Minimal validators for the files this crate writes (and for tests of
//! callers): an SVG document must be well-formed XML with an `svg` root; a
//! PNG file must start with the signature and a sane IHDR chunk.

use crate::error::FigureError;
use std::collections::BTreeMap;

/// What [`check_svg`] found.
#[derive(Clone, Debug, PartialEq)]
pub struct SvgSummary {
    /// The `width` attribute of the root, if a number.
    pub width: Option<f64>,
    /// The `height` attribute of the root, if a number.
    pub height: Option<f64>,
    /// How many elements of each name (the root included).
    pub elements: BTreeMap<String, usize>,
}

impl SvgSummary {
    /// How many `<name ...>` elements the document holds.
    pub fn count(&self, name: &str) -> usize {
        self.elements.get(name).copied().unwrap_or(0)
    }
}

fn bad_svg(message: impl Into<String>) -> FigureError {
    FigureError::Malformed { format: "SVG", message: message.into() }
}

fn is_name_char(c: char) -> bool {
    c.is_alphanumeric() || matches!(c, '_' | ':' | '-' | '.')
}

/// Check that `text` is a well-formed XML document whose one root element is
/// `svg`: tags balanced and properly nested, attribute values quoted,
/// nothing but whitespace, comments and declarations outside the root.
pub fn check_svg(text: &str) -> Result<SvgSummary, FigureError> {
    let mut stack: Vec<&str> = Vec::new();
    let mut elements = BTreeMap::new();
    let mut root_done = false;
    let mut root_attrs: &str = "";
    let mut rest = text;
    let mut offset = 0usize;
    loop {
        let Some(lt) = rest.find('<') else {
            if !rest.trim().is_empty() && stack.is_empty() {
                return Err(bad_svg("text after the root element"));
            }
            break;
        };
        let between = &rest[..lt];
        if stack.is_empty() && !between.trim().is_empty() {
            return Err(bad_svg(format!("text outside the root element at byte {offset}")));
        }
        let tag = &rest[lt..];
        let at = offset + lt;
        let consumed;
        if let Some(body) = tag.strip_prefix("<!--") {
            let end = body.find("-->").ok_or_else(|| bad_svg("unterminated comment"))?;
            consumed = 4 + end + 3;
        } else if let Some(body) = tag.strip_prefix("<?") {
            let end = body.find("?>").ok_or_else(|| bad_svg("unterminated declaration"))?;
            consumed = 2 + end + 2;
        } else if tag.starts_with("<!") {
            if !stack.is_empty() || root_done {
                return Err(bad_svg(format!("declaration inside the document at byte {at}")));
            }
            let end = tag.find('>').ok_or_else(|| bad_svg("unterminated declaration"))?;
            consumed = end + 1;
        } else if let Some(body) = tag.strip_prefix("</") {
            let end = body.find('>').ok_or_else(|| bad_svg("unterminated closing tag"))?;
            let name = body[..end].trim();
            match stack.pop() {
                Some(open) if open == name => {}
                Some(open) => {
                    return Err(bad_svg(format!(
                        "</{name}> at byte {at} closes <{open}>, not <{name}>"
                    )))
                }
                None => return Err(bad_svg(format!("</{name}> at byte {at} closes nothing"))),
            }
            if stack.is_empty() {
                root_done = true;
            }
            consumed = 2 + end + 1;
        } else {
            let body = &tag[1..];
            let name_len = body.find(|c: char| !is_name_char(c)).unwrap_or(body.len());
            let name = &body[..name_len];
            if name.is_empty() {
                return Err(bad_svg(format!("`<` without a tag name at byte {at}")));
            }
            // Attributes up to the closing `>`, honouring quotes.
            let mut quote = None;
            let mut end = None;
            for (i, c) in body[name_len..].char_indices() {
                match (quote, c) {
                    (None, '"' | '\'') => quote = Some(c),
                    (Some(q), c) if c == q => quote = None,
                    (None, '<') => return Err(bad_svg(format!("`<` inside tag <{name}>"))),
                    (None, '>') => {
                        end = Some(name_len + i);
                        break;
                    }
                    _ => {}
                }
            }
            let end = end.ok_or_else(|| bad_svg(format!("unterminated tag <{name}>")))?;
            let attrs = &body[name_len..end];
            let self_closing = attrs.trim_end().ends_with('/');
            check_attributes(name, attrs.trim_end().trim_end_matches('/'))?;
            if stack.is_empty() {
                if root_done {
                    return Err(bad_svg(format!("a second root element <{name}>")));
                }
                if name != "svg" {
                    return Err(bad_svg(format!("the root element is <{name}>, not <svg>")));
                }
                root_attrs = attrs;
            }
            *elements.entry(name.to_string()).or_insert(0) += 1;
            if self_closing {
                if stack.is_empty() {
                    root_done = true;
                }
            } else {
                stack.push(name);
            }
            consumed = 1 + end + 1;
        }
        offset = at + consumed;
        rest = &text[offset..];
    }
    if let Some(open) = stack.last() {
        return Err(bad_svg(format!("<{open}> is never closed")));
    }
    if !root_done {
        return Err(bad_svg("no root element"));
    }
    Ok(SvgSummary {
        width: attribute(root_attrs, "width").and_then(|v| v.trim_end_matches("px").parse().ok()),
        height: attribute(root_attrs, "height").and_then(|v| v.trim_end_matches("px").parse().ok()),
        elements,
    })
}

/// Attributes are `name="value"` or `name='value'` pairs.
fn check_attributes(tag: &str, mut s: &str) -> Result<(), FigureError> {
    loop {
        s = s.trim_start();
        if s.is_empty() {
            return Ok(());
        }
        let name_len = s.find(|c: char| !is_name_char(c)).unwrap_or(s.len());
        if name_len == 0 {
            return Err(bad_svg(format!("bad attribute in <{tag}>: `{s}`")));
        }
        let after = s[name_len..].trim_start();
        let Some(value) = after.strip_prefix('=') else {
            return Err(bad_svg(format!("attribute without a value in <{tag}>")));
        };
        let value = value.trim_start();
        let q = value.chars().next().filter(|c| *c == '"' || *c == '\'');
        let Some(q) = q else {
            return Err(bad_svg(format!("unquoted attribute value in <{tag}>")));
        };
        let close = value[1..].find(q).ok_or_else(|| bad_svg("unterminated attribute value"))?;
        s = &value[1 + close + 1..];
    }
}

fn attribute<'a>(attrs: &'a str, name: &str) -> Option<&'a str> {
    let mut s = attrs;
    while let Some(i) = s.find(name) {
        let before_ok = i == 0 || s[..i].ends_with(char::is_whitespace);
        let after = s[i + name.len()..].trim_start();
        if before_ok {
            if let Some(v) = after.strip_prefix('=') {
                let v = v.trim_start();
                let q = v.chars().next()?;
                let end = v[1..].find(q)?;
                return Some(&v[1..1 + end]);
            }
        }
        s = &s[i + name.len()..];
    }
    None
}

/// What [`check_png`] found in the IHDR chunk.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PngInfo {
    /// Width, pixels.
    pub width: u32,
    /// Height, pixels.
    pub height: u32,
    /// Bits per sample.
    pub bit_depth: u8,
    /// PNG colour type (2 = RGB, 6 = RGBA...).
    pub color_type: u8,
}

/// The eight bytes every PNG file starts with.
pub const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', b'\r', b'\n', 0x1a, b'\n'];

fn bad_png(message: impl Into<String>) -> FigureError {
    FigureError::Malformed { format: "PNG", message: message.into() }
}

/// Check the PNG signature and the IHDR chunk (first, 13 bytes, non-zero
/// dimensions, a valid depth for its colour type, its CRC), and that the
/// file ends with an IEND chunk.
pub fn check_png(bytes: &[u8]) -> Result<PngInfo, FigureError> {
    if bytes.len() < 8 + 25 + 12 {
        return Err(bad_png(format!("{} bytes is too short", bytes.len())));
    }
    if bytes[..8] != PNG_SIGNATURE {
        return Err(bad_png("no PNG signature"));
    }
    let be = |b: &[u8]| u32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    let len = be(&bytes[8..12]);
    if &bytes[12..16] != b"IHDR" || len != 13 {
        return Err(bad_png("the first chunk is not a 13-byte IHDR"));
    }
    let data = &bytes[16..29];
    let crc = be(&bytes[29..33]);
    if crc32(&bytes[12..29]) != crc {
        return Err(bad_png("IHDR checksum mismatch"));
    }
    let (width, height, bit_depth, color_type) =
        (be(&data[0..4]), be(&data[4..8]), data[8], data[9]);
    if width == 0 || height == 0 || width > i32::MAX as u32 || height > i32::MAX as u32 {
        return Err(bad_png(format!("bad dimensions {width} x {height}")));
    }
    let depth_ok = match color_type {
        0 => matches!(bit_depth, 1 | 2 | 4 | 8 | 16),
        3 => matches!(bit_depth, 1 | 2 | 4 | 8),
        2 | 4 | 6 => matches!(bit_depth, 8 | 16),
        _ => false,
    };
    if !depth_ok {
        return Err(bad_png(format!("bit depth {bit_depth} with colour type {color_type}")));
    }
    if &bytes[bytes.len() - 8..bytes.len() - 4] != b"IEND" {
        return Err(bad_png("no IEND chunk at the end"));
    }
    Ok(PngInfo { width, height, bit_depth, color_type })
}

/// CRC-32 (IEEE), as PNG chunks use it.
fn crc32(data: &[u8]) -> u32 {
    let mut crc = 0xffff_ffffu32;
    for &b in data {
        crc ^= u32::from(b);
        for _ in 0..8 {
            crc = if crc & 1 != 0 { (crc >> 1) ^ 0xedb8_8320 } else { crc >> 1 };
        }
    }
    !crc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn well_formed_svg() {
        let doc = r#"<?xml version="1.0"?>
<!-- a comment -->
<svg width="40" height="30px" xmlns="http://www.w3.org/2000/svg">
  <rect x="0" y="0" width="4" height="4"/>
  <g><circle cx='1' cy="1" r="1"></circle><text x="2">a &gt; b</text></g>
</svg>
"#;
        let s = check_svg(doc).unwrap();
        assert_eq!(s.count("svg"), 1);
        assert_eq!(s.count("rect"), 1);
        assert_eq!(s.count("circle"), 1);
        assert_eq!(s.count("polyline"), 0);
        assert_eq!((s.width, s.height), (Some(40.0), Some(30.0)));
    }

    #[test]
    fn malformed_svg() {
        for (doc, why) in [
            ("", "no root"),
            ("<html></html>", "not svg"),
            ("<svg><g></svg>", "crossed"),
            ("<svg><g></g>", "unclosed"),
            ("<svg></svg><svg></svg>", "two roots"),
            ("<svg></svg></svg>", "closes nothing"),
            ("<svg x=1></svg>", "unquoted"),
            ("<svg x=\"1></svg>", "unterminated"),
            ("hello <svg></svg>", "text outside"),
            ("<svg><rect width=\"1\"</svg>", "< in tag"),
            ("<svg><!-- </svg>", "comment"),
            ("<svg>< rect/></svg>", "no name"),
        ] {
            assert!(
                matches!(check_svg(doc), Err(FigureError::Malformed { format: "SVG", .. })),
                "{why}: {doc}"
            );
        }
        assert!(check_svg("<svg/>").is_ok());
    }

    #[test]
    fn png_header() {
        let png = crate::render::encode_png(&[0u8; 3 * 6 * 4], 6, 4).unwrap();
        let info = check_png(&png).unwrap();
        assert_eq!(info, PngInfo { width: 6, height: 4, bit_depth: 8, color_type: 2 });
        assert!(check_png(&png[..20]).is_err());
        let mut bad = png.clone();
        bad[0] = 0;
        assert!(check_png(&bad).is_err());
        let mut bad = png.clone();
        bad[17] ^= 1; // width changed, CRC now wrong
        assert!(check_png(&bad).is_err());
        let mut bad = png;
        let n = bad.len();
        bad[n - 6] = b'X';
        assert!(check_png(&bad).is_err());
        assert_eq!(crc32(b"IEND"), 0xae42_6082);
    }
}
