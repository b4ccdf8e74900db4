//! Properties over random demands and fault sets: every command is finite and within its
//! range, the reported forces are what the commands produce through the plant's health model
//! (actual thrust (1 - e) max(f + df, 0) at mu + dmu, or at mu_stuck), stuck forces lie on their
//! half-lines, dead propellers produce nothing, and Qp is never worse than clipped pinv.

mod common;

use std::f64::consts::PI;

use allocator::{AllocStatus, Allocation, Health, Mode, Settings, DEFAULT_EFFORT};
use common::*;
use proptest::prelude::*;

fn health(df_max: f64) -> impl Strategy<Value = Health> {
    (
        prop_oneof![Just(0.0), 0.0..1.0f64, Just(1.0)],
        -5.0..df_max,
        -0.3..0.3f64,
        proptest::option::weighted(0.3, -PI..PI),
    )
        .prop_map(|(e, df, dmu, stuck)| Health { e, df, dmu, stuck })
}

fn demand() -> impl Strategy<Value = Vec<f64>> {
    proptest::collection::vec(-150.0..150.0f64, 4)
}

/// Independent re-derivation of each propeller's actual force from the commands.
fn check_consistent(r: &Allocation, h: &[Health], demand: &[f64]) {
    for (i, hi) in h.iter().enumerate() {
        assert!(r.f_cmd[i].is_finite() && (0.0..=20.0).contains(&r.f_cmd[i]));
        assert!(r.mu_cmd[i] > -PI && r.mu_cmd[i] <= PI);
        let thrust = (1.0 - hi.e) * (r.f_cmd[i] + hi.df).max(0.0);
        let angle = hi.stuck.unwrap_or(r.mu_cmd[i] + hi.dmu);
        let y = [thrust * angle.sin(), -thrust * angle.cos()];
        for k in 0..2 {
            assert!(
                (r.y[i][k] - y[k]).abs() <= 1e-9 * (1.0 + thrust),
                "{i}: {:?} vs {y:?}",
                r.y[i]
            );
        }
        if let Some(mu) = hi.stuck {
            let across = mu.cos() * r.y[i][0] + mu.sin() * r.y[i][1];
            assert!(across.abs() <= 1e-12 * (1.0 + thrust));
        }
        if hi.e == 1.0 {
            assert_eq!(r.y[i], [0.0, 0.0]);
        }
    }
    let t = paper_t();
    let ty = apply_t(&t, &r.y);
    for (a, b) in ty.iter().zip(&r.achieved) {
        assert!((a - b).abs() <= 1e-9 * (1.0 + a.abs()));
    }
    let err = weighted_error(&t, &[1.0; 4], demand, &r.y);
    assert!((err - r.error).abs() <= 1e-9 * (1.0 + err));
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(96))]

    #[test]
    fn commands_are_in_range_and_consistent(f in demand(), h in proptest::collection::vec(health(5.0), 4)) {
        let mut a = paper_allocator();
        for mode in [Mode::Pinv, Mode::Qp] {
            let r = a.allocate(mode, &f, &h).unwrap();
            check_consistent(&r, &h, &f);
        }
    }

    #[test]
    fn qp_is_never_worse_than_clipped_pinv(f in demand(), h in proptest::collection::vec(health(0.0), 4)) {
        // For df <= 0 the clipped pinv forces are Qp-feasible, so J_qp <= J_pinv:
        // err_qp^2 <= err_pinv^2 + eps |y_pinv|^2.
        let mut a = paper_allocator();
        let p = a.allocate(Mode::Pinv, &f, &h).unwrap();
        let q = a.allocate(Mode::Qp, &f, &h).unwrap();
        let effort: f64 = p.y.iter().map(|y| y[0] * y[0] + y[1] * y[1]).sum();
        prop_assert!(!matches!(q.status, AllocStatus::Fallback(_)), "{:?}", q.status);
        prop_assert!(q.error * q.error <= p.error * p.error + DEFAULT_EFFORT * effort + 1e-7,
            "qp {} pinv {}", q.error, p.error);
    }

    #[test]
    fn with_floor_cuts_shortcut_and_clarabel_agree_and_no_floored_force_reverses(
        f0 in demand(), f in demand(), h in proptest::collection::vec(health(5.0), 4)
    ) {
        // Positive offsets: each path makes one call (f0), then the call under test (f), whose
        // floor cuts come from the first call's angles. The first calls agree (same unique
        // optimum), so both see the same cuts, and the optima of the second agree too. Every
        // floored propeller stays on its side: d . y >= floor.
        let t = paper_t();
        let mut fast = paper_allocator();
        let mut slow = allocator_with(Settings::builder(4, 4).shortcut(false).build().unwrap());
        fast.allocate(Mode::Qp, &f0, &h).unwrap();
        slow.allocate(Mode::Qp, &f0, &h).unwrap();
        let before = fast.memory().mu_prev;
        let x = fast.allocate(Mode::Qp, &f, &h).unwrap();
        let y = slow.allocate(Mode::Qp, &f, &h).unwrap();
        let jx = objective(&t, &[1.0; 4], DEFAULT_EFFORT, &f, &x.y);
        let jy = objective(&t, &[1.0; 4], DEFAULT_EFFORT, &f, &y.y);
        prop_assert!((jx - jy).abs() <= 1e-6 * (1.0 + jx), "{:?} {jx} vs {:?} {jy}", x.status, y.status);
        for (i, hi) in h.iter().enumerate() {
            let floor = (1.0 - hi.e) * hi.df;
            if hi.stuck.is_some() || hi.e >= 1.0 || floor <= allocator::CUT_MIN_FLOOR * 20.0
                || matches!(x.status, AllocStatus::Fallback(_))
            {
                continue;
            }
            let a = before[i] + hi.dmu;
            let along = a.sin() * x.y[i][0] - a.cos() * x.y[i][1];
            prop_assert!(along >= floor * (1.0 - 1e-9), "#{i}: {along} < {floor}");
        }
    }

    #[test]
    fn shortcut_and_clarabel_reach_the_same_optimum(f in demand(), h in proptest::collection::vec(health(0.0), 4)) {
        // Both are the unique minimiser of a strictly convex problem; the objective values
        // agree to well within the solver tolerance: 1e-6 relative, plus 1e-6 absolute.
        let t = paper_t();
        let mut fast = paper_allocator();
        let mut slow = allocator_with(Settings::builder(4, 4).shortcut(false).build().unwrap());
        let x = fast.allocate(Mode::Qp, &f, &h).unwrap();
        let y = slow.allocate(Mode::Qp, &f, &h).unwrap();
        let jx = objective(&t, &[1.0; 4], DEFAULT_EFFORT, &f, &x.y);
        let jy = objective(&t, &[1.0; 4], DEFAULT_EFFORT, &f, &y.y);
        prop_assert!((jx - jy).abs() <= 1e-6 * (1.0 + jx), "{:?} {jx} vs {:?} {jy}", x.status, y.status);
    }
}
