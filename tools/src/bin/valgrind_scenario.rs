//! The paper scenario through all three built FMUs, loaded by the Rust `fmi` importer (unzipped
//! and `dlopen`ed like any master does), for a memory checker (not a test by itself).
//!
//! - `AerostatFTC.fmu`: the closed loop over the default experiment (0 to `STOP` s at 0.01 s)
//!   with the paper's fault schedule (section 4.2.3, `control::paper_faults`) set as inputs.
//! - `Aerostat.fmu` and `AerostatController.fmu` coupled by name (Gauss-Seidel at h = Ts, see
//!   `fmu/README.md`, Coupling by name): the plant gets the controller's commands and the
//!   paper's faults, the controller a plausible measurement sequence, the plant's own outputs,
//!   every step.
//!
//! Every 500 steps each instance also saves, serialises, deserialises and restores its FMU
//! state, so that the state functions run under the checker too. The program fails if a call
//! fails or an output is not finite, and prints the final positions.
//!
//! Usage: `valgrind_scenario <fmu dir> [stop time, s]` (`cargo xtask test` and `cargo xtask
//! valgrind` run it under `valgrind` for the full 200 s; a shorter stop time is for quick
//! checks by hand).

use std::path::Path;
use std::process::ExitCode;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common, InstanceCS};
use fmi::traits::{FmiImport, FmiInstance, FmiStatus};

/// The default experiment's step (`docs/architecture.md`, FMU interfaces; the controller's `Ts`).
const STEP: f64 = 0.01;
/// The default experiment's stop time, s.
const STOP: f64 = 200.0;
/// Steps between two state save/serialise/deserialise round trips (chosen: a few dozen per run).
const STATE_EVERY: u64 = 500;

const POSE: [&str; 8] = ["x", "y", "z", "psi", "u", "v", "w", "r"];
const ACCEL: [&str; 4] = ["udot", "vdot", "wdot", "rdot"];

type Res<T> = Result<T, String>;

fn err(e: impl std::fmt::Display) -> String {
    e.to_string()
}

fn load(dir: &Path, model: &str) -> Res<Fmi2Import> {
    fmi::import::from_path(dir.join(format!("{model}.fmu"))).map_err(|e| format!("{model}: {e}"))
}

fn vrs(import: &Fmi2Import, names: &[String]) -> Res<Vec<u32>> {
    let md = import.model_description();
    names
        .iter()
        .map(|n| {
            md.model_variable_by_name(n)
                .map(|v| v.value_reference)
                .map_err(|e| format!("{n}: {e}"))
        })
        .collect()
}

fn indexed(base: &str) -> Vec<String> {
    (1..=4).map(|i| format!("{base}[{i}]")).collect()
}

fn names(list: &[&str]) -> Vec<String> {
    list.iter().map(|s| (*s).to_owned()).collect()
}

fn start(import: &Fmi2Import, name: &str, stop: f64) -> Res<InstanceCS> {
    let mut inst = import.instantiate_cs(name, false, false).map_err(err)?;
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, Some(stop)).map_err(err)?;
    FmiInstance::exit_initialization_mode(&mut inst).map_err(err)?;
    Ok(inst)
}

/// The fault inputs of the paper schedule at `t`: Reals `df dmu e mu_stuck`, Booleans `stuck`.
struct FaultVrs {
    reals: Vec<u32>,
    stuck: Vec<u32>,
    with_offsets: bool,
}

impl FaultVrs {
    fn new(import: &Fmi2Import, with_offsets: bool) -> Res<Self> {
        let mut reals = Vec::new();
        if with_offsets {
            reals.extend(indexed("fault.df"));
            reals.extend(indexed("fault.dmu"));
        }
        reals.extend(indexed("fault.e"));
        reals.extend(indexed("fault.mu_stuck"));
        Ok(Self {
            reals: vrs(import, &reals)?,
            stuck: vrs(import, &indexed("fault.stuck"))?,
            with_offsets,
        })
    }

    fn set(&self, inst: &mut InstanceCS, t: f64) -> Res<()> {
        let f = control::paper_faults(t);
        let mut vals = Vec::new();
        if self.with_offsets {
            vals.extend(f.iter().map(|p| p.df));
            vals.extend(f.iter().map(|p| p.dmu));
        }
        vals.extend(f.iter().map(|p| p.e));
        vals.extend(f.iter().map(|p| p.mu_stuck));
        inst.set_real(&self.reals, &vals).map_err(err)?;
        let stuck: Vec<i32> = f.iter().map(|p| i32::from(p.stuck)).collect();
        inst.set_boolean(&self.stuck, &stuck).map_err(err)?;
        Ok(())
    }
}

/// Saves, serialises, deserialises, restores (into the same instance: the run goes on
/// unchanged) and frees a state.
fn state_round_trip(inst: &mut InstanceCS) -> Res<()> {
    let saved = inst.get_fmu_state().map_err(err)?;
    let blob = inst.serialize_fmu_state(&saved).map_err(err)?;
    let back = inst.deserialize_fmu_state(&blob).map_err(err)?;
    inst.set_fmu_state(&back).ok().map_err(err)?;
    Ok(())
}

fn finite(what: &str, t: f64, xs: &[f64]) -> Res<()> {
    match xs.iter().position(|x| !x.is_finite()) {
        Some(i) => Err(format!("{what}: output {i} is {} at t = {t}", xs[i])),
        None => Ok(()),
    }
}

fn ftc(dir: &Path, stop: f64, n: u64) -> Res<Vec<f64>> {
    let import = load(dir, "AerostatFTC")?;
    let mut inst = start(&import, "ftc", stop)?;
    let faults = FaultVrs::new(&import, true)?;
    let mut out_names = names(&POSE);
    out_names.extend(indexed("f_cmd"));
    out_names.extend(indexed("mu_cmd"));
    let outs = vrs(&import, &out_names)?;
    let mut y = vec![0.0; outs.len()];
    for k in 0..n {
        let t = k as f64 * STEP;
        faults.set(&mut inst, t)?;
        inst.do_step(t, (k + 1) as f64 * STEP - t, true)
            .map_err(err)?;
        inst.get_real(&outs, &mut y).map_err(err)?;
        finite("AerostatFTC", t, &y)?;
        if k % STATE_EVERY == 0 {
            state_round_trip(&mut inst)?;
        }
    }
    Common::terminate(&mut inst).map_err(err)?;
    Ok(y[..4].to_vec())
}

fn coupled(dir: &Path, stop: f64, n: u64) -> Res<Vec<f64>> {
    let plant_import = load(dir, "Aerostat")?;
    let ctrl_import = load(dir, "AerostatController")?;
    let mut plant = start(&plant_import, "plant", stop)?;
    let mut ctrl = start(&ctrl_import, "controller", stop)?;
    let plant_faults = FaultVrs::new(&plant_import, true)?;
    let ctrl_faults = FaultVrs::new(&ctrl_import, false)?;
    // Measurements: plant outputs to the controller inputs of the same names.
    let mut meas = names(&POSE);
    meas.extend(names(&ACCEL));
    meas.extend(indexed("mu"));
    let meas_out = vrs(&plant_import, &meas)?;
    let meas_in = vrs(&ctrl_import, &meas)?;
    // Commands: controller outputs to the plant inputs of the same names.
    let mut cmd = indexed("f_cmd");
    cmd.extend(indexed("mu_cmd"));
    let cmd_out = vrs(&ctrl_import, &cmd)?;
    let cmd_in = vrs(&plant_import, &cmd)?;
    let mut m = vec![0.0; meas.len()];
    let mut c = vec![0.0; cmd.len()];
    for k in 0..n {
        let t = k as f64 * STEP;
        let h = (k + 1) as f64 * STEP - t;
        plant.get_real(&meas_out, &mut m).map_err(err)?;
        finite("Aerostat", t, &m)?;
        ctrl.set_real(&meas_in, &m).map_err(err)?;
        ctrl_faults.set(&mut ctrl, t)?;
        ctrl.get_real(&cmd_out, &mut c).map_err(err)?;
        finite("AerostatController", t, &c)?;
        plant.set_real(&cmd_in, &c).map_err(err)?;
        plant_faults.set(&mut plant, t)?;
        plant.do_step(t, h, true).map_err(err)?;
        ctrl.do_step(t, h, true).map_err(err)?;
        if k % STATE_EVERY == 0 {
            state_round_trip(&mut plant)?;
            state_round_trip(&mut ctrl)?;
        }
    }
    Common::terminate(&mut plant).map_err(err)?;
    Common::terminate(&mut ctrl).map_err(err)?;
    plant.get_real(&meas_out, &mut m).map_err(err)?;
    Ok(m[..4].to_vec())
}

fn run(dir: &Path, stop: f64) -> Res<()> {
    let n = (stop / STEP).round() as u64;
    let a = ftc(dir, stop, n)?;
    println!("AerostatFTC, {n} steps to {stop} s: x y z psi = {a:?}");
    let b = coupled(dir, stop, n)?;
    println!("Aerostat + AerostatController coupled, {n} steps: x y z psi = {b:?}");
    Ok(())
}

fn main() -> ExitCode {
    let mut args = std::env::args().skip(1);
    let Some(dir) = args.next() else {
        eprintln!("usage: valgrind_scenario <fmu dir> [stop time, s]");
        return ExitCode::FAILURE;
    };
    let stop = match args.next().map(|s| s.parse::<f64>()) {
        None => STOP,
        Some(Ok(s)) if s > 0.0 && s <= STOP => s,
        Some(_) => {
            eprintln!("valgrind_scenario: the stop time must be in (0, {STOP}] s");
            return ExitCode::FAILURE;
        }
    };
    match run(Path::new(&dir), stop) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("valgrind_scenario: {e}");
            ExitCode::FAILURE
        }
    }
}
