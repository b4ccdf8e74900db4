//! The heading that maximises the margin of a steady inertial demand (issue 12, item 2).
//!
//! The hull is axisymmetric, so its heading costs nothing in drag, and an inertial demand
//! `D = (Fx, Fy, rest...)` (e.g. wind drag plus weight minus buoyancy, zero yaw moment) is
//! seen in the body frame at heading psi as `(c Fx + s Fy, -s Fx + c Fy, rest...)` (the
//! controller's eq 23 rotation, `control::pid::body_force`), with `c, s = cos psi, sin psi`.
//! With `h = |(Fx, Fy)|` and `alpha = atan2(Fy, Fx)` that is `(h cos(beta), h sin(beta),
//! rest...)` at body azimuth `beta = alpha - psi`. So the margin over headings is one function
//! `P(beta)` of the body azimuth, which depends on the demand only through its *shape*
//! `(h, rest) / |D|` (its magnitude scales it, its inertial azimuth only shifts it):
//! `margin(psi) = P(alpha - psi) / |D|` exactly.
//!
//! # Design: amortised over controller samples
//!
//! [`HeadingChooser::choose`] is called every sample. Each call
//! 1. computes the margin at the current heading (exact, tracked from the previous call's
//!    solution, so usually without a Clarabel solve: see `track.rs`);
//! 2. advances a table of `P` for the current fault set and shape by at most
//!    [`HeadingOptions::evaluations_per_call`] evaluations: first `grid` body azimuths, then
//!    golden-section refinement of every local maximum within [`PEAK_BAND`] of the best (up
//!    to [`MAX_PEAKS`]) by `refine_steps` steps each;
//! 3. answers from the last complete table for this fault set (`settled` tells whether that
//!    table is for the current shape too).
//!
//! The table is rebuilt only when the fault set changes (beyond
//! [`HeadingOptions::health_tolerance`]) or the shape moves by more than
//! [`HeadingOptions::shape_tolerance`]; a change of wind direction or speed at constant
//! vertical demand ratio costs nothing. With the defaults a table takes 36 + (up to 8 x 22)
//! evaluations, one per call: 80 calls for two maxima, 212 for eight (0.8 to 2.1 s at 100 Hz)
//! after a fault.
//!
//! # Rule and ties
//!
//! Among the refined maxima and the current heading, the best force wins; everything within
//! the relative tie tolerance [`HeadingOptions::tie`] of the best (plus 10
//! [`MARGIN_TOLERANCE`] max f_max, the certified accuracy, so that margins of 0 everywhere
//! tie) counts as best. If the
//! current heading is among them, it is kept (`psi_best = psi`); otherwise the best heading
//! nearest to the current one is chosen, and between two equally near ones the one reached
//! by turning clockwise (negative offset). So once the caller reaches the chosen heading it
//! stays chosen, and a symmetric fault set (several equal maxima) never makes it flip.

use std::f64::consts::PI;

use super::track::Warm;
use super::{unit, Attainable, Kind, Margin, MarginStatus, MARGIN_TOLERANCE, MAX_MARGIN};
use crate::{wrap_angle, AllocError, Health, Settings};

/// Local maxima of the grid below `(1 - PEAK_BAND)` of the best grid value are not refined: a
/// refinement moves a value by at most its variation over two grid steps, which 0.2 (20%)
/// covers with room at the default grid of 10 degrees.
pub const PEAK_BAND: f64 = 0.2;

/// Most local maxima refined per table (the aerostat's symmetry gives at most 4 equal ones;
/// 8 leaves room for other layouts).
pub const MAX_PEAKS: usize = 8;

/// Parameters of the heading search; [`HeadingOptions::default`] gives the documented
/// defaults, [`HeadingChooser::new`] checks them.
#[derive(Clone, Debug, PartialEq)]
pub struct HeadingOptions {
    /// Body azimuths in the grid, >= 4 (default 36: 10 degrees apart).
    pub grid: usize,
    /// Golden-section steps per refined maximum, <= 60 (default 20: the 20-degree bracket
    /// shrinks by 0.618^20 = 7e-5, to 0.0013 degrees, below the tie tolerance's effect even
    /// at a kink).
    pub refine_steps: usize,
    /// Relative tie tolerance in (0, 0.5) (default 1e-3): headings whose force is within this
    /// fraction of the best are equally good. It must exceed the refinement's accuracy (about
    /// 1e-5 relative at a kink with the defaults) and the margin's (1e-6 max f_max).
    pub tie: f64,
    /// Table evaluations per call, >= 1 (default 1). An evaluation is tracked (about the cost
    /// of the current margin) or one Clarabel solve; more with a binding floor.
    pub evaluations_per_call: usize,
    /// Largest change of the demand's shape `(h, rest) / |D|` (max over entries) before the
    /// table is rebuilt, in (0, 1] (default 0.01: about 0.6 degrees of elevation).
    pub shape_tolerance: f64,
    /// Largest change of a health-derived quantity (capacity and floors in units of f_max,
    /// stuck angles in rad) before the table is rebuilt, in [0, 1] (default 0: any change;
    /// with estimated faults, which move every sample, 1e-3 keeps the table).
    pub health_tolerance: f64,
}

impl Default for HeadingOptions {
    fn default() -> Self {
        Self {
            grid: 36,
            refine_steps: 20,
            tie: 1e-3,
            evaluations_per_call: 1,
            shape_tolerance: 0.01,
            health_tolerance: 0.0,
        }
    }
}

impl HeadingOptions {
    fn check(&self) -> Result<(), AllocError> {
        let bad = |field, value, reason| {
            Err(AllocError::Parameter {
                field,
                value,
                reason,
            })
        };
        if self.grid < 4 {
            return bad("grid", self.grid as f64, "must be >= 4");
        }
        if self.refine_steps > 60 {
            return bad("refine_steps", self.refine_steps as f64, "must be <= 60");
        }
        if !(self.tie > 0.0 && self.tie < 0.5) {
            return bad("tie", self.tie, "must be in (0, 0.5)");
        }
        if self.evaluations_per_call == 0 {
            return bad("evaluations_per_call", 0.0, "must be >= 1");
        }
        if !(self.shape_tolerance > 0.0 && self.shape_tolerance <= 1.0) {
            return bad("shape_tolerance", self.shape_tolerance, "must be in (0, 1]");
        }
        if !(0.0..=1.0).contains(&self.health_tolerance) {
            return bad(
                "health_tolerance",
                self.health_tolerance,
                "must be in [0, 1]",
            );
        }
        Ok(())
    }
}

/// The answer of [`HeadingChooser::choose`].
#[derive(Clone, Debug, PartialEq)]
pub struct HeadingChoice {
    /// Heading to hold, rad, in (-pi, pi]: the current heading unless another is better by
    /// more than the tie tolerance (module docs).
    pub psi_best: f64,
    /// Margin of the demand at `psi_best` (from the table when it is not the current heading;
    /// exact while `settled`).
    pub margin_best: f64,
    /// Margin of the demand at the current heading, computed this call.
    pub current: Margin,
    /// The table behind `psi_best` is complete for the current fault set and demand shape.
    /// While false, `psi_best` comes from an older shape's table or, with none for this fault
    /// set, is the current heading.
    pub settled: bool,
    /// Clarabel solves this call (current margin and table).
    pub solves: u32,
}

/// One evaluated body azimuth.
#[derive(Clone, Debug)]
struct Point {
    beta: f64,
    /// Attained force along the unit shape at `beta`, N (-1 if nothing is reachable).
    force: f64,
    warm: Option<Warm>,
    hint: Vec<[f64; 2]>,
}

/// Golden-section state of one refined maximum.
#[derive(Clone, Debug)]
struct Golden {
    a: f64,
    b: f64,
    x: [f64; 2],
    f: [Option<f64>; 2],
    steps: usize,
    best: (f64, f64),
}

#[derive(Clone, Debug)]
struct Table {
    kinds: Vec<Kind>,
    /// `(h, rest) / |D|`.
    shape: Vec<f64>,
    grid: Vec<Point>,
    peaks: Vec<Golden>,
    /// Refined maxima (body azimuth, force), once complete.
    done: Option<Vec<(f64, f64)>>,
}

/// Chooses the heading that maximises the margin of a steady demand, amortised over calls
/// (module docs). Owns its [`Attainable`].
#[derive(Clone, Debug)]
pub struct HeadingChooser {
    att: Attainable,
    options: HeadingOptions,
    /// The table being built (or complete) for the current fault set and shape.
    table: Option<Table>,
    /// The last complete table for the current fault set (possibly another shape).
    settled: Option<Table>,
}

impl HeadingChooser {
    /// Set up for T (eq 4; its first two rows must be the horizontal forces Fx, Fy, which the
    /// heading rotates; the other rows do not rotate), the thrust limits of `settings`, and
    /// the options.
    ///
    /// Errors: an option out of range or fewer than two axes ([`AllocError::Parameter`] names
    /// the field); the effectiveness errors of [`Attainable::new`].
    pub fn new(
        effectiveness: &[Vec<f64>],
        settings: &Settings,
        options: HeadingOptions,
    ) -> Result<Self, AllocError> {
        options.check()?;
        if settings.n_axes() < 2 {
            return Err(AllocError::Parameter {
                field: "n_axes",
                value: settings.n_axes() as f64,
                reason: "the heading rotates the first two axes (Fx, Fy): need >= 2",
            });
        }
        Ok(Self {
            att: Attainable::new(effectiveness, settings)?,
            options,
            table: None,
            settled: None,
        })
    }

    /// The options in force.
    pub fn options(&self) -> &HeadingOptions {
        &self.options
    }

    /// The margin machinery (for margins of other demands with the same solvers).
    pub fn attainable(&mut self) -> &mut Attainable {
        &mut self.att
    }

    /// Forget the tables (the next calls rebuild them).
    pub fn reset(&mut self) {
        self.table = None;
        self.settled = None;
    }

    /// One controller sample: the margin of the inertial `demand` (`[Fx, Fy, rest...]`, one
    /// entry per axis, e.g. `[Fx, Fy, Fz, 0]`) at the current heading `psi` (rad) for the known
    /// `health`, and the best heading (module docs).
    ///
    /// Errors: the demand and health errors of [`Attainable::margin`]; a non-finite `psi`
    /// ([`AllocError::Parameter`]).
    pub fn choose(
        &mut self,
        demand: &[f64],
        psi: f64,
        health: &[Health],
    ) -> Result<HeadingChoice, AllocError> {
        if !psi.is_finite() {
            return Err(AllocError::Parameter {
                field: "psi",
                value: psi,
                reason: "the current heading must be finite",
            });
        }
        self.att.check_demand(demand)?;
        let kinds = self.att.kinds(health)?;
        let solves0 = self.att.solves();
        let body = rotate(demand, psi);
        let current = self.att.margin_of(&body, &kinds);

        let (u, norm) = unit(demand);
        let h = u[0].hypot(u[1]);
        // Without a horizontal component the heading does not matter.
        if norm == 0.0 || h <= 1e-12 {
            return Ok(HeadingChoice {
                psi_best: in_range(psi),
                margin_best: current.margin,
                current,
                settled: true,
                solves: (self.att.solves() - solves0) as u32,
            });
        }
        let mut shape = vec![h];
        shape.extend_from_slice(&u[2..]);
        self.advance(&kinds, &shape);

        let table = match (&self.table, &self.settled) {
            (Some(t), _) if t.done.is_some() => Some((t, true)),
            (_, Some(s)) if self.same_kinds(&s.kinds, &kinds) => Some((s, false)),
            _ => None,
        };
        let alpha = demand[1].atan2(demand[0]);
        let (psi_best, margin_best, settled) = match table {
            Some((t, settled)) => {
                let peaks = t.done.as_deref().unwrap_or(&[]);
                let (p, m) = self.pick(peaks, alpha, psi, &current, norm);
                (p, m, settled)
            }
            None => (in_range(psi), current.margin, false),
        };
        Ok(HeadingChoice {
            psi_best,
            margin_best,
            current,
            settled,
            solves: (self.att.solves() - solves0) as u32,
        })
    }

    /// The tie rule (module docs) over the refined maxima (body azimuth, force).
    fn pick(
        &self,
        peaks: &[(f64, f64)],
        alpha: f64,
        psi: f64,
        current: &Margin,
        norm: f64,
    ) -> (f64, f64) {
        let cur = match current.status {
            MarginStatus::Unreachable | MarginStatus::Failed => -1.0,
            _ => current.force,
        };
        let best = peaks.iter().map(|p| p.1).fold(cur, f64::max);
        // Relative, plus the margin's certified accuracy (forces equal within it are equal).
        let tie = self.options.tie * best.abs() + 10.0 * MARGIN_TOLERANCE * self.att.scale;
        if cur >= best - tie {
            return (in_range(psi), current.margin);
        }
        let mut choice: Option<(f64, f64, f64)> = None; // (offset, heading, force)
        for &(beta, force) in peaks {
            if force < best - tie {
                continue;
            }
            let heading = wrap_angle(alpha - beta);
            let off = wrap_angle(heading - psi);
            let better = match choice {
                None => true,
                Some((o, _, _)) => {
                    let (a, b) = (off.abs(), o.abs());
                    a < b - 1e-9 || ((a - b).abs() <= 1e-9 && off < o)
                }
            };
            if better {
                choice = Some((off, heading, force));
            }
        }
        match choice {
            Some((_, heading, force)) => (heading, margin_of_force(force, norm)),
            None => (in_range(psi), current.margin),
        }
    }

    fn same_kinds(&self, a: &[Kind], b: &[Kind]) -> bool {
        let tol = self.options.health_tolerance;
        let f = &self.att.f_max;
        a.len() == b.len()
            && a.iter().zip(b).zip(f).all(|((x, y), &fm)| {
                let close = |p: f64, q: f64| (p - q).abs() <= tol * fm;
                match (*x, *y) {
                    (Kind::Dead, Kind::Dead) => true,
                    (Kind::Disk { r: r1 }, Kind::Disk { r: r2 }) => close(r1, r2),
                    (Kind::Floored { floor: l1, r: r1 }, Kind::Floored { floor: l2, r: r2 }) => {
                        close(l1, l2) && close(r1, r2)
                    }
                    (
                        Kind::Stuck {
                            mu: m1,
                            lo: l1,
                            r: r1,
                        },
                        Kind::Stuck {
                            mu: m2,
                            lo: l2,
                            r: r2,
                        },
                    ) => wrap_angle(m1 - m2).abs() <= tol && close(l1, l2) && close(r1, r2),
                    _ => false,
                }
            })
    }

    /// Start a new table if the fault set or the shape changed; then evaluate up to
    /// `evaluations_per_call` points.
    fn advance(&mut self, kinds: &[Kind], shape: &[f64]) {
        let fits = |t: &Table, me: &Self| {
            me.same_kinds(&t.kinds, kinds)
                && t.shape
                    .iter()
                    .zip(shape)
                    .all(|(a, b)| (a - b).abs() <= me.options.shape_tolerance)
        };
        if !self.table.as_ref().is_some_and(|t| fits(t, self)) {
            // Keep a complete table of the same fault set as the answer meanwhile.
            match self.table.take() {
                Some(t) if t.done.is_some() && self.same_kinds(&t.kinds, kinds) => {
                    self.settled = Some(t)
                }
                _ => {
                    if !self
                        .settled
                        .as_ref()
                        .is_some_and(|s| self.same_kinds(&s.kinds, kinds))
                    {
                        self.settled = None;
                    }
                }
            }
            self.table = Some(Table {
                kinds: kinds.to_vec(),
                shape: shape.to_vec(),
                grid: Vec::with_capacity(self.options.grid),
                peaks: Vec::new(),
                done: None,
            });
        }
        for _ in 0..self.options.evaluations_per_call {
            let Some(t) = self.table.take() else { return };
            if t.done.is_some() {
                self.table = Some(t);
                return;
            }
            let (t, more) = self.step(t);
            let finished = t.done.is_some();
            self.table = Some(t);
            if finished {
                // Just completed: it becomes the answer (kept when the shape moves on).
                self.settled = self.table.clone();
            }
            if !more {
                return;
            }
        }
    }

    /// One evaluation; returns the table and whether work remains.
    fn step(&mut self, mut t: Table) -> (Table, bool) {
        if t.done.is_some() {
            return (t, false);
        }
        let k = self.options.grid;
        let dbeta = 2.0 * PI / k as f64;
        if t.grid.len() < k {
            let beta = t.grid.len() as f64 * dbeta;
            let prev = t.grid.last().cloned();
            let p = self.evaluate(&t, beta, prev.as_ref());
            t.grid.push(p);
            if t.grid.len() == k {
                t.peaks = peaks(&t.grid, dbeta);
            }
            return (t, true);
        }
        // Refinement: the first unfinished peak.
        let Some(idx) = t
            .peaks
            .iter()
            .position(|g| g.steps < self.options.refine_steps)
        else {
            let mut out: Vec<(f64, f64)> = t.peaks.iter().map(|g| g.best).collect();
            if out.is_empty() {
                // A constant grid (no strict maximum): every grid point is a maximum.
                out = t.grid.iter().map(|p| (p.beta, p.force)).collect();
            }
            t.done = Some(out);
            return (t, false);
        };
        let golden = (5f64.sqrt() - 1.0) / 2.0;
        let g = t.peaks[idx].clone();
        // Evaluate the missing interior point, or take one golden step.
        let near = |beta: f64, t: &Table| {
            t.grid
                .iter()
                .min_by(|a, b| {
                    wrap_angle(a.beta - beta)
                        .abs()
                        .total_cmp(&wrap_angle(b.beta - beta).abs())
                })
                .cloned()
        };
        let mut g2 = g;
        // One evaluation per step: the two interior points first, then per golden step the
        // bracket shrinks and its new interior point is evaluated.
        let slot = match g2.f.iter().position(|f| f.is_none()) {
            Some(slot) => slot,
            None => {
                let (f1, f2) = (
                    g2.f[0].unwrap_or(f64::NEG_INFINITY),
                    g2.f[1].unwrap_or(f64::NEG_INFINITY),
                );
                g2.steps += 1;
                if f1 >= f2 {
                    g2.b = g2.x[1];
                    g2.x[1] = g2.x[0];
                    g2.f[1] = g2.f[0];
                    g2.x[0] = g2.b - golden * (g2.b - g2.a);
                    0
                } else {
                    g2.a = g2.x[0];
                    g2.x[0] = g2.x[1];
                    g2.f[0] = g2.f[1];
                    g2.x[1] = g2.a + golden * (g2.b - g2.a);
                    1
                }
            }
        };
        let beta = g2.x[slot];
        let p = self.evaluate(&t, beta, near(beta, &t).as_ref());
        g2.f[slot] = Some(p.force);
        if p.force > g2.best.1 {
            g2.best = (wrap_beta(beta), p.force);
        }
        t.peaks[idx] = g2;
        (t, true)
    }

    /// Force along the unit shape at body azimuth `beta`, starting from a nearby point.
    fn evaluate(&mut self, t: &Table, beta: f64, near: Option<&Point>) -> Point {
        let mut u = vec![t.shape[0] * beta.cos(), t.shape[0] * beta.sin()];
        u.extend_from_slice(&t.shape[1..]);
        let hint = near.map(|p| p.hint.as_slice()).filter(|h| !h.is_empty());
        let warm = near.and_then(|p| p.warm.as_ref());
        let r = self.att.max_force(&u, &t.kinds, hint, warm);
        Point {
            beta: wrap_beta(beta),
            force: r.lo.unwrap_or(-1.0),
            warm: r.warm,
            hint: r.dirs,
        }
    }
}

/// The body demand at heading psi: `(c Fx + s Fy, -s Fx + c Fy, rest...)` (eq 23).
pub(crate) fn rotate(d: &[f64], psi: f64) -> Vec<f64> {
    let (s, c) = psi.sin_cos();
    let mut b = d.to_vec();
    b[0] = c * d[0] + s * d[1];
    b[1] = -s * d[0] + c * d[1];
    b
}

/// `psi` wrapped to (-pi, pi], unchanged (to the bit) if it already is: a caller at the best
/// heading is told exactly its own heading.
fn in_range(psi: f64) -> f64 {
    if psi > -PI && psi <= PI {
        psi
    } else {
        wrap_angle(psi)
    }
}

/// Body azimuth wrapped to [0, 2 pi).
fn wrap_beta(b: f64) -> f64 {
    b.rem_euclid(2.0 * PI)
}

fn margin_of_force(force: f64, norm: f64) -> f64 {
    if force < 0.0 {
        0.0
    } else {
        (force / norm).min(MAX_MARGIN)
    }
}

/// Local maxima of the circular grid within [`PEAK_BAND`] of the best, at most
/// [`MAX_PEAKS`] (the highest; equal ones in grid order), each with its golden bracket.
fn peaks(grid: &[Point], dbeta: f64) -> Vec<Golden> {
    let k = grid.len();
    let v = |i: usize| grid[i % k].force;
    let top = grid
        .iter()
        .map(|p| p.force)
        .fold(f64::NEG_INFINITY, f64::max);
    let floor = top - PEAK_BAND * top.abs();
    let mut idx: Vec<usize> = (0..k)
        .filter(|&i| v(i) > v(i + k - 1) && v(i) >= v(i + 1) && v(i) >= floor)
        .collect();
    idx.sort_by(|&a, &b| v(b).total_cmp(&v(a)).then(a.cmp(&b)));
    idx.truncate(MAX_PEAKS);
    idx.sort_unstable();
    let golden = (5f64.sqrt() - 1.0) / 2.0;
    idx.into_iter()
        .map(|i| {
            let c = grid[i].beta;
            let (a, b) = (c - dbeta, c + dbeta);
            Golden {
                a,
                b,
                x: [b - golden * (b - a), a + golden * (b - a)],
                f: [None, None],
                steps: 0,
                best: (c, grid[i].force),
            }
        })
        .collect()
}
