//! What each joint kind contributes to its body's kinematics: the rotation across the
//! joint, the translation, and the relative angular velocity, with their rates, partials
//! and acceleration remainders. One function per joint kind.

use modeldsl::{Body, CoordKind, Joint, Model};

use super::DeriveError;
use super::kinematics::Partials;
use super::lower::cos_sin;
use super::rates::Rates;
use super::vec3::{M3, V3, rotation};
use crate::sym::{Id, Pool, Sym};

/// The motion a joint allows, from the frame `O` (the parent's frame after the body's
/// fixed `orient` rotations) to the body.
#[derive(Clone, Debug)]
pub struct JointMotion {
    /// Rotation taking body components to `O` components.
    pub rotation: M3,
    /// Translation of the body's origin, `O` components.
    pub translation: V3,
    /// Rate of the translation, `O` components.
    pub translation_rate: V3,
    /// Partials of the translation rate with respect to each speed.
    pub translation_rate_partials: Partials,
    /// Acceleration of the translation with speed derivatives set to zero.
    pub translation_acc_rem: V3,
    /// Angular velocity of the body relative to `O`, body components.
    pub angular_velocity: V3,
    /// Partials of the relative angular velocity with respect to each speed.
    pub angular_velocity_partials: Partials,
    /// Relative angular acceleration with speed derivatives set to zero.
    pub angular_acc_rem: V3,
}

impl JointMotion {
    /// A joint that allows no motion (also the starting point of every other kind).
    fn fixed(p: &mut Pool, ns: usize) -> JointMotion {
        let rotation = M3::identity(p);
        let translation = V3::zero(p);
        let translation_rate = V3::zero(p);
        let translation_acc_rem = V3::zero(p);
        let angular_velocity = V3::zero(p);
        let angular_acc_rem = V3::zero(p);
        JointMotion {
            rotation,
            translation,
            translation_rate,
            translation_rate_partials: vec![None; ns],
            translation_acc_rem,
            angular_velocity,
            angular_velocity_partials: vec![None; ns],
            angular_acc_rem,
        }
    }

    /// The motion of `body`'s joint.
    pub fn of(
        p: &mut Pool,
        model: &Model,
        body: &Body,
        rates: &Rates,
    ) -> Result<JointMotion, DeriveError> {
        let mut m = JointMotion::fixed(p, model.speeds.len());
        match &body.joint {
            Joint::Fixed => {}
            Joint::Revolute { axis, coord } => m.revolute(p, rates, *axis, *coord),
            Joint::Prismatic { axis, coord } => m.prismatic(p, rates, *axis, *coord),
            Joint::Free { coords } => {
                let speeds = joint_speeds(model, body, coords)?;
                m.free(p, rates, coords, &speeds);
            }
            Joint::Spherical { coords } => {
                let speeds = joint_speeds(model, body, coords)?;
                m.spherical(p, rates, coords, &speeds);
            }
            Joint::FreeQuaternion { coords } => {
                let speeds = joint_speeds(model, body, coords)?;
                m.free_quaternion(p, rates, coords, &speeds);
            }
        }
        Ok(m)
    }

    /// A rotation about the unit `axis` by coordinate `coord`.
    fn revolute(&mut self, p: &mut Pool, rates: &Rates, axis: [f64; 3], coord: usize) {
        let q = p.sym(Sym::Coord(coord as u32));
        let (c, s) = cos_sin(p, q);
        self.rotation = rotation(p, axis, c, s);
        let a = V3::num(p, axis);
        self.angular_velocity = a.scale(p, rates.rate[coord]);
        for &(i, k) in &rates.partials[coord] {
            self.angular_velocity_partials[i] = Some(a.scale(p, k));
        }
        self.angular_acc_rem = a.scale(p, rates.accel_rem[coord]);
    }

    /// A translation along the unit `axis` by coordinate `coord`.
    fn prismatic(&mut self, p: &mut Pool, rates: &Rates, axis: [f64; 3], coord: usize) {
        let q = p.sym(Sym::Coord(coord as u32));
        let a = V3::num(p, axis);
        self.translation = a.scale(p, q);
        self.translation_rate = a.scale(p, rates.rate[coord]);
        for &(i, k) in &rates.partials[coord] {
            self.translation_rate_partials[i] = Some(a.scale(p, k));
        }
        self.translation_acc_rem = a.scale(p, rates.accel_rem[coord]);
    }

    /// Six coordinates `(x, y, z, yaw, pitch, roll)`: a translation in `O` and the 3-2-1
    /// rotation `O ← body = Rz(yaw) Ry(pitch) Rx(roll)`; the joint speeds are the
    /// translation rates (`O` components) and the body-axis angular velocity.
    fn free(&mut self, p: &mut Pool, rates: &Rates, coords: &[usize; 6], speeds: &[usize; 6]) {
        let q: Vec<Id> = coords
            .iter()
            .map(|&c| p.sym(Sym::Coord(c as u32)))
            .collect();
        self.translation = V3([q[0], q[1], q[2]]);
        let translational = [speeds[0], speeds[1], speeds[2]];
        let motion = JointSpeedVector::of(p, rates, translational);
        self.translation_rate = motion.value;
        self.translation_rate_partials = motion.partials;
        self.translation_acc_rem = motion.acc_rem;
        self.rotate_321(
            p,
            rates,
            [q[3], q[4], q[5]],
            [speeds[3], speeds[4], speeds[5]],
        );
    }

    /// Seven coordinates `(x, y, z, e0, e1, e2, e3)`: a translation in `O` and the rotation
    /// of the quaternion `e / |e|`; the joint speeds are the translation rates (`O`
    /// components), the body-axis angular velocity and the quaternion's norm rate, which
    /// moves nothing.
    fn free_quaternion(
        &mut self,
        p: &mut Pool,
        rates: &Rates,
        coords: &[usize; 7],
        speeds: &[usize; 7],
    ) {
        let q = coords.map(|c| p.sym(Sym::Coord(c as u32)));
        self.translation = V3([q[0], q[1], q[2]]);
        let motion = JointSpeedVector::of(p, rates, [speeds[0], speeds[1], speeds[2]]);
        self.translation_rate = motion.value;
        self.translation_rate_partials = motion.partials;
        self.translation_acc_rem = motion.acc_rem;
        let turning = JointSpeedVector::of(p, rates, [speeds[3], speeds[4], speeds[5]]);
        self.angular_velocity = turning.value;
        self.angular_velocity_partials = turning.partials;
        self.angular_acc_rem = turning.acc_rem;
        self.rotation = quaternion_rotation(p, [q[3], q[4], q[5], q[6]]);
    }

    /// Three coordinates `(yaw, pitch, roll)`: the free joint's rotation alone, about the
    /// joint origin; the joint speeds are the body-axis angular velocity.
    fn spherical(&mut self, p: &mut Pool, rates: &Rates, coords: &[usize; 3], speeds: &[usize; 3]) {
        let q = coords.map(|c| p.sym(Sym::Coord(c as u32)));
        self.rotate_321(p, rates, q, *speeds);
    }

    /// The 3-2-1 rotation `O ← body = Rz(yaw) Ry(pitch) Rx(roll)` of the angles `q`, with
    /// the body-axis angular velocity the joint speeds `speeds`.
    fn rotate_321(&mut self, p: &mut Pool, rates: &Rates, q: [Id; 3], speeds: [usize; 3]) {
        let motion = JointSpeedVector::of(p, rates, speeds);
        self.angular_velocity = motion.value;
        self.angular_velocity_partials = motion.partials;
        self.angular_acc_rem = motion.acc_rem;
        let mut r = M3::identity(p);
        for (k, ax) in [
            (0, [0.0, 0.0, 1.0]),
            (1, [0.0, 1.0, 0.0]),
            (2, [1.0, 0.0, 0.0]),
        ] {
            let (c, s) = cos_sin(p, q[k]);
            let rk = rotation(p, ax, c, s);
            r = r.mul(p, &rk);
        }
        self.rotation = r;
    }
}

/// The speeds of a free (or spherical) joint's coordinates. The language already refuses
/// to drive or constrain such a coordinate (with the file position); this is the one place
/// the derivation relies on it, so a model built otherwise gets an error, not a panic.
pub fn joint_speeds<const N: usize>(
    model: &Model,
    body: &Body,
    coords: &[usize; N],
) -> Result<[usize; N], DeriveError> {
    let mut speeds = [0usize; N];
    for (k, &c) in coords.iter().enumerate() {
        match &model.coords[c].kind {
            CoordKind::Free { speed } => speeds[k] = *speed,
            _ => {
                return Err(DeriveError::FreeJointCoordinate {
                    coord: model.coords[c].name.clone(),
                    body: body.name.clone(),
                });
            }
        }
    }
    Ok(speeds)
}

/// Three joint speeds as the components of one vector (a free joint's translation rate,
/// a free or spherical joint's angular velocity), with its partials with respect to the
/// generalized speeds and its derivative's remainder.
struct JointSpeedVector {
    value: V3,
    partials: Partials,
    acc_rem: V3,
}

impl JointSpeedVector {
    /// The joint speeds `speeds` of `rates`: unit partials where they are generalized
    /// speeds themselves, and otherwise the derivatives of their definitions' solution.
    fn of(p: &mut Pool, rates: &Rates, speeds: [usize; 3]) -> JointSpeedVector {
        let ns = rates.joint_speed.len();
        let value = V3(speeds.map(|s| rates.joint_speed[s]));
        let acc_rem = V3(speeds.map(|s| rates.joint_speed_rem[s]));
        let mut partials: Partials = vec![None; ns];
        let plain = speeds
            .iter()
            .all(|&s| rates.joint_speed[s] == p.sym(Sym::Speed(s as u32)));
        if plain {
            for (k, &speed) in speeds.iter().enumerate() {
                let mut e = [0.0; 3];
                e[k] = 1.0;
                partials[speed] = Some(V3::num(p, e));
            }
        } else {
            for (i, slot) in partials.iter_mut().enumerate() {
                let d = value.0.map(|c| p.diff(c, Sym::Speed(i as u32)));
                if d.iter().any(|&c| !p.is_zero(c)) {
                    *slot = Some(V3(d));
                }
            }
        }
        JointSpeedVector {
            value,
            partials,
            acc_rem,
        }
    }
}

/// The rotation `O ← body` of the quaternion `e = (e0, e1, e2, e3)` (`e0` the scalar part),
/// normalised: `R = [(e0² − e_v·e_v) I + 2 e_v e_vᵀ + 2 e0 [e_v×]] / |e|²`.
fn quaternion_rotation(p: &mut Pool, e: [Id; 4]) -> M3 {
    let sq = e.map(|x| p.powi(x, 2));
    let norm = p.sum(&sq);
    let inv = p.powi(norm, -1);
    let two = p.int(2);
    let pair = |p: &mut Pool, a: usize, b: usize, sign: i64| {
        let s = p.int(sign);
        p.product(&[two, s, e[a], e[b]])
    };
    let diag = |p: &mut Pool, k: usize| {
        let terms: Vec<Id> = (0..4)
            .map(|j| {
                if j == 0 || j == k {
                    sq[j]
                } else {
                    p.neg(sq[j])
                }
            })
            .collect();
        p.sum(&terms)
    };
    let mut r = [[p.zero(); 3]; 3];
    for (i, row) in r.iter_mut().enumerate() {
        row[i] = diag(p, i + 1);
    }
    // Off the diagonal: 2 (e_i e_j ∓ e0 e_k), the sign that of the cross product's.
    let off = [
        (0, 1, 3, -1),
        (0, 2, 2, 1),
        (1, 0, 3, 1),
        (1, 2, 1, -1),
        (2, 0, 2, -1),
        (2, 1, 1, 1),
    ];
    for (i, j, k, sign) in off {
        let a = pair(p, i + 1, j + 1, 1);
        let b = pair(p, 0, k, sign);
        r[i][j] = p.add(a, b);
    }
    for row in &mut r {
        for x in row.iter_mut() {
            *x = p.mul(*x, inv);
        }
    }
    M3(r)
}
