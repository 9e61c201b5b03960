//! The two-level warehouse of the convergence and UCB-rule tests: four
//! routes, each a travel, a nested choice of grasp, and a place; the
//! tests pay it their own way.
#![allow(dead_code)]

use opmodel::{Context, Domain, Method, Outcome, Rng, Sampled};
use serde::{Deserialize, Serialize};

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Task {
    /// The job: one route.
    Job,
    /// The nested choice of a grasp on a route.
    Pick(u32),
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Cmd {
    /// Travel a route.
    Travel(u32),
    /// Grasp with one of a route's grasps.
    Grasp(u32, u32),
    /// Place at a route's end.
    Place(u32),
}

/// A command's success probability and cost.
#[derive(Clone, Copy, Debug)]
pub struct Act {
    /// Success probability.
    pub p: f64,
    /// Cost.
    pub cost: f64,
}

pub const fn act(p: f64, cost: f64) -> Act {
    Act { p, cost }
}

/// One route: travel, one of the grasps, place.
pub struct Route {
    /// The drive.
    pub travel: Act,
    /// The grasps to choose from.
    pub grasps: &'static [Act],
    /// The place.
    pub place: Act,
}

pub const ROUTES: [Route; 4] = [
    Route {
        travel: act(0.95, 1.0),
        grasps: &[act(0.92, 0.9), act(0.90, 1.0), act(0.88, 1.1)],
        place: act(0.95, 1.0),
    },
    Route {
        travel: act(0.90, 0.9),
        grasps: &[act(0.85, 1.0), act(0.90, 1.4)],
        place: act(0.92, 1.2),
    },
    Route {
        travel: act(0.97, 0.9),
        grasps: &[act(0.95, 1.0), act(0.55, 1.6), act(0.45, 2.0)],
        place: act(0.96, 1.0),
    },
    Route {
        travel: act(0.80, 0.6),
        grasps: &[act(0.80, 1.2), act(0.90, 2.0), act(0.70, 0.8)],
        place: act(0.95, 0.8),
    },
];

/// A command's outcome drawn from its route's odds; a failure costs `fail_cost`.
pub fn sample(command: &Cmd, rng: &mut Rng, fail_cost: f64) -> Sampled {
    let a = match command {
        Cmd::Travel(r) => ROUTES[*r as usize].travel,
        Cmd::Grasp(r, g) => ROUTES[*r as usize].grasps[*g as usize],
        Cmd::Place(r) => ROUTES[*r as usize].place,
    };
    if rng.chance(a.p) {
        Sampled::success(a.cost)
    } else {
        Sampled::failure(fail_cost)
    }
}

/// The warehouse's two methods for any domain `D` built on its tasks and
/// commands (each test pays a job its own way): `job` over the routes,
/// `pick` over a route's grasps.
pub fn methods<D>() -> Vec<Method<D>>
where
    D: Domain<Task = Task, Command = Cmd, Params = u32>,
{
    vec![
        Method::new("job", |t| *t == Task::Job, job::<D>)
            .params(|_t, _s, out| out.extend(0..ROUTES.len() as u32)),
        Method::new("pick", |t| matches!(t, Task::Pick(_)), pick::<D>).params(|t, _s, out| {
            if let Task::Pick(r) = t {
                out.extend(0..ROUTES[*r as usize].grasps.len() as u32)
            }
        }),
    ]
}

fn job<D: Domain<Task = Task, Command = Cmd, Params = u32>>(
    cx: &mut dyn Context<D>,
    _t: &Task,
    route: &u32,
) -> Outcome {
    cx.command(Cmd::Travel(*route))?;
    cx.task(Task::Pick(*route))?;
    cx.command(Cmd::Place(*route))
}

fn pick<D: Domain<Task = Task, Command = Cmd, Params = u32>>(
    cx: &mut dyn Context<D>,
    t: &Task,
    grasp: &u32,
) -> Outcome {
    let Task::Pick(route) = t else { unreachable!("pick refines Pick only") };
    cx.command(Cmd::Grasp(*route, *grasp))
}
