//! The generated module's `rhs` (the state derivative, from `terms` and `solve`) and its
//! error type. The slice interface over these functions (`rhs_dyn`, …) is not part of the
//! module: whoever includes it adds one (`model_registry::slice_interface!`).

use proc_macro2::TokenStream;
use quote::quote;

/// `SingularMass`, the error of `solve` and `rhs`.
pub(super) fn singular_mass() -> TokenStream {
    quote! {
        /// The mass matrix is not positive definite at the state: the pivot of speed
        /// `SPEEDS[speed]` was zero, negative or NaN (see `solve`).
        #[derive(Clone, Copy, Debug, PartialEq, Eq)]
        pub struct SingularMass {
            /// The speed whose pivot failed.
            pub speed: usize,
        }
    }
}

/// `rhs`, from `terms` and `solve`.
pub(super) fn rhs() -> TokenStream {
    quote! {
        /// The state derivative `[q', u']`, or the speed whose pivot showed the mass matrix
        /// is not positive definite.
        pub fn rhs(t: f64, x: &[f64; N_STATES], p: &[f64; N_PARAMS], inputs: &[f64; N_INPUTS], dx: &mut [f64; N_STATES]) -> Result<(), SingularMass> {
            let terms = terms(t, x, p, inputs);
            let udot = solve(&terms.mass, &terms.forcing)?;
            dx[..N_SPEEDS].copy_from_slice(&terms.qdot);
            dx[N_SPEEDS..].copy_from_slice(&udot);
            Ok(())
        }
    }
}
