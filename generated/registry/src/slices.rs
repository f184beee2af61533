//! The slice interface of a generated model module: its fixed-size functions (`rhs`,
//! `terms`, `outputs`, `switches`, `constraints`) called with slices whose lengths are checked, and the
//! one error type of that interface.

use std::fmt;

/// Why a compiled model could not be evaluated through its slice interface.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum EvalError {
    /// The mass matrix is not positive definite at the state: the pivot of this speed
    /// (an index into the model's speeds) was zero, negative or NaN.
    SingularMass {
        /// The speed whose pivot failed.
        speed: usize,
    },
    /// A slice argument does not have the model's length for it.
    WrongLength {
        /// The argument's name (`x`, `p`, `inputs`, `dx`, …).
        argument: &'static str,
        /// The length the model needs.
        expected: usize,
        /// The length it was given.
        found: usize,
    },
}

impl fmt::Display for EvalError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EvalError::SingularMass { speed } => write!(
                f,
                "the mass matrix is not positive definite (pivot of speed {speed})"
            ),
            EvalError::WrongLength {
                argument,
                expected,
                found,
            } => write!(
                f,
                "argument `{argument}` has {found} values; the model needs {expected}"
            ),
        }
    }
}

impl std::error::Error for EvalError {}

/// `values` as an array of `N`, or the error naming `argument` and both lengths.
pub fn fixed<'a, const N: usize>(
    values: &'a [f64],
    argument: &'static str,
) -> Result<&'a [f64; N], EvalError> {
    let found = values.len();
    values.try_into().map_err(|_| EvalError::WrongLength {
        argument,
        expected: N,
        found,
    })
}

/// [`fixed`] for an output argument.
pub fn fixed_mut<'a, const N: usize>(
    values: &'a mut [f64],
    argument: &'static str,
) -> Result<&'a mut [f64; N], EvalError> {
    let found = values.len();
    values.try_into().map_err(|_| EvalError::WrongLength {
        argument,
        expected: N,
        found,
    })
}

/// Defines the slice interface of the generated model module it is invoked in (the
/// module's items `N_STATES`, `N_SPEEDS`, `N_PARAMS`, `N_INPUTS`, `N_OUTPUTS`,
/// `N_SWITCHES`, `N_CONSTRAINTS`, `rhs`, `terms`, `outputs`, `switches` and `constraints`
/// are in scope): `rhs_dyn`, `terms_dyn` (the mass matrix row-major), `outputs_dyn`,
/// `switches_dyn` and `constraints_dyn`, each
/// checking every slice's length and returning [`EvalError`].
#[macro_export]
macro_rules! slice_interface {
    () => {
        /// `rhs` over slices.
        pub fn rhs_dyn(
            t: f64,
            x: &[f64],
            p: &[f64],
            inputs: &[f64],
            dx: &mut [f64],
        ) -> Result<(), $crate::EvalError> {
            let dx = $crate::fixed_mut::<N_STATES>(dx, "dx")?;
            rhs(
                t,
                $crate::fixed(x, "x")?,
                $crate::fixed(p, "p")?,
                $crate::fixed(inputs, "inputs")?,
                dx,
            )
            .map_err(|e| $crate::EvalError::SingularMass { speed: e.speed })
        }

        /// `terms` over slices: the mass matrix row-major.
        pub fn terms_dyn(
            t: f64,
            x: &[f64],
            p: &[f64],
            inputs: &[f64],
            qdot: &mut [f64],
            mass: &mut [f64],
            forcing: &mut [f64],
        ) -> Result<(), $crate::EvalError> {
            let qdot = $crate::fixed_mut::<N_SPEEDS>(qdot, "qdot")?;
            let forcing = $crate::fixed_mut::<N_SPEEDS>(forcing, "forcing")?;
            if mass.len() != N_SPEEDS * N_SPEEDS {
                return Err($crate::EvalError::WrongLength {
                    argument: "mass",
                    expected: N_SPEEDS * N_SPEEDS,
                    found: mass.len(),
                });
            }
            let x = $crate::fixed(x, "x")?;
            let tm = terms(
                t,
                x,
                $crate::fixed(p, "p")?,
                $crate::fixed(inputs, "inputs")?,
            );
            qdot.copy_from_slice(&tm.qdot);
            forcing.copy_from_slice(&tm.forcing);
            for (row, values) in mass.chunks_exact_mut(N_SPEEDS.max(1)).zip(&tm.mass) {
                row.copy_from_slice(values);
            }
            Ok(())
        }

        /// `outputs` over slices.
        pub fn outputs_dyn(
            t: f64,
            x: &[f64],
            udot: &[f64],
            p: &[f64],
            inputs: &[f64],
            out: &mut [f64],
        ) -> Result<(), $crate::EvalError> {
            let out = $crate::fixed_mut::<N_OUTPUTS>(out, "out")?;
            *out = outputs(
                t,
                $crate::fixed(x, "x")?,
                $crate::fixed(udot, "udot")?,
                $crate::fixed(p, "p")?,
                $crate::fixed(inputs, "inputs")?,
            );
            Ok(())
        }

        /// `switches` over slices.
        pub fn switches_dyn(
            t: f64,
            x: &[f64],
            p: &[f64],
            inputs: &[f64],
            g: &mut [f64],
        ) -> Result<(), $crate::EvalError> {
            let g = $crate::fixed_mut::<N_SWITCHES>(g, "g")?;
            *g = switches(
                t,
                $crate::fixed(x, "x")?,
                $crate::fixed(p, "p")?,
                $crate::fixed(inputs, "inputs")?,
            );
            Ok(())
        }

        /// `constraints` over slices.
        pub fn constraints_dyn(
            t: f64,
            x: &[f64],
            p: &[f64],
            inputs: &[f64],
            g: &mut [f64],
        ) -> Result<(), $crate::EvalError> {
            let g = $crate::fixed_mut::<N_CONSTRAINTS>(g, "g")?;
            *g = constraints(
                t,
                $crate::fixed(x, "x")?,
                $crate::fixed(p, "p")?,
                $crate::fixed(inputs, "inputs")?,
            );
            Ok(())
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lengths_are_checked_and_named() {
        let v = [1.0, 2.0, 3.0];
        assert_eq!(fixed::<3>(&v, "x"), Ok(&v));
        assert_eq!(
            fixed::<2>(&v, "p"),
            Err(EvalError::WrongLength {
                argument: "p",
                expected: 2,
                found: 3
            })
        );
        let mut w = [0.0; 2];
        assert!(fixed_mut::<2>(&mut w, "dx").is_ok());
        let e = fixed_mut::<4>(&mut w, "dx").unwrap_err();
        assert_eq!(
            e.to_string(),
            "argument `dx` has 2 values; the model needs 4"
        );
    }
}
