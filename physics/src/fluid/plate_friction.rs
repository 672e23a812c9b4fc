//! The steady skin drag of a sheet swimming edgewise at a finite Reynolds number U L / nu: the
//! Stokes-flow (resistive-force) drag where U L / nu is small, a laminar boundary layer where it
//! is large, and a smooth maximum of the two between.
//!
//! # The boundary layer
//! A flat plate of length L at zero incidence in a stream U (Re_L = U L / nu) carries on each
//! wetted face the mean skin friction
//!
//! ```text
//!     C_f(Re_L) = D_face / ((1/2) rho U^2 L W) = 1.328 Re_L^(-1/2) + 2.661 Re_L^(-7/8)
//! ```
//!
//! the first term Blasius' boundary layer (1908), the second the trailing-edge correction of
//! triple-deck theory (Stewartson 1969; Melnik and Chow 1975; Jobe and Burggraf 1974 give the
//! same coefficient to 0.3 %). Per length of a sheet of width W with `faces` wetted faces (1 on a
//! water surface, 2 submerged) moving along itself at u:
//!
//! ```text
//!     f_BL(u) = (1/2) rho faces W C_f(|u| L / nu) |u| u
//! ```
//!
//! Checked against steady 2-D Navier-Stokes solutions of the plate (`bench/ns_plate/`, FreeFem++,
//! P2/P1 Taylor-Hood, adapted meshes; their table `plate_drag.csv` and its uncertainty): the
//! formula is within the tolerance the test `tests/validation/plate_friction.rs` states from
//! Re_L = 10 to 1000.
//!
//! # The blend with Stokes flow
//! Where U L / nu is small the drag of the finite sheet is its 3-D Stokes drag, the
//! resistive-force coefficient c_0 (f_S = c_0 u; the quasi-steady limit of the unsteady fluid's
//! tangential kernel). The boundary-layer drag holds where the layer, about 5 L Re_L^(-1/2)
//! thick at the trailing edge, is thin against the width W: Re_L >> 25 (L/W)^2. Between, the flow
//! is three-dimensional and neither law is exact; the model takes a smooth maximum
//!
//! ```text
//!     f(u) = c_0 u g(u),   g = [1 + (f_BL / f_S)^p]^(1/p),   p = 8
//! ```
//!
//! which is the larger law to within 9 % (2^(1/8) where the two are equal; within 0.05 % once
//! one is twice the other). Each law alone underestimates the 3-D drag in between (the Stokes
//! drag ignores the boundary layer's thinning, the 2-D layer ignores the edges' side flow), so
//! the blend is a lower estimate of the drag and the swimming speed it gives an upper estimate;
//! their sum (p = 1) is the upper estimate of the drag ([`PlateFriction::with_exponent`]).
//! For Re_L -> 0, f_BL / f_S -> 0 like Re_L^(1/8) and the law is exactly the Stokes drag.

/// Blasius' laminar coefficient of the mean skin friction per face, 1.328 Re_L^(-1/2).
pub const BLASIUS: f64 = 1.328;
/// The trailing-edge (triple-deck) correction's coefficient, + 2.661 Re_L^(-7/8).
pub const TRAILING_EDGE: f64 = 2.661;
/// Exponent of the smooth maximum between the Stokes and the boundary-layer drag.
pub const BLEND_EXPONENT: f64 = 8.0;

/// Mean skin-friction coefficient per face of a flat plate at zero incidence,
/// C_f = 1.328 Re^(-1/2) + 2.661 Re^(-7/8), for `reynolds` = U L / nu > 0.
pub fn skin_friction_coefficient(reynolds: f64) -> f64 {
    skin_friction_and_slope(reynolds).0
}

/// C_f ([`skin_friction_coefficient`]) and d C_f / d Re_L from three square roots and no
/// power: Re^(-1/2) = 1 / sqrt(Re) and Re^(-7/8) = Re^(1/8) / Re with Re^(1/8) the square root
/// of the square root of sqrt(Re); the slope's powers are those over Re (the law sits in the
/// residual and the Jacobian of every unsteady run, where separate `powf` calls cost a fifth of
/// a step, and one `powf` still 2 % of a Radau run).
fn skin_friction_and_slope(reynolds: f64) -> (f64, f64) {
    let root = reynolds.sqrt();
    let inv_sqrt = 1.0 / root;
    let seven_eighths = root.sqrt().sqrt() / reynolds;
    let cf = BLASIUS * inv_sqrt + TRAILING_EDGE * seven_eighths;
    let slope = (-0.5 * BLASIUS * inv_sqrt - 0.875 * TRAILING_EDGE * seven_eighths) / reynolds;
    (cf, slope)
}

/// The steady edgewise drag law of a sheet: the Stokes coefficient blended with the laminar
/// boundary layer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlateFriction {
    /// Stokes-flow drag per length per speed c_0, Pa s.
    pub stokes: f64,
    /// rho, kg/m^3.
    pub fluid_density: f64,
    /// nu, m^2/s.
    pub kinematic_viscosity: f64,
    /// L, m (the length along the motion).
    pub length: f64,
    /// W, m.
    pub width: f64,
    /// Wetted faces: 1 on a water surface, 2 submerged.
    pub faces: f64,
    /// Exponent p of the blend ([`BLEND_EXPONENT`]; 1 sums the two laws).
    pub exponent: f64,
}

impl PlateFriction {
    /// The law with the default blend exponent.
    pub fn new(
        stokes: f64,
        fluid_density: f64,
        kinematic_viscosity: f64,
        length: f64,
        width: f64,
        faces: f64,
    ) -> PlateFriction {
        PlateFriction {
            stokes,
            fluid_density,
            kinematic_viscosity,
            length,
            width,
            faces,
            exponent: BLEND_EXPONENT,
        }
    }

    /// The same law with blend exponent `p` (>= 1).
    pub fn with_exponent(self, p: f64) -> PlateFriction {
        PlateFriction {
            exponent: p,
            ..self
        }
    }

    /// Re_L = |u| L / nu.
    pub fn reynolds(&self, u: f64) -> f64 {
        u.abs() * self.length / self.kinematic_viscosity
    }

    /// The boundary-layer drag over the Stokes drag, f_BL / f_S, and its derivative in u.
    fn ratio(&self, u: f64) -> (f64, f64) {
        let re = self.reynolds(u);
        if re == 0.0 || self.stokes <= 0.0 {
            return (0.0, 0.0);
        }
        // f_BL / f_S = (rho faces W / (2 c_0)) |u| C_f(Re) = k Re C_f(Re), k = rho faces W nu / (2 c_0 L)
        let k = 0.5 * self.fluid_density * self.faces * self.width * self.kinematic_viscosity
            / (self.stokes * self.length);
        let (cf, slope) = skin_friction_and_slope(re);
        let r = k * re * cf;
        let dr_dre = k * (cf + re * slope);
        let dre_du = u.signum() * self.length / self.kinematic_viscosity;
        (r, dr_dre * dre_du)
    }

    /// The factor g(u) >= 1 on the Stokes drag and the derivative of u g(u) in u: the drag per
    /// length is -c_0 u g(u), its derivative -c_0 d(u g)/du.
    pub fn factor(&self, u: f64) -> (f64, f64) {
        let (g, dg) = self.factor_slope(u);
        (g, g + u * dg)
    }

    /// g(u) and dg/du.
    fn factor_slope(&self, u: f64) -> (f64, f64) {
        let (r, dr) = self.ratio(u);
        if r == 0.0 {
            return (1.0, 0.0);
        }
        let p = self.exponent;
        // The default p = 8: r^8 by squaring and the eighth root by three square roots (none
        // where 1 + r^8 rounds to 1, whose roots are 1).
        let (rp, g) = if p == BLEND_EXPONENT {
            let rp = (r * r * (r * r)).powi(2);
            let sum = 1.0 + rp;
            (
                rp,
                if sum == 1.0 {
                    1.0
                } else {
                    sum.sqrt().sqrt().sqrt()
                },
            )
        } else {
            let rp = r.powf(p);
            (rp, (1.0 + rp).powf(1.0 / p))
        };
        // dg/du = (1 + r^p)^(1/p - 1) r^(p - 1) dr/du = g / (1 + r^p) (r^p / r) dr/du
        (g, g / (1.0 + rp) * (rp / r) * dr)
    }

    /// The drag per length per speed b(u) = -drag(u) / u >= 0 and db/du: c_0 g(u) with a Stokes
    /// part, and the boundary layer's (1/2) rho faces W C_f |u| without one (`stokes` = 0, the
    /// blend's c_0 -> 0 limit: a sheet of unbounded width per area). Zero at u = 0 then.
    pub fn drag_per_speed(&self, u: f64) -> (f64, f64) {
        if self.stokes > 0.0 {
            let (g, dg) = self.factor_slope(u);
            return (self.stokes * g, self.stokes * dg);
        }
        let re = self.reynolds(u);
        if re == 0.0 {
            return (0.0, 0.0);
        }
        let half = 0.5 * self.fluid_density * self.faces * self.width;
        let (cf, dcf) = skin_friction_and_slope(re);
        // d(C_f |u|)/du = sign(u) (C_f + Re dC_f/dRe)
        let slope = u.signum() * (cf + re * dcf);
        (half * cf * u.abs(), half * slope)
    }

    /// The steady drag per length on a sheet moving along itself at u, N/m (opposes u).
    pub fn drag(&self, u: f64) -> f64 {
        -self.stokes * u * self.factor(u).0
    }

    /// The boundary-layer drag alone, f_BL(u) with the sign of the motion's opposite, N/m.
    pub fn boundary_layer_drag(&self, u: f64) -> f64 {
        if u == 0.0 {
            return 0.0;
        }
        -0.5 * self.fluid_density
            * self.faces
            * self.width
            * skin_friction_coefficient(self.reynolds(u))
            * u.abs()
            * u
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sheet() -> PlateFriction {
        // The Fig. 9 swimmer on water: L 1.85 mm, W 0.85 mm, 1 cSt, one wetted face;
        // c_0 a ribbon's RFT coefficient of about 3 mu.
        PlateFriction::new(3.0e-3, 1000.0, 1e-6, 1.85e-3, 0.85e-3, 1.0)
    }

    #[test]
    fn slow_motion_feels_the_stokes_drag_and_fast_motion_the_boundary_layer() {
        let f = sheet();
        // Re_L = 1e-4: f_BL / f_S = r = 0.077 (1.328e-2 + 2.661e-1/2) = 0.066, so
        // g - 1 = r^8 / 8 = 4.5e-11.
        let slow = 1e-4 * f.kinematic_viscosity / f.length;
        let excess = f.drag(slow) / (-f.stokes * slow) - 1.0;
        assert!(excess > 1e-11 && excess < 1e-10, "{excess:e}");
        // Re_L = 1e4: the boundary layer dominates, the blend equals it to r^-8 / 8.
        let fast = 1e4 * f.kinematic_viscosity / f.length;
        let bl = f.boundary_layer_drag(fast);
        assert!(bl.abs() > 5.0 * f.stokes * fast);
        assert!(
            (f.drag(fast) / bl - 1.0).abs() < 1e-4,
            "{} {}",
            f.drag(fast),
            bl
        );
        // Opposes the motion either way.
        assert!(f.drag(-fast) > 0.0 && f.drag(fast) < 0.0);
    }

    #[test]
    fn the_blend_lies_between_the_larger_law_and_the_sum() {
        let f = sheet();
        for re in [0.1, 1.0, 10.0, 30.0, 100.0, 300.0, 1000.0] {
            let u = re * f.kinematic_viscosity / f.length;
            let (s, b) = (f.stokes * u, f.boundary_layer_drag(u).abs());
            let d = f.drag(u).abs();
            assert!(d >= s.max(b) * (1.0 - 1e-12) && d <= s.max(b) * 2f64.powf(0.125) + 1e-18);
            let sum = f.with_exponent(1.0).drag(u).abs();
            assert!(((sum - (s + b)) / (s + b)).abs() < 1e-12);
        }
    }

    #[test]
    fn derivative_matches_central_differences() {
        // The default exponent (its squarings and square roots) and two through powf.
        for p in [BLEND_EXPONENT, 1.0, 3.5] {
            let f = sheet().with_exponent(p);
            for re in [1e-3, 0.5, 7.0, 40.0, 300.0, 5000.0] {
                for sign in [1.0, -1.0] {
                    let u = sign * re * f.kinematic_viscosity / f.length;
                    let h = 1e-6 * u.abs();
                    let fd =
                        ((u + h) * f.factor(u + h).0 - (u - h) * f.factor(u - h).0) / (2.0 * h);
                    let (_, d) = f.factor(u);
                    assert!(
                        (d - fd).abs() < 1e-6 * d.abs(),
                        "p {p} Re {re}: {d} vs {fd}"
                    );
                }
            }
        }
    }

    /// The factored forms against the law written out with powf: C_f = 1.328 Re^(-1/2) +
    /// 2.661 Re^(-7/8), its slope, and g = (1 + r^8)^(1/8), to a few ulps (1e-14 relative).
    #[test]
    fn factored_powers_are_the_written_law() {
        let f = sheet();
        for re in [1e-3, 0.5, 7.0, 40.0, 300.0, 5000.0] {
            let (cf, slope) = skin_friction_and_slope(re);
            let cf_law = BLASIUS * re.powf(-0.5) + TRAILING_EDGE * re.powf(-0.875);
            let slope_law =
                -0.5 * BLASIUS * re.powf(-1.5) - 0.875 * TRAILING_EDGE * re.powf(-1.875);
            let u = re * f.kinematic_viscosity / f.length;
            let (r, _) = f.ratio(u);
            let g_law = (1.0 + r.powf(8.0)).powf(0.125);
            for (got, law) in [(cf, cf_law), (slope, slope_law), (f.factor(u).0, g_law)] {
                assert!(
                    (got / law - 1.0).abs() < 1e-14,
                    "Re {re}: {got:e} vs {law:e}"
                );
            }
        }
    }
}
