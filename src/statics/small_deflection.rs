//! Small-deflection (Euler-Bernoulli) statics of the sheet: the seed's shape model
//! (Eqs. 2-14 with 16), in its integral form, for floating, submerged and framed sheets.
//!
//! **Equations.** The sheet is the graph z = w(s), s in [0, L] (|w'| << 1, arc length = x).
//! The bending moment M_b = EI w'' (Eq. 14, kappa = Q / EI) equals, by the balance of the piece
//! [0, s], minus the moment about r(s) of every load on [0, s]. With the loads of the model:
//!
//!   Q(s) = - int_0^s m ds'                                  (Eq. 8, magnetic couple)
//!          + int_0^s (s - s') f(s') ds'                     (Eqs. 9, 11: buoyancy and long-edge
//!                                                            tension, f = -rho g W w + 2 gamma
//!                                                            sin theta_t(w), see interface.rs)
//!          + F_0z s                                         (Eq. 12, short edge at s = 0,
//!                                                            F_0z = gamma W sin theta_t(w(0)))
//!          + T_h (w(s) - w(0))                              (Eq. 13, its horizontal pull
//!                                                            T_h = gamma W cos theta_t(w(0)))
//!          + R_0 s + C                                      (frame reactions, if any)
//!
//! with the magnetic couple m = A M |B| sin(beta), beta = angle(B) - (w' + b0 + 2 pi s/lambda)
//! following the deformed slope (Eq. 2; b0 a rigid rotation of the sheet, see below). The
//! seed prints these terms as magnitudes; the signs above come from the balance of moments
//! (counter-clockwise positive, z up) and make every interface force restoring (interface.rs
//! tests; a pushed-down sheet is lifted; the horizontal edge pull is a tension: differentiating
//! twice, EI w'''' - T_h w'' + K w = ..., the stiffening sign).
//!
//! **Closure.** Q(0) = 0 holds by construction. The remaining conditions:
//! - floating (free, on water): zero net vertical force F_0z + int f + F_Lz = 0 and zero net
//!   torque Q(L) = 0 (Algorithm 1 lines 16-19: "rotate and/or vertically shift the swimmer");
//!   these fix the rigid modes a + b s. The net horizontal force gamma W (cos theta_t(w(L)) -
//!   cos theta_t(w(0))) is second order in w and is neglected, as in the seed.
//! - submerged (free, no interface): Q(L) = - int m = 0 only. The translation is a gauge,
//!   int w = 0, and w is measured from the sheet's mean line, int w (s - L/2) = 0. The sheet's
//!   rigid rotation b0 (exact, not small) is selected by the torque balance
//!   int A M |B| sin(beta) ds = 0 ([`crate::scene::Orientation::TorqueBalance`]): for lambda = L
//!   the flat sheet carries no net moment, so the torque and its dependence on b0 come from the
//!   deformation (second order in B); Newton starts from the previous direction's rotation (0
//!   for the first) and the root is checked to be stable (d torque / d b0 < 0). With
//!   [`crate::scene::Orientation::Held`] b0 = 0 ("perfect alignment", seed 3.2.1) and a uniform
//!   holding couple mu per length takes the net torque (reported).
//! - submerged, [`crate::scene::Orientation::StartTangent`]: the seed's Algorithm 1 taken
//!   literally. Its lines 14-15 integrate the relaxed curvature from the s = 0 end with the
//!   deflection and slope there zero, w(0) = w'(0) = 0, and no rotation follows for a sheet "in
//!   perfect alignment" with the field: the rigid tilt the integration leaves is kept (b0 = 0,
//!   the field keeps its direction relative to the s = 0 tangent). The net torque is taken by the
//!   uniform holding couple mu as for `Held` (Q(L) = 0). The gauge is w(0) = w'(0) = 0 instead
//!   of int w = int w (s - L/2) = 0, and as the couple follows the slope w' (b0 = 0) the field
//!   is aligned with the s = 0 tangent instead of the mean line: the shape differs from the held
//!   one by a rigid tilt a + b s plus the (small) change of the couple with that tilt. The tilt
//!   projects onto the TWC fit (b s has a sin(2 pi s / L) component), which is why this reading
//!   gives a larger R_nor than the held mean-line gauge.
//! - pinned frame at span L: w(0) = w(L) = 0, Q(L) = 0 (unknown reaction R_0);
//! - clamped frame at span L: w(0) = w(L) = 0, w'(0) = w'(L) = 0 (unknown R_0 and C).
//!
//! **Discretization** ([`super::mesh`]): cumulative integrals by the four-point rule, slopes
//! by five-point differences, and Numerov's form of w'' = Q / EI at the interior nodes: the
//! discrete equations are O(h^4) accurate. Both solvers solve exactly these equations:
//! [`SmallDeflection::solve_newton`] (analytic dense Jacobian, faer LU, damped) and
//! [`SmallDeflection::solve_seed_relaxation`] (the seed's Algorithm 1).
use super::dense;
use super::line_search::{damped_step, max_norm, DampedStep};
use super::mesh::Mesh;
use super::StaticsError;
use crate::physics::elasticity::BendingLaw;
use crate::physics::interface::{Edge, Interface};
use crate::physics::magnetic_couple::MagneticCouple;
use crate::scene::Orientation;

/// How the sheet is held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Support {
    /// Free sheet; on water the interface fixes the rigid modes, otherwise `orientation` does.
    Free(Orientation),
    Pinned,
    Clamped,
}

/// The discrete small-deflection problem for one field.
#[derive(Debug, Clone)]
pub struct SmallDeflection {
    pub mesh: Mesh,
    /// EI, N m^2.
    pub ei: f64,
    pub couple: MagneticCouple,
    /// [Bx, Bz], T.
    pub b: [f64; 2],
    pub interface: Option<Interface>,
    pub support: Support,
}

/// A converged small-deflection shape.
#[derive(Debug, Clone)]
pub struct SmallSolution {
    /// Deflection at the nodes, m.
    pub w: Vec<f64>,
    /// Rigid rotation b0 of the sheet (submerged, torque balance), rad.
    pub rotation: f64,
    /// Extra unknowns: reactions or holding couple, as named by `extras_names`.
    pub extras: Vec<f64>,
    pub iterations: usize,
    /// Largest scaled residual at the end, 1/m.
    pub residual: f64,
    /// Seed Algorithm 1 step size N used (relaxation only).
    pub step_size: Option<f64>,
}

/// Loads and moment of a state (internal).
struct Loads {
    theta: Vec<f64>,
    m: Vec<f64>,
    dm: Vec<f64>,
    f: Vec<f64>,
    df: Vec<f64>,
    f0: [f64; 2],
    df0: [f64; 2],
    fl: [f64; 2],
    dfl: [f64; 2],
    q: Vec<f64>,
}

impl SmallDeflection {
    fn n(&self) -> usize {
        self.mesh.elements()
    }

    /// Names of the extra unknowns after the n + 1 deflections.
    pub fn extras_names(&self) -> Vec<&'static str> {
        match (self.support, self.interface.is_some()) {
            (Support::Free(_), true) => vec![],
            (Support::Free(Orientation::TorqueBalance), false) => vec!["rotation_rad"],
            (Support::Free(Orientation::Held), false) => vec!["holding_couple_n"],
            (Support::Free(Orientation::StartTangent), false) => vec!["holding_couple_n"],
            (Support::Pinned, _) => vec!["reaction_n"],
            (Support::Clamped, _) => vec!["reaction_n", "reaction_moment_nm"],
        }
    }

    fn size(&self) -> usize {
        self.n() + 1 + self.extras_names().len()
    }

    /// (rotation b0, uniform couple mu, R_0, C) from the unknown vector.
    fn unpack(&self, u: &[f64]) -> (f64, f64, f64, f64) {
        let e = &u[self.n() + 1..];
        match (self.support, self.interface.is_some()) {
            (Support::Free(_), true) => (0.0, 0.0, 0.0, 0.0),
            (Support::Free(Orientation::TorqueBalance), false) => (e[0], 0.0, 0.0, 0.0),
            (Support::Free(Orientation::Held), false) => (0.0, e[0], 0.0, 0.0),
            (Support::Free(Orientation::StartTangent), false) => (0.0, e[0], 0.0, 0.0),
            (Support::Pinned, _) => (0.0, 0.0, e[0], 0.0),
            (Support::Clamped, _) => (0.0, 0.0, e[0], e[1]),
        }
    }

    /// Loads and Q(s) for deflection w, rotation b0, couple mu, reactions r0, c.
    fn loads(&self, w: &[f64], b0: f64, mu: f64, r0: f64, c: f64) -> Loads {
        let n = self.n();
        let s = &self.mesh.s;
        let theta: Vec<f64> = self.mesh.derivative(w).iter().map(|t| t + b0).collect();
        let m: Vec<f64> = (0..=n)
            .map(|i| self.couple.couple(s[i], theta[i], self.b) + mu)
            .collect();
        let dm: Vec<f64> = (0..=n)
            .map(|i| self.couple.dcouple_dtheta(s[i], theta[i], self.b))
            .collect();
        let (f, df, f0, df0, fl, dfl) = match &self.interface {
            Some(it) => (
                w.iter().map(|&x| it.distributed_force(x)).collect(),
                w.iter().map(|&x| it.distributed_stiffness(x)).collect(),
                it.edge_force(Edge::Start, w[0]),
                it.edge_force_derivative(Edge::Start, w[0]),
                it.edge_force(Edge::End, w[n]),
                it.edge_force_derivative(Edge::End, w[n]),
            ),
            None => (
                vec![0.0; n + 1],
                vec![0.0; n + 1],
                [0.0; 2],
                [0.0; 2],
                [0.0; 2],
                [0.0; 2],
            ),
        };
        let cm = self.mesh.cumulative(&m);
        let v: Vec<f64> = self.mesh.cumulative(&f).iter().map(|x| x + f0[1]).collect();
        let p = self.mesh.cumulative(&v);
        let th = -f0[0];
        let q = (0..=n)
            .map(|i| -cm[i] + p[i] + th * (w[i] - w[0]) + r0 * s[i] + c)
            .collect();
        Loads {
            theta,
            m,
            dm,
            f,
            df,
            f0,
            df0,
            fl,
            dfl,
            q,
        }
    }

    /// Scaled residual of the discrete equations (1/m per row).
    pub fn residual(&self, u: &[f64]) -> Vec<f64> {
        let n = self.n();
        let (b0, mu, r0, c) = self.unpack(u);
        let w = &u[..=n];
        let ld = self.loads(w, b0, mu, r0, c);
        let h2 = self.mesh.h * self.mesh.h;
        let l = self.mesh.length;
        let mut r = vec![0.0; self.size()];
        for i in 1..n {
            r[i] = (w[i - 1] - 2.0 * w[i] + w[i + 1]) / h2
                - (ld.q[i - 1] + 10.0 * ld.q[i] + ld.q[i + 1]) / (12.0 * self.ei);
        }
        let s = &self.mesh.s;
        match (self.support, self.interface.is_some()) {
            (Support::Free(_), true) => {
                let vl = ld.f0[1] + self.mesh.integral(&ld.f) + ld.fl[1];
                r[0] = vl * l / self.ei;
                r[n] = ld.q[n] / self.ei;
            }
            (Support::Free(Orientation::StartTangent), false) => {
                r[0] = w[0] / (l * l);
                r[n] = ld.theta[0] / l;
                r[n + 1] = ld.q[n] / self.ei;
            }
            (Support::Free(_), false) => {
                r[0] = self.mesh.integral(w) / l.powi(3);
                let ws: Vec<f64> = w.iter().zip(s).map(|(w, s)| w * (s - 0.5 * l)).collect();
                r[n] = self.mesh.integral(&ws) / l.powi(4);
                r[n + 1] = ld.q[n] / self.ei;
            }
            (Support::Pinned, _) => {
                r[0] = w[0] / (l * l);
                r[n] = w[n] / (l * l);
                r[n + 1] = ld.q[n] / self.ei;
            }
            (Support::Clamped, _) => {
                r[0] = w[0] / (l * l);
                r[n] = w[n] / (l * l);
                r[n + 1] = ld.theta[0] / l;
                r[n + 2] = ld.theta[n] / l;
            }
        }
        r
    }

    /// Analytic Jacobian of [`SmallDeflection::residual`] (dense, row-major).
    pub fn jacobian(&self, u: &[f64]) -> Vec<Vec<f64>> {
        let n = self.n();
        let size = self.size();
        let (b0, mu, r0, c) = self.unpack(u);
        let w = &u[..=n];
        let ld = self.loads(w, b0, mu, r0, c);
        let dq = self.dq_du(w, &ld);
        let h = self.mesh.h;
        let mut jac = vec![vec![0.0; size]; size];
        let h2 = h * h;
        for i in 1..n {
            let row = &mut jac[i];
            for (j, x) in row.iter_mut().enumerate() {
                *x = -(dq[i - 1][j] + 10.0 * dq[i][j] + dq[i + 1][j]) / (12.0 * self.ei);
            }
            row[i - 1] += 1.0 / h2;
            row[i] -= 2.0 / h2;
            row[i + 1] += 1.0 / h2;
        }
        self.closure_rows(&mut jac, &dq, &ld);
        jac
    }

    /// The column of the extra unknown `name` ([`SmallDeflection::extras_names`]), if this
    /// support has it.
    fn extra_column(&self, name: &str) -> Option<usize> {
        let n = self.n();
        self.extras_names()
            .iter()
            .position(|e| *e == name)
            .map(|k| n + 1 + k)
    }

    /// dQ/du (n+1 rows x size columns) at the shape `w` with loads `ld`, built row by row from
    /// the recurrences of the cumulative integrals: Cm_{i+1} = Cm_i + h sum_k w_k m_k,
    /// P = Cum(V), V = F0z + Cum(f).
    fn dq_du(&self, w: &[f64], ld: &Loads) -> Vec<Vec<f64>> {
        let n = self.n();
        let size = self.size();
        let s = &self.mesh.s;
        let h = self.mesh.h;
        let mut dcm = vec![vec![0.0; size]; n + 1]; // d Cum(m)
        let mut dv = vec![vec![0.0; size]; n + 1]; // d V
        let mut dp = vec![vec![0.0; size]; n + 1]; // d P
        let col_b0 = self.extra_column("rotation_rad");
        let col_mu = self.extra_column("holding_couple_n");
        // dm_k/du: dm_k * D_kj for j in stencil, + dm_k for b0, + 1 for mu.
        let dm_row = |k: usize, row: &mut [f64], weight: f64| {
            for (j, d) in self.mesh.derivative_stencil(k) {
                row[j] += weight * ld.dm[k] * d;
            }
            if let Some(cb) = col_b0 {
                row[cb] += weight * ld.dm[k];
            }
            if let Some(cu) = col_mu {
                row[cu] += weight;
            }
        };
        dv[0][0] += ld.df0[1];
        for i in 0..n {
            let st = self.mesh.interval_stencil(i);
            let (prev, rest) = dcm.split_at_mut(i + 1);
            rest[0].copy_from_slice(&prev[i]);
            for &(k, wq) in &st {
                dm_row(k, &mut rest[0], h * wq);
            }
            let (prev, rest) = dv.split_at_mut(i + 1);
            rest[0].copy_from_slice(&prev[i]);
            for &(k, wq) in &st {
                rest[0][k] += h * wq * ld.df[k];
            }
        }
        for i in 0..n {
            let st = self.mesh.interval_stencil(i);
            let (prev, rest) = dp.split_at_mut(i + 1);
            rest[0].copy_from_slice(&prev[i]);
            for &(k, wq) in &st {
                for (x, y) in rest[0].iter_mut().zip(&dv[k]) {
                    *x += h * wq * y;
                }
            }
        }
        let th = -ld.f0[0];
        let dth = -ld.df0[0];
        let col_r0 = self.extra_column("reaction_n");
        let col_c = self.extra_column("reaction_moment_nm");
        (0..=n)
            .map(|i| {
                let mut row: Vec<f64> = dcm[i].iter().zip(&dp[i]).map(|(a, b)| -a + b).collect();
                row[i] += th;
                row[0] += -th + dth * (w[i] - w[0]);
                if let Some(cr) = col_r0 {
                    row[cr] += s[i];
                }
                if let Some(cc) = col_c {
                    row[cc] += 1.0;
                }
                row
            })
            .collect()
    }

    /// The Jacobian rows of the closure equations of this support (rows 0, n and beyond).
    fn closure_rows(&self, jac: &mut [Vec<f64>], dq: &[Vec<f64>], ld: &Loads) {
        let n = self.n();
        let size = self.size();
        let s = &self.mesh.s;
        let h = self.mesh.h;
        let l = self.mesh.length;
        let weights_row = |row: &mut Vec<f64>, scale: f64, factor: &dyn Fn(usize) -> f64| {
            // d/dw_j of the integral of g(w_j) over [0, L]: the last cumulative row.
            for i in 0..n {
                for (k, wq) in self.mesh.interval_stencil(i) {
                    row[k] += scale * h * wq * factor(k);
                }
            }
        };
        match (self.support, self.interface.is_some()) {
            (Support::Free(_), true) => {
                let mut row = vec![0.0; size];
                weights_row(&mut row, l / self.ei, &|k| ld.df[k]);
                row[0] += ld.df0[1] * l / self.ei;
                row[n] += ld.dfl[1] * l / self.ei;
                jac[0] = row;
                jac[n] = dq[n].iter().map(|x| x / self.ei).collect();
            }
            (Support::Free(Orientation::StartTangent), false) => {
                jac[0][0] = 1.0 / (l * l);
                for (j, d) in self.mesh.derivative_stencil(0) {
                    jac[n][j] += d / l;
                }
                jac[n + 1] = dq[n].iter().map(|x| x / self.ei).collect();
            }
            (Support::Free(_), false) => {
                let mut row = vec![0.0; size];
                weights_row(&mut row, 1.0 / l.powi(3), &|_| 1.0);
                jac[0] = row;
                let mut row = vec![0.0; size];
                weights_row(&mut row, 1.0 / l.powi(4), &|k| s[k] - 0.5 * l);
                jac[n] = row;
                jac[n + 1] = dq[n].iter().map(|x| x / self.ei).collect();
            }
            (Support::Pinned, _) => {
                jac[0][0] = 1.0 / (l * l);
                jac[n][n] = 1.0 / (l * l);
                jac[n + 1] = dq[n].iter().map(|x| x / self.ei).collect();
            }
            (Support::Clamped, _) => {
                jac[0][0] = 1.0 / (l * l);
                jac[n][n] = 1.0 / (l * l);
                for (j, d) in self.mesh.derivative_stencil(0) {
                    jac[n + 1][j] += d / l;
                }
                for (j, d) in self.mesh.derivative_stencil(n) {
                    jac[n + 2][j] += d / l;
                }
            }
        }
    }

    fn initial(&self, guess: Option<&SmallSolution>) -> Vec<f64> {
        let mut u = vec![0.0; self.size()];
        if let Some(g) = guess {
            if g.w.len() == self.n() + 1 {
                u[..=self.n()].copy_from_slice(&g.w);
                for (k, e) in self.extras_names().iter().enumerate() {
                    if *e == "rotation_rad" {
                        u[self.n() + 1 + k] = g.rotation;
                    }
                }
            }
        }
        u
    }

    fn package(&self, u: &[f64], iterations: usize, step_size: Option<f64>) -> SmallSolution {
        let n = self.n();
        let (b0, ..) = self.unpack(u);
        let r = self.residual(u);
        SmallSolution {
            w: u[..=n].to_vec(),
            rotation: b0,
            extras: u[n + 1..].to_vec(),
            iterations,
            residual: r.iter().fold(0.0, |a, x| a.max(x.abs())),
            step_size,
        }
    }

    /// Newton's method on the discrete equations, from `guess` (or the flat sheet), stopping
    /// when the update of w is below `tolerance` times max |w|.
    pub fn solve_newton(
        &self,
        guess: Option<&SmallSolution>,
        tolerance: f64,
    ) -> Result<SmallSolution, StaticsError> {
        let n = self.n();
        let mut u = self.initial(guess);
        let mut r = self.residual(&u);
        let scale_floor = 1e-14 * self.mesh.length;
        // Newton with Jacobian reuse: the factorization is kept while the residual falls at
        // least 4x per iteration, and refreshed otherwise (the nonlinearity is mild).
        let mut factored: Option<dense::Factored> = None;
        let mut last_r = f64::INFINITY;
        for it in 1..=60 {
            let r0 = max_norm(&r);
            if factored.is_none() || r0 > 0.25 * last_r {
                factored = Some(dense::Factored::new(&self.jacobian(&u)));
            }
            last_r = r0;
            let du = factored
                .as_ref()
                .and_then(|f| f.solve(&r))
                .ok_or(StaticsError::SingularJacobian { iteration: it })?;
            // Converged when the full Newton step is below the tolerance (the residual may
            // then sit at round-off, where a line search cannot reduce it).
            let full_step = du[..=n].iter().fold(0.0f64, |a, x| a.max(x.abs()));
            let wmax0 = u[..=n]
                .iter()
                .fold(0.0f64, |a, x| a.max(x.abs()))
                .max(scale_floor);
            if it > 1
                && full_step <= tolerance * wmax0
                && col_rotation_ok(&self.extras_names(), &du[n + 1..], 1.0, tolerance)
            {
                for (a, d) in u.iter_mut().zip(&du) {
                    *a -= d;
                }
                let sol = self.package(&u, it, None);
                self.check_stable(&sol)?;
                return Ok(sol);
            }
            let DampedStep {
                state: trial,
                residual: rt,
                alpha,
            } = damped_step(&u, &du, r0, |v| self.residual(v));
            r = rt;
            let step = du[..=n]
                .iter()
                .fold(0.0f64, |a, x| a.max((alpha * x).abs()));
            let extra_step = du[n + 1..]
                .iter()
                .fold(0.0f64, |a, x| a.max((alpha * x).abs()));
            u = trial;
            let wmax = u[..=n]
                .iter()
                .fold(0.0f64, |a, x| a.max(x.abs()))
                .max(scale_floor);
            let extra_ok = col_rotation_ok(&self.extras_names(), &du[n + 1..], alpha, tolerance);
            if step <= tolerance * wmax && extra_ok && alpha == 1.0 {
                let _ = extra_step;
                let sol = self.package(&u, it, None);
                self.check_stable(&sol)?;
                return Ok(sol);
            }
            if !u.iter().all(|x| x.is_finite()) {
                return Err(StaticsError::Diverged {
                    method: "newton",
                    iteration: it,
                    hint: "non-finite state".into(),
                });
            }
        }
        Err(StaticsError::NotConverged {
            method: "newton",
            iterations: 60,
        })
    }

    /// Submerged torque balance: refuse an unstable equilibrium (d torque / d b0 > 0).
    fn check_stable(&self, sol: &SmallSolution) -> Result<(), StaticsError> {
        if !matches!(self.support, Support::Free(Orientation::TorqueBalance))
            || self.interface.is_some()
        {
            return Ok(());
        }
        let torque = |b0: f64| {
            let ld = self.loads(&sol.w, b0, 0.0, 0.0, 0.0);
            self.mesh.integral(&ld.m)
        };
        let d = 1e-6;
        let slope = (torque(sol.rotation + d) - torque(sol.rotation - d)) / (2.0 * d);
        if slope > 0.0 {
            return Err(StaticsError::UnstableEquilibrium {
                rotation: sol.rotation,
            });
        }
        Ok(())
    }

    /// The relaxation's stability bound N > (1 + K (L/pi)^4 / EI) / 2 (DESIGN sec. 3),
    /// K the interface stiffness per length (0 without interface).
    pub fn step_size_bound(&self) -> f64 {
        let k = self
            .interface
            .as_ref()
            .map_or(0.0, |i| i.stiffness_per_length());
        (1.0 + k * (self.mesh.length / std::f64::consts::PI).powi(4) / self.ei) / 2.0
    }

    /// The seed's Algorithm 1 as published: relax the curvature by 1/N of its change per
    /// iteration (lines 12-15), integrate it to a shape, then shift/rotate the shape (or solve
    /// the frame reactions) until net force and torque vanish (lines 16-19); repeat until the
    /// shape changes by less than `tolerance` times max |w| (line 20). `step_size` None picks
    /// N = 1.25 x the stability bound (at least 1).
    pub fn solve_seed_relaxation(
        &self,
        step_size: Option<f64>,
        tolerance: f64,
        max_iterations: usize,
    ) -> Result<SmallSolution, StaticsError> {
        let n = self.n();
        let bound = self.step_size_bound();
        let big_n = step_size.unwrap_or((1.25 * bound).max(1.0));
        let l = self.mesh.length;
        let mut w = vec![0.0; n + 1];
        let mut kappa = vec![0.0; n + 1];
        let mut closure = Closure::default();
        let mut first_change = None;
        let scale_floor = 1e-14 * l;
        for it in 1..=max_iterations {
            // Lines 8-13: loads and moment from the current shape.
            let ld = self.loads(
                &w,
                closure.rotation,
                closure.holding,
                closure.reaction,
                closure.moment,
            );
            // Line 14-15: relaxed curvature, integrated twice.
            let bending = BendingLaw { stiffness: self.ei };
            let base: Vec<f64> = (0..=n)
                .map(|i| kappa[i] + (bending.curvature(ld.q[i]) - kappa[i]) / big_n)
                .collect();
            let mut new_kappa = base.clone();
            let mut we = self.mesh.integrate_twice(&base);
            // Lines 16-19: closure.
            self.close(&mut we, &mut new_kappa, &w, &mut closure, big_n, it)?;
            let change = we
                .iter()
                .zip(&w)
                .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
            let wmax = we
                .iter()
                .fold(0.0f64, |a, x| a.max(x.abs()))
                .max(scale_floor);
            if !change.is_finite()
                || we.iter().any(|x| !x.is_finite())
                || first_change.is_some_and(|f0: f64| change > 1e6 * f0.max(scale_floor))
            {
                return Err(StaticsError::Diverged {
                    method: "seed-relaxation",
                    iteration: it,
                    hint: format!(
                        "step size N = {big_n:.3} is below the stability bound {bound:.3}; use a larger [solver] step_size"
                    ),
                });
            }
            first_change.get_or_insert(change);
            w = we;
            kappa = new_kappa;
            if change <= tolerance * wmax {
                let mut u = w.clone();
                u.extend(self.closure_unknowns(&closure));
                return Ok(self.package(&u, it, Some(big_n)));
            }
        }
        Err(StaticsError::NotConverged {
            method: "seed-relaxation",
            iterations: max_iterations,
        })
    }

    /// Algorithm 1 lines 16-19 for this support: brings the integrated shape `we` (and, for a
    /// clamped sheet, its curvature `new_kappa`) to balance, updating the closure unknowns.
    fn close(
        &self,
        we: &mut [f64],
        new_kappa: &mut [f64],
        w_prev: &[f64],
        closure: &mut Closure,
        big_n: f64,
        iteration: usize,
    ) -> Result<(), StaticsError> {
        match (self.support, self.interface.is_some()) {
            (Support::Free(_), true) => self.close_floating(we, w_prev),
            (Support::Free(Orientation::StartTangent), false) => {
                self.close_start_tangent(we, closure)
            }
            (Support::Free(orientation), false) => self.close_free_gauge(we, orientation, closure),
            (Support::Pinned, _) => self.close_pinned(we, closure),
            (Support::Clamped, _) => {
                return self.close_clamped(we, new_kappa, closure, big_n, iteration)
            }
        }
        Ok(())
    }

    /// The unknowns beyond the shape that [`SmallDeflection::package`] reads, for this support.
    fn closure_unknowns(&self, closure: &Closure) -> Vec<f64> {
        match (self.support, self.interface.is_some()) {
            (Support::Free(_), true) => vec![],
            (Support::Free(Orientation::TorqueBalance), false) => vec![closure.rotation],
            (Support::Free(Orientation::Held), false) => vec![closure.holding],
            (Support::Free(Orientation::StartTangent), false) => vec![closure.holding],
            (Support::Pinned, _) => vec![closure.reaction],
            (Support::Clamped, _) => vec![closure.reaction, closure.moment],
        }
    }

    /// Floating free sheet: shift a and rotate b until net vertical force and torque vanish
    /// (2x2 Newton, loads recomputed each time, magnetic couple included).
    fn close_floating(&self, we: &mut [f64], w_prev: &[f64]) {
        let (n, l, s) = (self.n(), self.mesh.length, &self.mesh.s);
        let g = |a: f64, bb: f64| -> [f64; 2] {
            let wt: Vec<f64> = we.iter().zip(s).map(|(x, s)| x + a + bb * s).collect();
            let l2 = self.loads(&wt, 0.0, 0.0, 0.0, 0.0);
            [
                (l2.f0[1] + self.mesh.integral(&l2.f) + l2.fl[1]) * l / self.ei,
                l2.q[n] / self.ei,
            ]
        };
        let (mut a, mut bb) = (
            w_prev[0] - we[0],
            (w_prev[n] - w_prev[0]) / l - (we[n] - we[0]) / l,
        );
        for _ in 0..30 {
            let g0 = g(a, bb);
            let da = 1e-9 * l;
            let ga = g(a + da, bb);
            let gb = g(a, bb + 1e-9);
            let j = [
                [(ga[0] - g0[0]) / da, (gb[0] - g0[0]) / 1e-9],
                [(ga[1] - g0[1]) / da, (gb[1] - g0[1]) / 1e-9],
            ];
            let [sa, sb] = dense::solve_2x2(j, g0);
            a -= sa;
            bb -= sb;
            if sa.abs() < 1e-15 * l && sb.abs() < 1e-15 {
                break;
            }
        }
        for (x, s) in we.iter_mut().zip(s) {
            *x += a + bb * s;
        }
    }

    /// Free sheet held at its start tangent: keep the s = 0 end at zero deflection and slope
    /// (no rotation: the tilt is kept, module doc); the holding couple takes the net torque as
    /// for `Held`.
    fn close_start_tangent(&self, we: &mut [f64], closure: &mut Closure) {
        let l = self.mesh.length;
        let a = -we[0];
        let bb = -self
            .mesh
            .derivative_stencil(0)
            .iter()
            .map(|&(j, c)| c * we[j])
            .sum::<f64>();
        for (x, s) in we.iter_mut().zip(&self.mesh.s) {
            *x += a + bb * s;
        }
        let l2 = self.loads(we, 0.0, closure.holding, 0.0, 0.0);
        closure.holding -= self.mesh.integral(&l2.m) / l;
    }

    /// Free sheet off water: the gauge int w = 0 and int w (s - L/2) = 0 (a, b solve a 2x2
    /// system), then the holding couple (`Held`) or the rotation (`TorqueBalance`) that
    /// balances the torque.
    fn close_free_gauge(&self, we: &mut [f64], orientation: Orientation, closure: &mut Closure) {
        let (n, l) = (self.n(), self.mesh.length);
        let integ = |g: &[f64]| self.mesh.integral(g);
        let ones = vec![1.0; n + 1];
        let sc: Vec<f64> = self.mesh.s.iter().map(|s| s - 0.5 * l).collect();
        let i1 = integ(&ones);
        let is = integ(&sc);
        let iss = integ(&sc.iter().map(|x| x * x).collect::<Vec<_>>());
        let iw = integ(we);
        let iws = integ(&we.iter().zip(&sc).map(|(a, b)| a * b).collect::<Vec<_>>());
        // w + a + b (s - L/2): [i1 is; is iss] [a b] = -[iw iws].
        let [a, bb] = dense::solve_2x2([[i1, is], [is, iss]], [-iw, -iws]);
        for (x, s) in we.iter_mut().zip(&sc) {
            *x += a + bb * s;
        }
        let torque = |rot: f64, hold: f64| {
            let l2 = self.loads(we, rot, hold, 0.0, 0.0);
            integ(&l2.m)
        };
        match orientation {
            Orientation::Held => closure.holding -= torque(0.0, closure.holding) / l,
            Orientation::StartTangent => unreachable!("closed by close_start_tangent"),
            Orientation::TorqueBalance => {
                for _ in 0..50 {
                    let t0 = torque(closure.rotation, 0.0);
                    let d = (torque(closure.rotation + 1e-7, 0.0) - t0) / 1e-7;
                    let step = t0 / d;
                    closure.rotation -= step.clamp(-0.5, 0.5);
                    if step.abs() < 1e-14 {
                        break;
                    }
                }
            }
        }
    }

    /// Pinned ends: w(0) = w(L) = 0, and the reaction that makes Q(L) = 0 for the new shape.
    fn close_pinned(&self, we: &mut [f64], closure: &mut Closure) {
        let (n, l) = (self.n(), self.mesh.length);
        let bb = -(we[n] - we[0]) / l;
        let a = -we[0];
        for (x, s) in we.iter_mut().zip(&self.mesh.s) {
            *x += a + bb * s;
        }
        let l2 = self.loads(we, 0.0, 0.0, 0.0, 0.0);
        closure.reaction = -l2.q[n] / l;
    }

    /// Clamped ends: kappa_new = base + (R0 s + C) / (N EI); w = we + R0 u1 + C u2 + a + b s
    /// with w(0) = w(L) = w'(0) = w'(L) = 0, a 4x4 linear system (unknowns R0, C, a, b).
    fn close_clamped(
        &self,
        we: &mut [f64],
        new_kappa: &mut [f64],
        closure: &mut Closure,
        big_n: f64,
        iteration: usize,
    ) -> Result<(), StaticsError> {
        let (n, l, s) = (self.n(), self.mesh.length, &self.mesh.s);
        let k1: Vec<f64> = s.iter().map(|s| s / (big_n * self.ei)).collect();
        let k2 = vec![1.0 / (big_n * self.ei); n + 1];
        let u1 = self.mesh.integrate_twice(&k1);
        let u2 = self.mesh.integrate_twice(&k2);
        let d = |v: &[f64], i: usize| -> f64 {
            self.mesh
                .derivative_stencil(i)
                .iter()
                .map(|&(j, c)| c * v[j])
                .sum()
        };
        let mut a4 = vec![
            vec![u1[0], u2[0], 1.0, 0.0],
            vec![u1[n], u2[n], 1.0, l],
            vec![d(&u1, 0), d(&u2, 0), 0.0, 1.0],
            vec![d(&u1, n), d(&u2, n), 0.0, 1.0],
        ];
        let rhs = vec![-we[0], -we[n], -d(we, 0), -d(we, n)];
        // Column scaling for conditioning.
        let sc = [u1[n].abs().max(1e-300), u2[n].abs().max(1e-300), 1.0, 1.0];
        for row in a4.iter_mut() {
            for (x, f) in row.iter_mut().zip(&sc) {
                *x /= f;
            }
        }
        let x = dense::solve(&a4, &rhs).ok_or(StaticsError::SingularJacobian { iteration })?;
        let (dr, dc) = (x[0] / sc[0], x[1] / sc[1]);
        for i in 0..=n {
            we[i] += dr * u1[i] + dc * u2[i] + x[2] + x[3] * s[i];
            new_kappa[i] += dr * k1[i] + dc * k2[i];
        }
        // Running totals of the reactions (they enter Q, hence kappa, next time).
        closure.reaction += dr;
        closure.moment += dc;
        Ok(())
    }
}

/// The closure unknowns of the seed relaxation (Algorithm 1 lines 16-19), carried from one
/// iteration to the next: the rigid rotation b0 (torque balance), the holding couple mu (held
/// orientation), the frame's reaction force R0 and moment C (pinned, clamped).
#[derive(Debug, Default, Clone, Copy)]
struct Closure {
    rotation: f64,
    holding: f64,
    reaction: f64,
    moment: f64,
}

fn col_rotation_ok(names: &[&str], du: &[f64], alpha: f64, tol: f64) -> bool {
    names
        .iter()
        .zip(du)
        .all(|(n, d)| *n != "rotation_rad" || (alpha * d).abs() <= tol.max(1e-13))
}
