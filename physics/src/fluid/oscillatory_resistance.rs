//! The 6x6 impedance of a rigid body oscillating in a liquid (linear unsteady Stokes flow in
//! 3-D), from a boundary integral of unsteady Stokeslets over its surface.
//!
//! **Representation.** The velocity of the liquid is a single layer over the body surface `S`,
//! `u(x) = int_S G(x - y) q(y) dA_y`, with the unsteady Stokeslet `G` of
//! [`super::unsteady_stokeslet`] (time factor `e^{i omega t}`) and `q` the density of force on the
//! fluid. The same integral defines a flow inside a closed surface, with the same velocity on `S`;
//! `q` is the jump of traction across `S`. Integrating `i omega rho u = div sigma + q delta_S`
//! over a thin pillbox across `S` (`n` the outward normal) gives `q = -(sigma_out - sigma_in) n`.
//!
//! **Discretization.** One point per surface cell (its centroid `x_k`, area `A_k`, size
//! `h_k = sqrt(A_k)`), the point force `F_k = q_k A_k` (constant traction on the cell), and the
//! mobility `M_jk` (velocity at `x_j` per force of cell `k`), built column by column:
//!
//! - **Zero and very low frequency** (`|lambda| h_max <= 0.02`, `|lambda| = sqrt(omega / nu)`,
//!   `h_max` the largest `sqrt(A_k)`): `M_jk = S_eps(x_j - x_k) + C(x_j - x_k)`, `S_eps` the
//!   regularized steady Stokeslet of the existing solver (blob per point `eps_k = c sqrt(A_k)`,
//!   pairs with `sqrt(eps_j eps_k)`, [`DenseMobility::regularized_stokeslets_local`]) and
//!   `C = G - G_steady` the bounded correction. At `omega = 0`, `C = 0` and the matrix is the
//!   steady solver's exactly.
//! - **Otherwise: constant-traction panels, the whole singular kernel integrated over each
//!   source cell, no blob.** Near the source `G = S + C` is much smaller than either part
//!   (`G ~ S / (|lambda| r)^2` beyond the Stokes layer), so a blob's relative change of `S`,
//!   `O(eps^2 / r^2)`, is an `O((|lambda| eps)^2)` error of `G` at every distance: the earlier
//!   near field of `n x n` blob sub-cells (`|lambda| eps ~ 1/8` on every grid) left the sphere's
//!   damping +15 % at beta = 10 on every grid. Now: the own cell exactly (`self_panel`:
//!   Gauss-Legendre in polar coordinates about `x_k`, where `r G` is smooth; more points in `t`
//!   for a side long against its distance), the cells within eight cell diameters or
//!   `near_radius` (where the exponential part has not decayed) by an `m x m` Gauss-Legendre
//!   product rule on the cell, `m` from the target's gap to the cell and `|lambda| h`
//!   (`near_rule_points`: below 1e-7 for the `1/r` part, 1e-8 for the exponential), the rest by
//!   the point value of `G`. The unit tests check the self cell against the plane's zero
//!   integral of `G_zz` (a cancellation to `1/(|lambda| L)^2`) and the product rule against
//!   twice its points.
//! - **Modulated panels** ([`OscillatingBody::modulated_point_forces`], the travelling-wave
//!   solve): the traction on cell `k` is `q_k e^{-i k (y_x - x_k,x)}`, the wave's phase carried
//!   inside the cell, so the plane sheet's traction `q_0 e^{-i k x}` is represented exactly.
//!   Without it the damping of a wave at `|lambda| / k >> 1` is the small part of a cancellation
//!   (the plane sheet's `Z` is `2 i omega rho / k` plus a damping `k / |lambda|` smaller): the
//!   piecewise-constant phase cost +17 % at `|lambda| / k = 5`, +40 % at 10 (12 cells per
//!   wavelength); with it +1.1 % and -0.5 %.
//!
//! **Accuracy and range.** Measured (`tests/validation/fluid_oscillatory.rs`,
//! `physics/examples/solver_convergence.rs`): a sphere against Stokes' closed form,
//! `beta = a sqrt(omega / 2 nu)`: at beta = 10 damping +10.7, +5.2, +1.4 % and added mass -5.7,
//! -2.6, -1.1 % at N = 216, 384, 864 (converging, where the blob sub-cells stayed at +15 to
//! +20 %); at beta = 0.1 to 3 within 1.9 % on N = 384. The plane sheet (3 x 1.5 wavelengths,
//! central quarter, 12 cells per wavelength) at `|lambda| / k` = 2, 5, 10, 20: damping +0.7,
//! +1.1, -0.5, -10 %, added mass -1.7 to -2.6 %. Sheets at `Re_w` up to 1000 need the cells
//! across clustered at the long edges (cosine spacing), where the Stokes layer's edge flow
//! carries much of the damping: a long strip (kW 0.1, Re_w 1000) gives damping / Sader's 0.84,
//! 0.91, 0.914, 0.914 at 16, 24, 32, 40 cosine-spaced cells across, while equal cells drift
//! (0.92, 0.89, 0.88 at 16, 24, 32); the cells along may be many Stokes layers long (0.1 %
//! between 48 and 96 along).
//!
//! **Loads.** For a rigid motion `V = (U, Omega)` (about the origin) the surface velocity is
//! `U + Omega x x_k`; the point forces solve `M F = B V` (`B` the `3N x 6` rigid-motion matrix)
//! with a complex dense LU (faer). The force and torque of the *fluid on the body* are
//! `-B^T F + K V` where `K V` is the load of the enclosed fluid (closed surfaces only): the
//! exterior traction on the body is `int sigma_out n dA = -int q dA + int sigma_in n dA`, and by
//! the divergence theorem `int_S sigma_in n dA = int_V i omega rho u dV` (and the same with
//! `x x`) for the interior flow. For a translation the interior flow is exactly `u = U`,
//! `p = -i omega rho U . x`, so
//!
//! ```text
//!   K V = i omega rho ( V_f U + Omega x (V_f x_c),  V_f x_c x U + J Omega ),
//!   J = int_V (|x|^2 I - x x^T) dV,
//! ```
//!
//! `V_f` the enclosed volume and `x_c` its centroid. The translation columns are exact. For a
//! rotation the interior flow is not rigid at finite frequency (inside a sphere it is
//! `Omega x x j_1(k r) / j_1(k a)`, `k^2 = -lambda^2`, rigid to `O(|lambda a|^2 / 10)`): the rotation
//! columns use the rigid interior, valid for `|lambda| L << 1` (`L` the body size); the interior
//! inertia is itself `|lambda L|^2 / 15` of the steady torque for a sphere, so the error is
//! `O(|lambda L|^4 / 150)` of it. Open surfaces (zero-thickness sheets) enclose nothing: `K = 0`.
//!
//! The impedance is `Z = B^T F_unit - K` (`F_unit` the forces per unit rigid velocity): the
//! load is `-Z V`; `Re Z` is the damping, `Im Z` is `omega` times the added mass. Rows
//! `Fx, Fy, Fz, Tx, Ty, Tz`, columns `Ux, Uy, Uz, Omega_x, Omega_y, Omega_z`.
//!
//! **Half space** ([`Impedance::half_space`]). A sheet lying in the plane `z = 0` of an unbounded
//! liquid: for in-plane motion (`Ux, Uy, Omega_z`) the flow is mirror symmetric about the plane
//! (`u_x, u_y` even, `u_z` odd in `z`), so `u_z = 0` and `d u_x / dz = d u_y / dz = 0` on the
//! plane off the sheet: half of it is the flow under a flat shear-free surface, and the load is
//! half. For normal motion (`Uz, Omega_x, Omega_y`) the flow is antisymmetric (`u_z` even,
//! `u_x, u_y, p` odd), so on the plane `p = 0` and `u_x = u_y = 0`: half of it is the flow under
//! a pressure-release surface with no tangential motion, the high-frequency limit of a free
//! surface without capillarity or gravity; again half the load. The two families do not couple
//! (by the same symmetry), so the half-space impedance is `Z / 2`.
use std::f64::consts::PI;

use faer::{c64, Mat};
use rayon::prelude::*;

use super::mobility::{DenseMobility, MobilityError};
use super::stokeslet::Domain;
use super::surface_grid::{BlobRule, SurfaceGrid};
use super::unsteady_stokeslet::{ComplexBlock, UnsteadyStokeslet};

/// `|lambda| h` above which a cell's column is a panel integral of the whole kernel (module doc).
const PANEL_THRESHOLD: f64 = 0.02;
/// Cell sizes within which the kernel is integrated over the source cell whatever the decay of
/// its exponential part: the midpoint rule on the far field's dipole `1/r^3`, relative error
/// about `(h/r)^2 / 2`, is within 1 % beyond (module doc).
const PRODUCT_RULE_CELLS: f64 = 8.0;
/// The most Gauss-Legendre points along a side of a near cell's product rule.
const MAX_RULE_POINTS: usize = 24;
/// Relative error allowed for the centroid value of the exponential part of the kernel on a
/// far cell (module doc).
const FAR_FIELD_TOLERANCE: f64 = 1e-3;

/// The distance from a cell of size `h` beyond which the kernel is taken at the centroid: the
/// midpoint rule's error on the exponential part of `C`, `(|lambda| h)^2 / 24` of it, times its
/// decay `exp(-|lambda| (r - h) cos(pi/4))`, is below [`FAR_FIELD_TOLERANCE`].
fn near_radius(lambda_abs: f64, h: f64) -> f64 {
    let ratio = ((lambda_abs * h).powi(2) / (24.0 * FAR_FIELD_TOLERANCE)).max(std::f64::consts::E);
    h + ratio.ln() / (lambda_abs * std::f64::consts::FRAC_1_SQRT_2)
}

/// Why an impedance could not be computed.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum OscillatoryResistanceError {
    /// The steady mobility could not be built.
    #[error("oscillatory resistance: steady mobility")]
    Mobility(#[from] MobilityError),
    /// Cells and points do not match.
    #[error("oscillatory resistance: {points} points but {cells} cells")]
    CellCount {
        /// Points of the grid.
        points: usize,
        /// Cells given.
        cells: usize,
    },
    /// A liquid property or the frequency is not positive and finite.
    #[error("oscillatory resistance: {what} = {value} must be finite and {bound}")]
    BadParameter {
        /// Which parameter.
        what: &'static str,
        /// Its value.
        value: f64,
        /// "positive" or "non-negative".
        bound: &'static str,
    },
    /// The prescribed velocities do not have three rows per point.
    #[error("oscillatory resistance: {rows} velocity rows for {points} points (3 per point)")]
    VelocityRows {
        /// Rows given.
        rows: usize,
        /// Points of the grid.
        points: usize,
    },
    /// The complex LU met a zero or non-finite pivot.
    #[error("oscillatory resistance: the mobility is singular (pivot {pivot})")]
    Singular {
        /// Index of the pivot.
        pivot: usize,
    },
}

/// Quadrature points on a cell with their complex (phase-carrying) weights, m^2.
type WeightedPoints = Vec<([f64; 3], c64)>;

/// A flat surface cell by its corners (counter-clockwise seen from outside for closed bodies).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CellShape {
    /// Three corners.
    Triangle([[f64; 3]; 3]),
    /// Four corners, in order around the cell.
    Quad([[f64; 3]; 4]),
}

fn lerp(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [0, 1, 2].map(|d| a[d] + (b[d] - a[d]) * t)
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn triangle_area(a: [f64; 3], b: [f64; 3], c: [f64; 3]) -> f64 {
    let n = cross(
        [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
        [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
    );
    0.5 * (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt()
}

impl CellShape {
    /// The largest distance between two corners.
    pub fn diameter(&self) -> f64 {
        let c = self.corners();
        c.iter()
            .flat_map(|a| c.iter().map(move |b| distance(*a, *b)))
            .fold(0.0, f64::max)
    }

    /// The corners, in order around the cell.
    pub fn corners(&self) -> Vec<[f64; 3]> {
        match self {
            CellShape::Triangle(t) => t.to_vec(),
            CellShape::Quad(q) => q.to_vec(),
        }
    }

    /// The `m x m` Gauss-Legendre product rule over the cell, points with weights summing to
    /// `area`: a quad mapped bilinearly from the unit square `(u, v)` (weight `w_u w_v |y_u x
    /// y_v|`), a triangle `p0 p1 p2` collapsed from it, `y = p0 + s (p1 - p0) + s t (p2 - p1)`
    /// (weight `w_s w_t 2 A s`). Exact for polynomials of degree `2m - 1` in the cell's
    /// coordinates on flat parallelograms and triangles.
    pub fn gauss_points(&self, m: usize, area: f64) -> Vec<([f64; 3], f64)> {
        let rule = gauss_legendre(m.max(1));
        let mut out = Vec::with_capacity(rule.len() * rule.len());
        match *self {
            CellShape::Quad([p0, p1, p2, p3]) => {
                for &(u, wu) in &rule {
                    for &(v, wv) in &rule {
                        let y = lerp(lerp(p0, p1, u), lerp(p3, p2, u), v);
                        let yu = lerp(sub3(p1, p0), sub3(p2, p3), v);
                        let yv = lerp(sub3(p3, p0), sub3(p2, p1), u);
                        out.push((y, wu * wv * norm3(cross(yu, yv))));
                    }
                }
            }
            CellShape::Triangle([p0, p1, p2]) => {
                let twice_area = 2.0 * triangle_area(p0, p1, p2);
                for &(s, ws) in &rule {
                    for &(t, wt) in &rule {
                        let y = [0, 1, 2]
                            .map(|d| p0[d] + s * (p1[d] - p0[d]) + s * t * (p2[d] - p1[d]));
                        out.push((y, ws * wt * twice_area * s));
                    }
                }
            }
        }
        let total: f64 = out.iter().map(|(_, w)| w).sum();
        for (_, w) in &mut out {
            *w *= area / total;
        }
        out
    }
}

fn norm3(a: [f64; 3]) -> f64 {
    (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt()
}

/// Volume, centroid and second moment of the region a closed surface encloses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnclosedVolume {
    /// Volume, m^3.
    pub volume: f64,
    /// Centroid, m.
    pub centroid: [f64; 3],
    /// `int x x^T dV`, m^5.
    pub second_moment: [[f64; 3]; 3],
}

impl EnclosedVolume {
    /// From the triangles of a closed, consistently oriented surface (quads split in two), as
    /// sums over the tetrahedra `(0, a, b, c)`: volume `a . (b x c) / 6`, first moment
    /// `V_t (a + b + c) / 4`, second moment `V_t / 20 (a a^T + b b^T + c c^T + s s^T)`,
    /// `s = a + b + c`. An inward orientation gives a negative volume; all moments are then
    /// negated, so the result does not depend on the orientation.
    pub fn from_triangles(triangles: impl IntoIterator<Item = [[f64; 3]; 3]>) -> Self {
        let (mut v, mut first, mut second) = (0.0, [0.0; 3], [[0.0; 3]; 3]);
        for [a, b, c] in triangles {
            let bc = cross(b, c);
            let vt = (a[0] * bc[0] + a[1] * bc[1] + a[2] * bc[2]) / 6.0;
            let s = [a[0] + b[0] + c[0], a[1] + b[1] + c[1], a[2] + b[2] + c[2]];
            v += vt;
            for i in 0..3 {
                first[i] += vt * s[i] / 4.0;
                for j in 0..3 {
                    second[i][j] +=
                        vt / 20.0 * (a[i] * a[j] + b[i] * b[j] + c[i] * c[j] + s[i] * s[j]);
                }
            }
        }
        let sign = v.signum();
        EnclosedVolume {
            volume: v.abs(),
            centroid: first.map(|m| m / v),
            second_moment: second.map(|row| row.map(|m| m * sign)),
        }
    }
}

/// A rigid body's surface for the oscillatory solver.
#[derive(Debug, Clone, PartialEq)]
pub struct OscillatingBody {
    /// One point per cell (centroid) and its area.
    pub grid: SurfaceGrid,
    /// The cells, in the grid's order.
    pub cells: Vec<CellShape>,
    /// The enclosed fluid of a closed surface; `None` for an open surface (a sheet).
    pub enclosed: Option<EnclosedVolume>,
    /// Blob size rule of the regularized steady part.
    pub blob_rule: BlobRule,
}

/// The liquid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Liquid {
    /// Density rho, kg/m^3.
    pub density: f64,
    /// Dynamic viscosity mu, Pa s.
    pub viscosity: f64,
}

/// The 6x6 impedance at one frequency (module doc).
#[derive(Debug, Clone, PartialEq)]
pub struct Impedance {
    /// Angular frequency, rad/s.
    pub omega: f64,
    /// `Z[row][col]`, rows `F, T`, columns `U, Omega` (SI: N s/m, N s, N m s).
    pub z: [[c64; 6]; 6],
    /// `|lambda| = sqrt(omega / nu)`, 1/m.
    pub lambda_abs: f64,
    /// The most Gauss-Legendre points along a near cell's side (0: the low-frequency regime).
    pub max_rule_points: usize,
}

/// The point forces of [`OscillatingBody::point_forces`].
#[derive(Debug, Clone)]
pub struct PointForces {
    /// `3N x m`: the force on the liquid at each point, one column per prescribed velocity.
    pub forces: Mat<c64>,
    /// `|lambda| = sqrt(omega / nu)`, 1/m.
    pub lambda_abs: f64,
    /// The most Gauss-Legendre points along a near cell's side (0: the low-frequency regime).
    pub max_rule_points: usize,
}

impl Impedance {
    /// The half-space impedance of a sheet lying in the plane z = 0 (module doc): `Z / 2`. The
    /// caller checks that the surface lies in that plane.
    pub fn half_space(&self) -> Impedance {
        let mut out = self.clone();
        for v in out.z.iter_mut().flatten() {
            *v *= 0.5;
        }
        out
    }
}

fn check(what: &'static str, value: f64, positive: bool) -> Result<(), OscillatoryResistanceError> {
    let ok = value.is_finite() && if positive { value > 0.0 } else { value >= 0.0 };
    if ok {
        Ok(())
    } else {
        Err(OscillatoryResistanceError::BadParameter {
            what,
            value,
            bound: if positive { "positive" } else { "non-negative" },
        })
    }
}

impl OscillatingBody {
    /// The impedance at angular frequency `omega` (rad/s, 0 allowed: the steady resistance).
    pub fn impedance(
        &self,
        liquid: &Liquid,
        omega: f64,
    ) -> Result<Impedance, OscillatoryResistanceError> {
        let rigid = self.rigid_motions();
        let solved = self.point_forces(liquid, omega, &rigid)?;
        let forces = &solved.forces;
        let mut z = [[c64::new(0.0, 0.0); 6]; 6];
        for (r, row) in z.iter_mut().enumerate() {
            for (c, v) in row.iter_mut().enumerate() {
                *v = (0..rigid.nrows())
                    .map(|i| forces[(i, c)] * rigid[(i, r)].re)
                    .sum();
            }
        }
        if let Some(e) = &self.enclosed {
            let k = interior_inertia(e, liquid.density, omega);
            for (row, krow) in z.iter_mut().zip(&k) {
                for (v, kv) in row.iter_mut().zip(krow) {
                    *v -= c64::new(0.0, *kv);
                }
            }
        }
        Ok(Impedance {
            omega,
            z,
            lambda_abs: solved.lambda_abs,
            max_rule_points: solved.max_rule_points,
        })
    }

    /// The point forces on the liquid for prescribed surface velocities: column `c` of
    /// `velocities` (`3N` rows, point `k`'s velocity in rows `3k..3k+3`, time factor
    /// `e^{i omega t}`) gives column `c` of [`PointForces::forces`], the forces `F_k = q_k A_k`
    /// (N per unit of the velocity) that solve `M F = u` (module doc). The load of the liquid on
    /// the body is `-F_k` at each point; a closed surface's interior flow is not removed here
    /// ([`Self::impedance`] does it for rigid motions).
    pub fn point_forces(
        &self,
        liquid: &Liquid,
        omega: f64,
        velocities: &Mat<c64>,
    ) -> Result<PointForces, OscillatoryResistanceError> {
        self.modulated_point_forces(liquid, omega, velocities, 0.0)
    }

    /// [`Self::point_forces`] with the traction on each cell modulated by the phase of a wave of
    /// wavenumber `wavenumber` along `x`, `q(y) = q_k e^{-i k (y_x - x_k,x)}` (module doc,
    /// "Modulated panels"); `F_k = q_k A_k` is the force the centroid's traction gives the cell.
    /// `wavenumber = 0` is [`Self::point_forces`].
    pub fn modulated_point_forces(
        &self,
        liquid: &Liquid,
        omega: f64,
        velocities: &Mat<c64>,
        wavenumber: f64,
    ) -> Result<PointForces, OscillatoryResistanceError> {
        check("density", liquid.density, true)?;
        check("viscosity", liquid.viscosity, true)?;
        check("angular frequency", omega, false)?;
        check("wavenumber", wavenumber.abs(), false)?;
        if velocities.nrows() != 3 * self.grid.len() {
            return Err(OscillatoryResistanceError::VelocityRows {
                rows: velocities.nrows(),
                points: self.grid.len(),
            });
        }
        let (mobility, max_rule_points) = self.mobility(liquid, omega, wavenumber)?;
        let kernel = UnsteadyStokeslet::new(liquid.density, liquid.viscosity, omega);
        let lu = mobility.partial_piv_lu();
        let u = lu.U();
        if let Some(pivot) =
            (0..u.nrows()).find(|&i| u[(i, i)].norm() == 0.0 || !u[(i, i)].norm().is_finite())
        {
            return Err(OscillatoryResistanceError::Singular { pivot });
        }
        Ok(PointForces {
            forces: faer::linalg::solvers::Solve::solve(&lu, velocities),
            lambda_abs: kernel.lambda.norm(),
            max_rule_points,
        })
    }

    /// The `3N x 6` rigid-motion matrix: column `c < 3` the translation `e_c`, column `3 + c`
    /// the rotation `e_c x x_k` about the origin.
    fn rigid_motions(&self) -> Mat<c64> {
        let pts = &self.grid.points;
        Mat::from_fn(3 * pts.len(), 6, |i, c| {
            let (k, r) = (i / 3, i % 3);
            let mut e = [0.0; 3];
            e[c % 3] = 1.0;
            let v = if c < 3 { e[r] } else { cross(e, pts[k])[r] };
            c64::new(v, 0.0)
        })
    }

    /// The complex mobility (module doc: the steady regularized part plus the correction, or
    /// panel integrals of the whole kernel, their traction modulated by `e^{-i k (y_x - x_k,x)}`,
    /// `k = wavenumber`) and the most Gauss points along a near cell's side.
    fn mobility(
        &self,
        liquid: &Liquid,
        omega: f64,
        wavenumber: f64,
    ) -> Result<(Mat<c64>, usize), OscillatoryResistanceError> {
        let grid = &self.grid;
        if self.cells.len() != grid.len() {
            return Err(OscillatoryResistanceError::CellCount {
                points: grid.len(),
                cells: self.cells.len(),
            });
        }
        let blobs = self.blob_rule.local_blobs(grid);
        let steady = DenseMobility::regularized_stokeslets_local(
            &grid.points,
            &blobs,
            liquid.viscosity,
            &Domain::Unbounded,
        )?;
        let steady = steady.matrix();
        let n = steady.nrows();
        let mut m = Mat::<c64>::from_fn(n, n, |i, j| c64::new(steady[(i, j)], 0.0));
        if omega == 0.0 {
            return Ok((m, 0));
        }
        let kernel = UnsteadyStokeslet::new(liquid.density, liquid.viscosity, omega);
        let lam = kernel.lambda.norm();
        let largest = grid.weights.iter().fold(0.0f64, |m, a| m.max(a.sqrt()));
        let panels = lam * largest > PANEL_THRESHOLD;
        let mut cols: Vec<_> = m.col_iter_mut().collect();
        let most_points = std::sync::atomic::AtomicUsize::new(0);
        cols.par_chunks_mut(3).enumerate().for_each(|(k, chunk)| {
            let (cell, xk, area) = (&self.cells[k], grid.points[k], grid.weights[k]);
            let size = cell.diameter();
            let near = near_radius(lam, size).max(PRODUCT_RULE_CELLS * size);
            let mut rules: Vec<Option<WeightedPoints>> = vec![None; MAX_RULE_POINTS + 1];
            let phase = |y: [f64; 3]| c64::from_polar(1.0, -wavenumber * (y[0] - xk[0]));
            for (j, xj) in grid.points.iter().enumerate() {
                let d = sub3(*xj, xk);
                let (b, replace) = if !panels {
                    (kernel.correction(d), false)
                } else if j == k {
                    (self_panel(&kernel, cell, xk, area, &phase), true)
                } else if norm3(d) < near {
                    let points = near_rule_points(lam, size, gap_to_cell(*xj, cell));
                    most_points.fetch_max(points, std::sync::atomic::Ordering::Relaxed);
                    let rule = rules[points].get_or_insert_with(|| {
                        let plain = cell.gauss_points(points, area);
                        plain.into_iter().map(|(y, w)| (y, phase(y) * w)).collect()
                    });
                    (panel_average(&kernel, *xj, rule, area), true)
                } else {
                    // far from a panel column: the singular kernel, no blob (module doc)
                    (kernel.tensor(d), true)
                };
                for (c, col) in chunk.iter_mut().enumerate() {
                    for r in 0..3 {
                        if replace {
                            col[3 * j + r] = b[r][c];
                        } else {
                            col[3 * j + r] += b[r][c];
                        }
                    }
                }
            }
        });
        let max_rule_points = most_points.into_inner();
        Ok((m, max_rule_points))
    }
}

fn sub3(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn distance(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = sub3(a, b);
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt()
}

/// Gauss-Legendre nodes and weights on `[0, 1]` (`m` points; Newton on `P_m` from the
/// Chebyshev guesses, to round-off).
pub(crate) fn gauss_legendre(m: usize) -> Vec<(f64, f64)> {
    (0..m)
        .map(|i| {
            let mut x = (PI * (i as f64 + 0.75) / (m as f64 + 0.5)).cos();
            let mut dp = 1.0;
            for _ in 0..100 {
                let (mut p0, mut p1) = (1.0, x);
                for k in 2..=m {
                    let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                    p0 = p1;
                    p1 = p2;
                }
                dp = m as f64 * (x * p1 - p0) / (x * x - 1.0);
                let step = p1 / dp;
                x -= step;
                if step.abs() < 1e-16 {
                    break;
                }
            }
            let w = 2.0 / ((1.0 - x * x) * dp * dp);
            (0.5 * (1.0 - x), 0.5 * w)
        })
        .collect()
}

/// `(1/A) int_cell G(x_c - y) dA_y` for the cell's own point `x_c` (inside it): the cell cut
/// into the triangles `(x_c, p_i, p_(i+1))`, each in the coordinates `y = x_c + s e(t)`,
/// `e(t) = p_i + t (p_(i+1) - p_i) - x_c`, `dA = 2 A_T s ds dt`, where `r G` is smooth
/// (`A(R)`, `B(R)` are entire), so Gauss-Legendre in `s` and `t` converges fast; no blob.
fn self_panel(
    kernel: &UnsteadyStokeslet,
    cell: &CellShape,
    xc: [f64; 3],
    area: f64,
    phase: &dyn Fn([f64; 3]) -> c64,
) -> ComplexBlock {
    let corners = cell.corners();
    let reach = corners.iter().map(|p| distance(*p, xc)).fold(0.0, f64::max);
    let m_s = (8 + (2.0 * kernel.lambda.norm() * reach).ceil() as usize).min(64);
    let rule_s = gauss_legendre(m_s);
    let c = 1.0 / (8.0 * PI * kernel.viscosity);
    let mut out = [[c64::new(0.0, 0.0); 3]; 3];
    for i in 0..corners.len() {
        let (pa, pb) = (corners[i], corners[(i + 1) % corners.len()]);
        let twice_area = 2.0 * triangle_area(xc, pa, pb);
        // a side long against its distance from x_c (an elongated cell) needs more points in t:
        // 1/|e(t)| has its poles at t = t_0 +- i (distance / side)
        let (side, foot) = (distance(pa, pb), twice_area / distance(pa, pb));
        let m_t = ((12.0 * side / (2.0 * foot)).ceil() as usize).clamp(12, 64);
        for &(t, wt) in &gauss_legendre(m_t) {
            let e = sub3(lerp(pa, pb, t), xc);
            let len = distance(e, [0.0; 3]);
            let unit = e.map(|v| v / len);
            for &(s, ws) in &rule_s {
                let (a, b) = super::unsteady_stokeslet::coefficients(kernel.lambda * (s * len));
                // G dA = c [A delta + B e e] / (s len) * 2 A_T s ds dt
                let y = [0, 1, 2].map(|d| xc[d] + s * e[d]);
                let f = phase(y) * (c * twice_area / len * wt * ws / area);
                for (ii, row) in out.iter_mut().enumerate() {
                    for (jj, v) in row.iter_mut().enumerate() {
                        *v += b * f * (unit[ii] * unit[jj]);
                        if ii == jj {
                            *v += a * f;
                        }
                    }
                }
            }
        }
    }
    out
}

/// Gauss-Legendre points per side of a near cell's product rule for the target `x`: enough
/// for the exponential part (`ceil(|lambda| h) + 4`, the error of an `m`-point rule on
/// `e^{-lambda s}` over a cell of size `h` is about `(|lambda| h / 2)^(2m) / (2m)!`, below 1e-8)
/// and for the `1/r` part seen from `x` at the gap `g` beyond the cell's half-size `h/2`: the
/// nearest singularity of `1/|x - y|` on a side through `x` lies at `1 + 2g/h` in the side's
/// coordinate `[-1, 1]`, so the rule converges like `rho^(-2m)`, `rho = 1 + d + sqrt((1 + d)^2 -
/// 1)`, `d = 2g/h`; `2 m ln rho >= 16` makes that below 1e-7.
fn near_rule_points(lambda_abs: f64, size: f64, gap: f64) -> usize {
    let d = 2.0 * gap.max(1e-3 * size) / size;
    let rho = 1.0 + d + ((1.0 + d).powi(2) - 1.0).sqrt();
    let geometric = (8.0 / rho.ln()).ceil() as usize;
    // the exponential part has decayed below 1e-8 of its value at the source beyond this gap
    let decayed = lambda_abs * gap * std::f64::consts::FRAC_1_SQRT_2 > 18.0;
    let exponential = if decayed {
        0
    } else {
        (lambda_abs * size).ceil() as usize + 4
    };
    geometric.max(exponential).clamp(2, MAX_RULE_POINTS)
}

/// The distance from `x` to the nearest side (or corner) of a flat cell: the gap of
/// [`near_rule_points`] for a target outside the cell (its own point is [`self_panel`]'s).
fn gap_to_cell(x: [f64; 3], cell: &CellShape) -> f64 {
    let corners = cell.corners();
    (0..corners.len())
        .map(|i| segment_distance(x, corners[i], corners[(i + 1) % corners.len()]))
        .fold(f64::INFINITY, f64::min)
}

fn segment_distance(x: [f64; 3], a: [f64; 3], b: [f64; 3]) -> f64 {
    let (ab, ax) = (sub3(b, a), sub3(x, a));
    let len2 = ab[0] * ab[0] + ab[1] * ab[1] + ab[2] * ab[2];
    let t = ((ab[0] * ax[0] + ab[1] * ax[1] + ab[2] * ax[2]) / len2).clamp(0.0, 1.0);
    distance(x, lerp(a, b, t))
}

/// The whole singular kernel averaged over a source cell of area `area` seen from a target `x`
/// outside it: `(1/A) int_cell G(x - y) dA_y` by the `m x m` Gauss-Legendre product rule of
/// [`CellShape::gauss_points`], no blob (module doc).
fn panel_average(
    kernel: &UnsteadyStokeslet,
    x: [f64; 3],
    rule: &WeightedPoints,
    area: f64,
) -> ComplexBlock {
    let mut out = [[c64::new(0.0, 0.0); 3]; 3];
    for (y, w) in rule {
        let g = kernel.tensor(sub3(x, *y));
        let f = w / area;
        for (orow, grow) in out.iter_mut().zip(&g) {
            for (o, gv) in orow.iter_mut().zip(grow) {
                *o += *gv * f;
            }
        }
    }
    out
}

/// `omega rho [[V I, -V [x_c]x], [V [x_c]x, J]]` (real; the interior load is `i` times it
/// applied to `V`), `[a]x b = a x b`, `J = tr(Q) I - Q`, `Q = int x x^T dV` (module doc).
pub fn interior_inertia(e: &EnclosedVolume, density: f64, omega: f64) -> [[f64; 6]; 6] {
    let s = omega * density;
    let v = e.volume;
    let xc = e.centroid;
    let skew = [
        [0.0, -xc[2], xc[1]],
        [xc[2], 0.0, -xc[0]],
        [-xc[1], xc[0], 0.0],
    ];
    let q = e.second_moment;
    let tr = q[0][0] + q[1][1] + q[2][2];
    let mut k = [[0.0; 6]; 6];
    for i in 0..3 {
        k[i][i] = s * v;
        for j in 0..3 {
            k[i][3 + j] = -s * v * skew[i][j];
            k[3 + i][j] = s * v * skew[i][j];
            k[3 + i][3 + j] = s * ((i == j) as u8 as f64 * tr - q[i][j]);
        }
    }
    k
}

/// Stokes' impedance of a sphere of radius `a` translating in an unbounded liquid (Stokes 1851;
/// Landau & Lifshitz, Fluid Mechanics, Sec. 24): `6 pi mu a (1 + lambda a + lambda^2 a^2 / 9)`.
pub fn sphere_translation_impedance(liquid: &Liquid, radius: f64, omega: f64) -> c64 {
    let l = UnsteadyStokeslet::new(liquid.density, liquid.viscosity, omega).lambda * radius;
    (l * l / 9.0 + l + 1.0) * (6.0 * PI * liquid.viscosity * radius)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Gauss-Legendre with m points integrates t^k exactly for k < 2m.
    #[test]
    fn gauss_legendre_is_exact_for_polynomials() {
        for m in [1, 5, 12] {
            let rule = gauss_legendre(m);
            for k in 0..2 * m {
                let q: f64 = rule.iter().map(|(x, w)| w * x.powi(k as i32)).sum();
                assert!(
                    (q - 1.0 / (k as f64 + 1.0)).abs() < 1e-14,
                    "m {m} k {k}: {q}"
                );
            }
        }
    }

    /// The product rule covers the cell: weights sum to its area, the weighted mean of the
    /// points is its centroid and `int x^2 dA` is exact (a parallelogram and a triangle, where
    /// the rule is exact for these degrees at m >= 2).
    #[test]
    fn gauss_points_cover_the_cell() {
        let q = CellShape::Quad([
            [0.0, 0.0, 0.0],
            [2.0, 0.0, 0.0],
            [3.0, 1.0, 0.0],
            [1.0, 1.0, 0.0],
        ]);
        let t = CellShape::Triangle([[0.0, 0.0, 1.0], [3.0, 0.0, 1.0], [0.0, 3.0, 1.0]]);
        // int x^2 dA: the parallelogram (0 <= y <= 1, y <= x <= y + 2) int_0^1 ((y + 2)^3 -
        // y^3) / 3 dy = 16/3; the right triangle with legs 3, int_0^3 x^2 (3 - x) dx = 81/12
        for (cell, area, centroid, second) in [
            (q, 2.0, [1.5, 0.5, 0.0], 16.0 / 3.0),
            (t, 4.5, [1.0, 1.0, 1.0], 81.0 / 12.0),
        ] {
            for m in [2, 3, 5] {
                let s = cell.gauss_points(m, area);
                assert_eq!(s.len(), m * m);
                let w: f64 = s.iter().map(|p| p.1).sum();
                assert!((w - area).abs() < 1e-12);
                for (d, want) in centroid.iter().enumerate() {
                    let c: f64 = s.iter().map(|p| p.0[d] * p.1).sum::<f64>() / area;
                    assert!((c - want).abs() < 1e-12, "{cell:?} m {m} d {d}");
                }
                let x2: f64 = s.iter().map(|p| p.0[0] * p.0[0] * p.1).sum();
                assert!((x2 - second).abs() < 1e-12, "{cell:?} m {m}: {x2}");
            }
        }
    }

    /// The in-plane normal kernel integrates to zero over the whole plane (the plane sheet's
    /// `Z_plane -> inf` as `k -> 0`: `G_zz` has the Fourier transform `k / (2 mu q (q + k))`,
    /// [`super::super::travelling_wave`]), so a square cell of side `L >> 1/|lambda|` keeps only
    /// minus its outside, where `G_zz = c A / r = -2 c / (lambda^2 r^3)` to `e^{-|lambda| L
    /// cos(pi/4) / 2}`: `(1/L^2) int_cell G_zz = (2 c / lambda^2) int_outside r^-3 dA / L^2 =
    /// 16 sqrt(2) c / (lambda^2 L^3)` (`int_outside r^-3 = int dtheta / rho(theta) = 8 sqrt(2) /
    /// L`), `c = 1 / (8 pi mu)`. A strong check of the self-cell rule: the result is `1 /
    /// (|lambda| L)^2`, 2.8e-4 here, of either part. The neglected exponential is `e^{-21}
    /// (|lambda| L)^2 ~ 3e-6` of the result: 1e-4 allowed. And a neighbour's product rule
    /// agrees with one of twice the points to its design error, 1e-7 ([`near_rule_points`];
    /// measured 1.4e-8).
    #[test]
    fn self_cell_cancels_the_plane_integral() {
        let k = UnsteadyStokeslet::new(1000.0, 1e-3, 2.0 * PI * 200.0);
        let side = 60.0 / k.lambda.norm();
        let h = side / 2.0;
        let cell = CellShape::Quad([[-h, -h, 0.0], [h, -h, 0.0], [h, h, 0.0], [-h, h, 0.0]]);
        let one = |_: [f64; 3]| c64::new(1.0, 0.0);
        let got = self_panel(&k, &cell, [0.0; 3], side * side, &one)[2][2];
        let c = 1.0 / (8.0 * PI * 1e-3);
        let want = c * 16.0 * 2f64.sqrt() / (k.lambda * k.lambda * side.powi(3));
        assert!((got - want).norm() < 1e-4 * want.norm(), "{got} vs {want}");
        let small = CellShape::Quad([
            [0.0, 0.0, 0.0],
            [3.0 / k.lambda.norm(), 0.0, 0.0],
            [3.0 / k.lambda.norm(), 3.0 / k.lambda.norm(), 0.0],
            [0.0, 3.0 / k.lambda.norm(), 0.0],
        ]);
        let area = 9.0 / k.lambda.norm().powi(2);
        let x = [4.5 / k.lambda.norm(), 1.5 / k.lambda.norm(), 0.0];
        let m = near_rule_points(k.lambda.norm(), small.diameter(), gap_to_cell(x, &small));
        let rule = |m: usize| -> WeightedPoints {
            small
                .gauss_points(m, area)
                .into_iter()
                .map(|(y, w)| (y, c64::new(w, 0.0)))
                .collect()
        };
        let (a, b) = (
            panel_average(&k, x, &rule(m), area)[2][2],
            panel_average(&k, x, &rule(2 * m), area)[2][2],
        );
        assert!((a - b).norm() < 1e-7 * b.norm(), "{a} vs {b} ({m} points)");
    }

    /// The enclosed volume of the unit cube [0,1]^3 (12 triangles, outward) is 1, centroid
    /// (1/2, 1/2, 1/2), second moment 1/3 on the diagonal and 1/4 off it; the inward cube gives
    /// the same.
    #[test]
    fn cube_volume_moments() {
        let corner = |i: usize| [(i & 1) as f64, ((i >> 1) & 1) as f64, ((i >> 2) & 1) as f64];
        // faces as outward quads (corner indices)
        let faces = [
            [0, 2, 3, 1],
            [4, 5, 7, 6],
            [0, 1, 5, 4],
            [2, 6, 7, 3],
            [0, 4, 6, 2],
            [1, 3, 7, 5],
        ];
        let tris: Vec<[[f64; 3]; 3]> = faces
            .iter()
            .flat_map(|f| {
                [
                    [corner(f[0]), corner(f[1]), corner(f[2])],
                    [corner(f[0]), corner(f[2]), corner(f[3])],
                ]
            })
            .collect();
        for flip in [false, true] {
            let t: Vec<_> = tris
                .iter()
                .map(|&[a, b, c]| if flip { [a, c, b] } else { [a, b, c] })
                .collect();
            let e = EnclosedVolume::from_triangles(t);
            assert!((e.volume - 1.0).abs() < 1e-14, "{}", e.volume);
            for i in 0..3 {
                assert!((e.centroid[i] - 0.5).abs() < 1e-14);
                for j in 0..3 {
                    let want = if i == j { 1.0 / 3.0 } else { 0.25 };
                    assert!((e.second_moment[i][j] - want).abs() < 1e-14);
                }
            }
        }
    }
}
