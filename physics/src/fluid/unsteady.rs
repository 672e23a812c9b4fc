//! The water's inertia: the unsteady, local fluid load on an oscillating blade (sheet section),
//! and its realization in the time domain as a memory kernel with auxiliary states.
//!
//! # Frequency domain (the law)
//! A rigid blade of width W (thin, infinitely long) moving normal to itself with velocity
//! v(t) = Re[v_hat e^{i w t}] in a liquid of density rho and viscosity mu feels the load per length
//! F_hat = -Z_n(w) v_hat, with (Sader 1998, J. Appl. Phys. 84, 64, Eqs. 17-21)
//!
//! ```text
//!   Z_n(w) = (pi/4) rho W^2 w [Gamma_i(Re_w) + i Gamma_r(Re_w)],   Re_w = rho w W^2 / (4 mu),
//!   Gamma(Re_w) = Omega(Re_w) Gamma_circ(Re_w),
//!   Gamma_circ = 1 + 4 K_1(z) / (z K_0(z)),                        z = -i sqrt(i Re_w),
//! ```
//!
//! Gamma_circ the exact hydrodynamic function of a circular cylinder of diameter W, Omega Sader's
//! rational fit in tau = log10(Re_w) that turns it into the rectangular blade's (valid for
//! 1e-6 <= Re_w <= 1e4; outside, Omega is taken at the nearest end). Written for motion
//! x(t) = Re[x_hat e^{iwt}] the load is -m(w) x'' - c(w) x' with the added mass
//! m(w) = (pi/4) rho W^2 Gamma_r and the damping c(w) = (pi/4) rho W^2 w Gamma_i. As Re_w -> inf,
//! Gamma_circ -> 1 + 2 sqrt(2) (1 + i) / sqrt(Re_w): m tends to the potential-flow added mass of
//! a flat plate, (pi/4) rho W^2 (the fluid in the circle of diameter W), and c to the
//! Stokes-layer damping.
//!
//! Along the blade (in its plane), Stokes' second problem on both faces gives the skin friction
//! impedance Z_t(w) = 2 W sqrt(i w rho mu) = 2 W (mu / delta) (1 + i), delta = sqrt(2 nu / w) the
//! Stokes-layer thickness; the edges are neglected. On a free surface (sheet floating, liquid
//! below only) both impedances are halved (one face).
//!
//! # Time domain (the memory kernel)
//! Z(w) is not a polynomial in i w: in time the load is a convolution with the velocity history.
//! It is realized as
//!
//! ```text
//!   Z(w) ~ c_0 + i w m_inf + sum_k a_k i w / (i w + lambda_k)        (a_k >= 0, lambda_k > 0)
//! ```
//!
//! - m_inf: the high-frequency (potential-flow) added mass, (pi/4) rho W^2 normal, 0 tangential;
//! - c_0: the quasi-steady drag, the value the load reduces to for slow motion (w -> 0): the
//!   resistive-force coefficients xi_n, xi_t of the sheet (a 2-D blade model has no steady drag
//!   in Stokes flow, Stokes' paradox; the 3-D body's is the slender-body one);
//! - each term a_k i w / (i w + lambda_k) a Maxwell element (dashpot a_k in series with a spring
//!   a_k lambda_k): for the state q_k with q_k' + lambda_k q_k = a_k v', written through
//!   p_k = q_k - a_k v (no acceleration needed):
//!
//! ```text
//!   p_k' = -lambda_k (p_k + a_k v),      load = -(c_0 v + m_inf v' + sum_k (p_k + a_k v)).
//! ```
//!
//! The poles lambda_k are fixed, log-spaced over the band [w_lo, w_hi] the run needs ([`PoleGrid`]:
//! by default three per decade, from w_lo/10 to 10 w_hi; `[fluid] poles_per_decade` sets the
//! density); the weights a_k are the non-negative least-squares fit
//! (Lawson-Hanson) of Z - c_0 - i w m_inf, relative to |Z|, on log-spaced frequencies in the band.
//! A pole the fit gives a zero weight is dropped: its state would obey p' = -lambda p from rest
//! and stay zero, contributing nothing but an unknown per node (7 of the 26 poles of the Fig. 9
//! swimmer's two kernels). Non-negative weights make every element passive: the kernel dissipates energy for any motion,
//! so it cannot destabilize the rod. [`MemoryKernel::max_relative_error`] reports the fit error
//! over the band. Above the band the kernel's damping saturates at c_0 + sum a_k (Z's grows like
//! sqrt(w)), which damps the rod's high bending modes in a physically sound direction.
//!
//! The poles below the band are what carry the damping at its low end (a Maxwell element damps
//! only above its rate). They also make the fluid remember: a start from rest leaves transients
//! that decay at the slowest rate, w_lo/10, as the real liquid's memory of an impulsive start
//! decays slowly (the Basset force). With the default band [f/2, 40 f] that is 20/(2 pi), about
//! 3 drive periods, so a periodic state needs some 20 periods. (Poles only from w_lo/2 up were
//! tried: the fit error at the drive frequency rose from 2e-4 to 2.5e-2.)
//!
//! How dense the poles must be (the `kernel_poles` example, the seed's 40 Hz sections, default
//! band): at 2, 3, 4, 6 per decade the skin-friction kernel is within 3.6e-4, 1.7e-4, 8e-5,
//! 5e-5 of Z_t at the drive and its harmonics 2-4, Sader's strip kernel within 1.6e-4 and 5e-5
//! at 2 and 3; the margin matters more than the density (poles only a factor 3 beyond the band:
//! up to 5e-3). The finite-width corrected normal target stays 0.4-3.6 % off in damping at the
//! drive whatever the density (its damping is not the passive partner of its added mass), and
//! it is that residual, moving by a few 1e-3 from grid to grid, that moves the runs' speeds.
use std::f64::consts::PI;

use nalgebra::Complex;

type C64 = Complex<f64>;

/// The modified Bessel functions of the second kind K_0(z) and K_1(z), times e^z (scaled, so
/// that large |z| does not underflow), for Re z > 0: Amos' algorithm (ACM TOMS 644, the one
/// behind SLATEC's ZBESK and scipy's `kve`) in the `complex-bessel` crate, both orders in one
/// call. Amos refuses z = 0, non-finite z and |z| above about 1e9 (no significant digit left).
pub fn bessel_k01_scaled(z: C64) -> Result<(C64, C64), complex_bessel::Error> {
    let mut k = [C64::new(0.0, 0.0); 2];
    complex_bessel::besselk_seq_into(0.0, z, complex_bessel::Scaling::Exponential, &mut k)?;
    Ok((k[0], k[1]))
}

/// Sader's hydrodynamic function of a circular cylinder, Gamma_circ(Re) = 1 + 4 K_1(z)/(z K_0(z)),
/// z = -i sqrt(i Re) = e^{-i pi/4} sqrt(Re).
///
/// # Panics
/// If Re is not in 0 < Re < 1e18 (|z| up to 1e9, where Amos' K stops): the frequencies reaching
/// it are the drive's and the memory kernel's band, both checked positive and finite before.
pub fn gamma_circular(reynolds: f64) -> C64 {
    let z = -C64::i() * (C64::i() * reynolds).sqrt();
    let k = (reynolds > 0.0).then(|| bessel_k01_scaled(z));
    let Some(Ok((k0, k1))) = k else {
        panic!("Sader's Gamma_circ needs 0 < Re_w < 1e18 (got Re_w = {reynolds}): {k:?}")
    };
    C64::new(1.0, 0.0) + k1 / k0 * 4.0 / z
}

/// The range of Re_w over which Sader's rational fit [`rectangular_correction`] holds (Sader
/// 1998); outside it the fit is held at the nearest end.
pub const SADER_FIT_RANGE: (f64, f64) = (1e-6, 1e4);

/// Sader's correction Omega(Re) from the circle to the rectangular blade (rational fit in
/// tau = log10 Re, Eq. 21 of the 1998 paper), clamped to its range [`SADER_FIT_RANGE`].
pub fn rectangular_correction(reynolds: f64) -> C64 {
    let tau = reynolds.clamp(SADER_FIT_RANGE.0, SADER_FIT_RANGE.1).log10();
    let poly = |c: &[f64]| c.iter().rev().fold(0.0, |acc, &ck| acc * tau + ck);
    let re = poly(&[
        0.91324, -0.48274, 0.46842, -0.12886, 0.044055, -0.0035117, 0.00069085,
    ]) / poly(&[
        1.0, -0.56964, 0.48690, -0.13444, 0.045155, -0.0035862, 0.00069085,
    ]);
    let im = poly(&[
        -0.024134,
        -0.029256,
        0.016294,
        -0.00010961,
        0.000064577,
        -0.000044510,
    ]) / poly(&[
        1.0, -0.59702, 0.55182, -0.18357, 0.079156, -0.014369, 0.0028361,
    ]);
    C64::new(re, im)
}

/// Sader's hydrodynamic function of the rectangular blade, Gamma = Omega Gamma_circ.
pub fn gamma_rectangular(reynolds: f64) -> C64 {
    rectangular_correction(reynolds) * gamma_circular(reynolds)
}

/// The unsteady load law of a sheet section: a blade of width W in a liquid, one or two faces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BladeImpedance {
    /// rho, kg/m^3.
    pub fluid_density: f64,
    /// mu, Pa s.
    pub viscosity: f64,
    /// W, m.
    pub width: f64,
    /// 1 fully immersed, 1/2 on a free surface (liquid on one face).
    pub immersion: f64,
}

impl BladeImpedance {
    /// Frequency Reynolds number Re_w = rho w W^2 / (4 mu).
    pub fn reynolds(&self, omega: f64) -> f64 {
        self.fluid_density * omega * self.width * self.width / (4.0 * self.viscosity)
    }

    /// Normal impedance Z_n(w), N s/m^2 (load per length per velocity); real part damping,
    /// imaginary part w times the added mass.
    pub fn normal(&self, omega: f64) -> C64 {
        let g = gamma_rectangular(self.reynolds(omega));
        let scale = self.immersion * PI / 4.0 * self.fluid_density * self.width.powi(2) * omega;
        C64::new(g.im, g.re) * scale
    }

    /// Tangential (skin-friction) impedance Z_t(w) = 2 W sqrt(i w rho mu).
    pub fn tangential(&self, omega: f64) -> C64 {
        (C64::i() * omega * self.fluid_density * self.viscosity).sqrt()
            * (2.0 * self.width * self.immersion)
    }

    /// The potential-flow added mass per length, (pi/4) rho W^2 (halved on a free surface), kg/m.
    pub fn potential_added_mass(&self) -> f64 {
        self.immersion * PI / 4.0 * self.fluid_density * self.width.powi(2)
    }

    /// Added mass m(w) and damping c(w) per length of the normal load at one frequency.
    pub fn normal_mass_damping(&self, omega: f64) -> (f64, f64) {
        let z = self.normal(omega);
        (z.im / omega, z.re)
    }
}

/// Why a memory kernel could not be fitted.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum KernelError {
    #[error(
        "the unsteady fluid's frequency band must satisfy 0 < low < high (got {low} .. {high} rad/s)"
    )]
    BadBand { low: f64, high: f64 },
    #[error("the unsteady fluid's quasi-steady drag must be >= 0 and finite (got {0} Pa s)")]
    BadDrag(f64),
    #[error(
        "the unsteady fluid's memory kernel needs at least 1 pole per decade and a margin >= 1 \
         (got {0:?})"
    )]
    BadPoles(PoleGrid),
}

/// How the fit weighs each sample's real and imaginary rows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FitRows {
    /// Both relative to `|Z|`: the impedance's relative error.
    RelativeToMagnitude,
    /// The real rows relative to `Re Z` (the damping), the imaginary ones to `|Z|`: for a target
    /// whose damping is a small part of `|Z|` and is what matters (the finite-width corrected
    /// normal load, [`super::finite_width`]), the damping's relative error is then weighed as
    /// the whole impedance's.
    DampingRelative,
}

/// Where the kernel's candidate poles lie: log-spaced, `per_decade` of them per decade, from
/// `low / margin` to `margin high` of the fitted band (before the fit drops its zero weights).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoleGrid {
    /// Poles per decade (the default 3).
    pub per_decade: usize,
    /// The factor the poles extend beyond each end of the band (the default 10).
    pub margin: f64,
}

impl Default for PoleGrid {
    fn default() -> Self {
        PoleGrid {
            per_decade: 3,
            margin: 10.0,
        }
    }
}

impl PoleGrid {
    /// The candidate rates lambda_k, 1/s, for the band (low, high) rad/s: the span
    /// log10(margin^2 high / low) divided into ceil(span per_decade) equal steps (at least 2).
    pub fn rates(&self, low: f64, high: f64) -> Vec<f64> {
        let (lo, hi) = ((low / self.margin).log10(), (high * self.margin).log10());
        let steps = (((hi - lo) * self.per_decade as f64).ceil() as usize).max(2);
        (0..=steps)
            .map(|k| 10f64.powf(lo + (hi - lo) * k as f64 / steps as f64))
            .collect()
    }
}

/// A passive realization Z(w) ~ c_0 + i w m_inf + sum a_k i w / (i w + lambda_k).
#[derive(Debug, Clone, PartialEq)]
pub struct MemoryKernel {
    /// Quasi-steady drag c_0, Pa s.
    pub drag: f64,
    /// Instantaneous added mass m_inf, kg/m.
    pub added_mass: f64,
    /// Pole rates lambda_k, 1/s.
    pub rates: Vec<f64>,
    /// Weights a_k >= 0, Pa s.
    pub weights: Vec<f64>,
    /// The band fitted, rad/s.
    pub band: (f64, f64),
}

impl MemoryKernel {
    /// Fits the weights to `target` over [low, high] rad/s with the given c_0 and m_inf, each
    /// sample's real and imaginary rows relative to `|Z|`.
    pub fn fit(
        target: &dyn Fn(f64) -> C64,
        drag: f64,
        added_mass: f64,
        low: f64,
        high: f64,
    ) -> Result<MemoryKernel, KernelError> {
        Self::fit_weighted(
            target,
            (drag, added_mass),
            (low, high),
            FitRows::RelativeToMagnitude,
        )
    }

    /// The non-negative least-squares fit of `target` with `(c_0, m_inf)` over the band
    /// `(low, high)` rad/s, the rows scaled as `rows` says, on the default [`PoleGrid`].
    pub fn fit_weighted(
        target: &dyn Fn(f64) -> C64,
        (drag, added_mass): (f64, f64),
        (low, high): (f64, f64),
        rows: FitRows,
    ) -> Result<MemoryKernel, KernelError> {
        Self::fit_on_poles(
            target,
            (drag, added_mass),
            (low, high),
            rows,
            PoleGrid::default(),
        )
    }

    /// [`Self::fit_weighted`] on the candidate poles of `poles`.
    pub fn fit_on_poles(
        target: &dyn Fn(f64) -> C64,
        (drag, added_mass): (f64, f64),
        (low, high): (f64, f64),
        rows: FitRows,
        poles: PoleGrid,
    ) -> Result<MemoryKernel, KernelError> {
        let scales = |z: C64| match rows {
            FitRows::RelativeToMagnitude => (1.0 / z.norm(), 1.0 / z.norm()),
            FitRows::DampingRelative => (1.0 / z.re.abs().max(f64::MIN_POSITIVE), 1.0 / z.norm()),
        };
        if !(low > 0.0 && high > low && high.is_finite()) {
            return Err(KernelError::BadBand { low, high });
        }
        if !(drag >= 0.0 && drag.is_finite()) {
            return Err(KernelError::BadDrag(drag));
        }
        if !(poles.per_decade >= 1 && poles.margin >= 1.0 && poles.margin.is_finite()) {
            return Err(KernelError::BadPoles(poles));
        }
        // Poles beyond the band carry the damping at its low end (see the module doc for the
        // transients they bring).
        let rates = poles.rates(low, high);
        // Samples: eight per decade over the band.
        let decades = (high / low).log10();
        let samples = ((decades * 8.0).ceil() as usize).max(8);
        let omegas: Vec<f64> = (0..=samples)
            .map(|i| low * (high / low).powf(i as f64 / samples as f64))
            .collect();
        let (m, n) = (2 * omegas.len(), rates.len());
        let mut a = vec![0.0; m * n];
        let mut b = vec![0.0; m];
        for (i, &w) in omegas.iter().enumerate() {
            let z = target(w);
            let (re_scale, im_scale) = scales(z);
            let rest = z - C64::new(drag, w * added_mass);
            b[2 * i] = rest.re * re_scale;
            b[2 * i + 1] = rest.im * im_scale;
            for (k, &lam) in rates.iter().enumerate() {
                let e = maxwell(w, lam);
                a[(2 * i) * n + k] = e.re * re_scale;
                a[(2 * i + 1) * n + k] = e.im * im_scale;
            }
        }
        let fitted = nonnegative_least_squares(&a, &b, m, n);
        // Zero-weight poles carry nothing (see the module doc): only the others are states.
        let (rates, weights): (Vec<f64>, Vec<f64>) = rates
            .into_iter()
            .zip(fitted)
            .filter(|&(_, a)| a != 0.0)
            .unzip();
        Ok(MemoryKernel {
            drag,
            added_mass,
            rates,
            weights,
            band: (low, high),
        })
    }

    /// The normal kernel of a blade: Sader's Z_n, m_inf the potential-flow added mass.
    pub fn normal(
        blade: &BladeImpedance,
        drag: f64,
        low: f64,
        high: f64,
    ) -> Result<MemoryKernel, KernelError> {
        Self::fit(
            &|w| blade.normal(w),
            drag,
            blade.potential_added_mass(),
            low,
            high,
        )
    }

    /// The tangential kernel of a blade: Stokes-layer skin friction, no instantaneous mass.
    pub fn tangential(
        blade: &BladeImpedance,
        drag: f64,
        low: f64,
        high: f64,
    ) -> Result<MemoryKernel, KernelError> {
        Self::tangential_on_poles(blade, drag, (low, high), PoleGrid::default())
    }

    /// [`Self::tangential`] on the candidate poles of `poles`.
    pub fn tangential_on_poles(
        blade: &BladeImpedance,
        drag: f64,
        (low, high): (f64, f64),
        poles: PoleGrid,
    ) -> Result<MemoryKernel, KernelError> {
        Self::fit_on_poles(
            &|w| blade.tangential(w),
            (drag, 0.0),
            (low, high),
            FitRows::RelativeToMagnitude,
            poles,
        )
    }

    /// The kernel's impedance at w.
    pub fn impedance(&self, omega: f64) -> C64 {
        let mut z = C64::new(self.drag, omega * self.added_mass);
        for (&lam, &a) in self.rates.iter().zip(&self.weights) {
            z += maxwell(omega, lam) * a;
        }
        z
    }

    /// max |Z_fit - Z| / |Z| over `points` log-spaced frequencies of the band.
    pub fn max_relative_error(&self, target: &dyn Fn(f64) -> C64, points: usize) -> f64 {
        let (low, high) = self.band;
        (0..points.max(2))
            .map(|i| {
                let w = low * (high / low).powf(i as f64 / (points.max(2) - 1) as f64);
                let z = target(w);
                (self.impedance(w) - z).norm() / z.norm()
            })
            .fold(0.0, f64::max)
    }

    /// Number of auxiliary states.
    pub fn states(&self) -> usize {
        self.rates.len()
    }

    /// The load for velocity v and states p: -(c_0 v + sum (p_k + a_k v)), evaluated as
    /// K v - sum p_k with K = [`Self::load_dv`]; the m_inf v' part is the caller's (it belongs to
    /// the rod's inertia, and the reactive load, [`super::reactive`]).
    pub fn load(&self, v: f64, p: &[f64]) -> f64 {
        self.load_dv() * v - p.iter().sum::<f64>()
    }

    /// d load / d v (the states held fixed): -(c_0 + sum a_k).
    pub fn load_dv(&self) -> f64 {
        -(self.drag + self.weights.iter().sum::<f64>())
    }

    /// The state rates p_k' = -lambda_k (p_k + a_k v).
    pub fn state_rate(&self, k: usize, v: f64, p: f64) -> f64 {
        -self.rates[k] * (p + self.weights[k] * v)
    }

    /// The periodic solution of p_k' = -lambda_k (p_k + a_k v) for a periodic velocity history:
    /// the states a motion that has repeated for ever would carry (instead of the zeros of a
    /// start from rest). `velocity` holds v at M + 1 equally spaced times `dt` apart, from the
    /// period's start to its end; the result holds, per pole, its state at those times.
    ///
    /// With v linear between samples (v_0 to v_1 over dt, E = exp(-lambda dt)), the exact step
    /// is p_1 = E p_0 - a (v_1 - E v_0) + a (v_1 - v_0) (1 - E) / (lambda dt), so one period
    /// from p = 0 gives P, and the periodic state p(T) = E_T p(T) + P is P / (1 - E_T),
    /// E_T = exp(-lambda M dt); the period is then stepped again from it. A constant v gives
    /// -a v; a harmonic v = Re[V e^{i w t}] gives Re[-a lambda / (lambda + i w) V e^{i w t}] as
    /// dt -> 0 (the Maxwell element's response).
    pub fn periodic_states(&self, velocity: &[f64], dt: f64) -> Vec<Vec<f64>> {
        let steps = velocity.len().saturating_sub(1);
        self.rates
            .iter()
            .zip(&self.weights)
            .map(|(&lambda, &a)| {
                let x = lambda * dt;
                let e = (-x).exp();
                // (1 - E) / (lambda dt), by its series where lambda dt is tiny.
                let gain = if x < 1e-8 {
                    1.0 - 0.5 * x
                } else {
                    -(-x).exp_m1() / x
                };
                let step =
                    |p: f64, v: &[f64]| e * p - a * (v[1] - e * v[0]) + a * (v[1] - v[0]) * gain;
                let from_rest = velocity.windows(2).fold(0.0, step);
                let decay = -(-x * steps as f64).exp_m1();
                let start = if decay > 0.0 {
                    from_rest / decay
                } else {
                    -a * velocity.last().copied().unwrap_or(0.0)
                };
                let mut states = Vec::with_capacity(velocity.len());
                states.push(start);
                for v in velocity.windows(2) {
                    let p = step(*states.last().unwrap_or(&start), v);
                    states.push(p);
                }
                states
            })
            .collect()
    }
}

/// One Maxwell element's impedance i w / (i w + lambda) (weight 1).
fn maxwell(omega: f64, lambda: f64) -> C64 {
    let iw = C64::new(0.0, omega);
    iw / (iw + lambda)
}

/// min |A x - b| subject to x >= 0 (Lawson and Hanson's active-set method, Solving Least Squares
/// Problems, 1974, ch. 23), A row-major m x n; each passive-set least squares by QR.
pub fn nonnegative_least_squares(a: &[f64], b: &[f64], m: usize, n: usize) -> Vec<f64> {
    let col = |j: usize| (0..m).map(move |i| a[i * n + j]);
    let residual = |x: &[f64]| -> Vec<f64> {
        (0..m)
            .map(|i| b[i] - (0..n).map(|j| a[i * n + j] * x[j]).sum::<f64>())
            .collect()
    };
    // Least squares on the passive set P by the QR factorization of its columns, A_P = Q R,
    // R z = Q^T b (nalgebra's Householder QR). The normal equations A_P^T A_P z = A_P^T b would
    // square the condition number of the Maxwell columns, nearly parallel for neighbouring
    // rates. More passive columns than rows leave z undetermined: no step (zeros), as a
    // singular R does.
    let solve_passive = |passive: &[bool]| -> Vec<f64> {
        let idx: Vec<usize> = (0..n).filter(|&j| passive[j]).collect();
        let p = idx.len();
        let mut out = vec![0.0; n];
        if p > m {
            return out;
        }
        let a_p = nalgebra::DMatrix::<f64>::from_fn(m, p, |i, u| a[i * n + idx[u]]);
        let qr = a_p.qr();
        let qtb = qr.q().transpose() * nalgebra::DVector::from_column_slice(b);
        let z = qr
            .r()
            .solve_upper_triangular(&qtb)
            .unwrap_or_else(|| nalgebra::DVector::zeros(p));
        for (u, &j) in idx.iter().enumerate() {
            out[j] = z[u];
        }
        out
    };
    let mut x = vec![0.0; n];
    let mut passive = vec![false; n];
    let tol = 1e-12;
    for _outer in 0..3 * n {
        let res = residual(&x);
        let grad: Vec<f64> = (0..n)
            .map(|j| col(j).zip(&res).map(|(aij, r)| aij * r).sum())
            .collect();
        let Some((jmax, &gmax)) = grad
            .iter()
            .enumerate()
            .filter(|(j, _)| !passive[*j])
            .max_by(|a, b| a.1.total_cmp(b.1))
        else {
            break;
        };
        if gmax <= tol {
            break;
        }
        passive[jmax] = true;
        loop {
            let z = solve_passive(&passive);
            if (0..n).all(|j| !passive[j] || z[j] > 0.0) {
                x = z;
                break;
            }
            // Step back to the boundary and drop the variables that hit zero.
            let mut alpha = 1.0f64;
            for j in 0..n {
                if passive[j] && z[j] <= 0.0 {
                    alpha = alpha.min(x[j] / (x[j] - z[j]));
                }
            }
            for j in 0..n {
                x[j] += alpha * (z[j] - x[j]);
                if passive[j] && x[j] <= tol {
                    passive[j] = false;
                    x[j] = 0.0;
                }
            }
        }
    }
    x
}

#[cfg(test)]
mod tests {
    use super::*;

    /// e^z K_nu(z) from the integral representation K_nu(z) = int_0^inf exp(-z cosh t)
    /// cosh(nu t) dt by the trapezoidal rule (geometric convergence for this analytic, doubly
    /// exponentially decaying integrand): an independent check on Amos' algorithm.
    fn bessel_k_scaled_by_quadrature(nu: u32, z: C64) -> C64 {
        // exp(-z (cosh t - 1)) is below e^-46 ~ 1e-20 once Re z (cosh t - 1) > 46.
        let t_max = (1.0 + 46.0 / z.re).acosh();
        // Resolve both the decay and the phase Im z (cosh t - 1), whose rate is at most
        // |z| sinh(t_max): at least 60 points per radian and per unit of t.
        let rate = 1.0 + z.norm() * t_max.sinh();
        let n = ((60.0 * rate * t_max).ceil() as usize).clamp(2000, 400_000);
        let h = t_max / n as f64;
        let mut sum = C64::new(0.0, 0.0);
        for i in 0..=n {
            let t = i as f64 * h;
            let w = if i == 0 || i == n { 0.5 } else { 1.0 };
            sum += (-(z * (t.cosh() - 1.0))).exp() * (nu as f64 * t).cosh() * w;
        }
        sum * h
    }

    /// The argument Gamma_circ passes: z = -i sqrt(i Re_w).
    fn sader_argument(reynolds: f64) -> C64 {
        -C64::i() * (C64::i() * reynolds).sqrt()
    }

    /// The periodic states against the closed forms: -a V for a constant velocity V; for
    /// v = V cos(w t) the Maxwell element's steady response Re[-a lambda / (lambda + i w) V
    /// e^{i w t}] at every sample of the period, for a slow, a matched and a fast pole (the sampled
    /// history's linear interpolation errs by O((w dt)^2): 320 samples per period, 1e-4).
    #[test]
    fn periodic_states_are_the_maxwell_response_to_a_steady_drive() {
        let kernel = MemoryKernel {
            drag: 0.0,
            added_mass: 0.0,
            rates: vec![2.0, 60.0, 3.0e4],
            weights: vec![0.5, 2.0, 0.1],
            band: (1.0, 10.0),
        };
        let (w, v0, m) = (2.0 * PI * 10.0, 0.3, 320);
        let period = 2.0 * PI / w;
        let dt = period / m as f64;
        let constant = kernel.periodic_states(&vec![v0; m + 1], dt);
        for (p, a) in constant.iter().zip(&kernel.weights) {
            assert!(
                p.iter().all(|p| (p + a * v0).abs() < 1e-12 * a * v0),
                "{p:?}"
            );
        }
        // Start the history at a phase 0.7 so that the end state is not at a zero of cos.
        let v: Vec<f64> = (0..=m)
            .map(|i| v0 * (w * i as f64 * dt + 0.7).cos())
            .collect();
        let states = kernel.periodic_states(&v, dt);
        for ((p, &a), &lam) in states.iter().zip(&kernel.weights).zip(&kernel.rates) {
            let scale = a * v0 * lam / (lam * lam + w * w).sqrt();
            for (i, p) in p.iter().enumerate() {
                let phase = C64::new(0.0, w * i as f64 * dt + 0.7).exp();
                let response = -a * lam / C64::new(lam, w) * v0 * phase;
                assert!(
                    (p - response.re).abs() < 1e-4 * scale,
                    "{i}: {p} vs {}",
                    response.re
                );
            }
        }
    }

    #[test]
    fn kernel_load_is_minus_drag_and_states_and_its_derivative_the_instant_stiffness() {
        // -(c_0 v + sum (p_k + a_k v)) by hand for c_0 = 0.5, a = (2, 3), p = (0.25, -1), v = 0.75:
        // -(0.375 + 0.25 + 1.5 - 1 + 2.25) = -3.375; d/dv = -(0.5 + 2 + 3) = -5.5, and the
        // load is linear in v (exact difference).
        let kernel = MemoryKernel {
            drag: 0.5,
            added_mass: 0.0,
            rates: vec![1.0, 10.0],
            weights: vec![2.0, 3.0],
            band: (1.0, 10.0),
        };
        let p = [0.25, -1.0];
        assert_eq!(kernel.load(0.75, &p), -3.375);
        assert_eq!(kernel.load_dv(), -5.5);
        assert_eq!(
            kernel.load(1.75, &p) - kernel.load(0.75, &p),
            kernel.load_dv()
        );
    }

    #[test]
    fn bessel_k_matches_real_values() {
        // Abramowitz & Stegun Table 9.8: K0(1) = 0.4210244382, K1(1) = 0.6019072302;
        // K0(5) = 3.691098334e-3, K1(5) = 4.044613445e-3 (10 digits: the tolerances).
        let e = std::f64::consts::E;
        let (k0, k1) = bessel_k01_scaled(C64::new(1.0, 0.0)).unwrap();
        assert!((k0.re / e - 0.4210244382).abs() < 1e-9 && k0.im == 0.0);
        assert!((k1.re / e - 0.6019072302).abs() < 1e-9);
        let (k05, k15) = bessel_k01_scaled(C64::new(5.0, 0.0)).unwrap();
        assert!((k05.re / 5f64.exp() / 3.691098334e-3 - 1.0).abs() < 1e-8);
        assert!((k15.re / 5f64.exp() / 4.044613445e-3 - 1.0).abs() < 1e-8);
    }

    #[test]
    fn bessel_k_matches_scipy_kve_on_the_sader_argument() {
        // scipy.special.kve(nu, -1j*sqrt(1j*Re)) (scipy 1.17.1, its own Amos build), printed to
        // 17 digits: two independent builds of one algorithm agree to a few ulps, so 1e-14.
        let table = [
            (
                1e-3,
                (3.667751260542201, 0.7201631790294891),
                (23.317208253306173, 22.388122657372474),
            ),
            (
                1e-1,
                (1.7707753817680005, 0.5317394155239784),
                (3.0335290441717553, 2.3246087062455407),
            ),
            (
                1.0,
                (1.0942362718997374, 0.38546769944658155),
                (1.348527772005139, 0.8226368845584856),
            ),
            (
                10.0,
                (0.6395645674293933, 0.24786185634950503),
                (0.6848639558313714, 0.34026364197536907),
            ),
            (
                1e3,
                (0.20556629667339732, 0.08449063710346283),
                (0.20692975327529003, 0.08770822891266018),
            ),
            (
                1e5,
                (0.065103456223455, 0.02694546546585411),
                (0.06514615157987973, 0.02704829801678307),
            ),
        ];
        for (re, k0_ref, k1_ref) in table {
            let (k0, k1) = bessel_k01_scaled(sader_argument(re)).unwrap();
            for (k, (kr, ki)) in [(k0, k0_ref), (k1, k1_ref)] {
                let reference = C64::new(kr, ki);
                let err = (k - reference).norm() / reference.norm();
                assert!(
                    err < 1e-14,
                    "Re_w = {re}: {k} vs scipy {reference} ({err:.1e})"
                );
            }
        }
    }

    #[test]
    fn bessel_k_matches_the_quadrature_over_the_reynolds_range() {
        // Re_w 1e-3 .. 1e5, four per decade: the memory kernel's band of a millimetre sheet
        // driven at 1-100 Hz in water spans Re_w ~ 0.1 .. 1e4. The trapezoidal sum converges
        // geometrically, its error is the rounding of its ~1e4 terms: 1e-12 relative.
        for i in 0..=32 {
            let re = 10f64.powf(-3.0 + i as f64 / 4.0);
            let z = sader_argument(re);
            let (k0, k1) = bessel_k01_scaled(z).unwrap();
            for (nu, k) in [(0, k0), (1, k1)] {
                let reference = bessel_k_scaled_by_quadrature(nu, z);
                let err = (k - reference).norm() / reference.norm();
                assert!(
                    err < 1e-12,
                    "Re_w = {re}, K_{nu}: {k} vs {reference} ({err:.1e})"
                );
            }
        }
    }

    /// Timing, not a check (run with --ignored --nocapture): Gamma_rect over the Re_w range by
    /// Amos' K and by the quadrature it replaced, and the largest difference between the two.
    #[test]
    #[ignore]
    fn time_gamma_rectangular_amos_against_quadrature() {
        let reynolds: Vec<f64> = (0..=32)
            .map(|i| 10f64.powf(-3.0 + i as f64 / 4.0))
            .collect();
        let by_quadrature = |re: f64| {
            let z = sader_argument(re);
            let ratio = bessel_k_scaled_by_quadrature(1, z) / bessel_k_scaled_by_quadrature(0, z);
            rectangular_correction(re) * (C64::new(1.0, 0.0) + ratio * 4.0 / z)
        };
        let start = std::time::Instant::now();
        let old: Vec<C64> = reynolds.iter().map(|&re| by_quadrature(re)).collect();
        let t_old = start.elapsed().as_secs_f64() / reynolds.len() as f64;
        let rounds = 1000;
        let start = std::time::Instant::now();
        let mut new = Vec::new();
        for _ in 0..rounds {
            new = reynolds.iter().map(|&re| gamma_rectangular(re)).collect();
        }
        let t_new = start.elapsed().as_secs_f64() / (rounds * reynolds.len()) as f64;
        let worst = old
            .iter()
            .zip(&new)
            .map(|(o, n)| (o - n).norm() / o.norm())
            .fold(0.0, f64::max);
        println!(
            "gamma_rectangular: quadrature {:.1} us, Amos {:.3} us a value ({:.0}x); max rel diff {worst:.1e}",
            t_old * 1e6,
            t_new * 1e6,
            t_old / t_new
        );
    }

    #[test]
    fn bessel_k_of_complex_argument_obeys_k0_prime_is_minus_k1() {
        // DLMF 10.29.3: K_0'(z) = -K_1(z), by central differences along the real direction
        // (truncation h^2 |K_0'''| ~ 1e-10, rounding 1e-16/h ~ 1e-11: 1e-7 is loose); and
        // conjugate symmetry K(conj z) = conj K(z).
        let z = C64::new(3.0, -3.0);
        let h = 1e-5;
        let k0 = |z: C64| bessel_k01_scaled(z).unwrap().0 * (-z).exp();
        let d = (k0(z + h) - k0(z - h)) / (2.0 * h);
        let k1 = bessel_k01_scaled(z).unwrap().1 * (-z).exp();
        assert!((d + k1).norm() / k1.norm() < 1e-7, "{d} vs {k1}");
        let conj = bessel_k01_scaled(z.conj()).unwrap().1;
        assert!((conj - bessel_k01_scaled(z).unwrap().1.conj()).norm() < 1e-12);
    }

    #[test]
    fn bessel_k_refuses_zero_and_non_finite_arguments() {
        assert!(bessel_k01_scaled(C64::new(0.0, 0.0)).is_err());
        assert!(bessel_k01_scaled(C64::new(f64::NAN, 1.0)).is_err());
    }

    #[test]
    #[should_panic(expected = "Sader's Gamma_circ needs 0 < Re_w")]
    fn circular_function_refuses_zero_reynolds() {
        gamma_circular(0.0);
    }

    #[test]
    fn circular_function_tends_to_potential_flow_plus_stokes_layer() {
        // Large Re: Gamma_circ = 1 + 2 sqrt(2)(1 + i)/sqrt(Re) + O(1/Re).
        for re in [1e4, 1e6] {
            let g = gamma_circular(re);
            let s = 2.0 * 2f64.sqrt() / re.sqrt();
            assert!((g.re - 1.0 - s).abs() < 3.0 / re, "{re}: {g}");
            assert!((g.im - s).abs() < 3.0 / re, "{re}: {g}");
        }
        // Small Re (DLMF 10.30.2-3: K_1 ~ 1/z, K_0 ~ -ln(z/2) - gamma_E): Gamma_circ ~
        // 1 + 4 i / (Re (-ln(z/2) - gamma_E)), with relative corrections O(|z|^2 ln|z|) ~ 1e-2.
        let re = 1e-3;
        let z = -C64::i() * (C64::i() * re).sqrt();
        let asym = C64::new(1.0, 0.0) + C64::i() * 4.0 / ((-(z / 2.0).ln() - 0.5772156649) * re);
        let g = gamma_circular(re);
        assert!((g - asym).norm() / asym.norm() < 1e-2, "{g} vs {asym}");
    }

    #[test]
    fn rectangular_correction_is_near_one_at_high_reynolds() {
        let o = rectangular_correction(1e4);
        assert!((o.re - 1.0).abs() < 0.02 && o.im.abs() < 0.01, "{o}");
        // Beyond its range the fit is held at the end value.
        assert_eq!(rectangular_correction(1e6), rectangular_correction(1e4));
    }

    #[test]
    fn blade_impedance_limits() {
        let blade = BladeImpedance {
            fluid_density: 1000.0,
            viscosity: 1e-3,
            width: 1e-3,
            immersion: 1.0,
        };
        // High frequency: the added mass tends to (pi/4) rho W^2.
        let w = 4e4 * 4.0 * 1e-3 / (1000.0 * 1e-6 * 1e-6) * 1e-6; // Re_w = 4e4 (Omega held at 1e4)
        let (m, _) = blade.normal_mass_damping(w);
        assert!((m / blade.potential_added_mass() - 1.0).abs() < 0.05);
        // Skin friction: |Z_t| = 2 W sqrt(w rho mu), phase 45 degrees.
        let zt = blade.tangential(100.0);
        assert!((zt.re - zt.im).abs() < 1e-15);
        assert!((zt.norm() - 2.0 * 1e-3 * (100.0f64 * 1000.0 * 1e-3).sqrt()).abs() < 1e-12);
        // Half on a free surface.
        let half = BladeImpedance {
            immersion: 0.5,
            ..blade
        };
        assert!((half.normal(300.0) - blade.normal(300.0) * 0.5).norm() < 1e-15);
    }

    /// The NNLS optimum by enumeration: for full column rank the minimizer is unique and is the
    /// unconstrained least squares on one subset S of the columns (zero elsewhere) with every
    /// entry positive; the best such candidate over all 2^n subsets (each solved by SVD, a method
    /// independent of the QR under test) is it.
    fn nnls_by_enumeration(a: &[f64], b: &[f64], m: usize, n: usize) -> Vec<f64> {
        let bv = nalgebra::DVector::from_column_slice(b);
        let mut best = (bv.norm_squared(), vec![0.0; n]);
        for mask in 1u32..(1 << n) {
            let idx: Vec<usize> = (0..n).filter(|&j| mask & (1 << j) != 0).collect();
            let a_s = nalgebra::DMatrix::<f64>::from_fn(m, idx.len(), |i, u| a[i * n + idx[u]]);
            let z = a_s.clone().svd(true, true).solve(&bv, 1e-14).unwrap();
            if z.iter().all(|&v| v > 0.0) {
                let cost = (&a_s * &z - &bv).norm_squared();
                if cost < best.0 {
                    let mut x = vec![0.0; n];
                    for (u, &j) in idx.iter().enumerate() {
                        x[j] = z[u];
                    }
                    best = (cost, x);
                }
            }
        }
        best.1
    }

    #[test]
    fn nnls_matches_the_optimum_by_enumeration_on_maxwell_columns() {
        // The pole fit's own kind of matrix: 6 Maxwell elements (rates a factor 3 apart) at 12
        // frequencies, real and imaginary rows, and a target that needs some weights clipped.
        let rates: Vec<f64> = (0..6).map(|k| 10f64 * 3.0f64.powi(k)).collect();
        let omegas: Vec<f64> = (0..12).map(|i| 5.0 * 1.8f64.powi(i)).collect();
        let (m, n) = (2 * omegas.len(), rates.len());
        let mut a = vec![0.0; m * n];
        let mut b = vec![0.0; m];
        for (i, &w) in omegas.iter().enumerate() {
            // Positive weights on two poles, a negative one on a third, and a non-Maxwell part.
            let z = maxwell(w, 25.0) * 2.0 - maxwell(w, 300.0) * 0.7
                + maxwell(w, 2000.0) * 1.5
                + C64::new(0.0, 1e-3 * w);
            b[2 * i] = z.re;
            b[2 * i + 1] = z.im;
            for (k, &lam) in rates.iter().enumerate() {
                let e = maxwell(w, lam);
                a[(2 * i) * n + k] = e.re;
                a[(2 * i + 1) * n + k] = e.im;
            }
        }
        let x = nonnegative_least_squares(&a, &b, m, n);
        let reference = nnls_by_enumeration(&a, &b, m, n);
        assert!(x.contains(&0.0), "a clipped weight: {x:?}");
        // Both solve the same well-posed problem (the columns are independent); 1e-9 leaves
        // room for the conditioning of 6 Maxwell columns (cond ~ 1e3) on rounding 1e-16.
        for (u, v) in x.iter().zip(&reference) {
            assert!(
                (u - v).abs() < 1e-9 * (1.0 + v.abs()),
                "{x:?} vs {reference:?}"
            );
        }
    }

    #[test]
    fn nnls_recovers_a_nonnegative_solution_and_clips_a_negative_one() {
        // A = I (3x3), b = (1, -2, 3): x = (1, 0, 3).
        let a = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        let x = nonnegative_least_squares(&a, &[1.0, -2.0, 3.0], 3, 3);
        assert!((x[0] - 1.0).abs() < 1e-12 && x[1] == 0.0 && (x[2] - 3.0).abs() < 1e-12);
        // An exactly representable positive combination of two Maxwell elements is recovered.
        let target = |w: f64| C64::new(0.1, 0.0) + maxwell(w, 10.0) * 2.0 + maxwell(w, 1e3) * 0.5;
        let k = MemoryKernel::fit(&target, 0.1, 0.0, 1.0, 1e4).unwrap();
        assert!(k.max_relative_error(&target, 200) < 1e-3);
        assert!(k.weights.iter().all(|&a| a >= 0.0));
    }

    #[test]
    fn pole_grid_spans_the_band_and_its_margins_log_evenly() {
        // Band 1 .. 100 rad/s, margin 10: 0.1 .. 1000, four decades; 3 per decade is 12 steps,
        // 13 rates 10^(k/3 - 1); 2 per decade with margin 3: log10(9 * 100) = 2.954 decades,
        // ceil(5.91) = 6 steps from 1/3 to 300.
        let rates = PoleGrid::default().rates(1.0, 100.0);
        assert_eq!(rates.len(), 13);
        for (k, r) in rates.iter().enumerate() {
            let want = 10f64.powf(k as f64 / 3.0 - 1.0);
            assert!((r / want - 1.0).abs() < 1e-12, "{k}: {r} vs {want}");
        }
        let coarse = PoleGrid {
            per_decade: 2,
            margin: 3.0,
        }
        .rates(1.0, 100.0);
        assert_eq!(coarse.len(), 7);
        assert!((coarse[0] * 3.0 - 1.0).abs() < 1e-12 && (coarse[6] / 300.0 - 1.0).abs() < 1e-12);
        let bad = PoleGrid {
            per_decade: 0,
            margin: 10.0,
        };
        let target = |w: f64| C64::new(1.0, w);
        let refused = MemoryKernel::fit_on_poles(
            &target,
            (0.5, 0.0),
            (1.0, 10.0),
            FitRows::RelativeToMagnitude,
            bad,
        );
        assert_eq!(refused, Err(KernelError::BadPoles(bad)));
    }

    #[test]
    fn stokes_layer_kernel_error_falls_with_pole_density() {
        // The skin friction of the Fig. 9 swimmer's section on water (W = 0.85 mm, one face,
        // c_0 = 1.2e-3 Pa s) over the default band of a 40 Hz drive. Measured: max error over
        // the band 4.9e-4, 2.5e-4, 1.7e-4 at 2, 3, 4 poles per decade, 1.8e-2 with the poles
        // only a factor 3 beyond the band. The bounds leave a factor 2 and check the order:
        // density helps, the margin beyond the band matters more.
        let blade = BladeImpedance {
            fluid_density: 1000.0,
            viscosity: 1e-3,
            width: 0.85e-3,
            immersion: 0.5,
        };
        let (lo, hi) = (2.0 * PI * 20.0, 2.0 * PI * 1600.0);
        let target = |w: f64| blade.tangential(w);
        let error = |per_decade, margin| {
            let poles = PoleGrid { per_decade, margin };
            let rows = FitRows::RelativeToMagnitude;
            let k = MemoryKernel::fit_on_poles(&target, (1.2e-3, 0.0), (lo, hi), rows, poles);
            k.unwrap().max_relative_error(&target, 400)
        };
        let (e2, e3, e4, narrow) = (
            error(2, 10.0),
            error(3, 10.0),
            error(4, 10.0),
            error(3, 3.0),
        );
        assert!(
            e2 < 1e-3 && e3 < 6e-4 && e4 < 4e-4,
            "{e2:.2e} {e3:.2e} {e4:.2e}"
        );
        assert!(
            e4 < e3 && e3 < e2 && narrow > 1e-2,
            "{e2:.2e} {e3:.2e} {e4:.2e} {narrow:.2e}"
        );
    }

    #[test]
    fn sader_kernel_fits_over_two_decades_to_a_percent() {
        let blade = BladeImpedance {
            fluid_density: 1000.0,
            viscosity: 1e-3,
            width: 1.31e-3,
            immersion: 1.0,
        };
        let (lo, hi) = (2.0 * PI * 4.0, 2.0 * PI * 400.0);
        let kn = MemoryKernel::normal(&blade, 3e-3, lo, hi).unwrap();
        let en = kn.max_relative_error(&|w| blade.normal(w), 400);
        let kt = MemoryKernel::tangential(&blade, 2e-3, lo, hi).unwrap();
        let et = kt.max_relative_error(&|w| blade.tangential(w), 400);
        assert!(
            en < 0.01 && et < 0.01,
            "normal {en:.2e}, tangential {et:.2e}"
        );
        // Passive, and the slow limit is the quasi-steady drag.
        assert!(kn.weights.iter().all(|&a| a >= 0.0));
        assert!((kn.impedance(1e-9).re - 3e-3).abs() < 1e-9);
    }
}
