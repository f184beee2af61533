//! Series against functions whose derivatives are known exactly, their errors, and the
//! bindings' checks.

use std::sync::Arc;

use super::*;

/// Times on [0, 2] with uneven spacing (so that nothing relies on a uniform grid).
fn uneven_times() -> Vec<f64> {
    vec![0.0, 0.13, 0.4, 0.52, 0.8, 1.05, 1.2, 1.55, 1.7, 2.0]
}

/// The largest error of value, rate and acceleration over 401 times covering the range
/// (both ends included) against `f` and its derivatives.
fn max_errors(s: &Series, f: impl Fn(f64) -> [f64; 3]) -> [f64; 3] {
    let (a, b) = s.range();
    let mut err = [0.0f64; 3];
    for k in 0..=400 {
        let t = a + (b - a) * k as f64 / 400.0;
        let got = s.eval(t).unwrap();
        let want = f(t);
        for i in 0..3 {
            err[i] = err[i].max((got[i] - want[i]).abs());
        }
    }
    err
}

fn cubic(t: f64) -> [f64; 3] {
    let (a, b, c, d) = (0.3, -1.2, 0.7, 0.45);
    [
        a + t * (b + t * (c + t * d)),
        b + t * (2.0 * c + 3.0 * d * t),
        2.0 * c + 6.0 * d * t,
    ]
}

#[test]
fn the_spline_reproduces_a_cubic_exactly() {
    // Ten uneven samples, and the smallest cases: 4 samples (one cubic), 3 (a parabola),
    // 2 (a line), each through a polynomial it must reproduce.
    let t = uneven_times();
    let y: Vec<f64> = t.iter().map(|&t| cubic(t)[0]).collect();
    let s = Series::new(t, y, Interp::Cubic).unwrap();
    let e = max_errors(&s, cubic);
    assert!(e.iter().all(|&e| e <= 1e-12), "cubic, 10 samples: {e:?}");

    let t4 = vec![-1.0, -0.2, 0.5, 1.5];
    let y4: Vec<f64> = t4.iter().map(|&t| cubic(t)[0]).collect();
    let e = max_errors(&Series::new(t4, y4, Interp::Cubic).unwrap(), cubic);
    assert!(e.iter().all(|&e| e <= 1e-12), "cubic, 4 samples: {e:?}");

    let parabola = |t: f64| [1.0 - 2.0 * t + 3.0 * t * t, -2.0 + 6.0 * t, 6.0];
    let t3 = vec![0.0, 0.3, 1.0];
    let y3: Vec<f64> = t3.iter().map(|&t| parabola(t)[0]).collect();
    let e = max_errors(&Series::new(t3, y3, Interp::Cubic).unwrap(), parabola);
    assert!(e.iter().all(|&e| e <= 1e-12), "parabola, 3 samples: {e:?}");

    let line = |t: f64| [4.0 - 0.5 * t, -0.5, 0.0];
    let s2 = Series::new(vec![1.0, 3.0], vec![3.5, 2.5], Interp::Cubic).unwrap();
    let e = max_errors(&s2, line);
    assert!(e.iter().all(|&e| e <= 1e-12), "line, 2 samples: {e:?}");
}

#[test]
fn linear_interpolation_reproduces_a_line_and_hits_the_samples() {
    let line = |t: f64| [-0.25 + 1.75 * t, 1.75, 0.0];
    let t = uneven_times();
    let y: Vec<f64> = t.iter().map(|&t| line(t)[0]).collect();
    let s = Series::new(t.clone(), y, Interp::Linear).unwrap();
    let e = max_errors(&s, line);
    assert!(e.iter().all(|&e| e <= 1e-12), "{e:?}");
    // On other data: the samples themselves, each interval's slope, no acceleration.
    let y: Vec<f64> = t.iter().map(|&t| (3.0 * t).sin()).collect();
    let s = Series::new(t.clone(), y.clone(), Interp::Linear).unwrap();
    for i in 0..t.len() {
        let [v, r, a] = s.eval(t[i]).unwrap();
        assert_eq!(v, y[i]);
        let j = i.min(t.len() - 2);
        assert_eq!(r, (y[j + 1] - y[j]) / (t[j + 1] - t[j]));
        assert_eq!(a, 0.0);
    }
}

#[test]
fn spline_errors_fall_as_h4_h3_h2() {
    // sin(3t) on [0, 2] at spacing h and h/2: halving h divides the value's error by
    // about 16, the rate's by 8 and the acceleration's by 4 (not-a-knot keeps these
    // orders up to the ends).
    let f = |t: f64| {
        [
            (3.0 * t).sin(),
            3.0 * (3.0 * t).cos(),
            -9.0 * (3.0 * t).sin(),
        ]
    };
    let errors = |n: usize| {
        let t: Vec<f64> = (0..=n).map(|k| 2.0 * k as f64 / n as f64).collect();
        let y = t.iter().map(|&t| f(t)[0]).collect();
        max_errors(&Series::new(t, y, Interp::Cubic).unwrap(), f)
    };
    let (coarse, fine) = (errors(40), errors(80));
    let ratios: Vec<f64> = (0..3).map(|i| coarse[i] / fine[i]).collect();
    let want = [16.0, 8.0, 4.0];
    for i in 0..3 {
        assert!(
            ratios[i] > 0.7 * want[i] && ratios[i] < 1.4 * want[i],
            "derivative {i}: errors {coarse:?} -> {fine:?}, ratios {ratios:?}"
        );
    }
    assert!(fine[0] < 1e-6, "{fine:?}");
}

#[test]
fn bad_samples_and_times_outside_the_range_are_errors() {
    let new = |t: Vec<f64>, y: Vec<f64>| Series::new(t, y, Interp::Cubic).unwrap_err();
    assert_eq!(new(vec![0.0], vec![1.0]), SeriesError::TooFew { found: 1 });
    assert_eq!(
        new(vec![0.0, 1.0], vec![1.0]),
        SeriesError::Lengths {
            times: 2,
            values: 1
        }
    );
    let e = new(vec![0.0, 1.0, 1.0], vec![0.0; 3]);
    assert_eq!(
        e.to_string(),
        "sample 2: time 1 s does not come after 1 s (times must increase strictly)"
    );
    let e = new(vec![0.0, 1.0], vec![0.0, f64::NAN]);
    assert_eq!(e.to_string(), "sample 1: the value NaN is not finite");
    let s = Series::new(vec![0.0, 1.0, 2.0], vec![0.0, 1.0, 0.0], Interp::Cubic).unwrap();
    assert_eq!(
        s.eval(2.5).unwrap_err().to_string(),
        "time 2.5 s is outside the series' range [0, 2] s"
    );
    assert!(s.eval(-1e-9).is_err());
    // The ends themselves, and a rounding unit beyond the end, are inside.
    assert!(s.eval(0.0).is_ok() && s.eval(2.0).is_ok());
    assert!(s.eval(2.0 + 2.0 * f64::EPSILON).is_ok());
}

#[test]
fn csv_files_give_series_and_errors_name_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let write = |name: &str, text: &str| {
        let p = dir.path().join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    let good = write("good.csv", "t,y,other\n0,1,5\n\n0.5,2,5\n1,0,5\n");
    let s = Series::from_csv(&good, "y").unwrap();
    assert_eq!(s.times(), [0.0, 0.5, 1.0]);
    assert_eq!(s.values(), [1.0, 2.0, 0.0]);
    assert_eq!(s.interp(), Interp::Cubic);
    assert_eq!(s.with_interp(Interp::Linear).eval(0.25).unwrap()[0], 1.5);
    let err = |name: &str, text: &str, column: &str| {
        let p = write(name, text);
        let e = Series::from_csv(&p, column).unwrap_err().to_string();
        let prefix = format!("{}: ", p.display());
        assert!(e.starts_with(&prefix), "{e}");
        e[prefix.len()..].to_string()
    };
    assert_eq!(
        err("nocol.csv", "t,a\n0,1\n1,2\n", "y"),
        "no column `y` (the header names: t, a)"
    );
    assert_eq!(
        err("not_t.csv", "time,y\n0,1\n1,2\n", "y"),
        "no column `t` (the header names: time, y)"
    );
    assert_eq!(
        err("word.csv", "t,y\n0,1\n1,x\n", "y"),
        "line 3, column `y`: `x` is not a finite number"
    );
    assert_eq!(
        err("back.csv", "t,y\n0,1\n\n2,2\n1,3\n", "y"),
        "line 5, column `t`: time 1 s does not come after 2 s on the line before (times must increase strictly)"
    );
    assert_eq!(
        err("nan.csv", "t,y\n0,1\n1,NaN\n", "y"),
        "line 3, column `y`: `NaN` is not a finite number"
    );
    assert_eq!(
        err("one.csv", "t,y\n0,1\n", "y"),
        "1 data rows, but a series needs at least 2"
    );
    let missing = dir.path().join("missing.csv");
    let e = Series::from_csv(&missing, "y").unwrap_err().to_string();
    assert!(
        e.starts_with(&format!("{}: cannot read", missing.display())),
        "{e}"
    );
}

const MODEL: &str = "model m\ninput c = 1\ninput d = 2\nsignal y\n\
    body b { parent N; joint prismatic z coord zb driven y + d; mass 1 }\n\
    body k { parent b; joint prismatic z coord z; mass 1; spring c }\n";

fn ramp() -> Arc<Series> {
    Arc::new(Series::new(vec![0.0, 1.0], vec![0.0, 2.0], Interp::Linear).unwrap())
}

#[test]
fn bindings_write_their_slots_and_refuse_what_would_be_wrong() {
    let m = modeldsl::compile(MODEL, "m.mdl").unwrap();
    let Binding::Signal(sig) = bind(&m, "y", ramp()).unwrap() else {
        panic!("y is a signal")
    };
    assert_eq!(sig.signal, 0);
    let Binding::Input(inp) = bind(&m, "c", ramp()).unwrap() else {
        panic!("c is an input")
    };
    assert_eq!(inp.input, 0);
    let drive = Drive::new(&m, std::slice::from_ref(&sig), std::slice::from_ref(&inp)).unwrap();
    let mut inputs = vec![7.0; m.inputs.len()];
    drive.apply(0.25, &mut inputs).unwrap();
    // c = 0.5 (value only); d untouched; y = 0.5, y_dot = 2, y_ddot = 0.
    assert_eq!(inputs, [0.5, 7.0, 0.5, 2.0, 0.0]);
    assert_eq!(
        drive.apply(1.5, &mut inputs).unwrap_err().to_string(),
        "signal `y`: time 1.5 s is outside the series' range [0, 1] s"
    );
    assert_eq!(drive.check_span(0.0, 3.0).unwrap_err().0, 3.0);
    assert!(drive.check_span(0.0, 1.0).is_ok());

    let e = |name: &str| bind(&m, name, ramp()).unwrap_err().to_string();
    assert_eq!(e("nope"), "`nope` is not a signal or an input of model `m`");
    assert!(e("y_dot").starts_with("`y_dot` is a time derivative of signal `y`: bind `y`"));
    assert!(
        e("d").starts_with("input `d` is used by the driven coordinate `zb`")
            && e("d").contains("declare it as `signal d`"),
        "{}",
        e("d")
    );
    let twice = Drive::new(&m, &[sig.clone(), sig], &[]).unwrap_err();
    assert_eq!(twice.to_string(), "signal `y` is bound twice");
    let far = SignalBinding {
        signal: 3,
        series: ramp(),
    };
    assert_eq!(
        Drive::new(&m, &[far], &[]).unwrap_err().to_string(),
        "there is no signal 3 in model `m`"
    );
}
