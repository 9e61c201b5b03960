//! The delivery domain's checks of data from outside (the `check_*` hooks
//! of [`opmodel::Domain`]): what a decision file, a log or a robot's message
//! may say. Rooms are an enum, so an unknown room name is refused when it is
//! read; doors, docks and parcels are names, checked here against the
//! domain's [`Map`] (and rooms against the rooms it has). What else can be
//! wrong is a number (a battery charge of 150%, a reward of NaN) or facts
//! that contradict each other (docked at a dock in another room, one parcel
//! listed twice, two carried at once, a route that does not lead where its
//! task goes).

use opmodel::check::{probability, within_range};
use opmodel::{Domain, Invalid, MethodId};

use super::{
    Charger, Command, Delivery, Door, Map, Observation, Package, Params, Place, Room, State, Task,
    MAX_ROUTES,
};

/// Most a parcel may be worth (the default letter is worth 10).
pub const MAX_PARCEL_REWARD: f64 = 1e6;

/// `room` is one of the map's.
fn room(map: &Map, field: impl Into<String>, room: Room) -> Result<(), Invalid> {
    if map.has_room(room) {
        return Ok(());
    }
    Err(Invalid::new(field, format!("the building has no {room:?}")))
}

/// `door` is on the map.
fn door(map: &Map, field: impl Into<String>, door: Door) -> Result<(), Invalid> {
    if map.door(door).is_some() {
        return Ok(());
    }
    Err(Invalid::new(field, format!("the building has no door `{door:?}`")))
}

/// `dock` is on the map.
fn dock(map: &Map, field: impl Into<String>, dock: Charger) -> Result<(), Invalid> {
    if map.dock_room(dock).is_some() {
        return Ok(());
    }
    Err(Invalid::new(field, format!("the building has no dock `{dock:?}`")))
}

/// A place of the map.
fn place(map: &Map, field: impl Into<String>, at: Place) -> Result<(), Invalid> {
    match at {
        Place::In(r) => room(map, field, r),
        Place::Carried => Ok(()),
    }
}

/// Longest nominal drive through one door, in seconds.
pub const MAX_DOOR_S: f64 = 3600.0;

/// A building that the domain can work in: rooms listed once, the
/// reception one of them; doors with unique names between two different
/// rooms of the map, positive driving times and probabilities for odds; at
/// least one dock, in a room of the map; every room reachable from every
/// other, by at most [`MAX_ROUTES`] simple routes between any two.
pub fn map(map: &Map) -> Result<(), Invalid> {
    if map.rooms.len() < 2 {
        return Err(Invalid::new("rooms", "a building has at least two rooms"));
    }
    for (i, r) in map.rooms.iter().enumerate() {
        if map.rooms[..i].contains(r) {
            return Err(Invalid::new(format!("rooms[{i}]"), format!("the {r:?} twice")));
        }
    }
    room(map, "reception", map.reception)?;
    for (i, d) in map.doors.iter().enumerate() {
        let at = |f: &str| format!("doors[{i}].{f}");
        if map.doors[..i].iter().any(|e| e.name == d.name) {
            return Err(Invalid::new(at("name"), format!("`{:?}` twice", d.name)));
        }
        room(map, format!("{}[0]", at("rooms")), d.rooms.0)?;
        room(map, format!("{}[1]", at("rooms")), d.rooms.1)?;
        if d.rooms.0 == d.rooms.1 {
            return Err(Invalid::new(at("rooms"), "a door joins two different rooms"));
        }
        within_range(at("seconds"), d.seconds, 0.1, MAX_DOOR_S)?;
        probability(at("p_locked"), d.p_locked)?;
        probability(at("p_unlock"), d.p_unlock)?;
    }
    if map.docks.is_empty() {
        return Err(Invalid::new("docks", "a building has at least one dock"));
    }
    for (i, d) in map.docks.iter().enumerate() {
        if map.docks[..i].iter().any(|e| e.name == d.name) {
            return Err(Invalid::new(format!("docks[{i}].name"), format!("`{:?}` twice", d.name)));
        }
        room(map, format!("docks[{i}].room"), d.room)?;
    }
    for &a in &map.rooms {
        for &b in map.rooms.iter().filter(|&&b| b > a) {
            let n = count_routes(map, a, b, MAX_ROUTES + 1);
            if n == 0 {
                return Err(Invalid::new("doors", format!("no way from the {a:?} to the {b:?}")));
            }
            if n > MAX_ROUTES {
                return Err(Invalid::new(
                    "doors",
                    format!("more than {MAX_ROUTES} routes from the {a:?} to the {b:?}"),
                ));
            }
        }
    }
    Ok(())
}

/// The number of simple routes from `from` to `to`, counting up to `stop`.
pub fn count_routes(map: &Map, from: Room, to: Room, stop: usize) -> usize {
    fn walk(map: &Map, at: Room, to: Room, seen: &mut Vec<Room>, n: &mut usize, stop: usize) {
        if at == to {
            *n += 1;
            return;
        }
        for d in &map.doors {
            if *n >= stop {
                return;
            }
            let Some(next) = d.other_side(at).filter(|r| !seen.contains(r)) else { continue };
            seen.push(next);
            walk(map, next, to, seen, n, stop);
            seen.pop();
        }
    }
    let mut n = 0;
    walk(map, from, to, &mut vec![from], &mut n, stop);
    n
}

/// [`Domain::check_state`].
pub(crate) fn state(map: &Map, s: &State) -> Result<(), Invalid> {
    room(map, "robot", s.robot)?;
    within_range("battery", s.battery, 0.0, 100.0)?;
    if let Some(d) = s.docked {
        let Some(at) = map.dock_room(d) else {
            return Err(Invalid::new("docked", format!("the building has no dock `{d:?}`")));
        };
        if at != s.robot {
            return Err(Invalid::new(
                "docked",
                format!("at the {d:?} (in the {at:?}), but the robot is in the {:?}", s.robot),
            ));
        }
    }
    if s.doors.len() != map.doors.len() {
        return Err(Invalid::new(
            "doors",
            format!("{} door states for the building's {} doors", s.doors.len(), map.doors.len()),
        ));
    }
    let mut seen: Vec<Package> = Vec::new();
    let mut carried = false;
    for (i, p) in s.parcels.iter().enumerate() {
        if seen.contains(&p.package) {
            return Err(Invalid::new(
                format!("parcels[{i}].package"),
                format!("the {:?} is listed twice", p.package),
            ));
        }
        seen.push(p.package);
        if p.at == Place::Carried {
            if carried {
                return Err(Invalid::new(
                    format!("parcels[{i}].at"),
                    "a second parcel carried: the robot carries one at a time",
                ));
            }
            carried = true;
        }
        place(map, format!("parcels[{i}].at"), p.at)?;
        room(map, format!("parcels[{i}].destination"), p.destination)?;
        within_range(format!("parcels[{i}].reward"), p.reward, 0.0, MAX_PARCEL_REWARD)?;
    }
    Ok(())
}

/// [`Domain::check_task`]: rooms and doors of the map (a `Deliver` of a
/// parcel the state does not have is a task without methods, not an error).
pub(crate) fn task(map: &Map, t: &Task) -> Result<(), Invalid> {
    match *t {
        Task::GoTo(r) => room(map, "GoTo", r),
        Task::Pass(d) => door(map, "Pass", d),
        Task::Deliver(_) | Task::Recharge => Ok(()),
    }
}

/// [`Domain::check_command`]: doors and docks of the map.
pub(crate) fn command(map: &Map, c: &Command) -> Result<(), Invalid> {
    match *c {
        Command::Move(d) => door(map, "Move", d),
        Command::Unlock(d) => door(map, "Unlock", d),
        Command::Dock(d) => dock(map, "Dock", d),
        Command::Charge(d) => dock(map, "Charge", d),
        Command::Pick(_) | Command::Drop(_) => Ok(()),
    }
}

/// [`Domain::check_params`]: `via` takes a route that leads to its task's
/// room, `charge_at` a dock, the rest nothing.
pub(crate) fn params(d: &Delivery, t: &Task, m: MethodId, p: &Params) -> Result<(), Invalid> {
    let name = d.method(m).map_or("", |m| m.name());
    match (name, t, p) {
        ("via", Task::GoTo(to), Params::Route(route)) => route_to(d.map(), *to, route),
        ("charge_at", _, Params::Charger(c)) => dock(d.map(), "Charger", *c),
        ("via" | "charge_at", _, _) => {
            Err(Invalid::new("", format!("method `{name}` does not take {p:?}")))
        }
        (_, _, Params::None) => Ok(()),
        (_, _, _) => {
            Err(Invalid::new("", format!("method `{name}` takes no parameters, got {p:?}")))
        }
    }
}

/// A route (no door twice, each door joined to the next) that ends in `to`.
fn route_to(map: &Map, to: Room, route: &[Door]) -> Result<(), Invalid> {
    if route.is_empty() {
        return Err(Invalid::new("Route", "a route goes through at least one door"));
    }
    // Walk it backwards from where it must end.
    let mut room = to;
    for (i, door) in route.iter().enumerate().rev() {
        if route[..i].contains(door) {
            return Err(Invalid::new(format!("Route[{i}]"), format!("the {door:?} door twice")));
        }
        room = map.other_side(*door, room).ok_or_else(|| {
            Invalid::new(
                format!("Route[{i}]"),
                format!("the {door:?} door does not lead on to the {room:?} (the route must end in the {to:?})"),
            )
        })?;
    }
    Ok(())
}

/// [`Domain::check_observation`].
pub(crate) fn observation(map: &Map, o: &Observation) -> Result<(), Invalid> {
    match *o {
        Observation::Battery(b) => within_range("Battery", b, 0.0, 100.0).map(|_| ()),
        Observation::RobotIn(r) => room(map, "RobotIn", r),
        Observation::Docked(Some(d)) => dock(map, "Docked", d),
        Observation::Docked(None) => Ok(()),
        Observation::Door(d, _) => door(map, "Door[0]", d),
        Observation::Parcel(_, at) => place(map, "Parcel[1]", at),
    }
}
