//! The syntax tree: the shape of the text, with a span on everything a diagnostic may point at.

use crate::diag::Span;
use crate::func::Cmp;

/// A name and where it was written.
#[derive(Clone, Debug, PartialEq)]
pub struct Ident {
    /// The name.
    pub name: String,
    /// Where it is.
    pub span: Span,
}

/// Binary operators.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
    /// `^`
    Pow,
}

/// An expression with its span.
#[derive(Clone, Debug, PartialEq)]
pub struct Expr {
    /// What it is.
    pub kind: ExprKind,
    /// Where it is.
    pub span: Span,
}

/// The kinds of expression.
#[derive(Clone, Debug, PartialEq)]
pub enum ExprKind {
    /// A number literal.
    Num(f64),
    /// A name: parameter, input, coordinate, speed, `t` or `pi`.
    Name(String),
    /// Unary minus.
    Neg(Box<Expr>),
    /// A binary operation.
    Bin(BinOp, Box<Expr>, Box<Expr>),
    /// A function call `f(a, ...)`.
    Call(Ident, Vec<Expr>),
    /// The conditional `if(l OP r, then, otherwise)`.
    If(Box<IfAst>),
    /// A kinematic term `pos(P).x in FRAME`.
    Kin {
        /// `pos`, `vel`, `acc`, `angvel`, `angacc`, `joint_force` or `joint_moment`.
        func: Ident,
        /// The point (or body) argument.
        arg: PointAst,
        /// The component name `x`, `y` or `z`.
        component: Ident,
        /// The frame after `in`, if given.
        frame: Option<Ident>,
    },
}

/// A conditional `if(l OP r, then, otherwise)` as written.
#[derive(Clone, Debug, PartialEq)]
pub struct IfAst {
    /// The comparison.
    pub cmp: Cmp,
    /// Its left side.
    pub lhs: Expr,
    /// Its right side.
    pub rhs: Expr,
    /// The value where the comparison holds.
    pub then: Expr,
    /// The value where it does not.
    pub otherwise: Expr,
}

/// A point as written: `body`, `body.cm`, `body.NAME` or `N`.
#[derive(Clone, Debug, PartialEq)]
pub struct PointAst {
    /// The body (or `N`).
    pub body: Ident,
    /// The point name after the dot, if any.
    pub point: Option<Ident>,
    /// The whole span.
    pub span: Span,
}

/// A vector `(a, b, c)`.
#[derive(Clone, Debug, PartialEq)]
pub struct VecAst {
    /// The components.
    pub comps: [Expr; 3],
    /// The whole span.
    pub span: Span,
}

/// An axis: a named one (`x`, `-y`, ...) or a vector.
#[derive(Clone, Debug, PartialEq)]
pub enum Axis {
    /// A coordinate axis: index 0..3 and sign.
    Named {
        /// 0 = x, 1 = y, 2 = z.
        index: usize,
        /// True for `-x` etc.
        negative: bool,
        /// Where it is.
        span: Span,
    },
    /// A direction vector (normalized later).
    Vector(Box<VecAst>),
}

/// A value with an optional unit: `30 mm`.
#[derive(Clone, Debug, PartialEq)]
pub struct Quantity {
    /// The number or expression.
    pub expr: Expr,
    /// The unit as written, with its span.
    pub unit: Option<(String, Span)>,
}

/// The joint kinds as written.
#[derive(Clone, Debug, PartialEq)]
pub enum JointKindAst {
    /// `revolute AXIS`
    Revolute(Axis),
    /// `prismatic AXIS`
    Prismatic(Axis),
    /// `feather` (revolute about +x)
    Feather,
    /// `flap` (revolute about -y)
    Flap,
    /// `lag` (revolute about -z)
    Lag,
    /// `free` (6 dof)
    Free,
    /// `spherical` (3 rotational dof)
    Spherical,
    /// `free quaternion` (6 dof, the rotation a quaternion: 7 coordinates and 7 speeds,
    /// the last held at zero)
    FreeQuaternion,
    /// `fixed`
    Fixed,
}

/// A `joint` line.
#[derive(Clone, Debug, PartialEq)]
pub struct JointAst {
    /// The kind.
    pub kind: JointKindAst,
    /// Span of the kind keyword.
    pub kind_span: Span,
    /// `coord Q` for one-coordinate joints.
    pub coord: Option<Ident>,
    /// `speed U` for one-coordinate joints.
    pub speed: Option<Ident>,
    /// `coords (a,b,c,d,e,f)` for free joints (`(a,b,c)` for spherical ones), with the
    /// span of the list.
    pub coords: Option<(Vec<Ident>, Span)>,
    /// `speeds (a,b,c,d,e,f)` for free joints (`(a,b,c)` for spherical ones), with the
    /// span of the list.
    pub speeds: Option<(Vec<Ident>, Span)>,
    /// `driven EXPR`.
    pub driven: Option<Expr>,
    /// The whole line.
    pub span: Span,
}

/// An inertia as written.
#[derive(Clone, Debug, PartialEq)]
pub enum InertiaAst {
    /// `(Ixx, Iyy, Izz)`: principal moments along the body axes.
    Diag(Box<VecAst>),
    /// `[[..],[..],[..]]`: the full matrix, with its span.
    Full(Box<[[Expr; 3]; 3]>, Span),
}

/// An `init NAME = VALUE` statement.
#[derive(Clone, Debug, PartialEq)]
pub struct InitAst {
    /// The coordinate or speed.
    pub name: Ident,
    /// The value.
    pub value: Quantity,
}

/// One property line inside a `body { }` block.
#[derive(Clone, Debug, PartialEq)]
pub enum BodyProp {
    /// `parent NAME`
    Parent(Ident),
    /// `at (x, y, z)`
    At(VecAst),
    /// `orient AXIS ANGLE [unit]`
    Orient(Axis, Quantity),
    /// `joint ...`
    Joint(JointAst),
    /// `mass EXPR [unit]`
    Mass(Quantity),
    /// `cm (x, y, z)`
    Cm(VecAst),
    /// `inertia ...`
    Inertia(InertiaAst),
    /// `spring K [unit] [free Q0 [unit]]`
    Spring(Quantity, Option<Quantity>),
    /// `damper C [unit]`
    Damper(Quantity),
    /// `point NAME (x, y, z)`
    Point(Ident, VecAst),
    /// `speed NAME` (same as the joint's `speed` clause)
    Speed(Ident),
    /// `init NAME = VALUE`
    Init(InitAst),
}

/// A property line with the span of its keyword.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyPropAt {
    /// The property.
    pub prop: BodyProp,
    /// Span of the property keyword.
    pub key_span: Span,
}

/// A `body NAME { ... }` block.
#[derive(Clone, Debug, PartialEq)]
pub struct BodyAst {
    /// The body's name.
    pub name: Ident,
    /// Its property lines in order.
    pub props: Vec<BodyPropAt>,
    /// Span of the closing brace or the end of the block.
    pub span: Span,
}

/// The kinds of force statement.
#[derive(Clone, Debug, PartialEq)]
pub enum ForceAstKind {
    /// `force NAME between P1 P2 [spring K] [damper C] [length L]`
    Line {
        /// First point.
        a: PointAst,
        /// Second point.
        b: PointAst,
        /// Stiffness.
        k: Option<Expr>,
        /// Damping.
        c: Option<Expr>,
        /// Free length.
        length: Option<Expr>,
    },
    /// `force NAME on P vector (..) [in FRAME] [react BODY]`
    Point {
        /// Where it acts.
        at: PointAst,
        /// Components.
        vector: VecAst,
        /// Frame of the components.
        frame: Option<Ident>,
        /// Reaction body.
        react: Option<Ident>,
    },
    /// `moment NAME on BODY vector (..) [in FRAME] [react BODY]`
    Moment {
        /// The body it acts on.
        on: Ident,
        /// Components.
        vector: VecAst,
        /// Frame of the components.
        frame: Option<Ident>,
        /// Reaction body.
        react: Option<Ident>,
    },
}

/// A force or moment statement.
#[derive(Clone, Debug, PartialEq)]
pub struct ForceAst {
    /// Its name.
    pub name: Ident,
    /// What it is.
    pub kind: ForceAstKind,
}

/// A top-level statement.
#[derive(Clone, Debug, PartialEq)]
pub enum Stmt {
    /// `model NAME ["title"]`
    Model(Ident, Option<String>),
    /// `gravity off`
    GravityOff(Span),
    /// `gravity G [unit] along AXIS`
    Gravity(Quantity, Axis, Span),
    /// `param NAME = EXPR [unit] ["doc"]`
    Param(Ident, Quantity, Option<String>),
    /// `input NAME = EXPR [unit] ["doc"]`
    Input(Ident, Quantity, Option<String>),
    /// `signal NAME ["doc"]`
    Signal(Ident, Option<String>),
    /// `body NAME { ... }`
    Body(BodyAst),
    /// `constraint Q = EXPR`
    Constraint(Ident, Expr),
    /// `constraint speed EXPR = EXPR [dependent U]`
    SpeedConstraint(Box<ImplicitConstraintAst>),
    /// `constraint EXPR = EXPR [dependent Q]` (a configuration constraint)
    ConfigurationConstraint(Box<ImplicitConstraintAst>),
    /// `rolling WHEEL radius R axle AXIS dependent U1, U2 [height Q]`
    Rolling(Box<RollingAst>),
    /// `speed NAME = EXPR`: the definition of a chosen generalized speed
    SpeedDefinition(Ident, Expr),
    /// `init NAME = VALUE`
    Init(InitAst),
    /// `force ...` or `moment ...`
    Force(Box<ForceAst>),
    /// `output NAME = EXPR`
    Output(Ident, Expr),
}

/// A parsed file.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct File {
    /// Statements in source order.
    pub stmts: Vec<Stmt>,
}

/// A constraint written as an equation: a speed (nonholonomic) constraint,
/// `constraint speed LHS = RHS [dependent U]`, or a configuration one,
/// `constraint LHS = RHS [dependent Q]`.
#[derive(Clone, Debug, PartialEq)]
pub struct ImplicitConstraintAst {
    /// The left side.
    pub lhs: Expr,
    /// The right side.
    pub rhs: Expr,
    /// The speed (or coordinate) the constraint makes dependent, when named.
    pub dependent: Option<Ident>,
    /// The equation, from the left side to the right.
    pub span: Span,
}

/// `rolling WHEEL radius R axle AXIS dependent U1, U2 [height Q]`: a wheel (a thin disc of
/// radius `R` about the body axis `AXIS`) rolling without slipping on the ground plane.
#[derive(Clone, Debug, PartialEq)]
pub struct RollingAst {
    /// The wheel body.
    pub wheel: Ident,
    /// The wheel's radius.
    pub radius: Quantity,
    /// The wheel's axle, an axis of the body frame.
    pub axle: Axis,
    /// The two speeds the no-slip constraints eliminate.
    pub dependent: [Ident; 2],
    /// The coordinate that keeps the contact on the ground, when the body chain does not.
    pub height: Option<Ident>,
    /// The whole statement.
    pub span: Span,
}
