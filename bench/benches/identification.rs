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

fn main() {
    let samples = run_loop(false).0;
    let n = samples.len() as f64;
    let mut settings = IdentificationSettings::default();
    if let Ok(v) = std::env::var("ITER") {
        settings.iterations = v.parse().expect("ITER is a number");
    }

    let mut update_us = Vec::with_capacity(REPEATS);
    let mut checksum = 0.0;
    for _ in 0..REPEATS {
        let mut id = Identifier::new(settings.clone()).expect("default settings are valid");
        let start = Instant::now();
        for (m, c) in &samples {
            let e = id.update(m, c).expect("finite samples");
            checksum += e.wind_hat[0];
        }
        update_us.push(start.elapsed().as_secs_f64() * 1e6 / n);
    }

    // The excitation on the same samples, with the identifier's state at each sample.
    let mut id = Identifier::new(settings.clone()).expect("default settings are valid");
    let states: Vec<_> = samples
        .iter()
        .map(|(m, c)| {
            let e = id.update(m, c).expect("finite samples");
            let y: [[f64; 2]; 4] = std::array::from_fn(|i| {
                let (s, co) = m.mu[i].sin_cos();
                [e.thrust_hat[i] * s, -e.thrust_hat[i] * co]
            });
            (id.theta(), id.theta_covariance(), y)
        })
        .collect();
    let excitation = ExcitationSettings::default();
    let mut probe_us = Vec::with_capacity(REPEATS);
    for _ in 0..REPEATS {
        let mut ex = Excitation::default();
        let start = Instant::now();
        for (k, (theta, cov, y)) in states.iter().enumerate() {
            let p = ex.probe(
                &settings,
                &excitation,
                k as f64 * TS,
                theta,
                cov,
                y,
                &[true; 4],
            );
            checksum += p.dy[0];
        }
        probe_us.push(start.elapsed().as_secs_f64() * 1e6 / n);
    }

    let (ulo, uhi) = (
        update_us.iter().cloned().fold(f64::INFINITY, f64::min),
        update_us.iter().cloned().fold(0.0, f64::max),
    );
    let (plo, phi) = (
        probe_us.iter().cloned().fold(f64::INFINITY, f64::min),
        probe_us.iter().cloned().fold(0.0, f64::max),
    );
    println!(
        "Identifier::update: median {:.2} us per sample (fastest {:.2}, slowest {:.2} of {REPEATS} replays of {} samples)",
        median(update_us), ulo, uhi, samples.len()
    );
    println!(
        "Excitation::probe (re-plans every half period): median {:.3} us per sample (fastest {:.3}, slowest {:.3})",
        median(probe_us), plo, phi
    );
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
    println!("(checksum {checksum:.3e})");
}
