"""scikit-fem reference for magsheet's dynamics: a small-amplitude free-free beam fully submerged
in a viscous liquid, driven by the magnetic couple of its sinusoidal magnetization.

Model (the linearisation of magsheet's rod, module doc of src/dynamics/mod.rs)::

    n_s + f = 0,   M_s + t x n + tau = 0,   M = EI theta_s,   f = -xi_n v  (isotropic drag)

At small slopes theta ~ w_s, t x n ~ n_z (the tension n_x is O(w_s^2)), so n_z = -EI w_sss - tau
and n_z,s = -f_z = xi_n w_t:

    xi_n w_t + EI w_ssss = -d tau / ds.

The couple (seed Eq. 2, magsheet's ``MagneticTorque``) is tau = A M (Bz cos(theta + phi) -
Bx sin(theta + phi)), phi(s) = 2 pi s / lambda; to first order in theta = w_s
tau = tau0 + c w_s with tau0 = A M (Bz cos phi - Bx sin phi), c = -A M (Bz sin phi + Bx cos phi).
The c term (the couple follows the slope) is kept: dropping it would be an O(theta) error, not
O(theta^2). Free ends (M = 0 and n = 0, i.e. w_ss = 0 and EI w_sss = -tau): the natural
conditions of the weak form, for every test function v,

    int xi_n w_t v ds + int EI w'' v'' ds - int c w' v' ds = int tau0 v' ds

(the boundary terms -[tau v] from integrating -tau_s v by parts and [EI w''' v] cancel by the end
condition). In matrices M w' + (K + Bz C_s + Bx C_c) w = Bz F_c - Bx F_s with
C_s = int A M sin(phi) phi_i' phi_j', C_c = int A M cos(phi) phi_i' phi_j',
F_c = int A M cos(phi) phi_i', F_s = int A M sin(phi) phi_i'. The drag mass matrix is positive
definite, so the rigid modes (translation, rotation) need no gauge: the drag fixes them.

Space: cubic Hermite elements (``reference_beams.CentredHermite``) on u = s / L, Gauss order 10,
as in reference_beams.py. Time: BDF2 (second order, A-stable and damping the stiff bending modes
that the sudden switch-on excites; Crank-Nicolson would leave them ringing), its first step a
backward-Euler step (local error O(dt^2): the global error stays O(dt^2)). The beam starts flat
(w = 0) with the field on at t = 0+.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from skfem import Basis, BilinearForm, LinearForm, MeshLine
from skfem.helpers import d, dd

from reference_beams import CentredHermite

Field = Callable[[float], tuple[float, float]]


def rotating_field(magnitude: float, frequency: float, sense: float = 1.0) -> Field:
    """magsheet's rotating field program: B = |B| (cos a, sin a), a = sense 2 pi f t."""
    def b(t: float) -> tuple[float, float]:
        a = sense * 2 * np.pi * frequency * t
        return magnitude * np.cos(a), magnitude * np.sin(a)
    return b


@dataclass
class DrivenFreeBeam:
    length: float
    ei: float
    xi_n: float
    area_m: float            # A M, N/T
    wavelength: float
    field: Field             # t -> (Bx, Bz), T
    follower: bool = True    # keep the c w' part of the couple

    def matrices(self, elements: int):
        L, lam = self.length, self.wavelength
        mesh = MeshLine(np.linspace(0.0, 1.0, elements + 1))
        basis = Basis(mesh, CentredHermite(), intorder=10)
        am, xi, ei = self.area_m, self.xi_n, self.ei

        def phi(w):
            return 2 * np.pi * L * w.x[0] / lam

        # on u = s / L: int f ds = L int f du, w_s = W_u / L, w_ss = W_uu / L^2
        mass = BilinearForm(lambda u, v, w: xi * L * u * v).assemble(basis)
        stiff = BilinearForm(lambda u, v, w: ei / L**3 * dd(u)[0, 0] * dd(v)[0, 0]).assemble(basis)
        c_s = BilinearForm(lambda u, v, w: am / L * np.sin(phi(w)) * d(u)[0] * d(v)[0]).assemble(basis)
        c_c = BilinearForm(lambda u, v, w: am / L * np.cos(phi(w)) * d(u)[0] * d(v)[0]).assemble(basis)
        f_c = LinearForm(lambda v, w: am * np.cos(phi(w)) * d(v)[0]).assemble(basis)
        f_s = LinearForm(lambda v, w: am * np.sin(phi(w)) * d(v)[0]).assemble(basis)
        if not self.follower:
            c_s, c_c = 0 * c_s, 0 * c_c
        return basis, mass.tocsc(), stiff.tocsc(), c_s.tocsc(), c_c.tocsc(), f_c, f_s

    def solve(self, elements: int, dt: float, t_out: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nodal deflections w(s_k, t) at the times ``t_out`` (each a multiple of dt, up to
        rounding). Returns (s nodes, w array of shape (len(t_out), elements + 1))."""
        basis, M, K, Cs, Cc, Fc, Fs = self.matrices(elements)
        t_out = np.asarray(t_out, dtype=float)
        steps_out = np.rint(t_out / dt).astype(int)
        if np.max(np.abs(steps_out * dt - t_out)) > 1e-9 * dt:
            raise ValueError("output times must be multiples of dt")
        wdof = basis.nodal_dofs[0]

        def a(t):
            bx, bz = self.field(t)
            return K + bz * Cs + bx * Cc, bz * Fc - bx * Fs

        n = M.shape[0]
        w_prev = np.zeros(n)
        w = np.zeros(n)
        out = np.zeros((len(t_out), elements + 1))
        for i in np.flatnonzero(steps_out == 0):
            out[i] = w[wdof]
        last = int(steps_out.max())
        for step in range(1, last + 1):
            t = step * dt
            A, F = a(t)
            if step == 1:   # backward Euler: M (w1 - w0)/dt + A w1 = F
                lhs = M / dt + A
                rhs = F + M @ w / dt
            else:           # BDF2: M (3 w^{n+1} - 4 w^n + w^{n-1}) / (2 dt) + A w^{n+1} = F
                lhs = 1.5 * M / dt + A
                rhs = F + M @ (2.0 * w - 0.5 * w_prev) / dt
            w_new = spla.spsolve(sp.csc_matrix(lhs), rhs)
            w_prev, w = w, w_new
            for i in np.flatnonzero(steps_out == step):
                out[i] = w[wdof]
        s = self.length * basis.mesh.p[0]
        return s, out
