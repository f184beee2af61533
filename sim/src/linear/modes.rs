//! Modes of a linear model: eigenvalues of `A` with frequency, damping ratio and the
//! states that dominate each eigenvector.
//!
//! A complex pair is one mode (the eigenvalue with positive imaginary part is kept); a
//! real eigenvalue is a mode of its own. The frequency is the damped one, `|Im λ| / 2π`
//! (what an oscillation shows), the damping ratio `ζ = −Re λ / |λ|`. A mode whose
//! eigenvalue is zero to within rounding (`|λ| ≤ 1e-6 max(1, max |λ|)`) is rigid (free
//! translations and rotations, cyclic coordinates); its eigenvalue may come out as a tiny
//! pair when it has a Jordan block, which is why the threshold is not tighter. Rigid
//! modes are listed once per independent rigid motion: one per vector of a basis of the
//! null space of `A` in reduced echelon form (so each names the state that moves), not
//! once per zero eigenvalue (a free translation is a double zero with one eigenvector).
//! Dominance is measured on the coordinate part of the eigenvector (the speed part is
//! the same shape times `λ`, through the kinematical equations), normalised to 1 for the
//! largest; components of at least 0.1 are listed, largest first.

use nalgebra::{Complex, DVector};

use super::LinearModel;
use super::eigen::{eigen, null_space};

/// One mode of a linear model.
#[derive(Clone, Debug, PartialEq)]
pub struct Mode {
    /// Real part of the eigenvalue (1/s).
    pub eigenvalue_re: f64,
    /// Imaginary part of the eigenvalue (rad/s, not negative).
    pub eigenvalue_im: f64,
    /// Damped frequency `|Im λ| / 2π` (Hz).
    pub frequency_hz: f64,
    /// Damping ratio `−Re λ / |λ|` (0 for a rigid mode).
    pub damping_ratio: f64,
    /// A zero eigenvalue: a rigid-body motion or a neighbouring steady motion.
    pub rigid: bool,
    /// A rigid mode that moves one coordinate alone, on which the equations do not depend
    /// (its column of `A` is zero): an ignorable (cyclic) coordinate, such as a wheel's
    /// angle or a contact point's position.
    pub ignorable: bool,
    /// The dominant coordinates and their relative amplitudes (largest = 1).
    pub dominant: Vec<(String, f64)>,
}

/// Smallest relative amplitude listed in [`Mode::dominant`].
pub const DOMINANT_MIN: f64 = 0.1;

/// Modal assurance criterion of two mode shapes: `|a^H b|² / (|a|² |b|²)`, 1 for the same
/// shape, 0 for orthogonal ones.
pub fn mac(a: &DVector<Complex<f64>>, b: &DVector<Complex<f64>>) -> f64 {
    let ab = a.dotc(b).norm_sqr();
    let den = a.norm_squared() * b.norm_squared();
    if den > 0.0 { ab / den } else { 0.0 }
}

/// A mode with the coordinate part of its eigenvector (for tracking).
pub(crate) struct ModeShape {
    pub mode: Mode,
    pub shape: DVector<Complex<f64>>,
}

/// The modes with their shapes, sorted by frequency then by `|λ|`.
pub(crate) fn mode_shapes(lin: &LinearModel) -> Result<Vec<ModeShape>, super::LinearError> {
    let e = eigen(&lin.a)?;
    let n = lin.coordinates;
    let lmax = e.values.iter().fold(1.0f64, |m, l| m.max(l.norm()));
    let rigid_tol = 1e-6 * lmax;
    let mut out = Vec::new();
    let mut rigid_done = false;
    for (l, v) in e.values.iter().zip(&e.vectors) {
        let rigid = l.norm() <= rigid_tol;
        if rigid {
            if !rigid_done {
                rigid_done = true;
                for v in null_space(&lin.a, 1e-9) {
                    out.push(shape_mode(
                        lin,
                        &v.map(|x| Complex::new(x, 0.0)),
                        Complex::new(0.0, 0.0),
                        true,
                        n,
                        rigid_tol,
                    ));
                }
            }
            continue;
        }
        // One mode per conjugate pair: keep Im > 0; real ones once.
        if l.im < 0.0 && l.im.abs() > rigid_tol {
            continue;
        }
        out.push(shape_mode(lin, v, *l, false, n, rigid_tol));
    }
    out.sort_by(|a, b| {
        let (x, y) = (&a.mode, &b.mode);
        x.frequency_hz
            .total_cmp(&y.frequency_hz)
            .then(x.eigenvalue_re.abs().total_cmp(&y.eigenvalue_re.abs()))
    });
    Ok(out)
}

/// The mode of eigenvalue `l` with eigenvector `v` (`n` speeds); an imaginary part up to
/// `im_tol` counts as zero.
fn shape_mode(
    lin: &LinearModel,
    v: &DVector<Complex<f64>>,
    l: Complex<f64>,
    rigid: bool,
    n: usize,
    im_tol: f64,
) -> ModeShape {
    let shape = v.rows(0, n).into_owned();
    let amp: Vec<f64> = shape.iter().map(|c| c.norm()).collect();
    let big = amp.iter().fold(0.0f64, |m, &a| m.max(a));
    let mut dominant: Vec<(String, f64)> = amp
        .iter()
        .enumerate()
        .filter(|&(_, &a)| big > 0.0 && a / big >= DOMINANT_MIN)
        .map(|(i, &a)| (lin.states[i].clone(), a / big))
        .collect();
    dominant.sort_by(|a, b| b.1.total_cmp(&a.1));
    // A null vector along one coordinate alone (to rounding) is that coordinate's column
    // of A being zero.
    let tiny = 1e-9 * v.norm();
    let alone = amp.iter().filter(|&&a| a > tiny).count() == 1
        && v.rows(n, v.len() - n).iter().all(|c| c.norm() <= tiny);
    let ignorable = rigid && alone;
    let (re, im) = match (rigid, l.im.abs() <= im_tol) {
        (true, _) => (0.0, 0.0),
        (false, true) => (l.re, 0.0),
        (false, false) => (l.re, l.im.abs()),
    };
    let norm = re.hypot(im);
    ModeShape {
        mode: Mode {
            eigenvalue_re: re,
            eigenvalue_im: im,
            frequency_hz: im / (2.0 * std::f64::consts::PI),
            damping_ratio: if norm > 0.0 { 0.0 - re / norm } else { 0.0 },
            rigid,
            ignorable,
            dominant,
        },
        shape,
    }
}

/// The modes of `lin`, sorted by frequency (an eigenvalue failure, which needs a
/// non-finite matrix, gives no modes).
pub fn modes(lin: &LinearModel) -> Vec<Mode> {
    mode_shapes(lin)
        .map(|v| v.into_iter().map(|m| m.mode).collect())
        .unwrap_or_default()
}
