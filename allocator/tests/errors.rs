//! Bad input is refused with an error naming the field, never a panic or a NaN command.

mod common;

use allocator::{AllocError, Allocator, Mode, Settings};
use common::*;

#[test]
fn settings_reject_out_of_range_values() {
    let b = || Settings::builder(4, 4);
    assert!(matches!(
        Settings::builder(0, 4).build(),
        Err(AllocError::EmptyProblem { .. })
    ));
    assert_eq!(
        b().f_max(&[20.0, 0.0, 20.0, 20.0]).build(),
        Err(AllocError::FMax {
            propeller: 1,
            value: 0.0
        })
    );
    assert_eq!(
        b().f_max(&[20.0, 20.0, -1.0, 20.0]).build(),
        Err(AllocError::FMax {
            propeller: 2,
            value: -1.0
        })
    );
    assert!(matches!(
        b().f_max(&[20.0; 3]).build(),
        Err(AllocError::Length {
            field: "f_max",
            expected: 4,
            got: 3
        })
    ));
    assert_eq!(
        b().weights(&[1.0, f64::NAN, 1.0, 1.0])
            .build()
            .unwrap_err()
            .to_string(),
        "weights[1] = NaN: an axis weight must be finite and >= 0"
    );
    assert_eq!(
        b().weights(&[0.0; 4]).build(),
        Err(AllocError::WeightsAllZero)
    );
    assert_eq!(b().effort(0.0).build(), Err(AllocError::Effort(0.0)));
    assert_eq!(
        b().smoothness(-1.0).build(),
        Err(AllocError::Smoothness(-1.0))
    );
    assert_eq!(b().max_iter(0).build(), Err(AllocError::MaxIter));
    assert_eq!(b().tolerance(1.0).build(), Err(AllocError::Tolerance(1.0)));
}

#[test]
fn effectiveness_of_wrong_shape_or_non_finite_is_refused() {
    let s = Settings::builder(4, 4).build().unwrap();
    assert_refuses_bad_effectiveness(|t| Allocator::new(t, s.clone()));
}

#[test]
fn non_finite_demand_and_bad_health_are_errors_in_both_modes() {
    let mut a = paper_allocator();
    for mode in [Mode::Pinv, Mode::Qp] {
        assert_refuses_bad_demand(|d, h| a.allocate(mode, d, h));
        assert_refuses_bad_health(|h| a.allocate(mode, &[1.0, 0.0, 0.0, 0.0], h));
    }
    assert!(a.set_weights(&[1.0, 1.0, -2.0, 1.0]).is_err());
    assert_eq!(a.settings().weights(), &[1.0; 4]);
}

#[test]
fn huge_finite_demand_gives_finite_clipped_commands() {
    // 1e300 N is finite input: the commands must still be finite and within [0, f_max]
    // (or a NonFinite error), never NaN.
    let mut a = paper_allocator();
    for mode in [Mode::Pinv, Mode::Qp] {
        match a.allocate(mode, &[1e300, -1e300, 1e300, 1e300], &healthy()) {
            Ok(r) => {
                assert!(r.f_cmd.iter().all(|f| (0.0..=20.0).contains(f)));
                assert!(r.mu_cmd.iter().all(|m| m.is_finite()));
            }
            Err(e) => assert!(matches!(e, AllocError::NonFinite(_))),
        }
    }
}
