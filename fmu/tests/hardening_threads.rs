//! Concurrency through the C API: eight instances of the three models (3 Aerostat, 3
//! AerostatController, 2 AerostatFTC) running at the same time on eight threads produce, step
//! for step, bit for bit the outputs of the same runs made one after the other. The library
//! holds no global mutable state, so no instance can see another.
#![cfg(all(
    target_os = "linux",
    any(target_arch = "x86_64", target_arch = "aarch64")
))]

mod hardening_common;

use hardening_common::{reference_run, MODELS};

/// Steps per run (chosen: long enough for the eight threads to overlap, short enough for
/// a debug build).
const STEPS: u64 = 150;

#[test]
fn eight_instances_on_eight_threads_equal_sequential_runs() {
    let models: Vec<&str> = (0..8).map(|k| MODELS[k % 3]).collect();
    let sequential: Vec<Vec<Vec<u64>>> = models.iter().map(|m| reference_run(m, STEPS)).collect();
    let parallel: Vec<Vec<Vec<u64>>> = std::thread::scope(|s| {
        let handles: Vec<_> = models
            .iter()
            .map(|&m| s.spawn(move || reference_run(m, STEPS)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for (k, m) in models.iter().enumerate() {
        assert_eq!(parallel[k], sequential[k], "thread {k} ({m})");
        // The run did something: the outputs changed over it.
        assert_ne!(sequential[k][0], sequential[k][STEPS as usize - 1], "{m}");
    }
}
