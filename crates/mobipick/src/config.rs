//! The static layout and the expert's estimates the planner's models use.
//! The world's truth is not here: it lives in the scenario and the simulator.

use crate::state::Pose;
use crate::types::{ObjectClass, Place, Side, TableId};
use serde::{Deserialize, Serialize};

/// How far (m) beyond a table's edge a pose estimate still counts as on it.
pub const ON_TABLE_MARGIN: f64 = 0.12;

/// A table: where it stands and how big it is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TableSpec {
    /// Its name in the scenario.
    pub name: String,
    /// Centre of the top and its yaw (the robot approaches along +x of the table frame).
    pub center: Pose,
    /// Extent along the table's x (depth, towards the robot), metres.
    pub depth: f64,
    /// Extent along the table's y (width), metres.
    pub width: f64,
    /// Height of the top above the floor, metres.
    pub height: f64,
    /// The sides other than the front the base can stand at (the paper's
    /// lab: none). Declared by the map, not discovered.
    #[serde(default)]
    pub sides: Vec<Side>,
}

impl TableSpec {
    /// Whether a planar point lies on the table top, give or take `margin` metres.
    pub fn contains(&self, x: f64, y: f64, margin: f64) -> bool {
        let (dx, dy) = (x - self.center.x, y - self.center.y);
        let (s, c) = geometry::sin_cos(self.center.theta);
        let (lx, ly) = (c * dx + s * dy, -s * dx + c * dy);
        lx.abs() <= self.depth / 2.0 + margin && ly.abs() <= self.width / 2.0 + margin
    }

    /// A pose facing the table from `standoff` metres in front of its near edge.
    pub fn facing(&self, standoff: f64) -> Pose {
        let (s, c) = geometry::sin_cos(self.center.theta);
        let back = self.depth / 2.0 + standoff;
        Pose::new(self.center.x - c * back, self.center.y - s * back, self.center.theta)
    }

    /// A pose facing the table from `standoff` metres beyond the edge of
    /// one of its other sides.
    pub fn facing_side(&self, side: Side, standoff: f64) -> Pose {
        use std::f64::consts::{FRAC_PI_2, PI};
        let (lx, ly, yaw) = match side {
            Side::Left => (0.0, self.width / 2.0 + standoff, -FRAC_PI_2),
            Side::Right => (0.0, -(self.width / 2.0 + standoff), FRAC_PI_2),
            Side::Back => (self.depth / 2.0 + standoff, 0.0, PI),
        };
        self.local(lx, ly, yaw)
    }

    /// A table-frame offset as a world pose.
    pub fn local(&self, lx: f64, ly: f64, yaw: f64) -> Pose {
        let (s, c) = geometry::sin_cos(self.center.theta);
        Pose::new(
            self.center.x + c * lx - s * ly,
            self.center.y + s * lx + c * ly,
            self.center.theta + yaw,
        )
    }
}

/// An object: what it is and what the expert thinks of it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectSpec {
    /// Its name (also its type: each type appears once).
    pub name: String,
    /// Tool or box.
    pub class: ObjectClass,
    /// R(o): reward for putting it on the target table.
    pub reward: f64,
    /// The expert's probability that collecting it (perceive + grasp) succeeds.
    pub success: f64,
    /// Bounding box size (x, y, z) in metres.
    pub size: [f64; 3],
}

/// The expert's estimates for command costs and outcomes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Estimates {
    /// Base speed the planner assumes, m/s.
    pub speed: f64,
    /// Fixed time per drive (planning, docking), s.
    pub drive_overhead: f64,
    /// Probability that a drive reaches its goal.
    pub nav_success: f64,
    /// Time of set_arm_joints / move_arm_to_pose, s.
    pub arm_time: f64,
    /// Time of perceive_table, s.
    pub perceive_time: f64,
    /// Time of read_current_pose, s.
    pub read_time: f64,
    /// Time of a grasp, s.
    pub grasp_time: f64,
    /// Time of a place, s.
    pub place_time: f64,
    /// Time of a store_object (into the box), s.
    pub store_time: f64,
    /// Probability that a place or store succeeds.
    pub place_success: f64,
    /// Factor on the grasp success of a box that holds objects.
    pub loaded_box_grasp: f64,
    /// Probability the operator has released the e-stop after one wait.
    pub resume_per_wait: f64,
    /// Seconds of one wait during an e-stop.
    pub wait_time: u16,
    /// Probability that read_current_pose detects an object that stands
    /// where it is believed and inside the chosen view (the learning belief).
    pub read_detect: f64,
    /// Probability that perceive_table reports an object standing on that
    /// table and inside the view (the learning belief).
    pub table_detect: f64,
    /// Probability that an object just seen is still there when the robot
    /// comes for it; the rest is spread over the other source tables and
    /// "taken away" (people move things).
    pub stays: f64,
    /// Prior probability that an object not seen yet stands on some source
    /// table, shared equally among them; the rest is "not on any table".
    pub prior_on_tables: f64,
    /// Prior probability that an object can be detected from a given side
    /// of its table at all (not turned away from it): a miss from one side
    /// says less about the others (the learning belief).
    pub side_visible: f64,
    /// Spread (σ of the log) of the drive speed: present, the model draws
    /// each drive's speed log-normally with `speed` as its median (`rae
    /// calibrate` fits it); absent, the point estimate, and no draw.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub speed_spread: Option<f64>,
    /// Spread of `arm_time`, as `speed_spread` is of `speed`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub arm_time_spread: Option<f64>,
    /// Spread of `perceive_time`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub perceive_time_spread: Option<f64>,
    /// Spread of `read_time`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub read_time_spread: Option<f64>,
    /// Spread of `grasp_time`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub grasp_time_spread: Option<f64>,
    /// Spread of `place_time`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub place_time_spread: Option<f64>,
    /// Spread of `store_time`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub store_time_spread: Option<f64>,
}

/// Which methods and belief the domain runs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Methods {
    /// The paper's listings and belief: what is seen is where it is, a
    /// processed table stays empty, exploration is a fixed tour.
    Paper,
    /// A belief that learns from every perception (hit or miss), methods
    /// that weigh looking again against moving on, tables re-opened on
    /// evidence, and a collection loop that keeps going while time is left.
    #[default]
    Learning,
}

/// How the learning methods explore the tables before collecting.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Exploration {
    /// The planner chooses the next table to scan, or to end exploring: a
    /// table that cannot pay for its drive within the time limit need not
    /// be scanned (the collection loop may still visit it on a chance).
    #[default]
    Planned,
    /// Every source table in layout order, as the paper's robot does (the
    /// six trial files pin it; the paper's methods always tour).
    Tour,
}

impl Default for Estimates {
    fn default() -> Self {
        Estimates {
            speed: 0.4,
            drive_overhead: 6.0,
            nav_success: 0.95,
            arm_time: 4.0,
            perceive_time: 5.0,
            read_time: 3.0,
            grasp_time: 14.0,
            place_time: 10.0,
            store_time: 5.0,
            place_success: 0.97,
            loaded_box_grasp: 0.8,
            resume_per_wait: 0.3,
            wait_time: 10,
            read_detect: 0.97,
            table_detect: 0.9,
            stays: 0.98,
            prior_on_tables: 0.9,
            side_visible: 0.8,
            speed_spread: None,
            arm_time_spread: None,
            perceive_time_spread: None,
            read_time_spread: None,
            grasp_time_spread: None,
            place_time_spread: None,
            store_time_spread: None,
        }
    }
}

/// Camera, viewing poses and distances used by perception.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Perception {
    /// Horizontal field of view, degrees.
    pub hfov_deg: f64,
    /// Vertical field of view, degrees.
    pub vfov_deg: f64,
    /// Near clip, metres.
    pub near: f64,
    /// Far clip, metres.
    pub far: f64,
    /// d_MAX: farthest object distance for fine pose estimation, metres.
    pub d_max: f64,
    /// Values of the shoulder pan joint the planner may choose, degrees.
    pub pan_set: Vec<i16>,
    /// Values of the shoulder lift joint the planner may choose, degrees.
    pub lift_set: Vec<i16>,
    /// The default observation pose (pan, lift), degrees.
    pub default_view: (i16, i16),
    /// The wide scan pose of exploration (pan, lift), degrees, as named in commands.
    pub scan_view: (i16, i16),
    /// All six joints of the wide scan posture, degrees: the arm up, the
    /// camera looking 40 degrees down over a whole table from the scan pose.
    pub scan_joints_deg: [f64; 6],
    /// Metres between a table's near edge and the base pose for grasping.
    pub base_standoff: f64,
    /// Metres between a table's near edge and the scan pose.
    pub scan_standoff: f64,
}

impl Default for Perception {
    fn default() -> Self {
        Perception {
            hfov_deg: 62.8,
            vfov_deg: 49.7,
            near: 0.05,
            far: 3.5,
            d_max: 1.6,
            // The geometry crate's observation family (see its docs for why).
            pan_set: geometry::PAN_SET.iter().map(|&d| d as i16).collect(),
            lift_set: geometry::LIFT_SET.iter().map(|&d| d as i16).collect(),
            default_view: (geometry::DEFAULT_PAN as i16, geometry::DEFAULT_LIFT as i16),
            scan_view: (geometry::SCAN_JOINTS_DEG[0] as i16, geometry::SCAN_JOINTS_DEG[1] as i16),
            scan_joints_deg: geometry::SCAN_JOINTS_DEG,
            base_standoff: 0.7,
            scan_standoff: 1.5,
        }
    }
}

/// The layout the domain knows: tables, objects, the target, the start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Layout {
    /// Tables, by id.
    pub tables: Vec<TableSpec>,
    /// Objects, by id.
    pub objects: Vec<ObjectSpec>,
    /// The table objects are collected on.
    pub target: TableId,
    /// Where the robot starts.
    pub start: Pose,
}

impl Layout {
    /// The table of an id.
    pub fn table(&self, tb: TableId) -> &TableSpec {
        &self.tables[tb.0 as usize]
    }

    /// The world pose of a named place.
    pub fn place(&self, p: Place, perception: &Perception) -> Pose {
        match p {
            Place::Start => self.start,
            Place::Base(tb) => self.table(tb).facing(perception.base_standoff),
            Place::Scan(tb) => self.table(tb).facing(perception.scan_standoff),
            Place::Side(tb, side) => self.table(tb).facing_side(side, perception.base_standoff),
        }
    }

    /// The table whose top holds a planar point, if any (the symbolic fact
    /// `on`); estimates may stray up to [`ON_TABLE_MARGIN`] beyond the edge.
    pub fn table_at(&self, x: f64, y: f64) -> Option<TableId> {
        self.tables.iter().position(|t| t.contains(x, y, ON_TABLE_MARGIN)).map(|i| TableId(i as u8))
    }
}
