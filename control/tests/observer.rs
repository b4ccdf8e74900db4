//! The thrust-offset observer of eq (18)-(21) against the plant.
//!
//! Invariants: with a constant thrust offset and an exact model, the estimation error of the
//! exactly discretised filter obeys `e_k = e_0 exp(-p k Ts)` (eq 19) wherever `T S_f` is well
//! conditioned; at the singularity the unobservable combination of offsets keeps its estimate
//! and everything stays finite; the estimated fault force equals the plant's fault force once
//! the estimate equals the true offsets.

use control::{Observer, ObserverSettings};
use plant::{actuate, Aerostat, Command, Faults, Params, PropellerFault, State};

const TS: f64 = 0.01;

fn faults_df(df: [f64; 4]) -> Faults {
    std::array::from_fn(|i| PropellerFault::thrust_offset(df[i]))
}

/// Runs the open-loop plant under a constant command and feeds the observer; returns the
/// estimates at the requested times and the smallest sigma seen.
fn run_observer(
    cmd: &Command,
    faults: &Faults,
    e: [f64; 4],
    times: &[f64],
    settings: &ObserverSettings,
) -> (Vec<[f64; 4]>, f64) {
    let params = Params::default();
    let mut plant = Aerostat::new(params.clone(), State::default()).unwrap();
    let mut observer = Observer::default();
    let mut out = Vec::new();
    let mut sigma_min = f64::INFINITY;
    let mut k = 0usize;
    for &t in times {
        let n_target = (t / TS).round() as usize;
        while k < n_target {
            let act = plant.step(cmd, faults, &[0.0; 3], TS).unwrap();
            let accel = plant.acceleration(&act, &[0.0; 3]);
            let up = observer.update(
                settings,
                &params,
                TS,
                plant.state(),
                &accel,
                cmd,
                &act.mu,
                &e,
            );
            sigma_min = sigma_min.min(up.sigma_min);
            k += 1;
        }
        out.push(observer.d_hat);
    }
    (out, sigma_min)
}

/// The observer's estimate after `t` seconds of 10 N on every propeller at the angles `mu`,
/// with the thrust offsets `df` (no loss, default settings), and the smallest sigma seen.
fn estimate_at_angles(mu: [f64; 4], df: [f64; 4], t: f64) -> ([f64; 4], f64) {
    let cmd = Command { f: [10.0; 4], mu };
    let (est, sigma) = run_observer(
        &cmd,
        &faults_df(df),
        [0.0; 4],
        &[t],
        &ObserverSettings::default(),
    );
    (est[0], sigma)
}

/// Asserts that every estimate is within `tol` of `expected`.
fn assert_near(what: &str, d_hat: &[f64; 4], expected: [f64; 4], tol: f64) {
    for i in 0..4 {
        assert!(
            (d_hat[i] - expected[i]).abs() < tol,
            "{what}: d_hat[{i}] = {}, expected {}",
            d_hat[i],
            expected[i]
        );
    }
}

/// Angles at which T S_f is well conditioned: no sin mu_i = 0 and
/// cot mu_1 - cot mu_2 + cot mu_3 - cot mu_4 = 1.462 - 0.389 + 0.458 + 1.776 = 3.31, far from 0
/// (its smallest singular value is 0.77).
fn generic_command() -> Command {
    Command {
        f: [8.0, 6.0, 10.0, 7.0],
        mu: [0.6, 1.2, -2.0, 2.6],
    }
}

#[test]
fn estimate_converges_at_rate_p_where_well_conditioned() {
    let df = [3.0, 1.0, -5.0, -4.0]; // the paper's first fault phase
    let times = [5.0, 10.0, 20.0, 30.0];
    let settings = ObserverSettings::default();
    let (est, sigma) = run_observer(
        &generic_command(),
        &faults_df(df),
        [0.0; 4],
        &times,
        &settings,
    );
    assert!(
        sigma > 0.5,
        "the test geometry must be well conditioned, sigma_min = {sigma}"
    );
    for (t, d_hat) in times.iter().zip(&est) {
        // Eq (19) discretised exactly: e_k = e_0 (exp(-p Ts))^k = e_0 exp(-p t), with e_0 = -df.
        let decay = (-0.1 * t).exp();
        assert_near(
            &format!("t = {t}"),
            d_hat,
            df.map(|d| d * (1.0 - decay)),
            1e-6,
        );
    }
}

#[test]
fn observer_gain_sets_the_rate() {
    // P = 0.5 instead of 0.1: after 4 s the error is exp(-2) of the initial one.
    let df = [2.0, -1.5, 0.5, 1.0];
    let settings = ObserverSettings {
        p: [0.5; 4],
        ..ObserverSettings::default()
    };
    let (est, _) = run_observer(
        &generic_command(),
        &faults_df(df),
        [0.0; 4],
        &[4.0],
        &settings,
    );
    let expected = df.map(|d| d * (1.0 - (-2.0f64).exp()));
    assert_near("P = 0.5", &est[0], expected, 1e-6);
}

#[test]
fn unobservable_offsets_are_frozen_at_the_fig3_singularity() {
    // mu = (pi/2, pi/2, -pi/2, -pi/2): cos mu_i = 0 removes the vertical row and the horizontal
    // rows [s s -s -s; -s s s -s; -Rp -Rp -Rp -Rp] diag(1, 1, -1, -1) annihilate
    // v = (1, -1, -1, 1)/2. The observable part of df converges, the part along v stays 0.
    use std::f64::consts::FRAC_PI_2;
    let df = [3.0, 1.0, -5.0, -4.0];
    let mu = [FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, -FRAC_PI_2];
    let (d_hat, sigma) = estimate_at_angles(mu, df, 120.0);
    assert!(
        sigma < 1e-6,
        "the Fig. 3 geometry is singular, sigma_min = {sigma}"
    );
    let v = [0.5, -0.5, -0.5, 0.5];
    let along: f64 = (0..4).map(|i| df[i] * v[i]).sum(); // (3 - 1 + 5 - 4)/2 = 1.5
    assert!(d_hat.iter().all(|d| d.is_finite()));
    let est_along: f64 = (0..4).map(|i| d_hat[i] * v[i]).sum();
    assert!(
        est_along.abs() < 1e-9,
        "unobservable part moved: {est_along}"
    );
    // After 120 s the observable part has converged to within exp(-12) = 6e-6 of its value.
    let expected = std::array::from_fn(|i| df[i] - along * v[i]);
    assert_near("observable part", &d_hat, expected, 1e-4);
}

#[test]
fn all_vertical_propellers_leave_only_the_vertical_sum_observable() {
    // mu = 0: every sin mu_i = 0, A = [0; 0; -1 -1 -1 -1; 0]: rank 1, only the sum of the
    // offsets shows (in Fz). The estimate converges to the mean offset on every propeller
    // (the minimum-norm point with the right sum, starting from 0).
    let df = [3.0, 1.0, -5.0, -4.0];
    let (d_hat, _) = estimate_at_angles([0.0; 4], df, 150.0);
    let mean = df.iter().sum::<f64>() / 4.0; // -1.25
    assert_near("the mean", &d_hat, [mean; 4], 1e-5);
}

/// The observer's estimate after `t` seconds of the generic command with thrust offsets `df`
/// and efficiency losses `e`, the losses told to it (default settings).
fn estimate_told_the_losses(df: [f64; 4], e: [f64; 4], t: f64) -> [f64; 4] {
    let mut faults = faults_df(df);
    for (fault, e) in faults.iter_mut().zip(e) {
        fault.e = e;
    }
    let (est, _) = run_observer(
        &generic_command(),
        &faults,
        e,
        &[t],
        &ObserverSettings::default(),
    );
    est[0]
}

#[test]
fn known_efficiency_loss_is_separated_from_the_offset() {
    // e = 0.25 on propeller 2 and df = 2 N: the actual thrust is 0.75 (6 + 2) = 6 N; with e
    // known, the observer recovers df = 2 N, not the lumped 6 - 6 = 0 N.
    let est = estimate_told_the_losses([0.0, 2.0, 0.0, 0.0], [0.0, 0.25, 0.0, 0.0], 100.0);
    let expected = 2.0 * (1.0 - (-10.0f64).exp());
    assert!((est[1] - expected).abs() < 1e-6, "{}", est[1]);
    for i in [0, 2, 3] {
        assert!(est[i].abs() < 1e-8);
    }
}

#[test]
fn dead_propeller_offset_is_frozen_and_finite() {
    let est = estimate_told_the_losses([1.0; 4], [0.0, 0.0, 1.0, 0.0], 60.0);
    assert_eq!(est[2], 0.0, "a dead propeller's offset cannot be observed");
    for i in [0, 1, 3] {
        // The other three are still measured (their three columns stay independent here).
        assert!(
            (est[i] - (1.0 - (-6.0f64).exp())).abs() < 1e-6,
            "{i}: {}",
            est[i]
        );
    }
}

#[test]
fn estimated_fault_force_equals_the_plant_fault_force_when_converged() {
    let params = Params::default();
    let cmd = generic_command();
    let mut faults = faults_df([3.0, 1.0, -5.0, -4.0]);
    faults[0].dmu = 0.3;
    faults[2].dmu = 0.2;
    let act = actuate(&cmd, &faults, &params);
    let observer = Observer {
        d_hat: [3.0, 1.0, -5.0, -4.0],
    };
    let d = observer.fault_force(&params, &cmd, &act.mu, &[0.0; 4]);
    for (j, (est, truth)) in d.iter().zip(act.fault_forces).enumerate() {
        assert!((est - truth).abs() < 1e-12, "{j}: {est} vs {truth}");
    }
}

#[test]
fn settings_are_validated() {
    let bad = ObserverSettings {
        p: [0.1, 0.0, 0.1, 0.1],
        ..ObserverSettings::default()
    };
    let err = bad.validate().unwrap_err().to_string();
    assert!(err.contains("P[2]"), "{err}");
    let bad = ObserverSettings {
        threshold: f64::NAN,
        ..ObserverSettings::default()
    };
    assert!(bad.validate().is_err());
}
