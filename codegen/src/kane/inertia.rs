//! Generalized inertia forces `F_r*` (with the gravity force on each mass centre, which
//! uses the same partial velocities): the mass-matrix terms `m v_r·v_s + ω_r·I·ω_s` and
//! the forcing terms of each body. The other active forces are in `forces.rs`.

use modeldsl::{Frame, Model, PointRef};

use super::kinematics::Kinematics;
use super::lower::lower_plain;
use super::vec3::{M3, V3};
use crate::sym::{Id, Pool};

/// Adds each body's inertia (and gravity) terms: `m_terms[r][s]` (for `s ≥ r`) to the
/// mass matrix and `f_terms[r]` to the forcing, with `gravity` in `N` components.
pub fn inertia_forces(
    p: &mut Pool,
    model: &Model,
    kin: &Kinematics,
    gravity: &V3,
    m_terms: &mut [Vec<Vec<Id>>],
    f_terms: &mut [Vec<Id>],
) {
    let n = model.speeds.len();
    for (b, body) in model.bodies.iter().enumerate() {
        let mass = lower_plain(p, &body.mass);
        let inertia: [[Id; 3]; 3] =
            std::array::from_fn(|i| std::array::from_fn(|j| lower_plain(p, &body.inertia[i][j])));
        let inertia = M3(inertia);
        let no_mass = p.is_zero(mass);
        let no_inertia = inertia.0.iter().flatten().all(|&e| p.is_zero(e));
        if no_mass && no_inertia {
            continue;
        }
        let cm_pt = PointRef {
            frame: Frame::Body(b),
            which: modeldsl::PointKind::Cm,
        };
        let cm = kin.point(p, model, &cm_pt);
        let k = &kin.bodies[b];
        // Translational part. The mass terms take the translational partials in their
        // joints' frames (see `split`), so that a rotation's orthonormality is built in;
        // the forcing is one dot product per speed with the net force, whose components
        // all speeds share (splitting gravity off as well costs calibre3 57 operations
        // after CSE and the pendulum on a cart 7 at n = 8, measured).
        if !no_mass {
            let g_b = k.to_n.tr_mul_vec(p, gravity);
            let grav = g_b.scale(p, mass);
            let inertial = cm.acc_rem.scale(p, mass);
            let net = grav.sub(p, &inertial);
            for r in 0..n {
                let Some(vr) = cm.vel_partials[r] else {
                    continue;
                };
                f_terms[r].push(vr.dot(p, &net));
                for (s, terms) in m_terms[r].iter_mut().enumerate().skip(r) {
                    if !cm.split.moves(s) {
                        continue;
                    }
                    let d = cm.split.dot(p, kin, r, s);
                    terms.push(p.mul(mass, d));
                }
            }
        }
        // Rotational part: T* = −(I α + ω × I ω).
        if !no_inertia {
            let iw = inertia.mul_vec(p, &k.omega);
            let ia = inertia.mul_vec(p, &k.alpha_rem);
            let gyro = k.omega.cross(p, &iw);
            let torque = ia.add(p, &gyro).neg(p);
            for r in 0..n {
                let Some(wr) = k.omega_partials[r] else {
                    continue;
                };
                f_terms[r].push(wr.dot(p, &torque));
                let iwr = inertia.mul_vec(p, &wr);
                for (s, ws) in k.omega_partials.iter().enumerate().skip(r) {
                    let Some(ws) = ws else { continue };
                    m_terms[r][s].push(ws.dot(p, &iwr));
                }
            }
        }
    }
}
