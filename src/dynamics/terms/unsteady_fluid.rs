//! The water's inertia in the rod DAE (`[fluid] model = "unsteady"`): the reactive load of
//! Lighthill's large-amplitude elongated-body theory plus the viscous memory kernel of
//! [`crate::physics::fluid::unsteady`], lumped on the nodes.
//!
//! # The load per length
//! The reactive load, its local part -m (a . n) n + m Omega (u n + w t) and its flux
//! Phi = m u w n - (1/2) m w^2 t with their derivatives, is the law of
//! [`crate::physics::fluid::reactive`] (derivation and checks there); here it is lumped on the
//! nodes: node k takes the local part of its dual cell (the law with the cell's added mass
//! h_k m), and the flux's derivative along the body in conservation form (below). Checks of the
//! lumped load: a straight rod translating uniformly feels nothing in the interior
//! (d'Alembert); a straight rod turning rigidly feels no tangential load in the interior (unit
//! tests below).
//!
//! # The ends (the Kutta condition)
//! The flux Phi = m u w n - (1/2) m w^2 t is discretized in conservation form on the dual cells:
//! node k gains Phi_{k+1/2} - Phi_{k-1/2} with Phi_{k+1/2} the mean of the nodes' fluxes. At the
//! leading edge the section momentum is created from nothing (flux 0 outside the body: the body
//! feels the jump); at the trailing edge it is shed into the wake, so the flux outside equals the
//! flux at the edge and the body feels no jump. Summed over the body the flux terms leave
//! Lighthill's end term, the momentum shed at the tail, +Phi(L) (trailing edge at s = L) or
//! -Phi(0) (at s = 0). For small amplitude and a held sheet (u = 0) its mean is
//! -(1/2) m <w_tail^2> along the tangent: a thrust (1/2) m <h_t^2>_tail towards the leading edge,
//! Lighthill's small-amplitude result with zero swimming speed. The trailing edge is the end the
//! bending wave travels to (`[fluid] trailing_edge`, by default from the field's sense).
//!
//! # The viscous part
//! The Stokes-layer damping and the frequency-dependent part of the added mass are the memory
//! kernels of [`MemoryKernel`] applied to w (normal) and u (tangential), in the frame of the
//! section; each kernel pole is one auxiliary state per node, p' = -lambda (p + a_k w), so the
//! node's viscous load is h_k [(K_n w - sum p_n) n + (K_t u - sum p_t) t] with
//! K = -(c_0 + sum a_k). The reactive (inviscid) and viscous loads add: the first is the
//! potential-flow limit of the impedance (its i w m_inf part), the kernel the rest.
//!
//! # As a term
//! [`UnsteadyFluid`] is a [`NodalForce`] with auxiliary states ([`AuxiliaryStates`]): the
//! memory states are its S = S_n + S_t states per node (normal poles first), the added mass
//! enters through the node accelerations ([`Var::Ax`], [`Var::Az`]); the rod carries, writes and
//! condenses the states without knowing they are a fluid's.
#![allow(clippy::needless_range_loop)] // index loops mirror the equations (node k, segment j)
use crate::analysis::thrust_budget::BudgetPart;
use crate::dynamics::contract::{
    AuxiliaryStates, ForceJacobian, LoadKind, NodalForce, RateJacobian, RodState, Var,
};
use crate::physics::fluid::plate_friction::PlateFriction;
use crate::physics::fluid::reactive::{ReactiveLoad, SectionMotion};
use crate::physics::fluid::unsteady::MemoryKernel;
use crate::physics::fluid::wave_thinning::WaveThinnedFriction;

/// Which end sheds the fluid momentum into the wake.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TrailingEdge {
    /// s = 0.
    Start,
    /// s = L.
    End,
}

/// The unsteady fluid of a rod: kernels per length and the trailing edge.
#[derive(Debug, Clone, PartialEq)]
pub struct UnsteadyFluid {
    pub normal: MemoryKernel,
    pub tangential: MemoryKernel,
    pub trailing: TrailingEdge,
    /// Whether the body feels the momentum created at the leading edge (the flux outside it is
    /// zero: full leading-edge suction) or not (the flux outside equals the flux at the edge, as
    /// at the trailing edge: the leading edge sheds nothing and sucks nothing).
    pub leading_edge_suction: bool,
    /// The steady edgewise drag beyond Stokes flow ([`PlateFriction`], `[fluid] steady_drag =
    /// "boundary-layer"`): the tangential kernel's quasi-steady part c_0 u becomes c_0 u g(u).
    /// `None`: the Stokes (RFT) drag c_0 u alone.
    pub steady_drag: Option<PlateFriction>,
    /// The boundary-layer thinning of the normal motion on that drag
    /// ([`WaveThinnedFriction`], `[fluid] steady_drag = "wave-thinned"`): its strain wavenumber
    /// kappa (1/m), the steady drag becoming f(u, w). `None`, or without [`Self::steady_drag`]:
    /// the flat plate's drag.
    pub thinning_wavenumber: Option<f64>,
}

/// The unsteady fluid's load on the whole rod split by origin, each summed over the nodes, N
/// ([`UnsteadyFluid::parts`]); the parts add up to the load its [`NodalForce::add_forces`] puts
/// on the nodes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct UnsteadyLoadParts {
    /// Lighthill's end term at the trailing edge, +Phi(TE) (the momentum shed into the wake;
    /// with the trailing edge at s = 0 the outward end term -Phi(0) is meant, and so on).
    pub trailing_edge: [f64; 2],
    /// Lighthill's end term at the leading edge, -Phi(LE) outward: the momentum flux the body
    /// carries past its front end.
    pub leading_edge: [f64; 2],
    /// The leading-edge suction, +Phi(LE) outward when on (zero when off): the jump the body
    /// feels where the section momentum is created from nothing. On, it cancels
    /// [`Self::leading_edge`].
    pub leading_edge_suction: [f64; 2],
    /// The interior reactive load -d/dt (m w n) summed: minus the rate of change of the fluid
    /// momentum the sections carry (its period mean vanishes in a periodic state).
    pub interior: [f64; 2],
    /// The normal memory kernel's load (K_n w - sum p_n) n: Sader's oscillatory normal load,
    /// quasi-steady part c_0 included.
    pub normal: [f64; 2],
    /// The tangential memory kernel's load less its quasi-steady part: the Stokes layer's
    /// oscillatory skin friction.
    pub tangential_oscillatory: [f64; 2],
    /// The steady skin drag: the tangential kernel's quasi-steady part -c_0 u t, times g(u) with
    /// the boundary-layer law ([`UnsteadyFluid::steady_drag`]).
    pub tangential_steady: [f64; 2],
}

/// A node's velocity in the frame of its section: what the kernels filter.
#[derive(Debug, Clone, Copy, PartialEq)]
struct SectionVelocity {
    /// Tangential velocity u = v . t, m/s.
    pub u: f64,
    /// Normal velocity w = v . n, m/s.
    pub w: f64,
    /// The section's unit tangent t (n = (-t_z, t_x)).
    pub t: [f64; 2],
}

impl SectionVelocity {
    /// (u, w) with the rigid translation `shift` (m/s) added to the node's velocity.
    fn shifted(&self, shift: [f64; 2]) -> (f64, f64) {
        let [tx, tz] = self.t;
        (
            self.u + shift[0] * tx + shift[1] * tz,
            self.w - shift[0] * tz + shift[1] * tx,
        )
    }
}

impl UnsteadyFluid {
    /// Auxiliary states per node (normal kernel first, then tangential).
    pub fn states(&self) -> usize {
        self.normal.states() + self.tangential.states()
    }

    /// Potential-flow added mass per length m, kg/m.
    pub fn added_mass(&self) -> f64 {
        self.normal.added_mass
    }

    /// The motion of node k's section (its rate of turn the weighted mean of the segments').
    fn kinematics(&self, st: &RodState, k: usize) -> SectionMotion {
        let omega = st
            .node_angle_weights(k)
            .iter()
            .flatten()
            .map(|&(j, cw)| cw * st.theta_dot[j])
            .sum();
        SectionMotion::new(
            st.node_tangent[k],
            [st.vx[k], st.vz[k]],
            st.acceleration(k),
            omega,
        )
    }

    /// Node k's velocity in the frame of its section.
    fn section_velocity(&self, st: &RodState, k: usize) -> SectionVelocity {
        let q = self.kinematics(st, k);
        SectionVelocity {
            u: q.u,
            w: q.w,
            t: q.t,
        }
    }

    /// The reactive law per length.
    fn reactive(&self) -> ReactiveLoad {
        ReactiveLoad {
            added_mass: self.added_mass(),
        }
    }

    /// The reactive law of node k's dual cell (added mass h_k m: the cell's load).
    fn cell_reactive(&self, st: &RodState, k: usize) -> ReactiveLoad {
        ReactiveLoad {
            added_mass: st.weight[k] * self.added_mass(),
        }
    }

    /// Flux coefficient: node k gains sum_j coef(k, j) Phi_j.
    fn flux_coefficients(&self, k: usize, segments: usize) -> [(usize, f64); 3] {
        let n = segments;
        // 1 where the flux outside the end equals the flux at the end (no jump): the trailing
        // edge, and the leading edge without suction; 0 where it is zero outside.
        let no_jump = |edge: TrailingEdge| {
            if self.trailing == edge || !self.leading_edge_suction {
                1.0
            } else {
                0.0
            }
        };
        let (start, end) = (no_jump(TrailingEdge::Start), no_jump(TrailingEdge::End));
        if k == 0 {
            [(0, 0.5 - start), (1, 0.5), (0, 0.0)]
        } else if k == n {
            [(n, end - 0.5), (n - 1, -0.5), (n, 0.0)]
        } else {
            [(k + 1, 0.5), (k - 1, -0.5), (k, 0.0)]
        }
    }

    /// The viscous loads per length at node k, normal K_n w - sum p_n and tangential
    /// K_t u - sum p_t ([`MemoryKernel::load`], the memory states p node k's auxiliary states:
    /// its normal states, then its tangential ones), and the tangential one's steady excess
    /// ([`Self::steady_excess`]).
    fn viscous_loads(&self, st: &RodState, k: usize, q: &SectionMotion) -> (f64, f64, f64) {
        let (pn, pt) = st.auxiliary_of(k).split_at(self.normal.states());
        let (excess, _, _) = self.steady_excess(q.u, q.w);
        (
            self.normal.load(q.w, pn),
            self.tangential.load(q.u, pt) + excess,
            excess,
        )
    }

    /// The steady drag beyond the kernel's Stokes part per length, -c_0 u (g(u) - 1) (or the
    /// thinned drag f(u, w) + c_0 u), and its derivatives in u and w (zero without
    /// [`Self::steady_drag`]).
    fn steady_excess(&self, u: f64, w: f64) -> (f64, f64, f64) {
        let c0 = self.tangential.drag;
        match (self.steady_drag, self.thinning_wavenumber) {
            (Some(plate), Some(strain_wavenumber)) => {
                let law = WaveThinnedFriction {
                    plate,
                    strain_wavenumber,
                };
                let d = law.drag(u, w);
                (d.drag + c0 * u, d.d_tangential + c0, d.d_normal)
            }
            (Some(law), None) => {
                let (g, dug) = law.factor(u);
                (-c0 * u * (g - 1.0), -c0 * (dug - 1.0), 0.0)
            }
            (None, _) => (0.0, 0.0, 0.0),
        }
    }

    /// The load of [`NodalForce::add_forces`] summed over the nodes and split by origin (the
    /// thrust budget). The flux terms telescope: in conservation form the nodes' flux
    /// differences sum to the fluxes outside the two ends, Phi_out(TE) - Phi_out(LE) with the
    /// trailing end's outside flux its own, Phi(TE), and the leading end's zero with suction
    /// (Phi(LE) without). That is Lighthill's two end terms, +Phi(TE) and -Phi(LE) (outward at
    /// each end), plus the suction +Phi(LE) when on. The remaining terms are summed as they are
    /// lumped.
    pub fn parts(&self, st: &RodState) -> UnsteadyLoadParts {
        let nodes = st.x.len();
        let c0t = self.tangential.drag;
        let mut parts = UnsteadyLoadParts::default();
        // Outward sign of an end: +1 at s = L, -1 at s = 0.
        let (te, le) = match self.trailing {
            TrailingEdge::End => ((nodes - 1, 1.0), (0, -1.0)),
            TrailingEdge::Start => ((0, -1.0), (nodes - 1, 1.0)),
        };
        for k in 0..nodes {
            let q = self.kinematics(st, k);
            let (ln, lt, excess) = self.viscous_loads(st, k, &q);
            let h = st.weight[k];
            let local = self.cell_reactive(st, k).local(&q);
            let steady = -c0t * q.u + excess;
            for c in 0..2 {
                parts.normal[c] += h * ln * q.n[c];
                parts.tangential_steady[c] += h * steady * q.t[c];
                parts.tangential_oscillatory[c] += h * (lt - steady) * q.t[c];
                parts.interior[c] += local[c];
            }
            let phi = self.reactive().flux(&q);
            for c in 0..2 {
                if k == te.0 {
                    parts.trailing_edge[c] += te.1 * phi[c];
                }
                if k == le.0 {
                    parts.leading_edge[c] += le.1 * phi[c];
                    if self.leading_edge_suction {
                        parts.leading_edge_suction[c] -= le.1 * phi[c];
                    }
                }
            }
        }
        parts
    }

    /// The flux's derivatives: node k gains coef * Phi_j, Phi_j = m (u w n - w^2 t / 2) at
    /// node j.
    fn add_flux_jacobian(&self, st: &RodState, jac: &mut dyn ForceJacobian) {
        let nodes = st.x.len();
        for k in 0..nodes {
            for (j, coef) in self.flux_coefficients(k, nodes - 1) {
                if coef == 0.0 {
                    continue;
                }
                let flux = self.reactive().flux_derivatives(&self.kinematics(st, j));
                let v_cols = [Var::Vx(j), Var::Vz(j)];
                for c in 0..2 {
                    for d in 0..2 {
                        jac.add(k, c, v_cols[d], coef * flux.velocity[c][d]);
                    }
                    for &(i, cw) in st.node_angle_weights(j).iter().flatten() {
                        jac.add(k, c, Var::Theta(i), coef * cw * flux.angle[c]);
                    }
                }
            }
        }
    }
}

impl NodalForce for UnsteadyFluid {
    fn name(&self) -> &'static str {
        "unsteady_fluid"
    }

    fn kind(&self) -> LoadKind {
        LoadKind::Fluid
    }

    /// The reactive local part and the viscous loads of each node's dual cell, then the flux
    /// differences in conservation form.
    fn add_forces(&self, _t: f64, st: &RodState, fx: &mut [f64], fz: &mut [f64]) {
        let nodes = st.x.len();
        let mut flux = vec![[0.0; 2]; nodes];
        for k in 0..nodes {
            let q = self.kinematics(st, k);
            let (ln, lt, _) = self.viscous_loads(st, k, &q);
            let h = st.weight[k];
            let local = self.cell_reactive(st, k).local(&q);
            fx[k] += h * (ln * q.n[0] + lt * q.t[0]) + local[0];
            fz[k] += h * (ln * q.n[1] + lt * q.t[1]) + local[1];
            flux[k] = self.reactive().flux(&q);
        }
        for k in 0..nodes {
            for (j, coef) in self.flux_coefficients(k, nodes - 1) {
                fx[k] += coef * flux[j][0];
                fz[k] += coef * flux[j][1];
            }
        }
    }

    fn add_jacobian(&self, _t: f64, st: &RodState, jac: &mut dyn ForceJacobian) {
        let (kn_dv, kt_dv) = (self.normal.load_dv(), self.tangential.load_dv());
        let kn = self.normal.states();
        for k in 0..st.x.len() {
            let q = self.kinematics(st, k);
            let (ln, lt, _) = self.viscous_loads(st, k, &q);
            let h = st.weight[k];
            let v_cols = [Var::Vx(k), Var::Vz(k)];
            let a_cols = [Var::Ax(k), Var::Az(k)];
            let local = self.cell_reactive(st, k).local_derivatives(&q);
            let (_, excess_du, excess_dw) = self.steady_excess(q.u, q.w);
            let kt_dv = kt_dv + excess_du;
            for c in 0..2 {
                for d in 0..2 {
                    // the tangential load's w-dependence (thinned drag): d w / d v = n
                    let dv = h
                        * (kn_dv * q.n[c] * q.n[d]
                            + kt_dv * q.t[c] * q.t[d]
                            + excess_dw * q.t[c] * q.n[d])
                        + local.velocity[c][d];
                    jac.add(k, c, v_cols[d], dv);
                    jac.add(k, c, a_cols[d], local.acceleration[c][d]);
                }
                // d u / d theta = w, d w / d theta = -u
                let dth = h
                    * (-kn_dv * q.u * q.n[c] - ln * q.t[c] + kt_dv * q.w * q.t[c] + lt * q.n[c]
                        - excess_dw * q.u * q.t[c])
                    + local.angle[c];
                let dom = local.rate_of_turn[c];
                for &(j, cw) in st.node_angle_weights(k).iter().flatten() {
                    jac.add(k, c, Var::Theta(j), cw * dth);
                    jac.add(k, c, Var::ThetaDot(j), cw * dom);
                }
                for i in 0..kn {
                    jac.add(k, c, Var::Auxiliary(k, i), -h * q.n[c]);
                }
                for i in 0..self.tangential.states() {
                    jac.add(k, c, Var::Auxiliary(k, kn + i), -h * q.t[c]);
                }
            }
        }
        self.add_flux_jacobian(st, jac);
    }
}

impl AuxiliaryStates for UnsteadyFluid {
    fn states_per_node(&self) -> usize {
        self.states()
    }

    /// p' = -lambda (p + a w) for the normal kernel's poles, with u for the tangential ones
    /// ([`MemoryKernel::state_rate`]).
    fn rates(&self, _t: f64, st: &RodState, rates: &mut [f64]) {
        let (kn, s) = (self.normal.states(), self.states());
        for k in 0..st.x.len() {
            let q = self.kinematics(st, k);
            let p = st.auxiliary_of(k);
            for i in 0..kn {
                rates[k * s + i] = self.normal.state_rate(i, q.w, p[i]);
            }
            for i in 0..self.tangential.states() {
                rates[k * s + kn + i] = self.tangential.state_rate(i, q.u, p[kn + i]);
            }
        }
    }

    fn add_rate_jacobian(&self, _t: f64, st: &RodState, jac: &mut dyn RateJacobian) {
        let kn = self.normal.states();
        for k in 0..st.x.len() {
            let q = self.kinematics(st, k);
            // The filtered velocity and its derivatives in v (along `dir`) and in the node angle.
            let kernels = [
                (&self.normal, 0, q.n, -q.u),
                (&self.tangential, kn, q.t, q.w),
            ];
            for (kernel, first, dir, d_angle) in kernels {
                for i in 0..kernel.states() {
                    let (lam, a) = (kernel.rates[i], kernel.weights[i]);
                    jac.add(k, first + i, Var::Auxiliary(k, first + i), -lam);
                    for (d, var) in [Var::Vx(k), Var::Vz(k)].into_iter().enumerate() {
                        jac.add(k, first + i, var, -(lam * a * dir[d]));
                    }
                    for &(j, cw) in st.node_angle_weights(k).iter().flatten() {
                        jac.add(k, first + i, Var::Theta(j), -(cw * lam * a * d_angle));
                    }
                }
            }
        }
    }

    /// The periodic response of every pole ([`MemoryKernel::periodic_states`]) to the section
    /// velocities of the period, shifted.
    fn periodic_states(
        &self,
        motion: &[RodState],
        dt: f64,
        shift: [f64; 2],
        last: usize,
        set: &mut dyn FnMut(usize, usize, usize, f64),
    ) {
        let first = motion.len() - last.min(motion.len());
        let nodes = motion.first().map_or(0, |st| st.x.len());
        for k in 0..nodes {
            let (u, w): (Vec<f64>, Vec<f64>) = motion
                .iter()
                .map(|st| self.section_velocity(st, k).shifted(shift))
                .unzip();
            let normal = self.normal.periodic_states(&w, dt);
            let tangential = self.tangential.periodic_states(&u, dt);
            for (i, states) in normal.iter().chain(&tangential).enumerate() {
                for (m, p) in states[first..].iter().take(last).enumerate() {
                    set(m, k, i, *p);
                }
            }
        }
    }

    fn load_parts(&self, _t: f64, st: &RodState) -> Vec<(BudgetPart, [f64; 2])> {
        let p = self.parts(st);
        vec![
            (BudgetPart::ReactiveTrailingEdge, p.trailing_edge),
            (BudgetPart::ReactiveLeadingEdge, p.leading_edge),
            (BudgetPart::LeadingEdgeSuction, p.leading_edge_suction),
            (BudgetPart::ReactiveInterior, p.interior),
            (BudgetPart::OscillatoryNormal, p.normal),
            (BudgetPart::OscillatoryTangential, p.tangential_oscillatory),
            (BudgetPart::SteadyDrag, p.tangential_steady),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A kernel with no memory and no drag: the reactive load alone.
    fn inviscid(added_mass: f64) -> MemoryKernel {
        MemoryKernel {
            drag: 0.0,
            added_mass,
            rates: vec![],
            weights: vec![],
            band: (1.0, 10.0),
        }
    }

    /// A straight rod along x (N segments of length h) with node velocities v(s) and
    /// accelerations a(s), turning at rate `omega`; returns the nodal loads.
    fn loads(
        n: usize,
        v: &dyn Fn(f64) -> [f64; 2],
        a: &dyn Fn(f64) -> [f64; 2],
        omega: f64,
        trailing: TrailingEdge,
    ) -> (Vec<f64>, Vec<f64>) {
        let h = 1.0 / n as f64;
        let fluid = UnsteadyFluid {
            normal: inviscid(2.0),
            tangential: inviscid(0.0),
            trailing,
            leading_edge_suction: true,
            steady_drag: None,
            thinning_wavenumber: None,
        };
        let mut st = RodState::new(n, h);
        for k in 0..=n {
            let s = k as f64 * h;
            st.x[k] = s;
            [st.vx[k], st.vz[k]] = v(s);
            [st.ax[k], st.az[k]] = a(s);
        }
        st.theta_dot.iter_mut().for_each(|w| *w = omega);
        st.update_geometry();
        let (mut fx, mut fz) = (vec![0.0; n + 1], vec![0.0; n + 1]);
        fluid.add_forces(0.0, &st, &mut fx, &mut fz);
        (fx, fz)
    }

    #[test]
    fn uniform_translation_loads_only_the_leading_edge() {
        // d'Alembert in the interior; the leading edge (s = 0, the plate moves towards -x)
        // creates the section momentum: node 0 gains Phi_{1/2} - 0 = Phi, the whole of
        // Lighthill's end term +Phi(L) (the flux is uniform).
        let (u, w) = (-0.3, 0.2);
        let (fx, fz) = loads(8, &|_| [u, w], &|_| [0.0, 0.0], 0.0, TrailingEdge::End);
        for k in 1..8 {
            assert!(fx[k].abs() < 1e-15 && fz[k].abs() < 1e-15, "node {k}");
        }
        // Phi = m (u w n - w^2 t / 2) with t = x, n = z, m = 2.
        let phi = [2.0 * (-0.5 * w * w), 2.0 * u * w];
        assert!((fx[0] - phi[0]).abs() < 1e-15 && (fz[0] - phi[1]).abs() < 1e-15);
        assert!(fx[8].abs() < 1e-15 && fz[8].abs() < 1e-15);
        // The plate moving left and up (incidence w/|u|) is pushed down by m |u| w: the lift of
        // slender-wing theory (Jones 1946), (pi/4) rho W^2 U^2 alpha; and forward (towards -x)
        // by m w^2 / 2, the leading-edge suction.
        let total_z: f64 = fz.iter().sum();
        assert!((total_z - 2.0 * u * w).abs() < 1e-15 && total_z < 0.0);
        assert!(fx.iter().sum::<f64>() < 0.0);
    }

    #[test]
    fn rigid_rotation_has_no_tangential_load_inside() {
        // Turning about s = 1/2 at rate W: v = W (s - 1/2) n, a = -W^2 (s - 1/2) t.
        let om = 3.0;
        let (fx, fz) = loads(
            10,
            &|s| [0.0, om * (s - 0.5)],
            &|s| [-om * om * (s - 0.5), 0.0],
            om,
            TrailingEdge::End,
        );
        for k in 1..10 {
            assert!(fx[k].abs() < 1e-13, "node {k}: tangential {}", fx[k]);
            assert!(fz[k].abs() < 1e-13, "node {k}: normal {}", fz[k]);
        }
    }

    #[test]
    fn normal_acceleration_meets_the_added_mass() {
        // v = 0, a = (0, 1): force -m h_k a on every node (m = 2), total -m L.
        let (fx, fz) = loads(4, &|_| [0.0, 0.0], &|_| [0.0, 1.0], 0.0, TrailingEdge::End);
        assert!(fx.iter().all(|f| f.abs() < 1e-15));
        assert!((fz.iter().sum::<f64>() + 2.0).abs() < 1e-14);
        assert!((fz[1] + 2.0 * 0.25).abs() < 1e-15);
        // Tangential acceleration carries no potential flow.
        let (fx, _) = loads(4, &|_| [0.0, 0.0], &|_| [1.0, 0.0], 0.0, TrailingEdge::End);
        assert!(fx.iter().all(|f| f.abs() < 1e-15));
    }

    #[test]
    fn uniform_translation_without_suction_loads_nothing() {
        // Without suction the leading edge sheds like the trailing edge: the uniform flux
        // leaves no jump anywhere and the translating plate feels no reactive load at all.
        let (u, w) = (-0.3, 0.2);
        let h = 1.0 / 8.0;
        let mut fluid = UnsteadyFluid {
            normal: inviscid(2.0),
            tangential: inviscid(0.0),
            trailing: TrailingEdge::End,
            leading_edge_suction: false,
            steady_drag: None,
            thinning_wavenumber: None,
        };
        let mut st = RodState::new(8, h);
        for k in 0..=8 {
            st.x[k] = k as f64 * h;
            [st.vx[k], st.vz[k]] = [u, w];
        }
        st.update_geometry();
        for trailing in [TrailingEdge::End, TrailingEdge::Start] {
            fluid.trailing = trailing;
            let (mut fx, mut fz) = (vec![0.0; 9], vec![0.0; 9]);
            fluid.add_forces(0.0, &st, &mut fx, &mut fz);
            assert!(
                fx.iter().chain(&fz).all(|f| f.abs() < 1e-15),
                "{fx:?} {fz:?}"
            );
        }
    }

    /// A kernel with drag, added mass and two memory poles.
    fn viscous(drag: f64, added_mass: f64) -> MemoryKernel {
        MemoryKernel {
            drag,
            added_mass,
            rates: vec![10.0, 100.0],
            weights: vec![0.3, 0.7],
            band: (1.0, 100.0),
        }
    }

    #[test]
    fn load_parts_add_up_to_the_nodal_loads() {
        // A bent rod with arbitrary velocities, accelerations, turning rates and memory
        // states: the parts of the budget sum to the loads the residual lumps on the nodes,
        // for either trailing edge, with the suction on or off (on, the suction cancels
        // Lighthill's leading-edge term), and with the boundary-layer steady drag on the
        // trailing-edge-at-s = 0 cases (wave-thinned on one).
        let n = 7;
        let h = 1.0 / n as f64;
        for trailing in [TrailingEdge::End, TrailingEdge::Start] {
            for suction in [true, false] {
                let fluid = UnsteadyFluid {
                    normal: viscous_kernels().0,
                    tangential: viscous_kernels().1,
                    trailing,
                    leading_edge_suction: suction,
                    steady_drag: (trailing == TrailingEdge::Start).then(|| {
                        PlateFriction::new(viscous_kernels().1.drag, 1000.0, 1e-6, 1.0, 0.3, 2.0)
                    }),
                    // and the thinned drag on one of them
                    thinning_wavenumber: (trailing == TrailingEdge::Start && !suction)
                        .then_some(3000.0),
                };
                let s_per_node = fluid.states();
                let mut st = RodState::new(n, h);
                st.auxiliary_per_node = s_per_node;
                st.auxiliary = vec![0.0; (n + 1) * s_per_node];
                for j in 0..n {
                    st.theta[j] = 0.4 * (j as f64).sin();
                    st.theta_dot[j] = 0.7 * (1.3 * j as f64).cos();
                }
                for k in 0..=n {
                    let s = k as f64;
                    [st.vx[k], st.vz[k]] = [0.2 - 0.1 * s.cos(), 0.3 * (0.9 * s + 0.5).sin()];
                    [st.ax[k], st.az[k]] = [(0.5 * s).cos(), -0.2 * s];
                    for i in 0..s_per_node {
                        st.auxiliary[k * s_per_node + i] = 0.05 * (s + 2.0 * i as f64).sin();
                    }
                }
                st.update_geometry();
                let (mut fx, mut fz) = (vec![0.0; n + 1], vec![0.0; n + 1]);
                fluid.add_forces(0.0, &st, &mut fx, &mut fz);
                let p = fluid.parts(&st);
                let total = [fx.iter().sum::<f64>(), fz.iter().sum::<f64>()];
                for c in 0..2 {
                    let sum = p.trailing_edge[c]
                        + p.leading_edge[c]
                        + p.leading_edge_suction[c]
                        + p.interior[c]
                        + p.normal[c]
                        + p.tangential_oscillatory[c]
                        + p.tangential_steady[c];
                    assert!(
                        (sum - total[c]).abs() < 1e-14,
                        "{trailing:?} suction {suction}: {sum} vs {}",
                        total[c]
                    );
                    let le = p.leading_edge[c] + p.leading_edge_suction[c];
                    if suction {
                        assert!(le.abs() < 1e-15);
                    } else {
                        assert_eq!(p.leading_edge_suction[c], 0.0);
                    }
                    assert!(p.leading_edge[c] != 0.0 && p.trailing_edge[c] != 0.0);
                }
            }
        }
    }

    fn viscous_kernels() -> (MemoryKernel, MemoryKernel) {
        (viscous(0.5, 2.0), viscous(0.2, 0.0))
    }
}
