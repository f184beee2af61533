//! Floquet stability of a time-periodic model.
//!
//! The state `x` and the variational equations `Φ' = A(t, x(t)) Φ`, `Φ(0) = I`, are
//! integrated together over one period `T` from the model's initial state with the
//! project's DOP853 integrator (tolerances 1e-11 relative, 1e-13 absolute), `A` coming
//! from the symbolic Jacobians at every stage. `Φ(T)` is the monodromy matrix; its
//! eigenvalues `μ` are the Floquet multipliers and `s = ln(μ) / T` the exponents. The
//! exponent's real part is the growth rate; its imaginary part is known only modulo the
//! period's frequency `2π/T` (the rotor frequency when `T` is one revolution): the
//! principal value `arg(μ)/T` is reported, and `frequency_hz` means "this plus any whole
//! multiple of `1/T`". A multiplier with `|μ| > 1 + 1e-6` is unstable.
//!
//! When the initial state is a periodic solution (an equilibrium of the periodic system,
//! such as the undisturbed rotor), this is the classical Floquet analysis of that
//! solution; for a linear model the reference trajectory does not matter at all.

use nalgebra::DMatrix;

use crate::integrate::{Method, OdeSystem, Options, RhsError, integrate};
use crate::model::Model;

use super::Linearizer;
use super::eigen::eigen;
use super::{LinearError, linearizer_for};

/// `|μ|` above `1 + UNSTABLE_MARGIN` counts as unstable.
pub const UNSTABLE_MARGIN: f64 = 1e-6;

/// One Floquet multiplier and its exponent.
#[derive(Clone, Debug, PartialEq)]
pub struct FloquetExponent {
    /// Real part of the multiplier `μ`.
    pub multiplier_re: f64,
    /// Imaginary part of the multiplier.
    pub multiplier_im: f64,
    /// `|μ|`.
    pub modulus: f64,
    /// Growth rate `ln|μ| / T` (1/s; positive grows).
    pub exponent_re: f64,
    /// Principal frequency `arg(μ) / T` (rad/s, in `(−π/T, π/T]`), known modulo `2π/T`.
    pub exponent_im: f64,
    /// `|arg μ| / (2π T)` (Hz), known modulo `1/T`.
    pub frequency_hz: f64,
    /// `−Re s / |s|` with the principal frequency (0 when `s = 0`).
    pub damping_ratio: f64,
    /// `|μ| > 1 + UNSTABLE_MARGIN`.
    pub unstable: bool,
}

/// The Floquet analysis of a model over one period.
#[derive(Clone, Debug, PartialEq)]
pub struct FloquetResult {
    /// The period (s).
    pub period: f64,
    /// State names (the rows and columns of the monodromy matrix).
    pub states: Vec<String>,
    /// `Φ(T)`.
    pub monodromy: DMatrix<f64>,
    /// The multipliers, largest modulus first.
    pub multipliers: Vec<FloquetExponent>,
    /// True if no multiplier is unstable.
    pub stable: bool,
    /// The state after one period, `x(T)` (equal to `x(0)` on a periodic orbit).
    pub end_state: Vec<f64>,
}

/// The state and the variational equations as one ODE system.
struct Variational<'a> {
    model: &'a mut dyn Model,
    lin: &'a Linearizer,
    params: Vec<f64>,
    inputs: Vec<f64>,
}

impl OdeSystem for Variational<'_> {
    fn dim(&self) -> usize {
        let m = self.model.n_states();
        m + m * m
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), RhsError> {
        let m = self.model.n_states();
        let (x, phi) = y.split_at(m);
        let (dx, dphi) = dy.split_at_mut(m);
        self.model
            .rhs(t, x, dx)
            .map_err(|e| RhsError::new(e.to_string()))?;
        let a = self
            .lin
            .a_matrix(t, x, &self.params, &self.inputs)
            .map_err(|e| RhsError::new(e.to_string()))?;
        // Φ is stored column-major, as nalgebra does.
        let phi = DMatrix::from_column_slice(m, m, phi);
        let prod = a * phi;
        dphi.copy_from_slice(prod.as_slice());
        Ok(())
    }

    /// The model's switching functions of the state part: the Jacobian changes branch
    /// where the model does, so the integrator ends a step there as in a simulation.
    fn switch_count(&self) -> usize {
        self.model.switch_count()
    }

    fn switches(&mut self, t: f64, y: &[f64], g: &mut [f64]) -> Result<(), RhsError> {
        let m = self.model.n_states();
        self.model
            .switches(t, &y[..m], g)
            .map_err(|e| RhsError::new(e.to_string()))
    }
}

/// The Floquet multipliers of `model` over `period`, about the trajectory from its
/// initial state (see the [module docs](self)).
pub fn floquet(model: &mut dyn Model, period: f64) -> Result<FloquetResult, LinearError> {
    if !(period.is_finite() && period > 0.0) {
        return Err(LinearError::BadPeriod(period));
    }
    let lin = linearizer_for(model.ir())?;
    let m = model.n_states();
    let values = model.values().clone();
    let mut y0 = values.initial.clone();
    let eye = DMatrix::<f64>::identity(m, m);
    y0.extend_from_slice(eye.as_slice());
    let states = lin.jacobians().state_names();
    let mut sys = Variational {
        model,
        lin: &lin,
        params: values.params.clone(),
        inputs: values.inputs.clone(),
    };
    let opts = Options {
        method: Method::Dop853,
        rtol: 1e-11,
        atol: 1e-13,
        ..Options::default()
    };
    let mut last: Option<Vec<f64>> = None;
    integrate(&mut sys, 0.0, &y0, period, period, &opts, |t, y| {
        if t > 0.0 {
            last = Some(y.to_vec());
        }
    })
    .map_err(LinearError::FloquetIntegration)?;
    let y = last.ok_or(LinearError::NoEndState)?;
    let monodromy = DMatrix::from_column_slice(m, m, &y[m..]);
    let e = eigen(&monodromy)?;
    let mut multipliers: Vec<FloquetExponent> = e
        .values
        .iter()
        .map(|mu| {
            let modulus = mu.norm();
            let re = modulus.ln() / period;
            let im = mu.im.atan2(mu.re) / period;
            let s = (re * re + im * im).sqrt();
            FloquetExponent {
                multiplier_re: mu.re,
                multiplier_im: mu.im,
                modulus,
                exponent_re: re,
                exponent_im: im,
                frequency_hz: im.abs() / (2.0 * std::f64::consts::PI),
                damping_ratio: if s > 0.0 { 0.0 - re / s } else { 0.0 },
                unstable: modulus > 1.0 + UNSTABLE_MARGIN,
            }
        })
        .collect();
    multipliers.sort_by(|a, b| {
        b.modulus
            .total_cmp(&a.modulus)
            .then(b.exponent_im.total_cmp(&a.exponent_im))
    });
    let stable = !multipliers.iter().any(|f| f.unstable);
    Ok(FloquetResult {
        period,
        states,
        monodromy,
        multipliers,
        stable,
        end_state: y[..m].to_vec(),
    })
}

/// The period of one revolution of a driven coordinate `name` whose prescribed motion has
/// a constant rate (`psi driven Omega*t` gives `2π/Omega`), with the model's current
/// parameter values.
pub fn period_of(model: &dyn Model, name: &str) -> Result<f64, LinearError> {
    let ir = model.ir();
    let j = ir
        .coord_index(name)
        .ok_or_else(|| LinearError::NotACoordinate {
            name: name.into(),
            model: ir.name.clone(),
        })?;
    let modeldsl::CoordKind::Driven(expr) = &ir.coords[j].kind else {
        return Err(LinearError::NotDriven(name.into()));
    };
    let mut p = codegen::Pool::new();
    let e = codegen::kane::lower_plain(&mut p, expr);
    let rate = p.diff(e, codegen::Sym::Time);
    let accel = p.diff(rate, codegen::Sym::Time);
    let only_params = p
        .free_syms(rate)
        .iter()
        .all(|s| matches!(s, codegen::Sym::Param(_)));
    if !p.is_zero(accel) || !only_params {
        return Err(LinearError::NotConstantRate(name.into()));
    }
    let params = &model.values().params;
    let w = p.eval(rate, &|s| match s {
        codegen::Sym::Param(i) => params[i as usize],
        _ => 0.0,
    });
    if !(w.is_finite() && w != 0.0) {
        return Err(LinearError::NoPeriod {
            name: name.into(),
            rate: w,
        });
    }
    Ok(2.0 * std::f64::consts::PI / w.abs())
}
