//! Floquet checks: Mathieu's equation on its transition curves (characteristic values
//! computed independently from the Hill matrices and checked against Abramowitz &
//! Stegun, Table 20.1) and linear time-invariant models (multipliers `exp(λ T)`).

use std::f64::consts::PI;
use std::path::PathBuf;

use nalgebra::{Complex, DMatrix};

use crate::model::{EngineChoice, Model, load};

use super::{eigen, floquet, linearize, period_of};

fn open(name: &str) -> Box<dyn Model> {
    let p = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../models")).join(name);
    load(&p, EngineChoice::Auto).expect("model loads")
}

fn set(model: &mut dyn Model, name: &str, v: f64) {
    let ir = model.ir().clone();
    model.values_mut().set(&ir, name, v).expect("name exists");
}

/// Characteristic values of `y'' + (a − 2q cos 2τ) y = 0` from the truncated Hill
/// matrices (symmetric, tridiagonal): `a_0` from the even π-periodic solutions
/// (`ce_2r = Σ A_2r cos 2rτ`: diagonal `(2r)²`, off-diagonal `q`, the first one `√2 q`),
/// `a_1` and `b_1` from the 2π-periodic ones (`cos`/`sin` of odd multiples: diagonal
/// `(2r+1)²` with `1 ± q` first, off-diagonal `q`). The smallest eigenvalue of each.
fn characteristic(q: f64) -> (f64, f64, f64) {
    let size = 40;
    let smallest = |diag: &dyn Fn(usize) -> f64, first_off: f64| {
        let mut m = DMatrix::zeros(size, size);
        for r in 0..size {
            m[(r, r)] = diag(r);
            if r + 1 < size {
                let off = if r == 0 { first_off } else { q };
                m[(r, r + 1)] = off;
                m[(r + 1, r)] = off;
            }
        }
        m.symmetric_eigen()
            .eigenvalues
            .iter()
            .copied()
            .fold(f64::INFINITY, f64::min)
    };
    let a0 = smallest(&|r| (2 * r * 2 * r) as f64, 2f64.sqrt() * q);
    let odd = |r: usize| ((2 * r + 1) * (2 * r + 1)) as f64;
    let a1 = smallest(&|r| if r == 0 { 1.0 + q } else { odd(r) }, q);
    let b1 = smallest(&|r| if r == 0 { 1.0 - q } else { odd(r) }, q);
    (a0, a1, b1)
}

#[test]
fn hill_characteristic_values_match_the_published_table() {
    // Abramowitz & Stegun, Handbook of Mathematical Functions, Table 20.1, q = 1.
    let (a0, a1, b1) = characteristic(1.0);
    assert!((a0 + 0.455_138_60).abs() < 1e-8, "a0(1) = {a0}");
    assert!((a1 - 1.859_108_07).abs() < 1e-8, "a1(1) = {a1}");
    assert!((b1 + 0.110_248_82).abs() < 1e-8, "b1(1) = {b1}");
}

/// The Mathieu model in standard form: with `w = 2` (so `τ = t`, period `π`), `m = 1`,
/// `k0 = a`, `eps = −2q/a` its equation is `x'' + (a − 2q cos 2t) x = 0`.
fn mathieu(a: f64, q: f64) -> Box<dyn Model> {
    let mut model = open("mathieu.mdl");
    for (n, v) in [
        ("m", 1.0),
        ("w", 2.0),
        ("k0", a),
        ("eps", -2.0 * q / a),
        ("c", 0.0),
    ] {
        set(&mut *model, n, v);
    }
    model
}

#[test]
fn mathieu_multipliers_on_the_transition_curves() {
    for q in [0.5, 1.0, 3.0] {
        let (a0, a1, b1) = characteristic(q);
        // On a_0(q) the solution ce_0 has period π: a double multiplier +1 (trace 2);
        // on a_1(q) and b_1(q) the solutions have period 2π: a double multiplier −1.
        for (a, trace) in [(a0, 2.0), (a1, -2.0), (b1, -2.0)] {
            let mut model = mathieu(a, q);
            let period = 2.0 * PI / 2.0;
            let f = floquet(&mut *model, period).unwrap();
            let tr = f.monodromy.trace();
            assert!(
                (tr - trace).abs() < 1e-7,
                "q {q}, a {a}: trace {tr}, want {trace}"
            );
            // Liouville: no damping, det Φ = 1.
            assert!((f.monodromy.determinant() - 1.0).abs() < 1e-8);
        }
        // Inside the first tongue (between b_1 and a_1) the motion grows: real negative
        // multipliers with μ1 μ2 = 1, one outside the unit circle.
        let mut model = mathieu(0.5 * (a1 + b1), q);
        let f = floquet(&mut *model, PI).unwrap();
        assert!(
            !f.stable && f.multipliers[0].unstable,
            "{:?}",
            f.multipliers
        );
        assert!(
            f.multipliers[0].multiplier_re < -1.0 && f.multipliers[0].multiplier_im.abs() < 1e-9
        );
        assert!(
            (f.multipliers[0].exponent_im.abs() - 1.0).abs() < 1e-9,
            "half the modulation frequency: arg μ = π"
        );
        // Between a_1 and b_2 (> a_1 + 1 for these q) the motion is bounded.
        let mut model = mathieu(a1 + 0.5, q);
        let f = floquet(&mut *model, PI).unwrap();
        assert!(f.stable, "q {q}: {:?}", f.multipliers);
        assert!(f.multipliers.iter().all(|m| (m.modulus - 1.0).abs() < 1e-8));
    }
}

/// Matches each multiplier to the nearest `exp(λ T)`, each used once.
fn assert_multipliers_are_exp(model: &mut dyn Model, period: f64, tol: f64) {
    let lin = linearize(&*model, 0.0).unwrap();
    let lambdas = eigen(&lin.a).unwrap().values;
    let f = floquet(model, period).unwrap();
    let expected: Vec<Complex<f64>> = lambdas.iter().map(|l| (l * period).exp()).collect();
    let mut used = vec![false; expected.len()];
    for m in &f.multipliers {
        let mu = Complex::new(m.multiplier_re, m.multiplier_im);
        let (k, d) = expected
            .iter()
            .enumerate()
            .filter(|(k, _)| !used[*k])
            .map(|(k, e)| (k, (e - mu).norm()))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .unwrap();
        used[k] = true;
        assert!(
            d < tol,
            "multiplier {mu} is {d} from exp(lambda T) = {}",
            expected[k]
        );
    }
    let want = (&lin.a * period).exp();
    assert!(
        (&f.monodromy - &want).amax() < tol * want.amax(),
        "monodromy differs from expm(A T)"
    );
}

#[test]
fn lti_multipliers_are_exponentials_of_the_eigenvalues() {
    // Double pendulum about the hanging equilibrium (undamped: |μ| = 1).
    let mut model = open("double_pendulum.mdl");
    model.values_mut().initial = vec![0.0; 4];
    assert_multipliers_are_exp(&mut *model, 0.7, 1e-8);
    // Damped oscillator: the Mathieu model without modulation, with a damper.
    let mut model = open("mathieu.mdl");
    for (n, v) in [("eps", 0.0), ("c", 0.3), ("k0", 4.0)] {
        set(&mut *model, n, v);
    }
    assert_multipliers_are_exp(&mut *model, 1.3, 1e-8);
    let f = floquet(&mut *model, 1.3).unwrap();
    assert!(f.stable && f.multipliers.iter().all(|m| m.modulus < 1.0));
    // det Φ = exp(trace(A) T) = exp(−c T / m).
    assert!((f.monodromy.determinant() - (-0.3f64 * 1.3).exp()).abs() < 1e-9);
}

#[test]
fn period_of_a_driven_rotor() {
    let mut model = open("rotor_lag.mdl");
    set(&mut *model, "Omega", 40.0);
    assert!((period_of(&*model, "psi").unwrap() - 2.0 * PI / 40.0).abs() < 1e-15);
    assert!(period_of(&*model, "xi").is_err());
    assert!(period_of(&*model, "nope").is_err());
}

#[test]
fn dissipation_inside_the_rotor_feeds_a_free_fuselages_nutation_and_the_air_or_the_controller_holds_it()
 {
    // Hovering (the defaults: free, the air damping the blades' motion through it, the
    // flight controller holding the attitude) the balanced rotor's steady state (the rest
    // state) is stable. In the paper's set-up (free in space, no air, no controller) it is
    // neutral with the model's small structural flap damping, and a large damper inside
    // the rotating blades (c_flap = 0.5 N m s/rad) makes the nutation of the fuselage
    // carrying the spinning rotor grow: energy taken out in the rotating frame feeds it.
    // Damping in the fixed frame takes it out again: the air alone, or the controller
    // alone, makes the same rotor stable.
    let mut heli = open("calibre3.mdl");
    let mb = heli.values().params[heli.ir().param_index("Mb").unwrap()];
    set(heli.as_mut(), "Mb2", mb);
    set(heli.as_mut(), "Omega_t", 0.0);
    let period = period_of(heli.as_ref(), "psi").unwrap();
    let top = |heli: &mut dyn crate::model::Model, sets: &[(&str, f64)]| {
        for (name, value) in sets {
            set(heli, name, *value);
        }
        let f = floquet(heli, period).unwrap();
        (f.stable, f.multipliers[0].clone())
    };
    let (hover_stable, hover) = top(heli.as_mut(), &[]);
    assert!(hover_stable && hover.modulus <= 1.0 + 1e-6, "{hover:?}");
    let literal = [("aero", 0.0), ("ctrl", 0.0)];
    let (neutral_stable, neutral) = top(heli.as_mut(), &literal);
    assert!(neutral_stable, "{neutral:?}");
    let (sink_stable, sink) = top(heli.as_mut(), &[("c_flap", 0.5)]);
    assert!(!sink_stable && sink.modulus > 1.01, "{sink:?}");
    assert!(sink.frequency_hz > 1.0, "an oscillation: {sink:?}");
    let (air_stable, air) = top(heli.as_mut(), &[("aero", 1.0)]);
    assert!(air_stable, "the air holds it: {air:?}");
    let (ctrl_stable, ctrl) = top(heli.as_mut(), &[("aero", 0.0), ("ctrl", 1.0)]);
    assert!(ctrl_stable, "the controller holds it: {ctrl:?}");
}
