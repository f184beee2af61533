//! The `rolling` construct: the rolling disc written with it against the same disc with
//! its contact constraints written out by hand, its steady turning and that turning's
//! stability against their closed forms, and a wheel the body chain does not hold on the ground refused.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sim::model::{EngineChoice, load_source};

use crate::support::{model_path, open, params};

/// `models/rolling_disc.mdl` with its `rolling` line replaced by the two speed
/// constraints written out (`v_contact = (x', y') − r φ' (cos ψ, sin ψ) = 0`), and
/// without the outputs that name the contact point.
fn written_out() -> String {
    let text = std::fs::read_to_string(model_path("rolling_disc")).unwrap();
    let rolling = "rolling disc radius r axle y dependent u_x, u_y";
    assert!(
        text.contains(rolling),
        "rolling_disc.mdl has its `rolling` line"
    );
    text.replace(
        rolling,
        "constraint speed u_x - r*u_phi*cos(psi) = 0 dependent u_x\n\
         constraint speed u_y - r*u_phi*sin(psi) = 0 dependent u_y",
    )
    .lines()
    .filter(|l| !l.contains("disc.contact"))
    .collect::<Vec<_>>()
    .join("\n")
}

#[test]
fn the_rolling_disc_written_with_rolling_has_the_equations_written_out_by_hand() {
    let mut by_hand =
        load_source(&written_out(), "written_out.mdl", EngineChoice::Interpreted).unwrap();
    let mut rng = ChaCha8Rng::seed_from_u64(2412);
    for engine in [EngineChoice::Interpreted, EngineChoice::Generated] {
        let mut rolling = open("rolling_disc", engine);
        let [r] = params(rolling.as_ref(), ["r"]);
        for _ in 0..20 {
            // A state on the constraints: any coordinates (lean within 70 degrees), the
            // independent speeds at random, the contact's velocity from the spin.
            let q: Vec<f64> = (0..5).map(|_| rng.random_range(-1.2..1.2)).collect();
            let [u_psi, u_theta, u_phi] = [0; 3].map(|_| rng.random_range(-8.0..8.0));
            let (s, c) = q[2].sin_cos();
            let x = [
                q[0],
                q[1],
                q[2],
                q[3],
                q[4],
                r * u_phi * c,
                r * u_phi * s,
                u_psi,
                u_theta,
                u_phi,
            ];
            let (mut got, mut want) = ([0.0; 10], [0.0; 10]);
            rolling.rhs(0.0, &x, &mut got).unwrap();
            by_hand.rhs(0.0, &x, &mut want).unwrap();
            let scale = 1.0 + want.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for (g, w) in got.iter().zip(&want) {
                assert!(
                    (g - w).abs() <= 1e-12 * scale,
                    "{engine:?}: {got:?} vs {want:?} at {x:?}"
                );
            }
            let slip = rolling.outputs_at(0.0, &x).unwrap();
            let names = rolling.output_names();
            for name in ["slip_x", "slip_y"] {
                let k = names.iter().position(|n| n == name).unwrap();
                assert!(slip[k].abs() <= 1e-13 * scale, "{name} = {}", slip[k]);
            }
        }
    }
}

/// The spin rate `φ'` at which a thin disc leaning by `θ` turns steadily at heading rate
/// `Ω`: Euler's law about the centre, with the contact force from Newton's, gives
/// `I1 Ω² sin θ cos θ − (I3 + m r²) Ω ω2 cos θ − m g r sin θ = 0` for the axle
/// component of the angular velocity `ω2 = Ω sin θ + φ'`.
fn steady_spin(m: f64, r: f64, g: f64, theta: f64, omega: f64) -> f64 {
    let (i1, i3) = (m * r * r / 4.0, m * r * r / 2.0);
    let (s, c) = theta.sin_cos();
    let w2 = (i1 * omega * omega * s * c - m * g * r * s) / ((i3 + m * r * r) * omega * c);
    w2 - omega * s
}

/// The rolling disc's state leaning by `theta`, at heading 0 and heading rate `omega`,
/// spinning at `spin`: the contact moves along x at `r ω2`, `ω2 = spin + Ω sin θ`.
fn turning_state(r: f64, theta: f64, omega: f64, spin: f64) -> [f64; 10] {
    let forward = r * (spin + omega * theta.sin());
    [0.0, 0.0, 0.0, theta, 0.0, forward, 0.0, omega, 0.0, spin]
}

#[test]
fn a_disc_leaning_at_the_closed_form_spin_turns_steadily_and_not_off_it() {
    for engine in [EngineChoice::Interpreted, EngineChoice::Generated] {
        let mut model = open("rolling_disc", engine);
        let [m, r, g] = params(model.as_ref(), ["m", "r", "g"]);
        for (theta, omega) in [(0.3f64, 2.0), (-0.5, 4.0), (0.1, -6.0), (0.8, 9.0)] {
            let accelerations = |spin: f64, model: &mut dyn sim::model::Model| {
                let x = turning_state(r, theta, omega, spin);
                let mut dx = [0.0; 10];
                model.rhs(0.0, &x, &mut dx).unwrap();
                [dx[7], dx[8], dx[9]]
            };
            let spin = steady_spin(m, r, g, theta, omega);
            let steady = accelerations(spin, model.as_mut());
            // The centre keeps its height, so the ground carries the weight exactly.
            let x = turning_state(r, theta, omega, spin);
            let outputs = model.outputs_at(0.0, &x).unwrap();
            let k = model
                .output_names()
                .iter()
                .position(|n| n == "normal_force")
                .unwrap();
            assert!(
                (outputs[k] - m * g).abs() <= 1e-12 * m * g,
                "{engine:?}: {outputs:?}"
            );
            let scale = g / r + omega * omega;
            for a in steady {
                assert!(
                    a.abs() <= 1e-12 * scale,
                    "{engine:?}, θ = {theta}, Ω = {omega}: {steady:?}"
                );
            }
            // Off the closed form by 1 % of the spin the lean accelerates.
            let off = accelerations(spin * 1.01, model.as_mut());
            assert!(off[1].abs() > 1e-6 * scale, "{engine:?}: {off:?}");
        }
    }
}

#[test]
fn a_wheel_its_chain_lifts_off_the_ground_is_refused_naming_it() {
    let text = "model lifted\n\
        gravity 9.81 along -z\n\
        body carriage {\n  parent N\n  joint prismatic x coord x speed u_x\n}\n\
        body disc {\n  parent carriage\n  at (0, 0, 0.5)\n  joint revolute y coord phi speed u_phi\n  mass 1\n  inertia (0.02, 0.04, 0.02)\n}\n\
        rolling disc radius 0.3 axle y dependent u_x, u_phi\n";
    let err = load_source(text, "lifted.mdl", EngineChoice::Interpreted)
        .err()
        .expect("the wheel is 0.2 m above the ground");
    let message = err.to_string();
    assert!(
        message.contains("lifted.mdl")
            && message.contains("wheel `disc` does not stay on the ground"),
        "{message}"
    );
}

/// The square of the non-zero eigenvalues of a thin disc's steady turning, leaning by
/// `θ` at heading rate `Ω` with the axle component of its angular velocity `ω3`.
///
/// In the frame that leans and turns with the disc but does not spin (`a1` along the
/// rim's tangent at the contact, `a2` from the contact to the centre, `a3` the axle), the
/// disc's angular velocity is `(ω1, ω2, ω3)` with `θ' = −ω1` and `ω2 = Ω cos θ`. Newton's
/// law gives the contact force, and Euler's about the centre then the reduced equations
///
/// `(I1 + m r²) ω1' = −(I3 + m r²) ω2 ω3 + I1 ω2² tan θ − m g r sin θ`,
/// `I1 ω2' = ω1 (I3 ω3 − I1 ω2 tan θ)`, `(I3 + m r²) ω3' = m r² ω2 ω1`.
///
/// About a steady turning (`ω1 = 0`), `θ'' = −ω1'` and `ω1'' = (−a + b d + c e) ω1`, with
/// `a`, `b`, `c` the partials of `ω1'` in `θ`, `ω2`, `ω3` and `d`, `e` those of `ω2'`,
/// `ω3'` in `ω1`: the eigenvalues other than two zeros are `λ² = −a + b d + c e`.
fn steady_turning_eigenvalue_squared(m: f64, r: f64, g: f64, theta: f64, omega: f64) -> f64 {
    let (i1, i3) = (m * r * r / 4.0, m * r * r / 2.0);
    let (a1, a3) = (i1 + m * r * r, i3 + m * r * r);
    let w2 = omega * theta.cos();
    let w3 = steady_spin(m, r, g, theta, omega) + omega * theta.sin();
    let (tan, sec2) = (theta.tan(), 1.0 / theta.cos().powi(2));
    let a = (i1 * w2 * w2 * sec2 - m * g * r * theta.cos()) / a1;
    let b = (-a3 * w3 + 2.0 * i1 * w2 * tan) / a1;
    let c = -a3 * w2 / a1;
    let d = (i3 * w3 - i1 * w2 * tan) / i1;
    let e = m * r * r * w2 / a3;
    -a + b * d + c * e
}

#[test]
fn steady_turning_is_stable_or_not_as_the_closed_form_says() {
    let (mut signs, mut worst) = ([false; 2], 0.0f64);
    for engine in [EngineChoice::Interpreted, EngineChoice::Generated] {
        let mut model = open("rolling_disc", engine);
        let [m, r, g] = params(model.as_ref(), ["m", "r", "g"]);
        let ir = model.ir().clone();
        for (theta, omega) in [
            (0.3f64, 2.0),
            (-0.5, 4.0),
            (0.1, -6.0),
            (0.8, 9.0),
            (0.2, 2.0),
            (0.05, 1.0),
        ] {
            let spin = steady_spin(m, r, g, theta, omega);
            for set in [
                format!("theta={theta}"),
                format!("u_psi={omega}"),
                format!("u_phi={spin}"),
            ] {
                model.values_mut().set_str(&ir, &set).unwrap();
            }
            sim::model::project_initial(model.as_mut()).unwrap();
            let (lin, _) = sim::linear::minimal::linearize_minimal(model.as_mut(), 0.0).unwrap();
            let eig = sim::linear::eigen(&lin.a).unwrap();
            let moving: Vec<_> = eig.values.iter().filter(|z| z.norm() > 1e-6).collect();
            assert_eq!(moving.len(), 2, "{engine:?}: {:?}", eig.values);
            let want = steady_turning_eigenvalue_squared(m, r, g, theta, omega);
            for z in moving {
                let got = z * z;
                worst = worst.max((got.re - want).abs().max(got.im.abs()) / want.abs());
                assert!(
                    (got.re - want).abs() <= 1e-8 * want.abs() && got.im.abs() <= 1e-8 * want.abs(),
                    "{engine:?}, θ = {theta}, Ω = {omega}: λ² = {got} against {want}"
                );
            }
            eprintln!("steady turning θ = {theta}, Ω = {omega}: λ² = {want:.6}");
            signs[usize::from(want > 0.0)] = true;
        }
    }
    eprintln!("steady turning: largest relative difference of λ² {worst:.1e}");
    assert_eq!(
        signs,
        [true, true],
        "stable and unstable turns among the cases"
    );
}
