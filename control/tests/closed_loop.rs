//! The closed loop of Fig. 8: plant with faulty actuators, observer, PID, compensation and
//! allocation.
//!
//! Invariants: the paper scenario reaches its target with either allocator and the `qp`
//! commands never leave the actuator limits; a constant thrust deficit leaves the steady error
//! that a proportional loop must leave (deficit / (kp M)) unless the fault is compensated; a
//! stuck propeller keeps its angle while the others still reach the target; with actuator
//! compensation `qp` never turns a propeller with a positive offset estimate by 90 degrees or
//! more in one sample; bad input changes nothing.

use std::f64::consts::{FRAC_PI_6, PI};

use control::{
    paper_faults, ClosedLoop, Compensation, ControllerSettings, Measurement, Mode, PAPER_TARGET,
};
use control::{Controller, KnownHealth};
use plant::{Faults, Params, PropellerFault, State};

const DT: f64 = 0.01;

/// Runs `duration` seconds with the fault schedule, calling `check` after every step.
fn run(
    cl: &mut ClosedLoop,
    target: &[f64; 4],
    duration: f64,
    faults: impl Fn(f64) -> Faults,
    mut check: impl FnMut(&ClosedLoop),
) {
    let n = (duration / DT).round() as usize;
    for k in 0..n {
        let t = k as f64 * DT;
        cl.advance(target, &faults(t), &[0.0; 3], DT).unwrap();
        check(cl);
    }
}

fn position_error(cl: &ClosedLoop, target: &[f64; 4]) -> f64 {
    let eta = cl.plant().state().eta;
    (0..3)
        .map(|j| (eta[j] - target[j]).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn closed_loop(mode: Mode, compensation: Compensation, params: Params) -> ClosedLoop {
    let settings = ControllerSettings {
        allocator: mode,
        compensation,
        nominal: params.clone(),
        ..ControllerSettings::default()
    };
    ClosedLoop::new(params, State::default(), settings).unwrap()
}

#[test]
fn paper_scenario_with_qp_ends_within_half_a_metre_and_respects_the_limits() {
    let mut cl = closed_loop(Mode::Qp, Compensation::Force, Params::default());
    let mut saturated_steps = 0;
    run(&mut cl, &PAPER_TARGET, 200.0, paper_faults, |cl| {
        let c = cl.command();
        for i in 0..4 {
            assert!((0.0..=20.0).contains(&c.f[i]), "f_cmd[{i}] = {}", c.f[i]);
            assert!(c.mu[i] > -PI && c.mu[i] <= PI, "mu_cmd[{i}] = {}", c.mu[i]);
        }
        if cl.last_output().unwrap().allocation.saturated {
            saturated_steps += 1;
        }
    });
    let err = position_error(&cl, &PAPER_TARGET);
    assert!(err < 0.5, "final position error {err} m");
    // The initial demand, M kp e = (82.8 * 2, 82.8 * 1, 111 * 1.5) N, is far beyond the 4 x 20 N
    // the propellers have: the run must have saturated, or the limits were not tested.
    assert!(
        saturated_steps > 100,
        "saturated for {saturated_steps} steps only"
    );
}

#[test]
fn paper_scenario_with_pinv_also_reaches_the_target() {
    let mut cl = closed_loop(Mode::Pinv, Compensation::Force, Params::default());
    run(&mut cl, &PAPER_TARGET, 200.0, paper_faults, |cl| {
        assert!(cl.command().f.iter().all(|f| (0.0..=20.0).contains(f)));
    });
    assert!(position_error(&cl, &PAPER_TARGET) < 0.5);
}

#[test]
fn with_actuator_compensation_qp_keeps_offset_propellers_from_reversing() {
    // With the estimated offsets handed to the allocator, Qp gives every propeller whose
    // estimate exceeds the cut threshold a floor cut at its previous angle plus its angle
    // offset; the new actual angle is mu_cmd plus the same offset, so the command itself turns
    // by less than 90 degrees from one sample to the next (by construction, checked here
    // through the whole loop). Pinv has no such bound (the study's summary counts its
    // reversals).
    let mut cl = closed_loop(Mode::Qp, Compensation::Actuator, Params::default());
    let threshold = allocator::CUT_MIN_FLOOR * 20.0;
    let mut prev: Option<[f64; 4]> = None;
    let mut floored = 0usize;
    run(&mut cl, &PAPER_TARGET, 200.0, paper_faults, |cl| {
        let out = cl.last_output().unwrap();
        let mu = out.command.mu;
        if let Some(p) = prev {
            for i in 0..4 {
                let turn = plant::wrap_angle(mu[i] - p[i]).abs();
                if out.d_hat[i] > threshold {
                    floored += 1;
                    assert!(
                        turn < PI / 2.0,
                        "#{i} turned {turn} rad with d_hat {}",
                        out.d_hat[i]
                    );
                }
            }
        }
        prev = Some(mu);
    });
    // The schedule gives #1, #2, #4 positive offsets for most of the run: the bound was tested.
    assert!(floored > 20_000, "only {floored} floored samples");
    assert!(position_error(&cl, &PAPER_TARGET) < 0.5);
}

/// An aerostat 20 N heavier than its buoyancy hovers on four vertical propellers. The PID of
/// eq (22)-(23) has no weight feed-forward and no altitude integrator (ki_w = 0), so it holds
/// the aerostat where the proportional demand M33 kp_w e supplies the missing lift.
/// With offsets df = (3, 1, -5, -4) every propeller still produces `f + df > 0` near hover, and
/// the thrust falls short by -sum(df) = 5 N more: uncompensated, M33 kp_w e = 20 + 5 N, so
/// e = 25 / (110.9521 * 0.05) = 4.5065 m. With the estimated fault force compensated (eq 24)
/// the 5 N are cancelled and e = 20 / (110.9521 * 0.05) = 3.6052 m. The observer sees only the
/// sum of the offsets here (all sin mu = 0), and the sum is all the compensation needs.
#[test]
fn compensation_removes_the_steady_error_of_a_thrust_deficit() {
    let params = Params {
        buoyancy: Params::default().m * Params::default().g - 20.0,
        ..Params::default()
    };
    let faults = |_t: f64| -> Faults {
        let df = [3.0, 1.0, -5.0, -4.0];
        std::array::from_fn(|i| PropellerFault::thrust_offset(df[i]))
    };
    let target = [0.0; 4];
    let m33_kp = (72.0 + 38.9521) * 0.05;
    // The missing lift each compensation leaves to the proportional demand, N.
    let deficits = [
        (Compensation::None, 25.0),
        (Compensation::Force, 20.0),
        (Compensation::Actuator, 20.0),
    ];
    for (comp, deficit) in deficits {
        let mut cl = closed_loop(Mode::Qp, comp, params.clone());
        run(&mut cl, &target, 300.0, faults, |_| {});
        let z = cl.plant().state().eta[2];
        let expected = deficit / m33_kp;
        assert!(
            (z - expected).abs() < 0.01,
            "{comp:?}: steady error {z} m, expected {expected} m"
        );
    }
}

#[test]
fn propeller_stuck_at_pi_over_6_keeps_its_angle_and_the_target_is_reached() {
    let faults = |t: f64| -> Faults {
        let mut f = paper_faults(t);
        f[0] = PropellerFault::angle_stuck(FRAC_PI_6);
        f
    };
    let mut cl = closed_loop(Mode::Qp, Compensation::Actuator, Params::default());
    run(&mut cl, &PAPER_TARGET, 200.0, faults, |cl| {
        assert_eq!(
            cl.actuation().mu[0],
            FRAC_PI_6,
            "a stuck propeller cannot turn"
        );
        assert!(cl.command().f.iter().all(|f| (0.0..=20.0).contains(f)));
    });
    let err = position_error(&cl, &PAPER_TARGET);
    assert!(err < 0.5, "final position error {err} m");
}

#[test]
fn the_allocator_can_be_switched_between_steps() {
    let mut cl = closed_loop(Mode::Pinv, Compensation::Force, Params::default());
    run(&mut cl, &PAPER_TARGET, 100.0, paper_faults, |_| {});
    cl.controller_mut().set_mode(Mode::Qp);
    run(
        &mut cl,
        &PAPER_TARGET,
        100.0,
        |t| paper_faults(t + 100.0),
        |_| {},
    );
    assert_eq!(cl.controller().settings().allocator, Mode::Qp);
    assert!(position_error(&cl, &PAPER_TARGET) < 0.5);
}

#[test]
fn a_nan_measurement_is_refused_and_changes_nothing() {
    let mut c = Controller::new(ControllerSettings::default()).unwrap();
    let good = Measurement::default();
    let known = [KnownHealth::default(); 4];
    c.step(&PAPER_TARGET, &good, &known).unwrap();
    let before = (*c.observer(), *c.pid());
    let mut bad = good;
    bad.nu_dot[2] = f64::NAN;
    let err = c.step(&PAPER_TARGET, &bad, &known).unwrap_err().to_string();
    assert!(err.contains("nu_dot[3]"), "{err}");
    assert_eq!((*c.observer(), *c.pid()), before);
    // And a bad setting is refused at construction, by name.
    let err = Controller::new(ControllerSettings {
        ts: 0.0,
        ..ControllerSettings::default()
    })
    .unwrap_err()
    .to_string();
    assert!(err.contains("Ts"), "{err}");
}

#[test]
fn one_long_step_equals_many_short_ones() {
    // The controller samples on the Ts grid whatever the communication step, so 1 s in one
    // call and 100 calls of 0.01 s take the same plant sub-steps and give the same trajectory,
    // bit for bit.
    let mut a = closed_loop(Mode::Qp, Compensation::Force, Params::default());
    let mut b = a.clone();
    let faults = paper_faults(0.0);
    a.advance(&PAPER_TARGET, &faults, &[0.0; 3], 1.0).unwrap();
    for _ in 0..100 {
        b.advance(&PAPER_TARGET, &faults, &[0.0; 3], 0.01).unwrap();
    }
    let (sa, sb) = (a.plant().state(), b.plant().state());
    for j in 0..4 {
        assert!(sa.eta[j] == sb.eta[j], "eta[{j}]");
        assert!(sa.nu[j] == sb.nu[j], "nu[{j}]");
    }
}

#[test]
fn a_restored_memory_replays_bit_for_bit() {
    let mut cl = closed_loop(Mode::Qp, Compensation::Actuator, Params::default());
    run(&mut cl, &PAPER_TARGET, 30.0, paper_faults, |_| {});
    let saved = cl.memory();
    run(
        &mut cl,
        &PAPER_TARGET,
        20.0,
        |t| paper_faults(t + 30.0),
        |_| {},
    );
    let first = *cl.plant().state();

    // Into a fresh loop with the same settings, through serde (as an FMU state blob would).
    let json = serde_json::to_string(&saved).unwrap();
    let mut other = closed_loop(Mode::Qp, Compensation::Actuator, Params::default());
    other
        .restore_memory(&serde_json::from_str(&json).unwrap())
        .unwrap();
    run(
        &mut other,
        &PAPER_TARGET,
        20.0,
        |t| paper_faults(t + 30.0),
        |_| {},
    );
    assert_eq!(*other.plant().state(), first);
    assert_eq!(other.time(), cl.time());

    // A corrupted memory is refused and the loop is unchanged.
    let mut bad = saved.clone();
    bad.controller.observer.d_hat[1] = f64::NAN;
    let before = other.memory();
    assert!(other.restore_memory(&bad).is_err());
    assert_eq!(other.memory(), before);
}

#[test]
fn a_step_of_more_than_a_million_samples_is_refused() {
    // Ts = 0.01 s: a 1e5 s step would hold 1e7 samples (minutes of computation); refused
    // before any work, and the loop is unchanged.
    let mut cl = closed_loop(Mode::Qp, Compensation::Force, Params::default());
    let before = cl.memory();
    let err = cl
        .advance(&PAPER_TARGET, &Faults::default(), &[0.0; 3], 1e5)
        .unwrap_err()
        .to_string();
    assert!(err.contains("1e6 controller samples"), "{err}");
    assert_eq!(cl.memory(), before);
}
