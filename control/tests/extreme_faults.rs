//! The closed loop (`control::ClosedLoop`) under extreme faults: a dead propeller (e = 1), two
//! or all four propellers stuck, thrust offsets beyond f_max (df = +30 N and -30 N), for both
//! allocators and every compensation.
//!
//! Invariants: after every step the state, the command and every controller output are finite,
//! the commands are within [0, f_max] x (-pi, pi] and, when the allocator is told of them,
//! stuck propellers are commanded where they are stuck; with the propellers stuck vertically (two at mu = 0, two at mu = pi, so that
//! T S_f is singular for the whole run) only Fz is controllable: x, y and yaw stay where they
//! started while z converges; with one propeller dead the three others still reach a target
//! whose demand they can meet.

use std::f64::consts::PI;

use control::{ClosedLoop, Compensation, ControllerSettings, Mode};
use plant::{Faults, Params, PropellerFault, State};

const DT: f64 = 0.01;
const F_MAX: f64 = 20.0;

fn closed_loop(mode: Mode, compensation: Compensation) -> ClosedLoop {
    let settings = ControllerSettings {
        allocator: mode,
        compensation,
        ..ControllerSettings::default()
    };
    ClosedLoop::new(Params::default(), State::default(), settings).unwrap()
}

fn healthy() -> PropellerFault {
    PropellerFault::default()
}

/// A dead propeller: efficiency loss 1.
fn dead() -> PropellerFault {
    PropellerFault::efficiency_loss(1.0)
}

/// A servo stuck at `mu`, rad.
fn stuck(mu: f64) -> PropellerFault {
    PropellerFault::angle_stuck(mu)
}

/// A thrust offset `df`, N.
fn offset(df: f64) -> PropellerFault {
    PropellerFault::thrust_offset(df)
}

/// Every number of the loop is finite and the command feasible.
/// With `Compensation::Actuator` the allocator is told the stuck angles and commands them (the
/// other compensations allocate fault-free, eq 24, and the stuck servo ignores its command).
fn check(what: &str, cl: &ClosedLoop, faults: &Faults) {
    let s = cl.plant().state();
    assert!(
        s.eta.iter().chain(&s.nu).all(|x| x.is_finite()),
        "{what}: state {s:?}"
    );
    let c = cl.command();
    for (i, fault) in faults.iter().enumerate() {
        assert!(
            (0.0..=F_MAX).contains(&c.f[i]),
            "{what}: f_cmd[{i}] = {}",
            c.f[i]
        );
        assert!(
            c.mu[i] > -PI && c.mu[i] <= PI,
            "{what}: mu_cmd[{i}] = {}",
            c.mu[i]
        );
        let told = cl.controller().settings().compensation == Compensation::Actuator;
        if told && fault.stuck {
            assert_eq!(
                c.mu[i],
                allocator::wrap_angle(fault.mu_stuck),
                "{what}: stuck {i}"
            );
        }
    }
    let o = cl.last_output().expect("a sample");
    let all = o
        .d_hat
        .iter()
        .chain(&o.dmu)
        .chain(&o.D)
        .chain(&o.U)
        .chain(&o.F_des)
        .chain(&o.allocation.achieved);
    for x in all {
        assert!(x.is_finite(), "{what}: controller output {o:?}");
    }
    assert!(o.allocation.error.is_finite(), "{what}");
    if let Some(u) = &o.observer {
        assert!(
            u.sigma_min.is_finite() && u.d.iter().all(|x| x.is_finite()),
            "{what}: {u:?}"
        );
    }
}

fn run(what: &str, cl: &mut ClosedLoop, target: &[f64; 4], faults: &Faults, seconds: f64) {
    let n = (seconds / DT).round() as usize;
    for _ in 0..n {
        cl.advance(target, faults, &[0.0; 3], DT)
            .unwrap_or_else(|e| panic!("{what}: {e}"));
        check(what, cl, faults);
    }
}

#[test]
fn every_allocator_and_compensation_stays_finite_and_feasible_under_extreme_faults() {
    let h = healthy();
    let cases: [(&str, Faults); 5] = [
        ("dead #1", [dead(), h, h, h]),
        ("stuck #1 #2 at 0", [stuck(0.0), stuck(0.0), h, h]),
        ("all stuck at 0", [stuck(0.0); 4]),
        ("df +30 -30", [offset(30.0), offset(-30.0), h, h]),
        (
            "dead, stuck, +30, -30",
            [dead(), stuck(PI / 6.0), offset(30.0), offset(-30.0)],
        ),
    ];
    // 5 s of the paper's target each: the initial demand saturates every propeller (see
    // closed_loop.rs), the hardest part for the allocator; 30 runs x 500 steps in debug.
    for mode in [Mode::Pinv, Mode::Qp] {
        for compensation in [
            Compensation::None,
            Compensation::Force,
            Compensation::Actuator,
        ] {
            for (name, faults) in &cases {
                let what = format!("{name}, {mode:?}, {compensation:?}");
                let mut cl = closed_loop(mode, compensation);
                run(&what, &mut cl, &control::PAPER_TARGET, faults, 5.0);
            }
        }
    }
}

#[test]
fn stuck_vertical_propellers_control_only_the_height() {
    // #1, #2 stuck at mu = 0 push up, #3, #4 stuck at mu = pi push down (eq 3: (f sin mu,
    // -f cos mu)): every force is vertical, so T y = (0, 0, Fz, 0) up to sin(pi) ~ 1e-16, and
    // T S_f (columns the directions of the thrusts) has rank 1 for the whole run. From rest
    // with no wind nothing moves x, y, psi; z follows the PID of eq (22): (M33) zdd = kp e +
    // kd (-zd) per unit mass with kp = 0.05, kd = 1: poles -0.053 and -0.947 (overdamped), so
    // after 100 s the error is about e^(-0.053 * 100) = 0.5 % of the 2 m step.
    let faults: Faults = [stuck(0.0), stuck(0.0), stuck(PI), stuck(PI)];
    let target = [-20.0, -10.0, 2.0, 0.5];
    // The allocator is told the stuck angles (actuator compensation), so it asks nothing of
    // the horizontal axes that the propellers cannot give.
    for mode in [Mode::Pinv, Mode::Qp] {
        let what = format!("vertical, {mode:?}");
        let mut cl = closed_loop(mode, Compensation::Actuator);
        run(&what, &mut cl, &target, &faults, 100.0);
        let eta = cl.plant().state().eta;
        for j in [0, 1, 3] {
            assert!(eta[j].abs() < 1e-6, "{what}: eta[{j}] = {}", eta[j]);
        }
        assert!((eta[2] - 2.0).abs() < 0.05, "{what}: z = {}", eta[2]);
        let o = cl.last_output().unwrap();
        // The observer runs at the singularity: sigma_min ~ 0, the estimate stays frozen at 0.
        let sigma = o.observer.as_ref().map_or(0.0, |u| u.sigma_min);
        assert!(sigma < 1e-6, "{what}: sigma_min {sigma}");
        assert!(
            o.d_hat.iter().all(|d| d.abs() < 1e-9),
            "{what}: {:?}",
            o.d_hat
        );
    }
}

#[test]
fn three_propellers_reach_a_target_they_can_reach() {
    // #1 dead and known (e = 1). Target 2 m north-east-down and a small yaw: the peak PID
    // demand M kp e is about 82.8 * 0.1 * 2 = 17 N per horizontal axis and 111 * 0.05 * 2 =
    // 11 N vertically, within the 3 x 20 N left, so the three live propellers realise it
    // without clipping and the loop converges like the healthy one (slowest pole -0.053 1/s of
    // z: after 120 s, e^(-6.4) of 2 m ~ 3 mm; x, y have kp = 0.1, kd = 1: poles -0.11, -0.89).
    let h = healthy();
    let faults: Faults = [dead(), h, h, h];
    let target = [2.0, 2.0, 2.0, 0.2];
    // Force compensation allocates fault-free and corrects through D (eq 21, 24); actuator
    // compensation tells the allocator, which then commands the dead propeller nothing.
    for compensation in [Compensation::Force, Compensation::Actuator] {
        let what = format!("dead #1, qp, {compensation:?}");
        let mut cl = closed_loop(Mode::Qp, compensation);
        run(&what, &mut cl, &target, &faults, 120.0);
        let eta = cl.plant().state().eta;
        for j in 0..4 {
            assert!(
                (eta[j] - target[j]).abs() < 0.05,
                "{what}: eta[{j}] = {}",
                eta[j]
            );
        }
        if compensation == Compensation::Actuator {
            assert_eq!(cl.command().f[0], 0.0, "{what}");
        }
    }
}
