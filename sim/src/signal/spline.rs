//! The piecewise cubics of a [`Series`](super::Series): the not-a-knot cubic spline and
//! the linear interpolant, each as one polynomial per interval.
//!
//! **Why not-a-knot.** A natural spline forces the second derivative to zero at both
//! ends, which is wrong for most recorded motions (a sine sampled from a quarter period
//! has its largest acceleration there) and spoils the acceleration near the ends to
//! O(h) — and a signal's acceleration enters the equations of motion directly when it
//! drives a coordinate. The not-a-knot spline asks instead that the third derivative be
//! continuous at the second and the next-to-last samples: no end condition is invented,
//! every cubic polynomial is reproduced exactly, and the error is O(h⁴) in the value,
//! O(h³) in the rate and O(h²) in the acceleration up to the ends. It is also what
//! MATLAB's `spline` and SciPy's `CubicSpline` do by default.

/// One interval's polynomial `c0 + c1 u + c2 u² + c3 u³` in `u = t - t_i`.
pub(super) type Cubic = [f64; 4];

/// The not-a-knot cubic spline through `(t, y)` (`t` strictly increasing, ≥ 2 points): one
/// cubic per interval. With two points it is the line and with three the parabola
/// through them (the not-a-knot conditions then leave no freedom for anything else).
pub(super) fn not_a_knot(t: &[f64], y: &[f64]) -> Vec<Cubic> {
    let n = t.len();
    let h: Vec<f64> = t.windows(2).map(|w| w[1] - w[0]).collect();
    let d: Vec<f64> = (0..n - 1).map(|i| (y[i + 1] - y[i]) / h[i]).collect();
    let slopes = match n {
        2 => vec![d[0], d[0]],
        3 => parabola_slopes(&h, &d),
        _ => spline_slopes(&h, &d),
    };
    (0..n - 1)
        .map(|i| hermite(y[i], slopes[i], slopes[i + 1], d[i], h[i]))
        .collect()
}

/// The linear interpolant: one line per interval (as cubics with zero upper terms).
pub(super) fn linear(t: &[f64], y: &[f64]) -> Vec<Cubic> {
    (0..t.len() - 1)
        .map(|i| [y[i], (y[i + 1] - y[i]) / (t[i + 1] - t[i]), 0.0, 0.0])
        .collect()
}

/// The cubic on an interval of width `h` with end values `y0`, `y0 + d h` and end slopes
/// `s0`, `s1`.
fn hermite(y0: f64, s0: f64, s1: f64, d: f64, h: f64) -> Cubic {
    [
        y0,
        s0,
        (3.0 * d - 2.0 * s0 - s1) / h,
        (s0 + s1 - 2.0 * d) / (h * h),
    ]
}

/// Slopes at the three samples of the parabola through them.
fn parabola_slopes(h: &[f64], d: &[f64]) -> Vec<f64> {
    // p'(t) is linear; its value at an interval's midpoint is the interval's slope.
    let curv = (d[1] - d[0]) / (0.5 * (h[0] + h[1]));
    vec![
        d[0] - curv * 0.5 * h[0],
        d[0] + curv * 0.5 * h[0],
        d[1] + curv * 0.5 * h[1],
    ]
}

/// Slopes of the not-a-knot spline (n ≥ 4): continuity of the second derivative at every
/// interior sample, of the third at the second and next-to-last, as a tridiagonal system
/// (de Boor, *A Practical Guide to Splines*, ch. IV) solved by elimination without
/// pivoting. Every pivot is positive: the first is h₁, the second h₀ + h₁ after one
/// elimination, each further interior one at least 2 h_{i-1} + h_i (diagonal dominance),
/// and the last at least h_{n-3}² / (2 h_{n-3} + h_{n-2}).
fn spline_slopes(h: &[f64], d: &[f64]) -> Vec<f64> {
    let n = h.len() + 1;
    let (mut sub, mut diag, mut sup, mut rhs) =
        (vec![0.0; n], vec![0.0; n], vec![0.0; n], vec![0.0; n]);
    let (h0, h1) = (h[0], h[1]);
    diag[0] = h1;
    sup[0] = h0 + h1;
    rhs[0] = ((h0 + 2.0 * (h0 + h1)) * h1 * d[0] + h0 * h0 * d[1]) / (h0 + h1);
    for i in 1..n - 1 {
        sub[i] = h[i];
        diag[i] = 2.0 * (h[i - 1] + h[i]);
        sup[i] = h[i - 1];
        rhs[i] = 3.0 * (h[i] * d[i - 1] + h[i - 1] * d[i]);
    }
    let (ha, hb) = (h[n - 3], h[n - 2]);
    sub[n - 1] = ha + hb;
    diag[n - 1] = ha;
    rhs[n - 1] = (hb * hb * d[n - 3] + (2.0 * (ha + hb) + hb) * ha * d[n - 2]) / (ha + hb);
    for i in 1..n {
        let m = sub[i] / diag[i - 1];
        diag[i] -= m * sup[i - 1];
        rhs[i] -= m * rhs[i - 1];
    }
    let mut s = vec![0.0; n];
    s[n - 1] = rhs[n - 1] / diag[n - 1];
    for i in (0..n - 1).rev() {
        s[i] = (rhs[i] - sup[i] * s[i + 1]) / diag[i];
    }
    s
}
