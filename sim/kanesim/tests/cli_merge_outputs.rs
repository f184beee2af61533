//! The merges check their parts (declared shares, settings, every value complete) and
//! the studies check every file they write before any work: the exit status, the message
//! naming the file and what is wrong, and the files that existed before, byte-identical
//! afterwards.

use std::fs;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::time::Instant;

use serde_json::{Value, json};

mod support;

use support::{assert_refused_at_once as assert_refused, kanesim_in, stderr};

/// Every file and folder under `dir` (links not followed), with a file's bytes.
fn tree(dir: &Path) -> Vec<(PathBuf, Option<Vec<u8>>)> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for entry in fs::read_dir(&d).unwrap() {
            let path = entry.unwrap().path();
            let meta = fs::symlink_metadata(&path).unwrap();
            if meta.is_dir() {
                stack.push(path.clone());
                out.push((path, None));
            } else if meta.is_file() {
                let bytes = fs::read(&path).unwrap();
                out.push((path, Some(bytes)));
            } else {
                out.push((path, None));
            }
        }
    }
    out.sort();
    out
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&fs::read_to_string(path).unwrap()).unwrap()
}

fn write_json(path: &Path, v: &Value) {
    fs::write(path, serde_json::to_string_pretty(v).unwrap()).unwrap();
}

/// `isolation table` on a 2 x 2 grid with two candidates: a fraction of a second.
fn tiny_table(dir: &Path, shard: Option<&str>, out: &str) {
    let mut args = vec![
        "isolation",
        "table",
        "--f-min",
        "2",
        "--f-max",
        "16",
        "--f-step",
        "14",
        "--candidates",
        "2",
        "--refine",
        "0",
        "--threads",
        "1",
        "--out",
        out,
    ];
    if let Some(s) = shard {
        args.extend(["--shard", s]);
    }
    let o = kanesim_in(dir, &args);
    assert!(o.status.success(), "{}", stderr(&o));
}

/// A merge of `parts` into `merged.json` (which holds `keep`) is refused with `needles`,
/// and no file in `dir` changes.
fn merge_refused(dir: &Path, command: &str, parts: &[&str], needles: &[&str]) {
    let before = tree(dir);
    let mut args = vec![command, "merge"];
    args.extend(parts);
    args.extend(["--out", "merged.json"]);
    let o = kanesim_in(dir, &args);
    assert_refused(&o, needles);
    assert_eq!(tree(dir), before, "a refused merge changed a file");
}

#[test]
fn a_table_merge_refuses_wrong_shares_settings_and_incomplete_cells_by_part() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    tiny_table(dir, Some("1/2"), "p1.json");
    tiny_table(dir, Some("2/2"), "p2.json");
    tiny_table(dir, None, "whole.json");
    fs::write(dir.join("merged.json"), "keep").unwrap();
    let p1 = read_json(&dir.join("p1.json"));
    let p2 = read_json(&dir.join("p2.json"));
    let variant = |name: &str, base: &Value, edit: &dyn Fn(&mut Value)| {
        let mut v = base.clone();
        edit(&mut v);
        write_json(&dir.join(name), &v);
    };
    variant("a.json", &p1, &|v| {
        v["shard"] = json!({"index": 1, "count": 3})
    });
    merge_refused(
        dir,
        "isolation",
        &["a.json", "p2.json"],
        &["part p2.json declares share 2/2 but a.json declares 1/3"],
    );
    merge_refused(
        dir,
        "isolation",
        &["p2.json", "p2.json"],
        &["part p2.json declares share 2/2, as p2.json does"],
    );
    merge_refused(
        dir,
        "isolation",
        &["p1.json"],
        &["no part declares share 2/2"],
    );
    variant("norms.json", &p1, &|v| {
        v["rms_acceleration"][0][1] = Value::Null
    });
    merge_refused(
        dir,
        "isolation",
        &["norms.json", "p2.json"],
        &[
            "part norms.json: the cell f_y = 2 Hz, f_z = 16 Hz of its share 1/2 has no `rms_acceleration`",
        ],
    );
    variant("negative.json", &p2, &|v| {
        v["los_jitter_rad"][1][0] = json!(-1.0)
    });
    merge_refused(
        dir,
        "isolation",
        &["p1.json", "negative.json"],
        &[
            "part negative.json",
            "`los_jitter_rad` = -1",
            "not a finite number",
        ],
    );
    variant("foreign.json", &p1, &|v| {
        v["best_c"][1] = p2["best_c"][1].clone();
    });
    merge_refused(
        dir,
        "isolation",
        &["foreign.json", "p2.json"],
        &[
            "part foreign.json has a value for the cell f_y = 16 Hz, f_z = 2 Hz, which its share 1/2 does not own",
        ],
    );
    variant("settings.json", &p2, &|v| {
        v["provenance"]["settings"]["amplitude_m"] = json!([0.002, 0.001]);
    });
    merge_refused(
        dir,
        "isolation",
        &["p1.json", "settings.json"],
        &[
            "part settings.json has amplitude_m = [0.002,0.001], but p1.json has amplitude_m = [0.001,0.001]",
        ],
    );
    variant("model.json", &p2, &|v| {
        v["provenance"]["model_hash"] = json!("0000000000000000");
    });
    merge_refused(
        dir,
        "isolation",
        &["p1.json", "model.json"],
        &["part model.json was computed from another platform model than p1.json"],
    );
    // The good parts, in either order, still merge into the unsharded table.
    let o = kanesim_in(
        dir,
        &[
            "isolation",
            "merge",
            "p2.json",
            "p1.json",
            "--out",
            "merged.json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        fs::read(dir.join("merged.json")).unwrap(),
        fs::read(dir.join("whole.json")).unwrap()
    );
}

/// `stability map lag_damping_skids_ground` on a 2 x 2 grid, one share.
fn tiny_map(dir: &Path, shard: Option<&str>, out: &str) {
    let mut args = vec![
        "stability",
        "map",
        "lag_damping_skids_ground",
        "--points",
        "2",
        "--threads",
        "2",
        "--out",
        out,
    ];
    if let Some(s) = shard {
        args.extend(["--shard", s]);
    }
    let o = kanesim_in(dir, &args);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn a_map_merge_refuses_wrong_shares_maps_and_incomplete_points_by_part() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    tiny_map(dir, Some("1/2"), "m1.json");
    tiny_map(dir, Some("2/2"), "m2.json");
    tiny_map(dir, None, "whole.json");
    fs::write(dir.join("merged.json"), "keep").unwrap();
    let m1 = read_json(&dir.join("m1.json"));
    let m2 = read_json(&dir.join("m2.json"));
    let variant = |name: &str, base: &Value, edit: &dyn Fn(&mut Value)| {
        let mut v = base.clone();
        edit(&mut v);
        write_json(&dir.join(name), &v);
    };
    variant("a.json", &m1, &|v| v["shard"] = json!("1/3"));
    merge_refused(
        dir,
        "stability",
        &["a.json", "m2.json"],
        &["part m2.json declares share 2/2 but a.json declares 1/3"],
    );
    merge_refused(
        dir,
        "stability",
        &["m2.json", "m2.json"],
        &["part m2.json declares share 2/2, as m2.json does"],
    );
    variant("empty.json", &m2, &|v| {
        v["points"][0]["value"] = Value::Null;
        v["points"][0]["frequency_hz"] = Value::Null;
        v["points"][0]["error"] = Value::Null;
    });
    merge_refused(
        dir,
        "stability",
        &["m1.json", "empty.json"],
        &["part empty.json: point 2 (c_lag = 0, k_gz = 13000) has neither a value nor an error"],
    );
    variant("short.json", &m1, &|v| {
        v["points"].as_array_mut().unwrap().pop();
    });
    merge_refused(
        dir,
        "stability",
        &["short.json", "m2.json"],
        &["part short.json: point 1 (c_lag = 2, k_gz = 1000) of its share 1/2 is missing"],
    );
    variant("set.json", &m2, &|v| {
        v["fixed"]
            .as_array_mut()
            .unwrap()
            .insert(0, json!(["k_gx", 5000.0]));
    });
    merge_refused(
        dir,
        "stability",
        &["m1.json", "set.json"],
        &["part set.json has other `fixed` values"],
    );
    variant("whole_part.json", &m2, &|v| v["shard"] = Value::Null);
    merge_refused(
        dir,
        "stability",
        &["m1.json", "whole_part.json"],
        &["part whole_part.json declares no share"],
    );
    let o = kanesim_in(
        dir,
        &[
            "stability",
            "merge",
            "m1.json",
            "m2.json",
            "--out",
            "merged.json",
        ],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(
        fs::read(dir.join("merged.json")).unwrap(),
        fs::read(dir.join("whole.json")).unwrap()
    );
}

#[test]
fn merge_parts_are_read_up_to_a_size_limit() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    // Sparse: no disk space, and refused from its size before it is read.
    let big = fs::File::create(dir.join("big.json")).unwrap();
    big.set_len((256 << 20) + 1).unwrap();
    drop(big);
    fs::write(dir.join("merged.json"), "keep").unwrap();
    let started = Instant::now();
    for command in ["isolation", "stability"] {
        merge_refused(
            dir,
            command,
            &["big.json"],
            &["big.json is larger than the limit of 268435456 bytes (256 MiB)"],
        );
    }
    assert!(started.elapsed().as_secs() < 20, "the part was read");
}

/// A study run in `dir` is refused with `needles` before any work (quickly), and nothing
/// under `dir` changes.
fn study_refused(dir: &Path, args: &[&str], needles: &[&str]) {
    let before = tree(dir);
    let started = Instant::now();
    let o = kanesim_in(dir, args);
    assert_refused(&o, needles);
    assert!(
        started.elapsed().as_secs() < 20,
        "{args:?}: the check came after the work"
    );
    assert_eq!(
        tree(dir),
        before,
        "{args:?}: a refused study changed a file"
    );
}

fn read_only(path: &Path) {
    fs::write(path, "old results").unwrap();
    fs::set_permissions(path, fs::Permissions::from_mode(0o444)).unwrap();
}

#[test]
fn a_study_checks_every_file_it_writes_before_any_work() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    fs::create_dir(dir.join("iso")).unwrap();
    read_only(&dir.join("iso/summary.json"));
    study_refused(
        dir,
        &["study", "isolation", "--out", "iso"],
        &["--out iso/summary.json: the file is read-only"],
    );
    fs::set_permissions(
        dir.join("iso/summary.json"),
        fs::Permissions::from_mode(0o644),
    )
    .unwrap();
    fs::create_dir(dir.join("iso/report.md")).unwrap();
    study_refused(
        dir,
        &["study", "isolation", "--out", "iso"],
        &["--out iso/report.md: is a directory"],
    );
    fs::remove_dir(dir.join("iso/report.md")).unwrap();
    // The table it reads is one of the files it would write: directly or through a link.
    fs::write(dir.join("iso/table.json"), "a table").unwrap();
    std::os::unix::fs::symlink("iso/table.json", dir.join("link.json")).unwrap();
    for table in ["iso/table.json", "link.json"] {
        study_refused(
            dir,
            &["study", "isolation", "--table", table, "--out", "iso"],
            &["--out iso/table.json: this is the input", table],
        );
    }
    fs::create_dir(dir.join("vib")).unwrap();
    read_only(&dir.join("vib/main_rotor_only.csv"));
    study_refused(
        dir,
        &["study", "vibration", "--out", "vib"],
        &["--out vib/main_rotor_only.csv: the file is read-only"],
    );
    fs::create_dir(dir.join("vib/time_z.png")).unwrap();
    study_refused(
        dir,
        &["study", "vibration", "--plots", "png", "--out", "vib"],
        &["--out vib/time_z.png: is a directory"],
    );
    fs::create_dir(dir.join("stab")).unwrap();
    read_only(&dir.join("stab/lag_damping_skids_ground.svg"));
    study_refused(
        dir,
        &["study", "stability", "--points", "2", "--out", "stab"],
        &["--out stab/lag_damping_skids_ground.svg: the file is read-only"],
    );
}

#[test]
fn study_all_checks_every_study_folder_and_the_headline_before_the_first_study() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    fs::create_dir_all(dir.join("res/isolation/report.md")).unwrap();
    study_refused(
        dir,
        &["study", "all", "--out", "res"],
        &["--out res/isolation/report.md: is a directory"],
    );
    assert!(!dir.join("res/vibration").exists(), "the first study ran");
    fs::remove_dir(dir.join("res/isolation/report.md")).unwrap();
    fs::create_dir(dir.join("res/stability")).unwrap();
    read_only(&dir.join("res/stability/summary.json"));
    study_refused(
        dir,
        &["study", "all", "--out", "res"],
        &["--out res/stability/summary.json: the file is read-only"],
    );
    fs::remove_file(dir.join("res/stability/summary.json")).unwrap();
    read_only(&dir.join("res/headline.md"));
    study_refused(
        dir,
        &["study", "all", "--out", "res"],
        &["--out res/headline.md: the file is read-only"],
    );
}

#[test]
fn a_study_writes_exactly_the_files_it_checked_and_replaces_writable_ones() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path();
    fs::create_dir(dir.join("stab")).unwrap();
    fs::write(dir.join("stab/summary.json"), "old results").unwrap();
    let o = kanesim_in(
        dir,
        &["study", "stability", "--points", "2", "--out", "stab"],
    );
    assert!(o.status.success(), "{}", stderr(&o));
    let config = sim::study::stability::StabilityConfig {
        model: "models/calibre3.mdl".into(),
        points: 2,
        sets: Vec::new(),
        threads: 1,
        progress: false,
    };
    let listed = sim::study::stability::output_files(
        &config,
        &dir.join("stab"),
        sim::plot::ImageFormat::Svg,
    )
    .unwrap();
    let mut listed = listed.names().to_vec();
    listed.sort();
    let mut written: Vec<String> = fs::read_dir(dir.join("stab"))
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    written.sort();
    assert_eq!(written, listed);
    assert_ne!(
        fs::read(dir.join("stab/summary.json")).unwrap(),
        b"old results"
    );
}
