//! Rolling wheels: where a wheel touches the ground, and the check that a wheel the body
//! chain holds on the ground does stay on it.
//!
//! A wheel is a thin disc of radius `r` about its body's origin, normal to its axle `a`
//! (body components). With `n` the downward direction in body components, the rim's
//! lowest point lies along `w = n − (n·a) a`, the part of `n` in the wheel's plane:
//!
//! `r_contact = r w / |w|`
//!
//! defined unless the wheel lies flat (`w = 0`). The contact point is the wheel's material
//! point there, so its velocity is `v_origin + ω × r_contact`: the slip velocity.

use modeldsl::{Frame, Model, PointKind, PointRef, Wheel};

use super::DeriveError;
use super::kinematics::Kinematics;
use super::lower::lower_plain;
use super::vec3::V3;
use crate::sym::{Pool, Sym};

/// The contact point of `wheel` as an offset from its body's origin, in body components.
pub fn contact_offset(p: &mut Pool, kin: &Kinematics, wheel: &Wheel) -> V3 {
    let to_n = kin.bodies[wheel.body].to_n;
    let down_n = V3::num(p, wheel.down);
    let down = to_n.tr_mul_vec(p, &down_n);
    let axle = V3::num(p, wheel.axle);
    let along_axle = down.dot(p, &axle);
    let axial = axle.scale(p, along_axle);
    let in_plane = down.sub(p, &axial);
    let length_squared = in_plane.dot(p, &in_plane);
    let length = p.sqrt(length_squared);
    let radius = lower_plain(p, &wheel.radius);
    let scale = p.div(radius, length);
    in_plane.scale(p, scale)
}

/// The states at which a wheel without `height` is checked to touch the ground: every
/// coordinate at a spread of values, the parameters at their defaults.
const PROBES: [f64; 3] = [0.3, -0.7, 1.1];

/// Checks that every wheel without a `height` constraint touches the ground in every
/// configuration: its contact's depth below the ground, at the default parameters and a
/// few configurations, is zero to rounding.
pub fn check_on_ground(p: &mut Pool, model: &Model, kin: &Kinematics) -> Result<(), DeriveError> {
    for (w, wheel) in model.wheels.iter().enumerate() {
        if wheel.height {
            continue;
        }
        let contact = kin.point(
            p,
            model,
            &PointRef {
                frame: Frame::Body(wheel.body),
                which: PointKind::Contact(w),
            },
        );
        let down = V3::num(p, wheel.down);
        let depth = contact.pos.dot(p, &down);
        let radius = lower_plain(p, &wheel.radius);
        for (k, probe) in PROBES.iter().enumerate() {
            let env = |s: Sym| match s {
                Sym::Param(i) => model.params[i as usize].value,
                Sym::Coord(j) => probe * (1.0 + 0.37 * (j as f64 + k as f64).sin()),
                _ => 0.0,
            };
            let (d, r) = (p.eval(depth, &env), p.eval(radius, &env));
            let on_ground = d.abs() <= 1e-9 * r.abs().max(1.0);
            if !on_ground {
                return Err(DeriveError::WheelOffGround {
                    wheel: model.bodies[wheel.body].name.clone(),
                });
            }
        }
    }
    Ok(())
}
