//! The margin of a demand F is the largest s >= 0 such that s F is a force the propellers can
//! actually produce, each through the plant's health model (thrust `(1 - e) max(f + df, 0)`
//! for a command f in [0, f_max], at its commanded angle or stuck): so no sampled command may
//! ever beat it, a dense search must come close to it, and on the paper's aerostat it matches
//! the values derived by hand from T (eq 4). Bad input is an error naming the field, and every
//! answer is finite.

mod common;

use std::f64::consts::{FRAC_1_SQRT_2, PI};

use allocator::{
    AllocError, Attainable, Health, Margin, MarginStatus, Settings, MARGIN_TOLERANCE, MAX_MARGIN,
};
use common::{
    assert_refuses_bad_demand, assert_refuses_bad_effectiveness, assert_refuses_bad_health, dead,
    paper_t, stuck, RP,
};

/// f_max of the paper, N.
const F_MAX: f64 = 20.0;

fn paper() -> Attainable {
    Attainable::new(&paper_t(), &Settings::builder(4, 4).build().unwrap()).unwrap()
}

fn margin(a: &mut Attainable, d: [f64; 4], h: &[Health]) -> Margin {
    a.margin(&d, h).unwrap()
}

/// Tolerance on a force, N: the certified accuracy (1e-6 max f_max) with a factor 10.
const TOL: f64 = 10.0 * MARGIN_TOLERANCE * F_MAX;

fn assert_force(m: &Margin, want: f64) {
    assert_eq!(m.status, MarginStatus::Exact, "{m:?}");
    assert!(
        (m.force - want).abs() <= TOL,
        "force {} != {want} ({m:?})",
        m.force
    );
    assert!(m.upper >= m.margin);
}

/// The actual force of one propeller for a command (f, mu), by the plant's health model.
fn actual(h: &Health, f: f64, mu: f64) -> [f64; 2] {
    let a = (1.0 - h.e) * (f + h.df).max(0.0);
    let ang = h.stuck.unwrap_or(mu + h.dmu);
    [a * ang.sin(), -a * ang.cos()]
}

/// T y for the paper's T.
fn apply(y: &[[f64; 2]]) -> [f64; 4] {
    let t = paper_t();
    let v = common::apply_t(&t, y);
    [v[0], v[1], v[2], v[3]]
}

/// Forces reached exactly on the demand line: the propellers other than the pair `(c, d)`
/// (both free) give the fixed force `other`; on the paper's T the pair's horizontal thrusts
/// and the scale t are fixed by the Fx, Fy, Mpsi rows (three equations, three unknowns), and
/// the Fz row leaves one free parameter, the split v of their vertical forces
/// (`v_c + v_d = t u_z - other_z`). Each free propeller reaches `(h, v)` iff
/// `l^2 <= h^2 + v^2 <= r^2` (l its floor, r its capacity), so the feasible v form unions of
/// intervals, intersected exactly here. Returns t if some split is feasible and t >= 0.
fn on_line(u: [f64; 4], other: [f64; 4], pair: [(usize, Health); 2]) -> Option<f64> {
    let (hc, hd, s) = line_solution(u, other, [pair[0].0, pair[1].0])?;
    if s < 0.0 {
        return None;
    }
    let w = s * u[2] - other[2];
    let range = |h: &Health, hh: f64| -> Option<(f64, f64)> {
        let r = ((1.0 - h.e) * (F_MAX + h.df)).max(0.0);
        let l = (1.0 - h.e) * h.df.max(0.0);
        let hi2 = r * r - hh * hh;
        if hi2 < 0.0 {
            return None;
        }
        Some(((l * l - hh * hh).max(0.0).sqrt(), hi2.sqrt()))
    };
    let (a1, b1) = range(&pair[0].1, hc)?;
    let (a2, b2) = range(&pair[1].1, hd)?;
    // v_c in [a1, b1] or [-b1, -a1]; v_d = w - v_c in [a2, b2] or [-b2, -a2].
    let first = [(a1, b1), (-b1, -a1)];
    let second = [(w - b2, w - a2), (w + a2, w + b2)];
    let meets = first
        .iter()
        .any(|p| second.iter().any(|q| p.0.max(q.0) <= p.1.min(q.1) + 1e-12));
    meets.then_some(s)
}

/// The pair's horizontal thrusts and the scale from the Fx, Fy, Mpsi rows (see `on_line`),
/// by Cramer's rule; `None` if the 3 x 3 system is singular. Linear in `other`.
fn line_solution(u: [f64; 4], other: [f64; 4], pair: [usize; 2]) -> Option<(f64, f64, f64)> {
    let t = paper_t();
    let (c, d) = (pair[0], pair[1]);
    // Columns H_c, H_d, -u over the rows Fx, Fy, Mpsi.
    let rows = [0, 1, 3];
    let m: Vec<[f64; 3]> = rows.iter().map(|&r| [t[r][c], t[r][d], -u[r]]).collect();
    let rhs: Vec<f64> = rows.iter().map(|&r| -other[r]).collect();
    let det = |a: &[[f64; 3]]| {
        a[0][0] * (a[1][1] * a[2][2] - a[1][2] * a[2][1])
            - a[0][1] * (a[1][0] * a[2][2] - a[1][2] * a[2][0])
            + a[0][2] * (a[1][0] * a[2][1] - a[1][1] * a[2][0])
    };
    let d0 = det(&m);
    if d0.abs() < 1e-9 {
        return None;
    }
    let solve = |k: usize| {
        let mut a = m.clone();
        for r in 0..3 {
            a[r][k] = rhs[r];
        }
        det(&a) / d0
    };
    Some((solve(0), solve(1), solve(2)))
}

/// xorshift64*: a seeded uniform in [0, 1).
struct Rng(u64);
impl Rng {
    fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
}

fn unit4(v: [f64; 4]) -> [f64; 4] {
    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    v.map(|x| x / n)
}

// ---------------------------------------------------------------------------------------------
// Hand-derived cases on the paper's aerostat.

/// Healthy: pure Fz. V columns are (0, 0, 1, 0) and f_V = -f cos mu (z down, mu = 0 pushes
/// up), so all four propellers pointing down (mu = pi) give Fz = +4 x 20 = 80 N, pointing up
/// Fz = -80 N; nothing else is produced (the horizontal components are 0).
#[test]
fn healthy_vertical_is_four_full_thrusts() {
    let mut a = paper();
    let h = common::healthy();
    assert_force(&margin(&mut a, [0.0, 0.0, 1.0, 0.0], &h), 80.0);
    assert_force(&margin(&mut a, [0.0, 0.0, -1.0, 0.0], &h), 80.0);
    // A demand of 40 N down can be met twice over.
    let m = margin(&mut a, [0.0, 0.0, 40.0, 0.0], &h);
    assert!((m.margin - 2.0).abs() <= TOL / 40.0, "{m:?}");
    // The forces that attain it are the propellers' own, and give T y = 80 (0, 0, 1, 0).
    let ty = apply(&m.forces);
    assert!((ty[2] - 80.0).abs() < 1e-4 && ty[0].abs() < 1e-4 && ty[3].abs() < 1e-4);
}

/// Healthy: Fx at zero yaw moment. With h_i the horizontal forces, Fy = s(-h1 + h2 + h3 - h4)
/// = 0 and Mpsi = -Rp (h1 + h2 + h3 + h4) = 0 give h3 = -h2, h4 = -h1, so
/// Fx = s (h1 + h2 - h3 - h4) = 2 s (h1 + h2) <= 2 s 40 = 40 sqrt(2) = 56.57 N (s = sqrt(2)/2),
/// with the vertical forces 0. By the hull's symmetry the same holds for Fy. Along the
/// diagonal (1, 1)/sqrt(2): the force along it is (h2 - h4) and across it (h1 - h3), zero
/// with h1 + h3 = -(h2 + h4) = 0 forces h1 = h3 = 0, so 40 N.
#[test]
fn healthy_horizontal_at_zero_moment() {
    let mut a = paper();
    let h = common::healthy();
    let fx = 40.0 * 2f64.sqrt();
    assert_force(&margin(&mut a, [1.0, 0.0, 0.0, 0.0], &h), fx);
    assert_force(&margin(&mut a, [0.0, -1.0, 0.0, 0.0], &h), fx);
    let s = FRAC_1_SQRT_2;
    assert_force(&margin(&mut a, [s, s, 0.0, 0.0], &h), 40.0);
}

/// Healthy: pure yaw moment. Every H column has moment -Rp, so h_i = -20 for all four gives
/// Mpsi = 4 x 20 x Rp = 224.8 N m with Fx = Fy = 0 (the H directions cancel in pairs).
#[test]
fn healthy_yaw_moment() {
    let mut a = paper();
    assert_force(
        &margin(&mut a, [0.0, 0.0, 0.0, 1.0], &common::healthy()),
        80.0 * RP,
    );
}

/// Propeller 1 dead. Zero moment and Fy = 0 with h1 = 0 leave h4 = -(h2 + h3) and
/// Fx = s(h2 - h3 - h4) = 2 s h2 and Fy = s(h2 + h3 - h4) = 2 s (h2 + h3): with a = h2 and
/// b = h2 + h3 the set is the hexagon |a|, |b|, |b - a| <= 20, times 2 s = sqrt(2). So pure Fx
/// reaches the vertex (20, 0): 20 sqrt(2) = 28.28 N; along (1, 1)/sqrt(2) the vertex (20, 20):
/// 40 N; pure Fz: three propellers, 60 N.
#[test]
fn one_dead_propeller() {
    let mut a = paper();
    let mut h = common::healthy();
    h[0] = dead();
    assert_force(
        &margin(&mut a, [1.0, 0.0, 0.0, 0.0], &h),
        20.0 * 2f64.sqrt(),
    );
    let s = FRAC_1_SQRT_2;
    assert_force(&margin(&mut a, [s, s, 0.0, 0.0], &h), 40.0);
    assert_force(&margin(&mut a, [0.0, 0.0, 1.0, 0.0], &h), 60.0);
    // The dead propeller gets no force.
    let m = margin(&mut a, [s, s, 0.0, 0.0], &h);
    assert_eq!(m.forces[0], [0.0, 0.0]);
}

/// Propeller 1 stuck. At mu = 0 its force is t (0, -1), t in [0, 20]: it can push up but not
/// down, so Fz down is 60 N and up 80 N. At mu = pi/2 it is t (1, 0), h1 >= 0: the zero-moment
/// solution h4 = -h1, h3 = -h2 (healthy case) gives Fx = 2 s (h1 + h2), so +Fx keeps 56.57 N
/// (h1 = 20) but -Fx needs h1 <= 0, leaving h2 = -20 alone: 28.28 N. A stuck propeller with a
/// thrust offset df = 5 pushes at least 5 N: at mu = 0, Fz down is 60 - 5 = 55 N and up
/// 80 + 5 = 85 N (capacity f_max + df = 25 N).
#[test]
fn one_stuck_propeller() {
    let mut a = paper();
    let mut h = common::healthy();
    h[0] = stuck(0.0);
    assert_force(&margin(&mut a, [0.0, 0.0, 1.0, 0.0], &h), 60.0);
    assert_force(&margin(&mut a, [0.0, 0.0, -1.0, 0.0], &h), 80.0);
    h[0] = stuck(PI / 2.0);
    assert_force(
        &margin(&mut a, [1.0, 0.0, 0.0, 0.0], &h),
        40.0 * 2f64.sqrt(),
    );
    assert_force(
        &margin(&mut a, [-1.0, 0.0, 0.0, 0.0], &h),
        20.0 * 2f64.sqrt(),
    );
    h[0] = Health {
        df: 5.0,
        ..stuck(0.0)
    };
    assert_force(&margin(&mut a, [0.0, 0.0, 1.0, 0.0], &h), 55.0);
    assert_force(&margin(&mut a, [0.0, 0.0, -1.0, 0.0], &h), 85.0);
}

/// Efficiency loss and a negative offset shrink a capacity: (1 - e)(f_max + df) = 0.5 x 16 = 8
/// N for e = 0.5, df = -4, so pure Fz is 60 + 8 = 68 N.
#[test]
fn loss_and_negative_offset_shrink_capacity() {
    let mut a = paper();
    let mut h = common::healthy();
    h[2] = Health {
        e: 0.5,
        df: -4.0,
        ..Health::default()
    };
    assert_force(&margin(&mut a, [0.0, 0.0, 1.0, 0.0], &h), 68.0);
}

/// A demand that needs an axis no live propeller serves: with all four stuck horizontally
/// (mu = pi/2, -pi/2), no vertical force exists, so Fz has margin 0 (zero force is still
/// reachable: all thrusts 0), status exact. With all dead but one stuck propeller whose
/// offset keeps it pushing (df = 2 N, so at least 2 N along (1, 0)), zero force is not
/// reachable and no scale of Fz is either: `Unreachable`.
#[test]
fn unattainable_demands() {
    let mut a = paper();
    let h = [
        stuck(PI / 2.0),
        stuck(-PI / 2.0),
        stuck(PI / 2.0),
        stuck(-PI / 2.0),
    ];
    let m = margin(&mut a, [0.0, 0.0, 5.0, 0.0], &h);
    assert_eq!(m.status, MarginStatus::Exact);
    assert!(m.margin.abs() <= TOL, "{m:?}");
    let h = [
        Health {
            df: 2.0,
            ..stuck(PI / 2.0)
        },
        dead(),
        dead(),
        dead(),
    ];
    for d in [[0.0, 0.0, 5.0, 0.0], [0.0; 4]] {
        let m = margin(&mut a, d, &h);
        assert_eq!(m.status, MarginStatus::Unreachable, "{m:?}");
        assert_eq!((m.margin, m.upper, m.force), (0.0, 0.0, 0.0));
        assert!(m.forces.is_empty());
    }
    // Along its own line, its force (s, -s, 0, -Rp) t for t in [2, 22] is reachable (capacity
    // f_max + df = 22 N): the largest force along that direction is 22 |(s, -s, 0, -Rp)|.
    let dir = [FRAC_1_SQRT_2, -FRAC_1_SQRT_2, 0.0, -RP];
    let norm = (1.0 + RP * RP).sqrt();
    assert_force(&margin(&mut a, dir, &h), 22.0 * norm);
}

/// Zero and extreme demands give finite answers: the zero demand has margin `MAX_MARGIN`
/// (zero force is reachable), a tiny demand is capped there, a huge one has a tiny margin.
#[test]
fn extreme_demands_are_finite() {
    let mut a = paper();
    let h = common::healthy();
    let m = margin(&mut a, [0.0; 4], &h);
    assert_eq!(m.status, MarginStatus::Exact);
    assert_eq!((m.margin, m.upper, m.force), (MAX_MARGIN, MAX_MARGIN, 0.0));
    let m = margin(&mut a, [0.0, 0.0, 1e-300, 0.0], &h);
    assert_eq!(m.margin, MAX_MARGIN);
    assert!((m.force - 80.0).abs() <= TOL);
    let m = margin(&mut a, [0.0, 0.0, 1e300, 0.0], &h);
    assert!((m.margin - 80.0 / 1e300).abs() <= 1e-305, "{m:?}");
    let m = margin(&mut a, [f64::MAX, f64::MAX, 0.0, 0.0], &h);
    assert!(m.margin.is_finite() && m.margin >= 0.0 && m.force.is_finite());
}

/// Every bad input is an error naming the field and the value.
#[test]
fn bad_input_names_the_field() {
    let mut a = paper();
    assert_refuses_bad_demand(|d, h| a.margin(d, h));
    assert_refuses_bad_health(|h| a.margin(&[1.0; 4], h));
    let s = Settings::builder(4, 4).build().unwrap();
    assert_refuses_bad_effectiveness(|t| Attainable::new(t, &s));
}

// ---------------------------------------------------------------------------------------------
// The floor.

/// A layout where the floor can bind: axes (X, Y, Z); propeller A pushes X with its H and Y
/// with its V, propeller B pushes Z with its H and Y with its V (columns [H_A, H_B, V_A, V_B]),
/// both f_max = 20 N; A has a thrust offset df = 12 N (a floor of 12 N), B is healthy.
fn floor_layout() -> (Attainable, [Health; 2]) {
    let t = vec![
        vec![1.0, 0.0, 0.0, 0.0],
        vec![0.0, 0.0, 1.0, 1.0],
        vec![0.0, 1.0, 0.0, 0.0],
    ];
    let s = Settings::builder(3, 2)
        .f_max(&[20.0, 20.0])
        .build()
        .unwrap();
    let h = [
        Health {
            df: 12.0,
            ..Health::default()
        },
        Health::default(),
    ];
    (Attainable::new(&t, &s).unwrap(), h)
}

/// The floor binds, derived by hand on `floor_layout`: a demand along Z at X = Y = 0 needs
/// h_A = 0 and v_A = -v_B; A's floor l = df = 12 N makes |v_A| >= 12, and B (capacity 20 N)
/// keeps h_B <= sqrt(20^2 - 12^2) = 16 N: the margin of Z is 16 N, where the relaxation (no
/// floor) gives 20 N. Along (1, 0, 1)/sqrt(2) A's own thrust h_A = h_B meets its floor, nothing
/// binds: both at 20 N, 20 sqrt(2).
#[test]
fn binding_floor_by_hand() {
    let (mut a, h) = floor_layout();
    let m = a.margin(&[0.0, 0.0, 1.0], &h).unwrap();
    assert_force(&m, 16.0);
    let y = &m.forces;
    assert!(
        y[0][0].hypot(y[0][1]) >= 12.0 - 1e-6,
        "A below its floor: {y:?}"
    );
    let m = a.margin(&[1.0, 0.0, 1.0], &h).unwrap();
    assert_force(&m, 20.0 * 2f64.sqrt());
    // The zero demand: A's 12 N along Y cancelled by B's V: reachable.
    let m = a.margin(&[0.0; 3], &h).unwrap();
    assert_eq!(m.margin, MAX_MARGIN);
    // With B too weak to cancel it (capacity 10 < 12 N), zero force is not reachable.
    let weak = [
        h[0],
        Health {
            df: -10.0,
            ..Health::default()
        },
    ];
    let m = a.margin(&[0.0; 3], &weak).unwrap();
    assert_eq!(m.status, MarginStatus::Unreachable, "{m:?}");
    let m = a.margin(&[0.0, 0.0, 1.0], &weak).unwrap();
    assert_eq!(m.status, MarginStatus::Unreachable, "{m:?}");
}

/// Tracking a binding floor (`floor_layout`, as in `binding_floor_by_hand`). Along
/// u = (sin p, 0, cos p): h_A = s sin p, h_B = s cos p, v_A = -v_B; A needs
/// h_A^2 + v_A^2 >= 144 and B h_B^2 + v_A^2 <= 400, so (while s sin p <= 12) the best is
/// v_A^2 = 144 - h_A^2 and s^2 (cos^2 p - sin^2 p) = 256: s = 16 / sqrt(cos 2p). The first
/// call proves it by branch and bound; the next ones follow A along its floor circle without a
/// solve (`Local`), until the direction has turned by `LOCAL_MAX_TURN` and the search runs
/// again.
#[test]
fn tracking_a_binding_floor() {
    let (mut a, h) = floor_layout();
    let (mut local, mut searches) = (0, 0);
    for k in 0..150 {
        let p = 0.002 * k as f64;
        let m = a.margin(&[p.sin(), 0.0, p.cos()], &h).unwrap();
        let want = 16.0 / (2.0 * p).cos().sqrt();
        assert!(
            (m.force - want).abs() <= TOL,
            "{k}: {} vs {want} ({m:?})",
            m.force
        );
        assert!(m.upper >= m.margin);
        match m.status {
            MarginStatus::Local => {
                assert_eq!(m.solves, 0);
                local += 1;
            }
            MarginStatus::Exact => searches += 1,
            other => panic!("{k}: {other:?}"),
        }
    }
    // 150 steps of 0.002 rad: 0.3 rad, so a new search about every 0.1 rad.
    assert!(local >= 140, "{local} tracked");
    assert!((2..=6).contains(&searches), "{searches} searches");
}

/// Dense search on the aerostat: propeller 1 dead, propeller 2 stuck (its thrust tau the
/// only unknown, gridded in 2001 steps over its range), propellers 3 and 4 free, one of them
/// with a positive offset (a floor), solved exactly on the demand line (`on_line`). The
/// largest t over the grid is a reachable scale, so the margin is at least it; and it is at
/// most the grid's best plus what one grid step can change: the line's scale is linear in the
/// stuck force, `t = k tau` (`line_solution` of tau = 1), and the reachable taus are a union
/// of intervals, so the best is at an interval end within one step `dt` of a grid point:
/// at most `|k| dt` above the grid's best (for intervals at least one step long).
#[test]
fn dense_search_with_a_floor() {
    let mut rng = Rng(0x1234_5678_9ABC_DEF1);
    let mut a = paper();
    let (mut checked, mut searched) = (0, 0);
    for case in 0..80 {
        let mu2 = 2.0 * PI * rng.uniform() - PI;
        let h3 = Health {
            e: 0.3 * rng.uniform(),
            df: 2.0 + 14.0 * rng.uniform(),
            ..Health::default()
        };
        let h4 = Health {
            e: 0.3 * rng.uniform(),
            df: 4.0 * rng.uniform() - 2.0,
            ..Health::default()
        };
        let (h3, h4) = if case % 2 == 0 { (h3, h4) } else { (h4, h3) };
        let health = [dead(), stuck(mu2), h3, h4];
        // The direction of a force these propellers produce for random commands: never empty.
        let y: Vec<[f64; 2]> = health
            .iter()
            .map(|h| actual(h, F_MAX * rng.uniform(), 2.0 * PI * rng.uniform()))
            .collect();
        let u = unit4(apply(&y));
        let steps = 2000;
        let dt = F_MAX / steps as f64;
        let mut best: Option<f64> = None;
        for k in 0..=steps {
            let y2 = actual(&health[1], k as f64 * dt, 0.0);
            let other = apply(&[[0.0; 2], y2, [0.0; 2], [0.0; 2]]);
            if let Some(t) = on_line(u, other, [(2, h3), (3, h4)]) {
                best = Some(best.map_or(t, |b: f64| b.max(t)));
            }
        }
        let m = a.margin(&u, &health).unwrap();
        let Some(best) = best else {
            continue;
        };
        let unit_force = apply(&[[0.0; 2], actual(&health[1], 1.0, 0.0), [0.0; 2], [0.0; 2]]);
        let slope = line_solution(u, unit_force, [2, 3]).map_or(f64::INFINITY, |z| z.2.abs());
        checked += 1;
        if m.solves > 1 {
            searched += 1;
        }
        assert_eq!(m.status, MarginStatus::Exact, "case {case}: {m:?}");
        assert!(
            m.force >= best - TOL,
            "case {case}: {} < grid {best}",
            m.force
        );
        assert!(
            m.force <= best + slope * dt + TOL,
            "case {case}: {} > grid {best} + {slope} dt",
            m.force
        );
    }
    assert!(checked >= 60, "only {checked} cases had a reachable line");
    // The floor made the relaxation inexact in some cases, so the branch and bound ran.
    assert!(
        searched >= 5,
        "only {searched} cases needed the floor search"
    );
}

/// Random sampling of commands for random fault sets (losses, offsets with floors, stuck and
/// dead propellers 1 and 2; 3 and 4 free): each sample's forces for propellers 1 and 2, then
/// propellers 3 and 4 solved exactly onto the demand line. No reachable scale may exceed the
/// margin, and the proven upper bound is never below one.
#[test]
fn never_beaten_by_sampled_commands() {
    let mut rng = Rng(0xDEAD_BEEF_CAFE_F00D);
    let mut a = paper();
    let mut hits = 0;
    for case in 0..40 {
        let mut health: Vec<Health> = (0..4)
            .map(|_| Health {
                e: 0.4 * rng.uniform(),
                df: 10.0 * rng.uniform() - 4.0,
                dmu: 0.2 * rng.uniform() - 0.1,
                stuck: None,
            })
            .collect();
        for h in &mut health[..2] {
            let p = rng.uniform();
            if p < 0.35 {
                h.stuck = Some(2.0 * PI * rng.uniform() - PI);
            } else if p < 0.5 {
                h.e = 1.0;
            }
        }
        let u = unit4([
            2.0 * rng.uniform() - 1.0,
            2.0 * rng.uniform() - 1.0,
            2.0 * rng.uniform() - 1.0,
            if case % 4 == 0 {
                rng.uniform() - 0.5
            } else {
                0.0
            },
        ]);
        let m = a.margin(&u, &health).unwrap();
        assert!(m.margin.is_finite() && m.upper >= m.margin);
        for _ in 0..20_000 {
            let y1 = actual(&health[0], F_MAX * rng.uniform(), 2.0 * PI * rng.uniform());
            let y2 = actual(&health[1], F_MAX * rng.uniform(), 2.0 * PI * rng.uniform());
            let other = apply(&[y1, y2, [0.0; 2], [0.0; 2]]);
            let Some(t) = on_line(u, other, [(2, health[2]), (3, health[3])]) else {
                continue;
            };
            hits += 1;
            assert!(
                m.upper * 1.0 >= t - TOL,
                "case {case}: upper {} < {t}",
                m.upper
            );
            if m.status == MarginStatus::Exact {
                assert!(m.force >= t - TOL, "case {case}: {} < sampled {t}", m.force);
            }
        }
    }
    assert!(hits > 10_000, "{hits} samples on the lines");
}

/// The reported forces are reachable and attain the margin: each propeller's force is in its
/// set (capacity, floor, stuck line; 1e-7 max f_max) and `T y = force u`.
#[test]
fn reported_forces_are_reachable() {
    let mut rng = Rng(0x0BAD_5EED_0BAD_5EED);
    let mut a = paper();
    for _ in 0..60 {
        let health: Vec<Health> = (0..4)
            .map(|_| {
                let p = rng.uniform();
                Health {
                    e: 0.5 * rng.uniform(),
                    df: 10.0 * rng.uniform() - 3.0,
                    dmu: 0.0,
                    stuck: (p < 0.25).then(|| 2.0 * PI * rng.uniform() - PI),
                }
            })
            .collect();
        let u = unit4([
            2.0 * rng.uniform() - 1.0,
            2.0 * rng.uniform() - 1.0,
            2.0 * rng.uniform() - 1.0,
            0.0,
        ]);
        let m = a.margin(&u, &health).unwrap();
        if m.forces.is_empty() {
            continue;
        }
        let slack = 1e-7 * F_MAX;
        for (h, y) in health.iter().zip(&m.forces) {
            let r = ((1.0 - h.e) * (F_MAX + h.df)).max(0.0);
            let l = (1.0 - h.e) * h.df.max(0.0);
            let a_ = y[0].hypot(y[1]);
            assert!(a_ <= r + slack && a_ >= l - slack, "{h:?}: {y:?}");
            if let Some(mu) = h.stuck {
                // On the half-line t (sin mu, -cos mu), t >= 0.
                assert!((y[0] * mu.cos() + y[1] * mu.sin()).abs() <= slack, "{y:?}");
                assert!(y[0] * mu.sin() - y[1] * mu.cos() >= -slack);
            }
        }
        let ty = apply(&m.forces);
        for r in 0..4 {
            assert!(
                (ty[r] - m.force * u[r]).abs() <= 1e-6,
                "{ty:?} vs {} {u:?}",
                m.force
            );
        }
    }
}

/// Calls in sequence with a slowly moving demand reuse the previous solution (no solve once
/// tracking takes over) and agree with a fresh computation each time.
#[test]
fn tracking_agrees_with_fresh_solves() {
    let mut tracked = paper();
    let mut h = common::healthy();
    h[1] = stuck(0.7);
    h[3].df = 3.0;
    let mut no_solve = 0;
    for k in 0..200 {
        let th = 0.4 + 0.002 * k as f64;
        let d = [30.0 * th.cos(), 30.0 * th.sin(), 2.0, 0.0];
        let m = tracked.margin(&d, &h).unwrap();
        let fresh = paper().margin(&d, &h).unwrap();
        assert!(
            (m.margin - fresh.margin).abs() <= 1e-5,
            "{k}: {} vs {}",
            m.margin,
            fresh.margin
        );
        if m.solves == 0 {
            no_solve += 1;
        }
    }
    assert!(no_solve >= 150, "only {no_solve} of 200 calls tracked");
}

// ---------------------------------------------------------------------------------------------
// The heading choice.

use allocator::{HeadingChoice, HeadingChooser, HeadingOptions};

fn chooser() -> HeadingChooser {
    let s = Settings::builder(4, 4).build().unwrap();
    HeadingChooser::new(&paper_t(), &s, HeadingOptions::default()).unwrap()
}

/// Call until the table is complete (a few hundred calls at most with the defaults: 36 grid
/// points and 22 evaluations per refined maximum).
fn settle(c: &mut HeadingChooser, d: [f64; 4], psi: f64, h: &[Health]) -> HeadingChoice {
    for _ in 0..600 {
        let r = c.choose(&d, psi, h).unwrap();
        if r.settled {
            return r;
        }
    }
    panic!("not settled after 600 calls");
}

fn deg(x: f64) -> f64 {
    x.to_radians()
}

fn assert_angle(got: f64, want: f64, tol: f64) {
    let e = (got - want + PI).rem_euclid(2.0 * PI) - PI;
    assert!(
        e.abs() <= tol,
        "heading {} deg, want {} deg",
        got.to_degrees(),
        want.to_degrees()
    );
}

/// Propeller 1 dead and a 30 N drag from the inertial direction 30 degrees. In the body
/// frame the strongest zero-moment directions are 45 and 225 degrees (the hexagon of
/// `one_dead_propeller`: its farthest vertices (20, 20) and (-20, -20) give 40 N), so the body
/// azimuth alpha - psi must be 45 or 225 degrees: headings -15 or 165 degrees, margin 40 / 30.
/// At heading 0 the body azimuth is 30 degrees, on the hexagon's edge x = 20 sqrt(2):
/// 20 sqrt(2) / cos(30 deg) = 32.66 N, margin 1.0887. From heading 0 the nearer best heading is
/// -15 degrees, from 170 degrees it is 165.
#[test]
fn heading_with_a_dead_propeller_and_wind() {
    let mut c = chooser();
    let mut h = common::healthy();
    h[0] = dead();
    let a = deg(30.0);
    let d = [30.0 * a.cos(), 30.0 * a.sin(), 0.0, 0.0];
    let first = c.choose(&d, 0.0, &h).unwrap();
    assert!(!first.settled);
    assert_eq!(
        first.psi_best, 0.0,
        "holds the current heading until settled"
    );
    let r = settle(&mut c, d, 0.0, &h);
    assert_angle(r.psi_best, deg(-15.0), 1e-3);
    assert!((r.margin_best - 40.0 / 30.0).abs() <= 1e-4, "{r:?}");
    let at_zero = 20.0 * 2f64.sqrt() / a.cos() / 30.0;
    assert!((r.current.margin - at_zero).abs() <= 1e-6, "{r:?}");
    let r = c.choose(&d, deg(170.0), &h).unwrap();
    assert!(r.settled);
    assert_angle(r.psi_best, deg(165.0), 1e-3);
    // At the best heading the current one is kept, exactly.
    let best = deg(-15.0);
    let r = c.choose(&d, best, &h).unwrap();
    assert_eq!(r.psi_best, best);
    assert!((r.current.margin - 40.0 / 30.0).abs() <= 1e-6);
}

/// Healthy: the zero-moment set is the square with vertices (+-40 sqrt 2, 0), (0, +-40 sqrt 2)
/// (two thrusts +20 and two -20), so the best body azimuths are 0, 90, 180, 270 degrees, all
/// equal (56.57 N). For a demand along inertial x the best headings are 0, 90, 180, -90; from
/// 17 degrees the nearest is 0, from 100 it is 90, and from 45 (exactly between 0 and 90) the
/// rule takes the clockwise one, 0.
#[test]
fn heading_ties_go_to_the_nearest_then_clockwise() {
    let mut c = chooser();
    let h = common::healthy();
    let d = [20.0, 0.0, 0.0, 0.0];
    let r = settle(&mut c, d, deg(17.0), &h);
    assert_angle(r.psi_best, 0.0, 1e-3);
    assert!(
        (r.margin_best - 40.0 * 2f64.sqrt() / 20.0).abs() <= 1e-4,
        "{r:?}"
    );
    assert_angle(
        c.choose(&d, deg(100.0), &h).unwrap().psi_best,
        deg(90.0),
        1e-3,
    );
    assert_angle(
        c.choose(&d, deg(-80.0), &h).unwrap().psi_best,
        deg(-90.0),
        1e-3,
    );
    for _ in 0..3 {
        assert_angle(c.choose(&d, deg(45.0), &h).unwrap().psi_best, 0.0, 1e-3);
    }
}

/// A caller turning toward the chosen heading at a limited rate keeps the same target all the
/// way (the nearest best heading only gets nearer) and, once there, is told to stay: the
/// answer never flips, also with a demand that wobbles by 0.5% from sample to sample.
#[test]
fn heading_is_stable_while_turning() {
    let mut c = chooser();
    let mut h = common::healthy();
    h[0] = dead();
    let mut rng = Rng(42);
    let drag = |rng: &mut Rng| {
        let k = 1.0 + 0.005 * (2.0 * rng.uniform() - 1.0);
        let a = deg(30.0);
        [30.0 * k * a.cos(), 30.0 * k * a.sin(), 0.0, 0.0]
    };
    let mut psi = deg(20.0);
    let first = settle(&mut c, drag(&mut rng), psi, &h);
    let target = first.psi_best;
    assert_angle(target, deg(-15.0), 1e-3);
    for _ in 0..400 {
        let r = c.choose(&drag(&mut rng), psi, &h).unwrap();
        let step = (r.psi_best - psi).clamp(-deg(0.25), deg(0.25));
        if psi != r.psi_best {
            assert_angle(r.psi_best, target, 1e-9);
        }
        psi += step;
    }
    assert_eq!(c.choose(&drag(&mut rng), psi, &h).unwrap().psi_best, psi);
    // The same inputs give the same answer.
    let d = drag(&mut rng);
    let a1 = c.choose(&d, deg(3.0), &h).unwrap();
    let a2 = c.choose(&d, deg(3.0), &h).unwrap();
    assert_eq!(a1.psi_best, a2.psi_best);
}

/// A vertical demand does not depend on the heading; a demand attainable at no heading (no
/// vertical force with every propeller stuck horizontally) gives margin 0 everywhere and keeps
/// the current heading; a new fault set rebuilds the table.
#[test]
fn heading_degenerate_cases() {
    let mut c = chooser();
    let h = common::healthy();
    let r = c.choose(&[0.0, 0.0, 30.0, 0.0], 0.7, &h).unwrap();
    assert!(r.settled);
    assert_eq!(r.psi_best, 0.7);
    assert!((r.margin_best - 80.0 / 30.0).abs() <= 1e-6);
    let flat = [
        stuck(PI / 2.0),
        stuck(-PI / 2.0),
        stuck(PI / 2.0),
        stuck(-PI / 2.0),
    ];
    let r = settle(&mut c, [1.0, 1.0, 30.0, 0.0], 0.2, &flat);
    assert_eq!(r.psi_best, 0.2);
    assert!(r.margin_best.abs() <= 1e-6 && r.current.margin.abs() <= 1e-6);
    // Fault set change: healthy again, demand along x, the best headings are the square's.
    let r = settle(&mut c, [20.0, 0.0, 0.0, 0.0], deg(80.0), &h);
    assert_angle(r.psi_best, deg(90.0), 1e-3);
}

/// Bad options and inputs are errors naming the field.
#[test]
fn heading_bad_input() {
    let s = Settings::builder(4, 4).build().unwrap();
    let bad = |o: HeadingOptions| match HeadingChooser::new(&paper_t(), &s, o) {
        Err(AllocError::Parameter { field, .. }) => field,
        other => panic!("{other:?}"),
    };
    type Break = fn(&mut HeadingOptions);
    let cases: [(Break, &str); 7] = [
        (|o| o.grid = 3, "grid"),
        (|o| o.refine_steps = 61, "refine_steps"),
        (|o| o.tie = 0.0, "tie"),
        (|o| o.tie = f64::NAN, "tie"),
        (|o| o.evaluations_per_call = 0, "evaluations_per_call"),
        (|o| o.shape_tolerance = 0.0, "shape_tolerance"),
        (|o| o.health_tolerance = 2.0, "health_tolerance"),
    ];
    for (change, field) in cases {
        let mut options = HeadingOptions::default();
        change(&mut options);
        assert_eq!(bad(options), field);
    }
    let one = Settings::builder(1, 1).build().unwrap();
    assert!(matches!(
        HeadingChooser::new(&[vec![1.0, 0.0]], &one, HeadingOptions::default()),
        Err(AllocError::Parameter {
            field: "n_axes",
            ..
        })
    ));
    let mut c = chooser();
    let h = common::healthy();
    assert!(matches!(
        c.choose(&[1.0; 4], f64::NAN, &h),
        Err(AllocError::Parameter { field: "psi", .. })
    ));
    assert_refuses_bad_demand(|d, h| c.choose(d, 0.0, h));
    assert_refuses_bad_health(|h| c.choose(&[1.0; 4], 0.0, h));
}

/// Both objects can move to another thread (an FMU instance may be driven from any thread).
#[test]
fn send() {
    fn is_send<T: Send>() {}
    is_send::<Attainable>();
    is_send::<HeadingChooser>();
}

/// Random fault sets, each followed through 100 calls of a turning demand with a jump every
/// 50: the tracked margins never exceed a fresh computation's proven bound, equal it when both
/// are exact, and every answer is finite with `upper >= margin`.
#[test]
fn sequences_agree_with_fresh_solves() {
    let mut rng = Rng(99);
    for seq in 0..40 {
        let health: Vec<Health> = (0..4)
            .map(|_| {
                let p = rng.uniform();
                Health {
                    e: if p < 0.1 { 1.0 } else { 0.4 * rng.uniform() },
                    df: 12.0 * rng.uniform() - 4.0,
                    dmu: 0.0,
                    stuck: (p > 0.75).then(|| 2.0 * PI * rng.uniform() - PI),
                }
            })
            .collect();
        let mut a = paper();
        let mut th = 2.0 * PI * rng.uniform();
        let z = 10.0 * (rng.uniform() - 0.5);
        for k in 0..100 {
            th += if k % 50 == 49 { 1.0 } else { 0.003 };
            let d = [30.0 * th.cos(), 30.0 * th.sin(), z, 0.0];
            let m = a.margin(&d, &health).unwrap();
            assert!(m.margin.is_finite() && m.upper >= m.margin);
            if k % 10 == 0 {
                let f = paper().margin(&d, &health).unwrap();
                assert!(m.margin <= f.upper + 1e-6, "{seq} {k}: {m:?} vs {f:?}");
                if (m.status, f.status) == (MarginStatus::Exact, MarginStatus::Exact) {
                    assert!((m.margin - f.margin).abs() <= 1e-6, "{seq} {k}");
                }
            }
        }
    }
}
