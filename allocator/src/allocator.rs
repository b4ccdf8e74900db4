//! The allocator: one object, two modes chosen per call.

use std::f64::consts::{FRAC_PI_2, PI};

use clarabel::solver::{DefaultSettings, IPSolver, SolverStatus};
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use smallvec::SmallVec;

use crate::command::{realise, Realised, DEAD_CAPACITY, DEGENERATE_TURN, SATURATION_TOL};
use crate::input::{check_demand, check_health, effectiveness_matrix};
use crate::kkt::Cut;
use crate::kkt::{self, Kind};
use crate::qp::{
    cone_offset, constraint_matrix, constraint_rhs, constraint_values, fallback_settings,
    hessian_csc, hessian_pattern, stage_settings, structure, QpProblem, QpSolver, SolverSlot,
    OBJECTIVE_SCALE,
};
use crate::settings::check_weights;
use crate::{wrap_angle, AllocError, Health, Mode, PerPropeller, Settings};

/// How an allocation was obtained.
#[derive(Clone, Debug, PartialEq)]
pub enum AllocStatus {
    /// `Qp`: optimal, proven by the optimality conditions without calling Clarabel: either the
    /// unconstrained minimiser is feasible, or an active-set solution satisfies every KKT
    /// condition (stationarity, feasibility, multiplier signs; relative tolerance 1e-9).
    Exact,
    /// `Qp`: Clarabel reached `Solved` (then polished to the exact KKT point when Clarabel's
    /// active set verifies, which pins the thrust split down beyond the solver tolerance).
    Solved,
    /// `Qp`: Clarabel did not reach `Solved`; the result is the pinv solution (dead propellers
    /// zeroed, stuck ones projected on their half-lines, rate-limited ones on their sectors)
    /// scaled down uniformly until every
    /// propeller is within its thrust limit. The string says why.
    Fallback(String),
    /// `Pinv`: eq (25)-(26), clipped.
    Pinv,
}

/// The outcome of one allocation.
#[derive(Clone, Debug, PartialEq)]
pub struct Allocation {
    /// How it was obtained.
    pub status: AllocStatus,
    /// Actual force `(f_iH, f_iV)` of each propeller, N, after clipping, through the health
    /// model (eq 3 with the faults of eq 10 and 12).
    pub y: PerPropeller<[f64; 2]>,
    /// Thrust commands, N, in [0, f_max].
    pub f_cmd: PerPropeller<f64>,
    /// Angle commands, rad, in (-pi, pi].
    pub mu_cmd: PerPropeller<f64>,
    /// Force actually achieved, `T y`, per axis (eq 4).
    pub achieved: PerPropeller<f64>,
    /// Weighted error `sqrt((T y - F)' W (T y - F))`.
    pub error: f64,
    /// A thrust limit binds: a command was clipped, or (`Qp`) a thrust cone is active.
    pub saturated: bool,
    /// Clarabel iterations (0 for `Exact`, `Pinv`).
    pub iterations: u32,
    /// Per propeller (`Qp` with a rate limit): its angle command moved by the full
    /// [`crate::Settings::max_turn`] (within 1e-9 rad), or was held at the previous angle
    /// because the rate is degenerate (below [`crate::DEGENERATE_TURN`]). All false in `Pinv`.
    pub turn_limited: PerPropeller<bool>,
}

/// Everything an [`Allocator`] remembers between calls, to save and restore it (FMU states).
/// With the same settings and effectiveness, restoring a memory and allocating replays the
/// same result: the rest of the allocator's state is derived from settings and data, and
/// Clarabel keeps no warm start.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AllocatorMemory {
    /// Actual force `(f_iH, f_iV)` of each propeller at the last call (smoothness term).
    pub y_prev: Vec<[f64; 2]>,
    /// Angle command of each propeller at the last call (kept when a propeller has no force).
    pub mu_prev: Vec<f64>,
}

/// Quantities that depend only on the weights and on which propellers are dead.
#[derive(Clone, Debug)]
struct Cache {
    dead: Vec<bool>,
    /// Per propeller the unit normal `n_i` of its turn penalty (None: no penalty).
    turn: Vec<Option<[f64; 2]>>,
    /// `T_a' W`, T with dead columns zeroed (2n x m).
    taw: DMatrix<f64>,
    /// `P_u^-1 T_a' W`: the unconstrained minimiser is `gain_f F + gain_prev y_prev`.
    gain_f: DMatrix<f64>,
    /// `lambda P_u^-1`.
    gain_prev: DMatrix<f64>,
    /// Unscaled Hessian `P_u = T_a' W T_a + (eps + lambda) I + w sum_i n_i n_i'` (the last on
    /// block i).
    p_u: DMatrix<f64>,
    /// Objective scale c.
    c: f64,
    /// Scaled Hessian values in pattern order.
    p_vals: Vec<f64>,
    version: u64,
}

/// Control allocator for `n` vectored propellers: pseudo-inverse (eq 25-26) or the Clarabel
/// second-order-cone programme of `docs/architecture.md` (Allocation).
#[derive(Clone)]
pub struct Allocator {
    settings: Settings,
    t: DMatrix<f64>,
    t_pinv: DMatrix<f64>,
    pattern: Vec<(usize, usize)>,
    scale: f64,
    y_prev: Vec<f64>,
    mu_prev: Vec<f64>,
    cache: Option<Cache>,
    next_version: u64,
    solver: SolverSlot,
    builds: u64,
    a_vals: Vec<f64>,
    b: Vec<f64>,
    q: Vec<f64>,
    /// The floor cuts of the current `Qp` call (see [`Allocator::allocate`]).
    cuts: Vec<Cut>,
}

impl std::fmt::Debug for Allocator {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Allocator")
            .field("settings", &self.settings)
            .field("effectiveness", &self.t)
            .field("solver_built", &self.solver.0.is_some())
            .finish_non_exhaustive()
    }
}

impl Allocator {
    /// Set up an allocator.
    ///
    /// `effectiveness` is T (eq 4): `n_axes` rows of `2 n_propellers` entries, columns in the
    /// order `[H_1..H_n, V_1..V_n]`, so that the direct force is `T f_HV`.
    pub fn new(effectiveness: &[Vec<f64>], settings: Settings) -> Result<Self, AllocError> {
        let n = settings.n_propellers;
        let t = effectiveness_matrix(effectiveness, settings.n_axes, n)?;
        // SVD pseudo-inverse: defined for any T, also rank-deficient ones (eq 25).
        let t_pinv = t
            .clone()
            .pseudo_inverse(1e-12)
            .map_err(|e| AllocError::Solver(format!("pseudo-inverse: {e}")))?;
        let pattern = hessian_pattern(&t, settings.turn_weight > 0.0);
        let scale = settings.f_max.iter().cloned().fold(0.0, f64::max);
        Ok(Self {
            settings,
            t,
            t_pinv,
            pattern,
            scale,
            y_prev: vec![0.0; 2 * n],
            mu_prev: vec![0.0; n],
            cache: None,
            next_version: 0,
            solver: SolverSlot::default(),
            builds: 0,
            a_vals: Vec::new(),
            cuts: Vec::new(),
            b: Vec::new(),
            q: vec![0.0; 2 * n],
        })
    }

    /// How many times this allocator has built a Clarabel solver: once at the first solver
    /// call, then only when the set of stuck propellers or of floor cuts changes (or after a
    /// clone).
    pub fn solver_builds(&self) -> u64 {
        self.builds
    }

    /// The tuned Clarabel settings this allocator's solver uses: the screening solve (tolerance
    /// [`crate::SCREENING_TOLERANCE`]) and the accurate one (the configured tolerance). For
    /// benchmarks that time Clarabel alone on [`Allocator::qp_problem`].
    pub fn clarabel_settings(&self) -> (DefaultSettings<f64>, DefaultSettings<f64>) {
        stage_settings(&self.settings)
    }

    /// The settings in force.
    pub fn settings(&self) -> &Settings {
        &self.settings
    }

    /// Change the axis weights W between calls (same rules as [`crate::SettingsBuilder::weights`]).
    pub fn set_weights(&mut self, w: &[f64]) -> Result<(), AllocError> {
        check_weights(w, self.settings.n_axes)?;
        self.settings.weights = w.to_vec();
        self.cache = None;
        Ok(())
    }

    /// What this allocator remembers between calls.
    pub fn memory(&self) -> AllocatorMemory {
        let mut m = AllocatorMemory {
            y_prev: Vec::new(),
            mu_prev: Vec::new(),
        };
        self.memory_into(&mut m);
        m
    }

    /// [`Allocator::memory`] into `out`, reusing its storage (no allocation once `out` has
    /// held a memory of this allocator): for a caller that snapshots every call.
    pub fn memory_into(&self, out: &mut AllocatorMemory) {
        let n = self.settings.n_propellers;
        out.y_prev.clear();
        out.y_prev
            .extend((0..n).map(|i| [self.y_prev[i], self.y_prev[n + i]]));
        out.mu_prev.clone_from(&self.mu_prev);
    }

    /// Restore a memory taken from an allocator with the same number of propellers; refuses
    /// (and changes nothing) if the lengths differ or a number is not finite.
    pub fn restore_memory(&mut self, memory: &AllocatorMemory) -> Result<(), AllocError> {
        let n = self.settings.n_propellers;
        let bad = |field, reason| Err(AllocError::Memory { field, reason });
        if memory.y_prev.len() != n {
            return bad("y_prev", "one entry per propeller expected");
        }
        if memory.mu_prev.len() != n {
            return bad("mu_prev", "one entry per propeller expected");
        }
        if !memory.y_prev.iter().flatten().all(|v| v.is_finite()) {
            return bad("y_prev", "forces must be finite");
        }
        if !memory.mu_prev.iter().all(|v| v.is_finite()) {
            return bad("mu_prev", "angles must be finite");
        }
        for (i, p) in memory.y_prev.iter().enumerate() {
            self.y_prev[i] = p[0];
            self.y_prev[n + i] = p[1];
        }
        self.mu_prev.copy_from_slice(&memory.mu_prev);
        Ok(())
    }

    /// Forget the previous forces (the smoothness term pulls towards zero force again) and the
    /// previous angle commands (a propeller without force is commanded to angle 0 again).
    pub fn reset(&mut self) {
        self.y_prev.iter_mut().for_each(|v| *v = 0.0);
        self.mu_prev.iter_mut().for_each(|v| *v = 0.0);
    }

    /// Allocate the demanded force `demand` (one entry per axis, the controller's F_des of
    /// eq 24) over the propellers whose known health is `health`.
    ///
    /// In `Qp`, a live, free propeller with a known positive thrust offset cannot produce less
    /// than its floor `(1 - e) df`; it gets a floor cut `d . y >= floor`, d the direction of its
    /// previous angle command plus its angle offset: the convex part of what it can reach next
    /// to where it points. So it never reverses from one call to the next (a reversal would
    /// reverse its floor force too, and a small demand changing sign would drive a relay at
    /// the call rate), and every force the programme gives it is reachable.
    ///
    /// With a rate limit (`max_turn < pi`, [`crate::SettingsBuilder::max_turn`]), a live, free
    /// propeller's force must also lie in the sector of half-angle `delta = min(max_turn,
    /// pi/2)` around that direction: two more cuts through the origin, one per edge (one for
    /// delta = pi/2: for `pi/2 < max_turn < pi` the reachable sector is not convex, and the
    /// half-disk is its largest convex subset containing the previous direction). Its angle
    /// command is then clamped to `mu_prev +- max_turn`. Below [`crate::DEGENERATE_TURN`] the
    /// propeller is held on the half-line of its previous angle, like a stuck one. `Pinv` has
    /// no rate limit.
    pub fn allocate(
        &mut self,
        mode: Mode,
        demand: &[f64],
        health: &[Health],
    ) -> Result<Allocation, AllocError> {
        self.check_input(demand, health)?;
        let out = match mode {
            Mode::Pinv => QpOutcome {
                y: self.pinv_forces(demand),
                status: AllocStatus::Pinv,
                iterations: 0,
                active: false,
            },
            Mode::Qp => self.qp_forces(demand, health)?,
        };
        let max_turn = self.settings.max_turn;
        let limit = (mode == Mode::Qp && max_turn < PI).then_some(max_turn);
        let preferred = limit.and_then(|_| self.unconstrained(demand, health));
        let r = realise(
            &out.y,
            health,
            &self.settings.f_max,
            &self.mu_prev,
            limit,
            preferred.as_deref(),
        );
        self.finish(r, demand, out)
    }

    /// The unconstrained `Qp` minimiser `gain_f F` with dead propellers zeroed (the cache is
    /// the current call's): where a rate-limited propeller given no force turns to.
    fn unconstrained(&self, demand: &[f64], health: &[Health]) -> Option<Vec<f64>> {
        let cache = self.cache.as_ref()?;
        let mut y = vec![0.0; 2 * self.settings.n_propellers];
        mat_vec(&cache.gain_f, demand, &mut y);
        zero_dead(&mut y, &self.dead_mask(health));
        Some(y)
    }

    /// The `Qp` problem for this demand and health in Clarabel's data format, exactly as the
    /// allocator hands it to its solver; for benchmarks (a fresh solve with default settings)
    /// and for independent checks.
    pub fn qp_problem(
        &mut self,
        demand: &[f64],
        health: &[Health],
    ) -> Result<QpProblem, AllocError> {
        self.check_input(demand, health)?;
        let call = self.qp_call(demand, health)?;
        self.cuts = call.cuts;
        self.fill_qp_data(demand, &call.health);
        Ok(self.problem(&call.health))
    }

    /// The cuts of a `Qp` call (see [`Allocator::allocate`]), propeller by propeller, on the
    /// live, free propellers of `health` (the call's health, degenerate rates already held):
    /// - the floor cut: a propeller whose thrust cannot go below `floor = (1 - e) df > 0` (a
    ///   known positive offset) must keep its force on the side of the direction it pointed at
    ///   the previous call, `d . y >= floor` with d at angle `b = mu_prev + dmu`. Floors below
    ///   `CUT_MIN_FLOOR f_max` are ignored;
    /// - the sector edges (rate limit `max_turn < pi`): half-angle `delta = min(max_turn,
    ///   pi/2)` around b, `n1 . y >= 0` and `n2 . y >= 0` with n1, n2 the inward normals of the
    ///   edges at `b - delta` and `b + delta`; for delta = pi/2 they are the same half-plane
    ///   `d . y >= 0`, one cut, implied by a floor cut. Edges that the floor cut and the disk
    ///   already imply (`floor >= r cos delta`) are left out.
    fn call_cuts(&self, health: &[Health], dead: &[bool], capacity: &[f64]) -> Vec<Cut> {
        let max_turn = self.settings.max_turn;
        let delta = max_turn.min(FRAC_PI_2);
        let mut cuts = Vec::new();
        for (i, h) in health.iter().enumerate() {
            if dead[i] || h.stuck.is_some() {
                continue;
            }
            let b = self.mu_prev[i] + h.dmu;
            let (sin, cos) = b.sin_cos();
            let floor = (1.0 - h.e) * h.df;
            let floored = floor > CUT_MIN_FLOOR * self.settings.f_max[i];
            if floored {
                cuts.push(Cut {
                    i,
                    d: [sin, -cos],
                    floor,
                });
            }
            if max_turn >= PI {
                continue;
            }
            if delta >= FRAC_PI_2 {
                if !floored {
                    cuts.push(Cut {
                        i,
                        d: [sin, -cos],
                        floor: 0.0,
                    });
                }
            } else if !(floored && floor >= capacity[i] * delta.cos()) {
                // n1 = (cos, sin)(b - delta), n2 = -(cos, sin)(b + delta): both have dot
                // product sin(delta) > 0 with d = (sin b, -cos b).
                let (s1, c1) = (b - delta).sin_cos();
                let (s2, c2) = (b + delta).sin_cos();
                cuts.push(Cut {
                    i,
                    d: [c1, s1],
                    floor: 0.0,
                });
                cuts.push(Cut {
                    i,
                    d: [-c2, -s2],
                    floor: 0.0,
                });
            }
        }
        cuts
    }

    /// The call's health: a live, free propeller with a degenerate rate limit (`max_turn` below
    /// [`DEGENERATE_TURN`]) is held at its previous actual angle `mu_prev + dmu`, like a stuck
    /// one.
    fn call_health(&self, health: &[Health], dead: &[bool]) -> Vec<Health> {
        let held = self.settings.max_turn < DEGENERATE_TURN;
        health
            .iter()
            .enumerate()
            .map(|(i, h)| {
                let mut h = *h;
                if held && !dead[i] && h.stuck.is_none() {
                    h.stuck = Some(self.mu_prev[i] + h.dmu);
                }
                h
            })
            .collect()
    }

    /// The unit normal `n_i = (cos b, sin b)`, b = `mu_prev + dmu`, of each live, free
    /// propeller's turn penalty `w/2 (n_i . y_i)^2` (`None` everywhere when the weight is 0).
    fn turn_normals(&self, health: &[Health], dead: &[bool]) -> Vec<Option<[f64; 2]>> {
        let on = self.settings.turn_weight > 0.0;
        health
            .iter()
            .enumerate()
            .map(|(i, h)| {
                (on && !dead[i] && h.stuck.is_none()).then(|| {
                    let (sin, cos) = (self.mu_prev[i] + h.dmu).sin_cos();
                    [cos, sin]
                })
            })
            .collect()
    }

    fn check_input(&self, demand: &[f64], health: &[Health]) -> Result<(), AllocError> {
        check_demand(demand, self.settings.n_axes)?;
        check_health(health, self.settings.n_propellers)
    }

    /// Eq (25): `f_HV = pinv(T) F`, on the whole T (health is ignored here, as in the paper).
    fn pinv_forces(&self, demand: &[f64]) -> Vec<f64> {
        let mut y = vec![0.0; self.t_pinv.nrows()];
        mat_vec(&self.t_pinv, demand, &mut y);
        y
    }

    fn dead_mask(&self, health: &[Health]) -> Vec<bool> {
        health
            .iter()
            .zip(&self.settings.f_max)
            .map(|(h, &fm)| h.capacity(fm) <= DEAD_CAPACITY * fm)
            .collect()
    }

    /// Recompute the weight-, dead-set- and turn-penalty-dependent quantities when they
    /// changed.
    fn ensure_cache(&mut self, dead: &[bool], turn: &[Option<[f64; 2]>]) -> Result<(), AllocError> {
        if self
            .cache
            .as_ref()
            .is_some_and(|c| c.dead == dead && c.turn == turn)
        {
            return Ok(());
        }
        let n = self.settings.n_propellers;
        let nv = 2 * n;
        let mut ta = self.t.clone();
        for (i, &d) in dead.iter().enumerate() {
            if d {
                ta.column_mut(i).fill(0.0);
                ta.column_mut(n + i).fill(0.0);
            }
        }
        let w = DMatrix::from_diagonal(&DVector::from_column_slice(&self.settings.weights));
        let taw = ta.transpose() * w;
        let mut p = &taw * &ta;
        let reg = self.settings.effort + self.settings.smoothness;
        for j in 0..nv {
            p[(j, j)] += reg;
        }
        let w_turn = self.settings.turn_weight;
        for (i, nrm) in turn.iter().enumerate() {
            if let Some([a, b]) = *nrm {
                p[(i, i)] += w_turn * a * a;
                p[(n + i, n + i)] += w_turn * b * b;
                p[(i, n + i)] += w_turn * a * b;
                p[(n + i, i)] += w_turn * a * b;
            }
        }
        let chol = p
            .clone()
            .cholesky()
            .ok_or_else(|| AllocError::Solver("Hessian not positive definite".into()))?;
        let gain_f = chol.solve(&taw);
        let gain_prev = chol.inverse() * self.settings.smoothness;
        let pmax = (0..nv).map(|j| p[(j, j)]).fold(0.0, f64::max);
        let c = OBJECTIVE_SCALE / (self.scale * self.scale * pmax);
        let cs2 = c * self.scale * self.scale;
        let p_vals: Vec<f64> = self.pattern.iter().map(|&(j, k)| cs2 * p[(j, k)]).collect();
        self.cache = Some(Cache {
            dead: dead.to_vec(),
            turn: turn.to_vec(),
            taw,
            p_u: p,
            gain_f,
            gain_prev,
            c,
            p_vals,
            version: self.next_version,
        });
        self.next_version += 1;
        Ok(())
    }

    /// `y_prev` with dead propellers zeroed (they are decoupled from the objective).
    fn masked_prev(&self, dead: &[bool]) -> SmallVec<[f64; 16]> {
        let n = self.settings.n_propellers;
        (0..2 * n)
            .map(|j| if dead[j % n] { 0.0 } else { self.y_prev[j] })
            .collect()
    }

    /// Fill q, A values and b for this call (cache must be current).
    fn fill_qp_data(&mut self, demand: &[f64], health: &[Health]) {
        let Some(cache) = &self.cache else { return };
        let f = DVector::from_column_slice(demand);
        let mut lin = &cache.taw * f;
        if self.settings.smoothness > 0.0 {
            lin += DVector::from_column_slice(&self.masked_prev(&cache.dead))
                * self.settings.smoothness;
        }
        let cs = cache.c * self.scale;
        self.q.clear();
        self.q.extend(lin.iter().map(|v| -cs * v));
        constraint_values(health, &self.cuts, &mut self.a_vals);
        constraint_rhs(
            health,
            &self.cuts,
            &self.settings.f_max,
            &cache.dead,
            self.scale,
            &mut self.b,
        );
    }

    /// The problem assembled from the data filled by `fill_qp_data`.
    fn problem(&self, health: &[Health]) -> QpProblem {
        let nv = 2 * self.settings.n_propellers;
        let p_vals = self.cache.as_ref().map_or(&[][..], |c| &c.p_vals[..]);
        let (a, cones) = constraint_matrix(health, &self.cuts);
        QpProblem {
            P: hessian_csc(nv, &self.pattern, p_vals),
            q: self.q.clone(),
            A: a,
            b: self.b.clone(),
            cones,
            force_scale: self.scale,
        }
    }

    /// The `Qp` forces: the proven shortcuts first, then the reused Clarabel solver.
    fn qp_forces(&mut self, demand: &[f64], health: &[Health]) -> Result<QpOutcome, AllocError> {
        let call = self.qp_call(demand, health)?;
        if let Some(done) = self.shortcuts(&call, demand) {
            return Ok(done);
        }
        self.clarabel_forces(&call, demand)
    }

    /// What every stage of one `Qp` call needs.
    fn qp_call(&mut self, demand: &[f64], health: &[Health]) -> Result<QpCall, AllocError> {
        let n = self.settings.n_propellers;
        let dead = self.dead_mask(health);
        let health = self.call_health(health, &dead);
        let turn = self.turn_normals(&health, &dead);
        self.ensure_cache(&dead, &turn)?;
        let Some(cache) = &self.cache else {
            return Err(AllocError::Solver("internal: cache missing".into()));
        };
        let capacity: Vec<f64> = health
            .iter()
            .zip(&self.settings.f_max)
            .map(|(h, &fm)| h.capacity(fm))
            .collect();
        let kinds: Vec<Kind> = (0..n)
            .map(|i| match (dead[i], health[i].stuck) {
                (true, _) => Kind::Dead,
                (false, Some(mu)) => Kind::ray(
                    health[i].floor(self.settings.f_max[i]),
                    capacity[i],
                    [mu.sin(), -mu.cos()],
                ),
                (false, None) => Kind::Disk { r: capacity[i] },
            })
            .collect();
        // Unscaled linear term q_u = -(T_a' W F + lambda y_prev), in the operations of
        // `-(&taw * F + prev * lambda)` on nalgebra vectors.
        let mut q_u = vec![0.0; 2 * n];
        mat_vec(&cache.taw, demand, &mut q_u);
        if self.settings.smoothness > 0.0 {
            let prev = self.masked_prev(&dead);
            let lambda = self.settings.smoothness;
            q_u.iter_mut()
                .zip(&prev)
                .for_each(|(v, p)| *v += p * lambda);
        }
        q_u.iter_mut().for_each(|v| *v = -*v);
        let cuts = self.call_cuts(&health, &dead, &capacity);
        Ok(QpCall {
            alive_stuck: (0..n).any(|i| health[i].stuck.is_some() && !dead[i]),
            q_u,
            dead,
            capacity,
            kinds,
            cuts,
            health,
        })
    }

    /// The proven shortcuts: the unconstrained minimiser when it is feasible (convex problem:
    /// then it is the constrained optimum), else an active-set solution guessed from the
    /// constraints it violates and verified through the KKT conditions.
    fn shortcuts(&self, call: &QpCall, demand: &[f64]) -> Option<QpOutcome> {
        if !self.settings.shortcut {
            return None;
        }
        let cache = self.cache.as_ref()?;
        let n = self.settings.n_propellers;
        let mut y = vec![0.0; 2 * n];
        mat_vec(&cache.gain_f, demand, &mut y);
        if self.settings.smoothness > 0.0 {
            let prev = self.masked_prev(&call.dead);
            let mut pull: SmallVec<[f64; 16]> = SmallVec::from_elem(0.0, 2 * n);
            mat_vec(&cache.gain_prev, &prev, &mut pull);
            y.iter_mut().zip(pull.iter()).for_each(|(v, p)| *v += p);
        }
        zero_dead(&mut y, &call.dead);
        let within = (0..n).all(|i| call.dead[i] || y[i].hypot(y[n + i]) <= call.capacity[i]);
        if !call.alive_stuck && within && cuts_hold(&call.cuts, &y) {
            return Some(QpOutcome::exact(y, false));
        }
        let y = call.kkt_point(&cache.p_u, &y, (GUESS_UPPER, 0.0), &vec![0.0; n])?;
        let active = upper_active(&call.kinds, &y, SATURATION_TOL) || floor_active(&call.cuts, &y);
        Some(QpOutcome::exact(y, active))
    }

    /// The reused Clarabel solver (built when the constraint structure changes), in up to three
    /// stages, each polished to the exact KKT point; the fallback if none converges.
    fn clarabel_forces(&mut self, call: &QpCall, demand: &[f64]) -> Result<QpOutcome, AllocError> {
        let health = &call.health[..];
        self.cuts = call.cuts.clone();
        self.fill_qp_data(demand, health);
        let shape = structure(health, &call.cuts);
        if let Err(why) = self.load_solver(health, shape) {
            return Ok(self.fallback(demand, call, &why));
        }
        let (mut result, mut iterations, mut status) = self.solve_tuned(call)?;
        if result.is_none() {
            // Stage 3 (rare): the tuned solver did not converge. A fresh solver with Clarabel's
            // defaults (equilibration, iterative refinement) on the same problem, then the
            // polish. Rare: seen once in several thousand random faulty demands (a dead
            // propeller, two stuck with small capacities), which this solves in 4 iterations.
            let (fresh, more, last) = self.solve_fresh(call, health);
            (result, status) = (fresh, last.unwrap_or(status));
            iterations += more;
        }
        let Some(y) = result else {
            let why = format!("clarabel status {status:?} after {iterations} iterations");
            let mut out = self.fallback(demand, call, &why);
            out.iterations = iterations;
            return Ok(out);
        };
        let active = upper_active(&call.kinds, &y, SATURATION_TOL) || floor_active(&call.cuts, &y);
        Ok(QpOutcome {
            y,
            status: AllocStatus::Solved,
            iterations,
            active,
        })
    }

    /// Makes the solver current for this call's data: rebuilt when the constraint structure
    /// changed (or it refuses an update), else updated in place.
    fn load_solver(&mut self, health: &[Health], shape: Vec<u8>) -> Result<(), String> {
        let version = self.cache.as_ref().map_or(0, |c| c.version);
        let reuse = self.solver.0.as_ref().is_some_and(|s| s.structure == shape);
        if reuse {
            let p_vals = self.cache.as_ref().map_or(&[][..], |c| &c.p_vals[..]);
            let Some(qs) = self.solver.0.as_mut() else {
                return Err("internal: solver missing".into());
            };
            let updated = (if qs.p_version != version {
                qs.solver.update_P(&p_vals.to_vec())
            } else {
                Ok(())
            })
            .and_then(|_| qs.solver.update_q(&self.q))
            .and_then(|_| qs.solver.update_A(&self.a_vals))
            .and_then(|_| qs.solver.update_b(&self.b));
            qs.p_version = version;
            return updated.map_err(|e| {
                self.solver.0 = None;
                format!("clarabel data update refused: {e}")
            });
        }
        self.solver.0 = None;
        let problem = self.problem(health);
        let built =
            QpSolver::new(&problem, shape, version, &self.settings).map_err(|e| e.to_string())?;
        self.solver.0 = Some(built);
        self.builds += 1;
        Ok(())
    }

    /// Stage 1, screening: a loose tolerance is enough to identify the active set, and the
    /// polish then makes the answer exact. Stage 2 (rare): if that does not verify, solve again
    /// at the configured tolerance. Returns the polished forces (if Clarabel solved), the
    /// iterations and the last status.
    fn solve_tuned(&mut self, call: &QpCall) -> Result<Solved, AllocError> {
        let Some(qs) = self.solver.0.as_mut() else {
            return Err(AllocError::Solver("internal: solver missing".into()));
        };
        let offset = cone_offset(&qs.structure);
        let two_stage = qs.screening.tol_gap_abs > qs.accurate.tol_gap_abs;
        qs.solver.solve();
        let mut iterations = qs.solver.solution.iterations;
        let mut status = qs.solver.solution.status;
        let mut raw = (status == SolverStatus::Solved)
            .then(|| (qs.solver.solution.x.clone(), qs.solver.solution.z.clone()));
        let mut result = raw.take().map(|(x, z)| self.polish(call, &x, &z, offset));
        if two_stage && !result.as_ref().is_some_and(|r| r.1) {
            let Some(qs) = self.solver.0.as_mut() else {
                return Err(AllocError::Solver("internal: solver missing".into()));
            };
            if qs.solver.update_settings(qs.accurate.clone()).is_ok() {
                qs.solver.solve();
                iterations += qs.solver.solution.iterations;
                status = qs.solver.solution.status;
                raw = (status == SolverStatus::Solved)
                    .then(|| (qs.solver.solution.x.clone(), qs.solver.solution.z.clone()));
                // Back to screening for the next call; the same settings were accepted at
                // setup, so this cannot be refused.
                let _ = qs.solver.update_settings(qs.screening.clone());
                if let Some((x, z)) = raw {
                    result = Some(self.polish(call, &x, &z, offset));
                }
            }
        }
        Ok((result.map(|r| r.0), iterations, status))
    }

    /// Stage 3: a fresh solver with Clarabel's default settings on the same problem.
    fn solve_fresh(
        &self,
        call: &QpCall,
        health: &[Health],
    ) -> (Option<Vec<f64>>, u32, Option<SolverStatus>) {
        let problem = self.problem(health);
        let Ok(mut fresh) = problem.solver(fallback_settings(self.settings.max_iter)) else {
            return (None, 0, None);
        };
        fresh.solve();
        let status = fresh.solution.status;
        let offset = cone_offset(&structure(health, &call.cuts));
        let y = (status == SolverStatus::Solved).then(|| {
            self.polish(call, &fresh.solution.x, &fresh.solution.z, offset)
                .0
        });
        (y, fresh.solution.iterations, Some(status))
    }

    /// Clarabel's solution (primal `x`, cone duals `z`) polished: its active set solved exactly
    /// and verified through the KKT conditions, which pins down the directions where the
    /// objective is nearly flat (only eps penalises them), which an interior-point tolerance
    /// does not. Returns the forces and whether the polish verified.
    fn polish(&self, call: &QpCall, x: &[f64], z: &[f64], offset: usize) -> (Vec<f64>, bool) {
        let n = self.settings.n_propellers;
        let scale = self.scale;
        let mut y: Vec<f64> = x.iter().map(|v| v * scale).collect();
        zero_dead(&mut y, &call.dead);
        let Some(cache) = self.cache.as_ref() else {
            return (y, false);
        };
        let guess = (POLISH_ACTIVE_TOL, POLISH_ACTIVE_TOL);
        // Cone duals give the multipliers: stationarity of the scaled problem puts
        // (z_1, z_2) of cone i equal to the scaled gradient c s grad_i = c s nu_i |y_i|
        // in norm, so nu_i = |(z_1, z_2)| / (c s |y_i|): Newton starts next to its root.
        let nu0: Vec<f64> = (0..n)
            .map(|i| {
                let base = offset + 3 * i;
                let norm = y[i].hypot(y[n + i]);
                if norm > 0.0 {
                    z[base + 1].hypot(z[base + 2]) / (cache.c * scale * norm)
                } else {
                    0.0
                }
            })
            .collect();
        match call.kkt_point(&cache.p_u, &y, guess, &nu0) {
            Some(p) => (p, true),
            None => (y, false),
        }
    }

    /// Feasible, direction-preserving fallback: pinv forces, dead propellers zeroed, stuck (or
    /// held) ones projected on their half-lines, rate-limited ones on their sectors, then all scaled by the largest alpha in (0, 1] that puts
    /// every propeller within its capacity. Without dead or stuck propellers the achieved force
    /// is alpha F (for F in the range of T): the direction of the demand is kept.
    fn fallback(&self, demand: &[f64], call: &QpCall, why: &str) -> QpOutcome {
        let (dead, capacity, health) = (&call.dead, &call.capacity, &call.health);
        let n = self.settings.n_propellers;
        let mut y = self.pinv_forces(demand);
        zero_dead(&mut y, dead);
        let mut alpha: f64 = 1.0;
        for i in 0..n {
            if let Some(mu) = health[i].stuck {
                let (sin, cos) = mu.sin_cos();
                let t = (y[i] * sin - y[n + i] * cos).max(0.0);
                y[i] = t * sin;
                y[n + i] = -t * cos;
            } else if !dead[i] {
                self.project_on_sector(&mut y, i, &health[i]);
            }
            let norm = y[i].hypot(y[n + i]);
            if !dead[i] && norm > capacity[i] {
                alpha = alpha.min(capacity[i] / norm);
            }
        }
        y.iter_mut().for_each(|v| *v *= alpha);
        QpOutcome {
            y,
            status: AllocStatus::Fallback(format!("{why}; pinv scaled by {alpha:.6}")),
            iterations: 0,
            active: alpha < 1.0,
        }
    }

    /// Project propeller i's force (in `y`, column order of T) on its rate-limit sector: the
    /// forces within `delta = min(max_turn, pi/2)` of the direction `mu_prev + dmu`. Outside,
    /// the closest point is on the nearer edge ray (the origin if it points away from both).
    /// The fallback's later uniform scaling keeps it in the sector, a cone.
    fn project_on_sector(&self, y: &mut [f64], i: usize, h: &Health) {
        let max_turn = self.settings.max_turn;
        if max_turn >= PI {
            return;
        }
        let n = self.settings.n_propellers;
        let delta = max_turn.min(FRAC_PI_2);
        let b = self.mu_prev[i] + h.dmu;
        let off = wrap_angle(y[i].atan2(-y[n + i]) - b);
        if off.abs() <= delta {
            return;
        }
        let (sin, cos) = (b + delta.copysign(off)).sin_cos();
        let t = (y[i] * sin - y[n + i] * cos).max(0.0);
        y[i] = t * sin;
        y[n + i] = -t * cos;
    }

    /// Achieved force, error, finiteness check, memory for the next call.
    fn finish(
        &mut self,
        r: Realised,
        demand: &[f64],
        out: QpOutcome,
    ) -> Result<Allocation, AllocError> {
        let QpOutcome {
            status,
            iterations,
            active,
            ..
        } = out;
        let n = self.settings.n_propellers;
        let achieved: PerPropeller<f64> = (0..self.settings.n_axes)
            .map(|a| {
                (0..n)
                    .map(|i| self.t[(a, i)] * r.y[i][0] + self.t[(a, n + i)] * r.y[i][1])
                    .sum()
            })
            .collect();
        let error = achieved
            .iter()
            .zip(demand)
            .zip(&self.settings.weights)
            .map(|((a, f), w)| w * (a - f) * (a - f))
            .sum::<f64>()
            .sqrt();
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        if !r.y.iter().all(|p| finite(p)) {
            return Err(AllocError::NonFinite("propeller force"));
        }
        if !finite(&r.f_cmd) || !finite(&r.mu_cmd) {
            return Err(AllocError::NonFinite("command"));
        }
        if !finite(&achieved) || !error.is_finite() {
            return Err(AllocError::NonFinite("achieved force"));
        }
        for (i, p) in r.y.iter().enumerate() {
            self.y_prev[i] = p[0];
            self.y_prev[n + i] = p[1];
        }
        self.mu_prev.copy_from_slice(&r.mu_cmd);
        Ok(Allocation {
            status,
            saturated: r.clipped || active,
            y: r.y,
            f_cmd: r.f_cmd,
            mu_cmd: r.mu_cmd,
            achieved,
            error,
            iterations,
            turn_limited: r.turn_limited,
        })
    }
}

/// The shortcut guesses a thrust limit active when the unconstrained minimiser uses more than
/// 1 - GUESS_UPPER of it (0.1: measured over 2000 random faulty demands, 0 to 0.5 change the
/// mean time by under 5%): when some propellers saturate, the others take up their load and
/// usually saturate too. A wrong guess is corrected by the active-set loop (and every answer is
/// verified), so this only affects speed.
const GUESS_UPPER: f64 = 0.1;

/// A Clarabel solution within this fraction of a thrust limit is taken as on it, for the
/// polishing guess (the guess is verified, so a wrong one only costs time). The screening
/// solve stops up to about 1e-3 inside the boundary; 1e-2 (measured: 20% fewer instructions
/// per call than 1e-4 over 300 random faulty demands, no gain beyond) catches those points.
const POLISH_ACTIVE_TOL: f64 = 1e-2;

/// Floors below this fraction of f_max get no cut: the relay they could drive (a force of the
/// floor's size reversing every call) is negligible, and cutting them would only restrict the
/// optimum and add solver rebuilds as an estimated offset wanders around zero.
pub const CUT_MIN_FLOOR: f64 = 1e-3;

/// The forces of one allocation (column order of T), how they were found, the Clarabel
/// iterations, and whether a thrust limit is active.
#[derive(Debug)]
struct QpOutcome {
    y: Vec<f64>,
    status: AllocStatus,
    iterations: u32,
    active: bool,
}

impl QpOutcome {
    fn exact(y: Vec<f64>, active: bool) -> Self {
        Self {
            y,
            status: AllocStatus::Exact,
            iterations: 0,
            active,
        }
    }
}

/// What the stages of one `Qp` call share.
#[derive(Debug)]
struct QpCall {
    /// Propellers with no capacity.
    dead: Vec<bool>,
    /// Largest actual thrust of each propeller, N.
    capacity: Vec<f64>,
    /// The constraint of each propeller.
    kinds: Vec<Kind>,
    /// The floor cuts.
    cuts: Vec<Cut>,
    /// Unscaled linear term `-(T_a' W F + lambda y_prev)`.
    q_u: Vec<f64>,
    /// Some live propeller is stuck or held (the unconstrained minimiser cannot be feasible).
    alive_stuck: bool,
    /// The call's health: the caller's, with the propellers a degenerate rate limit holds
    /// marked stuck at their previous actual angle.
    health: Vec<Health>,
}

impl QpCall {
    /// The optimum of this call's problem by the active-set method on the KKT conditions
    /// (`kkt::solve_cut`, verified), started from the forces `start` with the thrust limits
    /// guessed active by `guess` (upper, lower: fractions of a limit) and the cone multipliers
    /// `nu0`; `None` when it does not verify. `p_u` is the unscaled Hessian.
    fn kkt_point(
        &self,
        p_u: &DMatrix<f64>,
        start: &[f64],
        guess: (f64, f64),
        nu0: &[f64],
    ) -> Option<Vec<f64>> {
        kkt::solve_cut(p_u, &self.q_u, &self.kinds, &self.cuts, start, guess, nu0)
    }
}

/// Polished forces if Clarabel solved, iterations, last status.
type Solved = (Option<Vec<f64>>, u32, SolverStatus);

/// Whether every floor cut holds at `y`.
fn cuts_hold(cuts: &[Cut], y: &[f64]) -> bool {
    let n = y.len() / 2;
    cuts.iter()
        .all(|c| c.d[0] * y[c.i] + c.d[1] * y[n + c.i] >= c.floor)
}

/// Whether some propeller is at (within `tol` of) its upper thrust limit.
fn upper_active(kinds: &[Kind], y: &[f64], tol: f64) -> bool {
    kkt::guess(kinds, y, tol, 0.0).contains(&kkt::Act::Upper)
}

/// Whether some propeller sits on its floor cut (its lower thrust limit binds; a sector edge,
/// floor 0, is no thrust limit).
fn floor_active(cuts: &[Cut], y: &[f64]) -> bool {
    let n = y.len() / 2;
    cuts.iter()
        .filter(|c| c.floor > 0.0)
        .any(|c| c.d[0] * y[c.i] + c.d[1] * y[n + c.i] <= c.floor * (1.0 + SATURATION_TOL))
}

/// `out = m x` in the order of nalgebra's matrix-vector product (column by column, each row
/// starting from its first column's product and adding the others in turn), so the bits are
/// those of `&m * DVector::from_column_slice(x)`, without its allocations.
fn mat_vec(m: &DMatrix<f64>, x: &[f64], out: &mut [f64]) {
    let rows = m.nrows();
    debug_assert_eq!(out.len(), rows);
    debug_assert_eq!(x.len(), m.ncols());
    let mut columns = m.as_slice().chunks_exact(rows.max(1)).zip(x);
    let Some((first, &x0)) = columns.next() else {
        out.fill(0.0);
        return;
    };
    out.iter_mut().zip(first).for_each(|(o, &a)| *o = a * x0);
    for (col, &xj) in columns {
        out.iter_mut().zip(col).for_each(|(o, &a)| *o += a * xj);
    }
}

/// Set the forces of dead propellers to exactly 0.
fn zero_dead(y: &mut [f64], dead: &[bool]) {
    let n = dead.len();
    for (i, &d) in dead.iter().enumerate() {
        if d {
            y[i] = 0.0;
            y[n + i] = 0.0;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `mat_vec` is nalgebra's matrix-vector product bit for bit (same operations, same order),
    /// on entries whose sums round differently in another order, and a small exact case.
    #[test]
    fn mat_vec_is_nalgebras_product() {
        // 1 + 1e-16 + 1e-16: left to right it stays 1, added the other way round it is not.
        let m = DMatrix::from_row_slice(2, 3, &[1.0, 1e-16, 1e-16, 2.0, -3.0, 0.5]);
        let x = [1.0, 1.0, 1.0];
        let mut out = [0.0; 2];
        mat_vec(&m, &x, &mut out);
        assert_eq!(out, [1.0, -0.5]);
        let mut seed = 1u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for (rows, cols) in [(8, 4), (4, 8), (3, 1), (1, 5)] {
            let m = DMatrix::from_fn(rows, cols, |_, _| next() * 1e3);
            let x: Vec<f64> = (0..cols).map(|_| next()).collect();
            let mut out = vec![0.0; rows];
            mat_vec(&m, &x, &mut out);
            let expected = &m * DVector::from_column_slice(&x);
            let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&out), bits(expected.as_slice()));
        }
    }
}
