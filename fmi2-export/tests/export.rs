//! The C API that `export_fmi2!` emits, called as a master would: `fmi2Instantiate` picks the
//! model by GUID and refuses an unknown one with a message naming the models served; a model
//! that panics inside a call does not unwind into the master: the call returns `fmi2Fatal`,
//! the panic is logged, and the instance accepts nothing but `fmi2FreeInstance` afterwards.

use std::ffi::{CStr, CString};
use std::sync::LazyLock;

use fmi2_export::host::{callbacks, MessageLog};
use fmi2_export::prelude::*;
use fmi_sys::fmi2::*;

block! {
    /// The variables of the test model.
    pub struct Vars {
        x: Real = output("x") => "A value that never changes",
    }
}

static TABLE: LazyLock<Table<Vars>> = LazyLock::new(|| {
    Table::built(Header::new("Panicky", "panics in fmi2DoStep"), |t| {
        t.block()
    })
});

struct Panicky;

impl Model for Panicky {
    fn initialize(&mut self, _v: &mut Values) -> Result<(), ModelError> {
        Ok(())
    }
    fn do_step(&mut self, _v: &mut Values, _t: f64, _h: f64) -> Result<(), ModelError> {
        panic!("deliberate")
    }
}

/// The models this test library serves.
pub const MODELS: &[ModelEntry] = &[ModelEntry {
    info: || &TABLE.info,
    create: || Box::new(Panicky),
}];
fmi2_export::export_fmi2!(crate::MODELS);

/// An instance whose messages go to `log` (its own: the tests run in parallel), which must
/// outlive it.
fn instantiate(name: &str, guid: &str, log: &MessageLog) -> fmi2Component {
    let (name, guid) = (CString::new(name).unwrap(), CString::new(guid).unwrap());
    let cb = callbacks(log);
    // SAFETY: valid strings and callbacks, as the standard requires.
    unsafe {
        ffi::fmi2Instantiate(
            name.as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            c"file:///tmp".as_ptr(),
            &cb,
            0,
            0,
        )
    }
}

#[test]
fn an_unknown_guid_is_refused_naming_the_models_served() {
    let log = MessageLog::new();
    let c = instantiate("wrong", "{not-a-guid}", &log);
    assert!(c.is_null());
    let (status, text) = log.last();
    assert_eq!(status, fmi2Status_fmi2Error);
    let expected = format!(
        "Wrong GUID `{{not-a-guid}}`; this library serves Panicky {}.",
        TABLE.info.guid
    );
    assert!(text.ends_with(&expected), "{text}");
}

#[test]
fn a_panic_becomes_fmi2fatal_and_leaves_only_free_legal() {
    let log = MessageLog::new();
    let c = instantiate("p", &TABLE.info.guid, &log);
    assert!(!c.is_null());
    // Silence the default hook's report of the deliberate panic.
    let hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    // SAFETY: `c` is a live instance, freed once at the end.
    unsafe {
        assert_eq!(ffi::fmi2EnterInitializationMode(c), fmi2Status_fmi2OK);
        assert_eq!(ffi::fmi2ExitInitializationMode(c), fmi2Status_fmi2OK);
        let status = ffi::fmi2DoStep(c, 0.0, 0.1, 1);
        std::panic::set_hook(hook);
        assert_eq!(status, fmi2Status_fmi2Fatal);
        let (s, text) = log.last();
        assert_eq!(s, fmi2Status_fmi2Fatal);
        assert!(
            text.contains("fmi2DoStep: internal error (deliberate)"),
            "{text}"
        );
        assert_eq!(ffi::fmi2Reset(c), fmi2Status_fmi2Fatal);
        let vr = [TABLE.vars.x.vr()];
        let mut x = [0.0];
        assert_eq!(
            ffi::fmi2GetReal(c, vr.as_ptr(), 1, x.as_mut_ptr()),
            fmi2Status_fmi2Fatal
        );
        ffi::fmi2FreeInstance(c);
    }
}

#[test]
fn the_platform_and_version_are_the_standards() {
    // SAFETY: both return static NUL-terminated strings.
    unsafe {
        assert_eq!(CStr::from_ptr(ffi::fmi2GetVersion()).to_str(), Ok("2.0"));
        assert_eq!(
            CStr::from_ptr(ffi::fmi2GetTypesPlatform()).to_str(),
            Ok("default")
        );
    }
}
