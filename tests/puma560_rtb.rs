//! The PUMA 560 against the Robotics Toolbox for Python's own published expectations
//! (tests/test_DHRobot.py of petercorke/robotics-toolbox-python).

use std::f64::consts::{FRAC_PI_4, PI};

kidym::model!("models/puma560.toml");

const QN: [f64; 6] = [0.0, FRAC_PI_4, PI, 0.0, FRAC_PI_4, 0.0];

/// `actual` matches `expected` to the digits the toolbox gives (half a unit in the last).
fn assert_digits(actual: &[f64], expected: &[&str]) {
    for (a, e) in actual.iter().zip(expected) {
        let decimals = e.split('.').nth(1).map_or(0, str::len) as i32;
        let tol = 0.5 * 10f64.powi(-decimals) + 1e-12;
        let v: f64 = e.parse().unwrap();
        assert!(
            (a - v).abs() <= tol,
            "{a} vs {e} (tolerance {tol}); all: {actual:?}"
        );
    }
}

#[test]
fn gravity_load_at_qn() {
    let tau = puma560::rigid_body_dynamics(&QN, &[0.0; 6], &[0.0; 6]);
    assert_digits(&tau, &["0", "31.6399", "6.0351", "0", "0.0283", "0"]);
}

#[test]
fn rne_with_motor_inertia_and_friction_at_qn() {
    let tau = puma560::inverse_dynamics(0.0, &QN, &[1.0; 6], &[1.0; 6]);
    assert_digits(
        &tau,
        &[
            "32.4952", "60.867", "17.7436", "1.45452", "1.29911", "0.713781",
        ],
    );
}
