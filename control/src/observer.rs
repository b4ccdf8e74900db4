//! The thrust-offset observer of eq (18)-(21).
//!
//! The paper's observer (eq 18) reads the thrust offsets off the acceleration residual,
//! `d = (T S_f)^-1 M (Xdot_r - Xdot)`, after the measured angle offsets have been taken out,
//! and low-pass filters it, `d_hat' = -P d_hat + P d`. This implementation does the same
//! without linearising in the angle offsets:
//!
//! 1. the measured body acceleration `Xdot_r` and the nominal model give the measured direct
//!    thrust force `F = M Xdot_r - (F_GB + F_A + F_I)` (eq 14);
//! 2. with the *measured* propeller angles `mu_r` (which already contain the angle offsets and
//!    stuck angles) the force is linear in the thrusts before efficiency loss,
//!    `F = A x`, `A = T S_f(mu_r) diag(1 - e)`, `x_i = f_i + df_i`, so the angle-offset part of
//!    eq (16) is removed exactly instead of through `T S_mu dmu`;
//! 3. the measurement `d = x - f` is filtered with the exact discretisation of eq (18) at the
//!    sample period `Ts`: `d_hat += (1 - exp(-p_j Ts)) (d_j - d_hat_j)`, so the estimation error
//!    decays as `exp(-p_j t)` (eq 19) when `d` is constant.
//!
//! The singularity of `T S_f`: `A` loses rank whenever the four horizontal components cannot
//! be told apart, for example when all propellers point straight up or down (every
//! `sin mu_i = 0`, rank 1) and whenever `cot mu_1 - cot mu_2 + cot mu_3 - cot mu_4 = 0` (the
//! combination `(1, -1, 1, -1)` of horizontal forces produces no net force and no moment), which
//! includes the paper's Fig. 3 condition `mu = (pi/2, pi/2, -pi/2, -pi/2)` (there the vertical
//! row vanishes as well and the rank is 3). Thrust offsets in such a direction leave no trace in
//! the accelerations: they cannot be observed. The residual is therefore solved as a truncated
//! least-squares correction of the current estimate: with `A'A = V diag(sigma^2) V'`,
//! `d = d_hat + sum over sigma_k > sigma_0 of v_k v_k' A' (F - A (f + d_hat)) / sigma_k^2`.
//! Where every singular value exceeds the threshold `sigma_0` this is exactly eq (18)
//! (`d = A^-1 F - f`) and the estimate converges at the rate P; a direction below the threshold
//! keeps its previous estimate (it is frozen until the propeller geometry makes it observable
//! again), so the estimate stays finite through the singularity. A dead propeller (e = 1) produces
//! no force, so its offset is unobservable and is frozen too.

use serde::{Deserialize, Serialize};

use nalgebra::{Matrix4, SymmetricEigen, Vector4};

use crate::error::ControlError;
use plant::{Command, Params, State};

/// Paper's observer gain, section 4.2.3: P = diag(0.1, 0.1, 0.1, 0.1), 1/s.
pub const DEFAULT_P: [f64; 4] = [0.1; 4];

/// Default singular-value threshold `sigma_0` of the residual solve, N/N. The entries of `T S_f`
/// are of order 1 (sqrt(2)/2, 1 and Rp = 2.81), its largest singular value about 4; below 0.05 a
/// 0.1 N error in the measured force (an acceleration error of about 1 mm/s^2) would turn into
/// more than 2 N of offset error, so such directions are frozen instead.
pub const DEFAULT_THRESHOLD: f64 = 0.05;

/// Observer settings: filter gains and the singular-value threshold.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObserverSettings {
    /// Filter gains `p_j` of eq (18), 1/s, positive.
    pub p: [f64; 4],
    /// Singular-value threshold `sigma_0` (see the module documentation), N/N, >= 0.
    pub threshold: f64,
}

impl Default for ObserverSettings {
    fn default() -> Self {
        Self {
            p: DEFAULT_P,
            threshold: DEFAULT_THRESHOLD,
        }
    }
}

impl ObserverSettings {
    /// Refuses non-positive or non-finite gains and a negative or non-finite threshold.
    pub fn validate(&self) -> Result<(), ControlError> {
        const NAMES: [&str; 4] = ["P[1]", "P[2]", "P[3]", "P[4]"];
        for (&p, field) in self.p.iter().zip(NAMES) {
            if !p.is_finite() || p <= 0.0 {
                return Err(ControlError::Setting {
                    field,
                    value: p,
                    reason: "an observer gain must be finite and positive (eq 18, Hurwitz)",
                });
            }
        }
        if !self.threshold.is_finite() || self.threshold < 0.0 {
            return Err(ControlError::Setting {
                field: "observer_threshold",
                value: self.threshold,
                reason: "the singular-value threshold must be finite and non-negative",
            });
        }
        Ok(())
    }
}

/// The observer's state: the thrust-offset estimate `d_hat` (eq 20), N.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Observer {
    /// Current estimate of the thrust offsets `Delta f_hat = d_hat`, N (eq 20).
    pub d_hat: [f64; 4],
}

/// What one observer update saw.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ObserverUpdate {
    /// The thrust-offset measurement `d` of eq (18) (frozen in unobservable directions), N.
    pub d: [f64; 4],
    /// The measured direct thrust force `M Xdot_r - (F_GB + F_A + F_I)`, N and N m.
    pub measured_force: [f64; 4],
    /// Smallest singular value of `A = T S_f(mu_r) diag(1 - e)`: 0 at the singularity.
    pub sigma_min: f64,
}

impl Observer {
    /// Forget the estimate.
    pub fn reset(&mut self) {
        self.d_hat = [0.0; 4];
    }

    /// One update at sample period `ts`, from the state and body acceleration measured now,
    /// the command held during the last period, the measured propeller angles and the known
    /// efficiency losses.
    #[allow(clippy::too_many_arguments)]
    pub fn update(
        &mut self,
        settings: &ObserverSettings,
        nominal: &Params,
        ts: f64,
        state: &State,
        nu_dot: &[f64; 4],
        last_command: &Command,
        mu_measured: &[f64; 4],
        efficiency_loss: &[f64; 4],
    ) -> ObserverUpdate {
        let units = mu_measured.map(plant::unit_forces);
        self.update_with_units(
            settings,
            nominal,
            ts,
            state,
            nu_dot,
            last_command,
            &units,
            efficiency_loss,
        )
    }

    /// [`Observer::update`] with the unit forces [`plant::unit_forces`] of the measured
    /// angles given (the controller computes them once for this and [`Observer::fault_force`]).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn update_with_units(
        &mut self,
        settings: &ObserverSettings,
        nominal: &Params,
        ts: f64,
        state: &State,
        nu_dot: &[f64; 4],
        last_command: &Command,
        units: &[(f64, f64); 4],
        efficiency_loss: &[f64; 4],
    ) -> ObserverUpdate {
        let mass = nominal.mass_diag();
        // F_GB + F_A + F_I of the nominal model at the measured state (no thrust, no wind:
        // the controller does not measure the wind, so wind shows up as a residual force).
        let free = plant::derivatives(nominal, state, &[0.0; 4], &[0.0; 3]);
        let mut measured_force = [0.0; 4];
        for j in 0..4 {
            measured_force[j] = mass[j] * nu_dot[j] - mass[j] * free.nu[j];
        }
        let t = nominal.allocation_matrix();
        let n = plant::N_PROPELLERS;
        // The unit forces are `propeller_forces(1.0, mu)` to the bit.
        let a = Matrix4::from_fn(|row, i| {
            let (h, v) = units[i];
            (1.0 - efficiency_loss[i]) * (t[row][i] * h + t[row][n + i] * v)
        });
        let f: [f64; 4] = std::array::from_fn(|i| last_command.f[i].clamp(0.0, nominal.f_max));
        let prior = Vector4::from_fn(|i, _| f[i] + self.d_hat[i]);
        let residual = Vector4::from(measured_force) - a * prior;
        let (step, sigma_min) = truncated_solve(&a, &residual, settings.threshold);
        let mut d = [0.0; 4];
        for i in 0..4 {
            let dead = efficiency_loss[i] >= 1.0;
            let correction = if dead || !step[i].is_finite() {
                0.0
            } else {
                step[i]
            };
            d[i] = self.d_hat[i] + correction;
            let alpha = 1.0 - (-settings.p[i] * ts).exp();
            self.d_hat[i] += alpha * (d[i] - self.d_hat[i]);
        }
        ObserverUpdate {
            d,
            measured_force,
            sigma_min,
        }
    }

    /// Estimated direct fault force `D` (eq 21) of a command: the force the propellers make
    /// with the estimated offsets `d_hat`, the measured angles and the known efficiency loss,
    /// minus the force of the fault-free command, both through T (eq 4). Unlike eq (21) it is
    /// not linearised in the offsets, so it matches the plant's reported fault force
    /// (`dFx ... dMpsi`) exactly when `d_hat` equals the true offsets.
    pub fn fault_force(
        &self,
        nominal: &Params,
        command: &Command,
        mu_measured: &[f64; 4],
        efficiency_loss: &[f64; 4],
    ) -> [f64; 4] {
        let units = mu_measured.map(plant::unit_forces);
        self.fault_force_with_units(nominal, command, mu_measured, &units, efficiency_loss)
    }

    /// [`Observer::fault_force`] with the unit forces of the measured angles given.
    pub(crate) fn fault_force_with_units(
        &self,
        nominal: &Params,
        command: &Command,
        mu_measured: &[f64; 4],
        units: &[(f64, f64); 4],
        efficiency_loss: &[f64; 4],
    ) -> [f64; 4] {
        let (mut h, mut v) = ([0.0; 4], [0.0; 4]);
        let (mut h0, mut v0) = ([0.0; 4], [0.0; 4]);
        for i in 0..4 {
            let f = command.f[i].clamp(0.0, nominal.f_max);
            let actual = ((1.0 - efficiency_loss[i]) * (f + self.d_hat[i])).max(0.0);
            let (mu, mu0) = (mu_measured[i], plant::wrap_angle(command.mu[i]));
            let unit = units[i];
            // Without an angle offset the measured angle is the commanded one.
            let unit0 = if mu0 == mu {
                unit
            } else {
                plant::unit_forces(mu0)
            };
            (h[i], v[i]) = (actual * unit.0, actual * unit.1);
            (h0[i], v0[i]) = (f * unit0.0, f * unit0.1);
        }
        let actual = plant::direct_forces(nominal.rp, &h, &v);
        let fault_free = plant::direct_forces(nominal.rp, &h0, &v0);
        std::array::from_fn(|j| actual[j] - fault_free[j])
    }
}

/// Truncated eigen-solve of the normal equations, `A'A = V diag(sigma^2) V'`: directions with
/// `sigma > sigma_0` are measured exactly (eq 18), the others are frozen. Returns the
/// correction and the smallest singular value.
///
/// The two common cases avoid the full eigendecomposition (several times the cost of what
/// replaces it), with the same result to rounding:
/// - every singular value clearly above the threshold: every direction is kept and the solve
///   is the plain `(A'A)^-1 A' residual` (eq 18 itself, `A^-1 residual`), by Cholesky; the
///   smallest eigenvalue of `A'A` comes from its characteristic polynomial
///   ([`smallest_eigenvalue`]);
/// - exactly one clearly below it (the singular geometries of the module documentation, hover
///   among them): its eigenvector `v` is found by inverse iteration, and with `P = I - v v'`
///   the kept directions' sum `sum_k v_k v_k' / sigma_k^2` is `P (A'A + c v v')^-1 P` for any
///   `c > 0` (the deflated matrix has the eigenpairs `(sigma_1^2 + c, v)` and the others);
///   that the others are all above the threshold is a Cholesky factorisation of the deflated
///   matrix shifted by the threshold's square.
///
/// Within a millionth of the threshold, below a millionth of the matrix's scale (where the
/// polynomial's roots are rounding) and with two or more directions below the threshold, the
/// eigendecomposition decides.
fn truncated_solve(
    a: &Matrix4<f64>,
    residual: &Vector4<f64>,
    threshold: f64,
) -> (Vector4<f64>, f64) {
    let normal = a.transpose() * a;
    let rhs = a.transpose() * residual;
    let scale = normal.trace();
    let floor = threshold.max(1e-6 * scale.sqrt()) * (1.0 + 1e-6);
    if let Some(sigma) = smallest_eigenvalue(&normal).map(|l| l.max(0.0).sqrt()) {
        let step = if sigma > floor {
            Cholesky4::new(&normal).map(|c| c.solve(&rhs))
        } else if sigma < threshold / (1.0 + 1e-6) {
            deflated_solve(&normal, sigma * sigma, scale, floor * floor, &rhs)
        } else {
            None
        };
        if let Some(step) = step.filter(|s| s.iter().all(|x| x.is_finite())) {
            return (step, sigma);
        }
    }
    let eig = SymmetricEigen::new(normal);
    let mut step = Vector4::zeros();
    let mut sigma_min = f64::INFINITY;
    for k in 0..4 {
        let sigma2 = eig.eigenvalues[k].max(0.0);
        sigma_min = sigma_min.min(sigma2.sqrt());
        if sigma2.sqrt() > threshold {
            let v = eig.eigenvectors.column(k);
            step += v * (v.dot(&rhs) / sigma2);
        }
    }
    (step, sigma_min)
}

/// `P (M + c v v')^-1 P rhs` of [`truncated_solve`]'s second case, for the symmetric positive
/// semi-definite `m` with smallest eigenvalue `l1` and trace `scale`, if its other eigenvalues
/// all exceed `floor2`.
///
/// The eigenvector `v` of `l1`: inverse iteration with the shift `l1 - 1e-8 scale`, which
/// leaves `M - shift I` positive definite and shrinks every other component by at least
/// `1e-8 scale / (l2 - l1)` per solve; it starts from the unit vector `e_k` whose diagonal
/// entry of `(M - shift I)^-1` (a principal minor over the determinant) is largest, so that its
/// component along `v` is at least half of `v`'s largest entry, and takes three solves.
/// `c = scale` puts the deflated eigenvalue above every other one.
fn deflated_solve(
    m: &Matrix4<f64>,
    l1: f64,
    scale: f64,
    floor2: f64,
    rhs: &Vector4<f64>,
) -> Option<Vector4<f64>> {
    let shifted = m - Matrix4::identity() * (l1 - 1e-8 * scale);
    let minors: [f64; 4] = std::array::from_fn(|i| principal_minor3(&shifted, i));
    let k = (0..4).max_by(|&i, &j| minors[i].total_cmp(&minors[j]))?;
    let factor = Cholesky4::new(&shifted)?;
    let mut v = Vector4::ith(k, 1.0);
    for _ in 0..3 {
        v = factor.solve(&v).normalize();
    }
    let deflated = m + v * v.transpose() * scale;
    // Every eigenvalue of the deflated matrix above floor2: one direction below, no more.
    Cholesky4::new(&(deflated - Matrix4::identity() * floor2))?;
    let projected = rhs - v * v.dot(rhs);
    let y = Cholesky4::new(&deflated)?.solve(&projected);
    Some(y - v * v.dot(&y))
}

/// The principal 3x3 minor of `m` without row and column `skip`.
fn principal_minor3(m: &Matrix4<f64>, skip: usize) -> f64 {
    let k: [usize; 3] = match skip {
        0 => [1, 2, 3],
        1 => [0, 2, 3],
        2 => [0, 1, 3],
        _ => [0, 1, 2],
    };
    let e = |r: usize, c: usize| m[(k[r], k[c])];
    e(0, 0) * (e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1))
        - e(0, 1) * (e(1, 0) * e(2, 2) - e(1, 2) * e(2, 0))
        + e(0, 2) * (e(1, 0) * e(2, 1) - e(1, 1) * e(2, 0))
}

/// The Cholesky factor `L` (`M = L L'`) of a symmetric 4x4 matrix, written out: nalgebra's
/// general decompositions cost several times as much at this size.
struct Cholesky4 {
    l: [[f64; 4]; 4],
}

impl Cholesky4 {
    /// `None` unless `m` is positive definite (a pivot that is not positive, or not finite).
    fn new(m: &Matrix4<f64>) -> Option<Self> {
        let mut l = [[0.0; 4]; 4];
        for j in 0..4 {
            let mut d = m[(j, j)];
            for x in &l[j][..j] {
                d -= x * x;
            }
            if !(d > 0.0 && d.is_finite()) {
                return None;
            }
            let root = d.sqrt();
            l[j][j] = root;
            for i in j + 1..4 {
                let mut x = m[(i, j)];
                for (a, b) in l[i][..j].iter().zip(&l[j][..j]) {
                    x -= a * b;
                }
                l[i][j] = x / root;
            }
        }
        Some(Self { l })
    }

    /// `M^-1 b` by forward and back substitution.
    fn solve(&self, b: &Vector4<f64>) -> Vector4<f64> {
        let l = &self.l;
        let mut y = [0.0; 4];
        for i in 0..4 {
            let mut x = b[i];
            for k in 0..i {
                x -= l[i][k] * y[k];
            }
            y[i] = x / l[i][i];
        }
        for i in (0..4).rev() {
            let mut x = y[i];
            for k in i + 1..4 {
                x -= l[k][i] * y[k];
            }
            y[i] = x / l[i][i];
        }
        Vector4::from(y)
    }
}

/// The smallest eigenvalue of a symmetric positive semi-definite 4x4 matrix: Newton's method
/// on its characteristic polynomial `det(M - l I) = l^4 - c1 l^3 + c2 l^2 - c3 l + c4` (`c_k`
/// the sums of the principal minors of order k) from `l = 0`. The polynomial's roots are all
/// real and non-negative, so from the left of the smallest one Newton's iterates increase
/// monotonically to it; they stop where rounding makes them stall. `None` where the
/// polynomial does not decrease at 0 (`c3 <= 0`: two or more eigenvalues at 0) or an iterate
/// is not finite.
fn smallest_eigenvalue(m: &Matrix4<f64>) -> Option<f64> {
    let e = |r: usize, c: usize| m[(r, c)];
    // The 2x2 minors of rows (0, 1) and of rows (2, 3), by column pair: Laplace's expansion
    // of the determinant along the first two rows.
    let minor =
        |r0: usize, r1: usize, c0: usize, c1: usize| e(r0, c0) * e(r1, c1) - e(r0, c1) * e(r1, c0);
    let c4 = minor(0, 1, 0, 1) * minor(2, 3, 2, 3) - minor(0, 1, 0, 2) * minor(2, 3, 1, 3)
        + minor(0, 1, 0, 3) * minor(2, 3, 1, 2)
        + minor(0, 1, 1, 2) * minor(2, 3, 0, 3)
        - minor(0, 1, 1, 3) * minor(2, 3, 0, 2)
        + minor(0, 1, 2, 3) * minor(2, 3, 0, 1);
    let c3: f64 = (0..4).map(|skip| principal_minor3(m, skip)).sum();
    let mut c2 = 0.0;
    for i in 0..4 {
        for j in i + 1..4 {
            c2 += minor(i, j, i, j);
        }
    }
    let c1 = m.trace();
    let p = |l: f64| (((l - c1) * l + c2) * l - c3) * l + c4;
    let dp = |l: f64| ((4.0 * l - 3.0 * c1) * l + 2.0 * c2) * l - c3;
    // Also a NaN: `c3 > 0` fails.
    if c3.partial_cmp(&0.0) != Some(std::cmp::Ordering::Greater) {
        return None;
    }
    // The eigenvalues' rounding floor, `eps` times the largest: steps below it are noise.
    let tol = f64::EPSILON * c1;
    let mut l = 0.0_f64;
    // Linear convergence at worst (ratio (k - 1) / k for k equal smallest eigenvalues, so at
    // most 3/4): 64 iterations leave a relative error below 1e-8 even then; a simple root
    // converges quadratically within a few.
    for _ in 0..64 {
        let slope = dp(l);
        if slope.partial_cmp(&0.0) != Some(std::cmp::Ordering::Less) {
            break;
        }
        let next = l - p(l) / slope;
        if !next.is_finite() {
            return None;
        }
        if next - l <= tol {
            l = l.max(next);
            break;
        }
        l = next;
    }
    Some(l)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A deterministic generator of matrices for the tests (xorshift).
    fn matrices(count: usize) -> Vec<Matrix4<f64>> {
        let mut x = 0x9e37_79b9_7f4a_7c15_u64;
        let mut uniform = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            (x >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        (0..count)
            .map(|_| Matrix4::from_fn(|_, _| 3.0 * uniform()))
            .collect()
    }

    /// The characteristic polynomial's smallest root is the smallest eigenvalue the
    /// eigendecomposition finds, to rounding relative to the largest (the accuracy of either
    /// method on a symmetric matrix), for random matrices `A'A` and for ones with a repeated
    /// smallest eigenvalue.
    #[test]
    fn smallest_eigenvalue_matches_the_eigendecomposition() {
        for a in matrices(2000) {
            let m = a.transpose() * a;
            let eig = SymmetricEigen::new(m).eigenvalues;
            let (min, max) = (eig.min(), eig.max());
            let got = smallest_eigenvalue(&m).expect("a simple smallest eigenvalue");
            assert!(
                (got - min).abs() <= 1e-12 * max,
                "{got} against {min} (largest {max})"
            );
        }
        // V diag(l, l, 2, 5) V' with V a rotation: a double smallest eigenvalue. There the
        // polynomial is quadratic in the distance to the root, so rounding `eps` in its value
        // leaves about `sqrt(eps)` (1.5e-8) of the largest eigenvalue in the root.
        let q = matrices(1)[0].qr().q();
        for l in [1e-3, 0.1, 1.0] {
            let m = q * Matrix4::from_diagonal(&Vector4::new(l, l, 2.0, 5.0)) * q.transpose();
            let got = smallest_eigenvalue(&m).unwrap();
            assert!((got - l).abs() <= 1.5e-8 * 5.0, "{got} against {l}");
        }
    }

    /// The fast path and the eigendecomposition give the same correction and smallest singular
    /// value wherever every singular value exceeds the threshold (there both are `A^-1 r`), and
    /// where one does not the eigendecomposition's frozen direction is kept.
    #[test]
    fn truncated_solve_is_the_plain_solve_above_the_threshold() {
        let r = Vector4::new(1.0, -2.0, 0.5, 3.0);
        let mut fast = 0;
        for a in matrices(2000) {
            let (step, sigma) = truncated_solve(&a, &r, DEFAULT_THRESHOLD);
            let svd = a.svd(false, false).singular_values;
            assert!(
                (sigma - svd.min()).abs() <= 1e-9 * svd.max(),
                "{sigma} {svd}"
            );
            if svd.min() > 2.0 * DEFAULT_THRESHOLD {
                fast += 1;
                let exact = a.lu().solve(&r).unwrap();
                let scale = exact.norm() * svd.max() / svd.min();
                assert!((step - exact).norm() <= 1e-12 * scale, "{step} {exact}");
            }
        }
        assert!(fast > 1000, "{fast} well-conditioned matrices");
        // Rank 3: the fourth column is the sum of the first two; the null direction
        // (1, 1, 0, -1) / sqrt 3 is frozen, so the correction has no component along it.
        let mut a = matrices(1)[0];
        let sum = a.column(0) + a.column(1);
        a.set_column(3, &sum);
        let (step, sigma) = truncated_solve(&a, &r, DEFAULT_THRESHOLD);
        assert!(sigma < 1e-6, "{sigma}");
        assert!((step[0] + step[1] - step[3]).abs() < 1e-9, "{step}");
    }

    /// The truncated solve by its definition: the eigendecomposition's sum over the kept
    /// directions.
    fn by_definition(a: &Matrix4<f64>, r: &Vector4<f64>, threshold: f64) -> Vector4<f64> {
        let eig = SymmetricEigen::new(a.transpose() * a);
        let rhs = a.transpose() * r;
        (0..4)
            .filter(|&k| eig.eigenvalues[k].max(0.0).sqrt() > threshold)
            .map(|k| {
                let v = eig.eigenvectors.column(k);
                v * (v.dot(&rhs) / eig.eigenvalues[k])
            })
            .sum()
    }

    /// With one singular value below the threshold (a column made a combination of the
    /// others, then perturbed by 0 to 0.9 of the threshold along the null direction), the
    /// deflated solve equals the definition, and so it does with two below (which the
    /// eigendecomposition handles).
    #[test]
    fn truncated_solve_freezes_the_directions_below_the_threshold() {
        let r = Vector4::new(0.3, 1.0, -2.0, 0.7);
        for (n, a0) in matrices(600).into_iter().enumerate() {
            let mut a = a0;
            let combination = a.column(0) * 0.7 - a.column(2) * 1.3;
            a.set_column(1, &combination);
            let svd = a.svd(true, true);
            let (u, v_t) = (svd.u.unwrap(), svd.v_t.unwrap());
            let mut sv = svd.singular_values;
            let k = sv.imin();
            sv[k] = DEFAULT_THRESHOLD * 0.9 * (n % 10) as f64 / 10.0;
            if n % 3 == 0 {
                // A second small singular value: two directions below the threshold.
                let j = (0..4)
                    .filter(|&j| j != k)
                    .min_by(|&i, &j| sv[i].total_cmp(&sv[j]));
                sv[j.unwrap()] = DEFAULT_THRESHOLD * 0.5;
            }
            let a = u * Matrix4::from_diagonal(&sv) * v_t;
            let kept: Vec<f64> = sv
                .iter()
                .copied()
                .filter(|&s| s > DEFAULT_THRESHOLD)
                .collect();
            let smallest_kept = kept.iter().copied().fold(f64::INFINITY, f64::min);
            if smallest_kept < 2.0 * DEFAULT_THRESHOLD {
                continue;
            }
            let (step, sigma) = truncated_solve(&a, &r, DEFAULT_THRESHOLD);
            let exact = by_definition(&a, &r, DEFAULT_THRESHOLD);
            // One direction below: the deflated solve, not the eigendecomposition, answers.
            let normal = a.transpose() * a;
            let floor2 = (DEFAULT_THRESHOLD * (1.0 + 1e-6)).powi(2);
            let l1 = smallest_eigenvalue(&normal).unwrap_or(0.0).max(0.0);
            let deflated = deflated_solve(&normal, l1, normal.trace(), floor2, &r).is_some();
            assert_eq!(deflated, n % 3 != 0, "{n}: {sv}");
            let bound = 1e-9 * r.norm() / (smallest_kept * smallest_kept) * sv.max();
            assert!((step - exact).norm() <= bound, "{n}: {step} {exact}");
            assert!(
                (sigma - sv.min()).abs() <= 1e-7 * sv.max(),
                "{n}: {sigma} {sv}"
            );
        }
    }
}
