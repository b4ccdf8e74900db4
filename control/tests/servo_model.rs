//! The controller's servo model (issue 13): with rate-limited servos the measured angle lags
//! the command, and a controller that read `mu - mu_cmd` as the angle offset would see the lag
//! as a fault. Its nominal model's `mu_rate_max` and `servo_tau` predict where the servos are,
//! so the measured angle offsets are the true ones.

use control::{paper_faults, ClosedLoop, Compensation, ControllerSettings, Mode, PAPER_TARGET};
use plant::{Params, State};

const TS: f64 = 0.01;

/// The paper's schedule (offsets from 0 s, angle offsets from 50 s) with servos of `rate`
/// rad/s in the plant and `assumed` rad/s in the controller's nominal model; the largest error
/// of the measured angle offsets against the true ones over the samples in `window`, and the
/// final position error.
fn run(allocator: Mode, rate: f64, assumed: f64, window: (f64, f64)) -> (f64, f64) {
    let plant = Params {
        mu_rate_max: rate,
        ..Params::default()
    };
    let nominal = Params {
        mu_rate_max: assumed,
        ..Params::default()
    };
    let settings = ControllerSettings {
        allocator,
        compensation: Compensation::Actuator,
        nominal,
        ..ControllerSettings::default()
    };
    let mut cl = ClosedLoop::new(plant, State::default(), settings).unwrap();
    let mut worst: f64 = 0.0;
    for k in 0..(120.0 / TS) as usize {
        let t = k as f64 * TS;
        let faults = paper_faults(t);
        cl.advance(&PAPER_TARGET, &faults, &[0.0; 3], TS).unwrap();
        // The output of the sample at t measures the angles after the period before t, under
        // the faults of that period.
        let before = paper_faults((t - TS).max(0.0));
        if t >= window.0 && t < window.1 && before == faults {
            let out = cl.last_output().unwrap();
            for (i, f) in faults.iter().enumerate() {
                worst = worst.max((out.dmu[i] - f.dmu).abs());
            }
        }
    }
    let eta = cl.plant().state().eta;
    let error = (0..3)
        .map(|j| (eta[j] - PAPER_TARGET[j]).powi(2))
        .sum::<f64>()
        .sqrt();
    (worst, error)
}

#[test]
fn the_servo_model_makes_the_measured_angle_offsets_the_true_ones() {
    // pinv's angle commands jump by up to pi from one sample to the next; a 1 rad/s servo
    // lags them by up to pi. Plant and servo model share the closed form and start together
    // at 0 (no angle offset before 50 s), so the predicted angle is the plant's to rounding,
    // and `mu - predicted` is the offset.
    let (worst, _) = run(Mode::Pinv, 1.0, 1.0, (0.0, 120.0));
    assert!(worst < 1e-9, "measured dmu off by {worst} rad");
    // Told the paper's instantaneous servo instead, it reads the lag as an angle offset.
    let (wrong, _) = run(Mode::Pinv, 1.0, f64::INFINITY, (0.0, 120.0));
    assert!(wrong > 0.1, "{wrong}");
}

#[test]
fn with_instantaneous_servos_the_measured_offsets_are_exact_as_before() {
    let (worst, error) = run(Mode::Qp, f64::INFINITY, f64::INFINITY, (0.0, 120.0));
    assert!(worst < 1e-12, "{worst}");
    assert!(error < 1.0, "{error}");
}
