//! Without saturation and with W = I, `Qp` reproduces `Pinv`.
//!
//! Derivation of the tolerance: with no active constraint the Qp minimiser is
//! y = (T'T + eps I)^-1 T' F = T'(T T' + eps I)^-1 F, which differs from pinv(T) F = T'(T T')^-1 F
//! by at most eps / sigma_min^2 relative; for the paper's T sigma_min^2 = 2 (rows of squared
//! norm 2, 2, 4, 4 Rp^2) and the default eps = 1e-4, so 5e-5 relative. With |F| <= 50 here,
//! |pinv(T) F| <= 50 / sqrt(2) < 36 N, so the difference is below 5e-5 * 36 = 1.8e-3 N; the
//! tests use 2e-3 N. The same bound holds for the achieved force (|T(y_qp - y_pinv)| <=
//! eps/sigma_min^2 |F| = 2.5e-3 N) and the error. The solver path is polished to the same point.

mod common;

use allocator::{AllocStatus, Mode, Settings};
use approx::assert_abs_diff_eq;
use common::*;

const DEMANDS: [[f64; 4]; 5] = [
    [8.0, 0.0, 0.0, 0.0],
    [0.0, -5.0, -20.0, 0.0],
    [3.0, 4.0, -30.0, 10.0],
    [-10.0, 10.0, 15.0, -20.0],
    [0.0, 0.0, 0.0, 0.0],
];

#[test]
fn exact_shortcut_reproduces_pinv() {
    let mut a = paper_allocator();
    for f in DEMANDS {
        let p = a.allocate(Mode::Pinv, &f, &healthy()).unwrap();
        let q = a.allocate(Mode::Qp, &f, &healthy()).unwrap();
        assert_eq!(q.status, AllocStatus::Exact, "demand {f:?}");
        assert!(!q.saturated);
        for i in 0..4 {
            assert_abs_diff_eq!(q.f_cmd[i], p.f_cmd[i], epsilon = 2e-3);
            for k in 0..2 {
                assert_abs_diff_eq!(q.y[i][k], p.y[i][k], epsilon = 2e-3);
            }
        }
        assert!(q.error < 2.5e-3, "demand {f:?}: error {}", q.error);
    }
}

#[test]
fn clarabel_path_reproduces_pinv() {
    let s = Settings::builder(4, 4).shortcut(false).build().unwrap();
    let mut a = allocator_with(s);
    for f in DEMANDS {
        let p = a.allocate(Mode::Pinv, &f, &healthy()).unwrap();
        let q = a.allocate(Mode::Qp, &f, &healthy()).unwrap();
        assert_eq!(q.status, AllocStatus::Solved, "demand {f:?}");
        assert!(q.iterations > 0);
        for i in 0..4 {
            for k in 0..2 {
                assert_abs_diff_eq!(q.y[i][k], p.y[i][k], epsilon = 2e-3);
            }
        }
        for (x, y) in q.achieved.iter().zip(&p.achieved) {
            assert_abs_diff_eq!(x, y, epsilon = 2.5e-3);
        }
    }
}
