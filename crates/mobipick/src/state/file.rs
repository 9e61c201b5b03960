//! The state as files and logs write it: every field named, each object's
//! probabilities elsewhere inside its belief, and the counts of objects
//! and tables beside the lists. Reading checks that the lists agree with
//! the counts; files written before the state was sized by the scenario
//! held 16 objects and 8 tables whatever the lab, and still read when the
//! entries past the counts are the unused ones.

use super::{Belief, Pose, State};
use crate::types::{ArmPose, ObjId, ObjSet, ObjectClass, Place, TableId, TableSet};
use serde::{Deserialize, Deserializer, Serialize};

/// An `Option` field read from a file must be written out (`null` when
/// absent): with this, a field left out is an error, not a silent `None`.
fn required<'de, D: Deserializer<'de>, T: Deserialize<'de>>(d: D) -> Result<Option<T>, D::Error> {
    Option::deserialize(d)
}

/// One object's belief as written.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct BeliefFile {
    class: ObjectClass,
    #[serde(deserialize_with = "required")]
    pose: Option<Pose>,
    fine: bool,
    #[serde(deserialize_with = "required")]
    on: Option<TableId>,
    #[serde(deserialize_with = "required")]
    inside: Option<ObjId>,
    #[serde(deserialize_with = "required")]
    origin: Option<TableId>,
    delivered: bool,
    here: f32,
    elsewhere: Vec<f32>,
    missed: bool,
    seen_from: u8,
}

/// The state as written.
#[derive(Clone, Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub(super) struct StateFile {
    base: Pose,
    #[serde(deserialize_with = "required")]
    at: Option<Place>,
    objects: Vec<BeliefFile>,
    n_objects: usize,
    target: TableId,
    n_tables: usize,
    #[serde(deserialize_with = "required")]
    holding: Option<ObjId>,
    not_visited: TableSet,
    collected: Vec<ObjSet>,
    pan: i16,
    lift: i16,
    arm: ArmPose,
    estop: bool,
    left: TableSet,
    looked: Vec<u64>,
    scanned: TableSet,
    /// Absent from a file (and left out when false, so logs of runs
    /// without a restart are as before): false.
    #[serde(default, skip_serializing_if = "std::ops::Not::not")]
    stale: bool,
}

/// `$to { .. }` with the belief fields both forms share taken from `$from`
/// (a reference), and `$extra` (the probabilities elsewhere, for a file).
macro_rules! belief_as {
    ($to:ident, $from:expr, $($extra:tt)*) => {{
        let b = $from;
        $to {
            class: b.class,
            pose: b.pose,
            fine: b.fine,
            on: b.on,
            inside: b.inside,
            origin: b.origin,
            delivered: b.delivered,
            here: b.here,
            missed: b.missed,
            seen_from: b.seen_from,
            $($extra)*
        }
    }};
}

impl From<State> for StateFile {
    fn from(s: State) -> StateFile {
        let objects = s
            .object_ids()
            .map(|o| belief_as!(BeliefFile, s.obj(o), elsewhere: s.elsewhere(o).to_vec()))
            .collect();
        StateFile {
            base: s.base,
            at: s.at,
            n_objects: s.n_objects(),
            n_tables: s.n_tables(),
            objects,
            target: s.target,
            holding: s.holding,
            not_visited: s.not_visited,
            collected: s.collected,
            pan: s.pan,
            lift: s.lift,
            arm: s.arm,
            estop: s.estop,
            left: s.left,
            looked: s.looked,
            scanned: s.scanned,
            stale: s.stale,
        }
    }
}

/// The sizes of the old fixed layout: 16 objects, 8 tables.
const OLD_OBJECTS: usize = 16;
const OLD_TABLES: usize = 8;

/// The first `n` entries of `list` (named `field`): it holds `n`, or
/// (an old file) `old` whose entries past `n` are unused ones (`unused`
/// says which are).
fn counted<T>(
    field: &str,
    (count, n): (&str, usize),
    old: usize,
    mut list: Vec<T>,
    unused: impl Fn(&T) -> bool,
) -> Result<Vec<T>, String> {
    if list.len() != n && (list.len() != old || n > old) {
        return Err(format!("`{field}`: {} entries, `{count}` says {n}", list.len()));
    }
    if let Some(i) = list.iter().skip(n).position(|x| !unused(x)) {
        return Err(format!("`{field}[{}]`: an entry past `{count}` ({n}) that is in use", n + i));
    }
    list.truncate(n);
    Ok(list)
}

impl TryFrom<StateFile> for State {
    type Error = String;

    fn try_from(f: StateFile) -> Result<State, String> {
        let (no, nt) = (f.n_objects, f.n_tables);
        if no > crate::MAX_OBJECTS || nt > crate::MAX_TABLES {
            return Err(format!(
                "`n_objects` {no} or `n_tables` {nt} over the limits ({} objects, {} tables)",
                crate::MAX_OBJECTS,
                crate::MAX_TABLES
            ));
        }
        let tables = ("n_tables", nt);
        let unused = Belief::unknown(ObjectClass::Tool);
        let is_unused = |b: &BeliefFile| {
            b.class == unused.class
                && b.pose.is_none()
                && !b.fine
                && b.on.is_none()
                && b.inside.is_none()
                && b.origin.is_none()
                && !b.delivered
                && b.here == unused.here
                && b.elsewhere.len() == OLD_TABLES
                && b.elsewhere.iter().all(|&x| x == 0.0)
                && !b.missed
                && b.seen_from == 0
        };
        let beliefs = counted("objects", ("n_objects", no), OLD_OBJECTS, f.objects, is_unused)?;
        let mut objects = Vec::with_capacity(no);
        let mut elsewhere = Vec::with_capacity(no * nt);
        for (i, mut b) in beliefs.into_iter().enumerate() {
            let field = format!("objects[{i}].elsewhere");
            let row = std::mem::take(&mut b.elsewhere);
            elsewhere.extend(counted(&field, ("n_tables", nt), OLD_TABLES, row, |&x| x == 0.0)?);
            objects.push(belief_as!(Belief, &b,));
        }
        Ok(State {
            base: f.base,
            at: f.at,
            objects,
            elsewhere,
            target: f.target,
            holding: f.holding,
            not_visited: f.not_visited,
            collected: counted("collected", tables, OLD_TABLES, f.collected, |c| c.is_empty())?,
            pan: f.pan,
            lift: f.lift,
            arm: f.arm,
            estop: f.estop,
            left: f.left,
            looked: counted("looked", tables, OLD_TABLES, f.looked, |&x| x == 0)?,
            scanned: f.scanned,
            stale: f.stale,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn small() -> State {
        let classes = [ObjectClass::Tool, ObjectClass::Box];
        let mut s = State::initial(Pose::default(), 3, &classes, TableId(2));
        s.elsewhere_mut(ObjId(0))[1] = 0.25;
        s.collected[0].insert(ObjId(1));
        s
    }

    #[test]
    fn a_state_reads_back_as_written() {
        let s = small();
        let text = serde_json::to_string(&s).expect("a state serialises");
        assert!(text.contains(r#""elsewhere":[0.0,0.25,0.0]"#), "{text}");
        assert_eq!(serde_json::from_str::<State>(&text).expect("reads back"), s);
    }

    #[test]
    fn old_fixed_size_files_read_and_entries_in_use_past_the_counts_are_refused() {
        let s = small();
        let mut v = serde_json::to_value(&s).expect("serialises");
        // The old layout: 16 objects of 8 tables, the unused ones unknown.
        let objects = v["objects"].as_array_mut().expect("a list");
        for b in objects.iter_mut() {
            b["elsewhere"].as_array_mut().expect("a list").resize(8, 0.0.into());
        }
        let mut spare = objects[0].clone();
        for (k, x) in [("pose", serde_json::Value::Null), ("here", 1.0.into())] {
            spare[k] = x;
        }
        spare["elsewhere"] = serde_json::json!(vec![0.0; 8]);
        objects.resize(16, spare);
        v["collected"] = serde_json::json!([2, 0, 0, 0, 0, 0, 0, 0]);
        v["looked"] = serde_json::json!(vec![0; 8]);
        assert_eq!(serde_json::from_value::<State>(v.clone()).expect("an old file reads"), s);
        v["looked"][5] = 4.into();
        let e = serde_json::from_value::<State>(v).expect_err("looked[5] is in use");
        assert!(e.to_string().contains("looked[5]"), "{e}");
    }

    #[test]
    fn lists_shorter_than_their_counts_are_refused() {
        let mut v = serde_json::to_value(small()).expect("serialises");
        v["n_tables"] = 4.into();
        let e = serde_json::from_value::<State>(v).expect_err("3 tables written, 4 said");
        assert!(e.to_string().contains("`n_tables` says 4"), "{e}");
    }
}
