//! `Aerostat::step` holds the command, faults and wind over the step (zero-order hold), takes
//! RK4 sub-steps of h_int and ends exactly at dt; it refuses NaN/infinite or out-of-range
//! faults, commands, wind and step lengths (naming the field) and then leaves the state as it
//! was. Parameters and faults survive a serde round trip.

mod common;

use std::f64::consts::PI;

use common::{fig3_command, on_propeller_1};
use plant::{
    actuate, rk4_step, Aerostat, Command, Faults, Params, PlantError, PropellerFault, State,
};

fn start() -> State {
    State {
        eta: [0.0, 0.0, -5.0, 0.2],
        nu: [1.0, 0.0, 0.0, 0.1],
    }
}

#[test]
fn step_takes_h_int_substeps_and_a_short_last_one() {
    // dt = 0.0125 with h_int = 0.005: two steps of 0.005 and one of 0.0025.
    let p = Params {
        h_int: 0.005,
        ..Params::default()
    };
    let faults = on_propeller_1(PropellerFault::thrust_offset(3.0));
    let wind = [1.0, 0.5, 0.0];
    let mut plant = Aerostat::new(p.clone(), start()).unwrap();
    let act = plant.step(&fig3_command(), &faults, &wind, 0.0125).unwrap();
    assert_eq!(
        act,
        actuate(&fig3_command(), &faults, &p),
        "held actuation is returned"
    );
    let mut s = start();
    for h in [0.005, 0.005, 0.0025] {
        s = rk4_step(&p, &s, &act.forces, &wind, h);
    }
    assert_close(plant.state(), &s);
}

/// Equal up to the rounding of the last sub-step length (0.0125 - 2 * 0.005 is not 0.0025
/// exactly).
fn assert_close(got: &State, want: &State) {
    for j in 0..4 {
        assert!(
            (got.eta[j] - want.eta[j]).abs() < 1e-15,
            "{got:?} vs {want:?}"
        );
        assert!(
            (got.nu[j] - want.nu[j]).abs() < 1e-15,
            "{got:?} vs {want:?}"
        );
    }
}

#[test]
fn whole_multiples_of_h_int_make_equal_substeps() {
    // dt = 0.01, h_int = 1e-3: ten steps of 1e-3 (0.01 / 1e-3 is 10 up to rounding, no sliver).
    let p = Params::default();
    let mut plant = Aerostat::new(p.clone(), start()).unwrap();
    let act = plant
        .step(&fig3_command(), &Faults::default(), &[0.0; 3], 0.01)
        .unwrap();
    let mut s = start();
    for _ in 0..10 {
        s = rk4_step(&p, &s, &act.forces, &[0.0; 3], 0.001);
    }
    assert_close(plant.state(), &s);
}

#[test]
fn step_shorter_than_h_int_is_one_rk4_step() {
    let p = Params::default();
    let mut plant = Aerostat::new(p.clone(), start()).unwrap();
    let act = plant
        .step(&fig3_command(), &Faults::default(), &[0.0; 3], 2.5e-4)
        .unwrap();
    assert_eq!(
        *plant.state(),
        rk4_step(&p, &start(), &act.forces, &[0.0; 3], 2.5e-4)
    );
}

#[test]
fn invalid_inputs_are_refused_and_leave_the_state() {
    let mut plant = Aerostat::new(Params::default(), start()).unwrap();
    let cmd = fig3_command();
    let ok = Faults::default();
    let calm = [0.0; 3];
    for dt in [0.0, -0.01, f64::NAN, f64::INFINITY] {
        let err = plant.step(&cmd, &ok, &calm, dt).unwrap_err();
        assert!(matches!(err, PlantError::InvalidStep { .. }), "{err}");
    }
    let bad_faults = [
        ("e", PropellerFault::efficiency_loss(1.5)),
        ("e", PropellerFault::efficiency_loss(-0.1)),
        ("e", PropellerFault::efficiency_loss(f64::NAN)),
        ("df", PropellerFault::thrust_offset(f64::NAN)),
        ("dmu", PropellerFault::angle_offset(f64::INFINITY)),
        ("mu_stuck", PropellerFault::angle_stuck(f64::NAN)),
    ];
    for (field, fault) in bad_faults {
        let mut faults = Faults::default();
        faults[2] = fault;
        let err = plant.step(&cmd, &faults, &calm, 0.01).unwrap_err();
        // Same error from the fault itself (compared as text: NaN != NaN).
        assert_eq!(fault.validate(2).unwrap_err().to_string(), err.to_string());
        match err {
            PlantError::InvalidFault {
                index: 2, field: f, ..
            } => assert_eq!(f, field),
            other => panic!("{other}"),
        }
    }
    let msg = PropellerFault::efficiency_loss(1.5)
        .validate(0)
        .unwrap_err()
        .to_string();
    assert!(
        msg.contains("`e`") && msg.contains("propeller 1") && msg.contains("1.5"),
        "{msg}"
    );
    let nan_cmd = Command {
        f: [1.0, f64::NAN, 1.0, 1.0],
        mu: [0.0; 4],
    };
    assert!(matches!(
        plant.step(&nan_cmd, &ok, &calm, 0.01),
        Err(PlantError::NonFiniteInput {
            field: "f",
            index: 1,
            ..
        })
    ));
    assert!(matches!(
        plant.step(&cmd, &ok, &[0.0, 0.0, f64::NAN], 0.01),
        Err(PlantError::NonFiniteInput {
            field: "wind",
            index: 2,
            ..
        })
    ));
    assert_eq!(*plant.state(), start());
    // Boundary values are valid: e = 0 and e = 1 (propeller dead), any finite angle.
    let edge = [PropellerFault {
        e: 1.0,
        dmu: 7.0,
        ..Default::default()
    }; 4];
    assert!(plant.step(&cmd, &edge, &calm, 0.01).is_ok());
}

#[test]
fn new_refuses_bad_parameters_and_states() {
    let err = Aerostat::new(
        Params {
            m: -1.0,
            ..Params::default()
        },
        State::default(),
    );
    assert!(matches!(
        err,
        Err(PlantError::InvalidParameter { field: "m", .. })
    ));
    let s = State {
        eta: [0.0, 0.0, 0.0, f64::NAN],
        nu: [0.0; 4],
    };
    let err = Aerostat::new(Params::default(), s).unwrap_err();
    assert!(
        matches!(err, PlantError::NonFiniteState { field: "psi", .. }),
        "{err}"
    );
    let mut plant = Aerostat::new(Params::default(), State::default()).unwrap();
    let s = State {
        eta: [0.0; 4],
        nu: [0.0, 0.0, f64::INFINITY, 0.0],
    };
    assert!(matches!(
        plant.try_set_state(s),
        Err(PlantError::NonFiniteState { field: "w", .. })
    ));
    plant.set_state(start());
    assert_eq!(*plant.state(), start());
}

#[test]
fn params_and_faults_round_trip_through_json() {
    let p = Params {
        buoyancy: 700.0,
        ..Params::default()
    };
    let json = serde_json::to_string(&p).unwrap();
    assert_eq!(serde_json::from_str::<Params>(&json).unwrap(), p);
    // Missing fields take the defaults; unknown ones are refused (typos do not pass silently).
    let partial: Params = serde_json::from_str(r#"{"m": 80.0}"#).unwrap();
    assert_eq!(
        partial,
        Params {
            m: 80.0,
            ..Params::default()
        }
    );
    assert!(serde_json::from_str::<Params>(r#"{"mass": 80.0}"#).is_err());
    let f = PropellerFault {
        df: 1.0,
        dmu: 0.1,
        e: 0.2,
        stuck: true,
        mu_stuck: PI / 6.0,
    };
    let json = serde_json::to_string(&f).unwrap();
    assert_eq!(serde_json::from_str::<PropellerFault>(&json).unwrap(), f);
}

#[test]
fn a_step_needing_more_than_1e7_substeps_is_refused_and_leaves_the_state() {
    // h_int = 1 us and dt = 100 s would take 1e8 RK4 steps (minutes of computation): refused
    // before any work, naming the count; a 1 s step (1e6 sub-steps) still runs.
    let params = Params {
        h_int: 1e-6,
        ..Params::default()
    };
    let mut plant = Aerostat::new(params, State::default()).unwrap();
    let before = *plant.state();
    let err = plant
        .step(&Command::default(), &Faults::default(), &[0.0; 3], 100.0)
        .unwrap_err();
    assert!(matches!(err, PlantError::TooManySubsteps { .. }), "{err}");
    assert!(err.to_string().contains("1.000e8"), "{err}");
    assert_eq!(*plant.state(), before);
}
