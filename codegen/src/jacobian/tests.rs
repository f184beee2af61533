//! Hand-derived checks of the symbolic Jacobians.

use crate::sym::Sym;

use super::jacobians;

fn derive(src: &str) -> super::Jacobians {
    let ir = modeldsl::compile(src, "test.mdl").expect("model compiles");
    let eq = crate::derive(&ir).expect("equations derive");
    jacobians(&eq).expect("jacobians derive")
}

const PENDULUM: &str = "model p\nparam m = 2\nparam l = 0.5\nparam g = 9.81\ngravity g along -z\n\
body bob {\n parent N\n joint revolute y coord th speed om\n mass m\n cm (0, 0, -l)\n}\n\
output ax = acc(bob.cm).x in N\n";

#[test]
fn pendulum_residual_and_acceleration_output() {
    let j = derive(PENDULUM);
    let (m, l, g, th, om, ud) = (2.0, 0.5, 9.81, 0.3, 0.7, -1.1);
    let env = |s: Sym| match s {
        Sym::Param(0) => m,
        Sym::Param(1) => l,
        Sym::Param(2) => g,
        Sym::Coord(0) => th,
        Sym::Speed(0) => om,
        Sym::SpeedDot(0) => ud,
        other => panic!("unexpected symbol {other:?}"),
    };
    let p = &j.pool;
    // q' = u: dQ/dq = 0, dQ/du = 1.
    assert_eq!(p.eval(j.qdot_x[0][0], &env), 0.0);
    assert_eq!(p.eval(j.qdot_x[0][1], &env), 1.0);
    // R = -m g l sin(th) - m l^2 ud: dR/dth = -m g l cos(th), dR/du = 0.
    let r_th = p.eval(j.res_x[0][0], &env);
    assert!((r_th + m * g * l * th.cos()).abs() < 1e-12, "{r_th}");
    assert_eq!(p.eval(j.res_x[0][1], &env), 0.0);
    // bob at (-l sin th, 0, -l cos th): ax = -l cos(th) ud + l sin(th) om^2.
    let ax_th = p.eval(j.out_x[0][0], &env);
    assert!((ax_th - (l * th.sin() * ud + l * th.cos() * om * om)).abs() < 1e-12);
    let ax_om = p.eval(j.out_x[0][1], &env);
    assert!((ax_om - 2.0 * l * th.sin() * om).abs() < 1e-12);
    let ax_ud = p.eval(j.out_ud[0][0], &env);
    assert!((ax_ud + l * th.cos()).abs() < 1e-12);
    assert!(j.qdot_w[0].is_empty() && j.res_w[0].is_empty());
}

#[test]
fn driven_and_dependent_coordinates_are_substituted() {
    // A slider whose position is driven, carrying a pendulum; and a coupled coordinate.
    let src = "model d\nparam a = 0.2\nparam w = 3\nparam k = 5\ninput F = 0\ngravity off\n\
body cart {\n parent N\n joint prismatic x coord s driven a*sin(w*t)\n}\n\
body mass {\n parent cart\n joint prismatic y coord y speed v\n spring k\n mass 1\n}\n\
force push on mass vector (0, F, 0) in N\n\
output pos_y = y\n";
    let j = derive(src);
    for b in j.blocks() {
        for row in b {
            for &e in row {
                assert!(
                    !j.pool.depends_on(e, Sym::Coord(0)),
                    "driven coordinate left in a Jacobian"
                );
            }
        }
    }
    let env = |_: Sym| 0.0;
    // m y'' = -k y + F: dR/dy = -k, dR/dF = 1.
    let dy = j.pool.eval(j.res_x[0][0], &|s| {
        if s == Sym::Param(2) { 5.0 } else { env(s) }
    });
    assert_eq!(dy, -5.0);
    assert_eq!(j.pool.eval(j.res_w[0][0], &env), 1.0);
    assert_eq!(j.state, vec![Sym::Coord(1), Sym::Speed(0)]);
}
