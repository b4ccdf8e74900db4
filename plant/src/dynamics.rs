//! 4-DOF kinematics (eq 1) and dynamics (eq 2) with the force terms of `docs/architecture.md`
//! (Plant model), and RK4.
//!
//! Frames: the inertial frame has z pointing down; the body frame turns with the yaw angle
//! `psi` only (roll and pitch are neglected, section 2.2). `eta = [x y z psi]` is inertial,
//! `X = [u v w r]` is in the body frame.

use serde::{Deserialize, Serialize};

use crate::error::PlantError;
use crate::params::Params;

/// State of the aerostat: `eta = [x y z psi]` (m, m, m, rad; inertial, z down) and
/// `nu = X = [u v w r]` (m/s, m/s, m/s, rad/s; body frame).
///
/// [`derivatives`] returns its time derivative in the same struct.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Position and yaw `[x y z psi]`.
    pub eta: [f64; 4],
    /// Body velocities `[u v w r]`.
    pub nu: [f64; 4],
}

/// Names of the state components, in the order `eta` then `nu`.
pub const STATE_NAMES: [&str; 8] = ["x", "y", "z", "psi", "u", "v", "w", "r"];

impl State {
    /// Refuses a NaN or infinite component, naming it (`x y z psi u v w r`).
    pub fn validate(&self) -> Result<(), PlantError> {
        let all = self.eta.iter().chain(self.nu.iter());
        for (&value, field) in all.zip(STATE_NAMES) {
            if !value.is_finite() {
                return Err(PlantError::NonFiniteState { field, value });
            }
        }
        Ok(())
    }

    /// `self + k * d`, componentwise (an RK4 stage).
    fn add_scaled(&self, d: &State, k: f64) -> State {
        let mut out = *self;
        for j in 0..4 {
            out.eta[j] += k * d.eta[j];
            out.nu[j] += k * d.nu[j];
        }
        out
    }
}

/// Kinematics, eq (1): `eta_dot = J(psi) X`, where `J` rotates `[u v]` by `psi` and passes
/// `w` and `r` through.
pub fn kinematics(eta: &[f64; 4], nu: &[f64; 4]) -> [f64; 4] {
    rotate(eta[3].sin_cos(), nu)
}

/// `J(psi) X` with `(sin psi, cos psi)` given.
fn rotate((s, c): (f64, f64), nu: &[f64; 4]) -> [f64; 4] {
    [c * nu[0] - s * nu[1], s * nu[0] + c * nu[1], nu[2], nu[3]]
}

/// Gravity and buoyancy `F_GB = [0, 0, m g - B, 0]`, N (z down: weight positive, buoyancy
/// negative). Roll and pitch are neglected, so the offset of the centre of gravity
/// (Table 1, `z_G = 2 m`) exerts no moment here. Zero at the default neutral buoyancy.
pub fn gravity_buoyancy(params: &Params) -> [f64; 4] {
    [0.0, 0.0, params.m * params.g - params.buoyancy, 0.0]
}

/// Coriolis and centripetal terms with added mass, `F_I`, N and N m:
/// `[(m + m22) v r, -(m + m11) u r, 0, (m11 - m22) u v]`.
///
/// Derivation: with `M1 = m + m11`, `M2 = m + m22`, the inertial horizontal momentum is
/// `P = R(psi) [M1 u, M2 v]` and `dR/dt = R(psi) r [[0, -1], [1, 0]]`, so
/// `dP/dt = R(psi) ([M1 u_dot - M2 v r, M2 v_dot + M1 u r])`; with no external force `P` is
/// constant exactly when `M1 u_dot = M2 v r` and `M2 v_dot = -M1 u r`, the first two entries.
/// The last is the Munk moment: the kinetic energy `1/2 X' M X` changes at
/// `u F1 + v F2 + r F4 = u v r (M2 - M1 + m11 - m22) = 0`, so it is conserved too.
pub fn coriolis(params: &Params, nu: &[f64; 4]) -> [f64; 4] {
    let [u, v, _w, r] = *nu;
    [
        (params.m + params.m22) * v * r,
        -(params.m + params.m11) * u * r,
        0.0,
        (params.m11 - params.m22) * u * v,
    ]
}

/// Wind `[wind_x, wind_y, wind_z]` (inertial, m/s) seen in the body frame: `R(psi)^T` wind.
pub fn wind_in_body(psi: f64, wind: &[f64; 3]) -> [f64; 3] {
    unrotate(psi.sin_cos(), wind)
}

/// `R(psi)^T` wind with `(sin psi, cos psi)` given.
fn unrotate((s, c): (f64, f64), wind: &[f64; 3]) -> [f64; 3] {
    [
        c * wind[0] + s * wind[1],
        -s * wind[0] + c * wind[1],
        wind[2],
    ]
}

/// Aerodynamic damping `F_A`, N and N m, on the airspeed `[u_a v_a w_a] = [u v w] - R^T wind`:
///
/// - horizontal: `-1/2 rho Cd_h A_h |V_h| [u_a, v_a]` with `|V_h| = sqrt(u_a^2 + v_a^2)`,
///   quadratic drag of the hull's side silhouette, the same in every horizontal direction
///   because the hull is a body of revolution about z;
/// - vertical: `-1/2 rho Cd_v A_v |w_a| w_a`, drag of the plan-view disc;
/// - yaw: `-(c_r1 r + c_r2 |r| r)`, skin friction of the spinning hull (see
///   [`crate::params::yaw_damping_quadratic`]); a still-air term, since wind does not spin
///   the symmetric hull.
pub fn aerodynamic(params: &Params, psi: f64, nu: &[f64; 4], wind: &[f64; 3]) -> [f64; 4] {
    let wb = wind_in_body(psi, wind);
    let (ua, va, wa) = (nu[0] - wb[0], nu[1] - wb[1], nu[2] - wb[2]);
    let kh = 0.5 * params.rho * params.cd_h * params.area_h * (ua * ua + va * va).sqrt();
    let kv = 0.5 * params.rho * params.cd_v * params.area_v * wa.abs();
    let r = nu[3];
    [
        -kh * ua,
        -kh * va,
        -kv * wa,
        -(params.c_r1 * r + params.c_r2 * r.abs() * r),
    ]
}

/// Time derivative of the state, eq (1) and (2): `eta_dot = J(psi) X` and
/// `M X_dot = F_GB + F_A + F_I + F_T`, for the direct thrust forces `thrust = F_T =
/// [Fx Fy Fz Mpsi]` (N, N m) and the inertial wind (m/s).
pub fn derivatives(params: &Params, state: &State, thrust: &[f64; 4], wind: &[f64; 3]) -> State {
    Dynamics::new(params).derivatives(state, thrust, wind)
}

/// One classical fourth-order Runge-Kutta step of length `h` (s) with `thrust` and `wind`
/// held constant. The yaw angle is not wrapped (it stays continuous through turns).
pub fn rk4_step(
    params: &Params,
    state: &State,
    thrust: &[f64; 4],
    wind: &[f64; 3],
    h: f64,
) -> State {
    Dynamics::new(params).rk4_step(state, thrust, wind, h)
}

/// The terms of eq (2) for one parameter set, with what does not depend on the state computed
/// once: the plant integrates with it four times per RK4 step, ten RK4 steps per 0.01 s.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamics {
    /// `1 / M` (diagonal).
    inv_mass: [f64; 4],
    /// `F_GB`.
    gb: [f64; 4],
    /// `1/2 rho Cd_h A_h` and `1/2 rho Cd_v A_v`.
    drag_h: f64,
    drag_v: f64,
    /// Yaw damping `c_r1`, `c_r2`.
    c_r1: f64,
    c_r2: f64,
    /// Coriolis coefficients `m + m22`, `m + m11`, `m11 - m22` (see [`coriolis`]).
    cor: [f64; 3],
}

impl Dynamics {
    /// The constant part of eq (2) for `params`.
    pub fn new(params: &Params) -> Self {
        let mass = params.mass_diag();
        Self {
            inv_mass: mass.map(|m| 1.0 / m),
            gb: gravity_buoyancy(params),
            drag_h: 0.5 * params.rho * params.cd_h * params.area_h,
            drag_v: 0.5 * params.rho * params.cd_v * params.area_v,
            c_r1: params.c_r1,
            c_r2: params.c_r2,
            cor: [
                params.m + params.m22,
                params.m + params.m11,
                params.m11 - params.m22,
            ],
        }
    }

    /// [`derivatives`] with these constants.
    pub fn derivatives(&self, state: &State, thrust: &[f64; 4], wind: &[f64; 3]) -> State {
        self.derivatives_at(state, state.eta[3].sin_cos(), thrust, wind)
    }

    /// The derivative with `(sin psi, cos psi)` of the state's yaw given: one sine and cosine
    /// serve the drag's wind rotation and the kinematics.
    fn derivatives_at(
        &self,
        state: &State,
        sin_cos: (f64, f64),
        thrust: &[f64; 4],
        wind: &[f64; 3],
    ) -> State {
        let nu = &state.nu;
        let wb = unrotate(sin_cos, wind);
        let (ua, va, wa) = (nu[0] - wb[0], nu[1] - wb[1], nu[2] - wb[2]);
        // |V_h| as sqrt(u_a^2 + v_a^2) rather than hypot: cheaper, and airspeeds never come
        // near the squares' overflow (an absurd one overflows the drag either way, and the
        // step is refused).
        let kh = self.drag_h * (ua * ua + va * va).sqrt();
        let kv = self.drag_v * wa.abs();
        let r = nu[3];
        let aero = [
            -kh * ua,
            -kh * va,
            -kv * wa,
            -(self.c_r1 * r + self.c_r2 * r.abs() * r),
        ];
        let [u, v, _, _] = *nu;
        let cor = [
            self.cor[0] * v * r,
            -self.cor[1] * u * r,
            0.0,
            self.cor[2] * u * v,
        ];
        let mut nu_dot = [0.0; 4];
        for j in 0..4 {
            nu_dot[j] = (self.gb[j] + aero[j] + cor[j] + thrust[j]) * self.inv_mass[j];
        }
        State {
            eta: rotate(sin_cos, nu),
            nu: nu_dot,
        }
    }

    /// [`rk4_step`] with these constants. The yaw's sine and cosine are computed once per
    /// step; the stages, a fraction of a millirad away, get theirs by angle addition
    /// ([`sin_cos_near`]).
    pub fn rk4_step(&self, state: &State, thrust: &[f64; 4], wind: &[f64; 3], h: f64) -> State {
        self.rk4_step_varying(state, &[*thrust; 3], wind, h)
    }

    /// [`Dynamics::rk4_step`] with a thrust that varies over the step, given at its start,
    /// middle and end (`thrust[0..3]`): the classical RK4 of a non-autonomous system, whose
    /// second and third stages sit at the middle.
    pub fn rk4_step_varying(
        &self,
        state: &State,
        thrust: &[[f64; 4]; 3],
        wind: &[f64; 3],
        h: f64,
    ) -> State {
        let psi0 = state.eta[3];
        let sc0 = psi0.sin_cos();
        let stage = |s: &State, f: &[f64; 4]| {
            self.derivatives_at(s, sin_cos_near(sc0, psi0, s.eta[3]), f, wind)
        };
        let k1 = self.derivatives_at(state, sc0, &thrust[0], wind);
        let k2 = stage(&state.add_scaled(&k1, h / 2.0), &thrust[1]);
        let k3 = stage(&state.add_scaled(&k2, h / 2.0), &thrust[1]);
        let k4 = stage(&state.add_scaled(&k3, h), &thrust[2]);
        let mut out = *state;
        for j in 0..4 {
            out.eta[j] += h / 6.0 * (k1.eta[j] + 2.0 * k2.eta[j] + 2.0 * k3.eta[j] + k4.eta[j]);
            out.nu[j] += h / 6.0 * (k1.nu[j] + 2.0 * k2.nu[j] + 2.0 * k3.nu[j] + k4.nu[j]);
        }
        out
    }
}

/// `(sin psi, cos psi)` from `sc0 = (sin psi0, cos psi0)`: exact angle addition with the
/// Taylor series of the increment `d = psi - psi0` when `|d| < 0.05` (sine to degree 9, cosine
/// to degree 8: the first omitted terms, `d^11/11!` and `d^10/10!`, are below 3e-20, far under
/// rounding), libm's `sin_cos` beyond.
pub fn sin_cos_near(sc0: (f64, f64), psi0: f64, psi: f64) -> (f64, f64) {
    let d = psi - psi0;
    if d.abs() >= 0.05 || !d.is_finite() {
        return psi.sin_cos();
    }
    let d2 = d * d;
    let sd = d * (1.0 - d2 / 6.0 * (1.0 - d2 / 20.0 * (1.0 - d2 / 42.0 * (1.0 - d2 / 72.0))));
    let cd = 1.0 - d2 / 2.0 * (1.0 - d2 / 12.0 * (1.0 - d2 / 30.0 * (1.0 - d2 / 56.0)));
    let (s0, c0) = sc0;
    (s0 * cd + c0 * sd, c0 * cd - s0 * sd)
}

/// Kinetic energy `1/2 X' M X`, J, including the added masses.
pub fn kinetic_energy(params: &Params, state: &State) -> f64 {
    let mass = params.mass_diag();
    0.5 * (0..4)
        .map(|j| mass[j] * state.nu[j] * state.nu[j])
        .sum::<f64>()
}

/// Horizontal momentum in the inertial frame, `R(psi) [(m + m11) u, (m + m22) v]`, kg m/s;
/// constant without drag and thrust (see [`coriolis`]).
pub fn inertial_momentum(params: &Params, state: &State) -> [f64; 2] {
    let mass = params.mass_diag();
    let (s, c) = state.eta[3].sin_cos();
    let (pu, pv) = (mass[0] * state.nu[0], mass[1] * state.nu[1]);
    [c * pu - s * pv, s * pu + c * pv]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Angle addition with the Taylor series of the increment matches libm's sine and cosine
    /// to rounding (each value is within 1, so a few ulp of 1 is 1e-15) over every base angle
    /// and every increment it accepts, and hands larger increments to libm itself.
    #[test]
    fn sin_cos_near_matches_libm_to_rounding() {
        let mut worst: f64 = 0.0;
        for k in -400..=400 {
            let psi0 = f64::from(k) * 0.0257;
            let sc0 = psi0.sin_cos();
            for j in -100..=100 {
                let psi = psi0 + f64::from(j) * 0.000499;
                let (s, c) = sin_cos_near(sc0, psi0, psi);
                let (es, ec) = psi.sin_cos();
                worst = worst.max((s - es).abs()).max((c - ec).abs());
            }
            let far = psi0 + 0.3;
            assert_eq!(sin_cos_near(sc0, psi0, far), far.sin_cos());
        }
        assert!(worst < 1e-15, "worst difference {worst:e}");
    }
}
