//! Kane's method: from a checked model to `M(q, t) u' = f(q, u, t, inputs)`.
//!
//! The pipeline is [`Rates`] (kinematical equations and the rates of driven and dependent
//! coordinates) → [`Kinematics`] (rotations, angular velocities, velocities, their
//! partials, and remainder accelerations, body by body) → generalized active forces `F_r`
//! ([`forces`]) and generalized inertia forces `F_r*` ([`inertia`]) → `F_r + F_r* = 0`, split into the
//! mass matrix (`M_rs = Σ m v_r·v_s + ω_r·I·ω_s`, symmetric by construction) and the
//! forcing vector (everything that does not multiply a speed derivative).

mod chosen_speeds;
mod error;
mod forces;
mod gauss;
mod inertia;
mod joint;
mod kinematics;
mod lower;
mod nonholonomic;
pub mod poses;
mod rates;
mod reactions;
mod rolling;
mod split;
mod vec3;

pub use error::{DeriveError, DrivenSignal};
pub use joint::JointMotion;
pub use kinematics::{BodyKin, Kinematics, Partials, PointKin};
pub use lower::{KinResolver, NoKin, lower, lower_plain};
pub use nonholonomic::{ConfigurationConstraintEquation, SpeedConstraintEquation};
pub use rates::Rates;
use reactions::with_speed_dots;
pub use split::{FramedDirection, SplitPartials};
pub use vec3::{M3, V3, rotation};

use std::time::{Duration, Instant};

use modeldsl::{CoordKind, Frame, Model, PointRef, Quantity};

use crate::sym::{Id, Pool};

/// The equations of motion of a model, as expressions in one pool.
///
/// Symbols: `Param(i)` and `Input(i)` index the model's parameters and inputs,
/// `Coord(j)` every coordinate (free, driven or dependent), `Speed(i)` the generalized
/// speeds, `SpeedDot(i)` their derivatives (only in outputs), `Time` the time. To evaluate:
/// set the free coordinates and the speeds, compute the other coordinates from
/// [`Equations::coord_values`], then everything else.
#[derive(Clone, Debug)]
pub struct Equations {
    /// The model the equations were derived from.
    pub model: Model,
    /// The expression pool that holds every expression below.
    pub pool: Pool,
    /// Driven and dependent coordinates: (coordinate index, value in terms of the free
    /// coordinates, time, parameters and inputs).
    pub coord_values: Vec<(usize, Id)>,
    /// Kinematical equations: `qdot[i]` is the rate of the free coordinate of speed `i`.
    pub qdot: Vec<Id>,
    /// The mass matrix, `n × n`, symmetric.
    pub mass: Vec<Vec<Id>>,
    /// The forcing vector: `mass · u' = forcing`.
    pub forcing: Vec<Id>,
    /// The model's outputs, in model order; may contain `SpeedDot` symbols.
    pub outputs: Vec<Id>,
    /// The switching functions of the right-hand side (`qdot`, `mass`, `forcing` and the
    /// values of the driven and dependent coordinates), see [`Pool::switching_functions`]:
    /// the right-hand side changes branch only where one of them changes sign. Empty for
    /// a model without `abs`, `min`, `max`, `sign` or conditionals.
    pub switches: Vec<Id>,
    /// The speed constraints, whose dependent speeds `mass` and `forcing` already
    /// eliminate (see [`SpeedConstraintEquation`]); empty for a model without them.
    pub speed_constraints: Vec<SpeedConstraintEquation>,
    /// The configuration constraints, whose time derivatives are the last of
    /// `speed_constraints`; empty for a model without them.
    pub configuration_constraints: Vec<ConfigurationConstraintEquation>,
    /// Per-body kinematics (for documents and further analysis).
    pub kinematics: Kinematics,
    /// Coordinate rates (for documents and further analysis).
    pub rates: Rates,
}

impl Equations {
    /// Every constraint residual, in the order of the generated `constraints`: the speed
    /// constraints (the model's own, then the configuration constraints' time
    /// derivatives), then the configuration constraints themselves.
    pub fn constraint_residuals(&self) -> Vec<Id> {
        self.speed_constraints
            .iter()
            .map(|c| c.residual)
            .chain(self.configuration_constraints.iter().map(|c| c.residual))
            .collect()
    }
}

/// Resolves kinematic terms of outputs and forces from the derived kinematics.
pub struct KinCtx<'a> {
    /// The model.
    pub model: &'a Model,
    /// Its kinematics.
    pub kin: &'a Kinematics,
    /// Gravity, `N` components (for joint loads).
    pub gravity: V3,
}

impl KinResolver for KinCtx<'_> {
    fn kin(&mut self, p: &mut Pool, q: Quantity, point: &PointRef, c: usize, frame: Frame) -> Id {
        let ns = self.model.speeds.len();
        let in_n = match q {
            Quantity::Pos => self.kin.point(p, self.model, point).pos,
            Quantity::Vel | Quantity::Acc => {
                let pk = self.kin.point(p, self.model, point);
                let Some(b) = pk.body else {
                    return p.zero();
                };
                let local = if q == Quantity::Vel {
                    pk.vel
                } else {
                    with_speed_dots(p, pk.acc_rem, &pk.vel_partials, ns)
                };
                self.kin.bodies[b].to_n.mul_vec(p, &local)
            }
            Quantity::AngVel | Quantity::AngAcc => {
                let Frame::Body(b) = point.frame else {
                    return p.zero();
                };
                let k = &self.kin.bodies[b];
                let local = if q == Quantity::AngVel {
                    k.omega
                } else {
                    with_speed_dots(p, k.alpha_rem, &k.omega_partials, ns)
                };
                k.to_n.mul_vec(p, &local)
            }
            Quantity::JointForce | Quantity::JointMoment => {
                let Frame::Body(b) = point.frame else {
                    return p.zero();
                };
                let load = reactions::joint_load(p, self.model, self.kin, &self.gravity, b);
                if q == Quantity::JointForce {
                    load.force_n
                } else {
                    load.moment_n
                }
            }
        };
        let r = self.kin.to_n(p, frame);
        r.tr_mul_vec(p, &in_n).0[c]
    }
}

/// The most expression nodes a derivation may build (some 4 GB of memory with the
/// pool's indexes). It is checked after each stage (kinematics, generalized inertia
/// forces, active forces, simplification), so a model whose expressions explode stops
/// with an error instead of exhausting the machine.
pub const MAX_NODES: usize = 40_000_000;

/// An error when `p` has grown past [`MAX_NODES`] by the end of `stage`.
fn within_budget(p: &Pool, stage: &'static str) -> Result<(), DeriveError> {
    if p.len() <= MAX_NODES {
        return Ok(());
    }
    Err(DeriveError::TooManyNodes {
        nodes: p.len(),
        stage,
        max: MAX_NODES,
    })
}

/// The mass matrix and forcing from their terms (`m_terms[r][s]` for `s ≥ r`): each entry
/// summed, then like terms across bodies and forces cancelled where a product of sums is
/// multiplied out ([`Pool::cancel`]).
fn summed(p: &mut Pool, m_terms: &[Vec<Vec<Id>>], f_terms: &[Vec<Id>]) -> (Vec<Vec<Id>>, Vec<Id>) {
    let n = f_terms.len();
    let zero = p.zero();
    let mut mass = vec![vec![zero; n]; n];
    // The upper triangle's positions, row by row, and their summed terms.
    let positions: Vec<(usize, usize)> = (0..n).flat_map(|r| (r..n).map(move |s| (r, s))).collect();
    let mut upper: Vec<Id> = positions
        .iter()
        .map(|&(r, s)| p.sum(&m_terms[r][s]))
        .collect();
    upper.extend(f_terms.iter().map(|t| p.sum(t)).collect::<Vec<Id>>());
    let cancelled = p.cancel(&upper);
    let (upper, forcing) = cancelled.split_at(positions.len());
    for (&(r, s), &e) in positions.iter().zip(upper) {
        mass[r][s] = e;
        mass[s][r] = e;
    }
    (mass, forcing.to_vec())
}

/// How long each stage of [`derive_timed`] took.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct DeriveStages {
    /// The coordinate rates and the kinematics ([`Rates`], [`Kinematics`]).
    pub kinematics: Duration,
    /// The generalized inertia forces.
    pub inertia: Duration,
    /// The generalized active forces.
    pub active: Duration,
    /// Summing the terms and the cancellation pass ([`Pool::cancel`]).
    pub cancel: Duration,
    /// The switching functions and the outputs.
    pub rest: Duration,
}

impl DeriveStages {
    /// The whole derivation.
    pub fn total(&self) -> Duration {
        self.kinematics + self.inertia + self.active + self.cancel + self.rest
    }
}

/// The equations of a model and how long deriving them took.
#[derive(Clone, Debug)]
pub struct TimedEquations {
    /// The equations, as [`derive`] returns them.
    pub equations: Equations,
    /// The time of each stage.
    pub stages: DeriveStages,
}

/// Gravity in `N` components: symbolic when the model writes it with parameters (so that
/// `--set g=…` acts).
fn gravity_in_n(p: &mut Pool, model: &Model) -> V3 {
    match &model.gravity_expr {
        Some(g) => V3(std::array::from_fn(|i| lower_plain(p, &g[i]))),
        None => V3::num(p, model.gravity),
    }
}

/// Derives the equations of motion of `model` with Kane's method.
pub fn derive(model: &Model) -> Result<Equations, DeriveError> {
    derive_timed(model).map(|t| t.equations)
}

/// [`derive`], timing each stage.
pub fn derive_timed(model: &Model) -> Result<TimedEquations, DeriveError> {
    let mut stages = DeriveStages::default();
    let mut clock = Instant::now();
    let mut lap = |stage: &mut Duration| {
        let now = Instant::now();
        *stage = now - clock;
        clock = now;
    };
    let mut p = Pool::new();
    let mut rates = Rates::build(&mut p, model)?;
    let mut kin = Kinematics::build(&mut p, model, &rates)?;
    if model.speeds.iter().any(|s| s.definition.is_some()) {
        let gravity = gravity_in_n(&mut p, model);
        let js = chosen_speeds::joint_speeds(&mut p, model, &rates, &kin, gravity)?;
        rates = Rates::build_with(&mut p, model, js)?;
        kin = Kinematics::build(&mut p, model, &rates)?;
    }
    rolling::check_on_ground(&mut p, model, &kin)?;
    within_budget(&p, "the kinematics")?;
    lap(&mut stages.kinematics);
    let n = model.speeds.len();
    let gravity = gravity_in_n(&mut p, model);

    // Generalized inertia and active forces, accumulated as lists of terms, summed once.
    let mut m_terms: Vec<Vec<Vec<Id>>> = vec![vec![Vec::new(); n]; n];
    let mut f_terms: Vec<Vec<Id>> = vec![Vec::new(); n];
    inertia::inertia_forces(&mut p, model, &kin, &gravity, &mut m_terms, &mut f_terms);
    within_budget(&p, "the generalized inertia forces")?;
    lap(&mut stages.inertia);
    forces::active_forces(&mut p, model, &rates, &kin, &gravity, &mut f_terms);
    within_budget(&p, "the generalized active forces")?;
    lap(&mut stages.active);

    let (mut mass, mut forcing) = summed(&mut p, &m_terms, &f_terms);
    within_budget(&p, "the simplification")?;
    lap(&mut stages.cancel);
    let constraints = nonholonomic::constrain(
        &mut p,
        model,
        &rates,
        &kin,
        gravity,
        nonholonomic::Dynamics {
            mass: &mut mass,
            forcing: &mut forcing,
        },
    )?;
    let qdot: Vec<Id> = model.speeds.iter().map(|s| rates.rate[s.coord]).collect();
    let coord_values: Vec<(usize, Id)> = model
        .coords
        .iter()
        .enumerate()
        .filter(|(_, c)| !matches!(c.kind, CoordKind::Free { .. }))
        .map(|(j, _)| {
            (
                j,
                rates.value[j].expect("driven and dependent coordinates have values"),
            )
        })
        .collect();
    let mut rhs: Vec<Id> = qdot.clone();
    for r in 0..n {
        rhs.extend_from_slice(&mass[r][r..]);
    }
    rhs.extend_from_slice(&forcing);
    rhs.extend(coord_values.iter().map(|&(_, e)| e));
    let switches = p.switching_functions(&rhs);
    let mut ctx = KinCtx {
        model,
        kin: &kin,
        gravity,
    };
    let outputs: Vec<Id> = model
        .outputs
        .iter()
        .map(|o| lower(&mut p, &o.expr, &mut ctx))
        .collect();
    lap(&mut stages.rest);
    let equations = Equations {
        model: model.clone(),
        pool: p,
        coord_values,
        qdot,
        mass,
        forcing,
        outputs,
        switches,
        speed_constraints: constraints.speed,
        configuration_constraints: constraints.configuration,
        kinematics: kin,
        rates,
    };
    Ok(TimedEquations { equations, stages })
}

#[cfg(test)]
#[path = "ops_tests.rs"]
pub(crate) mod ops_tests;
