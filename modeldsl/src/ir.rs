//! The typed model IR: what a `.mdl` file means, with every name resolved.
//!
//! The parser's AST keeps the text's shape and spans; this IR keeps the physics. Every
//! quantity is in SI units, every name is resolved to an index, bodies are ordered so
//! that a parent always comes before its children, and expressions refer to parameters,
//! inputs, coordinates and speeds by index. It is serde-serializable so that
//! `kanesim check --json` can print it and tests can snapshot it.

use serde::{Deserialize, Serialize};

pub use crate::func::{Cmp, Func, sign};

/// A whole model: the result of parsing and checking one `.mdl` file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Model {
    /// The model's name from `model NAME`.
    pub name: String,
    /// The optional description string from the header.
    pub title: Option<String>,
    /// Gravitational acceleration as a vector in the inertial frame `N` (m/s^2); zero when off.
    /// When the `gravity` line uses parameters this is its value at the default parameters.
    pub gravity: [f64; 3],
    /// The same vector as expressions, when the `gravity` line uses parameters (so that
    /// overriding them with `--set` can change gravity); `None` when gravity is constant.
    #[serde(default)]
    pub gravity_expr: Option<Vec3>,
    /// Parameters in dependency order (a derived parameter comes after what it uses).
    pub params: Vec<Param>,
    /// Inputs: values the simulation may change while it runs. The three slots of each
    /// signal (value, rate, acceleration) come after the inputs declared with `input`.
    pub inputs: Vec<Input>,
    /// Signals: functions of time supplied at run time (`signal NAME`), each with three
    /// slots in [`Model::inputs`]. Absent from the serialised IR when there are none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub signals: Vec<Signal>,
    /// Bodies, parents before children. `N` is not listed: it is [`Frame::N`].
    pub bodies: Vec<Body>,
    /// Every joint coordinate of the model, in the order of the bodies that own them.
    pub coords: Vec<Coord>,
    /// Generalized speeds, one per free coordinate, in the same order as the free coordinates.
    pub speeds: Vec<Speed>,
    /// Applied forces and moments, and line spring-dampers.
    pub forces: Vec<Force>,
    /// Named outputs.
    pub outputs: Vec<Output>,
    /// Speed (nonholonomic) constraints, `constraint speed …`. Absent from the serialised
    /// IR when there are none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub speed_constraints: Vec<SpeedConstraint>,
    /// Configuration (holonomic) constraints written as equations, `constraint EXPR =
    /// EXPR`: loop closures. Absent from the serialised IR when there are none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub configuration_constraints: Vec<ConfigurationConstraint>,
    /// Wheels rolling on the ground, `rolling …`: each names a contact point,
    /// `WHEEL.contact`, and its no-slip (and, with `height`, contact) constraints are
    /// among the constraints above. Absent from the serialised IR when there are none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub wheels: Vec<Wheel>,
}

/// A wheel rolling on the ground: a thin disc of `radius` centred on the origin of body
/// `body`, in the plane normal to its `axle`. The ground is the plane through the origin
/// of `N` normal to gravity; the contact point is the rim's lowest point, along gravity.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Wheel {
    /// The wheel body (index into [`Model::bodies`]).
    pub body: usize,
    /// The rim's radius (m): parameters only.
    pub radius: Expr,
    /// The axle: a unit vector in the body frame.
    pub axle: [f64; 3],
    /// Down: the unit vector along gravity in `N`, normal to the ground.
    pub down: [f64; 3],
    /// Whether a configuration constraint (`height Q`) holds the contact on the ground;
    /// otherwise the body chain does, for every configuration.
    pub height: bool,
}

/// A configuration constraint `expr(q, t) = 0`, which makes one free coordinate and its
/// speed dependent: the coordinate stays a state (its `init` the guess the initial state
/// is solved from), its speed follows from the constraint's time derivative, a speed
/// constraint the equations keep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ConfigurationConstraint {
    /// The constraint's left side less its right side; it may use parameters, inputs,
    /// coordinates, `t` and `pos` terms.
    pub expr: Expr,
    /// The coordinate it makes dependent (index into [`Model::coords`]).
    pub coordinate: usize,
    /// That coordinate's speed (index into [`Model::speeds`]).
    pub dependent: usize,
}

/// A speed constraint `expr = 0`, linear in the speeds, which makes one speed dependent:
/// it stays a state, but its derivative follows from the constraint's, and its value from
/// the constraint itself.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SpeedConstraint {
    /// The constraint's left side less its right side; it may use parameters, inputs,
    /// coordinates, speeds, `t` and pos/vel/angvel terms, and is linear in the speeds.
    pub expr: Expr,
    /// The speed it eliminates (index into [`Model::speeds`]).
    pub dependent: usize,
}

/// A parameter: a constant that can be overridden at run time (`--set`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Param {
    /// The parameter's name.
    pub name: String,
    /// The value in SI units (for a derived parameter: evaluated from its expression).
    pub value: f64,
    /// For a derived parameter, the expression it is computed from (in SI units, after the
    /// unit factor, if any, has been applied). `None` for a plain number.
    pub expr: Option<Expr>,
    /// The unit as written in the file, if any.
    pub unit: Option<String>,
    /// The description string, if any.
    pub doc: Option<String>,
}

/// An input: a value that may change while the simulation runs; B and D are taken
/// with respect to inputs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Input {
    /// The input's name.
    pub name: String,
    /// Its default value in SI units.
    pub value: f64,
    /// The unit as written, if any.
    pub unit: Option<String>,
    /// The description string, if any.
    pub doc: Option<String>,
    /// For one of a signal's three slots: which signal and which derivative; `None` for
    /// an input declared with `input`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub signal: Option<SignalSlot>,
}

/// Which slot of which signal an input is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SignalSlot {
    /// Index into [`Model::signals`].
    pub signal: usize,
    /// 0 for the value, 1 for the first and 2 for the second time derivative.
    pub order: u8,
}

/// A signal: a function of time `s(t)` supplied at run time (zero when nothing supplies
/// it), SI units. Expressions use it through three inputs: `NAME` = s, `NAME_dot` = ds/dt
/// and `NAME_ddot` = d²s/dt².
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Signal {
    /// The signal's name (that of its value slot).
    pub name: String,
    /// The description string, if any.
    pub doc: Option<String>,
    /// Indices into [`Model::inputs`] of the value, the rate and the acceleration.
    pub inputs: [usize; 3],
}

/// The names of a signal's three slots: `NAME`, `NAME_dot`, `NAME_ddot`.
pub fn signal_slot_names(name: &str) -> [String; 3] {
    [
        name.to_string(),
        format!("{name}_dot"),
        format!("{name}_ddot"),
    ]
}

/// A frame of reference: the inertial frame or a body's frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Frame {
    /// The inertial (Newtonian) frame.
    N,
    /// The frame of the body with this index in [`Model::bodies`].
    Body(usize),
}

/// A rigid body hanging from its parent through one joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// The body's name.
    pub name: String,
    /// The parent: `N` or an earlier body.
    pub parent: Frame,
    /// Joint location in the parent frame (m).
    pub at: Vec3,
    /// Fixed rotations applied, in order, before the joint: (unit axis in the current
    /// frame, angle in rad). At zero coordinates the body frame is the parent frame moved
    /// to `at` and turned by these.
    pub orient: Vec<(Vec3, Expr)>,
    /// The joint that connects the body to its parent.
    pub joint: Joint,
    /// Mass (kg).
    pub mass: Expr,
    /// Mass centre in the body frame, measured from the joint origin (m).
    pub cm: Vec3,
    /// Central inertia matrix in body axes (kg m^2), symmetric.
    pub inertia: [[Expr; 3]; 3],
    /// Joint spring, for one-coordinate joints.
    pub spring: Option<Spring>,
    /// Joint damper coefficient, for one-coordinate joints: generalized force -c * rate.
    pub damper: Option<Expr>,
    /// Named points fixed in the body, positions in the body frame from the joint origin.
    pub points: Vec<NamedPoint>,
}

/// A joint spring: generalized force `-k * (q - free)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Spring {
    /// Stiffness (N/m or N m/rad).
    pub k: Expr,
    /// The coordinate value at which the spring is relaxed (default 0).
    pub free: Expr,
}

/// A point fixed in a body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct NamedPoint {
    /// The point's name (used as `body.name`).
    pub name: String,
    /// Position in the body frame, from the joint origin (m).
    pub pos: Vec3,
}

/// A three-component vector of expressions.
pub type Vec3 = [Expr; 3];

/// How a body moves relative to its parent.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Joint {
    /// Rotation about `axis` (a unit vector in the parent-aligned frame, after `orient`)
    /// by the coordinate with index `coord`, right-hand rule.
    Revolute {
        /// Unit rotation axis.
        axis: [f64; 3],
        /// Index into [`Model::coords`].
        coord: usize,
    },
    /// Translation along `axis` (unit vector in the parent-aligned frame) by the coordinate.
    Prismatic {
        /// Unit translation axis.
        axis: [f64; 3],
        /// Index into [`Model::coords`].
        coord: usize,
    },
    /// Six degrees of freedom: translations x, y, z along the parent-aligned axes, then
    /// yaw-pitch-roll (3-2-1: z, y, x) Euler angles. `coords` are the indices of
    /// x, y, z, yaw, pitch, roll in [`Model::coords`]. The speeds are the velocity of the
    /// joint origin relative to the parent, in parent-aligned components (vx, vy, vz), then
    /// the body's angular velocity relative to the parent in body components (wx, wy, wz).
    Free {
        /// Indices of x, y, z, yaw, pitch, roll.
        coords: [usize; 6],
    },
    /// Three rotational degrees of freedom about the joint origin: the free joint's
    /// yaw-pitch-roll (3-2-1: z, y, x) Euler angles without its translation. The speeds
    /// are the body's angular velocity relative to the parent in body components (wx, wy,
    /// wz); the angles' rates are singular at pitch ±90°.
    Spherical {
        /// Indices of yaw, pitch, roll.
        coords: [usize; 3],
    },
    /// Six degrees of freedom without the Euler angles' singularity: translations x, y, z
    /// as for [`Joint::Free`], then the rotation as a quaternion `(e0, e1, e2, e3)` (`e0`
    /// its scalar part), any non-zero one: the rotation is that of `e / |e|`. The speeds
    /// are the free joint's six, then the quaternion's norm rate `ė·e / |e|²`, which a
    /// speed constraint holds at zero (so the state keeps as many speeds as coordinates):
    /// `ė = ½ e ⊗ (0, ω) + e·enorm`, with `ω` the body-axis angular velocity.
    FreeQuaternion {
        /// Indices of x, y, z, e0, e1, e2, e3.
        coords: [usize; 7],
    },
    /// No relative motion.
    Fixed,
}

/// A joint coordinate.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Coord {
    /// The coordinate's name.
    pub name: String,
    /// The body whose joint owns this coordinate (index into [`Model::bodies`]).
    pub body: usize,
    /// Whether the coordinate is free, prescribed, or constrained.
    pub kind: CoordKind,
    /// Initial value (SI) for a free coordinate; ignored otherwise.
    pub init: f64,
    /// The `init` expression when it uses parameters, so that the initial value follows
    /// them when they are set at run time; `None` for a number.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub init_expr: Option<Expr>,
}

/// Whether a coordinate is a degree of freedom.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum CoordKind {
    /// A degree of freedom, with the generalized speed of this index in [`Model::speeds`].
    Free {
        /// Index into [`Model::speeds`].
        speed: usize,
    },
    /// Prescribed as a function of time and parameters (`driven EXPR`); no degree of freedom.
    Driven(Expr),
    /// Dependent through an explicit holonomic constraint `constraint q = EXPR`: a function of
    /// other coordinates (free or driven), parameters and time.
    Dependent(Expr),
}

/// A generalized speed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Speed {
    /// The speed's name.
    pub name: String,
    /// The free coordinate it belongs to (index into [`Model::coords`]).
    pub coord: usize,
    /// Initial value (SI).
    pub init: f64,
    /// The `init` expression when it uses parameters, so that the initial value follows
    /// them when they are set at run time; `None` for a number.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub init_expr: Option<Expr>,
    /// A chosen speed's definition (`speed NAME = EXPR`): linear in the motion (its `vel`
    /// and `angvel` terms), with coefficients in the coordinates, parameters and time.
    /// `None`: the joint's own speed (the rate of a one-coordinate joint's coordinate, a
    /// free or spherical joint's velocity component).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub definition: Option<Expr>,
}

/// A point of the model: a body's joint origin, mass centre, or named point, or the
/// origin of `N`.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct PointRef {
    /// The frame the point is fixed in.
    pub frame: Frame,
    /// Which point of that frame.
    pub which: PointKind,
}

/// Which point of a body.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PointKind {
    /// The joint origin (the body frame's origin), written `body`.
    Origin,
    /// The mass centre, written `body.cm`.
    Cm,
    /// A named point, by index into [`Body::points`], written `body.NAME`.
    Named(usize),
    /// A rolling wheel's contact point, by index into [`Model::wheels`], written
    /// `body.contact`: the material point of the wheel that touches the ground now, so
    /// that its `vel` is the slip velocity (zero when rolling) while its `pos` moves
    /// along the ground.
    Contact(usize),
}

/// An applied force, moment, or line spring-damper.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Force {
    /// The force's name.
    pub name: String,
    /// What kind of force.
    pub kind: ForceKind,
}

/// The kinds of force element.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ForceKind {
    /// A spring-damper along the line between two points: tension
    /// `k * (L - length) + c * dL/dt` pulls the points together.
    Line {
        /// First point.
        a: PointRef,
        /// Second point.
        b: PointRef,
        /// Stiffness (N/m); zero when absent.
        k: Expr,
        /// Damping (N s/m); zero when absent.
        c: Expr,
        /// Free length (m); zero when absent.
        length: Expr,
    },
    /// A force applied at a point, components in `frame`; the reaction, if any, acts at the
    /// same place on `react` (equal and opposite).
    Point {
        /// Where it acts.
        at: PointRef,
        /// Components in `frame` (N).
        vector: Vec3,
        /// The frame of the components.
        frame: Frame,
        /// A body that takes the equal and opposite force at the coincident point.
        react: Option<Frame>,
    },
    /// A moment applied to a body, components in `frame`, with an optional reaction body.
    Moment {
        /// The body it acts on.
        on: Frame,
        /// Components in `frame` (N m).
        vector: Vec3,
        /// The frame of the components.
        frame: Frame,
        /// A body that takes the equal and opposite moment.
        react: Option<Frame>,
    },
}

/// A named output of the model.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Output {
    /// The output's name.
    pub name: String,
    /// Its defining expression (may contain kinematic terms).
    pub expr: Expr,
}

/// A kinematic quantity that outputs (and forces) may use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum Quantity {
    /// Position of a point relative to the origin of `N`.
    Pos,
    /// Velocity of a point in `N`.
    Vel,
    /// Acceleration of a point in `N`.
    Acc,
    /// Angular velocity of a body in `N`.
    AngVel,
    /// Angular acceleration of a body in `N`.
    AngAcc,
    /// The force a body's parent exerts on it through its joint (constraint force, joint
    /// spring, damper and drive together), found by Newton's law for the body and all its
    /// descendants: `Σ m (a − g)` less the applied forces on them from outside.
    JointForce,
    /// The moment a body's parent exerts on it through its joint, about the joint origin,
    /// found likewise by Euler's law for the subtree about that point.
    JointMoment,
}

impl Quantity {
    /// Every quantity, in keyword order.
    pub const ALL: [Quantity; 7] = [
        Quantity::Pos,
        Quantity::Vel,
        Quantity::Acc,
        Quantity::AngVel,
        Quantity::AngAcc,
        Quantity::JointForce,
        Quantity::JointMoment,
    ];

    /// The keyword that writes the quantity: `pos`, `vel`, …, `joint_moment`.
    pub fn keyword(self) -> &'static str {
        match self {
            Quantity::Pos => "pos",
            Quantity::Vel => "vel",
            Quantity::Acc => "acc",
            Quantity::AngVel => "angvel",
            Quantity::AngAcc => "angacc",
            Quantity::JointForce => "joint_force",
            Quantity::JointMoment => "joint_moment",
        }
    }

    /// The quantity a keyword writes.
    pub fn from_keyword(word: &str) -> Option<Quantity> {
        Quantity::ALL.into_iter().find(|q| q.keyword() == word)
    }

    /// Whether the quantity belongs to a body (written `angvel(B)`) rather than a point.
    pub fn of_body(self) -> bool {
        matches!(
            self,
            Quantity::AngVel | Quantity::AngAcc | Quantity::JointForce | Quantity::JointMoment
        )
    }

    /// Whether the quantity depends on the speeds' derivatives, so that only outputs may
    /// use it (a force that did would make the equations implicit).
    pub fn needs_accelerations(self) -> bool {
        matches!(
            self,
            Quantity::Acc | Quantity::AngAcc | Quantity::JointForce | Quantity::JointMoment
        )
    }

    /// Its SI unit.
    pub fn unit(self) -> &'static str {
        match self {
            Quantity::Pos => "m",
            Quantity::Vel => "m/s",
            Quantity::Acc => "m/s^2",
            Quantity::AngVel => "rad/s",
            Quantity::AngAcc => "rad/s^2",
            Quantity::JointForce => "N",
            Quantity::JointMoment => "N*m",
        }
    }
}

/// A resolved expression tree.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Expr {
    /// A number (already in SI where a unit applied).
    Num(f64),
    /// The constant pi.
    Pi,
    /// Time `t` (s).
    Time,
    /// A parameter, by index into [`Model::params`].
    Param(usize),
    /// An input, by index into [`Model::inputs`].
    Input(usize),
    /// A coordinate, by index into [`Model::coords`].
    Coord(usize),
    /// A generalized speed, by index into [`Model::speeds`].
    Speed(usize),
    /// Unary minus.
    Neg(Box<Expr>),
    /// Sum.
    Add(Box<Expr>, Box<Expr>),
    /// Difference.
    Sub(Box<Expr>, Box<Expr>),
    /// Product.
    Mul(Box<Expr>, Box<Expr>),
    /// Quotient.
    Div(Box<Expr>, Box<Expr>),
    /// Power `a ^ b`.
    Pow(Box<Expr>, Box<Expr>),
    /// A function call; the argument count matches [`Func::arity`]. The conditional
    /// `if(l OP r, a, b)` is `Call(Func::If(OP), [l, r, a, b])`.
    Call(Func, Vec<Expr>),
    /// A kinematic term: a component of a point's position, velocity or acceleration, or
    /// of a body's angular velocity or acceleration, resolved in `frame`.
    Kin {
        /// Which quantity.
        quantity: Quantity,
        /// The point (for `Pos`, `Vel`, `Acc`) or the body's origin (for the quantities of a
        /// body, [`Quantity::of_body`], where only `frame` of the point matters).
        point: PointRef,
        /// Component index: 0 = x, 1 = y, 2 = z.
        component: usize,
        /// The frame whose axes the component is taken along.
        frame: Frame,
    },
}

impl Expr {
    /// Calls `f` on this expression and then on each of its subexpressions, depth first.
    pub fn visit(&self, f: &mut dyn FnMut(&Expr)) {
        f(self);
        match self {
            Expr::Neg(a) => a.visit(f),
            Expr::Add(a, b)
            | Expr::Sub(a, b)
            | Expr::Mul(a, b)
            | Expr::Div(a, b)
            | Expr::Pow(a, b) => {
                a.visit(f);
                b.visit(f);
            }
            Expr::Call(_, args) => args.iter().for_each(|a| a.visit(f)),
            _ => {}
        }
    }

    /// The number zero.
    pub fn zero() -> Expr {
        Expr::Num(0.0)
    }

    /// True if the expression is the literal number zero.
    pub fn is_zero(&self) -> bool {
        matches!(self, Expr::Num(v) if *v == 0.0)
    }
}

impl Model {
    /// Indices of the free coordinates, in speed order.
    pub fn free_coords(&self) -> Vec<usize> {
        self.speeds.iter().map(|s| s.coord).collect()
    }

    /// Looks up a parameter by name.
    pub fn param_index(&self, name: &str) -> Option<usize> {
        self.params.iter().position(|p| p.name == name)
    }

    /// Looks up an input by name.
    pub fn input_index(&self, name: &str) -> Option<usize> {
        self.inputs.iter().position(|p| p.name == name)
    }

    /// Looks up a signal by name (the name of its value slot).
    pub fn signal_index(&self, name: &str) -> Option<usize> {
        self.signals.iter().position(|s| s.name == name)
    }

    /// Looks up a coordinate by name.
    pub fn coord_index(&self, name: &str) -> Option<usize> {
        self.coords.iter().position(|p| p.name == name)
    }

    /// Looks up a speed by name.
    pub fn speed_index(&self, name: &str) -> Option<usize> {
        self.speeds.iter().position(|p| p.name == name)
    }

    /// The name of a frame (`N` or the body's name).
    pub fn frame_name(&self, f: Frame) -> &str {
        match f {
            Frame::N => "N",
            Frame::Body(i) => &self.bodies[i].name,
        }
    }
}
