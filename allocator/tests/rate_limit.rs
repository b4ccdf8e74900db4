//! `Qp` with a tilt-rate limit (`max_turn`, rad per call) and the turn penalty (`turn_weight`).
//! Checked: every free propeller's angle command stays within `max_turn` of the previous one
//! and its force within the sector; the answer is optimal over the sector-and-disk sets
//! (against a block-wise brute-force search); the unconstrained shortcut is unchanged when no
//! sector binds; a hand-derived edge solution; the degenerate rate; refused settings; the turn
//! penalty; exact replay after a restored memory; the solver rebuilt only when the constraint
//! structure changes.

mod common;

use std::f64::consts::{FRAC_PI_2, PI};

use allocator::{
    wrap_angle, AllocError, AllocStatus, Allocation, Allocator, AllocatorMemory, Health, Mode,
    Settings, DEFAULT_EFFORT,
};
use common::*;

const F_MAX: f64 = 20.0;

/// Deterministic uniform numbers in [0, 1) (a 64-bit LCG, top 53 bits).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// Both `Qp` paths (KKT shortcut, Clarabel) with the rate limit `max_turn` and turn weight `w`.
fn limited(max_turn: f64, w: f64) -> [Allocator; 2] {
    [true, false].map(|shortcut| {
        allocator_with(
            Settings::builder(4, 4)
                .max_turn(max_turn)
                .turn_weight(w)
                .shortcut(shortcut)
                .build()
                .unwrap(),
        )
    })
}

/// Set the previous angle commands (previous forces zero: no smoothness term here anyway).
fn set_mu_prev(a: &mut Allocator, mu_prev: &[f64]) {
    a.restore_memory(&AllocatorMemory {
        y_prev: vec![[0.0, 0.0]; mu_prev.len()],
        mu_prev: mu_prev.to_vec(),
    })
    .unwrap();
}

fn turn(r: &Allocation, mu_prev: &[f64], i: usize) -> f64 {
    wrap_angle(r.mu_cmd[i] - mu_prev[i])
}

fn random_health(rng: &mut Rng) -> Vec<Health> {
    (0..4)
        .map(|_| {
            let e = if rng.next() < 0.15 {
                1.0
            } else {
                rng.range(0.0, 0.5)
            };
            let stuck = (rng.next() < 0.15).then(|| rng.range(-PI, PI));
            Health {
                e,
                df: rng.range(-3.0, 3.0),
                dmu: rng.range(-0.2, 0.2),
                stuck,
            }
        })
        .collect()
}

#[test]
fn the_sector_holds_over_random_demands_health_and_previous_angles() {
    let mut rng = Rng(13);
    for case in 0..150 {
        let max_turn = [0.02, 0.1, 0.4, 1.2, 2.5][case % 5];
        let h = random_health(&mut rng);
        for mut a in limited(max_turn, 0.0) {
            let mut mu_prev: Vec<f64> = (0..4).map(|_| rng.range(-PI, PI)).collect();
            set_mu_prev(&mut a, &mu_prev);
            // A few calls in a row: each starts from the previous call's commands.
            for _ in 0..3 {
                let demand: Vec<f64> = (0..4).map(|_| rng.range(-80.0, 80.0)).collect();
                let r = a.allocate(Mode::Qp, &demand, &h).unwrap();
                for (i, hi) in h.iter().enumerate() {
                    let f = r.f_cmd[i];
                    assert!((0.0..=F_MAX).contains(&f), "case {case} {i}: f = {f}");
                    if hi.stuck.is_none() && hi.e < 1.0 {
                        let da = turn(&r, &mu_prev, i);
                        assert!(
                            da.abs() <= max_turn + 1e-9,
                            "case {case} {i}: turn {da} > {max_turn} ({:?})",
                            r.status
                        );
                        assert_eq!(r.turn_limited[i], da.abs() >= max_turn - 1e-9);
                    }
                }
                mu_prev = r.mu_cmd.to_vec();
            }
        }
    }
}

/// The sector set of one propeller: angle within `delta` of `b`, thrust in [0, r].
#[derive(Clone, Copy)]
struct Sector {
    b: f64,
    delta: f64,
    r: f64,
}

fn force(s: &Sector, a: f64, t: f64) -> [f64; 2] {
    let a = s.b + a.clamp(-s.delta, s.delta);
    let t = t.clamp(0.0, s.r);
    [t * a.sin(), -t * a.cos()]
}

/// Block-wise brute force: for each propeller in turn, a grid over its (angle offset, thrust)
/// in the sector with the others fixed, then refinement on finer grids around the best point;
/// repeated until no round improves. Every point it visits is feasible; returns the best
/// objective found.
fn brute_force(demand: &[f64], sectors: &[Sector; 4]) -> f64 {
    let t = paper_t();
    let w = [1.0; 4];
    let obj = |y: &[[f64; 2]]| objective(&t, &w, DEFAULT_EFFORT, demand, y);
    let mut par = [[0.0, 0.0]; 4];
    let forces = |par: &[[f64; 2]; 4]| -> Vec<[f64; 2]> {
        (0..4)
            .map(|i| force(&sectors[i], par[i][0], par[i][1]))
            .collect()
    };
    let mut best = obj(&forces(&par));
    for _round in 0..60 {
        let before = best;
        for i in 0..4 {
            let s = sectors[i];
            let (mut ca, mut ct) = (0.0, s.r / 2.0);
            let (mut ha, mut ht) = (s.delta, s.r / 2.0);
            for _level in 0..8 {
                let steps = 20;
                for ka in 0..=steps {
                    for kt in 0..=steps {
                        let a = (ca - ha + 2.0 * ha * ka as f64 / steps as f64)
                            .clamp(-s.delta, s.delta);
                        let th = (ct - ht + 2.0 * ht * kt as f64 / steps as f64).clamp(0.0, s.r);
                        let mut trial = par;
                        trial[i] = [a, th];
                        let j = obj(&forces(&trial));
                        if j < best {
                            best = j;
                            par = trial;
                        }
                    }
                }
                (ca, ct) = (par[i][0], par[i][1]);
                (ha, ht) = (ha * 0.25, ht * 0.25);
            }
        }
        if before - best <= 1e-12 * best.abs() {
            break;
        }
    }
    best
}

#[test]
fn a_brute_force_search_in_the_sectors_never_beats_the_allocator() {
    let t = paper_t();
    let cases: [([f64; 4], [f64; 4], f64); 3] = [
        // Strong sideways push and yaw from hover angles: every sector binds.
        ([60.0, -20.0, -50.0, 30.0], [0.0; 4], 0.3),
        // Turning yaw with the propellers spread: saturated and rate-limited.
        ([10.0, 40.0, -60.0, -80.0], [0.6, -0.5, 2.0, -2.5], 0.25),
        // A wide sector (half-plane, pi/2 < max_turn < pi) against a reversing demand.
        ([-40.0, 30.0, 70.0, 20.0], [0.2, 0.1, -0.3, 0.0], 2.0),
    ];
    for (demand, mu_prev, max_turn) in cases {
        for mut a in limited(max_turn, 0.0) {
            set_mu_prev(&mut a, &mu_prev);
            let r = a.allocate(Mode::Qp, &demand, &healthy()).unwrap();
            assert!(
                matches!(r.status, AllocStatus::Exact | AllocStatus::Solved),
                "{:?}",
                r.status
            );
            let j = objective(&t, &[1.0; 4], DEFAULT_EFFORT, &demand, &r.y);
            // The sectors bind: without them the optimum is clearly better.
            let mut free = paper_allocator();
            set_mu_prev(&mut free, &mu_prev);
            let y_free = free.allocate(Mode::Qp, &demand, &healthy()).unwrap().y;
            let j_free = objective(&t, &[1.0; 4], DEFAULT_EFFORT, &demand, &y_free);
            assert!(j_free < 0.99 * j, "{demand:?}: {j_free} vs {j}");
            let sectors = mu_prev.map(|b| Sector {
                b,
                delta: max_turn.min(FRAC_PI_2),
                r: F_MAX,
            });
            let j_brute = brute_force(&demand, &sectors);
            assert!(
                j_brute >= j - 1e-7 * j.abs().max(1.0),
                "{demand:?}: brute force {j_brute} beats the allocator's {j}"
            );
            // And the allocator does not beat every feasible point by more either.
            assert!(j >= j_brute - 1e-6 * j_brute, "{demand:?}: {j} < {j_brute}");
        }
    }
}

#[test]
fn without_a_binding_sector_the_shortcut_is_exact_and_unchanged() {
    let demand = [3.0, -2.0, -35.0, 4.0];
    let mut free = paper_allocator();
    let first = free.allocate(Mode::Qp, &demand, &healthy()).unwrap();
    assert_eq!(first.status, AllocStatus::Exact);
    // Previous angles at and near the unconstrained optimum's, within a sector of 0.2 rad.
    for offset in [0.0, 0.1, -0.15] {
        let mu_prev: Vec<f64> = first.mu_cmd.iter().map(|m| m + offset).collect();
        let [mut a, _] = limited(0.2, 0.0);
        set_mu_prev(&mut a, &mu_prev);
        set_mu_prev(&mut free, &mu_prev);
        let r = a.allocate(Mode::Qp, &demand, &healthy()).unwrap();
        let r_free = free.allocate(Mode::Qp, &demand, &healthy()).unwrap();
        assert_eq!(r.status, AllocStatus::Exact);
        assert_eq!(r, r_free, "offset {offset}");
        assert!(r.turn_limited.iter().all(|&l| !l));
    }
}

/// Pure Fx demand from hover (mu_prev = 0, forces pointing (0, -1)). Unconstrained, #1 and #2
/// would point at +pi/2 and #3, #4 at -pi/2; with the sector of half-angle delta they end on
/// its edges, #1, #2 at +delta, #3, #4 at -delta (the problem is symmetric and strictly
/// convex, so all four share the thrust t). Then H = (t sin d)(1, 1, -1, -1), V_i = -t cos d:
/// Fx = 4 s t sin d (s = 1/sqrt 2), Fy = Mpsi = 0, Fz = -4 t cos d, and the objective
/// 1/2 (4 s t sin d - Fx)^2 + 1/2 (4 t cos d)^2 + 2 eps t^2 is least at
/// t = s sin d Fx / (2 sin^2 d + 4 cos^2 d + eps).
#[test]
fn a_sideways_demand_ends_on_the_sector_edges_at_the_derived_thrust() {
    let (fx, delta): (f64, f64) = (30.0, 0.3);
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let (sd, cd) = delta.sin_cos();
    let t = s * sd * fx / (2.0 * sd * sd + 4.0 * cd * cd + DEFAULT_EFFORT);
    for (path, mut a) in limited(delta, 0.0).into_iter().enumerate() {
        let r = a
            .allocate(Mode::Qp, &[fx, 0.0, 0.0, 0.0], &healthy())
            .unwrap();
        let tol = if path == 0 { 1e-9 } else { 1e-6 };
        for i in 0..4 {
            let want = if i < 2 { delta } else { -delta };
            assert!(
                (r.mu_cmd[i] - want).abs() <= tol,
                "path {path} {i}: {}",
                r.mu_cmd[i]
            );
            assert!(
                (r.f_cmd[i] - t).abs() <= tol * t.max(1.0),
                "{i}: {}",
                r.f_cmd[i]
            );
        }
        assert!(!r.saturated, "a sector edge is no thrust limit");
        if path == 0 {
            assert_eq!(r.status, AllocStatus::Exact);
            assert!(r.turn_limited.iter().all(|&l| l));
        }
    }
}

#[test]
fn a_degenerate_rate_holds_every_free_angle_and_stays_finite() {
    let mu_prev = [0.3, -0.2, 1.0, 2.5];
    let mut h = healthy();
    h[1].dmu = 0.1;
    h[2].e = 0.4;
    h[3].df = 2.0;
    for max_turn in [1e-12, f64::MIN_POSITIVE] {
        for mut a in limited(max_turn, 0.0) {
            for demand in [[20.0, -10.0, -50.0, 30.0], [0.0; 4], [0.0, 0.0, 60.0, 0.0]] {
                set_mu_prev(&mut a, &mu_prev);
                let r = a.allocate(Mode::Qp, &demand, &h).unwrap();
                assert!(r.y.iter().flatten().all(|v| v.is_finite()));
                assert!(r.f_cmd.iter().all(|f| (0.0..=F_MAX).contains(f)));
                assert_eq!(r.mu_cmd[..], mu_prev, "{demand:?}");
                assert!(r.turn_limited.iter().all(|&l| l));
                // The same problem as four propellers stuck at their previous actual angles.
                let stuck_h: Vec<Health> = h
                    .iter()
                    .zip(mu_prev)
                    .map(|(h, m)| Health {
                        stuck: Some(m + h.dmu),
                        ..*h
                    })
                    .collect();
                let r_stuck = paper_allocator()
                    .allocate(Mode::Qp, &demand, &stuck_h)
                    .unwrap();
                for i in 0..4 {
                    for k in 0..2 {
                        assert!((r.y[i][k] - r_stuck.y[i][k]).abs() <= 1e-6, "{i}");
                    }
                }
            }
        }
    }
}

#[test]
fn bad_rate_settings_are_refused_with_a_sentence() {
    let b = || Settings::builder(4, 4);
    for v in [f64::NAN, 0.0, -0.1, f64::NEG_INFINITY] {
        let e = b().max_turn(v).build().unwrap_err();
        assert!(matches!(e, AllocError::MaxTurn(x) if x.to_bits() == v.to_bits()));
        let msg = e.to_string();
        assert!(
            msg.starts_with(&format!("max_turn = {v} rad:")) && msg.contains("must be > 0"),
            "{msg}"
        );
    }
    assert_eq!(
        b().max_turn(f64::INFINITY).build().unwrap().max_turn(),
        f64::INFINITY
    );
    assert_eq!(b().max_turn(0.05).build().unwrap().max_turn(), 0.05);
    for v in [f64::NAN, -1.0, f64::INFINITY] {
        let e = b().turn_weight(v).build().unwrap_err();
        assert!(matches!(e, AllocError::TurnWeight(x) if x.to_bits() == v.to_bits()));
        let msg = e.to_string();
        assert!(
            msg.starts_with(&format!("turn_weight = {v}:")) && msg.contains("finite and >= 0"),
            "{msg}"
        );
    }
    let s = b().build().unwrap();
    assert_eq!((s.max_turn(), s.turn_weight()), (f64::INFINITY, 0.0));
    assert_eq!(b().turn_weight(2.5).build().unwrap().turn_weight(), 2.5);
}

/// A sideways push with lift from hover angles: by symmetry (#1, #2 mirror #3, #4, and the
/// problem is strictly convex) every propeller tilts by the same amount, so the penalty on the
/// perpendicular force component cannot move load to a propeller that turns further at low
/// thrust; it must reduce every tilt. (On unsymmetric cases it can: it penalises `t sin da`,
/// not `da`, and that product is what it reduces.)
#[test]
fn the_turn_penalty_reduces_the_angle_change() {
    let demand = [30.0, 0.0, -40.0, 0.0];
    let run = |w: f64, shortcut: bool| {
        let mut a = allocator_with(
            Settings::builder(4, 4)
                .turn_weight(w)
                .shortcut(shortcut)
                .build()
                .unwrap(),
        );
        a.allocate(Mode::Qp, &demand, &healthy()).unwrap()
    };
    let free = run(0.0, true);
    let perpendicular =
        |r: &Allocation| -> f64 { (0..4).map(|i| (r.f_cmd[i] * r.mu_cmd[i].sin()).abs()).sum() };
    for w in [0.5, 5.0] {
        let r = run(w, true);
        for i in 0..4 {
            assert!(
                free.mu_cmd[i].abs() > 0.2,
                "the case must turn: {}",
                free.mu_cmd[i]
            );
            assert!(
                r.mu_cmd[i].abs() < free.mu_cmd[i].abs(),
                "w {w} {i}: {} vs {}",
                r.mu_cmd[i],
                free.mu_cmd[i]
            );
        }
        assert!(perpendicular(&r) < perpendicular(&free));
        let r_clarabel = run(w, false);
        for i in 0..4 {
            for k in 0..2 {
                assert!((r.y[i][k] - r_clarabel.y[i][k]).abs() <= 1e-6, "{i}");
            }
        }
    }
    // A larger weight turns less still.
    assert!(run(5.0, true).mu_cmd[0].abs() < run(0.5, true).mu_cmd[0].abs());
    // Weight 0 is bit-identical to the default settings.
    let plain = paper_allocator()
        .allocate(Mode::Qp, &demand, &healthy())
        .unwrap();
    assert_eq!(plain, free);
}

#[test]
fn the_turn_penalty_follows_each_calls_previous_angles() {
    // The Hessian depends on mu_prev: a reused allocator must match a fresh one at every call.
    let h = healthy();
    for shortcut in [true, false] {
        let settings = || {
            Settings::builder(4, 4)
                .turn_weight(2.0)
                .max_turn(0.3)
                .shortcut(shortcut)
                .build()
                .unwrap()
        };
        let mut reused = allocator_with(settings());
        for k in 0..6 {
            let phase = 0.7 * k as f64;
            let demand = [40.0 * phase.cos(), 40.0 * phase.sin(), -50.0, 20.0];
            let memory = reused.memory();
            let r = reused.allocate(Mode::Qp, &demand, &h).unwrap();
            let mut fresh = allocator_with(settings());
            fresh.restore_memory(&memory).unwrap();
            let r_fresh = fresh.allocate(Mode::Qp, &demand, &h).unwrap();
            for i in 0..4 {
                for c in 0..2 {
                    assert!((r.y[i][c] - r_fresh.y[i][c]).abs() <= 1e-9, "call {k} {i}");
                }
            }
        }
    }
}

#[test]
fn a_restored_memory_replays_exactly() {
    let mut h = healthy();
    h[2].df = 2.0;
    h[0].e = 0.3;
    for mut a in limited(0.15, 0.5) {
        let demand = |k: usize| {
            let p = 0.9 * k as f64;
            [
                50.0 * p.cos(),
                50.0 * p.sin(),
                -45.0,
                30.0 * (0.5 * p).sin(),
            ]
        };
        for k in 0..4 {
            a.allocate(Mode::Qp, &demand(k), &h).unwrap();
        }
        let memory = a.memory();
        let ahead: Vec<Allocation> = (4..8)
            .map(|k| a.allocate(Mode::Qp, &demand(k), &h).unwrap())
            .collect();
        let mut b = a.clone();
        b.restore_memory(&memory).unwrap();
        a.restore_memory(&memory).unwrap();
        for (k, want) in (4..8).zip(&ahead) {
            assert_eq!(&a.allocate(Mode::Qp, &demand(k), &h).unwrap(), want);
            assert_eq!(&b.allocate(Mode::Qp, &demand(k), &h).unwrap(), want);
        }
    }
}

#[test]
fn pinv_ignores_the_rate_limit() {
    let demand = [40.0, -30.0, 20.0, 10.0];
    let [mut a, _] = limited(0.05, 1.0);
    let r = a.allocate(Mode::Pinv, &demand, &healthy()).unwrap();
    let r_plain = paper_allocator()
        .allocate(Mode::Pinv, &demand, &healthy())
        .unwrap();
    assert_eq!(r, r_plain);
    assert!(r.mu_cmd.iter().any(|m| m.abs() > 0.05));
    assert!(r.turn_limited.iter().all(|&l| !l));
}

#[test]
fn the_solver_is_rebuilt_only_when_the_sector_structure_changes() {
    let [_, mut a] = limited(0.2, 0.0);
    let h = healthy();
    for k in 0..8 {
        let p = 0.5 * k as f64;
        a.allocate(Mode::Qp, &[60.0 * p.cos(), 60.0 * p.sin(), -40.0, 0.0], &h)
            .unwrap();
    }
    // The sectors turn every call (new values, same rows): one build.
    assert_eq!(a.solver_builds(), 1);
    // A floor cut on #1 adds a row: rebuilt once, then reused again.
    let mut floored = h.clone();
    floored[0].df = 2.0;
    for _ in 0..3 {
        a.allocate(Mode::Qp, &[30.0, 0.0, -40.0, 0.0], &floored)
            .unwrap();
    }
    assert_eq!(a.solver_builds(), 2);
    // A stuck #2 drops its sector rows for the stuck rows: rebuilt.
    floored[1].stuck = Some(0.1);
    a.allocate(Mode::Qp, &[30.0, 0.0, -40.0, 0.0], &floored)
        .unwrap();
    assert_eq!(a.solver_builds(), 3);
}
