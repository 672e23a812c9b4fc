//! The contract between the rod DAE ([`crate::dynamics::rod::RodModel`]) and its physics terms
//! ([`crate::dynamics::terms`]): the state a term sees ([`RodState`]), what it returns (forces
//! lumped on nodes, couples on segments) and how it reports its derivatives ([`ForceJacobian`],
//! [`Var`]) and its failures ([`TermError`]). The rod and the terms both depend on this module,
//! never on each other.
//!
//! A new kind of term plugs in by implementing [`NodalForce`] (a force per node that may depend
//! on any unknown listed in [`Var`]) or [`SegmentCouple`] (a couple per segment of t and its
//! angle); a term with its own state updates it in [`NodalForce::refresh`]. A nodal force with
//! auxiliary states of its own, carried as unknowns of the DAE (a fluid's memory), implements
//! [`AuxiliaryStates`] too: the rod then gives every node S more unknowns and rows, writes their
//! rate equations p' = g and condenses them out of the Newton system, without knowing what they
//! are. Such a force may depend on the node accelerations ([`Var::Ax`], [`Var::Az`]: an added
//! mass) and on its states ([`Var::Auxiliary`]).
use crate::analysis::thrust_budget::BudgetPart;
use crate::staggered;

/// The rod's unknowns unpacked from y, y' (what the terms see).
#[derive(Debug, Clone)]
pub struct RodState {
    /// Segment length h, m.
    pub h: f64,
    /// Node positions and velocities (N + 1).
    pub x: Vec<f64>,
    pub z: Vec<f64>,
    pub vx: Vec<f64>,
    pub vz: Vec<f64>,
    /// Segment tangent angles (N), their rates, and internal forces.
    pub theta: Vec<f64>,
    pub theta_dot: Vec<f64>,
    pub nx: Vec<f64>,
    pub nz: Vec<f64>,
    /// Unit tangent (cos theta_j, sin theta_j) of each segment.
    pub tangent: Vec<[f64; 2]>,
    /// Tangent angle at the nodes ([`staggered::node_angle`]).
    pub theta_node: Vec<f64>,
    /// Unit tangent at the nodes ([`staggered::node_tangent`]).
    pub node_tangent: Vec<[f64; 2]>,
    /// Dual-cell length of each node: h inside, h/2 at the ends ([`staggered::dual_cell_lengths`]).
    pub weight: Vec<f64>,
    /// Node accelerations (N + 1): unknowns with rod inertia, zero without.
    pub ax: Vec<f64>,
    pub az: Vec<f64>,
    /// Auxiliary states per node ([`AuxiliaryStates`]; 0 without such a term).
    pub auxiliary_per_node: usize,
    /// The auxiliary states, node by node: state i of node k at `k * auxiliary_per_node + i`.
    pub auxiliary: Vec<f64>,
}

impl RodState {
    pub fn new(segments: usize, h: f64) -> RodState {
        let n = segments;
        RodState {
            h,
            x: vec![0.0; n + 1],
            z: vec![0.0; n + 1],
            vx: vec![0.0; n + 1],
            vz: vec![0.0; n + 1],
            theta: vec![0.0; n],
            theta_dot: vec![0.0; n],
            nx: vec![0.0; n],
            nz: vec![0.0; n],
            tangent: vec![[1.0, 0.0]; n],
            theta_node: vec![0.0; n + 1],
            node_tangent: vec![[1.0, 0.0]; n + 1],
            weight: staggered::dual_cell_lengths(n, h),
            ax: vec![0.0; n + 1],
            az: vec![0.0; n + 1],
            auxiliary_per_node: 0,
            auxiliary: Vec::new(),
        }
    }

    /// Node k's auxiliary states ([`Self::auxiliary`]).
    pub fn auxiliary_of(&self, k: usize) -> &[f64] {
        let s = self.auxiliary_per_node;
        &self.auxiliary[k * s..(k + 1) * s]
    }

    /// Node k's acceleration.
    pub fn acceleration(&self, k: usize) -> [f64; 2] {
        [self.ax[k], self.az[k]]
    }

    pub fn segments(&self) -> usize {
        self.theta.len()
    }

    /// Recomputes what follows from `theta`: the segment tangents, the node angles and the node
    /// tangents (one sine and cosine per segment for all of them).
    pub fn update_geometry(&mut self) {
        for (t, th) in self.tangent.iter_mut().zip(&self.theta) {
            let (sn, cs) = th.sin_cos();
            *t = [cs, sn];
        }
        for k in 0..=self.segments() {
            self.theta_node[k] = staggered::node_angle(&self.theta, k);
            self.node_tangent[k] = staggered::node_tangent(&self.theta, &self.tangent, k);
        }
    }

    /// `theta_node[k] = sum of c * theta[j]` over the returned `(j, c)`.
    pub fn node_angle_weights(&self, k: usize) -> [Option<(usize, f64)>; 2] {
        staggered::node_angle_weights(self.segments(), k)
    }
}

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
    /// The acceleration of node k (an unknown with rod inertia only).
    Ax(usize),
    Az(usize),
    /// Auxiliary state i of node k ([`AuxiliaryStates`]).
    Auxiliary(usize, usize),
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

/// What a nodal force is, for the thrust budget.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadKind {
    /// A fluid's load (resistive-force drag, a nonlocal fluid model).
    Fluid,
    /// The water surface's load on a floating sheet (buoyancy, surface tension).
    Interface,
}

/// A force lumped on the nodes (N/node), function of positions, velocities and angles (and, for
/// nonlocal fluid models, of the rates theta').
pub trait NodalForce: Send {
    fn name(&self) -> &'static str;
    /// Which part of the thrust budget this force belongs to.
    fn kind(&self) -> LoadKind;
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

/// Receives d g_{node, state} / d var, g the rate of an auxiliary state ([`AuxiliaryStates`]).
pub trait RateJacobian {
    fn add(&mut self, node: usize, state: usize, var: Var, value: f64);
}

/// A nodal force with S auxiliary states per node p_{k,i} of its own, each an unknown of the DAE
/// obeying the rate equation p_{k,i}' = g_{k,i}(t, rod) (a fluid's memory states: the unsteady
/// fluid, [`crate::dynamics::terms::unsteady_fluid`]). The rod writes the rows p' - g and their
/// derivatives (cj on the diagonal, -dg/d var), puts the states in [`RodState::auxiliary`] and
/// condenses them out of the Newton system ([`crate::dynamics::condensed_solve`]): that needs
/// each g_{k,i} to depend on no auxiliary state but p_{k,i} itself (a diagonal block; the
/// condensation refuses anything else), and each state to enter the forces of nearby nodes only.
pub trait AuxiliaryStates: NodalForce {
    /// S, the auxiliary states per node.
    fn states_per_node(&self) -> usize;
    /// Writes g_{k,i} into `rates[k * S + i]`.
    fn rates(&self, t: f64, rod: &RodState, rates: &mut [f64]);
    /// Adds the derivatives of the rates g.
    fn add_rate_jacobian(&self, t: f64, rod: &RodState, jac: &mut dyn RateJacobian);
    /// The states of the periodic response to one period of motion: `motion[m]` is the rod at
    /// the m-th of equally spaced times `dt` apart, from the period's start to its end, with the
    /// rigid translation `shift` (m/s) added to every node's velocity. Calls `set(m, k, i, p)`
    /// for each of the last `last` samples (m counted from the first of them).
    fn periodic_states(
        &self,
        motion: &[RodState],
        dt: f64,
        shift: [f64; 2],
        last: usize,
        set: &mut dyn FnMut(usize, usize, usize, f64),
    );
    /// The force summed over the nodes and split into parts of the thrust budget (the parts add
    /// up to the sum of [`NodalForce::add_forces`]).
    fn load_parts(&self, t: f64, rod: &RodState) -> Vec<(BudgetPart, [f64; 2])>;
}

/// A couple per unit length on segment j that depends on t and theta_j only (read from
/// `rod.theta` or its tangent `rod.tangent`).
pub trait SegmentCouple: Send {
    fn name(&self) -> &'static str;
    /// Adds tau_j (N m / m) to `tau`.
    fn add_couples(&self, t: f64, rod: &RodState, tau: &mut [f64]);
    /// Adds d tau_j / d theta_j to `dtau`.
    fn add_derivatives(&self, t: f64, rod: &RodState, dtau: &mut [f64]);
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
