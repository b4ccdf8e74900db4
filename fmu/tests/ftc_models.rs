//! `AerostatController` and `AerostatFTC` through the layer's instance API, in-process.
//!
//! Invariants: the plant FMU and the controller FMU coupled by name (Gauss-Seidel, with the
//! step sizes `t_{k+1} - t_k` of the closed loop's own sample grid) reproduce `AerostatFTC`
//! bit for bit, because both run the same arithmetic in the same order; the controller's
//! outputs at a sample instant are `Controller::step` of the inputs set there, reading them
//! twice changes nothing, and a step of h = n Ts takes n samples; a NaN input is refused with
//! a message naming the variable and changes nothing; `allocator` switches between steps
//! exactly like `Controller::set_mode`; a gain change shows in `U` as derived from eq (22)-(23);
//! saved and serialised states replay bit for bit.

use std::sync::{Arc, Mutex};

use control::{
    known_health, ClosedLoop, Controller, ControllerSettings, FaultKnowledge, Measurement, Mode,
};
use fmi2_export::description::{Causality, Value, VarType};
use fmi2_export::instance::{Fmi2Status, Instance, LogSink, MachineState};
use fmi2_export::ModelEntry;
use plant::{Faults, Params, PropellerFault, State};

const TS: f64 = 0.01;

#[derive(Clone, Default)]
struct Sink(Arc<Mutex<Vec<String>>>);

impl LogSink for Sink {
    fn log(&self, _status: Fmi2Status, _category: &str, message: &str) {
        if let Ok(mut m) = self.0.lock() {
            m.push(message.to_owned());
        }
    }
}

struct Fmu {
    inst: Instance,
}

impl Fmu {
    /// An initialised instance with the given parameters set (Reals and enumerations).
    fn new(entry: ModelEntry, params: &[(&str, Value)]) -> Self {
        let mut inst = Instance::new("test", entry, false, Box::new(Sink::default()));
        inst.setup_experiment(0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        let mut f = Fmu { inst };
        for (name, value) in params {
            f.set(name, *value).unwrap();
        }
        f.inst.exit_initialization_mode().unwrap();
        f
    }

    fn vr(&self, name: &str) -> u32 {
        self.inst
            .description()
            .value_reference(name)
            .unwrap_or_else(|| panic!("no variable `{name}`"))
    }

    fn set(&mut self, name: &str, value: Value) -> Result<(), String> {
        let vr = self.vr(name);
        let r = match value {
            Value::Real(x) => self.inst.set_real(&[vr], &[x]),
            Value::Integer(k) => self.inst.set_integer(&[vr], &[k]),
            Value::Boolean(b) => self.inst.set_boolean(&[vr], &[b]),
        };
        r.map_err(|e| e.message)
    }

    fn real(&mut self, name: &str) -> f64 {
        let vr = self.vr(name);
        let mut x = [0.0];
        self.inst.get_real(&[vr], &mut x).unwrap();
        x[0]
    }

    fn integer(&mut self, name: &str) -> i32 {
        let vr = self.vr(name);
        let mut x = [0];
        self.inst.get_integer(&[vr], &mut x).unwrap();
        x[0]
    }

    /// Every output, as values, in value-reference order.
    fn outputs(&mut self) -> Vec<(String, Value)> {
        let vars: Vec<(u32, String, VarType)> = self
            .inst
            .description()
            .variables
            .iter()
            .enumerate()
            .filter(|(_, v)| v.causality == Causality::Output)
            .map(|(vr, v)| (vr as u32, v.name.clone(), v.kind))
            .collect();
        vars.into_iter()
            .map(|(vr, name, kind)| {
                let value = match kind {
                    VarType::Real => {
                        let mut x = [0.0];
                        self.inst.get_real(&[vr], &mut x).unwrap();
                        Value::Real(x[0])
                    }
                    VarType::Boolean => {
                        let mut x = [false];
                        self.inst.get_boolean(&[vr], &mut x).unwrap();
                        Value::Boolean(x[0])
                    }
                    _ => {
                        let mut x = [0];
                        self.inst.get_integer(&[vr], &mut x).unwrap();
                        Value::Integer(x[0])
                    }
                };
                (name, value)
            })
            .collect()
    }

    fn step(&mut self, t: f64, h: f64) {
        self.inst.do_step(t, h).unwrap();
    }

    /// Copies every output of `self` to the input of the same name of `to`.
    fn connect_to(&mut self, to: &mut Fmu) {
        for (name, value) in self.outputs() {
            let is_input = to
                .inst
                .description()
                .value_reference(&name)
                .is_some_and(|vr| {
                    to.inst.description().variables[vr as usize].causality == Causality::Input
                });
            if is_input {
                to.set(&name, value).unwrap();
            }
        }
    }
}

fn controller_entry() -> ModelEntry {
    fmu::model("AerostatController").unwrap()
}

fn ftc_entry() -> ModelEntry {
    fmu::model("AerostatFTC").unwrap()
}

fn plant_entry() -> ModelEntry {
    fmu::model("Aerostat").unwrap()
}

/// The paper's fault schedule (section 4.2.3) compressed 25-fold (phases at 2 s and 4 s), with
/// a stuck propeller 4 at pi/6 and 30 % efficiency loss of propeller 2 from 5 s, so that every
/// fault input reaches both models.
fn faults(t: f64) -> Faults {
    let mut f = control::paper_faults(25.0 * t);
    if t >= 5.0 {
        f[1].e = 0.3;
        f[3] = PropellerFault {
            stuck: true,
            mu_stuck: std::f64::consts::FRAC_PI_6,
            ..f[3]
        };
    }
    f
}

fn set_faults(f: &mut Fmu, faults: &Faults, with_offsets: bool) {
    for (i, p) in faults.iter().enumerate() {
        let n = i + 1;
        if with_offsets {
            f.set(&format!("fault.df[{n}]"), Value::Real(p.df)).unwrap();
            f.set(&format!("fault.dmu[{n}]"), Value::Real(p.dmu))
                .unwrap();
        }
        f.set(&format!("fault.e[{n}]"), Value::Real(p.e)).unwrap();
        f.set(&format!("fault.stuck[{n}]"), Value::Boolean(p.stuck))
            .unwrap();
        f.set(&format!("fault.mu_stuck[{n}]"), Value::Real(p.mu_stuck))
            .unwrap();
    }
}

fn qp() -> (&'static str, Value) {
    ("allocator", Value::Integer(2))
}

#[test]
fn plant_and_controller_coupled_by_name_reproduce_the_closed_loop_bit_for_bit() {
    let mut plant = Fmu::new(plant_entry(), &[]);
    let mut ctrl = Fmu::new(controller_entry(), &[qp()]);
    let mut ftc = Fmu::new(ftc_entry(), &[qp()]);
    let n = 600;
    let mut moved = 0.0_f64;
    for k in 0..n {
        let (t, t_next) = (k as f64 * TS, (k + 1) as f64 * TS);
        let f = faults(t);
        // Gauss-Seidel: plant outputs -> controller inputs -> controller outputs -> plant.
        plant.connect_to(&mut ctrl);
        set_faults(&mut ctrl, &f, false);
        ctrl.connect_to(&mut plant);
        let c_out = ctrl.outputs();
        set_faults(&mut plant, &f, true);
        set_faults(&mut ftc, &f, true);
        plant.step(t, t_next - t);
        ctrl.step(t, t_next - t);
        ftc.step(t, t_next - t);
        // The FTC's outputs are the plant's after the step, then the controller's sample of
        // the step (the one the controller FMU showed at its start), in the same order.
        let coupled: Vec<(String, Value)> = plant.outputs().into_iter().chain(c_out).collect();
        assert_eq!(ftc.outputs(), coupled, "t = {t_next}");
        moved = moved.max(plant.real("x").abs());
    }
    // The run is not trivial: the aerostat moved toward x_c = -20 m.
    assert!(moved > 0.5, "moved {moved} m");
}

/// Measurement inputs of the controller: a state away from the target, accelerations and
/// angles as a plant might report them.
const MEASURED: [(&str, f64); 16] = [
    ("x", 1.0),
    ("y", -2.0),
    ("z", 0.5),
    ("psi", 0.0),
    ("u", 0.2),
    ("v", 0.0),
    ("w", -0.1),
    ("r", 0.0),
    ("udot", 0.01),
    ("vdot", -0.02),
    ("wdot", 0.0),
    ("rdot", 0.001),
    ("mu[1]", 0.3),
    ("mu[2]", -0.2),
    ("mu[3]", 1.0),
    ("mu[4]", 0.1),
];

fn measurement() -> Measurement {
    let m: Vec<f64> = MEASURED.iter().map(|(_, x)| *x).collect();
    Measurement {
        state: State {
            eta: [m[0], m[1], m[2], m[3]],
            nu: [m[4], m[5], m[6], m[7]],
        },
        nu_dot: [m[8], m[9], m[10], m[11]],
        mu: [m[12], m[13], m[14], m[15]],
    }
}

fn set_measured(f: &mut Fmu) {
    for (name, x) in MEASURED {
        f.set(name, Value::Real(x)).unwrap();
    }
}

fn commands(f: &mut Fmu) -> Vec<f64> {
    (1..=4)
        .flat_map(|i| [format!("f_cmd[{i}]"), format!("mu_cmd[{i}]")])
        .map(|n| f.real(&n))
        .collect()
}

fn expected(out: &control::ControlOutput) -> Vec<f64> {
    (0..4)
        .flat_map(|i| [out.command.f[i], out.command.mu[i]])
        .collect()
}

#[test]
fn controller_outputs_are_the_sample_of_the_inputs_set_and_a_long_step_takes_every_sample() {
    let mut f = Fmu::new(controller_entry(), &[qp()]);
    // The FMU's default fault knowledge is `estimated`: the identifier runs in both.
    let settings = ControllerSettings {
        allocator: Mode::Qp,
        fault_knowledge: FaultKnowledge::Estimated,
        ..ControllerSettings::default()
    };
    let mut c = Controller::new(settings).unwrap();
    let known = known_health(&Faults::default());
    let target = control::PAPER_TARGET;
    set_measured(&mut f);
    let first = commands(&mut f);
    // Reading twice computes nothing new.
    assert_eq!(commands(&mut f), first);
    let out = c.step(&target, &measurement(), &known).unwrap();
    assert_eq!(first, expected(&out));
    // h = 3 Ts commits the sample at 0 and takes those at Ts and 2 Ts with the inputs held;
    // the outputs then show the sample due at 3 Ts.
    f.step(0.0, 3.0 * TS);
    for _ in 0..2 {
        c.step(&target, &measurement(), &known).unwrap();
    }
    let due = c.clone().step(&target, &measurement(), &known).unwrap();
    assert_eq!(commands(&mut f), expected(&due));
    // Half a sample period: the next grid point (4 Ts) is not reached, the outputs hold.
    c.step(&target, &measurement(), &known).unwrap();
    f.step(3.0 * TS, 0.5 * TS);
    let held = commands(&mut f);
    assert_eq!(held, expected(&due));
    // An input changed between grid points shows nothing until the grid point.
    f.set("x", Value::Real(5.0)).unwrap();
    assert_eq!(commands(&mut f), held);
    f.set("x", Value::Real(1.0)).unwrap();
    f.step(3.5 * TS, 0.5 * TS);
    let at_grid = c.step(&target, &measurement(), &known).unwrap();
    assert_eq!(commands(&mut f), expected(&at_grid));
}

#[test]
fn a_nan_input_is_refused_by_name_and_changes_nothing() {
    for entry in [controller_entry(), ftc_entry()] {
        let mut f = Fmu::new(entry, &[]);
        let mut twin = Fmu::new(entry, &[]);
        f.step(0.0, TS);
        twin.step(0.0, TS);
        let before = f.outputs();
        let name = if f.inst.description().model_name == "AerostatFTC" {
            "x_c"
        } else {
            "udot"
        };
        let message = f.set(name, Value::Real(f64::NAN)).unwrap_err();
        assert_eq!(
            message,
            format!("Value NaN for `{name}` is not finite; the previous value is kept.")
        );
        assert_eq!(f.inst.state(), MachineState::StepComplete);
        assert_eq!(f.outputs(), before);
        for k in 1..20 {
            f.step(k as f64 * TS, TS);
            twin.step(k as f64 * TS, TS);
        }
        assert_eq!(f.outputs(), twin.outputs());
    }
}

fn closed_loop(mode: Mode) -> ClosedLoop {
    // As the FMU by default: `fault_knowledge = estimated`.
    let settings = ControllerSettings {
        allocator: mode,
        fault_knowledge: FaultKnowledge::Estimated,
        ..ControllerSettings::default()
    };
    ClosedLoop::new(Params::default(), State::default(), settings).unwrap()
}

#[test]
fn allocator_switches_between_steps_like_set_mode() {
    let mut f = Fmu::new(ftc_entry(), &[]);
    let mut cl = closed_loop(Mode::Pinv);
    let target = control::PAPER_TARGET;
    for k in 0..200 {
        let t = k as f64 * TS;
        if k == 100 {
            f.set("allocator", Value::Integer(2)).unwrap();
            cl.controller_mut().set_mode(Mode::Qp);
        }
        f.step(t, (k + 1) as f64 * TS - t);
        cl.advance(&target, &Faults::default(), &[0.0; 3], TS)
            .unwrap();
        // alloc_status: 3 pinv, then 0 exact or 1 solved.
        let status = f.integer("alloc_status");
        if k < 100 {
            assert_eq!(status, 3);
        } else {
            assert!(status == 0 || status == 1, "status {status}");
        }
        assert_eq!(f.real("x"), cl.plant().state().eta[0]);
        assert_eq!(f.real("f_cmd[1]"), cl.command().f[0]);
    }
    // The initial demand saturates the propellers: the qp commands stay in [0, 20] N.
    for i in 1..=4 {
        let fc = f.real(&format!("f_cmd[{i}]"));
        assert!((0.0..=20.0).contains(&fc), "f_cmd[{i}] = {fc}");
    }
}

/// Eq (22)-(23) at psi = 0: U_x = (m + m11)(kp_x e_x - kd_x xdot + ki_x int e_x), so raising
/// kp[1] by 0.1 raises U[1] by (72 + 10.8147) * 0.1 * (x_c - x) = 82.8147 * 0.1 * (-21) N.
#[test]
fn a_gain_change_shows_in_u_as_eq_22_23_say() {
    let mut f = Fmu::new(controller_entry(), &[]);
    set_measured(&mut f);
    f.step(0.0, TS);
    let before = f.real("U[1]");
    let kp = f.real("kp[1]");
    f.set("kp[1]", Value::Real(kp + 0.1)).unwrap();
    let after = f.real("U[1]");
    let expected = 82.8147 * 0.1 * (-20.0 - 1.0);
    assert!(
        (after - before - expected).abs() < 1e-9,
        "U[1] changed by {}, expected {expected}",
        after - before
    );
    // Fixed parameters cannot change after initialisation.
    let message = f.set("Ts", Value::Real(0.02)).unwrap_err();
    assert!(message.contains("fixed parameter"), "{message}");
}

fn run(f: &mut Fmu, from: usize, to: usize, with_offsets: bool) -> Vec<Vec<(String, Value)>> {
    (from..to)
        .map(|k| {
            let t = k as f64 * TS;
            set_faults(f, &faults(t), with_offsets);
            f.step(t, (k + 1) as f64 * TS - t);
            f.outputs()
        })
        .collect()
}

#[test]
fn saved_and_serialised_states_replay_bit_for_bit() {
    for (entry, with_offsets) in [(controller_entry(), false), (ftc_entry(), true)] {
        let mut f = Fmu::new(entry, &[qp()]);
        if !with_offsets {
            set_measured(&mut f);
        }
        run(&mut f, 0, 150, with_offsets);
        let saved = f.inst.save_state().unwrap();
        let first = run(&mut f, 150, 250, with_offsets);
        f.inst.restore_state(&saved).unwrap();
        let again = run(&mut f, 150, 250, with_offsets);
        assert_eq!(first, again);
        // Into another, fresh instance (what fmi2DeSerializeFMUstate does).
        let mut other = Fmu::new(entry, &[]);
        other.inst.restore_state(&saved).unwrap();
        let elsewhere = run(&mut other, 150, 250, with_offsets);
        assert_eq!(first, elsewhere);
        // The run crossed a fault phase and moved.
        assert_ne!(first[0], first[99]);
    }
}
