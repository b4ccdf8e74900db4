//! Fuzzing of the C API with proptest: random sequences of `fmi2*` calls with random arguments
//! (value references in and out of range, NaN, infinite and huge values, step sizes 0,
//! negative, infinite, misaligned or at the wrong time, Reset, Get/Set/Free/(De)Serialize FMU
//! state with mutated blobs, SetDebugLogging with odd categories, status queries, every call
//! in and out of sequence) on each of the three models, and random and mutated blobs given to
//! `fmi2DeSerializeFMUstate`. Invariants:
//!
//! - no panic escapes and none is caught: `fmi2Fatal` never comes back;
//! - every status is one the standard allows for the call (`fmi2Discard` only from the status
//!   queries, never `fmi2Pending`: steps are synchronous), and a call that the FMI 2.0
//!   co-simulation state table forbids in the state the instance is in returns `fmi2Error`;
//! - no `fmi2GetReal` that returns `fmi2OK` yields NaN or an infinity (but `+INF` from a
//!   variable whose `max` is INF, the unlimited `mu_rate_max`);
//! - afterwards `fmi2Reset` returns `fmi2OK` and the instance runs the standard scenario bit
//!   for bit like a fresh one.
//!
//! Cases: `PROPTEST_CASES` (default 16 per model here, a few seconds in a debug build);
//! `cargo xtask fuzz [cases]` runs more in a release build.
#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

mod hardening_common;

use std::ffi::CString;
use std::ptr::null_mut;

use fmi_sys::fmi2::*;
use fmu::ffi::*;
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

use hardening_common::{rechecksum, reference_run, Fmu, ERROR, MODELS, OK, TS};

/// Cases per model and property unless `PROPTEST_CASES` says otherwise (chosen: the CI run
/// stays within seconds in debug).
const DEFAULT_CASES: u32 = 16;

fn config() -> Config {
    let cases = std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(DEFAULT_CASES);
    Config {
        cases,
        failure_persistence: None,
        ..Config::default()
    }
}

/// A Real argument: ordinary, extreme or not finite.
fn real() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => -25.0..25.0f64,
        1 => Just(f64::NAN),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NEG_INFINITY),
        1 => Just(f64::MAX),
        1 => Just(-1e300),
        1 => Just(-0.0),
        1 => any::<f64>(),
    ]
}

/// A value reference: mostly in range (the models have fewer than 200 variables), sometimes
/// far out.
fn vr() -> impl Strategy<Value = u32> {
    prop_oneof![8 => 0u32..200, 1 => any::<u32>(), 1 => Just(u32::MAX)]
}

/// A step size: the default, misaligned, tiny, zero, negative, not finite.
fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => Just(TS),
        2 => 1e-4..0.05f64,
        1 => Just(0.0),
        1 => Just(-TS),
        1 => Just(f64::INFINITY),
        1 => Just(f64::NAN),
        1 => Just(1e-300),
        1 => Just(0.5),
    ]
}

/// How a saved blob is changed before deserialisation.
#[derive(Debug, Clone)]
enum Mutation {
    None,
    Flip(usize, u8),
    Truncate(usize),
    Overwrite(usize, Vec<u8>),
    /// Overwrite, then fix the checksum: only the inner checks can refuse it.
    Forge(usize, Vec<u8>),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        2 => Just(Mutation::None),
        2 => (any::<usize>(), 0u8..8).prop_map(|(i, b)| Mutation::Flip(i, b)),
        1 => any::<usize>().prop_map(Mutation::Truncate),
        1 => (any::<usize>(), proptest::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(i, b)| Mutation::Overwrite(i, b)),
        3 => (any::<usize>(), proptest::collection::vec(any::<u8>(), 1..16))
            .prop_map(|(i, b)| Mutation::Forge(i, b)),
    ]
}

fn mutate(blob: &[u8], m: &Mutation) -> Vec<u8> {
    let mut b = blob.to_vec();
    let n = b.len().max(1);
    match m {
        Mutation::None => {}
        Mutation::Flip(i, bit) => b[i % n] ^= 1 << bit,
        Mutation::Truncate(i) => b.truncate(i % n),
        Mutation::Overwrite(i, bytes) | Mutation::Forge(i, bytes) => {
            for (k, x) in bytes.iter().enumerate() {
                if let Some(slot) = b.get_mut((i % n) + k) {
                    *slot = *x;
                }
            }
            if matches!(m, Mutation::Forge(..)) {
                b = rechecksum(b);
            }
        }
    }
    b
}

/// One call with its arguments.
#[derive(Debug, Clone)]
enum Op {
    Setup {
        start: f64,
        stop: Option<f64>,
    },
    Enter,
    Exit,
    Terminate,
    Reset,
    SetReal(Vec<(u32, f64)>),
    GetReal(Vec<u32>),
    SetInteger(Vec<(u32, i32)>),
    GetInteger(Vec<u32>),
    SetBoolean(Vec<(u32, i32)>),
    GetBoolean(Vec<u32>),
    GetString(Vec<u32>),
    /// `fmi2DoStep` at the instance's time (if `at_time`) or at `t`, of `h`.
    DoStep {
        at_time: bool,
        t: f64,
        h: f64,
    },
    GetState(usize),
    SetState(usize),
    FreeState(usize),
    /// Serialise slot `from`, mutate, deserialise into slot `to`.
    Reserialise {
        from: usize,
        to: usize,
        m: Mutation,
    },
    DebugLogging {
        on: bool,
        categories: Vec<String>,
    },
    Fmi2Status(u32),
}

/// Slots of saved states the sequence juggles.
const SLOTS: usize = 3;

fn op() -> impl Strategy<Value = Op> {
    let vrs = || proptest::collection::vec(vr(), 0..6);
    let category = prop_oneof![
        Just("logEvents".to_owned()),
        Just("logAll".to_owned()),
        Just("logStatusError".to_owned()),
        Just(String::new()),
        Just("logNothing".to_owned()),
        "[ -~]{0,12}",
    ];
    prop_oneof![
        1 => ((-5.0..5.0f64), proptest::option::of(0.0..2.0f64))
            .prop_map(|(start, stop)| Op::Setup { start, stop }),
        2 => Just(Op::Enter),
        2 => Just(Op::Exit),
        1 => Just(Op::Terminate),
        1 => Just(Op::Reset),
        4 => proptest::collection::vec((vr(), real()), 0..6).prop_map(Op::SetReal),
        3 => vrs().prop_map(Op::GetReal),
        1 => proptest::collection::vec((vr(), prop_oneof![-3..5i32, any::<i32>()]), 0..4)
            .prop_map(Op::SetInteger),
        1 => vrs().prop_map(Op::GetInteger),
        1 => proptest::collection::vec((vr(), prop_oneof![0..2i32, any::<i32>()]), 0..4)
            .prop_map(Op::SetBoolean),
        1 => vrs().prop_map(Op::GetBoolean),
        1 => vrs().prop_map(Op::GetString),
        8 => (prop_oneof![9 => Just(true), 1 => Just(false)], real(), step_size())
            .prop_map(|(at_time, t, h)| Op::DoStep { at_time, t, h }),
        1 => (0..SLOTS).prop_map(Op::GetState),
        1 => (0..SLOTS).prop_map(Op::SetState),
        1 => (0..SLOTS).prop_map(Op::FreeState),
        2 => (0..SLOTS, 0..SLOTS, mutation())
            .prop_map(|(from, to, m)| Op::Reserialise { from, to, m }),
        1 => (any::<bool>(), proptest::collection::vec(category, 0..3))
            .prop_map(|(on, categories)| Op::DebugLogging { on, categories }),
        1 => (0..4u32).prop_map(Op::Fmi2Status),
    ]
}

/// The FMI 2.0 co-simulation states a synchronous slave can be in, as the test tracks them.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Shadow {
    Instantiated,
    Init,
    StepComplete,
    Terminated,
    /// After a failure of the model (or a restored state of unknown kind): not tracked.
    Unknown,
}

/// Whether the standard's state table (FMI 2.0 section 4.2.4) allows the call in `s`; `None`
/// when the state is not known.
fn legal(op: &Op, s: Shadow) -> Option<bool> {
    use Shadow::*;
    if s == Unknown {
        return None;
    }
    Some(match op {
        Op::Setup { .. } | Op::Enter => s == Instantiated,
        Op::Exit => s == Init,
        Op::Terminate | Op::DoStep { .. } => s == StepComplete,
        Op::Reset | Op::DebugLogging { .. } => true,
        Op::GetState(_) | Op::SetState(_) | Op::FreeState(_) | Op::Reserialise { .. } => true,
        Op::SetReal(_) | Op::SetInteger(_) | Op::SetBoolean(_) => {
            matches!(s, Instantiated | Init | StepComplete)
        }
        Op::GetReal(_) | Op::GetInteger(_) | Op::GetBoolean(_) | Op::GetString(_) => {
            s != Instantiated
        }
        Op::Fmi2Status(_) => matches!(s, StepComplete | Terminated),
    })
}

/// One fuzzed instance: the instance, what the state machine should be in, the saved-state
/// slots and their states, and the instance's time as the calls so far have set it.
struct Session {
    f: Fmu,
    shadow: Shadow,
    slots: [fmi2FMUstate; SLOTS],
    slot_shadow: [Shadow; SLOTS],
    time: f64,
}

/// An `fmi2Set*` of the C API, for [`set_values`].
type SetFn<T> = unsafe extern "C" fn(fmi2Component, *const u32, usize, *const T) -> fmi2Status;
/// An `fmi2Get*` of the C API, for [`get_values`].
type GetFn<T> = unsafe extern "C" fn(fmi2Component, *const u32, usize, *mut T) -> fmi2Status;

/// Sets the `(value reference, value)` pairs through `set`.
///
/// # Safety
/// `c` is a live instance.
unsafe fn set_values<T: Copy>(c: fmi2Component, pairs: &[(u32, T)], set: SetFn<T>) -> fmi2Status {
    let (v, x): (Vec<u32>, Vec<T>) = pairs.iter().copied().unzip();
    // SAFETY: both arrays hold `v.len()` elements.
    unsafe { set(c, v.as_ptr(), v.len(), x.as_ptr()) }
}

/// Reads the value references `v` through `get` into a buffer filled with `blank`.
///
/// # Safety
/// `c` is a live instance.
unsafe fn get_values<T: Clone>(c: fmi2Component, v: &[u32], blank: T, get: GetFn<T>) -> fmi2Status {
    let mut x = vec![blank; v.len()];
    // SAFETY: both arrays hold `v.len()` elements.
    unsafe { get(c, v.as_ptr(), v.len(), x.as_mut_ptr()) }
}

impl Session {
    fn new(model: &str) -> Self {
        Self {
            f: Fmu::new(model),
            shadow: Shadow::Instantiated,
            slots: [null_mut(); SLOTS],
            slot_shadow: [Shadow::Unknown; SLOTS],
            time: 0.0,
        }
    }

    /// Makes the call of `op`; returns its status and the Reals it read.
    fn call(&mut self, op: &Op) -> Result<(fmi2Status, Vec<f64>), TestCaseError> {
        let c = self.f.c;
        let mut reals: Vec<f64> = Vec::new();
        // SAFETY: `c` is live; every array has the length passed with it; the state
        // pointers are null or made by this library and freed only through it.
        let status = unsafe {
            match op {
                Op::Setup { start, stop } => {
                    let (def, t) = (i32::from(stop.is_some()), stop.map_or(0.0, |s| start + s));
                    let st = fmi2SetupExperiment(c, 0, 0.0, *start, def, t);
                    if st == OK {
                        self.time = *start;
                    }
                    st
                }
                Op::Enter => fmi2EnterInitializationMode(c),
                Op::Exit => fmi2ExitInitializationMode(c),
                Op::Terminate => fmi2Terminate(c),
                Op::Reset => fmi2Reset(c),
                Op::SetReal(pairs) => set_values(c, pairs, fmi2SetReal),
                Op::GetReal(v) => {
                    reals = vec![0.0; v.len()];
                    fmi2GetReal(c, v.as_ptr(), v.len(), reals.as_mut_ptr())
                }
                Op::SetInteger(pairs) => set_values(c, pairs, fmi2SetInteger),
                Op::GetInteger(v) => get_values(c, v, 0, fmi2GetInteger),
                Op::SetBoolean(pairs) => set_values(c, pairs, fmi2SetBoolean),
                Op::GetBoolean(v) => get_values(c, v, 0, fmi2GetBoolean),
                Op::GetString(v) => get_values(c, v, std::ptr::null(), fmi2GetString),
                Op::DoStep { at_time, t, h } => {
                    let t = if *at_time { self.time } else { *t };
                    let st = fmi2DoStep(c, t, *h, 0);
                    if st == OK {
                        self.time = t + h;
                    }
                    st
                }
                Op::GetState(k) => fmi2GetFMUstate(c, &mut self.slots[*k]),
                Op::SetState(k) => fmi2SetFMUstate(c, self.slots[*k]),
                Op::FreeState(k) => fmi2FreeFMUstate(c, &mut self.slots[*k]),
                Op::Reserialise { from, to, m } => self.reserialise(*from, *to, m)?,
                Op::DebugLogging { on, categories } => {
                    let c_str: Vec<CString> = categories
                        .iter()
                        .map(|s| CString::new(s.as_str()).unwrap())
                        .collect();
                    let p: Vec<fmi2String> = c_str.iter().map(|s| s.as_ptr()).collect();
                    fmi2SetDebugLogging(c, i32::from(*on), p.len(), p.as_ptr())
                }
                Op::Fmi2Status(kind) => {
                    let mut x = 0.0;
                    fmi2GetRealStatus(c, *kind, &mut x)
                }
            }
        };
        Ok((status, reals))
    }

    /// Serialises slot `from`, mutates the bytes by `m` and deserialises them into slot `to`;
    /// a refused blob must leave the slot as it was.
    fn reserialise(
        &mut self,
        from: usize,
        to: usize,
        m: &Mutation,
    ) -> Result<fmi2Status, TestCaseError> {
        let c = self.f.c;
        let mut size = 0;
        // SAFETY: live instance; the slots are null or states of this instance; the buffers
        // have the sizes passed.
        unsafe {
            let st = fmi2SerializedFMUstateSize(c, self.slots[from], &mut size);
            if st != OK {
                return Ok(st);
            }
            let mut blob = vec![0u8; size];
            let st = fmi2SerializeFMUstate(c, self.slots[from], blob.as_mut_ptr().cast(), size);
            prop_assert_eq!(st, OK, "serialising a live state");
            let bad = mutate(&blob, m);
            let before = self.slots[to];
            let st =
                fmi2DeSerializeFMUstate(c, bad.as_ptr().cast(), bad.len(), &mut self.slots[to]);
            if st != OK {
                prop_assert_eq!(self.slots[to], before, "a refused blob changed a slot");
            }
            Ok(st)
        }
    }

    /// The invariants of every call: never `fmi2Fatal`, only the statuses the call may
    /// return, illegal calls refused, every Real read finite.
    fn check(
        &self,
        what: &str,
        op: &Op,
        status: fmi2Status,
        reals: &[f64],
    ) -> Result<(), TestCaseError> {
        prop_assert_ne!(status, fmi2Status_fmi2Fatal, "{}: fmi2Fatal", what);
        let allowed = match op {
            Op::Fmi2Status(_) => [OK, ERROR, fmi2Status_fmi2Discard].contains(&status),
            _ => [OK, ERROR, fmi2Status_fmi2Warning].contains(&status),
        };
        prop_assert!(allowed, "{}: status {}", what, status);
        if legal(op, self.shadow) == Some(false) {
            prop_assert_eq!(status, ERROR, "{}: an illegal call was not refused", what);
        }
        if let (OK, Op::GetReal(vrs)) = (status, op) {
            // Finite, or +INF where the variable declares `max = INF` (`mu_rate_max`).
            let variables = &self.f.desc.variables;
            for (x, vr) in reals.iter().zip(vrs) {
                let admits = variables.get(*vr as usize).is_some_and(|v| v.admits(*x));
                prop_assert!(x.is_finite() || admits, "{}: read {}", what, x);
            }
        }
        Ok(())
    }

    /// Follows the state machine through the outcome of `op`.
    fn follow(&mut self, op: &Op, status: fmi2Status) {
        let shadow = self.shadow;
        self.shadow = match (op, status) {
            (Op::Enter, OK) => Shadow::Init,
            (Op::Exit, OK) => Shadow::StepComplete,
            (Op::Terminate, OK) => Shadow::Terminated,
            (Op::Reset, OK) => {
                self.time = 0.0;
                Shadow::Instantiated
            }
            (Op::GetState(k), OK) => {
                self.slot_shadow[*k] = shadow;
                shadow
            }
            (Op::Reserialise { from, to, m }, OK) => {
                // A forged blob may carry another state than the one it was made from.
                self.slot_shadow[*to] = if matches!(m, Mutation::None) {
                    self.slot_shadow[*from]
                } else {
                    Shadow::Unknown
                };
                shadow
            }
            (Op::SetState(k), OK) => {
                self.time = f64::NAN; // read back below when it is readable
                self.slot_shadow[*k]
            }
            // A model failure at initialisation or in a step with valid arguments: the Error
            // state (refused arguments leave the state as it was).
            (Op::Exit, s) if s != OK && shadow == Shadow::Init => Shadow::Unknown,
            (
                Op::DoStep {
                    at_time: true, h, ..
                },
                s,
            ) if s != OK && shadow == Shadow::StepComplete && h.is_finite() && *h > 0.0 => {
                Shadow::Unknown
            }
            _ => shadow,
        };
        if self.time.is_nan() {
            let mut t = 0.0;
            // SAFETY: live instance, a writable local.
            let st = unsafe {
                fmi2GetRealStatus(self.f.c, fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
            };
            self.time = if st == OK { t } else { 0.0 };
        }
    }

    /// Frees the slots, resets, and checks the instance then runs like a fresh one.
    fn finish(mut self, model: &str) -> Result<(), TestCaseError> {
        for slot in &mut self.slots {
            // SAFETY: null or a state of this instance.
            let st = unsafe { fmi2FreeFMUstate(self.f.c, slot) };
            prop_assert!(st == OK || st == ERROR);
        }
        // SAFETY: live instance.
        prop_assert_eq!(unsafe { fmi2Reset(self.f.c) }, OK, "{}: reset", model);
        self.f.messages();
        self.f.init(None);
        let after: Vec<Vec<u64>> = (0..5).map(|k| self.f.drive_step(k)).collect();
        prop_assert_eq!(
            after,
            reference_run(model, 5),
            "{}: not fresh after reset",
            model
        );
        Ok(())
    }
}

/// Runs `ops` on a fresh instance of `model`, checking the invariants.
fn run_sequence(model: &str, ops: &[Op]) -> Result<(), TestCaseError> {
    let mut session = Session::new(model);
    for (n, op) in ops.iter().enumerate() {
        let (status, reals) = session.call(op)?;
        session.f.messages();
        let what = format!("{model}, call {n}: {op:?} in {:?}", session.shadow);
        session.check(&what, op, status, &reals)?;
        session.follow(op, status);
    }
    session.finish(model)
}

#[test]
fn random_call_sequences_keep_the_invariants() {
    for model in MODELS {
        let mut runner = TestRunner::new(config());
        // Half the sequences start initialised, so that stepping and saving get most calls.
        let ops =
            (any::<bool>(), proptest::collection::vec(op(), 1..60)).prop_map(|(init, ops)| {
                let start = [
                    Op::Setup {
                        start: 0.0,
                        stop: None,
                    },
                    Op::Enter,
                    Op::Exit,
                ];
                let prefix = if init { &start[..] } else { &[] };
                prefix.iter().cloned().chain(ops).collect::<Vec<Op>>()
            });
        runner
            .run(&ops, |ops| run_sequence(model, &ops))
            .unwrap_or_else(|e| panic!("{model}: {e}"));
    }
}

/// A blob of `model` after a few steps of the standard scenario.
fn sample_blob(model: &str) -> Vec<u8> {
    let f = Fmu::new(model);
    f.init(None);
    for k in 0..3 {
        f.drive_step(k);
    }
    f.serialize()
}

#[test]
fn deserialising_random_and_mutated_blobs_never_breaks_the_instance() {
    let blobs: Vec<Vec<u8>> = MODELS.iter().map(|m| sample_blob(m)).collect();
    for (i, model) in MODELS.iter().enumerate() {
        let f = Fmu::new(model);
        f.init(None);
        f.drive_step(0);
        let reference = f.output_bits();
        let mut runner = TestRunner::new(config());
        let input = prop_oneof![
            proptest::collection::vec(any::<u8>(), 0..300),
            (0..MODELS.len(), mutation()).prop_map(|(j, m)| mutate(&blobs[j], &m)),
            mutation().prop_map(|m| mutate(&blobs[i], &m)),
        ];
        runner
            .run(&input, |bytes| {
                let st = f.restore(&bytes);
                f.messages();
                prop_assert!(st == OK || st == ERROR, "status {}", st);
                if st == OK {
                    // Accepted (an unchanged or harmlessly forged blob): consistent, finite
                    // outputs; back to the reference state for the next case.
                    if let Some((_, finite)) = f.try_output_bits() {
                        prop_assert!(finite, "a restored output is not finite");
                    }
                    prop_assert_eq!(f.restore(&blobs[i]), OK);
                    // SAFETY: live instance.
                    prop_assert_eq!(unsafe { fmi2Reset(f.c) }, OK);
                    f.init(None);
                    f.drive_step(0);
                }
                prop_assert_eq!(
                    &f.output_bits(),
                    &reference,
                    "a refused blob changed the outputs"
                );
                Ok(())
            })
            .unwrap_or_else(|e| panic!("{model}: {e}"));
    }
}
