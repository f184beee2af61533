//! The bodies of the fuzz targets: each takes arbitrary bytes and checks that the code
//! under test gives a result or a clean error, never a panic, and that the error is
//! bounded in size. The libFuzzer harness (`libfuzzer/`, built with a nightly toolchain,
//! see `FUZZING.md`) calls them, and `tests/replay.rs` replays the kept corpus and every
//! finding through them on the stable toolchain.

mod engines;

pub use engines::{derive_engines, model_of};
use sim::model::Values;

/// The largest rendering of a model's diagnostics: at most 20 are shown, each without
/// its source line when that line is longer than 400 characters.
pub const MAX_RENDERED: usize = 64 * 1024;

/// The model text target: parsing, checking and lowering arbitrary text.
pub fn model_text(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    match modeldsl::compile(&text, "fuzz.mdl") {
        Ok(model) => {
            let _ = modeldsl::summary(&model);
        }
        Err(d) => {
            assert!(!d.is_empty(), "an error without diagnostics");
            let rendered = d.render(false);
            assert!(rendered.starts_with("error: "), "{rendered}");
            assert!(
                rendered.len() <= MAX_RENDERED,
                "{} bytes of diagnostics",
                rendered.len()
            );
            for i in 0..d.len() {
                let (line, col) = d.line_col(i).expect("every diagnostic has a place");
                assert!(line >= 1 && col >= 1);
            }
        }
    }
}

/// The CSV target: the one CSV reader of the crate on arbitrary text.
pub fn csv_text(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    match sim::io::parse_csv(&text) {
        Ok(table) => {
            assert!(table.n_rows() > 0, "a table without rows");
            assert_eq!(table.rows().len(), table.n_rows());
            let mut previous_line = 1;
            for (k, row) in table.rows().enumerate() {
                assert!(table.line(k) > previous_line, "line numbers increase");
                previous_line = table.line(k);
                assert_eq!(row.len(), table.header.len());
                assert!(row.iter().all(|v| v.is_finite()), "{row:?}");
            }
        }
        Err(e) => {
            let message = e.to_string();
            assert!(!message.is_empty());
            // Fields and names are elided in messages (a finding of this target).
            assert!(message.len() <= 300, "{message}");
        }
    }
}

/// The model the `--set` target changes: every kind of name (parameters with a mass and
/// an inertia, an input, coordinates, speeds).
pub const SET_MODEL: &str = "model fuzz\n\
param m = 2 kg\n\
param Ixx = 0.2\n\
param Iyy = 0.3\n\
param Izz = 0.4\n\
param l = 0.5 m\n\
param w = m * l\n\
input F = 0 N\n\
gravity 9.81 along -z\n\
body arm {\n\
  parent N\n\
  joint revolute y coord theta speed omega\n\
  mass m\n\
  cm (0, 0, -l)\n\
  inertia (Ixx, Iyy, Izz)\n\
}\n\
init theta = 0.1\n";

/// The `--set` target: `NAME=VALUE` assignments (one per line) applied to [`SET_MODEL`]
/// as the command line applies them, then the model's own checks at the values set.
pub fn set_value(data: &[u8]) {
    let text = String::from_utf8_lossy(data);
    let ir = modeldsl::compile(SET_MODEL, "set.mdl").expect("the target's model compiles");
    let mut values = Values::defaults(&ir);
    let mut overrides = Vec::new();
    for assignment in text.lines().take(16) {
        match values.set_str(&ir, assignment) {
            Ok(()) => {
                let (name, value) = assignment.split_once('=').expect("a set has a `=`");
                let value: f64 = value.trim().parse().expect("a set value parses");
                assert!(value.is_finite());
                if ir.param_index(name.trim()).is_some() {
                    overrides.push((name.trim().to_string(), value));
                }
            }
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    }
    assert!(values.params.iter().all(|v| v.is_finite()), "{values:?}");
    match modeldsl::compile_with_params(SET_MODEL, "set.mdl", &overrides) {
        Ok(_) => {
            // The checks passed: the mass is positive and the inertia a rigid body's.
            let get = |n: &str| overrides.iter().rev().find(|(k, _)| k == n).map(|p| p.1);
            let m = get("m").unwrap_or(2.0);
            assert!(m > 0.0, "mass {m} accepted");
            let [a, b, c] =
                [("Ixx", 0.2), ("Iyy", 0.3), ("Izz", 0.4)].map(|(n, d)| get(n).unwrap_or(d));
            let tol = 1e-6 * a.abs().max(b.abs()).max(c.abs());
            assert!(a + b >= c - tol && b + c >= a - tol && a + c >= b - tol);
            assert!(a >= -tol && b >= -tol && c >= -tol);
        }
        Err(d) => assert!(d.render(false).starts_with("error: ")),
    }
}

/// A fuzz target: its name (that of its corpus folder) and its body.
pub struct Target {
    /// The name, as the harness and the corpus folders know it.
    pub name: &'static str,
    /// The body, run on one input.
    pub run: fn(&[u8]),
}

/// Every target.
pub const TARGETS: [Target; 4] = [
    Target {
        name: "model_text",
        run: model_text,
    },
    Target {
        name: "csv_text",
        run: csv_text,
    },
    Target {
        name: "set_value",
        run: set_value,
    },
    Target {
        name: "derive_engines",
        run: derive_engines,
    },
];
