//! Speed (nonholonomic) constraints in Kane's method.
//!
//! The constraints `g(q, u, t) = A(q, t) u + b(q, t) = 0` split the speeds into the
//! dependent ones `u_D` (one per constraint, chosen in the model) and the independent
//! ones `u_I`. Solving them gives `u_D = C u_I + c` with `C = −A_D⁻¹ A_I`, and their time
//! derivative `u̇_D = C u̇_I + d` with `d = −A_D⁻¹ ġ|_{u̇ = 0}`. Kane's equations of the
//! constrained system take the partial velocities `W = [I; C]` (rows `I` and `D`):
//!
//! `M̃ u̇_I = f̃`, with `M̃ = Wᵀ M W` and `f̃ = Wᵀ (f − M d̂)` (`d̂` is `d` on the rows `D`).
//!
//! Every speed stays a state, so that the model keeps the shape `[q, u]` every engine,
//! document and linear model knows. The `n × n` system the engines solve is
//! `Pᵀ diag(M̃, I) P u̇ = Pᵀ (f̃, d)`, `P` taking `u̇` to `(u̇_I, u̇_D − C u̇_I)`:
//!
//! ```text
//! [ M̃ + CᵀC   −Cᵀ ] [u̇_I]   [ f̃ − Cᵀ d ]
//! [   −C        I  ] [u̇_D] = [    d     ]
//! ```
//!
//! symmetric and positive definite as `M` is, so the same LDLᵀ solves it; its solution is
//! `M̃ u̇_I = f̃` and `u̇_D = C u̇_I + d` exactly, which keeps `g` constant along a motion.
//!
//! A configuration constraint `f(q, t) = 0` (a loop closure) enters as the speed
//! constraint `ḟ = 0`, with the speed of the coordinate it determines dependent: `f` then
//! stays at its initial value, zero, up to the integrator's error.

use modeldsl::Model;

use super::DeriveError;
use super::KinCtx;
use super::gauss::solve;
use super::kinematics::Kinematics;
use super::lower::lower;
use super::rates::Rates;
use super::vec3::V3;
use crate::sym::{Id, Pool, Sym};

/// One speed constraint of the derived equations.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SpeedConstraintEquation {
    /// `g(q, u, t)`: zero on the constraint.
    pub residual: Id,
    /// The speed the constraint eliminates (index into the model's speeds).
    pub dependent: usize,
}

/// One configuration constraint of the derived equations: its time derivative is a speed
/// constraint among [`SpeedConstraintEquation`]s.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ConfigurationConstraintEquation {
    /// `f(q, t)`: zero on the constraint.
    pub residual: Id,
    /// The coordinate it determines (index into the model's coordinates).
    pub coordinate: usize,
}

/// The mass matrix and forcing of the full speed set, to be replaced by those of the
/// constrained system.
pub struct Dynamics<'a> {
    /// `M`, `n × n`.
    pub mass: &'a mut [Vec<Id>],
    /// `f`.
    pub forcing: &'a mut [Id],
}

/// The constraints of a derived model.
#[derive(Clone, Debug, Default)]
pub struct Constraints {
    /// The speed constraints, the model's own and then the time derivatives of its
    /// configuration constraints.
    pub speed: Vec<SpeedConstraintEquation>,
    /// The configuration constraints.
    pub configuration: Vec<ConfigurationConstraintEquation>,
}

/// Replaces `dynamics` by the constrained system's (see the module documentation) and
/// returns the constraints' residuals. A configuration constraint `f = 0` enters as the
/// speed constraint `ḟ = 0`. Does nothing for a model without constraints.
pub fn constrain(
    p: &mut Pool,
    model: &Model,
    rates: &Rates,
    kin: &Kinematics,
    gravity: V3,
    dynamics: Dynamics,
) -> Result<Constraints, DeriveError> {
    if model.speed_constraints.is_empty() && model.configuration_constraints.is_empty() {
        return Ok(Constraints::default());
    }
    let n = model.speeds.len();
    let mut ctx = KinCtx {
        model,
        kin,
        gravity,
    };
    let mut residuals: Vec<Id> = model
        .speed_constraints
        .iter()
        .map(|c| lower(p, &c.expr, &mut ctx))
        .collect();
    let mut configuration = Vec::new();
    for c in &model.configuration_constraints {
        let residual = lower(p, &c.expr, &mut ctx);
        residuals.push(rates.dt(p, model, residual, false)?);
        configuration.push(ConfigurationConstraintEquation {
            residual,
            coordinate: c.coordinate,
        });
    }
    let dependent: Vec<usize> = model
        .speed_constraints
        .iter()
        .map(|c| c.dependent)
        .chain(model.configuration_constraints.iter().map(|c| c.dependent))
        .collect();
    let independent: Vec<usize> = (0..n).filter(|s| !dependent.contains(s)).collect();
    // Each row: the coefficients of the dependent speeds, then the right sides −A_I and
    // −ġ|_{u̇ = 0}.
    let mut rows = Vec::with_capacity(residuals.len());
    for &g in &residuals {
        let mut row: Vec<Id> = dependent
            .iter()
            .map(|&d| p.diff(g, Sym::Speed(d as u32)))
            .collect();
        for &i in &independent {
            let a = p.diff(g, Sym::Speed(i as u32));
            row.push(p.neg(a));
        }
        let g_dot = rates.dt(p, model, g, false)?;
        row.push(p.neg(g_dot));
        rows.push(row);
    }
    let solved =
        solve(p, rows, dependent.len()).ok_or_else(|| DeriveError::SpeedConstraintsSingular {
            speeds: dependent
                .iter()
                .map(|&d| model.speeds[d].name.clone())
                .collect(),
        })?;
    let reduced = Reduced {
        dependent: &dependent,
        independent: &independent,
        c: solved
            .iter()
            .map(|row| row[..independent.len()].to_vec())
            .collect(),
        d: solved.iter().map(|row| row[independent.len()]).collect(),
    };
    reduced.fold(p, dynamics);
    let speed = residuals
        .into_iter()
        .zip(dependent.iter())
        .map(|(residual, &dependent)| SpeedConstraintEquation {
            residual,
            dependent,
        })
        .collect();
    Ok(Constraints {
        speed,
        configuration,
    })
}

/// The solved constraints: `u_D = C u_I + c`, `u̇_D = C u̇_I + d`.
struct Reduced<'a> {
    dependent: &'a [usize],
    independent: &'a [usize],
    /// `C[k][a]`: the coefficient of independent speed `a` in dependent speed `k`.
    c: Vec<Vec<Id>>,
    /// `d[k]`.
    d: Vec<Id>,
}

impl Reduced<'_> {
    /// `(Wᵀ M)[a][s]`: row `a` of the independent speeds' combined equations, column `s`.
    fn combined_mass(&self, p: &mut Pool, mass: &[Vec<Id>], a: usize, s: usize) -> Id {
        let mut terms = vec![mass[self.independent[a]][s]];
        for (k, &d) in self.dependent.iter().enumerate() {
            terms.push(p.mul(self.c[k][a], mass[d][s]));
        }
        p.sum(&terms)
    }

    /// Writes the constrained system into `dynamics`.
    fn fold(&self, p: &mut Pool, dynamics: Dynamics) {
        let (ni, nd) = (self.independent.len(), self.dependent.len());
        let mass = dynamics.mass.to_vec();
        let combined: Vec<Vec<Id>> = (0..ni)
            .map(|a| {
                (0..mass.len())
                    .map(|s| self.combined_mass(p, &mass, a, s))
                    .collect()
            })
            .collect();
        let zero = p.zero();
        let one = p.one();
        let mut upper = Vec::new();
        for (a, row) in combined.iter().enumerate() {
            for b in a..ni {
                // (Wᵀ M W)[a][b] + (CᵀC)[a][b]
                let mut terms = vec![row[self.independent[b]]];
                for k in 0..nd {
                    terms.push(p.mul(row[self.dependent[k]], self.c[k][b]));
                    terms.push(p.mul(self.c[k][a], self.c[k][b]));
                }
                upper.push(p.sum(&terms));
            }
        }
        let mut forcing = Vec::with_capacity(ni);
        for (a, row) in combined.iter().enumerate() {
            // Wᵀ (f − M d̂) − Cᵀ d
            let mut terms = vec![dynamics.forcing[self.independent[a]]];
            for k in 0..nd {
                terms.push(p.mul(self.c[k][a], dynamics.forcing[self.dependent[k]]));
                let inertial = p.mul(row[self.dependent[k]], self.d[k]);
                terms.push(p.neg(inertial));
                let shift = p.mul(self.c[k][a], self.d[k]);
                terms.push(p.neg(shift));
            }
            forcing.push(p.sum(&terms));
        }
        upper.extend(forcing);
        let cancelled = p.cancel(&upper);
        let (upper, forcing) = cancelled.split_at(ni * (ni + 1) / 2);
        let mut entries = upper.iter();
        for a in 0..ni {
            for b in a..ni {
                let e = *entries.next().expect("one entry per upper position");
                let (r, s) = (self.independent[a], self.independent[b]);
                dynamics.mass[r][s] = e;
                dynamics.mass[s][r] = e;
            }
        }
        for (k, &d) in self.dependent.iter().enumerate() {
            for (a, &i) in self.independent.iter().enumerate() {
                let e = p.neg(self.c[k][a]);
                dynamics.mass[d][i] = e;
                dynamics.mass[i][d] = e;
            }
            for &e in self.dependent {
                dynamics.mass[d][e] = if e == d { one } else { zero };
            }
            dynamics.forcing[d] = self.d[k];
        }
        for (a, &i) in self.independent.iter().enumerate() {
            dynamics.forcing[i] = forcing[a];
        }
    }
}
