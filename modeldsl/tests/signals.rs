//! `signal NAME`: three input slots in the IR, usable wherever an input is, sharing the one
//! namespace; models without signals serialise as before.

use modeldsl::{CoordKind, Expr, SignalSlot, compile};
use std::path::Path;

fn fixture(rel: &str) -> modeldsl::Model {
    let p = Path::new(env!("CARGO_MANIFEST_DIR")).join(rel);
    modeldsl::load(&p).unwrap_or_else(|d| panic!("{d}"))
}

/// The (line, column, message) of the single diagnostic of `src`.
fn one_error(src: &str) -> (usize, usize, String) {
    let d = compile(src, "s.mdl").expect_err("should not compile");
    assert_eq!(d.len(), 1, "{d}");
    let (l, c) = d.line_col(0).unwrap();
    (l, c, d.message(0).unwrap().to_string())
}

#[test]
fn a_signal_is_three_input_slots_after_the_inputs() {
    let m = compile(
        "model m\ninput c = 2\nsignal y \"base\"\nsignal f\n\
         body b { parent N; joint prismatic z coord q driven y }\n",
        "s.mdl",
    )
    .unwrap();
    let names: Vec<&str> = m.inputs.iter().map(|i| i.name.as_str()).collect();
    assert_eq!(names, ["c", "y", "y_dot", "y_ddot", "f", "f_dot", "f_ddot"]);
    assert_eq!(m.inputs[0].signal, None);
    for (k, inp) in m.inputs.iter().enumerate().skip(1) {
        let want = SignalSlot {
            signal: (k - 1) / 3,
            order: ((k - 1) % 3) as u8,
        };
        assert_eq!(inp.signal, Some(want), "{}", inp.name);
        assert_eq!(inp.value, 0.0, "an unbound signal is zero");
    }
    assert_eq!(m.signals.len(), 2);
    assert_eq!(m.signals[0].name, "y");
    assert_eq!(m.signals[0].doc.as_deref(), Some("base"));
    assert_eq!(m.signals[0].inputs, [1, 2, 3]);
    assert_eq!(m.signals[1].inputs, [4, 5, 6]);
    assert_eq!(m.signal_index("f"), Some(1));
    assert_eq!(m.signal_index("f_dot"), None);
    assert_eq!(m.coords[0].kind, CoordKind::Driven(Expr::Input(1)));
}

#[test]
fn signals_may_be_used_wherever_inputs_may() {
    let m = fixture("fixtures/ok/signals.mdl");
    let idx = |n: &str| m.input_index(n).unwrap();
    let uses = |e: &Expr, k: usize| format!("{e:?}").contains(&format!("Input({k})"));
    let CoordKind::Driven(d) = &m.coords[0].kind else {
        panic!("zb is driven")
    };
    assert!(uses(d, idx("y_base")));
    let spring = m.bodies[1].spring.as_ref().unwrap();
    assert!(uses(&spring.k, idx("k_mod")) && uses(&spring.free, idx("k_mod")));
    assert!(uses(m.bodies[1].damper.as_ref().unwrap(), idx("k_mod_dot")));
    let push = format!("{:?}", m.forces[0].kind);
    assert!(push.contains(&format!("Input({})", idx("F_dot"))));
    assert_eq!(m.outputs[0].expr, Expr::Input(idx("y_base_ddot")));
}

#[test]
fn models_without_signals_serialise_without_the_new_fields() {
    let m = compile(
        "model m\ninput c = 1\nbody b { parent N; joint revolute z coord q; mass 1 }\n",
        "s.mdl",
    )
    .unwrap();
    let json = serde_json::to_string(&m).unwrap();
    assert!(!json.contains("signal"), "{json}");
    // And the IR of a model with signals round-trips.
    let s = fixture("fixtures/ok/signals.mdl");
    let text = serde_json::to_string(&s).unwrap();
    assert!(text.contains("\"signals\"") && text.contains("\"order\":2"));
    let back: modeldsl::Model = serde_json::from_str(&text).unwrap();
    assert_eq!(back, s);
}

#[test]
fn derived_names_clash_like_any_other_name() {
    let cases = [
        // A coordinate named like a signal's acceleration.
        (
            "model m\nsignal y\nbody b { parent N; joint revolute z coord y_ddot }\n",
            (3, 43),
            "`y_ddot` is defined twice",
        ),
        // An input named like a signal.
        (
            "model m\ninput y = 1\nsignal y\n",
            (3, 8),
            "`y` is defined twice",
        ),
        // Two signals: `a_dot`'s value slot against `a`'s rate slot.
        (
            "model m\nsignal a_dot\nsignal a\n",
            (3, 8),
            "`a_dot` is defined twice",
        ),
        ("model m\nsignal t\n", (2, 8), "`t` is a reserved name"),
    ];
    for (src, pos, msg) in cases {
        let (l, c, m) = one_error(src);
        assert_eq!(((l, c), m.as_str()), (pos, msg), "{src}");
    }
}

#[test]
fn signals_are_refused_where_inputs_are() {
    let (l, c, m) = one_error("model m\nsignal y\nparam k = 2*y_dot\n");
    assert_eq!((l, c), (3, 13));
    assert_eq!(m, "`y_dot` is a signal and cannot be used in a parameter");
    let (l, c, m) =
        one_error("model m\nsignal y\nbody b { parent N; joint revolute z coord q; mass y }\n");
    assert_eq!((l, c), (3, 51));
    assert!(
        m.starts_with("`y` is a signal and cannot be used in"),
        "{m}"
    );
}

#[test]
fn a_driven_expression_takes_a_signal_value_but_not_its_derivatives() {
    let src = |e: &str| {
        format!("model m\nsignal y\nbody b {{ parent N; joint prismatic z coord zb driven {e} }}\n")
    };
    assert!(compile(&src("2*y + sin(t)"), "s.mdl").is_ok());
    let (l, c, m) = one_error(&src("y_ddot"));
    assert_eq!((l, c), (3, 54));
    assert_eq!(
        m,
        "`y_ddot` is the acceleration of signal `y` and cannot be used in a driven expression"
    );
    // Elsewhere the derivatives are fine, e.g. in a spring coefficient of the same model.
    let ok = "model m\nsignal y\nbody b { parent N; joint prismatic z coord q; mass 1; spring 1 + y_dot^2 }\n";
    assert!(compile(ok, "s.mdl").is_ok());
}

#[test]
fn a_malformed_signal_line_shows_the_syntax() {
    let d = compile("model m\nsignal y = 3\n", "s.mdl").unwrap_err();
    assert_eq!(d.line_col(0), Some((2, 10)));
    assert!(
        d.message(0)
            .unwrap()
            .starts_with("expected the end of the line")
    );
    let text = d.render(false);
    assert!(
        text.contains("the syntax is `signal NAME [\"description\"]`"),
        "{text}"
    );
    let d = compile("model m\nsignal \"doc\"\n", "s.mdl").unwrap_err();
    assert_eq!(d.line_col(0), Some((2, 8)));
    assert!(d.message(0).unwrap().starts_with("expected a name"));
}
