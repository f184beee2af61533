//! `models/whipple_bicycle.mdl`, derived by Kane's method with its rolling constraints,
//! against the benchmark's closed-form linear lean–steer model (Meijaard et al. 2007,
//! Appendix A), written independently in [`crate::bicycle_benchmark`].

use sim::linear::minimal::linearize_minimal;
use sim::model::{EngineChoice, Model, project_initial};
use sim::study::bicycle::{BicycleConfig, run_study};

use crate::bicycle_benchmark::BENCHMARK;
use crate::support::open;

/// The non-zero eigenvalues of the derived model's minimal linear model about upright
/// straight running at `v`, sorted by real then imaginary part.
fn derived_eigenvalues(model: &mut dyn Model, v: f64) -> Vec<(f64, f64)> {
    let ir = model.ir().clone();
    // The rear wheel's `init u_R = -v/rR` follows `v`.
    model.values_mut().set_str(&ir, &format!("v={v}")).unwrap();
    project_initial(model).unwrap();
    let (lin, left_out) = linearize_minimal(model, 0.0).unwrap();
    // Seven coordinates (the pitch is determined) and three speeds (lean, rear wheel,
    // steer) are independent.
    assert_eq!(lin.states.len(), 10, "{:?}", lin.states);
    assert_eq!(lin.coordinates, 7);
    assert_eq!(left_out, ["u_x", "u_y", "u_F", "u_psi", "u_theta", "theta"]);
    let eig = sim::linear::eigen(&lin.a).unwrap();
    // The rest are zeros: the contact's position x, y, the heading, the wheels' angles
    // and the forward speed are neutral.
    let zeros = eig.values.iter().filter(|z| z.norm() <= 1e-6).count();
    assert_eq!(zeros, 6, "v = {v}: {:?}", eig.values);
    let mut out: Vec<(f64, f64)> = eig
        .values
        .iter()
        .filter(|z| z.norm() > 1e-6)
        .map(|z| (z.re, z.im))
        .collect();
    out.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    out
}

fn sorted(mut e: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
    e.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
    e
}

#[test]
fn the_derived_bicycle_has_the_benchmarks_eigenvalues_from_0_to_10_mps() {
    let reference = BENCHMARK.lean_steer();
    let mut model = open("whipple_bicycle", EngineChoice::Generated);
    let mut worst = 0.0f64;
    for k in 0..=20 {
        let v = 0.5 * k as f64;
        let got = derived_eigenvalues(model.as_mut(), v);
        let want = sorted(reference.eigenvalues(v));
        assert_eq!(got.len(), want.len(), "v = {v}: {got:?} vs {want:?}");
        for (g, w) in got.iter().zip(&want) {
            let err = (g.0 - w.0).hypot(g.1 - w.1);
            worst = worst.max(err);
            assert!(err <= 1e-10, "v = {v}: {got:?} vs {want:?}");
        }
    }
    eprintln!("largest eigenvalue difference {worst:e}");
}

/// The study's weave and capsize speeds for the benchmark: the paper's 4.292382536341 and
/// 6.024262015388 m/s, to 1e-9; its eigenvalues at every speed of the grid are the
/// reference's.
#[test]
fn the_study_finds_the_benchmarks_weave_and_capsize_speeds() {
    let config = BicycleConfig::new(&crate::support::model_path("whipple_bicycle"));
    let study = run_study(&config).unwrap();
    let weave = study.weave.expect("a self-stable range");
    let capsize = study.capsize.expect("it ends");
    assert!(weave.oscillatory && !capsize.oscillatory);
    assert!((weave.speed - 4.292382536341).abs() < 1e-9, "{weave:?}");
    assert!((capsize.speed - 6.024262015388).abs() < 1e-9, "{capsize:?}");
    let reference = BENCHMARK.lean_steer();
    for p in &study.points {
        let want = sorted(reference.eigenvalues(p.speed));
        assert_eq!(p.eigenvalues.len(), 4, "v = {}", p.speed);
        for (g, w) in p.eigenvalues.iter().zip(&want) {
            assert!((g.re - w.0).hypot(g.im - w.1) <= 1e-10, "v = {}", p.speed);
        }
    }
}

/// A second bicycle, every Table 1 parameter the linear model depends on changed with
/// `--set`'s mechanism: the study against the reference with the same values.
#[test]
fn a_second_bicycle_set_with_set_matches_the_reference_with_its_parameters() {
    let changes: [(&str, f64); 18] = [
        ("w", 1.1),
        ("c", 0.06),
        ("lam", 0.3),
        ("rR", 0.33),
        ("mR", 2.5),
        ("IRxx", 0.07),
        ("IRyy", 0.14),
        ("xB", 0.35),
        ("zB", -0.95),
        ("mB", 75.0),
        ("IBxz", 2.0),
        ("xH", 0.92),
        ("zH", -0.72),
        ("mH", 5.0),
        ("IHxz", -0.01),
        ("rF", 0.33),
        ("IFxx", 0.12),
        ("IFyy", 0.24),
    ];
    let mut bike = BENCHMARK;
    for (name, value) in changes {
        let slot = match name {
            "w" => &mut bike.w,
            "c" => &mut bike.c,
            "lam" => &mut bike.lam,
            "rR" => &mut bike.r_r,
            "mR" => &mut bike.m_r,
            "IRxx" => &mut bike.i_rxx,
            "IRyy" => &mut bike.i_ryy,
            "xB" => &mut bike.x_b,
            "zB" => &mut bike.z_b,
            "mB" => &mut bike.m_b,
            "IBxz" => &mut bike.i_bxz,
            "xH" => &mut bike.x_h,
            "zH" => &mut bike.z_h,
            "mH" => &mut bike.m_h,
            "IHxz" => &mut bike.i_hxz,
            "rF" => &mut bike.r_f,
            "IFxx" => &mut bike.i_fxx,
            "IFyy" => &mut bike.i_fyy,
            _ => unreachable!(),
        };
        *slot = value;
    }
    let mut config = BicycleConfig::new(&crate::support::model_path("whipple_bicycle"));
    config.sets = changes.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    let study = run_study(&config).unwrap();
    let reference = bike.lean_steer();
    let mut worst = 0.0f64;
    for p in &study.points {
        let want = sorted(reference.eigenvalues(p.speed));
        assert_eq!(p.eigenvalues.len(), want.len(), "v = {}", p.speed);
        for (g, w) in p.eigenvalues.iter().zip(&want) {
            worst = worst.max((g.re - w.0).hypot(g.im - w.1));
        }
    }
    assert!(worst <= 1e-10, "largest eigenvalue difference {worst:e}");
    let weave = study.weave.expect("this bicycle is self-stable somewhere");
    let want = reference.weave_speed(weave.speed - 0.05, weave.speed + 0.05);
    assert!(
        (weave.speed - want).abs() < 1e-9,
        "{} vs {want}",
        weave.speed
    );
    let capsize = study.capsize.expect("and capsizes above");
    let want = reference.capsize_speed();
    assert!(
        (capsize.speed - want).abs() < 1e-9,
        "{} vs {want}",
        capsize.speed
    );
    // The changes move the speeds: the test would not pass on the benchmark's values.
    assert!((weave.speed - 4.292382536341).abs() > 1e-3, "{weave:?}");
}

/// The nonlinear bicycle released with a small lean: inside the self-stable range it
/// rights itself, below the weave speed the lean grows, as the linear model's
/// eigenvalues say; it stays on its rolling constraints throughout.
#[test]
fn released_leaning_the_bicycle_rights_itself_at_5_mps_and_not_at_3_mps() {
    use sim::model::constraint_residual;
    use sim::simulate::simulate;
    let mut model = open("whipple_bicycle", EngineChoice::Generated);
    let ir = model.ir().clone();
    let mut final_lean = Vec::new();
    for (v, t_end) in [(5.0, 8.0), (3.0, 2.0)] {
        model.values_mut().set_str(&ir, &format!("v={v}")).unwrap();
        model.values_mut().set_str(&ir, "u_phi=0.02").unwrap();
        project_initial(model.as_mut()).unwrap();
        let opts = crate::support::tight_run(t_end, 1e-10);
        let traj = simulate(model.as_mut(), &opts).unwrap();
        for (k, row) in traj.rows.iter().enumerate() {
            let residual = constraint_residual(model.as_mut(), traj.t[k], &row[..16]).unwrap();
            assert!(
                residual <= 1e-9,
                "v = {v}: residual {residual:e} at t = {}",
                traj.t[k]
            );
        }
        let lean = traj.series("lean").unwrap();
        let peak = lean.iter().fold(0.0f64, |a, l| a.max(l.abs()));
        let last = lean.last().unwrap().abs();
        final_lean.push((v, peak, last));
    }
    let (_, peak5, last5) = final_lean[0];
    let (_, peak3, last3) = final_lean[1];
    // At 5 m/s the slowest mode decays as e^(-0.32 t): after 8 s the lean is a tenth of
    // its peak or less. At 3 m/s the weave grows as e^(1.7 t): after 2 s the same push
    // has leaned the bicycle ten times further than it ever leaned at 5 m/s.
    assert!(last5 < 0.1 * peak5, "5 m/s: peak {peak5}, last {last5}");
    assert!(
        last3 > 10.0 * peak5,
        "3 m/s: last {last3}, 5 m/s peak {peak5}"
    );
    assert!(
        last3 >= 0.9 * peak3,
        "3 m/s: the lean is still growing: peak {peak3}, last {last3}"
    );
}

/// Leaned, steered and turning, off the linearisation: the derived bicycle's speed
/// derivatives against sympy's KanesMethod on the same bicycle, built independently in
/// `bench/sympy_bicycle.py` (its dependent speeds, the velocity constraints and the
/// front contact's height as a configuration constraint), at three states on the
/// constraints, to 1e-11.
#[test]
#[cfg_attr(
    kanesim_missing_sympy,
    ignore = "needs Python with sympy (set KANESIM_SYMPY_PYTHON or run .ci/run)"
)]
fn the_bicycle_agrees_with_sympys_kanes_method_away_from_upright_running() {
    let python = crate::support::sympy_python();
    let dir = tempfile::tempdir().unwrap();
    let mut model = open("whipple_bicycle", EngineChoice::Generated);
    let ir = model.ir().clone();
    let states = [
        [
            "phi=0.1",
            "delta=0.2",
            "u_phi=0.3",
            "u_delta=-0.2",
            "v=4",
            "psi=0.3",
        ],
        [
            "phi=-0.4",
            "delta=-0.6",
            "u_phi=-1.0",
            "u_delta=0.8",
            "v=2",
            "theta_R=1",
        ],
        [
            "phi=0.25",
            "delta=0.05",
            "u_phi=0.1",
            "u_delta=2.0",
            "v=7",
            "theta_F=2",
        ],
    ];
    let mut files = Vec::new();
    for (k, sets) in states.iter().enumerate() {
        let mut values = sim::model::Values::defaults(&ir);
        for s in sets {
            values.set_str(&ir, s).unwrap();
        }
        *model.values_mut() = values;
        project_initial(model.as_mut()).unwrap();
        let x = model.values().initial.clone();
        let mut dx = vec![0.0; 16];
        model.rhs(0.0, &x, &mut dx).unwrap();
        let doc = serde_json::json!({"q": &x[..8], "u": &x[8..], "udot": &dx[8..]});
        let path = dir.path().join(format!("state{k}.json"));
        std::fs::write(&path, doc.to_string()).unwrap();
        files.push(path);
    }
    let script = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../bench/sympy_bicycle.py");
    let out = std::process::Command::new(&python)
        .arg(&script)
        .arg("--check")
        .args(&files)
        .output()
        .expect("python runs");
    assert!(
        out.status.success(),
        "sympy failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let line: serde_json::Value = serde_json::from_slice(&out.stdout).expect("one JSON line");
    let worst = line["udot_max_difference"].as_f64().unwrap();
    assert!(worst <= 1e-11, "largest difference from sympy {worst:e}");
}
