//! Reconfiguration under combined faults (issue 12): the margin of the steady demand, the
//! heading rule of [`YawMode::Reconfigure`](crate::YawMode::Reconfigure) and stalemate
//! detection.
//!
//! # The steady demand and its margin
//!
//! At rest (`nu = 0`) the propellers must cancel weight minus buoyancy and the drag of the
//! wind, and they must deliver what the PID's integrators have learnt of the steady forces the
//! controller does not model (the integral term of eq 22, `M ki int e`). In inertial axes, at
//! zero yaw moment:
//!
//! `D_s = -F_GB - F_A(psi = 0, nu = 0, w_hat) + M ki int e`, with the yaw entry 0,
//!
//! (`F_A` at `psi = 0` is the inertial drag: the hull is axisymmetric). `w_hat` is the
//! identifier's wind ([`FaultKnowledge::Estimated`](crate::FaultKnowledge::Estimated)); told, the
//! controller knows no wind and the integrators carry it. The **attainable margin** is the
//! margin of `D_s` ([`allocator::Attainable::margin`]) in body axes at the commanded heading,
//! for the believed propeller health (offsets with their floors, losses, stuck angles): above 1
//! the remaining propellers can hold the aerostat at rest there.
//!
//! # The heading rule
//!
//! The hull is a body of revolution, so its heading costs nothing in drag; it is the degree of
//! freedom given up when the faults demand it. Each sample:
//! - the **heading demand** is the PID's force after the wind feed-forward, `U_w` (eq 23, in
//!   inertial axes, yaw entry 0), low-pass filtered with time constant
//!   [`ReconfigureSettings::demand_tau`]: at a setpoint it is the steady demand, in transit the
//!   force that moves the aerostat toward its target. [`allocator::HeadingChooser`] keeps the
//!   heading at which it has the largest margin (ties keep the current heading);
//! - the controller **engages** when the steady demand is not held at the setpoint's yaw
//!   `psi_c`: its margin, or the reserve margin (below), falls below
//!   [`ReconfigureSettings::enter_margin`]; or on a **stalemate**: the heading
//!   demand unattainable (margin below 1) at the commanded heading while the aerostat does not
//!   close on its target (closing speed, low-pass filtered with `demand_tau`, below
//!   [`ReconfigureSettings::closing_speed`]) farther than
//!   [`ReconfigureSettings::arrival_radius`] away, for [`ReconfigureSettings::stalemate_time`];
//! - engaged, the heading command moves toward the chooser's best heading at
//!   [`ReconfigureSettings::heading_rate`] at most; otherwise toward `psi_c`, at the same rate;
//! - engaged but **arrived** (within the arrival radius), the heading command stays where it
//!   is while the steady demand's margin and the reserve margin there are at least
//!   `enter_margin`:
//!   near the target the heading demand still carries the PID's transients, and chasing
//!   their best heading turned the hull under a demand it already met (the 24 h soak,
//!   docs/results.md, "The heading held on arrival");
//! - it **disengages** (hysteresis) when both margins at `psi_c` are at least
//!   [`ReconfigureSettings::exit_margin`] and no stalemate is latched; a stalemate stays
//!   latched until the setpoint moves. Arriving only stops its timer: a fault set that needed
//!   a stalemate to engage the rule has a margin at `psi_c` that looks sufficient, and
//!   releasing the heading on arrival sent the hull back to the heading where it had stalled
//!   (docs/results.md, "The stalemate latched for the setpoint").
//!
//! What the user gives up: while engaged the yaw setpoint is not tracked (the output
//! `reconfigured` says so), and every setpoint yaw change is followed at `heading_rate`. A
//! demand attainable at no heading keeps the best heading found (the chooser's tie rule keeps
//! the current one when nothing is better), so the heading neither flips nor becomes NaN.
//!
//! # The correction reserve
//!
//! A margin above 1 says the propellers can hold `D_s` itself, not that they can correct a
//! displacement from it. With two stuck propellers and no floors the horizontal attainable
//! set at zero yaw moment is a wedge with its apex at the origin: traced in the 24 h soak
//! (seed 2024, 5 580 s, propellers 1 and 2 stuck at 2.92 and 1.60 rad, at heading -0.70
//! rad), up to 24-32 N between -120 and 45 degrees inertial and nothing in the other 165
//! degrees. The steady demand lay inside the wedge with margin 6, so the rule stayed
//! disengaged, while the PID asked for 100-400 N along -x, which the wedge does not hold,
//! and the aerostat left for 20 m. So the steady demand counts as *held* at a heading only
//! when, beside its margin, the **reserve margin** is at least the threshold too: the
//! smallest margin of the eight probes `D_s + F_r u_k`, `u_k` the horizontal unit vectors of
//! the inertial frame 45 degrees apart and `F_r` = [`ReconfigureSettings::correction_force`].
//! The attainable set is convex, so all eight probes attainable means the octagon they span
//! is: a correction of at least `F_r cos(22.5 deg) = 0.92 F_r` in every horizontal direction.
//! The reserve decides engaging, disengaging and the hold on arrival; the `attainable_margin`
//! output and the integrators' hold stay on the margin of `D_s` alone. A reserve margin solved
//! for a steady demand and a heading serves those within [`RESERVE_FORCE_TOLERANCE`] and
//! [`RESERVE_HEADING_TOLERANCE`] (the last four solved are kept), so a hover costs one lookup
//! a sample; each probe has its own solver, in two banks (`psi_c` and the commanded heading),
//! so that every solver tracks its own probe (with floors an untracked probe is a branch and
//! bound of up to milliseconds). The cache is part of what a restored memory does not carry,
//! like the heading tables (section "State").
//!
//! # Yaw priority
//!
//! The heading is what the rule turns, so the allocation must keep delivering the yaw moment
//! when the demand is unattainable: in transit the PID asks for several times the force the
//! propellers have, and the weighted least-squares compromise of `qp` serves each axis in
//! proportion to its weighted error, so with equal weights the yaw moment is given up for an
//! unattainable force. Traced in the 24 h soak (25 020 s, two stuck propellers): the rule
//! commanded a heading 1 rad away, the allocation delivered no yaw moment, the hull drifted to
//! 39 m off and stayed there. With `yaw_mode = reconfigure` the yaw moment's allocation weight
//! is therefore multiplied by [`ReconfigureSettings::yaw_priority`] (default
//! [`DEFAULT_YAW_PRIORITY`]); an attainable demand is met whatever the weights (up to the
//! allocator's regularisation eps), so this changes only the saturated compromise.
//!
//! # Anti-windup
//!
//! The controller's conditional integration freezes an axis whose demand the allocation missed
//! in the direction its integrator pushes. With the attainable margin known it also freezes
//! every position integrator that would grow while the steady demand is unattainable (margin
//! below 1 at the commanded heading): the integrators never ask for a steady force the
//! propellers cannot give.
//!
//! # State
//!
//! [`ReconfigureState`] (in the controller's memory) holds the decisions: heading command,
//! filters, timers, latches. The chooser's tables and the margin solvers' warm starts are a
//! cache: a restored memory keeps the decisions, and the tables are rebuilt over the next
//! calls, so a replay after restoring a serialised state can take a few samples longer to
//! settle on a heading than the original run (a rollback within one instance keeps the cache).

use serde::{Deserialize, Serialize};

use allocator::{
    Attainable, HeadingChoice, HeadingChooser, HeadingOptions, Health, Margin, MarginStatus,
    Settings,
};
use plant::{wrap_angle, Params};

use crate::error::ControlError;

/// Settings of the reconfiguration ([`YawMode::Reconfigure`](crate::YawMode::Reconfigure)).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ReconfigureSettings {
    /// The controller engages when the steady demand's margin at `psi_c` falls below this,
    /// >= 1 (default 1.2: the "attainable with margin").
    pub enter_margin: f64,
    /// ... and disengages when it is back at or above this, >= `enter_margin` (default 1.5).
    pub exit_margin: f64,
    /// Largest rate of the commanded heading, rad/s, > 0 (default [`DEFAULT_HEADING_RATE`]).
    pub heading_rate: f64,
    /// Time constant of the heading demand's and the closing speed's filters, s, > 0 (default
    /// 2 s: longer than the PID's derivative transients, shorter than a transit).
    pub demand_tau: f64,
    /// A stalemate is declared after this long without progress, s, > 0 (default 20 s).
    pub stalemate_time: f64,
    /// Closing speed below which the aerostat counts as not closing on its target, m/s, > 0
    /// (default 0.05).
    pub closing_speed: f64,
    /// Within this distance of the target no stalemate is declared (a latched one stays) and
    /// an engaged rule holds its heading, m, > 0 (default 2 m).
    pub arrival_radius: f64,
    /// The allocation weight of the yaw moment is multiplied by this, >= 1 (default
    /// [`DEFAULT_YAW_PRIORITY`]): when the demand is unattainable the least-squares
    /// allocation then serves the yaw moment before the forces, so the hull can still turn
    /// to the heading the rule chooses (module docs, "Yaw priority").
    pub yaw_priority: f64,
    /// The correction reserve, N, >= 0 (default [`DEFAULT_CORRECTION_FORCE`]): the steady
    /// demand counts as held at a heading only if the propellers can also add this much force
    /// in every horizontal direction (module docs, "The correction reserve"). 0 turns the
    /// reserve off (the margin of the steady demand alone decides).
    pub correction_force: f64,
}

/// Default [`ReconfigureSettings::heading_rate`], rad/s: 0.5, a half turn in 6.3 s, half the
/// yaw loop's bandwidth (about 1 rad/s), so the hull lags the command by at most about half a
/// radian. A fault set arrives every 180 s in the soak and the windows that count are the
/// last 100 s of a setpoint, so a recovery that needs a half turn must finish within seconds
/// (0.1 rad/s took 31 s, and the chooser's best heading for a moving demand ran ahead of it).
/// Measured on three 24 h soak schedules at 0.1 / 0.25 / 0.5 rad/s (docs/results.md, "The
/// heading rate"): 23 / 16 / 9 drifting windows over the three, the sum of the squared
/// settled RMS 27.5 / 4.4 / 3.1 m^2; 1.0 was worse than 0.5 on the seed tried.
pub const DEFAULT_HEADING_RATE: f64 = 0.5;

/// Default [`ReconfigureSettings::yaw_priority`]: 100. In transit the PID asks for several
/// hundred newtons (0.25 x 83 kg x 40 m = 830 N at 40 m with the station-keeping gains) of
/// the 80 N the propellers have, and for a yaw moment of up to about 100 N m; the weighted
/// least-squares compromise serves an axis in proportion to its weighted error, so the yaw
/// moment comes first when `w_yaw M^2` exceeds `F^2`, i.e. when the weight exceeds
/// `(830 / 100)^2 = 69`. Measured on the 24 h soak (docs/results.md): 1 leaves the hull
/// unable to turn in the soak's stalemates.
pub const DEFAULT_YAW_PRIORITY: f64 = 100.0;

/// Default [`ReconfigureSettings::correction_force`], N: 10, an eighth of the 80 N the four
/// propellers have, what the station-keeping PID asks for about 0.5 m off (module docs, "The
/// correction reserve"). Measured on five 24 h soak schedules (docs/results.md, "The
/// correction reserve").
pub const DEFAULT_CORRECTION_FORCE: f64 = 10.0;

impl Default for ReconfigureSettings {
    fn default() -> Self {
        Self {
            enter_margin: 1.2,
            exit_margin: 1.5,
            heading_rate: DEFAULT_HEADING_RATE,
            demand_tau: 2.0,
            stalemate_time: 20.0,
            closing_speed: 0.05,
            arrival_radius: 2.0,
            yaw_priority: DEFAULT_YAW_PRIORITY,
            correction_force: DEFAULT_CORRECTION_FORCE,
        }
    }
}

impl ReconfigureSettings {
    /// The per-sample weight of the first-order filters with time constant `demand_tau`.
    fn smoothing(&self, ts: f64) -> f64 {
        ts / (self.demand_tau + ts)
    }

    /// Checks every field, naming the first bad one.
    pub fn validate(&self) -> Result<(), ControlError> {
        let bad = |field, value, reason| {
            Err(ControlError::Setting {
                field,
                value,
                reason,
            })
        };
        if !(self.enter_margin.is_finite() && self.enter_margin >= 1.0) {
            return bad(
                "reconfigure_enter_margin",
                self.enter_margin,
                "must be finite and at least 1 (below 1 the demand is already unattainable)",
            );
        }
        if !(self.exit_margin.is_finite() && self.exit_margin >= self.enter_margin) {
            return bad(
                "reconfigure_exit_margin",
                self.exit_margin,
                "must be finite and at least reconfigure_enter_margin (the hysteresis)",
            );
        }
        if !(self.yaw_priority.is_finite() && self.yaw_priority >= 1.0) {
            return bad(
                "reconfigure_yaw_priority",
                self.yaw_priority,
                "must be finite and at least 1 (it multiplies the yaw moment's allocation weight)",
            );
        }
        if !(self.correction_force.is_finite() && self.correction_force >= 0.0) {
            return bad(
                "reconfigure_correction_force",
                self.correction_force,
                "must be finite and at least 0 (0 turns the correction reserve off)",
            );
        }
        let positive = [
            ("heading_rate_max", self.heading_rate),
            ("reconfigure_demand_tau", self.demand_tau),
            ("stalemate_time", self.stalemate_time),
            ("stalemate_closing_speed", self.closing_speed),
            ("arrival_radius", self.arrival_radius),
        ];
        for (field, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return bad(field, value, "must be finite and positive");
            }
        }
        Ok(())
    }
}

/// The decisions of the reconfiguration, part of the controller's memory.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ReconfigureState {
    /// The heading command, rad (`None` before the first sample).
    pub psi_cmd: Option<f64>,
    /// Low-pass filtered heading demand, inertial `[Fx, Fy, Fz]`, N.
    pub demand: [f64; 3],
    /// Low-pass filtered closing speed on the target, m/s.
    pub closing: f64,
    /// Distance to the target at the last sample, m.
    pub distance: f64,
    /// The target of the last sample (a new target clears a latched stalemate).
    pub target: [f64; 3],
    /// Time without progress so far, s.
    pub stalled_for: f64,
    /// A stalemate is latched.
    pub stalemate: bool,
    /// The heading rule is engaged.
    pub engaged: bool,
    /// The demand filter has been fed (its first value is taken as it is).
    pub fed: bool,
    /// The health the margins are computed for: the believed health, updated only when a
    /// field moves by more than [`HEALTH_TOLERANCE`] (of f_max, or in rad) or the stuck set
    /// changes, so that the margin solvers can track their last solution (a change of the
    /// constraint data means a new solve) while the estimates drift by noise.
    pub health: Option<[Health; plant::N_PROPELLERS]>,
}

/// Largest drift of a believed offset (in units of f_max), loss or stuck angle (rad) before
/// the margins are recomputed for the new health: 1 % of f_max is 0.2 N, a hundredth of a
/// propeller's range.
pub const HEALTH_TOLERANCE: f64 = 0.01;

/// `believed` if it moved from `held` by more than [`HEALTH_TOLERANCE`], else `held`.
fn refresh(held: Option<[Health; 4]>, believed: &[Health], f_max: f64) -> [Health; 4] {
    let fresh: [Health; 4] = std::array::from_fn(|i| believed[i]);
    let Some(h) = held else { return fresh };
    let close = h.iter().zip(&fresh).all(|(a, b)| {
        let stuck = match (a.stuck, b.stuck) {
            (None, None) => true,
            (Some(x), Some(y)) => wrap_angle(x - y).abs() <= HEALTH_TOLERANCE,
            _ => false,
        };
        stuck
            && (a.df - b.df).abs() <= HEALTH_TOLERANCE * f_max
            && (a.e - b.e).abs() <= HEALTH_TOLERANCE
    });
    if close {
        h
    } else {
        fresh
    }
}

/// What [`Reconfiguration::update`] decided this sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Reconfigured {
    /// The yaw the PID tracks, rad.
    pub psi_cmd: f64,
    /// Margin of the steady demand at the commanded heading ([`crate::ControlOutput`]'s
    /// `attainable_margin`).
    pub margin: f64,
    /// The steady demand is unattainable at the commanded heading (margin below 1): the
    /// position integrators may not grow.
    pub hold_integrators: bool,
    /// The heading rule is engaged.
    pub engaged: bool,
    /// A stalemate is latched.
    pub stalemate: bool,
    /// Within [`ReconfigureSettings::arrival_radius`] of the target (the integral zone).
    pub near: bool,
}

/// The attainable-set machinery of one controller: a margin solver for the steady demand and
/// a heading chooser (module docs). Clones rebuild their solvers on first use.
#[derive(Clone, Debug)]
pub struct Reconfiguration {
    /// Margins of the steady demand at `psi_c`.
    steady: Attainable,
    /// ... and at the commanded heading (a second solver: each tracks its own demand).
    commanded: Attainable,
    chooser: HeadingChooser,
    f_max: f64,
    /// The margin of the zero steady demand for a health (a zero direction cannot be tracked:
    /// without this every sample of a calm, neutrally buoyant hover would solve).
    zero: Option<([Health; 4], f64)>,
    /// Margins of the eight correction probes, one solver each so that each tracks its own
    /// probe as the steady demand moves (module docs, "The correction reserve"); one bank for
    /// `psi_c` and one for the commanded heading, because a solver tracks only its last call.
    reserve: [Vec<Attainable>; 2],
    /// The last [`RESERVE_CACHE`] reserve margins solved, with what they were solved for; a
    /// key within the tolerances of one of them reuses its margin.
    reserve_cache: Vec<(ReserveKey, f64)>,
}

/// What a reserve margin was solved for: the held health, the heading, the steady demand and
/// the reserve.
#[derive(Clone, Copy, Debug)]
struct ReserveKey {
    health: [Health; 4],
    psi: f64,
    steady: [f64; 3],
    force: f64,
}

impl ReserveKey {
    /// Within the tolerances of `solved` ([`RESERVE_HEADING_TOLERANCE`],
    /// [`RESERVE_FORCE_TOLERANCE`]; the same health and reserve).
    fn near(&self, solved: &ReserveKey) -> bool {
        self.health == solved.health
            && self.force == solved.force
            && wrap_angle(self.psi - solved.psi).abs() <= RESERVE_HEADING_TOLERANCE
            && (0..3).all(|j| (self.steady[j] - solved.steady[j]).abs() <= RESERVE_FORCE_TOLERANCE)
    }
}

/// A reserve margin solved at a heading serves headings within this, rad: 0.02 (the reserve
/// is a coarse test; without a tolerance the probes would be solved every sample the heading
/// or the demand moves).
pub const RESERVE_HEADING_TOLERANCE: f64 = 0.02;

/// ... and steady demands within this in each component, N: 0.5, a fortieth of a propeller's
/// range (it moves a 10 N probe's margin by a few percent).
pub const RESERVE_FORCE_TOLERANCE: f64 = 0.5;

/// Reserve margins kept (the rule asks for two headings a sample: `psi_c` and the command).
const RESERVE_CACHE: usize = 4;

/// Probes of the reserve margin: horizontal directions 45 degrees apart.
const RESERVE_PROBES: usize = 8;

/// What one reconfiguration update reads.
pub struct Inputs<'a> {
    /// The setpoint `[x_c y_c z_c psi_c]`.
    pub setpoint: &'a [f64; 4],
    /// Measured position and yaw.
    pub eta: &'a [f64; 4],
    /// The steady demand `D_s`, inertial, yaw entry 0.
    pub steady: [f64; 4],
    /// The believed propeller health.
    pub health: &'a [Health],
    /// Sample period, s.
    pub ts: f64,
}

impl Reconfiguration {
    /// Set up for the nominal model's effectiveness matrix and thrust limit.
    pub fn new(nominal: &Params) -> Result<Self, ControlError> {
        let t = nominal.allocation_matrix();
        let rows: Vec<Vec<f64>> = t.iter().map(|r| r.to_vec()).collect();
        let settings = Settings::builder(4, plant::N_PROPELLERS)
            .f_max(&[nominal.f_max; plant::N_PROPELLERS])
            .build()?;
        let options = HeadingOptions {
            // The believed offsets move every sample (observer or identifier): keep a table
            // while they stay within 1 % of f_max.
            health_tolerance: 0.01,
            evaluations_per_call: 2,
            ..HeadingOptions::default()
        };
        Ok(Self {
            steady: Attainable::new(&rows, &settings)?,
            commanded: Attainable::new(&rows, &settings)?,
            chooser: HeadingChooser::new(&rows, &settings, options)?,
            f_max: nominal.f_max,
            zero: None,
            reserve: [bank(&rows, &settings)?, bank(&rows, &settings)?],
            reserve_cache: Vec::with_capacity(RESERVE_CACHE),
        })
    }

    /// Forget the caches (tables, warm starts).
    pub fn reset(&mut self) {
        self.chooser.reset();
    }

    /// The margin of the steady demand at heading `psi` (body axes), never NaN: an
    /// unreachable or failed solve counts as margin 0.
    pub fn steady_margin(
        &mut self,
        steady: &[f64; 4],
        psi: f64,
        health: &[Health],
    ) -> Result<f64, ControlError> {
        let body = to_body(steady, psi);
        if body == [0.0; 4] {
            if let Some((h, m)) = &self.zero {
                if h.as_slice() == health {
                    return Ok(*m);
                }
            }
        }
        let m = value(&self.steady.margin(&body, health)?);
        if body == [0.0; 4] && health.len() == 4 {
            self.zero = Some((std::array::from_fn(|i| health[i]), m));
        }
        Ok(m)
    }

    /// The reserve margin at heading `psi` (module docs, "The correction reserve"): the
    /// smallest margin of the eight probes `D_s + force u_k` (`u_k` horizontal, inertial, 45
    /// degrees apart), or a cached one within the tolerances; infinite when `force` is 0. Never
    /// NaN: an unreachable or failed probe counts as margin 0.
    pub fn reserve_margin(
        &mut self,
        steady: &[f64; 4],
        psi: f64,
        health: &[Health; 4],
        force: f64,
    ) -> Result<f64, ControlError> {
        self.reserve_in(0, steady, psi, health, force)
    }

    /// [`Reconfiguration::reserve_margin`] with the probe solvers of `bank` (0 for `psi_c`, 1
    /// for the commanded heading).
    fn reserve_in(
        &mut self,
        bank: usize,
        steady: &[f64; 4],
        psi: f64,
        health: &[Health; 4],
        force: f64,
    ) -> Result<f64, ControlError> {
        if force == 0.0 {
            return Ok(f64::INFINITY);
        }
        let key = ReserveKey {
            health: *health,
            psi: wrap_angle(psi),
            steady: [steady[0], steady[1], steady[2]],
            force,
        };
        if let Some((_, m)) = self.reserve_cache.iter().find(|(k, _)| key.near(k)) {
            return Ok(*m);
        }
        let d = key.steady;
        let mut worst = f64::INFINITY;
        for (k, solver) in self.reserve[bank].iter_mut().enumerate() {
            let (s, c) = (k as f64 * std::f64::consts::FRAC_PI_4).sin_cos();
            let probe = [d[0] + force * c, d[1] + force * s, d[2], 0.0];
            worst = worst.min(value(&solver.margin(&to_body(&probe, key.psi), health)?));
        }
        if self.reserve_cache.len() == RESERVE_CACHE {
            self.reserve_cache.remove(0);
        }
        self.reserve_cache.push((key, worst));
        Ok(worst)
    }

    /// One sample of the heading rule (module docs), before the PID runs: updates `state`,
    /// returns the decision. The heading demand is the filter of the earlier samples'
    /// [`Reconfiguration::feed`].
    pub fn update(
        &mut self,
        settings: &ReconfigureSettings,
        state: &mut ReconfigureState,
        x: &Inputs<'_>,
    ) -> Result<Reconfigured, ControlError> {
        let psi_c = wrap_angle(x.setpoint[3]);
        let first = state.psi_cmd.is_none();
        let psi_cmd = state.psi_cmd.unwrap_or(x.eta[3]);
        let alpha = settings.smoothing(x.ts);
        let target = [x.setpoint[0], x.setpoint[1], x.setpoint[2]];
        let d: [f64; 3] = std::array::from_fn(|j| target[j] - x.eta[j]);
        let distance = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let moved = first || target != state.target;
        state.closing = if moved {
            0.0
        } else {
            let closing = (state.distance - distance) / x.ts;
            state.closing + alpha * (closing - state.closing)
        };
        state.distance = distance;
        state.target = target;

        let held = refresh(state.health, x.health, self.f_max);
        state.health = Some(held);
        let health = &held[..];
        let margin_c = self.steady_margin(&x.steady, psi_c, health)?;
        // Held at psi_c: the steady demand with margin and the correction reserve.
        let force = settings.correction_force;
        let held_c = margin_c.min(self.reserve_in(0, &x.steady, psi_c, &held, force)?);
        let demand = [state.demand[0], state.demand[1], state.demand[2], 0.0];
        // The heading table is needed only while the rule is (or may become) engaged; otherwise
        // the margin of the heading demand at the commanded heading is enough.
        let watching = state.engaged || state.stalled_for > 0.0 || held_c < settings.enter_margin;
        let (current, psi_best) = if watching {
            let choice: HeadingChoice = self.chooser.choose(&demand, psi_cmd, health)?;
            (choice.current, choice.psi_best)
        } else {
            let body = to_body(&demand, psi_cmd);
            (self.chooser.attainable().margin(&body, health)?, psi_cmd)
        };
        let unattained = value(&current) < 1.0;

        state.track_stalemate(settings, moved, distance, unattained, x.ts);

        if held_c < settings.enter_margin || state.stalemate {
            state.engaged = true;
        } else if held_c >= settings.exit_margin {
            state.engaged = false;
        }
        // Arrived with a heading that holds the steady demand with margin: keep it (the
        // heading demand still carries the PID's transients there, and chasing its best
        // heading turns the hull under a demand it already meets).
        let near = distance <= settings.arrival_radius;
        let mut margin_held = None;
        if state.engaged && near && !first {
            let m = value(
                &self
                    .commanded
                    .margin(&to_body(&x.steady, psi_cmd), health)?,
            );
            let reserve = self.reserve_in(1, &x.steady, psi_cmd, &held, force)?;
            if m.min(reserve) >= settings.enter_margin {
                margin_held = Some(m);
            }
        }
        let goal = match (margin_held, state.engaged) {
            (Some(_), _) => psi_cmd,
            (None, true) => psi_best,
            (None, false) => psi_c,
        };
        let step = settings.heading_rate * x.ts;
        let next = wrap_angle(psi_cmd + wrap_angle(goal - psi_cmd).clamp(-step, step));
        state.psi_cmd = Some(next);
        let margin = match margin_held {
            Some(m) if next == psi_cmd => m,
            _ if next == psi_c => margin_c,
            _ => value(&self.commanded.margin(&to_body(&x.steady, next), health)?),
        };
        Ok(Reconfigured {
            psi_cmd: next,
            margin,
            hold_integrators: margin < 1.0,
            engaged: state.engaged,
            stalemate: state.stalemate,
            near,
        })
    }

    /// Folds this sample's heading demand (inertial, `[Fx, Fy, Fz]`) into the filter of
    /// `state`, after the PID ran.
    pub fn feed(
        settings: &ReconfigureSettings,
        state: &mut ReconfigureState,
        demand: &[f64; 3],
        ts: f64,
    ) {
        let alpha = settings.smoothing(ts);
        if !state.fed {
            state.demand = *demand;
            state.fed = true;
        } else {
            for (d, x) in state.demand.iter_mut().zip(demand) {
                *d += alpha * (x - *d);
            }
        }
    }
}

impl ReconfigureState {
    /// Stalemate bookkeeping: unattainable at the commanded heading, farther than the arrival
    /// radius, not closing, for `stalemate_time`. Latched until the setpoint moves; arrival
    /// stops the timer only.
    fn track_stalemate(
        &mut self,
        settings: &ReconfigureSettings,
        moved: bool,
        distance: f64,
        unattained: bool,
        ts: f64,
    ) {
        if moved {
            self.stalemate = false;
            self.stalled_for = 0.0;
        } else if distance <= settings.arrival_radius {
            self.stalled_for = 0.0;
        } else if unattained && self.closing < settings.closing_speed {
            self.stalled_for += ts;
            if self.stalled_for >= settings.stalemate_time {
                self.stalemate = true;
            }
        } else {
            self.stalled_for = 0.0;
        }
    }
}

/// One bank of probe solvers.
fn bank(rows: &[Vec<f64>], settings: &Settings) -> Result<Vec<Attainable>, ControlError> {
    (0..RESERVE_PROBES)
        .map(|_| Ok(Attainable::new(rows, settings)?))
        .collect()
}

/// A margin as a number, never NaN: an unreachable demand or a failed solve counts as 0.
fn value(m: &Margin) -> f64 {
    match m.status {
        MarginStatus::Unreachable | MarginStatus::Failed => 0.0,
        _ => m.margin,
    }
}

/// Inertial `[Fx, Fy, rest..]` in body axes at heading psi (eq 23's rotation).
fn to_body(d: &[f64; 4], psi: f64) -> [f64; 4] {
    let (s, c) = psi.sin_cos();
    [c * d[0] + s * d[1], -s * d[0] + c * d[1], d[2], d[3]]
}

/// The steady demand `D_s` of the module docs, inertial, yaw entry 0.
pub fn steady_demand(nominal: &Params, wind: &[f64; 3], integral_force: &[f64; 4]) -> [f64; 4] {
    let gb = plant::dynamics::gravity_buoyancy(nominal);
    let drag = plant::dynamics::aerodynamic(nominal, 0.0, &[0.0; 4], wind);
    let mut d = [0.0; 4];
    for j in 0..3 {
        d[j] = -gb[j] - drag[j] + integral_force[j];
    }
    d
}
