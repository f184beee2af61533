//! The solve of `M u' = f` (see `BENCHMARKS.md`), four ways on the same matrices:
//!
//! * `dense_ldlt`: the dense const-generic LDLᵀ that the generated code used before the
//!   sparse plan (kept here as the reference point);
//! * `dense_runtime`: [`sim::model::solve_spd`], the same dense LDLᵀ for a size known
//!   only at run time, which the interpreted engine uses;
//! * `plan_executed`: [`sim::model::solve_planned`], the sparse plan of the matrix's
//!   pattern (`codegen::tape::SolvePlan`) executed from its op lists, as the
//!   interpreted engine does;
//! * `emitted`: the straight-line solve that codegen emits for calibre3, called as
//!   `generated::calibre3::solve` (only for calibre3: it exists per model);
//! * `nalgebra_cholesky`: nalgebra's fixed-size Cholesky (`SMatrix::cholesky` +
//!   `solve_mut`).
//!
//! Matrices: calibre3's 14×14 mass matrix at a state (48 of its 196 entries are
//! structural zeros), and dense synthetic SPD matrices of 4×4 and 14×14 (where the plan
//! has nothing to skip). Every in-place solve starts each iteration from a copy of the
//! matrix and right-hand side, which is in its timing; the emitted solve reads its
//! arguments and needs none. Before timing, all solutions are checked to satisfy
//! `M y = b` and to agree with each other.

use std::hint::black_box;
use std::time::Duration;

use codegen::tape::SolvePlan;
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use nalgebra::{SMatrix, SVector};
use sim::model::{EngineChoice, load, solve_planned, solve_spd};

/// The dense LDLᵀ the generated code emitted before the sparse plan (for comparison).
#[allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]
fn dense_ldlt<const K: usize>(m: &mut [[f64; K]; K], b: &mut [f64; K]) -> Result<(), usize> {
    for j in 0..K {
        let mut d = m[j][j];
        for k in 0..j {
            d -= m[j][k] * m[j][k] * m[k][k];
        }
        if !(d > 0.0) {
            return Err(j);
        }
        m[j][j] = d;
        for i in j + 1..K {
            let mut s = m[i][j];
            for k in 0..j {
                s -= m[i][k] * m[j][k] * m[k][k];
            }
            m[i][j] = s / d;
        }
    }
    for i in 0..K {
        for k in 0..i {
            b[i] -= m[i][k] * b[k];
        }
    }
    for i in 0..K {
        b[i] /= m[i][i];
    }
    for i in (0..K).rev() {
        for k in i + 1..K {
            b[i] -= m[k][i] * b[k];
        }
    }
    Ok(())
}

/// nalgebra's fixed-size Cholesky on the same data (symmetric, so row/column order is moot).
fn solve_nalgebra<const K: usize>(m: &[[f64; K]; K], b: &[f64; K]) -> Option<SVector<f64, K>> {
    let a = SMatrix::<f64, K, K>::from(*m);
    let mut y = SVector::<f64, K>::from(*b);
    a.cholesky().map(|c| {
        c.solve_mut(&mut y);
        y
    })
}

/// The plan executed on a row-major copy of `m`.
fn solve_plan<const K: usize>(plan: &SolvePlan, m: &[[f64; K]; K], b: &[f64; K]) -> [f64; K] {
    let mut f: Vec<f64> = m.iter().flatten().copied().collect();
    let mut y = *b;
    solve_planned(plan, &mut f, &mut y).expect("SPD");
    y
}

/// A fixed symmetric positive definite matrix `B Bᵀ + K I` and a right-hand side.
fn synthetic<const K: usize>() -> ([[f64; K]; K], [f64; K]) {
    let bm = |i: usize, j: usize| ((i * 7 + j * 3 + 1) as f64 * 0.37).sin();
    let mut m = [[0.0; K]; K];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, e) in row.iter_mut().enumerate() {
            *e = (0..K).map(|k| bm(i, k) * bm(j, k)).sum::<f64>()
                + if i == j { K as f64 } else { 0.0 };
        }
    }
    let b = std::array::from_fn(|i| 1.0 + 0.5 * i as f64);
    (m, b)
}

/// calibre3's mass matrix and forcing at its initial state moved by a small offset, and
/// the plan of its derived mass matrix (as the emitter computes it).
fn calibre3() -> ([[f64; 14]; 14], [f64; 14], SolvePlan) {
    sim::model::install_compiled(generated::REGISTRY);
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../models/calibre3.mdl");
    let src = std::fs::read_to_string(path).expect("models/calibre3.mdl is readable");
    let eq = codegen::generate(&src, "models/calibre3.mdl")
        .expect("calibre3 generates")
        .equations;
    let plan = SolvePlan::of(&eq);
    let mut model =
        load(std::path::Path::new(path), EngineChoice::Generated).expect("calibre3 loads");
    let n = model.n_speeds();
    assert_eq!(n, 14, "calibre3 has 14 speeds");
    let x: Vec<f64> = model
        .values()
        .initial
        .iter()
        .enumerate()
        .map(|(i, v)| v + 0.05 * (1.7 * i as f64 + 0.3).sin())
        .collect();
    let (mut qdot, mut mass, mut forcing) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n]);
    model
        .terms(0.123, &x, &mut qdot, &mut mass, &mut forcing)
        .expect("calibre3 terms");
    let m = std::array::from_fn(|i| std::array::from_fn(|j| mass[i * n + j]));
    let b = std::array::from_fn(|i| forcing[i]);
    (m, b, plan)
}

/// `y` satisfies `M y = b` to 1e-12 of the size of the terms of each row and agrees with
/// `reference` to 1e-8 of its largest component.
fn check<const K: usize>(
    what: &str,
    m: &[[f64; K]; K],
    b: &[f64; K],
    y: &[f64],
    reference: &[f64],
) {
    let y_max = reference.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    for i in 0..K {
        let r: f64 = (0..K).map(|j| m[i][j] * y[j]).sum::<f64>() - b[i];
        let size: f64 = (0..K).map(|j| (m[i][j] * y[j]).abs()).sum::<f64>() + b[i].abs();
        assert!(
            r.abs() <= 1e-12 * size,
            "{what}: residual {r} in row {i} ({K}×{K})"
        );
        assert!(
            (y[i] - reference[i]).abs() <= 1e-8 * y_max,
            "{what} differs from nalgebra's Cholesky ({K}×{K})"
        );
    }
}

/// The signature of a generated module's `solve`.
type EmittedSolve<const K: usize> =
    fn(&[[f64; K]; K], &[f64; K]) -> Result<[f64; K], generated::calibre3::SingularMass>;

/// Benchmarks the dense LDLᵀ, the executed plan, nalgebra and, if given, the emitted
/// solve, after checking them.
fn group<const K: usize>(
    c: &mut Criterion,
    label: &str,
    m: [[f64; K]; K],
    b: [f64; K],
    plan: &SolvePlan,
    emitted: Option<EmittedSolve<K>>,
) {
    let reference = solve_nalgebra(&m, &b).expect("SPD");
    let (mut f, mut y) = (m, b);
    dense_ldlt(&mut f, &mut y).expect("SPD");
    check("dense LDLᵀ", &m, &b, &y, reference.as_slice());
    let mut f: Vec<f64> = m.iter().flatten().copied().collect();
    let mut y = b;
    solve_spd(K, &mut f, &mut y).expect("SPD");
    check(
        "dense LDLᵀ (run-time size)",
        &m,
        &b,
        &y,
        reference.as_slice(),
    );
    let y = solve_plan(plan, &m, &b);
    check("the executed plan", &m, &b, &y, reference.as_slice());
    if let Some(solve) = emitted {
        let y = solve(&m, &b).expect("SPD");
        check("the emitted solve", &m, &b, &y, reference.as_slice());
    }

    let mut g = c.benchmark_group("solve");
    g.bench_function(BenchmarkId::new("dense_ldlt", label), |bch| {
        bch.iter(|| {
            let (mut f, mut y) = (*black_box(&m), *black_box(&b));
            dense_ldlt(&mut f, &mut y).map(|()| y)
        })
    });
    let mut f = vec![0.0; K * K];
    g.bench_function(BenchmarkId::new("dense_runtime", label), |bch| {
        bch.iter(|| {
            for (dst, row) in f.chunks_exact_mut(K).zip(black_box(&m)) {
                dst.copy_from_slice(row);
            }
            let mut y = *black_box(&b);
            solve_spd(K, &mut f, &mut y).map(|()| y)
        })
    });
    g.bench_function(BenchmarkId::new("plan_executed", label), |bch| {
        bch.iter(|| {
            for (dst, row) in f.chunks_exact_mut(K).zip(black_box(&m)) {
                dst.copy_from_slice(row);
            }
            let mut y = *black_box(&b);
            solve_planned(plan, &mut f, &mut y).map(|()| y)
        })
    });
    if let Some(solve) = emitted {
        g.bench_function(BenchmarkId::new("emitted", label), |bch| {
            bch.iter(|| solve(black_box(&m), black_box(&b)))
        });
    }
    g.bench_function(BenchmarkId::new("nalgebra_cholesky", label), |bch| {
        bch.iter(|| solve_nalgebra(black_box(&m), black_box(&b)))
    });
    g.finish();
}

fn bench_solve(c: &mut Criterion) {
    let (m, b, plan) = calibre3();
    assert_eq!(plan.n(), generated::calibre3::N_SPEEDS);
    group(
        c,
        "14x14_calibre3",
        m,
        b,
        &plan,
        Some(generated::calibre3::solve),
    );
    let dense = SolvePlan::from_pattern(4, &|_, _| true);
    let (m, b) = synthetic::<4>();
    group(c, "4x4_dense", m, b, &dense, None);
    let dense = SolvePlan::from_pattern(14, &|_, _| true);
    let (m, b) = synthetic::<14>();
    group(c, "14x14_dense", m, b, &dense, None);
}

criterion_group! {
    name = solve_benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    targets = bench_solve
}
criterion_main!(solve_benches);
