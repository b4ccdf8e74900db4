//! The plant with its actuators: state, faults, zero-order hold and RK4 sub-steps.

use crate::dynamics::{Dynamics, State};
use crate::error::PlantError;
use crate::fault::{validate_faults, Faults};
use crate::params::Params;
use crate::propeller::wrap_angle;
use crate::propeller::{actuate, check_finite, Actuation, Command};
use crate::sensors::{AccelNoise, NoiseState};

/// Relative tolerance under which `dt / h_int` counts as a whole number of sub-steps, so
/// that `dt = 0.01` with `h_int = 1e-3` makes ten equal steps instead of ten and a sliver.
const WHOLE_STEPS_TOL: f64 = 1e-9;

/// Most internal RK4 steps one [`Aerostat::step`] may take (`dt / h_int`): 1e7 steps are about
/// 3 s of computation here, far beyond any sensible communication step (the paper's 0.01 s at
/// the default 1 ms is 10), and keep an absurd step from hanging the caller.
pub const MAX_SUBSTEPS: f64 = 1e7;

/// The plant with actuators: holds the state and integrates with RK4 at `params.h_int`.
#[derive(Clone, Debug)]
pub struct Aerostat {
    params: Params,
    /// The state-independent part of eq (2), from `params`.
    dynamics: Dynamics,
    state: State,
    /// The accelerometer and its noise, one sample per step.
    noise: AccelNoise,
    noise_state: NoiseState,
    /// The angle of each vectoring servo (without angle offset), wrapped to (-pi, pi]
    /// ([`crate::servo`]); with an instantaneous servo, the last command.
    servo: [f64; 4],
}

impl Aerostat {
    /// A plant with validated parameters and a finite initial state, and a perfect
    /// accelerometer.
    pub fn new(params: Params, initial: State) -> Result<Self, PlantError> {
        Self::with_noise(params, initial, AccelNoise::default())
    }

    /// [`Aerostat::new`] with accelerometer noise (see [`Aerostat::measured_acceleration`]).
    pub fn with_noise(
        params: Params,
        initial: State,
        noise: AccelNoise,
    ) -> Result<Self, PlantError> {
        params.validate()?;
        initial.validate()?;
        noise.validate()?;
        Ok(Aerostat {
            dynamics: Dynamics::new(&params),
            params,
            state: initial,
            noise,
            noise_state: NoiseState::new(&noise),
            servo: [0.0; 4],
        })
    }

    /// The accelerometer noise settings.
    pub fn noise(&self) -> &AccelNoise {
        &self.noise
    }

    /// The noise generator's state and the sample it holds (for saved states).
    pub fn noise_state(&self) -> &NoiseState {
        &self.noise_state
    }

    /// Restores a noise state taken from a plant with the same noise settings; refuses a
    /// non-finite sample and then changes nothing.
    pub fn set_noise_state(&mut self, state: NoiseState) -> Result<(), PlantError> {
        state.validate()?;
        self.noise_state = state;
        Ok(())
    }

    /// The angle of each vectoring servo, rad, in (-pi, pi] (0 at construction): where each
    /// propeller points before its angle offset or a stuck fault. With an instantaneous servo
    /// it is the last command.
    pub fn servo_angles(&self) -> [f64; 4] {
        self.servo
    }

    /// Places the servos (a start position, or a restored state); refuses a non-finite angle
    /// and then changes nothing. Angles are wrapped to (-pi, pi].
    pub fn set_servo_angles(&mut self, angles: [f64; 4]) -> Result<(), PlantError> {
        check_finite("servo", &angles)?;
        self.servo = angles.map(wrap_angle);
        Ok(())
    }

    /// What the propellers do now for `cmd` and `faults`: [`actuate`] at the servos' angles
    /// (the command's own angles when the servos are instantaneous).
    pub fn actuation(&self, cmd: &Command, faults: &Faults) -> Actuation {
        if self.params.servo().is_instantaneous() {
            actuate(cmd, faults, &self.params)
        } else {
            actuate(
                &Command {
                    f: cmd.f,
                    mu: self.servo,
                },
                faults,
                &self.params,
            )
        }
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The current state.
    pub fn state(&self) -> &State {
        &self.state
    }

    /// Replaces the state (for resets; a non-finite state makes the next step produce NaN,
    /// use [`Aerostat::try_set_state`] to refuse it).
    pub fn set_state(&mut self, state: State) {
        self.state = state;
    }

    /// Replaces the state after checking that it is finite.
    pub fn try_set_state(&mut self, state: State) -> Result<(), PlantError> {
        state.validate()?;
        self.state = state;
        Ok(())
    }

    /// Advance by `dt` (> 0, s) with the command, faults and wind held (zero-order hold);
    /// internal RK4 steps of `h_int`, the last one shortened so the step ends exactly at `dt`
    /// (when `dt` is a whole multiple of `h_int` to a relative 1e-9, it is split into equal
    /// steps instead). Returns the actuation that acted during the step.
    ///
    /// Refuses a non-finite or non-positive `dt`, invalid faults
    /// ([`crate::PropellerFault::validate`]) and non-finite commands or wind, leaving the
    /// state unchanged.
    pub fn step(
        &mut self,
        cmd: &Command,
        faults: &Faults,
        wind: &[f64; 3],
        dt: f64,
    ) -> Result<Actuation, PlantError> {
        self.step_measured(cmd, faults, wind, dt)
            .map(|(act, _)| act)
    }

    /// [`Aerostat::step`], also returning what the accelerometer reads after it:
    /// [`Aerostat::measured_acceleration`] of the returned actuation and `wind`, to the bit (the
    /// step evaluates that derivative anyway, to check it is finite).
    pub fn step_measured(
        &mut self,
        cmd: &Command,
        faults: &Faults,
        wind: &[f64; 3],
        dt: f64,
    ) -> Result<(Actuation, [f64; 4]), PlantError> {
        if !(dt.is_finite() && dt > 0.0) {
            return Err(PlantError::InvalidStep { dt });
        }
        let substeps = dt / self.params.h_int;
        if substeps > MAX_SUBSTEPS {
            return Err(PlantError::TooManySubsteps {
                dt,
                h_int: self.params.h_int,
                substeps,
                max: MAX_SUBSTEPS,
            });
        }
        validate_faults(faults)?;
        cmd.validate()?;
        check_finite("wind", wind)?;

        let servo = self.params.servo();
        let target = cmd.mu.map(wrap_angle);
        let s0 = self.servo;
        let dynamics = self.dynamics;
        let (act, state) = if servo.is_instantaneous() || s0 == target {
            let act = actuate(cmd, faults, &self.params);
            let forces = act.forces;
            let state =
                self.integrate(dt, |state, _, h| dynamics.rk4_step(state, &forces, wind, h));
            (act, state)
        } else {
            let params = &self.params;
            let at = |t: f64| {
                let mu = std::array::from_fn(|i| servo.angle(s0[i], target[i], t));
                actuate(&Command { f: cmd.f, mu }, faults, params)
            };
            // A substep starts where the previous one ended, and the step's actuation is the
            // last substep's end: each is reused where the times are equal.
            let mut last_end: Option<(f64, Actuation)> = None;
            let reuse = |last: Option<(f64, Actuation)>, t: f64| match last {
                Some((end, act)) if end == t => act,
                _ => at(t),
            };
            let state = self.integrate(dt, |state, t, h| {
                let start = reuse(last_end, t).forces;
                let end = at(t + h);
                last_end = Some((t + h, end));
                let ends = [start, at(t + h / 2.0).forces, end.forces];
                dynamics.rk4_step_varying(state, &ends, wind, h)
            });
            (reuse(last_end, dt), state)
        };
        // Absurd but finite parameters or inputs (say a 1e300 N thrust offset) overflow the
        // integration; such a step is refused like a non-finite input and changes nothing.
        state.validate()?;
        let derivative = self.dynamics.derivatives(&state, &act.forces, wind);
        derivative.validate()?;
        self.state = state;
        self.servo = if servo.is_instantaneous() {
            target
        } else {
            std::array::from_fn(|i| servo.angle(s0[i], target[i], dt))
        };
        self.noise_state.draw(self.noise.std);
        Ok((act, self.with_noise_sample(&derivative.nu)))
    }

    /// The state after `dt` from the current one, in RK4 steps of `h_int` (see
    /// [`Aerostat::step`]); `rk4(state, t, h)` takes one step of length `h` from time `t`
    /// after the start.
    fn integrate(&self, dt: f64, mut rk4: impl FnMut(&State, f64, f64) -> State) -> State {
        let h = self.params.h_int;
        let ratio = dt / h;
        let whole = ratio.round();
        let mut state = self.state;
        if whole >= 1.0 && (ratio - whole).abs() <= WHOLE_STEPS_TOL * whole {
            let hs = dt / whole;
            for k in 0..whole as u64 {
                state = rk4(&state, k as f64 * hs, hs);
            }
        } else {
            let full = ratio.floor();
            for k in 0..full as u64 {
                state = rk4(&state, k as f64 * h, h);
            }
            let rest = dt - full * h;
            if rest > 0.0 {
                state = rk4(&state, full * h, rest);
            }
        }
        state
    }

    /// Body accelerations `X_dot = [u_dot v_dot w_dot r_dot]` at the current state under the
    /// given actuation (its `forces`) and wind: eq (2) solved for `X_dot`.
    pub fn acceleration(&self, actuation: &Actuation, wind: &[f64; 3]) -> [f64; 4] {
        self.dynamics
            .derivatives(&self.state, &actuation.forces, wind)
            .nu
    }

    /// What the accelerometer reads: [`Aerostat::acceleration`] plus the noise sample of this
    /// step (drawn at construction and after every step, white, deterministic for the seed).
    pub fn measured_acceleration(&self, actuation: &Actuation, wind: &[f64; 3]) -> [f64; 4] {
        self.with_noise_sample(&self.acceleration(actuation, wind))
    }

    /// A true acceleration plus the noise sample of this step.
    fn with_noise_sample(&self, a: &[f64; 4]) -> [f64; 4] {
        std::array::from_fn(|j| a[j] + self.noise_state.sample[j])
    }
}
