//! The command line's operating points (`equilibrium`, `--at`, `floquet --shoot`), the
//! time column of `simulate`, time-series inputs, and what a new user meets first:
//! `--set` on every command that takes a model, studies from any directory, PNG plots,
//! what each speed is, and distinct ANFIS columns. Each bad input is refused by name and
//! leaves the files that were there as they were.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn kanesim_in(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kanesim"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("kanesim runs")
}

fn kanesim(args: &[&str]) -> Output {
    kanesim_in(&workspace(), args)
}

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn model(name: &str) -> String {
    workspace()
        .join("models")
        .join(format!("{name}.mdl"))
        .display()
        .to_string()
}

fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn json(o: &Output) -> serde_json::Value {
    assert!(o.status.success(), "{}", stderr(o));
    serde_json::from_str(&stdout(o)).expect("JSON on stdout")
}

/// Asserts a refusal: exit status 1, every needle in the message, no panic.
fn assert_refused(o: &Output, needles: &[&str]) {
    assert_eq!(o.status.code(), Some(1), "{}", stderr(o));
    let e = stderr(o);
    assert!(!e.contains("panicked"), "{e}");
    for n in needles {
        assert!(e.contains(n), "`{n}` not in: {e}");
    }
}

/// The imaginary parts of the modes' eigenvalues of `modes --json`.
fn mode_omegas(doc: &serde_json::Value) -> Vec<f64> {
    doc["modes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|m| m["eigenvalue"][1].as_f64().unwrap())
        .collect()
}

#[test]
fn the_pendulum_at_its_equilibrium_has_the_exact_frequency() {
    let p = model("pendulum");
    let exact = (9.81f64 / 1.0).sqrt();
    // About the initial state (released at 10 degrees) the frequency is off, and said so.
    let o = kanesim(&["modes", &p, "--json"]);
    let w = mode_omegas(&json(&o));
    assert!((w[0] - exact).abs() > 1e-2, "{w:?}");
    assert!(stderr(&o).contains("not an equilibrium"), "{}", stderr(&o));
    assert!(stderr(&o).contains("--at equilibrium"), "{}", stderr(&o));
    // About the equilibrium: sqrt(g/l) to 1e-12, and no warning.
    let o = kanesim(&["modes", &p, "--at", "equilibrium", "--json"]);
    let w = mode_omegas(&json(&o));
    assert!((w[0] - exact).abs() < 1e-12, "{w:?} vs {exact}");
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
    // Other lengths too: sqrt(g/l) for l = 2.5.
    let o = kanesim(&[
        "modes",
        &p,
        "--set",
        "l=2.5",
        "--at",
        "equilibrium",
        "--json",
    ]);
    let w = mode_omegas(&json(&o));
    assert!((w[0] - (9.81f64 / 2.5).sqrt()).abs() < 1e-12, "{w:?}");
}

#[test]
fn equilibrium_json_is_an_operating_point_for_linearize_modes_and_campbell() {
    let dir = tempfile::tempdir().unwrap();
    let eq = dir.path().join("eq.json");
    let e = eq.display().to_string();
    let p = model("pendulum");
    let o = kanesim(&["equilibrium", &p, "--json", "--out", &e]);
    assert!(o.status.success(), "{}", stderr(&o));
    let doc: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&eq).unwrap()).unwrap();
    assert_eq!(doc["model"], "pendulum");
    assert!(doc["coordinates"]["theta"].as_f64().unwrap().abs() < 1e-12);
    assert!(doc["residual"].as_f64().unwrap() <= 1e-9);
    let before = std::fs::read(&eq).unwrap();
    let o = kanesim(&["modes", &p, "--at", &e, "--json"]);
    let w = mode_omegas(&json(&o));
    assert!((w[0] - 9.81f64.sqrt()).abs() < 1e-12, "{w:?}");
    let o = kanesim(&["linearize", &p, "--at", &e]);
    let a = &json(&o)["A"];
    assert!((a[1][0].as_f64().unwrap() + 9.81).abs() < 1e-12, "{a}");
    // The file is an input: linearize --out onto it is refused, the file kept.
    let o = kanesim(&["linearize", &p, "--at", &e, "--out", &e]);
    assert_refused(&o, &["--out", "refusing to overwrite"]);
    assert_eq!(std::fs::read(&eq).unwrap(), before);
    let svg = dir.path().join("c.svg").display().to_string();
    let o = kanesim(&[
        "campbell",
        &p,
        "--param",
        "l",
        "--from",
        "1",
        "--to",
        "2",
        "--steps",
        "3",
        "--at",
        "equilibrium",
        "--out",
        &svg,
        "--json",
    ]);
    let doc = json(&o);
    let f0 = doc["tracks"][0]["points"][0]["mode"]["eigenvalue"][1]
        .as_f64()
        .unwrap();
    assert!((f0 - 9.81f64.sqrt()).abs() < 1e-12, "{f0}");
    assert!(!stderr(&o).contains("warning"), "{}", stderr(&o));
}

#[test]
fn campbell_writes_svg_or_png_by_the_out_extension() {
    let dir = tempfile::tempdir().unwrap();
    let p = model("pendulum");
    let sweep = ["campbell", &p, "--param", "l", "--from", "1", "--to", "2"];
    let mut pictures = Vec::new();
    for name in ["c.svg", "c.png"] {
        let out = dir.path().join(name).display().to_string();
        let mut args = sweep.to_vec();
        args.extend(["--steps", "3", "--out", &out]);
        let o = kanesim(&args);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
        pictures.push(std::fs::read(&out).unwrap());
    }
    assert!(pictures[0].starts_with(b"<svg width=\"1000\" height=\"650\""));
    let png = &pictures[1];
    assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "PNG signature");
    // The IHDR chunk: width and height, big-endian, after the signature and its header.
    assert_eq!(&png[12..16], b"IHDR");
    let be = |k: usize| u32::from_be_bytes(png[k..k + 4].try_into().unwrap());
    assert_eq!((be(16), be(20)), (1000, 650));
    let jpg = dir.path().join("c.jpg").display().to_string();
    let mut args = sweep.to_vec();
    args.extend(["--out", &jpg]);
    assert_refused(&kanesim(&args), &["--out", "c.jpg", ".svg or .png"]);
    assert!(!dir.path().join("c.jpg").exists());
}

#[test]
fn equilibrium_holds_the_coordinates_not_named_in_free() {
    let o = kanesim(&[
        "equilibrium",
        &model("double_pendulum"),
        "--set",
        "theta1=0.3",
        "--free",
        "theta2",
        "--json",
    ]);
    let doc = json(&o);
    assert_eq!(doc["coordinates"]["theta1"], 0.3);
    // The lower link hangs straight down under the held upper one.
    let t2 = doc["coordinates"]["theta2"].as_f64().unwrap();
    assert!((t2 + 0.3).abs() < 1e-9, "{t2}");
    assert_eq!(doc["free"], serde_json::json!(["theta2"]));
}

#[test]
fn equilibrium_refuses_what_it_cannot_do_by_name() {
    let cart = model("pendulum_cart");
    // A constant push on a cart has no equilibrium.
    let o = kanesim(&["equilibrium", &cart, "--set", "F=2"]);
    assert_refused(
        &o,
        &["no equilibrium of `pendulum_cart`", "largest residual"],
    );
    let o = kanesim(&["equilibrium", &cart, "--free", "nope"]);
    assert_refused(&o, &["--free nope", "not a free coordinate", "q1"]);
    let o = kanesim(&["equilibrium", &cart, "--tol", "-1"]);
    assert_refused(&o, &["--tol", "-1"]);
}

#[test]
fn a_bad_operating_point_file_is_named() {
    let dir = tempfile::tempdir().unwrap();
    let p = model("pendulum");
    let write = |name: &str, text: &str| {
        let f = dir.path().join(name);
        std::fs::write(&f, text).unwrap();
        f.display().to_string()
    };
    let other = write(
        "other.json",
        r#"{"model": "double_pendulum", "coordinates": {}, "speeds": {}}"#,
    );
    let o = kanesim(&["modes", &p, "--at", &other]);
    assert_refused(&o, &[&other, "of model `double_pendulum`, not `pendulum`"]);
    let missing = write(
        "missing.json",
        r#"{"model": "pendulum", "coordinates": {"theta": 0}, "speeds": {}}"#,
    );
    let o = kanesim(&["linearize", &p, "--at", &missing]);
    assert_refused(&o, &[&missing, "speeds.omega"]);
    let broken = write("broken.json", "{\"model\": ");
    let o = kanesim(&["modes", &p, "--at", &broken]);
    assert_refused(&o, &[&broken, "not JSON"]);
    let o = kanesim(&["modes", &p, "--at", "nowhere.json"]);
    assert_refused(&o, &["--at nowhere.json", "cannot read"]);
}

#[test]
fn floquet_says_when_its_orbit_is_not_periodic_and_shoots_for_one() {
    let m = model("rotor_flap");
    let o = kanesim(&["floquet", &m, "--period-of", "psi", "--json"]);
    let doc = json(&o);
    assert_eq!(doc["periodic"], false);
    assert!(stderr(&o).contains("not periodic"), "{}", stderr(&o));
    assert!(stderr(&o).contains("--shoot"), "{}", stderr(&o));
    let o = kanesim(&["floquet", &m, "--period-of", "psi", "--shoot", "--json"]);
    let doc = json(&o);
    assert_eq!(doc["periodic"], true, "{}", stderr(&o));
    assert!(stderr(&o).contains("shooting"), "{}", stderr(&o));
    assert!(!stderr(&o).contains("not periodic"), "{}", stderr(&o));
}

/// `--shoot` knows no model: on the hovering Calibre 3 it leaves out exactly the
/// coordinates the equations do not contain (the free fuselage's position, with gravity
/// balanced) and finds the orbit that closes.
#[test]
fn floquet_shoots_for_the_helicopter_orbit_knowing_only_its_equations() {
    let m = model("calibre3");
    let o = kanesim(&["floquet", &m, "--period-of", "psi", "--shoot", "--json"]);
    let doc = json(&o);
    assert_eq!(doc["periodic"], true, "{}", stderr(&o));
    // The three neutral positions give three multipliers of exactly 1.
    let ones = doc["multipliers"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|m| (m["modulus"].as_f64().unwrap() - 1.0).abs() < 1e-12)
        .count();
    assert_eq!(ones, 3, "{}", stdout(&o));
}

#[test]
fn the_time_column_is_the_decimal_grid_and_ends_at_t_end() {
    let o = kanesim(&[
        "simulate",
        &model("pendulum"),
        "--t-end",
        "0.35",
        "--dt-out",
        "0.1",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let times: Vec<String> = stdout(&o)
        .lines()
        .skip(1)
        .map(|l| l.split(',').next().unwrap().to_string())
        .collect();
    assert_eq!(times, ["0", "0.1", "0.2", "0.3", "0.35"]);
    // A dividing interval has no extra row.
    let o = kanesim(&[
        "simulate",
        &model("pendulum"),
        "--t-end",
        "0.3",
        "--dt-out",
        "0.1",
    ]);
    let last = stdout(&o).lines().last().unwrap().to_string();
    assert!(last.starts_with("0.3,"), "{last}");
    assert_eq!(stdout(&o).lines().count(), 5);
}

#[test]
fn an_input_series_drives_an_input_and_its_range_is_checked() {
    let dir = tempfile::tempdir().unwrap();
    let csv = dir.path().join("push.csv");
    std::fs::write(&csv, "t,F\n0,0\n0.5,1\n1,1\n").unwrap();
    let spec = format!("F={}", csv.display());
    let cart = model("pendulum_cart");
    let run = |interp: &str| {
        let o = kanesim(&[
            "simulate", &cart, "--t-end", "1", "--dt-out", "0.5", "--input", &spec, "--interp",
            interp,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        stdout(&o)
    };
    let (linear, cubic) = (run("linear"), run("cubic"));
    assert_ne!(linear, cubic);
    // Pushed, the cart moves (s at t = 1 is positive).
    let last = linear.lines().last().unwrap();
    let s: f64 = last.split(',').nth(1).unwrap().parse().unwrap();
    assert!(s > 1e-3, "{last}");
    // Beyond the series: an error naming the file and the time.
    let o = kanesim(&["simulate", &cart, "--t-end", "2", "--input", &spec]);
    assert_refused(&o, &[&csv.display().to_string(), "time 2 s", "[0, 1] s"]);
}

#[test]
fn set_works_on_check_and_equations() {
    let p = model("pendulum");
    let o = kanesim(&["check", &p, "--set", "m=3", "--json"]);
    let doc = json(&o);
    assert_eq!(doc["params"][0]["value"], 3.0);
    let o = kanesim(&["check", &p, "--set", "m=-1"]);
    assert_refused(&o, &["--set m=-1", "negative mass", "pendulum.mdl:24:11"]);
    let o = kanesim(&["check", &p, "--set", "zz=1"]);
    assert_refused(&o, &["`zz` is not a parameter"]);
    let o = kanesim(&[
        "equations",
        &p,
        "--set",
        "theta=0.123456",
        "--format",
        "rust",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stdout(&o).contains("INITIAL_STATE: [f64; N_STATES] = [0.123456, 0.0]"),
        "the initial value is in the defaults"
    );
    let o = kanesim(&["equations", &p, "--set", "m=abc"]);
    assert_refused(&o, &["--set m=abc", "not a number"]);
}

#[test]
fn check_says_what_each_speed_is() {
    let o = kanesim(&["check", &model("calibre3")]);
    let s = stdout(&o);
    assert!(s.contains("fuselage_vx    the rate of fuselage_x"), "{s}");
    assert!(
        s.contains(
            "fuselage_wx    angular velocity of fuselage relative to N about the body's x axis"
        ),
        "{s}"
    );
    assert!(!s.contains("fuselage_yaw   speed fuselage_wx"), "{s}");
    assert!(s.contains("u_beta1        the rate of beta1"), "{s}");
}

#[test]
fn anfis_eval_keeps_the_truth_and_the_prediction_apart() {
    let dir = tempfile::tempdir().unwrap();
    let data = dir.path().join("d.csv");
    let mut text = String::from("x,y\n");
    for k in 0..40 {
        let x = k as f64 / 39.0;
        text.push_str(&format!("{x},{}\n", (3.0 * x).sin()));
    }
    std::fs::write(&data, &text).unwrap();
    let fis = dir.path().join("f.json");
    let d = data.display().to_string();
    let f = fis.display().to_string();
    let o = kanesim(&[
        "anfis", "train", &d, "--output", "y", "--out", &f, "--epochs", "5",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = kanesim(&["anfis", "eval", &f, &d]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(stdout(&o).lines().next().unwrap(), "x,y,y_pred");
    // The truth is the data's own column, row by row.
    let out = stdout(&o);
    for (got, want) in out.lines().zip(text.lines()).skip(1) {
        let (g, w): (Vec<&str>, Vec<&str>) = (got.split(',').collect(), want.split(',').collect());
        assert_eq!(g[..2], w[..2], "{got} vs {want}");
    }
    // Without the truth, only the prediction.
    let inputs = dir.path().join("x.csv");
    std::fs::write(&inputs, "x\n0.5\n").unwrap();
    let o = kanesim(&["anfis", "eval", &f, &inputs.display().to_string()]);
    assert_eq!(stdout(&o).lines().next().unwrap(), "x,y_pred");
}

#[test]
fn a_study_runs_from_any_directory_on_the_compiled_in_model() {
    let dir = tempfile::tempdir().unwrap();
    let o = kanesim_in(
        dir.path(),
        &[
            "study",
            "vibration",
            "--no-sweeps",
            "--t-end",
            "0.6",
            "--sweep-t-end",
            "0.6",
            "--skip",
            "0.1",
            "--out",
            "vib",
            "--set",
            "k_lag=900",
            "--plots",
            "png",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(dir.path().join("vib/report.md").exists());
    // `--plots png`: PNG pictures, and the report shows those.
    for stem in ["time_x", "time_z", "spectrum_x", "spectrum_z"] {
        let png = std::fs::read(dir.path().join(format!("vib/{stem}.png"))).unwrap();
        assert!(png.starts_with(b"\x89PNG\r\n\x1a\n"), "{stem}.png");
        assert!(!dir.path().join(format!("vib/{stem}.svg")).exists());
    }
    let report = std::fs::read_to_string(dir.path().join("vib/report.md")).unwrap();
    assert!(report.contains("(spectrum_x.png)") && !report.contains(".svg"));
    assert!(!stderr(&o).contains("error"), "{}", stderr(&o));
    let o = kanesim_in(dir.path(), &["study", "stability", "--plots", "jpg"]);
    assert_refused(&o, &["--plots", "jpg", "svg", "png"]);
    // A model that is not there is named, with one `error: `.
    let o = kanesim_in(dir.path(), &["study", "vibration", "--model", "nope.mdl"]);
    assert_refused(&o, &["cannot read nope.mdl"]);
    assert!(!stderr(&o).contains("error: error:"), "{}", stderr(&o));
    let o = kanesim_in(dir.path(), &["study", "vibration", "--set", "nope=1"]);
    assert_refused(&o, &["--set nope=1", "`nope` is not a parameter"]);
    assert!(!dir.path().join("results").exists());
}

#[test]
fn stability_isolation_and_all_studies_refuse_a_set_by_name_before_any_work() {
    let dir = tempfile::tempdir().unwrap();
    let cases: [(&[&str], &[&str]); 5] = [
        (
            &["study", "all", "--set", "nope=1"],
            &["--set nope=1", "`nope` is not a parameter", "`calibre3`"],
        ),
        (
            &["study", "stability", "--set", "nope=1"],
            &["--set nope=1", "`nope` is not a parameter", "`calibre3`"],
        ),
        (
            &[
                "stability",
                "map",
                "lag_damping_flap_hover",
                "--set",
                "k_gz=x",
                "--out",
                "m.json",
            ],
            &["--set k_gz=x", "`x` is not a number"],
        ),
        // The platform's isolator stiffness is no parameter of the helicopter.
        (
            &["study", "isolation", "--set", "k_z=4000"],
            &["--set k_z=4000", "`k_z` is not a parameter", "`calibre3`"],
        ),
        (
            &["study", "isolation", "--set", "Mb"],
            &["--set Mb", "expected NAME=VALUE"],
        ),
    ];
    for (args, needles) in cases {
        let o = kanesim_in(dir.path(), args);
        assert_refused(&o, needles);
        assert!(!stderr(&o).contains("error: error:"), "{}", stderr(&o));
    }
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
}
