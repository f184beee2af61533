//! The run-time evaluation of derived equations: a set of instruction tapes over one slot
//! layout, evaluated without allocation. This is the engine behind models that were not
//! compiled into the binary, and the reference the generated code is tested against.

use crate::kane::Equations;
use std::collections::HashMap;

use super::{Tape, TapeError};
use crate::sym::{Id, Sym};

/// Where each symbol lives in the slot vector a [`Program`] evaluates over.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Layout {
    /// Number of parameters.
    pub n_params: usize,
    /// Number of inputs.
    pub n_inputs: usize,
    /// Number of coordinates (all kinds).
    pub n_coords: usize,
    /// Number of speeds.
    pub n_speeds: usize,
}

impl Layout {
    /// The layout of a model's symbols.
    pub fn of(eq: &Equations) -> Layout {
        Layout {
            n_params: eq.model.params.len(),
            n_inputs: eq.model.inputs.len(),
            n_coords: eq.model.coords.len(),
            n_speeds: eq.model.speeds.len(),
        }
    }

    /// Slot of time.
    pub fn time(&self) -> usize {
        0
    }

    /// Slot of parameter `i`.
    pub fn param(&self, i: usize) -> usize {
        1 + i
    }

    /// Slot of input `i`.
    pub fn input(&self, i: usize) -> usize {
        1 + self.n_params + i
    }

    /// Slot of coordinate `j`.
    pub fn coord(&self, j: usize) -> usize {
        1 + self.n_params + self.n_inputs + j
    }

    /// Slot of speed `i`.
    pub fn speed(&self, i: usize) -> usize {
        1 + self.n_params + self.n_inputs + self.n_coords + i
    }

    /// Slot of the derivative of speed `i`.
    pub fn speed_dot(&self, i: usize) -> usize {
        1 + self.n_params + self.n_inputs + self.n_coords + self.n_speeds + i
    }

    /// Total number of slots.
    pub fn len(&self) -> usize {
        1 + self.n_params + self.n_inputs + self.n_coords + 2 * self.n_speeds
    }

    /// True if there are no slots beyond time (never, in practice).
    pub fn is_empty(&self) -> bool {
        false
    }

    /// The slot of a symbol (`Var` symbols have none).
    pub fn slot_of(&self, s: Sym) -> Option<usize> {
        Some(match s {
            Sym::Time => self.time(),
            Sym::Param(i) if (i as usize) < self.n_params => self.param(i as usize),
            Sym::Input(i) if (i as usize) < self.n_inputs => self.input(i as usize),
            Sym::Coord(j) if (j as usize) < self.n_coords => self.coord(j as usize),
            Sym::Speed(i) if (i as usize) < self.n_speeds => self.speed(i as usize),
            Sym::SpeedDot(i) if (i as usize) < self.n_speeds => self.speed_dot(i as usize),
            _ => return None,
        })
    }
}

/// Compiled tapes for one model's equations.
#[derive(Debug)]
pub struct Program {
    /// The slot layout.
    pub layout: Layout,
    /// Coordinate index of each free coordinate, in speed order (the state's first half).
    pub free_coords: Vec<usize>,
    /// qdot (n), upper-triangular M row by row (n(n+1)/2), forcing (n).
    dynamics: Tape,
    outputs: Tape,
    /// The switching functions (see [`Equations::switches`]).
    switches: Tape,
    /// The speed constraints' residuals (see [`Equations::speed_constraints`]).
    constraints: Tape,
}

/// Reusable buffers for [`Program`] evaluation (allocated once).
#[derive(Clone, Debug)]
pub struct Workspace {
    /// The slot vector.
    pub slots: Vec<f64>,
    scratch: Vec<f64>,
    dyn_out: Vec<f64>,
}

/// Results of one dynamics evaluation, borrowed from a [`Workspace`].
#[derive(Debug)]
pub struct Terms<'a> {
    /// Kinematical equations: the free coordinates' rates (speed order).
    pub qdot: &'a [f64],
    /// The upper triangle of the mass matrix, row by row.
    pub mass_upper: &'a [f64],
    /// The forcing vector.
    pub forcing: &'a [f64],
}

impl Program {
    /// Compiles the tapes for `eq`. The dynamics and output tapes read only time,
    /// parameters, inputs, free coordinates, speeds (and speed derivatives): the driven
    /// and dependent coordinates are replaced by their values, so that an evaluation
    /// runs one tape and no separate coordinate pass.
    pub fn compile(eq: &Equations) -> Result<Program, TapeError> {
        let layout = Layout::of(eq);
        let slot = |s: Sym| layout.slot_of(s);
        let n = eq.model.speeds.len();
        let mut roots = eq.qdot.clone();
        for r in 0..n {
            roots.extend_from_slice(&eq.mass[r][r..]);
        }
        roots.extend_from_slice(&eq.forcing);
        let mut pool = eq.pool.clone();
        let values: HashMap<Sym, Id> = eq
            .coord_values
            .iter()
            .map(|&(j, e)| (Sym::Coord(j as u32), e))
            .collect();
        let roots = pool.subs_many(&roots, &values);
        let outputs = pool.subs_many(&eq.outputs, &values);
        let dynamics = Tape::compile(&pool, &roots, &slot)?;
        let outputs = Tape::compile(&pool, &outputs, &slot)?;
        let switches = pool.subs_many(&eq.switches, &values);
        let switches = Tape::compile(&pool, &switches, &slot)?;
        let residuals = eq.constraint_residuals();
        let constraints = pool.subs_many(&residuals, &values);
        let constraints = Tape::compile(&pool, &constraints, &slot)?;
        Ok(Program {
            free_coords: eq.model.speeds.iter().map(|s| s.coord).collect(),
            layout,
            dynamics,
            outputs,
            switches,
            constraints,
        })
    }

    /// Buffers sized for this program.
    pub fn workspace(&self) -> Workspace {
        let n = self.layout.n_speeds;
        let scratch = [
            &self.dynamics,
            &self.outputs,
            &self.switches,
            &self.constraints,
        ]
        .iter()
        .map(|t| t.scratch_len())
        .max()
        .unwrap_or(0);
        Workspace {
            slots: vec![0.0; self.layout.len()],
            scratch: vec![0.0; scratch],
            dyn_out: vec![0.0; 2 * n + n * (n + 1) / 2],
        }
    }

    /// Loads time, parameters, inputs and the state `x = [free q, u]` into the slots
    /// (what [`Program::dynamics`] and [`Program::outputs`] read).
    pub fn load(&self, ws: &mut Workspace, t: f64, x: &[f64], params: &[f64], inputs: &[f64]) {
        let l = &self.layout;
        ws.slots[l.time()] = t;
        ws.slots[l.param(0)..l.param(0) + l.n_params].copy_from_slice(params);
        ws.slots[l.input(0)..l.input(0) + l.n_inputs].copy_from_slice(inputs);
        for (i, &j) in self.free_coords.iter().enumerate() {
            ws.slots[l.coord(j)] = x[i];
        }
        let n = l.n_speeds;
        ws.slots[l.speed(0)..l.speed(0) + n].copy_from_slice(&x[n..2 * n]);
    }

    /// Evaluates the kinematical equations, mass matrix and forcing at the loaded state.
    pub fn dynamics<'a>(&self, ws: &'a mut Workspace) -> Terms<'a> {
        self.dynamics
            .eval(&ws.slots, &mut ws.scratch, &mut ws.dyn_out);
        let n = self.layout.n_speeds;
        let m = n * (n + 1) / 2;
        let (qdot, rest) = ws.dyn_out.split_at(n);
        let (mass_upper, forcing) = rest.split_at(m);
        Terms {
            qdot,
            mass_upper,
            forcing,
        }
    }

    /// Number of switching functions.
    pub fn n_switches(&self) -> usize {
        self.switches.outputs_len()
    }

    /// Evaluates the switching functions at the loaded state into `g`
    /// (`g.len() == n_switches()`).
    pub fn switches(&self, ws: &mut Workspace, g: &mut [f64]) {
        self.switches.eval(&ws.slots, &mut ws.scratch, g);
    }

    /// Number of speed constraints.
    pub fn n_constraints(&self) -> usize {
        self.constraints.outputs_len()
    }

    /// Evaluates the speed constraints' residuals at the loaded state into `g`
    /// (`g.len() == n_constraints()`).
    pub fn constraints(&self, ws: &mut Workspace, g: &mut [f64]) {
        self.constraints.eval(&ws.slots, &mut ws.scratch, g);
    }

    /// Evaluates the outputs at the loaded state, given the speed derivatives.
    pub fn outputs(&self, ws: &mut Workspace, udot: &[f64], out: &mut [f64]) {
        let l = &self.layout;
        ws.slots[l.speed_dot(0)..l.speed_dot(0) + l.n_speeds].copy_from_slice(udot);
        self.outputs.eval(&ws.slots, &mut ws.scratch, out);
    }
}
