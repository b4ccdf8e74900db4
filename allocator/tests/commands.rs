//! Command conventions: angles in (-pi, pi], a propeller asked for no force keeps its previous
//! angle (atan2(0, 0) has no meaning), mode names match the FMU enumeration.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use allocator::{wrap_angle, Mode};
use approx::assert_abs_diff_eq;
use common::*;

#[test]
fn angles_wrap_into_minus_pi_exclusive_to_pi_inclusive() {
    assert_abs_diff_eq!(wrap_angle(1.5 * PI), -FRAC_PI_2, epsilon = 1e-15);
    assert_eq!(wrap_angle(PI), PI);
    assert_eq!(wrap_angle(-PI), PI);
    assert_abs_diff_eq!(wrap_angle(-2.5 * PI), -FRAC_PI_2, epsilon = 1e-15);
    assert_abs_diff_eq!(wrap_angle(7.0), 7.0 - 2.0 * PI, epsilon = 1e-15);
}

#[test]
fn zero_force_keeps_the_previous_angle() {
    // First F = (8, 0, 0, 0): mu = (pi/2, pi/2, -pi/2, -pi/2) (eq 26, see pinv.rs). Then
    // F = 0: every f_i = 0 and the angles stay where they were instead of jumping to
    // atan2(0, -0) = 0; after reset() they restart from 0.
    for mode in [Mode::Pinv, Mode::Qp] {
        let mut a = paper_allocator();
        let first = a.allocate(mode, &[8.0, 0.0, 0.0, 0.0], &healthy()).unwrap();
        let idle = a.allocate(mode, &[0.0; 4], &healthy()).unwrap();
        assert!(idle.f_cmd.iter().all(|f| *f == 0.0));
        assert_eq!(idle.mu_cmd, first.mu_cmd);
        a.reset();
        let idle = a.allocate(mode, &[0.0; 4], &healthy()).unwrap();
        assert_eq!(idle.mu_cmd, vec![0.0; 4]);
    }
}

#[test]
fn mode_names_round_trip() {
    assert_eq!("pinv".parse::<Mode>(), Ok(Mode::Pinv));
    assert_eq!("QP".parse::<Mode>(), Ok(Mode::Qp));
    assert!("lsq".parse::<Mode>().is_err());
    assert_eq!(Mode::Qp.to_string(), "qp");
    assert_eq!(Mode::Pinv.to_string(), "pinv");
}
