//! A short soak of `AerostatFTC` (the `soak` tool: the seeded soak schedule of faults, wind and
//! setpoints, qp) keeps every output finite, every command within its limits and the resident
//! set bounded; the schedule's events come at the periods it declares (a fault set every
//! 180 s, a setpoint every 300 s).

#[test]
fn a_short_soak_keeps_outputs_finite_commands_feasible_and_memory_bounded() {
    // 400 s (about 20 s in a debug build): fault sets at 0, 180 and 360 s, one setpoint change
    // (at 300 s), memory sampled every 40 s; `soak` itself returns an error on the first
    // violated check. `cargo xtask soak` runs 24 h in release.
    let report = tools::soak::soak(400.0, 7, 40.0).unwrap_or_else(|e| panic!("soak: {e}"));
    tools::soak::print_report(&report);
    assert_eq!(report.fault_changes, 3);
    assert_eq!(report.setpoint_changes, 1);
    assert_eq!(report.rss.len(), 10);
    assert!(report.max_error.is_finite() && report.rms_settled_error.is_finite());
}

#[test]
fn a_misspelt_argument_is_refused_not_ignored() {
    let args = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    let e = tools::soak::parse_args(&args(&["60", "1", "1", "0", "0", "actuater"])).unwrap_err();
    assert!(e.contains("none, force, actuator"), "{e}");
    assert!(tools::soak::parse_args(&args(&["sixty"])).is_err());
    let (s, seed, o) =
        tools::soak::parse_args(&args(&["60", "3", "0.5", "0", "0", "actuator"])).unwrap();
    assert_eq!((s, seed, o.knobs.wind), (60.0, 3, 0.5));
    assert_eq!(o.compensation, control::Compensation::Actuator);
}
