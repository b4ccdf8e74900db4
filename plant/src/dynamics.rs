//! 4-DOF kinematics (eq 1) and dynamics (eq 2) with the force terms of DESIGN.md, and RK4.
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
    let (s, c) = eta[3].sin_cos();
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
    let (s, c) = psi.sin_cos();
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
    let kh = 0.5 * params.rho * params.cd_h * params.area_h * ua.hypot(va);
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
    let mass = params.mass_diag();
    let gb = gravity_buoyancy(params);
    let aero = aerodynamic(params, state.eta[3], &state.nu, wind);
    let cor = coriolis(params, &state.nu);
    let mut nu_dot = [0.0; 4];
    for j in 0..4 {
        nu_dot[j] = (gb[j] + aero[j] + cor[j] + thrust[j]) / mass[j];
    }
    State {
        eta: kinematics(&state.eta, &state.nu),
        nu: nu_dot,
    }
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
    let k1 = derivatives(params, state, thrust, wind);
    let k2 = derivatives(params, &state.add_scaled(&k1, h / 2.0), thrust, wind);
    let k3 = derivatives(params, &state.add_scaled(&k2, h / 2.0), thrust, wind);
    let k4 = derivatives(params, &state.add_scaled(&k3, h), thrust, wind);
    let mut out = *state;
    for j in 0..4 {
        out.eta[j] += h / 6.0 * (k1.eta[j] + 2.0 * k2.eta[j] + 2.0 * k3.eta[j] + k4.eta[j]);
        out.nu[j] += h / 6.0 * (k1.nu[j] + 2.0 * k2.nu[j] + 2.0 * k3.nu[j] + k4.nu[j]);
    }
    out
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
