//! The master's side of the C API, for a Rust master or test that drives an FMU through its
//! `fmi2*` functions (in process, or from a library opened with `libloading`): callbacks
//! whose logger records every message in a [`MessageLog`].
//!
//! `fmi2CallbackLogger` is variadic, which Rust cannot define. The logger here takes the fixed
//! arguments `"%s", message` that this layer passes (see [`crate::ffi`]) and is
//! cast to the variadic type: the x86-64 and AArch64 System V ABIs pass a variadic call's
//! leading arguments as they pass a fixed call's. Use it with FMUs that log that way (every
//! FMU of this layer does); another FMU's format string is not expanded: the message is then
//! recorded as its format string.

use std::ffi::{c_char, c_void, CStr};
use std::sync::Mutex;

use fmi_sys::fmi2::{fmi2CallbackFunctions, fmi2ComponentEnvironment, fmi2Status, fmi2String};

/// The messages an FMU logged, in order: status and text.
#[derive(Debug, Default)]
pub struct MessageLog(Mutex<Vec<(fmi2Status, String)>>);

impl MessageLog {
    /// An empty log (`const`: it may be a `static`).
    pub const fn new() -> Self {
        Self(Mutex::new(Vec::new()))
    }

    /// A copy of the messages so far.
    pub fn messages(&self) -> Vec<(fmi2Status, String)> {
        self.0.lock().map(|m| m.clone()).unwrap_or_default()
    }

    /// The last message, or an empty one.
    pub fn last(&self) -> (fmi2Status, String) {
        self.messages().pop().unwrap_or_default()
    }

    /// Takes the messages out, leaving the log empty.
    pub fn take(&self) -> Vec<(fmi2Status, String)> {
        self.0
            .lock()
            .map(|mut m| std::mem::take(&mut *m))
            .unwrap_or_default()
    }

    fn push(&self, status: fmi2Status, text: String) {
        if let Ok(mut m) = self.0.lock() {
            m.push((status, text));
        }
    }
}

/// Callbacks whose logger records into `log` (the component environment is `log`'s address:
/// `log` must outlive every instance made with them). The memory callbacks are never called by
/// this layer's FMUs and return null.
pub fn callbacks(log: &MessageLog) -> fmi2CallbackFunctions {
    // SAFETY: the calling convention of the module comment.
    let variadic = unsafe { std::mem::transmute::<Fixed, Variadic>(logger) };
    fmi2CallbackFunctions {
        logger: Some(variadic),
        allocateMemory: Some(allocate),
        freeMemory: Some(free),
        stepFinished: None,
        componentEnvironment: std::ptr::from_ref(log).cast_mut().cast(),
    }
}

type Fixed = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    *const c_char,
);
type Variadic = unsafe extern "C" fn(
    fmi2ComponentEnvironment,
    fmi2String,
    fmi2Status,
    fmi2String,
    fmi2String,
    ...
);

unsafe extern "C" fn logger(
    env: fmi2ComponentEnvironment,
    _name: fmi2String,
    status: fmi2Status,
    _category: fmi2String,
    format: fmi2String,
    arg: *const c_char,
) {
    if env.is_null() || format.is_null() {
        return;
    }
    // SAFETY: env is the `MessageLog` of `callbacks`; the FMU passes NUL-terminated strings,
    // and `arg` is a string when the format is "%s".
    unsafe {
        let format = CStr::from_ptr(format);
        let text = if format.to_bytes() == b"%s" && !arg.is_null() {
            CStr::from_ptr(arg)
        } else {
            format
        };
        (*env.cast::<MessageLog>()).push(status, text.to_string_lossy().into_owned());
    }
}

extern "C" fn allocate(_n: usize, _size: usize) -> *mut c_void {
    std::ptr::null_mut()
}

extern "C" fn free(_p: *mut c_void) {}
