//! The added mass of a floating sheet under the two limits of the water surface beside it:
//! pressure release (`p = 0` there, a clean surface at high frequency) and a rigid lid (`w = 0`
//! there, shear-free: a surface made stiff by capillarity), and the factor the second puts on
//! the unsteady model's added mass.
//!
//! # The problem
//! A strip `|y| < W/2` of the water surface `z = 0` (liquid in `z < 0`) carries the normal
//! velocity `Re[w e^{i(omega t - k x)}]`, uniform across its width (the sheet's section moves
//! rigidly). The inviscid flow is `phi = Re[psi(y, z) e^{i(omega t - k x)}]` with
//!
//! ```text
//!   psi_yy + psi_zz - k^2 psi = 0  (z < 0),   psi_z(y, 0) = w  (|y| < W/2),   psi -> 0 (z -> -inf)
//! ```
//!
//! and one more condition on the surface beside the strip, `|y| > W/2`. The pressure
//! `p = -rho phi_t` on the strip gives the load per length `F = -i omega rho int psi(y, 0) dy`,
//! `-m dw/dt` with the added mass per length `m = (rho / w) int_strip psi(y, 0) dy`. In Fourier
//! form across the width, `psi = (1/2pi) int A(eta) e^{gamma z} e^{i eta y} d eta`,
//! `gamma = sqrt(eta^2 + k^2)`.
//!
//! **Rigid lid** ([`rigid_lid_added_mass`]): `psi_z = 0` beside the strip, so `psi_z` is known on
//! the whole plane, `psi_z(y, 0) = w chi(y)` (`chi` the strip's indicator), `A = w chi^ / gamma`,
//! and since the transform of `pi / gamma` is `K_0(k |y|)` (the Rayleigh integral of a source
//! line)
//!
//! ```text
//!   psi(y, 0) = (w / pi) int_strip K_0(k |y - y'|) dy',
//!   m_lid = (rho / pi) int int_strip K_0(k |y - y'|) dy dy'
//!         = (rho / 2 pi) int [2 sin(eta W / 2) / eta]^2 / sqrt(eta^2 + k^2) d eta.
//! ```
//!
//! With `u = y - y'` the double integral is `2 int_0^W (W - u) K_0(k u) du`; with
//! `int_0^x t K_0(t) dt = 1 - x K_1(x)` and `kappa = k W`,
//!
//! ```text
//!   m_lid / (rho W^2) = (2 / pi) [ J(kappa) / kappa - (1 - kappa K_1(kappa)) / kappa^2 ],
//!   J(x) = int_0^x K_0(t) dt  (J(inf) = pi / 2).
//! ```
//!
//! Limits: `kappa -> 0`, `K_0(t) ~ ln(2 / t) - gamma_E`: `m_lid / (rho W^2) ~ (1/pi)
//! [ln(2 / kappa) - gamma_E + 3/2]`, log-divergent (a 2-D source line under a lid carries
//! unbounded kinetic energy); `kappa -> inf`: `m_lid ~ rho W / k - (2 / pi) rho / k^2` (the
//! plane wave's `rho / k` per area, less its two edges, the rest exponentially small).
//!
//! **Pressure release** ([`pressure_release_added_mass`]): `psi = 0` beside the strip, the
//! lower half of the full-space plate's odd flow, so `m_pr = m_full / 2`. A mixed problem:
//! `psi(y, 0) = g(y)` is supported on the strip and `(1/2pi) int gamma g^ e^{i eta y} d eta = w`
//! on it. With `a = W/2`, `t = y / a`, `g = w a sum_j c_j sqrt(1 - t^2) U_{2j}(t)` (Chebyshev
//! functions of the second kind, even in `t`, with the square-root edge behaviour; their
//! transform is `pi (2j + 1) (-1)^j J_{2j+1}(s) / s`, `s = eta a`), Galerkin's equations on the
//! same functions are
//!
//! ```text
//!   sum_j A_ij c_j = (pi / 2) delta_i0,
//!   A_ij = pi (2i + 1)(2j + 1) (-1)^{i - j} int_0^inf sqrt(s^2 + (k a)^2) J_{2i+1}(s) J_{2j+1}(s) / s^2 ds,
//!   m_pr / (rho W^2) = (pi / 8) c_0.
//! ```
//!
//! At `k = 0` (`sqrt -> s`) Weber-Schafheitlin's integral makes `A` diagonal, `A_ii = pi (2i + 1)
//! / 2`, so `c_0 = 1` and `m_pr = (pi / 8) rho W^2`, the strip's value the unsteady model uses
//! ([`super::unsteady::BladeImpedance::potential_added_mass`], halved on water): that part is
//! exact, and the rest, `sqrt(s^2 + (ka)^2) - s = (ka)^2 / (sqrt(s^2 + (ka)^2) + s)`, decays
//! like `1/s` so its integrand falls like `s^-4`: Gauss-Legendre on unit panels up to
//! `S = 200 + 40 k a` (the tail `(ka)^2 / (6 pi S^3)` below 1e-7 of `A_00`), with
//! [`galerkin_functions`]. Limits: `pi / 8` as `kappa -> 0`; `m_pr ~ rho W / k - rho / k^2` as
//! `kappa -> inf`, the same plane wave less its edges. The edge: for the half-strip `y < 0`
//! (`psi_z = w` there, `psi = 0` for `y > 0`), with `G(s) = int psi(y, 0) e^{-isy} dy`
//! analytic for `Im s > 0` and `gamma = sqrt(s + ik) sqrt(s - ik)`, Wiener and Hopf's
//! factorization gives `G = i w / (s sqrt(-ik) sqrt(s + ik))`; the excess over the plane value,
//! `int_{-inf}^0 (psi - w/k) dy = lim_{s -> 0} (G - i w / (s k)) = -w / (2 k^2)` per edge
//! (the rigid lid's is `-w / (pi k^2)`, from its closed form). So both meet the plane wave with
//! `R(kappa) -> (1 - 2 / (pi kappa)) / (1 - 1 / kappa)`, up to terms exponentially small in
//! `kappa` (the edges' interaction across the width).
//!
//! # Which limit holds
//! Beside the sheet the surface moves with the flow, `eta_t = phi_z`, and is held by capillarity
//! and gravity, `p = -rho phi_t = -(sigma nabla^2 - rho g) eta`; for a disturbance of
//! wavenumber `K >= k` along the surface that is `phi_z = phi K / Ca_K`,
//! `Ca_K = (sigma K^3 + rho g K) / (rho omega^2)`. `Ca_K >> 1` makes `phi_z` small against
//! `K phi`: the rigid lid; `Ca_K << 1` makes `phi` small: pressure release. The flow beside the
//! sheet carries `K >= k` (the wave's) and `K ~ 1/W` across, so the lid holds when
//! `sigma k^3 / (rho omega^2) >> 1` (gravity, `g k / omega^2`, adds to it; it matters only for
//! `k` below the inverse capillary length). Below `Ca_k = 1` the sheet radiates capillary waves
//! sideways (`K = k_c > k`, `sigma k_c^3 = rho omega^2`), and near it the surface is in neither
//! limit: neither has those waves.
//!
//! # The factor on the rod's added mass
//! The unsteady model gives a floating section the strip's `(pi/8) rho W^2`, its pressure-release
//! value at `kW -> 0`, in Lighthill's reactive load and as the memory kernel's `m_inf`.
//! Under a rigid lid ([`SurfaceCondition::RigidLid`]) it is multiplied by
//! `R(kappa) = m_lid(kappa) / m_pr(kappa)` at the drive's wave ([`added_mass_factor`]): the lid
//! changes the potential flow, and `R` carries its change at the sheet's wave onto the strip's
//! value, whose finite-width change the model does not take (module doc of
//! [`super::finite_width`], "Why not the added mass"). One constant, not a law in frequency:
//! Lighthill's load has one instantaneous `m` for the momentum a section carries and the momentum
//! it sheds, the same in every harmonic and in the nonlinear flux. The drive's `kappa` is the
//! one the motion mostly has; its harmonics `n kappa` have `R` nearer 1, so the constant
//! overstates their added mass. The kernel's target gains the same inviscid mass,
//! [`SurfaceBlade::normal`]: `Z + i omega (R - 1) m`, and the kernel is the pressure-release one
//! with `m_inf` times `R` ([`SurfaceBlade::kernel`]): its memory (the Stokes layers' damping and
//! their share of the added mass) is the pressure-release surface's.
use std::f64::consts::PI;

use nalgebra::{Complex, DMatrix, DVector};

use super::finite_width::WavingBlade;
use super::oscillatory_resistance::gauss_legendre;
use super::unsteady::{bessel_k01_scaled, MemoryKernel};

type C64 = Complex<f64>;

/// The `kW` range the laws are computed over: below it the rigid lid's closed form loses
/// digits to cancellation (`1 - kappa K_1`), above it the Galerkin system grows past a few
/// hundred functions (a wave more than 15 wavelengths across the width).
pub const KAPPA_RANGE: (f64, f64) = (1e-3, 100.0);

/// The condition on the water surface beside a floating sheet.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SurfaceCondition {
    /// `p = 0` beside the sheet: a clean surface at high frequency (half the submerged load).
    #[default]
    PressureRelease,
    /// `w = 0` beside the sheet, shear-free: a capillary-stiff surface.
    RigidLid,
}

/// Why a surface law could not be evaluated.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum SurfaceError {
    /// `kW` outside [`KAPPA_RANGE`] (or not finite).
    #[error("the surface's added mass needs kW in [{}, {}] (got kW = {kappa})", KAPPA_RANGE.0, KAPPA_RANGE.1)]
    KappaOutOfRange { kappa: f64 },
    /// The rigid lid needs a travelling wave to give its wavenumber (its `kW -> 0` limit diverges).
    #[error(
        "a rigid lid needs the sheet's travelling wave: its added mass diverges like ln(1/kW) \
         without one"
    )]
    NoWave,
    /// The Galerkin matrix was not positive definite (not reached inside [`KAPPA_RANGE`]).
    #[error("the pressure-release Galerkin system at kW = {kappa} is not positive definite")]
    Galerkin { kappa: f64 },
    /// Amos' Bessel functions refused an argument (not reached inside [`KAPPA_RANGE`]).
    #[error("Bessel function at {argument}: {message}")]
    Bessel { argument: f64, message: String },
}

fn check_kappa(kappa: f64) -> Result<(), SurfaceError> {
    if (KAPPA_RANGE.0..=KAPPA_RANGE.1).contains(&kappa) {
        Ok(())
    } else {
        Err(SurfaceError::KappaOutOfRange { kappa })
    }
}

/// `(K_0(x), K_1(x))` for real `x > 0`.
fn bessel_k01(x: f64) -> Result<(f64, f64), SurfaceError> {
    let (k0, k1) = bessel_k01_scaled(C64::new(x, 0.0)).map_err(|e| SurfaceError::Bessel {
        argument: x,
        message: e.to_string(),
    })?;
    let decay = (-x).exp();
    Ok((k0.re * decay, k1.re * decay))
}

/// `int_0^x K_0(t) dt`: tanh-sinh on `[0, min(x, 1)]` (the logarithmic singularity at 0),
/// 16-point Gauss-Legendre on unit panels beyond, up to 40 (`int_40^inf K_0 < 1e-18`).
pub fn bessel_k0_integral(x: f64) -> Result<f64, SurfaceError> {
    let first = x.min(1.0);
    let mut sum = 0.0;
    // tanh-sinh: t = h j, q = (pi/2) sinh|t|, nodes first / (1 + e^{2q}) from either end
    let h = 1.0 / 64.0;
    for j in -256i32..=256 {
        let t = h * j as f64;
        let q = 0.5 * PI * t.abs().sinh();
        let gap = first / (1.0 + (2.0 * q).exp());
        let weight = h * first * 0.5 * PI * t.cosh() / (2.0 * q.cosh().powi(2));
        let node = if j < 0 { gap } else { first - gap };
        if node > 0.0 && weight > 0.0 {
            sum += weight * bessel_k01(node)?.0;
        }
    }
    let rule = gauss_legendre(16);
    let mut start = 1.0;
    while start < x.min(40.0) {
        let end = (start + 1.0).min(x);
        for &(u, wt) in &rule {
            sum += (end - start) * wt * bessel_k01(start + (end - start) * u)?.0;
        }
        start = end;
    }
    Ok(sum)
}

/// `m_lid / (rho W^2)` at `kappa = k W` (module doc): `(2/pi) [J / kappa - (1 - kappa K_1) /
/// kappa^2]`.
pub fn rigid_lid_added_mass(kappa: f64) -> Result<f64, SurfaceError> {
    check_kappa(kappa)?;
    let j = bessel_k0_integral(kappa)?;
    let (_, k1) = bessel_k01(kappa)?;
    Ok(2.0 / PI * (j / kappa - (1.0 - kappa * k1) / (kappa * kappa)))
}

/// The Galerkin functions a pressure-release solution at `kappa` takes (module doc):
/// `10 + 2 ceil(k a)`, the edges' layers `1 / k` wide resolved by the Chebyshev functions'
/// clustering there (measured: the added mass moves by below 1e-7 from this count to twice it,
/// `kappa` 0.01 to 100, unit test).
pub fn galerkin_functions(kappa: f64) -> usize {
    10 + 2 * (0.5 * kappa).ceil() as usize
}

/// `m_pr / (rho W^2)` at `kappa = k W` (module doc), [`galerkin_functions`] functions.
pub fn pressure_release_added_mass(kappa: f64) -> Result<f64, SurfaceError> {
    check_kappa(kappa)?;
    pressure_release_galerkin(kappa, galerkin_functions(kappa))
}

/// `m_pr / (rho W^2)` at `kappa` from `n` even Chebyshev functions (module doc).
pub fn pressure_release_galerkin(kappa: f64, n: usize) -> Result<f64, SurfaceError> {
    let ka = 0.5 * kappa;
    let end = 200.0 + 40.0 * ka;
    let rule = gauss_legendre(16);
    // b[i][j] = int_0^S (sqrt(s^2 + ka^2) - s) J_{2i+1} J_{2j+1} / s^2 ds
    let mut b = DMatrix::<f64>::zeros(n, n);
    let mut orders = vec![C64::new(0.0, 0.0); 2 * n];
    let mut odd = vec![0.0; n];
    let mut start = 0.0;
    while start < end {
        for &(u, wt) in &rule {
            let s = start + u;
            complex_bessel::besselj_seq_into(
                1.0,
                C64::new(s, 0.0),
                complex_bessel::Scaling::Unscaled,
                &mut orders,
            )
            .map_err(|e| SurfaceError::Bessel {
                argument: s,
                message: e.to_string(),
            })?;
            let excess = ka * ka / ((s * s + ka * ka).sqrt() + s);
            let scale = wt * excess / (s * s);
            for (i, o) in odd.iter_mut().enumerate() {
                *o = orders[2 * i].re;
            }
            for i in 0..n {
                for j in 0..=i {
                    b[(i, j)] += scale * odd[i] * odd[j];
                }
            }
        }
        start += 1.0;
    }
    let a = DMatrix::<f64>::from_fn(n, n, |i, j| {
        let (lo, hi) = (i.min(j), i.max(j));
        let sign = if (i + j) % 2 == 0 { 1.0 } else { -1.0 };
        let diagonal = if i == j {
            PI * (2 * i + 1) as f64 / 2.0
        } else {
            0.0
        };
        diagonal + PI * ((2 * i + 1) * (2 * j + 1)) as f64 * sign * b[(hi, lo)]
    });
    let mut rhs = DVector::<f64>::zeros(n);
    rhs[0] = PI / 2.0;
    let c = a
        .cholesky()
        .map(|ch| ch.solve(&rhs))
        .ok_or(SurfaceError::Galerkin { kappa })?;
    Ok(PI / 8.0 * c[0])
}

/// `R(kappa) = m_lid / m_pr` (module doc).
pub fn rigid_lid_ratio(kappa: f64) -> Result<f64, SurfaceError> {
    Ok(rigid_lid_added_mass(kappa)? / pressure_release_added_mass(kappa)?)
}

/// The factor on a floating section's strip added mass under `surface` at the drive's
/// `kappa` (`None`: no travelling wave): 1 for pressure release, `R(kappa)` for the rigid lid.
pub fn added_mass_factor(
    surface: SurfaceCondition,
    kappa: Option<f64>,
) -> Result<f64, SurfaceError> {
    match (surface, kappa) {
        (SurfaceCondition::PressureRelease, _) => Ok(1.0),
        (SurfaceCondition::RigidLid, None) => Err(SurfaceError::NoWave),
        (SurfaceCondition::RigidLid, Some(k)) => rigid_lid_ratio(k),
    }
}

/// The capillary number `sigma k^3 / (rho omega^2)` of a wave of wavenumber `k` at `omega`
/// (module doc, "Which limit holds").
pub fn capillary_number(surface_tension: f64, density: f64, wavenumber: f64, omega: f64) -> f64 {
    surface_tension * wavenumber.powi(3) / (density * omega * omega)
}

/// A floating section's normal law under a surface condition: the waving blade's impedance
/// with the added mass `factor` times the strip's (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfaceBlade {
    /// The section's law under pressure release.
    pub waving: WavingBlade,
    /// [`added_mass_factor`].
    pub factor: f64,
}

impl SurfaceBlade {
    /// The instantaneous added mass per length, kg/m: `factor` times the strip's.
    pub fn added_mass(&self) -> f64 {
        self.factor * self.waving.blade.potential_added_mass()
    }

    /// The normal impedance per length, N s / m^2: the waving blade's plus
    /// `i omega (factor - 1) m_strip`.
    pub fn normal(&self, omega: f64) -> C64 {
        let extra = (self.factor - 1.0) * self.waving.blade.potential_added_mass();
        self.waving.normal(omega) + C64::new(0.0, omega * extra)
    }

    /// The kernel of [`Self::normal`] from the pressure-release one (fitted to
    /// `waving.normal` with the strip's `m_inf`): the same Maxwell elements, `m_inf` times
    /// `factor`. Its impedance is the pressure-release kernel's plus `i omega (factor - 1)
    /// m_strip`, so it follows [`Self::normal`] with the same error.
    pub fn kernel(&self, pressure_release: MemoryKernel) -> MemoryKernel {
        MemoryKernel {
            added_mass: self.added_mass(),
            ..pressure_release
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const EULER_GAMMA: f64 = 0.577_215_664_901_532_9;

    /// `int_0^x K_0` against its limit `pi / 2` (the tail `int_x^inf K_0 < 1e-18` at 40) and
    /// its small-x series `x (ln(2 / x) - gamma_E + 1) + O(x^3 ln x)`.
    #[test]
    fn k0_integral_limits() {
        let full = bessel_k0_integral(60.0).unwrap();
        assert!((full - PI / 2.0).abs() < 1e-13, "{full}");
        let x: f64 = 1e-3;
        let series = x * ((2.0 / x).ln() - EULER_GAMMA + 1.0);
        let got = bessel_k0_integral(x).unwrap();
        assert!((got / series - 1.0).abs() < 1e-6, "{got} vs {series}");
    }

    /// The Fourier form of the rigid lid's added mass, `(1/pi) int_0^inf 4 sin^2(s/2) /
    /// (s^2 sqrt(s^2 + kappa^2)) ds` (W = 1), by Gauss-Legendre on panels of a quarter up to
    /// 4000 with the tail's mean `1 / (pi S^2)` added (its oscillating part is `O(S^-3)`, 2e-11).
    fn rigid_lid_by_fourier(kappa: f64) -> f64 {
        let rule = gauss_legendre(16);
        let (panel, end) = (0.25, 4000.0);
        let mut sum = 0.0;
        let mut start = 0.0;
        while start < end {
            for &(u, wt) in &rule {
                let s: f64 = start + panel * u;
                let chi = 2.0 * (0.5 * s).sin() / s;
                sum += panel * wt * chi * chi / (s * s + kappa * kappa).sqrt();
            }
            start += panel;
        }
        (sum + 1.0 / end.powi(2)) / PI
    }

    /// The closed form against the Fourier integral (independent: no Bessel function), and its
    /// two limits: the 2-D source's logarithm at small kW (next term O(kappa^2 ln kappa), 1e-5
    /// of it at 1e-3) and the plane wave less its edges, `1/kappa - 2/(pi kappa^2)`, at large kW
    /// (the rest exponentially small, e^-30 at 30).
    #[test]
    fn rigid_lid_closed_form_and_limits() {
        for kappa in [0.5, 1.8, 2.9, 6.0] {
            let closed = rigid_lid_added_mass(kappa).unwrap();
            let fourier = rigid_lid_by_fourier(kappa);
            assert!(
                (closed / fourier - 1.0).abs() < 1e-7,
                "{kappa}: {closed} vs {fourier}"
            );
        }
        let small: f64 = 1e-3;
        let log = ((2.0 / small).ln() - EULER_GAMMA + 1.5) / PI;
        let got = rigid_lid_added_mass(small).unwrap();
        assert!((got / log - 1.0).abs() < 1e-5, "{got} vs {log}");
        let large = 30.0;
        let plane = 1.0 / large - 2.0 / (PI * large * large);
        let got = rigid_lid_added_mass(large).unwrap();
        assert!((got / plane - 1.0).abs() < 1e-10, "{got} vs {plane}");
    }

    /// Pressure release: the strip's `pi / 8` at small kW (the 3-D correction is
    /// `O(kappa^2 ln kappa)`, below 1e-5 at 1e-3), and the plane wave less Wiener and Hopf's
    /// edges, `kappa m = 1 - 1/kappa`, at large kW (exponentially small rest, 2e-6 at kW 10;
    /// measured 2e-8 at 20 and 40, the quadrature's truncation); converged in the Galerkin
    /// functions (twice as many move it below 1e-7).
    #[test]
    fn pressure_release_limits_and_convergence() {
        let small = pressure_release_added_mass(1e-3).unwrap();
        assert!((small / (PI / 8.0) - 1.0).abs() < 1e-5, "{small}");
        for kappa in [20.0, 40.0] {
            let edge = kappa * pressure_release_added_mass(kappa).unwrap() - (1.0 - 1.0 / kappa);
            assert!(edge.abs() < 1e-6, "{kappa}: {edge}");
        }
        for kappa in [0.01, 2.9, 20.0, 100.0] {
            let n = galerkin_functions(kappa);
            let base = pressure_release_galerkin(kappa, n).unwrap();
            let twice = pressure_release_galerkin(kappa, 2 * n).unwrap();
            assert!(
                (base / twice - 1.0).abs() < 1e-7,
                "{kappa}: {base} vs {twice}"
            );
        }
    }

    /// Pressure release against the 3-D unsteady Stokes solver: its added-mass ratio
    /// `C_m = Im Z_3D / Im Z_strip` at the table's highest Re_w (1000) is the inviscid
    /// `m_pr(kW) / m_pr(0)` up to the Stokes layers' share of the added mass (`Gamma_r - 1`,
    /// 8 % of the strip's at Re_w 1000, differently distributed on the 3-D sheet) and the table's
    /// 1 % grid error: 5 % allowed at the table's columns 0.3 to 10 (measured 1.2 % at 0.3,
    /// 2.5 % at 1-2, 3.8 % at 10).
    #[test]
    fn pressure_release_is_the_3d_solvers_added_mass_at_high_re() {
        let table = super::super::finite_width::CorrectionTable::shipped();
        let re_w = table.reynolds[table.reynolds.len() - 1];
        for &kappa in &table.kappas {
            let inviscid = pressure_release_added_mass(kappa).unwrap() / (PI / 8.0);
            let c_m = table.ratios(kappa, re_w).1;
            assert!(
                (c_m / inviscid - 1.0).abs() < 0.05,
                "{kappa}: {c_m} vs {inviscid}"
            );
        }
    }

    /// The two surfaces meet at large kW, `R -> (1 - 2/(pi kappa)) / (1 - 1/kappa)` (both edges
    /// exact, the rest exponentially small: 1e-6 allowed at 20 and 40), the lid moving more
    /// water at every kW (`R > 1`), and part at small kW (the lid's logarithm against the
    /// strip's constant).
    #[test]
    fn surfaces_meet_at_large_kw() {
        let r = |k: f64| rigid_lid_ratio(k).unwrap();
        for kappa in [0.1, 1.8, 2.9, 10.0, 40.0] {
            assert!(r(kappa) > 1.0, "{kappa}: {}", r(kappa));
        }
        for kappa in [20.0, 40.0] {
            let edges = (1.0 - 2.0 / (PI * kappa)) / (1.0 - 1.0 / kappa);
            assert!(
                (r(kappa) - edges).abs() < 1e-6,
                "{kappa}: {} vs {edges}",
                r(kappa)
            );
        }
        assert!(r(1e-3) > 3.0 * r(1.0));
    }

    #[test]
    fn factor_and_errors() {
        assert_eq!(
            added_mass_factor(SurfaceCondition::PressureRelease, None),
            Ok(1.0)
        );
        assert_eq!(
            added_mass_factor(SurfaceCondition::RigidLid, None),
            Err(SurfaceError::NoWave)
        );
        assert!(matches!(
            rigid_lid_ratio(500.0),
            Err(SurfaceError::KappaOutOfRange { .. })
        ));
        assert!(matches!(
            rigid_lid_ratio(f64::NAN),
            Err(SurfaceError::KappaOutOfRange { .. })
        ));
    }
}
