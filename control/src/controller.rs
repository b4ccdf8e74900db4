//! One controller step: observer (eq 18-21), PID (eq 22-23), compensation (eq 24) and
//! allocation (eq 25-26 or the Clarabel programme).

use serde::{Deserialize, Serialize};

use allocator::{Allocation, Allocator, AllocatorMemory, Health, Mode, Settings};
use plant::{Command, Params, State, N_PROPELLERS};

use crate::error::ControlError;
use crate::observer::{Observer, ObserverSettings, ObserverUpdate};
use crate::pid::{body_force, Gains, Pid, YawMode};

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
}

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
        }
    }
}

impl ControllerSettings {
    /// Checks every setting, naming the first bad one.
    pub fn validate(&self) -> Result<(), ControlError> {
        self.nominal.validate()?;
        self.gains.validate()?;
        self.observer.validate()?;
        if !self.ts.is_finite() || self.ts <= 0.0 {
            return Err(ControlError::Setting {
                field: "Ts",
                value: self.ts,
                reason: "the sample period must be finite and positive",
            });
        }
        Ok(())
    }

    fn allocator_settings(&self) -> Result<Settings, ControlError> {
        Ok(Settings::builder(4, N_PROPELLERS)
            .weights(&self.weights)
            .f_max(&[self.nominal.f_max; N_PROPELLERS])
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
    /// Demanded minus achieved force of the last allocation, inertial axes.
    pub last_shortfall: [f64; 4],
    /// The allocator's memory (previous forces and angles).
    pub allocator: AllocatorMemory,
}

/// The result of one controller step.
#[derive(Clone, Debug, PartialEq)]
pub struct ControlOutput {
    /// Propeller commands `f_cmd[i]`, `mu_cmd[i]` for the next sample period.
    pub command: Command,
    /// Thrust-offset estimate `d_hat` after this sample's update (eq 20), N.
    pub d_hat: [f64; 4],
    /// Measured angle offsets: measured angle minus the last angle command, wrapped, rad.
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
    /// this controller has acted yet).
    pub observer: Option<ObserverUpdate>,
}

/// The fault-tolerant tracking controller: observer, PID and allocator with their states.
#[derive(Clone, Debug)]
pub struct Controller {
    settings: ControllerSettings,
    allocator: Allocator,
    observer: Observer,
    pid: Pid,
    last_command: Option<Command>,
    /// Demanded minus achieved force of the last allocation, in inertial axes.
    last_shortfall: [f64; 4],
}

fn check_finite(field: &'static str, values: &[f64]) -> Result<(), ControlError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(ControlError::Input {
            field,
            index: i + 1,
            value: values[i],
        }),
        None => Ok(()),
    }
}

impl Controller {
    /// Builds a controller; refuses invalid settings.
    pub fn new(settings: ControllerSettings) -> Result<Self, ControlError> {
        settings.validate()?;
        let t = settings.nominal.allocation_matrix();
        let rows: Vec<Vec<f64>> = t.iter().map(|r| r.to_vec()).collect();
        let allocator = Allocator::new(&rows, settings.allocator_settings()?)?;
        Ok(Self {
            settings,
            allocator,
            observer: Observer::default(),
            pid: Pid::default(),
            last_command: None,
            last_shortfall: [0.0; 4],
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

    /// Change the allocation weights between steps.
    pub fn set_weights(&mut self, weights: [f64; 4]) -> Result<(), ControlError> {
        self.allocator.set_weights(&weights)?;
        self.settings.weights = weights;
        Ok(())
    }

    /// What the controller remembers between steps.
    pub fn memory(&self) -> ControllerMemory {
        ControllerMemory {
            observer: self.observer,
            pid: self.pid,
            last_command: self.last_command,
            last_shortfall: self.last_shortfall,
            allocator: self.allocator.memory(),
        }
    }

    /// Restores a memory taken from a controller with the same settings; refuses (and changes
    /// nothing) if it does not fit this controller's allocator or holds non-finite numbers.
    pub fn restore_memory(&mut self, memory: &ControllerMemory) -> Result<(), ControlError> {
        let mut numbers: Vec<f64> = memory.observer.d_hat.to_vec();
        numbers.extend(memory.pid.integral);
        numbers.extend(memory.pid.last_bearing);
        numbers.extend(memory.last_shortfall);
        if let Some(c) = &memory.last_command {
            numbers.extend(c.f);
            numbers.extend(c.mu);
        }
        check_finite("memory", &numbers)?;
        self.allocator.restore_memory(&memory.allocator)?;
        self.observer = memory.observer;
        self.pid = memory.pid;
        self.last_command = memory.last_command;
        self.last_shortfall = memory.last_shortfall;
        Ok(())
    }

    /// Back to the state after [`Controller::new`].
    pub fn reset(&mut self) {
        self.allocator.reset();
        self.observer.reset();
        self.pid = Pid::default();
        self.last_command = None;
        self.last_shortfall = [0.0; 4];
    }

    /// One sample: update the observer with the measurement (the effect of the command held
    /// since the last sample), run the PID toward `setpoint = [x_c y_c z_c psi_c]`, compensate
    /// and allocate. Refuses non-finite inputs without changing any state.
    pub fn step(
        &mut self,
        setpoint: &[f64; 4],
        measurement: &Measurement,
        known: &[KnownHealth; N_PROPELLERS],
    ) -> Result<ControlOutput, ControlError> {
        check_finite("setpoint", setpoint)?;
        check_finite("eta", &measurement.state.eta)?;
        check_finite("nu", &measurement.state.nu)?;
        check_finite("nu_dot", &measurement.nu_dot)?;
        check_finite("mu", &measurement.mu)?;
        let e: [f64; 4] = std::array::from_fn(|i| known[i].e);
        if let Some(i) = e.iter().position(|e| !(0.0..=1.0).contains(e)) {
            return Err(ControlError::Setting {
                field: "known.e",
                value: e[i],
                reason: "an efficiency loss must lie in [0, 1]",
            });
        }
        let stuck: Vec<f64> = known.iter().filter_map(|k| k.stuck).collect();
        check_finite("known.mu_stuck", &stuck)?;

        // Work on copies so that a refusal by the allocator leaves the controller unchanged.
        let s = &self.settings;
        let mut observer = self.observer;
        let mut pid = self.pid;
        let ts = s.ts;

        let (update, dmu, D) = match &self.last_command {
            Some(last) => {
                let update = observer.update(
                    &s.observer,
                    &s.nominal,
                    ts,
                    &measurement.state,
                    &measurement.nu_dot,
                    last,
                    &measurement.mu,
                    &e,
                );
                let dmu: [f64; 4] = std::array::from_fn(|i| {
                    plant::wrap_angle(measurement.mu[i] - plant::wrap_angle(last.mu[i]))
                });
                let D = observer.fault_force(&s.nominal, last, &measurement.mu, &e);
                (Some(update), dmu, D)
            }
            None => (None, [0.0; 4], [0.0; 4]),
        };

        let eta = &measurement.state.eta;
        let eta_dot = plant::dynamics::kinematics(eta, &measurement.state.nu);
        let mut target = *setpoint;
        target[3] = pid.yaw_command(s.yaw, setpoint, eta);
        let integrate: [bool; 4] = std::array::from_fn(|j| {
            let e = if j == 3 {
                plant::wrap_angle(target[3] - eta[3])
            } else {
                target[j] - eta[j]
            };
            let short = self.last_shortfall[j];
            !(short.abs() > SHORTFALL_TOL && short * e > 0.0)
        });
        let a = pid.acceleration(&s.gains, &target, eta, &eta_dot, ts, integrate);
        let U = body_force(&s.nominal.mass_diag(), eta[3], &a);

        let (F_des, health) = match s.compensation {
            Compensation::None => (U, [Health::default(); N_PROPELLERS]),
            Compensation::Force => (
                std::array::from_fn(|j| U[j] - D[j]),
                [Health::default(); N_PROPELLERS],
            ),
            Compensation::Actuator => (
                U,
                std::array::from_fn(|i| Health {
                    e: e[i],
                    df: observer.d_hat[i],
                    dmu: if known[i].stuck.is_some() {
                        0.0
                    } else {
                        dmu[i]
                    },
                    stuck: known[i].stuck,
                }),
            ),
        };
        let allocation = self.allocator.allocate(s.allocator, &F_des, &health)?;
        let command = Command {
            f: std::array::from_fn(|i| allocation.f_cmd[i]),
            mu: std::array::from_fn(|i| allocation.mu_cmd[i]),
        };

        self.observer = observer;
        self.pid = pid;
        self.last_command = Some(command);
        let body: [f64; 4] = std::array::from_fn(|j| F_des[j] - allocation.achieved[j]);
        let (sn, cs) = eta[3].sin_cos();
        self.last_shortfall = [
            cs * body[0] - sn * body[1],
            sn * body[0] + cs * body[1],
            body[2],
            body[3],
        ];
        Ok(ControlOutput {
            command,
            d_hat: observer.d_hat,
            dmu,
            D,
            U,
            F_des,
            allocation,
            observer: update,
        })
    }
}
