//! Physics terms of the rod DAE: forces lumped on nodes and couples on segments, each with its
//! analytic derivatives. A model is a list of terms chosen from the scene (DESIGN.md section 2:
//! no interface terms under water, no fluid in statics, no frame on a free swimmer).
//!
//! Signs (each checked by a unit test below whose answer is known):
//! - [`NodalRftDrag`]: F_k = -h_k (xi_t t t^T + xi_n n n^T) v_k, opposes motion.
//! - [`Buoyancy`] (seed Eq. 3): F_z = -h_k rho g W z_k, restoring towards the undisturbed surface
//!   z = 0 (the seed writes rho g W omega; its sign is the restoring one).
//! - [`LongEdgeTension`] (seed Eq. 4): F_z = h_k 2 gamma sin(theta_t(z_k)); with the seed's
//!   meniscus law theta_t < 0 for z > 0, so it pulls a raised sheet down (restoring).
//! - [`ShortEdgeTension`] (seed Eqs. 5, 6): point forces gamma W (-+cos theta_t, sin theta_t) at
//!   s = 0 (pointing to -x) and s = L (pointing to +x): the short edges are pulled outwards and
//!   vertically towards the surface.
//! - [`MagneticTorque`] (seed Eq. 2): tau = A M |B| sin(beta), beta = angle(B) - (theta + phi(s)):
//!   turns the local magnetization towards B.
#![allow(clippy::needless_range_loop)] // index loops mirror the equations (node k, segment j)
use crate::dynamics::rod::RodState;
use crate::physics::fluid::rft::RftDrag;

/// An unknown a nodal force may depend on.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Var {
    X(usize),
    Z(usize),
    Vx(usize),
    Vz(usize),
    Theta(usize),
    /// The rate theta_j' of segment j (its column is theta_j's, times cj).
    ThetaDot(usize),
}

/// Receives d F_{node, component} / d var.
pub trait ForceJacobian {
    fn add(&mut self, node: usize, component: usize, var: Var, value: f64);
}

/// A failure of a term's own state update (e.g. a fluid model's mobility), at time t.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
#[error("{term} at t = {t:.6e} s: {message}")]
pub struct TermError {
    /// The term's [`NodalForce::name`].
    pub term: &'static str,
    pub t: f64,
    pub message: String,
    /// Whether a smaller time step may cure it (a bad trial state) or not (bad parameters).
    pub recoverable: bool,
}

/// A force lumped on the nodes (N/node), function of positions, velocities and angles (and, for
/// nonlocal fluid models, of the rates theta').
pub trait NodalForce: Send {
    fn name(&self) -> &'static str;
    /// Updates the term's own state (e.g. the geometry a nonlocal fluid model was assembled
    /// at) before forces or derivatives are asked for at `rod`. Default: nothing to update.
    fn refresh(&mut self, _t: f64, _rod: &RodState) -> Result<(), TermError> {
        Ok(())
    }
    /// Whether the force on node k depends only on node k and its adjacent segments (the
    /// Jacobian stays banded). Nonlocal fluid models return false.
    fn is_local(&self) -> bool {
        true
    }
    /// Adds this term's force on every node to (fx, fz).
    fn add_forces(&self, t: f64, rod: &RodState, fx: &mut [f64], fz: &mut [f64]);
    /// Adds its derivatives.
    fn add_jacobian(&self, t: f64, rod: &RodState, jac: &mut dyn ForceJacobian);
}

/// A couple per unit length on segment j that depends on t and theta_j only.
pub trait SegmentCouple: Send {
    fn name(&self) -> &'static str;
    /// Adds tau_j (N m / m) to `tau`.
    fn add_couples(&self, t: f64, theta: &[f64], tau: &mut [f64]);
    /// Adds d tau_j / d theta_j to `dtau`.
    fn add_derivatives(&self, t: f64, theta: &[f64], dtau: &mut [f64]);
}

/// Uniform magnetic field B(t) = [Bx, Bz] (T) as seen by the rod.
pub trait FieldSource: Send {
    fn b(&self, t: f64) -> [f64; 2];
}

impl<F: Fn(f64) -> [f64; 2] + Send> FieldSource for F {
    fn b(&self, t: f64) -> [f64; 2] {
        self(t)
    }
}

/// Meniscus angle law theta_t(h) at a sheet edge at height h (seed Eqs. 15-16).
pub trait MeniscusLaw: Send {
    fn theta_t(&self, h: f64) -> f64;
    fn dtheta_dh(&self, h: f64) -> f64;
}

/// The seed's linear fit, Eq. 16: theta_t = 7.652e-6 - 384.7 h (rad, h in m).
#[derive(Debug, Clone, Copy, Default)]
pub struct SeedLinearMeniscus;

impl MeniscusLaw for SeedLinearMeniscus {
    fn theta_t(&self, h: f64) -> f64 {
        7.652e-6 - 3.847e2 * h
    }
    fn dtheta_dh(&self, _h: f64) -> f64 {
        -3.847e2
    }
}

/// Resistive-force drag lumped on the nodes.
pub struct NodalRftDrag {
    pub drag: RftDrag,
}

impl NodalForce for NodalRftDrag {
    fn name(&self) -> &'static str {
        "rft_drag"
    }
    fn add_forces(&self, _t: f64, rod: &RodState, fx: &mut [f64], fz: &mut [f64]) {
        for k in 0..rod.x.len() {
            let f = self.drag.force(rod.theta_node[k], [rod.vx[k], rod.vz[k]]);
            fx[k] += rod.weight[k] * f[0];
            fz[k] += rod.weight[k] * f[1];
        }
    }
    fn add_jacobian(&self, _t: f64, rod: &RodState, jac: &mut dyn ForceJacobian) {
        let (xt, xn) = (self.drag.xi_t, self.drag.xi_n);
        let d = xt - xn;
        for k in 0..rod.x.len() {
            let w = rod.weight[k];
            let (sn, cs) = rod.theta_node[k].sin_cos();
            let (vx, vz) = (rod.vx[k], rod.vz[k]);
            // dF/dv = -w (xi_n I + d t t^T)
            jac.add(k, 0, Var::Vx(k), -w * (xn + d * cs * cs));
            jac.add(k, 0, Var::Vz(k), -w * d * cs * sn);
            jac.add(k, 1, Var::Vx(k), -w * d * sn * cs);
            jac.add(k, 1, Var::Vz(k), -w * (xn + d * sn * sn));
            // dF/dtheta_bar = -w d [(n.v) t + (t.v) n], n = (-sin, cos)
            let tv = cs * vx + sn * vz;
            let nv = -sn * vx + cs * vz;
            let dfx = -w * d * (nv * cs - tv * sn);
            let dfz = -w * d * (nv * sn + tv * cs);
            for &(j, c) in rod.node_angle_weights(k).iter().flatten() {
                jac.add(k, 0, Var::Theta(j), c * dfx);
                jac.add(k, 1, Var::Theta(j), c * dfz);
            }
        }
    }
}

/// Buoyancy of a floating sheet (seed Eq. 3), restoring towards z = 0.
pub struct Buoyancy {
    /// rho g W, N/m^2.
    pub rho_g_width: f64,
}

impl NodalForce for Buoyancy {
    fn name(&self) -> &'static str {
        "buoyancy"
    }
    fn add_forces(&self, _t: f64, rod: &RodState, _fx: &mut [f64], fz: &mut [f64]) {
        for k in 0..rod.z.len() {
            fz[k] -= rod.weight[k] * self.rho_g_width * rod.z[k];
        }
    }
    fn add_jacobian(&self, _t: f64, rod: &RodState, jac: &mut dyn ForceJacobian) {
        for k in 0..rod.z.len() {
            jac.add(k, 1, Var::Z(k), -rod.weight[k] * self.rho_g_width);
        }
    }
}

/// Vertical surface tension along both long edges (seed Eq. 4): 2 gamma sin(theta_t(z)) per length.
pub struct LongEdgeTension {
    pub surface_tension: f64,
    pub meniscus: Box<dyn MeniscusLaw>,
}

impl NodalForce for LongEdgeTension {
    fn name(&self) -> &'static str {
        "long_edge_tension"
    }
    fn add_forces(&self, _t: f64, rod: &RodState, _fx: &mut [f64], fz: &mut [f64]) {
        for k in 0..rod.z.len() {
            let th = self.meniscus.theta_t(rod.z[k]);
            fz[k] += rod.weight[k] * 2.0 * self.surface_tension * th.sin();
        }
    }
    fn add_jacobian(&self, _t: f64, rod: &RodState, jac: &mut dyn ForceJacobian) {
        for k in 0..rod.z.len() {
            let z = rod.z[k];
            let th = self.meniscus.theta_t(z);
            let d =
                rod.weight[k] * 2.0 * self.surface_tension * th.cos() * self.meniscus.dtheta_dh(z);
            jac.add(k, 1, Var::Z(k), d);
        }
    }
}

/// Surface tension at the two short edges (seed Eqs. 5, 6), point forces on the end nodes.
pub struct ShortEdgeTension {
    /// gamma W, N.
    pub gamma_width: f64,
    pub meniscus: Box<dyn MeniscusLaw>,
}

impl NodalForce for ShortEdgeTension {
    fn name(&self) -> &'static str {
        "short_edge_tension"
    }
    fn add_forces(&self, _t: f64, rod: &RodState, fx: &mut [f64], fz: &mut [f64]) {
        let last = rod.z.len() - 1;
        for (k, outward) in [(0, -1.0), (last, 1.0)] {
            let th = self.meniscus.theta_t(rod.z[k]);
            fx[k] += outward * self.gamma_width * th.cos();
            fz[k] += self.gamma_width * th.sin();
        }
    }
    fn add_jacobian(&self, _t: f64, rod: &RodState, jac: &mut dyn ForceJacobian) {
        let last = rod.z.len() - 1;
        for (k, outward) in [(0, -1.0), (last, 1.0)] {
            let z = rod.z[k];
            let th = self.meniscus.theta_t(z);
            let dth = self.meniscus.dtheta_dh(z);
            jac.add(
                k,
                0,
                Var::Z(k),
                -outward * self.gamma_width * th.sin() * dth,
            );
            jac.add(k, 1, Var::Z(k), self.gamma_width * th.cos() * dth);
        }
    }
}

/// Magnetic couple per length (seed Eq. 2) on each segment:
/// tau_j = A M_j |B| sin(angle(B) - theta_j - phi_j) = A M_j (Bz cos(theta_j + phi_j) - Bx sin(theta_j + phi_j)).
pub struct MagneticTorque {
    /// A M_j (cross-section area times magnetization magnitude), A*m = N/T.
    pub area_times_m: Vec<f64>,
    /// Material-frame magnetization angle phi_j at the segment midpoints (2 pi s / lambda).
    pub material_angle: Vec<f64>,
    pub field: Box<dyn FieldSource>,
}

impl SegmentCouple for MagneticTorque {
    fn name(&self) -> &'static str {
        "magnetic_couple"
    }
    fn add_couples(&self, t: f64, theta: &[f64], tau: &mut [f64]) {
        let [bx, bz] = self.field.b(t);
        for j in 0..theta.len() {
            let (sn, cs) = (theta[j] + self.material_angle[j]).sin_cos();
            tau[j] += self.area_times_m[j] * (bz * cs - bx * sn);
        }
    }
    fn add_derivatives(&self, t: f64, theta: &[f64], dtau: &mut [f64]) {
        let [bx, bz] = self.field.b(t);
        for j in 0..theta.len() {
            let (sn, cs) = (theta[j] + self.material_angle[j]).sin_cos();
            dtau[j] -= self.area_times_m[j] * (bz * sn + bx * cs);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat_rod(n: usize, z: f64) -> RodState {
        let mut st = RodState::new(n, 1.0 / n as f64);
        for k in 0..=n {
            st.x[k] = k as f64 / n as f64;
            st.z[k] = z;
        }
        st.update_node_angles();
        st
    }

    #[test]
    fn magnetic_couple_turns_magnetization_towards_field() {
        // Uniform magnetization along the tangent, rod along x, field along +z:
        // beta = +90 deg, couple = +A M B (turns theta towards +z).
        let m = MagneticTorque {
            area_times_m: vec![2.0],
            material_angle: vec![0.0],
            field: Box::new(|_t: f64| [0.0, 0.5]),
        };
        let mut tau = [0.0];
        m.add_couples(0.0, &[0.0], &mut tau);
        assert!((tau[0] - 1.0).abs() < 1e-15);
        // Aligned with the field: no couple, and a stable equilibrium (d tau / d theta < 0).
        let mut tau = [0.0];
        let mut d = [0.0];
        m.add_couples(0.0, &[std::f64::consts::FRAC_PI_2], &mut tau);
        m.add_derivatives(0.0, &[std::f64::consts::FRAC_PI_2], &mut d);
        assert!(tau[0].abs() < 1e-15 && (d[0] + 1.0).abs() < 1e-15);
    }

    #[test]
    fn interface_forces_restore_a_raised_sheet() {
        let st = flat_rod(4, 1e-4);
        let mut fx = vec![0.0; 5];
        let mut fz = vec![0.0; 5];
        Buoyancy { rho_g_width: 12.8 }.add_forces(0.0, &st, &mut fx, &mut fz);
        assert!(fz.iter().all(|&f| f < 0.0));
        let mut fz2 = vec![0.0; 5];
        LongEdgeTension {
            surface_tension: 0.072,
            meniscus: Box::new(SeedLinearMeniscus),
        }
        .add_forces(0.0, &st, &mut fx, &mut fz2);
        assert!(fz2.iter().all(|&f| f < 0.0));
        let mut fx3 = vec![0.0; 5];
        let mut fz3 = vec![0.0; 5];
        ShortEdgeTension {
            gamma_width: 1e-4,
            meniscus: Box::new(SeedLinearMeniscus),
        }
        .add_forces(0.0, &st, &mut fx3, &mut fz3);
        // Ends pulled outwards, net horizontal force zero for a level sheet, and down.
        assert!(fx3[0] < 0.0 && fx3[4] > 0.0 && (fx3[0] + fx3[4]).abs() < 1e-18);
        assert!(fz3[0] < 0.0 && fz3[4] < 0.0);
    }

    #[test]
    fn drag_total_force_on_translating_rod_is_xi_times_length() {
        let mut st = flat_rod(8, 0.0);
        for k in 0..=8 {
            st.vx[k] = 1.0;
            st.vz[k] = 2.0;
        }
        let mut fx = vec![0.0; 9];
        let mut fz = vec![0.0; 9];
        NodalRftDrag {
            drag: RftDrag::new(1.5, 3.0).unwrap(),
        }
        .add_forces(0.0, &st, &mut fx, &mut fz);
        // Length 1: tangential -xi_t * 1, normal -xi_n * 2.
        assert!((fx.iter().sum::<f64>() + 1.5).abs() < 1e-12);
        assert!((fz.iter().sum::<f64>() + 6.0).abs() < 1e-12);
    }
}
