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
        assert_eq!(idle.mu_cmd[..], [0.0; 4]);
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

#[test]
fn restored_memory_replays_the_same_allocation() {
    // With smoothness on, the result depends on the previous forces: save the memory, allocate,
    // restore into a fresh allocator, allocate again: identical results. Bad memories are
    // refused and change nothing.
    use allocator::{AllocError, Settings};
    let s = Settings::builder(4, 4).smoothness(2.0).build().unwrap();
    let mut a = allocator_with(s.clone());
    a.allocate(Mode::Qp, &[10.0, -5.0, -30.0, 20.0], &healthy())
        .unwrap();
    let saved = a.memory();
    let first = a
        .allocate(Mode::Qp, &[40.0, 10.0, -60.0, 80.0], &healthy())
        .unwrap();
    let mut b = allocator_with(s);
    b.restore_memory(&saved).unwrap();
    let replay = b
        .allocate(Mode::Qp, &[40.0, 10.0, -60.0, 80.0], &healthy())
        .unwrap();
    assert_eq!(first, replay);
    let mut bad = saved.clone();
    bad.mu_prev.pop();
    assert!(matches!(
        b.restore_memory(&bad),
        Err(AllocError::Memory {
            field: "mu_prev",
            ..
        })
    ));
    let mut bad = saved;
    bad.y_prev[2][1] = f64::NAN;
    let before = b.memory();
    assert!(matches!(
        b.restore_memory(&bad),
        Err(AllocError::Memory {
            field: "y_prev",
            ..
        })
    ));
    assert_eq!(b.memory(), before);
}
