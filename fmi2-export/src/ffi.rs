//! The FMI 2.0 co-simulation C API: thin shims that null-check pointers, turn them into slices
//! and strings, and forward to [`Instance`]. Each is wrapped in `catch_unwind`: a panic is
//! logged and returned as `fmi2Fatal`, and never unwinds into the master.
//!
//! The functions here carry the FMI names and C signatures but are not exported themselves: a
//! model crate (a `cdylib`) invokes [`crate::export_fmi2!`] once with its models, which emits
//! the `#[no_mangle]` symbols forwarding here, [`instantiate`] choosing the model by GUID among
//! them. The signatures use the C types of `fmi-sys`; the macro checks every exported symbol
//! against the header's function types at compile time (`const _: fmi2DoStepTYPE =
//! Some(fmi2DoStep)` etc.).
//!
//! Model-exchange functions are not exported: the FMUs declare co-simulation only, and
//! `fmi2Instantiate` refuses `fmi2ModelExchange`.

#![allow(non_snake_case)] // the FMI function and parameter names

use std::ffi::{c_char, c_void, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};

use fmi_sys::fmi2::*;

use crate::instance::{Call, Fmi2Status, Instance, LogSink, Refusal};
use crate::model::ModelEntry;

/// The FMI 2.0 C types (`fmi-sys`), for the signatures [`crate::export_fmi2!`] emits.
pub use fmi_sys::fmi2 as sys;

/// Forwards layer messages to the master's `fmi2CallbackLogger`.
struct CLogger {
    logger: unsafe extern "C" fn(
        fmi2ComponentEnvironment,
        fmi2String,
        fmi2Status,
        fmi2String,
        fmi2String,
        ...
    ),
    env: fmi2ComponentEnvironment,
    name: CString,
}

fn c_text(s: &str) -> CString {
    // An interior NUL cannot be passed to C; it never occurs in the layer's own messages.
    CString::new(s.replace('\0', " ")).unwrap_or_default()
}

impl LogSink for CLogger {
    fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        let category = c_text(category);
        let message = c_text(message);
        // SAFETY: the master guarantees the logger stays callable for the instance's lifetime;
        // the message goes through "%s" so that it is never read as a format string.
        unsafe {
            (self.logger)(
                self.env,
                self.name.as_ptr(),
                to_c(status),
                category.as_ptr(),
                c"%s".as_ptr(),
                message.as_ptr(),
            );
        }
    }
}

fn to_c(s: Fmi2Status) -> fmi2Status {
    match s {
        Fmi2Status::Ok => fmi2Status_fmi2OK,
        Fmi2Status::Warning => fmi2Status_fmi2Warning,
        Fmi2Status::Discard => fmi2Status_fmi2Discard,
        Fmi2Status::Error => fmi2Status_fmi2Error,
        Fmi2Status::Fatal => fmi2Status_fmi2Fatal,
    }
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

/// Runs `f` on the instance behind `c`, catching panics.
///
/// # Safety
/// `c` is null or a pointer returned by [`fmi2Instantiate`] and not yet freed.
unsafe fn with_instance(
    c: fmi2Component,
    function: &str,
    f: impl FnOnce(&mut Instance) -> Result<(), Refusal>,
) -> fmi2Status {
    if c.is_null() {
        return fmi2Status_fmi2Error;
    }
    // SAFETY: by the contract above, `c` points to a live `Instance` used by one thread at a time.
    let instance = unsafe { &mut *c.cast::<Instance>() };
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        let result = f(instance);
        instance.finish(function, result)
    }));
    match outcome {
        Ok(status) => to_c(status),
        Err(payload) => {
            let text = panic_text(payload.as_ref());
            let _ = catch_unwind(AssertUnwindSafe(|| {
                instance.poison();
                instance.log(
                    Fmi2Status::Fatal,
                    "logStatusFatal",
                    &format!(
                        "{function}: internal error ({text}); the instance can only be freed."
                    ),
                );
            }));
            fmi2Status_fmi2Fatal
        }
    }
}

/// A slice from a C array; `None` if the pointer is null while `n > 0`.
///
/// # Safety
/// A non-null `ptr` points to `n` valid elements.
unsafe fn slice<'a, T>(ptr: *const T, n: usize) -> Option<&'a [T]> {
    if n == 0 {
        Some(&[])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: by the contract above.
        Some(unsafe { std::slice::from_raw_parts(ptr, n) })
    }
}

/// # Safety
/// As [`slice`], for writing.
unsafe fn slice_mut<'a, T>(ptr: *mut T, n: usize) -> Option<&'a mut [T]> {
    if n == 0 {
        Some(&mut [])
    } else if ptr.is_null() {
        None
    } else {
        // SAFETY: by the contract above.
        Some(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
    }
}

fn null_array() -> Refusal {
    Refusal::error("A required array argument is a null pointer.")
}

/// # Safety
/// `s` is null or a NUL-terminated string.
unsafe fn string_arg<'a>(s: fmi2String) -> Option<&'a str> {
    if s.is_null() {
        None
    } else {
        // SAFETY: by the contract above.
        unsafe { CStr::from_ptr(s) }.to_str().ok()
    }
}

/// `fmi2GetTypesPlatform`.
pub extern "C" fn fmi2GetTypesPlatform() -> *const c_char {
    fmi2TypesPlatform.as_ptr().cast()
}

/// `fmi2GetVersion`.
pub extern "C" fn fmi2GetVersion() -> *const c_char {
    fmi2Version.as_ptr().cast()
}

/// Logs an instantiation refusal through the master's logger, if there is one.
fn refuse_instantiation(logger: Option<&CLogger>, message: &str) -> fmi2Component {
    if let Some(l) = logger {
        l.log(
            Fmi2Status::Error,
            "logStatusError",
            &format!("fmi2Instantiate: {message}"),
        );
    }
    std::ptr::null_mut()
}

/// `fmi2Instantiate`: selects the model by GUID among `models`, those this library serves.
///
/// # Safety
/// Pointer arguments are null or valid as the FMI 2.0 standard requires.
#[allow(clippy::too_many_arguments)] // the FMI signature, plus the models
pub unsafe fn instantiate(
    models: &[ModelEntry],
    instanceName: fmi2String,
    fmuType: fmi2Type,
    fmuGUID: fmi2String,
    _fmuResourceLocation: fmi2String,
    functions: *const fmi2CallbackFunctions,
    _visible: fmi2Boolean,
    loggingOn: fmi2Boolean,
) -> fmi2Component {
    let outcome = catch_unwind(AssertUnwindSafe(|| {
        if functions.is_null() {
            return std::ptr::null_mut();
        }
        // SAFETY: checked non-null; the master owns it for the instance's lifetime.
        let functions = unsafe { &*functions };
        // Without a logger no refusal could be explained: refuse silently, as the standard
        // makes the logger mandatory.
        let Some(logger) = functions.logger else {
            return std::ptr::null_mut();
        };
        // SAFETY: null or NUL-terminated, per the standard.
        let name = unsafe { string_arg(instanceName) }.unwrap_or("");
        let clog = CLogger {
            logger,
            env: functions.componentEnvironment,
            name: c_text(name),
        };
        if functions.allocateMemory.is_none() || functions.freeMemory.is_none() {
            return refuse_instantiation(
                Some(&clog),
                "Missing callback function: allocateMemory and freeMemory are required.",
            );
        }
        if name.is_empty() {
            return refuse_instantiation(Some(&clog), "Missing instance name.");
        }
        if fmuType != fmi2Type_fmi2CoSimulation {
            return refuse_instantiation(
                Some(&clog),
                "This FMU supports co-simulation only; fmi2ModelExchange is not supported.",
            );
        }
        // SAFETY: null or NUL-terminated, per the standard.
        let guid = unsafe { string_arg(fmuGUID) }.unwrap_or("");
        let Some(entry) = models.iter().find(|m| (m.info)().guid == guid) else {
            let known: Vec<String> = models
                .iter()
                .map(|m| {
                    let info = (m.info)();
                    format!("{} {}", info.description.model_identifier, info.guid)
                })
                .collect();
            return refuse_instantiation(
                Some(&clog),
                &format!(
                    "Wrong GUID `{guid}`; this library serves {}.",
                    known.join(", ")
                ),
            );
        };
        let instance = Instance::new(name, *entry, loggingOn != 0, Box::new(clog));
        Box::into_raw(Box::new(instance)).cast::<c_void>()
    }));
    outcome.unwrap_or(std::ptr::null_mut())
}

/// `fmi2FreeInstance`.
///
/// # Safety
/// `c` is null or an instance from `fmi2Instantiate` ([`instantiate`]), freed only once.
pub unsafe extern "C" fn fmi2FreeInstance(c: fmi2Component) {
    if c.is_null() {
        return;
    }
    // SAFETY: by the contract above, `c` came from `Box::into_raw` of an `Instance`.
    let boxed = unsafe { Box::from_raw(c.cast::<Instance>()) };
    let _ = catch_unwind(AssertUnwindSafe(move || drop(boxed)));
}

/// Defines one C entry that works on an instance: `$name(c, $args...)`, whose body runs with
/// the instance bound to `$i` through [`with_instance`] (null `c` refused, panics caught, the
/// outcome logged under the function's name).
macro_rules! shim {
    ($(#[$doc:meta])* $name:ident($($arg:ident: $ty:ty),* $(,)?) |$i:pat_param| $body:expr) => {
        $(#[$doc])*
        ///
        /// # Safety
        /// `c` is null or a live instance from `fmi2Instantiate` ([`instantiate`]); the other
        /// pointers are null or valid as the FMI 2.0 standard requires (an array holds as
        /// many elements as its count says).
        pub unsafe extern "C" fn $name(c: fmi2Component $(, $arg: $ty)*) -> fmi2Status {
            // SAFETY: forwarded contracts.
            unsafe { with_instance(c, stringify!($name), |$i| $body) }
        }
    };
}

/// An entry without arguments that calls the instance method of the same name.
macro_rules! simple_call {
    ($name:ident, $method:ident) => {
        shim!(
            #[doc = concat!("`", stringify!($name), "`.")]
            $name()
                | i
                | i.$method()
        );
    };
}

/// A Get or Set of `nvr` typed values: the value references and the values (`$view`: `slice`
/// to read them, `slice_mut` to write them) are passed to `$f` with the instance.
macro_rules! array_call {
    ($name:ident($ptr:ty) $view:ident => $f:path) => {
        shim! {
            #[doc = concat!("`", stringify!($name), "`.")]
            $name(vr: *const fmi2ValueReference, nvr: usize, value: $ptr) |i| {
                let vrs = slice(vr, nvr).ok_or_else(null_array)?;
                $f(i, vrs, $view(value, nvr).ok_or_else(null_array)?)
            }
        }
    };
}

/// A status query: without a kind, there is never a status to give (`fmi2Discard`); with
/// one, the status of that kind is `$value`, any other kind has none.
macro_rules! status_call {
    ($(#[$doc:meta])* $name:ident($ty:ty)) => {
        shim! {
            $(#[$doc])*
            $name(_s: fmi2StatusKind, _value: *mut $ty) |i| {
                i.check(Call::GetStatus)?;
                Err(no_pending())
            }
        }
    };
    ($(#[$doc:meta])* $name:ident($ty:ty) $kind:ident => |$i:ident| $value:expr) => {
        shim! {
            $(#[$doc])*
            $name(s: fmi2StatusKind, value: *mut $ty) |$i| {
                let v: $ty = $value;
                if s != $kind {
                    return Err(no_pending());
                }
                *value.as_mut().ok_or_else(null_array)? = v;
                Ok(())
            }
        }
    };
}

shim! {
    /// `fmi2SetDebugLogging`.
    fmi2SetDebugLogging(loggingOn: fmi2Boolean, nCategories: usize, categories: *const fmi2String) |i| {
        let raw = slice(categories, nCategories).ok_or_else(null_array)?;
        let mut names = Vec::with_capacity(raw.len());
        for &p in raw {
            names.push(string_arg(p).ok_or_else(|| {
                Refusal::error("A log category is a null pointer or not UTF-8.")
            })?);
        }
        i.set_debug_logging(loggingOn != 0, &names)
    }
}

shim! {
    /// `fmi2SetupExperiment`.
    fmi2SetupExperiment(
        _toleranceDefined: fmi2Boolean,
        _tolerance: fmi2Real,
        startTime: fmi2Real,
        stopTimeDefined: fmi2Boolean,
        stopTime: fmi2Real,
    ) |i| i.setup_experiment(startTime, (stopTimeDefined != 0).then_some(stopTime))
}

simple_call!(fmi2EnterInitializationMode, enter_initialization_mode);
simple_call!(fmi2ExitInitializationMode, exit_initialization_mode);
simple_call!(fmi2Terminate, terminate);
simple_call!(fmi2Reset, reset);

/// The instance's Booleans as `fmi2Boolean`s.
fn get_booleans(i: &mut Instance, vrs: &[u32], out: &mut [fmi2Boolean]) -> Result<(), Refusal> {
    let mut b = vec![false; out.len()];
    i.get_boolean(vrs, &mut b)?;
    for (o, v) in out.iter_mut().zip(b) {
        *o = fmi2Boolean::from(v);
    }
    Ok(())
}

/// `fmi2Boolean`s (any non-zero is true) to the instance.
fn set_booleans(i: &mut Instance, vrs: &[u32], values: &[fmi2Boolean]) -> Result<(), Refusal> {
    let b: Vec<bool> = values.iter().map(|&v| v != 0).collect();
    i.set_boolean(vrs, &b)
}

array_call!(fmi2GetReal(*mut fmi2Real) slice_mut => Instance::get_real);
array_call!(fmi2GetInteger(*mut fmi2Integer) slice_mut => Instance::get_integer);
array_call!(fmi2GetBoolean(*mut fmi2Boolean) slice_mut => get_booleans);
array_call!(fmi2SetReal(*const fmi2Real) slice => Instance::set_real);
array_call!(fmi2SetInteger(*const fmi2Integer) slice => Instance::set_integer);
array_call!(fmi2SetBoolean(*const fmi2Boolean) slice => set_booleans);

shim! {
    /// `fmi2GetString` (no String variables: any value reference is refused).
    fmi2GetString(vr: *const fmi2ValueReference, nvr: usize, _value: *mut fmi2String) |i| {
        i.string_access(Call::Get, slice(vr, nvr).ok_or_else(null_array)?)
    }
}

shim! {
    /// `fmi2SetString` (no String variables: any value reference is refused).
    fmi2SetString(vr: *const fmi2ValueReference, nvr: usize, _value: *const fmi2String) |i| {
        i.string_access(Call::Set, slice(vr, nvr).ok_or_else(null_array)?)
    }
}

/// What an `fmi2FMUstate` points to: a saved blob, tagged so that a foreign pointer is
/// recognised (as far as that is possible).
struct SavedState {
    tag: u64,
    blob: Vec<u8>,
}

/// "AFMUSTAT" in ASCII.
const STATE_TAG: u64 = 0x4146_4d55_5354_4154;

/// # Safety
/// `s` is null or an `fmi2FMUstate` from this library.
unsafe fn saved<'a>(s: fmi2FMUstate) -> Result<&'a mut SavedState, Refusal> {
    if s.is_null() {
        return Err(Refusal::error("The FMU state is a null pointer."));
    }
    // SAFETY: by the contract above.
    let saved = unsafe { &mut *s.cast::<SavedState>() };
    if saved.tag != STATE_TAG {
        return Err(Refusal::error("The FMU state was not made by this FMU."));
    }
    Ok(saved)
}

/// Stores `blob` in `*slot`, reusing the state already there.
///
/// # Safety
/// `*slot` is null or an `fmi2FMUstate` from this library.
unsafe fn store(slot: &mut fmi2FMUstate, blob: Vec<u8>) -> Result<(), Refusal> {
    if slot.is_null() {
        *slot = Box::into_raw(Box::new(SavedState {
            tag: STATE_TAG,
            blob,
        }))
        .cast();
    } else {
        // SAFETY: forwarded contract.
        unsafe { saved(*slot) }?.blob = blob;
    }
    Ok(())
}

shim! {
    /// `fmi2GetFMUstate`: saves the instance (a new state if `*FMUstate` is null, else
    /// overwrites it).
    fmi2GetFMUstate(FMUstate: *mut fmi2FMUstate) |i| {
        let slot = FMUstate.as_mut().ok_or_else(null_array)?;
        let blob = i.save_state()?;
        store(slot, blob)
    }
}

shim! {
    /// `fmi2SetFMUstate`.
    fmi2SetFMUstate(FMUstate: fmi2FMUstate) |i| i.restore_state(&saved(FMUstate)?.blob)
}

shim! {
    /// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to null.
    fmi2FreeFMUstate(FMUstate: *mut fmi2FMUstate) |i| {
        i.check(Call::FmuState)?;
        let Some(slot) = FMUstate.as_mut() else {
            return Ok(());
        };
        if slot.is_null() {
            return Ok(());
        }
        saved(*slot)?;
        drop(Box::from_raw(slot.cast::<SavedState>()));
        *slot = std::ptr::null_mut();
        Ok(())
    }
}

shim! {
    /// `fmi2SerializedFMUstateSize`.
    fmi2SerializedFMUstateSize(FMUstate: fmi2FMUstate, size: *mut usize) |i| {
        i.check(Call::FmuState)?;
        let out = size.as_mut().ok_or_else(null_array)?;
        *out = saved(FMUstate)?.blob.len();
        Ok(())
    }
}

shim! {
    /// `fmi2SerializeFMUstate`: copies the state's blob into `serializedState` (`size` bytes).
    fmi2SerializeFMUstate(FMUstate: fmi2FMUstate, serializedState: *mut fmi2Byte, size: usize) |i| {
        i.check(Call::FmuState)?;
        let blob = &saved(FMUstate)?.blob;
        if size < blob.len() {
            return Err(Refusal::error(format!(
                "The buffer of {size} bytes is smaller than the serialised state ({} bytes).",
                blob.len()
            )));
        }
        let out = slice_mut(serializedState.cast::<u8>(), blob.len()).ok_or_else(null_array)?;
        out.copy_from_slice(blob);
        Ok(())
    }
}

shim! {
    /// `fmi2DeSerializeFMUstate`: checks the bytes fully and only then makes a state of them.
    fmi2DeSerializeFMUstate(serializedState: *const fmi2Byte, size: usize, FMUstate: *mut fmi2FMUstate) |i| {
        i.check(Call::FmuState)?;
        let bytes = slice(serializedState.cast::<u8>(), size).ok_or_else(null_array)?;
        let slot = FMUstate.as_mut().ok_or_else(null_array)?;
        i.validate_state(bytes)?;
        store(slot, bytes.to_vec())
    }
}

shim! {
    /// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
    fmi2GetDirectionalDerivative(
        _vUnknown_ref: *const fmi2ValueReference,
        _nUnknown: usize,
        _vKnown_ref: *const fmi2ValueReference,
        _nKnown: usize,
        _dvKnown: *const fmi2Real,
        _dvUnknown: *mut fmi2Real,
    ) |_| Err(Refusal::error(
        "Directional derivatives are not provided (providesDirectionalDerivative=false).",
    ))
}

shim! {
    /// `fmi2SetRealInputDerivatives`: not supported (`canInterpolateInputs="false"`).
    fmi2SetRealInputDerivatives(_vr: *const fmi2ValueReference, _nvr: usize, _order: *const fmi2Integer, _value: *const fmi2Real)
        |_| Err(Refusal::error("Input derivatives are not supported (canInterpolateInputs=false)."))
}

shim! {
    /// `fmi2GetRealOutputDerivatives`: not supported (`maxOutputDerivativeOrder="0"`).
    fmi2GetRealOutputDerivatives(_vr: *const fmi2ValueReference, _nvr: usize, _order: *const fmi2Integer, _value: *mut fmi2Real)
        |_| Err(Refusal::error("Output derivatives are not provided (maxOutputDerivativeOrder=0)."))
}

shim! {
    /// `fmi2DoStep`.
    fmi2DoStep(
        currentCommunicationPoint: fmi2Real,
        communicationStepSize: fmi2Real,
        _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
    ) |i| i.do_step(currentCommunicationPoint, communicationStepSize)
}

shim! {
    /// `fmi2CancelStep`: steps are synchronous, so there is never one to cancel.
    fmi2CancelStep() |_| Err(Refusal::error("Illegal call sequence."))
}

fn no_pending() -> Refusal {
    Refusal::discard("Steps are synchronous: no asynchronous step status is available.")
}

status_call!(
    /// `fmi2GetStatus`: there is never a pending step, so `fmi2Discard`.
    fmi2GetStatus(fmi2Status)
);
status_call!(
    /// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the instance's time.
    fmi2GetRealStatus(fmi2Real) fmi2StatusKind_fmi2LastSuccessfulTime => |i| i.last_successful_time()?
);
status_call!(
    /// `fmi2GetIntegerStatus`: no integer status is defined for co-simulation.
    fmi2GetIntegerStatus(fmi2Integer)
);
status_call!(
    /// `fmi2GetBooleanStatus`: `fmi2Terminated` is false (the models never ask to stop).
    fmi2GetBooleanStatus(fmi2Boolean) fmi2StatusKind_fmi2Terminated => |i| {
        i.check(Call::GetStatus)?;
        fmi2False as fmi2Boolean
    }
);
status_call!(
    /// `fmi2GetStringStatus`: there is never a pending step.
    fmi2GetStringStatus(fmi2String)
);
