//! The plant's variable blocks, declared once and shared by every model that has them:
//! `Aerostat` (all of them), `AerostatFTC` (faults, wind, parameters, initial state, outputs)
//! and `AerostatController` (the plant parameters as its nominal model; the measurements it
//! takes from the plant's outputs, by the same names and units).
//!
//! Names are the contract of the FMU interfaces (`docs/architecture.md`); index i = 1..4 is a
//! propeller.

use fmi2_export::block;
use fmi2_export::prelude::*;
use fmi2_export::table::FieldsSpec;
use fmi2_export::values::VarError;
use plant::{Actuation, Command, Params, PropellerFault, State};

/// The plant's parameters (Table 1 and the terms the paper leaves out) as FMU variables: name,
/// unit, lower bound, description, and the field of [`Params`] it reads and writes. Bounds are
/// inclusive FMI `min`s; the plant's stricter checks (e.g. `m > 0`) refuse the rest at
/// initialisation, naming the field.
pub static PLANT_PARAMETERS: [Field<Params>; 18] = [
    param("m", Some("kg"), "Mass m (Table 1)", |p| p.m, |p, x| p.m = x),
    param(
        "m11",
        Some("kg"),
        "Added mass along x, m11 (Table 1)",
        |p| p.m11,
        |p, x| p.m11 = x,
    ),
    param(
        "m22",
        Some("kg"),
        "Added mass along y, m22 (Table 1)",
        |p| p.m22,
        |p, x| p.m22 = x,
    ),
    param(
        "m33",
        Some("kg"),
        "Added mass along z, m33 (Table 1)",
        |p| p.m33,
        |p, x| p.m33 = x,
    ),
    param(
        "m66",
        Some("kg.m2"),
        "Added yaw inertia m66 (Table 1)",
        |p| p.m66,
        |p, x| p.m66 = x,
    ),
    param(
        "Iz",
        Some("kg.m2"),
        "Yaw moment of inertia Iz (Table 1)",
        |p| p.iz,
        |p, x| p.iz = x,
    ),
    param(
        "Rp",
        Some("m"),
        "Propeller arm Rp, enters T of eq 4 (Table 1)",
        |p| p.rp,
        |p, x| p.rp = x,
    ),
    param(
        "f_max",
        Some("N"),
        "Largest commanded thrust of one propeller (section 2.3)",
        |p| p.f_max,
        |p, x| p.f_max = x,
    ),
    param(
        "g",
        Some("m/s2"),
        "Gravitational acceleration",
        |p| p.g,
        |p, x| p.g = x,
    ),
    param(
        "buoyancy",
        Some("N"),
        "Buoyancy B, upward (default m g: neutral)",
        |p| p.buoyancy,
        |p, x| p.buoyancy = x,
    ),
    param(
        "rho",
        Some("kg/m3"),
        "Air density",
        |p| p.rho,
        |p, x| p.rho = x,
    ),
    param(
        "cd_h",
        None,
        "Horizontal drag coefficient of the hull",
        |p| p.cd_h,
        |p, x| p.cd_h = x,
    ),
    param(
        "area_h",
        Some("m2"),
        "Horizontal drag reference area (side silhouette)",
        |p| p.area_h,
        |p, x| p.area_h = x,
    ),
    param(
        "cd_v",
        None,
        "Vertical drag coefficient of the hull",
        |p| p.cd_v,
        |p, x| p.cd_v = x,
    ),
    param(
        "area_v",
        Some("m2"),
        "Vertical drag reference area (plan-view disc)",
        |p| p.area_v,
        |p, x| p.area_v = x,
    ),
    param(
        "c_r1",
        Some("N.m.s"),
        "Linear yaw damping",
        |p| p.c_r1,
        |p, x| p.c_r1 = x,
    ),
    param(
        "c_r2",
        Some("N.m.s2"),
        "Quadratic yaw damping",
        |p| p.c_r2,
        |p, x| p.c_r2 = x,
    ),
    param(
        "h_int",
        Some("s"),
        "Internal RK4 step inside each communication step",
        |p| p.h_int,
        |p, x| p.h_int = x,
    ),
];

/// The vectoring servos' parameters (issue 13), a group of their own declared after every
/// older variable of each model, so that no value reference moved. `mu_rate_max` declares
/// `max = INF`: the unlimited default is the one infinite Real the layer admits.
pub static SERVO_PARAMETERS: [Field<Params>; 2] = [
    Field {
        max: Some(f64::INFINITY),
        ..param(
            "mu_rate_max",
            Some("rad/s"),
            "Largest angular rate of each vectoring servo, > 0; INF (the default) is the paper's instantaneous actuator",
            |p| p.mu_rate_max,
            |p, x| p.mu_rate_max = x,
        )
    },
    param(
        "servo_tau",
        Some("s"),
        "Time constant of each vectoring servo's first-order lag; 0 (the default) is no lag",
        |p| p.servo_tau,
        |p, x| p.servo_tau = x,
    ),
];

/// The servo parameters ([`SERVO_PARAMETERS`]).
pub fn servo_parameters() -> FieldsSpec<Params> {
    fields(&SERVO_PARAMETERS)
}

/// `params` with the servo fields of `servo` (the two groups of one [`Params`]).
pub fn with_servo(params: Params, servo: &Params) -> Params {
    Params {
        mu_rate_max: servo.mu_rate_max,
        servo_tau: servo.servo_tau,
        ..params
    }
}

const fn param(
    name: &'static str,
    unit: Option<&'static str>,
    doc: &'static str,
    get: fn(&Params) -> f64,
    set: fn(&mut Params, f64),
) -> Field<Params> {
    Field {
        name,
        unit,
        min: Some(0.0),
        max: None,
        doc,
        get,
        set,
    }
}

/// Names, units and descriptions of the state `x y z psi u v w r` (outputs of the plant,
/// measurements of the controller, initial values `x0 ... r0`).
pub const STATE: [(&str, &str, &str); 8] = [
    ("x", "m", "North position x (inertial, z down)"),
    ("y", "m", "East position y (inertial)"),
    ("z", "m", "Down position z (inertial; negative is up)"),
    ("psi", "rad", "Yaw angle psi"),
    ("u", "m/s", "Surge velocity u (body)"),
    ("v", "m/s", "Sway velocity v (body)"),
    ("w", "m/s", "Heave velocity w (body, down)"),
    ("r", "rad/s", "Yaw rate r"),
];

/// Names and units of the body accelerations `udot vdot wdot rdot`.
pub const ACCELERATIONS: [(&str, &str); 4] = [
    ("udot", "m/s2"),
    ("vdot", "m/s2"),
    ("wdot", "m/s2"),
    ("rdot", "rad/s2"),
];

/// Description of the accelerations (`{name}` is the variable's name).
pub const ACCELERATION_DOC: &str =
    "Body acceleration {name} at the current state under the held inputs (eq 2)";

/// Description of the measured angle `mu[i]`.
pub const MU_DOC: &str = "Actual (measured) vectoring angle of propeller {i}, in (-pi, pi]";

/// The direct force axes and their units.
pub const DIRECT: [(&str, &str); 4] = [("Fx", "N"), ("Fy", "N"), ("Fz", "N"), ("Mpsi", "N.m")];

/// The units of the plant's variables.
pub fn units() -> Vec<Unit> {
    vec![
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
    ]
}

fn names<const N: usize>(list: &[(&'static str, &'static str); N], suffix: &str) -> Vec<String> {
    list.iter().map(|(n, _)| format!("{n}{suffix}")).collect()
}

fn state_names(suffix: &str) -> Vec<String> {
    STATE.iter().map(|s| format!("{}{suffix}", s.0)).collect()
}

fn state_units() -> Vec<&'static str> {
    STATE.iter().map(|s| s.1).collect()
}

block! {
    /// The propeller commands `f_cmd[i]`, `mu_cmd[i]` (inputs of the plant).
    pub struct Commands {
        f_cmd: Reals<4> = input("f_cmd", 0.0).unit("N") => "Commanded thrust of propeller {i}; the actuator clips it to [0, f_max]",
        mu_cmd: Reals<4> = input("mu_cmd", 0.0).unit("rad") => "Commanded vectoring angle of propeller {i}; wrapped to (-pi, pi], 0 pushes up",
    }
}

block! {
    /// The fault inputs (eq 10, 12): what the plant's propellers suffer.
    pub struct FaultInputs {
        df: Reals<4> = input("fault.df", 0.0).unit("N") => "Thrust offset fault of propeller {i} (eq 10), added to the clipped thrust",
        dmu: Reals<4> = input("fault.dmu", 0.0).unit("rad") => "Angle offset fault of propeller {i} (eq 10), ignored while stuck",
        e: Reals<4> = input("fault.e", 0.0).range(0.0, 1.0) => "Efficiency loss of propeller {i} (eq 12): fraction of thrust lost, 0 healthy",
        stuck: Booleans<4> = input("fault.stuck", false) => "Propeller {i}'s vectoring angle is stuck at fault.mu_stuck (eq 12)",
        mu_stuck: Reals<4> = input("fault.mu_stuck", 0.0).unit("rad") => "Angle at which propeller {i} is stuck while fault.stuck[{i}]",
    }
}

block! {
    /// The wind, inertial frame: the drag acts on the airspeed.
    pub struct Wind {
        wind: Reals<3> = input("wind", 0.0).names(["wind_x", "wind_y", "wind_z"]).unit("m/s")
            .docs(["x", "y", "z"].map(|a| format!("Wind velocity along inertial {a} (the drag acts on the airspeed)")))
            => "Wind velocity along inertial x, y, z",
    }
}

/// The plant parameters (all 18 but the servos': the `Aerostat` table).
pub fn plant_parameters() -> FieldsSpec<Params> {
    fields(&PLANT_PARAMETERS)
}

block! {
    /// The initial state `x0 ... r0`.
    pub struct InitialState {
        state0: Reals<8> = parameter("x0", 0.0).names(state_names("0")).units(&state_units())
            .docs(STATE.map(|s| format!("Initial value of {}", s.2)))
            => "Initial value of the state x ... r",
    }
}

block! {
    /// The accelerometer: white noise on `udot ... rdot`, deterministic for its seed.
    pub struct Sensors {
        accel_noise: Real = parameter("accel_noise", 0.0).unit("m/s2").min(0.0)
            => "Standard deviation of white noise on the measured accelerations udot, vdot, wdot (m/s2) and rdot (rad/s2), one sample per step; 0 is a perfect accelerometer",
        noise_seed: Integer = parameter("noise_seed", 1) => "Seed of the accelerometer noise (the same seed gives the same noise)",
    }
}

impl Sensors {
    /// The accelerometer held in `values`.
    pub fn read(&self, values: &Values) -> Result<plant::AccelNoise, VarError> {
        Ok(plant::AccelNoise {
            std: values.get(&self.accel_noise)?,
            // The seed as its bits: every Integer names one sequence.
            seed: u64::from(values.get(&self.noise_seed)? as u32),
        })
    }
}

block! {
    /// What the plant reports: state, accelerations, actuation and fault forces.
    pub struct PlantOutputs {
        state: Reals<8> = output("x").names(state_names("")).units(&state_units()).docs(STATE.map(|s| s.2))
            => "The state x y z psi u v w r",
        nu_dot: Reals<4> = output("udot").names(names(&ACCELERATIONS, "")).units(&ACCELERATIONS.map(|a| a.1))
            .docs(ACCELERATIONS.map(|a| ACCELERATION_DOC.replace("{name}", a.0)))
            => "Body accelerations udot vdot wdot rdot",
        f: Reals<4> = output("f").unit("N").min(0.0) => "Actual thrust of propeller {i}: (1 - e)(f + df)",
        mu: Reals<4> = output("mu").unit("rad").range(-std::f64::consts::PI, std::f64::consts::PI).doc(MU_DOC) => "Actual (measured) vectoring angle of propeller {i}",
        f_h: Reals<4> = output("fH").unit("N") => "Actual horizontal indirect force of propeller {i} (eq 3)",
        f_v: Reals<4> = output("fV").unit("N") => "Actual vertical indirect force of propeller {i} (eq 3; negative is up)",
        forces: Reals<4> = output("Fx").names(names(&DIRECT, "")).units(&DIRECT.map(|d| d.1))
            .docs(DIRECT.map(|d| format!("Actual direct force {} = T [fH; fV] (eq 4)", d.0)))
            => "Actual direct forces Fx Fy Fz Mpsi (eq 4)",
        df_h: Reals<4> = output("dfH").unit("N") => "Horizontal fault force of propeller {i}: actual minus nominal (eq 9)",
        df_v: Reals<4> = output("dfV").unit("N") => "Vertical fault force of propeller {i}: actual minus nominal (eq 9)",
        dforces: Reals<4> = output("dFx").names(names(&DIRECT, "").iter().map(|n| format!("d{n}"))).units(&DIRECT.map(|d| d.1))
            .docs(DIRECT.map(|d| format!("Direct fault force d{}: actual minus nominal (eq 14, 16)", d.0)))
            => "Direct fault forces dFx dFy dFz dMpsi (eq 14, 16)",
    }
}

impl Commands {
    /// The command held in `values`.
    pub fn read(&self, values: &Values) -> Result<Command, VarError> {
        Ok(Command {
            f: values.get(&self.f_cmd)?,
            mu: values.get(&self.mu_cmd)?,
        })
    }
}

impl FaultInputs {
    /// The faults held in `values`.
    pub fn read(&self, values: &Values) -> Result<plant::Faults, VarError> {
        let (df, dmu, e) = (
            values.get(&self.df)?,
            values.get(&self.dmu)?,
            values.get(&self.e)?,
        );
        let (stuck, mu_stuck) = (values.get(&self.stuck)?, values.get(&self.mu_stuck)?);
        Ok(std::array::from_fn(|i| PropellerFault {
            df: df[i],
            dmu: dmu[i],
            e: e[i],
            stuck: stuck[i],
            mu_stuck: mu_stuck[i],
        }))
    }

    /// The inputs propeller `i` (0-based) responds to, with its command `commands`.
    pub fn of_propeller(&self, commands: &Commands, i: usize) -> Vec<u32> {
        vec![
            commands.f_cmd.vr(i),
            commands.mu_cmd.vr(i),
            self.df.vr(i),
            self.dmu.vr(i),
            self.e.vr(i),
            self.stuck.vr(i),
            self.mu_stuck.vr(i),
        ]
    }
}

/// A state from its 8 components `x y z psi u v w r`.
pub fn state_of(s: [f64; 8]) -> State {
    State {
        eta: [s[0], s[1], s[2], s[3]],
        nu: [s[4], s[5], s[6], s[7]],
    }
}

/// The 8 components `x y z psi u v w r` of a state.
pub fn components(s: &State) -> [f64; 8] {
    let (e, n) = (s.eta, s.nu);
    [e[0], e[1], e[2], e[3], n[0], n[1], n[2], n[3]]
}

impl PlantOutputs {
    /// The groups after the state, with the values they are to hold.
    fn groups<'a>(&self, nu_dot: &'a [f64; 4], a: &'a Actuation) -> [(&Reals<4>, &'a [f64; 4]); 9] {
        [
            (&self.nu_dot, nu_dot),
            (&self.f, &a.f),
            (&self.mu, &a.mu),
            (&self.f_h, &a.f_h),
            (&self.f_v, &a.f_v),
            (&self.forces, &a.forces),
            (&self.df_h, &a.df_h),
            (&self.df_v, &a.df_v),
            (&self.dforces, &a.fault_forces),
        ]
    }

    /// The value reference and value of the first output that would not be finite.
    pub fn first_non_finite(
        &self,
        state: &State,
        nu_dot: &[f64; 4],
        a: &Actuation,
    ) -> Option<(u32, f64)> {
        let s = components(state);
        if let Some(k) = s.iter().position(|x| !x.is_finite()) {
            return Some((self.state.vr(k), s[k]));
        }
        self.groups(nu_dot, a).iter().find_map(|(h, v)| {
            let k = v.iter().position(|x| !x.is_finite())?;
            Some((h.vr(k), v[k]))
        })
    }

    /// Writes every output.
    pub fn write(
        &self,
        values: &mut Values,
        state: &State,
        nu_dot: &[f64; 4],
        a: &Actuation,
    ) -> Result<(), VarError> {
        let s = components(state);
        values.set(&self.state, &s)?;
        for (h, v) in self.groups(nu_dot, a) {
            values.set(h, v)?;
        }
        Ok(())
    }
}
