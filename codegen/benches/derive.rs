//! Derivation speed and equation size (targets of `BENCHMARKS.md`).
//!
//! For the n-link pendulum on a cart (n = 1, 2, 4, 8, 16, 32; the same structure as
//! `models/pendulum_cart.mdl`, generated here for each n) and for `models/calibre3.mdl`:
//!
//! * the wall time of `codegen::derive` (Kane's method, from the checked model), and of
//!   derive followed by the common-subexpression elimination the emitters run;
//! * the operation counts of M (entries on and above the diagonal) and f: over the
//!   shared expression graph, after CSE, and as trees (no sharing);
//! * the fitted growth exponent of the operation count in n;
//! * the cost of each pass of `kanesim equations`: the derivation's stages
//!   ([`codegen::derive_timed`]), the intermediates (CSE), the Rust and the Markdown
//!   emitters (medians of a few runs).
//!
//! The counts, the exponent and the passes' costs are printed before criterion's timings
//! (`-- --test` prints them alone, then checks each benchmark runs once). The sympy figures
//! for the same systems come from `bench/run_sympy.sh`; see `BENCHMARKS.md`.

use std::fmt::Write as _;
use std::hint::black_box;
use std::time::Duration;

use codegen::emit::{Intermediates, RustOptions, emit_markdown, emit_rust, text};
use codegen::sym::{Id, Sym, cse};
use codegen::tape::{OpCount, op_count, op_count_tree};
use codegen::{DeriveStages, Equations, derive, derive_timed};
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};

/// The link counts measured.
const LINKS: [usize; 6] = [1, 2, 4, 8, 16, 32];

/// The model text of an `n`-link pendulum (point masses on massless rods, revolute joints
/// about +y with relative angles) hanging from a cart that slides along x, pushed by a
/// horizontal force `F`; gravity is the default 9.81 along -z.
fn pendulum_cart_source(n: usize) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "model pendulum_cart_{n} \"{n}-link pendulum (point masses) on a cart\"\n"
    );
    let _ = writeln!(s, "param M = 2.0 kg \"cart mass\"");
    for k in 1..=n {
        let _ = writeln!(s, "param m{k} = 0.5 kg \"bob {k} mass\"");
    }
    for k in 1..=n {
        let _ = writeln!(s, "param l{k} = 0.5 m \"rod {k} length\"");
    }
    let _ = writeln!(s, "input F = 0 N \"horizontal force on the cart\"\n");
    let _ = writeln!(
        s,
        "body cart {{\n  parent N\n  joint prismatic x coord s speed v\n  mass M\n}}\n"
    );
    for k in 1..=n {
        let parent = if k == 1 {
            "cart".to_string()
        } else {
            format!("link{}", k - 1)
        };
        let _ = writeln!(s, "body link{k} {{\n  parent {parent}");
        if k > 1 {
            let _ = writeln!(s, "  at (0, 0, -l{})", k - 1);
        }
        let _ = writeln!(
            s,
            "  joint revolute y coord q{k} speed u{k}\n  mass m{k}\n  cm (0, 0, -l{k})\n}}\n"
        );
    }
    let _ = writeln!(s, "force push on cart vector (F, 0, 0) in N");
    s
}

/// The roots the emitters evaluate: M on and above the diagonal, then f.
fn roots(eq: &Equations) -> Vec<Id> {
    let n = eq.mass.len();
    let mut r: Vec<Id> = (0..n)
        .flat_map(|i| eq.mass[i][i..].iter().copied())
        .collect();
    r.extend_from_slice(&eq.forcing);
    r
}

/// Operation counts of M and f.
struct Counts {
    /// Over the shared expression graph.
    dag: OpCount,
    /// After CSE, as the emitters evaluate them.
    cse: OpCount,
    /// CSE's definitions.
    defs: usize,
    /// Of those operations, the ones in definitions that depend on parameters only: what
    /// hoisting parameter-only subexpressions out of the per-call code would save.
    param_only: usize,
    /// As trees (no sharing).
    tree: OpCount,
}

fn counts(eq: &Equations) -> Counts {
    let r = roots(eq);
    let dag = op_count(&eq.pool, &r);
    let tree = op_count_tree(&eq.pool, &r);
    let mut pool = eq.pool.clone();
    // As the emitters evaluate them: sines and cosines of angle sums by the addition formulas.
    let r = pool.split_trig_sums(&r);
    let c = cse(&mut pool, &r, 1);
    let mut param_vars = std::collections::HashSet::new();
    let mut param_only = 0;
    for &(v, e) in &c.defs {
        let only_params = pool.free_syms(e).iter().all(|s| match s {
            Sym::Param(_) => true,
            Sym::Var(w) => param_vars.contains(w),
            _ => false,
        });
        if only_params {
            param_vars.insert(v);
            param_only += op_count(&pool, &[e]).total();
        }
    }
    Counts {
        dag,
        cse: c.op_count(&pool),
        defs: c.defs.len(),
        param_only,
        tree,
    }
}

/// Least-squares slope of ln(y) against ln(x).
fn fitted_exponent(points: &[(f64, f64)]) -> f64 {
    let k = points.len() as f64;
    let (sx, sy) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + x.ln(), b + y.ln()));
    let (mx, my) = (sx / k, sy / k);
    let (num, den) = points.iter().fold((0.0, 0.0), |(a, b), (x, y)| {
        (a + (x.ln() - mx) * (y.ln() - my), b + (x.ln() - mx).powi(2))
    });
    num / den
}

fn compile(source: &str, name: &str) -> modeldsl::Model {
    match modeldsl::compile(source, name) {
        Ok(m) => m,
        Err(d) => panic!("{name} does not compile:\n{}", d.render(false)),
    }
}

fn calibre3_source() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/calibre3.mdl");
    std::fs::read_to_string(path).expect("models/calibre3.mdl is readable")
}

/// `models/whipple_bicycle.mdl`: the benchmark bicycle, with its rolling constraints.
fn bicycle_source() -> String {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/whipple_bicycle.mdl");
    std::fs::read_to_string(path).expect("models/whipple_bicycle.mdl is readable")
}

/// A plain name for each symbol, one sympy can parse.
fn plain_name(s: Sym) -> String {
    match s {
        Sym::Time => "t".into(),
        Sym::Param(i) => format!("p{i}"),
        Sym::Input(i) => format!("i{i}"),
        Sym::Coord(i) => format!("q{i}"),
        Sym::Speed(i) => format!("u{i}"),
        Sym::SpeedDot(i) => format!("ud{i}"),
        Sym::Var(i) => format!("z{i}"),
    }
}

/// With `KANESIM_CSE_DUMP=DIR` set, writes the CSE'd M and f of `eq` to `DIR/NAME.txt`,
/// one `name = expression` per line (the definitions, then the roots), so that
/// `bench/count_kanesim_ops.py` can count them with sympy's `count_ops`, the measure
/// used for sympy's own figures.
fn dump_cse(name: &str, eq: &Equations) {
    let Some(dir) = std::env::var_os("KANESIM_CSE_DUMP") else {
        return;
    };
    let mut pool = eq.pool.clone();
    let r = pool.split_trig_sums(&roots(eq));
    let c = cse(&mut pool, &r, 1);
    let mut out = String::new();
    for &(v, e) in &c.defs {
        let _ = writeln!(out, "z{v} = {}", text(&pool, e, &plain_name));
    }
    for (k, &e) in c.roots.iter().enumerate() {
        let _ = writeln!(out, "r{k} = {}", text(&pool, e, &plain_name));
    }
    let path = std::path::Path::new(&dir).join(format!("{name}.txt"));
    if let Err(e) = std::fs::write(&path, out) {
        eprintln!("cannot write {}: {e}", path.display());
    }
}

/// Prints the operation-count table and the fitted exponents.
fn print_counts() {
    println!("op counts of M (upper triangle) and f   [ops = add+sub, mul, div, func, pow]");
    println!(
        "{:<16} {:>6} {:>10} {:>10} {:>6} {:>16} {:>8} {:>10}",
        "model", "speeds", "dag", "cse", "defs", "tree", "M zeros", "param-only"
    );
    let mut dag_pts = Vec::new();
    let mut cse_pts = Vec::new();
    let row = |name: &str, eq: &Equations| {
        let c = counts(eq);
        println!(
            "{:<16} {:>6} {:>10} {:>10} {:>6} {:>16} {:>8} {:>10}",
            name,
            eq.mass.len(),
            c.dag.total(),
            c.cse.total(),
            c.defs,
            c.tree.total(),
            eq.mass
                .iter()
                .flatten()
                .filter(|&&e| eq.pool.is_zero(e))
                .count(),
            c.param_only
        );
        (c.dag.total(), c.cse.total())
    };
    for n in LINKS {
        let eq =
            derive(&compile(&pendulum_cart_source(n), "pendulum_cart_n.mdl")).expect("derives");
        let (d, c) = row(&format!("pendulum_cart {n}"), &eq);
        dump_cse(&format!("pendulum_cart_{n}"), &eq);
        if n >= 4 {
            dag_pts.push((n as f64, d as f64));
            cse_pts.push((n as f64, c as f64));
        }
    }
    // n = 3, the other size of the C-to-C comparison with PyDy (bench/peers/c_core.sh).
    let eq = derive(&compile(&pendulum_cart_source(3), "pendulum_cart_n.mdl")).expect("derives");
    dump_cse("pendulum_cart_3", &eq);
    let eq = derive(&compile(&calibre3_source(), "calibre3.mdl")).expect("derives");
    row("calibre3", &eq);
    dump_cse("calibre3", &eq);
    let eq = derive(&compile(&bicycle_source(), "whipple_bicycle.mdl")).expect("derives");
    row("whipple_bicycle", &eq);
    dump_cse("whipple_bicycle", &eq);
    println!(
        "fitted exponent of the op count in n (n = 4..32): dag {:.2}, cse {:.2}",
        fitted_exponent(&dag_pts),
        fitted_exponent(&cse_pts)
    );
}

/// The passes of `kanesim equations` on one model, each timed.
#[derive(Clone, Copy, Default)]
struct Passes {
    derive: DeriveStages,
    intermediates: Duration,
    rust: Duration,
    markdown: Duration,
}

/// Runs every pass of `kanesim equations` on `model` once, timing each.
fn passes(model: &modeldsl::Model) -> Passes {
    let timed = derive_timed(model).expect("derives");
    let eq = timed.equations;
    let clock = std::time::Instant::now();
    let z = Intermediates::of(&eq);
    let intermediates = clock.elapsed();
    let options = RustOptions {
        source_file: "bench.mdl".into(),
        source_hash: 0,
    };
    let clock = std::time::Instant::now();
    black_box(emit_rust(&eq, &z, &options).expect("emits"));
    let rust = clock.elapsed();
    let clock = std::time::Instant::now();
    black_box(emit_markdown(&eq, &z, "bench.mdl"));
    let markdown = clock.elapsed();
    Passes {
        derive: timed.stages,
        intermediates,
        rust,
        markdown,
    }
}

/// The median of `runs` runs of each pass, taken pass by pass.
fn median_passes(model: &modeldsl::Model, runs: usize) -> Passes {
    let all: Vec<Passes> = (0..runs).map(|_| passes(model)).collect();
    let median = |f: &dyn Fn(&Passes) -> Duration| {
        let mut v: Vec<Duration> = all.iter().map(f).collect();
        v.sort();
        v[v.len() / 2]
    };
    Passes {
        derive: DeriveStages {
            kinematics: median(&|p| p.derive.kinematics),
            inertia: median(&|p| p.derive.inertia),
            active: median(&|p| p.derive.active),
            cancel: median(&|p| p.derive.cancel),
            rest: median(&|p| p.derive.rest),
        },
        intermediates: median(&|p| p.intermediates),
        rust: median(&|p| p.rust),
        markdown: median(&|p| p.markdown),
    }
}

/// Prints the cost of each pass (milliseconds, medians of a few runs).
fn print_passes() {
    println!("\ncost of each pass of `kanesim equations`, ms (median of 5 runs; 3 at n = 32)");
    println!(
        "{:<16} {:>10} {:>8} {:>8} {:>8} {:>6} {:>8} {:>8} {:>8} {:>8}",
        "model",
        "kinematics",
        "inertia",
        "active",
        "cancel",
        "rest",
        "derive",
        "cse",
        "rust",
        "markdown"
    );
    let ms = |d: Duration| d.as_secs_f64() * 1e3;
    let row = |name: &str, p: Passes| {
        let d = p.derive;
        println!(
            "{:<16} {:>10.2} {:>8.2} {:>8.2} {:>8.2} {:>6.2} {:>8.2} {:>8.2} {:>8.2} {:>8.2}",
            name,
            ms(d.kinematics),
            ms(d.inertia),
            ms(d.active),
            ms(d.cancel),
            ms(d.rest),
            ms(d.total()),
            ms(p.intermediates),
            ms(p.rust),
            ms(p.markdown)
        );
    };
    for n in [8, 16, 32] {
        let model = compile(&pendulum_cart_source(n), "pendulum_cart_n.mdl");
        let runs = if n >= 32 { 3 } else { 5 };
        row(&format!("pendulum_cart {n}"), median_passes(&model, runs));
    }
    let model = compile(&calibre3_source(), "calibre3.mdl");
    row("calibre3", median_passes(&model, 5));
    let model = compile(&bicycle_source(), "whipple_bicycle.mdl");
    row("whipple_bicycle", median_passes(&model, 5));
}

fn bench_derive(c: &mut Criterion) {
    print_counts();
    print_passes();
    let mut g = c.benchmark_group("derive");
    for n in LINKS {
        let model = compile(&pendulum_cart_source(n), "pendulum_cart_n.mdl");
        g.bench_with_input(BenchmarkId::new("pendulum_cart", n), &model, |b, m| {
            b.iter(|| derive(black_box(m)).expect("derives"))
        });
    }
    let model = compile(&calibre3_source(), "calibre3.mdl");
    g.bench_function("calibre3", |b| {
        b.iter(|| derive(black_box(&model)).expect("derives"))
    });
    let bicycle = compile(&bicycle_source(), "whipple_bicycle.mdl");
    g.bench_function("whipple_bicycle", |b| {
        b.iter(|| derive(black_box(&bicycle)).expect("derives"))
    });
    g.finish();

    let mut g = c.benchmark_group("derive_cse");
    let run = |m: &modeldsl::Model| {
        let mut eq = derive(m).expect("derives");
        let r = roots(&eq);
        cse(&mut eq.pool, &r, 1).defs.len()
    };
    for n in LINKS {
        let model = compile(&pendulum_cart_source(n), "pendulum_cart_n.mdl");
        g.bench_with_input(BenchmarkId::new("pendulum_cart", n), &model, |b, m| {
            b.iter(|| run(black_box(m)))
        });
    }
    g.bench_function("calibre3", |b| b.iter(|| run(black_box(&model))));
    g.bench_function("whipple_bicycle", |b| b.iter(|| run(black_box(&bicycle))));
    g.finish();
}

/// The n = 3 text must describe the same system as `models/pendulum_cart.mdl` (same
/// parameter, coordinate and speed order): M and f must print identically. Checked once
/// before timing, so the figures (and sympy's) are for that model's structure.
fn check_against_model_file() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../models/pendulum_cart.mdl");
    let file = std::fs::read_to_string(path).expect("models/pendulum_cart.mdl is readable");
    let a = derive(&compile(&file, "pendulum_cart.mdl")).expect("derives");
    let b = derive(&compile(&pendulum_cart_source(3), "pendulum_cart_n.mdl")).expect("derives");
    let name = |s: Sym| format!("{s:?}");
    let show = |eq: &Equations| -> Vec<String> {
        roots(eq)
            .iter()
            .map(|&e| text(&eq.pool, e, &name))
            .collect()
    };
    assert_eq!(
        show(&a),
        show(&b),
        "the generated 3-link text differs from models/pendulum_cart.mdl"
    );
}

fn benches(c: &mut Criterion) {
    check_against_model_file();
    bench_derive(c);
}

criterion_group! {
    name = derive_benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = benches
}
criterion_main!(derive_benches);
