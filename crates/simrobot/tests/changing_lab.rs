//! The learning belief and methods in a lab that changes under the robot
//! (issue 11): the planner weighs looking again against moving on by
//! expected utility, an object a person puts on the table being processed
//! is collected, and the collection keeps going after failures that change
//! nothing. Each claim holds on trial 1.1, on trial 1.2 mirrored and on
//! trial 1.1 turned by 90 degrees (generated layouts), over 20 seeds.

use mobipick::{ObjId, Scenario, Task};
use opmodel::Domain;
use simrobot::{run, RunOptions, TrialRun};

mod support;
use support::{mirrored, shipped, turned};

/// A shipped trial with extra TOML (events) appended.
fn with(file: &str, extra: &str) -> Scenario {
    Scenario::parse("variant.toml", &format!("{}\n{extra}", shipped(file))).expect("valid variant")
}

/// Trial 1.1, trial 1.2 mirrored and trial 1.1 turned, each with `extra`.
fn variants(extra: &str) -> Vec<(&'static str, Scenario)> {
    vec![
        ("1.1", with("1.1-box-used.toml", extra)),
        ("1.2 mirrored", mirrored(with("1.2-box-unavailable.toml", extra))),
        ("1.1 turned", turned(with("1.1-box-used.toml", extra))),
    ]
}

fn go(sc: &Scenario, seed: u64) -> TrialRun {
    let opts = RunOptions { seed: Some(seed), keep_decisions: true, ..RunOptions::default() };
    run(sc, &opts).expect("a run")
}

fn collected(r: &TrialRun, name: &str) -> bool {
    r.result.collected_names.iter().any(|n| n == name)
}

/// The seeds every claim is checked over.
fn seeds() -> std::ops::RangeInclusive<u64> {
    1..=20
}

#[test]
fn the_generated_layouts_are_valid_labs() {
    for (name, sc) in variants("") {
        let d = sc.domain();
        for (i, o) in sc.objects.iter().enumerate() {
            let on = d.layout.table_at(o.pose.x, o.pose.y);
            assert_eq!(on, Some(o.table), "{name}: object {i} still stands on its table");
        }
        assert!(d.check_state(&d.initial_state()).is_ok(), "{name}");
    }
}

#[test]
fn an_object_put_on_the_table_being_processed_is_collected() {
    // Right after the robot looked at table_2 from its base pose (the look
    // that starts its collection), a person puts the multimeter there: the
    // robot sees it in passing while it reads the others and takes it too.
    // The paper's system left such an object behind in 1 of 3 runs.
    let event = "[[events]]\nkind = \"move\"\nobject = \"multimeter\"\ntable = \"table_2\"\n\
                 x = 0.2\ny = 0.0\nafter_base_perceived = \"table_2\"\n";
    for (name, sc) in variants(event) {
        let mut got = 0;
        for seed in seeds() {
            let r = go(&sc, seed);
            let moved = r.world.log.iter().any(|h| h.what.contains("moved multimeter"));
            assert!(moved, "{name} seed {seed}: the move happened");
            got += usize::from(collected(&r, "multimeter"));
        }
        eprintln!("{name}: the multimeter put on table_2 collected in {got} of 20 seeds");
        assert!(got >= 18, "{name}: the multimeter collected in {got} of 20 seeds (< 90 %)");
    }
    // The paper's belief never looks at table_2 again, nor learns from a
    // glimpse: the test can tell.
    let mut paper = with("1.1-box-used.toml", event);
    paper.methods = mobipick::Methods::Paper;
    let paper_got = seeds().filter(|&s| collected(&go(&paper, s), "multimeter")).count();
    eprintln!("1.1, the paper's methods: the multimeter collected in {paper_got} of 20 seeds");
    assert!(paper_got < 18, "the paper's methods collect it in {paper_got} of 20 too");
}

/// The first decision between another view and moving on (stop_looking)
/// for `o`, in a run of `sc`.
fn look_or_move_on(sc: &Scenario, o: ObjId) -> Option<upom::Decision<mobipick::Mobipick>> {
    seeds().find_map(|seed| {
        go(sc, seed).report.decisions.into_iter().find_map(|d| {
            let stop = d.candidates.iter().any(|c| c.instance.contains("stop_looking"));
            (matches!(d.task, Task::Perceive(_, x) if x == o) && stop).then_some(d.input).flatten()
        })
    })
}

fn stops(sc: &Scenario, decision: &upom::Decision<mobipick::Mobipick>) -> bool {
    let settings = upom::Settings {
        seed: 3,
        ..simrobot::planner_settings(
            sc,
            &RunOptions { rollouts: Some(4000), ..RunOptions::default() },
        )
    };
    let d = sc.domain();
    let answer = upom::plan(&d, &sc.utility(), decision, &settings).expect("plans");
    d.methods()[answer.chosen.method.0 as usize].name() == "stop_looking"
}

#[test]
fn looking_again_or_moving_on_flips_with_the_reward_or_the_prior_alone() {
    // The relay is taken away once the robot has explored: at table_2 the
    // robot misses it and must choose between another view and moving on.
    let event =
        "[[events]]\nkind = \"disappear\"\nobject = \"relay\"\nafter_perceived = \"table_3\"\n";
    let sc = with("1.1-box-used.toml", event);
    let relay = ObjId(sc.layout.objects.iter().position(|o| o.name == "relay").unwrap() as u8);
    let decision = look_or_move_on(&sc, relay).expect("some seed meets the choice");
    assert!(decision.state.obj(relay).missed, "a look has failed");
    let reward = |r: f64| {
        let mut v = sc.clone();
        v.layout.objects[relay.0 as usize].reward = r;
        v
    };
    let prior = |here: f32| {
        let mut d = decision.clone();
        d.state.obj_mut(relay).here = here;
        d
    };
    // Only the reward changes: a precious object is looked for again, a
    // worthless one is not. (With the belief of the run, still sure after
    // one miss, even a worthless relay gets another view here: stopping
    // hands the search to the other base poses, a drive away; so the
    // belief is set to an even chance.)
    let even = prior(0.5);
    assert!(!stops(&reward(300.0), &even), "a reward of 300 is worth another look");
    assert!(stops(&reward(0.5), &even), "a reward of 0.5 is not");
    // Only the prior changes: the same reward, the belief that it is there.
    let rich = reward(60.0);
    assert!(!stops(&rich, &prior(0.95)), "likely there: look again");
    assert!(stops(&rich, &prior(0.001)), "almost surely gone: move on");
}

#[test]
fn after_failures_that_change_nothing_the_collection_goes_on() {
    // Three failed drives to table_1 after exploration (trial 3.2's fault):
    // the paper's loop stops for good; the learning one goes on with the
    // time that is left, and ends by saying what was left and why.
    let mut more = 0;
    for (name, sc) in [
        ("3.2", Scenario::parse("3.2.toml", &shipped("3.2-navigation-failed.toml")).unwrap()),
        (
            "3.2 mirrored",
            mirrored(Scenario::parse("3.2.toml", &shipped("3.2-navigation-failed.toml")).unwrap()),
        ),
        (
            "3.2 turned",
            turned(Scenario::parse("3.2.toml", &shipped("3.2-navigation-failed.toml")).unwrap()),
        ),
    ] {
        let mut paper = sc.clone();
        paper.methods = mobipick::Methods::Paper;
        let (mut all, mut paper_all) = (0, 0);
        for seed in seeds() {
            let r = go(&sc, seed);
            all += usize::from(r.result.collected == r.result.total);
            let p = go(&paper, seed);
            paper_all += usize::from(p.result.collected == p.result.total);
            let root = r.report.roots.iter().find(|x| !x.event).expect("a root");
            if let Some(Err(f)) = &root.outcome {
                let why = f.to_string();
                assert!(why.contains("left"), "{name} seed {seed}: the report says why: {why}");
            }
        }
        eprintln!("{name}: everything collected in {all} of 20 seeds (the paper's: {paper_all})");
        assert!(all >= 17, "{name}: everything collected in {all} of 20 seeds");
        assert!(all >= paper_all, "{name}: {all} against the paper's {paper_all}");
        more += all - paper_all;
    }
    // Where the paper's loop stops (the shipped layout, at least), ours does not.
    assert!(more > 0, "the learning loop never collected more than the paper's");
}

#[test]
fn tables_left_are_offered_again_only_for_a_likely_tool_or_new_evidence() {
    // Every table-choice decision offers only tables worth a visit: none
    // the robot left, unless a tool there is more likely there than not
    // and was not looked for in vain (a sighting since makes it so). On
    // 1.1, and on 1.2 where the robot leaves tools in doubt behind.
    // The rule is checked on every run; a run where a left table is
    // offered again is looked for over 1.2's seeds (seed 54 was one under
    // label keys; which seeds call the robot back moves with the planner).
    let mut back = 0;
    let mut runs = vec![go(&with("1.1-box-used.toml", ""), 1)];
    let one_two = with("1.2-box-unavailable.toml", "");
    for seed in 1..=60 {
        if back > 0 {
            break;
        }
        runs.push(go(&one_two, seed));
        back += offered_again(runs.last().expect("just pushed"));
    }
    for r in &runs[..1] {
        back += offered_again(r);
    }
    assert!(back > 0, "some left table was offered again for a likely tool");
}

/// How often `run` offered a table the robot had left (asserting that each
/// such table then held a likely tool not looked for in vain).
fn offered_again(run: &TrialRun) -> usize {
    let mut back = 0;
    for d in &run.report.decisions {
        let (Task::CollectObjsFromTable(_), Some(input)) = (&d.task, &d.input) else { continue };
        for c in &d.candidates {
            let named = |t: &mobipick::TableId| c.instance.contains(&format!("TableId({}))", t.0));
            let Some(tb) = input.state.table_ids().find(named) else {
                continue;
            };
            let left = input.state.left.has(tb);
            let likely = input.state.collectable(tb).any(|o| {
                let b = input.state.obj(o);
                !b.missed && b.here >= 0.5
            });
            assert!(
                !left || likely,
                "{}: table {} offered after the robot left it",
                c.instance,
                tb.0
            );
            back += usize::from(left);
        }
    }
    back
}

#[test]
fn an_object_moved_to_a_nearer_table_not_yet_processed_is_collected_at_little_cost() {
    // Once the robot has explored, a person moves the relay from table_2 to
    // table_1, which is nearer the target: the robot misses it at table_2,
    // moves on, sees it at table_1 and collects it there. Against the same
    // file without the move, same seeds, the run loses less than 10 % of
    // its utility (the claim).
    let event = "[[events]]\nkind = \"move\"\nobject = \"relay\"\ntable = \"table_1\"\n\
                 x = 0.1\ny = -0.2\nafter_perceived = \"table_3\"\n";
    for ((name, sc), (_, still)) in variants(event).into_iter().zip(variants("")) {
        let d = sc.domain();
        let (t1, t2, goal) = (
            d.layout.table(mobipick::TableId(0)),
            d.layout.table(mobipick::TableId(1)),
            d.layout.table(d.layout.target),
        );
        assert!(t1.center.distance(&goal.center) <= t2.center.distance(&goal.center), "{name}");
        let (mut got, mut u_moved, mut u_still) = (0, 0.0, 0.0);
        for seed in seeds() {
            let r = go(&sc, seed);
            got += usize::from(collected(&r, "relay"));
            u_moved += r.result.utility;
            u_still += go(&still, seed).result.utility;
        }
        let kept = u_moved / u_still;
        eprintln!("{name}: relay in {got} of 20, {:.1} % of the utility kept", 100.0 * kept);
        assert!(got >= 19, "{name}: the relay collected in {got} of 20 seeds");
        assert!(kept > 0.90, "{name}: the move kept only {:.1} % of the utility", 100.0 * kept);
    }
}

#[test]
fn the_changing_lab_files_are_these_labs() {
    // What the README's 200-seed sweeps run is what these tests build.
    let here = "[[events]]\nkind = \"move\"\nobject = \"multimeter\"\ntable = \"table_2\"\n\
                x = 0.2\ny = 0.0\nafter_base_perceived = \"table_2\"\n";
    let nearer = "[[events]]\nkind = \"move\"\nobject = \"relay\"\ntable = \"table_1\"\n\
                  x = 0.1\ny = -0.2\nafter_perceived = \"table_3\"\n";
    for (file, event) in [("moved-here.toml", here), ("moved-nearer.toml", nearer)] {
        let built = with("1.1-box-used.toml", event);
        assert_eq!(support::changing_file_as(file, &built), built, "{file}");
    }
}
