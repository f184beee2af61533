//! Simulated motion against independent truth: hand-written Rust models along 10 s
//! trajectories, energy and momentum conservation, and the spinning top's steady
//! precession at its analytic rate.

use sim::integrate::{OdeSystem, Options, RhsError, integrate};
use sim::model::{EngineChoice, Model, load_source};
use sim::simulate::{SimOptions, Trajectory, simulate};

use crate::reference;
use crate::support::{open, params};

fn tight() -> Options {
    Options {
        rtol: 1e-10,
        atol: 1e-12,
        ..Options::default()
    }
}

fn run(model: &mut dyn Model, t_end: f64, dt_out: f64) -> Trajectory {
    let opts = SimOptions {
        t0: 0.0,
        t_end,
        dt_out,
        integrator: tight(),
        progress: false,
        signals: Vec::new(),
        input_series: Vec::new(),
    };
    simulate(model, &opts).unwrap_or_else(|e| panic!("simulation failed: {e}"))
}

/// A hand-written model: `x' = [u, hand(q, u)]` for models whose q' = u.
struct Hand<F: Fn(&[f64], &[f64]) -> Vec<f64>> {
    n: usize,
    f: F,
}

impl<F: Fn(&[f64], &[f64]) -> Vec<f64>> OdeSystem for Hand<F> {
    fn dim(&self) -> usize {
        2 * self.n
    }

    fn rhs(&mut self, _t: f64, x: &[f64], dx: &mut [f64]) -> Result<(), RhsError> {
        let (q, u) = x.split_at(self.n);
        dx[..self.n].copy_from_slice(u);
        dx[self.n..].copy_from_slice(&(self.f)(q, u));
        Ok(())
    }
}

/// Simulates the generated model and the hand-written one for 10 s and compares the
/// states every 0.1 s.
fn compare_trajectory(
    name: &str,
    tol: f64,
    hand: impl Fn(&dyn Model) -> Box<dyn Fn(&[f64], &[f64]) -> Vec<f64>>,
) {
    let mut model = open(name, EngineChoice::Generated);
    let traj = run(model.as_mut(), 10.0, 0.1);
    let n = model.n_speeds();
    let mut sys = Hand {
        n,
        f: hand(model.as_ref()),
    };
    let mut hand_rows = Vec::new();
    integrate(
        &mut sys,
        0.0,
        &model.values().initial,
        10.0,
        0.1,
        &tight(),
        |_, x| hand_rows.push(x.to_vec()),
    )
    .unwrap();
    assert_eq!(hand_rows.len(), traj.rows.len());
    for (k, (h, g)) in hand_rows.iter().zip(&traj.rows).enumerate() {
        for i in 0..2 * n {
            let scale = 1.0f64.max(h[i].abs());
            assert!(
                (h[i] - g[i]).abs() < tol * scale,
                "{name}: state {i} at sample {k}: hand {} vs generated {}",
                h[i],
                g[i]
            );
        }
    }
}

#[test]
fn generated_follows_hand_written_pendulum() {
    compare_trajectory("pendulum", 1e-8, |m| {
        let [l] = params(m, ["l"]);
        Box::new(move |q, _u| reference::pendulum(9.81, l, q))
    });
}

#[test]
fn generated_follows_hand_written_double_pendulum() {
    compare_trajectory("double_pendulum", 1e-7, |m| {
        let p = params(m, ["m1", "m2", "l1", "l2", "g"]);
        Box::new(move |q, u| reference::double_pendulum(p, q, u))
    });
}

#[test]
fn generated_follows_hand_written_rotor_lag() {
    compare_trajectory("rotor_lag", 1e-8, |m| {
        let p = params(m, ["Omega", "e", "r", "m", "k", "c"]);
        Box::new(move |q, u| reference::rotor_lag(p, q, u))
    });
}

#[test]
fn generated_follows_hand_written_pendulum_cart2() {
    compare_trajectory("pendulum_cart2", 1e-7, |m| {
        let [cart, m1, m2, l1, l2] = params(m, ["M", "m1", "m2", "l1", "l2"]);
        Box::new(move |q, u| reference::pendulum_cart(cart, &[m1, m2], &[l1, l2], 0.0, 9.81, q, u))
    });
}

/// Relative drift of the `energy` output over a 10 s run.
fn energy_drift(name: &str) -> f64 {
    let mut model = open(name, EngineChoice::Generated);
    let traj = run(model.as_mut(), 10.0, 0.05);
    let e = traj
        .series("energy")
        .expect("the model has an energy output");
    let scale = e.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    e.iter().fold(0.0f64, |m, v| m.max((v - e[0]).abs())) / scale
}

#[test]
fn conservative_models_conserve_energy() {
    for name in ["pendulum", "double_pendulum", "pendulum_cart2"] {
        let d = energy_drift(name);
        assert!(d < 1e-8, "{name}: relative energy drift {d:e}");
    }
}

#[test]
fn spinning_top_conserves_energy_and_precesses_steadily() {
    let mut model = open("spinning_top", EngineChoice::Generated);
    let [mm, l, i1, i3, g, theta0, wp] =
        params(model.as_ref(), ["M", "L", "I1", "I3", "g", "theta0", "Wp"]);
    let traj = run(model.as_mut(), 2.0, 0.01);
    let i1t = i1 + mm * l * l;
    let (th, dpsi, dphi) = (
        traj.column("theta").unwrap(),
        traj.column("u_psi").unwrap(),
        traj.column("u_phi").unwrap(),
    );
    let dth = traj.column("u_theta").unwrap();
    let energy = |r: &Vec<f64>| {
        let w3 = r[dphi] + r[dpsi] * r[th].cos();
        0.5 * i1t * (r[dth].powi(2) + (r[dpsi] * r[th].sin()).powi(2))
            + 0.5 * i3 * w3 * w3
            + mm * g * l * r[th].cos()
    };
    let e0 = energy(&traj.rows[0]);
    for r in &traj.rows {
        assert!((energy(r) - e0).abs() < 1e-8 * e0.abs(), "energy drift");
        // Started on the steady precession: the tilt and precession rate stay put.
        assert!(
            (r[th] - theta0).abs() < 1e-7,
            "theta left theta0: {}",
            r[th]
        );
        assert!(
            (r[dpsi] - wp).abs() < 1e-7 * wp.abs(),
            "precession rate {} vs analytic {wp}",
            r[dpsi]
        );
    }
}

/// A free-floating body with a sprung arm: no external force or moment.
const FLOATER: &str = "
model floater \"free body with a sprung arm\"
gravity off
param m1 = 2.0
param m2 = 0.5
param k  = 3.0
param Ia = 0.004
body base {
  parent N
  joint free
  mass m1
  inertia (0.02, 0.03, 0.04)
}
body arm {
  parent base
  at (0.1, 0.05, -0.02)
  orient x 20 deg
  joint revolute z coord a
  spring k
  damper 0.01
  mass m2
  cm (0.3, 0.02, 0)
  inertia (Ia, Ia, Ia)
}
init base_vx = 0.3
init base_vz = -0.1
init base_wx = 1.5
init base_wy = -0.7
init base_wz = 2.0
init a = 0.4
output bx = pos(base.cm).x in N
output by = pos(base.cm).y in N
output bz = pos(base.cm).z in N
output bvx = vel(base.cm).x in N
output bvy = vel(base.cm).y in N
output bvz = vel(base.cm).z in N
output ax = pos(arm.cm).x in N
output ay = pos(arm.cm).y in N
output az = pos(arm.cm).z in N
output avx = vel(arm.cm).x in N
output avy = vel(arm.cm).y in N
output avz = vel(arm.cm).z in N
output wax = angvel(arm).x in N
output way = angvel(arm).y in N
output waz = angvel(arm).z in N
";

#[test]
fn free_floating_model_conserves_linear_and_angular_momentum() {
    let mut model = load_source(FLOATER, "floater.mdl", EngineChoice::Interpreted).unwrap();
    let traj = run(model.as_mut(), 10.0, 0.05);
    let col = |n: &str| traj.column(n).unwrap();
    let (yaw, pitch, roll) = (col("base_yaw"), col("base_pitch"), col("base_roll"));
    let (wx, wy, wz) = (col("base_wx"), col("base_wy"), col("base_wz"));
    let (m1, m2, ia) = (2.0, 0.5, 0.004);
    let ib = [0.02, 0.03, 0.04];
    let momenta = |r: &Vec<f64>| {
        let v = |names: [&str; 3]| names.map(|n| r[col(n)]);
        let (pb, vb, pa, va, wa) = (
            v(["bx", "by", "bz"]),
            v(["bvx", "bvy", "bvz"]),
            v(["ax", "ay", "az"]),
            v(["avx", "avy", "avz"]),
            v(["wax", "way", "waz"]),
        );
        let p: [f64; 3] = std::array::from_fn(|i| m1 * vb[i] + m2 * va[i]);
        let cross = |a: [f64; 3], b: [f64; 3]| {
            [
                a[1] * b[2] - a[2] * b[1],
                a[2] * b[0] - a[0] * b[2],
                a[0] * b[1] - a[1] * b[0],
            ]
        };
        // Base inertia: body components I w, turned to N with the 3-2-1 rotation.
        let (cy, sy, cp, sp, cr, sr) = (
            r[yaw].cos(),
            r[yaw].sin(),
            r[pitch].cos(),
            r[pitch].sin(),
            r[roll].cos(),
            r[roll].sin(),
        );
        let rot = [
            [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr],
        ];
        let hb_body = [ib[0] * r[wx], ib[1] * r[wy], ib[2] * r[wz]];
        let hb: [f64; 3] = std::array::from_fn(|i| (0..3).map(|j| rot[i][j] * hb_body[j]).sum());
        let (lb, la) = (cross(pb, vb.map(|x| m1 * x)), cross(pa, va.map(|x| m2 * x)));
        let h: [f64; 3] = std::array::from_fn(|i| lb[i] + la[i] + hb[i] + ia * wa[i]);
        (p, h)
    };
    let (p0, h0) = momenta(&traj.rows[0]);
    let scale_p = p0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let scale_h = h0.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    for r in &traj.rows {
        let (p, h) = momenta(r);
        for i in 0..3 {
            assert!(
                (p[i] - p0[i]).abs() < 1e-8 * scale_p,
                "linear momentum {i}: {} vs {}",
                p[i],
                p0[i]
            );
            assert!(
                (h[i] - h0[i]).abs() < 1e-8 * scale_h,
                "angular momentum {i}: {} vs {}",
                h[i],
                h0[i]
            );
        }
    }
    // The arm really moved relative to the base.
    let a = traj.series("a").unwrap();
    assert!(a.iter().any(|v| (v - a[0]).abs() > 0.05));
}
