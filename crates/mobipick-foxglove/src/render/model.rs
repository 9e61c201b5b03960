//! A decoded scene as world-space geometry: the faces of its cubes, the
//! segments of its lines and the anchors of its texts, every primitive's
//! pose applied.

use foxglove::messages::{line_primitive, Color, LinePrimitive, Pose, SceneUpdate};
use geometry::Vec3;

/// A colour, each channel in [0, 1].
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Rgba {
    pub r: f64,
    pub g: f64,
    pub b: f64,
    pub a: f64,
}

impl Rgba {
    pub const fn new(r: f64, g: f64, b: f64, a: f64) -> Rgba {
        Rgba { r, g, b, a }
    }

    /// A message's colour (none: the light grey Foxglove draws by default),
    /// clamped so that bad values cannot leave the range.
    fn of(c: Option<&Color>) -> Rgba {
        let k = |v: f64| if v.is_finite() { v.clamp(0.0, 1.0) } else { 0.0 };
        match c {
            Some(c) => Rgba::new(k(c.r), k(c.g), k(c.b), k(c.a)),
            None => Rgba::new(0.8, 0.8, 0.8, 1.0),
        }
    }

    /// Darker or lighter by `f` (alpha kept).
    pub fn times(self, f: f64) -> Rgba {
        Rgba::new((self.r * f).min(1.0), (self.g * f).min(1.0), (self.b * f).min(1.0), self.a)
    }
}

/// A size in pixels (scale invariant) or in metres (shrinks with distance).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Size {
    Px(f64),
    Metres(f64),
}

/// One flat face of a cube, counter-clockwise seen from outside.
#[derive(Clone, Debug)]
pub(super) struct Face {
    pub pts: [Vec3; 4],
    pub normal: Vec3,
    pub colour: Rgba,
}

/// One straight line segment.
#[derive(Clone, Debug)]
pub(super) struct Seg {
    pub a: Vec3,
    pub b: Vec3,
    pub colour: Rgba,
    pub width: Size,
}

/// A billboard label.
#[derive(Clone, Debug)]
pub(super) struct Label {
    pub at: Vec3,
    pub text: String,
    pub colour: Rgba,
    pub size: Size,
}

/// Everything the scene draws, in the world frame.
#[derive(Clone, Debug, Default)]
pub(super) struct Model {
    pub faces: Vec<Face>,
    pub segs: Vec<Seg>,
    pub labels: Vec<Label>,
    /// The corners of the small cubes (objects, robot), which labels keep clear of.
    pub marks: Vec<[Vec3; 8]>,
}

/// A cube no side of which is longer than this is a thing labels keep
/// clear of (the objects and the robot, not the tables), m.
const SMALL: f64 = 1.0;

/// A pose as a rotation (unit quaternion, as a matrix) and a translation.
struct Rigid {
    m: [[f64; 3]; 3],
    t: Vec3,
}

impl Rigid {
    /// A message's pose; a missing, zero or non-finite part is the identity.
    fn of(p: Option<&Pose>) -> Rigid {
        let t = p
            .and_then(|p| p.position.as_ref())
            .map(|v| Vec3::new(v.x, v.y, v.z))
            .filter(|v| v.is_finite())
            .unwrap_or(Vec3::ZERO);
        let q = p
            .and_then(|p| p.orientation.as_ref())
            .map_or([0.0, 0.0, 0.0, 1.0], |q| [q.x, q.y, q.z, q.w]);
        let n = q.iter().map(|v| v * v).sum::<f64>().sqrt();
        let [x, y, z, w] =
            if n.is_finite() && n > 1e-12 { q.map(|v| v / n) } else { [0.0, 0.0, 0.0, 1.0] };
        let m = [
            [1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y)],
            [2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x)],
            [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)],
        ];
        Rigid { m, t }
    }

    fn rotate(&self, v: Vec3) -> Vec3 {
        let r = |i: usize| self.m[i][0] * v.x + self.m[i][1] * v.y + self.m[i][2] * v.z;
        Vec3::new(r(0), r(1), r(2))
    }

    fn apply(&self, v: Vec3) -> Vec3 {
        self.rotate(v) + self.t
    }
}

/// The four corners of each face of a unit cube centred on the origin
/// (signs of x, y, z), counter-clockwise seen from outside, and its normal.
const CUBE_FACES: [([[f64; 3]; 4], [f64; 3]); 6] = [
    ([[1., -1., -1.], [1., 1., -1.], [1., 1., 1.], [1., -1., 1.]], [1., 0., 0.]),
    ([[-1., 1., -1.], [-1., -1., -1.], [-1., -1., 1.], [-1., 1., 1.]], [-1., 0., 0.]),
    ([[1., 1., -1.], [-1., 1., -1.], [-1., 1., 1.], [1., 1., 1.]], [0., 1., 0.]),
    ([[-1., -1., -1.], [1., -1., -1.], [1., -1., 1.], [-1., -1., 1.]], [0., -1., 0.]),
    ([[-1., -1., 1.], [1., -1., 1.], [1., 1., 1.], [-1., 1., 1.]], [0., 0., 1.]),
    ([[-1., 1., -1.], [1., 1., -1.], [1., -1., -1.], [-1., -1., -1.]], [0., 0., -1.]),
];

impl Model {
    /// The geometry of every entity of `scene`. The scene carries no
    /// transforms, so every frame is taken as the world (the lab's scene
    /// uses only `world`). Spheres, cylinders, arrows, triangles and
    /// models are not drawn (the lab's scene has none).
    pub fn of(scene: &SceneUpdate) -> Model {
        let mut out = Model::default();
        for e in &scene.entities {
            for c in &e.cubes {
                let Some(s) = c.size.as_ref().map(|s| Vec3::new(s.x, s.y, s.z)) else { continue };
                if !(s.is_finite() && s.x > 0.0 && s.y > 0.0 && s.z > 0.0) {
                    continue;
                }
                let pose = Rigid::of(c.pose.as_ref());
                let colour = Rgba::of(c.color.as_ref());
                if s.x.max(s.y).max(s.z) <= SMALL {
                    let mut corners = [Vec3::ZERO; 8];
                    for (k, v) in corners.iter_mut().enumerate() {
                        let sign = |bit: usize| if k & bit == 0 { -0.5 } else { 0.5 };
                        *v = pose.apply(Vec3::new(sign(1) * s.x, sign(2) * s.y, sign(4) * s.z));
                    }
                    out.marks.push(corners);
                }
                for (corners, n) in CUBE_FACES {
                    let pts = corners.map(|[x, y, z]| {
                        pose.apply(Vec3::new(x * s.x, y * s.y, z * s.z).scale(0.5))
                    });
                    let normal = pose.rotate(Vec3::new(n[0], n[1], n[2]));
                    out.faces.push(Face { pts, normal, colour });
                }
            }
            for l in &e.lines {
                out.line(l);
            }
            for t in &e.texts {
                if t.text.trim().is_empty() {
                    continue;
                }
                let at = Rigid::of(t.pose.as_ref()).t;
                let size = if t.scale_invariant {
                    Size::Px(t.font_size)
                } else {
                    Size::Metres(t.font_size)
                };
                out.labels.push(Label {
                    at,
                    text: t.text.clone(),
                    colour: Rgba::of(t.color.as_ref()),
                    size,
                });
            }
        }
        out
    }

    /// A line primitive's segments: pairs for a list, consecutive points
    /// for a strip, and back to the first for a loop.
    fn line(&mut self, l: &LinePrimitive) {
        let pose = Rigid::of(l.pose.as_ref());
        // Indices, when given, say which points in which order (and the
        // per-point colours follow the points they index).
        let order: Vec<usize> = if l.indices.is_empty() {
            (0..l.points.len()).collect()
        } else {
            l.indices.iter().map(|&i| i as usize).collect()
        };
        let base = Rgba::of(l.color.as_ref());
        let pts: Vec<(Vec3, Rgba)> = order
            .iter()
            .filter_map(|&i| {
                let p = l.points.get(i)?;
                let colour =
                    if l.colors.len() == l.points.len() { Rgba::of(l.colors.get(i)) } else { base };
                Some((pose.apply(Vec3::new(p.x, p.y, p.z)), colour))
            })
            .collect();
        let width =
            if l.scale_invariant { Size::Px(l.thickness) } else { Size::Metres(l.thickness) };
        let pairs: Vec<(usize, usize)> = match line_primitive::Type::try_from(l.r#type) {
            Ok(line_primitive::Type::LineList) => {
                (0..pts.len() / 2).map(|k| (2 * k, 2 * k + 1)).collect()
            }
            Ok(line_primitive::Type::LineLoop) if pts.len() > 2 => {
                (0..pts.len()).map(|k| (k, (k + 1) % pts.len())).collect()
            }
            // A strip, a loop of two points, or a type this reader does not know.
            _ => (1..pts.len()).map(|k| (k - 1, k)).collect(),
        };
        for (i, j) in pairs {
            let ((a, colour), (b, _)) = (pts[i], pts[j]);
            if a.is_finite() && b.is_finite() {
                self.segs.push(Seg { a, b, colour, width });
            }
        }
    }

    /// Every point of the model (for placing the camera).
    pub fn points(&self) -> Vec<Vec3> {
        let faces = self.faces.iter().flat_map(|f| f.pts);
        let segs = self.segs.iter().flat_map(|s| [s.a, s.b]);
        let labels = self.labels.iter().map(|l| l.at);
        faces.chain(segs).chain(labels).filter(|p| p.is_finite()).collect()
    }
}
