//! Soak run of the `AerostatFTC` FMU through the layer's instance API, in-process (the code the
//! cdylib serves): the closed loop with the qp allocator for a long simulated time under the
//! seeded soak schedule of [`control::scenario::SoakSchedule`] (changing faults, slowly varying
//! wind, moving setpoints).
//!
//! Checks, after every communication step of 0.01 s: every Real output finite, every thrust
//! command in [0, f_max] and angle command in (-pi, pi]; every `sample_every` simulated seconds
//! the resident set size (from /proc/self/statm) is sampled and after the first sample it may
//! not grow by more than [`RSS_GROWTH_BOUND`]. Reports wall time, real-time factor, memory,
//! position-error statistics and the fraction of time the allocator was saturated.

use std::f64::consts::PI;
use std::time::Instant;

use control::scenario::{SoakEvents, SoakKnobs, SoakSchedule};
use control::{Compensation, FaultKnowledge, Gains, YawMode};
use fmi2_export::description::{Causality, VarType};
use fmi2_export::instance::{Fmi2Status, Instance, LogSink, Refusal};

/// The last this many seconds before each setpoint change count as "settled" in the error
/// statistics (the slowest pole of the paper's gains is about -0.05 1/s: 20 s time constant,
/// so 200 s after a change the transient is below e^-5 of the step).
pub const SETTLED_WINDOW: f64 = 100.0;
/// Largest growth of the resident set allowed after the first memory sample, bytes: a leak of
/// one byte per step would exceed it within 4 simulated hours.
pub const RSS_GROWTH_BOUND: u64 = 2 << 20;
/// The f_max of the default parameters (section 2.3), N.
const F_MAX: f64 = 20.0;

/// What a soak run varies.
#[derive(Debug, Clone, PartialEq)]
pub struct SoakOptions {
    /// Scales of the schedule.
    pub knobs: SoakKnobs,
    /// The controller's fault compensation.
    pub compensation: Compensation,
    /// The yaw mode (`reconfigure`: issue 12's heading rule).
    pub yaw: YawMode,
    /// PID gains (`None`: the FMU's defaults, the paper's).
    pub gains: Option<Gains>,
    /// Where the fault knowledge comes from (`None`: the FMU's default, `estimated`).
    pub knowledge: Option<FaultKnowledge>,
}

impl Default for SoakOptions {
    fn default() -> Self {
        Self {
            knobs: SoakKnobs::default(),
            compensation: Compensation::Force,
            yaw: YawMode::Fixed,
            gains: None,
            knowledge: None,
        }
    }
}

/// One settled window (the last [`SETTLED_WINDOW`] s of a setpoint).
#[derive(Debug, Clone, Default)]
pub struct Window {
    /// Start of the window, s.
    pub start: f64,
    /// `attainable_margin` at the end of the window, at the setpoint (-1: not computed,
    /// `yaw_mode` is not `reconfigure`): the window counts as attainable when it is at least
    /// [`ATTAINABLE_MARGIN`].
    pub margin: f64,
    /// Smallest `attainable_margin` in the window (transients after a fault change included).
    pub min_margin: f64,
    /// Largest position error in the window, m.
    pub max_error: f64,
    /// RMS position error in the window, m.
    pub rms_error: f64,
    /// `reconfigured` at some step of the window.
    pub reconfigured: bool,
    /// The fault set in force at the end of the window.
    pub faults: plant::Faults,
    /// The setpoint.
    pub target: [f64; 4],
}

/// Windows whose smallest margin is at least this count as attainable (issue 12: "attainable
/// with margin").
pub const ATTAINABLE_MARGIN: f64 = 1.2;

/// A settled window whose largest position error exceeds this drifts, m (issue 12's bound on
/// the settled error).
pub const DRIFT_BOUND: f64 = 5.0;

/// Figures of one soak run.
#[derive(Debug, Clone, Default)]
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
    /// Fault sets applied.
    pub fault_changes: usize,
    /// Setpoints applied.
    pub setpoint_changes: usize,
    /// Every settled window.
    pub windows: Vec<Window>,
}

impl SoakReport {
    /// Max and RMS position error over the windows `keep` selects, and their count.
    pub fn error_over(&self, keep: impl Fn(&Window) -> bool) -> (f64, f64, usize) {
        let chosen: Vec<&Window> = self.windows.iter().filter(|w| keep(w)).collect();
        let max = chosen.iter().map(|w| w.max_error).fold(0.0, f64::max);
        let mean_sq = chosen.iter().map(|w| w.rms_error.powi(2)).sum::<f64>();
        let rms = (mean_sq / chosen.len().max(1) as f64).sqrt();
        (max, rms, chosen.len())
    }
}

struct Quiet;

impl LogSink for Quiet {
    fn log(&self, status: Fmi2Status, _category: &str, message: &str) {
        if status >= Fmi2Status::Warning {
            eprintln!("FMU: {message}");
        }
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

fn fail(what: &str) -> impl Fn(Refusal) -> String + '_ {
    move |e| format!("{what}: {}", e.message)
}

/// The `AerostatFTC` instance of a soak, initialised with qp and the options.
fn instance(options: &SoakOptions) -> Result<Instance, String> {
    let entry = fmu::model("AerostatFTC").ok_or("no AerostatFTC model")?;
    let mut inst = Instance::new("soak", entry, false, Box::new(Quiet));
    let v = &fmu::ftc::vars().control;
    let mut vrs = vec![v.allocator.vr(), v.compensation.vr(), v.yaw_mode.vr()];
    let mut items = vec![
        fmu::enums::ALLOCATOR.item(control::Mode::Qp),
        fmu::enums::COMPENSATION.item(options.compensation),
        fmu::enums::YAW_MODE.item(options.yaw),
    ];
    if let Some(k) = options.knowledge {
        vrs.push(v.fault_knowledge.vr());
        items.push(fmu::enums::FAULT_KNOWLEDGE.item(k));
    }
    let items: Vec<i32> = items
        .into_iter()
        .collect::<Option<_>>()
        .ok_or("an option is not an item of its enumeration")?;
    inst.setup_experiment(0.0, None).map_err(fail("setup"))?;
    inst.enter_initialization_mode().map_err(fail("init"))?;
    inst.set_integer(&vrs, &items).map_err(fail("options"))?;
    if let Some(g) = options.gains {
        for (h, x) in [(&v.kp, g.kp), (&v.ki, g.ki), (&v.kd, g.kd)] {
            let vrs: Vec<u32> = h.vrs().collect();
            inst.set_real(&vrs, &x).map_err(fail("gains"))?;
        }
    }
    inst.exit_initialization_mode().map_err(fail("init"))?;
    Ok(inst)
}

/// Sets the inputs of the schedule's events at this step.
fn apply(inst: &mut Instance, events: &SoakEvents, wind: [f64; 3]) -> Result<(), String> {
    let v = fmu::ftc::vars();
    if let Some(target) = events.target {
        let vrs: Vec<u32> = v.setpoint.setpoint.vrs().collect();
        inst.set_real(&vrs, &target).map_err(fail("setpoint"))?;
    }
    if let Some(faults) = events.faults {
        let f = &v.faults;
        let reals = [
            (&f.df, faults.map(|p| p.df)),
            (&f.dmu, faults.map(|p| p.dmu)),
            (&f.e, faults.map(|p| p.e)),
            (&f.mu_stuck, faults.map(|p| p.mu_stuck)),
        ];
        for (h, x) in reals {
            let vrs: Vec<u32> = h.vrs().collect();
            inst.set_real(&vrs, &x).map_err(fail("faults"))?;
        }
        let vrs: Vec<u32> = f.stuck.vrs().collect();
        inst.set_boolean(&vrs, &faults.map(|p| p.stuck))
            .map_err(fail("stuck"))?;
    }
    let vrs: Vec<u32> = v.wind.wind.vrs().collect();
    inst.set_real(&vrs, &wind).map_err(fail("wind"))
}

/// Every Real output of the FTC with the positions of `x y z`, `f_cmd[i]`, `mu_cmd[i]`.
struct Outputs {
    vrs: Vec<u32>,
    names: Vec<String>,
    values: Vec<f64>,
    pos: [usize; 3],
    f_cmd: [usize; 4],
    mu_cmd: [usize; 4],
}

impl Outputs {
    fn of(inst: &Instance) -> Result<Self, String> {
        let (vrs, names): (Vec<u32>, Vec<String>) = inst
            .description()
            .variables_of(Causality::Output, VarType::Real)
            .into_iter()
            .map(|(vr, name)| (vr, name.to_owned()))
            .unzip();
        let at = |name: String| {
            names
                .iter()
                .position(|n| *n == name)
                .ok_or(format!("AerostatFTC has no output `{name}`"))
        };
        let pos = ["x", "y", "z"].map(|n| at(n.to_owned()));
        let f_cmd = [1, 2, 3, 4].map(|i| at(format!("f_cmd[{i}]")));
        let mu_cmd = [1, 2, 3, 4].map(|i| at(format!("mu_cmd[{i}]")));
        Ok(Self {
            values: vec![0.0; vrs.len()],
            pos: collect(pos)?,
            f_cmd: collect(f_cmd)?,
            mu_cmd: collect(mu_cmd)?,
            vrs,
            names,
        })
    }

    /// Reads every output and checks it: finite, commands within their limits.
    fn read(&mut self, inst: &mut Instance, t: f64) -> Result<(), String> {
        inst.get_real(&self.vrs, &mut self.values)
            .map_err(fail("outputs"))?;
        if let Some(j) = self.values.iter().position(|x| !x.is_finite()) {
            return Err(format!(
                "t = {t}: output `{}` = {}",
                self.names[j], self.values[j]
            ));
        }
        for i in 0..4 {
            let (f, mu) = (self.values[self.f_cmd[i]], self.values[self.mu_cmd[i]]);
            if !((0.0..=F_MAX).contains(&f) && mu > -PI && mu <= PI) {
                return Err(format!("t = {t}: command {i}: f = {f}, mu = {mu}"));
            }
        }
        Ok(())
    }

    fn position_error(&self, target: &[f64; 4]) -> f64 {
        (0..3)
            .map(|j| (self.values[self.pos[j]] - target[j]).powi(2))
            .sum::<f64>()
            .sqrt()
    }
}

fn collect<const N: usize>(a: [Result<usize, String>; N]) -> Result<[usize; N], String> {
    let v: Vec<usize> = a.into_iter().collect::<Result<_, _>>()?;
    v.try_into().map_err(|_| "length".to_owned())
}

/// Runs the soak for `seconds` simulated seconds with the default schedule of `seed`,
/// sampling memory every `sample_every` simulated seconds. Returns the figures, or the first
/// violated check.
pub fn soak(seconds: f64, seed: u64, sample_every: f64) -> Result<SoakReport, String> {
    soak_with(seconds, seed, sample_every, &SoakOptions::default())
}

/// [`soak`] with other [`SoakOptions`].
pub fn soak_with(
    seconds: f64,
    seed: u64,
    sample_every: f64,
    options: &SoakOptions,
) -> Result<SoakReport, String> {
    const STEP: f64 = SoakSchedule::STEP;
    let mut inst = instance(options)?;
    let mut outputs = Outputs::of(&inst)?;
    let saturated = fmu::ftc::vars().outputs.saturated.vr();
    let reconfigured = fmu::ftc::vars().reconfig.reconfigured.vr();
    let margin_at = outputs
        .names
        .iter()
        .position(|n| n == "attainable_margin")
        .ok_or("AerostatFTC has no output `attainable_margin`")?;
    let mut window = Window::default();
    let mut window_sq = 0.0;
    let mut schedule = SoakSchedule::new(seed, options.knobs.clone());
    let steps = (seconds / STEP).round() as u64;
    let per_setpoint = (SoakSchedule::SETPOINT_PERIOD / STEP).round() as u64;
    let per_sample = ((sample_every / STEP).round() as u64).max(1);
    let settled_from = ((SoakSchedule::SETPOINT_PERIOD - SETTLED_WINDOW) / STEP).round() as u64;
    let mut target = control::PAPER_TARGET;
    let mut faults = plant::Faults::default();
    let mut report = SoakReport::default();
    let (mut sum_sq, mut settled_n, mut saturated_n) = (0.0, 0u64, 0u64);
    let start = Instant::now();
    for k in 0..steps {
        let t = k as f64 * STEP;
        let events = schedule.events(k);
        target = events.target.unwrap_or(target);
        report.setpoint_changes += usize::from(events.target.is_some());
        report.fault_changes += usize::from(events.faults.is_some());
        faults = events.faults.unwrap_or(faults);
        apply(&mut inst, &events, schedule.wind(t))?;
        inst.do_step(inst.time(), STEP)
            .map_err(|e| format!("step at t = {t}: {}", e.message))?;
        outputs.read(&mut inst, t)?;
        let mut flags = [false; 2];
        inst.get_boolean(&[saturated, reconfigured], &mut flags)
            .map_err(fail("saturated"))?;
        saturated_n += u64::from(flags[0]);
        let err = outputs.position_error(&target);
        report.max_error = report.max_error.max(err);
        let in_window = k % per_setpoint;
        if in_window >= settled_from {
            report.max_settled_error = report.max_settled_error.max(err);
            sum_sq += err * err;
            settled_n += 1;
            let margin = outputs.values[margin_at];
            if in_window == settled_from {
                window = Window {
                    start: t,
                    min_margin: margin,
                    ..Window::default()
                };
                window_sq = 0.0;
            }
            window.min_margin = window.min_margin.min(margin);
            window.margin = margin;
            window.max_error = window.max_error.max(err);
            window.reconfigured |= flags[1];
            window_sq += err * err;
            if in_window + 1 == per_setpoint {
                window.rms_error = (window_sq / (per_setpoint - settled_from) as f64).sqrt();
                window.faults = faults;
                window.target = target;
                report.windows.push(std::mem::take(&mut window));
            }
        }
        if (k + 1) % per_sample == 0 {
            sample_memory(&mut report.rss, t)?;
        }
    }
    report.wall = start.elapsed().as_secs_f64();
    report.simulated = steps as f64 * STEP;
    report.rms_settled_error = (sum_sq / settled_n.max(1) as f64).sqrt();
    report.saturated_fraction = saturated_n as f64 / steps.max(1) as f64;
    Ok(report)
}

/// Samples the resident set; refuses a growth beyond [`RSS_GROWTH_BOUND`] since the first.
fn sample_memory(rss: &mut Vec<u64>, t: f64) -> Result<(), String> {
    rss.push(rss_bytes());
    match (rss.first(), rss.last()) {
        (Some(first), Some(last)) if last.saturating_sub(*first) > RSS_GROWTH_BOUND => Err(
            format!("t = {t}: resident set grew from {first} to {last} bytes"),
        ),
        _ => Ok(()),
    }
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
    print_windows(r);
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

/// The settled windows: drifting ones without margins; by margin with `reconfigure`.
fn print_windows(r: &SoakReport) {
    if r.windows.iter().all(|w| w.margin < 0.0) {
        // No margins (yaw_mode is not reconfigure): the drifting windows.
        let drifting: Vec<&Window> = r
            .windows
            .iter()
            .filter(|w| w.max_error > DRIFT_BOUND)
            .collect();
        println!(
            "  windows with a max error above {DRIFT_BOUND} m: {}",
            drifting.len()
        );
        for w in drifting {
            println!(
                "    t = {:>6.0} s: max {:.2} m, RMS {:.2} m; faults {}",
                w.start,
                w.max_error,
                w.rms_error,
                describe(&w.faults)
            );
        }
    } else {
        let (max, rms, n) = r.error_over(|w| w.margin >= ATTAINABLE_MARGIN);
        println!(
            "  attainable windows (attainable_margin >= {ATTAINABLE_MARGIN} at the setpoint): {n}: max {max:.3} m, RMS {rms:.3} m"
        );
        let drifting: Vec<&Window> = r
            .windows
            .iter()
            .filter(|w| w.margin >= ATTAINABLE_MARGIN && w.max_error > DRIFT_BOUND)
            .collect();
        println!(
            "  attainable but drifting (max error above {DRIFT_BOUND} m): {}",
            drifting.len()
        );
        for w in drifting {
            println!(
                "    t = {:>6.0} s: margin {:.3} (min {:.3}), max {:.2} m, RMS {:.2} m; faults {}",
                w.start,
                w.margin,
                w.min_margin,
                w.max_error,
                w.rms_error,
                describe(&w.faults)
            );
        }
        let (max, rms, n) = r.error_over(|w| w.margin < ATTAINABLE_MARGIN);
        println!("  not attainable: {n} windows: max {max:.3} m, RMS {rms:.3} m");
        for w in r.windows.iter().filter(|w| w.margin < ATTAINABLE_MARGIN) {
            println!(
                "    t = {:>6.0} s: margin {:.3} (min {:.3}), max {:.2} m, RMS {:.2} m{}",
                w.start,
                w.margin,
                w.min_margin,
                w.max_error,
                w.rms_error,
                if w.reconfigured { ", reconfigured" } else { "" }
            );
            println!("      faults {}", describe(&w.faults));
        }
    }
}

/// One line per fault set: each propeller's offset, loss and stuck angle.
pub fn describe(faults: &plant::Faults) -> String {
    let parts: Vec<String> = faults
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let stuck = if p.stuck {
                format!(" stuck {:.2}", p.mu_stuck)
            } else {
                String::new()
            };
            format!("{}: df {:.2} e {:.2}{stuck}", i + 1, p.df, p.e)
        })
        .collect();
    parts.join("; ")
}

/// The item of `items` named `name`, or an error listing the names.
fn by_name<T: Copy + PartialEq>(
    items: &fmi2_export::table::Enumeration<T>,
    what: &str,
    name: &str,
) -> Result<T, String> {
    items.by_name(name).ok_or_else(|| {
        let known: Vec<&str> = items.items.iter().map(|i| i.1).collect();
        format!("{what} must be one of {}, got {name:?}", known.join(", "))
    })
}

/// The positional arguments of the soak tool, `[seconds 86400] [seed 2022] [wind factor 1]
/// [stuck probability 0.1] [loss probability 0.1] [compensation none|force|actuator]
/// [yaw mode fixed|toward_target|reconfigure] [gains paper|station] [fault knowledge
/// told|estimated]`; an
/// argument that is given but does not parse is an error (a silently ignored typo would run a
/// different experiment than the one asked for).
pub fn parse_args(args: &[String]) -> Result<(f64, u64, SoakOptions), String> {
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
    let compensation = match args.get(5) {
        None => Compensation::Force,
        Some(name) => by_name(&fmu::enums::COMPENSATION, "compensation", name)?,
    };
    let knobs = SoakKnobs {
        wind: num(2, "wind factor", 1.0)?,
        stuck: num(3, "stuck probability", 0.1)?,
        loss: num(4, "loss probability", 0.1)?,
    };
    let yaw = match args.get(6) {
        None => YawMode::Fixed,
        Some(name) => by_name(&fmu::enums::YAW_MODE, "yaw mode", name)?,
    };
    let gains = match args.get(7).map(String::as_str) {
        None | Some("paper") => None,
        Some("station") => Some(Gains::station_keeping()),
        Some(other) => return Err(format!("gains must be paper or station, got {other:?}")),
    };
    let knowledge = match args.get(8) {
        None => None,
        Some(name) => Some(by_name(
            &fmu::enums::FAULT_KNOWLEDGE,
            "fault knowledge",
            name,
        )?),
    };
    Ok((
        seconds,
        seed,
        SoakOptions {
            knobs,
            compensation,
            yaw,
            gains,
            knowledge,
        },
    ))
}
