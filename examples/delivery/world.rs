//! The delivery robot's world: the names of rooms, doors, docks and parcels,
//! the building as data ([`Map`]: which rooms it has, the doors between
//! them, the docks, the reception desk), the utility the planner maximises
//! and the default scenario. Parts 1 and 7 of the walk-through in
//! `domain.rs`.

use std::fmt;

use opmodel::{Decay, Seconds, Utility};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

use super::{DoorState, Parcel, Place, State};

// ---------------------------------------------------------------------------
// 1. The building
// ---------------------------------------------------------------------------

/// A room. Rooms come from this fixed list (so a file or a robot's report
/// naming a room no building has is refused when it is read); which of
/// them a building has, and how they connect, is its [`Map`].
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
    /// A room of generated buildings.
    Archive,
    /// A room of generated buildings.
    Kitchen,
    /// A room of generated buildings.
    Library,
    /// A room of generated buildings.
    Workshop,
    /// A room of generated buildings.
    Storeroom,
}

impl Room {
    /// Every room name, in declaration order.
    pub const ALL: [Room; 10] = [
        Room::Mailroom,
        Room::Lobby,
        Room::Corridor,
        Room::Lab,
        Room::Office,
        Room::Archive,
        Room::Kitchen,
        Room::Library,
        Room::Workshop,
        Room::Storeroom,
    ];
}

/// A short name: 1 to [`Name::MAX`] ASCII letters, digits or `_`, stored
/// inline so that the ids holding one stay `Copy`. It reads and writes as a
/// plain string and prints bare (`Shortcut`), as an enum variant would.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct Name {
    len: u8,
    // Zero after `len`, so that the derived `Eq` and `Hash` compare names.
    bytes: [u8; Name::MAX],
}

impl Name {
    /// Longest name, in bytes.
    pub const MAX: usize = 23;

    /// `s` as a name, or why it is not one.
    pub const fn parse(s: &str) -> Result<Name, &'static str> {
        let b = s.as_bytes();
        if b.is_empty() {
            return Err("a name is not empty");
        }
        if b.len() > Name::MAX {
            return Err("a name has at most 23 characters");
        }
        let mut bytes = [0u8; Name::MAX];
        let mut i = 0;
        while i < b.len() {
            if !(b[i].is_ascii_alphanumeric() || b[i] == b'_') {
                return Err("a name has only ASCII letters, digits and `_`");
            }
            bytes[i] = b[i];
            i += 1;
        }
        Ok(Name { len: b.len() as u8, bytes })
    }

    /// `s` as a name, for constants (a bad one fails the build).
    pub const fn new(s: &str) -> Name {
        match Name::parse(s) {
            Ok(n) => n,
            Err(why) => panic!("{}", why),
        }
    }

    /// The name as text.
    pub fn as_str(&self) -> &str {
        // `parse` admits ASCII only, so the bytes are UTF-8.
        std::str::from_utf8(&self.bytes[..usize::from(self.len)]).unwrap_or_default()
    }
}

impl fmt::Debug for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl PartialOrd for Name {
    fn partial_cmp(&self, other: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Name {
    fn cmp(&self, other: &Self) -> std::cmp::Ordering {
        self.as_str().cmp(other.as_str())
    }
}

impl Serialize for Name {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for Name {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Name, D::Error> {
        struct Visitor;
        impl serde::de::Visitor<'_> for Visitor {
            type Value = Name;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                write!(f, "a name of 1 to {} ASCII letters, digits or `_`", Name::MAX)
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<Name, E> {
                Name::parse(v).map_err(|why| E::custom(format!("`{v}`: {why}")))
            }
        }
        d.deserialize_str(Visitor)
    }
}

/// An id that is a [`Name`] given by the map or the scenario.
macro_rules! named {
    ($(#[$doc:meta])* $T:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
        #[serde(transparent)]
        pub struct $T(pub Name);

        impl $T {
            /// The id called `name` (for constants: a bad name fails the build).
            pub const fn named(name: &str) -> $T {
                $T(Name::new(name))
            }
        }

        impl fmt::Debug for $T {
            fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                fmt::Debug::fmt(&self.0, f)
            }
        }
    };
}

named! {
    /// A door between two rooms, by the name its [`Map`] gives it. The robot
    /// can drive through it both ways.
    Door
}
named! {
    /// A charging dock, by the name its [`Map`] gives it.
    Charger
}
named! {
    /// A parcel's identity, by the name its scenario gives it.
    Package
}

// The shipped building's names, spelt like the enum variants they were, so
// that code written for those (the tests, the bench, the ROS 2 robot) reads
// the same.
#[allow(non_upper_case_globals)]
impl Door {
    /// Mailroom - Office: the short way, but usually locked after hours.
    pub const Shortcut: Door = Door::named("Shortcut");
    /// Mailroom - Lobby.
    pub const MailroomLobby: Door = Door::named("MailroomLobby");
    /// Lobby - Corridor.
    pub const LobbyCorridor: Door = Door::named("LobbyCorridor");
    /// Corridor - Office.
    pub const CorridorOffice: Door = Door::named("CorridorOffice");
    /// Lobby - Lab, with a key-card reader.
    pub const LobbyLab: Door = Door::named("LobbyLab");
    /// Lab - Office.
    pub const LabOffice: Door = Door::named("LabOffice");
}

#[allow(non_upper_case_globals)]
impl Charger {
    /// The dock in the shipped building's mailroom.
    pub const MailroomDock: Charger = Charger::named("MailroomDock");
    /// The dock in the shipped building's corridor.
    pub const CorridorDock: Charger = Charger::named("CorridorDock");
}

#[allow(non_upper_case_globals)]
impl Package {
    /// A signed contract (the default scenario's parcel).
    pub const Letter: Package = Package::named("Letter");
    /// A toner cartridge.
    #[allow(dead_code)] // named by the tests, not by the example program
    pub const Toner: Package = Package::named("Toner");
}

/// A door of a map: where it is, how long it takes, and the expert's
/// estimates of how it behaves.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DoorSpec {
    /// Its name.
    pub name: Door,
    /// The two rooms it joins.
    pub rooms: (Room, Room),
    /// Nominal driving time from one room to the other, through the door.
    pub seconds: f64,
    /// Whether a key-card reader can unlock it.
    pub card_reader: bool,
    /// Estimated chance that it is locked when the robot first gets there.
    pub p_locked: f64,
    /// Estimated chance that its card reader (if any) accepts the card.
    pub p_unlock: f64,
}

impl DoorSpec {
    /// The room on the other side, seen from `room` (`None` when the door
    /// is not in `room`).
    pub fn other_side(&self, room: Room) -> Option<Room> {
        match self.rooms {
            (a, b) if a == room => Some(b),
            (a, b) if b == room => Some(a),
            _ => None,
        }
    }
}

/// A charging dock of a map.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dock {
    /// Its name.
    pub name: Charger,
    /// The room it stands in.
    pub room: Room,
}

/// The building: its rooms, the doors between them, the docks and the
/// reception desk. A map is data (a file can hold one, the generator draws
/// them); [`Map::shipped`] is the example's building. Its door order is the
/// order of per-door tables ([`State::doors`]) and of route enumeration.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Map {
    /// The rooms, each once.
    pub rooms: Vec<Room>,
    /// Where a parcel may be left when its recipient cannot be reached: a
    /// human at the desk takes it from there (for a share of the reward).
    pub reception: Room,
    /// The doors.
    pub doors: Vec<DoorSpec>,
    /// The charging docks.
    pub docks: Vec<Dock>,
}

/// A route: the doors to drive through, in order.
pub type Route = Vec<Door>;

/// Most simple routes a map may have between two rooms: each is a `via`
/// instance, so this bounds the planner's branching.
pub const MAX_ROUTES: usize = 16;

/// The reception desk of the shipped building.
pub const RECEPTION: Room = Room::Lobby;

impl Map {
    /// The example's building (the walk-through's drawing in `domain.rs`).
    pub fn shipped() -> Map {
        use Room::*;
        let door = |name, rooms, seconds, card_reader, p_locked, p_unlock| DoorSpec {
            name,
            rooms,
            seconds,
            card_reader,
            p_locked,
            p_unlock,
        };
        Map {
            rooms: vec![Mailroom, Lobby, Corridor, Lab, Office],
            reception: RECEPTION,
            doors: vec![
                // Locked after hours, mostly.
                door(Door::Shortcut, (Mailroom, Office), 20.0, false, 0.8, 0.0),
                door(Door::MailroomLobby, (Mailroom, Lobby), 10.0, false, 0.0, 0.0),
                door(Door::LobbyCorridor, (Lobby, Corridor), 10.0, false, 0.0, 0.0),
                // Hardly ever locked.
                door(Door::CorridorOffice, (Corridor, Office), 15.0, false, 0.05, 0.0),
                // The lab is kept locked; an old, fussy reader.
                door(Door::LobbyLab, (Lobby, Lab), 10.0, true, 0.6, 0.7),
                door(Door::LabOffice, (Lab, Office), 20.0, false, 0.0, 0.0),
            ],
            docks: vec![
                Dock { name: Charger::MailroomDock, room: Mailroom },
                Dock { name: Charger::CorridorDock, room: Corridor },
            ],
        }
    }

    /// Whether the building has `room`.
    pub fn has_room(&self, room: Room) -> bool {
        self.rooms.contains(&room)
    }

    /// The index of `door` in [`Map::doors`] (and in per-door tables).
    pub fn index(&self, door: Door) -> Option<usize> {
        self.doors.iter().position(|d| d.name == door)
    }

    /// The door called `door`.
    pub fn door(&self, door: Door) -> Option<&DoorSpec> {
        self.doors.iter().find(|d| d.name == door)
    }

    /// The door called `door`, to change it.
    #[allow(dead_code)] // used by the tests, not by the example program
    pub fn door_mut(&mut self, door: Door) -> Option<&mut DoorSpec> {
        self.doors.iter_mut().find(|d| d.name == door)
    }

    /// The room on the other side of `door`, seen from `room` (`None` when
    /// the door is not in `room` or not on the map).
    pub fn other_side(&self, door: Door, room: Room) -> Option<Room> {
        self.door(door).and_then(|d| d.other_side(room))
    }

    /// The first dock in `room`, if there is one.
    pub fn charger_in(&self, room: Room) -> Option<Charger> {
        self.docks.iter().find(|d| d.room == room).map(|d| d.name)
    }

    /// The room of dock `charger` (`None` when it is not on the map).
    pub fn dock_room(&self, charger: Charger) -> Option<Room> {
        self.docks.iter().find(|d| d.name == charger).map(|d| d.room)
    }

    /// Nominal driving time along a route (infinite through a door not on
    /// the map, so that no precondition finds such a route affordable).
    pub fn route_seconds(&self, route: &[Door]) -> f64 {
        route.iter().map(|&d| self.door(d).map_or(f64::INFINITY, |d| d.seconds)).sum()
    }

    /// Every simple route (no room visited twice) from `from` to `to`,
    /// shortest nominal driving time first; ties keep the map's door order.
    /// This is the order in which the `via` instances are enumerated, so the
    /// "first instance" a naive actor would take is the shortest route.
    pub fn routes(&self, from: Room, to: Room) -> Vec<Route> {
        fn walk(
            map: &Map,
            at: Room,
            to: Room,
            seen: &mut Vec<Room>,
            path: &mut Route,
            out: &mut Vec<Route>,
        ) {
            if at == to {
                out.push(path.clone());
                return;
            }
            for door in &map.doors {
                let Some(next) = door.other_side(at) else { continue };
                if seen.contains(&next) {
                    continue;
                }
                seen.push(next);
                path.push(door.name);
                walk(map, next, to, seen, path, out);
                path.pop();
                seen.pop();
            }
        }
        let mut out = Vec::new();
        if from != to {
            walk(self, from, to, &mut vec![from], &mut Vec::new(), &mut out);
        }
        // A stable sort keeps the depth-first order between routes of equal length.
        out.sort_by(|a, b| self.route_seconds(a).total_cmp(&self.route_seconds(b)));
        out
    }

    /// Nominal driving time of the shortest route from `from` to `to` (0 in
    /// place, infinite without a route).
    pub fn shortest_seconds(&self, from: Room, to: Room) -> f64 {
        if from == to {
            return 0.0;
        }
        self.routes(from, to).first().map_or(f64::INFINITY, |r| self.route_seconds(r))
    }
}

/// Every simple route between every two rooms of a map, enumerated once
/// ([`Map::routes`]): the planner asks for them at every `GoTo`.
#[derive(Clone, Debug)]
pub struct Routes {
    /// Indexed by `from * Room::ALL.len() + to`.
    table: Vec<Vec<Route>>,
}

impl Routes {
    /// The routes of `map`.
    pub fn new(map: &Map) -> Routes {
        let n = Room::ALL.len();
        let mut table = vec![Vec::new(); n * n];
        for &a in &map.rooms {
            for &b in &map.rooms {
                table[a as usize * n + b as usize] = map.routes(a, b);
            }
        }
        Routes { table }
    }

    /// The routes from `from` to `to`, as [`Map::routes`] gives them.
    pub fn between(&self, from: Room, to: Room) -> &[Route] {
        &self.table[from as usize * Room::ALL.len() + to as usize]
    }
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

/// The default scenario, in the shipped building: the robot stands in the
/// mailroom (undocked) with 45% charge; the signed contract (reward 10)
/// waits there and must go to the office; no door has been seen yet.
pub fn scenario() -> State {
    State {
        robot: Room::Mailroom,
        battery: 45.0,
        docked: None,
        doors: vec![DoorState::Unknown; Map::shipped().doors.len()],
        parcels: vec![Parcel {
            package: Package::Letter,
            at: Place::In(Room::Mailroom),
            destination: Room::Office,
            reward: 10.0,
        }],
    }
}
