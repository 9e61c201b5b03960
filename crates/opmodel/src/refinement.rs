//! The refinement tree of a root task, rebuilt from its record: which
//! method instances refined which tasks, down to commands, with failures and
//! retries marked.

use crate::domain::{describe, Domain, Instance};
use crate::record::{Entry, Record};
use crate::time::Seconds;
use std::fmt::Write;

/// A task and its attempts.
pub struct TaskNode<D: Domain> {
    /// The task.
    pub task: D::Task,
    /// Its attempts, in order (retries included).
    pub attempts: Vec<AttemptNode<D>>,
    /// `Some(true)` done, `Some(false)` failed, `None` still running.
    pub ok: Option<bool>,
}

/// One attempt of a task with one method instance.
pub struct AttemptNode<D: Domain> {
    /// The instance.
    pub instance: Instance<D>,
    /// Its sub-tasks and commands, in order.
    pub steps: Vec<Step<D>>,
    /// `Some(true)` done, `Some(false)` failed, `None` still running.
    pub ok: Option<bool>,
}

/// A step of an attempt.
pub enum Step<D: Domain> {
    /// A sub-task.
    Task(TaskNode<D>),
    /// A command, with whether it succeeded and when the body resumed.
    Command {
        /// The command.
        command: D::Command,
        /// Whether it succeeded.
        ok: bool,
        /// Time since the root started, when it ended.
        at: Seconds,
    },
}

impl<D: Domain> TaskNode<D> {
    fn new(task: D::Task) -> Self {
        TaskNode { task, attempts: Vec::new(), ok: None }
    }

    /// Whether the task waits for a (new) attempt: none yet, or the last failed.
    fn between_attempts(&self) -> bool {
        self.attempts.last().is_none_or(|a| a.ok == Some(false))
    }

    /// Number of nodes (tasks, attempts, commands) in this subtree.
    pub fn size(&self) -> usize {
        1 + self
            .attempts
            .iter()
            .map(|a| {
                1 + a
                    .steps
                    .iter()
                    .map(|s| match s {
                        Step::Task(t) => t.size(),
                        Step::Command { .. } => 1,
                    })
                    .sum::<usize>()
            })
            .sum::<usize>()
    }
}

/// Rebuild the refinement tree of `record`.
pub fn refinement_tree<D: Domain>(record: &Record<D>) -> TaskNode<D> {
    // The open tasks, outermost first; closed ones are attached to their parent.
    let mut open: Vec<TaskNode<D>> = Vec::new();
    fn close<D: Domain>(open: &mut Vec<TaskNode<D>>, ok: bool) -> Option<TaskNode<D>> {
        let mut done = open.pop()?;
        done.ok = Some(ok);
        match open.last_mut().and_then(|p| p.attempts.last_mut()) {
            Some(parent) => {
                parent.steps.push(Step::Task(done));
                None
            }
            None => Some(done),
        }
    }
    let mut finished_root = None;
    for e in &record.entries {
        if !matches!(e, Entry::Choose(_)) {
            // A task between attempts that the record moves on from failed.
            while open.len() > 1 && open.last().is_some_and(|t| t.between_attempts()) {
                close(&mut open, false);
            }
        }
        match e {
            Entry::Task(t) => open.push(TaskNode::new(t.clone())),
            Entry::Choose(i) => {
                if let Some(t) = open.last_mut() {
                    t.attempts.push(AttemptNode {
                        instance: i.clone(),
                        steps: Vec::new(),
                        ok: None,
                    });
                }
            }
            Entry::AttemptEnd { ok } => {
                if let Some(a) = open.last_mut().and_then(|t| t.attempts.last_mut()) {
                    a.ok = Some(*ok);
                }
                if *ok {
                    if let Some(root) = close(&mut open, true) {
                        finished_root = Some(root);
                    }
                }
            }
            Entry::Command(c) => {
                if let Some(a) = open.last_mut().and_then(|t| t.attempts.last_mut()) {
                    a.steps.push(Step::Command {
                        command: c.command.clone(),
                        ok: c.ok,
                        at: c.time_after,
                    });
                }
            }
        }
    }
    if let Some(root) = finished_root {
        return root;
    }
    // Attach what is still open to its parents, innermost first.
    while open.len() > 1 {
        let mut t = open.pop().expect("len > 1");
        t.ok = None;
        if let Some(a) = open.last_mut().and_then(|p| p.attempts.last_mut()) {
            a.steps.push(Step::Task(t));
        }
    }
    open.pop().unwrap_or_else(|| TaskNode::new(record.root.clone()))
}

/// The tasks still open at the end of `record`, outermost first: the
/// refinement stack of a running root task.
pub fn open_tasks<D: Domain>(record: &Record<D>) -> Vec<D::Task> {
    let mut stack = Vec::new();
    let mut node = &refinement_tree(record);
    loop {
        if node.ok.is_some() {
            break;
        }
        stack.push(node.task.clone());
        let next = node.attempts.last().and_then(|a| {
            a.steps.iter().rev().find_map(|s| match s {
                Step::Task(t) if t.ok.is_none() => Some(t),
                _ => None,
            })
        });
        match next {
            Some(t) => node = t,
            None => break,
        }
    }
    stack
}

/// A refinement tree with its tasks, instances and commands as text: the
/// same tree for every domain, for what draws or prints trees without
/// knowing the domain's types (figures of any benchmark domain).
#[derive(Clone, Debug, PartialEq)]
pub struct LabelTree {
    /// The task (`Debug`).
    pub task: String,
    /// Its attempts, in order.
    pub attempts: Vec<LabelAttempt>,
    /// `Some(true)` done, `Some(false)` failed, `None` still running.
    pub ok: Option<bool>,
}

/// One attempt of a [`LabelTree`]'s task.
#[derive(Clone, Debug, PartialEq)]
pub struct LabelAttempt {
    /// The instance ([`describe`]).
    pub instance: String,
    /// Its sub-tasks and commands, in order.
    pub steps: Vec<LabelStep>,
    /// `Some(true)` done, `Some(false)` failed, `None` still running.
    pub ok: Option<bool>,
}

/// A step of a [`LabelAttempt`].
#[derive(Clone, Debug, PartialEq)]
pub enum LabelStep {
    /// A sub-task.
    Task(LabelTree),
    /// A command (`Debug`), whether it succeeded and when it ended.
    Command {
        /// The command.
        command: String,
        /// Whether it succeeded.
        ok: bool,
        /// Time since the root started, when it ended.
        at: Seconds,
    },
}

/// `tree` with its domain's values written as text.
pub fn labelled<D: Domain>(domain: &D, tree: &TaskNode<D>) -> LabelTree {
    LabelTree {
        task: format!("{:?}", tree.task),
        ok: tree.ok,
        attempts: tree
            .attempts
            .iter()
            .map(|a| LabelAttempt {
                instance: describe(domain, &a.instance),
                ok: a.ok,
                steps: a
                    .steps
                    .iter()
                    .map(|s| match s {
                        Step::Task(t) => LabelStep::Task(labelled(domain, t)),
                        Step::Command { command, ok, at } => {
                            LabelStep::Command { command: format!("{command:?}"), ok: *ok, at: *at }
                        }
                    })
                    .collect(),
            })
            .collect(),
    }
}

/// The tree as indented text, one line per task, attempt and command.
pub fn render_text<D: Domain>(domain: &D, tree: &TaskNode<D>) -> String {
    let mut out = String::new();
    render_task(&labelled(domain, tree), 0, &mut out);
    out
}

fn mark(ok: Option<bool>) -> &'static str {
    match ok {
        Some(true) => "ok",
        Some(false) => "FAILED",
        None => "running",
    }
}

fn render_task(t: &LabelTree, depth: usize, out: &mut String) {
    let pad = "  ".repeat(depth);
    let _ = writeln!(out, "{pad}{} [{}]", t.task, mark(t.ok));
    for (n, a) in t.attempts.iter().enumerate() {
        let retry = if n > 0 { format!(" (attempt {})", n + 1) } else { String::new() };
        let _ = writeln!(out, "{pad}  > {}{retry} [{}]", a.instance, mark(a.ok));
        for s in &a.steps {
            match s {
                LabelStep::Task(sub) => render_task(sub, depth + 2, out),
                LabelStep::Command { command, ok, at } => {
                    let _ = writeln!(out, "{pad}      {command} [{}] at {at}", mark(Some(*ok)));
                }
            }
        }
    }
}
