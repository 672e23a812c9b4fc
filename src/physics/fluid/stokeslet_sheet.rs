//! The sheet as a surface of regularized Stokeslets driven by its centreline.
//!
//! **Geometry.** The sheet's reference surface is flat: a point at `(s, y)` (arc length, across
//! width; a [`SurfaceGrid`] with `x = s`) sits at `(x(s), y, z(s))` on the deformed sheet: the
//! sheet does not bend across its width and has zero thickness (its mid-surface carries the
//! forces, i.e. the jump of traction between its two faces). `x(s), z(s)` come from the Hermite
//! interpolant of the rod nodes ([`Centreline`]).
//!
//! **Kinematics.** The surface velocity is the centreline velocity `(vx(s), 0, vz(s))`
//! (no-slip); the tangent rate `omega` enters through the Hermite interpolation between nodes.
//!
//! **Forces.** The point forces `F_k` on the fluid solve `M F = U` with the regularized-Stokeslet
//! mobility `M` ([`DenseMobility::regularized_stokeslets`], blob `eps` from [`BlobRule`]; on a
//! grid of unequal cells, e.g. the cosine grid, one blob per point tied to its cell,
//! [`BlobRule::local_blobs`] and [`DenseMobility::regularized_stokeslets_local`]). The line
//! force on the sheet at station `s` (the points sharing that `s`) is `-sum_k F_k / ds`.
//!
//! **Floating sheet** ([`Domain::BelowFreeSurface`]): the water fills `z < level` under a flat
//! free surface with zero shear stress (mirror images, see [`super::stokeslet`]). A point closer
//! to the plane than `min_depth` (default: one blob size) is moved down to `level - min_depth`
//! before the mobility is built -- at the plane itself a vertical force would drive no flow and
//! the vertical velocity could not be imposed. So: horizontal motion of a sheet lying in the
//! surface is modelled exactly as a flat free-slip surface allows (drag about half that of the
//! same sheet deep under water); vertical motion of the surface itself (meniscus and waves) is not
//! modelled by the fluid -- the interface terms (buoyancy, surface tension) carry it.
//! Measured consequence (`magsheet compare-fluids`, 48x12): for broadside motion the sheet one
//! blob below an impermeable flat surface squeezes the thin film above it, and the vertical drag
//! is ~33 times the unbounded one (xi_n/mu = 278 vs 8.5 for the 2.2 x 2.1 mm sheet). That is the
//! physics of a rigid lid, not of a sheet floating in a deformable surface. For the floating
//! sheet use [`StokesletSheet::one_sided`] instead: the unbounded-fluid forces halved, exact for
//! in-plane motion of a sheet lying in a flat free-slip surface (mirror symmetry) and the same
//! one-sided estimate for normal motion as the half-space resistive-force theory.
use faer::Mat;

use super::line_force::{Centreline, CentrelineError, CentrelineRates, LineForce};
use super::mobility::{DenseMobility, FactorizedMobility, MobilityError};
use super::stokeslet::{Domain, RegularizedStokeslet};
use super::surface_grid::{BlobRule, SurfaceGrid};
use crate::mesh::SurfaceMesh;

/// Why the Stokeslet sheet could not produce forces.
#[derive(thiserror::Error, Debug, Clone, PartialEq)]
pub enum StokesletSheetError {
    /// Bad centreline input.
    #[error("Stokeslet sheet: bad centreline")]
    Centreline(#[from] CentrelineError),
    /// Mobility assembly or factorization failed.
    #[error("Stokeslet sheet: mobility")]
    Mobility(#[from] MobilityError),
    /// `line_force_for` before `update_geometry`.
    #[error("Stokeslet sheet: no geometry yet (call update_geometry first)")]
    NoGeometry,
    /// The reference mesh is not a flat sheet in z = 0 starting at s = 0.
    #[error("Stokeslet sheet: reference mesh {0}")]
    BadReference(String),
    /// The centreline is shorter/longer than the reference surface.
    #[error(
        "Stokeslet sheet: centreline length {centreline} m differs from the sheet's {sheet} m"
    )]
    LengthMismatch {
        /// Length of the reference surface.
        sheet: f64,
        /// Length of the centreline.
        centreline: f64,
    },
}

struct Geometry {
    s_nodes: Vec<f64>,
    /// Hermite interpolation of every surface point: (node, [[d vx],[d vz],[d omega]] weights).
    interp: Vec<[(usize, [[f64; 2]; 3]); 2]>,
    factor: FactorizedMobility,
    clamped: usize,
}

/// Regularized-Stokeslet model of the sheet surface.
pub struct StokesletSheet {
    reference: SurfaceGrid,
    length: f64,
    kernel: RegularizedStokeslet,
    /// Per-point blobs ([`BlobRule::local_blobs`]) on a grid of unequal cells; `None` on equal
    /// cells (one blob, `kernel.blob`).
    local_blobs: Option<Vec<f64>>,
    domain: Domain,
    min_depth: f64,
    stations: Vec<f64>,
    station_ds: Vec<f64>,
    station_of: Vec<usize>,
    force_scale: f64,
    geometry: Option<Geometry>,
}

impl std::fmt::Debug for StokesletSheet {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("StokesletSheet")
            .field("points", &self.reference.len())
            .field("length", &self.length)
            .field("kernel", &self.kernel)
            .field("domain", &self.domain)
            .field("min_depth", &self.min_depth)
            .finish()
    }
}

impl StokesletSheet {
    /// A sheet `length x width` on an `n_length x n_width` cell-centred grid.
    pub fn rectangle(
        length: f64,
        width: f64,
        n_length: usize,
        n_width: usize,
        viscosity: f64,
        blob: BlobRule,
        domain: Domain,
    ) -> Self {
        Self::from_mesh(
            &SurfaceMesh::rectangle(length, width, n_length, n_width),
            viscosity,
            blob,
            domain,
        )
        .expect("the rectangle is a valid reference sheet")
    }

    /// A sheet from a reference mesh in z = 0 (x = arc length from 0, y across the width), e.g.
    /// read from `meshes/*.msh`. Stations are the distinct cell-centroid arc lengths.
    pub fn from_mesh(
        mesh: &SurfaceMesh,
        viscosity: f64,
        blob: BlobRule,
        domain: Domain,
    ) -> Result<Self, StokesletSheetError> {
        let (lo, hi) = mesh.bounding_box();
        if mesh.cells.is_empty() {
            return Err(StokesletSheetError::BadReference("has no cells".into()));
        }
        if lo[2].abs() > 1e-12 * (hi[0] - lo[0]) || hi[2].abs() > 1e-12 * (hi[0] - lo[0]) {
            return Err(StokesletSheetError::BadReference(format!(
                "is not flat in z = 0 (z from {} to {})",
                lo[2], hi[2]
            )));
        }
        if lo[0].abs() > 1e-12 * (hi[0] - lo[0]) {
            return Err(StokesletSheetError::BadReference(format!(
                "must start at x = s = 0, starts at {}",
                lo[0]
            )));
        }
        let length = hi[0];
        let width = hi[1] - lo[1];
        let reference = SurfaceGrid::from_mesh(mesh);
        let kernel = RegularizedStokeslet {
            viscosity,
            blob: blob.blob(&reference),
        };
        // Group points into stations by arc length.
        let tol = 1e-9 * length;
        let mut order: Vec<usize> = (0..reference.len()).collect();
        order.sort_by(|&a, &b| reference.points[a][0].total_cmp(&reference.points[b][0]));
        let mut stations: Vec<f64> = Vec::new();
        let mut area: Vec<f64> = Vec::new();
        let mut station_of = vec![0; reference.len()];
        for &k in &order {
            let s = reference.points[k][0];
            if stations.last().is_none_or(|&last| s - last > tol) {
                stations.push(s);
                area.push(0.0);
            }
            let st = stations.len() - 1;
            station_of[k] = st;
            area[st] += reference.weights[k];
        }
        let station_ds = area.iter().map(|a| a / width).collect();
        let local_blobs =
            (!reference.has_equal_weights(1e-9)).then(|| blob.local_blobs(&reference));
        Ok(Self {
            min_depth: kernel.blob,
            local_blobs,
            reference,
            length,
            kernel,
            domain,
            stations,
            station_ds,
            station_of,
            force_scale: 1.0,
            geometry: None,
        })
    }

    /// The floating sheet as half of the unbounded problem: forces are halved (use with
    /// [`Domain::Unbounded`]). Exact for motion in the plane of a flat free-slip surface that
    /// the sheet lies in; a one-sided estimate for motion normal to it.
    pub fn one_sided(mut self) -> Self {
        self.force_scale = 0.5;
        self
    }

    /// Sets the minimum depth below a free surface (default: the blob size).
    pub fn with_min_depth(mut self, min_depth: f64) -> Self {
        self.min_depth = min_depth;
        self
    }

    /// The kernel (viscosity and blob size).
    pub fn kernel(&self) -> RegularizedStokeslet {
        self.kernel
    }

    /// Arc lengths of the stations (distinct point arc lengths, from 0), m.
    pub fn stations(&self) -> &[f64] {
        &self.stations
    }

    /// Number of surface points.
    pub fn points(&self) -> usize {
        self.reference.len()
    }

    /// Length of the reference sheet, m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Number of points moved down to `min_depth` below the free surface in the last geometry
    /// update (0 in unbounded fluid).
    pub fn clamped_points(&self) -> usize {
        self.geometry.as_ref().map_or(0, |g| g.clamped)
    }

    /// Places the surface points on the centreline, assembles the mobility and factorizes it.
    /// Call again whenever the shape changes (e.g. once per Jacobian update).
    pub fn update_geometry(&mut self, c: &Centreline<'_>) -> Result<(), StokesletSheetError> {
        c.validate()?;
        let len = c.length();
        if (len - self.length).abs() > 1e-6 * self.length {
            return Err(StokesletSheetError::LengthMismatch {
                sheet: self.length,
                centreline: len,
            });
        }
        let mut clamped = 0;
        let mut points = Vec::with_capacity(self.reference.len());
        let mut interp = Vec::with_capacity(self.reference.len());
        for p in &self.reference.points {
            let s = c.s[0] + p[0];
            let xz = c.position(s);
            let mut z = xz[1];
            if let Domain::BelowFreeSurface { level } = self.domain {
                if z > level - self.min_depth {
                    z = level - self.min_depth;
                    clamped += 1;
                }
            }
            points.push([xz[0], p[1], z]);
            interp.push(c.velocity_derivatives(s));
        }
        let m = match &self.local_blobs {
            None => DenseMobility::regularized_stokeslets(&points, &self.kernel, &self.domain)?,
            Some(blobs) => DenseMobility::regularized_stokeslets_local(
                &points,
                blobs,
                self.kernel.viscosity,
                &self.domain,
            )?,
        };
        let factor = m.factorize()?;
        self.geometry = Some(Geometry {
            s_nodes: c.s.to_vec(),
            interp,
            factor,
            clamped,
        });
        Ok(())
    }

    /// Surface velocities `[u_0x, u_0y, u_0z, ...]` from node rates.
    fn surface_velocities(&self, g: &Geometry, r: &CentrelineRates<'_>) -> Vec<f64> {
        let mut u = vec![0.0; 3 * self.reference.len()];
        for (k, w) in g.interp.iter().enumerate() {
            for (node, d) in w {
                let rates = [r.vx[*node], r.vz[*node], r.omega[*node]];
                for (q, rate) in rates.iter().enumerate() {
                    u[3 * k] += d[q][0] * rate;
                    u[3 * k + 2] += d[q][1] * rate;
                }
            }
        }
        u
    }

    /// Line force on the sheet for node rates, at the current geometry (reuses the
    /// factorization).
    pub fn line_force_for(
        &self,
        r: &CentrelineRates<'_>,
    ) -> Result<LineForce, StokesletSheetError> {
        let g = self
            .geometry
            .as_ref()
            .ok_or(StokesletSheetError::NoGeometry)?;
        r.validate(g.s_nodes.len())?;
        let mut f = self.surface_velocities(g, r);
        g.factor.solve_in_place(&mut f)?;
        Ok(self.collect(&f))
    }

    fn collect(&self, f: &[f64]) -> LineForce {
        let ns = self.stations.len();
        let mut fx = vec![0.0; ns];
        let mut fz = vec![0.0; ns];
        for k in 0..self.reference.len() {
            let st = self.station_of[k];
            fx[st] -= self.force_scale * f[3 * k] / self.station_ds[st];
            fz[st] -= self.force_scale * f[3 * k + 2] / self.station_ds[st];
        }
        LineForce {
            s: self.stations.clone(),
            ds: self.station_ds.clone(),
            fx,
            fz,
        }
    }

    /// Updates the geometry and returns the line force: `StokesletSheet::line_force(s, x, z,
    /// theta, vx, vz, omega)` in one call (arrays at the rod nodes).
    #[allow(clippy::too_many_arguments)]
    pub fn line_force(
        &mut self,
        s: &[f64],
        x: &[f64],
        z: &[f64],
        theta: &[f64],
        vx: &[f64],
        vz: &[f64],
        omega: &[f64],
    ) -> Result<LineForce, StokesletSheetError> {
        self.update_geometry(&Centreline { s, x, z, theta })?;
        self.line_force_for(&CentrelineRates { vx, vz, omega })
    }

    /// The linear map from node rates to nodal loads at the current geometry: a
    /// `2n x 3n` matrix `R` (n rod nodes) with loads `[Fx_0..Fx_{n-1}, Fz_0..Fz_{n-1}] =
    /// R [vx_0..vx_{n-1}, vz_0.., omega_0..]` (loads as in [`LineForce::nodal_loads`]). This is
    /// the fluid block of the DAE Jacobian with respect to the rates; it costs `3n` solves.
    pub fn nodal_resistance(&self) -> Result<Mat<f64>, StokesletSheetError> {
        let g = self
            .geometry
            .as_ref()
            .ok_or(StokesletSheetError::NoGeometry)?;
        super::line_force::rate_to_load_matrix(
            &g.interp,
            &g.s_nodes,
            3,
            2,
            |rhs| {
                g.factor
                    .solve_columns_in_place(rhs)
                    .map_err(StokesletSheetError::from)
            },
            |f| self.collect(f),
        )
    }

    /// The symmetric (Galerkin) nodal resistance: surface velocities interpolated LINEARLY
    /// between the nodes (hat functions phi_k, no tangent-rate term) and the point forces
    /// lumped on the nodes by the same hat functions, so `R = -c H^T M^-1 H` (c = 1, or 1/2
    /// one-sided) with `H` the hat-function interpolation. As `M` is symmetric positive
    /// definite, `R` is symmetric negative semi-definite: the fluid only dissipates (the
    /// Hermite form of [`StokesletSheet::nodal_resistance`] is not symmetric and has slightly
    /// non-dissipative modes on fine rods). Same `2n x 3n` layout; the omega columns are zero.
    pub fn galerkin_resistance(&self) -> Result<Mat<f64>, StokesletSheetError> {
        let g = self
            .geometry
            .as_ref()
            .ok_or(StokesletSheetError::NoGeometry)?;
        let sn = &g.s_nodes;
        let n = sn.len();
        let np = self.reference.len();
        let hats: Vec<(usize, f64)> = self
            .reference
            .points
            .iter()
            .map(|p| {
                let sk = (sn[0] + p[0]).clamp(sn[0], sn[n - 1]);
                let i = (sn.partition_point(|&v| v <= sk).max(1) - 1).min(n - 2);
                (i, (sk - sn[i]) / (sn[i + 1] - sn[i]))
            })
            .collect();
        let mut rhs = Mat::<f64>::zeros(3 * np, 2 * n);
        for (k, &(i, u)) in hats.iter().enumerate() {
            for q in 0..2 {
                rhs[(3 * k + 2 * q, q * n + i)] += 1.0 - u;
                rhs[(3 * k + 2 * q, q * n + i + 1)] += u;
            }
        }
        g.factor.solve_columns_in_place(&mut rhs)?;
        let mut out = Mat::<f64>::zeros(2 * n, 3 * n);
        for col in 0..2 * n {
            for (k, &(i, u)) in hats.iter().enumerate() {
                for q in 0..2 {
                    let f = self.force_scale * rhs[(3 * k + 2 * q, col)];
                    out[(q * n + i, col)] -= (1.0 - u) * f;
                    out[(q * n + i + 1, col)] -= u * f;
                }
            }
        }
        Ok(out)
    }
}
