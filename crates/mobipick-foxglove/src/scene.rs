//! The lab as a `foxglove.SceneUpdate` and the robot's frames as
//! `foxglove.FrameTransforms`: tables, objects (true and believed), the
//! box, the base, the arm from its forward kinematics, and the camera
//! frustum of the latest perceptions.

use crate::prim::{cube, kv, quat, segments, stamp, text, v3, wireframe};
use crate::truth::Truth;
use foxglove::messages::{
    scene_entity_deletion, Color, FrameTransform, FrameTransforms, SceneEntity,
    SceneEntityDeletion, SceneUpdate,
};
use geometry::{Frustum, Iso3, Obb, Pose2, RobotGeometry, Vec3};
use mobipick::{ArmPose, Command, ObjId, ObjectClass, Perception, Pose, Scenario, State, TableId};
use mobipick::{TableSpec, Viewer};
use simrobot::Whereabouts;
use std::collections::VecDeque;

/// The frame everything is drawn in.
pub const WORLD_FRAME: &str = "world";
/// How many of the latest perceptions keep their frustum in the scene.
pub const LOOKS_SHOWN: usize = 4;
/// The mobile base's footprint and height, m (drawing only).
const BASE_SIZE: [f64; 3] = [0.89, 0.58, 0.35];
/// The side of the column the arm stands on, m (drawing only).
const COLUMN: f64 = 0.2;
/// Joint angles, degrees, of the named postures the robot's configuration
/// gives none for (it drives them by name): for drawing the arm only.
const TRANSPORT_DEG: [f64; 6] = [0.0, -150.0, 140.0, -170.0, -90.0, 0.0];
const PLACE_DEG: [f64; 6] = [0.0, -60.0, 60.0, -90.0, -90.0, 0.0];

const TABLE: Color = Color { r: 0.87, g: 0.77, b: 0.59, a: 1.0 };
const TARGET: Color = Color { r: 0.55, g: 0.80, b: 0.55, a: 1.0 };
const TOOL: Color = Color { r: 1.0, g: 0.55, b: 0.1, a: 1.0 };
const BOX: Color = Color { r: 0.25, g: 0.45, b: 0.9, a: 1.0 };
const EDGE: Color = Color { r: 0.1, g: 0.1, b: 0.1, a: 1.0 };
const ROBOT: Color = Color { r: 0.43, g: 0.43, b: 0.43, a: 1.0 };
const ARM: Color = Color { r: 0.2, g: 0.2, b: 0.25, a: 1.0 };
const SEEN: Color = Color { r: 0.0, g: 0.6, b: 0.25, a: 1.0 };
const UNSEEN: Color = Color { r: 0.86, g: 0.1, b: 0.1, a: 1.0 };

/// One perception: where the camera was and what was inside its view.
#[derive(Clone, Debug, PartialEq)]
pub struct Look {
    /// When it was sent, simulated s.
    pub at: f64,
    /// `perceive_table` or `read_current_pose`.
    pub kind: &'static str,
    /// Shoulder pan and lift, degrees (the scan posture's for a scan).
    pub pan: i16,
    /// Shoulder lift, degrees.
    pub lift: i16,
    /// The camera frustum in the world.
    pub frustum: Frustum,
    /// Whether what it looked for stood fully inside the view: the read
    /// object, or for a table perception any object on the table (the
    /// true poses when known, else the believed ones).
    pub visible: bool,
    /// The objects fully inside the view.
    pub inside: Vec<ObjId>,
}

/// The static lab of a scenario and the latest perceptions: makes the
/// scene and the frames for a belief (and the truth, when known).
pub struct LabScene {
    tables: Vec<TableSpec>,
    target: TableId,
    objects: Vec<(String, ObjectClass, [f64; 3])>,
    perception: Perception,
    viewer: Viewer,
    geo: RobotGeometry,
    looks: VecDeque<Look>,
    looks_made: usize,
}

/// The table an object stands on and its pose, as a box in the world.
fn object_box(tables: &[TableSpec], tb: TableId, pose: Pose, size: [f64; 3]) -> Obb {
    let h = tables.get(tb.0 as usize).map_or(0.0, |t| t.height);
    Viewer::obb(pose, size, h)
}

impl LabScene {
    /// The lab of `sc`.
    pub fn new(sc: &Scenario) -> LabScene {
        LabScene {
            tables: sc.layout.tables.clone(),
            target: sc.layout.target,
            objects: sc.layout.objects.iter().map(|o| (o.name.clone(), o.class, o.size)).collect(),
            perception: sc.perception.clone(),
            viewer: Viewer::new(&sc.perception),
            geo: RobotGeometry::mobipick(),
            looks: VecDeque::with_capacity(LOOKS_SHOWN),
            looks_made: 0,
        }
    }

    /// The perceptions shown now, oldest first.
    pub fn looks(&self) -> impl Iterator<Item = &Look> {
        self.looks.iter()
    }

    /// Note a command sent at `t` from the believed state `belief`; a
    /// perception adds its frustum (true base and objects when known).
    pub fn command(&mut self, t: f64, cmd: &Command, belief: &State, truth: Option<&Truth>) {
        let (kind, pan, lift, table, read) = match *cmd {
            Command::PerceiveTable(_, tb, pan, lift) => ("perceive_table", pan, lift, tb, None),
            Command::ReadCurrentPose(_, o, pan, lift) => {
                let tb = belief.obj(o).on.unwrap_or(belief.target);
                ("read_current_pose", pan, lift, tb, Some(o))
            }
            _ => return,
        };
        let base = truth.map_or(belief.base, |t| t.base);
        let posture = if belief.arm == ArmPose::Scan { ArmPose::Scan } else { ArmPose::Observe };
        let (pan, lift) =
            if posture == ArmPose::Scan { self.perception.scan_view } else { (pan, lift) };
        let Some(frustum) = self.viewer.frustum(base, posture, pan, lift) else { return };
        let inside: Vec<ObjId> = (0..self.objects.len())
            .map(|i| ObjId(i as u8))
            .filter(|&o| self.where_is(o, belief, truth).is_some_and(|b| frustum.contains_box(&b)))
            .collect();
        let on_table = |o: &ObjId| match truth {
            Some(tr) => {
                matches!(tr.objects.get(o.0 as usize), Some(Whereabouts::On(tb, _)) if *tb == table)
            }
            None => belief.obj(*o).on == Some(table),
        };
        let visible = match read {
            Some(o) => inside.contains(&o),
            None => inside.iter().any(on_table),
        };
        if self.looks.len() == LOOKS_SHOWN {
            self.looks.pop_front();
        }
        self.looks.push_back(Look { at: t, kind, pan, lift, frustum, visible, inside });
        self.looks_made += 1;
    }

    /// An object's box where it truly is (the truth known) or is believed.
    fn where_is(&self, o: ObjId, belief: &State, truth: Option<&Truth>) -> Option<Obb> {
        let (_, _, size) = self.objects.get(o.0 as usize)?;
        match truth {
            Some(tr) => match tr.objects.get(o.0 as usize)? {
                Whereabouts::On(tb, p) => Some(object_box(&self.tables, *tb, *p, *size)),
                Whereabouts::Inside(b) => {
                    self.where_is(*b, belief, truth).map(|bx| inside(&bx, *size))
                }
                Whereabouts::Held => Some(self.held_box(tr.base, belief, *size)),
                Whereabouts::Gone => None,
            },
            None => {
                let b = belief.obj(o);
                if belief.holding == Some(o) {
                    return Some(self.held_box(belief.base, belief, *size));
                }
                if let Some(bx) = b.inside {
                    return self.where_is(bx, belief, None).map(|x| inside(&x, *size));
                }
                Some(object_box(&self.tables, b.on?, b.pose?, *size))
            }
        }
    }

    /// A held object's box, hanging under the tool.
    fn held_box(&self, base: Pose, belief: &State, size: [f64; 3]) -> Obb {
        let tool = self.arm_frames(base, belief)[6].translation();
        Obb::new(
            tool - Vec3::new(0.0, 0.0, size[2] / 2.0),
            base.theta,
            Vec3::new(size[0], size[1], size[2]),
        )
    }

    /// The arm's joints (radians) for the belief's posture.
    fn joints(&self, s: &State) -> geometry::Joints {
        match s.arm {
            ArmPose::Observe => self
                .geo
                .observation_joints(geometry::ArmPose::new(f64::from(s.pan), f64::from(s.lift))),
            ArmPose::Scan => geometry::joints_from_deg(self.perception.scan_joints_deg),
            ArmPose::Transport => geometry::joints_from_deg(TRANSPORT_DEG),
            ArmPose::Place => geometry::joints_from_deg(PLACE_DEG),
        }
    }

    /// The arm's frames in the world: its base on the robot, then each
    /// joint's, the last `tool0`.
    fn arm_frames(&self, base: Pose, s: &State) -> [Iso3; 7] {
        let mount =
            Pose2::new(base.x, base.y, base.theta).to_iso3(0.0).compose(&self.geo.mount.to_iso3());
        geometry::ur5_link_frames(&self.joints(s)).map(|f| mount.compose(&f))
    }

    /// The scene at `t`: a full snapshot (it deletes what came before), so
    /// any one message shows the whole lab, for clients that join late.
    pub fn scene(&self, t: f64, belief: &State, truth: Option<&Truth>) -> SceneUpdate {
        let ts = stamp(t);
        let entity = |id: String| SceneEntity {
            timestamp: Some(ts),
            frame_id: WORLD_FRAME.into(),
            id,
            frame_locked: false,
            ..Default::default()
        };
        let mut out = Vec::new();
        for (i, tb) in self.tables.iter().enumerate() {
            let target = TableId(i as u8) == self.target;
            let mut e = entity(format!("table/{}", tb.name));
            let obb = Obb::new(
                Vec3::new(tb.center.x, tb.center.y, tb.height / 2.0),
                tb.center.theta,
                Vec3::new(tb.depth, tb.width, tb.height),
            );
            e.cubes.push(cube(&obb, if target { TARGET } else { TABLE }));
            e.texts.push(text(
                Vec3::new(tb.center.x, tb.center.y, tb.height + 0.35),
                &tb.name,
                EDGE,
            ));
            e.metadata = vec![
                kv("kind", "table"),
                kv("name", &tb.name),
                kv("target", target),
                kv("x", tb.center.x),
                kv("y", tb.center.y),
                kv("theta", tb.center.theta),
                kv("depth", tb.depth),
                kv("width", tb.width),
                kv("height", tb.height),
            ];
            out.push(e);
        }
        for (i, (name, class, size)) in self.objects.iter().enumerate() {
            let o = ObjId(i as u8);
            let colour = if *class == ObjectClass::Box { BOX } else { TOOL };
            if let Some(tr) = truth {
                if let Some(obb) = self.where_is(o, belief, Some(tr)) {
                    let mut e = entity(format!("object/{name}/true"));
                    e.cubes.push(cube(&obb, colour));
                    e.lines.push(wireframe(&obb.vertices(), EDGE));
                    e.texts.push(text(obb.center + Vec3::new(0.0, 0.0, 0.2), name, EDGE));
                    e.metadata = object_meta(name, "true", 1.0, &obb);
                    out.push(e);
                }
            }
            if let Some((obb, p)) = self.believed(o, belief, *size) {
                let mut e = entity(format!("object/{name}/belief"));
                e.cubes.push(cube(&obb, Color { a: p, ..colour }));
                e.metadata = object_meta(name, "belief", p, &obb);
                out.push(e);
            }
        }
        let base = truth.map_or(belief.base, |t| t.base);
        let mut robot = entity("robot/base".into());
        let foot = Obb::new(
            Vec3::new(base.x, base.y, BASE_SIZE[2] / 2.0),
            base.theta,
            Vec3::new(BASE_SIZE[0], BASE_SIZE[1], BASE_SIZE[2]),
        );
        robot.cubes.push(cube(&foot, ROBOT));
        // The column the arm is mounted on, from the base's top to the mount.
        let mount =
            Pose2::new(base.x, base.y, base.theta).to_iso3(0.0).compose(&self.geo.mount.to_iso3());
        let top = mount.translation();
        let column = Obb::new(
            Vec3::new(top.x, top.y, (BASE_SIZE[2] + top.z) / 2.0),
            base.theta,
            Vec3::new(COLUMN, COLUMN, (top.z - BASE_SIZE[2]).max(0.0)),
        );
        robot.cubes.push(cube(&column, ROBOT));
        robot.metadata =
            vec![kv("kind", "robot"), kv("x", base.x), kv("y", base.y), kv("theta", base.theta)];
        out.push(robot);
        let mut arm = entity("robot/arm".into());
        let frames = self.arm_frames(base, belief);
        let mut pts = Vec::new();
        for w in frames.windows(2) {
            pts.extend([w[0].translation(), w[1].translation()]);
        }
        arm.lines.push(segments(pts, 6.0, ARM));
        arm.metadata = vec![
            kv("kind", "arm"),
            kv("pan", belief.pan),
            kv("lift", belief.lift),
            kv("posture", format!("{:?}", belief.arm)),
        ];
        out.push(arm);
        for (k, look) in self.looks.iter().enumerate() {
            let n = self.looks_made - self.looks.len() + k;
            let mut e = entity(format!("perception/{n}"));
            let apex = look.frustum.apex();
            // Drawn out to the detector's range, not the camera's far plane
            // (metres beyond, under the floor): same rays, same angles.
            let mut c = look.frustum.corners();
            let depth = self.perception.d_max.min(self.perception.far);
            for far in &mut c[4..] {
                *far = apex + (*far - apex).scale(depth / self.perception.far);
            }
            let colour = if look.visible { SEEN } else { UNSEEN };
            let mut pts = Vec::new();
            for f in [0, 4] {
                for i in 0..4 {
                    pts.extend([c[f + i], c[f + (i + 1) % 4]]);
                }
            }
            for i in 0..4 {
                pts.extend([apex, c[4 + i]]);
            }
            e.lines.push(segments(pts, 2.0, colour));
            e.metadata = vec![
                kv("kind", "perception"),
                kv("command", look.kind),
                kv("at", look.at),
                kv("pan", look.pan),
                kv("lift", look.lift),
                kv("depth", depth),
                kv("hfov_deg", self.perception.hfov_deg),
                kv("vfov_deg", self.perception.vfov_deg),
                kv("visible", look.visible),
                kv(
                    "inside",
                    look.inside
                        .iter()
                        .filter_map(|o| self.objects.get(o.0 as usize).map(|x| x.0.as_str()))
                        .collect::<Vec<_>>()
                        .join(","),
                ),
            ];
            out.push(e);
        }
        SceneUpdate {
            deletions: vec![SceneEntityDeletion {
                timestamp: Some(ts),
                r#type: scene_entity_deletion::Type::All as i32,
                id: String::new(),
            }],
            entities: out,
        }
    }

    /// Where the belief most likely puts an object, and with what
    /// probability: its estimated pose (held, boxed or delivered: certain),
    /// or the middle of another table when that is likelier; `None` for an
    /// object never perceived.
    fn believed(&self, o: ObjId, s: &State, size: [f64; 3]) -> Option<(Obb, f64)> {
        let b = s.obj(o);
        if s.holding == Some(o) || b.inside.is_some() {
            return self.where_is(o, s, None).map(|x| (x, 1.0));
        }
        let here = match (b.on, b.pose) {
            (Some(_), Some(_)) => f64::from(b.here),
            _ => 0.0,
        };
        let (far, p_far) = s
            .table_ids()
            .filter(|&tb| Some(tb) != b.on)
            .map(|tb| (tb, f64::from(s.elsewhere(o)[tb.0 as usize])))
            .fold((None, 0.0), |best, (tb, p)| if p > best.1 { (Some(tb), p) } else { best });
        match far {
            Some(tb) if p_far > here => {
                let t = self.tables.get(tb.0 as usize)?;
                Some((object_box(&self.tables, tb, t.center, size), p_far))
            }
            _ => {
                let obb = object_box(&self.tables, b.on?, b.pose?, size);
                Some((obb, if b.delivered { 1.0 } else { here }))
            }
        }
    }

    /// The robot's frames at `t`: `world` to `base_link` (the true base
    /// when known), the arm's base and links (`ur5_link1`..`ur5_tool0`),
    /// the camera, and `believed_base` for where the robot thinks it is.
    pub fn frames(&self, t: f64, belief: &State, truth: Option<&Truth>) -> FrameTransforms {
        let ts = stamp(t);
        let tf = |parent: &str, child: &str, iso: &Iso3| FrameTransform {
            timestamp: Some(ts),
            parent_frame_id: parent.into(),
            child_frame_id: child.into(),
            translation: Some(v3(iso.translation())),
            rotation: Some(quat(iso)),
        };
        let base = truth.map_or(belief.base, |t| t.base);
        let b = Pose2::new(base.x, base.y, base.theta).to_iso3(0.0);
        let believed = Pose2::new(belief.base.x, belief.base.y, belief.base.theta).to_iso3(0.0);
        let mount = self.geo.mount.to_iso3();
        let links = geometry::ur5_link_frames(&self.joints(belief));
        let mut out = vec![
            tf(WORLD_FRAME, "base_link", &b),
            tf(WORLD_FRAME, "believed_base", &believed),
            tf("base_link", "ur5_base", &mount),
        ];
        let names = ["ur5_link1", "ur5_link2", "ur5_link3", "ur5_link4", "ur5_link5", "ur5_tool0"];
        let mut parent = "ur5_base";
        for (k, name) in names.iter().enumerate() {
            out.push(tf(parent, name, &links[k].inverse().compose(&links[k + 1])));
            parent = name;
        }
        out.push(tf("ur5_tool0", "camera", &self.geo.camera_mount.to_iso3()));
        FrameTransforms { transforms: out }
    }
}

/// A box inside a box: centred on its floor.
fn inside(bx: &Obb, size: [f64; 3]) -> Obb {
    let floor = bx.center.z - bx.size.z / 2.0;
    Obb::new(
        Vec3::new(bx.center.x, bx.center.y, floor + size[2] / 2.0),
        bx.yaw,
        Vec3::new(size[0], size[1], size[2]),
    )
}

fn object_meta(
    name: &str,
    which: &str,
    p: f64,
    obb: &Obb,
) -> Vec<foxglove::messages::KeyValuePair> {
    vec![
        kv("kind", "object"),
        kv("name", name),
        kv("which", which),
        kv("probability", p),
        kv("x", obb.center.x),
        kv("y", obb.center.y),
        kv("z", obb.center.z),
        kv("yaw", obb.yaw),
    ]
}
