//! Control allocation for vectored thrusters (Chen et al., 2022, Section 4.2.2, and
//! `docs/architecture.md`, Allocation).
//!
//! Two modes, chosen per call:
//! - [`Mode::Pinv`]: the paper's eq (25) `f_HV = pinv(T) F`, eq (26) `f_i = |y_i|`,
//!   `mu_i = atan2(f_iH, -f_iV)`, corrected for the known faults and clipped to [0, f_max] the
//!   way a motor driver would;
//! - [`Mode::Qp`]: the convex problem
//!   `min 1/2 (T y - F)' W (T y - F) + 1/2 eps |y|^2 + 1/2 lambda |y - y_prev|^2`
//!   subject to `|y_i| <= (1 - e_i)(f_max_i + df_i)^+` (a second-order cone per propeller) and,
//!   for a stuck propeller, `y_i` on the half-line of its angle, solved by Clarabel; with a
//!   tilt-rate limit ([`SettingsBuilder::max_turn`]) each free propeller's force also stays in
//!   the sector of half-angle `min(max_turn, pi/2)` around its previous direction, and an
//!   optional turn penalty ([`SettingsBuilder::turn_weight`]) adds `w/2 (n_i . y_i)^2`.
//!
//! The allocator knows no plant: T, the limits and the health are data, for any number of
//! propellers. Maths names follow the paper and Clarabel (`T`, `P`, `q`, `A`, `b`).
//!
//! ```
//! use allocator::{Allocator, Health, Mode, Settings, AllocStatus};
//!
//! let s = std::f64::consts::FRAC_1_SQRT_2;
//! let rp = 2.81; // Table 1
//! let t = vec![
//!     vec![s, s, -s, -s, 0.0, 0.0, 0.0, 0.0],
//!     vec![-s, s, s, -s, 0.0, 0.0, 0.0, 0.0],
//!     vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0],
//!     vec![-rp, -rp, -rp, -rp, 0.0, 0.0, 0.0, 0.0],
//! ];
//! let settings = Settings::builder(4, 4).weights(&[1.0, 1.0, 1.0, 10.0]).build()?;
//! let mut alloc = Allocator::new(&t, settings)?;
//! let mut health = [Health::default(); 4];
//! health[1].stuck = Some(0.6);
//! health[2].e = 0.3;
//! let r = alloc.allocate(Mode::Qp, &[30.0, 10.0, -70.0, 40.0], &health)?;
//! assert!(r.saturated && matches!(r.status, AllocStatus::Exact | AllocStatus::Solved));
//! assert!(r.f_cmd.iter().all(|f| (0.0..=20.0).contains(f)));
//! # Ok::<(), allocator::AllocError>(())
//! ```
#![allow(non_snake_case)]

mod allocator;
mod attainable;
mod command;
mod error;
mod input;
mod kkt;
mod qp;
mod settings;

use serde::{Deserialize, Serialize};

/// One value per propeller (or per axis) of an [`Allocation`]: stored inline up to four, the
/// aerostat's count, so that an allocation allocates nothing on the heap; more spill to the
/// heap. Derefs to a slice.
pub type PerPropeller<T> = smallvec::SmallVec<[T; 4]>;

pub use allocator::{AllocStatus, Allocation, Allocator, AllocatorMemory, CUT_MIN_FLOOR};
pub use attainable::{
    Attainable, HeadingChoice, HeadingChooser, HeadingOptions, Margin, MarginStatus,
    BNB_MAX_SOLVES, LOCAL_MAX_AGE, LOCAL_MAX_TURN, MARGIN_TOLERANCE, MAX_MARGIN, MAX_PEAKS,
    PEAK_BAND, SOLVER_CACHE,
};
pub use command::{limit_turn, wrap_angle, Health, DEGENERATE_TURN, TURN_DEADBAND};
pub use error::AllocError;
pub use qp::{QpProblem, OBJECTIVE_SCALE, SCREENING_TOLERANCE};
pub use settings::{
    Settings, SettingsBuilder, DEFAULT_EFFORT, DEFAULT_F_MAX, DEFAULT_MAX_ITER, DEFAULT_TOLERANCE,
};

/// Allocation mode, chosen at run time for each call.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Mode {
    /// Pseudo-inverse, eq (25)-(26), then clipping.
    Pinv,
    /// Clarabel second-order-cone programme with thrust limits, faults and axis weights.
    Qp,
}

impl std::str::FromStr for Mode {
    type Err = String;
    /// `"pinv"` or `"qp"` (the FMU enumeration names; case-insensitive).
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "pinv" => Ok(Mode::Pinv),
            "qp" => Ok(Mode::Qp),
            other => Err(format!(
                "unknown allocation mode {other:?}: expected \"pinv\" or \"qp\""
            )),
        }
    }
}

impl std::fmt::Display for Mode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Mode::Pinv => "pinv",
            Mode::Qp => "qp",
        })
    }
}
