//! What a domain is: typed tasks, commands, state, parameters, and its
//! refinement methods in the paper's four parts (task, pre, body, params).

use crate::check::Invalid;
use crate::context::{Context, Outcome};
use crate::outcomes::Branch;
use crate::rng::Rng;
use crate::time::Cost;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};
use std::fmt::{self, Debug};

/// What every piece of domain data must be: cloneable, printable,
/// shareable between planner threads, and saveable to a file.
pub trait Data: Clone + Debug + Send + Sync + Serialize + DeserializeOwned + 'static {}
impl<T: Clone + Debug + Send + Sync + Serialize + DeserializeOwned + 'static> Data for T {}

/// A planning and acting domain: its types, its methods and its command models.
///
/// The same methods run under the actor (commands go to the robot) and the
/// planner (commands are sampled from [`Domain::model`]).
pub trait Domain: Send + Sync + Sized + 'static {
    /// The state variables (the planner works on copies of it).
    type State: Data;
    /// A task or an event, with its arguments.
    type Task: Data + PartialEq;
    /// A command (a robot's low-level routine), with its arguments.
    type Command: Data + PartialEq;
    /// Values of the method arguments a task does not bind (`()`-like
    /// `Default` when none); hashable so the planner can intern instances.
    type Params: Data + Eq + std::hash::Hash + Default;
    /// A state change a robot reports when a command ends.
    type Observation: Data;

    /// The refinement methods, in the order their instances are enumerated.
    fn methods(&self) -> &[Method<Self>];

    /// The planner's model of a command: check its preconditions on `state`,
    /// sample an outcome, apply its effects and say what it cost.
    fn model(&self, command: &Self::Command, state: &mut Self::State, rng: &mut Rng) -> Sampled;

    /// Every outcome [`Domain::model`] can sample for `command` in `state`,
    /// each with its probability and the state it leaves, if the model's
    /// draws are discrete and few: what the exact optimum of a small
    /// decision is computed from (`upom::exact`), by expectation instead of
    /// sampling. The list must be exactly the model's distribution (the
    /// same outcomes, costs, labels and states, probabilities in [0, 1]
    /// adding up to 1: [`crate::outcomes::checked`] checks the sum and
    /// [`crate::outcomes::check_against_model`] the agreement). The default,
    /// `None`, says the command cannot be enumerated (a continuous draw).
    fn outcomes(
        &self,
        _command: &Self::Command,
        _state: &Self::State,
    ) -> Option<Vec<Branch<Self::State>>> {
        None
    }

    /// Reward earned by a command that ended (`ok` or not) in state `after`
    /// (e.g. an object put on the target table); the same function serves
    /// the planner's rollouts and the actor's bookkeeping.
    fn reward(&self, _command: &Self::Command, _ok: bool, _after: &Self::State) -> f64 {
        0.0
    }

    /// Adopt a state change that the robot reported.
    fn observe(&self, state: &mut Self::State, observation: &Self::Observation);

    /// Value added to a rollout of the root task `root` cut off at the
    /// depth limit inside `task` (the innermost task then), in `state`.
    fn heuristic(&self, _root: &Self::Task, _task: &Self::Task, _state: &Self::State) -> f64 {
        0.0
    }

    /// The cost the domain books for `command` when it ends (`ok` or not),
    /// if it has a fixed one (the reference's cost table): the actor, and
    /// the planner's rollouts with it, book it instead of the measured (or
    /// sampled) time under [`crate::ActingCost::Model`].
    fn cost(&self, _command: &Self::Command, _ok: bool) -> Option<Cost> {
        None
    }

    /// Whether `command` is a wait on the belief rather than a robot
    /// routine: `Some(holds)` says whether its condition holds in `state`.
    /// The actor never sends such a command to the robot: it ends it,
    /// succeeded, as soon as its condition holds (when another root task's
    /// body writes it, or a robot report changes the belief), or failed at
    /// its timeout ([`Domain::timeout`]). In rollouts, where no other root
    /// task runs, it is sampled from [`Domain::model`] like any command: the
    /// model says when it ends and how.
    fn wait_condition(&self, _command: &Self::Command, _state: &Self::State) -> Option<bool> {
        None
    }

    /// Whether the open root task `root` is held now, in the belief
    /// `state`, until another root changes that belief (a restarted robot:
    /// its collection waits for the exploration that replaces what the
    /// belief forgot). The actor does not advance a held root while another
    /// open root can go on; a command it runs still ends. Rollouts run one
    /// root and never ask. The default holds none.
    fn holds_root(&self, _root: &Self::Task, _state: &Self::State) -> bool {
        false
    }

    /// How long the actor waits for a command before it counts as failed.
    fn timeout(&self, _command: &Self::Command) -> crate::Seconds {
        crate::Seconds(600.0)
    }

    /// A class of tasks that exactly the same methods refine (the enum
    /// variant, say), if the domain can name one cheaply: the interpreter
    /// then asks each method's `refines` once per class instead of at every
    /// task. Two tasks of one class must be refined by the same methods
    /// (debug builds check this now and then and report a class that breaks
    /// it). The default names none: every method is asked every time.
    fn task_class(&self, _task: &Self::Task) -> Option<u16> {
        None
    }

    /// The domain's features for learning (fixed-length encodings of a
    /// decision context and of its candidates, see [`crate::features`]);
    /// the default, `None`, says the domain has none.
    fn features(&self) -> Option<&dyn crate::features::Features<Self>> {
        None
    }

    /// The method with this id, if there is one.
    fn method(&self, id: MethodId) -> Option<&Method<Self>> {
        self.methods().get(id.0 as usize)
    }

    // Checks of data from outside. Whatever reads domain data from outside
    // the program (a decision file, a log, a robot bridge's middleware
    // messages) runs them before any of it reaches a body, a model or
    // `observe`, so that domain code may index by id without fear. Each names the wrong field
    // as a JSON path into the value's serde form (`objects[7].on`,
    // `CollectObj[1]`); the defaults accept everything. See [`crate::check`].

    /// Whether `state` can be a state of this domain: ids in range, numbers
    /// finite and within bounds, facts that agree with each other.
    fn check_state(&self, _state: &Self::State) -> Result<(), Invalid> {
        Ok(())
    }

    /// Whether `task` can be a task of this domain (its arguments in range).
    fn check_task(&self, _task: &Self::Task) -> Result<(), Invalid> {
        Ok(())
    }

    /// Whether `command` can be a command of this domain.
    fn check_command(&self, _command: &Self::Command) -> Result<(), Invalid> {
        Ok(())
    }

    /// Whether `params` can be the parameters of an instance of `method`
    /// for `task` (the method exists and refines the task: see
    /// [`crate::check_instance`], which calls this).
    fn check_params(
        &self,
        _task: &Self::Task,
        _method: MethodId,
        _params: &Self::Params,
    ) -> Result<(), Invalid> {
        Ok(())
    }

    /// Whether a robot can have reported `observation`.
    fn check_observation(&self, _observation: &Self::Observation) -> Result<(), Invalid> {
        Ok(())
    }
}

/// A discrete outcome label for a sampled command, so that the planner can
/// share statistics between rollouts whose sampled values are continuous.
///
/// Under `upom::OutcomeKeys::Label` the planner's tree keys a command's
/// children by it alone: every outcome sampled under one label shares a
/// node, whatever state it left, so two outcomes of different value under
/// one label are merged into one mean. Give the outcomes that matter labels
/// of their own, or plan with `upom::OutcomeKeys::State`, which keys by the
/// resulting state too (as the reference's UPOM does: it knows no labels).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct Label(pub u32);

impl Label {
    /// The label of a plain success.
    pub const OK: Label = Label(0);
    /// The label of a plain failure.
    pub const FAILED: Label = Label(1);
}

/// One sampled outcome of a command model.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Sampled {
    /// Whether the command succeeded.
    pub ok: bool,
    /// Its cost (the time it took).
    pub cost: Cost,
    /// The outcome class, for the planner's tree.
    pub label: Label,
}

impl Sampled {
    /// A success that cost `seconds`.
    pub fn success(seconds: f64) -> Sampled {
        Sampled { ok: true, cost: crate::Seconds(seconds), label: Label::OK }
    }

    /// A failure that cost `seconds`.
    pub fn failure(seconds: f64) -> Sampled {
        Sampled { ok: false, cost: crate::Seconds(seconds), label: Label::FAILED }
    }

    /// The same outcome with a domain-given label.
    pub fn labelled(self, label: Label) -> Sampled {
        Sampled { label, ..self }
    }
}

/// The index of a method in [`Domain::methods`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(transparent)]
pub struct MethodId(pub u16);

/// A method with its parameters instantiated: one way to do one task.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct MethodInstance<P> {
    /// Which method.
    pub method: MethodId,
    /// The values of the arguments the task does not bind.
    pub params: P,
}

/// The method instances of domain `D`.
pub type Instance<D> = MethodInstance<<D as Domain>::Params>;

type RefinesFn<D> = Box<dyn Fn(&<D as Domain>::Task) -> bool + Send + Sync>;
type ParamsFn<D> = Box<
    dyn Fn(&<D as Domain>::Task, &<D as Domain>::State, &mut Vec<<D as Domain>::Params>)
        + Send
        + Sync,
>;
type PreFn<D> = Box<
    dyn Fn(&<D as Domain>::Task, &<D as Domain>::Params, &<D as Domain>::State) -> bool
        + Send
        + Sync,
>;
type BodyFn<D> = Box<
    dyn Fn(&mut dyn Context<D>, &<D as Domain>::Task, &<D as Domain>::Params) -> Outcome
        + Send
        + Sync,
>;

/// A refinement method: the task it refines, a precondition, a body, and a
/// parameter expression, plus how often one instance may be retried.
pub struct Method<D: Domain> {
    name: String,
    refines: RefinesFn<D>,
    params: Option<ParamsFn<D>>,
    pre: Option<PreFn<D>>,
    body: BodyFn<D>,
    retries: u32,
}

impl<D: Domain> Method<D> {
    /// A method called `name` for the tasks `refines` accepts, doing `body`.
    /// Without [`Method::params`] it has one instance with default parameters;
    /// without [`Method::pre`] it is always applicable.
    pub fn new(
        name: impl Into<String>,
        refines: impl Fn(&D::Task) -> bool + Send + Sync + 'static,
        body: impl Fn(&mut dyn Context<D>, &D::Task, &D::Params) -> Outcome + Send + Sync + 'static,
    ) -> Method<D> {
        Method {
            name: name.into(),
            refines: Box::new(refines),
            params: None,
            pre: None,
            body: Box::new(body),
            retries: 0,
        }
    }

    /// The parameter expression: push every value of the unbound arguments,
    /// in a stable order, each once (a value listed twice counts as one
    /// instance that may be tried once more than its retry count).
    pub fn params(
        mut self,
        params: impl Fn(&D::Task, &D::State, &mut Vec<D::Params>) + Send + Sync + 'static,
    ) -> Method<D> {
        self.params = Some(Box::new(params));
        self
    }

    /// The precondition of an instance in a state.
    pub fn pre(
        mut self,
        pre: impl Fn(&D::Task, &D::Params, &D::State) -> bool + Send + Sync + 'static,
    ) -> Method<D> {
        self.pre = Some(Box::new(pre));
        self
    }

    /// How many times a failed instance is tried again before it is discarded.
    pub fn retries(mut self, retries: u32) -> Method<D> {
        self.retries = retries;
        self
    }

    /// The method's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The retry count.
    pub fn retry_count(&self) -> u32 {
        self.retries
    }

    /// Whether this method has one instance, with default parameters, in
    /// every state (no parameter expression, no precondition).
    pub(crate) fn has_one_instance(&self) -> bool {
        self.params.is_none() && self.pre.is_none()
    }

    /// Whether this method refines `task`.
    pub fn refines(&self, task: &D::Task) -> bool {
        (self.refines)(task)
    }

    /// Push this method's applicable parameter values for `task` in `state`
    /// onto `out` (using `scratch` for the unfiltered values).
    pub fn applicable(
        &self,
        task: &D::Task,
        state: &D::State,
        scratch: &mut Vec<D::Params>,
        out: &mut Vec<D::Params>,
    ) {
        let Some(pre) = &self.pre else {
            // No precondition: the values go straight out.
            match &self.params {
                Some(params) => params(task, state, out),
                None => out.push(D::Params::default()),
            }
            return;
        };
        scratch.clear();
        match &self.params {
            Some(params) => params(task, state, scratch),
            None => scratch.push(D::Params::default()),
        }
        for p in scratch.drain(..) {
            if pre(task, &p, state) {
                out.push(p);
            }
        }
    }

    /// Append this method's applicable instances (as method `id`) to
    /// `cands`, with `scratch` and `out` as buffers.
    pub(crate) fn push_instances(
        &self,
        id: MethodId,
        (task, state): (&D::Task, &D::State),
        (scratch, out): (&mut Vec<D::Params>, &mut Vec<D::Params>),
        cands: &mut Vec<Instance<D>>,
    ) {
        out.clear();
        self.applicable(task, state, scratch, out);
        // From a slice, not a drain: a counted copy loop.
        cands.extend(out.iter().map(|p| MethodInstance { method: id, params: p.clone() }));
    }

    /// Run the body.
    pub fn run(&self, cx: &mut dyn Context<D>, task: &D::Task, params: &D::Params) -> Outcome {
        (self.body)(cx, task, params)
    }
}

impl<D: Domain> Debug for Method<D> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Method")
            .field("name", &self.name)
            .field("retries", &self.retries)
            .finish_non_exhaustive()
    }
}

/// All applicable instances of `task` in `state`, in the stable order
/// (method order, then parameter order). Panics in domain code are not
/// caught here; the interpreter does that.
pub fn instances<D: Domain>(domain: &D, task: &D::Task, state: &D::State) -> Vec<Instance<D>> {
    let mut out = Vec::new();
    let (mut scratch, mut params) = (Vec::new(), Vec::new());
    for (i, m) in domain.methods().iter().enumerate() {
        if m.refines(task) {
            m.push_instances(
                MethodId(i as u16),
                (task, state),
                (&mut scratch, &mut params),
                &mut out,
            );
        }
    }
    out
}

/// A readable name for an instance: `method(params)`.
pub fn describe<D: Domain>(domain: &D, instance: &Instance<D>) -> String {
    match domain.method(instance.method) {
        Some(m) => format!("{}{}", m.name(), params_suffix(&instance.params)),
        None => format!("<unknown method #{}>", instance.method.0),
    }
}

fn params_suffix<P: Debug + PartialEq + Default>(p: &P) -> String {
    if *p == P::default() {
        String::new()
    } else {
        format!("({p:?})")
    }
}
