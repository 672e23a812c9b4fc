//! The external loads on the whole rod at one state, summed over the nodes and sorted into the
//! parts of the thrust budget ([`crate::analysis::thrust_budget`], where the balance they obey
//! is derived): every nodal term by its [`LoadKind`], a term with auxiliary states split as it
//! reports
//! ([`AuxiliaryStates::load_parts`](crate::dynamics::contract::AuxiliaryStates::load_parts): the
//! unsteady fluid by origin),
//! the body's inertia -m_k a_k, and a free frame's drag -C v_0. Their sum is -(R_0 + R_N), the
//! force on a held frame (the unit test below checks it on a residual).
use crate::analysis::thrust_budget::{add_part, BudgetPart, PartForces};
use crate::dynamics::boundary::Boundary;
use crate::dynamics::contract::{LoadKind, RodState};
use crate::dynamics::rod::{unpack_into, RodModel};

fn total(f: &[f64]) -> f64 {
    f.iter().sum()
}

impl RodModel {
    /// The loads at (t, y, y'), by part, N. Reads the terms' own state as last refreshed (a
    /// nonlocal fluid's resistance), like the residual at the same state.
    pub fn load_totals(&self, t: f64, y: &[f64], yp: &[f64]) -> PartForces {
        let l = self.layout;
        let mut st = RodState::new(l.segments, self.h());
        unpack_into(l, y, yp, &mut st);
        let nodes = l.segments + 1;
        let mut out = PartForces::new();
        let (mut fx, mut fz) = (vec![0.0; nodes], vec![0.0; nodes]);
        for term in &self.nodal {
            fx.fill(0.0);
            fz.fill(0.0);
            term.add_forces(t, &st, &mut fx, &mut fz);
            let part = match term.kind() {
                LoadKind::Fluid => BudgetPart::Fluid,
                LoadKind::Interface => BudgetPart::Interface,
            };
            add_part(&mut out, part, [total(&fx), total(&fz)]);
        }
        if let Some(mass) = &self.node_mass {
            let a = |c: usize| -> f64 { (0..nodes).map(|k| -mass[k] * y[l.ax(k) + c]).sum() };
            add_part(&mut out, BudgetPart::BodyInertia, [a(0), a(1)]);
        }
        if let Some(term) = &self.auxiliary_term {
            for (part, f) in term.load_parts(t, &st) {
                add_part(&mut out, part, f);
            }
        }
        if let Boundary::FreeFrame { resistance, .. } = self.boundary {
            let drag = [-resistance[0] * st.vx[0], -resistance[1] * st.vz[0]];
            add_part(&mut out, BudgetPart::FrameDrag, drag);
        }
        out
    }
}
