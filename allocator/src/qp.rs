//! The second-order-cone allocation problem in Clarabel's form, and the reusable solver.
//!
//! Variables `z = y / s` (forces in units of `s = max f_max`, column order of T), objective
//! scaled by `c` so the largest diagonal of the Hessian is [`OBJECTIVE_SCALE`]: equilibration
//! is off (it would forbid nothing but costs time every call), so this fixed scaling keeps the
//! problem well conditioned instead.
//!
//! Rows of `A z + s_slack = b` (in Clarabel's cone order):
//! - zero cone, one row per stuck propeller k at angle mu: `cos(mu) H_k + sin(mu) V_k = 0`
//!   (the force is parallel to `d = (sin mu, -cos mu)`);
//! - nonnegative cone, one row per stuck propeller: `d . y_k >= l_k` (on the half-line, not
//!   the opposite one, and not below its thrust floor `l_k = (1 - e) df^+`), then one row per
//!   floor cut: `d_k . y_k >= floor_k` (see
//!   [`crate::Allocator::allocate`]: a propeller with a positive thrust floor stays on the side
//!   of the direction it pointed at the previous call);
//! - one 3-row second-order cone per propeller: `(r_k, H_k, V_k)`, i.e. `|y_k| <= r_k` with
//!   `r_k = (1 - e_k)(f_max_k + df_k)^+` (the convex upper bound of the actual thrust).

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, SolverError, SupportedConeT,
};

use crate::kkt::Cut;
use crate::{AllocError, Health, Settings};

/// One instance of the allocation SOCP in Clarabel's data format (scaled as described in the
/// module docs); see [`crate::Allocator::qp_problem`].
#[derive(Clone, Debug)]
pub struct QpProblem {
    /// Upper triangle of the scaled Hessian `c s^2 (T_a' W T_a + (eps + lambda) I)`.
    pub P: CscMatrix<f64>,
    /// Scaled linear term `-c s (T_a' W F + lambda y_prev)`.
    pub q: Vec<f64>,
    /// Constraint matrix (stuck rows, floor-cut rows, then one 3-row block per propeller).
    pub A: CscMatrix<f64>,
    /// Constraint right-hand side.
    pub b: Vec<f64>,
    /// Cones, in row order.
    pub cones: Vec<SupportedConeT<f64>>,
    /// Force unit s, N: the forces are `y = s x` for Clarabel's solution `x`.
    pub force_scale: f64,
}

impl QpProblem {
    /// A Clarabel solver for this problem with `settings`: the allocator's own (reused with
    /// its tuned settings, or fresh with Clarabel's defaults), or one a benchmark times alone.
    pub fn solver(
        &self,
        settings: DefaultSettings<f64>,
    ) -> Result<DefaultSolver<f64>, SolverError> {
        DefaultSolver::new(&self.P, &self.q, &self.A, &self.b, &self.cones, settings)
    }
}

/// Largest diagonal entry of the scaled Hessian (the cone rows stay at unit scale: radii
/// `r_k / s <= 1`). Clarabel's iteration count depends on the balance between the objective
/// and the constraint scaling; measured over 300 random faulty saturated demands (paper's T,
/// screening tolerance 1e-3): mean iterations 4.19 at 1, 3.45 at 3, 3.15 at 10, 3.34 at 30,
/// 3.90 at 100 (scaling the cone rows instead moves the optimum along the same ratio). The
/// fresh default solve, which equilibrates, does not depend on it. The balance depends on the
/// cone radii: on an extreme mix (losses up to 1, 30% stuck, demands of 150 N on every axis,
/// 20 000 problems) 10 takes 4.8 iterations against 4.1 at 1, and a few problems need the
/// default-settings stage; normalising each cone by its radius would remove the dependence.
pub const OBJECTIVE_SCALE: f64 = 10.0;

/// Gap and feasibility tolerance of the screening solve. Measured over 1000 random faulty
/// saturated demands (paper's T): 1e-3 takes 4.3 Clarabel iterations on average against 7.2 at
/// 1e-7, and every result equals the accurate one after the polish (the few whose polish does
/// not verify are solved again at the configured tolerance). Looser screening (1e-2 to 1e-1)
/// saves iterations but costs more in the polish: 1.7x the instructions per call at 1e-2.
pub const SCREENING_TOLERANCE: f64 = 1e-3;

/// Tuned Clarabel settings for the small, repeatedly updated problems of the allocator and of
/// the attainable set: no presolve and no zero dropping (both would forbid in-place updates),
/// no equilibration and no iterative refinement (the problems are pre-scaled to order 1; both
/// cost time on every call), quiet, iteration limit `max_iter`, gap and feasibility tolerance
/// `tol`.
pub(crate) fn tuned_settings(max_iter: u32, tol: f64) -> DefaultSettings<f64> {
    let mut b = DefaultSettingsBuilder::default();
    b.verbose(false)
        .presolve_enable(false)
        .input_sparse_dropzeros(false)
        .equilibrate_enable(false)
        .iterative_refinement_enable(false)
        .max_iter(max_iter)
        .tol_gap_abs(tol)
        .tol_gap_rel(tol)
        .tol_feas(tol)
        .direct_solve_method("qdldl".to_string());
    // The builder only fails on missing fields, and every field has a default.
    b.build().unwrap_or_default()
}

/// The tuned settings of the two Clarabel stages of a `Qp` call: the screening solve (gap and
/// feasibility tolerance at least [`SCREENING_TOLERANCE`]) and the accurate one (the configured
/// tolerance).
pub(crate) fn stage_settings(s: &Settings) -> (DefaultSettings<f64>, DefaultSettings<f64>) {
    (
        tuned_settings(s.max_iter, s.tolerance.max(SCREENING_TOLERANCE)),
        tuned_settings(s.max_iter, s.tolerance),
    )
}

/// Clarabel's own defaults (equilibration and iterative refinement on), quiet, iteration limit
/// `max_iter`: the settings of the fresh solver that both solvers try last, when the tuned one
/// neither solves nor proves infeasibility.
pub(crate) fn fallback_settings(max_iter: u32) -> DefaultSettings<f64> {
    DefaultSettings {
        verbose: false,
        max_iter,
        ..DefaultSettings::default()
    }
}

/// Upper-triangular sparsity pattern of `T' W T + d I`: entry (j, k), j <= k, is structurally
/// nonzero when j = k or columns j and k of T share a nonzero row. Fixed for the life of the
/// allocator (T is fixed and W only rescales rows), listed in CSC order. With `couple` (a turn
/// penalty, whose 2 x 2 block per propeller couples H_i and V_i) the entries (i, n + i) too.
pub(crate) fn hessian_pattern(t: &nalgebra::DMatrix<f64>, couple: bool) -> Vec<(usize, usize)> {
    let nv = t.ncols();
    let n = nv / 2;
    let mut pattern = Vec::new();
    for k in 0..nv {
        for j in 0..=k {
            let shared = (0..t.nrows()).any(|r| t[(r, j)] != 0.0 && t[(r, k)] != 0.0);
            if j == k || shared || (couple && k == j + n && j < n) {
                pattern.push((j, k));
            }
        }
    }
    pattern
}

/// CSC matrix of the upper triangle with the given pattern and values.
pub(crate) fn hessian_csc(nv: usize, pattern: &[(usize, usize)], vals: &[f64]) -> CscMatrix<f64> {
    let mut colptr = vec![0usize; nv + 1];
    for &(_, k) in pattern {
        colptr[k + 1] += 1;
    }
    for k in 0..nv {
        colptr[k + 1] += colptr[k];
    }
    let rowval = pattern.iter().map(|&(j, _)| j).collect();
    CscMatrix::new(nv, nv, colptr, rowval, vals.to_vec())
}

/// What shapes the constraint rows of each propeller: 0 none beyond its cone, 1 stuck (a zero
/// and a nonnegative row), `1 + k` for k >= 1 cuts (k nonnegative rows: its floor cut and its
/// sector edges). The solver is rebuilt when it changes.
pub(crate) fn structure(health: &[Health], cuts: &[Cut]) -> Vec<u8> {
    let mut s: Vec<u8> = health.iter().map(|h| u8::from(h.stuck.is_some())).collect();
    for c in cuts {
        s[c.i] = s[c.i].max(1) + 1;
    }
    s
}

/// Row indices of the stuck, cut and cone blocks: (stuck count, cut count).
fn counts(structure: &[u8]) -> (usize, usize) {
    let n_s = structure.iter().filter(|&&k| k == 1).count();
    let n_c = structure
        .iter()
        .filter(|&&k| k >= 2)
        .map(|&k| usize::from(k - 1))
        .sum();
    (n_s, n_c)
}

/// Constraint matrix values in CSC order for `structure`, with the current angles and cut
/// directions. Column H_k: [zero row, nonneg row] if stuck or its cut rows (in the order of
/// `cuts`, which lists each propeller's cuts together), then SOC row 3k+1 of its block; column
/// V_k likewise, SOC row 3k+2.
pub(crate) fn constraint_values(health: &[Health], cuts: &[Cut], out: &mut Vec<f64>) {
    out.clear();
    for part in 0..2 {
        for (i, h) in health.iter().enumerate() {
            if let Some(mu) = h.stuck {
                let (sin, cos) = mu.sin_cos();
                if part == 0 {
                    out.extend_from_slice(&[cos, -sin]);
                } else {
                    out.extend_from_slice(&[sin, cos]);
                }
            } else {
                out.extend(cuts.iter().filter(|c| c.i == i).map(|c| -c.d[part]));
            }
            out.push(-1.0);
        }
    }
}

/// Constraint matrix (structure from `health`'s stuck set and the cuts) and its cones.
pub(crate) fn constraint_matrix(
    health: &[Health],
    cuts: &[Cut],
) -> (CscMatrix<f64>, Vec<SupportedConeT<f64>>) {
    let n = health.len();
    let st = structure(health, cuts);
    let (n_s, n_c) = counts(&st);
    let m = 2 * n_s + n_c + 3 * n;
    let mut colptr = vec![0usize];
    let mut rowval = Vec::new();
    for part in 0..2 {
        let (mut k, mut kc) = (0, 0);
        for (i, &kind) in st.iter().enumerate() {
            if kind == 1 {
                rowval.extend_from_slice(&[k, n_s + k]);
                k += 1;
            } else if kind >= 2 {
                for _ in 1..kind {
                    rowval.push(2 * n_s + kc);
                    kc += 1;
                }
            }
            rowval.push(2 * n_s + n_c + 3 * i + 1 + part);
            colptr.push(rowval.len());
        }
    }
    let mut vals = Vec::new();
    constraint_values(health, cuts, &mut vals);
    let a = CscMatrix::new(m, 2 * n, colptr, rowval, vals);
    let mut cones = Vec::with_capacity(n + 2);
    if n_s > 0 {
        cones.push(SupportedConeT::ZeroConeT(n_s));
    }
    if n_s + n_c > 0 {
        cones.push(SupportedConeT::NonnegativeConeT(n_s + n_c));
    }
    cones.extend((0..n).map(|_| SupportedConeT::SecondOrderConeT(3)));
    (a, cones)
}

/// Right-hand side: zeros for the stuck propellers' zero rows and `-floor_k / s` for their
/// nonnegative rows (the thrust floor), `-floor_k / s` for the cut rows, `(r_k / s, 0, 0)`
/// per propeller. A dead propeller gets radius `f_max / s` instead of 0 (a zero-radius cone has
/// no interior, which interior-point methods handle badly); its columns are decoupled from the
/// objective, so its optimum is 0 anyway and the allocator sets it to exactly 0 afterwards.
pub(crate) fn constraint_rhs(
    health: &[Health],
    cuts: &[Cut],
    f_max: &[f64],
    dead: &[bool],
    scale: f64,
    out: &mut Vec<f64>,
) {
    let n_s = health.iter().filter(|h| h.stuck.is_some()).count();
    out.clear();
    out.resize(n_s, 0.0);
    // A stuck propeller's nonnegative row is `d . y >= floor` (its thrust floor; a dead one's
    // is 0, like its zero force).
    out.extend(
        health
            .iter()
            .enumerate()
            .filter(|(_, h)| h.stuck.is_some())
            .map(|(i, h)| {
                if dead[i] {
                    0.0
                } else {
                    -h.floor(f_max[i]) / scale
                }
            }),
    );
    // Stable: a propeller's cuts keep their order, as in `constraint_values`.
    let mut sorted: Vec<&Cut> = cuts.iter().collect();
    sorted.sort_by_key(|c| c.i);
    out.extend(sorted.iter().map(|c| -c.floor / scale));
    for (i, h) in health.iter().enumerate() {
        let r = if dead[i] {
            f_max[i]
        } else {
            h.capacity(f_max[i])
        };
        out.extend_from_slice(&[r / scale, 0.0, 0.0]);
    }
}

/// Offset of the cone rows: the stuck and cut rows come first.
pub(crate) fn cone_offset(structure: &[u8]) -> usize {
    let (n_s, n_c) = counts(structure);
    2 * n_s + n_c
}

/// A Clarabel solver kept across calls, with the structure it was built for.
pub(crate) struct QpSolver {
    pub solver: DefaultSolver<f64>,
    /// Settings of the screening solve (the solver's settings between calls).
    pub screening: DefaultSettings<f64>,
    /// Settings at the configured tolerance, for the second stage.
    pub accurate: DefaultSettings<f64>,
    /// See [`structure`].
    pub structure: Vec<u8>,
    /// Version of the Hessian values loaded in the solver.
    pub p_version: u64,
}

impl QpSolver {
    /// Build a solver for `problem` (its shape is `structure`).
    pub fn new(
        problem: &QpProblem,
        structure: Vec<u8>,
        p_version: u64,
        settings: &Settings,
    ) -> Result<Self, AllocError> {
        let (screening, accurate) = stage_settings(settings);
        let solver = problem
            .solver(screening.clone())
            .map_err(|e| AllocError::Solver(e.to_string()))?;
        Ok(Self {
            solver,
            screening,
            accurate,
            structure,
            p_version,
        })
    }
}

/// Holds the reusable solver; cloning drops it, and the clone rebuilds it on its first `Qp`
/// call (Clarabel's solver is not `Clone`; it keeps no warm-start state, so a rebuilt solver
/// returns the same solution).
#[derive(Default)]
pub(crate) struct SolverSlot(pub Option<QpSolver>);

impl Clone for SolverSlot {
    fn clone(&self) -> Self {
        Self(None)
    }
}
