//! Shared test data: the paper's Fig. 3-7 operating point.

#![allow(dead_code)]

use std::f64::consts::FRAC_PI_2;

use plant::{Command, Faults, PropellerFault};

/// Fig. 3 condition (section 3.1): f_i = 20 N, mu = (pi/2, pi/2, -pi/2, -pi/2), which pushes
/// the aerostat forward along x only.
pub fn fig3_command() -> Command {
    Command {
        f: [20.0; 4],
        mu: [FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2],
    }
}

/// Faults with `fault` on propeller 1 and the others healthy.
pub fn on_propeller_1(fault: PropellerFault) -> Faults {
    let mut faults = Faults::default();
    faults[0] = fault;
    faults
}

/// Asserts two arrays agree entry by entry to `tol`, naming the entry on failure.
pub fn assert_all_close(what: &str, got: &[f64], want: &[f64], tol: f64) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(
            (g - w).abs() <= tol,
            "{what}[{i}]: got {g}, want {w} (tol {tol})"
        );
    }
}
