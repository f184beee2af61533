//! Simulation speed (a target of `BENCHMARKS.md`): wall time to simulate `models/calibre3.mdl` for
//! 5 s from its initial state with the default parameters (rotors at full speed: the hub
//! and tail hub are driven at Omega and Omega_t from t = 0), Dormand–Prince 5(4) at the
//! default tolerances, a sample every 1 ms, on one core, through the generated code.
//! For comparison, the same run with DOP853 at the same tolerances and with dopri5 at
//! rtol 1e-6, atol 1e-8. The step and evaluation counts of each run are printed before
//! the timings.

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, criterion_group, criterion_main};
use sim::integrate::{Method, Options};
use sim::model::{EngineChoice, Model, load};
use sim::simulate::{SimOptions, simulate};

fn calibre3(choice: EngineChoice) -> Box<dyn Model> {
    sim::model::install_compiled(generated::REGISTRY);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/calibre3.mdl");
    match load(std::path::Path::new(path), choice) {
        Ok(m) => m,
        Err(e) => panic!("cannot load calibre3: {e}"),
    }
}

fn options(integrator: Options) -> SimOptions {
    SimOptions {
        t0: 0.0,
        t_end: 5.0,
        dt_out: 1e-3,
        integrator,
        progress: false,
        signals: Vec::new(),
        input_series: Vec::new(),
    }
}

/// The measured runs: the target's (dopri5, default tolerances), then for comparison
/// DOP853 at the same tolerances and dopri5 at a looser rtol 1e-6, atol 1e-8.
fn variants() -> Vec<(&'static str, SimOptions)> {
    let loose = Options {
        rtol: 1e-6,
        atol: 1e-8,
        ..Options::default()
    };
    let dop853 = Options {
        method: Method::Dop853,
        ..Options::default()
    };
    vec![
        ("calibre3_5s_generated", options(Options::default())),
        ("calibre3_5s_generated_dop853", options(dop853)),
        ("calibre3_5s_generated_dopri5_rtol1e-6", options(loose)),
    ]
}

fn bench_simulate(c: &mut Criterion) {
    let mut model = calibre3(EngineChoice::Generated);
    let runs = variants();
    for (name, opts) in &runs {
        match simulate(model.as_mut(), opts) {
            Ok(tr) => println!(
                "{name}: {} rtol {} atol {}: {} samples, {} steps ({} rejected), {} rhs evaluations",
                opts.integrator.method,
                opts.integrator.rtol,
                opts.integrator.atol,
                tr.t.len(),
                tr.stats.steps,
                tr.stats.rejected,
                tr.stats.rhs_evals
            ),
            Err(e) => panic!("calibre3 does not simulate ({name}): {e}"),
        }
    }
    let mut g = c.benchmark_group("simulate");
    for (name, opts) in &runs {
        g.bench_function(*name, |b| {
            b.iter(|| {
                simulate(model.as_mut(), black_box(opts))
                    .map(|tr| tr.t.len())
                    .expect("simulates")
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = simulate_benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(5));
    targets = bench_simulate
}
criterion_main!(simulate_benches);
