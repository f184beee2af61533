//! Why a derivation failed: [`DeriveError`], one variant per check of Kane's method.

/// Why the equations of a model could not be derived (or its rates, kinematics or poses
/// built). Each variant carries the names it reports.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DeriveError {
    /// The expression pool grew past [`super::MAX_NODES`].
    #[error(
        "the derivation built {nodes} expression nodes by the end of {stage}, more than the \
         {max} a model may take; simplify the model (fewer bodies in a chain, fewer speeds)"
    )]
    TooManyNodes {
        /// The pool's size.
        nodes: usize,
        /// The stage after which it was measured (`the kinematics`, …).
        stage: &'static str,
        /// The limit.
        max: usize,
    },
    /// An `orient` axis uses something other than numbers.
    #[error("an `orient` axis must be a constant vector")]
    AxisNotConstant,
    /// An `orient` axis is zero (or not finite).
    #[error("an `orient` axis must not be the zero vector")]
    AxisZero,
    /// A coordinate of a free joint is driven or dependent.
    #[error(
        "coordinate `{coord}` of the free joint of `{body}` must be free \
         (free-joint coordinates cannot be driven or constrained)"
    )]
    FreeJointCoordinate {
        /// The coordinate.
        coord: String,
        /// The body whose joint it is.
        body: String,
    },
    /// A free coordinate that no joint moves.
    #[error("free coordinate `{coord}` belongs to no joint")]
    CoordinateWithoutJoint {
        /// The coordinate.
        coord: String,
    },
    /// Dependent coordinates whose constraints use each other.
    #[error("constraints form a cycle through {}", coords.join(", "))]
    ConstraintCycle {
        /// The coordinates left in the cycle.
        coords: Vec<String>,
    },
    /// The speed constraints cannot be solved for their dependent speeds.
    #[error(
        "the speed constraints cannot be solved for their dependent speeds {}: their \
         coefficients are identically singular; choose others with `dependent`",
        speeds.join(", ")
    )]
    SpeedConstraintsSingular {
        /// The dependent speeds.
        speeds: Vec<String>,
    },
    /// Chosen speeds whose definitions cannot be solved for the joints' speeds.
    #[error(
        "the speed definitions of {} cannot be solved for the joints' speeds: together with \
         the other speeds they do not determine the motion (identically); define speeds \
         that are independent",
        speeds.join(", ")
    )]
    SpeedDefinitionsSingular {
        /// The defined speeds.
        speeds: Vec<String>,
    },
    /// Chosen speeds whose definitions do not determine the motion at the initial state.
    #[error(
        "the speed definitions of {} do not determine the joints' speeds at the initial \
         state (solving them divides by zero there); start elsewhere or define other speeds",
        speeds.join(", ")
    )]
    SpeedDefinitionsSingularAtStart {
        /// The defined speeds.
        speeds: Vec<String>,
    },
    /// A wheel without `height` whose body chain does not hold it on the ground.
    #[error(
        "wheel `{wheel}` does not stay on the ground: its contact point leaves the ground \
         plane in some configurations; start the body chain at the contact point, or \
         add `height COORD` to its `rolling` line so a constraint holds it there"
    )]
    WheelOffGround {
        /// The wheel body.
        wheel: String,
    },
    /// A time derivative that would need a signal's third derivative.
    #[error(
        "the time derivative would need the third time derivative of signal `{signal}`, \
         which is not available"
    )]
    ThirdDerivative {
        /// The signal.
        signal: String,
    },
    /// A driven coordinate's rate or acceleration would need a signal's third derivative.
    #[error(
        "the {} of driven coordinate `{}` would need the third time derivative of signal \
         `{}`, which is not available (the driven expression uses `{}`); drive `{}` with \
         `{}` itself: its rate and acceleration then use `{}` and `{}`",
        .0.derivative, .0.coord, .0.signal, .0.uses, .0.coord, .0.signal, .0.signal_dot,
        .0.signal_ddot
    )]
    DrivenThirdDerivative(Box<DrivenSignal>),
    /// A dependent coordinate's rate or acceleration would need a signal's third
    /// derivative.
    #[error(
        "the acceleration of dependent coordinate `{coord}` would need the third time \
         derivative of signal `{signal}`, which is not available"
    )]
    DependentThirdDerivative {
        /// The dependent coordinate.
        coord: String,
        /// The signal.
        signal: String,
    },
    /// The rate of a free coordinate uses a signal.
    #[error("the rate of free coordinate `{coord}` depends on signal `{signal}`")]
    FreeRateUsesSignal {
        /// The free coordinate.
        coord: String,
        /// The signal.
        signal: String,
    },
}

/// The names in [`DeriveError::DrivenThirdDerivative`] (boxed: the error stays small).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct DrivenSignal {
    /// `rate` or `acceleration`.
    pub derivative: &'static str,
    /// The driven coordinate.
    pub coord: String,
    /// The signal.
    pub signal: String,
    /// The slot the driven expression uses (`y_dot` or `y_ddot`).
    pub uses: String,
    /// The signal's rate slot.
    pub signal_dot: String,
    /// The signal's acceleration slot.
    pub signal_ddot: String,
}
