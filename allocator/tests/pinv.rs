//! `Pinv` mode: eq (25) `f_HV = pinv(T) F`, eq (26), the known-fault correction and clipping.
//! Invariant: within the thrust limits the achieved force equals the demand; beyond them the
//! commands are clipped to [0, f_max] and `achieved` is what the clipped commands produce.
//!
//! Hand derivation used throughout: the rows of the paper's T are mutually orthogonal with
//! squared norms 2, 2, 4 and 4 Rp^2, so pinv(T) = T' diag(1/2, 1/2, 1/4, 1/(4 Rp^2)) and
//! f_iV = Fz / 4, f_H = (s/2)(Fx (1,1,-1,-1) + Fy (-1,1,1,-1)) - Mpsi/(4 Rp) (1,1,1,1).

mod common;

use std::f64::consts::{FRAC_PI_2, SQRT_2};

use allocator::{AllocStatus, Health, Mode};
use approx::assert_abs_diff_eq;
use common::*;

#[test]
fn forward_push_matches_eq_25_26_by_hand() {
    // F = (8, 0, 0, 0): f_H = (s/2) 8 (1,1,-1,-1) = 2 sqrt 2 (1,1,-1,-1), f_V = 0, so
    // f_i = 2 sqrt 2 and mu = atan2(+-2 sqrt 2, 0) = (pi/2, pi/2, -pi/2, -pi/2): the paper's
    // forward configuration (Section 3, mu1 = mu2 = pi/2, mu3 = mu4 = -pi/2).
    let mut a = paper_allocator();
    let r = a
        .allocate(Mode::Pinv, &[8.0, 0.0, 0.0, 0.0], &healthy())
        .unwrap();
    assert_eq!(r.status, AllocStatus::Pinv);
    for i in 0..4 {
        assert_abs_diff_eq!(r.f_cmd[i], 2.0 * SQRT_2, epsilon = 1e-12);
    }
    let mu = [FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2];
    for (got, want) in r.mu_cmd.iter().zip(mu) {
        assert_abs_diff_eq!(*got, want, epsilon = 1e-12);
    }
    for (a, f) in r.achieved.iter().zip([8.0, 0.0, 0.0, 0.0]) {
        assert_abs_diff_eq!(*a, f, epsilon = 1e-12);
    }
    assert_abs_diff_eq!(r.error, 0.0, epsilon = 1e-12);
    assert!(!r.saturated);
    assert_eq!(r.iterations, 0);
}

#[test]
fn lift_beyond_f_max_is_clipped_and_reported() {
    // Fz = -100 N (z down): f_iV = -25 N each, f_i = 25 > 20 N, clipped to 20, mu = 0;
    // achieved Fz = -80 N, error = 20 N with W = I.
    let mut a = paper_allocator();
    let r = a
        .allocate(Mode::Pinv, &[0.0, 0.0, -100.0, 0.0], &healthy())
        .unwrap();
    for i in 0..4 {
        assert_eq!(r.f_cmd[i], 20.0);
        assert_abs_diff_eq!(r.mu_cmd[i], 0.0, epsilon = 1e-15);
        assert_abs_diff_eq!(r.y[i][1], -20.0, epsilon = 1e-12);
    }
    assert_abs_diff_eq!(r.achieved[2], -80.0, epsilon = 1e-12);
    assert_abs_diff_eq!(r.error, 20.0, epsilon = 1e-12);
    assert!(r.saturated);
}

#[test]
fn known_faults_are_corrected_in_the_commands() {
    // Fz = -40: every propeller must really produce f_iV = -10 N (mu = 0).
    // Propeller 1, e = 0.5: (1 - 0.5) f_cmd = 10  =>  f_cmd = 20.
    // Propeller 2, df = 2: f_cmd + 2 = 10  =>  f_cmd = 8.
    // Propeller 3, dmu = 0.1: mu_cmd + 0.1 = 0  =>  mu_cmd = -0.1.
    let mut h = healthy();
    h[0].e = 0.5;
    h[1].df = 2.0;
    h[2].dmu = 0.1;
    let mut a = paper_allocator();
    let r = a.allocate(Mode::Pinv, &[0.0, 0.0, -40.0, 0.0], &h).unwrap();
    assert_abs_diff_eq!(r.f_cmd[0], 20.0, epsilon = 1e-12);
    assert_abs_diff_eq!(r.f_cmd[1], 8.0, epsilon = 1e-12);
    assert_abs_diff_eq!(r.f_cmd[2], 10.0, epsilon = 1e-12);
    assert_abs_diff_eq!(r.mu_cmd[2], -0.1, epsilon = 1e-12);
    assert_abs_diff_eq!(r.achieved[2], -40.0, epsilon = 1e-12);
    assert_abs_diff_eq!(r.error, 0.0, epsilon = 1e-12);
}

#[test]
fn stuck_propeller_force_goes_where_it_is_stuck() {
    // Propeller 1 stuck horizontal (mu = pi/2, d = (1, 0)); pinv asks it for (0, -10) under
    // Fz = -40. Projection on its half-line: t = d . y = 0, so f_cmd = 0 and it contributes
    // nothing; achieved Fz = -30 N, error 10 N.
    let mut h = healthy();
    h[0].stuck = Some(FRAC_PI_2);
    let mut a = paper_allocator();
    let r = a.allocate(Mode::Pinv, &[0.0, 0.0, -40.0, 0.0], &h).unwrap();
    // cos(pi/2) rounds to 6e-17 in f64, hence the tolerance.
    assert_abs_diff_eq!(r.f_cmd[0], 0.0, epsilon = 1e-12);
    assert_abs_diff_eq!(r.mu_cmd[0], FRAC_PI_2, epsilon = 1e-15);
    assert_abs_diff_eq!(r.achieved[2], -30.0, epsilon = 1e-12);
    assert_abs_diff_eq!(r.error, 10.0, epsilon = 1e-12);
}

#[test]
fn dead_propeller_gets_no_thrust_in_pinv() {
    // e = 1: (1 - e) f = 0 whatever f is, so the command is 0 and the force is 0; the other
    // three still give f_iV = -10 N each: achieved Fz = -30 N.
    let mut h = healthy();
    h[3] = Health { df: 3.0, ..dead() };
    let mut a = paper_allocator();
    let r = a.allocate(Mode::Pinv, &[0.0, 0.0, -40.0, 0.0], &h).unwrap();
    assert_no_thrust(&r, 3);
    assert_abs_diff_eq!(r.achieved[2], -30.0, epsilon = 1e-12);
}
