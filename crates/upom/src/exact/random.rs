//! Small random domains generated from a seed, whose first decision the
//! exact search solves: the instances the planner's regret is measured on
//! (`examples/regret.rs`, the root package's `tests/exact_optimum.rs`). Of
//! the first 200 seeds, the two-level domains ([`RandomTree::shallow`])
//! take 110 configurations at the median and 445 at most, the three-level
//! ones ([`RandomTree::generate`]) 696 and 43,116.
//!
//! A root task over two or three levels of tasks. Each task has two or three
//! alternatives (the instances of one method, `alt`), some only when a
//! flag of the state is set or clear; an alternative is a sequence of
//! commands and sub-tasks, each run with `?` (a failure goes up). Each
//! command has two outcome tables, one for when its condition flag is
//! clear and one for when it is set; an outcome has a probability (in
//! tenths, so that the model's draw is exactly the enumerated
//! distribution), succeeds or fails, costs 1 to 4 seconds, earns a reward
//! of 0 to 0.5, and may set a flag. Every outcome has a label of its own,
//! so that the planner's tree tells every outcome apart. Utility:
//! [`RandomTree::utility`], the paper's Eq. 1, so both the rewards and the
//! time they are earned at count.

use opmodel::outcomes::Branch;
use opmodel::{Context, Decay, Domain, Label, Method, Outcome, Rng, Sampled, Seconds, Utility};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// A task: its index in the tree (0 is the root).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Task(pub u16);

/// A command: its index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Command(pub u16);

/// Which alternative of a task (the parameter of method `alt`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Alt(pub u8);

/// The state: four flags, and which outcome the last command had.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct State {
    /// Flags set by outcomes, read by conditions and preconditions.
    pub flags: u8,
    /// The last command's outcome: table (0 clear, 1 set) times 4 plus its index.
    pub last: u8,
}

/// One step of an alternative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Step {
    Command(u16),
    Task(u16),
}

/// One outcome of a command.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Effect {
    /// Probability in tenths.
    weight: u8,
    ok: bool,
    cost: f64,
    reward: f64,
    /// Flags it sets.
    sets: u8,
}

/// A command's outcome tables.
#[derive(Clone, Debug, PartialEq)]
struct Spec {
    /// The flag that selects the second table, if any.
    condition: Option<u8>,
    tables: [Vec<Effect>; 2],
}

/// An alternative: its steps, and the flag that must be set (`true`) or
/// clear for it to apply.
#[derive(Clone, Debug, PartialEq)]
struct Alternative {
    steps: Vec<Step>,
    needs: Option<(u8, bool)>,
}

/// Commands in the pool.
const COMMANDS: u16 = 10;
/// Flags in the state.
const FLAGS: u8 = 4;

/// A random domain (see the module documentation).
pub struct RandomTree {
    /// Per task, its alternatives.
    tasks: Arc<Vec<Vec<Alternative>>>,
    commands: Vec<Spec>,
    methods: Vec<Method<RandomTree>>,
}

impl RandomTree {
    /// The domain generated from `seed`: three levels of tasks (the root,
    /// three tasks below it, four below those).
    pub fn generate(seed: u64) -> RandomTree {
        RandomTree::with_levels(seed, &[3, 4])
    }

    /// The domain generated from `seed` with two levels of tasks (the
    /// root and four tasks below it, which run commands only).
    pub fn shallow(seed: u64) -> RandomTree {
        RandomTree::with_levels(seed, &[4])
    }

    /// The domain generated from `seed` with `levels[i]` tasks on level
    /// `i + 1` below the root.
    fn with_levels(seed: u64, levels: &[u16]) -> RandomTree {
        let mut rng = Rng::seed(seed);
        let commands = (0..COMMANDS).map(|_| spec(&mut rng)).collect();
        // Task 0 is the root, then each level's tasks in turn.
        let mut bounds = vec![0u16, 1];
        for &n in levels {
            bounds.push(bounds[bounds.len() - 1] + n);
        }
        let total = bounds[bounds.len() - 1];
        let mut tasks = Vec::with_capacity(total as usize);
        for level in 0..bounds.len() - 1 {
            let below = bounds.get(level + 2).map(|&end| bounds[level + 1]..end);
            for t in bounds[level]..bounds[level + 1] {
                let alternatives = if t == 0 {
                    3
                } else if below.is_some() {
                    2 + rng.below(2)
                } else {
                    2
                };
                let alts = (0..alternatives).map(|a| alternative(&mut rng, t, a, &below)).collect();
                tasks.push(alts);
            }
        }
        let tasks = Arc::new(tasks);
        let (for_params, for_pre) = (tasks.clone(), tasks.clone());
        let methods = vec![Method::new("alt", |_| true, alt)
            .params(move |t: &Task, _, out| {
                let n = for_params.get(t.0 as usize).map_or(0, Vec::len);
                out.extend((0..n as u8).map(Alt));
            })
            .pre(move |t: &Task, a: &Alt, s: &State| {
                let needs = for_pre.get(t.0 as usize).and_then(|alts| alts.get(a.0 as usize));
                match needs.and_then(|alt| alt.needs) {
                    Some((flag, set)) => (s.flags & (1 << flag) != 0) == set,
                    None => true,
                }
            })];
        RandomTree { tasks, commands, methods }
    }

    /// The root task.
    pub fn root() -> Task {
        Task(0)
    }

    /// The state the root task starts in.
    pub fn start() -> State {
        State::default()
    }

    /// The first decision: the root task's alternative.
    pub fn decision(&self) -> crate::Decision<RandomTree> {
        crate::Decision::fresh(RandomTree::root(), RandomTree::start())
    }

    /// The utility these domains are scored by: Eq. 1 with half the reward
    /// constant and half decaying by 10 % a second, no time limit.
    pub fn utility() -> Utility {
        let decay = Decay { c1: 0.5, c2: 0.5, k: 0.1, eta: Seconds::NEVER };
        Utility::decayed(decay).expect("constant shares adding up to 1, k >= 0")
    }

    /// The outcome table `command` uses in `state`, and its index.
    fn table(&self, command: &Command, state: &State) -> Option<(usize, &[Effect])> {
        let spec = self.commands.get(command.0 as usize)?;
        let t = match spec.condition {
            Some(flag) if state.flags & (1 << flag) != 0 => 1,
            _ => 0,
        };
        Some((t, &spec.tables[t]))
    }
}

/// A random alternative `a` of task `t`, whose sub-tasks are in `below`
/// (`None`: a task of the lowest level, which runs commands only).
fn alternative(
    rng: &mut Rng,
    t: u16,
    a: usize,
    below: &Option<std::ops::Range<u16>>,
) -> Alternative {
    let command = |rng: &mut Rng| Step::Command(rng.below(COMMANDS as usize) as u16);
    let steps = match below {
        // The root: a sub-task, then a command or a sub-task.
        Some(r) if t == 0 => {
            let then = if rng.chance(0.5) { command(rng) } else { Step::Task(pick(rng, r)) };
            vec![Step::Task(pick(rng, r)), then]
        }
        Some(r) => (0..1 + rng.below(2))
            .map(|_| if rng.chance(0.6) { Step::Task(pick(rng, r)) } else { command(rng) })
            .collect(),
        None => (0..1 + rng.below(2)).map(|_| command(rng)).collect(),
    };
    // The first alternative always applies: no task is stuck.
    let needs = (t != 0 && a > 0 && rng.chance(0.4))
        .then(|| (rng.below(FLAGS as usize) as u8, rng.chance(0.5)));
    Alternative { steps, needs }
}

/// A task index in `range`, uniformly.
fn pick(rng: &mut Rng, range: &std::ops::Range<u16>) -> u16 {
    range.start + rng.below((range.end - range.start) as usize) as u16
}

/// A random command.
fn spec(rng: &mut Rng) -> Spec {
    let condition = rng.chance(0.5).then(|| rng.below(FLAGS as usize) as u8);
    Spec { condition, tables: [table(rng), table(rng)] }
}

/// A random outcome table: two or three outcomes, weights in tenths
/// adding up to ten, the first a success.
fn table(rng: &mut Rng) -> Vec<Effect> {
    let n = 2 + rng.below(2);
    let mut weights = vec![1u8; n];
    for _ in n..10 {
        weights[rng.below(n)] += 1;
    }
    weights
        .into_iter()
        .enumerate()
        .map(|(i, weight)| {
            let ok = i == 0 || rng.chance(0.6);
            Effect {
                weight,
                ok,
                cost: (1 + rng.below(4)) as f64,
                reward: if ok { rng.below(6) as f64 / 10.0 } else { 0.0 },
                sets: if rng.chance(0.3) { 1 << rng.below(FLAGS as usize) } else { 0 },
            }
        })
        .collect()
}

/// Method `alt`: the steps of the chosen alternative, in order.
fn alt(cx: &mut dyn Context<RandomTree>, task: &Task, a: &Alt) -> Outcome {
    let steps = match cx.domain().tasks.get(task.0 as usize).and_then(|t| t.get(a.0 as usize)) {
        Some(alt) => alt.steps.clone(),
        None => return Err(opmodel::Fail::because("no such alternative")),
    };
    for step in steps {
        match step {
            Step::Command(c) => cx.command(Command(c))?,
            Step::Task(t) => cx.task(Task(t))?,
        }
    }
    Ok(())
}

/// The outcome `effect` (index `k` of table `t`) applied to `state`.
fn apply(effect: &Effect, t: usize, k: usize, state: &mut State) -> Sampled {
    state.flags |= effect.sets;
    state.last = (t * 4 + k) as u8;
    let label = Label(2 + state.last as u32);
    let sampled =
        if effect.ok { Sampled::success(effect.cost) } else { Sampled::failure(effect.cost) };
    sampled.labelled(label)
}

impl Domain for RandomTree {
    type State = State;
    type Task = Task;
    type Command = Command;
    type Params = Alt;
    type Observation = ();

    fn methods(&self) -> &[Method<Self>] {
        &self.methods
    }

    fn model(&self, command: &Command, state: &mut State, rng: &mut Rng) -> Sampled {
        let Some((t, effects)) = self.table(command, state) else {
            return Sampled::failure(0.0);
        };
        let mut draw = rng.below(10) as u8;
        for (k, e) in effects.iter().enumerate() {
            if draw < e.weight {
                return apply(e, t, k, state);
            }
            draw -= e.weight;
        }
        // Weights add up to ten: the loop returned.
        Sampled::failure(0.0)
    }

    fn outcomes(&self, command: &Command, state: &State) -> Option<Vec<Branch<State>>> {
        let Some((t, effects)) = self.table(command, state) else {
            return Some(vec![Branch::new(1.0, Sampled::failure(0.0), *state)]);
        };
        let branches = effects
            .iter()
            .enumerate()
            .map(|(k, e)| {
                let mut after = *state;
                let outcome = apply(e, t, k, &mut after);
                Branch::new(e.weight as f64 / 10.0, outcome, after)
            })
            .collect();
        Some(branches)
    }

    fn reward(&self, command: &Command, _ok: bool, after: &State) -> f64 {
        let (t, k) = ((after.last / 4) as usize, (after.last % 4) as usize);
        self.commands
            .get(command.0 as usize)
            .and_then(|s| s.tables[t].get(k))
            .map_or(0.0, |e| e.reward)
    }

    fn observe(&self, _state: &mut State, _seen: &()) {}

    fn task_class(&self, _task: &Task) -> Option<u16> {
        // One method refines every task.
        Some(0)
    }
}
