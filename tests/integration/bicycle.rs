//! `models/whipple_bicycle.mdl`, derived by Kane's method with its rolling constraints,
//! against the benchmark's closed-form linear lean–steer model (Meijaard et al. 2007,
//! Appendix A), written independently in [`crate::bicycle_benchmark`].

use sim::model::{EngineChoice, Model, project_initial};

use crate::bicycle_benchmark::BENCHMARK;
use crate::support::open;

/// The non-zero eigenvalues of the derived model linearised about upright straight
/// running at `v`, sorted by real then imaginary part.
fn derived_eigenvalues(model: &mut dyn Model, v: f64) -> Vec<(f64, f64)> {
    let ir = model.ir().clone();
    // The rear wheel's `init u_R = -v/rR` follows `v`.
    model.values_mut().set_str(&ir, &format!("v={v}")).unwrap();
    project_initial(model).unwrap();
    let lin = sim::linear::linearize(model, 0.0).unwrap();
    let eig = sim::linear::eigen(&lin.a).unwrap();
    let mut out: Vec<(f64, f64)> = eig
        .values
        .iter()
        .filter(|z| z.norm() > 1e-6)
        .map(|z| (z.re, z.im))
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    out
}

fn sorted(mut e: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    e.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    e
}

#[test]
fn the_derived_bicycle_has_the_benchmarks_eigenvalues_from_0_to_10_mps() {
    let reference = BENCHMARK.lean_steer();
    let mut model = open("whipple_bicycle", EngineChoice::Generated);
    let mut worst = 0.0f64;
    for k in 0..=20 {
        let v = 0.5 * k as f64;
        let got = derived_eigenvalues(model.as_mut(), v);
        let want = sorted(reference.eigenvalues(v));
        assert_eq!(got.len(), want.len(), "v = {v}: {got:?} vs {want:?}");
        for (g, w) in got.iter().zip(&want) {
            let err = (g.0 - w.0).hypot(g.1 - w.1);
            worst = worst.max(err);
            assert!(err <= 1e-10, "v = {v}: {got:?} vs {want:?}");
        }
    }
    eprintln!("largest eigenvalue difference {worst:e}");
}
