//! The checks' fast path ([`Track::passes`]) against the detailed checks
//! ([`Track::check_each`]):
//! on samples near every limit, with infinities and NaN, the two agree on every sample.

use super::*;
use kidym_runtime::Model;

/// A sample's joint values, rates and accelerations: the parts of its jets.
fn split(q: &[Jet; DOF]) -> ([f64; DOF], [f64; DOF], [f64; DOF]) {
    (q.map(|x| x.v), q.map(|x| x.d1), q.map(|x| x.d2))
}

/// Just enough of an arm for the checks: names (the detailed checks put them in reasons).
struct Names;

impl Model for Names {
    fn name(&self) -> &str {
        "names"
    }
    fn dof(&self) -> usize {
        DOF
    }
    fn coordinate_name(&self, _: usize) -> &str {
        "q"
    }
    fn drive_name(&self, _: usize) -> &str {
        "M"
    }
    fn inverse_dynamics(&self, _: f64, _: &[f64], _: &[f64], _: &[f64], _: &mut [f64]) {}
    fn kinetic_energy(&self, _: &[f64], _: &[f64]) -> f64 {
        0.0
    }
    fn potential_energy(&self, _: &[f64]) -> f64 {
        0.0
    }
    fn dissipated_power(&self, _: &[f64], _: &[f64]) -> f64 {
        0.0
    }
    fn external_power(&self, _: f64, _: &[f64], _: &[f64]) -> f64 {
        0.0
    }
}

impl ArmModel for Names {
    fn configuration_count(&self) -> usize {
        1
    }
    fn configuration_name(&self, _: usize) -> &str {
        "c"
    }
    fn wrist_twin(&self, _: usize) -> Option<usize> {
        None
    }
    fn ik_all(&self, _: &kidym_runtime::Pose<Jet>, _: &[[f64; 6]], _: &mut [Solution]) {}
    fn range(&self, _: usize) -> Option<(f64, f64)> {
        None
    }
    fn max_rate(&self, _: usize) -> Option<f64> {
        None
    }
    fn drive_bound(&self, _: usize) -> Option<f64> {
        None
    }
    fn motor(&self, _: usize) -> Option<Motor> {
        None
    }
}

/// xorshift64: the same samples on every run.
struct Rng(u64);

impl Rng {
    fn unit(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }
    /// `x` moved by up to `spread` either way, now and then infinite or NaN.
    fn near(&mut self, x: f64, spread: f64) -> f64 {
        match (self.unit() * 400.0) as u32 {
            0 => f64::NAN,
            1 => f64::INFINITY,
            2 => f64::NEG_INFINITY,
            _ => x + spread * (2.0 * self.unit() - 1.0),
        }
    }
}

#[test]
fn the_fast_path_passes_exactly_the_samples_the_detailed_checks_pass() {
    let ranges = [
        Some((-1.0, 1.0)),
        None,
        Some((0.45, 0.65)),
        None,
        Some((-3.0, 3.0)),
        None,
    ];
    let max_rates = [Some(2.0), Some(0.3), None, None, Some(0.5), None];
    let h = 0.01;
    let cx = Context {
        n: 101,
        h,
        twins: vec![None],
        motors: None,
        keep: false,
        duration: 1.0,
        limits: Limits::new(&ranges, &max_rates, &[None; DOF]),
        balance_tolerance: crate::BALANCE_TOLERANCE,
    };
    let mut rng = Rng(0x2545_f491_4f6c_dd1d);
    let mut passed = 0;
    // failures by reason: not finite, jump, kink, range, rate
    let mut failed = [0; 5];
    for case in 0..200_000 {
        let mut tr = Track::new(0, cx.n, false);
        tr.prev = core::array::from_fn(|_| 0.55 + 0.1 * (2.0 * rng.unit() - 1.0));
        tr.prev_rate = core::array::from_fn(|_| 0.4 * (2.0 * rng.unit() - 1.0));
        // accelerations over three decades, so that `h |q̈|` is on both sides of the kink
        // tolerance
        let scale = 10.0_f64.powf(-3.0 * rng.unit());
        tr.prev_acc = core::array::from_fn(|_| scale * (2.0 * rng.unit() - 1.0));
        // the next sample: mostly what the rates and accelerations explain, sometimes
        // more, near the jump and kink tolerances
        let q: [Jet; DOF] = core::array::from_fn(|i| {
            let (p, r, a) = (tr.prev[i], tr.prev_rate[i], tr.prev_acc[i]);
            let d2 = rng.near(a, 0.5 * scale);
            let d1 = rng.near(r + h * 0.5 * (a + d2), 1.2 * KINK_TOLERANCE);
            let v = rng.near(p + h * 0.5 * (r + d1), 1.05 * JUMP_TOLERANCE);
            Jet::new(v, d1, d2)
        });
        let k = case % 3;
        let parts = split(&q);
        let fast = tr.passes(&cx, k, (&parts.0, &parts.1, &parts.2));
        let detailed = tr.check_each(&Names, &cx, k, &q);
        assert_eq!(fast, detailed.is_ok(), "{q:?} at k = {k}: {detailed:?}");
        match detailed {
            Ok(()) => passed += 1,
            Err(Reason::NotFinite { .. }) => failed[0] += 1,
            Err(Reason::Jump { .. }) => failed[1] += 1,
            Err(Reason::Kink { .. }) => failed[2] += 1,
            Err(Reason::Range { .. }) => failed[3] += 1,
            Err(Reason::Rate { .. }) => failed[4] += 1,
            Err(other) => panic!("not a check before the dynamics: {other:?}"),
        }
    }
    // every outcome is well represented
    assert!(
        passed > 10_000 && failed.iter().all(|&n| n > 1_000),
        "{passed} passed; failed (not finite, jump, kink, range, rate): {failed:?}"
    );
}

#[test]
fn a_non_finite_drive_value_fails_with_or_without_a_bound() {
    let bounds = [Some(10.0), None, None, None, None, None];
    let cx = Context {
        n: 3,
        h: 0.5,
        twins: vec![None],
        motors: None,
        keep: false,
        duration: 1.0,
        limits: Limits::new(&[None; DOF], &[None; DOF], &bounds),
        balance_tolerance: crate::BALANCE_TOLERANCE,
    };
    let q = split(&[Jet::constant(0.1); DOF]);
    let q = (&q.0, &q.1, &q.2);
    for (i, bad) in [
        (1, f64::INFINITY),
        (2, f64::NEG_INFINITY),
        (0, f64::NAN),
        (3, f64::NAN),
    ] {
        let mut m = [1.0; DOF];
        m[i] = bad;
        let mut tr = Track::new(0, cx.n, false);
        let got = tr.step(&Names, &cx, 1, 0.5, q, 0, &m);
        assert!(
            matches!(got, Err(Reason::NotFinite { .. })),
            "drive {i} = {bad}: {got:?}"
        );
    }
    // over its bound, and within it
    let mut tr = Track::new(0, cx.n, false);
    let over = tr.step(
        &Names,
        &cx,
        1,
        0.5,
        q,
        0,
        &[11.0, 1e300, 0.0, 0.0, 0.0, 0.0],
    );
    assert!(matches!(over, Err(Reason::Drive { .. })), "{over:?}");
    let within = tr.step(
        &Names,
        &cx,
        1,
        0.5,
        q,
        0,
        &[-10.0, 1e300, 0.0, 0.0, 0.0, 0.0],
    );
    assert_eq!(within, Ok(()));
}
