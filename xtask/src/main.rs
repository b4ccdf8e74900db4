//! Project automation (`cargo xtask <task>`), one subcommand per task so that the README,
//! CI and developers run the very same steps.
//!
//! - `cargo xtask test`: every test of the workspace (Rust tests, then the Python harness
//!   when there is one).
//! - `cargo xtask demo`: the main job: builds what it needs and writes its results to `out/`.

use std::env;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

/// Python packages of the test and demo venv, pinned where the project depends on behaviour.
const PYTHON_PACKAGES: &[&str] = &["fmpy==0.3.32", "pytest", "numpy", "matplotlib", "ecospy"];

fn main() -> ExitCode {
    let args: Vec<String> = env::args().skip(1).collect();
    let task = args.first().map(String::as_str).unwrap_or("help");
    let result = match task {
        "test" => test(),
        "demo" => demo(),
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
         test   run every test of the workspace\n  \
         demo   run the main job, writing results to out/\n"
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
    run(cargo().args(["test", "--workspace", "--all-targets"]))?;
    run(cargo().args(["test", "--workspace", "--doc"]))?;
    Ok(())
}

fn demo() -> Result<(), String> {
    let out = root().join("out");
    std::fs::create_dir_all(&out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let report = out.join("fault_forces.txt");
    let file = std::fs::File::create(&report)
        .map_err(|e| format!("cannot create {}: {e}", report.display()))?;
    run(cargo()
        .args(["run", "--release", "--quiet", "-p", "plant", "--example", "fault_forces"])
        .stdout(file))?;
    let text = std::fs::read_to_string(&report).map_err(|e| e.to_string())?;
    print!("{text}");
    eprintln!("xtask: wrote {}", report.display());
    Ok(())
}

/// The project's Python venv (`.venv/`), created with the test and demo packages if missing.
#[allow(dead_code)] // used by the Python harness tasks as they land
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
