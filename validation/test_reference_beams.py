"""The scikit-fem references themselves, against closed-form beam solutions.

These need no magsheet binary: they establish that reference_beams.py is right before it judges
magsheet (test_statics_vs_skfem.py, tolerance 1e-6). Tolerances: cubic Hermite elements reproduce
polynomial solutions at the nodes exactly, so what is left is rounding, amplified by the condition
number ~ n^4 of a fourth-order stiffness matrix (measured 4e-12 .. 5e-8 from 32 to 153 elements,
after iterative refinement): 1e-10 at <= 64 elements, 1e-7 at 153. Smooth non-polynomial
solutions converge as h^4; Beam.converged stops when the estimate is below 1e-9: 2e-8 allows
for that plus rounding.
"""

import numpy as np
import pytest

from reference_beams import (Beam, FloatingSheet, free_beam_couple_exact, floating_sheet,
                             magnetic_couple, relative_error, remove_rigid)

EI = 0.165e6 * 1.31e-3 * (0.106e-3) ** 3 / 12   # the Table 1 sheet
L = 4.59e-3


def test_cantilever_tip_load_matches_seed_S3_S4(report):
    """Seed Eqs. S3/S4 (with the printed S3's L read as L_p, the load point: the printed
    F(-x^3 + 3 L x^2)/(6 EI) only satisfies S1 and S4 when L = L_p)."""
    F, Lp = 2e-6, 3.0e-3
    beam = Beam(length=Lp, ei=EI, left="clamped", right="free", point_loads=[(Lp, F)])
    sol = beam.solve(64)
    exact = F * (-sol.s**3 + 3 * Lp * sol.s**2) / (6 * EI)
    err = relative_error(sol.w, exact)
    report("cantilever tip load vs Eq. S3", err, 1e-10)
    assert err < 1e-10
    tip = F * Lp**3 / (3 * EI)
    err_tip = abs(sol.w[-1] - tip) / tip
    report("cantilever tip deflection vs Eq. S4", err_tip, 1e-10)
    assert err_tip < 1e-10
    # Eq. S5 inverts S4: E = 4 Lp^3 F / (W T^3 w)
    e_back = 4 * Lp**3 * F / (1.31e-3 * (0.106e-3) ** 3 * sol.w[-1])
    report("E from Eq. S5 on the FE tip deflection", abs(e_back / 0.165e6 - 1), 1e-10)
    assert e_back == pytest.approx(0.165e6, rel=1e-10)


def test_cantilever_interior_load(report):
    """Load at L_p < L: Eq. S3 holds on [0, L_p], the rest is straight with slope F L_p^2/(2EI)."""
    F, Lp = 1e-6, 3.0e-3
    beam = Beam(length=L, ei=EI, left="clamped", right="free",
                point_loads=[(Lp, F)])
    sol = beam.solve(153)  # h = 30 um: L_p = 3 mm is node 100
    s = sol.s
    inner = F * (-s**3 + 3 * Lp * s**2) / (6 * EI)
    outer = F * Lp**3 / (3 * EI) + F * Lp**2 / (2 * EI) * (s - Lp)
    exact = np.where(s <= Lp, inner, outer)
    err = relative_error(sol.w, exact)
    report("cantilever interior load (153 elements)", err, 1e-7)
    assert err < 1e-7


def test_pinned_pinned_uniform_load(report):
    q = 1e-3
    sol = Beam(length=L, ei=EI, left="pinned", right="pinned", load=q).solve(64)
    s = sol.s
    exact = q * s * (L**3 - 2 * L * s**2 + s**3) / (24 * EI)
    err = relative_error(sol.w, exact)
    report("pinned-pinned uniform load", err, 1e-10)
    assert err < 1e-10
    mid = 5 * q * L**4 / (384 * EI)
    err_mid = abs(sol.w_at(np.array([L / 2]))[0] - mid) / mid
    report("pinned-pinned midspan 5qL^4/384EI", err_mid, 1e-10)
    assert err_mid < 1e-10


def test_clamped_clamped_uniform_load(report):
    q = 1e-3
    sol = Beam(length=L, ei=EI, left="clamped", right="clamped", load=q).solve(64)
    s = sol.s
    exact = q * s**2 * (L - s) ** 2 / (24 * EI)
    err = relative_error(sol.w, exact)
    report("clamped-clamped uniform load qx^2(L-x)^2/24EI", err, 1e-10)
    assert err < 1e-10


@pytest.mark.parametrize("angle_deg", [0.0, 36.0, 90.0, 200.0])
def test_free_beam_dead_couple(report, angle_deg):
    """Free-free beam, dead sinusoidal couple (lambda = L): closed form, rigid part removed."""
    area_m = 1.31e-3 * 0.106e-3 * 45e3
    phi = np.radians(angle_deg)
    beam = Beam(length=L, ei=EI, **magnetic_couple(area_m, 1e-4, phi, L, follower=False))
    sol, conv = beam.converged()
    exact = remove_rigid(sol.s, free_beam_couple_exact(sol.s, L, EI, area_m, 1e-4, phi))
    err = relative_error(remove_rigid(sol.s, sol.w), exact)
    report(f"free beam dead couple at {angle_deg} deg (mesh conv {conv:.1e})", err, 2e-8)
    assert err < 2e-8


def test_free_beam_holding_couple(report):
    """lambda = 1.5 L: the dead couple has a net torque, a uniform holding couple
    mu = -(1/L) int m0 takes it; then EI w'' = -int_0^s (m0 + mu), i.e.
    EI w = A M B (cos(phi - k s)/k^3 + cos(phi) s^2/(2k)) - mu s^3/6 + line."""
    area_m, b_mag, phi, lam = 1.31e-3 * 0.106e-3 * 45e3, 1e-4, np.radians(50), 1.5 * L
    k = 2 * np.pi / lam
    beam = Beam(length=L, ei=EI, holding_couple=True,
                **magnetic_couple(area_m, b_mag, phi, lam, follower=False))
    sol, conv = beam.converged()
    mu = -area_m * b_mag * (np.cos(phi - k * L) - np.cos(phi)) / (k * L)
    err_mu = abs(sol.holding_couple - mu) / abs(mu)
    report("holding couple mu", err_mu, 1e-10)
    assert err_mu < 1e-10
    s = sol.s
    exact = (area_m * b_mag * (np.cos(phi - k * s) / k**3 + np.cos(phi) * s**2 / (2 * k))
             - mu * s**3 / 6) / EI
    err = relative_error(remove_rigid(s, sol.w), remove_rigid(s, exact))
    report(f"free beam with holding couple (mesh conv {conv:.1e})", err, 2e-8)
    assert err < 2e-8


def test_tension_foundation_end_springs_manufactured(report):
    """Free ends with springs: w = C + sin(2 pi s/L) solves the strong form
    EI w'''' - T w'' + K w = q with w''(e) = 0 and shears -/+(EI w''' - T w') + k w_e = f_e,
    for q = K C + (EI k^4 + T k^2 + K) sin(ks), f_0 = -EI k^3 - T k + k_e C,
    f_L = EI k^3 + T k + k_e C."""
    T, K, ke, C = 0.072 * 1.31e-3, 1000 * 9.8 * 1.31e-3 + 2 * 0.072 * 384.7, 0.072 * 1.31e-3 * 384.7, 3e-6
    k = 2 * np.pi / L
    amp = 1e-6

    def q(s):
        return K * C + amp * (EI * k**4 + T * k**2 + K) * np.sin(k * s)

    f0 = amp * (-EI * k**3 - T * k) + ke * C
    fL = amp * (EI * k**3 + T * k) + ke * C
    beam = Beam(length=L, ei=EI, tension=T, foundation=K, load=q,
                end_springs=(ke, ke), end_forces=(f0, fL))
    sol, conv = beam.converged()
    exact = C + amp * np.sin(k * sol.s)
    err = relative_error(sol.w, exact)
    report(f"tension+foundation+end springs manufactured (mesh conv {conv:.1e})", err, 2e-8)
    assert err < 2e-8


def test_follower_linearisation_against_nonlinear_picard(report):
    """The follower term c(s) w' is the first-order part of m = AMB sin(beta0 - w'): the
    nonlinear small-deflection problem solved by Picard iteration on dead-couple solves must
    differ from the linearised one by O(theta^2) relative: theta_max ~ 1e-4 here, so < 1e-6."""
    p = FloatingSheet(length=L, width=1.31e-3, thickness=0.106e-3, youngs_modulus=0.165e6,
                      magnetization=45e3, field=1e-5, field_angle=np.radians(36))
    lin = floating_sheet(p, follower=True).solve(256)
    base = floating_sheet(p, follower=False)
    area_m = p.area * p.magnetization
    k = 2 * np.pi / L
    slope = np.zeros(257)
    for _ in range(50):
        s_nodes = np.linspace(0, L, 257)

        def m(s, slope_nodes=slope.copy()):
            return area_m * p.field * np.sin(p.field_angle - k * s - np.interp(s, s_nodes, slope_nodes))

        base.couple = m
        sol = base.solve(256)
        if np.max(np.abs(sol.slope - slope)) < 1e-16:
            break
        slope = sol.slope.copy()
    theta = np.max(np.abs(lin.slope))
    err = relative_error(lin.w, sol.w)
    report(f"follower linearisation vs nonlinear (theta_max {theta:.1e})", err, 1e-6)
    assert err < 1e-6
    # and the linearisation matters at this size: the dead couple differs by O(theta)
    dead = floating_sheet(p, follower=False).solve(256)
    assert relative_error(dead.w, sol.w) > 10 * err


@pytest.mark.parametrize("field", [0.0, 1e-4])
def test_floating_sheet_balances_force(report, field):
    """v = 1 lies in the Hermite space, so the discrete floating sheet balances vertical forces
    exactly: int (q - K w) ds + sum_e (f_e - k_e w_e) = 0 (Eqs. 3-5 summed; the couple and the
    tension exert no net vertical force). Relative to the largest term; rounding only (128 elements: 1e-9)."""
    p = FloatingSheet(length=L, width=1.31e-3, thickness=0.106e-3, youngs_modulus=0.165e6,
                      magnetization=45e3, field=field, field_angle=np.radians(72))
    beam = floating_sheet(p)
    sol = beam.solve(128)
    K, q = beam.foundation, beam.load
    (k0, k1), (f0, f1) = beam.end_springs, beam.end_forces
    interface = K * sol.integral("1")
    net = q * L - interface + f0 + f1 - k0 * sol.w[0] - k1 * sol.w[-1]
    err = abs(net) / max(abs(interface), q * L)
    report(f"floating sheet net vertical force at {field} T", err, 1e-9)
    assert err < 1e-9
