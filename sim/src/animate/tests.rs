use super::*;
use crate::model::{EngineChoice, load_source};

const PENDULUM: &str = include_str!("../../../models/pendulum.mdl");
const DOUBLE: &str = include_str!("../../../models/double_pendulum.mdl");

fn model(text: &str) -> Box<dyn Model> {
    load_source(text, "test.mdl", EngineChoice::Interpreted).expect("the model loads")
}

fn table(text: &str) -> CsvTable {
    crate::io::parse_csv(text).expect("the CSV parses")
}

fn motion(m: &dyn Model, csv: &str) -> Result<Motion, String> {
    typed_motion(m, csv).map_err(|e| e.to_string())
}

fn typed_motion(m: &dyn Model, csv: &str) -> Result<Motion, super::AnimateError> {
    Motion::from_csv(m, &table(csv), Path::new("run.csv"), &Window::default())
}

#[test]
fn pendulum_bob_is_drawn_where_the_closed_form_puts_it() {
    let m = model(PENDULUM);
    let qs: [f64; 4] = [0.0, 0.4, -1.1, 3.0];
    let csv: String = std::iter::once("t,theta,omega\n".to_string())
        .chain(qs.iter().enumerate().map(|(k, q)| format!("{k},{q},0\n")))
        .collect();
    let scene = Scene::build(m.as_ref(), &motion(m.as_ref(), &csv).unwrap(), None).unwrap();
    assert_eq!(scene.t, vec![0.0, 1.0, 2.0, 3.0]);
    assert_eq!(scene.bodies[0].cm, [0.0, 0.0, -1.0]);
    assert_eq!(scene.up, [0.0, 0.0, 1.0]);
    for (frame, q) in scene.frames.iter().zip(qs) {
        let pose = Pose {
            origin: frame[0].origin,
            rotation: frames::rotation_of(&frame[0].quaternion),
        };
        let bob = pose.point(&scene.bodies[0].cm);
        let want = [-q.sin(), 0.0, -q.cos()];
        for i in 0..3 {
            assert!(
                (bob[i] - want[i]).abs() < 1e-12,
                "q {q}: {bob:?} vs {want:?}"
            );
        }
    }
}

#[test]
fn overrides_change_the_geometry() {
    let mut m = model(DOUBLE);
    let ir = m.ir().clone();
    m.values_mut().set_str(&ir, "l2=0.25").unwrap();
    let csv = "t,theta1,theta2\n0,0,1.5707963267948966\n";
    let scene = Scene::build(m.as_ref(), &motion(m.as_ref(), csv).unwrap(), None).unwrap();
    // link2 hangs from (0, 0, -1); turned a quarter turn about y, its cm is at x = -0.25.
    let f = scene.frames[0][1];
    let pose = Pose {
        origin: f.origin,
        rotation: frames::rotation_of(&f.quaternion),
    };
    let cm = pose.point(&scene.bodies[1].cm);
    assert!(
        (cm[0] + 0.25).abs() < 1e-12 && (cm[2] + 1.0).abs() < 1e-12,
        "{cm:?}"
    );
    assert_eq!(scene.bodies[1].parent, Some(0));
}

#[test]
fn a_driven_rotor_turns_with_time_and_sets_the_speed() {
    let rotor = "model r \"rotor\"\nparam w = 178\ngravity off\n\
         body hub {\n parent N\n joint revolute z coord psi driven w*t\n mass 1\n}\n\
         body blade {\n parent hub\n at (0.05, 0, 0)\n joint revolute y coord beta\n mass 0.1\n\
         cm (0.25, 0, 0)\n point tip (0.5, 0, 0)\n}\n";
    let m = model(rotor);
    let csv: String = std::iter::once("t,beta\n".to_string())
        .chain((0..200).map(|k| format!("{},0.05\n", k as f64 * 1e-3)))
        .collect();
    let scene = Scene::build(m.as_ref(), &motion(m.as_ref(), &csv).unwrap(), None).unwrap();
    for (k, frame) in scene.frames.iter().enumerate() {
        let t = scene.t[k];
        let pose = Pose {
            origin: frame[1].origin,
            rotation: frames::rotation_of(&frame[1].quaternion),
        };
        let tip = pose.point(&scene.bodies[1].points[0].offset);
        let radial = 0.05 + 0.5 * 0.05f64.cos();
        let want = [
            radial * (178.0 * t).cos(),
            radial * (178.0 * t).sin(),
            -0.5 * 0.05f64.sin(),
        ];
        for i in 0..3 {
            assert!(
                (tip[i] - want[i]).abs() < 1e-12,
                "t {t}: {tip:?} vs {want:?}"
            );
        }
    }
    assert!((scene.max_rate - 178.0).abs() < 1e-6, "{}", scene.max_rate);
    // 178 rad/s: at 0.02x a revolution takes 1.8 s; at 0.05x, 0.7 s, faster than one a
    // second.
    assert_eq!(scene.speed, 0.02);
    assert!(scene.warnings.is_empty(), "{:?}", scene.warnings);
    // 20 frames of the 200 samples: about 10 ms, 104 degrees of the hub, between frames.
    let coarse = Window {
        max_frames: 20,
        ..Window::default()
    };
    let sparse = Motion::from_csv(m.as_ref(), &table(&csv), Path::new("run.csv"), &coarse).unwrap();
    let scene = Scene::build(m.as_ref(), &sparse, None).unwrap();
    assert_eq!(scene.t.len(), 20);
    assert!(
        scene.warnings.iter().any(|w| w.contains("`hub`")),
        "{:?}",
        scene.warnings
    );
}

#[test]
fn a_missing_column_error_carries_the_file_the_column_and_the_columns_present() {
    let m = model(DOUBLE);
    match typed_motion(m.as_ref(), "t,theta1\n0,0\n").unwrap_err() {
        super::AnimateError::NoColumn {
            file,
            name,
            columns,
            ..
        } => {
            assert_eq!(file, Path::new("run.csv"));
            assert_eq!(name, "theta2");
            assert_eq!(columns, ["t", "theta1"]);
        }
        other => panic!("not a missing column: {other:?}"),
    }
}

#[test]
fn csv_errors_name_the_file_and_the_column() {
    let m = model(DOUBLE);
    let e = motion(m.as_ref(), "t,theta1\n0,0\n").unwrap_err();
    assert!(
        e.contains("run.csv") && e.contains("`theta2`") && e.contains("free coordinate"),
        "{e}"
    );
    let e = motion(m.as_ref(), "time,theta1,theta2\n0,0,0\n").unwrap_err();
    assert!(e.contains("run.csv") && e.contains("no column `t`"), "{e}");
    let e = motion(m.as_ref(), "t,theta1,theta2\n0,0,0\n0.1,0,0\n0.1,0,0\n").unwrap_err();
    assert!(
        e.contains("run.csv, line 4") && e.contains("does not increase"),
        "{e}"
    );
    let w = Window {
        from: Some(5.0),
        ..Window::default()
    };
    let e = Motion::from_csv(
        m.as_ref(),
        &table("t,theta1,theta2\n0,0,0\n"),
        Path::new("r.csv"),
        &w,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("no sample lies within --from 5"), "{e}");
}

#[test]
fn frames_are_capped_evenly_with_both_ends() {
    let t: Vec<f64> = (0..10_001).map(|k| k as f64).collect();
    let w = Window {
        max_frames: 7,
        ..Window::default()
    };
    assert_eq!(
        w.select(&t).unwrap(),
        vec![0, 1667, 3333, 5000, 6667, 8333, 10000]
    );
    let w = Window {
        from: Some(2.5),
        to: Some(5.0),
        max_frames: 100,
    };
    assert_eq!(w.select(&t).unwrap(), vec![3, 4, 5]);
}

#[test]
fn quaternions_round_trip_every_rotation() {
    let axes = [
        [1.0, 0.0, 0.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.6, -0.48, 0.64],
    ];
    for axis in axes {
        for k in 0..64 {
            let a = -3.2 + 0.1 * k as f64;
            let (s, c) = (a / 2.0).sin_cos();
            let q = [c, s * axis[0], s * axis[1], s * axis[2]];
            let back = quaternion(&frames::rotation_of(&q));
            let same: f64 = (0..4).map(|i| back[i] * q[i]).sum::<f64>().abs();
            assert!((same - 1.0).abs() < 1e-12, "{axis:?} {a}: {q:?} {back:?}");
        }
    }
}

/// A model whose names try to end the page's script and markup.
const HOSTILE: &str = "model evil \"</script><script>alert(1)</script> &<!--\"\n\
    param l = 1\ngravity off\n\
    body bob {\n parent N\n joint revolute y coord q\n mass 1\n cm (0, 0, -l)\n}\n";

#[test]
fn the_page_holds_no_script_end_and_its_data_reads_back() {
    let m = model(HOSTILE);
    let mut scene = Scene::build(
        m.as_ref(),
        &motion(m.as_ref(), "t,q\n0,0\n1,1\n").unwrap(),
        None,
    )
    .unwrap();
    // The language refuses line separators in its strings; a scene may still hold one.
    scene.bodies[0].name = "bob\u{2028}</SCRIPT >\u{2029}".into();
    let page = html::page(&scene);
    let lower = page.to_lowercase();
    // Exactly the two script elements' own end tags.
    assert_eq!(lower.matches("</script").count(), 2, "{page}");
    assert!(!page.contains('\u{2028}'));
    assert!(!lower.contains("<!--"));
    let start = page.find("id=\"kanesim-data\">").unwrap() + "id=\"kanesim-data\">".len();
    let end = start + page[start..].find("</script>").unwrap();
    let data: serde_json::Value = serde_json::from_str(&page[start..end]).unwrap();
    assert_eq!(data["title"].as_str(), scene.title.as_deref());
    assert_eq!(data["bodies"][0]["name"], "bob\u{2028}</SCRIPT >\u{2029}");
    assert_eq!(data["frames"].as_array().unwrap().len(), 2);
    assert!(
        page.contains("&lt;/script&gt;&lt;script&gt;alert(1)"),
        "{page}"
    );
    assert!(
        !html::page(&scene).is_empty() && html::page(&scene) == page,
        "reruns differ"
    );
}

#[test]
fn the_page_size_is_bounded_by_the_frame_cap() {
    let m = model(DOUBLE);
    let csv: String = std::iter::once("t,theta1,theta2\n".to_string())
        .chain((0..20_000).map(|k| {
            let t = k as f64 * 1e-3;
            format!("{t},{},{}\n", (3.0 * t).sin(), (5.0 * t).cos())
        }))
        .collect();
    let scene = Scene::build(m.as_ref(), &motion(m.as_ref(), &csv).unwrap(), None).unwrap();
    assert_eq!(scene.t.len(), MAX_FRAMES);
    let page = html::page(&scene);
    // Under 70 bytes per body per frame and 30 per time, plus the renderer.
    let bound = MAX_FRAMES * (2 * 70 + 30) + 40_000;
    assert!(page.len() < bound, "{} bytes, bound {bound}", page.len());
    assert!(page.len() > MAX_FRAMES * 2 * 20, "{} bytes", page.len());
}
