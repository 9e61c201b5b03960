//! Behaviour tests of the six trials of the paper's Table II (ECMR 2025,
//! section "Experimental Evaluation") on the simulated Mobipick.
//!
//! Every property is checked over seeds 1..=20 (a trial is a random
//! experiment: grasps fail, the base drifts, the detector misses), so most
//! assertions are rates with the threshold stated where it is asserted.
//! Run with `--nocapture` to see the per-seed tables the rates come from.
//!
//! The planner runs of each trial are made once and shared by the tests
//! that look at them (they are deterministic, see
//! `determinism_same_seed_same_result`).

use mobipick::{
    Command, Fault, Methods, Mobipick, ObjId, ObjectClass, Place, Scenario, State, TableId, Task,
};
use opmodel::Entry;
use rae::ChoiceBy;
use simrobot::{Chooser, RunOptions, TrialResult, TrialRun};
use std::collections::BTreeSet;
use std::path::Path;
use std::sync::OnceLock;
use std::time::Instant;

/// The seeds every test runs.
const SEEDS: std::ops::RangeInclusive<u64> = 1..=20;

/// The seeds of the independent estimate of the best first table: ten per
/// trial (the minimum the issue allows), to keep this file under about
/// four minutes on two cores; each costs 100 x the scenario's rollouts.
const ESTIMATE_SEEDS: std::ops::RangeInclusive<u64> = 1..=10;

/// The trials, in the order of Table II, and their files.
const TRIALS: [(&str, &str); 6] = [
    ("1.1", "1.1-box-used.toml"),
    ("1.2", "1.2-box-unavailable.toml"),
    ("2.1", "2.1-spread-out.toml"),
    ("3.1", "3.1-arm-failed.toml"),
    ("3.2", "3.2-navigation-failed.toml"),
    ("3.3", "3.3-perception-failed.toml"),
];

fn index(trial: &str) -> usize {
    TRIALS.iter().position(|(t, _)| *t == trial).expect("a trial of Table II")
}

fn load(trial: &str) -> Scenario {
    let file = TRIALS[index(trial)].1;
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(file);
    let sc = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(sc.trial, trial, "{} holds another trial", path.display());
    sc
}

fn run(sc: &Scenario, chooser: Chooser, seed: u64, keep_decisions: bool) -> TrialRun {
    let opts = RunOptions { chooser, seed: Some(seed), keep_decisions, ..RunOptions::default() };
    simrobot::run(sc, &opts)
        .unwrap_or_else(|e| panic!("trial {} seed {seed} ({chooser:?}): {e}", sc.trial))
}

/// A trial's scenario and its planner runs over [`SEEDS`] (decision inputs kept).
struct Runs {
    sc: Scenario,
    runs: Vec<TrialRun>,
}

impl Runs {
    fn results(&self) -> impl Iterator<Item = &TrialResult> {
        self.runs.iter().map(|r| &r.result)
    }
}

static PLANNER_RUNS: [OnceLock<Runs>; 6] = [const { OnceLock::new() }; 6];

/// The planner runs of a trial, made once for all tests.
fn planner(trial: &str) -> &'static Runs {
    PLANNER_RUNS[index(trial)].get_or_init(|| {
        let sc = load(trial);
        let runs = SEEDS.map(|seed| run(&sc, Chooser::Planner, seed, true)).collect();
        Runs { sc, runs }
    })
}

fn baseline(trial: &str, chooser: Chooser) -> Runs {
    let sc = load(trial);
    let runs = SEEDS.map(|seed| run(&sc, chooser, seed, false)).collect();
    Runs { sc, runs }
}

fn table(sc: &Scenario, name: &str) -> TableId {
    let i = sc.layout.tables.iter().position(|t| t.name == name);
    TableId(i.unwrap_or_else(|| panic!("trial {}: no table {name}", sc.trial)) as u8)
}

fn object(sc: &Scenario, name: &str) -> ObjId {
    let i = sc.layout.objects.iter().position(|o| o.name == name);
    ObjId(i.unwrap_or_else(|| panic!("trial {}: no object {name}", sc.trial)) as u8)
}

fn name(sc: &Scenario, o: ObjId) -> &str {
    &sc.layout.objects[o.0 as usize].name
}

/// The tools that truly stand on `tb` at the start.
fn tools_on(sc: &Scenario, tb: TableId) -> Vec<ObjId> {
    (0..sc.objects.len())
        .map(|i| ObjId(i as u8))
        .filter(|&o| {
            sc.objects[o.0 as usize].table == tb
                && sc.layout.objects[o.0 as usize].class == ObjectClass::Tool
        })
        .collect()
}

fn mean(xs: impl Iterator<Item = f64>) -> f64 {
    let (s, n) = xs.fold((0.0, 0usize), |(s, n), x| (s + x, n + 1));
    assert!(n > 0, "mean of nothing");
    s / n as f64
}

/// The seeds (of `runs`) where `pred` holds.
fn seeds_where<'a>(
    runs: impl Iterator<Item = &'a TrialRun>,
    mut pred: impl FnMut(&TrialRun) -> bool,
) -> Vec<u64> {
    runs.filter(|r| pred(r)).map(|r| r.result.seed).collect()
}

/// Assert that `hits` of the [`SEEDS`] reach a rate of at least `min`,
/// naming the seeds that miss.
fn assert_rate(what: &str, hits: &[u64], min: f64) {
    let n = SEEDS.count();
    let rate = hits.len() as f64 / n as f64;
    let misses: Vec<u64> = SEEDS.filter(|s| !hits.contains(s)).collect();
    println!(
        "rate: {what}: {}/{n} = {:.0}% (need >= {:.0}%)",
        hits.len(),
        rate * 100.0,
        min * 100.0
    );
    assert!(
        rate >= min,
        "{what}: {}/{n} = {:.0}% of the seeds, need >= {:.0}%; it fails for seeds {misses:?} \
         (`rae run FILE --seed N` shows the log)",
        hits.len(),
        rate * 100.0,
        min * 100.0
    );
}

fn print_rows<'a>(label: &str, results: impl Iterator<Item = &'a TrialResult>) {
    for r in results {
        println!(
            "{label} {} seed {:2}: utility {:6.2}  {}/{}  acting {:4.0}s  box {:5}  first {:?}  \
             views {:?}  e-stop failures {}  collected {:?}",
            r.trial,
            r.seed,
            r.utility,
            r.collected,
            r.total,
            r.acting_s,
            r.box_used,
            r.first_table,
            r.views,
            r.estop_failures,
            r.collected_names
        );
    }
}

/// The believed state at the end of the run's root task.
fn final_belief(run: &TrialRun) -> &State {
    let root = run.report.roots.iter().find(|r| !r.event).expect("the root task ran");
    root.record.commands().last().map_or(&root.record.start, |c| &c.state_after)
}

fn root_ok(run: &TrialRun) -> bool {
    run.report.roots.iter().filter(|r| !r.event).all(|r| matches!(r.outcome, Some(Ok(()))))
}

fn grasped_from(run: &TrialRun, tb: TableId) -> bool {
    run.world.grasps.iter().any(|&(_, t)| t == tb)
}

// ---------------------------------------------------------------------------
// Study 1: task completion with high utility.

#[test]
fn trial_1_1_uses_the_box_and_collects_everything() {
    let p = planner("1.1");
    print_rows("planner", p.results());
    // The box is used in 20/20 here (30/30 in the sweeps): 95% allows one seed.
    assert_rate("1.1 box used", &seeds_where(p.runs.iter(), |r| r.result.box_used), 0.95);
    // 4/4 in ~27/30 of the current sweeps (19/20 here): 85% allows three seeds.
    let all = seeds_where(p.runs.iter(), |r| r.result.collected == r.result.total);
    assert_eq!(p.runs[0].result.total, 4, "1.1 has four tools");
    assert_rate("1.1 4/4 collected", &all, 0.85);
    let ok = seeds_where(p.runs.iter(), root_ok);
    assert_rate("1.1 root task succeeded", &ok, 1.0);
}

#[test]
fn trial_1_1_beats_1_2_in_utility_and_acting_time() {
    let (a, b) = (planner("1.1"), planner("1.2"));
    let (ua, ub) = (mean(a.results().map(|r| r.utility)), mean(b.results().map(|r| r.utility)));
    let (ta, tb) = (mean(a.results().map(|r| r.acting_s)), mean(b.results().map(|r| r.acting_s)));
    println!(
        "mean utility 1.1 {ua:.2} vs 1.2 {ub:.2}; mean acting time 1.1 {ta:.0}s vs 1.2 {tb:.0}s"
    );
    for (x, y) in a.results().zip(b.results()) {
        println!(
            "seed {:2}: utility {:6.2} vs {:6.2}  acting {:4.0}s vs {:4.0}s",
            x.seed, x.utility, y.utility, x.acting_s, y.acting_s
        );
    }
    assert!(ua > ub, "mean utility of 1.1 ({ua:.2}) is not higher than 1.2's ({ub:.2})");
    assert!(ta < tb, "mean acting time of 1.1 ({ta:.0}s) is not shorter than 1.2's ({tb:.0}s)");
    let pairs: Vec<_> = a.results().zip(b.results()).collect();
    let higher: Vec<u64> =
        pairs.iter().filter(|(x, y)| x.utility > y.utility).map(|(x, _)| x.seed).collect();
    let faster: Vec<u64> =
        pairs.iter().filter(|(x, y)| x.acting_s < y.acting_s).map(|(x, _)| x.seed).collect();
    // Per seed (same seed, both trials): 19/20 and 20/20 now. A 1.1 run that
    // loses a tool (a grasp failing twice) earns less than a full 1.2 run,
    // so the utility rate allows three seeds, the acting time rate two.
    assert_rate("1.1 utility > 1.2 utility, same seed", &higher, 0.85);
    assert_rate("1.1 acting time < 1.2 acting time, same seed", &faster, 0.90);
}

#[test]
fn trial_1_2_collects_everything_without_the_box() {
    let p = planner("1.2");
    print_rows("planner", p.results());
    assert!(
        p.sc.layout.objects.iter().all(|o| o.class != ObjectClass::Box),
        "1.2's file has a box"
    );
    let no_store = seeds_where(p.runs.iter(), |r| {
        !r.result.box_used
            && !r.report.commands.iter().any(|c| matches!(c.command, Command::StoreObject(..)))
    });
    assert_rate("1.2 never stores into a box", &no_store, 1.0);
    // 4/4 in 19/20 now: the issue asks for >= 90%.
    let all = seeds_where(p.runs.iter(), |r| r.result.collected == r.result.total);
    assert_eq!(p.runs[0].result.total, 4, "1.2 has four tools");
    assert_rate("1.2 4/4 collected", &all, 0.90);
    assert_rate("1.2 root task succeeded", &seeds_where(p.runs.iter(), root_ok), 1.0);
}

// ---------------------------------------------------------------------------
// Study 2: increased object spacing.

/// Whether the default view, from the nominal base pose in front of the
/// object's table, has the object's true box fully in the frustum.
fn default_view_sees(sc: &Scenario, domain: &Mobipick, o: ObjId) -> bool {
    let truth = &sc.objects[o.0 as usize];
    let base = domain.place_pose(Place::Base(truth.table));
    let (pan, lift) = sc.perception.default_view;
    let size = sc.layout.objects[o.0 as usize].size;
    let height = sc.layout.table(truth.table).height;
    domain.viewer().box_visible(base, pan, lift, truth.pose, size, height)
}

/// The source tables a run grasped tools from.
fn tables_collected_from(run: &TrialRun) -> BTreeSet<TableId> {
    run.world.grasps.iter().map(|&(_, tb)| tb).collect()
}

#[test]
fn trial_2_1_chooses_other_views_and_never_collects_table_3() {
    let p = planner("2.1");
    let sc = &p.sc;
    let domain = sc.domain();
    let default = sc.perception.default_view;
    print_rows("planner", p.results());
    let t3 = table(sc, "table_3");
    let t3_tools = tools_on(sc, t3);
    assert!(!t3_tools.is_empty(), "2.1 has tools on table_3");
    for run in &p.runs {
        let seed = run.result.seed;
        let from = tables_collected_from(run);
        assert!(!from.is_empty(), "2.1 seed {seed}: nothing was grasped");
        for &tb in &from {
            // The default camera pose fails the frustum check on the true
            // poses of the table's tools: not all of them are fully in view.
            let unseen: Vec<&str> = tools_on(sc, tb)
                .into_iter()
                .filter(|&o| !default_view_sees(sc, &domain, o))
                .map(|o| name(sc, o))
                .collect();
            assert!(
                !unseen.is_empty(),
                "2.1 seed {seed}: the default view {default:?} sees every tool on {} whole",
                sc.layout.table(tb).name
            );
        }
        // The chosen observation poses differ from the default one: the
        // run's fine perceptions (TrialResult.views) include other poses.
        assert!(
            run.result.views.iter().any(|&v| v != default),
            "2.1 seed {seed}: every fine perception used the default view {default:?}"
        );
        // The objects on the unperceived table are never collected, never
        // grasped, and the robot never learns they exist.
        let belief = final_belief(run);
        for &o in &t3_tools {
            let n = name(sc, o);
            assert!(
                !run.result.collected_names.iter().any(|c| c == n),
                "2.1 seed {seed}: {n} (table_3) was collected"
            );
            assert!(belief.obj(o).pose.is_none(), "2.1 seed {seed}: {n} (table_3) was perceived");
        }
        assert!(!grasped_from(run, t3), "2.1 seed {seed}: something was grasped from table_3");
    }
    // The learning methods offer a perception only the views that can show
    // the object where it is believed (every view when none can), so the
    // planner cannot take a blind view over a seeing one: none in twenty
    // seeds. Before that rule a blind view's Q trailed a seeing one's by
    // only the cost of one failed read, and seed 3 took the default.
    let used = view_use(sc, &p.runs);
    assert!(
        used.blind.is_empty(),
        "2.1: the planner chose a view blind per its own check while a seeing one was \
         offered, in {:?}",
        used.blind
    );
    assert!(
        used.read.is_empty(),
        "2.1: tools the default view cannot see were read with it in seeds {:?}",
        used.read
    );
}

/// Where a trial's runs took a view that cannot show the tool.
#[derive(Debug, Default)]
struct ViewUse {
    /// (seed, tool) of the planner's choices of a view that its own frustum
    /// check (on the planner's input state) says cannot show the tool,
    /// while a candidate view that can was offered.
    blind: Vec<(u64, String)>,
    /// Seeds in which a tool the default view cannot see from the nominal
    /// base pose (true poses) was read with it.
    read: Vec<u64>,
}

fn view_use(sc: &Scenario, runs: &[TrialRun]) -> ViewUse {
    let domain = sc.domain();
    let default = sc.perception.default_view;
    let views: Vec<(i16, i16)> = std::iter::once(default)
        .chain(
            sc.perception
                .pan_set
                .iter()
                .flat_map(|&p| sc.perception.lift_set.iter().map(move |&l| (p, l))),
        )
        .collect();
    let instance = |(pan, lift): (i16, i16)| format!("perceive_method(View({pan}, {lift}))");
    let mut used = ViewUse::default();
    for run in runs {
        let seed = run.result.seed;
        let read = run.report.commands.iter().any(|c| {
            matches!(c.command, Command::ReadCurrentPose(_, o, pan, lift)
                if c.ok == Some(true) && !default_view_sees(sc, &domain, o) && (pan, lift) == default)
        });
        if read {
            used.read.push(seed);
        }
        for d in &run.report.decisions {
            let (Task::Perceive(_, o), Some(input)) = (d.task, d.input.as_ref()) else {
                continue;
            };
            let sees = |v: (i16, i16)| domain.sees(&input.state, o, v.0, v.1);
            let view_of =
                |c: &rae::CandidateLog| views.iter().copied().find(|&v| c.instance == instance(v));
            let seeing_offered = d.candidates.iter().filter_map(view_of).any(sees);
            let chosen = view_of(&d.candidates[d.chosen]);
            if d.by == ChoiceBy::Planner && seeing_offered && chosen.is_some_and(|v| !sees(v)) {
                used.blind.push((seed, name(sc, o).to_string()));
            }
        }
    }
    used
}

/// The check above can fail: the paper's methods offer every view to every
/// perception, and over the twenty seeds the planner takes views blind per
/// its own check over seeing ones.
#[test]
fn trial_2_1_the_paper_methods_take_blind_views() {
    let mut sc = load("2.1");
    sc.methods = Methods::Paper;
    let runs: Vec<TrialRun> = SEEDS.map(|seed| run(&sc, Chooser::Planner, seed, true)).collect();
    let used = view_use(&sc, &runs);
    println!("2.1 with the paper's methods: {used:?}");
    assert!(!used.blind.is_empty(), "2.1, paper's methods: no blind view in 20 seeds");
}

/// The strict reading of trial 2.1: the default view misses every tool of
/// the table the robot collects from, and no chosen pose is the default.
#[test]
fn trial_2_1_default_view_misses_every_tool_and_no_view_is_default() {
    let p = planner("2.1");
    let sc = &p.sc;
    let domain = sc.domain();
    let default = sc.perception.default_view;
    let mut seen_whole = BTreeSet::new();
    for run in &p.runs {
        for tb in tables_collected_from(run) {
            for o in tools_on(sc, tb) {
                if default_view_sees(sc, &domain, o) {
                    seen_whole.insert(name(sc, o).to_string());
                }
            }
        }
    }
    let no_default = seeds_where(p.runs.iter(), |r| r.result.views.iter().all(|&v| v != default));
    println!(
        "2.1: tools the default view {default:?} sees whole: {seen_whole:?}; \
         seeds without the default view among the views: {no_default:?}"
    );
    assert!(
        seen_whole.is_empty(),
        "2.1: the default view {default:?} has the true boxes of {seen_whole:?} fully in the \
         frustum from the nominal base pose (the scenario says it cannot see the tools whole)"
    );
    // Every seed: the default view shows none of these tools whole, and the
    // learning methods offer it only where it shows the believed pose.
    assert_rate("2.1 no view is the default view", &no_default, 1.0);
}

// ---------------------------------------------------------------------------
// Study 3: execution failures.

fn estop_window(sc: &Scenario) -> (f64, f64) {
    let windows: Vec<(f64, f64)> = sc
        .faults
        .iter()
        .filter_map(|f| match *f {
            Fault::EStop { at, duration } => Some((at, at + duration)),
            _ => None,
        })
        .collect();
    assert_eq!(windows.len(), 1, "3.1 has one e-stop");
    windows[0]
}

#[test]
fn trial_3_1_keeps_going_through_the_estop() {
    let p = planner("3.1");
    let (from, to) = estop_window(&p.sc);
    print_rows("planner", p.results());
    // The e-stop stops arm commands in 20/20 now; "most seeds": >= 90%.
    let stopped = seeds_where(p.runs.iter(), |r| r.result.estop_failures > 0);
    assert_rate("3.1 arm commands failed in the e-stop window", &stopped, 0.90);
    for run in &p.runs {
        let seed = run.result.seed;
        let cmds = &run.report.commands;
        let in_window = |c: &rae::CommandLog<Mobipick>| {
            let end = c.ended.map_or(f64::INFINITY, |e| e.0);
            c.dispatched.0 < to && end >= from
        };
        let failed: Vec<usize> = (0..cmds.len())
            .filter(|&k| {
                cmds[k].command.uses_arm() && cmds[k].ok == Some(false) && in_window(&cmds[k])
            })
            .collect();
        // The actor's log and the world agree on what the e-stop stopped.
        assert_eq!(
            failed.len(),
            run.result.estop_failures,
            "3.1 seed {seed}: failed arm commands in the window vs the world's e-stop failures"
        );
        // No arm command gets through while the e-stop is engaged.
        for c in cmds.iter().filter(|c| c.command.uses_arm() && in_window(c)) {
            assert_ne!(
                c.ok,
                Some(true),
                "3.1 seed {seed}: {:?} succeeded inside the e-stop window",
                c.command
            );
        }
        // Every failed arm command in the window is waited out and tried
        // again: Waits follow it directly, and the next other command is
        // the same one, dispatched after the release (it may then fail on
        // its own, e.g. a grasp, and be retried by its method).
        for &k in &failed {
            let c = &cmds[k];
            let next = (k + 1..cmds.len()).find(|&j| !matches!(cmds[j].command, Command::Wait(..)));
            let waits = next.unwrap_or(cmds.len()) - (k + 1);
            let retried =
                next.is_some_and(|j| cmds[j].command == c.command && cmds[j].dispatched.0 >= to);
            assert!(
                waits > 0 && retried,
                "3.1 seed {seed}: {:?} failed at {:?} in the e-stop window and was not waited \
                 out ({waits} waits) and retried (next: {:?})",
                c.command,
                c.ended,
                next.map(|j| (&cmds[j].command, cmds[j].dispatched, cmds[j].ok))
            );
        }
        // The actor keeps going and finishes: both e-stop events were
        // handled, the root task succeeded and tools arrived after the release.
        let events: Vec<_> = run.report.roots.iter().filter(|r| r.event).collect();
        assert_eq!(events.len(), 2, "3.1 seed {seed}: engaged and released events");
        assert!(
            events.iter().all(|r| matches!(r.outcome, Some(Ok(())))),
            "3.1 seed {seed}: an e-stop event failed"
        );
        assert!(root_ok(run), "3.1 seed {seed}: the root task did not succeed");
        assert!(
            run.world.deliveries.iter().any(|&(t, _)| t.0 > to),
            "3.1 seed {seed}: nothing was delivered after the e-stop was released"
        );
    }
    // 3/4 or better in 19/20 now: >= 90%.
    let most = seeds_where(p.runs.iter(), |r| r.result.collected >= 3);
    assert_rate("3.1 3/4 or better", &most, 0.90);
}

#[test]
fn trial_3_2_turns_to_another_table_and_returns() {
    let p = planner("3.2");
    let sc = &p.sc;
    let (t1, t2) = (table(sc, "table_1"), table(sc, "table_2"));
    let t1_tools: Vec<String> = tools_on(sc, t1).iter().map(|&o| name(sc, o).into()).collect();
    let t2_tools: Vec<String> = tools_on(sc, t2).iter().map(|&o| name(sc, o).into()).collect();
    print_rows("planner", p.results());
    let mut turned = Vec::new();
    let mut collected_t1 = Vec::new();
    let mut returned = Vec::new();
    for run in &p.runs {
        let seed = run.result.seed;
        // (index, destination, ok) of every drive.
        let moves: Vec<(usize, Place, Option<bool>)> = run
            .report
            .commands
            .iter()
            .enumerate()
            .filter_map(|(k, c)| match c.command {
                Command::Move(_, _, to) => Some((k, to, c.ok)),
                _ => None,
            })
            .collect();
        let Some(first) = moves.iter().position(|m| m.1 == Place::Base(t2)) else {
            println!("3.2 seed {seed}: never drove to table_2");
            continue;
        };
        // The first three drives to table_2 fail, one right after the
        // other in the command log (the drive's retry count is 2).
        let three = moves.get(first..first + 3).unwrap_or(&[]);
        let failed_in_a_row = three.len() == 3
            && three.iter().all(|m| m.1 == Place::Base(t2) && m.2 == Some(false))
            && three.windows(2).all(|w| w[1].0 == w[0].0 + 1);
        // The next drive goes to another table: table_1 with the paper's
        // methods; with the learning ones often the empty table_3 nearby
        // first (a short look, after which table_2 may be chosen again).
        let next = moves.get(first + 3);
        let turns = failed_in_a_row && next.is_some_and(|m| m.1 != Place::Base(t2));
        println!(
            "3.2 seed {seed}: drives from the first to table_2: {:?}",
            moves[first..(first + 5).min(moves.len())]
                .iter()
                .map(|m| (m.1, m.2))
                .collect::<Vec<_>>()
        );
        if !turns {
            continue;
        }
        turned.push(seed);
        // Tools are collected at table_1 (grasped from it and on the target).
        let names = &run.result.collected_names;
        if grasped_from(run, t1) && names.iter().any(|n| t1_tools.contains(n)) {
            collected_t1.push(seed);
        }
        // Later it returns to table_2 and collects there.
        let after = next.expect("checked above").0;
        let back = moves.iter().any(|m| m.0 > after && m.1 == Place::Base(t2) && m.2 == Some(true));
        if back && names.iter().any(|n| t2_tools.contains(n)) {
            returned.push(seed);
        }
    }
    // The injected fault is deterministic: 20/20 now; >= 95% allows a seed
    // where the planner does not go for table_2 first.
    assert_rate("3.2 three failed drives to table_2, then to another table", &turned, 0.95);
    // 19/20 now (seed 18: the multimeter's grasp fails twice); >= 85%.
    assert_rate("3.2 tools collected at table_1 after turning", &collected_t1, 0.85);
    // 20/20 now; >= 90%.
    assert_rate("3.2 returned to table_2 and collected there", &returned, 0.90);
}

#[test]
fn trial_3_3_never_collects_the_mustard() {
    let p = planner("3.3");
    let sc = &p.sc;
    let mustard = object(sc, "mustard");
    print_rows("planner", p.results());
    for run in &p.runs {
        let seed = run.result.seed;
        assert!(
            !run.result.collected_names.iter().any(|n| n == "mustard"),
            "3.3 seed {seed}: the mustard was collected"
        );
        assert!(
            !run.world.grasps.iter().any(|&(o, _)| o == mustard),
            "3.3 seed {seed}: the mustard was grasped"
        );
        assert!(
            final_belief(run).obj(mustard).pose.is_none(),
            "3.3 seed {seed}: the mustard was detected"
        );
    }
    let others: Vec<String> = (0..sc.layout.objects.len())
        .map(|i| ObjId(i as u8))
        .filter(|&o| o != mustard && sc.layout.objects[o.0 as usize].class == ObjectClass::Tool)
        .map(|o| name(sc, o).to_string())
        .collect();
    let rest =
        seeds_where(p.runs.iter(), |r| others.iter().all(|n| r.result.collected_names.contains(n)));
    // 20/20 now; >= 90%.
    assert_rate(&format!("3.3 everything but the mustard collected {others:?}"), &rest, 0.90);
    assert_rate("3.3 root task succeeded", &seeds_where(p.runs.iter(), root_ok), 1.0);
}

// ---------------------------------------------------------------------------
// The first table: the planner's choice against an independent estimate.

/// For the first `collect_objs_from_table` decision of a run: the index of
/// the run's choice among the candidates, and an independent estimate of
/// each candidate's expected utility. The estimate gives the decision 100 x
/// the scenario's rollouts, split evenly over its candidates: each table is
/// evaluated on its own, by planning the decision with that table fixed (the
/// record extended by the choice), so the weaker one is not starved of
/// rollouts as in a single UCB search; two workers, a seed of its own.
fn first_table_estimate(
    sc: &Scenario,
    domain: &Mobipick,
    run: &TrialRun,
) -> (usize, Vec<(String, f64)>) {
    let seed = run.result.seed;
    let d = run
        .report
        .decisions
        .iter()
        .find(|d| matches!(d.task, Task::CollectObjsFromTable(_)))
        .unwrap_or_else(|| panic!("{} seed {seed}: no choice of table", sc.trial));
    assert_eq!(d.by, ChoiceBy::Planner, "{} seed {seed}: the table was not planned", sc.trial);
    assert_eq!(
        simrobot::first_table_choice(&run.report).as_deref(),
        Some(d.candidates[d.chosen].instance.as_str())
    );
    let input = d.input.as_ref().expect("decision inputs are kept");
    let cands = opmodel::instances(domain, &d.task, &input.state);
    let names: Vec<String> = cands.iter().map(|c| opmodel::describe(domain, c)).collect();
    let logged: Vec<&str> = d.candidates.iter().map(|c| c.instance.as_str()).collect();
    assert_eq!(names, logged, "{} seed {seed}: candidates differ from the log", sc.trial);
    let settings = upom::Settings {
        rollouts: Some(sc.planner.rollouts * 100 / cands.len() as u32),
        depth: sc.planner.depth,
        exploration: sc.planner.exploration,
        workers: 2,
        simulate_retries: sc.planner.simulate_retries,
        seed: 0x1DE7_0000 + seed,
        ..upom::Settings::default()
    };
    let utility = sc.utility();
    let values = cands
        .iter()
        .zip(names)
        .map(|(c, n)| {
            let mut fixed = input.clone();
            fixed.record.entries.push(Entry::Choose(c.clone()));
            let a = upom::plan(domain, &utility, &fixed, &settings)
                .unwrap_or_else(|e| panic!("{} seed {seed}: {n}: {e}", sc.trial));
            (n, a.q)
        })
        .collect();
    (d.chosen, values)
}

fn assert_first_table_is_the_best(trial: &str) {
    let p = planner(trial);
    let domain = p.sc.domain();
    let started = Instant::now();
    let mut agree = Vec::new();
    for run in p.runs.iter().filter(|r| ESTIMATE_SEEDS.contains(&r.result.seed)) {
        let (chosen, values) = first_table_estimate(&p.sc, &domain, run);
        let best = (0..values.len())
            .max_by(|&i, &j| values[i].1.total_cmp(&values[j].1))
            .expect("a choice has candidates");
        println!(
            "{trial} seed {:2}: chose {} ({:?}); independent estimate {:?}",
            run.result.seed, values[chosen].0, run.result.first_table, values
        );
        // The estimate's own noise (a third of 100x the rollouts per
        // candidate) is about 0.1 here: a choice within 0.5 % of the best
        // is as good as the estimate can tell. With the learning belief the
        // empty table_3 of 3.3, on the way and perhaps holding the mustard,
        // is such a near-tie with table_2.
        if chosen == best || values[chosen].1 >= values[best].1 * 0.995 {
            agree.push(run.result.seed);
        }
    }
    let n = ESTIMATE_SEEDS.count();
    let rate = agree.len() as f64 / n as f64;
    println!(
        "{trial}: the first table is the estimate's best in {}/{n} seeds ({:.1}s)",
        agree.len(),
        started.elapsed().as_secs_f64()
    );
    let misses: Vec<u64> = ESTIMATE_SEEDS.filter(|s| !agree.contains(s)).collect();
    assert!(
        rate >= 0.9,
        "{trial}: the chosen first table is the independent estimate's best in only {}/{n} \
         seeds (need >= 90%); it differs for seeds {misses:?}",
        agree.len()
    );
}

#[test]
fn first_table_is_the_best_1_1() {
    assert_first_table_is_the_best("1.1");
}

#[test]
fn first_table_is_the_best_1_2() {
    assert_first_table_is_the_best("1.2");
}

#[test]
fn first_table_is_the_best_3_1() {
    assert_first_table_is_the_best("3.1");
}

#[test]
fn first_table_is_the_best_3_3() {
    assert_first_table_is_the_best("3.3");
}

// ---------------------------------------------------------------------------
// Controls: the actor without planning.

#[test]
fn controls_first_and_random_differ_from_the_planner_in_1_1() {
    let p = planner("1.1");
    let first = baseline("1.1", Chooser::First);
    let random = baseline("1.1", Chooser::Random);
    for ((a, b), c) in p.results().zip(first.results()).zip(random.results()) {
        println!(
            "1.1 seed {:2}: utility planner {:6.2} first {:6.2} random {:6.2} | box {} {} {} | \
             first table {:?} {:?} {:?}",
            a.seed,
            a.utility,
            b.utility,
            c.utility,
            a.box_used,
            b.box_used,
            c.box_used,
            a.first_table,
            b.first_table,
            c.first_table
        );
    }
    let t1 = Some("table_1".to_string());
    let t2 = Some("table_2".to_string());
    let box_used = |r: &Runs| seeds_where(r.runs.iter(), |x| x.result.box_used);
    let took =
        |r: &Runs, t: &Option<String>| seeds_where(r.runs.iter(), |x| &x.result.first_table == t);
    let (pb, fb, rb) = (box_used(p), box_used(&first), box_used(&random));
    println!("box used: planner {}/20, first {}/20, random {}/20", pb.len(), fb.len(), rb.len());
    // Box use: First never (the box method is enumerated second), Random
    // sometimes, the planner (nearly) always.
    assert!(fb.is_empty(), "First used the box in seeds {fb:?}");
    assert!(!rb.is_empty(), "Random never used the box");
    assert!(rb.len() < pb.len(), "Random used the box as often as the planner");
    // The first table: First takes table_1 (listed first), the planner
    // table_2 (20/20 now; >= 90%), Random either.
    assert_rate("1.1 First takes table_1 first", &took(&first, &t1), 1.0);
    assert_rate("1.1 planner takes table_2 first", &took(p, &t2), 0.90);
    let (r1, r2) = (took(&random, &t1), took(&random, &t2));
    println!("Random took table_1 first in {}/20, table_2 in {}/20", r1.len(), r2.len());
    assert!(!r1.is_empty() && !r2.is_empty(), "Random always took the same first table");
    // Mean utility: the planner's beats First's by a clear margin (30%;
    // about 80% now) and Random's.
    let (up, uf, ur) = (
        mean(p.results().map(|r| r.utility)),
        mean(first.results().map(|r| r.utility)),
        mean(random.results().map(|r| r.utility)),
    );
    println!("mean utility: planner {up:.2}, first {uf:.2}, random {ur:.2}");
    assert!(up >= 1.3 * uf, "planner's mean utility {up:.2} is not 30% above First's {uf:.2}");
    assert!(up > ur, "planner's mean utility {up:.2} is not above Random's {ur:.2}");
    // Per seed: 19/20 now (seed 19 loses two tools); >= 85%.
    let better: Vec<u64> = p
        .results()
        .zip(first.results())
        .filter(|(a, b)| a.utility > b.utility)
        .map(|(a, _)| a.seed)
        .collect();
    assert_rate("1.1 planner utility > First utility, same seed", &better, 0.85);
}

#[test]
fn controls_planner_beats_no_planning_in_every_trial() {
    let mut lines = Vec::new();
    for (trial, _) in TRIALS {
        let p = planner(trial);
        let first = baseline(trial, Chooser::First);
        let random = baseline(trial, Chooser::Random);
        let (up, uf, ur) = (
            mean(p.results().map(|r| r.utility)),
            mean(first.results().map(|r| r.utility)),
            mean(random.results().map(|r| r.utility)),
        );
        lines.push(format!(
            "{trial}: mean utility planner {up:6.2}  first {uf:6.2}  random {ur:6.2}"
        ));
        assert!(up > uf, "{trial}: planner's mean utility {up:.2} <= First's {uf:.2}");
        assert!(up > ur, "{trial}: planner's mean utility {up:.2} <= Random's {ur:.2}");
        // Where there is a choice of first table, First takes the one listed first.
        if trial != "2.1" {
            let t1 = Some("table_1".to_string());
            let took = seeds_where(first.runs.iter(), |r| r.result.first_table == t1);
            let any = seeds_where(first.runs.iter(), |r| r.result.first_table.is_some());
            assert_eq!(took, any, "{trial}: First did not start at table_1");
        }
    }
    for l in lines {
        println!("{l}");
    }
}

// ---------------------------------------------------------------------------
// Determinism.

fn canonical(r: &TrialResult) -> String {
    let mut r = r.clone();
    r.planning_s = 0.0;
    serde_json::to_string(&r).expect("a result serialises")
}

#[test]
fn determinism_same_seed_same_result() {
    for (trial, _) in TRIALS {
        let p = planner(trial);
        for seed in SEEDS {
            let kept = canonical(&p.runs[(seed - 1) as usize].result);
            let a = canonical(&run(&p.sc, Chooser::Planner, seed, false).result);
            let b = canonical(&run(&p.sc, Chooser::Planner, seed, false).result);
            assert_eq!(a, b, "{trial} seed {seed}: two planner runs differ");
            assert_eq!(a, kept, "{trial} seed {seed}: keeping decision inputs changed the run");
        }
        for chooser in [Chooser::First, Chooser::Random] {
            for seed in SEEDS {
                let a = canonical(&run(&p.sc, chooser, seed, false).result);
                let b = canonical(&run(&p.sc, chooser, seed, false).result);
                assert_eq!(a, b, "{trial} seed {seed}: two {chooser:?} runs differ");
            }
        }
    }
}
