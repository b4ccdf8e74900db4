//! The allocator knows no plant: any effectiveness matrix and number of propellers works.
//! Invariants: a single propeller with T = I is the projection of the demand on its disk; a
//! random six-propeller, three-axis layout reaches the independent projected-gradient optimum.

mod common;

use allocator::{AllocStatus, Allocator, Health, Mode, Settings, DEFAULT_EFFORT};
use approx::assert_abs_diff_eq;
use common::*;

#[test]
fn single_propeller_projects_the_demand_on_its_disk() {
    // T = I (axes = the propeller's own H and V). min 1/2 |y - F|^2 + eps/2 |y|^2, |y| <= 20:
    // unconstrained y = F / (1 + eps); for F = (30, 40), |y| = 50 / (1 + eps) > 20, so the
    // optimum is on the circle along F: y = 20 (0.6, 0.8) = (12, 16). For F = (3, 4) it is
    // F / (1 + eps) = (3, 4) / 1.0001.
    let t = vec![vec![1.0, 0.0], vec![0.0, 1.0]];
    for shortcut in [true, false] {
        let s = Settings::builder(2, 1).shortcut(shortcut).build().unwrap();
        let mut a = Allocator::new(&t, s).unwrap();
        let h = [Health::default()];
        let r = a.allocate(Mode::Qp, &[30.0, 40.0], &h).unwrap();
        assert_abs_diff_eq!(r.y[0][0], 12.0, epsilon = 1e-9);
        assert_abs_diff_eq!(r.y[0][1], 16.0, epsilon = 1e-9);
        assert_abs_diff_eq!(r.f_cmd[0], 20.0, epsilon = 1e-9);
        assert!(r.saturated);
        let r = a.allocate(Mode::Qp, &[3.0, 4.0], &h).unwrap();
        assert_abs_diff_eq!(r.y[0][0], 3.0 / (1.0 + DEFAULT_EFFORT), epsilon = 1e-9);
        assert_abs_diff_eq!(r.y[0][1], 4.0 / (1.0 + DEFAULT_EFFORT), epsilon = 1e-9);
        if shortcut {
            assert_eq!(r.status, AllocStatus::Exact);
        }
    }
}

/// A fixed pseudo-random 3 x 12 effectiveness matrix (xorshift, entries in [-1, 1]).
fn random_t(seed: u64) -> Vec<Vec<f64>> {
    let mut s = seed;
    let mut next = move || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s % 2_000_001) as f64 / 1e6 - 1.0
    };
    (0..3).map(|_| (0..12).map(|_| next()).collect()).collect()
}

#[test]
fn six_propellers_reach_the_projected_gradient_optimum() {
    // FISTA's objective gap after k iterations is at most 2 L |y*|^2 / (k + 1)^2 (start 0),
    // with the step constant L = |H|_F <= w_max |T|_F^2 + eps sqrt(12) <= 2 * 36 + 0.001 (12 x 12
    // Hessian, 36 entries of T of magnitude <= 1) and |y*|^2 <= 6 * 20^2: for k = 40000,
    // 2 * 72 * 2400 / 1.6e9 = 2.2e-4.
    let w = [1.0, 2.0, 0.5];
    for seed in [7_u64, 99, 1234] {
        let t = random_t(seed);
        let mut h = vec![Health::default(); 6];
        h[2].stuck = Some(0.9);
        h[4].e = 0.5;
        h[5].e = 1.0;
        let radius: Vec<f64> = h.iter().map(|h| (1.0 - h.e) * 20.0).collect();
        let stuck: Vec<Option<f64>> = h.iter().map(|h| h.stuck).collect();
        for f in [[60.0, -40.0, 25.0], [5.0, 3.0, -2.0]] {
            let reference = projected_gradient(&t, &w, DEFAULT_EFFORT, &f, &radius, &stuck, 40_000);
            let j_ref = objective(&t, &w, DEFAULT_EFFORT, &f, &reference);
            for shortcut in [true, false] {
                let s = Settings::builder(3, 6)
                    .weights(&w)
                    .shortcut(shortcut)
                    .build()
                    .unwrap();
                let mut a = Allocator::new(&t, s).unwrap();
                let r = a.allocate(Mode::Qp, &f, &h).unwrap();
                let j = objective(&t, &w, DEFAULT_EFFORT, &f, &r.y);
                assert!(
                    (j - j_ref).abs() <= 2.2e-4 + 1e-9 * j_ref,
                    "seed {seed} {f:?}: {j} vs {j_ref}"
                );
                assert_eq!(r.y[5], [0.0, 0.0]);
                assert!(r.f_cmd.iter().all(|c| (0.0..=20.0).contains(c)));
            }
        }
    }
}
