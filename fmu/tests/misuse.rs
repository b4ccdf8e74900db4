//! Misuse of the C API, called in-process: every refusal returns the status the FMI 2.0
//! standard asks for and logs a sentence naming the problem, a refused call changes nothing (the
//! instance keeps its values and goes on), and after `fmi2Reset` the instance runs normally.
//!
//! The logger and callbacks are those of `hardening_common` (see there for how a Rust function
//! stands in for the master's variadic `fmi2CallbackLogger`).
#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

use std::ffi::{c_char, CString};
use std::ptr::{null, null_mut};

use fmi_sys::fmi2::*;
use fmu::ffi::*;

mod hardening_common;
use hardening_common::{callbacks, Log as Messages, ERROR, OK};

/// The handles of the `Aerostat` variables (value references from its table).
fn vr() -> &'static fmu::aerostat::Vars {
    fmu::aerostat::vars()
}

fn guid() -> CString {
    CString::new(fmu::aerostat::TABLE.info.guid.as_str()).unwrap()
}

/// The text of the last message logged so far; all of them are emptied.
fn last(m: &Messages) -> String {
    m.take().pop().map(|(_, t)| t).unwrap_or_default()
}

/// One `Aerostat` instance with its own message log, freed on drop.
struct Fmu {
    c: fmi2Component,
    /// Boxed: the logger's component environment is its address.
    m: Box<Messages>,
}

impl Fmu {
    fn new() -> Self {
        let m = Box::<Messages>::default();
        let cb = callbacks(&m);
        let name = CString::new("misuse").unwrap();
        // SAFETY: valid strings; the callbacks are copied, the log outlives the instance.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid().as_ptr(),
                null(),
                &cb,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "{:?}", m.take());
        Fmu { c, m }
    }
    /// A new instance, initialised with the default experiment.
    fn ready() -> Self {
        let f = Fmu::new();
        f.init();
        f
    }
    fn init(&self) {
        self.init_until(None);
    }
    /// Setup (start 0, optional stop time), enter and exit initialisation mode.
    fn init_until(&self, stop: Option<f64>) {
        let (defined, t) = (i32::from(stop.is_some()), stop.unwrap_or(0.0));
        // SAFETY: live instance.
        unsafe {
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, defined, t), OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), OK);
            assert_eq!(fmi2ExitInitializationMode(self.c), OK);
        }
    }
    fn set(&self, vr: u32, x: f64) -> fmi2Status {
        // SAFETY: one-element arrays.
        unsafe { fmi2SetReal(self.c, &vr, 1, &x) }
    }
    fn get(&self, vr: u32) -> f64 {
        let mut x = f64::NAN;
        // SAFETY: one-element arrays.
        assert_eq!(unsafe { fmi2GetReal(self.c, &vr, 1, &mut x) }, OK);
        x
    }
    fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }
    fn reset(&self) {
        // SAFETY: live instance.
        assert_eq!(unsafe { fmi2Reset(self.c) }, OK);
    }
    /// Logged messages so far, emptied.
    fn take(&self) -> Vec<(fmi2Status, String)> {
        self.m.take()
    }
    fn last(&self) -> String {
        last(&self.m)
    }
    /// The call that returned `got` was refused with `fmi2Error` and a message saying `words`.
    fn refuses(&self, got: fmi2Status, words: &str) {
        assert_eq!(got, ERROR, "messages: {:?}", self.m.messages());
        let text = self.last();
        assert!(text.contains(words), "`{text}` does not say `{words}`");
    }
    /// After a reset the instance initialises and steps normally.
    fn usable_after_reset(&self) {
        self.reset();
        self.init();
        assert_eq!(self.set(vr().commands.f_cmd.vr(0), 10.0), OK);
        assert_eq!(self.step(0.0, 0.01), OK);
        assert_eq!(self.step(0.01, 0.01), OK);
        self.take();
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: freed once.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

#[test]
fn instantiate_refuses_bad_arguments_with_a_message() {
    let m = Messages::default();
    let cb = callbacks(&m);
    let name = CString::new("x").unwrap();
    let empty = CString::new("").unwrap();
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    let g = guid();
    let no_logger = fmi2CallbackFunctions { logger: None, ..cb };
    let no_alloc = fmi2CallbackFunctions {
        allocateMemory: None,
        ..cb
    };
    let no_free = fmi2CallbackFunctions {
        freeMemory: None,
        ..cb
    };
    let (cs, me) = (fmi2Type_fmi2CoSimulation, fmi2Type_fmi2ModelExchange);
    // (instance name, type, GUID, callbacks, words of the message; none without a logger).
    let cases: [(*const c_char, _, *const c_char, *const _, &str); 8] = [
        (name.as_ptr(), cs, g.as_ptr(), null(), ""),
        (name.as_ptr(), cs, g.as_ptr(), &no_logger, ""),
        (
            name.as_ptr(),
            cs,
            g.as_ptr(),
            &no_alloc,
            "Missing callback function",
        ),
        (
            name.as_ptr(),
            cs,
            g.as_ptr(),
            &no_free,
            "Missing callback function",
        ),
        (null(), cs, g.as_ptr(), &cb, "Missing instance name"),
        (empty.as_ptr(), cs, g.as_ptr(), &cb, "Missing instance name"),
        (
            name.as_ptr(),
            me,
            g.as_ptr(),
            &cb,
            "fmi2ModelExchange is not supported",
        ),
        (name.as_ptr(), cs, wrong.as_ptr(), &cb, "Wrong GUID"),
    ];
    for (n, kind, guid, callbacks, words) in cases {
        // SAFETY: valid or null pointers, as each case says.
        let c = unsafe { fmi2Instantiate(n, kind, guid, null(), callbacks, 0, 0) };
        assert!(c.is_null(), "instantiated despite `{words}`");
        if words.is_empty() {
            continue;
        }
        let text = last(&m);
        assert!(text.contains(words), "`{text}` does not say `{words}`");
        if words == "Wrong GUID" {
            // The message names the GUID the library expects for each model it serves.
            let expected = format!("Aerostat {}", g.to_str().unwrap());
            assert!(text.contains(&expected), "{text}");
        }
    }
}

#[test]
fn calls_out_of_sequence_are_refused_and_change_nothing() {
    let f = Fmu::new();
    let mut x = 0.0;
    let v = vr().outputs.state.vr(0);
    let illegal = "Illegal call sequence.";
    // SAFETY: live instance; one-element arrays.
    unsafe {
        f.refuses(f.step(0.0, 0.01), &format!("fmi2DoStep: {illegal}"));
        let exit = fmi2ExitInitializationMode(f.c);
        f.refuses(exit, &format!("fmi2ExitInitializationMode: {illegal}"));
        f.refuses(fmi2Terminate(f.c), &format!("fmi2Terminate: {illegal}"));
        f.refuses(fmi2GetReal(f.c, &v, 1, &mut x), illegal);
        f.init();
        f.refuses(fmi2EnterInitializationMode(f.c), illegal);
        f.refuses(fmi2CancelStep(f.c), &format!("fmi2CancelStep: {illegal}"));
        assert_eq!(f.step(0.0, 0.01), OK);
        assert_eq!(fmi2Terminate(f.c), OK);
        f.refuses(f.step(0.01, 0.01), illegal);
    }
    f.usable_after_reset();
}

#[test]
fn bad_value_references_and_unsettable_variables_are_refused() {
    let f = Fmu::ready();
    let mut x = 0.0;
    let mut s: fmi2String = null();
    let bad = 9999;
    let (stuck, f_cmd) = (vr().faults.stuck.vr(0), vr().commands.f_cmd.vr(0));
    // SAFETY: one-element arrays.
    unsafe {
        f.refuses(
            fmi2GetReal(f.c, &bad, 1, &mut x),
            "Unknown value reference 9999",
        );
        f.refuses(fmi2GetReal(f.c, &stuck, 1, &mut x), "is not of type Real");
        let got = fmi2GetString(f.c, &f_cmd, 1, &mut s);
        f.refuses(got, "is not of type String");
    }
    // (value reference, value, words of the refusal).
    let sets = [
        (bad, 1.0, "Unknown value reference 9999"),
        (vr().outputs.state.vr(0), 1.0, "is an output"),
        (vr().params.vrs().start, 80.0, "fixed parameter"),
        (vr().initial.state0.vr(0), 1.0, "fixed parameter"),
    ];
    for (v, x, words) in sets {
        f.refuses(f.set(v, x), words);
    }
    // The refused calls changed nothing: the mass is still Table 1's and stepping goes on.
    assert_eq!(f.get(vr().params.vrs().start), 72.0);
    assert_eq!(f.step(0.0, 0.01), OK);
    f.usable_after_reset();
}

#[test]
fn non_finite_and_out_of_range_inputs_keep_the_previous_value() {
    let f = Fmu::ready();
    let f_cmd = vr().commands.f_cmd.vr(0);
    assert_eq!(f.set(f_cmd, 7.0), OK);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        f.refuses(f.set(f_cmd, bad), "is not finite");
        assert_eq!(f.get(f_cmd), 7.0);
    }
    // fault.e is an efficiency loss in [0, 1] (eq 12).
    f.refuses(f.set(vr().faults.e.vr(0), 1.5), "outside its range");
    assert_eq!(f.get(vr().faults.e.vr(0)), 0.0);
    // A refused batch stores none of its values, not even the good ones before the bad one.
    let vrs = [f_cmd + 1, f_cmd + 2];
    let vals = [3.0, f64::NAN];
    // SAFETY: two-element arrays.
    let status = unsafe { fmi2SetReal(f.c, vrs.as_ptr(), 2, vals.as_ptr()) };
    f.refuses(status, "is not finite");
    assert_eq!(f.get(f_cmd + 1), 0.0);
    assert_eq!(f.step(0.0, 0.01), OK);
    f.usable_after_reset();
}

#[test]
fn bad_communication_steps_are_refused() {
    let f = Fmu::ready();
    for h in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        f.refuses(f.step(0.0, h), "communicationStepSize");
    }
    let mismatch = "does not match the instance's time";
    f.refuses(f.step(0.5, 0.01), &format!("{mismatch} 0"));
    assert_eq!(f.step(0.0, 0.01), OK);
    f.refuses(f.step(0.0, 0.01), &format!("{mismatch} 0.01"));
    assert_eq!(f.step(0.01, 0.01), OK);
    f.usable_after_reset();
}

#[test]
fn a_step_past_the_stop_time_is_refused() {
    let f = Fmu::new();
    f.init_until(Some(0.02));
    assert_eq!(f.step(0.0, 0.02), OK);
    f.refuses(f.step(0.02, 0.01), "would pass stopTime");
    f.usable_after_reset();
}

#[test]
fn invalid_parameters_fail_initialisation_and_reset_recovers() {
    let f = Fmu::new();
    // h_int = 0 passes the FMI min of 0 but the plant needs h_int > 0.
    assert_eq!(f.set(vr().params.vrs().start + 17, 0.0), OK);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(f.c), OK);
        f.refuses(fmi2ExitInitializationMode(f.c), "h_int");
    }
    // The model failed: the instance is in the Error state until reset.
    f.refuses(f.step(0.0, 0.01), "Illegal call sequence.");
    f.usable_after_reset();
}

#[test]
fn debug_logging_honours_the_declared_categories() {
    let f = Fmu::new();
    let events = CString::new("logEvents").unwrap();
    let bogus = CString::new("logNothing").unwrap();
    // SAFETY: arrays of valid strings.
    unsafe {
        // Logging off: lifecycle events are silent, errors still reach the master.
        f.reset();
        assert!(f.take().is_empty());
        let cats = [bogus.as_ptr()];
        let got = fmi2SetDebugLogging(f.c, 1, 1, cats.as_ptr());
        f.refuses(got, "Unknown log category `logNothing`");
        let cats = [events.as_ptr()];
        assert_eq!(fmi2SetDebugLogging(f.c, 1, 1, cats.as_ptr()), OK);
        f.reset();
        assert!(f.last().contains("fmi2Reset"));
        assert_eq!(fmi2SetDebugLogging(f.c, 0, 0, null()), OK);
        f.reset();
        assert!(f.take().is_empty());
    }
}

#[test]
fn serialised_states_are_checked_before_use() {
    let f = Fmu::ready();
    f.set(vr().commands.f_cmd.vr(0), 20.0);
    f.step(0.0, 0.01);
    let mut state: fmi2FMUstate = null_mut();
    let mut size = 0usize;
    // SAFETY: pointers to locals; the blob buffer has `size` bytes.
    unsafe {
        assert_eq!(fmi2GetFMUstate(f.c, &mut state), OK);
        assert_eq!(fmi2SerializedFMUstateSize(f.c, state, &mut size), OK);
        let mut blob = vec![0u8; size];
        assert_eq!(
            fmi2SerializeFMUstate(f.c, state, blob.as_mut_ptr().cast(), size),
            OK
        );
        let x = f.get(vr().outputs.state.vr(0));

        let mut other: fmi2FMUstate = null_mut();
        let cases: [(Vec<u8>, &str); 4] = [
            (blob[..size - 3].to_vec(), "truncated"),
            (
                {
                    let mut b = blob.clone();
                    b[size / 2] ^= 4;
                    b
                },
                "corrupted",
            ),
            (
                {
                    let mut b = blob.clone();
                    b[4] = 7;
                    b
                },
                "format version 7",
            ),
            (
                {
                    let mut b = blob.clone();
                    b[0] = b'X';
                    b
                },
                "magic",
            ),
        ];
        for (bad, words) in cases {
            let st = fmi2DeSerializeFMUstate(f.c, bad.as_ptr().cast(), bad.len(), &mut other);
            f.refuses(st, words);
            assert!(other.is_null());
        }
        // The instance was not touched and steps on from where it was.
        assert_eq!(f.get(vr().outputs.state.vr(0)), x);
        assert_eq!(f.step(0.01, 0.01), OK);
        let after_two = f.get(vr().outputs.state.vr(4));

        // The good blob restores the state after one step; the second step repeats exactly.
        assert_eq!(
            fmi2DeSerializeFMUstate(f.c, blob.as_ptr().cast(), size, &mut other),
            OK
        );
        assert_eq!(fmi2SetFMUstate(f.c, other), OK);
        assert_eq!(f.get(vr().outputs.state.vr(0)), x);
        assert_eq!(f.step(0.01, 0.01), OK);
        assert_eq!(
            f.get(vr().outputs.state.vr(4)).to_bits(),
            after_two.to_bits()
        );

        assert_eq!(fmi2FreeFMUstate(f.c, &mut state), OK);
        assert_eq!(fmi2FreeFMUstate(f.c, &mut other), OK);
        assert!(state.is_null() && other.is_null());
    }
}

#[test]
fn outputs_follow_inputs_set_between_steps() {
    let f = Fmu::ready();
    assert_eq!(f.step(0.0, 0.01), OK);
    // 10 N straight up on propeller 1 (mu = 0): fV = -10 cos 0 = -10 (eq 3), so Fz = -10
    // (eq 4, row 3) and wdot = Fz / (m + m33) = -10 / (72 + 38.9521) at rest (Table 1).
    f.set(vr().commands.f_cmd.vr(0), 10.0);
    assert_eq!(f.get(vr().outputs.f_v.vr(0)), -10.0);
    assert_eq!(f.get(vr().outputs.forces.vr(0) + 2), -10.0);
    let wdot = f.get(vr().outputs.nu_dot.vr(0) + 2);
    assert!((wdot - -10.0 / (72.0 + 38.9521)).abs() < 1e-12, "{wdot}");
    // Half efficiency (eq 12): 5 N actual, fault force +5 N on fV (actual -5 minus nominal -10).
    f.set(vr().faults.e.vr(0), 0.5);
    assert_eq!(f.get(vr().outputs.f.vr(0)), 5.0);
    assert_eq!(f.get(vr().outputs.df_v.vr(0)), 5.0);
    assert_eq!(f.get(vr().outputs.dforces.vr(0) + 2), 5.0);
}
