//! `kanesim animate`: a model's motion in 3D, as one self-contained HTML page.
//!
//! The data flows one way: the checked model → its symbolic poses
//! ([`codegen::kane::poses`]: each body's origin in `N` and its rotation, the driven and
//! dependent coordinates replaced by their values) → two tapes ([`frames`]) → the poses
//! at the samples of a run ([`Motion`]: a CSV of `kanesim simulate`, or a study's
//! trajectory) → a [`Scene`] → the page ([`html`]), whose own small renderer (plain
//! JavaScript on a 2D canvas, no library, no network) replays it.
//!
//! The page holds at most [`Window::max_frames`] samples (default [`MAX_FRAMES`]),
//! chosen evenly from the run's (first and last kept); positions are written to 10⁻⁵ of
//! the scene's size and rotations as unit quaternions to 5 decimals, so a frame takes
//! under 70 bytes per body.

mod error;
pub mod frames;
pub mod html;
#[cfg(test)]
mod tests;

use std::path::Path;

use crate::io::CsvTable;
use crate::model::Model;
use crate::simulate::{SimOptions, Trajectory};
pub use error::AnimateError;
pub use frames::{BodyGeometry, FixedPoint, Pose, PoseEvaluator, quaternion};

/// The default largest number of frames a page holds.
pub const MAX_FRAMES: usize = 3000;

/// The largest `--max-frames` accepted (a page of about 100 MB for 17 bodies).
pub const MAX_FRAMES_LIMIT: usize = 100_000;

/// The playback speeds the page offers (fractions of real time), fastest first.
pub const SPEEDS: [f64; 13] = [
    1.0, 0.5, 0.2, 0.1, 0.05, 0.02, 0.01, 0.005, 0.002, 0.001, 5e-4, 2e-4, 1e-4,
];

/// The part of a run to show, and how many samples at most.
#[derive(Clone, Debug, PartialEq)]
pub struct Window {
    /// First time shown (s); `None`: the run's start.
    pub from: Option<f64>,
    /// Last time shown (s); `None`: the run's end.
    pub to: Option<f64>,
    /// Largest number of frames (at least 2).
    pub max_frames: usize,
}

impl Default for Window {
    fn default() -> Self {
        Window {
            from: None,
            to: None,
            max_frames: MAX_FRAMES,
        }
    }
}

impl Window {
    /// The sample indices shown of the times `t` (increasing): those within the window,
    /// at most `max_frames` of them, spread evenly, the first and last kept.
    pub fn select(&self, t: &[f64]) -> Result<Vec<usize>, AnimateError> {
        let from = self.from.unwrap_or(f64::NEG_INFINITY);
        let to = self.to.unwrap_or(f64::INFINITY);
        let inside: Vec<usize> = (0..t.len())
            .filter(|&k| t[k] >= from && t[k] <= to)
            .collect();
        if inside.is_empty() {
            return Err(AnimateError::EmptyWindow {
                from,
                to,
                first: t.first().copied().unwrap_or(f64::NAN),
                last: t.last().copied().unwrap_or(f64::NAN),
            });
        }
        let m = inside.len().min(self.max_frames.max(2));
        if m == inside.len() {
            return Ok(inside);
        }
        let last = (inside.len() - 1) as f64;
        Ok((0..m)
            .map(|i| inside[(i as f64 * last / (m - 1) as f64).round() as usize])
            .collect())
    }
}

/// The samples to draw: times, the free coordinates (state order) and the inputs (model
/// order) at each.
#[derive(Clone, Debug, PartialEq)]
pub struct Motion {
    /// Sample times (s), increasing.
    pub t: Vec<f64>,
    /// The free coordinates at each sample.
    pub q: Vec<Vec<f64>>,
    /// The inputs at each sample.
    pub inputs: Vec<Vec<f64>>,
}

/// Times must increase from row to row; `line(k)` names row `k` in an error.
fn check_increasing(t: &[f64], place: &dyn Fn(usize) -> String) -> Result<(), AnimateError> {
    for k in 1..t.len() {
        if t[k] <= t[k - 1] {
            return Err(AnimateError::NotIncreasing {
                place: place(k),
                t: t[k],
                before: t[k - 1],
            });
        }
    }
    Ok(())
}

impl Motion {
    /// The samples of a CSV written by `kanesim simulate` (read from `file`): a `t` column
    /// and one per free coordinate of `model`; a column named after an input gives its
    /// value at each sample, any other input keeps `model`'s value. Other columns are
    /// ignored.
    pub fn from_csv(
        model: &dyn Model,
        table: &CsvTable,
        file: &Path,
        window: &Window,
    ) -> Result<Motion, AnimateError> {
        let shown = file.display();
        let column = |name: &str, what: &str| {
            table
                .column_index(name)
                .ok_or_else(|| AnimateError::NoColumn {
                    file: file.to_path_buf(),
                    name: name.into(),
                    what: what.into(),
                    columns: table.header.clone(),
                })
        };
        let ti = column("t", "the time")?;
        let what = format!("a free coordinate of model `{}`", model.ir().name);
        let qi: Vec<usize> = model
            .coordinate_names()
            .iter()
            .map(|c| column(c, &what))
            .collect::<Result<_, _>>()?;
        let input_cols: Vec<Option<usize>> = model
            .ir()
            .inputs
            .iter()
            .map(|i| table.column_index(&i.name))
            .collect();
        let t: Vec<f64> = table.rows().map(|r| r[ti]).collect();
        check_increasing(&t, &|k| format!("{shown}, line {}", table.line(k)))?;
        let picked = window.select(&t)?;
        let defaults = &model.values().inputs;
        Ok(Motion {
            t: picked.iter().map(|&k| t[k]).collect(),
            q: picked
                .iter()
                .map(|&k| qi.iter().map(|&c| table.row(k)[c]).collect())
                .collect(),
            inputs: picked
                .iter()
                .map(|&k| {
                    input_cols
                        .iter()
                        .zip(defaults)
                        .map(|(c, d)| c.map_or(*d, |c| table.row(k)[c]))
                        .collect()
                })
                .collect(),
        })
    }

    /// The samples of a simulated trajectory of `model` (its state columns), inputs at
    /// `model`'s values.
    pub fn from_trajectory(
        model: &dyn Model,
        traj: &Trajectory,
        window: &Window,
    ) -> Result<Motion, AnimateError> {
        let qi: Vec<usize> = model
            .coordinate_names()
            .iter()
            .map(|c| {
                traj.column(c)
                    .ok_or_else(|| AnimateError::NoTrajectoryColumn(c.clone()))
            })
            .collect::<Result<_, _>>()?;
        check_increasing(&traj.t, &|k| format!("the trajectory's sample {k}"))?;
        let picked = window.select(&traj.t)?;
        Ok(Motion {
            t: picked.iter().map(|&k| traj.t[k]).collect(),
            q: picked
                .iter()
                .map(|&k| qi.iter().map(|&c| traj.rows[k][c]).collect())
                .collect(),
            inputs: vec![model.values().inputs.clone(); picked.len()],
        })
    }
}

/// A body's pose in one frame: origin and unit quaternion (body → `N`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FramePose {
    /// Origin in `N` (m).
    pub origin: [f64; 3],
    /// `[w, x, y, z]`, sign chosen continuous from frame to frame.
    pub quaternion: [f64; 4],
}

/// Everything the page draws.
#[derive(Clone, Debug, PartialEq)]
pub struct Scene {
    /// The model's name.
    pub model: String,
    /// The model's title, if any.
    pub title: Option<String>,
    /// The bodies' geometry.
    pub bodies: Vec<BodyGeometry>,
    /// The frames' times (s).
    pub t: Vec<f64>,
    /// Per frame, per body, the pose.
    pub frames: Vec<Vec<FramePose>>,
    /// Centre of the box that holds every drawn point over the run (m).
    pub center: [f64; 3],
    /// Half the diagonal of that box (m; 1 when everything sits at one point).
    pub radius: f64,
    /// The direction drawn upwards: against gravity, else `+z`.
    pub up: [f64; 3],
    /// The initial playback speed (fraction of real time).
    pub speed: f64,
    /// The fastest rotation of any body between two frames (rad/s).
    pub max_rate: f64,
    /// Warnings for the terminal (a body turning too far between two frames).
    pub warnings: Vec<String>,
}

/// The page of `model` simulated from its initial state as `opts` says, every sample a
/// frame up to [`MAX_FRAMES`] (the studies' `view.html`).
pub fn simulated_page(model: &mut dyn Model, opts: &SimOptions) -> Result<String, AnimateError> {
    let traj = crate::simulate::simulate(model, opts).map_err(AnimateError::Run)?;
    trajectory_page(model, &traj, &Window::default())
}

/// The page of a trajectory of `model` within `window`.
pub fn trajectory_page(
    model: &dyn Model,
    traj: &Trajectory,
    window: &Window,
) -> Result<String, AnimateError> {
    let motion = Motion::from_trajectory(model, traj, window)?;
    let scene = Scene::build(model, &motion, None)?;
    Ok(html::page(&scene))
}

/// The largest turn of a body between two frames that the page's interpolation follows
/// faithfully (rad): beyond a quarter turn, a warning.
pub const MAX_TURN_PER_FRAME: f64 = std::f64::consts::FRAC_PI_2;

impl Scene {
    /// The scene of `model` (its current parameter values) over `motion`; `speed` the
    /// initial playback speed, else the fastest of [`SPEEDS`] at which no body turns
    /// more than one revolution per second.
    pub fn build(
        model: &dyn Model,
        motion: &Motion,
        speed: Option<f64>,
    ) -> Result<Scene, AnimateError> {
        let ir = model.ir();
        let eval = PoseEvaluator::new(ir)?;
        let params = &model.values().params;
        let (bodies, gravity) = eval.geometry(params, &model.values().inputs);
        let poses = eval.evaluate(motion, params)?;
        let mut frames: Vec<Vec<FramePose>> = Vec::with_capacity(poses.len());
        for frame in &poses {
            let prev = frames.last();
            let row = frame
                .iter()
                .enumerate()
                .map(|(b, p)| {
                    let mut q = quaternion(&p.rotation);
                    if let Some(prev) = prev {
                        let d: f64 = (0..4).map(|i| q[i] * prev[b].quaternion[i]).sum();
                        if d < 0.0 {
                            q = q.map(|c| -c);
                        }
                    }
                    FramePose {
                        origin: p.origin,
                        quaternion: q,
                    }
                })
                .collect();
            frames.push(row);
        }
        let (center, radius) = bounds(&bodies, &poses);
        let (max_rate, warnings) = rates(&bodies, &motion.t, &frames);
        let g = gravity.iter().map(|c| c * c).sum::<f64>().sqrt();
        let up = if g > 0.0 && g.is_finite() {
            gravity.map(|c| -c / g)
        } else {
            [0.0, 0.0, 1.0]
        };
        let speed = speed.unwrap_or_else(|| {
            SPEEDS
                .into_iter()
                .find(|s| max_rate * s <= 2.0 * std::f64::consts::PI)
                .unwrap_or(SPEEDS[SPEEDS.len() - 1])
        });
        Ok(Scene {
            model: ir.name.clone(),
            title: ir.title.clone(),
            bodies,
            t: motion.t.clone(),
            frames,
            center,
            radius,
            up,
            speed,
            max_rate,
            warnings,
        })
    }
}

/// The centre and half-diagonal of the box holding every origin, mass centre and named
/// point over all frames.
fn bounds(bodies: &[BodyGeometry], poses: &[Vec<Pose>]) -> ([f64; 3], f64) {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    let mut grow = |p: [f64; 3]| {
        for i in 0..3 {
            lo[i] = lo[i].min(p[i]);
            hi[i] = hi[i].max(p[i]);
        }
    };
    grow([0.0; 3]);
    for frame in poses {
        for (b, pose) in bodies.iter().zip(frame) {
            grow(pose.origin);
            grow(pose.point(&b.cm));
            for pt in &b.points {
                grow(pose.point(&pt.offset));
            }
        }
    }
    let center = std::array::from_fn(|i| 0.5 * (lo[i] + hi[i]));
    let r = 0.5 * (0..3).map(|i| (hi[i] - lo[i]).powi(2)).sum::<f64>().sqrt();
    (center, if r > 0.0 && r.is_finite() { r } else { 1.0 })
}

/// The fastest turn rate of any body between frames (rad/s), and a warning for each
/// body that turns more than [`MAX_TURN_PER_FRAME`] between two frames.
fn rates(bodies: &[BodyGeometry], t: &[f64], frames: &[Vec<FramePose>]) -> (f64, Vec<String>) {
    let mut max_rate: f64 = 0.0;
    let mut worst = vec![0.0f64; bodies.len()];
    for k in 1..frames.len() {
        let dt = t[k] - t[k - 1];
        for (b, w) in worst.iter_mut().enumerate() {
            let (a, c) = (frames[k - 1][b].quaternion, frames[k][b].quaternion);
            let d: f64 = (0..4).map(|i| a[i] * c[i]).sum::<f64>().abs().min(1.0);
            let angle = 2.0 * d.acos();
            *w = w.max(angle);
            max_rate = max_rate.max(angle / dt);
        }
    }
    let warnings = bodies
        .iter()
        .zip(&worst)
        .filter(|(_, w)| **w > MAX_TURN_PER_FRAME)
        .map(|(b, w)| {
            format!(
                "warning: body `{}` turns up to {:.0} degrees between two frames, too far to \
                 show smoothly; narrow --from/--to or raise --max-frames",
                b.name,
                w.to_degrees()
            )
        })
        .collect();
    (max_rate, warnings)
}
