//! Physics terms of the rod DAE: forces lumped on nodes and couples on segments, each with its
//! analytic derivatives, behind the traits of [`crate::dynamics::contract`]. A model is a list of
//! terms chosen from the scene, leaving out what the scene does not need: no interface terms
//! under water, no fluid in statics, no frame on a free swimmer.
//!
//! Each term holds the pointwise law of [`crate::physics`] that the statics uses too, and only
//! adds the discretization: evaluation at the nodes or segment midpoints, lumping on the dual
//! cells h_k ([`crate::staggered`]) and the chain rule to the rod's unknowns. Signs (each checked
//! by a unit test whose answer is known):
//! - [`rft_drag::NodalRftDrag`]: F_k = h_k f_rft(theta_bar_k, v_k),
//!   f_rft = -(xi_t t t^T + xi_n n n^T) v ([`crate::physics::fluid::rft`]), opposes motion;
//! - [`interface::Buoyancy`] (seed Eq. 3): F_z = h_k (-rho g W z_k), restoring towards the
//!   undisturbed surface z = 0;
//! - [`interface::LongEdgeTension`] (seed Eq. 4): F_z = h_k 2 gamma sin(theta_t(z_k)); with the
//!   seed's meniscus law theta_t < 0 for z > 0, so it pulls a raised sheet down (restoring);
//! - [`interface::ShortEdgeTension`] (seed Eqs. 5, 6): point forces gamma W (-+cos theta_t,
//!   sin theta_t) at s = 0 (pointing to -x) and s = L (pointing to +x): the short edges are
//!   pulled outwards and vertically towards the surface (all three from
//!   [`crate::physics::interface`]);
//! - [`magnetic::MagneticTorque`] (seed Eq. 2): tau_j = A M |B| sin(beta_j),
//!   beta_j = angle(B) - (theta_j + phi(s_j)) at the segment midpoints
//!   ([`crate::physics::magnetic_couple`]): turns the local magnetization towards B.
//!
//! - [`unsteady_fluid::UnsteadyFluid`] (`[fluid] model = "unsteady"`): the reactive load of
//!   [`crate::physics::fluid::reactive`] (the added mass on the node accelerations, the flux in
//!   conservation form) plus the memory kernel's viscous load
//!   ([`crate::physics::fluid::unsteady::MemoryKernel::load`]), a nodal force with auxiliary
//!   states ([`crate::dynamics::contract::AuxiliaryStates`]: the kernel's poles); a uniformly
//!   translating rod feels no load inside (d'Alembert), a rigidly turning one no tangential
//!   load inside.
//!
//! The nonlocal fluid drags (slender-body theory, Stokeslets) are terms too, with their own
//! state: [`crate::dynamics::nonlocal_drag`].
pub mod interface;
pub mod magnetic;
pub mod rft_drag;
pub mod unsteady_fluid;

pub use interface::{Buoyancy, LongEdgeTension, ShortEdgeTension};
pub use magnetic::MagneticTorque;
pub use rft_drag::NodalRftDrag;

#[cfg(test)]
pub(crate) mod test_rods {
    use crate::dynamics::contract::RodState;

    /// A straight rod of length 1 along x at height z, at rest.
    pub fn flat_rod(n: usize, z: f64) -> RodState {
        let mut st = RodState::new(n, 1.0 / n as f64);
        for k in 0..=n {
            st.x[k] = k as f64 / n as f64;
            st.z[k] = z;
        }
        st.update_geometry();
        st
    }
}
