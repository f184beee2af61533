//! No input panics the compiler: random bytes, random token soup, and mutated valid models
//! (characters and lines deleted, inserted, duplicated) all give a model or diagnostics,
//! and the diagnostics render. Over 100,000 cases in all.

use proptest::prelude::*;
use std::path::Path;
use std::sync::OnceLock;

/// The number of cases: `default`, or `PROPTEST_CASES` when set (for quick local runs).
fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default)
}

/// Compiles and, on error, renders and queries every diagnostic (all of it must not panic).
fn exercise(src: &str) {
    match modeldsl::compile(src, "fuzz.mdl") {
        Ok(m) => {
            let _ = modeldsl::summary(&m);
        }
        Err(d) => {
            assert!(!d.is_empty(), "an error result without diagnostics");
            let text = d.render(false);
            assert!(text.starts_with("error: "), "{text}");
            for i in 0..d.len() {
                let (l, c) = d.line_col(i).unwrap();
                assert!(l >= 1 && c >= 1);
                assert!(!d.message(i).unwrap().is_empty());
            }
        }
    }
}

/// The valid models the mutations start from.
fn seeds() -> &'static Vec<String> {
    static SEEDS: OnceLock<Vec<String>> = OnceLock::new();
    SEEDS.get_or_init(|| {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut v = Vec::new();
        for dir in [root.join("../models"), root.join("fixtures/ok")] {
            let mut files: Vec<_> = std::fs::read_dir(dir)
                .unwrap()
                .map(|e| e.unwrap().path())
                .filter(|p| p.extension().is_some_and(|e| e == "mdl"))
                .collect();
            files.sort();
            for f in files {
                let s = std::fs::read_to_string(f).unwrap();
                assert!(modeldsl::compile(&s, "seed").is_ok());
                v.push(s);
            }
        }
        v
    })
}

const VOCAB: &[&str] = &[
    "model",
    "gravity",
    "off",
    "along",
    "param",
    "input",
    "body",
    "constraint",
    "init",
    "force",
    "moment",
    "output",
    "parent",
    "at",
    "orient",
    "joint",
    "mass",
    "cm",
    "inertia",
    "spring",
    "free",
    "damper",
    "point",
    "speed",
    "coord",
    "coords",
    "speeds",
    "driven",
    "revolute",
    "prismatic",
    "feather",
    "flap",
    "lag",
    "fixed",
    "between",
    "on",
    "vector",
    "in",
    "react",
    "length",
    "pos",
    "vel",
    "acc",
    "angvel",
    "angacc",
    "sin",
    "atan2",
    "sqrt",
    "N",
    "t",
    "pi",
    "x",
    "y",
    "z",
    "-z",
    "a",
    "b",
    "q",
    "k",
    "deg",
    "rpm",
    "N*m/rad",
    "kg*m^2",
    "0",
    "1",
    "2.5",
    "1e-3",
    "1e",
    "1.2.3",
    "(",
    ")",
    "[",
    "]",
    "{",
    "}",
    ",",
    ".",
    "=",
    "+",
    "-",
    "*",
    "/",
    "^",
    ";",
    "\n",
    "\n",
    "\n",
    "\"s\"",
    "\"",
    "#c\n",
    "$",
    "é",
];

/// One edit of a model's text.
#[derive(Clone, Debug)]
enum Edit {
    DeleteChars(usize, usize),
    InsertToken(usize, usize),
    DuplicateChars(usize, usize),
    DeleteLine(usize),
    DuplicateLine(usize),
    SwapLines(usize, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 1..12usize).prop_map(|(a, n)| Edit::DeleteChars(a, n)),
        (any::<usize>(), any::<usize>()).prop_map(|(a, t)| Edit::InsertToken(a, t)),
        (any::<usize>(), 1..40usize).prop_map(|(a, n)| Edit::DuplicateChars(a, n)),
        any::<usize>().prop_map(Edit::DeleteLine),
        any::<usize>().prop_map(Edit::DuplicateLine),
        (any::<usize>(), any::<usize>()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
    ]
}

/// Applies edits to bytes (so cuts may split UTF-8 characters; they are then replaced).
fn apply(src: &str, edits: &[Edit]) -> String {
    let mut b = src.as_bytes().to_vec();
    for e in edits {
        let len = b.len().max(1);
        match *e {
            Edit::DeleteChars(a, n) => {
                let a = a % len;
                let end = (a + n).min(b.len());
                b.drain(a.min(b.len())..end);
            }
            Edit::InsertToken(a, t) => {
                let a = a % (b.len() + 1);
                let tok = VOCAB[t % VOCAB.len()].as_bytes();
                b.splice(a..a, tok.iter().copied());
            }
            Edit::DuplicateChars(a, n) => {
                let a = a % len;
                let end = (a + n).min(b.len());
                let piece: Vec<u8> = b.get(a..end).unwrap_or_default().to_vec();
                b.splice(end..end, piece);
            }
            Edit::DeleteLine(i) | Edit::DuplicateLine(i) | Edit::SwapLines(i, _) => {
                let text = String::from_utf8_lossy(&b).to_string();
                let mut lines: Vec<&str> = text.split('\n').collect();
                let n = lines.len();
                let i = i % n;
                match *e {
                    Edit::DeleteLine(_) => {
                        lines.remove(i);
                    }
                    Edit::DuplicateLine(_) => lines.insert(i, lines[i]),
                    Edit::SwapLines(_, j) => lines.swap(i, j % n),
                    _ => {}
                }
                b = lines.join("\n").into_bytes();
            }
        }
    }
    String::from_utf8_lossy(&b).to_string()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(30_000), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        exercise(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn random_ascii_never_panics(s in "[ -~\n\t]{0,200}") {
        exercise(&s);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(30_000), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn token_soup_never_panics(toks in proptest::collection::vec(0..VOCAB.len(), 0..80), model_line in any::<bool>()) {
        let mut s = String::from(if model_line { "model m\n" } else { "" });
        for t in toks {
            s.push_str(VOCAB[t]);
            s.push(' ');
        }
        exercise(&s);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(20_000), failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn mutated_models_never_panic(seed in any::<usize>(), edits in proptest::collection::vec(edit(), 1..6)) {
        let seeds = seeds();
        let src = &seeds[seed % seeds.len()];
        exercise(&apply(src, &edits));
    }
}

#[test]
fn deep_nesting_is_an_error_not_a_stack_overflow() {
    for src in [
        format!(
            "model m\nparam a = {}1{}\n",
            "(".repeat(5000),
            ")".repeat(5000)
        ),
        format!("model m\nparam a = {}1\n", "-".repeat(5000)),
        format!("model m\nparam a = 2{}\n", "^2".repeat(5000)),
        format!(
            "model m\nparam a = {}1{}\n",
            "sin(".repeat(5000),
            ")".repeat(5000)
        ),
    ] {
        let d = modeldsl::compile(&src, "deep.mdl").unwrap_err();
        assert!(d.message(0).unwrap().contains("nested too deeply"), "{d}");
    }
    // Length is not depth: a flat sum of 300 terms is fine, one of 5000 is too long.
    let long = format!("model m\nparam a = 1{}\n", "+1".repeat(5000));
    let d = modeldsl::compile(&long, "long.mdl").unwrap_err();
    assert!(d.message(0).unwrap().contains("too long"), "{d}");
    let sum = format!("model m\nparam a = 1{}\n", "+1".repeat(299));
    assert_eq!(
        modeldsl::compile(&sum, "sum.mdl").unwrap().params[0].value,
        300.0
    );
    // Moderate nesting is fine.
    let ok = format!(
        "model m\nparam a = {}1{}\nparam b = 1{}\n",
        "(".repeat(50),
        ")".repeat(50),
        "+1".repeat(200)
    );
    let m = modeldsl::compile(&ok, "ok.mdl").unwrap();
    assert_eq!(m.params[1].value, 201.0);
}
