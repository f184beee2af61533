//! Golden-section refinement of a damping found by a scan of log-spaced candidates.

use crate::study::StudyError;

/// Refines the best of `candidates` (index `best`) by golden-section search on `ln C`
/// between its neighbours: `eval(C)` is called for `evaluations` new points (at least two
/// when it is not zero), each narrowing the bracket towards the smaller value. The caller
/// keeps what `eval` computes and picks the best of everything evaluated.
pub fn refine_log(
    candidates: &[f64],
    best: usize,
    evaluations: usize,
    mut eval: impl FnMut(f64) -> Result<f64, StudyError>,
) -> Result<(), StudyError> {
    if evaluations == 0 || candidates.is_empty() {
        return Ok(());
    }
    let (mut a, mut b) = (
        candidates[best.saturating_sub(1)].ln(),
        candidates[(best + 1).min(candidates.len() - 1)].ln(),
    );
    let ratio = (5f64.sqrt() - 1.0) / 2.0;
    let mut x1 = b - ratio * (b - a);
    let mut x2 = a + ratio * (b - a);
    let mut f1 = eval(x1.exp())?;
    let mut f2 = eval(x2.exp())?;
    for _ in 2..evaluations {
        if f1 <= f2 {
            b = x2;
            (x2, f2) = (x1, f1);
            x1 = b - ratio * (b - a);
            f1 = eval(x1.exp())?;
        } else {
            a = x1;
            (x1, f1) = (x2, f2);
            x2 = a + ratio * (b - a);
            f2 = eval(x2.exp())?;
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn it_closes_in_on_the_minimum_of_a_parabola_in_ln_c() {
        let candidates: Vec<f64> = (0..13).map(|k| 0.5 * 2f64.powf(k as f64 / 2.0)).collect();
        let best_c = 3.0_f64;
        let f = |c: f64| (c.ln() - best_c.ln()).powi(2);
        let k = (0..13)
            .min_by(|&i, &j| f(candidates[i]).total_cmp(&f(candidates[j])))
            .unwrap();
        let mut seen = Vec::new();
        refine_log(&candidates, k, 12, |c| {
            seen.push(c);
            Ok(f(c))
        })
        .unwrap();
        assert_eq!(seen.len(), 12);
        let found = seen
            .iter()
            .copied()
            .min_by(|a, b| f(*a).total_cmp(&f(*b)))
            .unwrap();
        // The bracket is one candidate step (a factor sqrt 2) each side; 12 evaluations
        // shrink it by 0.618^10.
        assert!((found / best_c - 1.0).abs() < 2e-3, "{found}");
        assert!(refine_log(&candidates, k, 0, |_| panic!("no evaluation")).is_ok());
    }
}
