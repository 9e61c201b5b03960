//! Mobipick's checks of data from outside (decision files, logs, a robot's
//! messages): the `check_*` hooks of [`opmodel::Domain`]. Every id in range
//! of the domain's layout, the robot the domain's own, poses finite and in
//! the lab, camera views in the perception sets where the methods choose
//! them, joints within the arm's limits, and the state's facts consistent
//! (an object is held, in a box or on a table, not two at once; `on` is the
//! table under the pose estimate; collected objects were delivered from
//! that table). The domain's code indexes by id: these checks are what lets
//! it.

use crate::belief;
use crate::domain::{Command, Mobipick, Observation, Params, Task};
use crate::state::{Belief, Pose, State};
use crate::types::{ObjId, ObjSet, ObjectClass, Place, Robot, Surface, TableId};
use opmodel::check::{index, within_range};
use opmodel::{Domain, Invalid, MethodId};

/// How far (m) from the map's origin a pose may lie: a lab is tens of
/// metres across; a kilometre leaves room for any building and keeps pose
/// arithmetic exact to far below a millimetre.
pub const LAB_BOUND_M: f64 = 1000.0;

/// Largest heading (rad, either sign): about 160 turns, room for any
/// unwrapped odometry, and sine and cosine stay accurate there.
pub const HEADING_BOUND_RAD: f64 = 1000.0;

/// Largest joint angle (degrees, either sign): the UR5's joints turn ±360°.
pub const JOINT_LIMIT_DEG: i16 = 360;

/// A pose within the lab: `x`, `y` within [`LAB_BOUND_M`], `theta` within
/// [`HEADING_BOUND_RAD`].
pub fn check_pose(p: &Pose) -> Result<(), Invalid> {
    within_range("x", p.x, -LAB_BOUND_M, LAB_BOUND_M)?;
    within_range("y", p.y, -LAB_BOUND_M, LAB_BOUND_M)?;
    within_range("theta", p.theta, -HEADING_BOUND_RAD, HEADING_BOUND_RAD)?;
    Ok(())
}

/// A joint angle within the arm's limits.
fn joint(field: impl FnOnce() -> String, v: i16) -> Result<(), Invalid> {
    if (-JOINT_LIMIT_DEG..=JOINT_LIMIT_DEG).contains(&v) {
        return Ok(());
    }
    Err(Invalid::new(field(), format!("{v}° is beyond the arm's ±{JOINT_LIMIT_DEG}°")))
}

/// One argument of a task, command, observation or parameter value, with
/// what it must be.
#[derive(Clone, Copy)]
enum Arg {
    /// The domain's robot.
    Robot(Robot),
    /// A table of the layout.
    Table(TableId),
    /// A table of the layout other than the target.
    Source(TableId),
    /// An object of the layout.
    Obj(ObjId),
    /// An object of the layout that is a tool.
    Tool(ObjId),
    /// An object of the layout that is a box.
    Container(ObjId),
    /// A place at a table of the layout.
    At(Place),
    /// A surface of the layout.
    From(Surface),
    /// A pose in the lab.
    Where(Pose),
    /// A camera view (pan here, lift at the next position); `true`: the
    /// scan view too.
    View(i16, i16, bool),
    /// Joints within the arm's limits (pan here, lift next).
    Joints(i16, i16),
    /// Anything (an enum, a flag, the second half of a pair).
    Any,
}

use Arg as A;

/// Check the arguments of enum variant `name` (`CollectObj[1]` names the
/// second; a one-argument variant names its only one by its own name).
fn variant(d: &Mobipick, name: &'static str, args: &[Arg]) -> Result<(), Invalid> {
    let v = Variant { d, name, n: args.len() };
    args.iter().enumerate().try_for_each(|(k, &arg)| v.check(k, arg))
}

struct Variant<'a> {
    d: &'a Mobipick,
    name: &'static str,
    n: usize,
}

impl Variant<'_> {
    fn at(&self, k: usize) -> String {
        if self.n == 1 {
            self.name.to_string()
        } else {
            format!("{}[{k}]", self.name)
        }
    }

    fn check(&self, k: usize, arg: Arg) -> Result<(), Invalid> {
        let d = self.d;
        let (tables, objects) = (d.layout.tables.len(), d.layout.objects.len());
        let nested = |name, arg| variant(d, name, &[arg]).map_err(|e| e.within(&self.at(k)));
        match arg {
            A::Robot(r) if r == d.robot => Ok(()),
            A::Robot(r) => Err(Invalid::new(
                self.at(k),
                format!("no such robot: {} (the domain's robot is {})", r.0, d.robot.0),
            )),
            A::Table(tb) => index(self.at(k), usize::from(tb.0), tables, "tables"),
            A::Source(tb) if tb == d.layout.target => {
                Err(Invalid::new(self.at(k), "the target table is no table to collect from"))
            }
            A::Source(tb) => self.check(k, A::Table(tb)),
            A::Obj(o) => index(self.at(k), usize::from(o.0), objects, "objects"),
            A::Tool(o) => self.of_class(k, o, ObjectClass::Tool),
            A::Container(o) => self.of_class(k, o, ObjectClass::Box),
            A::At(Place::Start) => Ok(()),
            A::At(Place::Base(tb)) => nested("Base", A::Table(tb)),
            A::At(Place::Scan(tb)) => nested("Scan", A::Table(tb)),
            A::At(Place::Side(tb, side)) => {
                let at = || format!("{}.Side", self.at(k));
                index(format!("{}[0]", at()), usize::from(tb.0), tables, "tables")?;
                let t = d.layout.table(tb);
                if t.sides.contains(&side) {
                    return Ok(());
                }
                let declared: Vec<&str> = t.sides.iter().map(|s| s.name()).collect();
                Err(Invalid::new(
                    format!("{}[1]", at()),
                    format!(
                        "table `{}` declares no {} side the base can stand at (its sides: {declared:?})",
                        t.name,
                        side.name()
                    ),
                ))
            }
            A::From(Surface::Table(tb)) => nested("Table", A::Table(tb)),
            A::From(Surface::Box(b)) => nested("Box", A::Container(b)),
            A::Where(p) => check_pose(&p).map_err(|e| e.within(&self.at(k))),
            A::View(pan, lift, scan) => self.view(k, (pan, lift), scan),
            A::Joints(pan, lift) => {
                joint(|| self.at(k), pan)?;
                joint(|| self.at(k + 1), lift)
            }
            A::Any => Ok(()),
        }
    }

    /// An object of class `class`.
    fn of_class(&self, k: usize, o: ObjId, class: ObjectClass) -> Result<(), Invalid> {
        self.check(k, A::Obj(o))?;
        let spec = &self.d.layout.objects[usize::from(o.0)];
        if spec.class == class {
            return Ok(());
        }
        Err(Invalid::new(
            self.at(k),
            format!("object {} (`{}`) is a {:?}, not a {class:?}", o.0, spec.name, spec.class),
        ))
    }

    /// A camera view the methods can choose (pan at `k`, lift at `k + 1`):
    /// the default view or one of the pan set by the lift set, or, with
    /// `scan`, the wide scan view too.
    fn view(&self, k: usize, (pan, lift): (i16, i16), scan: bool) -> Result<(), Invalid> {
        let p = &self.d.perception;
        if (pan, lift) == p.default_view || (scan && (pan, lift) == p.scan_view) {
            return Ok(());
        }
        let (field, what) = if !p.pan_set.contains(&pan) {
            (k, format!("pan {pan}° is not in the pan set {:?}", p.pan_set))
        } else if !p.lift_set.contains(&lift) {
            (k + 1, format!("lift {lift}° is not in the lift set {:?}", p.lift_set))
        } else {
            return Ok(());
        };
        Err(Invalid::new(
            self.at(field),
            format!("{what} (nor the default view {:?})", p.default_view),
        ))
    }
}

/// [`Domain::check_state`]: the state of this layout, its facts consistent.
pub(crate) fn state(d: &Mobipick, s: &State) -> Result<(), Invalid> {
    let (nt, no) = (d.layout.tables.len(), d.layout.objects.len());
    for (field, got, want, what) in
        [("n_tables", s.n_tables(), nt, "tables"), ("n_objects", s.n_objects(), no, "objects")]
    {
        if got != want {
            return Err(Invalid::new(
                field,
                format!("{got} {what}, but the domain's layout has {want}"),
            ));
        }
    }
    variant(d, "target", &[A::Table(s.target)])?;
    if s.target != d.layout.target {
        return Err(Invalid::new(
            "target",
            format!("table {}, but the domain's target is table {}", s.target.0, d.layout.target.0),
        ));
    }
    check_pose(&s.base).map_err(|e| e.within("base"))?;
    if let Some(p) = s.at {
        variant(d, "at", &[A::At(p)])?;
    }
    if let Some(o) = s.holding {
        variant(d, "holding", &[A::Obj(o)])?;
    }
    for o in s.object_ids() {
        belief(d, s, o, s.obj(o)).map_err(|e| e.within(&format!("objects[{}]", o.0)))?;
    }
    for (field, set) in [("not_visited", s.not_visited), ("left", s.left), ("scanned", s.scanned)] {
        if let Some(tb) = set.iter().find(|tb| usize::from(tb.0) >= nt) {
            return Err(Invalid::new(
                field,
                format!("holds table {}, but the layout has {nt} tables", tb.0),
            ));
        }
    }
    looked(d, s)?;
    for (tb, set) in s.collected.iter().enumerate() {
        for o in set.iter() {
            let problem = if tb >= nt {
                format!("holds object {}, but there is no table {tb}", o.0)
            } else if !s.is_object(o) {
                format!("holds object {}, but the layout has {no} objects", o.0)
            } else if !s.obj(o).delivered || s.obj(o).origin != Some(TableId(tb as u8)) {
                format!("holds object {}, which was not delivered from this table", o.0)
            } else {
                continue;
            };
            return Err(Invalid::new(format!("collected[{tb}]"), problem));
        }
    }
    joint(|| "pan".into(), s.pan)?;
    joint(|| "lift".into(), s.lift)
}

/// The counts of looks: none for tables the layout lacks, and on each
/// table only for the front and the sides it declares.
fn looked(d: &Mobipick, s: &State) -> Result<(), Invalid> {
    let nt = d.layout.tables.len();
    for (tb, &bits) in s.looked.iter().enumerate() {
        let field = || format!("looked[{tb}]");
        if tb >= nt {
            if bits != 0 {
                let why = format!("counts are set, but the layout has {nt} tables");
                return Err(Invalid::new(field(), why));
            }
            continue;
        }
        let table = &d.layout.tables[tb];
        let sides = std::iter::once(0).chain(table.sides.iter().map(|&x| x as usize + 1));
        let mut allowed = 0u64;
        for side in sides {
            for c in 0..belief::CELLS {
                allowed |= 3 << ((c * belief::SIDES + side) * 2);
            }
        }
        if bits & !allowed != 0 {
            let side = ((bits & !allowed).trailing_zeros() / 2) as usize % belief::SIDES;
            let name = crate::types::Side::ALL[side - 1].name();
            let why = format!(
                "counts looks from the {name} side, which table `{}` does not declare",
                table.name
            );
            return Err(Invalid::new(field(), why));
        }
    }
    Ok(())
}

/// One object's belief, in state `s`.
/// The learning belief's probabilities: each in 0..=1, none on tables the
/// layout lacks, their sum at most 1 (rounding allowed).
fn mass(b: &Belief, elsewhere: &[f32]) -> Result<(), Invalid> {
    let bad = |x: f32| !(0.0..=1.0).contains(&x);
    if bad(b.here) {
        return Err(Invalid::new("here", format!("{} is not a probability", b.here)));
    }
    for (t, &x) in elsewhere.iter().enumerate() {
        if bad(x) {
            return Err(Invalid::new(
                format!("elsewhere[{t}]"),
                format!("{x} is not a probability"),
            ));
        }
    }
    if b.seen_from >= 1 << 4 {
        return Err(Invalid::new(
            "seen_from",
            format!("{:#b} has bits beyond the four sides of a table", b.seen_from),
        ));
    }
    let total = if b.on.is_some() { b.here } else { 0.0 } + elsewhere.iter().sum::<f32>();
    if total > 1.0 + 1e-3 {
        return Err(Invalid::new("elsewhere", format!("the probabilities sum to {total}, over 1")));
    }
    Ok(())
}

fn belief(d: &Mobipick, s: &State, o: ObjId, b: &Belief) -> Result<(), Invalid> {
    let spec = &d.layout.objects[usize::from(o.0)];
    if b.class != spec.class {
        return Err(Invalid::new(
            "class",
            format!(
                "{:?}, but the layout's object {} (`{}`) is a {:?}",
                b.class, o.0, spec.name, spec.class
            ),
        ));
    }
    if let Some(p) = &b.pose {
        check_pose(p).map_err(|e| e.within("pose"))?;
    }
    mass(b, s.elsewhere(o))?;
    if b.fine && b.pose.is_none() {
        return Err(Invalid::new("fine", "a fine estimate of a pose that is not known"));
    }
    let held = s.holding == Some(o);
    let free = !held && b.inside.is_none();
    if let (None, Some(p), true) = (b.on, b.pose, free) {
        if let Some(t) = d.layout.table_at(p.x, p.y) {
            return Err(Invalid::new(
                "on",
                format!("on no table, but it is free and its pose estimate lies on table {}", t.0),
            ));
        }
    }
    if let Some(tb) = b.on {
        variant(d, "on", &[A::Table(tb)])?;
        let under = b.pose.map(|p| d.layout.table_at(p.x, p.y));
        let problem = match under {
            None => Some("its pose is not known".to_string()),
            Some(t) if t != Some(tb) => Some(match t {
                Some(t) => format!("its pose estimate lies on table {}", t.0),
                None => "its pose estimate lies on no table".to_string(),
            }),
            Some(_) if held => Some("it is held".to_string()),
            Some(_) => b.inside.map(|bx| format!("it is inside box {}", bx.0)),
        };
        if let Some(p) = problem {
            return Err(Invalid::new("on", format!("on table {}, but {p}", tb.0)));
        }
    }
    if let Some(bx) = b.inside {
        variant(d, "inside", &[A::Obj(bx)])?;
        let problem = if bx == o {
            Some("an object cannot be inside itself")
        } else if b.class == ObjectClass::Box {
            Some("a box is not put into a box")
        } else if held {
            Some("it is held")
        } else {
            None
        };
        if let Some(p) = problem {
            return Err(Invalid::new("inside", format!("inside object {}, but {p}", bx.0)));
        }
        variant(d, "inside", &[A::Container(bx)])?;
    }
    match b.origin {
        Some(tb) => variant(d, "origin", &[A::Table(tb)])?,
        None if b.on.is_some() => {
            return Err(Invalid::new("origin", "unknown, but the object was seen on a table"));
        }
        None => {}
    }
    if b.delivered && !(b.on == Some(d.layout.target) || b.inside.is_some()) {
        return Err(Invalid::new(
            "delivered",
            "delivered, but neither on the target table nor inside a box",
        ));
    }
    Ok(())
}

/// [`Domain::check_task`].
pub(crate) fn task(d: &Mobipick, t: &Task) -> Result<(), Invalid> {
    match *t {
        Task::CollectAllObjs(r) => variant(d, "CollectAllObjs", &[A::Robot(r)]),
        Task::Explore(r) => variant(d, "Explore", &[A::Robot(r)]),
        Task::CollectObjsFromTable(r) => variant(d, "CollectObjsFromTable", &[A::Robot(r)]),
        Task::EStopEngaged(r) => variant(d, "EStopEngaged", &[A::Robot(r)]),
        Task::EStopReleased(r) => variant(d, "EStopReleased", &[A::Robot(r)]),
        Task::CollectObj(r, tb) => variant(d, "CollectObj", &[A::Robot(r), A::Table(tb)]),
        Task::AtTable(r, tb) => variant(d, "AtTable", &[A::Robot(r), A::Table(tb)]),
        Task::Perceive(r, o) => variant(d, "Perceive", &[A::Robot(r), A::Obj(o)]),
        Task::Drive(r, p) => variant(d, "Drive", &[A::Robot(r), A::At(p)]),
        Task::GetObject(r, o, tb) => {
            variant(d, "GetObject", &[A::Robot(r), A::Obj(o), A::Table(tb)])
        }
        Task::PutObject(r, o, tb) => {
            variant(d, "PutObject", &[A::Robot(r), A::Obj(o), A::Table(tb)])
        }
        Task::DeliverBox(r, b, tb) => {
            variant(d, "DeliverBox", &[A::Robot(r), A::Obj(b), A::Table(tb)])
        }
        Task::Holding(r, o) => variant(d, "Holding", &[A::Robot(r), A::Obj(o)]),
        Task::MoveObject(r, o, from, to) => {
            variant(d, "MoveObject", &[A::Robot(r), A::Obj(o), A::Table(from), A::Table(to)])
        }
        Task::InsertObject(r, tb, o, b) => {
            variant(d, "InsertObject", &[A::Robot(r), A::Table(tb), A::Tool(o), A::Container(b)])
        }
    }
}

/// [`Domain::check_command`].
pub(crate) fn command(d: &Mobipick, c: &Command) -> Result<(), Invalid> {
    match *c {
        Command::Move(r, from, to) => variant(d, "Move", &[A::Robot(r), A::At(from), A::At(to)]),
        Command::ReadCurrentPose(r, o, pan, lift) => variant(
            d,
            "ReadCurrentPose",
            &[A::Robot(r), A::Obj(o), A::View(pan, lift, false), A::Any],
        ),
        Command::Grasp(r, o, s) => variant(d, "Grasp", &[A::Robot(r), A::Obj(o), A::From(s)]),
        Command::PerceiveTable(r, tb, pan, lift) => variant(
            d,
            "PerceiveTable",
            &[A::Robot(r), A::Table(tb), A::View(pan, lift, true), A::Any],
        ),
        Command::MoveArmToPose(r, _) => variant(d, "MoveArmToPose", &[A::Robot(r), A::Any]),
        Command::SetArmJoints(r, pan, lift) => {
            variant(d, "SetArmJoints", &[A::Robot(r), A::View(pan, lift, false), A::Any])
        }
        Command::Place(r, o, tb) => variant(d, "Place", &[A::Robot(r), A::Obj(o), A::Table(tb)]),
        Command::StoreObject(r, tb, o, bx) => {
            variant(d, "StoreObject", &[A::Robot(r), A::Table(tb), A::Tool(o), A::Container(bx)])
        }
        Command::Wait(r, _) => variant(d, "Wait", &[A::Robot(r), A::Any]),
    }
}

/// [`Domain::check_params`]: each method's own kind of parameters, with
/// values its parameter expression could give.
pub(crate) fn params(d: &Mobipick, t: &Task, m: MethodId, p: &Params) -> Result<(), Invalid> {
    let name = d.method(m).map_or("", |m| m.name());
    let wants = match name {
        "collect_objs_from_table" | "scan_table" | "box_to_table" | "put_down" => "Table",
        "collect_obj" => "Obj",
        "collect_obj_with_box" | "fetch_box" => "Box",
        "perceive_method" => "View",
        "look_again" => "Look",
        "get_object" if d.learns() => "At",
        _ => "None",
    };
    // A base pose of the task's own table.
    let of_table = |field: &str, place: Place| {
        variant(d, "At", &[A::At(place)]).map_err(|e| e.within(field))?;
        match (place.beside(), t.table()) {
            (Some(a), Some(b)) if a == b => Ok(()),
            _ => Err(Invalid::new(
                field,
                format!("{place:?} is no base pose of the table of the task {t:?}"),
            )),
        }
    };
    match (wants, *p) {
        ("Table", Params::Table(tb)) => variant(d, "Table", &[A::Source(tb)]),
        ("Obj", Params::Obj(o)) => variant(d, "Obj", &[A::Tool(o)]),
        ("Box", Params::Box(b)) => variant(d, "Box", &[A::Container(b)]),
        ("View", Params::View(pan, lift)) => {
            variant(d, "View", &[A::View(pan, lift, false), A::Any])
        }
        ("At", Params::At(place)) => of_table("At", place),
        ("Look", Params::Look(place, pan, lift)) => {
            of_table("Look[0]", place)?;
            variant(d, "Look", &[A::Any, A::View(pan, lift, false), A::Any])
        }
        ("None", Params::None) => Ok(()),
        _ => {
            Err(Invalid::new("", format!("method `{name}` takes `{wants}` parameters, got {p:?}")))
        }
    }
}

/// [`Domain::check_observation`].
pub(crate) fn observation(d: &Mobipick, o: &Observation) -> Result<(), Invalid> {
    match *o {
        Observation::Base(pose, at) => {
            variant(d, "Base", &[A::Where(pose), at.map_or(A::Any, A::At)])
        }
        Observation::Object(obj, pose, _) => {
            variant(d, "Object", &[A::Obj(obj), A::Where(pose), A::Any])
        }
        Observation::Inside(obj, bx) => variant(d, "Inside", &[A::Tool(obj), A::Container(bx)]),
        Observation::Placed(obj, tb) => variant(d, "Placed", &[A::Obj(obj), A::Table(tb)]),
        Observation::Holding(h) => variant(d, "Holding", &[h.map_or(A::Any, A::Obj)]),
        Observation::Arm(pan, lift, _) => {
            variant(d, "Arm", &[A::Joints(pan, lift), A::Any, A::Any])
        }
        Observation::EStop(_) | Observation::Restarted => Ok(()),
        Observation::Glimpsed(obj, pose) => variant(d, "Glimpsed", &[A::Obj(obj), A::Where(pose)]),
        Observation::NotDetected(obj, pan, lift) => {
            variant(d, "NotDetected", &[A::Obj(obj), A::View(pan, lift, false), A::Any])
        }
        Observation::TablePerceived(tb, pan, lift, found) => {
            known_objects(d, "TablePerceived[3]", found)?;
            variant(d, "TablePerceived", &[A::Table(tb), A::View(pan, lift, true), A::Any, A::Any])
        }
        Observation::ReadEnded(obj, tb, pan, lift, glimpsed) => {
            known_objects(d, "ReadEnded[4]", glimpsed)?;
            variant(
                d,
                "ReadEnded",
                &[A::Obj(obj), A::Table(tb), A::View(pan, lift, false), A::Any, A::Any],
            )
        }
    }
}

/// An error naming the first member of `set` that is not an object of `d`.
fn known_objects(d: &Mobipick, field: &str, set: ObjSet) -> Result<(), Invalid> {
    match set.iter().find(|o| o.0 as usize >= d.layout.objects.len()) {
        Some(o) => Err(Invalid::new(
            field,
            format!("{o} is not one of the {} objects", d.layout.objects.len()),
        )),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Scenario;

    fn domain() -> Mobipick {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        Scenario::load(&root.join("scenarios/1.1-box-used.toml")).expect("scenario").domain()
    }

    fn method(d: &Mobipick, name: &str) -> MethodId {
        let i = d.methods().iter().position(|m| m.name() == name).expect("a method");
        MethodId(i as u16)
    }

    #[test]
    fn robot_reports_name_their_wrong_argument() {
        let d = domain();
        let box_id = d.layout.objects.iter().position(|o| o.class == ObjectClass::Box);
        let (tool, bx) = (ObjId(0), ObjId(box_id.expect("a box") as u8));
        let here = Pose::new(1.0, 2.0, 0.5);
        let beyond: ObjSet = [ObjId(9)].into_iter().collect();
        let bad: [(&str, Observation); 11] = [
            ("Object[0]", Observation::Object(ObjId(16), here, false)),
            ("Object[1].x", Observation::Object(tool, Pose::new(f64::NAN, 0.0, 0.0), true)),
            ("Object[1].theta", Observation::Object(tool, Pose::new(0.0, 0.0, 1e4), true)),
            ("Inside[1]", Observation::Inside(tool, ObjId(1))),
            ("Holding", Observation::Holding(Some(ObjId(200)))),
            ("Arm[1]", Observation::Arm(0, -400, crate::ArmPose::Observe)),
            ("Base[1].Base", Observation::Base(here, Some(Place::Base(TableId(9))))),
            ("Placed[1]", Observation::Placed(tool, TableId(4))),
            ("ReadEnded[4]", Observation::ReadEnded(tool, TableId(1), 0, -85, beyond)),
            ("ReadEnded[1]", Observation::ReadEnded(tool, TableId(7), 0, -85, ObjSet::default())),
            ("TablePerceived[3]", Observation::TablePerceived(TableId(1), 0, -85, beyond)),
        ];
        for (field, o) in bad {
            assert_eq!(d.check_observation(&o).expect_err("rejected").field, field, "{o:?}");
        }
        for o in [
            Observation::Object(tool, here, true),
            Observation::Inside(tool, bx),
            Observation::Holding(None),
            Observation::Base(here, Some(Place::Scan(TableId(3)))),
            Observation::Arm(-360, 360, crate::ArmPose::Scan),
            Observation::ReadEnded(tool, TableId(1), 0, -85, [bx].into_iter().collect()),
        ] {
            d.check_observation(&o).unwrap_or_else(|e| panic!("{o:?}: {e}"));
        }
    }

    #[test]
    fn parameters_are_those_of_their_method() {
        let d = domain();
        let collect = Task::CollectObjsFromTable(d.robot);
        let perceive = Task::Perceive(d.robot, ObjId(0));
        let target = d.layout.target;
        let field = |t: &Task, m: &str, p: Params| {
            opmodel::check_instance(
                &d,
                t,
                &opmodel::MethodInstance { method: method(&d, m), params: p },
            )
            .map_err(|e| e.field)
        };
        assert_eq!(field(&collect, "collect_objs_from_table", Params::Table(TableId(0))), Ok(()));
        assert_eq!(
            field(&collect, "collect_objs_from_table", Params::Table(target)),
            Err("params.Table".into())
        );
        assert_eq!(field(&collect, "collect_objs_from_table", Params::None), Err("params".into()));
        assert_eq!(field(&collect, "perceive_method", Params::None), Err("method".into()));
        let (pan, lift) = (d.perception.pan_set[0], d.perception.lift_set[0]);
        assert_eq!(field(&perceive, "perceive_method", Params::View(pan, lift)), Ok(()));
        assert_eq!(
            field(&perceive, "perceive_method", Params::View(7, lift)),
            Err("params.View[0]".into())
        );
        assert_eq!(
            field(&perceive, "perceive_method", Params::View(pan, 7)),
            Err("params.View[1]".into())
        );
    }
}
