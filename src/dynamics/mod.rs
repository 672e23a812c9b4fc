//! Dynamics: a semi-discrete, geometrically exact planar Kirchhoff rod (inextensible,
//! unshearable) in Stokes flow, written as an index-1 DAE F(t, y, y') = 0 for SUNDIALS IDA.
//!
//! # Continuous model
//! Centreline r(s, t) = (x, z), arc length s in [0, L], tangent angle theta (from +x towards +z),
//! t = (cos theta, sin theta), n = (-sin theta, cos theta). Scalar moments and cross products are
//! taken in the same sense (a x b = a_x b_z - a_z b_x). With n(s) the internal force (exerted by
//! the material at s+ on the material at s-) and M(s) the bending moment:
//!
//! ```text
//!   n_s + f = 0                                (force balance, no inertia: Stokes flow)
//!   M_s + t x n + tau = 0                      (moment balance)
//!   M = EI (theta_s - kappa0)                  (Kirchhoff bending law, EI = E W T^3 / 12)
//!   r_s = t                                    (inextensible, unshearable)
//! ```
//!
//! f is the external force per length: fluid drag (resistive-force theory,
//! [`crate::physics::fluid::rft`]) and, for a floating sheet, the interface terms of seed Eqs. 3-5;
//! tau the external couple per length, the magnetic couple of seed Eq. 2,
//! tau = A M |B| sin(beta), beta = angle(B) - (theta + 2 pi s / lambda).
//!
//! # Discretization (staggered, second order in space)
//! N segments of length h = L/N; tangent angle theta_j and internal force n_j live on segment j
//! (midpoint s = (j + 1/2) h); positions r_k, velocities v_k and moments M_k on nodes s = k h:
//!
//! ```text
//!   r_{k+1} - r_k - h t(theta_k)                      = 0   k = 0..N-1   (kinematics)
//!   v_{k+1} - v_k - h theta_k' n(theta_k)             = 0   k = 0..N-1   (its time derivative)
//!   r_0' - v_0                                        = 0                  (reference node)
//!   F_k + n_k - n_{k-1} (+ R_k)                       = 0   k = 0..N       (node force balance)
//!   M_{j+1} - M_j + h t(theta_j) x n_j + h tau_j      = 0   j = 0..N-1     (segment moments)
//!   M_k = EI ((theta_k - theta_{k-1}) / h - kappa0(s_k))    interior nodes
//! ```
//!
//! with n_{-1} = n_N = 0, nodal forces F_k = h_k f(r_k, v_k, theta_bar_k) lumped on dual cells
//! (h_k = h inside, h/2 at the ends; theta_bar_k the mean of the adjacent segment angles) and
//! boundary moments M_0 = M_N = 0 (free or pinned end) or M_0 = EI((theta_0 - theta_c)/(h/2)) for
//! a clamped end (the half-cell difference to the clamp angle theta_c). Nodes are "particles",
//! segments rigid massless links: the scheme is the standard staggered one whose observed order
//! is checked in `tests/convergence/dynamics_convergence.rs`.
//!
//! Unknowns: r_k, v_k (k = 0..N), theta_j, n_j (j = 0..N-1) and the frame reactions R_0, R_N of a
//! framed sheet. The differential unknowns are r_0 and the theta_j; r_k (k >= 1), v_k, n_j and
//! R are algebraic. Given the differential state, the equations are linear in
//! (r_0', theta', v, n, R) with the matrix of the mobility problem of the rod (positive-definite
//! drag, rigid links), which is non-singular: the DAE is index 1, and the positions r_k are
//! exactly inextensible (they are functions of theta, not integrated velocities).
//!
//! # Boundaries ([`boundary`])
//! - free: no reactions; net force and torque on the sheet vanish because the sum of the node and
//!   segment equations is the total force and torque balance; rigid-body motion is part of r_0,
//!   theta.
//! - framed (frame held still, pinned or clamped at span < L): v_0 = 0 and
//!   v_N = k_b (P_N - r_N) with P_N = (span, 0) the far attachment point, a velocity-level
//!   constraint with Baumgarte rate k_b that keeps the end-position constraint (satisfied by the
//!   initial buckled state) from drifting; R_0, R_N are the frame's reactions, and the thrust the
//!   frame feels is -(R_0 + R_N).
//!
//! - free frame (`[boundary] frame = "free"`, seed Fig. 12): the frame translates with the
//!   sheet, its orientation held; its velocity is v_0 (node 0 is glued to it) and its drag that
//!   of a rigid slender body, -C v_0 with C = diag(xi_t L_f, xi_n L_f) from RFT for the frame's
//!   length L_f and radius a_f. Rows: -C v_0 - R_0 - R_N = 0 (the frame's force balance) and
//!   (v_N - v_0) + k_b (r_N - r_0 - (span, 0)) = 0. Its force balance couples both ends, so
//!   IDA uses the dense LU of faer. Check (`tests/validation/dynamics_frame.rs`): as C grows, C V tends to
//!   the held frame's thrust.
//!
//! # Rod inertia (`[solver] inertia = true`, `[sheet] density`)
//! Node masses m_k = rho A h_k lumped on the dual cells; the node force balance gains -m_k a_k.
//! Written with velocity-level kinematics only, the internal forces would be Lagrange
//! multipliers of an index-2 constraint; the acceleration level keeps the DAE index 1:
//!
//! ```text
//!   v_0' - a_0 = 0,  theta_j' - omega_j = 0                        (differential: v_0, omega_j)
//!   v_{k+1} - v_k - h omega_k n(theta_k) = 0                       (velocity kinematics)
//!   a_{k+1} - a_k - h (omega_k' n(theta_k) - omega_k^2 t(theta_k)) = 0   (its time derivative)
//!   F_k + n_k - n_{k-1} (+ R_k) - m_k a_k = 0
//! ```
//!
//! Frame rows move to the acceleration level too (a_0 + 2 k_b v_0 + k_b^2 r_0 = 0 and
//! a_N + 2 k_b v_N + k_b^2 (r_N - P_N) = 0 on a held frame; relative to node 0 on a free one).
//! The segments' rotational inertia rho I omega' (I = W T^3 / 12) is neglected against the
//! translational one: their ratio is T^2 / (12 h^2). Checks (`tests/validation/dynamics_inertia.rs`): a
//! stiff uniformly magnetized rod in a constant field rings as the damped rigid rotor
//! I theta'' + c theta' = A M B L sin(alpha - theta); a very light sheet swims as the massless.
//!
//! The model is assembled from terms ([`terms`]): each nodal force and each segment couple is a
//! [`contract::NodalForce`] / [`contract::SegmentCouple`] with its own analytic derivatives; a
//! scene includes only the terms its physics needs. Each term holds the pointwise law of
//! [`crate::physics`] (the same one the statics uses) and adds only the discretization; the
//! bending law M = EI (theta_s - kappa0) is [`crate::physics::elasticity::BendingLaw`].
pub mod band_solve;
pub mod boundary;
pub mod condensed_solve;
pub mod contract;
pub mod dense_lu;
pub mod driver;
pub mod layout;
pub mod load_totals;
pub mod nonlocal_drag;
pub mod radau;
pub mod rod;
pub mod setup;
pub mod terms;
pub mod time_scales;
pub mod warm_start;

pub use boundary::{Boundary, EndKind};
pub use contract::RodState;
pub use rod::RodModel;
