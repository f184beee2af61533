//! The benchmark bicycle of Meijaard, Papadopoulos, Ruina & Schwab (2007), "Linearized
//! dynamics equations for the balance and steer of a bicycle: a benchmark and review"
//! (Proc. R. Soc. A 463): its linear lean–steer model in closed form, written from the
//! paper's Appendix A, as the independent reference a derived bicycle model is checked
//! against. Here the reference itself is checked against the paper's published numbers:
//! the matrices of its equation (A 21)–(A 24) and the weave and capsize speeds.
//!
//! `M q'' + v C1 q' + (g K0 + v² K2) q = 0` with `q = (φ, δ)`: lean (roll) and steer.

use nalgebra::{Matrix2, Matrix4};

/// The benchmark's parameters (Table 1), SI units, the paper's axes (z down).
#[derive(Clone, Copy, Debug)]
pub struct Bicycle {
    pub w: f64,
    pub c: f64,
    pub lam: f64,
    pub g: f64,
    pub r_r: f64,
    pub m_r: f64,
    pub i_rxx: f64,
    pub i_ryy: f64,
    pub x_b: f64,
    pub z_b: f64,
    pub m_b: f64,
    pub i_bxx: f64,
    #[expect(
        dead_code,
        reason = "Table 1 has it; the linear lean–steer model does not depend on it"
    )]
    pub i_byy: f64,
    pub i_bzz: f64,
    pub i_bxz: f64,
    pub x_h: f64,
    pub z_h: f64,
    pub m_h: f64,
    pub i_hxx: f64,
    #[expect(
        dead_code,
        reason = "Table 1 has it; the linear lean–steer model does not depend on it"
    )]
    pub i_hyy: f64,
    pub i_hzz: f64,
    pub i_hxz: f64,
    pub r_f: f64,
    pub m_f: f64,
    pub i_fxx: f64,
    pub i_fyy: f64,
}

/// Table 1 of the paper.
pub const BENCHMARK: Bicycle = Bicycle {
    w: 1.02,
    c: 0.08,
    lam: std::f64::consts::PI / 10.0,
    g: 9.81,
    r_r: 0.3,
    m_r: 2.0,
    i_rxx: 0.0603,
    i_ryy: 0.12,
    x_b: 0.3,
    z_b: -0.9,
    m_b: 85.0,
    i_bxx: 9.2,
    i_byy: 11.0,
    i_bzz: 2.8,
    i_bxz: 2.4,
    x_h: 0.9,
    z_h: -0.7,
    m_h: 4.0,
    i_hxx: 0.05892,
    i_hyy: 0.06,
    i_hzz: 0.00708,
    i_hxz: -0.00756,
    r_f: 0.35,
    m_f: 3.0,
    i_fxx: 0.1405,
    i_fyy: 0.28,
};

/// The four coefficient matrices of the linear model.
#[derive(Clone, Copy, Debug)]
pub struct LeanSteer {
    m: Matrix2<f64>,
    c1: Matrix2<f64>,
    k0: Matrix2<f64>,
    k2: Matrix2<f64>,
    g: f64,
}

impl Bicycle {
    /// The matrices of Appendix A (equations A 1–A 24).
    pub fn lean_steer(&self) -> LeanSteer {
        let b = self;
        let (sl, cl) = b.lam.sin_cos();
        // The whole bicycle (A 1–A 7); the wheels' z inertia equals their x inertia.
        let m_t = b.m_r + b.m_b + b.m_h + b.m_f;
        let x_t = (b.x_b * b.m_b + b.x_h * b.m_h + b.w * b.m_f) / m_t;
        let z_t = (-b.r_r * b.m_r + b.z_b * b.m_b + b.z_h * b.m_h - b.r_f * b.m_f) / m_t;
        let i_txx = b.i_rxx
            + b.i_bxx
            + b.i_hxx
            + b.i_fxx
            + b.m_r * b.r_r.powi(2)
            + b.m_b * b.z_b.powi(2)
            + b.m_h * b.z_h.powi(2)
            + b.m_f * b.r_f.powi(2);
        let i_txz =
            b.i_bxz + b.i_hxz - b.m_b * b.x_b * b.z_b - b.m_h * b.x_h * b.z_h + b.m_f * b.w * b.r_f;
        let (i_rzz, i_fzz) = (b.i_rxx, b.i_fxx);
        let i_tzz = i_rzz
            + b.i_bzz
            + b.i_hzz
            + i_fzz
            + b.m_b * b.x_b.powi(2)
            + b.m_h * b.x_h.powi(2)
            + b.m_f * b.w.powi(2);
        // The front assembly, handlebar and front wheel (A 8–A 17).
        let m_a = b.m_h + b.m_f;
        let x_a = (b.x_h * b.m_h + b.w * b.m_f) / m_a;
        let z_a = (b.z_h * b.m_h - b.r_f * b.m_f) / m_a;
        let i_axx =
            b.i_hxx + b.i_fxx + b.m_h * (b.z_h - z_a).powi(2) + b.m_f * (b.r_f + z_a).powi(2);
        let i_axz =
            b.i_hxz - b.m_h * (b.x_h - x_a) * (b.z_h - z_a) + b.m_f * (b.w - x_a) * (b.r_f + z_a);
        let i_azz = b.i_hzz + i_fzz + b.m_h * (b.x_h - x_a).powi(2) + b.m_f * (b.w - x_a).powi(2);
        let u_a = (x_a - b.w - b.c) * cl - z_a * sl;
        let i_all =
            m_a * u_a.powi(2) + i_axx * sl.powi(2) + 2.0 * i_axz * sl * cl + i_azz * cl.powi(2);
        let i_alx = -m_a * u_a * z_a + i_axx * sl + i_axz * cl;
        let i_alz = m_a * u_a * x_a + i_axz * sl + i_azz * cl;
        let mu = b.c / b.w * cl;
        // Gyrostatic coefficients (A 18–A 20).
        let (s_r, s_f) = (b.i_ryy / b.r_r, b.i_fyy / b.r_f);
        let s_t = s_r + s_f;
        let s_a = m_a * u_a + mu * m_t * x_t;
        let m = Matrix2::new(
            i_txx,
            i_alx + mu * i_txz,
            i_alx + mu * i_txz,
            i_all + 2.0 * mu * i_alz + mu.powi(2) * i_tzz,
        );
        let k0 = Matrix2::new(m_t * z_t, -s_a, -s_a, -s_a * sl);
        let k2 = Matrix2::new(
            0.0,
            (s_t - m_t * z_t) / b.w * cl,
            0.0,
            (s_a + s_f * sl) / b.w * cl,
        );
        let c1 = Matrix2::new(
            0.0,
            mu * s_t + s_f * cl + i_txz / b.w * cl - mu * m_t * z_t,
            -(mu * s_t + s_f * cl),
            i_alz / b.w * cl + mu * (s_a + i_tzz / b.w * cl),
        );
        LeanSteer {
            m,
            c1,
            k0,
            k2,
            g: b.g,
        }
    }
}

impl LeanSteer {
    /// The state matrix of `(φ, δ, φ', δ')` at forward speed `v`.
    fn state_matrix(&self, v: f64) -> Matrix4<f64> {
        let m_inv = self
            .m
            .try_inverse()
            .expect("the mass matrix is positive definite");
        let k = m_inv * (self.k0 * self.g + self.k2 * v * v);
        let c = m_inv * self.c1 * v;
        let mut a = Matrix4::zeros();
        a[(0, 2)] = 1.0;
        a[(1, 3)] = 1.0;
        for i in 0..2 {
            for j in 0..2 {
                a[(2 + i, j)] = -k[(i, j)];
                a[(2 + i, 2 + j)] = -c[(i, j)];
            }
        }
        a
    }

    /// The eigenvalues at forward speed `v`, as (real, imaginary) parts.
    pub fn eigenvalues(&self, v: f64) -> Vec<(f64, f64)> {
        self.state_matrix(v)
            .complex_eigenvalues()
            .iter()
            .map(|z| (z.re, z.im))
            .collect()
    }

    /// The capsize speed: where the real capsize eigenvalue passes through zero, i.e.
    /// `det(g K0 + v² K2) = 0`, a quadratic in `v²` (its root between the weave speed and
    /// the castering root is the one with the stable range above it: the larger positive).
    pub fn capsize_speed(&self) -> f64 {
        let (a, b) = (self.k0 * self.g, self.k2);
        // det(a + s b) = det(b) s² + (a00 b11 + a11 b00 − a01 b10 − a10 b01) s + det(a)
        let q2 = b.determinant();
        let q1 = a[(0, 0)] * b[(1, 1)] + a[(1, 1)] * b[(0, 0)]
            - a[(0, 1)] * b[(1, 0)]
            - a[(1, 0)] * b[(0, 1)];
        let q0 = a.determinant();
        let s = if q2.abs() < 1e-300 {
            -q0 / q1
        } else {
            let d = (q1 * q1 - 4.0 * q2 * q0).sqrt();
            ((-q1 + d) / (2.0 * q2)).max((-q1 - d) / (2.0 * q2))
        };
        s.sqrt()
    }

    /// The weave speed: where the real part of the oscillatory (weave) pair passes through
    /// zero, by bisection on `[lo, hi]` (it must bracket one crossing).
    pub fn weave_speed(&self, lo: f64, hi: f64) -> f64 {
        let weave_re = |v: f64| {
            self.eigenvalues(v)
                .into_iter()
                .filter(|z| z.1.abs() > 1e-9)
                .map(|z| z.0)
                .fold(f64::NEG_INFINITY, f64::max)
        };
        let (mut lo, mut hi) = (lo, hi);
        assert!(weave_re(lo) > 0.0 && weave_re(hi) < 0.0, "no crossing");
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if weave_re(mid) > 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

/// The matrices the paper prints to 14 digits (its equations A 21–A 24 evaluated, §A).
#[test]
fn the_reference_gives_the_papers_matrices() {
    let ls = BENCHMARK.lean_steer();
    let want_m = [
        80.81722,
        2.31941332208709,
        2.31941332208709,
        0.29784188199686,
    ];
    let want_k0 = [
        -80.95,
        -2.59951685249872,
        -2.59951685249872,
        -0.80329488458618,
    ];
    let want_k2 = [0.0, 76.59734589573222, 0.0, 2.65431523794604];
    let want_c1 = [0.0, 33.86641391492494, -0.85035641456978, 1.68540397397560];
    for (name, got, want) in [
        ("M", ls.m, want_m),
        ("K0", ls.k0, want_k0),
        ("K2", ls.k2, want_k2),
        ("C1", ls.c1, want_c1),
    ] {
        let got = [got[(0, 0)], got[(0, 1)], got[(1, 0)], got[(1, 1)]];
        for (g, w) in got.iter().zip(want) {
            assert!(close(*g, w, 1e-13), "{name}: {got:?} vs {want:?}");
        }
    }
}

/// The weave and capsize speeds the paper gives (§5): 4.292382536341 and
/// 6.024262015388 m/s, to the 1e-9 the issue of a derived model will be held to.
#[test]
fn the_reference_gives_the_papers_weave_and_capsize_speeds() {
    let ls = BENCHMARK.lean_steer();
    let weave = ls.weave_speed(3.0, 5.0);
    assert!((weave - 4.292382536341).abs() < 1e-9, "weave {weave}");
    let capsize = ls.capsize_speed();
    assert!((capsize - 6.024262015388).abs() < 1e-9, "capsize {capsize}");
    // Between them the bicycle is self-stable: every eigenvalue in the left half plane.
    for v in [4.5, 5.0, 5.5, 6.0] {
        let worst = ls
            .eigenvalues(v)
            .iter()
            .map(|z| z.0)
            .fold(f64::MIN, f64::max);
        assert!(worst < 0.0, "v = {v}: {worst}");
    }
    for v in [4.0, 6.1] {
        let worst = ls
            .eigenvalues(v)
            .iter()
            .map(|z| z.0)
            .fold(f64::MIN, f64::max);
        assert!(worst > 0.0, "v = {v}: {worst}");
    }
}
