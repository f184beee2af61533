//! Linear models across engines and formats: the symbolic Jacobians against finite
//! differences of the interpreted engine, and the M-file (run in GNU Octave when it is
//! installed) against the JSON numbers.

use sim::model::{EngineChoice, Model};

use crate::support::{all_models, model_path, open};

/// Central difference of the interpreted engine's right-hand side along state `k`.
fn fd_column(m: &mut dyn Model, t: f64, x: &[f64], k: usize) -> Vec<f64> {
    let n = x.len();
    let h = 1e-3 * (1.0 + x[k].abs());
    let mut eval = |d: f64| {
        let mut y = x.to_vec();
        y[k] += d;
        let mut dx = vec![0.0; n];
        m.rhs(t, &y, &mut dx).unwrap();
        dx
    };
    let (p1, m1, p2, m2) = (eval(h), eval(-h), eval(h / 2.0), eval(-h / 2.0));
    (0..n)
        .map(|i| {
            let d1 = (p1[i] - m1[i]) / (2.0 * h);
            let d2 = (p2[i] - m2[i]) / h;
            (4.0 * d2 - d1) / 3.0
        })
        .collect()
}

#[test]
fn jacobian_matches_the_interpreted_engine() {
    for name in all_models() {
        let mut m = open(&name, EngineChoice::Interpreted);
        let n = m.n_states();
        let x: Vec<f64> = (0..n)
            .map(|k| m.values().initial[k] + 0.05 * ((k % 5) as f64 - 2.0))
            .collect();
        m.values_mut().initial = x.clone();
        let t = 0.021;
        let lin = sim::linear::linearize(&*m, t).unwrap();
        for k in 0..n {
            let col = fd_column(&mut *m, t, &x, k);
            let scale = (0..n).fold(0.0f64, |s, i| s.max(lin.a[(i, k)].abs()));
            for (i, &fd) in col.iter().enumerate() {
                let row = (0..n).fold(0.0f64, |s, j| s.max(lin.a[(i, j)].abs()));
                let err = (lin.a[(i, k)] - fd).abs();
                assert!(
                    err <= 1e-6 * scale.max(row) + 1e-9,
                    "{name} A[{i},{k}] = {} vs {fd}",
                    lin.a[(i, k)]
                );
            }
        }
    }
}

/// Fails the test, saying why, when octave-cli is missing: the test is ignored when the
/// build script found none (outside CI), so this fails only under CI or when Octave went
/// missing since the build.
fn require_octave() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    if let Some(why) = kanesim_test_tools::missing(kanesim_test_tools::Tool::Octave, &root) {
        panic!("the M-file test cannot run: {why}");
    }
}

#[test]
#[cfg_attr(kanesim_missing_octave, ignore = "needs octave-cli (Debian's octave)")]
fn matlab_file_reproduces_the_json_numbers_in_octave() {
    require_octave();
    let dir = tempfile::tempdir().unwrap();
    for name in ["pendulum_cart", "rotor_flap"] {
        let mut m = open(name, EngineChoice::Auto);
        let ir = m.ir().clone();
        m.values_mut().initial[0] += 0.1;
        m.values_mut().initial[1] += 0.2;
        let lin = sim::linear::linearize(&*m, 0.3).unwrap();
        let eq = codegen::derive(&ir).unwrap();
        let jac = codegen::jacobian::jacobians(&eq).unwrap();
        let v = m.values();
        let defaults = codegen::emit::Defaults {
            params: &v.params,
            inputs: &v.inputs,
            state: &v.initial,
            time: 0.3,
        };
        let src =
            codegen::emit::emit_matlab(&jac, &defaults, &model_path(name).display().to_string())
                .unwrap();
        std::fs::write(dir.path().join(format!("{name}_linear.m")), src).unwrap();
        let script = format!(
            "[A, B, C, D] = {name}_linear(); printf('%.17g\\n', A'(:)); printf('%.17g\\n', C'(:));"
        );
        let out = std::process::Command::new("octave-cli")
            .args(["--no-gui", "-q", "--eval", &script])
            .current_dir(dir.path())
            .output()
            .unwrap();
        let text = String::from_utf8_lossy(&out.stdout);
        let got: Vec<f64> = text.lines().filter_map(|l| l.trim().parse().ok()).collect();
        let want: Vec<f64> = lin
            .a
            .transpose()
            .iter()
            .chain(lin.c.transpose().iter())
            .copied()
            .collect();
        assert_eq!(got.len(), want.len(), "{name}: octave printed {text}");
        let scale = want.iter().fold(1.0f64, |s, v| s.max(v.abs()));
        for (g, w) in got.iter().zip(&want) {
            assert!(
                (g - w).abs() <= 1e-12 * scale,
                "{name}: octave {g} vs kanesim {w}"
            );
        }
    }
}

#[test]
#[cfg_attr(kanesim_missing_octave, ignore = "needs octave-cli (Debian's octave)")]
fn text_in_the_model_or_its_path_runs_nothing_in_octave() {
    require_octave();
    let dir = tempfile::tempdir().unwrap();
    // Line breaks of every kind, then a statement that would leave a mark if it ran.
    let payload = |tag: &str| {
        let mark = format!("fclose(fopen('{tag}', 'w'));");
        format!("x\n{mark}\r{mark}\r\n{mark}\u{2028}{mark}\n%{{\n{mark}\n%}}\n")
    };
    let mut ir = modeldsl::load(&model_path("pendulum_cart")).unwrap();
    for p in &mut ir.params {
        p.doc = Some(payload("from_description"));
    }
    let eq = codegen::derive(&ir).unwrap();
    let jac = codegen::jacobian::jacobians(&eq).unwrap();
    let params: Vec<f64> = ir.params.iter().map(|p| p.value).collect();
    let inputs: Vec<f64> = ir.inputs.iter().map(|i| i.value).collect();
    let state = vec![0.0; 2 * ir.speeds.len()];
    let defaults = codegen::emit::Defaults {
        params: &params,
        inputs: &inputs,
        state: &state,
        time: 0.0,
    };
    let src = codegen::emit::emit_matlab(&jac, &defaults, &payload("from_path")).unwrap();
    std::fs::write(dir.path().join("pendulum_cart_linear.m"), src).unwrap();
    let out = std::process::Command::new("octave-cli")
        .args([
            "--no-gui",
            "-q",
            "--eval",
            "[A, B, C, D] = pendulum_cart_linear(); printf('%d\\n', numel(A));",
        ])
        .current_dir(dir.path())
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    let n = 2 * ir.speeds.len();
    assert_eq!(
        text.trim(),
        (n * n).to_string(),
        "{text}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    for mark in ["from_description", "from_path"] {
        assert!(!dir.path().join(mark).exists(), "{mark} ran in Octave");
    }
}
