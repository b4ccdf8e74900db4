//! `soak [seconds 86400] [seed 2022] [wind factor 1] [stuck probability 0.1]
//! [loss probability 0.1] [compensation none|force|actuator]`: the soak run of
//! [`tools::soak`] (`cargo xtask soak` runs it in release).

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let parsed = tools::soak::parse_args(&args).and_then(|(seconds, seed, mut options)| {
        options.probe = tools::soak::Probe::from_env()?;
        Ok((seconds, seed, options))
    });
    let (seconds, seed, options) = match parsed {
        Ok(parsed) => parsed,
        Err(e) => {
            eprintln!("soak: {e}");
            eprintln!(
                "usage: soak [seconds 86400] [seed 2022] [wind factor 1] [stuck probability 0.1] \
                 [loss probability 0.1] [compensation none|force|actuator, force]"
            );
            return ExitCode::FAILURE;
        }
    };
    match tools::soak::soak_with(seconds, seed, 3600.0_f64.min(seconds / 4.0), &options) {
        Ok(r) => {
            tools::soak::print_report(&r);
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("soak failed: {e}");
            ExitCode::FAILURE
        }
    }
}
