//! The default parameters are the paper's Table 1 (and the values derived in
//! `docs/architecture.md`, Plant model), and every
//! invalid value (non-positive mass, negative area, NaN, ...) is refused with an error that
//! names the field.

use std::f64::consts::PI;

use plant::{Params, PlantError};

#[test]
fn defaults_are_table_1_and_design_values() {
    let p = Params::default();
    assert_eq!(
        (p.m, p.iz, p.m11, p.m22, p.m33, p.m66, p.rp),
        (72.0, 34.5941, 10.8147, 10.8147, 38.9521, 0.0, 2.81)
    );
    assert_eq!(
        (p.f_max, p.g, p.rho, p.cd_h, p.cd_v, p.h_int),
        (20.0, 9.81, 1.225, 0.3, 0.3, 1e-3)
    );
    // Neutral buoyancy: B = m g = 72 * 9.81 = 706.32 N.
    assert!((p.buoyancy - 706.32).abs() < 1e-9);
    // D = 2 Rp = 5.62 m: A_h = pi/4 * 5.62 * 3.372 = 14.8838 m^2, A_v = pi/4 * 5.62^2 = 24.8063.
    assert!((p.area_h - PI / 4.0 * 5.62 * 3.372).abs() < 1e-9);
    assert!((p.area_v - PI / 4.0 * 5.62 * 5.62).abs() < 1e-9);
    assert!((p.area_h - 14.8838).abs() < 1e-4 && (p.area_v - 24.8063).abs() < 1e-4);
    // c_r2 = pi rho Cf R^4 (H + 0.4 R) with R = 2.81, H = 3.372, Cf = 0.005:
    // 2.81^4 = 62.3487, H + 0.4 R = 4.496, pi * 1.225 * 0.005 = 0.0192423 -> 5.3940.
    assert!((p.c_r2 - 5.3940).abs() < 1e-3, "c_r2 = {}", p.c_r2);
    assert!((p.c_r1 - 0.1 * p.c_r2).abs() < 1e-12);
    assert_eq!(p.validate(), Ok(()));
    // M = diag(72 + 10.8147, 72 + 10.8147, 72 + 38.9521, 34.5941 + 0), eq (2).
    assert_eq!(p.mass_diag(), [82.8147, 82.8147, 110.9521, 34.5941]);
}

fn refused_field(p: &Params) -> &'static str {
    match p.validate() {
        Err(PlantError::InvalidParameter { field, .. }) => field,
        other => panic!("expected InvalidParameter, got {other:?}"),
    }
}

/// A default parameter set with one field changed.
fn with(set: fn(&mut Params, f64), x: f64) -> Params {
    let mut p = Params::default();
    set(&mut p, x);
    p
}

#[test]
fn invalid_values_are_refused_naming_the_field() {
    let base = Params::default();
    let cases: [(&str, Params); 13] = [
        ("m", with(|p, x| p.m = x, 0.0)),
        ("m", with(|p, x| p.m = x, -72.0)),
        ("iz", with(|p, x| p.iz = x, 0.0)),
        ("m33", with(|p, x| p.m33 = x, -1.0)),
        ("m66", with(|p, x| p.m66 = x, f64::NAN)),
        ("area_h", with(|p, x| p.area_h = x, -0.1)),
        ("area_v", with(|p, x| p.area_v = x, f64::INFINITY)),
        ("rp", with(|p, x| p.rp = x, 0.0)),
        ("f_max", with(|p, x| p.f_max = x, -20.0)),
        ("rho", with(|p, x| p.rho = x, f64::NAN)),
        ("c_r2", with(|p, x| p.c_r2 = x, -5.0)),
        ("h_int", with(|p, x| p.h_int = x, 0.0)),
        ("buoyancy", with(|p, x| p.buoyancy = x, f64::NEG_INFINITY)),
    ];
    for (want, p) in cases {
        assert_eq!(refused_field(&p), want);
    }
    // Zero added masses and zero drag are physical (m66 = 0 in Table 1; drag off in tests).
    let ok = Params {
        m11: 0.0,
        rho: 0.0,
        c_r1: 0.0,
        c_r2: 0.0,
        ..base
    };
    assert_eq!(ok.validate(), Ok(()));
}

#[test]
fn error_message_names_field_and_value() {
    let p = Params {
        area_h: -2.5,
        ..Params::default()
    };
    let msg = p.validate().unwrap_err().to_string();
    assert!(msg.contains("`area_h`") && msg.contains("-2.5"), "{msg}");
}
