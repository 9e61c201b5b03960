//! The live view of `rae run`: what the robot does as it happens.

use mobipick::Mobipick;
use opmodel::Domain;
use rae::Platform;
use simrobot::SimActor;

/// Prints what is new since the last call: world happenings, decisions
/// with their candidates' Q, commands with outcomes, the refinement stack
/// when it changes, and the utility so far.
#[derive(Default)]
pub struct LiveView {
    happenings: usize,
    decisions: usize,
    dispatched: usize,
    ended: Vec<bool>,
    stack: Vec<String>,
    utility: f64,
}

fn short(task: &mobipick::Task) -> String {
    let s = format!("{task:?}");
    s.replace("Robot(1), ", "").replace("(Robot(1))", "")
}

impl LiveView {
    /// Print what changed; an error when standard output is closed.
    pub fn update(&mut self, actor: &SimActor<'_>, domain: &Mobipick) -> anyhow::Result<()> {
        let report = actor.report();
        let world = &actor.platform().world;
        for d in &report.decisions[self.decisions..] {
            let c = &d.candidates[d.chosen];
            rae_cli::outln!(
                "{:>9}  decide   {} -> {} (Q {:.2}, {:?}, {} rollouts, {:.1} ms)",
                d.at,
                short(&d.task),
                c.instance,
                c.q,
                d.by,
                d.rollouts,
                d.planning_s * 1e3
            )?;
            if d.candidates.len() <= 6 {
                for (k, c) in d.candidates.iter().enumerate() {
                    let mark = if k == d.chosen { "*" } else { " " };
                    rae_cli::outln!(
                        "{:>9}     {mark} Q {:>7.2}  visits {:>5}  {}",
                        "",
                        c.q,
                        c.visits,
                        c.instance
                    )?;
                }
            }
        }
        self.decisions = report.decisions.len();
        for c in &report.commands[self.dispatched..] {
            rae_cli::outln!("{:>9}  command  {:?}", c.dispatched, c.command)?;
        }
        self.dispatched = report.commands.len();
        for h in &world.log[self.happenings..] {
            rae_cli::outln!("{:>9}  world    {}", h.at, h.what)?;
        }
        self.happenings = world.log.len();
        self.ended.resize(report.commands.len(), false);
        for (i, c) in report.commands.iter().enumerate() {
            if let (false, Some(at), Some(ok)) = (self.ended[i], c.ended, c.ok) {
                self.ended[i] = true;
                let how = if c.refused.is_some() {
                    "REFUSED"
                } else if c.timed_out {
                    "TIMED OUT"
                } else if ok {
                    "ok"
                } else {
                    "FAILED"
                };
                rae_cli::outln!("{at:>9}  ended    {:?}: {how}", c.command)?;
            }
        }
        let stack: Vec<String> = actor.stack(0).iter().map(short).collect();
        if !stack.is_empty() && stack != self.stack {
            rae_cli::outln!("{:>9}  stack    {}", "", stack.join(" > "))?;
            self.stack = stack;
        }
        let u = actor.utility_so_far(0);
        if (u - self.utility).abs() > 1e-9 {
            let delivered =
                actor.state().object_ids().filter(|&o| actor.state().obj(o).delivered).count();
            rae_cli::outln!(
                "{:>9}  utility  {u:.2} so far ({delivered} object(s) on the target table)",
                actor.platform().now()
            )?;
            self.utility = u;
        }
        let _ = domain.methods();
        Ok(())
    }
}
