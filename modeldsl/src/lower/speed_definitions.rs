//! `speed NAME = EXPR`: chosen generalized speeds. A definition replaces a joint's own
//! speed (the rate of its coordinate, or a free joint's velocity component) by a quantity
//! of the motion, linear in it: `speed w2 = angvel(link2).y in N` makes `w2` the lower
//! link's absolute angular rate. Which speeds the definitions together determine, and
//! whether they can be solved for the joints' rates, the derivation checks.

use super::Lowerer;
use super::resolve::{Ctx, Sym};
use super::speed_constraints::{Degree, degree};
use crate::ast::{Expr as AstExpr, File, Ident, Stmt};
use crate::diag::{Diagnostic, Span};
use crate::ir;
use std::collections::HashMap;

/// Where a speed definition may draw from: the motion through `vel` and `angvel` terms,
/// with coefficients in the configuration; never a speed, which is what it defines.
const SPEED_DEFINITION: Ctx = Ctx {
    what: "a speed definition",
    params: true,
    inputs: false,
    coords: true,
    speeds: false,
    time: true,
    kin: true,
    acc: false,
    signal_rates: false,
    allowed: "parameters, coordinates, `t`, and pos/vel/angvel terms (the motion is written with vel and angvel, not with speeds)",
};

/// Stores each `speed NAME = EXPR` of `file` in its speed's [`ir::Speed::definition`].
pub fn lower_speed_definitions(lw: &mut Lowerer, file: &File, speeds: &mut [ir::Speed]) {
    let mut seen: HashMap<usize, Span> = HashMap::new();
    for s in &file.stmts {
        let Stmt::SpeedDefinition(name, e) = s else {
            continue;
        };
        let Some(i) = defined_speed(lw, name, speeds) else {
            continue;
        };
        if let Some(&first) = seen.get(&i) {
            lw.errs.push(
                Diagnostic::new(format!("`{}` is defined twice", name.name), name.span)
                    .label("second definition")
                    .secondary(first, "first defined here")
                    .help("a speed has one definition"),
            );
            continue;
        }
        seen.insert(i, name.span);
        if let Some(expr) = definition(lw, e) {
            speeds[i].definition = Some(expr);
        }
    }
}

/// The index of the speed `name` names; `None` after reporting.
fn defined_speed(lw: &mut Lowerer, name: &Ident, speeds: &[ir::Speed]) -> Option<usize> {
    if let Some(Sym::Speed(i)) = lw.syms.get(&name.name) {
        return Some(*i);
    }
    let names: Vec<String> = speeds.iter().map(|s| format!("`{}`", s.name)).collect();
    let list = if names.is_empty() {
        "none".to_string()
    } else {
        names.join(", ")
    };
    lw.errs.push(
        Diagnostic::new(
            format!("`{}` is not a generalized speed", name.name),
            name.span,
        )
        .label("not a speed")
        .help(format!(
            "`speed NAME = EXPR` defines a speed a joint declares; the speeds are {list}"
        )),
    );
    None
}

/// The resolved definition `e`, checked to be linear in the motion; `None` after reporting.
fn definition(lw: &mut Lowerer, e: &AstExpr) -> Option<ir::Expr> {
    let expr = lw.expr(e, SPEED_DEFINITION)?;
    match degree(&expr) {
        Degree::Linear => Some(expr),
        Degree::Free => {
            lw.errs.push(
                Diagnostic::new("this speed definition uses no motion", e.span)
                    .label("no vel or angvel term here")
                    .help("a speed is a quantity of the motion, e.g. `speed w2 = angvel(link2).y in N`"),
            );
            None
        }
        Degree::Nonlinear => {
            lw.errs.push(
                Diagnostic::new("this speed definition is not linear in the motion", e.span)
                    .label("a vel or angvel term is squared, divides, or sits inside a function here")
                    .help("a speed is a sum of vel and angvel terms times factors of the configuration"),
            );
            None
        }
    }
}
