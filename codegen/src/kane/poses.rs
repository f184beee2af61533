//! The pose of every body as expressions: where its origin is in `N` and how it is turned
//! (body → `N`), with the driven and dependent coordinates replaced by their values, so
//! that a pose depends only on time, the parameters, the inputs and the free coordinates.
//! Also the body-fixed geometry a picture of the model draws: the mass centre, the named
//! points and the mass (parameters only, as the language requires of body geometry).

use std::collections::HashMap;

use modeldsl::{Frame, Joint, Model};

use super::DeriveError;
use super::kinematics::Kinematics;
use super::lower::lower_plain;
use super::rates::Rates;
use super::vec3::{M3, V3};
use crate::sym::{Id, Pool, Sym};

/// A point fixed in a body, by name, with its offset from the body's origin.
#[derive(Clone, Debug)]
pub struct PointOffset {
    /// The point's name as the model writes it (`tip`).
    pub name: String,
    /// Offset from the body's origin, body components (parameters only).
    pub offset: V3,
}

/// One body's pose and geometry.
#[derive(Clone, Debug)]
pub struct BodyPose {
    /// The body's name.
    pub name: String,
    /// The parent body's index (`None`: the parent is `N`).
    pub parent: Option<usize>,
    /// True when the body joins its parent by a free (six-coordinate) joint, so that no
    /// physical link runs from the parent to it.
    pub free_joint: bool,
    /// Position of the body's origin (its joint origin) in `N`, `N` components.
    pub origin: V3,
    /// Rotation matrix taking body components to `N` components (row-major).
    pub rotation: M3,
    /// The mass centre's offset from the origin, body components (parameters only).
    pub cm: V3,
    /// The mass (parameters only).
    pub mass: Id,
    /// The named points, in model order.
    pub points: Vec<PointOffset>,
}

/// The poses of every body of a model, in one pool.
#[derive(Clone, Debug)]
pub struct Poses {
    /// The expression pool.
    pub pool: Pool,
    /// One entry per body, in model order.
    pub bodies: Vec<BodyPose>,
    /// Gravity in `N` components (parameters only; zero when the model has none).
    pub gravity: V3,
}

impl Poses {
    /// Every time-varying expression, body by body: the origin's three components, then
    /// the rotation's nine, row by row (12 per body).
    pub fn moving_roots(&self) -> Vec<Id> {
        let mut roots = Vec::with_capacity(12 * self.bodies.len());
        for b in &self.bodies {
            roots.extend_from_slice(&b.origin.0);
            for row in &b.rotation.0 {
                roots.extend_from_slice(row);
            }
        }
        roots
    }

    /// Every body-fixed expression, body by body: the mass, the mass centre's three
    /// components, then each named point's three; then gravity's three.
    pub fn fixed_roots(&self) -> Vec<Id> {
        let mut roots = Vec::new();
        for b in &self.bodies {
            roots.push(b.mass);
            roots.extend_from_slice(&b.cm.0);
            for pt in &b.points {
                roots.extend_from_slice(&pt.offset.0);
            }
        }
        roots.extend_from_slice(&self.gravity.0);
        roots
    }
}

fn vec3_of(p: &mut Pool, v: &modeldsl::Vec3) -> V3 {
    V3(std::array::from_fn(|i| lower_plain(p, &v[i])))
}

/// The poses of the bodies of `model`. Fails where the kinematics cannot be built (the
/// same errors as [`super::derive`]).
pub fn poses(model: &Model) -> Result<Poses, DeriveError> {
    let mut p = Pool::new();
    let rates = Rates::build(&mut p, model)?;
    let kin = Kinematics::build(&mut p, model, &rates)?;
    // Driven and dependent coordinates by their values (free coordinates, t, parameters,
    // inputs).
    let values: HashMap<Sym, Id> = rates
        .value
        .iter()
        .enumerate()
        .filter_map(|(j, v)| v.map(|e| (Sym::Coord(j as u32), e)))
        .collect();
    let mut bodies = Vec::with_capacity(model.bodies.len());
    for (b, body) in model.bodies.iter().enumerate() {
        let k = &kin.bodies[b];
        let mut roots: Vec<Id> = k.pos.0.to_vec();
        for row in &k.to_n.0 {
            roots.extend_from_slice(row);
        }
        let r = p.subs_many(&roots, &values);
        let cm = vec3_of(&mut p, &body.cm);
        let mass = lower_plain(&mut p, &body.mass);
        let points = body
            .points
            .iter()
            .map(|pt| PointOffset {
                name: pt.name.clone(),
                offset: vec3_of(&mut p, &pt.pos),
            })
            .collect();
        bodies.push(BodyPose {
            name: body.name.clone(),
            parent: match body.parent {
                Frame::N => None,
                Frame::Body(i) => Some(i),
            },
            free_joint: matches!(
                body.joint,
                Joint::Free { .. } | Joint::FreeQuaternion { .. }
            ),
            origin: V3([r[0], r[1], r[2]]),
            rotation: M3([[r[3], r[4], r[5]], [r[6], r[7], r[8]], [r[9], r[10], r[11]]]),
            cm,
            mass,
            points,
        });
    }
    let gravity = match &model.gravity_expr {
        Some(g) => V3(std::array::from_fn(|i| lower_plain(&mut p, &g[i]))),
        None => V3::num(&mut p, model.gravity),
    };
    Ok(Poses {
        pool: p,
        bodies,
        gravity,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Evaluates `e` with time `t`, the model's default parameters and inputs, and the
    /// coordinates `q` (by coordinate index).
    fn eval(m: &Model, p: &Pool, e: Id, t: f64, q: &[f64]) -> f64 {
        p.eval(e, &|s| match s {
            Sym::Time => t,
            Sym::Param(i) => m.params[i as usize].value,
            Sym::Input(i) => m.inputs[i as usize].value,
            Sym::Coord(j) => q[j as usize],
            other => panic!("a pose depends on {other:?}"),
        })
    }

    fn compile(src: &str) -> Model {
        modeldsl::compile(src, "test.mdl").expect("the model checks")
    }

    #[test]
    fn pendulum_bob_follows_the_closed_form() {
        let m = compile(include_str!("../../../models/pendulum.mdl"));
        let poses = poses(&m).unwrap();
        let bob = &poses.bodies[0];
        assert_eq!(bob.name, "bob");
        assert_eq!(bob.parent, None);
        let l = 1.0;
        for q in [0.0, 0.3, -1.2, 2.5] {
            // The bob at cm (0, 0, -l) of a revolute about +y: (-l sin q, 0, -l cos q).
            let r = bob.rotation;
            let cm: Vec<f64> = (0..3)
                .map(|i| eval(&m, &poses.pool, bob.cm.0[i], 0.0, &[q]))
                .collect();
            let pos: Vec<f64> = (0..3)
                .map(|i| {
                    let o = eval(&m, &poses.pool, bob.origin.0[i], 0.0, &[q]);
                    o + (0..3)
                        .map(|k| eval(&m, &poses.pool, r.0[i][k], 0.0, &[q]) * cm[k])
                        .sum::<f64>()
                })
                .collect();
            let want = [-l * q.sin(), 0.0, -l * q.cos()];
            for i in 0..3 {
                assert!(
                    (pos[i] - want[i]).abs() < 1e-14,
                    "q {q}: {pos:?} vs {want:?}"
                );
            }
        }
        assert_eq!(eval(&m, &poses.pool, bob.mass, 0.0, &[0.0]), 1.0);
        assert_eq!(poses.bodies[0].points[0].name, "tip");
    }

    #[test]
    fn a_driven_rotor_blade_tip_turns_with_time_and_flaps() {
        // A hub at (0, 0, h) driven at w t about z; a blade hinged in flap at offset e.
        let m = compile(
            "model r \"rotor\"\nparam w = 3\nparam h = 0.2\nparam e = 0.05\nparam l = 0.5\n\
             gravity off\n\
             body hub {\n parent N\n at (0, 0, h)\n\
             joint revolute z coord psi driven w*t\n mass 1\n}\n\
             body blade {\n parent hub\n at (e, 0, 0)\n joint revolute y coord beta\n mass 0.1\n\
             cm (l/2, 0, 0)\n point tip (l, 0, 0)\n}\n",
        );
        let poses = poses(&m).unwrap();
        let blade = &poses.bodies[1];
        assert_eq!(blade.parent, Some(0));
        let beta_j = m.coord_index("beta").unwrap();
        let (w, h, e, l) = (3.0, 0.2, 0.05, 0.5);
        for (t, beta) in [(0.0, 0.0), (0.4, 0.1), (1.3, -0.2)] {
            let mut q = vec![0.0; m.coords.len()];
            q[beta_j] = beta;
            let psi: f64 = w * t;
            let tip = &blade.points[0].offset;
            let pos: Vec<f64> = (0..3)
                .map(|i| {
                    let o = eval(&m, &poses.pool, blade.origin.0[i], t, &q);
                    o + (0..3)
                        .map(|k| {
                            eval(&m, &poses.pool, blade.rotation.0[i][k], t, &q)
                                * eval(&m, &poses.pool, tip.0[k], t, &q)
                        })
                        .sum::<f64>()
                })
                .collect();
            // Flap about the hub's y turns the span (l, 0, 0) to (l cos b, 0, -l sin b).
            let radial = e + l * beta.cos();
            let want = [radial * psi.cos(), radial * psi.sin(), h - l * beta.sin()];
            for i in 0..3 {
                assert!(
                    (pos[i] - want[i]).abs() < 1e-14,
                    "t {t}: {pos:?} vs {want:?}"
                );
            }
        }
    }

    #[test]
    fn roots_cover_every_body_and_point() {
        let m = compile(include_str!("../../../models/double_pendulum.mdl"));
        let poses = poses(&m).unwrap();
        assert_eq!(poses.moving_roots().len(), 24);
        // mass + cm per body, one point on link1, gravity.
        assert_eq!(poses.fixed_roots().len(), 2 * 4 + 3 + 3);
        let g: Vec<f64> = poses
            .gravity
            .0
            .iter()
            .map(|&c| eval(&m, &poses.pool, c, 0.0, &[0.0, 0.0]))
            .collect();
        assert_eq!(g, vec![0.0, 0.0, -9.81]);
    }
}
