//! Campbell diagrams: the modes of a model against a parameter (usually the rotor speed),
//! tracked from step to step by the similarity of their mode shapes, not by sorting
//! frequencies (sorting swaps modes wherever two frequency curves cross).
//!
//! At each step the modes are computed about the model's initial state, or about the
//! equilibrium found from it ([`SweepPoint::Equilibrium`], started from the previous
//! step's); the residual `max |x'_i|` there is kept per step. Each track keeps
//! the coordinate part of its last eigenvector; the pairs (track, new mode) are taken in
//! order of decreasing modal assurance criterion ([`mac`]), each track and mode at most
//! once, as long as the MAC is at least [`MAC_MIN`]. A mode left over starts a new track;
//! a track left over ends. Rigid (zero-eigenvalue) modes are not tracked: their shapes
//! are arbitrary within the rigid subspace.

use crate::model::Model;

use super::equilibrium::{EquilibriumOptions, Residual, equilibrium, residual_at};
use super::modes::{Mode, ModeShape, mac, mode_shapes};
use super::{LinearError, linearize};

/// Smallest MAC that continues a track.
pub const MAC_MIN: f64 = 0.5;

/// One point of a track.
#[derive(Clone, Debug, PartialEq)]
pub struct CampbellPoint {
    /// Index of the step (into [`CampbellResult::values`]).
    pub step: usize,
    /// The mode at that step.
    pub mode: Mode,
    /// MAC with the track's previous point (1 for the first point).
    pub mac: f64,
}

/// One mode followed across the sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct CampbellTrack {
    /// A label: the track's number and its dominant coordinate where it starts.
    pub label: String,
    /// The points, in step order (steps where the mode was not found are missing).
    pub points: Vec<CampbellPoint>,
}

/// A Campbell diagram.
#[derive(Clone, Debug, PartialEq)]
pub struct CampbellResult {
    /// The swept parameter.
    pub param: String,
    /// Its values, one per step.
    pub values: Vec<f64>,
    /// The tracked modes.
    pub tracks: Vec<CampbellTrack>,
    /// Number of rigid modes at each step.
    pub rigid: Vec<usize>,
    /// How far each step's operating point is from an equilibrium.
    pub residuals: Vec<Residual>,
}

/// Which state each step of a sweep linearises about.
#[derive(Clone, Debug, PartialEq)]
pub enum SweepPoint {
    /// The model's initial state, the same at every step.
    Initial,
    /// The equilibrium found at each value (from the previous step's equilibrium).
    Equilibrium(EquilibriumOptions),
}

/// The index of the swept parameter `param` of `ir`.
fn param_index(ir: &modeldsl::Model, param: &str) -> Result<usize, LinearError> {
    ir.param_index(param)
        .ok_or_else(|| LinearError::NotAParameter {
            name: param.into(),
            model: ir.name.clone(),
        })
}

/// Sweeps parameter `param` over `steps` evenly spaced values from `from` to `to`
/// (inclusive), linearizing `model` at time `t` about the operating point `point` at each,
/// and tracks the modes. The model's values are restored afterwards.
pub fn campbell(
    model: &mut dyn Model,
    param: &str,
    (from, to): (f64, f64),
    steps: usize,
    t: f64,
    point: &SweepPoint,
) -> Result<CampbellResult, LinearError> {
    if steps < 2 {
        return Err(LinearError::TooFewSteps);
    }
    if !(from.is_finite() && to.is_finite()) {
        return Err(LinearError::NonFiniteBounds);
    }
    let ir = model.ir().clone();
    let k = param_index(&ir, param)?;
    let saved = model.values().clone();
    let values: Vec<f64> = (0..steps)
        .map(|i| from + (to - from) * i as f64 / (steps - 1) as f64)
        .collect();
    let mut tracks: Vec<CampbellTrack> = Vec::new();
    // Per track: the last shape and the step it was seen at.
    let mut last: Vec<(nalgebra::DVector<nalgebra::Complex<f64>>, usize)> = Vec::new();
    let mut rigid = Vec::with_capacity(steps);
    let mut residuals = Vec::with_capacity(steps);
    let result = (|| {
        for (step, &v) in values.iter().enumerate() {
            model.values_mut().set(&ir, &ir.params[k].name, v)?;
            if let SweepPoint::Equilibrium(opts) = point {
                let e = equilibrium(&mut *model, opts).map_err(|e| LinearError::AtValue {
                    param: param.into(),
                    value: v,
                    source: Box::new(e),
                })?;
                model.values_mut().initial = e.state;
            }
            let x = model.values().initial.clone();
            residuals.push(residual_at(&mut *model, t, &x, None)?);
            let lin = linearize(&*model, t)?;
            let shapes: Vec<ModeShape> = mode_shapes(&lin)?;
            rigid.push(shapes.iter().filter(|s| s.mode.rigid).count());
            let shapes: Vec<ModeShape> = shapes.into_iter().filter(|s| !s.mode.rigid).collect();
            let mut pairs: Vec<(f64, usize, usize)> = Vec::new();
            for (ti, (shape, seen)) in last.iter().enumerate() {
                if step > 0 && *seen == step - 1 {
                    for (mi, s) in shapes.iter().enumerate() {
                        pairs.push((mac(shape, &s.shape), ti, mi));
                    }
                }
            }
            pairs.sort_by(|a, b| b.0.total_cmp(&a.0));
            let mut used_t = vec![false; last.len()];
            let mut used_m = vec![false; shapes.len()];
            let mut assigned: Vec<Option<(usize, f64)>> = vec![None; shapes.len()];
            for (score, ti, mi) in pairs {
                if score < MAC_MIN || used_t[ti] || used_m[mi] {
                    continue;
                }
                used_t[ti] = true;
                used_m[mi] = true;
                assigned[mi] = Some((ti, score));
            }
            for (mi, s) in shapes.into_iter().enumerate() {
                let (ti, score) = match assigned[mi] {
                    Some(a) => a,
                    None => {
                        let dom = s
                            .mode
                            .dominant
                            .first()
                            .map_or("?".to_string(), |d| d.0.clone());
                        tracks.push(CampbellTrack {
                            label: format!("mode {} ({dom})", tracks.len() + 1),
                            points: Vec::new(),
                        });
                        last.push((s.shape.clone(), step));
                        (tracks.len() - 1, 1.0)
                    }
                };
                tracks[ti].points.push(CampbellPoint {
                    step,
                    mode: s.mode,
                    mac: score,
                });
                last[ti] = (s.shape, step);
            }
        }
        Ok::<(), LinearError>(())
    })();
    *model.values_mut() = saved;
    result?;
    Ok(CampbellResult {
        param: param.to_string(),
        values,
        tracks,
        rigid,
        residuals,
    })
}
