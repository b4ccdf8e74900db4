//! Saved FMU states of all three models through the C API: a blob that is truncated, has any
//! single bit flipped, carries another format version, belongs to another model, or was forged
//! with a valid checksum but holds values no setter would accept (NaN, out of range, the Fatal
//! state, a broken model part) is refused by `fmi2DeSerializeFMUstate` with `fmi2Error` and
//! leaves the instance as it was (its outputs and its continued run unchanged); and a state
//! serialised in another process restores into a fresh instance here and continues bit for bit
//! like an uninterrupted run (the child process is this test binary, run with an env var).
#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

mod hardening_common;

use std::path::PathBuf;
use std::process::Command;

use fmi2_export::description::{Causality, VarType};
use hardening_common::{rechecksum, reference_run, Fmu, ERROR, MODELS, OK};

/// Steps before the state is saved, and after it (chosen: past the first sample and the first
/// fault, short enough for a debug build).
const BEFORE: u64 = 30;
const AFTER: u64 = 20;

/// Offset of the payload in a blob: magic 4, version 2, GUID length 2, GUID g, length 8.
fn payload_offset(blob: &[u8]) -> usize {
    16 + usize::from(u16::from_le_bytes([blob[6], blob[7]]))
}

/// An instance run to `BEFORE`, its blob, and the reference continuation from there.
fn saved(model: &str) -> (Fmu, Vec<u8>, Vec<Vec<u64>>) {
    let f = Fmu::new(model);
    f.init(None);
    for k in 0..BEFORE {
        f.drive_step(k);
    }
    let blob = f.serialize();
    let reference = reference_run(model, BEFORE + AFTER)[BEFORE as usize..].to_vec();
    (f, blob, reference)
}

/// `bad` is refused with a message containing `words`, and `f` goes on as if nothing happened.
fn refused(f: &Fmu, bad: &[u8], words: &str, what: &str) {
    let before = f.output_bits();
    assert_eq!(f.restore(bad), ERROR, "{what} accepted");
    let text = f.messages().pop().map(|(_, t)| t).unwrap_or_default();
    assert!(
        text.contains("fmi2DeSerializeFMUstate") && text.contains(words),
        "{what}: `{text}` does not say `{words}`"
    );
    assert_eq!(f.output_bits(), before, "{what} changed the outputs");
}

#[test]
fn truncated_flipped_versioned_and_forged_blobs_are_refused_and_change_nothing() {
    for model in MODELS {
        let (f, blob, reference) = saved(model);
        // Every truncation, including the empty blob.
        for n in 0..blob.len() {
            let st = f.restore(&blob[..n]);
            assert_eq!(st, ERROR, "{model}: prefix of {n} bytes accepted");
        }
        f.messages();
        // Every single-bit flip of the header and checksum, and of every 7th payload byte (a
        // flip anywhere changes the FNV-1a checksum, as `blob.rs` tests for every bit of a
        // small blob; the stride keeps the debug run short on the kilobyte-sized JSON part).
        let start = payload_offset(&blob);
        let bytes = (0..blob.len()).filter(|&i| i < start || i >= blob.len() - 8 || i % 7 == 0);
        for i in bytes {
            for bit in 0..8 {
                let mut c = blob.clone();
                c[i] ^= 1 << bit;
                assert_eq!(f.restore(&c), ERROR, "{model}: flip {i}.{bit} accepted");
            }
        }
        f.messages();
        // Another format version, with a valid checksum: refused for the version.
        let mut v2 = blob.clone();
        v2[4..6].copy_from_slice(&2u16.to_le_bytes());
        refused(&f, &rechecksum(v2), "format version 2", model);
        // Forged: the machine state byte set to Fatal (6), with a valid checksum.
        let state_at = start + 8 + 1 + 8;
        let mut fatal = blob.clone();
        fatal[state_at] = 6;
        refused(&f, &rechecksum(fatal), "Fatal state", model);
        // Forged: the time NaN.
        let mut nan_time = blob.clone();
        nan_time[start..start + 8].copy_from_slice(&f64::NAN.to_le_bytes());
        refused(&f, &rechecksum(nan_time), "non-finite time", model);
        // Forged: an input NaN, and an input outside its range (the first with a max).
        let slots = start + 8 + 1 + 8 + 1 + 1 + 4;
        let first_input = f
            .desc
            .variables
            .iter()
            .position(|v| v.causality == Causality::Input && v.kind == VarType::Real)
            .unwrap();
        let mut nan_input = blob.clone();
        let at = slots + 9 * first_input + 1;
        nan_input[at..at + 8].copy_from_slice(&f64::NAN.to_le_bytes());
        refused(&f, &rechecksum(nan_input), "is not finite", model);
        let (bounded, v) = f
            .desc
            .variables
            .iter()
            .enumerate()
            .find(|(_, v)| v.causality == Causality::Input && v.max.is_some())
            .unwrap();
        let mut outside = blob.clone();
        let at = slots + 9 * bounded + 1;
        let x = v.max.unwrap() + 1.0;
        outside[at..at + 8].copy_from_slice(&x.to_le_bytes());
        refused(&f, &rechecksum(outside), "outside its range", model);
        // Forged: the model's internal part broken. The controller models keep JSON there
        // (its last byte changed breaks it); the plant its noise generator and sample, the
        // last f64 of which is set to NaN.
        let n = blob.len();
        let len_at = slots + 9 * f.desc.variables.len();
        let internal_len = u32::from_le_bytes(blob[len_at..len_at + 4].try_into().unwrap());
        assert_eq!(len_at + 4 + internal_len as usize, n - 8, "{model}: layout");
        let mut broken = blob.clone();
        if model == "Aerostat" {
            broken[n - 16..n - 8].copy_from_slice(&f64::NAN.to_le_bytes());
        } else {
            broken[n - 9] = b'#';
        }
        refused(&f, &rechecksum(broken), "refused", model);
        // The instance, after all these refusals, continues exactly like an uninterrupted run.
        let went_on: Vec<Vec<u64>> = (BEFORE..BEFORE + AFTER).map(|k| f.drive_step(k)).collect();
        assert_eq!(went_on, reference, "{model}: a refusal changed the run");
    }
}

#[test]
fn a_blob_of_one_model_is_refused_by_the_others() {
    let blobs: Vec<(&str, Vec<u8>)> = MODELS
        .iter()
        .map(|&m| {
            let f = Fmu::new(m);
            f.init(None);
            f.drive_step(0);
            (m, f.serialize())
        })
        .collect();
    for target in MODELS {
        let f = Fmu::new(target);
        f.init(None);
        f.drive_step(0);
        for (source, blob) in &blobs {
            if *source == target {
                assert_eq!(f.restore(blob), OK, "{target}: its own blob");
            } else {
                refused(
                    &f,
                    blob,
                    "belongs to model",
                    &format!("{source} -> {target}"),
                );
            }
        }
    }
}

/// Where the child process writes its blobs, named after the parent's process id.
fn exchange_dir() -> PathBuf {
    std::env::temp_dir().join(format!("fmu-hardening-{}", std::process::id()))
}

const CHILD_ENV: &str = "FMU_HARDENING_STATE_DIR";

/// The child's part of [`a_state_serialised_in_another_process_replays_bit_exactly`]: run each
/// model to `BEFORE` and write its blob to `$FMU_HARDENING_STATE_DIR/<model>.blob`.
#[test]
#[ignore = "the child process of a_state_serialised_in_another_process_replays_bit_exactly"]
fn child_writes_states() {
    let dir = PathBuf::from(std::env::var(CHILD_ENV).expect("run by the parent test"));
    for model in MODELS {
        let f = Fmu::new(model);
        f.init(None);
        for k in 0..BEFORE {
            f.drive_step(k);
        }
        std::fs::write(dir.join(format!("{model}.blob")), f.serialize()).unwrap();
    }
}

#[test]
fn a_state_serialised_in_another_process_replays_bit_exactly() {
    let dir = exchange_dir();
    std::fs::create_dir_all(&dir).unwrap();
    let out = Command::new(std::env::current_exe().unwrap())
        .args(["--exact", "child_writes_states", "--ignored", "--quiet"])
        .env(CHILD_ENV, &dir)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "child failed: {}",
        String::from_utf8_lossy(&out.stdout)
    );
    for model in MODELS {
        let blob = std::fs::read(dir.join(format!("{model}.blob"))).unwrap();
        let reference = reference_run(model, BEFORE + AFTER);
        // A fresh instance, not even initialised: the blob carries the whole state.
        let f = Fmu::new(model);
        assert_eq!(f.restore(&blob), OK, "{model}: {:?}", f.messages());
        let went_on: Vec<Vec<u64>> = (BEFORE..BEFORE + AFTER).map(|k| f.drive_step(k)).collect();
        assert_eq!(
            went_on,
            reference[BEFORE as usize..],
            "{model}: the restored run differs"
        );
    }
    std::fs::remove_dir_all(&dir).unwrap();
}
