//! The identifier's measurement model: eq (14) with the exact faulty actuator of eq (10) and
//! (12) and the drag of the airspeed, linearised in `theta = (df_1..4, e_1..4, wind_x, wind_y,
//! wind_z)`.
//!
//! The measured part of eq (14) is `z = M Xdot_r - F_GB - F_I(X)`: everything the controller
//! knows without the faults and the wind. The model explains it as
//!
//! `h(theta) = F_A(X, psi, wind) + sum_i a_i b_i(mu_i)`,
//!
//! with the actual thrust `a_i = (1 - e_i) max(f_i + df_i, 0)` (`f_i` the command held during
//! the last period, clipped to `[0, f_max]`) and `b_i(mu) = T (sin mu e_i^H - cos mu e_i^V)`,
//! the column of `T S_f` (eq 16) of propeller `i` at its *measured* angle (which already holds
//! any angle offset or stuck angle, so angle faults need no parameter).

use serde::{Deserialize, Serialize};

use plant::{Command, Params, State, N_PROPELLERS};

/// Number of identified parameters: four thrust offsets, four efficiency losses, three wind
/// components.
pub const N_THETA: usize = 11;
/// Index of `df_1` in the parameter vector (`df_i` at `DF + i`).
pub const DF: usize = 0;
/// Index of `e_1` in the parameter vector (`e_i` at `E + i`).
pub const E: usize = 4;
/// Index of `wind_x` in the parameter vector (`wind_x, wind_y, wind_z` at `WIND..WIND + 3`).
pub const WIND: usize = 8;

/// The identified parameters, named.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Theta {
    /// Thrust offsets `df_i`, N (eq 5, 10).
    pub df: [f64; 4],
    /// Efficiency losses `e_i` in [0, 1] (eq 8, 12).
    pub e: [f64; 4],
    /// Wind, inertial frame (z down), m/s.
    pub wind: [f64; 3],
}

impl Theta {
    /// The parameter vector in the order `df_1..4, e_1..4, wind_x, wind_y, wind_z`.
    pub fn to_array(&self) -> [f64; N_THETA] {
        pack(&self.df, &self.e, &self.wind)
    }

    /// The inverse of [`Theta::to_array`].
    pub fn from_array(a: &[f64; N_THETA]) -> Self {
        let (df, e, wind) = unpack(a);
        Self { df, e, wind }
    }
}

/// The vector of four propeller parameters in slots `DF..DF + 4`, four in `E..E + 4` and the
/// wind in `WIND..WIND + 3` (the layout of [`Theta`] and of [`Gains`]).
fn pack(first: &[f64; 4], second: &[f64; 4], wind: &[f64; 3]) -> [f64; N_THETA] {
    let mut a = [0.0; N_THETA];
    a[DF..DF + 4].copy_from_slice(first);
    a[E..E + 4].copy_from_slice(second);
    a[WIND..WIND + 3].copy_from_slice(wind);
    a
}

/// The inverse of [`pack`].
fn unpack(a: &[f64; N_THETA]) -> ([f64; 4], [f64; 4], [f64; 3]) {
    (
        std::array::from_fn(|i| a[DF + i]),
        std::array::from_fn(|i| a[E + i]),
        std::array::from_fn(|k| a[WIND + k]),
    )
}

/// The names of the parameters, as the FMU names them (1-based), for errors and reports.
pub const THETA_NAMES: [&str; N_THETA] = [
    "df[1]", "df[2]", "df[3]", "df[4]", "e[1]", "e[2]", "e[3]", "e[4]", "wind_x", "wind_y",
    "wind_z",
];

/// `b_i(mu)`: the direct force `[Fx Fy Fz Mpsi]` of a unit thrust of propeller `i` at angle
/// `mu`, eq (3) through `T` (eq 4): a column of `T S_f` (eq 16).
pub fn thrust_direction(t: &[[f64; 8]; 4], i: usize, mu: f64) -> [f64; 4] {
    let (s, c) = mu.sin_cos();
    std::array::from_fn(|row| t[row][i] * s - t[row][N_PROPELLERS + i] * c)
}

/// The measured force `z = M Xdot_r - F_GB - F_I(X)`, N and N m: the thrust plus the drag.
pub fn measured_force(nominal: &Params, state: &State, nu_dot: &[f64; 4]) -> [f64; 4] {
    let mass = nominal.mass_diag();
    let gb = plant::dynamics::gravity_buoyancy(nominal);
    let cor = plant::dynamics::coriolis(nominal, &state.nu);
    std::array::from_fn(|j| mass[j] * nu_dot[j] - gb[j] - cor[j])
}

/// `d F_A / d wind` (N per m/s; rows `Fx Fy Fz Mpsi`, columns the inertial `wind_x wind_y
/// wind_z`) of [`plant::dynamics::aerodynamic`].
///
/// With the airspeed `V_a = V_h - R(psi)^T w_h`, the horizontal drag `-k_h |V_a| V_a` has
/// `dF/dV_a = -k_h (|V_a| I + V_a V_a' / |V_a|)` and `dV_a / dw_h = -R^T`; the vertical drag
/// `-k_v |w_a| w_a` has `dF_z / dw_z = 2 k_v |w_a|`; the yaw moment does not depend on the wind.
/// Both vanish at zero airspeed: a wind that the hull moves with leaves no first-order trace.
pub fn drag_wind_jacobian(
    nominal: &Params,
    psi: f64,
    nu: &[f64; 4],
    wind: &[f64; 3],
) -> [[f64; 3]; 4] {
    drag_wind_slope(nominal, psi, nu, wind, [0.0, 0.0])
}

/// [`drag_wind_jacobian`] averaged over an uncertain wind: the airspeeds in the slope are
/// `sqrt(|V_a|^2 + s_h)` horizontally and `sqrt(w_a^2 + s_v)` vertically, with `s_h` the
/// variance of the horizontal wind (the sum of its two components') and `s_v` that of the
/// vertical. A drag `-k |V| V` has the slope `k (|V| I + V V' / |V|)`, zero at zero airspeed:
/// linearised there, a first-order filter would see no effect of the wind at all and never
/// move its estimate (the saddle of `y = x^2` at 0), although a wind known only to `sigma`
/// changes the drag by about `k sigma^2`. The slope averaged over the wind's spread, as sigma
/// points would see it, is of order `k sigma` instead; with `s` = 0 it is the exact Jacobian.
pub fn drag_wind_slope(
    nominal: &Params,
    psi: f64,
    nu: &[f64; 4],
    wind: &[f64; 3],
    spread: [f64; 2],
) -> [[f64; 3]; 4] {
    let wb = plant::dynamics::wind_in_body(psi, wind);
    let (ua, va, wa) = (nu[0] - wb[0], nu[1] - wb[1], nu[2] - wb[2]);
    let kh = 0.5 * nominal.rho * nominal.cd_h * nominal.area_h;
    let kv = 0.5 * nominal.rho * nominal.cd_v * nominal.area_v;
    let exact = ua.hypot(va);
    let speed = (exact * exact + spread[0].max(0.0)).sqrt();
    // k_h (|V| I + V V' / |V|), 2x2, in body axes; the outer product term is bounded by |V|,
    // so it is simply left out at zero airspeed.
    let mut a = [[kh * speed, 0.0], [0.0, kh * speed]];
    if exact > 0.0 {
        let v = [ua, va];
        for (r, row) in a.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x += kh * v[r] * v[c] / speed;
            }
        }
    }
    // times R^T: R^T = [[c, s], [-s, c]].
    let (s, c) = psi.sin_cos();
    let rt = [[c, s], [-s, c]];
    let mut jac = [[0.0; 3]; 4];
    for r in 0..2 {
        for col in 0..2 {
            jac[r][col] = a[r][0] * rt[0][col] + a[r][1] * rt[1][col];
        }
    }
    jac[2][2] = 2.0 * kv * (wa * wa + spread[1].max(0.0)).sqrt();
    jac
}

/// `d^2 F_A / d wind^2`: for each force row `Fx Fy Fz` (the yaw moment has none) the 3 x 3
/// Hessian in the inertial wind, N / (m/s)^2.
///
/// Horizontal: with `F = -k_h |V| V`, `V = V_h - R^T w_h` and `u = V / |V|`,
/// `d^2 F_a / dV_b dV_c = -k_h (delta_ab u_c + delta_ac u_b + delta_bc u_a - u_a u_b u_c)`,
/// turned into the wind's axes by `R^T` on both sides (`dV / dw = -R^T`, the signs cancel).
/// Vertical: `d^2 F_z / dw_z^2 = -2 k_v sign(w_a)`. At zero airspeed, where the drag is not
/// twice differentiable, the magnitudes are kept (`u` along the body x axis, `sign = 1`): what
/// matters here is the size of the curvature, which the filter uses to tell how far its
/// linearisation can be trusted.
pub fn drag_wind_hessian(
    nominal: &Params,
    psi: f64,
    nu: &[f64; 4],
    wind: &[f64; 3],
) -> [[[f64; 3]; 3]; 3] {
    let wb = plant::dynamics::wind_in_body(psi, wind);
    let (ua, va, wa) = (nu[0] - wb[0], nu[1] - wb[1], nu[2] - wb[2]);
    let kh = 0.5 * nominal.rho * nominal.cd_h * nominal.area_h;
    let kv = 0.5 * nominal.rho * nominal.cd_v * nominal.area_v;
    let speed = ua.hypot(va);
    let u = if speed > 0.0 {
        [ua / speed, va / speed]
    } else {
        [1.0, 0.0]
    };
    let d = |a: usize, b: usize| if a == b { 1.0 } else { 0.0 };
    let (s, c) = psi.sin_cos();
    let rt = [[c, s], [-s, c]];
    let mut out = [[[0.0; 3]; 3]; 3];
    for (a, hess) in out.iter_mut().take(2).enumerate() {
        // T_bc = d^2 F_a / dV_b dV_c, then (R^T)' T R^T in the wind's axes.
        let t: [[f64; 2]; 2] = std::array::from_fn(|b| {
            std::array::from_fn(|cc| {
                -kh * (d(a, b) * u[cc] + d(a, cc) * u[b] + d(b, cc) * u[a] - u[a] * u[b] * u[cc])
            })
        });
        for i in 0..2 {
            for j in 0..2 {
                hess[i][j] = (0..2)
                    .map(|b| {
                        (0..2)
                            .map(|cc| rt[b][i] * t[b][cc] * rt[cc][j])
                            .sum::<f64>()
                    })
                    .sum();
            }
        }
    }
    out[2][2][2] = -2.0 * kv * if wa < 0.0 { -1.0 } else { 1.0 };
    out
}

/// One sample's measurement model linearised at `theta`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Linearisation {
    /// The measured force `z` ([`measured_force`]).
    pub z: [f64; 4],
    /// The predicted force `h(theta)`.
    pub h: [f64; 4],
    /// `d h / d theta`, 4 x 11.
    pub jacobian: [[f64; N_THETA]; 4],
    /// `b_i(mu_i)` of each propeller at its measured angle ([`thrust_direction`]).
    pub b: [[f64; 4]; 4],
    /// The thrust command held during the last period, clipped to `[0, f_max]`, N.
    pub f: [f64; 4],
    /// Whether `f_i + df_i > 0` at `theta` (the propeller is on the sloped side of its kink).
    pub active: [bool; 4],
    /// The predicted actual thrusts `a_i`, N.
    pub thrust: [f64; 4],
}

/// The actual thrust `(1 - e) max(f + df, 0)` of eq (10) with the plant's kink, N.
pub fn actual_thrust(f: f64, df: f64, e: f64) -> f64 {
    (1.0 - e) * (f + df).max(0.0)
}

/// Linearises the measurement model of one sample at `theta`: the state and body acceleration
/// measured now, the command held during the last period, the measured angles.
///
/// On the flat side of the kink (`f_i + df_i <= 0`) a propeller produces nothing whatever its
/// offset or loss, so both its columns are zero: its offset is only bounded there. On the
/// sloped side `d a_i / d df_i = 1 - e_i` and `d a_i / d e_i = -(f_i + df_i)`.
pub fn linearise(
    nominal: &Params,
    state: &State,
    nu_dot: &[f64; 4],
    command: &Command,
    mu: &[f64; 4],
    theta: &Theta,
) -> Linearisation {
    linearise_with(nominal, state, nu_dot, command, mu, &theta.wind, |i, f| {
        let x = f + theta.df[i];
        PropellerSlope {
            thrust: actual_thrust(f, theta.df[i], theta.e[i]),
            slope: (x > 0.0).then_some([1.0 - theta.e[i], -x]),
        }
    })
}

/// One propeller's actual thrust at the parameters and, on the sloped side of its kink, its
/// derivatives in the propeller's two parameters (slots `DF + i` and `E + i`).
struct PropellerSlope {
    /// The actual thrust `a_i`, N.
    thrust: f64,
    /// `d a_i / d` (first, second parameter), `None` on the flat side of the kink.
    slope: Option<[f64; 2]>,
}

/// The linearisation of one sample (as for [`linearise`]) at the wind `wind` with each
/// propeller's thrust law `propeller(i, f_i)` (`f_i` the clipped command): the drag and its
/// Jacobian in the wind, and each propeller's force `a_i b_i` with the columns
/// `(d a_i / d p) b_i` of its two parameters `p`.
fn linearise_with(
    nominal: &Params,
    state: &State,
    nu_dot: &[f64; 4],
    command: &Command,
    mu: &[f64; 4],
    wind: &[f64; 3],
    propeller: impl Fn(usize, f64) -> PropellerSlope,
) -> Linearisation {
    let t = nominal.allocation_matrix();
    let z = measured_force(nominal, state, nu_dot);
    let mut h = plant::dynamics::aerodynamic(nominal, state.eta[3], &state.nu, wind);
    let jw = drag_wind_jacobian(nominal, state.eta[3], &state.nu, wind);
    let mut jacobian = [[0.0; N_THETA]; 4];
    for j in 0..4 {
        jacobian[j][WIND..WIND + 3].copy_from_slice(&jw[j]);
    }
    let mut b = [[0.0; 4]; 4];
    let mut f = [0.0; 4];
    let mut active = [false; 4];
    let mut thrust = [0.0; 4];
    for i in 0..N_PROPELLERS {
        b[i] = thrust_direction(&t, i, mu[i]);
        f[i] = clip_thrust(command.f[i], nominal.f_max);
        let slope = propeller(i, f[i]);
        active[i] = slope.slope.is_some();
        thrust[i] = slope.thrust;
        for j in 0..4 {
            h[j] += thrust[i] * b[i][j];
            if let Some([first, second]) = slope.slope {
                jacobian[j][DF + i] = first * b[i][j];
                jacobian[j][E + i] = second * b[i][j];
            }
        }
    }
    Linearisation {
        z,
        h,
        jacobian,
        b,
        f,
        active,
        thrust,
    }
}

/// The filter's own coordinates of the propeller parameters: the thrust law is linear in them,
/// `a_i = max(g_i f_i + c_i, 0)`, with the gain `g_i = 1 - e_i` and the offset force
/// `c_i = (1 - e_i) df_i` (eq 10 multiplied out; valid for `g_i > 0`, and a dead propeller,
/// `g_i = 0`, has `c_i = 0`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Gains {
    /// Offset forces `c_i = (1 - e_i) df_i`, N.
    pub c: [f64; 4],
    /// Gains `g_i = 1 - e_i`, estimated unconstrained (see `GAIN_RANGE`).
    pub g: [f64; 4],
    /// Wind, inertial frame (z down), m/s.
    pub wind: [f64; 3],
}

/// Index of `c_1` in the filter's vector (`c_i` at `C + i`): the slots of `df`.
pub const C: usize = DF;
/// Index of `g_1` in the filter's vector (`g_i` at `G + i`): the slots of `e`.
pub const G: usize = E;

/// Below this gain the offset `df = c / g` is computed with `g` = `G_MIN`: the propeller gives
/// less than 5 % of its thrust and its offset is unobservable anyway (its standard deviation
/// is then at its cap).
pub const G_MIN: f64 = 0.05;

impl Gains {
    /// The vector `c_1..4, g_1..4, wind_x, wind_y, wind_z`.
    pub fn to_array(&self) -> [f64; N_THETA] {
        pack(&self.c, &self.g, &self.wind)
    }

    /// The inverse of [`Gains::to_array`].
    pub fn from_array(a: &[f64; N_THETA]) -> Self {
        let (c, g, wind) = unpack(a);
        Self { c, g, wind }
    }

    /// The parameters `df = c / max(g, G_MIN)`, `e = clamp(1 - g, 0, 1)`, wind (the filter's
    /// gain is unconstrained, the reported loss physical).
    pub fn theta(&self) -> Theta {
        Theta {
            df: std::array::from_fn(|i| self.c[i] / self.g[i].max(G_MIN)),
            e: std::array::from_fn(|i| (1.0 - self.g[i]).clamp(0.0, 1.0)),
            wind: self.wind,
        }
    }

    /// [`Gains::theta`] with the offset reported at the thrust commands `f` (clipped, N): where
    /// the unconstrained gain lies outside [0, 1] and the reported loss is clamped, the offset
    /// is the one that, with the reported loss, reproduces the identified thrust `g f + c` at
    /// `f`: `df = (g f + c) / g_r - f` with `g_r = clamp(g, G_MIN, 1)`. Inside, it is `c / g`.
    pub fn theta_at(&self, f: &[f64; 4]) -> Theta {
        let mut theta = self.theta();
        for (i, df) in theta.df.iter_mut().enumerate() {
            let g = self.g[i];
            if g > 1.0 {
                *df = (g * f[i] + self.c[i]) - f[i];
            }
        }
        theta
    }

    /// The filter's coordinates of `theta`.
    pub fn from_theta(theta: &Theta) -> Self {
        Self {
            c: std::array::from_fn(|i| (1.0 - theta.e[i]) * theta.df[i]),
            g: std::array::from_fn(|i| 1.0 - theta.e[i]),
            wind: theta.wind,
        }
    }
}

/// [`linearise`] in the filter's coordinates [`Gains`]: the Jacobian's propeller columns are
/// `d h / d c_i = b_i` and `d h / d g_i = f_i b_i` on the sloped side of the kink
/// (`g_i f_i + c_i > 0`), zero on the flat side.
pub fn linearise_gains(
    nominal: &Params,
    state: &State,
    nu_dot: &[f64; 4],
    command: &Command,
    mu: &[f64; 4],
    x: &Gains,
) -> Linearisation {
    linearise_with(nominal, state, nu_dot, command, mu, &x.wind, |i, f| {
        let lin = x.g[i] * f + x.c[i];
        let active = lin > 0.0 && x.g[i] > 0.0;
        PropellerSlope {
            thrust: if active { lin } else { 0.0 },
            slope: active.then_some([1.0, f]),
        }
    })
}

/// Clips a (finite) thrust command to `[0, f_max]` as the actuator does.
pub(crate) fn clip_thrust(f: f64, f_max: f64) -> f64 {
    f.max(0.0).min(f_max)
}
