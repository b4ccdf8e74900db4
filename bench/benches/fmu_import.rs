//! Benchmark (not a test): `fmi2DoStep` throughput of `Aerostat.fmu` through the Rust `fmi`
//! importer, and the real-time factor of the paper's scenario, 200 s at 0.01 s steps.
//!
//! Usage: `cargo bench -p bench --bench fmu_import` with `FMU_DIR` set to the folder of the
//! built FMUs (run by `cargo xtask bench-fmu`).

use std::process::ExitCode;
use std::time::Instant;

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::{FmiImport, FmiInstance};

/// The paper's tracking scenario (the default experiment, `docs/architecture.md`, FMU
/// interfaces).
const STOP: f64 = 200.0;
const STEP: f64 = 0.01;

fn run(path: &str) -> Result<(), String> {
    let import: Fmi2Import = fmi::import::from_path(path).map_err(|e| e.to_string())?;
    let md = import.model_description();
    let vr = |name: &str| {
        md.model_variable_by_name(name)
            .map(|v| v.value_reference)
            .map_err(|e| e.to_string())
    };
    let inputs = [
        vr("f_cmd[1]")?,
        vr("f_cmd[2]")?,
        vr("mu_cmd[1]")?,
        vr("mu_cmd[2]")?,
    ];
    let outputs = [vr("x")?, vr("y")?, vr("psi")?, vr("udot")?];
    let mut inst = import
        .instantiate_cs("bench", false, false)
        .map_err(|e| e.to_string())?;
    FmiInstance::enter_initialization_mode(&mut inst, None, 0.0, Some(STOP))
        .map_err(|e| e.to_string())?;
    FmiInstance::exit_initialization_mode(&mut inst).map_err(|e| e.to_string())?;
    let n = (STOP / STEP).round() as u64;
    let mut out = [0.0; 4];
    let t0 = Instant::now();
    for k in 0..n {
        // A master's loop: set inputs, step, read outputs.
        let t = k as f64 * STEP;
        let vals = [10.0, 10.0, 1.5, 1.0 + 0.1 * (0.1 * t).sin()];
        inst.set_real(&inputs, &vals).map_err(|e| e.to_string())?;
        inst.do_step(t, (k + 1) as f64 * STEP - t, true)
            .map_err(|e| e.to_string())?;
        inst.get_real(&outputs, &mut out)
            .map_err(|e| e.to_string())?;
    }
    let wall = t0.elapsed().as_secs_f64();
    println!(
        "Rust fmi importer: {n} doSteps of {STEP} s (RK4 at h_int = 1 ms) in {wall:.3} s: \
         {:.0} steps/s, real-time factor {:.0}x (x = {:.3} m at {STOP} s)",
        n as f64 / wall,
        STOP / wall,
        out[0]
    );
    Ok(())
}

fn main() -> ExitCode {
    let Some(dir) = std::env::var_os("FMU_DIR") else {
        eprintln!(
            "fmu_import: set FMU_DIR to the folder of the built FMUs (`cargo xtask bench-fmu`)"
        );
        return ExitCode::FAILURE;
    };
    let path = std::path::Path::new(&dir).join("Aerostat.fmu");
    match run(&path.to_string_lossy()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("fmu_import: {e}");
            ExitCode::FAILURE
        }
    }
}
