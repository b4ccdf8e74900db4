//! Stuck-angle detection from the measured angles alone (fault type 3, eq 7 and 12).
//!
//! A servo that works moves when its command moves; a stuck one does not (eq 7: its angle is
//! `mu_i0` whatever the command). The detector therefore compares *motions*, never positions:
//! per sample, the wrapped change of the measured angle `dm = wrap(mu_k - mu_{k-1})` against
//! the wrapped change of the command that produced it `dc = wrap(c_{k-1} - c_{k-2})`.
//!
//! - `|dm| > move_tol`: the servo moved, so it is not stuck; the evidence is cleared and so is
//!   the flag (the angle follows again).
//! - `|dm| <= move_tol` and `|dc| > move_tol`: the command moved and the servo did not; the
//!   commanded travel `|dc|` is added to the evidence.
//! - the command did not move either: nothing is learnt; the evidence is kept.
//!
//! The flag is raised when the evidence reaches `travel` radians over at least `samples`
//! samples. Because only wrapped differences are used, a command or an angle that wraps
//! through +-pi moves by its short-way change, and a command that jumps between +pi and -pi
//! (the same physical angle) does not move at all. Because the test is "did it move", not
//! "did it reach the command", a servo that lags its command (a rate limit `mu_rate_max`, a
//! first-order servo) still counts as following as long as it moves by more than `move_tol`
//! per sample while its command moves: set `move_tol` below `mu_rate_max Ts` and above the
//! angle sensor's noise. A constant command never raises the flag (a servo stuck where it is
//! commanded to stay cannot be told from a working one).

use serde::{Deserialize, Serialize};

use super::IdentificationError;
use crate::check::{check_rules, Rule, POSITIVE};

/// Settings of the stuck detector.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StuckSettings {
    /// Smallest change of a measured or commanded angle per sample that counts as motion, rad.
    pub move_tol: f64,
    /// Commanded travel the measured angle must fail to follow before the flag is raised, rad.
    pub travel: f64,
    /// Fewest samples with an unfollowed command move before the flag is raised.
    pub samples: u32,
}

/// Default `move_tol`, rad: 1e-6 rad is far below any servo resolution worth commanding
/// (a 16-bit encoder resolves 1e-4 rad) and far above the rounding of a wrapped double
/// (1e-15 rad); with a noisy angle sensor raise it above the noise.
pub const DEFAULT_MOVE_TOL: f64 = 1e-6;
/// Default `travel`, rad: 0.01 rad (0.6 degrees) of commanded motion that the angle ignores is
/// ten thousand times `move_tol`, so a working servo cannot produce it by accident, and small
/// enough that a loop commanding tenths of a radian per second flags within a fraction of a
/// second.
pub const DEFAULT_TRAVEL: f64 = 0.01;
/// Default `samples`: three samples (0.03 s at Ts = 0.01 s), so that a single sample in which
/// the command's change and an angle-offset step cancel cannot raise the flag.
pub const DEFAULT_SAMPLES: u32 = 3;

impl Default for StuckSettings {
    fn default() -> Self {
        Self {
            move_tol: DEFAULT_MOVE_TOL,
            travel: DEFAULT_TRAVEL,
            samples: DEFAULT_SAMPLES,
        }
    }
}

impl StuckSettings {
    /// Refuses non-finite or non-positive tolerances and zero samples.
    pub fn validate(&self) -> Result<(), IdentificationError> {
        const AT_LEAST_ONE: Rule = Rule {
            holds: |v| v >= 1.0,
            reason: "must be at least 1",
        };
        Ok(check_rules(&[
            ("stuck.move_tol", self.move_tol, POSITIVE),
            ("stuck.travel", self.travel, POSITIVE),
            ("stuck.samples", f64::from(self.samples), AT_LEAST_ONE),
        ])?)
    }
}

/// What the detector remembers of one propeller.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct StuckTracker {
    /// Whether the propeller is flagged stuck.
    pub stuck: bool,
    /// The measured angle of the last sample, rad (the stuck angle while flagged).
    pub angle: f64,
    /// Commanded travel not followed since the angle last moved, rad (the evidence).
    pub unfollowed: f64,
    /// Samples with an unfollowed command move since the angle last moved.
    pub still_samples: u32,
}

impl StuckTracker {
    /// One sample: `dm` the wrapped change of the measured angle, `dc` the wrapped change of
    /// the command behind it (`None` when the command before the last one is unknown).
    pub(crate) fn update(&mut self, settings: &StuckSettings, mu: f64, dm: f64, dc: Option<f64>) {
        self.angle = mu;
        if dm.abs() > settings.move_tol {
            self.stuck = false;
            self.unfollowed = 0.0;
            self.still_samples = 0;
            return;
        }
        if let Some(dc) = dc {
            if dc.abs() > settings.move_tol {
                self.unfollowed += dc.abs();
                self.still_samples = self.still_samples.saturating_add(1);
            }
        }
        if self.unfollowed >= settings.travel && self.still_samples >= settings.samples {
            self.stuck = true;
        }
    }
}
