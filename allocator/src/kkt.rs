//! Exact solution of the allocation problem by an active-set method on its optimality (KKT)
//! conditions, used before Clarabel (a shortcut) and after it (to polish its solution).
//!
//! Problem, per propeller i: a dead one is fixed at y_i = 0; a stuck one is y_i = t_i d_i with
//! d_i = (sin mu_i, -cos mu_i) and l_i <= t_i <= r_i (l_i its thrust floor, 0 without a
//! positive offset); any other satisfies |y_i| <= r_i. Objective
//! `1/2 y' P y + q' y` with P positive definite. The problem is convex and, with every r_i > 0,
//! strictly feasible (Slater), so a point that satisfies the KKT conditions is the optimum:
//! - stationarity `P y + q + sum_i nu_i y_i (on block i) +- rho_i d_i = 0` on the free
//!   coordinates (an active disk contributes `nu_i y_i`, an active bound of t_i `+- rho_i`);
//! - primal feasibility; multipliers nu_i, rho_i >= 0; complementarity (a multiplier is nonzero
//!   only on an active constraint).
//!
//! For a fixed guess of the active set, the disk multipliers solve the secular equations
//! `1 / |y_i(nu)| = 1 / r_i` with `y(nu) = -(P + D(nu))^-1 (q + ...)`, by Newton's method (the
//! reciprocal form is nearly linear in nu, as in trust-region solvers). The guess is then
//! corrected (add the most violated constraint, or release the most negative multiplier) a
//! bounded number of times; if that does not settle, the caller uses Clarabel.

use nalgebra::DMatrix;
use smallvec::SmallVec;

/// The small vectors of one solve, stored inline: 8 entries hold the 2n forces of the aerostat's
/// four propellers, so a call makes no heap allocation (at 20-30 thousand instructions a call,
/// allocation was a quarter of the cost). Sized for four, not eight: the solve moves these
/// vectors by value, and the halved copies saved 1.1k of the 48k instructions of a `qp` +
/// `actuator` doStep; a layout with more propellers gets the same results from heap storage.
type Small<T> = SmallVec<[T; 8]>;
/// Per-propeller vectors, inline up to four propellers.
type PerProp<T> = SmallVec<[T; 4]>;
/// The reduced k x k matrices, inline up to k = 8.
type Square = SmallVec<[f64; 64]>;

/// What a propeller may do.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Kind {
    /// Fixed at zero force.
    Dead,
    /// Any force in the disk of radius r.
    Disk { r: f64 },
    /// Force c + t d with lo <= t <= hi, d a unit vector: a stuck propeller (c = 0, d =
    /// (sin mu, -cos mu), t in [0, r]) or a propeller held on the line of its floor cut (see
    /// [`Cut`]): the chord of its disk, both ends on the circle.
    Seg {
        c: [f64; 2],
        d: [f64; 2],
        lo: f64,
        hi: f64,
    },
}

impl Kind {
    /// A stuck propeller: the half-line of direction d from its thrust floor `lo` up to radius
    /// r.
    pub(crate) fn ray(lo: f64, r: f64, d: [f64; 2]) -> Self {
        Kind::Seg {
            c: [0.0, 0.0],
            d,
            lo,
            hi: r,
        }
    }
}

/// Coordinate and length scale of a segment: `t = (y - c) . d` and `hi - lo` (never 0).
fn seg_t(c: [f64; 2], d: [f64; 2], yh: f64, yv: f64) -> f64 {
    (yh - c[0]) * d[0] + (yv - c[1]) * d[1]
}

fn span(lo: f64, hi: f64) -> f64 {
    (hi - lo).max(f64::MIN_POSITIVE)
}

/// Activity of one propeller's constraint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Act {
    Inactive,
    /// On the circle |y| = r (disk) or at t = hi (segment).
    Upper,
    /// At t = lo (segment only).
    Lower,
}

/// Relative tolerance of the KKT checks: stationarity residual, feasibility, multiplier sign.
/// Far above rounding (1e-16 times the condition number of P, about 1e7 here) and far below
/// anything physical (1e-9 of 20 N is 20 nN).
const KKT_TOL: f64 = 1e-9;

/// Convergence of the secular equations: |r_i / |y_i| - 1| below this. The reduced Hessian
/// has a condition number up to about 1e6 (eigenvalues from eps to |T|^2), so y is
/// computed to about 1e-10 relative; a tighter test would chase rounding noise.
const NEWTON_TOL: f64 = 1e-10;

/// Newton steps for the multipliers of one active-set guess.
const NEWTON_STEPS: usize = 60;

/// Solve exactly, starting from the activity guess `guess` (see [`guess`]) and the disk
/// multipliers `nu0` (per propeller; zeros when nothing better is known: Newton then starts
/// from the unconstrained point). Returns y (2n, column order of T) if the KKT conditions are
/// verified, with the gradient and scale they were verified with ([`gradient`] at y).
pub(crate) fn solve(
    p: &DMatrix<f64>,
    q: &[f64],
    kinds: &[Kind],
    guess: &[Act],
    nu0: &[f64],
) -> Option<Verified> {
    let n = kinds.len();
    let mut act: PerProp<Act> = guess.iter().copied().collect();
    // A bound on the number of active-set corrections: each propeller can enter and leave.
    for _ in 0..(3 * n + 3) {
        let sol = solve_active(p, q, kinds, &act, nu0)?;
        let (grad, scale) = gradient(p, q, &sol.y);
        match check(kinds, &act, &sol, &grad, scale) {
            Verdict::Optimal => {
                return Some(Verified {
                    y: sol.y,
                    grad,
                    scale,
                })
            }
            Verdict::Fail => return None,
            Verdict::Add(i, a) | Verdict::Release(i, a) => act[i] = a,
        }
    }
    None
}

/// A verified point of [`solve`]: the forces, and the objective's gradient there with the scale
/// of its terms (from [`gradient`]), which the caller's own tests reuse.
pub(crate) struct Verified {
    pub y: Small<f64>,
    pub grad: Small<f64>,
    pub scale: f64,
}

/// A linear cut on propeller i: its force must satisfy `d . y_i >= floor` (d a unit vector).
/// Two families: a floor cut (floor > 0, d the direction the propeller pointed at the previous
/// call), which with the disk bounds a cap, the convex part of the reachable annulus next to
/// that direction; and a sector edge (floor = 0, d the inward normal of one edge of the
/// rate-limit sector, see [`crate::Allocator::allocate`]). A propeller may have several cuts
/// (its floor cut and its two edges), listed together, in propeller order.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Cut {
    pub i: usize,
    pub d: [f64; 2],
    pub floor: f64,
}

/// What ends one side of a cut's segment: the propeller's circle, or another cut (by index).
#[derive(Clone, Copy, Debug, PartialEq)]
enum End {
    Circle,
    Cut(usize),
}

/// A cut held active: its segment (a [`Kind::Seg`] along the cut line `floor d + t e`, e = d
/// turned by +90 degrees) within the disk of radius r and the propeller's other cuts, and what
/// ends it on each side (lo, hi). `None` if the segment is empty.
fn segment(cuts: &[Cut], h: usize, r: f64) -> Option<(Kind, [End; 2])> {
    let c = &cuts[h];
    let e = [-c.d[1], c.d[0]];
    let w = (r * r - c.floor * c.floor).max(0.0).sqrt();
    let (mut lo, mut hi) = (-w, w);
    let mut ends = [End::Circle, End::Circle];
    let base = [c.floor * c.d[0], c.floor * c.d[1]];
    for (k, o) in cuts.iter().enumerate() {
        if k == h || o.i != c.i {
            continue;
        }
        // o: o.d . (base + t e) >= o.floor, i.e. t a >= b.
        let a = o.d[0] * e[0] + o.d[1] * e[1];
        let b = o.floor - (o.d[0] * base[0] + o.d[1] * base[1]);
        if a > PARALLEL {
            if b / a > lo {
                (lo, ends[0]) = (b / a, End::Cut(k));
            }
        } else if a < -PARALLEL {
            if b / a < hi {
                (hi, ends[1]) = (b / a, End::Cut(k));
            }
        } else if b > 0.0 {
            return None;
        }
    }
    (lo <= hi).then_some((
        Kind::Seg {
            c: base,
            d: e,
            lo,
            hi,
        },
        ends,
    ))
}

/// Two cut lines of one propeller count as parallel when the cosine between one's direction
/// and the other's normal is below this (the allocator never makes such pairs: a sector of
/// half-angle pi/2 is one cut, and edges implied by the floor cut are left out).
const PARALLEL: f64 = 1e-12;

/// Solve exactly with linear cuts on some disk propellers (`kinds[cut.i]` is their `Disk`): an
/// outer active-set loop over the cuts around [`solve`]. At most one cut per propeller is held
/// active as an equality: its propeller is put on the cut's segment (see [`segment`]), solved by
/// [`solve`], whose bound multipliers cover the end of the segment (the circle or a second cut
/// of the propeller: a vertex). The loop then verifies the conditions [`solve`] cannot see: an
/// inactive cut holds (`d . y_i >= floor`), and an active one has a nonnegative multiplier.
/// From stationarity `g_i = rho d - nu y_i + rho_k d_k` (g the gradient of the objective on
/// block i, nu >= 0 the disk multiplier, rho >= 0 the cut's, rho_k >= 0 that of a second cut k
/// at a vertex), so with `y_i = floor d + t e`: at a circle end `nu = -(g_i . e) / t` and
/// `rho = g_i . d + nu floor`; at a vertex with cut k `rho_k = (g_i . e) / (d_k . e)` and
/// `rho = g_i . d - rho_k d_k . d`; inside the segment `rho = g_i . d`. `start` (2n) guesses the
/// activities; the guesses for [`solve`] use `upper` and `lower` as in [`guess`]. Without cuts
/// this is [`solve`].
pub(crate) fn solve_cut(
    p: &DMatrix<f64>,
    q: &[f64],
    kinds: &[Kind],
    cuts: &[Cut],
    start: &[f64],
    (upper, lower): (f64, f64),
    nu0: &[f64],
) -> Option<Vec<f64>> {
    let n = kinds.len();
    let radius = |c: &Cut| match kinds[c.i] {
        Kind::Disk { r } => Some(r),
        _ => None,
    };
    let slack = |c: &Cut, y: &[f64]| c.d[0] * y[c.i] + c.d[1] * y[n + c.i] - c.floor;
    // Per propeller, the index of its active cut: at the start the one with the least slack
    // among those within the fraction `upper` of their radius.
    let mut on: PerProp<Option<usize>> = SmallVec::from_elem(None, n);
    for (j, c) in cuts.iter().enumerate() {
        let s = slack(c, start);
        if s <= upper * radius(c)? && on[c.i].is_none_or(|k| s < slack(&cuts[k], start)) {
            on[c.i] = Some(j);
        }
    }
    let mut point: Small<f64> = start.iter().copied().collect();
    let mut k: PerProp<Kind> = kinds.iter().copied().collect();
    let mut ends: PerProp<[End; 2]> = SmallVec::from_elem([End::Circle; 2], n);
    // Each cut can enter and leave; a few more rounds for the inner loop's own corrections.
    for _ in 0..(2 * cuts.len() + 2) {
        for c in cuts {
            k[c.i] = kinds[c.i];
        }
        for (i, j) in on.iter().enumerate() {
            if let Some(j) = *j {
                (k[i], ends[i]) = segment(cuts, j, radius(&cuts[j])?)?;
            }
        }
        let Verified { y, grad, scale } = solve(p, q, &k, &guess(&k, &point, upper, lower), nu0)?;
        // The most violated inactive cut, else the most negative multiplier of an active one.
        let mut add: Option<(f64, usize)> = None;
        let mut release: Option<(f64, usize)> = None;
        for (j, c) in cuts.iter().enumerate() {
            let r = radius(c)?;
            match on[c.i] {
                Some(h) if h == j => {
                    let rho = cut_multiplier(cuts, j, k[c.i], ends[c.i], &y, &grad, r);
                    if rho < -KKT_TOL * scale && release.is_none_or(|(w, _)| rho < w) {
                        release = Some((rho, j));
                    }
                }
                // Held by the segment of the propeller's active cut.
                Some(_) => {}
                None => {
                    let short = -slack(c, &y) / r;
                    if short > KKT_TOL && add.is_none_or(|(w, _)| short > w) {
                        add = Some((short, j));
                    }
                }
            }
        }
        match (add, release) {
            (None, None) => return Some(y.to_vec()),
            (Some((_, j)), _) => on[cuts[j].i] = Some(j),
            (None, Some((_, j))) => on[cuts[j].i] = None,
        }
        point = y;
    }
    None
}

/// The multiplier rho of the active cut `j` (its propeller on `seg`, ended by `ends`) at y with
/// gradient `grad`; see [`solve_cut`]. `r` is the propeller's radius (the scale of "at an end").
fn cut_multiplier(
    cuts: &[Cut],
    j: usize,
    seg: Kind,
    ends: [End; 2],
    y: &[f64],
    grad: &[f64],
    r: f64,
) -> f64 {
    let n = y.len() / 2;
    let c = &cuts[j];
    let Kind::Seg { lo, hi, d: e, .. } = seg else {
        return f64::NAN;
    };
    let (yh, yv) = (y[c.i], y[n + c.i]);
    let t = e[0] * yh + e[1] * yv;
    let (ge, gd) = (
        grad[c.i] * e[0] + grad[n + c.i] * e[1],
        grad[c.i] * c.d[0] + grad[n + c.i] * c.d[1],
    );
    let end = if (t - hi).abs() <= KKT_TOL * r {
        Some(ends[1])
    } else if (t - lo).abs() <= KKT_TOL * r {
        Some(ends[0])
    } else {
        None
    };
    match end {
        None => gd,
        Some(End::Circle) if t != 0.0 => gd - ge / t * c.floor,
        Some(End::Circle) => gd,
        Some(End::Cut(k)) => {
            let o = &cuts[k];
            let a = o.d[0] * e[0] + o.d[1] * e[1];
            gd - ge / a * (o.d[0] * c.d[0] + o.d[1] * c.d[1])
        }
    }
}

/// Activity guess from a point y: an upper bound is taken as active when y is within the
/// fraction `upper` of it or beyond; a segment's lower bound when t is within the fraction
/// `lower` of its length from lo, or below.
pub(crate) fn guess(kinds: &[Kind], y: &[f64], upper: f64, lower: f64) -> PerProp<Act> {
    let n = kinds.len();
    kinds
        .iter()
        .enumerate()
        .map(|(i, k)| match *k {
            Kind::Dead => Act::Inactive,
            Kind::Disk { r } if y[i].hypot(y[n + i]) >= (1.0 - upper) * r => Act::Upper,
            Kind::Disk { .. } => Act::Inactive,
            Kind::Seg { c, d, lo, hi } => {
                let t = seg_t(c, d, y[i], y[n + i]);
                let len = span(lo, hi);
                if t >= hi - upper * len {
                    Act::Upper
                } else if t <= lo + lower * len {
                    Act::Lower
                } else {
                    Act::Inactive
                }
            }
        })
        .collect()
}

/// Result of one active-set guess.
struct Point {
    y: Small<f64>,
    /// Multiplier of each propeller's active disk constraint (0 otherwise).
    nu: PerProp<f64>,
}

enum Verdict {
    Optimal,
    Fail,
    Add(usize, Act),
    Release(usize, Act),
}

/// Coordinates of the reduced problem `y = B x + y0`.
struct Layout {
    /// Columns of B, sparse: two (row, value) pairs per column; a column with one nonzero has
    /// value 0 in its second pair (which then adds exact zeros).
    basis: Small<[(usize, f64); 2]>,
    /// The fixed part of y (rays at their upper bound).
    y0: Small<f64>,
    /// (propeller, index of its first free variable).
    first: PerProp<(usize, usize)>,
}

/// Per propeller its free variables: disk, two (H, V); inactive segment, one (t); fixed (dead,
/// segment at a bound), none.
fn layout(kinds: &[Kind], act: &[Act]) -> Layout {
    let n = kinds.len();
    let mut basis = Small::new();
    let mut y0: Small<f64> = SmallVec::from_elem(0.0, 2 * n);
    let mut first = PerProp::new();
    for (i, k) in kinds.iter().enumerate() {
        match (*k, act[i]) {
            (Kind::Dead, _) => {}
            (Kind::Disk { .. }, _) => {
                first.push((i, basis.len()));
                basis.push([(i, 1.0), (i, 0.0)]);
                basis.push([(n + i, 1.0), (n + i, 0.0)]);
            }
            (Kind::Seg { c, d, lo, hi }, a) => {
                let t0 = match a {
                    Act::Inactive => {
                        first.push((i, basis.len()));
                        basis.push([(i, d[0]), (n + i, d[1])]);
                        0.0
                    }
                    Act::Upper => hi,
                    Act::Lower => lo,
                };
                y0[i] = c[0] + t0 * d[0];
                y0[n + i] = c[1] + t0 * d[1];
            }
        }
    }
    Layout { basis, y0, first }
}

/// In-place Cholesky factorisation `A = L L'` of the symmetric k x k row-major matrix `a` (the
/// lower triangle is read); false unless positive definite. On return the strict lower
/// triangle holds L, the strict upper triangle L' (so both substitutions read rows), and the
/// diagonal 1 / L_jj (the solves multiply instead of dividing).
fn cholesky(a: &mut [f64], k: usize) -> bool {
    for j in 0..k {
        let rest = &mut a[j * k..];
        let row_j = &mut rest[..k];
        let d = row_j[j] - row_j[..j].iter().map(|v| v * v).sum::<f64>();
        if d.is_nan() || d <= 0.0 {
            return false;
        }
        let inv = 1.0 / d.sqrt();
        row_j[j] = inv;
        // Column j of L below the diagonal, mirrored into row j's upper part (= row j of L').
        for i in j + 1..k {
            let (head, tail) = rest.split_at_mut(k);
            let row_i = &mut tail[(i - j - 1) * k..(i - j) * k];
            let dot: f64 = row_i[..j].iter().zip(&head[..j]).map(|(x, y)| x * y).sum();
            let lij = (row_i[j] - dot) * inv;
            row_i[j] = lij;
            head[i] = lij;
        }
    }
    true
}

/// Solve `L L' x = b` in place, with L from [`cholesky`].
fn cholesky_solve(l: &[f64], k: usize, b: &mut [f64]) {
    for i in 0..k {
        let row = &l[i * k..(i + 1) * k];
        let dot: f64 = row[..i].iter().zip(&b[..i]).map(|(x, y)| x * y).sum();
        b[i] = (b[i] - dot) * row[i];
    }
    for i in (0..k).rev() {
        let row = &l[i * k..(i + 1) * k];
        let dot: f64 = row[i + 1..]
            .iter()
            .zip(&b[i + 1..])
            .map(|(x, y)| x * y)
            .sum();
        b[i] = (b[i] - dot) * row[i];
    }
}

/// Solve `L L' X = B` in place for `m` right-hand sides at once, with L from [`cholesky`]; B is
/// k x m row-major. The inner loop runs over the independent columns: one pass with m
/// independent chains instead of m passes of dependent ones.
fn cholesky_solve_many(l: &[f64], k: usize, b: &mut [f64], m: usize) {
    for i in 0..k {
        let (done, rest) = b.split_at_mut(i * m);
        let row = &mut rest[..m];
        for (lp, bp) in l[i * k..i * k + i].iter().zip(done.chunks_exact(m)) {
            row.iter_mut().zip(bp).for_each(|(x, v)| *x -= lp * v);
        }
        let inv = l[i * k + i];
        row.iter_mut().for_each(|x| *x *= inv);
    }
    for i in (0..k).rev() {
        let (head, tail) = b.split_at_mut((i + 1) * m);
        let row = &mut head[i * m..];
        for (lp, bp) in l[i * k + i + 1..(i + 1) * k]
            .iter()
            .zip(tail.chunks_exact(m))
        {
            row.iter_mut().zip(bp).for_each(|(x, v)| *x -= lp * v);
        }
        let inv = l[i * k + i];
        row.iter_mut().for_each(|x| *x *= inv);
    }
}

/// Solve the small dense system `a x = b` (row-major s x s) in place by Gaussian elimination
/// with partial pivoting (x overwrites b, a is destroyed); false if singular.
fn dense_solve(a: &mut [f64], b: &mut [f64], s: usize) -> bool {
    for c in 0..s {
        let Some(piv) = (c..s).max_by(|&i, &j| a[i * s + c].abs().total_cmp(&a[j * s + c].abs()))
        else {
            return false;
        };
        if a[piv * s + c] == 0.0 || !a[piv * s + c].is_finite() {
            return false;
        }
        if piv != c {
            for j in 0..s {
                a.swap(c * s + j, piv * s + j);
            }
            b.swap(c, piv);
        }
        for i in c + 1..s {
            let f = a[i * s + c] / a[c * s + c];
            for j in c..s {
                a[i * s + j] -= f * a[c * s + j];
            }
            b[i] -= f * b[c];
        }
    }
    for c in (0..s).rev() {
        let mut v = b[c];
        for j in c + 1..s {
            v -= a[c * s + j] * b[j];
        }
        b[c] = v / a[c * s + c];
    }
    true
}

/// Solve the equality-constrained problem of one active-set guess: the reduced problem in the
/// free coordinates, with the active disks' secular equations solved by Newton on their
/// multipliers (started at `nu0`).
fn solve_active(
    p: &DMatrix<f64>,
    q: &[f64],
    kinds: &[Kind],
    act: &[Act],
    nu0: &[f64],
) -> Option<Point> {
    let lay = layout(kinds, act);
    let (h, g) = reduced(p, q, &lay);
    // Active disks: (propeller, reduced column of its H coordinate, radius).
    let disks: PerProp<(usize, usize, f64)> = lay
        .first
        .iter()
        .filter_map(|&(i, c)| match (kinds[i], act[i]) {
            (Kind::Disk { r }, Act::Upper) => Some((i, c, r)),
            _ => None,
        })
        .collect();
    let nu: PerProp<f64> = disks.iter().map(|&(i, _, _)| nu0[i].max(0.0)).collect();
    let (x, nu) = Secular::new(&h, &g, &disks).solve(nu)?;
    Some(assemble(lay, &x, &disks, &nu, kinds.len()))
}

/// The reduced Hessian `h = B' P B` (row-major) and gradient `g = B' (P y0 + q)`.
fn reduced(p: &DMatrix<f64>, q: &[f64], lay: &Layout) -> (Square, Small<f64>) {
    let (basis, y0) = (&lay.basis, &lay.y0);
    let nv = y0.len();
    let k = basis.len();
    // P column-major (nv x nv): entry (r, c) at r + c nv, read from the slice directly.
    let ps = p.as_slice();
    let at = |r: usize, c: usize| ps[r + c * nv];
    let py0: Small<f64> = (0..nv)
        .map(|r| q[r] + (0..nv).map(|c| at(r, c) * y0[c]).sum::<f64>())
        .collect();
    let mut h: Square = SmallVec::from_elem(0.0, k * k);
    for (a, ca) in basis.iter().enumerate() {
        for (b, cb) in basis.iter().enumerate() {
            h[a * k + b] = ca
                .iter()
                .map(|&(ia, va)| cb.iter().map(|&(ib, vb)| va * vb * at(ia, ib)).sum::<f64>())
                .sum();
        }
    }
    let g = basis
        .iter()
        .map(|c| c.iter().map(|&(i, v)| v * py0[i]).sum())
        .collect();
    (h, g)
}

/// `y = B x + y0`, active disks put on their circles exactly, multipliers per propeller.
fn assemble(lay: Layout, x: &[f64], disks: &[(usize, usize, f64)], nu: &[f64], n: usize) -> Point {
    let mut y = lay.y0;
    for (c, col) in lay.basis.iter().enumerate() {
        for &(i, v) in col {
            y[i] += v * x[c];
        }
    }
    let mut nu_full: PerProp<f64> = SmallVec::from_elem(0.0, n);
    for (j, &(i, _, r)) in disks.iter().enumerate() {
        nu_full[i] = nu[j];
        if nu[j] == 0.0 {
            continue;
        }
        // Put the point on its circle exactly (a relative change below 1e-10).
        let nrm = y[i].hypot(y[n + i]);
        if nrm > 0.0 {
            y[i] *= r / nrm;
            y[n + i] *= r / nrm;
        }
    }
    Point { y, nu: nu_full }
}

/// Newton on the secular equations `1/|x_j(nu)| - 1/r_j = 0` of the active disks, where
/// `x(nu)` solves `(h + sum nu_j E_j) x = -g`, with its scratch reused by every step.
struct Secular<'a> {
    h: &'a [f64],
    g: &'a [f64],
    disks: &'a [(usize, usize, f64)],
    k: usize,
    /// Cholesky factor of the current matrix.
    l: Square,
    /// The current solution.
    x: Small<f64>,
    /// Disks whose multiplier is not frozen.
    live: PerProp<usize>,
    /// |x_j| of every disk.
    norms: PerProp<f64>,
    /// Residuals of the live disks, then the Newton step.
    phi: PerProp<f64>,
    /// Right-hand sides `E_b x` (k x live, row-major), then `M^-1 E_b x`.
    e: Square,
    /// The Jacobian over the live disks.
    jac: Small<f64>,
}

impl<'a> Secular<'a> {
    fn new(h: &'a [f64], g: &'a [f64], disks: &'a [(usize, usize, f64)]) -> Self {
        let (k, s) = (g.len(), disks.len());
        Self {
            h,
            g,
            disks,
            k,
            l: SmallVec::from_elem(0.0, k * k),
            x: SmallVec::from_elem(0.0, k),
            live: PerProp::new(),
            norms: SmallVec::from_elem(0.0, s),
            phi: PerProp::new(),
            e: Square::new(),
            jac: Small::new(),
        }
    }

    /// Solves for the multipliers from `nu`; returns the solution and the multipliers.
    fn solve(mut self, mut nu: PerProp<f64>) -> Option<(Small<f64>, PerProp<f64>)> {
        let s = self.disks.len();
        // A multiplier that Newton pushes below 0 twice in a row is frozen at 0: its disk is
        // then inactive at the solution (checked by the caller), and Newton continues on the
        // others.
        let mut frozen: PerProp<bool> = SmallVec::from_elem(false, s);
        let mut clamps: PerProp<u8> = SmallVec::from_elem(0, s);
        for step in 0..=NEWTON_STEPS {
            if !self.solve_at(&nu) {
                return None;
            }
            self.live.clear();
            self.live.extend((0..s).filter(|&j| !frozen[j]));
            if self.live.is_empty() || self.residuals()? {
                break;
            }
            if step == NEWTON_STEPS || !self.newton_step() {
                return None;
            }
            for (&j, dn) in self.live.iter().zip(&self.phi) {
                if nu[j] + dn < 0.0 {
                    nu[j] = 0.0;
                    clamps[j] += 1;
                    frozen[j] = clamps[j] >= 2;
                } else {
                    nu[j] += dn;
                    clamps[j] = 0;
                }
            }
        }
        Some((self.x, nu))
    }

    /// Factors `h + sum nu_j E_j` and solves for x; false unless positive definite.
    fn solve_at(&mut self, nu: &[f64]) -> bool {
        let k = self.k;
        self.l.copy_from_slice(self.h);
        for (j, &(_, c, _)) in self.disks.iter().enumerate() {
            self.l[c * k + c] += nu[j];
            self.l[(c + 1) * k + c + 1] += nu[j];
        }
        if !cholesky(&mut self.l, k) {
            return false;
        }
        for (xi, gi) in self.x.iter_mut().zip(self.g) {
            *xi = -gi;
        }
        cholesky_solve(&self.l, k, &mut self.x);
        true
    }

    /// The secular residuals of the live disks; whether they all vanish (None if some live
    /// disk's point is at the origin, where the equation has no solution).
    fn residuals(&mut self) -> Option<bool> {
        let x = &self.x;
        for (nrm, &(_, c, _)) in self.norms.iter_mut().zip(self.disks) {
            *nrm = x[c].hypot(x[c + 1]);
        }
        if self.live.iter().any(|&j| self.norms[j] == 0.0) {
            return None;
        }
        let (norms, disks) = (&self.norms, self.disks);
        self.phi.clear();
        self.phi
            .extend(self.live.iter().map(|&j| 1.0 / norms[j] - 1.0 / disks[j].2));
        Some(
            self.live
                .iter()
                .zip(&self.phi)
                .all(|(&j, &f)| (f * disks[j].2).abs() <= NEWTON_TOL),
        )
    }

    /// One Newton step: `J delta = -phi` solved in place (phi becomes delta), with
    /// `J_ab = d(1/|x_a|)/d nu_b = (1/|x_a|^3) x_a' (M^-1 E_b x)_a` over the live disks, all
    /// `M^-1 E_b x` from one multi-right-hand-side solve. False if J is singular.
    fn newton_step(&mut self) -> bool {
        let (k, x, disks) = (self.k, &self.x, self.disks);
        let sl = self.live.len();
        self.e.clear();
        self.e.resize(k * sl, 0.0);
        for (bi, &jb) in self.live.iter().enumerate() {
            let cb = disks[jb].1;
            self.e[cb * sl + bi] = x[cb];
            self.e[(cb + 1) * sl + bi] = x[cb + 1];
        }
        cholesky_solve_many(&self.l, k, &mut self.e, sl);
        self.jac.clear();
        for &ja in &self.live {
            let ca = disks[ja].1;
            let cube = self.norms[ja].powi(3);
            let e = &self.e;
            self.jac
                .extend((0..sl).map(|bi| {
                    (x[ca] * e[ca * sl + bi] + x[ca + 1] * e[(ca + 1) * sl + bi]) / cube
                }));
        }
        self.phi.iter_mut().for_each(|v| *v = -*v);
        dense_solve(&mut self.jac, &mut self.phi, sl)
    }
}

/// Verify the KKT conditions at `pt`; otherwise say which constraint to add or release.
/// `grad` and `scale` are [`gradient`] at `pt.y`.
fn check(kinds: &[Kind], act: &[Act], pt: &Point, grad: &[f64], scale: f64) -> Verdict {
    let n = kinds.len();
    let mut worst_violation: Option<(f64, usize, Act)> = None;
    let mut worst_multiplier: Option<(f64, usize)> = None;
    let mut stationary = true;
    for (i, k) in kinds.iter().enumerate() {
        let gi = [grad[i], grad[n + i]];
        let yi = [pt.y[i], pt.y[n + i]];
        match (*k, act[i]) {
            (Kind::Dead, _) => {}
            (Kind::Disk { r }, Act::Inactive) => {
                let nrm = yi[0].hypot(yi[1]);
                if nrm > r * (1.0 + KKT_TOL) {
                    note_worst(&mut worst_violation, (nrm - r) / r, i, Act::Upper);
                }
                stationary &= gi[0].abs().max(gi[1].abs()) <= KKT_TOL * scale;
            }
            (Kind::Disk { r }, _) => {
                // A frozen multiplier (0): the disk is inactive at this point and must hold it;
                // if it does not, Newton lost its way and the answer is refused.
                let nu = pt.nu[i];
                if nu == 0.0 && yi[0].hypot(yi[1]) > r * (1.0 + KKT_TOL) {
                    return Verdict::Fail;
                }
                let res = (gi[0] + nu * yi[0]).abs().max((gi[1] + nu * yi[1]).abs());
                stationary &= res <= KKT_TOL * scale;
            }
            (Kind::Seg { c, d, lo, hi }, a) => {
                let t = seg_t(c, d, yi[0], yi[1]);
                let gt = gi[0] * d[0] + gi[1] * d[1];
                let len = span(lo, hi);
                match a {
                    Act::Inactive => {
                        if t > hi + KKT_TOL * len {
                            note_worst(&mut worst_violation, (t - hi) / len, i, Act::Upper);
                        } else if t < lo - KKT_TOL * len {
                            note_worst(&mut worst_violation, (lo - t) / len, i, Act::Lower);
                        }
                        stationary &= gt.abs() <= KKT_TOL * scale;
                    }
                    // At t = hi the multiplier is -gt; at t = lo it is gt; both must be >= 0.
                    Act::Upper if gt > KKT_TOL * scale => {
                        note_worst_mult(&mut worst_multiplier, -gt, i)
                    }
                    Act::Lower if gt < -KKT_TOL * scale => {
                        note_worst_mult(&mut worst_multiplier, gt, i)
                    }
                    _ => {}
                }
            }
        }
    }
    if let Some((_, i, a)) = worst_violation {
        return Verdict::Add(i, a);
    }
    if let Some((_, i)) = worst_multiplier {
        return Verdict::Release(i, Act::Inactive);
    }
    if !stationary {
        // Only an ill-conditioned reduced solve gets here: refuse rather than claim optimality.
        return Verdict::Fail;
    }
    Verdict::Optimal
}

/// The objective's gradient `P y + q` and the scale of its terms, `max |q| + max |P |y||` (a
/// floor of the smallest positive number), for the relative KKT tests. The products are summed
/// column by column, in the order of a matrix-vector product. The aerostat's four propellers
/// (nv = 8) take a fixed-size copy of the same loops, which the compiler unrolls: the same
/// operations in the same order, so the same bits.
fn gradient(p: &DMatrix<f64>, q: &[f64], y: &[f64]) -> (Small<f64>, f64) {
    if q.len() == 8 {
        return gradient_fixed::<8>(p, q, y);
    }
    let nv = q.len();
    let mut grad: Small<f64> = SmallVec::from_elem(0.0, nv);
    let mut size: Small<f64> = SmallVec::from_elem(0.0, nv);
    let scale = gradient_loops(p, q, y, &mut grad, &mut size);
    (grad, scale)
}

/// [`gradient`] for `NV` variables.
fn gradient_fixed<const NV: usize>(p: &DMatrix<f64>, q: &[f64], y: &[f64]) -> (Small<f64>, f64) {
    let (mut grad, mut size) = ([0.0; NV], [0.0; NV]);
    let scale = gradient_loops(p, &q[..NV], y, &mut grad, &mut size);
    (Small::from_slice(&grad), scale)
}

/// The loops of [`gradient`] into `grad` and `size` (zeros, `q.len()` entries each); returns the
/// scale.
#[inline(always)]
fn gradient_loops(
    p: &DMatrix<f64>,
    q: &[f64],
    y: &[f64],
    grad: &mut [f64],
    size: &mut [f64],
) -> f64 {
    let nv = q.len();
    // P is stored column-major: column c is the slice c nv .. (c + 1) nv.
    for (col, &yc) in p.as_slice().chunks_exact(nv).zip(y) {
        let ya = yc.abs();
        for ((g, s), &pr) in grad.iter_mut().zip(size.iter_mut()).zip(col) {
            *g += yc * pr;
            *s += ya * pr;
        }
    }
    let mut q_max: f64 = 0.0;
    let mut p_max: f64 = 0.0;
    for r in 0..nv {
        grad[r] += q[r];
        q_max = q_max.max(q[r].abs());
        p_max = p_max.max(size[r].abs());
    }
    q_max + p_max + f64::MIN_POSITIVE
}

fn note_worst(slot: &mut Option<(f64, usize, Act)>, amount: f64, i: usize, a: Act) {
    if slot.is_none_or(|(w, _, _)| amount > w) {
        *slot = Some((amount, i, a));
    }
}

fn note_worst_mult(slot: &mut Option<(f64, usize)>, value: f64, i: usize) {
    if slot.is_none_or(|(w, _)| value < w) {
        *slot = Some((value, i));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A = L L' for a chosen lower-triangular L (3 x 3), so the factor and solutions are known.
    fn known() -> (Vec<f64>, [[f64; 3]; 3]) {
        let l = [[2.0, 0.0, 0.0], [1.0, 3.0, 0.0], [-1.0, 0.5, 1.5]];
        let mut a = vec![0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                a[i * 3 + j] = (0..3).map(|p| l[i][p] * l[j][p]).sum();
            }
        }
        (a, l)
    }

    #[test]
    fn cholesky_recovers_the_factor_and_its_layout() {
        let (mut a, l) = known();
        assert!(cholesky(&mut a, 3));
        for i in 0..3 {
            assert!(
                (a[i * 3 + i] - 1.0 / l[i][i]).abs() < 1e-15,
                "inverse diagonal {i}"
            );
            for j in 0..i {
                assert!((a[i * 3 + j] - l[i][j]).abs() < 1e-15, "L[{i}][{j}]");
                assert!((a[j * 3 + i] - l[i][j]).abs() < 1e-15, "L'[{j}][{i}]");
            }
        }
    }

    #[test]
    fn solves_match_a_chosen_solution_one_or_many_at_a_time() {
        let (a, _) = known();
        let xs = [[1.0, -2.0, 0.5], [0.0, 4.0, -3.0]];
        let rhs = |x: &[f64; 3]| -> Vec<f64> {
            (0..3)
                .map(|i| (0..3).map(|j| a[i * 3 + j] * x[j]).sum())
                .collect()
        };
        let mut l = a.clone();
        assert!(cholesky(&mut l, 3));
        // Two right-hand sides at once, k x m row-major.
        let (b0, b1) = (rhs(&xs[0]), rhs(&xs[1]));
        let mut many: Vec<f64> = (0..3).flat_map(|i| [b0[i], b1[i]]).collect();
        cholesky_solve_many(&l, 3, &mut many, 2);
        for (c, x) in xs.iter().enumerate() {
            let mut one = rhs(x);
            cholesky_solve(&l, 3, &mut one);
            for i in 0..3 {
                assert!((one[i] - x[i]).abs() < 1e-14, "single rhs {c}, entry {i}");
                assert!(
                    (many[i * 2 + c] - x[i]).abs() < 1e-14,
                    "multi rhs {c}, entry {i}"
                );
            }
        }
    }

    /// A sector of half-angle delta around d = (0, -1) with a floor cut `d . y >= f`, edges at
    /// -delta (inward normal (cos, sin)(-delta)) and +delta (inward normal -(cos, sin)(delta)):
    /// the floor chord runs between the two edges, `|s| <= f tan delta`; the edge at +delta is
    /// the ray of direction (sin delta, -cos delta) from the floor line (`t cos delta = f`) out
    /// to the circle.
    #[test]
    fn segments_end_at_the_other_cuts_of_their_propeller() {
        let (delta, f, r): (f64, f64, f64) = (0.4, 2.0, 10.0);
        let (sd, cd) = delta.sin_cos();
        let cuts = [
            Cut {
                i: 0,
                d: [0.0, -1.0],
                floor: f,
            },
            Cut {
                i: 0,
                d: [cd, -sd],
                floor: 0.0,
            },
            Cut {
                i: 0,
                d: [-cd, -sd],
                floor: 0.0,
            },
        ];
        let (Kind::Seg { c, d, lo, hi }, ends) = segment(&cuts, 0, r).unwrap() else {
            panic!("not a segment")
        };
        assert_eq!(c, [0.0, -f]);
        assert!((lo + f * sd / cd).abs() < 1e-14 && (hi - f * sd / cd).abs() < 1e-14);
        assert_eq!(ends, [End::Cut(1), End::Cut(2)]);
        // The chord runs along e = d turned by +90 degrees, (1, 0).
        assert_eq!(d, [1.0, 0.0]);
        // Edge 2, the ray at +delta: which end is which depends on the line's orientation;
        // check them by the points they give.
        let (Kind::Seg { c, d, lo, hi }, ends) = segment(&cuts, 2, r).unwrap() else {
            panic!("not a segment")
        };
        let at = |t: f64| [c[0] + t * d[0], c[1] + t * d[1]];
        let (near, far) = if ends[0] == End::Circle {
            (at(hi), at(lo))
        } else {
            (at(lo), at(hi))
        };
        assert!(ends.contains(&End::Cut(0)) && ends.contains(&End::Circle));
        assert!((near[1] + f).abs() < 1e-12, "on the floor line: {near:?}");
        assert!(
            (far[0].hypot(far[1]) - r).abs() < 1e-12,
            "on the circle: {far:?}"
        );
        assert!(
            (near[0] / near[1] + sd / cd).abs() < 1e-12,
            "at +delta: {near:?}"
        );
        // A floor beyond the disk leaves no segment.
        let high = [Cut {
            i: 0,
            d: [0.0, -1.0],
            floor: 2.0 * r,
        }];
        assert!(segment(&[high[0], cuts[1]], 1, r).is_none());
    }

    #[test]
    fn cholesky_refuses_an_indefinite_matrix() {
        // Eigenvalues 3 and -1.
        let mut a = vec![1.0, 2.0, 2.0, 1.0];
        assert!(!cholesky(&mut a, 2));
    }

    #[test]
    fn dense_solve_pivots_and_detects_singularity() {
        // A zero leading entry needs the row swap; solution (1, 2).
        let (mut a, mut b) = (vec![0.0, 1.0, 2.0, 1.0], vec![2.0, 4.0]);
        assert!(dense_solve(&mut a, &mut b, 2));
        assert!((b[0] - 1.0).abs() < 1e-15 && (b[1] - 2.0).abs() < 1e-15);
        let (mut a, mut b) = (vec![1.0, 2.0, 2.0, 4.0], vec![1.0, 2.0]);
        assert!(!dense_solve(&mut a, &mut b, 2));
    }
}
