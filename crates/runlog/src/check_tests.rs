//! One test per rule of the reader: the toy log (valid as written) broken
//! in one place at a time must be refused with that line and field.
//!
//! The toy log's lines (line number = seq + 1):
//! 1 run, 2 root_submitted 0, 3 decision 0 (2 rollouts), 4-5 rollouts,
//! 6 command_dispatched 1, 7 event (root 1), 8 command_dispatched 2,
//! 9 command_ended 1, 10 command_ended 2, 11 observation 0, 12 decision 1,
//! 13 command_dispatched 3, 14 observation 1, 15 root_ended 1,
//! 16 command_ended 3, 17 observation 0, 18 root_ended 0, 19 problem,
//! 20 run_ended.

use crate::{read_jsonl, toy, LogError, LogLine};
use serde_json::{json, Value};

fn lines() -> Vec<Value> {
    let log = crate::events(&toy::header(), &toy::report()).unwrap();
    log.iter().map(|l| serde_json::to_value(l).unwrap()).collect()
}

fn text(v: &[Value]) -> String {
    v.iter().map(|l| format!("{l}\n")).collect()
}

fn read(v: &[Value]) -> Result<Vec<LogLine>, LogError> {
    read_jsonl(text(v).as_bytes())
}

/// The toy log with one edit.
fn edited(edit: impl FnOnce(&mut Vec<Value>)) -> Vec<Value> {
    let mut v = lines();
    edit(&mut v);
    v
}

/// Give every line its place as `seq`.
fn renumber(v: &mut [Value]) {
    for (k, l) in v.iter_mut().enumerate() {
        l["seq"] = json!(k);
    }
}

/// The log with one change, refused at `line` naming `field`.
#[track_caller]
fn refused(v: &[Value], line: usize, field: &str) -> String {
    match read(v) {
        Err(e @ LogError::Rule { .. }) => {
            let LogError::Rule { line: l, field: f, .. } = &e else { unreachable!() };
            assert_eq!((*l, f.as_str()), (line, field), "{e}");
            assert!(e.is_bad_input());
            let msg = e.to_string();
            assert!(msg.starts_with(&format!("line {line}, field `{field}`: ")), "{msg}");
            msg
        }
        other => panic!("expected a rule error at line {line}, field {field}: {other:?}"),
    }
}

#[test]
fn the_toy_log_is_valid() {
    assert_eq!(read(&lines()).unwrap().len(), 20);
}

#[test]
fn a_log_without_its_trailer_was_cut_short() {
    let mut v = lines();
    v.pop();
    let e = read(&v).unwrap_err();
    assert!(matches!(e, LogError::Truncated { line: 19 }), "{e:?}");
    assert!(e.to_string().contains("cut short") && e.is_bad_input(), "{e}");
    // Cut in the middle of a decision's rollouts, too.
    let e = read(&v[..4]).unwrap_err();
    assert!(matches!(e, LogError::Truncated { line: 4 }), "{e:?}");
}

#[test]
fn seq_counts_up_by_one() {
    refused(&edited(|v| v[5]["seq"] = json!(7)), 6, "seq");
    let mut v = lines();
    v.remove(9); // a line lost
    refused(&v, 10, "seq");
}

#[test]
fn time_never_decreases() {
    let mut v = lines();
    v[10]["t"] = json!(1.5); // after a command end at 2
    let msg = refused(&v, 11, "t");
    assert!(msg.contains("backwards"), "{msg}");
}

#[test]
fn times_are_finite_and_not_negative() {
    for bad in [json!("NaN"), json!("inf"), json!(-1.0)] {
        let mut v = lines();
        v[1]["t"] = bad.clone();
        let msg = refused(&v, 2, "t");
        assert!(msg.contains("not a time"), "{msg}");
    }
    refused(&edited(|v| v[0]["t"] = json!(0.5)), 1, "t");
    refused(&edited(|v| v[8]["dispatched"] = json!("NaN")), 9, "dispatched");
    let mut v = lines();
    v[8]["dispatched"] = json!(2.5); // after its own end at 2
    refused(&v, 9, "dispatched");
    refused(&edited(|v| v[19]["finished_at"] = json!(-0.5)), 20, "finished_at");
    let mut v = lines();
    v[19]["finished_at"] = json!(4.0); // after the trailer's time 3
    refused(&v, 20, "finished_at");
    refused(&edited(|v| v[2]["wall"]["planning_s"] = json!("inf")), 3, "wall.planning_s");
}

#[test]
fn rollouts_follow_their_decision() {
    // A rollout before its decision.
    let mut v = lines();
    v.swap(2, 3);
    renumber(&mut v);
    let msg = refused(&v, 3, "decision");
    assert!(msg.contains("does not follow its decision"), "{msg}");
    // A rollout of another decision among them.
    refused(&edited(|v| v[4]["decision"] = json!(1)), 5, "decision");
    // Numbered from 0, at the decision's time, choosing one of its candidates.
    refused(&edited(|v| v[4]["index"] = json!(0)), 5, "index");
    refused(&edited(|v| v[4]["t"] = json!(0.5)), 5, "t");
    refused(&edited(|v| v[3]["choice"] = json!(2)), 4, "choice");
}

#[test]
fn recorded_counts_the_rollouts_that_follow() {
    let msg = refused(&edited(|v| v[2]["recorded"] = json!(3)), 3, "recorded");
    assert!(msg.contains("says 3") && msg.contains("2 do") && msg.contains("line 6"), "{msg}");
    let msg = refused(&edited(|v| v[2]["recorded"] = json!(1)), 3, "recorded");
    assert!(msg.contains("line 5 is one more"), "{msg}");
}

#[test]
fn the_trailer_agrees_with_the_lines() {
    for field in ["roots", "commands", "decisions", "rollouts", "problems"] {
        let mut v = lines();
        let n = v[19][field].as_u64().unwrap();
        v[19][field] = json!(n + 1);
        let msg = refused(&v, 20, field);
        assert!(msg.contains(&format!("{}, but the log has {n}", n + 1)), "{msg}");
    }
    // Decision indices run 0..decisions.
    refused(&edited(|v| v[11]["decision"] = json!(5)), 20, "decisions");
}

#[test]
fn the_trailer_is_last_and_problems_come_before_it() {
    let mut v = lines();
    let mut extra = v[18].clone();
    extra["seq"] = json!(20);
    v.push(extra);
    let msg = refused(&v, 21, "type");
    assert!(msg.contains("after the `run_ended` trailer of line 20"), "{msg}");
    let mut v = lines();
    v.swap(17, 18); // a root's end after the problems
    renumber(&mut v);
    refused(&v, 19, "type");
}

#[test]
fn lines_name_roots_that_are_open() {
    let msg = refused(&edited(|v| v[2]["root"] = json!(5)), 3, "root");
    assert!(msg.contains("root 5 has not started"), "{msg}");
    refused(&edited(|v| v[6]["root"] = json!(0)), 7, "root");
    let mut v = lines();
    v[16]["root"] = json!(1); // root 1 ended at line 15
    let msg = refused(&v, 17, "root");
    assert!(msg.contains("already ended"), "{msg}");
    let mut v = lines();
    v[17]["root"] = json!(1); // ends twice
    refused(&v, 18, "root");
}

#[test]
fn commands_end_once_after_going_out() {
    let msg = refused(&edited(|v| v[8]["id"] = json!(99)), 9, "id");
    assert!(msg.contains("never went out"), "{msg}");
    let mut v = lines();
    v[9]["id"] = json!(1); // command 1 ended at line 9 (and is root 0's)
    refused(&v, 10, "id");
    let mut v = lines();
    v[8]["root"] = json!(1); // command 1 is root 0's
    refused(&v, 9, "root");
    refused(&edited(|v| v[7]["id"] = json!(1)), 8, "id");
}

#[test]
fn decisions_are_unique_and_choose_a_candidate() {
    refused(&edited(|v| v[11]["decision"] = json!(0)), 12, "decision");
    refused(&edited(|v| v[2]["chosen"] = json!(2)), 3, "chosen");
}

#[test]
fn names_over_their_cap_are_refused() {
    let msg =
        refused(&edited(|v| v[5]["label"] = json!("x".repeat(crate::LABEL_CAP + 1))), 6, "label");
    assert!(msg.contains(&format!("at most {}", crate::LABEL_CAP)), "{msg}");
    refused(
        &edited(|v| v[0]["header"]["trial"] = json!("t".repeat(crate::NAME_CAP + 1))),
        1,
        "header.trial",
    );
    refused(
        &edited(|v| v[2]["candidates"][1]["instance"] = json!("i".repeat(crate::LABEL_CAP + 1))),
        3,
        "candidates[1].instance",
    );
}

#[test]
fn values_are_finite_and_times_bounded() {
    // Line 4 is a rollout, line 3 a decision, line 18 root 0's end.
    refused(&edited(|v| v[3]["utility"] = json!("NaN")), 4, "utility");
    refused(&edited(|v| v[2]["candidates"][1]["q"] = json!("inf")), 3, "candidates[1].q");
    refused(&edited(|v| v[17]["reward"] = json!("-inf")), 18, "reward");
    refused(&edited(|v| v[19]["utility"] = json!("NaN")), 20, "utility");
    let msg = refused(&edited(|v| v[2]["wall"]["planning_s"] = json!(1e300)), 3, "wall.planning_s");
    assert!(msg.contains("1000000000"), "{msg}");
}

#[test]
fn an_observation_names_a_command_of_its_root_that_ended() {
    // Line 11: root 0's observation of command 1.
    refused(&edited(|v| v[10]["id"] = json!(1_000_000)), 11, "id");
    refused(&edited(|v| v[10]["id"] = json!(2)), 11, "id");
    // Line 14: root 1's observation, before command 3 ended.
    refused(&edited(|v| v[13]["id"] = json!(3)), 14, "id");
}
