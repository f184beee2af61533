//! The `kanesim` command line against its reference (`docs/CLI.md`): exit statuses,
//! stdout formats, engine selection, `--set`, atomic output, errors with file:line:col.
//! (These live in `sim/tests` because Cargo gives the binary's path only to the tests of
//! the package that builds it.)

use std::path::PathBuf;
use std::process::{Command, Output};

fn kanesim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kanesim"))
        .args(args)
        .current_dir(workspace())
        .output()
        .expect("kanesim runs")
}

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

#[test]
fn check_summarises_calibre3() {
    let o = kanesim(&["check", "models/calibre3.mdl"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let s = stdout(&o);
    for want in [
        "fuselage_x",
        "beta_t1",
        "psi",
        "theta_t1",
        "degrees of freedom (14)",
    ] {
        assert!(s.contains(want), "summary lacks `{want}`:\n{s}");
    }
    let j = kanesim(&["check", "models/pendulum.mdl", "--json"]);
    let ir: serde_json::Value = serde_json::from_str(&stdout(&j)).unwrap();
    assert_eq!(ir["name"], "pendulum");
}

#[test]
fn bad_model_names_file_line_and_column_and_exits_1() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.mdl");
    std::fs::write(&path, "model bad\nparam m = 2 furlongs\n").unwrap();
    let o = kanesim(&["eval", path.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("bad.mdl:2:"), "no file:line:col in:\n{e}");
    assert!(!e.contains("panicked"), "{e}");
}

#[test]
fn unknown_subcommand_or_option_exits_1() {
    assert_eq!(kanesim(&["frobnicate"]).status.code(), Some(1));
    assert_eq!(
        kanesim(&["check", "models/pendulum.mdl", "--nope"])
            .status
            .code(),
        Some(1)
    );
    assert_eq!(kanesim(&["--help"]).status.code(), Some(0));
}

#[test]
fn eval_prints_the_contract_json_and_engines_agree() {
    let mut docs = Vec::new();
    for engine in ["generated", "interpreted"] {
        let o = kanesim(&[
            "eval",
            "models/double_pendulum.mdl",
            "--engine",
            engine,
            "--set",
            "theta1=0.3",
            "--time",
            "0.5",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(stderr(&o).contains(&format!("{engine} engine")));
        let v: serde_json::Value = serde_json::from_str(&stdout(&o)).unwrap();
        for key in [
            "coordinates",
            "speeds",
            "q",
            "u",
            "qdot",
            "udot",
            "mass_matrix",
            "forcing",
            "outputs",
        ] {
            assert!(v.get(key).is_some(), "eval JSON lacks `{key}`");
        }
        assert_eq!(v["q"][0], 0.3);
        docs.push(v);
    }
    let (a, b) = (
        docs[0]["udot"][0].as_f64().unwrap(),
        docs[1]["udot"][0].as_f64().unwrap(),
    );
    assert!((a - b).abs() < 1e-12 * a.abs().max(1.0));
    // M udot = f holds for the printed numbers.
    let m = &docs[0]["mass_matrix"];
    let f = &docs[0]["forcing"];
    for r in 0..2 {
        let lhs: f64 = (0..2)
            .map(|c| m[r][c].as_f64().unwrap() * docs[0]["udot"][c].as_f64().unwrap())
            .sum();
        assert!((lhs - f[r].as_f64().unwrap()).abs() < 1e-12);
    }
}

#[test]
fn simulate_writes_csv_atomically_with_the_contract_header() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run.csv");
    let o = kanesim(&[
        "simulate",
        "models/pendulum.mdl",
        "--t-end",
        "1",
        "--dt-out",
        "0.1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&out).unwrap();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("t,theta,omega,x_bob,z_bob,energy"));
    assert_eq!(lines.count(), 11);
    let leftovers: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
    assert_eq!(leftovers.len(), 1, "a temporary file was left behind");
    let rk4 = kanesim(&[
        "simulate",
        "models/pendulum.mdl",
        "--t-end",
        "1",
        "--method",
        "rk4",
    ]);
    assert_eq!(
        rk4.status.code(),
        Some(1),
        "rk4 without --dt must be refused"
    );
}

#[test]
fn equations_render_markdown_and_rust() {
    let md = kanesim(&["equations", "models/rotor_lag.mdl"]);
    assert!(stdout(&md).contains("## Mass matrix"));
    let rs = kanesim(&["equations", "models/rotor_lag.mdl", "--format", "rust"]);
    let code = stdout(&rs);
    assert!(code.contains("pub fn rhs("));
    syn::parse_file(&code).expect("the emitted Rust parses");
}

#[test]
fn a_singular_model_stops_with_the_time_and_keeps_the_samples() {
    let dir = tempfile::tempdir().unwrap();
    let model = dir.path().join("massless.mdl");
    // A massless slider has a zero mass matrix.
    std::fs::write(
        &model,
        "model massless\nbody b {\n  parent N\n  joint prismatic x coord s\n}\n",
    )
    .unwrap();
    let out = dir.path().join("out.csv");
    let o = kanesim(&[
        "simulate",
        model.to_str().unwrap(),
        "--t-end",
        "1",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let e = stderr(&o);
    assert!(e.contains("t = 0") && e.contains("singular"), "{e}");
    // The samples before the failure are kept under a name that says they are partial.
    assert!(e.contains("out.partial.csv"), "{e}");
    assert!(!out.exists());
    assert!(
        std::fs::read_to_string(dir.path().join("out.partial.csv"))
            .unwrap()
            .starts_with("t,s,u_s")
    );
}
