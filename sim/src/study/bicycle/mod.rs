//! The benchmark bicycle's self-stability (`kanesim study bicycle`): the eigenvalues of
//! its lean and steer against forward speed, as in Fig. 3 of Meijaard, Papadopoulos,
//! Ruina & Schwab (2007), and the speeds that bound the self-stable range.
//!
//! At each speed `v` the model's parameter `v` is set (the rear wheel's initial rate
//! follows it), the initial state, upright straight running, is put on the constraints,
//! and the minimal linear model about that steady motion is formed
//! ([`crate::linear::minimal`]). Its eigenvalues are those of the lean and steer and a
//! zero for each neutral state (the contact's position, the heading, the wheels' angles,
//! the forward speed); the zeros are left out: as many of the smallest as the fewest
//! eigenvalues within rounding of zero at any speed of the grid (so an eigenvalue of the
//! lean and steer that passes through zero is kept even there). The **weave speed** is where the last
//! eigenvalue with a positive real part, an oscillatory pair, crosses into the left half
//! plane as the speed rises, and the **capsize speed** where a real eigenvalue leaves it
//! again: the bounds of the range where every eigenvalue has a negative real part, each
//! found by bisection between two speeds of the grid that bracket it.

mod report;

use std::path::{Path, PathBuf};

use nalgebra::Complex;

use crate::linear::eigen;
use crate::linear::minimal::linearize_minimal;
use crate::model::{Model, project_initial};
use crate::study::StudyError;
use crate::study::builtin::open_model;

pub use report::{output_files, write_outputs};

/// The default model of the study.
pub const BICYCLE_FILE: &str = "models/whipple_bicycle.mdl";

/// The parameter the study sets: the forward speed (m/s).
pub const SPEED: &str = "v";

/// An eigenvalue at most this (relative to the largest, and at least absolutely) is zero
/// to rounding.
const ZERO: f64 = 1e-8;

/// Bisection stops when the bracket is this narrow (m/s).
const SPEED_TOL: f64 = 1e-11;

/// Everything `study bicycle` needs.
#[derive(Clone, Debug, PartialEq)]
pub struct BicycleConfig {
    /// The bicycle model: it has a parameter `v`, the forward speed, that its initial
    /// state follows.
    pub model: PathBuf,
    /// Parameter values (`--set`), set before every speed.
    pub sets: Vec<(String, f64)>,
    /// The highest speed of the grid (m/s); the grid starts at 0.
    pub max_speed: f64,
    /// Speeds in the grid, `max_speed` included.
    pub points: usize,
}

impl BicycleConfig {
    /// The benchmark's range: 0 to 10 m/s in steps of 0.05 m/s.
    pub fn new(model: &Path) -> BicycleConfig {
        BicycleConfig {
            model: model.to_path_buf(),
            sets: Vec::new(),
            max_speed: 10.0,
            points: 201,
        }
    }

    /// The grid's speeds.
    pub fn speeds(&self) -> Vec<f64> {
        let last = (self.points - 1).max(1) as f64;
        (0..self.points)
            .map(|k| self.max_speed * k as f64 / last)
            .collect()
    }
}

/// The eigenvalues at one speed.
#[derive(Clone, Debug, PartialEq)]
pub struct SpeedPoint {
    /// Forward speed (m/s).
    pub speed: f64,
    /// The non-zero eigenvalues, sorted by real then imaginary part.
    pub eigenvalues: Vec<Complex<f64>>,
}

/// A bound of the self-stable range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Crossing {
    /// The speed (m/s).
    pub speed: f64,
    /// Whether the eigenvalue that crosses there is one of a complex pair (the weave)
    /// rather than real (the capsize mode).
    pub oscillatory: bool,
}

/// The study's results.
#[derive(Clone, Debug, PartialEq)]
pub struct BicycleStudy {
    /// The model's name.
    pub model: String,
    /// The parameter values set.
    pub sets: Vec<(String, f64)>,
    /// The eigenvalues over the grid.
    pub points: Vec<SpeedPoint>,
    /// The self-stable range's lower bound, the weave speed (`None` when there is none
    /// on the grid).
    pub weave: Option<Crossing>,
    /// Its upper bound, the capsize speed.
    pub capsize: Option<Crossing>,
}

/// The bicycle of `config`, with its `--set` values.
pub fn open(config: &BicycleConfig) -> Result<Box<dyn Model>, StudyError> {
    let mut model = open_model(&config.model)?;
    let ir = model.ir().clone();
    if ir.param_index(SPEED).is_none() {
        return Err(StudyError::Failed(format!(
            "{}: the bicycle study sets the forward speed `{SPEED}`, and this model has no \
             such parameter",
            config.model.display()
        )));
    }
    for (name, value) in &config.sets {
        model.values_mut().set(&ir, name, *value)?;
    }
    Ok(model)
}

/// The eigenvalues of the minimal linear model about straight running at `v`, smallest
/// first.
pub fn all_eigenvalues_at(model: &mut dyn Model, v: f64) -> Result<Vec<Complex<f64>>, StudyError> {
    let ir = model.ir().clone();
    model.values_mut().set(&ir, SPEED, v)?;
    project_initial(model).map_err(|e| {
        StudyError::Failed(format!(
            "at v = {v} m/s the initial state cannot be put on the constraints: {e}"
        ))
    })?;
    let (lin, _) = linearize_minimal(model, 0.0)?;
    let mut values = eigen(&lin.a)?.values;
    values.sort_by(|a, b| a.norm().total_cmp(&b.norm()));
    Ok(values)
}

/// How many of `all` (smallest first) are zero to rounding.
fn zeros_in(all: &[Complex<f64>]) -> usize {
    let largest = all.iter().fold(1.0f64, |m, z| m.max(z.norm()));
    all.iter().filter(|z| z.norm() <= ZERO * largest).count()
}

/// `all` (smallest first) without its `neutral` smallest, sorted by real then imaginary
/// part.
fn lean_and_steer(all: &[Complex<f64>], neutral: usize) -> Vec<Complex<f64>> {
    let mut kept = all[neutral.min(all.len())..].to_vec();
    kept.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    kept
}

/// The eigenvalues of the lean and steer at `v`: those of the minimal linear model less
/// its `neutral` smallest.
pub fn eigenvalues_at(
    model: &mut dyn Model,
    v: f64,
    neutral: usize,
) -> Result<Vec<Complex<f64>>, StudyError> {
    Ok(lean_and_steer(&all_eigenvalues_at(model, v)?, neutral))
}

/// The largest real part, and whether its eigenvalue is one of a complex pair.
fn rightmost(eigenvalues: &[Complex<f64>]) -> (f64, bool) {
    eigenvalues
        .iter()
        .fold((f64::NEG_INFINITY, false), |best, z| {
            if z.re > best.0 {
                (z.re, z.im.abs() > ZERO)
            } else {
                best
            }
        })
}

/// The speed in `[lo, hi]` where the largest real part changes sign, `rising` when it
/// goes from negative to positive with speed.
fn bisect(
    model: &mut dyn Model,
    (lo, hi): (f64, f64),
    rising: bool,
    neutral: usize,
) -> Result<Crossing, StudyError> {
    let (mut lo, mut hi) = (lo, hi);
    let mut oscillatory = false;
    while hi - lo > SPEED_TOL {
        let mid = 0.5 * (lo + hi);
        let (re, osc) = rightmost(&eigenvalues_at(model, mid, neutral)?);
        if (re > 0.0) == rising {
            hi = mid;
        } else {
            lo = mid;
        }
        oscillatory = osc;
    }
    Ok(Crossing {
        speed: 0.5 * (lo + hi),
        oscillatory,
    })
}

/// Runs the study: the eigenvalues over the grid, then the bounds of the first
/// self-stable range.
pub fn run_study(config: &BicycleConfig) -> Result<BicycleStudy, StudyError> {
    let mut model = open(config)?;
    let speeds = config.speeds();
    let mut all = Vec::with_capacity(speeds.len());
    for &v in &speeds {
        all.push(all_eigenvalues_at(model.as_mut(), v)?);
    }
    let neutral = all.iter().map(|e| zeros_in(e)).min().unwrap_or(0);
    let points: Vec<SpeedPoint> = speeds
        .iter()
        .zip(&all)
        .map(|(&speed, e)| SpeedPoint {
            speed,
            eigenvalues: lean_and_steer(e, neutral),
        })
        .collect();
    let stable: Vec<bool> = points
        .iter()
        .map(|p| rightmost(&p.eigenvalues).0 < 0.0)
        .collect();
    let mut weave = None;
    let mut capsize = None;
    if let Some(k) = (1..points.len()).find(|&k| stable[k] && !stable[k - 1]) {
        let bracket = (points[k - 1].speed, points[k].speed);
        weave = Some(bisect(model.as_mut(), bracket, false, neutral)?);
        if let Some(j) = (k + 1..points.len()).find(|&j| !stable[j]) {
            let bracket = (points[j - 1].speed, points[j].speed);
            capsize = Some(bisect(model.as_mut(), bracket, true, neutral)?);
        }
    }
    Ok(BicycleStudy {
        model: model.ir().name.clone(),
        sets: config.sets.clone(),
        points,
        weave,
        capsize,
    })
}

#[cfg(test)]
mod tests;
