//! The quaternion free joint: `models/tumbling_brick.mdl` against Euler's equations and
//! the quaternion's kinematics at random states, its energy, angular momentum and
//! quaternion norm along a tumble through the orientations where 3-2-1 angles are
//! singular, and the intermediate-axis instability's growth rate (and its absence about
//! the greatest axis).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sim::model::{EngineChoice, Model};
use sim::simulate::simulate;

use crate::support::{open, params, tight_run};

/// The state: x, y, z, e0..e3, then vx, vy, vz, wx, wy, wz and the norm rate.
const E: usize = 3;
const V: usize = 7;
const W: usize = 10;

/// `O ← body` of the quaternion `e` (scalar first), normalised.
fn rotation(e: [f64; 4]) -> [[f64; 3]; 3] {
    let n = e.iter().map(|x| x * x).sum::<f64>();
    let [a, b, c, d] = e;
    [
        [
            a * a + b * b - c * c - d * d,
            2.0 * (b * c - a * d),
            2.0 * (b * d + a * c),
        ],
        [
            2.0 * (b * c + a * d),
            a * a - b * b + c * c - d * d,
            2.0 * (c * d - a * b),
        ],
        [
            2.0 * (b * d - a * c),
            2.0 * (c * d + a * b),
            a * a - b * b - c * c + d * d,
        ],
    ]
    .map(|row| row.map(|x| x / n))
}

fn quaternion(x: &[f64]) -> [f64; 4] {
    [x[E], x[E + 1], x[E + 2], x[E + 3]]
}

#[test]
fn the_brick_follows_eulers_equations_and_the_quaternions_kinematics() {
    let mut rng = ChaCha8Rng::seed_from_u64(4);
    for engine in [EngineChoice::Interpreted, EngineChoice::Generated] {
        let mut model = open("tumbling_brick", engine);
        let i = params(model.as_ref(), ["Ix", "Iy", "Iz"]);
        for _ in 0..20 {
            let mut x: Vec<f64> = (0..14).map(|_| rng.random_range(-1.0..1.0)).collect();
            x[13] = 0.0;
            let mut dx = vec![0.0; 14];
            model.rhs(0.0, &x, &mut dx).unwrap();
            let [e0, e1, e2, e3] = quaternion(&x);
            let [wx, wy, wz] = [x[W], x[W + 1], x[W + 2]];
            let e_dot = [
                -0.5 * (e1 * wx + e2 * wy + e3 * wz),
                0.5 * (e0 * wx - e3 * wy + e2 * wz),
                0.5 * (e3 * wx + e0 * wy - e1 * wz),
                0.5 * (-e2 * wx + e1 * wy + e0 * wz),
            ];
            let w_dot = [
                (i[1] - i[2]) * wy * wz / i[0],
                (i[2] - i[0]) * wz * wx / i[1],
                (i[0] - i[1]) * wx * wy / i[2],
            ];
            for k in 0..3 {
                assert!((dx[k] - x[V + k]).abs() <= 1e-15, "{engine:?} {dx:?}");
                assert!(dx[V + k].abs() <= 1e-13, "{engine:?} no force: {dx:?}");
                assert!((dx[W + k] - w_dot[k]).abs() <= 1e-12, "{engine:?} {dx:?}");
            }
            for k in 0..4 {
                assert!((dx[E + k] - e_dot[k]).abs() <= 1e-15, "{engine:?} {dx:?}");
            }
            assert!(dx[13].abs() <= 1e-15, "the norm rate stays zero: {dx:?}");
        }
    }
}

/// The angular momentum in `N` at state `x`: `R (I w)`.
fn momentum(i: [f64; 3], x: &[f64]) -> [f64; 3] {
    let r = rotation(quaternion(x));
    let h = [i[0] * x[W], i[1] * x[W + 1], i[2] * x[W + 2]];
    std::array::from_fn(|a| (0..3).map(|b| r[a][b] * h[b]).sum())
}

#[test]
fn a_tumble_through_the_euler_angles_singularity_keeps_energy_momentum_and_norm() {
    let mut model = open("tumbling_brick", EngineChoice::Generated);
    let i = params(model.as_ref(), ["Ix", "Iy", "Iz"]);
    let traj = simulate(model.as_mut(), &tight_run(20.0, 1e-11)).unwrap();
    let energy = traj.series("energy").unwrap();
    let norm = traj.series("quaternion_norm").unwrap();
    // Each row starts with the state, coordinates then speeds.
    let at = |k: usize| -> Vec<f64> { traj.rows[k][..14].to_vec() };
    let h0 = momentum(i, &at(0));
    let scale = h0.iter().map(|h| h * h).sum::<f64>().sqrt();
    let (mut worst_h, mut most_pitch, mut signs) = (0.0f64, 0.0f64, [false; 2]);
    for (k, norm_k) in norm.iter().enumerate() {
        let x = at(k);
        let h = momentum(i, &x);
        for a in 0..3 {
            worst_h = worst_h.max((h[a] - h0[a]).abs() / scale);
        }
        // −sin(pitch) of the 3-2-1 angles is R[2][0].
        most_pitch = most_pitch.max(rotation(quaternion(&x))[2][0].abs());
        signs[usize::from(x[W + 1] > 0.0)] = true;
        assert!((norm_k - 1.0).abs() <= 1e-9, "norm {norm_k} at sample {k}");
    }
    let drift = energy
        .iter()
        .fold(0.0f64, |d, e| d.max((e - energy[0]).abs() / energy[0]));
    eprintln!(
        "tumble: energy drift {drift:.1e}, momentum drift {worst_h:.1e}, most |sin pitch| {most_pitch:.6}"
    );
    assert!(drift <= 1e-8, "energy drift {drift:e}");
    assert!(worst_h <= 1e-8, "angular momentum drift {worst_h:e}");
    assert!(
        most_pitch >= 0.9999,
        "the tumble passes pitch ±90°: {most_pitch}"
    );
    assert!(
        signs == [true, true],
        "the brick turns over: wy changes sign"
    );
    let x = traj.series("brick_x").unwrap();
    let last = x.len() - 1;
    assert!(
        (x[last] - 0.3 * traj.t[last]).abs() <= 1e-9,
        "the mass centre coasts"
    );
}

/// `wx` after `t_probe` seconds of a spin `wy` about the middle axis, disturbed by `wx0`:
/// linearised, `wx'' = λ² wx` with `λ² = wy² (Iy − Ix)(Iz − Iy) / (Ix Iz)`.
fn disturbance_after(model: &mut dyn Model, t_probe: f64) -> f64 {
    let traj = simulate(model, &tight_run(t_probe, 1e-11)).unwrap();
    *traj.series("brick_wx").unwrap().last().unwrap()
}

#[test]
fn the_intermediate_axis_disturbance_grows_at_the_linearised_rate_and_the_greatest_does_not() {
    let mut model = open("tumbling_brick", EngineChoice::Generated);
    let [ix, iy, iz] = params(model.as_ref(), ["Ix", "Iy", "Iz"]);
    let (wx0, wy, t) = (0.05, 6.0, 0.5);
    let lambda = wy * ((iy - ix) * (iz - iy) / (ix * iz)).sqrt();
    let grown = disturbance_after(model.as_mut(), t);
    let predicted = wx0 * (lambda * t).cosh();
    eprintln!("intermediate axis: wx({t}) = {grown:.6}, linearised {predicted:.6}");
    assert!(
        (grown / predicted - 1.0).abs() <= 1e-2,
        "wx = {grown}, linearised {predicted}"
    );
    // About the greatest axis the same disturbance only oscillates.
    let ir = model.ir().clone();
    model.values_mut().set_str(&ir, "Iy=0.014").unwrap();
    let mut most = 0.0f64;
    let traj = simulate(model.as_mut(), &tight_run(3.0, 1e-11)).unwrap();
    for w in traj.series("brick_wx").unwrap() {
        most = most.max(w.abs());
    }
    eprintln!("greatest axis: most |wx| {most:.6}");
    assert!(most <= 2.0 * wx0, "a stable spin: |wx| ≤ {most}");
}
