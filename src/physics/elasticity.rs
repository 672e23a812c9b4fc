//! Bending of the planar, inextensible, unshearable Kirchhoff rod (DESIGN sec. 2; seed Eq. 14):
//!
//!   M_b(s) = EI (theta'(s) - kappa0(s)),  EI = E W T^3 / 12,
//!
//! M_b the moment that the part beyond s exerts on the part before s, theta the tangent angle.
//! Balance of a piece [0, s] (seed Eqs. 7-13 generalized): M_b(s) equals minus the moment of all
//! loads on [0, s] about r(s). In the small-deflection limit theta' = w'' (seed's kappa = Q/EI).

/// Linear bending law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BendingLaw {
    /// EI, N m^2.
    pub stiffness: f64,
}

impl BendingLaw {
    /// M_b for curvature `kappa` and natural curvature `kappa0`.
    pub fn moment(&self, kappa: f64, kappa0: f64) -> f64 {
        self.stiffness * (kappa - kappa0)
    }
    /// Curvature carrying the moment `m` (seed Eq. 14, kappa0 = 0).
    pub fn curvature(&self, m: f64) -> f64 {
        m / self.stiffness
    }
}
