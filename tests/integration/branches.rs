//! Branch functions end to end, on `models/contact_block.mdl` (a block dropped on a ground
//! contact that only pushes, in a guide with saturated friction): the static deflection
//! m g / k against the equilibrium search and a damped simulation, the contact force
//! never negative, both engines agreeing on both sides of every branch, and the
//! switching functions the derivation collects.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sim::integrate::Options;
use sim::linear::{EquilibriumOptions, equilibrium};
use sim::model::{EngineChoice, Model};
use sim::simulate::{SimOptions, simulate};

use crate::support::{open, params};

const MODEL: &str = "contact_block";

/// The static deflection below the ground, m g / k.
fn deflection(m: &dyn Model) -> f64 {
    let [mass, g, k] = params(m, ["m", "g", "k"]);
    mass * g / k
}

#[test]
fn equilibrium_is_the_static_deflection() {
    for engine in [EngineChoice::Generated, EngineChoice::Interpreted] {
        let mut m = open(MODEL, engine);
        let d = deflection(m.as_ref());
        assert!((d - 9.81e-4).abs() < 1e-15, "m g / k = {d}");
        // Newton needs a start in contact: in the air the contact force is 0 whatever z
        m.values_mut().initial[0] = -1e-3;
        let eq = equilibrium(m.as_mut(), &EquilibriumOptions::default()).unwrap();
        assert!(
            (eq.state[0] + d).abs() < 1e-12 && eq.state[1].abs() < 1e-12,
            "{:?}: {:?} vs z = {}",
            m.engine(),
            eq.state,
            -d
        );
    }
}

#[test]
fn a_dropped_block_bounces_and_settles_at_the_static_deflection() {
    let mut m = open(MODEL, EngineChoice::Generated);
    let d = deflection(m.as_ref());
    let opts = SimOptions {
        t0: 0.0,
        t_end: 6.0,
        dt_out: 1e-3,
        integrator: Options {
            rtol: 1e-9,
            atol: 1e-12,
            ..Options::default()
        },
        progress: false,
        signals: Vec::new(),
        input_series: Vec::new(),
    };
    let tr = simulate(m.as_mut(), &opts).unwrap_or_else(|e| panic!("{e}"));
    let (z, f_n, pen) = (
        tr.series("z").unwrap(),
        tr.series("f_n").unwrap(),
        tr.series("pen").unwrap(),
    );
    // the contact only pushes: never negative, zero in the air, and there are both
    assert!(f_n.iter().all(|&f| f >= 0.0));
    let airborne = z.iter().zip(&f_n).filter(|&(&z, _)| z > 0.0);
    assert!(airborne.clone().count() > 100);
    assert!(airborne.clone().all(|(_, &f)| f == 0.0));
    assert!(f_n.iter().any(|&f| f > 5.0 * 9.81), "no impact");
    // it bounces: the block leaves the ground again after its first contact
    let first_contact = z.iter().position(|&z| z < 0.0).unwrap();
    assert!(z[first_contact..].iter().any(|&z| z > 1e-3), "no bounce");
    // ... and the push-only cut-off is taken: in contact with the force at zero
    let cut = pen.iter().zip(&f_n).any(|(&p, &f)| p > 0.0 && f == 0.0);
    assert!(cut, "the contact never released while penetrating");
    // settled: the static deflection, with the static contact force m g
    let last = z.len() - 1;
    assert!((z[last] + d).abs() < 1e-9, "z(6 s) = {} vs {}", z[last], -d);
    let [mass, g] = params(m.as_ref(), ["m", "g"]);
    assert!((f_n[last] - mass * g).abs() < 1e-5, "{}", f_n[last]);
}

/// The switching functions at `(z, w)` worked out by hand, in the derivation's order: the
/// penetration `z`, the push-only cut-off `k pen + c pen_rate`, the speed `w` and the
/// saturation `f_max - c_g |w|`.
fn expected_switches(m: &dyn Model, z: f64, w: f64) -> [f64; 4] {
    let [k, c, c_g, f_max] = params(m, ["k", "c", "c_g", "f_max"]);
    let (pen, rate) = ((-z).max(0.0), if z < 0.0 { -w } else { 0.0 });
    [z, k * pen + c * rate, w, f_max - c_g * w.abs()]
}

#[test]
fn the_switching_functions_are_the_four_branch_points() {
    let mut gen_ = open(MODEL, EngineChoice::Generated);
    let mut int = open(MODEL, EngineChoice::Interpreted);
    assert_eq!((gen_.switch_count(), int.switch_count()), (4, 4));
    for (z, w) in [(-0.002, 0.3), (0.01, -0.1), (-0.0005, -1.2), (0.0, 0.0)] {
        let x = [z, w];
        let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
        gen_.switches(0.0, &x, &mut a).unwrap();
        int.switches(0.0, &x, &mut b).unwrap();
        assert_eq!(a, b, "the engines' order and values at ({z}, {w})");
        let want = expected_switches(gen_.as_ref(), z, w);
        for (g, e) in a.iter().zip(&want) {
            assert!((g - e).abs() <= 1e-12, "at ({z}, {w}): {a:?} vs {want:?}");
        }
    }
    let mut short = [0.0; 3];
    assert!(gen_.switches(0.0, &[0.0, 0.0], &mut short).is_err());
    assert!(int.switches(0.0, &[0.0, 0.0], &mut short).is_err());
}

#[test]
fn engines_agree_on_both_sides_of_every_branch() {
    let mut gen_ = open(MODEL, EngineChoice::Generated);
    let mut int = open(MODEL, EngineChoice::Interpreted);
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    // which side of each switching function the states were on: [negative, positive]
    let mut sides = [[false; 2]; 4];
    let (mut dg, mut di, mut g) = ([0.0; 2], [0.0; 2], [0.0; 4]);
    for _ in 0..400 {
        let x = [rng.random_range(-0.01..0.01), rng.random_range(-1.0..1.0)];
        gen_.rhs(0.0, &x, &mut dg).unwrap();
        int.rhs(0.0, &x, &mut di).unwrap();
        for k in 0..2 {
            assert!(
                (dg[k] - di[k]).abs() <= 1e-12 * dg[k].abs().max(1.0),
                "{x:?}"
            );
        }
        let (og, oi) = (
            gen_.outputs_at(0.0, &x).unwrap(),
            int.outputs_at(0.0, &x).unwrap(),
        );
        for (a, b) in og.iter().zip(&oi) {
            assert!((a - b).abs() <= 1e-12 * a.abs().max(1.0), "{x:?}");
        }
        // the block's acceleration from the forces, written out by hand
        let [mass, gr, k, c, c_g, f_max] =
            params(gen_.as_ref(), ["m", "g", "k", "c", "c_g", "f_max"]);
        let (pen, rate) = ((-x[0]).max(0.0), if x[0] < 0.0 { -x[1] } else { 0.0 });
        let f_n = (k * pen + c * rate).max(0.0);
        let f_g = -(c_g * x[1].abs()).min(f_max) * modeldsl::sign(x[1]);
        let want = (f_n + f_g) / mass - gr;
        assert!((dg[1] - want).abs() <= 1e-12 * want.abs().max(1.0), "{x:?}");
        gen_.switches(0.0, &x, &mut g).unwrap();
        for (s, v) in sides.iter_mut().zip(g) {
            s[usize::from(v > 0.0)] = true;
        }
    }
    assert_eq!(sides, [[true; 2]; 4], "every branch taken both ways");
}

#[test]
fn linearisations_take_the_one_sided_slopes_of_the_branch_in_force() {
    let mut m = open(MODEL, EngineChoice::Generated);
    let [mass, k, c, c_g] = params(m.as_ref(), ["m", "k", "c", "c_g"]);
    // (z, w) and the acceleration row [d w'/dz, d w'/dw] worked out by hand:
    // in contact, pushing, friction unsaturated: -(k, c + c_g) / m;
    // in the air: only the guide, -c_g / m in w;
    // at rest exactly on the ground, z = 0, w = 0, every branch point is at a tie and takes
    // its first argument's slope: the contact's `max(0, ..)` that of 0, and `|w|`
    // sign(0) = 0, so the row is 0 (the linearisation of the block just not touching);
    // saturated friction (c_g |w| > f_max) no longer depends on w.
    let cases = [
        ((-0.002, 0.1), [-k / mass, -(c + c_g) / mass]),
        ((0.01, -0.1), [0.0, -c_g / mass]),
        ((0.0, 0.0), [0.0, 0.0]),
        ((0.01, 1.0), [0.0, 0.0]),
    ];
    for ((z, w), row) in cases {
        m.values_mut().initial = vec![z, w];
        let lin = sim::linear::linearize(m.as_ref(), 0.0).unwrap();
        assert_eq!((lin.a[(0, 0)], lin.a[(0, 1)]), (0.0, 1.0));
        for (j, want) in row.iter().enumerate() {
            let got = lin.a[(1, j)];
            assert!(
                (got - want).abs() <= 1e-12 * want.abs().max(1.0),
                "at ({z}, {w}): A[1][{j}] = {got} vs {want}"
            );
        }
    }
}

#[test]
fn the_m_file_writes_the_conditional_with_its_own_function() {
    let m = open(MODEL, EngineChoice::Generated);
    let eq = codegen::derive(m.ir()).unwrap();
    let jac = codegen::jacobian::jacobians(&eq).unwrap();
    let v = m.values();
    let defaults = codegen::emit::Defaults {
        params: &v.params,
        inputs: &v.inputs,
        state: &v.initial,
        time: 0.0,
    };
    let src = codegen::emit::emit_matlab(&jac, &defaults, "models/contact_block.mdl").unwrap();
    assert!(src.contains("if_else(z < 0, "), "{src}");
    assert!(!src.contains(" if("), "{src}");
    assert!(src.contains("function y = if_else(c, a, b)\nif c, y = a; else, y = b; end\nend"));
    // (the speed `w` is `w_` there: `w` is the M-file's input vector)
    assert!(
        src.contains("max(0, z1)") && src.contains("sign(w_)"),
        "{src}"
    );
}
