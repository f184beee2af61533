//! The poses of a model's bodies evaluated sample by sample: the symbolic poses of
//! [`codegen::kane::poses`] compiled into two tapes (the body-fixed geometry, once; the
//! origins and rotations, per sample) over the interpreter's slot layout.

use codegen::kane::poses::{Poses, poses};
use codegen::tape::{Layout, Tape};

use super::{AnimateError, Motion};

/// A point fixed in a body, evaluated.
#[derive(Clone, Debug, PartialEq)]
pub struct FixedPoint {
    /// The point's name.
    pub name: String,
    /// Offset from the body's origin, body components (m).
    pub offset: [f64; 3],
}

/// One body's geometry, evaluated at the run's parameter values.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyGeometry {
    /// The body's name.
    pub name: String,
    /// The parent body (`None`: `N`).
    pub parent: Option<usize>,
    /// True for a free joint (no link is drawn to the parent).
    pub free_joint: bool,
    /// Mass (kg).
    pub mass: f64,
    /// Mass centre offset from the origin, body components (m).
    pub cm: [f64; 3],
    /// The named points.
    pub points: Vec<FixedPoint>,
}

/// A body's pose at one sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Origin in `N` (m).
    pub origin: [f64; 3],
    /// Rotation body → `N`, row-major.
    pub rotation: [[f64; 3]; 3],
}

impl Pose {
    /// The point at `offset` (body components) in `N`.
    pub fn point(&self, offset: &[f64; 3]) -> [f64; 3] {
        std::array::from_fn(|i| {
            self.origin[i] + (0..3).map(|k| self.rotation[i][k] * offset[k]).sum::<f64>()
        })
    }
}

/// The compiled poses of one model.
pub struct PoseEvaluator {
    layout: Layout,
    free_coords: Vec<usize>,
    moving: Tape,
    fixed: Tape,
    poses: Poses,
}

impl PoseEvaluator {
    /// Derives and compiles the poses of `model`.
    pub fn new(model: &modeldsl::Model) -> Result<PoseEvaluator, AnimateError> {
        let failed = |detail: String| AnimateError::Poses {
            model: model.name.clone(),
            detail,
        };
        let poses = poses(model).map_err(|e| failed(e.to_string()))?;
        let layout = Layout {
            n_params: model.params.len(),
            n_inputs: model.inputs.len(),
            n_coords: model.coords.len(),
            n_speeds: 0,
        };
        let slot = |s| layout.slot_of(s);
        let compile = |roots: &[codegen::Id]| {
            Tape::compile(&poses.pool, roots, &slot).map_err(|e| failed(e.to_string()))
        };
        let moving = compile(&poses.moving_roots())?;
        let fixed = compile(&poses.fixed_roots())?;
        Ok(PoseEvaluator {
            free_coords: model.speeds.iter().map(|s| s.coord).collect(),
            layout,
            moving,
            fixed,
            poses,
        })
    }

    fn slots(&self, t: f64, q: &[f64], params: &[f64], inputs: &[f64]) -> Vec<f64> {
        let l = &self.layout;
        let mut slots = vec![
            0.0;
            l.len()
                .max(self.moving.slots_len())
                .max(self.fixed.slots_len())
        ];
        slots[l.time()] = t;
        slots[l.param(0)..l.param(0) + l.n_params].copy_from_slice(params);
        slots[l.input(0)..l.input(0) + l.n_inputs].copy_from_slice(inputs);
        for (&j, &v) in self.free_coords.iter().zip(q) {
            slots[l.coord(j)] = v;
        }
        slots
    }

    /// The bodies' geometry and gravity at `params` and `inputs`.
    pub fn geometry(&self, params: &[f64], inputs: &[f64]) -> (Vec<BodyGeometry>, [f64; 3]) {
        let slots = self.slots(0.0, &[], params, inputs);
        let mut scratch = vec![0.0; self.fixed.scratch_len()];
        let mut v = vec![0.0; self.fixed.outputs_len()];
        self.fixed.eval(&slots, &mut scratch, &mut v);
        let mut it = v.into_iter();
        let next3 = |it: &mut std::vec::IntoIter<f64>| -> [f64; 3] {
            std::array::from_fn(|_| it.next().unwrap_or(0.0))
        };
        let mut bodies = Vec::with_capacity(self.poses.bodies.len());
        for b in &self.poses.bodies {
            let mass = it.next().unwrap_or(0.0);
            let cm = next3(&mut it);
            let points = b
                .points
                .iter()
                .map(|p| FixedPoint {
                    name: p.name.clone(),
                    offset: next3(&mut it),
                })
                .collect();
            bodies.push(BodyGeometry {
                name: b.name.clone(),
                parent: b.parent,
                free_joint: b.free_joint,
                mass,
                cm,
                points,
            });
        }
        let gravity = next3(&mut it);
        (bodies, gravity)
    }

    /// The poses of every body at every sample of `motion`, with `params`; an error
    /// names the body and the time where a pose is not finite.
    pub fn evaluate(
        &self,
        motion: &Motion,
        params: &[f64],
    ) -> Result<Vec<Vec<Pose>>, AnimateError> {
        let mut scratch = vec![0.0; self.moving.scratch_len()];
        let mut v = vec![0.0; self.moving.outputs_len()];
        let mut out = Vec::with_capacity(motion.t.len());
        for (k, &t) in motion.t.iter().enumerate() {
            let slots = self.slots(t, &motion.q[k], params, &motion.inputs[k]);
            self.moving.eval(&slots, &mut scratch, &mut v);
            let mut frame = Vec::with_capacity(self.poses.bodies.len());
            for (b, chunk) in v.chunks_exact(12).enumerate() {
                if let Some(bad) = chunk.iter().find(|x| !x.is_finite()) {
                    return Err(AnimateError::NotFinite {
                        body: self.poses.bodies[b].name.clone(),
                        value: *bad,
                        t,
                    });
                }
                frame.push(Pose {
                    origin: [chunk[0], chunk[1], chunk[2]],
                    rotation: [
                        [chunk[3], chunk[4], chunk[5]],
                        [chunk[6], chunk[7], chunk[8]],
                        [chunk[9], chunk[10], chunk[11]],
                    ],
                });
            }
            out.push(frame);
        }
        Ok(out)
    }
}

/// A unit quaternion `[w, x, y, z]` of the rotation matrix `r` (Shepperd's choice of the
/// largest diagonal term, so no division by a small number).
pub fn quaternion(r: &[[f64; 3]; 3]) -> [f64; 4] {
    let trace = r[0][0] + r[1][1] + r[2][2];
    let q = if trace > r[0][0].max(r[1][1]).max(r[2][2]) {
        let s = (1.0 + trace).sqrt() * 2.0;
        [
            0.25 * s,
            (r[2][1] - r[1][2]) / s,
            (r[0][2] - r[2][0]) / s,
            (r[1][0] - r[0][1]) / s,
        ]
    } else if r[0][0] >= r[1][1] && r[0][0] >= r[2][2] {
        let s = (1.0 + r[0][0] - r[1][1] - r[2][2]).sqrt() * 2.0;
        [
            (r[2][1] - r[1][2]) / s,
            0.25 * s,
            (r[0][1] + r[1][0]) / s,
            (r[0][2] + r[2][0]) / s,
        ]
    } else if r[1][1] >= r[2][2] {
        let s = (1.0 + r[1][1] - r[0][0] - r[2][2]).sqrt() * 2.0;
        [
            (r[0][2] - r[2][0]) / s,
            (r[0][1] + r[1][0]) / s,
            0.25 * s,
            (r[1][2] + r[2][1]) / s,
        ]
    } else {
        let s = (1.0 + r[2][2] - r[0][0] - r[1][1]).sqrt() * 2.0;
        [
            (r[1][0] - r[0][1]) / s,
            (r[0][2] + r[2][0]) / s,
            (r[1][2] + r[2][1]) / s,
            0.25 * s,
        ]
    };
    let n = q.iter().map(|c| c * c).sum::<f64>().sqrt();
    q.map(|c| c / n)
}

/// The rotation matrix of the unit quaternion `q = [w, x, y, z]`.
pub fn rotation_of(q: &[f64; 4]) -> [[f64; 3]; 3] {
    let [w, x, y, z] = *q;
    [
        [
            1.0 - 2.0 * (y * y + z * z),
            2.0 * (x * y - w * z),
            2.0 * (x * z + w * y),
        ],
        [
            2.0 * (x * y + w * z),
            1.0 - 2.0 * (x * x + z * z),
            2.0 * (y * z - w * x),
        ],
        [
            2.0 * (x * z - w * y),
            2.0 * (y * z + w * x),
            1.0 - 2.0 * (x * x + y * y),
        ],
    ]
}
