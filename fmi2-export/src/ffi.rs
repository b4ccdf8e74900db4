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

/// `fmi2SetDebugLogging`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `categories` holds `nCategories` strings.
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: fmi2Component,
    loggingOn: fmi2Boolean,
    nCategories: usize,
    categories: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2SetDebugLogging", |inst| {
            let raw = slice(categories, nCategories).ok_or_else(null_array)?;
            let mut names = Vec::with_capacity(raw.len());
            for &p in raw {
                names.push(string_arg(p).ok_or_else(|| {
                    Refusal::error("A log category is a null pointer or not UTF-8.")
                })?);
            }
            inst.set_debug_logging(loggingOn != 0, &names)
        })
    }
}

/// `fmi2SetupExperiment`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: fmi2Component,
    _toleranceDefined: fmi2Boolean,
    _tolerance: fmi2Real,
    startTime: fmi2Real,
    stopTimeDefined: fmi2Boolean,
    stopTime: fmi2Real,
) -> fmi2Status {
    let stop = (stopTimeDefined != 0).then_some(stopTime);
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2SetupExperiment", |i| {
            i.setup_experiment(startTime, stop)
        })
    }
}

macro_rules! simple_call {
    ($(#[$doc:meta])* $name:ident, $method:ident) => {
                $(#[$doc])*
        ///
        /// # Safety
        /// `c` is null or a live instance from `fmi2Instantiate` ([`instantiate`]).
        pub unsafe extern "C" fn $name(c: fmi2Component) -> fmi2Status {
            // SAFETY: forwarded contract.
            unsafe { with_instance(c, stringify!($name), |i| i.$method()) }
        }
    };
}

simple_call!(
    /// `fmi2EnterInitializationMode`.
    fmi2EnterInitializationMode,
    enter_initialization_mode
);
simple_call!(
    /// `fmi2ExitInitializationMode`.
    fmi2ExitInitializationMode,
    exit_initialization_mode
);
simple_call!(
    /// `fmi2Terminate`.
    fmi2Terminate,
    terminate
);
simple_call!(
    /// `fmi2Reset`.
    fmi2Reset,
    reset
);

/// `fmi2GetReal`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `vr` and `value` hold `nvr` elements.
pub unsafe extern "C" fn fmi2GetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2GetReal", |i| {
            let vrs = slice(vr, nvr).ok_or_else(null_array)?;
            let out = slice_mut(value, nvr).ok_or_else(null_array)?;
            i.get_real(vrs, out)
        })
    }
}

/// `fmi2GetInteger`.
///
/// # Safety
/// As [`fmi2GetReal`].
pub unsafe extern "C" fn fmi2GetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2GetInteger", |i| {
            let vrs = slice(vr, nvr).ok_or_else(null_array)?;
            let out = slice_mut(value, nvr).ok_or_else(null_array)?;
            i.get_integer(vrs, out)
        })
    }
}

/// `fmi2GetBoolean`.
///
/// # Safety
/// As [`fmi2GetReal`].
pub unsafe extern "C" fn fmi2GetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2GetBoolean", |i| {
            let vrs = slice(vr, nvr).ok_or_else(null_array)?;
            let out = slice_mut(value, nvr).ok_or_else(null_array)?;
            let mut b = vec![false; nvr];
            i.get_boolean(vrs, &mut b)?;
            for (o, v) in out.iter_mut().zip(b) {
                *o = fmi2Boolean::from(v);
            }
            Ok(())
        })
    }
}

/// `fmi2GetString` (no String variables: any value reference is refused).
///
/// # Safety
/// As [`fmi2GetReal`].
pub unsafe extern "C" fn fmi2GetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2GetString", |i| {
            let vrs = slice(vr, nvr).ok_or_else(null_array)?;
            i.string_access(Call::Get, vrs)
        })
    }
}

/// `fmi2SetReal`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `vr` and `value` hold `nvr` elements.
pub unsafe extern "C" fn fmi2SetReal(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2SetReal", |i| {
            let vrs = slice(vr, nvr).ok_or_else(null_array)?;
            let vals = slice(value, nvr).ok_or_else(null_array)?;
            i.set_real(vrs, vals)
        })
    }
}

/// `fmi2SetInteger`.
///
/// # Safety
/// As [`fmi2SetReal`].
pub unsafe extern "C" fn fmi2SetInteger(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2SetInteger", |i| {
            let vrs = slice(vr, nvr).ok_or_else(null_array)?;
            let vals = slice(value, nvr).ok_or_else(null_array)?;
            i.set_integer(vrs, vals)
        })
    }
}

/// `fmi2SetBoolean`.
///
/// # Safety
/// As [`fmi2SetReal`].
pub unsafe extern "C" fn fmi2SetBoolean(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    value: *const fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2SetBoolean", |i| {
            let vrs = slice(vr, nvr).ok_or_else(null_array)?;
            let vals = slice(value, nvr).ok_or_else(null_array)?;
            let b: Vec<bool> = vals.iter().map(|&v| v != 0).collect();
            i.set_boolean(vrs, &b)
        })
    }
}

/// `fmi2SetString` (no String variables: any value reference is refused).
///
/// # Safety
/// As [`fmi2SetReal`].
pub unsafe extern "C" fn fmi2SetString(
    c: fmi2Component,
    vr: *const fmi2ValueReference,
    nvr: usize,
    _value: *const fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2SetString", |i| {
            let vrs = slice(vr, nvr).ok_or_else(null_array)?;
            i.string_access(Call::Set, vrs)
        })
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

/// `fmi2GetFMUstate`: saves the instance (a new state if `*FMUstate` is null, else overwrites it).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `FMUstate` points to null or a state from this library.
pub unsafe extern "C" fn fmi2GetFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2GetFMUstate", |i| {
            let slot = FMUstate.as_mut().ok_or_else(null_array)?;
            let blob = i.save_state()?;
            store(slot, blob)
        })
    }
}

/// `fmi2SetFMUstate`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `FMUstate` a state from this library.
pub unsafe extern "C" fn fmi2SetFMUstate(c: fmi2Component, FMUstate: fmi2FMUstate) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2SetFMUstate", |i| {
            let s = saved(FMUstate)?;
            i.restore_state(&s.blob)
        })
    }
}

/// `fmi2FreeFMUstate`: frees `*FMUstate` and sets it to null.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `FMUstate` points to null or a state from this library.
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: fmi2Component,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2FreeFMUstate", |i| {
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
        })
    }
}

/// `fmi2SerializedFMUstateSize`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `FMUstate` a state from this library; `size` writable.
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    size: *mut usize,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2SerializedFMUstateSize", |i| {
            i.check(Call::FmuState)?;
            let out = size.as_mut().ok_or_else(null_array)?;
            *out = saved(FMUstate)?.blob.len();
            Ok(())
        })
    }
}

/// `fmi2SerializeFMUstate`: copies the state's blob into `serializedState`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `serializedState` holds `size` writable bytes.
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: fmi2Component,
    FMUstate: fmi2FMUstate,
    serializedState: *mut fmi2Byte,
    size: usize,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2SerializeFMUstate", |i| {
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
        })
    }
}

/// `fmi2DeSerializeFMUstate`: checks the bytes fully and only then makes a state of them.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `serializedState` holds `size` bytes; `FMUstate` points to
/// null or a state from this library.
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: fmi2Component,
    serializedState: *const fmi2Byte,
    size: usize,
    FMUstate: *mut fmi2FMUstate,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2DeSerializeFMUstate", |i| {
            i.check(Call::FmuState)?;
            let bytes = slice(serializedState.cast::<u8>(), size).ok_or_else(null_array)?;
            let slot = FMUstate.as_mut().ok_or_else(null_array)?;
            i.validate_state(bytes)?;
            store(slot, bytes.to_vec())
        })
    }
}

/// `fmi2GetDirectionalDerivative`: not provided (`providesDirectionalDerivative="false"`).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: fmi2Component,
    _vUnknown_ref: *const fmi2ValueReference,
    _nUnknown: usize,
    _vKnown_ref: *const fmi2ValueReference,
    _nKnown: usize,
    _dvKnown: *const fmi2Real,
    _dvUnknown: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2GetDirectionalDerivative", |_| {
            Err(Refusal::error(
                "Directional derivatives are not provided (providesDirectionalDerivative=false).",
            ))
        })
    }
}

/// `fmi2SetRealInputDerivatives`: not supported (`canInterpolateInputs="false"`).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *const fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2SetRealInputDerivatives", |_| {
            Err(Refusal::error(
                "Input derivatives are not supported (canInterpolateInputs=false).",
            ))
        })
    }
}

/// `fmi2GetRealOutputDerivatives`: not supported (`maxOutputDerivativeOrder="0"`).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: fmi2Component,
    _vr: *const fmi2ValueReference,
    _nvr: usize,
    _order: *const fmi2Integer,
    _value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2GetRealOutputDerivatives", |_| {
            Err(Refusal::error(
                "Output derivatives are not provided (maxOutputDerivativeOrder=0).",
            ))
        })
    }
}

/// `fmi2DoStep`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
pub unsafe extern "C" fn fmi2DoStep(
    c: fmi2Component,
    currentCommunicationPoint: fmi2Real,
    communicationStepSize: fmi2Real,
    _noSetFMUStatePriorToCurrentPoint: fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2DoStep", |i| {
            i.do_step(currentCommunicationPoint, communicationStepSize)
        })
    }
}

/// `fmi2CancelStep`: steps are synchronous, so there is never one to cancel.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
pub unsafe extern "C" fn fmi2CancelStep(c: fmi2Component) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2CancelStep", |_| {
            Err(Refusal::error("Illegal call sequence."))
        })
    }
}

fn no_pending() -> Refusal {
    Refusal::discard("Steps are synchronous: no asynchronous step status is available.")
}

/// `fmi2GetStatus`: there is never a pending step, so `fmi2Discard`.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
pub unsafe extern "C" fn fmi2GetStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Status,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2GetStatus", |i| {
            i.check(Call::GetStatus)?;
            Err(no_pending())
        })
    }
}

/// `fmi2GetRealStatus`: `fmi2LastSuccessfulTime` is the instance's time.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `value` writable.
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Real,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2GetRealStatus", |i| {
            let t = i.last_successful_time()?;
            if s != fmi2StatusKind_fmi2LastSuccessfulTime {
                return Err(no_pending());
            }
            *value.as_mut().ok_or_else(null_array)? = t;
            Ok(())
        })
    }
}

/// `fmi2GetIntegerStatus`: no integer status is defined for co-simulation.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2Integer,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2GetIntegerStatus", |i| {
            i.check(Call::GetStatus)?;
            Err(no_pending())
        })
    }
}

/// `fmi2GetBooleanStatus`: `fmi2Terminated` is false (the models never ask to stop).
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`]; `value` writable.
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: fmi2Component,
    s: fmi2StatusKind,
    value: *mut fmi2Boolean,
) -> fmi2Status {
    // SAFETY: forwarded contracts.
    unsafe {
        with_instance(c, "fmi2GetBooleanStatus", |i| {
            i.check(Call::GetStatus)?;
            if s != fmi2StatusKind_fmi2Terminated {
                return Err(no_pending());
            }
            *value.as_mut().ok_or_else(null_array)? = fmi2False as fmi2Boolean;
            Ok(())
        })
    }
}

/// `fmi2GetStringStatus`: there is never a pending step.
///
/// # Safety
/// `c` as for [`fmi2FreeInstance`].
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: fmi2Component,
    _s: fmi2StatusKind,
    _value: *mut fmi2String,
) -> fmi2Status {
    // SAFETY: forwarded contract.
    unsafe {
        with_instance(c, "fmi2GetStringStatus", |i| {
            i.check(Call::GetStatus)?;
            Err(no_pending())
        })
    }
}
