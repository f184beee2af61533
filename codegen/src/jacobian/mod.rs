//! Symbolic linearisation: the Jacobians that make up a linear state-space model
//! `δx' = A δx + B δw`, `δy = C δx + D δw` of a model's equations about any operating
//! point. The documents that print them are in [`crate::emit::linear_model`].
//!
//! # Method
//!
//! The state is `x = [q, u]`: the free coordinates (in speed order), then the speeds;
//! `w` are the inputs and `y` the outputs. The driven and dependent coordinates are first
//! replaced by their values ([`Equations::coord_values`]), so every expression depends on
//! the free coordinates only. The equations are
//!
//! ```text
//! q' = Q(q, u, t, w)              (kinematical equations)
//! R(q, u, t, w, u') := f(q, u, t, w) − M(q, t) u' = 0     (dynamical equations)
//! y  = Y(q, u, t, w, u')
//! ```
//!
//! The mass matrix is never inverted symbolically. Instead the residual `R` is
//! differentiated with the speed derivatives `u'` held as symbols (`Sym::SpeedDot`): since
//! `∂R/∂u' = −M`, the implicit-function theorem gives
//!
//! ```text
//! ∂u'/∂x = M⁻¹ ∂R/∂x,   ∂u'/∂w = M⁻¹ ∂R/∂w      (∂R/∂x = ∂f/∂x − (∂M/∂x) u')
//! A = [∂Q/∂x; M⁻¹ ∂R/∂x],   B = [∂Q/∂w; M⁻¹ ∂R/∂w]
//! C = ∂Y/∂x + ∂Y/∂u' · ∂u'/∂x,   D = ∂Y/∂w + ∂Y/∂u' · ∂u'/∂w
//! ```
//!
//! so a numerical evaluation first solves `M u' = f`, puts `u'` in the `SpeedDot` slots,
//! evaluates the Jacobian expressions, and solves with `M` once more. Outputs that use
//! accelerations thus get their dependence on the state through `∂u'/∂x`.

use std::collections::HashMap;

use modeldsl::Model;

use crate::kane::Equations;
use crate::sym::{Id, Pool, Sym};

/// The symbolic Jacobians of a model's equations (see the [module docs](self)).
///
/// Every expression lives in [`Jacobians::pool`] and depends only on `Time`, `Param`,
/// `Input`, the free coordinates' `Coord` symbols, `Speed` and `SpeedDot` symbols (the
/// driven and dependent coordinates have been substituted).
#[derive(Clone, Debug)]
pub struct Jacobians {
    /// The model the equations were derived from.
    pub model: Model,
    /// The pool holding every expression below.
    pub pool: Pool,
    /// The state's symbols: `Coord(j)` of the free coordinates in speed order, then
    /// `Speed(i)`.
    pub state: Vec<Sym>,
    /// Driven and dependent coordinates in terms of the free ones (for documents).
    pub coord_values: Vec<(usize, Id)>,
    /// Kinematical equations `Q` (n).
    pub qdot: Vec<Id>,
    /// Mass matrix `M` (n × n, symmetric).
    pub mass: Vec<Vec<Id>>,
    /// Forcing `f` (n).
    pub forcing: Vec<Id>,
    /// Outputs `Y` (may contain `SpeedDot`).
    pub outputs: Vec<Id>,
    /// `∂Q/∂x` (n × 2n).
    pub qdot_x: Vec<Vec<Id>>,
    /// `∂Q/∂w` (n × inputs).
    pub qdot_w: Vec<Vec<Id>>,
    /// `∂R/∂x` with `R = f − M u'` (n × 2n; contains `SpeedDot`).
    pub res_x: Vec<Vec<Id>>,
    /// `∂R/∂w` (n × inputs; contains `SpeedDot`).
    pub res_w: Vec<Vec<Id>>,
    /// `∂Y/∂x` (outputs × 2n).
    pub out_x: Vec<Vec<Id>>,
    /// `∂Y/∂w` (outputs × inputs).
    pub out_w: Vec<Vec<Id>>,
    /// `∂Y/∂u'` (outputs × n).
    pub out_ud: Vec<Vec<Id>>,
    /// `∂g/∂x` of the constraints' residuals `g` (the speed constraints', then the
    /// configuration constraints', as [`Equations::constraint_residuals`]; constraints × 2n):
    /// the directions a constrained model's linearisation leaves out.
    pub constraints_x: Vec<Vec<Id>>,
}

impl Jacobians {
    /// Number of speeds `n` (the state has `2n` components).
    pub fn n_speeds(&self) -> usize {
        self.qdot.len()
    }

    /// The state's names: free coordinates (speed order), then speeds.
    pub fn state_names(&self) -> Vec<String> {
        let m = &self.model;
        m.speeds
            .iter()
            .map(|s| m.coords[s.coord].name.clone())
            .chain(m.speeds.iter().map(|s| s.name.clone()))
            .collect()
    }

    /// Every Jacobian block in a fixed order, flattened row by row: `∂Q/∂x`, `∂Q/∂w`,
    /// `∂R/∂x`, `∂R/∂w`, `∂Y/∂x`, `∂Y/∂w`, `∂Y/∂u'` (the order the run-time tapes use).
    pub fn blocks(&self) -> [&Vec<Vec<Id>>; 7] {
        [
            &self.qdot_x,
            &self.qdot_w,
            &self.res_x,
            &self.res_w,
            &self.out_x,
            &self.out_w,
            &self.out_ud,
        ]
    }
}

/// Why the Jacobians of a model could not be derived.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum JacobianError {
    /// Substituting the driven and dependent coordinates' values never ends.
    #[error("the driven and dependent coordinates depend on each other in a cycle")]
    CoordinateCycle,
}

/// Replaces the driven and dependent coordinates in `roots` by their values until none is
/// left (a value may itself use another dependent coordinate).
fn substitute_coords(
    pool: &mut Pool,
    eq: &Equations,
    roots: &[Id],
) -> Result<Vec<Id>, JacobianError> {
    let map: HashMap<Sym, Id> = eq
        .coord_values
        .iter()
        .map(|&(j, e)| (Sym::Coord(j as u32), e))
        .collect();
    let mut out = roots.to_vec();
    for _ in 0..=eq.coord_values.len() {
        let left = out
            .iter()
            .any(|&e| map.keys().any(|&s| pool.depends_on(e, s)));
        if !left {
            return Ok(out);
        }
        out = pool.subs_many(&out, &map);
    }
    Err(JacobianError::CoordinateCycle)
}

fn jac(pool: &mut Pool, rows: &[Id], wrt: &[Sym]) -> Vec<Vec<Id>> {
    rows.iter()
        .map(|&e| wrt.iter().map(|&s| pool.diff(e, s)).collect())
        .collect()
}

/// Derives the symbolic Jacobians of `eq` (see the [module docs](self)).
pub fn jacobians(eq: &Equations) -> Result<Jacobians, JacobianError> {
    let m = &eq.model;
    let n = m.speeds.len();
    let mut pool = eq.pool.clone();
    let mut roots: Vec<Id> = eq.qdot.clone();
    for row in &eq.mass {
        roots.extend_from_slice(row);
    }
    roots.extend_from_slice(&eq.forcing);
    roots.extend_from_slice(&eq.outputs);
    let coord_roots: Vec<Id> = eq.coord_values.iter().map(|&(_, e)| e).collect();
    let coord_subst = substitute_coords(&mut pool, eq, &coord_roots)?;
    let constraint_residuals = substitute_coords(&mut pool, eq, &eq.constraint_residuals())?;
    let all = substitute_coords(&mut pool, eq, &roots)?;
    let (qdot, rest) = all.split_at(n);
    let (mass_flat, rest) = rest.split_at(n * n);
    let (forcing, outputs) = rest.split_at(n);
    let mass: Vec<Vec<Id>> = mass_flat
        .chunks(n.max(1))
        .take(n)
        .map(<[Id]>::to_vec)
        .collect();

    let state: Vec<Sym> = m
        .speeds
        .iter()
        .map(|s| Sym::Coord(s.coord as u32))
        .chain((0..n).map(|i| Sym::Speed(i as u32)))
        .collect();
    let inputs: Vec<Sym> = (0..m.inputs.len()).map(|i| Sym::Input(i as u32)).collect();
    let speed_dots: Vec<Sym> = (0..n).map(|i| Sym::SpeedDot(i as u32)).collect();

    // R = f − M u'
    let residual: Vec<Id> = (0..n)
        .map(|r| {
            let mut terms = vec![forcing[r]];
            for (s, &sd) in speed_dots.iter().enumerate() {
                let ud = pool.sym(sd);
                let t = pool.mul(mass[r][s], ud);
                terms.push(pool.neg(t));
            }
            pool.sum(&terms)
        })
        .collect();

    let qdot_x = jac(&mut pool, qdot, &state);
    let qdot_w = jac(&mut pool, qdot, &inputs);
    let res_x = jac(&mut pool, &residual, &state);
    let res_w = jac(&mut pool, &residual, &inputs);
    let out_x = jac(&mut pool, outputs, &state);
    let out_w = jac(&mut pool, outputs, &inputs);
    let out_ud = jac(&mut pool, outputs, &speed_dots);
    let constraints_x = jac(&mut pool, &constraint_residuals, &state);
    Ok(Jacobians {
        model: m.clone(),
        coord_values: eq
            .coord_values
            .iter()
            .zip(coord_subst)
            .map(|(&(j, _), e)| (j, e))
            .collect(),
        state,
        qdot: qdot.to_vec(),
        mass,
        forcing: forcing.to_vec(),
        outputs: outputs.to_vec(),
        qdot_x,
        qdot_w,
        res_x,
        res_w,
        out_x,
        out_w,
        out_ud,
        constraints_x,
        pool,
    })
}

#[cfg(test)]
mod tests;
