//! The qp allocator inside `AerostatFTC` keeps its Clarabel solver between samples: it builds
//! one at its first solver call and another only when the problem's structure changes (the set
//! of stuck propellers, whose angles leave the problem, or of floor cuts). Before the
//! architecture rework every sample that reached Clarabel built a fresh one.

use tools::ftc::{Ftc, Setting};

/// Builds over a 100 s run of the paper's schedule with `qp` and actuator compensation, told,
/// propeller 2 stuck at 0.7 rad from 20 s to 60 s when `stuck`.
fn builds(stuck: bool) -> i32 {
    let settings = [
        ("allocator", Setting::Item("qp")),
        ("compensation", Setting::Item("actuator")),
        ("fault_knowledge", Setting::Item("told")),
    ];
    let mut f = Ftc::new(&settings, 0.01).unwrap();
    for k in 0..10_000u32 {
        let t = f64::from(k) * 0.01;
        let mut faults = control::paper_faults(t);
        if stuck && (20.0..60.0).contains(&t) {
            faults[1].stuck = true;
            faults[1].mu_stuck = 0.7;
        }
        f.set_faults(&faults).unwrap();
        f.step().unwrap();
    }
    f.integer("alloc_solver_builds").unwrap()
}

#[test]
fn a_solver_is_built_once_per_problem_structure() {
    // The paper's offsets saturate the allocation during the climb, so Clarabel is called, and
    // the structure never changes: one solver for the whole run.
    assert_eq!(builds(false), 1);
    // Two changes of the stuck set (on at 20 s, off at 60 s): at most two more.
    let with_stuck = builds(true);
    assert!(
        (1..=3).contains(&with_stuck),
        "{with_stuck} solvers for three problem structures"
    );
}
