//! The `AerostatController` FMU: the fault-tolerant tracking controller of Chen et al. (2022),
//! section 4 (observer eq 18-21, PID eq 22-23, compensation eq 24, allocation eq 25-26 or the
//! Clarabel programme), wrapping [`control::Controller`].
//!
//! Interface (names of DESIGN.md "FMU interfaces"; i = 1..4 propellers, j = 1..4 axes):
//! inputs: setpoint `x_c y_c z_c psi_c`; measurements named like the plant's outputs
//! `x y z psi u v w r`, `udot vdot wdot rdot`, `mu[i]`; what the controller is told of the
//! faults, named like the plant's fault inputs `fault.e[i] fault.stuck[i] fault.mu_stuck[i]`
//! (the thrust offsets are estimated and the angle offsets measured, so `fault.df` and
//! `fault.dmu` are not inputs). Parameters: the controller block of [`table::param`] and the
//! plant parameters of the `Aerostat` table (the controller's nominal model; `h_int` excepted).
//! Outputs: the block of [`table::out`].
//!
//! Timing. The controller samples on the grid `t0 + n Ts` (t0 the first communication point).
//! At a communication point on the grid, the outputs are the sample computed from the inputs
//! set there (direct feedthrough, computed on a copy of the controller, so reading twice
//! changes nothing); `fmi2DoStep(t, h)` commits that sample (observer, integrators and the
//! allocator's memory advance), then takes every further grid sample in (t, t + h) with the
//! inputs held; reading the outputs afterwards shows the sample due at t + h for the inputs
//! then set (computed at the first read, so a master that sets fresh measurements first pays
//! for one sample per step, not two). Between grid
//! points the outputs hold the last sample (zero-order hold, no feedthrough). Masters should
//! step with h = Ts so that every sample sees fresh measurements.

pub mod table;

use control::{ControlOutput, Controller, KnownHealth, Measurement};
use plant::{State, N_PROPELLERS};

use crate::aerostat;
use crate::description::{ModelDescription, Value, Variable};
use crate::model::{Model, ModelEntry, ModelError, Values};
use table::{out, Tunables};

/// Value references: the table below is built in this order and checks it.
pub mod vr {
    /// `x_c y_c z_c psi_c`.
    pub const SETPOINT: u32 = 0;
    /// `x y z psi`.
    pub const ETA: u32 = 4;
    /// `u v w r`.
    pub const NU: u32 = 8;
    /// `udot vdot wdot rdot`.
    pub const NU_DOT: u32 = 12;
    /// `mu[1..4]`.
    pub const MU: u32 = 16;
    /// `fault.e[1..4]`.
    pub const FAULT_E: u32 = 20;
    /// `fault.stuck[1..4]` (Boolean).
    pub const FAULT_STUCK: u32 = 24;
    /// `fault.mu_stuck[1..4]`.
    pub const FAULT_MU_STUCK: u32 = 28;
    /// Number of inputs.
    pub const INPUTS: u32 = 32;
    /// First controller parameter (`allocator`), block of [`super::table::param`].
    pub const CONTROL: u32 = 32;
    /// First plant parameter (`m`): the `Aerostat` parameters without `h_int`.
    pub const PLANT: u32 = 57;
    /// First output (`f_cmd[1]`), block of [`super::table::out`].
    pub const OUTPUTS: u32 = 74;
    /// Number of variables.
    pub const COUNT: u32 = 107;
}

/// The paper's target `P_c(-20, -10, 30, 0)` as the setpoint's start values, so that the
/// default experiment is the paper's tracking run (section 4.2.3).
const SETPOINT: [(&str, &str, &str); 4] = [
    (
        "x_c",
        "m",
        "Target north position x_c (eq 22; paper: -20 m)",
    ),
    ("y_c", "m", "Target east position y_c (eq 22; paper: -10 m)"),
    ("z_c", "m", "Target down position z_c (eq 22; paper: 30 m)"),
    ("psi_c", "rad", "Target yaw psi_c (eq 22; paper: 0)"),
];

fn push(vars: &mut Vec<Variable>, vr: u32, v: Variable) {
    assert_eq!(
        vars.len(),
        vr as usize,
        "value reference of `{}` out of order",
        v.name
    );
    vars.push(v);
}

/// The setpoint inputs, starting at the paper's target.
pub(crate) fn setpoint_inputs() -> Vec<Variable> {
    SETPOINT
        .iter()
        .zip(control::PAPER_TARGET)
        .map(|((name, unit, desc), start)| Variable::input(*name, start, *desc).unit(unit))
        .collect()
}

fn range(from: u32, len: u32) -> Vec<u32> {
    (from..from + len).collect()
}

/// The inputs controller output `offset` (of [`table::out`]) depends on directly, valid for
/// every value of the tunable `compensation`.
fn output_dependencies(offset: u32) -> Vec<u32> {
    let observer: Vec<u32> = [
        range(vr::ETA, 8),
        range(vr::NU_DOT, 4),
        range(vr::MU, 4),
        range(vr::FAULT_E, 4),
    ]
    .concat();
    let pid: Vec<u32> = range(vr::SETPOINT, 12);
    match offset {
        o if (out::D_HAT..out::U).contains(&o) => observer,
        o if (out::U..out::F_DES).contains(&o) => pid,
        o if (out::F_DES..out::ALLOC_ERROR).contains(&o) => {
            let mut d = [pid, observer].concat();
            d.sort_unstable();
            d.dedup();
            d
        }
        o if (out::DMU_MEAS..out::SIGMA_MIN).contains(&o) => vec![vr::MU + (o - out::DMU_MEAS)],
        out::SIGMA_MIN => [range(vr::MU, 4), range(vr::FAULT_E, 4)].concat(),
        // Commands and allocation results: every input (the actuator compensation also uses
        // the stuck angles).
        _ => range(0, vr::INPUTS),
    }
}

/// The interface table of the `AerostatController` FMU.
pub fn description() -> ModelDescription {
    let plant = aerostat::description();
    let mut v = Vec::with_capacity(vr::COUNT as usize);
    for (k, var) in setpoint_inputs().into_iter().enumerate() {
        push(&mut v, vr::SETPOINT + k as u32, var);
    }
    // Measurements: the plant's outputs of the same name, as inputs.
    for (base, plant_base, n) in [
        (vr::ETA, aerostat::vr::ETA, 8),
        (vr::NU_DOT, aerostat::vr::NU_DOT, 4),
        (vr::MU, aerostat::vr::MU, 4),
    ] {
        for k in 0..n {
            let p = &plant.variables[(plant_base + k) as usize];
            let d = format!("Measured (plant output `{}`): {}", p.name, p.description);
            let mut var = Variable::input(p.name.clone(), 0.0, d);
            var.unit = p.unit;
            push(&mut v, base + k, var);
        }
    }
    // Known faults: the plant's fault inputs of the same name.
    let known: [(u32, u32, &str); 3] = [
        (
            vr::FAULT_E,
            aerostat::vr::FAULT_E,
            "Known efficiency loss of propeller {i} (fault detection and isolation): its thrust cone shrinks and the observer scales by 1 - e",
        ),
        (
            vr::FAULT_STUCK,
            aerostat::vr::FAULT_STUCK,
            "Propeller {i} is known to be stuck at fault.mu_stuck[{i}]",
        ),
        (
            vr::FAULT_MU_STUCK,
            aerostat::vr::FAULT_MU_STUCK,
            "Known stuck angle of propeller {i} (used while fault.stuck[{i}])",
        ),
    ];
    for (base, plant_base, desc) in known {
        for i in 0..N_PROPELLERS as u32 {
            let mut var = plant.variables[(plant_base + i) as usize].clone();
            var.description = desc.replace("{i}", &(i + 1).to_string());
            push(&mut v, base + i, var);
        }
    }
    for (k, var) in table::controller_parameters().into_iter().enumerate() {
        push(&mut v, vr::CONTROL + k as u32, var);
    }
    for (k, var) in table::plant_parameters(false, "the controller's nominal model")
        .into_iter()
        .enumerate()
    {
        push(&mut v, vr::PLANT + k as u32, var);
    }
    for (k, var) in table::controller_outputs(&output_dependencies)
        .into_iter()
        .enumerate()
    {
        push(&mut v, vr::OUTPUTS + k as u32, var);
    }
    assert_eq!(v.len(), vr::COUNT as usize, "variable count");

    ModelDescription {
        model_name: "AerostatController",
        model_identifier: "AerostatController",
        description: "Fault-tolerant tracking controller of the multi-vectored-propeller aerostat \
                      (Chen et al. 2022): thrust-offset observer, PID, fault compensation and \
                      pinv or Clarabel allocation, sampled every Ts at the communication points",
        units: table::units(),
        enumerations: table::enumerations(),
        default_experiment: table::PAPER_EXPERIMENT,
        variables: v,
    }
}

fn setpoint(values: &Values) -> [f64; 4] {
    values.reals(vr::SETPOINT)
}

fn measurement(values: &Values) -> Measurement {
    Measurement {
        state: State {
            eta: values.reals(vr::ETA),
            nu: values.reals(vr::NU),
        },
        nu_dot: values.reals(vr::NU_DOT),
        mu: values.reals(vr::MU),
    }
}

fn known(values: &Values) -> [KnownHealth; N_PROPELLERS] {
    std::array::from_fn(|i| {
        let i = i as u32;
        KnownHealth {
            e: values.real(vr::FAULT_E + i),
            stuck: values
                .boolean(vr::FAULT_STUCK + i)
                .then(|| values.real(vr::FAULT_MU_STUCK + i)),
        }
    })
}

/// Everything a sample depends on besides the controller's memory: the inputs and the
/// controller parameters.
fn sample_key(values: &Values) -> Vec<Value> {
    values.slots()[..vr::PLANT as usize].to_vec()
}

/// One sample on `controller` with the inputs of `values`.
fn sample(controller: &mut Controller, values: &Values) -> Result<ControlOutput, ModelError> {
    controller
        .step(&setpoint(values), &measurement(values), &known(values))
        .map_err(|e| ModelError::StepFailed(e.to_string()))
}

/// A sample computed on a copy for the outputs, kept to be committed by the next step when
/// the inputs have not changed since.
struct Pending {
    key: Vec<Value>,
    after: Controller,
}

/// The running controller.
struct Running {
    controller: Controller,
    /// Samples committed.
    samples: u64,
    /// The first communication point (set by the first step), s.
    origin: Option<f64>,
    /// Time since the first communication point, s.
    now: f64,
    pending: Option<Pending>,
}

/// Sample instants closer than this fraction of `Ts` to a communication point count as on it
/// (round-off of `n Ts` against the master's sum of steps).
const SLACK: f64 = 1e-9;

impl Running {
    fn ts(&self) -> f64 {
        self.controller.settings().ts
    }

    fn due(&self, samples: u64, at: f64) -> bool {
        samples as f64 * self.ts() <= at + SLACK * self.ts()
    }

    /// Outputs at the current communication point: the due sample for the inputs of `values`
    /// (computed on a copy), or nothing new between grid points.
    fn show(&mut self, values: &mut Values) -> Result<(), ModelError> {
        if !self.due(self.samples, self.now) {
            return Ok(());
        }
        let mut after = self.controller.clone();
        Tunables::read(values, vr::CONTROL)?.apply(&mut after)?;
        let output = sample(&mut after, values)?;
        table::write_outputs(values, vr::OUTPUTS, Some(&output));
        self.pending = Some(Pending {
            key: sample_key(values),
            after,
        });
        Ok(())
    }
}

/// The `AerostatController` model: `None` until initialised.
#[derive(Default)]
pub struct ControllerModel {
    running: Option<Running>,
}

fn build(values: &Values) -> Result<Controller, ModelError> {
    let nominal = table::read_params(values, vr::PLANT, false);
    let settings = table::read_settings(values, vr::CONTROL, nominal)?;
    Controller::new(settings).map_err(|e| ModelError::InvalidParameters(e.to_string()))
}

fn not_initialised() -> ModelError {
    ModelError::StepFailed("the model is not initialised".into())
}

impl Model for ControllerModel {
    fn initialize(&mut self, values: &mut Values) -> Result<(), ModelError> {
        let mut running = Running {
            controller: build(values)?,
            samples: 0,
            origin: None,
            now: 0.0,
            pending: None,
        };
        running.show(values)?;
        self.running = Some(running);
        Ok(())
    }

    fn update_outputs(&mut self, values: &mut Values) -> Result<(), ModelError> {
        self.running
            .as_mut()
            .ok_or_else(not_initialised)?
            .show(values)
    }

    fn do_step(&mut self, values: &mut Values, time: f64, step: f64) -> Result<(), ModelError> {
        let r = self.running.as_mut().ok_or_else(not_initialised)?;
        let origin = r.origin.unwrap_or(time);
        let (start, end) = (time - origin, time + step - origin);
        let ts = r.ts();
        if step / ts > control::MAX_SAMPLES_PER_STEP {
            return Err(ModelError::StepFailed(format!(
                "a step of {step} s would take {:.3e} controller samples of Ts = {ts} s, more than \
                 the {:.0e} allowed per step: use shorter steps",
                step / ts,
                control::MAX_SAMPLES_PER_STEP
            )));
        }
        let key = sample_key(values);
        let mut samples = r.samples;
        let mut last: Option<ControlOutput> = None;
        // The sample shown at `start` is committed as computed, if the inputs are unchanged.
        let mut work = match r.pending.take() {
            Some(p) if r.due(samples, start) && p.key == key => {
                samples += 1;
                p.after
            }
            _ => {
                let mut c = r.controller.clone();
                Tunables::read(values, vr::CONTROL)?.apply(&mut c)?;
                c
            }
        };
        while (samples as f64) * ts < end - SLACK * ts {
            last = Some(sample(&mut work, values)?);
            samples += 1;
        }
        if let Some(o) = &last {
            table::write_outputs(values, vr::OUTPUTS, Some(o));
        }
        r.controller = work;
        r.samples = samples;
        r.origin = Some(origin);
        r.now = end;
        // The sample due at the end is left to the next read (`outputs_lazy_after_step`): the
        // master usually sets fresh measurements first, and then it is computed once, for them.
        Ok(())
    }

    fn outputs_lazy_after_step(&self) -> bool {
        true
    }

    fn save_internal(&self) -> Vec<u8> {
        let Some(r) = &self.running else {
            return vec![0];
        };
        let mut bytes = vec![1];
        bytes.extend(r.samples.to_le_bytes());
        bytes.extend(r.origin.unwrap_or(f64::NAN).to_le_bytes());
        bytes.extend(r.now.to_le_bytes());
        // Serialising plain numbers and options into a Vec cannot fail.
        bytes.extend(serde_json::to_vec(&r.controller.memory()).unwrap_or_default());
        bytes
    }

    fn restore_internal(&mut self, values: &Values, bytes: &[u8]) -> Result<(), ModelError> {
        let bad = |why: &str| ModelError::InvalidState(format!("the controller part {why}"));
        match bytes.split_first() {
            Some((0, [])) => {
                self.running = None;
                Ok(())
            }
            Some((1, rest)) if rest.len() >= 24 => {
                let word = |k: usize| {
                    let mut w = [0u8; 8];
                    w.copy_from_slice(&rest[8 * k..8 * k + 8]);
                    w
                };
                let samples = u64::from_le_bytes(word(0));
                let origin = f64::from_le_bytes(word(1));
                let now = f64::from_le_bytes(word(2));
                if !now.is_finite() || now < 0.0 {
                    return Err(bad("holds an invalid time"));
                }
                let memory: control::ControllerMemory = serde_json::from_slice(&rest[24..])
                    .map_err(|e| bad(&format!("does not decode: {e}")))?;
                let mut controller = build(values).map_err(|e| bad(&e.to_string()))?;
                controller
                    .restore_memory(&memory)
                    .map_err(|e| bad(&e.to_string()))?;
                self.running = Some(Running {
                    controller,
                    samples,
                    origin: origin.is_finite().then_some(origin),
                    now,
                    pending: None,
                });
                Ok(())
            }
            _ => Err(bad("is malformed")),
        }
    }
}

fn create() -> Box<dyn Model> {
    Box::new(ControllerModel::default())
}

/// The registry entry of the `AerostatController` FMU.
pub const ENTRY: ModelEntry = ModelEntry {
    description,
    create,
};
