"""Frequency-domain reference for magsheet's driven cantilever in a viscous liquid: Sader's
hydrodynamic function of a rectangular blade and the small-amplitude Euler-Bernoulli cantilever
it loads, solved with scikit-fem at each frequency.

Hydrodynamic function (Sader, J. Appl. Phys. 84, 64 (1998), Eqs. 17-21). Sader writes motion as
e^{-iwt}; magsheet (and this module) as x(t) = Re[x_hat e^{iwt}]. A thin rigid blade of width W
oscillating normal to itself in a liquid of density rho_f and dynamic viscosity mu feels the load
per length F_hat = -Z_n(w) v_hat, v_hat = i w x_hat, with::

    Z_n(w) = (pi/4) rho_f W^2 w [Gamma_i + i Gamma_r],     Re_w = rho_f w W^2 / (4 mu),
    Gamma = Omega(Re_w) Gamma_circ(Re_w),                 Gamma_circ = 1 + 4 K_1(z) / (z K_0(z)),
    z = -i sqrt(i Re_w)                                    (= e^{-i pi/4} sqrt(Re_w), Re z > 0)

K_nu the modified Bessel functions of the second kind (``scipy.special.kve``, the exponentially
scaled ones, so that the ratio survives large Re_w), Omega = Omega_r + i Omega_i Sader's rational
fit in tau = log10(Re_w) (Eq. 21), taken at the nearest end outside 1e-6 <= Re_w <= 1e4. Written
as a real load on x(t): -m(w) x'' - c(w) x' with the added mass m = (pi/4) rho_f W^2 Gamma_r and the
damping c = (pi/4) rho_f W^2 w Gamma_i. Large Re_w: Gamma_circ -> 1 + 2 sqrt(2)(1 + i)/sqrt(Re_w),
m -> the potential-flow added mass (pi/4) rho_f W^2 of a flat plate.

Cantilever (clamped at s = 0 along +x, free at s = L; deflection w(s, t) along +z), mass per
length rho_s A, A = W T, bending stiffness EI = E W T^3 / 12, sinusoidal magnetization at
phi(s) = 2 pi s / L from the tangent, field B(t) = B0 sin(w t) at the angle alpha from +x. The
couple per length (counter-clockwise positive) tau = A M B(t) sin(alpha - theta - phi) is, to
first order in B, tau0 = A M B(t) sin(alpha - phi(s)); its slope-following part
-A M B(t) cos(alpha - phi) theta is O(B^2) (and, being the product of two oscillations at w, it
drives 0 and 2w, not w) and is dropped. Linear momentum balance with the couple (reference_dynamic_beam.py):

    (rho_s A) w_tt + EI w_ssss = -d tau0 / ds + fluid load,

and at the free end the shear n_z = -EI w_sss - tau0 = 0 and the moment EI w_ss = 0. In the weak
form, for every test function v with v(0) = v'(0) = 0, the boundary term -[tau0 v] of the
integration by parts cancels against the free-end shear, leaving, at the frequency w::

    int EI w'' v'' ds - w^2 (rho_s A + m(w)) int w v ds + i w c(w) int w v ds = int tau0_hat v' ds,
    tau0_hat = A M B0 sin(alpha - phi(s)).

With B(t) = Im[B0 e^{iwt}] the real, time-invariant operator maps Im parts to Im parts, so the
tip moves as w(L, t) = Im[w_hat(L) e^{iwt}] = |w_hat(L)| sin(w t + arg w_hat(L)): the amplitude
and the phase relative to the field.

Space: cubic Hermite elements (``reference_beams.CentredHermite``) on u = s / L, Gauss order 10;
the stiffness, mass and load are assembled once, the complex system is solved per frequency.

Resonance: :func:`fit_resonance` fits the one-degree-of-freedom response
A(f) = A0 / sqrt((1 - (f/f0)^2)^2 + (f/(f0 Q))^2) to amplitudes (least squares on log A).
:func:`sader_estimates` gives Sader's closed forms (his Eqs. 23-24 with the mass ratio of the
cantilever): w_fluid/w_vac = (1 + pi rho_f W / (4 rho_s T) Gamma_r(w_fluid))^(-1/2) and
Q = (4 rho_s T / (pi rho_f W) + Gamma_r) / Gamma_i.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.optimize as so
import scipy.sparse as sp
import scipy.sparse.linalg as spla
import scipy.special as ss
from skfem import Basis, BilinearForm, LinearForm, MeshLine
from skfem.helpers import d, dd

from reference_beams import CentredHermite

# Sader (1998) Eq. 21, coefficients of tau^0, tau^1, ...
_OMEGA_RE_NUM = (0.91324, -0.48274, 0.46842, -0.12886, 0.044055, -0.0035117, 0.00069085)
_OMEGA_RE_DEN = (1.0, -0.56964, 0.48690, -0.13444, 0.045155, -0.0035862, 0.00069085)
_OMEGA_IM_NUM = (-0.024134, -0.029256, 0.016294, -0.00010961, 0.000064577, -0.000044510)
_OMEGA_IM_DEN = (1.0, -0.59702, 0.55182, -0.18357, 0.079156, -0.014369, 0.0028361)

EB_BETA1 = 1.8751040687119611  # first root of cos(x) cosh(x) = -1 (clamped-free beam)


def gamma_circular(reynolds):
    """Gamma_circ(Re) = 1 + 4 K_1(z) / (z K_0(z)), z = -i sqrt(i Re) (Sader's e^{-iwt} sign:
    Gamma_i > 0 is dissipative)."""
    re = np.asarray(reynolds, dtype=float)
    z = -1j * np.sqrt(1j * re)
    return 1.0 + 4.0 * ss.kve(1, z) / (z * ss.kve(0, z))


def rectangular_correction(reynolds):
    """Sader's Omega(Re) (Eq. 21), the rational fit in tau = log10(Re), Re clamped to [1e-6, 1e4]."""
    tau = np.log10(np.clip(np.asarray(reynolds, dtype=float), 1e-6, 1e4))

    def poly(c):
        return np.polynomial.polynomial.polyval(tau, c)

    return (poly(_OMEGA_RE_NUM) / poly(_OMEGA_RE_DEN)
            + 1j * poly(_OMEGA_IM_NUM) / poly(_OMEGA_IM_DEN))


def gamma_rectangular(reynolds):
    """Sader's hydrodynamic function of the rectangular blade, Gamma = Omega Gamma_circ."""
    return rectangular_correction(reynolds) * gamma_circular(reynolds)


@dataclass(frozen=True)
class Blade:
    """The liquid around a blade of width W: rho_f, kinematic viscosity nu, immersion 1 (both faces
    wet, "submerged") or 1/2 (floating)."""

    width: float
    fluid_density: float
    viscosity: float          # kinematic, m^2/s
    immersion: float = 1.0

    def reynolds(self, omega):
        return np.asarray(omega, dtype=float) * self.width**2 / (4.0 * self.viscosity)

    def potential_added_mass(self) -> float:
        return self.immersion * np.pi / 4 * self.fluid_density * self.width**2

    def mass_damping(self, omega) -> tuple[np.ndarray, np.ndarray]:
        """Added mass m(w) (kg/m) and damping c(w) (Pa s) per length of the normal load."""
        g = gamma_rectangular(self.reynolds(omega))
        m0 = self.potential_added_mass()
        return m0 * g.real, m0 * np.asarray(omega) * g.imag


@dataclass(frozen=True)
class Cantilever:
    """The sheet as a cantilever driven by an oscillating field (module doc)."""

    length: float
    width: float
    thickness: float
    youngs_modulus: float
    density: float
    magnetization: float
    field: float                    # B0, T
    field_angle: float = np.pi / 2  # alpha, rad from +x
    blade: Blade | None = None      # None: vacuum
    wavelength: float | None = None  # of the magnetization, default L

    @property
    def ei(self) -> float:
        return self.youngs_modulus * self.width * self.thickness**3 / 12

    @property
    def mass_per_length(self) -> float:
        return self.density * self.width * self.thickness

    def vacuum_resonance_hz(self) -> float:
        """Analytic first bending resonance of the Euler-Bernoulli cantilever in vacuum."""
        return (EB_BETA1 / self.length) ** 2 * np.sqrt(self.ei / self.mass_per_length) / (2 * np.pi)

    def reynolds(self, frequency_hz):
        if self.blade is None:
            raise ValueError("a cantilever in vacuum has no Reynolds number")
        return self.blade.reynolds(2 * np.pi * np.asarray(frequency_hz, dtype=float))


class CantileverFE:
    """The cantilever's Hermite matrices, assembled once for ``elements`` elements."""

    def __init__(self, beam: Cantilever, elements: int = 64):
        self.beam = beam
        self.elements = elements
        L = beam.length
        lam = beam.wavelength or L
        mesh = MeshLine(np.linspace(0.0, 1.0, elements + 1))
        basis = Basis(mesh, CentredHermite(), intorder=10)
        ei = beam.ei
        couple = beam.width * beam.thickness * beam.magnetization * beam.field

        def tau0(w):
            return couple * np.sin(beam.field_angle - 2 * np.pi * L * w.x[0] / lam)

        # on u = s / L: int f ds = L int f du, w_s = W_u / L, w_ss = W_uu / L^2
        self.stiffness = BilinearForm(
            lambda u, v, w: ei / L**3 * dd(u)[0, 0] * dd(v)[0, 0]).assemble(basis).tocsc()
        self.mass = BilinearForm(lambda u, v, w: L * u * v).assemble(basis).tocsc()  # int w v ds
        self.load = LinearForm(lambda v, w: tau0(w) * d(v)[0]).assemble(basis)     # int tau0 v' ds
        fixed = np.array([basis.nodal_dofs[0][0], basis.nodal_dofs[1][0]])  # w(0) = w'(0) = 0
        self.free = np.setdiff1d(np.arange(basis.N), fixed)
        self.tip_dof = basis.nodal_dofs[0][elements]
        self.basis = basis

    def _restricted(self, a):
        return a[self.free][:, self.free]

    @cached_property
    def _kmf(self):
        return (self._restricted(self.stiffness), self._restricted(self.mass), self.load[self.free])

    def tip(self, frequency_hz: float) -> complex:
        """Complex tip amplitude w_hat(L) for the field B0 sin(w t) (module doc)."""
        K, M, F = self._kmf
        omega = 2 * np.pi * frequency_hz
        inertia, damping = self.beam.mass_per_length, 0.0
        if self.beam.blade is not None:
            m, c = self.beam.blade.mass_damping(omega)
            inertia, damping = inertia + float(m), float(c)
        A = sp.csc_matrix(K - omega**2 * inertia * M + 1j * omega * damping * M, dtype=complex)
        x = spla.spsolve(A, F.astype(complex))
        full = np.zeros(self.basis.N, dtype=complex)
        full[self.free] = x
        return complex(full[self.tip_dof])

    def response(self, frequencies_hz) -> dict:
        """Tip amplitude (m) and phase (rad, in (-pi, pi]) at each frequency."""
        tips = np.array([self.tip(f) for f in np.atleast_1d(frequencies_hz)])
        phase = np.angle(tips)
        phase = np.where(phase <= -np.pi, phase + 2 * np.pi, phase)
        return {"frequencies_Hz": np.atleast_1d(np.asarray(frequencies_hz, dtype=float)),
                "tip": tips, "tip_amplitude_m": np.abs(tips), "tip_phase_rad": phase}

    def vacuum_resonance_hz(self) -> float:
        """First eigenfrequency of the discrete vacuum cantilever (K x = w^2 rho_s A M x)."""
        K, M, _ = self._kmf
        vals = spla.eigsh(K, k=1, M=self.beam.mass_per_length * M, sigma=0.0,
                          return_eigenvectors=False)
        return float(np.sqrt(vals[0]) / (2 * np.pi))


def resonance_model(f, a0, f0, q):
    """One-degree-of-freedom amplitude A0 / sqrt((1 - (f/f0)^2)^2 + (f/(f0 Q))^2)."""
    r = np.asarray(f) / f0
    return a0 / np.sqrt((1 - r**2) ** 2 + (r / q) ** 2)


def fit_resonance(frequencies_hz, amplitudes) -> dict:
    """Least-squares fit of :func:`resonance_model` to log amplitudes; initial guess from the
    peak (f0 at the largest sample, Q from the peak-to-low-frequency ratio, A0 = peak / Q).
    Returns resonance_Hz = f0, quality_factor = Q, static_amplitude = A0 and the fit residual
    (max |log A - log model|)."""
    f = np.asarray(frequencies_hz, dtype=float)
    a = np.asarray(amplitudes, dtype=float)
    k = int(np.argmax(a))
    q_guess = max(a[k] / a.min(), 1.0)
    p0 = (a[k] / q_guess, f[k], q_guess)

    def log_model(ff, log_a0, f0, q):
        return np.log(resonance_model(ff, np.exp(log_a0), f0, q))

    popt, _ = so.curve_fit(log_model, f, np.log(a), p0=(np.log(p0[0]), p0[1], p0[2]),
                           bounds=([-np.inf, 0.2 * f.min(), 0.05], [np.inf, 5 * f.max(), 1e4]),
                           max_nfev=20000, x_scale="jac")
    residual = float(np.max(np.abs(log_model(f, *popt) - np.log(a))))
    return {"resonance_Hz": float(popt[1]), "quality_factor": float(popt[2]),
            "static_amplitude": float(np.exp(popt[0])), "log_residual": residual}


def sader_estimates(beam: Cantilever) -> dict:
    """Sader's closed forms for the first mode: w_fluid solved from
    w_fluid / w_vac = (1 + pi rho_f W / (4 rho_s T) Gamma_r(w_fluid))^(-1/2) by fixed point,
    Q = (4 rho_s T / (pi rho_f W) + Gamma_r) / Gamma_i at w_fluid; also Re_w there."""
    blade = beam.blade
    if blade is None:
        raise ValueError("Sader's estimates need a liquid")
    f_vac = beam.vacuum_resonance_hz()
    ratio = blade.immersion * np.pi * blade.fluid_density * beam.width / (4 * beam.density
                                                                          * beam.thickness)
    f = f_vac / np.sqrt(1 + ratio)
    for _ in range(200):
        g = gamma_rectangular(beam.reynolds(f))
        f_new = f_vac / np.sqrt(1 + ratio * g.real)
        if abs(f_new - f) < 1e-13 * f_vac:
            break
        f = f_new
    g = gamma_rectangular(beam.reynolds(f))
    return {"resonance_Hz": float(f), "quality_factor": float((1 / ratio + g.real) / g.imag),
            "reynolds": float(beam.reynolds(f)), "vacuum_Hz": float(f_vac),
            "potential_flow_Hz": float(f_vac / np.sqrt(1 + ratio))}


def tip_closed_form(beam: Cantilever, frequency_hz: float) -> complex:
    """The same cantilever problem solved in closed form (an independent check of the elements).

    With the complex dynamic mass mu = rho_s A + m(w) - i c(w) / w (uniform along s), the strong
    form EI w'''' - w^2 mu w = -d tau0_hat / ds = A M B0 k cos(alpha - k s), k = 2 pi / lambda, has
    the particular solution P cos(alpha - k s), P = A M B0 k / (EI k^4 - w^2 mu), and the
    homogeneous part a cos(beta s) + b sin(beta s) + c cosh(beta s) + d sinh(beta s),
    beta^4 = w^2 mu / EI. The constants follow from w(0) = w'(0) = 0, w''(L) = 0 and the free-end
    shear EI w'''(L) = -tau0_hat(L) (module doc)."""
    L = beam.length
    k = 2 * np.pi / (beam.wavelength or L)
    omega = 2 * np.pi * frequency_hz
    mu = complex(beam.mass_per_length)
    if beam.blade is not None:
        m, c = beam.blade.mass_damping(omega)
        mu += complex(float(m), -float(c) / omega)
    ei, al = beam.ei, beam.field_angle
    couple = beam.width * beam.thickness * beam.magnetization * beam.field
    beta = (omega**2 * mu / ei) ** 0.25
    p = couple * k / (ei * k**4 - omega**2 * mu)

    def particular(s, n):      # n-th derivative of P cos(al - k s)
        return p * k**n * np.cos(al - k * s - n * np.pi / 2)

    def homogeneous(s, n):     # n-th derivatives of cos, sin, cosh, sinh (beta s)
        x = beta * s
        even = n % 2 == 0
        return beta**n * np.array([np.cos(x + n * np.pi / 2), np.sin(x + n * np.pi / 2),
                                   np.cosh(x) if even else np.sinh(x),
                                   np.sinh(x) if even else np.cosh(x)])

    rows = np.array([homogeneous(0.0, 0), homogeneous(0.0, 1), homogeneous(L, 2),
                     homogeneous(L, 3)])
    tau_l = couple * np.sin(al - k * L)
    rhs = -np.array([particular(0.0, 0), particular(0.0, 1), particular(L, 2),
                     particular(L, 3) + tau_l / ei])
    coef = np.linalg.solve(rows, rhs)
    return complex(coef @ homogeneous(L, 0) + particular(L, 0))
