//! Chosen generalized speeds (`speed NAME = EXPR`): the double pendulum in absolute
//! angular rates against its closed-form mass matrix and against the same pendulum in
//! relative rates; a free body whose speeds are its velocity in body components against
//! Newton–Euler in the body frame; the spherical pendulum with its angular velocity in
//! `N` components against the same pendulum in body components; and the definitions
//! that cannot be solved.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sim::model::{EngineChoice, Model, load_source};
use sim::simulate::simulate;

use crate::support::{model_path, open, params};

const ENGINES: [EngineChoice; 2] = [EngineChoice::Interpreted, EngineChoice::Generated];

/// The state derivative at `x`.
fn rhs(model: &mut dyn Model, x: &[f64]) -> Vec<f64> {
    let mut dx = vec![0.0; x.len()];
    model.rhs(0.0, x, &mut dx).unwrap();
    dx
}

/// A different parameter set, so that no entry is right by a coincidence of ones.
fn set_lengths_and_masses(model: &mut dyn Model) {
    let ir = model.ir().clone();
    for set in ["m1=1.3", "m2=0.7", "l1=0.9", "l2=1.4"] {
        model.values_mut().set_str(&ir, set).unwrap();
    }
}

#[test]
fn absolute_rates_give_the_double_pendulums_closed_form_mass_matrix() {
    let mut rng = ChaCha8Rng::seed_from_u64(24);
    for engine in ENGINES {
        let mut model = open("double_pendulum_absolute", engine);
        set_lengths_and_masses(model.as_mut());
        let [m1, m2, l1, l2] = params(model.as_ref(), ["m1", "m2", "l1", "l2"]);
        for _ in 0..20 {
            let x: Vec<f64> = (0..4).map(|_| rng.random_range(-2.0..2.0)).collect();
            let (mut qdot, mut mass, mut forcing) = ([0.0; 2], [0.0; 4], [0.0; 2]);
            model
                .terms(0.0, &x, &mut qdot, &mut mass, &mut forcing)
                .unwrap();
            let coupling = m2 * l1 * l2 * x[1].cos();
            let want = [(m1 + m2) * l1 * l1, coupling, coupling, m2 * l2 * l2];
            for (got, want) in mass.iter().zip(want) {
                assert!((got - want).abs() <= 1e-12, "{engine:?} {mass:?} {want}");
            }
            // theta1' = w1, theta2' = w2 − w1
            assert!((qdot[0] - x[2]).abs() <= 1e-15 && (qdot[1] - (x[3] - x[2])).abs() <= 1e-15);
        }
    }
}

#[test]
fn absolute_rates_move_the_pendulum_as_relative_rates_do() {
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    for engine in ENGINES {
        let mut relative = open("double_pendulum", engine);
        let mut absolute = open("double_pendulum_absolute", engine);
        set_lengths_and_masses(relative.as_mut());
        set_lengths_and_masses(absolute.as_mut());
        for _ in 0..20 {
            let x: Vec<f64> = (0..4).map(|_| rng.random_range(-3.0..3.0)).collect();
            let r = rhs(relative.as_mut(), &x);
            let a = rhs(absolute.as_mut(), &[x[0], x[1], x[2], x[2] + x[3]]);
            let want = [r[0], r[1], r[2], r[2] + r[3]];
            for (got, want) in a.iter().zip(want) {
                assert!(
                    (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                    "{engine:?} at {x:?}: {a:?} against {want:?}"
                );
            }
        }
    }
}

#[test]
fn the_pendulum_in_absolute_rates_keeps_its_energy() {
    let mut model = open("double_pendulum_absolute", EngineChoice::Generated);
    let traj = simulate(model.as_mut(), &crate::support::tight_run(10.0, 1e-11)).unwrap();
    let energy = traj.series("energy").unwrap();
    let e0 = energy[0];
    let drift = energy.iter().fold(0.0f64, |d, e| d.max((e - e0).abs()));
    assert!(drift <= 1e-8 * e0.abs().max(1.0), "energy drift {drift:e}");
}

/// `O ← body` of 3-2-1 angles: `Rz(yaw) Ry(pitch) Rx(roll)`, row-major.
fn rotation_321(yaw: f64, pitch: f64, roll: f64) -> [[f64; 3]; 3] {
    let (sy, cy) = yaw.sin_cos();
    let (sp, cp) = pitch.sin_cos();
    let (sr, cr) = roll.sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

fn mul(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| (0..3).map(|k| r[i][k] * v[k]).sum())
}

fn tr_mul(r: &[[f64; 3]; 3], v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|i| (0..3).map(|k| r[k][i] * v[k]).sum())
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

const BRICK: &str = "model brick
param m = 2.5 kg
param g = 9.81
gravity g along -z
body brick {
  parent N
  joint free coords (x, y, z, yaw, pitch, roll) speeds (vx, vy, vz, wx, wy, wz)
  mass m
  inertia (0.3, 0.5, 0.7)
}
speed vx = vel(brick).x in brick
speed vy = vel(brick).y in brick
speed vz = vel(brick).z in brick
";

#[test]
fn body_frame_velocities_follow_newton_euler_in_the_body_frame() {
    let mut model = load_source(BRICK, "brick.mdl", EngineChoice::Interpreted).unwrap();
    let [g] = params(model.as_ref(), ["g"]);
    let inertia = [0.3, 0.5, 0.7];
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    for _ in 0..20 {
        let x: Vec<f64> = (0..12).map(|_| rng.random_range(-1.2..1.2)).collect();
        let dx = rhs(model.as_mut(), &x);
        let r = rotation_321(x[3], x[4], x[5]);
        let v = [x[6], x[7], x[8]];
        let w = [x[9], x[10], x[11]];
        // The position moves with R v; m (v' + w × v) = Rᵀ m g; I w' + w × I w = 0.
        let position_rate = mul(&r, v);
        let gravity = tr_mul(&r, [0.0, 0.0, -g]);
        let turning = cross(w, v);
        let spin = cross(w, std::array::from_fn(|k| inertia[k] * w[k]));
        for k in 0..3 {
            let v_dot = gravity[k] - turning[k];
            let w_dot = -spin[k] / inertia[k];
            assert!((dx[k] - position_rate[k]).abs() <= 1e-12, "{dx:?}");
            assert!((dx[6 + k] - v_dot).abs() <= 1e-12 * g, "{dx:?} {v_dot}");
            assert!((dx[9 + k] - w_dot).abs() <= 1e-12, "{dx:?} {w_dot}");
        }
    }
}

#[test]
fn angular_velocity_in_n_moves_the_spherical_pendulum_as_body_components_do() {
    let source = std::fs::read_to_string(model_path("spherical_pendulum")).unwrap();
    let in_n = format!(
        "{source}\nspeed wx = angvel(pendulum).x\nspeed wy = angvel(pendulum).y\nspeed wz = angvel(pendulum).z\n"
    );
    let mut body = open("spherical_pendulum", EngineChoice::Generated);
    let mut n_frame = load_source(&in_n, "in_n.mdl", EngineChoice::Interpreted).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    for _ in 0..20 {
        let x: Vec<f64> = (0..6).map(|_| rng.random_range(-1.2..1.2)).collect();
        let r = rotation_321(x[0], x[1], x[2]);
        let w_body = [x[3], x[4], x[5]];
        let w_n = mul(&r, w_body);
        let a = rhs(body.as_mut(), &x);
        let b = rhs(
            n_frame.as_mut(),
            &[x[0], x[1], x[2], w_n[0], w_n[1], w_n[2]],
        );
        // The angles' rates agree, and w_body' = Rᵀ w_N' (the other term, ω × ω, is zero).
        let w_dot = tr_mul(&r, [b[3], b[4], b[5]]);
        for k in 0..3 {
            assert!((a[k] - b[k]).abs() <= 1e-12, "{a:?} {b:?}");
            assert!((a[3 + k] - w_dot[k]).abs() <= 1e-11, "{a:?} {w_dot:?}");
        }
    }
}

const LINK: &str = "model link
gravity 9.81 along -z
body a {
  parent N
  joint revolute y coord theta speed w
  mass 1
  cm (0, 0, -1)
}
body b {
  parent a
  at (0, 0, -1)
  joint revolute y coord phi speed v
  mass 1
  cm (0, 0, -1)
}
";

#[test]
fn definitions_that_do_not_determine_the_motion_are_refused() {
    let twice = format!("{LINK}speed w = angvel(b).y\nspeed v = 2*angvel(b).y\n");
    let err = load_source(&twice, "twice.mdl", EngineChoice::Interpreted)
        .err()
        .expect("two definitions of one rate")
        .to_string();
    assert!(
        err.contains("cannot be solved for the joints' speeds"),
        "{err}"
    );
    assert!(err.contains("w, v"), "{err}");
    let at_start = format!("{LINK}speed w = theta*angvel(a).y\n");
    let err = load_source(&at_start, "start.mdl", EngineChoice::Interpreted)
        .err()
        .expect("theta = 0 at the start")
        .to_string();
    assert!(err.contains("at the initial state"), "{err}");
    let elsewhere = format!("{at_start}init theta = 0.4\n");
    assert!(load_source(&elsewhere, "elsewhere.mdl", EngineChoice::Interpreted).is_ok());
}
