//! `Qp` in saturation and with faults: commands stay in [0, f_max], a stuck propeller's force
//! lies on its half-line, a dead one produces nothing, the solution is optimal (checked against
//! an independent projected-gradient solver), never worse than clipped pinv, and axis weights
//! set priorities. Expected numbers are derived by hand in the comments.

mod common;

use std::f64::consts::FRAC_PI_2;

use allocator::{AllocStatus, Health, Mode, Settings, DEFAULT_EFFORT};
use approx::assert_abs_diff_eq;
use common::*;

#[test]
fn lift_beyond_limits_saturates_every_propeller_exactly_at_f_max() {
    // Fz = -100 N asks 25 N of each propeller; the best feasible is 20 N straight up each
    // (f_iV = -20): achieved -80 N. The optimum of 1/2 (sum f_iV + 100)^2 + eps/2 |y|^2 over
    // |y_i| <= 20 is on the boundary at y_i = (0, -20) (the gradient points straight down).
    for mut a in both_paths() {
        let r = a
            .allocate(Mode::Qp, &[0.0, 0.0, -100.0, 0.0], &healthy())
            .unwrap();
        assert!(r.saturated);
        for i in 0..4 {
            assert!((0.0..=20.0).contains(&r.f_cmd[i]));
            assert_abs_diff_eq!(r.f_cmd[i], 20.0, epsilon = 1e-9);
            assert_abs_diff_eq!(r.y[i][1], -20.0, epsilon = 1e-9);
        }
        assert_abs_diff_eq!(r.achieved[2], -80.0, epsilon = 1e-8);
    }
}

#[test]
fn efficiency_loss_and_negative_offset_shrink_the_cone() {
    // e = 0.5 on all: actual thrust at most 0.5 * 20 = 10 N each -> achieved Fz = -40 N with
    // f_cmd = 10 / 0.5 = 20 N. df = -5 on all: at most 20 - 5 = 15 N -> -60 N, f_cmd = 15 + 5.
    let cases = [
        (
            Health {
                e: 0.5,
                ..Health::default()
            },
            -40.0,
        ),
        (
            Health {
                df: -5.0,
                ..Health::default()
            },
            -60.0,
        ),
    ];
    for (h, fz) in cases {
        for mut a in both_paths() {
            let r = a
                .allocate(Mode::Qp, &[0.0, 0.0, -100.0, 0.0], &[h; 4])
                .unwrap();
            for i in 0..4 {
                assert_abs_diff_eq!(r.f_cmd[i], 20.0, epsilon = 1e-9);
            }
            assert_abs_diff_eq!(r.achieved[2], fz, epsilon = 1e-8);
        }
    }
}

#[test]
fn stuck_propeller_force_lies_on_its_half_line() {
    // Propeller 1 stuck at mu = 0.4 (d = (sin 0.4, -cos 0.4)); a demand the healthy fleet could
    // not meet. y_1 must be t d with t >= 0: the component across d, cos(mu) f_H + sin(mu) f_V,
    // is zero up to the rounding of sin/cos (1e-15 relative).
    let mu = 0.4;
    let mut h = healthy();
    h[0].stuck = Some(mu);
    h[2].e = 0.3;
    for mut a in both_paths() {
        for f in [
            [60.0, -20.0, -50.0, 80.0],
            [-30.0, 50.0, 20.0, -120.0],
            [0.0, 0.0, -10.0, 0.0],
        ] {
            let r = a.allocate(Mode::Qp, &f, &h).unwrap();
            let y = r.y[0];
            assert!((mu.cos() * y[0] + mu.sin() * y[1]).abs() <= 1e-14 * (1.0 + y[0].hypot(y[1])));
            assert!(mu.sin() * y[0] - mu.cos() * y[1] >= 0.0);
            assert_eq!(r.mu_cmd[0], mu);
            assert!(r.f_cmd.iter().all(|c| (0.0..=20.0).contains(c)));
        }
    }
}

#[test]
fn stuck_propeller_pointing_where_needed_changes_nothing() {
    // Stuck at mu = 0 the propeller pushes straight up, which is what Fz = -40 asks of it:
    // y_1 = (0, -10), achieved Fz = -40 as for a healthy fleet (to the eps bias:
    // 40 eps / (4 + eps) = 1e-3 N at eps = 1e-4, Sherman-Morrison on the all-ones V row).
    let mut h = healthy();
    h[0].stuck = Some(0.0);
    for mut a in both_paths() {
        let r = a.allocate(Mode::Qp, &[0.0, 0.0, -40.0, 0.0], &h).unwrap();
        assert_abs_diff_eq!(r.y[0][1], -10.0, epsilon = 1e-3);
        assert_abs_diff_eq!(r.achieved[2], -40.0, epsilon = 1.1e-3);
    }
}

#[test]
fn dead_propeller_receives_no_thrust() {
    // e = 1: the propeller is dead whatever its offset. The three others can still make
    // Fz = -30 (10 N each, straight up): bias 30 eps / (3 + eps) = 1e-3 N.
    let mut h = healthy();
    h[1] = Health {
        df: 4.0,
        dmu: 0.2,
        ..dead()
    };
    for mut a in both_paths() {
        for f in [[0.0, 0.0, -30.0, 0.0], [20.0, 20.0, -70.0, 50.0]] {
            assert_no_thrust(&a.allocate(Mode::Qp, &f, &h).unwrap(), 1);
        }
        let r = a.allocate(Mode::Qp, &[0.0, 0.0, -30.0, 0.0], &h).unwrap();
        assert_abs_diff_eq!(r.achieved[2], -30.0, epsilon = 1.1e-3);
        assert_abs_diff_eq!(r.y[0][1], -10.0, epsilon = 1e-3);
    }
}

#[test]
fn optimum_matches_independent_projected_gradient() {
    // FISTA on the same objective and feasible set (tests/common). Its objective gap after k
    // iterations is at most 2 L |y*|^2 / (k + 1)^2 from the start 0, with the step constant
    // L = |T'T + eps I|_F: the H block of T'T has entries Rp^2 +- s^2 +- s^2 (Rp^2 = 7.9, diagonal
    // 8.9) and the V block is all ones, so L is about 36; |y*|^2 <= 4 * 20^2 = 1600. For
    // k = 20000: 2 * 36 * 1600 / 4e8 = 2.9e-4. The Qp objective must lie within that of the
    // reference (above: not optimal; below: not feasible, which is also checked directly).
    let t = paper_t();
    let w = [1.0, 1.0, 1.0, 1.0];
    let mut stuck_h = healthy();
    stuck_h[3].stuck = Some(-2.0);
    stuck_h[1].e = 0.4;
    let cases = [
        ([30.0, 10.0, -70.0, 40.0], healthy()),
        ([50.0, 0.0, -20.0, 0.0], healthy()),
        ([0.0, 0.0, -60.0, 150.0], stuck_h.clone()),
        ([20.0, -30.0, 10.0, -80.0], stuck_h),
    ];
    for (f, h) in cases {
        let radius: Vec<f64> = h.iter().map(|h| (1.0 - h.e) * 20.0).collect();
        let stuck: Vec<Option<f64>> = h.iter().map(|h| h.stuck).collect();
        let reference = projected_gradient(&t, &w, DEFAULT_EFFORT, &f, &radius, &stuck, 20_000);
        let j_ref = objective(&t, &w, DEFAULT_EFFORT, &f, &reference);
        for mut a in both_paths() {
            let r = a.allocate(Mode::Qp, &f, &h).unwrap();
            for (i, p) in r.y.iter().enumerate() {
                assert!(p[0].hypot(p[1]) <= radius[i] * (1.0 + 1e-12));
            }
            let j = objective(&t, &w, DEFAULT_EFFORT, &f, &r.y);
            assert_matches_reference(&r, j, j_ref, 2.9e-4, f);
        }
    }
}

#[test]
fn qp_error_never_exceeds_clipped_pinv() {
    // Clipped pinv's actual forces lie in the Qp feasible set (for df <= 0), so the Qp optimum
    // has J_qp <= J_pinv, i.e. err_qp^2 <= err_pinv^2 + eps |y_pinv|^2 (+ eps |y_qp|^2 dropped).
    let t = paper_t();
    let mut h = healthy();
    h[0].e = 0.3;
    h[2].df = -4.0;
    h[3].stuck = Some(1.2);
    let mut a = paper_allocator();
    for fx in [-60.0, -10.0, 25.0, 70.0] {
        for fz in [-120.0, -30.0, 40.0] {
            for m in [-150.0, 0.0, 90.0] {
                let f = [fx, 0.5 * fx, fz, m];
                let p = a.allocate(Mode::Pinv, &f, &h).unwrap();
                let q = a.allocate(Mode::Qp, &f, &h).unwrap();
                let effort: f64 = p.y.iter().map(|y| y[0] * y[0] + y[1] * y[1]).sum();
                let bound = p.error * p.error + DEFAULT_EFFORT * effort + 1e-9;
                assert!(
                    q.error * q.error <= bound,
                    "{f:?}: qp {} pinv {}",
                    q.error,
                    p.error
                );
                let w = [1.0; 4];
                assert_abs_diff_eq!(q.error, weighted_error(&t, &w, &f, &q.y), epsilon = 1e-9);
            }
        }
    }
}

#[test]
fn raising_an_axis_weight_lowers_its_error() {
    // Lift and yaw compete for the same thrust: Fz = -75 wants every propeller up, Mpsi = 120
    // wants them sideways. Weighted least squares over a convex set: raising w_k can only lower
    // |e_k| (the optimality inequalities of the two solutions, added, give
    // (w'_k - w_k)(e'_k^2 - e_k^2) <= 0); here the trade-off is active, so it drops strictly.
    // Per propeller pinv asks f_V = -75/4 = -18.75 and f_H = -120/(4 Rp) = -10.7: |y| = 21.6.
    let f = [0.0, 0.0, -75.0, 120.0];
    let mut a = paper_allocator();
    let base = a.allocate(Mode::Qp, &f, &healthy()).unwrap();
    a.set_weights(&[1.0, 1.0, 1.0, 100.0]).unwrap();
    let yaw_first = a.allocate(Mode::Qp, &f, &healthy()).unwrap();
    a.set_weights(&[1.0, 1.0, 100.0, 1.0]).unwrap();
    let lift_first = a.allocate(Mode::Qp, &f, &healthy()).unwrap();
    let err = |r: &allocator::Allocation, k: usize| (r.achieved[k] - f[k]).abs();
    assert!(base.saturated);
    assert!(
        err(&yaw_first, 3) < 0.5 * err(&base, 3),
        "{} vs {}",
        err(&yaw_first, 3),
        err(&base, 3)
    );
    assert!(
        err(&lift_first, 2) < 0.5 * err(&base, 2),
        "{} vs {}",
        err(&lift_first, 2),
        err(&base, 2)
    );
}

#[test]
fn fallback_is_feasible_scaled_pinv() {
    // One Clarabel iteration cannot reach Solved, neither in the screening solve, nor in the
    // accurate one, nor in the fresh default-settings solve (three iterations in all): the
    // fallback scales pinv's (0, -25) per propeller
    // by alpha = 20/25 = 0.8, so achieved Fz = -80 N, direction kept.
    let s = Settings::builder(4, 4)
        .shortcut(false)
        .max_iter(1)
        .build()
        .unwrap();
    let mut a = allocator_with(s);
    let r = a
        .allocate(Mode::Qp, &[0.0, 0.0, -100.0, 0.0], &healthy())
        .unwrap();
    match &r.status {
        AllocStatus::Fallback(why) => assert!(why.contains("MaxIterations"), "{why}"),
        other => panic!("expected a fallback, got {other:?}"),
    }
    assert_eq!(r.iterations, 3);
    assert!(r.saturated);
    assert_abs_diff_eq!(r.achieved[2], -80.0, epsilon = 1e-9);
    for c in &r.f_cmd {
        assert_abs_diff_eq!(*c, 20.0, epsilon = 1e-9);
    }
}

#[test]
fn solver_is_rebuilt_only_when_the_stuck_set_changes() {
    let s = Settings::builder(4, 4).shortcut(false).build().unwrap();
    let mut a = allocator_with(s);
    let f = [30.0, 10.0, -70.0, 40.0];
    let mut h = healthy();
    a.allocate(Mode::Qp, &f, &h).unwrap();
    assert_eq!(a.solver_builds(), 1);
    h[0].e = 0.5; // health values change data, not structure
    h[1].df = -2.0;
    a.allocate(Mode::Qp, &f, &h).unwrap();
    a.set_weights(&[2.0, 1.0, 1.0, 1.0]).unwrap();
    a.allocate(Mode::Qp, &f, &h).unwrap();
    assert_eq!(a.solver_builds(), 1);
    h[2].stuck = Some(0.3);
    a.allocate(Mode::Qp, &f, &h).unwrap();
    assert_eq!(a.solver_builds(), 2);
    h[2].stuck = Some(-1.0); // same set, new angle: update in place
    let r = a.allocate(Mode::Qp, &f, &h).unwrap();
    assert_eq!(a.solver_builds(), 2);
    assert_eq!(r.status, AllocStatus::Solved);
    let y = r.y[2];
    assert!(((-1.0f64).cos() * y[0] + (-1.0f64).sin() * y[1]).abs() < 1e-12);
}

#[test]
fn clone_gives_the_same_allocation_and_is_send() {
    fn is_send<T: Send>(_: &T) {}
    let s = Settings::builder(4, 4).shortcut(false).build().unwrap();
    let mut a = allocator_with(s);
    let mut h = healthy();
    h[1].stuck = Some(FRAC_PI_2);
    let f = [20.0, -30.0, -50.0, -80.0];
    let first = a.allocate(Mode::Qp, &f, &h).unwrap();
    let mut b = a.clone();
    is_send(&b);
    // Same previous state (smoothness off, so it does not matter) and same data: same answer.
    assert_eq!(
        b.allocate(Mode::Qp, &f, &h).unwrap(),
        a.allocate(Mode::Qp, &f, &h).unwrap()
    );
    assert_eq!(first.status, AllocStatus::Solved);
}

#[test]
fn smoothness_pulls_towards_the_previous_forces() {
    // V block only (Fz): T_V = 1' (all ones), so the unconstrained minimiser is, by
    // Sherman-Morrison, y_V = (1 Fz + lambda y_prev) / (4 + eps + lambda) per propeller
    // (symmetric). lambda = 4, Fz = -40, y_prev = 0 after reset: y_V = -40 / 8 = -5 (to eps);
    // the second call has y_prev = -5: y_V = (-40 - 20) / 8 = -7.5.
    let s = Settings::builder(4, 4).smoothness(4.0).build().unwrap();
    let mut a = allocator_with(s);
    let f = [0.0, 0.0, -40.0, 0.0];
    let r1 = a.allocate(Mode::Qp, &f, &healthy()).unwrap();
    let r2 = a.allocate(Mode::Qp, &f, &healthy()).unwrap();
    for i in 0..4 {
        assert_abs_diff_eq!(r1.y[i][1], -5.0, epsilon = 1e-3);
        assert_abs_diff_eq!(r2.y[i][1], -7.5, epsilon = 1e-3);
    }
    a.reset();
    let r3 = a.allocate(Mode::Qp, &f, &healthy()).unwrap();
    assert_abs_diff_eq!(r3.y[0][1], -5.0, epsilon = 1e-3);
}

#[test]
fn a_problem_the_tuned_solver_cannot_finish_is_solved_by_the_default_stage() {
    // Found by proptest: a dead propeller and two stuck with small capacities. The tuned
    // solver (no equilibration) runs out of iterations at both tolerances; the fresh
    // default-settings stage solves it, and the polish makes it the exact optimum, which the
    // KKT shortcut also finds (unique minimiser of a strictly convex problem).
    let f = [
        94.59671329758682,
        -134.15362078196333,
        34.50763308089235,
        -98.47331551487254,
    ];
    let h = [
        Health {
            e: 0.2992318090380329,
            df: -4.484290001565339,
            dmu: 0.0,
            stuck: None,
        },
        Health {
            e: 1.0,
            df: 0.0,
            dmu: 0.0,
            stuck: None,
        },
        Health {
            e: 0.813123473714064,
            df: 0.0,
            dmu: 0.0,
            stuck: Some(0.875848475312465),
        },
        Health {
            e: 0.8697939524887354,
            df: 0.0,
            dmu: 0.0,
            stuck: Some(-0.4506850424827303),
        },
    ];
    let [mut fast, mut slow] = both_paths();
    let x = fast.allocate(Mode::Qp, &f, &h).unwrap();
    let y = slow.allocate(Mode::Qp, &f, &h).unwrap();
    assert_eq!(x.status, AllocStatus::Exact);
    assert_eq!(y.status, AllocStatus::Solved, "{:?}", y.status);
    for i in 0..4 {
        for k in 0..2 {
            assert!(
                (x.y[i][k] - y.y[i][k]).abs() < 1e-9,
                "{i}: {:?} vs {:?}",
                x.y[i],
                y.y[i]
            );
        }
    }
}
