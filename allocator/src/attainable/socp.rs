//! The margin SOCP in Clarabel's form, one reusable solver per constraint structure.
//!
//! Variables `x = (y_H / S, y_V / S, sigma)`, forces in units of `S = max f_max` (column order of
//! T, then the scale), so every entry is of order 1 and equilibration can stay off. The demand
//! direction `u` is a unit vector (or 0, see below); the force delivered along it is
//! `rho = S sigma`.
//!
//! ```text
//! minimise  -sigma
//! zero cone:        T x - sigma u = 0                           (m rows, u's column dense)
//!                   cos(mu) x_H + sin(mu) x_V = 0               (stuck at mu: on its line)
//!                   x_H = 0, x_V = 0                            (dead)
//! nonnegative cone: sigma >= 0, sigma <= sigma_cap
//!                   d . x >= lo / S, d = (sin mu, -cos mu)      (stuck: on its half-line, floor)
//!                   c . x >= b_cut / S                          (floored: the cut, see below)
//! second-order:     |x_i| <= r_i / S                            (every live propeller)
//! ```
//!
//! A floored propeller (free, thrust floor `l = (1 - e) df > 0`) always has its cut row; the
//! relaxation (its disk) puts `b_cut = -2 r` there, which no point of the disk reaches, so one
//! structure serves the relaxation and every cap of the floor search, and only `A` and `b` are
//! updated between solves.
//!
//! `sigma_cap` bounds the scale above the largest force any unit direction can receive
//! (`sum_i |T_i| r_i`), so it binds only for `u = 0`: then the problem asks whether the zero
//! force is reachable at all (with floors it need not be), and its optimum is `sigma_cap`.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSolver, IPSolver, SolverError, SolverStatus, SupportedConeT,
};
use nalgebra::DMatrix;

use crate::qp::{fallback_settings, tuned_settings};
use crate::AllocError;

/// What one propeller can do, for a known health (see [`crate::attainable`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Kind {
    /// Free, no floor: the disk `|y| <= r`.
    Disk { r: f64 },
    /// Free with a floor `0 < floor < r`: the annulus `floor <= |y| <= r`.
    Floored { floor: f64, r: f64 },
    /// Stuck: `y = t d`, `lo <= t <= r`, `d = (sin mu, -cos mu)`.
    Stuck { mu: f64, lo: f64, r: f64 },
    /// No force at all.
    Dead,
}

/// Structure codes ([`Kind::code`]).
const DISK: u8 = 0;
const FLOORED: u8 = 1;
const STUCK: u8 = 2;
const DEAD: u8 = 3;

impl Kind {
    /// Structure code: the solver is rebuilt when the codes change.
    pub(crate) fn code(&self) -> u8 {
        match self {
            Kind::Disk { .. } => DISK,
            Kind::Floored { .. } => FLOORED,
            Kind::Stuck { .. } => STUCK,
            Kind::Dead => DEAD,
        }
    }
    /// Largest thrust, N (0 when dead).
    pub(crate) fn radius(&self) -> f64 {
        match *self {
            Kind::Disk { r } | Kind::Floored { r, .. } | Kind::Stuck { r, .. } => r,
            Kind::Dead => 0.0,
        }
    }
}

/// A cut of a floored propeller: `d . y >= b`, d a unit vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Cut {
    pub d: [f64; 2],
    pub b: f64,
}

/// The outcome of one solve, in physical units.
#[derive(Clone, Debug)]
pub(crate) enum Outcome {
    /// Optimal: force `rho` along `u` (N), the propeller forces, and the normal `c` (the
    /// multipliers of the force rows, sign chosen so that each propeller's force maximises
    /// `(T_i' c) . y_i` over its set; `c . u = 1` when `0 < rho` and the cap does not bind).
    Solved {
        rho: f64,
        y: Vec<[f64; 2]>,
        c: Vec<f64>,
        iterations: u32,
    },
    /// No point of the ray `sigma u, sigma >= 0` is reachable.
    Infeasible { iterations: u32 },
    /// Clarabel failed (neither solved nor a certificate of infeasibility).
    Failed {
        status: SolverStatus,
        iterations: u32,
    },
}

impl Outcome {
    /// The same outcome, counting `earlier` iterations spent before the solve that gave it.
    fn after(self, earlier: u32) -> Self {
        match self {
            Outcome::Solved {
                rho,
                y,
                c,
                iterations,
            } => Outcome::Solved {
                rho,
                y,
                c,
                iterations: earlier + iterations,
            },
            Outcome::Infeasible { iterations } => Outcome::Infeasible {
                iterations: earlier + iterations,
            },
            Outcome::Failed { status, iterations } => Outcome::Failed {
                status,
                iterations: earlier + iterations,
            },
        }
    }
}

/// Clarabel gap and feasibility tolerance of the margin solve (scaled problem: forces in units
/// of max f_max, so 1e-8 of 20 N is 0.2 uN). The certificate of [`crate::attainable`] compares
/// the attained force with an upper bound computed from the solver's multipliers, so it needs
/// a duality gap well below [`crate::MARGIN_TOLERANCE`]: 1e-8 leaves a factor 100.
pub(crate) const SOLVE_TOLERANCE: f64 = 1e-8;

/// Problem data of one structure: fixed sparsity, values refilled before each solve.
pub(crate) struct Layout {
    n: usize,
    m: usize,
    /// Row counts: zero cone, nonnegative cone.
    n_zero: usize,
    n_nonneg: usize,
    /// CSC pattern of A.
    colptr: Vec<usize>,
    rowval: Vec<usize>,
    cones: Vec<SupportedConeT<f64>>,
    /// Structural nonzeros of T per column: (row, value).
    t_cols: Vec<Vec<(usize, f64)>>,
    /// Dead propellers.
    dead: Vec<bool>,
}

impl Layout {
    /// The layout for T and the structure `codes` ([`Kind::code`], one per propeller).
    pub(crate) fn new(t: &DMatrix<f64>, codes: &[u8]) -> Self {
        let (m, n) = (t.nrows(), codes.len());
        let t_cols = sparse_columns(t);
        let rows = Rows::new(m, codes);
        let (colptr, rowval) = rows.pattern(codes, &t_cols);
        Self {
            n,
            m,
            n_zero: rows.n_zero,
            n_nonneg: rows.n_nonneg,
            colptr,
            rowval,
            cones: rows.cones(codes),
            t_cols,
            dead: codes.iter().map(|&k| k == DEAD).collect(),
        }
    }

    /// Values of A (pattern order) and b for these kinds, cuts (one per propeller, used only
    /// by floored ones), direction `u` and scales.
    #[allow(clippy::too_many_arguments)] // the problem's data, each used once
    pub(crate) fn fill(
        &self,
        kinds: &[Kind],
        cuts: &[Cut],
        u: &[f64],
        s: f64,
        sigma_cap: f64,
        a: &mut Vec<f64>,
        b: &mut Vec<f64>,
    ) {
        let n = self.n;
        a.clear();
        for part in 0..2 {
            for i in 0..n {
                a.extend(self.t_cols[part * n + i].iter().map(|&(_, v)| v));
                match kinds[i] {
                    Kind::Stuck { mu, .. } => {
                        let (sin, cos) = mu.sin_cos();
                        // Zero row cos H + sin V; nonnegative row -(d . x), d = (sin, -cos).
                        if part == 0 {
                            a.extend([cos, -sin]);
                        } else {
                            a.extend([sin, cos]);
                        }
                    }
                    Kind::Dead => a.push(1.0),
                    Kind::Floored { .. } => a.push(-cuts[i].d[part]),
                    Kind::Disk { .. } => {}
                }
                if kinds[i] != Kind::Dead {
                    a.push(-1.0);
                }
            }
        }
        a.extend(u.iter().map(|v| -v));
        a.extend([-1.0, 1.0]);

        b.clear();
        b.resize(self.n_zero, 0.0);
        b.extend([0.0, sigma_cap]);
        for (i, k) in kinds.iter().enumerate() {
            match *k {
                Kind::Stuck { lo, .. } => b.push(-lo / s),
                Kind::Floored { .. } => b.push(-cuts[i].b / s),
                _ => {}
            }
        }
        for k in kinds {
            if *k != Kind::Dead {
                b.extend([k.radius() / s, 0.0, 0.0]);
            }
        }
        debug_assert_eq!(b.len(), self.n_zero + self.n_nonneg + 3 * self.n_live());
    }

    fn n_live(&self) -> usize {
        self.cones.len() - 2
    }

    fn matrix(&self, vals: &[f64]) -> CscMatrix<f64> {
        CscMatrix::new(
            self.n_zero + self.n_nonneg + 3 * self.n_live(),
            2 * self.n + 1,
            self.colptr.clone(),
            self.rowval.clone(),
            vals.to_vec(),
        )
    }

    /// The zero Hessian and the objective `-sigma`.
    fn objective(&self) -> (CscMatrix<f64>, Vec<f64>) {
        let nv = 2 * self.n + 1;
        let p = CscMatrix::new(nv, nv, vec![0; nv + 1], Vec::new(), Vec::new());
        let mut q = vec![0.0; nv];
        q[nv - 1] = -1.0;
        (p, q)
    }

    /// A Clarabel solver for this layout with the values `a`, `b` of [`Layout::fill`].
    fn solver(
        &self,
        a: &[f64],
        b: &[f64],
        settings: DefaultSettings<f64>,
    ) -> Result<DefaultSolver<f64>, SolverError> {
        let (p, q) = self.objective();
        DefaultSolver::new(&p, &q, &self.matrix(a), b, &self.cones, settings)
    }

    /// Map Clarabel's solution to physical units.
    fn outcome(&self, sol: &clarabel::solver::DefaultSolution<f64>, s: f64) -> Outcome {
        let iterations = sol.iterations;
        match sol.status {
            SolverStatus::Solved => {
                let n = self.n;
                // A dead propeller's force is exactly 0 (its zero rows hold it to rounding).
                let y = (0..n)
                    .map(|i| {
                        if self.dead[i] {
                            [0.0, 0.0]
                        } else {
                            [s * sol.x[i], s * sol.x[n + i]]
                        }
                    })
                    .collect();
                let c = sol.z[..self.m].iter().map(|v| -v).collect();
                Outcome::Solved {
                    rho: s * sol.x[2 * n],
                    y,
                    c,
                    iterations,
                }
            }
            SolverStatus::PrimalInfeasible => Outcome::Infeasible { iterations },
            status => Outcome::Failed { status, iterations },
        }
    }
}

/// Structural nonzeros of T per column: (row, value).
fn sparse_columns(t: &DMatrix<f64>) -> Vec<Vec<(usize, f64)>> {
    (0..t.ncols())
        .map(|j| {
            (0..t.nrows())
                .filter(|&r| t[(r, j)] != 0.0)
                .map(|r| (r, t[(r, j)]))
                .collect()
        })
        .collect()
}

/// Where the rows of A are (module docs), in Clarabel's cone order: the zero cone (the `m`
/// force rows, then one row per stuck and two per dead propeller), the nonnegative cone (the
/// two rows of `sigma`, then one row per stuck or floored propeller), then one 3-row
/// second-order cone per live propeller.
struct Rows {
    m: usize,
    /// First zero-cone row of a stuck or dead propeller.
    zero: Vec<Option<usize>>,
    /// Nonnegative row of a stuck or floored propeller.
    nonneg: Vec<Option<usize>>,
    /// First row of a live propeller's cone.
    soc: Vec<Option<usize>>,
    n_zero: usize,
    n_nonneg: usize,
}

impl Rows {
    fn new(m: usize, codes: &[u8]) -> Self {
        let n = codes.len();
        let mut zero = vec![None; n];
        let mut n_zero = m;
        for (i, &k) in codes.iter().enumerate() {
            let height = match k {
                STUCK => 1,
                DEAD => 2,
                _ => continue,
            };
            zero[i] = Some(n_zero);
            n_zero += height;
        }
        let mut nonneg = vec![None; n];
        let mut n_nonneg = 2;
        for (i, &k) in codes.iter().enumerate() {
            if k == FLOORED || k == STUCK {
                nonneg[i] = Some(n_zero + n_nonneg);
                n_nonneg += 1;
            }
        }
        let mut soc = vec![None; n];
        let mut next = n_zero + n_nonneg;
        for (i, &k) in codes.iter().enumerate() {
            if k != DEAD {
                soc[i] = Some(next);
                next += 3;
            }
        }
        Self {
            m,
            zero,
            nonneg,
            soc,
            n_zero,
            n_nonneg,
        }
    }

    /// CSC pattern (colptr, rowval) of A: the H columns, then the V columns, each with its
    /// rows of T, its zero-cone row (a stuck propeller's line, or a dead propeller's own row
    /// for this component), its nonnegative row and its row in its cone; then the column of
    /// `sigma`: the force rows and the two scale rows.
    fn pattern(&self, codes: &[u8], t_cols: &[Vec<(usize, f64)>]) -> (Vec<usize>, Vec<usize>) {
        let n = codes.len();
        let mut colptr = vec![0];
        let mut rowval = Vec::new();
        for part in 0..2 {
            for i in 0..n {
                rowval.extend(t_cols[part * n + i].iter().map(|&(r, _)| r));
                match (codes[i], self.zero[i]) {
                    (STUCK, Some(z)) => rowval.push(z),
                    (DEAD, Some(z)) => rowval.push(z + part),
                    _ => {}
                }
                if let Some(r) = self.nonneg[i] {
                    rowval.push(r);
                }
                if let Some(r) = self.soc[i] {
                    rowval.push(r + 1 + part);
                }
                colptr.push(rowval.len());
            }
        }
        rowval.extend(0..self.m);
        rowval.extend([self.n_zero, self.n_zero + 1]);
        colptr.push(rowval.len());
        (colptr, rowval)
    }

    /// The cones, in row order.
    fn cones(&self, codes: &[u8]) -> Vec<SupportedConeT<f64>> {
        let mut cones = vec![
            SupportedConeT::ZeroConeT(self.n_zero),
            SupportedConeT::NonnegativeConeT(self.n_nonneg),
        ];
        cones.extend(
            codes
                .iter()
                .filter(|&&k| k != DEAD)
                .map(|_| SupportedConeT::SecondOrderConeT(3)),
        );
        cones
    }
}

/// A built solver and the structure it was built for.
pub(crate) struct MarginSolver {
    pub codes: Vec<u8>,
    layout: Layout,
    solver: DefaultSolver<f64>,
    max_iter: u32,
    a: Vec<f64>,
    b: Vec<f64>,
}

impl MarginSolver {
    /// Build for `codes` with first data `kinds`, `cuts`, `u`.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn new(
        t: &DMatrix<f64>,
        kinds: &[Kind],
        cuts: &[Cut],
        u: &[f64],
        s: f64,
        sigma_cap: f64,
        max_iter: u32,
    ) -> Result<Self, AllocError> {
        let codes: Vec<u8> = kinds.iter().map(Kind::code).collect();
        let layout = Layout::new(t, &codes);
        let (mut a, mut b) = (Vec::new(), Vec::new());
        layout.fill(kinds, cuts, u, s, sigma_cap, &mut a, &mut b);
        let solver = layout
            .solver(&a, &b, tuned_settings(max_iter, SOLVE_TOLERANCE))
            .map_err(|e| AllocError::Solver(e.to_string()))?;
        Ok(Self {
            codes,
            layout,
            solver,
            max_iter,
            a,
            b,
        })
    }

    /// Solve with new data (same structure). If the tuned solver neither solves nor proves
    /// infeasibility, a fresh solver with Clarabel's default settings (equilibration on) tries
    /// the same problem once.
    pub(crate) fn solve(
        &mut self,
        kinds: &[Kind],
        cuts: &[Cut],
        u: &[f64],
        s: f64,
        sigma_cap: f64,
    ) -> Outcome {
        self.layout
            .fill(kinds, cuts, u, s, sigma_cap, &mut self.a, &mut self.b);
        let updated = self
            .solver
            .update_A(&self.a)
            .and_then(|_| self.solver.update_b(&self.b));
        let mut iterations = 0;
        if updated.is_ok() {
            self.solver.solve();
            let out = self.layout.outcome(&self.solver.solution, s);
            if !matches!(out, Outcome::Failed { .. }) {
                return out;
            }
            iterations = self.solver.solution.iterations;
        }
        let fresh = self
            .layout
            .solver(&self.a, &self.b, fallback_settings(self.max_iter));
        match fresh {
            Ok(mut f) => {
                f.solve();
                self.layout.outcome(&f.solution, s).after(iterations)
            }
            Err(_) => Outcome::Failed {
                status: SolverStatus::NumericalError,
                iterations,
            },
        }
    }
}
