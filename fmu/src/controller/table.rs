//! Variable tables and conversions shared by `AerostatController` and `AerostatFTC`: the
//! enumeration types, the block of controller parameters, the block of controller outputs and
//! the plant parameters (taken from the `Aerostat` table so that the names, units and defaults
//! are the plant's own and one parameter set applies to every model).

use control::{
    Compensation, ControlOutput, Controller, ControllerSettings, Gains, Mode, ObserverSettings,
    Status, YawMode,
};
use plant::Params;

use crate::aerostat;
use crate::description::{
    DefaultExperiment, EnumerationType, Unit, Value, VarType, Variability, Variable,
};
use crate::model::{ModelError, Values};

/// The paper's tracking scenario (section 4.2.3): 200 s at the 0.01 s sample period.
pub const PAPER_EXPERIMENT: DefaultExperiment = DefaultExperiment {
    start_time: 0.0,
    stop_time: control::PAPER_DURATION,
    step_size: 0.01,
};

/// Name of the enumeration type of the `allocator` parameter.
pub const ALLOCATOR_TYPE: &str = "AllocatorMode";
/// Name of the enumeration type of the `compensation` parameter.
pub const COMPENSATION_TYPE: &str = "Compensation";
/// Name of the enumeration type of the `yaw_mode` parameter.
pub const YAW_TYPE: &str = "YawMode";

/// The three enumeration types (items are numbered from 1 in this order).
pub fn enumerations() -> Vec<EnumerationType> {
    vec![
        EnumerationType {
            name: ALLOCATOR_TYPE,
            description: "Control allocation method",
            items: vec![
                ("pinv", "Pseudo-inverse, eq (25)-(26), thrust clipped to [0, f_max]"),
                (
                    "qp",
                    "Clarabel second-order-cone programme with thrust limits and known faults",
                ),
            ],
        },
        EnumerationType {
            name: COMPENSATION_TYPE,
            description: "How the estimated faults are compensated",
            items: vec![
                ("none", "No compensation: the allocator realises U"),
                ("force", "Eq (24): F_des = U - D, fault-free allocation"),
                (
                    "actuator",
                    "F_des = U, the allocator corrects each propeller for its known and estimated faults",
                ),
            ],
        },
        EnumerationType {
            name: YAW_TYPE,
            description: "How the commanded yaw is chosen (section 4.2.1)",
            items: vec![
                ("fixed", "psi_c is the setpoint's yaw"),
                (
                    "toward_target",
                    "psi_c = atan2(y_c - y, x_c - x), kept within 1 m of the target",
                ),
            ],
        },
    ]
}

/// The units of the plant table plus those of the gains.
pub fn units() -> Vec<Unit> {
    let mut units = (aerostat::ENTRY.description)().units;
    units.extend([
        Unit::si("1/s", 0, 0, -1, 0),
        Unit::si("1/s2", 0, 0, -2, 0),
        Unit::si("1/s3", 0, 0, -3, 0),
    ]);
    units
}

/// Offsets of the controller parameters within their block.
pub mod param {
    /// `allocator` (Enumeration `AllocatorMode`, tunable).
    pub const ALLOCATOR: u32 = 0;
    /// `compensation` (Enumeration `Compensation`, tunable).
    pub const COMPENSATION: u32 = 1;
    /// `yaw_mode` (Enumeration `YawMode`, fixed).
    pub const YAW_MODE: u32 = 2;
    /// `kp[1..4]` (tunable).
    pub const KP: u32 = 3;
    /// `ki[1..4]` (tunable).
    pub const KI: u32 = 7;
    /// `kd[1..4]` (tunable).
    pub const KD: u32 = 11;
    /// `P[1..4]` observer gains (fixed).
    pub const P: u32 = 15;
    /// `observer_threshold` (fixed).
    pub const THRESHOLD: u32 = 19;
    /// `w_alloc[1..4]` (tunable).
    pub const W_ALLOC: u32 = 20;
    /// `Ts` (fixed).
    pub const TS: u32 = 24;
    /// Size of the block.
    pub const LEN: u32 = 25;
}

/// Offsets of the controller outputs within their block.
pub mod out {
    /// `f_cmd[1..4]`.
    pub const F_CMD: u32 = 0;
    /// `mu_cmd[1..4]`.
    pub const MU_CMD: u32 = 4;
    /// `d_hat[1..4]`.
    pub const D_HAT: u32 = 8;
    /// `D[1..4]`.
    pub const D: u32 = 12;
    /// `U[1..4]`.
    pub const U: u32 = 16;
    /// `F_des[1..4]`.
    pub const F_DES: u32 = 20;
    /// `alloc_error`.
    pub const ALLOC_ERROR: u32 = 24;
    /// `alloc_status` (Integer).
    pub const ALLOC_STATUS: u32 = 25;
    /// `alloc_iterations` (Integer).
    pub const ALLOC_ITERATIONS: u32 = 26;
    /// `saturated` (Boolean).
    pub const SATURATED: u32 = 27;
    /// `dmu_meas[1..4]`.
    pub const DMU_MEAS: u32 = 28;
    /// `observer_sigma_min`.
    pub const SIGMA_MIN: u32 = 32;
    /// Size of the block.
    pub const LEN: u32 = 33;
}

/// `alloc_status` before the first sample (only `AerostatFTC` can show it: the controller FMU
/// computes a sample at its first communication point).
pub const STATUS_NO_SAMPLE: i32 = -1;

/// `alloc_status` code of an allocation status: 0 exact, 1 solved, 2 fallback, 3 pinv.
pub fn status_code(status: &Status) -> i32 {
    match status {
        Status::Exact => 0,
        Status::Solved => 1,
        Status::Fallback(_) => 2,
        Status::Pinv => 3,
    }
}

/// `name[i]` with the 1-based index of FMU names.
pub fn indexed(name: &str, i: usize) -> String {
    format!("{name}[{}]", i + 1)
}

/// The controlled coordinates of index j, as named in descriptions.
const AXES: [&str; 4] = ["x/u", "y/v", "z/w", "psi/r"];

/// The force axes of `D`, `U`, `F_des` with their units.
const FORCE_AXES: [(&str, &str); 4] = [("Fx", "N"), ("Fy", "N"), ("Fz", "N"), ("Mpsi", "N.m")];

fn enumeration(
    name: &str,
    kind: &'static str,
    start: i32,
    variability: Variability,
    description: &str,
) -> Variable {
    let mut v = Variable::tunable(
        name,
        VarType::Enumeration(kind),
        Value::Integer(start),
        description,
    );
    v.variability = variability;
    v
}

fn real_parameter(name: String, start: f64, tunable: bool, description: String) -> Variable {
    if tunable {
        Variable::tunable(name, VarType::Real, Value::Real(start), description)
    } else {
        Variable::parameter(name, start, description)
    }
}

/// The controller parameters, in [`param`] order, with the control crate's defaults (the
/// paper's gains of section 4.2.3, P = 0.1, pinv allocation, force compensation, Ts = 0.01 s).
pub fn controller_parameters() -> Vec<Variable> {
    let s = ControllerSettings::default();
    let mut v = vec![
        enumeration(
            "allocator",
            ALLOCATOR_TYPE,
            mode_item(s.allocator),
            Variability::Tunable,
            "Allocation method; may be switched between steps",
        ),
        enumeration(
            "compensation",
            COMPENSATION_TYPE,
            compensation_item(s.compensation),
            Variability::Tunable,
            "Fault compensation; may be switched between steps",
        ),
        enumeration(
            "yaw_mode",
            YAW_TYPE,
            yaw_item(s.yaw),
            Variability::Fixed,
            "Yaw command mode",
        ),
    ];
    let gains: [(&str, [f64; 4], &'static str, &str); 3] = [
        ("kp", s.gains.kp, "1/s2", "Proportional gain"),
        ("ki", s.gains.ki, "1/s3", "Integral gain"),
        ("kd", s.gains.kd, "1/s", "Derivative gain"),
    ];
    for (name, values, unit, what) in gains {
        for (j, axis) in AXES.iter().enumerate() {
            let d = format!("{what} of eq (22) for {axis} (paper, section 4.2.3); tunable");
            v.push(
                real_parameter(indexed(name, j), values[j], true, d)
                    .unit(unit)
                    .range(Some(0.0), None),
            );
        }
    }
    for j in 0..4 {
        let d = format!(
            "Observer gain P of eq (18) for the thrust offset of propeller {} (paper: 0.1)",
            j + 1
        );
        v.push(
            real_parameter(indexed("P", j), s.observer.p[j], false, d)
                .unit("1/s")
                .range(Some(0.0), None),
        );
    }
    v.push(
        real_parameter(
            "observer_threshold".into(),
            s.observer.threshold,
            false,
            "Singular-value threshold of the observer's solve: directions of T S_f below it are frozen"
                .into(),
        )
        .range(Some(0.0), None),
    );
    for (j, (axis, _)) in FORCE_AXES.iter().enumerate() {
        let d = format!("Allocation weight W of axis {axis}; tunable, not all zero");
        v.push(real_parameter(indexed("w_alloc", j), s.weights[j], true, d).range(Some(0.0), None));
    }
    v.push(
        real_parameter(
            "Ts".into(),
            s.ts,
            false,
            "Controller sample period; masters should step the controller with h = Ts".into(),
        )
        .unit("s")
        .range(Some(0.0), None),
    );
    assert_eq!(v.len(), param::LEN as usize, "controller parameter count");
    v
}

/// The plant parameters of the `Aerostat` table (all of them, or all but the integration step
/// `h_int`, which a controller has no use for), in the plant's order, each description followed
/// by `note`.
pub fn plant_parameters(with_h_int: bool, note: &str) -> Vec<Variable> {
    let desc = (aerostat::ENTRY.description)();
    let base = aerostat::vr::PARAMS as usize;
    desc.variables[base..base + aerostat::PARAMETERS.len()]
        .iter()
        .filter(|v| with_h_int || v.name != "h_int")
        .map(|v| {
            let mut v = v.clone();
            v.description = format!("{} ({note})", v.description);
            v
        })
        .collect()
}

/// Reads the plant parameters written by [`plant_parameters`] at `base`; a parameter left out
/// keeps the plant's default.
pub fn read_params(values: &Values, base: u32, with_h_int: bool) -> Params {
    let mut p = Params::default();
    let fields = aerostat::PARAMETERS
        .iter()
        .filter(|f| with_h_int || f.0 != "h_int");
    for (k, field) in fields.enumerate() {
        (field.4)(&mut p, values.real(base + k as u32));
    }
    p
}

fn mode_item(m: Mode) -> i32 {
    match m {
        Mode::Pinv => 1,
        Mode::Qp => 2,
    }
}

fn compensation_item(c: Compensation) -> i32 {
    match c {
        Compensation::None => 1,
        Compensation::Force => 2,
        Compensation::Actuator => 3,
    }
}

fn yaw_item(y: YawMode) -> i32 {
    match y {
        YawMode::Fixed => 1,
        YawMode::TowardTarget => 2,
    }
}

fn bad_item(name: &str, item: i32) -> ModelError {
    ModelError::InvalidParameters(format!(
        "`{name}` = {item} is not an item of its enumeration"
    ))
}

/// The parameters that may change between steps.
#[derive(Debug, Clone, PartialEq)]
pub struct Tunables {
    /// `allocator`.
    pub mode: Mode,
    /// `compensation`.
    pub compensation: Compensation,
    /// `kp ki kd`.
    pub gains: Gains,
    /// `w_alloc`.
    pub weights: [f64; 4],
}

impl Tunables {
    /// Reads them from the block at `base`.
    pub fn read(values: &Values, base: u32) -> Result<Self, ModelError> {
        let mode = match values.integer(base + param::ALLOCATOR) {
            1 => Mode::Pinv,
            2 => Mode::Qp,
            k => return Err(bad_item("allocator", k)),
        };
        let compensation = match values.integer(base + param::COMPENSATION) {
            1 => Compensation::None,
            2 => Compensation::Force,
            3 => Compensation::Actuator,
            k => return Err(bad_item("compensation", k)),
        };
        Ok(Self {
            mode,
            compensation,
            gains: Gains {
                kp: values.reals(base + param::KP),
                ki: values.reals(base + param::KI),
                kd: values.reals(base + param::KD),
            },
            weights: values.reals(base + param::W_ALLOC),
        })
    }

    /// Whether `controller` runs with other settings.
    pub fn differ(&self, controller: &Controller) -> bool {
        let s = controller.settings();
        s.allocator != self.mode
            || s.compensation != self.compensation
            || s.gains != self.gains
            || s.weights != self.weights
    }

    /// Brings `controller` to these settings, keeping its memory. A gain change rebuilds the
    /// controller around its memory ([`Controller::memory`]). On error `controller` is
    /// unchanged.
    pub fn apply(&self, controller: &mut Controller) -> Result<(), ModelError> {
        let invalid = |e: control::ControlError| ModelError::InvalidParameters(e.to_string());
        let s = controller.settings();
        if s.gains != self.gains || s.weights != self.weights {
            // Weights are checked (not all zero) before anything changes.
            let mut settings = s.clone();
            settings.gains = self.gains;
            settings.weights = self.weights;
            let mut rebuilt = Controller::new(settings).map_err(invalid)?;
            rebuilt
                .restore_memory(&controller.memory())
                .map_err(invalid)?;
            *controller = rebuilt;
        }
        if controller.settings().allocator != self.mode {
            controller.set_mode(self.mode);
        }
        if controller.settings().compensation != self.compensation {
            controller.set_compensation(self.compensation);
        }
        Ok(())
    }
}

/// The controller settings of the block at `base` with the nominal model `nominal`.
pub fn read_settings(
    values: &Values,
    base: u32,
    nominal: Params,
) -> Result<ControllerSettings, ModelError> {
    let t = Tunables::read(values, base)?;
    let yaw = match values.integer(base + param::YAW_MODE) {
        1 => YawMode::Fixed,
        2 => YawMode::TowardTarget,
        k => return Err(bad_item("yaw_mode", k)),
    };
    let settings = ControllerSettings {
        nominal,
        gains: t.gains,
        observer: ObserverSettings {
            p: values.reals(base + param::P),
            threshold: values.real(base + param::THRESHOLD),
        },
        allocator: t.mode,
        compensation: t.compensation,
        weights: t.weights,
        ts: values.real(base + param::TS),
        yaw,
    };
    settings
        .validate()
        .map_err(|e| ModelError::InvalidParameters(e.to_string()))?;
    Ok(settings)
}

/// The controller outputs, in [`out`] order; `deps(offset)` gives the inputs output `offset`
/// depends on directly.
pub fn controller_outputs(deps: &dyn Fn(u32) -> Vec<u32>) -> Vec<Variable> {
    let mut v = Vec::with_capacity(out::LEN as usize);
    let per_propeller: [(&str, &str, &str); 3] = [
        (
            "f_cmd",
            "N",
            "Thrust command of propeller {i} (eq 26 or the qp allocator), in [0, f_max]",
        ),
        (
            "mu_cmd",
            "rad",
            "Vectoring-angle command of propeller {i} (eq 26), in (-pi, pi]",
        ),
        (
            "d_hat",
            "N",
            "Thrust-offset estimate of propeller {i} after this sample's observer update (eq 20)",
        ),
    ];
    for (name, unit, desc) in per_propeller {
        for i in 0..4 {
            let d = desc.replace("{i}", &(i + 1).to_string());
            v.push(Variable::output(indexed(name, i), d).unit(unit));
        }
    }
    let per_axis: [(&str, &str); 3] = [
        ("D", "Estimated fault force of axis {a} (eq 21), with the measured angles"),
        ("U", "PID force of axis {a} in body axes (eq 23)"),
        ("F_des", "Demanded force of axis {a} handed to the allocator (eq 24: U - D with compensation = force)"),
    ];
    for (name, desc) in per_axis {
        for (j, (axis, unit)) in FORCE_AXES.iter().enumerate() {
            let d = desc.replace("{a}", axis);
            v.push(Variable::output(indexed(name, j), d).unit(unit));
        }
    }
    v.push(Variable::output(
        "alloc_error",
        "Weighted allocation error sqrt((T y - F_des)' W (T y - F_des)) of the command",
    ));
    v.push(Variable::discrete_output(
        "alloc_status",
        VarType::Integer,
        "How the allocation was obtained: 0 exact (qp, unconstrained optimum feasible), 1 solved \
         (qp, Clarabel), 2 fallback (qp, scaled pinv after a solver failure), 3 pinv; -1 no sample yet",
    ));
    v.push(Variable::discrete_output(
        "alloc_iterations",
        VarType::Integer,
        "Clarabel iterations of the allocation (0 for exact and pinv)",
    ));
    v.push(Variable::discrete_output(
        "saturated",
        VarType::Boolean,
        "A thrust limit binds: a command was clipped or a thrust cone is active",
    ));
    for i in 0..4 {
        let d = format!(
            "Measured angle offset of propeller {}: mu[{}] minus the last angle command, wrapped (0 at the first sample)",
            i + 1,
            i + 1
        );
        v.push(Variable::output(indexed("dmu_meas", i), d).unit("rad"));
    }
    v.push(Variable::output(
        "observer_sigma_min",
        "Smallest singular value of T S_f(mu) diag(1 - e) in the observer's solve; directions below \
         observer_threshold are frozen (0 at the first sample, when nothing is observed yet)",
    ));
    assert_eq!(v.len(), out::LEN as usize, "controller output count");
    v.into_iter()
        .enumerate()
        .map(|(k, var)| var.depends_on(deps(k as u32)))
        .collect()
}

/// Writes a controller output into the block at `base` (`None`: before the first sample, all
/// zero and `alloc_status` = [`STATUS_NO_SAMPLE`]).
pub fn write_outputs(values: &mut Values, base: u32, output: Option<&ControlOutput>) {
    let Some(o) = output else {
        for k in 0..out::LEN {
            let zero = match k {
                out::ALLOC_STATUS => Value::Integer(STATUS_NO_SAMPLE),
                out::ALLOC_ITERATIONS => Value::Integer(0),
                out::SATURATED => Value::Boolean(false),
                _ => Value::Real(0.0),
            };
            values.set(base + k, zero);
        }
        return;
    };
    let a = &o.allocation;
    values.set_reals(base + out::F_CMD, &o.command.f);
    values.set_reals(base + out::MU_CMD, &o.command.mu);
    values.set_reals(base + out::D_HAT, &o.d_hat);
    values.set_reals(base + out::D, &o.D);
    values.set_reals(base + out::U, &o.U);
    values.set_reals(base + out::F_DES, &o.F_des);
    values.set_real(base + out::ALLOC_ERROR, a.error);
    values.set(
        base + out::ALLOC_STATUS,
        Value::Integer(status_code(&a.status)),
    );
    values.set(
        base + out::ALLOC_ITERATIONS,
        Value::Integer(i32::try_from(a.iterations).unwrap_or(i32::MAX)),
    );
    values.set(base + out::SATURATED, Value::Boolean(a.saturated));
    values.set_reals(base + out::DMU_MEAS, &o.dmu);
    values.set_real(
        base + out::SIGMA_MIN,
        o.observer.map_or(0.0, |u| u.sigma_min),
    );
}
