//! The spherical joint: `models/spherical_pendulum.mdl` against the closed form of its
//! conical motion, its energy along a tumbling run, and the same pendulum hung from three
//! revolute joints (z, y, x) whose speeds are the angles' rates.

use sim::model::{EngineChoice, load_source};
use sim::simulate::{SimOptions, simulate};

use crate::support::{model_path, open, params};

/// The body-axis angular velocity of 3-2-1 angles `(yaw, pitch, roll)` turning at
/// `rates`: `wx = roll' − yaw' sin pitch`, `wy = pitch' cos roll + yaw' cos pitch sin roll`,
/// `wz = yaw' cos pitch cos roll − pitch' sin roll`.
fn body_rates(angles: [f64; 3], rates: [f64; 3]) -> [f64; 3] {
    let (sp, cp) = angles[1].sin_cos();
    let (sr, cr) = angles[2].sin_cos();
    [
        rates[2] - rates[0] * sp,
        rates[1] * cr + rates[0] * cp * sr,
        rates[0] * cp * cr - rates[1] * sr,
    ]
}

#[test]
fn the_pendulum_turns_steadily_at_the_conical_closed_form_rate_and_not_off_it() {
    for engine in [EngineChoice::Interpreted, EngineChoice::Generated] {
        let mut model = open("spherical_pendulum", engine);
        let [m, l, it, ia, g] = params(model.as_ref(), ["m", "l", "It", "Ia", "g"]);
        for theta in [0.3f64, 0.8, -0.5, 1.2] {
            let omega2 = m * g * l / ((it + m * l * l - ia) * theta.cos());
            let accelerations = |omega: f64, model: &mut dyn sim::model::Model| {
                // Pitched by θ (the axis θ from the downward vertical), turning at Ω about
                // the vertical: body rates Ry(θ)ᵀ (0, 0, Ω).
                let w = body_rates([0.0, theta, 0.0], [omega, 0.0, 0.0]);
                let x = [0.0, theta, 0.0, w[0], w[1], w[2]];
                let mut dx = [0.0; 6];
                model.rhs(0.0, &x, &mut dx).unwrap();
                dx
            };
            let steady = accelerations(omega2.sqrt(), model.as_mut());
            let scale = omega2;
            for a in &steady[3..] {
                assert!(
                    a.abs() <= 1e-12 * scale,
                    "{engine:?}, θ = {theta}: {steady:?}"
                );
            }
            assert!(
                (steady[0] - omega2.sqrt()).abs() <= 1e-12 * scale,
                "yaw rate {steady:?}"
            );
            let off = accelerations(1.01 * omega2.sqrt(), model.as_mut());
            assert!(off[3..].iter().any(|a| a.abs() > 1e-4 * scale), "{off:?}");
        }
    }
}

fn tight(t_end: f64) -> SimOptions {
    crate::support::tight_run(t_end, 1e-11)
}

#[test]
fn a_tumbling_pendulum_keeps_its_energy() {
    let mut model = open("spherical_pendulum", EngineChoice::Generated);
    let ir = model.ir().clone();
    for set in ["pitch=1.0", "roll=-0.4", "wx=2.0", "wy=-1.5", "wz=6.0"] {
        model.values_mut().set_str(&ir, set).unwrap();
    }
    let traj = simulate(model.as_mut(), &tight(10.0)).unwrap();
    let energy = traj.series("energy").unwrap();
    let e0 = energy[0];
    let scale = e0.abs().max(1.0);
    let drift = energy
        .iter()
        .fold(0.0f64, |d, e| d.max((e - e0).abs() / scale));
    assert!(drift <= 1e-8, "energy drift {drift:e}");
    let pitch = traj.series("pitch").unwrap();
    let most = pitch.iter().fold(0.0f64, |a, p| a.max(p.abs()));
    assert!(
        most < 1.4,
        "the run stays away from the angles' singularity: {most}"
    );
}

#[test]
fn a_spherical_joint_moves_as_three_revolute_joints_about_z_y_and_x() {
    let text = std::fs::read_to_string(model_path("spherical_pendulum")).unwrap();
    let joint = "  joint   spherical coords (yaw, pitch, roll) speeds (wx, wy, wz)\n";
    assert!(text.contains(joint));
    let chain = text
        .replace(
            "body pendulum {\n  parent  N\n",
            "body yaw_frame {\n  parent N\n  joint revolute z coord yaw speed yaw_rate\n}\n\
             body pitch_frame {\n  parent yaw_frame\n  joint revolute y coord pitch speed pitch_rate\n}\n\
             body pendulum {\n  parent  pitch_frame\n  joint   revolute x coord roll speed roll_rate\n",
        )
        .replace(joint, "")
        .replace("init wz = 3\n", "");
    let mut revolute = load_source(&chain, "chain.mdl", EngineChoice::Interpreted).unwrap();
    let mut spherical = open("spherical_pendulum", EngineChoice::Generated);
    let (angles, rates) = ([0.2, 0.4, -0.3], [0.5, -0.7, 1.1]);
    let w = body_rates(angles, rates);
    let ir = revolute.ir().clone();
    for (name, v) in [
        ("yaw", angles[0]),
        ("pitch", angles[1]),
        ("roll", angles[2]),
    ]
    .into_iter()
    .chain([
        ("yaw_rate", rates[0]),
        ("pitch_rate", rates[1]),
        ("roll_rate", rates[2]),
    ]) {
        revolute.values_mut().set(&ir, name, v).unwrap();
    }
    let ir = spherical.ir().clone();
    for (name, v) in [
        ("yaw", angles[0]),
        ("pitch", angles[1]),
        ("roll", angles[2]),
    ]
    .into_iter()
    .chain([("wx", w[0]), ("wy", w[1]), ("wz", w[2])])
    {
        spherical.values_mut().set(&ir, name, v).unwrap();
    }
    let a = simulate(revolute.as_mut(), &tight(3.0)).unwrap();
    let b = simulate(spherical.as_mut(), &tight(3.0)).unwrap();
    for name in ["yaw", "pitch", "roll", "energy", "height"] {
        let (x, y) = (a.series(name).unwrap(), b.series(name).unwrap());
        let worst = x
            .iter()
            .zip(&y)
            .fold(0.0f64, |d, (p, q)| d.max((p - q).abs()));
        assert!(worst <= 1e-8, "{name}: largest difference {worst:e}");
    }
}
