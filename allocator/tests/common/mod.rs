//! Shared test data: the paper's effectiveness matrix and independent reference computations.
#![allow(dead_code)]

use allocator::{Allocator, Health, Settings};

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

/// Four healthy propellers.
pub fn healthy() -> Vec<Health> {
    vec![Health::default(); 4]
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

/// The Qp objective 1/2 (T y - F)' W (T y - F) + 1/2 eps |y|^2 (DESIGN.md, Allocation).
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
    /// Stuck at mu: the segment {t d : 0 <= t <= r}, d = (sin mu, -cos mu) (eq 3).
    Stuck(f64, f64),
    /// The disk of radius r cut by the half-plane d . y >= floor (d a unit vector).
    Cap { r: f64, d: [f64; 2], floor: f64 },
}

/// Projection of one propeller's force on its feasible set: the disk of radius r, or for a
/// stuck propeller the segment {t d : 0 <= t <= r} with d = (sin mu, -cos mu) (eq 3).
pub fn project(p: [f64; 2], r: f64, stuck: Option<f64>) -> [f64; 2] {
    match stuck {
        Some(mu) => project_on(p, Set::Stuck(r, mu)),
        None => project_on(p, Set::Disk(r)),
    }
}

/// Projection on a [`Set`]. For a cap, the nearest of the candidates that are feasible: p
/// itself, its projection on the disk, its projection on the cut line, and the two ends of the
/// chord (the projection on a convex set is unique, and it lies inside, on the arc, on the
/// chord, or at a corner, where these are the nearest points).
pub fn project_on(p: [f64; 2], set: Set) -> [f64; 2] {
    match set {
        Set::Stuck(r, mu) => {
            let d = [mu.sin(), -mu.cos()];
            let t = (p[0] * d[0] + p[1] * d[1]).clamp(0.0, r);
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
        .map(|(&r, s)| s.map_or(Set::Disk(r), |mu| Set::Stuck(r, mu)))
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
