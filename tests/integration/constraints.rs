//! Speed (nonholonomic) constraints against closed forms and sympy: the Cartesian
//! pendulum of `models/nonminimal_pendulum.mdl` (the accelerations of a particle held on
//! a circle by a rod, the rod and the energy kept along a run, the initial state put on
//! the constraint, sympy's `KanesMethod` with a dependent speed) and the Chaplygin sleigh
//! of `models/chaplygin_sleigh.mdl` (a knife edge written with `vel`), and the rolling
//! disc of `models/rolling_disc.mdl` (straight rolling's stability about a steady motion,
//! energy); configuration constraints on the four-bar linkage of `models/four_bar.mdl`
//! (assembly, closure and energy along a run, an impossible loop refused).

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sim::model::{EngineChoice, constraint_residual, load_source};
use sim::simulate::{SimOptions, simulate};

use crate::support::{model_path, open, params, sympy_python};

/// The acceleration of a particle kept at distance `|r|` from the origin by a massless
/// rod under gravity `g` along +x: `a = g − (|v|² + g·r) r / |r|²`.
fn on_a_circle(g: f64, r: [f64; 2], v: [f64; 2]) -> [f64; 2] {
    let r2 = r[0] * r[0] + r[1] * r[1];
    let pull = (v[0] * v[0] + v[1] * v[1] + g * r[0]) / r2;
    [g - pull * r[0], -pull * r[1]]
}

/// A random state of the Cartesian pendulum on its constraint: a radius, an angle within
/// 80 degrees of the vertical, a velocity across the rod.
fn circle_state(rng: &mut ChaCha8Rng) -> [f64; 4] {
    let (radius, angle) = (rng.random_range(0.2..2.0), rng.random_range(-1.4..1.4));
    let r = [radius * f64::cos(angle), radius * f64::sin(angle)];
    let s = rng.random_range(-5.0..5.0);
    [r[0], r[1], -s * r[1], s * r[0]]
}

/// Asserts that the speed derivatives `got` are `want` to 1e-12 of `scale`.
fn assert_speed_dots(what: &str, got: &[f64], want: &[f64], scale: f64, x: &[f64]) {
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g - w).abs() <= 1e-12 * scale,
            "{what}: udot {got:?} vs {want:?} at x = {x:?}"
        );
    }
}

/// A run from the initial state to `t_end` at tight tolerances.
fn tight(t_end: f64) -> SimOptions {
    crate::support::tight_run(t_end, 1e-10)
}

#[test]
fn the_cartesian_pendulum_accelerates_as_a_particle_held_on_a_circle_in_both_engines() {
    for engine in [EngineChoice::Interpreted, EngineChoice::Generated] {
        let mut model = open("nonminimal_pendulum", engine);
        let [g] = params(model.as_ref(), ["g"]);
        let mut rng = ChaCha8Rng::seed_from_u64(2410);
        let mut dx = [0.0; 4];
        for _ in 0..50 {
            let x = circle_state(&mut rng);
            model.rhs(0.0, &x, &mut dx).unwrap();
            let (r, v) = ([x[0], x[1]], [x[2], x[3]]);
            let want = on_a_circle(g, r, v);
            let scale = g + (v[0] * v[0] + v[1] * v[1]) / f64::hypot(r[0], r[1]);
            assert_speed_dots(&format!("{engine:?}"), &dx[2..], &want, scale, &x);
            assert!(constraint_residual(model.as_mut(), 0.0, &x).unwrap() <= 1e-15 * scale);
        }
    }
}

#[test]
#[cfg_attr(
    kanesim_missing_sympy,
    ignore = "needs Python with sympy (set KANESIM_SYMPY_PYTHON or run .ci/run)"
)]
fn the_cartesian_pendulum_agrees_with_sympys_kanes_method_with_a_dependent_speed() {
    let python = sympy_python();
    let mut rng = ChaCha8Rng::seed_from_u64(2412);
    let states: Vec<[f64; 4]> = (0..20).map(|_| circle_state(&mut rng)).collect();
    let model = open("nonminimal_pendulum", EngineChoice::Interpreted);
    let [m, g] = params(model.as_ref(), ["m", "g"]);
    let request = serde_json::json!({ "m": m, "g": g, "states": states });
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("integration/sympy/nonminimal_pendulum.py");
    let mut child = std::process::Command::new(&python)
        .arg(&script)
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("python runs");
    use std::io::Write;
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(request.to_string().as_bytes())
        .expect("the request is written");
    let out = child.wait_with_output().expect("python finishes");
    assert!(
        out.status.success(),
        "sympy failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let want: Vec<[f64; 2]> = serde_json::from_slice(&out.stdout).expect("JSON from sympy");
    for engine in [EngineChoice::Interpreted, EngineChoice::Generated] {
        let mut model = open("nonminimal_pendulum", engine);
        let mut dx = [0.0; 4];
        for (x, w) in states.iter().zip(&want) {
            model.rhs(0.0, x, &mut dx).unwrap();
            let scale = dx[2..].iter().chain(w).fold(1.0f64, |a, v| a.max(v.abs()));
            assert_speed_dots(&format!("{engine:?} against sympy"), &dx[2..], w, scale, x);
        }
    }
}

#[test]
fn a_run_stays_on_the_rod_and_keeps_its_energy() {
    let mut model = open("nonminimal_pendulum", EngineChoice::Generated);
    let traj = simulate(model.as_mut(), &tight(10.0)).unwrap();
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

/// The Chaplygin sleigh's accelerations: `v' = a ω²`, `ω' = −m a v ω / (I + m a²)` for
/// the blade's forward speed `v` and the turn rate `ω`, the blade moving along heading ψ.
fn sleigh(m: f64, a: f64, inertia: f64, psi: f64, v: f64, w: f64) -> [f64; 3] {
    let v_dot = a * w * w;
    let w_dot = -m * a * v * w / (inertia + m * a * a);
    [
        v_dot * psi.cos() - v * w * psi.sin(),
        v_dot * psi.sin() + v * w * psi.cos(),
        w_dot,
    ]
}

#[test]
fn the_chaplygin_sleigh_follows_its_closed_form_with_the_knife_edge_written_as_a_velocity() {
    for engine in [EngineChoice::Interpreted, EngineChoice::Generated] {
        let mut model = open("chaplygin_sleigh", engine);
        let [m, a, inertia] = params(model.as_ref(), ["m", "a", "I"]);
        let mut rng = ChaCha8Rng::seed_from_u64(2411);
        let mut dx = [0.0; 6];
        for _ in 0..50 {
            let psi: f64 = rng.random_range(-1.4..1.4);
            let (v, w) = (rng.random_range(-3.0..3.0), rng.random_range(-3.0..3.0));
            let (x, y) = (rng.random_range(-5.0..5.0), rng.random_range(-5.0..5.0));
            let state = [x, y, psi, v * psi.cos(), v * psi.sin(), w];
            model.rhs(0.0, &state, &mut dx).unwrap();
            let want = sleigh(m, a, inertia, psi, v, w);
            let scale = 1.0 + a * w * w + v.abs() * w.abs();
            assert_speed_dots(&format!("{engine:?}"), &dx[3..], &want, scale, &state);
        }
    }
}

#[test]
fn the_sleigh_keeps_its_energy_and_straightens_out() {
    let mut model = open("chaplygin_sleigh", EngineChoice::Generated);
    let traj = simulate(model.as_mut(), &tight(20.0)).unwrap();
    let energy = traj.series("energy").unwrap();
    let w = traj.series("w").unwrap();
    let e0 = energy[0];
    let drift = energy
        .iter()
        .fold(0.0f64, |d, e| d.max((e - e0).abs() / e0));
    assert!(drift <= 1e-8, "relative energy drift {drift:e}");
    for (k, row) in traj.rows.iter().enumerate() {
        let residual = constraint_residual(model.as_mut(), traj.t[k], &row[..6]).unwrap();
        assert!(
            residual <= 1e-9,
            "sideways slip {residual:e} at t = {}",
            traj.t[k]
        );
    }
    // The turn rate decays (w' = -m a v w / (I + m a^2) with v > 0) and its energy goes
    // into the forward speed.
    let last = w.len() - 1;
    assert!(
        w[last].abs() < 1e-3 * w[0].abs(),
        "turn rate {} at the end",
        w[last]
    );
}

/// The lean equation of a disc rolling upright at spin `omega` (thin uniform disc,
/// `I1 = m r²/4`, `I3 = m r²/2`): `(I1 + m r²) θ'' + [I3 (I3 + m r²) Ω² / I1 − m g r] θ = 0`.
/// The eigenvalues' square, `λ² = −k / (I1 + m r²)`.
fn rolling_lean_eigenvalue_squared(m: f64, r: f64, g: f64, omega: f64) -> f64 {
    let (i1, i3) = (m * r * r / 4.0, m * r * r / 2.0);
    let k = i3 * (i3 + m * r * r) * omega * omega / i1 - m * g * r;
    -k / (i1 + m * r * r)
}

#[test]
fn straight_rolling_is_stable_above_the_closed_form_spin_and_leans_over_below_it() {
    for engine in [EngineChoice::Interpreted, EngineChoice::Generated] {
        let mut model = open("rolling_disc", engine);
        let [m, r, g] = params(model.as_ref(), ["m", "r", "g"]);
        let ir = model.ir().clone();
        // g / (3 r) = 10.9 rad²/s² is the threshold: spins well above it, near it and below.
        for omega in [12.0, 6.0, 3.4, 2.0] {
            model
                .values_mut()
                .set_str(&ir, &format!("u_phi={omega}"))
                .unwrap();
            sim::model::project_initial(model.as_mut()).unwrap();
            let lin = sim::linear::linearize(model.as_ref(), 0.0).unwrap();
            let eig = sim::linear::eigen(&lin.a).unwrap();
            let lambda2 = rolling_lean_eigenvalue_squared(m, r, g, omega);
            // Every other eigenvalue is zero: the contact point, heading, spin angle and
            // spin rate are neutral, and each constraint's residual is kept.
            let largest = eig
                .values
                .iter()
                .max_by(|a, b| a.norm().total_cmp(&b.norm()))
                .unwrap();
            let got = largest * largest;
            assert!(
                (got.re - lambda2).abs() <= 1e-8 * lambda2.abs() && got.im.abs() <= 1e-8,
                "{engine:?}, Ω = {omega}: λ² = {got} vs {lambda2}"
            );
            let others = eig.values.iter().filter(|v| v.norm() > 1e-6).count();
            assert_eq!(others, 2, "{engine:?}, Ω = {omega}: {:?}", eig.values);
        }
    }
}

#[test]
fn a_wobbling_disc_keeps_its_energy_and_stays_on_its_contact_constraints() {
    let mut model = open("rolling_disc", EngineChoice::Generated);
    let ir = model.ir().clone();
    for set in ["theta=0.2", "u_theta=0.5", "u_psi=1.5"] {
        model.values_mut().set_str(&ir, set).unwrap();
    }
    sim::model::project_initial(model.as_mut()).unwrap();
    let traj = simulate(model.as_mut(), &tight(10.0)).unwrap();
    let energy = traj.series("energy").unwrap();
    let theta = traj.series("theta").unwrap();
    let e0 = energy[0];
    let drift = energy
        .iter()
        .fold(0.0f64, |d, e| d.max((e - e0).abs() / e0));
    assert!(drift <= 1e-8, "relative energy drift {drift:e}");
    for (k, row) in traj.rows.iter().enumerate() {
        let residual = constraint_residual(model.as_mut(), traj.t[k], &row[..10]).unwrap();
        assert!(residual <= 1e-9, "slip {residual:e} at t = {}", traj.t[k]);
    }
    // Spinning fast (12 rad/s, above the threshold) it wobbles and does not fall.
    let most = theta.iter().fold(0.0f64, |a, t| a.max(t.abs()));
    assert!(most < 0.6, "the lean reached {most}");
    // The ground pushes throughout: the run is one a rolling contact can make.
    let [m, g] = params(model.as_ref(), ["m", "g"]);
    let normal = traj.series("normal_force").unwrap();
    let least = normal.iter().fold(f64::INFINITY, |a, &n| a.min(n));
    eprintln!(
        "wobbling disc: least normal force {:.4} m g",
        least / (m * g)
    );
    assert!(least > 0.0, "the contact would pull: {least}");
}

#[test]
fn the_four_bar_assembles_from_its_guesses_and_stays_closed_with_its_energy() {
    for engine in [EngineChoice::Interpreted, EngineChoice::Generated] {
        let mut model = open("four_bar", engine);
        let [a, b, c, d] = params(model.as_ref(), ["a", "b", "c", "d"]);
        // The assembly solved from the guesses: the coupler's tip on the rocker's, the
        // lengths those of the links (an independent check of the two constraints).
        let x = model.values().initial.clone();
        let tip = [a * x[0].cos(), -a * x[0].sin()];
        let coupler = x[0] + x[1];
        let end = [tip[0] + b * coupler.cos(), tip[1] - b * coupler.sin()];
        let rocker = [d + c * x[2].cos(), -c * x[2].sin()];
        assert!(
            (end[0] - rocker[0]).abs() < 1e-12 && (end[1] - rocker[1]).abs() < 1e-12,
            "{engine:?}: coupler end {end:?} vs rocker end {rocker:?}"
        );
        assert!(
            rocker[1] > 0.0,
            "{engine:?}: the upper assembly, as guessed"
        );
        let traj = simulate(model.as_mut(), &tight(10.0)).unwrap();
        let [cx, cz, energy] =
            ["closure_x", "closure_z", "energy"].map(|n| traj.series(n).unwrap());
        let worst = cx.iter().chain(&cz).fold(0.0f64, |m, v| m.max(v.abs()));
        assert!(worst <= 1e-10, "{engine:?}: closure residual {worst:e}");
        let e0 = energy[0];
        let drift = energy
            .iter()
            .fold(0.0f64, |m, e| m.max((e - e0).abs() / e0.abs()));
        assert!(drift <= 1e-8, "{engine:?}: relative energy drift {drift:e}");
        // The crank of a Grashof crank-rocker turns all the way round.
        let q1 = traj.series("q1").unwrap();
        let turned = q1.iter().fold(0.0f64, |m, q| m.max((q - q1[0]).abs()));
        assert!(
            turned > std::f64::consts::TAU,
            "{engine:?}: the crank turned {turned}"
        );
    }
}

#[test]
fn a_linkage_that_cannot_be_assembled_is_refused_naming_its_coordinates() {
    let text = std::fs::read_to_string(model_path("four_bar")).unwrap();
    // A ground link longer than the other three together: no assembly exists.
    let apart = text.replace("param d  = 0.7 m", "param d  = 1.5 m");
    let err = load_source(&apart, "apart.mdl", EngineChoice::Interpreted)
        .err()
        .expect("an open loop is refused");
    assert!(
        err.to_string()
            .contains("configuration constraints cannot be solved for q2, q3"),
        "{err}"
    );
}
