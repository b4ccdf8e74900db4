//! Without saturation and with W = I, `Qp` reproduces `Pinv`.
//!
//! Derivation of the tolerance: with no active constraint the Qp minimiser is
//! y = (T'T + eps I)^-1 T' F = T'(T T' + eps I)^-1 F, which differs from pinv(T) F = T'(T T')^-1 F
//! by at most eps / sigma_min^2 relative; for the paper's T sigma_min^2 = 2 (rows of squared
//! norm 2, 2, 4, 4 Rp^2) and eps = 1e-6, so 5e-7 relative, i.e. < 1e-5 N for |y| <= 20 N.
//! The solver path adds Clarabel's tolerance 1e-7 on forces scaled by 20 N.

mod common;

use allocator::{Mode, Settings, Status};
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
        assert_eq!(q.status, Status::Exact, "demand {f:?}");
        assert!(!q.saturated);
        for i in 0..4 {
            assert_abs_diff_eq!(q.f_cmd[i], p.f_cmd[i], epsilon = 1e-5);
            for k in 0..2 {
                assert_abs_diff_eq!(q.y[i][k], p.y[i][k], epsilon = 1e-5);
            }
        }
        assert!(q.error < 1e-4, "demand {f:?}: error {}", q.error);
    }
}

#[test]
fn clarabel_path_reproduces_pinv() {
    let s = Settings::builder(4, 4).shortcut(false).build().unwrap();
    let mut a = allocator_with(s);
    for f in DEMANDS {
        let p = a.allocate(Mode::Pinv, &f, &healthy()).unwrap();
        let q = a.allocate(Mode::Qp, &f, &healthy()).unwrap();
        assert_eq!(q.status, Status::Solved, "demand {f:?}");
        assert!(q.iterations > 0);
        for (x, y) in q.achieved.iter().zip(&p.achieved) {
            assert_abs_diff_eq!(x, y, epsilon = 1e-4);
        }
    }
}
