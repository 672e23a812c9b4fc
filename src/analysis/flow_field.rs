//! The fluid velocity around a Stokeslet swimmer on a plane (the simulated counterpart of the
//! seed's PIV picture, Fig. 13), from the run's stored frames.
//!
//! **What is evaluated.** A dynamics run with `[fluid] model = "stokeslet"` stores, per frame, the
//! node positions, tangent angles and node velocities (`/frames/vx`, `/frames/vz`). For each
//! frame the sheet's regularized Stokeslets are placed on that shape and their forces on the
//! fluid solved exactly as the dynamics' fluid term does
//! ([`StokesletSheet::galerkin_point_forces`]: surface points move with the hat-function
//! interpolant of the node velocities, `F = M^-1 H v`); the flow is then their superposition
//! ([`crate::physics::fluid::stokeslet::flow_velocity`]),
//!
//! ```text
//! u(x, t_j) = sum_k G_eps_k(x, x_k(t_j)) F_k(t_j),
//! ```
//!
//! which at the sheet's own points is the sheet's velocity (no slip) and decays away from it.
//! Two differences from the run's own force, both deliberate: the mobility is built at each
//! frame's exact shape (the run reuses it while the shape moves less than
//! `[fluid] geometry_tolerance`), and the subgrid drag on the rod modes the Stokeslet grid cannot
//! resolve (a regularization of the rod, not a flow) drives no flow here.
//!
//! **Floating sheets.** The one-sided model is the unbounded problem of which the water is the
//! lower half (z < 0, the undisturbed surface at z = 0): the flow below is the flow of the whole
//! forces; plane points above the surface are reported as NaN (air).
//!
//! **Period mean.** Stokes flow is instantaneous and linear in the forces, so the mean flow over
//! one field period is the mean of the frame flows over the period. With the frames of the last
//! period `(t_end - T, t_end]` (equally spaced, `frames_per_period` of them) the rectangle rule
//! is exact for every harmonic of the motion below `frames_per_period` (aliasing beyond).
use crate::physics::fluid::line_force::Centreline;
use crate::physics::fluid::stokeslet::{flow_velocity, PointForce};
use crate::physics::fluid::stokeslet_sheet::{StokesletSheet, StokesletSheetError};

/// A Cartesian axis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    X,
    Y,
    Z,
}

impl Axis {
    /// 0, 1, 2.
    pub fn index(self) -> usize {
        match self {
            Axis::X => 0,
            Axis::Y => 1,
            Axis::Z => 2,
        }
    }

    /// "x", "y", "z".
    pub fn name(self) -> &'static str {
        ["x", "y", "z"][self.index()]
    }

    /// From "x", "y", "z".
    pub fn from_name(name: &str) -> Option<Axis> {
        match name {
            "x" => Some(Axis::X),
            "y" => Some(Axis::Y),
            "z" => Some(Axis::Z),
            _ => None,
        }
    }
}

/// A rectangular grid of points on the plane `fixed.0 = fixed.1`, spanned by two axes.
#[derive(Debug, Clone, PartialEq)]
pub struct PlaneGrid {
    /// The plane's normal axis and its coordinate, m.
    pub fixed: (Axis, f64),
    /// The first in-plane axis and its values, m (fastest in [`PlaneGrid::points`]).
    pub first: (Axis, Vec<f64>),
    /// The second in-plane axis and its values, m.
    pub second: (Axis, Vec<f64>),
}

impl PlaneGrid {
    /// The points, row-major: `points[j * first.len() + i]` at `(first[i], second[j])`.
    pub fn points(&self) -> Vec<[f64; 3]> {
        let mut out = Vec::with_capacity(self.first.1.len() * self.second.1.len());
        for &b in &self.second.1 {
            for &a in &self.first.1 {
                let mut p = [0.0; 3];
                p[self.fixed.0.index()] = self.fixed.1;
                p[self.first.0.index()] = a;
                p[self.second.0.index()] = b;
                out.push(p);
            }
        }
        out
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.first.1.len() * self.second.1.len()
    }

    /// `true` without points.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// One stored frame of a run: what the flow of that instant needs.
#[derive(Debug, Clone, PartialEq)]
pub struct SheetState {
    /// Time, s.
    pub time: f64,
    /// Node positions and tangent angles (m, rad).
    pub x: Vec<f64>,
    pub z: Vec<f64>,
    pub theta: Vec<f64>,
    /// Node velocities, m/s.
    pub vx: Vec<f64>,
    pub vz: Vec<f64>,
}

/// The flow of one frame on the grid.
#[derive(Debug, Clone, PartialEq)]
pub struct FrameFlow {
    pub time: f64,
    /// Velocity at each grid point (NaN above a floating sheet's surface), m/s.
    pub velocity: Vec<[f64; 3]>,
    /// The point forces on the fluid that drive it.
    pub sources: Vec<PointForce>,
}

/// Evaluates the flow of every frame on `grid` with the run's Stokeslet sheet (module doc).
pub struct FlowEvaluator {
    /// The sheet as the run's fluid term builds it.
    pub sheet: StokesletSheet,
    /// Node arc lengths, m.
    pub s: Vec<f64>,
    /// The fluid is the half-space z < 0 (floating run).
    pub floating: bool,
}

impl FlowEvaluator {
    /// The flow of one frame.
    pub fn frame(
        &mut self,
        state: &SheetState,
        grid: &[[f64; 3]],
    ) -> Result<FrameFlow, StokesletSheetError> {
        self.sheet.update_geometry(&Centreline {
            s: &self.s,
            x: &state.x,
            z: &state.z,
            theta: &state.theta,
        })?;
        let sources = self.sheet.galerkin_point_forces(&state.vx, &state.vz)?;
        let mu = self.sheet.kernel().viscosity;
        let domain = self.sheet.domain();
        let velocity = grid
            .iter()
            .map(|&x| {
                if self.floating && x[2] > 0.0 {
                    [f64::NAN; 3]
                } else {
                    flow_velocity(mu, &domain, &sources, x)
                }
            })
            .collect();
        Ok(FrameFlow {
            time: state.time,
            velocity,
            sources,
        })
    }
}

/// Indices of the frames of the last period `(t_end - period, t_end]` (1e-9 of the period of
/// slack on the times); `None` when the frames do not cover a whole period.
pub fn last_period(times: &[f64], period: f64) -> Option<Vec<usize>> {
    let end = *times.last()?;
    let slack = 1e-9 * period;
    if period.is_nan() || period <= 0.0 || times[0] > end - period + slack {
        return None;
    }
    let idx: Vec<usize> = (0..times.len())
        .filter(|&k| times[k] > end - period + slack)
        .collect();
    (idx.len() >= 2).then_some(idx)
}

/// The mean of the frame flows (component by component, point by point).
pub fn mean_flow(frames: &[&FrameFlow]) -> Vec<[f64; 3]> {
    let n = frames.first().map_or(0, |f| f.velocity.len());
    let mut out = vec![[0.0; 3]; n];
    for f in frames {
        for (o, v) in out.iter_mut().zip(&f.velocity) {
            for c in 0..3 {
                o[c] += v[c] / frames.len() as f64;
            }
        }
    }
    out
}

/// The x component of `velocity` averaged over the grid's second axis, one value per value of
/// the first axis (NaN points skipped; NaN where a whole column is NaN).
pub fn profile_ux(grid: &PlaneGrid, velocity: &[[f64; 3]]) -> Vec<f64> {
    let (na, nb) = (grid.first.1.len(), grid.second.1.len());
    (0..na)
        .map(|i| finite_mean((0..nb).map(|j| velocity[j * na + i][0])))
        .collect()
}

/// The mean of the finite x components of `velocity`, m/s (NaN when none is finite).
pub fn plane_mean_ux(velocity: &[[f64; 3]]) -> f64 {
    finite_mean(velocity.iter().map(|v| v[0]))
}

/// The mean of the finite `values` (NaN when none is finite).
fn finite_mean(values: impl Iterator<Item = f64>) -> f64 {
    let (sum, count) = values
        .filter(|v| v.is_finite())
        .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
    if count == 0 {
        f64::NAN
    } else {
        sum / count as f64
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::fluid::mobility::DenseMobility;
    use crate::physics::fluid::stokeslet::{Domain, RegularizedStokeslet};
    use crate::physics::fluid::surface_grid::{BlobRule, SurfaceGrid};

    /// Stokes' exact flow past a sphere of radius `a` translating at `u`, centred at the origin:
    /// u(x) = (3a/4r)(I + x x/r^2) U + (a^3/4r^3)(I - 3 x x/r^2) U (Happel & Brenner 4-17).
    fn stokes_sphere(a: f64, u: [f64; 3], x: [f64; 3]) -> [f64; 3] {
        let r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
        let r = r2.sqrt();
        let xu = x[0] * u[0] + x[1] * u[1] + x[2] * u[2];
        let (c1, c3) = (0.75 * a / r, 0.25 * a.powi(3) / r.powi(3));
        [0, 1, 2].map(|i| c1 * (u[i] + x[i] * xu / r2) + c3 * (u[i] - 3.0 * x[i] * xu / r2))
    }

    /// A sphere of regularized Stokeslets moving at U: the flow [`flow_velocity`] evaluates from
    /// the solved forces matches Stokes' exact field outside the sphere. The surface
    /// discretization (blob 0.5 x spacing, ~1000 points) carries an O(eps/a) error in the
    /// effective radius: measured 1-2 % at r = 1.5a and below 1 % farther out; the total force
    /// is within 2 % of 6 pi mu a U. Tolerances: 3 % of |U| at r = 1.5a, 1.5 % at 2a and 3a.
    #[test]
    fn translating_sphere_flow_matches_stokes() {
        let (a, mu) = (1e-3, 1e-3);
        let grid = SurfaceGrid::sphere(a, 18);
        let eps = BlobRule::default().blob(&grid);
        let kernel = RegularizedStokeslet {
            viscosity: mu,
            blob: eps,
        };
        let m = DenseMobility::regularized_stokeslets(&grid.points, &kernel, &Domain::Unbounded)
            .unwrap()
            .factorize()
            .unwrap();
        let u = [1e-4, 0.0, -5e-5];
        let rhs: Vec<f64> = grid.points.iter().flat_map(|_| u).collect();
        let f = m.solve(&rhs).unwrap();
        let sources: Vec<PointForce> = grid
            .points
            .iter()
            .enumerate()
            .map(|(k, p)| PointForce {
                position: *p,
                force: [f[3 * k], f[3 * k + 1], f[3 * k + 2]],
                blob: eps,
            })
            .collect();
        let total: f64 = sources.iter().map(|p| p.force[0]).sum();
        let drag = 6.0 * std::f64::consts::PI * mu * a * u[0];
        assert!(
            (total / drag - 1.0).abs() < 0.02,
            "force {total} against 6 pi mu a U {drag}"
        );
        let speed = (u[0] * u[0] + u[2] * u[2]).sqrt();
        for (r, tol) in [(1.5, 0.03), (2.0, 0.015), (3.0, 0.015)] {
            for dir in [[1.0, 0.0, 0.0], [0.0, 0.6, 0.8], [0.48, -0.6, 0.64]] {
                let x = dir.map(|d: f64| d * r * a);
                let got = flow_velocity(mu, &Domain::Unbounded, &sources, x);
                let want = stokes_sphere(a, u, x);
                let err = (0..3).map(|i| (got[i] - want[i]).abs()).fold(0.0, f64::max);
                assert!(
                    err < tol * speed,
                    "r = {r} a, dir {dir:?}: {got:?} against {want:?}"
                );
            }
        }
    }

    /// No slip, exactly: on a bent sheet translating rigidly at U, the flow evaluated at every
    /// surface point (mirror partners included) is U. This holds to the solve's round-off
    /// because `F = M^-1 U` and the evaluation sums the same kernel blocks `M` is built from
    /// (uniform grid: one blob). Half a length below the sheet the fluid moves the same way but
    /// slower (the flow decays away from the sheet). Checked on the unbounded sheet and on the
    /// one-sided (floating) sheet below the surface.
    #[test]
    fn flow_at_the_surface_points_is_the_sheet_velocity() {
        let (length, width, n) = (2.2e-3, 2.1e-3, 17);
        let s: Vec<f64> = (0..n).map(|i| length * i as f64 / (n - 1) as f64).collect();
        let theta: Vec<f64> = s
            .iter()
            .map(|&si| 0.3 * (6.0 * si / length).sin())
            .collect();
        let (mut x, mut z) = (vec![0.0; n], vec![-0.4e-3; n]);
        for i in 1..n {
            let t = 0.5 * (theta[i] + theta[i - 1]);
            x[i] = x[i - 1] + (s[i] - s[i - 1]) * t.cos();
            z[i] = z[i - 1] + (s[i] - s[i - 1]) * t.sin();
        }
        let u = [3e-4, -1e-4];
        for floating in [false, true] {
            let sheet = StokesletSheet::rectangle(
                length,
                width,
                16,
                6,
                1e-3,
                BlobRule::default(),
                Domain::Unbounded,
            );
            let sheet = if floating { sheet.one_sided() } else { sheet };
            let mut eval = FlowEvaluator {
                sheet,
                s: s.clone(),
                floating,
            };
            let state = SheetState {
                time: 0.0,
                x: x.clone(),
                z: z.clone(),
                theta: theta.clone(),
                vx: vec![u[0]; n],
                vz: vec![u[1]; n],
            };
            let positions: Vec<[f64; 3]> = {
                let f = eval.frame(&state, &[]).unwrap();
                f.sources.iter().map(|p| p.position).collect()
            };
            assert_eq!(positions.len(), 16 * 6);
            let flow = eval.frame(&state, &positions).unwrap();
            for (p, v) in positions.iter().zip(&flow.velocity) {
                let err = (v[0] - u[0]).abs().max(v[1].abs()).max((v[2] - u[1]).abs());
                assert!(
                    err < 1e-9 * u[0],
                    "floating {floating}: at {p:?} the flow is {v:?}"
                );
            }
            let far = eval
                .frame(&state, &[[0.5 * length, 0.0, -0.4e-3 - 0.5 * length]])
                .unwrap();
            assert!(far.velocity[0][0] > 0.0 && far.velocity[0][0] < u[0]);
        }
    }

    #[test]
    fn last_period_takes_the_frames_after_t_end_minus_t() {
        let t: Vec<f64> = (0..=30).map(|k| k as f64 * 0.1).collect();
        assert_eq!(last_period(&t, 1.0).unwrap(), (21..=30).collect::<Vec<_>>());
        assert!(last_period(&t[..5], 1.0).is_none());
    }

    #[test]
    fn plane_grid_is_row_major_in_the_first_axis() {
        let g = PlaneGrid {
            fixed: (Axis::Y, 0.5),
            first: (Axis::X, vec![0.0, 1.0, 2.0]),
            second: (Axis::Z, vec![-1.0, 1.0]),
        };
        let p = g.points();
        assert_eq!(p.len(), 6);
        assert_eq!(p[1], [1.0, 0.5, -1.0]);
        assert_eq!(p[3], [0.0, 0.5, 1.0]);
    }
}
