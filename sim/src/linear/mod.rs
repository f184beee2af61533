//! Linear models and what is done with them: the state-space matrices of a model about an
//! operating point ([`linearize`], from the symbolic Jacobians of
//! [`codegen::jacobian`] evaluated by tapes), its modes ([`modes`]), Campbell diagrams
//! ([`campbell`]), operating points ([`equilibrium`]), the Floquet stability of time-periodic models ([`floquet`]) and their periodic orbits ([`periodic`]).

mod campbell;
mod eigen;
mod equilibrium;
mod error;
mod floquet;
#[cfg(test)]
mod floquet_tests;
pub mod minimal;
mod modes;
pub mod periodic;
#[cfg(test)]
mod tests;

use std::sync::{Arc, Mutex};

use codegen::jacobian::Jacobians;
use codegen::tape::Tape;
use codegen::{Layout, Sym};
use nalgebra::DMatrix;

use crate::model::Model;

pub use campbell::{CampbellPoint, CampbellResult, CampbellTrack, MAC_MIN, SweepPoint, campbell};
pub use eigen::{Eigen, eigen};
pub use equilibrium::{
    EQUILIBRIUM_TOL, Equilibrium, EquilibriumOptions, Residual, equilibrium, moving_coordinates,
    residual_at, state_names,
};
pub use error::LinearError;
pub use floquet::{
    FloquetExponent, FloquetResult, UNSTABLE_MARGIN, exponents, floquet, floquet_options, period_of,
};
pub use modes::{DOMINANT_MIN, Mode, mac, modes};

/// A linear state-space model `δx' = A δx + B δw`, `δy = C δx + D δw` about an operating
/// point.
#[derive(Clone, Debug, PartialEq)]
pub struct LinearModel {
    /// State names: free coordinates (speed order), then speeds.
    pub states: Vec<String>,
    /// How many of the states are coordinates (the first ones); the rest are speeds.
    pub coordinates: usize,
    /// Input names.
    pub inputs: Vec<String>,
    /// Output names.
    pub outputs: Vec<String>,
    /// `∂x'/∂x` (states × states).
    pub a: DMatrix<f64>,
    /// `∂x'/∂w` (states × inputs).
    pub b: DMatrix<f64>,
    /// `∂y/∂x` (outputs × states).
    pub c: DMatrix<f64>,
    /// `∂y/∂w` (outputs × inputs).
    pub d: DMatrix<f64>,
}

/// The symbolic Jacobians of one model compiled into tapes, ready to evaluate at any
/// operating point.
#[derive(Debug)]
pub struct Linearizer {
    jac: Jacobians,
    layout: Layout,
    /// Upper triangle of `M` row by row, then `f`.
    mass_forcing: Tape,
    /// Every block of [`Jacobians::blocks`], flattened.
    blocks: Tape,
    /// [`Jacobians::constraints_x`], flattened.
    constraints: Tape,
}

/// Numbers of one evaluation: `M` and the Jacobian blocks (in [`Jacobians::blocks`] order).
struct Raw {
    mass: DMatrix<f64>,
    blocks: Vec<DMatrix<f64>>,
}

impl Linearizer {
    /// Derives the equations and the symbolic Jacobians of `ir` and compiles their tapes.
    pub fn new(ir: &modeldsl::Model) -> Result<Linearizer, LinearError> {
        let eq = codegen::derive(ir)?;
        let jac = codegen::jacobian::jacobians(&eq)?;
        Linearizer::from_jacobians(jac)
    }

    /// Compiles the tapes of already derived Jacobians.
    pub fn from_jacobians(jac: Jacobians) -> Result<Linearizer, LinearError> {
        let m = &jac.model;
        let layout = Layout {
            n_params: m.params.len(),
            n_inputs: m.inputs.len(),
            n_coords: m.coords.len(),
            n_speeds: m.speeds.len(),
        };
        let slot = |s: Sym| layout.slot_of(s);
        let n = jac.n_speeds();
        let mut mf: Vec<_> = Vec::new();
        for r in 0..n {
            mf.extend_from_slice(&jac.mass[r][r..]);
        }
        mf.extend_from_slice(&jac.forcing);
        let mass_forcing = Tape::compile(&jac.pool, &mf, &slot)?;
        let roots: Vec<_> = jac
            .blocks()
            .iter()
            .flat_map(|b| b.iter().flatten().copied())
            .collect();
        let blocks = Tape::compile(&jac.pool, &roots, &slot)?;
        let constraint_roots: Vec<_> = jac.constraints_x.iter().flatten().copied().collect();
        let constraints = Tape::compile(&jac.pool, &constraint_roots, &slot)?;
        Ok(Linearizer {
            jac,
            layout,
            mass_forcing,
            blocks,
            constraints,
        })
    }

    /// The symbolic Jacobians.
    pub fn jacobians(&self) -> &Jacobians {
        &self.jac
    }

    /// The tapes' input slots at `(t, x)`, with the parameters and inputs.
    fn slots(
        &self,
        t: f64,
        x: &[f64],
        params: &[f64],
        inputs: &[f64],
    ) -> Result<Vec<f64>, LinearError> {
        let l = &self.layout;
        let n = l.n_speeds;
        if x.len() != 2 * n || params.len() != l.n_params || inputs.len() != l.n_inputs {
            return Err(LinearError::Mismatch);
        }
        let mut slots = vec![0.0; l.len()];
        slots[l.time()] = t;
        slots[l.param(0)..l.param(0) + l.n_params].copy_from_slice(params);
        slots[l.input(0)..l.input(0) + l.n_inputs].copy_from_slice(inputs);
        for (k, s) in self.jac.state.iter().enumerate() {
            let slot = l.slot_of(*s).ok_or(LinearError::NoSlot)?;
            slots[slot] = x[k];
        }
        Ok(slots)
    }

    fn raw(&self, t: f64, x: &[f64], params: &[f64], inputs: &[f64]) -> Result<Raw, LinearError> {
        let l = &self.layout;
        let n = l.n_speeds;
        let mut slots = self.slots(t, x, params, inputs)?;
        let mut out = vec![0.0; n * (n + 1) / 2 + n];
        let scratch_len = self
            .mass_forcing
            .scratch_len()
            .max(self.blocks.scratch_len());
        let mut scratch = vec![0.0; scratch_len];
        self.mass_forcing.eval(&slots, &mut scratch, &mut out);
        let mut mass = DMatrix::zeros(n, n);
        let mut k = 0;
        for r in 0..n {
            for s in r..n {
                mass[(r, s)] = out[k];
                mass[(s, r)] = out[k];
                k += 1;
            }
        }
        let ud = solve(&mass, &DMatrix::from_column_slice(n, 1, &out[k..]), t)?;
        for i in 0..n {
            slots[l.speed_dot(i)] = ud[(i, 0)];
        }
        let dims: Vec<(usize, usize)> = (0..7)
            .map(|b| (self.block_rows(b), self.block_cols(b)))
            .collect();
        let total: usize = dims.iter().map(|(r, c)| r * c).sum();
        let mut flat = vec![0.0; total];
        self.blocks.eval(&slots, &mut scratch, &mut flat);
        let mut blocks = Vec::with_capacity(dims.len());
        let mut k = 0;
        for &(rows, cols) in &dims {
            let mat = DMatrix::from_row_slice(rows, cols, &flat[k..k + rows * cols]);
            k += rows * cols;
            blocks.push(mat);
        }
        Ok(Raw { mass, blocks })
    }

    fn block_rows(&self, b: usize) -> usize {
        let n = self.layout.n_speeds;
        if b < 4 {
            n
        } else {
            self.jac.model.outputs.len()
        }
    }

    fn block_cols(&self, b: usize) -> usize {
        let n = self.layout.n_speeds;
        match b {
            0 | 2 | 4 => 2 * n,
            6 => n,
            _ => self.layout.n_inputs,
        }
    }

    /// `∂g/∂x` of the constraints' residuals at `(t, x)` (constraints × states; see
    /// [`Jacobians::constraints_x`]).
    pub fn constraint_jacobian(
        &self,
        t: f64,
        x: &[f64],
        params: &[f64],
        inputs: &[f64],
    ) -> Result<DMatrix<f64>, LinearError> {
        let slots = self.slots(t, x, params, inputs)?;
        let rows = self.jac.constraints_x.len();
        let mut flat = vec![0.0; rows * x.len()];
        let mut scratch = vec![0.0; self.constraints.scratch_len()];
        self.constraints.eval(&slots, &mut scratch, &mut flat);
        Ok(DMatrix::from_row_slice(rows, x.len(), &flat))
    }

    /// `A` only, at `(t, x)` (what an equilibrium's Newton steps need).
    pub fn a_matrix(
        &self,
        t: f64,
        x: &[f64],
        params: &[f64],
        inputs: &[f64],
    ) -> Result<DMatrix<f64>, LinearError> {
        let raw = self.raw(t, x, params, inputs)?;
        let n = self.layout.n_speeds;
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.rows_mut(0, n).copy_from(&raw.blocks[0]);
        a.rows_mut(n, n)
            .copy_from(&solve(&raw.mass, &raw.blocks[2], t)?);
        Ok(a)
    }

    /// The linear model at `(t, x)` with the given parameters and inputs.
    pub fn linearize_at(
        &self,
        t: f64,
        x: &[f64],
        params: &[f64],
        inputs: &[f64],
    ) -> Result<LinearModel, LinearError> {
        let raw = self.raw(t, x, params, inputs)?;
        let n = self.layout.n_speeds;
        let nw = self.layout.n_inputs;
        let mut a = DMatrix::zeros(2 * n, 2 * n);
        a.rows_mut(0, n).copy_from(&raw.blocks[0]);
        let a_u = solve(&raw.mass, &raw.blocks[2], t)?;
        a.rows_mut(n, n).copy_from(&a_u);
        let mut b = DMatrix::zeros(2 * n, nw);
        b.rows_mut(0, n).copy_from(&raw.blocks[1]);
        let b_u = solve(&raw.mass, &raw.blocks[3], t)?;
        b.rows_mut(n, n).copy_from(&b_u);
        let c = &raw.blocks[4] + &raw.blocks[6] * &a_u;
        let d = &raw.blocks[5] + &raw.blocks[6] * &b_u;
        let m = &self.jac.model;
        Ok(LinearModel {
            coordinates: n,
            states: self.jac.state_names(),
            inputs: m.inputs.iter().map(|i| i.name.clone()).collect(),
            outputs: m.outputs.iter().map(|o| o.name.clone()).collect(),
            a,
            b,
            c,
            d,
        })
    }
}

/// Solves `M X = R` for the symmetric positive definite mass matrix.
fn solve(mass: &DMatrix<f64>, rhs: &DMatrix<f64>, t: f64) -> Result<DMatrix<f64>, LinearError> {
    let chol = mass.clone().cholesky().ok_or(LinearError::MassAt { t })?;
    Ok(chol.solve(rhs))
}

type Cache = Mutex<Vec<(modeldsl::Model, Arc<Linearizer>)>>;

static LINEARIZERS: std::sync::OnceLock<Cache> = std::sync::OnceLock::new();

/// The compiled Jacobians of `ir`, derived once per distinct model and kept for the
/// process's lifetime (a Campbell sweep or a study linearizes the same model many times).
pub fn linearizer_for(ir: &modeldsl::Model) -> Result<Arc<Linearizer>, LinearError> {
    let cache = LINEARIZERS.get_or_init(|| Mutex::new(Vec::new()));
    if let Some((_, l)) = cache
        .lock()
        .map_err(|_| LinearError::CachePoisoned)?
        .iter()
        .find(|(m, _)| m == ir)
    {
        return Ok(Arc::clone(l));
    }
    let l = Arc::new(Linearizer::new(ir)?);
    cache
        .lock()
        .map_err(|_| LinearError::CachePoisoned)?
        .push((ir.clone(), Arc::clone(&l)));
    Ok(l)
}

/// The linear model of `model` about its current initial state, parameters and inputs
/// (`model.values()`) at time `t`.
pub fn linearize(model: &dyn Model, t: f64) -> Result<LinearModel, LinearError> {
    let lin = linearizer_for(model.ir())?;
    let v = model.values();
    lin.linearize_at(t, &v.initial, &v.params, &v.inputs)
}
