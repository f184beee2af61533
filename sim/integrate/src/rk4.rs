//! The classical fourth-order Runge–Kutta method with a fixed step. The derivative at the
//! end of a step is computed once and reused as the first stage of the next step, which
//! also gives the cubic Hermite dense output (exact for cubics, local error O(h^4),
//! consistent with the method's global order 4) at no extra cost.

// Component loops over several same-length slices read best with an index.
#![allow(clippy::needless_range_loop)]

use super::OdeSystem;
use super::stepper::{ControlParams, Fallible, Rhs, Step, Stepper, combine};

/// Stage and dense-output storage for RK4.
pub(crate) struct Rk4 {
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    stage: Vec<f64>,
    /// Step data for the Hermite interpolant: x, y, h f(x), h f(y).
    x0: Vec<f64>,
    x1: Vec<f64>,
    hf0: Vec<f64>,
    hf1: Vec<f64>,
}

impl Rk4 {
    pub fn new(n: usize) -> Self {
        Self {
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            stage: vec![0.0; n],
            x0: vec![0.0; n],
            x1: vec![0.0; n],
            hf0: vec![0.0; n],
            hf1: vec![0.0; n],
        }
    }
}

impl Stepper for Rk4 {
    const ADAPTIVE: bool = false;
    const ORDER: i32 = 4;
    /// Unused: every step is accepted.
    const CONTROL: ControlParams = ControlParams {
        expo: 0.2,
        beta: 0.0,
        safe: 0.9,
        min_ratio: 1.0,
        max_ratio: 1.0,
    };

    fn attempt<S: OdeSystem>(&mut self, rhs: &mut Rhs<'_, S>, step: Step<'_>) -> Fallible<f64> {
        let Step { t, h, x, f, y, fy } = step;
        let s = &mut self.stage;
        combine(s, x, 0.5 * h, [1.0], [f]);
        rhs.eval(t + 0.5 * h, s, &mut self.k2)?;
        combine(s, x, 0.5 * h, [1.0], [&self.k2]);
        rhs.eval(t + 0.5 * h, s, &mut self.k3)?;
        combine(s, x, h, [1.0], [&self.k3]);
        rhs.eval(t + h, s, &mut self.k4)?;
        for i in 0..x.len() {
            y[i] = x[i] + h / 6.0 * (f[i] + 2.0 * (self.k2[i] + self.k3[i]) + self.k4[i]);
        }
        rhs.eval(t + h, y, fy)?;
        Ok(0.0)
    }

    fn prepare_dense<S: OdeSystem>(&mut self, _: &mut Rhs<'_, S>, step: &Step<'_>) -> Fallible<()> {
        let h = step.h;
        self.x0.copy_from_slice(step.x);
        self.x1.copy_from_slice(step.y);
        for (hf0, f) in self.hf0.iter_mut().zip(step.f) {
            *hf0 = h * f;
        }
        for (hf1, fy) in self.hf1.iter_mut().zip(&*step.fy) {
            *hf1 = h * fy;
        }
        Ok(())
    }

    fn interpolate(&self, theta: f64, out: &mut [f64]) {
        for i in 0..out.len() {
            let (a, b) = (self.x0[i], self.x1[i]);
            let d = b - a;
            out[i] = (1.0 - theta) * a
                + theta * b
                + theta
                    * (theta - 1.0)
                    * ((1.0 - 2.0 * theta) * d + (theta - 1.0) * self.hf0[i] + theta * self.hf1[i]);
        }
    }
}
