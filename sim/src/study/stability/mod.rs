//! The Calibre 3's stability maps (`kanesim study stability`, `kanesim stability map`):
//! where in the space of its uncertain parameters the rotor's steady state exists and is
//! stable, hovering under its flight controller (the model as it is), in the paper's
//! set-up (free in space, no air, no controller) and on the ground; and where a
//! run from rest shows a Z line near the paper's 16.36 Hz, with the mechanism predicted
//! there (the 1P sideband of the free fuselage's nutation) set against the line found.

pub mod lag_line;
pub mod map;
mod plots;
mod report;

use std::path::{Path, PathBuf};

use serde_json::json;

use crate::plot::{ImageFormat, PictureDir};
use crate::study::StudyError;
use crate::study::configuration::Configuration;
use crate::study::helicopter::names;
use crate::study::helicopter::runs;
use crate::study::outputs::StudyFiles;
use map::{GridAxis, MapSpec, Measure, StabilityMap};

/// The paper's Z line (Hz) the line maps look for.
pub const PAPER_LINE_HZ: f64 = 16.36;

/// Half the width of the paper's frequency bin (Hz): 1 kHz / 4096 points / 2.
pub const PAPER_LINE_HALF_WIDTH_HZ: f64 = 0.12;

/// Everything `study stability` needs.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityConfig {
    /// The helicopter model.
    pub model: PathBuf,
    /// Points per axis of every map.
    pub points: usize,
    /// Parameter values for every map (`--set`): set first at every point, so a map's own
    /// fixed values and its axes have the last word.
    pub sets: Vec<(String, f64)>,
    /// Worker threads.
    pub threads: usize,
    /// Show progress bars on stderr.
    pub progress: bool,
}

/// The parameter values of `configuration` in the model, with the tail rotor stopped.
fn configured(
    model: &Path,
    configuration: Configuration,
) -> Result<Vec<(String, f64)>, StudyError> {
    let m = runs::open(model, &[])?;
    let mut o = configuration.overrides(m.as_ref());
    o.push((names::OMEGA_T.to_string(), 0.0));
    Ok(o)
}

/// The default maps with `n` points per axis, the tail rotor stopped: (roll inertia ×
/// second blade mass) for stability, hovering and in the paper's set-up; (lag damping ×
/// flap stiffness) hovering, where the regressive lag mode could meet a body mode (air
/// resonance); (lag damping × skid stiffness) on the ground (ground resonance); and (roll
/// inertia × second blade mass) for the 16.36 Hz line, hovering and in the paper's
/// set-up. `sets` (the `--set` values) come first in every map's fixed values, so the
/// map's configuration, its own values and its axes override them.
pub fn default_maps(
    model: &Path,
    n: usize,
    sets: &[(String, f64)],
) -> Result<Vec<MapSpec>, StudyError> {
    let with_sets = |configuration| -> Result<Vec<(String, f64)>, StudyError> {
        Ok(sets
            .iter()
            .cloned()
            .chain(configured(model, configuration)?)
            .collect())
    };
    let hover = with_sets(Configuration::Hover)?;
    let ground = with_sets(Configuration::Ground)?;
    let literal = with_sets(Configuration::PaperLiteral)?;
    let inertia = GridAxis::linear(names::IXX_F, 0.01, 0.12, n);
    let imbalance = GridAxis::linear(names::MB2, 0.121, 0.321, n);
    // The line maps leave out the balanced rotor, which has no 1P line to compare with.
    let imbalanced = GridAxis::linear(names::MB2, 0.131, 0.321, n);
    let lag_damping = GridAxis::linear(names::rotor::C_LAG, 0.0, 2.0, n);
    let flap = GridAxis::linear(names::rotor::K_FLAP, 0.0, 200.0, n);
    let skids = GridAxis::linear(names::K_SUPPORT_VERTICAL, 1000.0, 13000.0, n);
    // The paper's line is bin 67 of a 4096-point FFT at 1 kHz: 16.36 ± 0.12 Hz, from runs
    // of 5 s as the paper's.
    let line = Measure::Line {
        target_hz: PAPER_LINE_HZ,
        half_width_hz: PAPER_LINE_HALF_WIDTH_HZ,
        t_end: 5.0,
    };
    let spec = |name: &str,
                title: &str,
                fixed: &Vec<(String, f64)>,
                x: &GridAxis,
                y: &GridAxis,
                m: &Measure| MapSpec {
        name: name.into(),
        title: title.into(),
        fixed: fixed.clone(),
        x: x.clone(),
        y: y.clone(),
        measure: m.clone(),
    };
    let st = Measure::Stability;
    Ok(vec![
        spec(
            "inertia_imbalance_hover",
            "largest Floquet multiplier, hovering under the flight controller",
            &hover,
            &inertia,
            &imbalance,
            &st,
        ),
        spec(
            "inertia_imbalance_paper_literal",
            "largest Floquet multiplier, the paper's set-up: free in space, no air, no controller",
            &literal,
            &inertia,
            &imbalance,
            &st,
        ),
        spec(
            "lag_damping_flap_hover",
            "largest Floquet multiplier, hovering: air resonance over lag damping and flap stiffness",
            &hover,
            &lag_damping,
            &flap,
            &st,
        ),
        spec(
            "lag_damping_skids_ground",
            "largest Floquet multiplier, on the ground: ground resonance over lag damping and skid stiffness",
            &ground,
            &lag_damping,
            &skids,
            &st,
        ),
        spec(
            "line_16hz_hover",
            "Z line near 16.36 Hz over the 1P line, from rest, hovering",
            &hover,
            &inertia,
            &imbalanced,
            &line,
        ),
        spec(
            "line_16hz_paper_literal",
            "Z line near 16.36 Hz over the 1P line, from rest, the paper's set-up",
            &literal,
            &inertia,
            &imbalanced,
            &line,
        ),
    ])
}

/// The map named `name` among the defaults (with the `--set` values `sets`).
pub fn default_map(
    model: &Path,
    name: &str,
    n: usize,
    sets: &[(String, f64)],
) -> Result<MapSpec, StudyError> {
    let maps = default_maps(model, n, sets)?;
    let names: Vec<String> = maps.iter().map(|m| m.name.clone()).collect();
    maps.into_iter().find(|m| m.name == name).ok_or_else(|| {
        StudyError::Failed(format!(
            "unknown map `{name}` (expected one of {})",
            names.join(", ")
        ))
    })
}

/// The nutation of the fuselage carrying the spinning rotor at one point of a line map:
/// the least-damped oscillatory Floquet mode (above 1 Hz) of the balanced rotor of the
/// same mass (both blades at the mean of `Mb` and `Mb2`) at the point's parameters, whose
/// steady state is the rest state.
#[derive(Clone, Debug, PartialEq)]
pub struct Nutation {
    /// The point's row-major index.
    pub index: usize,
    /// The mode's frequency (Hz, the branch below 1/2T).
    pub frequency_hz: f64,
    /// Its multiplier modulus.
    pub modulus: f64,
}

/// The nutation at point `index` of `spec`.
pub fn nutation(model: &Path, spec: &MapSpec, index: usize) -> Result<Nutation, StudyError> {
    let mut m = runs::open(model, &spec.overrides(index))?;
    runs::balance_rotor(m.as_mut())?;
    let omega = runs::param(m.as_ref(), names::OMEGA)?;
    let f = crate::linear::floquet(m.as_mut(), 2.0 * std::f64::consts::PI / omega)?;
    let mode = f
        .multipliers
        .iter()
        .filter(|m| m.frequency_hz > 1.0)
        .max_by(|a, b| a.modulus.total_cmp(&b.modulus))
        .ok_or("the balanced model has no oscillatory Floquet mode")?;
    Ok(Nutation {
        index,
        frequency_hz: mode.frequency_hz,
        modulus: mode.modulus,
    })
}

/// The nutation at every point of a line map whose line is comparable to 1P.
fn comparable_nutation(model: &Path, map: &StabilityMap) -> Result<Vec<Nutation>, StudyError> {
    map.points
        .iter()
        .filter(|p| p.value.is_some_and(|v| v >= report::COMPARABLE))
        .map(|p| nutation(model, &map.spec, p.index))
        .collect()
}

/// A computed map with, for a line map, the nutation frequencies of its columns.
#[derive(Clone, Debug)]
pub struct MapResult {
    /// The map.
    pub map: StabilityMap,
    /// Line maps: the nutation at each point whose line is comparable to 1P; empty for
    /// stability maps.
    pub nutation: Vec<Nutation>,
    /// The 1P frequency of the model (Hz).
    pub one_p_hz: f64,
    /// Line maps: the regressive lag line at the map's fixed values, set against the
    /// paper's line; `None` for stability maps.
    pub lag_line: Option<lag_line::LagLine>,
}

/// Computes every default map.
pub fn run_study(config: &StabilityConfig) -> Result<Vec<MapResult>, StudyError> {
    let model = runs::open(&config.model, &config.sets)?;
    let one_p_hz = runs::param(model.as_ref(), names::OMEGA)? / (2.0 * std::f64::consts::PI);
    let mut out = Vec::new();
    for spec in default_maps(&config.model, config.points, &config.sets)? {
        let map = map::compute(&config.model, &spec, None, config.threads, config.progress)?;
        let (nutation, lag) = match spec.measure {
            Measure::Line { target_hz, .. } => {
                let fixed = runs::open(&config.model, &spec.fixed)?;
                (
                    comparable_nutation(&config.model, &map)?,
                    Some(lag_line::lag_line(fixed.as_ref(), target_hz)?),
                )
            }
            Measure::Stability => (Vec::new(), None),
        };
        out.push(MapResult {
            map,
            nutation,
            one_p_hz,
            lag_line: lag,
        });
    }
    Ok(out)
}

/// Every file a study of `config` writes into `out` with pictures of format `plots`: per
/// default map its JSON and its heat map, then `summary.json` and `report.md`. The command
/// line checks them before the work.
pub fn output_files(
    config: &StabilityConfig,
    out: &Path,
    plots: ImageFormat,
) -> Result<StudyFiles, StudyError> {
    let maps = default_maps(&config.model, config.points, &config.sets)?;
    let names: Vec<&str> = maps.iter().map(|m| m.name.as_str()).collect();
    Ok(files_of(&names, out, plots))
}

/// The files of a study of the maps `names`: what [`output_files`] lists and
/// [`write_outputs`] writes.
fn files_of(names: &[&str], out: &Path, plots: ImageFormat) -> StudyFiles {
    let mut files = Vec::new();
    for name in names {
        files.push(format!("{name}.json"));
        files.push(plots.file_name(name));
    }
    files.extend(["summary.json".to_string(), "report.md".to_string()]);
    StudyFiles::new(out, files)
}

/// Writes each map's JSON and heat map, `summary.json` and `report.md` into `out` (the
/// files of [`output_files`]); returns the report's path.
pub fn write_outputs(
    maps: &[MapResult],
    out: &Path,
    plots: ImageFormat,
) -> Result<PathBuf, StudyError> {
    let names: Vec<&str> = maps.iter().map(|m| m.map.spec.name.as_str()).collect();
    let files = files_of(&names, out, plots);
    let pictures = PictureDir {
        dir: out,
        format: plots,
    };
    files.create_dir()?;
    let mut figures = Vec::new();
    for m in maps {
        let name = &m.map.spec.name;
        files.write(&format!("{name}.json"), m.map.to_json().as_bytes())?;
        files.path(&plots.file_name(name))?;
        figures.push(plots::heat_map(&m.map, &pictures)?);
    }
    let summary = json!({
        "maps": maps.iter().map(report::summary).collect::<Vec<_>>(),
    });
    let text = serde_json::to_string_pretty(&summary).map_err(StudyError::from)?;
    files.write("summary.json", format!("{text}\n").as_bytes())?;
    files.write("report.md", report::report(maps, &figures).as_bytes())?;
    files.path("report.md")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn calibre3() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/calibre3.mdl")
    }

    #[test]
    fn set_values_come_first_so_the_maps_own_settings_win() {
        let sets = vec![("support".to_string(), 1.0), ("k_gz".to_string(), 3000.0)];
        for spec in default_maps(&calibre3(), 2, &sets).unwrap() {
            assert_eq!(spec.fixed[..2], sets[..], "{}", spec.name);
            let o = spec.overrides(0);
            let last = |name: &str| o.iter().rev().find(|(n, _)| n == name).map(|p| p.1);
            if spec.y.parameter != "k_gz" {
                assert_eq!(last("k_gz"), Some(3000.0), "{}", spec.name);
            }
            // Only the ground map stands on the skids, whatever `--set` says.
            let support = if spec.name.ends_with("_ground") {
                1.0
            } else {
                0.0
            };
            assert_eq!(last("support"), Some(support), "{}", spec.name);
        }
    }
}
