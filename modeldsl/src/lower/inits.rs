//! `init NAME = VALUE`: initial values of free coordinates and of speeds, given at the
//! top level or inside a body block.

use super::coords::{CoordInfo, CoordState};
use super::resolve::{Ctx, Sym};
use super::suggest::suggest_or;
use super::tree::Tree;
use super::{Lowerer, statements};
use crate::ast::{File, Ident, InitAst, Stmt};
use crate::diag::{Diagnostic, Span};
use crate::eval::{is_constant, scale};
use crate::ir;
use std::collections::HashMap;

/// The initial value of a coordinate.
pub struct CoordInit {
    /// The coordinate's IR index.
    pub coord: usize,
    /// Its initial value (SI).
    pub value: f64,
    /// The expression of that value (SI) when it uses parameters.
    pub expr: Option<ir::Expr>,
}

/// Checks every `init` (the top-level ones first, then those in body blocks), sets the
/// speeds' initial values in `speeds` and returns those of the coordinates.
pub fn inits(
    lw: &mut Lowerer,
    file: &File,
    tree: &Tree,
    coords: &[CoordInfo],
    speeds: &mut [ir::Speed],
    dependent: &[usize],
) -> Vec<CoordInit> {
    let mut all: Vec<&InitAst> = statements(file, |s| match s {
        Stmt::Init(i) => Some(i),
        _ => None,
    });
    all.extend(tree.inits());
    let mut seen: HashMap<String, Span> = HashMap::new();
    let mut coord_inits = Vec::new();
    for init in all {
        let n = &init.name;
        if let Some(&first) = seen.get(&n.name) {
            lw.errs.push(
                Diagnostic::new(format!("`{}` has two initial values", n.name), n.span)
                    .label("second `init`")
                    .secondary(first, "first `init` here")
                    .help("keep one `init` per coordinate or speed"),
            );
            continue;
        }
        seen.insert(n.name.clone(), n.span);
        coord_inits.extend(init_one(lw, init, coords, speeds, dependent));
    }
    coord_inits
}

/// One `init`: a coordinate's initial value is returned, a speed's is set in `speeds`,
/// and an `init` of anything else is reported.
fn init_one(
    lw: &mut Lowerer,
    init: &InitAst,
    coords: &[CoordInfo],
    speeds: &mut [ir::Speed],
    dependent: &[usize],
) -> Option<CoordInit> {
    let n = &init.name;
    let target = lw.syms.get(&n.name).copied();
    let f = lw.unit(&init.value.unit).unwrap_or(1.0);
    let v = lw.number(&init.value.expr, "an initial value")?;
    // An expression of parameters is kept, so that the value follows them at run time.
    let expr = lw
        .expr(&init.value.expr, Ctx::params("an initial value"))
        .filter(|e| !is_constant(e))
        .map(|e| scale(e, f));
    match target {
        Some(Sym::Coord(i)) => match coords[i].state {
            CoordState::Free => {
                return Some(CoordInit {
                    coord: i,
                    value: v * f,
                    expr,
                });
            }
            _ => lw.errs.push(
                Diagnostic::new(
                    format!("`{}` is not a free coordinate and cannot take `init`", n.name),
                    n.span,
                )
                .label("driven or constrained")
                .help("a driven or constrained coordinate follows from its expression; remove this `init`"),
            ),
        },
        Some(Sym::Speed(i)) if dependent.contains(&i) => lw.errs.push(
            Diagnostic::new(format!("`{}` is dependent and cannot take `init`", n.name), n.span)
                .label("eliminated by a speed constraint")
                .help("its initial value follows from the constraint at the initial state; remove this `init`"),
        ),
        Some(Sym::Speed(i)) => {
            speeds[i].init = v * f;
            speeds[i].init_expr = expr;
        }
        Some(Sym::NoSpeed) => lw.errs.push(
            Diagnostic::new(format!("`{}` is the speed of a coordinate that is not free", n.name), n.span)
                .label("this speed does not exist")
                .help("driven and constrained coordinates have no generalized speed"),
        ),
        _ => lw.errs.push(not_a_target(n, coords)),
    }
    None
}

/// The error for an `init` of a name that is neither a coordinate nor a speed.
fn not_a_target(n: &Ident, coords: &[CoordInfo]) -> Diagnostic {
    Diagnostic::new(
        format!("`init` of `{}`, which is not a coordinate or speed", n.name),
        n.span,
    )
    .label("not a coordinate or speed")
    .help(suggest_or(
        &n.name,
        coords.iter().map(|c| c.name.as_str()),
        "`init` sets the initial value of a joint coordinate or generalized speed; parameters are set with `param`",
    ))
}
