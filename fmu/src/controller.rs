//! The `AerostatController` FMU: the fault-tolerant tracking controller of Chen et al. (2022),
//! section 4 (observer eq 18-21, PID eq 22-23, compensation eq 24, allocation eq 25-26 or the
//! Clarabel programme), wrapping [`control::Controller`].
//!
//! Interface (the blocks of [`crate::control_io`] and [`crate::plant_io`], in this order):
//! inputs: setpoint `x_c y_c z_c psi_c`; measurements named like the plant's outputs
//! `x y z psi u v w r`, `udot vdot wdot rdot`, `mu[i]`; what the controller is told of the
//! faults, named like the plant's fault inputs `fault.e[i] fault.stuck[i] fault.mu_stuck[i]`
//! (the thrust offsets are estimated and the angle offsets measured, so `fault.df` and
//! `fault.dmu` are not inputs). Parameters: the controller block and the plant parameters of
//! the `Aerostat` table (the controller's nominal model; `h_int` excepted). Outputs: the
//! controller block.
//!
//! Timing. The controller samples on the grid `t0 + n Ts` (t0 the first communication point).
//! At a communication point on the grid, the outputs are the sample computed from the inputs
//! set there (direct feedthrough, computed and then rolled back, so reading twice changes
//! nothing); `fmi2DoStep(t, h)` commits that sample (observer, integrators and the allocator's
//! memory advance), then takes every further grid sample in (t, t + h) with the inputs held;
//! reading the outputs afterwards shows the sample due at t + h for the inputs then set
//! (computed at the first read, so a master that sets fresh measurements first pays for one
//! sample per step, not two). Between grid points the outputs hold the last sample
//! (zero-order hold, no feedthrough). Masters should step with h = Ts so that every sample sees
//! fresh measurements.
//!
//! Rollback keeps the controller and only saves and restores its memory
//! ([`control::ControllerMemory`]), so the allocator's Clarabel solver is built once per
//! instance (and again only when the constraint structure changes).

use std::ops::Range;
use std::sync::LazyLock;

use control::{ControlOutput, Controller, ControllerMemory};
use fmi2_export::description::Value;
use fmi2_export::prelude::*;
use plant::Params;

use crate::control_io::{
    self, ControlOutputs, ControlParams, Coupling, KnownFaults, Measurements, RateLimits, Reconfig,
    ReconfigExtras, Setpoint, Tunables,
};
use crate::plant_io;

blocks! {
    /// The variables of `AerostatController`.
    pub struct Vars {
        /// `x_c ... psi_c`.
        pub setpoint: Setpoint,
        /// The measured plant outputs.
        pub measurements: Measurements,
        /// What the controller is told of the faults.
        pub known: KnownFaults,
        /// The controller parameters.
        pub params: ControlParams,
        /// The nominal plant model.
        pub nominal: Fields<Params> = control_io::nominal_parameters(),
        /// The controller outputs.
        pub outputs: ControlOutputs,
        /// The reconfiguration's parameters and outputs.
        pub reconfig: Reconfig,
        /// How the controller is coupled to the plant.
        pub coupling: Coupling,
        /// The servos' `mu_rate_max` and `servo_tau` in the nominal model.
        pub servo: Fields<Params> =
            plant_io::servo_parameters().note("the controller's nominal model"),
        /// The rate-limited allocation's weight and outputs.
        pub rate: RateLimits,
        /// The reconfiguration's yaw priority and correction reserve.
        pub extras: ReconfigExtras,
    }
}

fn declare(t: &mut TableBuilder) -> Vars {
    let v: Vars = t.block();
    declare_dependencies(t, &v);
    v
}

/// The inputs each output depends on directly, valid for every value of the tunable
/// `compensation`.
fn declare_dependencies(t: &mut TableBuilder, v: &Vars) {
    let m = &v.measurements;
    let cat = |parts: &[Range<u32>]| -> Vec<u32> {
        let mut all: Vec<u32> = parts.iter().flat_map(Clone::clone).collect();
        all.sort_unstable();
        all.dedup();
        all
    };
    let observer = cat(&[m.state.vrs(), m.nu_dot.vrs(), m.mu.vrs(), v.known.e.vrs()]);
    let pid = cat(&[v.setpoint.setpoint.vrs(), m.state.vrs()]);
    let o = &v.outputs;
    t.depends(o.d_hat.vrs(), &observer);
    t.depends(o.fault_force.vrs(), &observer);
    t.depends(o.pid_force.vrs(), &pid);
    t.depends(
        o.demand.vrs(),
        &cat(&[
            v.setpoint.setpoint.vrs(),
            m.state.vrs(),
            m.nu_dot.vrs(),
            m.mu.vrs(),
            v.known.e.vrs(),
        ]),
    );
    for i in 0..4 {
        t.depends(o.dmu_meas.vr(i)..o.dmu_meas.vr(i) + 1, &[m.mu.vr(i)]);
    }
    t.depends(o.sigma_min.vrs(), &cat(&[m.mu.vrs(), v.known.e.vrs()]));
    // Commands and allocation results: every input (the actuator compensation also uses the
    // stuck angles).
    let inputs: Vec<u32> = (0..v.params.allocator.vr()).collect();
    for r in [
        o.f_cmd.vrs(),
        o.mu_cmd.vrs(),
        o.alloc_error.vrs(),
        o.alloc_status.vrs(),
        o.alloc_iterations.vrs(),
        o.saturated.vrs(),
        v.reconfig.attainable_margin.vrs(),
        v.reconfig.reconfigured.vrs(),
        v.reconfig.stalemate.vrs(),
        v.reconfig.psi_cmd.vrs(),
        v.rate.turn_limited.vrs(),
    ] {
        t.depends(r, &inputs);
    }
}

/// The table of `AerostatController`, built once.
pub static TABLE: LazyLock<Table<Vars>> = LazyLock::new(|| {
    let description =
        "Fault-tolerant tracking controller of the multi-vectored-propeller aerostat \
                      (Chen et al. 2022): thrust-offset observer, PID, fault compensation and \
                      pinv or Clarabel allocation, sampled every Ts at the communication points";
    Table::built(
        crate::header("AerostatController", description, control_io::units()),
        declare,
    )
});

/// The handles of `AerostatController`'s variables.
pub fn vars() -> &'static Vars {
    &TABLE.vars
}

/// Everything a sample depends on besides the controller's memory: the inputs and the
/// controller parameters (the slots before the nominal model).
fn sample_key(values: &Values) -> Vec<Value> {
    values.slots()[..vars().nominal.vrs().start as usize].to_vec()
}

/// One sample on `controller` with the inputs of `values`.
fn sample(controller: &mut Controller, values: &Values) -> Result<ControlOutput, ModelError> {
    let v = vars();
    let setpoint = v.setpoint.read(values)?;
    let measurement = v.measurements.read(values)?;
    let known = v.known.read(values)?;
    controller
        .step(&setpoint, &measurement, &known)
        .map_err(|e| ModelError::StepFailed(e.to_string()))
}

/// A sample computed for the outputs and rolled back, kept to be committed by the next step
/// when the inputs have not changed since.
struct Pending {
    key: Vec<Value>,
    after: ControllerMemory,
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

fn tunables(values: &Values) -> Result<Tunables, ModelError> {
    Ok(vars().params.tunables(values)?)
}

impl Running {
    fn ts(&self) -> f64 {
        self.controller.settings().ts
    }

    fn due(&self, samples: u64, at: f64) -> bool {
        samples as f64 * self.ts() <= at + SLACK * self.ts()
    }

    /// Outputs at the current communication point: the due sample for the inputs of `values`
    /// (computed, then rolled back), or nothing new between grid points. The tunable
    /// parameters set are applied: they hold from now on.
    fn show(&mut self, values: &mut Values) -> Result<(), ModelError> {
        if !self.due(self.samples, self.now) {
            return Ok(());
        }
        tunables(values)?.apply(&mut self.controller)?;
        let before = self.controller.memory();
        let outcome = sample(&mut self.controller, values);
        let after = self.controller.memory();
        self.restore(&before)?;
        let output = outcome?;
        vars().outputs.write(values, Some(&output))?;
        vars().reconfig.write(values, Some(&output))?;
        vars().rate.write(values, Some(&output))?;
        self.pending = Some(Pending {
            key: sample_key(values),
            after,
        });
        Ok(())
    }

    /// Back to a memory this controller had.
    fn restore(&mut self, memory: &ControllerMemory) -> Result<(), ModelError> {
        self.controller
            .restore_memory(memory)
            .map_err(|e| ModelError::StepFailed(format!("rollback: {e}")))
    }

    /// The samples of a step from `start` to `end` (times since the origin).
    fn advance(&mut self, values: &mut Values, start: f64, end: f64) -> Result<(), ModelError> {
        let key = sample_key(values);
        let ts = self.ts();
        let mut samples = self.samples;
        tunables(values)?.apply(&mut self.controller)?;
        // The sample shown at `start` is committed as computed, if the inputs are unchanged.
        if let Some(p) = self.pending.take() {
            if self.due(samples, start) && p.key == key {
                self.restore(&p.after)?;
                samples += 1;
            }
        }
        let mut last: Option<ControlOutput> = None;
        while (samples as f64) * ts < end - SLACK * ts {
            last = Some(sample(&mut self.controller, values)?);
            samples += 1;
        }
        if let Some(o) = &last {
            vars().outputs.write(values, Some(o))?;
            vars().reconfig.write(values, Some(o))?;
            vars().rate.write(values, Some(o))?;
        }
        self.samples = samples;
        Ok(())
    }
}

/// The `AerostatController` model: `None` until initialised.
#[derive(Default)]
pub struct ControllerModel {
    running: Option<Running>,
}

fn build(values: &Values) -> Result<Controller, ModelError> {
    let v = vars();
    let delay = v.coupling.command_delay(values)?;
    let settings = v.params.settings(
        values,
        nominal(values)?,
        (&v.reconfig, &v.extras),
        &v.rate,
        delay,
    )?;
    Controller::new(settings).map_err(|e| ModelError::InvalidParameters(e.to_string()))
}

/// The nominal model: its plant parameters and its servos.
fn nominal(values: &Values) -> Result<Params, ModelError> {
    let v = vars();
    Ok(plant_io::with_servo(
        values.get(&v.nominal)?,
        &values.get(&v.servo)?,
    ))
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
        let ts = r.ts();
        if step / ts > control::MAX_SAMPLES_PER_STEP {
            return Err(ModelError::StepFailed(format!(
                "a step of {step} s would take {:.3e} controller samples of Ts = {ts} s, more than \
                 the {:.0e} allowed per step: use shorter steps",
                step / ts,
                control::MAX_SAMPLES_PER_STEP
            )));
        }
        let (before, tuned, samples) = (
            r.controller.memory(),
            Tunables::of(&r.controller),
            r.samples,
        );
        match r.advance(values, time - origin, time + step - origin) {
            Ok(()) => {
                r.origin = Some(origin);
                r.now = time + step - origin;
                // The sample due at the end is left to the next read
                // (`outputs_lazy_after_step`): the master usually sets fresh measurements first,
                // and then it is computed once, for them.
                Ok(())
            }
            Err(e) => {
                // A refused sample leaves `values` as they were (outputs are written last).
                r.samples = samples;
                r.pending = None;
                tuned.apply(&mut r.controller)?;
                r.restore(&before)?;
                Err(e)
            }
        }
    }

    fn outputs_lazy_after_step(&self) -> bool {
        true
    }

    fn save_internal(&self) -> Vec<u8> {
        save_optional(self.running.as_ref(), |r, bytes| {
            bytes.extend(r.samples.to_le_bytes());
            bytes.extend(r.origin.unwrap_or(f64::NAN).to_le_bytes());
            bytes.extend(r.now.to_le_bytes());
            // Serialising plain numbers and options into a Vec cannot fail.
            bytes.extend(serde_json::to_vec(&r.controller.memory()).unwrap_or_default());
        })
    }

    fn restore_internal(&mut self, values: &Values, bytes: &[u8]) -> Result<(), ModelError> {
        self.running = restore_optional("the controller part", bytes, |rest| {
            if rest.len() < 24 {
                return Err("is malformed".into());
            }
            let samples = u64::from_le_bytes(word(rest, 0));
            let origin = f64::from_le_bytes(word(rest, 1));
            let now = f64::from_le_bytes(word(rest, 2));
            if !now.is_finite() || now < 0.0 {
                return Err("holds an invalid time".into());
            }
            let memory: ControllerMemory =
                serde_json::from_slice(&rest[24..]).map_err(|e| format!("does not decode: {e}"))?;
            let mut controller = build(values)?;
            controller.restore_memory(&memory)?;
            Ok(Running {
                controller,
                samples,
                origin: origin.is_finite().then_some(origin),
                now,
                pending: None,
            })
        })?;
        Ok(())
    }
}

/// The registry entry of the `AerostatController` FMU.
pub const ENTRY: ModelEntry = ModelEntry::of::<ControllerModel>(|| &TABLE.info);
