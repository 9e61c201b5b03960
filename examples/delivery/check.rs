//! The delivery domain's checks of data from outside (the `check_*` hooks
//! of [`opmodel::Domain`]): what a decision file, a log or a robot's message
//! may say. Rooms, doors, docks and parcels are enums, so no id can be out
//! of range; what can be wrong is a number (a battery charge of 150%, a
//! reward of NaN) or facts that contradict each other (docked at a dock in
//! another room, one parcel listed twice, two carried at once, a route that
//! does not lead where its task goes).

use opmodel::check::within_range;
use opmodel::{Domain, Invalid, MethodId};

use super::{Delivery, Door, Observation, Package, Params, Place, State, Task};

/// Most a parcel may be worth (the default letter is worth 10).
pub const MAX_PARCEL_REWARD: f64 = 1e6;

/// [`Domain::check_state`].
pub(crate) fn state(s: &State) -> Result<(), Invalid> {
    within_range("battery", s.battery, 0.0, 100.0)?;
    if let Some(dock) = s.docked {
        if dock.room() != s.robot {
            return Err(Invalid::new(
                "docked",
                format!(
                    "at the {dock:?} (in the {:?}), but the robot is in the {:?}",
                    dock.room(),
                    s.robot
                ),
            ));
        }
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
        within_range(format!("parcels[{i}].reward"), p.reward, 0.0, MAX_PARCEL_REWARD)?;
    }
    Ok(())
}

/// [`Domain::check_params`]: `via` takes a route that leads to its task's
/// room, `charge_at` a dock, the rest nothing.
pub(crate) fn params(d: &Delivery, t: &Task, m: MethodId, p: &Params) -> Result<(), Invalid> {
    let name = d.method(m).map_or("", |m| m.name());
    match (name, t, p) {
        ("via", Task::GoTo(to), Params::Route(route)) => route_to(*to, route),
        ("charge_at", _, Params::Charger(_)) => Ok(()),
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
fn route_to(to: super::Room, route: &[Door]) -> Result<(), Invalid> {
    if route.is_empty() {
        return Err(Invalid::new("Route", "a route goes through at least one door"));
    }
    // Walk it backwards from where it must end.
    let mut room = to;
    for (i, door) in route.iter().enumerate().rev() {
        if route[..i].contains(door) {
            return Err(Invalid::new(format!("Route[{i}]"), format!("the {door:?} door twice")));
        }
        room = door.other_side(room).ok_or_else(|| {
            Invalid::new(
                format!("Route[{i}]"),
                format!("the {door:?} door does not lead on to the {room:?} (the route must end in the {to:?})"),
            )
        })?;
    }
    Ok(())
}

/// [`Domain::check_observation`].
pub(crate) fn observation(o: &Observation) -> Result<(), Invalid> {
    match *o {
        Observation::Battery(b) => within_range("Battery", b, 0.0, 100.0).map(|_| ()),
        _ => Ok(()),
    }
}
