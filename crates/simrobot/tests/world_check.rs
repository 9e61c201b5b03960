//! The simulated Mobipick's world checked against the domain's model
//! (`rae::check_world`): every effect the model gives a command is
//! reported by the simulator, on the six trials of Table II (5 seeds each,
//! random choices as the actor without a planner makes them).

use mobipick::{Command, Mobipick, Observation, Scenario, Task};
use opmodel::Seconds;
use rae::{check_world, CommandId, Report, World, WorldCheck, WorldCheckError};
use simrobot::SimWorld;
use std::collections::BTreeSet;
use std::path::Path;

const TRIALS: [&str; 6] = [
    "1.1-box-used.toml",
    "1.2-box-unavailable.toml",
    "2.1-spread-out.toml",
    "3.1-arm-failed.toml",
    "3.2-navigation-failed.toml",
    "3.3-perception-failed.toml",
];

#[test]
fn the_simulated_world_reports_what_the_model_says() {
    for file in TRIALS {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios").join(file);
        let sc = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let domain = sc.domain();
        let (mut commands, mut compared, mut unmatched) = (0, 0, BTreeSet::new());
        for seed in 1..=5 {
            let mut world = SimWorld::new(&sc, seed);
            let roots = [Task::CollectAllObjs(domain.robot)];
            let check = WorldCheck { seed, ..WorldCheck::default() };
            let r = check_world(&domain, &mut world, &roots, domain.initial_state(), &check)
                .unwrap_or_else(|e| panic!("{file} seed {seed}: {e}"));
            commands += r.commands;
            compared += r.compared;
            unmatched.extend(r.unmatched);
        }
        eprintln!("{file}: {compared} of {commands} commands compared; unmatched {unmatched:?}");
        assert!(compared * 2 > commands, "{file}: most commands are compared");
        // The check does not take the world's own events: in 3.1 the
        // e-stop's task never runs, so the belief never holds it, and the
        // arm commands the world fails under it are outcomes the model
        // (without an e-stop) never draws. Nothing else is left unmatched.
        let explained = |u: &String| {
            file.starts_with("3.1") && u.starts_with("SetArmJoints(") && u.ends_with(": failed")
        };
        assert!(unmatched.iter().all(explained), "{file}: unmatched outcomes {unmatched:?}");
    }
}

/// The simulated world with the author's mistake of the issue: the robot's
/// new base pose left out of every report.
struct Forgetful(SimWorld);

impl World<Mobipick> for Forgetful {
    fn start(&mut self, id: CommandId, c: &Command, now: Seconds) -> Option<Seconds> {
        self.0.start(id, c, now)
    }

    fn finish(
        &mut self,
        id: CommandId,
        c: &Command,
        t0: Seconds,
        now: Seconds,
    ) -> Report<Mobipick> {
        let mut r = self.0.finish(id, c, t0, now);
        r.observations.retain(|o| !matches!(o, Observation::Base(..)));
        r
    }
}

#[test]
fn a_simulated_world_that_forgets_the_base_pose_is_named() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/1.1-box-used.toml");
    let sc = Scenario::load(&path).unwrap_or_else(|e| panic!("{e}"));
    let domain = sc.domain();
    let mut world = Forgetful(SimWorld::new(&sc, 1));
    let roots = [Task::CollectAllObjs(domain.robot)];
    let err =
        check_world(&domain, &mut world, &roots, domain.initial_state(), &WorldCheck::default())
            .expect_err("the base pose is never reported");
    let WorldCheckError::Unreported(report) = &err else { panic!("expected gaps, got {err}") };
    eprintln!("{err}");
    assert!(
        report.gaps.iter().any(|g| g.path.starts_with("base") && g.command.starts_with("Move(")),
        "the base pose after a Move is named: {err}"
    );
}
