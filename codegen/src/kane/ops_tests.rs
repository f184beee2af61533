//! Operation counts of the derived equations of the n-link pendulum on a cart.

use std::fmt::Write;

use crate::sym::{Id, Sym, cse};

/// The n-link pendulum (point masses) on a cart, as the derivation benchmark builds it.
pub(crate) fn pendulum_cart_source(n: usize) -> String {
    let mut s = format!("model pendulum_cart_{n} \"{n}-link pendulum on a cart\"\n\n");
    s.push_str("param M = 2.0 kg \"cart mass\"\n");
    for k in 1..=n {
        let _ = writeln!(s, "param m{k} = 0.5 kg \"bob {k} mass\"");
    }
    for k in 1..=n {
        let _ = writeln!(s, "param l{k} = 0.5 m \"rod {k} length\"");
    }
    s.push_str("input F = 0 N \"horizontal force on the cart\"\n\n");
    s.push_str("body cart {\n  parent N\n  joint prismatic x coord s speed v\n  mass M\n}\n\n");
    for k in 1..=n {
        let parent = if k == 1 {
            "cart".to_string()
        } else {
            format!("link{}", k - 1)
        };
        let _ = writeln!(s, "body link{k} {{\n  parent {parent}");
        if k > 1 {
            let _ = writeln!(s, "  at (0, 0, -l{})", k - 1);
        }
        let _ = writeln!(
            s,
            "  joint revolute y coord q{k} speed u{k}\n  mass m{k}\n  cm (0, 0, -l{k})\n}}\n"
        );
    }
    s.push_str("force push on cart vector (F, 0, 0) in N\n");
    s
}

/// Operations after CSE of M (upper triangle) and f.
fn ops_after_cse(n: usize) -> usize {
    let eq = derive_n(n);
    let k = eq.mass.len();
    let mut roots: Vec<Id> = (0..k)
        .flat_map(|i| eq.mass[i][i..].iter().copied())
        .collect();
    roots.extend_from_slice(&eq.forcing);
    let mut pool = eq.pool.clone();
    let roots = pool.split_trig_sums(&roots);
    let c = cse(&mut pool, &roots, 1);
    c.op_count(&pool).total()
}

fn derive_n(n: usize) -> super::Equations {
    let model = modeldsl::compile(&pendulum_cart_source(n), "pendulum_cart.mdl")
        .unwrap_or_else(|d| panic!("{}", d.render(false)));
    super::derive(&model).expect("derives")
}

#[test]
fn one_link_forcing_is_the_textbook_one() {
    // The cart's forcing F + g m c s − s (m l u² + g m c) cancels to F − m l u² sin q.
    let mut eq = derive_n(1);
    let p = &mut eq.pool;
    let (f, m, l) = (
        p.sym(Sym::Input(0)),
        p.sym(Sym::Param(1)),
        p.sym(Sym::Param(2)),
    );
    let q = p.sym(Sym::Coord(1));
    let u = p.sym(Sym::Speed(1));
    let s = p.sin(q);
    let u2 = p.powi(u, 2);
    let t = p.product(&[m, l, u2, s]);
    let want = p.sub(f, t);
    assert_eq!(eq.forcing[0], want);
}

#[test]
fn two_link_cart_entry_is_the_total_mass() {
    // M₀₀ = M + m₁ + m₂ (m₂ (cos²(q₁+q₂) + sin²(q₁+q₂)) once composed rotations are joined).
    let mut eq = derive_n(2);
    let p = &mut eq.pool;
    let ms: Vec<Id> = (0..3).map(|i| p.sym(Sym::Param(i))).collect();
    let want = p.sum(&ms);
    assert_eq!(eq.mass[0][0], want);
}

#[test]
fn op_counts_stay_below_the_measured_bounds() {
    // sympy 1.14 KanesMethod + cse counted 16, 72, 296 and 1568 operations at n = 1, 2,
    // 4, 8 (BENCHMARKS.md); kanesim's own count is within a few operations of it.
    for (n, bound) in [(1, 16), (2, 72), (4, 296), (8, 1568)] {
        let ops = ops_after_cse(n);
        assert!(ops <= bound, "n = {n}: {ops} operations, more than {bound}");
    }
}
