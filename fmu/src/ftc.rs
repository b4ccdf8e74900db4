//! The `AerostatFTC` FMU: the closed loop of Chen et al. (2022), Fig. 8: the aerostat with its
//! faulty vectored propellers (eq 1-13) and the fault-tolerant controller (eq 18-26) sampled
//! every `Ts` inside each communication step, wrapping [`control::ClosedLoop`].
//!
//! Interface, declared as the blocks it is made of: the setpoint (starting at the paper's
//! target P_c(-20, -10, 30, 0)), the plant's fault inputs (starting fault-free) and wind; the
//! plant parameters once (plant and the controller's nominal model), the initial state
//! `x0 ... r0`, the controller parameters; the plant's outputs (same names as `Aerostat`) and
//! the controller's outputs.
//!
//! Timing: inputs set at a communication point act from that point on; the controller samples
//! at the start of the step and at every multiple of `Ts` inside it, its command held in
//! between. After a step the outputs describe its end: the new state, the actuation and
//! acceleration of the command held over the last plant sub-step, and the last controller
//! sample (before the first step the controller outputs are zero with `alloc_status` = -1).
//! No output depends directly on an input.

use std::sync::LazyLock;

use control::ClosedLoop;
use fmi2_export::prelude::*;
use plant::Params;

use crate::control_io::{
    self, ControlOutputs, ControlParams, RateLimits, Reconfig, ReconfigExtras, Setpoint, Tunables,
};
use crate::plant_io::{self, FaultInputs, InitialState, PlantOutputs, Sensors, Wind};

blocks! {
    /// The variables of `AerostatFTC`.
    pub struct Vars {
        /// `x_c ... psi_c`.
        pub setpoint: Setpoint,
        /// `fault.*`.
        pub faults: FaultInputs,
        /// `wind_*`.
        pub wind: Wind,
        /// The plant parameters (plant and nominal model).
        pub params: Fields<Params> =
            plant_io::plant_parameters().note("plant and the controller's nominal model"),
        /// `x0 ... r0`.
        pub initial: InitialState,
        /// The accelerometer's noise.
        pub sensors: Sensors,
        /// The controller parameters.
        pub control: ControlParams,
        /// The plant's outputs.
        pub plant: PlantOutputs,
        /// The controller's outputs.
        pub outputs: ControlOutputs,
        /// The reconfiguration's parameters and outputs.
        pub reconfig: Reconfig,
        /// The servos' `mu_rate_max` and `servo_tau` (plant and nominal model).
        pub servo: Fields<Params> =
            plant_io::servo_parameters().note("plant and the controller's nominal model"),
        /// The rate-limited allocation's weight and outputs.
        pub rate: RateLimits,
        /// The reconfiguration's yaw priority and correction reserve.
        pub extras: ReconfigExtras,
    }
}

fn declare(t: &mut TableBuilder) -> Vars {
    let v: Vars = t.block();
    // Inputs act from the next step on: no direct feedthrough.
    t.depends(v.plant.state.vrs().start..t.next_vr(), &[]);
    v
}

/// The table of `AerostatFTC`, built once.
pub static TABLE: LazyLock<Table<Vars>> = LazyLock::new(|| {
    let description = "Fault-tolerant tracking control of the multi-vectored-propeller aerostat \
                      (Chen et al. 2022), closed loop: plant with faulty propellers, thrust-offset \
                      observer, PID, compensation and pinv or Clarabel allocation sampled every Ts; \
                      the default experiment is the paper's 200 s tracking run";
    Table::built(
        crate::header("AerostatFTC", description, control_io::units()),
        declare,
    )
});

/// The handles of `AerostatFTC`'s variables.
pub fn vars() -> &'static Vars {
    &TABLE.vars
}

fn write_outputs(cl: &ClosedLoop, values: &mut Values) -> Result<(), ModelError> {
    let v = vars();
    let nu_dot = cl.measurement().nu_dot;
    v.plant
        .write(values, cl.plant().state(), &nu_dot, cl.actuation())?;
    v.outputs.write(values, cl.last_output())?;
    v.reconfig.write(values, cl.last_output())?;
    Ok(v.rate.write(values, cl.last_output())?)
}

fn build(values: &Values) -> Result<ClosedLoop, ModelError> {
    let v = vars();
    let params = plant_io::with_servo(values.get(&v.params)?, &values.get(&v.servo)?);
    let mut settings =
        v.control
            .settings(values, params.clone(), (&v.reconfig, &v.extras), &v.rate, 0)?;
    let initial = plant_io::state_of(values.get(&v.initial.state0)?);
    let noise = v.sensors.read(values)?;
    // The identifier assumes at least the noise the plant makes: the two stay in step.
    settings.accel_noise = settings.accel_noise.max(noise.std);
    ClosedLoop::with_noise(params, initial, settings, noise)
        .map_err(|e| ModelError::InvalidParameters(e.to_string()))
}

/// The `AerostatFTC` model: `None` until initialised.
#[derive(Default)]
pub struct FtcModel {
    cl: Option<ClosedLoop>,
}

impl Model for FtcModel {
    fn initialize(&mut self, values: &mut Values) -> Result<(), ModelError> {
        let cl = build(values)?;
        // An absurd but finite initial state (say u0 = 1e300 m/s) overflows the drag of the
        // initial acceleration; refuse it rather than show it (steps check their own result).
        let nu_dot = cl.measurement().nu_dot;
        if let Some(k) = nu_dot.iter().position(|x| !x.is_finite()) {
            let name = plant_io::ACCELERATIONS[k].0;
            return Err(ModelError::InvalidParameters(format!(
                "the initial state makes output `{name}` = {}, not finite",
                nu_dot[k]
            )));
        }
        write_outputs(&cl, values)?;
        self.cl = Some(cl);
        Ok(())
    }

    fn update_outputs(&mut self, _values: &mut Values) -> Result<(), ModelError> {
        // No output depends directly on an input or a tunable parameter: the outputs written
        // by the last step (or restored with the state) stay valid.
        Ok(())
    }

    fn do_step(&mut self, values: &mut Values, _time: f64, step: f64) -> Result<(), ModelError> {
        let v = vars();
        let cl = self
            .cl
            .as_mut()
            .ok_or_else(|| ModelError::StepFailed("the model is not initialised".into()))?;
        let setpoint = v.setpoint.read(values)?;
        let (faults, wind) = (v.faults.read(values)?, values.get(&v.wind.wind)?);
        let tuned = Tunables::of(cl.controller());
        v.control.tunables(values)?.apply(cl.controller_mut())?;
        // `advance` changes nothing when it refuses; the retuning is undone then too.
        if let Err(e) = cl.advance(&setpoint, &faults, &wind, step) {
            tuned.apply(cl.controller_mut())?;
            return Err(ModelError::StepFailed(e.to_string()));
        }
        write_outputs(cl, values)
    }

    fn save_internal(&self) -> Vec<u8> {
        save_optional(self.cl.as_ref(), |cl, bytes| {
            // Serialising plain numbers and options into a Vec cannot fail.
            bytes.extend(serde_json::to_vec(&cl.memory()).unwrap_or_default());
        })
    }

    fn restore_internal(&mut self, values: &Values, bytes: &[u8]) -> Result<(), ModelError> {
        self.cl = restore_optional("the closed-loop part", bytes, |rest| {
            let memory =
                serde_json::from_slice(rest).map_err(|e| format!("does not decode: {e}"))?;
            let mut cl = build(values)?;
            cl.restore_memory(&memory)?;
            Ok(cl)
        })?;
        Ok(())
    }
}

/// The registry entry of the `AerostatFTC` FMU.
pub const ENTRY: ModelEntry = ModelEntry::of::<FtcModel>(|| &TABLE.info);
