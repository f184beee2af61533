//! One map: a grid of two parameters, and at every point either the stability of the
//! rotor's periodic orbit (the largest Floquet multiplier modulus) or the strength of a
//! spectral line in a run from rest. Maps are computed whole or in shares (`--shard K/N`,
//! contiguous blocks of points in row-major order) and the shares merged; the bytes of a
//! merged map equal those of an unsharded one, whatever the threads.

use std::path::{Path, PathBuf};

use serde_json::{Value, json};

use crate::study::StudyError;
use crate::study::helicopter::names;
use crate::study::helicopter::runs::{self, Axis, RunSpec, SignalId, Start};
use crate::study::isolation::table::Shard;
use crate::study::shares::{DeclaredShare, check_shares};
use crate::study::vibration::analysis::AnalysisOptions;

/// The most values an axis of a map read back may have (`--points` is at most 60), so
/// that a part cannot make a merge allocate a grid of any size.
pub const MAX_AXIS_POINTS: usize = 60;

/// One axis of a map: a parameter and its values.
#[derive(Clone, Debug, PartialEq)]
pub struct GridAxis {
    /// The parameter's name in the model.
    pub parameter: String,
    /// Its values (SI), in order.
    pub values: Vec<f64>,
}

impl GridAxis {
    /// `n` evenly spaced values from `lo` to `hi` (`lo` alone when `n` is 1).
    pub fn linear(parameter: &str, lo: f64, hi: f64, n: usize) -> Self {
        let values = (0..n)
            .map(|k| {
                if n == 1 {
                    lo
                } else {
                    lo + (hi - lo) * k as f64 / (n - 1) as f64
                }
            })
            .collect();
        Self {
            parameter: parameter.to_string(),
            values,
        }
    }
}

/// What a map measures at each point.
#[derive(Clone, Debug, PartialEq)]
pub enum Measure {
    /// The largest Floquet multiplier modulus of the periodic orbit (tail rotor stopped).
    Stability,
    /// The strongest Z line of the mass centre within `half_width_hz` of `target_hz` in a
    /// run from rest of `t_end` seconds (0.5 s skipped), against the 1P line.
    Line {
        /// The frequency looked for (Hz).
        target_hz: f64,
        /// Half-width of the search band (Hz).
        half_width_hz: f64,
        /// Length of the run (s).
        t_end: f64,
    },
}

/// A map to compute.
#[derive(Clone, Debug, PartialEq)]
pub struct MapSpec {
    /// Identifier (file names, `summary.json`).
    pub name: String,
    /// One-line description.
    pub title: String,
    /// Parameter values set at every point besides the two axes (e.g. `support = 0`).
    pub fixed: Vec<(String, f64)>,
    /// The horizontal axis.
    pub x: GridAxis,
    /// The vertical axis.
    pub y: GridAxis,
    /// What is measured.
    pub measure: Measure,
}

impl MapSpec {
    /// Number of points.
    pub fn len(&self) -> usize {
        self.x.values.len() * self.y.values.len()
    }

    /// Whether the grid is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The overrides of point `k` (row-major: `y` outer, `x` inner).
    pub fn overrides(&self, k: usize) -> Vec<(String, f64)> {
        let nx = self.x.values.len();
        let mut o = self.fixed.clone();
        o.push((self.x.parameter.clone(), self.x.values[k % nx]));
        o.push((self.y.parameter.clone(), self.y.values[k / nx]));
        o
    }
}

/// The result at one point.
#[derive(Clone, Debug, PartialEq)]
pub struct PointResult {
    /// Row-major index.
    pub index: usize,
    /// Stability maps: the largest multiplier modulus; line maps: the line's amplitude
    /// over the 1P line's.
    pub value: Option<f64>,
    /// Stability maps: the frequency of the largest multiplier (Hz, modulo 1/T); line
    /// maps: the frequency of the line found (Hz).
    pub frequency_hz: Option<f64>,
    /// Why there is no value (no periodic orbit, a failed run, no line in the band).
    pub error: Option<String>,
}

/// A computed map, or a share of one.
#[derive(Clone, Debug, PartialEq)]
pub struct StabilityMap {
    /// What was computed.
    pub spec: MapSpec,
    /// The model file.
    pub model: PathBuf,
    /// FNV-1a hash of the model text (hex): shares of different models do not merge.
    pub model_hash: String,
    /// The share computed (`None`: the whole map).
    pub shard: Option<Shard>,
    /// The points computed, in index order.
    pub points: Vec<PointResult>,
}

/// Evaluates one point of `spec` on the model at `model_path`.
pub fn evaluate(model_path: &Path, spec: &MapSpec, index: usize) -> PointResult {
    let overrides = spec.overrides(index);
    let outcome = match &spec.measure {
        Measure::Stability => stability(model_path, &overrides),
        Measure::Line {
            target_hz,
            half_width_hz,
            t_end,
        } => line(model_path, &overrides, *target_hz, *half_width_hz, *t_end),
    };
    match outcome {
        Ok((value, frequency_hz)) => PointResult {
            index,
            value: Some(value),
            frequency_hz,
            error: None,
        },
        Err(e) => PointResult {
            index,
            value: None,
            frequency_hz: None,
            error: Some(e.to_string()),
        },
    }
}

/// The largest multiplier modulus of the orbit and its frequency.
fn stability(
    model_path: &Path,
    overrides: &[(String, f64)],
) -> Result<(f64, Option<f64>), StudyError> {
    let mut model = runs::open(model_path, overrides)?;
    let omega = runs::param(model.as_ref(), names::OMEGA)?;
    let period = 2.0 * std::f64::consts::PI / omega;
    let mut x0 = model.values().initial.clone();
    crate::study::helicopter::steady::remove_drift_of(model.as_mut(), &mut x0, period)?;
    let orbit = crate::study::helicopter::steady::steady_orbit(model.as_mut(), &x0, period)?;
    let top = orbit
        .multipliers
        .first()
        .ok_or("the Floquet multipliers did not converge")?;
    let f =
        top.multiplier_im.atan2(top.multiplier_re).abs() / (2.0 * std::f64::consts::PI * period);
    Ok((orbit.max_modulus(), Some(f)))
}

/// The strongest Z line in the band, over the 1P line, and its frequency.
fn line(
    model_path: &Path,
    overrides: &[(String, f64)],
    target_hz: f64,
    half_width_hz: f64,
    t_end: f64,
) -> Result<(f64, Option<f64>), StudyError> {
    let spec = RunSpec {
        name: "map point".into(),
        overrides: overrides.to_vec(),
        start: Start::Rest,
        t_end,
        dt_out: 1e-3,
        find_orbit: false,
    };
    let opts = AnalysisOptions::default();
    let run = runs::run(model_path, &spec, opts.spectrum.skip)?;
    let z = crate::study::vibration::analysis::analyse_signal(
        &run,
        SignalId::cm_position(Axis::Z),
        &[],
        &opts,
    )?;
    let one_p = z.one_p.ok_or("no 1P line on Z")?;
    let found = z
        .tracking
        .iter()
        .filter(|p| (p.frequency_hz - target_hz).abs() <= half_width_hz)
        .max_by(|a, b| a.amplitude.total_cmp(&b.amplitude))
        .ok_or_else(|| format!("no Z line within {half_width_hz} Hz of {target_hz} Hz"))?;
    Ok((found.amplitude / one_p.amplitude, Some(found.frequency_hz)))
}

/// Computes the points of `shard` (all when `None`) on `threads` workers; the order of
/// the results does not depend on the threads.
pub fn compute(
    model_path: &Path,
    spec: &MapSpec,
    shard: Option<Shard>,
    threads: usize,
    progress: bool,
) -> Result<StabilityMap, StudyError> {
    let text = crate::study::builtin::model_text(model_path)?;
    let range = shard.map_or(0..spec.len(), |s| s.cells(spec.len()));
    let bar = progress.then(|| {
        let bar = indicatif::ProgressBar::new(range.len() as u64);
        bar.set_style(
            indicatif::ProgressStyle::with_template(&format!(
                "{{spinner}} {} [{{bar:40}}] {{pos}}/{{len}} points ({{elapsed}})",
                spec.name
            ))
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
        );
        bar
    });
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads.max(1))
        .build()
        .map_err(StudyError::threads(threads))?;
    let points: Vec<PointResult> = pool.install(|| {
        use rayon::prelude::*;
        range
            .into_par_iter()
            .map(|k| {
                let r = evaluate(model_path, spec, k);
                if let Some(b) = &bar {
                    b.inc(1);
                }
                r
            })
            .collect()
    });
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    Ok(StabilityMap {
        spec: spec.clone(),
        model: model_path.to_path_buf(),
        model_hash: format!("{:016x}", model_registry::source_hash(&text)),
        shard,
        points,
    })
}

/// Merges shares of one map into the whole map. Every part must declare its share (every
/// share of one count exactly once), be a share of the same map (name, fixed values, axes,
/// measure) of the same model text, and hold every point its share owns exactly once and
/// complete (a finite value with its frequency, or the error saying why there is none),
/// and no other point. Errors name the part (`part b.json declares share 2/2 but a.json
/// declares 1/3`).
pub fn merge(parts: &[(String, StabilityMap)]) -> Result<StabilityMap, StudyError> {
    let declared: Vec<DeclaredShare<'_>> = parts
        .iter()
        .map(|(name, m)| DeclaredShare {
            part: name,
            shard: m.shard,
        })
        .collect();
    check_shares(&declared)?;
    let (first_name, first) = &parts[0];
    let mut slots: Vec<Option<PointResult>> = vec![None; first.spec.len()];
    for (name, part) in parts {
        same_map(name, part, first_name, first)?;
        let shard = part
            .shard
            .ok_or_else(|| format!("part {name} declares no share"))?;
        let share = format!("its share {}/{}", shard.index, shard.count);
        let owned = shard.cells(slots.len());
        for p in &part.points {
            let at = point_name(&first.spec, p.index);
            if !owned.contains(&p.index) {
                return Err(StudyError::Failed(format!(
                    "part {name} has {at}, which {share} does not own"
                )));
            }
            if slots[p.index].is_some() {
                return Err(StudyError::Failed(format!("part {name} has {at} twice")));
            }
            complete_point(p)
                .map_err(|what| format!("part {name}: {at} {what}; the part is incomplete"))?;
            slots[p.index] = Some(p.clone());
        }
        if let Some(k) = owned.clone().find(|&k| slots[k].is_none()) {
            return Err(StudyError::Failed(format!(
                "part {name}: {} of {share} is missing; the part is incomplete",
                point_name(&first.spec, k)
            )));
        }
    }
    let points = slots
        .into_iter()
        .enumerate()
        .map(|(k, p)| p.ok_or_else(|| format!("point {k} is in no share")))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(StabilityMap {
        spec: first.spec.clone(),
        model: first.model.clone(),
        model_hash: first.model_hash.clone(),
        shard: None,
        points,
    })
}

/// `point K (x = …, y = …)` of `spec`'s grid.
fn point_name(spec: &MapSpec, k: usize) -> String {
    let nx = spec.x.values.len().max(1);
    match (spec.x.values.get(k % nx), spec.y.values.get(k / nx)) {
        (Some(x), Some(y)) => format!(
            "point {k} ({} = {x}, {} = {y})",
            spec.x.parameter, spec.y.parameter
        ),
        _ => format!("point {k}"),
    }
}

/// The part is a share of the same map of the same model as the first; the error names
/// what differs.
fn same_map(
    name: &str,
    part: &StabilityMap,
    first_name: &str,
    first: &StabilityMap,
) -> Result<(), StudyError> {
    let (p, f) = (&part.spec, &first.spec);
    let differs = if p.name != f.name {
        format!("is a share of map `{}`, not `{}`", p.name, f.name)
    } else if part.model_hash != first.model_hash {
        format!(
            "was computed from another model text (hash {}, not {})",
            part.model_hash, first.model_hash
        )
    } else if p.fixed != f.fixed {
        "has other `fixed` values (the parameter values set at every point: `--set`?)".into()
    } else if p.x != f.x || p.y != f.y {
        "has another grid (`x` or `y`: other parameters, values or --points)".into()
    } else if p.measure != f.measure {
        "has another `measure`".into()
    } else if p.title != f.title {
        "has another `title`".into()
    } else {
        return Ok(());
    };
    Err(StudyError::Failed(format!(
        "part {name} {differs} than {first_name}: the parts of a map must be computed with the same settings"
    )))
}

/// A complete point: a finite value (at least zero) with a finite frequency and no error,
/// or no value and no frequency with the error saying why; otherwise what is wrong.
fn complete_point(p: &PointResult) -> Result<(), StudyError> {
    match (p.value, &p.error) {
        (Some(_), Some(_)) => Err("has both a value and an error".into()),
        (None, None) => Err("has neither a value nor an error".into()),
        (None, Some(e)) if e.trim().is_empty() => Err("has no value and an empty error".into()),
        (None, Some(_)) => match p.frequency_hz {
            Some(f) => Err(StudyError::Failed(format!(
                "has no value but a frequency ({f} Hz)"
            ))),
            None => Ok(()),
        },
        (Some(v), None) if !(v.is_finite() && v >= 0.0) => Err(StudyError::Failed(format!(
            "has `value` = {v}, not a finite number >= 0"
        ))),
        (Some(_), None) => match p.frequency_hz {
            Some(f) if f.is_finite() && f >= 0.0 => Ok(()),
            Some(f) => Err(StudyError::Failed(format!(
                "has `frequency_hz` = {f}, not a finite number >= 0"
            ))),
            None => Err("has a value but no `frequency_hz`".into()),
        },
    }
}

#[cfg(test)]
#[path = "map_tests.rs"]
mod tests;

impl StabilityMap {
    /// The point at column `i` (x) and row `j` (y), if computed.
    pub fn at(&self, i: usize, j: usize) -> Option<&PointResult> {
        let k = j * self.spec.x.values.len() + i;
        self.points.iter().find(|p| p.index == k)
    }

    /// The map as JSON (the format `merge` and the study read back).
    pub fn to_json(&self) -> String {
        let measure = match &self.spec.measure {
            Measure::Stability => json!({"kind": "stability"}),
            Measure::Line {
                target_hz,
                half_width_hz,
                t_end,
            } => {
                json!({"kind": "line", "target_hz": target_hz, "half_width_hz": half_width_hz, "t_end_s": t_end})
            }
        };
        let doc = json!({
            "map": self.spec.name,
            "title": self.spec.title,
            "model": self.model.display().to_string(),
            "model_hash": self.model_hash,
            "shard": self.shard.map(|s| format!("{}/{}", s.index, s.count)),
            "fixed": self.spec.fixed.iter().map(|(n, v)| json!([n, v])).collect::<Vec<_>>(),
            "x": {"parameter": self.spec.x.parameter, "values": self.spec.x.values},
            "y": {"parameter": self.spec.y.parameter, "values": self.spec.y.values},
            "measure": measure,
            "points": self.points.iter().map(|p| json!({
                "index": p.index, "value": p.value, "frequency_hz": p.frequency_hz, "error": p.error,
            })).collect::<Vec<_>>(),
        });
        let mut s = serde_json::to_string_pretty(&doc).unwrap_or_default();
        s.push('\n');
        s
    }

    /// Reads a map written by [`StabilityMap::to_json`]; `origin` names it in errors.
    pub fn from_json(text: &str, origin: &str) -> Result<StabilityMap, StudyError> {
        let v: Value =
            serde_json::from_str(text).map_err(|e| format!("{origin}: not a map: {e}"))?;
        let bad =
            |what: &str| StudyError::Failed(format!("{origin}: `{what}` is missing or malformed"));
        let str_of = |key: &str| v[key].as_str().map(str::to_string).ok_or_else(|| bad(key));
        let axis = |key: &str| -> Result<GridAxis, StudyError> {
            let a = &v[key];
            let values = a["values"].as_array().ok_or_else(|| bad(key))?;
            if values.is_empty() || values.len() > MAX_AXIS_POINTS {
                return Err(StudyError::Failed(format!(
                    "{origin}: `{key}` has {} values; a map has 1 to {MAX_AXIS_POINTS} per axis",
                    values.len()
                )));
            }
            Ok(GridAxis {
                parameter: a["parameter"].as_str().ok_or_else(|| bad(key))?.to_string(),
                values: values
                    .iter()
                    .map(|x| x.as_f64().ok_or_else(|| bad(key)))
                    .collect::<Result<_, _>>()?,
            })
        };
        let fixed = v["fixed"]
            .as_array()
            .ok_or_else(|| bad("fixed"))?
            .iter()
            .map(|p| match (p[0].as_str(), p[1].as_f64()) {
                (Some(n), Some(x)) => Ok((n.to_string(), x)),
                _ => Err(bad("fixed")),
            })
            .collect::<Result<_, _>>()?;
        let m = &v["measure"];
        let measure = match m["kind"].as_str() {
            Some("stability") => Measure::Stability,
            Some("line") => Measure::Line {
                target_hz: m["target_hz"].as_f64().ok_or_else(|| bad("measure"))?,
                half_width_hz: m["half_width_hz"].as_f64().ok_or_else(|| bad("measure"))?,
                t_end: m["t_end_s"].as_f64().ok_or_else(|| bad("measure"))?,
            },
            _ => return Err(bad("measure")),
        };
        let spec = MapSpec {
            name: str_of("map")?,
            title: str_of("title")?,
            fixed,
            x: axis("x")?,
            y: axis("y")?,
            measure,
        };
        let shard = match v["shard"].as_str() {
            Some(s) => Some(s.parse::<Shard>().map_err(|e| format!("{origin}: {e}"))?),
            None => None,
        };
        let points = v["points"]
            .as_array()
            .ok_or_else(|| bad("points"))?
            .iter()
            .map(|p| {
                let index = p["index"].as_u64().ok_or_else(|| bad("points"))? as usize;
                if index >= spec.len() {
                    return Err(StudyError::Failed(format!(
                        "{origin}: point {index} is outside the grid"
                    )));
                }
                let number = |key: &str| match p.get(key) {
                    Some(Value::Null) => Ok(None),
                    Some(x) => x
                        .as_f64()
                        .map(Some)
                        .ok_or_else(|| bad(&format!("points.{key}"))),
                    None => Err(bad(&format!("points.{key}"))),
                };
                let error = match p.get("error") {
                    Some(Value::Null) => None,
                    Some(Value::String(e)) => Some(e.clone()),
                    _ => return Err(bad("points.error")),
                };
                Ok(PointResult {
                    index,
                    value: number("value")?,
                    frequency_hz: number("frequency_hz")?,
                    error,
                })
            })
            .collect::<Result<_, _>>()?;
        Ok(StabilityMap {
            spec,
            model: PathBuf::from(str_of("model")?),
            model_hash: str_of("model_hash")?,
            shard,
            points,
        })
    }
}
