//! The `derive_engines` target: a valid model built from the bytes (a tree of one to four
//! bodies with any joint kind, orientations, joint springs and dampers, applied forces,
//! spring-dampers between points, a constraint, outputs with accelerations), derived by
//! Kane's method and evaluated at a state also taken from the bytes by both run-time
//! evaluators: the interpreter's instruction tapes (`sim::model::InterpretedModel`, the
//! engine `--engine interpreted` runs) and the expression DAG's reference evaluator
//! (`codegen::sym::Pool::eval`). They must agree entry by entry on q′, M, f and the outputs,
//! or the derivation must fail with a message. (The generated Rust is compared with the
//! interpreter for every model in `models/` by the workspace tests: it cannot be compiled
//! per input.)

use std::fmt::Write;

use codegen::Equations;
use codegen::sym::{Id, Sym};
use sim::model::{InterpretedModel, Model};

/// Reads the fuzz bytes in order; past the end every byte is 0.
struct Bytes<'a> {
    data: &'a [u8],
    at: usize,
}

impl Bytes<'_> {
    fn byte(&mut self) -> u8 {
        let b = self.data.get(self.at).copied().unwrap_or(0);
        self.at += 1;
        b
    }

    /// One of `n` choices.
    fn pick(&mut self, n: usize) -> usize {
        usize::from(self.byte()) % n
    }

    /// A number in `[lo, hi]` on a grid of 256 values, printed exactly.
    fn number(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * f64::from(self.byte()) / 255.0
    }

    fn flag(&mut self) -> bool {
        self.byte() & 1 == 1
    }

    fn vector(&mut self, half_width: f64) -> String {
        let [x, y, z] = [(); 3].map(|()| self.number(-half_width, half_width));
        format!("({x:?}, {y:?}, {z:?})")
    }
}

/// The joint of one generated body.
#[derive(Clone, Copy, Debug, PartialEq)]
enum JointKind {
    /// One free coordinate (revolute, prismatic, feather, flap or lag).
    OneCoordinate,
    /// A one-coordinate joint driven as a function of time.
    Driven,
    /// Six coordinates.
    Free,
    /// No motion.
    Fixed,
}

const AXES: [&str; 6] = ["x", "y", "z", "-x", "-y", "-z"];

/// The `joint` line of body `k` and its kind; `must_move` forces a degree of freedom (the
/// last body of a model that has none yet), `free_used` forbids a second free joint.
fn joint_line(b: &mut Bytes, k: usize, free_used: bool, must_move: bool) -> (String, JointKind) {
    let axis = AXES[b.pick(AXES.len())];
    let revolute = || {
        let line = format!("joint revolute {axis} coord q{k} speed u{k}");
        (line, JointKind::OneCoordinate)
    };
    let choice = b.pick(9);
    match choice {
        2 => {
            let line = format!("joint prismatic {axis} coord q{k} speed u{k}");
            (line, JointKind::OneCoordinate)
        }
        3 => {
            let v = format!("({}, {}, 1)", b.pick(3), b.pick(3));
            let line = format!("joint revolute {v} coord q{k} speed u{k}");
            (line, JointKind::OneCoordinate)
        }
        4 => {
            let kind = ["feather", "flap", "lag"][b.pick(3)];
            let line = format!("joint {kind} coord q{k} speed u{k}");
            (line, JointKind::OneCoordinate)
        }
        5 if !must_move => {
            let line = format!("joint revolute {axis} coord q{k} driven w*t");
            (line, JointKind::Driven)
        }
        6 if !free_used => ("joint free".to_string(), JointKind::Free),
        7 if !must_move => ("joint fixed".to_string(), JointKind::Fixed),
        _ => revolute(),
    }
}

/// Writes body `k` (its block and the forces and outputs on it); returns its joint kind.
fn body(
    b: &mut Bytes,
    k: usize,
    kinds: &[JointKind],
    last: bool,
    params: &mut String,
    out: &mut String,
) -> JointKind {
    let m = b.number(0.0, 3.0);
    let [ia, ib, ic] = [(); 3].map(|()| b.number(0.01, 1.0));
    let (spring, damper) = (b.number(0.0, 50.0), b.number(0.0, 2.0));
    let _ = writeln!(
        params,
        "param m{k} = {m:?}\nparam k{k} = {spring:?}\nparam c{k} = {damper:?}"
    );
    let parent = match b.pick(2) {
        1 if k > 0 => format!("b{}", b.pick(k)),
        _ => "N".to_string(),
    };
    let _ = writeln!(
        out,
        "body b{k} {{\n  parent {parent}\n  at {}",
        b.vector(1.0)
    );
    if b.flag() {
        let _ = writeln!(
            out,
            "  orient {} {:?} deg",
            AXES[b.pick(6)],
            b.number(-180.0, 180.0)
        );
    }
    let moves = kinds
        .iter()
        .any(|j| matches!(j, JointKind::OneCoordinate | JointKind::Free));
    let free_used = kinds.contains(&JointKind::Free);
    let (joint, kind) = joint_line(b, k, free_used, last && !moves);
    // (b + c, a + c, a + b) satisfies the triangle inequality by construction.
    let inertia = format!("({:?}, {:?}, {:?})", ib + ic, ia + ic, ia + ib);
    let (cm, tip) = (b.vector(1.0), b.vector(1.0));
    let _ = writeln!(
        out,
        "  {joint}\n  mass m{k}\n  cm {cm}\n  inertia {inertia}\n  point tip {tip}"
    );
    if kind == JointKind::OneCoordinate && b.flag() {
        let _ = writeln!(out, "  spring k{k}\n  damper c{k}");
    }
    out.push_str("}\n");
    if b.flag() {
        let (fx, fy) = (b.number(-5.0, 5.0), b.number(-5.0, 5.0));
        let _ = writeln!(
            out,
            "force push{k} on b{k}.tip vector ({fx:?}*sin(t), {fy:?}, 0) in b{k}"
        );
    }
    if b.flag() {
        let _ = writeln!(
            out,
            "force link{k} between b{k}.tip N spring k{k} damper c{k} length 0.5"
        );
    }
    let (p_axis, a_axis) = (AXES[b.pick(3)], AXES[b.pick(3)]);
    let _ = writeln!(out, "output p{k} = pos(b{k}.cm).{p_axis} in N");
    let _ = writeln!(out, "output a{k} = acc(b{k}.tip).{a_axis} in b{k}");
    kind
}

/// A valid model text built from the bytes read by `b`.
fn generated_model(b: &mut Bytes) -> String {
    let n_bodies = 1 + b.pick(4);
    let mut params = String::from("model fuzz_engines\nparam g = 9.81\nparam w = 3.0\n");
    let mut bodies = String::new();
    let mut kinds = Vec::new();
    for k in 0..n_bodies {
        let kind = body(b, k, &kinds, k + 1 == n_bodies, &mut params, &mut bodies);
        kinds.push(kind);
    }
    let one: Vec<usize> = (0..n_bodies)
        .filter(|&k| kinds[k] == JointKind::OneCoordinate)
        .collect();
    if one.len() >= 2 && b.flag() {
        let (lhs, rhs, c) = (one[one.len() - 1], one[0], b.number(-1.0, 1.0));
        // A dependent coordinate has no speed.
        bodies = bodies.replace(
            &format!("coord q{lhs} speed u{lhs}"),
            &format!("coord q{lhs}"),
        );
        let _ = writeln!(bodies, "constraint q{lhs} = {c:?}*q{rhs} + 0.1*sin(q{rhs})");
    }
    let _ = writeln!(params, "gravity g along {}", AXES[b.pick(6)]);
    params + &bodies
}

/// The model text the target builds from `data` (for reading a finding).
pub fn model_of(data: &[u8]) -> String {
    generated_model(&mut Bytes { data, at: 0 })
}

/// The state, speed derivatives and time at which both evaluators run.
struct Point {
    t: f64,
    x: Vec<f64>,
    udot: Vec<f64>,
}

/// The reference values of q′, M (row-major), f and the outputs, from the expression DAG.
fn reference(eq: &Equations, params: &[f64], inputs: &[f64], p: &Point) -> Vec<f64> {
    let n = eq.model.speeds.len();
    let n_coords = eq.model.coords.len();
    let mut coords = vec![f64::NAN; n_coords];
    for (i, s) in eq.model.speeds.iter().enumerate() {
        coords[s.coord] = p.x[i];
    }
    // Driven coordinates use only t and parameters; dependent ones free and driven
    // coordinates: two passes give both.
    for _ in 0..2 {
        for &(j, e) in &eq.coord_values {
            let known = coords.clone();
            coords[j] = eq.pool.eval(e, &|s| env(s, p, params, inputs, &known));
        }
    }
    let eval = |e: Id| eq.pool.eval(e, &|s| env(s, p, params, inputs, &coords));
    let mut values: Vec<f64> = eq.qdot.iter().map(|&e| eval(e)).collect();
    values.extend(eq.mass.iter().flatten().map(|&e| eval(e)));
    values.extend(eq.forcing.iter().map(|&e| eval(e)));
    values.extend(eq.outputs.iter().map(|&e| eval(e)));
    debug_assert_eq!(values.len(), n + n * n + n + eq.outputs.len());
    values
}

fn env(s: Sym, p: &Point, params: &[f64], inputs: &[f64], coords: &[f64]) -> f64 {
    let n = p.udot.len();
    let at = |v: &[f64], i: u32| v.get(i as usize).copied().unwrap_or(f64::NAN);
    match s {
        Sym::Time => p.t,
        Sym::Param(i) => at(params, i),
        Sym::Input(i) => at(inputs, i),
        Sym::Coord(i) => at(coords, i),
        Sym::Speed(i) => at(&p.x[n..], i),
        Sym::SpeedDot(i) => at(&p.udot, i),
        Sym::Var(_) => f64::NAN,
    }
}

/// The same values from the interpreter.
fn interpreted(model: &mut InterpretedModel, n: usize, n_out: usize, p: &Point) -> Vec<f64> {
    let (mut qdot, mut mass, mut forcing) = (vec![0.0; n], vec![0.0; n * n], vec![0.0; n]);
    model
        .terms(p.t, &p.x, &mut qdot, &mut mass, &mut forcing)
        .expect("sizes match");
    let mut out = vec![0.0; n_out];
    model
        .outputs(p.t, &p.x, &p.udot, &mut out)
        .expect("sizes match");
    let mut dx = vec![0.0; 2 * n];
    // The mass matrix may be singular at this state (a massless body that moves): a clean
    // error, never a panic.
    let _ = model.rhs(p.t, &p.x, &mut dx);
    [qdot, mass, forcing, out].concat()
}

/// The target: derive the generated model and compare the two evaluators.
pub fn derive_engines(data: &[u8]) {
    let mut b = Bytes { data, at: 0 };
    let text = generated_model(&mut b);
    let ir = match modeldsl::compile(&text, "fuzz_engines.mdl") {
        Ok(ir) => ir,
        Err(d) => panic!(
            "a generated model is rejected:\n{}\n{text}",
            d.render(false)
        ),
    };
    let (eq, for_tapes) = match (codegen::derive(&ir), codegen::derive(&ir)) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(e), _) | (_, Err(e)) => {
            assert!(
                !e.to_string().is_empty(),
                "a derivation error without a message"
            );
            return;
        }
    };
    let mut model = InterpretedModel::new(for_tapes).expect("the tapes compile");
    let n = eq.model.speeds.len();
    let point = Point {
        t: b.number(0.0, 2.0),
        x: (0..2 * n).map(|_| b.number(-2.0, 2.0)).collect(),
        udot: (0..n).map(|_| b.number(-2.0, 2.0)).collect(),
    };
    let values = model.values().clone();
    let want = reference(&eq, &values.params, &values.inputs, &point);
    let got = interpreted(&mut model, n, eq.outputs.len(), &point);
    assert_eq!(want.len(), got.len());
    let scale = want
        .iter()
        .filter(|v| v.is_finite())
        .fold(1.0f64, |m, v| m.max(v.abs()));
    for (k, (w, g)) in want.iter().zip(&got).enumerate() {
        if w.is_finite() {
            assert!(
                (w - g).abs() <= 1e-9 * scale,
                "entry {k}: reference {w}, interpreter {g}\n{text}"
            );
        }
    }
}
