//! What the physics lets one see: the Fisher information of the identification model.
//!
//! For one sample with measurement noise `R = diag(M_j accel_noise)^2` the information on
//! `theta` is `J' R^-1 J`, with `J` the Jacobian of [`super::model::linearise`] (4 x 11, rank
//! at most 4). Over a window in which `theta` is constant the informations add; with the prior
//! `P0 = diag(prior_std)^2` the best any unbiased estimator can do is the covariance
//! `(I_window + P0^-1)^-1` (the Cramer-Rao bound with the prior). Its diagonal, square-rooted,
//! is [`ObservabilityWindow::posterior_std`]: a parameter whose bound stays at its prior
//! standard deviation is invisible in that window, one whose bound falls below a tolerance is
//! visible to that tolerance. `control/README.md` derives which parameters are visible in
//! which configurations.

use nalgebra::SMatrix;
use serde::{Deserialize, Serialize};

use super::model::{linearise, Theta, N_THETA};
use super::IdentificationSettings;
use crate::controller::Measurement;
use plant::Command;

type Cov = SMatrix<f64, N_THETA, N_THETA>;

/// The information `J' R^-1 J` of one sample at the parameters `theta` (usually the truth, to
/// ask what the data could show; at the estimate, to ask what the filter is seeing): the
/// state, body accelerations and angles measured now, the command held during the last
/// period. Units: the inverse of the parameters' units squared (1/N^2, 1, (s/m)^2 and mixed).
///
/// The measured accelerations do not enter `J` (only the state, angles and command do), so the
/// information of a sample is known before its acceleration is read. A propeller whose thrust
/// at `theta` is below the settings' `kink_margin` contributes nothing: at (or within a fraction
/// of a newton of) zero thrust its offset is only bounded, and a first-order measure would
/// count the kink as a slope.
pub fn sample_information(
    settings: &IdentificationSettings,
    measurement: &Measurement,
    command: &Command,
    theta: &Theta,
) -> [[f64; N_THETA]; N_THETA] {
    let lin = linearise(
        &settings.nominal,
        &measurement.state,
        &measurement.nu_dot,
        command,
        &measurement.mu,
        theta,
    );
    let mut lin = lin;
    // A propeller within `kink_margin` of zero thrust shows nothing: the information of its
    // kink is not that of a slope (the filter treats it the same way).
    for i in 0..plant::N_PROPELLERS {
        if lin.thrust[i] <= settings.kink_margin {
            for row in lin.jacobian.iter_mut() {
                row[super::model::DF + i] = 0.0;
                row[super::model::E + i] = 0.0;
            }
        }
    }
    let r = settings.noise_variance();
    std::array::from_fn(|a| {
        std::array::from_fn(|b| {
            (0..4)
                .map(|j| lin.jacobian[j][a] * lin.jacobian[j][b] / r[j])
                .sum()
        })
    })
}

/// The information accumulated over a window of samples, and what it allows one to see.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObservabilityWindow {
    /// Sum of the samples' informations.
    pub information: [[f64; N_THETA]; N_THETA],
    /// Samples added.
    pub samples: u64,
}

impl Default for ObservabilityWindow {
    fn default() -> Self {
        Self {
            information: [[0.0; N_THETA]; N_THETA],
            samples: 0,
        }
    }
}

impl ObservabilityWindow {
    /// An empty window.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds one sample's information ([`sample_information`]).
    pub fn add(
        &mut self,
        settings: &IdentificationSettings,
        measurement: &Measurement,
        command: &Command,
        theta: &Theta,
    ) {
        let info = sample_information(settings, measurement, command, theta);
        for (row, add) in self.information.iter_mut().zip(info.iter()) {
            for (x, a) in row.iter_mut().zip(add.iter()) {
                *x += a;
            }
        }
        self.samples += 1;
    }

    /// The lower bound on each parameter's posterior standard deviation over the window,
    /// `sqrt(diag((I + P0^-1)^-1))` with the settings' prior: equal to the prior standard
    /// deviation for a parameter the window says nothing about. Always finite: `I` is
    /// positive semi-definite and `P0^-1` positive definite, so the sum is invertible.
    pub fn posterior_std(&self, settings: &IdentificationSettings) -> [f64; N_THETA] {
        posterior_std(&self.information, &settings.prior_std())
    }

    /// Which parameters the window shows to within `tolerance` (in each parameter's own unit):
    /// `posterior_std < tolerance`.
    pub fn visible(&self, settings: &IdentificationSettings, tolerance: f64) -> [bool; N_THETA] {
        let s = self.posterior_std(settings);
        std::array::from_fn(|k| s[k] < tolerance)
    }
}

/// `sqrt(diag((information + diag(prior_std)^-2)^-1))`, each capped at its prior standard
/// deviation (which the exact value never exceeds); the prior where the inversion fails (it
/// cannot for finite input, see [`ObservabilityWindow::posterior_std`]).
pub fn posterior_std(
    information: &[[f64; N_THETA]; N_THETA],
    prior_std: &[f64; N_THETA],
) -> [f64; N_THETA] {
    let mut a = Cov::from_fn(|r, c| information[r][c]);
    // Scale to unit prior so that the Cholesky factorisation sees a matrix with unit
    // diagonal floor whatever the parameters' units: D (I + P0^-1) D with D = diag(prior_std).
    for r in 0..N_THETA {
        for c in 0..N_THETA {
            a[(r, c)] *= prior_std[r] * prior_std[c];
        }
        a[(r, r)] += 1.0;
    }
    match a.cholesky() {
        Some(ch) => {
            let inv = ch.inverse();
            std::array::from_fn(|k| {
                let v = inv[(k, k)];
                if v.is_finite() {
                    (v.max(0.0).sqrt() * prior_std[k]).min(prior_std[k])
                } else {
                    prior_std[k]
                }
            })
        }
        None => *prior_std,
    }
}
