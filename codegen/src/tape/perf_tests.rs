//! Whole-engine tests on a Kane's-method-shaped workload (an n-link planar pendulum with
//! relative joint angles) and on a large random expression: correctness against hand
//! derivations, and printed timings (not asserted).

use super::{Tape, op_count, op_count_tree};
use crate::emit::text;
use crate::sym::testutil::{T, close};
use crate::sym::{Id, Pool, Sym, cse};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::time::Instant;

/// Mass matrix `M[r][s] = -∂F*_r/∂u'_s` (row-major) and the gravity forces `F_r` of an
/// n-link pendulum (link k: tip mass `Param(k)`, length `Param(100+k)`, joint angle
/// `Coord(k)` relative to the previous link, `q' = u`), computed the Kane way: partial
/// velocities, accelerations by total time derivatives, generalized forces.
fn pendulum(p: &mut Pool, n: u32) -> (Vec<Id>, Vec<Id>) {
    let speeds: Vec<Id> = (0..n).map(|i| p.sym(Sym::Speed(i))).collect();
    let accels: Vec<Id> = (0..n).map(|i| p.sym(Sym::SpeedDot(i))).collect();
    let rate = |s: Sym| match s {
        Sym::Coord(i) => Some(speeds[i as usize]),
        Sym::Speed(i) => Some(accels[i as usize]),
        _ => None,
    };
    let g = p.sym(Sym::Param(200));
    let (mut theta, mut x, mut y) = (p.zero(), p.zero(), p.zero());
    let mut fstar = vec![p.zero(); n as usize];
    let mut force = vec![p.zero(); n as usize];
    for k in 0..n {
        let q = p.sym(Sym::Coord(k));
        theta = p.add(theta, q);
        let l = p.sym(Sym::Param(100 + k));
        let (s, c) = (p.sin(theta), p.cos(theta));
        let dx = p.mul(l, s);
        let dy = p.mul(l, c);
        x = p.add(x, dx);
        y = p.sub(y, dy);
        let vel = [x, y].map(|e| p.dt(e, &rate));
        let acc = vel.map(|e| p.dt(e, &rate));
        let m = p.sym(Sym::Param(k));
        let mg = p.mul(m, g);
        for r in 0..n as usize {
            let pv = vel.map(|v| p.diff(v, Sym::Speed(r as u32)));
            // F*_r -= m a · ∂v/∂u_r ; F_r -= m g ∂v_y/∂u_r
            let a0 = p.mul(acc[0], pv[0]);
            let a1 = p.mul(acc[1], pv[1]);
            let dot = p.add(a0, a1);
            let t = p.mul(m, dot);
            fstar[r] = p.sub(fstar[r], t);
            let w = p.mul(mg, pv[1]);
            force[r] = p.sub(force[r], w);
        }
    }
    let mut mm = Vec::new();
    for f in &fstar {
        for s in 0..n {
            let d = p.diff(*f, Sym::SpeedDot(s));
            mm.push(p.neg(d));
        }
    }
    (mm, force)
}

#[test]
fn double_pendulum_matches_hand_derivation() {
    let mut p = Pool::new();
    let (mm, f) = pendulum(&mut p, 2);
    let (m1, m2, l1, l2, g, q1, q2) = (1.3, 0.7, 0.9, 1.1, 9.81, 0.4, -1.2);
    let env = |s: Sym| match s {
        Sym::Param(0) => m1,
        Sym::Param(1) => m2,
        Sym::Param(100) => l1,
        Sym::Param(101) => l2,
        Sym::Param(200) => g,
        Sym::Coord(0) => q1,
        Sym::Coord(1) => q2,
        _ => 0.37,
    };
    let f64s = p.eval_many(&mm, &env);
    // relative-angle double pendulum (hand-derived):
    let c2 = f64::cos(q2);
    let m11 = (m1 + m2) * l1 * l1 + m2 * l2 * l2 + 2.0 * m2 * l1 * l2 * c2;
    let m12 = m2 * l2 * l2 + m2 * l1 * l2 * c2;
    let m22 = m2 * l2 * l2;
    for (got, want) in f64s.iter().zip([m11, m12, m12, m22]) {
        assert!(close(*got, want, 1e-13), "{got} vs {want}");
    }
    let fv = p.eval_many(&f, &env);
    let f1 = -(m1 + m2) * g * l1 * f64::sin(q1) - m2 * g * l2 * f64::sin(q1 + q2);
    let f2 = -m2 * g * l2 * f64::sin(q1 + q2);
    assert!(close(fv[0], f1, 1e-13) && close(fv[1], f2, 1e-13), "{fv:?}");
    // the mass matrix must not depend on speeds or accelerations
    for &e in &mm {
        assert!(
            p.free_syms(e)
                .iter()
                .all(|s| matches!(s, Sym::Param(_) | Sym::Coord(_)))
        );
    }
}

#[test]
fn sixteen_link_pendulum_timing() {
    let t0 = Instant::now();
    let mut p = Pool::new();
    let (mm, f) = pendulum(&mut p, 16);
    let t_derive = t0.elapsed();
    let roots: Vec<Id> = mm.iter().chain(&f).copied().collect();
    let t1 = Instant::now();
    let c = cse(&mut p, &roots, 0);
    let t_cse = t1.elapsed();
    let dag = op_count(&p, &roots);
    let after = c.op_count(&p);
    let tree = op_count_tree(&p, &roots);
    let t2 = Instant::now();
    let tape = Tape::compile(&p, &roots, &|s| match s {
        Sym::Param(i) => Some(i as usize),
        Sym::Coord(i) => Some(300 + i as usize),
        _ => None,
    })
    .expect("mass matrix and forces use only parameters and coordinates");
    let t_tape = t2.elapsed();
    let mut slots = vec![0.7; 316];
    let mut scratch = vec![0.0; tape.scratch_len()];
    let mut out = vec![0.0; roots.len()];
    let t3 = Instant::now();
    for k in 0..1000 {
        slots[300] = f64::from(k) * 1e-3;
        tape.eval(&slots, &mut scratch, &mut out);
    }
    let t_eval = t3.elapsed() / 1000;
    let want = p.eval_many(&roots, &|s| match s {
        Sym::Param(i) => slots[i as usize],
        Sym::Coord(i) => slots[300 + i as usize],
        _ => 0.0,
    });
    for (g, w) in out.iter().zip(&want) {
        assert!(close(*g, *w, 1e-13));
    }
    println!(
        "16-link: derive {t_derive:?}, cse {t_cse:?} ({} defs), tape {t_tape:?} ({} instr, {} registers, \
         {t_eval:?} per eval); \
         pool {} nodes; ops tree {} / DAG {} / CSE {}",
        c.defs.len(),
        tape.len(),
        tape.scratch_len(),
        p.len(),
        tree.total(),
        dag.total(),
        after.total()
    );
    // M is symmetric (an independent property of Kane's mass matrix).
    let env = |s: Sym| match s {
        Sym::Param(i) => 0.5 + f64::from(i % 7) * 0.1,
        Sym::Coord(i) => 0.3 * f64::from(i) - 1.0,
        _ => 0.0,
    };
    let v = p.eval_many(&mm, &env);
    for r in 0..16 {
        for s in 0..16 {
            assert!(close(v[r * 16 + s], v[s * 16 + r], 1e-12));
        }
    }
    assert!(after.total() <= tree.total());
    // dead registers are reused: the scratch array is far smaller than the tape
    assert!(tape.scratch_len() < tape.len() / 4);
}

#[test]
fn large_random_expression() {
    // ~10^5 nodes: many random trees, summed and differentiated, then CSE'd and printed.
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let t0 = Instant::now();
    let mut p = Pool::new();
    let terms: Vec<Id> = (0..4000)
        .map(|_| T::random(&mut rng, 7).build(&mut p))
        .collect();
    let s = p.sum(&terms);
    let d = p.diff(s, Sym::Coord(0));
    let built = t0.elapsed();
    let c = cse(&mut p, &[s, d], 0);
    let name = |s: Sym| format!("{s:?}");
    let printed: usize = c.defs.iter().map(|&(_, e)| text(&p, e, &name).len()).sum();
    println!(
        "large: {} nodes, build+diff {built:?}, total with cse+print {:?}, {} defs, {printed} chars",
        p.len(),
        t0.elapsed(),
        c.defs.len()
    );
    assert!(p.len() > 50_000);
}

#[test]
fn output_is_deterministic() {
    let run = || {
        let mut p = Pool::new();
        let (mm, _) = pendulum(&mut p, 3);
        let name = |s: Sym| format!("{s:?}");
        mm.iter().map(|&e| text(&p, e, &name)).collect::<Vec<_>>()
    };
    assert_eq!(run(), run());
}
