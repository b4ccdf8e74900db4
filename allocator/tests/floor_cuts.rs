//! `Qp` with positive thrust offsets: a propeller whose actual thrust cannot go below
//! `floor = (1 - e) df` keeps its force on the side of the direction it pointed at the previous
//! call, `d . y >= floor` (its floor cut). Checked: the cut holds exactly, so the force never
//! reverses from one call to the next; the answer is the optimum over disk-and-cut sets
//! (against the independent projected-gradient solver, with the cut projection written in
//! tests/common); the reported force is what the commands produce.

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
