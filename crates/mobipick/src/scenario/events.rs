//! Changes of the lab that the robot does not make: a person moves an
//! object, an object appears or disappears, a table cannot be reached for a
//! while. Each happens at a time, or right after the robot perceives a
//! given table. The simulated world applies them; the robot learns of them
//! only through what it perceives.

use super::raw::Checker;
use super::ScenarioError;
use crate::{ObjId, TableId};
use serde::{Deserialize, Serialize};
use toml::Spanned;

/// When a world event happens.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Trigger {
    /// At this time since the start, s.
    At(f64),
    /// Right after the robot's first successful `perceive_table` of this table.
    AfterPerceived(TableId),
    /// Right after the robot's first successful `perceive_table` of this
    /// table from its base pose: the look that starts its collection.
    AfterBasePerceived(TableId),
}

/// What changes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Change {
    /// A person puts the object on a table, at a table-local position
    /// (from wherever it is; from the gripper it is taken away).
    Move {
        /// The object.
        object: ObjId,
        /// The table it ends on.
        table: TableId,
        /// Table-local x, m.
        x: f64,
        /// Table-local y, m.
        y: f64,
    },
    /// The object appears where the file puts it (until then it is absent).
    Appear {
        /// The object.
        object: ObjId,
    },
    /// The object is taken away (from a table, a box or the gripper).
    Disappear {
        /// The object.
        object: ObjId,
    },
    /// Drives to the table's places fail for this long.
    Block {
        /// The table.
        table: TableId,
        /// How long, s.
        duration: f64,
    },
    /// The robot is restarted (its software: a crash, a power cycle): the
    /// command it runs fails, an operator brings it back to its start with
    /// the gripper emptied (what it held put back where it was grasped),
    /// and the robot tells the actor, whose belief is then stale.
    Restart,
}

/// One change of the lab and when it happens.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorldEvent {
    /// When.
    pub when: Trigger,
    /// What.
    pub change: Change,
}

/// An event as written: one flat table (fields keep their positions).
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct RawEvent {
    kind: Spanned<EventKind>,
    object: Option<Spanned<String>>,
    table: Option<Spanned<String>>,
    x: Option<Spanned<f64>>,
    y: Option<Spanned<f64>>,
    at: Option<Spanned<f64>>,
    after_perceived: Option<Spanned<String>>,
    after_base_perceived: Option<Spanned<String>>,
    duration: Option<Spanned<f64>>,
}

#[derive(Clone, Copy, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
enum EventKind {
    Move,
    Appear,
    Disappear,
    Block,
    Restart,
}

impl EventKind {
    fn name(self) -> &'static str {
        match self {
            EventKind::Move => "move",
            EventKind::Appear => "appear",
            EventKind::Disappear => "disappear",
            EventKind::Block => "block",
            EventKind::Restart => "restart",
        }
    }
    /// The fields this kind needs (besides its trigger).
    fn fields(self) -> &'static [&'static str] {
        match self {
            EventKind::Move => &["object", "table", "x", "y"],
            EventKind::Appear | EventKind::Disappear => &["object"],
            EventKind::Block => &["table", "duration"],
            EventKind::Restart => &[],
        }
    }
}

/// The names a scenario's events may refer to, with the table tops' sizes.
pub(super) struct Names<'a> {
    /// Table names and (depth, width), m.
    pub tables: Vec<(&'a str, f64, f64)>,
    /// Object names.
    pub objects: Vec<&'a str>,
}

/// Check and resolve `raw` (the file's `[[events]]`).
pub(super) fn resolve(
    ck: &Checker<'_>,
    raw: &[Spanned<RawEvent>],
    names: &Names<'_>,
) -> Result<Vec<WorldEvent>, ScenarioError> {
    if raw.len() > super::MAX_EVENTS {
        return ck.invalid(
            format!("events[{}]", super::MAX_EVENTS),
            raw[super::MAX_EVENTS].span(),
            format!(
                "a scenario may list at most {} events, this one lists {}",
                super::MAX_EVENTS,
                raw.len()
            ),
        );
    }
    let mut out = Vec::with_capacity(raw.len());
    let mut appearing: Vec<ObjId> = Vec::new();
    for (i, e) in raw.iter().enumerate() {
        let ev = e.get_ref();
        let kind = *ev.kind.get_ref();
        let field = |f: &str| format!("events[{i}].{f}");
        let given: [(&str, Option<std::ops::Range<usize>>); 5] = [
            ("object", ev.object.as_ref().map(Spanned::span)),
            ("table", ev.table.as_ref().map(Spanned::span)),
            ("x", ev.x.as_ref().map(Spanned::span)),
            ("y", ev.y.as_ref().map(Spanned::span)),
            ("duration", ev.duration.as_ref().map(Spanned::span)),
        ];
        for (name, span) in &given {
            let needed = kind.fields().contains(name);
            match span {
                Some(s) if !needed => {
                    return ck.invalid(
                        field(name),
                        s.clone(),
                        format!("a `{}` event has no `{name}`", kind.name()),
                    )
                }
                None if needed => {
                    return ck.invalid(
                        field(name),
                        e.span(),
                        format!("a `{}` event needs `{name}`", kind.name()),
                    )
                }
                _ => {}
            }
        }
        let table_id = |s: &Spanned<String>, f: &str| -> Result<TableId, ScenarioError> {
            match names.tables.iter().position(|t| t.0 == s.get_ref()) {
                Some(k) => Ok(TableId(k as u8)),
                None => ck.invalid(field(f), s.span(), format!("no table named `{}`", s.get_ref())),
            }
        };
        let given: Vec<(&str, &Spanned<String>)> = [
            ("after_perceived", ev.after_perceived.as_ref()),
            ("after_base_perceived", ev.after_base_perceived.as_ref()),
        ]
        .into_iter()
        .filter_map(|(k, v)| v.map(|v| (k, v)))
        .collect();
        let when = match (&ev.at, given.as_slice()) {
            (Some(at), []) => Trigger::At(ck.range(&field("at"), at)?),
            (None, [("after_perceived", tb)]) => {
                Trigger::AfterPerceived(table_id(tb, "after_perceived")?)
            }
            (None, [(_, tb)]) => Trigger::AfterBasePerceived(table_id(tb, "after_base_perceived")?),
            (None, []) => return ck.invalid(
                field("at"),
                e.span(),
                "an event needs `at` (s), `after_perceived` or `after_base_perceived` (a table)",
            ),
            (_, [.., (k, tb)]) => return ck.invalid(
                field(k),
                tb.span(),
                "give one trigger (`at`, `after_perceived` or `after_base_perceived`), not both",
            ),
        };
        let object = match &ev.object {
            None => None,
            Some(o) => match names.objects.iter().position(|n| *n == o.get_ref()) {
                Some(k) => Some(ObjId(k as u8)),
                None => {
                    return ck.invalid(
                        field("object"),
                        o.span(),
                        format!("no object named `{}`", o.get_ref()),
                    )
                }
            },
        };
        let need = "checked above: the kind needs it";
        let change = match kind {
            EventKind::Move => {
                let tb = ev.table.as_ref().expect(need);
                let table = table_id(tb, "table")?;
                let (_, depth, width) = names.tables[table.0 as usize];
                // Not a range of its own: the table's top bounds it.
                let (x, y) =
                    (*ev.x.as_ref().expect(need).get_ref(), *ev.y.as_ref().expect(need).get_ref());
                if !(x.abs() <= depth / 2.0 && y.abs() <= width / 2.0) {
                    return ck.invalid(
                        field("x"),
                        ev.x.as_ref().expect(need).span(),
                        format!(
                            "({x}, {y}) is not on the top of `{}` ({depth} x {width} m, x and y from its centre)",
                            tb.get_ref()
                        ),
                    );
                }
                Change::Move { object: object.expect(need), table, x, y }
            }
            EventKind::Appear => {
                let o = object.expect(need);
                if appearing.contains(&o) {
                    return ck.invalid(
                        field("object"),
                        ev.object.as_ref().expect(need).span(),
                        "an object appears once",
                    );
                }
                appearing.push(o);
                Change::Appear { object: o }
            }
            EventKind::Disappear => Change::Disappear { object: object.expect(need) },
            EventKind::Block => {
                let table = table_id(ev.table.as_ref().expect(need), "table")?;
                let duration = ck.range(&field("duration"), ev.duration.as_ref().expect(need))?;
                Change::Block { table, duration }
            }
            EventKind::Restart => Change::Restart,
        };
        out.push(WorldEvent { when, change });
    }
    Ok(out)
}
