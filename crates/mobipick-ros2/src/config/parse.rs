//! Reading `robot.toml`: a walk over the parsed document with every key's
//! and value's position, so that an unknown field, a wrong type or a value
//! out of range is reported with its field path and line.

use super::{
    ConfigError, PlaceSetting, RobotConfig, ServerSetting, Timeout, COMMANDS, MAX_TIMEOUT_S,
};
use mobipick::{Pose, HEADING_BOUND_RAD, LAB_BOUND_M};
use std::ops::Range;
use toml::de::{DeTable, DeValue};
use toml::Spanned;

/// Said after a timeout's expected form.
const NEVER: &str = "(or \"never\")";

type Entry<'a, 'i> = (&'a Spanned<toml::de::DeString<'i>>, &'a Spanned<DeValue<'i>>);

const TOP: [&str; 12] = [
    "domain_id",
    "namespace",
    "actor_namespace",
    "wait_robot_s",
    "discovery_timeout_s",
    "use_sim_time",
    "clock_watchdog_s",
    "clock_pause_service",
    "restart_window_s",
    "frame",
    "servers",
    "places",
];

struct Doc<'t> {
    file: String,
    text: &'t str,
    lines: std::collections::BTreeMap<String, usize>,
}

impl Doc<'_> {
    fn line(&self, span: Range<usize>) -> usize {
        self.text[..span.start.min(self.text.len())].matches('\n').count() + 1
    }

    fn err(&self, field: &str, span: Range<usize>, message: impl Into<String>) -> ConfigError {
        ConfigError::Invalid {
            file: self.file.clone(),
            line: self.line(span),
            field: field.to_string(),
            message: message.into(),
        }
    }

    /// The value as written in the file (for messages).
    fn written(&self, v: &Spanned<DeValue<'_>>) -> String {
        self.text.get(v.span()).unwrap_or("?").trim().to_string()
    }

    /// The table's entries in file order, unknown keys refused.
    fn entries<'a, 'i>(
        &mut self,
        path: &str,
        table: &'a Spanned<DeValue<'i>>,
        known: Option<&[&str]>,
    ) -> Result<Vec<Entry<'a, 'i>>, ConfigError> {
        let Some(t) = table.get_ref().as_table() else {
            let what = table.get_ref().type_str();
            return Err(self.err(path, table.span(), format!("must be a table, found {what}")));
        };
        self.table_entries(path, t, known)
    }

    fn table_entries<'a, 'i>(
        &mut self,
        path: &str,
        t: &'a DeTable<'i>,
        known: Option<&[&str]>,
    ) -> Result<Vec<Entry<'a, 'i>>, ConfigError> {
        let mut entries: Vec<Entry<'a, 'i>> = t.iter().collect();
        entries.sort_by_key(|(k, _)| k.span().start);
        for (k, _) in &entries {
            let field = join(path, k.get_ref());
            self.lines.insert(field.clone(), self.line(k.span()));
            if let Some(known) = known {
                if !known.contains(&k.get_ref().as_ref()) {
                    return Err(self.err(
                        &field,
                        k.span(),
                        format!("unknown field; expected one of: {}", known.join(", ")),
                    ));
                }
            }
        }
        Ok(entries)
    }

    fn number(
        &self,
        field: &str,
        v: &Spanned<DeValue<'_>>,
        expected: &str,
    ) -> Result<f64, ConfigError> {
        let n = match v.get_ref() {
            DeValue::Integer(i) => {
                i64::from_str_radix(i.as_str(), i.radix()).ok().map(|i| i as f64)
            }
            DeValue::Float(f) => f.as_str().parse::<f64>().ok(),
            other => {
                return Err(self.err(
                    field,
                    v.span(),
                    format!("expected {expected}, found {}", other.type_str()),
                ))
            }
        };
        n.ok_or_else(|| self.err(field, v.span(), format!("{} is not a number", self.written(v))))
    }

    /// A number in `lo..=hi`.
    fn ranged(
        &self,
        field: &str,
        v: &Spanned<DeValue<'_>>,
        (lo, hi): (f64, f64),
        unit: &str,
    ) -> Result<f64, ConfigError> {
        let x = self.number(field, v, &format!("a number ({unit})"))?;
        if !(lo..=hi).contains(&x) {
            return Err(self.err(
                field,
                v.span(),
                format!("{} is out of range {lo}..={hi}", self.written(v)),
            ));
        }
        Ok(x)
    }

    fn string(&self, field: &str, v: &Spanned<DeValue<'_>>) -> Result<String, ConfigError> {
        match v.get_ref().as_str() {
            Some(s) => Ok(s.to_string()),
            None => Err(self.err(
                field,
                v.span(),
                format!("expected a string, found {}", v.get_ref().type_str()),
            )),
        }
    }

    /// A ROS name: `/`-separated tokens of letters, digits and `_`, none
    /// starting with a digit; `absolute` asks for a leading `/`.
    fn ros_name(
        &self,
        field: &str,
        v: &Spanned<DeValue<'_>>,
        absolute: bool,
    ) -> Result<String, ConfigError> {
        let s = self.string(field, v)?;
        let body = s.strip_prefix('/');
        if absolute && body.is_none() {
            return Err(self.err(field, v.span(), format!("`{s}` must start with `/`")));
        }
        let body = body.unwrap_or(&s);
        if absolute && body.is_empty() {
            return Ok("/".into());
        }
        let token_ok = |t: &str| {
            !t.is_empty()
                && !t.starts_with(|c: char| c.is_ascii_digit())
                && t.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
        };
        if !body.split('/').all(token_ok) {
            return Err(self.err(
                field,
                v.span(),
                format!(
                    "`{s}` is not a ROS name (`/`-separated words of letters, digits and `_`, \
                     none starting with a digit)"
                ),
            ));
        }
        Ok(s)
    }
}

fn join(path: &str, key: &str) -> String {
    let plain =
        !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    let key = if plain { key.to_string() } else { format!("\"{key}\"") };
    if path.is_empty() {
        key
    } else {
        format!("{path}.{key}")
    }
}

pub(super) fn parse(text: &str, origin: &str) -> Result<RobotConfig, ConfigError> {
    // Editors on some systems start UTF-8 files with a byte-order mark.
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut doc = Doc { file: origin.to_string(), text, lines: Default::default() };
    let root = DeTable::parse(text).map_err(|e| ConfigError::Syntax {
        file: origin.to_string(),
        line: e.span().map_or(0, |s| doc.line(s)),
        message: e.message().to_string(),
    })?;
    let mut cfg = RobotConfig::default_config();
    cfg.origin = origin.to_string();
    for (k, v) in doc.table_entries("", root.get_ref(), Some(&TOP))? {
        let key = k.get_ref().as_ref();
        match key {
            "domain_id" => {
                let id = doc.number(key, v, "an integer")?;
                if !matches!(v.get_ref(), DeValue::Integer(_)) || !(0.0..=232.0).contains(&id) {
                    return Err(doc.err(
                        key,
                        v.span(),
                        format!("{} is not a ROS domain id (an integer 0..=232)", doc.written(v)),
                    ));
                }
                cfg.domain_id = Some(id as u16);
            }
            "namespace" => cfg.namespace = doc.ros_name(key, v, true)?,
            "actor_namespace" => cfg.actor_namespace = doc.ros_name(key, v, true)?,
            "wait_robot_s" => cfg.wait_robot_s = doc.ranged(key, v, (0.0, 3600.0), "s")?,
            "discovery_timeout_s" => {
                cfg.discovery_timeout_s = doc.ranged(key, v, (0.01, 3600.0), "s")?
            }
            "clock_pause_service" => cfg.clock_pause_service = doc.ros_name(key, v, false)?,
            "clock_watchdog_s" => cfg.clock_watchdog_s = doc.ranged(key, v, (0.1, 3600.0), "s")?,
            "restart_window_s" => cfg.restart_window_s = doc.ranged(key, v, (0.0, 3600.0), "s")?,
            "use_sim_time" => {
                cfg.use_sim_time = v.get_ref().as_bool().ok_or_else(|| {
                    doc.err(
                        key,
                        v.span(),
                        format!("expected true or false, found {}", v.get_ref().type_str()),
                    )
                })?
            }
            "frame" => {
                let f = doc.string(key, v)?;
                if f.trim().is_empty() || f.chars().any(char::is_whitespace) {
                    return Err(doc.err(
                        key,
                        v.span(),
                        format!("`{f}` is not a frame id (a word, e.g. \"map\")"),
                    ));
                }
                cfg.frame = f;
            }
            "servers" => {
                for (name, section) in doc.entries("servers", v, Some(&COMMANDS))? {
                    let path = join("servers", name.get_ref());
                    let setting = server(&mut doc, &path, section)?;
                    cfg.servers.insert(name.get_ref().to_string(), setting);
                }
            }
            "places" => {
                for (name, pose) in doc.entries("places", v, None)? {
                    let path = join("places", name.get_ref());
                    let key = name.get_ref().to_string();
                    let kinds = ["base:", "scan:", "left:", "right:", "back:"];
                    let shape_ok = key == "start"
                        || kinds
                            .iter()
                            .find_map(|k| key.strip_prefix(k))
                            .is_some_and(|t| !t.is_empty());
                    if !shape_ok {
                        return Err(doc.err(
                            &path,
                            name.span(),
                            "is not `start`, `base:<table name>`, `scan:<table name>` or a \
                             declared side (`left:`, `right:`, `back:<table name>`)",
                        ));
                    }
                    cfg.places.push(PlaceSetting { key, pose: place_pose(&mut doc, &path, pose)? });
                }
            }
            _ => unreachable!("keys were checked against TOP"),
        }
    }
    cfg.lines = doc.lines;
    Ok(cfg)
}

fn server(
    doc: &mut Doc<'_>,
    path: &str,
    section: &Spanned<DeValue<'_>>,
) -> Result<ServerSetting, ConfigError> {
    let mut s = ServerSetting::default();
    for (k, v) in doc.entries(path, section, Some(&["action", "timeout_s"]))? {
        let field = join(path, k.get_ref());
        match k.get_ref().as_ref() {
            "action" => s.action = Some(doc.ros_name(&field, v, false)?),
            _ => {
                let never = NEVER;
                s.timeout = Some(match v.get_ref() {
                    DeValue::String(t) if t.as_ref() == "never" => Timeout::Never,
                    DeValue::String(_) => {
                        return Err(doc.err(
                            &field,
                            v.span(),
                            format!("{} is not a number of seconds {never}", doc.written(v)),
                        ))
                    }
                    _ => {
                        let x = doc.number(&field, v, &format!("a number of seconds {never}"))?;
                        if !(0.0..=MAX_TIMEOUT_S).contains(&x) {
                            return Err(doc.err(
                                &field,
                                v.span(),
                                format!(
                                    "{} is out of range 0..={MAX_TIMEOUT_S} {never}",
                                    doc.written(v)
                                ),
                            ));
                        }
                        Timeout::After(x)
                    }
                });
            }
        }
    }
    Ok(s)
}

fn place_pose(
    doc: &mut Doc<'_>,
    path: &str,
    v: &Spanned<DeValue<'_>>,
) -> Result<Pose, ConfigError> {
    let (mut x, mut y, mut yaw) = (None, None, 0.0);
    for (k, val) in doc.entries(path, v, Some(&["x", "y", "yaw"]))? {
        let field = join(path, k.get_ref());
        match k.get_ref().as_ref() {
            "x" => x = Some(doc.ranged(&field, val, (-LAB_BOUND_M, LAB_BOUND_M), "m")?),
            "y" => y = Some(doc.ranged(&field, val, (-LAB_BOUND_M, LAB_BOUND_M), "m")?),
            _ => yaw = doc.ranged(&field, val, (-HEADING_BOUND_RAD, HEADING_BOUND_RAD), "rad")?,
        }
    }
    let missing = |f: &str| {
        doc.err(
            &join(path, f),
            v.span(),
            "missing (a place needs x and y, m; yaw is optional, rad)",
        )
    };
    Ok(Pose::new(x.ok_or_else(|| missing("x"))?, y.ok_or_else(|| missing("y"))?, yaw))
}
