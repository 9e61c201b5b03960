//! Raw byte mutations: a flipped bit, inserted or deleted bytes, a cut,
//! a byte-order mark. They know nothing of the format.

use crate::class::Class;

/// Bytes worth inserting: the format's own punctuation, line ends, a NUL,
/// bytes that cannot start a UTF-8 character, and a quote.
const INTERESTING: &[u8] = b"\"'[]{},:=#\n\r\t\\ 0-.e\x00\xff\xc3";

/// The UTF-8 byte-order mark.
pub const BOM: &[u8] = b"\xEF\xBB\xBF";

/// `input` with the raw `class` applied; `a`, `b` are the case's draws.
pub fn apply(input: &[u8], class: Class, a: u64, b: u64) -> Vec<u8> {
    let n = input.len();
    let at = |x: u64, len: usize| if len == 0 { 0 } else { (x % len as u64) as usize };
    let mut out = input.to_vec();
    match class {
        Class::ByteFlip if n > 0 => {
            let i = at(a, n);
            out[i] ^= 1 << (b % 8);
        }
        Class::ByteInsert => {
            let i = at(a, n + 1);
            let count = 1 + (b >> 8) as usize % 4;
            let bytes: Vec<u8> = (0..count)
                .map(|k| {
                    let r = b.rotate_left(13 * k as u32);
                    if r.is_multiple_of(3) {
                        (r >> 16) as u8
                    } else {
                        INTERESTING[at(r >> 20, INTERESTING.len())]
                    }
                })
                .collect();
            out.splice(i..i, bytes);
        }
        Class::ByteDelete if n > 0 => {
            let i = at(a, n);
            let len = (1 + (b % 8) as usize).min(n - i);
            out.drain(i..i + len);
        }
        // Anywhere, the empty input included (one case in 64).
        Class::Truncate => {
            let keep = if b.is_multiple_of(64) { 0 } else { at(a, n.max(1)) };
            out.truncate(keep);
        }
        Class::Bom => {
            // Mostly at the start (which readers skip), else at a line's start.
            let i = if !b.is_multiple_of(4) {
                0
            } else {
                let starts: Vec<usize> = std::iter::once(0)
                    .chain(
                        input.iter().enumerate().filter(|(_, &c)| c == b'\n').map(|(i, _)| i + 1),
                    )
                    .filter(|&i| i < n)
                    .collect();
                starts[at(a, starts.len())]
            };
            out.splice(i..i, BOM.iter().copied());
        }
        _ => {}
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_class_changes_the_bytes_as_it_says() {
        let text = b"a = 1\nb = 2\n";
        let flip = apply(text, Class::ByteFlip, 4, 0);
        assert_eq!(flip.len(), text.len());
        assert_eq!(flip.iter().zip(text).filter(|(x, y)| x != y).count(), 1);
        assert!(apply(text, Class::ByteInsert, 3, 0x1234_5678).len() > text.len());
        assert!(apply(text, Class::ByteDelete, 3, 2).len() < text.len());
        assert_eq!(apply(text, Class::Truncate, 5, 1), b"a = 1");
        assert!(apply(text, Class::Truncate, 5, 64).is_empty());
        assert!(apply(text, Class::Bom, 0, 1).starts_with(BOM));
        let mid = apply(text, Class::Bom, 1, 4);
        assert!(mid.starts_with(b"a = 1\n\xEF\xBB\xBFb"), "{mid:?}");
        assert!(apply(b"", Class::ByteFlip, 3, 3).is_empty());
    }
}
