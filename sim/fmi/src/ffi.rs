//! The FMI 2.0 C interface: every `fmi2*` function of Model Exchange and Co-Simulation,
//! each a thin wrapper that checks the importer's pointers and calls the safe
//! [`Instance`].
//!
//! # Why this module may use `unsafe`
//!
//! The FMI standard is a C interface: the importer passes an opaque instance pointer
//! (which this module created with `Box::into_raw` in `fmi2Instantiate`), arrays as
//! pointer and length, strings as C strings, and a logger as a variadic C function. Reading
//! them needs `unsafe`; nothing else in the workspace does. The rules kept here:
//!
//! - an instance pointer is only dereferenced after a null check, and is valid from
//!   `fmi2Instantiate` to `fmi2FreeInstance` by the standard's contract with the importer;
//! - an array is only read or written after a null check (a zero-length one is never
//!   touched), with the length the importer gives, as the standard specifies;
//! - no panic crosses the C boundary: each call runs under `catch_unwind` and a panic is
//!   reported as `fmi2Fatal`;
//! - the model table is the static `KANESIM_FMU_MODEL` that the FMU's crate defines
//!   (a safe static: a plain Rust value, read-only).
//!
//! Functions the FMUs do not support (FMU state, directional derivatives, output
//! derivatives, non-real variables: the models have none) answer `fmi2Error` with a
//! logged reason, as the standard allows when the capability flags say so.

use std::ffi::{CStr, CString, c_char, c_int, c_uint, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};

use crate::cosim::do_step;
use crate::instance::{FmiError, FmuKind, Instance, Phase};
use crate::model::Model;

unsafe extern "Rust" {
    /// The model table, defined (with `#[unsafe(no_mangle)]`) by the FMU's crate.
    safe static KANESIM_FMU_MODEL: Model;
}

type Status = c_int;
const OK: Status = 0;
const WARNING: Status = 1;
const ERROR: Status = 3;
const FATAL: Status = 4;

type Boolean = c_int;
type Component = *mut c_void;
type ValueReference = c_uint;

/// The importer's logger: `(environment, instance name, status, category, format, ...)`.
type Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);

/// `fmi2CallbackFunctions`.
#[repr(C)]
pub struct CallbackFunctions {
    logger: Option<Logger>,
    allocate_memory: Option<unsafe extern "C" fn(usize, usize) -> *mut c_void>,
    free_memory: Option<unsafe extern "C" fn(*mut c_void)>,
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    component_environment: *mut c_void,
}

/// `fmi2EventInfo`.
#[repr(C)]
pub struct EventInfo {
    new_discrete_states_needed: Boolean,
    terminate_simulation: Boolean,
    nominals_of_continuous_states_changed: Boolean,
    values_of_continuous_states_changed: Boolean,
    next_event_time_defined: Boolean,
    next_event_time: f64,
}

/// What `fmi2Instantiate` allocates: the instance and what logging needs.
struct Wrapper {
    instance: Instance,
    name: CString,
    logger: Option<Logger>,
    environment: *mut c_void,
    logging: bool,
}

impl Wrapper {
    fn log(&self, status: Status, category: &str, message: &str) {
        if !self.logging && status == OK {
            return;
        }
        let Some(logger) = self.logger else { return };
        let (Ok(category), Ok(message)) = (CString::new(category), CString::new(message)) else {
            return;
        };
        // SAFETY: the importer gave this logger for this instance; the format "%s" takes
        // exactly the one C string passed, and every pointer outlives the call.
        unsafe {
            logger(
                self.environment,
                self.name.as_ptr(),
                status,
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }

    /// Reports an error (the instance moves to `Failed`) and returns its status.
    fn fail(&mut self, error: &FmiError) -> Status {
        self.instance.phase = Phase::Failed;
        self.log(ERROR, "logStatusError", &error.message);
        ERROR
    }

    fn status(&mut self, result: Result<(), FmiError>) -> Status {
        match result {
            Ok(()) => OK,
            Err(e) => self.fail(&e),
        }
    }
}

/// The instance behind `c`, `None` for a null pointer.
///
/// # Safety
/// `c` is null or an instance from `fmi2Instantiate` not yet freed, used by no other
/// call at the same time (the FMI contract).
unsafe fn wrapper<'a>(c: Component) -> Option<&'a mut Wrapper> {
    // SAFETY: a non-null component is one this module returned from fmi2Instantiate and
    // the importer has not freed; FMI calls on one instance are not concurrent, so this
    // is the only reference for the call's duration.
    unsafe { c.cast::<Wrapper>().as_mut() }
}

/// Runs `f` on the instance: `fmi2Error` for a null instance, `fmi2Fatal` if `f`
/// panicked (no panic crosses the C boundary).
fn guard(w: Option<&mut Wrapper>, f: impl FnOnce(&mut Wrapper) -> Status) -> Status {
    let Some(w) = w else { return ERROR };
    catch_unwind(AssertUnwindSafe(|| f(w))).unwrap_or(FATAL)
}

/// The slice behind `(ptr, n)`, empty when `n` is 0; `None` for a null pointer with
/// `n > 0`.
///
/// # Safety
/// `ptr` must point to `n` readable values (the FMI contract).
unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: the caller's contract: `n` readable values at `ptr`.
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// Like [`slice`], writable.
///
/// # Safety
/// `ptr` must point to `n` writable values (the FMI contract).
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: the caller's contract: `n` writable values at `ptr`, not aliased.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

fn null_array(w: &mut Wrapper, what: &str) -> Status {
    w.fail(&FmiError::new(format!("{what}: null array")))
}

/// `fmi2GetTypesPlatform`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    c"default".as_ptr()
}

/// `fmi2GetVersion`.
#[unsafe(no_mangle)]
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    c"2.0".as_ptr()
}

/// `fmi2Instantiate`: null for a wrong GUID or interface type.
///
/// # Safety
/// The strings are null or valid C strings and `functions` is null or points to the
/// importer's callbacks (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Instantiate(
    instance_name: *const c_char,
    fmu_type: c_int,
    guid: *const c_char,
    _resource_location: *const c_char,
    functions: *const CallbackFunctions,
    _visible: Boolean,
    logging_on: Boolean,
) -> Component {
    let model: &'static Model = &KANESIM_FMU_MODEL;
    // SAFETY: null or a valid C string, by the FMI contract.
    let text = |p: *const c_char| (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) });
    let name = text(instance_name).map_or_else(|| c"kanesim".to_owned(), CStr::to_owned);
    // SAFETY: null or the importer's callback structure, by the FMI contract.
    let callbacks = unsafe { functions.as_ref() };
    let mut wrapper = Wrapper {
        instance: Instance::new(model, FmuKind::ModelExchange),
        name,
        logger: callbacks.and_then(|f| f.logger),
        environment: callbacks.map_or(std::ptr::null_mut(), |f| f.component_environment),
        logging: logging_on != 0,
    };
    let kind = match fmu_type {
        0 => FmuKind::ModelExchange,
        1 => FmuKind::CoSimulation,
        other => {
            wrapper.log(ERROR, "logStatusError", &format!("unknown fmuType {other}"));
            return std::ptr::null_mut();
        }
    };
    let given = text(guid).map(|g| g.to_string_lossy().into_owned());
    if given.as_deref() != Some(model.guid) {
        wrapper.log(
            ERROR,
            "logStatusError",
            &format!("GUID {given:?} is not this FMU's {}", model.guid),
        );
        return std::ptr::null_mut();
    }
    wrapper.instance = Instance::new(model, kind);
    Box::into_raw(Box::new(wrapper)).cast()
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` is null or an instance from `fmi2Instantiate`, not used afterwards.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeInstance(c: Component) {
    if !c.is_null() {
        // SAFETY: created by Box::into_raw in fmi2Instantiate; the importer frees it once.
        drop(unsafe { Box::from_raw(c.cast::<Wrapper>()) });
    }
}

/// `fmi2SetDebugLogging`: turns the informational messages on or off.
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Component,
    logging_on: Boolean,
    _n: usize,
    _categories: *const *const c_char,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        w.logging = logging_on != 0;
        OK
    })
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Component,
    tolerance_defined: Boolean,
    tolerance: f64,
    start_time: f64,
    _stop_time_defined: Boolean,
    _stop_time: f64,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        let tol = (tolerance_defined != 0).then_some(tolerance);
        let r = w.instance.setup_experiment(tol, start_time);
        w.status(r)
    })
}

/// `fmi2EnterInitializationMode`.
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Component) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        let r = w.instance.enter(Phase::Initialization);
        w.status(r)
    })
}

/// `fmi2ExitInitializationMode`: Model Exchange goes to event mode, Co-Simulation to
/// step mode.
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Component) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        let to = match w.instance.kind {
            FmuKind::ModelExchange => Phase::Event,
            FmuKind::CoSimulation => Phase::Running,
        };
        let r = w.instance.enter(to);
        w.status(r)
    })
}

/// `fmi2Terminate`.
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Terminate(c: Component) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        let r = w.instance.enter(Phase::Terminated);
        w.status(r)
    })
}

/// `fmi2Reset`.
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2Reset(c: Component) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        w.instance.reset();
        OK
    })
}

/// `fmi2GetReal`.
///
/// # Safety
/// `vr` and `value` point to `n` values each (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetReal(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *mut f64,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        // SAFETY: the FMI contract: `n` references and `n` writable reals.
        let (Some(vr), Some(value)) = (unsafe { slice(vr, n) }, unsafe { slice_mut(value, n) })
        else {
            return null_array(w, "fmi2GetReal");
        };
        for (r, v) in vr.iter().zip(value.iter_mut()) {
            match w.instance.get(*r) {
                Ok(x) => *v = x,
                Err(e) => return w.fail(&e),
            }
        }
        OK
    })
}

/// `fmi2SetReal`.
///
/// # Safety
/// `vr` and `value` point to `n` values each (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetReal(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    value: *const f64,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        // SAFETY: the FMI contract: `n` references and `n` reals.
        let (Some(vr), Some(value)) = (unsafe { slice(vr, n) }, unsafe { slice(value, n) }) else {
            return null_array(w, "fmi2SetReal");
        };
        for (r, v) in vr.iter().zip(value) {
            if let Err(e) = w.instance.set(*r, *v) {
                return w.fail(&e);
            }
        }
        OK
    })
}

/// `fmi2GetInteger`, `fmi2GetBoolean`, `fmi2SetInteger`, `fmi2SetBoolean`: the models
/// have no integer or boolean variables, so only an empty request succeeds.
///
/// # Safety
/// As [`wrapper`].
unsafe fn no_variables_of_type(c: Component, n: usize, call: &str) -> Status {
    // SAFETY: the caller's contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        if n == 0 {
            OK
        } else {
            w.fail(&FmiError::new(format!(
                "{call}: the model has no variables of this type"
            )))
        }
    })
}

/// `fmi2GetInteger` (the model has no integer variables).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Component,
    _vr: *const ValueReference,
    n: usize,
    _value: *mut c_int,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { no_variables_of_type(c, n, "fmi2GetInteger") }
}

/// `fmi2GetBoolean` (the model has no boolean variables).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Component,
    _vr: *const ValueReference,
    n: usize,
    _value: *mut Boolean,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { no_variables_of_type(c, n, "fmi2GetBoolean") }
}

/// `fmi2GetString` (the model has no string variables).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetString(
    c: Component,
    _vr: *const ValueReference,
    n: usize,
    _value: *mut *const c_char,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { no_variables_of_type(c, n, "fmi2GetString") }
}

/// `fmi2SetInteger` (the model has no integer variables).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Component,
    _vr: *const ValueReference,
    n: usize,
    _value: *const c_int,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { no_variables_of_type(c, n, "fmi2SetInteger") }
}

/// `fmi2SetBoolean` (the model has no boolean variables).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Component,
    _vr: *const ValueReference,
    n: usize,
    _value: *const Boolean,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { no_variables_of_type(c, n, "fmi2SetBoolean") }
}

/// `fmi2SetString` (the model has no string variables).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetString(
    c: Component,
    _vr: *const ValueReference,
    n: usize,
    _value: *const *const c_char,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { no_variables_of_type(c, n, "fmi2SetString") }
}

/// Logs that `call` is not supported and answers `fmi2Error`.
///
/// # Safety
/// As [`wrapper`].
unsafe fn unsupported(c: Component, call: &str) -> Status {
    // SAFETY: the caller's contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        w.log(
            ERROR,
            "logStatusError",
            &format!("{call} is not supported by this FMU"),
        );
        ERROR
    })
}

/// `fmi2GetFMUstate` (not supported: `canGetAndSetFMUstate="false"`).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Component, _state: *mut *mut c_void) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { unsupported(c, "fmi2GetFMUstate") }
}

/// `fmi2SetFMUstate` (not supported).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Component, _state: *mut c_void) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { unsupported(c, "fmi2SetFMUstate") }
}

/// `fmi2FreeFMUstate` (not supported).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2FreeFMUstate(c: Component, _state: *mut *mut c_void) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { unsupported(c, "fmi2FreeFMUstate") }
}

/// `fmi2SerializedFMUstateSize` (not supported: `canSerializeFMUstate="false"`).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Component,
    _state: *mut c_void,
    _size: *mut usize,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { unsupported(c, "fmi2SerializedFMUstateSize") }
}

/// `fmi2SerializeFMUstate` (not supported).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Component,
    _state: *mut c_void,
    _bytes: *mut c_char,
    _size: usize,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { unsupported(c, "fmi2SerializeFMUstate") }
}

/// `fmi2DeSerializeFMUstate` (not supported).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Component,
    _bytes: *const c_char,
    _size: usize,
    _state: *mut *mut c_void,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { unsupported(c, "fmi2DeSerializeFMUstate") }
}

/// `fmi2GetDirectionalDerivative` (not supported:
/// `providesDirectionalDerivative="false"`).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Component,
    _unknowns: *const ValueReference,
    _n_unknowns: usize,
    _knowns: *const ValueReference,
    _n_knowns: usize,
    _dv_known: *const f64,
    _dv_unknown: *mut f64,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { unsupported(c, "fmi2GetDirectionalDerivative") }
}

// ---- Model Exchange ----

/// `fmi2EnterEventMode`.
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterEventMode(c: Component) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        let r = w.instance.enter(Phase::Event);
        w.status(r)
    })
}

/// `fmi2NewDiscreteStates`: the models have no discrete states and no time events.
///
/// # Safety
/// `info` points to the importer's event-info structure.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2NewDiscreteStates(c: Component, info: *mut EventInfo) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        // SAFETY: null or the importer's writable structure, by the FMI contract.
        let Some(info) = (unsafe { info.as_mut() }) else {
            return null_array(w, "fmi2NewDiscreteStates");
        };
        *info = EventInfo {
            new_discrete_states_needed: 0,
            terminate_simulation: 0,
            nominals_of_continuous_states_changed: 0,
            values_of_continuous_states_changed: 0,
            next_event_time_defined: 0,
            next_event_time: 0.0,
        };
        OK
    })
}

/// `fmi2EnterContinuousTimeMode`.
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(c: Component) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        let r = w.instance.enter(Phase::Running);
        w.status(r)
    })
}

/// `fmi2CompletedIntegratorStep`: never an event, never a request to stop.
///
/// # Safety
/// The two flags point to writable booleans.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
    c: Component,
    _no_set_prior_state: Boolean,
    enter_event_mode: *mut Boolean,
    terminate_simulation: *mut Boolean,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        // SAFETY: null or the importer's writable booleans, by the FMI contract.
        let flags = unsafe { (enter_event_mode.as_mut(), terminate_simulation.as_mut()) };
        let (Some(event), Some(stop)) = flags else {
            return null_array(w, "fmi2CompletedIntegratorStep");
        };
        *event = 0;
        *stop = 0;
        OK
    })
}

/// `fmi2SetTime`.
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetTime(c: Component, time: f64) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        w.instance.set_time(time);
        OK
    })
}

/// `fmi2SetContinuousStates`.
///
/// # Safety
/// `x` points to `n` reals.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetContinuousStates(c: Component, x: *const f64, n: usize) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        // SAFETY: the FMI contract: `n` reals at `x`.
        let Some(x) = (unsafe { slice(x, n) }) else {
            return null_array(w, "fmi2SetContinuousStates");
        };
        let r = w.instance.set_states(x);
        w.status(r)
    })
}

/// `fmi2GetContinuousStates`.
///
/// # Safety
/// `x` points to `n` writable reals.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetContinuousStates(c: Component, x: *mut f64, n: usize) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        // SAFETY: the FMI contract: `n` writable reals at `x`.
        let Some(x) = (unsafe { slice_mut(x, n) }) else {
            return null_array(w, "fmi2GetContinuousStates");
        };
        if n != w.instance.states.len() {
            return w.fail(&FmiError::new(format!(
                "fmi2GetContinuousStates: {n} states asked, the model has {}",
                w.instance.states.len()
            )));
        }
        x.copy_from_slice(&w.instance.states);
        OK
    })
}

/// `fmi2GetDerivatives`.
///
/// # Safety
/// `dx` points to `n` writable reals.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetDerivatives(c: Component, dx: *mut f64, n: usize) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        // SAFETY: the FMI contract: `n` writable reals at `dx`.
        let Some(dx) = (unsafe { slice_mut(dx, n) }) else {
            return null_array(w, "fmi2GetDerivatives");
        };
        let r = match w.instance.derivatives() {
            Ok(d) if d.len() == n => {
                dx.copy_from_slice(d);
                Ok(())
            }
            Ok(d) => Err(FmiError::new(format!(
                "fmi2GetDerivatives: {n} derivatives asked, the model has {}",
                d.len()
            ))),
            Err(e) => Err(e),
        };
        w.status(r)
    })
}

/// `fmi2GetEventIndicators`: the models have none.
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetEventIndicators(c: Component, _z: *mut f64, n: usize) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { no_variables_of_type(c, n, "fmi2GetEventIndicators") }
}

/// `fmi2GetNominalsOfContinuousStates`: 1 for every state.
///
/// # Safety
/// `nominals` points to `n` writable reals.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
    c: Component,
    nominals: *mut f64,
    n: usize,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        // SAFETY: the FMI contract: `n` writable reals at `nominals`.
        let Some(nominals) = (unsafe { slice_mut(nominals, n) }) else {
            return null_array(w, "fmi2GetNominalsOfContinuousStates");
        };
        nominals.fill(1.0);
        OK
    })
}

// ---- Co-Simulation ----

/// `fmi2SetRealInputDerivatives`: first derivatives of inputs, used to extrapolate them
/// linearly over the next step (`canInterpolateInputs="true"`).
///
/// # Safety
/// `vr`, `order` and `value` point to `n` values each.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Component,
    vr: *const ValueReference,
    n: usize,
    order: *const c_int,
    value: *const f64,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        // SAFETY: the FMI contract: `n` references, orders and reals.
        let arrays = unsafe { (slice(vr, n), slice(order, n), slice(value, n)) };
        let (Some(vr), Some(order), Some(value)) = arrays else {
            return null_array(w, "fmi2SetRealInputDerivatives");
        };
        let layout = w.instance.layout();
        for ((r, k), v) in vr.iter().zip(order).zip(value) {
            let input = match layout.resolve(*r) {
                Some(crate::model::VarRef::Input(i)) => i,
                _ => {
                    return w.fail(&FmiError::new(format!(
                        "fmi2SetRealInputDerivatives: value reference {r} is not an input"
                    )));
                }
            };
            match *k {
                1 => w.instance.input_rates[input] = *v,
                // Higher derivatives are accepted and not used (maxOutputDerivativeOrder
                // concerns outputs; inputs are extrapolated to first order).
                k if k > 1 => w.log(
                    WARNING,
                    "logStatusWarning",
                    "input derivative order > 1 ignored",
                ),
                k => {
                    return w.fail(&FmiError::new(format!(
                        "fmi2SetRealInputDerivatives: order {k} must be >= 1"
                    )));
                }
            }
        }
        OK
    })
}

/// `fmi2GetRealOutputDerivatives` (not supported: `maxOutputDerivativeOrder="0"`).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Component,
    _vr: *const ValueReference,
    _n: usize,
    _order: *const c_int,
    _value: *mut f64,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { unsupported(c, "fmi2GetRealOutputDerivatives") }
}

/// `fmi2DoStep`: integrates over `[t, t + h]` with kanesim's DOPRI5.
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2DoStep(
    c: Component,
    t: f64,
    h: f64,
    _no_set_prior_state: Boolean,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    let w = unsafe { wrapper(c) };
    guard(w, |w| {
        let r = do_step(&mut w.instance, t, h);
        w.status(r)
    })
}

/// `fmi2CancelStep` (steps are synchronous: nothing to cancel).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2CancelStep(c: Component) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { unsupported(c, "fmi2CancelStep") }
}

/// `fmi2GetStatus` (steps are synchronous: no status to ask for).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStatus(c: Component, _kind: c_int, _value: *mut Status) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { unsupported(c, "fmi2GetStatus") }
}

/// `fmi2GetRealStatus` (not supported).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetRealStatus(c: Component, _kind: c_int, _value: *mut f64) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { unsupported(c, "fmi2GetRealStatus") }
}

/// `fmi2GetIntegerStatus` (not supported).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Component,
    _kind: c_int,
    _value: *mut c_int,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { unsupported(c, "fmi2GetIntegerStatus") }
}

/// `fmi2GetBooleanStatus` (not supported).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Component,
    _kind: c_int,
    _value: *mut Boolean,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { unsupported(c, "fmi2GetBooleanStatus") }
}

/// `fmi2GetStringStatus` (not supported).
///
/// # Safety
/// `c` is null or a live instance from `fmi2Instantiate` (the FMI contract).
#[unsafe(no_mangle)]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Component,
    _kind: c_int,
    _value: *mut *const c_char,
) -> Status {
    // SAFETY: `c` comes from the importer under the FMI contract.
    unsafe { unsupported(c, "fmi2GetStringStatus") }
}
