//! Scenario files: the structured walk over a parsed TOML document (with
//! the spans of every key and value, so that a mutation edits the shipped
//! text in place and keeps its comments and layout), and the edits.

use crate::class::Class;
use crate::context::Context;
use crate::site::{replacement, Leaf, Meaning, SetKind, Site};
use mobipick::ranges::pattern_of;
use std::ops::Range;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// Where a field is in the text.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TomlLoc {
    /// The key's span (`None` for an array element).
    pub key: Option<Range<usize>>,
    /// The value's span.
    pub value: Range<usize>,
}

/// Every mutable field of a scenario's text.
pub fn sites(text: &str) -> Result<Vec<Site<TomlLoc>>, String> {
    let doc = DeTable::parse(text).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    walk("", doc.get_ref(), &mut out);
    Ok(out)
}

fn join(prefix: &str, key: &str) -> String {
    if prefix.is_empty() {
        key.to_string()
    } else {
        format!("{prefix}.{key}")
    }
}

fn walk(prefix: &str, table: &DeTable<'_>, out: &mut Vec<Site<TomlLoc>>) {
    for (k, v) in table.iter() {
        let path = join(prefix, k.get_ref());
        let key = Some(k.span());
        match v.get_ref() {
            DeValue::Table(t) => walk(&path, t, out),
            DeValue::Array(a) if a.iter().all(|e| e.get_ref().is_table()) && !a.is_empty() => {
                for (i, e) in a.iter().enumerate() {
                    if let DeValue::Table(t) = e.get_ref() {
                        walk(&format!("{path}[{i}]"), t, out);
                    }
                }
            }
            DeValue::Array(a) => {
                out.push(site(path.clone(), key, v));
                for (i, e) in a.iter().enumerate() {
                    out.push(site(format!("{path}[{i}]"), None, e));
                }
            }
            _ => out.push(site(path, key, v)),
        }
    }
}

fn site(path: String, key: Option<Range<usize>>, v: &Spanned<DeValue<'_>>) -> Site<TomlLoc> {
    let leaf = match v.get_ref() {
        DeValue::Integer(i) => Leaf::Number {
            value: i64::from_str_radix(&i.as_str().replace('_', ""), i.radix()).unwrap_or(0) as f64,
            integer: true,
        },
        DeValue::Float(f) => Leaf::Number {
            value: f.as_str().replace('_', "").parse().unwrap_or(0.0),
            integer: false,
        },
        DeValue::String(s) => Leaf::Text(s.to_string()),
        _ => Leaf::Other,
    };
    let pattern = pattern_of(&path);
    let set = match pattern.as_str() {
        "objects[].class" | "faults[].kind" | "planner.expansion" => Some(SetKind::Tag),
        "objects[].table" | "faults[].table" => Some(SetKind::Reference),
        "perception.default_view[]" | "perception.scan_view[]" => {
            Some(if path.ends_with("[0]") { SetKind::Pan } else { SetKind::Lift })
        }
        _ => None,
    };
    Site {
        path,
        loc: TomlLoc { key, value: v.span() },
        leaf,
        set,
        id: None,
        // Unranged numbers (the seed) are checked as such where they are mutated.
        meaning: Meaning::Ranged,
        removable: true,
        payload: false,
        group: pattern,
    }
}

/// A number as TOML writes it (`nan`, `inf`, `-inf`, `1e300`, `-3.0`, `-4`).
fn number(v: f64, integer: bool) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf" } else { "-inf" }.into()
    } else if integer && v.fract() == 0.0 && v.abs() < 1e15 {
        format!("{}", v as i64)
    } else {
        format!("{v:?}")
    }
}

/// The text with `class` applied at `site`, and the new number if any.
pub fn apply(
    text: &str,
    site: &Site<TomlLoc>,
    class: Class,
    ctx: &Context,
) -> (String, Option<f64>) {
    let v = &site.loc.value;
    let splice = |range: Range<usize>, with: &str| {
        format!("{}{with}{}", &text[..range.start], &text[range.end..])
    };
    match class {
        c if c.is_numeric() => {
            let Leaf::Number { value, integer } = site.leaf else { return (text.into(), None) };
            let new = replacement(c, value);
            // A huge or non-finite value is a float even in an integer field.
            (splice(v.clone(), &number(new, integer && c == Class::Negative)), Some(new))
        }
        Class::OutsideSet => {
            let with = match site.set {
                Some(SetKind::Pan) => ctx.outside_pan.to_string(),
                Some(SetKind::Lift) => ctx.outside_lift.to_string(),
                _ => format!("\"no_such_{}\"", site.leaf_name()),
            };
            (splice(v.clone(), &with), None)
        }
        Class::Deleted => (splice(removal(text, site), ""), None),
        Class::Duplicated => {
            let start = site.loc.key.as_ref().map_or(v.start, |k| k.start);
            let copy = &text[start..v.end];
            let sep = if site.loc.key.is_none() || inline(text, v.end) { ", " } else { "\n" };
            (splice(v.end..v.end, &format!("{sep}{copy}")), None)
        }
        _ => (text.into(), None),
    }
}

/// Whether the value ending at `end` is inside an inline table or array
/// (the next character that is not a space is `,`, `}` or `]`).
fn inline(text: &str, end: usize) -> bool {
    text[end..].trim_start_matches([' ', '\t']).starts_with([',', '}', ']'])
}

/// The span to cut to delete a site: its key and value, and one comma
/// beside them inside an inline table or array.
fn removal(text: &str, site: &Site<TomlLoc>) -> Range<usize> {
    let v = &site.loc.value;
    let start = site.loc.key.as_ref().map_or(v.start, |k| k.start);
    let after = &text[v.end..];
    let gap = after.len() - after.trim_start_matches([' ', '\t']).len();
    if after[gap..].starts_with(',') {
        let rest = &after[gap + 1..];
        let space = rest.len() - rest.trim_start_matches([' ', '\t']).len();
        return start..v.end + gap + 1 + space;
    }
    let before = text[..start].trim_end_matches([' ', '\t']);
    if before.ends_with(',') {
        return before.len() - 1..v.end;
    }
    start..v.end
}

#[cfg(test)]
mod tests {
    use super::*;

    const TEXT: &str = "a = 1.5 # c\nstart = { x = 0.0, y = 2 }\nset = [1, 2, 3]\n\
                        [[tables]]\nname = \"t\"\n";

    fn ctx() -> Context {
        Context::for_tests()
    }

    fn at<'s>(sites: &'s [Site<TomlLoc>], path: &str) -> &'s Site<TomlLoc> {
        sites.iter().find(|s| s.path == path).unwrap_or_else(|| panic!("no site {path}"))
    }

    #[test]
    fn the_walk_finds_every_field_with_its_path() {
        let s = sites(TEXT).unwrap();
        let paths: Vec<&str> = s.iter().map(|s| s.path.as_str()).collect();
        for p in ["a", "start.x", "start.y", "set", "set[0]", "set[2]", "tables[0].name"] {
            assert!(paths.contains(&p), "{p} in {paths:?}");
        }
        assert_eq!(at(&s, "start.y").leaf, Leaf::Number { value: 2.0, integer: true });
        assert_eq!(&TEXT[at(&s, "a").loc.value.clone()], "1.5");
    }

    #[test]
    fn edits_keep_the_rest_of_the_text() {
        let s = sites(TEXT).unwrap();
        let c = ctx();
        let (t, v) = apply(TEXT, at(&s, "a"), Class::Nan, &c);
        assert!(t.starts_with("a = nan # c\n") && v.unwrap().is_nan(), "{t}");
        for (path, class, expected) in [
            ("start.y", Class::Negative, "{ x = 0.0, y = -2 }"),
            ("start.y", Class::Huge, "y = 1e300 }"),
            ("start.x", Class::Deleted, "start = { y = 2 }"),
            ("start.y", Class::Deleted, "start = { x = 0.0 }"),
            ("set[1]", Class::Deleted, "set = [1, 3]"),
            ("set[2]", Class::Duplicated, "set = [1, 2, 3, 3]"),
            ("start.x", Class::Duplicated, "{ x = 0.0, x = 0.0, y = 2 }"),
            ("a", Class::Duplicated, "a = 1.5\na = 1.5 # c\n"),
            ("tables[0].name", Class::Deleted, "[[tables]]\n\n"),
        ] {
            let (t, _) = apply(TEXT, at(&s, path), class, &c);
            assert!(t.contains(expected), "{path} {class}: {t}");
        }
        for (t, _) in [
            apply(TEXT, at(&s, "a"), Class::Duplicated, &c),
            apply(TEXT, at(&s, "start.x"), Class::Duplicated, &c),
        ] {
            assert!(DeTable::parse(&t).is_err(), "a duplicate key is no TOML: {t}");
        }
    }
}
