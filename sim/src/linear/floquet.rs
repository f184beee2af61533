//! Floquet stability of a time-periodic model.
//!
//! The monodromy matrix `Φ(T) = ∂x(T)/∂x(0)` of the trajectory from the model's initial
//! state is the derivative of the period map, by central differences
//! ([`crate::linear::periodic::monodromy`]), the period map integrated with the
//! project's DOP853 integrator at 1e-11 relative and 1e-13 absolute tolerance. Its
//! eigenvalues `μ` are the Floquet multipliers and `s = ln(μ) / T` the exponents. The
//! exponent's real part is the growth rate; its imaginary part is known only modulo the
//! period's frequency `2π/T` (the rotor frequency when `T` is one revolution): the
//! principal value `arg(μ)/T` is reported, and `frequency_hz` means "this plus any whole
//! multiple of `1/T`". A multiplier with `|μ| > 1 + 1e-6` is unstable.
//!
//! When the initial state is a periodic solution (an equilibrium of the periodic system,
//! such as the undisturbed rotor), this is the classical Floquet analysis of that
//! solution; for a linear model the reference trajectory does not matter at all.
//!
//! The differences need only the model's right-hand side, so non-smooth models (contact
//! penalties, `max`, `if`) are treated as a simulation treats them. The variational
//! equations `Φ' = A Φ` were measured beside them and removed: on a damped oscillator
//! (`exp(λT)` known) both were within 3e-12 of the closed form, and the variational
//! equations took a sixth of the time on the hovering helicopter, but on the helicopter
//! on its skids their step size underflowed at the first contact switch (the Jacobian
//! jumps where the contact forces only kink).

use nalgebra::DMatrix;

use crate::integrate::{Method, Options};
use crate::model::Model;

use super::LinearError;
use super::eigen::eigen;
use super::periodic::{Differences, ignorable_coordinates, monodromy};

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

/// The integrator settings of [`floquet`]'s period map: Dormand–Prince 8(5,3) at 1e-11
/// relative and 1e-13 absolute tolerance.
pub fn floquet_options() -> Options {
    Options {
        method: Method::Dop853,
        rtol: 1e-11,
        atol: 1e-13,
        ..Options::default()
    }
}

/// The multipliers of a monodromy matrix over `period` with their exponents, largest
/// modulus first (equal moduli: larger imaginary part first).
pub fn exponents(
    monodromy: &DMatrix<f64>,
    period: f64,
) -> Result<Vec<FloquetExponent>, LinearError> {
    let e = eigen(monodromy)?;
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
    Ok(multipliers)
}

/// The Floquet multipliers of `model` over `period`, about the trajectory from its
/// initial state (see the [module docs](self)).
pub fn floquet(model: &mut dyn Model, period: f64) -> Result<FloquetResult, LinearError> {
    if !(period.is_finite() && period > 0.0) {
        return Err(LinearError::BadPeriod(period));
    }
    let x0 = model.values().initial.clone();
    let n = model.n_states();
    // A coordinate no derivative depends on only carries itself along: its column of the
    // monodromy is exactly its unit vector, which differences would only blur.
    let ignorable = ignorable_coordinates(model, 0.0)?;
    let moving: Vec<usize> = (0..n).filter(|j| !ignorable.contains(j)).collect();
    let opts = floquet_options();
    let phi =
        monodromy(model, &x0, &moving, period, Differences::Central, &opts).map_err(
            |e| match e {
                LinearError::Integration(e) => LinearError::FloquetIntegration(e),
                other => other,
            },
        )?;
    let mut matrix = DMatrix::identity(n, n);
    for (c, &j) in moving.iter().enumerate() {
        matrix.set_column(j, &phi.matrix.column(c));
    }
    let multipliers = exponents(&matrix, period)?;
    let stable = !multipliers.iter().any(|f| f.unstable);
    Ok(FloquetResult {
        period,
        states: super::equilibrium::state_names(model),
        monodromy: matrix,
        multipliers,
        stable,
        end_state: phi.end_state,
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
