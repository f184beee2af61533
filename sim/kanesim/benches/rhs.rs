//! Right-hand-side speed (a target of `BENCHMARKS.md`): nanoseconds per evaluation of
//! `x' = f(t, x)` for every model in `models/`, through the generated code and through the
//! run-time interpreter, both behind the `sim::model::Model` trait the integrators call.
//!
//! `generated_terms_only` times the generated kinematical equations, mass matrix and
//! forcing without the solve of `M u' = f`, to show what the solve costs.
//!
//! The state is the model's initial state moved by a fixed, non-trivial offset (so no
//! sine or cosine is evaluated at zero) at t = 0.123 s. The generated/interpreted ratio is
//! computed from the criterion medians by `bench/criterion_medians.py` (BENCHMARKS.md).

use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sim::model::{EngineChoice, Model, load};

/// The model files in `models/`, sorted by name.
fn model_files() -> Vec<PathBuf> {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models");
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("models/ is readable")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "mdl"))
        .collect();
    files.sort();
    files
}

/// The initial state plus a fixed offset of a few hundredths in every component.
fn state(model: &dyn Model) -> Vec<f64> {
    let x0 = &model.values().initial;
    x0.iter()
        .enumerate()
        .map(|(i, v)| v + 0.05 * (1.7 * i as f64 + 0.3).sin())
        .collect()
}

fn bench_rhs(c: &mut Criterion) {
    sim::model::install_compiled(generated::REGISTRY);
    let mut g = c.benchmark_group("rhs");
    for path in model_files() {
        let name = path
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_default();
        for (label, choice) in [
            ("generated", EngineChoice::Generated),
            ("interpreted", EngineChoice::Interpreted),
        ] {
            let mut model = match load(&path, choice) {
                Ok(m) => m,
                Err(e) => {
                    eprintln!("skipping {name} ({label}): {e}");
                    continue;
                }
            };
            let x = state(model.as_ref());
            let mut dx = vec![0.0; x.len()];
            if let Err(e) = model.rhs(0.123, &x, &mut dx) {
                eprintln!("skipping {name} ({label}): rhs failed at the bench state: {e}");
                continue;
            }
            if choice == EngineChoice::Generated {
                let n = model.n_speeds();
                let (mut qd, mut mass, mut f) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n]);
                g.bench_function(BenchmarkId::new("generated_terms_only", &name), |b| {
                    b.iter(|| {
                        model
                            .terms(black_box(0.123), black_box(&x), &mut qd, &mut mass, &mut f)
                            .map(|()| f[0])
                    })
                });
            }
            g.bench_function(BenchmarkId::new(label, &name), |b| {
                b.iter(|| {
                    model
                        .rhs(black_box(0.123), black_box(&x), &mut dx)
                        .map(|()| dx[0])
                })
            });
        }
    }
    g.finish();
}

criterion_group! {
    name = rhs_benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    targets = bench_rhs
}
criterion_main!(rhs_benches);
