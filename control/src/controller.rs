//! One controller step: observer (eq 18-21), PID (eq 22-23), compensation (eq 24) and
//! allocation (eq 25-26 or the Clarabel programme).

use serde::{Deserialize, Serialize};

use allocator::{Allocation, Allocator, AllocatorMemory, Health, Mode, Settings};
use plant::{Command, Params, State, N_PROPELLERS};

use crate::check::check_finite;
use crate::error::ControlError;
use crate::identification::excitation::{Excitation, ExcitationSettings};
use crate::identification::{
    Confidence, Estimate, IdentificationMemory, IdentificationSettings, Identifier,
    DEFAULT_ACCEL_NOISE,
};
use crate::observer::{Observer, ObserverSettings, ObserverUpdate};
use crate::pid::{body_force, Gains, Pid, YawMode};
use crate::reconfigure::{
    steady_demand, Inputs, Reconfiguration, ReconfigureSettings, ReconfigureState,
};

/// A demanded force the allocation misses by more than this (N, N m) counts as a shortfall for
/// the anti-windup; it is far above the allocator's solver tolerance (1e-6 of f_max) and far
/// below any force that moves the aerostat noticeably.
const SHORTFALL_TOL: f64 = 1e-3;

/// How the estimated faults are compensated.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum Compensation {
    /// No compensation: the allocator realises `U` with a fault-free actuator model.
    None,
    /// Eq (24): the estimated fault force `D` is taken off the demand, `F_des = U - D`, and the
    /// allocator assumes fault-free propellers.
    ///
    /// The paper writes `F_T = U + D`; with `D` defined as actual minus nominal force (eq 16,
    /// 21), the propellers then add `D` once more and produce `U + 2 D`. Cancelling the fault
    /// needs `F_des = U - D`, which is what this mode does.
    #[default]
    Force,
    /// The known faults are corrected at each propeller: the allocator is given the estimated
    /// thrust offsets, the measured angle offsets, the known efficiency losses and stuck
    /// angles, and realises `F_des = U` with them (the `Qp` allocator also shrinks each thrust
    /// cone to what the faulty propeller can still deliver).
    Actuator,
}

/// Where the controller's fault knowledge comes from.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum FaultKnowledge {
    /// Told: the efficiency losses and stuck angles come from outside ([`KnownHealth`], a fault
    /// detection and isolation result or a schedule) and the paper's observer (eq 18-21)
    /// estimates the thrust offsets. The paper's controller.
    #[default]
    Told,
    /// Estimated: nothing is told; the fault identifier ([`Identifier`]) estimates the thrust
    /// offsets, efficiency losses, stuck angles and the wind from the measurements and the
    /// commands, and with `qp` the allocator excites what it cannot see
    /// ([`ControllerSettings::excitation`]).
    Estimated,
}

/// What the controller is told of the faults besides what it estimates: efficiency loss and
/// stuck angle of each propeller (a fault detection and isolation result, or a fault schedule).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct KnownHealth {
    /// Efficiency loss e in [0, 1].
    pub e: f64,
    /// `Some(mu_stuck)` when the propeller's vectoring angle is stuck, rad.
    pub stuck: Option<f64>,
}

/// Everything the controller measures at a sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// Position, yaw and body velocities (the plant's `x ... r`).
    pub state: State,
    /// Body accelerations `udot vdot wdot rdot` (the measured `Xdot_r` of eq 14).
    pub nu_dot: [f64; 4],
    /// Measured propeller angles `mu[i]`, rad.
    pub mu: [f64; 4],
}

/// Controller settings. Defaults: the paper's gains (section 4.2.3), P = 0.1, f_max = 20 N,
/// pseudo-inverse allocation, force compensation, fixed yaw, `Ts` = 0.01 s (the paper's
/// communication step).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerSettings {
    /// The nominal plant model used by the observer and by eq (23) (mass matrix, T, f_max).
    pub nominal: Params,
    /// PID gains of eq (22).
    pub gains: Gains,
    /// Observer gains and singular-value threshold.
    pub observer: ObserverSettings,
    /// Allocation mode.
    pub allocator: Mode,
    /// Fault compensation.
    pub compensation: Compensation,
    /// Allocation axis weights W `[Fx Fy Fz Mpsi]`.
    pub weights: [f64; 4],
    /// Sample period Ts, s.
    pub ts: f64,
    /// Yaw command mode.
    pub yaw: YawMode,
    /// Where the fault knowledge comes from.
    pub fault_knowledge: FaultKnowledge,
    /// Accelerometer noise the identifier assumes (its measurement noise), m/s^2, > 0; a
    /// weighting of each sample against the faults' drift, keep it at or above the actual
    /// noise. Used with [`FaultKnowledge::Estimated`].
    pub accel_noise: f64,
    /// The null-space excitation of the identifier with `qp` ([`FaultKnowledge::Estimated`]);
    /// its `budget` (N per propeller, 0 turns it off) bounds what it may change of any
    /// propeller's force.
    pub excitation: ExcitationSettings,
    /// The heading rule and stalemate detection of [`YawMode::Reconfigure`].
    pub reconfigure: ReconfigureSettings,
    /// Samples between issuing a command and the measurement that shows its effect, beyond
    /// the one period it is held: 0 when the plant applies each command at once (the closed
    /// loop, a Gauss-Seidel master); 1 under a Jacobi master (Ecos, `fmpy.ssp`), whose plant
    /// applies the command of the previous macro step. The observer, the identifier and the
    /// measured angle offsets pair each measurement with the command that acted. At most
    /// [`MAX_COMMAND_DELAY`].
    #[serde(default)]
    pub command_delay: usize,
    /// Weight of `qp`'s penalty on angle change (`allocator::SettingsBuilder::turn_weight`),
    /// at least 0, default 0 (off). The rate limit itself comes from the nominal model's
    /// servos: `qp` turns no propeller by more than `nominal.mu_rate_max * ts` per sample.
    #[serde(default)]
    pub turn_weight: f64,
}

/// Largest [`ControllerSettings::command_delay`], samples.
pub const MAX_COMMAND_DELAY: usize = 8;

impl Default for ControllerSettings {
    fn default() -> Self {
        Self {
            nominal: Params::default(),
            gains: Gains::default(),
            observer: ObserverSettings::default(),
            allocator: Mode::Pinv,
            compensation: Compensation::Force,
            weights: [1.0; 4],
            ts: 0.01,
            yaw: YawMode::Fixed,
            fault_knowledge: FaultKnowledge::Told,
            accel_noise: DEFAULT_ACCEL_NOISE,
            excitation: ExcitationSettings::default(),
            reconfigure: ReconfigureSettings::default(),
            command_delay: 0,
            turn_weight: 0.0,
        }
    }
}

impl ControllerSettings {
    /// Checks every setting, naming the first bad one.
    pub fn validate(&self) -> Result<(), ControlError> {
        self.nominal.validate()?;
        self.gains.validate()?;
        self.observer.validate()?;
        self.reconfigure.validate()?;
        if !self.ts.is_finite() || self.ts <= 0.0 {
            return Err(ControlError::Setting {
                field: "Ts",
                value: self.ts,
                reason: "the sample period must be finite and positive",
            });
        }
        if self.command_delay > MAX_COMMAND_DELAY {
            return Err(ControlError::Setting {
                field: "command_delay",
                value: self.command_delay as f64,
                reason: "the command delay is at most 8 samples",
            });
        }
        if self.fault_knowledge == FaultKnowledge::Estimated {
            self.identification_settings().validate()?;
            self.excitation.validate()?;
        }
        Ok(())
    }

    /// The identifier's settings: its defaults with this nominal model, sample period and
    /// assumed accelerometer noise; the change detector's memory is at least one sample.
    pub fn identification_settings(&self) -> IdentificationSettings {
        let defaults = IdentificationSettings::default();
        IdentificationSettings {
            nominal: self.nominal.clone(),
            ts: self.ts,
            accel_noise: self.accel_noise,
            change_window: defaults.change_window.max(self.ts),
            ..defaults
        }
    }

    /// The allocation weights in force: [`ControllerSettings::weights`], with the yaw
    /// moment's multiplied by the reconfiguration's `yaw_priority` under
    /// [`YawMode::Reconfigure`].
    pub fn allocation_weights(&self) -> [f64; 4] {
        let mut w = self.weights;
        if self.yaw == YawMode::Reconfigure {
            w[3] *= self.reconfigure.yaw_priority;
        }
        w
    }

    fn allocator_settings(&self) -> Result<Settings, ControlError> {
        Ok(Settings::builder(4, N_PROPELLERS)
            .weights(&self.allocation_weights())
            .f_max(&[self.nominal.f_max; N_PROPELLERS])
            .max_turn(self.nominal.mu_rate_max * self.ts)
            .turn_weight(self.turn_weight)
            .build()?)
    }
}

/// Everything a [`Controller`] remembers between steps, to save and restore it (FMU states):
/// with the same settings, restoring a memory and stepping replays bit for bit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControllerMemory {
    /// Observer estimate.
    pub observer: Observer,
    /// PID integrators and bearing.
    pub pid: Pid,
    /// The command held since the last sample (`None` before the first).
    pub last_command: Option<Command>,
    /// Commands issued and not yet acting, oldest first (at most
    /// [`ControllerSettings::command_delay`]).
    #[serde(default)]
    pub pending: Vec<Command>,
    /// Demanded minus achieved force of the last allocation, inertial axes.
    pub last_shortfall: [f64; 4],
    /// The allocator's memory (previous forces and angles).
    pub allocator: AllocatorMemory,
    /// The fault identifier's memory ([`FaultKnowledge::Estimated`] only).
    pub identification: Option<IdentificationMemory>,
    /// The excitation's plan.
    pub excitation: Excitation,
    /// Samples taken (the excitation's clock).
    pub samples: u64,
    /// The decisions of [`YawMode::Reconfigure`] (default for other modes).
    #[serde(default)]
    pub reconfigure: ReconfigureState,
    /// Where the controller's servo model puts each vectoring servo at the last sample
    /// ([`Controller::step`]); `None` before the first sample (and in memories saved before
    /// the servo model existed).
    #[serde(default)]
    pub servo_hat: Option<[f64; 4]>,
}

/// The result of one controller step.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlOutput {
    /// Propeller commands `f_cmd[i]`, `mu_cmd[i]` for the next sample period.
    pub command: Command,
    /// Thrust-offset estimate `d_hat` after this sample's update (eq 20), N.
    pub d_hat: [f64; 4],
    /// Measured angle offsets: measured angle minus where the servo model puts the servo after
    /// the command that acted (the command itself with instantaneous servos), wrapped, rad.
    pub dmu: [f64; 4],
    /// Estimated fault force `D` (eq 21) of the last command, N and N m.
    pub D: [f64; 4],
    /// PID force `U` (eq 23).
    pub U: [f64; 4],
    /// Demanded force handed to the allocator (eq 24).
    pub F_des: [f64; 4],
    /// The allocator's result.
    pub allocation: Allocation,
    /// The observer update of this sample (`None` at the first sample, when no command of
    /// this controller has acted yet, and with [`FaultKnowledge::Estimated`]).
    pub observer: Option<ObserverUpdate>,
    /// What the controller takes the faults to be after this sample, with its confidence:
    /// with [`FaultKnowledge::Estimated`] the identifier's estimate (its prior at the first
    /// sample); with [`FaultKnowledge::Told`] the told losses and stuck angles (standard
    /// deviation 0), the observer's offsets and no wind, whose standard deviations are the
    /// identifier's priors (nothing is estimated of them).
    pub estimate: Estimate,
    /// How many Clarabel solvers the allocator has built so far
    /// ([`Allocator::solver_builds`]).
    pub solver_builds: u64,
    /// The yaw the PID tracked this sample, rad (`psi_c`, the bearing, or the reconfigured
    /// heading).
    pub psi_cmd: f64,
    /// With [`YawMode::Reconfigure`]: the margin of the steady demand at the commanded heading
    /// (`crate::reconfigure`; above 1 the propellers can hold the aerostat at rest there);
    /// `None` in the other modes, which do not compute it.
    pub attainable_margin: Option<f64>,
    /// The heading rule is engaged (the yaw setpoint is given up) or a stalemate is latched.
    pub reconfigured: bool,
    /// A stalemate is latched: the demand was unattainable and the aerostat did not close on
    /// its target for the stalemate time.
    pub stalemate: bool,
}

/// The fault-tolerant tracking controller: observer, PID and allocator with their states.
#[derive(Clone, Debug)]
pub struct Controller {
    settings: ControllerSettings,
    allocator: Allocator,
    observer: Observer,
    pid: Pid,
    /// The command that acted during the last sample period (`None` before the first).
    last_command: Option<Command>,
    /// Issued commands not yet acting ([`ControllerSettings::command_delay`]), oldest first.
    pending: Vec<Command>,
    /// Demanded minus achieved force of the last allocation, in inertial axes.
    last_shortfall: [f64; 4],
    /// The fault identifier ([`FaultKnowledge::Estimated`] only).
    identifier: Option<Identifier>,
    excitation: Excitation,
    samples: u64,
    /// The attainable-set machinery ([`YawMode::Reconfigure`] only).
    reconfiguration: Option<Reconfiguration>,
    reconfigure: ReconfigureState,
    /// The servo model's angles at the last sample (`None` before the first).
    servo_hat: Option<[f64; 4]>,
}

impl Controller {
    /// Builds a controller; refuses invalid settings.
    pub fn new(settings: ControllerSettings) -> Result<Self, ControlError> {
        settings.validate()?;
        let t = settings.nominal.allocation_matrix();
        let rows: Vec<Vec<f64>> = t.iter().map(|r| r.to_vec()).collect();
        let allocator = Allocator::new(&rows, settings.allocator_settings()?)?;
        let identifier = match settings.fault_knowledge {
            FaultKnowledge::Told => None,
            FaultKnowledge::Estimated => Some(Identifier::new(settings.identification_settings())?),
        };
        let reconfiguration = match settings.yaw {
            YawMode::Reconfigure => Some(Reconfiguration::new(&settings.nominal)?),
            _ => None,
        };
        Ok(Self {
            reconfiguration,
            reconfigure: ReconfigureState::default(),
            settings,
            allocator,
            observer: Observer::default(),
            pid: Pid::default(),
            last_command: None,
            pending: Vec::new(),
            last_shortfall: [0.0; 4],
            identifier,
            excitation: Excitation::default(),
            samples: 0,
            servo_hat: None,
        })
    }

    /// The settings in force.
    pub fn settings(&self) -> &ControllerSettings {
        &self.settings
    }

    /// The observer state.
    pub fn observer(&self) -> &Observer {
        &self.observer
    }

    /// The PID state.
    pub fn pid(&self) -> &Pid {
        &self.pid
    }

    /// Switch the allocation mode between steps (the FMU parameter `allocator` is tunable).
    pub fn set_mode(&mut self, mode: Mode) {
        self.settings.allocator = mode;
    }

    /// Change the compensation between steps.
    pub fn set_compensation(&mut self, compensation: Compensation) {
        self.settings.compensation = compensation;
    }

    /// Change the allocation weights between steps (refused, changing nothing, if they are
    /// not valid allocation weights).
    pub fn set_weights(&mut self, weights: [f64; 4]) -> Result<(), ControlError> {
        let old = std::mem::replace(&mut self.settings.weights, weights);
        if let Err(e) = self
            .allocator
            .set_weights(&self.settings.allocation_weights())
        {
            self.settings.weights = old;
            return Err(e.into());
        }
        Ok(())
    }

    /// Change the PID gains between steps, keeping the integrators (refused, changing nothing,
    /// if a gain is negative or not finite).
    pub fn set_gains(&mut self, gains: Gains) -> Result<(), ControlError> {
        gains.validate()?;
        self.settings.gains = gains;
        Ok(())
    }

    /// How many times the allocator has built a Clarabel solver (once at its first solver
    /// call, then only when the constraint structure changes).
    pub fn solver_builds(&self) -> u64 {
        self.allocator.solver_builds()
    }

    /// What the controller remembers between steps.
    pub fn memory(&self) -> ControllerMemory {
        ControllerMemory {
            observer: self.observer,
            pid: self.pid,
            last_command: self.last_command,
            pending: self.pending.clone(),
            last_shortfall: self.last_shortfall,
            allocator: self.allocator.memory(),
            identification: self.identifier.as_ref().map(Identifier::memory),
            excitation: self.excitation,
            samples: self.samples,
            reconfigure: self.reconfigure,
            servo_hat: self.servo_hat,
        }
    }

    /// [`Controller::memory`] into `out`, reusing its storage (no allocation once `out` has
    /// held a memory of this controller): for a caller that snapshots every sample.
    pub fn memory_into(&self, out: &mut ControllerMemory) {
        out.observer = self.observer;
        out.pid = self.pid;
        out.last_command = self.last_command;
        out.pending.clone_from(&self.pending);
        out.last_shortfall = self.last_shortfall;
        self.allocator.memory_into(&mut out.allocator);
        out.identification = self.identifier.as_ref().map(Identifier::memory);
        out.excitation = self.excitation;
        out.samples = self.samples;
        out.reconfigure = self.reconfigure;
        out.servo_hat = self.servo_hat;
    }

    /// Restores a memory taken from a controller with the same settings; refuses (and changes
    /// nothing) if it does not fit this controller's allocator or holds non-finite numbers.
    pub fn restore_memory(&mut self, memory: &ControllerMemory) -> Result<(), ControlError> {
        let mut numbers: Vec<f64> = memory.observer.d_hat.to_vec();
        numbers.extend(memory.pid.integral);
        numbers.extend(memory.pid.last_bearing);
        numbers.extend(memory.last_shortfall);
        let r = &memory.reconfigure;
        numbers.extend(r.psi_cmd);
        numbers.extend(r.demand);
        numbers.extend(r.target);
        numbers.extend([r.closing, r.distance, r.stalled_for]);
        numbers.extend(memory.servo_hat.iter().flatten());
        for c in memory.last_command.iter().chain(&memory.pending) {
            numbers.extend(c.f);
            numbers.extend(c.mu);
        }
        if memory.pending.len() > self.settings.command_delay {
            return Err(ControlError::Memory {
                field: "pending",
                reason: "holds more commands than the command delay",
            });
        }
        if !numbers.iter().all(|x| x.is_finite()) {
            return Err(ControlError::Memory {
                field: "controller",
                reason: "holds a number that is not finite",
            });
        }
        let identifier = match (&self.identifier, &memory.identification) {
            (None, None) => None,
            (Some(id), Some(m)) => {
                let mut id = id.clone();
                id.restore_memory(m)?;
                Some(id)
            }
            _ => {
                return Err(ControlError::Memory {
                    field: "identification",
                    reason: "does not match the controller's fault knowledge",
                })
            }
        };
        self.allocator.restore_memory(&memory.allocator)?;
        self.observer = memory.observer;
        self.pid = memory.pid;
        self.last_command = memory.last_command;
        self.pending.clone_from(&memory.pending);
        self.last_shortfall = memory.last_shortfall;
        self.identifier = identifier;
        self.excitation = memory.excitation;
        self.samples = memory.samples;
        self.reconfigure = memory.reconfigure;
        self.servo_hat = memory.servo_hat;
        Ok(())
    }

    /// Back to the state after [`Controller::new`].
    pub fn reset(&mut self) {
        self.allocator.reset();
        self.observer.reset();
        self.pid = Pid::default();
        self.last_command = None;
        self.pending.clear();
        self.last_shortfall = [0.0; 4];
        if let Some(id) = &mut self.identifier {
            id.reset();
        }
        self.excitation = Excitation::default();
        self.samples = 0;
        self.reconfigure = ReconfigureState::default();
        self.servo_hat = None;
        if let Some(r) = &mut self.reconfiguration {
            r.reset();
        }
    }

    /// One sample: update the observer (told) or the identifier (estimated) with the
    /// measurement, the effect of the command held since the last sample; run the PID toward
    /// `setpoint = [x_c y_c z_c psi_c]`, compensate, allocate, and with the identifier and `qp`
    /// add the null-space excitation. `known` is read only when the fault knowledge is told.
    /// Refuses non-finite or out-of-range inputs without changing any state.
    pub fn step(
        &mut self,
        setpoint: &[f64; 4],
        measurement: &Measurement,
        known: &[KnownHealth; N_PROPELLERS],
    ) -> Result<ControlOutput, ControlError> {
        check_measurement(setpoint, measurement)?;
        // Work on copies so that a refusal leaves the controller unchanged.
        let mut observer = self.observer;
        let mut pid = self.pid;
        let mut identifier = self.identifier.clone();
        let (servo_hat, applied) = self.applied_command(measurement);
        let applied = applied.as_ref();
        let (seen, believed, estimate) = match &mut identifier {
            None => {
                let e = check_known(known)?;
                let seen = self.observe(&mut observer, measurement, applied, &e);
                let believed = Believed::told(known, &observer.d_hat);
                (seen, believed, None)
            }
            Some(id) => self.identify(id, measurement, applied)?,
        };
        let mut reconfigure = self.reconfigure;
        let (yaw, decision) =
            self.decide_heading(&mut reconfigure, &mut pid, setpoint, measurement, &believed)?;
        let hold = decision.as_ref().map(|d| (d.hold_integrators, d.near));
        let U = self.track(&mut pid, setpoint, yaw, hold, measurement);
        let U_w = self.wind_feed_forward(&U, &believed, measurement);
        if decision.is_some() {
            self.feed_heading_demand(&mut reconfigure, &U_w, measurement.state.eta[3]);
        }
        let (F_des, health) = self.compensate(&U_w, &seen, &believed);
        let allocation = self
            .allocator
            .allocate(self.settings.allocator, &F_des, &health)?;
        let mut command = Command {
            f: std::array::from_fn(|i| allocation.f_cmd[i]),
            mu: std::array::from_fn(|i| allocation.mu_cmd[i]),
        };
        let mut excitation = self.excitation;
        if let (Some(id), Some(est)) = (&identifier, &estimate) {
            if self.settings.allocator == Mode::Qp && self.settings.excitation.budget > 0.0 {
                let t = self.samples as f64 * self.settings.ts;
                command = excite(
                    id,
                    &self.settings.excitation,
                    &mut excitation,
                    t,
                    est,
                    &seen.dmu,
                    &command,
                );
                self.limit_excited_turns(&mut command);
            }
        }
        let estimate = match (&identifier, estimate) {
            (_, Some(est)) => est,
            (Some(id), None) => id.estimate(),
            (None, _) => self.told_estimate(&believed, &measurement.mu),
        };
        self.observer = observer;
        self.pid = pid;
        self.identifier = identifier;
        self.excitation = excitation;
        self.reconfigure = reconfigure;
        self.servo_hat = Some(servo_hat);
        self.samples += 1;
        self.issue(command);
        self.last_shortfall = shortfall(&F_des, &allocation.achieved, measurement.state.eta[3]);
        Ok(ControlOutput {
            command,
            d_hat: believed.df,
            dmu: seen.dmu,
            D: seen.D,
            U,
            F_des,
            allocation,
            observer: seen.update,
            estimate,
            solver_builds: self.allocator.solver_builds(),
            psi_cmd: yaw,
            attainable_margin: decision.as_ref().map(|d| d.margin),
            reconfigured: decision.as_ref().is_some_and(|d| d.engaged || d.stalemate),
            stalemate: decision.as_ref().is_some_and(|d| d.stalemate),
        })
    }

    /// The yaw the PID tracks this sample. With [`YawMode::Reconfigure`] the heading rule's
    /// decision for the steady demand of `crate::reconfigure` (weight minus buoyancy, the
    /// believed wind's drag, the PID's integral force); `None` in the other modes.
    fn decide_heading(
        &mut self,
        state: &mut ReconfigureState,
        pid: &mut Pid,
        setpoint: &[f64; 4],
        m: &Measurement,
        believed: &Believed,
    ) -> Result<(f64, Option<crate::reconfigure::Reconfigured>), ControlError> {
        let Some(r) = &mut self.reconfiguration else {
            let yaw = pid.yaw_command(self.settings.yaw, setpoint, &m.state.eta);
            return Ok((yaw, None));
        };
        let s = &self.settings;
        let mass = s.nominal.mass_diag();
        let integral: [f64; 4] = std::array::from_fn(|j| {
            if j < 3 {
                mass[j] * s.gains.ki[j] * pid.integral[j]
            } else {
                0.0
            }
        });
        let steady = steady_demand(&s.nominal, &believed.wind, &integral);
        let health = believed.health(&[0.0; 4]);
        let inputs = Inputs {
            setpoint,
            eta: &m.state.eta,
            steady,
            health: &health,
            ts: s.ts,
        };
        let d = r.update(&s.reconfigure, state, &inputs)?;
        Ok((d.psi_cmd, Some(d)))
    }

    /// Folds the PID's force after the wind feed-forward (body axes at heading `psi`) into
    /// the heading demand's filter.
    fn feed_heading_demand(&self, state: &mut ReconfigureState, U_w: &[f64; 4], psi: f64) {
        let w = to_inertial(U_w, psi);
        let inertial = [w[0], w[1], w[2]];
        Reconfiguration::feed(
            &self.settings.reconfigure,
            state,
            &inertial,
            self.settings.ts,
        );
    }

    /// The servo model's angles now, and the command that acted during the last sample period
    /// as the servos applied it: its thrusts, at the angles the servo model
    /// ([`plant::Servo`] of the nominal model's `mu_rate_max` and `servo_tau`) puts the
    /// servos at after following it for `Ts` from where they were. With instantaneous servos
    /// that is the command itself. Before the first sample the model starts at the measured
    /// angles; `None` before the first command.
    fn applied_command(&self, m: &Measurement) -> ([f64; 4], Option<Command>) {
        let servo = self.settings.nominal.servo();
        let Some(last) = self.last_command else {
            return (m.mu, None);
        };
        if servo.is_instantaneous() {
            return (last.mu.map(plant::wrap_angle), Some(last));
        }
        let from = self.servo_hat.unwrap_or(m.mu);
        let ts = self.settings.ts;
        let mu = std::array::from_fn(|i| servo.angle(from[i], plant::wrap_angle(last.mu[i]), ts));
        (mu, Some(Command { f: last.f, mu }))
    }

    /// The servos' rate limit on a command the excitation changed after the allocation: each
    /// angle within `nominal.mu_rate_max * Ts` of the last command issued (the allocator
    /// bounds its own angles against its previous ones, which the excitation moved).
    fn limit_excited_turns(&self, command: &mut Command) {
        let max_turn = self.settings.nominal.mu_rate_max * self.settings.ts;
        let issued = self.pending.last().or(self.last_command.as_ref());
        let Some(prev) = issued.filter(|_| max_turn < std::f64::consts::PI) else {
            return;
        };
        for i in 0..N_PROPELLERS {
            let prev_mu = plant::wrap_angle(prev.mu[i]);
            command.mu[i] = allocator::limit_turn(command.mu[i], prev_mu, max_turn).0;
        }
    }

    /// Hands `command` to the plant: it acts from the next sample on, or after
    /// `command_delay` further samples (until then it waits in `pending`).
    fn issue(&mut self, command: Command) {
        if self.settings.command_delay == 0 {
            self.last_command = Some(command);
            return;
        }
        self.pending.push(command);
        if self.pending.len() > self.settings.command_delay {
            self.last_command = Some(self.pending.remove(0));
        }
    }

    /// The told faults in the identifier's terms (see [`ControlOutput::estimate`]).
    fn told_estimate(&self, believed: &Believed, mu: &[f64; 4]) -> Estimate {
        let prior = self.settings.identification_settings();
        let f_max = self.settings.nominal.f_max;
        let last = self.last_command.unwrap_or_default();
        Estimate {
            df_hat: believed.df,
            e_hat: believed.e,
            stuck_hat: believed.stuck.map(|s| s.is_some()),
            mu_stuck_hat: std::array::from_fn(|i| believed.stuck[i].unwrap_or(mu[i])),
            wind_hat: [0.0; 3],
            thrust_hat: std::array::from_fn(|i| {
                (1.0 - believed.e[i]) * (last.f[i].clamp(0.0, f_max) + believed.df[i]).max(0.0)
            }),
            confidence: Confidence {
                df_std: [prior.prior_df; 4],
                e_std: [0.0; 4],
                wind_std: [prior.prior_wind, prior.prior_wind, prior.prior_wind_z],
                stuck_evidence: [0.0; 4],
            },
            change: false,
            nis: 0.0,
        }
    }

    /// The identifier's update with the effect of the last command: what it makes of each
    /// propeller, the measured angle offsets and the fault force of the last command with the
    /// estimates (eq 21 with `df_hat` and `e_hat`); nothing before the first command.
    fn identify(
        &self,
        id: &mut Identifier,
        m: &Measurement,
        last: Option<&Command>,
    ) -> Result<(Observation, Believed, Option<Estimate>), ControlError> {
        let Some(last) = last else {
            return Ok((Observation::default(), Believed::default(), None));
        };
        let est = id.update(m, last)?;
        let believed = Believed::estimated(&est);
        let dmu =
            std::array::from_fn(|i| plant::wrap_angle(m.mu[i] - plant::wrap_angle(last.mu[i])));
        let offsets = Observer { d_hat: est.df_hat };
        let D = offsets.fault_force(&self.settings.nominal, last, &m.mu, &believed.e);
        let seen = Observation {
            update: None,
            dmu,
            D,
        };
        Ok((seen, believed, Some(est)))
    }

    /// Eq (18)-(21): the observer update with the effect of the last command, the measured
    /// angle offsets and the estimated fault force (nothing before the first command).
    fn observe(
        &self,
        observer: &mut Observer,
        m: &Measurement,
        last: Option<&Command>,
        e: &[f64; 4],
    ) -> Observation {
        let s = &self.settings;
        let Some(last) = last else {
            return Observation::default();
        };
        // One sine and cosine of each measured angle serve the update and the fault force.
        let units = m.mu.map(plant::unit_forces);
        let update = observer.update_with_units(
            &s.observer,
            &s.nominal,
            s.ts,
            &m.state,
            &m.nu_dot,
            last,
            &units,
            e,
        );
        let dmu =
            std::array::from_fn(|i| plant::wrap_angle(m.mu[i] - plant::wrap_angle(last.mu[i])));
        let D = observer.fault_force_with_units(&s.nominal, last, &m.mu, &units, e);
        Observation {
            update: Some(update),
            dmu,
            D,
        }
    }

    /// Eq (22)-(23): the PID force in body axes toward `setpoint`, integrating only the axes
    /// whose last demand the allocation did not miss in the direction the integrator pushes
    /// (conditional-integration anti-windup).
    ///
    /// With [`YawMode::Reconfigure`], `hold = Some((unattainable, near))`: a position
    /// integrator that would grow is frozen while the steady demand is unattainable at the
    /// commanded heading (the integrators never ask for a steady force the propellers cannot
    /// give), and within the arrival radius of the target (`near`) the position integrators
    /// ignore the allocation's shortfall (the integral zone: a steady force larger than what
    /// the allocation meets at this heading must still be learnt, or the heading rule never
    /// sees it).
    fn track(
        &self,
        pid: &mut Pid,
        setpoint: &[f64; 4],
        yaw: f64,
        hold: Option<(bool, bool)>,
        m: &Measurement,
    ) -> [f64; 4] {
        let (unattainable, near) = hold.unwrap_or((false, false));
        let s = &self.settings;
        let eta = &m.state.eta;
        let eta_dot = plant::dynamics::kinematics(eta, &m.state.nu);
        let mut target = *setpoint;
        target[3] = yaw;
        let integrate: [bool; 4] = std::array::from_fn(|j| {
            let e = if j == 3 {
                plant::wrap_angle(target[3] - eta[3])
            } else {
                target[j] - eta[j]
            };
            let short = self.last_shortfall[j];
            let position = j < 3;
            let grows = position && e * pid.integral[j] >= 0.0;
            let missed = short.abs() > SHORTFALL_TOL && short * e > 0.0;
            let zone = position && near;
            !(missed && !zone || unattainable && grows)
        });
        let a = pid.acceleration(&s.gains, &target, eta, &eta_dot, s.ts, integrate);
        body_force(&s.nominal.mass_diag(), eta[3], &a)
    }

    /// With an estimated wind, the drag the wind adds, `F_A(X, psi, w_hat) - F_A(X, psi, 0)`,
    /// taken off the PID's force (the PID of eq 23 assumes still air): a steady wind then
    /// leaves no proportional offset. Told, the wind is 0 and `U` passes unchanged.
    fn wind_feed_forward(&self, U: &[f64; 4], believed: &Believed, m: &Measurement) -> [f64; 4] {
        if believed.wind == [0.0; 3] {
            return *U;
        }
        let nominal = &self.settings.nominal;
        let (psi, nu) = (m.state.eta[3], &m.state.nu);
        let with = plant::dynamics::aerodynamic(nominal, psi, nu, &believed.wind);
        let still = plant::dynamics::aerodynamic(nominal, psi, nu, &[0.0; 3]);
        std::array::from_fn(|j| U[j] + still[j] - with[j])
    }

    /// Eq (24) and its alternatives: the demand handed to the allocator and the propeller
    /// health it allocates with, from the PID's force after the wind feed-forward.
    fn compensate(
        &self,
        U: &[f64; 4],
        seen: &Observation,
        believed: &Believed,
    ) -> ([f64; 4], [Health; N_PROPELLERS]) {
        let U = *U;
        match self.settings.compensation {
            Compensation::None => (U, [Health::default(); N_PROPELLERS]),
            Compensation::Force => (
                std::array::from_fn(|j| U[j] - seen.D[j]),
                [Health::default(); N_PROPELLERS],
            ),
            Compensation::Actuator => (U, believed.health(&seen.dmu)),
        }
    }
}

/// What the observer (or the identifier) saw at one sample.
#[derive(Clone, Copy, Debug, Default)]
struct Observation {
    /// The observer update (`None` before the first command has acted).
    update: Option<ObserverUpdate>,
    /// Measured angle offsets, rad.
    dmu: [f64; 4],
    /// Estimated fault force of the last command (eq 21).
    D: [f64; 4],
}

/// Refuses a non-finite setpoint or measurement.
fn check_measurement(setpoint: &[f64; 4], m: &Measurement) -> Result<(), ControlError> {
    check_finite("setpoint", setpoint)?;
    check_finite("eta", &m.state.eta)?;
    check_finite("nu", &m.state.nu)?;
    check_finite("nu_dot", &m.nu_dot)?;
    Ok(check_finite("mu", &m.mu)?)
}

/// Refuses non-finite fault reports and efficiency losses outside [0, 1]; returns the losses.
fn check_known(known: &[KnownHealth; N_PROPELLERS]) -> Result<[f64; 4], ControlError> {
    let e: [f64; 4] = std::array::from_fn(|i| known[i].e);
    check_finite("known.e", &e)?;
    if let Some(i) = e.iter().position(|e| !(0.0..=1.0).contains(e)) {
        return Err(ControlError::InputRange {
            field: "known.e",
            index: i + 1,
            value: e[i],
            reason: "an efficiency loss must lie in [0, 1]",
        });
    }
    let stuck: Vec<f64> = known.iter().filter_map(|k| k.stuck).collect();
    check_finite("known.mu_stuck", &stuck)?;
    Ok(e)
}

/// What the controller takes each propeller's faults to be: told (losses and stuck angles
/// from outside, offsets from the observer) or estimated (everything from the identifier).
#[derive(Clone, Copy, Debug, Default)]
struct Believed {
    df: [f64; 4],
    e: [f64; 4],
    stuck: [Option<f64>; 4],
    /// The wind, inertial, m/s (0 when told: nothing is known of it).
    wind: [f64; 3],
}

impl Believed {
    fn told(known: &[KnownHealth; N_PROPELLERS], d_hat: &[f64; 4]) -> Self {
        Self {
            df: *d_hat,
            e: known.map(|k| k.e),
            stuck: known.map(|k| k.stuck),
            wind: [0.0; 3],
        }
    }

    /// The allocator's health records of these faults, with the measured angle offsets `dmu`
    /// (none for a stuck propeller: its angle is the stuck one).
    fn health(&self, dmu: &[f64; 4]) -> [Health; N_PROPELLERS] {
        std::array::from_fn(|i| Health {
            e: self.e[i],
            df: self.df[i],
            dmu: if self.stuck[i].is_some() { 0.0 } else { dmu[i] },
            stuck: self.stuck[i],
        })
    }

    fn estimated(est: &Estimate) -> Self {
        Self {
            df: est.df_hat,
            e: est.e_hat,
            stuck: std::array::from_fn(|i| est.stuck_hat[i].then_some(est.mu_stuck_hat[i])),
            wind: est.wind_hat,
        }
    }
}

/// Adds the identifier's null-space excitation to `command`: each propeller's intended actual
/// force from the command and the identified faults (offset, loss, the measured angle offset
/// `dmu`, the stuck angle), plus the probe's `dy` (`T dy = 0`: the net force does not change),
/// back to commands by eq (26) and the same faults; a propeller believed off gets the
/// probe's non-negative thrust modulation instead, one flagged stuck its angle dither.
fn excite(
    id: &Identifier,
    settings: &ExcitationSettings,
    state: &mut Excitation,
    t: f64,
    est: &Estimate,
    dmu: &[f64; 4],
    command: &Command,
) -> Command {
    let f_max = id.settings().nominal.f_max;
    let g: [f64; 4] = std::array::from_fn(|i| (1.0 - est.e_hat[i]).max(0.05));
    let movable: [bool; 4] = std::array::from_fn(|i| !est.stuck_hat[i]);
    let y: [[f64; 2]; 4] = std::array::from_fn(|i| {
        let f = command.f[i].clamp(0.0, f_max);
        let a = g[i] * (f + est.df_hat[i]).max(0.0);
        let angle = if movable[i] {
            command.mu[i] + dmu[i]
        } else {
            est.mu_stuck_hat[i]
        };
        let (s, c) = angle.sin_cos();
        [a * s, -a * c]
    });
    let probe = state.probe(
        id.settings(),
        settings,
        t,
        &id.theta(),
        &id.theta_covariance(),
        &y,
        &movable,
    );
    let mut out = *command;
    for i in 0..N_PROPELLERS {
        if !movable[i] {
            out.mu[i] = plant::wrap_angle(out.mu[i] + probe.angle[i]);
        } else if probe.thrust[i] > 0.0 {
            out.f[i] = (out.f[i] + probe.thrust[i]).clamp(0.0, f_max);
        } else {
            let (h, v) = (y[i][0] + probe.dy[i], y[i][1] + probe.dy[N_PROPELLERS + i]);
            let a = h.hypot(v);
            if a > 1e-9 {
                out.mu[i] = plant::wrap_angle(h.atan2(-v) - dmu[i]);
                out.f[i] = (a / g[i] - est.df_hat[i]).clamp(0.0, f_max);
            }
        }
    }
    out
}

/// Demanded minus achieved force, rotated from body into inertial axes.
fn shortfall(demand: &[f64; 4], achieved: &[f64], psi: f64) -> [f64; 4] {
    let body: [f64; 4] = std::array::from_fn(|j| demand[j] - achieved[j]);
    to_inertial(&body, psi)
}

/// Body-frame `[Fx, Fy, rest..]` at heading psi in inertial axes (`J(psi)`, eq 23 inverted).
fn to_inertial(body: &[f64; 4], psi: f64) -> [f64; 4] {
    let (sn, cs) = psi.sin_cos();
    [
        cs * body[0] - sn * body[1],
        sn * body[0] + cs * body[1],
        body[2],
        body[3],
    ]
}
