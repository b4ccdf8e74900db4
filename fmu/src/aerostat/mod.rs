//! The `Aerostat` FMU: the plant crate's 4-DOF aerostat with its four vectored propellers and
//! their faults (Chen et al., 2022, eq 1-13), stepped with RK4 at `h_int` under held inputs.
//!
//! Interface (names of DESIGN.md "FMU interfaces"; index i = 1..4):
//! inputs `f_cmd[i] mu_cmd[i] fault.df[i] fault.dmu[i] fault.e[i] fault.stuck[i]
//! fault.mu_stuck[i] wind_x wind_y wind_z`; fixed parameters (Table 1, the plant's documented
//! defaults, `h_int`, initial state `x0 ... r0`); outputs `x y z psi u v w r`,
//! `udot vdot wdot rdot`, `f[i] mu[i] fH[i] fV[i]`, `Fx Fy Fz Mpsi`, `dfH[i] dfV[i]`,
//! `dFx dFy dFz dMpsi`.
//!
//! Output timing: after `fmi2DoStep` the outputs describe the end of the step: the new state,
//! the actuation of the held inputs, and the acceleration at the new state under that
//! actuation. After an input is set between steps, reading an output re-evaluates actuation,
//! fault forces and acceleration for the new inputs at the current state (the state itself
//! only changes by stepping), so outputs are always consistent with the inputs set.

use plant::{actuate, Aerostat, Command, Faults, Params, PropellerFault, State, N_PROPELLERS};

use crate::description::{DefaultExperiment, ModelDescription, Unit, Variable};
use crate::model::{Model, ModelEntry, ModelError, Values};

/// Value references: the table below is built in this order and checks it.
pub mod vr {
    /// `f_cmd[1..4]`.
    pub const F_CMD: u32 = 0;
    /// `mu_cmd[1..4]`.
    pub const MU_CMD: u32 = 4;
    /// `fault.df[1..4]`.
    pub const FAULT_DF: u32 = 8;
    /// `fault.dmu[1..4]`.
    pub const FAULT_DMU: u32 = 12;
    /// `fault.e[1..4]`.
    pub const FAULT_E: u32 = 16;
    /// `fault.stuck[1..4]` (Boolean).
    pub const FAULT_STUCK: u32 = 20;
    /// `fault.mu_stuck[1..4]`.
    pub const FAULT_MU_STUCK: u32 = 24;
    /// `wind_x wind_y wind_z`.
    pub const WIND: u32 = 28;
    /// First parameter (`m`); the 18 plant parameters follow in [`super::PARAMETERS`] order.
    pub const PARAMS: u32 = 31;
    /// `x0 y0 z0 psi0 u0 v0 w0 r0`.
    pub const STATE0: u32 = 49;
    /// `x y z psi`.
    pub const ETA: u32 = 57;
    /// `u v w r`.
    pub const NU: u32 = 61;
    /// `udot vdot wdot rdot`.
    pub const NU_DOT: u32 = 65;
    /// `f[1..4]`.
    pub const F: u32 = 69;
    /// `mu[1..4]`.
    pub const MU: u32 = 73;
    /// `fH[1..4]`.
    pub const F_H: u32 = 77;
    /// `fV[1..4]`.
    pub const F_V: u32 = 81;
    /// `Fx Fy Fz Mpsi`.
    pub const FORCES: u32 = 85;
    /// `dfH[1..4]`.
    pub const DF_H: u32 = 89;
    /// `dfV[1..4]`.
    pub const DF_V: u32 = 93;
    /// `dFx dFy dFz dMpsi`.
    pub const DFORCES: u32 = 97;
    /// Number of variables.
    pub const COUNT: u32 = 101;
}

/// The plant parameters as FMU variables: name, unit, lower bound, description, and the
/// field of [`Params`] it reads and writes. Bounds are inclusive FMI `min`s; the plant's
/// stricter checks (e.g. `m > 0`) refuse the rest at initialisation, naming the field.
type ParamField = (
    &'static str,
    Option<&'static str>,
    &'static str,
    fn(&Params) -> f64,
    fn(&mut Params, f64),
);

/// The 18 plant parameters, in value-reference order from [`vr::PARAMS`].
pub const PARAMETERS: [ParamField; 18] = [
    ("m", Some("kg"), "Mass m (Table 1)", |p| p.m, |p, x| p.m = x),
    (
        "m11",
        Some("kg"),
        "Added mass along x, m11 (Table 1)",
        |p| p.m11,
        |p, x| p.m11 = x,
    ),
    (
        "m22",
        Some("kg"),
        "Added mass along y, m22 (Table 1)",
        |p| p.m22,
        |p, x| p.m22 = x,
    ),
    (
        "m33",
        Some("kg"),
        "Added mass along z, m33 (Table 1)",
        |p| p.m33,
        |p, x| p.m33 = x,
    ),
    (
        "m66",
        Some("kg.m2"),
        "Added yaw inertia m66 (Table 1)",
        |p| p.m66,
        |p, x| p.m66 = x,
    ),
    (
        "Iz",
        Some("kg.m2"),
        "Yaw moment of inertia Iz (Table 1)",
        |p| p.iz,
        |p, x| p.iz = x,
    ),
    (
        "Rp",
        Some("m"),
        "Propeller arm Rp, enters T of eq 4 (Table 1)",
        |p| p.rp,
        |p, x| p.rp = x,
    ),
    (
        "f_max",
        Some("N"),
        "Largest commanded thrust of one propeller (section 2.3)",
        |p| p.f_max,
        |p, x| p.f_max = x,
    ),
    (
        "g",
        Some("m/s2"),
        "Gravitational acceleration",
        |p| p.g,
        |p, x| p.g = x,
    ),
    (
        "buoyancy",
        Some("N"),
        "Buoyancy B, upward (default m g: neutral)",
        |p| p.buoyancy,
        |p, x| p.buoyancy = x,
    ),
    (
        "rho",
        Some("kg/m3"),
        "Air density",
        |p| p.rho,
        |p, x| p.rho = x,
    ),
    (
        "cd_h",
        None,
        "Horizontal drag coefficient of the hull",
        |p| p.cd_h,
        |p, x| p.cd_h = x,
    ),
    (
        "area_h",
        Some("m2"),
        "Horizontal drag reference area (side silhouette)",
        |p| p.area_h,
        |p, x| p.area_h = x,
    ),
    (
        "cd_v",
        None,
        "Vertical drag coefficient of the hull",
        |p| p.cd_v,
        |p, x| p.cd_v = x,
    ),
    (
        "area_v",
        Some("m2"),
        "Vertical drag reference area (plan-view disc)",
        |p| p.area_v,
        |p, x| p.area_v = x,
    ),
    (
        "c_r1",
        Some("N.m.s"),
        "Linear yaw damping",
        |p| p.c_r1,
        |p, x| p.c_r1 = x,
    ),
    (
        "c_r2",
        Some("N.m.s2"),
        "Quadratic yaw damping",
        |p| p.c_r2,
        |p, x| p.c_r2 = x,
    ),
    (
        "h_int",
        Some("s"),
        "Internal RK4 step inside each communication step",
        |p| p.h_int,
        |p, x| p.h_int = x,
    ),
];

const STATE_NAMES: [(&str, &str, &str); 8] = [
    ("x", "m", "North position x (inertial, z down)"),
    ("y", "m", "East position y (inertial)"),
    ("z", "m", "Down position z (inertial; negative is up)"),
    ("psi", "rad", "Yaw angle psi"),
    ("u", "m/s", "Surge velocity u (body)"),
    ("v", "m/s", "Sway velocity v (body)"),
    ("w", "m/s", "Heave velocity w (body, down)"),
    ("r", "rad/s", "Yaw rate r"),
];

const ACCELERATIONS: [(&str, &str); 4] = [
    ("udot", "m/s2"),
    ("vdot", "m/s2"),
    ("wdot", "m/s2"),
    ("rdot", "rad/s2"),
];

const DIRECT: [(&str, &str); 4] = [("Fx", "N"), ("Fy", "N"), ("Fz", "N"), ("Mpsi", "N.m")];

fn indexed(name: &str, i: usize) -> String {
    format!("{name}[{}]", i + 1)
}

fn push(vars: &mut Vec<Variable>, vr: u32, v: Variable) {
    assert_eq!(
        vars.len(),
        vr as usize,
        "value reference of `{}` out of order",
        v.name
    );
    vars.push(v);
}

/// The inputs propeller `i` (0-based) responds to.
fn propeller_inputs(i: u32) -> Vec<u32> {
    [
        vr::F_CMD,
        vr::MU_CMD,
        vr::FAULT_DF,
        vr::FAULT_DMU,
        vr::FAULT_E,
        vr::FAULT_STUCK,
        vr::FAULT_MU_STUCK,
    ]
    .iter()
    .map(|base| base + i)
    .collect()
}

/// The interface table of the `Aerostat` FMU.
pub fn description() -> ModelDescription {
    let p = Params::default();
    let n = N_PROPELLERS;
    let mut v = Vec::with_capacity(vr::COUNT as usize);

    let arrays: [(u32, &str, Option<&'static str>, &str); 6] = [
        (
            vr::F_CMD,
            "f_cmd",
            Some("N"),
            "Commanded thrust of propeller {i}; the actuator clips it to [0, f_max]",
        ),
        (
            vr::MU_CMD,
            "mu_cmd",
            Some("rad"),
            "Commanded vectoring angle of propeller {i}; wrapped to (-pi, pi], 0 pushes up",
        ),
        (
            vr::FAULT_DF,
            "fault.df",
            Some("N"),
            "Thrust offset fault of propeller {i} (eq 10), added to the clipped thrust",
        ),
        (
            vr::FAULT_DMU,
            "fault.dmu",
            Some("rad"),
            "Angle offset fault of propeller {i} (eq 10), ignored while stuck",
        ),
        (
            vr::FAULT_E,
            "fault.e",
            None,
            "Efficiency loss of propeller {i} (eq 12): fraction of thrust lost, 0 healthy",
        ),
        (
            vr::FAULT_STUCK,
            "fault.stuck",
            None,
            "Propeller {i}'s vectoring angle is stuck at fault.mu_stuck (eq 12)",
        ),
    ];
    for (base, name, unit, desc) in arrays {
        for i in 0..n {
            let d = desc.replace("{i}", &(i + 1).to_string());
            let var = if base == vr::FAULT_STUCK {
                Variable::boolean_input(indexed(name, i), false, d)
            } else {
                let mut var = Variable::input(indexed(name, i), 0.0, d);
                if let Some(u) = unit {
                    var = var.unit(u);
                }
                if base == vr::FAULT_E {
                    var = var.range(Some(0.0), Some(1.0));
                }
                var
            };
            push(&mut v, base + i as u32, var);
        }
    }
    for i in 0..n {
        let d = format!(
            "Angle at which propeller {} is stuck while fault.stuck[{}]",
            i + 1,
            i + 1
        );
        let var = Variable::input(indexed("fault.mu_stuck", i), 0.0, d).unit("rad");
        push(&mut v, vr::FAULT_MU_STUCK + i as u32, var);
    }
    for (k, axis) in ["x", "y", "z"].iter().enumerate() {
        let d = format!("Wind velocity along inertial {axis} (the drag acts on the airspeed)");
        let var = Variable::input(format!("wind_{axis}"), 0.0, d).unit("m/s");
        push(&mut v, vr::WIND + k as u32, var);
    }
    for (k, (name, unit, desc, get, _)) in PARAMETERS.iter().enumerate() {
        let mut var = Variable::parameter(*name, get(&p), *desc).range(Some(0.0), None);
        if let Some(u) = unit {
            var = var.unit(u);
        }
        push(&mut v, vr::PARAMS + k as u32, var);
    }
    for (k, (name, unit, desc)) in STATE_NAMES.iter().enumerate() {
        let var = Variable::parameter(format!("{name}0"), 0.0, format!("Initial value of {desc}"))
            .unit(unit);
        push(&mut v, vr::STATE0 + k as u32, var);
    }
    for (k, (name, unit, desc)) in STATE_NAMES.iter().enumerate() {
        // A state output: no direct feedthrough from any input.
        let var = Variable::output(*name, *desc).unit(unit).depends_on(vec![]);
        push(&mut v, vr::ETA + k as u32, var);
    }
    let all_inputs: Vec<u32> = (0..vr::PARAMS).collect();
    let actuator_inputs: Vec<u32> = (0..vr::WIND).collect();
    for (k, (name, unit)) in ACCELERATIONS.iter().enumerate() {
        let d =
            format!("Body acceleration {name} at the current state under the held inputs (eq 2)");
        let var = Variable::output(*name, d)
            .unit(unit)
            .depends_on(all_inputs.clone());
        push(&mut v, vr::NU_DOT + k as u32, var);
    }
    let per_propeller: [(u32, &str, &str, &str); 4] = [
        (
            vr::F,
            "f",
            "N",
            "Actual thrust of propeller {i}: (1 - e)(f + df)",
        ),
        (
            vr::MU,
            "mu",
            "rad",
            "Actual (measured) vectoring angle of propeller {i}, in (-pi, pi]",
        ),
        (
            vr::F_H,
            "fH",
            "N",
            "Actual horizontal indirect force of propeller {i} (eq 3)",
        ),
        (
            vr::F_V,
            "fV",
            "N",
            "Actual vertical indirect force of propeller {i} (eq 3; negative is up)",
        ),
    ];
    for (base, name, unit, desc) in per_propeller {
        for i in 0..n {
            let d = desc.replace("{i}", &(i + 1).to_string());
            let mut var = Variable::output(indexed(name, i), d)
                .unit(unit)
                .depends_on(propeller_inputs(i as u32));
            if base == vr::F {
                var = var.range(Some(0.0), None);
            }
            if base == vr::MU {
                var = var.range(Some(-std::f64::consts::PI), Some(std::f64::consts::PI));
            }
            push(&mut v, base + i as u32, var);
        }
    }
    for (k, (name, unit)) in DIRECT.iter().enumerate() {
        let d = format!("Actual direct force {name} = T [fH; fV] (eq 4)");
        let var = Variable::output(*name, d)
            .unit(unit)
            .depends_on(actuator_inputs.clone());
        push(&mut v, vr::FORCES + k as u32, var);
    }
    for (base, name, desc) in [
        (
            vr::DF_H,
            "dfH",
            "Horizontal fault force of propeller {i}: actual minus nominal (eq 9)",
        ),
        (
            vr::DF_V,
            "dfV",
            "Vertical fault force of propeller {i}: actual minus nominal (eq 9)",
        ),
    ] {
        for i in 0..n {
            let d = desc.replace("{i}", &(i + 1).to_string());
            let var = Variable::output(indexed(name, i), d)
                .unit("N")
                .depends_on(propeller_inputs(i as u32));
            push(&mut v, base + i as u32, var);
        }
    }
    for (k, (name, unit)) in DIRECT.iter().enumerate() {
        let d = format!("Direct fault force d{name}: actual minus nominal (eq 14, 16)");
        let var = Variable::output(format!("d{name}"), d)
            .unit(unit)
            .depends_on(actuator_inputs.clone());
        push(&mut v, vr::DFORCES + k as u32, var);
    }
    assert_eq!(v.len(), vr::COUNT as usize, "variable count");

    ModelDescription {
        model_name: "Aerostat",
        model_identifier: "Aerostat",
        description: "Multi-vectored-propeller aerostat (Chen et al. 2022): 4-DOF dynamics, four \
                      vectored propellers and their actuator faults, RK4 inside each step",
        units: vec![
            Unit::si("N", 1, 1, -2, 0),
            Unit::si("N.m", 1, 2, -2, 0),
            Unit::si("N.m.s", 1, 2, -1, 0),
            Unit::si("N.m.s2", 1, 2, 0, 0),
            Unit::si("kg", 1, 0, 0, 0),
            Unit::si("kg.m2", 1, 2, 0, 0),
            Unit::si("kg/m3", 1, -3, 0, 0),
            Unit::si("m", 0, 1, 0, 0),
            Unit::si("m2", 0, 2, 0, 0),
            Unit::si("m/s", 0, 1, -1, 0),
            Unit::si("m/s2", 0, 1, -2, 0),
            Unit::si("s", 0, 0, 1, 0),
            Unit::si("rad", 0, 0, 0, 1),
            Unit::si("rad/s", 0, 0, -1, 1),
            Unit::si("rad/s2", 0, 0, -2, 1),
        ],
        enumerations: vec![],
        // The paper's tracking scenario: 200 s at 0.01 s steps.
        default_experiment: DefaultExperiment {
            start_time: 0.0,
            stop_time: 200.0,
            step_size: 0.01,
        },
        variables: v,
    }
}

/// The plant parameters held in `values`.
pub fn params(values: &Values) -> Params {
    let mut p = Params::default();
    for (k, (_, _, _, _, set)) in PARAMETERS.iter().enumerate() {
        set(&mut p, values.real(vr::PARAMS + k as u32));
    }
    p
}

/// The propeller command held in `values`.
pub fn command(values: &Values) -> Command {
    Command {
        f: values.reals(vr::F_CMD),
        mu: values.reals(vr::MU_CMD),
    }
}

/// Value references of the first propeller's five fault inputs (the others follow each).
#[derive(Clone, Copy, Debug)]
pub struct FaultRefs {
    /// `fault.df[1]`.
    pub df: u32,
    /// `fault.dmu[1]`.
    pub dmu: u32,
    /// `fault.e[1]`.
    pub e: u32,
    /// `fault.stuck[1]` (Boolean).
    pub stuck: u32,
    /// `fault.mu_stuck[1]`.
    pub mu_stuck: u32,
}

/// This model's fault inputs.
pub const FAULT_REFS: FaultRefs = FaultRefs {
    df: vr::FAULT_DF,
    dmu: vr::FAULT_DMU,
    e: vr::FAULT_E,
    stuck: vr::FAULT_STUCK,
    mu_stuck: vr::FAULT_MU_STUCK,
};

/// The faults held in `values`.
pub fn faults(values: &Values) -> Faults {
    faults_at(values, FAULT_REFS)
}

/// The faults held in `values` at the fault inputs `refs` (shared with the closed-loop model).
pub fn faults_at(values: &Values, refs: FaultRefs) -> Faults {
    std::array::from_fn(|i| {
        let i = i as u32;
        PropellerFault {
            df: values.real(refs.df + i),
            dmu: values.real(refs.dmu + i),
            e: values.real(refs.e + i),
            stuck: values.boolean(refs.stuck + i),
            mu_stuck: values.real(refs.mu_stuck + i),
        }
    })
}

fn wind(values: &Values) -> [f64; 3] {
    values.reals(vr::WIND)
}

fn state(values: &Values, base: u32) -> State {
    let s: [f64; 8] = values.reals(base);
    State {
        eta: [s[0], s[1], s[2], s[3]],
        nu: [s[4], s[5], s[6], s[7]],
    }
}

/// The `Aerostat` model: `None` until initialised.
#[derive(Default)]
pub struct AerostatModel {
    plant: Option<Aerostat>,
}

impl AerostatModel {
    fn plant(&self) -> Result<&Aerostat, ModelError> {
        self.plant
            .as_ref()
            .ok_or_else(|| ModelError::StepFailed("the model is not initialised".into()))
    }

    /// Writes the outputs for the current state and the inputs of `values`, after checking
    /// that every one is finite: absurd but finite inputs or parameters (a 1e300 m/s initial
    /// speed, a 1e300 m/s wind) overflow the drag terms, and such outputs are refused, naming
    /// the first one, with `values` unchanged. `invalid` makes the error of the caller.
    fn write_outputs(
        &self,
        values: &mut Values,
        invalid: fn(String) -> ModelError,
    ) -> Result<(), ModelError> {
        let plant = self.plant()?;
        let act = actuate(&command(values), &faults(values), plant.params());
        let w = wind(values);
        let accel = plant.acceleration(&act, &w);
        let s = *plant.state();
        let groups: [(u32, &[f64]); 11] = [
            (vr::ETA, &s.eta),
            (vr::NU, &s.nu),
            (vr::NU_DOT, &accel),
            (vr::F, &act.f),
            (vr::MU, &act.mu),
            (vr::F_H, &act.f_h),
            (vr::F_V, &act.f_v),
            (vr::FORCES, &act.forces),
            (vr::DF_H, &act.df_h),
            (vr::DF_V, &act.df_v),
            (vr::DFORCES, &act.fault_forces),
        ];
        for (base, xs) in groups {
            if let Some(k) = xs.iter().position(|x| !x.is_finite()) {
                let name = &description().variables[(base as usize) + k].name;
                return Err(invalid(format!(
                    "output `{name}` would be {}, not finite, for these inputs and parameters",
                    xs[k]
                )));
            }
        }
        for (base, xs) in groups {
            values.set_reals(base, xs);
        }
        Ok(())
    }

    fn build(values: &Values, state_base: u32) -> Result<Aerostat, ModelError> {
        Aerostat::new(params(values), state(values, state_base))
            .map_err(|e| ModelError::InvalidParameters(e.to_string()))
    }
}

impl Model for AerostatModel {
    fn initialize(&mut self, values: &mut Values) -> Result<(), ModelError> {
        self.plant = Some(Self::build(values, vr::STATE0)?);
        self.write_outputs(values, ModelError::InvalidParameters)
    }

    fn update_outputs(&mut self, values: &mut Values) -> Result<(), ModelError> {
        self.write_outputs(values, ModelError::StepFailed)
    }

    fn do_step(&mut self, values: &mut Values, _time: f64, step: f64) -> Result<(), ModelError> {
        let (cmd, f, w) = (command(values), faults(values), wind(values));
        let plant = self
            .plant
            .as_mut()
            .ok_or_else(|| ModelError::StepFailed("the model is not initialised".into()))?;
        // `step` leaves the plant unchanged when it refuses.
        plant
            .step(&cmd, &f, &w, step)
            .map_err(|e| ModelError::StepFailed(e.to_string()))?;
        self.write_outputs(values, ModelError::StepFailed)
    }

    fn save_internal(&self) -> Vec<u8> {
        // The plant's whole state is in the outputs x..r and its parameters in the parameter
        // variables; only whether it exists is internal.
        vec![u8::from(self.plant.is_some())]
    }

    fn restore_internal(&mut self, values: &Values, bytes: &[u8]) -> Result<(), ModelError> {
        match bytes {
            [0] => {
                self.plant = None;
                Ok(())
            }
            [1] => {
                let plant = Self::build(values, vr::ETA)
                    .map_err(|e| ModelError::InvalidState(e.to_string()))?;
                self.plant = Some(plant);
                Ok(())
            }
            _ => Err(ModelError::InvalidState(
                "the Aerostat part of the state is not one flag byte".into(),
            )),
        }
    }
}

fn create() -> Box<dyn Model> {
    Box::new(AerostatModel::default())
}

/// The registry entry of the `Aerostat` FMU.
pub const ENTRY: ModelEntry = ModelEntry {
    description,
    create,
};
