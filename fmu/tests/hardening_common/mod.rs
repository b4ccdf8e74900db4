//! Support for the `hardening_*` tests: an FMU instance driven through the exported C API of
//! the library (in-process, the very functions the `.so` exports), a deterministic input
//! schedule for each of the three models, and the outputs as bits for exact comparison.
//!
//! The logger is `fmi2_export::host`'s, which records each message of an instance in a
//! [`Log`].
#![allow(dead_code)] // each test binary uses a different part

use std::ffi::{CStr, CString};
use std::ptr::{null, null_mut};

use fmi2_export::description::{Causality, ModelDescription, VarType};
use fmi_sys::fmi2::*;
use fmu::ffi::*;

/// The three models this library serves.
pub const MODELS: [&str; 3] = ["Aerostat", "AerostatController", "AerostatFTC"];

/// The default experiment's communication step and the controller's `Ts`, s.
pub const TS: f64 = 0.01;

/// Messages logged by one instance, and the callbacks that record them (the layer's host
/// side: see there for how a Rust function stands in for the variadic logger).
pub use fmi2_export::host::{callbacks, MessageLog as Log};

/// One instance, freed on drop.
pub struct Fmu {
    /// The C handle.
    pub c: fmi2Component,
    /// Its messages (boxed: the instance keeps its address).
    pub log: Box<Log>,
    /// The model's table.
    pub desc: ModelDescription,
}

// SAFETY: an FMI instance may move between threads as long as one thread at a time calls it
// (FMI 2.0 section 2.1.5); `Fmu` is used by its owner only.
unsafe impl Send for Fmu {}

impl Fmu {
    /// A new instance of `model` (a `modelIdentifier`), through `fmi2Instantiate`.
    pub fn new(model: &str) -> Self {
        let desc = (fmu::model(model).expect("known model").info)()
            .description
            .clone();
        let guid = CString::new(desc.guid()).unwrap();
        Self::with_description(desc, &guid)
    }

    /// A new instance of the model described by `desc`, whose GUID is `guid`.
    pub fn with_description(desc: ModelDescription, guid: &CStr) -> Self {
        let log = Box::<Log>::default();
        let cb = callbacks(&log);
        let model = desc.model_identifier;
        let name = CString::new(format!("hardening-{model}")).unwrap();
        // SAFETY: valid strings; the callbacks are copied by the layer, the log outlives it.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                null(),
                &cb,
                0,
                0,
            )
        };
        assert!(!c.is_null(), "{model} instantiates");
        Fmu { c, log, desc }
    }

    /// Setup (start 0, optional stop), enter and exit initialisation mode.
    pub fn init(&self, stop: Option<f64>) {
        // SAFETY: live instance.
        unsafe {
            let (def, t) = (i32::from(stop.is_some()), stop.unwrap_or(0.0));
            assert_eq!(fmi2SetupExperiment(self.c, 0, 0.0, 0.0, def, t), OK);
            assert_eq!(fmi2EnterInitializationMode(self.c), OK);
            assert_eq!(
                fmi2ExitInitializationMode(self.c),
                OK,
                "{:?}",
                self.messages()
            );
        }
    }

    /// The messages logged so far (emptied).
    pub fn messages(&self) -> Vec<(fmi2Status, String)> {
        self.log.take()
    }

    /// Value reference of `name`, if the model has it.
    pub fn vr(&self, name: &str) -> Option<u32> {
        self.desc.value_reference(name)
    }

    /// `fmi2SetReal`.
    pub fn set_real(&self, vrs: &[u32], xs: &[f64]) -> fmi2Status {
        assert_eq!(vrs.len(), xs.len());
        // SAFETY: arrays of `vrs.len()` elements.
        unsafe { fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&self, vrs: &[u32], xs: &[i32]) -> fmi2Status {
        assert_eq!(vrs.len(), xs.len());
        // SAFETY: arrays of `vrs.len()` elements.
        unsafe { fmi2SetBoolean(self.c, vrs.as_ptr(), vrs.len(), xs.as_ptr()) }
    }

    /// `fmi2DoStep`.
    pub fn step(&self, t: f64, h: f64) -> fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep(self.c, t, h, 0) }
    }

    /// Every output as bits (Real `to_bits`, Integer and Boolean as they are), in value
    /// reference order, and whether every Real output is finite.
    pub fn output_bits(&self) -> (Vec<u64>, bool) {
        self.try_output_bits()
            .unwrap_or_else(|| panic!("outputs not readable: {:?}", self.messages()))
    }

    /// [`Fmu::output_bits`], or `None` if a get call is refused (e.g. before initialisation).
    pub fn try_output_bits(&self) -> Option<(Vec<u64>, bool)> {
        let mut bits = Vec::new();
        let mut finite = true;
        for (vr, v) in self.desc.variables.iter().enumerate() {
            if v.causality != Causality::Output {
                continue;
            }
            let vr = vr as u32;
            // SAFETY: one-element arrays.
            let st = unsafe {
                match v.kind {
                    VarType::Real => {
                        let mut x = f64::NAN;
                        let st = fmi2GetReal(self.c, &vr, 1, &mut x);
                        finite &= x.is_finite();
                        bits.push(x.to_bits());
                        st
                    }
                    VarType::Boolean => {
                        let mut x = 7;
                        let st = fmi2GetBoolean(self.c, &vr, 1, &mut x);
                        bits.push(x as u64);
                        st
                    }
                    _ => {
                        let mut x = 0;
                        let st = fmi2GetInteger(self.c, &vr, 1, &mut x);
                        bits.push(x as u32 as u64);
                        st
                    }
                }
            };
            if st != OK {
                return None;
            }
        }
        Some((bits, finite))
    }

    /// Sets the inputs of step `k` ([`drive`]) and steps from `k Ts` to `(k + 1) Ts`, the
    /// closed loop's own grid; returns the outputs as bits afterwards.
    pub fn drive_step(&self, k: u64) -> Vec<u64> {
        drive(self, k);
        let t = k as f64 * TS;
        let st = self.step(t, (k + 1) as f64 * TS - t);
        assert_eq!(st, OK, "step {k}: {:?}", self.messages());
        let (bits, finite) = self.output_bits();
        assert!(finite, "step {k}: an output is not finite");
        bits
    }

    /// `fmi2GetFMUstate` + `fmi2SerializeFMUstate` + `fmi2FreeFMUstate`: the blob.
    pub fn serialize(&self) -> Vec<u8> {
        let mut state: fmi2FMUstate = null_mut();
        // SAFETY: pointers to locals; the buffer holds `size` bytes.
        unsafe {
            assert_eq!(fmi2GetFMUstate(self.c, &mut state), OK);
            let mut size = 0;
            assert_eq!(fmi2SerializedFMUstateSize(self.c, state, &mut size), OK);
            let mut blob = vec![0u8; size];
            assert_eq!(
                fmi2SerializeFMUstate(self.c, state, blob.as_mut_ptr().cast(), size),
                OK
            );
            assert_eq!(fmi2FreeFMUstate(self.c, &mut state), OK);
            blob
        }
    }

    /// `fmi2DeSerializeFMUstate` of `blob`, then (if that succeeded) `fmi2SetFMUstate` and
    /// `fmi2FreeFMUstate`; returns the first status that is not OK, or OK.
    pub fn restore(&self, blob: &[u8]) -> fmi2Status {
        let mut state: fmi2FMUstate = null_mut();
        // SAFETY: `blob` holds `blob.len()` bytes; `state` is a local.
        unsafe {
            let st = fmi2DeSerializeFMUstate(self.c, blob.as_ptr().cast(), blob.len(), &mut state);
            if st != OK {
                assert!(state.is_null(), "a refused blob made a state");
                return st;
            }
            let st = fmi2SetFMUstate(self.c, state);
            assert_eq!(fmi2FreeFMUstate(self.c, &mut state), OK);
            st
        }
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: freed once.
        unsafe { fmi2FreeInstance(self.c) }
    }
}

/// `fmi2OK`.
pub const OK: fmi2Status = fmi2Status_fmi2OK;
/// `fmi2Error`.
pub const ERROR: fmi2Status = fmi2Status_fmi2Error;

/// Sets the inputs of step `k` (t = k Ts): every fault input the model has from the paper's
/// fault schedule (section 4.2.3, `control::paper_faults`); for `Aerostat` thrust and angle
/// commands inside their limits (0-20 N, |mu| < pi); for `AerostatController` a measurement
/// sequence of an aerostat drifting towards the target (smooth, finite, inside every range).
pub fn drive(f: &Fmu, k: u64) {
    let t = k as f64 * TS;
    let faults = control::paper_faults(t);
    let mut vrs = Vec::new();
    let mut xs = Vec::new();
    let mut push = |name: String, x: f64| {
        if let Some(vr) = f.vr(&name) {
            if f.desc.variables[vr as usize].causality == Causality::Input {
                vrs.push(vr);
                xs.push(x);
            }
        }
    };
    for (i, p) in faults.iter().enumerate() {
        let n = i + 1;
        push(format!("fault.df[{n}]"), p.df);
        push(format!("fault.dmu[{n}]"), p.dmu);
        push(format!("fault.e[{n}]"), p.e);
        push(format!("fault.mu_stuck[{n}]"), p.mu_stuck);
        let phase = n as f64;
        push(format!("f_cmd[{n}]"), 10.0 + 5.0 * (0.3 * t + phase).sin());
        push(format!("mu_cmd[{n}]"), 1.5 * (0.2 * t + phase).sin());
        push(format!("mu[{n}]"), 1.2 * (0.2 * t + phase).sin());
    }
    // Measurements: position x = -20 (1 - exp(-t/20)) etc., velocities and accelerations its
    // derivatives (body = world frame here, psi small), so that the sequence is consistent.
    let decay = (-t / 20.0).exp();
    let target = [-20.0, -10.0, 30.0, 0.2];
    for (j, (p, v, a)) in [("x", "u", "udot"), ("y", "v", "vdot"), ("z", "w", "wdot")]
        .iter()
        .chain(&[("psi", "r", "rdot")])
        .enumerate()
    {
        push((*p).to_owned(), target[j] * (1.0 - decay));
        push((*v).to_owned(), target[j] * decay / 20.0);
        push((*a).to_owned(), -target[j] * decay / 400.0);
    }
    assert_eq!(f.set_real(&vrs, &xs), OK, "{:?}", f.messages());
    let stuck: Vec<(u32, i32)> = (1..=4)
        .filter_map(|n| f.vr(&format!("fault.stuck[{n}]")))
        .zip(faults.iter().map(|p| i32::from(p.stuck)))
        .collect();
    let (svr, sx): (Vec<u32>, Vec<i32>) = stuck.into_iter().unzip();
    assert_eq!(f.set_boolean(&svr, &sx), OK, "{:?}", f.messages());
}

/// A fresh initialised instance of `model` run over steps `0..n`, with the outputs after each.
pub fn reference_run(model: &str, n: u64) -> Vec<Vec<u64>> {
    let f = Fmu::new(model);
    f.init(None);
    (0..n).map(|k| f.drive_step(k)).collect()
}

/// 64-bit FNV-1a, the blob checksum (`fmi2-export/src/blob.rs`), to forge blobs that pass it.
pub fn fnv1a_64(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// `blob` with its checksum recomputed after an edit of its body.
pub fn rechecksum(mut blob: Vec<u8>) -> Vec<u8> {
    let n = blob.len();
    if n >= 8 {
        let sum = fnv1a_64(&blob[..n - 8]);
        blob[n - 8..].copy_from_slice(&sum.to_le_bytes());
    }
    blob
}
