//! Checks of values from outside the program (decision files, logs, a
//! robot's messages): every robot and person index within the problem's
//! tables, every per-robot vector as long as the robot table, distances
//! finite. Bodies, models and `observe` then index without fear.

use crate::map::Map;
use crate::types::{Command, Observation, Person, Robot, State, Task};
use opmodel::check::index;
use opmodel::Invalid;

fn robot(map: &Map, field: &str, r: Robot) -> Result<(), Invalid> {
    index(field, r.0 as usize, map.robots.len(), "robot")
}

fn person(map: &Map, field: &str, p: Person) -> Result<(), Invalid> {
    index(field, p.0 as usize, map.persons.len(), "person")
}

/// A state whose tables fit the map.
pub fn state(map: &Map, s: &State) -> Result<(), Invalid> {
    let (robots, persons) = (map.robots.len(), map.persons.len());
    for (field, len, want) in [
        ("loc", s.loc.len(), robots),
        ("medicine", s.medicine.len(), robots),
        ("robot_status", s.robot_status.len(), robots),
        ("altitude", s.altitude.len(), robots),
        ("image", s.image.len(), robots),
        ("person_status", s.person_status.len(), persons),
        ("person_real", s.person_real.len(), persons),
    ] {
        if len != want {
            return Err(Invalid::new(field, format!("{len} entries for {want}")));
        }
    }
    for (field, table) in [("loc_status", &s.loc_status), ("loc_real", &s.loc_real)] {
        if table.windows(2).any(|w| w[0].0 >= w[1].0) {
            return Err(Invalid::new(field, "not sorted by location, or a location twice"));
        }
    }
    for (i, img) in s.image.iter().enumerate() {
        if let Some(p) = img.and_then(|i| i.person) {
            person(map, &format!("image[{i}].person"), p)?;
        }
    }
    if let Some(r) = s.new_robot {
        robot(map, "new_robot", r)?;
    }
    Ok(())
}

/// A task naming robots and persons of the map.
pub fn task(map: &Map, t: &Task) -> Result<(), Invalid> {
    match *t {
        Task::MoveTo { robot: r, .. }
        | Task::GetSupplies { robot: r }
        | Task::Survey { robot: r, .. }
        | Task::AdjustAltitude { robot: r } => robot(map, "robot", r),
        Task::Rescue { robot: r, person: p } | Task::HelpPerson { robot: r, person: p } => {
            robot(map, "robot", r)?;
            person(map, "person", p)
        }
        Task::GetRobot => Ok(()),
    }
}

/// A command naming robots and persons of the map, with a finite distance.
pub fn command(map: &Map, c: &Command) -> Result<(), Invalid> {
    match *c {
        Command::Fail => Ok(()),
        Command::DeadEnd { person: p } => person(map, "person", p),
        Command::MoveEuclidean { robot: r, dist, .. }
        | Command::MoveCurved { robot: r, dist, .. }
        | Command::MoveManhattan { robot: r, dist, .. } => {
            robot(map, "robot", r)?;
            opmodel::check::within_range("dist", dist, 0.0, f64::MAX).map(|_| ())
        }
        Command::InspectPerson { robot: r, person: p }
        | Command::GiveSupportToPerson { robot: r, person: p } => {
            robot(map, "robot", r)?;
            person(map, "person", p)
        }
        Command::Fly { robot: r, .. }
        | Command::InspectLocation { robot: r, .. }
        | Command::ClearLocation { robot: r, .. }
        | Command::ReplenishSupplies { robot: r }
        | Command::CaptureImage { robot: r, .. }
        | Command::ChangeAltitude { robot: r, .. } => robot(map, "robot", r),
        Command::Transfer { from, to } => {
            robot(map, "from", from)?;
            robot(map, "to", to)
        }
    }
}

/// An observation naming robots and persons of the map.
pub fn observation(map: &Map, o: &Observation) -> Result<(), Invalid> {
    match *o {
        Observation::RobotAt { robot: r, .. }
        | Observation::Medicine { robot: r, .. }
        | Observation::Altitude { robot: r, .. } => robot(map, "robot", r),
        Observation::Image { robot: r, image } => {
            robot(map, "robot", r)?;
            match image.person {
                Some(p) => person(map, "image.person", p),
                None => Ok(()),
            }
        }
        Observation::PersonStatus { person: p, .. } | Observation::PersonReal { person: p, .. } => {
            person(map, "person", p)
        }
        Observation::LocStatus { .. } | Observation::LocReal { .. } => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::map::{PersonInfo, RobotInfo};
    use crate::types::{Loc, RobotKind};

    #[test]
    fn ids_outside_the_map_are_named() {
        let map = Map {
            robots: vec![RobotInfo { name: "w1".into(), kind: RobotKind::Wheeled }],
            persons: vec![PersonInfo { name: "p1".into(), at: Some(Loc(2, 2)) }],
            ..Map::default()
        };
        assert!(task(&map, &Task::Rescue { robot: Robot(0), person: Person(0) }).is_ok());
        let e = task(&map, &Task::Rescue { robot: Robot(0), person: Person(3) }).unwrap_err();
        assert_eq!(e.field, "person");
        let e = command(&map, &Command::Transfer { from: Robot(0), to: Robot(1) }).unwrap_err();
        assert_eq!(e.field, "to");
        let bad =
            Command::MoveCurved { robot: Robot(0), from: Loc(0, 0), to: Loc(1, 1), dist: f64::NAN };
        assert_eq!(command(&map, &bad).unwrap_err().field, "dist");
        let e =
            observation(&map, &Observation::Medicine { robot: Robot(9), units: 1 }).unwrap_err();
        assert_eq!(e.field, "robot");
    }
}
