//! Tracking a margin solution as the demand direction moves: Newton's method on the optimality
//! conditions with the active set (roles) of a previous solution, then checks that do not
//! trust the Newton iteration (so a wrong guess costs time, never a wrong answer).
//!
//! At a (local) optimum of `max rho` subject to `T y = rho u` and `y_i` in `Y_i`, with normal
//! `c` (`c . u = 1`) and `g_i = T_i' c`, each propeller's force is stationary for `g_i . y`
//! on its set (module docs of [`crate::attainable`]). With the roles of a previous solution:
//! - `Sat`: a free propeller with `g_i != 0`: `y_i = r_i g_i / |g_i|` (full thrust along g_i);
//! - `Free`: `g_i = 0` (free propeller: 2 equations; stuck: `d . g_i = 0`, 1 equation), its
//!   force (or stuck thrust) an unknown;
//! - `End(t)`: a stuck propeller at one end `t` of its segment;
//! - `Floor`: a floored propeller at its floor, `y_i = l (sin th, -cos th)` with `th` an
//!   unknown and `g_i` parallel to `y_i` (1 equation; `g_i . y_i <= 0` at a maximum: the floor
//!   pushes against the demand, which is why the propeller stays as low as it can);
//!
//! the unknowns `(c, rho, free forces, floor angles)` solve the square system
//! `sum_i T_i y_i - rho u = 0`, `c . u = 1` and the role equations. Newton steps use the
//! minimum-norm solution of the linearised system (SVD): when several free propellers can
//! trade force (the aerostat's vertical columns are all equal), the split stays where the
//! previous solution had it, which keeps floored propellers above their floors.
//!
//! The caller accepts the result only after checking it like a solve: every force in its set
//! (and above its floor), `T y = rho u`, the multiplier signs, and the bounds.

use nalgebra::{DMatrix, DVector};

use super::socp::Kind;

/// Role of one propeller in a solution (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Role {
    Sat,
    Free,
    /// Stuck at this thrust (an end of its segment), N.
    End(f64),
    /// At its floor (free, floored).
    Floor,
    Dead,
}

/// A solution to start the next call from: roles, forces (N) and normal.
#[derive(Clone, Debug)]
pub(crate) struct Warm {
    pub kinds: Vec<Kind>,
    pub roles: Vec<Role>,
    pub y: Vec<[f64; 2]>,
    pub c: Vec<f64>,
    pub rho: f64,
    /// Normal of the last relaxed solve for these kinds: `phi(c_relaxed) / (c_relaxed . u)`
    /// bounds every later direction too, and stays tight while the direction moves slowly.
    pub c_relaxed: Vec<f64>,
    /// Calls tracked since the last certified solution.
    pub age: u32,
    /// Direction of the last certified solution.
    pub u_cert: Vec<f64>,
    /// It descends from a solution proven globally optimal (by its certificate or by the
    /// branch and bound).
    pub certified: bool,
}

/// `|g_i|` below this fraction of `|c| |T_i|` counts as zero when roles are read from a
/// solution (Clarabel's multipliers are accurate to about its tolerance, 1e-8; a wrong role
/// only makes the next tracking attempt fail).
const ROLE_TOL: f64 = 1e-5;

/// A floored force within this fraction of its floor counts as on it, when roles are read.
const FLOOR_ROLE_TOL: f64 = 1e-5;

/// Newton iterations at most, and the residual (units of max f_max) that ends them.
const NEWTON_MAX: usize = 8;
const NEWTON_TOL: f64 = 1e-12;

/// Damping of the Newton step, relative to the largest diagonal entry of `J' J`: the step
/// solves `(J' J + delta I) step = J' res`, the minimum-norm step up to singular values below
/// `sqrt(1e-13) = 3e-7` of the largest (a structural null space, like two free propellers
/// trading vertical force, gets no step). Measured: the SVD it replaces took 70% of a tracked
/// call (57 000 of 82 000 instructions).
const DAMPING: f64 = 1e-13;

/// `g_i = T_i' c` for propeller i.
pub(crate) fn g_of(t: &DMatrix<f64>, c: &[f64], i: usize) -> [f64; 2] {
    let n = t.ncols() / 2;
    [0, 1].map(|p| (0..c.len()).map(|r| t[(r, p * n + i)] * c[r]).sum())
}

/// Unit direction of a propeller at angle th (eq 3).
pub(crate) fn angle_dir(th: f64) -> [f64; 2] {
    [th.sin(), -th.cos()]
}

/// Roles read from a solution (forces `y`, normal `c`).
pub(crate) fn roles(
    t: &DMatrix<f64>,
    block_norm: &[f64],
    kinds: &[Kind],
    y: &[[f64; 2]],
    c: &[f64],
) -> Vec<Role> {
    let cn = c.iter().map(|v| v * v).sum::<f64>().sqrt();
    kinds
        .iter()
        .enumerate()
        .map(|(i, k)| {
            let g = g_of(t, c, i);
            let tiny = ROLE_TOL * cn * block_norm[i];
            let a = y[i][0].hypot(y[i][1]);
            match *k {
                Kind::Dead => Role::Dead,
                Kind::Floored { floor, .. }
                    if a <= floor * (1.0 + FLOOR_ROLE_TOL)
                        && g[0] * y[i][0] + g[1] * y[i][1] < 0.0 =>
                {
                    Role::Floor
                }
                Kind::Disk { .. } | Kind::Floored { .. } => {
                    if g[0].hypot(g[1]) > tiny {
                        Role::Sat
                    } else {
                        Role::Free
                    }
                }
                Kind::Stuck { mu, lo, r } => {
                    let gd = g[0] * mu.sin() - g[1] * mu.cos();
                    if gd > tiny {
                        Role::End(r)
                    } else if gd < -tiny {
                        Role::End(lo)
                    } else {
                        Role::Free
                    }
                }
            }
        })
        .collect()
}

/// Newton's method from `warm` for the unit direction `u`; forces in N. Returns the new
/// solution (not yet checked: the caller checks it like a solve).
pub(crate) fn track(t: &DMatrix<f64>, scale: f64, warm: &Warm, u: &[f64]) -> Option<Warm> {
    let unknowns = Unknowns::new(warm, t.nrows());
    let mut z = unknowns.start(warm, scale);
    let nz = z.len();
    let mut system = System::new(t.nrows(), nz);
    let mut work = vec![0.0; nz * (nz + 1)];
    for _ in 0..NEWTON_MAX {
        system.linearise(t, scale, warm, &unknowns, &z, u)?;
        if system.res.amax() <= NEWTON_TOL {
            return Some(unpack(t, warm, &z, &unknowns.at, scale));
        }
        damped_solve(&system.jac, &mut system.res, &mut work)?;
        z -= &system.res;
        if !z.iter().all(|v| v.is_finite()) {
            return None;
        }
    }
    None
}

/// Where the unknowns of the Newton system are: `c` (m), `rho / S`, then per free propeller
/// its force / S (2) or, stuck, its thrust / S (1), per floor propeller its angle (1).
struct Unknowns {
    m: usize,
    /// Index of propeller i's first unknown (`usize::MAX`: none).
    at: Vec<usize>,
    /// Number of unknowns (and of equations).
    len: usize,
}

impl Unknowns {
    fn new(warm: &Warm, m: usize) -> Self {
        let mut at = vec![usize::MAX; warm.kinds.len()];
        let mut len = m + 1;
        for (i, slot) in at.iter_mut().enumerate() {
            let width = match (warm.roles[i], warm.kinds[i]) {
                (Role::Free, Kind::Stuck { .. }) | (Role::Floor, _) => 1,
                (Role::Free, _) => 2,
                _ => 0,
            };
            if width > 0 {
                *slot = len;
                len += width;
            }
        }
        Self { m, at, len }
    }

    /// The unknowns at the previous solution.
    fn start(&self, warm: &Warm, scale: f64) -> DVector<f64> {
        let m = self.m;
        let mut z = DVector::zeros(self.len);
        for r in 0..m {
            z[r] = warm.c[r];
        }
        z[m] = warm.rho / scale;
        for (i, &k) in self.at.iter().enumerate() {
            let y = warm.y[i];
            match (warm.roles[i], warm.kinds[i]) {
                (Role::Free, Kind::Stuck { mu, .. }) => {
                    let d = angle_dir(mu);
                    z[k] = (y[0] * d[0] + y[1] * d[1]) / scale;
                }
                (Role::Free, _) => {
                    z[k] = y[0] / scale;
                    z[k + 1] = y[1] / scale;
                }
                (Role::Floor, _) => z[k] = y[0].atan2(-y[1]),
                _ => {}
            }
        }
        z
    }
}

/// The two columns of T of one propeller.
#[derive(Clone, Copy)]
struct Columns<'a> {
    t: &'a DMatrix<f64>,
    i: usize,
    n: usize,
}

impl Columns<'_> {
    /// Row r of the H (p = 0) or V (p = 1) column.
    fn at(&self, p: usize, r: usize) -> f64 {
        self.t[(r, p * self.n + self.i)]
    }

    /// Row r of `T_i v`.
    fn times(&self, v: [f64; 2], r: usize) -> f64 {
        self.at(0, r) * v[0] + self.at(1, r) * v[1]
    }
}

/// The Newton system at the current unknowns: residuals `res` of the equations (module docs)
/// and their Jacobian `jac`. Rows: the m force rows `sum_i T_i y_i - rho u`, then `c . u - 1`,
/// then the role equations of each propeller in turn.
struct System {
    m: usize,
    jac: DMatrix<f64>,
    res: DVector<f64>,
}

impl System {
    fn new(m: usize, nz: usize) -> Self {
        Self {
            m,
            jac: DMatrix::zeros(nz, nz),
            res: DVector::zeros(nz),
        }
    }

    /// Fill the system at the unknowns `z`; `None` for a role the kinds do not allow or a
    /// saturated propeller without a direction.
    #[allow(clippy::needless_range_loop)] // row r indexes u, the residuals and the Jacobian
    fn linearise(
        &mut self,
        t: &DMatrix<f64>,
        scale: f64,
        warm: &Warm,
        unknowns: &Unknowns,
        z: &DVector<f64>,
        u: &[f64],
    ) -> Option<()> {
        let (m, n) = (self.m, warm.kinds.len());
        self.jac.fill(0.0);
        self.res.fill(0.0);
        let c: Vec<f64> = (0..m).map(|r| z[r]).collect();
        // Force rows: sum_i T_i x_i - sigma u.
        for r in 0..m {
            self.res[r] = -z[m] * u[r];
            self.jac[(r, m)] = -u[r];
        }
        let mut row = m + 1;
        for i in 0..n {
            let g = g_of(t, &c, i);
            let cols = Columns { t, i, n };
            let k = unknowns.at[i];
            match (warm.roles[i], warm.kinds[i]) {
                (Role::Dead, _) => {}
                (Role::Sat, kind) => self.saturated(cols, kind.radius() / scale, g)?,
                (Role::End(tt), Kind::Stuck { mu, .. }) => {
                    self.stuck_at_end(cols, tt / scale, angle_dir(mu));
                }
                (Role::Free, Kind::Stuck { mu, .. }) => {
                    self.stuck_free(cols, angle_dir(mu), (k, row), z[k], g);
                    row += 1;
                }
                (Role::Free, _) => {
                    self.free(cols, (k, row), [z[k], z[k + 1]], g);
                    row += 2;
                }
                (Role::Floor, Kind::Floored { floor, .. }) => {
                    self.on_floor(cols, (k, row), z[k], floor / scale, g);
                    row += 1;
                }
                _ => return None,
            }
        }
        // c . u = 1.
        self.res[m] = (0..m).map(|r| z[r] * u[r]).sum::<f64>() - 1.0;
        for r in 0..m {
            self.jac[(m, r)] = u[r];
        }
        Some(())
    }

    /// `Sat`: the force `rr g / |g|` (rr the capacity / S) in the force rows, which depends on
    /// c through g: `d x_i / d c = (rr / |g|) (I - gh gh') T_i'`, gh = g / |g|.
    fn saturated(&mut self, cols: Columns, rr: f64, g: [f64; 2]) -> Option<()> {
        let m = self.m;
        let gn = g[0].hypot(g[1]);
        if gn == 0.0 || !gn.is_finite() {
            return None;
        }
        let gh = [g[0] / gn, g[1] / gn];
        for r in 0..m {
            self.res[r] += rr * cols.times(gh, r);
        }
        let pm = [
            [1.0 - gh[0] * gh[0], -gh[0] * gh[1]],
            [-gh[1] * gh[0], 1.0 - gh[1] * gh[1]],
        ];
        for a in 0..m {
            let ta = [cols.at(0, a), cols.at(1, a)];
            let dx = [
                rr / gn * (pm[0][0] * ta[0] + pm[0][1] * ta[1]),
                rr / gn * (pm[1][0] * ta[0] + pm[1][1] * ta[1]),
            ];
            for r in 0..m {
                self.jac[(r, a)] += cols.times(dx, r);
            }
        }
        Some(())
    }

    /// `End`: the fixed force `tt d` (tt the thrust / S) in the force rows.
    fn stuck_at_end(&mut self, cols: Columns, tt: f64, d: [f64; 2]) {
        for r in 0..self.m {
            self.res[r] += tt * cols.times(d, r);
        }
    }

    /// `Free`, stuck along d: the unknown thrust `zk` (unknown k) in the force rows, and the
    /// equation `d . g = 0` (row `row`).
    fn stuck_free(
        &mut self,
        cols: Columns,
        d: [f64; 2],
        (k, row): (usize, usize),
        zk: f64,
        g: [f64; 2],
    ) {
        for r in 0..self.m {
            let td = cols.times(d, r);
            self.res[r] += zk * td;
            self.jac[(r, k)] = td;
            self.jac[(row, r)] = td;
        }
        self.res[row] = g[0] * d[0] + g[1] * d[1];
    }

    /// `Free`: the unknown force `x` (unknowns k, k + 1) in the force rows, and the equations
    /// `g = 0` (rows `row`, `row + 1`).
    fn free(&mut self, cols: Columns, (k, row): (usize, usize), x: [f64; 2], g: [f64; 2]) {
        for p in 0..2 {
            for r in 0..self.m {
                self.res[r] += x[p] * cols.at(p, r);
                self.jac[(r, k + p)] = cols.at(p, r);
                self.jac[(row + p, r)] = cols.at(p, r);
            }
            self.res[row + p] = g[p];
        }
    }

    /// `Floor`: the force `l (sin th, -cos th)` (l the floor / S, th the unknown k) in the
    /// force rows, and the equation `g x y = 0`, g parallel to y (row `row`, scaled by 1 / l).
    fn on_floor(&mut self, cols: Columns, (k, row): (usize, usize), th: f64, l: f64, g: [f64; 2]) {
        let (s, cth) = th.sin_cos();
        let (y, dy) = ([l * s, -l * cth], [l * cth, l * s]);
        for r in 0..self.m {
            self.res[r] += cols.times(y, r);
            self.jac[(r, k)] = cols.times(dy, r);
        }
        // g x y = g0 y1 - g1 y0.
        self.res[row] = (g[0] * y[1] - g[1] * y[0]) / l;
        for r in 0..self.m {
            self.jac[(row, r)] = (cols.at(0, r) * y[1] - cols.at(1, r) * y[0]) / l;
        }
        self.jac[(row, k)] = (g[0] * dy[1] - g[1] * dy[0]) / l;
    }
}

/// The forces, normal and scale of the unknown vector `z`.
fn unpack(t: &DMatrix<f64>, warm: &Warm, z: &DVector<f64>, at: &[usize], scale: f64) -> Warm {
    let m = t.nrows();
    let c: Vec<f64> = (0..m).map(|r| z[r]).collect();
    let y = warm
        .kinds
        .iter()
        .enumerate()
        .map(|(i, k)| match (warm.roles[i], *k) {
            (Role::Dead, _) => [0.0, 0.0],
            (Role::End(tt), Kind::Stuck { mu, .. }) => angle_dir(mu).map(|v| tt * v),
            (Role::Free, Kind::Stuck { mu, .. }) => angle_dir(mu).map(|v| scale * z[at[i]] * v),
            (Role::Free, _) => [scale * z[at[i]], scale * z[at[i] + 1]],
            (Role::Floor, Kind::Floored { floor, .. }) => angle_dir(z[at[i]]).map(|v| floor * v),
            (_, k) => {
                // Sat: full thrust along g_i.
                let g = g_of(t, &c, i);
                let gn = g[0].hypot(g[1]);
                [k.radius() * g[0] / gn, k.radius() * g[1] / gn]
            }
        })
        .collect();
    Warm {
        kinds: warm.kinds.clone(),
        roles: warm.roles.clone(),
        y,
        c,
        rho: scale * z[m],
        c_relaxed: warm.c_relaxed.clone(),
        age: warm.age,
        u_cert: warm.u_cert.clone(),
        certified: warm.certified,
    }
}

/// Whether the multiplier signs of a tracked solution make it a stationary point of the
/// maximisation (the equations give stationarity; the signs say it is not a minimum along a
/// constraint): a stuck propeller at its upper end has `g . d >= 0`, at its lower end `<= 0`;
/// a floored one at its floor `g . y <= 0`. A `Sat` force is along `g` by construction.
pub(crate) fn signs_ok(t: &DMatrix<f64>, w: &Warm) -> bool {
    w.kinds.iter().enumerate().all(|(i, k)| {
        let g = g_of(t, &w.c, i);
        match (w.roles[i], *k) {
            (Role::End(tt), Kind::Stuck { mu, lo, r }) => {
                let gd = g[0] * mu.sin() - g[1] * mu.cos();
                (tt == r && gd >= 0.0) || (tt == lo && gd <= 0.0)
            }
            (Role::Floor, _) => g[0] * w.y[i][0] + g[1] * w.y[i][1] <= 0.0,
            _ => true,
        }
    })
}

/// Solve `(J' J + delta I) x = J' r` by Cholesky (see [`DAMPING`]); `r` is overwritten with
/// x. `work` holds `nz (nz + 1)` entries. `None` if the factorisation breaks down.
fn damped_solve(j: &DMatrix<f64>, r: &mut DVector<f64>, work: &mut [f64]) -> Option<()> {
    let n = j.ncols();
    // a = J' J (lower triangle used), rhs = J' r.
    let (work, rhs) = work.split_at_mut(n * n);
    for a in 0..n {
        for b in 0..=a {
            work[a * n + b] = (0..n).map(|k| j[(k, a)] * j[(k, b)]).sum();
        }
        rhs[a] = (0..n).map(|k| j[(k, a)] * r[k]).sum();
    }
    let top = (0..n).map(|a| work[a * n + a]).fold(0.0, f64::max);
    if !top.is_finite() || top == 0.0 {
        return None;
    }
    let delta = DAMPING * top;
    for a in 0..n {
        work[a * n + a] += delta;
    }
    // In-place Cholesky: lower triangle of `work` becomes L.
    for a in 0..n {
        for b in 0..=a {
            let mut v = work[a * n + b];
            for k in 0..b {
                v -= work[a * n + k] * work[b * n + k];
            }
            if a == b {
                if v <= 0.0 || !v.is_finite() {
                    return None;
                }
                work[a * n + a] = v.sqrt();
            } else {
                work[a * n + b] = v / work[b * n + b];
            }
        }
    }
    // L w = rhs, then L' x = w.
    for a in 0..n {
        let mut v = rhs[a];
        for k in 0..a {
            v -= work[a * n + k] * rhs[k];
        }
        rhs[a] = v / work[a * n + a];
    }
    for a in (0..n).rev() {
        let mut v = rhs[a];
        for k in a + 1..n {
            v -= work[k * n + a] * rhs[k];
        }
        rhs[a] = v / work[a * n + a];
    }
    for a in 0..n {
        r[a] = rhs[a];
    }
    Some(())
}
