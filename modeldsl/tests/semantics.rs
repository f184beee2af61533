//! What the language means: unit factors, derived parameters, ordering, coordinates,
//! speeds, constraints and the printer, checked against values worked out by hand.

use modeldsl::{CoordKind, Expr, Frame, Joint, Model, compile, expr_to_string};
use std::f64::consts::PI;
use std::path::Path;

fn model(rel: &str) -> Model {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
    modeldsl::load(&p).unwrap_or_else(|d| panic!("{d}"))
}

fn param(m: &Model, name: &str) -> f64 {
    m.params[m.param_index(name).unwrap_or_else(|| panic!("no {name}"))].value
}

fn close(a: f64, b: f64, rel: f64) -> bool {
    (a - b).abs() <= rel * b.abs().max(1e-300)
}

#[test]
fn units_convert_to_si() {
    let m = model("fixtures/ok/units_and_params.mdl");
    let cases = [
        ("Mf", 2.428),
        ("Omega", 1700.0 * 2.0 * PI / 60.0), // 178.0236 rad/s
        ("f", 28.32 * 2.0 * PI),             // 177.94 rad/s
        ("e", 0.030),
        ("c", 0.03),
        ("d3", PI / 4.0),
        ("kt", 2.0 * 180.0 / PI), // N m per degree -> per radian
        ("J", 1500.0 * 1e-3 * 1e-4),
        ("cd", 0.5),
        ("ct", 0.01),
        ("a", 2.0),
        ("neg", -2.5),
        ("tiny", 1.0),
    ];
    for (n, v) in cases {
        assert!(
            close(param(&m, n), v, 1e-12),
            "{n} = {} not {v}",
            param(&m, n)
        );
    }
    assert!(close(param(&m, "Omega"), 178.0236, 1e-6));
    // Derived: k = 2 Mf Omega^2, defined before the parameters it uses.
    let omega = 1700.0 * 2.0 * PI / 60.0;
    assert!(close(param(&m, "k"), 2.0 * 2.428 * omega * omega, 1e-12));
    let both = (2.428f64 * 0.03).sqrt() + 1f64.atan2(2.0) - 2.5 + 1.0 + 0.0 + PI;
    assert!(close(param(&m, "both"), both, 1e-12));
    // Dependency order: k comes after Mf and Omega.
    let (ik, imf, iom) = (
        m.param_index("k"),
        m.param_index("Mf"),
        m.param_index("Omega"),
    );
    assert!(ik > imf && ik > iom);
    assert!(m.params[ik.unwrap()].expr.is_some());
    assert!(m.params[imf.unwrap()].expr.is_none());
    assert_eq!(m.params[imf.unwrap()].unit.as_deref(), Some("g"));
    // Inputs: value times unit factor; a parameter expression is evaluated.
    assert_eq!(m.inputs[0].value, 40.0);
    assert!(close(m.inputs[1].value, 2.0 * 2.428, 1e-12));
    assert_eq!(m.gravity, [0.0, -9.81, 0.0]);
}

#[test]
fn pendulum_structure() {
    let m = model("../models/pendulum.mdl");
    assert_eq!(m.gravity, [0.0, 0.0, -9.81]);
    assert_eq!(m.bodies.len(), 1);
    assert_eq!(m.bodies[0].parent, Frame::N);
    assert_eq!(
        m.bodies[0].joint,
        Joint::Revolute {
            axis: [0.0, 1.0, 0.0],
            coord: 0
        }
    );
    assert_eq!(m.speeds[0].name, "omega");
    assert!(close(m.coords[0].init, 10.0 * PI / 180.0, 1e-12));
    assert_eq!(m.coords[0].kind, CoordKind::Free { speed: 0 });
}

#[test]
fn calibre3_coordinates_driven_and_constraints() {
    let m = model("../models/calibre3.mdl");
    let free: Vec<&str> = m
        .free_coords()
        .iter()
        .map(|&c| m.coords[c].name.as_str())
        .collect();
    assert_eq!(
        free,
        [
            "fuselage_x",
            "fuselage_y",
            "fuselage_z",
            "fuselage_yaw",
            "fuselage_pitch",
            "fuselage_roll",
            "theta1",
            "xi1",
            "beta1",
            "theta2",
            "xi2",
            "beta2",
            "beta_t1",
            "beta_t2"
        ]
    );
    let speeds: Vec<&str> = m.speeds[..6].iter().map(|s| s.name.as_str()).collect();
    assert_eq!(
        speeds,
        [
            "fuselage_vx",
            "fuselage_vy",
            "fuselage_vz",
            "fuselage_wx",
            "fuselage_wy",
            "fuselage_wz"
        ]
    );
    let psi = &m.coords[m.coord_index("psi").unwrap()];
    assert_eq!(
        psi.kind,
        CoordKind::Driven(Expr::Mul(
            Box::new(Expr::Param(m.param_index("Omega").unwrap())),
            Box::new(Expr::Time)
        ))
    );
    let th = &m.coords[m.coord_index("theta_t1").unwrap()];
    let CoordKind::Dependent(e) = &th.kind else {
        panic!("theta_t1 is not dependent")
    };
    assert_eq!(expr_to_string(&m, e), "-tan(d3)*beta_t1");
    assert!(close(param(&m, "Omega"), 177.93, 1e-12));
    assert!(close(param(&m, "Omega_t"), 889.65, 1e-12));
    assert!(close(param(&m, "d3"), PI / 4.0, 1e-12));
    // The default imbalance: 5 g more on the second blade.
    assert!(close(param(&m, "Mb2") - param(&m, "Mb"), 0.005, 1e-12));
    // Blade 2 is turned half a turn about the hub axis; the tail hub's z is the fuselage y.
    let g2 = &m.bodies[m.bodies.iter().position(|b| b.name == "grip2").unwrap()];
    assert_eq!(g2.orient.len(), 1);
    assert_eq!(
        g2.orient[0].0,
        [Expr::Num(0.0), Expr::Num(0.0), Expr::Num(1.0)]
    );
    assert!(matches!(g2.orient[0].1, Expr::Num(v) if close(v, PI, 1e-12)));
    let th_hub = &m.bodies[m.bodies.iter().position(|b| b.name == "tail_hub").unwrap()];
    assert!(matches!(th_hub.orient[0].1, Expr::Num(v) if close(v, -PI / 2.0, 1e-12)));
    // Fuselage inertia in kg m^2 (the part build-up of the model's comments), and the
    // fuselage body uses it.
    assert!(close(param(&m, "Iyy_f"), 0.164, 1e-12));
    let fus = &m.bodies[m.bodies.iter().position(|b| b.name == "fuselage").unwrap()];
    assert!(matches!(fus.inertia[1][1], Expr::Param(i) if m.params[i].name == "Iyy_f"));
    // The imbalance's 1P load: (Mb2 - Mb) * (d + e + l/2) * Omega^2 ~ 55 N (the model's
    // header says so).
    let r = param(&m, "d") + param(&m, "e") + param(&m, "l") / 2.0;
    let f = (param(&m, "Mb2") - param(&m, "Mb")) * r * param(&m, "Omega").powi(2);
    assert!((50.0..60.0).contains(&f), "{f}");
}

#[test]
fn spinning_top_starts_on_steady_precession() {
    let m = model("../models/spinning_top.mdl");
    let (mm, l, i1, i3, g) = (0.1, 0.04, 3.5e-5, 6.0e-5, 9.81);
    let th: f64 = 30f64.to_radians();
    let w3 = 150.0;
    let i1t = i1 + mm * l * l;
    let wp = param(&m, "Wp");
    // The steady-precession condition holds at the stored value.
    let residual = i1t * th.cos() * wp * wp - i3 * w3 * wp + mm * g * l;
    assert!(residual.abs() < 1e-12, "{residual}");
    assert!(wp > 0.0 && wp < 2.0 * mm * g * l / (i3 * w3));
    let u_psi = &m.speeds[m.speed_index("u_psi").unwrap()];
    let u_phi = &m.speeds[m.speed_index("u_phi").unwrap()];
    assert!(close(u_psi.init, wp, 1e-12));
    assert!(close(u_phi.init, w3 - wp * th.cos(), 1e-12));
}

#[test]
fn bodies_are_ordered_parents_first_and_constraints_substituted() {
    let src = "model m\nbody c { parent b }\nbody b { parent a; joint revolute z coord q }\nbody a { parent N; joint prismatic x coord s }\n\
               constraint q = 2*s\n";
    let m = compile(src, "t.mdl").unwrap_or_else(|d| panic!("{d}"));
    let names: Vec<&str> = m.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["a", "b", "c"]);
    assert_eq!(m.bodies[2].parent, Frame::Body(1));
    assert_eq!(m.bodies[2].joint, Joint::Fixed);
    assert_eq!(m.coords[0].name, "s");
    assert_eq!(m.speeds.len(), 1);

    let m = model("fixtures/ok/free_and_constraints.mdl");
    let xi = &m.coords[m.coord_index("xi").unwrap()];
    let CoordKind::Dependent(e) = &xi.kind else {
        panic!()
    };
    let text = expr_to_string(&m, e);
    assert!(!text.contains("theta") && text.contains("beta"), "{text}");
}

#[test]
fn syntax_errors_are_all_reported() {
    let src = "model m\nparam a = \nparam b 2\nparam c = (1\nbody x {\n  mass = 2\n  parent N\n}\n";
    let d = compile(src, "t.mdl").unwrap_err();
    let lines: Vec<usize> = (0..d.len()).map(|i| d.line_col(i).unwrap().0).collect();
    assert_eq!(lines, [2, 3, 4, 6], "{d}");
}

#[test]
fn printer_round_trips_outputs() {
    // Every output of every model prints to text that compiles back to the same IR.
    for rel in [
        "../models/calibre3.mdl",
        "../models/double_pendulum.mdl",
        "../models/pendulum_cart.mdl",
        "../models/spinning_top.mdl",
        "fixtures/ok/forces_outputs.mdl",
    ] {
        let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
        let src = std::fs::read_to_string(&p).unwrap();
        let m = compile(&src, rel).unwrap();
        let mut again = src.clone();
        for o in &m.outputs {
            again.push_str(&format!(
                "output again_{} = {}\n",
                o.name,
                expr_to_string(&m, &o.expr)
            ));
        }
        let m2 = compile(&again, rel).unwrap_or_else(|d| panic!("{d}"));
        for o in &m.outputs {
            let o2 = m2
                .outputs
                .iter()
                .find(|x| x.name == format!("again_{}", o.name))
                .unwrap();
            assert_eq!(o.expr, o2.expr, "{rel}: {}", o.name);
        }
    }
}

#[test]
fn io_error_is_a_diagnostic() {
    let d = modeldsl::load(Path::new("/nonexistent/model.mdl")).unwrap_err();
    assert_eq!(d.len(), 1);
    assert!(d.message(0).unwrap().contains("cannot read"));
    assert_eq!(d.line_col(0), Some((1, 1)));
    assert!(d.to_string().contains("error: cannot read"));
}

#[test]
fn colour_is_optional() {
    let d = compile("model m\nparam a = 1 kgs\n", "t.mdl").unwrap_err();
    let plain = d.render(false);
    assert!(
        plain.starts_with("error: unknown unit `kgs`\n  --> t.mdl:2:13\n"),
        "{plain}"
    );
    assert!(!plain.contains('\u{1b}'));
    assert!(d.render(true).contains('\u{1b}'));
}

#[test]
fn several_semantic_errors_in_one_run() {
    let src = "model m\nparam a = zz\nbody b { parent nowhere; mass -1 }\noutput o = pos(c).x\noutput w = q\n";
    let d = compile(src, "s.mdl").unwrap_err();
    let got: Vec<(usize, usize)> = (0..d.len()).map(|i| d.line_col(i).unwrap()).collect();
    assert_eq!(got, [(2, 11), (3, 17), (3, 31), (4, 16), (5, 12)], "{d}");
}

#[test]
fn gravity_from_parameters_keeps_its_expression() {
    let m = model("../models/pendulum.mdl");
    let g = m.param_index("g").unwrap();
    assert_eq!(m.gravity, [0.0, 0.0, -9.81]);
    assert_eq!(
        m.gravity_expr,
        Some([
            Expr::zero(),
            Expr::zero(),
            Expr::Neg(Box::new(Expr::Param(g)))
        ])
    );
    let m = model("fixtures/ok/units_and_params.mdl");
    assert_eq!(m.gravity_expr, None);
    let m = compile(
        "model m\nparam g = 2\ngravity 1000*g mm along (3, 4, 0)\n",
        "g.mdl",
    )
    .unwrap();
    let e = m.gravity_expr.as_ref().unwrap();
    assert!(matches!(&e[0], Expr::Mul(_, b) if **b == Expr::Num(0.6)));
    assert!(close(m.gravity[0], 1.2, 1e-12) && close(m.gravity[1], 1.6, 1e-12));
    assert_eq!(m.gravity[2], 0.0);
}

#[test]
fn branch_functions_evaluate_in_parameters() {
    let m = compile(
        "model m\nparam k = 3\n\
         param a = max(2, k)\nparam b = min(-1, k)\nparam z = sign(k - 3)\n\
         param s = sign(2 - k)\nparam lt = if(k < 3, 1, 2)\nparam le = if(k <= 3, 1, 2)\n\
         param gt = if(k > 2, 10 * k, -1)\nparam ge = if(k - 4 >= 0, 1, 2)\n",
        "b.mdl",
    )
    .unwrap_or_else(|d| panic!("{d}"));
    let want = [
        ("a", 3.0),
        ("b", -1.0),
        ("z", 0.0), // sign(0) = 0, not 1 as f64::signum would give
        ("s", -1.0),
        ("lt", 2.0),
        ("le", 1.0),
        ("gt", 30.0),
        ("ge", 2.0),
    ];
    for (n, v) in want {
        assert_eq!(param(&m, n), v, "{n}");
    }
    let ge = &m.params[m.param_index("ge").unwrap()];
    let text = expr_to_string(&m, ge.expr.as_ref().unwrap());
    assert_eq!(text, "if(k - 4 >= 0, 1, 2)");
}

#[test]
fn comparisons_are_refused_outside_the_condition() {
    for (text, col) in [
        ("if(1 < 2, 3 > 4, 5)", 23),
        ("if(1 < 2, 3, 4 >= 5)", 26),
        ("(1 < 2)", 14),
        ("sin(1 < 2)", 17),
    ] {
        let d = compile(&format!("model m\nparam a = {text}\n"), "c.mdl").unwrap_err();
        assert_eq!(d.len(), 1, "{text}: {d}");
        assert_eq!(d.line_col(0), Some((2, col)), "{text}: {d}");
        assert!(
            d.message(0).unwrap().contains("comparison outside `if`"),
            "{text}: {d}"
        );
    }
}
