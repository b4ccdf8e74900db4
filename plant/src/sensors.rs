//! Accelerometer noise: white Gaussian noise of a given standard deviation on the measured body
//! accelerations `udot vdot wdot rdot`, deterministic for a seed, one sample per plant step and
//! held between steps (so reading the outputs twice reads the same noise).
//!
//! The generator is splitmix64 (its 64-bit state is the whole state, so a saved state replays
//! the same noise), Gaussians by the Box-Muller transform.

use serde::{Deserialize, Serialize};

use crate::error::PlantError;

/// The increment of the splitmix64 generator per draw.
const GOLDEN: u64 = 0x9E37_79B9_7F4A_7C15;

/// The accelerometer: noise standard deviation and seed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct AccelNoise {
    /// Standard deviation of the white noise on `udot vdot wdot` (m/s^2) and `rdot` (rad/s^2);
    /// 0 (the default) is a perfect accelerometer.
    pub std: f64,
    /// Seed of the noise sequence.
    pub seed: u64,
}

impl AccelNoise {
    /// Refuses a negative or non-finite standard deviation.
    pub fn validate(&self) -> Result<(), PlantError> {
        if self.std.is_finite() && self.std >= 0.0 {
            Ok(())
        } else {
            Err(PlantError::InvalidParameter {
                field: "accel_noise",
                value: self.std,
                requirement: "finite and >= 0",
            })
        }
    }
}

/// The noise generator's state and the sample it holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct NoiseState {
    /// splitmix64 state.
    pub rng: u64,
    /// The noise added to the accelerations now, m/s^2 and rad/s^2.
    pub sample: [f64; 4],
}

impl NoiseState {
    /// The state after the first draw of `noise` (the sample at time 0).
    pub fn new(noise: &AccelNoise) -> Self {
        let mut s = Self {
            rng: noise.seed,
            sample: [0.0; 4],
        };
        s.draw(noise.std);
        s
    }

    /// Draws the next sample (all zero when `std` is 0, the generator still advancing).
    pub fn draw(&mut self, std: f64) {
        if std == 0.0 {
            // The generator advances as the four uniforms below would make it (splitmix64 adds
            // its constant per draw), without the logarithms and sines of Box-Muller.
            self.rng = self.rng.wrapping_add(GOLDEN.wrapping_mul(4));
            self.sample = [0.0; 4];
            return;
        }
        let (a, b) = self.normal_pair();
        let (c, d) = self.normal_pair();
        self.sample = [a, b, c, d].map(|z| std * z);
    }

    /// Refuses a held sample that is not finite (a forged saved state).
    pub fn validate(&self) -> Result<(), PlantError> {
        match self.sample.iter().find(|x| !x.is_finite()) {
            Some(&value) => Err(PlantError::InvalidParameter {
                field: "noise sample",
                value,
                requirement: "finite",
            }),
            None => Ok(()),
        }
    }

    fn next_u64(&mut self) -> u64 {
        self.rng = self.rng.wrapping_add(GOLDEN);
        let mut z = self.rng;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Two independent standard normals (Box-Muller; the first uniform is in (0, 1], so its
    /// logarithm is finite).
    fn normal_pair(&mut self) -> (f64, f64) {
        let unit = |x: u64| (x >> 11) as f64 / (1u64 << 53) as f64;
        let u1 = 1.0 - unit(self.next_u64());
        let u2 = unit(self.next_u64());
        let r = (-2.0 * u1.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * u2).sin_cos();
        (r * c, r * s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// std 0 skips Box-Muller but must leave the stream where four uniforms leave it, so a
    /// saved state continues the same sequence whatever the noise level.
    #[test]
    fn a_silent_accelerometer_advances_the_generator_as_a_noisy_one() {
        let (mut quiet, mut noisy) = (
            NoiseState::new(&AccelNoise { std: 0.0, seed: 11 }),
            NoiseState::new(&AccelNoise { std: 1.0, seed: 11 }),
        );
        for _ in 0..5 {
            quiet.draw(0.0);
            noisy.draw(1.0);
            assert_eq!(quiet.sample, [0.0; 4]);
            assert_eq!(quiet.rng, noisy.rng);
        }
    }

    /// Sample moments of 40 000 draws match a standard normal within their sampling error
    /// (the mean's standard error is 1/sqrt(160 000) = 0.0025, the variance's sqrt(2/160 000)
    /// = 0.0035: bounds of four standard errors), the four components are uncorrelated, and
    /// the same seed gives the same sequence.
    #[test]
    fn draws_are_standard_normal_and_reproducible() {
        let mut s = NoiseState::new(&AccelNoise { std: 1.0, seed: 7 });
        let (mut sum, mut sq, mut cross) = (0.0, 0.0, 0.0);
        let n = 40_000;
        for _ in 0..n {
            s.draw(1.0);
            sum += s.sample.iter().sum::<f64>();
            sq += s.sample.iter().map(|x| x * x).sum::<f64>();
            cross += s.sample[0] * s.sample[1] + s.sample[2] * s.sample[3];
        }
        let m = f64::from(4 * n);
        assert!((sum / m).abs() < 0.01, "mean {}", sum / m);
        assert!((sq / m - 1.0).abs() < 0.014, "variance {}", sq / m);
        assert!(
            (cross / (m / 2.0)).abs() < 0.02,
            "correlation {}",
            cross / (m / 2.0)
        );
        let a = NoiseState::new(&AccelNoise { std: 0.5, seed: 3 });
        let b = NoiseState::new(&AccelNoise { std: 0.5, seed: 3 });
        assert_eq!(a, b);
        assert_ne!(a, NoiseState::new(&AccelNoise { std: 0.5, seed: 4 }));
        assert_eq!(
            NoiseState::new(&AccelNoise { std: 0.0, seed: 3 }).sample,
            [0.0; 4]
        );
    }
}
