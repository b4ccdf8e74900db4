//! Helpers of the identification tests: a seeded Gaussian generator and a closed loop that
//! steps a `plant::Aerostat` with a `control::Controller` and runs the `Identifier` alongside
//! on the same (optionally noisy) measurements.
#![allow(dead_code)]

use control::identification::excitation::{Excitation, ExcitationSettings};
use control::{
    known_health, Compensation, Controller, ControllerSettings, Estimate, IdentificationSettings,
    Identifier, KnownHealth, Measurement, Mode,
};
use plant::{Actuation, Aerostat, Command, Faults, Params, State};

pub const TS: f64 = 0.01;

/// xorshift64* with Box-Muller: deterministic for a seed, no dependency.
#[derive(Clone, Debug)]
pub struct Gaussian {
    state: u64,
    spare: Option<f64>,
}

impl Gaussian {
    pub fn new(seed: u64) -> Self {
        Self {
            state: seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1,
            spare: None,
        }
    }

    /// Uniform in (0, 1].
    pub fn uniform(&mut self) -> f64 {
        self.state ^= self.state >> 12;
        self.state ^= self.state << 25;
        self.state ^= self.state >> 27;
        let x = self.state.wrapping_mul(0x2545_F491_4F6C_DD1D);
        ((x >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }

    /// Standard normal.
    pub fn normal(&mut self) -> f64 {
        if let Some(s) = self.spare.take() {
            return s;
        }
        let (u1, u2) = (self.uniform(), self.uniform());
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

/// What the controller is told of the faults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Knowledge {
    /// The truth: efficiency losses and stuck angles (`known_health`).
    Told,
    /// The losses but not the stuck angles (the controller keeps commanding a stuck servo).
    ToldLossOnly,
    /// The identifier's estimates: `e_hat`, and `mu_stuck_hat` where `stuck_hat`.
    Estimated,
}

/// One sample of a run.
#[derive(Clone, Copy, Debug)]
pub struct Sample {
    /// Time of the sample, s.
    pub t: f64,
    /// The identifier's estimate after this sample (`None` at the first sample).
    pub estimate: Option<Estimate>,
    /// The faults that acted during the last period (the ones the estimate saw).
    pub faults_seen: Faults,
    /// The actuation that acted during the last period.
    pub actuation_seen: Actuation,
    /// The command held during the last period.
    pub command_seen: Command,
    /// The measurement of this sample.
    pub measurement: Measurement,
    /// The wind of the last period.
    pub wind_seen: [f64; 3],
}

/// Plant, controller and identifier, sampled every `TS`.
pub struct Loop {
    pub plant: Aerostat,
    pub controller: Controller,
    pub identifier: Identifier,
    pub knowledge: Knowledge,
    pub accel_noise: f64,
    rng: Gaussian,
    t: f64,
    last_command: Option<Command>,
    actuation: Actuation,
    faults: Faults,
    wind: [f64; 3],
    /// Null-space excitation added to the controller's commands (the lead will move it into
    /// the allocator): its settings and state.
    pub excitation: Option<(ExcitationSettings, Excitation)>,
}

pub fn controller_settings() -> ControllerSettings {
    ControllerSettings {
        allocator: Mode::Qp,
        compensation: Compensation::Actuator,
        ..ControllerSettings::default()
    }
}

impl Loop {
    pub fn new(knowledge: Knowledge, accel_noise: f64, seed: u64) -> Self {
        Self::with(
            knowledge,
            accel_noise,
            seed,
            controller_settings(),
            IdentificationSettings::default(),
        )
    }

    pub fn with(
        knowledge: Knowledge,
        accel_noise: f64,
        seed: u64,
        controller: ControllerSettings,
        identification: IdentificationSettings,
    ) -> Self {
        let params = Params::default();
        let plant = Aerostat::new(params.clone(), State::default()).unwrap();
        let actuation = plant::actuate(&Command::default(), &Faults::default(), &params);
        Self {
            plant,
            controller: Controller::new(controller).unwrap(),
            identifier: Identifier::new(identification).unwrap(),
            knowledge,
            accel_noise,
            rng: Gaussian::new(seed),
            t: 0.0,
            last_command: None,
            actuation,
            faults: Faults::default(),
            wind: [0.0; 3],
            excitation: None,
        }
    }

    /// Adds the null-space excitation with a budget (N per propeller) and the other settings
    /// at their defaults.
    pub fn with_excitation(mut self, budget: f64) -> Self {
        let settings = ExcitationSettings {
            budget,
            ..ExcitationSettings::default()
        };
        self.excitation = Some((settings, Excitation::default()));
        self
    }

    pub fn time(&self) -> f64 {
        self.t
    }

    /// One sample at the current time: measure, identify, control; then one plant period with
    /// `faults` and `wind` held.
    pub fn step(&mut self, setpoint: &[f64; 4], faults: &Faults, wind: &[f64; 3]) -> Sample {
        let mut nu_dot = self.plant.acceleration(&self.actuation, &self.wind);
        if self.accel_noise > 0.0 {
            for a in nu_dot.iter_mut() {
                *a += self.accel_noise * self.rng.normal();
            }
        }
        let measurement = Measurement {
            state: *self.plant.state(),
            nu_dot,
            mu: self.actuation.mu,
        };
        let estimate = self
            .last_command
            .map(|c| self.identifier.update(&measurement, &c).unwrap());
        let known: [KnownHealth; 4] = match self.knowledge {
            Knowledge::Told => known_health(faults),
            Knowledge::ToldLossOnly => std::array::from_fn(|i| KnownHealth {
                e: faults[i].e,
                stuck: None,
            }),
            Knowledge::Estimated => match &estimate {
                Some(e) => std::array::from_fn(|i| KnownHealth {
                    e: e.e_hat[i],
                    stuck: e.stuck_hat[i].then_some(e.mu_stuck_hat[i]),
                }),
                None => [KnownHealth::default(); 4],
            },
        };
        let sample = Sample {
            t: self.t,
            estimate,
            faults_seen: self.faults,
            actuation_seen: self.actuation,
            command_seen: self.last_command.unwrap_or_default(),
            measurement,
            wind_seen: self.wind,
        };
        let out = self
            .controller
            .step(setpoint, &measurement, &known)
            .unwrap();
        let mut command = out.command;
        if let (Some((settings, state)), Some(est)) = (&mut self.excitation, &estimate) {
            command = excite(
                &self.identifier,
                settings,
                state,
                self.t,
                est,
                &measurement,
                self.last_command.as_ref(),
                &command,
            );
        }
        self.last_command = Some(command);
        self.actuation = self.plant.step(&command, faults, wind, TS).unwrap();
        self.faults = *faults;
        self.wind = *wind;
        self.t += TS;
        sample
    }

    /// Position error to `setpoint`, m.
    pub fn position_error(&self, setpoint: &[f64; 4]) -> f64 {
        let eta = self.plant.state().eta;
        (0..3)
            .map(|j| (eta[j] - setpoint[j]).powi(2))
            .sum::<f64>()
            .sqrt()
    }
}

/// The paper's fault schedule (`control::paper_faults`) with an efficiency loss added on one
/// propeller from a time on.
pub fn paper_with_loss(t: f64, index: usize, e: f64, from: f64) -> Faults {
    let mut f = control::paper_faults(t);
    if t >= from {
        f[index].e = e;
    }
    f
}

/// The paper's fault schedule with one propeller stuck from a time on.
pub fn paper_with_stuck(t: f64, index: usize, mu: f64, from: f64) -> Faults {
    let mut f = control::paper_faults(t);
    if t >= from {
        f[index].stuck = true;
        f[index].mu_stuck = mu;
    }
    f
}

/// Adds the null-space perturbation to a command the way an allocator would: each propeller's
/// intended actual force from the command and the identified faults (offset, loss, the measured
/// angle offset, the stuck angle), plus `dy`, back to commands by eq (26) and the same faults.
#[allow(clippy::too_many_arguments)]
pub fn excite(
    identifier: &Identifier,
    settings: &ExcitationSettings,
    state: &mut Excitation,
    t: f64,
    est: &Estimate,
    measurement: &Measurement,
    last: Option<&Command>,
    command: &Command,
) -> Command {
    let f_max = identifier.settings().nominal.f_max;
    let g: [f64; 4] = std::array::from_fn(|i| (1.0 - est.e_hat[i]).max(0.05));
    let dmu: [f64; 4] = std::array::from_fn(|i| match last {
        Some(l) if !est.stuck_hat[i] => plant::wrap_angle(measurement.mu[i] - l.mu[i]),
        _ => 0.0,
    });
    let y: [[f64; 2]; 4] = std::array::from_fn(|i| {
        let f = command.f[i].clamp(0.0, f_max);
        let a = g[i] * (f + est.df_hat[i]).max(0.0);
        let angle = if est.stuck_hat[i] {
            est.mu_stuck_hat[i]
        } else {
            command.mu[i] + dmu[i]
        };
        [a * angle.sin(), -a * angle.cos()]
    });
    let movable: [bool; 4] = std::array::from_fn(|i| !est.stuck_hat[i]);
    let probe = state.probe(
        identifier.settings(),
        settings,
        t,
        &identifier.theta(),
        &identifier.theta_covariance(),
        &y,
        &movable,
    );
    let mut out = *command;
    for i in 0..4 {
        if !movable[i] {
            out.mu[i] = plant::wrap_angle(out.mu[i] + probe.angle[i]);
            continue;
        }
        if probe.thrust[i] > 0.0 {
            out.f[i] = (out.f[i] + probe.thrust[i]).clamp(0.0, f_max);
            continue;
        }
        let (h, v) = (y[i][0] + probe.dy[i], y[i][1] + probe.dy[4 + i]);
        let a = h.hypot(v);
        if a <= 1e-9 {
            continue;
        }
        out.mu[i] = plant::wrap_angle(h.atan2(-v) - dmu[i]);
        out.f[i] = (a / g[i] - est.df_hat[i]).clamp(0.0, f_max);
    }
    out
}

/// The soak's wind (`control::scenario`, `SoakSchedule::wind`):
/// `wind_x = 2 sin(2 pi t / 3600 + a) + sin(2 pi t / 900)`, `wind_y = 2 cos(2 pi t / 3600 + b)`,
/// `wind_z = 0.3 sin(2 pi t / 600)`, up to 3 m/s horizontally.
pub fn soak_wind(t: f64, a: f64, b: f64) -> [f64; 3] {
    use std::f64::consts::TAU;
    [
        2.0 * (TAU * t / 3600.0 + a).sin() + (TAU * t / 900.0).sin(),
        2.0 * (TAU * t / 3600.0 + b).cos(),
        0.3 * (TAU * t / 600.0).sin(),
    ]
}

/// A new setpoint every 300 s, as the soak draws them: x, y uniform in [-30, 30] m, z in
/// [0, 40] m, yaw in [-pi, pi].
pub fn soak_setpoint(rng: &mut Gaussian) -> [f64; 4] {
    [
        -30.0 + 60.0 * rng.uniform(),
        -30.0 + 60.0 * rng.uniform(),
        40.0 * rng.uniform(),
        std::f64::consts::PI * (2.0 * rng.uniform() - 1.0),
    ]
}
