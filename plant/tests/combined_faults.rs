//! Combined faults on one propeller are not the sum of the single ones (section 3.2): the
//! exact actuator (eq 10, 12) and the paper's forms (eq 11, 13) are worked by hand at the Fig. 3
//! condition; eq 13 is exact, eq 11 misses exactly the second-order cross term; S_f and the
//! corrected S_mu of eq 16 reproduce eq 5 and 6 for all propellers; a thrust offset cannot
//! reverse a propeller.

mod common;

use std::f64::consts::{FRAC_1_SQRT_2, PI};

use common::{
    assert_all_close, assert_change_on_1, fig3_command, fig3_with_fault_on_1, on_propeller_1,
};
use plant::{actuate, linearised, Command, Faults, Params, PropellerFault};

const TOL: f64 = 1e-9;

fn non_stuck() -> PropellerFault {
    PropellerFault {
        df: 10.0,
        dmu: PI / 18.0,
        e: 0.2,
        stuck: false,
        mu_stuck: 0.0,
    }
}

#[test]
fn combined_not_stuck_exact_against_eq_11() {
    // Exact (eq 10 left): thrust (1 - 0.2)(20 + 10) = 24 N at pi/2 + pi/18 = 100 deg:
    // f_1H = 24 sin(100 deg) = 24 cos(10 deg) = 23.635386 -> dfH = 3.635386;
    // f_1V = -24 cos(100 deg) = 24 sin(10 deg) = 4.167556 -> dfV = 4.167556.
    let a = fig3_with_fault_on_1(non_stuck());
    let dfh = 24.0 * (PI / 18.0).cos() - 20.0;
    let dfv = 24.0 * (PI / 18.0).sin();
    assert!((dfh - 3.635386).abs() < 1e-6 && (dfv - 4.167556).abs() < 1e-6);
    assert!((a.f[0] - 24.0).abs() < TOL && (a.mu[0] - 10.0 * PI / 18.0).abs() < TOL);
    // Direct through column 1 and 5 of T: (sqrt2/2 dfH, -sqrt2/2 dfH, dfV, -Rp dfH).
    let want = [FRAC_1_SQRT_2 * dfh, -FRAC_1_SQRT_2 * dfh, dfv, -2.81 * dfh];
    assert_change_on_1(&a, dfh, dfv, &want, TOL);

    // Eq (11): dfH = -0.2 * 20 * 1 + 0.8 (20 * 0 * pi/18 + 1 * 10) = 4;
    // dfV = 0.2 * 20 * 0 + 0.8 (20 * 1 * pi/18 - 0 * 10) = 16 pi / 18 = 2.792527.
    let (lh, lv) = linearised::combined_not_stuck(20.0, PI / 2.0, 10.0, PI / 18.0, 0.2);
    assert_all_close("eq 11", &[lh, lv], &[4.0, 16.0 * PI / 18.0], TOL);
    // The gap in dfV is mostly the dropped cross term (1 - e) df dmu sin mu = 0.8 * 10 * pi/18
    // = 1.396263; what remains is third order, (1 - e)(f + df) dmu^3 / 6 = 24 * 0.0053 / 6
    // = 0.021, plus the dmu^3 of eq 6.
    let cross = 0.8 * 10.0 * PI / 18.0;
    assert!((dfv - lv - cross).abs() < 0.03, "gap {}", dfv - lv);
}

#[test]
fn combined_stuck_matches_eq_13_exactly() {
    // Eq (12)-(13): thrust 0.8 * 30 = 24 N at pi/6: f_1H = 12 -> dfH = 12 - 20 = -8;
    // f_1V = -24 cos(pi/6) = -12 sqrt3 = -20.784610 -> dfV = -20.784610.
    let fault = PropellerFault {
        df: 10.0,
        dmu: PI / 18.0, // ignored while stuck
        e: 0.2,
        stuck: true,
        mu_stuck: PI / 6.0,
    };
    let a = fig3_with_fault_on_1(fault);
    let dfv = -12.0 * 3f64.sqrt();
    let want = [-8.0 * FRAC_1_SQRT_2, 8.0 * FRAC_1_SQRT_2, dfv, 8.0 * 2.81];
    assert_change_on_1(&a, -8.0, dfv, &want, TOL);
    let (lh, lv) = linearised::combined_stuck(20.0, PI / 2.0, 10.0, 0.2, PI / 6.0);
    assert_all_close("eq 13", &[lh, lv], &[-8.0, dfv], TOL);
}

#[test]
fn combined_is_not_the_sum_of_single_faults() {
    // Sum of the singles at Fig. 3: dfH = 10 + 20(cos 10deg - 1) - 4 = 5.696155, dfV =
    // 0 + 20 sin 10deg + 0 = 3.472964; combined: 3.635386 and 4.167556 (above). The coupling
    // ((1 - e) scaling the offsets, df rotated by dmu) makes the difference.
    let cmd = fig3_command();
    let p = Params::default();
    let single = [
        PropellerFault::thrust_offset(10.0),
        PropellerFault::angle_offset(PI / 18.0),
        PropellerFault::efficiency_loss(0.2),
    ];
    let sum_h: f64 = single
        .iter()
        .map(|&f| actuate(&cmd, &on_propeller_1(f), &p).df_h[0])
        .sum();
    let combined = actuate(&cmd, &on_propeller_1(non_stuck()), &p);
    assert!((sum_h - (10.0 + 20.0 * ((PI / 18.0).cos() - 1.0) - 4.0)).abs() < TOL);
    assert!((sum_h - combined.df_h[0]).abs() > 2.0);
}

#[test]
fn angle_offset_exact_vs_linearised_small_and_large() {
    // At f = 20 N, mu = pi/4 (both components nonzero), Taylor:
    // sin(mu + d) - sin mu = cos mu d - sin mu d^2/2 + O(d^3), so exact - eq 6 in dfH is
    // -f sin mu d^2 / 2; likewise cos mu - cos(mu + d) = sin mu d + cos mu d^2/2 + O(d^3).
    let (f, mu) = (20.0, PI / 4.0);
    let cmd = Command {
        f: [f; 4],
        mu: [mu; 4],
    };
    let p = Params::default();

    // Small: d = 0.01 rad, second-order gap 20 * 0.70711 * 1e-4 / 2 = 7.0711e-4, third order
    // bounded by f d^3 / 6 = 3.3e-6.
    let d = 0.01;
    let a = actuate(&cmd, &on_propeller_1(PropellerFault::angle_offset(d)), &p);
    let (lh, lv) = linearised::angle_offset(f, mu, d);
    let half_sq = f * FRAC_1_SQRT_2 * d * d / 2.0;
    assert!((a.df_h[0] - lh - -half_sq).abs() < f * d.powi(3) / 6.0);
    assert!((a.df_v[0] - lv - half_sq).abs() < f * d.powi(3) / 6.0);
    assert!(
        ((a.df_v[0] - lv) / lv).abs() < 0.01,
        "small offset: within 1 %"
    );

    // Large: d = pi/2 turns 45 deg into 135 deg. Exact: dfH = 20 (sin 135 - sin 45) = 0,
    // dfV = 20 (cos 45 - cos 135) = 20 sqrt2 = 28.284271. Eq 6: both 20 * 0.70711 * pi/2 =
    // 22.214415, so eq 6 is off by 22.2 N in dfH and 6.07 N in dfV.
    let d = PI / 2.0;
    let a = actuate(&cmd, &on_propeller_1(PropellerFault::angle_offset(d)), &p);
    let (lh, lv) = linearised::angle_offset(f, mu, d);
    let lin = 20.0 * FRAC_1_SQRT_2 * PI / 2.0;
    assert_all_close("eq 6 large", &[lh, lv], &[lin, lin], TOL);
    assert_all_close(
        "exact large",
        &[a.df_h[0], a.df_v[0]],
        &[0.0, 20.0 * 2f64.sqrt()],
        TOL,
    );
    assert!((lh - a.df_h[0]).abs() > 22.0 && (a.df_v[0] - lv).abs() > 6.0);
}

#[test]
fn s_matrices_give_eq_5_and_6_with_the_corrected_s_mu() {
    // Distinct thrusts, so the paper's typo (f_4 in every row of the lower block of S_mu) would
    // show: the correct row V2 of S_mu is f_2 sin mu_2 = 2 sin(0.5) = 0.958851, not
    // f_4 sin mu_2 = 4 sin(0.5) = 1.917702.
    let f = [1.0, 2.0, 3.0, 4.0];
    let mu = [0.3, 0.5, -1.0, 2.5];
    let sf = linearised::s_f(&mu);
    let smu = linearised::s_mu(&f, &mu);
    assert!((smu[5][1] - 2.0 * 0.5f64.sin()).abs() < TOL);
    for i in 0..4 {
        for j in 0..4 {
            let diag = i == j;
            assert_eq!(sf[i][j], if diag { mu[i].sin() } else { 0.0 });
            assert_eq!(sf[4 + i][j], if diag { -mu[i].cos() } else { 0.0 });
            assert_eq!(smu[i][j], if diag { f[i] * mu[i].cos() } else { 0.0 });
            assert_eq!(smu[4 + i][j], if diag { f[i] * mu[i].sin() } else { 0.0 });
        }
    }
    let df = [0.5, -1.0, 2.0, 0.0];
    let dmu = [0.01, 0.0, -0.02, 0.03];
    let (h, v) = linearised::offset_forces(&f, &mu, &df, &dmu);
    for i in 0..4 {
        let t = linearised::thrust_offset(f[i], mu[i], df[i]);
        let a = linearised::angle_offset(f[i], mu[i], dmu[i]);
        assert!((h[i] - (t.0 + a.0)).abs() < TOL && (v[i] - (t.1 + a.1)).abs() < TOL);
    }
}

#[test]
fn negative_thrust_offset_cannot_reverse_the_propeller() {
    // f = 5 N at mu = pi/2 with df = -10 N: f + df = -5 would reverse the force (eq 5 gives
    // dfH = -10); the propeller stops instead: actual thrust 0, dfH = -5, dfV = 0.
    let cmd = Command {
        f: [5.0; 4],
        mu: [PI / 2.0; 4],
    };
    let fault = PropellerFault {
        df: -10.0,
        e: 0.5,
        ..PropellerFault::default()
    };
    let a = actuate(&cmd, &on_propeller_1(fault), &Params::default());
    assert_eq!(a.f[0], 0.0);
    assert_all_close("df_h", &a.df_h, &[-5.0, 0.0, 0.0, 0.0], TOL);
    assert_all_close("df_v", &a.df_v, &[0.0; 4], TOL);
    let lin = linearised::thrust_offset(5.0, PI / 2.0, -10.0);
    assert!((lin.0 - -10.0).abs() < TOL, "eq 5 itself does not clamp");
    // A smaller negative offset is applied as it is: (1 - 0.5)(5 - 3) = 1 N.
    let fault = PropellerFault { df: -3.0, ..fault };
    let a = actuate(&cmd, &on_propeller_1(fault), &Params::default());
    assert!((a.f[0] - 1.0).abs() < TOL && (a.df_h[0] - -4.0).abs() < TOL);
}

#[test]
fn faults_on_all_propellers_act_independently() {
    // Efficiency loss 0.5 on every propeller halves every force: fault forces are minus half
    // the nominal, (-20 sqrt2, 0, 0, 0) at Fig. 3.
    let faults: Faults = [PropellerFault::efficiency_loss(0.5); 4];
    let a = actuate(&fig3_command(), &faults, &Params::default());
    assert_all_close(
        "fault_forces",
        &a.fault_forces,
        &[-20.0 * 2f64.sqrt(), 0.0, 0.0, 0.0],
        TOL,
    );
}

#[test]
fn general_linearised_form_reduces_to_the_single_ones() {
    // Eq 11 with only df, only dmu or only e is eq 5, 6 or 8; eq 13 with df = e = 0 is eq 7;
    // a healthy propeller has no fault force.
    let (f, mu) = (12.0, 0.7);
    let pairs = [
        (
            PropellerFault::thrust_offset(3.0),
            linearised::thrust_offset(f, mu, 3.0),
        ),
        (
            PropellerFault::angle_offset(0.2),
            linearised::angle_offset(f, mu, 0.2),
        ),
        (
            PropellerFault::angle_stuck(-1.0),
            linearised::angle_stuck(f, mu, -1.0),
        ),
        (
            PropellerFault::efficiency_loss(0.3),
            linearised::efficiency_loss(f, mu, 0.3),
        ),
        (PropellerFault::default(), (0.0, 0.0)),
    ];
    for (fault, (h, v)) in pairs {
        let (gh, gv) = linearised::fault(f, mu, &fault);
        assert!((gh - h).abs() < TOL && (gv - v).abs() < TOL, "{fault:?}");
    }
}

#[test]
fn t_s_offsets_match_the_actuator_to_second_order() {
    // Eq (16): F_T^f ~ T (S_f df + S_mu dmu). Per propeller the exact minus linear indirect
    // force is df (sin(mu + d) - sin mu) + f (sin(mu + d) - sin mu - cos mu d) (and likewise
    // for V), bounded by |df| |d| + f d^2 / 2; every entry of T is at most Rp = 2.81 in size,
    // so each direct component errs by at most Rp * sum_i (|df_i| |d_i| + f_i d_i^2 / 2).
    let f = [10.0, 12.0, 14.0, 16.0];
    let mu = [0.3, 1.0, -2.0, 2.8];
    let df = [0.5, -0.4, 0.3, -0.2];
    let dmu = [0.01, -0.02, 0.015, 0.005];
    let mut faults = Faults::default();
    for i in 0..4 {
        faults[i] = PropellerFault {
            df: df[i],
            dmu: dmu[i],
            ..Default::default()
        };
    }
    let p = Params::default();
    let a = actuate(&Command { f, mu }, &faults, &p);
    let (h, v) = linearised::offset_forces(&f, &mu, &df, &dmu);
    let lin = plant::direct_forces(p.rp, &h, &v);
    let bound: f64 = 2.81
        * (0..4)
            .map(|i| df[i].abs() * dmu[i].abs() + f[i] * dmu[i] * dmu[i] / 2.0)
            .sum::<f64>();
    for (j, (exact, linear)) in a.fault_forces.iter().zip(&lin).enumerate() {
        let err = (exact - linear).abs();
        assert!(err <= bound, "component {j}: {err} > {bound}");
    }
    // And the linear part is not negligible, so the comparison is meaningful.
    assert!(lin.iter().map(|x| x.abs()).fold(0.0, f64::max) > 20.0 * bound);
}
