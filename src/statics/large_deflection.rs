//! Geometrically exact (large-deflection) statics of the planar inextensible Kirchhoff rod
//! (DESIGN sec. 2), unknowns the tangent angles theta(s) at the nodes.
//!
//! Position r(s) = r(0) + int_0^s (cos theta, sin theta) ds'. Balance of the piece [0, s]
//! about r(s) gives the bending moment exactly (no small-angle step):
//!
//!   M_b(s) = EI theta'(s) = - M_0 - int_0^s m ds'
//!            - int_0^s (r(s') - r(s)) x f(s') ds' - (r(0) - r(s)) x F_0,
//!
//! a x b = a_x b_z - a_z b_x, m the magnetic couple per length (seed Eq. 2, beta from the local
//! theta), f the distributed force per length (floating: -rho g W z + 2 gamma sin theta_t(z)
//! along z, per arc length: the seed's Eqs. 3-4 with the height z), F_0, M_0 the force and
//! couple applied at s = 0 (short-edge surface tension, Eqs. 5-6, or frame reactions). Expanding
//! the cross products every term is a cumulative integral:
//!   `M_b = -M_0 - C[m] + x V_z - J_x - z V_x + J_z`,
//!   `V_z = F_0z + C[f_z]`, `J_x = x_0 F_0z + C[x f_z]`, `V_x = F_0x + C[f_x]`, `J_z = z_0 F_0x + C[z f_x]`.
//! The discrete equations are theta_i - theta_0 = C[M_b / EI]_i (four-point cumulative rule,
//! O(h^4)) with the end conditions (free end: M_b(L) equals the applied end couple and the net
//! force vanishes; pinned: position; clamped: position and angle). In the small-deflection
//! limit this reduces to [`super::small_deflection`] (test).
//!
//! Newton's method with a finite-difference Jacobian (O(n^2) per Jacobian, dense LU).
use super::dense;
use super::line_search::{damped_step, max_norm, DampedStep};
use super::mesh::Mesh;
use super::StaticsError;
use crate::physics::elasticity::BendingLaw;
use crate::physics::interface::{Edge, Interface};
use crate::physics::magnetic_couple::MagneticCouple;
use crate::scene::Orientation;

/// Support at s = 0 (placed at the origin unless floating).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StartSupport {
    Free,
    Pinned,
    /// Clamped at angle 0.
    Clamped,
}

/// Support at s = L.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum EndSupport {
    /// Dead force [Fx, Fz] and couple applied at the end.
    Free {
        force: [f64; 2],
        moment: f64,
    },
    Pinned {
        x: f64,
        z: f64,
    },
    Clamped {
        x: f64,
        z: f64,
        angle: f64,
    },
}

#[derive(Debug, Clone)]
pub struct LargeDeflection {
    pub mesh: Mesh,
    pub ei: f64,
    /// Magnetic couple and the field [Bx, Bz].
    pub couple: Option<(MagneticCouple, [f64; 2])>,
    pub interface: Option<Interface>,
    pub start: StartSupport,
    pub end: EndSupport,
    /// Free-free submerged sheets: torque balance or held (uniform holding couple, gauge
    /// int z (s - L/2) ds = 0 as in the small-deflection model).
    pub orientation: Orientation,
}

/// A converged large-deflection shape.
#[derive(Debug, Clone)]
pub struct LargeSolution {
    pub theta: Vec<f64>,
    pub x: Vec<f64>,
    pub z: Vec<f64>,
    /// Extra unknowns (z0, reactions, holding couple) in the order of `extras_names`.
    pub extras: Vec<f64>,
    pub iterations: usize,
    pub residual: f64,
}

impl LargeDeflection {
    fn n(&self) -> usize {
        self.mesh.elements()
    }

    fn floating(&self) -> bool {
        self.interface.is_some() && self.start == StartSupport::Free
    }

    fn held(&self) -> bool {
        self.start == StartSupport::Free
            && self.interface.is_none()
            && matches!(self.end, EndSupport::Free { .. })
            && self.orientation == Orientation::Held
    }

    /// Names of the unknowns after the n + 1 angles.
    pub fn extras_names(&self) -> Vec<&'static str> {
        let mut v = Vec::new();
        if self.floating() {
            v.push("z0_m");
        }
        if self.held() {
            v.push("holding_couple_n");
        }
        if matches!(self.start, StartSupport::Pinned | StartSupport::Clamped) {
            v.extend(["reaction_x_n", "reaction_z_n"]);
        }
        if self.start == StartSupport::Clamped {
            v.push("reaction_moment_nm");
        }
        v
    }

    fn size(&self) -> usize {
        self.n() + 1 + self.extras_names().len()
    }

    /// Positions for the angles (x0 = 0, z0 given).
    pub fn positions(&self, theta: &[f64], z0: f64) -> (Vec<f64>, Vec<f64>) {
        let c: Vec<f64> = theta.iter().map(|t| t.cos()).collect();
        let s: Vec<f64> = theta.iter().map(|t| t.sin()).collect();
        let x = self.mesh.cumulative(&c);
        let z = self.mesh.cumulative(&s).iter().map(|v| v + z0).collect();
        (x, z)
    }

    /// Residual (dimensionless rows).
    pub fn residual(&self, u: &[f64]) -> Vec<f64> {
        let n = self.n();
        let theta = &u[..=n];
        let names = self.extras_names();
        let get = |name: &str| {
            names
                .iter()
                .position(|e| *e == name)
                .map_or(0.0, |k| u[n + 1 + k])
        };
        let z0 = get("z0_m");
        let mu = get("holding_couple_n");
        let (x, z) = self.positions(theta, z0);
        let s = &self.mesh.s;
        let m: Vec<f64> = (0..=n)
            .map(|i| {
                mu + self
                    .couple
                    .map_or(0.0, |(c, b)| c.couple(s[i], theta[i], b))
            })
            .collect();
        let fz: Vec<f64> = match &self.interface {
            Some(it) => z.iter().map(|&h| it.distributed_force(h)).collect(),
            None => vec![0.0; n + 1],
        };
        let (f0, m0) = if self.floating() {
            (
                self.interface.as_ref().unwrap().edge_force(Edge::Start, z0),
                0.0,
            )
        } else {
            (
                [get("reaction_x_n"), get("reaction_z_n")],
                get("reaction_moment_nm"),
            )
        };
        let cm = self.mesh.cumulative(&m);
        let vz: Vec<f64> = self
            .mesh
            .cumulative(&fz)
            .iter()
            .map(|v| v + f0[1])
            .collect();
        let xf: Vec<f64> = x.iter().zip(&fz).map(|(a, b)| a * b).collect();
        let jx: Vec<f64> = self
            .mesh
            .cumulative(&xf)
            .iter()
            .map(|v| v + x[0] * f0[1])
            .collect();
        let vx = f0[0];
        let jz = z0 * f0[0];
        let mb: Vec<f64> = (0..=n)
            .map(|i| -m0 - cm[i] + x[i] * vz[i] - jx[i] - z[i] * vx + jz)
            .collect();
        let bending = BendingLaw { stiffness: self.ei };
        let kappa: Vec<f64> = mb.iter().map(|&m| bending.curvature(m)).collect();
        let ck = self.mesh.cumulative(&kappa);
        let mut r: Vec<f64> = (1..=n).map(|i| theta[i] - theta[0] - ck[i]).collect();
        if self.start == StartSupport::Clamped {
            r.push(theta[0]);
        }
        self.end_rows(&mut r, theta, (&x, &z), &mb, [vx, vz[n]]);
        debug_assert_eq!(r.len(), self.size(), "equation count");
        r
    }

    /// The rows of the end conditions: moment and force balance of a free end (with the
    /// interface's edge force on water, the gauge of a held sheet), position and moment of a
    /// pinned end, position and angle of a clamped end. `v` = [V_x, V_z(L)], the internal
    /// force at the end.
    fn end_rows(
        &self,
        r: &mut Vec<f64>,
        theta: &[f64],
        (x, z): (&[f64], &[f64]),
        mb: &[f64],
        v: [f64; 2],
    ) {
        let n = self.n();
        let l = self.mesh.length;
        let s = &self.mesh.s;
        let (fm, lm) = (self.ei / (l * l), self.ei / l);
        let [vx, vz_n] = v;
        match self.end {
            EndSupport::Free { force, moment } => {
                if self.floating() {
                    let fl = self.interface.as_ref().unwrap().edge_force(Edge::End, z[n]);
                    r.push(mb[n] / lm);
                    r.push((vz_n + fl[1]) / fm);
                } else {
                    r.push((mb[n] - moment) / lm);
                    if self.start != StartSupport::Free {
                        r.push((vx + force[0]) / fm);
                        r.push((vz_n + force[1]) / fm);
                    }
                    if self.held() {
                        // Same gauge as the small-deflection model: int z (s - L/2) ds = 0.
                        let zs: Vec<f64> =
                            z.iter().zip(s).map(|(z, s)| z * (s - 0.5 * l)).collect();
                        r.push(self.mesh.integral(&zs) / (l * l * l));
                    }
                }
            }
            EndSupport::Pinned { x: xe, z: ze } => {
                r.push((x[n] - xe) / l);
                r.push((z[n] - ze) / l);
                r.push(mb[n] / lm);
            }
            EndSupport::Clamped {
                x: xe,
                z: ze,
                angle,
            } => {
                r.push((x[n] - xe) / l);
                r.push((z[n] - ze) / l);
                r.push(theta[n] - angle);
            }
        }
    }

    fn scales(&self) -> Vec<f64> {
        let l = self.mesh.length;
        let mut sc = vec![1.0; self.n() + 1];
        for e in self.extras_names() {
            sc.push(match e {
                "z0_m" => l,
                "holding_couple_n" => self.ei / (l * l),
                "reaction_moment_nm" => self.ei / l,
                _ => self.ei / (l * l),
            });
        }
        sc
    }

    /// Newton from `guess` (angles and extras; None: straight, or the first buckling mode when
    /// the end is pinned/clamped closer than L).
    pub fn solve(
        &self,
        guess: Option<&[f64]>,
        tolerance: f64,
    ) -> Result<LargeSolution, StaticsError> {
        let n = self.n();
        let size = self.size();
        let mut u = match guess {
            Some(g) if g.len() == size => g.to_vec(),
            _ => self.initial_guess(),
        };
        let scales = self.scales();
        let mut r = self.residual(&u);
        for it in 1..=80 {
            // Forward-difference Jacobian, column by column.
            let mut jac = vec![vec![0.0; size]; size];
            for j in 0..size {
                let d = 1e-7 * scales[j].max(u[j].abs());
                let mut up = u.clone();
                up[j] += d;
                let rp = self.residual(&up);
                for i in 0..size {
                    jac[i][j] = (rp[i] - r[i]) / d;
                }
            }
            let du =
                dense::solve(&jac, &r).ok_or(StaticsError::SingularJacobian { iteration: it })?;
            let r0 = max_norm(&r);
            let full_step = du[..=n].iter().fold(0.0f64, |a, x| a.max(x.abs()));
            let tmax0 = u[..=n].iter().fold(0.0f64, |a, x| a.max(x.abs()));
            if it > 1 && full_step <= (tolerance * tmax0).max(1e-13) {
                for (a, d) in u.iter_mut().zip(&du) {
                    *a -= d;
                }
                r = self.residual(&u);
                let names = self.extras_names();
                let z0 = names
                    .iter()
                    .position(|e| *e == "z0_m")
                    .map_or(0.0, |k| u[n + 1 + k]);
                let (x, z) = self.positions(&u[..=n], z0);
                return Ok(LargeSolution {
                    theta: u[..=n].to_vec(),
                    x,
                    z,
                    extras: u[n + 1..].to_vec(),
                    iterations: it,
                    residual: max_norm(&r),
                });
            }
            let DampedStep {
                state: trial,
                residual: rt,
                alpha,
            } = damped_step(&u, &du, r0, |v| self.residual(v));
            r = rt;
            u = trial;
            let step = du[..=n]
                .iter()
                .fold(0.0f64, |a, x| a.max((alpha * x).abs()));
            let tmax = u[..=n].iter().fold(0.0f64, |a, x| a.max(x.abs()));
            if !u.iter().all(|v| v.is_finite()) {
                return Err(StaticsError::Diverged {
                    method: "newton (large deflection)",
                    iteration: it,
                    hint: "non-finite state".into(),
                });
            }
            if alpha == 1.0 && step <= (tolerance * tmax).max(1e-13) && max_norm(&r) < 1e-9 {
                let names = self.extras_names();
                let z0 = names
                    .iter()
                    .position(|e| *e == "z0_m")
                    .map_or(0.0, |k| u[n + 1 + k]);
                let (x, z) = self.positions(&u[..=n], z0);
                return Ok(LargeSolution {
                    theta: u[..=n].to_vec(),
                    x,
                    z,
                    extras: u[n + 1..].to_vec(),
                    iterations: it,
                    residual: max_norm(&r),
                });
            }
        }
        Err(StaticsError::NotConverged {
            method: "newton (large deflection)",
            iterations: 80,
        })
    }

    /// Newton along a ramp of the magnetic field, |B| k / steps for k = 0..steps, each step
    /// from the previous solution (for strong fields or buckled frames far from the guess).
    pub fn solve_with_field_ramp(
        &self,
        guess: Option<&[f64]>,
        tolerance: f64,
        steps: usize,
    ) -> Result<LargeSolution, StaticsError> {
        let mut u: Option<Vec<f64>> = guess.map(|g| g.to_vec());
        let mut last = None;
        for k in 0..=steps {
            let mut p = self.clone();
            if let Some((c, b)) = self.couple {
                let f = k as f64 / steps as f64;
                p.couple = Some((c, [b[0] * f, b[1] * f]));
            }
            let sol = p.solve(u.as_deref(), tolerance)?;
            let mut g = sol.theta.clone();
            g.extend(&sol.extras);
            u = Some(g);
            last = Some(sol);
        }
        Ok(last.expect("at least one step"))
    }

    /// The initial guess buckled the other way (a frame's second branch).
    pub fn mirrored_initial_guess(&self) -> Vec<f64> {
        let n = self.n();
        let mut u = self.initial_guess();
        for v in u.iter_mut().take(n + 1) {
            *v = -*v;
        }
        u
    }

    #[allow(clippy::needless_range_loop)] // node index i gives s_i and u_i.
    fn initial_guess(&self) -> Vec<f64> {
        let n = self.n();
        let l = self.mesh.length;
        let mut u = vec![0.0; self.size()];
        let span = match self.end {
            EndSupport::Pinned { x, .. } | EndSupport::Clamped { x, .. } => Some(x),
            EndSupport::Free { .. } => None,
        };
        if let Some(sp) = span {
            let a = 2.0 * ((l - sp).max(0.0) / l).sqrt();
            for i in 0..=n {
                let s = self.mesh.s[i] / l;
                u[i] = match self.end {
                    EndSupport::Clamped { .. } => a * (2.0 * std::f64::consts::PI * s).sin(),
                    _ => a * (std::f64::consts::PI * s).cos(),
                };
            }
            // Reactions: the Euler load as a start.
            let names = self.extras_names();
            if let Some(k) = names.iter().position(|e| *e == "reaction_x_n") {
                let factor = if matches!(self.end, EndSupport::Clamped { .. }) {
                    4.0
                } else {
                    1.0
                };
                u[n + 1 + k] = factor * std::f64::consts::PI.powi(2) * self.ei / (l * l);
            }
        }
        u
    }
}
