//! Joint reactions: the force and moment a body's parent exerts on it through its joint.
//!
//! Kane's method leaves the constraint forces out of the equations of motion; to recover
//! them one may add auxiliary speeds that violate the joint and read the extra equations.
//! Those equations are Newton's and Euler's laws for the body and everything it carries,
//! which is what this module writes directly. With `S` the body's subtree (itself and all
//! its descendants), `O` its joint origin and `g` gravity:
//!
//! - force: `R = Σ_S m (a_cm − g) − Σ F_ext`
//! - moment about `O`: `T = Σ_S [Ḣ + (r_cm − r_O) × m (a_cm − g)] − Σ [(r_P − r_O) × F_ext + M_ext]`
//!
//! where `F_ext` and `M_ext` are the applied loads on bodies of `S` (a force element whose
//! action and reaction both act in `S` cancels, and is skipped), and `Ḣ = I α + ω × I ω`. Joint springs,
//! dampers and drives inside `S` are internal; the body's own are transmitted by its joint
//! and so are part of `R` and `T`. The results contain speed derivatives, so only outputs
//! use them.

use modeldsl::{Frame, Model, PointKind, PointRef};

use super::forces::{LoadKind, applied_loads};
use super::kinematics::{Kinematics, Partials};
use super::lower::lower_plain;
use super::vec3::{M3, V3};
use crate::sym::{Pool, Sym};

/// The load a joint transmits to its body, `N` components.
#[derive(Clone, Copy, Debug)]
pub struct JointLoad {
    /// The force on the body.
    pub force_n: V3,
    /// The moment on the body about its joint origin.
    pub moment_n: V3,
}

/// The force and moment that body `b`'s joint transmits to it.
pub fn joint_load(
    p: &mut Pool,
    model: &Model,
    kin: &Kinematics,
    gravity: &V3,
    b: usize,
) -> JointLoad {
    let subtree = subtree(model, b);
    let origin = kin.bodies[b].pos;
    let ns = model.speeds.len();
    let mut force = V3::zero(p);
    let mut moment = V3::zero(p);
    for &c in &subtree {
        let body = &model.bodies[c];
        let k = &kin.bodies[c];
        let mass = lower_plain(p, &body.mass);
        if !p.is_zero(mass) {
            let cm = kin.point(
                p,
                model,
                &PointRef {
                    frame: Frame::Body(c),
                    which: PointKind::Cm,
                },
            );
            let acc_b = with_speed_dots(p, cm.acc_rem, &cm.vel_partials, ns);
            let acc = k.to_n.mul_vec(p, &acc_b);
            let free_fall = acc.sub(p, gravity);
            let inertial = free_fall.scale(p, mass);
            force = force.add(p, &inertial);
            let arm = cm.pos.sub(p, &origin);
            let about = arm.cross(p, &inertial);
            moment = moment.add(p, &about);
        }
        let inertia = M3(std::array::from_fn(|i| {
            std::array::from_fn(|j| lower_plain(p, &body.inertia[i][j]))
        }));
        if inertia.0.iter().flatten().all(|&e| p.is_zero(e)) {
            continue;
        }
        let alpha = with_speed_dots(p, k.alpha_rem, &k.omega_partials, ns);
        let ia = inertia.mul_vec(p, &alpha);
        let iw = inertia.mul_vec(p, &k.omega);
        let gyro = k.omega.cross(p, &iw);
        let h_dot_b = ia.add(p, &gyro);
        let h_dot = k.to_n.mul_vec(p, &h_dot_b);
        moment = moment.add(p, &h_dot);
    }
    let inside = |on: Frame| matches!(on, Frame::Body(c) if subtree.contains(&c));
    let loads = applied_loads(p, model, kin, gravity);
    for load in &loads {
        // An element's loads are action and reaction when it has two (a line force, or
        // a force or moment with `react`); with both inside the subtree they cancel. A
        // load without a reaction in the model comes from outside.
        let mut element = loads.iter().filter(|l| l.element == load.element);
        let internal = element.clone().count() == 2 && element.all(|l| inside(l.on));
        if internal || !inside(load.on) {
            continue;
        }
        match &load.kind {
            LoadKind::Force { at, force_n } => {
                force = force.sub(p, force_n);
                let arm = at.pos.sub(p, &origin);
                let about = arm.cross(p, force_n);
                moment = moment.sub(p, &about);
            }
            LoadKind::Moment { moment_n } => moment = moment.sub(p, moment_n),
        }
    }
    JointLoad {
        force_n: force,
        moment_n: moment,
    }
}

/// Body `b` and all its descendants, in model order (parents before children).
fn subtree(model: &Model, b: usize) -> Vec<usize> {
    let mut members = vec![b];
    for (c, body) in model.bodies.iter().enumerate().skip(b + 1) {
        if let Frame::Body(parent) = body.parent
            && members.contains(&parent)
        {
            members.push(c);
        }
    }
    members
}

/// `rem + Σ partial_i u_i'`.
pub fn with_speed_dots(p: &mut Pool, rem: V3, partials: &Partials, ns: usize) -> V3 {
    let mut out = rem;
    for (i, part) in partials.iter().enumerate().take(ns) {
        if let Some(v) = part {
            let ud = p.sym(Sym::SpeedDot(i as u32));
            let t = v.scale(p, ud);
            out = out.add(p, &t);
        }
    }
    out
}
