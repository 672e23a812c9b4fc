//! Resistive-force theory (RFT): local, anisotropic drag per unit length on a slender body,
//!
//! ```text
//!     f(s) = -(xi_t t t^T + xi_n n n^T) v(s) = -[xi_n v + (xi_t - xi_n) (t . v) t]
//! ```
//!
//! with t the unit tangent, n the unit normal in the x-z plane and v the local velocity of the
//! centreline relative to the (quiescent) fluid.
//!
//! Coefficients from the geometry (slender-body / Lighthill, Gray-Hancock log forms) for a rod of
//! length L and radius a in a liquid of dynamic viscosity mu:
//!
//! ```text
//!     xi_t = 2 pi mu / (ln(L/a) - 1/2),     xi_n = 4 pi mu / (ln(L/a) + 1/2).
//! ```
//!
//! A ribbon of width W behaves like a rod of radius a = W/4. The log forms
//! assume L/a >> 1: they give xi_n < xi_t once ln(L/a) < 3/2 (L/a < e^1.5 ~ 4.48), which would make
//! a travelling wave push the body the wrong way, and xi_t <= 0 once ln(L/a) <= 1/2. The first is
//! reported by [`RftDrag::warnings`]; the second is an error ([`RftError::NotSlender`]).
//!
//! Floating sheet (a sheet lying in an air-water interface, liquid below only): the drag used is
//! the *half-space* RFT, half of the full-space coefficients, `RftDrag::half_space()`. For motion
//! in the plane of a flat free surface this is exact by mirror symmetry (the doubled body in
//! unbounded liquid feels twice the force of the half-immersed one); for motion normal to the
//! surface it is the same one-sided estimate (the liquid acts on one face only). It ignores the
//! deformation of the meniscus and Marangoni effects.
use std::f64::consts::PI;

/// Anisotropic local drag coefficients, Pa*s (force per length per velocity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RftDrag {
    /// Drag coefficient for motion along the tangent, Pa*s.
    pub xi_t: f64,
    /// Drag coefficient for motion along the normal, Pa*s.
    pub xi_n: f64,
}

/// Why RFT coefficients could not be formed.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum RftError {
    #[error(
        "resistive-force theory needs a slender body: ln(L/a) = {log_ratio:.3} <= 1/2 \
         (L = {length} m, a = {radius} m) gives a non-positive tangential drag; \
         set [fluid] drag_normal and drag_tangential, or use model = \"stokeslet\""
    )]
    NotSlender {
        length: f64,
        radius: f64,
        log_ratio: f64,
    },
    #[error(
        "RFT drag coefficients must be positive and finite (xi_t = {xi_t}, xi_n = {xi_n} Pa*s)"
    )]
    BadCoefficients { xi_t: f64, xi_n: f64 },
    #[error(
        "RFT geometry must be positive and finite (mu = {mu} Pa*s, L = {length} m, a = {radius} m)"
    )]
    BadGeometry { mu: f64, length: f64, radius: f64 },
}

impl RftDrag {
    /// Explicit coefficients (e.g. `[fluid] drag_normal`, `drag_tangential`).
    pub fn new(xi_t: f64, xi_n: f64) -> Result<RftDrag, RftError> {
        if !(xi_t.is_finite() && xi_n.is_finite() && xi_t > 0.0 && xi_n > 0.0) {
            return Err(RftError::BadCoefficients { xi_t, xi_n });
        }
        Ok(RftDrag { xi_t, xi_n })
    }

    /// Lighthill / Gray-Hancock slender-rod coefficients for a rod of the given length and radius
    /// in a liquid of dynamic viscosity `mu` (Pa*s).
    pub fn from_geometry(mu: f64, length: f64, effective_radius: f64) -> Result<RftDrag, RftError> {
        let ok = |v: f64| v.is_finite() && v > 0.0;
        if !(ok(mu) && ok(length) && ok(effective_radius)) {
            return Err(RftError::BadGeometry {
                mu,
                length,
                radius: effective_radius,
            });
        }
        let log_ratio = (length / effective_radius).ln();
        if log_ratio <= 0.5 {
            return Err(RftError::NotSlender {
                length,
                radius: effective_radius,
                log_ratio,
            });
        }
        Ok(RftDrag {
            xi_t: 2.0 * PI * mu / (log_ratio - 0.5),
            xi_n: 4.0 * PI * mu / (log_ratio + 0.5),
        })
    }

    /// Default ribbon radius a = W/4 for a sheet of width W.
    pub fn ribbon_radius(width: f64) -> f64 {
        width / 4.0
    }

    /// The one-sided (half-space) drag of a body lying in a free surface: half the coefficients.
    pub fn half_space(self) -> RftDrag {
        RftDrag {
            xi_t: 0.5 * self.xi_t,
            xi_n: 0.5 * self.xi_n,
        }
    }

    /// Drag ratio xi_n / xi_t (2 for an infinitely slender rod, > 1 needed for undulatory thrust).
    pub fn ratio(&self) -> f64 {
        self.xi_n / self.xi_t
    }

    /// The total resistance [along, across] of a rigid straight rod of length `length`
    /// translating along and across its axis: [xi_t L, xi_n L], N s/m.
    pub fn rigid_rod_resistance(&self, length: f64) -> [f64; 2] {
        [self.xi_t * length, self.xi_n * length]
    }

    /// Force per length on a centreline element with tangent angle `theta` moving at `v`.
    pub fn force(&self, theta: f64, v: [f64; 2]) -> [f64; 2] {
        let (sn, cs) = theta.sin_cos();
        self.force_along([cs, sn], v)
    }

    /// [`Self::force`] for the unit tangent `tangent` = (cos theta, sin theta).
    pub fn force_along(&self, tangent: [f64; 2], v: [f64; 2]) -> [f64; 2] {
        let [cs, sn] = tangent;
        let tv = cs * v[0] + sn * v[1];
        let d = self.xi_t - self.xi_n;
        [
            -(self.xi_n * v[0] + d * tv * cs),
            -(self.xi_n * v[1] + d * tv * sn),
        ]
    }

    /// The resistance of a piece of length `length` with tangent angle theta,
    /// length K(theta), K = xi_n I + (xi_t - xi_n) t t^T, t = (cos theta, sin theta): the force on
    /// the piece is -length K v, so its derivative in v is -length K (`length` = 1: per length).
    pub fn resistance(&self, length: f64, theta: f64) -> [[f64; 2]; 2] {
        let (sn, cs) = theta.sin_cos();
        self.resistance_along(length, [cs, sn])
    }

    /// [`Self::resistance`] for the unit tangent `t` = (cos theta, sin theta).
    pub fn resistance_along(&self, length: f64, t: [f64; 2]) -> [[f64; 2]; 2] {
        let d = self.xi_t - self.xi_n;
        let entry = |c: usize, e: usize| {
            if c == e {
                length * (self.xi_n + d * t[c] * t[e])
            } else {
                length * d * t[c] * t[e]
            }
        };
        [[entry(0, 0), entry(0, 1)], [entry(1, 0), entry(1, 1)]]
    }

    /// d/dtheta of the force on a piece of length `length` moving at `v`:
    /// -length (xi_t - xi_n) [(n . v) t + (t . v) n], n = (-sin theta, cos theta).
    pub fn dforce_dtheta(&self, length: f64, theta: f64, v: [f64; 2]) -> [f64; 2] {
        let (sn, cs) = theta.sin_cos();
        self.dforce_dtheta_along(length, [cs, sn], v)
    }

    /// [`Self::dforce_dtheta`] for the unit tangent (cos theta, sin theta).
    pub fn dforce_dtheta_along(&self, length: f64, tangent: [f64; 2], v: [f64; 2]) -> [f64; 2] {
        let [cs, sn] = tangent;
        let d = self.xi_t - self.xi_n;
        let tv = cs * v[0] + sn * v[1];
        let nv = -sn * v[0] + cs * v[1];
        [
            -(length * d) * (nv * cs - tv * sn),
            -(length * d) * (nv * sn + tv * cs),
        ]
    }

    /// Human-readable warnings about the coefficients' validity (empty when fine).
    pub fn warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if self.xi_n <= self.xi_t {
            w.push(format!(
                "RFT drag xi_n = {:.4e} <= xi_t = {:.4e} Pa*s (L/a < e^1.5): the log-based \
                 coefficients are outside their range for this stubby body and predict \
                 swimming in the wrong direction; prefer [fluid] model = \"stokeslet\"",
                self.xi_n, self.xi_t
            ));
        }
        w
    }

    /// [`Self::warnings`] for a fluid model that uses these coefficients only as its
    /// quasi-steady (slow-motion) limit, as the unsteady fluid's memory kernel does: the
    /// oscillatory load that drives the swimmer there does not come from them.
    pub fn quasi_steady_warnings(&self) -> Vec<String> {
        let mut w = Vec::new();
        if self.xi_n <= self.xi_t {
            w.push(format!(
                "RFT drag xi_n = {:.4e} <= xi_t = {:.4e} Pa*s (L/a < e^1.5): the log-based \
                 coefficients are outside their range for this stubby body; the unsteady \
                 fluid uses them only for its quasi-steady limit (motions much slower than the \
                 field), not for its oscillatory load",
                self.xi_n, self.xi_t
            ));
        }
        w
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slender_limit_ratio_tends_to_two() {
        // ln(L/a) = 50: xi_n/xi_t = 2 (ln - 1/2)/(ln + 1/2) = 2*49.5/50.5 = 1.960...
        let d = RftDrag::from_geometry(1e-3, 1.0, (-50.0f64).exp()).unwrap();
        assert!((d.ratio() - 2.0 * 49.5 / 50.5).abs() < 1e-12);
    }

    #[test]
    fn table1_sheet_coefficients() {
        // L = 4.59 mm, a = 1.31/4 mm, mu = 1e-3 Pa*s: ln(L/a) = ln(14.015) = 2.640.
        let d = RftDrag::from_geometry(1e-3, 4.59e-3, RftDrag::ribbon_radius(1.31e-3)).unwrap();
        let l = (4.59f64 / (1.31 / 4.0)).ln();
        assert!((d.xi_t - 2.0 * PI * 1e-3 / (l - 0.5)).abs() < 1e-15);
        assert!((d.xi_n - 4.0 * PI * 1e-3 / (l + 0.5)).abs() < 1e-15);
        assert!(d.ratio() > 1.0 && d.warnings().is_empty());
    }

    #[test]
    fn stubby_body_warns_and_very_stubby_fails() {
        // Under-water sheet of the seed: L = 2.2 mm, W = 2.1 mm -> L/a = 4.19 < e^1.5.
        let d = RftDrag::from_geometry(1e-3, 2.2e-3, 2.1e-3 / 4.0).unwrap();
        assert!(d.xi_n < d.xi_t);
        assert_eq!(d.warnings().len(), 1);
        // As the unsteady fluid's quasi-steady limit the same coefficients warn, but without
        // the claim about the swimming direction, which the oscillatory load decides there.
        let quasi = d.quasi_steady_warnings();
        assert_eq!(quasi.len(), 1);
        assert!(quasi[0].contains("quasi-steady") && !quasi[0].contains("wrong direction"));
        let slender = RftDrag::from_geometry(1e-3, 1.0, (-50.0f64).exp()).unwrap();
        assert!(slender.quasi_steady_warnings().is_empty());
        assert!(matches!(
            RftDrag::from_geometry(1e-3, 1.0, 0.7),
            Err(RftError::NotSlender { .. })
        ));
    }

    #[test]
    fn drag_opposes_motion_with_anisotropy() {
        let d = RftDrag::new(1.0, 2.0).unwrap();
        // Rod along x moving along x: tangential drag -xi_t v.
        assert_eq!(d.force(0.0, [1.0, 0.0]), [-1.0, 0.0]);
        // Moving along z: normal drag -xi_n v.
        assert_eq!(d.force(0.0, [0.0, 1.0]), [0.0, -2.0]);
        // Rod at 90 deg moving along x: now normal.
        let f = d.force(PI / 2.0, [1.0, 0.0]);
        assert!((f[0] + 2.0).abs() < 1e-12 && f[1].abs() < 1e-12);
        // Dissipation is positive for any direction.
        for k in 0..8 {
            let a = k as f64 * 0.7;
            let v = [a.cos(), (1.3 * a).sin()];
            let f = d.force(0.3 * a, v);
            assert!(f[0] * v[0] + f[1] * v[1] < 0.0);
        }
    }

    #[test]
    fn derivatives_match_central_differences() {
        let d = RftDrag::new(1.3, 2.9).unwrap();
        let (theta, v) = (0.7, [0.4, -1.1]);
        // f is linear in v: -K v reproduces it to round-off.
        let k = d.resistance(1.0, theta);
        let f = d.force(theta, v);
        for c in 0..2 {
            let kv = k[c][0] * v[0] + k[c][1] * v[1];
            assert!((f[c] + kv).abs() < 1e-14, "{c}: {} vs {}", f[c], -kv);
        }
        // Central differences in theta: truncation ~ eps^2 |d3f/dtheta3| ~ 1e-12, rounding
        // ~ 1e-16 / eps = 1e-10; 1e-8 is above both and far below a wrong sign or factor.
        let eps = 1e-6;
        let (fp, fm) = (d.force(theta + eps, v), d.force(theta - eps, v));
        let df = d.dforce_dtheta(1.0, theta, v);
        for c in 0..2 {
            assert!(((fp[c] - fm[c]) / (2.0 * eps) - df[c]).abs() < 1e-8);
        }
    }

    #[test]
    fn half_space_halves() {
        let d = RftDrag::new(1.0, 2.0).unwrap().half_space();
        assert_eq!((d.xi_t, d.xi_n), (0.5, 1.0));
    }
}
