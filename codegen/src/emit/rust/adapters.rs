//! The generated module's `rhs` (the state derivative, from `terms` and `solve`) and its
//! slice adapters for the registry.

use proc_macro2::TokenStream;
use quote::quote;

/// `rhs`, `rhs_dyn`, `terms_dyn`, `outputs_dyn` and `switches_dyn`.
pub(super) fn adapters() -> TokenStream {
    quote! {
        /// The state derivative `[q', u']`; `Err(k)` if the mass matrix is not positive
        /// definite (the pivot of speed `k` was not positive, see `solve`).
        pub fn rhs(t: f64, x: &[f64; N_STATES], p: &[f64; N_PARAMS], inputs: &[f64; N_INPUTS], dx: &mut [f64; N_STATES]) -> Result<(), usize> {
            let terms = terms(t, x, p, inputs);
            let udot = solve(&terms.mass, &terms.forcing)?;
            dx[..N_SPEEDS].copy_from_slice(&terms.qdot);
            dx[N_SPEEDS..].copy_from_slice(&udot);
            Ok(())
        }

        /// `rhs` over slices (for the registry); `Err` on a size mismatch or a singular
        /// mass matrix.
        pub fn rhs_dyn(t: f64, x: &[f64], p: &[f64], inputs: &[f64], dx: &mut [f64]) -> Result<(), usize> {
            let (Ok(x), Ok(p), Ok(inputs), Ok(dx)) = (
                <&[f64; N_STATES]>::try_from(x),
                <&[f64; N_PARAMS]>::try_from(p),
                <&[f64; N_INPUTS]>::try_from(inputs),
                <&mut [f64; N_STATES]>::try_from(dx),
            ) else {
                return Err(usize::MAX);
            };
            rhs(t, x, p, inputs, dx)
        }

        /// `terms` over slices (for the registry): the mass matrix row-major.
        pub fn terms_dyn(t: f64, x: &[f64], p: &[f64], inputs: &[f64], qdot: &mut [f64], mass: &mut [f64], forcing: &mut [f64]) -> Result<(), usize> {
            let (Ok(x), Ok(p), Ok(inputs)) = (
                <&[f64; N_STATES]>::try_from(x),
                <&[f64; N_PARAMS]>::try_from(p),
                <&[f64; N_INPUTS]>::try_from(inputs),
            ) else {
                return Err(usize::MAX);
            };
            if qdot.len() != N_SPEEDS || forcing.len() != N_SPEEDS || mass.len() != N_SPEEDS * N_SPEEDS {
                return Err(usize::MAX);
            }
            let tm = terms(t, x, p, inputs);
            qdot.copy_from_slice(&tm.qdot);
            forcing.copy_from_slice(&tm.forcing);
            for (r, row) in tm.mass.iter().enumerate() {
                mass[r * N_SPEEDS..(r + 1) * N_SPEEDS].copy_from_slice(row);
            }
            Ok(())
        }

        /// `outputs` over slices (for the registry).
        pub fn outputs_dyn(t: f64, x: &[f64], udot: &[f64], p: &[f64], inputs: &[f64], out: &mut [f64]) -> Result<(), usize> {
            let (Ok(x), Ok(udot), Ok(p), Ok(inputs)) = (
                <&[f64; N_STATES]>::try_from(x),
                <&[f64; N_SPEEDS]>::try_from(udot),
                <&[f64; N_PARAMS]>::try_from(p),
                <&[f64; N_INPUTS]>::try_from(inputs),
            ) else {
                return Err(usize::MAX);
            };
            if out.len() != N_OUTPUTS {
                return Err(usize::MAX);
            }
            out.copy_from_slice(&outputs(t, x, udot, p, inputs));
            Ok(())
        }

        /// `switches` over slices (for the registry).
        pub fn switches_dyn(t: f64, x: &[f64], p: &[f64], inputs: &[f64], g: &mut [f64]) -> Result<(), usize> {
            let (Ok(x), Ok(p), Ok(inputs)) = (
                <&[f64; N_STATES]>::try_from(x),
                <&[f64; N_PARAMS]>::try_from(p),
                <&[f64; N_INPUTS]>::try_from(inputs),
            ) else {
                return Err(usize::MAX);
            };
            if g.len() != N_SWITCHES {
                return Err(usize::MAX);
            }
            g.copy_from_slice(&switches(t, x, p, inputs));
            Ok(())
        }
    }
}
