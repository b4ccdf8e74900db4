//! Benchmark (run on purpose, not a test): the cost of one `Identifier::update` and of one
//! excitation step, on the samples of a realistic run.
//!
//! The measurements of the paper's scenario in a steady wind (2, -1, 0) m/s with the paper's
//! fault schedule (section 4.2.3; controller told the faults, qp with actuator compensation,
//! 200 s at Ts = 0.01 s, 20 000 samples) are recorded once, then replayed through a fresh
//! identifier `REPEATS` times; each replay is timed and the median time per update printed,
//! with the fastest and slowest replay. The excitation (`Excitation::probe`, which re-plans every
//! half period) is timed the same way on the same samples. Last, the whole loop (plant RK4 at
//! 1 ms, controller, and the identifier or not) is timed over the scenario, best of
//! `LOOP_REPEATS`, and its real-time factor printed.
//!
//! `cargo bench -p bench --bench identification`

use std::time::Instant;

use control::identification::excitation::{Excitation, ExcitationSettings};
use control::identification::model::{Theta, N_THETA};
use control::{
    known_health, paper_faults, Compensation, Controller, ControllerSettings,
    IdentificationSettings, Identifier, Measurement, Mode, PAPER_TARGET,
};
use plant::{Aerostat, Command, Faults, Params, State};

const TS: f64 = 0.01;
const SAMPLES: usize = 20_000;
const REPEATS: usize = 15;
const LOOP_REPEATS: usize = 3;
const WIND: [f64; 3] = [2.0, -1.0, 0.0];

/// Records the scenario's measurements; with `identify`, an identifier runs alongside. Returns
/// the samples and the wall time of the loop, s.
fn run_loop(identify: bool) -> (Vec<(Measurement, Command)>, f64) {
    let params = Params::default();
    let mut plant = Aerostat::new(params.clone(), State::default()).expect("valid plant");
    let settings = ControllerSettings {
        allocator: Mode::Qp,
        compensation: Compensation::Actuator,
        ..ControllerSettings::default()
    };
    let mut controller = Controller::new(settings).expect("valid controller");
    let mut actuation = plant::actuate(&Command::default(), &Faults::default(), &params);
    let mut last: Option<Command> = None;
    let mut out = Vec::with_capacity(SAMPLES);
    let mut id = Identifier::new(IdentificationSettings::default()).expect("valid settings");
    let start = Instant::now();
    for k in 0..SAMPLES {
        let faults = paper_faults(k as f64 * TS);
        let wind = if k == 0 { [0.0; 3] } else { WIND };
        let m = Measurement {
            state: *plant.state(),
            nu_dot: plant.acceleration(&actuation, &wind),
            mu: actuation.mu,
        };
        if let Some(c) = last {
            if identify {
                id.update(&m, &c).expect("finite samples");
            }
            out.push((m, c));
        }
        let step = controller
            .step(&PAPER_TARGET, &m, &known_health(&faults))
            .expect("the scenario is well defined");
        actuation = plant
            .step(&step.command, &faults, &WIND, TS)
            .expect("the scenario is well defined");
        last = Some(step.command);
    }
    (out, start.elapsed().as_secs_f64())
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(|a, b| a.total_cmp(b));
    v[v.len() / 2]
}

/// The fastest and the slowest of the figures.
fn spread(v: &[f64]) -> (f64, f64) {
    (
        v.iter().cloned().fold(f64::INFINITY, f64::min),
        v.iter().cloned().fold(0.0, f64::max),
    )
}

/// Replays the samples through a fresh identifier `REPEATS` times: microseconds per update of
/// each replay. The estimates go into `checksum`, so that nothing is optimised away.
fn time_updates(
    samples: &[(Measurement, Command)],
    settings: &IdentificationSettings,
    checksum: &mut f64,
) -> Vec<f64> {
    let n = samples.len() as f64;
    (0..REPEATS)
        .map(|_| {
            let mut id = Identifier::new(settings.clone()).expect("default settings are valid");
            let start = Instant::now();
            for (m, c) in samples {
                let e = id.update(m, c).expect("finite samples");
                *checksum += e.wind_hat[0];
            }
            start.elapsed().as_secs_f64() * 1e6 / n
        })
        .collect()
}

/// What the excitation is planned from at a sample: the identifier's estimate, its
/// covariance, and the forces the propellers give (the predicted thrusts at the measured
/// angles).
type ProbeInput = (Theta, [[f64; N_THETA]; N_THETA], [[f64; 2]; 4]);

/// The identifier's state at each sample, for the excitation.
fn probe_inputs(
    samples: &[(Measurement, Command)],
    settings: &IdentificationSettings,
) -> Vec<ProbeInput> {
    let mut id = Identifier::new(settings.clone()).expect("default settings are valid");
    samples
        .iter()
        .map(|(m, c)| {
            let e = id.update(m, c).expect("finite samples");
            let y: [[f64; 2]; 4] = std::array::from_fn(|i| {
                let (s, co) = m.mu[i].sin_cos();
                [e.thrust_hat[i] * s, -e.thrust_hat[i] * co]
            });
            (id.theta(), id.theta_covariance(), y)
        })
        .collect()
}

/// Runs the excitation (`Excitation::probe`, which re-plans every half period) over the
/// inputs `REPEATS` times: microseconds per sample of each run.
fn time_probes(
    inputs: &[ProbeInput],
    settings: &IdentificationSettings,
    checksum: &mut f64,
) -> Vec<f64> {
    let excitation = ExcitationSettings::default();
    let n = inputs.len() as f64;
    (0..REPEATS)
        .map(|_| {
            let mut ex = Excitation::default();
            let start = Instant::now();
            for (k, (theta, cov, y)) in inputs.iter().enumerate() {
                let p = ex.probe(
                    settings,
                    &excitation,
                    k as f64 * TS,
                    theta,
                    cov,
                    y,
                    &[true; 4],
                );
                *checksum += p.dy[0];
            }
            start.elapsed().as_secs_f64() * 1e6 / n
        })
        .collect()
}

/// Times the whole loop without and with the identifier (best of `LOOP_REPEATS` each) and
/// prints the time per sample and the real-time factor.
fn report_loops() {
    let best = |identify: bool| {
        (0..LOOP_REPEATS)
            .map(|_| run_loop(identify).1)
            .fold(f64::INFINITY, f64::min)
    };
    let (without, with) = (best(false), best(true));
    let simulated = SAMPLES as f64 * TS;
    println!(
        "closed loop (plant, qp with actuator compensation): {:.2} us per sample, real-time factor {:.0}; with the identifier {:.2} us, {:.0} (best of {LOOP_REPEATS})",
        without * 1e6 / SAMPLES as f64,
        simulated / without,
        with * 1e6 / SAMPLES as f64,
        simulated / with
    );
}

fn main() {
    let samples = run_loop(false).0;
    let mut settings = IdentificationSettings::default();
    if let Ok(v) = std::env::var("ITER") {
        settings.iterations = v.parse().expect("ITER is a number");
    }
    let mut checksum = 0.0;
    let update_us = time_updates(&samples, &settings, &mut checksum);
    let probe_us = time_probes(&probe_inputs(&samples, &settings), &settings, &mut checksum);
    let ((ulo, uhi), (plo, phi)) = (spread(&update_us), spread(&probe_us));
    println!(
        "Identifier::update: median {:.2} us per sample (fastest {:.2}, slowest {:.2} of {REPEATS} replays of {} samples)",
        median(update_us), ulo, uhi, samples.len()
    );
    println!(
        "Excitation::probe (re-plans every half period): median {:.3} us per sample (fastest {:.3}, slowest {:.3})",
        median(probe_us), plo, phi
    );
    report_loops();
    println!("(checksum {checksum:.3e})");
}
