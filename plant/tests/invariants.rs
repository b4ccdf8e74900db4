//! Physics invariants of eq (1)-(2) under RK4: rest stays rest under neutral buoyancy; with
//! drag off and no thrust the inertial horizontal momentum R(psi)[M11 u, M22 v] and the kinetic
//! energy 1/2 X'MX are conserved through a yawing motion (also with m11 != m22, where the Munk
//! moment acts); with drag on the kinetic energy decreases; RK4 is fourth order (halving the
//! step cuts the error about 16x).

use plant::dynamics::{inertial_momentum, kinetic_energy};
use plant::{derivatives, rk4_step, Aerostat, Command, Faults, Params, State};

fn drag_off() -> Params {
    // m22 != m11 so that the Coriolis terms and the Munk moment (m11 - m22) u v all act.
    Params {
        rho: 0.0,
        c_r1: 0.0,
        c_r2: 0.0,
        m22: 25.0,
        ..Params::default()
    }
}

fn moving() -> State {
    State {
        eta: [1.0, -2.0, 3.0, 0.4],
        nu: [1.0, 0.5, 0.2, 0.3],
    }
}

#[test]
fn rest_stays_rest_under_neutral_buoyancy() {
    let initial = State {
        eta: [3.0, -4.0, -10.0, 1.0],
        nu: [0.0; 4],
    };
    let mut plant = Aerostat::new(Params::default(), initial).unwrap();
    // Zero thrust at any angle gives zero force (eq 3 with f = 0).
    let cmd = Command {
        f: [0.0; 4],
        mu: [0.3, -1.0, 2.0, 3.0],
    };
    for _ in 0..100 {
        plant
            .step(&cmd, &Faults::default(), &[0.0; 3], 0.1)
            .unwrap();
    }
    assert_eq!(*plant.state(), initial);
}

#[test]
fn momentum_and_energy_rates_vanish_without_drag() {
    // d/dt R(psi) [M1 u, M2 v] = R(psi)(r J [M1 u, M2 v] + [M1 udot, M2 vdot]) with
    // J = [[0, -1], [1, 0]], and dKE/dt = sum M_j X_j Xdot_j: both zero exactly for F_I.
    let p = drag_off();
    let s = moving();
    let d = derivatives(&p, &s, &[0.0; 4], &[0.0; 3]);
    let m = p.mass_diag();
    let (u, v, r) = (s.nu[0], s.nu[1], s.nu[3]);
    let body = [
        -r * m[1] * v + m[0] * d.nu[0],
        r * m[0] * u + m[1] * d.nu[1],
    ];
    assert!(body[0].abs() < 1e-12 && body[1].abs() < 1e-12, "{body:?}");
    let dke: f64 = (0..4).map(|j| m[j] * s.nu[j] * d.nu[j]).sum();
    assert!(dke.abs() < 1e-12, "{dke}");
}

#[test]
fn momentum_and_energy_are_conserved_through_a_yawing_motion() {
    let p = drag_off();
    let mut s = moving();
    let p0 = inertial_momentum(&p, &s);
    let e0 = kinetic_energy(&p, &s);
    // 10 s at h = 0.01: the Munk moment turns psi by more than 2 rad while u and v exchange.
    for _ in 0..1000 {
        s = rk4_step(&p, &s, &[0.0; 4], &[0.0; 3], 0.01);
    }
    let p1 = inertial_momentum(&p, &s);
    let e1 = kinetic_energy(&p, &s);
    assert!((s.eta[3] - 0.4).abs() > 2.0, "it yawed: psi = {}", s.eta[3]);
    let scale = p0[0].hypot(p0[1]);
    assert!((p1[0] - p0[0]).abs() < 1e-8 * scale && (p1[1] - p0[1]).abs() < 1e-8 * scale);
    assert!((e1 - e0).abs() < 1e-8 * e0, "{e0} -> {e1}");
    // The body velocities did change (the invariant is not trivial).
    assert!((s.nu[0] - 1.0).abs() > 0.1);
}

#[test]
fn drag_makes_kinetic_energy_decrease() {
    let p = Params::default();
    let mut s = moving();
    let mut e = kinetic_energy(&p, &s);
    for _ in 0..200 {
        s = rk4_step(&p, &s, &[0.0; 4], &[0.0; 3], 0.05);
        let e_next = kinetic_energy(&p, &s);
        assert!(e_next < e, "energy rose: {e} -> {e_next}");
        e = e_next;
    }
}

fn error_after(p: &Params, h: f64, t_end: f64, reference: &State) -> f64 {
    let thrust = [20.0, 10.0, -5.0, 10.0];
    let mut s = State {
        eta: [0.0; 4],
        nu: [2.0, 1.0, 0.5, 0.5],
    };
    let n = (t_end / h).round() as usize;
    for _ in 0..n {
        s = rk4_step(p, &s, &thrust, &[0.5, -0.3, 0.0], h);
    }
    s.eta
        .iter()
        .chain(s.nu.iter())
        .zip(reference.eta.iter().chain(reference.nu.iter()))
        .map(|(a, b)| (a - b) * (a - b))
        .sum::<f64>()
        .sqrt()
}

#[test]
fn rk4_error_shrinks_16x_when_the_step_halves() {
    // Drag, Coriolis and wind on; the airspeed stays away from zero so the |V| terms are
    // smooth. Global error of a fourth-order method: C h^4, ratio 2^4 = 16 per halving.
    let p = Params::default();
    let t_end = 4.0;
    let thrust = [20.0, 10.0, -5.0, 10.0];
    let mut reference = State {
        eta: [0.0; 4],
        nu: [2.0, 1.0, 0.5, 0.5],
    };
    for _ in 0..4000 {
        reference = rk4_step(&p, &reference, &thrust, &[0.5, -0.3, 0.0], 1e-3);
    }
    let e1 = error_after(&p, 0.2, t_end, &reference);
    let e2 = error_after(&p, 0.1, t_end, &reference);
    let e3 = error_after(&p, 0.05, t_end, &reference);
    let (r1, r2) = (e1 / e2, e2 / e3);
    println!("RK4 errors {e1:.3e} {e2:.3e} {e3:.3e}, ratios {r1:.2} {r2:.2}");
    assert!((12.0..20.0).contains(&r1), "ratio {r1} ({e1} / {e2})");
    assert!((12.0..20.0).contains(&r2), "ratio {r2} ({e2} / {e3})");
}
