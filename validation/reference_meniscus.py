"""Young-Laplace meniscus at a sheet edge (seed Eq. 15) solved with scipy, the seed's way.

    rho g h = gamma h'' / (1 + h'^2)^(3/2),   h'(0) = tan(theta_t),   h(X) = 0,  X = 0.02 m

(the seed evaluates "h(infinity) = 0" at x = 0.02 m and uses only these two conditions). The
edge is at x = 0, h(0) the depth of the water-air-sheet line; theta_t > 0 means the surface rises
away from the sheet (the sheet is pushed down, h(0) < 0).

Independent check: the first integral of Eq. 15 on the half line (h, h' -> 0 at infinity),
1 - 1/sqrt(1 + h'^2) = h^2 / (2 l_c^2), l_c = sqrt(gamma / (rho g)), gives the closed form
h(0) = -2 l_c sin(theta_t / 2); the finite X = 7.4 l_c changes it by ~exp(-2 X / l_c) ~ 4e-7.
Its small-angle slope is d theta_t / d h(0) = -1 / l_c = -368.9 rad/m for water (0.072 N/m,
1000 kg/m^3, 9.8 m/s^2), not the seed's -384.7 (see :func:`line_fit`).
"""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_bvp


def capillary_length(gamma=0.072, rho=1000.0, g=9.8):
    return np.sqrt(gamma / (rho * g))


def solve_profile(theta_t, gamma=0.072, rho=1000.0, g=9.8, x_end=0.02, tol=1e-10):
    """h(x) on [0, x_end] for one theta_t (rad); returns (x, h, h')."""
    lc2 = gamma / (rho * g)
    lc = np.sqrt(lc2)
    # mesh graded towards the edge, where the profile varies on the scale l_c
    x = x_end * (np.linspace(0, 1, 400) ** 2)

    def rhs(x, y):
        h, p = y
        return np.vstack([p, h / lc2 * (1 + p**2) ** 1.5])

    def bc(ya, yb):
        return np.array([ya[1] - np.tan(theta_t), yb[0]])

    h0 = -2 * lc * np.sin(theta_t / 2)
    guess = np.vstack([h0 * np.exp(-x / lc), -h0 / lc * np.exp(-x / lc)])
    sol = solve_bvp(rhs, bc, x, guess, tol=tol, max_nodes=200000)
    if not sol.success:
        raise RuntimeError(f"solve_bvp failed at theta_t={theta_t}: {sol.message}")
    return sol.x, sol.y[0], sol.y[1]


def depth(theta_t, **kw):
    """h(0) for a given theta_t, from the boundary-value problem."""
    return float(solve_profile(theta_t, **kw)[1][0])


def depth_closed_form(theta_t, gamma=0.072, rho=1000.0, g=9.8):
    return -2 * capillary_length(gamma, rho, g) * np.sin(np.asarray(theta_t) / 2)


def line_fit(h0, theta):
    """Least-squares theta_t = intercept + slope * h(0) and its R^2 (the seed's Eq. 16 fit)."""
    slope, intercept = np.polyfit(h0, theta, 1)
    pred = intercept + slope * np.asarray(h0)
    ss_res = np.sum((theta - pred) ** 2)
    ss_tot = np.sum((theta - np.mean(theta)) ** 2)
    return slope, intercept, 1 - ss_res / ss_tot
