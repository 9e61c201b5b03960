//! A robot restarted mid-collection (issue 24, `scenarios/changing/restarted.toml`):
//! the command it runs fails, it is back at its start, and the actor is
//! told. The claims, over 20 seeds on the lab, the lab turned and mirrored,
//! and with the planned exploration and with the paper's methods: the
//! restart's exploration runs, the collection issues no command until it
//! has ended, the belief the collection goes on with was looked at again
//! (a table is perceived after the restart before any grasp), and the run
//! still delivers every tool in most seeds (not a success with tools left
//! behind, as before the hold).

use mobipick::{Command, Exploration, Methods, Scenario, Task};
use simrobot::{run, RunOptions, TrialRun};

mod support;
use support::{changing_file_as, mirrored, turned};

/// When the file restarts the robot, s.
const RESTART: f64 = 200.0;

/// The seeds every lab runs.
const SEEDS: u64 = 20;

fn lab() -> Scenario {
    let text = support::shipped("changing/restarted.toml");
    Scenario::parse("restarted.toml", &text).expect("the shipped file is valid")
}

fn runs(sc: &Scenario) -> Vec<TrialRun> {
    (1..=SEEDS)
        .map(|seed| {
            run(sc, &RunOptions { seed: Some(seed), ..RunOptions::default() }).expect("a run")
        })
        .collect()
}

/// The restart's event root: (its index, when it ended).
fn restart_root(r: &TrialRun) -> Option<(usize, f64)> {
    r.report.roots.iter().enumerate().find_map(|(i, root)| {
        let late = root.started.0 >= RESTART - 1e-9;
        (root.event && late && matches!(root.record.root, Task::Explore(_)))
            .then(|| (i, root.ended.map_or(f64::INFINITY, |e| e.0)))
    })
}

/// What one run shows, or why it breaks a claim.
fn check(name: &str, seed: u64, r: &TrialRun) -> Result<(), String> {
    let said = r.world.log.iter().any(|h| h.what == "the robot was restarted");
    if !said {
        return Err(format!("{name} seed {seed}: the world did not restart the robot"));
    }
    let Some((event, ended)) = restart_root(r) else {
        return Err(format!("{name} seed {seed}: no exploration root after the restart"));
    };
    let held = r.report.commands.iter().filter(|c| c.root != event).find(|c| {
        let t = c.dispatched.0;
        t >= RESTART && t < ended
    });
    if let Some(c) = held {
        return Err(format!(
            "{name} seed {seed}: root {} dispatched {:?} at {:.1} s, before the restart's \
             exploration ended at {ended:.1} s",
            c.root, c.command, c.dispatched.0
        ));
    }
    let after = |c: &&rae::CommandLog<mobipick::Mobipick>| c.dispatched.0 >= RESTART;
    let first_grasp = r
        .report
        .commands
        .iter()
        .filter(after)
        .position(|c| matches!(c.command, Command::Grasp(..)));
    let first_look = r
        .report
        .commands
        .iter()
        .filter(after)
        .position(|c| matches!(c.command, Command::PerceiveTable(..)) && c.ok == Some(true));
    match (first_look, first_grasp) {
        (Some(l), Some(g)) if l < g => Ok(()),
        (Some(_), None) => Ok(()),
        _ => Err(format!(
            "{name} seed {seed}: a grasp after the restart before any table was perceived again"
        )),
    }
}

#[test]
fn a_restarted_robot_looks_again_before_it_goes_on() {
    let explored = |mut sc: Scenario| {
        sc.explore = Exploration::Planned;
        sc
    };
    let paper = |mut sc: Scenario| {
        sc.methods = Methods::Paper;
        sc
    };
    let labs: [(&str, Scenario); 5] = [
        ("lab", lab()),
        ("turned", turned(lab())),
        ("mirrored", mirrored(lab())),
        ("planned exploration", explored(lab())),
        ("paper's methods", paper(lab())),
    ];
    for (name, sc) in labs {
        let rs = runs(&sc);
        let mut calm = sc.clone();
        calm.events.clear();
        let base = runs(&calm);
        let mut all = 0;
        for (seed, r) in (1..).zip(&rs) {
            check(name, seed, r).unwrap_or_else(|e| panic!("{e}"));
            all += usize::from(r.result.collected == r.result.total);
        }
        let got = support::mean(&rs, |r| r.result.collected as f64);
        let calm_got = support::mean(&base, |r| r.result.collected as f64);
        let (u, calm_u) =
            (support::mean(&rs, |r| r.result.utility), support::mean(&base, |r| r.result.utility));
        eprintln!(
            "{name}: every tool in {all} of {SEEDS} seeds; {got:.2} tools, utility {u:.2} \
             (without the restart {calm_got:.2} tools, {calm_u:.2})"
        );
        assert!(
            all * 4 >= SEEDS as usize * 3,
            "{name}: every tool delivered in only {all} of {SEEDS} seeds after the restart"
        );
        assert!(
            got >= calm_got - 0.5,
            "{name}: {got:.2} tools after the restart against {calm_got:.2} without"
        );
    }
}

#[test]
fn the_changing_lab_file_is_this_lab() {
    // The file is trial 1.1's lab with one restart and a utility horizon
    // as long as the time limit (a restart costs some 100 s of looking
    // again): the shipped trial file with those two changes.
    let built = {
        let text = support::shipped("1.1-box-used.toml");
        assert!(text.contains("eta = 500.0"), "trial 1.1's horizon moved");
        let text = text.replacen("eta = 500.0", "eta = 900.0", 1);
        let event = format!("\n[[events]]\nkind = \"restart\"\nat = {RESTART:.1}\n");
        Scenario::parse("built.toml", &format!("{text}{event}")).expect("valid")
    };
    let file = changing_file_as("restarted.toml", &built);
    assert_eq!(file.events, built.events);
    assert_eq!(file.layout, built.layout);
    assert_eq!(file.objects, built.objects);
}
