//! Plant model of the multi-vectored-propeller aerostat (Chen et al., 2022, sections 2-3).
//!
//! - [`Params`]: Table 1 and the terms the paper leaves out (`docs/architecture.md`, Plant
//!   model), validated.
//! - [`propeller_forces`] (eq 3), [`allocation_matrix`] `T` (eq 4), [`actuate`]: actuator
//!   limits and the four fault types applied exactly (eq 9, 10, 12).
//! - [`linearised`]: the paper's fault-force formulas (eq 5-8, 11, 13, 16) for comparison.
//! - [`derivatives`] (eq 1-2 with [`dynamics`] force terms), [`rk4_step`], and [`Aerostat`],
//!   the stepped plant with its actuators;
//! - [`servo`]: the vectoring servos, rate-limited and lagged (instantaneous by default).
//!
//! Units are SI; angles in rad; the inertial z axis points down, so `mu = 0` pushes up.
//!
//! ```
//! use std::f64::consts::FRAC_PI_2;
//! use plant::{Aerostat, Command, Faults, Params, PropellerFault, State};
//!
//! let mut plant = Aerostat::new(Params::default(), State::default())?;
//! // Fig. 3: all propellers at 20 N pointing along +-x; propeller 1 gives 10 N too much.
//! let cmd = Command { f: [20.0; 4], mu: [FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2] };
//! let mut faults = Faults::default();
//! faults[0] = PropellerFault::thrust_offset(10.0);
//! let act = plant.step(&cmd, &faults, &[0.0; 3], 0.01)?;
//! // Eq (5) through T: dFx = sqrt2/2 * 10, dMpsi = -Rp * 10.
//! assert!((act.fault_forces[0] - 7.0710678).abs() < 1e-6);
//! assert!((act.fault_forces[3] + 28.1).abs() < 1e-9);
//! assert!(plant.state().nu[0] > 0.0);
//! # Ok::<(), plant::PlantError>(())
//! ```

pub mod aerostat;
pub mod dynamics;
pub mod error;
pub mod fault;
pub mod linearised;
pub mod params;
pub mod propeller;
pub mod sensors;
pub mod servo;

pub use aerostat::Aerostat;
pub use dynamics::{derivatives, rk4_step, Dynamics, State};
pub use error::PlantError;
pub use fault::{Faults, PropellerFault};
pub use params::Params;
pub use propeller::{
    actuate, allocation_matrix, direct_forces, propeller_forces, unit_forces, wrap_angle,
    Actuation, Command,
};
pub use sensors::{AccelNoise, NoiseState};
pub use servo::{servo_angle, Servo};

/// Number of vectored propellers.
pub const N_PROPELLERS: usize = 4;
