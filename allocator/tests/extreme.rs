//! Extreme faults on the paper's layout, both modes: a dead propeller (e = 1), two or all four
//! propellers stuck, thrust offsets beyond f_max (df = +30 N and -30 N with f_max = 20 N).
//!
//! Invariants: every allocation is finite and feasible (f_cmd in [0, f_max], mu_cmd in
//! (-pi, pi], a dead propeller produces no force, a stuck one only along its half-line
//! t (sin mu_s, -cos mu_s), t >= 0); `achieved` is T y; with three or four live, free
//! propellers T has full rank, so whenever qp leaves a residual it is because a thrust limit
//! binds and `saturated` says so; demands that the live propellers can meet are met
//! (expectations derived by hand in each test).

mod common;

use std::f64::consts::PI;

use allocator::{Allocation, Allocator, Health, Mode};
use common::{apply_t, dead, paper_allocator, paper_t, stuck, RP};

const F_MAX: f64 = 20.0;

/// A residual below this (N) counts as meeting the demand: the effort term eps = 1e-4 moves the
/// optimum by about eps |y| / sigma_min(T)^2 ~ 1e-4 * 20 / 1 = 2e-3 N.
const MET: f64 = 1e-2;

fn offset(df: f64) -> Health {
    Health {
        df,
        ..Health::default()
    }
}

/// The extreme health cases: (name, health).
fn cases() -> Vec<(&'static str, Vec<Health>)> {
    let h = Health::default();
    vec![
        ("dead #1", vec![dead(), h, h, h]),
        ("dead #1 and #3", vec![dead(), h, dead(), h]),
        ("stuck #1 #2 at 0", vec![stuck(0.0), stuck(0.0), h, h]),
        ("all stuck at 0", vec![stuck(0.0); 4]),
        (
            "stuck at 0, 0, pi, pi",
            vec![stuck(0.0), stuck(0.0), stuck(PI), stuck(PI)],
        ),
        ("all stuck at pi/2", vec![stuck(PI / 2.0); 4]),
        ("df +30 on #1", vec![offset(30.0), h, h, h]),
        ("df -30 on #2", vec![h, offset(-30.0), h, h]),
        (
            "df +30 and -30 everywhere",
            vec![offset(30.0), offset(-30.0), offset(30.0), offset(-30.0)],
        ),
        (
            "dead, stuck, +30, -30",
            vec![dead(), stuck(PI / 6.0), offset(30.0), offset(-30.0)],
        ),
        ("all dead", vec![dead(); 4]),
    ]
}

/// Demands [Fx Fy Fz Mpsi] from zero to far beyond 4 f_max.
fn demands() -> Vec<[f64; 4]> {
    vec![
        [0.0; 4],
        [5.0, -3.0, -20.0, 2.0],
        [0.0, 0.0, -100.0, 0.0],
        [0.0, 0.0, 100.0, 0.0],
        [60.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 0.0, -300.0],
        [1e6, -1e6, 1e6, 1e6],
    ]
}

/// Feasibility of one allocation for `health`, by the definitions of eq (3), (10), (12).
fn check_feasible(what: &str, a: &Allocation, health: &[Health]) {
    let t = paper_t();
    for (i, h) in health.iter().enumerate() {
        let (f, mu, y) = (a.f_cmd[i], a.mu_cmd[i], a.y[i]);
        assert!(
            f.is_finite() && (0.0..=F_MAX).contains(&f),
            "{what}: f_cmd[{i}] = {f}"
        );
        assert!(
            mu.is_finite() && mu > -PI && mu <= PI,
            "{what}: mu_cmd[{i}] = {mu}"
        );
        assert!(
            y[0].is_finite() && y[1].is_finite(),
            "{what}: y[{i}] = {y:?}"
        );
        // Actual thrust (1 - e)(f_cmd + df)^+ (eq 10, 12), never more than the capacity.
        let actual = ((1.0 - h.e) * (f + h.df)).max(0.0);
        let norm = y[0].hypot(y[1]);
        assert!(
            (norm - actual).abs() <= 1e-9 * F_MAX.max(actual),
            "{what}: |y[{i}]| = {norm}, thrust {actual}"
        );
        if h.e == 1.0 {
            assert_eq!(norm, 0.0, "{what}: dead propeller {i} produces {y:?}");
        }
        if let Some(ms) = h.stuck {
            // On the half-line t (sin ms, -cos ms), t >= 0, and commanded where it is stuck.
            let (d0, d1) = (ms.sin(), -ms.cos());
            let cross = y[0] * d1 - y[1] * d0;
            let along = y[0] * d0 + y[1] * d1;
            assert!(
                cross.abs() <= 1e-9 * F_MAX.max(norm),
                "{what}: stuck {i} off its line: {y:?}"
            );
            assert!(along >= -1e-12, "{what}: stuck {i} pushes backwards: {y:?}");
            assert_eq!(
                mu,
                allocator::wrap_angle(ms),
                "{what}: stuck {i} commanded to {mu}"
            );
        }
    }
    let ty = apply_t(&t, &a.y);
    for (j, (got, want)) in a.achieved.iter().zip(&ty).enumerate() {
        assert!(
            (got - want).abs() <= 1e-9 * want.abs().max(1.0),
            "{what}: achieved[{j}] = {got}, T y = {want}"
        );
    }
    assert!(a.error.is_finite(), "{what}: error {}", a.error);
}

#[test]
fn every_extreme_case_gives_feasible_commands_in_both_modes() {
    for (name, health) in cases() {
        for mode in [Mode::Pinv, Mode::Qp] {
            // One allocator per case and mode, fed the demands in turn (its memory carries over,
            // as in a run).
            let mut alloc = paper_allocator();
            for demand in demands() {
                let what = format!("{name}, {mode:?}, demand {demand:?}");
                let a = alloc
                    .allocate(mode, &demand, &health)
                    .unwrap_or_else(|e| panic!("{what}: {e}"));
                check_feasible(&what, &a, &health);
                let any_stuck = health.iter().any(|h| h.stuck.is_some());
                let live = health.iter().filter(|h| h.e < 1.0 && h.df > -F_MAX).count();
                if mode == Mode::Qp && !any_stuck && live >= 3 && a.error > MET {
                    // Three or four free live propellers: their horizontal columns of T (eq 4),
                    // e.g. (s, s, -Rp), (-s, s, -Rp), (-s, -s, -Rp) in (Fx, Fy, Mpsi), are
                    // independent and the vertical ones give Fz, so T restricted to them has
                    // rank 4 and any residual comes from a binding cone. (Two live ones on a
                    // diagonal couple Fx and Fy: rank 3, a residual without saturation.)
                    assert!(a.saturated, "{what}: error {} but not saturated", a.error);
                }
            }
        }
    }
}

fn qp(demand: &[f64; 4], health: &[Health]) -> Allocation {
    let mut alloc: Allocator = paper_allocator();
    let a = alloc.allocate(Mode::Qp, demand, health).unwrap();
    check_feasible("qp", &a, health);
    a
}

#[test]
fn three_live_propellers_meet_a_feasible_demand() {
    // Dead #1 (e = 1) or #2 with df = -30 N (capacity (1 - 0)(20 - 30)^+ = 0): the three others
    // have 3 x 2 = 6 force components for 4 axes. Demand: lift 30 N (Fz = -30) plus Fx = 2 N,
    // Mpsi = 1 N m: about 10 N per live propeller, inside their 20 N disks.
    let demand = [2.0, 0.0, -30.0, 1.0];
    let h = Health::default();
    for health in [vec![dead(), h, h, h], vec![h, offset(-30.0), h, h]] {
        let a = qp(&demand, &health);
        assert!(a.error < MET, "error {}", a.error);
        assert!(!a.saturated);
        let dead_one = if health[0].e == 1.0 { 0 } else { 1 };
        assert_eq!(a.y[dead_one], [0.0, 0.0]);
    }
}

#[test]
fn three_live_propellers_saturate_on_a_lift_beyond_three_f_max() {
    // Lift 70 N with one propeller dead: at most 3 f_max = 60 N of lift, so the Fz residual is
    // at least 10 N; the best is all three vertical at f_max: error exactly 10 N.
    let h = Health::default();
    let a = qp(&[0.0, 0.0, -70.0, 0.0], &[dead(), h, h, h]);
    assert!(a.saturated);
    assert!((a.error - 10.0).abs() < MET, "error {}", a.error);
    for i in 1..4 {
        assert!(
            (a.f_cmd[i] - F_MAX).abs() < 1e-6,
            "f_cmd[{i}] = {}",
            a.f_cmd[i]
        );
    }
}

#[test]
fn all_stuck_vertical_realise_only_the_lift() {
    // All stuck at mu = 0: each force is (0, -t), t >= 0, so T y = (0, 0, -sum t, 0): only an
    // upward Fz is reachable. Demand (5, -3, -40, 2): the best is sum t = 40 with residual
    // sqrt(5^2 + 3^2 + 2^2) = sqrt(38) on the other axes; not a thrust limit (10 N each).
    let a = qp(&[5.0, -3.0, -40.0, 2.0], &[stuck(0.0); 4]);
    assert!((a.achieved[2] + 40.0).abs() < MET, "Fz {}", a.achieved[2]);
    for j in [0, 1, 3] {
        assert!(a.achieved[j].abs() < 1e-9, "axis {j}: {}", a.achieved[j]);
    }
    assert!((a.error - 38f64.sqrt()).abs() < MET, "error {}", a.error);
    // A downward demand cannot be produced at all: every thrust command 0, residual |Fz| = 10.
    let a = qp(&[0.0, 0.0, 10.0, 0.0], &[stuck(0.0); 4]);
    assert!(a.f_cmd.iter().all(|&f| f < 1e-6), "{:?}", a.f_cmd);
    assert!((a.error - 10.0).abs() < MET, "error {}", a.error);
}

#[test]
fn two_stuck_vertical_leave_fx_and_mpsi_coupled() {
    // #1, #2 stuck at mu = 0 (vertical), #3, #4 free. The horizontal components of #3, #4 enter
    // T (eq 4) as Fx = -s (h3 + h4), Fy = s (h3 - h4), Mpsi = -Rp (h3 + h4), s = 1/sqrt 2, so
    // reachable demands have Mpsi = sqrt(2) Rp Fx. Fx = -1, Fy = 0.5, Mpsi = -sqrt(2) Rp with
    // lift 20 N is reachable (h3 = 0.75 sqrt 2, h4 = 0.25 sqrt 2): residual ~0.
    let h = Health::default();
    let health = vec![stuck(0.0), stuck(0.0), h, h];
    let reachable = [-1.0, 0.5, -20.0, -2f64.sqrt() * RP];
    let a = qp(&reachable, &health);
    assert!(a.error < MET, "error {}", a.error);
    // Fx = 1 with Mpsi = 0 is not: projecting (Fx, Mpsi) = (1, 0) on the line spanned by
    // (1, sqrt(2) Rp) leaves the residual |(1, 0) x (1, k)| / |(1, k)| = k / sqrt(1 + k^2) with
    // k = sqrt(2) Rp (the effort term aside).
    let k = 2f64.sqrt() * RP;
    let a = qp(&[1.0, 0.0, -20.0, 0.0], &health);
    assert!(
        (a.error - k / (1.0 + k * k).sqrt()).abs() < MET,
        "error {}",
        a.error
    );
}

#[test]
fn thrust_offsets_beyond_f_max_are_handled_at_both_ends() {
    let h = Health::default();
    // df = +30 N on #1: it produces at least 30 N whatever the command (eq 10 with f_cmd >= 0),
    // so its command is 0 and it pushes 30 N. Pinv ignores that (the paper's allocation): a
    // zero demand leaves the 30 N unbalanced, and the clipping is reported.
    let mut alloc = paper_allocator();
    let a = alloc
        .allocate(Mode::Pinv, &[0.0; 4], &[offset(30.0), h, h, h])
        .unwrap();
    assert_eq!(a.f_cmd[0], 0.0);
    assert!(
        (a.y[0][0].hypot(a.y[0][1]) - 30.0).abs() < 1e-9,
        "{:?}",
        a.y[0]
    );
    assert!(a.saturated);
    assert!(a.error > 1.0, "error {}", a.error);
    // Qp knows the floor: #1 stays on its cut d . y_1 >= 30 with d = (0, -1) (its previous
    // angle 0, after `new`), so it pushes (0, -30) (upwards, Fz = -30 N), and the three others
    // balance it with V = +10 N each (angle pi). With the effort term the residual is
    // minimise (3 v - 30)^2 + eps 3 v^2: v = 30 / (3 + eps), Fz = -30 eps / (3 + eps) = 1e-3 N.
    let mut alloc = paper_allocator();
    let a = alloc
        .allocate(Mode::Qp, &[0.0; 4], &[offset(30.0), h, h, h])
        .unwrap();
    let eps = allocator::DEFAULT_EFFORT;
    assert_eq!(a.f_cmd[0], 0.0);
    assert!(
        a.y[0][0].abs() < 1e-9 && (a.y[0][1] + 30.0).abs() < 1e-9,
        "{:?}",
        a.y[0]
    );
    for j in 1..4 {
        assert!(
            (a.f_cmd[j] - 30.0 / (3.0 + eps)).abs() < 1e-6,
            "{j}: {}",
            a.f_cmd[j]
        );
        assert!(
            (a.mu_cmd[j].abs() - PI).abs() < 1e-6,
            "{j}: {}",
            a.mu_cmd[j]
        );
    }
    assert!(
        (a.error - 30.0 * eps / (3.0 + eps)).abs() < 1e-9,
        "error {}",
        a.error
    );
    assert!(a.saturated, "the floor binds");
    // df = -30 N on #2: capacity (20 - 30)^+ = 0, it is dead (no force), whatever the demand.
    for mode in [Mode::Pinv, Mode::Qp] {
        let a = alloc
            .allocate(mode, &[3.0, 3.0, -30.0, 0.0], &[h, offset(-30.0), h, h])
            .unwrap();
        assert_eq!(a.y[1], [0.0, 0.0], "{mode:?}");
        assert_eq!(a.f_cmd[1], 0.0, "{mode:?}");
    }
}
