//! Bending of the planar, inextensible, unshearable Kirchhoff rod (DESIGN sec. 2; seed Eq. 14):
//!
//!   M_b(s) = EI (theta'(s) - kappa0(s)),  EI = E W T^3 / 12,
//!
//! M_b the moment that the part beyond s exerts on the part before s, theta the tangent angle,
//! kappa = theta' the curvature and kappa0 the natural curvature; dM_b / dkappa = EI. Balance of
//! a piece [0, s] (seed Eqs. 7-13 generalized): M_b(s) equals minus the moment of all loads on
//! [0, s] about r(s). In the small-deflection limit theta' = w'' (seed's kappa = Q/EI).
//!
//! The statics reads the curvature carried by a moment ([`BendingLaw::curvature`]); the dynamics
//! evaluates the moment at the node curvatures of the discrete rod ([`BendingLaw::moment`],
//! `crate::dynamics::rod`).

/// Linear bending law.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BendingLaw {
    /// EI, N m^2 (= dM_b / dkappa).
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn moment_and_curvature_are_inverse_and_signed() {
        let law = BendingLaw { stiffness: 2.0 };
        // Bent more than its natural curvature: a positive (restoring) moment.
        assert_eq!(law.moment(3.0, 1.0), 4.0);
        assert_eq!(law.curvature(law.moment(3.0, 0.0)), 3.0);
        assert_eq!(law.moment(1.0, 1.0), 0.0);
    }
}
