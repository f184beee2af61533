//! Joint coordinates: their names and speeds, and `driven` joints. Which coordinates are
//! free (and so get speeds) depends on the constraints too (see the `constraints` pass).

use super::Lowerer;
use super::constraints::{self, Constraint};
use super::resolve::{Ctx, Sym};
use super::tree::{BodyInfo, Tree};
use crate::ast::{self, Ident, JointAst, JointKindAst};
use crate::diag::{Diagnostic, Span};
use crate::ir::{self, Expr};

/// Whether a coordinate is a degree of freedom.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CoordState {
    /// Free (gets a speed).
    Free,
    /// Prescribed by `driven`.
    Driven,
    /// Dependent through `constraint`.
    Dependent,
}

/// A name as written, or a default one (without a span).
pub struct NameAt {
    /// The name.
    pub name: String,
    /// Where it is written, if it is.
    pub span: Option<Span>,
}

/// A coordinate while lowering.
pub struct CoordInfo<'a> {
    /// Its name.
    pub name: String,
    /// Where it is named (or the joint kind, for default names).
    pub span: Span,
    /// IR index of the owning body.
    pub body: usize,
    /// Free, driven or dependent.
    pub state: CoordState,
    /// The `driven` expression.
    driven: Option<&'a ast::Expr>,
    /// Index of the constraint that makes it dependent.
    pub(super) constraint: Option<usize>,
    /// Its speed's name (empty when a coordinate's default speed name is not to be
    /// declared).
    speed_name: NameAt,
    /// Owned by a free joint.
    pub(super) free_joint: bool,
    /// The speed index once assigned.
    speed: Option<usize>,
}

/// The suffixes of a free joint's default coordinate names, `BODY_x` … `BODY_roll`.
const FREE_SUFFIX: [&str; 6] = ["x", "y", "z", "yaw", "pitch", "roll"];
/// The suffixes of a free joint's default speed names, `BODY_vx` … `BODY_wz`.
const FREE_SPEEDS: [&str; 6] = ["vx", "vy", "vz", "wx", "wy", "wz"];
/// The suffixes of a spherical joint's default coordinate names, `BODY_yaw` … `BODY_roll`.
const SPHERICAL_SUFFIX: [&str; 3] = ["yaw", "pitch", "roll"];
/// The suffixes of a spherical joint's default speed names, `BODY_wx` … `BODY_wz`.
const SPHERICAL_SPEEDS: [&str; 3] = ["wx", "wy", "wz"];

/// The suffixes of a quaternion free joint's default coordinate names, `BODY_x` … `BODY_e3`
/// (`e0` the quaternion's scalar part).
const QUATERNION_SUFFIX: [&str; 7] = ["x", "y", "z", "e0", "e1", "e2", "e3"];
/// The suffixes of a quaternion free joint's default speed names, `BODY_vx` … `BODY_wz`,
/// then `BODY_enorm`, the quaternion's norm rate (held at zero).
const QUATERNION_SPEEDS: [&str; 7] = ["vx", "vy", "vz", "wx", "wy", "wz", "enorm"];

/// The coordinates' and speeds' default suffixes of a joint with several coordinates.
fn multi_dof_suffixes(
    kind: &JointKindAst,
) -> Option<(&'static [&'static str], &'static [&'static str])> {
    match kind {
        JointKindAst::Free => Some((&FREE_SUFFIX, &FREE_SPEEDS)),
        JointKindAst::Spherical => Some((&SPHERICAL_SUFFIX, &SPHERICAL_SPEEDS)),
        JointKindAst::FreeQuaternion => Some((&QUATERNION_SUFFIX, &QUATERNION_SPEEDS)),
        _ => None,
    }
}

/// Reports a clause (`coord`, `speeds`, `driven`, …) that the joint does not take.
fn clause_error(lw: &mut Lowerer, span: Span, msg: String, help: &str) {
    lw.errs.push(
        Diagnostic::new(msg, span)
            .label("not valid for this joint")
            .help(help),
    );
}

/// Creates the coordinates of every joint, in body order, and declares their names.
pub fn coordinates<'a>(lw: &mut Lowerer, tree: &Tree<'a>) -> Vec<CoordInfo<'a>> {
    let mut out = Vec::new();
    for (bi, b) in tree.bodies.iter().enumerate() {
        let Some(j) = b.joint else {
            if let Some(s) = b.speed {
                clause_error(
                    lw,
                    s.span,
                    "`speed` on a body without a joint".into(),
                    "a body without `joint` is fixed to its parent and has no speed",
                );
            }
            continue;
        };
        check_clauses(lw, b, j);
        match j.kind {
            JointKindAst::Fixed => {}
            JointKindAst::Free | JointKindAst::Spherical | JointKindAst::FreeQuaternion => {
                out.extend(multi_dof_coords(lw, bi, b, j))
            }
            _ => out.push(one_dof_coord(lw, bi, b, j)),
        }
    }
    declare(lw, &mut out);
    out
}

/// Reports the clauses of a joint that its kind does not take: `coords`/`speeds` on any
/// but a free joint, `coord`, `speed` and `driven` on a free or fixed joint.
fn check_clauses(lw: &mut Lowerer, b: &BodyInfo, j: &JointAst) {
    let one_dof = !matches!(
        j.kind,
        JointKindAst::Free
            | JointKindAst::Spherical
            | JointKindAst::FreeQuaternion
            | JointKindAst::Fixed
    );
    if multi_dof_suffixes(&j.kind).is_none() {
        for (what, list) in [("coords", &j.coords), ("speeds", &j.speeds)] {
            if let Some((_, span)) = list {
                clause_error(
                    lw,
                    *span,
                    format!("`{what}` is only for `free` and `spherical` joints"),
                    "a one-coordinate joint takes `coord NAME` and `speed NAME`",
                );
            }
        }
    }
    if !one_dof {
        check_multi_dof_clauses(lw, b, j);
    }
    if matches!(j.kind, JointKindAst::Fixed)
        && let Some((_, span)) = &j.coords
    {
        clause_error(
            lw,
            *span,
            "`coords` on a `fixed` joint".into(),
            "a fixed joint has no coordinates",
        );
    }
}

/// Reports `coord`, `speed` and `driven` on a free, spherical or fixed joint.
fn check_multi_dof_clauses(lw: &mut Lowerer, b: &BodyInfo, j: &JointAst) {
    let kind = match j.kind {
        JointKindAst::Free => "free",
        JointKindAst::Spherical => "spherical",
        JointKindAst::FreeQuaternion => "free quaternion",
        _ => "fixed",
    };
    if let Some(c) = &j.coord {
        clause_error(
            lw,
            c.span,
            format!("`coord` on a `{kind}` joint"),
            "a free joint names its six coordinates with `coords (x, y, z, yaw, pitch, roll)`, a spherical joint its three with `coords (yaw, pitch, roll)`; a fixed joint has none",
        );
    }
    if let Some(s) = j.speed.as_ref().or(b.speed) {
        clause_error(
            lw,
            s.span,
            format!("`speed` on a `{kind}` joint"),
            "a free joint names its six speeds with `speeds (vx, vy, vz, wx, wy, wz)`, a spherical joint its three with `speeds (wx, wy, wz)`; a fixed joint has none",
        );
    }
    if let Some(d) = &j.driven {
        clause_error(
            lw,
            d.span,
            format!("`driven` on a `{kind}` joint"),
            "only one-coordinate joints (revolute, prismatic, feather, flap, lag) can be driven",
        );
    }
}

/// The coordinate of a one-coordinate joint of body `bi`: its name (`BODY_q` by
/// default), its speed's name (`u_COORD` by default), and whether it is driven.
fn one_dof_coord<'a>(
    lw: &mut Lowerer,
    bi: usize,
    b: &BodyInfo<'a>,
    j: &'a JointAst,
) -> CoordInfo<'a> {
    if let (Some(a), Some(b2)) = (&j.speed, b.speed) {
        lw.errs.push(
            Diagnostic::new("the speed is named twice", b2.span)
                .label("second name")
                .secondary(a.span, "named in the joint line")
                .help("name the speed once, either in the joint line or as `speed NAME`"),
        );
    }
    let (name, span) = match &j.coord {
        Some(c) => (c.name.clone(), c.span),
        None => (format!("{}_q", b.ast.name.name), j.kind_span),
    };
    let speed_name = match j.speed.as_ref().or(b.speed) {
        Some(s) => NameAt {
            name: s.name.clone(),
            span: Some(s.span),
        },
        None => NameAt {
            name: format!("u_{name}"),
            span: None,
        },
    };
    CoordInfo {
        name,
        span,
        body: bi,
        state: if j.driven.is_some() {
            CoordState::Driven
        } else {
            CoordState::Free
        },
        driven: j.driven.as_ref(),
        constraint: None,
        speed_name,
        free_joint: false,
        speed: None,
    }
}

/// The coordinates of a free (six) or spherical (three) joint of body `bi`, with their
/// speeds.
fn multi_dof_coords<'a>(
    lw: &mut Lowerer,
    bi: usize,
    b: &BodyInfo<'a>,
    j: &JointAst,
) -> Vec<CoordInfo<'a>> {
    let bname = &b.ast.name.name;
    let Some((coords, rates)) = multi_dof_suffixes(&j.kind) else {
        return Vec::new();
    };
    let kind = match j.kind {
        JointKindAst::Free => "free",
        JointKindAst::FreeQuaternion => "free quaternion",
        _ => "spherical",
    };
    let names = listed(lw, &j.coords, ("coords", kind), bname, coords);
    let speeds = listed(lw, &j.speeds, ("speeds", kind), bname, rates);
    names
        .into_iter()
        .zip(speeds)
        .map(|(n, s)| CoordInfo {
            name: n.name,
            span: n.span.unwrap_or(j.kind_span),
            body: bi,
            state: CoordState::Free,
            driven: None,
            constraint: None,
            speed_name: s,
            free_joint: true,
            speed: None,
        })
        .collect()
}

/// Declares the coordinates' names and enters them in the symbol table.
fn declare(lw: &mut Lowerer, coords: &mut [CoordInfo]) {
    for (i, c) in coords.iter_mut().enumerate() {
        let id = Ident {
            name: c.name.clone(),
            span: c.span,
        };
        if !lw.declare(&id, "a coordinate") && c.speed_name.span.is_none() {
            // Its default speed name would only repeat the same complaint.
            c.speed_name.name.clear();
        }
        lw.syms.entry(c.name.clone()).or_insert(Sym::Coord(i));
    }
}

/// The names of a `coords (..)`/`speeds (..)` list (`what`, of a `kind` joint), as many
/// as `suffix` has, or the defaults `BODY_suffix`.
fn listed(
    lw: &mut Lowerer,
    list: &Option<(Vec<Ident>, Span)>,
    (what, kind): (&str, &str),
    body: &str,
    suffix: &[&str],
) -> Vec<NameAt> {
    let defaults = || {
        suffix
            .iter()
            .map(|s| NameAt {
                name: format!("{body}_{s}"),
                span: None,
            })
            .collect()
    };
    match list {
        Some((names, _)) if names.len() == suffix.len() => names
            .iter()
            .map(|n| NameAt {
                name: n.name.clone(),
                span: Some(n.span),
            })
            .collect(),
        Some((names, span)) => {
            lw.errs.push(
                Diagnostic::new(
                    format!(
                        "a {kind} joint needs {} {what}, found {}",
                        suffix.len(),
                        names.len()
                    ),
                    *span,
                )
                .label("wrong number of names")
                .help(format!(
                    "list {} names: {}",
                    suffix.len(),
                    suffix.join(", ")
                )),
            );
            defaults()
        }
        None => defaults(),
    }
}

/// Gives every free coordinate its speed (in coordinate order) and declares the speed names.
pub fn assign_speeds(lw: &mut Lowerer, coords: &mut [CoordInfo]) -> Vec<ir::Speed> {
    let mut speeds = Vec::new();
    for (i, c) in coords.iter_mut().enumerate() {
        let NameAt { name, span } = &c.speed_name;
        if c.state == CoordState::Free {
            if !name.is_empty() {
                lw.declare(
                    &Ident {
                        name: name.clone(),
                        span: span.unwrap_or(c.span),
                    },
                    "a speed",
                );
                lw.syms
                    .entry(name.clone())
                    .or_insert(Sym::Speed(speeds.len()));
            }
            c.speed = Some(speeds.len());
            speeds.push(ir::Speed {
                name: name.clone(),
                coord: i,
                init: 0.0,
                init_expr: None,
                definition: None,
            });
        } else if let Some(s) = span {
            let why = if c.state == CoordState::Driven {
                "driven"
            } else {
                "constrained"
            };
            lw.errs.push(
                Diagnostic::new(
                    format!("`{}` is {why}, so it has no speed to name", c.name),
                    *s,
                )
                .label("this speed would not exist")
                .help("remove the `speed` name: only free coordinates have generalized speeds"),
            );
            lw.syms.entry(name.clone()).or_insert(Sym::NoSpeed);
        }
    }
    speeds
}

/// The IR coordinates, with driven and (substituted) dependent expressions.
pub fn lower_coords(
    lw: &mut Lowerer,
    coords: &mut [CoordInfo],
    cons: &[Constraint],
) -> Vec<ir::Coord> {
    let mut done = constraints::dependent_exprs(lw, coords, cons);
    let mut out = Vec::new();
    for (i, c) in coords.iter().enumerate() {
        let kind = match c.state {
            CoordState::Free => ir::CoordKind::Free {
                speed: c.speed.unwrap_or(0),
            },
            CoordState::Driven => ir::CoordKind::Driven(
                c.driven
                    .and_then(|d| lw.expr(d, Ctx::DRIVEN))
                    .unwrap_or(Expr::zero()),
            ),
            CoordState::Dependent => {
                ir::CoordKind::Dependent(done[i].take().unwrap_or(Expr::zero()))
            }
        };
        out.push(ir::Coord {
            name: c.name.clone(),
            body: c.body,
            kind,
            init: 0.0,
            init_expr: None,
        });
    }
    out
}
