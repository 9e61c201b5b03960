//! The generated blocks of the robot contract page (`docs/robot-contract.md`):
//! every command's goal and every observation's JSON form, made by
//! serialising real values of each variant for one scenario, so that the
//! page cannot drift from the types. Each block sits between
//! `<!-- generated:NAME -->` and `<!-- end:NAME -->`; [`regenerate`]
//! rewrites them and the `contract` example (`--write`) saves the page.

use crate::bindings::MobipickBindings;
use crate::config::{command_name, ResolvedConfig};
use mobipick::{
    ArmPose, Command, Mobipick, ObjId, ObjSet, Observation, Place, Pose, Side, Surface, TableId,
};
use rae_ros2::{names, Bindings, Goal};
use std::fmt::Write;
use thiserror::Error;

/// The command that regenerates the page's blocks (named on the page).
pub const REGENERATE: &str = "cargo run -p mobipick-ros2 --example contract -- --write";

/// The page's blocks could not be found or rewritten.
#[derive(Debug, Error, PartialEq)]
pub enum ContractError {
    /// A block's opening or closing marker is missing.
    #[error("the page has no `{0}` marker")]
    NoMarker(String),
    /// A command or observation could not be shown.
    #[error("{0}")]
    Render(String),
}

/// What one command asks of the robot and what it must report.
fn command_doc(c: &Command) -> (&'static str, &'static str, &'static str) {
    // (arguments, on success, on failure): exhaustive, so a new variant
    // cannot reach the page undocumented.
    match c {
        Command::Move(..) => (
            "robot, from place, to place (sent as a Nav2 pose, see below)",
            "Nav2 status SUCCEEDED with `error_code` 0; the actor observes `Base` at the place",
            "any other status or error code; the actor observes `Base` at the last feedback's \
             `current_pose`",
        ),
        Command::ReadCurrentPose(..) => (
            "robot, object id, camera pan (deg), camera lift (deg)",
            "`Object` (fine: true) of the object, then `Glimpsed` for each other object seen in \
             the view and one `ReadEnded` listing them",
            "`NotDetected`, then the `Glimpsed` and `ReadEnded` as on success",
        ),
        Command::Grasp(..) => (
            "robot, object id, surface (`{\"Table\": id}` or `{\"Box\": box id}`)",
            "`Holding` the object",
            "`Holding` what the gripper holds now (`null` for nothing)",
        ),
        Command::PerceiveTable(..) => (
            "robot, table id, camera pan (deg), camera lift (deg)",
            "`Object` (fine: false) for each object detected on the table, then one \
             `TablePerceived` listing them",
            "none needed (nothing is learnt)",
        ),
        Command::MoveArmToPose(..) => (
            "robot, arm posture",
            "`Arm` with the joints now and the posture reached",
            "`Arm` if the arm moved",
        ),
        Command::SetArmJoints(..) => (
            "robot, camera pan (deg), camera lift (deg)",
            "`Arm` with these joints and the posture `observe`",
            "`Arm` if the arm moved",
        ),
        Command::Place(..) => (
            "robot, object id (held), table id",
            "`Holding` null and `Placed`; away from the target table also `Object` (fine: true) \
             where it was put",
            "`Holding` what the gripper holds now",
        ),
        Command::StoreObject(..) => (
            "robot, table id, object id (held), box id",
            "`Holding` null and `Inside`",
            "`Holding` what the gripper holds now",
        ),
        Command::Wait(..) => {
            ("robot, seconds to wait", "`EStop` with the e-stop's state at the end", "none needed")
        }
    }
}

/// One real value of every command, for trial 1.1's layout.
fn example_commands() -> Vec<Command> {
    let r = mobipick::Robot(1);
    let (t0, t1) = (TableId(0), TableId(1));
    vec![
        Command::Move(r, Place::Start, Place::Base(t0)),
        Command::ReadCurrentPose(r, ObjId(0), 0, -30),
        Command::Grasp(r, ObjId(0), Surface::Table(t0)),
        Command::PerceiveTable(r, t1, 0, -30),
        Command::MoveArmToPose(r, ArmPose::Transport),
        Command::SetArmJoints(r, 20, -40),
        Command::Place(r, ObjId(0), TableId(3)),
        Command::StoreObject(r, t1, ObjId(1), ObjId(4)),
        Command::Wait(r, 5),
    ]
}

/// What one observation means and which commands report it.
fn observation_doc(o: &Observation) -> &'static str {
    match o {
        Observation::Base(..) => {
            "The base's localised pose and the place reached (`null`: none). Made by the bridge \
             from a Nav2 result; a `Command` server need not send it."
        }
        Observation::Object(..) => {
            "An object detected at a pose (map frame); `true` when fine (read_current_pose), \
             `false` when coarse (perceive_table)."
        }
        Observation::Inside(..) => "An object (first) is now in a box (second).",
        Observation::Placed(..) => "The held object was put on a table.",
        Observation::Holding(..) => "What the gripper holds: an object id or `null`.",
        Observation::Arm(..) => "The arm's joints (pan, lift, degrees) and its posture.",
        Observation::EStop(..) => "The e-stop is engaged (`true`) or released.",
        Observation::NotDetected(..) => {
            "read_current_pose of an object from (pan, lift) found it not."
        }
        Observation::Glimpsed(..) => {
            "An object seen in passing, in the view of a read of another one, at a coarse pose."
        }
        Observation::TablePerceived(..) => {
            "perceive_table of a table from (pan, lift) ended; the set lists the objects \
             reported (each also by an `Object`), the others were not seen."
        }
        Observation::ReadEnded(..) => {
            "read_current_pose of an object at a table from (pan, lift) ended; the set lists the \
             other objects glimpsed (each also by a `Glimpsed`)."
        }
        Observation::Restarted => {
            "Made by the bridge when it finds the robot restarted (never sent by a robot): the \
             belief about objects not delivered is forgotten until the tables are explored again."
        }
    }
}

/// One real value of every observation.
fn example_observations() -> Vec<Observation> {
    let (t0, t1) = (TableId(0), TableId(1));
    let seen: ObjSet = [ObjId(1), ObjId(2), ObjId(4)].into_iter().collect();
    vec![
        Observation::Base(Pose::new(0.4, 3.0, 0.0), Some(Place::Base(t0))),
        Observation::Object(ObjId(0), Pose::new(1.4, 3.1, 0.0), true),
        Observation::Inside(ObjId(1), ObjId(4)),
        Observation::Placed(ObjId(0), TableId(3)),
        Observation::Holding(Some(ObjId(0))),
        Observation::Arm(0, -30, ArmPose::Observe),
        Observation::EStop(false),
        Observation::NotDetected(ObjId(0), 0, -30),
        Observation::Glimpsed(ObjId(2), Pose::new(6.1, -4.4, 0.0)),
        Observation::TablePerceived(t1, 0, -30, seen),
        Observation::ReadEnded(ObjId(1), t1, 0, -30, ObjSet::default()),
    ]
}

fn json<T: serde::Serialize>(v: &T) -> Result<String, ContractError> {
    serde_json::to_string(v).map_err(|e| ContractError::Render(e.to_string()))
}

/// The commands block: per command its server, goal and what it reports.
pub fn commands_block(bindings: &MobipickBindings) -> Result<String, ContractError> {
    let mut out = String::new();
    let w = |e: std::fmt::Error| ContractError::Render(e.to_string());
    for c in example_commands() {
        let (args, ok, fail) = command_doc(&c);
        let goal = bindings.goal(&c).map_err(|e| ContractError::Render(e.to_string()))?;
        writeln!(out, "### `{}`\n", command_name(&c)).map_err(w)?;
        match goal {
            Goal::Command { server, goal } => writeln!(
                out,
                "Server `{server}` (`rae_interfaces/action/Command`). Arguments: {args}.\n\n\
                 ```\nname: {}\nargs_json: {}\n```\n",
                goal.name, goal.args_json
            ),
            Goal::Navigate { server, goal } => {
                let p = &goal.pose.pose;
                writeln!(
                    out,
                    "Server `{server}` (`nav2_msgs/action/NavigateToPose`). Arguments: {args}. \
                     The goal for the arguments `{}` (the place's pose from the configuration's `[places]`, else the domain's own):\n\n```\npose:\n  header: {{frame_id: {}}}\n  \
                     pose:\n    position: {{x: {:.3}, y: {:.3}, z: {:.3}}}\n    \
                     orientation: {{x: {:.3}, y: {:.3}, z: {:.6}, w: {:.6}}}\nbehavior_tree: \"\"\n```\n",
                    names::split(&c).map(|(_, a)| a).map_err(|e| ContractError::Render(e.to_string()))?,
                    goal.pose.header.frame_id,
                    p.position.x,
                    p.position.y,
                    p.position.z,
                    p.orientation.x,
                    p.orientation.y,
                    p.orientation.z,
                    p.orientation.w
                )
            }
        }
        .map_err(w)?;
        if matches!(c, Command::Move(..)) {
            writeln!(out, "- success: {ok}.\n- failure: {fail}.\n").map_err(w)?;
        } else {
            writeln!(
                out,
                "- success: `ok` true; observations: {ok}.\n- failure: `ok` false; observations: {fail}.\n"
            )
            .map_err(w)?;
        }
    }
    Ok(out.trim_end().to_string())
}

/// The observations block: per observation its JSON form and meaning.
pub fn observations_block() -> Result<String, ContractError> {
    let mut out = String::from("| Observation | JSON | Meaning |\n|---|---|---|\n");
    for o in example_observations() {
        let (name, _) = names::split(&o).map_err(|e| ContractError::Render(e.to_string()))?;
        let variant = names::camel(&name);
        let _ = writeln!(out, "| `{variant}` | `{}` | {} |", json(&o)?, observation_doc(&o));
    }
    Ok(out.trim_end().to_string())
}

/// The value forms block: places, surfaces, postures, sides, sets, poses.
pub fn forms_block() -> Result<String, ContractError> {
    let t = TableId(0);
    let places = [Place::Start, Place::Base(t), Place::Scan(t), Place::Side(t, Side::Left)];
    let surfaces = [Surface::Table(t), Surface::Box(ObjId(4))];
    let set: ObjSet = [ObjId(0), ObjId(2)].into_iter().collect();
    let list = |v: Vec<String>| v.join(", ");
    let rows = [
        ("place", list(places.iter().map(json).collect::<Result<_, _>>()?)),
        ("side", list(Side::ALL.iter().map(json).collect::<Result<_, _>>()?)),
        ("surface", list(surfaces.iter().map(json).collect::<Result<_, _>>()?)),
        (
            "arm posture",
            list(
                [ArmPose::Transport, ArmPose::Scan, ArmPose::Place, ArmPose::Observe]
                    .iter()
                    .map(json)
                    .collect::<Result<_, _>>()?,
            ),
        ),
        ("pose", json(&Pose::new(1.4, 3.1, 0.0))?),
        ("object set {0, 2}", json(&set)?),
        ("empty object set", json(&ObjSet::default())?),
        ("no place / nothing held", json(&None::<Place>)?),
    ];
    let mut out = String::from("| Value | JSON |\n|---|---|\n");
    for (what, forms) in rows {
        let _ = writeln!(out, "| {what} | `{forms}` |");
    }
    Ok(out.trim_end().to_string())
}

/// The ids block: the scenario's tables and objects with their ids.
pub fn ids_block(domain: &Mobipick) -> String {
    let mut out =
        String::from("| Id | Table | | Id | Object | Class |\n|---|---|---|---|---|---|\n");
    let (tables, objects) = (&domain.layout.tables, &domain.layout.objects);
    for i in 0..tables.len().max(objects.len()) {
        let t = tables.get(i).map_or(String::new(), |t| format!("| {i} | `{}` |", t.name));
        let t = if t.is_empty() { "| | |".to_string() } else { t };
        let o = objects.get(i).map_or("| | |".to_string(), |o| {
            let class = json(&o.class).unwrap_or_default();
            format!("| {i} | `{}` | {} |", o.name, class.trim_matches('"'))
        });
        let _ = writeln!(out, "{t} {o}");
    }
    out.trim_end().to_string()
}

/// The result block: the keys of a RunTask result's `report_json`.
pub fn result_block() -> String {
    let mut out = String::from("| Key | What it holds |\n|---|---|\n");
    for (key, what) in rae_ros2::RESULT_KEYS.iter().chain(&crate::summary::SUMMARY_KEYS) {
        let _ = writeln!(out, "| `{key}` | {what} |");
    }
    out.trim_end().to_string()
}

/// Every generated block of the page, by name, for `domain` with the
/// configuration `config` (the shipped `ros2/robot.toml` on the page).
pub fn blocks(
    domain: &Mobipick,
    config: ResolvedConfig,
) -> Result<Vec<(&'static str, String)>, ContractError> {
    let bindings = MobipickBindings::resolved(config, domain);
    Ok(vec![
        ("ids", ids_block(domain)),
        ("commands", commands_block(&bindings)?),
        ("observations", observations_block()?),
        ("forms", forms_block()?),
        ("result", result_block()),
    ])
}

/// The page with each block's text replaced by `blocks`' (the markers kept).
pub fn regenerate(page: &str, blocks: &[(&str, String)]) -> Result<String, ContractError> {
    let mut out = page.to_string();
    for (name, text) in blocks {
        let open = format!("<!-- generated:{name} -->");
        let close = format!("<!-- end:{name} -->");
        let a = out.find(&open).ok_or_else(|| ContractError::NoMarker(open.clone()))? + open.len();
        let b = out[a..].find(&close).ok_or_else(|| ContractError::NoMarker(close.clone()))? + a;
        out.replace_range(a..b, &format!("\n{text}\n"));
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_are_replaced_between_their_markers() {
        let page = "a\n<!-- generated:x -->\nold\n<!-- end:x -->\nb";
        let new = regenerate(page, &[("x", "new".into())]).unwrap();
        assert_eq!(new, "a\n<!-- generated:x -->\nnew\n<!-- end:x -->\nb");
        assert_eq!(
            regenerate("no markers", &[("x", String::new())]),
            Err(ContractError::NoMarker("<!-- generated:x -->".into()))
        );
    }

    #[test]
    fn every_observation_variant_has_an_example() {
        let names: Vec<String> =
            example_observations().iter().map(|o| names::split(o).unwrap().0).collect();
        // Observation::Base .. ReadEnded: eleven variants (observation_doc is exhaustive).
        assert_eq!(names.len(), 11, "{names:?}");
        let mut unique = names.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), names.len(), "{names:?}");
        let mut commands: Vec<&str> = example_commands().iter().map(command_name).collect();
        commands.sort();
        commands.dedup();
        assert_eq!(commands.len(), crate::config::COMMANDS.len(), "{commands:?}");
    }
}
