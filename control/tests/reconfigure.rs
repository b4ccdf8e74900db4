//! Reconfiguration (issue 12): integral action against steady forces, the heading rule of
//! `yaw_mode = reconfigure` and its behaviour when nothing is attainable.
//!
//! The closed-loop cases take minutes in a debug build, so they are ignored there and
//! `cargo xtask test` runs them in release.
//!
//! The numbers come from the drag law and the attainable set's geometry:
//! - a steady wind `v` drags the resting hull with `F = 1/2 rho Cd_h A_h v^2` (plant's
//!   `aerodynamic`); the paper's proportional position loop (ki = 0) balances it with an offset
//!   `F / (M kp)`, the station-keeping preset's integrator with none;
//! - with propeller 1 dead the zero-moment horizontal forces form a hexagon whose widest
//!   directions are the body azimuths 45 and 225 degrees (40 N) and whose pure -x reach is
//!   20 sqrt(2) = 28.28 N (allocator tests, `one_dead_propeller`). A 35 N drag along +x needs
//!   35 N along -x: not attainable at heading 0, attainable (margin 40 / 35) at the headings
//!   whose body azimuth of the inertial 180-degree demand is 45 or 225 degrees: 135 or -45
//!   degrees; from heading 0 the nearer one is -45 degrees.

use std::f64::consts::PI;

use control::{
    ClosedLoop, Compensation, ControlError, ControllerSettings, FaultKnowledge, Gains, Mode,
    ReconfigureSettings, YawMode,
};
use plant::{Faults, Params, PropellerFault, State};

const DT: f64 = 0.01;

fn settings(yaw: YawMode, gains: Gains) -> ControllerSettings {
    ControllerSettings {
        allocator: Mode::Qp,
        compensation: Compensation::Actuator,
        fault_knowledge: FaultKnowledge::Told,
        yaw,
        gains,
        ..ControllerSettings::default()
    }
}

/// The wind speed whose drag on the resting hull is `force`.
fn wind_for_drag(force: f64) -> f64 {
    let p = Params::default();
    (force / (0.5 * p.rho * p.cd_h * p.area_h)).sqrt()
}

fn drag_of(v: f64) -> f64 {
    let p = Params::default();
    0.5 * p.rho * p.cd_h * p.area_h * v * v
}

/// Runs `seconds` toward `target` in `wind` with `faults`; returns the loop.
fn run(
    s: ControllerSettings,
    target: [f64; 4],
    faults: Faults,
    wind: [f64; 3],
    seconds: f64,
) -> ClosedLoop {
    let mut cl = ClosedLoop::new(Params::default(), State::default(), s).unwrap();
    for _ in 0..(seconds / DT).round() as usize {
        cl.advance(&target, &faults, &wind, DT).unwrap();
    }
    cl
}

fn position_error(cl: &ClosedLoop, target: &[f64; 4]) -> f64 {
    let eta = cl.plant().state().eta;
    (0..3)
        .map(|j| (eta[j] - target[j]).powi(2))
        .sum::<f64>()
        .sqrt()
}

fn angle_error(a: f64, b: f64) -> f64 {
    ((a - b + PI).rem_euclid(2.0 * PI) - PI).abs()
}

#[test]
#[ignore = "a closed-loop run of minutes in a debug build: `cargo xtask test` runs it in release (cargo test --release -p control --test reconfigure -- --ignored)"]
fn a_steady_wind_leaves_the_proportional_offset_with_the_paper_gains_and_none_with_the_preset() {
    let v = 3.0;
    let target = [0.0, 0.0, 0.0, 0.0];
    let wind = [v, 0.0, 0.0];
    let m = Params::default().mass_diag()[0];
    // Paper gains, no compensation (the observer would explain the drag as thrust offsets and
    // cancel it, issue 11): x offset F / (M kp) downwind (+x).
    let mut s = settings(YawMode::Fixed, Gains::default());
    s.compensation = Compensation::None;
    let paper = run(s, target, Faults::default(), wind, 300.0);
    let want = drag_of(v) / (m * Gains::default().kp[0]);
    let x = paper.plant().state().eta[0];
    assert!(
        (x - want).abs() <= 0.05 * want,
        "paper gains: x = {x} m, the proportional offset is {want} m"
    );
    // The preset: no steady error (0.2 m is the bound).
    let s = settings(YawMode::Fixed, Gains::station_keeping());
    let preset = run(s.clone(), target, Faults::default(), wind, 300.0);
    let e = position_error(&preset, &target);
    assert!(e < 0.2, "station preset: settled error {e} m");
    // ... also with reconfigure, which nothing here engages (margin far above 1.5).
    let s = settings(YawMode::Reconfigure, Gains::station_keeping());
    let rec = run(s, target, Faults::default(), wind, 300.0);
    let out = rec.last_output().unwrap();
    assert!(!out.reconfigured);
    assert!(
        out.attainable_margin.unwrap() > 1.5,
        "{:?}",
        out.attainable_margin
    );
    assert!(position_error(&rec, &target) < 0.2);
    assert!(angle_error(rec.plant().state().eta[3], 0.0) < 1e-3);
}

fn dead_first() -> Faults {
    let mut f = Faults::default();
    f[0] = PropellerFault {
        e: 1.0,
        ..PropellerFault::default()
    };
    f
}

/// Told, with the observer practically off (P = 1e-9 1/s): the paper's observer would take the
/// drag for thrust offsets (issue 11) and the margin would be computed for offsets that do not
/// exist; without it the integrators carry the drag, and the steady demand is the drag.
fn without_observer(mut s: ControllerSettings) -> ControllerSettings {
    s.observer.p = [1e-9; 4];
    s
}

#[test]
#[ignore = "a closed-loop run of minutes in a debug build: `cargo xtask test` runs it in release (cargo test --release -p control --test reconfigure -- --ignored)"]
fn a_dead_propeller_in_a_strong_wind_turns_to_the_hand_derived_heading_and_holds() {
    let target = [0.0, 0.0, 0.0, 0.0];
    let wind = [wind_for_drag(35.0), 0.0, 0.0];
    let s = without_observer(settings(YawMode::Reconfigure, Gains::station_keeping()));
    let cl = run(s, target, dead_first(), wind, 900.0);
    let out = cl.last_output().unwrap();
    let psi = cl.plant().state().eta[3];
    assert!(out.reconfigured, "the yaw setpoint must be given up");
    assert!(
        angle_error(psi, -PI / 4.0) < 0.05,
        "heading {} deg, want -45",
        psi.to_degrees()
    );
    let margin = out.attainable_margin.unwrap();
    assert!(
        (margin - 40.0 / 35.0).abs() < 0.02,
        "margin {margin}, want 40 / 35"
    );
    let e = position_error(&cl, &target);
    assert!(e < 0.5, "position error {e} m");
    // Fixed yaw: 28.28 N against 35 N, the aerostat is blown away.
    let s = without_observer(settings(YawMode::Fixed, Gains::station_keeping()));
    let fixed = run(s, target, dead_first(), wind, 900.0);
    let (e, yaw) = (
        position_error(&fixed, &target),
        fixed.plant().state().eta[3],
    );
    // 28.28 N of the 35 N at heading 0: it cannot hold both its position and its heading.
    assert!(
        e > 1.0 || yaw.abs() > 0.1,
        "fixed: error {e} m, yaw {yaw} rad"
    );
}

/// Three propellers stuck, one of them with a positive offset (a floor of 3 N along its stuck
/// line) that the single free propeller cannot cancel at zero yaw moment: zero force is not
/// attainable at any heading (a soak fault set, seed 2022, t = 2520 s). The margin the
/// controller reports is that of its *believed* steady demand (the paper's observer's offsets,
/// the integrators' force), which now and then points where the floor pushes and is
/// attainable there (measured 2026-12-25: margin 0 in 68 / 76 / 66 % of the samples at
/// heading rates 0.1 / 0.25 / 0.5 rad/s, and 2.89 at the last sample with 0.5), so the
/// report is checked sample by sample: every sample whose margin is 0 says `reconfigured`, and
/// those are most of the run.
#[test]
#[ignore = "a closed-loop run of minutes in a debug build: `cargo xtask test` runs it in release (cargo test --release -p control --test reconfigure -- --ignored)"]
fn a_demand_attainable_at_no_heading_holds_a_heading_and_reports_it() {
    let mut f = Faults::default();
    let stuck = |df: f64, mu: f64| PropellerFault {
        df,
        stuck: true,
        mu_stuck: mu,
        ..PropellerFault::default()
    };
    f[0] = stuck(-3.32, -1.26);
    f[1] = stuck(-1.27, -0.75);
    f[2] = stuck(3.05, 2.15);
    f[3] = PropellerFault {
        df: 0.74,
        e: 0.11,
        ..PropellerFault::default()
    };
    let target = [10.0, -5.0, 5.0, 0.5];
    let s = settings(YawMode::Reconfigure, Gains::station_keeping());
    let mut cl = ClosedLoop::new(Params::default(), State::default(), s).unwrap();
    let (mut last, mut last_step, mut reversals) = (None::<f64>, 0.0f64, 0);
    let (n, mut unattainable) = ((200.0 / DT) as usize, 0);
    for _ in 0..n {
        cl.advance(&target, &f, &[0.0; 3], DT).unwrap();
        let out = cl.last_output().unwrap();
        assert!(out.psi_cmd.is_finite() && out.attainable_margin.unwrap().is_finite());
        if out.attainable_margin == Some(0.0) {
            assert!(out.reconfigured, "margin 0 at {} s not reported", cl.time());
            unattainable += 1;
        }
        if let Some(p) = last {
            let step = plant::wrap_angle(out.psi_cmd - p);
            if step * last_step < 0.0 {
                reversals += 1;
            }
            if step != 0.0 {
                last_step = step;
            }
        }
        last = Some(out.psi_cmd);
    }
    assert!(
        2 * unattainable > n,
        "margin 0 in only {unattainable} of {n} samples"
    );
    assert!(
        reversals <= 10,
        "the heading command reversed {reversals} times in 200 s"
    );
}

#[test]
fn reconfiguration_settings_are_range_checked() {
    type Spoil = fn(&mut ReconfigureSettings);
    let cases: [(Spoil, &str); 9] = [
        (|s| s.enter_margin = 0.9, "reconfigure_enter_margin"),
        (|s| s.exit_margin = 1.1, "reconfigure_exit_margin"),
        (|s| s.heading_rate = 0.0, "heading_rate_max"),
        (|s| s.demand_tau = f64::NAN, "reconfigure_demand_tau"),
        (|s| s.stalemate_time = -1.0, "stalemate_time"),
        (|s| s.arrival_radius = f64::INFINITY, "arrival_radius"),
        (|s| s.yaw_priority = 0.5, "reconfigure_yaw_priority"),
        (
            |s| s.correction_force = -1.0,
            "reconfigure_correction_force",
        ),
        (
            |s| s.correction_force = f64::NAN,
            "reconfigure_correction_force",
        ),
    ];
    for (spoil, name) in cases {
        let mut s = settings(YawMode::Reconfigure, Gains::station_keeping());
        spoil(&mut s.reconfigure);
        match s.validate() {
            Err(ControlError::Setting { field, .. }) => assert_eq!(field, name),
            other => panic!("{name}: {other:?}"),
        }
    }
}

/// Runs the soak schedule's episode: the setpoint set at `t_setpoint`, the fault set that
/// appears at `t_fault` (the one before it until then), the schedule's wind; the aerostat at
/// rest on the previous setpoint at `t_setpoint`; returns the position error `hold` seconds
/// after `t_fault`, and the episode's fault set.
fn soak_episode(t_setpoint: f64, t_fault: f64, hold: f64, s: &ControllerSettings) -> (f64, Faults) {
    use control::scenario::{SoakKnobs, SoakSchedule};
    let mut schedule = SoakSchedule::new(2022, SoakKnobs::default());
    let (mut before, mut episode_faults) = (Faults::default(), Faults::default());
    let (mut previous, mut target) = ([0.0; 4], [0.0; 4]);
    let step = SoakSchedule::STEP;
    for k in 0..=(t_fault / step).round() as u64 {
        let t = k as f64 * step;
        let e = schedule.events(k);
        if let Some(f) = e.faults {
            if t < t_fault - 1e-6 {
                before = f;
            } else {
                episode_faults = f;
            }
        }
        if let Some(p) = e.target {
            if t <= t_setpoint + 1e-6 {
                previous = target;
                target = p;
            }
        }
    }
    let start = State {
        eta: previous,
        ..State::default()
    };
    let mut cl = ClosedLoop::new(Params::default(), start, s.clone()).unwrap();
    let n = ((t_fault + hold - t_setpoint) / DT).round() as usize;
    for k in 0..n {
        let t = t_setpoint + k as f64 * DT;
        let f = if t < t_fault { before } else { episode_faults };
        cl.advance(&target, &f, &schedule.wind(t), DT).unwrap();
    }
    (position_error(&cl, &target), episode_faults)
}

/// The snapshot case: the soak's episode at 68 580 s (seed 2022, default knobs): the setpoint
/// set at 68 400 s, then propellers 2 and 3 stuck (3 with a thrust offset of +1.28 N: at its
/// floor it still pushes 1.28 N along its stuck line) and propeller 4 at a loss of 0.43, in a
/// wind of about 2 m/s. The propellers that can still push against the demand make a yaw
/// moment that the fixed heading must cancel: the paper's loop ends the 300 s about 20 m off
/// (the 24 h soak: 36 m). With `reconfigure` and no oracle (`estimated`), within 2 m.
#[test]
#[ignore = "a closed-loop run of minutes in a debug build: `cargo xtask test` runs it in release (cargo test --release -p control --test reconfigure -- --ignored)"]
fn the_soak_snapshot_of_two_stuck_propellers_reaches_its_setpoint_with_reconfigure() {
    let estimated = |yaw, gains| ControllerSettings {
        fault_knowledge: FaultKnowledge::Estimated,
        ..settings(yaw, gains)
    };
    let (e, faults) = soak_episode(
        68_400.0,
        68_580.0,
        300.0,
        &estimated(YawMode::Reconfigure, Gains::station_keeping()),
    );
    let stuck: Vec<usize> = (0..4).filter(|&i| faults[i].stuck).collect();
    assert_eq!(stuck, [1, 2], "the episode's fault set: {faults:?}");
    assert!(faults[2].df > 1.0 && faults[3].e > 0.4);
    assert!(
        e < 2.0,
        "reconfigure: {e} m from the setpoint 300 s after the faults"
    );
    let (fixed, _) = soak_episode(
        68_400.0,
        68_580.0,
        300.0,
        &estimated(YawMode::Fixed, Gains::default()),
    );
    assert!(
        fixed > 10.0,
        "the paper's loop held it ({fixed} m): not the stalemate"
    );
}

/// A told case of the same kind: the episode at 7 920 s (two stuck, both with positive
/// offsets), with the fault knowledge told: the paper's loop ends 13 m off, `reconfigure`
/// within 2 m. Told without the paper's observer (the integrators carry the offsets, as in
/// the dead-propeller test): with it, in this wind and with two stuck propellers, its `d_hat`
/// swings over +-20 N (traced 2026-12-25), the margins are computed for faults that do not
/// exist, and the error swings between 0.1 and 75 m over the 300 s (at 0.25 and 0.5 rad/s), so
/// the endpoint was chance; without it the error is 0.02 m at 300 s at 0.1, 0.25 and 0.5
/// rad/s.
#[test]
#[ignore = "a closed-loop run of minutes in a debug build: `cargo xtask test` runs it in release (cargo test --release -p control --test reconfigure -- --ignored)"]
fn a_told_soak_episode_of_two_stuck_propellers_reaches_its_setpoint_with_reconfigure() {
    let (e, faults) = soak_episode(
        7_800.0,
        7_920.0,
        300.0,
        &without_observer(settings(YawMode::Reconfigure, Gains::station_keeping())),
    );
    assert_eq!((0..4).filter(|&i| faults[i].stuck).count(), 2);
    assert!(
        e < 2.0,
        "reconfigure: {e} m from the setpoint 300 s after the faults"
    );
    let (fixed, _) = soak_episode(
        7_800.0,
        7_920.0,
        300.0,
        &settings(YawMode::Fixed, Gains::default()),
    );
    assert!(fixed > 5.0, "the paper's loop held it ({fixed} m)");
}

/// The yaw priority (module docs of `control::reconfigure`): the soak's episode at 25 020 s
/// (seed 2022), propellers 2 and 3 stuck (at -1.14 and 2.94 rad) in a wind of about 2.4 m/s,
/// from rest on the setpoint of 24 900 s. The rule turns the heading by about 1.6 rad; with
/// equal allocation weights the least-squares compromise gives the yaw moment up for the
/// unattainable force the PID asks as the hull drifts, the heading never turns and the hull
/// stalls tens of metres off (39 m in the soak). With the yaw moment's weight multiplied by
/// the default priority the hull turns and holds: within the 5 m of drift over the
/// 180 s the fault set lasts, and within 1 m at its end. Both at the heading rate the episode
/// was traced with, 0.1 rad/s: at 0.25 rad/s (measured; the default is 0.5) the hull turns
/// before the drift builds and equal weights hold it too (0.07 mm), so the contrast needs the
/// slower turn.
#[test]
#[ignore = "a closed-loop run of minutes in a debug build: `cargo xtask test` runs it in release (cargo test --release -p control --test reconfigure -- --ignored)"]
fn with_yaw_priority_two_stuck_propellers_in_wind_turn_the_hull_and_hold() {
    let estimated = |yaw_priority| {
        let mut s = ControllerSettings {
            fault_knowledge: FaultKnowledge::Estimated,
            ..settings(YawMode::Reconfigure, Gains::station_keeping())
        };
        s.reconfigure.yaw_priority = yaw_priority;
        s.reconfigure.heading_rate = 0.1;
        s
    };
    let (e, faults) = soak_episode(
        24_900.0,
        25_020.0,
        180.0,
        &estimated(control::reconfigure::DEFAULT_YAW_PRIORITY),
    );
    let stuck: Vec<usize> = (0..4).filter(|&i| faults[i].stuck).collect();
    assert_eq!(stuck, [1, 2], "the episode's fault set: {faults:?}");
    assert!(e < 1.0, "with the yaw priority: {e} m off after 180 s");
    let (equal, _) = soak_episode(24_900.0, 25_020.0, 180.0, &estimated(1.0));
    assert!(
        equal > 10.0,
        "equal weights held it ({equal} m): not the stalemate"
    );
}

/// The hexagon of the two tests below: propeller 1 dead, and settings without the correction
/// reserve, because their margins are derived for the steady demand alone (the reserve's own
/// tests are `the_reserve_margin_is_...` and `a_steady_demand_without_...`).
fn dead_propeller_hexagon() -> (Params, ReconfigureSettings, [allocator::Health; 4]) {
    let settings = ReconfigureSettings {
        correction_force: 0.0,
        ..ReconfigureSettings::default()
    };
    let mut health = [allocator::Health::default(); 4];
    health[0].e = 1.0;
    (Params::default(), settings, health)
}

/// The heading rule once arrived (module docs of `control::reconfigure`), on the hexagon of
/// propeller 1 dead (this file's header): a steady demand of 30 N along inertial -x has margin
/// 40 / 30 = 1.33 at heading -45 degrees (body azimuth 225) and 20 sqrt(2) / 30 = 0.94 at the
/// setpoint's heading 0, so the rule is engaged. A heading demand of 30 N toward inertial 60
/// degrees (a transient of the PID) is best served at the headings 60 - 45 = 15 or 60 - 225 =
/// -165 degrees; the nearer from -45 and from 0 degrees is 15. Within the arrival radius at
/// -45 degrees (margin 1.33 >= enter_margin 1.2) the command stays at -45; at heading 0
/// (margin 0.94), or at -45 but 10 m from the target, it turns toward 15 degrees at
/// `heading_rate` (at the default 0.5 rad/s the 60 or 45 degrees take 2.1 or 1.6 s; 30 s
/// leaves time for the chooser's table).
#[test]
fn arrived_at_a_heading_that_holds_the_steady_demand_the_rule_keeps_it() {
    use control::reconfigure::{Inputs, Reconfiguration};
    let (nominal, settings, health) = dead_propeller_hexagon();
    let a = 60f64.to_radians();
    let run = |psi0: f64, eta: [f64; 4]| {
        let mut r = Reconfiguration::new(&nominal).unwrap();
        let mut state = control::ReconfigureState {
            psi_cmd: Some(psi0),
            demand: [30.0 * a.cos(), 30.0 * a.sin(), 0.0],
            engaged: true,
            fed: true,
            target: [0.0; 3],
            ..Default::default()
        };
        let setpoint = [0.0; 4];
        let mut last = None;
        for _ in 0..(30.0 / DT) as usize {
            let x = Inputs {
                setpoint: &setpoint,
                eta: &eta,
                steady: [-30.0, 0.0, 0.0, 0.0],
                health: &health,
                ts: DT,
            };
            last = Some(r.update(&settings, &mut state, &x).unwrap());
        }
        last.unwrap()
    };
    let (m_best, m_zero) = (40.0 / 30.0, 20.0 * 2f64.sqrt() / 30.0);
    let at = [0.5, -0.5, 0.0, 0.0];
    let held = run(-PI / 4.0, at);
    assert_eq!(held.psi_cmd, -PI / 4.0, "arrived, margin {m_best}: held");
    assert!((held.margin - m_best).abs() < 1e-3, "{}", held.margin);
    assert!(held.engaged && !held.stalemate && held.near);
    let turned = run(0.0, at);
    assert!(
        angle_error(turned.psi_cmd, 15f64.to_radians()) < 0.01,
        "arrived at margin {m_zero}: {} deg, want 15",
        turned.psi_cmd.to_degrees()
    );
    let far = run(-PI / 4.0, [10.0, 0.0, 0.0, 0.0]);
    assert!(
        angle_error(far.psi_cmd, 15f64.to_radians()) < 0.01,
        "10 m away: {} deg, want 15",
        far.psi_cmd.to_degrees()
    );
    assert!(!far.near);
}

/// A stalemate stays latched until the setpoint moves: arriving stops its timer but keeps
/// the rule engaged, so the heading that brought the aerostat back is held instead of
/// handing the yaw back to `psi_c`. The dead-propeller hexagon of the test above: a 5 N
/// steady demand along -x has a margin of at least 20 sqrt 2 / 5 = 5.7 at every heading
/// (above `exit_margin`, so only a stalemate engages the rule), and a 100 N heading demand
/// toward 60 degrees is attainable at no heading (at most 40 N along any direction: margin
/// 0.4), best served at 60 - 45 = 15 degrees. 10 m away and not closing, the stalemate is
/// declared after `stalemate_time` (20 s) and the command turns to 15 degrees; arrived, the
/// stalemate stays and the command stays exactly where it was (the code before 2026-12-25
/// cleared the stalemate there, disengaged and turned back to 0); a new setpoint clears it,
/// the rule disengages and the command returns to the setpoint's yaw.
#[test]
fn a_stalemate_stays_latched_on_arrival_until_the_setpoint_moves() {
    use control::reconfigure::{Inputs, Reconfiguration, Reconfigured};
    let (nominal, settings, health) = dead_propeller_hexagon();
    let a = 60f64.to_radians();
    let mut r = Reconfiguration::new(&nominal).unwrap();
    let mut state = control::ReconfigureState {
        psi_cmd: Some(0.0),
        demand: [100.0 * a.cos(), 100.0 * a.sin(), 0.0],
        fed: true,
        target: [0.0; 3],
        ..Default::default()
    };
    let mut run = |seconds: f64, setpoint: [f64; 4], eta: [f64; 4]| -> Vec<Reconfigured> {
        (0..(seconds / DT) as usize)
            .map(|_| {
                let x = Inputs {
                    setpoint: &setpoint,
                    eta: &eta,
                    steady: [-5.0, 0.0, 0.0, 0.0],
                    health: &health,
                    ts: DT,
                };
                r.update(&settings, &mut state, &x).unwrap()
            })
            .collect()
    };
    let far = run(40.0, [0.0; 4], [10.0, 0.0, 0.0, 0.0]);
    let declared = far.iter().position(|o| o.stalemate).expect("a stalemate");
    let t = declared as f64 * DT;
    assert!(
        (t - settings.stalemate_time).abs() < 0.1,
        "declared at {t} s"
    );
    assert!(far[..declared]
        .iter()
        .all(|o| !o.engaged && o.psi_cmd == 0.0));
    let last = far.last().unwrap();
    assert!(last.engaged && !last.near);
    assert!(
        angle_error(last.psi_cmd, 15f64.to_radians()) < 0.01,
        "after the stalemate: {} deg, want 15",
        last.psi_cmd.to_degrees()
    );
    let psi_held = last.psi_cmd;
    let arrived = run(30.0, [0.0; 4], [0.5, -0.5, 0.0, 0.0]);
    for o in &arrived {
        assert!(o.stalemate && o.engaged && o.near);
        assert_eq!(o.psi_cmd, psi_held, "arrived: the heading is held");
        assert!(o.margin >= settings.enter_margin, "{}", o.margin);
    }
    let moved = run(30.0, [0.5, -0.5, 0.0, 0.0], [0.5, -0.5, 0.0, 0.0]);
    assert!(moved.iter().all(|o| !o.stalemate && !o.engaged));
    assert_eq!(
        moved.last().unwrap().psi_cmd,
        0.0,
        "back to the setpoint's yaw"
    );
}

/// Propellers 1 and 2 stuck horizontal (`mu = pi/2`: all their thrust in `f_iH >= 0`), 3
/// and 4 healthy, no offsets. At zero yaw moment (`sum f_iH = 0`, eq 4's last row) with
/// `S = f_1H + f_2H` in [0, 40] N: `Fx = sqrt 2 S >= 0` and `|Fy| <= min(28.28,
/// 56.57 - Fx)`: the pentagon (0, +-28.28), (28.28, +-28.28), (56.57, 0), a wedge at the
/// origin with nothing along -x. For `D_s = (20, 0)` at heading 0: margin 56.57 / 20 =
/// 2.83; the worst of the eight 10 N probes is at +-45 degrees, `(20 + 7.07, +-7.07)` on the
/// edge `|Fy| = 56.57 - Fx`: `40 sqrt 2 / (20 + 10 sqrt 2)` = 1.657. For `D_s = (5, 0)`
/// the probe `(-5, 0)` is outside (margin 0), and at heading pi every probe of `(20, 0)` is
/// (body `-x`).
fn the_horizontal_stuck_pair() -> [allocator::Health; 4] {
    let mut health = [allocator::Health::default(); 4];
    health[0].stuck = Some(PI / 2.0);
    health[1].stuck = Some(PI / 2.0);
    health
}

#[test]
fn the_reserve_margin_is_the_worst_probe_of_a_wedge() {
    use control::reconfigure::Reconfiguration;
    let mut r = Reconfiguration::new(&Params::default()).unwrap();
    let health = the_horizontal_stuck_pair();
    let steady = [20.0, 0.0, 0.0, 0.0];
    let margin = r.steady_margin(&steady, 0.0, &health).unwrap();
    assert!((margin - 2.0 * 2f64.sqrt()).abs() < 1e-3, "{margin}");
    let reserve = r.reserve_margin(&steady, 0.0, &health, 10.0).unwrap();
    let want = 40.0 * 2f64.sqrt() / (20.0 + 10.0 * 2f64.sqrt());
    assert!((reserve - want).abs() < 1e-3, "{reserve}, want {want}");
    let weak = [5.0, 0.0, 0.0, 0.0];
    let none = r.reserve_margin(&weak, 0.0, &health, 10.0).unwrap();
    assert!(none.abs() < 1e-6, "{none}");
    let none = r.reserve_margin(&steady, PI, &health, 10.0).unwrap();
    assert!(none.abs() < 1e-6, "{none}");
    assert_eq!(
        r.reserve_margin(&weak, 0.0, &health, 0.0).unwrap(),
        f64::INFINITY
    );
    // A recomputed value is the cached one (the cache keeps four keys; nine more evict it).
    for k in 1..=9 {
        r.reserve_margin(&steady, 0.1 * k as f64, &health, 10.0)
            .unwrap();
    }
    let again = r.reserve_margin(&steady, 0.0, &health, 10.0).unwrap();
    assert!((again - reserve).abs() < 1e-6, "{again} vs {reserve}");
}

/// The wedge above with `D_s = (5, 0)`: its margin at `psi_c = 0` is 56.57 / 5 = 11.3, above
/// `exit_margin`, so without the reserve the rule stays disengaged; the reserve margin is 0
/// (no force along -x), so with it the rule engages on the first sample. The reported
/// `attainable_margin` is the margin of `D_s` either way.
#[test]
fn a_steady_demand_without_a_correction_reserve_engages_the_rule() {
    use control::reconfigure::{Inputs, Reconfiguration};
    let health = the_horizontal_stuck_pair();
    let run = |settings: &ReconfigureSettings| {
        let mut r = Reconfiguration::new(&Params::default()).unwrap();
        let mut state = control::ReconfigureState::default();
        let x = Inputs {
            setpoint: &[0.0; 4],
            eta: &[0.0; 4],
            steady: [5.0, 0.0, 0.0, 0.0],
            health: &health,
            ts: DT,
        };
        r.update(settings, &mut state, &x).unwrap()
    };
    let with = run(&ReconfigureSettings::default());
    let without = run(&ReconfigureSettings {
        correction_force: 0.0,
        ..ReconfigureSettings::default()
    });
    assert!(with.engaged, "no correction along -x: engaged");
    assert!(!without.engaged, "margin 11.3 alone: disengaged");
    for o in [with, without] {
        assert!((o.margin - 8.0 * 2f64.sqrt()).abs() < 1e-3, "{}", o.margin);
    }
}
