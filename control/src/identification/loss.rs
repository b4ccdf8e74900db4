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
    /// A test started at the clipped command `f`: its mean is the command, so the samples
    /// that follow regress on the command's deviation from where it was at the start, not on
    /// the command itself (which, from a mean of 0, would test the thrust for an offset).
    pub fn restart(f: f64) -> Self {
        Self {
            mean_f: f,
            score: 0.0,
            variance: 0.0,
        }
    }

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

#[cfg(test)]
mod tests {
    use super::*;

    /// A restarted test regresses on the command's deviation from where it restarted: at a
    /// constant command an innovation of any size (an offset error, which the change detector
    /// and the filter handle) gives no regressor and never fires, while the same innovation
    /// growing with the command's swing (a slope, i.e. a loss) fires.
    #[test]
    fn a_restarted_test_fires_on_a_slope_not_on_an_offset() {
        let u = Vector4::new(0.6, -0.3, 0.5, 0.2);
        let beta = 0.01 / 10.0;
        let mut t = LossTest::restart(20.0);
        for _ in 0..2000 {
            assert!(!t.update(beta, 25.0, 20.0, Some(&u), &(u * 5.0)));
        }
        let mut t = LossTest::restart(10.0);
        let fired = (0..2000).any(|k| {
            let f = 10.0 + (k as f64 * 0.01 * std::f64::consts::PI).sin();
            t.update(beta, 25.0, f, Some(&u), &(u * (2.0 * (f - 10.0))))
        });
        assert!(fired, "a slope is found");
    }
}
