//! What a robot reports is input too: an observation the domain refuses (an
//! object id out of range, a NaN pose) is skipped with a problem in the
//! report, the belief is unchanged, and the run goes on to its end.

use mobipick::{ObjId, Observation, Pose, Scenario, Task};
use rae::{Actor, ActorSettings, ChannelPlatform, Mode, Problem, Status};
use std::path::PathBuf;
use std::time::Duration;

#[test]
fn refused_observations_are_skipped_and_reported() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let sc = Scenario::load(&root.join("scenarios/1.1-box-used.toml")).expect("1.1 loads");
    let domain = sc.domain();
    let (platform, link) = ChannelPlatform::new();
    // The robot: the first command "succeeds" with nonsense observations,
    // every later one fails; bounded, and it stops when the actor is gone.
    let robot = std::thread::spawn(move || {
        for k in 0..10_000 {
            let Ok((id, _command)) = link.commands.recv_timeout(Duration::from_secs(5)) else {
                return k;
            };
            let observations = if k == 0 {
                vec![
                    Observation::Object(ObjId(99), Pose::new(1.0, 1.0, 0.0), false),
                    Observation::Base(Pose::new(f64::NAN, 0.0, 0.0), None),
                ]
            } else {
                Vec::new()
            };
            if link.status.send(Status::Done { id, ok: k == 0, observations }).is_err() {
                return k;
            }
        }
        10_000
    });
    let state = domain.initial_state();
    let before = serde_json::to_string(&state).expect("state serialises");
    let mut actor =
        Actor::new(&domain, sc.utility(), ActorSettings::new(Mode::First), platform, state)
            .expect("an actor");
    actor.submit(Task::CollectAllObjs(domain.robot));
    actor.run_until_idle().expect("the run ends");
    let report = actor.report();
    let invalid: Vec<&String> = report
        .problems
        .iter()
        .filter_map(|p| match p {
            Problem::InvalidObservation { why, .. } => Some(why),
            _ => None,
        })
        .collect();
    assert_eq!(invalid.len(), 2, "{:?}", report.problems);
    assert!(invalid.iter().any(|w| w.contains("99")), "{invalid:?}");
    assert!(report.roots.iter().all(|r| r.outcome.is_some()), "every root ended");
    let after = serde_json::to_string(actor.state()).expect("state serialises");
    // The first command's own effect aside (none: its observations were
    // refused), the belief holds no object 99 and no NaN.
    assert!(!after.contains("null") || before.contains("null"), "no NaN entered the belief");
    drop(actor);
    assert!(robot.join().expect("the robot thread ends") > 1);
}
