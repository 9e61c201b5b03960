//! What each command does to the state: one function that the planner's
//! model and the simulated world both run (in the reference, acting and
//! planning run the same command functions). Chance enters only through
//! `sense`, the reference's `env.Sense(cmd)`: the caller draws from its own
//! generator.

use crate::map::Map;
use crate::types::{
    assign, lookup, Altitude, Camera, Command, Image, Loc, LocStatus, PersonStatus, State, Weather,
};

/// The reference's `commandProb`: the chance that `Sense` reports success.
/// Only moves, `fly` and `changeAltitude` ask; the table's other entries
/// (inspecting, clearing, giving support) are never read by the reference's
/// commands, which always succeed there, and so they do here.
pub fn success_probability(command: &Command) -> Option<f64> {
    match command {
        Command::MoveEuclidean { .. }
        | Command::MoveCurved { .. }
        | Command::MoveManhattan { .. } => Some(0.95),
        Command::Fly { .. } => Some(0.9),
        Command::ChangeAltitude { .. } => Some(0.8),
        _ => None,
    }
}

/// The reference's tolerance in its obstacle tests.
const EPS: f64 = 0.0001;

/// Whether an obstacle blocks the straight path (`moveEuclidean`'s test,
/// as the reference writes it: an obstacle in the bounding box on the same
/// vertical as the start, or on the line's slope).
fn blocks_straight(map: &Map, from: Loc, to: Loc) -> bool {
    let (x1, y1, x2, y2) = (from.0 as f64, from.1 as f64, to.0 as f64, to.1 as f64);
    let (xlow, xhigh, ylow, yhigh) = (x1.min(x2), x1.max(x2), y1.min(y2), y1.max(y2));
    map.obstacles.iter().any(|o| {
        let (ox, oy) = (o.0, o.1);
        if ox >= xlow && ox <= xhigh && oy >= ylow && oy <= yhigh {
            if ox == x1 || x2 == x1 {
                return true;
            }
            let slope_o = (oy - y1) / (ox - x1);
            let slope = (y2 - y1) / (x2 - x1);
            return (slope_o - slope).abs() <= EPS;
        }
        false
    })
}

/// Whether an obstacle lies on the circle through both ends, centred
/// between them (`moveCurved`'s test).
fn blocks_curved(map: &Map, from: Loc, to: Loc) -> bool {
    let cx = (from.0 + to.0) as f64 / 2.0;
    let cy = (from.1 + to.1) as f64 / 2.0;
    let (x2, y2) = (to.0 as f64, to.1 as f64);
    let r2 = (x2 - cx) * (x2 - cx) + (y2 - cy) * (y2 - cy);
    map.obstacles.iter().any(|o| {
        let (ox, oy) = (o.0, o.1);
        let ro = (ox - cx) * (ox - cx) + (oy - cy) * (oy - cy);
        (r2 - ro).abs() <= EPS
    })
}

/// Whether an obstacle lies on the row of the start within the x range, or
/// on the column of the end within the y range (`moveManhattan`'s test).
fn blocks_manhattan(map: &Map, from: Loc, to: Loc) -> bool {
    let (x1, y1, x2, y2) = (from.0 as f64, from.1 as f64, to.0 as f64, to.1 as f64);
    let (xlow, xhigh, ylow, yhigh) = (x1.min(x2), x1.max(x2), y1.min(y2), y1.max(y2));
    map.obstacles.iter().any(|o| {
        let (ox, oy) = (o.0, o.1);
        ((oy - y1).abs() <= EPS && ox >= xlow && ox <= xhigh)
            || ((ox - x2).abs() <= EPS && oy >= ylow && oy <= yhigh)
    })
}

/// What the weather over `at` lets a camera see at an altitude (the
/// reference's `SenseImage`); a location without weather shows nothing
/// (the reference prints a warning and sees nothing).
pub fn visible(weather: Option<Weather>, camera: Camera, altitude: Option<Altitude>) -> bool {
    let low = altitude == Some(Altitude::Low);
    match weather {
        Some(Weather::Clear) => true,
        Some(Weather::Rainy) => camera == Camera::Bottom && low,
        Some(Weather::Foggy) => camera == Camera::Front && low,
        Some(Weather::DustStorm) => low,
        None => false,
    }
}

/// Run `command` on `state`: check it can run, ask `sense` for its outcome
/// where the reference's command asks its environment, apply the effects.
/// Returns whether it succeeded. `sense` gets the command and its chance of
/// success and answers whether it succeeded.
pub fn apply(
    map: &Map,
    command: &Command,
    state: &mut State,
    sense: &mut dyn FnMut(&Command, f64) -> bool,
) -> bool {
    let mut ask = |c: &Command| success_probability(c).is_some_and(|p| sense(c, p));
    match *command {
        Command::Fail => false,
        Command::DeadEnd { person } => {
            state.person_status[person.0 as usize] = PersonStatus::Dead;
            state.person_real[person.0 as usize] = PersonStatus::Dead;
            false
        }
        Command::MoveEuclidean { robot, from, to, .. }
        | Command::MoveCurved { robot, from, to, .. }
        | Command::MoveManhattan { robot, from, to, .. } => {
            let blocked = match command {
                Command::MoveEuclidean { .. } => blocks_straight(map, from, to),
                Command::MoveCurved { .. } => blocks_curved(map, from, to),
                _ => blocks_manhattan(map, from, to),
            };
            if blocked {
                return false;
            }
            drive(state, robot.0 as usize, from, to, || ask(command))
        }
        Command::Fly { robot, from, to } => {
            drive(state, robot.0 as usize, from, to, || ask(command))
        }
        Command::InspectPerson { person, .. } => {
            let p = person.0 as usize;
            state.person_status[p] = state.person_real[p];
            true
        }
        Command::GiveSupportToPerson { person, .. } => {
            let p = person.0 as usize;
            if state.person_status[p] == PersonStatus::Dead {
                return false;
            }
            state.person_status[p] = PersonStatus::Ok;
            state.person_real[p] = PersonStatus::Ok;
            true
        }
        Command::InspectLocation { at, .. } => {
            // A location without a real condition: the reference fails with
            // a KeyError; here it is seen as clear (no converted problem
            // reaches it).
            let real = lookup(&state.loc_real, at).unwrap_or(LocStatus::Clear);
            assign(&mut state.loc_status, at, real);
            true
        }
        Command::ClearLocation { at, .. } => {
            assign(&mut state.loc_status, at, LocStatus::Clear);
            assign(&mut state.loc_real, at, LocStatus::Clear);
            true
        }
        Command::ReplenishSupplies { robot } => {
            let r = robot.0 as usize;
            if state.loc[r] != Loc::BASE {
                return false;
            }
            state.medicine[r] = 5;
            true
        }
        Command::Transfer { from, to } => {
            let (a, b) = (from.0 as usize, to.0 as usize);
            if state.loc[a] != state.loc[b] || state.medicine[a] == 0 {
                return false;
            }
            state.medicine[b] += 1;
            state.medicine[a] -= 1;
            true
        }
        Command::CaptureImage { robot, camera, at } => {
            let r = robot.0 as usize;
            let mut image = Image::default();
            if visible(map.weather_at(at), camera, state.altitude[r]) {
                image.loc = Some(at);
                image.person = map.real_person_at(at);
            }
            state.image[r] = Some(image);
            true
        }
        Command::ChangeAltitude { robot, to } => {
            let r = robot.0 as usize;
            if state.altitude[r] == Some(to) {
                return true;
            }
            if ask(command) {
                state.altitude[r] = Some(to);
                true
            } else {
                false
            }
        }
    }
}

/// A move or flight of robot `r` from `from` to `to`: done already if they
/// are one place; fails if the robot is elsewhere; else as `sense` says.
fn drive(state: &mut State, r: usize, from: Loc, to: Loc, sense: impl FnOnce() -> bool) -> bool {
    if from == to {
        return true;
    }
    if state.loc[r] != from {
        return false;
    }
    if sense() {
        state.loc[r] = to;
        true
    } else {
        false
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::types::Point;

    fn map(obstacles: Vec<Loc>) -> Map {
        Map {
            obstacles: obstacles.iter().map(|l| Point(l.0 as f64, l.1 as f64)).collect(),
            ..Map::default()
        }
    }

    #[test]
    fn obstacles_block_the_paths_the_reference_tests_for() {
        // On the straight line from (0,0) to (4,4): (2,2) blocks, (2,3) not.
        assert!(blocks_straight(&map(vec![Loc(2, 2)]), Loc(0, 0), Loc(4, 4)));
        assert!(!blocks_straight(&map(vec![Loc(2, 3)]), Loc(0, 0), Loc(4, 4)));
        // A vertical path is blocked by anything in its (thin) box.
        assert!(blocks_straight(&map(vec![Loc(0, 2)]), Loc(0, 0), Loc(0, 4)));
        // The circle over (0,0)-(4,0) has centre (2,0), radius 2: (2,2) is on it.
        assert!(blocks_curved(&map(vec![Loc(2, 2)]), Loc(0, 0), Loc(4, 0)));
        assert!(!blocks_curved(&map(vec![Loc(2, 1)]), Loc(0, 0), Loc(4, 0)));
        // Manhattan: along y = 0 to x = 4, then up x = 4.
        assert!(blocks_manhattan(&map(vec![Loc(3, 0)]), Loc(0, 0), Loc(4, 4)));
        assert!(blocks_manhattan(&map(vec![Loc(4, 2)]), Loc(0, 0), Loc(4, 4)));
        assert!(!blocks_manhattan(&map(vec![Loc(0, 2)]), Loc(0, 0), Loc(4, 4)));
    }

    #[test]
    fn the_weather_decides_what_each_camera_sees() {
        use Altitude::*;
        use Camera::*;
        assert!(visible(Some(Weather::Clear), Front, Some(High)));
        assert!(visible(Some(Weather::Rainy), Bottom, Some(Low)));
        assert!(!visible(Some(Weather::Rainy), Front, Some(Low)));
        assert!(visible(Some(Weather::Foggy), Front, Some(Low)));
        assert!(!visible(Some(Weather::Foggy), Front, Some(High)));
        assert!(visible(Some(Weather::DustStorm), Bottom, Some(Low)));
        assert!(!visible(Some(Weather::DustStorm), Bottom, Some(High)));
        assert!(!visible(None, Front, Some(Low)));
    }
}
