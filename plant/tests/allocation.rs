//! The constant allocation matrix T (eq 4) maps indirect forces to direct ones: four equal
//! horizontal forces tangent to the hull give a pure yaw moment -4 Rp f, four equal vertical
//! forces give a pure Fz, and Fig. 3's configuration gives a pure Fx of 2 sqrt2 f.

use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2};

use plant::{actuate, allocation_matrix, direct_forces, propeller_forces, Command, Faults, Params};

#[test]
fn t_has_the_paper_entries() {
    let h = FRAC_1_SQRT_2;
    let t = allocation_matrix(2.81);
    assert_eq!(t[0], [h, h, -h, -h, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(t[1], [-h, h, h, -h, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(t[2], [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0]);
    assert_eq!(t[3], [-2.81, -2.81, -2.81, -2.81, 0.0, 0.0, 0.0, 0.0]);
    assert_eq!(Params::default().allocation_matrix(), t);
}

#[test]
fn equal_horizontal_forces_give_pure_yaw() {
    // f_iH = 10 for all i: Fx = sqrt2/2 (10 + 10 - 10 - 10) = 0, Fy = sqrt2/2 (-10 + 10 + 10
    // - 10) = 0, Fz = 0, Mpsi = -2.81 * 40 = -112.4 N m.
    let f = direct_forces(2.81, &[10.0; 4], &[0.0; 4]);
    assert_eq!(f, [0.0, 0.0, 0.0, -112.4]);
    // The same through the actuator: f = 10 N at mu = pi/2 on every propeller.
    let cmd = Command {
        f: [10.0; 4],
        mu: [FRAC_PI_2; 4],
    };
    let a = actuate(&cmd, &Faults::default(), &Params::default());
    for (g, w) in a.forces.iter().zip([0.0, 0.0, 0.0, -112.4]) {
        assert!((g - w).abs() < 1e-12, "{:?}", a.forces);
    }
}

#[test]
fn upright_propellers_give_pure_vertical_thrust() {
    // mu = 0: eq (3) gives (f_H, f_V) = (0, -f); four at 10 N give Fz = -40 N (up, z down).
    assert_eq!(propeller_forces(10.0, 0.0), (0.0, -10.0));
    let cmd = Command {
        f: [10.0; 4],
        mu: [0.0; 4],
    };
    let a = actuate(&cmd, &Faults::default(), &Params::default());
    assert_eq!(a.forces, [0.0, 0.0, -40.0, 0.0]);
    // And mu = pi pushes down: Fz = +40 N.
    let cmd = Command {
        f: [10.0; 4],
        mu: [std::f64::consts::PI; 4],
    };
    let a = actuate(&cmd, &Faults::default(), &Params::default());
    for (g, w) in a.forces.iter().zip([0.0, 0.0, 40.0, 0.0]) {
        assert!((g - w).abs() < 1e-12, "{:?}", a.forces);
    }
}
