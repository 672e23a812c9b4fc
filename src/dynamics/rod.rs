//! The assembled rod DAE: residual F(t, y, y') and its analytic Jacobian dF/dy + cj dF/dy'.
//! Equations and unknowns are derived in the module doc of [`crate::dynamics`]; their places in
//! the vectors in [`crate::dynamics::layout`].
#![allow(clippy::needless_range_loop)] // index loops mirror the equations (node k, segment j)
use crate::dynamics::boundary::Boundary;
use crate::dynamics::condensed_solve::Condensation;
use crate::dynamics::contract::{
    AuxiliaryStates, ForceJacobian, NodalForce, RateJacobian, RodState, SegmentCouple, TermError,
    Var,
};
use crate::dynamics::layout::Layout;
use crate::physics::elasticity::BendingLaw;

/// Unpacks y, y' of a rod laid out as `l` into `st`.
pub(crate) fn unpack_into(l: Layout, y: &[f64], yp: &[f64], st: &mut RodState) {
    for k in 0..=l.segments {
        st.x[k] = y[l.x(k)];
        st.z[k] = y[l.z(k)];
        st.vx[k] = y[l.vx(k)];
        st.vz[k] = y[l.vz(k)];
        if l.inertia {
            st.ax[k] = y[l.ax(k)];
            st.az[k] = y[l.ax(k) + 1];
        }
    }
    let s = l.memory;
    st.auxiliary_per_node = s;
    st.auxiliary.resize((l.segments + 1) * s, 0.0);
    for k in 0..=l.segments {
        for i in 0..s {
            st.auxiliary[k * s + i] = y[l.memory(k, i)];
        }
    }
    for j in 0..l.segments {
        st.theta[j] = y[l.theta(j)];
        // The segment's angular rate: its own unknown with inertia, theta' without.
        st.theta_dot[j] = if l.inertia {
            y[l.omega(j)]
        } else {
            yp[l.theta(j)]
        };
        st.nx[j] = y[l.nx(j)];
        st.nz[j] = y[l.nz(j)];
    }
    st.update_geometry();
}

/// A state y and its rates y'.
pub type StateAndRates = (Vec<f64>, Vec<f64>);

/// The rod DAE assembled from its terms.
pub struct RodModel {
    pub length: f64,
    /// The bending law M = EI (kappa - kappa0) (seed Eq. 14).
    pub bending: BendingLaw,
    /// Intrinsic curvature at the nodes (N + 1), 1/m.
    pub kappa0: Vec<f64>,
    pub nodal: Vec<Box<dyn NodalForce>>,
    pub couples: Vec<Box<dyn SegmentCouple>>,
    pub boundary: Boundary,
    pub layout: Layout,
    /// Lumped node masses rho A h_k, kg (rod inertia); None in Stokes flow without inertia.
    pub node_mass: Option<Vec<f64>>,
    /// A nodal force with auxiliary states of its own (at most one: the states of node k sit
    /// in one block of the layout); it needs rod inertia when it depends on the accelerations.
    pub auxiliary_term: Option<Box<dyn AuxiliaryStates>>,
    state: RodState,
    /// The auxiliary states' rates g of the last residual, node by node.
    rates: Vec<f64>,
    fx: Vec<f64>,
    fz: Vec<f64>,
    tau: Vec<f64>,
}

struct RowMap<'a, F: FnMut(usize, usize, f64)> {
    layout: Layout,
    /// d y' / d y of the BDF method (columns of rates are scaled by it).
    cj: f64,
    sink: &'a mut F,
}

impl<F: FnMut(usize, usize, f64)> RowMap<'_, F> {
    /// The column of `var` and the factor its derivative takes there.
    fn column(&self, var: Var) -> (usize, Option<f64>) {
        let l = self.layout;
        let col = match var {
            Var::X(k) => l.x(k),
            Var::Z(k) => l.z(k),
            Var::Vx(k) => l.vx(k),
            Var::Vz(k) => l.vz(k),
            Var::Theta(j) => l.theta(j),
            Var::Ax(k) => l.ax(k),
            Var::Az(k) => l.ax(k) + 1,
            Var::Auxiliary(k, i) => l.memory(k, i),
            Var::ThetaDot(j) => {
                // The segment rate: the unknown omega_j with inertia, theta_j' (column theta_j
                // times cj) without.
                return if l.inertia {
                    (l.omega(j), Some(1.0))
                } else {
                    (l.theta(j), Some(self.cj))
                };
            }
        };
        (col, None)
    }

    fn put(&mut self, row: usize, var: Var, value: f64) {
        match self.column(var) {
            (col, Some(factor)) => (self.sink)(row, col, factor * value),
            (col, None) => (self.sink)(row, col, value),
        }
    }
}

impl<F: FnMut(usize, usize, f64)> ForceJacobian for RowMap<'_, F> {
    fn add(&mut self, node: usize, component: usize, var: Var, value: f64) {
        self.put(self.layout.force_row(node, component), var, value);
    }
}

/// The rows p' - g of the auxiliary states take -dg/d var.
impl<F: FnMut(usize, usize, f64)> RateJacobian for RowMap<'_, F> {
    fn add(&mut self, node: usize, state: usize, var: Var, value: f64) {
        self.put(self.layout.memory(node, state), var, -value);
    }
}

impl RodModel {
    /// A straight rod with no terms yet.
    pub fn new(segments: usize, length: f64, ei: f64, boundary: Boundary) -> RodModel {
        let layout = Layout {
            segments,
            reactions: boundary.has_reactions(),
            inertia: false,
            memory: 0,
        };
        RodModel {
            length,
            bending: BendingLaw { stiffness: ei },
            kappa0: vec![0.0; segments + 1],
            nodal: Vec::new(),
            couples: Vec::new(),
            boundary,
            layout,
            node_mass: None,
            auxiliary_term: None,
            state: RodState::new(segments, length / segments as f64),
            rates: Vec::new(),
            fx: vec![0.0; segments + 1],
            fz: vec![0.0; segments + 1],
            tau: vec![0.0; segments],
        }
    }

    /// Lets every nodal term update its own state at the unpacked state; stops at the first
    /// failure.
    fn refresh_terms(&mut self, t: f64) -> Result<(), TermError> {
        for term in &mut self.nodal {
            term.refresh(t, &self.state)?;
        }
        if let Some(term) = &mut self.auxiliary_term {
            term.refresh(t, &self.state)?;
        }
        Ok(())
    }

    /// Whether every nodal term is local (banded Jacobian); false with a nonlocal fluid model.
    pub fn is_banded(&self) -> bool {
        self.nodal.iter().all(|t| t.is_local())
            && self.auxiliary_term.as_ref().is_none_or(|t| t.is_local())
    }

    /// The same rod held differently (the layout follows).
    pub fn with_boundary(mut self, boundary: Boundary) -> RodModel {
        self.boundary = boundary;
        self.layout.reactions = boundary.has_reactions();
        self
    }

    /// Adds rod inertia with mass per length `rho A` (kg/m), or removes it with None: node masses
    /// rho A h_k lumped on the dual cells, so the node force balance gains -m_k a_k.
    pub fn with_inertia(mut self, mass_per_length: Option<f64>) -> RodModel {
        self.node_mass = mass_per_length.map(|m| self.state.weight.iter().map(|w| m * w).collect());
        self.layout.inertia = self.node_mass.is_some();
        self
    }

    /// Adds a nodal force with auxiliary states (the unsteady fluid,
    /// [`crate::dynamics::terms::unsteady_fluid`]); its states join the layout, S per node, in
    /// place of any such term before. Call after [`Self::with_inertia`] for a term that depends
    /// on the accelerations (an added mass).
    pub fn with_auxiliary_term(mut self, term: Box<dyn AuxiliaryStates>) -> RodModel {
        self.layout.memory = term.states_per_node();
        self.auxiliary_term = Some(term);
        self
    }

    pub fn with_force(mut self, term: Box<dyn NodalForce>) -> RodModel {
        self.nodal.push(term);
        self
    }

    pub fn with_couple(mut self, term: Box<dyn SegmentCouple>) -> RodModel {
        self.couples.push(term);
        self
    }

    pub fn segments(&self) -> usize {
        self.layout.segments
    }

    pub fn h(&self) -> f64 {
        self.state.h
    }

    pub fn size(&self) -> usize {
        self.layout.size()
    }

    /// Arc length of the nodes, m.
    pub fn node_s(&self) -> Vec<f64> {
        (0..=self.segments()).map(|k| k as f64 * self.h()).collect()
    }

    /// Arc length of the segment midpoints, m.
    pub fn segment_s(&self) -> Vec<f64> {
        (0..self.segments())
            .map(|j| (j as f64 + 0.5) * self.h())
            .collect()
    }

    /// The last unpacked state (after a residual or [`RodModel::unpack`] call).
    pub fn state(&self) -> &RodState {
        &self.state
    }

    /// (y, y') unpacked into a new [`RodState`] (the model's own state untouched).
    pub fn unpacked(&self, y: &[f64], yp: &[f64]) -> RodState {
        let mut st = RodState::new(self.layout.segments, self.h());
        unpack_into(self.layout, y, yp, &mut st);
        st
    }

    /// Writes into each `ys[m]` (a y of this model) the auxiliary states of the periodic
    /// response to one period of motion ([`AuxiliaryStates::periodic_states`]): `motion[m]` the
    /// rod at the m-th of equally spaced times `dt` apart, with the rigid translation `shift`
    /// (m/s) added. `ys` holds one y per sample, or only the last (the period's end). False
    /// (nothing written) without an auxiliary term.
    pub fn set_periodic_auxiliary_states(
        &self,
        motion: &[RodState],
        dt: f64,
        shift: [f64; 2],
        ys: &mut [Vec<f64>],
    ) -> bool {
        let Some(term) = &self.auxiliary_term else {
            return false;
        };
        let l = self.layout;
        term.periodic_states(motion, dt, shift, ys.len(), &mut |m, k, i, p| {
            ys[m][l.memory(k, i)] = p
        });
        true
    }

    /// Unpacks y, y' into the model's [`RodState`].
    pub fn unpack(&mut self, y: &[f64], yp: &[f64]) -> &RodState {
        unpack_into(self.layout, y, yp, &mut self.state);
        &self.state
    }

    /// Bending moment at node k and its derivatives with respect to the theta_j: the law
    /// [`BendingLaw::moment`] at the node curvature kappa_k = (theta_k - theta_{k-1}) / h inside
    /// and the half-cell difference to the clamp angle 0 at a clamped end (dM/dkappa = EI).
    fn moment(&self, k: usize) -> (f64, [Option<(usize, f64)>; 2]) {
        let n = self.segments();
        let h = self.h();
        let th = &self.state.theta;
        let law = self.bending;
        let ei = law.stiffness;
        if k == 0 {
            if self.boundary.clamped_at_start() {
                // Clamp angle 0 (frame along +x).
                let m = law.moment(th[0] / (0.5 * h), self.kappa0[0]);
                (m, [Some((0, 2.0 * ei / h)), None])
            } else {
                (0.0, [None, None])
            }
        } else if k == n {
            if self.boundary.clamped_at_end() {
                let m = law.moment(-th[n - 1] / (0.5 * h), self.kappa0[n]);
                (m, [Some((n - 1, -2.0 * ei / h)), None])
            } else {
                (0.0, [None, None])
            }
        } else {
            let m = law.moment((th[k] - th[k - 1]) / h, self.kappa0[k]);
            (m, [Some((k, ei / h)), Some((k - 1, -ei / h))])
        }
    }

    /// r = F(t, y, y'). A term whose state update fails (a fluid model's mobility at a bad trial
    /// state) fails the residual: `r` is then filled with NaN and the error returned.
    pub fn residual(
        &mut self,
        t: f64,
        y: &[f64],
        yp: &[f64],
        r: &mut [f64],
    ) -> Result<(), TermError> {
        self.unpack(y, yp);
        if let Err(e) = self.refresh_terms(t) {
            r.iter_mut().for_each(|v| *v = f64::NAN);
            return Err(e);
        }
        let l = self.layout;
        let n = l.segments;
        let h = self.h();
        self.fx.iter_mut().for_each(|f| *f = 0.0);
        self.fz.iter_mut().for_each(|f| *f = 0.0);
        self.tau.iter_mut().for_each(|f| *f = 0.0);
        for term in &self.nodal {
            term.add_forces(t, &self.state, &mut self.fx, &mut self.fz);
        }
        for term in &self.couples {
            term.add_couples(t, &self.state, &mut self.tau);
        }
        let st = &self.state;
        // Reference node and kinematics.
        r[l.x(0)] = yp[l.x(0)] - st.vx[0];
        r[l.z(0)] = yp[l.z(0)] - st.vz[0];
        for k in 1..=n {
            let j = k - 1;
            let [cs, sn] = self.state.tangent[j];
            r[l.x(k)] = st.x[k] - st.x[j] - h * cs;
            r[l.z(k)] = st.z[k] - st.z[j] - h * sn;
            r[l.vx(k)] = st.vx[k] - st.vx[j] + h * st.theta_dot[j] * sn;
            r[l.vz(k)] = st.vz[k] - st.vz[j] - h * st.theta_dot[j] * cs;
        }
        if let Some(mass) = &self.node_mass {
            // a_0 = v_0', theta_j' = omega_j, and the time derivative of the velocity
            // kinematics: a_{k} - a_{k-1} - h (omega_j' n(theta_j) - omega_j^2 t(theta_j)) = 0.
            r[l.vx(0)] = yp[l.vx(0)] - y[l.ax(0)];
            r[l.vz(0)] = yp[l.vz(0)] - y[l.ax(0) + 1];
            for j in 0..n {
                let w = st.theta_dot[j];
                let wp = yp[l.omega(j)];
                let [cs, sn] = self.state.tangent[j];
                r[l.theta(j)] = yp[l.theta(j)] - w;
                r[l.ax(j + 1)] = y[l.ax(j + 1)] - y[l.ax(j)] + h * (wp * sn + w * w * cs);
                r[l.ax(j + 1) + 1] =
                    y[l.ax(j + 1) + 1] - y[l.ax(j) + 1] - h * (wp * cs - w * w * sn);
            }
            for k in 0..=n {
                self.fx[k] -= mass[k] * y[l.ax(k)];
                self.fz[k] -= mass[k] * y[l.ax(k) + 1];
            }
        }
        self.auxiliary_residual(t, yp, r);
        let st = &self.state;
        // Node force balance.
        for k in 0..=n {
            let mut bx = self.fx[k];
            let mut bz = self.fz[k];
            if k < n {
                bx += st.nx[k];
                bz += st.nz[k];
            }
            if k > 0 {
                bx -= st.nx[k - 1];
                bz -= st.nz[k - 1];
            }
            r[l.force_row(k, 0)] = bx;
            r[l.force_row(k, 1)] = bz;
        }
        if l.reactions {
            r[l.force_row(0, 0)] += y[l.r0()];
            r[l.force_row(0, 1)] += y[l.r0() + 1];
            r[l.force_row(n, 0)] += y[l.rn()];
            r[l.force_row(n, 1)] += y[l.rn() + 1];
        }
        // Segment moment balance (each node's moment is used by the two segments beside it).
        let mut m0 = self.moment(0).0;
        for j in 0..n {
            let [cs, sn] = self.state.tangent[j];
            let m1 = self.moment(j + 1).0;
            let st = &self.state;
            r[l.moment_row(j)] = m1 - m0 + h * (cs * st.nz[j] - sn * st.nx[j]) + h * self.tau[j];
            m0 = m1;
        }
        self.frame_residual(y, r);
        Ok(())
    }

    /// The auxiliary term's share of the residual: its forces join the nodes' and its states'
    /// rows are p' - g(t, state).
    fn auxiliary_residual(&mut self, t: f64, yp: &[f64], r: &mut [f64]) {
        let Some(term) = &self.auxiliary_term else {
            return;
        };
        let l = self.layout;
        let n = l.segments;
        term.add_forces(t, &self.state, &mut self.fx, &mut self.fz);
        let s = l.memory;
        self.rates.resize((n + 1) * s, 0.0);
        term.rates(t, &self.state, &mut self.rates);
        for k in 0..=n {
            for i in 0..s {
                let row = l.memory(k, i);
                r[row] = yp[row] - self.rates[k * s + i];
            }
        }
    }

    /// The frame rows (see [`crate::dynamics::boundary`]). With P_N = (span, 0) the far
    /// attachment point (plus r_0 on a free frame), e = r_N - P_N its drift, and k_b the
    /// stabilization rate:
    /// - held frame: v_0 = 0 and v_N + k_b e = 0; with inertia (acceleration level)
    ///   a_0 + 2 k_b v_0 + k_b^2 r_0 = 0 and a_N + 2 k_b v_N + k_b^2 e = 0;
    /// - free frame: the frame's force balance -C v_0 - R_0 - R_N = 0 (its velocity is v_0;
    ///   C = diag(c_x, c_z)) and (v_N - v_0) + k_b e = 0; with inertia
    ///   (a_N - a_0) + 2 k_b (v_N - v_0) + k_b^2 e = 0.
    fn frame_residual(&self, y: &[f64], r: &mut [f64]) {
        if let Boundary::Cantilever {
            stabilization_rate: kb,
        } = self.boundary
        {
            // The clamp holds node 0 at the origin: v_0 + k_b r_0 = 0, with inertia
            // a_0 + 2 k_b v_0 + k_b^2 r_0 = 0; the far end is free, R_N = 0.
            let (l, st) = (self.layout, &self.state);
            for c in 0..2 {
                let (x, v) = if c == 0 {
                    (st.x[0], st.vx[0])
                } else {
                    (st.z[0], st.vz[0])
                };
                r[l.r0() + c] = if l.inertia {
                    y[l.ax(0) + c] + 2.0 * kb * v + kb * kb * x
                } else {
                    v + kb * x
                };
                r[l.rn() + c] = y[l.rn() + c];
            }
            return;
        }
        let Some((_, span, kb)) = self.boundary.frame() else {
            return;
        };
        let l = self.layout;
        let n = l.segments;
        let st = &self.state;
        let free = matches!(self.boundary, Boundary::FreeFrame { .. });
        let (ox, oz, ux, uz) = if free {
            (st.x[0], st.z[0], st.vx[0], st.vz[0])
        } else {
            (0.0, 0.0, 0.0, 0.0)
        };
        let e = [st.x[n] - ox - span, st.z[n] - oz];
        let dv = [st.vx[n] - ux, st.vz[n] - uz];
        if let Boundary::FreeFrame { resistance, .. } = self.boundary {
            r[l.r0()] = -resistance[0] * st.vx[0] - y[l.r0()] - y[l.rn()];
            r[l.r0() + 1] = -resistance[1] * st.vz[0] - y[l.r0() + 1] - y[l.rn() + 1];
        }
        if l.inertia {
            let (a0x, a0z) = (y[l.ax(0)], y[l.ax(0) + 1]);
            if !free {
                r[l.r0()] = a0x + 2.0 * kb * st.vx[0] + kb * kb * st.x[0];
                r[l.r0() + 1] = a0z + 2.0 * kb * st.vz[0] + kb * kb * st.z[0];
            }
            let (bx, bz) = if free { (a0x, a0z) } else { (0.0, 0.0) };
            r[l.rn()] = y[l.ax(n)] - bx + 2.0 * kb * dv[0] + kb * kb * e[0];
            r[l.rn() + 1] = y[l.ax(n) + 1] - bz + 2.0 * kb * dv[1] + kb * kb * e[1];
        } else {
            if !free {
                r[l.r0()] = st.vx[0];
                r[l.r0() + 1] = st.vz[0];
            }
            r[l.rn()] = dv[0] + kb * e[0];
            r[l.rn() + 1] = dv[1] + kb * e[1];
        }
    }

    /// J = dF/dy + cj dF/dy', written entry by entry (`add(row, col, value)`, summed).
    pub fn jacobian(
        &mut self,
        t: f64,
        cj: f64,
        y: &[f64],
        yp: &[f64],
        add: &mut impl FnMut(usize, usize, f64),
    ) {
        self.unpack(y, yp);
        let l = self.layout;
        self.kinematics_jacobian(cj, add);
        self.inertia_jacobian(cj, yp, add);
        if let Some(term) = &self.auxiliary_term {
            let mut map = RowMap {
                layout: l,
                cj,
                sink: add,
            };
            term.add_jacobian(t, &self.state, &mut map);
            term.add_rate_jacobian(t, &self.state, &mut map);
            // The rows p' - g: cj on the diagonal.
            for k in 0..=l.segments {
                for i in 0..l.memory {
                    add(l.memory(k, i), l.memory(k, i), cj);
                }
            }
        }
        self.force_balance_jacobian(add);
        {
            let mut map = RowMap {
                layout: l,
                cj,
                sink: add,
            };
            for term in &self.nodal {
                term.add_jacobian(t, &self.state, &mut map);
            }
        }
        self.tau.iter_mut().for_each(|f| *f = 0.0);
        for term in &self.couples {
            term.add_derivatives(t, &self.state, &mut self.tau);
        }
        self.moment_jacobian(add);
        self.frame_jacobian(add);
    }

    /// Derivatives of the kinematic rows: x_0' = vx_0, z_0' = vz_0 and the chain
    /// r_k = r_{k-1} + h t_{k-1}, v_k = v_{k-1} + h theta_{k-1}' n_{k-1}.
    fn kinematics_jacobian(&self, cj: f64, add: &mut impl FnMut(usize, usize, f64)) {
        let l = self.layout;
        let n = l.segments;
        let h = self.h();
        let st = &self.state;
        add(l.x(0), l.x(0), cj);
        add(l.x(0), l.vx(0), -1.0);
        add(l.z(0), l.z(0), cj);
        add(l.z(0), l.vz(0), -1.0);
        // Column of segment j's rate and its factor: omega_j (1) with inertia, theta_j' (cj)
        // without.
        let rate = |j: usize| {
            if l.inertia {
                (l.omega(j), 1.0)
            } else {
                (l.theta(j), cj)
            }
        };
        for k in 1..=n {
            let j = k - 1;
            let [cs, sn] = self.state.tangent[j];
            let td = st.theta_dot[j];
            let (rc, rf) = rate(j);
            add(l.x(k), l.x(k), 1.0);
            add(l.x(k), l.x(j), -1.0);
            add(l.x(k), l.theta(j), h * sn);
            add(l.z(k), l.z(k), 1.0);
            add(l.z(k), l.z(j), -1.0);
            add(l.z(k), l.theta(j), -h * cs);
            add(l.vx(k), l.vx(k), 1.0);
            add(l.vx(k), l.vx(j), -1.0);
            add(l.vx(k), l.theta(j), h * td * cs);
            add(l.vx(k), rc, rf * h * sn);
            add(l.vz(k), l.vz(k), 1.0);
            add(l.vz(k), l.vz(j), -1.0);
            add(l.vz(k), l.theta(j), h * td * sn);
            add(l.vz(k), rc, -rf * h * cs);
        }
    }

    /// With rod inertia: derivatives of the rate rows (theta' = omega, v_0' = a_0), the
    /// acceleration chain and the node masses' -m a in the force rows.
    fn inertia_jacobian(&self, cj: f64, yp: &[f64], add: &mut impl FnMut(usize, usize, f64)) {
        let Some(mass) = &self.node_mass else {
            return;
        };
        let l = self.layout;
        let n = l.segments;
        let h = self.h();
        let st = &self.state;
        add(l.vx(0), l.vx(0), cj);
        add(l.vx(0), l.ax(0), -1.0);
        add(l.vz(0), l.vz(0), cj);
        add(l.vz(0), l.ax(0) + 1, -1.0);
        for j in 0..n {
            let [cs, sn] = self.state.tangent[j];
            let w = st.theta_dot[j];
            let wp = yp[l.omega(j)];
            add(l.theta(j), l.theta(j), cj);
            add(l.theta(j), l.omega(j), -1.0);
            let (ax, az) = (l.ax(j + 1), l.ax(j + 1) + 1);
            add(ax, ax, 1.0);
            add(ax, l.ax(j), -1.0);
            add(ax, l.omega(j), h * (cj * sn + 2.0 * w * cs));
            add(ax, l.theta(j), h * (wp * cs - w * w * sn));
            add(az, az, 1.0);
            add(az, l.ax(j) + 1, -1.0);
            add(az, l.omega(j), -h * (cj * cs - 2.0 * w * sn));
            add(az, l.theta(j), h * (wp * sn + w * w * cs));
        }
        for k in 0..=n {
            add(l.force_row(k, 0), l.ax(k), -mass[k]);
            add(l.force_row(k, 1), l.ax(k) + 1, -mass[k]);
        }
    }

    /// Derivatives of the force rows in the internal forces n_k - n_{k-1} and the end
    /// reactions.
    fn force_balance_jacobian(&self, add: &mut impl FnMut(usize, usize, f64)) {
        let l = self.layout;
        let n = l.segments;
        for k in 0..=n {
            for c in 0..2 {
                let row = l.force_row(k, c);
                if k < n {
                    add(row, l.nx(k) + c, 1.0);
                }
                if k > 0 {
                    add(row, l.nx(k - 1) + c, -1.0);
                }
            }
        }
        if l.reactions {
            for c in 0..2 {
                add(l.force_row(0, c), l.r0() + c, 1.0);
                add(l.force_row(n, c), l.rn() + c, 1.0);
            }
        }
    }

    /// Derivatives of the moment rows: the internal force's moment, the couples' derivatives
    /// (in `self.tau`) and the bending moments at the segment's two nodes.
    fn moment_jacobian(&self, add: &mut impl FnMut(usize, usize, f64)) {
        let l = self.layout;
        let n = l.segments;
        let h = self.h();
        for j in 0..n {
            let row = l.moment_row(j);
            let st = &self.state;
            let [cs, sn] = self.state.tangent[j];
            add(
                row,
                l.theta(j),
                h * (-sn * st.nz[j] - cs * st.nx[j]) + h * self.tau[j],
            );
            add(row, l.nz(j), h * cs);
            add(row, l.nx(j), -h * sn);
            for &(i, c) in self.moment(j + 1).1.iter().flatten() {
                add(row, l.theta(i), c);
            }
            for &(i, c) in self.moment(j).1.iter().flatten() {
                add(row, l.theta(i), -c);
            }
        }
    }

    /// Derivatives of [`Self::frame_residual`].
    fn frame_jacobian(&self, add: &mut impl FnMut(usize, usize, f64)) {
        if let Boundary::Cantilever {
            stabilization_rate: kb,
        } = self.boundary
        {
            let l = self.layout;
            for c in 0..2 {
                let (x0, v0, r0) = (l.x(0) + c, l.vx(0) + c, l.r0() + c);
                if l.inertia {
                    add(r0, l.ax(0) + c, 1.0);
                    add(r0, v0, 2.0 * kb);
                    add(r0, x0, kb * kb);
                } else {
                    add(r0, v0, 1.0);
                    add(r0, x0, kb);
                }
                add(l.rn() + c, l.rn() + c, 1.0);
            }
            return;
        }
        let Some((_, _, kb)) = self.boundary.frame() else {
            return;
        };
        let l = self.layout;
        let n = l.segments;
        let free = matches!(self.boundary, Boundary::FreeFrame { .. });
        if let Boundary::FreeFrame { resistance, .. } = self.boundary {
            for c in 0..2 {
                add(l.r0() + c, l.vx(0) + c, -resistance[c]);
                add(l.r0() + c, l.r0() + c, -1.0);
                add(l.r0() + c, l.rn() + c, -1.0);
            }
        }
        for c in 0..2 {
            let (xn, vn, rn) = (l.x(n) + c, l.vx(n) + c, l.rn() + c);
            let (x0, v0, r0) = (l.x(0) + c, l.vx(0) + c, l.r0() + c);
            if l.inertia {
                if !free {
                    add(r0, l.ax(0) + c, 1.0);
                    add(r0, v0, 2.0 * kb);
                    add(r0, x0, kb * kb);
                }
                add(rn, l.ax(n) + c, 1.0);
                add(rn, vn, 2.0 * kb);
                add(rn, xn, kb * kb);
                if free {
                    add(rn, l.ax(0) + c, -1.0);
                    add(rn, v0, -2.0 * kb);
                    add(rn, x0, -kb * kb);
                }
            } else {
                if !free {
                    add(r0, v0, 1.0);
                }
                add(rn, vn, 1.0);
                add(rn, xn, kb);
                if free {
                    add(rn, v0, -1.0);
                    add(rn, x0, -kb);
                }
            }
        }
    }

    /// The Jacobian's sparsity pattern: every (row, col) it writes, whatever the value written
    /// (sorted, without repeats), at a generic state.
    pub fn sparsity(&mut self) -> Vec<(usize, usize)> {
        let size = self.size();
        let y: Vec<f64> = (0..size).map(|i| 0.1 + 0.01 * i as f64).collect();
        let yp = vec![0.3; size];
        let mut pattern = Vec::new();
        self.jacobian(0.0, 1.0, &y, &yp, &mut |r, c, _| pattern.push((r, c)));
        pattern.sort_unstable();
        pattern.dedup();
        pattern
    }

    /// Upper and lower bandwidths of the Jacobian (from its sparsity pattern).
    pub fn bandwidths(&mut self) -> (usize, usize) {
        let size = self.size();
        if !self.is_banded() {
            return (size - 1, size - 1);
        }
        let (mut upper, mut lower) = (0, 0);
        for (r, c) in self.sparsity() {
            if c > r {
                upper = upper.max(c - r);
            } else {
                lower = lower.max(r - c);
            }
        }
        (upper, lower)
    }

    /// The auxiliary states (the unsteady fluid's memory states) condensed out of the Newton
    /// system ([`crate::dynamics::condensed_solve`]); None without auxiliary states.
    pub fn memory_condensation(
        &mut self,
    ) -> Option<Result<Condensation, crate::dynamics::condensed_solve::CondensationError>> {
        let l = self.layout;
        if l.memory == 0 {
            return None;
        }
        let mut eliminate = vec![false; self.size()];
        for k in 0..=l.segments {
            for i in 0..l.memory {
                eliminate[l.memory(k, i)] = true;
            }
        }
        Some(Condensation::new(self.size(), &self.sparsity(), &eliminate))
    }

    /// A state vector from a reference-node position and segment angles: positions from the
    /// kinematics, everything else zero (a starting guess for the consistent initial conditions).
    pub fn state_from_angles(&self, origin: [f64; 2], theta: &[f64]) -> Vec<f64> {
        let l = self.layout;
        let mut y = vec![0.0; self.size()];
        y[l.x(0)] = origin[0];
        y[l.z(0)] = origin[1];
        for j in 0..l.segments {
            y[l.theta(j)] = theta[j];
        }
        self.place_nodes(&mut y);
        y
    }

    /// Sets the node positions r_1 .. r_N of `y` from its r_0 and segment angles by the
    /// kinematics r_{j+1} = r_j + h t(theta_j) (the other unknowns untouched).
    pub fn place_nodes(&self, y: &mut [f64]) {
        let l = self.layout;
        let h = self.h();
        for j in 0..l.segments {
            let theta = y[l.theta(j)];
            y[l.x(j + 1)] = y[l.x(j)] + h * theta.cos();
            y[l.z(j + 1)] = y[l.z(j)] + h * theta.sin();
        }
    }

    /// Consistent initial conditions at time t for the differential state in `y` (r_0, theta):
    /// the residual is linear in u = (differential y', algebraic y) once the positions follow
    /// the kinematics, so two Newton steps on u (banded elimination) solve it to round-off.
    /// Returns (y, y') with F(t, y, y') = 0 (None: a singular system), or the failure of a term.
    pub fn consistent_initial_conditions(
        &mut self,
        t: f64,
        y: &[f64],
    ) -> Result<Option<StateAndRates>, TermError> {
        let size = self.size();
        let diff = self.layout.differential();
        let mut y = y.to_vec();
        let mut yp = vec![0.0; size];
        let mut r = vec![0.0; size];
        // Linear in u: the second step only removes round-off.
        let (ku, kl) = self.bandwidths();
        // Band storage: entry (row, col) of column col at col w + row + ku - col.
        let w = kl + ku + 1;
        let at = |row: usize, col: usize| col * w + row + ku - col;
        let mut lu = crate::dynamics::band_solve::BandLu::default();
        for _ in 0..2 {
            self.residual(t, &y, &yp, &mut r)?;
            let mut a = vec![0.0; size * w];
            // Columns of differential unknowns: dF/dy' (the cj = 1 part minus the cj = 0 part).
            self.jacobian(t, 0.0, &y, &yp, &mut |row, col, v| {
                if !diff[col] {
                    a[at(row, col)] += v
                }
            });
            let mut with_cj = vec![0.0; size * w];
            self.jacobian(t, 1.0, &y, &yp, &mut |row, col, v| {
                if diff[col] {
                    with_cj[at(row, col)] += v
                }
            });
            let mut without_cj = vec![0.0; size * w];
            self.jacobian(t, 0.0, &y, &yp, &mut |row, col, v| {
                if diff[col] {
                    without_cj[at(row, col)] += v
                }
            });
            for i in 0..size * w {
                a[i] += with_cj[i] - without_cj[i];
            }
            let mut du = r.clone();
            if lu.factor(size, kl, ku, |i, j| a[at(i, j)]).is_err() {
                return Ok(None);
            }
            lu.solve(&mut du);
            for (c, &d) in diff.iter().enumerate() {
                if d {
                    yp[c] -= du[c];
                } else {
                    y[c] -= du[c];
                }
            }
        }
        self.residual(t, &y, &yp, &mut r)?;
        Ok(r.iter().all(|v| v.is_finite()).then_some((y, yp)))
    }

    /// Force the sheet exerts on a held frame, -(R_0 + R_N), N: the thrust (None without a frame
    /// and on a free frame, where it only balances the frame's own drag).
    pub fn frame_force(&self, y: &[f64]) -> Option<[f64; 2]> {
        let l = self.layout;
        matches!(
            self.boundary,
            Boundary::FixedFrame { .. } | Boundary::Cantilever { .. }
        )
        .then(|| [-(y[l.r0()] + y[l.rn()]), -(y[l.r0() + 1] + y[l.rn() + 1])])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dynamics::boundary::EndKind;
    use crate::dynamics::terms::unsteady_fluid::UnsteadyFluid;
    use crate::dynamics::terms::{
        Buoyancy, LongEdgeTension, MagneticTorque, NodalRftDrag, ShortEdgeTension,
    };
    use crate::physics::fluid::rft::RftDrag;
    use crate::physics::interface::Interface;
    use crate::physics::magnetic_couple::MagneticCouple;
    use crate::physics::magnetization::MagnetizationProfile;
    use crate::physics::meniscus::Meniscus;

    fn model(boundary: Boundary, floating: bool) -> RodModel {
        let n = 6;
        let l = 4.59e-3;
        let mut m = RodModel::new(n, l, 2e-10, boundary)
            .with_force(Box::new(NodalRftDrag {
                drag: RftDrag::new(3e-3, 5e-3).unwrap(),
            }))
            .with_couple(Box::new(MagneticTorque::new(
                MagneticCouple::new(6.2e-3, MagnetizationProfile::Sinusoidal { wavelength: l }),
                n,
                l,
                Box::new(|t: f64| [9e-3 * (250.0 * t).cos(), 9e-3 * (250.0 * t).sin()]),
            )));
        if floating {
            let width = 1.31e-3;
            let interface = Interface {
                rho_g_w: 1000.0 * 9.8 * width,
                gamma: 0.072,
                width,
                meniscus: Meniscus::seed_linear(),
            };
            m = m
                .with_force(Box::new(Buoyancy {
                    interface: interface.clone(),
                }))
                .with_force(Box::new(LongEdgeTension {
                    interface: interface.clone(),
                }))
                .with_force(Box::new(ShortEdgeTension { interface }));
        }
        m.kappa0[2] = 30.0;
        m
    }

    /// Analytic Jacobian against central differences of the residual, at a random-ish state.
    fn check_jacobian(mut m: RodModel) {
        let size = m.size();
        let scale: Vec<f64> = (0..size).map(|i| 1e-4 * (1.0 + (i % 5) as f64)).collect();
        let y: Vec<f64> = (0..size)
            .map(|i| scale[i] * ((i as f64 * 1.7).sin() + 0.3) + 0.2 * (i as f64 * 0.37).cos())
            .collect();
        let yp: Vec<f64> = (0..size).map(|i| (i as f64 * 0.91).cos() * 3.0).collect();
        let (t, cj) = (1.3e-3, 7.5e3);
        let mut analytic = vec![0.0; size * size];
        m.jacobian(t, cj, &y, &yp, &mut |r, c, v| analytic[r * size + c] += v);
        let mut r_plus = vec![0.0; size];
        let mut r_minus = vec![0.0; size];
        let mut max_err: f64 = 0.0;
        let mut max_entry: f64 = 0.0;
        for c in 0..size {
            let eps = 1e-7 * (1.0 + y[c].abs());
            // A perturbation of y_c also perturbs y'_c by cj * eps (the BDF relation).
            let (mut yp_, mut ym_) = (y.clone(), y.clone());
            let (mut ypp, mut ypm) = (yp.clone(), yp.clone());
            yp_[c] += eps;
            ym_[c] -= eps;
            ypp[c] += cj * eps;
            ypm[c] -= cj * eps;
            m.residual(t, &yp_, &ypp, &mut r_plus).unwrap();
            m.residual(t, &ym_, &ypm, &mut r_minus).unwrap();
            for r in 0..size {
                let fd = (r_plus[r] - r_minus[r]) / (2.0 * eps);
                let an = analytic[r * size + c];
                max_entry = max_entry.max(an.abs());
                max_err = max_err.max((fd - an).abs() / (1.0 + an.abs().max(fd.abs())));
            }
        }
        // Central differences with eps ~ 1e-7 have truncation ~ eps^2 * |F'''| and rounding
        // ~ 1e-16 |F| / eps: 1e-6 relative is far above both and far below any wrong entry.
        assert!(max_err < 1e-6, "max relative Jacobian error {max_err:e}");
        assert!(max_entry > 0.0);
    }

    #[test]
    fn jacobian_matches_finite_differences_free_floating() {
        check_jacobian(model(Boundary::Free, true));
    }

    #[test]
    fn jacobian_matches_finite_differences_submerged() {
        check_jacobian(model(Boundary::Free, false));
    }

    #[test]
    fn jacobian_matches_finite_differences_clamped_frame() {
        for ends in [EndKind::Clamped, EndKind::Pinned] {
            check_jacobian(model(
                Boundary::FixedFrame {
                    ends,
                    span: 4e-3,
                    stabilization_rate: 100.0,
                },
                false,
            ));
        }
    }

    fn free_frame(ends: EndKind) -> Boundary {
        Boundary::FreeFrame {
            ends,
            span: 4e-3,
            stabilization_rate: 100.0,
            resistance: [2e-5, 3e-5],
        }
    }

    #[test]
    fn jacobian_matches_finite_differences_free_frame() {
        for ends in [EndKind::Clamped, EndKind::Pinned] {
            check_jacobian(model(free_frame(ends), false));
        }
    }

    #[test]
    fn jacobian_matches_finite_differences_with_inertia() {
        // rho A of the Table 1 sheet (~1.8e3 kg/m^3 x 1.5 mm x 0.1 mm), on every boundary.
        let rho_a = 2.7e-4;
        check_jacobian(model(Boundary::Free, true).with_inertia(Some(rho_a)));
        check_jacobian(model(Boundary::Free, false).with_inertia(Some(rho_a)));
        for ends in [EndKind::Clamped, EndKind::Pinned] {
            let held = Boundary::FixedFrame {
                ends,
                span: 4e-3,
                stabilization_rate: 100.0,
            };
            check_jacobian(model(held, false).with_inertia(Some(rho_a)));
            check_jacobian(model(free_frame(ends), false).with_inertia(Some(rho_a)));
        }
    }

    fn unsteady(trailing: crate::dynamics::terms::unsteady_fluid::TrailingEdge) -> UnsteadyFluid {
        unsteady_with_suction(trailing, true)
    }

    fn unsteady_with_suction(
        trailing: crate::dynamics::terms::unsteady_fluid::TrailingEdge,
        leading_edge_suction: bool,
    ) -> UnsteadyFluid {
        use crate::physics::fluid::unsteady::{BladeImpedance, MemoryKernel};
        let blade = BladeImpedance {
            fluid_density: 1000.0,
            viscosity: 1e-3,
            width: 1.31e-3,
            immersion: 1.0,
        };
        let (lo, hi) = (25.0, 2500.0);
        UnsteadyFluid {
            normal: MemoryKernel::normal(&blade, 3e-3, lo, hi).unwrap(),
            tangential: MemoryKernel::tangential(&blade, 2e-3, lo, hi).unwrap(),
            trailing,
            leading_edge_suction,
            steady_drag: None,
            thinning_wavenumber: None,
        }
    }

    /// The unsteady fluid with the boundary-layer steady drag, its density chosen so that at the
    /// test states' tangential speeds (about 0.1 m/s, Re_L ~ 400) the two laws are about equal
    /// (f_BL / f_S ~ 1, where the blend is most curved).
    fn unsteady_with_boundary_layer() -> UnsteadyFluid {
        use crate::physics::fluid::plate_friction::PlateFriction;
        let mut f = unsteady(crate::dynamics::terms::unsteady_fluid::TrailingEdge::End);
        f.steady_drag = Some(PlateFriction::new(
            f.tangential.drag,
            150.0,
            1e-6,
            4e-3,
            1.31e-3,
            2.0,
        ));
        f
    }

    #[test]
    fn jacobian_matches_finite_differences_with_unsteady_fluid() {
        use crate::dynamics::terms::unsteady_fluid::TrailingEdge;
        let rho_a = 2.7e-4;
        for trailing in [TrailingEdge::End, TrailingEdge::Start] {
            for suction in [true, false] {
                check_jacobian(
                    model(Boundary::Free, false)
                        .with_inertia(Some(rho_a))
                        .with_auxiliary_term(Box::new(unsteady_with_suction(trailing, suction))),
                );
            }
        }
        check_jacobian(
            model(
                Boundary::Cantilever {
                    stabilization_rate: 100.0,
                },
                false,
            )
            .with_inertia(Some(rho_a))
            .with_auxiliary_term(Box::new(unsteady(TrailingEdge::End))),
        );
        check_jacobian(
            model(Boundary::Free, false)
                .with_inertia(Some(rho_a))
                .with_auxiliary_term(Box::new(unsteady_with_boundary_layer())),
        );
        // The wave-thinned drag f(u, w): its w-dependence enters the velocity and angle columns.
        let mut thinned = unsteady_with_boundary_layer();
        thinned.thinning_wavenumber = Some(2000.0);
        check_jacobian(
            model(Boundary::Free, false)
                .with_inertia(Some(rho_a))
                .with_auxiliary_term(Box::new(thinned)),
        );
    }

    /// A term with auxiliary states that is no fluid: a drag relaxing to -c v_z at rate lambda,
    /// p_k' = -lambda (p_k + c v_z,k), F_z,k = h_k p_k, and an added mass m_a on a_z (two
    /// states per node, the second idle at p' = -lambda p). The rod hosts it through the
    /// contract alone.
    struct RelaxingDrag;

    impl RelaxingDrag {
        const RATE: f64 = 300.0;
        const DRAG: f64 = 4e-3;
        const ADDED_MASS: f64 = 1e-4;
    }

    impl NodalForce for RelaxingDrag {
        fn name(&self) -> &'static str {
            "relaxing_drag"
        }
        fn kind(&self) -> crate::dynamics::contract::LoadKind {
            crate::dynamics::contract::LoadKind::Fluid
        }
        fn add_forces(&self, _t: f64, rod: &RodState, _fx: &mut [f64], fz: &mut [f64]) {
            for k in 0..rod.z.len() {
                fz[k] += rod.weight[k] * (rod.auxiliary_of(k)[0] - Self::ADDED_MASS * rod.az[k]);
            }
        }
        fn add_jacobian(&self, _t: f64, rod: &RodState, jac: &mut dyn ForceJacobian) {
            for k in 0..rod.z.len() {
                jac.add(k, 1, Var::Auxiliary(k, 0), rod.weight[k]);
                jac.add(k, 1, Var::Az(k), -rod.weight[k] * Self::ADDED_MASS);
            }
        }
    }

    impl AuxiliaryStates for RelaxingDrag {
        fn states_per_node(&self) -> usize {
            2
        }
        fn rates(&self, _t: f64, rod: &RodState, rates: &mut [f64]) {
            for k in 0..rod.z.len() {
                let p = rod.auxiliary_of(k);
                rates[2 * k] = -Self::RATE * (p[0] + Self::DRAG * rod.vz[k]);
                rates[2 * k + 1] = -Self::RATE * p[1];
            }
        }
        fn add_rate_jacobian(&self, _t: f64, rod: &RodState, jac: &mut dyn RateJacobian) {
            for k in 0..rod.z.len() {
                jac.add(k, 0, Var::Auxiliary(k, 0), -Self::RATE);
                jac.add(k, 0, Var::Vz(k), -Self::RATE * Self::DRAG);
                jac.add(k, 1, Var::Auxiliary(k, 1), -Self::RATE);
            }
        }
        fn periodic_states(
            &self,
            _motion: &[RodState],
            _dt: f64,
            _shift: [f64; 2],
            _last: usize,
            _set: &mut dyn FnMut(usize, usize, usize, f64),
        ) {
        }
        fn load_parts(
            &self,
            _t: f64,
            _rod: &RodState,
        ) -> Vec<(crate::analysis::thrust_budget::BudgetPart, [f64; 2])> {
            Vec::new()
        }
    }

    #[test]
    fn a_term_with_auxiliary_states_is_hosted_through_the_contract() {
        let mut m = model(Boundary::Free, true)
            .with_inertia(Some(2.7e-4))
            .with_auxiliary_term(Box::new(RelaxingDrag));
        // The residual's state rows are p' - g: at p = 0, v_z,k = 1 and p' = 0, the row of node
        // k's first state is lambda c (g = -lambda c), the second's 0.
        let size = m.size();
        let mut y = vec![0.0; size];
        for k in 0..=m.segments() {
            y[m.layout.vz(k)] = 1.0;
        }
        let mut r = vec![0.0; size];
        m.residual(0.0, &y, &vec![0.0; size], &mut r).unwrap();
        let expected = RelaxingDrag::RATE * RelaxingDrag::DRAG;
        for k in 0..=m.segments() {
            assert!((r[m.layout.memory(k, 0)] - expected).abs() < 1e-12 * expected);
            assert_eq!(r[m.layout.memory(k, 1)], 0.0);
        }
        // Its derivatives (the cj diagonal the rod adds, -dg/d var, the added mass on a_z)
        // against finite differences, and its states condensed out like the fluid's.
        assert!(matches!(m.memory_condensation(), Some(Ok(_))));
        check_jacobian(m);
    }

    /// Every equation row is written exactly once by the residual: a row left out would keep
    /// the sentinel, a row written twice is caught by the slot map of the layout test.
    #[test]
    fn residual_writes_every_row() {
        for inertia in [None, Some(2.7e-4)] {
            for b in [
                Boundary::Free,
                Boundary::Cantilever {
                    stabilization_rate: 100.0,
                },
                free_frame(EndKind::Clamped),
                Boundary::FixedFrame {
                    ends: EndKind::Pinned,
                    span: 4e-3,
                    stabilization_rate: 100.0,
                },
            ] {
                let mut m = model(b, true).with_inertia(inertia);
                if inertia.is_some() {
                    m = m.with_auxiliary_term(Box::new(unsteady(
                        crate::dynamics::terms::unsteady_fluid::TrailingEdge::Start,
                    )));
                }
                let size = m.size();
                let y = vec![0.01; size];
                let yp = vec![0.02; size];
                let mut r = vec![f64::NAN; size];
                m.residual(0.0, &y, &yp, &mut r).unwrap();
                assert!(r.iter().all(|v| v.is_finite()), "{b:?} {inertia:?}: {r:?}");
            }
        }
    }

    /// The periodic memory states are affine in the drift shift: the section velocities are
    /// the motion's plus the shift's components along the moving tangent and normal, and the
    /// periodic response is linear in them, so the states at a shift d e are those at 0 plus d
    /// times the response to e (what the periodic-memory balance uses instead of recomputing
    /// them per trial). Over a period of a bending, turning, heaving rod, to round-off.
    #[test]
    fn periodic_memory_states_are_affine_in_the_shift() {
        use crate::dynamics::terms::unsteady_fluid::TrailingEdge;
        let m = model(Boundary::Free, true)
            .with_inertia(Some(2.7e-4))
            .with_auxiliary_term(Box::new(unsteady(TrailingEdge::End)));
        let (l, size, samples) = (m.layout, m.size(), 41);
        let dt = 2.5e-2 / (samples - 1) as f64;
        let motion_state = |i: usize| -> (Vec<f64>, Vec<f64>) {
            let phase = 2.0 * std::f64::consts::PI * i as f64 / (samples - 1) as f64;
            let mut y = vec![0.0; size];
            for j in 0..l.segments {
                y[l.theta(j)] = 0.6 * (phase - 0.8 * j as f64).sin();
                y[l.omega(j)] = 150.0 * (phase - 0.8 * j as f64).cos();
            }
            for k in 0..=l.segments {
                y[l.vx(k)] = -0.01 + 0.004 * (phase + 0.3 * k as f64).cos();
                y[l.vz(k)] = 0.006 * (phase - 0.5 * k as f64).sin();
            }
            (y, vec![0.0; size])
        };
        let states: Vec<_> = (0..samples).map(motion_state).collect();
        let motion: Vec<RodState> = states.iter().map(|(y, yp)| m.unpacked(y, yp)).collect();
        let memory = |shift: [f64; 2]| -> Vec<Vec<f64>> {
            let mut ys: Vec<Vec<f64>> = states.iter().map(|s| s.0.clone()).collect();
            assert!(m.set_periodic_auxiliary_states(&motion, dt, shift, &mut ys));
            ys
        };
        let e = [0.8, -0.6];
        let (scale, delta) = (0.01, -0.037);
        let (base, unit) = (memory([0.0, 0.0]), memory([scale * e[0], scale * e[1]]));
        let direct = memory([delta * e[0], delta * e[1]]);
        let indices: Vec<usize> = (0..=l.segments)
            .flat_map(|k| (0..l.memory).map(move |i| l.memory(k, i)))
            .collect();
        let largest = direct
            .iter()
            .flat_map(|y| indices.iter().map(|&j| y[j].abs()))
            .fold(0.0, f64::max);
        assert!(largest > 0.0);
        for s in 0..samples {
            for &j in &indices {
                let affine = base[s][j] + delta / scale * (unit[s][j] - base[s][j]);
                // Round-off of sums over a period's steps, relative to the largest state.
                assert!(
                    (affine - direct[s][j]).abs() <= 1e-10 * largest,
                    "sample {s}, unknown {j}: {affine} against {}",
                    direct[s][j]
                );
            }
        }
    }

    /// The Newton solve with the memory states condensed out against the full band LU, on the
    /// rod's Jacobian at a random state (cj of a BDF2 step of 1e-5 s).
    #[test]
    fn condensed_newton_solve_is_the_full_one() {
        use crate::dynamics::band_solve::BandLu;
        use crate::dynamics::condensed_solve::CondensedBandLu;
        use crate::dynamics::terms::unsteady_fluid::TrailingEdge;
        for boundary in [
            Boundary::Free,
            Boundary::Cantilever {
                stabilization_rate: 100.0,
            },
        ] {
            let mut m = model(boundary, true)
                .with_inertia(Some(2.7e-4))
                .with_auxiliary_term(Box::new(unsteady(TrailingEdge::End)));
            let size = m.size();
            let y: Vec<f64> = (0..size)
                .map(|i| 1e-3 * ((i as f64 * 1.7).sin() + 0.3) + 0.2 * (i as f64 * 0.37).cos())
                .collect();
            let yp: Vec<f64> = (0..size).map(|i| (i as f64 * 0.91).cos() * 3.0).collect();
            let cj = 1.5e5;
            let mut a = vec![0.0; size * size];
            m.jacobian(2e-3, cj, &y, &yp, &mut |r, c, v| a[r * size + c] += v);
            let (ku, kl) = m.bandwidths();
            let structure = m.memory_condensation().unwrap().unwrap();
            let (rkl, rku) = structure.reduced_bandwidths();
            // The memory states leave the band (over 35 either side with them): the reduced
            // band is 13 below and 18 above, against 11 and 10 of the rod with body inertia
            // alone (the reactive flux couples node k's force balance to its neighbours'
            // velocities and angles, two blocks up).
            let (body_ku, body_kl) = model(boundary, true)
                .with_inertia(Some(2.7e-4))
                .bandwidths();
            assert!(
                (rkl, rku) == (body_kl + 2, body_ku + 8) && kl.min(ku) > 35,
                "reduced {rkl} {rku}, full {kl} {ku}, body {body_kl} {body_ku}"
            );
            let mut full = BandLu::default();
            full.factor(size, kl, ku, |i, j| a[i * size + j]).unwrap();
            // The band path (a rod of 6 segments would pick the dense one by its size).
            let mut condensed = CondensedBandLu::<f64>::with_reduced_storage(structure, false);
            condensed.factor(|i, j| a[i * size + j]).unwrap();
            let b: Vec<f64> = (0..size).map(|i| (0.37 * i as f64).sin() + 0.1).collect();
            let (mut x_full, mut x_condensed) = (b.clone(), b);
            full.solve(&mut x_full);
            condensed.solve(&mut x_condensed);
            assert_same_solution(
                &as_complex(&x_condensed),
                &as_complex(&x_full),
                &format!("{boundary:?}"),
            );
        }
    }

    fn as_complex(v: &[f64]) -> Vec<nalgebra::Complex<f64>> {
        v.iter().map(|&r| nalgebra::Complex::new(r, 0.0)).collect()
    }

    /// Same solution up to round-off times the matrix's condition: per unknown against the
    /// largest entry of its kind (the unknowns differ in scale by many decades).
    fn assert_same_solution(
        x: &[nalgebra::Complex<f64>],
        reference: &[nalgebra::Complex<f64>],
        what: &str,
    ) {
        let scale = reference.iter().fold(0.0f64, |s, v| s.max(v.norm()));
        for i in 0..x.len() {
            let err = (x[i] - reference[i]).norm();
            assert!(
                err <= 1e-10 * reference[i].norm().max(1e-6 * scale),
                "{what}: unknown {i}: {} vs {}",
                x[i],
                reference[i]
            );
        }
    }

    /// A free frame couples the rod's two ends, so IDA and Radau factorize its matrix dense: with
    /// the memory states condensed out of it, the reduced matrix is factorized dense by faer
    /// (IDA's dense interface, entries by columns) and the solve is the whole matrix's, for
    /// IDA's real iteration matrix and Radau's complex stage system.
    #[test]
    fn condensed_dense_solve_is_the_full_one_on_a_free_frame() {
        use crate::dynamics::condensed_solve::CondensedBandLu;
        use crate::dynamics::dense_lu::DenseLu;
        use crate::dynamics::terms::unsteady_fluid::TrailingEdge;
        use nalgebra::Complex;
        use solver_ffi::RustLinearSolver;
        let mut m = model(free_frame(EndKind::Clamped), false)
            .with_inertia(Some(2.7e-4))
            .with_auxiliary_term(Box::new(unsteady(TrailingEdge::End)));
        let size = m.size();
        let y: Vec<f64> = (0..size)
            .map(|i| 1e-3 * ((i as f64 * 1.7).sin() + 0.3) + 0.2 * (i as f64 * 0.37).cos())
            .collect();
        let yp: Vec<f64> = (0..size).map(|i| (i as f64 * 0.91).cos() * 3.0).collect();
        // J_y (cj = 0) and J_y' (the cj = 1 Jacobian less J_y), by columns as SUNDIALS' dense.
        let mut jy = vec![0.0; size * size];
        let mut jyp = vec![0.0; size * size];
        m.jacobian(2e-3, 0.0, &y, &yp, &mut |r, c, v| jy[r + c * size] += v);
        m.jacobian(2e-3, 1.0, &y, &yp, &mut |r, c, v| jyp[r + c * size] += v);
        jyp.iter_mut().zip(&jy).for_each(|(p, q)| *p -= q);
        let structure = m.memory_condensation().unwrap().unwrap();
        let (kl, ku) = structure.reduced_bandwidths();
        assert!(
            structure.reduced_is_dense(),
            "reduced {kl} {ku} of {}",
            structure.reduced_size()
        );
        let b: Vec<f64> = (0..size).map(|i| (0.37 * i as f64).sin() + 0.1).collect();
        // IDA: J_y + cj J_y' at cj of a BDF2 step of 1e-5 s.
        let cj = 1.5e5;
        let a: Vec<f64> = jy.iter().zip(&jyp).map(|(q, p)| q + cj * p).collect();
        let mut whole = DenseLu::<f64>::default();
        whole.factor(size, &a).unwrap();
        let mut condensed = CondensedBandLu::<f64>::new(structure.clone());
        condensed.setup(size, &a).unwrap();
        let (mut x_whole, mut x) = (b.clone(), b.clone());
        assert!(whole.solve(&mut x_whole));
        RustLinearSolver::solve(&mut condensed, &mut x).unwrap();
        assert_same_solution(&as_complex(&x), &as_complex(&x_whole), "real");
        // Radau: ((alpha + i beta)/h) J_y' + J_y at h = 1e-4 s.
        let shift = Complex::new(2.681_082_873_627_752, 3.050_430_199_247_411) / 1e-4;
        let e2: Vec<Complex<f64>> = jy.iter().zip(&jyp).map(|(&q, &p)| shift * p + q).collect();
        let mut whole = DenseLu::<Complex<f64>>::default();
        whole.factor(size, &e2).unwrap();
        let mut condensed = CondensedBandLu::<Complex<f64>>::new(structure);
        condensed.factor(|i, j| e2[i + j * size]).unwrap();
        let (mut x_whole, mut x) = (as_complex(&b), as_complex(&b));
        assert!(whole.solve(&mut x_whole));
        condensed.solve(&mut x);
        assert_same_solution(&x, &x_whole, "complex");
    }

    /// Radau with the memory states condensed out of both stage systems against Radau
    /// factorizing the whole band: the same trajectory (a sheet with body inertia and the
    /// unsteady fluid, from rest, one field period of the 250 rad/s drive).
    #[test]
    fn condensed_radau_follows_the_uncondensed_trajectory() {
        use crate::dynamics::driver::{atol_vector, RodProblem};
        use crate::dynamics::radau::{Radau, RadauOptions};
        use crate::dynamics::terms::unsteady_fluid::TrailingEdge;
        let run = |condensed: bool| {
            let mut m = model(Boundary::Free, true)
                .with_inertia(Some(2.7e-4))
                .with_auxiliary_term(Box::new(unsteady(TrailingEdge::End)));
            let guess = m.state_from_angles([0.0, 0.0], &vec![0.0; m.layout.segments]);
            let (y0, yp0) = m
                .consistent_initial_conditions(0.0, &guess)
                .unwrap()
                .unwrap();
            let atol = atol_vector(&m, 1e-10, 0.025);
            let mut opts = RadauOptions::new(1e-6, atol.clone());
            opts.bandwidths = Some(m.bandwidths());
            opts.error_test = Some(m.layout.differential());
            opts.condensation = condensed.then(|| m.memory_condensation().unwrap().unwrap());
            let mut radau = Radau::new(RodProblem { model: m }, 0.0, &y0, &yp0, opts).unwrap();
            radau.solve_to(2.0 * std::f64::consts::PI / 250.0).unwrap();
            (radau.y().to_vec(), radau.stats().steps, atol)
        };
        let (y_full, steps_full, atol) = run(false);
        let (y_condensed, steps_condensed, _) = run(true);
        // The Newton iterates differ by round-off (condensed_newton_solve_is_the_full_one), and
        // Newton stops at a tolerance, not at round-off, so the end states differ by up to the
        // Newton tolerance. Newton's test is on the weighted RMS norm with the weights
        // 1 / (atol + rtol |y|), so that norm of the difference stays below 1 (measured 0.22);
        // a single unknown may exceed its own weight (measured: 1.7 times, a memory state near
        // its absolute tolerance), but not by the factor 10 a wrong condensation would give.
        let mut sum = 0.0;
        for (i, (a, b)) in y_condensed.iter().zip(&y_full).enumerate() {
            let ratio = (a - b).abs() / (atol[i] + 1e-6 * b.abs());
            sum += ratio * ratio;
            assert!(
                ratio <= 10.0,
                "unknown {i}: condensed {a:e}, full {b:e} ({ratio:.2} of its tolerance)"
            );
        }
        let wrms = (sum / y_full.len() as f64).sqrt();
        println!("weighted RMS difference {wrms:.3}");
        assert!(wrms <= 1.0, "weighted RMS difference {wrms}");
        assert!(
            steps_full.abs_diff(steps_condensed) <= steps_full / 50,
            "steps {steps_condensed} condensed, {steps_full} full"
        );
    }

    #[test]
    fn bandwidths_are_small_and_independent_of_n() {
        let mut a = model(Boundary::Free, true);
        let (u, lo) = a.bandwidths();
        assert!(u <= 8 && lo <= 8, "({u}, {lo})");
    }
}
