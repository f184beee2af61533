//! The README's headline tables, written by `kanesim study all` to `results/headline.md`
//! from the three studies' `summary.json` files, so that every figure in them is one the
//! run computed. The README holds the file verbatim between `<!-- headline:begin -->` and
//! `<!-- headline:end -->`; CI reruns `study all` and fails when the two differ.

use std::fmt::Write;
use std::path::Path;

use serde_json::Value;

use crate::study::StudyError;

/// The line that opens the README's copy of the headline.
pub const BEGIN: &str = "<!-- headline:begin -->";
/// The line that closes it.
pub const END: &str = "<!-- headline:end -->";

/// The largest `summary.json` read back (bytes): the studies write a few hundred KiB.
const MAX_SUMMARY_BYTES: u64 = 64 << 20;

/// A number as the reports print it: four significant digits, or "—" when absent.
fn num(v: &Value) -> String {
    match v.as_f64() {
        Some(0.0) => "0".into(),
        Some(x) if x.abs() >= 1e-3 && x.abs() < 1e5 => {
            let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
            format!("{x:.digits$}")
        }
        Some(x) => format!("{x:.3e}"),
        None => "—".into(),
    }
}

/// A number scaled by `k` (units), as [`num`] prints it.
fn scaled(v: &Value, k: f64) -> String {
    num(&v.as_f64().map_or(Value::Null, |x| Value::from(x * k)))
}

/// The steady state of a case: its orbit's largest multiplier and what it says.
fn steady(case: &Value) -> String {
    match case["periodic_orbit"]["max_multiplier_modulus"].as_f64() {
        Some(m) if m <= crate::linear::periodic::STABLE_MODULUS => {
            format!("stable, max \\|μ\\| = {m:.6}")
        }
        Some(m) => format!("unstable, max \\|μ\\| = {m:.6}"),
        None => "no periodic orbit found".into(),
    }
}

/// The strongest peaks of one axis of a case, with their verdicts.
fn peaks(case: &Value, axis: &str, n: usize) -> String {
    let Some(list) = case[axis]["peaks"].as_array() else {
        return "—".into();
    };
    list.iter()
        .take(n)
        .map(|p| {
            let label = p["explained_by"]["line"].as_str().unwrap_or("");
            let verdict = p["verdict"].as_str().unwrap_or("?");
            if label.is_empty() {
                format!("{} Hz ({verdict})", num(&p["frequency_hz"]))
            } else {
                format!("{} Hz ({label}, {verdict})", num(&p["frequency_hz"]))
            }
        })
        .collect::<Vec<_>>()
        .join(", ")
}

/// The largest attitude angle of a case (degrees).
fn attitude_deg(case: &Value) -> String {
    let m = &case["motion"];
    let max = m["max_pitch_rad"]
        .as_f64()
        .zip(m["max_roll_rad"].as_f64())
        .map(|(p, r)| p.max(r).to_degrees());
    max.map_or("—".into(), |d| num(&Value::from(d)))
}

/// The vibration study's table: one column per configuration.
fn vibration(s: &mut String, v: &Value) {
    let cases = &v["cases"];
    let columns = [
        ("hover (the default)", "main_rotor_only"),
        ("hover, the paper's imbalance", "paper_imbalance"),
        ("ground", "ground"),
        ("ground, the paper's imbalance", "ground_paper_imbalance"),
        ("the paper's set-up (`paper_literal`)", "paper_literal"),
    ];
    let _ = writeln!(s, "| | {} | paper |", columns.map(|c| c.0).join(" | "));
    let _ = writeln!(s, "|---|{}---|", "---|".repeat(columns.len()));
    let row = |s: &mut String, what: &str, f: &dyn Fn(&Value) -> String, paper: &str| {
        let cells: Vec<String> = columns.iter().map(|(_, c)| f(&cases[*c])).collect();
        let _ = writeln!(s, "| {what} | {} | {paper} |", cells.join(" | "));
    };
    row(
        s,
        "case",
        &|c| c["title"].as_str().unwrap_or("—").to_string(),
        "§4",
    );
    row(s, "steady state (periodic orbit)", &steady, "—");
    row(s, "strongest X lines", &|c| peaks(c, "x", 2), "28.32 Hz");
    row(
        s,
        "strongest Z lines",
        &|c| peaks(c, "z", 3),
        "16.36, 28.32 Hz",
    );
    row(
        s,
        "largest pitch or roll after the start-up (°)",
        &attitude_deg,
        "—",
    );
    row(
        s,
        "pitch or roll past 30° at (s)",
        &|c| match c["motion"]["tumble_time_s"].as_f64() {
            Some(t) => num(&Value::from(t)),
            None => "never".into(),
        },
        "—",
    );
    row(
        s,
        "contacts: largest uplift (mm), smallest normal force (N)",
        &|c| match c.get("contacts") {
            Some(k) => format!(
                "{}, {}",
                scaled(&k["max_uplift_m"], 1e3),
                num(&k["min_force_n"])
            ),
            None => "free".into(),
        },
        "—",
    );
    s.push('\n');
    vibration_findings(s, v);
    s.push('\n');
}

/// The vibration study's findings below its table: the sweeps' fits, the controller's
/// effect, the lift-off imbalance and the spectral resolution.
fn vibration_findings(s: &mut String, v: &Value) {
    let checks = &v["checks"];
    let _ = writeln!(
        s,
        "- 1P amplitude on X against the imbalance (hovering, Mb2 − Mb from 0 to 40 g): R² = {}; the 2P line on Z grows as the imbalance to the power {}.",
        num(&checks["imbalance_sweep_r_squared"]),
        num(&checks["z_two_p_imbalance_exponent"])
    );
    let c = &v["controller_effect"];
    if !c.is_null() {
        let _ = writeln!(
            s,
            "- Halving the flight controller's bandwidth changes the 1P–3P lines of the mass centre's acceleration by at most {} % (`{}` against `{}`).",
            scaled(&c["max_relative_change"], 100.0),
            c["nominal"].as_str().unwrap_or("?"),
            c["slower"].as_str().unwrap_or("?")
        );
    }
    let l = &v["lift_off"];
    match l["predicted_imbalance_kg"].as_f64() {
        Some(p) => {
            let _ = writeln!(
                s,
                "- On the ground a skid contact (`{}`) first lifts at an imbalance of {} g, predicted from the 5 g case; at 0.9 times it the contact keeps {} % of its static load (linear: 10 %), {}.",
                l["first_contact"].as_str().unwrap_or("?"),
                num(&Value::from(p * 1e3)),
                scaled(&l["check_margin"], 100.0),
                if l["confirmed"].as_bool() == Some(true) {
                    "which confirms it"
                } else {
                    "which does not confirm it"
                }
            );
        }
        None => {
            let _ = writeln!(
                s,
                "- Lift-off imbalance not computed: {}.",
                l["error"].as_str().unwrap_or("?")
            );
        }
    }
    if let Some(r) = v["spectrum_resolution_hz"].as_f64() {
        let _ = writeln!(
            s,
            "- Spectral resolution {} Hz (the paper's: 1 kHz / 4096 points = 0.244 Hz).",
            num(&Value::from(r))
        );
    }
}

/// The stability maps: stable, unstable and orbit-less points per map, and the line maps.
fn stability(s: &mut String, st: &Value) {
    let _ = writeln!(
        s,
        "| map | points | stable | unstable | no orbit |\n|---|---|---|---|---|"
    );
    let maps = st["maps"].as_array().cloned().unwrap_or_default();
    for m in maps.iter().filter(|m| m.get("stable").is_some()) {
        let _ = writeln!(
            s,
            "| `{}` ({} × {}) | {} | {} | {} | {} |",
            m["map"].as_str().unwrap_or("?"),
            m["x"].as_str().unwrap_or("?"),
            m["y"].as_str().unwrap_or("?"),
            m["points"],
            m["stable"],
            m["unstable"],
            m["no_orbit"]
        );
    }
    s.push('\n');
    for m in maps.iter().filter(|m| m.get("comparable_points").is_some()) {
        let lag = &m["regressive_lag"];
        let _ = writeln!(
            s,
            "- `{}`: a Z line within 0.12 Hz of 16.36 Hz at {} of {} points, of at least half the 1P line at {}; the articulated rotor's regressive lag line lies at {} Hz ({} Hz damped; on 16.36 Hz only if the lag mode decayed by e in {} s).",
            m["map"].as_str().unwrap_or("?"),
            m["points_with_line"],
            m["points"],
            m["comparable_points"],
            num(&lag["undamped_hz"]),
            num(&lag["damped_hz"]),
            num(&lag["decay_time_for_target_s"])
        );
    }
    s.push('\n');
}

/// The isolation study's table: per scenario, the study's criterion (the camera's steady
/// jitter) under each strategy (one column each, in the summary's order), and where the
/// ANFIS stands against the best passive damper, as its summary states them.
fn isolation(s: &mut String, iso: &Value) {
    let Some(scenarios) = iso["scenarios"].as_object() else {
        let _ = writeln!(s, "(no isolation summary)\n");
        return;
    };
    let strategies: Vec<String> = scenarios
        .values()
        .find_map(|sc| sc["strategies"].as_object())
        .map(|m| m.keys().cloned().collect())
        .unwrap_or_default();
    let _ = writeln!(
        s,
        "Camera jitter in steady state (mm: the RMS over the 0.5 s windows from 1 s on of the \
         camera's displacement about each window's line, both axes; the study's one criterion):\n"
    );
    let _ = writeln!(s, "| scenario | {} |", strategies.join(" | "));
    let _ = writeln!(s, "|---|{}", "---|".repeat(strategies.len()));
    for (name, sc) in scenarios {
        let cells: Vec<String> = strategies
            .iter()
            .map(|st| match &sc["strategies"][st]["criterion_m"] {
                Value::Null => "—".to_string(),
                v => scaled(v, 1e3),
            })
            .collect();
        let _ = writeln!(s, "| `{name}` | {} |", cells.join(" | "));
    }
    s.push('\n');
    for (name, sc) in scenarios {
        let r = &sc["ranking"];
        let _ = writeln!(
            s,
            "- `{name}`: ANFIS at {}× the best passive damper (C = {} N s/m){}; best: `{}`.",
            num(&r["anfis_ratio"]),
            num(&r["diagnosis"]["passive_best_c"]),
            if r["anfis_within_tolerance"].as_bool() == Some(true) {
                ", within 5 %"
            } else {
                ", not within 5 %"
            },
            r["places"][0]["strategy"].as_str().unwrap_or("?")
        );
    }
    if let Some(sc) = scenarios.get("paper_free") {
        let _ = writeln!(
            s,
            "- `paper_free`: {}; its largest pitch or roll {}°.\n",
            sc["title"].as_str().unwrap_or("?"),
            num(&sc["mount"]["max_attitude_deg"])
        );
    }
}

/// The headline from the three summaries.
pub fn headline(
    vibration_summary: &Value,
    stability_summary: &Value,
    isolation_summary: &Value,
) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Written by `kanesim study all` (`results/headline.md`); every figure is computed by that run.\n"
    );
    let _ = writeln!(s, "**The vibration study** (`results/vibration/`):\n");
    vibration(&mut s, vibration_summary);
    let _ = writeln!(s, "**The stability maps** (`results/stability/`):\n");
    stability(&mut s, stability_summary);
    let _ = writeln!(s, "**The isolation study** (`results/isolation/`):\n");
    isolation(&mut s, isolation_summary);
    while s.ends_with("\n\n") {
        s.pop();
    }
    s
}

/// The file [`write_headline`] writes into the parent folder of the studies.
pub const HEADLINE_FILE: &str = "headline.md";

/// Reads the three studies' `summary.json` under `out` and writes `out/headline.md`;
/// returns its path.
pub fn write_headline(out: &Path) -> Result<std::path::PathBuf, StudyError> {
    let read = |study: &str| -> Result<Value, StudyError> {
        let path = out.join(study).join("summary.json");
        let size = std::fs::metadata(&path)
            .map_err(|source| StudyError::Read {
                path: path.clone(),
                source,
            })?
            .len();
        if size > MAX_SUMMARY_BYTES {
            return Err(StudyError::Failed(format!(
                "{} is {size} bytes, more than a summary's {MAX_SUMMARY_BYTES}",
                path.display()
            )));
        }
        let text = crate::io::bounded::read_text_within(&path, crate::io::bounded::MAX_JSON_BYTES)?;
        serde_json::from_str(&text)
            .map_err(|e| StudyError::Failed(format!("{}: {e}", path.display())))
    };
    let text = headline(
        &read("vibration")?,
        &read("stability")?,
        &read("isolation")?,
    );
    let path = out.join(HEADLINE_FILE);
    match crate::io::write_atomic(&path, text.as_bytes()) {
        Ok(()) => Ok(path),
        Err(source) => Err(StudyError::Write { path, source }),
    }
}

/// The README's copy of the headline: the lines between [`BEGIN`] and [`END`]; `None` when
/// the markers are missing.
pub fn readme_block(readme: &str) -> Option<&str> {
    let start = readme.find(BEGIN)? + BEGIN.len();
    let end = start + readme[start..].find(END)?;
    Some(readme[start..end].trim_matches('\n'))
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn the_readme_block_is_found_between_its_markers() {
        let readme = format!("intro\n{BEGIN}\n| a |\n\nline\n{END}\nrest");
        assert_eq!(readme_block(&readme), Some("| a |\n\nline"));
        assert_eq!(readme_block("no markers"), None);
    }

    #[test]
    fn figures_come_from_the_summaries() {
        let v = json!({
            "cases": {"main_rotor_only": {
                "title": "hovering",
                "periodic_orbit": {"max_multiplier_modulus": 0.99969},
                "x": {"peaks": [{"frequency_hz": 28.318, "verdict": "explained", "explained_by": {"line": "1P"}}]},
                "motion": {"max_pitch_rad": 0.001, "max_roll_rad": 0.0073},
            }},
            "checks": {"imbalance_sweep_r_squared": 0.99999},
            "controller_effect": {"max_relative_change": 0.0123, "nominal": "a", "slower": "b"},
            "lift_off": {"error": "none loaded"},
        });
        let text = headline(&v, &json!({"maps": []}), &json!({}));
        assert!(text.contains("stable, max \\|μ\\| = 0.999690"), "{text}");
        assert!(text.contains("28.32 Hz (1P, explained)"), "{text}");
        assert!(text.contains("at most 1.230 %"), "{text}");
        assert!(text.contains("0.4183"), "roll in degrees: {text}");
        assert!(text.contains("not computed: none loaded"), "{text}");
    }
}
