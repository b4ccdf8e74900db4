//! The paper's fault-force formulas (eq 5-8, 11, 13, 16), kept apart from the exact actuator
//! ([`crate::actuate`]) so the two can be compared.
//!
//! Every per-propeller function takes the nominal thrust `f` (N) and angle `mu` (rad) and
//! returns the fault indirect forces `(df_H, df_V)` = actual minus nominal, N, in the form the
//! paper writes them. Eq 5, 7, 8 and 13 are exact; eq 6 and 11 drop the terms of second order
//! in `dmu` and in `df * dmu`.

/// Thrust offset, eq (5): `(df sin mu, -df cos mu)`. Exact (linear in `df`).
pub fn thrust_offset(_f: f64, mu: f64, df: f64) -> (f64, f64) {
    (df * mu.sin(), -df * mu.cos())
}

/// Angle offset, eq (6), first order in `dmu`: `(f cos mu dmu, f sin mu dmu)`.
/// The exact change is `(f (sin(mu + dmu) - sin mu), f (cos mu - cos(mu + dmu)))`.
pub fn angle_offset(f: f64, mu: f64, dmu: f64) -> (f64, f64) {
    (f * mu.cos() * dmu, f * mu.sin() * dmu)
}

/// Angle stuck at `mu_stuck`, eq (7): `(f (sin mu0 - sin mu), f (cos mu - cos mu0))`.
/// Exact: the paper does not linearise it because the stuck angle can be anywhere.
pub fn angle_stuck(f: f64, mu: f64, mu_stuck: f64) -> (f64, f64) {
    (
        f * (mu_stuck.sin() - mu.sin()),
        f * (mu.cos() - mu_stuck.cos()),
    )
}

/// Efficiency loss, eq (8): `(-e f_H^n, -e f_V^n) = (-e f sin mu, e f cos mu)`. Exact.
pub fn efficiency_loss(f: f64, mu: f64, e: f64) -> (f64, f64) {
    (-e * f * mu.sin(), e * f * mu.cos())
}

/// Combined thrust offset, angle offset and efficiency loss (not stuck), eq (11):
///
/// `df_H = -e f sin mu + (1 - e)(f cos mu dmu + sin mu df)`,
/// `df_V =  e f cos mu + (1 - e)(f sin mu dmu - cos mu df)`.
///
/// First order: it drops the `dmu^2` terms and the cross term `(1 - e) df dmu`, which the
/// exact actuator ([`crate::actuate`], eq 10 left-hand side) keeps.
pub fn combined_not_stuck(f: f64, mu: f64, df: f64, dmu: f64, e: f64) -> (f64, f64) {
    let (s, c) = mu.sin_cos();
    (
        -e * f * s + (1.0 - e) * (f * c * dmu + s * df),
        e * f * c + (1.0 - e) * (f * s * dmu - c * df),
    )
}

/// Combined stuck angle, thrust offset and efficiency loss, eq (13):
///
/// `df_H = (1 - e)(f + df) sin mu0 - f sin mu`, `df_V = f cos mu - (1 - e)(f + df) cos mu0`.
///
/// Exact as long as `f + df >= 0`; the actuator clamps a negative `f + df` at zero.
pub fn combined_stuck(f: f64, mu: f64, df: f64, e: f64, mu_stuck: f64) -> (f64, f64) {
    let thrust = (1.0 - e) * (f + df);
    (
        thrust * mu_stuck.sin() - f * mu.sin(),
        f * mu.cos() - thrust * mu_stuck.cos(),
    )
}

/// `S_f` of eq (16), 8x4, rows `[H1..H4, V1..V4]`: `S_f[i][i] = sin mu_i`,
/// `S_f[4 + i][i] = -cos mu_i`, so `S_f df` is the thrust-offset part of eq (5) for all
/// propellers.
pub fn s_f(mu: &[f64; 4]) -> [[f64; 4]; 8] {
    let mut s = [[0.0; 4]; 8];
    for (i, m) in mu.iter().enumerate() {
        s[i][i] = m.sin();
        s[4 + i][i] = -m.cos();
    }
    s
}

/// `S_mu` of eq (16), 8x4, rows `[H1..H4, V1..V4]`: `S_mu[i][i] = f_i cos mu_i`,
/// `S_mu[4 + i][i] = f_i sin mu_i`, so `S_mu dmu` is eq (6) for all propellers.
///
/// Corrects a typo of the paper, whose lower block reads `f_4 sin mu_i` in every row;
/// eq (6) gives `f_i sin mu_i`.
pub fn s_mu(f: &[f64; 4], mu: &[f64; 4]) -> [[f64; 4]; 8] {
    let mut s = [[0.0; 4]; 8];
    for i in 0..4 {
        let (sn, c) = mu[i].sin_cos();
        s[i][i] = f[i] * c;
        s[4 + i][i] = f[i] * sn;
    }
    s
}

/// `S [df; dmu] = S_f df + S_mu dmu` of eq (16): the first-order fault indirect forces of
/// thrust and angle offsets, returned as `(df_H, df_V)` per propeller.
pub fn offset_forces(
    f: &[f64; 4],
    mu: &[f64; 4],
    df: &[f64; 4],
    dmu: &[f64; 4],
) -> ([f64; 4], [f64; 4]) {
    let sf = s_f(mu);
    let smu = s_mu(f, mu);
    let mut out = [0.0; 8];
    for (k, o) in out.iter_mut().enumerate() {
        *o = (0..4).map(|i| sf[k][i] * df[i] + smu[k][i] * dmu[i]).sum();
    }
    (
        [out[0], out[1], out[2], out[3]],
        [out[4], out[5], out[6], out[7]],
    )
}

/// The paper's fault indirect forces for a general fault of one propeller: eq (13) when
/// `fault.stuck`, eq (11) otherwise. Both reduce to the single-fault forms (eq 5-8) when only
/// one fault is present.
pub fn fault(f: f64, mu: f64, fault: &crate::PropellerFault) -> (f64, f64) {
    if fault.stuck {
        combined_stuck(f, mu, fault.df, fault.e, fault.mu_stuck)
    } else {
        combined_not_stuck(f, mu, fault.df, fault.dmu, fault.e)
    }
}
