//! The Dormand–Prince 8(5,3) method (DOP853) of Hairer, Nørsett & Wanner I, §II.10: twelve
//! stages plus the derivative at the new point, an error estimate that blends the 5th-
//! and 3rd-order embedded solutions, and a 7th-order continuous extension built from three
//! extra stages. The constants are those of Hairer's published DOP853 code (rounded to
//! `f64`); the order conditions they must satisfy are checked in the tests.

// Component loops over several same-length slices read best with an index.
#![allow(clippy::needless_range_loop)]

use super::OdeSystem;
use super::stepper::{ControlParams, Fallible, Rhs, Step, Stepper, Tolerances, dense_base};

/// Nodes: stages 0..=11 of the step, 12 is the derivative at the new point, 13..=15 the
/// extra stages of the dense output.
pub(crate) const C: [f64; 16] = [
    0.0,
    0.05260015195876773,
    0.0789002279381516,
    0.1183503419072274,
    0.2816496580927726,
    0.3333333333333333,
    0.25,
    0.3076923076923077,
    0.6512820512820513,
    0.6,
    0.8571428571428571,
    1.0,
    0.0,
    0.1,
    0.2,
    0.7777777777777778,
];
/// Stage coefficients by row (row i uses stages 0..i; rows 0 and 12 are unused).
pub(crate) const A: [[f64; 15]; 16] = [
    [
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ],
    [
        0.05260015195876773,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.0197250569845379,
        0.0591751709536137,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.02958758547680685,
        0.0,
        0.08876275643042054,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.2413651341592667,
        0.0,
        -0.8845494793282861,
        0.924834003261792,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.037037037037037035,
        0.0,
        0.0,
        0.17082860872947386,
        0.12546768756682242,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.037109375,
        0.0,
        0.0,
        0.17025221101954405,
        0.06021653898045596,
        -0.017578125,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.03709200011850479,
        0.0,
        0.0,
        0.17038392571223998,
        0.10726203044637328,
        -0.015319437748624402,
        0.008273789163814023,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.6241109587160757,
        0.0,
        0.0,
        -3.3608926294469414,
        -0.868219346841726,
        27.59209969944671,
        20.154067550477894,
        -43.48988418106996,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.47766253643826434,
        0.0,
        0.0,
        -2.4881146199716677,
        -0.590290826836843,
        21.230051448181193,
        15.279233632882423,
        -33.28821096898486,
        -0.020331201708508627,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        -0.9371424300859873,
        0.0,
        0.0,
        5.186372428844064,
        1.0914373489967295,
        -8.149787010746927,
        -18.52006565999696,
        22.739487099350505,
        2.4936055526796523,
        -3.0467644718982196,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        2.273310147516538,
        0.0,
        0.0,
        -10.53449546673725,
        -2.0008720582248625,
        -17.9589318631188,
        27.94888452941996,
        -2.8589982771350235,
        -8.87285693353063,
        12.360567175794303,
        0.6433927460157636,
        0.0,
        0.0,
        0.0,
        0.0,
    ],
    [
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
    ],
    [
        0.056167502283047954,
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        0.25350021021662483,
        -0.2462390374708025,
        -0.12419142326381637,
        0.15329179827876568,
        0.00820105229563469,
        0.007567897660545699,
        -0.008298,
        0.0,
        0.0,
    ],
    [
        0.03183464816350214,
        0.0,
        0.0,
        0.0,
        0.0,
        0.028300909672366776,
        0.053541988307438566,
        -0.05492374857139099,
        0.0,
        0.0,
        -0.00010834732869724932,
        0.0003825710908356584,
        -0.00034046500868740456,
        0.1413124436746325,
        0.0,
    ],
    [
        -0.42889630158379194,
        0.0,
        0.0,
        0.0,
        0.0,
        -4.697621415361164,
        7.683421196062599,
        4.06898981839711,
        0.3567271874552811,
        0.0,
        0.0,
        0.0,
        -0.0013990241651590145,
        2.9475147891527724,
        -9.15095847217987,
    ],
];
/// 8th-order weights.
pub(crate) const B: [f64; 12] = [
    0.054293734116568765,
    0.0,
    0.0,
    0.0,
    0.0,
    4.450312892752409,
    1.8915178993145003,
    -5.801203960010585,
    0.3111643669578199,
    -0.1521609496625161,
    0.20136540080403034,
    0.04471061572777259,
];
/// Weights of the embedded 3rd-order solution.
pub(crate) const BHH: [f64; 12] = [
    0.2440944881889764,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
    0.7338466882816118,
    0.0,
    0.0,
    0.022058823529411766,
];
/// Weights of the 5th-order error estimate.
pub(crate) const ER: [f64; 12] = [
    0.01312004499419488,
    0.0,
    0.0,
    0.0,
    0.0,
    -1.2251564463762044,
    -0.4957589496572502,
    1.6643771824549864,
    -0.35032884874997366,
    0.3341791187130175,
    0.08192320648511571,
    -0.022355307863886294,
];
/// Weights of the four high-order dense-output coefficients over all 16 stages.
pub(crate) const D: [[f64; 16]; 4] = [
    [
        -8.428938276109013,
        0.0,
        0.0,
        0.0,
        0.0,
        0.5667149535193777,
        -3.0689499459498917,
        2.38466765651207,
        2.117034582445028,
        -0.871391583777973,
        2.2404374302607883,
        0.6315787787694688,
        -0.08899033645133331,
        18.148505520854727,
        -9.194632392478356,
        -4.436036387594894,
    ],
    [
        10.427508642579134,
        0.0,
        0.0,
        0.0,
        0.0,
        242.28349177525817,
        165.20045171727028,
        -374.5467547226902,
        -22.113666853125306,
        7.733432668472264,
        -30.674084731089398,
        -9.332130526430229,
        15.697238121770845,
        -31.139403219565178,
        -9.35292435884448,
        35.81684148639408,
    ],
    [
        19.985053242002433,
        0.0,
        0.0,
        0.0,
        0.0,
        -387.0373087493518,
        -189.17813819516758,
        527.8081592054236,
        -11.57390253995963,
        6.8812326946963,
        -1.0006050966910838,
        0.7777137798053443,
        -2.778205752353508,
        -60.19669523126412,
        84.32040550667716,
        11.99229113618279,
    ],
    [
        -25.69393346270375,
        0.0,
        0.0,
        0.0,
        0.0,
        -154.18974869023643,
        -231.5293791760455,
        357.6391179106141,
        93.40532418362432,
        -37.45832313645163,
        104.0996495089623,
        29.8402934266605,
        -43.53345659001114,
        96.32455395918828,
        -39.17726167561544,
        -149.72683625798564,
    ],
];

/// Stage and dense-output storage for DOP853, and the tolerances of its error test.
pub(crate) struct Dop853 {
    tol: Tolerances,
    /// `k[j]` is the derivative of stage `j` (`k[0]` the one at the step's start, `k[12]`
    /// the one at its end).
    k: Vec<Vec<f64>>,
    stage: Vec<f64>,
    /// Dense output coefficients (Hairer's `rcont1..8`).
    r: [Vec<f64>; 8],
}

/// Adds `h a[j] k[j]` to `out` for each stage `j` with a non-zero weight, in order of `j`
/// (one stage at a time, as in Hairer's code, so the rounding is the code's).
fn add_stages(out: &mut [f64], h: f64, a: &[f64], k: &[Vec<f64>]) {
    for (&aj, kj) in a.iter().zip(k) {
        if aj != 0.0 {
            for (o, kc) in out.iter_mut().zip(kj) {
                *o += h * aj * kc;
            }
        }
    }
}

impl Dop853 {
    pub fn new(n: usize, tol: Tolerances) -> Self {
        Self {
            tol,
            k: vec![vec![0.0; n]; 16],
            stage: vec![0.0; n],
            r: std::array::from_fn(|_| vec![0.0; n]),
        }
    }

    /// Evaluates stage `i` from the stages before it.
    fn stage<S: OdeSystem>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        i: usize,
        step: &Step<'_>,
    ) -> Fallible<()> {
        let (done, rest) = self.k.split_at_mut(i);
        self.stage.copy_from_slice(step.x);
        add_stages(&mut self.stage, step.h, &A[i], done);
        rhs.eval(step.t + C[i] * step.h, &self.stage, &mut rest[0])
    }
}

impl Stepper for Dop853 {
    const ADAPTIVE: bool = true;
    const ORDER: i32 = 8;
    const CONTROL: ControlParams = ControlParams {
        expo: 1.0 / 8.0,
        beta: 0.0,
        safe: 0.9,
        min_ratio: 0.333,
        max_ratio: 6.0,
    };

    fn attempt<S: OdeSystem>(&mut self, rhs: &mut Rhs<'_, S>, step: Step<'_>) -> Fallible<f64> {
        self.k[0].copy_from_slice(step.f);
        for i in 1..12 {
            self.stage(rhs, i, &step)?;
        }
        let Step { t, h, x, y, fy, .. } = step;
        y.copy_from_slice(x);
        add_stages(y, h, &B, &self.k[..12]);
        rhs.eval(t + h, y, fy)?;
        let n = x.len();
        let tol = &self.tol;
        let (mut err5, mut err3) = (0.0, 0.0);
        for c in 0..n {
            let sc = tol.atol + tol.rtol * x[c].abs().max(y[c].abs());
            let (mut e5, mut e3) = (0.0, 0.0);
            for j in 0..12 {
                e5 += ER[j] * self.k[j][c];
                e3 += (B[j] - BHH[j]) * self.k[j][c];
            }
            err5 += (e5 / sc).powi(2);
            err3 += (e3 / sc).powi(2);
        }
        if n == 0 {
            return Ok(0.0);
        }
        let mut deno = err5 + 0.01 * err3;
        if deno <= 0.0 {
            deno = 1.0;
        }
        Ok(h.abs() * err5 / (n as f64 * deno).sqrt())
    }

    fn prepare_dense<S: OdeSystem>(
        &mut self,
        rhs: &mut Rhs<'_, S>,
        step: &Step<'_>,
    ) -> Fallible<()> {
        self.k[12].copy_from_slice(step.fy);
        for i in 13..16 {
            self.stage(rhs, i, step)?;
        }
        let [r0, r1, r2, r3, rest @ ..] = &mut self.r;
        dense_base([r0, r1, r2, r3], step);
        for (r, d) in rest.iter_mut().zip(&D) {
            r.fill(0.0);
            add_stages(r, 1.0, d, &self.k);
            for rc in r.iter_mut() {
                *rc *= step.h;
            }
        }
        Ok(())
    }

    fn interpolate(&self, theta: f64, out: &mut [f64]) {
        let [r0, r1, r2, r3, r4, r5, r6, r7] = &self.r;
        let s = theta;
        let s1 = 1.0 - theta;
        for c in 0..out.len() {
            let conpar = r4[c] + s * (r5[c] + s1 * (r6[c] + s * r7[c]));
            out[c] = r0[c] + s * (r1[c] + s1 * (r2[c] + s * (r3[c] + s1 * conpar)));
        }
    }
}
