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

/// The true margin that judges the soak's windows, on the hand-derived case of the
/// reconfiguration tests: propeller 1 dead, a wind whose drag on the resting hull is 35 N.
/// With one propeller dead the zero-moment horizontal forces form a hexagon whose widest
/// directions reach 40 N (allocator tests, `one_dead_propeller`), and the best heading turns
/// one of them against the drag: margin 40 / 35. With no propeller dead the same wind is
/// attainable with more margin, and a wind of twice that drag (140 N) with none.
#[test]
fn the_true_margin_of_a_dead_propeller_in_a_35_n_drag_is_40_over_35() {
    let p = plant::Params::default();
    let wind_for = |drag: f64| [(drag / (0.5 * p.rho * p.cd_h * p.area_h)).sqrt(), 0.0, 0.0];
    let mut truth = tools::soak::TrueMargin::new().unwrap();
    let mut faults = plant::Faults::default();
    faults[0].e = 1.0;
    let m = truth.of(&faults, &wind_for(35.0)).unwrap();
    assert!(
        (m - 40.0 / 35.0).abs() < 1e-3,
        "margin {m}, expected {}",
        40.0 / 35.0
    );
    let healthy = truth
        .of(&plant::Faults::default(), &wind_for(35.0))
        .unwrap();
    assert!(healthy > m + 0.1, "healthy margin {healthy}");
    let strong = truth.of(&faults, &wind_for(140.0)).unwrap();
    assert!(
        strong < 1.0,
        "a 140 N drag with a dead propeller: margin {strong}"
    );
}

/// The replay hooks parse or say what they expected; a path may contain colons (the time is
/// after the last one).
#[test]
fn the_replay_hooks_parse_or_name_the_bad_value() {
    use tools::soak::Probe;
    let p = Probe::parse(Some("10:20:0.5"), Some("/tmp/a:b.bin:12.5"), None).unwrap();
    assert_eq!(p.trace, Some((10.0, 20.0, 0.5)));
    assert_eq!(
        p.save,
        Some((std::path::PathBuf::from("/tmp/a:b.bin"), 12.5))
    );
    for (trace, save) in [
        (Some("10:20"), None),
        (Some("20:10:1"), None),
        (Some("1:2:0"), None),
        (None, Some("/tmp/x.bin")),
        (None, Some("/tmp/x.bin:-1")),
        (None, Some(":5")),
    ] {
        let e = Probe::parse(trace, save, None).unwrap_err();
        assert!(e.starts_with("SOAK_"), "{e}");
    }
}
