"""The meniscus law (seed Eqs. 15-16): scipy's solution of Eq. 15 with the seed's boundary
conditions, against its closed form and against ``magsheet meniscus --json``."""

import numpy as np
import pytest

from reference_meniscus import (capillary_length, depth, depth_closed_form, line_fit)


@pytest.mark.parametrize("theta", [-1.0, -0.3, 0.01, 0.3, 1.0])
def test_bvp_matches_first_integral(report, theta):
    """solve_bvp on [0, 0.02 m] vs h(0) = -2 l_c sin(theta/2) on the half line: they differ by
    the truncation at x = 0.02 m = 7.4 l_c, ~2 exp(-2 X / l_c) = 8e-7 relative; allowed 2e-6."""
    err = abs(depth(theta) / depth_closed_form(theta) - 1)
    report(f"Eq. 15 solve_bvp vs closed form at theta_t = {theta}", err, 2e-6)
    assert err < 2e-6


def test_small_angle_slope_is_inverse_capillary_length(report):
    """d theta_t / d h(0) -> -1/l_c = -368.9 rad/m for water: the seed's -384.7 is a fit over a
    finite angle range (the law steepens: theta = -2 asin(h / 2 l_c))."""
    h = np.array([depth(t) for t in (-1e-3, 1e-3)])
    slope = 2e-3 / (h[1] - h[0])
    err = abs(slope * capillary_length() + 1)
    report("small-angle slope vs -1/l_c", err, 1e-5)
    assert err < 1e-5


def test_magsheet_meniscus_table_and_fit(run_magsheet, report):
    out = run_magsheet("meniscus", "--json")
    table = out["table"]
    assert len(table) >= 3
    theta = np.array([r["theta_t_rad"] for r in table])
    h0 = np.array([r["h0_m"] for r in table])
    ref = np.array([depth(t) for t in theta])
    scale = np.max(np.abs(ref))
    err = float(np.max(np.abs(h0 - ref)) / scale)
    report("magsheet meniscus table h0(theta_t) vs scipy", err, 1e-6)
    assert err < 1e-6
    slope, intercept, r2 = line_fit(ref, theta)
    fit = out["fit"]
    err_slope = abs(fit["slope_rad_per_m"] / slope - 1)
    report("magsheet meniscus fit slope vs scipy fit", err_slope, 1e-6)
    assert err_slope < 1e-6
    err_int = abs(fit["intercept_rad"] - intercept)
    report("magsheet meniscus fit intercept vs scipy fit (rad)", err_int, 1e-8)
    assert err_int < 1e-8
    print(f"fit over |theta_t| <= {np.max(np.abs(theta)):.3f} rad: slope {slope:.2f} rad/m "
          f"(seed -384.7), intercept {intercept:.3e} rad (seed 7.652e-6), R^2 {r2:.5f}")
