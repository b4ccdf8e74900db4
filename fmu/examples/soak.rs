//! Soak run of the `AerostatFTC` FMU through the layer's instance API, in-process (the code the
//! cdylib serves): the closed loop with the qp allocator for a long simulated time under a
//! changing, seeded fault schedule, slowly varying wind and moving setpoints.
//!
//! Checks, after every communication step of 0.01 s: every Real output finite, every thrust
//! command in [0, f_max] and angle command in (-pi, pi]; every `SAMPLE_EVERY` simulated
//! seconds the resident set size (from /proc/self/statm) is sampled and after the first sample
//! it may not grow by more than `RSS_GROWTH_BOUND`. Prints wall time, real-time factor, memory,
//! position-error statistics and the fraction of time the allocator was saturated.
//!
//! `cargo run --release -p fmu --example soak -- [simulated seconds, default 86400] [seed]
//! [wind factor 1] [stuck probability 0.1] [loss probability 0.1] [compensation force]`
//! (compensation `none`, `force` or `actuator`, or 1, 2, 3; an argument that does not parse
//! is refused)
//! (`cargo xtask soak`). A 400 s version runs in the test command
//! (`fmu/tests/extreme_faults.rs`).

use std::f64::consts::PI;
use std::time::Instant;

use fmi2_export::description::{Causality, VarType};
use fmi2_export::instance::{Fmi2Status, Instance, LogSink};

/// Communication step: the paper's sample period.
pub const STEP: f64 = 0.01;
/// A new fault set every this many simulated seconds.
pub const FAULT_PERIOD: f64 = 180.0;
/// A new setpoint every this many simulated seconds.
pub const SETPOINT_PERIOD: f64 = 300.0;
/// The last this many seconds before each setpoint change count as "settled" in the error
/// statistics (the slowest pole of the paper's gains is about -0.05 1/s: 20 s time constant,
/// so 200 s after a change the transient is below e^-5 of the step).
pub const SETTLED_WINDOW: f64 = 100.0;
/// Largest growth of the resident set allowed after the first memory sample, bytes: a leak of
/// one byte per step would exceed it within 4 simulated hours.
pub const RSS_GROWTH_BOUND: u64 = 2 << 20;
/// The f_max of the default parameters (section 2.3), N.
const F_MAX: f64 = 20.0;

/// Figures of one soak run.
#[derive(Debug, Clone)]
pub struct SoakReport {
    /// Simulated time, s.
    pub simulated: f64,
    /// Wall-clock time, s.
    pub wall: f64,
    /// Resident set size at each memory sample, bytes.
    pub rss: Vec<u64>,
    /// Largest position error |p - p_c| over the whole run, m.
    pub max_error: f64,
    /// Largest position error in the settled windows, m.
    pub max_settled_error: f64,
    /// RMS position error in the settled windows, m.
    pub rms_settled_error: f64,
    /// Fraction of steps with `saturated`.
    pub saturated_fraction: f64,
    /// Fault sets and setpoints applied.
    pub fault_changes: usize,
    /// Setpoints applied.
    pub setpoint_changes: usize,
}

struct Quiet;

impl LogSink for Quiet {
    fn log(&self, status: Fmi2Status, _category: &str, message: &str) {
        if status >= Fmi2Status::Warning {
            eprintln!("FMU: {message}");
        }
    }
}

/// A small deterministic generator (xorshift64*), so the run is reproducible from its seed.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let x = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D);
        (x >> 11) as f64 / (1u64 << 53) as f64
    }

    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// Resident set size of this process, bytes (0 where /proc is missing).
pub fn rss_bytes() -> u64 {
    let pages = std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().nth(1)?.parse::<u64>().ok())
        .unwrap_or(0);
    pages * 4096
}

fn vr(inst: &Instance, name: &str) -> Result<u32, String> {
    inst.description()
        .value_reference(name)
        .ok_or_else(|| format!("no variable `{name}`"))
}

fn set(inst: &mut Instance, name: &str, x: f64) -> Result<(), String> {
    let r = vr(inst, name)?;
    inst.set_real(&[r], &[x])
        .map_err(|e| format!("set `{name}` = {x}: {}", e.message))
}

/// Runs the soak for `seconds` simulated seconds with the schedule drawn from `seed`,
/// sampling memory every `sample_every` simulated seconds. Returns the figures, or the first
/// violated check.
pub fn soak(seconds: f64, seed: u64, sample_every: f64) -> Result<SoakReport, String> {
    soak_with(seconds, seed, sample_every, &Knobs::default())
}

/// Scales of the schedule, for experiments (`soak` uses the defaults).
#[derive(Debug, Clone)]
pub struct Knobs {
    /// Factor on the wind.
    pub wind: f64,
    /// Probability that a propeller is stuck during a fault period.
    pub stuck: f64,
    /// Probability that a propeller loses efficiency during a fault period.
    pub loss: f64,
    /// `compensation` item (1 none, 2 force, 3 actuator).
    pub compensation: i32,
}

impl Default for Knobs {
    fn default() -> Self {
        Knobs {
            wind: 1.0,
            stuck: 0.1,
            loss: 0.1,
            compensation: 2,
        }
    }
}

/// [`soak`] with other [`Knobs`].
pub fn soak_with(
    seconds: f64,
    seed: u64,
    sample_every: f64,
    knobs: &Knobs,
) -> Result<SoakReport, String> {
    let entry = fmu::model("AerostatFTC").ok_or("no AerostatFTC model")?;
    let mut inst = Instance::new("soak", entry, false, Box::new(Quiet));
    let fail = |what: &str, e: fmi2_export::instance::Refusal| format!("{what}: {}", e.message);
    inst.setup_experiment(0.0, None)
        .map_err(|e| fail("setup", e))?;
    inst.enter_initialization_mode()
        .map_err(|e| fail("init", e))?;
    let alloc = vr(&inst, "allocator")?;
    let comp = vr(&inst, "compensation")?;
    inst.set_integer(&[alloc, comp], &[2, knobs.compensation])
        .map_err(|e| fail("qp", e))?;
    inst.exit_initialization_mode()
        .map_err(|e| fail("init", e))?;

    let outputs: Vec<(u32, String)> = inst
        .description()
        .variables
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == Causality::Output && v.kind == VarType::Real)
        .map(|(k, v)| (k as u32, v.name.clone()))
        .collect();
    let out_vrs: Vec<u32> = outputs.iter().map(|o| o.0).collect();
    let name_vr = |n: &str| outputs.iter().position(|o| o.1 == n);
    let pos: Vec<usize> = ["x", "y", "z"].iter().filter_map(|n| name_vr(n)).collect();
    let f_cmd: Vec<usize> = (1..=4)
        .filter_map(|i| name_vr(&format!("f_cmd[{i}]")))
        .collect();
    let mu_cmd: Vec<usize> = (1..=4)
        .filter_map(|i| name_vr(&format!("mu_cmd[{i}]")))
        .collect();
    if pos.len() != 3 || f_cmd.len() != 4 || mu_cmd.len() != 4 {
        return Err("AerostatFTC lacks x y z f_cmd mu_cmd outputs".into());
    }
    let saturated = vr(&inst, "saturated")?;
    let mut values = vec![0.0; out_vrs.len()];

    let mut rng = Rng(seed.max(1));
    let steps = (seconds / STEP).round() as u64;
    let per_fault = (FAULT_PERIOD / STEP).round() as u64;
    let per_setpoint = (SETPOINT_PERIOD / STEP).round() as u64;
    let per_sample = ((sample_every / STEP).round() as u64).max(1);
    let settled_from = ((SETPOINT_PERIOD - SETTLED_WINDOW) / STEP).round() as u64;
    let mut target = control::PAPER_TARGET;
    let (phase_x, phase_y) = (rng.uniform(0.0, 2.0 * PI), rng.uniform(0.0, 2.0 * PI));
    let mut report = SoakReport {
        simulated: 0.0,
        wall: 0.0,
        rss: vec![],
        max_error: 0.0,
        max_settled_error: 0.0,
        rms_settled_error: 0.0,
        saturated_fraction: 0.0,
        fault_changes: 0,
        setpoint_changes: 0,
    };
    let (mut sum_sq, mut settled_n, mut saturated_n) = (0.0, 0u64, 0u64);
    let start = Instant::now();
    for k in 0..steps {
        let t = k as f64 * STEP;
        if k > 0 && k % per_setpoint == 0 {
            // A new target within 30 m horizontally and 0..40 m deep, any heading.
            target = [
                rng.uniform(-30.0, 30.0),
                rng.uniform(-30.0, 30.0),
                rng.uniform(0.0, 40.0),
                rng.uniform(-PI, PI),
            ];
            for (j, n) in ["x_c", "y_c", "z_c", "psi_c"].iter().enumerate() {
                set(&mut inst, n, target[j])?;
            }
            report.setpoint_changes += 1;
        }
        if k % per_fault == 0 {
            // Offsets of the paper's size (section 4.2.3: |df| <= 5 N, |dmu| <= 0.3 rad); one
            // propeller in ten stuck, one in ten losing up to half its thrust (known to the
            // controller through fault.stuck / fault.e).
            for i in 1..=4 {
                set(&mut inst, &format!("fault.df[{i}]"), rng.uniform(-5.0, 5.0))?;
                set(
                    &mut inst,
                    &format!("fault.dmu[{i}]"),
                    rng.uniform(-0.3, 0.3),
                )?;
                let e = if rng.next() < knobs.loss {
                    rng.uniform(0.0, 0.5)
                } else {
                    0.0
                };
                set(&mut inst, &format!("fault.e[{i}]"), e)?;
                let stuck = rng.next() < knobs.stuck;
                set(
                    &mut inst,
                    &format!("fault.mu_stuck[{i}]"),
                    rng.uniform(-PI, PI),
                )?;
                let r = vr(&inst, &format!("fault.stuck[{i}]"))?;
                inst.set_boolean(&[r], &[stuck])
                    .map_err(|e| fail("stuck", e))?;
            }
            report.fault_changes += 1;
        }
        // Wind: a few m/s, varying over an hour and over 15 minutes.
        let wind = [
            2.0 * (2.0 * PI * t / 3600.0 + phase_x).sin() + (2.0 * PI * t / 900.0).sin(),
            2.0 * (2.0 * PI * t / 3600.0 + phase_y).cos(),
            0.3 * (2.0 * PI * t / 600.0).sin(),
        ]
        .map(|w| w * knobs.wind);
        for (j, n) in ["wind_x", "wind_y", "wind_z"].iter().enumerate() {
            set(&mut inst, n, wind[j])?;
        }
        inst.do_step(inst.time(), STEP)
            .map_err(|e| format!("step at t = {t}: {}", e.message))?;
        inst.get_real(&out_vrs, &mut values)
            .map_err(|e| fail("outputs", e))?;
        if let Some(j) = values.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "t = {t}: output `{}` = {}",
                outputs[j].1, values[j]
            ));
        }
        for i in 0..4 {
            let (f, mu) = (values[f_cmd[i]], values[mu_cmd[i]]);
            if !((0.0..=F_MAX).contains(&f) && mu > -PI && mu <= PI) {
                return Err(format!("t = {t}: command {i}: f = {f}, mu = {mu}"));
            }
        }
        let mut sat = [false];
        inst.get_boolean(&[saturated], &mut sat)
            .map_err(|e| fail("saturated", e))?;
        saturated_n += u64::from(sat[0]);
        let err = (0..3)
            .map(|j| (values[pos[j]] - target[j]).powi(2))
            .sum::<f64>()
            .sqrt();
        report.max_error = report.max_error.max(err);
        if (k % per_setpoint) >= settled_from {
            report.max_settled_error = report.max_settled_error.max(err);
            sum_sq += err * err;
            settled_n += 1;
        }
        if (k + 1) % per_sample == 0 {
            report.rss.push(rss_bytes());
            if let (Some(first), Some(last)) = (report.rss.first(), report.rss.last()) {
                if last.saturating_sub(*first) > RSS_GROWTH_BOUND {
                    return Err(format!(
                        "t = {t}: resident set grew from {first} to {last} bytes"
                    ));
                }
            }
        }
    }
    report.wall = start.elapsed().as_secs_f64();
    report.simulated = steps as f64 * STEP;
    report.rms_settled_error = (sum_sq / settled_n.max(1) as f64).sqrt();
    report.saturated_fraction = saturated_n as f64 / steps.max(1) as f64;
    Ok(report)
}

/// Prints the figures of a run.
pub fn print_report(r: &SoakReport) {
    let mib = |b: u64| b as f64 / (1 << 20) as f64;
    println!(
        "soak: {:.0} s simulated ({:.2} h) in {:.1} s wall: real-time factor {:.0}",
        r.simulated,
        r.simulated / 3600.0,
        r.wall,
        r.simulated / r.wall
    );
    println!(
        "  {} fault sets, {} setpoints; saturated {:.2} % of the steps",
        r.fault_changes,
        r.setpoint_changes,
        100.0 * r.saturated_fraction
    );
    println!(
        "  position error: max {:.2} m overall; settled (last {SETTLED_WINDOW} s of each setpoint): max {:.3} m, RMS {:.3} m",
        r.max_error, r.max_settled_error, r.rms_settled_error
    );
    if let (Some(first), Some(last)) = (r.rss.first(), r.rss.last()) {
        let peak = r.rss.iter().max().copied().unwrap_or(0);
        println!(
            "  resident set: {:.2} MiB at the first sample, {:.2} MiB at the last, peak {:.2} MiB ({} samples; bound on growth {:.0} MiB)",
            mib(*first),
            mib(*last),
            mib(peak),
            r.rss.len(),
            mib(RSS_GROWTH_BOUND)
        );
    }
}

#[allow(dead_code)]
fn main() -> std::process::ExitCode {
    match parse_args(&std::env::args().skip(1).collect::<Vec<_>>()) {
        Ok((seconds, seed, knobs)) => run_soak(seconds, seed, &knobs),
        Err(e) => {
            eprintln!("soak: {e}");
            eprintln!(
                "usage: soak [seconds 86400] [seed 2022] [wind factor 1] [stuck probability 0.1] \
                 [loss probability 0.1] [compensation none|force|actuator (or 1|2|3), force]"
            );
            std::process::ExitCode::FAILURE
        }
    }
}

/// The positional arguments; an argument that is given but does not parse is an error (a
/// silently ignored typo would run a different experiment than the one asked for).
fn parse_args(args: &[String]) -> Result<(f64, u64, Knobs), String> {
    let num = |k: usize, name: &str, d: f64| -> Result<f64, String> {
        args.get(k).map_or(Ok(d), |s| {
            s.parse()
                .map_err(|_| format!("{name} must be a number, got {s:?}"))
        })
    };
    let seconds = num(0, "seconds", 86_400.0)?;
    let seed = args.get(1).map_or(Ok(2022), |s| {
        s.parse()
            .map_err(|_| format!("seed must be a non-negative integer, got {s:?}"))
    })?;
    let compensation = match args.get(5).map(String::as_str) {
        None | Some("force") | Some("2") => 2,
        Some("none") | Some("1") => 1,
        Some("actuator") | Some("3") => 3,
        Some(other) => {
            return Err(format!(
                "compensation must be none, force or actuator (1, 2, 3), got {other:?}"
            ))
        }
    };
    let knobs = Knobs {
        wind: num(2, "wind factor", 1.0)?,
        stuck: num(3, "stuck probability", 0.1)?,
        loss: num(4, "loss probability", 0.1)?,
        compensation,
    };
    Ok((seconds, seed, knobs))
}

fn run_soak(seconds: f64, seed: u64, knobs: &Knobs) -> std::process::ExitCode {
    match soak_with(seconds, seed, 3600.0_f64.min(seconds / 4.0), knobs) {
        Ok(r) => {
            print_report(&r);
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("soak failed: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
