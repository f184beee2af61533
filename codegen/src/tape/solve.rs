//! Solving `M y = b` for the symmetric positive definite mass matrix: dense
//! ([`solve_spd`]) or by the sparse plan of the matrix's pattern ([`solve_planned`]).

use super::{FactorOp, SolvePlan};

/// Solves `m y = b` in place by an LDLᵀ factorisation of the row-major `n × n` matrix `m`
/// (overwritten by the factors); `b` becomes `y`. `Err(k)` if pivot `k` is not positive,
/// which for a mass matrix means the model is singular at this state.
pub fn solve_spd(n: usize, m: &mut [f64], b: &mut [f64]) -> Result<(), usize> {
    for j in 0..n {
        let mut d = m[j * n + j];
        for k in 0..j {
            d -= m[j * n + k] * m[j * n + k] * m[k * n + k];
        }
        if d.is_nan() || d <= 0.0 {
            return Err(j);
        }
        m[j * n + j] = d;
        for i in j + 1..n {
            let mut s = m[i * n + j];
            for k in 0..j {
                s -= m[i * n + k] * m[j * n + k] * m[k * n + k];
            }
            m[i * n + j] = s / d;
        }
    }
    for i in 0..n {
        for k in 0..i {
            b[i] -= m[i * n + k] * b[k];
        }
    }
    for i in 0..n {
        b[i] /= m[i * n + i];
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            b[i] -= m[k * n + i] * b[k];
        }
    }
    Ok(())
}

/// Solves `m y = b` in place by the sparse LDLᵀ factorisation of `plan` (the plan of the
/// pattern of the row-major `n × n` matrix `m`, `n = plan.n()`); `b` becomes `y`.
///
/// Only the entries of `m` that the plan reads are used (structural zeros are skipped),
/// and `m` is overwritten: for a factor entry `L_ab` (`b` eliminated before `a`),
/// `m[a][b]` holds `L_ab d_b` and `m[b][a]` holds `L_ab`; `m[a][a]` holds `1 / d_a`.
/// `Err(k)` if the pivot of speed `k` is not positive (see [`SolvePlan`] for what that
/// says about `m`), `Err(usize::MAX)` if the sizes of `m` or `b` do not match the plan.
pub fn solve_planned(plan: &SolvePlan, m: &mut [f64], b: &mut [f64]) -> Result<(), usize> {
    let n = plan.n();
    if m.len() != n * n || b.len() != n {
        return Err(usize::MAX);
    }
    for op in plan.factor() {
        match op {
            FactorOp::OffDiagonal {
                row,
                col,
                from_mass,
                terms,
            } => {
                let (a, c) = (*row, *col);
                let mut s = if *from_mass { m[a * n + c] } else { 0.0 };
                for &k in terms {
                    s -= m[a * n + k] * m[k * n + c];
                }
                m[a * n + c] = s;
                m[c * n + a] = s * m[c * n + c];
            }
            FactorOp::Pivot {
                row,
                from_mass,
                terms,
            } => {
                let a = *row;
                let mut d = if *from_mass { m[a * n + a] } else { 0.0 };
                for &k in terms {
                    d -= m[a * n + k] * m[k * n + a];
                }
                if d.is_nan() || d <= 0.0 {
                    return Err(a);
                }
                m[a * n + a] = 1.0 / d;
            }
        }
    }
    for st in plan.forward() {
        let a = st.target;
        for &k in &st.terms {
            b[a] -= m[k * n + a] * b[k];
        }
    }
    for &a in plan.order() {
        b[a] *= m[a * n + a];
    }
    for st in plan.backward() {
        let a = st.target;
        for &k in &st.terms {
            b[a] -= m[a * n + k] * b[k];
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// A random symmetric matrix on a random pattern of density `p`: diagonally dominant
    /// (so positive definite) if `spd`, else with diagonal entries in (0.2, 2).
    fn random(rng: &mut ChaCha8Rng, n: usize, p: f64, spd: bool) -> Vec<f64> {
        let mut m = vec![0.0f64; n * n];
        for r in 0..n {
            for c in 0..r {
                if rng.random_bool(p) {
                    let v = rng.random_range(-1.0..1.0);
                    m[r * n + c] = v;
                    m[c * n + r] = v;
                }
            }
        }
        for r in 0..n {
            let off: f64 = (0..n).filter(|&c| c != r).map(|c| m[r * n + c].abs()).sum();
            m[r * n + r] = if spd {
                off + rng.random_range(0.1..1.0)
            } else {
                rng.random_range(0.2..2.0)
            };
        }
        m
    }

    #[test]
    fn planned_matches_dense_on_random_sparse_matrices() {
        let mut rng = ChaCha8Rng::seed_from_u64(0x501e_0001);
        for trial in 0..200 {
            let n = rng.random_range(1..16);
            let density = rng.random_range(0.0..0.6);
            let m = random(&mut rng, n, density, true);
            let plan = SolvePlan::from_pattern(n, &|r, c| m[r * n + c] != 0.0);
            let b: Vec<f64> = (0..n).map(|_| rng.random_range(-2.0..2.0)).collect();
            let (mut m1, mut y1) = (m.clone(), b.clone());
            solve_spd(n, &mut m1, &mut y1).unwrap();
            let (mut m2, mut y2) = (m.clone(), b.clone());
            solve_planned(&plan, &mut m2, &mut y2).unwrap();
            let scale = y1.iter().fold(0.0f64, |a, v| a.max(v.abs()));
            for i in 0..n {
                assert!(
                    (y1[i] - y2[i]).abs() <= 1e-12 * scale,
                    "trial {trial}, component {i}: dense {} vs planned {}",
                    y1[i],
                    y2[i]
                );
            }
        }
    }

    #[test]
    fn planned_reads_no_structural_zero() {
        // Garbage where the pattern has zeros must not change the solution.
        let mut rng = ChaCha8Rng::seed_from_u64(0x501e_0002);
        let n = 9;
        let m = random(&mut rng, n, 0.3, true);
        let plan = SolvePlan::from_pattern(n, &|r, c| m[r * n + c] != 0.0);
        let b: Vec<f64> = (0..n).map(|i| 1.0 + i as f64).collect();
        let (mut clean, mut y1) = (m.clone(), b.clone());
        solve_planned(&plan, &mut clean, &mut y1).unwrap();
        let mut dirty: Vec<f64> = m
            .iter()
            .map(|&v| if v == 0.0 { f64::NAN } else { v })
            .collect();
        let mut y2 = b.clone();
        solve_planned(&plan, &mut dirty, &mut y2).unwrap();
        assert_eq!(y1, y2);
    }

    #[test]
    fn planned_pivot_errors_match_dense_in_natural_order() {
        let mut rng = ChaCha8Rng::seed_from_u64(0x501e_0003);
        let mut failures = 0;
        for _ in 0..200 {
            let n = rng.random_range(1..10);
            let m = random(&mut rng, n, 0.5, false);
            let ident: Vec<usize> = (0..n).collect();
            let plan = SolvePlan::with_order(n, &|r, c| m[r * n + c] != 0.0, &ident).unwrap();
            let (mut m1, mut y1) = (m.clone(), vec![1.0; n]);
            let (mut m2, mut y2) = (m.clone(), vec![1.0; n]);
            let dense = solve_spd(n, &mut m1, &mut y1);
            assert_eq!(dense.err(), solve_planned(&plan, &mut m2, &mut y2).err());
            failures += usize::from(dense.is_err());
        }
        assert!(failures > 20, "{failures} failures");
    }

    #[test]
    fn planned_refuses_mismatched_sizes() {
        let plan = SolvePlan::from_pattern(2, &|_, _| true);
        let mut m = vec![4.0, 2.0, 2.0, 3.0];
        assert_eq!(solve_planned(&plan, &mut m, &mut [1.0]), Err(usize::MAX));
        assert_eq!(
            solve_planned(&plan, &mut m[..3], &mut [1.0, 1.0]),
            Err(usize::MAX)
        );
        // M = [[4, 2], [2, 3]], y = [1, -2] → b = [0, -4].
        let mut b = [0.0, -4.0];
        solve_planned(&plan, &mut m, &mut b).unwrap();
        assert!((b[0] - 1.0).abs() < 1e-15 && (b[1] + 2.0).abs() < 1e-15);
    }

    #[test]
    fn solves_a_known_system() {
        // M = [[4, 2], [2, 3]], y = [1, -2] → b = [0, -4].
        let mut m = vec![4.0, 2.0, 2.0, 3.0];
        let mut b = vec![0.0, -4.0];
        solve_spd(2, &mut m, &mut b).unwrap();
        assert!((b[0] - 1.0).abs() < 1e-15 && (b[1] + 2.0).abs() < 1e-15);
    }

    #[test]
    fn reports_a_singular_matrix() {
        let mut m = vec![1.0, 1.0, 1.0, 1.0];
        let mut b = vec![1.0, 1.0];
        assert_eq!(solve_spd(2, &mut m, &mut b), Err(1));
    }
}
