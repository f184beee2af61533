//! Kinematics of the body tree, built recursively from `N` outwards.
//!
//! Every body-fixed vector is kept in the body's own frame, as Autosim does: the
//! rotation to the parent, the angular velocity and its partials, the velocity of the
//! joint origin and its partials, and the remainder accelerations (the parts that do not
//! multiply a speed derivative). Hash-consing in the pool shares every repeated
//! subexpression, so building body by body never copies a parent's expressions.

use modeldsl::{Body, Frame, Model, PointKind, PointRef};

use super::DeriveError;
use super::joint::JointMotion;
use super::lower::{cos_sin, lower_plain};
use super::rates::Rates;
use super::rolling::contact_offset;
use super::split::{FramedDirection, SplitPartials, add_opt};
use super::vec3::{M3, V3, rotation};
use crate::sym::Pool;

/// Partial (angular) velocities of one body with respect to each generalized speed;
/// `None` where the speed does not move the body.
pub type Partials = Vec<Option<V3>>;

/// The kinematics of one body.
#[derive(Clone, Debug)]
pub struct BodyKin {
    /// Rotation matrix taking body components to parent components.
    pub to_parent: M3,
    /// Rotation matrix taking body components to `N` components.
    pub to_n: M3,
    /// Position of the joint origin relative to the origin of `N`, in `N` components.
    pub pos: V3,
    /// Angular velocity in `N`, body components.
    pub omega: V3,
    /// Partial angular velocities, body components.
    pub omega_partials: Partials,
    /// Angular acceleration with every speed derivative set to zero, body components.
    pub alpha_rem: V3,
    /// Velocity of the joint origin in `N`, body components.
    pub vel: V3,
    /// Partial velocities of the joint origin, body components.
    pub vel_partials: Partials,
    /// Acceleration of the joint origin with speed derivatives set to zero, body components.
    pub acc_rem: V3,
    /// The parent body (`None`: `N`).
    pub parent: Option<usize>,
    /// The fixed `orient` rotation: components in the joint's frame `O` to parent
    /// components.
    pub orient: M3,
    /// The rotation across the joint: body components to `O` components.
    pub joint_rotation: M3,
    /// The joint origin's partial velocities split into translation and rotation.
    pub split: SplitPartials,
}

/// The kinematics of every body of a model.
#[derive(Clone, Debug)]
pub struct Kinematics {
    /// One entry per body, in model order.
    pub bodies: Vec<BodyKin>,
}

/// The full kinematic state of a point fixed in some body.
#[derive(Clone, Debug)]
pub struct PointKin {
    /// The body the point is fixed in (`None` for `N`).
    pub body: Option<usize>,
    /// Offset from the body's joint origin, body components.
    pub offset: V3,
    /// Position relative to the origin of `N`, `N` components.
    pub pos: V3,
    /// Velocity, body components.
    pub vel: V3,
    /// Partial velocities, body components.
    pub vel_partials: Partials,
    /// Remainder acceleration (speed derivatives zero), body components.
    pub acc_rem: V3,
    /// The partial velocities split into translation and rotation.
    pub split: SplitPartials,
}

fn vec3_of(p: &mut Pool, v: &modeldsl::Vec3) -> V3 {
    V3(std::array::from_fn(|i| lower_plain(p, &v[i])))
}

/// Applies `f` to each partial that is present.
fn map_partials(
    p: &mut Pool,
    parts: &Partials,
    f: &mut dyn FnMut(&mut Pool, &V3) -> V3,
) -> Partials {
    parts.iter().map(|o| o.as_ref().map(|v| f(p, v))).collect()
}

/// Adds `v` to the partial of speed `i`.
fn add_partial(p: &mut Pool, parts: &mut Partials, i: usize, v: V3) {
    parts[i] = Some(match parts[i] {
        Some(old) => old.add(p, &v),
        None => v,
    });
}

impl BodyKin {
    /// The kinematics of `N` itself, as the parent of the bodies joined to it.
    fn ground(p: &mut Pool, ns: usize) -> BodyKin {
        let zero = V3::zero(p);
        let id = M3::identity(p);
        BodyKin {
            to_parent: id,
            to_n: id,
            pos: zero,
            omega: zero,
            omega_partials: vec![None; ns],
            alpha_rem: zero,
            vel: zero,
            vel_partials: vec![None; ns],
            acc_rem: zero,
            parent: None,
            orient: id,
            joint_rotation: id,
            split: SplitPartials::none(ns),
        }
    }
}

/// The fixed rotation before a body's joint (its `orient` list): parent ← `O`.
fn fixed_orientation(p: &mut Pool, body: &Body) -> Result<M3, DeriveError> {
    let mut r_o = M3::identity(p);
    for (axis, angle) in &body.orient {
        let ax = axis_of(p, axis)?;
        let a = lower_plain(p, angle);
        let (c, s) = cos_sin(p, a);
        let r = rotation(p, ax, c, s);
        r_o = r_o.mul(p, &r);
    }
    Ok(r_o)
}

impl Kinematics {
    /// Builds the kinematics of every body of `model`.
    pub fn build(p: &mut Pool, model: &Model, rates: &Rates) -> Result<Kinematics, DeriveError> {
        let ns = model.speeds.len();
        let mut bodies: Vec<BodyKin> = Vec::with_capacity(model.bodies.len());
        for (b, body) in model.bodies.iter().enumerate() {
            let (parent, parent_index) = match body.parent {
                Frame::N => (BodyKin::ground(p, ns), None),
                Frame::Body(i) => (bodies[i].clone(), Some(i)),
            };
            let r_o = fixed_orientation(p, body)?;
            let joint = JointMotion::of(p, model, body, rates)?;
            let place = Placement {
                index: b,
                parent: parent_index,
                r_o,
            };
            bodies.push(child(p, body, &parent, &place, &joint));
        }
        Ok(Kinematics { bodies })
    }

    /// The rotation taking components in joint `b`'s frame `O` to components in joint
    /// `a`'s frame, where `a` is `b` or one of its ancestors (`None` otherwise).
    pub fn joint_to_joint(&self, p: &mut Pool, a: usize, b: usize) -> Option<M3> {
        if a == b {
            return Some(M3::identity(p));
        }
        // parent(b) ← O_b, then up the chain to a's body, then across a's joint.
        let mut r = self.bodies[b].orient;
        let mut k = self.bodies[b].parent?;
        while k != a {
            r = self.bodies[k].to_parent.mul(p, &r);
            k = self.bodies[k].parent?;
        }
        Some(self.bodies[a].joint_rotation.mul(p, &r))
    }

    /// The rotation taking components in joint `b`'s frame `O` to `N` components.
    pub fn joint_to_n(&self, p: &mut Pool, b: usize) -> M3 {
        let k = &self.bodies[b];
        let parent = match k.parent {
            Some(i) => self.bodies[i].to_n,
            None => M3::identity(p),
        };
        parent.mul(p, &k.orient)
    }

    /// The rotation taking components in `f` to `N` components.
    pub fn to_n(&self, p: &mut Pool, f: Frame) -> M3 {
        match f {
            Frame::N => M3::identity(p),
            Frame::Body(i) => self.bodies[i].to_n,
        }
    }

    /// Kinematics of a point fixed in a body (or in `N`); a wheel's contact point is the
    /// material point of the wheel that touches the ground now.
    pub fn point(&self, p: &mut Pool, model: &Model, pt: &PointRef) -> PointKin {
        let ns = model.speeds.len();
        let Frame::Body(b) = pt.frame else {
            let z = V3::zero(p);
            return PointKin {
                body: None,
                offset: z,
                pos: z,
                vel: z,
                vel_partials: vec![None; ns],
                acc_rem: z,
                split: SplitPartials::none(ns),
            };
        };
        let body = &model.bodies[b];
        let offset = match pt.which {
            PointKind::Origin => V3::zero(p),
            PointKind::Cm => vec3_of(p, &body.cm),
            PointKind::Named(k) => vec3_of(p, &body.points[k].pos),
            PointKind::Contact(w) => contact_offset(p, self, &model.wheels[w]),
        };
        self.offset_point(p, b, offset)
    }

    /// Kinematics of the point of body `b` at `offset` (body components) from its origin.
    pub fn offset_point(&self, p: &mut Pool, b: usize, offset: V3) -> PointKin {
        let k = &self.bodies[b];
        let rn = k.to_n.mul_vec(p, &offset);
        let pos = k.pos.add(p, &rn);
        let wxr = k.omega.cross(p, &offset);
        let vel = k.vel.add(p, &wxr);
        let mut vel_partials = Vec::with_capacity(k.vel_partials.len());
        for i in 0..k.vel_partials.len() {
            let mut acc = k.vel_partials[i];
            if let Some(wi) = &k.omega_partials[i] {
                let t = wi.cross(p, &offset);
                acc = Some(match acc {
                    Some(a) => a.add(p, &t),
                    None => t,
                });
            }
            vel_partials.push(acc);
        }
        let t1 = k.alpha_rem.cross(p, &offset);
        let t2 = k.omega.cross(p, &wxr);
        let acc_rem = k.acc_rem.add(p, &t1).add(p, &t2);
        let mut split = k.split.clone();
        for (i, rot) in split.rotation.iter_mut().enumerate() {
            if let Some(wi) = &k.omega_partials[i] {
                let t = wi.cross(p, &offset);
                *rot = add_opt(p, *rot, Some(t));
            }
        }
        PointKin {
            body: Some(b),
            offset,
            pos,
            vel,
            vel_partials,
            acc_rem,
            split,
        }
    }
}

/// Where a body sits in the tree: its index, its parent's and its fixed orientation
/// (parent ← `O`).
struct Placement {
    index: usize,
    parent: Option<usize>,
    r_o: M3,
}

/// The kinematics of `body` from its parent's, its placement and the motion of its joint.
fn child(
    p: &mut Pool,
    body: &Body,
    parent: &BodyKin,
    place: &Placement,
    joint: &JointMotion,
) -> BodyKin {
    let ns = parent.omega_partials.len();
    let r_o = &place.r_o;
    let to_parent = r_o.mul(p, &joint.rotation);
    let to_n = parent.to_n.mul(p, &to_parent);
    let at = vec3_of(p, &body.at);
    let od = r_o.mul_vec(p, &joint.translation);
    let r = at.add(p, &od);
    let rn = parent.to_n.mul_vec(p, &r);
    let pos = parent.pos.add(p, &rn);

    // ω_B = Cᵀ ω_P + ω_rel
    let wp_b = to_parent.tr_mul_vec(p, &parent.omega);
    let omega = wp_b.add(p, &joint.angular_velocity);
    let mut omega_partials = map_partials(p, &parent.omega_partials, &mut |p, v| {
        to_parent.tr_mul_vec(p, v)
    });
    for (i, wr) in joint.angular_velocity_partials.iter().enumerate() {
        if let Some(wr) = wr {
            add_partial(p, &mut omega_partials, i, *wr);
        }
    }
    // α_B = Cᵀ α_P + ω̇_rel + (Cᵀ ω_P) × ω_rel
    let ap_b = to_parent.tr_mul_vec(p, &parent.alpha_rem);
    let cor = wp_b.cross(p, &joint.angular_velocity);
    let alpha_rem = ap_b.add(p, &joint.angular_acc_rem).add(p, &cor);

    // v_B = Cᵀ (v_P + ω_P × r + R_o ḋ)
    let od_rate = r_o.mul_vec(p, &joint.translation_rate);
    let wxr = parent.omega.cross(p, &r);
    let vel_p = parent.vel.add(p, &wxr).add(p, &od_rate);
    let vel = to_parent.tr_mul_vec(p, &vel_p);
    let mut vel_partials = Vec::with_capacity(ns);
    let mut split = SplitPartials::none(ns);
    for i in 0..ns {
        let from_rotation = parent.omega_partials[i].map(|wi| wi.cross(p, &r));
        let mut acc = add_opt(p, parent.vel_partials[i], from_rotation);
        let from_joint = joint.translation_rate_partials[i].map(|di| r_o.mul_vec(p, &di));
        acc = add_opt(p, acc, from_joint);
        vel_partials.push(acc.map(|a| to_parent.tr_mul_vec(p, &a)));
        // The same sum, its translational and rotational parts kept apart.
        let translation = add_opt(p, parent.split.translation[i], from_joint);
        let rotation = add_opt(p, parent.split.rotation[i], from_rotation);
        split.translation[i] = translation.map(|a| to_parent.tr_mul_vec(p, &a));
        split.rotation[i] = rotation.map(|a| to_parent.tr_mul_vec(p, &a));
        split.framed[i] = parent.split.framed[i].clone();
        if let Some(local) = joint.translation_rate_partials[i] {
            split.framed[i].push(FramedDirection {
                joint: place.index,
                local,
            });
        }
    }
    // a_B = Cᵀ (a_P + α_P × r + ω_P × (ω_P × r) + 2 ω_P × R_o ḋ + R_o d̈)
    let t1 = parent.alpha_rem.cross(p, &r);
    let t2 = parent.omega.cross(p, &wxr);
    let two = p.int(2);
    let t3 = parent.omega.cross(p, &od_rate).scale(p, two);
    let t4 = r_o.mul_vec(p, &joint.translation_acc_rem);
    let acc_p = parent
        .acc_rem
        .add(p, &t1)
        .add(p, &t2)
        .add(p, &t3)
        .add(p, &t4);
    let acc_rem = to_parent.tr_mul_vec(p, &acc_p);

    BodyKin {
        to_parent,
        to_n,
        pos,
        omega,
        omega_partials,
        alpha_rem,
        vel,
        vel_partials,
        acc_rem,
        parent: place.parent,
        orient: *r_o,
        joint_rotation: joint.rotation,
        split,
    }
}

fn axis_of(p: &mut Pool, axis: &modeldsl::Vec3) -> Result<[f64; 3], DeriveError> {
    let mut out = [0.0; 3];
    for (i, e) in axis.iter().enumerate() {
        let id = lower_plain(p, e);
        out[i] = p.as_f64(id).ok_or(DeriveError::AxisNotConstant)?;
    }
    let n = (out[0] * out[0] + out[1] * out[1] + out[2] * out[2]).sqrt();
    if n == 0.0 || !n.is_finite() {
        return Err(DeriveError::AxisZero);
    }
    Ok(out.map(|x| x / n))
}
