//! A settings file with only the fitted values changed: every other byte
//! (comments, order, the world's truth) as it was.

use crate::declare::Key;
use crate::CalibrateError;
use std::path::Path;
use toml_edit::{DocumentMut, Item, Table, TableLike, Value};

/// `text` (the settings file at `path`) with each `(key, value)` written:
/// an existing value replaced keeping its comment and spacing, a missing
/// one added to its table (created at the end of the file if the file has
/// none).
pub fn rewrite(path: &Path, text: &str, values: &[(&Key, f64)]) -> Result<String, CalibrateError> {
    let bad = |what: String| CalibrateError::Settings { path: path.to_path_buf(), what };
    let mut doc: DocumentMut =
        text.parse().map_err(|e: toml_edit::TomlError| bad(e.to_string()))?;
    for (key, v) in values {
        let (table, field) = match key {
            Key::Field { table, field } => (table_at(&mut doc, table).map_err(bad)?, field),
            Key::Element { table, field, index } => {
                let t = table_at(&mut doc, table).map_err(bad)?;
                let old = t
                    .get_mut(field)
                    .and_then(Item::as_array_mut)
                    .and_then(|a| a.get_mut(*index))
                    .ok_or_else(|| bad(format!("no {key} to write")))?;
                replace(old, *v);
                continue;
            }
            Key::Item { array, by, item, field } => {
                let (parent, name) = match array.rsplit_once('.') {
                    Some((p, n)) => (Some(p), n),
                    None => (None, array.as_str()),
                };
                let mut t: &mut dyn TableLike = doc.as_table_mut();
                for part in parent.into_iter().flat_map(|p| p.split('.')) {
                    t = t
                        .get_mut(part)
                        .and_then(Item::as_table_like_mut)
                        .ok_or_else(|| bad(format!("no [{part}] to write {key} in")))?;
                }
                let items = t
                    .get_mut(name)
                    .and_then(Item::as_array_of_tables_mut)
                    .ok_or_else(|| bad(format!("no [[{array}]] to write {key} in")))?;
                let t = items
                    .iter_mut()
                    .find(|t| t.get(by).and_then(Item::as_str) == Some(item.as_str()))
                    .ok_or_else(|| {
                        bad(format!("no [[{array}]] with {by} = {item:?} to write {field} in"))
                    })?;
                (t as &mut dyn TableLike, field)
            }
        };
        match table.get_mut(field).and_then(Item::as_value_mut) {
            Some(old) => replace(old, *v),
            None => {
                table.insert(field, toml_edit::value(*v));
            }
        }
    }
    Ok(doc.to_string())
}

/// The table at a dotted path, made (at the end of the file) where missing.
fn table_at<'d>(doc: &'d mut DocumentMut, path: &str) -> Result<&'d mut dyn TableLike, String> {
    let mut t: &mut dyn TableLike = doc.as_table_mut();
    for part in path.split('.') {
        let item = t.entry(part).or_insert(Item::Table(Table::new()));
        t = item.as_table_like_mut().ok_or_else(|| format!("`{path}` is not a table"))?;
    }
    Ok(t)
}

/// A value replaced, its comment and spacing kept.
fn replace(old: &mut Value, v: f64) {
    let decor = old.decor().clone();
    *old = Value::from(v);
    *old.decor_mut() = decor;
}

#[cfg(test)]
mod tests {
    use super::*;
    const TEXT: &str = "# head\ntrial = \"t\"\n\n[estimates]   # the expert\nspeed = 0.4       # m/s\n\n[truth]\nspeed = 0.5\n\n[[objects]]\nname = \"a\"\nsuccess = 0.9 # expert\n\n[[objects]]\nname = \"b\"\nsuccess = 0.8\n";

    #[test]
    fn only_the_values_change() {
        let speed = Key::Field { table: "estimates".into(), field: "speed".into() };
        let b = Key::Item {
            array: "objects".into(),
            by: "name".into(),
            item: "b".into(),
            field: "success".into(),
        };
        let out = rewrite(Path::new("f.toml"), TEXT, &[(&speed, 0.45), (&b, 0.6)]).unwrap();
        let expect =
            TEXT.replace("speed = 0.4 ", "speed = 0.45 ").replace("success = 0.8", "success = 0.6");
        assert_eq!(out, expect);
    }

    #[test]
    fn a_missing_field_is_added_to_its_table() {
        let grasp = Key::Field { table: "estimates".into(), field: "grasp_time".into() };
        let out = rewrite(Path::new("f.toml"), TEXT, &[(&grasp, 12.5)]).unwrap();
        assert!(out.contains("speed = 0.4       # m/s\ngrasp_time = 12.5\n"), "{out}");
        assert!(out.contains("[truth]\nspeed = 0.5\n"));
        let none = "trial = \"t\"\n";
        let out = rewrite(Path::new("f.toml"), none, &[(&grasp, 12.5)]).unwrap();
        assert_eq!(out, "trial = \"t\"\n\n[estimates]\ngrasp_time = 12.5\n");
    }

    #[test]
    fn dotted_paths_reach_nested_tables_and_arrays() {
        let text = "[map]\nname = \"m\"\n\n[[map.doors]]\ndoor = \"A\"\np = 0.5\n\n[[map.doors]]\ndoor = \"B\"\np = 0.2 # feared\n\n[model]\nx = 1.0\n";
        let b = Key::Item {
            array: "map.doors".into(),
            by: "door".into(),
            item: "B".into(),
            field: "p".into(),
        };
        let x = Key::Field { table: "model".into(), field: "x".into() };
        let out = rewrite(Path::new("f.toml"), text, &[(&b, 0.9), (&x, 2.0)]).unwrap();
        assert_eq!(out, text.replace("p = 0.2", "p = 0.9").replace("x = 1.0", "x = 2.0"));
    }

    #[test]
    fn array_elements_are_replaced_in_place() {
        let text = "[estimates]\nunlatch_s = [5.0, 3.0] # handle, shove\n";
        let shove = Key::Element { table: "estimates".into(), field: "unlatch_s".into(), index: 1 };
        let out = rewrite(Path::new("f.toml"), text, &[(&shove, 3.3)]).unwrap();
        assert_eq!(out, "[estimates]\nunlatch_s = [5.0, 3.3] # handle, shove\n");
        let far = Key::Element { table: "estimates".into(), field: "unlatch_s".into(), index: 2 };
        assert!(rewrite(Path::new("f.toml"), text, &[(&far, 1.0)]).is_err());
    }

    #[test]
    fn a_missing_item_is_an_error_naming_the_file() {
        let c = Key::Item {
            array: "objects".into(),
            by: "name".into(),
            item: "c".into(),
            field: "success".into(),
        };
        let e = rewrite(Path::new("f.toml"), TEXT, &[(&c, 0.6)]).unwrap_err();
        assert!(e.to_string().starts_with("f.toml: no [[objects]] with name = \"c\""), "{e}");
    }
}
