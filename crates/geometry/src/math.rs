//! Small vector and rigid-transform math: [`Vec3`], [`Iso3`] and [`Pose2`].
//!
//! Rotations are stored as row-major 3x3 matrices and only ever built from
//! elementary rotations and products of them, so they stay orthonormal (up to
//! rounding) and the inverse is the transpose.

use serde::{Deserialize, Serialize};
use std::f64::consts::PI;
use std::ops::{Add, Mul, Neg, Sub};

/// A point or direction in 3D space (metres).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Vec3 {
    /// x coordinate.
    pub x: f64,
    /// y coordinate.
    pub y: f64,
    /// z coordinate.
    pub z: f64,
}

impl Vec3 {
    /// The origin / zero vector.
    pub const ZERO: Vec3 = Vec3::new(0.0, 0.0, 0.0);
    /// Unit x axis.
    pub const X: Vec3 = Vec3::new(1.0, 0.0, 0.0);
    /// Unit y axis.
    pub const Y: Vec3 = Vec3::new(0.0, 1.0, 0.0);
    /// Unit z axis.
    pub const Z: Vec3 = Vec3::new(0.0, 0.0, 1.0);

    /// Builds a vector from its coordinates.
    pub const fn new(x: f64, y: f64, z: f64) -> Vec3 {
        Vec3 { x, y, z }
    }

    /// Dot product.
    pub fn dot(self, o: Vec3) -> f64 {
        self.x * o.x + self.y * o.y + self.z * o.z
    }

    /// Cross product.
    pub fn cross(self, o: Vec3) -> Vec3 {
        Vec3::new(
            self.y * o.z - self.z * o.y,
            self.z * o.x - self.x * o.z,
            self.x * o.y - self.y * o.x,
        )
    }

    /// Euclidean length.
    pub fn norm(self) -> f64 {
        self.dot(self).sqrt()
    }

    /// Euclidean distance to another point.
    pub fn distance(self, o: Vec3) -> f64 {
        (self - o).norm()
    }

    /// Multiplies every coordinate by `s`.
    pub fn scale(self, s: f64) -> Vec3 {
        Vec3::new(self.x * s, self.y * s, self.z * s)
    }

    /// The unit vector in this direction, or `None` for a zero or non-finite vector.
    pub fn normalized(self) -> Option<Vec3> {
        let n = self.norm();
        (n.is_finite() && n > 0.0).then(|| self.scale(1.0 / n))
    }

    /// True iff all coordinates are finite.
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.z.is_finite()
    }
}

impl Add for Vec3 {
    type Output = Vec3;
    fn add(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl Sub for Vec3 {
    type Output = Vec3;
    fn sub(self, o: Vec3) -> Vec3 {
        Vec3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl Neg for Vec3 {
    type Output = Vec3;
    fn neg(self) -> Vec3 {
        Vec3::new(-self.x, -self.y, -self.z)
    }
}

/// Row-major 3x3 rotation matrix.
type Mat3 = [[f64; 3]; 3];

const IDENTITY: Mat3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

fn mat_mul(a: &Mat3, b: &Mat3) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            *cell = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    m
}

fn mat_vec(a: &Mat3, v: Vec3) -> Vec3 {
    Vec3::new(
        a[0][0] * v.x + a[0][1] * v.y + a[0][2] * v.z,
        a[1][0] * v.x + a[1][1] * v.y + a[1][2] * v.z,
        a[2][0] * v.x + a[2][1] * v.y + a[2][2] * v.z,
    )
}

fn transpose(a: &Mat3) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, cell) in row.iter_mut().enumerate() {
            *cell = a[j][i];
        }
    }
    m
}

/// A rigid transform (proper rotation + translation) mapping child-frame
/// coordinates to parent-frame coordinates: `p_parent = R * p_child + t`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Iso3 {
    rot: Mat3,
    trans: Vec3,
}

impl Default for Iso3 {
    fn default() -> Self {
        Iso3::IDENTITY
    }
}

impl Iso3 {
    /// The identity transform.
    pub const IDENTITY: Iso3 = Iso3 { rot: IDENTITY, trans: Vec3::ZERO };

    /// A pure translation.
    pub fn from_translation(t: Vec3) -> Iso3 {
        Iso3 { rot: IDENTITY, trans: t }
    }

    /// A rotation by `angle` radians about the x axis.
    pub fn rot_x(angle: f64) -> Iso3 {
        let (s, c) = angle.sin_cos();
        Iso3 { rot: [[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]], trans: Vec3::ZERO }
    }

    /// A rotation by `angle` radians about the y axis.
    pub fn rot_y(angle: f64) -> Iso3 {
        let (s, c) = angle.sin_cos();
        Iso3 { rot: [[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]], trans: Vec3::ZERO }
    }

    /// A rotation by `angle` radians about the z axis.
    pub fn rot_z(angle: f64) -> Iso3 {
        let (s, c) = angle.sin_cos();
        Iso3 { rot: [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]], trans: Vec3::ZERO }
    }

    /// URDF-style fixed-axis roll/pitch/yaw rotation `Rz(yaw) * Ry(pitch) * Rx(roll)`
    /// followed by translation `t`.
    pub fn from_rpy(t: Vec3, roll: f64, pitch: f64, yaw: f64) -> Iso3 {
        let r = Iso3::rot_z(yaw).compose(&Iso3::rot_y(pitch)).compose(&Iso3::rot_x(roll));
        Iso3 { rot: r.rot, trans: t }
    }

    /// One standard Denavit-Hartenberg link: `Rz(theta) Tz(d) Tx(a) Rx(alpha)`.
    pub fn dh(theta: f64, d: f64, a: f64, alpha: f64) -> Iso3 {
        let (st, ct) = theta.sin_cos();
        let (sa, ca) = alpha.sin_cos();
        Iso3 {
            rot: [[ct, -st * ca, st * sa], [st, ct * ca, -ct * sa], [0.0, sa, ca]],
            trans: Vec3::new(a * ct, a * st, d),
        }
    }

    /// The translation part (the child frame's origin in the parent frame).
    pub fn translation(&self) -> Vec3 {
        self.trans
    }

    /// The rotation part as a row-major matrix.
    pub fn rotation(&self) -> [[f64; 3]; 3] {
        self.rot
    }

    /// The child frame's axis `i` (0 = x, 1 = y, 2 = z) expressed in the parent
    /// frame; any `i > 2` is treated as 2.
    pub fn axis(&self, i: usize) -> Vec3 {
        let j = i.min(2);
        Vec3::new(self.rot[0][j], self.rot[1][j], self.rot[2][j])
    }

    /// `self * other`: first `other`, then `self` (parent <- self <- other).
    pub fn compose(&self, other: &Iso3) -> Iso3 {
        Iso3 {
            rot: mat_mul(&self.rot, &other.rot),
            trans: mat_vec(&self.rot, other.trans) + self.trans,
        }
    }

    /// The inverse transform (parent-to-child).
    pub fn inverse(&self) -> Iso3 {
        let rt = transpose(&self.rot);
        Iso3 { rot: rt, trans: -mat_vec(&rt, self.trans) }
    }

    /// Maps a point from child to parent coordinates.
    pub fn apply(&self, p: Vec3) -> Vec3 {
        mat_vec(&self.rot, p) + self.trans
    }

    /// Rotates a direction from child to parent coordinates (no translation).
    pub fn apply_vector(&self, v: Vec3) -> Vec3 {
        mat_vec(&self.rot, v)
    }
}

impl Mul for Iso3 {
    type Output = Iso3;
    fn mul(self, o: Iso3) -> Iso3 {
        self.compose(&o)
    }
}

/// Wraps an angle in radians into `(-pi, pi]`.
pub fn wrap_angle(a: f64) -> f64 {
    let mut r = a.rem_euclid(2.0 * PI);
    if r > PI {
        r -= 2.0 * PI;
    }
    r
}

/// A planar pose on the floor (or a table top): position in metres and heading
/// `theta` in radians, counter-clockwise from the world x axis.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pose2 {
    /// x position (m).
    pub x: f64,
    /// y position (m).
    pub y: f64,
    /// Heading (rad).
    pub theta: f64,
}

impl Pose2 {
    /// Builds a planar pose.
    pub const fn new(x: f64, y: f64, theta: f64) -> Pose2 {
        Pose2 { x, y, theta }
    }

    /// Planar Euclidean distance between the two positions (headings ignored).
    pub fn distance(&self, o: &Pose2) -> f64 {
        (self.x - o.x).hypot(self.y - o.y)
    }

    /// Absolute heading difference in `[0, pi]`.
    pub fn heading_difference(&self, o: &Pose2) -> f64 {
        wrap_angle(self.theta - o.theta).abs()
    }

    /// The 3D transform of this pose lifted to height `z` (rotation about z by `theta`).
    pub fn to_iso3(&self, z: f64) -> Iso3 {
        let r = Iso3::rot_z(self.theta);
        Iso3 { rot: r.rot, trans: Vec3::new(self.x, self.y, z) }
    }

    /// Composes planar poses: `other` is expressed in this pose's frame.
    pub fn compose(&self, other: &Pose2) -> Pose2 {
        let (s, c) = self.theta.sin_cos();
        Pose2 {
            x: self.x + c * other.x - s * other.y,
            y: self.y + s * other.x + c * other.y,
            theta: wrap_angle(self.theta + other.theta),
        }
    }

    /// True iff all fields are finite.
    pub fn is_finite(&self) -> bool {
        self.x.is_finite() && self.y.is_finite() && self.theta.is_finite()
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A tiny deterministic linear congruential generator for property checks.
    pub(crate) struct Lcg(u64);

    impl Lcg {
        pub(crate) fn new(seed: u64) -> Lcg {
            Lcg(seed)
        }
        /// Uniform in `[0, 1)`.
        pub(crate) fn unit(&mut self) -> f64 {
            self.0 = self.0.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (self.0 >> 11) as f64 / (1u64 << 53) as f64
        }
        /// Uniform in `[lo, hi)`.
        pub(crate) fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.unit()
        }
        pub(crate) fn vec3(&mut self, r: f64) -> Vec3 {
            Vec3::new(self.range(-r, r), self.range(-r, r), self.range(-r, r))
        }
        pub(crate) fn iso3(&mut self) -> Iso3 {
            Iso3::from_rpy(
                self.vec3(3.0),
                self.range(-PI, PI),
                self.range(-PI, PI),
                self.range(-PI, PI),
            )
        }
    }

    pub(crate) fn close(a: Vec3, b: Vec3, tol: f64) -> bool {
        a.distance(b) <= tol
    }

    fn iso_close(a: &Iso3, b: &Iso3, tol: f64) -> bool {
        close(a.trans, b.trans, tol)
            && (0..3).all(|i| (0..3).all(|j| (a.rot[i][j] - b.rot[i][j]).abs() <= tol))
    }

    #[test]
    fn vector_basics() {
        assert_eq!(Vec3::X.cross(Vec3::Y), Vec3::Z);
        assert_eq!(Vec3::new(3.0, 4.0, 0.0).norm(), 5.0);
        assert_eq!(Vec3::ZERO.normalized(), None);
        assert_eq!(Vec3::new(f64::NAN, 0.0, 0.0).normalized(), None);
        assert!(close(Vec3::new(0.0, 2.0, 0.0).normalized().unwrap(), Vec3::Y, 1e-15));
    }

    #[test]
    fn elementary_rotations() {
        let h = PI / 2.0;
        assert!(close(Iso3::rot_z(h).apply(Vec3::X), Vec3::Y, 1e-12));
        assert!(close(Iso3::rot_x(h).apply(Vec3::Y), Vec3::Z, 1e-12));
        assert!(close(Iso3::rot_y(h).apply(Vec3::Z), Vec3::X, 1e-12));
        // DH with only d and a is a translation.
        let t = Iso3::dh(0.0, 0.5, 0.25, 0.0);
        assert!(close(t.apply(Vec3::ZERO), Vec3::new(0.25, 0.0, 0.5), 1e-12));
    }

    #[test]
    fn compose_is_associative_and_matches_sequential_application() {
        let mut g = Lcg::new(7);
        for _ in 0..500 {
            let (a, b, c) = (g.iso3(), g.iso3(), g.iso3());
            let p = g.vec3(5.0);
            assert!(close(a.compose(&b).apply(p), a.apply(b.apply(p)), 1e-9));
            assert!(iso_close(&(a * b).compose(&c), &a.compose(&(b * c)), 1e-9));
        }
    }

    #[test]
    fn inverse_undoes_transform() {
        let mut g = Lcg::new(42);
        for _ in 0..500 {
            let a = g.iso3();
            let p = g.vec3(5.0);
            assert!(close(a.inverse().apply(a.apply(p)), p, 1e-9));
            assert!(close(a.apply(a.inverse().apply(p)), p, 1e-9));
            assert!(iso_close(&a.compose(&a.inverse()), &Iso3::IDENTITY, 1e-9));
            assert!(iso_close(&a.inverse().inverse(), &a, 1e-9));
            // Rigid: distances are preserved.
            let q = g.vec3(5.0);
            assert!((a.apply(p).distance(a.apply(q)) - p.distance(q)).abs() < 1e-9);
        }
    }

    #[test]
    fn rpy_matches_urdf_convention() {
        let (r, p, y) = (0.3, -0.7, 1.9);
        let t = Iso3::from_rpy(Vec3::ZERO, r, p, y);
        let m = Iso3::rot_z(y) * Iso3::rot_y(p) * Iso3::rot_x(r);
        assert!(iso_close(&t, &m, 1e-12));
    }

    #[test]
    fn wrap_and_pose2() {
        assert!((wrap_angle(3.0 * PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(-PI / 2.0 - 2.0 * PI) + PI / 2.0).abs() < 1e-12);
        let a = Pose2::new(1.0, 2.0, PI / 2.0);
        let b = Pose2::new(4.0, 6.0, -PI / 2.0);
        assert_eq!(a.distance(&b), 5.0);
        assert!((a.heading_difference(&b) - PI).abs() < 1e-12);
        // A point 1 m ahead of a pose facing +y lies at (x, y + 1).
        let ahead = a.compose(&Pose2::new(1.0, 0.0, 0.0));
        assert!((ahead.x - 1.0).abs() < 1e-12 && (ahead.y - 3.0).abs() < 1e-12);
        let lifted = a.to_iso3(0.7);
        assert!(close(lifted.apply(Vec3::X), Vec3::new(1.0, 3.0, 0.7), 1e-12));
        // Planar compose agrees with the lifted 3D compose.
        let mut g = Lcg::new(3);
        for _ in 0..200 {
            let p = Pose2::new(g.range(-5.0, 5.0), g.range(-5.0, 5.0), g.range(-PI, PI));
            let q = Pose2::new(g.range(-5.0, 5.0), g.range(-5.0, 5.0), g.range(-PI, PI));
            let z = p.compose(&q).to_iso3(0.0);
            assert!(iso_close(&z, &p.to_iso3(0.0).compose(&q.to_iso3(0.0)), 1e-9));
        }
    }
}
