//! A robot that fails the same way every time is retried with growing
//! pauses and then given up on: a grasp answered `ok=false` every time, a
//! result the domain cannot read every time, a command that never answers.
//! Each run ends within its documented budget, on the platform's clock, and
//! the report names what was given up on.

use opmodel::{Context, Domain, Method, Outcome, Rng, Sampled, Seconds, Utility};
use rae::{
    Actor, ActorSettings, Budget, CommandId, Mode, Platform, PlatformError, Problem, Report,
    RetryPolicy, RunReport, SimPlatform, Status, World,
};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Task {
    Fetch,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
enum Cmd {
    Grasp(u8),
}

/// A body that grasps until it holds the object (as Mobipick's collection
/// loop does): only a budget ends it against a gripper that never holds.
struct Gripper {
    methods: Vec<Method<Gripper>>,
}

impl Domain for Gripper {
    type State = ();
    type Task = Task;
    type Command = Cmd;
    type Params = ();
    type Observation = ();

    fn methods(&self) -> &[Method<Gripper>] {
        &self.methods
    }

    fn model(&self, _: &Cmd, _: &mut (), _: &mut Rng) -> Sampled {
        Sampled::success(1.0)
    }

    fn observe(&self, _: &mut (), _: &()) {}

    fn timeout(&self, _: &Cmd) -> Seconds {
        Seconds(5.0)
    }
}

fn grasp_until_held(cx: &mut dyn Context<Gripper>, _: &Task, _: &()) -> Outcome {
    loop {
        if cx.command(Cmd::Grasp(7)).is_ok() {
            return Ok(());
        }
    }
}

fn gripper() -> Gripper {
    Gripper { methods: vec![Method::new("grasp_until_held", |_| true, grasp_until_held)] }
}

/// Every grasp takes a second and fails; or, `never`, never answers.
struct Broken {
    never: bool,
}

impl World<Gripper> for Broken {
    fn start(&mut self, _: CommandId, _: &Cmd, _: Seconds) -> Option<Seconds> {
        (!self.never).then_some(Seconds(1.0))
    }

    fn finish(&mut self, _: CommandId, _: &Cmd, _: Seconds, _: Seconds) -> Report<Gripper> {
        Report { ok: false, observations: vec![] }
    }
}

/// What a platform makes of a command's end.
type Rewrite = fn(Status<Gripper>) -> Result<Option<Status<Gripper>>, PlatformError>;

/// The simulated platform with every status passed through `Rewrite` (how
/// a bridge reports a result it cannot read, or a reason).
struct Rewriting(SimPlatform<Gripper, Broken>, Rewrite);

impl Platform<Gripper> for Rewriting {
    fn now(&self) -> Seconds {
        self.0.now()
    }

    fn dispatch(&mut self, id: CommandId, command: &Cmd) -> Result<(), PlatformError> {
        self.0.dispatch(id, command)
    }

    fn wait(&mut self, until: Seconds) -> Result<Option<Status<Gripper>>, PlatformError> {
        match self.0.wait(until)? {
            Some(status) => (self.1)(status),
            None => Ok(None),
        }
    }
}

/// Every result refused late, as a ROS 2 bridge does with unparsable
/// observations.
fn unreadable(status: Status<Gripper>) -> Result<Option<Status<Gripper>>, PlatformError> {
    match status {
        Status::Done { id, .. } => Err(PlatformError::Refused {
            id: id.0,
            why: "its result does not fit the domain: unknown variant `Held`".into(),
        }),
        other => Ok(Some(other)),
    }
}

/// Every failure with the robot's reason: the goal was aborted.
fn aborted(status: Status<Gripper>) -> Result<Option<Status<Gripper>>, PlatformError> {
    Ok(Some(match status {
        Status::Done { id, observations, .. } => {
            Status::Failed { id, why: "the goal was aborted".into(), observations }
        }
        other => other,
    }))
}

/// Run for at most `limit` platform seconds; the report and whether the
/// root had ended by then.
fn run_for<P: Platform<Gripper>>(
    platform: P,
    retry: RetryPolicy,
    limit: f64,
) -> (RunReport<Gripper>, bool) {
    let domain = gripper();
    let settings = ActorSettings { retry, ..ActorSettings::new(Mode::First) };
    let mut actor =
        Actor::new(&domain, Utility::success_ratio(), settings, platform, ()).expect("valid");
    let root = actor.submit(Task::Fetch);
    for _ in 0..100_000 {
        if actor.root_ended(root) || actor.platform().now().0 >= limit {
            break;
        }
        if !actor.step_until(Seconds(limit)).expect("the platform does not fail") {
            break;
        }
    }
    let ended = actor.root_ended(root);
    (actor.into_report(), ended)
}

fn gave_up(report: &RunReport<Gripper>) -> Vec<(Budget, u32, String)> {
    report
        .problems
        .iter()
        .filter_map(|p| match p {
            Problem::GaveUp { budget, failures, command, .. } => {
                Some((*budget, *failures, command.clone()))
            }
            _ => None,
        })
        .collect()
}

/// The pause before each try: its dispatch less the end of the try before.
fn pauses(report: &RunReport<Gripper>) -> Vec<f64> {
    let c = &report.commands;
    c.windows(2).map(|w| w[1].dispatched.0 - w[0].ended.map_or(f64::NAN, |e| e.0)).collect()
}

#[test]
fn a_grasp_that_always_fails_is_retried_with_growing_pauses_then_given_up() {
    let (report, ended) =
        run_for(SimPlatform::new(Broken { never: false }), RetryPolicy::default(), 600.0);
    assert!(ended, "the root never ended: {} grasps in 600 s", report.commands.len());
    assert_eq!(report.commands.len(), 13, "the default budget: a first failure, then 12 again");
    assert_eq!(
        pauses(&report),
        [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 2.0, 4.0, 8.0, 16.0, 30.0],
        "seven at once, then 1, 2, 4 ... s up to 30 s"
    );
    let end = report.roots[0].ended.expect("it ended").0;
    assert_eq!(end, 13.0 + 61.0, "13 grasps of 1 s and 61 s of pauses, on the platform's clock");
    assert_eq!(gave_up(&report), [(Budget::Kind, 12, "Grasp(7)".to_string())]);
    let outcome = report.roots[0].outcome.as_ref().expect("ended");
    let why = format!("{outcome:?}");
    assert!(why.contains("gave up on Grasp(7): Grasp failed 12 times in a row"), "{why}");
}

#[test]
fn the_root_budget_ends_a_root_whose_kinds_each_stay_under_theirs() {
    let retry = RetryPolicy { per_kind: 100, per_root: 5, free: 100, ..RetryPolicy::default() };
    let (report, ended) = run_for(SimPlatform::new(Broken { never: false }), retry, 600.0);
    assert!(ended, "the root never ended: {} grasps", report.commands.len());
    assert_eq!(report.commands.len(), 6, "a first failure, then 5 again");
    assert_eq!(pauses(&report), [0.0; 5], "no pauses: every try is free");
    assert_eq!(gave_up(&report), [(Budget::Root, 5, "Grasp(7)".to_string())]);
}

#[test]
fn results_the_domain_cannot_read_are_given_up_on_like_failures() {
    let platform = Rewriting(SimPlatform::new(Broken { never: false }), unreadable);
    let (report, ended) = run_for(platform, RetryPolicy::default(), 600.0);
    assert!(ended, "the root never ended: {} grasps", report.commands.len());
    assert_eq!(report.commands.len(), 13);
    let refused = report.problems.iter().filter(|p| matches!(p, Problem::Refused { .. })).count();
    assert_eq!(refused, 13, "each unreadable result is reported: {:?}", report.problems);
    assert_eq!(gave_up(&report).len(), 1);
}

#[test]
fn a_command_that_never_answers_times_out_and_is_given_up_on() {
    let (report, ended) =
        run_for(SimPlatform::new(Broken { never: true }), RetryPolicy::default(), 600.0);
    assert!(ended, "the root never ended: {} grasps", report.commands.len());
    assert_eq!(report.commands.len(), 13);
    assert!(report.commands.iter().all(|c| c.timed_out));
    let timeouts: Vec<f64> = report
        .problems
        .iter()
        .filter_map(|p| match p {
            Problem::TimedOut { after, command, .. } if command == "Grasp(7)" => Some(after.0),
            _ => None,
        })
        .collect();
    assert_eq!(timeouts, [5.0; 13], "each timeout is reported with its command and wait");
    let end = report.roots[0].ended.expect("it ended").0;
    assert_eq!(end, 13.0 * 5.0 + 61.0);
}

#[test]
fn a_reason_the_robot_gives_is_booked_with_its_command() {
    let retry = RetryPolicy { per_kind: 2, ..RetryPolicy::default() };
    let (report, ended) =
        run_for(Rewriting(SimPlatform::new(Broken { never: false }), aborted), retry, 600.0);
    assert!(ended);
    let failed: Vec<_> = report
        .problems
        .iter()
        .filter_map(|p| match p {
            Problem::Failed { command, why, root: 0 } => Some((command.as_str(), why.as_str())),
            _ => None,
        })
        .collect();
    assert_eq!(failed, [("Grasp(7)", "the goal was aborted"); 3]);
    assert!(report.commands.iter().all(|c| c.ok == Some(false)));
}

#[test]
fn settings_written_before_the_budget_existed_get_its_defaults() {
    let mut v = serde_json::to_value(ActorSettings::new(Mode::First)).expect("serialisable");
    v.as_object_mut().expect("an object").remove("retry");
    let s: ActorSettings = serde_json::from_value(v).expect("still readable");
    assert_eq!(s.retry, RetryPolicy::default());
    let bad = ActorSettings {
        retry: RetryPolicy { pause: Seconds(f64::NAN), ..RetryPolicy::default() },
        ..ActorSettings::new(Mode::First)
    };
    let domain = gripper();
    let platform = SimPlatform::new(Broken { never: false });
    let err = Actor::new(&domain, Utility::success_ratio(), bad, platform, ()).err();
    assert!(err.is_some_and(|e| e.to_string().contains("retry pauses")));
}
