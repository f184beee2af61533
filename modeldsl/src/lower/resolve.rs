//! Name resolution for expressions: AST expressions to IR expressions, checking which
//! symbols each context may use.

use super::suggest::suggest_or;
use crate::ast::{self, BinOp, ExprKind, PointAst};
use crate::diag::{Diagnostic, Span};
use crate::ir::{Expr, Frame, Func, PointKind, PointRef, Quantity};
use std::collections::HashMap;

/// What a name in the shared namespace stands for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sym {
    /// A parameter, by its IR index.
    Param(usize),
    /// An input, by IR index.
    Input(usize),
    /// One of a signal's three slots, by its input's IR index, and which: 0 for the
    /// value, 1 for the rate, 2 for the acceleration.
    Signal(usize, u8),
    /// A coordinate, by IR index.
    Coord(usize),
    /// A generalized speed, by IR index.
    Speed(usize),
    /// A speed name declared for a coordinate that has no speed (driven or dependent).
    NoSpeed,
}

impl Sym {
    /// What the symbol is, for messages ("a parameter", …).
    fn what(self) -> &'static str {
        match self {
            Sym::Param(_) => "a parameter",
            Sym::Input(_) => "an input",
            Sym::Signal(..) => "a signal",
            Sym::Coord(_) => "a coordinate",
            Sym::Speed(_) | Sym::NoSpeed => "a generalized speed",
        }
    }
}

/// Names that no declaration may take.
pub const RESERVED: &[&str] = &[
    "t", "pi", "N", "in", "pos", "vel", "acc", "angvel", "angacc", "sin", "cos", "tan", "asin",
    "acos", "atan", "atan2", "sqrt", "exp", "ln", "abs",
];

/// Which symbols an expression may use, and how the context is named in messages.
#[derive(Clone, Copy, Debug)]
pub struct Ctx {
    /// Name of the context, e.g. "a driven expression".
    pub what: &'static str,
    /// Parameters allowed.
    pub params: bool,
    /// Inputs allowed.
    pub inputs: bool,
    /// Coordinates allowed.
    pub coords: bool,
    /// Speeds allowed.
    pub speeds: bool,
    /// Time `t` allowed.
    pub time: bool,
    /// `pos`, `vel`, `angvel` allowed.
    pub kin: bool,
    /// `acc`, `angacc` allowed.
    pub acc: bool,
    /// A signal's rate and acceleration allowed (all but driven expressions, whose
    /// derivatives would need the signal's third derivative).
    pub signal_rates: bool,
    /// What the context may use, for the help line.
    pub allowed: &'static str,
}

impl Ctx {
    /// Parameter expressions, body geometry, mass properties, init values.
    pub const fn params(what: &'static str) -> Ctx {
        Ctx {
            what,
            params: true,
            inputs: false,
            coords: false,
            speeds: false,
            time: false,
            kin: false,
            acc: false,
            signal_rates: true,
            allowed: "numbers, `pi` and parameters",
        }
    }
    /// Values fixed in the model's structure that the IR stores as plain numbers (gravity,
    /// axis directions): no parameters, since `--set` could not change them.
    pub const fn constant(what: &'static str) -> Ctx {
        Ctx {
            params: false,
            allowed: "numbers and `pi` (it is stored as a fixed number, so a parameter could not be overridden)",
            ..Ctx::params(what)
        }
    }
    /// `driven` expressions.
    pub const DRIVEN: Ctx = Ctx {
        inputs: true,
        time: true,
        signal_rates: false,
        allowed: "numbers, `pi`, parameters, inputs, signals and `t`",
        ..Ctx::params("a driven expression")
    };
    /// Spring, damper and line-force coefficients.
    pub const COEFF: Ctx = Ctx {
        what: "a spring, damper or length coefficient",
        signal_rates: true,
        ..Ctx::DRIVEN
    };
    /// The right side of a constraint.
    pub const CONSTRAINT: Ctx = Ctx {
        coords: true,
        time: true,
        allowed: "numbers, `pi`, parameters, other coordinates and `t`",
        ..Ctx::params("a constraint")
    };
    /// Force and moment vectors.
    pub const FORCE: Ctx = Ctx {
        what: "a force or moment vector",
        params: true,
        inputs: true,
        coords: true,
        speeds: true,
        time: true,
        kin: true,
        acc: false,
        signal_rates: true,
        allowed: "parameters, inputs, signals, coordinates, speeds, `t`, and pos/vel/angvel terms",
    };
    /// Outputs: everything.
    pub const OUTPUT: Ctx = Ctx {
        what: "an output",
        acc: true,
        allowed: "everything",
        ..Ctx::FORCE
    };
}

/// The names an expression can refer to.
pub struct Scope<'a> {
    /// Parameters, inputs, coordinates and speeds by name.
    pub syms: &'a HashMap<String, Sym>,
    /// Bodies by name (IR index).
    pub bodies: &'a HashMap<String, usize>,
    /// Named points of each body (IR body index → names in order).
    pub points: &'a [Vec<String>],
    /// The index of each named point in `points`, per body.
    pub point_index: &'a [HashMap<String, usize>],
    /// The rolling wheels: body index to wheel index (their `contact` points).
    pub wheels: &'a HashMap<usize, usize>,
}

impl Scope<'_> {
    /// Resolves a frame name: `N` or a body.
    pub fn frame(&self, id: &ast::Ident) -> Result<Frame, Diagnostic> {
        if id.name == "N" {
            return Ok(Frame::N);
        }
        match self.bodies.get(&id.name) {
            Some(&b) => Ok(Frame::Body(b)),
            None => Err(
                Diagnostic::new(format!("unknown frame `{}`", id.name), id.span)
                    .label("no body has this name")
                    .help(suggest_or(
                        &id.name,
                        self.bodies.keys().map(String::as_str).chain(["N"]),
                        "a frame is `N` or the name of a body",
                    )),
            ),
        }
    }

    /// Resolves a point: `N`, `body`, `body.cm` or `body.NAME`.
    pub fn point(&self, p: &PointAst) -> Result<PointRef, Diagnostic> {
        let frame = self.frame(&p.body).map_err(|d| Diagnostic {
            message: format!("point on a body that does not exist: `{}`", p.body.name),
            ..d
        })?;
        let Some(name) = &p.point else {
            return Ok(PointRef {
                frame,
                which: PointKind::Origin,
            });
        };
        let Frame::Body(b) = frame else {
            return Err(
                Diagnostic::new(format!("`N` has no point `{}`", name.name), name.span)
                    .label("unknown point")
                    .help("the only point of `N` is its origin, written `N`"),
            );
        };
        if name.name == "cm" {
            return Ok(PointRef {
                frame,
                which: PointKind::Cm,
            });
        }
        match self.point_index[b].get(&name.name).copied() {
            Some(i) => Ok(PointRef {
                frame,
                which: PointKind::Named(i),
            }),
            None if name.name == "contact" && self.wheels.contains_key(&b) => Ok(PointRef {
                frame,
                which: PointKind::Contact(self.wheels[&b]),
            }),
            None => {
                let known: Vec<&str> = self.points[b].iter().map(String::as_str).collect();
                Err(Diagnostic::new(
                    format!("body `{}` has no point `{}`", p.body.name, name.name),
                    name.span,
                )
                .label("unknown point")
                .help(if known.is_empty() {
                    format!(
                        "`{}` has only `{}` (joint origin) and `{}.cm`; declare others with `point NAME (x, y, z)`",
                        p.body.name, p.body.name, p.body.name
                    )
                } else {
                    format!(
                        "the points of `{}` are: cm, {}",
                        p.body.name,
                        known.join(", ")
                    )
                }))
            }
        }
    }

    /// Converts an expression, pushing a diagnostic for each misuse; `None` if any.
    pub fn expr(&self, e: &ast::Expr, ctx: Ctx, errs: &mut Vec<Diagnostic>) -> Option<Expr> {
        let n0 = errs.len();
        let out = self.conv(e, ctx, errs);
        if errs.len() > n0 { None } else { Some(out) }
    }

    /// Converts an expression, pushing a diagnostic for each misuse (a misused part
    /// becomes zero).
    fn conv(&self, e: &ast::Expr, ctx: Ctx, errs: &mut Vec<Diagnostic>) -> Expr {
        let b = |x: Expr| Box::new(x);
        match &e.kind {
            ExprKind::Num(v) => Expr::Num(*v),
            ExprKind::Neg(a) => Expr::Neg(b(self.conv(a, ctx, errs))),
            ExprKind::Bin(op, l, r) => {
                let (l, r) = (b(self.conv(l, ctx, errs)), b(self.conv(r, ctx, errs)));
                match op {
                    BinOp::Add => Expr::Add(l, r),
                    BinOp::Sub => Expr::Sub(l, r),
                    BinOp::Mul => Expr::Mul(l, r),
                    BinOp::Div => Expr::Div(l, r),
                    BinOp::Pow => Expr::Pow(l, r),
                }
            }
            ExprKind::Name(n) => self.name(n, e.span, ctx, errs),
            ExprKind::Call(f, args) => {
                let args: Vec<Expr> = args.iter().map(|a| self.conv(a, ctx, errs)).collect();
                let Some(func) = Func::from_name(&f.name) else {
                    let mut d = Diagnostic::new(format!("unknown function `{}`", f.name), f.span)
                        .label("not a function");
                    d = if self.syms.contains_key(&f.name) {
                        d.help(format!(
                            "`{}` is a value; write `*` to multiply, e.g. `{} * (..)`",
                            f.name, f.name
                        ))
                    } else {
                        d.help(suggest_or(
                            &f.name,
                            FUNCS.iter().copied(),
                            &format!("the functions are: {}", FUNCS.join(", ")),
                        ))
                    };
                    errs.push(d);
                    return Expr::zero();
                };
                if args.len() != func.arity() {
                    errs.push(
                        Diagnostic::new(
                            format!(
                                "`{}` takes {} argument{}, but {} {} given",
                                f.name,
                                func.arity(),
                                if func.arity() == 1 { "" } else { "s" },
                                args.len(),
                                if args.len() == 1 { "was" } else { "were" }
                            ),
                            e.span,
                        )
                        .label("wrong number of arguments")
                        .help(match func {
                            Func::Atan2 => "write `atan2(y, x)`".to_string(),
                            Func::Min | Func::Max => format!("write `{}(a, b)`", f.name),
                            _ => format!("write `{}(x)`", f.name),
                        }),
                    );
                    return Expr::zero();
                }
                Expr::Call(func, args)
            }
            ExprKind::If(c) => {
                let args = [&c.lhs, &c.rhs, &c.then, &c.otherwise];
                let args = args.map(|a| self.conv(a, ctx, errs)).into();
                Expr::Call(Func::If(c.cmp), args)
            }
            ExprKind::Kin {
                func,
                arg,
                component,
                frame,
            } => self.kin(e.span, func, arg, component, frame.as_ref(), ctx, errs),
        }
    }

    /// A plain name: `pi`, `t`, or a symbol the context may use.
    fn name(&self, n: &str, span: Span, ctx: Ctx, errs: &mut Vec<Diagnostic>) -> Expr {
        let refuse = |what: &str| {
            Diagnostic::new(format!("{what} cannot be used in {}", ctx.what), span)
                .label("not allowed here")
                .help(format!("{} may use only {}", cap(ctx.what), ctx.allowed))
        };
        match n {
            "pi" => return Expr::Pi,
            "t" => {
                if !ctx.time {
                    errs.push(refuse("time `t`"));
                }
                return Expr::Time;
            }
            "N" => {
                errs.push(
                    Diagnostic::new("`N` is the inertial frame, not a value", span)
                        .label("not a value")
                        .help("use `N` as a frame (`in N`) or a point (`pos(N)`)"),
                );
                return Expr::zero();
            }
            _ => {}
        }
        let Some(&sym) = self.syms.get(n) else {
            let mut d = Diagnostic::new(format!("unknown name `{n}`"), span)
                .label("not defined anywhere in the model");
            d = if self.bodies.contains_key(n) {
                d.help(format!(
                    "`{n}` is a body; use it through `pos({n}).x`, `angvel({n}).z` and the like"
                ))
            } else {
                d.help(suggest_or(
                    n,
                    self.syms.keys().map(String::as_str),
                    "declare it with `param`, `input`, or a joint's `coord`/`speed`",
                ))
            };
            errs.push(d);
            return Expr::zero();
        };
        let ok = match sym {
            Sym::Param(_) => ctx.params,
            Sym::Input(_) | Sym::Signal(..) => ctx.inputs,
            Sym::Coord(_) => ctx.coords,
            Sym::Speed(_) | Sym::NoSpeed => ctx.speeds,
        };
        if !ok {
            errs.push(refuse(&format!("`{n}` is {} and", sym.what())));
            return Expr::zero();
        }
        match sym {
            Sym::Param(i) => Expr::Param(i),
            Sym::Input(i) => Expr::Input(i),
            Sym::Signal(i, order) => {
                if order > 0 && !ctx.signal_rates {
                    errs.push(signal_rate_refused(n, order, span, ctx));
                }
                Expr::Input(i)
            }
            Sym::Coord(i) => Expr::Coord(i),
            Sym::Speed(i) => Expr::Speed(i),
            Sym::NoSpeed => {
                errs.push(
                    Diagnostic::new(
                        format!("`{n}` names the speed of a coordinate that is not free"),
                        span,
                    )
                    .label("this speed does not exist")
                    .help("driven and constrained coordinates have no generalized speed"),
                );
                Expr::zero()
            }
        }
    }

    /// A kinematic term `pos(P).x [in F]`, `vel`, `acc`, `angvel(B)` or `angacc(B)`.
    #[allow(clippy::too_many_arguments)]
    fn kin(
        &self,
        span: Span,
        func: &ast::Ident,
        arg: &PointAst,
        component: &ast::Ident,
        frame: Option<&ast::Ident>,
        ctx: Ctx,
        errs: &mut Vec<Diagnostic>,
    ) -> Expr {
        let quantity = Quantity::from_keyword(&func.name)
            .expect("the parser reads only kinematic keywords as kinematic terms");
        let is_acc = quantity.needs_accelerations();
        let joint_load = matches!(quantity, Quantity::JointForce | Quantity::JointMoment);
        if !ctx.kin || (is_acc && !ctx.acc) {
            errs.push(
                Diagnostic::new(
                    format!("`{}(..)` cannot be used in {}", func.name, ctx.what),
                    span,
                )
                .label("kinematic term not allowed here")
                .help(if !ctx.kin {
                    format!("{} may use only {}", cap(ctx.what), ctx.allowed)
                } else if joint_load {
                    "joint loads depend on the accelerations, so only outputs may use them: forces that did would make the equations implicit".to_string()
                } else {
                    "accelerations may appear only in outputs: forces that depend on them would make the equations implicit".to_string()
                }),
            );
            return Expr::zero();
        }
        if quantity.of_body()
            && let Some(p) = &arg.point
        {
            errs.push(
                Diagnostic::new(format!("`{}` takes a body, not a point", func.name), p.span)
                    .label("a point")
                    .help(format!("write `{}({})`", func.name, arg.body.name)),
            );
            return Expr::zero();
        }
        let point = match self.point(arg) {
            Ok(p) => p,
            Err(d) => {
                errs.push(d);
                return Expr::zero();
            }
        };
        if joint_load && point.frame == Frame::N {
            errs.push(
                Diagnostic::new(format!("`{}` takes a body, not `N`", func.name), arg.span)
                    .label("the ground has no joint")
                    .help("name the body whose joint carries the load"),
            );
            return Expr::zero();
        }
        let comp = match component.name.as_str() {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            other => {
                errs.push(
                    Diagnostic::new(format!("unknown component `{other}`"), component.span)
                        .label("not a component")
                        .help("the components are `x`, `y` and `z`"),
                );
                return Expr::zero();
            }
        };
        let frame = match frame.map(|f| self.frame(f)) {
            None => Frame::N,
            Some(Ok(f)) => f,
            Some(Err(d)) => {
                errs.push(d);
                return Expr::zero();
            }
        };
        Expr::Kin {
            quantity,
            point,
            component: comp,
            frame,
        }
    }
}

/// The error for a signal's rate (`order` 1) or acceleration (2) named `n` in a context
/// that needs its derivatives (a driven expression).
fn signal_rate_refused(n: &str, order: u8, span: Span, ctx: Ctx) -> Diagnostic {
    let (what, suffix) = if order == 1 {
        ("rate", "_dot")
    } else {
        ("acceleration", "_ddot")
    };
    let y = n.strip_suffix(suffix).unwrap_or(n);
    Diagnostic::new(
        format!("`{n}` is the {what} of signal `{y}` and cannot be used in {}", ctx.what),
        span,
    )
    .label("a derivative of a signal")
    .help(format!(
        "the coordinate's rate and acceleration are derived from its expression, and would need the third time derivative of `{y}`: drive it with `{y}` itself (its rate and acceleration then use `{y}_dot` and `{y}_ddot`)"
    ))
}

/// The names of the built-in functions (`if` is the conditional `if(a < b, x, y)`).
pub const FUNCS: [&str; 15] = [
    "sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sqrt", "exp", "ln", "abs", "min", "max",
    "sign", "if",
];

/// `s` with its first letter in upper case.
fn cap(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}
