//! `kanesim fmu` checked by a real FMI importer: FMPy (PyPI `fmpy`) validates the FMUs and
//! simulates them — Model Exchange with its CVode, Co-Simulation with the FMU's own
//! integrator — and every state and output must match `kanesim simulate` to 1e-6 (relative
//! to the value's size, at least 1) over 1 s, also with start values changed through FMI
//! and with an input driven by a series.
//!
//! The client is `tests/fmu/fmpy_client.py`, run by the Python of `KANESIM_FMPY_PYTHON`
//! (`.ci/run` makes a venv with FMPy and exports it) or else of `target/fmpy-venv`. Under
//! `CI=true` a missing FMPy fails the tests; elsewhere they are ignored (the build script
//! probes for FMPy, see `kanesim-test-tools`). Each FMU is built once per run, the builds sharing one cargo target folder.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};
use std::sync::Mutex;

fn workspace() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn scratch() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("fmu");
    std::fs::create_dir_all(&dir).expect("scratch folder");
    dir
}

fn kanesim(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_kanesim"))
        .args(args)
        .current_dir(workspace())
        // The FMU builds share one target folder, so the run-time compiles once.
        .env("CARGO_TARGET_DIR", scratch().join("cargo-target"))
        .output()
        .expect("kanesim runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// The Python with FMPy. A test that calls this is ignored when the build script found
/// no FMPy (outside CI); if FMPy went missing since, the test fails saying so.
fn python() -> PathBuf {
    let root = workspace();
    if let Some(why) = kanesim_test_tools::missing(kanesim_test_tools::Tool::Fmpy, &root) {
        panic!("the FMU tests cannot run: {why}");
    }
    kanesim_test_tools::fmpy_python(&root)
}

static BUILT: Mutex<Option<HashMap<String, PathBuf>>> = Mutex::new(None);

/// The FMU of `models/STEM.mdl`, built on first use.
fn fmu(stem: &str) -> PathBuf {
    let mut built = BUILT.lock().unwrap_or_else(|e| e.into_inner());
    let map = built.get_or_insert_with(HashMap::new);
    if let Some(p) = map.get(stem) {
        return p.clone();
    }
    let out = scratch().join(format!("{stem}.fmu"));
    let model = format!("models/{stem}.mdl");
    let o = kanesim(&["fmu", &model, "--out", out.to_str().unwrap()]);
    assert!(
        o.status.success(),
        "kanesim fmu {model}: {}",
        text(&o.stderr)
    );
    map.insert(stem.to_string(), out.clone());
    out
}

/// Samples by column name, with the time column.
struct Table {
    names: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn parse(csv: &str) -> Table {
        let mut lines = csv.lines();
        let names = lines
            .next()
            .expect("a header")
            .split(',')
            .map(str::to_string)
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|v| v.parse().expect("a number")).collect())
            .collect();
        Table { names, rows }
    }

    fn column(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
}

/// `kanesim simulate` over 1 s at tight tolerances, with extra arguments.
fn reference(model: &str, extra: &[&str]) -> Table {
    let mut args = vec![
        "simulate", model, "--t-end", "1", "--dt-out", "0.01", "--rtol", "1e-11", "--atol", "1e-13",
    ];
    args.extend_from_slice(extra);
    let o = kanesim(&args);
    assert!(o.status.success(), "kanesim simulate: {}", text(&o.stderr));
    Table::parse(&text(&o.stdout))
}

/// FMPy's simulation of `fmu` over 1 s: `kind` is `ModelExchange` (CVode at a relative
/// tolerance of 1e-11, sampled every millisecond: CVode takes at most 500 steps between
/// samples, and the Calibre 3's tail rotor needs more at that tolerance) or `CoSimulation`
/// (the FMU's DOPRI5 at 1e-10, one communication step per 10 ms sample).
fn fmpy(python: &Path, fmu: &Path, kind: &str, extra: &[&str]) -> Table {
    let (interval, rtol) = if kind == "ModelExchange" {
        ("0.001", "1e-11")
    } else {
        ("0.01", "1e-10")
    };
    let out = scratch().join(format!(
        "{}-{kind}-{}.csv",
        fmu.file_stem().unwrap().to_string_lossy(),
        extra.join("_").replace(['/', '=', '.'], "-")
    ));
    let o = Command::new(python)
        .arg(workspace().join("sim/kanesim/tests/fmu/fmpy_client.py"))
        .args(["simulate", fmu.to_str().unwrap(), "--fmi-type", kind])
        .args(["--stop", "1", "--interval", interval, "--rtol", rtol])
        .args(extra)
        .arg("--out")
        .arg(&out)
        .output()
        .expect("python runs");
    assert!(
        o.status.success(),
        "FMPy {kind}: {}{}",
        text(&o.stdout),
        text(&o.stderr)
    );
    Table::parse(&std::fs::read_to_string(&out).expect("FMPy's CSV"))
}

/// Every column of `fmu` (FMPy) matches the same column of `reference` (kanesim) at the
/// same time, to 1e-6 relative to the value's size (at least 1); every reference column
/// is compared, at all 101 sample times of the reference.
fn assert_matches(what: &str, fmu: &Table, reference: &Table) {
    let mut compared = 0;
    let mut worst = (0.0f64, String::new());
    for row in &fmu.rows {
        let t = row[0];
        let Some(r) = reference.rows.iter().find(|r| (r[0] - t).abs() < 1e-9) else {
            continue;
        };
        compared += 1;
        for (k, name) in reference.names.iter().enumerate().skip(1) {
            let j = fmu
                .column(name)
                .unwrap_or_else(|| panic!("{what}: FMPy recorded no `{name}`"));
            let err = (row[j] - r[k]).abs() / r[k].abs().max(1.0);
            if err > worst.0 {
                worst = (
                    err,
                    format!("`{name}` at t = {t}: FMU {} vs kanesim {}", row[j], r[k]),
                );
            }
        }
    }
    assert_eq!(compared, 101, "{what}: sample times in common");
    assert!(
        worst.0 <= 1e-6,
        "{what}: worst difference {:.3e}, {}",
        worst.0,
        worst.1
    );
    eprintln!("{what}: worst relative difference {:.3e}", worst.0);
}

#[test]
#[cfg_attr(
    kanesim_missing_fmpy,
    ignore = "needs FMPy (set KANESIM_FMPY_PYTHON or run .ci/run)"
)]
fn fmpy_finds_no_problem_in_the_fmus() {
    let py = python();
    for stem in ["pendulum", "calibre3", "pendulum_cart"] {
        let path = fmu(stem);
        let o = Command::new(&py)
            .arg(workspace().join("sim/kanesim/tests/fmu/fmpy_client.py"))
            .arg("validate")
            .arg(&path)
            .output()
            .expect("python runs");
        assert!(
            o.status.success() && o.stdout.is_empty(),
            "{stem}: FMPy found problems:\n{}{}",
            text(&o.stdout),
            text(&o.stderr)
        );
    }
}

#[test]
#[cfg_attr(
    kanesim_missing_fmpy,
    ignore = "needs FMPy (set KANESIM_FMPY_PYTHON or run .ci/run)"
)]
fn fmpy_reads_the_units_of_the_states_and_their_derivatives() {
    let py = python();
    let expected: [(&str, &[(&str, &str)]); 3] = [
        (
            "pendulum",
            &[
                ("theta", "rad"),
                ("omega", "rad/s"),
                ("der(theta)", "rad/s"),
                ("der(omega)", "rad/s^2"),
                ("l", "m"),
            ],
        ),
        (
            "pendulum_cart",
            &[
                ("s", "m"),
                ("v", "m/s"),
                ("der(s)", "m/s"),
                ("der(v)", "m/s^2"),
                ("q1", "rad"),
                ("der(u1)", "rad/s^2"),
            ],
        ),
        // The free fuselage: translations in m, Euler angles in rad; the speeds are the
        // velocity (m/s) and the body's angular velocity (rad/s).
        (
            "calibre3",
            &[
                ("fuselage_x", "m"),
                ("fuselage_roll", "rad"),
                ("fuselage_vz", "m/s"),
                ("der(fuselage_vz)", "m/s^2"),
                ("xi1", "rad"),
            ],
        ),
    ];
    for (stem, units) in expected {
        let o = Command::new(&py)
            .arg(workspace().join("sim/kanesim/tests/fmu/fmpy_client.py"))
            .arg("units")
            .arg(fmu(stem))
            .output()
            .expect("python runs");
        assert!(o.status.success(), "{stem}: {}", text(&o.stderr));
        let out = text(&o.stdout);
        let read: HashMap<&str, &str> = out.lines().filter_map(|l| l.split_once(' ')).collect();
        for (name, unit) in units {
            assert_eq!(read.get(name), Some(unit), "{stem}: the unit of {name}");
        }
        // Every unit a variable uses is defined in UnitDefinitions.
        for line in out.lines().filter(|l| !l.starts_with("unit ")) {
            let (_, unit) = line.split_once(' ').unwrap();
            assert!(
                unit == "-" || out.contains(&format!("unit {unit}\n")),
                "{line}"
            );
        }
    }
}

#[test]
fn the_fmu_ships_the_rust_its_binary_was_compiled_from() {
    // No FMPy needed: the archive itself.
    let path = fmu("pendulum");
    let file = std::fs::File::open(&path).expect("the FMU");
    let mut zip = zip::ZipArchive::new(file).expect("a zip archive");
    let names: Vec<String> = zip
        .file_names()
        .map(|n| n.expect("a file name").into_owned())
        .collect();
    for want in [
        "modelDescription.xml",
        "sources/README.md",
        "sources/Cargo.toml",
        "sources/src/lib.rs",
        "sources/src/model.rs",
    ] {
        assert!(names.iter().any(|n| n == want), "{want} not in {names:?}");
    }
    let read = |zip: &mut zip::ZipArchive<std::fs::File>, name: &str| {
        let mut s = String::new();
        std::io::Read::read_to_string(&mut zip.by_name(name).unwrap(), &mut s).unwrap();
        s
    };
    // The module is the one `kanesim equations --format rust` prints.
    let o = kanesim(&["equations", "models/pendulum.mdl", "--format", "rust"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert_eq!(read(&mut zip, "sources/src/model.rs"), text(&o.stdout));
    let lib = read(&mut zip, "sources/src/lib.rs");
    let description = read(&mut zip, "modelDescription.xml");
    let guid = description
        .split("guid=\"")
        .nth(1)
        .unwrap()
        .split('"')
        .next()
        .unwrap();
    assert!(lib.contains(guid), "lib.rs carries the GUID {guid}");
    assert!(read(&mut zip, "sources/README.md").contains(guid));
    assert!(read(&mut zip, "sources/Cargo.toml").contains("name = \"pendulum\""));
    assert!(!description.contains("<SourceFiles"));
}

#[test]
#[cfg_attr(
    kanesim_missing_fmpy,
    ignore = "needs FMPy (set KANESIM_FMPY_PYTHON or run .ci/run)"
)]
fn the_pendulum_in_fmpy_matches_kanesim_simulate() {
    let py = python();
    let path = fmu("pendulum");
    let model = "models/pendulum.mdl";
    let plain = reference(model, &[]);
    let changed = reference(model, &["--set", "l=2", "--set", "theta=0.5"]);
    for kind in ["ModelExchange", "CoSimulation"] {
        assert_matches(
            &format!("pendulum {kind}"),
            &fmpy(&py, &path, kind, &[]),
            &plain,
        );
        let set = ["--start", "l=2", "--start", "theta=0.5"];
        let what = format!("pendulum {kind}, l and theta set through FMI");
        assert_matches(&what, &fmpy(&py, &path, kind, &set), &changed);
    }
}

#[test]
#[cfg_attr(
    kanesim_missing_fmpy,
    ignore = "needs FMPy (set KANESIM_FMPY_PYTHON or run .ci/run)"
)]
fn calibre3_in_fmpy_matches_kanesim_simulate() {
    let py = python();
    let path = fmu("calibre3");
    let model = "models/calibre3.mdl";
    let plain = reference(model, &[]);
    // Mb2 feeds the calculated parameters Ixx_b2, Iyy_b2, Izz_b2: the FMU recomputes them.
    let changed = reference(model, &["--set", "Mb2=0.131"]);
    for kind in ["ModelExchange", "CoSimulation"] {
        assert_matches(
            &format!("calibre3 {kind}"),
            &fmpy(&py, &path, kind, &[]),
            &plain,
        );
        let what = format!("calibre3 {kind}, Mb2 set through FMI");
        let run = fmpy(&py, &path, kind, &["--start", "Mb2=0.131"]);
        assert_matches(&what, &run, &changed);
    }
}

#[test]
#[cfg_attr(
    kanesim_missing_fmpy,
    ignore = "needs FMPy (set KANESIM_FMPY_PYTHON or run .ci/run)"
)]
fn the_quaternion_brick_in_fmpy_matches_kanesim_simulate() {
    // A quaternion free joint: seven coordinates, seven speeds, the norm rate held at
    // zero by the speed constraint the joint adds; started away from the identity.
    let py = python();
    let path = fmu("tumbling_brick");
    let model = "models/tumbling_brick.mdl";
    let set = ["brick_e0=0.6", "brick_e2=0.8", "brick_wz=1.5"];
    let cli: Vec<&str> = set.iter().flat_map(|s| ["--set", *s]).collect();
    let fmi: Vec<&str> = set.iter().flat_map(|s| ["--start", *s]).collect();
    let changed = reference(model, &cli);
    for kind in ["ModelExchange", "CoSimulation"] {
        let what = format!("tumbling_brick {kind}, rotated through FMI");
        assert_matches(&what, &fmpy(&py, &path, kind, &fmi), &changed);
    }
}

/// Writes the samples `(t, F)` as a CSV with columns `t,F`.
fn series(name: &str, samples: &[(f64, f64)]) -> PathBuf {
    let path = scratch().join(name);
    let mut csv = String::from("t,F\n");
    for (t, f) in samples {
        csv.push_str(&format!("{t:?},{f:?}\n"));
    }
    std::fs::write(&path, csv).expect("series written");
    path
}

/// The piecewise-linear interpolant of `samples` at `t`.
fn linear(samples: &[(f64, f64)], t: f64) -> f64 {
    let k = samples
        .partition_point(|s| s.0 <= t)
        .clamp(1, samples.len() - 1);
    let ((t0, f0), (t1, f1)) = (samples[k - 1], samples[k]);
    f0 + (f1 - f0) * (t - t0) / (t1 - t0)
}

#[test]
#[cfg_attr(
    kanesim_missing_fmpy,
    ignore = "needs FMPy (set KANESIM_FMPY_PYTHON or run .ci/run)"
)]
fn an_input_driven_through_fmi_matches_simulate_with_the_same_series() {
    let py = python();
    let path = fmu("pendulum_cart");
    let model = "models/pendulum_cart.mdl";
    // FMPy 0.3.32 writes an input series into an FMU only at communication points (its
    // CVode right-hand side does not set inputs, and `set_input_derivatives` fails for
    // fewer than nine inputs), so the FMU holds each value over a step. Co-Simulation:
    // a sampled sine, against kanesim driven by the staircase FMPy applies (each value
    // held to 1 ns before the next communication point, then a linear ramp).
    let wave: Vec<(f64, f64)> = (0..=20)
        .map(|k| f64::from(k) * 0.05)
        .map(|t| (t, 3.0 * (2.0 * std::f64::consts::PI * t).sin()))
        .collect();
    let wave_file = series("force-wave.csv", &wave);
    let mut stairs = Vec::new();
    for k in 0..100 {
        let (t, next) = (f64::from(k) * 0.01, f64::from(k + 1) * 0.01);
        let held = linear(&wave, t);
        stairs.extend([(t, held), (next - 1e-9, held)]);
    }
    stairs.push((1.0, linear(&wave, 1.0)));
    let stairs_file = series("force-stairs.csv", &stairs);
    let stairs_arg = format!("F={}", stairs_file.display());
    let expected = reference(model, &["--input", &stairs_arg, "--interp", "linear"]);
    let wave_arg = format!("F={}", wave_file.display());
    let run = fmpy(&py, &path, "CoSimulation", &["--input", &wave_arg]);
    assert_matches(
        "pendulum_cart CoSimulation, F from a series",
        &run,
        &expected,
    );
    // Model Exchange: a series that holds F = 2.5 N (the model's start value is 0).
    let held = series("force-held.csv", &[(0.0, 2.5), (1.0, 2.5)]);
    let held_arg = format!("F={}", held.display());
    let expected = reference(model, &["--input", &held_arg]);
    let run = fmpy(&py, &path, "ModelExchange", &["--input", &held_arg]);
    assert_matches(
        "pendulum_cart ModelExchange, F from a series",
        &run,
        &expected,
    );
    // Model Exchange with a ramp F = a t. The states cannot be compared at 1e-6: FMPy sets
    // the input only when CVode returns at a communication point (every h = 1 ms), and
    // CVode, which overshoots a communication point and interpolates back, integrates past
    // it on the old value, so where the held value changes depends on CVode's own steps.
    // The cart's horizontal momentum can: F is its only horizontal external force, so
    // p_x(t) = p_x(0) + a t^2 / 2 exactly with the ramp, and a value held from a point
    // t_k <= tau lags the ramp by between the time since the last grid point and that
    // plus CVode's largest step (FMPy sets it to the run's length / 50): the deficit of
    // p_x lies in [a h t / 2, a (h + 1/50) t].
    let a = 2.0;
    let ramp = series("force-ramp.csv", &[(0.0, 0.0), (1.0, a)]);
    let ramp_arg = format!("F={}", ramp.display());
    let run = fmpy(&py, &path, "ModelExchange", &["--input", &ramp_arg]);
    let (t, p) = (run.column("time").unwrap(), run.column("p_x").unwrap());
    let p0 = run.rows[0][p];
    let (h, longest_step) = (1e-3, 1.0 / 50.0);
    let mut worst_lag = 0.0f64;
    for row in &run.rows[1..] {
        let deficit = p0 + a * row[t] * row[t] / 2.0 - row[p];
        let (low, high) = (a * h * row[t] / 2.0, a * (h + longest_step) * row[t]);
        assert!(
            deficit >= low - 1e-9 && deficit <= high + 1e-9,
            "t = {}: p_x deficit {deficit:e} outside [{low:e}, {high:e}]",
            row[t]
        );
        worst_lag = worst_lag.max(deficit / (a * row[t]));
    }
    eprintln!("pendulum_cart ModelExchange, F a ramp: mean input lag at most {worst_lag:.3e} s");
}

#[test]
fn fmu_refuses_bad_arguments_before_any_work() {
    let out = scratch().join("refused.fmu");
    let out = out.to_str().unwrap();
    let cases: [(&[&str], &str); 4] = [
        (
            &["fmu", "models/pendulum.mdl", "--out", "pendulum.zip"],
            "must end in .fmu",
        ),
        (
            &["fmu", "models/pendulum.mdl", "--out", "models"],
            "must end in .fmu",
        ),
        (
            &[
                "fmu",
                "models/pendulum.mdl",
                "--out",
                out,
                "--set",
                "nope=1",
            ],
            "`nope` is not a parameter",
        ),
        (
            &["fmu", "models/pendulum.mdl", "--out", out, "--set", "m=-1"],
            "the model is invalid with these values",
        ),
    ];
    for (args, expected) in cases {
        let o = kanesim(args);
        let err = text(&o.stderr);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {err}");
        assert!(err.contains(expected), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
    assert!(!Path::new(out).exists(), "nothing written");
    let o = kanesim(&["fmu", "models/nope.mdl", "--out", out]);
    assert!(text(&o.stderr).contains("cannot read models/nope.mdl"));
}
