//! Generated scenarios of the two example domains (the delivery robot,
//! `examples/delivery/generate.rs`; spring doors,
//! `examples/spring_doors/generate.rs`): 1,000 seeds each are drawn,
//! validated, written to files, read back unchanged, drawn again to the
//! same text, and run with the actor (every one taking the first applicable
//! instance, the first 50 planning with UPOM); a few keep the replay and
//! task-class contracts.

#[path = "../examples/delivery/domain.rs"]
mod delivery;
#[path = "../examples/spring_doors/domain.rs"]
mod spring_doors;

use std::collections::HashSet;
use std::path::{Path, PathBuf};

use rae::{Mode, RunReport};

/// Seeds drawn per domain.
const SEEDS: u64 = 1000;
/// Seeds (the first ones) also run with the planner.
const PLANNED: u64 = 50;
/// Rollouts per planned decision.
const ROLLOUTS: u32 = 20;

/// A fresh directory under the system's temporary one, removed on drop.
struct TempDir(PathBuf);

impl TempDir {
    fn new(tag: &str) -> TempDir {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let dir = std::env::temp_dir()
            .join(format!("generated-domains-{tag}-{}-{nanos}", std::process::id()));
        std::fs::create_dir_all(&dir).expect("the temporary directory can be created");
        TempDir(dir)
    }

    fn path(&self) -> &Path {
        &self.0
    }
}

impl Drop for TempDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// Write `text` to `path` and read it back.
fn round_trip_file(path: &Path, text: &str) -> String {
    std::fs::write(path, text).expect("the file can be written");
    std::fs::read_to_string(path).expect("the file can be read")
}

/// A run ended well for this test: every root task ended, the actor met no
/// problem, the utility is finite.
fn assert_ran<D: opmodel::Domain>(what: &str, r: &RunReport<D>) {
    assert!(r.problems.is_empty(), "{what}: {:?}", r.problems);
    assert!(r.roots.iter().all(|x| x.outcome.is_some()), "{what}: a root task did not end");
    assert!(r.utility().is_finite(), "{what}: utility {}", r.utility());
}

// ---------------------------------------------------------------------------
// Delivery
// ---------------------------------------------------------------------------

mod deliveries {
    use super::delivery::generate::{
        generate, needs_recharge, GenerateError, GeneratorSettings, Interval,
    };
    use super::delivery::sim::{run, Scenario};
    use super::delivery::{utility, Command};
    use super::*;

    #[test]
    fn generated_delivery_scenarios_are_valid_round_trip_and_run() {
        let settings = GeneratorSettings::default();
        let dir = TempDir::new("delivery");
        let (mut texts, mut rooms, mut parcels) = (HashSet::new(), Vec::new(), Vec::new());
        let (mut recharge, mut charged, mut locked, mut readers) = (0, 0, 0, 0);
        let (mut utility_first, mut utility_planned, mut utility_first_50) = (0.0, 0.0, 0.0);
        for seed in 0..SEEDS {
            let g = generate(&settings, seed).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            let s = &g.scenario;
            s.check().unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            // The file reads back as it was written, to the same scenario and text.
            let path = dir.path().join(format!("delivery-{seed}.toml"));
            let read = round_trip_file(&path, &g.text);
            assert_eq!(read, g.text, "seed {seed}");
            let back = Scenario::parse(&read).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            assert_eq!(&back, s, "seed {seed}");
            assert_eq!(back.to_toml().ok().as_deref(), Some(g.text.as_str()), "seed {seed}");
            // The same seed draws the same text.
            let again = generate(&settings, seed).map(|a| a.text);
            assert_eq!(again.as_deref().ok(), Some(g.text.as_str()), "seed {seed}");
            texts.insert(g.text.clone());

            rooms.push(s.map.rooms.len());
            parcels.push(s.start.parcels.len());
            recharge += usize::from(needs_recharge(s));
            locked += s.truth.doors.iter().filter(|d| d.locked).count();
            readers += s.map.doors.iter().filter(|d| d.card_reader).count();

            let d = s.domain();
            let what = format!("delivery seed {seed}");
            let first = run(s, &d, Mode::First, seed).unwrap_or_else(|e| panic!("{what}: {e}"));
            assert_ran(&what, &first);
            let charges = |r: &RunReport<_>| {
                r.commands.iter().filter(|c| matches!(c.command, Command::Charge(_))).count()
            };
            charged += usize::from(charges(&first) > 0);
            utility_first += first.utility();
            if seed < PLANNED {
                let plan = upom::Settings {
                    simulate_retries: true,
                    ..upom::Settings::default().with_rollouts(ROLLOUTS).with_seed(seed)
                };
                let planned =
                    run(s, &d, Mode::Plan(plan), seed).unwrap_or_else(|e| panic!("{what}: {e}"));
                assert_ran(&what, &planned);
                utility_planned += planned.utility();
                utility_first_50 += first.utility();
            }
        }
        let n = SEEDS as usize;
        eprintln!(
            "delivery: {} distinct texts; rooms {}-{}, parcels {}-{}; {recharge} start short \
             of their first delivery, {charged} first-instance runs recharged; {locked} doors \
             locked, {readers} readers; mean utility first {:.3}, first {PLANNED} planned {:.3} \
             vs first {:.3}",
            texts.len(),
            rooms.iter().min().unwrap_or(&0),
            rooms.iter().max().unwrap_or(&0),
            parcels.iter().min().unwrap_or(&0),
            parcels.iter().max().unwrap_or(&0),
            utility_first / SEEDS as f64,
            utility_planned / PLANNED as f64,
            utility_first_50 / PLANNED as f64,
        );
        assert_eq!(texts.len(), n, "every seed draws another scenario");
        assert_eq!((rooms.iter().min(), rooms.iter().max()), (Some(&3), Some(&8)));
        assert_eq!((parcels.iter().min(), parcels.iter().max()), (Some(&1), Some(&4)));
        // Some maps need a recharge, most do not.
        assert!(recharge > n / 20 && recharge < n / 2, "{recharge} of {n} need a recharge");
        assert!(charged > n / 50, "only {charged} of {n} runs recharged");
        assert!(locked > 0 && readers > 0);
    }

    #[test]
    fn the_shipped_scenario_is_valid_and_round_trips() {
        let s = Scenario::shipped();
        s.check().unwrap_or_else(|e| panic!("{e}"));
        let text = s.to_toml().unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(Scenario::parse(&text).as_ref(), Ok(&s));
        // A broken file is refused, naming the field.
        let bad = text.replacen("battery = 45.0", "battery = 450.0", 1);
        let e = Scenario::parse(&bad).map(|_| ()).expect_err("a charge of 450 %");
        assert!(e.to_string().contains("`start.battery`"), "{e}");
    }

    #[test]
    fn bad_generator_settings_are_refused() {
        let d = GeneratorSettings::default;
        let too_many = GeneratorSettings { rooms: Interval { min: 3, max: 11 }, ..d() };
        let not_a_chance = GeneratorSettings { lockable: 1.5, ..d() };
        let no_parcels = GeneratorSettings { parcels: Interval { min: 0, max: 4 }, ..d() };
        for s in [too_many, not_a_chance, no_parcels] {
            assert!(matches!(generate(&s, 0), Err(GenerateError::Settings { .. })), "{s:?}");
        }
    }

    #[test]
    fn generated_delivery_domains_keep_the_replay_and_task_class_contracts() {
        let u = utility();
        for seed in 0..5 {
            let g = generate(&GeneratorSettings::default(), seed).expect("generates");
            let s = &g.scenario;
            let d = s.domain();
            let roots: Vec<_> = s.roots().into_iter().map(|t| (t, s.start.clone())).collect();
            let c = opmodel::testkit::check_domain(&d, &u, &roots, 50, seed)
                .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            assert_eq!(c.runs, 50 * roots.len());
            assert!(c.entries > 100 && c.tasks > 2, "seed {seed}: {c:?}");
        }
    }
}

// ---------------------------------------------------------------------------
// Spring doors
// ---------------------------------------------------------------------------

mod springs {
    use super::spring_doors::generate::{generate, GenerateError, GeneratorSettings, Interval};
    use super::spring_doors::{planner, problems, run, utility, Kind, Problem};
    use super::*;

    #[test]
    fn generated_spring_door_problems_are_valid_round_trip_and_run() {
        let settings = GeneratorSettings::default();
        let dir = TempDir::new("spring-doors");
        let (mut texts, mut rooms, mut springs, mut doors) = (HashSet::new(), Vec::new(), 0, 0);
        let (mut utility_first, mut utility_planned, mut utility_first_50) = (0.0, 0.0, 0.0);
        for seed in 0..SEEDS {
            let g = generate(&settings, seed).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            let p = &g.problem;
            p.check().unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            let path = dir.path().join(format!("spring-doors-{seed}.toml"));
            let read = round_trip_file(&path, &g.text);
            assert_eq!(read, g.text, "seed {seed}");
            let back = Problem::parse(&read).unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            assert_eq!(&back, p, "seed {seed}");
            assert_eq!(back.to_toml().ok().as_deref(), Some(g.text.as_str()), "seed {seed}");
            let again = generate(&settings, seed).map(|a| a.text);
            assert_eq!(again.as_deref().ok(), Some(g.text.as_str()), "seed {seed}");
            texts.insert(g.text.clone());
            // The world's physics is not what the model estimates.
            assert_ne!(p.physics, p.estimates, "seed {seed}");

            rooms.push(p.layout.rooms);
            doors += p.truth.len();
            springs += p.truth.iter().filter(|k| **k == Kind::Spring).count();

            let d = p.domain();
            let first = run(p, &d, Mode::First, seed);
            assert_ran(&format!("spring doors seed {seed}"), &first);
            utility_first += first.utility();
            if seed < PLANNED {
                let plan = upom::Settings { rollouts: Some(ROLLOUTS), ..planner() };
                let planned = run(p, &d, Mode::Plan(plan), seed);
                assert_ran(&format!("spring doors seed {seed}, planned"), &planned);
                utility_planned += planned.utility();
                utility_first_50 += first.utility();
            }
        }
        eprintln!(
            "spring doors: {} distinct texts; rooms {}-{}; {springs} of {doors} doors spring; \
             mean utility first {:.3}, first {PLANNED} planned {:.3} vs first {:.3}",
            texts.len(),
            rooms.iter().min().unwrap_or(&0),
            rooms.iter().max().unwrap_or(&0),
            utility_first / SEEDS as f64,
            utility_planned / PLANNED as f64,
            utility_first_50 / PLANNED as f64,
        );
        assert_eq!(texts.len(), SEEDS as usize, "every seed draws another problem");
        assert_eq!((rooms.iter().min(), rooms.iter().max()), (Some(&3), Some(&8)));
        assert!(springs > doors / 4 && springs < doors * 3 / 4, "{springs} of {doors}");
    }

    #[test]
    fn the_published_problems_are_valid_and_round_trip() {
        for p in problems() {
            p.check().unwrap_or_else(|e| panic!("{}: {e}", p.name));
            let text = p.to_toml().unwrap_or_else(|e| panic!("{}: {e}", p.name));
            assert_eq!(Problem::parse(&text).as_ref(), Ok(&p), "{}", p.name);
        }
        // A broken file is refused, naming the field.
        let text = problems()[0].to_toml().expect("writes");
        let bad = text.replacen("rooms = 6", "rooms = 1", 1);
        let e = Problem::parse(&bad).map(|_| ()).expect_err("one room");
        assert!(e.to_string().contains("`layout.rooms`"), "{e}");
    }

    #[test]
    fn bad_generator_settings_are_refused() {
        let d = GeneratorSettings::default;
        let alone = GeneratorSettings { robots: Interval { min: 1, max: 1 }, ..d() };
        let refused =
            |s: &GeneratorSettings| matches!(generate(s, 0), Err(GenerateError::Settings { .. }));
        assert!(refused(&alone), "one robot and spring doors");
        let ordinary = GeneratorSettings { spring: 0.0, ..alone };
        assert!(generate(&ordinary, 0).is_ok(), "one robot and ordinary doors");
        assert!(refused(&GeneratorSettings { rooms: Interval { min: 1, max: 8 }, ..d() }));
    }

    #[test]
    fn generated_spring_door_domains_keep_the_replay_and_task_class_contracts() {
        let u = utility();
        for seed in 0..5 {
            let g = generate(&GeneratorSettings::default(), seed).expect("generates");
            let p = &g.problem;
            let d = p.domain();
            let roots: Vec<_> = p.roots.iter().map(|t| (t.clone(), p.start.clone())).collect();
            let c = opmodel::testkit::check_domain(&d, &u, &roots, 50, seed)
                .unwrap_or_else(|e| panic!("seed {seed}: {e}"));
            assert_eq!(c.runs, 50 * roots.len());
            assert!(c.entries > 100 && c.tasks > 2, "seed {seed}: {c:?}");
        }
    }
}
