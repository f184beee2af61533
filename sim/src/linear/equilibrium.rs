//! Operating points: the equilibrium of a model (a state where `x' = 0`) found by Newton's
//! method on the equations of motion, with the symbolic Jacobian `A = ∂x'/∂x` of
//! [`codegen::jacobian`] as the Newton matrix.
//!
//! The unknowns are the free coordinates that may move (all, or the ones named) and every
//! speed; the equations are the kinematical ones `q' = 0` and the dynamical ones `u' = 0`
//! of the speeds of the coordinates that may move (a held coordinate is held by whatever
//! holds it: its own `u' = 0` is not asked for). Dependent coordinates follow their
//! constraints by construction (they are functions of the free ones in the equations), so
//! every iterate respects them. Each step is the minimum-norm least-squares solution
//! (singular directions such as a free yaw of no stiffness stay where they start), damped
//! by halving until the residual falls.

use nalgebra::{DMatrix, DVector, SVD};

use crate::model::Model;

use super::{LinearError, linearizer_for};

/// The default largest `|x'_i|` of a state accepted as an equilibrium.
pub const EQUILIBRIUM_TOL: f64 = 1e-9;

/// What the equilibrium search may change and when it stops.
#[derive(Clone, Debug, PartialEq)]
pub struct EquilibriumOptions {
    /// The time at which the equations are evaluated (s).
    pub time: f64,
    /// State indices of the coordinates that may move (`None`: every free coordinate).
    pub moving: Option<Vec<usize>>,
    /// Largest `|x'_i|` accepted.
    pub tol: f64,
    /// Largest number of Newton steps.
    pub max_iter: usize,
}

/// The state indices of the free coordinates named in `names` (each once, in state
/// order), for [`EquilibriumOptions::moving`]. The error names the first unknown name and
/// the model's free coordinates.
pub fn moving_coordinates(model: &dyn Model, names: &[String]) -> Result<Vec<usize>, LinearError> {
    let coords = model.coordinate_names();
    let mut idx = Vec::new();
    for c in names {
        let i =
            coords
                .iter()
                .position(|n| n == c)
                .ok_or_else(|| LinearError::NotFreeCoordinate {
                    name: c.clone(),
                    model: model.ir().name.clone(),
                    free: coords.clone(),
                })?;
        if !idx.contains(&i) {
            idx.push(i);
        }
    }
    idx.sort_unstable();
    Ok(idx)
}

impl Default for EquilibriumOptions {
    fn default() -> Self {
        EquilibriumOptions {
            time: 0.0,
            moving: None,
            tol: EQUILIBRIUM_TOL,
            max_iter: 50,
        }
    }
}

/// An equilibrium found.
#[derive(Clone, Debug, PartialEq)]
pub struct Equilibrium {
    /// The state `[q, u]` (free coordinates in speed order, then speeds).
    pub state: Vec<f64>,
    /// The largest `|x'_i|` over the equations solved.
    pub residual: f64,
    /// Newton steps taken.
    pub iterations: usize,
}

/// How far a state is from an equilibrium: the largest `|x'_i|` and the state it belongs to.
#[derive(Clone, Debug, PartialEq)]
pub struct Residual {
    /// The largest `|x'_i|`.
    pub value: f64,
    /// The name of the state `i` (a coordinate or a speed).
    pub state: String,
}

/// The largest `|x'_i|` of `model` at `(t, x)` over the rows `rows` (all when `None`).
pub fn residual_at(
    model: &mut dyn Model,
    t: f64,
    x: &[f64],
    rows: Option<&[usize]>,
) -> Result<Residual, LinearError> {
    let mut dx = vec![0.0; x.len()];
    model
        .rhs(t, x, &mut dx)
        .map_err(LinearError::AtOperatingPoint)?;
    let all: Vec<usize> = (0..x.len()).collect();
    let rows = rows.unwrap_or(&all);
    let names = state_names(model);
    let (value, state) = rows
        .iter()
        .map(|&i| (dx[i].abs(), i))
        .fold((0.0, 0), |best, r| if r.0 > best.0 { r } else { best });
    if rows.iter().any(|&i| !dx[i].is_finite()) {
        return Err(LinearError::NotFiniteAtOperatingPoint);
    }
    Ok(Residual {
        value,
        state: names.get(state).cloned().unwrap_or_default(),
    })
}

/// The state names `[coordinates, speeds]` of a model.
pub fn state_names(model: &dyn Model) -> Vec<String> {
    let mut names = model.coordinate_names();
    names.extend(model.speed_names());
    names
}

/// Searches for an equilibrium of `model` from its initial state (`model.values()`), with
/// its parameters and inputs. Fails with the remaining residual, the state it is largest
/// in and what to try when Newton's method does not reach `opts.tol`.
pub fn equilibrium(
    model: &mut dyn Model,
    opts: &EquilibriumOptions,
) -> Result<Equilibrium, LinearError> {
    let lin = linearizer_for(model.ir())?;
    let values = model.values().clone();
    let n = model.n_speeds();
    let moving: Vec<usize> = opts.moving.clone().unwrap_or_else(|| (0..n).collect());
    if let Some(&bad) = moving.iter().find(|&&i| i >= n) {
        return Err(LinearError::IndexOutOfRange { index: bad, n });
    }
    // Unknowns: the moving coordinates and every speed; equations: every q' and the u' of
    // the moving coordinates' speeds.
    let unknowns: Vec<usize> = moving.iter().copied().chain(n..2 * n).collect();
    let rows: Vec<usize> = (0..n).chain(moving.iter().map(|&i| n + i)).collect();
    let t = opts.time;
    let held = Held::new(n, &moving);
    let mut x = values.initial.clone();
    let mut r = held.residual(model, t, &x)?;
    let mut norm = r.norm();
    for iteration in 0..=opts.max_iter {
        let worst = r.amax();
        if worst <= opts.tol {
            return Ok(Equilibrium {
                state: x,
                residual: worst,
                iterations: iteration,
            });
        }
        if iteration == opts.max_iter {
            break;
        }
        let a = lin.a_matrix(t, &x, &values.params, &values.inputs)?;
        let jac = held.jacobian(model, t, &x, &a, &unknowns)?;
        let step = min_norm_solve(jac, &(-&r))?;
        // Halve the step until the residual falls (at most 30 times).
        let mut lambda = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            let mut trial = x.clone();
            for (j, &u) in unknowns.iter().enumerate() {
                trial[u] += lambda * step[j];
            }
            if let Ok(rt) = held.residual(model, t, &trial)
                && rt.norm() < norm
            {
                x = trial;
                r = rt;
                norm = r.norm();
                accepted = true;
                break;
            }
            lambda *= 0.5;
        }
        if !accepted {
            break;
        }
    }
    let r = held.residual(model, t, &x)?;
    let (k, worst) =
        r.iter().enumerate().fold(
            (0, 0.0),
            |b, (i, v)| if v.abs() > b.1 { (i, v.abs()) } else { b },
        );
    let names = state_names(model);
    let name = names.get(rows[k]).cloned().unwrap_or_default();
    Err(LinearError::NoEquilibrium {
        model: model.ir().name.clone(),
        residual: worst,
        state: name,
        max_iter: opts.max_iter,
    })
}

/// The equations of an equilibrium search: every `q' = 0`, and for each moving
/// coordinate its speed's acceleration with the held coordinates locked, `a_m` from
/// `M_mm a_m = f_m` (a held coordinate's reaction balances its own row). With every
/// coordinate moving, `a = M⁻¹ f = u'`.
struct Held {
    n: usize,
    moving: Vec<usize>,
}

/// The kinematical rates, mass matrix and forcing at one state.
struct Terms {
    qdot: Vec<f64>,
    mass: DMatrix<f64>,
    forcing: Vec<f64>,
}

impl Held {
    fn new(n: usize, moving: &[usize]) -> Held {
        Held {
            n,
            moving: moving.to_vec(),
        }
    }

    fn terms(&self, model: &mut dyn Model, t: f64, x: &[f64]) -> Result<Terms, LinearError> {
        let n = self.n;
        let mut qdot = vec![0.0; n];
        let mut mass = vec![0.0; n * n];
        let mut forcing = vec![0.0; n];
        model.terms(t, x, &mut qdot, &mut mass, &mut forcing)?;
        Ok(Terms {
            qdot,
            mass: DMatrix::from_row_slice(n, n, &mass),
            forcing,
        })
    }

    /// `M_mm`, the moving rows and columns of the mass matrix, factorised.
    fn moving_mass(
        &self,
        mass: &DMatrix<f64>,
    ) -> Result<nalgebra::linalg::Cholesky<f64, nalgebra::Dyn>, LinearError> {
        let m = &self.moving;
        DMatrix::from_fn(m.len(), m.len(), |i, j| mass[(m[i], m[j])])
            .cholesky()
            .ok_or(LinearError::MassHere)
    }

    /// The residual: `q'`, then `a_m`.
    fn residual(
        &self,
        model: &mut dyn Model,
        t: f64,
        x: &[f64],
    ) -> Result<DVector<f64>, LinearError> {
        let terms = self.terms(model, t, x)?;
        let fm = DVector::from_iterator(
            self.moving.len(),
            self.moving.iter().map(|&i| terms.forcing[i]),
        );
        let a = self.moving_mass(&terms.mass)?.solve(&fm);
        let r = DVector::from_iterator(
            self.n + self.moving.len(),
            terms.qdot.iter().copied().chain(a.iter().copied()),
        );
        if r.iter().all(|v| v.is_finite()) {
            Ok(r)
        } else {
            Err(LinearError::NotFiniteHere)
        }
    }

    /// The Newton matrix over `unknowns`, from `A`: the `q'` rows of `A`, and
    /// `M_mm⁻¹ (M ∂u'/∂x)_m` for the moving speeds (exact when every coordinate moves; with
    /// held ones it leaves out the change of `M` times the unlocked accelerations).
    fn jacobian(
        &self,
        model: &mut dyn Model,
        t: f64,
        x: &[f64],
        a: &DMatrix<f64>,
        unknowns: &[usize],
    ) -> Result<DMatrix<f64>, LinearError> {
        let n = self.n;
        let terms = self.terms(model, t, x)?;
        let a_u = a.rows(n, n).into_owned();
        let df = &terms.mass * a_u;
        let df_m = DMatrix::from_fn(self.moving.len(), 2 * n, |i, j| df[(self.moving[i], j)]);
        let da = self.moving_mass(&terms.mass)?.solve(&df_m);
        let rows = n + self.moving.len();
        Ok(DMatrix::from_fn(rows, unknowns.len(), |i, j| {
            if i < n {
                a[(i, unknowns[j])]
            } else {
                da[(i - n, unknowns[j])]
            }
        }))
    }
}

/// The minimum-norm least-squares solution of `a z = b`; singular values below 1e-12 of the
/// largest count as zero (the neutral directions stay where they are).
fn min_norm_solve(a: DMatrix<f64>, b: &DVector<f64>) -> Result<DVector<f64>, LinearError> {
    let svd = SVD::try_new(a, true, true, f64::EPSILON, 10_000).ok_or(LinearError::NoSvd)?;
    let smax = svd.singular_values.max();
    if smax == 0.0 {
        return Err(LinearError::ZeroJacobian);
    }
    svd.solve(b, 1e-12 * smax).map_err(LinearError::Solve)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{EngineChoice, load};

    fn model(name: &str) -> Box<dyn Model> {
        let path = format!("{}/../models/{name}.mdl", env!("CARGO_MANIFEST_DIR"));
        load(std::path::Path::new(&path), EngineChoice::Auto).unwrap()
    }

    #[test]
    fn the_pendulum_released_at_ten_degrees_comes_to_rest_hanging() {
        let mut m = model("pendulum");
        let x0 = m.values().initial.clone();
        let before = residual_at(&mut *m, 0.0, &x0, None).unwrap();
        assert!(before.value > 1.0 && before.state == "omega", "{before:?}");
        let e = equilibrium(&mut *m, &EquilibriumOptions::default()).unwrap();
        assert!(
            e.state[0].abs() < 1e-12 && e.state[1].abs() < 1e-12,
            "{e:?}"
        );
        assert!(e.residual <= EQUILIBRIUM_TOL && e.iterations > 0);
    }

    #[test]
    fn a_held_coordinate_stays_where_it_was_set() {
        let mut m = model("double_pendulum");
        let ir = m.ir().clone();
        m.values_mut().set_str(&ir, "theta1=0.3").unwrap();
        m.values_mut().set_str(&ir, "theta2=0.2").unwrap();
        // Only the second link may move: it hangs straight down from the held first one.
        let opts = EquilibriumOptions {
            moving: Some(vec![1]),
            ..EquilibriumOptions::default()
        };
        let e = equilibrium(&mut *m, &opts).unwrap();
        assert_eq!(e.state[0], 0.3);
        assert!((e.state[1] + 0.3).abs() < 1e-9, "{e:?}");
        assert!(e.residual <= EQUILIBRIUM_TOL);
    }

    #[test]
    fn a_constant_push_has_no_equilibrium_and_says_where() {
        let mut m = model("pendulum_cart");
        let ir = m.ir().clone();
        m.values_mut().set_str(&ir, "F=2").unwrap();
        let e = equilibrium(&mut *m, &EquilibriumOptions::default())
            .unwrap_err()
            .to_string();
        assert!(e.contains("no equilibrium of `pendulum_cart`"), "{e}");
        assert!(e.contains("--free"), "{e}");
    }
}
