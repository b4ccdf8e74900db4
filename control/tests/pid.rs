//! The PID law of eq (22) and the body-frame force of eq (23), checked against values worked
//! out by hand.

use std::f64::consts::{FRAC_PI_2, PI};

use control::{body_force, Gains, Pid, YawMode};
use plant::Params;

#[test]
fn paper_gains_are_the_defaults() {
    let g = Gains::default();
    assert_eq!(g.kp, [0.1, 0.1, 0.05, 1.0]);
    assert_eq!(g.ki, [0.0, 0.0, 0.0, 0.05]);
    assert_eq!(g.kd, [1.0, 1.0, 1.0, 2.0]);
}

#[test]
fn initial_acceleration_toward_the_paper_target() {
    // At rest at the origin, target (-20, -10, 30, 0): a = kp e = (-2, -1, 1.5, 0) m/s^2.
    let mut pid = Pid::default();
    let a = pid.acceleration(
        &Gains::default(),
        &[-20.0, -10.0, 30.0, 0.0],
        &[0.0; 4],
        &[0.0; 4],
        0.01,
        [true; 4],
    );
    let expected = [-2.0, -1.0, 1.5, 0.0];
    for j in 0..4 {
        assert!((a[j] - expected[j]).abs() < 1e-15);
    }
}

#[test]
fn derivative_acts_on_the_measured_rate_and_integral_accumulates() {
    let gains = Gains::default();
    let mut pid = Pid::default();
    // yaw error 0.2 rad, yaw rate 0.1 rad/s, two samples of 0.5 s:
    // integral = 0.2, then 0.4; a_psi = 1 * 0.2 - 2 * 0.1 + 0.05 * integral.
    let eta = [0.0, 0.0, 0.0, -0.2];
    let rate = [0.0, 0.0, 0.0, 0.1];
    let a1 = pid.acceleration(&gains, &[0.0; 4], &eta, &rate, 0.5, [true; 4]);
    assert!((a1[3] - (0.2 - 0.2 + 0.05 * 0.1)).abs() < 1e-15);
    let a2 = pid.acceleration(&gains, &[0.0; 4], &eta, &rate, 0.5, [true; 4]);
    assert!((a2[3] - (0.05 * 0.2)).abs() < 1e-15);
    // Anti-windup: a frozen integrator keeps 0.2.
    let a3 = pid.acceleration(
        &gains,
        &[0.0; 4],
        &eta,
        &rate,
        0.5,
        [true, true, true, false],
    );
    assert!((a3[3] - (0.05 * 0.2)).abs() < 1e-15);
}

#[test]
fn yaw_error_takes_the_short_way_round() {
    // psi = 2 pi - 0.1 (one turn done, 0.1 rad short of the target 0): error +0.1, not -6.18.
    let mut pid = Pid::default();
    let a = pid.acceleration(
        &Gains::default(),
        &[0.0; 4],
        &[0.0, 0.0, 0.0, 2.0 * PI - 0.1],
        &[0.0; 4],
        0.01,
        [false; 4],
    );
    assert!((a[3] - 0.1).abs() < 1e-12, "{}", a[3]);
}

#[test]
fn yaw_toward_target_faces_the_bearing() {
    // Target at (-20, -10) from the origin: bearing atan2(-10, -20) = -2.6779 rad.
    let mut pid = Pid::default();
    let psi_c = pid.yaw_command(YawMode::TowardTarget, &[-20.0, -10.0, 30.0, 0.0], &[0.0; 4]);
    assert!((psi_c - (-10.0f64).atan2(-20.0)).abs() < 1e-15);
    // Within 1 m of the target the last bearing is kept.
    let near = pid.yaw_command(
        YawMode::TowardTarget,
        &[-20.0, -10.0, 30.0, 0.0],
        &[-19.5, -10.2, 0.0, 0.0],
    );
    assert_eq!(near, psi_c);
    assert_eq!(
        pid.yaw_command(YawMode::Fixed, &[1.0, 2.0, 3.0, 0.4], &[0.0; 4]),
        0.4
    );
}

#[test]
fn body_force_rotates_by_minus_psi_and_scales_by_the_mass_matrix() {
    // Eq (23) at psi = pi/2: the inertial x axis is the body's -y axis, so a = (1, 0, 0, 0)
    // needs U = (0, -(m + m22), 0, 0) = (0, -82.8147, 0, 0).
    let m = Params::default().mass_diag();
    let u = body_force(&m, FRAC_PI_2, &[1.0, 0.0, 0.0, 0.0]);
    assert!(u[0].abs() < 1e-12);
    assert!((u[1] + 82.8147).abs() < 1e-9);
    // Vertical and yaw pass through: (m + m33) 2 = 221.9042, (Iz + m66) 0.5 = 17.29705.
    let u = body_force(&m, 1.0, &[0.0, 0.0, 2.0, 0.5]);
    assert!((u[2] - 221.9042).abs() < 1e-9 && (u[3] - 17.29705).abs() < 1e-9);
}

#[test]
fn negative_gain_is_refused_by_name() {
    let mut g = Gains::default();
    g.kd[2] = -1.0;
    let err = g.validate().unwrap_err().to_string();
    assert!(err.contains("kd[3]"), "{err}");
}
