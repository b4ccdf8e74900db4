//! The actuator clips thrust commands to [0, f_max], wraps angles into (-pi, pi] (commands and
//! the faulty actual angle alike) without changing any force, and fault forces are always
//! actual minus nominal, per propeller and through T.

mod common;

use std::f64::consts::PI;

use common::assert_all_close;
use plant::{
    actuate, direct_forces, propeller_forces, wrap_angle, Command, Params, PropellerFault,
};
use proptest::prelude::*;

#[test]
fn thrust_commands_are_clipped_to_0_and_f_max() {
    // Commands (25, -3, 12, 20) N at mu = 0: nominal thrust (20, 0, 12, 20), so
    // Fz = -(20 + 0 + 12 + 20) = -52 N.
    let cmd = Command {
        f: [25.0, -3.0, 12.0, 20.0],
        mu: [0.0; 4],
    };
    let a = actuate(&cmd, &Default::default(), &Params::default());
    assert_eq!(a.f, [20.0, 0.0, 12.0, 20.0]);
    assert_eq!(a.forces, [0.0, 0.0, -52.0, 0.0]);
    assert_eq!(a.nominal_forces, a.forces);
}

#[test]
fn wrap_angle_lands_in_half_open_interval() {
    assert_eq!(wrap_angle(PI), PI);
    assert_eq!(wrap_angle(-PI), PI);
    assert_eq!(wrap_angle(0.5), 0.5);
    assert!((wrap_angle(1.5 * PI) - -0.5 * PI).abs() < 1e-12);
    assert!((wrap_angle(-1.5 * PI) - 0.5 * PI).abs() < 1e-12);
    assert!((wrap_angle(7.0 * PI) - PI).abs() < 1e-9);
    assert!(wrap_angle(-1e-300) == -1e-300);
    assert!(wrap_angle(f64::NAN).is_nan() && wrap_angle(f64::INFINITY).is_nan());
}

#[test]
fn actual_angle_is_reported_wrapped() {
    // mu = 3 rad plus dmu = 0.5 rad = 3.5 rad, reported as 3.5 - 2 pi = -2.783185; the forces
    // are those of 3.5 rad: (f sin 3.5, -f cos 3.5) with f = 10.
    let cmd = Command {
        f: [10.0; 4],
        mu: [3.0; 4],
    };
    let mut faults = plant::Faults::default();
    faults[2] = PropellerFault::angle_offset(0.5);
    let a = actuate(&cmd, &faults, &Params::default());
    assert!((a.mu[2] - (3.5 - 2.0 * PI)).abs() < 1e-12);
    let (h, v) = (10.0 * 3.5f64.sin(), -10.0 * 3.5f64.cos());
    assert!((a.f_h[2] - h).abs() < 1e-12 && (a.f_v[2] - v).abs() < 1e-12);
    // A stuck angle outside the range is reported wrapped too: -4 rad -> 2 pi - 4 = 2.283185.
    faults[2] = PropellerFault::angle_stuck(-4.0);
    assert!((actuate(&cmd, &faults, &Params::default()).mu[2] - (2.0 * PI - 4.0)).abs() < 1e-12);
}

fn fault_strategy() -> impl Strategy<Value = PropellerFault> {
    (
        -25.0..25.0f64,
        -PI..PI,
        0.0..=1.0f64,
        any::<bool>(),
        -4.0..4.0f64,
    )
        .prop_map(|(df, dmu, e, stuck, mu_stuck)| PropellerFault {
            df,
            dmu,
            e,
            stuck,
            mu_stuck,
        })
}

proptest! {
    #[test]
    fn wrapping_keeps_the_direction(mu in -50.0..50.0f64) {
        let w = wrap_angle(mu);
        prop_assert!(w > -PI && w <= PI);
        prop_assert!((w.sin() - mu.sin()).abs() < 1e-9 && (w.cos() - mu.cos()).abs() < 1e-9);
    }

    #[test]
    fn fault_forces_are_actual_minus_nominal(
        f in prop::array::uniform4(-5.0..30.0f64),
        mu in prop::array::uniform4(-10.0..10.0f64),
        faults in prop::array::uniform4(fault_strategy()),
    ) {
        let p = Params::default();
        let a = actuate(&Command { f, mu }, &faults, &p);
        for i in 0..4 {
            // Nominal per eq (3) with the clipped command; the actual thrust never reverses.
            let fc = f[i].clamp(0.0, 20.0);
            let (h, v) = propeller_forces(fc, mu[i]);
            prop_assert!((a.df_h[i] - (a.f_h[i] - h)).abs() < 1e-9);
            prop_assert!((a.df_v[i] - (a.f_v[i] - v)).abs() < 1e-9);
            prop_assert!(a.f[i] >= 0.0);
            // Eq (13) is the exact stuck model whenever f + df >= 0.
            if faults[i].stuck && fc + faults[i].df >= 0.0 {
                let (lh, lv) = plant::linearised::combined_stuck(
                    fc, mu[i], faults[i].df, faults[i].e, faults[i].mu_stuck);
                prop_assert!((a.df_h[i] - lh).abs() < 1e-9 && (a.df_v[i] - lv).abs() < 1e-9);
            }
        }
        let direct = direct_forces(p.rp, &a.df_h, &a.df_v);
        assert_all_close("T df_HV", &a.fault_forces, &direct, 1e-9);
    }
}
