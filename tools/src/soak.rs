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
use std::path::PathBuf;
use std::time::Instant;

use allocator::{HeadingChooser, HeadingOptions, Health, Settings};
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
    /// Debugging hooks (none by default).
    pub probe: Probe,
}

impl Default for SoakOptions {
    fn default() -> Self {
        Self {
            knobs: SoakKnobs::default(),
            compensation: Compensation::Force,
            yaw: YawMode::Fixed,
            gains: None,
            knowledge: None,
            probe: Probe::default(),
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
    /// Smallest true margin ([`TrueMargin`]) from the start of the window's setpoint to its
    /// end: the margin of the steady demand of the faults and wind actually in force, at the
    /// best heading. The window is judged for drift when it is at least
    /// [`ATTAINABLE_MARGIN`].
    pub true_margin: f64,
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

/// The true margin of a fault set: the margin of the steady demand (weight minus buoyancy and
/// the drag of the actual wind at rest) at the best heading, for the actual faults, by the
/// allocator's attainable set (`allocator::HeadingChooser`, its table completed in one call).
/// It is what the controller's `attainable_margin` estimates at the heading it commands; the
/// soak uses it to say which windows the remaining propellers could have held, independently
/// of what the controller believed.
pub struct TrueMargin {
    params: plant::Params,
    chooser: HeadingChooser,
}

impl TrueMargin {
    /// For the default plant.
    pub fn new() -> Result<Self, String> {
        let params = plant::Params::default();
        let rows: Vec<Vec<f64>> = params
            .allocation_matrix()
            .iter()
            .map(|r| r.to_vec())
            .collect();
        let settings = Settings::builder(4, plant::N_PROPELLERS)
            .f_max(&[params.f_max; plant::N_PROPELLERS])
            .build()
            .map_err(|e| e.to_string())?;
        let options = HeadingOptions {
            evaluations_per_call: 10_000,
            ..HeadingOptions::default()
        };
        let chooser = HeadingChooser::new(&rows, &settings, options).map_err(|e| e.to_string())?;
        Ok(Self { params, chooser })
    }

    /// The true margin of `faults` in `wind` (inertial, m/s).
    pub fn of(&mut self, faults: &plant::Faults, wind: &[f64; 3]) -> Result<f64, String> {
        let health: [Health; 4] = std::array::from_fn(|i| {
            let p = &faults[i];
            Health {
                e: p.e,
                df: p.df,
                dmu: if p.stuck { 0.0 } else { p.dmu },
                stuck: p.stuck.then_some(p.mu_stuck),
            }
        });
        let demand = control::reconfigure::steady_demand(&self.params, wind, &[0.0; 4]);
        self.chooser.reset();
        let choice = self
            .chooser
            .choose(&demand, 0.0, &health)
            .map_err(|e| e.to_string())?;
        Ok(choice.margin_best.max(choice.current.margin))
    }
}

/// Windows whose smallest margin is at least this count as attainable (issue 12: "attainable
/// with margin").
pub const ATTAINABLE_MARGIN: f64 = 1.2;

/// The true margin is recomputed at every fault or setpoint change and this often, s (the wind
/// changes over minutes).
pub const TRUE_MARGIN_EVERY: f64 = 10.0;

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

/// Debugging hooks of a soak run, to look into one episode of a long schedule without
/// running it from the start each time (the soak binary reads them from the environment,
/// [`Probe::from_env`]):
/// - `SOAK_TRACE=t0:t1:every`: from `t0` to `t1` (simulated s) print, on stderr, the
///   schedule's fault sets and setpoints as they come and every `every` s one line: time,
///   position error, wind, then [`TRACE_OUTPUTS`] (those the FMU has);
/// - `SOAK_SAVE=path:t`: write the FMU state at `t` (the bytes of `fmi2SerializeFMUstate`)
///   to `path`;
/// - `SOAK_RESUME=path:t`: restore a state saved at `t` (same seed, knobs and options) and
///   run on from `t`: the schedule is replayed to `t` without stepping the FMU, so a resumed
///   run steps bit for bit as the run that saved it (the windows and figures cover only the
///   resumed part).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Probe {
    /// `(t0, t1, every)`, s.
    pub trace: Option<(f64, f64, f64)>,
    /// Where and when to save the state.
    pub save: Option<(PathBuf, f64)>,
    /// Which saved state to resume from, and its time.
    pub resume: Option<(PathBuf, f64)>,
}

/// The outputs a trace line shows, in this order.
pub const TRACE_OUTPUTS: [&str; 34] = [
    "x",
    "y",
    "psi",
    "psi_cmd",
    "u",
    "v",
    "attainable_margin",
    "F_des[1]",
    "F_des[2]",
    "F_des[4]",
    "Fx",
    "Fy",
    "Mpsi",
    "f_cmd[1]",
    "f_cmd[2]",
    "f_cmd[3]",
    "f_cmd[4]",
    "mu_cmd[1]",
    "mu_cmd[2]",
    "mu_cmd[3]",
    "mu_cmd[4]",
    "alloc_error",
    "d_hat[1]",
    "d_hat[2]",
    "d_hat[3]",
    "d_hat[4]",
    "e_hat[1]",
    "e_hat[2]",
    "e_hat[3]",
    "e_hat[4]",
    "mu_stuck_hat[1]",
    "mu_stuck_hat[2]",
    "mu_stuck_hat[3]",
    "mu_stuck_hat[4]",
];

impl Probe {
    /// The hooks set in the environment (`SOAK_TRACE`, `SOAK_SAVE`, `SOAK_RESUME`); a value
    /// that does not parse is an error naming the variable.
    pub fn from_env() -> Result<Self, String> {
        let var = |name: &str| std::env::var(name).ok();
        Self::parse(
            var("SOAK_TRACE").as_deref(),
            var("SOAK_SAVE").as_deref(),
            var("SOAK_RESUME").as_deref(),
        )
    }

    /// The hooks of these values (`SOAK_TRACE`, `SOAK_SAVE`, `SOAK_RESUME`, each optional).
    pub fn parse(
        trace: Option<&str>,
        save: Option<&str>,
        resume: Option<&str>,
    ) -> Result<Self, String> {
        Ok(Self {
            trace: trace.map(parse_trace).transpose()?,
            save: save.map(|v| parse_at("SOAK_SAVE", v)).transpose()?,
            resume: resume.map(|v| parse_at("SOAK_RESUME", v)).transpose()?,
        })
    }

    fn tracing(&self, t: f64) -> Option<f64> {
        self.trace
            .and_then(|(t0, t1, every)| (t0..=t1).contains(&t).then_some(every))
    }

    /// Positions of the [`TRACE_OUTPUTS`] among the FMU's outputs.
    fn columns(&self, names: &[String]) -> Vec<usize> {
        TRACE_OUTPUTS
            .iter()
            .filter_map(|n| names.iter().position(|m| m == n))
            .collect()
    }

    fn trace_events(&self, t: f64, events: &SoakEvents) {
        if self.tracing(t).is_none() {
            return;
        }
        if let Some(f) = &events.faults {
            eprintln!("{t:9.2} faults {}", describe(f));
        }
        if let Some(target) = &events.target {
            eprintln!("{t:9.2} setpoint {target:.2?}");
        }
    }

    fn trace_line(&self, t: f64, err: f64, wind: &[f64; 3], shown: &[usize], values: &[f64]) {
        let Some(every) = self.tracing(t) else {
            return;
        };
        let per = (every / SoakSchedule::STEP).round().max(1.0) as u64;
        if ((t / SoakSchedule::STEP).round() as u64) % per != 0 {
            return;
        }
        let vals: Vec<String> = shown.iter().map(|&j| format!("{:.2}", values[j])).collect();
        eprintln!(
            "{t:9.2} error {err:7.2} wind {:.2} {:.2} {:.2} | {}",
            wind[0],
            wind[1],
            wind[2],
            vals.join(" ")
        );
    }

    fn save_if_due(&self, inst: &Instance, t: f64) -> Result<(), String> {
        match &self.save {
            Some((path, at)) if (t - at).abs() < 0.5 * SoakSchedule::STEP => {
                let bytes = inst.save_state().map_err(fail("save the state"))?;
                std::fs::write(path, bytes)
                    .map_err(|e| format!("SOAK_SAVE {}: {e}", path.display()))?;
                eprintln!("soak: state at {t} s saved to {}", path.display());
                Ok(())
            }
            _ => Ok(()),
        }
    }

    /// Restores the saved state and replays the schedule to its time; returns the first step
    /// to run (0 without `resume`).
    fn resume(
        &self,
        inst: &mut Instance,
        schedule: &mut SoakSchedule,
        target: &mut [f64; 4],
        faults: &mut plant::Faults,
    ) -> Result<u64, String> {
        let Some((path, at)) = &self.resume else {
            return Ok(0);
        };
        let first = (at / SoakSchedule::STEP).round() as u64;
        for k in 0..first {
            let events = schedule.events(k);
            *target = events.target.unwrap_or(*target);
            *faults = events.faults.unwrap_or(*faults);
        }
        let bytes =
            std::fs::read(path).map_err(|e| format!("SOAK_RESUME {}: {e}", path.display()))?;
        inst.restore_state(&bytes)
            .map_err(fail("restore the saved state"))?;
        Ok(first)
    }
}

fn parse_trace(v: &str) -> Result<(f64, f64, f64), String> {
    let bad = || format!("SOAK_TRACE={v}: expected t0:t1:every, simulated seconds, every > 0");
    let p: Vec<f64> = v
        .split(':')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    match p[..] {
        [t0, t1, every] if t0 <= t1 && every > 0.0 => Ok((t0, t1, every)),
        _ => Err(bad()),
    }
}

fn parse_at(name: &str, v: &str) -> Result<(PathBuf, f64), String> {
    let bad = || format!("{name}={v}: expected path:t, t in simulated seconds, >= 0");
    let (path, t) = v.rsplit_once(':').ok_or_else(bad)?;
    let t: f64 = t.trim().parse().map_err(|_| bad())?;
    if path.is_empty() || !t.is_finite() || t < 0.0 {
        return Err(bad());
    }
    Ok((PathBuf::from(path), t))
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
    let mut schedule = SoakSchedule::new(seed, options.knobs.clone());
    let steps = (seconds / STEP).round() as u64;
    let per_sample = ((sample_every / STEP).round() as u64).max(1);
    let mut target = control::PAPER_TARGET;
    let mut faults = plant::Faults::default();
    let mut report = SoakReport::default();
    let mut settled = Settled::default();
    let mut saturated_n = 0u64;
    let mut truth = TrueMarginTracker::new()?;
    let start = Instant::now();
    let first = options
        .probe
        .resume(&mut inst, &mut schedule, &mut target, &mut faults)?;
    let shown = options.probe.columns(&outputs.names);
    for k in first..steps {
        let t = k as f64 * STEP;
        options.probe.save_if_due(&inst, t)?;
        let events = schedule.events(k);
        let wind = schedule.wind(t);
        let true_margin = truth.update(k, &events, &faults, &wind)?;
        options.probe.trace_events(t, &events);
        target = events.target.unwrap_or(target);
        report.setpoint_changes += usize::from(events.target.is_some());
        report.fault_changes += usize::from(events.faults.is_some());
        faults = events.faults.unwrap_or(faults);
        apply(&mut inst, &events, wind)?;
        inst.do_step(inst.time(), STEP)
            .map_err(|e| format!("step at t = {t}: {}", e.message))?;
        outputs.read(&mut inst, t)?;
        let mut flags = [false; 2];
        inst.get_boolean(&[saturated, reconfigured], &mut flags)
            .map_err(fail("saturated"))?;
        saturated_n += u64::from(flags[0]);
        let err = outputs.position_error(&target);
        options
            .probe
            .trace_line(t, err, &wind, &shown, &outputs.values);
        report.max_error = report.max_error.max(err);
        let sample = SettledSample {
            k,
            err,
            margin: outputs.values[margin_at],
            reconfigured: flags[1],
            true_margin,
        };
        settled.record(&mut report, &sample, &faults, &target);
        if (k + 1) % per_sample == 0 {
            sample_memory(&mut report.rss, t)?;
        }
    }
    report.wall = start.elapsed().as_secs_f64();
    report.simulated = steps as f64 * STEP;
    report.rms_settled_error = (settled.sum_sq / settled.n.max(1) as f64).sqrt();
    report.saturated_fraction = saturated_n as f64 / steps.max(1) as f64;
    Ok(report)
}

/// The true margin of the fault sets in force since the current setpoint ([`Window::true_margin`]).
struct TrueMarginTracker {
    truth: TrueMargin,
    since_setpoint: f64,
}

impl TrueMarginTracker {
    fn new() -> Result<Self, String> {
        Ok(Self {
            truth: TrueMargin::new()?,
            since_setpoint: f64::INFINITY,
        })
    }

    /// At step `k` with the schedule's `events` (`faults`: the set in force before them):
    /// recomputed at every change and every [`TRUE_MARGIN_EVERY`]; returns the smallest since
    /// the setpoint.
    fn update(
        &mut self,
        k: u64,
        events: &SoakEvents,
        faults: &plant::Faults,
        wind: &[f64; 3],
    ) -> Result<f64, String> {
        let every = (TRUE_MARGIN_EVERY / SoakSchedule::STEP).round() as u64;
        if events.target.is_some() {
            self.since_setpoint = f64::INFINITY;
        }
        if events.target.is_some() || events.faults.is_some() || k % every == 0 {
            let f = events.faults.unwrap_or(*faults);
            self.since_setpoint = self.since_setpoint.min(self.truth.of(&f, wind)?);
        }
        Ok(self.since_setpoint)
    }
}

/// What a step contributes to the settled windows.
struct SettledSample {
    k: u64,
    err: f64,
    margin: f64,
    reconfigured: bool,
    true_margin: f64,
}

/// The settled windows being accumulated (the last [`SETTLED_WINDOW`] s of each setpoint).
#[derive(Default)]
struct Settled {
    window: Window,
    window_sq: f64,
    sum_sq: f64,
    n: u64,
}

impl Settled {
    fn record(
        &mut self,
        report: &mut SoakReport,
        s: &SettledSample,
        faults: &plant::Faults,
        target: &[f64; 4],
    ) {
        let step = SoakSchedule::STEP;
        let per_setpoint = (SoakSchedule::SETPOINT_PERIOD / step).round() as u64;
        let from = ((SoakSchedule::SETPOINT_PERIOD - SETTLED_WINDOW) / step).round() as u64;
        let in_window = s.k % per_setpoint;
        if in_window < from {
            return;
        }
        report.max_settled_error = report.max_settled_error.max(s.err);
        self.sum_sq += s.err * s.err;
        self.n += 1;
        let w = &mut self.window;
        if in_window == from {
            *w = Window {
                start: s.k as f64 * step,
                min_margin: s.margin,
                ..Window::default()
            };
            self.window_sq = 0.0;
        }
        w.min_margin = w.min_margin.min(s.margin);
        w.true_margin = s.true_margin;
        w.margin = s.margin;
        w.max_error = w.max_error.max(s.err);
        w.reconfigured |= s.reconfigured;
        self.window_sq += s.err * s.err;
        if in_window + 1 == per_setpoint {
            w.rms_error = (self.window_sq / (per_setpoint - from) as f64).sqrt();
            w.faults = *faults;
            w.target = *target;
            report.windows.push(std::mem::take(w));
        }
    }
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
        for w in drifting_windows(r, "  ", |w| w.margin >= ATTAINABLE_MARGIN) {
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
    print_true_windows(r);
}

/// The windows `held` counts as attainable whose error exceeds [`DRIFT_BOUND`], after a line
/// with their count (indented by `indent`).
fn drifting_windows<'a>(
    r: &'a SoakReport,
    indent: &str,
    held: impl Fn(&Window) -> bool,
) -> Vec<&'a Window> {
    let drifting: Vec<&Window> = r
        .windows
        .iter()
        .filter(|w| held(w) && w.max_error > DRIFT_BOUND)
        .collect();
    println!(
        "{indent}attainable but drifting (max error above {DRIFT_BOUND} m): {}",
        drifting.len()
    );
    drifting
}

/// The settled windows judged by their true margin ([`Window::true_margin`]).
fn print_true_windows(r: &SoakReport) {
    let held = |w: &Window| w.true_margin >= ATTAINABLE_MARGIN;
    let (max, rms, n) = r.error_over(held);
    println!(
        "  by the true margin (faults and wind in force since the setpoint, best heading, >= {ATTAINABLE_MARGIN}): {n} attainable windows: max {max:.3} m, RMS {rms:.3} m"
    );
    for w in drifting_windows(r, "    ", held) {
        println!(
            "      t = {:>6.0} s: true margin {:.3}, attainable_margin {:.3} (min {:.3}), max {:.2} m, RMS {:.2} m; faults {}",
            w.start,
            w.true_margin,
            w.margin,
            w.min_margin,
            w.max_error,
            w.rms_error,
            describe(&w.faults)
        );
    }
    let (max, rms, n) = r.error_over(|w| !held(w));
    println!("    not attainable: {n} windows: max {max:.3} m, RMS {rms:.3} m");
    for w in r.windows.iter().filter(|w| !held(w)) {
        println!(
            "      t = {:>6.0} s: true margin {:.3}, max {:.2} m, RMS {:.2} m; faults {}",
            w.start,
            w.true_margin,
            w.max_error,
            w.rms_error,
            describe(&w.faults)
        );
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
            probe: Probe::default(),
        },
    ))
}
