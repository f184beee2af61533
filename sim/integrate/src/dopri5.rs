//! The Dormand–Prince 5(4) pair (DOPRI5): seven stages, first-same-as-last, local
//! extrapolation (the 5th-order solution is propagated), and Shampine's 4th-order
//! continuous extension, with the coefficients of Hairer, Nørsett & Wanner I, Table II.5.2
//! and §II.6.

// Component loops over several same-length slices read best with an index.
#![allow(clippy::needless_range_loop)]

use super::OdeSystem;
use super::stepper::{
    ControlParams, Fallible, Rhs, Step, Stepper, Tolerances, combine, dense_base, weighted,
};

pub(crate) const C2: f64 = 1.0 / 5.0;
pub(crate) const C3: f64 = 3.0 / 10.0;
pub(crate) const C4: f64 = 4.0 / 5.0;
pub(crate) const C5: f64 = 8.0 / 9.0;

pub(crate) const A21: f64 = 1.0 / 5.0;
pub(crate) const A31: f64 = 3.0 / 40.0;
pub(crate) const A32: f64 = 9.0 / 40.0;
pub(crate) const A41: f64 = 44.0 / 45.0;
pub(crate) const A42: f64 = -56.0 / 15.0;
pub(crate) const A43: f64 = 32.0 / 9.0;
pub(crate) const A51: f64 = 19372.0 / 6561.0;
pub(crate) const A52: f64 = -25360.0 / 2187.0;
pub(crate) const A53: f64 = 64448.0 / 6561.0;
pub(crate) const A54: f64 = -212.0 / 729.0;
pub(crate) const A61: f64 = 9017.0 / 3168.0;
pub(crate) const A62: f64 = -355.0 / 33.0;
pub(crate) const A63: f64 = 46732.0 / 5247.0;
pub(crate) const A64: f64 = 49.0 / 176.0;
pub(crate) const A65: f64 = -5103.0 / 18656.0;
/// 5th-order weights (also row 7 of A: the FSAL stage is at the new solution).
pub(crate) const B1: f64 = 35.0 / 384.0;
pub(crate) const B3: f64 = 500.0 / 1113.0;
pub(crate) const B4: f64 = 125.0 / 192.0;
pub(crate) const B5: f64 = -2187.0 / 6784.0;
pub(crate) const B6: f64 = 11.0 / 84.0;
/// Error weights: 5th-order minus 4th-order weights.
pub(crate) const E1: f64 = 71.0 / 57600.0;
pub(crate) const E3: f64 = -71.0 / 16695.0;
pub(crate) const E4: f64 = 71.0 / 1920.0;
pub(crate) const E5: f64 = -17253.0 / 339200.0;
pub(crate) const E6: f64 = 22.0 / 525.0;
pub(crate) const E7: f64 = -1.0 / 40.0;
/// Dense-output weights (Shampine's continuous extension in Hairer's Horner form).
pub(crate) const D1: f64 = -12715105075.0 / 11282082432.0;
pub(crate) const D3: f64 = 87487479700.0 / 32700410799.0;
pub(crate) const D4: f64 = -10690763975.0 / 1880347072.0;
pub(crate) const D5: f64 = 701980252875.0 / 199316789632.0;
pub(crate) const D6: f64 = -1453857185.0 / 822651844.0;
pub(crate) const D7: f64 = 69997945.0 / 29380423.0;

/// Stage and dense-output storage for DOPRI5, and the tolerances of its error test.
pub(crate) struct Dopri5 {
    tol: Tolerances,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    k5: Vec<f64>,
    k6: Vec<f64>,
    stage: Vec<f64>,
    /// Dense output: `y(θ) = r1 + θ (r2 + (1-θ) (r3 + θ (r4 + (1-θ) r5)))`.
    r: [Vec<f64>; 5],
}

impl Dopri5 {
    pub fn new(n: usize, tol: Tolerances) -> Self {
        Self {
            tol,
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            k5: vec![0.0; n],
            k6: vec![0.0; n],
            stage: vec![0.0; n],
            r: std::array::from_fn(|_| vec![0.0; n]),
        }
    }
}

impl Stepper for Dopri5 {
    const ADAPTIVE: bool = true;
    const ORDER: i32 = 5;
    const CONTROL: ControlParams = ControlParams {
        expo: 0.2 - 0.04 * 0.75,
        beta: 0.04,
        safe: 0.9,
        min_ratio: 0.2,
        max_ratio: 10.0,
    };

    fn attempt<S: OdeSystem>(&mut self, rhs: &mut Rhs<'_, S>, step: Step<'_>) -> Fallible<f64> {
        let Step { t, h, x, f, y, fy } = step;
        let k1 = f;
        let s = &mut self.stage;
        // (h a21) k1, rounded as in Hairer's code.
        combine(s, x, h * A21, [1.0], [k1]);
        rhs.eval(t + C2 * h, s, &mut self.k2)?;
        combine(s, x, h, [A31, A32], [k1, &self.k2]);
        rhs.eval(t + C3 * h, s, &mut self.k3)?;
        combine(s, x, h, [A41, A42, A43], [k1, &self.k2, &self.k3]);
        rhs.eval(t + C4 * h, s, &mut self.k4)?;
        let k = [k1, &self.k2, &self.k3, &self.k4];
        combine(s, x, h, [A51, A52, A53, A54], k);
        rhs.eval(t + C5 * h, s, &mut self.k5)?;
        let k = [k1, &self.k2, &self.k3, &self.k4, &self.k5];
        combine(s, x, h, [A61, A62, A63, A64, A65], k);
        rhs.eval(t + h, s, &mut self.k6)?;
        let k = [k1, &self.k3, &self.k4, &self.k5, &self.k6];
        combine(y, x, h, [B1, B3, B4, B5, B6], k);
        rhs.eval(t + h, y, fy)?;
        let [_, k3, k4, k5, k6] = k;
        let k = [k1, k3, k4, k5, k6, &*fy];
        let e = |i| h * weighted([E1, E3, E4, E5, E6, E7], k, i);
        Ok(self.tol.error_norm(x, y, e))
    }

    fn prepare_dense<S: OdeSystem>(&mut self, _: &mut Rhs<'_, S>, step: &Step<'_>) -> Fallible<()> {
        let [r1, r2, r3, r4, r5] = &mut self.r;
        dense_base([r1, r2, r3, r4], step);
        let k = [step.f, &self.k3, &self.k4, &self.k5, &self.k6, &*step.fy];
        let d = [D1, D3, D4, D5, D6, D7];
        for i in 0..r5.len() {
            r5[i] = step.h * weighted(d, k, i);
        }
        Ok(())
    }

    fn interpolate(&self, theta: f64, out: &mut [f64]) {
        let [r1, r2, r3, r4, r5] = &self.r;
        let theta1 = 1.0 - theta;
        for i in 0..out.len() {
            out[i] = r1[i] + theta * (r2[i] + theta1 * (r3[i] + theta * (r4[i] + theta1 * r5[i])));
        }
    }
}
