//! Eq (1)-(2) worked by hand: from rest the body accelerations are the thrust divided by the
//! diagonal mass matrix M = diag(m + m11, m + m22, m + m33, Iz + m66); J(psi) rotates the body
//! velocity into the inertial frame; the buoyancy deficit, the drag and the wind act with the
//! signs of a z-down frame.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use common::{assert_all_close, fig3_command};
use plant::dynamics::{aerodynamic, coriolis, gravity_buoyancy, kinematics};
use plant::{actuate, derivatives, Aerostat, Command, Faults, Params, State};

const TOL: f64 = 1e-12;

#[test]
fn accelerations_from_rest_divide_thrust_by_the_mass_matrix() {
    let plant = Aerostat::new(Params::default(), State::default()).unwrap();
    let p = plant.params().clone();
    let none = Faults::default();
    // Fig. 3: Fx = 40 sqrt2 = 56.568542 N -> udot = 56.568542 / 82.8147 = 0.683074 m/s^2.
    let a = actuate(&fig3_command(), &none, &p);
    let acc = plant.acceleration(&a, &[0.0; 3]);
    assert!((acc[0] - 0.683074).abs() < 1e-6, "{acc:?}");
    assert_all_close(
        "fig3",
        &acc,
        &[40.0 * 2f64.sqrt() / 82.8147, 0.0, 0.0, 0.0],
        TOL,
    );
    // All up at 10 N: Fz = -40 N -> wdot = -40 / (72 + 38.9521) = -0.360516 m/s^2 (rising).
    let up = Command {
        f: [10.0; 4],
        mu: [0.0; 4],
    };
    let acc = plant.acceleration(&actuate(&up, &none, &p), &[0.0; 3]);
    assert!((acc[2] - -0.360516).abs() < 1e-6);
    assert_all_close("up", &acc, &[0.0, 0.0, -40.0 / 110.9521, 0.0], TOL);
    // All tangential at 10 N: Mpsi = -4 * 2.81 * 10 = -112.4 N m -> rdot = -112.4 / 34.5941
    // = -3.249109 rad/s^2.
    let yaw = Command {
        f: [10.0; 4],
        mu: [FRAC_PI_2; 4],
    };
    let acc = plant.acceleration(&actuate(&yaw, &none, &p), &[0.0; 3]);
    assert!((acc[3] - -3.249109).abs() < 1e-6);
    assert_all_close("yaw", &acc, &[0.0, 0.0, 0.0, -112.4 / 34.5941], 1e-12);
    // Same M with a diagonal thrust in every axis: X_dot_j = F_j / M_jj.
    let thrust = [3.0, -4.0, 5.0, -6.0];
    let d = derivatives(&p, &State::default(), &thrust, &[0.0; 3]);
    let want = [
        3.0 / 82.8147,
        -4.0 / 82.8147,
        5.0 / 110.9521,
        -6.0 / 34.5941,
    ];
    assert_all_close("diag", &d.nu, &want, TOL);
    assert_eq!(d.eta, [0.0; 4]);
}

#[test]
fn kinematics_rotates_body_velocity_by_yaw() {
    // psi = pi/2: body x points along inertial y, body y along inertial -x.
    let eta = [0.0, 0.0, 0.0, FRAC_PI_2];
    assert_all_close(
        "u",
        &kinematics(&eta, &[1.0, 0.0, 0.0, 0.0]),
        &[0.0, 1.0, 0.0, 0.0],
        TOL,
    );
    assert_all_close(
        "v",
        &kinematics(&eta, &[0.0, 1.0, 0.0, 0.0]),
        &[-1.0, 0.0, 0.0, 0.0],
        TOL,
    );
    // w and r pass through: zdot = w, psidot = r.
    assert_all_close(
        "wr",
        &kinematics(&eta, &[0.0, 0.0, 2.0, 3.0]),
        &[0.0, 0.0, 2.0, 3.0],
        TOL,
    );
    // psi = pi/6, u = 2: xdot = 2 cos 30 = sqrt3, ydot = 2 sin 30 = 1.
    let k = kinematics(&[5.0, 5.0, 5.0, PI / 6.0], &[2.0, 0.0, 0.0, 0.0]);
    assert_all_close("30deg", &k, &[3f64.sqrt(), 1.0, 0.0, 0.0], TOL);
}

#[test]
fn buoyancy_deficit_sinks_and_surplus_rises() {
    // B = m g - 10 N: F_GB = (0, 0, 10, 0), wdot = 10 / 110.9521 = 0.090129 m/s^2 (z down).
    let p = Params {
        buoyancy: 72.0 * 9.81 - 10.0,
        ..Params::default()
    };
    assert_all_close("F_GB", &gravity_buoyancy(&p), &[0.0, 0.0, 10.0, 0.0], 1e-9);
    let d = derivatives(&p, &State::default(), &[0.0; 4], &[0.0; 3]);
    assert!((d.nu[2] - 10.0 / 110.9521).abs() < 1e-9);
    let p = Params {
        buoyancy: 72.0 * 9.81 + 10.0,
        ..Params::default()
    };
    let d = derivatives(&p, &State::default(), &[0.0; 4], &[0.0; 3]);
    assert!((d.nu[2] + 10.0 / 110.9521).abs() < 1e-9);
    assert_eq!(
        gravity_buoyancy(&Params::default()),
        [0.0; 4],
        "neutral by default"
    );
}

#[test]
fn drag_and_coriolis_terms_by_hand() {
    let p = Params::default();
    // u = 2, v = 0 (still air): |V_h| = 2, Fx = -1/2 * 1.225 * 0.3 * A_h * 2 * 2
    // = -0.18375 * 14.883798 * 4 = -10.939591 N.
    let fa = aerodynamic(&p, 0.0, &[2.0, 0.0, 0.0, 0.0], &[0.0; 3]);
    assert!((fa[0] - -10.939591).abs() < 1e-5, "{fa:?}");
    // Horizontal drag is isotropic: u = v = sqrt2 gives the same magnitude at 45 degrees.
    let s = 2f64.sqrt();
    let fa45 = aerodynamic(&p, 0.0, &[s, s, 0.0, 0.0], &[0.0; 3]);
    assert!((fa45[0].hypot(fa45[1]) - 10.939591).abs() < 1e-5);
    // w = -1 (rising at 1 m/s): Fz = -1/2 * 1.225 * 0.3 * A_v * |-1| * (-1) = +4.558 N (down).
    let fz = aerodynamic(&p, 0.0, &[0.0, 0.0, -1.0, 0.0], &[0.0; 3])[2];
    assert!((fz - 0.18375 * p.area_v).abs() < 1e-12 && fz > 0.0);
    // r = 1 rad/s: Mpsi = -(c_r1 + c_r2) = -1.1 c_r2 = -5.933 N m; r = -1 is antisymmetric.
    let m1 = aerodynamic(&p, 0.0, &[0.0, 0.0, 0.0, 1.0], &[0.0; 3])[3];
    let m2 = aerodynamic(&p, 0.0, &[0.0, 0.0, 0.0, -1.0], &[0.0; 3])[3];
    assert!((m1 - -(p.c_r1 + p.c_r2)).abs() < 1e-12 && (m1 + m2).abs() < 1e-12);
    // F_I with u = 1, v = 2, r = 0.5 and m11 = 10, m22 = 20: ((72 + 20) 2 0.5, -(72 + 10) 0.5,
    // 0, (10 - 20) 2) = (92, -41, 0, -20).
    let q = Params {
        m11: 10.0,
        m22: 20.0,
        ..p
    };
    assert_eq!(
        coriolis(&q, &[1.0, 2.0, 0.0, 0.5]),
        [92.0, -41.0, 0.0, -20.0]
    );
}

#[test]
fn wind_is_rotated_into_the_body_and_pushes_downwind() {
    // Wind 2 m/s along inertial +x, body yawed to psi = pi/2: in the body the wind blows along
    // -y (R^T (2, 0) = (0, -2)), airspeed v_a = 0 - (-2) = 2, drag Fy = -10.939591 N, so
    // vdot = -10.939591 / 82.8147 = -0.132097 m/s^2: body -y is inertial +x, downwind.
    let p = Params::default();
    let s = State {
        eta: [0.0, 0.0, 0.0, FRAC_PI_2],
        nu: [0.0; 4],
    };
    let d = derivatives(&p, &s, &[0.0; 4], &[2.0, 0.0, 0.0]);
    assert!(
        d.nu[0].abs() < 1e-12 && (d.nu[1] - -0.132097).abs() < 1e-6,
        "{:?}",
        d.nu
    );
    let mut plant = Aerostat::new(p, s).unwrap();
    plant
        .step(
            &Command::default(),
            &Faults::default(),
            &[2.0, 0.0, 0.0],
            1.0,
        )
        .unwrap();
    let st = plant.state();
    // Drift over 1 s about 1/2 * 0.132 * 1^2 = 0.066 m downwind (drag falls as it speeds up).
    assert!(
        st.eta[0] > 0.06 && st.eta[0] < 0.067 && st.eta[1].abs() < 1e-9,
        "{st:?}"
    );
    // Vertical wind: 1 m/s upward (wind_z = -1) on a body at rest lifts it: w_a = 1,
    // Fz = -0.18375 A_v < 0.
    let p = Params::default();
    let d = derivatives(&p, &State::default(), &[0.0; 4], &[0.0, 0.0, -1.0]);
    assert!((d.nu[2] - -0.18375 * p.area_v / 110.9521).abs() < 1e-12);
}
