//! A settings file with only the fitted values changed: every other byte
//! (comments, order, the world's truth) as it was.

use crate::declare::{Estimate, Key};
use crate::CalibrateError;
use std::path::Path;
use toml_edit::{DocumentMut, Item, Table, Value};

/// `text` (the settings file at `path`) with each `(estimate, value)`
/// written at the estimate's key: an existing value replaced keeping its
/// comment and spacing, a missing one added to its table (created at the
/// end of the file if the file has none).
pub fn rewrite(
    path: &Path,
    text: &str,
    values: &[(&Estimate, f64)],
) -> Result<String, CalibrateError> {
    let bad = |what: String| CalibrateError::Settings { path: path.to_path_buf(), what };
    let mut doc: DocumentMut =
        text.parse().map_err(|e: toml_edit::TomlError| bad(e.to_string()))?;
    for (est, v) in values {
        let (table, field) = match &est.key {
            Key::Field { table, field } => {
                let item = doc.entry(table).or_insert_with(|| Item::Table(Table::new()));
                let t = item
                    .as_table_like_mut()
                    .ok_or_else(|| bad(format!("`{table}` is not a table")))?;
                (t, field)
            }
            Key::Item { array, item, field } => {
                let items = doc
                    .get_mut(array)
                    .and_then(Item::as_array_of_tables_mut)
                    .ok_or_else(|| bad(format!("no [[{array}]] to write `{}` in", est.name)))?;
                let t = items
                    .iter_mut()
                    .find(|t| t.get("name").and_then(Item::as_str) == Some(item.as_str()))
                    .ok_or_else(|| {
                        bad(format!("no [[{array}]] named {item:?} to write `{}` in", est.name))
                    })?;
                (t as &mut dyn toml_edit::TableLike, field)
            }
        };
        match table.get_mut(field).and_then(Item::as_value_mut) {
            Some(old) => {
                let decor = old.decor().clone();
                *old = Value::from(*v);
                *old.decor_mut() = decor;
            }
            None => {
                table.insert(field, toml_edit::value(*v));
            }
        }
    }
    Ok(doc.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::declare::EstimateKind;

    fn est(key: Key) -> Estimate {
        Estimate {
            name: "x".into(),
            kind: EstimateKind::Probability,
            prior: 0.5,
            doc: String::new(),
            informed_by: Vec::new(),
            key,
            range: (0.0, 1.0),
        }
    }

    const TEXT: &str = "# head\ntrial = \"t\"\n\n[estimates]   # the expert\nspeed = 0.4       # m/s\n\n[truth]\nspeed = 0.5\n\n[[objects]]\nname = \"a\"\nsuccess = 0.9 # expert\n\n[[objects]]\nname = \"b\"\nsuccess = 0.8\n";

    #[test]
    fn only_the_values_change() {
        let speed = est(Key::Field { table: "estimates".into(), field: "speed".into() });
        let b =
            est(Key::Item { array: "objects".into(), item: "b".into(), field: "success".into() });
        let out = rewrite(Path::new("f.toml"), TEXT, &[(&speed, 0.45), (&b, 0.6)]).unwrap();
        let expect =
            TEXT.replace("speed = 0.4 ", "speed = 0.45 ").replace("success = 0.8", "success = 0.6");
        assert_eq!(out, expect);
    }

    #[test]
    fn a_missing_field_is_added_to_its_table() {
        let grasp = est(Key::Field { table: "estimates".into(), field: "grasp_time".into() });
        let out = rewrite(Path::new("f.toml"), TEXT, &[(&grasp, 12.5)]).unwrap();
        assert!(out.contains("speed = 0.4       # m/s\ngrasp_time = 12.5\n"), "{out}");
        assert!(out.contains("[truth]\nspeed = 0.5\n"));
        let none = "trial = \"t\"\n";
        let out = rewrite(Path::new("f.toml"), none, &[(&grasp, 12.5)]).unwrap();
        assert_eq!(out, "trial = \"t\"\n\n[estimates]\ngrasp_time = 12.5\n");
    }

    #[test]
    fn a_missing_item_is_an_error_naming_the_file() {
        let c =
            est(Key::Item { array: "objects".into(), item: "c".into(), field: "success".into() });
        let e = rewrite(Path::new("f.toml"), TEXT, &[(&c, 0.6)]).unwrap_err();
        assert!(e.to_string().starts_with("f.toml: no [[objects]] named \"c\""), "{e}");
    }
}
