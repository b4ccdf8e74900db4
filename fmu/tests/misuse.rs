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

use std::ffi::CString;
use std::ptr::{null, null_mut};

use fmi_sys::fmi2::*;
use fmu::ffi::*;

mod hardening_common;
use hardening_common::{callbacks, Log as Messages};

/// The handles of the `Aerostat` variables (value references from its table).
fn vr() -> &'static fmu::aerostat::Vars {
    fmu::aerostat::vars()
}

fn guid() -> CString {
    CString::new(fmu::aerostat::TABLE.info.guid.as_str()).unwrap()
}

/// Logged messages so far, emptied.
fn take(m: &Messages) -> Vec<(fmi2Status, String)> {
    m.take()
}

fn last(m: &Messages) -> String {
    take(m).pop().map(|(_, t)| t).unwrap_or_default()
}

struct Fmu<'a> {
    c: fmi2Component,
    m: &'a Messages,
}

impl<'a> Fmu<'a> {
    fn new(m: &'a Messages, cb: &fmi2CallbackFunctions) -> Self {
        let name = CString::new("misuse").unwrap();
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid().as_ptr(),
                null(),
                cb,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "{:?}", take(m));
        Fmu { c, m }
    }
    fn init(&self) {
        // SAFETY: live instance.
        unsafe {
            assert_eq!(
                fmi2SetupExperiment(self.c, 0, 0.0, 0.0, 0, 0.0),
                fmi2Status_fmi2OK
            );
            assert_eq!(fmi2EnterInitializationMode(self.c), fmi2Status_fmi2OK);
            assert_eq!(fmi2ExitInitializationMode(self.c), fmi2Status_fmi2OK);
        }
    }
    fn set(&self, vr: u32, x: f64) -> fmi2Status {
        // SAFETY: one-element arrays.
        unsafe { fmi2SetReal(self.c, &vr, 1, &x) }
    }
    fn get(&self, vr: u32) -> f64 {
        let mut x = f64::NAN;
        // SAFETY: one-element arrays.
        assert_eq!(
            unsafe { fmi2GetReal(self.c, &vr, 1, &mut x) },
            fmi2Status_fmi2OK
        );
        x
    }
    fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep(self.c, t, h, 1) }
    }
    fn reset(&self) {
        // SAFETY: live instance.
        assert_eq!(unsafe { fmi2Reset(self.c) }, fmi2Status_fmi2OK);
    }
    /// After a reset the instance initialises and steps normally.
    fn usable_after_reset(&self) {
        self.reset();
        self.init();
        assert_eq!(self.set(vr().commands.f_cmd.vr(0), 10.0), fmi2Status_fmi2OK);
        assert_eq!(self.step(0.0, 0.01), fmi2Status_fmi2OK);
        assert_eq!(self.step(0.01, 0.01), fmi2Status_fmi2OK);
        take(self.m);
    }
}

impl Drop for Fmu<'_> {
    fn drop(&mut self) {
        // SAFETY: freed once.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

fn expect_refusal(m: &Messages, status: fmi2Status, got: fmi2Status, words: &str) {
    assert_eq!(got, status, "messages: {:?}", m.messages());
    let text = last(m);
    assert!(text.contains(words), "`{text}` does not say `{words}`");
}

#[test]
fn instantiate_refuses_bad_arguments_with_a_message() {
    let m = Messages::default();
    let cb = callbacks(&m);
    let name = CString::new("x").unwrap();
    let empty = CString::new("").unwrap();
    let wrong = CString::new("{00000000-0000-0000-0000-000000000000}").unwrap();
    // SAFETY: valid or null pointers, as each case says.
    unsafe {
        let cs = fmi2Type_fmi2CoSimulation;
        assert!(
            fmi2Instantiate(name.as_ptr(), cs, guid().as_ptr(), null(), null(), 0, 0).is_null()
        );
        let no_logger = fmi2CallbackFunctions { logger: None, ..cb };
        assert!(
            fmi2Instantiate(name.as_ptr(), cs, guid().as_ptr(), null(), &no_logger, 0, 0).is_null()
        );

        let no_alloc = fmi2CallbackFunctions {
            allocateMemory: None,
            ..cb
        };
        assert!(
            fmi2Instantiate(name.as_ptr(), cs, guid().as_ptr(), null(), &no_alloc, 0, 0).is_null()
        );
        assert!(last(&m).contains("Missing callback function"));
        let no_free = fmi2CallbackFunctions {
            freeMemory: None,
            ..cb
        };
        assert!(
            fmi2Instantiate(name.as_ptr(), cs, guid().as_ptr(), null(), &no_free, 0, 0).is_null()
        );
        assert!(last(&m).contains("Missing callback function"));

        assert!(fmi2Instantiate(null(), cs, guid().as_ptr(), null(), &cb, 0, 0).is_null());
        assert!(last(&m).contains("Missing instance name"));
        assert!(fmi2Instantiate(empty.as_ptr(), cs, guid().as_ptr(), null(), &cb, 0, 0).is_null());
        assert!(last(&m).contains("Missing instance name"));

        let me = fmi2Type_fmi2ModelExchange;
        assert!(fmi2Instantiate(name.as_ptr(), me, guid().as_ptr(), null(), &cb, 0, 0).is_null());
        assert!(last(&m).contains("fmi2ModelExchange is not supported"));

        assert!(fmi2Instantiate(name.as_ptr(), cs, wrong.as_ptr(), null(), &cb, 0, 0).is_null());
        let text = last(&m);
        assert!(text.contains("Wrong GUID"), "{text}");
        // The message names the GUID the library expects for each model it serves.
        assert!(
            text.contains(&format!("Aerostat {}", guid().to_str().unwrap())),
            "{text}"
        );
    }
}

#[test]
fn calls_out_of_sequence_are_refused_and_change_nothing() {
    let m = Messages::default();
    let cb = callbacks(&m);
    let f = Fmu::new(&m, &cb);
    // SAFETY: live instance.
    unsafe {
        expect_refusal(
            &m,
            fmi2Status_fmi2Error,
            f.step(0.0, 0.01),
            "fmi2DoStep: Illegal call sequence.",
        );
        expect_refusal(
            &m,
            fmi2Status_fmi2Error,
            fmi2ExitInitializationMode(f.c),
            "fmi2ExitInitializationMode: Illegal call sequence.",
        );
        expect_refusal(
            &m,
            fmi2Status_fmi2Error,
            fmi2Terminate(f.c),
            "fmi2Terminate: Illegal call sequence.",
        );
        let mut x = 0.0;
        let v = vr().outputs.state.vr(0);
        expect_refusal(
            &m,
            fmi2Status_fmi2Error,
            fmi2GetReal(f.c, &v, 1, &mut x),
            "Illegal call sequence.",
        );
        f.init();
        expect_refusal(
            &m,
            fmi2Status_fmi2Error,
            fmi2EnterInitializationMode(f.c),
            "Illegal call sequence.",
        );
        expect_refusal(
            &m,
            fmi2Status_fmi2Error,
            fmi2CancelStep(f.c),
            "fmi2CancelStep: Illegal call sequence.",
        );
        assert_eq!(f.step(0.0, 0.01), fmi2Status_fmi2OK);
        assert_eq!(fmi2Terminate(f.c), fmi2Status_fmi2OK);
        expect_refusal(
            &m,
            fmi2Status_fmi2Error,
            f.step(0.01, 0.01),
            "Illegal call sequence.",
        );
    }
    f.usable_after_reset();
}

#[test]
fn bad_value_references_and_unsettable_variables_are_refused() {
    let m = Messages::default();
    let cb = callbacks(&m);
    let f = Fmu::new(&m, &cb);
    f.init();
    let mut x = 0.0;
    let bad = 9999;
    // SAFETY: one-element arrays.
    unsafe {
        expect_refusal(
            &m,
            fmi2Status_fmi2Error,
            fmi2GetReal(f.c, &bad, 1, &mut x),
            "Unknown value reference 9999",
        );
        let b = vr().faults.stuck.vr(0);
        expect_refusal(
            &m,
            fmi2Status_fmi2Error,
            fmi2GetReal(f.c, &b, 1, &mut x),
            "is not of type Real",
        );
        let mut s: fmi2String = null();
        let f_cmd_vr = vr().commands.f_cmd.vr(0);
        expect_refusal(
            &m,
            fmi2Status_fmi2Error,
            fmi2GetString(f.c, &f_cmd_vr, 1, &mut s),
            "is not of type String",
        );
    }
    expect_refusal(
        &m,
        fmi2Status_fmi2Error,
        f.set(bad, 1.0),
        "Unknown value reference 9999",
    );
    expect_refusal(
        &m,
        fmi2Status_fmi2Error,
        f.set(vr().outputs.state.vr(0), 1.0),
        "is an output",
    );
    expect_refusal(
        &m,
        fmi2Status_fmi2Error,
        f.set(vr().params.vrs().start, 80.0),
        "fixed parameter",
    );
    expect_refusal(
        &m,
        fmi2Status_fmi2Error,
        f.set(vr().initial.state0.vr(0), 1.0),
        "fixed parameter",
    );
    // The refused calls changed nothing: the mass is still Table 1's and stepping goes on.
    assert_eq!(f.get(vr().params.vrs().start), 72.0);
    assert_eq!(f.step(0.0, 0.01), fmi2Status_fmi2OK);
    f.usable_after_reset();
}

#[test]
fn non_finite_and_out_of_range_inputs_keep_the_previous_value() {
    let m = Messages::default();
    let cb = callbacks(&m);
    let f = Fmu::new(&m, &cb);
    f.init();
    assert_eq!(f.set(vr().commands.f_cmd.vr(0), 7.0), fmi2Status_fmi2OK);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        expect_refusal(
            &m,
            fmi2Status_fmi2Error,
            f.set(vr().commands.f_cmd.vr(0), bad),
            "is not finite",
        );
        assert_eq!(f.get(vr().commands.f_cmd.vr(0)), 7.0);
    }
    // fault.e is an efficiency loss in [0, 1] (eq 12).
    expect_refusal(
        &m,
        fmi2Status_fmi2Error,
        f.set(vr().faults.e.vr(0), 1.5),
        "outside its range",
    );
    assert_eq!(f.get(vr().faults.e.vr(0)), 0.0);
    // A refused batch stores none of its values, not even the good ones before the bad one.
    let vrs = [vr().commands.f_cmd.vr(0) + 1, vr().commands.f_cmd.vr(0) + 2];
    let vals = [3.0, f64::NAN];
    // SAFETY: two-element arrays.
    let status = unsafe { fmi2SetReal(f.c, vrs.as_ptr(), 2, vals.as_ptr()) };
    expect_refusal(&m, fmi2Status_fmi2Error, status, "is not finite");
    assert_eq!(f.get(vr().commands.f_cmd.vr(0) + 1), 0.0);
    assert_eq!(f.step(0.0, 0.01), fmi2Status_fmi2OK);
    f.usable_after_reset();
}

#[test]
fn bad_communication_steps_are_refused() {
    let m = Messages::default();
    let cb = callbacks(&m);
    let f = Fmu::new(&m, &cb);
    f.init();
    for h in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        expect_refusal(
            &m,
            fmi2Status_fmi2Error,
            f.step(0.0, h),
            "communicationStepSize",
        );
    }
    expect_refusal(
        &m,
        fmi2Status_fmi2Error,
        f.step(0.5, 0.01),
        "does not match the instance's time 0",
    );
    assert_eq!(f.step(0.0, 0.01), fmi2Status_fmi2OK);
    expect_refusal(
        &m,
        fmi2Status_fmi2Error,
        f.step(0.0, 0.01),
        "does not match the instance's time 0.01",
    );
    assert_eq!(f.step(0.01, 0.01), fmi2Status_fmi2OK);
    f.usable_after_reset();
}

#[test]
fn a_step_past_the_stop_time_is_refused() {
    let m = Messages::default();
    let cb = callbacks(&m);
    let f = Fmu::new(&m, &cb);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(
            fmi2SetupExperiment(f.c, 0, 0.0, 0.0, 1, 0.02),
            fmi2Status_fmi2OK
        );
        assert_eq!(fmi2EnterInitializationMode(f.c), fmi2Status_fmi2OK);
        assert_eq!(fmi2ExitInitializationMode(f.c), fmi2Status_fmi2OK);
    }
    assert_eq!(f.step(0.0, 0.02), fmi2Status_fmi2OK);
    expect_refusal(
        &m,
        fmi2Status_fmi2Error,
        f.step(0.02, 0.01),
        "would pass stopTime",
    );
    f.usable_after_reset();
}

#[test]
fn invalid_parameters_fail_initialisation_and_reset_recovers() {
    let m = Messages::default();
    let cb = callbacks(&m);
    let f = Fmu::new(&m, &cb);
    // h_int = 0 passes the FMI min of 0 but the plant needs h_int > 0.
    assert_eq!(f.set(vr().params.vrs().start + 17, 0.0), fmi2Status_fmi2OK);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2EnterInitializationMode(f.c), fmi2Status_fmi2OK);
        expect_refusal(
            &m,
            fmi2Status_fmi2Error,
            fmi2ExitInitializationMode(f.c),
            "h_int",
        );
    }
    // The model failed: the instance is in the Error state until reset.
    expect_refusal(
        &m,
        fmi2Status_fmi2Error,
        f.step(0.0, 0.01),
        "Illegal call sequence.",
    );
    f.usable_after_reset();
}

#[test]
fn debug_logging_honours_the_declared_categories() {
    let m = Messages::default();
    let cb = callbacks(&m);
    let f = Fmu::new(&m, &cb);
    let events = CString::new("logEvents").unwrap();
    let bogus = CString::new("logNothing").unwrap();
    // SAFETY: arrays of valid strings.
    unsafe {
        // Logging off: lifecycle events are silent, errors still reach the master.
        f.reset();
        assert!(take(&m).is_empty());
        let cats = [bogus.as_ptr()];
        expect_refusal(
            &m,
            fmi2Status_fmi2Error,
            fmi2SetDebugLogging(f.c, 1, 1, cats.as_ptr()),
            "Unknown log category `logNothing`",
        );
        let cats = [events.as_ptr()];
        assert_eq!(
            fmi2SetDebugLogging(f.c, 1, 1, cats.as_ptr()),
            fmi2Status_fmi2OK
        );
        f.reset();
        assert!(last(&m).contains("fmi2Reset"));
        assert_eq!(fmi2SetDebugLogging(f.c, 0, 0, null()), fmi2Status_fmi2OK);
        f.reset();
        assert!(take(&m).is_empty());
    }
}

#[test]
fn serialised_states_are_checked_before_use() {
    let m = Messages::default();
    let cb = callbacks(&m);
    let f = Fmu::new(&m, &cb);
    f.init();
    f.set(vr().commands.f_cmd.vr(0), 20.0);
    f.step(0.0, 0.01);
    let mut state: fmi2FMUstate = null_mut();
    let mut size = 0usize;
    // SAFETY: pointers to locals; the blob buffer has `size` bytes.
    unsafe {
        assert_eq!(fmi2GetFMUstate(f.c, &mut state), fmi2Status_fmi2OK);
        assert_eq!(
            fmi2SerializedFMUstateSize(f.c, state, &mut size),
            fmi2Status_fmi2OK
        );
        let mut blob = vec![0u8; size];
        assert_eq!(
            fmi2SerializeFMUstate(f.c, state, blob.as_mut_ptr().cast(), size),
            fmi2Status_fmi2OK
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
            expect_refusal(&m, fmi2Status_fmi2Error, st, words);
            assert!(other.is_null());
        }
        // The instance was not touched and steps on from where it was.
        assert_eq!(f.get(vr().outputs.state.vr(0)), x);
        assert_eq!(f.step(0.01, 0.01), fmi2Status_fmi2OK);
        let after_two = f.get(vr().outputs.state.vr(4));

        // The good blob restores the state after one step; the second step repeats exactly.
        assert_eq!(
            fmi2DeSerializeFMUstate(f.c, blob.as_ptr().cast(), size, &mut other),
            fmi2Status_fmi2OK
        );
        assert_eq!(fmi2SetFMUstate(f.c, other), fmi2Status_fmi2OK);
        assert_eq!(f.get(vr().outputs.state.vr(0)), x);
        assert_eq!(f.step(0.01, 0.01), fmi2Status_fmi2OK);
        assert_eq!(
            f.get(vr().outputs.state.vr(4)).to_bits(),
            after_two.to_bits()
        );

        assert_eq!(fmi2FreeFMUstate(f.c, &mut state), fmi2Status_fmi2OK);
        assert_eq!(fmi2FreeFMUstate(f.c, &mut other), fmi2Status_fmi2OK);
        assert!(state.is_null() && other.is_null());
    }
}

#[test]
fn outputs_follow_inputs_set_between_steps() {
    let m = Messages::default();
    let cb = callbacks(&m);
    let f = Fmu::new(&m, &cb);
    f.init();
    assert_eq!(f.step(0.0, 0.01), fmi2Status_fmi2OK);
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
