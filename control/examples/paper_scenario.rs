//! The paper's tracking scenario (section 4.2.3) run natively for each allocator and
//! compensation: final position error, RMS error and saturated time.
//!
//! `cargo run --release -p control --example paper_scenario`

use control::{
    paper_faults, ClosedLoop, Compensation, ControllerSettings, Mode, PAPER_DURATION, PAPER_TARGET,
};
use plant::{Params, State};

fn main() {
    let dt = 0.01;
    println!(
        "allocator compensation   final_pos_err_m  rms_pos_err_m  max_f_cmd_N  saturated_s  wall_s"
    );
    for mode in [Mode::Pinv, Mode::Qp] {
        for comp in [
            Compensation::None,
            Compensation::Force,
            Compensation::Actuator,
        ] {
            let settings = ControllerSettings {
                allocator: mode,
                compensation: comp,
                ..ControllerSettings::default()
            };
            let mut cl = ClosedLoop::new(Params::default(), State::default(), settings)
                .expect("default settings are valid");
            let n = (PAPER_DURATION / dt).round() as usize;
            let (mut sq, mut max_f, mut sat) = (0.0, 0.0f64, 0.0);
            let start = std::time::Instant::now();
            for k in 0..n {
                let t = k as f64 * dt;
                cl.advance(&PAPER_TARGET, &paper_faults(t), &[0.0; 3], dt)
                    .expect("the scenario is well defined");
                let eta = cl.plant().state().eta;
                let e2: f64 = (0..3).map(|j| (eta[j] - PAPER_TARGET[j]).powi(2)).sum();
                sq += e2 * dt;
                max_f = cl.command().f.iter().cloned().fold(max_f, f64::max);
                if cl.last_output().is_some_and(|o| o.allocation.saturated) {
                    sat += dt;
                }
            }
            let eta = cl.plant().state().eta;
            let fin: f64 = (0..3)
                .map(|j| (eta[j] - PAPER_TARGET[j]).powi(2))
                .sum::<f64>()
                .sqrt();
            println!(
                "{mode:9} {comp:12?} {fin:16.4} {:14.3} {max_f:12.3} {sat:12.2} {:7.2}",
                (sq / PAPER_DURATION).sqrt(),
                start.elapsed().as_secs_f64()
            );
        }
    }
}
