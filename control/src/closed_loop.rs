//! The closed loop of Fig. 8: the plant with its faulty actuators and the controller sampled
//! every `Ts`.

use plant::{actuate, AccelNoise, Actuation, Aerostat, Command, Faults, NoiseState, Params, State};

use serde::{Deserialize, Serialize};

use crate::controller::{
    ControlOutput, Controller, ControllerMemory, ControllerSettings, KnownHealth, Measurement,
};
use crate::error::ControlError;

/// Most controller samples one [`ClosedLoop::advance`] may take (`dt / Ts`): about half a
/// minute of computation at the slowest (qp) rate measured here, 100 simulated minutes at the
/// default Ts; it keeps an absurd step (or a tiny Ts) from hanging the caller.
pub const MAX_SAMPLES_PER_STEP: f64 = 1e6;

/// What the controller is told of a fault set: its efficiency losses and stuck angles (the
/// thrust offsets it estimates, the angle offsets it measures).
pub fn known_health(faults: &Faults) -> [KnownHealth; plant::N_PROPELLERS] {
    std::array::from_fn(|i| KnownHealth {
        e: faults[i].e,
        stuck: faults[i].stuck.then_some(faults[i].mu_stuck),
    })
}

/// Everything a [`ClosedLoop`] remembers, to save and restore it (FMU states).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClosedLoopMemory {
    /// Plant state.
    pub state: State,
    /// Controller memory.
    pub controller: ControllerMemory,
    /// Simulated time, s.
    pub time: f64,
    /// Controller samples taken.
    pub samples: u64,
    /// The command being held.
    pub command: Command,
    /// The actuation of the last plant step.
    pub actuation: Actuation,
    /// The wind of the last plant step.
    pub wind: [f64; 3],
    /// The accelerometer noise generator and its current sample.
    pub noise: NoiseState,
    /// The servos' angles ([`Aerostat::servo_angles`]); `None` (memories saved before the
    /// servos existed) is the held command's angles, where an instantaneous servo is.
    #[serde(default)]
    pub servo: Option<[f64; 4]>,
}

/// Plant and controller; the controller samples at multiples of `Ts` and its command is held
/// in between (zero-order hold), whatever the communication step of [`ClosedLoop::advance`].
#[derive(Clone, Debug)]
pub struct ClosedLoop {
    plant: Aerostat,
    controller: Controller,
    time: f64,
    samples: u64,
    command: Command,
    actuation: Actuation,
    wind: [f64; 3],
    /// What the accelerometer reads now ([`Aerostat::measured_acceleration`] of `actuation`
    /// and `wind`), kept from the plant step that ended here: the sample and the outputs read
    /// it without evaluating the dynamics again.
    nu_dot: [f64; 4],
    /// The last controller output (boxed, as `fresh`: a step swaps the two pointers instead
    /// of moving the outputs).
    last: Box<Option<ControlOutput>>,
    /// The output of the sample taken by the current step, until the step succeeds.
    fresh: Box<Option<ControlOutput>>,
    /// The storage of the rollback snapshot of [`ClosedLoop::advance`], kept between steps.
    scratch: Option<Box<ClosedLoopMemory>>,
}

impl ClosedLoop {
    /// A closed loop starting at rest-or-moving `initial`, time 0, zero commands, with a
    /// perfect accelerometer.
    pub fn new(
        plant_params: Params,
        initial: State,
        settings: ControllerSettings,
    ) -> Result<Self, ControlError> {
        Self::with_noise(plant_params, initial, settings, AccelNoise::default())
    }

    /// [`ClosedLoop::new`] with accelerometer noise on the measured accelerations.
    pub fn with_noise(
        plant_params: Params,
        initial: State,
        settings: ControllerSettings,
        noise: AccelNoise,
    ) -> Result<Self, ControlError> {
        let plant = Aerostat::with_noise(plant_params, initial, noise)?;
        let controller = Controller::new(settings)?;
        let command = Command::default();
        let actuation = actuate(&command, &Faults::default(), plant.params());
        let nu_dot = plant.measured_acceleration(&actuation, &[0.0; 3]);
        Ok(Self {
            plant,
            controller,
            time: 0.0,
            samples: 0,
            command,
            actuation,
            wind: [0.0; 3],
            nu_dot,
            last: Box::new(None),
            fresh: Box::new(None),
            scratch: None,
        })
    }

    /// What the loop remembers (the last controller output is not part of it: it is
    /// recomputed by the next sample).
    pub fn memory(&self) -> ClosedLoopMemory {
        ClosedLoopMemory {
            state: *self.plant.state(),
            controller: self.controller.memory(),
            time: self.time,
            samples: self.samples,
            command: self.command,
            actuation: self.actuation,
            wind: self.wind,
            noise: *self.plant.noise_state(),
            servo: Some(self.plant.servo_angles()),
        }
    }

    /// Restores a memory taken from a loop with the same settings; refuses non-finite or
    /// inconsistent data and then changes nothing.
    pub fn restore_memory(&mut self, memory: &ClosedLoopMemory) -> Result<(), ControlError> {
        memory.state.validate()?;
        if !memory.time.is_finite() || memory.time < 0.0 {
            return Err(ControlError::Memory {
                field: "time",
                reason: "must be finite and non-negative",
            });
        }
        memory.noise.validate()?;
        if memory
            .servo
            .is_some_and(|s| s.iter().any(|x| !x.is_finite()))
        {
            return Err(ControlError::Memory {
                field: "servo",
                reason: "angles must be finite",
            });
        }
        // The controller checks its part before changing anything.
        self.controller.restore_memory(&memory.controller)?;
        self.restore_loop(memory);
        *self.last = None;
        Ok(())
    }

    /// Restores everything but the controller's memory and the last output.
    fn restore_loop(&mut self, memory: &ClosedLoopMemory) {
        self.plant.set_state(memory.state);
        // Checked by `restore_memory`, or taken from this loop.
        let _ = self.plant.set_noise_state(memory.noise);
        let _ = self
            .plant
            .set_servo_angles(memory.servo.unwrap_or(memory.command.mu));
        self.time = memory.time;
        self.samples = memory.samples;
        self.command = memory.command;
        self.actuation = memory.actuation;
        self.wind = memory.wind;
        self.nu_dot = self
            .plant
            .measured_acceleration(&self.actuation, &self.wind);
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The plant.
    pub fn plant(&self) -> &Aerostat {
        &self.plant
    }

    /// The controller (to change its mode, compensation or weights between steps).
    pub fn controller_mut(&mut self) -> &mut Controller {
        &mut self.controller
    }

    /// The controller.
    pub fn controller(&self) -> &Controller {
        &self.controller
    }

    /// The command being held.
    pub fn command(&self) -> &Command {
        &self.command
    }

    /// The actuation of the last plant step.
    pub fn actuation(&self) -> &Actuation {
        &self.actuation
    }

    /// The last controller output (`None` before the first sample).
    pub fn last_output(&self) -> Option<&ControlOutput> {
        (*self.last).as_ref()
    }

    /// What the sensors read now: state, body accelerations under the actuation of the last
    /// step (with the accelerometer's noise), measured propeller angles.
    pub fn measurement(&self) -> Measurement {
        Measurement {
            state: *self.plant.state(),
            nu_dot: self.nu_dot,
            mu: self.actuation.mu,
        }
    }

    /// Advance by `dt` (> 0) toward `setpoint` with `faults` and inertial `wind` held, the
    /// controller sampling at every multiple of `Ts` that the interval reaches (including its
    /// start). On error nothing has changed.
    pub fn advance(
        &mut self,
        setpoint: &[f64; 4],
        faults: &Faults,
        wind: &[f64; 3],
        dt: f64,
    ) -> Result<(), ControlError> {
        if !dt.is_finite() || dt <= 0.0 {
            return Err(ControlError::Step {
                dt,
                reason: "a step must be finite and positive",
            });
        }
        let ts = self.controller.settings().ts;
        if dt / ts > MAX_SAMPLES_PER_STEP {
            return Err(ControlError::Step {
                dt,
                reason:
                    "a step may hold at most 1e6 controller samples (dt / Ts): use shorter steps",
            });
        }
        for (i, f) in faults.iter().enumerate() {
            f.validate(i)?;
        }
        // A refusal part-way (a non-finite state after an absurd input, say) rolls the loop back
        // to this memory: no clone of the controller, whose allocator keeps its solver.
        let before = self.snapshot();
        *self.fresh = None;
        let known = known_health(faults);
        let outcome = match self.run(setpoint, &known, faults, wind, dt) {
            Ok(()) => {
                if self.fresh.is_some() {
                    std::mem::swap(&mut self.last, &mut self.fresh);
                }
                Ok(())
            }
            Err(e) => self
                .controller
                .restore_memory(&before.controller)
                .map(|()| self.restore_loop(&before))
                .and(Err(e)),
        };
        self.scratch = Some(before);
        outcome
    }

    /// [`ClosedLoop::memory`] in the storage of the last snapshot (no allocation per step).
    fn snapshot(&mut self) -> Box<ClosedLoopMemory> {
        let Some(mut m) = self.scratch.take() else {
            return Box::new(self.memory());
        };
        m.state = *self.plant.state();
        self.controller.memory_into(&mut m.controller);
        m.time = self.time;
        m.samples = self.samples;
        m.command = self.command;
        m.actuation = self.actuation;
        m.wind = self.wind;
        m.noise = *self.plant.noise_state();
        m.servo = Some(self.plant.servo_angles());
        m
    }

    /// The samples and plant steps of [`ClosedLoop::advance`]; the last controller output of
    /// the step, if it took a sample, is left in `fresh`.
    fn run(
        &mut self,
        setpoint: &[f64; 4],
        known: &[KnownHealth; plant::N_PROPELLERS],
        faults: &Faults,
        wind: &[f64; 3],
        dt: f64,
    ) -> Result<(), ControlError> {
        let ts = self.controller.settings().ts;
        let end = self.time + dt;
        // Sample instants closer than this to the current time count as now (round-off of
        // k * Ts against a sum of steps).
        let slack = 1e-9 * ts;
        loop {
            // Inputs set at a communication point act from that point on, so a sample due at
            // the end of this step is taken at the start of the next one.
            if self.time >= end - slack {
                break;
            }
            let next_sample = self.samples as f64 * ts;
            if next_sample <= self.time + slack {
                let m = self.measurement();
                let out = self.controller.step(setpoint, &m, known)?;
                self.command = out.command;
                *self.fresh = Some(out);
                self.samples += 1;
                continue;
            }
            // Snap to the sample grid when the step ends on it, so that one long step and many
            // short ones take identical plant sub-steps.
            let t_next = if next_sample <= end + slack {
                next_sample
            } else {
                end
            };
            (self.actuation, self.nu_dot) =
                self.plant
                    .step_measured(&self.command, faults, wind, t_next - self.time)?;
            self.wind = *wind;
            self.time = t_next;
        }
        Ok(())
    }
}
