//! From per-propeller forces to commands (eq 26, corrected for the known faults) and back to
//! the force the propellers actually produce.
//!
//! Health model of propeller i (`docs/architecture.md`, Plant model; eq 10 and 12 exactly):
//! actual thrust `(1 - e)(f_cmd + df)`, never below 0 (a propeller does not reverse), actual
//! angle `mu_cmd + dmu`, or `mu_stuck` when stuck.

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::{AllocError, PerPropeller};

/// Known health of one propeller (from the fault observer or a fault schedule).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Health {
    /// Efficiency loss e in [0, 1] (eq 12): thrust is scaled by 1 - e; e = 1 is a dead propeller.
    pub e: f64,
    /// Thrust offset df, N (eq 5, 10): actual thrust is (1 - e)(f_cmd + df).
    pub df: f64,
    /// Angle offset dmu, rad (eq 6): actual angle is mu_cmd + dmu.
    pub dmu: f64,
    /// `Some(mu_stuck)`, rad, when the vectoring servo is stuck (eq 7): actual angle is mu_stuck.
    pub stuck: Option<f64>,
}

impl Health {
    /// Check one record: e in [0, 1], every field finite.
    pub(crate) fn check(&self, propeller: usize) -> Result<(), AllocError> {
        let bad = |field, value, reason| {
            Err(AllocError::Health {
                propeller,
                field,
                value,
                reason,
            })
        };
        if !self.e.is_finite() || !(0.0..=1.0).contains(&self.e) {
            return bad("e", self.e, "efficiency loss must be in [0, 1]");
        }
        if !self.df.is_finite() {
            return bad("df", self.df, "thrust offset must be finite");
        }
        if !self.dmu.is_finite() {
            return bad("dmu", self.dmu, "angle offset must be finite");
        }
        if let Some(mu) = self.stuck {
            if !mu.is_finite() {
                return bad("stuck", mu, "stuck angle must be finite");
            }
        }
        Ok(())
    }

    /// Largest actual thrust this propeller can produce, N: `(1 - e)(f_max + df)^+`.
    pub(crate) fn capacity(&self, f_max: f64) -> f64 {
        ((1.0 - self.e) * (f_max + self.df)).max(0.0)
    }

    /// Smallest actual thrust this propeller can produce, N: its thrust floor `(1 - e) df^+`
    /// (at zero command a positive offset still pushes). Never above the capacity.
    pub(crate) fn floor(&self, f_max: f64) -> f64 {
        ((1.0 - self.e) * self.df.max(0.0)).min(self.capacity(f_max))
    }
}

/// Below this fraction of f_max a propeller's capacity counts as zero (dead): its force is set to
/// exactly 0 instead of asking the solver for a cone of radius ~1e-9 f_max, which has no interior.
pub(crate) const DEAD_CAPACITY: f64 = 1e-9;

/// Below this magnitude (fraction of f_max) a force has no meaningful direction: the angle
/// command keeps its previous value instead of following atan2 of rounding noise.
pub(crate) const ZERO_FORCE: f64 = 1e-9;

/// Tolerance (fraction of f_max) above which a clipped thrust command counts as saturated;
/// it absorbs the solver's feasibility tolerance so a solution on the cone is not mistaken for
/// an overshoot, and vice versa.
pub(crate) const SATURATION_TOL: f64 = 1e-6;

/// Wrap an angle to (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    let r = a.rem_euclid(2.0 * PI);
    if r > PI {
        r - 2.0 * PI
    } else {
        r
    }
}

/// Commands and the actual forces they produce.
pub(crate) struct Realised {
    pub y: PerPropeller<[f64; 2]>,
    pub f_cmd: PerPropeller<f64>,
    pub mu_cmd: PerPropeller<f64>,
    /// Some thrust command was clipped to 0 or f_max.
    pub clipped: bool,
    /// Per propeller: its angle command moved by the full `max_turn` or was held (degenerate
    /// rate).
    pub turn_limited: PerPropeller<bool>,
}

/// A rate limit below this, rad, leaves the sector no usable interior: the propeller is held
/// at its previous angle (its force on the half-line there, like a stuck one).
pub const DEGENERATE_TURN: f64 = 1e-9;

/// With a rate limit, a force below this fraction of f_max (1 N of 20 N) does not steer its
/// propeller (see `free_angle`).
pub const TURN_DEADBAND: f64 = 0.05;

/// An angle command that moved by at least `max_turn - TURN_LIMITED_TOL` counts as turn-limited.
const TURN_LIMITED_TOL: f64 = 1e-9;

/// The rate limit on a free propeller's angle command: `mu` (eq 26) clamped to
/// `prev +- max_turn`, the shorter way round; held at `prev` for a degenerate rate. Returns the
/// command and whether the limit binds (the full turn taken, or held). Public for callers that
/// change an allocation's angles afterwards (the controller's identification excitation).
pub fn limit_turn(mu: f64, prev: f64, max_turn: f64) -> (f64, bool) {
    if max_turn < DEGENERATE_TURN {
        return (prev, true);
    }
    let step = wrap_angle(mu - prev);
    if step.abs() > max_turn {
        let limited = prev + max_turn.copysign(step);
        // Wrapping only when needed keeps `prev +- max_turn` exact inside (-pi, pi].
        let limited = if limited > -PI && limited <= PI {
            limited
        } else {
            wrap_angle(limited)
        };
        (limited, true)
    } else {
        (mu, step.abs() >= max_turn - TURN_LIMITED_TOL)
    }
}

/// A free propeller's angle command and the actual thrust wanted along it.
struct Free {
    mu_cmd: f64,
    thrust: f64,
    /// The rate limit binds (see [`Realised::turn_limited`]).
    limited: bool,
}

/// A free propeller's command for the force `y`: eq (26) minus the known angle offset, with
/// the thrust `|y|`. Rate-limited (`max_turn` given):
/// - a force below [`TURN_DEADBAND`] `f_max` does not steer its propeller (the direction of a
///   near-zero force is ill-determined, and following it sweeps the servo back and forth for
///   nothing): the propeller turns toward its force in `preferred` (the unconstrained
///   minimiser) when that is above the deadband and it has no thrust floor, else holds;
/// - the angle is clamped to `prev +- max_turn` ([`limit_turn`]);
/// - whenever the angle is not `y`'s own, the thrust is `y`'s projection on it, `max(0, y . u)`,
///   so no propeller pushes against the force it was given.
fn free_angle(
    i: usize,
    y: [f64; 2],
    h: &Health,
    fmax: f64,
    prev: f64,
    max_turn: Option<f64>,
    preferred: Option<&[f64]>,
) -> Free {
    let t = y[0].hypot(y[1]);
    let own = wrap_angle(y[0].atan2(-y[1]) - h.dmu);
    let Some(m) = max_turn else {
        let mu_cmd = if t > ZERO_FORCE * fmax { own } else { prev };
        return Free {
            mu_cmd,
            thrust: t,
            limited: false,
        };
    };
    let wanted = if t > TURN_DEADBAND * fmax {
        own
    } else {
        idle_angle(i, h, fmax, prev, preferred)
    };
    let (mu_cmd, limited) = limit_turn(wanted, prev, m);
    let thrust = if mu_cmd == own && t > TURN_DEADBAND * fmax {
        t
    } else {
        let (s, c) = (mu_cmd + h.dmu).sin_cos();
        (y[0] * s - y[1] * c).max(0.0)
    };
    Free {
        mu_cmd,
        thrust,
        limited,
    }
}

/// Where a rate-limited free propeller with a force below the deadband points: toward its
/// force in `preferred` when that force is above the deadband and the propeller has no thrust
/// floor (so its angle moves no force of its own), else where it pointed.
fn idle_angle(i: usize, h: &Health, fmax: f64, prev: f64, preferred: Option<&[f64]>) -> f64 {
    let n = preferred.map_or(0, |p| p.len() / 2);
    let floor = h.floor(fmax);
    match preferred {
        Some(p) if floor <= TURN_DEADBAND * fmax && p[i].hypot(p[n + i]) > TURN_DEADBAND * fmax => {
            wrap_angle(p[i].atan2(-p[n + i]) - h.dmu)
        }
        _ => prev,
    }
}

/// Eq (26) with the fault correction, then clipping, then the actual force.
///
/// `target` is in the column order of T, `[H_1..H_n, V_1..V_n]`. For each propeller:
/// - dead (`capacity <= DEAD_CAPACITY f_max`): `f_cmd = 0`, angle unchanged from `prev_mu`
///   (or `mu_stuck`), actual force 0;
/// - stuck at mu_s: the target is projected on the half-line `t (sin mu_s, -cos mu_s)`, t >= 0;
///   `mu_cmd = mu_s` (the servo does not move; commanding where it is keeps the command
///   consistent with the measurement and causes no jump if it frees);
/// - otherwise: `mu_cmd = wrap(atan2(f_H, -f_V) - dmu)` (eq 26 minus the known offset) and the
///   wanted actual thrust is `t = |y|`; for `|y| <= ZERO_FORCE f_max` the angle keeps `prev_mu`.
///
/// With a rate limit `max_turn` (`Some` only in `Qp` with `max_turn < pi`) a free propeller's
/// angle command is then clamped to `prev_mu +- max_turn` (see [`limit_turn`]); when that
/// changes it, the wanted thrust is the target's projection on the clamped direction, `t =
/// max(0, y . (sin a, -cos a))` at the actual angle a, so the bound holds exactly whatever the
/// solver's tolerance or the direction of a tiny force.
///
/// A rate-limited propeller without force (`|y| <= ZERO_FORCE f_max` and no thrust floor, so
/// its angle changes no force) turns toward `preferred` (the unconstrained minimiser, in the
/// column order of T) instead of holding its angle: else a propeller whose sector points where
/// the optimum wants no force would keep zero force, and its angle, for good.
///
/// Then `f_cmd = clamp(t / (1 - e) - df, 0, f_max)` and the actual force is
/// `max(0, (1 - e)(f_cmd + df))` along the actual angle.
pub(crate) fn realise(
    target: &[f64],
    health: &[Health],
    f_max: &[f64],
    prev_mu: &[f64],
    max_turn: Option<f64>,
    preferred: Option<&[f64]>,
) -> Realised {
    let n = health.len();
    let mut out = Realised {
        y: PerPropeller::with_capacity(n),
        f_cmd: PerPropeller::with_capacity(n),
        mu_cmd: PerPropeller::with_capacity(n),
        clipped: false,
        turn_limited: smallvec::smallvec![false; n],
    };
    for i in 0..n {
        let h = &health[i];
        let fmax = f_max[i];
        let (yh, yv) = (target[i], target[n + i]);
        if h.capacity(fmax) <= DEAD_CAPACITY * fmax {
            out.y.push([0.0, 0.0]);
            out.f_cmd.push(0.0);
            out.mu_cmd.push(h.stuck.map_or(prev_mu[i], wrap_angle));
            continue;
        }
        let (thrust, mu_cmd, mu_act) = match h.stuck {
            Some(ms) => {
                let (s, c) = ms.sin_cos();
                let t = (yh * s - yv * c).max(0.0);
                (t, wrap_angle(ms), ms)
            }
            None => {
                let free = free_angle(i, [yh, yv], h, fmax, prev_mu[i], max_turn, preferred);
                out.turn_limited[i] = free.limited;
                (free.thrust, free.mu_cmd, free.mu_cmd + h.dmu)
            }
        };
        let g = 1.0 - h.e;
        let raw = thrust / g - h.df;
        let f = raw.clamp(0.0, fmax);
        if raw > fmax * (1.0 + SATURATION_TOL) || raw < -SATURATION_TOL * fmax {
            out.clipped = true;
        }
        let actual = (g * (f + h.df)).max(0.0);
        // One libm call for both (glibc's sincos equals its sin and cos to the bit).
        let (s, c) = mu_act.sin_cos();
        out.y.push([actual * s, -actual * c]);
        out.f_cmd.push(f);
        out.mu_cmd.push(mu_cmd);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_turn_limit_clamps_the_shorter_way_round() {
        // Inside the limit: unchanged; exactly at it: flagged.
        assert_eq!(limit_turn(0.25, 0.2, 0.1), (0.25, false));
        assert_eq!(limit_turn(0.5, 0.0, 0.5), (0.5, true));
        // From 3.0 to -3.0 is +0.283 the short way (across pi), not -6.
        let (mu, hit) = limit_turn(-3.0, 3.0, 0.1);
        assert!(hit && (mu - 3.1).abs() < 1e-15, "{mu}");
        // Past pi the command wraps to (-pi, pi].
        let (mu, hit) = limit_turn(-3.0, 3.1, 0.1);
        assert!(hit && (mu - (3.2 - 2.0 * PI)).abs() < 1e-15, "{mu}");
        assert!((wrap_angle(mu - 3.1) - 0.1).abs() < 1e-15);
        // Downwards.
        assert_eq!(limit_turn(-1.0, 0.0, 0.3), (-0.3, true));
        // Degenerate: held.
        assert_eq!(limit_turn(1.0, 0.4, 1e-12), (0.4, true));
    }
}
