//! Benchmark (not a test): `Aerostat` and `AerostatController` coupled by name in a
//! Gauss-Seidel master at h = Ts, in-process through the layer's instance API (the code the
//! cdylib serves, without a C importer's overhead): the paper's scenario, 200 s at 0.01 s, qp
//! allocator, compensation `force`. Prints the wall time per communication step, split into the
//! controller's share (set inputs, read outputs, step) and the plant's.
//!
//! Usage: `cargo bench -p bench --bench coupled` (`cargo xtask bench-fmu`).

use std::process::ExitCode;
use std::time::{Duration, Instant};

use fmi2_export::description::{Causality, VarType};
use fmi2_export::instance::{Fmi2Status, Instance, LogSink};

const STOP: f64 = 200.0;
const STEP: f64 = 0.01;
const REPEATS: usize = 3;

struct Quiet;

impl LogSink for Quiet {
    fn log(&self, status: Fmi2Status, _category: &str, message: &str) {
        if status >= Fmi2Status::Warning {
            eprintln!("FMU: {message}");
        }
    }
}

fn instance(model: &str) -> Result<Instance, String> {
    let entry = fmu::model(model).ok_or_else(|| format!("no model {model}"))?;
    let mut inst = Instance::new(model, entry, false, Box::new(Quiet));
    inst.setup_experiment(0.0, Some(STOP))
        .map_err(|e| e.message)?;
    inst.enter_initialization_mode().map_err(|e| e.message)?;
    Ok(inst)
}

/// Real variables of `inst` with the given causality, by name.
fn reals(inst: &Instance, causality: Causality) -> Vec<(String, u32)> {
    inst.description()
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == causality && v.kind == VarType::Real)
        .map(|(k, v)| (v.name.clone(), k as u32))
        .collect()
}

/// (source vr, sink vr) for every sink input with a source output of the same name.
fn connect(source: &Instance, sink: &Instance) -> (Vec<u32>, Vec<u32>) {
    let outs = reals(source, Causality::Output);
    reals(sink, Causality::Input)
        .into_iter()
        .filter_map(|(name, to)| {
            outs.iter()
                .find(|(n, _)| *n == name)
                .map(|(_, from)| (*from, to))
        })
        .unzip()
}

/// The paper's thrust and angle offsets (section 4.2.3; `control::paper_faults`).
fn faults(t: f64) -> ([f64; 4], [f64; 4]) {
    let f = control::paper_faults(t);
    (f.map(|p| p.df), f.map(|p| p.dmu))
}

struct Run {
    wall: Duration,
    controller: Duration,
}

fn run() -> Result<Run, String> {
    let mut plant = instance("Aerostat")?;
    let mut ctrl = instance("AerostatController")?;
    let alloc = ctrl
        .description()
        .value_reference("allocator")
        .ok_or("no allocator parameter")?;
    ctrl.set_integer(&[alloc], &[2]).map_err(|e| e.message)?;
    plant.exit_initialization_mode().map_err(|e| e.message)?;
    ctrl.exit_initialization_mode().map_err(|e| e.message)?;
    let (p_out, c_in) = connect(&plant, &ctrl);
    let (c_out, p_in) = connect(&ctrl, &plant);
    if c_in.is_empty() || p_in.is_empty() {
        return Err("the models share no variable names".into());
    }
    let names = |prefix: &str| -> Result<Vec<u32>, String> {
        (1..=4)
            .map(|i| {
                plant
                    .description()
                    .value_reference(&format!("{prefix}[{i}]"))
                    .ok_or_else(|| format!("no {prefix}[{i}]"))
            })
            .collect()
    };
    let (df, dmu) = (names("fault.df")?, names("fault.dmu")?);
    let mut a = vec![0.0; p_out.len()];
    let mut b = vec![0.0; c_out.len()];
    let n = (STOP / STEP).round() as u64;
    let mut in_controller = Duration::ZERO;
    let start = Instant::now();
    for k in 0..n {
        let t = k as f64 * STEP;
        let (f, m) = faults(t);
        plant.set_real(&df, &f).map_err(|e| e.message)?;
        plant.set_real(&dmu, &m).map_err(|e| e.message)?;
        plant.get_real(&p_out, &mut a).map_err(|e| e.message)?;
        let c0 = Instant::now();
        ctrl.set_real(&c_in, &a).map_err(|e| e.message)?;
        ctrl.get_real(&c_out, &mut b).map_err(|e| e.message)?;
        ctrl.do_step(t, STEP).map_err(|e| e.message)?;
        in_controller += c0.elapsed();
        plant.set_real(&p_in, &b).map_err(|e| e.message)?;
        plant.do_step(t, STEP).map_err(|e| e.message)?;
    }
    Ok(Run {
        wall: start.elapsed(),
        controller: in_controller,
    })
}

fn main() -> ExitCode {
    let mut best: Option<Run> = None;
    for _ in 0..REPEATS {
        match run() {
            Ok(r) => {
                if best.as_ref().is_none_or(|b| r.wall < b.wall) {
                    best = Some(r);
                }
            }
            Err(e) => {
                eprintln!("bench_coupled: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    let Some(r) = best else {
        return ExitCode::FAILURE;
    };
    let steps = (STOP / STEP).round();
    println!(
        "Aerostat + AerostatController, Gauss-Seidel at h = Ts, paper scenario (qp, force), \
         best of {REPEATS}:"
    );
    println!(
        "  {:.1} us per step ({:.1} us in the controller), real-time factor {:.0}",
        r.wall.as_secs_f64() * 1e6 / steps,
        r.controller.as_secs_f64() * 1e6 / steps,
        STOP / r.wall.as_secs_f64()
    );
    ExitCode::SUCCESS
}
