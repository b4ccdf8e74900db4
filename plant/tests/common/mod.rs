//! Shared test data: the paper's Fig. 3-7 operating point.

#![allow(dead_code)]

use std::f64::consts::FRAC_PI_2;

use plant::{actuate, Actuation, Command, Faults, Params, PropellerFault};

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

/// The actuation at the Fig. 3 command with `fault` on propeller 1 (default parameters).
pub fn fig3_with_fault_on_1(fault: PropellerFault) -> Actuation {
    actuate(&fig3_command(), &on_propeller_1(fault), &Params::default())
}

/// Asserts that only propeller 1's forces changed, by `dfh` and `dfv`, and that the direct
/// fault forces are `direct`, each to `tol`.
pub fn assert_change_on_1(a: &Actuation, dfh: f64, dfv: f64, direct: &[f64; 4], tol: f64) {
    assert_all_close("df_h", &a.df_h, &[dfh, 0.0, 0.0, 0.0], tol);
    assert_all_close("df_v", &a.df_v, &[dfv, 0.0, 0.0, 0.0], tol);
    assert_all_close("fault_forces", &a.fault_forces, direct, tol);
}
