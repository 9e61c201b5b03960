//! The delivery robot's world: the building (rooms, doors, docks, parcels and
//! the routes between rooms), the utility the planner maximises and the
//! default scenario. Parts 1 and 7 of the walk-through in `domain.rs`.

use opmodel::{Decay, Seconds, Utility};
use serde::{Deserialize, Serialize};

use super::{DoorState, Parcel, Place, State};

// ---------------------------------------------------------------------------
// 1. The building
// ---------------------------------------------------------------------------

/// A room of the building.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Room {
    /// Where parcels arrive; has a charging dock.
    Mailroom,
    /// The entrance hall, with the reception desk.
    Lobby,
    /// A long corridor along the back; has a charging dock.
    Corridor,
    /// A laboratory between the lobby and the office.
    Lab,
    /// Where most parcels go.
    Office,
}

impl Room {
    /// The charging dock in this room, if there is one.
    pub fn charger(self) -> Option<Charger> {
        Charger::ALL.into_iter().find(|c| c.room() == self)
    }
}

/// Where a parcel may be left when its recipient cannot be reached: a human
/// at the desk takes it from there (for a share of the reward).
pub const RECEPTION: Room = Room::Lobby;

/// A door between two rooms. The robot can drive through it both ways.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Door {
    /// Mailroom - Office: the short way, but usually locked after hours.
    Shortcut,
    /// Mailroom - Lobby.
    MailroomLobby,
    /// Lobby - Corridor.
    LobbyCorridor,
    /// Corridor - Office.
    CorridorOffice,
    /// Lobby - Lab, with a key-card reader.
    LobbyLab,
    /// Lab - Office.
    LabOffice,
}

/// The fixed geometry of a door.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct DoorSpec {
    /// The two rooms it joins.
    pub rooms: (Room, Room),
    /// Nominal driving time from one room to the other, through the door.
    pub seconds: f64,
    /// Whether a key-card reader can unlock it.
    pub card_reader: bool,
}

impl Door {
    /// Number of doors (the length of per-door tables).
    pub const COUNT: usize = 6;

    /// Every door, in index order.
    pub const ALL: [Door; Door::COUNT] = [
        Door::Shortcut,
        Door::MailroomLobby,
        Door::LobbyCorridor,
        Door::CorridorOffice,
        Door::LobbyLab,
        Door::LabOffice,
    ];

    /// The door's index in per-door tables.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Its geometry.
    pub fn spec(self) -> DoorSpec {
        use Room::*;
        let (rooms, seconds, card_reader) = match self {
            Door::Shortcut => ((Mailroom, Office), 20.0, false),
            Door::MailroomLobby => ((Mailroom, Lobby), 10.0, false),
            Door::LobbyCorridor => ((Lobby, Corridor), 10.0, false),
            Door::CorridorOffice => ((Corridor, Office), 15.0, false),
            Door::LobbyLab => ((Lobby, Lab), 10.0, true),
            Door::LabOffice => ((Lab, Office), 20.0, false),
        };
        DoorSpec { rooms, seconds, card_reader }
    }

    /// The room on the other side of the door, seen from `room` (`None`
    /// when the door is not in `room`).
    pub fn other_side(self, room: Room) -> Option<Room> {
        match self.spec().rooms {
            (a, b) if a == room => Some(b),
            (a, b) if b == room => Some(a),
            _ => None,
        }
    }
}

/// A charging dock.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Charger {
    /// The dock in the mailroom.
    MailroomDock,
    /// The dock in the corridor.
    CorridorDock,
}

impl Charger {
    /// Every dock.
    pub const ALL: [Charger; 2] = [Charger::MailroomDock, Charger::CorridorDock];

    /// The room it stands in.
    pub fn room(self) -> Room {
        match self {
            Charger::MailroomDock => Room::Mailroom,
            Charger::CorridorDock => Room::Corridor,
        }
    }
}

/// A parcel's identity.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub enum Package {
    /// A signed contract.
    Letter,
    /// A toner cartridge.
    Toner,
}

/// A route: the doors to drive through, in order.
pub type Route = Vec<Door>;

/// Every simple route (no room visited twice) from `from` to `to`, shortest
/// nominal driving time first; ties keep the order of [`Door::ALL`]. This is
/// the order in which the `via` instances are enumerated, so the "first
/// instance" a naive actor would take is the shortest route.
pub fn routes(from: Room, to: Room) -> Vec<Route> {
    fn walk(at: Room, to: Room, seen: &mut Vec<Room>, path: &mut Route, out: &mut Vec<Route>) {
        if at == to {
            out.push(path.clone());
            return;
        }
        for door in Door::ALL {
            let Some(next) = door.other_side(at) else { continue };
            if seen.contains(&next) {
                continue;
            }
            seen.push(next);
            path.push(door);
            walk(next, to, seen, path, out);
            path.pop();
            seen.pop();
        }
    }
    let mut out = Vec::new();
    if from != to {
        walk(from, to, &mut vec![from], &mut Vec::new(), &mut out);
    }
    // A stable sort keeps the DFS order between routes of equal length.
    out.sort_by(|a, b| route_seconds(a).total_cmp(&route_seconds(b)));
    out
}

/// Nominal driving time along a route.
pub fn route_seconds(route: &[Door]) -> f64 {
    route.iter().map(|d| d.spec().seconds).sum()
}

// ---------------------------------------------------------------------------
// 7. Utility and scenario
// ---------------------------------------------------------------------------

/// The decay constants of the utility (see [`utility`]).
pub const DECAY: Decay = Decay { c1: 0.2, c2: 0.8, k: 0.02, eta: Seconds(600.0) };

/// The utility the planner maximises: the paper's time-decayed reward (Eq. 1),
/// `sum R(p) * (0.2 + 0.8 * exp(-0.02 * t))` over the parcels put down by
/// time `t`, nothing after a 10-minute limit, and a failed run keeps what it
/// delivered before failing.
///
/// Why not efficiency (1 / total time)? Efficiency scores a run that
/// succeeds, and only by its speed: it cannot tell a parcel at the recipient
/// from one left at reception, and a failure scores 0 however much was
/// delivered. Here what matters is that the parcel gets there, soon: 80% of
/// its value halves every ~35 s, 20% is kept however late (a late contract
/// is still a contract).
pub fn utility() -> Utility {
    Utility::decayed(DECAY).expect("the decay constants are valid")
}

/// The default scenario: the robot stands in the mailroom (undocked) with
/// 45% charge; the signed contract (reward 10) waits there and must go to
/// the office; no door has been seen yet.
pub fn scenario() -> State {
    State {
        robot: Room::Mailroom,
        battery: 45.0,
        docked: None,
        doors: [DoorState::Unknown; Door::COUNT],
        parcels: vec![Parcel {
            package: Package::Letter,
            at: Place::In(Room::Mailroom),
            destination: Room::Office,
            reward: 10.0,
        }],
    }
}
