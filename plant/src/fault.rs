//! Actuator faults of one vectored propeller (section 3): thrust offset, angle offset, angle
//! stuck and efficiency loss, alone or combined.

use serde::{Deserialize, Serialize};

use crate::error::PlantError;
use crate::N_PROPELLERS;

/// The faults of one propeller, as the actuator applies them (eq 10 and 12).
///
/// `Default` is the healthy propeller. With `stuck == false` the propeller produces thrust
/// `(1 - e) max(f + df, 0)` at angle `mu + dmu`; with `stuck == true` the same thrust at angle
/// `mu_stuck`, and `dmu` is ignored (the paper models stuck and non-stuck faults separately,
/// section 3.2). See [`crate::actuate`].
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct PropellerFault {
    /// Thrust offset `Delta f_i`, N (fault type 1).
    pub df: f64,
    /// Angle offset `Delta mu_i`, rad (fault type 2; ignored while stuck).
    pub dmu: f64,
    /// Efficiency loss `e_i` in [0, 1] (fault type 4): the fraction of thrust lost.
    pub e: f64,
    /// Whether the vectoring angle is stuck (fault type 3).
    pub stuck: bool,
    /// The stuck angle `mu_i0`, rad, used while `stuck`.
    pub mu_stuck: f64,
}

impl PropellerFault {
    /// Refuses NaN or infinite `df`, `dmu`, `mu_stuck` (checked even when not stuck, so a
    /// bad value cannot hide until the fault switches on) and `e` outside [0, 1].
    /// `index` is the zero-based propeller index reported in the error.
    pub fn validate(&self, index: usize) -> Result<(), PlantError> {
        let finite = |field: &'static str, value: f64| {
            if value.is_finite() {
                Ok(())
            } else {
                Err(PlantError::InvalidFault {
                    index,
                    field,
                    value,
                    requirement: "finite",
                })
            }
        };
        finite("df", self.df)?;
        finite("dmu", self.dmu)?;
        finite("mu_stuck", self.mu_stuck)?;
        // `contains` is false for NaN, so this also refuses a NaN efficiency loss.
        if !(0.0..=1.0).contains(&self.e) {
            return Err(PlantError::InvalidFault {
                index,
                field: "e",
                value: self.e,
                requirement: "in [0, 1]",
            });
        }
        Ok(())
    }

    /// A pure thrust offset `df` (fault type 1).
    pub fn thrust_offset(df: f64) -> Self {
        PropellerFault {
            df,
            ..Self::default()
        }
    }

    /// A pure angle offset `dmu` (fault type 2).
    pub fn angle_offset(dmu: f64) -> Self {
        PropellerFault {
            dmu,
            ..Self::default()
        }
    }

    /// A pure stuck angle at `mu_stuck` (fault type 3).
    pub fn angle_stuck(mu_stuck: f64) -> Self {
        PropellerFault {
            stuck: true,
            mu_stuck,
            ..Self::default()
        }
    }

    /// A pure efficiency loss `e` (fault type 4).
    pub fn efficiency_loss(e: f64) -> Self {
        PropellerFault {
            e,
            ..Self::default()
        }
    }
}

/// The faults of all four propellers, index `i` for propeller `i + 1`.
pub type Faults = [PropellerFault; N_PROPELLERS];

/// Validates every propeller's fault; the error names the first bad one.
pub fn validate_faults(faults: &Faults) -> Result<(), PlantError> {
    faults
        .iter()
        .enumerate()
        .try_for_each(|(i, fault)| fault.validate(i))
}
