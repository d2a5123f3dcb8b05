//! Composite Simpson quadrature on equally spaced samples of an exactly known integrand, and
//! the sample times it is taken at.
//!
//! The comparison (`kidym-compare`) samples the drive powers `M_i(t) q̇_i(t)` exactly (joint
//! rates come from jets, not from differences), so the only error of the work is the
//! quadrature's. Composite
//! Simpson on `n` samples (`n − 1` intervals, an even number) has order 4: for an integrand
//! with a continuous fourth derivative the error is `−(b − a) h⁴ f⁗(ξ) / 180`, so halving
//! the step divides it by 16 ([`simpson`]'s example shows it).
//!
//! Nothing here allocates: these functions work without `std`.

/// The weight of sample `k` of `n` in composite Simpson, in units of `h/3`: 1 at both ends,
/// 4 at odd and 2 at even inner indices. `n` must be odd (an even number of intervals).
///
/// ```
/// use kidym_runtime::quadrature::simpson_factor;
/// let w: Vec<f64> = (0..5).map(|k| simpson_factor(k, 5)).collect();
/// assert_eq!(w, [1.0, 4.0, 2.0, 4.0, 1.0]);
/// ```
#[inline]
pub fn simpson_factor(k: usize, n: usize) -> f64 {
    if k == 0 || k + 1 == n {
        1.0
    } else if k % 2 == 1 {
        4.0
    } else {
        2.0
    }
}

/// The integral of the samples `f` taken at spacing `h`, by composite Simpson (order 4).
///
/// With an odd number of samples this is the plain composite rule. With an even number
/// (≥ 4) the last interval is integrated by the three-point rule through the last three
/// samples, `h/12 (−f₋₃ + 8 f₋₂ + 5 f₋₁)` (one interval with an `O(h⁴)` error, so the order
/// stays 4, but cubics are no longer exact); two samples give the trapezoid, fewer give 0.
///
/// ```
/// use kidym_runtime::quadrature::simpson;
/// // ∫₀^π sin t dt = 2; the error shrinks 16-fold as the step halves.
/// let sampled = |n: usize| {
///     let h = core::f64::consts::PI / (n - 1) as f64;
///     let f: Vec<f64> = (0..n).map(|k| (k as f64 * h).sin()).collect();
///     simpson(&f, h) - 2.0
/// };
/// let (e1, e2) = (sampled(11), sampled(21));
/// assert!((e1 / e2 - 16.0).abs() < 0.2, "{}", e1 / e2);
/// // exact for cubics
/// let f: Vec<f64> = (0..5).map(|k| (k as f64).powi(3)).collect();
/// assert_eq!(simpson(&f, 1.0), 64.0);
/// ```
pub fn simpson(f: &[f64], h: f64) -> f64 {
    let n = f.len();
    match n {
        0 | 1 => 0.0,
        2 => 0.5 * h * (f[0] + f[1]),
        _ if n % 2 == 1 => {
            let s: f64 = f
                .iter()
                .enumerate()
                .map(|(k, &x)| simpson_factor(k, n) * x)
                .sum();
            s * h / 3.0
        }
        _ => simpson(&f[..n - 1], h) + h / 12.0 * (-f[n - 3] + 8.0 * f[n - 2] + 5.0 * f[n - 1]),
    }
}

/// The running integral of the samples `f` at spacing `h`: `out[k] = ∫ from t₀ to t_k`,
/// consistent with [`simpson`].
///
/// At even indices it is composite Simpson over `[t₀, t_k]` (so the last entry equals
/// [`simpson`] of all samples when their number is odd); at an odd index `k` it is the
/// Simpson value at `k − 1` plus the integral over `[t_{k−1}, t_k]` of the parabola through
/// samples `k − 1, k, k + 1`, `h/12 (5 f_{k−1} + 8 f_k − f_{k+1})` (through `k − 2, k − 1, k`
/// at the very end of an even number of samples). Every entry has the order-4 error.
/// `out` must be as long as `f`.
///
/// ```
/// use kidym_runtime::quadrature::{cumulative_simpson, simpson};
/// let f: Vec<f64> = (0..7).map(|k| (k as f64).powi(2)).collect(); // t² at t = 0..6
/// let mut c = [0.0; 7];
/// cumulative_simpson(&f, 1.0, &mut c);
/// for (k, c) in c.iter().enumerate() {
///     assert!((c - (k as f64).powi(3) / 3.0).abs() < 1e-12); // exact for parabolas
/// }
/// assert_eq!(c[6], simpson(&f, 1.0));
/// ```
pub fn cumulative_simpson(f: &[f64], h: f64, out: &mut [f64]) {
    let n = f.len();
    assert!(
        out.len() >= n,
        "cumulative_simpson: `out` is shorter than `f`"
    );
    if n == 0 {
        return;
    }
    out[0] = 0.0;
    if n == 2 {
        out[1] = 0.5 * h * (f[0] + f[1]);
        return;
    }
    let mut even = 0.0; // Simpson over [t₀, t_{2m}]
    let mut k = 1;
    while k < n {
        out[k] = if k + 1 < n {
            even + h / 12.0 * (5.0 * f[k - 1] + 8.0 * f[k] - f[k + 1])
        } else {
            even + h / 12.0 * (-f[k - 2] + 8.0 * f[k - 1] + 5.0 * f[k])
        };
        if k + 1 < n {
            even += h / 3.0 * (f[k - 1] + 4.0 * f[k] + f[k + 1]);
            out[k + 1] = even;
        }
        k += 2;
    }
}

/// The number of samples the comparison uses for a requested number: at least 3, and odd
/// (composite Simpson needs an even number of intervals) — an even request is rounded up.
///
/// ```
/// use kidym_runtime::quadrature::odd_samples;
/// assert_eq!((odd_samples(1000), odd_samples(1001), odd_samples(0)), (1001, 1001, 3));
/// ```
pub fn odd_samples(requested: usize) -> usize {
    let n = requested.max(3);
    if n.is_multiple_of(2) { n + 1 } else { n }
}

/// The time of sample `k` of `n` over `[0, T]`: `k T / (N − 1)`, exactly `T` at
/// `k = N − 1` (and finite for every finite `T`: the
/// product `k T` may overflow where the sample time does not). The comparison and the
/// compiler's checks of a motion sample at these times.
///
/// ```
/// use kidym_runtime::quadrature::sample_time;
/// assert_eq!((sample_time(0, 5, 2.0), sample_time(2, 5, 2.0), sample_time(4, 5, 2.0)), (0.0, 1.0, 2.0));
/// assert_eq!(sample_time(2, 3, f64::MAX), f64::MAX);
/// ```
pub fn sample_time(k: usize, n: usize, duration: f64) -> f64 {
    let kt = k as f64 * duration;
    if kt.is_finite() {
        kt / (n - 1) as f64
    } else {
        duration * (k as f64 / (n - 1) as f64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples(n: usize, a: f64, b: f64, f: impl Fn(f64) -> f64) -> ([f64; 257], f64) {
        let h = (b - a) / (n - 1) as f64;
        let mut v = [0.0; 257];
        for (k, x) in v.iter_mut().enumerate().take(n) {
            *x = f(a + k as f64 * h);
        }
        (v, h)
    }

    #[test]
    fn exact_for_cubics_on_an_even_number_of_intervals() {
        let p = |t: f64| 2.0 - 3.0 * t + 0.5 * t * t + 1.25 * t * t * t;
        let exact = |t: f64| 2.0 * t - 1.5 * t * t + t * t * t / 6.0 + 1.25 * t.powi(4) / 4.0;
        for n in [3, 4, 5, 8, 9, 17, 20] {
            let (f, h) = samples(n, -1.0, 2.0, p);
            let s = simpson(&f[..n], h);
            // odd n: exact; even n: the last interval's parabola leaves f‴ h⁴ / 24
            let tol = if n % 2 == 1 { 1e-13 } else { 0.5 * h.powi(4) };
            assert!((s - (exact(2.0) - exact(-1.0))).abs() < tol, "n = {n}: {s}");
            let mut c = [0.0; 257];
            cumulative_simpson(&f[..n], h, &mut c[..n]);
            for (k, c) in c.iter().enumerate().take(n) {
                let t = -1.0 + k as f64 * h;
                // the parabola rule at odd indices is exact for quadratics only; the
                // cubic term leaves an O(h⁴) error there
                let tol = if k % 2 == 0 { 1e-13 } else { h.powi(4) };
                assert!(
                    (c - (exact(t) - exact(-1.0))).abs() < tol,
                    "n = {n}, k = {k}"
                );
            }
            if n % 2 == 1 {
                assert_eq!(c[n - 1], s, "n = {n}");
            }
        }
    }

    #[test]
    fn converges_at_order_four() {
        // ∫₀² e^t cos(3t) dt
        let f = |t: f64| t.exp() * (3.0 * t).cos();
        let exact = {
            let g = |t: f64| t.exp() * ((3.0 * t).cos() + 3.0 * (3.0 * t).sin()) / 10.0;
            g(2.0) - g(0.0)
        };
        let err = |n: usize| {
            let (v, h) = samples(n, 0.0, 2.0, f);
            simpson(&v[..n], h) - exact
        };
        for (n, m) in [(33, 65), (65, 129), (129, 257)] {
            let r = err(n) / err(m);
            assert!((r - 16.0).abs() < 0.3, "{n} → {m}: ratio {r}");
        }
        // the odd-index entries of the running integral converge at the same order
        let mid = |n: usize| {
            let (v, h) = samples(n, 0.0, 2.0, f);
            let mut c = [0.0; 257];
            cumulative_simpson(&v[..n], h, &mut c[..n]);
            let g = |t: f64| t.exp() * ((3.0 * t).cos() + 3.0 * (3.0 * t).sin()) / 10.0;
            c[1] - (g(h) - g(0.0))
        };
        // the first interval by the parabola rule: error f‴ h⁴ / 24, ratio 16 as h halves
        let r = mid(65) / mid(129);
        assert!((r - 16.0).abs() < 0.5, "ratio {r}");
    }

    #[test]
    fn small_and_even_lengths() {
        assert_eq!(simpson(&[], 0.1), 0.0);
        assert_eq!(simpson(&[3.0], 0.1), 0.0);
        assert_eq!(simpson(&[1.0, 3.0], 0.5), 1.0);
        let mut c = [9.0; 2];
        cumulative_simpson(&[1.0, 3.0], 0.5, &mut c);
        assert_eq!(c, [0.0, 1.0]);
        assert_eq!(odd_samples(2), 3);
        assert_eq!(odd_samples(10_000), 10_001);
        assert_eq!(simpson_factor(3, 7), 4.0);
        assert_eq!(simpson_factor(6, 7), 1.0);
    }
}
