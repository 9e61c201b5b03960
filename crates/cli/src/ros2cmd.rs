//! The ROS 2 side of `rae`: the simulated robot as a node of its own
//! process (`robot-sim --ros2`), the actor as a node serving `RunTask`
//! goals (`serve --ros2`), and one trial run against a robot already
//! serving (`run --ros2`).

use anyhow::{Context, Result};
use mobipick::{Command, Mobipick, Scenario, State, Task};
use mobipick_ros2::{MobipickBindings, RobotConfig, RobotSimOptions};
use rae::{Actor, ActorError, ActorSettings, Platform, RunReport};
use rae_cli::exit::BadInput;
use rae_ros2::{Ros2Platform, RosNode, ServeOptions};
use simrobot::{RunOptions, Seen, TrialResult};
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

/// Options of every ROS 2 command.
#[derive(clap::Args, Clone)]
pub struct RosArgs {
    /// Talk ROS 2 (the only transport there is; say it to mean it).
    #[arg(long)]
    pub ros2: bool,
    /// The robot configuration (TOML; default: the shipped ros2/robot.toml,
    /// which matches `rae robot-sim`).
    #[arg(long, value_name = "FILE")]
    pub config: Option<std::path::PathBuf>,
    /// The ROS domain id (overrides the configuration and $ROS_DOMAIN_ID).
    #[arg(long)]
    pub domain_id: Option<u16>,
    /// Follow the robot's /clock instead of the wall clock.
    #[arg(long)]
    pub use_sim_time: bool,
}

impl RosArgs {
    fn config(&self) -> Result<RobotConfig> {
        if !self.ros2 {
            return Err(BadInput("this command talks to a robot: say --ros2".into()).into());
        }
        let mut cfg = match &self.config {
            Some(p) => RobotConfig::load(p).map_err(|e| BadInput(e.to_string()))?,
            None => RobotConfig::default_config(),
        };
        if self.domain_id.is_some() {
            cfg.domain_id = self.domain_id;
        }
        if self.use_sim_time {
            cfg.use_sim_time = true;
        }
        Ok(cfg)
    }
}

/// Set `stop` on SIGINT or SIGTERM.
fn stop_on_signal() -> Result<Arc<AtomicBool>> {
    let stop = Arc::new(AtomicBool::new(false));
    let s = stop.clone();
    ctrlc::set_handler(move || s.store(true, Ordering::Release))
        .context("installing the signal handler")?;
    Ok(stop)
}

/// `rae robot-sim --ros2 SCENARIO`.
pub fn robot_sim(
    sc: &Scenario,
    ros: &RosArgs,
    speedup: f64,
    seed: Option<u64>,
    without: &[String],
) -> Result<()> {
    let cfg = ros.config()?;
    if !(speedup.is_finite() && (0.01..=10_000.0).contains(&speedup)) {
        return Err(BadInput(format!("--speedup {speedup} is out of range 0.01..=10000")).into());
    }
    let stop = stop_on_signal()?;
    let opts = RobotSimOptions {
        speedup,
        seed: seed.unwrap_or(sc.seed),
        domain_id: ros.domain_id,
        without: without.to_vec(),
    };
    let summary = mobipick_ros2::serve_robot(sc, &cfg, opts, &stop).map_err(|e| match e {
        mobipick_ros2::Error::Options(m) => anyhow::Error::new(BadInput(m)),
        e => anyhow::Error::new(e),
    })?;
    eprintln!(
        "robot-sim: stopped after {:.1} simulated s; {} goals accepted, {} rejected, {} cancelled; collected {:?}",
        summary.sim_time_s, summary.accepted, summary.rejected, summary.canceled, summary.collected_names
    );
    Ok(())
}

/// The actor's platform on the robot the configuration names.
fn platform(
    domain: &Mobipick,
    cfg: &RobotConfig,
    wait_robot: Option<f64>,
) -> Result<Ros2Platform<Mobipick, MobipickBindings>> {
    let domain_id = cfg.domain_id(None).map_err(|e| BadInput(e.to_string()))?;
    let ros = RosNode::new(&cfg.actor_namespace, "rae_actor", domain_id)?;
    let bindings = MobipickBindings::new(cfg, domain).map_err(|e| BadInput(e.to_string()))?;
    let settings = bindings.config().platform_settings();
    let platform = Ros2Platform::new(ros, bindings, settings)?;
    let wait = wait_robot.unwrap_or(cfg.wait_robot_s);
    if wait > 0.0 {
        platform.wait_for_robot(wait)?;
    }
    Ok(platform)
}

fn actor_settings(sc: &Scenario, opts: &RunOptions) -> Result<ActorSettings, ActorError> {
    let mode = simrobot::actor_mode(sc, opts)?;
    // On a robot time runs on while the planner thinks: plan beside the loop.
    Ok(ActorSettings {
        seed: opts.seed.unwrap_or(sc.seed),
        plan_beside: true,
        ..ActorSettings::new(mode)
    })
}

/// `rae serve --ros2 SCENARIO`: serve RunTask goals until stopped.
pub fn serve(
    sc: &Scenario,
    opts: &RunOptions,
    ros: &RosArgs,
    wait_robot: Option<f64>,
    max_goals: Option<usize>,
) -> Result<()> {
    let cfg = ros.config()?;
    let stop = stop_on_signal()?;
    let domain = sc.domain();
    let platform = platform(&domain, &cfg, wait_robot)?;
    let (ready, announced) = std::sync::mpsc::channel();
    let ns = cfg.actor_namespace.trim_end_matches('/').to_string();
    // The line launchers wait for, once the servers exist.
    std::thread::spawn(move || {
        if announced.recv().is_ok() {
            println!("serve: ready on {ns}/run_task");
            let _ = std::io::Write::flush(&mut std::io::stdout());
        }
    });
    let serve_opts =
        ServeOptions { namespace: cfg.actor_namespace.clone(), max_goals, ready: Some(ready) };
    let state = domain.initial_state();
    let summary = |s: &State| mobipick_ros2::summary::summary(&domain, s);
    let served = rae_ros2::serve_with(
        &domain,
        sc.utility(),
        actor_settings(sc, opts)?,
        platform,
        state,
        &serve_opts,
        &stop,
        mobipick_ros2::summary::DOMAIN,
        &summary,
    )?;
    let plural = |n: usize| if n == 1 { "" } else { "s" };
    eprintln!(
        "serve: stopped after {} goal{} ended ({} accepted), utility {:.3}",
        served.ended,
        plural(served.ended),
        served.goals,
        served.report.utility()
    );
    Ok(())
}

/// Shown the run after each step: the report, the belief, the robot's
/// clock and the utility so far.
pub type Observer<'a> = dyn FnMut(&RunReport<Mobipick>, &State, f64, f64) + 'a;

/// `rae run SCENARIO --ros2`: the trial's root task on a robot already serving.
pub fn run(
    sc: &Scenario,
    opts: &RunOptions,
    ros: &RosArgs,
    wait_robot: Option<f64>,
    mut logs: Option<crate::logs::Recorder<'_>>,
    stop: &crate::faults::Interrupt,
    observe: &mut Observer<'_>,
) -> Result<(TrialResult, RunReport<Mobipick>)> {
    let cfg = ros.config()?;
    let domain = sc.domain();
    let platform = platform(&domain, &cfg, wait_robot)?;
    let settings = actor_settings(sc, opts)?;
    let seed = settings.seed;
    let mut actor = Actor::new(&domain, sc.utility(), settings, platform, domain.initial_state())?;
    if let Some(rec) = &logs {
        actor = actor.with_rollout_sink(Box::new(rec.sink()));
    }
    let start = actor.platform().now();
    actor.submit(Task::CollectAllObjs(domain.robot));
    // On the robot's clock, as the report's times are. The log holds what
    // the actor knows: the robot's truth is in its own process.
    let mut look = |a: &Actor<'_, Mobipick, Ros2Platform<Mobipick, MobipickBindings>>| {
        let u = (0..a.report().roots.len()).map(|r| a.utility_so_far(r)).sum();
        let now = a.platform().now().0;
        observe(a.report(), a.state(), now, u);
        if let Some(rec) = logs.as_mut() {
            rec.observe(a.report(), &|root| a.record(root), now, None);
        }
    };
    look(&actor);
    // Observed after every step, the last too: it ends the root task. The
    // steps are short (a quarter second of the robot's clock at most), so
    // that a signal is seen while a command runs: it cancels every open
    // root (and the goal in flight), and the run ends with what it has.
    loop {
        let more = actor.step_until(actor.platform().now() + opmodel::Seconds(0.25))?;
        if stop.seen() {
            // An ended root is not cancelled again (false).
            for r in 0..actor.report().roots.len() {
                actor.cancel_root(r, crate::faults::CANCELLED);
            }
        }
        look(&actor);
        if !more {
            break;
        }
    }
    let acting_s = (actor.platform().now() - start).0;
    if let Some(rec) = logs {
        rec.finish(actor.report(), None)?;
    }
    let state = actor.state().clone();
    let row = summarise(sc, seed, actor.report(), &state, acting_s);
    Ok((row, actor.into_report()))
}

/// The row of a run on a robot the actor cannot see into: what it believes
/// it delivered (the simulator's truth is in its own process).
fn summarise(
    sc: &Scenario,
    seed: u64,
    report: &RunReport<Mobipick>,
    state: &State,
    acting_s: f64,
) -> TrialResult {
    let collected = state.delivered_tools().collect();
    let first_table =
        report.commands.iter().filter(|c| c.ok == Some(true)).find_map(|c| match c.command {
            Command::Grasp(_, _, mobipick::Surface::Table(tb)) => {
                Some(sc.layout.table(tb).name.clone())
            }
            _ => None,
        });
    // Arm commands that failed while an e-stop root was open.
    let estops: Vec<(f64, f64)> = report
        .roots
        .iter()
        .filter(|r| matches!(r.record.root, Task::EStopEngaged(_)))
        .map(|r| (r.started.0, r.ended.map_or(f64::INFINITY, |t| t.0)))
        .collect();
    let estop_failures = report
        .commands
        .iter()
        .filter(|c| c.command.uses_arm() && c.ok == Some(false))
        .filter(|c| estops.iter().any(|&(a, b)| c.dispatched.0 >= a && c.dispatched.0 <= b))
        .count();
    // No simulated world on a robot: its row reports the actor's record.
    let seen = Seen { collected, first_table, estop_failures, utility: None };
    simrobot::row(sc, seed, report, seen, acting_s)
}

/// A scenario file for a ROS command.
pub fn scenario(path: &Path) -> Result<Scenario> {
    Ok(Scenario::load(path)?)
}
