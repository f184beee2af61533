//! Generalized active forces `F_r` of joint springs and dampers, line spring-dampers,
//! point forces and moments (gravity is added with the inertia forces, per body).

use modeldsl::{Body, ForceKind, Frame, Joint, Model};

use super::KinCtx;
use super::kinematics::{Kinematics, PointKin};
use super::lower::{lower, lower_plain};
use super::rates::Rates;
use super::vec3::V3;
use crate::sym::{Id, Pool, Sym};

/// A load one force element applies to one body (or to `N`): a force at a point of it,
/// or a moment.
#[derive(Clone, Debug)]
pub struct Load {
    /// The force element, by index into [`Model::forces`].
    pub element: usize,
    /// What the load acts on.
    pub on: Frame,
    /// What acts on it.
    pub kind: LoadKind,
}

/// The two kinds of [`Load`].
#[derive(Clone, Debug)]
pub enum LoadKind {
    /// A force, `N` components, acting at a point fixed in the body.
    Force {
        /// Where it acts.
        at: PointKin,
        /// The force, `N` components.
        force_n: V3,
    },
    /// A moment, `N` components.
    Moment {
        /// The moment, `N` components.
        moment_n: V3,
    },
}

/// The loads of every force element (line spring-dampers, point forces and moments with
/// their reactions), in model order. Joint springs and dampers act through the joint
/// coordinate instead (see [`active_forces`]); gravity acts with the inertia forces.
pub fn applied_loads(p: &mut Pool, model: &Model, kin: &Kinematics, gravity: &V3) -> Vec<Load> {
    let mut loads = Vec::new();
    for (element, force) in model.forces.iter().enumerate() {
        let mut push_force = |at: PointKin, force_n: V3| {
            let on = at.body.map_or(Frame::N, Frame::Body);
            loads.push(Load {
                element,
                on,
                kind: LoadKind::Force { at, force_n },
            });
        };
        match &force.kind {
            ForceKind::Line { a, b, k, c, length } => {
                let pa = kin.point(p, model, a);
                let pb = kin.point(p, model, b);
                let va = vel_in_n(p, kin, &pa);
                let vb = vel_in_n(p, kin, &pb);
                let d = pb.pos.sub(p, &pa.pos);
                let len2 = d.dot(p, &d);
                let len = p.sqrt(len2);
                let inv = p.powi(len, -1);
                let e = d.scale(p, inv);
                let dv = vb.sub(p, &va);
                let len_rate = e.dot(p, &dv);
                let (k, c, l0) = (lower_plain(p, k), lower_plain(p, c), lower_plain(p, length));
                let stretch = p.sub(len, l0);
                let ts = p.mul(k, stretch);
                let td = p.mul(c, len_rate);
                let tension = p.add(ts, td);
                // Force on b is −T e, on a is +T e.
                let on_b = e.scale(p, tension).neg(p);
                let on_a = e.scale(p, tension);
                push_force(pb, on_b);
                push_force(pa, on_a);
            }
            ForceKind::Point {
                at,
                vector,
                frame,
                react,
            } => {
                let f_n = vector_in_n(p, model, kin, gravity, vector, *frame);
                let pk = kin.point(p, model, at);
                if let Some(Frame::Body(r)) = react {
                    // The reaction acts at the point of `r` that coincides with `at`.
                    let rk = &kin.bodies[*r];
                    let rel = pk.pos.sub(p, &rk.pos);
                    let offset = rk.to_n.tr_mul_vec(p, &rel);
                    let coincident = kin.offset_point(p, *r, offset);
                    let back = f_n.neg(p);
                    push_force(pk, f_n);
                    push_force(coincident, back);
                } else {
                    push_force(pk, f_n);
                }
            }
            ForceKind::Moment {
                on,
                vector,
                frame,
                react,
            } => {
                let t_n = vector_in_n(p, model, kin, gravity, vector, *frame);
                let mut push_moment = |on: Frame, moment_n: V3| {
                    loads.push(Load {
                        element,
                        on,
                        kind: LoadKind::Moment { moment_n },
                    });
                };
                if let Some(r) = react {
                    let back = t_n.neg(p);
                    push_moment(*on, t_n);
                    push_moment(*r, back);
                } else {
                    push_moment(*on, t_n);
                }
            }
        }
    }
    loads
}

/// Adds every active force's contribution to `f_terms[r]`.
pub fn active_forces(
    p: &mut Pool,
    model: &Model,
    rates: &Rates,
    kin: &Kinematics,
    gravity: &V3,
    f_terms: &mut [Vec<Id>],
) {
    for body in &model.bodies {
        joint_spring_damper(p, body, rates, f_terms);
    }
    for load in applied_loads(p, model, kin, gravity) {
        let Frame::Body(b) = load.on else { continue };
        match &load.kind {
            LoadKind::Force { at, force_n } => apply_point_force(p, kin, at, force_n, f_terms),
            LoadKind::Moment { moment_n } => apply_moment(p, kin, b, moment_n, f_terms),
        }
    }
}

/// Joint spring `−k (q − q₀)` and damper `−c q'` acting through the joint coordinate's
/// rate partials (so a dependent coordinate's spring acts on the speeds it depends on).
fn joint_spring_damper(p: &mut Pool, body: &Body, rates: &Rates, f_terms: &mut [Vec<Id>]) {
    let coord = match body.joint {
        Joint::Revolute { coord, .. } | Joint::Prismatic { coord, .. } => coord,
        _ => return,
    };
    let mut tau = Vec::new();
    if let Some(s) = &body.spring {
        let k = lower_plain(p, &s.k);
        let free = lower_plain(p, &s.free);
        let q = p.sym(Sym::Coord(coord as u32));
        let dq = p.sub(q, free);
        let t = p.mul(k, dq);
        tau.push(p.neg(t));
    }
    if let Some(c) = &body.damper {
        let c = lower_plain(p, c);
        let t = p.mul(c, rates.rate[coord]);
        tau.push(p.neg(t));
    }
    if tau.is_empty() {
        return;
    }
    let tau = p.sum(&tau);
    for &(r, partial) in &rates.partials[coord] {
        f_terms[r].push(p.mul(tau, partial));
    }
}

fn vel_in_n(p: &mut Pool, kin: &Kinematics, pk: &PointKin) -> V3 {
    match pk.body {
        None => V3::zero(p),
        Some(b) => kin.bodies[b].to_n.mul_vec(p, &pk.vel),
    }
}

fn vector_in_n(
    p: &mut Pool,
    model: &Model,
    kin: &Kinematics,
    gravity: &V3,
    v: &modeldsl::Vec3,
    f: Frame,
) -> V3 {
    let mut ctx = KinCtx {
        model,
        kin,
        gravity: *gravity,
    };
    let local = V3(std::array::from_fn(|i| lower(p, &v[i], &mut ctx)));
    let r = kin.to_n(p, f);
    r.mul_vec(p, &local)
}

/// `F · v_r` for a force `F` (in `N` components) acting at the point `pk`.
fn apply_point_force(
    p: &mut Pool,
    kin: &Kinematics,
    pk: &PointKin,
    f_n: &V3,
    f_terms: &mut [Vec<Id>],
) {
    let Some(b) = pk.body else { return };
    let f_b = kin.bodies[b].to_n.tr_mul_vec(p, f_n);
    for (r, vr) in pk.vel_partials.iter().enumerate() {
        if let Some(vr) = vr {
            f_terms[r].push(f_b.dot(p, vr));
        }
    }
}

/// `T · ω_r` for a moment `T` (in `N` components) acting on body `b`.
fn apply_moment(p: &mut Pool, kin: &Kinematics, b: usize, t_n: &V3, f_terms: &mut [Vec<Id>]) {
    let k = &kin.bodies[b];
    let t_b = k.to_n.tr_mul_vec(p, t_n);
    for (r, wr) in k.omega_partials.iter().enumerate() {
        if let Some(wr) = wr {
            f_terms[r].push(t_b.dot(p, wr));
        }
    }
}
