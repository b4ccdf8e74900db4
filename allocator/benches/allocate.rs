//! Allocation timing on the paper's aerostat (4 axes, 4 vectored propellers).
//!
//! Criterion measures each case; then, in the same run, a summary prints the median time per
//! call of each case (1001 samples of 20 calls) and the speed-up of the tuned, reused Clarabel
//! solver over a fresh default-settings Clarabel solve of the same problem.
//! Run: `cargo bench -p allocator --bench allocate`.

// `criterion_group!` generates an undocumented public function.
#![allow(missing_docs)]

use std::hint::black_box;
use std::time::Instant;

use allocator::{Allocator, Health, Mode, Settings};
use clarabel::solver::{DefaultSettings, DefaultSolver, IPSolver};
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

fn cases() -> Vec<Case> {
    let healthy = vec![Health::default(); 4];
    let mut v: Vec<Case> = Vec::new();
    let (mut a, h) = (allocator(true), healthy.clone());
    v.push((
        "pinv",
        Box::new(move || drop(black_box(a.allocate(Mode::Pinv, &SATURATED, &h)))),
    ));
    let (mut a, h) = (allocator(true), healthy.clone());
    v.push((
        "qp unsaturated (exact shortcut)",
        Box::new(move || drop(black_box(a.allocate(Mode::Qp, &UNSATURATED, &h)))),
    ));
    let (mut a, h) = (allocator(true), healthy.clone());
    v.push((
        "qp saturated (KKT shortcut)",
        Box::new(move || drop(black_box(a.allocate(Mode::Qp, &SATURATED, &h)))),
    ));
    let (mut a, h) = (allocator(false), healthy.clone());
    v.push((
        "qp saturated (Clarabel, reused, tuned)",
        Box::new(move || drop(black_box(a.allocate(Mode::Qp, &SATURATED, &h)))),
    ));
    let (mut a, h) = (allocator(true), stuck());
    v.push((
        "qp stuck propeller (KKT shortcut)",
        Box::new(move || drop(black_box(a.allocate(Mode::Qp, &SATURATED, &h)))),
    ));
    let (mut a, h) = (allocator(false), stuck());
    v.push((
        "qp stuck propeller (Clarabel, reused)",
        Box::new(move || drop(black_box(a.allocate(Mode::Qp, &SATURATED, &h)))),
    ));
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
    // The same saturated problem, solved by a fresh Clarabel solver with default settings.
    let problem = allocator(false).qp_problem(&SATURATED, &healthy).unwrap();
    v.push((
        "fresh default Clarabel solve",
        Box::new(move || {
            let settings = DefaultSettings {
                verbose: false,
                ..DefaultSettings::default()
            };
            let mut s = DefaultSolver::new(
                &problem.P,
                &problem.q,
                &problem.A,
                &problem.b,
                &problem.cones,
                settings,
            )
            .unwrap();
            s.solve();
            black_box(s.solution.status);
        }),
    ));
    v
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
    println!(
        "  speed-up, reused tuned solver vs fresh default solve: {:.1}x",
        get("fresh default Clarabel solve") / get("qp saturated (Clarabel, reused, tuned)")
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(30)
        .warm_up_time(std::time::Duration::from_millis(300))
        .measurement_time(std::time::Duration::from_secs(1));
    targets = bench
}

fn main() {
    benches();
    Criterion::default().configure_from_args().final_summary();
    // `cargo bench` passes `--bench`; `cargo test --all-targets` runs this binary without it,
    // to check that every case runs once, and then the timed summary is skipped.
    if std::env::args().any(|a| a == "--bench") {
        summary();
    }
}
