//! Allocation timing on the paper's aerostat (4 axes, 4 vectored propellers).
//!
//! Criterion measures each case; then, in the same run, a summary prints the median time per
//! call of each case (1001 samples of 20 calls) and the speed-up of the tuned, reused Clarabel
//! solver over a fresh default-settings Clarabel solve of the same problem, both as the
//! allocator's whole Clarabel-path call (screening solve plus exact polish) and as Clarabel
//! alone; then the same ratios as medians over a seeded set of 200 saturated faulty demands.
//! Run: `cargo bench -p bench --bench allocate`.

// `criterion_group!` generates an undocumented public function.
#![allow(missing_docs)]

use std::collections::HashMap;
use std::hint::black_box;
use std::time::Instant;

use allocator::{Allocator, Health, Mode, QpProblem, Settings};
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver, SolverStatus};
use criterion::{criterion_group, Criterion};

/// The paper's T (eq 4), Rp = 2.81 m (Table 1).
fn paper_t() -> Vec<Vec<f64>> {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    let rp = 2.81;
    vec![
        vec![s, s, -s, -s, 0.0, 0.0, 0.0, 0.0],
        vec![-s, s, s, -s, 0.0, 0.0, 0.0, 0.0],
        vec![0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0],
        vec![-rp, -rp, -rp, -rp, 0.0, 0.0, 0.0, 0.0],
    ]
}

/// Saturating demand: pinv would ask more than 20 N of every propeller.
const SATURATED: [f64; 4] = [30.0, 10.0, -70.0, 40.0];
/// A demand well inside the limits.
const UNSATURATED: [f64; 4] = [3.0, 1.0, -7.0, 4.0];

fn allocator(shortcut: bool) -> Allocator {
    let s = Settings::builder(4, 4).shortcut(shortcut).build().unwrap();
    Allocator::new(&paper_t(), s).unwrap()
}

fn stuck() -> Vec<Health> {
    let mut h = vec![Health::default(); 4];
    h[1].stuck = Some(0.6);
    h
}

/// One benchmark case: a name and a closure doing one call.
type Case = (&'static str, Box<dyn FnMut()>);

/// One call per run: a fresh allocator (with or without the shortcut) allocating `demand` over
/// `health` in `mode`.
fn calls(mode: Mode, shortcut: bool, demand: [f64; 4], health: &[Health]) -> Box<dyn FnMut()> {
    let mut a = allocator(shortcut);
    let h = health.to_vec();
    Box::new(move || drop(black_box(a.allocate(mode, &demand, &h))))
}

fn cases() -> Vec<Case> {
    let healthy = vec![Health::default(); 4];
    let one_stuck = stuck();
    let mut v: Vec<Case> = vec![
        ("pinv", calls(Mode::Pinv, true, SATURATED, &healthy)),
        (
            "qp unsaturated (exact shortcut)",
            calls(Mode::Qp, true, UNSATURATED, &healthy),
        ),
        (
            "qp saturated (KKT shortcut)",
            calls(Mode::Qp, true, SATURATED, &healthy),
        ),
        (
            "qp saturated (Clarabel, reused, tuned)",
            calls(Mode::Qp, false, SATURATED, &healthy),
        ),
        (
            "qp stuck propeller (KKT shortcut)",
            calls(Mode::Qp, true, SATURATED, &one_stuck),
        ),
        (
            "qp stuck propeller (Clarabel, reused)",
            calls(Mode::Qp, false, SATURATED, &one_stuck),
        ),
    ];
    // Alternate between two stuck sets, so every call rebuilds the solver.
    let (mut a, h1, h2) = (allocator(false), healthy.clone(), stuck());
    let mut flip = false;
    v.push((
        "qp after a rebuild (Clarabel)",
        Box::new(move || {
            flip = !flip;
            drop(black_box(a.allocate(
                Mode::Qp,
                &SATURATED,
                if flip { &h1 } else { &h2 },
            )));
        }),
    ));
    v.push(("qp saturated with sector constraints", sector_calls(true)));
    v.push((
        "qp sector constraints (Clarabel, reused)",
        sector_calls(false),
    ));
    // Clarabel alone on the same problem: the allocator's tuned settings (screening solve), the
    // solver built once and only updated (q and b, as every allocator call does).
    let mut a = allocator(false);
    let problem = a.qp_problem(&SATURATED, &healthy).unwrap();
    let mut reused = tuned_solver(&a, &problem);
    v.push((
        "clarabel alone, reused, tuned (screening)",
        Box::new(move || {
            reused.update_q(&problem.q).unwrap();
            reused.update_b(&problem.b).unwrap();
            reused.solve();
            black_box(reused.solution.status);
        }),
    ));
    // The same saturated problem, solved by a fresh Clarabel solver with default settings.
    let problem = allocator(false).qp_problem(&SATURATED, &healthy).unwrap();
    v.push((
        "fresh default Clarabel solve",
        Box::new(move || {
            black_box(fresh_default_solve(&problem));
        }),
    ));
    v
}

/// Rate limit of the sector cases, rad per call: a tilt servo of 2.5 rad/s at 50 Hz.
const SECTOR_TURN: f64 = 0.05;

/// The saturated demand and its mirror image in the horizontal plane and in yaw: the optimal
/// angles of the two lie far apart, so alternating between them keeps every free propeller
/// turning by the full `SECTOR_TURN` towards the other one: the sectors bind at every call.
fn sector_demand(flip: bool) -> [f64; 4] {
    let [fx, fy, fz, m] = SATURATED;
    if flip {
        [-fx, -fy, fz, -m]
    } else {
        [fx, fy, fz, m]
    }
}

/// A rate-limited allocator (`SECTOR_TURN`) on the paper's T.
fn sector_allocator(shortcut: bool) -> Allocator {
    let s = Settings::builder(4, 4)
        .shortcut(shortcut)
        .max_turn(SECTOR_TURN)
        .build()
        .unwrap();
    Allocator::new(&paper_t(), s).unwrap()
}

/// Calls of a rate-limited allocator (`SECTOR_TURN`) on the alternating saturated demand.
fn sector_calls(shortcut: bool) -> Box<dyn FnMut()> {
    let mut a = sector_allocator(shortcut);
    let h = vec![Health::default(); 4];
    let mut flip = false;
    Box::new(move || {
        flip = !flip;
        drop(black_box(a.allocate(Mode::Qp, &sector_demand(flip), &h)));
    })
}

/// Over 200 calls of the sector case: the share of propeller-calls at the full turn, and the
/// statuses.
fn sector_record(shortcut: bool) -> String {
    let mut a = sector_allocator(shortcut);
    let h = vec![Health::default(); 4];
    let (mut limited, mut saturated) = (0, 0);
    let mut statuses: HashMap<String, u32> = HashMap::new();
    for k in 0..200 {
        let r = a
            .allocate(Mode::Qp, &sector_demand(k % 2 == 1), &h)
            .unwrap();
        limited += r.turn_limited.iter().filter(|&&l| l).count();
        saturated += u32::from(r.saturated);
        let name = format!("{:?}", r.status);
        *statuses
            .entry(name.split('(').next().unwrap_or("").to_string())
            .or_default() += 1;
    }
    let mut statuses: Vec<_> = statuses.into_iter().collect();
    statuses.sort();
    format!(
        "sectors   shortcut={shortcut:5}: {:.0}% of propeller-calls at the full turn, {saturated}/200 \
         saturated, statuses {statuses:?}",
        100.0 * limited as f64 / 800.0
    )
}

/// A Clarabel solver for `problem` with the allocator's tuned screening settings.
fn tuned_solver(a: &Allocator, problem: &QpProblem) -> DefaultSolver<f64> {
    let (screening, _) = a.clarabel_settings();
    problem.solver(screening).unwrap()
}

/// Build a Clarabel solver with default settings (quiet) and solve: the baseline.
fn fresh_default_solve(problem: &QpProblem) -> SolverStatus {
    let settings = DefaultSettings {
        verbose: false,
        ..DefaultSettings::default()
    };
    let mut s = problem.solver(settings).unwrap();
    s.solve();
    s.solution.status
}

/// A seeded uniform generator in [0, 1) (xorshift64), so the problem set and the noise of the
/// realistic sequence are the same in every run.
struct Uniform(u64);

impl Uniform {
    /// The seed of both uses.
    fn new() -> Self {
        Self(0x9E37_79B9_7F4A_7C15)
    }

    fn sample(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// 200 saturating demands with random efficiency losses (0 to 0.3) and thrust offsets (-2 to
/// 2 N; a positive one adds its floor cut), seeded: a single fixed problem can be easy or hard
/// for an interior-point method, so the ratio is also taken over a set. No stuck or dead
/// propeller.
fn problem_set() -> Vec<([f64; 4], Vec<Health>)> {
    let mut rng = Uniform::new();
    let mut uniform = move || rng.sample();
    let mut set = Vec::new();
    while set.len() < 200 {
        let health: Vec<Health> = (0..4)
            .map(|_| Health {
                e: 0.3 * uniform(),
                df: 4.0 * uniform() - 2.0,
                ..Health::default()
            })
            .collect();
        let demand = [
            120.0 * (uniform() - 0.5),
            120.0 * (uniform() - 0.5),
            -40.0 - 60.0 * uniform(),
            200.0 * (uniform() - 0.5),
        ];
        let saturated = allocator(true)
            .allocate(Mode::Qp, &demand, &health)
            .is_ok_and(|r| r.saturated);
        if saturated {
            set.push((demand, health));
        }
    }
    set
}

/// Mean time per call of `f`, us, over `reps` calls after one warm-up call.
fn mean_us(reps: u32, mut f: impl FnMut()) -> f64 {
    f();
    let t0 = Instant::now();
    for _ in 0..reps {
        f();
    }
    t0.elapsed().as_secs_f64() * 1e6 / f64::from(reps)
}

/// Median over the problem set of: the allocator's Clarabel path, Clarabel alone (reused,
/// tuned), and the fresh default solve.
fn set_summary() {
    let set = problem_set();
    let mut a = allocator(false);
    // Positive offsets add floor-cut rows, so the constraint structure varies over the set:
    // one reused solver per structure (built outside the timing), as the allocator keeps.
    let mut solvers: HashMap<(Vec<usize>, Vec<usize>), DefaultSolver<f64>> = HashMap::new();
    let (mut path, mut alone, mut fresh) = (Vec::new(), Vec::new(), Vec::new());
    for (demand, health) in &set {
        path.push(mean_us(20, || {
            black_box(a.allocate(Mode::Qp, demand, health).unwrap());
        }));
        let problem = a.qp_problem(demand, health).unwrap();
        let key = (problem.A.colptr.clone(), problem.A.rowval.clone());
        let reused = solvers
            .entry(key)
            .or_insert_with(|| tuned_solver(&a, &problem));
        alone.push(mean_us(20, || {
            reused.update_q(&problem.q).unwrap();
            reused.update_A(&problem.A.nzval).unwrap();
            reused.update_b(&problem.b).unwrap();
            reused.solve();
            black_box(reused.solution.status);
        }));
        fresh.push(mean_us(20, || {
            black_box(fresh_default_solve(&problem));
        }));
    }
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let (path, alone, fresh) = (median(&mut path), median(&mut alone), median(&mut fresh));
    println!(
        "\nover {} saturated faulty demands, median per problem:",
        set.len()
    );
    println!(
        "  {:42} {path:8.2} us",
        "allocator, Clarabel path (with polish)"
    );
    println!(
        "  {:42} {alone:8.2} us",
        "clarabel alone, reused, tuned (screening)"
    );
    println!("  {:42} {fresh:8.2} us", "fresh default Clarabel solve");
    println!(
        "  speed-up vs fresh default solve: allocator path {:.1}x, Clarabel alone {:.1}x",
        fresh / path,
        fresh / alone
    );
}

fn bench(c: &mut Criterion) {
    for (name, mut f) in cases() {
        c.bench_function(name, |b| b.iter(&mut f));
    }
}

/// Median time per call, us: 1001 samples of 20 calls after a warm-up.
fn median_us(f: &mut dyn FnMut()) -> f64 {
    for _ in 0..200 {
        f();
    }
    let mut samples: Vec<f64> = (0..1001)
        .map(|_| {
            let t0 = Instant::now();
            for _ in 0..20 {
                f();
            }
            t0.elapsed().as_secs_f64() * 1e6 / 20.0
        })
        .collect();
    samples.sort_by(f64::total_cmp);
    samples[samples.len() / 2]
}

fn summary() {
    // Iterations and statuses, for the record.
    let healthy = vec![Health::default(); 4];
    for (shortcut, h, label) in [
        (true, &healthy, "saturated"),
        (false, &healthy, "saturated"),
        (true, &stuck(), "stuck"),
        (false, &stuck(), "stuck"),
    ] {
        let r = allocator(shortcut)
            .allocate(Mode::Qp, &SATURATED, h)
            .unwrap();
        println!(
            "{label:9} shortcut={shortcut:5}: status {:?}, {} Clarabel iterations",
            r.status, r.iterations
        );
    }
    println!("{}", sector_record(true));
    println!("{}", sector_record(false));
    println!("\nmedian time per call:");
    let mut medians = Vec::new();
    for (name, mut f) in cases() {
        let m = median_us(&mut *f);
        println!("  {name:42} {m:8.2} us");
        medians.push((name, m));
    }
    let get = |n: &str| {
        medians
            .iter()
            .find(|(k, _)| *k == n)
            .map(|(_, m)| *m)
            .unwrap_or(f64::NAN)
    };
    let fresh = get("fresh default Clarabel solve");
    println!(
        "  speed-up vs fresh default solve: allocator Clarabel path {:.1}x, Clarabel alone {:.1}x",
        fresh / get("qp saturated (Clarabel, reused, tuned)"),
        fresh / get("clarabel alone, reused, tuned (screening)")
    );
    set_summary();
}

/// Criterion's settings for both groups of this file: 30 samples, 0.3 s of warm-up and 1 s of
/// measurement per case.
fn criterion_config() -> Criterion {
    Criterion::default()
        .sample_size(30)
        .warm_up_time(std::time::Duration::from_millis(300))
        .measurement_time(std::time::Duration::from_secs(1))
}

criterion_group! {
    name = benches;
    config = criterion_config();
    targets = bench
}

fn main() {
    benches();
    attainable_benches();
    Criterion::default().configure_from_args().final_summary();
    // `cargo bench` passes `--bench`; `cargo test --all-targets` runs this binary without it,
    // to check that every case runs once, and then the timed summary is skipped.
    if std::env::args().any(|a| a == "--bench") {
        summary();
        attainable_summary();
        rule_summary();
    }
}

// ---------------------------------------------------------------------------------------------
// Attainable set and heading choice (issue 12): `cargo bench -p bench --bench allocate --
// attainable`. Criterion measures each case; then (with `--bench`) a summary prints the median
// per call of each case (1001 samples of 20 calls) and the per-sample figures of a realistic
// controller sequence.

use allocator::{Attainable, HeadingChooser, HeadingOptions};

fn paper_attainable() -> Attainable {
    Attainable::new(&paper_t(), &Settings::builder(4, 4).build().unwrap()).unwrap()
}

/// Propeller 2 stuck at 0.6 rad, propeller 3 with a 4 N thrust offset (a floor), propeller 4
/// with a 30% loss: every kind of set at once.
fn mixed_faults() -> Vec<Health> {
    let mut h = vec![Health::default(); 4];
    h[1].stuck = Some(0.6);
    h[2].df = 4.0;
    h[3].e = 0.3;
    h
}

/// A direction of (Fx, Fy, Fz) at zero yaw moment, slowly turning with k.
fn turning_demand(k: u64) -> [f64; 4] {
    let th = 0.4 + 1e-3 * k as f64;
    [30.0 * th.cos(), 30.0 * th.sin(), 3.0, 0.0]
}

fn attainable_cases() -> Vec<Case> {
    let mut v: Vec<Case> = Vec::new();
    let d = turning_demand(0);
    let h = mixed_faults();
    v.push((
        "attainable margin, fresh solver (setup + solve)",
        Box::new(move || drop(black_box(paper_attainable().margin(&d, &h)))),
    ));
    // Two fault sets of the same structure (loss 0.3 and 0.31): the solver is reused but the
    // previous solution is not tracked (other health), so every call solves.
    let (mut a, h1) = (paper_attainable(), mixed_faults());
    let mut h2 = mixed_faults();
    h2[3].e = 0.31;
    let mut flip = false;
    v.push((
        "attainable margin, reused solver (one solve)",
        Box::new(move || {
            flip = !flip;
            drop(black_box(a.margin(&d, if flip { &h1 } else { &h2 })));
        }),
    ));
    for (name, h) in [
        (
            "attainable margin, tracked (healthy)",
            vec![Health::default(); 4],
        ),
        ("attainable margin, tracked (mixed faults)", mixed_faults()),
    ] {
        let mut a = paper_attainable();
        let mut k = 0u64;
        v.push((
            name,
            Box::new(move || {
                k += 1;
                drop(black_box(a.margin(&turning_demand(k % 1000), &h)));
            }),
        ));
    }
    let mut seq = Sequence::new();
    v.push((
        "attainable heading choice per sample (realistic sequence)",
        Box::new(move || {
            black_box(seq.step());
        }),
    ));
    v
}

/// A controller's view, one sample per step at 100 Hz: wind drag of 20 to 40 N slowly turning
/// (0.05 rad/s) with 1% noise, weight minus buoyancy 3 N, the heading following the chosen one
/// at 0.05 rad/s, and the fault set changing every 60 s (6000 samples) through five sets.
struct Sequence {
    chooser: HeadingChooser,
    walk: Walk,
}

impl Sequence {
    fn new() -> Self {
        let s = Settings::builder(4, 4).build().unwrap();
        let chooser = HeadingChooser::new(&paper_t(), &s, HeadingOptions::default()).unwrap();
        Self {
            chooser,
            walk: Walk::new(),
        }
    }

    fn step(&mut self) -> f64 {
        let (d, set) = self.walk.next();
        let r = self
            .chooser
            .choose(&d, self.walk.psi, &self.walk.sets[set])
            .unwrap();
        self.walk.turn_toward(r.psi_best);
        r.current.margin
    }
}

/// The sample counter, noise, fault sets and heading of the realistic sequence.
struct Walk {
    k: u64,
    psi: f64,
    rng: Uniform,
    sets: Vec<Vec<Health>>,
}

impl Walk {
    fn new() -> Self {
        Self {
            k: 0,
            psi: 0.0,
            rng: Uniform::new(),
            sets: fault_sets(),
        }
    }

    /// The next sample: the demand (drag of 20 to 40 N turning at 0.05 rad/s, 1 % noise, 3 N
    /// of weight minus buoyancy) and the index of the fault set in force.
    fn next(&mut self) -> ([f64; 4], usize) {
        self.k += 1;
        let t = self.k as f64 * 0.01;
        let dir = 0.05 * t;
        let mag = 30.0 + 10.0 * (0.01 * t).sin();
        let n = 1.0 + 0.02 * (self.rng.sample() - 0.5);
        let d = [mag * n * dir.cos(), mag * n * dir.sin(), 3.0, 0.0];
        (d, (self.k / 6000) as usize % self.sets.len())
    }

    /// The hull turns toward `psi` at 0.05 rad/s.
    fn turn_toward(&mut self, psi: f64) {
        self.psi += plant::wrap_angle(psi - self.psi).clamp(-5e-4, 5e-4);
    }
}

/// The five fault sets of the realistic sequence: healthy, one dead propeller, the mixed set,
/// two floors, two stuck with a floor.
fn fault_sets() -> Vec<Vec<Health>> {
    let mut dead = vec![Health::default(); 4];
    dead[0].e = 1.0;
    let mut floor = vec![Health::default(); 4];
    floor[1].df = 3.0;
    floor[3].df = 5.0;
    let mut stuck2 = vec![Health::default(); 4];
    stuck2[0].stuck = Some(2.0);
    stuck2[2].stuck = Some(-1.0);
    stuck2[1].df = 4.0;
    vec![
        vec![Health::default(); 4],
        dead,
        mixed_faults(),
        floor,
        stuck2,
    ]
}

/// The same sequence through the whole heading rule of `control` (`Reconfiguration::update`
/// and `feed`: the margin at `psi_c`, the correction reserve's probes, the heading table while
/// watching), hovering at the target with the setpoint's yaw 0, the hull following the
/// command at 0.05 rad/s.
struct RuleSequence {
    rule: control::reconfigure::Reconfiguration,
    settings: control::ReconfigureSettings,
    state: control::ReconfigureState,
    walk: Walk,
}

impl RuleSequence {
    fn new(correction_force: f64) -> Self {
        Self {
            rule: control::reconfigure::Reconfiguration::new(&plant::Params::default()).unwrap(),
            settings: control::ReconfigureSettings {
                correction_force,
                ..control::ReconfigureSettings::default()
            },
            state: control::ReconfigureState::default(),
            walk: Walk::new(),
        }
    }

    fn step(&mut self) -> f64 {
        let (d, set) = self.walk.next();
        let x = control::reconfigure::Inputs {
            setpoint: &[0.0; 4],
            eta: &[0.0, 0.0, 0.0, self.walk.psi],
            steady: d,
            health: &self.walk.sets[set],
            ts: 0.01,
        };
        let out = self
            .rule
            .update(&self.settings, &mut self.state, &x)
            .unwrap();
        let demand = [d[0], d[1], d[2]];
        control::reconfigure::Reconfiguration::feed(&self.settings, &mut self.state, &demand, 0.01);
        self.walk.turn_toward(out.psi_cmd);
        out.margin
    }
}

fn attainable_bench(c: &mut Criterion) {
    for (name, mut f) in attainable_cases() {
        c.bench_function(name, |b| b.iter(&mut f));
    }
}

criterion_group! {
    name = attainable_benches;
    config = criterion_config();
    targets = attainable_bench
}

/// Times `n` calls of `f`, us each.
fn per_sample_us(n: usize, mut f: impl FnMut()) -> Vec<f64> {
    (0..n)
        .map(|_| {
            let t0 = Instant::now();
            f();
            t0.elapsed().as_secs_f64() * 1e6
        })
        .collect()
}

/// The whole heading rule per sample over the realistic sequence, with the default 10 N
/// correction reserve and without it: mean (and without samples over 1 ms, preempted on a
/// shared machine), median and p99.
fn rule_summary() {
    for force in [control::reconfigure::DEFAULT_CORRECTION_FORCE, 0.0] {
        let mut seq = RuleSequence::new(force);
        let mut times = per_sample_us(60_000, || {
            black_box(seq.step());
        });
        let mean = times.iter().sum::<f64>() / times.len() as f64;
        let kept: Vec<f64> = times.iter().cloned().filter(|&t| t <= 1000.0).collect();
        let mean_kept = kept.iter().sum::<f64>() / kept.len() as f64;
        times.sort_by(f64::total_cmp);
        let q = |p: f64| times[((times.len() - 1) as f64 * p) as usize];
        println!(
            "heading rule (Reconfiguration::update + feed), correction reserve {force} N, {} \
             samples: mean {mean:.2} us ({:.2} us without the {} over 1 ms), median {:.2} us, \
             p99 {:.1} us",
            times.len(),
            mean_kept,
            times.len() - kept.len(),
            q(0.5),
            q(0.99),
        );
    }
}

/// Medians per call of the attainable cases, then the realistic sequence sample by sample
/// (60 000 samples: 10 minutes of control at 100 Hz, ten fault-set changes).
fn attainable_summary() {
    println!("\nattainable set, median time per call:");
    for (name, mut f) in attainable_cases() {
        println!("  {name:58} {:8.2} us", median_us(&mut *f));
    }
    let mut seq = Sequence::new();
    let mut times = Vec::with_capacity(60_000);
    let solves0 = seq.chooser.attainable().solves();
    for _ in 0..60_000 {
        let t0 = Instant::now();
        black_box(seq.step());
        times.push(t0.elapsed().as_secs_f64() * 1e6);
    }
    let solves = seq.chooser.attainable().solves() - solves0;
    let mean = times.iter().sum::<f64>() / times.len() as f64;
    // On a shared machine a sample can lose the core for a scheduler slice (4 ms): those are
    // counted, and the mean is also given without them.
    let preempted: Vec<f64> = times.iter().cloned().filter(|&t| t > 1000.0).collect();
    let kept = times.len() - preempted.len();
    let mean_kept = (times.iter().sum::<f64>() - preempted.iter().sum::<f64>()) / kept as f64;
    times.sort_by(f64::total_cmp);
    let q = |p: f64| times[((times.len() - 1) as f64 * p) as usize];
    println!(
        "heading choice + current margin, realistic sequence of {} samples: mean {mean:.2} us, \
         median {:.2} us, p99 {:.1} us, max {:.0} us; {:.3} Clarabel solves per sample",
        times.len(),
        q(0.5),
        q(0.99),
        q(1.0),
        solves as f64 / times.len() as f64
    );
    println!(
        "  {} samples over 1 ms (preempted); mean of the others {mean_kept:.2} us; load average \
         {}",
        preempted.len(),
        std::fs::read_to_string("/proc/loadavg")
            .unwrap_or_default()
            .trim()
    );
}
