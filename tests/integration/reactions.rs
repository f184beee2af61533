//! Joint loads (`joint_force`, `joint_moment`) against closed forms: the pendulum's rod
//! tension, a rotor's flap hinge moment and shaft torque (both engines), the torque and
//! bearing force that drive a spinning arm, a free joint that
//! transmits nothing, and hinges that carry no moment about their axes however the loads
//! on the bodies beyond them are arranged.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sim::model::{EngineChoice, Model, load_source};

use crate::support::{open, params};

/// The index of output `name`.
fn output(m: &dyn Model, name: &str) -> usize {
    m.output_names()
        .iter()
        .position(|n| n == name)
        .unwrap_or_else(|| panic!("no output `{name}`"))
}

fn interpreted(text: &str) -> Box<dyn Model> {
    load_source(text, "inline.mdl", EngineChoice::Interpreted).unwrap_or_else(|e| panic!("{e}"))
}

/// The pendulum of `models/pendulum.mdl` (other mass and length), the pivot's reaction its outputs.
const PENDULUM: &str = "
model pendulum_pivot
param m = 1.3 kg
param l = 0.8 m
param g = 9.81
gravity g along -z
body bob {
  parent N
  joint revolute y coord theta speed omega
  mass m
  cm (0, 0, -l)
}
output rod_tension = joint_force(bob).z in bob
output hinge_moment = joint_moment(bob).y in bob
";

#[test]
fn the_pendulum_rod_pulls_with_m_g_cos_theta_plus_m_l_omega_squared_and_the_hinge_carries_no_moment()
 {
    let mut model = interpreted(PENDULUM);
    let [m, l, g] = params(model.as_ref(), ["m", "l", "g"]);
    let tension = output(model.as_ref(), "rod_tension");
    let hinge = output(model.as_ref(), "hinge_moment");
    let mut rng = ChaCha8Rng::seed_from_u64(24);
    for _ in 0..50 {
        let (theta, omega) = (rng.random_range(-3.0..3.0), rng.random_range(-6.0..6.0));
        let out = model.outputs_at(0.0, &[theta, omega]).unwrap();
        let want = m * (g * f64::cos(theta) + l * omega * omega);
        let scale = m * (g + l * omega * omega);
        assert!(
            (out[tension] - want).abs() <= 1e-12 * scale,
            "tension {} vs {want} at θ = {theta}, ω = {omega}",
            out[tension]
        );
        assert!(
            out[hinge].abs() <= 1e-12 * scale * l,
            "hinge moment {} at θ = {theta}, ω = {omega}",
            out[hinge]
        );
    }
}

/// `models/rotor_flap.mdl`, through both engines: the flap hinge carries its spring and
/// damper, the shaft the blade's Coriolis moment.
#[test]
fn the_flap_hinge_carries_its_spring_and_the_shaft_the_coriolis_moment_in_both_engines() {
    for engine in [EngineChoice::Interpreted, EngineChoice::Generated] {
        let mut model = open("rotor_flap", engine);
        let c_at = model.ir().param_index("c").expect("c");
        model.values_mut().params[c_at] = 0.4;
        let [omega, e, r, m, k, c] = params(model.as_ref(), ["Omega", "e", "r", "m", "k", "c"]);
        let hinge = output(model.as_ref(), "flap_hinge_moment");
        let shaft = output(model.as_ref(), "shaft_torque");
        let mut rng = ChaCha8Rng::seed_from_u64(2409);
        for _ in 0..50 {
            let (beta, rate) = (rng.random_range(-1.2..1.2), rng.random_range(-40.0..40.0));
            let t = rng.random_range(0.0..2.0);
            let out = model.outputs_at(t, &[beta, rate]).unwrap();
            let spring = k * beta + c * rate;
            let coriolis = -2.0 * m * omega * r * (e + r * beta.cos()) * beta.sin() * rate;
            let scale = k + c * rate.abs() + m * omega * (r + e) * r * rate.abs();
            assert!(
                (out[hinge] - spring).abs() <= 1e-12 * scale,
                "{engine:?}: hinge {} vs {spring} at β = {beta}, β' = {rate}",
                out[hinge]
            );
            assert!(
                (out[shaft] - coriolis).abs() <= 1e-12 * scale,
                "{engine:?}: shaft {} vs {coriolis} at β = {beta}, β' = {rate}",
                out[shaft]
            );
        }
    }
}

/// An arm spun up at a constant angular acceleration `alpha` about the vertical, its mass
/// centre `e` off the axis, beside a free block that gives the model a degree of freedom.
const SPUN_ARM: &str = "
model spun_arm
param m = 2.0 kg
param e = 0.3 m
param J = 0.05
param alpha = 4.0
param g = 9.81
gravity g along -z
body arm {
  parent N
  joint revolute z coord psi driven 0.5*alpha*t^2
  mass m
  cm (e, 0, 0)
  inertia (0.03, 0.04, J)
}
body block {
  parent N
  joint prismatic x coord s speed v
  mass 1
}
output fx = joint_force(arm).x in arm
output fy = joint_force(arm).y in arm
output fz = joint_force(arm).z in arm
output tx = joint_moment(arm).x in arm
output ty = joint_moment(arm).y in arm
output tz = joint_moment(arm).z in arm
";

#[test]
fn a_driven_arm_needs_the_torque_j_plus_m_e_squared_times_alpha_and_a_centripetal_bearing_force() {
    let mut model = interpreted(SPUN_ARM);
    let [m, e, j, alpha, g] = params(model.as_ref(), ["m", "e", "J", "alpha", "g"]);
    for t in [0.0, 0.4, 1.3, 2.9] {
        let out = model.outputs_at(t, &[0.2, -0.7]).unwrap();
        let spin = alpha * t;
        // The mass centre's acceleration in arm axes: −e Ω² radially, e α tangentially; the
        // bearing also holds the arm up against gravity and against its weight's moment.
        let want = [
            -m * e * spin * spin,
            m * e * alpha,
            m * g,
            0.0,
            -m * e * g,
            (j + m * e * e) * alpha,
        ];
        let scale = m * (e * spin * spin + g) + j * alpha;
        for (k, w) in want.iter().enumerate() {
            assert!(
                (out[k] - w).abs() <= 1e-12 * scale,
                "t = {t}: {} = {} vs {w}",
                model.output_names()[k],
                out[k]
            );
        }
    }
}

/// A tumbling asymmetric body on a free joint, its mass centre off the joint origin.
const TUMBLER: &str = "
model tumbler
gravity 9.81 along -z
body b {
  parent N
  joint free
  mass 1.5
  cm (0.1, -0.2, 0.3)
  inertia [[2, 0.1, 0], [0.1, 3, 0.2], [0, 0.2, 4]]
}
output fx = joint_force(b).x in N
output fy = joint_force(b).y in b
output fz = joint_force(b).z in N
output tx = joint_moment(b).x in b
output ty = joint_moment(b).y in N
output tz = joint_moment(b).z in b
";

#[test]
fn a_free_joint_transmits_neither_force_nor_moment() {
    let mut model = interpreted(TUMBLER);
    let mut rng = ChaCha8Rng::seed_from_u64(2407);
    for _ in 0..30 {
        let x: Vec<f64> = (0..12).map(|_| rng.random_range(-2.0..2.0)).collect();
        let out = model.outputs_at(0.0, &x).unwrap();
        let spin: f64 = x[9..].iter().map(|w| w * w).sum();
        // Newton's and Euler's terms are of the size of m (g + |r| ω²) and I ω².
        let scale = 1.5 * (9.81 + spin) + 4.0 * spin;
        for (k, v) in out.iter().enumerate() {
            assert!(
                v.abs() <= 1e-12 * scale,
                "{} = {v} at x = {x:?}",
                model.output_names()[k]
            );
        }
    }
}

/// A double pendulum of rigid links with a spring at its lower hinge, an external force,
/// and three loads between the links: a force and a moment with reactions and a line
/// spring. They are internal to the upper joint's subtree and external to the lower's.
const LOADED_LINKS: &str = "
model loaded_links
param k = 7.0
gravity 9.81 along -z
body link1 {
  parent N
  joint revolute y coord th1 speed u1
  mass 1.2
  cm (0.1, 0, -0.5)
  inertia (0.02, 0.03, 0.04)
  point tip (0, 0, -1)
}
body link2 {
  parent link1
  at (0, 0, -1)
  joint revolute y coord th2 speed u2
  mass 0.8
  cm (0, 0.05, -0.4)
  inertia (0.01, 0.02, 0.015)
  spring k free 0.1
  point end (0, 0, -0.8)
}
force push on link2.end vector (3, -1, 2) in N
force grip on link2.end vector (0.5, 2, -1) in link1 react link1
force cord between link1.tip link2.end spring 40 length 0.5
moment twist on link2 vector (0.3, -0.2, 0.1) in link2 react link1
output upper_hinge = joint_moment(link1).y in link1
output lower_hinge = joint_moment(link2).y in link2
output upper_pull = joint_force(link1).x in N
output a1 = acc(link1.cm).x in N
output a2 = acc(link2.cm).x in N
";

#[test]
fn a_hinge_carries_only_its_spring_moment_about_its_axis_whichever_loads_cross_it() {
    let mut model = interpreted(LOADED_LINKS);
    let [k] = params(model.as_ref(), ["k"]);
    let upper = output(model.as_ref(), "upper_hinge");
    let lower = output(model.as_ref(), "lower_hinge");
    let pull = output(model.as_ref(), "upper_pull");
    let mut rng = ChaCha8Rng::seed_from_u64(2408);
    for _ in 0..30 {
        let x: Vec<f64> = (0..4).map(|_| rng.random_range(-2.0..2.0)).collect();
        let out = model.outputs_at(0.0, &x).unwrap();
        let scale = 50.0 * (1.0 + x[2] * x[2] + x[3] * x[3]);
        assert!(
            out[upper].abs() <= 1e-12 * scale,
            "upper hinge {} at {x:?}",
            out[upper]
        );
        let spring = -k * (x[1] - 0.1);
        assert!(
            (out[lower] - spring).abs() <= 1e-12 * scale,
            "lower hinge {} vs spring {spring} at {x:?}",
            out[lower]
        );
        // Newton for both links: the hinge and `push` are the only horizontal forces.
        let [a1, a2] = [output(model.as_ref(), "a1"), output(model.as_ref(), "a2")];
        let newton = 1.2 * out[a1] + 0.8 * out[a2] - 3.0;
        assert!(
            (out[pull] - newton).abs() <= 1e-12 * scale,
            "upper hinge force {} vs {newton} at {x:?}",
            out[pull]
        );
    }
}
