//! Eigenvalues and eigenvectors of a general real matrix.
//!
//! nalgebra 0.35 gives the eigenvalues of a non-symmetric matrix (real Schur form,
//! `Schur::complex_eigenvalues`) but not its eigenvectors, and does not balance the matrix
//! first. So: the matrix is balanced (Parlett & Reinsch, *Numer. Math.* 13, 1969: a
//! diagonal similarity by powers of two that evens out row and column norms, which leaves
//! the eigenvalues unchanged and makes them far less sensitive to rounding in matrices
//! whose entries span many decades, as a rotor model's do), the eigenvalues that single
//! rows and columns isolate are read off the diagonal (the permutation step of LAPACK's
//! balancing: an ignorable coordinate's zero), the others come from the Schur form of the
//! rest of the balanced matrix, and each eigenvector from inverse iteration on
//! `(A − σ I)` in complex arithmetic with `σ` a hair away from the eigenvalue (Wilkinson,
//! *The Algebraic Eigenvalue Problem*, §9.48).

use nalgebra::{Complex, DMatrix, DVector, Schur};

/// The eigen-decomposition of a real square matrix.
#[derive(Clone, Debug)]
pub struct Eigen {
    /// The eigenvalues (complex pairs appear as conjugates).
    pub values: Vec<Complex<f64>>,
    /// The unit-norm eigenvector of each eigenvalue (same order).
    pub vectors: Vec<DVector<Complex<f64>>>,
}

/// Balances `a` in place; returns the diagonal scaling `d` with `a_bal = D⁻¹ a D`.
fn balance(a: &mut DMatrix<f64>) -> Vec<f64> {
    let n = a.nrows();
    let mut d = vec![1.0; n];
    let radix = 2.0f64;
    let sqrdx = radix * radix;
    for _sweep in 0..200 {
        let mut converged = true;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += a[(j, i)].abs();
                    r += a[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            while c < r / radix {
                f *= radix;
                c *= sqrdx;
            }
            while c > r * radix {
                f /= radix;
                c /= sqrdx;
            }
            if (c + r) / f < 0.95 * s {
                converged = false;
                d[i] *= f;
                for j in 0..n {
                    a[(i, j)] /= f;
                    a[(j, i)] *= f;
                }
            }
        }
        if converged {
            break;
        }
    }
    d
}

/// Eigenvalues and eigenvectors of the square matrix `a`.
pub fn eigen(a: &DMatrix<f64>) -> Result<Eigen, super::LinearError> {
    let n = a.nrows();
    if a.ncols() != n {
        return Err(super::LinearError::NotSquare);
    }
    if a.iter().any(|v| !v.is_finite()) {
        return Err(super::LinearError::NonFiniteMatrix);
    }
    if n == 0 {
        return Ok(Eigen {
            values: Vec::new(),
            vectors: Vec::new(),
        });
    }
    let mut bal = a.clone();
    let d = balance(&mut bal);
    let values = eigenvalues(&bal).ok_or(super::LinearError::NoSchur)?;
    let scale = bal
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(f64::MIN_POSITIVE);
    let ac = bal.map(|v| Complex::new(v, 0.0));
    let mut vectors = Vec::with_capacity(n);
    for (k, &lambda) in values.iter().enumerate() {
        let delta = 1e-10 * scale.max(lambda.norm());
        let sigma = lambda + Complex::new(delta, 0.5 * delta);
        let mut shifted = ac.clone();
        for i in 0..n {
            shifted[(i, i)] -= sigma;
        }
        let lu = shifted.lu();
        // A start vector no eigenvector is orthogonal to in practice.
        let mut v = DVector::from_fn(n, |i, _| {
            Complex::new(1.0 + 0.1 * ((i * 7 + k) % 5) as f64, 0.05 * (i % 3) as f64)
        });
        for _ in 0..3 {
            let Some(y) = lu.solve(&v) else { break };
            let norm = y.norm();
            if !(norm.is_finite() && norm > 0.0) {
                break;
            }
            v = y / Complex::new(norm, 0.0);
        }
        // Undo the balancing: eigenvector of A is D v.
        let mut w = DVector::from_fn(n, |i, _| v[i] * d[i]);
        let norm = w.norm();
        if norm > 0.0 {
            w /= Complex::new(norm, 0.0);
        }
        vectors.push(w);
    }
    Ok(Eigen { values, vectors })
}

/// The eigenvalues of the balanced matrix `bal`: those that rows and columns with no
/// other entry isolate, then those of the Schur form of the rest; `None` when the QR
/// iteration does not converge.
fn eigenvalues(bal: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    let scale = bal.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    // Exact zeros first; then entries at rounding level of the largest, the residue of a
    // cancellation (a steady motion's coupling of an ignorable coordinate) that can stall
    // the iteration on a defective zero eigenvalue.
    [0.0, 8.0 * f64::EPSILON * scale]
        .iter()
        .find_map(|&negligible| {
            let (mut values, core) = isolate(bal, negligible);
            let sub = DMatrix::from_fn(core.len(), core.len(), |i, j| bal[(core[i], core[j])]);
            values.extend(schur_eigenvalues(&sub)?);
            Some(values)
        })
}

/// The eigenvalues the permutation step of balancing isolates (LAPACK's `gebal`): a
/// row, or a column, whose entries off the diagonal among the states still in play are
/// negligible (at most `negligible` in size) makes its diagonal entry an eigenvalue and
/// leaves the play. Returns them and the states left, whose submatrix has the others.
fn isolate(a: &DMatrix<f64>, negligible: f64) -> (Vec<Complex<f64>>, Vec<usize>) {
    let mut active: Vec<usize> = (0..a.nrows()).collect();
    let mut values = Vec::new();
    loop {
        let alone = |i: usize, entry: &dyn Fn(usize) -> f64| {
            active
                .iter()
                .all(|&j| j == i || entry(j).abs() <= negligible)
        };
        let found = active
            .iter()
            .position(|&i| alone(i, &|j| a[(i, j)]) || alone(i, &|j| a[(j, i)]));
        let Some(k) = found else { break };
        let i = active.remove(k);
        values.push(Complex::new(a[(i, i)], 0.0));
    }
    (values, active)
}

/// The eigenvalues of `a` from its real Schur form. nalgebra's QR iteration can stall at
/// a subdiagonal a few ulps above its threshold (matrices with many equal eigenvalues,
/// like a monodromy matrix full of 1s); it is retried with a looser one, which still
/// locates the eigenvalues to far better than 1e-8 (1e-10 relative: a central-difference
/// monodromy of a free vehicle needs it).
fn schur_eigenvalues(a: &DMatrix<f64>) -> Option<Vec<Complex<f64>>> {
    if a.nrows() == 0 {
        return Some(Vec::new());
    }
    let schur = [f64::EPSILON, 1e-14, 1e-12, 1e-10]
        .iter()
        .find_map(|&eps| Schur::try_new(a.clone(), eps, 20_000))?;
    Some(schur.complex_eigenvalues().iter().copied().collect())
}

/// A basis of the null space of `a` (singular values up to `rel_tol` times the largest),
/// brought to reduced row echelon form with column pivoting, so each vector has a 1 on a
/// state of its own and 0 on the others' (a rigid motion reads "this state moves").
pub fn null_space(a: &DMatrix<f64>, rel_tol: f64) -> Vec<DVector<f64>> {
    let n = a.ncols();
    if n == 0 {
        return Vec::new();
    }
    let svd = a.clone().svd(false, true);
    let Some(vt) = svd.v_t else { return Vec::new() };
    let smax = svd.singular_values.iter().fold(0.0f64, |m, &v| m.max(v));
    // Rows of vt with (near-)zero singular values; vt has min(rows, cols) rows, the
    // remaining directions (when a is wide) are null too, but A is square here.
    let mut basis: Vec<Vec<f64>> = (0..vt.nrows())
        .filter(|&k| svd.singular_values[k] <= rel_tol * smax.max(f64::MIN_POSITIVE))
        .map(|k| vt.row(k).iter().copied().collect())
        .collect();
    // Reduced row echelon form (Gauss-Jordan with partial pivoting over columns).
    let mut col = 0;
    for r in 0..basis.len() {
        let mut pivot = None;
        while col < n && pivot.is_none() {
            let (best, val) = (r..basis.len())
                .map(|i| (i, basis[i][col].abs()))
                .fold((r, 0.0), |m, x| if x.1 > m.1 { x } else { m });
            if val > 1e-8 {
                pivot = Some(best);
            } else {
                col += 1;
            }
        }
        let Some(pr) = pivot else { break };
        basis.swap(r, pr);
        let pv = basis[r][col];
        for v in basis[r].iter_mut() {
            *v /= pv;
        }
        let pivot_row = basis[r].clone();
        for (i, row) in basis.iter_mut().enumerate() {
            let f = row[col];
            if i != r && f != 0.0 {
                for (x, p) in row.iter_mut().zip(&pivot_row) {
                    *x -= f * p;
                }
            }
        }
        col += 1;
    }
    basis
        .into_iter()
        .map(|b| {
            let v = DVector::from_vec(b);
            let norm = v.norm();
            if norm > 0.0 { v / norm } else { v }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_steady_turnings_matrix_with_rounding_level_couplings_has_its_eigenvalues() {
        // The minimal linear model of the rolling disc turning steadily (lean 0.3 rad,
        // heading rate 2 rad/s): three zero columns (x, y, the spin angle) and the
        // heading's column zero but for rounding. The QR iteration alone stalled on it.
        let mut a = DMatrix::zeros(8, 8);
        for (i, j, v) in [
            (0, 3, -5.551115123125783e-17),
            (0, 7, 0.3),
            (1, 2, -1.1592896395541377),
            (2, 5, 1.0),
            (3, 6, 1.0),
            (4, 7, 1.0),
            (5, 2, 7.9886274063179705e-16),
            (5, 6, 8.089921912332024),
            (6, 3, 31.033693126055674),
            (6, 5, -3.300761829735286),
            (6, 7, 2.292807573901454),
            (7, 2, -6.472737950296848e-16),
            (7, 6, -5.575190359158478),
        ] {
            a[(i, j)] = v;
        }
        let e = eigen(&a).unwrap();
        let moving: Vec<_> = e.values.iter().filter(|z| z.norm() > 1e-6).collect();
        assert_eq!(moving.len(), 2, "{:?}", e.values);
        // λ² = a(6,3) + a(6,5) a(5,6) + a(6,7) a(7,6): the lean's oscillation.
        let want = 31.033693126055674
            - 3.300761829735286 * 8.089921912332024
            - 2.292807573901454 * 5.575190359158478;
        for z in moving {
            let sq = z * z;
            assert!((sq.re - want).abs() <= 1e-12 * want.abs() && sq.im.abs() <= 1e-12);
        }
    }

    #[test]
    fn eigenpairs_of_a_badly_scaled_matrix() {
        // A damped oscillator with a stiff and a soft part, badly scaled on purpose.
        let a = DMatrix::from_row_slice(
            4,
            4,
            &[
                0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 1.0, -4.0e6, 1.0e3, -2.0, 0.0, 5.0e-1, -3.0,
                0.0, -0.1,
            ],
        );
        let e = eigen(&a).unwrap();
        assert_eq!(e.values.len(), 4);
        let ac = a.map(|v| Complex::new(v, 0.0));
        for (l, v) in e.values.iter().zip(&e.vectors) {
            let r = &ac * v - v * *l;
            assert!(
                r.norm() <= 1e-9 * (1.0 + l.norm()),
                "residual {} for {l}",
                r.norm()
            );
        }
        // The characteristic polynomial's constant term is det(A) = product of eigenvalues.
        let prod = e.values.iter().fold(Complex::new(1.0, 0.0), |p, l| p * l);
        let det = a.determinant();
        assert!(null_space(&a, 1e-12).is_empty());
        assert!((prod.re - det).abs() <= 1e-9 * det.abs() && prod.im.abs() <= 1e-9 * det.abs());
    }
}

#[cfg(test)]
mod null_tests {
    use super::*;

    #[test]
    fn null_space_in_echelon_form() {
        // Free translation of x and y (rows of zeros), z held by a spring.
        let a = DMatrix::from_row_slice(3, 3, &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, -4.0]);
        let ns = null_space(&a, 1e-12);
        assert_eq!(ns.len(), 2);
        assert!((ns[0][0].abs() - 1.0).abs() < 1e-12 && ns[0][1].abs() < 1e-12);
        assert!((ns[1][1].abs() - 1.0).abs() < 1e-12 && ns[1][0].abs() < 1e-12);
    }
}
