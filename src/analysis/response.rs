//! Frequency response of a driven sheet: the harmonic of the tip motion at the drive frequency,
//! and the resonance frequency and quality factor fitted to an amplitude curve.
//!
//! # Harmonic of one period
//! For N samples z_i = z(t_i) evenly spaced over one period T = 2 pi / w (t_i = t_0 + i T / N,
//! the end point excluded), the least-squares fit z ~ c + a cos(w t) + b sin(w t) is the discrete
//! Fourier coefficient a = (2/N) sum z_i cos(w t_i), b = (2/N) sum z_i sin(w t_i) (exact for
//! N >= 3 by the orthogonality of the sampled harmonics). Written z = A sin(w t + phi) against
//! the field's B0 sin(w t): A = sqrt(a^2 + b^2), phi = atan2(a, b) (phase lead of the tip on the
//! field; -pi/2 at a lightly damped resonance, where the tip lags by a quarter period).
//!
//! # Resonance fit
//! The amplitudes A(f_k) are fitted, in log A, by the response of a damped harmonic oscillator
//!
//! ```text
//!   A(f) = A_0 / sqrt((1 - (f/f_0)^2)^2 + (f / (f_0 Q))^2)
//! ```
//!
//! (Levenberg-Marquardt on p = (ln A_0, ln f_0, ln Q) by the `levenberg-marquardt` crate, a
//! port of MINPACK's trust-region LMDER; started from the largest sample, with the analytic
//! Jacobian of `log_oscillator_gradient`). With the residuals r_i = ln A(f_i; p) - ln A_i,
//! their Jacobian J at the optimum and s^2 = sum r_i^2 / (n - 3), the parameters'
//! covariance is (J^T J)^-1 s^2 (the usual linearized least-squares estimate, e.g. Press et al.,
//! Numerical Recipes, 15.5); by the delta method the standard errors of f_0 = e^{p_1} and
//! Q = e^{p_2} are f_0 sqrt(C_11) and Q sqrt(C_22). They measure how well the curve pins f_0 and
//! Q against the scatter of the samples about it, not the model's own error. f_0 is then
//! the undamped natural frequency of the equivalent oscillator and Q its quality factor. With a
//! frequency-dependent fluid load (Sader's) the curve is not exactly of this form; the fit is the
//! usual experimental reading of a resonance peak, and its residual is reported.
//!
//! # Amplitude peak
//! The fitted curve is largest where D(u) = (1 - u)^2 + u / Q^2, u = (f/f_0)^2, is smallest:
//! D'(u) = -2 (1 - u) + 1/Q^2 = 0 gives the peak
//!
//! ```text
//!   f_peak = f_0 sqrt(1 - 1 / (2 Q^2))      (only for Q > 1/sqrt(2); below, A falls from f = 0)
//! ```
//!
//! below f_0 by the damping: f_0 is the undamped natural frequency of the fitted oscillator,
//! f_peak where its amplitude is largest. A frequency-dependent load bends the measured curve
//! away from the oscillator's (for the cantilever of `validation/test_cantilever_response.py`
//! at Q ~ 2 the fitted curve peaks 2 to 2.6 % above the true maximum), so the amplitude peak
//! reported first is read off the samples themselves ([`sampled_peak`]): the vertex of the
//! parabola in ln A through the largest sample and its two neighbours in frequency,
//!
//! ```text
//!   f_peak = f_1 - (1/2) [(f_1 - f_0)^2 (y_1 - y_2) - (f_1 - f_2)^2 (y_1 - y_0)]
//!                      / [(f_1 - f_0) (y_1 - y_2) - (f_1 - f_2) (y_1 - y_0)],   y = ln A,
//! ```
//!
//! exact for a Gaussian peak, and within 1e-3 of the true maximum for that cantilever's nine
//! frequencies over f_0 (1 +- 0.8 / Q) (measured on the reference's own response).
use std::f64::consts::PI;

use levenberg_marquardt::{LeastSquaresProblem, LevenbergMarquardt, TerminationReason};
use nalgebra_lm::{storage::Owned, DVector, Dyn, Matrix3, OMatrix, Vector3, U3};

use crate::analysis::swim::PeriodicityCheck;

/// The drive-frequency harmonic of one period of samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Harmonic {
    /// A, same unit as the samples.
    pub amplitude: f64,
    /// phi in (-pi, pi], rad: z = A sin(w t + phi).
    pub phase: f64,
    /// The mean c.
    pub mean: f64,
}

/// The harmonic of `z` sampled at `times` (one period `period`, evenly spaced, end excluded).
pub fn harmonic(times: &[f64], z: &[f64], period: f64) -> Option<Harmonic> {
    let n = times.len();
    if n < 3 || z.len() != n || period.is_nan() || period <= 0.0 {
        return None;
    }
    let w = 2.0 * PI / period;
    let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
    for (&t, &v) in times.iter().zip(z) {
        let (s, co) = (w * t).sin_cos();
        a += v * co;
        b += v * s;
        c += v;
    }
    let scale = 2.0 / n as f64;
    let (a, b) = (a * scale, b * scale);
    Some(Harmonic {
        amplitude: a.hypot(b),
        phase: a.atan2(b),
        mean: c / n as f64,
    })
}

/// The amplitude peak read off the samples: the vertex of the parabola in ln A through the
/// largest amplitude and its neighbours in frequency (module doc). None when the largest
/// amplitude is at either end of the frequencies (the peak is not bracketed), with fewer than 3
/// distinct frequencies, or for amplitudes that are not positive.
pub fn sampled_peak(frequencies: &[f64], amplitudes: &[f64]) -> Option<f64> {
    let n = frequencies.len();
    if n < 3 || amplitudes.len() != n || amplitudes.iter().any(|&a| !(a > 0.0 && a.is_finite())) {
        return None;
    }
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| frequencies[i].total_cmp(&frequencies[j]));
    let k = (0..n).max_by(|&i, &j| amplitudes[order[i]].total_cmp(&amplitudes[order[j]]))?;
    if k == 0 || k == n - 1 {
        return None;
    }
    let f = |i: usize| frequencies[order[i]];
    let y = |i: usize| amplitudes[order[i]].ln();
    let (d0, d2) = (f(k) - f(k - 1), f(k) - f(k + 1));
    let (e0, e2) = (y(k) - y(k - 1), y(k) - y(k + 1));
    let den = d0 * e2 - d2 * e0;
    let peak = f(k) - 0.5 * (d0 * d0 * e2 - d2 * d2 * e0) / den;
    (peak.is_finite() && den != 0.0).then_some(peak)
}

/// A fitted resonance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Resonance {
    /// f_0, Hz.
    pub frequency: f64,
    pub quality_factor: f64,
    /// A_0 (the static-limit amplitude of the oscillator).
    pub static_amplitude: f64,
    /// Root-mean-square residual of ln A.
    pub rms_log_residual: f64,
    /// Standard error of f_0 from the fit covariance, Hz (module doc).
    pub frequency_stderr: f64,
    /// Standard error of Q from the fit covariance.
    pub quality_factor_stderr: f64,
}

impl Resonance {
    /// The frequency of the fitted curve's maximum amplitude, f_0 sqrt(1 - 1/(2 Q^2)) (module
    /// doc); None when Q <= 1/sqrt(2) (no peak: the amplitude falls from f = 0).
    pub fn peak_frequency(&self) -> Option<f64> {
        let u = 1.0 - 0.5 / (self.quality_factor * self.quality_factor);
        (u > 0.0).then(|| self.frequency * u.sqrt())
    }
}

fn oscillator(p: [f64; 3], f: f64) -> f64 {
    let (a0, f0, q) = (p[0].exp(), p[1].exp(), p[2].exp());
    let r = f / f0;
    a0 / ((1.0 - r * r).powi(2) + (r / q).powi(2)).sqrt()
}

/// The gradient of ln A(f; p) over p = (ln A_0, ln f_0, ln Q). With r = f / f_0, q = Q and
/// D = (1 - r^2)^2 + r^2 / q^2, ln A = p_0 - (1/2) ln D; dr/dp_1 = -r and d(1/q^2)/dp_2 =
/// -2 / q^2 give dD/dp_1 = 4 r^2 (1 - r^2) - 2 r^2 / q^2 and dD/dp_2 = -2 r^2 / q^2.
fn log_oscillator_gradient(p: [f64; 3], f: f64) -> [f64; 3] {
    let r2 = (f / p[1].exp()).powi(2);
    let damping = r2 * (-2.0 * p[2]).exp();
    let d = (1.0 - r2).powi(2) + damping;
    let d_p1 = 4.0 * r2 * (1.0 - r2) - 2.0 * damping;
    [1.0, -0.5 * d_p1 / d, damping / d]
}

/// The least-squares problem of the fit: residuals r_i = ln A(f_i; p) - ln A_i with their
/// Jacobian from [`log_oscillator_gradient`].
struct OscillatorFit<'a> {
    frequencies: &'a [f64],
    log_amplitudes: Vec<f64>,
    p: [f64; 3],
}

impl LeastSquaresProblem<f64, Dyn, U3> for OscillatorFit<'_> {
    type ResidualStorage = Owned<f64, Dyn>;
    type JacobianStorage = Owned<f64, Dyn, U3>;
    type ParameterStorage = Owned<f64, U3>;

    fn set_params(&mut self, x: &Vector3<f64>) {
        self.p = [x[0], x[1], x[2]];
    }

    fn params(&self) -> Vector3<f64> {
        Vector3::from(self.p)
    }

    fn residuals(&self) -> Option<DVector<f64>> {
        let r = self.frequencies.iter().zip(&self.log_amplitudes);
        Some(DVector::from_iterator(
            self.frequencies.len(),
            r.map(|(&f, &y)| oscillator(self.p, f).ln() - y),
        ))
    }

    fn jacobian(&self) -> Option<OMatrix<f64, Dyn, U3>> {
        let n = self.frequencies.len();
        Some(OMatrix::<f64, Dyn, U3>::from_fn(n, |i, k| {
            log_oscillator_gradient(self.p, self.frequencies[i])[k]
        }))
    }
}

/// Fits the damped-oscillator amplitude of the module doc to (f, A); needs at least 4 points with a maximum inside the range.
pub fn fit_resonance(frequencies: &[f64], amplitudes: &[f64]) -> Option<Resonance> {
    let n = frequencies.len();
    if n < 4 || amplitudes.len() != n || amplitudes.iter().any(|&a| !(a > 0.0 && a.is_finite())) {
        return None;
    }
    let imax = (0..n).max_by(|&i, &j| amplitudes[i].total_cmp(&amplitudes[j]))?;
    // Start: resonance at the peak sample, Q = 2, A_0 from the peak amplitude ~ A_0 Q.
    let start = OscillatorFit {
        frequencies,
        log_amplitudes: amplitudes.iter().map(|a| a.ln()).collect(),
        p: [
            (amplitudes[imax] / 2.0).ln(),
            frequencies[imax].ln(),
            2f64.ln(),
        ],
    };
    let (fit, report) = LevenbergMarquardt::new().minimize(start);
    // Converged, or stopped at round-off (the default tolerances, 30 machine epsilons, can be
    // out of reach for an exact curve).
    let stopped = &report.termination;
    if !(stopped.was_successful() || matches!(stopped, TerminationReason::NoImprovementPossible(_)))
    {
        return None;
    }
    // The objective is (1/2) sum r_i^2; covariance (J^T J)^-1 s^2 at the optimum, s^2 = sum
    // r_i^2 / (n - 3).
    let sum_sq = 2.0 * report.objective_function;
    let jacobian = fit.jacobian()?;
    let variance = (jacobian.transpose() * &jacobian)
        .try_inverse()
        .map(|inv| inv * (sum_sq / (n - 3) as f64))
        .unwrap_or(Matrix3::from_element(f64::NAN));
    let p = fit.p;
    let resonance = Resonance {
        frequency: p[1].exp(),
        quality_factor: p[2].exp(),
        static_amplitude: p[0].exp(),
        rms_log_residual: (sum_sq / n as f64).sqrt(),
        frequency_stderr: p[1].exp() * variance[(1, 1)].sqrt(),
        quality_factor_stderr: p[2].exp() * variance[(2, 2)].sqrt(),
    };
    resonance
        .frequency
        .is_finite()
        .then_some(resonance)
        .filter(|r| r.quality_factor.is_finite())
}

/// One frequency's result.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponsePoint {
    /// Hz.
    pub frequency: f64,
    /// Tip displacement along z over the last period: amplitude (m) and phase against the
    /// field's sin (rad).
    pub tip: Harmonic,
    /// Periods run.
    pub periods: usize,
    /// The periodicity test over the last period (the worst of its frames).
    pub periodicity: PeriodicityCheck,
    /// Whether the test held (false: the cap was reached first).
    pub periodic: bool,
    pub wall_s: f64,
    pub steps: u64,
}

/// A response curve (`crate::study::response`, `magsheet response`) and its fitted resonance.
#[derive(Debug, Clone, PartialEq)]
pub struct Response {
    pub points: Vec<ResponsePoint>,
    /// None with fewer than 4 frequencies or no fit.
    pub resonance: Option<Resonance>,
    /// The amplitude peak read off the samples ([`sampled_peak`]), Hz; None when the largest
    /// amplitude is at an end of the frequencies run.
    pub peak: Option<f64>,
    pub warnings: Vec<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn harmonic_recovers_amplitude_and_phase() {
        let period = 0.01;
        let w = 2.0 * PI / period;
        let times: Vec<f64> = (0..20).map(|i| 0.3 + i as f64 * period / 20.0).collect();
        let z: Vec<f64> = times
            .iter()
            .map(|&t| 0.5 + 2e-6 * (w * t - 1.2).sin() + 1e-7 * (2.0 * w * t).cos())
            .collect();
        let h = harmonic(&times, &z, period).unwrap();
        // The mean 0.5 leaks round-off (~1e-17) into the coefficients.
        assert!((h.amplitude - 2e-6).abs() < 1e-15);
        assert!((h.phase + 1.2).abs() < 1e-9);
        assert!((h.mean - 0.5).abs() < 1e-15);
    }

    #[test]
    fn sampled_peak_is_the_vertex_of_a_gaussian() {
        // ln A a parabola: exact for any spacing and order of the samples.
        let peak = 31.7;
        let a = |f: f64| 2e-6 * (-((f - peak) / 4.0).powi(2)).exp();
        let f = [40.0, 25.0, 30.5, 28.0, 33.0, 36.0];
        let amp: Vec<f64> = f.iter().map(|&x| a(x)).collect();
        let p = sampled_peak(&f, &amp).unwrap();
        assert!((p - peak).abs() < 1e-9 * peak, "{p}");
        // Not bracketed: largest at the highest frequency.
        assert!(sampled_peak(&f[1..4], &amp[1..4]).is_none());
        // On an oscillator (Q = 4) sampled every 0.05 f0 the parabola is within its h^2 error of
        // the exact peak f0 sqrt(1 - 1/(2 Q^2)).
        let truth = [(3e-6f64).ln(), 90f64.ln(), 4f64.ln()];
        let f: Vec<f64> = (0..9).map(|i| 72.0 + 4.5 * i as f64).collect();
        let amp: Vec<f64> = f.iter().map(|&x| oscillator(truth, x)).collect();
        let exact = 90.0 * (1.0 - 1.0 / 32.0f64).sqrt();
        let p = sampled_peak(&f, &amp).unwrap();
        assert!((p / exact - 1.0).abs() < 2e-3, "{p} vs {exact}");
    }

    #[test]
    fn analytic_jacobian_matches_central_differences() {
        // Central differences of ln A with step 1e-6 are accurate to ~h^2 |d^3 ln A| ~ 1e-11
        // plus rounding eps |ln A| / h ~ 1e-9: 1e-7 absolute leaves a margin over both.
        let p = [(3e-6f64).ln(), 90f64.ln(), 4f64.ln()];
        for f in [20.0, 85.0, 90.0, 96.0, 300.0] {
            let g = log_oscillator_gradient(p, f);
            for (k, &gk) in g.iter().enumerate() {
                let (mut pp, mut pm) = (p, p);
                pp[k] += 1e-6;
                pm[k] -= 1e-6;
                let fd = (oscillator(pp, f).ln() - oscillator(pm, f).ln()) / 2e-6;
                assert!((gk - fd).abs() < 1e-7, "f {f}, k {k}: {gk} vs {fd}");
            }
        }
    }

    #[test]
    fn resonance_fit_recovers_an_exact_oscillator() {
        let truth = [(3e-6f64).ln(), 90f64.ln(), 4f64.ln()];
        let f: Vec<f64> = (0..9).map(|i| 50.0 + 10.0 * i as f64).collect();
        let a: Vec<f64> = f.iter().map(|&f| oscillator(truth, f)).collect();
        let r = fit_resonance(&f, &a).unwrap();
        assert!((r.frequency / 90.0 - 1.0).abs() < 1e-8, "{r:?}");
        assert!((r.quality_factor / 4.0 - 1.0).abs() < 1e-8, "{r:?}");
        assert!(r.rms_log_residual < 1e-9);
        // Exact data: no scatter, so no uncertainty (to rounding).
        assert!(
            r.frequency_stderr < 1e-6 && r.quality_factor_stderr < 1e-6,
            "{r:?}"
        );
        // The peak against a golden-section search of the fitted curve's maximum.
        let curve = |f: f64| {
            -oscillator(
                [
                    r.static_amplitude.ln(),
                    r.frequency.ln(),
                    r.quality_factor.ln(),
                ],
                f,
            )
        };
        let (mut lo, mut hi) = (50.0, 130.0);
        let g = 0.5 * (5f64.sqrt() - 1.0);
        for _ in 0..200 {
            let (a, b) = (hi - g * (hi - lo), lo + g * (hi - lo));
            if curve(a) < curve(b) {
                hi = b;
            } else {
                lo = a;
            }
        }
        let peak = r.peak_frequency().unwrap();
        assert!(
            (peak / (0.5 * (lo + hi)) - 1.0).abs() < 1e-7,
            "{peak} vs {lo}"
        );
        assert!(peak < r.frequency);
        // No peak at Q = 0.7 < 1/sqrt(2).
        assert!(Resonance {
            quality_factor: 0.7,
            ..r
        }
        .peak_frequency()
        .is_none());
        // Too few points: no fit.
        assert!(fit_resonance(&f[..3], &a[..3]).is_none());
    }

    #[test]
    fn resonance_standard_errors_match_the_scatter_of_repeated_fits() {
        // Monte Carlo: 400 curves of 9 samples with Gaussian noise (sigma 0.02) on ln A about an
        // exact oscillator. The spread of the fitted f_0 and Q is the reference; the reported
        // standard errors, squared and averaged (E[s^2] = sigma^2), must match it. The sample
        // standard deviation of 400 draws is uncertain by 1/sqrt(800) ~ 3.5 %, the fit's
        // linearization adds under 1 % at this noise: 15 % leaves a 4-sigma margin.
        let truth = [(3e-6f64).ln(), 90f64.ln(), 4f64.ln()];
        let f: Vec<f64> = (0..9).map(|i| 50.0 + 10.0 * i as f64).collect();
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut uniform = move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut gaussian = move || {
            let (u, v) = (uniform().max(1e-300), uniform());
            (-2.0 * u.ln()).sqrt() * (2.0 * PI * v).cos()
        };
        let trials = 400;
        let (mut f0, mut q, mut f0_var, mut q_var) = (vec![], vec![], 0.0, 0.0);
        for _ in 0..trials {
            let a: Vec<f64> = f
                .iter()
                .map(|&f| oscillator(truth, f) * (0.02 * gaussian()).exp())
                .collect();
            let r = fit_resonance(&f, &a).unwrap();
            f0.push(r.frequency);
            q.push(r.quality_factor);
            f0_var += r.frequency_stderr.powi(2) / trials as f64;
            q_var += r.quality_factor_stderr.powi(2) / trials as f64;
        }
        let spread = |x: &[f64]| {
            let mean = x.iter().sum::<f64>() / x.len() as f64;
            (x.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
        };
        let (f0_ratio, q_ratio) = (f0_var.sqrt() / spread(&f0), q_var.sqrt() / spread(&q));
        assert!(
            (f0_ratio - 1.0).abs() < 0.15,
            "f0: stderr / spread = {f0_ratio}"
        );
        assert!(
            (q_ratio - 1.0).abs() < 0.15,
            "Q: stderr / spread = {q_ratio}"
        );
    }
}
