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

    /// Change the allocation weights between steps (refused, changing nothing, if they are
    /// not valid allocation weights).
    pub fn set_weights(&mut self, weights: [f64; 4]) -> Result<(), ControlError> {
        self.allocator.set_weights(&weights)?;
        self.settings.weights = weights;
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
        if !numbers.iter().all(|x| x.is_finite()) {
            return Err(ControlError::Memory {
                field: "controller",
                reason: "holds a number that is not finite",
            });
        }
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
    /// and allocate. Refuses non-finite or out-of-range inputs without changing any state.
    pub fn step(
        &mut self,
        setpoint: &[f64; 4],
        measurement: &Measurement,
        known: &[KnownHealth; N_PROPELLERS],
    ) -> Result<ControlOutput, ControlError> {
        let e = check_inputs(setpoint, measurement, known)?;
        // Work on copies so that a refusal by the allocator leaves the controller unchanged.
        let mut observer = self.observer;
        let mut pid = self.pid;
        let seen = self.observe(&mut observer, measurement, &e);
        let U = self.track(&mut pid, setpoint, measurement);
        let (F_des, health) = self.compensate(&U, &seen, &observer, known, &e);
        let allocation = self
            .allocator
            .allocate(self.settings.allocator, &F_des, &health)?;
        let command = Command {
            f: std::array::from_fn(|i| allocation.f_cmd[i]),
            mu: std::array::from_fn(|i| allocation.mu_cmd[i]),
        };
        self.observer = observer;
        self.pid = pid;
        self.last_command = Some(command);
        self.last_shortfall = shortfall(&F_des, &allocation.achieved, measurement.state.eta[3]);
        Ok(ControlOutput {
            command,
            d_hat: observer.d_hat,
            dmu: seen.dmu,
            D: seen.D,
            U,
            F_des,
            allocation,
            observer: seen.update,
        })
    }

    /// Eq (18)-(21): the observer update with the effect of the last command, the measured
    /// angle offsets and the estimated fault force (nothing before the first command).
    fn observe(&self, observer: &mut Observer, m: &Measurement, e: &[f64; 4]) -> Observation {
        let s = &self.settings;
        let Some(last) = &self.last_command else {
            return Observation::default();
        };
        let update = observer.update(
            &s.observer,
            &s.nominal,
            s.ts,
            &m.state,
            &m.nu_dot,
            last,
            &m.mu,
            e,
        );
        let dmu =
            std::array::from_fn(|i| plant::wrap_angle(m.mu[i] - plant::wrap_angle(last.mu[i])));
        let D = observer.fault_force(&s.nominal, last, &m.mu, e);
        Observation {
            update: Some(update),
            dmu,
            D,
        }
    }

    /// Eq (22)-(23): the PID force in body axes toward `setpoint`, integrating only the axes
    /// whose last demand the allocation did not miss in the direction the integrator pushes
    /// (conditional-integration anti-windup).
    fn track(&self, pid: &mut Pid, setpoint: &[f64; 4], m: &Measurement) -> [f64; 4] {
        let s = &self.settings;
        let eta = &m.state.eta;
        let eta_dot = plant::dynamics::kinematics(eta, &m.state.nu);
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
        let a = pid.acceleration(&s.gains, &target, eta, &eta_dot, s.ts, integrate);
        body_force(&s.nominal.mass_diag(), eta[3], &a)
    }

    /// Eq (24) and its alternatives: the demand handed to the allocator and the propeller
    /// health it allocates with.
    fn compensate(
        &self,
        U: &[f64; 4],
        seen: &Observation,
        observer: &Observer,
        known: &[KnownHealth; N_PROPELLERS],
        e: &[f64; 4],
    ) -> ([f64; 4], [Health; N_PROPELLERS]) {
        match self.settings.compensation {
            Compensation::None => (*U, [Health::default(); N_PROPELLERS]),
            Compensation::Force => (
                std::array::from_fn(|j| U[j] - seen.D[j]),
                [Health::default(); N_PROPELLERS],
            ),
            Compensation::Actuator => (
                *U,
                std::array::from_fn(|i| Health {
                    e: e[i],
                    df: observer.d_hat[i],
                    dmu: if known[i].stuck.is_some() {
                        0.0
                    } else {
                        seen.dmu[i]
                    },
                    stuck: known[i].stuck,
                }),
            ),
        }
    }
}

/// What the observer saw at one sample.
#[derive(Clone, Copy, Debug, Default)]
struct Observation {
    /// The observer update (`None` before the first command has acted).
    update: Option<ObserverUpdate>,
    /// Measured angle offsets, rad.
    dmu: [f64; 4],
    /// Estimated fault force of the last command (eq 21).
    D: [f64; 4],
}

/// Refuses non-finite inputs and efficiency losses outside [0, 1]; returns the losses.
fn check_inputs(
    setpoint: &[f64; 4],
    m: &Measurement,
    known: &[KnownHealth; N_PROPELLERS],
) -> Result<[f64; 4], ControlError> {
    check_finite("setpoint", setpoint)?;
    check_finite("eta", &m.state.eta)?;
    check_finite("nu", &m.state.nu)?;
    check_finite("nu_dot", &m.nu_dot)?;
    check_finite("mu", &m.mu)?;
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

/// Demanded minus achieved force, rotated from body into inertial axes.
fn shortfall(demand: &[f64; 4], achieved: &[f64], psi: f64) -> [f64; 4] {
    let body: [f64; 4] = std::array::from_fn(|j| demand[j] - achieved[j]);
    let (sn, cs) = psi.sin_cos();
    [
        cs * body[0] - sn * body[1],
        sn * body[0] + cs * body[1],
        body[2],
        body[3],
    ]
}
