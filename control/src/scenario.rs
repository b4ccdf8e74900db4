//! The scenarios the project runs its closed loop through: the paper's tracking run (section
//! 4.2.3: target, duration and the three-phase fault schedule, read from
//! `control/data/paper_faults.csv`, the one copy that the Rust code and the Python harness
//! both read) and the seeded soak schedule of long runs (faults, setpoints and wind).

use std::f64::consts::PI;
use std::sync::LazyLock;

use plant::{Faults, PropellerFault};

/// The paper's target `P_c(-20, -10, 30, 0)` (section 4.2.3): m, m, m (z down), rad.
pub const PAPER_TARGET: [f64; 4] = [-20.0, -10.0, 30.0, 0.0];

/// Duration of the paper's scenario, s (Fig. 9-13).
pub const PAPER_DURATION: f64 = 200.0;

/// The paper's fault schedule as a CSV table: one row per phase, from its `time` on, with the
/// thrust offsets `fault.df[i]` (N) and angle offsets `fault.dmu[i]` (rad).
pub const PAPER_FAULTS_CSV: &str = include_str!("../data/paper_faults.csv");

/// The phases of [`PAPER_FAULTS_CSV`]: (start time, faults).
static PAPER_PHASES: LazyLock<Vec<(f64, Faults)>> = LazyLock::new(|| {
    parse_phases(PAPER_FAULTS_CSV).unwrap_or_else(|e| panic!("control/data/paper_faults.csv: {e}"))
});

/// Reads a phase table: a header `time,fault.df[1],...,fault.dmu[4]` (any order, any subset of
/// `fault.df`, `fault.dmu`, `fault.e`, `fault.mu_stuck`; unlisted faults are 0), then rows with
/// increasing times.
pub fn parse_phases(csv: &str) -> Result<Vec<(f64, Faults)>, String> {
    let mut lines = csv.lines().filter(|l| !l.trim().is_empty());
    let header: Vec<&str> = lines.next().ok_or("empty table")?.split(',').collect();
    if header.first().map(|h| h.trim()) != Some("time") {
        return Err("the first column must be `time`".into());
    }
    let mut phases: Vec<(f64, Faults)> = Vec::new();
    for line in lines {
        let cells: Vec<f64> = line
            .split(',')
            .map(|c| {
                c.trim()
                    .parse::<f64>()
                    .map_err(|_| format!("`{c}` is not a number"))
            })
            .collect::<Result<_, _>>()?;
        if cells.len() != header.len() {
            return Err(format!(
                "row `{line}` has {} cells, not {}",
                cells.len(),
                header.len()
            ));
        }
        let mut faults = Faults::default();
        for (name, &x) in header.iter().zip(&cells).skip(1) {
            set_fault(&mut faults, name.trim(), x)?;
        }
        if phases.last().is_some_and(|(t, _)| *t >= cells[0]) {
            return Err("times must increase".into());
        }
        phases.push((cells[0], faults));
    }
    Ok(phases)
}

fn set_fault(faults: &mut Faults, name: &str, x: f64) -> Result<(), String> {
    let (field, index) = name
        .strip_suffix(']')
        .and_then(|n| n.split_once('['))
        .ok_or_else(|| format!("unknown column `{name}`"))?;
    let i: usize = index
        .parse()
        .map_err(|_| format!("bad index in `{name}`"))?;
    let f = faults
        .get_mut(i.wrapping_sub(1))
        .ok_or_else(|| format!("no propeller {i} in `{name}`"))?;
    match field {
        "fault.df" => f.df = x,
        "fault.dmu" => f.dmu = x,
        "fault.e" => f.e = x,
        "fault.mu_stuck" => f.mu_stuck = x,
        _ => return Err(format!("unknown column `{name}`")),
    }
    Ok(())
}

/// The three-phase fault schedule of section 4.2.3: thrust offsets `df` (N) and angle offsets
/// `dmu` (rad) that step at 50 s and 100 s (the phases of [`PAPER_FAULTS_CSV`]).
pub fn paper_faults(t: f64) -> Faults {
    PAPER_PHASES
        .iter()
        .rev()
        .find(|(start, _)| *start <= t)
        .or(PAPER_PHASES.first())
        .map(|p| p.1)
        .unwrap_or_default()
}

/// A small deterministic generator (xorshift64*), so a schedule is reproducible from its seed.
#[derive(Debug, Clone)]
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

/// Scales of the soak schedule.
#[derive(Debug, Clone, PartialEq)]
pub struct SoakKnobs {
    /// Factor on the wind.
    pub wind: f64,
    /// Probability that a propeller is stuck during a fault period.
    pub stuck: f64,
    /// Probability that a propeller loses efficiency during a fault period.
    pub loss: f64,
}

impl Default for SoakKnobs {
    fn default() -> Self {
        Self {
            wind: 1.0,
            stuck: 0.1,
            loss: 0.1,
        }
    }
}

/// The soak schedule: every [`SoakSchedule::FAULT_PERIOD`] a new fault set (`fault.df[i]`
/// uniform in [-5, 5] N and `fault.dmu[i]` in [-0.3, 0.3] rad, the size of the paper's
/// table; each propeller stuck with probability `stuck` at a uniform angle in [-pi, pi] and
/// with probability `loss` an efficiency loss uniform in [0, 0.5]); every
/// [`SoakSchedule::SETPOINT_PERIOD`] a new setpoint (x, y uniform in [-30, 30] m, z in
/// [0, 40] m, yaw in [-pi, pi]; the first is the paper's target); and a wind of a few m/s
/// varying over an hour, 15 minutes and 10 minutes ([`SoakSchedule::wind`]). Drawn from a
/// seeded xorshift generator in a fixed order, so a seed and a time name one episode.
#[derive(Debug, Clone)]
pub struct SoakSchedule {
    rng: Rng,
    knobs: SoakKnobs,
    phase: [f64; 2],
}

/// What changes at one step of the soak schedule.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SoakEvents {
    /// A new setpoint `[x_c y_c z_c psi_c]`.
    pub target: Option<[f64; 4]>,
    /// A new fault set.
    pub faults: Option<Faults>,
}

impl SoakSchedule {
    /// Communication step of the schedule, s (the paper's sample period).
    pub const STEP: f64 = 0.01;
    /// A new fault set every this many simulated seconds.
    pub const FAULT_PERIOD: f64 = 180.0;
    /// A new setpoint every this many simulated seconds.
    pub const SETPOINT_PERIOD: f64 = 300.0;

    /// The schedule of `seed` (0 counts as 1) with the scales `knobs`.
    pub fn new(seed: u64, knobs: SoakKnobs) -> Self {
        let mut rng = Rng(seed.max(1));
        let phase = [rng.uniform(0.0, 2.0 * PI), rng.uniform(0.0, 2.0 * PI)];
        Self { rng, knobs, phase }
    }

    /// The events at step `k` (time `k STEP`); call it for every step in order.
    pub fn events(&mut self, k: u64) -> SoakEvents {
        let per_fault = (Self::FAULT_PERIOD / Self::STEP).round() as u64;
        let per_setpoint = (Self::SETPOINT_PERIOD / Self::STEP).round() as u64;
        let mut events = SoakEvents::default();
        if k > 0 && k % per_setpoint == 0 {
            let r = &mut self.rng;
            events.target = Some([
                r.uniform(-30.0, 30.0),
                r.uniform(-30.0, 30.0),
                r.uniform(0.0, 40.0),
                r.uniform(-PI, PI),
            ]);
        }
        if k % per_fault == 0 {
            events.faults = Some(self.draw_faults());
        }
        events
    }

    fn draw_faults(&mut self) -> Faults {
        let (r, knobs) = (&mut self.rng, &self.knobs);
        std::array::from_fn(|_| {
            let df = r.uniform(-5.0, 5.0);
            let dmu = r.uniform(-0.3, 0.3);
            let e = if r.next() < knobs.loss {
                r.uniform(0.0, 0.5)
            } else {
                0.0
            };
            let stuck = r.next() < knobs.stuck;
            let mu_stuck = r.uniform(-PI, PI);
            PropellerFault {
                df,
                dmu,
                e,
                stuck,
                mu_stuck,
            }
        })
    }

    /// The wind at time `t`, inertial frame, m/s: up to about 3 m/s horizontally,
    /// `wind_x = 2 sin(2 pi t / 3600 + a) + sin(2 pi t / 900)`,
    /// `wind_y = 2 cos(2 pi t / 3600 + b)`, `wind_z = 0.3 sin(2 pi t / 600)`, times the wind
    /// factor (a, b drawn from the seed).
    pub fn wind(&self, t: f64) -> [f64; 3] {
        [
            2.0 * (2.0 * PI * t / 3600.0 + self.phase[0]).sin() + (2.0 * PI * t / 900.0).sin(),
            2.0 * (2.0 * PI * t / 3600.0 + self.phase[1]).cos(),
            0.3 * (2.0 * PI * t / 600.0).sin(),
        ]
        .map(|w| w * self.knobs.wind)
    }
}
