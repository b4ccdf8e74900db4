//! The built FMI 3.0 FMUs (`target/fmu/fmi3`), loaded by the Rust `fmi` importer (`fmi3`
//! feature): `Aerostat` steps and matches the plant crate bit for bit; `AerostatFTC` and
//! `AerostatController` load and step with finite outputs.
//!
//! These tests need the FMUs built first (`cargo xtask fmu`), so they are ignored in the plain
//! workspace run; run them with `FMU_DIR=target/fmu cargo test -p fmi3 -- --ignored`.

use std::path::PathBuf;

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::InstanceCS;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use fmi::traits::FmiImport;

const STEP: f64 = 0.01;

fn fmu_path(id: &str) -> PathBuf {
    let dir =
        std::env::var("FMU_DIR").expect("FMU_DIR must point at the built FMUs (cargo xtask fmu)");
    PathBuf::from(dir).join("fmi3").join(format!("{id}.fmu"))
}

fn load(id: &str) -> Fmi3Import {
    fmi::import::from_path(fmu_path(id)).unwrap_or_else(|e| panic!("{id}.fmu loads: {e}"))
}

/// The value reference of `name`, from the description as the importer read it.
fn vr(import: &Fmi3Import, name: &str) -> u32 {
    import
        .model_description()
        .model_variables
        .iter_abstract()
        .find(|v| v.name() == name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .value_reference()
}

fn start(import: &Fmi3Import) -> InstanceCS {
    let mut inst = import
        .instantiate_cs("fmi3-import", false, false, false, false, &[])
        .expect("instantiates");
    inst.enter_initialization_mode(None, 0.0, None)
        .expect("init");
    inst.exit_initialization_mode().expect("exit init");
    inst
}

#[test]
#[ignore = "needs the FMUs: cargo xtask fmu, then FMU_DIR=target/fmu"]
fn aerostat_steps_like_the_plant_crate() {
    let import = load("Aerostat");
    let mut inst = start(&import);
    let f = [15.0, 12.0, 3.0, 0.0];
    let mu = [1.2, 1.57, -0.4, 0.0];
    inst.set_float64(&[vr(&import, "f_cmd")], &f)
        .expect("f_cmd");
    inst.set_float64(&[vr(&import, "mu_cmd")], &mu)
        .expect("mu_cmd");
    let mut plant =
        plant::Aerostat::new(plant::Params::default(), plant::State::default()).expect("plant");
    let faults = plant::Faults::default();
    let cmd = plant::Command { f, mu };
    let states: Vec<u32> = ["x", "y", "z", "psi", "u", "v", "w", "r"]
        .iter()
        .map(|n| vr(&import, n))
        .collect();
    for k in 0..200 {
        step(&mut inst, k).unwrap_or_else(|e| panic!("Aerostat: step {k}: {e}"));
        plant
            .step(&cmd, &faults, &[0.0; 3], STEP)
            .expect("plant step");
        let mut s = [0.0; 8];
        inst.get_float64(&states, &mut s).expect("states");
        let p = plant.state();
        let want: Vec<f64> = p.eta.iter().chain(&p.nu).copied().collect();
        assert_eq!(s.to_vec(), want, "step {k}");
    }
}

/// The `k`-th communication step of `STEP` from `k * STEP`; the FMU must report having reached
/// its end (no early return).
fn step(inst: &mut InstanceCS, k: u32) -> Result<(), String> {
    let (mut event, mut terminate, mut early, mut last) = (false, false, false, 0.0);
    let t = f64::from(k) * STEP;
    inst.do_step(
        t,
        STEP,
        true,
        &mut event,
        &mut terminate,
        &mut early,
        &mut last,
    )
    .map_err(|e| format!("{e:?}"))?;
    if last != t + STEP {
        return Err(format!("reached {last}, not {}", t + STEP));
    }
    Ok(())
}

/// Steps `id` for `steps` steps; returns every Float64 output (all elements) after the last.
fn step_all(id: &str, steps: u32) -> Vec<f64> {
    let import = load(id);
    let outputs: Vec<(u32, usize)> = import
        .model_description()
        .model_variables
        .iter_abstract()
        .filter(|v| v.causality() == fmi::schema::fmi3::Causality::Output)
        .filter(|v| v.data_type() == fmi::schema::fmi3::VariableType::FmiFloat64)
        .map(|v| (v.value_reference(), 4))
        .collect();
    let mut inst = start(&import);
    for k in 0..steps {
        step(&mut inst, k).unwrap_or_else(|e| panic!("{id}: step {k}: {e}"));
    }
    let mut all = Vec::new();
    for (vr, n) in outputs {
        let mut x = vec![f64::NAN; n];
        inst.get_float64(&[vr], &mut x).expect("output");
        all.extend(x.into_iter().filter(|x| !x.is_nan()));
    }
    all
}

#[test]
#[ignore = "needs the FMUs: cargo xtask fmu, then FMU_DIR=target/fmu"]
fn ftc_and_controller_load_and_step() {
    for id in ["AerostatFTC", "AerostatController"] {
        let outputs = step_all(id, 300);
        assert!(outputs.len() > 40, "{id}: {} outputs", outputs.len());
        assert!(outputs.iter().all(|x| x.is_finite()), "{id}");
        assert!(outputs.iter().any(|x| *x != 0.0), "{id}: all zero");
    }
}
