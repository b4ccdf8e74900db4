//! Bad values for all three FMUs (`Aerostat`, `AerostatController`, `AerostatFTC`), through the
//! layer's instance API with the C API's status handling (`Instance::finish`).
//!
//! Invariants: a non-finite value for any Real input or parameter is refused with `fmi2Error`
//! and the sentence "Value <x> for `<name>` is not finite", keeping the previous value; every
//! parameter set to a non-positive or absurdly large value is either refused when set (its FMI
//! range), refused at initialisation with a message naming it, or accepted with finite outputs;
//! the same holds for absurd finite inputs during a run (outputs they would overflow are
//! refused when read, the step they would overflow fails); the out-of-range values the paper's
//! model cannot accept (non-positive masses, f_max <= 0, h_int <= 0, Ts <= 0, negative gains,
//! e outside [0, 1], all-zero weights) are refused by name; absurd communication steps (0,
//! negative, non-finite, past the stop time) are refused; after any refusal or failure the
//! instance recovers by `fmi2Reset` or by restoring a saved state; and no output is ever NaN or
//! infinite: every Real output is read and checked after every successful call. The loops run
//! over each model's variable table, so a new variable is covered without editing this file.

use std::sync::{Arc, Mutex};

use fmi2_export::description::{Causality, Value, VarType, Variability};
use fmi2_export::instance::{Fmi2Status, FmiResult, Instance, LogSink, MachineState};
use fmi2_export::ModelEntry;

#[derive(Clone, Default)]
struct Sink(Arc<Mutex<Vec<(Fmi2Status, String)>>>);

impl LogSink for Sink {
    fn log(&self, status: Fmi2Status, _category: &str, message: &str) {
        if let Ok(mut m) = self.0.lock() {
            m.push((status, message.to_owned()));
        }
    }
}

/// One instance, every call passed through `finish` as the C API does.
struct Fmu {
    inst: Instance,
    log: Sink,
    model: &'static str,
}

/// The outcome of a call: its status and, when refused, the logged sentence.
type Outcome = (Fmi2Status, String);

impl Fmu {
    fn new(entry: ModelEntry) -> Self {
        let log = Sink::default();
        let inst = Instance::new("bad-values", entry, false, Box::new(log.clone()));
        let model = inst.description().model_identifier;
        Fmu { inst, log, model }
    }

    fn call(&mut self, function: &str, result: FmiResult<()>) -> Outcome {
        let status = self.inst.finish(function, result);
        let message = match self.log.0.lock() {
            Ok(mut m) => m.pop().map(|(_, s)| s).unwrap_or_default(),
            Err(_) => String::new(),
        };
        (status, message)
    }

    fn vr(&self, name: &str) -> u32 {
        self.inst
            .description()
            .value_reference(name)
            .unwrap_or_else(|| panic!("{}: no variable `{name}`", self.model))
    }

    fn set_vr(&mut self, vr: u32, value: Value) -> Outcome {
        let r = match value {
            Value::Real(x) => self.inst.set_real(&[vr], &[x]),
            Value::Integer(k) => self.inst.set_integer(&[vr], &[k]),
            Value::Boolean(b) => self.inst.set_boolean(&[vr], &[b]),
        };
        self.call("fmi2SetXXX", r)
    }

    fn set(&mut self, name: &str, x: f64) -> Outcome {
        let vr = self.vr(name);
        self.set_vr(vr, Value::Real(x))
    }

    fn get_real(&mut self, vr: u32) -> f64 {
        let mut x = [f64::NAN];
        let r = self.inst.get_real(&[vr], &mut x);
        assert!(r.is_ok(), "{}: reading {vr} refused: {r:?}", self.model);
        x[0]
    }

    fn start(&mut self, stop: Option<f64>) {
        let r = self.inst.setup_experiment(0.0, stop);
        assert_eq!(self.call("fmi2SetupExperiment", r).0, Fmi2Status::Ok);
        let r = self.inst.enter_initialization_mode();
        assert_eq!(
            self.call("fmi2EnterInitializationMode", r).0,
            Fmi2Status::Ok
        );
    }

    fn exit_init(&mut self) -> Outcome {
        let r = self.inst.exit_initialization_mode();
        self.call("fmi2ExitInitializationMode", r)
    }

    /// Setup, initialisation with defaults, exit: ready to step.
    fn ready(entry: ModelEntry) -> Self {
        let mut f = Fmu::new(entry);
        f.start(None);
        let (status, msg) = f.exit_init();
        assert_eq!(status, Fmi2Status::Ok, "{}: {msg}", f.model);
        f.check_outputs("initialisation");
        f
    }

    fn step(&mut self, h: f64) -> Outcome {
        let t = self.inst.time();
        let r = self.inst.do_step(t, h);
        self.call("fmi2DoStep", r)
    }

    /// Every Real output is finite (also the outputs of an instance in the Error state, which
    /// may still be read), or reading it is refused with a message: a NaN never reaches the
    /// master.
    fn check_outputs(&mut self, after: &str) {
        // The description is static: its names outlive the borrow of the instance.
        let outputs = self
            .inst
            .description()
            .variables_of(Causality::Output, VarType::Real);
        for (vr, name) in outputs {
            let mut x = [f64::NAN];
            let r = self.inst.get_real(&[vr], &mut x);
            let (status, msg) = self.call("fmi2GetReal", r);
            if status != Fmi2Status::Ok {
                assert!(
                    msg.contains("finite"),
                    "{}: reading `{name}` after {after}: {msg}",
                    self.model
                );
                continue;
            }
            assert!(
                x[0].is_finite(),
                "{}: output `{name}` = {} after {after}",
                self.model,
                x[0]
            );
        }
    }

    /// `fmi2Reset`, then a default initialisation and ten steps of 0.01 s with finite outputs.
    fn recover_by_reset(&mut self) {
        let r = self.inst.reset();
        assert_eq!(self.call("fmi2Reset", r).0, Fmi2Status::Ok);
        self.start(None);
        let (status, msg) = self.exit_init();
        assert_eq!(status, Fmi2Status::Ok, "{} after reset: {msg}", self.model);
        self.run_checked(10, "reset");
    }

    /// Saves the state, runs `trial` (which may fail a step and leave the instance in the Error
    /// state) and restores the saved state with `fmi2SetFMUstate`, which must succeed.
    fn try_and_restore(&mut self, trial: impl FnOnce(&mut Self)) {
        let saved = self.inst.save_state().expect("save");
        trial(self);
        let r = self.inst.restore_state(&saved);
        let (status, msg) = self.call("fmi2SetFMUstate", r);
        assert_eq!(status, Fmi2Status::Ok, "{}: {msg}", self.model);
    }

    fn run_checked(&mut self, steps: usize, what: &str) {
        for _ in 0..steps {
            let (status, msg) = self.step(0.01);
            assert_eq!(status, Fmi2Status::Ok, "{} ({what}): {msg}", self.model);
            self.check_outputs(what);
        }
    }
}

fn models() -> impl Iterator<Item = ModelEntry> {
    fmu::MODELS.iter().copied()
}

/// Real variables the master may set in `Instantiated`: (value reference, name, variable).
fn settable_reals(f: &Fmu, causality: Causality) -> Vec<(u32, String, Variability)> {
    f.inst
        .description()
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| {
            v.causality == causality
                && v.kind == VarType::Real
                && v.variability != Variability::Constant
        })
        .map(|(vr, v)| (vr as u32, v.name.clone(), v.variability))
        .collect()
}

fn assert_refused(model: &str, (status, msg): &Outcome, name: &str, words: &str) {
    assert!(
        *status == Fmi2Status::Error || *status == Fmi2Status::Discard,
        "{model}: `{name}` accepted ({status:?})"
    );
    assert!(
        msg.contains(words) && msg.to_lowercase().contains(&name.to_lowercase()),
        "{model}: refusal of `{name}` does not say `{words}` and name it: {msg}"
    );
}

const NON_FINITE: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

#[test]
fn non_finite_inputs_and_parameters_are_refused_by_name_and_keep_the_value() {
    for entry in models() {
        let mut f = Fmu::new(entry);
        let model = f.model;
        let mut vars = settable_reals(&f, Causality::Parameter);
        vars.extend(settable_reals(&f, Causality::Input));
        assert!(vars.len() > 20, "{model}: only {} variables", vars.len());
        f.start(None);
        for (vr, name, _) in &vars {
            let before = f.get_real(*vr);
            for x in NON_FINITE {
                if f.inst.description().variables[*vr as usize].admits(x) {
                    // A limit that `max = INF` lets the user switch off (`mu_rate_max`).
                    let (status, msg) = f.set_vr(*vr, Value::Real(x));
                    assert_eq!(status, Fmi2Status::Ok, "{model}: `{name}` = {x}: {msg}");
                    assert_eq!(f.set_vr(*vr, Value::Real(before)).0, Fmi2Status::Ok);
                    continue;
                }
                let outcome = f.set_vr(*vr, Value::Real(x));
                assert_refused(model, &outcome, name, "is not finite");
                assert_eq!(
                    f.get_real(*vr).to_bits(),
                    before.to_bits(),
                    "{model}: `{name}`"
                );
            }
        }
        let (status, msg) = f.exit_init();
        assert_eq!(status, Fmi2Status::Ok, "{model}: {msg}");
        f.run_checked(3, "refused non-finite values");
        // While running: the inputs and the tunable parameters.
        for (vr, name, variability) in &vars {
            let runtime = variability == &Variability::Tunable
                || f.inst.description().variables[*vr as usize].causality == Causality::Input;
            if !runtime {
                continue;
            }
            for x in NON_FINITE {
                if f.inst.description().variables[*vr as usize].admits(x) {
                    continue;
                }
                let outcome = f.set_vr(*vr, Value::Real(x));
                assert_refused(model, &outcome, name, "is not finite");
            }
            f.check_outputs("a refused non-finite value while running");
        }
        f.run_checked(3, "refused non-finite values while running");
    }
}

/// What happened to one bad parameter value.
#[derive(Debug, PartialEq)]
enum Verdict {
    /// Refused when set: outside its FMI range.
    RefusedBySet,
    /// Refused by `fmi2ExitInitializationMode`, naming it.
    RefusedAtInit,
    /// Accepted; the run was either fine or failed a step with a message, outputs finite.
    Accepted,
}

/// Sets one parameter to `x`, initialises and steps 0.1 s, checking every output; afterwards
/// the instance is recovered by reset.
fn try_parameter(entry: ModelEntry, name: &str, x: f64) -> (Verdict, String) {
    let mut f = Fmu::new(entry);
    let model = f.model;
    f.start(None);
    let vr = f.vr(name);
    let before = f.get_real(vr);
    let (status, msg) = f.set(name, x);
    let verdict = if status != Fmi2Status::Ok {
        assert_refused(model, &(status, msg.clone()), name, "outside its range");
        assert_eq!(f.get_real(vr).to_bits(), before.to_bits());
        Verdict::RefusedBySet
    } else {
        let (status, msg) = f.exit_init();
        if status != Fmi2Status::Ok {
            // Named, or (an absurd initial state or parameter) the output it would overflow.
            if !msg.contains("finite") {
                assert_refused(model, &(status, msg.clone()), name, "invalid");
            }
            assert_eq!(
                f.inst.state(),
                MachineState::Error,
                "{model}: `{name}` = {x}"
            );
            f.recover_by_reset();
            return (Verdict::RefusedAtInit, msg);
        }
        f.check_outputs(&format!("initialisation with `{name}` = {x}"));
        for _ in 0..10 {
            let (status, msg) = f.step(0.01);
            if status != Fmi2Status::Ok {
                assert!(
                    !msg.is_empty(),
                    "{model}: silent step failure with `{name}` = {x}"
                );
                break;
            }
            f.check_outputs(&format!("a step with `{name}` = {x}"));
        }
        Verdict::Accepted
    };
    f.recover_by_reset();
    (verdict, msg)
}

#[test]
fn every_parameter_refuses_or_survives_non_positive_and_absurd_values() {
    // -1 and 0: below the physical range of most parameters; 1e300: finite but absurd.
    for entry in models() {
        let f = Fmu::new(entry);
        for (_, name, _) in settable_reals(&f, Causality::Parameter) {
            for x in [-1.0, 0.0, 1e300] {
                let (verdict, msg) = try_parameter(entry, &name, x);
                // The initial state may be anything finite; every other parameter is a
                // physical constant or a gain, which -1 can never be.
                if x < 0.0 && !name.ends_with('0') {
                    assert_ne!(
                        verdict,
                        Verdict::Accepted,
                        "{}: `{name}` = -1: {msg}",
                        f.model
                    );
                }
            }
        }
    }
}

#[test]
fn the_values_the_model_cannot_accept_are_refused_by_name() {
    // (name, value): Table 1 masses and inertia must be > 0 (eq 1), f_max > 0 (section 2.3),
    // Rp > 0 (T of eq 4), h_int > 0 (RK4 step), Ts > 0 (sample period), gains >= 0 (eq 22),
    // observer gains P >= 0 (eq 18).
    let cases: [(&str, f64); 13] = [
        ("m", 0.0),
        ("m", -72.0),
        ("Iz", 0.0),
        ("Rp", 0.0),
        ("f_max", 0.0),
        ("f_max", -20.0),
        ("h_int", 0.0),
        ("h_int", -1e-3),
        ("Ts", 0.0),
        ("Ts", -0.01),
        ("kp[1]", -0.1),
        ("kd[4]", -2.0),
        ("P[2]", -0.1),
    ];
    let mut refusals = 0;
    for entry in models() {
        let f = Fmu::new(entry);
        for (name, x) in cases {
            if f.inst.description().value_reference(name).is_none() {
                continue;
            }
            let (verdict, msg) = try_parameter(entry, name, x);
            assert_ne!(verdict, Verdict::Accepted, "{}: `{name}` = {x}", f.model);
            assert!(!msg.is_empty());
            refusals += 1;
        }
    }
    // Aerostat has the 8 plant cases, the controller all but h_int (11), the FTC all 13.
    assert_eq!(refusals, 8 + 11 + 13);
}

#[test]
fn efficiency_loss_outside_zero_one_is_refused_in_every_model() {
    for entry in models() {
        let mut f = Fmu::ready(entry);
        let model = f.model;
        for i in 1..=4 {
            let name = format!("fault.e[{i}]");
            for x in [-0.1, 1.0 + 1e-9, 2.0] {
                let outcome = f.set(&name, x);
                assert_refused(model, &outcome, &name, "outside its range");
            }
            // e = 1 (a dead propeller) is the end of the range and accepted.
            assert_eq!(f.set(&name, 1.0).0, Fmi2Status::Ok);
            assert_eq!(f.set(&name, 0.0).0, Fmi2Status::Ok);
        }
        f.run_checked(3, "refused efficiency losses");
    }
}

#[test]
fn all_zero_allocation_weights_are_refused_at_init_and_between_steps() {
    for entry in models() {
        let probe = Fmu::new(entry);
        if probe
            .inst
            .description()
            .value_reference("w_alloc[1]")
            .is_none()
        {
            continue;
        }
        // At initialisation.
        let mut f = Fmu::new(entry);
        let model = f.model;
        f.start(None);
        for j in 1..=4 {
            assert_eq!(f.set(&format!("w_alloc[{j}]"), 0.0).0, Fmi2Status::Ok);
        }
        let outcome = f.exit_init();
        assert_refused(model, &outcome, "weights", "all zero");
        f.recover_by_reset();
        // Between steps (the weights are tunable): the step fails, the state saved before
        // brings the instance back, and it steps on with the old weights.
        let mut f = Fmu::ready(entry);
        f.run_checked(2, "defaults");
        f.try_and_restore(|f| {
            for j in 1..=4 {
                assert_eq!(f.set(&format!("w_alloc[{j}]"), 0.0).0, Fmi2Status::Ok);
            }
            let outcome = f.step(0.01);
            assert_refused(model, &outcome, "weights", "all zero");
            assert_eq!(f.inst.state(), MachineState::Error);
            f.check_outputs("a failed step");
        });
        assert_eq!(f.inst.state(), MachineState::StepComplete);
        f.run_checked(5, "restoring a saved state");
    }
}

#[test]
fn absurd_finite_inputs_are_refused_or_keep_every_output_finite() {
    // 1e300 and -1e300 for each Real input in turn, for 0.05 s, then back to the start value.
    for entry in models() {
        let mut f = Fmu::ready(entry);
        for (vr, name, _) in settable_reals(&f, Causality::Input) {
            for x in [1e300, -1e300] {
                f.try_and_restore(|f| absurd_input_for_five_steps(f, vr, &name, x));
            }
        }
        f.run_checked(3, "absurd inputs");
    }
}

/// Sets input `name` (`vr`) to `x`: either refused as outside its range, or accepted and
/// stepped 0.05 s with finite outputs throughout, a failed step saying why.
fn absurd_input_for_five_steps(f: &mut Fmu, vr: u32, name: &str, x: f64) {
    let model = f.model;
    let (status, msg) = f.set_vr(vr, Value::Real(x));
    if status != Fmi2Status::Ok {
        assert_refused(model, &(status, msg), name, "outside its range");
        return;
    }
    f.check_outputs(&format!("`{name}` = {x}"));
    for _ in 0..5 {
        let (status, msg) = f.step(0.01);
        if status != Fmi2Status::Ok {
            assert!(!msg.is_empty(), "{model}: silent failure with `{name}`");
            f.check_outputs(&format!("a failed step with `{name}` = {x}"));
            return;
        }
        f.check_outputs(&format!("a step with `{name}` = {x}"));
    }
}

#[test]
fn absurd_communication_steps_are_refused_in_every_model() {
    for entry in models() {
        let mut f = Fmu::new(entry);
        let model = f.model;
        f.start(Some(0.05));
        assert_eq!(f.exit_init().0, Fmi2Status::Ok);
        for h in [0.0, -0.01, -0.0, f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let outcome = f.step(h);
            assert_refused(
                model,
                &outcome,
                "communicationStepSize",
                "is not a positive",
            );
            f.check_outputs("a refused step");
        }
        // Past the stop time: 0.05 s would be reached after 5 steps, not after one of 0.06 s.
        let outcome = f.step(0.06);
        assert_refused(model, &outcome, "stopTime", "would pass");
        let r = f.inst.do_step(1.0, 0.01);
        let outcome = f.call("fmi2DoStep", r);
        assert_refused(
            model,
            &outcome,
            "currentCommunicationPoint",
            "does not match",
        );
        // None of the refusals moved the clock or the state machine.
        assert_eq!(f.inst.time(), 0.0);
        assert_eq!(f.inst.state(), MachineState::StepComplete);
        f.run_checked(5, "refused steps");
        let outcome = f.step(0.01);
        assert_refused(model, &outcome, "stopTime", "would pass");
        f.recover_by_reset();
    }
}
