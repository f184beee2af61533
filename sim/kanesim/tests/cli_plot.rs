//! `kanesim plot RESULT.csv --y NAME[,NAME…] [--x t] [--model M] [--out FILE]`: pictures
//! of a simulation's columns as a user gets them, SVG read as text and PNG decoded, and
//! every mistake an error naming the option, the column or the line.

mod support;

use std::path::{Path, PathBuf};
use std::process::Output;

use support::{kanesim_in, stderr, workspace};

fn kanesim(args: &[&str]) -> Output {
    kanesim_in(&workspace(), args)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// Simulates the pendulum for `t_end` seconds into `dir/pendulum.csv`.
fn pendulum_csv(dir: &Path, t_end: &str) -> PathBuf {
    let csv = dir.join("pendulum.csv");
    let o = kanesim(&[
        "simulate",
        "models/pendulum.mdl",
        "--t-end",
        t_end,
        "--set",
        "theta=0.5",
        "--out",
        s(&csv),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    csv
}

/// The text of every `<text>` element of `svg`.
fn texts(svg: &str) -> Vec<String> {
    svg.split("<text ")
        .skip(1)
        .filter_map(|t| Some(t[t.find('>')? + 1..t.find("</text>")?].trim().to_string()))
        .collect()
}

#[test]
fn a_simulation_is_plotted_with_the_models_units() {
    let dir = tempfile::tempdir().unwrap();
    let csv = pendulum_csv(dir.path(), "4");
    let svg = dir.path().join("theta.svg");
    let o = kanesim(&[
        "plot",
        s(&csv),
        "--y",
        "theta,omega",
        "--model",
        "models/pendulum.mdl",
        "--out",
        s(&svg),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("wrote"), "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg).unwrap();
    let labels = texts(&text);
    for label in [
        "t (s)",
        "theta (rad)",
        "omega (rad/s)",
        "theta, omega (units in the legend)",
    ] {
        assert!(
            labels.iter().any(|t| t == label),
            "no `{label}` in {labels:?}"
        );
    }
    // Outputs get the units of their kinematic terms; the energy's is not told.
    let svg2 = dir.path().join("x.svg");
    let o = kanesim(&[
        "plot",
        s(&csv),
        "--y",
        "x_bob",
        "--model",
        "models/pendulum.mdl",
        "--out",
        s(&svg2),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let texts2 = texts(&std::fs::read_to_string(&svg2).unwrap());
    assert!(texts2.iter().any(|t| t == "x_bob (m)"), "{texts2:?}");
    let o = kanesim(&[
        "plot",
        s(&csv),
        "--y",
        "energy",
        "--model",
        "models/pendulum.mdl",
        "--out",
        s(&svg2),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(
        stderr(&o).contains("no unit known for column `energy`"),
        "{}",
        stderr(&o)
    );
}

/// A decoded PNG: width, height and RGB pixels.
fn decode(bytes: &[u8]) -> (u32, u32, Vec<u8>) {
    let mut reader = png::Decoder::new(bytes).read_info().expect("a PNG");
    let mut rgb = vec![0; reader.output_buffer_size()];
    let info = reader.next_frame(&mut rgb).expect("PNG data");
    assert_eq!(info.color_type, png::ColorType::Rgb);
    rgb.truncate(info.buffer_size());
    (info.width, info.height, rgb)
}

#[test]
fn a_png_is_anti_aliased() {
    let dir = tempfile::tempdir().unwrap();
    let csv = pendulum_csv(dir.path(), "4");
    let out = dir.path().join("theta.png");
    let o = kanesim(&[
        "plot",
        s(&csv),
        "--y",
        "theta",
        "--out",
        s(&out),
        "--size",
        "800x450",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (w, h, rgb) = decode(&std::fs::read(&out).unwrap());
    assert_eq!((w, h), (800, 450));
    // The series' colour (0, 90, 181), pure and mixed with the white background in some
    // proportion m: (255 - 255 m, 255 - 165 m, 255 - 74 m). A line drawn in whole pixels
    // has no mixes.
    let (mut pure, mut blended) = (0, 0);
    for px in rgb.chunks(3) {
        let (r, g, b) = (f64::from(px[0]), f64::from(px[1]), f64::from(px[2]));
        if px == [0, 90, 181] {
            pure += 1;
        } else if (20.0..235.0).contains(&r) {
            let m = (255.0 - r) / 255.0;
            if (g - (255.0 - 165.0 * m)).abs() <= 3.0 && (b - (255.0 - 74.0 * m)).abs() <= 3.0 {
                blended += 1;
            }
        }
    }
    assert!(pure > 200, "{pure} pixels of the line's colour");
    assert!(
        blended > 200,
        "{blended} anti-aliased pixels along the line"
    );
}

#[test]
fn without_out_the_picture_is_written_beside_the_csv() {
    let dir = tempfile::tempdir().unwrap();
    let csv = pendulum_csv(dir.path(), "1");
    let o = kanesim(&["plot", s(&csv), "--y", "theta"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = dir.path().join("pendulum.svg");
    let text = std::fs::read_to_string(&svg).expect("pendulum.svg beside the CSV");
    assert!(text.starts_with("<svg"));
    // Without --model the time keeps its unit (kanesim's CSV files are in SI), and the
    // note says where the other units come from.
    assert!(texts(&text).iter().any(|t| t == "t (s)"));
    assert!(stderr(&o).contains("give --model"), "{}", stderr(&o));
}

#[test]
fn a_long_history_gets_a_zoomed_panel() {
    let dir = tempfile::tempdir().unwrap();
    // 28 Hz for 5 s, sampled every millisecond: a solid band at any width.
    let mut text = String::from("t,z\n");
    for k in 0..=5000 {
        let t = k as f64 * 1e-3;
        let z = 1e-4 * (2.0 * std::f64::consts::PI * 28.0 * t).sin() - 2e-5 * t;
        text.push_str(&format!("{t},{z}\n"));
    }
    let csv = dir.path().join("long.csv");
    std::fs::write(&csv, text).unwrap();
    let out = dir.path().join("long.svg");
    let o = kanesim(&["plot", s(&csv), "--y", "z", "--out", s(&out)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(
        texts(&svg)
            .iter()
            .any(|t| t.starts_with("zoom: the shaded window"))
    );
    let o = kanesim(&[
        "plot",
        s(&csv),
        "--y",
        "z",
        "--out",
        s(&out),
        "--zoom",
        "none",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let svg = std::fs::read_to_string(&out).unwrap();
    assert!(!svg.contains("zoom:"));
}

#[test]
fn mistakes_are_errors_that_name_what_is_wrong() {
    let dir = tempfile::tempdir().unwrap();
    let csv = pendulum_csv(dir.path(), "0.5");
    let before = std::fs::read(&csv).unwrap();
    let out = dir.path().join("p.svg");
    let fails = |args: &[&str], wanted: &[&str]| {
        let o = kanesim(args);
        assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
        for w in wanted {
            assert!(
                stderr(&o).contains(w),
                "{args:?}: no `{w}` in {}",
                stderr(&o)
            );
        }
    };
    // An unknown column, with the columns there are.
    fails(
        &["plot", s(&csv), "--y", "theta,phi", "--out", s(&out)],
        &["--y phi", "no column `phi`", "t, theta, omega"],
    );
    fails(
        &[
            "plot",
            s(&csv),
            "--x",
            "time",
            "--y",
            "theta",
            "--out",
            s(&out),
        ],
        &["--x time"],
    );
    assert!(!out.exists(), "nothing written after an error");
    // The input is never overwritten, whatever the extension says.
    fails(
        &["plot", s(&csv), "--y", "theta", "--out", s(&csv)],
        &["SVG or PNG"],
    );
    let same = dir.path().join("same.svg");
    std::fs::copy(&csv, &same).unwrap();
    fails(
        &["plot", s(&same), "--y", "theta", "--out", s(&same)],
        &["refusing to overwrite"],
    );
    assert_eq!(std::fs::read(&csv).unwrap(), before);
    assert_eq!(std::fs::read(&same).unwrap(), before);
    fails(
        &["plot", s(&csv), "--y", "theta", "--out", "p.jpg"],
        &["p.jpg", ".svg or .png"],
    );
    // Bad cells and empty files, with the line.
    let bad = dir.path().join("bad.csv");
    std::fs::write(&bad, "t,x\n0,1\n0.1,abc\n").unwrap();
    fails(
        &["plot", s(&bad), "--y", "x", "--out", s(&out)],
        &["bad.csv", "line 3", "`abc`"],
    );
    std::fs::write(&bad, "t,x\n").unwrap();
    fails(
        &["plot", s(&bad), "--y", "x", "--out", s(&out)],
        &["bad.csv", "no data rows"],
    );
    std::fs::write(&bad, "").unwrap();
    fails(
        &["plot", s(&bad), "--y", "x", "--out", s(&out)],
        &["bad.csv"],
    );
    fails(
        &["plot", "nowhere.csv", "--y", "x", "--out", s(&out)],
        &["nowhere.csv"],
    );
    fails(
        &["plot", s(&csv), "--y", "", "--out", s(&out)],
        &["--y", "empty"],
    );
    fails(
        &[
            "plot",
            s(&csv),
            "--y",
            "theta",
            "--model",
            "nowhere.mdl",
            "--out",
            s(&out),
        ],
        &["--model", "nowhere.mdl"],
    );
    assert!(!out.exists());
}
