//! The vectoring servos: each propeller's angle follows its command along the shorter way
//! round the circle, rate-limited and lagged (`docs/architecture.md`, Plant model, Servos).
//!
//! The servo of propeller i has an angle `s_i` (its own state, in (-pi, pi]). With the command
//! `c` held over a step, the error `e = wrap(c - s)` is taken the shorter way round (at exactly
//! pi, the positive way) and the servo obeys
//!
//! `ds/dt = clamp(e / tau, -rate_max, rate_max)`  (`tau > 0`),
//! `ds/dt = rate_max sign(e)` until `e = 0`       (`tau = 0`),
//!
//! so `|e|` never grows and the servo never crosses its target. Both have closed forms, which
//! [`servo_angle`] evaluates: a rate-limited first-order lag is linear while `|e| > rate_max
//! tau` and exponential below. The plant evaluates the servo at every RK4 stage time from the
//! closed form, so the rate limit is exact inside the sub-steps, not a clip applied afterwards.
//!
//! `rate_max = inf` and `tau = 0` is the paper's instantaneous actuator: the angle is the
//! command from the start of the step on ([`Servo::is_instantaneous`]).
//!
//! The actual vectoring angle is `s + dmu` (angle offset) or `mu_stuck` while stuck: a stuck
//! vane ignores the servo and its rate, and when it frees it is back on the servo, which has
//! kept following its command meanwhile (fault onsets and releases are instantaneous, as
//! every fault of the paper is).

use crate::propeller::wrap_angle;

/// The servo settings of every propeller: largest rate and the lag's time constant.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Servo {
    /// Largest angular rate, rad/s, > 0; `f64::INFINITY` is no limit.
    pub rate_max: f64,
    /// Time constant of the first-order lag, s, >= 0; 0 is no lag.
    pub tau: f64,
}

impl Servo {
    /// The paper's actuator: no rate limit, no lag.
    pub const INSTANTANEOUS: Servo = Servo {
        rate_max: f64::INFINITY,
        tau: 0.0,
    };

    /// No rate limit and no lag: the angle is the command from the start of a step.
    pub fn is_instantaneous(&self) -> bool {
        self.rate_max == f64::INFINITY && self.tau == 0.0
    }

    /// [`servo_angle`] with these settings.
    pub fn angle(&self, s0: f64, target: f64, t: f64) -> f64 {
        servo_angle(s0, target, t, self.rate_max, self.tau)
    }

    /// Time after which a servo at `s0` is exactly at `target`: `|wrap(target - s0)| /
    /// rate_max` without lag (0 when instantaneous), infinite with a lag (an exponential
    /// approach never ends exactly).
    pub fn settle_time(&self, s0: f64, target: f64) -> f64 {
        let a = wrap_angle(target - s0).abs();
        if a == 0.0 {
            0.0
        } else if self.tau > 0.0 {
            f64::INFINITY
        } else {
            a / self.rate_max
        }
    }
}

/// The angle, wrapped to (-pi, pi], of a servo that starts at `s0` and is commanded to
/// `target` (held), after `t >= 0` seconds, with rate limit `rate_max` (> 0, may be infinite)
/// and lag `tau` (>= 0).
///
/// With `|e0| = |wrap(target - s0)|` and the remaining error `a(t)`:
/// - `tau = 0`: `a(t) = max(|e0| - rate_max t, 0)` (infinite rate: 0 for every `t`, the jump
///   of the instantaneous actuator at the start of the step);
/// - `tau > 0`, `|e0| > rate_max tau`: linear at the rate limit until `t1 = (|e0| - rate_max
///   tau) / rate_max`, then `a(t) = rate_max tau exp(-(t - t1) / tau)`;
/// - `tau > 0`, `|e0| <= rate_max tau`: `a(t) = |e0| exp(-t / tau)`.
///
/// The angle is `target - sign(e0) a(t)`; exactly `target` once `a` is 0.
pub fn servo_angle(s0: f64, target: f64, t: f64, rate_max: f64, tau: f64) -> f64 {
    let e0 = wrap_angle(target - s0);
    let a0 = e0.abs();
    if a0 == 0.0 {
        return wrap_angle(target);
    }
    let a = if tau == 0.0 {
        if rate_max == f64::INFINITY {
            0.0
        } else {
            (a0 - rate_max * t).max(0.0)
        }
    } else {
        let knee = rate_max * tau;
        if a0 > knee {
            let t1 = (a0 - knee) / rate_max;
            if t <= t1 {
                a0 - rate_max * t
            } else {
                knee * (-(t - t1) / tau).exp()
            }
        } else {
            a0 * (-t / tau).exp()
        }
    };
    if a == 0.0 {
        wrap_angle(target)
    } else {
        wrap_angle(target - e0.signum() * a)
    }
}
