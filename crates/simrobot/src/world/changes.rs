//! The lab changing under the robot: the scenario's world events (a person
//! moves an object, an object appears or disappears, a table cannot be
//! reached for a while), applied when they are due.

use super::{SimWorld, Whereabouts};
use mobipick::{
    ArmPose, Change, ObjId, Observation, Place, Robot, TableId, Task, Trigger, WorldEvent,
};
use opmodel::Seconds;

impl SimWorld {
    /// Objects absent at the start: those with an `appear` event.
    pub(super) fn absent_at_start(events: &[WorldEvent]) -> Vec<ObjId> {
        events
            .iter()
            .filter_map(|e| match e.change {
                Change::Appear { object } => Some(object),
                _ => None,
            })
            .collect()
    }

    /// The times of the time-triggered restarts, in order: they are the
    /// world's own events (the robot tells the actor), not applied between
    /// commands as the other changes are.
    pub(super) fn timed_restarts(events: &[WorldEvent]) -> Vec<Seconds> {
        let mut at: Vec<Seconds> = events
            .iter()
            .filter_map(|e| match (e.change, e.when) {
                (Change::Restart, Trigger::At(t)) => Some(Seconds(t)),
                _ => None,
            })
            .collect();
        at.sort_by(|a, b| a.0.total_cmp(&b.0));
        at
    }

    /// Apply every time-triggered event due by `now`, in file order.
    pub(super) fn apply_due(&mut self, now: Seconds) {
        for k in 0..self.world_events.len() {
            let (e, done) = self.world_events[k];
            let timed_restart = matches!(e.change, Change::Restart);
            if !done && !timed_restart && matches!(e.when, Trigger::At(t) if t <= now.0) {
                self.world_events[k].1 = true;
                self.apply(e.change, now);
            }
        }
    }

    /// The robot has just perceived table `tb` (from its base pose if
    /// `from_base`): apply what waited for it.
    pub(super) fn perceived(&mut self, tb: TableId, from_base: bool, now: Seconds) {
        for k in 0..self.world_events.len() {
            let (e, done) = self.world_events[k];
            let due = e.when == Trigger::AfterPerceived(tb)
                || (from_base && e.when == Trigger::AfterBasePerceived(tb));
            if !done && due {
                self.world_events[k].1 = true;
                self.apply(e.change, now);
            }
        }
    }

    /// Whether drives to `to` fail now (its table is blocked).
    pub(super) fn blocked(&self, to: Place, now: Seconds) -> bool {
        let tb = match to {
            Place::Base(tb) | Place::Scan(tb) | Place::Side(tb, _) => tb,
            Place::Start => return false,
        };
        self.blocks.iter().any(|&(b, from, until)| b == tb && from <= now.0 && now.0 < until)
    }

    fn apply(&mut self, change: Change, now: Seconds) {
        let name = |w: &SimWorld, o: ObjId| w.sc.layout.objects[o.0 as usize].name.clone();
        match change {
            Change::Move { object, table, x, y } => {
                self.take_away(object);
                let pose = self.sc.layout.table(table).local(x, y, 0.0);
                self.objects[object.0 as usize] = Whereabouts::On(table, pose);
                if table == self.sc.layout.target {
                    // A box brings what it holds.
                    for i in 0..self.objects.len() {
                        if i == object.0 as usize || self.objects[i] == Whereabouts::Inside(object)
                        {
                            self.deliveries.push((now, ObjId(i as u8)));
                        }
                    }
                }
                let what = format!(
                    "a person moved {} to {}",
                    name(self, object),
                    self.sc.layout.table(table).name
                );
                self.note(now, what);
            }
            Change::Appear { object } => {
                let t = &self.sc.objects[object.0 as usize];
                self.objects[object.0 as usize] = Whereabouts::On(t.table, t.pose);
                let what = format!("{} appeared", name(self, object));
                self.note(now, what);
            }
            Change::Disappear { object } => {
                self.take_away(object);
                self.objects[object.0 as usize] = Whereabouts::Gone;
                let what = format!("{} disappeared", name(self, object));
                self.note(now, what);
            }
            Change::Block { table, duration } => {
                self.blocks.push((table, now.0, now.0 + duration));
                let what = format!(
                    "{} cannot be reached for {duration} s",
                    self.sc.layout.table(table).name
                );
                self.note(now, what);
            }
            // Told to the actor as the world's own event, now.
            Change::Restart => {
                let at = self.restarts.partition_point(|r| r.0 <= now.0);
                self.restarts.insert(at, now);
            }
        }
    }

    /// The robot restarts now: what runs fails (see `outcome`), it stands at
    /// its start with the arm folded, what it held is back where it was
    /// grasped; the actor is told with the observations of a fresh robot.
    pub(super) fn restart(&mut self, now: Seconds) -> (Task, Vec<Observation>) {
        self.restarted.push(now.0);
        if let Some(o) = self.holding.take() {
            let back = self.held_from.take().unwrap_or(Whereabouts::Gone);
            self.objects[o.0 as usize] = back;
        }
        let start = self.sc.layout.start;
        (self.base, self.believed, self.at) = (start, start, Some(Place::Start));
        (self.pan, self.lift, self.arm) = (0, 0, ArmPose::Transport);
        self.note(now, "the robot was restarted".into());
        (
            Task::Explore(Robot(1)),
            vec![
                Observation::Restarted,
                Observation::Base(start, Some(Place::Start)),
                Observation::Holding(None),
                Observation::Arm(0, 0, ArmPose::Transport),
            ],
        )
    }

    /// A person takes `o` from wherever it is (the gripper included).
    fn take_away(&mut self, o: ObjId) {
        if self.holding == Some(o) {
            self.holding = None;
        }
    }
}
