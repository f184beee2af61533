//! Partial velocities split by where they come from, so that the mass matrix knows that
//! a rotation is orthonormal.
//!
//! A translational joint (prismatic, or the translation of a free joint) moves its whole
//! subtree along one direction that is constant in the joint's own frame `O`. Its partial
//! velocity is that direction for every body below it. Written in a body's components it
//! becomes `Cᵀ e`, and the mass matrix's `m v_r·v_s` then multiplies out to sums of
//! squared direction cosines that are 1 and 0 only because `C` is orthonormal. Kept in
//! `O`'s components instead, `e_r·e_s` is a number: calibre3's free fuselage gets the
//! translational block `m I` exactly, and the solve plan sees its zeros.
//!
//! So each velocity partial is kept as two parts: the **translational** part, as a list
//! of directions each in the frame of the joint that made it ([`FramedDirection`]), and
//! the **rotational** part `Σ ω_r × r` (body components). Their sum is the partial
//! velocity the rest of the derivation uses.

use super::kinematics::Kinematics;
use super::vec3::V3;
use crate::sym::{Id, Pool};

/// One translational joint's share of a partial velocity: a direction in that joint's
/// frame `O` (the parent's frame after the body's fixed `orient` rotations).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FramedDirection {
    /// The body whose joint this is (its `O` frame turns to `N` by
    /// [`Kinematics::joint_to_n`]).
    pub joint: usize,
    /// The direction, `O` components.
    pub local: V3,
}

/// The partial velocities of one point with respect to each speed, split into their
/// translational and rotational parts (see the module documentation).
#[derive(Clone, Debug)]
pub struct SplitPartials {
    /// Per speed: the translational directions, each in its joint's frame.
    pub framed: Vec<Vec<FramedDirection>>,
    /// Per speed: the translational part, body components (`None`: no translation).
    pub translation: Vec<Option<V3>>,
    /// Per speed: the rotational part, body components (`None`: no rotation moves it).
    pub rotation: Vec<Option<V3>>,
}

impl SplitPartials {
    /// No speed moves the point (the partials of `N`).
    pub fn none(ns: usize) -> SplitPartials {
        SplitPartials {
            framed: vec![Vec::new(); ns],
            translation: vec![None; ns],
            rotation: vec![None; ns],
        }
    }

    /// `v_r·v_s`, with the translational parts dotted in their own joints' frames.
    pub fn dot(&self, p: &mut Pool, kin: &Kinematics, r: usize, s: usize) -> Id {
        let mut terms = Vec::new();
        for a in &self.framed[r] {
            for b in &self.framed[s] {
                terms.push(framed_dot(p, kin, a, b));
            }
        }
        let (tr, ts) = (self.translation[r], self.translation[s]);
        let (rr, rs) = (self.rotation[r], self.rotation[s]);
        if let (Some(t), Some(w)) = (tr, rs) {
            terms.push(t.dot(p, &w));
        }
        if let (Some(w), Some(t)) = (rr, ts) {
            terms.push(w.dot(p, &t));
        }
        if let (Some(a), Some(b)) = (rr, rs) {
            terms.push(a.dot(p, &b));
        }
        p.sum(&terms)
    }

    /// True when speed `r` moves the point at all.
    pub fn moves(&self, r: usize) -> bool {
        self.translation[r].is_some() || self.rotation[r].is_some()
    }
}

/// `a·b` for two framed directions, in the frame of the joint nearer the root (both
/// joints move one point, so one is the other's ancestor): the rotation between them
/// involves only the bodies in between, and is a number where those turn by no coordinate.
fn framed_dot(p: &mut Pool, kin: &Kinematics, a: &FramedDirection, b: &FramedDirection) -> Id {
    if let Some(r) = kin.joint_to_joint(p, a.joint, b.joint) {
        let bb = r.mul_vec(p, &b.local);
        return a.local.dot(p, &bb);
    }
    if let Some(r) = kin.joint_to_joint(p, b.joint, a.joint) {
        let aa = r.mul_vec(p, &a.local);
        return aa.dot(p, &b.local);
    }
    let an = kin.joint_to_n(p, a.joint).mul_vec(p, &a.local);
    let bn = kin.joint_to_n(p, b.joint).mul_vec(p, &b.local);
    an.dot(p, &bn)
}

/// `a + b` of optional partials.
pub fn add_opt(p: &mut Pool, a: Option<V3>, b: Option<V3>) -> Option<V3> {
    match (a, b) {
        (Some(a), Some(b)) => Some(a.add(p, &b)),
        (a, None) => a,
        (None, b) => b,
    }
}
