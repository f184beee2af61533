//! The branch functions `abs`, `min`, `max`, `sign` and the conditional in the symbolic
//! engine: their folding, their one-sided derivatives against finite differences on each
//! side of every kink, and every rewriting pass keeping them opaque.

use super::testutil::{SYMS, env};
use super::{Pool, Sym, cse};
use modeldsl::{Cmp, Func};

const X: Sym = SYMS[0];
const Y: Sym = SYMS[1];

/// Central difference of `f` in `x` or `y` (`k` = 0 or 1) at `(x, y)` with step `h`.
fn fd(f: &dyn Fn(f64, f64) -> f64, k: usize, x: f64, y: f64, h: f64) -> f64 {
    let (dx, dy) = if k == 0 { (h, 0.0) } else { (0.0, h) };
    (f(x + dx, y + dy) - f(x - dx, y - dy)) / (2.0 * h)
}

#[test]
fn numbers_fold() {
    let mut p = Pool::new();
    let (two, three, zero) = (p.int(2), p.int(3), p.zero());
    assert_eq!(p.max(two, three), three);
    assert_eq!(p.min(two, three), two);
    let m = p.rational(-5, 2);
    let s = p.sign(m);
    assert_eq!(p.as_f64(s), Some(-1.0));
    let s0 = p.sign(zero);
    assert_eq!(p.as_f64(s0), Some(0.0));
    let x = p.sym(X);
    let y = p.sym(Y);
    // a conditional with numeric sides picks its branch; at a tie `<` fails, `<=` holds
    assert_eq!(p.cond(Cmp::Lt, two, three, x, y), x);
    assert_eq!(p.cond(Cmp::Lt, two, two, x, y), y);
    assert_eq!(p.cond(Cmp::Le, two, two, x, y), x);
    assert_eq!(p.cond(Cmp::Gt, x, y, three, three), three);
    assert_eq!(p.max(x, x), x);
    // sign(-x) = -sign(x), sign(3 x) = sign(x), sign(sign(x)) = sign(x)
    let sx = p.sign(x);
    let nx = p.neg(x);
    let snx = p.sign(nx);
    assert_eq!(snx, p.neg(sx));
    let tx = p.mul(three, x);
    assert_eq!(p.sign(tx), sx);
    assert_eq!(p.sign(sx), sx);
    // a conditional with symbolic sides stays a call
    let c = p.cond(Cmp::Ge, x, two, y, three);
    assert!(matches!(
        p.node(c),
        super::Node::Call(Func::If(Cmp::Ge), a) if a.len() == 4
    ));
}

/// Each case: an expression in `x`, `y` built in the pool, its value as a plain
/// function, and points on each side of its kinks (none on one).
struct Case {
    name: &'static str,
    build: fn(&mut Pool) -> super::Id,
    value: fn(f64, f64) -> f64,
    points: &'static [(f64, f64)],
}

fn cases() -> Vec<Case> {
    vec![
        Case {
            name: "max(x, y^2)",
            build: |p| {
                let (x, y) = (p.sym(X), p.sym(Y));
                let y2 = p.powi(y, 2);
                p.max(x, y2)
            },
            value: |x, y| x.max(y * y),
            points: &[(0.5, 0.3), (0.05, 0.6), (-1.0, 0.2), (1.2, -1.0)],
        },
        Case {
            name: "min(sin x, x y)",
            build: |p| {
                let (x, y) = (p.sym(X), p.sym(Y));
                let s = p.sin(x);
                let xy = p.mul(x, y);
                p.min(s, xy)
            },
            value: |x, y| x.sin().min(x * y),
            points: &[(0.5, 2.0), (0.5, 0.3), (-0.7, 1.5), (-0.7, 0.2)],
        },
        Case {
            name: "|x - y| * y",
            build: |p| {
                let (x, y) = (p.sym(X), p.sym(Y));
                let d = p.sub(x, y);
                let a = p.call(Func::Abs, &[d]);
                p.mul(a, y)
            },
            value: |x, y| (x - y).abs() * y,
            points: &[(0.5, 0.2), (0.2, 0.5), (-1.0, 0.7)],
        },
        Case {
            name: "sign(x) * y^3 + x",
            build: |p| {
                let (x, y) = (p.sym(X), p.sym(Y));
                let s = p.sign(x);
                let y3 = p.powi(y, 3);
                let t = p.mul(s, y3);
                p.add(t, x)
            },
            value: |x, y| modeldsl::sign(x) * y.powi(3) + x,
            points: &[(0.3, 0.4), (-0.3, 0.4), (-2.0, -1.0)],
        },
        Case {
            name: "if(x > y, x^2 y, cos y)",
            build: |p| {
                let (x, y) = (p.sym(X), p.sym(Y));
                let x2 = p.powi(x, 2);
                let a = p.mul(x2, y);
                let b = p.cos(y);
                p.cond(Cmp::Gt, x, y, a, b)
            },
            value: |x, y| if x > y { x * x * y } else { y.cos() },
            points: &[(0.8, 0.1), (0.1, 0.8), (-0.5, -1.0), (-1.0, -0.5)],
        },
    ]
}

#[test]
fn derivatives_match_finite_differences_on_each_side_of_every_kink() {
    let mut p = Pool::new();
    let mut checked = 0;
    for case in cases() {
        let e = (case.build)(&mut p);
        for &(x, y) in case.points {
            let pt = [x, y, 0.0, 0.0];
            let (v, want) = (p.eval(e, &env(pt)), (case.value)(x, y));
            assert!(
                (v - want).abs() <= 1e-14 * (1.0 + want.abs()),
                "{}",
                case.name
            );
            for (k, s) in [X, Y].into_iter().enumerate() {
                let d = p.diff(e, s);
                let got = p.eval(d, &env(pt));
                let want = fd(&case.value, k, x, y, 1e-6);
                assert!(
                    (got - want).abs() <= 1e-6 * (1.0 + want.abs()),
                    "d {} / d{k} at ({x}, {y}): {got} vs {want}",
                    case.name
                );
                checked += 1;
            }
        }
    }
    assert_eq!(checked, 2 * 18);
}

#[test]
fn at_a_kink_the_derivative_is_that_of_the_branch_taken() {
    let mut p = Pool::new();
    let (x, y) = (p.sym(X), p.sym(Y));
    let three = p.int(3);
    let tx = p.mul(three, x);
    let at = |x: f64, y: f64| env([x, y, 0.0, 0.0]);
    // max(3x, y) at 3x = y (exactly: 3 * 0.25 = 0.75) takes 3x (a >= b): d/dx = 3,
    // d/dy = 0
    let tie = at(0.25, 0.75);
    let m = p.max(tx, y);
    let (dx, dy) = (p.diff(m, X), p.diff(m, Y));
    assert_eq!((p.eval(dx, &tie), p.eval(dy, &tie)), (3.0, 0.0));
    // min(3x, y) at the tie takes 3x too (a <= b)
    let m = p.min(tx, y);
    let (dx, dy) = (p.diff(m, X), p.diff(m, Y));
    assert_eq!((p.eval(dx, &tie), p.eval(dy, &tie)), (3.0, 0.0));
    // if(x < y, 3x, y) at x = y takes the else branch (x < y fails): d/dx = 0
    let c = p.cond(Cmp::Lt, x, y, tx, y);
    let (dx, dy) = (p.diff(c, X), p.diff(c, Y));
    assert_eq!(
        (p.eval(dx, &at(0.5, 0.5)), p.eval(dy, &at(0.5, 0.5))),
        (0.0, 1.0)
    );
    // |x|' = sign(x): 0 at 0, ±1 either side; sign' = 0
    let a = p.call(Func::Abs, &[x]);
    let da = p.diff(a, X);
    assert_eq!(da, p.sign(x));
    assert_eq!(
        [0.0, 0.4, -0.4].map(|v| p.eval(da, &at(v, 0.0))),
        [0.0, 1.0, -1.0]
    );
    let s = p.sign(x);
    let ds = p.diff(s, X);
    assert!(p.is_zero(ds));
}

#[test]
fn rewriting_passes_keep_branch_functions_opaque() {
    let mut p = Pool::new();
    let (x, y) = (p.sym(X), p.sym(Y));
    let one = p.one();
    let xp1 = p.add(x, one);
    let sum = p.add(x, y);
    // (x + 1) * max(x + y, 2x) + sin(x + y) * sign(x + 1) - (x + y)^2 * min(x, y)
    let two_x = p.add(x, x);
    let mx = p.max(sum, two_x);
    let t1 = p.mul(xp1, mx);
    let s = p.sin(sum);
    let sg = p.sign(xp1);
    let t2 = p.mul(s, sg);
    let sq = p.powi(sum, 2);
    let mn = p.min(x, y);
    let t3 = p.mul(sq, mn);
    let t3 = p.neg(t3);
    let e = p.sum(&[t1, t2, t3]);
    let calls = |p: &Pool, e| {
        let mut v: Vec<_> = super::walk::postorder(p, &[e])
            .into_iter()
            .filter(|&n| matches!(p.node(n), super::Node::Call(f, _) if f.is_branch()))
            .collect();
        v.sort();
        v
    };
    let before = calls(&p, e);
    assert_eq!(before.len(), 3);
    let expanded = p.expand(e, 1000);
    let cancelled = p.cancel(&[e])[0];
    let split = p.split_trig_sums(&[e])[0];
    // the branch calls are the same nodes: nothing was distributed into them
    for r in [expanded, cancelled, split] {
        assert_eq!(calls(&p, r), before);
    }
    let c = cse(&mut p, &[e, expanded], 1);
    let pts = [[0.3, 0.7], [0.7, 0.3], [-1.4, 0.2], [-0.5, -0.9]];
    for [xv, yv] in pts {
        let want = p.eval(e, &env([xv, yv, 0.0, 0.0]));
        for r in [expanded, cancelled, split] {
            let got = p.eval(r, &env([xv, yv, 0.0, 0.0]));
            assert!(
                (got - want).abs() <= 1e-12 * (1.0 + want.abs()),
                "{got} vs {want}"
            );
        }
        // the CSE'd roots, their definitions evaluated in order
        let mut vals = std::collections::HashMap::new();
        let envv = |s: Sym, vals: &std::collections::HashMap<u32, f64>| match s {
            Sym::Var(k) => vals[&k],
            s => env([xv, yv, 0.0, 0.0])(s),
        };
        for &(k, d) in &c.defs {
            let v = p.eval(d, &|s| envv(s, &vals));
            vals.insert(k, v);
        }
        for &r in &c.roots {
            let got = p.eval(r, &|s| envv(s, &vals));
            assert!(
                (got - want).abs() <= 1e-12 * (1.0 + want.abs()),
                "{got} vs {want}"
            );
        }
    }
}

#[test]
fn tape_selects_like_the_pool() {
    let mut p = Pool::new();
    let (x, y) = (p.sym(X), p.sym(Y));
    let sx = p.sin(x);
    let xy = p.mul(x, y);
    let roots = [
        p.cond(Cmp::Lt, x, y, sx, xy),
        p.cond(Cmp::Le, x, y, sx, xy),
        p.cond(Cmp::Gt, x, y, sx, xy),
        p.cond(Cmp::Ge, x, y, sx, xy),
        p.max(x, y),
        p.min(sx, xy),
        p.sign(x),
        p.call(Func::Abs, &[xy]),
    ];
    let slot = |s: Sym| SYMS.iter().position(|&t| t == s);
    let tape = crate::tape::Tape::compile(&p, &roots, &slot).unwrap();
    let mut scratch = vec![0.0; tape.scratch_len()];
    let mut out = vec![0.0; roots.len()];
    for pt in [[0.2, 0.9], [0.9, 0.2], [0.5, 0.5], [0.0, -0.3]] {
        let slots = [pt[0], pt[1], 0.0, 0.0];
        tape.eval(&slots, &mut scratch, &mut out);
        let want = p.eval_many(&roots, &env(slots));
        assert_eq!(out, want, "at {pt:?}");
    }
    // both branches were taken, and the tie took `<=`'s and `>=`'s then-branch
    tape.eval(&[0.5, 0.5, 0.0, 0.0], &mut scratch, &mut out);
    assert_eq!(out[..4], [0.25, 0.5f64.sin(), 0.25, 0.5f64.sin()]);
}
