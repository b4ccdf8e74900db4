//! Project automation (`cargo xtask <task>`), one subcommand per task so that the README,
//! CI and developers run the very same steps.
//!
//! - `cargo xtask test`: every test of the workspace: Rust tests and doc tests, then the FMUs
//!   are built, the Rust importer test runs against them, and the Python harness (`pytest
//!   tests/` in `.venv`, created if missing).
//! - `cargo xtask fmu`: builds the release library and writes `<target>/fmu/<Model>.fmu` for
//!   every model, with the modelDescription generated from the model's Rust table (also
//!   written to `modelDescription/<Model>.xml`, the committed copy), and the SSP system
//!   `<target>/fmu/AerostatSystem.ssp` of the plant and the controller (`ssp.rs`).
//! - `cargo xtask bench-fmu`: doStep throughput and real-time factor through the Rust importer
//!   and fmpy, and the plant and controller FMUs coupled in-process (not a test).
//! - `cargo xtask bench-ftc`: real-time factor of the paper's closed-loop scenario, natively
//!   and through `AerostatFTC.fmu` in fmpy, for pinv and qp (not a test).
//! - `cargo xtask soak [seconds] [seed]`: the soak run of `AerostatFTC` in-process (release,
//!   default 24 simulated hours: seeded fault schedule, wind, moving setpoints, qp), printing
//!   wall time, real-time factor, memory and error figures (`cargo xtask test` runs 400 s).
//! - `cargo xtask fuzz [cases]`: the C-API fuzzers (`fmu/tests/hardening_fuzz.rs`) with many
//!   cases in a release build (`cargo xtask test` runs them with a few cases).
//! - `cargo xtask valgrind`: the full paper scenario of the three FMUs under valgrind memcheck
//!   (also a step of `cargo xtask test`).
//! - `cargo xtask demo`: the main job: the Fig. 3-7 fault forces, the FMUs, and the paper
//!   scenario with the pinv-against-qp saturation study through `AerostatFTC.fmu` in fmpy,
//!   writing plots and a summary to `out/`.

use std::env;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

mod fmi3_fmus;
mod package;
mod ssp;

/// Python packages of the test and demo venv, pinned where the project depends on behaviour.
const PYTHON_PACKAGES: &[&str] = &[
    "fmpy==0.3.32",
    "pytest",
    "numpy",
    "matplotlib",
    "ecospy",
    "dask[distributed]==2026.8.0",
    "tqdm==4.70.1",
];

fn main() -> ExitCode {
    let args: Vec<String> = env::args().skip(1).collect();
    let task = args.first().map(String::as_str).unwrap_or("help");
    let result = match task {
        "test" => test(),
        "fmu" => fmu().map(|_| ()),
        "bench-fmu" => bench_fmu(),
        "bench-ftc" => bench_ftc(),
        "soak" => soak(&args[1..]),
        "demo" => demo(),
        "fuzz" => fuzz(args.get(1).map(String::as_str)),
        "valgrind" => valgrind(),
        "campaign" => campaign(&args[1..]),
        "help" | "--help" | "-h" => {
            print_help();
            Ok(())
        }
        other => Err(format!("unknown task `{other}`; run `cargo xtask help`")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}

fn print_help() {
    println!(
        "cargo xtask <task>\n\n\
         tasks:\n  \
         test       run every test of the workspace\n  \
         fmu        build target/fmu/<Model>.fmu for every model\n  \
         bench-fmu  doStep throughput through the Rust importer and fmpy\n  \
         bench-ftc  real-time factor of the paper scenario, natively and through fmpy\n  \
         soak [S]   S simulated seconds (default 24 h) of AerostatFTC under changing faults\n  \
         demo       run the main job, writing results to out/\n  \
         fuzz [N]   the C-API fuzzers with N cases per model (default {FUZZ_CASES}), release\n  \
         valgrind   the full paper scenario of the three FMUs under valgrind memcheck\n  \
         campaign [N] [--scheduler ADDRESS]  N fault scenarios, pinv against qp, on Dask\n"
    );
}

/// The workspace root: the parent of this crate's manifest directory.
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("xtask lives one level below the workspace root")
        .to_path_buf()
}

fn cargo() -> Command {
    let mut cmd = Command::new(env::var("CARGO").unwrap_or_else(|_| "cargo".into()));
    cmd.current_dir(root());
    cmd
}

/// Runs a command to completion, turning a non-zero exit into an error naming the command.
fn run(cmd: &mut Command) -> Result<(), String> {
    let shown = format!("{cmd:?}");
    eprintln!("xtask: running {shown}");
    let status = cmd
        .status()
        .map_err(|e| format!("could not start {shown}: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("{shown} failed with {status}"))
    }
}

fn test() -> Result<(), String> {
    // Every target but the benches: a bench is a measurement run on purpose (`cargo xtask
    // bench`), and some need built FMUs; clippy --all-targets still compiles them.
    run(cargo().args([
        "test",
        "--workspace",
        "--lib",
        "--bins",
        "--tests",
        "--examples",
    ]))?;
    run(cargo().args(["test", "--workspace", "--doc"]))?;
    let built = fmu()?;
    // The Rust importer tests (`fmi` crate) need the built FMUs, so they are ignored in the
    // workspace run above and run here, where FMU_DIR is set (they fail without it): the FMI
    // 2.0 importer test, and for the FMI 3.0 variants (issue 16) the importer and the
    // bad-value table against `<FMU_DIR>/fmi3`. Selected with `--workspace`, so that they are
    // built with the workspace run's features and reuse its build (`-p` resolves features per
    // package and rebuilt the layer and the models: minutes of CI).
    run(cargo()
        .args([
            "test",
            "--workspace",
            "--test",
            "import_fmi",
            "--test",
            "import_fmi3",
            "--test",
            "bad_values_fmi3",
            "--",
            "--ignored",
        ])
        .env("FMU_DIR", &built.fmu_dir))?;
    // The closed-loop cases of the reconfiguration take minutes in a debug build: release.
    run(cargo().args([
        "test",
        "--release",
        "-p",
        "control",
        "--test",
        "reconfigure",
        "--",
        "--ignored",
    ]))?;
    // Issue 11, against the oracle: an hour of the soak schedule told and estimated through
    // `AerostatFTC` (13 s in release, many minutes in debug). The 24-hour false-alarm run stays
    // a manual one (`cargo test --release -p tools --test identification long_run -- --ignored`).
    run(cargo().args([
        "test",
        "--release",
        "-p",
        "tools",
        "--test",
        "identification",
        "--",
        "--ignored",
        "long_soak",
    ]))?;
    valgrind_run(&built)?;
    let python = venv_python()?;
    run(Command::new(python)
        .args(["-m", "pytest", "-q", "tests/"])
        .current_dir(root())
        .env("FMU_DIR", &built.fmu_dir)
        .env("PLANT_TRAJECTORY", &built.plant_trajectory))?;
    Ok(())
}

/// Cases per model and property of `cargo xtask fuzz` without an argument (chosen: about 50 s
/// in a release build on the 2-core development machine; 20 000 take about 190 s).
const FUZZ_CASES: u32 = 5000;

/// `cargo xtask fuzz [cases]`: the proptest fuzzers of `fmu/tests/hardening_fuzz.rs` (random
/// C-API call sequences, random and mutated state blobs) with many cases, in a release build.
fn fuzz(cases: Option<&str>) -> Result<(), String> {
    let cases = match cases {
        None => FUZZ_CASES,
        Some(s) => s
            .parse()
            .map_err(|_| format!("fuzz: `{s}` is not a number of cases"))?,
    };
    run(cargo()
        .args(["test", "--release", "-p", "fmu", "--test", "hardening_fuzz"])
        .env("PROPTEST_CASES", cases.to_string()))
}

/// `cargo xtask valgrind`: the memory check of `cargo xtask test` on its own.
fn valgrind() -> Result<(), String> {
    let built = fmu()?;
    valgrind_run(&built)
}

/// Runs `tools/src/bin/valgrind_scenario.rs` (the three FMUs loaded by the `fmi` importer, the
/// full paper scenario, 200 s at 0.01 s) under valgrind memcheck; any memory error or definite
/// leak fails. About 45 s on the 2-core development machine.
fn valgrind_run(built: &Built) -> Result<(), String> {
    if Command::new("valgrind").arg("--version").output().is_err() {
        return Err("valgrind is not installed (run `bash .ci/deps`)".into());
    }
    let exe = build_release("tools", &["--bin", "valgrind_scenario"], "bin")?;
    let t0 = std::time::Instant::now();
    run(Command::new("valgrind")
        .args([
            "--error-exitcode=1",
            "--leak-check=full",
            "--errors-for-leak-kinds=definite",
            "--quiet",
        ])
        .arg(exe)
        .arg(&built.fmu_dir))?;
    eprintln!(
        "xtask: valgrind memcheck clean ({:.0} s)",
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}

/// What `cargo xtask fmu` built.
struct Built {
    /// Folder holding `<Model>.fmu`.
    fmu_dir: PathBuf,
    /// The `plant_trajectory` example (the plant's reference trajectory for the harness).
    plant_trajectory: PathBuf,
}

/// The cargo target directory (CARGO_TARGET_DIR if set, else what cargo metadata says).
fn target_dir() -> Result<PathBuf, String> {
    let out = cargo()
        .args(["metadata", "--format-version", "1", "--no-deps"])
        .output()
        .map_err(|e| format!("cannot run cargo metadata: {e}"))?;
    if !out.status.success() {
        return Err("cargo metadata failed".into());
    }
    let meta: serde_json::Value =
        serde_json::from_slice(&out.stdout).map_err(|e| format!("cargo metadata: {e}"))?;
    meta["target_directory"]
        .as_str()
        .map(PathBuf::from)
        .ok_or_else(|| "cargo metadata has no target_directory".into())
}

/// Builds release artifacts of `package`, returning the path of the given kind (`cdylib`,
/// `bin`) as cargo reports it.
fn build_release(package: &str, args: &[&str], kind: &str) -> Result<PathBuf, String> {
    let mut cmd = cargo();
    cmd.args([
        "build",
        "--release",
        "-p",
        package,
        "--message-format=json-render-diagnostics",
    ])
    .args(args)
    .stderr(std::process::Stdio::inherit());
    eprintln!("xtask: running {cmd:?}");
    let out = cmd
        .output()
        .map_err(|e| format!("cannot run cargo build: {e}"))?;
    if !out.status.success() {
        return Err("cargo build of the fmu package failed".into());
    }
    for line in String::from_utf8_lossy(&out.stdout).lines() {
        let Ok(msg) = serde_json::from_str::<serde_json::Value>(line) else {
            continue;
        };
        if msg["reason"] != "compiler-artifact" {
            continue;
        }
        let kinds = msg["target"]["kind"]
            .as_array()
            .cloned()
            .unwrap_or_default();
        if !kinds.iter().any(|k| k == kind) {
            continue;
        }
        // Dependencies can be cdylibs too (Clarabel and fmu are): only the package's own
        // library counts.
        if kind == "cdylib" && msg["target"]["name"] != package.replace('-', "_").as_str() {
            continue;
        }
        let path = if kind == "bin" {
            msg["executable"].as_str()
        } else {
            msg["filenames"].as_array().and_then(|f| {
                f.iter()
                    .filter_map(|x| x.as_str())
                    .find(|p| p.ends_with(std::env::consts::DLL_SUFFIX))
            })
        };
        if let Some(p) = path {
            return Ok(PathBuf::from(p));
        }
    }
    Err(format!("cargo build reported no {kind} artifact"))
}

/// The FMI 2.0 platform folder of this machine.
fn platform_folder() -> Result<&'static str, String> {
    match (env::consts::OS, env::consts::ARCH) {
        ("linux", "x86_64" | "aarch64") => Ok("linux64"),
        ("linux", "x86") => Ok("linux32"),
        ("macos", _) => Ok("darwin64"),
        ("windows", "x86_64") => Ok("win64"),
        (os, arch) => Err(format!("no FMI 2.0 platform folder for {os}/{arch}")),
    }
}

/// Builds the shared library and writes every model's `.fmu` (contents: `package`), the
/// committed `modelDescription/*.xml` updated if the tables changed; prints each FMU's size.
fn fmu() -> Result<Built, String> {
    let library = build_release("fmu", &["--lib"], "cdylib")?;
    let plant_trajectory = build_release("tools", &["--bin", "plant_trajectory"], "bin")?;
    let fmu_dir = target_dir()?.join("fmu");
    std::fs::create_dir_all(&fmu_dir)
        .map_err(|e| format!("cannot create {}: {e}", fmu_dir.display()))?;
    let binary = package::strip(&library, &fmu_dir.join("debug"))?;
    let platform = platform_folder()?;
    for entry in fmu::MODELS {
        let info = (entry.info)();
        let id = info.description.model_identifier;
        let committed = root().join("modelDescription").join(format!("{id}.xml"));
        if std::fs::read_to_string(&committed).ok().as_deref() != Some(info.xml.as_str()) {
            std::fs::write(&committed, &info.xml)
                .map_err(|e| format!("cannot write {}: {e}", committed.display()))?;
            eprintln!("xtask: updated {} (commit it)", committed.display());
        }
        let path = fmu_dir.join(format!("{id}.fmu"));
        let files = package::files(*entry, &binary, platform)?;
        let size = package::write_zip(&path, &files)?;
        eprintln!(
            "xtask: wrote {} ({:.2} MB; library {:.2} MB unzipped, debug information in {})",
            path.display(),
            size as f64 / 1e6,
            binary.len() as f64 / 1e6,
            fmu_dir.join("debug").display()
        );
    }
    ssp::write(&fmu_dir)?;
    fmi3_fmus::write(&fmu_dir)?;
    Ok(Built {
        fmu_dir,
        plant_trajectory,
    })
}

/// `cargo bench -p bench --bench <name>` with `FMU_DIR` set.
fn bench(name: &str, fmu_dir: Option<&Path>) -> Result<(), String> {
    let mut cmd = cargo();
    cmd.args(["bench", "-p", "bench", "--bench", name]);
    if let Some(dir) = fmu_dir {
        cmd.env("FMU_DIR", dir);
    }
    run(&mut cmd)
}

/// doStep throughput of `Aerostat.fmu` (Rust importer, fmpy), the plant and controller FMUs
/// coupled in-process, and `AerostatFTC.fmu` through a native C-ABI master.
fn bench_fmu() -> Result<(), String> {
    let built = fmu()?;
    bench("fmu_import", Some(&built.fmu_dir))?;
    bench("coupled", None)?;
    bench("native_master", Some(&built.fmu_dir))?;
    let python = venv_python()?;
    run(Command::new(python)
        .arg(root().join("bench").join("fmpy_aerostat.py"))
        .arg(built.fmu_dir.join("Aerostat.fmu")))?;
    Ok(())
}

/// Real-time factor of the paper's closed-loop scenario: natively (`control::ClosedLoop`) and
/// through `AerostatFTC.fmu` in fmpy, for each allocator (not a test).
fn bench_ftc() -> Result<(), String> {
    bench("closed_loop", None)?;
    let built = fmu()?;
    let python = venv_python()?;
    run(Command::new(python)
        .arg(root().join("bench").join("fmpy_ftc.py"))
        .arg(built.fmu_dir.join("AerostatFTC.fmu")))?;
    Ok(())
}

/// The soak run (`tools/src/soak.rs`) in release; extra arguments (simulated seconds, seed,
/// wind factor, stuck and loss probabilities, compensation) are passed on.
fn soak(extra: &[String]) -> Result<(), String> {
    let mut cmd = cargo();
    cmd.args([
        "run",
        "--release",
        "--quiet",
        "-p",
        "tools",
        "--bin",
        "soak",
        "--",
    ]);
    run(cmd.args(extra))
}

/// The main job: the fault forces of the paper's Fig. 3-7 conditions, then the FMUs, then the
/// paper scenario and the pinv-against-qp saturation study through `AerostatFTC.fmu` in fmpy
/// (plots and `summary.md` in `out/`).
fn demo() -> Result<(), String> {
    let out = root().join("out");
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let report = out.join("fault_forces.txt");
    let file = std::fs::File::create(&report)
        .map_err(|e| format!("cannot create {}: {e}", report.display()))?;
    run(cargo()
        .args([
            "run",
            "--release",
            "--quiet",
            "-p",
            "plant",
            "--example",
            "fault_forces",
        ])
        .stdout(file))?;
    eprintln!("xtask: wrote {}", report.display());

    let built = fmu()?;
    let python = venv_python()?;
    run(Command::new(python)
        .arg(root().join("examples").join("paper_scenario.py"))
        .arg("--fmu")
        .arg(built.fmu_dir.join("AerostatFTC.fmu"))
        .arg("--out")
        .arg(&out))?;
    eprintln!("xtask: plots and summary in {}", out.display());
    Ok(())
}

/// `cargo xtask campaign [N] [options]`: the fault campaign (`campaign/`, Python on Dask): N
/// seeded fault scenarios (default 200) through `AerostatFTC.fmu` for each configuration of
/// `campaign/configurations.json`, on a local Dask cluster of every core, or on an existing
/// cluster with `--scheduler ADDRESS`; resumable results, summary and plots in `out/campaign/`.
/// Extra arguments go to `python -m campaign` (a `--fmu` among them wins over the built one).
fn campaign(extra: &[String]) -> Result<(), String> {
    let built = fmu()?;
    let python = venv_python()?;
    run(Command::new(python)
        .args(["-m", "campaign", "--fmu"])
        .arg(built.fmu_dir.join("AerostatFTC.fmu"))
        .args(extra)
        .current_dir(root()))
}

/// The project's Python venv (`.venv/`), created with the test and demo packages if missing.
fn venv_python() -> Result<PathBuf, String> {
    let venv = root().join(".venv");
    let python = venv.join("bin").join("python");
    let stamp = venv.join(".xtask-packages");
    let wanted = PYTHON_PACKAGES.join("\n");
    if std::fs::read_to_string(&stamp).ok().as_deref() == Some(wanted.as_str()) {
        return Ok(python);
    }
    if !python.exists() {
        run(Command::new("python3").args(["-m", "venv"]).arg(&venv))?;
    }
    run(Command::new(&python).args(["-m", "pip", "install", "--quiet", "--upgrade", "pip"]))?;
    run(Command::new(&python)
        .args(["-m", "pip", "install", "--quiet"])
        .args(PYTHON_PACKAGES))?;
    std::fs::write(&stamp, wanted).map_err(|e| e.to_string())?;
    Ok(python)
}
