//! The simulated world: the truth behind the platform. Commands take the
//! time the truth says, fail the way the lab saw (navigation, perception,
//! e-stop, grasp), and report what the robot would observe.

use crate::detect::{confidence, THRESHOLD};
use mobipick::{
    ArmPose, Command, Fault, Mobipick, ObjId, ObjSet, ObjectClass, Observation, Place, Pose, Robot,
    Scenario, Surface, TableId, Task,
};
use opmodel::{Rng, Seconds};
use rae::{CommandId, Report, World};

mod changes;
use serde::{Deserialize, Serialize};

/// Where an object truly is.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Whereabouts {
    /// On a table, at a pose.
    On(TableId, Pose),
    /// In the gripper.
    Held,
    /// Inside a box.
    Inside(ObjId),
    /// Not in the lab (taken away, or not arrived yet).
    Gone,
}

/// Something the world did, for the live view and the tests.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Happening {
    /// When.
    pub at: Seconds,
    /// What.
    pub what: String,
}

/// The simulated Mobipick and its lab.
pub struct SimWorld {
    sc: Scenario,
    domain: Mobipick,
    rng: Rng,
    /// Noise of objects seen in passing: its own stream, so that glimpses
    /// change nothing else the world draws.
    glimpse_rng: Rng,
    /// True base pose.
    pub base: Pose,
    believed: Pose,
    at: Option<Place>,
    /// Where each object truly is.
    pub objects: Vec<Whereabouts>,
    /// The last pose estimate reported for each object (world frame, as the robot believes).
    reported: Vec<Option<Pose>>,
    holding: Option<ObjId>,
    pan: i16,
    lift: i16,
    arm: ArmPose,
    nav_faults: Vec<(TableId, u32, bool)>,
    estops: Vec<(f64, f64)>,
    events: Vec<(Seconds, bool)>,
    placed_slots: u32,
    /// What happened, in order.
    pub log: Vec<Happening>,
    /// (time, object) of every object that reached the target table: placed
    /// there, stored in a box standing there, inside a box placed there, or
    /// moved there by a person.
    pub deliveries: Vec<(Seconds, ObjId)>,
    /// Tools grasped from a table, in order (object, table).
    pub grasps: Vec<(ObjId, TableId)>,
    /// Objects the robot has held at some time (what it can have delivered).
    handled: Vec<bool>,
    /// The scenario's world events, and whether each has happened.
    world_events: Vec<(mobipick::WorldEvent, bool)>,
    /// Tables that cannot be reached: (table, from, until), s.
    blocks: Vec<(TableId, f64, f64)>,
    /// Where the held object was when it was grasped (a restart puts it back).
    held_from: Option<Whereabouts>,
    /// Restarts of the robot due, not yet told to the actor, in time order.
    restarts: Vec<Seconds>,
    /// When the robot was restarted (what ran across one fails), s.
    restarted: Vec<f64>,
}

/// Where the robot sees an object truly at `truth`: seen from the true
/// base, placed in the world by the believed one, plus noise of `sd`.
fn seen_at(base: Pose, believed: Pose, truth: Pose, sd: f64, rng: &mut Rng) -> Pose {
    let mut est = absolute(believed, relative(base, truth));
    est.x += rng.normal(0.0, sd);
    est.y += rng.normal(0.0, sd);
    est.theta += rng.normal(0.0, sd * 2.0);
    est
}

fn relative(base: Pose, p: Pose) -> Pose {
    let (s, c) = base.theta.sin_cos();
    let (dx, dy) = (p.x - base.x, p.y - base.y);
    Pose::new(c * dx + s * dy, -s * dx + c * dy, p.theta - base.theta)
}

fn absolute(base: Pose, r: Pose) -> Pose {
    let (s, c) = base.theta.sin_cos();
    Pose::new(base.x + c * r.x - s * r.y, base.y + s * r.x + c * r.y, base.theta + r.theta)
}

impl SimWorld {
    /// The world of a scenario, seeded.
    pub fn new(sc: &Scenario, seed: u64) -> SimWorld {
        let domain = sc.domain();
        let absent = SimWorld::absent_at_start(&sc.events);
        let objects = sc
            .objects
            .iter()
            .enumerate()
            .map(|(i, t)| {
                if absent.contains(&ObjId(i as u8)) {
                    Whereabouts::Gone
                } else {
                    Whereabouts::On(t.table, t.pose)
                }
            })
            .collect();
        let mut nav_faults = Vec::new();
        let mut estops = Vec::new();
        let mut events = Vec::new();
        for f in &sc.faults {
            match *f {
                Fault::Navigation { table, count, after_explore } => {
                    nav_faults.push((table, count, after_explore))
                }
                Fault::EStop { at, duration } => {
                    estops.push((at, at + duration));
                    events.push((Seconds(at), true));
                    events.push((Seconds(at + duration), false));
                }
            }
        }
        events.sort_by(|a, b| a.0 .0.total_cmp(&b.0 .0));
        SimWorld {
            domain,
            rng: Rng::stream(seed, 0x5157),
            glimpse_rng: Rng::stream(seed, 0x6714),
            base: sc.layout.start,
            believed: sc.layout.start,
            at: Some(Place::Start),
            objects,
            reported: vec![None; sc.objects.len()],
            holding: None,
            pan: 0,
            lift: 0,
            arm: ArmPose::Transport,
            nav_faults,
            estops,
            events,
            placed_slots: 0,
            log: Vec::new(),
            deliveries: Vec::new(),
            grasps: Vec::new(),
            handled: vec![false; sc.objects.len()],
            world_events: sc.events.iter().map(|&e| (e, false)).collect(),
            blocks: Vec::new(),
            held_from: None,
            restarts: SimWorld::timed_restarts(&sc.events),
            restarted: Vec::new(),
            sc: sc.clone(),
        }
    }

    /// Tools the robot delivered: truly on the target table at the end, and
    /// moved there by the robot (a tool that stood on the target table from
    /// the start and was never touched does not count).
    pub fn collected(&self) -> Vec<ObjId> {
        (0..self.objects.len())
            .map(|i| ObjId(i as u8))
            .filter(|&o| {
                self.sc.layout.objects[o.0 as usize].class == ObjectClass::Tool
                    && self.on_target(o)
                    && self.was_handled(o)
            })
            .collect()
    }

    /// The world's utility: Eq. 1 of `utility` over the tools the robot
    /// delivered ([`SimWorld::collected`]), each at the time it last arrived
    /// on the target table. It is what the lab holds at the end, whatever the
    /// actor booked: a tool a person took back out of the box earns nothing.
    pub fn utility(&self, utility: &opmodel::Utility) -> f64 {
        // (arrival, tool), in arrival order: a collected tool is on the
        // target table, so it arrived there.
        let mut arrivals: Vec<(Seconds, ObjId)> = self
            .collected()
            .into_iter()
            .filter_map(|o| self.deliveries.iter().rev().find(|d| d.1 == o).map(|d| (d.0, o)))
            .collect();
        arrivals.sort_by(|a, b| a.0 .0.total_cmp(&b.0 .0).then(a.1.cmp(&b.1)));
        let mut earned = opmodel::Earned::default();
        // Tools that arrived together (a box's load) are booked as one
        // reward, as the actor books a placed box: the sums agree to the bit.
        for group in arrivals.chunk_by(|a, b| a.0 == b.0) {
            let reward = group.iter().map(|&(_, o)| self.sc.layout.objects[o.0 as usize].reward);
            utility.book(&mut earned, opmodel::Cost::default(), reward.sum(), group[0].0);
        }
        utility.value(&earned, true)
    }

    /// Whether the robot held `o`, or the box `o` stands in.
    fn was_handled(&self, o: ObjId) -> bool {
        self.handled[o.0 as usize]
            || matches!(self.objects[o.0 as usize], Whereabouts::Inside(b) if self.handled[b.0 as usize])
    }

    fn on_target(&self, o: ObjId) -> bool {
        match self.objects[o.0 as usize] {
            Whereabouts::On(tb, _) => tb == self.sc.layout.target,
            Whereabouts::Inside(b) => self.on_target(b),
            Whereabouts::Held | Whereabouts::Gone => false,
        }
    }

    fn note(&mut self, at: Seconds, what: String) {
        self.log.push(Happening { at, what });
    }

    fn estop_overlaps(&self, from: Seconds, to: Seconds) -> bool {
        self.estops.iter().any(|&(a, b)| from.0 < b && to.0 >= a)
    }

    /// Whether the navigation fault `(tb, left, after_explore)` hits a
    /// drive to `to`: a base pose of `tb`, or with `after_explore` unset its
    /// scan pose too (blocked from the start; exploration drives only to
    /// scan poses, so base-pose drives always come after it).
    fn nav_fault_hits(fault: (TableId, u32, bool), to: Place) -> bool {
        let (tb, left, after) = fault;
        left > 0 && (to == Place::Base(tb) || (!after && to == Place::Scan(tb)))
    }

    fn jitter(&mut self, t: f64) -> f64 {
        let j = self.sc.truth.duration_jitter;
        t * self.rng.uniform(1.0 - j, 1.0 + j)
    }

    fn size(&self, o: ObjId) -> [f64; 3] {
        self.sc.layout.objects[o.0 as usize].size
    }

    /// Detection confidence of `o` from the current true base and arm.
    fn conf(&self, o: ObjId) -> f64 {
        let Whereabouts::On(tb, pose) = self.objects[o.0 as usize] else { return 0.0 };
        let Some(f) = self.domain.viewer().frustum(self.base, self.arm, self.pan, self.lift) else {
            return 0.0;
        };
        let height = self.sc.layout.table(tb).height;
        confidence(
            &f,
            &self.sc.objects[o.0 as usize],
            pose,
            self.size(o),
            height,
            self.sc.truth.detect_range,
        )
    }

    /// What the robot estimates for `o`: its true pose seen from the true
    /// base, placed in the world by the believed base, plus noise.
    fn estimate(&mut self, o: ObjId, sd: f64) -> Option<Pose> {
        let Whereabouts::On(_, truth) = self.objects[o.0 as usize] else { return None };
        let est = seen_at(self.base, self.believed, truth, sd, &mut self.rng);
        self.reported[o.0 as usize] = Some(est);
        Some(est)
    }

    /// Objects other than `o` on the table in front of the base that the
    /// detector reports in the current view, with coarse poses, and the
    /// read's end listing them (what it did not list, it did not see).
    fn glimpses(&mut self, o: ObjId) -> Vec<Observation> {
        let Some(tb) = self.at.and_then(Place::beside) else { return Vec::new() };
        let sd = self.sc.truth.fine_noise * 3.0;
        let mut seen = Vec::new();
        let mut found = ObjSet::default();
        for i in 0..self.objects.len() {
            let x = ObjId(i as u8);
            let Whereabouts::On(t, truth) = self.objects[i] else { continue };
            if x == o || t != tb || self.conf(x) < THRESHOLD {
                continue;
            }
            let est = seen_at(self.base, self.believed, truth, sd, &mut self.glimpse_rng);
            seen.push(Observation::Glimpsed(x, est));
            found.insert(x);
        }
        seen.push(Observation::ReadEnded(o, tb, self.pan, self.lift, found));
        seen
    }

    /// The planar error of the robot's estimate of `o`, relative to the robot (m).
    fn grasp_error(&self, o: ObjId) -> f64 {
        let Whereabouts::On(_, truth) = self.objects[o.0 as usize] else { return 0.0 };
        match self.reported[o.0 as usize] {
            Some(est) => {
                let (a, b) = (relative(self.believed, est), relative(self.base, truth));
                (a.x - b.x).hypot(a.y - b.y)
            }
            None => 1.0,
        }
    }

    fn loaded(&self, b: ObjId) -> bool {
        self.objects.contains(&Whereabouts::Inside(b))
    }

    fn finish_move(&mut self, to: Place, now: Seconds) -> Report<Mobipick> {
        let fault = self.nav_faults.iter().position(|&f| Self::nav_fault_hits(f, to));
        let random_fail = self.rng.chance(self.sc.truth.nav_failure);
        if let Some(k) = fault {
            self.nav_faults[k].1 -= 1;
        }
        let blocked = self.blocked(to, now);
        if fault.is_some() || random_fail || blocked {
            self.at = None;
            let why = if fault.is_some() {
                "injected fault"
            } else if blocked {
                "the table cannot be reached"
            } else {
                "no path found"
            };
            self.note(now, format!("navigation to {to:?} failed ({why})"));
            return Report {
                ok: false,
                observations: vec![Observation::Base(self.believed, None)],
            };
        }
        let goal = self.domain.place_pose(to);
        let t = &self.sc.truth;
        let (nx, ny, nt) = (t.localization_noise, t.localization_noise, t.heading_noise);
        self.base = Pose::new(
            goal.x + self.rng.normal(0.0, nx),
            goal.y + self.rng.normal(0.0, ny),
            goal.theta + self.rng.normal(0.0, nt),
        );
        self.believed = goal;
        self.at = Some(to);
        self.note(now, format!("reached {to:?}"));
        Report { ok: true, observations: vec![Observation::Base(goal, Some(to))] }
    }

    fn place_on(&mut self, o: ObjId, tb: TableId, now: Seconds) -> Vec<Observation> {
        let slot = self.placed_slots;
        self.placed_slots += 1;
        let table = self.sc.layout.table(tb);
        let (lx, ly) = (((slot % 3) as f64 - 1.0) * 0.2, ((slot / 3 % 3) as f64 - 1.0) * 0.25);
        let pose = table.local(
            lx.clamp(-table.depth / 2.5, table.depth / 2.5),
            ly.clamp(-table.width / 2.5, table.width / 2.5),
            0.0,
        );
        self.objects[o.0 as usize] = Whereabouts::On(tb, pose);
        self.holding = None;
        let mut seen = vec![Observation::Holding(None), Observation::Placed(o, tb)];
        if tb != self.sc.layout.target {
            // The arm knows where it let go, as well as the base knows
            // where it stands: what the robot reads there next (a box it
            // carried on) it then looks for where it is.
            let est = absolute(self.believed, relative(self.base, pose));
            self.reported[o.0 as usize] = Some(est);
            seen.push(Observation::Object(o, est, true));
        }
        if tb == self.sc.layout.target {
            let mut delivered = vec![o];
            delivered.extend(
                (0..self.objects.len())
                    .map(|i| ObjId(i as u8))
                    .filter(|&x| self.objects[x.0 as usize] == Whereabouts::Inside(o)),
            );
            for x in delivered {
                self.deliveries.push((now, x));
            }
        }
        self.note(
            now,
            format!("placed {} on {}", self.sc.layout.objects[o.0 as usize].name, table.name),
        );
        seen
    }
}

impl World<Mobipick> for SimWorld {
    fn start(&mut self, _id: CommandId, command: &Command, now: Seconds) -> Option<Seconds> {
        self.apply_due(now);
        let t = self.sc.truth.clone();
        if command.uses_arm() && self.estop_overlaps(now, now) {
            return Some(Seconds(1.0));
        }
        let base = match *command {
            Command::Move(_, _, to) => {
                let goal = self.domain.place_pose(to);
                let d = self.base.distance(&goal) / t.speed + t.drive_overhead;
                if self.nav_faults.iter().any(|&f| Self::nav_fault_hits(f, to)) {
                    d * 0.6
                } else {
                    d
                }
            }
            Command::SetArmJoints(..) | Command::MoveArmToPose(..) => t.arm_time,
            Command::PerceiveTable(..) => t.perceive_time,
            Command::ReadCurrentPose(..) => t.read_time,
            Command::Grasp(..) => t.grasp_time,
            Command::Place(..) => t.place_time,
            Command::StoreObject(..) => t.store_time,
            Command::Wait(_, s) => return Some(Seconds(f64::from(s))),
        };
        Some(Seconds(self.jitter(base)))
    }

    fn finish(
        &mut self,
        _id: CommandId,
        command: &Command,
        started: Seconds,
        now: Seconds,
    ) -> Report<Mobipick> {
        self.apply_due(now);
        let report = self.outcome(command, started, now);
        if let (Command::PerceiveTable(_, tb, ..), true) = (command, report.ok) {
            let from_base = self.at == Some(Place::Base(*tb));
            self.perceived(*tb, from_base, now);
        }
        report
    }

    fn next_event(&self) -> Option<Seconds> {
        self.next_own_event()
    }

    fn take_event(&mut self, now: Seconds) -> Option<(Task, Vec<Observation>)> {
        self.take_own_event(now)
    }
}

impl SimWorld {
    /// How `command`, started at `started`, ends at `now`.
    fn outcome(&mut self, command: &Command, started: Seconds, now: Seconds) -> Report<Mobipick> {
        let fail = |obs: Vec<Observation>| Report { ok: false, observations: obs };
        if self.restarted.iter().any(|&r| started.0 < r && r <= now.0) {
            self.note(now, format!("{command:?} cut off by the restart"));
            return fail(vec![]);
        }
        if command.uses_arm() && self.estop_overlaps(started, now) {
            self.note(now, format!("{command:?} stopped by the e-stop"));
            return fail(vec![]);
        }
        let truth = self.sc.truth.clone();
        match *command {
            Command::Move(_, _, to) => self.finish_move(to, now),
            Command::SetArmJoints(_, pan, lift) => {
                (self.pan, self.lift, self.arm) = (pan, lift, ArmPose::Observe);
                Report {
                    ok: true,
                    observations: vec![Observation::Arm(pan, lift, ArmPose::Observe)],
                }
            }
            Command::MoveArmToPose(_, pose) => {
                self.arm = pose;
                Report { ok: true, observations: vec![Observation::Arm(self.pan, self.lift, pose)] }
            }
            Command::PerceiveTable(_, tb, pan, lift) => {
                let sd = if self.arm == ArmPose::Scan {
                    truth.scan_noise
                } else {
                    truth.fine_noise * 3.0
                };
                let mut obs = Vec::new();
                // What the detector did not report counts too (the learning belief).
                let mut found = ObjSet::default();
                for i in 0..self.objects.len() {
                    let o = ObjId(i as u8);
                    let on_tb = matches!(self.objects[i], Whereabouts::On(t, _) if t == tb);
                    if on_tb && self.conf(o) >= THRESHOLD {
                        if let Some(est) = self.estimate(o, sd) {
                            obs.push(Observation::Object(o, est, false));
                            found.insert(o);
                        }
                    }
                }
                let names: Vec<&str> = found
                    .iter()
                    .map(|o| self.sc.layout.objects[o.0 as usize].name.as_str())
                    .collect();
                let what = format!("perceived {}: {:?}", self.sc.layout.table(tb).name, names);
                self.note(now, what);
                obs.push(Observation::TablePerceived(tb, pan, lift, found));
                Report { ok: true, observations: obs }
            }
            Command::ReadCurrentPose(_, o, pan, lift) => {
                let near = match self.objects.get(o.0 as usize) {
                    Some(Whereabouts::On(_, p)) => {
                        p.distance(&self.base) <= self.sc.perception.d_max
                    }
                    _ => false,
                };
                let glimpses = self.glimpses(o);
                if near && self.conf(o) >= THRESHOLD {
                    let est = self.estimate(o, truth.fine_noise);
                    let mut observations: Vec<Observation> =
                        est.map(|e| Observation::Object(o, e, true)).into_iter().collect();
                    observations.extend(glimpses);
                    Report { ok: true, observations }
                } else {
                    self.note(
                        now,
                        format!("{} not detected", self.sc.layout.objects[o.0 as usize].name),
                    );
                    let mut observations = vec![Observation::NotDetected(o, pan, lift)];
                    observations.extend(glimpses);
                    fail(observations)
                }
            }
            Command::Grasp(_, o, from) => {
                let reachable = match (from, self.objects.get(o.0 as usize)) {
                    (Surface::Table(tb), Some(Whereabouts::On(t, _))) => {
                        *t == tb && self.at.and_then(Place::beside) == Some(tb)
                    }
                    (Surface::Box(b), Some(Whereabouts::Inside(x))) => *x == b,
                    _ => false,
                };
                if self.holding.is_some() || !reachable {
                    return fail(vec![Observation::Holding(self.holding)]);
                }
                let spec = &self.sc.objects[o.0 as usize];
                let err_cm = self.grasp_error(o) * 100.0;
                let mut p = spec.grasp * (1.0 - truth.grasp_error_penalty * err_cm).max(0.0);
                if self.loaded(o) {
                    p *= truth.loaded_box_grasp;
                }
                let name = self.sc.layout.objects[o.0 as usize].name.clone();
                if self.rng.chance(p) {
                    if let (Surface::Table(tb), ObjectClass::Tool) =
                        (from, self.sc.layout.objects[o.0 as usize].class)
                    {
                        self.grasps.push((o, tb));
                    }
                    self.held_from = Some(self.objects[o.0 as usize]);
                    self.objects[o.0 as usize] = Whereabouts::Held;
                    self.handled[o.0 as usize] = true;
                    self.holding = Some(o);
                    self.note(now, format!("grasped {name}"));
                    Report { ok: true, observations: vec![Observation::Holding(Some(o))] }
                } else {
                    self.note(now, format!("grasp of {name} failed (p = {p:.2})"));
                    fail(vec![Observation::Holding(None)])
                }
            }
            Command::Place(_, o, tb) => {
                if self.holding != Some(o)
                    || self.at.and_then(Place::beside) != Some(tb)
                    || !self.rng.chance(truth.place_success)
                {
                    return fail(vec![Observation::Holding(self.holding)]);
                }
                Report { ok: true, observations: self.place_on(o, tb, now) }
            }
            Command::StoreObject(_, tb, o, b) => {
                let box_here = matches!(self.objects.get(b.0 as usize), Some(Whereabouts::On(t, _)) if *t == tb);
                if self.holding != Some(o)
                    || !box_here
                    || self.at.and_then(Place::beside) != Some(tb)
                    || !self.rng.chance(truth.place_success)
                {
                    return fail(vec![Observation::Holding(self.holding)]);
                }
                self.objects[o.0 as usize] = Whereabouts::Inside(b);
                self.holding = None;
                if tb == self.sc.layout.target {
                    self.deliveries.push((now, o));
                }
                self.note(
                    now,
                    format!("stored {} in the box", self.sc.layout.objects[o.0 as usize].name),
                );
                Report {
                    ok: true,
                    observations: vec![Observation::Holding(None), Observation::Inside(o, b)],
                }
            }
            Command::Wait(..) => {
                let on = self.estop_overlaps(now, now);
                Report { ok: true, observations: vec![Observation::EStop(on)] }
            }
        }
    }

    fn next_own_event(&self) -> Option<Seconds> {
        match (self.events.first().map(|e| e.0), self.restarts.first()) {
            (Some(e), Some(&r)) => Some(if r.0 <= e.0 { r } else { e }),
            (e, r) => e.or(r.copied()),
        }
    }

    fn take_own_event(&mut self, now: Seconds) -> Option<(Task, Vec<Observation>)> {
        let first = self.events.first().map(|e| e.0);
        if let Some(&r) = self.restarts.first() {
            if first.is_none_or(|e| r.0 <= e.0) {
                self.restarts.remove(0);
                return Some(self.restart(now));
            }
        }
        if self.events.is_empty() {
            return None;
        }
        let (_, engaged) = self.events.remove(0);
        let r = Robot(1);
        self.note(
            now,
            if engaged {
                "e-stop engaged (cable entangled)".into()
            } else {
                "operator released the e-stop".into()
            },
        );
        Some(if engaged {
            (Task::EStopEngaged(r), vec![Observation::EStop(true)])
        } else {
            (Task::EStopReleased(r), vec![Observation::EStop(false)])
        })
    }
}
