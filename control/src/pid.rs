//! PID tracking law, eq (22), and its transformation into body-frame force, eq (23).

use serde::{Deserialize, Serialize};

use crate::error::ControlError;

/// PID gains of eq (22), one entry per tracked coordinate `[x y z psi]` (the paper indexes them
/// by the body axes `u v w r` they drive).
///
/// Units: `kp` in 1/s^2, `ki` in 1/s^3, `kd` in 1/s: the law returns a desired acceleration
/// (m/s^2, and rad/s^2 for yaw). Defaults are the paper's (section 4.2.3).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    /// Proportional gains, paper: diag(0.1, 0.1, 0.05, 1).
    pub kp: [f64; 4],
    /// Integral gains, paper: diag(0, 0, 0, 0.05).
    pub ki: [f64; 4],
    /// Derivative gains, paper: diag(1, 1, 1, 2).
    pub kd: [f64; 4],
}

impl Default for Gains {
    fn default() -> Self {
        Self {
            kp: [0.1, 0.1, 0.05, 1.0],
            ki: [0.0, 0.0, 0.0, 0.05],
            kd: [1.0, 1.0, 1.0, 2.0],
        }
    }
}

impl Gains {
    /// The station-keeping preset (issue 12): integral action on every axis, for steady
    /// forces the paper's position loop (ki = 0 for x, y, z) leaves as a proportional offset
    /// (a 25 N drag in a 3 m/s wind: 25 / (82.8 kg * 0.1 1/s^2) = 3 m).
    ///
    /// `kp` = 0.25, `ki` = 0.02, `kd` = 1 for x, y, z and the paper's yaw gains. Per axis the
    /// closed loop of eq (22) is `s^3 + kd s^2 + kp s + ki`, here with roots -0.672 and
    /// -0.164 +- 0.054 i (about 6 s time constant; Routh: stable while `ki < kd kp` = 0.25); a
    /// constant force leaves no steady error, and a ramp of `dF/dt` leaves
    /// `(dF/dt) / (M ki)` (0.07 m for the soak's fastest wind changes, about 0.12 N/s).
    pub fn station_keeping() -> Self {
        Self {
            kp: [0.25, 0.25, 0.25, 1.0],
            ki: [0.02, 0.02, 0.02, 0.05],
            kd: [1.0, 1.0, 1.0, 2.0],
        }
    }

    /// Refuses NaN, infinite or negative gains, naming the first one (`kp[1]` ... `kd[4]`).
    pub fn validate(&self) -> Result<(), ControlError> {
        const NAMES: [[&str; 4]; 3] = [
            ["kp[1]", "kp[2]", "kp[3]", "kp[4]"],
            ["ki[1]", "ki[2]", "ki[3]", "ki[4]"],
            ["kd[1]", "kd[2]", "kd[3]", "kd[4]"],
        ];
        for (gains, names) in [self.kp, self.ki, self.kd].iter().zip(NAMES) {
            for (&g, field) in gains.iter().zip(names) {
                if !g.is_finite() || g < 0.0 {
                    return Err(ControlError::Setting {
                        field,
                        value: g,
                        reason: "a PID gain must be finite and non-negative",
                    });
                }
            }
        }
        Ok(())
    }
}

/// How the commanded yaw angle is chosen (section 4.2.1).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum YawMode {
    /// `psi_c` is the setpoint's yaw (the paper's scenario: `psi_c = 0`).
    #[default]
    Fixed,
    /// `psi_c = atan2(y_c - y, x_c - x)`: face the target. Within
    /// [`DEFAULT_YAW_RADIUS`] of the target the bearing is ill-defined, so the last bearing is
    /// kept.
    TowardTarget,
    /// `psi_c` is the setpoint's yaw while the steady demand is attainable there with margin;
    /// otherwise the heading at which the demand has the most room, rate-limited (the
    /// controller's reconfiguration, `crate::reconfigure`).
    Reconfigure,
}

/// Horizontal distance, m, inside which [`YawMode::TowardTarget`] stops following the bearing:
/// at 1 m a 0.1 m position error already swings the bearing by 6 degrees, and closer in the
/// yaw loop would chase position noise.
pub const DEFAULT_YAW_RADIUS: f64 = 1.0;

/// The PID of eq (22): integrator state and the bearing memory of [`YawMode::TowardTarget`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pid {
    /// `int (eta_c - eta) dt` per coordinate.
    pub integral: [f64; 4],
    /// The last commanded yaw of [`YawMode::TowardTarget`], if any.
    pub last_bearing: Option<f64>,
}

impl Pid {
    /// The commanded yaw angle for this mode, rad.
    pub fn yaw_command(&mut self, mode: YawMode, setpoint: &[f64; 4], eta: &[f64; 4]) -> f64 {
        match mode {
            YawMode::Fixed | YawMode::Reconfigure => setpoint[3],
            YawMode::TowardTarget => {
                let (dx, dy) = (setpoint[0] - eta[0], setpoint[1] - eta[1]);
                if dx.hypot(dy) > DEFAULT_YAW_RADIUS {
                    self.last_bearing = Some(dy.atan2(dx));
                }
                self.last_bearing.unwrap_or(setpoint[3])
            }
        }
    }

    /// Desired inertial acceleration of eq (22) for a piecewise-constant setpoint
    /// (`x_c_dot = 0`, so the derivative acts on the measurement and a setpoint step gives no
    /// derivative kick): `a_j = kp_j e_j - kd_j eta_dot_j + ki_j int e_j`, with the yaw error
    /// wrapped to (-pi, pi] so the aerostat turns the short way.
    ///
    /// `integrate[j] = false` freezes coordinate j's integrator (conditional-integration
    /// anti-windup: the controller freezes an axis whose demand the allocation could not meet in
    /// the direction the integrator would push).
    pub fn acceleration(
        &mut self,
        gains: &Gains,
        target: &[f64; 4],
        eta: &[f64; 4],
        eta_dot: &[f64; 4],
        ts: f64,
        integrate: [bool; 4],
    ) -> [f64; 4] {
        let mut e = [0.0; 4];
        for j in 0..4 {
            e[j] = target[j] - eta[j];
        }
        e[3] = plant::wrap_angle(e[3]);
        let mut a = [0.0; 4];
        for j in 0..4 {
            if integrate[j] {
                self.integral[j] += e[j] * ts;
            }
            a[j] = gains.kp[j] * e[j] - gains.kd[j] * eta_dot[j] + gains.ki[j] * self.integral[j];
        }
        a
    }
}

/// Eq (23): `U = M J(psi)^-1 a`, the body-frame force (N, N, N, N m) that gives the inertial
/// acceleration `a`; `J^-1 = J'` rotates the horizontal part by `-psi`.
pub fn body_force(mass_diag: &[f64; 4], psi: f64, a: &[f64; 4]) -> [f64; 4] {
    let (s, c) = psi.sin_cos();
    let body = [c * a[0] + s * a[1], -s * a[0] + c * a[1], a[2], a[3]];
    let mut u = [0.0; 4];
    for j in 0..4 {
        u[j] = mass_diag[j] * body[j];
    }
    u
}
