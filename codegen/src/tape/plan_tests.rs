//! Tests of [`SolvePlan`] against a dense LDLᵀ, on random sparse matrices (fixed seeds)
//! and on patterns whose fill and cost are known: arrowheads, dense, tridiagonal, blocks.
// Index loops read like the matrix algebra; `!(d > 0.0)` is the NaN-catching pivot test
// of the emitted code.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use super::*;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Executes `plan` with dense scratch storage: `u'` for `m u' = b`, or `Err(k)`.
fn run(plan: &SolvePlan, m: &[Vec<f64>], b: &[f64]) -> Result<Vec<f64>, usize> {
    let n = plan.n();
    let (mut u, mut l) = (vec![vec![0.0; n]; n], vec![vec![0.0; n]; n]);
    let mut inv_d = vec![0.0; n];
    for op in plan.factor() {
        match op {
            FactorOp::OffDiagonal {
                row,
                col,
                from_mass,
                terms,
            } => {
                let mut s = if *from_mass { m[*row][*col] } else { 0.0 };
                for &k in terms {
                    s -= u[*row][k] * l[*col][k];
                }
                u[*row][*col] = s;
                l[*row][*col] = s * inv_d[*col];
            }
            FactorOp::Pivot {
                row,
                from_mass,
                terms,
            } => {
                let mut d = if *from_mass { m[*row][*row] } else { 0.0 };
                for &k in terms {
                    d -= u[*row][k] * l[*row][k];
                }
                if !(d > 0.0) {
                    return Err(*row);
                }
                inv_d[*row] = 1.0 / d;
            }
        }
    }
    let mut w = b.to_vec();
    for st in plan.forward() {
        for &k in &st.terms {
            w[st.target] -= l[st.target][k] * w[k];
        }
    }
    for a in 0..n {
        w[a] *= inv_d[a];
    }
    for st in plan.backward() {
        for &k in &st.terms {
            w[st.target] -= l[k][st.target] * w[k];
        }
    }
    Ok(w)
}

/// Dense LDLᵀ in natural order: the factor (L below the diagonal, D on it), the
/// solution, and the number of products it subtracts in the factorisation.
fn dense(m: &[Vec<f64>], b: &[f64]) -> (Result<Vec<f64>, usize>, Vec<Vec<f64>>, usize) {
    let n = m.len();
    let mut a = m.to_vec();
    let mut products = 0;
    for j in 0..n {
        let mut d = a[j][j];
        for k in 0..j {
            d -= a[j][k] * a[j][k] * a[k][k];
            products += 1;
        }
        if !(d > 0.0) {
            return (Err(j), a, products);
        }
        a[j][j] = d;
        for i in j + 1..n {
            let mut s = a[i][j];
            for k in 0..j {
                s -= a[i][k] * a[j][k] * a[k][k];
                products += 1;
            }
            a[i][j] = s / d;
        }
    }
    let mut y = b.to_vec();
    for i in 0..n {
        for k in 0..i {
            y[i] -= a[i][k] * y[k];
        }
    }
    for i in 0..n {
        y[i] /= a[i][i];
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            y[i] -= a[k][i] * y[k];
        }
    }
    (Ok(y), a, products)
}

/// A random symmetric pattern (diagonal set) with off-diagonal density `p`.
fn random_pattern(rng: &mut ChaCha8Rng, n: usize, p: f64) -> Vec<Vec<bool>> {
    let mut s = vec![vec![false; n]; n];
    for r in 0..n {
        s[r][r] = true;
        for c in 0..r {
            let nz = rng.random_bool(p);
            s[r][c] = nz;
            s[c][r] = nz;
        }
    }
    s
}

/// Random values on `pattern`, symmetric; diagonally dominant (so SPD) if `spd`.
fn random_matrix(rng: &mut ChaCha8Rng, pattern: &[Vec<bool>], spd: bool) -> Vec<Vec<f64>> {
    let n = pattern.len();
    let mut m = vec![vec![0.0f64; n]; n];
    for r in 0..n {
        for c in 0..r {
            if pattern[r][c] {
                let v = rng.random_range(-1.0..1.0);
                m[r][c] = v;
                m[c][r] = v;
            }
        }
    }
    for r in 0..n {
        let off: f64 = (0..n).filter(|&c| c != r).map(|c| m[r][c].abs()).sum();
        m[r][r] = if spd {
            off + rng.random_range(0.1..1.0)
        } else {
            rng.random_range(0.2..2.0)
        };
    }
    m
}

fn plan_of(pattern: &[Vec<bool>]) -> SolvePlan {
    SolvePlan::from_pattern(pattern.len(), &|r, c| pattern[r][c])
}

#[test]
fn matches_dense_ldlt_on_random_sparse_spd_matrices() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0001);
    for trial in 0..200 {
        let n = rng.random_range(1..16);
        let density = rng.random_range(0.0..0.6);
        let pattern = random_pattern(&mut rng, n, density);
        let m = random_matrix(&mut rng, &pattern, true);
        let b: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
        let plan = plan_of(&pattern);
        let x = run(&plan, &m, &b).expect("SPD");
        let y = dense(&m, &b).0.expect("SPD");
        let scale = y.iter().fold(0.0f64, |a, v| a.max(v.abs()));
        for i in 0..n {
            assert!(
                (x[i] - y[i]).abs() <= 1e-12 * scale,
                "trial {trial}: component {i}: plan {} vs dense {}",
                x[i],
                y[i]
            );
            let r: f64 = (0..n).map(|j| m[i][j] * x[j]).sum::<f64>() - b[i];
            assert!(
                r.abs() <= 1e-12 * (1.0 + b[i].abs()),
                "trial {trial}: residual {r}"
            );
        }
    }
}

#[test]
fn symbolic_factor_is_the_numeric_factor_pattern() {
    // The dense LDLᵀ of the reordered matrix: exact zeros exactly off the plan's pattern.
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0002);
    for _ in 0..100 {
        let n = rng.random_range(2..14);
        let pattern = random_pattern(&mut rng, n, 0.3);
        let m = random_matrix(&mut rng, &pattern, true);
        let plan = plan_of(&pattern);
        let ord = plan.order();
        let pm: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| m[ord[i]][ord[j]]).collect())
            .collect();
        let (res, f, _) = dense(&pm, &vec![0.0; n]);
        assert!(res.is_ok());
        let mut fill = 0;
        for i in 0..n {
            for j in 0..i {
                let structural = plan.factor_nonzero(ord[i], ord[j]);
                assert_eq!(structural, f[i][j] != 0.0, "L({i},{j}) of {n}×{n}");
                fill += usize::from(structural && !pattern[ord[i]][ord[j]]);
            }
        }
        assert_eq!(fill, plan.fill());
    }
}

/// True if the principal submatrix of `m` on `rows` is positive definite (Cholesky).
fn positive_definite(m: &[Vec<f64>], rows: &[usize]) -> bool {
    let sub: Vec<Vec<f64>> = rows
        .iter()
        .map(|&r| rows.iter().map(|&c| m[r][c]).collect())
        .collect();
    dense(&sub, &vec![0.0; rows.len()]).0.is_ok()
}

#[test]
fn pivot_error_is_the_first_speed_whose_principal_submatrix_is_not_definite() {
    let mut rng = ChaCha8Rng::seed_from_u64(0x5eed_0003);
    let (mut failures, mut successes) = (0, 0);
    for _ in 0..300 {
        let n = rng.random_range(1..10);
        let pattern = random_pattern(&mut rng, n, 0.4);
        let m = random_matrix(&mut rng, &pattern, false);
        let plan = plan_of(&pattern);
        let ord = plan.order();
        let expected = (0..n)
            .find(|&i| !positive_definite(&m, &ord[..=i]))
            .map(|i| ord[i]);
        match run(&plan, &m, &vec![1.0; n]) {
            Err(k) => {
                assert_eq!(Some(k), expected);
                failures += 1;
            }
            Ok(_) => {
                assert_eq!(expected, None);
                successes += 1;
            }
        }
        // With the identity order the index is the dense LDLᵀ's.
        let ident: Vec<usize> = (0..n).collect();
        let natural = SolvePlan::with_order(n, &|r, c| pattern[r][c], &ident).unwrap();
        assert_eq!(
            run(&natural, &m, &vec![1.0; n]).err(),
            dense(&m, &vec![1.0; n]).0.err()
        );
    }
    assert!(failures > 30 && successes > 30, "{failures} / {successes}");
}

#[test]
fn nan_and_zero_pivots_are_errors() {
    // A structurally zero diagonal entry is a zero pivot, whatever `m` holds there.
    let empty = SolvePlan::from_pattern(2, &|_, _| false);
    assert_eq!(
        run(&empty, &[vec![1.0, 0.0], vec![0.0, 1.0]], &[1.0; 2]),
        Err(0)
    );
    let plan = SolvePlan::from_pattern(3, &|r, c| r == c);
    assert_eq!(plan.order(), &[0, 1, 2]);
    let mut m = vec![vec![2.0, 0.0, 0.0], vec![0.0, f64::NAN, 0.0], vec![0.0; 3]];
    m[2][2] = 1.0;
    assert_eq!(run(&plan, &m, &[1.0; 3]), Err(1));
    m[1][1] = 3.0;
    m[2][2] = 0.0;
    assert_eq!(run(&plan, &m, &[1.0; 3]), Err(2));
    m[2][2] = 4.0;
    assert_eq!(run(&plan, &m, &[2.0, 3.0, 2.0]), Ok(vec![1.0, 1.0, 0.5]));
}

#[test]
fn arrowhead_patterns_have_no_fill_in_minimum_degree_order() {
    // Leaves go first; once one leaf is left, it and the hub tie.
    for n in 2..12 {
        for hub in [0, n / 2, n - 1] {
            let arrow = |r: usize, c: usize| r == c || r == hub || c == hub;
            let plan = SolvePlan::from_pattern(n, &arrow);
            assert_eq!(plan.fill(), 0, "n = {n}, hub = {hub}");
            assert!(plan.order()[n - 2..].contains(&hub), "n = {n}");
            // The hub first fills the whole factor: (n-1)(n-2)/2 entries.
            let mut first: Vec<usize> = vec![hub];
            first.extend((0..n).filter(|&k| k != hub));
            let bad = SolvePlan::with_order(n, &arrow, &first).unwrap();
            assert_eq!(bad.fill(), (n - 1) * (n - 2) / 2);
            // Fill-free: n - 1 entries of L, which take no products; the hub's pivot
            // subtracts n - 1.
            let c = plan.op_count();
            assert_eq!(c.factor_entries, n - 1);
            assert_eq!(c.factor_terms, n - 1);
        }
    }
}

#[test]
fn dense_patterns_cost_what_the_dense_ldlt_costs() {
    for n in 1..16 {
        let plan = SolvePlan::from_pattern(n, &|_, _| true);
        assert_eq!(plan.order(), (0..n).collect::<Vec<_>>().as_slice());
        assert_eq!(plan.fill(), 0);
        let c = plan.op_count();
        let eye: Vec<Vec<f64>> = (0..n)
            .map(|i| (0..n).map(|j| f64::from(u8::from(i == j))).collect())
            .collect();
        let (_, _, dense_products) = dense(&eye, &vec![0.0; n]);
        assert_eq!(c.factor_terms, dense_products);
        assert_eq!(c.factor_terms, (n - 1) * n * (n + 1) / 6);
        assert_eq!(c.factor_entries, n * (n - 1) / 2);
        assert_eq!(c.forward_terms, n * (n - 1) / 2);
        assert_eq!(c.backward_terms, n * (n - 1) / 2);
        assert_eq!(c.pivots, n);
    }
}

#[test]
fn tridiagonal_and_block_patterns() {
    // A path graph has no fill in minimum-degree order (an end is always of degree 1).
    let tri = |r: usize, c: usize| r.abs_diff(c) <= 1;
    let plan = SolvePlan::from_pattern(9, &tri);
    assert_eq!(plan.fill(), 0);
    assert_eq!(plan.order()[0], 0);
    // Two decoupled 2×2 blocks: nothing couples them in the factor.
    let blocks = |r: usize, c: usize| r / 2 == c / 2;
    let plan = SolvePlan::from_pattern(4, &blocks);
    assert!(!plan.factor_nonzero(0, 2) && !plan.factor_nonzero(1, 3));
    assert!(plan.factor_nonzero(0, 1) && plan.factor_nonzero(2, 3));
}

#[test]
fn orders_that_are_not_permutations_are_refused() {
    let all = |_: usize, _: usize| true;
    assert!(SolvePlan::with_order(3, &all, &[0, 1]).is_err());
    assert!(SolvePlan::with_order(3, &all, &[0, 1, 1]).is_err());
    assert!(SolvePlan::with_order(3, &all, &[0, 1, 3]).is_err());
    assert!(SolvePlan::with_order(3, &all, &[2, 0, 1]).is_ok());
}
