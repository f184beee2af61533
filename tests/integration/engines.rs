//! The generated and interpreted engines agree: `udot` and outputs at 100 random states
//! of every model in `models/`, to 1e-12 relative; and the mass matrix is symmetric
//! positive definite at random states of every model.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sim::model::{EngineChoice, EngineKind};

use crate::support::{all_models, open};

fn random_state(rng: &mut ChaCha8Rng, n: usize) -> Vec<f64> {
    // Angles within ±1 rad (away from the 3-2-1 and z-x-z singularities), speeds ±5.
    let mut x: Vec<f64> = (0..n).map(|_| rng.random_range(-1.0..1.0)).collect();
    x.extend((0..n).map(|_| rng.random_range(-5.0..5.0)));
    x
}

#[test]
fn generated_and_interpreted_agree_on_every_model() {
    let models = all_models();
    assert!(models.len() >= 6, "models/ holds {models:?}");
    for name in models {
        let mut g = open(&name, EngineChoice::Generated);
        let mut i = open(&name, EngineChoice::Interpreted);
        assert_eq!(g.engine(), EngineKind::Generated);
        assert_eq!(i.engine(), EngineKind::Interpreted);
        let n = g.n_speeds();
        let mut rng = ChaCha8Rng::seed_from_u64(42);
        let (mut dg, mut di) = (vec![0.0; 2 * n], vec![0.0; 2 * n]);
        for _ in 0..100 {
            let mut x = random_state(&mut rng, n);
            if name == "spinning_top" {
                x[1] = 0.3 + x[1].abs(); // nutation away from zero
            }
            let t = rng.random_range(0.0..1.0);
            g.rhs(t, &x, &mut dg).unwrap();
            i.rhs(t, &x, &mut di).unwrap();
            let scale = dg.iter().fold(1e-300f64, |m, v| m.max(v.abs()));
            for k in 0..2 * n {
                assert!(
                    (dg[k] - di[k]).abs() <= 1e-12 * scale,
                    "{name}: state derivative {k}: {} vs {}",
                    dg[k],
                    di[k]
                );
            }
            let (og, oi) = (g.outputs_at(t, &x).unwrap(), i.outputs_at(t, &x).unwrap());
            // Outputs may use u' (accelerations), which inherits the mass-matrix solve's
            // rounding: compare on the scale of the largest output, to 1e-10.
            let out_scale = og.iter().fold(1.0f64, |m, v| m.max(v.abs()));
            for k in 0..og.len() {
                assert!(
                    (og[k] - oi[k]).abs() <= 1e-10 * out_scale,
                    "{name}: output {k}: {} vs {}",
                    og[k],
                    oi[k]
                );
            }
        }
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    for name in all_models() {
        let mut m = open(&name, EngineChoice::Interpreted);
        let n = m.n_speeds();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let (mut qd, mut mm, mut f) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n]);
        for _ in 0..30 {
            let mut x = random_state(&mut rng, n);
            if name == "spinning_top" {
                x[1] = 0.3 + x[1].abs();
            }
            m.terms(0.1, &x, &mut qd, &mut mm, &mut f).unwrap();
            let mat = nalgebra::DMatrix::from_row_slice(n, n, &mm);
            assert_eq!(mat, mat.transpose(), "{name}: M not symmetric");
            let eig = mat.symmetric_eigen().eigenvalues;
            let min = eig.iter().cloned().fold(f64::INFINITY, f64::min);
            assert!(
                min > 0.0,
                "{name}: M not positive definite (min eigenvalue {min:e})"
            );
        }
    }
}

#[test]
fn calibre3_translational_mass_block_is_the_total_mass_times_identity() {
    // The free fuselage's translational speeds are inertial velocity components, so their
    // block of M is m I, m the mass of every body: the same number at every state (the
    // generated code computes it from the parameters alone) and exact zeros off the
    // diagonal, which the sparse solve plan therefore skips.
    let mut m = open("calibre3", EngineChoice::Generated);
    let total: f64 = m
        .ir()
        .bodies
        .iter()
        .map(|b| match b.mass {
            modeldsl::Expr::Param(i) => m.values().params[i],
            modeldsl::Expr::Num(x) => x,
            ref other => panic!("body `{}` has mass {other:?}, not a parameter", b.name),
        })
        .sum();
    let names = m.speed_names();
    assert_eq!(names[..3], ["fuselage_vx", "fuselage_vy", "fuselage_vz"]);
    let n = m.n_speeds();
    let mut rng = ChaCha8Rng::seed_from_u64(7);
    let (mut qd, mut mm, mut f) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n]);
    let mut diagonal = None;
    for _ in 0..30 {
        let x = random_state(&mut rng, n);
        let t = rng.random_range(0.0..1.0);
        m.terms(t, &x, &mut qd, &mut mm, &mut f).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let e = mm[i * n + j];
                if i != j {
                    assert_eq!(e.to_bits(), 0.0f64.to_bits(), "M[{i}][{j}] = {e:e}");
                    continue;
                }
                let d = *diagonal.get_or_insert(e);
                assert_eq!(e.to_bits(), d.to_bits(), "M[{i}][{i}] moves with the state");
                assert!(
                    (e - total).abs() <= 1e-14 * total,
                    "M[{i}][{i}] = {e}, mass {total}"
                );
            }
        }
    }
}

#[test]
fn generated_and_interpreted_switching_functions_agree_on_every_model() {
    // The generated `switches` names its common subexpressions; the interpreter's tape
    // evaluates the same functions from the expression graph.
    for name in all_models() {
        let mut g = open(&name, EngineChoice::Generated);
        let mut i = open(&name, EngineChoice::Interpreted);
        let k = g.switch_count();
        assert_eq!(k, i.switch_count(), "{name}");
        let n = g.n_speeds();
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let (mut sg, mut si) = (vec![0.0; k], vec![0.0; k]);
        for _ in 0..50 {
            let x = random_state(&mut rng, n);
            let t = rng.random_range(0.0..1.0);
            g.switches(t, &x, &mut sg).unwrap();
            i.switches(t, &x, &mut si).unwrap();
            for j in 0..k {
                let scale = sg[j].abs().max(1.0);
                assert!(
                    (sg[j] - si[j]).abs() <= 1e-12 * scale,
                    "{name}: switching function {j}: {} vs {}",
                    sg[j],
                    si[j]
                );
            }
        }
    }
}
