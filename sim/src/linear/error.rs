//! The errors of the linear-analysis layer: linearization, eigenvalues, equilibria,
//! Campbell sweeps, Floquet multipliers and periodic orbits.

use kanesim_integrate::IntegrationError;

use crate::model::EvalError;

/// Why a linear analysis failed.
#[derive(Debug, thiserror::Error)]
pub enum LinearError {
    /// The equations of motion could not be derived.
    #[error(transparent)]
    Derive(#[from] codegen::DeriveError),
    /// The symbolic Jacobians could not be formed.
    #[error(transparent)]
    Jacobian(#[from] codegen::jacobian::JacobianError),
    /// A tape of the Jacobians could not be compiled.
    #[error(transparent)]
    Tape(#[from] codegen::tape::TapeError),
    /// The state, parameter or input vector has the wrong length for the model.
    #[error("the state, parameters or inputs do not match the model")]
    Mismatch,
    /// A state symbol has no slot in the tape's layout.
    #[error("a state symbol has no slot")]
    NoSlot,
    /// The mass matrix is not positive definite at time `t`.
    #[error("at t = {t}: the mass matrix is not positive definite")]
    MassAt {
        /// The time.
        t: f64,
    },
    /// The constraints cannot be solved for their dependent states at the operating
    /// point (their Jacobian's columns of those states are singular there).
    #[error(
        "the constraints cannot be solved for their dependent states {} at this operating \
         point; linearise elsewhere, or choose other dependent speeds and coordinates",
        states.join(", ")
    )]
    ConstraintsSingular {
        /// The dependent states.
        states: Vec<String>,
    },
    /// A lock was poisoned by a panic in another thread.
    #[error("linearizer cache poisoned")]
    CachePoisoned,
    /// The matrix given for eigenvalues is not square.
    #[error("eigenvalues of a non-square matrix")]
    NotSquare,
    /// The matrix given for eigenvalues has a NaN or infinite entry.
    #[error("the matrix has a non-finite entry")]
    NonFiniteMatrix,
    /// The Schur iteration did not converge.
    #[error("the eigenvalue iteration (Schur form) did not converge")]
    NoSchur,
    /// A name given as a moving coordinate is not one of the model's free coordinates.
    #[error("{name}: not a free coordinate of model `{model}` (its free coordinates: {})", free.join(", "))]
    NotFreeCoordinate {
        /// The name given.
        name: String,
        /// The model.
        model: String,
        /// Its free coordinates.
        free: Vec<String>,
    },
    /// The equations could not be evaluated at the operating point.
    #[error("at the operating point: {0}")]
    AtOperatingPoint(#[source] EvalError),
    /// The equations are NaN or infinite at the operating point.
    #[error("the equations are not finite at the operating point")]
    NotFiniteAtOperatingPoint,
    /// A moving coordinate's index is past the model's free coordinates.
    #[error("coordinate index {index} is out of range: the model has {n} free coordinates")]
    IndexOutOfRange {
        /// The index given.
        index: usize,
        /// The number of free coordinates.
        n: usize,
    },
    /// Newton's method did not reach the tolerance.
    #[error(
        "no equilibrium of `{model}` found from its initial state: the largest residual is \
         {residual:.6e} (in {state}') after Newton's method stalled or ran {max_iter} steps; \
         give another starting point with --set, or let fewer coordinates move with --free"
    )]
    NoEquilibrium {
        /// The model.
        model: String,
        /// The largest remaining residual.
        residual: f64,
        /// The state whose rate it is.
        state: String,
        /// The iteration limit.
        max_iter: usize,
    },
    /// The model's equations could not be evaluated.
    #[error(transparent)]
    Eval(#[from] EvalError),
    /// The mass matrix of the moving coordinates is not positive definite.
    #[error("the mass matrix is not positive definite here")]
    MassHere,
    /// The equations are NaN or infinite at a state of a search.
    #[error("the equations are not finite at this state")]
    NotFiniteHere,
    /// The SVD of a Newton matrix did not converge.
    #[error("the SVD of the Jacobian did not converge")]
    NoSvd,
    /// The Newton matrix is zero.
    #[error("the Jacobian of the equations is zero: no Newton step")]
    ZeroJacobian,
    /// A least-squares solve failed (nalgebra's reason).
    #[error("{0}")]
    Solve(&'static str),
    /// A step of a sweep failed at one value of the swept parameter.
    #[error("{source} (at {param} = {value})")]
    AtValue {
        /// The swept parameter.
        param: String,
        /// Its value at the failing step.
        value: f64,
        /// The failure.
        #[source]
        source: Box<LinearError>,
    },
    /// A parameter value could not be set.
    #[error(transparent)]
    Set(#[from] crate::model::SetError),
    /// A Campbell sweep of fewer than two steps.
    #[error("a Campbell sweep needs at least 2 steps")]
    TooFewSteps,
    /// A sweep bound is NaN or infinite.
    #[error("the sweep bounds must be finite")]
    NonFiniteBounds,
    /// The swept name is not a parameter.
    #[error("`{name}` is not a parameter of model `{model}`")]
    NotAParameter {
        /// The name given.
        name: String,
        /// The model.
        model: String,
    },
    /// A Floquet period that is not a positive finite number.
    #[error("the period must be positive and finite, got {0}")]
    BadPeriod(f64),
    /// A period map of the Floquet analysis could not be integrated.
    #[error("Floquet integration: {0}")]
    FloquetIntegration(#[source] IntegrationError),
    /// The name is not a coordinate of the model.
    #[error("`{name}` is not a coordinate of model `{model}`")]
    NotACoordinate {
        /// The name given.
        name: String,
        /// The model.
        model: String,
    },
    /// The coordinate is not driven, so it sets no period.
    #[error("`{0}` is not a driven coordinate; give the period with --period")]
    NotDriven(String),
    /// The driven coordinate's rate is not constant.
    #[error("`{0}` does not turn at a constant rate; give the period with --period")]
    NotConstantRate(String),
    /// The driven coordinate turns at rate zero (or a non-finite rate).
    #[error("`{name}` turns at rate {rate}; no period")]
    NoPeriod {
        /// The coordinate.
        name: String,
        /// Its rate.
        rate: f64,
    },
    /// A trajectory over a period could not be integrated.
    #[error(transparent)]
    Integration(#[from] IntegrationError),
    /// The periodic-orbit search left the finite numbers.
    #[error("the periodic-orbit search diverged (non-finite state)")]
    OrbitDiverged,
    /// The periodic-orbit search did not converge.
    #[error("no periodic orbit found (the forced response is too large or unstable)")]
    NoOrbit,
    /// The SVD of the shooting matrix did not converge.
    #[error("the SVD did not converge")]
    NoShootingSvd,
}
