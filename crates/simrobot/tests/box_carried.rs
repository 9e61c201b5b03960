//! The box as a tool (issue 11, item 6): carried, empty or partly filled,
//! to another table when that pays. On a lab where five tools wait on a
//! table far from the target and the box stands on a table nearby, the
//! planner fetches the box to the tools (`fetch_box`) and earns more than
//! the paper's methods, which can only use a box where it stands; with
//! three tools there, single trips deliver the dearest tool sooner and the
//! box stays. Shown on that lab, mirrored and turned, over 10 seeds each.
//! And where the box's table and another with four tools stand side by
//! side far from the target, the planner fills the box at the first,
//! carries it on partly filled to the second (`box_to_table`), fills it
//! there and takes everything in one trip; with the second table halfway
//! to the target, single trips from it deliver sooner and the box goes
//! straight to the target.

use mobipick::{Command, Methods, ObjId, ObjectClass, Scenario};
use simrobot::{run, Chooser, RunOptions, TrialRun};

mod support;
use support::{mean, mirrored, shipped, turned};

/// In the block of object `name`, `from` replaced by `to` (once).
fn edit(text: &str, name: &str, from: &str, to: &str) -> String {
    let start = text.find(&format!("name = \"{name}\"")).expect("the object");
    let end = text[start..].find("[[objects]]").map_or(text.len(), |e| start + e);
    let block = text[start..end].replacen(from, to, 1);
    assert_ne!(block, text[start..end], "{name}: {from} not found");
    format!("{}{block}{}", &text[..start], &text[end..])
}

/// Two more tools for table_1 (inserted before the box).
const EXTRA_TOOLS: &str = "[[objects]]\nname = \"gauge\"\nsize = [0.1, 0.1, 0.1]\nclass = \"tool\"
reward = 20.0\nsuccess = 0.9\ngrasp = 0.9\ntable = \"table_1\"\nx = 0.2\ny = 0.3\n
[[objects]]\nname = \"clamp\"\nsize = [0.1, 0.1, 0.1]\nclass = \"tool\"
reward = 20.0\nsuccess = 0.9\ngrasp = 0.9\ntable = \"table_1\"\nx = -0.2\ny = -0.35\n\n";

/// Trial 1.1 made a lab where the box waits away from the tools: table_1
/// (the multimeter, now worth 30, with the mustard and the relay moved
/// there, and with `extra` also the two tools above) stands 21 m from the
/// target, and table_2 with the box and the drill (now worth 10) 4 m from
/// it. The utility's horizon is 900 s instead of 500, so that the far lab
/// can pay at all.
fn far_tools(extra: bool) -> Scenario {
    let mut text = with_longer_horizon();
    text = move_table(&text, "table_1", "x = 1.5\ny = 3.0", "x = 14.0\ny = -4.0");
    text = move_table(&text, "table_2", "x = 6.0\ny = -4.5", "x = 12.5\ny = -7.5");
    text = edit(&text, "multimeter", "reward = 10.0", "reward = 30.0");
    text = edit(&text, "power_drill", "reward = 30.0", "reward = 10.0");
    text = edit(&text, "mustard", "table = \"table_2\"", "table = \"table_1\"");
    text = edit(&text, "relay", "table = \"table_2\"", "table = \"table_1\"");
    if extra {
        text = with_extra_tools(&text);
    }
    Scenario::parse("far_tools.toml", &text).expect("a valid variant")
}

/// Trial 1.1 made a lab where the box has company: table_2 (the box, the
/// drill and the mustard) stands 22 m from the target, table_1 with the
/// relay, the multimeter and two more tools (64 in all, against the 54 the
/// box holds once filled) `beside` it (3.6 m) or halfway to the target;
/// the exploration ends at table_3, beyond table_2. The utility's horizon
/// is 900 s.
fn box_on_the_way(beside: bool) -> Scenario {
    let mut text = with_longer_horizon();
    let table_1 = if beside { "x = 13.0\ny = -6.5" } else { "x = 4.0\ny = 0.5" };
    text = move_table(&text, "table_1", "x = 1.5\ny = 3.0", table_1);
    text = move_table(&text, "table_2", "x = 6.0\ny = -4.5", "x = 16.0\ny = -4.0");
    text = move_table(&text, "table_3", "x = -3.0\ny = -3.0", "x = 19.0\ny = -1.0");
    text = edit(&text, "relay", "table = \"table_2\"", "table = \"table_1\"");
    text = edit(&text, "relay", "x = -0.15", "x = 0.25");
    Scenario::parse("box_on_the_way.toml", &with_extra_tools(&text)).expect("a valid variant")
}

/// `from` replaced by `to` in `text` (once).
fn swap(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from} not found");
    text.replacen(from, to, 1)
}

/// `text` with table `name` moved from the position `from` to `to`.
fn move_table(text: &str, name: &str, from: &str, to: &str) -> String {
    swap(text, &format!("name = \"{name}\"\n{from}"), &format!("name = \"{name}\"\n{to}"))
}

/// Trial 1.1's file with the utility's horizon at 900 s instead of 500.
fn with_longer_horizon() -> String {
    swap(&shipped("1.1-box-used.toml"), "eta = 500.0", "eta = 900.0")
}

/// `text` with [`EXTRA_TOOLS`] before the box.
fn with_extra_tools(text: &str) -> String {
    let the_box = "[[objects]]\nname = \"klt_box\"";
    swap(text, the_box, &format!("{EXTRA_TOOLS}{the_box}"))
}

/// The lab as built, mirrored and turned, with five tools on table_1 or three.
fn labs(extra: bool) -> Vec<(&'static str, Scenario)> {
    vec![
        ("far tools", far_tools(extra)),
        ("far tools mirrored", mirrored(far_tools(extra))),
        ("far tools turned", turned(far_tools(extra))),
    ]
}

const SEEDS: u64 = 10;

fn go(sc: &Scenario, seed: u64, chooser: Chooser) -> TrialRun {
    run(sc, &RunOptions { seed: Some(seed), chooser, ..RunOptions::default() }).expect("a run")
}

/// Whether the box was put down on a source table (carried between them).
fn box_relayed(sc: &Scenario, r: &TrialRun) -> bool {
    let target = sc.layout.target;
    let is_box = |o: ObjId| sc.layout.objects[o.0 as usize].class == ObjectClass::Box;
    r.report.commands.iter().any(|c| match c.command {
        Command::Place(_, o, tb) => is_box(o) && tb != target && c.ok == Some(true),
        _ => false,
    })
}

#[test]
fn the_box_is_fetched_to_the_tools_when_that_pays() {
    for ((name, five), (_, three)) in labs(true).into_iter().zip(labs(false)) {
        let mut paper = five.clone();
        paper.methods = Methods::Paper;
        let runs: Vec<_> = (1..=SEEDS).map(|s| go(&five, s, Chooser::Planner)).collect();
        let base: Vec<_> = (1..=SEEDS).map(|s| go(&paper, s, Chooser::Planner)).collect();
        let few: Vec<_> = (1..=SEEDS).map(|s| go(&three, s, Chooser::Planner)).collect();
        let first: Vec<_> = (1..=SEEDS).map(|s| go(&five, s, Chooser::First)).collect();
        let u = |r: &TrialRun| r.result.utility;
        let carried = runs.iter().filter(|r| box_relayed(&five, r)).count();
        let carried_few = few.iter().filter(|r| box_relayed(&three, r)).count();
        let (u_runs, u_base) = (mean(&runs, u), mean(&base, u));
        eprintln!(
            "{name}: five tools: utility {u_runs:.2} (the paper's methods {u_base:.2}), the box \
carried between tables in {carried}/{SEEDS}, tools {:.2}; three tools: carried in {carried_few}/{SEEDS}",
            mean(&runs, |r| r.result.collected as f64)
        );
        assert!(
            carried >= 7,
            "{name}: with five tools waiting the box is fetched ({carried}/{SEEDS})"
        );
        assert!(u_runs > u_base, "{name}: fetching pays: {u_runs:.2} against {u_base:.2}");
        assert!(carried_few <= 3, "{name}: with three tools the box stays ({carried_few}/{SEEDS})");
        assert!(
            first.iter().all(|r| !box_relayed(&five, r)),
            "{name}: the first-instance actor keeps to the paper's choices"
        );
    }
}

/// Whether the box, partly filled, was carried on to another source table.
fn carried_on(r: &TrialRun) -> bool {
    r.report.decisions.iter().any(|d| {
        matches!(d.task, mobipick::Task::DeliverBox(..))
            && d.candidates[d.chosen].instance.starts_with("box_to_table")
    })
}

#[test]
fn a_partly_filled_box_is_carried_on_when_that_pays() {
    let moves: [(&str, &dyn Fn(Scenario) -> Scenario); 3] =
        [("", &|s| s), (" mirrored", &mirrored), (" turned", &turned)];
    for (how, f) in moves {
        let (beside, halfway) = (f(box_on_the_way(true)), f(box_on_the_way(false)));
        let mut paper = beside.clone();
        paper.methods = Methods::Paper;
        let runs: Vec<_> = (1..=SEEDS).map(|s| go(&beside, s, Chooser::Planner)).collect();
        let base: Vec<_> = (1..=SEEDS).map(|s| go(&paper, s, Chooser::Planner)).collect();
        let far: Vec<_> = (1..=SEEDS).map(|s| go(&halfway, s, Chooser::Planner)).collect();
        let u = |r: &TrialRun| r.result.utility;
        let on = runs.iter().filter(|r| carried_on(r)).count();
        let on_far = far.iter().filter(|r| carried_on(r)).count();
        let (u_runs, u_base) = (mean(&runs, u), mean(&base, u));
        eprintln!(
            "box on the way{how}: beside: carried on in {on}/{SEEDS}, utility {u_runs:.2} (the \
paper's methods {u_base:.2}); halfway: carried on in {on_far}/{SEEDS}"
        );
        assert!(on >= 8, "box on the way{how}: the box goes on to table_1 ({on}/{SEEDS})");
        assert!(u_runs > u_base, "box on the way{how}: that pays: {u_runs:.2} against {u_base:.2}");
        assert!(on_far <= 2, "box on the way{how}: halfway, the box goes straight on ({on_far})");
    }
}

#[test]
fn the_changing_lab_file_is_this_lab() {
    // What the README's 200-seed sweeps run is what this test builds.
    let built = box_on_the_way(true);
    assert_eq!(support::changing_file_as("box-carried-on.toml", &built), built);
}
