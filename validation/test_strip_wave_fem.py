"""The cross-section reference for the travelling-wave impedance (reference_strip_wave.py, an
infinitely long strip solved with scikit-fem) checked against Sader's strip, recomputed at the
Fig. 9 drive against the stored bench/strip_wave_fem.csv, and the rod's law (the finite-width
correction table times Sader's strip, as `magsheet impedance` prints it) checked against the
stored FEM values at the seed's sheets and harmonics. About 8 s on the loaded machine.
"""
from __future__ import annotations

import csv

import numpy as np
import pytest

from conftest import REPO
from reference_strip_wave import StripWave, solve

CSV = REPO / "bench" / "strip_wave_fem.csv"
COARSE = 0.25  # the refinement factor of the recomputation (the CSV's seed rows: 0.35)
# Refinement study at the Fig. 9 drive (s = 0.25, 0.35, 0.5, cells / sqrt 2 each step): observed
# order 3.2 (C_d) and 3.5 (C_m), the limit 0.61178 +- 4e-5; s = 0.25 lies 5.9e-4 (C_d) and
# 4.6e-4 (C_m) from it. 1e-3 allows that with margin (the solve is deterministic).
TOL_RECOMPUTE = 1e-3
# k = 0 against Sader: Sader's rational fit is stated to 0.1 %; measured +0.07 to +0.11 % (C_d),
# +0.01 to +0.05 % (C_m) at Re_w 10, 100, 1000. The width difference against the plane sheet
# (the edges cancel to e^{-kW}): measured 3e-5; 1e-3 leaves room for the FEM error of the two.
TOL_CHECKS = {"check": 3e-3, "plane": 1e-3}
# The rod's law: the correction table's stated error, grid about 1 % plus the interpolation's
# -1.5 to +2.3 % between nodes, plus the FEM's below 0.1 %: 3.4 %.
TOL_ROD = 3.5e-2


def rows(kind):
    with open(CSV) as f:
        return [r for r in csv.DictReader(f) if r["kind"] == kind]


def test_zero_wavenumber_is_sader_strip(report):
    # k = 0 is the 2-D oscillating strip: Sader's Gamma (Tuck's exact solution through Sader's
    # rational fit, which he states to 0.1 %); the FEM at this coarse mesh is within 0.1 % of
    # its finer runs (bench/strip_wave_fem.csv). 0.3 % allows both.
    wave = StripWave(0.0, 45.0)
    z, zs = solve(wave, COARSE).impedance, wave.sader_strip()
    err = max(abs(z.real / zs.real - 1), abs(z.imag / zs.imag - 1))
    report("k = 0 strip FEM against Sader, Re_w 45", err, 3e-3)
    assert err < 3e-3


def test_fig9_drive_recomputed_against_the_stored_limit(report):
    (limit,) = rows("extrapolated")
    kw, re = float(limit["kW"]), float(limit["Re_w"])
    wave = StripWave(kw, re)
    z, zs = solve(wave, COARSE).impedance, wave.sader_strip()
    err_d = abs(z.real / zs.real / float(limit["fem_Cd"]) - 1)
    err_m = abs(z.imag / zs.imag / float(limit["fem_Cm"]) - 1)
    report("Fig. 9 drive C_d at s = 0.25 against the extrapolated limit", err_d, TOL_RECOMPUTE)
    report("Fig. 9 drive C_m at s = 0.25 against the extrapolated limit", err_m, TOL_RECOMPUTE)
    assert err_d < TOL_RECOMPUTE and err_m < TOL_RECOMPUTE


def test_stored_checks_hold():
    for r in rows("check") + rows("plane"):
        for got, want in (("fem_Cd", "reference_re"), ("fem_Cm", "reference_im")):
            assert abs(float(r[got]) / float(r[want]) - 1) < TOL_CHECKS[r["kind"]], r


@pytest.mark.parametrize("row", rows("seed"), ids=lambda r: f"{r['sheet']}-n{r['harmonic']}")
def test_rod_law_damping_against_the_fem(row, report):
    # The table was calibrated on sheets 3-6 W long (the 3-D solver's middle half), the FEM's
    # strip is infinitely long: their difference is part of what this measures (TOL_ROD above).
    err = float(row["rod_Cd"]) / float(row["fem_Cd"]) - 1
    report(f"rod C_d / FEM C_d - 1, {row['sheet']} n = {row['harmonic']}", abs(err), TOL_ROD)
    assert abs(err) < TOL_ROD
