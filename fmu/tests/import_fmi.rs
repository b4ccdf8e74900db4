//! The built `Aerostat.fmu`, loaded by a second importer (the Rust `fmi` crate): it runs the
//! plant crate's trajectory bit-exactly (same arithmetic behind the C ABI), two instances on
//! two threads give the results of two runs one after the other, and saving, restoring and
//! (de)serialising the FMU state round-trips bit-exactly, while a corrupted blob is refused.
//!
//! These tests need the FMU built first, so they are ignored in the plain workspace run and
//! `cargo xtask test` runs them after `cargo xtask fmu` with `FMU_DIR` set; without it they fail.

use std::path::PathBuf;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance, FmiStatus};
use plant::{Aerostat, Command, Faults, Params, State};

const STEP: f64 = 0.01;

fn fmu_path() -> PathBuf {
    let dir =
        std::env::var("FMU_DIR").expect("FMU_DIR must point at the built FMUs (cargo xtask test)");
    PathBuf::from(dir).join("Aerostat.fmu")
}

fn load() -> Fmi2Import {
    fmi::import::from_path(fmu_path()).expect("Aerostat.fmu loads")
}

fn vr(import: &Fmi2Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variable_by_name(name)
        .unwrap_or_else(|_| panic!("no variable {name}"))
        .value_reference
}

/// The test's inputs: thrust on three propellers, one angle stuck.
fn command() -> Command {
    Command {
        f: [15.0, 12.0, 3.0, 0.0],
        mu: [1.2, 1.57, -0.4, 0.0],
    }
}

fn start(import: &Fmi2Import, name: &str) -> InstanceCS {
    let mut inst = import
        .instantiate_cs(name, false, true)
        .expect("instantiates");
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, None).expect("init");
    FmiInstance::exit_initialization_mode(&mut inst).expect("exit init");
    let cmd = command();
    let mut vrs = Vec::new();
    let mut vals = Vec::new();
    for i in 1..=4 {
        vrs.push(vr(import, &format!("f_cmd[{i}]")));
        vals.push(cmd.f[i - 1]);
        vrs.push(vr(import, &format!("mu_cmd[{i}]")));
        vals.push(cmd.mu[i - 1]);
    }
    vrs.push(vr(import, "fault.mu_stuck[3]"));
    vals.push(0.3);
    inst.set_real(&vrs, &vals).expect("set inputs");
    inst.set_boolean(&[vr(import, "fault.stuck[3]")], &[1])
        .expect("set stuck");
    inst
}

fn states(import: &Fmi2Import) -> Vec<u32> {
    ["x", "y", "z", "psi", "u", "v", "w", "r"]
        .iter()
        .map(|n| vr(import, n))
        .collect()
}

/// Steps from step index `from` to `to`, returning the state after each step.
fn run(inst: &mut InstanceCS, import: &Fmi2Import, from: u32, to: u32) -> Vec<[f64; 8]> {
    let vrs = states(import);
    (from..to)
        .map(|k| {
            inst.do_step(f64::from(k) * STEP, STEP, true).expect("step");
            let mut s = [0.0; 8];
            inst.get_real(&vrs, &mut s).expect("get");
            s
        })
        .collect()
}

#[test]
#[ignore = "needs the built FMU: run by `cargo xtask test` (FMU_DIR)"]
fn fmi_crate_run_matches_the_plant_crate_bit_exactly() {
    let import = load();
    let mut inst = start(&import, "a");
    let got = run(&mut inst, &import, 0, 100);

    let mut faults = Faults::default();
    faults[2].stuck = true;
    faults[2].mu_stuck = 0.3;
    let mut plant = Aerostat::new(Params::default(), State::default()).unwrap();
    for (k, row) in got.iter().enumerate() {
        plant.step(&command(), &faults, &[0.0; 3], STEP).unwrap();
        let s = plant.state();
        let want: Vec<f64> = s.eta.iter().chain(&s.nu).copied().collect();
        assert_eq!(row.to_vec(), want, "step {k}");
    }
    assert!(got[99][0].abs() > 1e-3, "the aerostat moved");
}

#[test]
#[ignore = "needs the built FMU: run by `cargo xtask test` (FMU_DIR)"]
fn two_instances_on_two_threads_equal_two_sequential_runs() {
    let import = load();
    let sequential: Vec<Vec<[f64; 8]>> = (0..2)
        .map(|k| run(&mut start(&import, &format!("seq{k}")), &import, 0, 200))
        .collect();
    let parallel: Vec<Vec<[f64; 8]>> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..2)
            .map(|k| {
                let import = &import;
                s.spawn(move || run(&mut start(import, &format!("par{k}")), import, 0, 200))
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    assert_eq!(parallel, sequential);
    assert_eq!(sequential[0], sequential[1]);
}

#[test]
#[ignore = "needs the built FMU: run by `cargo xtask test` (FMU_DIR)"]
fn saved_restored_and_serialised_states_continue_bit_exactly() {
    let import = load();
    let mut inst = start(&import, "save");
    run(&mut inst, &import, 0, 50);
    let saved = inst.get_fmu_state().expect("get state");
    let reference = run(&mut inst, &import, 50, 100);

    // Restore in the same instance and redo the same steps.
    inst.set_fmu_state(&saved).ok().expect("restore");
    assert_eq!(run(&mut inst, &import, 50, 100), reference);

    // Serialise, deserialise into a fresh instance and continue there.
    let blob = inst.serialize_fmu_state(&saved).expect("serialise");
    let mut other = import.instantiate_cs("other", false, true).unwrap();
    let restored = other.deserialize_fmu_state(&blob).expect("deserialise");
    other.set_fmu_state(&restored).ok().expect("restore");
    assert_eq!(run(&mut other, &import, 50, 100), reference);

    // A corrupted or truncated blob is refused.
    let mut bad = blob.clone();
    let mid = bad.len() / 2;
    bad[mid] ^= 0x10;
    assert!(other.deserialize_fmu_state(&bad).is_err());
    Common::reset(&mut other).expect("reset");
    assert!(other
        .deserialize_fmu_state(&blob[..blob.len() - 1])
        .is_err());
}
