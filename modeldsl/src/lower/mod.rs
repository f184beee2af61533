//! Semantic checks and lowering: the syntax tree to the model IR.
//!
//! Order of work: declarations (names, duplicates, reserved words), the parameter
//! dependency order, the body tree, the coordinates and constraints (which fixes the
//! speeds), and then every expression is resolved in its context.
//!
//! This module holds the shared state of a run ([`Lowerer`]) and drives the passes, one
//! per file: [`header`] (the `model` line and gravity), [`params`] (parameters and
//! inputs), [`signals`], [`tree`] (the body tree), [`coords`] (joint coordinates and
//! speeds), [`constraints`], [`bodies`], [`rolling`] (rolling wheels, their contact
//! points and constraints), [`configuration_constraints`], [`speed_constraints`],
//! [`speed_definitions`] (chosen generalized speeds), [`inits`], [`forces`] and [`outputs`] (and [`joint_loads`], which refuses a joint
//! load a constraint's force would falsify);
//! [`resolve`] resolves the names of an expression in its context, and [`suggest`] finds
//! the "did you mean" of a misspelt name.

mod bodies;
mod configuration_constraints;
mod constraints;
mod coords;
mod forces;
mod header;
mod inits;
mod joint_loads;
mod outputs;
mod params;
mod resolve;
mod rolling;
mod signals;
mod speed_constraints;
mod speed_definitions;
mod suggest;
mod tree;

use crate::ast::{self, File, Ident, Stmt};
use crate::diag::{Diagnostic, Span};
use crate::eval::{eval, is_constant, scale};
use crate::ir::{Expr, Model};
use crate::units;
use resolve::{Ctx, RESERVED, Scope, Sym};
use std::collections::HashMap;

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
    /// The rolling wheels: IR body index to index into [`Model::wheels`].
    pub wheels: HashMap<usize, usize>,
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
            wheels: &self.wheels,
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
            Err(e) => {
                self.errs.push(
                    Diagnostic::new(e.to_string(), *span)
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

    /// Runs the passes in order and assembles the model. The order is that of the
    /// diagnostics among themselves (they are sorted by position afterwards, stably).
    fn run(&mut self, file: &File) -> Option<Model> {
        let header = header::model_line(self, file);
        let decls = params::Declarations::of(file);
        let declared = params::declare(self, file, &decls);
        let tree = tree::tree(self, &statements(file, body_stmt));
        let mut coords = coords::coordinates(self, &tree);
        let constraints = constraints::of(file);
        constraints::mark_constraints(self, &mut coords, &constraints);
        let mut speeds = coords::assign_speeds(self, &mut coords);
        let params = params::lower_params(self, &decls.params, &declared.order);
        let mut inputs = params::lower_inputs(self, &decls.inputs);
        let signals = signals::lower(&declared.signals, &mut inputs);
        let gravity = header::gravity(self, file);
        let bodies = bodies::lower_bodies(self, &tree, &coords);
        let mut ir_coords = coords::lower_coords(self, &mut coords, &constraints);
        let (wheels, rolling) = rolling::declare(self, file, gravity.value);
        let mut configuration_constraints =
            configuration_constraints::lower_configuration_constraints(self, file, &speeds);
        let mut dependent: Vec<usize> = configuration_constraints
            .iter()
            .map(|c| c.dependent)
            .collect();
        let heights = rolling::height_constraints(self, &wheels, &rolling, &speeds, &dependent);
        dependent.extend(heights.iter().map(|c| c.dependent));
        configuration_constraints.extend(heights);
        let mut speed_constraints = speed_constraints::quaternion_norms(&bodies, &mut ir_coords);
        dependent.extend(speed_constraints.iter().map(|c| c.dependent));
        let slip = rolling::slip_constraints(self, &wheels, &rolling, &speeds, &dependent);
        dependent.extend(slip.iter().map(|c| c.dependent));
        speed_constraints.extend(slip);
        let explicit = speed_constraints::lower_speed_constraints(self, file, &speeds, &dependent);
        dependent.extend(explicit.iter().map(|c| c.dependent));
        speed_constraints.extend(explicit);
        speed_definitions::lower_speed_definitions(self, file, &mut speeds);
        for init in inits::inits(self, file, &tree, &coords, &mut speeds, &dependent) {
            ir_coords[init.coord].init = init.value;
            ir_coords[init.coord].init_expr = init.expr;
        }
        let forces = forces::lower_forces(self, file);
        let outputs = outputs::lower_outputs(self, file);
        let acting = joint_loads::Constraints {
            bodies: &bodies,
            speed: &speed_constraints,
            configuration: &configuration_constraints,
        };
        joint_loads::check(self, file, &outputs, &acting);
        Some(Model {
            name: header.name,
            title: header.title,
            gravity: gravity.value,
            gravity_expr: gravity.expr,
            params,
            inputs,
            signals,
            bodies,
            coords: ir_coords,
            speeds,
            forces,
            outputs,
            speed_constraints,
            configuration_constraints,
            wheels,
        })
    }
}

/// The statements of `file` that `pick` selects, in file order.
pub fn statements<'f, T>(file: &'f File, pick: impl Fn(&'f Stmt) -> Option<T>) -> Vec<T> {
    file.stmts.iter().filter_map(pick).collect()
}

/// A `body` block, for [`statements`].
fn body_stmt(s: &Stmt) -> Option<&ast::BodyAst> {
    match s {
        Stmt::Body(b) => Some(b),
        _ => None,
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
