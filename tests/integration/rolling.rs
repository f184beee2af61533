//! The `rolling` construct: the rolling disc written with it against the same disc with
//! its contact constraints written out by hand, its steady turning against the closed
//! form, and a wheel the body chain does not hold on the ground refused.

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

#[test]
fn a_disc_leaning_at_the_closed_form_spin_turns_steadily_and_not_off_it() {
    for engine in [EngineChoice::Interpreted, EngineChoice::Generated] {
        let mut model = open("rolling_disc", engine);
        let [m, r, g] = params(model.as_ref(), ["m", "r", "g"]);
        for (theta, omega) in [(0.3f64, 2.0), (-0.5, 4.0), (0.1, -6.0), (0.8, 9.0)] {
            let accelerations = |spin: f64, model: &mut dyn sim::model::Model| {
                // Heading 0: the contact moves along x at r ω2.
                let x = [
                    0.0,
                    0.0,
                    0.0,
                    theta,
                    0.0,
                    r * (spin + omega * theta.sin()),
                    0.0,
                    omega,
                    0.0,
                    spin,
                ];
                let mut dx = [0.0; 10];
                model.rhs(0.0, &x, &mut dx).unwrap();
                [dx[7], dx[8], dx[9]]
            };
            let spin = steady_spin(m, r, g, theta, omega);
            let steady = accelerations(spin, model.as_mut());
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
