//! Chosen generalized speeds (`speed NAME = EXPR`).
//!
//! Each joint has speeds of its own, `s`: the rate of a one-coordinate joint's
//! coordinate, a free or spherical joint's velocity components. A model may define its
//! generalized speeds `u` instead, as quantities of the motion linear in it,
//!
//! `u = Y(q, t) s + z(q, t)`,
//!
//! a speed without a definition being its joint speed. Kane's method then works in `u`:
//! solving the definitions gives `s = X u + x` (`X = Y⁻¹`, `x = −Y⁻¹ z`), and the
//! kinematics are built again with every joint speed that expression, so that the partial
//! velocities are those with respect to `u` and the equations come out in `u̇`. The
//! kinematical equations `q' = W(q) s` become `q' = W(q) (X u + x)`.

use modeldsl::{CoordKind, Model};

use super::DeriveError;
use super::KinCtx;
use super::gauss::solve;
use super::kinematics::Kinematics;
use super::lower::lower;
use super::rates::Rates;
use super::vec3::V3;
use crate::sym::{Id, Pool, Sym};

/// The joint speeds in terms of the generalized speeds the model chooses (some speed has
/// a definition), by speed index. `rates` and `kin` are built on the joint speeds
/// themselves, the symbols `Speed(i)` standing for them.
pub fn joint_speeds(
    p: &mut Pool,
    model: &Model,
    rates: &Rates,
    kin: &Kinematics,
    gravity: V3,
) -> Result<Vec<Id>, DeriveError> {
    let n = model.speeds.len();
    let mut ctx = KinCtx {
        model,
        kin,
        gravity,
    };
    let definitions: Vec<Id> = (0..n)
        .map(|i| match &model.speeds[i].definition {
            Some(d) => lower(p, d, &mut ctx),
            None => p.sym(Sym::Speed(i as u32)),
        })
        .collect();
    let zero = p.zero();
    let one = p.one();
    let at_rest: std::collections::HashMap<Sym, Id> =
        (0..n).map(|i| (Sym::Speed(i as u32), zero)).collect();
    // Row i: Y[i][..] s = u_i − z_i, as the coefficients of s, then those of u, then −z.
    let mut rows = Vec::with_capacity(n);
    for (i, &d) in definitions.iter().enumerate() {
        let mut row: Vec<Id> = (0..n).map(|j| p.diff(d, Sym::Speed(j as u32))).collect();
        row.extend((0..n).map(|j| if j == i { one } else { zero }));
        let z = p.subs(d, &at_rest);
        row.push(p.neg(z));
        rows.push(row);
    }
    let defined: Vec<String> = model
        .speeds
        .iter()
        .filter(|s| s.definition.is_some())
        .map(|s| s.name.clone())
        .collect();
    let solved = solve(p, rows, n).ok_or_else(|| DeriveError::SpeedDefinitionsSingular {
        speeds: defined.clone(),
    })?;
    let mut joint_speed = Vec::with_capacity(n);
    for row in &solved {
        let mut terms: Vec<Id> = (0..n)
            .map(|j| {
                let u = p.sym(Sym::Speed(j as u32));
                p.mul(row[j], u)
            })
            .collect();
        terms.push(row[n]);
        joint_speed.push(p.sum(&terms));
    }
    let solution: Vec<Id> = solved.iter().flatten().copied().collect();
    if !finite_at_start(p, model, rates, &solution) {
        return Err(DeriveError::SpeedDefinitionsSingularAtStart { speeds: defined });
    }
    Ok(p.cancel(&joint_speed))
}

/// Whether every expression of `exprs` is finite at the initial configuration, the
/// parameters and inputs at their defaults and `t = 0`.
fn finite_at_start(p: &Pool, model: &Model, rates: &Rates, exprs: &[Id]) -> bool {
    let plain = |s: Sym| match s {
        Sym::Param(i) => model.params[i as usize].value,
        Sym::Input(i) => model.inputs[i as usize].value,
        Sym::Coord(j) => model.coords[j as usize].init,
        _ => 0.0,
    };
    let coords: Vec<f64> = (0..model.coords.len())
        .map(|j| match (&model.coords[j].kind, rates.value[j]) {
            (CoordKind::Free { .. }, _) | (_, None) => model.coords[j].init,
            (_, Some(v)) => p.eval(v, &plain),
        })
        .collect();
    let env = |s: Sym| match s {
        Sym::Coord(j) => coords[j as usize],
        other => plain(other),
    };
    exprs.iter().all(|&e| p.eval(e, &env).is_finite())
}
