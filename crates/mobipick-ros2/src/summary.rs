//! What a Mobipick root task's RunTask result adds to the generic report:
//! the tools the actor believes delivered, from its belief (on a robot the
//! truth is the robot's own).

use mobipick::{Mobipick, ObjId, ObjectClass, State};
use serde_json::{Map, Value};

/// The name the summary goes by in a result (`summary_of`).
pub const DOMAIN: &str = "mobipick";

/// The keys the summary adds to a RunTask result's `report_json`, and what each holds.
pub const SUMMARY_KEYS: [(&str, &str); 3] = [
    (
        "collected",
        "how many tools the actor believes delivered to the target table (on it, or in a box on it; \
         the box itself is not counted)",
    ),
    ("collected_names", "their names, in id order"),
    ("total", "how many tools the scenario has"),
];

/// The summary's keys for `state` in `domain`.
pub fn summary(domain: &Mobipick, state: &State) -> Map<String, Value> {
    let tools: Vec<ObjId> = state.delivered_tools().collect();
    let name = |o: &ObjId| domain.layout.objects[o.0 as usize].name.clone();
    let total = domain.layout.objects.iter().filter(|o| o.class == ObjectClass::Tool).count();
    let values: [Value; 3] =
        [tools.len().into(), tools.iter().map(name).collect::<Vec<_>>().into(), total.into()];
    SUMMARY_KEYS.iter().map(|(k, _)| k.to_string()).zip(values).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_box_is_not_counted() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../scenarios/1.1-box-used.toml");
        let sc = mobipick::Scenario::load(std::path::Path::new(path)).expect("trial 1.1");
        let domain = sc.domain();
        let mut state = domain.initial_state();
        // The box (4) delivered with two tools (1, 2) in it, one tool (0) alone.
        for o in [0, 4] {
            state.obj_mut(ObjId(o)).delivered = true;
        }
        for o in [1, 2] {
            state.obj_mut(ObjId(o)).inside = Some(ObjId(4));
        }
        let s = summary(&domain, &state);
        assert_eq!(s["collected"], 3, "{s:?}");
        assert_eq!(
            s["collected_names"],
            serde_json::json!(["multimeter", "power_drill", "mustard"])
        );
        assert_eq!(s["total"], 4);
    }
}
