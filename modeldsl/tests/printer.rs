//! The expression printer writes text that reads back to the same expression: fixed tricky
//! cases (precedence, associativity, unary minus, powers) and random expression trees.

use modeldsl::{compile, expr_to_string};
use proptest::prelude::*;

const HEADER: &str = "model m\nparam a = 1.5\nparam b = 2\ninput c = 3\n\
                      body k { parent N; joint revolute z coord q speed u; point p (1, 0, 0) }\n";

/// Compiles `output o = TEXT`, prints the IR expression, compiles the print, and checks
/// both IR expressions are equal. Returns the printed text.
fn round_trip(text: &str) -> String {
    let m = compile(&format!("{HEADER}output o = {text}\n"), "p.mdl")
        .unwrap_or_else(|d| panic!("{text}: {d}"));
    let printed = expr_to_string(&m, &m.outputs[0].expr);
    let m2 = compile(&format!("{HEADER}output o = {printed}\n"), "p.mdl")
        .unwrap_or_else(|d| panic!("{printed}: {d}"));
    assert_eq!(
        m.outputs[0].expr, m2.outputs[0].expr,
        "{text} printed as {printed}"
    );
    printed
}

#[test]
fn tricky_expressions() {
    let cases = [
        ("a - (b - c)", "a - (b - c)"),
        ("(a - b) - c", "a - b - c"),
        ("a / (b * c)", "a/(b*c)"),
        ("a / b * c", "a/b*c"),
        ("-(a + b)", "-(a + b)"),
        ("-a^2", "-a^2"),
        ("(-a)^2", "(-a)^2"),
        ("a^b^c", "a^b^c"),
        ("(a^b)^c", "(a^b)^c"),
        ("a^-1", "a^(-1)"),
        ("2*-a", "2*-a"),
        ("atan2(q, -u) + sin(t)*pi", "atan2(q, -u) + sin(t)*pi"),
        ("pos(k.p).x in k - vel(k).y", "pos(k.p).x in k - vel(k).y"),
        ("acc(k.cm).z in N * 2", "acc(k.cm).z*2"),
        ("max(0, -q) * 2 + min(a, b)", "max(0, -q)*2 + min(a, b)"),
        (
            "if(q - a >= -b, sign(u), abs(u))",
            "if(q - a >= -b, sign(u), abs(u))",
        ),
        ("-if(q < 1, 2, 3)^2", "-if(q < 1, 2, 3)^2"),
    ];
    for (text, want) in cases {
        assert_eq!(round_trip(text), want, "{text}");
    }
}

/// Random expression text over the names of `HEADER`.
fn expr_text() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        (0u32..100).prop_map(|v| format!("{}", v as f64 / 8.0)),
        Just("a".to_string()),
        Just("b".to_string()),
        Just("c".to_string()),
        Just("q".to_string()),
        Just("u".to_string()),
        Just("t".to_string()),
        Just("pi".to_string()),
        Just("angvel(k).z in k".to_string()),
        Just("pos(k.p).y".to_string()),
    ];
    leaf.prop_recursive(5, 40, 3, |inner| {
        prop_oneof![
            (inner.clone(), inner.clone(), 0..5usize).prop_map(|(x, y, op)| {
                let op = ["+", "-", "*", "/", "^"][op];
                format!("({x}) {op} ({y})")
            }),
            inner.clone().prop_map(|x| format!("-({x})")),
            inner.clone().prop_map(|x| format!("cos({x})")),
            (inner.clone(), inner.clone()).prop_map(|(x, y)| format!("atan2({x}, {y})")),
            (inner.clone(), inner.clone(), 0..2usize)
                .prop_map(|(x, y, f)| { format!("{}({x}, {y})", ["min", "max"][f]) }),
            inner.clone().prop_map(|x| format!("sign({x})")),
            (inner.clone(), inner.clone(), inner.clone(), 0..4usize).prop_map(|(x, y, z, c)| {
                let c = ["<", "<=", ">", ">="][c];
                format!("if({x} {c} {y}, {z}, {x})")
            }),
        ]
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 3000, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_expressions_round_trip(text in expr_text()) {
        round_trip(&text);
    }
}
