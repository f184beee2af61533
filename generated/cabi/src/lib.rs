//! kanesim's generated entry points for the n-link pendulum on a cart (n = 3 and 8)
//! behind a C ABI, for the C-to-C benchmark against PyDy's generated C
//! (`bench/peers/c_core.c`). Each function reads the state, parameters and input from
//! C arrays of the model's sizes and writes its results to C arrays; the work inside is
//! exactly the generated `terms` (M, f, q′) or `rhs` (with its sparse LDLᵀ solve).
#![allow(unsafe_code)] // the C ABI: raw pointers in, and `#[unsafe(no_mangle)]`

use generated::{pendulum_cart_3 as n3, pendulum_cart_8 as n8};

/// Defines `terms` and `rhs` for one model module.
macro_rules! entry_points {
    ($m:ident, $terms:ident, $rhs:ident) => {
        /// The generated `terms`: `qdot[N]`, `mass[N*N]` (row-major), `forcing[N]` at
        /// `x[2N]`, `p[N_PARAMS]`, `inputs[N_INPUTS]`.
        ///
        /// # Safety
        /// Every pointer must point to an array of the size stated above.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $terms(
            x: *const f64,
            p: *const f64,
            inputs: *const f64,
            qdot: *mut f64,
            mass: *mut f64,
            forcing: *mut f64,
        ) {
            // SAFETY: the caller passes arrays of the model's sizes (see above).
            let (x, p, inputs) = unsafe {
                (
                    &*x.cast::<[f64; $m::N_STATES]>(),
                    &*p.cast::<[f64; $m::N_PARAMS]>(),
                    &*inputs.cast::<[f64; $m::N_INPUTS]>(),
                )
            };
            let t = $m::terms(0.0, x, p, inputs);
            // SAFETY: as above, for the outputs.
            unsafe {
                *qdot.cast::<[f64; $m::N_SPEEDS]>() = t.qdot;
                *mass.cast::<[[f64; $m::N_SPEEDS]; $m::N_SPEEDS]>() = t.mass;
                *forcing.cast::<[f64; $m::N_SPEEDS]>() = t.forcing;
            }
        }

        /// The generated `rhs`: `dx[2N]` (q′ then u′) at `x[2N]`; returns the pivot
        /// index + 1 of a mass matrix that is not positive definite, else 0.
        ///
        /// # Safety
        /// Every pointer must point to an array of the model's size.
        #[unsafe(no_mangle)]
        pub unsafe extern "C" fn $rhs(
            x: *const f64,
            p: *const f64,
            inputs: *const f64,
            dx: *mut f64,
        ) -> i32 {
            // SAFETY: the caller passes arrays of the model's sizes (see above).
            let (x, p, inputs, dx) = unsafe {
                (
                    &*x.cast::<[f64; $m::N_STATES]>(),
                    &*p.cast::<[f64; $m::N_PARAMS]>(),
                    &*inputs.cast::<[f64; $m::N_INPUTS]>(),
                    &mut *dx.cast::<[f64; $m::N_STATES]>(),
                )
            };
            match $m::rhs(0.0, x, p, inputs, dx) {
                Ok(()) => 0,
                Err(e) => i32::try_from(e.speed).map_or(i32::MAX, |k| k.saturating_add(1)),
            }
        }
    };
}

entry_points!(n3, kanesim_pc3_terms, kanesim_pc3_rhs);
entry_points!(n8, kanesim_pc8_terms, kanesim_pc8_rhs);
