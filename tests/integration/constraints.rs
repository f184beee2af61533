//! Speed (nonholonomic) constraints against closed forms, on the Cartesian pendulum of
//! `models/nonminimal_pendulum.mdl`: the accelerations of a particle held on a circle by
//! a rod, the rod's constraint and the energy kept along a run, and the initial state put
//! on the constraint.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sim::integrate::Options;
use sim::model::{EngineChoice, constraint_residual, load_source};
use sim::simulate::{SimOptions, simulate};

use crate::support::{model_path, open, params};

/// The acceleration of a particle kept at distance `|r|` from the origin by a massless
/// rod under gravity `g` along +x: `a = g − (|v|² + g·r) r / |r|²`.
fn on_a_circle(g: f64, r: [f64; 2], v: [f64; 2]) -> [f64; 2] {
    let r2 = r[0] * r[0] + r[1] * r[1];
    let pull = (v[0] * v[0] + v[1] * v[1] + g * r[0]) / r2;
    [g - pull * r[0], -pull * r[1]]
}

#[test]
fn the_cartesian_pendulum_accelerates_as_a_particle_held_on_a_circle_in_both_engines() {
    for engine in [EngineChoice::Interpreted, EngineChoice::Generated] {
        let mut model = open("nonminimal_pendulum", engine);
        let [g] = params(model.as_ref(), ["g"]);
        let mut rng = ChaCha8Rng::seed_from_u64(2410);
        let mut dx = [0.0; 4];
        for _ in 0..50 {
            let (radius, angle) = (rng.random_range(0.2..2.0), rng.random_range(-1.4..1.4));
            let r = [radius * f64::cos(angle), radius * f64::sin(angle)];
            let s = rng.random_range(-5.0..5.0);
            let v = [-s * r[1], s * r[0]];
            let x = [r[0], r[1], v[0], v[1]];
            model.rhs(0.0, &x, &mut dx).unwrap();
            let want = on_a_circle(g, r, v);
            let scale = g + s * s * radius;
            for k in 0..2 {
                assert!(
                    (dx[2 + k] - want[k]).abs() <= 1e-12 * scale,
                    "{engine:?}: udot {:?} vs {want:?} at x = {x:?}",
                    &dx[2..]
                );
            }
            assert!(constraint_residual(model.as_mut(), 0.0, &x).unwrap() <= 1e-15 * scale);
        }
    }
}

#[test]
fn a_run_stays_on_the_rod_and_keeps_its_energy() {
    let mut model = open("nonminimal_pendulum", EngineChoice::Generated);
    let opts = SimOptions {
        t0: 0.0,
        t_end: 10.0,
        dt_out: 0.05,
        integrator: Options {
            rtol: 1e-10,
            atol: 1e-12,
            ..Options::default()
        },
        progress: false,
        signals: Vec::new(),
        input_series: Vec::new(),
    };
    let traj = simulate(model.as_mut(), &opts).unwrap();
    let [l] = params(model.as_ref(), ["L"]);
    let energy = traj.series("energy").unwrap();
    let length = traj.series("rod_length").unwrap();
    let theta = traj.series("theta").unwrap();
    let e0 = energy[0];
    let mut drift: f64 = 0.0;
    for (k, row) in traj.rows.iter().enumerate() {
        let residual = constraint_residual(model.as_mut(), traj.t[k], &row[..4]).unwrap();
        assert!(
            residual <= 1e-9,
            "constraint residual {residual:e} at t = {}",
            traj.t[k]
        );
        assert!(
            (length[k] - l).abs() <= 1e-9 * l,
            "rod length {}",
            length[k]
        );
        drift = drift.max((energy[k] - e0).abs() / e0.abs());
    }
    assert!(drift <= 1e-8, "relative energy drift {drift:e}");
    // It does swing: through the bottom and back to both sides.
    let (low, high) = theta
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &t| (a.min(t), b.max(t)));
    assert!(low < -0.5 && high > 0.5, "swing from {low} to {high}");
}

#[test]
fn the_initial_state_is_put_on_the_constraint_and_the_dependent_speed_cannot_be_set() {
    let mut model = open("nonminimal_pendulum", EngineChoice::Interpreted);
    let x = model.values().initial.clone();
    // u1 = −q2 u2 / q1 from the file's q1, q2 and u2.
    assert!((x[2] + x[1] * x[3] / x[0]).abs() <= 1e-15);
    let ir = model.ir().clone();
    let err = model.values_mut().set_str(&ir, "u1=0.3").unwrap_err();
    assert!(err.to_string().contains("dependent speed"), "{err}");
    // A model whose dependent speed's coefficient vanishes at the initial state is refused.
    let text = std::fs::read_to_string(model_path("nonminimal_pendulum")).unwrap();
    let sideways = text.replace("init q1 = L*cos(pi/6)", "init q1 = 0");
    let err = load_source(&sideways, "sideways.mdl", EngineChoice::Interpreted)
        .err()
        .expect("a singular constraint is refused");
    assert!(
        err.to_string()
            .contains("cannot be solved for the dependent speeds u1"),
        "{err}"
    );
}
