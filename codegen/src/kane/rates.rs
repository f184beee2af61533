//! Coordinate rates: the kinematical equations `q' = W(q) u` of the free coordinates, the
//! known rates of driven coordinates, and the rates of coordinates made dependent by an
//! explicit constraint, with their partials with respect to the speeds and the
//! remainders of their derivatives (the part that does not multiply a speed derivative).
//!
//! Time derivatives are total: besides `t`, the coordinates and the speeds, an expression
//! may depend on the slots of a signal (`y`, `y_dot`, `y_ddot`, inputs of the model), and
//! `d/dt` takes `y → y_dot → y_ddot`. The third derivative of a signal is not available,
//! so an expression that depends on `y_ddot` cannot be differentiated: a driven expression
//! may use a signal's value only, and its rate and acceleration then use the other two.

use std::collections::HashMap;

use modeldsl::{CoordKind, Joint, Model};

use super::joint::joint_speeds;
use super::lower::lower_plain;
use super::{DeriveError, DrivenSignal};
use crate::sym::{Id, Pool, Sym};

/// Rates of every coordinate of a model.
#[derive(Clone, Debug)]
pub struct Rates {
    /// `q_j'` for every coordinate, in terms of coordinates, speeds, time and parameters.
    pub rate: Vec<Id>,
    /// Non-zero `∂q_j'/∂u_i` as (speed index, expression) pairs.
    pub partials: Vec<Vec<(usize, Id)>>,
    /// `q_j''` with every speed derivative set to zero.
    pub accel_rem: Vec<Id>,
    /// For a driven or dependent coordinate, its value in terms of the free coordinates,
    /// time, parameters and inputs (other dependent coordinates substituted).
    pub value: Vec<Option<Id>>,
    /// The joints' own speeds (the rate of a one-coordinate joint's coordinate, a free or
    /// spherical joint's velocity components), by speed index, in terms of the
    /// generalized speeds: the speed itself unless the model chooses its speeds
    /// (`speed NAME = EXPR`), when it solves the definitions.
    pub joint_speed: Vec<Id>,
    /// The time derivative of each joint speed with the speed derivatives set to zero
    /// (zero where it is the generalized speed itself).
    pub joint_speed_rem: Vec<Id>,
}

impl Rates {
    /// The total time derivative of `e`, with the speed derivatives set to zero when
    /// `with_udot` is false. An error names the signal whose third derivative it would need.
    pub fn dt(
        &self,
        p: &mut Pool,
        model: &Model,
        e: Id,
        with_udot: bool,
    ) -> Result<Id, DeriveError> {
        dt_with(p, model, &self.rate, e, with_udot).map_err(|s| DeriveError::ThirdDerivative {
            signal: model.signals[s].name.clone(),
        })
    }

    /// Builds the rates of every coordinate of `model`, its joints' speeds the generalized
    /// speeds themselves.
    pub fn build(p: &mut Pool, model: &Model) -> Result<Rates, DeriveError> {
        let plain = (0..model.speeds.len())
            .map(|i| p.sym(Sym::Speed(i as u32)))
            .collect();
        Rates::build_with(p, model, plain)
    }

    /// Builds the rates of every coordinate of `model`, with `joint_speed[i]` the joint
    /// speed of index `i` in terms of the generalized speeds.
    pub fn build_with(
        p: &mut Pool,
        model: &Model,
        joint_speed: Vec<Id>,
    ) -> Result<Rates, DeriveError> {
        let nc = model.coords.len();
        let zero = p.zero();
        let mut w = Work {
            rate: vec![None; nc],
            partials: vec![Vec::new(); nc],
            accel_rem: vec![zero; nc],
            value: vec![None; nc],
        };
        free_rates(p, model, &joint_speed, &mut w)?;
        driven_rates(p, model, &mut w)?;
        dependent_rates(p, model, &mut w)?;
        free_remainders(p, model, &mut w)?;
        let Work {
            rate,
            partials,
            accel_rem,
            value,
        } = w;
        let rate: Vec<Id> = rate.into_iter().map(|r| r.unwrap_or(zero)).collect();
        let mut joint_speed_rem = Vec::with_capacity(joint_speed.len());
        for (i, &js) in joint_speed.iter().enumerate() {
            let rem = if js == p.sym(Sym::Speed(i as u32)) {
                zero
            } else {
                dt_with(p, model, &rate, js, false).map_err(|s| {
                    DeriveError::FreeRateUsesSignal {
                        coord: model.speeds[i].name.clone(),
                        signal: model.signals[s].name.clone(),
                    }
                })?
            };
            joint_speed_rem.push(rem);
        }
        Ok(Rates {
            rate,
            partials,
            accel_rem,
            value,
            joint_speed,
            joint_speed_rem,
        })
    }
}

/// The rates under construction: one entry per coordinate.
struct Work {
    rate: Vec<Option<Id>>,
    partials: Vec<Vec<(usize, Id)>>,
    accel_rem: Vec<Id>,
    value: Vec<Option<Id>>,
}

/// Free coordinates: q' = s for one-coordinate joints (`s` the joint speed); free joints
/// follow the 3-2-1 angle rates of the body-axis angular velocity.
fn free_rates(
    p: &mut Pool,
    model: &Model,
    joint_speed: &[Id],
    w: &mut Work,
) -> Result<(), DeriveError> {
    let nc = model.coords.len();
    let zero = p.zero();
    let Work { rate, partials, .. } = w;
    for body in &model.bodies {
        match &body.joint {
            Joint::Revolute { coord, .. } | Joint::Prismatic { coord, .. } => {
                if let CoordKind::Free { speed } = model.coords[*coord].kind {
                    rate[*coord] = Some(joint_speed[speed]);
                    if joint_speed[speed] == p.sym(Sym::Speed(speed as u32)) {
                        let one = p.one();
                        partials[*coord] = vec![(speed, one)];
                    }
                }
            }
            Joint::Free { coords } => {
                let speeds = joint_speeds(model, body, coords)?;
                let mut u = [zero; 6];
                for (k, &speed) in speeds.iter().enumerate() {
                    u[k] = joint_speed[speed];
                }
                for k in 0..3 {
                    rate[coords[k]] = Some(u[k]);
                }
                let angles = [coords[3], coords[4], coords[5]];
                euler_321_rates(p, angles, [u[3], u[4], u[5]], rate);
            }
            Joint::Spherical { coords } => {
                let speeds = joint_speeds(model, body, coords)?;
                let u = speeds.map(|s| joint_speed[s]);
                euler_321_rates(p, *coords, u, rate);
            }
            Joint::FreeQuaternion { coords } => {
                let speeds = joint_speeds(model, body, coords)?;
                let u = speeds.map(|s| joint_speed[s]);
                for k in 0..3 {
                    rate[coords[k]] = Some(u[k]);
                }
                let e = [coords[3], coords[4], coords[5], coords[6]];
                quaternion_rates(p, e, [u[3], u[4], u[5]], u[6], rate);
            }
            Joint::Fixed => {}
        }
    }
    for (j, c) in model.coords.iter().enumerate() {
        if let (CoordKind::Free { .. }, None) = (&c.kind, rate[j]) {
            return Err(DeriveError::CoordinateWithoutJoint {
                coord: c.name.clone(),
            });
        }
    }
    // Partials and remainders of the free coordinates' rates.
    for j in 0..nc {
        if let (Some(r), CoordKind::Free { .. }, true) =
            (rate[j], &model.coords[j].kind, partials[j].is_empty())
        {
            partials[j] = speed_partials(p, model, r);
        }
    }

    Ok(())
}

/// The rates of 3-2-1 angles `(yaw, pitch, roll)` (coordinate indices) from the
/// body-axis angular velocity `w`:
/// `yaw' = a / cos(pitch)`, `pitch' = wy cos(roll) − wz sin(roll)`, `roll' = wx + a tan(pitch)`
/// with `a = wy sin(roll) + wz cos(roll)`.
fn euler_321_rates(p: &mut Pool, angles: [usize; 3], w: [Id; 3], rate: &mut [Option<Id>]) {
    let pitch = p.sym(Sym::Coord(angles[1] as u32));
    let roll = p.sym(Sym::Coord(angles[2] as u32));
    let (sr, cr) = (p.sin(roll), p.cos(roll));
    let cp = p.cos(pitch);
    let tp = p.call(modeldsl::Func::Tan, &[pitch]);
    let a1 = p.mul(w[1], sr);
    let a2 = p.mul(w[2], cr);
    let a = p.add(a1, a2);
    let yaw_rate = p.div(a, cp);
    let b1 = p.mul(w[1], cr);
    let b2 = p.mul(w[2], sr);
    let pitch_rate = p.sub(b1, b2);
    let at = p.mul(a, tp);
    let roll_rate = p.add(w[0], at);
    rate[angles[0]] = Some(yaw_rate);
    rate[angles[1]] = Some(pitch_rate);
    rate[angles[2]] = Some(roll_rate);
}

/// The rates of a quaternion `e = (e0, e1, e2, e3)` (coordinate indices, `e0` the scalar
/// part) turning at the body-axis angular velocity `w` with the norm rate `norm`:
/// `ė = ½ e ⊗ (0, w) + e·norm`, that is `ė0 = −½ e_v·w + e0 norm` and
/// `ė_v = ½ (e0 w + e_v × w) + e_v norm`.
fn quaternion_rates(p: &mut Pool, e: [usize; 4], w: [Id; 3], norm: Id, rate: &mut [Option<Id>]) {
    let q = e.map(|c| p.sym(Sym::Coord(c as u32)));
    let half = p.rational(1, 2);
    // The coefficients of (wx, wy, wz) in 2 ė_k: rows of the quaternion's matrix.
    let rows: [[(usize, i64); 3]; 4] = [
        [(1, -1), (2, -1), (3, -1)],
        [(0, 1), (3, -1), (2, 1)],
        [(3, 1), (0, 1), (1, -1)],
        [(2, -1), (1, 1), (0, 1)],
    ];
    for (k, row) in rows.iter().enumerate() {
        let mut terms: Vec<Id> = row
            .iter()
            .zip(w)
            .map(|(&(c, sign), wk)| {
                let s = p.int(sign);
                p.product(&[half, s, q[c], wk])
            })
            .collect();
        terms.push(p.mul(q[k], norm));
        rate[e[k]] = Some(p.sum(&terms));
    }
}

/// Driven coordinates: known functions of time and of the signals' slots.
fn driven_rates(p: &mut Pool, model: &Model, w: &mut Work) -> Result<(), DeriveError> {
    let Work {
        rate,
        accel_rem,
        value,
        ..
    } = w;
    for (j, c) in model.coords.iter().enumerate() {
        if let CoordKind::Driven(f) = &c.kind {
            let f = lower_plain(p, f);
            let r = p.diff(f, Sym::Time);
            let r = with_signal_rates(p, model, f, r).map_err(|s| driven_error(model, j, s, 1))?;
            let a = p.diff(r, Sym::Time);
            accel_rem[j] =
                with_signal_rates(p, model, r, a).map_err(|s| driven_error(model, j, s, 2))?;
            rate[j] = Some(r);
            value[j] = Some(f);
        }
    }
    Ok(())
}

/// Dependent coordinates, in an order where what each uses is known first.
fn dependent_rates(p: &mut Pool, model: &Model, w: &mut Work) -> Result<(), DeriveError> {
    let nc = model.coords.len();
    let zero = p.zero();
    let Work {
        rate,
        partials,
        accel_rem,
        value,
    } = w;
    let mut pending: Vec<usize> = (0..nc)
        .filter(|&j| matches!(model.coords[j].kind, CoordKind::Dependent(_)))
        .collect();
    let exprs: HashMap<usize, Id> = pending
        .iter()
        .map(|&j| {
            let CoordKind::Dependent(f) = &model.coords[j].kind else {
                unreachable!("filtered to dependent coordinates")
            };
            (j, lower_plain(p, f))
        })
        .collect();
    while !pending.is_empty() {
        let before = pending.len();
        let mut still = Vec::new();
        for &j in &pending {
            let f = exprs[&j];
            let ready =
                (0..nc).all(|k| rate[k].is_some() || !p.depends_on(f, Sym::Coord(k as u32)));
            if !ready {
                still.push(j);
                continue;
            }
            let known: Vec<Id> = rate.iter().map(|r| r.unwrap_or(zero)).collect();
            let r =
                dt_with(p, model, &known, f, false).map_err(|s| dependent_error(model, j, s))?;
            rate[j] = Some(r);
            partials[j] = speed_partials(p, model, r);
            let known: Vec<Id> = rate.iter().map(|r| r.unwrap_or(zero)).collect();
            accel_rem[j] =
                dt_with(p, model, &known, r, false).map_err(|s| dependent_error(model, j, s))?;
            let map: HashMap<Sym, Id> = value
                .iter()
                .enumerate()
                .filter_map(|(k, v)| v.map(|v| (Sym::Coord(k as u32), v)))
                .collect();
            value[j] = Some(p.subs(f, &map));
        }
        if still.len() == before {
            let coords = still.iter().map(|&j| model.coords[j].name.clone());
            return Err(DeriveError::ConstraintCycle {
                coords: coords.collect(),
            });
        }
        pending = still;
    }
    Ok(())
}

/// The acceleration remainders of free coordinates whose rate is not their speed (those of
/// free joints' angles: the remainder of W(q) u). Driven rates use no coordinates or
/// speeds, so their remainders are already complete.
fn free_remainders(p: &mut Pool, model: &Model, w: &mut Work) -> Result<(), DeriveError> {
    let nc = model.coords.len();
    let zero = p.zero();
    let Work {
        rate, accel_rem, ..
    } = w;
    for j in 0..nc {
        if let CoordKind::Free { speed } = model.coords[j].kind {
            let r = rate[j].expect("set above");
            let plain = p.sym(Sym::Speed(speed as u32));
            if r != plain {
                let known: Vec<Id> = rate.iter().map(|r| r.unwrap_or(zero)).collect();
                accel_rem[j] = dt_with(p, model, &known, r, false).map_err(|s| {
                    DeriveError::FreeRateUsesSignal {
                        coord: model.coords[j].name.clone(),
                        signal: model.signals[s].name.clone(),
                    }
                })?;
            }
        }
    }
    Ok(())
}

/// The non-zero partials of a rate with respect to the speeds.
fn speed_partials(p: &mut Pool, model: &Model, r: Id) -> Vec<(usize, Id)> {
    let mut out = Vec::new();
    for i in 0..model.speeds.len() {
        let s = Sym::Speed(i as u32);
        if p.depends_on(r, s) {
            let d = p.diff(r, s);
            if !p.is_zero(d) {
                out.push((i, d));
            }
        }
    }
    out
}

/// `∂e/∂t + Σ ∂e/∂q_j q_j' (+ Σ ∂e/∂u_i u_i' when `with_udot`) + Σ ∂e/∂s_k s_{k+1}` over
/// the signal slots; `Err(signal)` if `e` depends on a signal's acceleration slot.
fn dt_with(p: &mut Pool, model: &Model, rate: &[Id], e: Id, with_udot: bool) -> Result<Id, usize> {
    let mut terms = Vec::new();
    for (j, &r) in rate.iter().enumerate() {
        let s = Sym::Coord(j as u32);
        if p.depends_on(e, s) {
            let d = p.diff(e, s);
            terms.push(p.mul(d, r));
        }
    }
    for i in 0..model.speeds.len() {
        let s = Sym::Speed(i as u32);
        if with_udot && p.depends_on(e, s) {
            let d = p.diff(e, s);
            let ud = p.sym(Sym::SpeedDot(i as u32));
            terms.push(p.mul(d, ud));
        }
    }
    if p.depends_on(e, Sym::Time) {
        terms.push(p.diff(e, Sym::Time));
    }
    signal_terms(p, model, e, &mut terms)?;
    Ok(p.sum(&terms))
}

/// Pushes `∂e/∂s_k · s_{k+1}` for every signal slot `s_k` of order 0 or 1 that `e`
/// depends on; `Err(signal)` if it depends on a slot of order 2 (whose derivative, the
/// signal's third, is not available).
fn signal_terms(p: &mut Pool, model: &Model, e: Id, terms: &mut Vec<Id>) -> Result<(), usize> {
    for (i, input) in model.inputs.iter().enumerate() {
        let Some(slot) = input.signal else { continue };
        let s = Sym::Input(i as u32);
        if !p.depends_on(e, s) {
            continue;
        }
        let order = usize::from(slot.order);
        let Some(&next) = model.signals[slot.signal].inputs.get(order + 1) else {
            return Err(slot.signal);
        };
        let d = p.diff(e, s);
        let next = p.sym(Sym::Input(next as u32));
        terms.push(p.mul(d, next));
    }
    Ok(())
}

/// `partial_t` (the time derivative of `e` through `t` alone) plus the signals' terms:
/// the total derivative of an expression of time, parameters and inputs. Without
/// signals in `e` it is `partial_t` itself, untouched.
fn with_signal_rates(p: &mut Pool, model: &Model, e: Id, partial_t: Id) -> Result<Id, usize> {
    let mut terms = Vec::new();
    signal_terms(p, model, e, &mut terms)?;
    if terms.is_empty() {
        return Ok(partial_t);
    }
    terms.insert(0, partial_t);
    Ok(p.sum(&terms))
}

/// The error of a driven coordinate whose derivative of order `order` (1 = rate,
/// 2 = acceleration) would need the third time derivative of signal `s`.
fn driven_error(model: &Model, coord: usize, s: usize, order: u8) -> DeriveError {
    let [y, y_dot, y_ddot] = model.signals[s]
        .inputs
        .map(|k| model.inputs[k].name.clone());
    let (derivative, uses) = if order == 1 {
        ("rate", y_ddot.clone())
    } else {
        ("acceleration", y_dot.clone())
    };
    DeriveError::DrivenThirdDerivative(Box::new(DrivenSignal {
        derivative,
        coord: model.coords[coord].name.clone(),
        signal: y,
        uses,
        signal_dot: y_dot,
        signal_ddot: y_ddot,
    }))
}

/// The error of a dependent coordinate whose rate or acceleration would need the third
/// time derivative of signal `s`.
fn dependent_error(model: &Model, coord: usize, s: usize) -> DeriveError {
    DeriveError::DependentThirdDerivative {
        coord: model.coords[coord].name.clone(),
        signal: model.signals[s].name.clone(),
    }
}

#[cfg(test)]
#[path = "rates_tests.rs"]
mod tests;
