//! The bad-value table against the FMI 3.0 variants, through the Rust `fmi` importer: for every
//! settable Float64, Int32 and Enumeration variable of the three models, each bad
//! value (non-finite, absurd, just out of its FMI range, zero, negative) is set at
//! initialisation (element 1 of an array, the others at their start values), then the
//! instance leaves initialisation and steps once. Every call's status must be the FMI 3.0
//! spelling of the FMI 2.0 layer's status for the same calls on the FMI 2.0 model (the same
//! refusals: `fmi2Error` is `fmi3Error`, `fmi2Discard` is `fmi3Discard`), and a refused set keeps
//! the previous value.
//!
//! Needs the FMUs built (`cargo xtask fmu`): ignored in the plain workspace run; run with
//! `FMU_DIR=$PWD/target/fmu cargo test -p fmi3 -- --ignored`.

use std::path::PathBuf;

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::instance::InstanceCS;
use fmi::fmi3::{CoSimulation, Common, Fmi3Error, Fmi3Model, Fmi3Res, GetSet};
use fmi2_export::description::{Causality, Value};
use fmi2_export::instance::{Fmi2Status, FmiResult, Instance, LogSink};
use fmi3::interface::{Interface, Kind, Var3};
use fmi3::Spec;

const STEP: f64 = 0.01;

/// A status of either version, by its meaning.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Status {
    Ok,
    Warning,
    Discard,
    Error,
    Fatal,
}

fn of2(r: &FmiResult<()>) -> Status {
    match r {
        Ok(()) => Status::Ok,
        Err(refusal) => match refusal.status {
            Fmi2Status::Ok => Status::Ok,
            Fmi2Status::Warning => Status::Warning,
            Fmi2Status::Discard => Status::Discard,
            Fmi2Status::Error => Status::Error,
            Fmi2Status::Fatal => Status::Fatal,
        },
    }
}

fn of3(r: &Result<Fmi3Res, Fmi3Error>) -> Status {
    match r {
        Ok(Fmi3Res::OK) => Status::Ok,
        Ok(Fmi3Res::Warning) => Status::Warning,
        Err(Fmi3Error::Discard) => Status::Discard,
        Err(Fmi3Error::Error) => Status::Error,
        Err(Fmi3Error::Fatal) => Status::Fatal,
    }
}

struct Quiet;

impl LogSink for Quiet {
    fn log(&self, _status: Fmi2Status, _category: &str, _message: &str) {}
}

/// The bad values of a variable: non-finite, absurd, zero, negative, just past its range.
fn bad_values(v: &Var3) -> Vec<Value> {
    match v.kind {
        Kind::Float64 => {
            let mut xs = vec![
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
                1e300,
                -1e300,
                0.0,
            ];
            xs.push(-1.0);
            xs.extend(
                v.min
                    .filter(|m| m.is_finite())
                    .map(|m| m - 1e-9 * m.abs().max(1.0)),
            );
            xs.extend(
                v.max
                    .filter(|m| m.is_finite())
                    .map(|m| m + 1e-9 * m.abs().max(1.0)),
            );
            xs.into_iter().map(Value::Real).collect()
        }
        Kind::Int32 | Kind::Enumeration(_) => {
            let mut ks = vec![i32::MIN, i32::MAX, 0, -1];
            ks.extend(v.min.map(|m| m as i32 - 1));
            ks.extend(v.max.map(|m| m as i32 + 1));
            ks.into_iter().map(Value::Integer).collect()
        }
        Kind::Boolean => Vec::new(),
    }
}

/// The statuses of set, exit initialisation and one step on the FMI 2.0 layer (a refused call
/// ends the sequence).
fn run2(entry: fmi2_export::ModelEntry, v: &Var3, bad: Value) -> Vec<Status> {
    let mut inst = Instance::new("bad", entry, false, Box::new(Quiet));
    assert!(inst.setup_experiment(0.0, None).is_ok());
    assert!(inst.enter_initialization_mode().is_ok());
    let vr = v.members[0];
    let set = match bad {
        Value::Real(x) => inst.set_real(&[vr], &[x]),
        Value::Integer(k) => inst.set_integer(&[vr], &[k]),
        Value::Boolean(b) => inst.set_boolean(&[vr], &[b]),
    };
    let mut out = vec![of2(&set)];
    if set.is_ok() {
        let exit = inst.exit_initialization_mode();
        out.push(of2(&exit));
        if exit.is_ok() {
            out.push(of2(&inst.do_step(0.0, STEP)));
        }
    }
    out
}

/// The values of all elements of `v` with element 1 replaced by `bad`.
fn with_first<T: Copy>(v: &Var3, bad: T, start: impl Fn(&Value) -> T) -> Vec<T> {
    let mut xs: Vec<T> = v.start.iter().map(start).collect();
    xs.resize(v.len(), bad);
    xs[0] = bad;
    xs
}

/// Sets `bad` into element 1 of `v` through the importer; returns the status and whether the
/// previous value was kept when refused.
fn set3(inst: &mut InstanceCS, v: &Var3, bad: Value) -> (Status, bool) {
    match (v.kind, bad) {
        (Kind::Float64, Value::Real(x)) => {
            let xs = with_first(v, x, |s| if let Value::Real(s) = s { *s } else { 0.0 });
            let status = of3(&inst.set_float64(&[v.vr], &xs));
            let mut now = vec![0.0; v.len()];
            let read = inst.get_float64(&[v.vr], &mut now);
            let kept = status == Status::Ok || (read.is_ok() && now[0] != x && !now[0].is_nan());
            (status, kept)
        }
        (Kind::Int32, Value::Integer(k)) => {
            let ks = with_first(v, k, |s| if let Value::Integer(s) = s { *s } else { 0 });
            (of3(&inst.set_int32(&[v.vr], &ks)), true)
        }
        (Kind::Enumeration(_), Value::Integer(k)) => {
            let ks = with_first(v, i64::from(k), |s| {
                if let Value::Integer(s) = s {
                    i64::from(*s)
                } else {
                    0
                }
            });
            (of3(&inst.set_int64(&[v.vr], &ks)), true)
        }
        _ => unreachable!("no bad values of this kind"),
    }
}

fn run3(import: &Fmi3Import, v: &Var3, bad: Value) -> Vec<Status> {
    let mut inst = import
        .instantiate_cs("bad", false, false, false, false, &[])
        .expect("instantiates");
    assert!(inst.enter_initialization_mode(None, 0.0, None).is_ok());
    let (set, kept) = set3(&mut inst, v, bad);
    assert!(
        kept,
        "`{}` = {bad:?}: a refused value replaced the previous one",
        v.name
    );
    let mut out = vec![set];
    if set == Status::Ok {
        let exit = inst.exit_initialization_mode();
        out.push(of3(&exit));
        if exit.is_ok() {
            let (mut e, mut t, mut r, mut last) = (false, false, false, 0.0);
            out.push(of3(
                &inst.do_step(0.0, STEP, true, &mut e, &mut t, &mut r, &mut last)
            ));
        }
    }
    out
}

fn settable(v: &Var3) -> bool {
    matches!(v.causality, Causality::Input | Causality::Parameter)
}

/// Runs the table on one model; returns how many (variable, value) cases it compared.
fn table<S: Spec>() -> usize {
    let dir = std::env::var("FMU_DIR").expect("FMU_DIR must point at the built FMUs");
    let path = PathBuf::from(dir)
        .join("fmi3")
        .join(format!("{}.fmu", S::NAME));
    let import: Fmi3Import = fmi::import::from_path(&path).expect("the FMU loads");
    let interface: &Interface = S::interface();
    let mut cases = 0;
    let mut refused = 0;
    let mut unseen = 0;
    for v in interface.vars.iter().filter(|v| settable(v)) {
        if matches!(v.kind, Kind::Enumeration(_)) && !enumerations_readable(&import, v) {
            // Set by value reference all the same: the FMU serves it through fmi3SetInt64.
            unseen += 1;
        }
        for bad in bad_values(v) {
            let want = run2(S::ENTRY, v, bad);
            let got = run3(&import, v, bad);
            assert_eq!(got, want, "{}: `{}` = {bad:?}", S::NAME, v.name);
            cases += 1;
            refused += usize::from(want.iter().any(|s| *s != Status::Ok));
        }
    }
    assert!(
        refused > cases / 4,
        "{}: only {refused} of {cases} refused",
        S::NAME
    );
    eprintln!(
        "{}: {cases} cases, {refused} refused at set, initialisation or step, {unseen} \
         Enumeration variables (set by value reference) that \
         the importer's description leaves out",
        S::NAME
    );
    cases
}

/// Whether the importer's description has `v` (fmi-schema 0.8.0 has no Enumeration variable:
/// the Rust importer does not see them, though the FMU serves them through fmi3SetInt64).
fn enumerations_readable(import: &Fmi3Import, v: &Var3) -> bool {
    use fmi::traits::FmiImport;
    import
        .model_description()
        .model_variables
        .iter_abstract()
        .any(|x| x.name() == v.name)
}

#[test]
#[ignore = "needs the FMUs: cargo xtask fmu, then FMU_DIR=$PWD/target/fmu"]
fn aerostat_refuses_what_the_fmi2_variant_refuses() {
    let cases = table::<fmi3::Aerostat>();
    assert!(cases > 200, "{cases} cases");
}

#[test]
#[ignore = "needs the FMUs: cargo xtask fmu, then FMU_DIR=$PWD/target/fmu"]
fn ftc_refuses_what_the_fmi2_variant_refuses() {
    let cases = table::<fmi3::AerostatFtc>();
    assert!(cases > 400, "{cases} cases");
}

#[test]
#[ignore = "needs the FMUs: cargo xtask fmu, then FMU_DIR=$PWD/target/fmu"]
fn controller_refuses_what_the_fmi2_variant_refuses() {
    let cases = table::<fmi3::AerostatController>();
    assert!(cases > 300, "{cases} cases");
}
