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

// ---------------------------------------------------------------------------------------
// The CSV files of tests/data/ (written by tests/data/gen_rtb.py from RTB 1.5.0).

/// The rows of `tests/data/<file>` as maps from column name to value.
struct Table {
    headers: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    fn read(file: &str) -> Table {
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/data")
            .join(file);
        let mut reader =
            csv::Reader::from_path(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let headers = reader
            .headers()
            .unwrap()
            .iter()
            .map(str::to_owned)
            .collect();
        let rows: Vec<Vec<f64>> = reader
            .records()
            .map(|r| {
                r.unwrap()
                    .iter()
                    .map(|x| x.parse().unwrap_or_else(|e| panic!("{file}: `{x}`: {e}")))
                    .collect()
            })
            .collect();
        assert!(!rows.is_empty(), "{file} has no rows");
        Table { headers, rows }
    }

    /// The columns `names` of row `row`, as an array.
    fn get<const N: usize>(&self, row: usize, names: [&str; N]) -> [f64; N] {
        names.map(|n| {
            let i = self
                .headers
                .iter()
                .position(|h| h == n)
                .unwrap_or_else(|| panic!("no column `{n}` in {:?}", self.headers));
            self.rows[row][i]
        })
    }
}

const Q: [&str; 6] = ["q1", "q2", "q3", "q4", "q5", "q6"];

/// Largest |difference| to RTB's drive values, N·m (README: 1.8e-14 measured).
const TORQUE_TOLERANCE: f64 = 3e-14;
/// Largest |difference| to RTB's positions, m (2.2e-16 measured: one ulp near 1 m).
const POSITION_TOLERANCE: f64 = 5e-16;
/// Largest |difference| to RTB's rotation matrices and quaternions (1.7e-15 measured).
const ROTATION_TOLERANCE: f64 = 3e-15;

/// Largest |a − b| over the arrays, asserting it is at most `tol`.
fn check_close(what: &str, row: usize, actual: &[f64], expected: &[f64], tol: f64) -> f64 {
    let diff = actual
        .iter()
        .zip(expected)
        .fold(0.0_f64, |m, (a, e)| m.max((a - e).abs()));
    assert!(
        diff <= tol,
        "{what}, row {row}: max |diff| {diff:e} > {tol:e}\n  kidym {actual:?}\n  RTB   {expected:?}"
    );
    diff
}

#[test]
fn rne_csv_inverse_and_rigid_body_dynamics() {
    let t = Table::read("puma560_rtb_rne.csv");
    assert_eq!(t.rows.len(), 216);
    let (mut worst_tau, mut worst_nf) = (0.0_f64, 0.0_f64);
    for row in 0..t.rows.len() {
        let q = t.get(row, Q);
        let qd = t.get(row, ["q1_v", "q2_v", "q3_v", "q4_v", "q5_v", "q6_v"]);
        let qdd = t.get(row, ["q1_a", "q2_a", "q3_a", "q4_a", "q5_a", "q6_a"]);
        let tau = t.get(row, ["tau1", "tau2", "tau3", "tau4", "tau5", "tau6"]);
        let tau_nf = t.get(
            row,
            [
                "tau_nf1", "tau_nf2", "tau_nf3", "tau_nf4", "tau_nf5", "tau_nf6",
            ],
        );
        let ours = puma560::inverse_dynamics(0.0, &q, &qd, &qdd);
        worst_tau = worst_tau.max(check_close(
            "inverse_dynamics",
            row,
            &ours,
            &tau,
            TORQUE_TOLERANCE,
        ));
        let ours = puma560::rigid_body_dynamics(&q, &qd, &qdd);
        worst_nf = worst_nf.max(check_close(
            "rigid_body_dynamics",
            row,
            &ours,
            &tau_nf,
            TORQUE_TOLERANCE,
        ));
    }
    eprintln!(
        "puma560_rtb_rne.csv, {} rows: max |diff| inverse_dynamics vs tau {worst_tau:.3e} N·m, \
         rigid_body_dynamics vs tau_nf {worst_nf:.3e} N·m",
        t.rows.len()
    );
}

#[test]
fn gravload_csv() {
    let t = Table::read("puma560_rtb_gravload.csv");
    assert_eq!(t.rows.len(), 53);
    let mut worst = 0.0_f64;
    for row in 0..t.rows.len() {
        let q = t.get(row, Q);
        let g = t.get(row, ["g1", "g2", "g3", "g4", "g5", "g6"]);
        let ours = puma560::rigid_body_dynamics(&q, &[0.0; 6], &[0.0; 6]);
        worst = worst.max(check_close(
            "gravity load",
            row,
            &ours,
            &g,
            TORQUE_TOLERANCE,
        ));
    }
    eprintln!(
        "puma560_rtb_gravload.csv, {} rows: max |diff| {worst:.3e} N·m",
        t.rows.len()
    );
}

#[test]
fn fkine_csv() {
    let t = Table::read("puma560_rtb_fkine.csv");
    assert_eq!(t.rows.len(), 204);
    let (mut worst_p, mut worst_r) = (0.0_f64, 0.0_f64);
    for row in 0..t.rows.len() {
        let q = t.get(row, Q);
        let p = t.get(row, ["x", "y", "z"]);
        let r = t.get(
            row,
            [
                "r11", "r12", "r13", "r21", "r22", "r23", "r31", "r32", "r33",
            ],
        );
        let pose = puma560::forward_kinematics(&q);
        worst_p = worst_p.max(check_close(
            "position",
            row,
            &pose.position,
            &p,
            POSITION_TOLERANCE,
        ));
        let ours: Vec<f64> = pose.rotation().iter().flatten().copied().collect();
        worst_r = worst_r.max(check_close("rotation", row, &ours, &r, ROTATION_TOLERANCE));
        // The quaternion too, up to its sign (RTB's has qw ≥ 0).
        let quat = t.get(row, ["qw", "qx", "qy", "qz"]);
        let sign = if pose.orientation[0] * quat[0] < 0.0 {
            -1.0
        } else {
            1.0
        };
        let ours = pose.orientation.map(|x| sign * x);
        worst_r = worst_r.max(check_close(
            "quaternion",
            row,
            &ours,
            &quat,
            ROTATION_TOLERANCE,
        ));
    }
    eprintln!(
        "puma560_rtb_fkine.csv, {} rows: max |diff| position {worst_p:.3e} m, rotation {worst_r:.3e}",
        t.rows.len()
    );
}
