"""A viscous reference for the travelling-wave impedance of a strip, independent of magsheet's
boundary-integral solver: the cross-section problem of an infinitely long strip solved with
scikit-fem (Taylor-Hood P2/P1).

Problem. A strip of width W and zero thickness lies in z = 0, |y| <= W/2, unbounded along x, and
carries the normal velocity w e^{i(omega t - k x)}, uniform across its width. The liquid (density
rho, viscosity mu, nu = mu / rho) fills the space around it and obeys the linear unsteady Stokes
equations

    i omega rho u = -grad p + mu lap u,    div u = 0,    u = (0, 0, w) on the strip.

Every field is u(y, z) e^{-ikx}, so d/dx -> -ik and the problem is 2-D in (y, z) with three
velocity components. Symmetries: u_z is even in z and u_x, u_y, p odd; in y, u_y is odd and the
rest even. The quarter y in [0, R], z in [0, R] carries:

* the strip, z = 0, 0 <= y <= W/2: u = (0, 0, w);
* z = 0, y > W/2: u_x = u_y = 0 (odd and continuous) and zero normal traction
  sigma_zz = -p + 2 mu d_z u_z = 0 (natural; with u_x = u_y = 0 on the plane, div u = 0 gives
  d_z u_z = 0 there, so p = 0: the antisymmetric image);
* y = 0: u_y = 0 and zero shear (natural in the symmetric-gradient form);
* y = R and z = R: u = 0 (R several decay lengths 1/k and Stokes layers, and many W).

Weak form. With the trial field u(y, z) e^{-ikx} and the test field v(y, z) e^{+ikx} (v real), the
integral over a wavelength in x removes x:

    a(u, v) = int [ i omega rho u.v + 2 mu eps(u) : eps~(v) - p div~ v ] dA,
    b(u, q) = -int q div u dA,

eps, div built from D = (-ik, d_y, d_z) on the trial field and eps~, div~ from D~ = (ik, d_y, d_z)
on the test field; a(u, v) = int_boundary (sigma n) . v ds. On z = 0 the outward normal of the
liquid is -e_z, so the residual of the u_z equation at the strip's dofs, summed, is
-int_strip sigma_zz dy = -F_top (the force per length on the quarter strip's upper face, the
discrete reaction, the most accurate way to take a load from a Galerkin solution). sigma_zz is
odd in z, so the lower face carries the same force, and the half y < 0 mirrors: the load per
length on the whole strip is F = 4 F_top, and the impedance Z = -F / w (load = -Z w; Re Z is the
damping per length, Im Z omega times the added mass per length, N s/m^2).

Dimensionless form: lengths in W, mu = rho = 1, so nu = 1, omega = 4 Re_w (Re_w = omega W^2 /
(4 nu), Sader's), k = kW, and Z comes out in units of mu (Z / mu is dimensionless).

Mesh. ``MeshTri.init_tensor`` on node lines graded towards the strip's edge y = W/2 (both sides)
and towards z = 0: the spacing h(d) = min(h0 + a d, h_core) + g max(d - d_core, 0) at the
distance d from the edge line (h0 = ``EDGE_FRACTION`` l, h_core = l / 2 capped at W / 8, l the
viscous length 1 / |q|, q^2 = k^2 + i omega / nu, d_core = max(W, 4 l)), all sizes divided by
the refinement factor s. The edge stress ~ r^-1/2; the geometric part resolves it.

Checks (validation/test_strip_wave_fem.py, bench/strip_wave_fem.py): k = 0 against Sader's strip
(reference_sader.py); two wide strips' difference against the plane sheet 2 mu q (q + k) / k per
area (the edges' excess cancels); refinement in s with the observed order.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from skfem import Basis, BilinearForm, ElementTriP1, ElementTriP2, MeshTri

from reference_sader import gamma_rectangular

EDGE_FRACTION = 1e-3   # first cell at the edge, in viscous lengths (before refinement)
GROWTH = 0.2           # geometric growth of the cells near the edge and the plane
FAR_GROWTH = 0.25      # growth beyond the core region
OUTER_RADIUS_W = 30.0  # the outer wall at least 30 W ...
OUTER_DECAY = 25.0     # ... and 25 decay lengths 1 / Re q, 1 / k away


@dataclass(frozen=True)
class StripWave:
    """A strip's travelling wave in dimensionless form: kW and Re_w (W = mu = rho = 1)."""

    kw: float
    reynolds: float

    @property
    def omega(self) -> float:
        return 4.0 * self.reynolds

    @property
    def q(self) -> complex:
        return np.sqrt(self.kw**2 + 1j * self.omega)

    @property
    def viscous_length(self) -> float:
        return 1.0 / abs(self.q)

    def plane_sheet(self, width: float = 1.0) -> complex:
        """width times the plane sheet's impedance per area 2 mu q (q + k) / k (both faces)."""
        return width * 2.0 * self.q * (self.q + self.kw) / self.kw

    def sader_strip(self) -> complex:
        """Sader's strip Z / mu = (pi/4) rho W^2 omega (Gamma_i + i Gamma_r) / mu
        = pi Re_w (Gamma_i + i Gamma_r) (reference_sader.py), the k -> 0 limit."""
        g = complex(gamma_rectangular(self.reynolds))
        return np.pi * self.reynolds * (g.imag + 1j * g.real)

    def outer_radius(self) -> float:
        decay = 1.0 / min(self.q.real, self.kw) if self.kw > 0 else 0.0
        return max(OUTER_RADIUS_W, OUTER_DECAY * decay)


def graded_nodes(length: float, h0: float, h_core: float, d_core: float,
                 refine: float) -> np.ndarray:
    """Distances 0 = d_0 < ... < d_n = length with the spacing h(d) / refine (module doc):
    the nodes equidistribute int dd / h(d)."""
    d = np.linspace(0.0, length, 200001)
    h = (np.minimum(h0 + GROWTH * d, h_core) + FAR_GROWTH * np.maximum(d - d_core, 0.0)) / refine
    phi = np.concatenate(([0.0], np.cumsum(0.5 * (1 / h[1:] + 1 / h[:-1]) * np.diff(d))))
    n = max(int(np.ceil(phi[-1])), 2)
    return np.interp(np.linspace(0.0, phi[-1], n + 1), phi, d)


def quarter_mesh(wave: StripWave, refine: float = 1.0, width: float = 1.0) -> MeshTri:
    """The quarter y, z in [0, R] for a strip of ``width`` (in W), graded at (width/2, 0)."""
    ell = wave.viscous_length
    h0, h_core = EDGE_FRACTION * ell, min(0.5 * ell, 0.125)
    d_core = max(1.0, 4.0 * ell)
    big_r = wave.outer_radius() + width / 2
    half = width / 2
    inner = half - graded_nodes(half, h0, h_core, d_core, refine)[::-1]
    outer = half + graded_nodes(big_r - half, h0, h_core, d_core, refine)
    y = np.concatenate((inner[:-1], outer))
    z = graded_nodes(big_r, h0, h_core, d_core, refine)
    y[0] = 0.0
    return MeshTri.init_tensor(y, z)


def _scalar_matrices(ub: Basis, pb: Basis):
    """The real building blocks: N[(a, b)] = int d_a(trial) d_b(test) for P2 x P2 with a, b in
    {0 (value), 1 (d_y), 2 (d_z)}, and G[b] = int p d_b(test) (P1 trial, P2 test)."""

    def part(u, a):
        return u if a == 0 else u.grad[a - 1]

    n = {}
    for a in range(3):
        for b in range(3):
            n[(a, b)] = BilinearForm(
                lambda u, v, w, a=a, b=b: part(u, a) * part(v, b)).assemble(ub).tocsr()
    g = [BilinearForm(lambda p, v, w, b=b: p * part(v, b)).assemble(pb, ub).tocsr()
         for b in range(3)]
    return n, g


def _derivative_terms(k: float, component: int, test: bool):
    """D_c (trial: D = (-ik, d_y, d_z)) or D~_c (test: D~ = (ik, d_y, d_z)) as (coefficient,
    kind): kind 0 is the value, 1 d_y, 2 d_z."""
    if component == 0:
        return (1j * k if test else -1j * k), 0
    return 1.0, component


def system_matrix(wave: StripWave, ub: Basis, pb: Basis) -> sp.csr_matrix:
    """The complex block matrix [[A_vv, A_vp], [A_pv, 0]], unknowns (u_x, u_y, u_z, p)."""
    k, omega = wave.kw, wave.omega
    n, g = _scalar_matrices(ub, pb)
    lap = k * k * n[(0, 0)] + n[(1, 1)] + n[(2, 2)]
    blocks = [[None] * 4 for _ in range(4)]
    for b in range(3):          # test component
        for a in range(3):      # trial component
            # 2 mu eps(u):eps~(v) = mu [sum_c D_c u_a D~_c v_a delta_ab + D_b u_a D~_a v_b]
            ct, kt = _derivative_terms(k, b, test=False)   # D_b acting on trial u_a
            cv, kv = _derivative_terms(k, a, test=True)    # D~_a acting on test v_b
            m = ct * cv * n[(kt, kv)]
            if a == b:
                m = m + lap + 1j * omega * n[(0, 0)]
            blocks[b][a] = m
        cv, kv = _derivative_terms(k, b, test=True)
        blocks[b][3] = -cv * g[kv]                 # -p div~ v
        ct, kt = _derivative_terms(k, b, test=False)
        blocks[3][b] = -ct * g[kt].T               # -q div u
    blocks[3][3] = sp.csr_matrix((pb.N, pb.N))
    return sp.bmat(blocks, format="csc", dtype=complex)


def solve_complex(matrix: sp.spmatrix, rhs: np.ndarray) -> np.ndarray:
    """Solve a complex sparse system through its real equivalent, each complex unknown's real
    and imaginary parts adjacent ([[a, -b], [b, a]] per entry a + ib). SuperLU's complex
    factorization in this scipy took 39 s on a 6431-unknown system whose real part factored in
    0.7 s (measured, loaded machine); the interleaved real form keeps the fill-reducing ordering."""
    a = matrix.tocoo()
    rows = np.concatenate([2 * a.row, 2 * a.row, 2 * a.row + 1, 2 * a.row + 1])
    cols = np.concatenate([2 * a.col, 2 * a.col + 1, 2 * a.col, 2 * a.col + 1])
    vals = np.concatenate([a.data.real, -a.data.imag, a.data.imag, a.data.real])
    real = sp.csc_matrix((vals, (rows, cols)), shape=(2 * a.shape[0],) * 2)
    real.eliminate_zeros()
    real = sp.csc_matrix((np.ascontiguousarray(real.data), real.indices.astype(np.int32),
                          real.indptr.astype(np.int32)), shape=real.shape)
    b = np.empty(2 * len(rhs))
    b[0::2], b[1::2] = rhs.real, rhs.imag
    y = spla.splu(real).solve(b)
    return y[0::2] + 1j * y[1::2]


@dataclass(frozen=True)
class StripSolution:
    impedance: complex      # Z / mu, load per length = -Z w
    velocity_dofs: int
    pressure_dofs: int
    elements: int


def solve(wave: StripWave, refine: float = 1.0, width: float = 1.0) -> StripSolution:
    """The strip's impedance Z / mu (module doc) on the mesh of refinement ``refine``."""
    mesh = quarter_mesh(wave, refine, width)
    ub = Basis(mesh, ElementTriP2(), intorder=4)
    pb = Basis(mesh, ElementTriP1(), intorder=4)
    matrix = system_matrix(wave, ub, pb)
    nu_, half, big = ub.N, width / 2, mesh.p.max()
    tol = 1e-12 * big

    def facets(cond):
        return mesh.facets_satisfying(cond)

    plane = facets(lambda x: np.abs(x[1]) < tol)
    strip = ub.get_dofs(facets(lambda x: (np.abs(x[1]) < tol) & (x[0] < half))).all()
    plane_dofs = ub.get_dofs(plane).all()
    axis = ub.get_dofs(facets(lambda x: np.abs(x[0]) < tol)).all()
    wall = ub.get_dofs(facets(lambda x: (x[0] > big - tol) | (x[1] > big - tol))).all()
    fixed = np.unique(np.concatenate([
        plane_dofs, nu_ + plane_dofs,                          # u_x = u_y = 0 on z = 0
        nu_ + axis,                                            # u_y = 0 on y = 0
        wall, nu_ + wall, 2 * nu_ + wall,                      # u = 0 far away
        2 * nu_ + strip]))                                     # u_z = w on the strip
    x = np.zeros(matrix.shape[0], dtype=complex)
    x[2 * nu_ + strip] = 1.0                                   # w = 1
    free = np.setdiff1d(np.arange(matrix.shape[0]), fixed)
    rhs = -(matrix[free][:, fixed] @ x[fixed])
    x[free] = solve_complex(matrix[free][:, free], rhs)
    reaction = matrix[2 * nu_ + strip] @ x                     # = -int sigma_zz phi_i (top face)
    return StripSolution(impedance=complex(4.0 * reaction.sum()), velocity_dofs=3 * nu_,
                         pressure_dofs=pb.N, elements=mesh.t.shape[1])


def richardson(values, ratio: float):
    """Observed order and extrapolated value from three solutions at refinements s, s r, s r^2
    (coarse to fine), applied to the real and imaginary parts separately:
    p = log(|f1 - f0| / |f2 - f1|) / log r, f = f2 + (f2 - f1) / (r^p - 1). The uncertainty is
    |f - f2| (the finest solution's distance to the limit)."""
    out = []
    for part in (np.real, np.imag):
        f0, f1, f2 = (float(part(v)) for v in values)
        p = np.log(abs(f1 - f0) / abs(f2 - f1)) / np.log(ratio)
        limit = f2 + (f2 - f1) / (ratio**p - 1)
        out.append((p, limit, abs(limit - f2)))
    return out
