//! Shared test data: the paper's effectiveness matrix, health records, independent reference
//! computations, and the checks several test files make (bad input, optimality against the
//! reference).
#![allow(dead_code)]

use std::fmt::Debug;

use allocator::{AllocError, AllocStatus, Allocation, Allocator, Health, Settings};

/// Hull radius R_p of the paper, m (Table 1).
pub const RP: f64 = 2.81;

/// The paper's T (eq 4), columns [f1H..f4H, f1V..f4V], rows Fx, Fy, Fz, Mpsi.
pub fn paper_t() -> Vec<Vec<f64>> {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    vec![
        vec![s, s, -s, -s, 0.0, 0.0, 0.0, 0.0],
        vec![-s, s, s, -s, 0.0, 0.0, 0.0, 0.0],
        vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0],
        vec![-RP, -RP, -RP, -RP, 0.0, 0.0, 0.0, 0.0],
    ]
}

/// Allocator on the paper's T with default settings (W = I, f_max = 20 N).
pub fn paper_allocator() -> Allocator {
    Allocator::new(&paper_t(), Settings::builder(4, 4).build().unwrap()).unwrap()
}

/// Allocator on the paper's T with the given settings.
pub fn allocator_with(settings: Settings) -> Allocator {
    Allocator::new(&paper_t(), settings).unwrap()
}

/// Both `Qp` paths on the paper's T: the KKT shortcut and Clarabel (shortcut off, polished).
pub fn both_paths() -> [Allocator; 2] {
    [
        paper_allocator(),
        allocator_with(Settings::builder(4, 4).shortcut(false).build().unwrap()),
    ]
}

/// Four healthy propellers.
pub fn healthy() -> Vec<Health> {
    vec![Health::default(); 4]
}

/// A dead propeller: efficiency loss e = 1 (eq 12), so it produces nothing.
pub fn dead() -> Health {
    Health {
        e: 1.0,
        ..Health::default()
    }
}

/// A propeller whose servo is stuck at `mu` (eq 7).
pub fn stuck(mu: f64) -> Health {
    Health {
        stuck: Some(mu),
        ..Health::default()
    }
}

/// T y for y given per propeller.
pub fn apply_t(t: &[Vec<f64>], y: &[[f64; 2]]) -> Vec<f64> {
    let n = y.len();
    t.iter()
        .map(|row| {
            (0..n)
                .map(|i| row[i] * y[i][0] + row[n + i] * y[i][1])
                .sum()
        })
        .collect()
}

/// The Qp objective 1/2 (T y - F)' W (T y - F) + 1/2 eps |y|^2 (`docs/architecture.md`,
/// Allocation).
pub fn objective(t: &[Vec<f64>], w: &[f64], eps: f64, demand: &[f64], y: &[[f64; 2]]) -> f64 {
    let ty = apply_t(t, y);
    let fit: f64 = ty
        .iter()
        .zip(demand)
        .zip(w)
        .map(|((a, f), w)| w * (a - f) * (a - f))
        .sum();
    let effort: f64 = y.iter().map(|p| p[0] * p[0] + p[1] * p[1]).sum();
    0.5 * fit + 0.5 * eps * effort
}

/// Weighted error sqrt((T y - F)' W (T y - F)).
pub fn weighted_error(t: &[Vec<f64>], w: &[f64], demand: &[f64], y: &[[f64; 2]]) -> f64 {
    let ty = apply_t(t, y);
    ty.iter()
        .zip(demand)
        .zip(w)
        .map(|((a, f), w)| w * (a - f) * (a - f))
        .sum::<f64>()
        .sqrt()
}

/// One propeller's feasible set in the reference solver.
#[derive(Clone, Copy, Debug)]
pub enum Set {
    /// The disk of radius r.
    Disk(f64),
    /// Stuck at mu: the segment {t d : floor <= t <= r}, d = (sin mu, -cos mu) (eq 3; the
    /// floor `(1 - e) df^+` of a positive thrust offset, 0 without one).
    Stuck { floor: f64, r: f64, mu: f64 },
    /// The disk of radius r cut by the half-plane d . y >= floor (d a unit vector).
    Cap { r: f64, d: [f64; 2], floor: f64 },
}

/// Projection of one propeller's force on its feasible set: the disk of radius r, or for a
/// stuck propeller the segment {t d : 0 <= t <= r} with d = (sin mu, -cos mu) (eq 3).
pub fn project(p: [f64; 2], r: f64, stuck: Option<f64>) -> [f64; 2] {
    match stuck {
        Some(mu) => project_on(p, Set::Stuck { floor: 0.0, r, mu }),
        None => project_on(p, Set::Disk(r)),
    }
}

/// Projection on a [`Set`]. For a cap, the nearest of the candidates that are feasible: p
/// itself, its projection on the disk, its projection on the cut line, and the two ends of the
/// chord (the projection on a convex set is unique, and it lies inside, on the arc, on the
/// chord, or at a corner, where these are the nearest points).
pub fn project_on(p: [f64; 2], set: Set) -> [f64; 2] {
    match set {
        Set::Stuck { floor, r, mu } => {
            let d = [mu.sin(), -mu.cos()];
            let t = (p[0] * d[0] + p[1] * d[1]).clamp(floor, r);
            [t * d[0], t * d[1]]
        }
        Set::Disk(r) => {
            let norm = p[0].hypot(p[1]);
            if norm <= r {
                p
            } else {
                [p[0] * r / norm, p[1] * r / norm]
            }
        }
        Set::Cap { r, d, floor } => {
            let e = [-d[1], d[0]];
            let w = (r * r - floor * floor).sqrt();
            let on_line = |t: f64| [floor * d[0] + t * e[0], floor * d[1] + t * e[1]];
            let t = p[0] * e[0] + p[1] * e[1];
            let feasible = |y: [f64; 2]| {
                y[0].hypot(y[1]) <= r * (1.0 + 1e-12)
                    && y[0] * d[0] + y[1] * d[1] >= floor * (1.0 - 1e-12)
            };
            let candidates = [
                p,
                project_on(p, Set::Disk(r)),
                on_line(t.clamp(-w, w)),
                on_line(w),
                on_line(-w),
            ];
            let dist = |y: &[f64; 2]| (y[0] - p[0]).hypot(y[1] - p[1]);
            candidates
                .into_iter()
                .filter(|y| feasible(*y))
                .min_by(|a, b| dist(a).total_cmp(&dist(b)))
                .unwrap_or(on_line(0.0))
        }
    }
}

/// Independent reference: accelerated projected gradient (FISTA) on the Qp objective over the
/// product of per-propeller sets (radius r_i, stuck angle), run to convergence.
/// Step 1/L with L = ||T' W T||_F + eps, an upper bound of the largest Hessian eigenvalue.
pub fn projected_gradient(
    t: &[Vec<f64>],
    w: &[f64],
    eps: f64,
    demand: &[f64],
    radius: &[f64],
    stuck: &[Option<f64>],
    iterations: usize,
) -> Vec<[f64; 2]> {
    let sets: Vec<Set> = radius
        .iter()
        .zip(stuck)
        .map(|(&r, s)| s.map_or(Set::Disk(r), |mu| Set::Stuck { floor: 0.0, r, mu }))
        .collect();
    projected_gradient_on(t, w, eps, demand, &sets, iterations)
}

/// [`projected_gradient`] over any per-propeller [`Set`]s.
pub fn projected_gradient_on(
    t: &[Vec<f64>],
    w: &[f64],
    eps: f64,
    demand: &[f64],
    sets: &[Set],
    iterations: usize,
) -> Vec<[f64; 2]> {
    let n = sets.len();
    let m = t.len();
    // Hessian H = T' W T + eps I, gradient H y - T' W F.
    let col = |j: usize| -> Vec<f64> { (0..m).map(|r| t[r][j]).collect() };
    let h: Vec<Vec<f64>> = (0..2 * n)
        .map(|j| {
            (0..2 * n)
                .map(|k| {
                    let (cj, ck) = (col(j), col(k));
                    let diag = if j == k { eps } else { 0.0 };
                    (0..m).map(|r| w[r] * cj[r] * ck[r]).sum::<f64>() + diag
                })
                .collect()
        })
        .collect();
    let g0: Vec<f64> = (0..2 * n)
        .map(|j| -(0..m).map(|r| w[r] * t[r][j] * demand[r]).sum::<f64>())
        .collect();
    let lip = h.iter().flatten().map(|v| v * v).sum::<f64>().sqrt();
    let flat = |y: &[[f64; 2]]| -> Vec<f64> {
        let mut v: Vec<f64> = y.iter().map(|p| p[0]).collect();
        v.extend(y.iter().map(|p| p[1]));
        v
    };
    let mut x = vec![[0.0; 2]; n];
    let mut z = x.clone();
    let mut tk = 1.0_f64;
    for _ in 0..iterations {
        let zf = flat(&z);
        let grad: Vec<f64> = (0..2 * n)
            .map(|j| (0..2 * n).map(|k| h[j][k] * zf[k]).sum::<f64>() + g0[j])
            .collect();
        let x_new: Vec<[f64; 2]> = (0..n)
            .map(|i| {
                let p = [zf[i] - grad[i] / lip, zf[n + i] - grad[n + i] / lip];
                project_on(p, sets[i])
            })
            .collect();
        let t_new = 0.5 * (1.0 + (1.0 + 4.0 * tk * tk).sqrt());
        let beta = (tk - 1.0) / t_new;
        z = (0..n)
            .map(|i| {
                [
                    x_new[i][0] + beta * (x_new[i][0] - x[i][0]),
                    x_new[i][1] + beta * (x_new[i][1] - x[i][1]),
                ]
            })
            .collect();
        x = x_new;
        tk = t_new;
    }
    x
}

/// Propeller `i` of `r` gets no thrust command and produces no force, exactly (a dead one).
pub fn assert_no_thrust(r: &Allocation, i: usize) {
    assert_eq!(r.f_cmd[i], 0.0, "f_cmd[{i}]");
    assert_eq!(r.y[i], [0.0, 0.0], "y[{i}]");
}

/// `r` is a `Qp` optimum (proven `Exact` or `Solved`) whose objective `j` lies within `gap` of
/// the objective `j_ref` of the converged reference ([`projected_gradient_on`], `gap` the bound
/// on its own objective gap): above, `r` is not optimal; below (beyond rounding), not feasible.
pub fn assert_matches_reference(r: &Allocation, j: f64, j_ref: f64, gap: f64, case: impl Debug) {
    assert!(
        matches!(r.status, AllocStatus::Exact | AllocStatus::Solved),
        "{:?}",
        r.status
    );
    assert!(j <= j_ref + gap, "{case:?}: qp {j} > reference {j_ref}");
    assert!(
        j >= j_ref - gap - 1e-9 * j_ref,
        "{case:?}: qp {j} << reference {j_ref}"
    );
}

/// The error of a call that must be refused.
fn refused<T: Debug>(result: Result<T, AllocError>) -> AllocError {
    match result {
        Err(e) => e,
        Ok(v) => panic!("accepted: {v:?}"),
    }
}

/// Health records that each break one rule of `Health` (e in [0, 1], every field finite),
/// with the field the error must name.
pub fn bad_health() -> Vec<(Health, &'static str)> {
    type Break = fn(&mut Health);
    let cases: [(Break, &str); 8] = [
        (|h| h.e = 1.5, "e"),
        (|h| h.e = -0.1, "e"),
        (|h| h.e = f64::NAN, "e"),
        (|h| h.df = f64::NAN, "df"),
        (|h| h.df = f64::INFINITY, "df"),
        (|h| h.dmu = f64::NAN, "dmu"),
        (|h| h.dmu = f64::INFINITY, "dmu"),
        (|h| h.stuck = Some(f64::NAN), "stuck"),
    ];
    cases
        .into_iter()
        .map(|(change, field)| {
            let mut h = Health::default();
            change(&mut h);
            (h, field)
        })
        .collect()
}

/// `call` (a demand and the health of four propellers, on the paper's 4 axes) refuses a demand
/// of the wrong length or with a non-finite entry, and health of the wrong length, with the
/// error naming the field, the axis and the lengths.
pub fn assert_refuses_bad_demand<T: Debug>(
    mut call: impl FnMut(&[f64], &[Health]) -> Result<T, AllocError>,
) {
    let h = healthy();
    assert_eq!(
        refused(call(&[1.0, 0.0, 0.0], &h)),
        AllocError::Length {
            field: "demand",
            expected: 4,
            got: 3
        }
    );
    for (axis, value) in [(1, f64::NAN), (2, f64::INFINITY), (0, f64::NEG_INFINITY)] {
        let mut d = [0.0; 4];
        d[axis] = value;
        match refused(call(&d, &h)) {
            AllocError::Demand { axis: a, .. } => assert_eq!(a, axis, "{value}"),
            other => panic!("demand[{axis}] = {value}: {other:?}"),
        }
    }
    for n in [2, 3] {
        assert_eq!(
            refused(call(&[1.0; 4], &h[..n])),
            AllocError::Length {
                field: "health",
                expected: 4,
                got: n
            }
        );
    }
}

/// `call` (the health of four propellers) refuses each of [`bad_health`] at propeller 2 with a
/// health error naming propeller 2 and the field.
pub fn assert_refuses_bad_health<T: Debug>(
    mut call: impl FnMut(&[Health]) -> Result<T, AllocError>,
) {
    for (bad, name) in bad_health() {
        let mut h = healthy();
        h[2] = bad;
        match refused(call(&h)) {
            AllocError::Health {
                propeller, field, ..
            } => assert_eq!((propeller, field), (2, name)),
            other => panic!("{name}: expected a health error, got {other:?}"),
        }
    }
}

/// `new` (an effectiveness matrix for the paper's 4 axes and 4 propellers) refuses a row of 7
/// columns, a non-finite entry and a missing row, with the error naming the row, the column and
/// the lengths.
pub fn assert_refuses_bad_effectiveness<T: Debug>(
    mut new: impl FnMut(&[Vec<f64>]) -> Result<T, AllocError>,
) {
    for row in [1, 2] {
        let mut t = paper_t();
        t[row].pop();
        assert_eq!(
            refused(new(&t)),
            AllocError::EffectivenessRow {
                row,
                expected: 8,
                got: 7
            }
        );
    }
    for (row, value) in [(1, f64::INFINITY), (3, f64::NAN)] {
        let mut t = paper_t();
        t[row][5] = value;
        match refused(new(&t)) {
            AllocError::EffectivenessEntry { row: r, col, .. } => assert_eq!((r, col), (row, 5)),
            other => panic!("effectiveness[{row}][5] = {value}: {other:?}"),
        }
    }
    assert_eq!(
        refused(new(&paper_t()[..3])),
        AllocError::Length {
            field: "effectiveness",
            expected: 4,
            got: 3
        }
    );
}
