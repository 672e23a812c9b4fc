//! Turning a floating sheet in the water plane (seed 3.1.6, the path following of Fig. 9): the
//! steering couple on the sheet's net moment, the yaw drag of the liquid, and the overdamped
//! heading law they make.
//!
//! Frames. The rod dynamics runs in the sheet's own vertical plane: x along the sheet's mean axis
//! (from s = 0 towards s = L), z up; the scene's field program is [B_x(t), B_z(t)] in that plane
//! (steering B_s along +x plus the rotating actuation field, [`super::field`]). In the water plane
//! (X, Y) the sheet's axis points along the heading psi, e_psi = (cos psi, sin psi). A controller
//! lays the same field program into the vertical plane through the commanded direction chi:
//!
//! ```text
//!     B(t) = B_x(t) e_chi + B_z(t) e_Z.
//! ```
//!
//! Steering couple. The sheet's net moment lies in its own plane,
//! m(t) = m_x(t) e_psi + m_z(t) e_Z with m_x = integral of A M cos(theta + phi) ds (the moment
//! per length of [`super::magnetic_couple::MagneticCouple::moment`]). The couple about the
//! vertical is
//!
//! ```text
//!     tau_Z = e_Z . (m x B) = m_x(t) B_x(t) sin(chi - psi).
//! ```
//!
//! For a misalignment delta = chi - psi the field components in the sheet's plane change by
//! cos(delta) = 1 - O(delta^2), so to first order the sheet keeps the periodic shape of the
//! aligned run, and over a field period
//!
//! ```text
//!     <tau_Z> = K sin(chi - psi),   K = <m_x B_x>_T = B_s <m_x>_T + |B_a| <m_x cos a(t)>_T
//! ```
//!
//! (a(t) the actuation angle): the steering stiffness K, N m, from the computed periodic shape
//! ([`steering_stiffness`]). K > 0 turns the axis towards chi; K < 0 makes chi + pi the stable
//! heading instead (the sheet aligns against the field).
//!
//! Yaw drag. Turning at rate Omega about its centre, each element of the (nearly flat, deflection
//! below L/10 on water) sheet at distance r moves normal to itself at speed Omega r. With the
//! resistive-force normal coefficient xi_n (isotropic about the rod axis; for a floating sheet the
//! half-space value, exact for motion in the plane of a flat free surface by mirror symmetry):
//!
//! ```text
//!     D = integral over the sheet of xi_n r^2 ds = xi_n L^3 / 12      ([`rft_yaw_drag`]).
//! ```
//!
//! Heading law. The rotational inertia is negligible against the drag (the sheet's inertial time
//! rho_s T L^2 / xi_n is microseconds), so the heading is overdamped:
//!
//! ```text
//!     D dpsi/dt = K sin(chi - psi).
//! ```
//!
//! The period mean is a fair description only when the heading changes little within a field
//! period (tau = D/K much longer than 1/f); otherwise it gives the locking time only.
//!
//! Linearised about psi = chi, a heading error decays as exp(-t / tau) with tau = D / K
//! ([`HeadingModel::time_constant`]); for a constant chi the nonlinear law has the closed form
//! tan(delta / 2) = tan(delta_0 / 2) exp(-t / tau) ([`HeadingModel::error_after`]).

/// The period-mean yaw couple and drag of a floating sheet.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeadingModel {
    /// K, N m: the mean couple is K sin(chi - psi).
    pub stiffness: f64,
    /// D, N m s: the drag couple is -D dpsi/dt.
    pub drag: f64,
}

impl HeadingModel {
    /// dpsi/dt, rad/s, at heading `psi` with the field laid along `chi`.
    pub fn rate(&self, psi: f64, chi: f64) -> f64 {
        self.stiffness * (chi - psi).sin() / self.drag
    }

    /// tau = D / K, s: the relaxation time of a small heading error.
    pub fn time_constant(&self) -> f64 {
        self.drag / self.stiffness
    }

    /// The heading error chi - psi after `t` seconds at constant chi, from `delta0` (|delta0| < pi):
    /// tan(delta / 2) = tan(delta0 / 2) exp(-t / tau).
    pub fn error_after(&self, delta0: f64, t: f64) -> f64 {
        2.0 * ((0.5 * delta0).tan() * (-t / self.time_constant()).exp()).atan()
    }
}

/// The yaw drag D = xi_n L^3 / 12, N m s, of a flat sheet of length `length` turning about its
/// centre in its own plane, with normal RFT coefficient `xi_n` (Pa s).
pub fn rft_yaw_drag(xi_n: f64, length: f64) -> f64 {
    xi_n * length.powi(3) / 12.0
}

/// The horizontal net moment m_x = integral of A M cos(theta + phi) ds, A m², of one frame:
/// `node_s` the node arc lengths, `theta` the segment tangent angles (one per segment), the
/// midpoint rule per segment (exact zero for the flat sinusoidal sheet on uniform segments).
pub fn net_moment_x(
    couple: &super::magnetic_couple::MagneticCouple,
    node_s: &[f64],
    theta: &[f64],
) -> f64 {
    node_s
        .windows(2)
        .zip(theta)
        .map(|(w, &th)| couple.moment(0.5 * (w[0] + w[1]), th)[0] * (w[1] - w[0]))
        .sum()
}

/// K = <m_x B_x> over one period, from `samples` (m_x in A m², B_x in T) equally spaced over
/// exactly one period (the end point excluded): the rectangle rule, exact for a band-limited
/// periodic product.
pub fn steering_stiffness(samples: &[(f64, f64)]) -> Option<f64> {
    if samples.is_empty() {
        return None;
    }
    Some(samples.iter().map(|(m, b)| m * b).sum::<f64>() / samples.len() as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::magnetic_couple::MagneticCouple;
    use crate::magnetization::MagnetizationProfile;

    #[test]
    fn flat_sinusoidal_sheet_has_no_net_moment_and_a_uniform_one_has_am_l() {
        let n = 16;
        let s: Vec<f64> = (0..=n).map(|i| 2.0 * i as f64 / n as f64).collect();
        let th = vec![0.0; n];
        let sin = MagneticCouple::new(3.0, MagnetizationProfile::Sinusoidal { wavelength: 2.0 });
        assert!(net_moment_x(&sin, &s, &th).abs() < 1e-13);
        let uni = MagneticCouple::new(3.0, MagnetizationProfile::Uniform);
        assert!((net_moment_x(&uni, &s, &th) - 6.0).abs() < 1e-13);
    }

    #[test]
    fn closed_form_relaxation_solves_the_heading_law() {
        // RK4 on D psi' = K sin(chi - psi) against tan(delta/2) = tan(delta0/2) exp(-t/tau).
        let m = HeadingModel {
            stiffness: 2.0,
            drag: 3.0,
        };
        let (chi, mut psi, dt) = (1.0, -1.5, 1e-3);
        for _ in 0..2000 {
            psi = crate::ode_step::rk4_step(|y: &[f64; 1]| [m.rate(y[0], chi)], &[psi], dt)[0];
        }
        let expect = m.error_after(2.5, 2.0);
        assert!((chi - psi - expect).abs() < 1e-10, "{} {expect}", chi - psi);
        assert!((m.time_constant() - 1.5).abs() < 1e-15);
    }

    #[test]
    fn yaw_drag_is_the_second_moment_of_the_normal_drag() {
        // Midpoint sum of xi_n r^2 ds over [-L/2, L/2] converges to xi_n L^3 / 12.
        let (xi, l, n) = (0.7, 2.0, 2000);
        let h = l / n as f64;
        let sum: f64 = (0..n)
            .map(|i| {
                let r = -0.5 * l + (i as f64 + 0.5) * h;
                xi * r * r * h
            })
            .sum();
        assert!((sum - rft_yaw_drag(xi, l)).abs() < 1e-6);
    }
}
