//! Each single fault type on propeller 1 at the paper's Fig. 3 condition changes the indirect
//! and direct forces by exactly the amounts of eq (3)-(8) worked by hand (Fig. 4-5): the
//! thrust offset only moves f_1H, the angle offset mostly f_1V, the stuck angle both, the
//! efficiency loss only f_1H, and the direct forces follow through the constant T.

mod common;

use std::f64::consts::{FRAC_1_SQRT_2, PI};

use common::{assert_all_close, assert_change_on_1, fig3_command, fig3_with_fault_on_1};
use plant::{actuate, linearised, Faults, Params, PropellerFault};

const TOL: f64 = 1e-9;
const RP: f64 = 2.81;

/// Direct fault forces of a fault (dfH, dfV) on propeller 1 alone, through T (eq 4):
/// column 1 of T is (sqrt2/2, -sqrt2/2, 0, -Rp), column 5 is (0, 0, 1, 0).
fn direct_of_prop1(dfh: f64, dfv: f64) -> [f64; 4] {
    [FRAC_1_SQRT_2 * dfh, -FRAC_1_SQRT_2 * dfh, dfv, -RP * dfh]
}

#[test]
fn fig3_nominal_pushes_only_forward_with_2_sqrt2_f() {
    // f_H = 20 sin(+-pi/2) = (20, 20, -20, -20); Fx = sqrt2/2 (20 + 20 + 20 + 20) = 40 sqrt2
    // = 2 sqrt2 f (section 2.1); Fy = sqrt2/2 (-20 + 20 - 20 + 20) = 0; Fz = sum of
    // -20 cos(+-pi/2) = 0; Mpsi = -Rp (20 + 20 - 20 - 20) = 0.
    let a = actuate(&fig3_command(), &Faults::default(), &Params::default());
    assert_all_close("f_h", &a.f_h, &[20.0, 20.0, -20.0, -20.0], TOL);
    assert_all_close("f_v", &a.f_v, &[0.0; 4], TOL);
    assert_all_close(
        "forces",
        &a.forces,
        &[40.0 * 2f64.sqrt(), 0.0, 0.0, 0.0],
        TOL,
    );
    assert_all_close("fault_forces", &a.fault_forces, &[0.0; 4], TOL);
    assert_eq!(a.forces, a.nominal_forces);
}

#[test]
fn thrust_offset_10n_moves_f1h_by_10() {
    // Eq (5): dfH = 10 sin(pi/2) = 10, dfV = -10 cos(pi/2) = 0. The actual thrust is 30 N,
    // beyond f_max: the offset is an output fault and is not clipped.
    // Direct: (7.0711, -7.0711, 0, -28.1).
    let a = fig3_with_fault_on_1(PropellerFault::thrust_offset(10.0));
    assert!((a.f[0] - 30.0).abs() < TOL);
    assert_change_on_1(&a, 10.0, 0.0, &direct_of_prop1(10.0, 0.0), TOL);
    assert_all_close(
        "fault_forces (numbers)",
        &a.fault_forces,
        &[7.0710678, -7.0710678, 0.0, -28.1],
        1e-6,
    );
    let lin = linearised::thrust_offset(20.0, PI / 2.0, 10.0);
    assert_all_close("linearised eq 5", &[lin.0, lin.1], &[10.0, 0.0], TOL);
}

#[test]
fn angle_offset_10deg_moves_f1v_mostly() {
    // Exact (eq 6 left): f_1H = 20 sin(100 deg) = 20 cos(10 deg) = 19.69616, so
    // dfH = 20 (cos(pi/18) - 1) = -0.303845; f_1V = -20 cos(100 deg) = 20 sin(10 deg), so
    // dfV = 3.472964. Linearised (eq 6 right): dfH = 20 cos(pi/2) pi/18 = 0,
    // dfV = 20 sin(pi/2) pi/18 = 3.490659.
    let dmu = PI / 18.0;
    let a = fig3_with_fault_on_1(PropellerFault::angle_offset(dmu));
    let dfh = 20.0 * ((PI / 18.0).cos() - 1.0);
    let dfv = 20.0 * (PI / 18.0).sin();
    assert!((dfh - -0.303845).abs() < 1e-6 && (dfv - 3.472964).abs() < 1e-6);
    assert_change_on_1(&a, dfh, dfv, &direct_of_prop1(dfh, dfv), TOL);
    assert!((a.mu[0] - (PI / 2.0 + PI / 18.0)).abs() < TOL);
    let lin = linearised::angle_offset(20.0, PI / 2.0, dmu);
    assert_all_close(
        "linearised eq 6",
        &[lin.0, lin.1],
        &[0.0, 20.0 * PI / 18.0],
        TOL,
    );
}

#[test]
fn angle_stuck_at_30deg_moves_both_components() {
    // Eq (7): f_1H = 20 sin(pi/6) = 10, dfH = 10 - 20 = -10; f_1V = -20 cos(pi/6)
    // = -17.320508, dfV = -17.320508 - 0. Direct: (-7.0711, 7.0711, -17.3205, 28.1).
    let a = fig3_with_fault_on_1(PropellerFault::angle_stuck(PI / 6.0));
    let dfv = -10.0 * 3f64.sqrt();
    assert_change_on_1(&a, -10.0, dfv, &direct_of_prop1(-10.0, dfv), TOL);
    assert_all_close(
        "fault_forces (numbers)",
        &a.fault_forces,
        &[-7.0710678, 7.0710678, -17.3205081, 28.1],
        1e-6,
    );
    assert!((a.mu[0] - PI / 6.0).abs() < TOL);
    let lin = linearised::angle_stuck(20.0, PI / 2.0, PI / 6.0);
    assert_all_close("eq 7", &[lin.0, lin.1], &[-10.0, dfv], TOL);
}

#[test]
fn efficiency_loss_20_percent_cuts_f1h_by_4() {
    // Eq (8): actual thrust 0.8 * 20 = 16 N; dfH = -0.2 * 20 sin(pi/2) = -4,
    // dfV = 0.2 * 20 cos(pi/2) = 0. Direct: (-2.8284, 2.8284, 0, 11.24).
    let a = fig3_with_fault_on_1(PropellerFault::efficiency_loss(0.2));
    assert!((a.f[0] - 16.0).abs() < TOL);
    assert_change_on_1(&a, -4.0, 0.0, &direct_of_prop1(-4.0, 0.0), TOL);
    assert_all_close(
        "fault_forces (numbers)",
        &a.fault_forces,
        &[-2.8284271, 2.8284271, 0.0, 11.24],
        1e-6,
    );
    let lin = linearised::efficiency_loss(20.0, PI / 2.0, 0.2);
    assert_all_close("eq 8", &[lin.0, lin.1], &[-4.0, 0.0], TOL);
}
