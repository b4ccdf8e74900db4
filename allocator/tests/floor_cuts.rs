//! `Qp` with positive thrust offsets: a propeller whose actual thrust cannot go below
//! `floor = (1 - e) df` keeps its force on the side of the direction it pointed at the previous
//! call, `d . y >= floor` (its floor cut). Checked: the cut holds exactly, so the force never
//! reverses from one call to the next; the answer is the optimum over disk-and-cut sets
//! (against the independent projected-gradient solver, with the cut projection written in
//! tests/common); the reported force is what the commands produce. A stuck propeller with a
//! positive offset cannot go below its floor either: its force lies on its half-line from
//! the floor outward.

mod common;

use allocator::{AllocStatus, Allocator, Health, Mode, DEFAULT_EFFORT};
use common::*;

const F_MAX: f64 = 20.0;

/// The cut of each propeller with a positive floor, from the allocator's memory: the direction
/// of its previous angle command plus its angle offset.
fn cuts(a: &Allocator, h: &[Health]) -> Vec<Option<([f64; 2], f64)>> {
    let mu_prev = a.memory().mu_prev;
    h.iter()
        .zip(mu_prev)
        .map(|(h, mu)| {
            let floor = (1.0 - h.e) * h.df;
            (h.stuck.is_none() && floor > 0.0).then(|| {
                let a = mu + h.dmu;
                ([a.sin(), -a.cos()], floor)
            })
        })
        .collect()
}

fn offsets() -> Vec<Health> {
    let mut h = healthy();
    h[0].df = 3.0;
    h[1].df = 1.5;
    h[1].e = 0.2;
    h[2].df = -2.0;
    h[3].df = 2.0;
    h[3].dmu = 0.15;
    h
}

#[test]
fn floored_propellers_do_not_reverse_and_the_rest_take_over() {
    // All four lift (Fz = -40), then the demand turns to pushing down (Fz = +30). #1, #2, #4
    // cannot reverse within one call: they stay on their cuts, at least their floors upward,
    // and #3 (no floor) pushes down as hard as it can. The cut holds exactly.
    let h = offsets();
    for mut a in both_paths() {
        a.allocate(Mode::Qp, &[0.0, 0.0, -40.0, 0.0], &h).unwrap();
        let c = cuts(&a, &h);
        let r = a.allocate(Mode::Qp, &[0.0, 0.0, 30.0, 0.0], &h).unwrap();
        assert!(
            matches!(r.status, AllocStatus::Exact | AllocStatus::Solved),
            "{:?}",
            r.status
        );
        for (i, cut) in c.iter().enumerate() {
            if let Some((d, floor)) = cut {
                let along = d[0] * r.y[i][0] + d[1] * r.y[i][1];
                assert!(along >= floor * (1.0 - 1e-12), "{i}: {along} < {floor}");
                // On its floor, pointing up: (near) zero command.
                assert!(r.f_cmd[i] < 0.5, "{i}: f_cmd {}", r.f_cmd[i]);
            }
        }
        // #3 pushes down (V > 0) at its limit (1 - e)(f_max + df) = 18 N.
        assert!((r.y[2][1] - 18.0).abs() < 1e-3, "{:?}", r.y[2]);
        assert!(r.saturated);
    }
}

#[test]
fn optimum_with_floor_cuts_matches_projected_gradient() {
    // FISTA over the disk-and-cut sets. Gap after k iterations <= 2 L |y*|^2 / (k + 1)^2 with
    // L about 36 (see qp_saturated.rs) and |y*|^2 <= 4 (f_max + 3)^2 = 2116: 3.8e-4 at 20000.
    let t = paper_t();
    let w = [1.0; 4];
    let h = offsets();
    let sequences = [
        ([0.0, 0.0, -40.0, 0.0], [0.0, 0.0, 30.0, 0.0]),
        ([0.0, 0.0, -40.0, 0.0], [40.0, -10.0, 0.0, 0.0]),
        ([30.0, 10.0, -70.0, 40.0], [-30.0, -10.0, 10.0, -60.0]),
        ([5.0, 0.0, -10.0, 0.0], [30.0, 10.0, -70.0, 40.0]),
        ([0.1, -0.1, 0.05, 0.2], [-0.1, 0.1, -0.05, -0.2]),
    ];
    for (first, second) in sequences {
        for mut a in both_paths() {
            a.allocate(Mode::Qp, &first, &h).unwrap();
            let sets: Vec<Set> = cuts(&a, &h)
                .into_iter()
                .zip(&h)
                .map(|(cut, h)| {
                    let r = (1.0 - h.e) * (F_MAX + h.df);
                    cut.map_or(Set::Disk(r), |(d, floor)| Set::Cap { r, d, floor })
                })
                .collect();
            let reference = projected_gradient_on(&t, &w, DEFAULT_EFFORT, &second, &sets, 20_000);
            let j_ref = objective(&t, &w, DEFAULT_EFFORT, &second, &reference);
            let r = a.allocate(Mode::Qp, &second, &h).unwrap();
            let j = objective(&t, &w, DEFAULT_EFFORT, &second, &r.y);
            assert_matches_reference(&r, j, j_ref, 3.8e-4, second);
        }
    }
}

#[test]
fn a_floored_force_never_turns_by_a_right_angle_or_more() {
    // Random demands, 300 calls: each floored propeller's actual force stays within the
    // half-plane of its previous direction, so consecutive directions differ by less than
    // 90 degrees (d_prev . y >= floor > 0), and the reported force is the plant's.
    let h = offsets();
    let mut state: u64 = 0x2545_F491_4F6C_DD1D;
    let mut uniform = move || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    for mut a in both_paths() {
        for _ in 0..300 {
            let c = cuts(&a, &h);
            let f = [
                80.0 * uniform(),
                80.0 * uniform(),
                120.0 * uniform(),
                150.0 * uniform(),
            ];
            let r = a.allocate(Mode::Qp, &f, &h).unwrap();
            assert!(
                !matches!(r.status, AllocStatus::Fallback(_)),
                "{:?}",
                r.status
            );
            for (i, cut) in c.iter().enumerate() {
                let Some((d, floor)) = cut else { continue };
                let along = d[0] * r.y[i][0] + d[1] * r.y[i][1];
                assert!(
                    along >= floor * (1.0 - 1e-9),
                    "{f:?} #{i}: {along} < {floor}"
                );
                // The plant model: thrust (1 - e)(f_cmd + df) at mu_cmd + dmu.
                let thrust = (1.0 - h[i].e) * (r.f_cmd[i] + h[i].df);
                let angle = r.mu_cmd[i] + h[i].dmu;
                assert!((r.y[i][0] - thrust * angle.sin()).abs() < 1e-9);
                assert!((r.y[i][1] + thrust * angle.cos()).abs() < 1e-9);
            }
        }
    }
}

#[test]
fn a_stuck_propeller_pushes_at_least_its_floor_and_the_others_cancel_it() {
    // Propeller 3 stuck at mu = pi/2, d = (sin mu, -cos mu) = (1, 0): its force is purely
    // horizontal, f_3H = t >= its floor df = 2 N, which it delivers at zero command. Demand:
    // lift only, F = (0, 0, -20, 0). With f_3H = 2 the rows of T (eq 4) ask of the others
    //   Fx: s (f_1H + f_2H - 2 - f_4H) = 0,  Fy: s (-f_1H + f_2H + 2 - f_4H) = 0,
    //   Mpsi: -Rp (f_1H + f_2H + 2 + f_4H) = 0,
    // so f_1H = 2, f_2H = f_4H = -2, and the lift f_1V + f_2V + f_4V = -20, well inside the
    // cones (|y_i| <= sqrt(4 + 20^2) < 20 N). The demand is attainable: the achieved force
    // equals it to the eps bias (about 1e-3 N, see qp_saturated.rs). An allocator that let
    // the stuck propeller's force go to zero would leave its floor uncancelled: achieved
    // (-1.41, 1.41, -20, -5.62).
    let mut h = healthy();
    h[2] = Health {
        df: 2.0,
        ..stuck(std::f64::consts::FRAC_PI_2)
    };
    let demand = [0.0, 0.0, -20.0, 0.0];
    for mut a in both_paths() {
        let r = a.allocate(Mode::Qp, &demand, &h).unwrap();
        for (j, (&got, want)) in r.achieved.iter().zip(demand).enumerate() {
            assert!(
                (got - want).abs() < 1.1e-3,
                "axis {j}: {got} for {want} ({:?})",
                r.status
            );
        }
        assert!(
            (r.y[2][0] - 2.0).abs() < 1e-9 && r.y[2][1].abs() < 1e-9,
            "{:?}",
            r.y[2]
        );
        assert!(
            r.f_cmd[2] < 1e-9,
            "at its floor: zero command, {}",
            r.f_cmd[2]
        );
        for (i, want) in [(0, 2.0), (1, -2.0), (3, -2.0)] {
            assert!(
                (r.y[i][0] - want).abs() < 1e-3,
                "f_{}H = {}",
                i + 1,
                r.y[i][0]
            );
        }
    }
}

#[test]
fn optimum_with_stuck_floors_matches_projected_gradient() {
    // Two stuck propellers with floors (3 N; 1.5 N at a loss of 0.2, so 1.2 N), a free one
    // with a negative offset and a healthy one: FISTA over the segments from the floors and
    // the disks (tests/common), same gap bound as above (3.8e-4 at 20000 iterations).
    let t = paper_t();
    let w = [1.0; 4];
    let mut h = healthy();
    h[0] = Health {
        df: 3.0,
        ..stuck(0.7)
    };
    h[1] = Health {
        df: 1.5,
        e: 0.2,
        ..stuck(-2.3)
    };
    h[2].df = -2.0;
    let sets: Vec<Set> = h
        .iter()
        .map(|h| {
            let r = (1.0 - h.e) * (F_MAX + h.df);
            let floor = (1.0 - h.e) * h.df.max(0.0);
            h.stuck
                .map_or(Set::Disk(r), |mu| Set::Stuck { floor, r, mu })
        })
        .collect();
    for demand in [
        [0.0, 0.0, -20.0, 0.0],
        [0.0, 0.0, 0.0, -5.0],
        [30.0, 10.0, -70.0, 40.0],
        [-30.0, -10.0, 10.0, -60.0],
        [0.1, -0.1, 0.05, 0.2],
    ] {
        let reference = projected_gradient_on(&t, &w, DEFAULT_EFFORT, &demand, &sets, 20_000);
        let j_ref = objective(&t, &w, DEFAULT_EFFORT, &demand, &reference);
        for mut a in both_paths() {
            let r = a.allocate(Mode::Qp, &demand, &h).unwrap();
            let j = objective(&t, &w, DEFAULT_EFFORT, &demand, &r.y);
            assert_matches_reference(&r, j, j_ref, 3.8e-4, demand);
        }
    }
}
