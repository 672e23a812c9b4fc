//! The normal load on a flat sheet carrying a travelling bending wave, in linear unsteady Stokes
//! flow: the 3-D boundary integral of [`super::oscillatory_resistance`] driven by the wave's
//! surface velocity, and the closed form of its 2-D limit (an unbounded plane sheet).
//!
//! **The motion.** A flat sheet `0 <= x <= L`, `|y| <= W/2` in the plane `z = 0` moves normal to
//! itself with `w(x, t) = Re[w0 e^{i(omega t - k x)}]`: a wave of wavenumber `k` (phase speed
//! `omega / k`) travelling to `+x`, of small amplitude (the sheet stays in `z = 0`). The liquid's
//! normal load per length at station `x` is `-Z w`, `Re Z` the damping and `Im Z` omega times
//! the added mass (N s / m^2).
//!
//! **The 3-D solver** ([`normal_wave_impedance`]): the point forces `F_k` on the liquid that
//! give every cell centroid the velocity `(0, 0, e^{-i k x_k})` ([`OscillatingBody::point_forces`]),
//! and `Z = W sum_R F_kz e^{i k x_k} / sum_R A_k`, the load per area over the velocity averaged
//! over a region `R` of the sheet (the middle half `L/4 <= x <= 3L/4` for the load per length),
//! times the width. Floating sheets: the normal motion's flow is antisymmetric about `z = 0`
//! (module doc of [`super::oscillatory_resistance`]), so the half space has `Z / 2`.
//!
//! **The 2-D limit** (`W -> inf`, [`plane_sheet_impedance`]; derived here). Liquid on both
//! faces of the plane `z = 0`, time factor `e^{i omega t}`, the `e^{-i k x}` dependence implied:
//! `i omega rho u = -grad p + mu lap u`, `div u = 0`, with `u_x = 0`, `u_z = w0` on `z = 0`
//! (the sheet's points move normal to it only). In `z > 0` the pressure is harmonic,
//! `p = -i omega rho Phi e^{-k z}`, carried by the potential flow `u_p = grad(Phi e^{-k z})`
//! (which solves `i omega rho u_p = -grad p` and `lap u_p = 0`), plus a vortical flow with
//! `i omega rho u_v = mu lap u_v`, `u_v ~ e^{-q z}`,
//!
//! ```text
//!   q^2 = k^2 + i omega / nu,   Re q > 0,
//! ```
//!
//! whose continuity `-i k u_vx - q u_vz = 0` gives `u_vx = (i q / k) V e^{-q z}` for
//! `u_vz = V e^{-q z}`. The wall conditions `-i k Phi + (i q / k) V = 0` and `-k Phi + V = w0`
//! give `V = k^2 Phi / q`, `Phi = w0 q / (k (k - q))`. On the wall `d u_z / dz = -d u_x / dx = 0`,
//! so the normal stress is the pressure alone and the upper liquid's load per area on the sheet is
//! `sigma_zz = -p = i omega rho Phi = mu (q^2 - k^2) Phi = -mu q (q + k) w0 / k`. The lower face
//! gives the same (mirror), so
//!
//! ```text
//!   Z_plane / area = 2 mu q (q + k) / k        (both faces; one face: half),
//! ```
//!
//! and `Z = W Z_plane` per length of a wide sheet. Limits: `omega -> 0` gives `q -> k` and
//! `4 mu k` (Taylor's swimming sheet: normal traction `2 mu k w0` per face); `|q| >> k` gives
//! `2 i omega rho / k + sqrt(2) mu sqrt(omega / nu) (1 + i) + ...`: the potential-flow added mass
//! `rho / k` per face of a wavy wall and the Stokes layers' damping `mu / delta` per face,
//! `delta = sqrt(2 nu / omega)`. As `k -> 0` it diverges (an unbounded plate carries unbounded
//! added mass); a finite width `W` ends that at Sader's strip (`kW -> 0`).
use std::f64::consts::PI;

use faer::{c64, Mat};

use super::oscillatory_resistance::{Liquid, OscillatingBody, OscillatoryResistanceError};
use crate::surface_mesh::{GridSpacing, SurfaceMesh};

/// The closed-form normal impedance per area of an unbounded plane sheet carrying the
/// travelling wave `w0 e^{i(omega t - k x)}`, liquid on both faces: `2 mu q (q + k) / k`,
/// `q = sqrt(k^2 + i omega / nu)` (module doc), N s / m^3. `wavenumber > 0`.
pub fn plane_sheet_impedance(liquid: &Liquid, omega: f64, wavenumber: f64) -> c64 {
    let nu = liquid.viscosity / liquid.density;
    let k = wavenumber;
    let q = c64::new(k * k, omega / nu).sqrt();
    q * (q + k) * (2.0 * liquid.viscosity / k)
}

/// The travelling-wave normal impedance of a flat sheet lying in `z = 0` along `x` (module
/// doc): `Z = W sum_R F_kz e^{i k x_k} / sum_R A_k` over the cells whose centroid satisfies
/// `in_region`, liquid on both faces, with the solver's `|lambda|` and most near-cell rule points.
pub fn normal_wave_impedance(
    body: &OscillatingBody,
    liquid: &Liquid,
    omega: f64,
    wavenumber: f64,
    width: f64,
    in_region: &dyn Fn([f64; 3]) -> bool,
) -> Result<WaveImpedance, OscillatoryResistanceError> {
    let pts = &body.grid.points;
    let velocity = Mat::from_fn(3 * pts.len(), 1, |i, _| {
        if i % 3 == 2 {
            c64::from_polar(1.0, -wavenumber * pts[i / 3][0])
        } else {
            c64::new(0.0, 0.0)
        }
    });
    let solved = body.modulated_point_forces(liquid, omega, &velocity, wavenumber)?;
    let (mut load, mut area) = (c64::new(0.0, 0.0), 0.0);
    for (k, p) in pts.iter().enumerate() {
        if in_region(*p) {
            load += solved.forces[(3 * k + 2, 0)] * c64::from_polar(1.0, wavenumber * p[0]);
            area += body.grid.weights[k];
        }
    }
    Ok(WaveImpedance {
        per_length: load * (width / area),
        points: pts.len(),
        lambda_abs: solved.lambda_abs,
        max_rule_points: solved.max_rule_points,
    })
}

/// A travelling-wave impedance from the 3-D solver.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveImpedance {
    /// `Z` per length, N s / m^2, liquid on both faces.
    pub per_length: c64,
    /// Points (cells) of the mesh.
    pub points: usize,
    /// `|lambda| = sqrt(omega / nu)`, 1/m.
    pub lambda_abs: f64,
    /// The most Gauss-Legendre points along a near cell's side.
    pub max_rule_points: usize,
}

/// The grid of a waving sheet, to be cosine-spaced across ([`sheet_wave_impedance`] with
/// [`GridSpacing::Cosine`]): cells along `x` at most a twelfth of the wavelength and of the
/// width; across `0.8 sqrt(Re_w)` rounded up to even, 16 to 32, `Re_w = rho omega W^2 / (4 mu)`
/// the highest frequency's (the finite-width table's rule,
/// [`super::finite_width::correction_sheet`], where the convergence is measured).
pub fn wave_grid(length: f64, width: f64, wavenumber: f64, re_w: f64) -> (usize, usize) {
    let wavelength = 2.0 * PI / wavenumber;
    let step = (wavelength / 12.0).min(width / 12.0);
    let n_length = (length / step).ceil().max(4.0) as usize;
    let n_width = (2 * (0.4 * re_w.sqrt()).ceil() as usize).clamp(16, 32);
    (n_length, n_width)
}

/// The travelling-wave normal impedance per length of a flat `length x width` sheet (grid
/// `n_length x n_width`; equal cells along, the lines across spaced by `across`), averaged over
/// its middle half, liquid on both faces.
pub fn sheet_wave_impedance(
    (length, width): (f64, f64),
    (nl, nw): (usize, usize),
    across: GridSpacing,
    liquid: &Liquid,
    omega: f64,
    wavenumber: f64,
) -> Result<WaveImpedance, OscillatoryResistanceError> {
    let mesh = SurfaceMesh::rectangle_spaced_across(length, width, nl, nw, across);
    let (body, _) = mesh
        .oscillating_body()
        .expect("a flat rectangle is an orientable open surface");
    normal_wave_impedance(&body, liquid, omega, wavenumber, width, &|p| {
        (0.25 * length..=0.75 * length).contains(&p[0])
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The closed form's limits (module doc): Taylor's 4 mu k at omega -> 0 and, for
    /// |q| >> k, 2 i omega rho / k plus the Stokes layers' sqrt(2) mu sqrt(omega/nu) (1 + i);
    /// the next terms are O(omega / (nu k^2)) and O(k / |lambda|) relative.
    #[test]
    fn plane_sheet_limits() {
        let water = Liquid {
            density: 1000.0,
            viscosity: 1e-3,
        };
        let k = 3000.0;
        let slow = plane_sheet_impedance(&water, 1e-9, k); // q^2 = k^2 (1 + 1e-10 i)
        assert!((slow - c64::new(4e-3 * k, 0.0)).norm() < 1e-8 * 4e-3 * k);
        let omega = 1e6 * water.viscosity / water.density * k * k; // |lambda| / k = 1000
        let fast = plane_sheet_impedance(&water, omega, k);
        let lam = (omega * water.density / water.viscosity).sqrt();
        let want = c64::new(0.0, 2.0 * omega * water.density / k)
            + c64::new(1.0, 1.0) * (2f64.sqrt() * water.viscosity * lam);
        // the remainder: 2 mu k real, sqrt(2) k / |lambda| = 1.4e-3 of the damping
        assert!(
            (fast.re - want.re).abs() < 3e-3 * want.re,
            "{fast} vs {want}"
        );
        assert!(
            (fast.im - want.im).abs() < 1e-5 * want.im,
            "{fast} vs {want}"
        );
    }
}
