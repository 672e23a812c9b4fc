"""scikit-fem references for magsheet's small-deflection (Euler-Bernoulli) statics.

One linear beam problem covers every case of the statics issue (item 7)::

    find w on [0, L] minimising
      Pi[w] = int_0^L ( EI/2 w''^2 + (T(s) + c(s))/2 w'^2 + K/2 w^2 - q w - m w' ) ds
              + sum_ends ( k_e/2 w_e^2 - f_e w_e ) - sum_points F_p w(s_p)

i.e. the weak form, for every test function v,

    int EI w'' v'' + (T + c) w' v' + K w v ds + sum k_e w_e v_e
        = int q v + m v' ds + sum f_e v_e + sum F_p v(s_p).

Terms (SI units, z up, angles from +x towards +z):

* ``EI``  bending stiffness E W T^3 / 12 (seed Eq. 14);
* ``T``   axial tension (a horizontal dead force pulling each end outwards: its potential is
  T * (L - span) = T/2 int w'^2; the seed's Eq. 13 moment F_t,wid,h (w(s) - w(0)) is the same
  P-delta term);
* ``K``   elastic foundation (per length);
* ``q``   distributed vertical load (per length), ``F_p`` point loads;
* ``m``   distributed couple per length, counter-clockwise positive. A couple m does the work
  m * theta = m * w' (small deflection), hence the ``m v'`` term;
* ``c``   the linearisation of a *follower* magnetic couple: m = A M |B| sin(beta) with
  beta = angle(B) - (w' + 2 pi s / lambda) (seed Eq. 2 with the slope of the deformed sheet, as
  Algorithm 1 line 10 has it). To first order in w',
  m = A M B sin(beta0) - A M B cos(beta0) w', beta0 = angle(B) - 2 pi s / lambda;
  the second part is a (sign-changing) "tension" c(s) = A M B cos(beta0). With ``follower=False``
  the couple is the dead couple at zero deflection (the two differ by O(A M B L^2 / EI)).
* ``k_e``, ``f_e`` vertical end springs and end forces.

Supports: ``"free"``, ``"pinned"`` (w = 0) or ``"clamped"`` (w = w' = 0) at each end.
A free-free beam without foundation has the rigid modes w = a + b s; they are fixed by Lagrange
multipliers, ``gauge="mean"``: int w ds = 0 and int w (s - L/2) ds = 0 (the rigid part removed in
the L2 sense), or ``gauge="none"`` when springs/foundation hold the beam. The multipliers are
zero when the loads are self-equilibrated; ``holding_couple=True`` makes them so for a free
sheet "held" in its orientation (magsheet's ``orientation = "held"``): an unknown uniform couple
mu per length with int (m0 - c w') ds + mu L = 0.

The floating sheet of the seed (Eqs. 3-6, 16) linearised about the flat sheet on the undisturbed
surface (derivation in :func:`floating_sheet`):
    K = rho g W + 2 gamma b,  k_e = gamma W b,  T = gamma W,
    q = 2 gamma a,  f_e = gamma W a        (Eq. 16: theta_t = a - b h, a = 7.652e-6 rad,
                                            b = 384.7 rad/m)
Every sign is restoring: a sheet pushed down (w < 0) sees theta_t > 0, the meniscus pulls it up.

Discretisation (on u = s/L, see Beam.solve): cubic Hermite elements (``skfem.ElementLineHermite``, H^2-conforming, dofs w and
w' at the nodes) on a uniform mesh, Gauss quadrature of order 10 (exact for the polynomial parts,
converged for the sinusoidal couple). Nodal values are exact for polynomial loads without T, K, c;
otherwise the error falls as h^4: :func:`converged` doubles the mesh until two solutions agree.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from skfem import Basis, BilinearForm, ElementLineHermite, LinearForm, MeshLine
from skfem.helpers import d, dd

Profile = Callable[[np.ndarray], np.ndarray]


class CentredHermite(ElementLineHermite):
    """``ElementLineHermite`` with its power basis in each element's local coordinate
    t = (x - x_centre) / h.

    scikit-fem's ``ElementGlobal`` builds the basis from monomials 1, x, x^2, x^3 in the *global*
    coordinate and inverts their Vandermonde matrix per element; for an element of size h at
    distance x from the origin the columns are nearly collinear (condition ~ (x/h)^3) and the
    element matrices lose accuracy (1e-8 .. 1e-6 relative at 256 .. 1024 elements). The local
    monomials span the same cubics (same element, same dofs w and w'); the Vandermonde matrix
    is built for the dofs w and dw/dt (the same for every element, perfectly conditioned), the
    derivatives carry the chain-rule factors h^-k, the basis of a w' = (dw/dt)/h dof the factor h.
    """

    def _geometry(self, mesh):
        ends = mesh.p[0, mesh.t]
        return ends.mean(axis=0), ends[1] - ends[0]

    def _eval_dofs(self, mesh, tind=None):
        if tind is None:
            tind = np.arange(mesh.t.shape[1])
        n = len(self._pbasis[()])
        V = np.zeros((len(tind), n, n))
        # the vertices are at t = -1/2 and t = +1/2 exactly (mesh.t rows: left, right vertex)
        w = {"v": np.array([np.full((1, len(tind)), -0.5), np.full((1, len(tind)), 0.5)])}
        # dofs in t: w and dw/dt = h w' -- the same matrix for every element, exactly inverted
        for itr in range(n):
            for jtr in range(n):
                F = {k: self._pbasis[k][itr] for k in self._pbasis}
                V[:, jtr, itr] = self.gdof(F, w, jtr)
        return V

    def gbasis(self, mapping, X, i, tind=None):
        import itertools

        from skfem.element.discrete_field import DiscreteField

        if tind is None:
            tind = np.arange(mapping.mesh.t.shape[1])
        if self.V is None:
            self._pbasis_init(self.maxdeg, self.dim, self.derivatives, self.tensorial_basis)
            self.V = np.linalg.inv(self._eval_dofs(mapping.mesh))
        V = self.V[tind]
        centres, h = self._geometry(mapping.mesh)
        centres, h = centres[tind][:, None], h[tind][:, None]
        # t = X - 1/2 from the reference coordinate X in [0, 1] (exact; computing it from the
        # mapped x as (x - centre) / h would cost eps * |x| / h)
        X = np.asarray(X)
        if X.ndim == 2:
            X = np.broadcast_to(X[:, None, :], (X.shape[0], len(tind), X.shape[1]))
        x = X - 0.5
        U = [np.zeros((self.dim,) * k + x[0].shape) for k in range(self.derivatives + 1)]
        for k in range(self.derivatives + 1):
            for diff in itertools.product(*((list(range(self.dim)),) * k)):
                for itr in range(len(self._pbasis[()])):
                    U[k][diff] += V[:, itr, i][:, None] * self._pbasis[diff][itr](*x)
            U[k] = U[k] / h**k
            if i in (1, 3):      # basis of the dof w' = (dw/dt) / h
                U[k] = U[k] * h
        return (DiscreteField(value=U[0], grad=U[1], hess=U[2]),)


def _const(value: float) -> Profile:
    return lambda s: np.full_like(s, float(value))


@dataclass
class Beam:
    """A linear Euler-Bernoulli beam problem on [0, length] (see the module doc)."""

    length: float
    ei: float
    left: str = "free"   # "free" | "pinned" | "clamped"
    right: str = "free"
    tension: float = 0.0
    foundation: float = 0.0
    load: Profile | float = 0.0                # q(s), N/m
    couple: Profile | float = 0.0              # m(s), N (moment per length)
    couple_stiffness: Profile | float = 0.0    # c(s), N (follower-couple linearisation)
    end_springs: tuple[float, float] = (0.0, 0.0)
    end_forces: tuple[float, float] = (0.0, 0.0)
    point_loads: Sequence[tuple[float, float]] = field(default_factory=list)  # (s_p, F_p), s_p on a node
    gauge: str = "auto"  # "auto" | "mean" | "none"
    holding_couple: bool = False  # unknown uniform couple mu making the net torque vanish

    def _profile(self, p: Profile | float) -> Profile:
        return p if callable(p) else _const(p)

    def solve(self, elements: int) -> "BeamSolution":
        # Solved on the unit interval u = s / L: ElementGlobal builds its basis from monomials in
        # the physical coordinate, which are badly conditioned on a 1e-5 m element. With
        # w(s) = W(s/L): int EI w''^2 ds = EI/L^3 int W''^2 du, int T w'^2 ds = T/L int W'^2 du,
        # int K w^2 ds = K L int W^2 du, int q v ds = q L int V du, int m v' ds = int m V' du.
        L = self.length
        mesh = MeshLine(np.linspace(0.0, 1.0, elements + 1))
        basis = Basis(mesh, CentredHermite(), intorder=10)
        q, m = self._profile(self.load), self._profile(self.couple)
        c = self._profile(self.couple_stiffness)
        ei, tension, found = self.ei, self.tension, self.foundation

        @BilinearForm
        def stiffness(u, v, w):
            s = L * w.x[0]
            return (ei / L**3 * dd(u)[0, 0] * dd(v)[0, 0]
                    + (tension + c(s)) / L * d(u)[0] * d(v)[0]
                    + found * L * u * v)

        @LinearForm
        def loads(v, w):
            s = L * w.x[0]
            return L * q(s) * v + m(s) * d(v)[0]

        A = stiffness.assemble(basis).tolil()
        b = loads.assemble(basis)
        nodes = L * mesh.p[0]
        w_dof, slope_dof = basis.nodal_dofs[0], basis.nodal_dofs[1]
        ends = (0, elements)
        for end, k, f in zip(ends, self.end_springs, self.end_forces):
            A[w_dof[end], w_dof[end]] += k
            b[w_dof[end]] += f
        for s_p, f_p in self.point_loads:
            i = int(np.argmin(np.abs(nodes - s_p)))
            if abs(nodes[i] - s_p) > 1e-12 * L:
                raise ValueError(f"point load at s={s_p} is not on a node (h={L / elements})")
            b[w_dof[i]] += f_p

        fixed = []
        for end, kind in zip(ends, (self.left, self.right)):
            if kind in ("pinned", "clamped"):
                fixed.append(w_dof[end])
            if kind == "clamped":
                fixed.append(slope_dof[end])
            if kind not in ("free", "pinned", "clamped"):
                raise ValueError(f"unknown support {kind!r}")

        gauge = self.gauge
        if gauge == "auto":
            held = (self.foundation > 0 or any(k > 0 for k in self.end_springs)
                    or self.left != "free" or self.right != "free")
            gauge = "none" if held else "mean"

        A = A.tocsr()
        n = basis.N
        constraints = []
        if gauge == "mean":
            # rows g with g . x = int w ds and int w (s - L/2) ds
            @LinearForm
            def mean(v, w):
                return v

            @LinearForm
            def first_moment(v, w):
                return v * (w.x[0] - 0.5)

            constraints = [mean.assemble(basis), first_moment.assemble(basis)]
        free = np.setdiff1d(np.arange(n), np.array(fixed, dtype=int))
        Af = A[free][:, free]
        bf = b[free]
        if constraints:
            G = sp.csr_matrix(np.array([g[free] for g in constraints]))
            Af = sp.bmat([[Af, G.T], [G, None]], format="csc")
            bf = np.concatenate([bf, np.zeros(len(constraints))])
        mu = None
        if self.holding_couple:
            # unknown uniform couple mu: load mu int v' ds; equation: the net torque
            # int (m0 - c w') ds + mu L = 0 (on u = s/L: int m0 ds = L int m0 du, and
            # int c w' ds = int c W' du)
            @LinearForm
            def slope_load(v, w):
                return d(v)[0]

            @LinearForm
            def couple_slope(v, w):
                return c(L * w.x[0]) * d(v)[0]

            g = slope_load.assemble(basis)[free]
            hrow = couple_slope.assemble(basis)[free]
            # int m0 ds by Gauss quadrature of order 10 on the same mesh
            xs, ws = _gauss_points(elements, 10)
            torque0 = float(L * np.sum(ws * m(L * xs)))
            nc = len(constraints)
            pad = np.zeros(nc)
            col = np.concatenate([-g, pad])
            row = np.concatenate([-hrow, pad])
            Af = sp.bmat([[Af, sp.csr_matrix(col[:, None])],
                          [sp.csr_matrix(row[None, :]), sp.csr_matrix([[L]])]], format="csc")
            bf = np.concatenate([bf, [-torque0]])
        x = np.zeros(n)
        sol = _solve_refined(sp.csc_matrix(Af), np.asarray(bf, dtype=float))
        x[free] = sol[: free.size]
        if self.holding_couple:
            mu = float(sol[-1])
        return BeamSolution(self, basis, x, holding_couple=mu)

    def converged(self, start: int = 32, rtol: float = 1e-9, max_elements: int = 256):
        """Doubles the mesh until the h^4 error estimate |w_2n - w_n| / 15 (relative to max |w|,
        on a grid 8x finer than the mesh) is below ``rtol``; returns (finest solution, estimate).

        The cap keeps the rounding of the n^4-conditioned system (see ``_solve_refined``) below
        the discretisation error."""
        elements = start
        prev = self.solve(elements)
        while True:
            elements *= 2
            cur = self.solve(elements)
            # compare the interpolants between the nodes too: at the nodes Hermite elements
            # are superconvergent (exact for pure bending), so a nodal estimate would stop early
            probe = np.linspace(0.0, self.length, 8 * elements + 1)
            err = _rel_diff(cur.w_at(probe), prev.w_at(probe)) / 15.0
            if err < rtol or elements >= max_elements:
                return cur, err
            prev = cur


@dataclass
class BeamSolution:
    problem: Beam
    basis: Basis
    dofs: np.ndarray
    holding_couple: float | None = None

    @property
    def s(self) -> np.ndarray:
        return self.problem.length * self.basis.mesh.p[0]

    @property
    def w(self) -> np.ndarray:
        return self.dofs[self.basis.nodal_dofs[0]]

    @property
    def slope(self) -> np.ndarray:
        # dofs hold dW/du; dw/ds = dW/du / L
        return self.dofs[self.basis.nodal_dofs[1]] / self.problem.length

    def integral(self, weight: str = "1") -> float:
        """int_0^L w ds ("1") or int_0^L w s ds ("s"), exact for the Hermite interpolant."""
        s, w, d = self.s, self.w, self.slope
        h = s[1] - s[0]
        if weight == "1":
            return float(np.sum(h * (w[:-1] + w[1:]) / 2 + h**2 * (d[:-1] - d[1:]) / 12))
        # int over [0, h] of (s0 + t) p(t) with p the cubic: Simpson is exact for the quartic
        mid = self.w_at(s[:-1] + h / 2)
        f0, f1, fm = w[:-1] * s[:-1], w[1:] * s[1:], mid * (s[:-1] + h / 2)
        return float(np.sum(h / 6 * (f0 + 4 * fm + f1)))

    def w_at(self, s: np.ndarray) -> np.ndarray:
        """Deflection at arbitrary points (the Hermite interpolant, C1, exact in the element)."""
        s = np.asarray(s, dtype=float)
        nodes = self.s
        h = nodes[1] - nodes[0]
        i = np.clip(((s - nodes[0]) / h).astype(int), 0, nodes.size - 2)
        t = (s - nodes[i]) / h
        w0, w1 = self.w[i], self.w[i + 1]
        d0, d1 = self.slope[i] * h, self.slope[i + 1] * h
        h00 = 2 * t**3 - 3 * t**2 + 1
        h10 = t**3 - 2 * t**2 + t
        h01 = -2 * t**3 + 3 * t**2
        h11 = t**3 - t**2
        return h00 * w0 + h10 * d0 + h01 * w1 + h11 * d1


def _gauss_points(elements: int, order: int):
    """Gauss-Legendre points and weights on the uniform mesh of [0, 1]."""
    g, wg = np.polynomial.legendre.leggauss(order)
    h = 1.0 / elements
    left = np.arange(elements) * h
    xs = (left[:, None] + h * (g[None, :] + 1) / 2).ravel()
    ws = np.tile(wg * h / 2, elements)
    return xs, ws


def _solve_refined(A: sp.csc_matrix, b: np.ndarray, steps: int = 4) -> np.ndarray:
    """Sparse LU (after symmetric diagonal scaling: the w and w' dofs differ in scale by h^2)
    with iterative refinement, residuals in extended precision (np.longdouble).

    A fourth-order stiffness matrix has condition ~ n^4, and a plain double-precision solve
    loses about eps * n^4 (measured: 6e-10 at 153, 9e-6 at 1024 elements on a cantilever);
    refinement with an accurate residual recovers the solution of the assembled system
    (3e-11 at 153, 3e-9 at 1024)."""
    diag = np.abs(A.diagonal())
    diag[diag == 0] = 1.0
    scale = 1.0 / np.sqrt(diag)
    D = sp.diags(scale)
    lu = spla.splu(sp.csc_matrix(D @ A @ D))
    coo = A.tocoo()
    rows, cols = coo.row, coo.col
    data = coo.data.astype(np.longdouble)
    b_ext = b.astype(np.longdouble)
    x = scale * lu.solve(scale * b)
    for _ in range(steps):
        ax = np.zeros(b.size, dtype=np.longdouble)
        np.add.at(ax, rows, data * x.astype(np.longdouble)[cols])
        r = (b_ext - ax).astype(float)
        x = x + scale * lu.solve(scale * r)
    return x


def _rel_diff(a: np.ndarray, b: np.ndarray) -> float:
    scale = max(np.max(np.abs(a)), np.max(np.abs(b)))
    return float(np.max(np.abs(a - b)) / scale) if scale > 0 else float(np.max(np.abs(a - b)))


def relative_error(w: np.ndarray, w_ref: np.ndarray) -> float:
    """max |w - w_ref| / max |w_ref| (the measure of the statics issue)."""
    return float(np.max(np.abs(np.asarray(w) - w_ref)) / np.max(np.abs(w_ref)))


def remove_rigid(s: np.ndarray, w: np.ndarray) -> np.ndarray:
    """w minus its least-squares line a + b s (for comparing free-free shapes gauge-free)."""
    coeffs = np.polyfit(s, w, 1)
    return w - np.polyval(coeffs, s)


# ---------------------------------------------------------------------------------------------
# The seed's cases


def magnetic_couple(area_m: float, b_mag: float, b_angle: float, wavelength: float,
                    follower: bool = True) -> dict:
    """Couple (and, for a follower couple, its linearised stiffness) of the sinusoidal
    magnetization (seed Eqs. 1-2) in a uniform field of magnitude ``b_mag`` at ``b_angle``:
    m0(s) = A M B sin(angle(B) - 2 pi s / lambda), c(s) = A M B cos(...) (module doc)."""
    k = 2 * np.pi / wavelength

    def m0(s):
        return area_m * b_mag * np.sin(b_angle - k * s)

    def c(s):
        return area_m * b_mag * np.cos(b_angle - k * s)

    return {"couple": m0, "couple_stiffness": c if follower else 0.0}


def free_beam_couple_exact(s, length, ei, area_m, b_mag, b_angle):
    """Exact deflection of a free-free beam under the dead couple m0 (lambda = L), rigid part
    removed in the L2 sense. From EI w''' = -m0 with w''(0) = w''(L) = 0:
    w = c cos(phi - k s)/k^2 + c cos(phi) s^2/2 + (line), c = A M B / (EI k)."""
    k = 2 * np.pi / length
    cc = area_m * b_mag / (ei * k)
    w = cc * np.cos(b_angle - k * s) / k**2 + cc * np.cos(b_angle) * s**2 / 2
    return w


@dataclass
class FloatingSheet:
    """Parameters of the seed's floating sheet (Table 1 / Fig. 7 sheets)."""

    length: float
    width: float
    thickness: float
    youngs_modulus: float
    magnetization: float
    field: float
    field_angle: float
    wavelength: float | None = None
    fluid_density: float = 1000.0
    gravity: float = 9.8
    surface_tension: float = 0.072
    meniscus_intercept: float = 7.652e-6   # Eq. 16, rad
    meniscus_slope: float = 384.7          # Eq. 16, -d theta_t / dh, rad/m

    @property
    def ei(self) -> float:
        return self.youngs_modulus * self.width * self.thickness**3 / 12

    @property
    def area(self) -> float:
        return self.width * self.thickness


def floating_sheet(p: FloatingSheet, follower: bool = True) -> Beam:
    """The floating sheet linearised about the flat sheet on the undisturbed surface.

    With w(s) the height of the sheet bottom above the undisturbed surface (seed's omega):
    * buoyancy (Eq. 3), restoring:             f_b = -rho g W w;
    * long edges (Eq. 4), theta_t = a - b w:   f = 2 gamma sin(theta_t) ~ 2 gamma a - 2 gamma b w;
    * short edges, vertical (Eq. 5):           F_e = gamma W (a - b w_e);
    * short edges, horizontal (Eq. 6):         gamma W cos(theta_t) ~ gamma W outwards at each end,
                                               a tension T = gamma W (Eq. 13's P-delta moment);
    * magnetic couple (Eq. 2) with beta following the slope (Algorithm 1, line 10).
    Hence K = rho g W + 2 gamma b, q = 2 gamma a, k_e = gamma W b, f_e = gamma W a, T = gamma W.
    Dropped terms are O(theta_t^2) relative (sin, cos of theta_t) and O(w'^2) (couple)."""
    a, b = p.meniscus_intercept, p.meniscus_slope
    g = p.surface_tension
    lam = p.wavelength or p.length
    return Beam(
        length=p.length,
        ei=p.ei,
        tension=g * p.width,
        foundation=p.fluid_density * p.gravity * p.width + 2 * g * b,
        load=2 * g * a,
        end_springs=(g * p.width * b, g * p.width * b),
        end_forces=(g * p.width * a, g * p.width * a),
        gauge="none",
        **magnetic_couple(p.area * p.magnetization, p.field, p.field_angle, lam, follower),
    )
