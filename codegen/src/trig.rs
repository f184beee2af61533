// The sine and cosine of the model code: inlined polynomials instead of calls into the C
// library, which cost about as much as the rest of a small model's right-hand side. The
// Rust emitter copies this file's items into every generated module that takes a sine or
// cosine (so the generated code still depends on nothing), and the tape evaluator calls
// them, so that both engines compute the same values.
//
// Method: k = nearest integer to x·2/π; r = x − k·π/2 in three steps with π/2 split into
// two 33-bit parts and a tail (each k·part is exact for |k| < 2²⁰), so |r| ≤ π/4; then the
// Taylor polynomials of sin r (to r¹⁷) and cos r (to r¹⁶), whose first omitted terms are
// below 10⁻¹⁷ on |r| ≤ π/4, and the quadrant k mod 4 picks and signs them. Beyond
// |x| = 2¹⁹·π/2, and for infinities and NaN, the standard library's functions are used.
// Accuracy, checked by codegen's tests against the standard library: within 2 units in
// the last place.

/// π/2 to 33 significant bits (the low 20 bits of its mantissa are zero, so `k · PIO2_HI` is
/// exact for |k| < 2²⁰).
const PIO2_HI: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
/// The next 33 significant bits of π/2 − `PIO2_HI`.
const PIO2_MID: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
/// π/2 − `PIO2_HI` − `PIO2_MID`, rounded.
const PIO2_LO: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);
/// Beyond this |x| the reduction's `k` could exceed 2¹⁹ and the standard library is used.
const REDUCTION_LIMIT: f64 = 823_549.6;
/// Below this |x|, x³/6 and x²/2 are under half an ulp of x and of 1.
const TINY: f64 = 7.450_580_596_923_828e-9; // 2⁻²⁷
/// 1.5 · 2⁵²: adding and subtracting it rounds a double of magnitude below 2⁵¹ to an
/// integer.
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

/// `sin r` for |r| ≤ π/4 (Taylor polynomial to r¹⁷, evaluated in powers of r²).
#[inline(always)]
pub(crate) fn sin_poly(r: f64) -> f64 {
    let z = r * r;
    let w = z * z;
    let low = -1.0 / 6.0 + z * (1.0 / 120.0) + w * (-1.0 / 5_040.0 + z * (1.0 / 362_880.0));
    let high = -1.0 / 39_916_800.0
        + z * (1.0 / 6_227_020_800.0)
        + w * (-1.0 / 1_307_674_368_000.0 + z * (1.0 / 355_687_428_096_000.0));
    r + r * z * (low + w * w * high)
}

/// `cos r` for |r| ≤ π/4 (Taylor polynomial to r¹⁶; `1 − r²/2` is summed last with its
/// rounding error carried).
#[inline(always)]
pub(crate) fn cos_poly(r: f64) -> f64 {
    let z = r * r;
    let w = z * z;
    let low = 1.0 / 24.0 + z * (-1.0 / 720.0) + w * (1.0 / 40_320.0 + z * (-1.0 / 3_628_800.0));
    let high = 1.0 / 479_001_600.0
        + z * (-1.0 / 87_178_291_200.0)
        + w * (1.0 / 20_922_789_888_000.0 + z * (-1.0 / 6_402_373_705_728_000.0));
    let half = 0.5 * z;
    let one_minus = 1.0 - half;
    one_minus + (((1.0 - one_minus) - half) + w * (low + w * w * high))
}

/// `(sin x, cos x)`, within 2 units in the last place of the standard library's: `x`
/// less the nearest multiple `k π/2` (π/2 in three parts, each product with `k` exact),
/// the Taylor polynomials on |r| ≤ π/4, and the quadrant `k mod 4` to pick and sign them.
/// Beyond |x| = 2¹⁹·π/2, and for infinities and NaN, the standard library's.
#[inline(always)]
pub(crate) fn sin_cos(x: f64) -> (f64, f64) {
    if x.is_nan() || x.abs() > REDUCTION_LIMIT {
        return x.sin_cos();
    }
    if x.abs() < TINY {
        // sin x rounds to x and cos x to 1 (this also keeps the sign of −0).
        return (x, 1.0);
    }
    let k = (x * core::f64::consts::FRAC_2_PI + ROUND_MAGIC) - ROUND_MAGIC;
    let r = ((x - k * PIO2_HI) - k * PIO2_MID) - k * PIO2_LO;
    let (s, c) = (sin_poly(r), cos_poly(r));
    match (k as i64) & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `sin x`.
#[inline(always)]
pub(crate) fn sin(x: f64) -> f64 {
    sin_cos(x).0
}

/// `cos x`.
#[inline(always)]
pub(crate) fn cos(x: f64) -> f64 {
    sin_cos(x).1
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The distance in units in the last place between `a` and `b` (same sign assumed
    /// near zero crossings; measured on the ordered integer representation).
    fn ulps(a: f64, b: f64) -> u64 {
        let key = |x: f64| {
            let i = x.to_bits() as i64;
            if i < 0 { i64::MIN - i } else { i }
        };
        key(a).abs_diff(key(b))
    }

    /// The largest ulp distance from the standard library over `xs`.
    fn worst(xs: impl Iterator<Item = f64>) -> (u64, u64) {
        xs.fold((0, 0), |(ws, wc), x| {
            let (s, c) = sin_cos(x);
            (ws.max(ulps(s, x.sin())), wc.max(ulps(c, x.cos())))
        })
    }

    #[test]
    fn the_split_of_pi_over_two_is_exact_where_it_must_be() {
        // The two high parts have at most 33 significant bits, and the three parts sum to
        // π/2 (the sum of the first two rounds to it, the tail is below their last bit).
        assert_eq!(PIO2_HI.to_bits() & ((1 << 20) - 1), 0);
        assert_eq!(PIO2_MID.to_bits() & ((1 << 20) - 1), 0);
        assert_eq!(PIO2_HI + PIO2_MID, core::f64::consts::FRAC_PI_2);
        assert!(PIO2_LO < PIO2_MID * 2f64.powi(-32));
        assert!(REDUCTION_LIMIT < 2f64.powi(19) * core::f64::consts::FRAC_PI_2);
    }

    #[test]
    fn within_two_ulps_of_the_standard_library() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        let ranges = [1e-8, 1.0, 4.0, 100.0, 1e4, REDUCTION_LIMIT];
        for &range in &ranges {
            let xs = (0..200_000).map(|_| rng.random_range(-range..range));
            let (s, c) = worst(xs);
            assert!(s <= 2 && c <= 2, "|x| < {range}: sin {s} ulp, cos {c} ulp");
        }
        // Near the multiples of π/4 and π/2, where the reduction cancels and the
        // quadrant changes.
        let near = (1..2000).flat_map(|k| {
            let x = f64::from(k) * core::f64::consts::FRAC_PI_4;
            [x.next_down(), x, x.next_up(), -x]
        });
        let (s, c) = worst(near);
        assert!(s <= 2 && c <= 2, "near k π/4: sin {s} ulp, cos {c} ulp");
    }

    #[test]
    fn special_values_follow_the_standard_library() {
        for x in [0.0, -0.0, 1e300, -1e300, f64::INFINITY, f64::NAN, 1e-310] {
            let (s, c) = sin_cos(x);
            let (ws, wc) = x.sin_cos();
            assert!(
                s.to_bits() == ws.to_bits() || (s.is_nan() && ws.is_nan()),
                "sin {x}"
            );
            assert!(
                c.to_bits() == wc.to_bits() || (c.is_nan() && wc.is_nan()),
                "cos {x}"
            );
        }
    }
}
