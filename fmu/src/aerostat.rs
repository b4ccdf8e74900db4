//! The `Aerostat` FMU: the plant crate's 4-DOF aerostat with its four vectored propellers and
//! their faults (Chen et al., 2022, eq 1-13), stepped with RK4 at `h_int` under held inputs.
//!
//! Interface (the blocks of [`crate::plant_io`], in this order): inputs `f_cmd[i] mu_cmd[i]`,
//! `fault.df[i] fault.dmu[i] fault.e[i] fault.stuck[i] fault.mu_stuck[i]`, `wind_x wind_y
//! wind_z`; fixed parameters (Table 1, the plant's documented defaults, `h_int`), the initial
//! state `x0 ... r0`, the accelerometer's `accel_noise` and `noise_seed`; outputs
//! `x y z psi u v w r`, `udot vdot wdot rdot`, `f[i] mu[i] fH[i] fV[i]`, `Fx Fy Fz Mpsi`,
//! `dfH[i] dfV[i]`, `dFx dFy dFz dMpsi`.
//!
//! Output timing: after `fmi2DoStep` the outputs describe the end of the step: the new state,
//! the actuation of the held inputs, and the acceleration at the new state under that
//! actuation. After an input is set between steps, reading an output re-evaluates actuation,
//! fault forces and acceleration for the new inputs at the current state (the state itself
//! only changes by stepping), so outputs are always consistent with the inputs set.

use std::sync::LazyLock;

use fmi2_export::prelude::*;
use plant::{Aerostat, Params};

use crate::plant_io::{self, Commands, FaultInputs, InitialState, PlantOutputs, Sensors, Wind};

blocks! {
    /// The variables of `Aerostat`.
    pub struct Vars {
        /// `f_cmd`, `mu_cmd`.
        pub commands: Commands,
        /// `fault.*`.
        pub faults: FaultInputs,
        /// `wind_*`.
        pub wind: Wind,
        /// The plant parameters.
        pub params: Fields<Params> = plant_io::plant_parameters(),
        /// `x0 ... r0`.
        pub initial: InitialState,
        /// The accelerometer's noise.
        pub sensors: Sensors,
        /// Everything the plant reports.
        pub outputs: PlantOutputs,
        /// The servos' `mu_rate_max` and `servo_tau`.
        pub servo: Fields<Params> = plant_io::servo_parameters(),
    }
}

fn declare(t: &mut TableBuilder) -> Vars {
    let v: Vars = t.block();
    let o = &v.outputs;
    // States have no direct feedthrough; the accelerations depend on every input, the
    // actuation of a propeller on that propeller's inputs, the direct forces on the actuators.
    t.depends(o.state.vrs(), &[]);
    let all_inputs: Vec<u32> = (0..v.params.vrs().start).collect();
    t.depends(o.nu_dot.vrs(), &all_inputs);
    for i in 0..4 {
        let inputs = v.faults.of_propeller(&v.commands, i);
        for h in [&o.f, &o.mu, &o.f_h, &o.f_v, &o.df_h, &o.df_v] {
            t.depends(h.vr(i)..h.vr(i) + 1, &inputs);
        }
    }
    let actuators: Vec<u32> = (0..v.wind.wind.vr(0)).collect();
    t.depends(o.forces.vrs(), &actuators);
    t.depends(o.dforces.vrs(), &actuators);
    v
}

/// The table of `Aerostat`, built once.
pub static TABLE: LazyLock<Table<Vars>> = LazyLock::new(|| {
    let description = "Multi-vectored-propeller aerostat (Chen et al. 2022): 4-DOF dynamics, four \
                      vectored propellers and their actuator faults, RK4 inside each step";
    Table::built(
        crate::header("Aerostat", description, plant_io::units()),
        declare,
    )
});

/// The handles of `Aerostat`'s variables.
pub fn vars() -> &'static Vars {
    &TABLE.vars
}

/// The `Aerostat` model: `None` until initialised.
#[derive(Default)]
pub struct AerostatModel {
    plant: Option<Aerostat>,
}

fn not_initialised() -> ModelError {
    ModelError::StepFailed("the model is not initialised".into())
}

impl AerostatModel {
    /// Writes the outputs for the current state and the inputs of `values`, after checking
    /// that every one is finite: absurd but finite inputs or parameters (a 1e300 m/s initial
    /// speed, a 1e300 m/s wind) overflow the drag terms, and such outputs are refused, naming
    /// the first one, with `values` unchanged. `invalid` makes the error of the caller.
    fn write_outputs(
        &self,
        values: &mut Values,
        invalid: fn(String) -> ModelError,
    ) -> Result<(), ModelError> {
        let v = vars();
        let plant = self.plant.as_ref().ok_or_else(not_initialised)?;
        let act = plant.actuation(&v.commands.read(values)?, &v.faults.read(values)?);
        let accel = plant.measured_acceleration(&act, &values.get(&v.wind.wind)?);
        let state = plant.state();
        if let Some((vr, x)) = v.outputs.first_non_finite(state, &accel, &act) {
            let name = &TABLE.info.description.variables[vr as usize].name;
            return Err(invalid(format!(
                "output `{name}` would be {x}, not finite, for these inputs and parameters"
            )));
        }
        Ok(v.outputs.write(values, state, &accel, &act)?)
    }

    fn build(values: &Values, state: &Reals<8>) -> Result<Aerostat, ModelError> {
        let v = vars();
        let params = plant_io::with_servo(values.get(&v.params)?, &values.get(&v.servo)?);
        let state = plant_io::state_of(values.get(state)?);
        Aerostat::with_noise(params, state, v.sensors.read(values)?)
            .map_err(|e| ModelError::InvalidParameters(e.to_string()))
    }
}

impl Model for AerostatModel {
    fn initialize(&mut self, values: &mut Values) -> Result<(), ModelError> {
        let mut plant = Self::build(values, &vars().initial.state0)?;
        // The servos start settled at the angles commanded at initialisation.
        plant
            .set_servo_angles(values.get(&vars().commands.mu_cmd)?)
            .map_err(|e| ModelError::InvalidParameters(e.to_string()))?;
        self.plant = Some(plant);
        self.write_outputs(values, ModelError::InvalidParameters)
    }

    fn update_outputs(&mut self, values: &mut Values) -> Result<(), ModelError> {
        self.write_outputs(values, ModelError::StepFailed)
    }

    fn do_step(&mut self, values: &mut Values, _time: f64, step: f64) -> Result<(), ModelError> {
        let v = vars();
        let (cmd, f) = (v.commands.read(values)?, v.faults.read(values)?);
        let w = values.get(&v.wind.wind)?;
        let plant = self.plant.as_mut().ok_or_else(not_initialised)?;
        // `step` leaves the plant unchanged when it refuses.
        plant
            .step(&cmd, &f, &w, step)
            .map_err(|e| ModelError::StepFailed(e.to_string()))?;
        self.write_outputs(values, ModelError::StepFailed)
    }

    fn save_internal(&self) -> Vec<u8> {
        // The plant's state is in the outputs x..r and its parameters in the parameter
        // variables; internal are whether it exists, the accelerometer noise's generator
        // and sample (so a restored state replays the same noise), and the servos' angles.
        save_optional(self.plant.as_ref(), |plant, bytes| {
            let noise = plant.noise_state();
            bytes.extend(noise.rng.to_le_bytes());
            for x in noise.sample.into_iter().chain(plant.servo_angles()) {
                bytes.extend(x.to_le_bytes());
            }
        })
    }

    fn restore_internal(&mut self, values: &Values, bytes: &[u8]) -> Result<(), ModelError> {
        self.plant = restore_optional("the Aerostat part", bytes, |rest| {
            // 40 bytes: a state saved before the servos existed (they were the command).
            if rest.len() != 72 && rest.len() != 40 {
                return Err("is not a flag byte, the noise state and the servo angles".into());
            }
            let real = |j: usize| f64::from_le_bytes(word(rest, j));
            let noise = plant::NoiseState {
                rng: u64::from_le_bytes(word(rest, 0)),
                sample: std::array::from_fn(|j| real(j + 1)),
            };
            let mut plant = Self::build(values, &vars().outputs.state)?;
            plant.set_noise_state(noise)?;
            let servo = if rest.len() == 72 {
                std::array::from_fn(|i| real(i + 5))
            } else {
                values.get(&vars().commands.mu_cmd)?
            };
            plant.set_servo_angles(servo)?;
            Ok(plant)
        })?;
        Ok(())
    }
}

/// The registry entry of the `Aerostat` FMU.
pub const ENTRY: ModelEntry = ModelEntry::of::<AerostatModel>(|| &TABLE.info);
