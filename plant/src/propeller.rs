//! The vectored propellers: force decomposition (eq 3), allocation matrix (eq 4), actuator
//! limits and the exact faulty actuator (eq 9, 10, 12).

use std::f64::consts::{FRAC_1_SQRT_2, PI, TAU};

use serde::{Deserialize, Serialize};

use crate::error::PlantError;
use crate::fault::Faults;
use crate::params::Params;
use crate::N_PROPELLERS;

/// Indirect forces of one propeller, eq (3): `(f_H, f_V) = (f sin mu, -f cos mu)`, N.
///
/// `f_V` is along the body z axis, which points down, so `mu = 0` pushes up.
pub fn propeller_forces(f: f64, mu: f64) -> (f64, f64) {
    let (s, c) = mu.sin_cos();
    (f * s, -f * c)
}

/// The forces of a unit thrust at `mu`, `(sin mu, -cos mu)`: [`propeller_forces`] is `f`
/// times it, to the bit, so a caller with two thrusts at one angle needs one sine and cosine.
pub fn unit_forces(mu: f64) -> (f64, f64) {
    let (s, c) = mu.sin_cos();
    (s, -c)
}

/// Wraps an angle into (-pi, pi], rad. Angles already inside are returned unchanged (no
/// rounding); NaN and infinities give NaN.
pub fn wrap_angle(mu: f64) -> f64 {
    if mu > -PI && mu <= PI {
        return mu;
    }
    // rem_euclid lies in [0, 2 pi] (it can round up to 2 pi for tiny negative inputs).
    let w = mu.rem_euclid(TAU);
    if w > PI {
        w - TAU
    } else {
        w
    }
}

/// The constant allocation matrix `T` of eq (4), mapping
/// `f_HV = [f1H f2H f3H f4H f1V f2V f3V f4V]` (N) to `[Fx Fy Fz Mpsi]` (N, N, N, N m).
///
/// The propellers sit at 45 degrees to the body x axis (section 2.1), so each horizontal
/// force contributes `+-sqrt(2)/2` to Fx and Fy and `-Rp` to the yaw moment; the vertical
/// forces add up in Fz.
pub fn allocation_matrix(rp: f64) -> [[f64; 8]; 4] {
    let h = FRAC_1_SQRT_2;
    [
        [h, h, -h, -h, 0.0, 0.0, 0.0, 0.0],
        [-h, h, h, -h, 0.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0],
        [-rp, -rp, -rp, -rp, 0.0, 0.0, 0.0, 0.0],
    ]
}

/// Direct forces `T f_HV` (eq 4) of the indirect forces `f_h` (the `f_iH`) and `f_v`
/// (the `f_iV`): `[Fx Fy Fz Mpsi]`.
pub fn direct_forces(rp: f64, f_h: &[f64; 4], f_v: &[f64; 4]) -> [f64; 4] {
    let t = allocation_matrix(rp);
    let mut out = [0.0; 4];
    for (row, o) in t.iter().zip(out.iter_mut()) {
        *o = (0..N_PROPELLERS)
            .map(|i| row[i] * f_h[i] + row[N_PROPELLERS + i] * f_v[i])
            .sum();
    }
    out
}

/// Commands to the four propellers: thrust `f` (N) and vectoring angle `mu` (rad).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Command {
    /// Commanded thrust `f_i`, N; clipped to [0, f_max] by the actuator.
    pub f: [f64; 4],
    /// Commanded vectoring angle `mu_i`, rad; wrapped to (-pi, pi] by the actuator.
    pub mu: [f64; 4],
}

impl Command {
    /// Refuses NaN or infinite thrusts and angles, naming the first one.
    pub fn validate(&self) -> Result<(), PlantError> {
        check_finite("f", &self.f)?;
        check_finite("mu", &self.mu)
    }
}

/// Refuses the first non-finite entry of an input array `field`.
pub(crate) fn check_finite(field: &'static str, values: &[f64]) -> Result<(), PlantError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(PlantError::NonFiniteInput {
            field,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// What the four (possibly faulty) propellers actually do for one command.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Actuation {
    /// Actual thrust `(1 - e)(f + df)` (with `f + df` clamped at 0), N.
    pub f: [f64; 4],
    /// Actual vectoring angle, wrapped to (-pi, pi], rad: `mu + dmu`, or `mu_stuck` if stuck.
    pub mu: [f64; 4],
    /// Actual horizontal indirect forces `f_iH^r` (eq 3 with faults), N.
    pub f_h: [f64; 4],
    /// Actual vertical indirect forces `f_iV^r` (eq 3 with faults), N.
    pub f_v: [f64; 4],
    /// Horizontal fault forces `f_iH^f = f_iH^r - f_iH^n` (eq 9), N.
    pub df_h: [f64; 4],
    /// Vertical fault forces `f_iV^f = f_iV^r - f_iV^n` (eq 9), N.
    pub df_v: [f64; 4],
    /// Actual direct forces `F_T^r = T f_HV^r = [Fx Fy Fz Mpsi]` (eq 4, 14).
    pub forces: [f64; 4],
    /// Nominal direct forces `F_T^n`: `T f_HV` of the fault-free actuator with the same
    /// (clipped and wrapped) command.
    pub nominal_forces: [f64; 4],
    /// Direct fault forces `F_T^f = F_T^r - F_T^n` (eq 14, 16).
    pub fault_forces: [f64; 4],
}

/// Applies the actuator limits and the faults to a command, exactly (eq 10 and 12, not the
/// linearised eq 5-8, 11).
///
/// For each propeller: the nominal thrust is `f = clip(f_cmd, 0, f_max)` and the nominal angle
/// `mu = wrap(mu_cmd)` into (-pi, pi]. The actual thrust is `(1 - e) max(f + df, 0)`: a
/// propeller cannot reverse, so a negative thrust offset larger than `f` leaves it at zero
/// (eq 10 and 12 would give a reversed force). The actual thrust is *not* clipped at `f_max`:
/// a thrust offset is a fault of the output, which the paper drives beyond the limit
/// (`f = 20 N, df = 10 N` in Fig. 3). The actual angle is `mu + dmu` (not stuck) or `mu_stuck`
/// (stuck), reported wrapped into (-pi, pi]; wrapping does not change the forces.
///
/// The nominal actuation is the same command without faults; fault forces are actual minus
/// nominal (eq 9, 11, 13), per propeller and through `T` (eq 4).
///
/// `params` is expected to be valid ([`Params::validate`]); non-finite commands or faults
/// give NaN forces here, and [`crate::Aerostat::step`] refuses them before calling this.
pub fn actuate(cmd: &Command, faults: &Faults, params: &Params) -> Actuation {
    let mut a = Actuation::default();
    let mut nominal_h = [0.0; 4];
    let mut nominal_v = [0.0; 4];
    for i in 0..N_PROPELLERS {
        let f_nom = clip_thrust(cmd.f[i], params.f_max);
        let mu_nom = wrap_angle(cmd.mu[i]);
        let unit_nom = unit_forces(mu_nom);
        (nominal_h[i], nominal_v[i]) = (f_nom * unit_nom.0, f_nom * unit_nom.1);

        let fault = &faults[i];
        let f_act = (1.0 - fault.e) * (f_nom + fault.df).max(0.0);
        let mu_act = if fault.stuck {
            wrap_angle(fault.mu_stuck)
        } else {
            wrap_angle(mu_nom + fault.dmu)
        };
        a.f[i] = f_act;
        a.mu[i] = mu_act;
        // Without an angle fault the actual angle is the commanded one: one sine and cosine.
        let unit = if mu_act == mu_nom {
            unit_nom
        } else {
            unit_forces(mu_act)
        };
        (a.f_h[i], a.f_v[i]) = (f_act * unit.0, f_act * unit.1);
        a.df_h[i] = a.f_h[i] - nominal_h[i];
        a.df_v[i] = a.f_v[i] - nominal_v[i];
    }
    a.forces = direct_forces(params.rp, &a.f_h, &a.f_v);
    a.nominal_forces = direct_forces(params.rp, &nominal_h, &nominal_v);
    for j in 0..4 {
        a.fault_forces[j] = a.forces[j] - a.nominal_forces[j];
    }
    a
}

/// Clips a thrust command to [0, f_max]; NaN stays NaN (`f64::clamp` would panic on a NaN
/// bound, `max`/`min` would silently turn a NaN command into a number).
fn clip_thrust(f: f64, f_max: f64) -> f64 {
    if f.is_nan() {
        f
    } else {
        f.max(0.0).min(f_max)
    }
}
