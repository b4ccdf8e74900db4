//! Benchmark (run on purpose, not a test): the real-time factor of the paper's tracking
//! scenario (section 4.2.3: 200 s, communication step 0.01 s, controller at Ts = 0.01 s, plant
//! RK4 at 1 ms) run natively through `control::ClosedLoop`, for each allocator and
//! compensation, best of `REPEATS` runs, with the run's final and RMS position error.
//!
//! `cargo bench -p bench --bench closed_loop` (`cargo xtask bench-ftc`).

use std::time::Instant;

use control::{
    paper_faults, ClosedLoop, Compensation, ControllerSettings, Mode, PAPER_DURATION, PAPER_TARGET,
};
use plant::{Params, State};

const DT: f64 = 0.01;
const REPEATS: usize = 3;

struct Run {
    wall_s: f64,
    final_error_m: f64,
    rms_error_m: f64,
    saturated_s: f64,
}

fn run(mode: Mode, compensation: Compensation) -> Run {
    let settings = ControllerSettings {
        allocator: mode,
        compensation,
        ..ControllerSettings::default()
    };
    let mut cl = ClosedLoop::new(Params::default(), State::default(), settings)
        .expect("default settings are valid");
    let n = (PAPER_DURATION / DT).round() as usize;
    let (mut sq, mut saturated_s) = (0.0, 0.0);
    let error = |cl: &ClosedLoop| {
        let eta = cl.plant().state().eta;
        (0..3)
            .map(|j| (eta[j] - PAPER_TARGET[j]).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let start = Instant::now();
    for k in 0..n {
        let t = k as f64 * DT;
        cl.advance(&PAPER_TARGET, &paper_faults(t), &[0.0; 3], DT)
            .expect("the scenario is well defined");
        sq += error(&cl).powi(2) * DT;
        if cl.last_output().is_some_and(|o| o.allocation.saturated) {
            saturated_s += DT;
        }
    }
    Run {
        wall_s: start.elapsed().as_secs_f64(),
        final_error_m: error(&cl),
        rms_error_m: (sq / PAPER_DURATION).sqrt(),
        saturated_s,
    }
}

fn main() {
    println!("paper scenario natively: {PAPER_DURATION} s at {DT} s steps, best of {REPEATS} runs");
    println!(
        "{:9} {:12} {:>10} {:>10} {:>14} {:>12} {:>12}",
        "allocator", "compensation", "wall_ms", "RTF", "final_err_m", "rms_err_m", "saturated_s"
    );
    for mode in [Mode::Pinv, Mode::Qp] {
        for comp in [
            Compensation::None,
            Compensation::Force,
            Compensation::Actuator,
        ] {
            let runs: Vec<Run> = (0..REPEATS).map(|_| run(mode, comp)).collect();
            let best = runs
                .iter()
                .min_by(|a, b| a.wall_s.total_cmp(&b.wall_s))
                .expect("REPEATS > 0");
            println!(
                "{:9} {:12} {:10.1} {:10.0} {:14.4} {:12.3} {:12.2}",
                mode.to_string(),
                format!("{comp:?}").to_lowercase(),
                best.wall_s * 1e3,
                PAPER_DURATION / best.wall_s,
                best.final_error_m,
                best.rms_error_m,
                best.saturated_s
            );
        }
    }
}
