//! Total time derivatives through the signals' slots, checked against derivatives worked
//! out by hand, and the refusal of a third derivative.

use super::Rates;
use crate::sym::{Pool, Sym};

fn model(src: &str) -> modeldsl::Model {
    modeldsl::compile(src, "rates.mdl").unwrap_or_else(|d| panic!("{d}"))
}

/// Values for every symbol: `t`, inputs `[y, y_dot, y_ddot]` and the coordinates.
fn env(t: f64, y: [f64; 3], q: &[f64]) -> impl Fn(Sym) -> f64 + '_ {
    move |s| match s {
        Sym::Time => t,
        Sym::Input(i) => y[i as usize],
        Sym::Coord(j) => q[j as usize],
        Sym::Param(_) => 2.0,
        other => panic!("unexpected symbol {other:?}"),
    }
}

#[test]
fn a_driven_coordinate_follows_the_chain_rule_through_a_signal() {
    // zb = A sin(w t) + 3 y + y^2 with A = w = 2 (the parameters' values in `env`).
    let m = model(
        "model m\nparam A = 2\nparam w = 2\nsignal y\n\
         body b { parent N; joint prismatic z coord zb driven A*sin(w*t) + 3*y + y^2 }\n\
         body c { parent b; joint revolute x coord q2; mass 1 }\n\
         constraint q2 = zb^2\n",
    );
    let mut p = Pool::new();
    let r = Rates::build(&mut p, &m).unwrap();
    let (t, y, yd, ydd): (f64, f64, f64, f64) = (0.3, 0.7, -1.1, 2.5);
    let zb = 2.0 * (2.0 * t).sin() + 3.0 * y + y * y;
    let q = [zb, 0.0];
    let e = env(t, [y, yd, ydd], &q);
    let rate = 4.0 * (2.0 * t).cos() + 3.0 * yd + 2.0 * y * yd;
    let acc = -8.0 * (2.0 * t).sin() + 3.0 * ydd + 2.0 * yd * yd + 2.0 * y * ydd;
    let close = |a: f64, b: f64| (a - b).abs() <= 1e-12 * b.abs().max(1.0);
    let got = p.eval(r.rate[0], &e);
    assert!(close(got, rate), "rate {got} vs {rate}");
    let got = p.eval(r.accel_rem[0], &e);
    assert!(close(got, acc), "acceleration {got} vs {acc}");
    // The dependent q2 = zb^2 through the driven coordinate: 2 zb zb', 2 zb'^2 + 2 zb zb''.
    let got = p.eval(r.rate[1], &e);
    assert!(close(got, 2.0 * zb * rate), "dependent rate {got}");
    let got = p.eval(r.accel_rem[1], &e);
    let want = 2.0 * rate * rate + 2.0 * zb * acc;
    assert!(close(got, want), "dependent acceleration {got} vs {want}");
}

/// `models`'s driven coordinate `zb` with its expression replaced by `f` (the language
/// refuses a signal's derivatives in a driven expression, so the IR is edited).
fn with_driven(f: modeldsl::Expr) -> modeldsl::Model {
    let mut m = model(
        "model m\nsignal y\nbody b { parent N; joint prismatic z coord zb driven y; mass 1 }\n",
    );
    m.coords[0].kind = modeldsl::CoordKind::Driven(f);
    m
}

#[test]
fn a_third_derivative_is_refused_naming_the_signal_and_coordinate() {
    use modeldsl::Expr;
    let b = Box::new;
    let (y, y_dot, y_ddot) = (Expr::Input(0), Expr::Input(1), Expr::Input(2));
    let err = |f: Expr| {
        let mut p = Pool::new();
        Rates::build(&mut p, &with_driven(f))
            .unwrap_err()
            .to_string()
    };
    let e = err(Expr::Mul(b(Expr::Num(2.0)), b(y_dot.clone())));
    assert!(
        e.starts_with("the acceleration of driven coordinate `zb` would need the third time derivative of signal `y`"),
        "{e}"
    );
    assert!(e.contains("uses `y_dot`"), "{e}");
    let e = err(Expr::Add(b(y.clone()), b(y_ddot)));
    assert!(
        e.starts_with(
            "the rate of driven coordinate `zb` would need the third time derivative of signal `y`"
        ),
        "{e}"
    );
    assert!(e.contains("uses `y_ddot`"), "{e}");
    // Through derive too, as a DeriveError.
    let sin = Expr::Call(modeldsl::Func::Sin, vec![y_dot]);
    let d = crate::derive(&with_driven(sin)).unwrap_err();
    assert!(d.to_string().contains("signal `y`"), "{d}");
    assert!(
        matches!(d, crate::DeriveError::DrivenThirdDerivative(_)),
        "{d:?}"
    );
    // The value alone is fine.
    let mut p = Pool::new();
    let sin_y = Expr::Call(modeldsl::Func::Sin, vec![y]);
    assert!(Rates::build(&mut p, &with_driven(sin_y)).is_ok());
}
