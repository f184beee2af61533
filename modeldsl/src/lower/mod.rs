//! Semantic checks and lowering: the syntax tree to the model IR.
//!
//! Order of work: declarations (names, duplicates, reserved words), the parameter
//! dependency order, the body tree, the coordinates and constraints (which fixes the
//! speeds), and then every expression is resolved in its context.

mod bodies;
mod coords;
mod forces;
mod resolve;
mod signals;
mod tree;

use crate::ast::{self, File, Ident, Stmt};
use crate::diag::{Diagnostic, Span};
use crate::eval::{eval, is_constant, scale};
use crate::ir::{self, Expr, Model};
use crate::units;
use coords::{CoordInfo, CoordState};
use resolve::{Ctx, RESERVED, Scope, Sym};
use std::collections::HashMap;
use tree::Tree;

/// Lowers a parsed file to the model IR, or returns every problem found.
///
/// The parameters named in `overrides` are set to the given values (as a command line's
/// `--set` does), so that every check runs at those values.
pub fn lower_with(file: &File, overrides: &HashMap<String, f64>) -> Result<Model, Vec<Diagnostic>> {
    let mut lw = Lowerer {
        overrides: overrides.clone(),
        ..Lowerer::default()
    };
    let model = lw.run(file);
    if lw.errs.is_empty() {
        model.ok_or_else(Vec::new)
    } else {
        Err(lw.errs)
    }
}

/// Shared state of one lowering run.
#[derive(Default)]
pub struct Lowerer {
    /// Problems found so far.
    pub errs: Vec<Diagnostic>,
    /// Where each name of the shared namespace was declared, and the signal it is a slot
    /// of, if it is one.
    declared: HashMap<String, (Span, Option<String>)>,
    /// The symbol table once every declaration is known.
    pub syms: HashMap<String, Sym>,
    /// Body names to IR indices.
    pub bodies: HashMap<String, usize>,
    /// Named points per IR body.
    pub points: Vec<Vec<String>>,
    /// The index of each named point in [`Lowerer::points`], per IR body.
    pub point_index: Vec<HashMap<String, usize>>,
    /// Parameter values (IR order), for evaluating at default parameters.
    pub values: Vec<f64>,
    /// Set when parameters form a cycle (their values are then meaningless).
    param_cycle: bool,
    /// Parameter values set from outside (by name), replacing the file's.
    pub overrides: HashMap<String, f64>,
    /// Parameter values as the file gives them (IR order), before any override.
    pub file_values: Vec<f64>,
}

impl Lowerer {
    /// Declares a name in the shared namespace (params, inputs, coordinates, speeds);
    /// false (after reporting) if the name is reserved or taken.
    pub fn declare(&mut self, id: &Ident, what: &str) -> bool {
        if RESERVED.contains(&id.name.as_str()) {
            self.errs.push(
                Diagnostic::new(format!("`{}` is a reserved name", id.name), id.span)
                    .label(format!("cannot name {what}"))
                    .help("`t`, `pi`, `N`, `in`, the function names and pos/vel/acc/angvel/angacc are reserved"),
            );
            return false;
        }
        self.declare_name(&id.name, id.span, what, None)
    }

    /// Declares `name`, written at `span`, as `what`; `signal` names the signal it is a
    /// slot of, if it is one. False (after reporting) if the name is taken.
    pub fn declare_name(
        &mut self,
        name: &str,
        span: Span,
        what: &str,
        signal: Option<&str>,
    ) -> bool {
        if let Some((first, first_signal)) = self.declared.get(name) {
            let first_label = match first_signal {
                Some(s) => format!("first defined here, by signal `{s}`"),
                None => "first defined here".to_string(),
            };
            let help = match signal.or(first_signal.as_deref()) {
                Some(s) => format!(
                    "signal `{s}` also defines `{s}_dot` and `{s}_ddot` (its first and second time derivatives), in the one namespace of parameters, inputs, coordinates and speeds: rename the signal or the other name"
                ),
                None => "parameters, inputs, coordinates and speeds share one namespace: rename one of them".to_string(),
            };
            self.errs.push(
                Diagnostic::new(format!("`{name}` is defined twice"), span)
                    .label(format!("second definition, as {what}"))
                    .secondary(*first, first_label)
                    .help(help),
            );
            return false;
        }
        self.declared
            .insert(name.to_string(), (span, signal.map(str::to_string)));
        true
    }

    /// A scope over the current symbol table.
    pub fn scope(&self) -> Scope<'_> {
        Scope {
            syms: &self.syms,
            bodies: &self.bodies,
            points: &self.points,
            point_index: &self.point_index,
        }
    }

    /// Resolves an expression in a context.
    pub fn expr(&mut self, e: &ast::Expr, ctx: Ctx) -> Option<Expr> {
        let mut errs = Vec::new();
        let out = self.scope().expr(e, ctx, &mut errs);
        self.errs.extend(errs);
        out
    }

    /// Resolves an expression that must evaluate to a number at the default parameters.
    pub fn number(&mut self, e: &ast::Expr, what: &'static str) -> Option<f64> {
        self.number_in(e, Ctx::params(what))
    }

    /// Resolves an expression in `ctx` and evaluates it at the default parameters.
    pub fn number_in(&mut self, e: &ast::Expr, ctx: Ctx) -> Option<f64> {
        let what = ctx.what;
        let x = self.expr(e, ctx)?;
        self.finite(eval(&x, &self.values), e.span, what)
    }

    /// Checks that an evaluated number exists and is finite.
    pub fn finite(&mut self, v: Option<f64>, span: Span, what: &str) -> Option<f64> {
        match v {
            Some(v) if v.is_finite() => Some(v),
            _ => {
                self.errs.push(
                    Diagnostic::new(format!("{what} does not evaluate to a finite number"), span)
                        .label("evaluates to infinity or NaN at the default parameters")
                        .help("check for a division by zero or a function outside its domain"),
                );
                None
            }
        }
    }

    /// The SI factor of an optional unit (1 if none); `None` after reporting an unknown unit.
    pub fn unit(&mut self, unit: &Option<(String, Span)>) -> Option<f64> {
        let Some((text, span)) = unit else {
            return Some(1.0);
        };
        match units::factor(text) {
            Ok(f) => Some(f),
            Err(part) => {
                self.errs.push(
                    Diagnostic::new(format!("unknown unit `{part}`"), *span)
                        .label("not a known unit")
                        .help(format!(
                            "known units: {}; combine them with `*`, `/` and `^`, e.g. `N*m/rad`",
                            units::known_units()
                        )),
                );
                None
            }
        }
    }

    /// A quantity in a context, scaled to SI; constant expressions are folded to a number.
    pub fn quantity(&mut self, q: &ast::Quantity, ctx: Ctx) -> Option<Expr> {
        let f = self.unit(&q.unit);
        let e = self.expr(&q.expr, ctx)?;
        let f = f?;
        // A constant (`-90 deg`, `2*pi`) becomes one number in SI.
        if is_constant(&e) {
            let v = eval(&e, &[]).map(|v| v * f);
            return self.finite(v, q.expr.span, "this value").map(Expr::Num);
        }
        Some(scale(e, f))
    }

    fn run(&mut self, file: &File) -> Option<Model> {
        let (name, title) = self.header(file);
        // Declarations in the shared namespace, in file order by kind.
        let params: Vec<(&Ident, &ast::Quantity, &Option<String>)> = file
            .stmts
            .iter()
            .filter_map(|s| match s {
                Stmt::Param(n, q, d) => Some((n, q, d)),
                _ => None,
            })
            .collect();
        let inputs: Vec<(&Ident, &ast::Quantity, &Option<String>)> = file
            .stmts
            .iter()
            .filter_map(|s| match s {
                Stmt::Input(n, q, d) => Some((n, q, d)),
                _ => None,
            })
            .collect();
        for (n, _, _) in &params {
            self.declare(n, "a parameter");
        }
        for (n, _, _) in &inputs {
            self.declare(n, "an input");
        }
        let signals = signals::declare(self, file, inputs.len());
        let order = self.param_order(&params);
        for (ir_i, &file_i) in order.iter().enumerate() {
            self.syms
                .insert(params[file_i].0.name.clone(), Sym::Param(ir_i));
        }
        for (i, (n, _, _)) in inputs.iter().enumerate() {
            self.syms.insert(n.name.clone(), Sym::Input(i));
        }
        // Bodies, coordinates and constraints.
        let body_asts: Vec<&ast::BodyAst> = file
            .stmts
            .iter()
            .filter_map(|s| match s {
                Stmt::Body(b) => Some(b),
                _ => None,
            })
            .collect();
        let tree = tree::tree(self, &body_asts);
        let mut coords = coords::coordinates(self, &tree);
        let constraints: Vec<(&Ident, &ast::Expr)> = file
            .stmts
            .iter()
            .filter_map(|s| match s {
                Stmt::Constraint(n, e) => Some((n, e)),
                _ => None,
            })
            .collect();
        coords::mark_constraints(self, &mut coords, &constraints);
        let speeds = coords::assign_speeds(self, &mut coords);

        // Parameter values and expressions, in dependency order.
        let mut ir_params = Vec::new();
        for &fi in &order {
            let (n, q, doc) = params[fi];
            let e = self.quantity(q, Ctx::params("a parameter"));
            let (value, expr) = match e {
                Some(e) if self.param_cycle => (eval(&e, &self.values).unwrap_or(0.0), None),
                Some(e) => {
                    let v = self.finite(eval(&e, &self.values), q.expr.span, "this parameter");
                    (
                        v.unwrap_or(0.0),
                        if is_constant(&e) { None } else { Some(e) },
                    )
                }
                None => (0.0, None),
            };
            let file_value = match (&expr, self.overrides.is_empty()) {
                (Some(e), false) => eval(e, &self.file_values).unwrap_or(value),
                _ => value,
            };
            self.file_values.push(file_value);
            let value = self.overrides.get(&n.name).copied().unwrap_or(value);
            self.values.push(value);
            ir_params.push(ir::Param {
                name: n.name.clone(),
                value,
                expr,
                unit: q.unit.as_ref().map(|u| u.0.clone()),
                doc: doc.clone(),
            });
        }
        let mut ir_inputs = Vec::new();
        for (n, q, doc) in &inputs {
            let f = self.unit(&q.unit).unwrap_or(1.0);
            let v = self.number(&q.expr, "an input value").unwrap_or(0.0);
            ir_inputs.push(ir::Input {
                name: n.name.clone(),
                value: v * f,
                unit: q.unit.as_ref().map(|u| u.0.clone()),
                doc: (*doc).clone(),
                signal: None,
            });
        }
        let ir_signals = signals::lower(&signals, &mut ir_inputs);
        let (gravity, gravity_expr) = self.gravity(file);
        let ir_bodies = bodies::lower_bodies(self, &tree, &coords);
        let ir_coords = coords::lower_coords(self, &mut coords, &constraints);
        let mut ir_speeds = speeds;
        let mut ir_coords = ir_coords;
        for (i, v) in self.inits(file, &tree, &coords, &mut ir_speeds) {
            ir_coords[i].init = v;
        }
        let forces = self.forces(file);
        let outputs = self.outputs(file);
        Some(Model {
            name,
            title,
            gravity,
            gravity_expr,
            params: ir_params,
            inputs: ir_inputs,
            signals: ir_signals,
            bodies: ir_bodies,
            coords: ir_coords,
            speeds: ir_speeds,
            forces,
            outputs,
        })
    }

    fn header(&mut self, file: &File) -> (String, Option<String>) {
        let mut found: Option<(&Ident, &Option<String>)> = None;
        for s in &file.stmts {
            if let Stmt::Model(n, t) = s {
                if let Some((first, _)) = found {
                    self.errs.push(
                        Diagnostic::new("a second `model` line", n.span)
                            .label("the model is already named")
                            .secondary(first.span, "first named here")
                            .help("a file holds one model: remove one `model` line"),
                    );
                } else {
                    found = Some((n, t));
                }
            }
        }
        match found {
            Some((n, t)) => (n.name.clone(), t.clone()),
            None => {
                self.errs.push(
                    Diagnostic::new("the file has no `model NAME` line", Span::new(0, 0))
                        .label("expected `model NAME \"title\"` at the top")
                        .help("start the file with e.g. `model pendulum \"a simple pendulum\"`"),
                );
                (String::new(), None)
            }
        }
    }

    /// Orders parameters so that each comes after those its expression uses; reports cycles.
    fn param_order(&mut self, params: &[(&Ident, &ast::Quantity, &Option<String>)]) -> Vec<usize> {
        let index: HashMap<&str, usize> = params
            .iter()
            .enumerate()
            .map(|(i, p)| (p.0.name.as_str(), i))
            .collect();
        let deps: Vec<Vec<(usize, Span)>> = params
            .iter()
            .map(|p| {
                let mut v = Vec::new();
                names_in(&p.1.expr, &mut |n, s| {
                    if let Some(&j) = index.get(n) {
                        v.push((j, s));
                    }
                });
                v
            })
            .collect();
        // 0 = unvisited, 1 = on the stack, 2 = done.
        let mut state = vec![0u8; params.len()];
        let mut order = Vec::new();
        for root in 0..params.len() {
            if state[root] != 0 {
                continue;
            }
            // Iterative depth-first search: (node, next dependency to look at).
            let mut stack = vec![(root, 0usize)];
            state[root] = 1;
            while let Some(&mut (node, ref mut k)) = stack.last_mut() {
                if let Some(&(dep, span)) = deps[node].get(*k) {
                    *k += 1;
                    match state[dep] {
                        0 => {
                            state[dep] = 1;
                            stack.push((dep, 0));
                        }
                        1 => {
                            self.param_cycle = true;
                            let names: Vec<&str> = stack
                                .iter()
                                .skip_while(|(n, _)| *n != dep)
                                .map(|(n, _)| params[*n].0.name.as_str())
                                .collect();
                            self.errs.push(
                                Diagnostic::new(
                                    format!("parameters depend on each other in a cycle: {} -> {}", names.join(" -> "), params[dep].0.name),
                                    span,
                                )
                                .label(format!("`{}` is used here", params[dep].0.name))
                                .secondary(params[dep].0.span, "defined here")
                                .help("a derived parameter must be computable from parameters defined without it"),
                            );
                        }
                        _ => {}
                    }
                } else {
                    state[node] = 2;
                    order.push(node);
                    stack.pop();
                }
            }
        }
        order
    }

    /// The gravity vector at the default parameters, and as expressions when it uses
    /// parameters.
    fn gravity(&mut self, file: &File) -> ([f64; 3], Option<ir::Vec3>) {
        let mut g = ([0.0, 0.0, -9.81], None);
        let mut seen: Option<Span> = None;
        for s in &file.stmts {
            let span = match s {
                Stmt::GravityOff(sp) => *sp,
                Stmt::Gravity(_, _, sp) => *sp,
                _ => continue,
            };
            if let Some(first) = seen {
                self.errs.push(
                    Diagnostic::new("gravity given twice", span)
                        .label("second `gravity` line")
                        .secondary(first, "first given here")
                        .help("keep one `gravity` line"),
                );
                continue;
            }
            seen = Some(span);
            match s {
                Stmt::GravityOff(_) => g = ([0.0; 3], None),
                Stmt::Gravity(q, axis, _) => {
                    let e = self.quantity(q, Ctx::params("the gravity magnitude"));
                    let a = bodies::axis(self, axis);
                    let (Some(e), Some(a)) = (e, a) else { continue };
                    let v = eval(&e, &self.values);
                    let Some(m) = self.finite(v, q.expr.span, "the gravity magnitude") else {
                        continue;
                    };
                    let value = [m * a[0], m * a[1], m * a[2]];
                    let exprs = (!matches!(e, Expr::Num(_))).then(|| {
                        a.map(|c| match c {
                            0.0 => Expr::zero(),
                            1.0 => e.clone(),
                            -1.0 => Expr::Neg(Box::new(e.clone())),
                            c => Expr::Mul(Box::new(e.clone()), Box::new(Expr::Num(c))),
                        })
                    });
                    g = (value, exprs);
                }
                _ => {}
            }
        }
        g
    }

    fn inits(
        &mut self,
        file: &File,
        tree: &Tree,
        coords: &[CoordInfo],
        speeds: &mut [ir::Speed],
    ) -> Vec<(usize, f64)> {
        let mut all: Vec<&ast::InitAst> = file
            .stmts
            .iter()
            .filter_map(|s| match s {
                Stmt::Init(i) => Some(i),
                _ => None,
            })
            .collect();
        all.extend(tree.inits());
        let mut seen: HashMap<String, Span> = HashMap::new();
        let mut coord_inits: Vec<(usize, f64)> = Vec::new();
        for init in all {
            let n = &init.name;
            if let Some(&first) = seen.get(&n.name) {
                self.errs.push(
                    Diagnostic::new(format!("`{}` has two initial values", n.name), n.span)
                        .label("second `init`")
                        .secondary(first, "first `init` here")
                        .help("keep one `init` per coordinate or speed"),
                );
                continue;
            }
            seen.insert(n.name.clone(), n.span);
            let target = self.syms.get(&n.name).copied();
            let f = self.unit(&init.value.unit).unwrap_or(1.0);
            let Some(v) = self.number(&init.value.expr, "an initial value") else {
                continue;
            };
            match target {
                Some(Sym::Coord(i)) => match coords[i].state {
                    CoordState::Free => coord_inits.push((i, v * f)),
                    _ => self.errs.push(
                        Diagnostic::new(
                            format!("`{}` is not a free coordinate and cannot take `init`", n.name),
                            n.span,
                        )
                        .label("driven or constrained")
                        .help("a driven or constrained coordinate follows from its expression; remove this `init`"),
                    ),
                },
                Some(Sym::Speed(i)) => speeds[i].init = v * f,
                Some(Sym::NoSpeed) => self.errs.push(
                    Diagnostic::new(format!("`{}` is the speed of a coordinate that is not free", n.name), n.span)
                        .label("this speed does not exist")
                        .help("driven and constrained coordinates have no generalized speed"),
                ),
                _ => self.errs.push(
                    Diagnostic::new(format!("`init` of `{}`, which is not a coordinate or speed", n.name), n.span)
                        .label("not a coordinate or speed")
                        .help(resolve::suggest_or(
                            &n.name,
                            coords.iter().map(|c| c.name.as_str()),
                            "`init` sets the initial value of a joint coordinate or generalized speed; parameters are set with `param`",
                        )),
                ),
            }
        }
        coord_inits
    }

    fn forces(&mut self, file: &File) -> Vec<ir::Force> {
        let mut out = Vec::new();
        let mut seen: HashMap<String, Span> = HashMap::new();
        for s in &file.stmts {
            let Stmt::Force(f) = s else { continue };
            if let Some(&first) = seen.get(&f.name.name) {
                self.errs.push(
                    Diagnostic::new(
                        format!("force `{}` is defined twice", f.name.name),
                        f.name.span,
                    )
                    .label("second definition")
                    .secondary(first, "first defined here")
                    .help("forces and moments need distinct names"),
                );
            }
            seen.insert(f.name.name.clone(), f.name.span);
            if let Some(kind) = forces::lower_force(self, &f.kind) {
                out.push(ir::Force {
                    name: f.name.name.clone(),
                    kind,
                });
            }
        }
        out
    }

    fn outputs(&mut self, file: &File) -> Vec<ir::Output> {
        let mut out = Vec::new();
        let mut seen: HashMap<String, Span> = HashMap::new();
        for s in &file.stmts {
            let Stmt::Output(n, e) = s else { continue };
            if let Some(&first) = seen.get(&n.name) {
                self.errs.push(
                    Diagnostic::new(format!("output `{}` is defined twice", n.name), n.span)
                        .label("second definition")
                        .secondary(first, "first defined here")
                        .help("outputs need distinct names"),
                );
            }
            seen.insert(n.name.clone(), n.span);
            if let Some(expr) = self.expr(e, Ctx::OUTPUT) {
                out.push(ir::Output {
                    name: n.name.clone(),
                    expr,
                });
            }
        }
        out
    }
}

/// Calls `f` on every plain name in an expression, with its span.
pub fn names_in(e: &ast::Expr, f: &mut dyn FnMut(&str, Span)) {
    match &e.kind {
        ast::ExprKind::Num(_) | ast::ExprKind::Kin { .. } => {}
        ast::ExprKind::Name(n) => f(n, e.span),
        ast::ExprKind::Neg(a) => names_in(a, f),
        ast::ExprKind::Bin(_, a, b) => {
            names_in(a, f);
            names_in(b, f);
        }
        ast::ExprKind::Call(_, args) => args.iter().for_each(|a| names_in(a, f)),
        ast::ExprKind::If(c) => {
            for a in [&c.lhs, &c.rhs, &c.then, &c.otherwise] {
                names_in(a, f);
            }
        }
    }
}
