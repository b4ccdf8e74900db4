//! The attainable set of the propellers and the margin of a demanded force (issue 12, item 1).
//!
//! Propeller i produces `y_i = a_i (sin mu_i, -cos mu_i)` (eq 3) with actual thrust
//! `a_i = (1 - e_i) max(f_i + df_i, 0)`, `f_i` in `[0, f_max_i]` (eq 10, 12), so for a known
//! [`Health`] the forces it can reach form the set `Y_i`:
//! - free, `df <= 0`: the disk `|y| <= r = (1 - e)(f_max + df)^+`;
//! - free, `df > 0`: the annulus `l <= |y| <= r`, `l = (1 - e) df` its floor (not convex);
//! - stuck at `mu_s` (eq 7): the segment `t (sin mu_s, -cos mu_s)`, `t` in `[(1 - e) df^+, r]`;
//! - dead (`r <= 1e-9 f_max`): `{0}`.
//!
//! The angle offset `dmu` plays no part: a free propeller reaches every angle anyway.
//!
//! The attainable set is `A = {T y : y_i in Y_i}` (eq 4), and the **margin** of a demand F is
//! the largest `s >= 0` with `s F` in A ([`Attainable::margin`]): above 1 the propellers can
//! deliver F with room to spare, below 1 they cannot. The margin of a unit vector is the
//! largest force the propellers can deliver in that direction ([`Margin::force`]).
//!
//! # How it is computed
//!
//! With every annulus replaced by its disk (the *relaxation*) the problem is a second-order
//! cone programme, `max rho` subject to `T y = rho u` (u = F / |F|) and the per-propeller sets,
//! solved by Clarabel (module `socp`: one solver per constraint structure, built once and
//! updated in place). Nothing Clarabel returns is taken on trust:
//! - lower bound: the solution's forces, checked to be reachable (floors met);
//! - upper bound: for *any* normal `c` with `c . u > 0`, `phi(c) / (c . u)` with
//!   `phi(c) = sum_i max_{y in conv Y_i} (T_i' c) . y` in closed form per propeller (disk:
//!   `r |g|`; segment: the better end; dead: 0), because every attainable `rho u` has
//!   `rho c . u = sum_i (T_i' c) . y_i <= phi(c)` (weak duality). The solver's multipliers of
//!   the force rows give a `c` that makes it tight.
//!
//! [`MarginStatus::Exact`] means the two meet within [`MARGIN_TOLERANCE`] max f_max.
//!
//! # The floor
//!
//! The relaxation is exact whenever its optimum gives every floored propeller at least its
//! floor: that optimum is reachable and no reachable force is larger. It can fail to, in two
//! ways: the optimum is not unique and the solver returned a point with the floored propeller
//! inside its floor (typical: a horizontal demand, where two propellers may trade vertical
//! force, and the interior-point solution splits it evenly), or the floor really binds and the
//! exact margin is smaller. Both are settled by branch and bound over the floored propellers'
//! force angles, with convex subproblems only:
//! - a node gives each floored propeller an interval `I` of angles of width `w` (initially the
//!   whole circle; the first split makes four quarter circles, then halves). The part of the
//!   annulus in `I` lies in the cap `d . y >= l cos(w / 2)`, `d` the interval's middle
//!   direction (its chord), so the SOCP with these cuts bounds every reachable force of the
//!   node (its certificate, computed with the caps' support functions, is the node's bound);
//! - the cut removes all of the annulus' hole except a sliver `l (1 - cos(w / 2)) = l w^2 / 8`
//!   deep, so the bounds converge quadratically in the width, and a floor that binds at one
//!   angle leaves O(1) live nodes per level;
//! - lower bounds: every node solution with all floors met, and caps `d . y >= l` (a subset of
//!   the annulus) at the violators' directions, re-centred on the forces found (each step keeps
//!   the previous solution feasible, so the lower bound only grows);
//! - best first, until the best open bound is within tolerance of the best reachable force
//!   ([`MarginStatus::Exact`]) or [`BNB_MAX_SOLVES`] solves are spent
//!   ([`MarginStatus::Bracketed`]: `margin` reachable, `upper` the best open bound, both
//!   proven).
//!
//! # Per call: tracking
//!
//! [`Attainable::margin`] is meant to be called every controller sample with a slowly changing
//! demand, and a Clarabel solve (about 40 us here) is too slow for that. So it first follows
//! the previous call's solution by Newton's method on its optimality conditions (module
//! `track`, a few microseconds) and accepts the result only after the checks above. A floored
//! propeller at its floor is tracked along its floor circle (a stationary point of the exact,
//! non-convex problem: the branch and bound proved it global when it ran, and tracking keeps
//! it while the direction moves); such a result is [`MarginStatus::Local`], with `upper` still
//! a proven bound, for at most [`LOCAL_MAX_AGE`] calls and [`LOCAL_MAX_TURN`] of turn before
//! a new global search. The tracking state is that of the last call: margins of two demands
//! in alternation should use two [`Attainable`]s.
//!
//! # Limits of the output
//!
//! The margin is capped at [`MAX_MARGIN`] (a demand a million times smaller than what the
//! propellers can deliver along it, or the zero demand when zero force is reachable): always
//! finite, never NaN. With floors, zero force need not be reachable (a propeller that cannot
//! stop must be balanced by others); a demand for which no scale `s >= 0` is reachable, not
//! even 0, has margin 0 and status [`MarginStatus::Unreachable`].

mod heading;
mod socp;
mod track;

pub use heading::{HeadingChoice, HeadingChooser, HeadingOptions, MAX_PEAKS, PEAK_BAND};

use std::f64::consts::PI;

use nalgebra::DMatrix;

use crate::command::DEAD_CAPACITY;
use crate::input::{check_demand, check_health, effectiveness_matrix};
use crate::{AllocError, Health, Settings};
use socp::{Cut, Kind, MarginSolver, Outcome};
use track::{Role, Warm};

/// Largest margin reported (and the margin of a reachable zero demand). Why 1e6: far above
/// any margin a decision depends on (the controller compares with 1 and 1.2), and small
/// enough that `margin * |F|` and `1 / margin` stay ordinary numbers.
pub const MAX_MARGIN: f64 = 1e6;

/// Certified accuracy of the attainable force, as a fraction of max f_max (2e-5 N for 20 N):
/// [`MarginStatus::Exact`] means the proven upper bound exceeds the attained force by at most
/// this. The solver runs at 1e-8 (`socp::SOLVE_TOLERANCE`), so the certificate of a plain
/// solve passes with a factor 100 to spare.
pub const MARGIN_TOLERANCE: f64 = 1e-6;

/// Most Clarabel solves one branch and bound may spend (module docs). A floor that binds at
/// one angle needs about 8 levels of halving to reach [`MARGIN_TOLERANCE`] (the node bounds
/// converge as `l w^2 / 8`) with 2 to 4 live nodes each and a lower-bound solve per expansion;
/// 80 covers that with room, and bounds the worst case at about 3 ms.
pub const BNB_MAX_SOLVES: u32 = 80;

/// Calls a floor-binding solution is tracked ([`MarginStatus::Local`]) before the branch and
/// bound runs again to re-prove it global: 1000 samples, 10 s at 100 Hz, amortise one search
/// (about 30 solves) to 0.03 solves per call.
pub const LOCAL_MAX_AGE: u32 = 1000;

/// Largest change of the demand direction (distance between unit vectors, about the angle
/// in rad) over which a floor-binding solution is tracked ([`MarginStatus::Local`]) before the
/// branch and bound runs again: 0.1 (6 degrees) keeps the tracked stationary point near the
/// one proven global, where no other local maximum can have overtaken it by much, and at the
/// heading rule's turn rates (a few degrees per second) costs one search every few seconds.
pub const LOCAL_MAX_TURN: f64 = 0.1;

/// Number of constraint structures whose solvers an [`Attainable`] keeps.
pub const SOLVER_CACHE: usize = 4;

/// Floors below this fraction of f_max are ignored (the disk is used): they are below the
/// solver's feasibility tolerance, so the solver could not tell them from 0.
const MIN_FLOOR: f64 = 1e-7;

/// A floored propeller counts as at or above its floor when `|y| >= l - FLOOR_SLACK max f_max`
/// (the solver's feasibility tolerance 1e-8, with a factor 10); also the slack of the other
/// feasibility checks of a tracked solution.
const FLOOR_SLACK: f64 = 1e-7;

/// Branch and bound stops splitting an interval narrower than this, rad: its bound is then
/// within `l w^2 / 8 = 1e-14 l` of its exact value.
const MIN_WIDTH: f64 = 1e-7;

/// Re-centring solves after a cap problem (each keeps the previous solution feasible, so the
/// reachable force never drops; the first moves the caps onto the forces, the second polishes).
const RECENTRE_STEPS: usize = 2;

/// How a margin was established.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MarginStatus {
    /// `margin` is the largest scale: attained by reachable forces, and the proven upper bound
    /// is within [`MARGIN_TOLERANCE`] max f_max of it (in force along the demand).
    Exact,
    /// A floor binds: `margin` is attained by reachable forces at a stationary point of the
    /// exact problem, tracked from a solution the branch and bound proved global at most
    /// [`LOCAL_MAX_AGE`] calls and [`LOCAL_MAX_TURN`] ago; `upper` is a proven bound (the
    /// relaxation's).
    Local,
    /// A floor binds and the branch and bound ran out of solves: `margin` is attained by
    /// reachable forces (0 with no forces if none was found), the true value is at most
    /// `upper`.
    Bracketed,
    /// No scale `s >= 0` makes `s F` attainable (not even 0: with floors, zero force need not
    /// be reachable), proven by the solver's certificate of infeasibility. `margin`, `upper`
    /// and `force` are 0.
    Unreachable,
    /// Clarabel neither solved the problem nor proved it infeasible, with its tuned settings
    /// and again with its defaults (not seen in the tests): `margin` and `force` are 0, `upper`
    /// is [`MAX_MARGIN`] (nothing is known).
    Failed,
}

/// The margin of a demand ([`Attainable::margin`]).
#[derive(Clone, Debug, PartialEq)]
pub struct Margin {
    /// Largest scale s >= 0 with `s F` attainable (a reachable one; see `status`), capped at
    /// [`MAX_MARGIN`]. For the zero demand: [`MAX_MARGIN`] if zero force is reachable.
    pub margin: f64,
    /// Proven upper bound on the margin (equal to `margin` within tolerance when `Exact`),
    /// capped at [`MAX_MARGIN`].
    pub upper: f64,
    /// Largest force attainable along the demand's direction, N: `margin |F|` before the cap.
    /// For a unit demand this is the maximum force in that direction. 0 for the zero demand.
    pub force: f64,
    /// How the margin was established.
    pub status: MarginStatus,
    /// Propeller forces `(f_iH, f_iV)`, N, each reachable under its health (to 1e-7 max f_max),
    /// with `T y = force F / |F|` (for the zero demand `T y = 0`). Empty when none was found.
    pub forces: Vec<[f64; 2]>,
    /// Clarabel solves this call took (0: tracked from the previous call).
    pub solves: u32,
}

/// Margin machinery: the effectiveness matrix, the thrust limits, and the reusable solvers.
///
/// One solver is kept per constraint structure (which propellers are free, floored, stuck or
/// dead), the last [`SOLVER_CACHE`] structures used; switching between them costs nothing,
/// a new structure costs one Clarabel setup (about the time of a solve).
pub struct Attainable {
    t: DMatrix<f64>,
    f_max: Vec<f64>,
    /// Force unit S = max f_max, N.
    scale: f64,
    /// Spectral norm of each propeller's two columns of T: `|T_i y| <= norm_i |y|`.
    block_norm: Vec<f64>,
    max_iter: u32,
    solvers: Vec<MarginSolver>,
    /// Cap directions of the last floor search and the kinds they were found for.
    hint: Option<(Vec<Kind>, Vec<[f64; 2]>)>,
    /// The last exact solution of [`Attainable::margin`], to track from.
    warm: Option<Warm>,
    builds: u64,
    solves: u64,
    iterations: u64,
}

impl std::fmt::Debug for Attainable {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Attainable")
            .field("effectiveness", &self.t)
            .field("f_max", &self.f_max)
            .field("solvers", &self.solvers.len())
            .finish_non_exhaustive()
    }
}

impl Clone for Attainable {
    /// The clone rebuilds its solvers on first use (Clarabel's solver is not `Clone`; it keeps
    /// no warm start, so the results are the same).
    fn clone(&self) -> Self {
        Self {
            t: self.t.clone(),
            f_max: self.f_max.clone(),
            scale: self.scale,
            block_norm: self.block_norm.clone(),
            max_iter: self.max_iter,
            solvers: Vec::new(),
            hint: self.hint.clone(),
            warm: self.warm.clone(),
            builds: 0,
            solves: 0,
            iterations: 0,
        }
    }
}

impl Attainable {
    /// Set up for the effectiveness matrix T (eq 4: `n_axes` rows of `2 n_propellers` entries,
    /// columns `[H_1..H_n, V_1..V_n]`) and the thrust limits and iteration limit of `settings`
    /// (its weights, effort and tolerance are the allocator's and play no part here).
    pub fn new(effectiveness: &[Vec<f64>], settings: &Settings) -> Result<Self, AllocError> {
        let (m, n) = (settings.n_axes(), settings.n_propellers());
        let t = effectiveness_matrix(effectiveness, m, n)?;
        let block_norm = (0..n)
            .map(|i| {
                let b = DMatrix::from_fn(m, 2, |r, k| t[(r, k * n + i)]);
                b.singular_values().iter().cloned().fold(0.0, f64::max)
            })
            .collect();
        let f_max = settings.f_max().to_vec();
        let scale = f_max.iter().cloned().fold(0.0, f64::max);
        Ok(Self {
            t,
            f_max,
            scale,
            block_norm,
            max_iter: settings.max_iter(),
            solvers: Vec::new(),
            hint: None,
            warm: None,
            builds: 0,
            solves: 0,
            iterations: 0,
        })
    }

    /// Number of axes (rows of T).
    pub fn n_axes(&self) -> usize {
        self.t.nrows()
    }

    /// Number of propellers.
    pub fn n_propellers(&self) -> usize {
        self.f_max.len()
    }

    /// Clarabel solvers built so far (one per new constraint structure, or after a clone or
    /// after more than [`SOLVER_CACHE`] structures).
    pub fn solver_builds(&self) -> u64 {
        self.builds
    }

    /// Clarabel solves so far.
    pub fn solves(&self) -> u64 {
        self.solves
    }

    /// Clarabel iterations so far, over all solves.
    pub fn iterations(&self) -> u64 {
        self.iterations
    }

    /// The margin of `demand` (one entry per axis, e.g. `[Fx, Fy, Fz, Mpsi]` in the body
    /// frame; a force direction at zero yaw moment has `Mpsi = 0`) for the known `health`:
    /// the largest `s >= 0` with `s demand` attainable, and the force that attains it.
    ///
    /// Errors: wrong lengths (`demand`, `health`), a non-finite demand entry, a health record
    /// out of range (`e` outside [0, 1], non-finite `df`, `dmu` or `stuck`).
    pub fn margin(&mut self, demand: &[f64], health: &[Health]) -> Result<Margin, AllocError> {
        self.check_demand(demand)?;
        let kinds = self.kinds(health)?;
        Ok(self.margin_of(demand, &kinds))
    }

    /// Refuse a demand of the wrong length or with a non-finite entry.
    pub(crate) fn check_demand(&self, demand: &[f64]) -> Result<(), AllocError> {
        check_demand(demand, self.n_axes())
    }

    /// Each propeller's reachable set, from its health (checked).
    pub(crate) fn kinds(&self, health: &[Health]) -> Result<Vec<Kind>, AllocError> {
        check_health(health, self.n_propellers())?;
        Ok(health
            .iter()
            .zip(&self.f_max)
            .map(|(h, &f_max)| kind_of(h, f_max))
            .collect())
    }

    /// The margin for checked data (tracking from, and updating, this object's last call).
    pub(crate) fn margin_of(&mut self, demand: &[f64], kinds: &[Kind]) -> Margin {
        let (u, norm) = unit(demand);
        let hint = self
            .hint
            .as_ref()
            .filter(|(k, _)| k.as_slice() == kinds)
            .map(|(_, d)| d.clone());
        let warm = self.warm.take();
        let r = self.max_force(&u, kinds, hint.as_deref(), warm.as_ref());
        if r.lo.is_some() && kinds.iter().any(|k| matches!(k, Kind::Floored { .. })) {
            self.hint = Some((kinds.to_vec(), r.dirs.clone()));
        }
        self.warm = r.warm.clone();
        r.into_margin(norm)
    }

    /// Largest force along the unit vector `u` (for `u = 0`: whether zero is reachable).
    /// `hint`: cap directions to try before a branch and bound; `warm`: a solution to track.
    pub(crate) fn max_force(
        &mut self,
        u: &[f64],
        kinds: &[Kind],
        hint: Option<&[[f64; 2]]>,
        warm: Option<&Warm>,
    ) -> Force {
        let n = kinds.len();
        let mut search = Search::new(self, kinds, u);
        // Cheapest first: follow the previous solution (no solve when it checks out).
        if let Some(w) = warm {
            if let Some(f) = search.track(w) {
                return f;
            }
        }
        // The relaxation: the upper bound, and where the floored forces are.
        let cuts = search.relaxed_cuts();
        let Some((_, y, _)) = search.solve(&cuts, true) else {
            // Infeasible (nothing is reachable) or failed.
            return search.finish();
        };
        if search.closed() {
            return search.finish();
        }
        // The previous call's caps often close the gap at once (a non-unique optimum).
        if let Some(h) = hint.filter(|h| h.len() == n) {
            let mut dirs = h.to_vec();
            search.solve_caps(&mut dirs);
            if search.closed() {
                return search.finish();
            }
        }
        search.branch_and_bound(y);
        search.finish()
    }

    /// The solver for this structure (built if needed), moved to the front of the cache.
    fn solver_for(
        &mut self,
        kinds: &[Kind],
        cuts: &[Cut],
        u: &[f64],
        sigma_cap: f64,
    ) -> Option<&mut MarginSolver> {
        let codes: Vec<u8> = kinds.iter().map(Kind::code).collect();
        if let Some(pos) = self.solvers.iter().position(|s| s.codes == codes) {
            let s = self.solvers.remove(pos);
            self.solvers.insert(0, s);
        } else {
            let s = MarginSolver::new(
                &self.t,
                kinds,
                cuts,
                u,
                self.scale,
                sigma_cap,
                self.max_iter,
            )
            .ok()?;
            self.builds += 1;
            self.solvers.insert(0, s);
            self.solvers.truncate(SOLVER_CACHE);
        }
        self.solvers.first_mut()
    }
}

/// Unit vector and norm of `v`, without overflow for huge entries (0 and 0 for `v = 0`).
pub(crate) fn unit(v: &[f64]) -> (Vec<f64>, f64) {
    let big = v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    if big == 0.0 {
        return (vec![0.0; v.len()], 0.0);
    }
    let w: Vec<f64> = v.iter().map(|x| x / big).collect();
    let n = w.iter().map(|x| x * x).sum::<f64>().sqrt();
    (w.iter().map(|x| x / n).collect(), n * big)
}

/// Direction of a force, if it has one (magnitude above 1e-12 N).
fn direction(y: [f64; 2]) -> Option<[f64; 2]> {
    let n = y[0].hypot(y[1]);
    (n > 1e-12).then(|| [y[0] / n, y[1] / n])
}

/// Euclidean distance between two vectors (of unit directions: about the angle between them,
/// rad).
fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        .sqrt()
}

/// The reachable set of one propeller (module docs). The angle offset `dmu` does not change
/// it: a free propeller reaches every direction anyway.
fn kind_of(h: &Health, f_max: f64) -> Kind {
    let r = h.capacity(f_max);
    if r <= DEAD_CAPACITY * f_max {
        return Kind::Dead;
    }
    let floor = h.floor(f_max);
    match h.stuck {
        Some(mu) => Kind::Stuck { mu, lo: floor, r },
        None if floor > MIN_FLOOR * f_max => Kind::Floored { floor, r },
        None => Kind::Disk { r },
    }
}

/// The outcome of [`Attainable::max_force`] along a unit vector.
#[derive(Clone, Debug)]
pub(crate) struct Force {
    /// Attained force along u, N (lower bound), or `None` when nothing was reached.
    pub lo: Option<f64>,
    /// Proven upper bound, N (`f64::INFINITY` when none was found).
    pub hi: f64,
    pub y: Vec<[f64; 2]>,
    pub status: MarginStatus,
    /// Cap directions of the best solution (the next call's hint).
    pub dirs: Vec<[f64; 2]>,
    pub solves: u32,
    /// Start for tracking from this solution.
    pub warm: Option<Warm>,
}

impl Force {
    /// The margin of a demand of norm `norm` along this force's unit vector.
    fn into_margin(self, norm: f64) -> Margin {
        let cap = |x: f64| {
            if x.is_nan() {
                MAX_MARGIN
            } else {
                x.min(MAX_MARGIN)
            }
        };
        let (margin, upper, force) = match (self.status, self.lo) {
            (MarginStatus::Unreachable, _) => (0.0, 0.0, 0.0),
            (MarginStatus::Failed, _) => (0.0, MAX_MARGIN, 0.0),
            (_, None) if norm == 0.0 => (0.0, MAX_MARGIN, 0.0),
            (_, None) => (0.0, cap(self.hi / norm), 0.0),
            (_, Some(_)) if norm == 0.0 => (MAX_MARGIN, MAX_MARGIN, 0.0),
            // Rounding can leave a zero force at -1e-9 N.
            (_, Some(lo)) => {
                let lo = lo.max(0.0);
                (cap(lo / norm), cap(self.hi.max(lo) / norm), lo)
            }
        };
        Margin {
            margin,
            upper,
            force,
            status: self.status,
            forces: self.y,
            solves: self.solves,
        }
    }
}

/// The best reachable solution of a search.
#[derive(Clone, Debug)]
struct Best {
    rho: f64,
    y: Vec<[f64; 2]>,
    c: Vec<f64>,
    /// Cap directions that produced it (force directions where it has them).
    dirs: Vec<[f64; 2]>,
}

/// A node of the branch and bound: an angle interval per floored propeller (`None`: the whole
/// circle), the node's proven bound and its solution.
#[derive(Clone, Debug)]
struct Node {
    iv: Vec<Option<(f64, f64)>>,
    bound: f64,
    y: Vec<[f64; 2]>,
}

/// The open nodes of a branch and bound, and whether some node was dropped without a proof
/// (a failed solve, or an interval too narrow to split).
struct Tree {
    open: Vec<Node>,
    unproven: bool,
}

impl Tree {
    /// Take the open node with the largest bound (ties: the first pushed, for determinism).
    fn pop_best(&mut self) -> Option<Node> {
        if self.open.is_empty() {
            return None;
        }
        let open = &self.open;
        let k = (0..open.len())
            .max_by(|&a, &b| open[a].bound.total_cmp(&open[b].bound).then(b.cmp(&a)))
            .unwrap_or(0);
        Some(self.open.swap_remove(k))
    }
}

/// What a node of the branch and bound calls for.
enum Branching {
    /// Split the angle interval of this floored propeller.
    On(usize),
    /// Nothing: its solution meets every floor.
    FloorsMet,
    /// Nothing more: the violated floors' intervals are too narrow to split, so its bound
    /// stays as unresolved.
    TooNarrow,
}

/// One margin computation: the best reachable solution so far and the bounds.
struct Search<'a> {
    att: &'a mut Attainable,
    kinds: &'a [Kind],
    u: &'a [f64],
    sigma_cap: f64,
    best: Option<Best>,
    /// Smallest relaxation certificate, N (an upper bound on the exact problem).
    hi: f64,
    /// Upper bound from a completed or interrupted branch and bound, N.
    bnb_hi: f64,
    /// Normal of the relaxed solve (kept with the solution, to bound later directions).
    c_relaxed: Option<Vec<f64>>,
    solves: u32,
    /// The relaxation was proven infeasible.
    infeasible: bool,
    /// Some solve reached `Solved`.
    solved: bool,
    /// The branch and bound ran out of solves.
    out_of_budget: bool,
    /// The last solve failed (neither solved nor proven infeasible).
    last_failed: bool,
}

impl<'a> Search<'a> {
    fn new(att: &'a mut Attainable, kinds: &'a [Kind], u: &'a [f64]) -> Self {
        // Every reachable force has |T y| <= sum_i norm_i r_i; in units of S, plus 1 so that
        // the cap never binds for a unit u.
        let bound: f64 = kinds
            .iter()
            .zip(&att.block_norm)
            .map(|(k, nb)| nb * k.radius())
            .sum();
        let sigma_cap = bound / att.scale + 1.0;
        Self {
            att,
            kinds,
            u,
            sigma_cap,
            best: None,
            hi: f64::INFINITY,
            bnb_hi: f64::INFINITY,
            c_relaxed: None,
            solves: 0,
            infeasible: false,
            solved: false,
            out_of_budget: false,
            last_failed: false,
        }
    }

    fn tol(&self) -> f64 {
        MARGIN_TOLERANCE * self.att.scale
    }

    fn best_rho(&self) -> f64 {
        self.best.as_ref().map_or(f64::NEG_INFINITY, |b| b.rho)
    }

    /// The best reachable force meets the smallest proven bound (or nothing is reachable).
    fn closed(&self) -> bool {
        self.infeasible || self.hi.min(self.bnb_hi) - self.best_rho() <= self.tol()
    }

    /// No cut: the relaxation.
    fn relaxed_cuts(&self) -> Vec<Cut> {
        self.kinds
            .iter()
            .map(|k| Cut {
                d: [1.0, 0.0],
                b: -2.0 * k.radius(),
            })
            .collect()
    }

    /// Caps at full floor in the directions `dirs` (floored propellers only).
    fn caps(&self, dirs: &[[f64; 2]]) -> Vec<Cut> {
        self.kinds
            .iter()
            .zip(dirs)
            .map(|(k, d)| match *k {
                Kind::Floored { floor, .. } => Cut { d: *d, b: floor },
                _ => Cut {
                    d: [1.0, 0.0],
                    b: -2.0 * k.radius(),
                },
            })
            .collect()
    }

    /// Unit direction in which propeller i's force adds most along u: `T_i' u` normalised
    /// (straight up, `(0, -1)`, if its columns are orthogonal to u).
    fn helpful(&self, i: usize) -> [f64; 2] {
        direction(track::g_of(&self.att.t, self.u, i)).unwrap_or([0.0, -1.0])
    }

    /// One solve with these cuts (`relaxed`: no real cut). Records the relaxation's bound
    /// and, if reachable, the solution. Returns the force along u and the propeller forces.
    fn solve(&mut self, cuts: &[Cut], relaxed: bool) -> Option<(f64, Vec<[f64; 2]>, Vec<f64>)> {
        let (kinds, u, s, sigma_cap) = (self.kinds, self.u, self.att.scale, self.sigma_cap);
        self.solves += 1;
        self.att.solves += 1;
        self.last_failed = true;
        let out = match self.att.solver_for(kinds, cuts, u, sigma_cap) {
            Some(solver) => solver.solve(kinds, cuts, u, s, sigma_cap),
            None => return None,
        };
        self.last_failed = matches!(out, Outcome::Failed { .. });
        self.att.iterations += u64::from(match &out {
            Outcome::Solved { iterations, .. }
            | Outcome::Infeasible { iterations }
            | Outcome::Failed { iterations, .. } => *iterations,
        });
        match out {
            Outcome::Solved { rho, y, c, .. } => {
                self.solved = true;
                // Every normal bounds the exact problem through the relaxed support functions.
                self.hi = self.hi.min(self.certificate(&c, None));
                if relaxed {
                    self.c_relaxed = Some(c.clone());
                }
                self.offer(rho, &y, &c, cuts);
                Some((rho, y, c))
            }
            Outcome::Infeasible { .. } => {
                if relaxed {
                    self.infeasible = true;
                }
                None
            }
            Outcome::Failed { .. } => None,
        }
    }

    /// Keep a solution if it is reachable and better than the best so far.
    fn offer(&mut self, rho: f64, y: &[[f64; 2]], c: &[f64], cuts: &[Cut]) {
        let finite = rho.is_finite() && y.iter().flatten().all(|v| v.is_finite());
        if finite && self.reachable(y) && rho > self.best_rho() {
            let dirs = cuts
                .iter()
                .zip(y)
                .map(|(c, yi)| direction(*yi).unwrap_or(c.d))
                .collect();
            self.best = Some(Best {
                rho,
                y: y.to_vec(),
                c: c.to_vec(),
                dirs,
            });
        }
    }

    /// Whether every floored force is at or above its floor.
    fn reachable(&self, y: &[[f64; 2]]) -> bool {
        let slack = FLOOR_SLACK * self.att.scale;
        self.kinds.iter().zip(y).all(|(k, yi)| match *k {
            Kind::Floored { floor, .. } => yi[0].hypot(yi[1]) >= floor - slack,
            _ => true,
        })
    }

    /// Upper bound `phi(c) / (c . u)` on the force along u, N (module docs): with `cuts`, for
    /// the problem with those caps (a node of the branch and bound), else for the relaxation
    /// (and so for the exact problem). Infinite if `c . u <= 0`; the cap itself for `u = 0`.
    fn certificate(&self, c: &[f64], cuts: Option<&[Cut]>) -> f64 {
        if self.u.iter().all(|&x| x == 0.0) {
            return self.sigma_cap * self.att.scale;
        }
        let cu: f64 = c.iter().zip(self.u).map(|(a, b)| a * b).sum();
        if cu <= 0.0 || !cu.is_finite() {
            return f64::INFINITY;
        }
        let phi: f64 = self
            .kinds
            .iter()
            .enumerate()
            .map(|(i, k)| {
                let g = track::g_of(&self.att.t, c, i);
                match *k {
                    Kind::Disk { r } => r * g[0].hypot(g[1]),
                    Kind::Floored { r, .. } => match cuts {
                        Some(cuts) => cap_support(g, r, cuts[i]),
                        None => r * g[0].hypot(g[1]),
                    },
                    Kind::Stuck { mu, lo, r } => {
                        let gd = g[0] * mu.sin() - g[1] * mu.cos();
                        (lo * gd).max(r * gd)
                    }
                    Kind::Dead => 0.0,
                }
            })
            .sum();
        phi / cu
    }

    /// Solve with caps at `dirs`, then re-centre the caps on the forces found while that
    /// improves the reachable force (a re-centred cap contains the previous force, so the
    /// previous solution stays feasible and the force cannot drop); `dirs` ends at the last.
    fn solve_caps(&mut self, dirs: &mut [[f64; 2]]) {
        for _ in 0..=RECENTRE_STEPS {
            let before = self.best_rho();
            let cuts = self.caps(dirs);
            let Some((_, y, _)) = self.solve(&cuts, false) else {
                return;
            };
            if self.closed() {
                return;
            }
            for (d, yi) in dirs.iter_mut().zip(&y) {
                if let Some(v) = direction(*yi) {
                    *d = v;
                }
            }
            if self.best_rho() <= before + self.tol() {
                return;
            }
        }
    }

    /// The cuts of a node: each floored propeller with an interval `I` of width `w` gets the
    /// chord cut `d_mid . y >= l cos(w / 2)`, which every force of the annulus with its angle
    /// in `I` meets.
    fn node_cuts(&self, iv: &[Option<(f64, f64)>]) -> Vec<Cut> {
        let mut cuts = self.relaxed_cuts();
        for (i, k) in self.kinds.iter().enumerate() {
            if let (Kind::Floored { floor, .. }, Some((a, b))) = (*k, iv[i]) {
                cuts[i] = Cut {
                    d: track::angle_dir(0.5 * (a + b)),
                    b: floor * (0.5 * (b - a)).cos(),
                };
            }
        }
        cuts
    }

    /// Floored propellers below their floor in `y`, most violated first.
    fn violators(&self, y: &[[f64; 2]]) -> Vec<usize> {
        let slack = FLOOR_SLACK * self.att.scale;
        let mut v: Vec<(usize, f64)> = self
            .kinds
            .iter()
            .enumerate()
            .filter_map(|(i, k)| match *k {
                Kind::Floored { floor, .. } => {
                    let gap = floor - y[i][0].hypot(y[i][1]);
                    (gap > slack).then_some((i, gap))
                }
                _ => None,
            })
            .collect();
        v.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
        v.into_iter().map(|(i, _)| i).collect()
    }

    /// Branch and bound over the floored propellers' angles (module docs), from the relaxed
    /// solution `y` (the root).
    fn branch_and_bound(&mut self, y: Vec<[f64; 2]>) {
        let mut tree = Tree {
            open: vec![Node {
                iv: vec![None; self.kinds.len()],
                bound: self.hi,
                y,
            }],
            unproven: false,
        };
        while let Some(node) = tree.pop_best() {
            if node.bound - self.best_rho() <= self.tol() {
                tree.open.push(node);
                break;
            }
            if self.solves >= BNB_MAX_SOLVES {
                self.out_of_budget = true;
                tree.open.push(node);
                break;
            }
            match self.branching(&node) {
                Branching::On(j) => self.expand(&node, j, &mut tree),
                // Its solution was offered.
                Branching::FloorsMet => {}
                Branching::TooNarrow => {
                    self.bnb_hi = self.bnb_hi.max(node.bound).min(self.hi);
                    tree.unproven = true;
                }
            }
        }
        self.close(&tree);
    }

    /// What to do with a node: split the interval of its most violated floored propeller
    /// whose interval is still wider than [`MIN_WIDTH`].
    fn branching(&self, node: &Node) -> Branching {
        let viol = self.violators(&node.y);
        let wide = viol
            .iter()
            .find(|&&j| node.iv[j].is_none_or(|(a, b)| b - a > MIN_WIDTH));
        match wide {
            Some(&j) => Branching::On(j),
            None if viol.is_empty() => Branching::FloorsMet,
            None => Branching::TooNarrow,
        }
    }

    /// The angle intervals of propeller j in the children of `node`: at the root four quarter
    /// circles, centred on its force (or where it helps most), else the two halves.
    fn children(&self, node: &Node, j: usize) -> Vec<(f64, f64)> {
        match node.iv[j] {
            None => {
                let c = angle_of(direction(node.y[j]).unwrap_or_else(|| self.helpful(j)));
                (0..4)
                    .map(|q| {
                        let m = c + q as f64 * 0.5 * PI;
                        (m - 0.25 * PI, m + 0.25 * PI)
                    })
                    .collect()
            }
            Some((a, b)) => {
                let m = 0.5 * (a + b);
                vec![(a, m), (m, b)]
            }
        }
    }

    /// Solve the children of `node` split on propeller j, keep those whose bound can still
    /// beat the best reachable force, then look for a reachable force near the best child.
    fn expand(&mut self, node: &Node, j: usize, tree: &mut Tree) {
        let mut best_child: Option<(f64, Vec<[f64; 2]>)> = None;
        for iv_j in self.children(node, j) {
            let mut iv = node.iv.clone();
            iv[j] = Some(iv_j);
            let cuts = self.node_cuts(&iv);
            let Some((_, y, c)) = self.solve(&cuts, false) else {
                tree.unproven |= self.last_failed;
                continue;
            };
            let bound = self.certificate(&c, Some(&cuts)).min(node.bound);
            if bound - self.best_rho() > self.tol() {
                if best_child.as_ref().is_none_or(|b| bound > b.0) {
                    best_child = Some((bound, y.clone()));
                }
                tree.open.push(Node { iv, bound, y });
            }
        }
        if let Some((_, y)) = best_child {
            self.lower_bound_near(&y);
        }
    }

    /// Lower bound: caps at full floor where the forces `y` point, unless `y` is reachable
    /// already (then it was offered) or the budget is spent.
    fn lower_bound_near(&mut self, y: &[[f64; 2]]) {
        if !self.reachable(y) && self.solves < BNB_MAX_SOLVES {
            let mut dirs: Vec<[f64; 2]> = (0..self.kinds.len())
                .map(|i| direction(y[i]).unwrap_or_else(|| self.helpful(i)))
                .collect();
            self.solve_caps(&mut dirs);
        }
    }

    /// The bounds a finished (or interrupted) branch and bound proves: the exact problem is
    /// infeasible if every node was proven so; else nothing reachable beats the best open
    /// bound, the unresolved narrow nodes' bounds, or the best reachable force.
    fn close(&mut self, tree: &Tree) {
        let open = &tree.open;
        if open.is_empty() && !tree.unproven && !self.out_of_budget && self.best.is_none() {
            // The children of every node were infeasible: so is every part of the annulus.
            self.infeasible = true;
        }
        let open_hi = open
            .iter()
            .map(|nd| nd.bound)
            .fold(f64::NEG_INFINITY, f64::max);
        let proven = open_hi
            .max(self.best_rho())
            .max(if self.bnb_hi.is_finite() {
                self.bnb_hi
            } else {
                f64::NEG_INFINITY
            });
        self.bnb_hi = proven.min(self.hi);
    }

    /// Try to track `warm` to this direction (module `track`) and check the result like a
    /// solve: every force in its set and above its floor, `T y = rho u`, the multiplier signs,
    /// and the bounds. Returns the finished force when it passes.
    fn track(&mut self, warm: &Warm) -> Option<Force> {
        if warm.kinds.as_slice() != self.kinds || self.u.iter().all(|&x| x == 0.0) {
            return None;
        }
        if warm.age >= LOCAL_MAX_AGE {
            return None;
        }
        let w = track::track(&self.att.t, self.att.scale, warm, self.u)?;
        let feasible = w.rho.is_finite() && w.rho >= 0.0 && self.in_sets(&w.y);
        if !feasible || !track::signs_ok(&self.att.t, &w) || !self.on_the_ray(&w) {
            return None;
        }
        let bound = self
            .certificate(&w.c, None)
            .min(self.certificate(&warm.c_relaxed, None));
        let exact = bound - w.rho <= self.tol();
        if !exact && !warm.roles.contains(&Role::Floor) {
            // A convex structure that does not certify: the roles changed; solve instead.
            return None;
        }
        if !exact && distance(&w.u_cert, self.u) > LOCAL_MAX_TURN {
            // Too far from where the global search ran: run it again.
            return None;
        }
        Some(self.tracked(warm, w, bound, exact))
    }

    /// Whether every force is in its propeller's set (above its floor, on its stuck line),
    /// to [`FLOOR_SLACK`] max f_max.
    fn in_sets(&self, y: &[[f64; 2]]) -> bool {
        let tol = FLOOR_SLACK * self.att.scale;
        self.kinds.iter().zip(y).all(|(k, yi)| {
            let a = yi[0].hypot(yi[1]);
            match *k {
                Kind::Dead => a == 0.0,
                Kind::Disk { r } => a <= r + tol,
                Kind::Floored { floor, r } => a <= r + tol && a >= floor - tol,
                Kind::Stuck { mu, lo, r } => {
                    let d = track::angle_dir(mu);
                    let t = yi[0] * d[0] + yi[1] * d[1];
                    (yi[0] * d[1] - yi[1] * d[0]).abs() <= tol && t >= lo - tol && t <= r + tol
                }
            }
        })
    }

    /// Whether a tracked solution delivers its force along u: `T y = rho u` to
    /// [`FLOOR_SLACK`] max f_max in every row.
    fn on_the_ray(&self, w: &Warm) -> bool {
        let n = self.kinds.len();
        let t = &self.att.t;
        let residual = (0..self.u.len())
            .map(|r| {
                let ty: f64 = (0..n)
                    .map(|i| t[(r, i)] * w.y[i][0] + t[(r, n + i)] * w.y[i][1])
                    .sum();
                (ty - w.rho * self.u[r]).abs()
            })
            .fold(0.0, f64::max);
        residual <= FLOOR_SLACK * self.att.scale
    }

    /// The force of a tracked solution `w` that passed the checks, with its proven `bound`:
    /// `Exact` when the bound certifies it, else `Local` (from a certified solution) or
    /// `Bracketed`; and the start of the next call (a certified result restarts the count of
    /// calls tracked, a floor-binding one ages).
    fn tracked(&self, warm: &Warm, w: Warm, bound: f64, exact: bool) -> Force {
        let status = if exact {
            MarginStatus::Exact
        } else if warm.certified {
            MarginStatus::Local
        } else {
            MarginStatus::Bracketed
        };
        let dirs =
            w.y.iter()
                .map(|yi| direction(*yi).unwrap_or([1.0, 0.0]))
                .collect();
        let mut next = w.clone();
        next.age = if exact { 0 } else { warm.age + 1 };
        next.certified = exact || warm.certified;
        if exact {
            next.u_cert = self.u.to_vec();
        }
        Force {
            lo: Some(w.rho),
            hi: bound.max(w.rho),
            y: w.y,
            status,
            dirs,
            solves: 0,
            warm: Some(next),
        }
    }

    fn finish(self) -> Force {
        let tol = self.tol();
        let upper = self.hi.min(self.bnb_hi);
        match self.best {
            Some(best) => {
                let exact = upper - best.rho <= tol;
                let status = if exact {
                    MarginStatus::Exact
                } else {
                    MarginStatus::Bracketed
                };
                let roles = track::roles(
                    &self.att.t,
                    &self.att.block_norm,
                    self.kinds,
                    &best.y,
                    &best.c,
                );
                let warm = Warm {
                    kinds: self.kinds.to_vec(),
                    roles,
                    y: best.y.clone(),
                    c: best.c.clone(),
                    rho: best.rho,
                    c_relaxed: self.c_relaxed.clone().unwrap_or_else(|| best.c.clone()),
                    age: 0,
                    u_cert: self.u.to_vec(),
                    // Tracking an unproven solution never claims `Local`.
                    certified: exact,
                };
                Force {
                    lo: Some(best.rho),
                    hi: upper.max(best.rho),
                    y: best.y,
                    status,
                    dirs: best.dirs,
                    solves: self.solves,
                    warm: Some(warm),
                }
            }
            None => Force {
                lo: None,
                hi: if self.infeasible { 0.0 } else { upper },
                y: Vec::new(),
                status: if self.infeasible {
                    MarginStatus::Unreachable
                } else if self.solved {
                    // Solved, but no solution with every floor met was found.
                    MarginStatus::Bracketed
                } else {
                    MarginStatus::Failed
                },
                dirs: Vec::new(),
                solves: self.solves,
                warm: None,
            },
        }
    }
}

/// Angle th of a unit direction `(sin th, -cos th)` (eq 3).
fn angle_of(d: [f64; 2]) -> f64 {
    d[0].atan2(-d[1])
}

/// Support function of the cap `{|y| <= r, d . y >= b}` at g (`max g . y` over it): `r |g|`
/// when the disk's point along g is in the cap, else the better end of the chord.
fn cap_support(g: [f64; 2], r: f64, cut: Cut) -> f64 {
    let gn = g[0].hypot(g[1]);
    let b = cut.b;
    if b <= -r || gn == 0.0 {
        return r * gn;
    }
    let d = cut.d;
    if (g[0] * d[0] + g[1] * d[1]) >= b / r * gn {
        return r * gn;
    }
    let b = b.min(r);
    let h = (r * r - b * b).max(0.0).sqrt();
    let perp = [-d[1], d[0]];
    let e = |sgn: f64| [b * d[0] + sgn * h * perp[0], b * d[1] + sgn * h * perp[1]];
    let (e1, e2) = (e(1.0), e(-1.0));
    (g[0] * e1[0] + g[1] * e1[1]).max(g[0] * e2[0] + g[1] * e2[1])
}
