//! Benchmark (run on purpose, not a test): the FMU's own cost per `fmi2DoStep`, measured by a
//! minimal native master that `dlopen`s the FMU's shared library (libloading) and calls the
//! FMI 2.0 C functions directly: no Python, no importer crate, value references read from the
//! FMU's own `modelDescription.xml`.
//!
//! Scenario: `AerostatFTC`, 20 000 doSteps of 0.01 s toward the paper's target with the paper's
//! first-phase thrust offsets (3, 1, -5, -4 N) held constant, for `pinv` and for `qp` with
//! `actuator` compensation (and `qp` with `force`), the faults told as in the paper, and with
//! the fault identifier (`fault_knowledge = estimated`, the FMU's default); each step the master reads the position,
//! the commands and `saturated`, as a master recording a result would. Best of `REPEATS`
//! runs, each on a fresh instance. Prints microseconds per step and the real-time factor.
//!
//! `cargo bench -p bench --bench native_master` with `FMU_DIR` set to the folder of the built
//! FMUs (`cargo xtask bench-fmu` does both); `NATIVE_MASTER_ONLY=qp+actuator+told` runs one
//! configuration.

use std::collections::HashMap;
use std::ffi::CString;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

use fmi2_export::host::{callbacks, MessageLog};
use fmi_sys::fmi2::*;
use libloading::Library;

const STEPS: u32 = 20_000;

/// (allocator, compensation, fault_knowledge), by item name.
type Config = (&'static str, &'static str, &'static str);

/// The configurations timed: the paper's (pinv, force compensation, told), qp with force and
/// with actuator compensation, and the two latter with the fault identifier (estimated).
const CONFIGS: [Config; 5] = [
    ("pinv", "force", "told"),
    ("qp", "force", "told"),
    ("qp", "actuator", "told"),
    ("pinv", "force", "estimated"),
    ("qp", "actuator", "estimated"),
];
const STEP: f64 = 0.01;
const REPEATS: usize = 5;

/// The FMI functions the master calls, all present (checked at load).
struct Api {
    _lib: Library,
    instantiate: Instantiate,
    free: unsafe extern "C" fn(fmi2Component),
    setup: unsafe extern "C" fn(
        fmi2Component,
        fmi2Boolean,
        fmi2Real,
        fmi2Real,
        fmi2Boolean,
        fmi2Real,
    ) -> fmi2Status,
    enter: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    exit: unsafe extern "C" fn(fmi2Component) -> fmi2Status,
    set_real: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Real,
    ) -> fmi2Status,
    set_integer: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *const fmi2Integer,
    ) -> fmi2Status,
    get_real: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Real,
    ) -> fmi2Status,
    get_boolean: unsafe extern "C" fn(
        fmi2Component,
        *const fmi2ValueReference,
        usize,
        *mut fmi2Boolean,
    ) -> fmi2Status,
    do_step: unsafe extern "C" fn(fmi2Component, fmi2Real, fmi2Real, fmi2Boolean) -> fmi2Status,
}

type Instantiate = unsafe extern "C" fn(
    fmi2String,
    fmi2Type,
    fmi2String,
    fmi2String,
    *const fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2Boolean,
) -> fmi2Component;

fn load(path: &Path) -> Result<Api, String> {
    // SAFETY: loading the FMU's library runs no initialisers of ours; the symbols have the
    // FMI 2.0 signatures (the FMU checks its own at compile time).
    unsafe {
        let lib = Library::new(path).map_err(|e| format!("{}: {e}", path.display()))?;
        macro_rules! sym {
            ($name:literal) => {
                *lib.get(concat!($name, "\0").as_bytes())
                    .map_err(|e| format!("{}: {e}", $name))?
            };
        }
        Ok(Api {
            instantiate: sym!("fmi2Instantiate"),
            free: sym!("fmi2FreeInstance"),
            setup: sym!("fmi2SetupExperiment"),
            enter: sym!("fmi2EnterInitializationMode"),
            exit: sym!("fmi2ExitInitializationMode"),
            set_real: sym!("fmi2SetReal"),
            set_integer: sym!("fmi2SetInteger"),
            get_real: sym!("fmi2GetReal"),
            get_boolean: sym!("fmi2GetBoolean"),
            do_step: sym!("fmi2DoStep"),
            _lib: lib,
        })
    }
}

/// The value references and the GUID of a `modelDescription.xml` (a scan of its attributes,
/// enough for the project's own files).
struct Description {
    guid: String,
    vrs: HashMap<String, u32>,
    items: HashMap<String, i32>,
}

fn attribute<'a>(element: &'a str, name: &str) -> Option<&'a str> {
    let start = element.find(&format!(" {name}=\""))? + name.len() + 3;
    let len = element[start..].find('"')?;
    Some(&element[start..start + len])
}

fn describe(xml: &str) -> Result<Description, String> {
    let guid = attribute(xml, "guid").ok_or("no guid")?.to_owned();
    let mut vrs = HashMap::new();
    for element in xml.split("<ScalarVariable").skip(1) {
        let head = &element[..element.find('>').unwrap_or(element.len())];
        if let (Some(n), Some(v)) = (attribute(head, "name"), attribute(head, "valueReference")) {
            vrs.insert(n.to_owned(), v.parse().map_err(|_| "bad valueReference")?);
        }
    }
    let mut items = HashMap::new();
    for element in xml.split("<Item").skip(1) {
        if let (Some(n), Some(v)) = (attribute(element, "name"), attribute(element, "value")) {
            items.insert(n.to_owned(), v.parse().map_err(|_| "bad item value")?);
        }
    }
    Ok(Description { guid, vrs, items })
}

fn check(status: fmi2Status, what: &str) -> Result<(), String> {
    if status == fmi2Status_fmi2OK {
        Ok(())
    } else {
        Err(format!("{what} returned status {status}"))
    }
}

/// A value reference of `d` by name.
fn vr(d: &Description, name: &str) -> Result<u32, String> {
    d.vrs
        .get(name)
        .copied()
        .ok_or(format!("no variable `{name}`"))
}

/// An initialised instance with the configuration's allocator, compensation and fault
/// knowledge and the paper's first-phase thrust offsets.
fn start(
    api: &Api,
    d: &Description,
    (allocator, compensation, knowledge): Config,
    callbacks: &fmi2CallbackFunctions,
) -> Result<fmi2Component, String> {
    let item = |n: &str| d.items.get(n).copied().ok_or(format!("no item `{n}`"));
    let guid = CString::new(d.guid.as_str()).map_err(|e| e.to_string())?;
    let mut switches = vec![vr(d, "allocator")?, vr(d, "compensation")?];
    let mut items = vec![item(allocator)?, item(compensation)?];
    // An FMU built before `fault_knowledge` existed is told the faults: the same configuration.
    match (d.vrs.get("fault_knowledge"), knowledge) {
        (Some(&k), _) => {
            switches.push(k);
            items.push(item(knowledge)?);
        }
        (None, "told") => {}
        (None, _) => {
            return Err(format!(
                "this FMU has no fault_knowledge to set {knowledge}"
            ))
        }
    }
    let df: Vec<u32> = (1..=4)
        .map(|i| vr(d, &format!("fault.df[{i}]")))
        .collect::<Result<_, _>>()?;
    // SAFETY: the calls follow the FMI 2.0 sequence with valid pointers and lengths.
    unsafe {
        let c = (api.instantiate)(
            c"bench".as_ptr(),
            fmi2Type_fmi2CoSimulation,
            guid.as_ptr(),
            c"file:///tmp".as_ptr(),
            callbacks,
            0,
            0,
        );
        if c.is_null() {
            return Err("fmi2Instantiate failed".into());
        }
        check(
            (api.setup)(c, 0, 0.0, 0.0, 1, f64::from(STEPS) * STEP),
            "fmi2SetupExperiment",
        )?;
        check((api.enter)(c), "fmi2EnterInitializationMode")?;
        check(
            (api.set_integer)(c, switches.as_ptr(), switches.len(), items.as_ptr()),
            "fmi2SetInteger",
        )?;
        check((api.exit)(c), "fmi2ExitInitializationMode")?;
        check(
            (api.set_real)(c, df.as_ptr(), 4, [3.0, 1.0, -5.0, -4.0].as_ptr()),
            "fmi2SetReal",
        )?;
        Ok(c)
    }
}

/// One run: microseconds per doStep and the final position.
fn run(api: &Api, d: &Description, config: Config) -> Result<(f64, [f64; 3]), String> {
    let log = MessageLog::new();
    let callbacks = callbacks(&log);
    let timed = time_steps(api, d, config, &callbacks);
    // What the FMU said beyond OK (nothing, in a good run).
    for (status, message) in log.take() {
        if status != fmi2Status_fmi2OK {
            eprintln!("FMU: {message}");
        }
    }
    timed
}

/// [`run`] with the master's callbacks: the timed doSteps.
fn time_steps(
    api: &Api,
    d: &Description,
    config: Config,
    callbacks: &fmi2CallbackFunctions,
) -> Result<(f64, [f64; 3]), String> {
    let mut names: Vec<String> = ["x", "y", "z"].map(String::from).to_vec();
    names.extend((1..=4).map(|i| format!("f_cmd[{i}]")));
    names.extend((1..=4).map(|i| format!("mu_cmd[{i}]")));
    let outputs: Vec<u32> = names.iter().map(|n| vr(d, n)).collect::<Result<_, _>>()?;
    let saturated = [vr(d, "saturated")?];
    let mut values = vec![0.0; outputs.len()];
    let mut sat: fmi2Boolean = 0;
    let c = start(api, d, config, callbacks)?;
    let t0 = Instant::now();
    // SAFETY: `c` is a live instance; the arrays have the lengths passed.
    let stepped = (0..STEPS).try_for_each(|k| unsafe {
        check((api.do_step)(c, f64::from(k) * STEP, STEP, 1), "fmi2DoStep")?;
        check(
            (api.get_real)(c, outputs.as_ptr(), outputs.len(), values.as_mut_ptr()),
            "fmi2GetReal",
        )?;
        check(
            (api.get_boolean)(c, saturated.as_ptr(), 1, &mut sat),
            "fmi2GetBoolean",
        )
    });
    let per_step = t0.elapsed().as_secs_f64() / f64::from(STEPS) * 1e6;
    // SAFETY: `c` is live and freed once.
    unsafe { (api.free)(c) };
    stepped?;
    Ok((per_step, [values[0], values[1], values[2]]))
}

/// Unzips `<dir>/AerostatFTC.fmu` into a temporary folder: (library, modelDescription.xml).
fn unpack(dir: &Path) -> Result<(PathBuf, String), String> {
    let fmu = dir.join("AerostatFTC.fmu");
    let file = std::fs::File::open(&fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| e.to_string())?;
    let out = std::env::temp_dir().join(format!("native-master-{}", std::process::id()));
    zip.extract(&out).map_err(|e| e.to_string())?;
    let xml =
        std::fs::read_to_string(out.join("modelDescription.xml")).map_err(|e| e.to_string())?;
    let lib = out.join("binaries/linux64/AerostatFTC.so");
    Ok((lib, xml))
}

fn main() -> ExitCode {
    let Some(dir) = std::env::var_os("FMU_DIR") else {
        eprintln!(
            "native_master: set FMU_DIR to the folder of the built FMUs (`cargo xtask bench-fmu`)"
        );
        return ExitCode::FAILURE;
    };
    let outcome = (|| -> Result<(), String> {
        let (lib, xml) = unpack(Path::new(&dir))?;
        let d = describe(&xml)?;
        let api = load(&lib)?;
        println!("native C-ABI master, AerostatFTC.fmu: {STEPS} doSteps of {STEP} s, paper target, first-phase offsets held; best of {REPEATS}");
        // `NATIVE_MASTER_ONLY=qp+actuator+told` (say) runs one configuration, for a profiler.
        let only = std::env::var("NATIVE_MASTER_ONLY").ok();
        for config in CONFIGS {
            let (allocator, compensation, knowledge) = config;
            let name = format!("{allocator}+{compensation}+{knowledge}");
            if only.as_ref().is_some_and(|o| *o != name) {
                continue;
            }
            if knowledge != "told" && !d.vrs.contains_key("fault_knowledge") {
                continue;
            }
            let mut best = f64::INFINITY;
            let mut last = [0.0; 3];
            for _ in 0..REPEATS {
                let (us, p) = run(&api, &d, config)?;
                best = best.min(us);
                last = p;
            }
            println!(
                "  {name:<22}: {best:6.2} us per step, real-time factor {:5.0}x (x, y, z at {} s: {:.3}, {:.3}, {:.3})",
                STEP / (best * 1e-6),
                f64::from(STEPS) * STEP,
                last[0],
                last[1],
                last[2]
            );
        }
        Ok(())
    })();
    match outcome {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("native_master: {e}");
            ExitCode::FAILURE
        }
    }
}
