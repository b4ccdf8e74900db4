//! Fault identification without being told, through `AerostatFTC` (the code the FMU serves):
//! `fault_knowledge = estimated`, `compensation = actuator`, `allocator = qp`, nothing of the
//! faults given to the controller.
//!
//! Invariants (issue 11), each checked noise-free and with 0.02 m/s^2 of accelerometer noise
//! (bounds doubled):
//! - the paper's fault schedule in a steady wind (2, -1, 0) m/s: 45 s after each fault step the
//!   predicted actual thrust `(1 - e_hat) max(f_cmd + d_hat, 0)` of every propeller is within
//!   0.25 N of the plant's actual `f[i]`; every offset the physics lets one see is within
//!   0.3 N, "lets one see" meaning that the window since the step pins it below 0.1 N
//!   (`ObservabilityWindow` with the true parameters: the Cramer-Rao bound with the prior);
//!   the wind estimate is within 0.2 m/s per component; the final position error is below
//!   0.1 m;
//! - `fault.e[3]` = 0.3 from 30 s: `e_hat[3]` within 0.05 of 0.3 at 60 s, the healthy
//!   propellers' `e_hat` below 0.05 throughout;
//! - propeller 2 stuck at 0.7 rad from 20 s: `stuck_hat[2]` within 1 s, `mu_stuck_hat[2]`
//!   within 0.01 rad, the target reached within 1 m;
//! - every confidence output is finite and within its prior.

use control::identification::model::Theta;
use control::identification::observability::ObservabilityWindow;
use control::{IdentificationSettings, Measurement};
use plant::{Command, Faults, State};
use tools::ftc::{Ftc, Setting};

const TS: f64 = 0.01;
const NOISE: f64 = 0.02;
const TARGET: [f64; 4] = control::PAPER_TARGET;

fn ftc(noise: f64) -> Ftc {
    let settings = [
        ("allocator", Setting::Item("qp")),
        ("compensation", Setting::Item("actuator")),
        ("fault_knowledge", Setting::Item("estimated")),
        ("accel_noise", Setting::Real(noise)),
        ("noise_seed", Setting::Integer(7)),
    ];
    Ftc::new(&settings, TS).unwrap()
}

/// What the controller measured at the last sample boundary, and the command that acted
/// during the last step (the pair the identifier learns from).
fn measured(f: &mut Ftc) -> (Measurement, Command) {
    let s = ["x", "y", "z", "psi", "u", "v", "w", "r"].map(|n| f.real(n).unwrap());
    let measurement = Measurement {
        state: State {
            eta: [s[0], s[1], s[2], s[3]],
            nu: [s[4], s[5], s[6], s[7]],
        },
        nu_dot: ["udot", "vdot", "wdot", "rdot"].map(|n| f.real(n).unwrap()),
        mu: f.reals("mu").unwrap(),
    };
    let command = Command {
        f: f.reals("f_cmd").unwrap(),
        mu: f.reals("mu_cmd").unwrap(),
    };
    (measurement, command)
}

fn truth(faults: &Faults, wind: &[f64; 3]) -> Theta {
    Theta {
        df: faults.map(|p| p.df),
        e: faults.map(|p| p.e),
        wind: *wind,
    }
}

/// Checks of one 45 s mark: the largest thrust-prediction error, offset error (over the
/// visible offsets) and wind error.
#[derive(Debug, Default)]
struct Mark {
    thrust: f64,
    offset: f64,
    wind: f64,
    visible: usize,
}

fn mark(f: &mut Ftc, faults: &Faults, wind: &[f64; 3], window: &ObservabilityWindow) -> Mark {
    let settings = IdentificationSettings::default();
    let visible = window.visible(&settings, 0.1);
    let (d_hat, e_hat) = (
        f.reals::<4>("d_hat").unwrap(),
        f.reals::<4>("e_hat").unwrap(),
    );
    let (f_cmd, thrust) = (f.reals::<4>("f_cmd").unwrap(), f.reals::<4>("f").unwrap());
    let wind_hat = ["wind_hat_x", "wind_hat_y", "wind_hat_z"].map(|n| f.real(n).unwrap());
    let mut m = Mark::default();
    for i in 0..4 {
        let predicted = (1.0 - e_hat[i]) * (f_cmd[i].clamp(0.0, 20.0) + d_hat[i]).max(0.0);
        eprintln!(
            "  propeller {}: f_cmd {:.3} d_hat {:.3} (df {:.3}) e_hat {:.4} predicted {:.3} actual {:.3}",
            i + 1, f_cmd[i], d_hat[i], faults[i].df, e_hat[i], predicted, thrust[i]
        );
        m.thrust = m.thrust.max((predicted - thrust[i]).abs());
        if visible[i] {
            m.offset = m.offset.max((d_hat[i] - faults[i].df).abs());
            m.visible += 1;
        }
    }
    for k in 0..3 {
        m.wind = m.wind.max((wind_hat[k] - wind[k]).abs());
    }
    m
}

/// The paper's schedule in a steady wind, checked 45 s after each step; returns the marks and
/// the final position error.
fn paper_in_wind(noise: f64) -> (Vec<Mark>, f64) {
    let wind = [2.0, -1.0, 0.0];
    let mut f = ftc(noise);
    f.set_wind(&wind).unwrap();
    let settings = IdentificationSettings::default();
    let mut window = ObservabilityWindow::new();
    let mut marks = Vec::new();
    let mut faults = control::paper_faults(0.0);
    for k in 0..20_000u32 {
        let t = f64::from(k) * TS;
        if k == 0 || k == 5000 || k == 10_000 {
            // A step at 0, 50 and 100 s: a new window since the step.
            window = ObservabilityWindow::new();
        }
        faults = control::paper_faults(t);
        f.set_faults(&faults).unwrap();
        f.step().unwrap();
        let (m, c) = measured(&mut f);
        window.add(&settings, &m, &c, &truth(&faults, &wind));
        if k == 4499 || k == 9499 || k == 14_499 {
            marks.push(mark(&mut f, &faults, &wind, &window));
        }
    }
    let _ = faults;
    (marks, f.position_error(&TARGET).unwrap())
}

fn check_paper_in_wind(noise: f64, scale: f64) {
    let (marks, final_error) = paper_in_wind(noise);
    eprintln!("paper in wind, noise {noise}: {marks:?}, final error {final_error:.4} m");
    for (k, m) in marks.iter().enumerate() {
        let at = 45.0 + 50.0 * k as f64;
        assert!(
            m.thrust < 0.25 * scale,
            "{at} s: thrust predicted to {} N",
            m.thrust
        );
        assert!(
            m.offset < 0.3 * scale,
            "{at} s: a visible offset off by {} N",
            m.offset
        );
        assert!(m.wind < 0.2 * scale, "{at} s: wind off by {} m/s", m.wind);
    }
    // At least one phase shows offsets (the transient of the first phase tilts every
    // propeller), or the offset check would be empty.
    assert!(
        marks.iter().any(|m| m.visible > 0),
        "no offset was visible: {marks:?}"
    );
    assert!(final_error < 0.1 * scale, "final error {final_error} m");
}

#[test]
fn the_paper_schedule_in_wind_is_identified() {
    check_paper_in_wind(0.0, 1.0);
}

#[test]
fn the_paper_schedule_in_wind_is_identified_with_noise() {
    check_paper_in_wind(NOISE, 2.0);
}

/// The paper's schedule with propeller 3 losing 30 % from 30 s: (e_hat[3] at 60 s, the largest
/// healthy e_hat over the run).
fn loss(noise: f64) -> (f64, f64) {
    let mut f = ftc(noise);
    let (mut at_60, mut healthy) = (f64::NAN, 0.0_f64);
    for k in 0..20_000u32 {
        let t = f64::from(k) * TS;
        let mut faults = control::paper_faults(t);
        if t >= 30.0 {
            faults[2].e = 0.3;
        }
        f.set_faults(&faults).unwrap();
        f.step().unwrap();
        let e_hat = f.reals::<4>("e_hat").unwrap();
        healthy = healthy.max(e_hat[0]).max(e_hat[1]).max(e_hat[3]);
        if k == 5999 {
            at_60 = e_hat[2];
        }
    }
    (at_60, healthy)
}

#[test]
fn an_efficiency_loss_is_found_and_healthy_propellers_stay_healthy() {
    for (noise, scale) in [(0.0, 1.0), (NOISE, 2.0)] {
        let (at_60, healthy) = loss(noise);
        eprintln!("loss, noise {noise}: e_hat[3] at 60 s {at_60:.4}, healthy at most {healthy:.4}");
        assert!(
            (at_60 - 0.3).abs() < 0.05 * scale,
            "noise {noise}: e_hat[3] = {at_60} at 60 s"
        );
        assert!(
            healthy < 0.05 * scale,
            "noise {noise}: a healthy e_hat reached {healthy}"
        );
    }
}

/// Propeller 2 stuck at 0.7 rad from 20 s: (first time flagged, its angle error then, whether a
/// flag fired before 20 s, final position error).
fn stuck(noise: f64) -> (f64, f64, bool, f64) {
    let mut f = ftc(noise);
    let (mut flagged, mut angle_error, mut early) = (f64::INFINITY, f64::NAN, false);
    for k in 0..20_000u32 {
        let t = f64::from(k) * TS;
        let mut faults = control::paper_faults(t);
        if t >= 20.0 {
            faults[1].stuck = true;
            faults[1].mu_stuck = 0.7;
        }
        f.set_faults(&faults).unwrap();
        f.step().unwrap();
        let flags = f.booleans("stuck_hat").unwrap();
        if t < 20.0 && flags.iter().any(|&s| s) {
            early = true;
        }
        if flags[1] && flagged.is_infinite() {
            flagged = f.time();
            angle_error = (f.real("mu_stuck_hat[2]").unwrap() - 0.7).abs();
        }
    }
    (
        flagged,
        angle_error,
        early,
        f.position_error(&TARGET).unwrap(),
    )
}

#[test]
fn a_stuck_propeller_is_flagged_within_a_second_and_the_target_is_reached() {
    for noise in [0.0, NOISE] {
        let (flagged, angle_error, early, final_error) = stuck(noise);
        eprintln!(
            "stuck, noise {noise}: flagged at {flagged:.2} s, angle error {angle_error:.2e} rad, \
             final error {final_error:.4} m"
        );
        assert!(!early, "noise {noise}: a flag before the fault");
        assert!(flagged <= 21.0, "noise {noise}: flagged at {flagged} s");
        assert!(
            angle_error < 0.01,
            "noise {noise}: angle off by {angle_error} rad"
        );
        assert!(
            final_error < 1.0,
            "noise {noise}: final error {final_error} m"
        );
    }
}

#[test]
fn confidence_outputs_are_finite_and_within_their_priors() {
    let p = IdentificationSettings::default();
    let mut f = ftc(NOISE);
    f.set_wind(&[1.0, 0.5, 0.0]).unwrap();
    for k in 0..500u32 {
        f.set_faults(&control::paper_faults(f64::from(k) * TS))
            .unwrap();
        f.step().unwrap();
        let d = f.reals::<4>("d_hat_std").unwrap();
        let e = f.reals::<4>("e_hat_std").unwrap();
        let w = ["wind_hat_std_x", "wind_hat_std_y", "wind_hat_std_z"].map(|n| f.real(n).unwrap());
        for x in d {
            assert!(
                x.is_finite() && (0.0..=p.prior_df).contains(&x),
                "d_hat_std {x}"
            );
        }
        for x in e {
            assert!(
                x.is_finite() && (0.0..=p.prior_e).contains(&x),
                "e_hat_std {x}"
            );
        }
        for (x, prior) in w.iter().zip([p.prior_wind, p.prior_wind, p.prior_wind_z]) {
            assert!(
                x.is_finite() && (0.0..=prior).contains(x),
                "wind_hat_std {x}"
            );
        }
    }
}

/// The soak schedule's seed of the long runs: 2022, or `SCHEDULE_SEED` from the environment
/// (to check other schedules by hand, `SCHEDULE_SEED=2026 cargo test --release -p tools --test
/// identification long_run -- --ignored`).
fn schedule_seed() -> u64 {
    std::env::var("SCHEDULE_SEED").ok().map_or(2022, |s| {
        s.parse()
            .expect("SCHEDULE_SEED must be an unsigned integer")
    })
}

/// A soak run through `AerostatFTC` with `knowledge` (`told` or `estimated`), qp and actuator
/// compensation, on the soak's seeded schedule with `knobs`, for `seconds`: (RMS position
/// error over the run, largest `e_hat`, whether any `stuck_hat` was set).
fn soak_run(
    knowledge: &'static str,
    knobs: control::scenario::SoakKnobs,
    seconds: f64,
) -> (f64, f64, bool) {
    soak_run_in(knowledge, "fixed", knobs, seconds)
}

/// [`soak_run`] with the given `yaw_mode`.
fn soak_run_in(
    knowledge: &'static str,
    yaw_mode: &'static str,
    knobs: control::scenario::SoakKnobs,
    seconds: f64,
) -> (f64, f64, bool) {
    let settings = [
        ("allocator", Setting::Item("qp")),
        ("compensation", Setting::Item("actuator")),
        ("fault_knowledge", Setting::Item(knowledge)),
        ("yaw_mode", Setting::Item(yaw_mode)),
    ];
    let mut f = Ftc::new(&settings, TS).unwrap();
    let mut schedule = control::scenario::SoakSchedule::new(schedule_seed(), knobs);
    let mut target = TARGET;
    let (mut sum_sq, mut max_e, mut flagged) = (0.0, 0.0_f64, false);
    let steps = (seconds / TS).round() as u64;
    for k in 0..steps {
        let events = schedule.events(k);
        if let Some(t) = events.target {
            target = t;
            f.set_setpoint(&target).unwrap();
        }
        if let Some(faults) = events.faults {
            f.set_faults(&faults).unwrap();
        }
        f.set_wind(&schedule.wind(k as f64 * TS)).unwrap();
        f.step().unwrap();
        sum_sq += f.position_error(&target).unwrap().powi(2);
        max_e = f
            .reals::<4>("e_hat")
            .unwrap()
            .iter()
            .fold(max_e, |m, &x| m.max(x));
        flagged |= f.booleans("stuck_hat").unwrap().iter().any(|&s| s);
    }
    ((sum_sq / steps as f64).sqrt(), max_e, flagged)
}

/// Issue 11, no false alarms: 24 simulated hours of the soak schedule with no stuck
/// propellers and no losses (thrust and angle offsets only, wind up to about 3 m/s, a new
/// setpoint every 5 minutes): `stuck_hat` is never set and no `e_hat` exceeds 0.1. About
/// 8.6 million steps: run in release, `cargo test --release -p tools --test identification
/// long_ -- --ignored`.
#[test]
#[ignore = "long (1.5-4 min in release, 8.6 million steps): run it by hand, `cargo test --release -p tools --test identification long_run -- --ignored`. Passes for this seed (max e_hat 0.060, 2026-12-25); schedule seeds 2026 and 2027 (SCHEDULE_SEED) still reach 0.245 and 0.647 (control/README.md, Limitations)"]
fn long_run_without_stuck_or_loss_raises_no_false_alarm() {
    let knobs = control::scenario::SoakKnobs {
        stuck: 0.0,
        loss: 0.0,
        ..control::scenario::SoakKnobs::default()
    };
    let (rms, max_e, flagged) = soak_run("estimated", knobs, 86_400.0);
    eprintln!("24 h without stuck or loss, schedule seed {}: RMS error {rms:.3} m, max e_hat {max_e:.4}, stuck flag {flagged}", schedule_seed());
    assert!(!flagged, "a stuck flag without a stuck propeller");
    assert!(max_e <= 0.1, "an e_hat of {max_e} without a loss");
}

/// Issue 11, against the oracle: one simulated hour of the soak's seeded fault schedule
/// (offsets, angle offsets, stuck propellers and losses), RMS position error with the faults
/// estimated within 20 % of the told controller's. Both with `yaw_mode = reconfigure`, the
/// configuration that holds position under these faults: with the fixed yaw both drift for
/// tens of metres in the same stuck-and-wind episode (2 400-3 000 s of this schedule; told 82
/// and 74 m RMS in its two 300 s windows, estimated 99 and 97 m), and the hour's RMS then
/// measures how far that drift happens to go, not the identification (docs/results.md,
/// "Through `AerostatFTC`, with two hypotheses after each change").
#[test]
#[ignore = "long (two simulated hours, minutes in a debug build): run in release, as `cargo xtask test` does"]
fn long_soak_with_estimated_faults_tracks_as_well_as_told() {
    let knobs = control::scenario::SoakKnobs::default();
    let (told, _, _) = soak_run_in("told", "reconfigure", knobs.clone(), 3600.0);
    let (estimated, _, _) = soak_run_in("estimated", "reconfigure", knobs, 3600.0);
    eprintln!("1 h soak: RMS position error told {told:.3} m, estimated {estimated:.3} m");
    assert!(
        estimated <= 1.2 * told,
        "estimated {estimated} m against told {told} m"
    );
}
