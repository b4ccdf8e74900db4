//! The vectoring servos (rate limit and lag), against closed forms worked out by hand.

use std::f64::consts::{FRAC_1_SQRT_2, FRAC_PI_2, PI};

use plant::{servo_angle, Aerostat, Command, Faults, Params, PlantError, PropellerFault, State};

fn servo_params(rate: f64, tau: f64) -> Params {
    Params {
        mu_rate_max: rate,
        servo_tau: tau,
        ..Params::default()
    }
}

/// Steps a plant `n` times by `dt` with the command held; the servo angles after each step.
fn servo_trace(
    plant: &mut Aerostat,
    cmd: &Command,
    faults: &Faults,
    n: usize,
    dt: f64,
) -> Vec<[f64; 4]> {
    (0..n)
        .map(|_| {
            plant.step(cmd, faults, &[0.0; 3], dt).unwrap();
            plant.servo_angles()
        })
        .collect()
}

#[test]
fn a_quarter_turn_at_one_rad_per_second_takes_half_pi_seconds() {
    // Rate 1 rad/s, no lag: s(t) = min(t, pi/2).
    for t in [0.0, 0.3, 1.0, 1.5, FRAC_PI_2 - 1e-9] {
        assert!(
            (servo_angle(0.0, FRAC_PI_2, t, 1.0, 0.0) - t).abs() < 1e-15,
            "t = {t}"
        );
    }
    assert_eq!(servo_angle(0.0, FRAC_PI_2, FRAC_PI_2, 1.0, 0.0), FRAC_PI_2);
    assert_eq!(servo_angle(0.0, FRAC_PI_2, 10.0, 1.0, 0.0), FRAC_PI_2);

    // The same through the plant, in steps of 0.01 s: after k steps the servo is at 0.01 k
    // until 1.57 s, and exactly at pi/2 from the step that contains pi/2 s on.
    let mut plant = Aerostat::new(servo_params(1.0, 0.0), State::default()).unwrap();
    let cmd = Command {
        f: [10.0; 4],
        mu: [FRAC_PI_2; 4],
    };
    let trace = servo_trace(&mut plant, &cmd, &Faults::default(), 200, 0.01);
    for (k, s) in trace.iter().enumerate() {
        let t = 0.01 * (k + 1) as f64;
        let expected = t.min(FRAC_PI_2);
        assert!(
            (s[0] - expected).abs() < 1e-12,
            "k = {k}: {} vs {expected}",
            s[0]
        );
    }
    assert!(trace[156][0] < FRAC_PI_2, "1.57 s is short of pi/2 s");
    assert_eq!(trace[157][0], FRAC_PI_2, "1.58 s is past pi/2 s");
}

#[test]
fn the_servo_takes_the_shorter_way_round_through_pi() {
    // From 3.0 to -3.0 rad: the short way is +0.283 rad through +-pi (2 pi - 6), not -6 rad.
    let (rate, gap) = (0.1, 2.0 * PI - 6.0);
    assert!((servo_angle(3.0, -3.0, 1.0, rate, 0.0) - 3.1).abs() < 1e-12);
    // After 2 s it is at 3.2 rad, reported wrapped as 3.2 - 2 pi.
    assert!((servo_angle(3.0, -3.0, 2.0, rate, 0.0) - (3.2 - 2.0 * PI)).abs() < 1e-12);
    assert_eq!(servo_angle(3.0, -3.0, gap / rate + 1e-9, rate, 0.0), -3.0);
    // Never through zero: every angle on the way has |s| >= 3.
    for k in 0..=300 {
        let s = servo_angle(3.0, -3.0, 0.01 * k as f64, rate, 0.0);
        assert!(s.abs() >= 3.0 - 1e-12, "t = {}: {s}", 0.01 * k as f64);
    }
    // And the other way: from -3.0 to 3.0 it turns negative through -pi.
    assert!((servo_angle(-3.0, 3.0, 1.0, rate, 0.0) + 3.1).abs() < 1e-12);
}

#[test]
fn the_lag_has_its_time_constant() {
    // No rate limit, tau = 0.5 s: after one time constant the error is e^-1 of the first.
    let (s0, c, tau) = (0.2, 1.2, 0.5);
    let s = servo_angle(s0, c, tau, f64::INFINITY, tau);
    assert!((c - s - (c - s0) * (-1.0f64).exp()).abs() < 1e-15);
    // With a rate limit 1 rad/s and tau = 0.2 s a 1 rad step is linear until the error is
    // rate * tau = 0.2 rad (t1 = 0.8 s), then exponential from there.
    assert!((servo_angle(0.0, 1.0, 0.5, 1.0, 0.2) - 0.5).abs() < 1e-15);
    let late = servo_angle(0.0, 1.0, 1.0, 1.0, 0.2);
    assert!((1.0 - late - 0.2 * (-1.0f64).exp()).abs() < 1e-15);
    // The rate is continuous at the knee: rate * tau / tau = rate.
    let d = 1e-6;
    let slope =
        (servo_angle(0.0, 1.0, 0.8 + d, 1.0, 0.2) - servo_angle(0.0, 1.0, 0.8, 1.0, 0.2)) / d;
    assert!((slope - 1.0).abs() < 1e-5, "{slope}");

    // Through the plant: the servo after 1 s of 0.01 s steps equals the closed form.
    let mut plant = Aerostat::new(servo_params(1.0, 0.2), State::default()).unwrap();
    let cmd = Command {
        f: [5.0; 4],
        mu: [1.0; 4],
    };
    let trace = servo_trace(&mut plant, &cmd, &Faults::default(), 100, 0.01);
    assert!((trace[99][2] - late).abs() < 1e-12);
}

#[test]
fn a_stuck_vane_ignores_the_rate() {
    let mut plant = Aerostat::new(servo_params(0.1, 0.0), State::default()).unwrap();
    let cmd = Command {
        f: [5.0; 4],
        mu: [1.0; 4],
    };
    let mut faults = Faults::default();
    faults[1] = PropellerFault::angle_stuck(-2.0);
    let act = plant.step(&cmd, &faults, &[0.0; 3], 0.01).unwrap();
    // Propeller 2 is at its stuck angle at once; the free ones have turned 0.1 * 0.01 rad.
    assert_eq!(act.mu[1], -2.0);
    assert!((act.mu[0] - 0.001).abs() < 1e-15);
    // The angle offset applies to the servo's angle.
    faults[1] = PropellerFault::default();
    faults[3] = PropellerFault::angle_offset(0.3);
    let act = plant.step(&cmd, &faults, &[0.0; 3], 0.01).unwrap();
    assert!((act.mu[3] - (0.002 + 0.3)).abs() < 1e-15);
    // Freed, propeller 2 is back on its servo, which kept following the command.
    assert!((act.mu[1] - 0.002).abs() < 1e-15);
}

#[test]
fn the_thrust_turns_with_the_servo_inside_the_rk4_steps() {
    // No drag, no yaw damping; propellers 1 and 3 at thrust f turn from 0 at w = 1 rad/s, the
    // first towards +pi/2, the third towards -pi/2: their horizontal forces f sin(w t) and
    // -f sin(w t) cancel in the yaw moment (both arms are -Rp) and add in Fx and Fy (eq 4:
    // Fx = h f1H - h f3H, Fy = -h f1H + h f3H, h = sqrt(2)/2), the vertical ones add in Fz.
    // With r = 0 and m11 = m22 the Coriolis terms vanish, so for t < pi/2:
    //   u(t) =  2 h f (1 - cos wt) / (w (m + m11)),  v(t) = -u(t),
    //   w(t) = -2 f sin(wt) / (w (m + m33)).
    let p = Params {
        rho: 0.0,
        c_r1: 0.0,
        c_r2: 0.0,
        ..servo_params(1.0, 0.0)
    };
    let (f, w) = (10.0, 1.0);
    let mut plant = Aerostat::new(p.clone(), State::default()).unwrap();
    let cmd = Command {
        f: [f, 0.0, f, 0.0],
        mu: [FRAC_PI_2, 0.0, -FRAC_PI_2, 0.0],
    };
    for _ in 0..100 {
        plant
            .step(&cmd, &Faults::default(), &[0.0; 3], 0.01)
            .unwrap();
    }
    let t: f64 = 1.0;
    let u = 2.0 * FRAC_1_SQRT_2 * f * (1.0 - (w * t).cos()) / (w * (p.m + p.m11));
    let heave = -2.0 * f * (w * t).sin() / (w * (p.m + p.m33));
    let nu = plant.state().nu;
    assert!((nu[0] - u).abs() < 1e-10, "u {} vs {u}", nu[0]);
    assert!((nu[1] + u).abs() < 1e-10, "v {} vs {}", nu[1], -u);
    assert!((nu[2] - heave).abs() < 1e-10, "w {} vs {heave}", nu[2]);
    assert!(nu[3].abs() < 1e-12);
    // Holding each step's end angle over the step (a clip after the step) would be off by
    // about half a step of the turn: u would differ by about 1e-4 relative, far above 1e-10.
}

#[test]
fn the_paper_actuator_is_the_default_and_applies_the_command_at_once() {
    let p = Params::default();
    assert!(p.servo().is_instantaneous());
    let mut plant = Aerostat::new(p, State::default()).unwrap();
    let cmd = Command {
        f: [5.0; 4],
        mu: [3.0, -3.0, 1.0, 4.0],
    };
    let act = plant
        .step(&cmd, &Faults::default(), &[0.0; 3], 0.01)
        .unwrap();
    assert_eq!(act.mu, [3.0, -3.0, 1.0, 4.0 - 2.0 * PI]);
    assert_eq!(plant.servo_angles(), act.mu);
}

#[test]
fn bad_servo_parameters_are_refused_with_a_sentence() {
    for rate in [0.0, -1.0, f64::NAN, f64::NEG_INFINITY] {
        let e = Aerostat::new(servo_params(rate, 0.0), State::default()).unwrap_err();
        assert!(matches!(
            e,
            PlantError::InvalidParameter {
                field: "mu_rate_max",
                ..
            }
        ));
        assert!(e.to_string().contains("mu_rate_max"), "{e}");
        assert!(e.to_string().contains("> 0"), "{e}");
    }
    for tau in [-0.1, f64::NAN, f64::INFINITY] {
        let e = Aerostat::new(servo_params(1.0, tau), State::default()).unwrap_err();
        assert!(
            matches!(
                e,
                PlantError::InvalidParameter {
                    field: "servo_tau",
                    ..
                }
            ),
            "{e}"
        );
    }
    let mut plant = Aerostat::new(servo_params(1.0, 0.0), State::default()).unwrap();
    assert!(plant.set_servo_angles([0.0, f64::NAN, 0.0, 0.0]).is_err());
    assert_eq!(plant.servo_angles(), [0.0; 4]);
}

#[test]
fn an_unlimited_rate_survives_json() {
    let p = Params::default();
    let json = serde_json::to_string(&p).unwrap();
    assert!(json.contains("\"mu_rate_max\":null"), "{json}");
    assert_eq!(serde_json::from_str::<Params>(&json).unwrap(), p);
    let limited = servo_params(0.5, 0.1);
    let back: Params = serde_json::from_str(&serde_json::to_string(&limited).unwrap()).unwrap();
    assert_eq!(back, limited);
}
