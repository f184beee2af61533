//! Symbolic Gauss–Jordan elimination, for the linear systems of the derivation: speed
//! constraints solved for their dependent speeds, chosen speeds for the joints' rates.

use crate::sym::{Id, Pool};

/// Solves `rows[k][..m] · x = rows[k][m..]` for the `m` unknowns by Gauss–Jordan
/// elimination, pivoting on the first entry not identically zero: row `k` of the result
/// is the `k`-th unknown's right sides. `None` when the coefficients are singular.
pub fn solve(p: &mut Pool, mut rows: Vec<Vec<Id>>, m: usize) -> Option<Vec<Vec<Id>>> {
    for col in 0..m {
        let pivot = (col..m).find(|&r| !p.is_zero(rows[r][col]))?;
        rows.swap(col, pivot);
        let inv = p.powi(rows[col][col], -1);
        let scaled: Vec<Id> = rows[col].iter().map(|&e| p.mul(e, inv)).collect();
        for (r, row) in rows.iter_mut().enumerate() {
            if r == col || p.is_zero(row[col]) {
                continue;
            }
            let factor = row[col];
            for (e, &s) in row.iter_mut().zip(&scaled) {
                let t = p.mul(factor, s);
                *e = p.sub(*e, t);
            }
        }
        rows[col] = scaled;
    }
    Some(rows.into_iter().map(|row| row[m..].to_vec()).collect())
}
