//! Model parameters: Table 1 of the paper plus the terms the paper leaves out
//! (`docs/architecture.md`, Plant model).

use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use crate::error::PlantError;
use crate::propeller::allocation_matrix;
use crate::servo::Servo;

/// Mass of the aerostat, kg (Table 1).
pub const TABLE1_M: f64 = 72.0;
/// Yaw moment of inertia, kg m^2 (Table 1).
pub const TABLE1_IZ: f64 = 34.5941;
/// Added mass along x, kg (Table 1).
pub const TABLE1_M11: f64 = 10.8147;
/// Added mass along y, kg (Table 1).
pub const TABLE1_M22: f64 = 10.8147;
/// Added mass along z, kg (Table 1).
pub const TABLE1_M33: f64 = 38.9521;
/// Added yaw inertia, kg m^2 (Table 1).
pub const TABLE1_M66: f64 = 0.0;
/// Distance from each propeller to the volume centre, m (Table 1).
pub const TABLE1_RP: f64 = 2.81;
/// Largest thrust of one propeller, N (section 2.3: `f_i in (0, 20 N)`).
pub const PAPER_F_MAX: f64 = 20.0;

/// Gravitational acceleration, m/s^2. The paper gives none; 9.81 is standard gravity
/// (9.80665) rounded as engineering texts do. With the default neutral buoyancy `B = m g` it
/// cancels exactly, so it only matters when `buoyancy` is set on its own.
pub const DEFAULT_G: f64 = 9.81;
/// Air density, kg/m^3: ISA sea level (the paper flies a small aerostat at low altitude).
pub const DEFAULT_RHO: f64 = 1.225;
/// Drag coefficient of the flat spheroid, horizontal and vertical: 0.3 is the usual value
/// for a blunt, smooth body of revolution at the Reynolds numbers of a few m/s on a 5.6 m hull
/// (between a sphere's 0.47 subcritical and 0.2 supercritical; `docs/architecture.md`, Plant
/// model).
pub const DEFAULT_CD: f64 = 0.3;
/// Turbulent skin-friction coefficient of the hull used to derive the yaw damping: the rim
/// of the hull turns at `r R` = 0.3-3 m/s for r = 0.1-1 rad/s, a Reynolds number on the
/// circumference (`pi D` = 17.7 m, air viscosity 1.5e-5 m^2/s) of 3e5-3e6, where the flat-plate
/// law `0.074 Re^-0.2` gives 0.006-0.0038; 0.005 is the middle.
pub const DEFAULT_CF_SKIN: f64 = 0.005;
/// Yaw rate, rad/s, at which the linear and quadratic yaw damping torques are equal (the
/// choice behind `c_r1`, see [`Params::default`]).
pub const DEFAULT_YAW_CROSSOVER_RATE: f64 = 0.1;
/// Internal RK4 step, s (`docs/architecture.md`, Plant model: 1 ms). The fastest time
/// constants of the model are those of the drag: `(m + m11) / (rho Cd_h A_h |V|)` = 1.5 s at
/// 10 m/s and `(Iz + m66) / (2 c_r2 |r|)` = 1.1 s at 3 rad/s, so 1 ms is a thousandth of them
/// and the RK4 error (of order `(h / tau)^4`) is far below the rounding of the inputs; it also
/// divides the 10 ms communication step of the default experiment into ten whole sub-steps.
pub const DEFAULT_H_INT: f64 = 1e-3;

/// Hull diameter, m, estimated from the propeller arm: the four propellers sit on the rim of
/// the hull, so `D = 2 Rp` (5.62 m with Table 1).
pub fn hull_diameter(rp: f64) -> f64 {
    2.0 * rp
}

/// Hull height, m: the paper's length-diameter ratio 0.6 (section 2.1), `H = 0.6 D`.
pub fn hull_height(rp: f64) -> f64 {
    0.6 * hull_diameter(rp)
}

/// Quadratic yaw damping coefficient `c_r2`, N m s^2, of a hull spinning in still air.
///
/// The hull is taken as a cylinder of radius `R = D/2` and height `H`. Skin friction
/// `tau = 1/2 rho Cf (r rho')^2` at radius `rho'` gives
/// - on the side wall (area `2 pi R H`, arm `R`): `N = pi rho Cf H R^4 r^2`;
/// - on the top and bottom discs: `2 * int_0^R tau rho' 2 pi rho' d rho' = (2 pi / 5) rho Cf R^5 r^2`;
///
/// so `c_r2 = pi rho Cf R^4 (H + 2 R / 5)`; about 5.39 N m s^2 with the defaults. The
/// cylinder has a little more wetted area than the flat spheroid; the propeller pods and arms,
/// which are left out, add drag of the same order, so the estimate is kept as it is.
pub fn yaw_damping_quadratic(rho: f64, cf: f64, radius: f64, height: f64) -> f64 {
    PI * rho * cf * radius.powi(4) * (height + 0.4 * radius)
}

/// Parameters of the plant (eq 1-4 and the terms of `docs/architecture.md`, Plant model), SI
/// units throughout.
///
/// `Params::default()` holds the paper's values (Table 1, section 2.3) and the documented
/// choices of `docs/architecture.md` (Plant model). Deserialisation fills missing fields from
/// the defaults and refuses unknown ones; call [`Params::validate`] (or
/// [`crate::Aerostat::new`], which does) before use.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Params {
    /// Mass `m`, kg (Table 1: 72).
    pub m: f64,
    /// Added mass along x `m11`, kg (Table 1: 10.8147).
    pub m11: f64,
    /// Added mass along y `m22`, kg (Table 1: 10.8147).
    pub m22: f64,
    /// Added mass along z `m33`, kg (Table 1: 38.9521).
    pub m33: f64,
    /// Added yaw inertia `m66`, kg m^2 (Table 1: 0).
    pub m66: f64,
    /// Yaw moment of inertia `Iz`, kg m^2 (Table 1: 34.5941).
    pub iz: f64,
    /// Propeller arm `Rp`, m (Table 1: 2.81); enters `T` (eq 4).
    pub rp: f64,
    /// Largest thrust of one propeller, N (section 2.3: 20).
    pub f_max: f64,
    /// Gravitational acceleration, m/s^2 (9.81, see [`DEFAULT_G`]).
    pub g: f64,
    /// Buoyancy `B`, N, acting upward (default `m g`: neutral, so `F_GB = 0`).
    pub buoyancy: f64,
    /// Air density `rho`, kg/m^3 (1.225, ISA sea level).
    pub rho: f64,
    /// Horizontal drag coefficient `Cd_h` (0.3, see [`DEFAULT_CD`]).
    pub cd_h: f64,
    /// Horizontal reference area `A_h`, m^2: the side silhouette of the hull,
    /// an ellipse of axes `D` and `0.6 D`: `pi/4 D (0.6 D)` = 14.88 m^2.
    pub area_h: f64,
    /// Vertical drag coefficient `Cd_v` (0.3, see [`DEFAULT_CD`]).
    pub cd_v: f64,
    /// Vertical reference area `A_v`, m^2: the plan-view disc `pi/4 D^2` = 24.81 m^2.
    pub area_v: f64,
    /// Linear yaw damping `c_r1`, N m s (default `c_r2 * 0.1 rad/s` = 0.539, see
    /// [`Params::default`]).
    pub c_r1: f64,
    /// Quadratic yaw damping `c_r2`, N m s^2 (default 5.39, see [`yaw_damping_quadratic`]).
    pub c_r2: f64,
    /// Internal RK4 step of [`crate::Aerostat::step`], s (1e-3).
    pub h_int: f64,
    /// Largest angular rate of each vectoring servo, rad/s, > 0 (default `f64::INFINITY`: no
    /// limit, the paper's instantaneous actuator); see [`crate::servo`]. Serialised as `null`
    /// when infinite (JSON has no infinity).
    #[serde(with = "unlimited")]
    pub mu_rate_max: f64,
    /// Time constant of each vectoring servo's first-order lag, s, >= 0 (default 0: no lag).
    pub servo_tau: f64,
}

impl Default for Params {
    /// The paper's values (Table 1, `f_max` of section 2.3) and the choices of
    /// `docs/architecture.md` (Plant model).
    ///
    /// Derived defaults, with `D = 2 Rp` = 5.62 m ([`hull_diameter`]):
    /// - `area_h = pi/4 D (0.6 D)` = 14.884 m^2 and `area_v = pi/4 D^2` = 24.806 m^2;
    /// - `c_r2` from skin friction ([`yaw_damping_quadratic`] with [`DEFAULT_CF_SKIN`]) = 5.39;
    /// - `c_r1 = c_r2 * 0.1 rad/s` = 0.539 N m s: quadratic damping alone vanishes at small
    ///   rates (a slow turn would then decay only like 1/t), while below about 0.1 rad/s the
    ///   rim Reynolds number falls under 3e5 and the boundary layer is laminar, where friction
    ///   grows roughly in proportion to speed. Equal torques at 0.1 rad/s join the two regimes;
    ///   the resulting small-rate time constant `(Iz + m66) / c_r1` is about 64 s.
    fn default() -> Self {
        let rp = TABLE1_RP;
        let d = hull_diameter(rp);
        let c_r2 = yaw_damping_quadratic(DEFAULT_RHO, DEFAULT_CF_SKIN, d / 2.0, hull_height(rp));
        Params {
            m: TABLE1_M,
            m11: TABLE1_M11,
            m22: TABLE1_M22,
            m33: TABLE1_M33,
            m66: TABLE1_M66,
            iz: TABLE1_IZ,
            rp,
            f_max: PAPER_F_MAX,
            g: DEFAULT_G,
            buoyancy: TABLE1_M * DEFAULT_G,
            rho: DEFAULT_RHO,
            cd_h: DEFAULT_CD,
            area_h: PI / 4.0 * d * hull_height(rp),
            cd_v: DEFAULT_CD,
            area_v: PI / 4.0 * d * d,
            c_r1: c_r2 * DEFAULT_YAW_CROSSOVER_RATE,
            c_r2,
            h_int: DEFAULT_H_INT,
            mu_rate_max: f64::INFINITY,
            servo_tau: 0.0,
        }
    }
}

/// Requirement strings, shared by the checks and the error messages.
const POSITIVE: &str = "finite and > 0";
const NON_NEGATIVE: &str = "finite and >= 0";

fn check(field: &'static str, value: f64, positive: bool) -> Result<(), PlantError> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(())
    } else {
        Err(PlantError::InvalidParameter {
            field,
            value,
            requirement: if positive { POSITIVE } else { NON_NEGATIVE },
        })
    }
}

impl Params {
    /// Refuses NaN and infinite values, non-positive `m`, `iz`, `rp`, `f_max` and `h_int`,
    /// and negative added masses, `g`, `buoyancy`, density, drag coefficients, areas, yaw
    /// damping and `servo_tau`; `mu_rate_max` must be > 0 and may be infinite. The first bad field (in declaration order) is named in the error.
    pub fn validate(&self) -> Result<(), PlantError> {
        let fields: [(&'static str, f64, bool); 18] = [
            ("m", self.m, true),
            ("m11", self.m11, false),
            ("m22", self.m22, false),
            ("m33", self.m33, false),
            ("m66", self.m66, false),
            ("iz", self.iz, true),
            ("rp", self.rp, true),
            ("f_max", self.f_max, true),
            ("g", self.g, false),
            ("buoyancy", self.buoyancy, false),
            ("rho", self.rho, false),
            ("cd_h", self.cd_h, false),
            ("area_h", self.area_h, false),
            ("cd_v", self.cd_v, false),
            ("area_v", self.area_v, false),
            ("c_r1", self.c_r1, false),
            ("c_r2", self.c_r2, false),
            ("h_int", self.h_int, true),
        ];
        fields
            .iter()
            .try_for_each(|&(field, value, positive)| check(field, value, positive))?;
        // Infinity is the unlimited servo; NaN and non-positive rates are refused.
        if self.mu_rate_max.is_nan() || self.mu_rate_max <= 0.0 {
            return Err(PlantError::InvalidParameter {
                field: "mu_rate_max",
                value: self.mu_rate_max,
                requirement: "> 0 (infinity for an instantaneous servo)",
            });
        }
        check("servo_tau", self.servo_tau, false)
    }

    /// The vectoring servos these parameters describe.
    pub fn servo(&self) -> Servo {
        Servo {
            rate_max: self.mu_rate_max,
            tau: self.servo_tau,
        }
    }

    /// Diagonal of the mass matrix `M` of eq (2):
    /// `[m + m11, m + m22, m + m33, Iz + m66]` (kg, kg, kg, kg m^2).
    pub fn mass_diag(&self) -> [f64; 4] {
        [
            self.m + self.m11,
            self.m + self.m22,
            self.m + self.m33,
            self.iz + self.m66,
        ]
    }

    /// The allocation matrix `T` of eq (4) with this `rp`; see [`allocation_matrix`].
    pub fn allocation_matrix(&self) -> [[f64; 8]; 4] {
        allocation_matrix(self.rp)
    }
}

/// Serde for a rate whose infinity means "no limit": `null` in formats without infinity.
mod unlimited {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(rate: &f64, s: S) -> Result<S::Ok, S::Error> {
        if *rate == f64::INFINITY {
            s.serialize_none()
        } else {
            s.serialize_some(rate)
        }
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::INFINITY))
    }
}
