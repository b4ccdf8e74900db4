//! How a rate-limited `Qp` steers propellers with little or no force (`TURN_DEADBAND`): a force
//! below 5 % of f_max does not steer its propeller; a propeller given no force turns toward
//! where the unconstrained minimiser wants it, so that a sector that points the wrong way does
//! not keep the propeller idle for good; and every bound holds for forces around the deadband.

mod common;

use allocator::{
    wrap_angle, Allocator, AllocatorMemory, Health, Mode, Settings, DEFAULT_EFFORT, TURN_DEADBAND,
};
use common::*;

const F_MAX: f64 = 20.0;

fn limited(max_turn: f64) -> Allocator {
    allocator_with(Settings::builder(4, 4).max_turn(max_turn).build().unwrap())
}

fn set_mu_prev(a: &mut Allocator, mu_prev: &[f64]) {
    a.restore_memory(&AllocatorMemory {
        y_prev: vec![[0.0, 0.0]; mu_prev.len()],
        mu_prev: mu_prev.to_vec(),
    })
    .unwrap();
}

#[test]
fn a_propeller_pointing_away_turns_toward_the_unconstrained_optimum() {
    // Demand 8 N up (Fz = -8, z down): the unconstrained minimiser gives each propeller 2 N
    // straight up (mu = 0). Propeller 1 points at 3.0 rad (almost down) and may turn 0.1 rad:
    // every force in its sector pushes down (cos 2.9 < 0), so the optimum gives it none, and
    // it turns the shorter way toward 0, to exactly 2.9 rad, with zero thrust.
    let mut a = limited(0.1);
    set_mu_prev(&mut a, &[3.0, 0.0, 0.0, 0.0]);
    let r = a
        .allocate(Mode::Qp, &[0.0, 0.0, -8.0, 0.0], &[Health::default(); 4])
        .unwrap();
    assert_eq!(r.mu_cmd[0], 2.9);
    assert!(r.turn_limited[0]);
    assert_eq!(r.y[0], [0.0, 0.0], "no force while it turns");
    // The three others hold Fz: each at most f_max, straight up.
    for i in 1..4 {
        assert_eq!(r.mu_cmd[i], 0.0);
        assert!(r.f_cmd[i] > 2.0 && r.f_cmd[i] <= F_MAX);
    }
    // Thirty calls later it has turned 3.0 rad and joined the others.
    for _ in 0..30 {
        a.allocate(Mode::Qp, &[0.0, 0.0, -8.0, 0.0], &[Health::default(); 4])
            .unwrap();
    }
    let r = a
        .allocate(Mode::Qp, &[0.0, 0.0, -8.0, 0.0], &[Health::default(); 4])
        .unwrap();
    assert!(r.mu_cmd[0].abs() < 1e-9, "{}", r.mu_cmd[0]);
    assert!((r.f_cmd[0] - 2.0).abs() < 1e-3, "{}", r.f_cmd[0]);
}

#[test]
fn a_force_below_the_deadband_does_not_steer_its_propeller() {
    // Demand 2 N up: 0.5 N per propeller, below the deadband (1 N of 20 N), and so is the
    // unconstrained minimiser's force: propellers at 0.05 rad hold their angle and deliver
    // the projection of their force on it. The force is straight up, 2 / (4 + eps) N each (the
    // effort term eps |y|^2 with the vertical block of T'T the all-ones matrix, eigenvalue 4
    // along (1, 1, 1, 1)), so the thrust is 2 cos(0.05) / (4 + eps).
    assert_eq!(TURN_DEADBAND * F_MAX, 1.0);
    let mut a = limited(0.1);
    let prev = [0.05, -0.05, 0.05, -0.05];
    set_mu_prev(&mut a, &prev);
    let r = a
        .allocate(Mode::Qp, &[0.0, 0.0, -2.0, 0.0], &[Health::default(); 4])
        .unwrap();
    for (i, &p) in prev.iter().enumerate() {
        assert_eq!(r.mu_cmd[i], p);
        assert!(!r.turn_limited[i]);
        let expected = 2.0 * 0.05f64.cos() / (4.0 + DEFAULT_EFFORT);
        assert!(
            (r.f_cmd[i] - expected).abs() < 1e-9,
            "{} vs {expected}",
            r.f_cmd[i]
        );
    }
    // Without a rate limit the same forces steer their propellers straight up (eq 26).
    let mut free = allocator_with(Settings::builder(4, 4).build().unwrap());
    set_mu_prev(&mut free, &prev);
    let r = free
        .allocate(Mode::Qp, &[0.0, 0.0, -2.0, 0.0], &[Health::default(); 4])
        .unwrap();
    assert!(r.mu_cmd.iter().all(|m| m.abs() < 1e-9), "{:?}", r.mu_cmd);
}

#[test]
fn small_demands_in_narrow_sectors_keep_every_bound() {
    // Random small demands (forces around the deadband) and previous angles: every thrust in
    // [0, f_max], every angle within 0.05 rad of the previous one, every number finite.
    let mut seed = 7u64;
    let mut next = move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..300 {
        let mut a = limited(0.05);
        let prev: Vec<f64> = (0..4).map(|_| wrap_angle(6.3 * next())).collect();
        set_mu_prev(&mut a, &prev);
        let demand: Vec<f64> = (0..4).map(|_| 6.0 * (next() - 0.5)).collect();
        let r = a
            .allocate(Mode::Qp, &demand, &[Health::default(); 4])
            .unwrap();
        for (i, &p) in prev.iter().enumerate() {
            assert!(r.f_cmd[i] >= 0.0 && r.f_cmd[i] <= F_MAX, "{}", r.f_cmd[i]);
            assert!(wrap_angle(r.mu_cmd[i] - p).abs() <= 0.05 + 1e-9);
            assert!(r.y[i].iter().all(|v| v.is_finite()));
        }
    }
}
