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

/// Projection of one propeller's force on its feasible set: the disk of radius r, or for a
/// stuck propeller the segment {t d : 0 <= t <= r} with d = (sin mu, -cos mu) (eq 3).
pub fn project(p: [f64; 2], r: f64, stuck: Option<f64>) -> [f64; 2] {
    match stuck {
        Some(mu) => {
            let d = [mu.sin(), -mu.cos()];
            let t = (p[0] * d[0] + p[1] * d[1]).clamp(0.0, r);
            [t * d[0], t * d[1]]
        }
        None => {
            let norm = p[0].hypot(p[1]);
            if norm <= r {
                p
            } else {
                [p[0] * r / norm, p[1] * r / norm]
            }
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
    let n = radius.len();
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
                project(p, radius[i], stuck[i])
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
