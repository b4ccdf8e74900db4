//! A per-propeller test for a change of efficiency (a new loss), which the whole-innovation
//! change detector misses: a loss `de` of a propeller at thrust `a` moves its force by only
//! `a de` (0.3 N for 30 % of 1 N), and the filter, which believes the loss it has learnt,
//! soon explains that as a change of offset. What an offset cannot explain is the slope: while
//! the command varies (the excitation varies it on purpose), the innovation along the
//! propeller's direction follows the command's deviation from its mean,
//! `nu = dg (f - f_mean) b_i + noise`.
//!
//! The test is the score test of that regression over a moving window: with the whitened
//! regressor `h = (f - f_mean) L^-1 b_i` (`S = L L'`, only while the gain learns) and the
//! whitened innovation `w = L^-1 nu`, the score `s = EMA(h' w)` has, under no change, the
//! variance `v` of the same moving average of white terms of variance `h' h`, which is
//! tracked exactly (`v <- (1 - beta)^2 v + beta^2 h'h`, so the window's start does not inflate
//! it). The test fires when `s^2 / v` exceeds its threshold (chi-square with one degree of
//! freedom) and then starts again.

use nalgebra::Vector4;
use serde::{Deserialize, Serialize};

/// The loss test of one propeller.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LossTest {
    /// Moving average of the clipped thrust command, N.
    pub mean_f: f64,
    /// Moving average of the score `h' w`.
    pub score: f64,
    /// Its variance under no change.
    pub variance: f64,
}

impl LossTest {
    /// One sample: the clipped command `f`, the whitened thrust column `u = L^-1 Phi b_i`
    /// (`None` while the gain does not learn), the whitened innovation `w`, the window's
    /// weight `beta`; true when the test fires (`s^2 / v > threshold`).
    pub fn update(
        &mut self,
        beta: f64,
        threshold: f64,
        f: f64,
        u: Option<&Vector4<f64>>,
        w: &Vector4<f64>,
    ) -> bool {
        self.mean_f += beta * (f - self.mean_f);
        let (r, q) = match u {
            Some(u) => {
                let d = f - self.mean_f;
                (d * u.dot(w), d * d * u.norm_squared())
            }
            None => (0.0, 0.0),
        };
        self.score += beta * (r - self.score);
        self.variance = (1.0 - beta).powi(2) * self.variance + beta * beta * q;
        let fired = self.variance > 0.0 && self.score * self.score > threshold * self.variance;
        if fired || !(self.score.is_finite() && self.variance.is_finite()) {
            self.score = 0.0;
            self.variance = 0.0;
        }
        if !self.mean_f.is_finite() {
            self.mean_f = f;
        }
        fired
    }
}
