"""`magsheet impedance SCENE.toml`: the travelling-wave form of the 3-D oscillatory solver, checked
from outside against references written here independently: Sader's strip law
(reference_sader.py, scipy's Bessel functions), the closed-form plane sheet 2 mu q (q + k) / k
(derived in physics/src/fluid/travelling_wave.rs), the half-space rule (a floating sheet carries
exactly half the submerged one's load) and the harmonics' wavenumbers. Coarse grids: a few
seconds in all.
"""
from __future__ import annotations

import numpy as np
import pytest

from conftest import REPO
from reference_sader import Blade

FIG9 = REPO / "scenes" / "run_floating_fig9.toml"
RHO, NU, W, L, F = 1000.0, 1e-6, 0.85e-3, 1.85e-3, 40.0


def plane_sheet(omega, k, faces):
    """W times the plane sheet's impedance per area, 2 mu q (q + k) / k per two faces."""
    mu = RHO * NU
    q = np.sqrt(k * k + 1j * omega / NU)
    return faces / 2 * W * 2 * mu * q * (q + k) / k


def test_fig9_sheet_against_the_strip_and_the_plane_sheet(run_magsheet, report):
    # Massless (the scene is shipped with the unsteady fluid): the rod's kernel column is absent.
    out = run_magsheet("impedance", FIG9, "--harmonics", "3", "--grid", "20x6", "--json",
                       "--set", "fluid.model=rft")
    assert out["half_space"] is True
    k = 2 * np.pi / L
    assert np.allclose(out["wavenumber_per_m"], [k, 2 * k, 3 * k], rtol=1e-12)
    assert np.allclose(out["frequencies_Hz"], [F, 2 * F, 3 * F], rtol=1e-12)
    omega = 2 * np.pi * np.array(out["frequencies_Hz"])
    m, c = Blade(W, RHO, NU, immersion=0.5).mass_damping(omega)
    # Sader's function: Amos' Bessel functions (Rust) against scipy's (Python) to round-off
    strip_err = max(np.max(np.abs(np.array(out["strip_impedance_re"]) / c - 1)),
                    np.max(np.abs(np.array(out["strip_impedance_im"]) / (omega * m) - 1)))
    report("strip law against reference_sader", strip_err, 1e-9)
    assert strip_err < 1e-9
    plane = plane_sheet(omega, np.array(out["wavenumber_per_m"]), faces=1)
    plane_err = max(np.max(np.abs(np.array(out["plane_sheet_re"]) / plane.real - 1)),
                    np.max(np.abs(np.array(out["plane_sheet_im"]) / plane.imag - 1)))
    report("plane sheet against the closed form", plane_err, 1e-9)
    assert plane_err < 1e-9
    # the 3-D sheet's damping lies between the plane sheet's and the strip's (the edges add to
    # the plane sheet, the wave takes from the strip) at these kW = 2.9 to 8.7; its added mass
    # is below the strip's (on this one-wavelength sheet even below the plane sheet's: the ends)
    z_re, z_im = np.array(out["normal_impedance_re"]), np.array(out["normal_impedance_im"])
    assert np.all((plane.real < z_re) & (z_re < c)), (plane.real, z_re, c)
    assert np.all(z_im < omega * m), (z_im, omega * m)
    assert np.allclose(out["damping_ratio"], z_re / c, rtol=1e-12)
    # no rod column: the run above is RFT
    assert out["rod_impedance_re"] is None


def test_floating_is_half_the_submerged_sheet(run_magsheet):
    args = ("impedance", FIG9, "--grid", "10x6", "--wavelength", "1 mm", "--json")
    floating = run_magsheet(*args)
    submerged = run_magsheet(*args, "--set", "environment.medium=submerged")
    assert submerged["half_space"] is False
    for key in ("normal_impedance_re", "normal_impedance_im", "strip_impedance_re"):
        assert np.allclose(floating[key], np.array(submerged[key]) / 2, rtol=1e-12), key
    assert np.isclose(floating["kappa"][0], 2 * np.pi * W / 1e-3, rtol=1e-12)


def test_rod_column_with_the_unsteady_fluid(run_magsheet):
    out = run_magsheet("impedance", FIG9, "--grid", "10x6", "--json",
                       "--set", "fluid.model=unsteady", "--set", "sheet.density=1876 kg/m^3",
                       "--set", "solver.inertia=true")
    # the rod's kernel carries the corrected damping: below the strip's, a positive number
    rod = out["rod_impedance_re"][0]
    assert 0 < rod < out["strip_impedance_re"][0]
    assert out["warnings"] == []


def test_rigid_lid_rod_column_is_flagged(run_magsheet):
    """With the rigid lid the rod's kernel carries the lid's added mass while the 3-D half-space
    stays pressure-release: the rod column's added mass then grows by the lid's ratio R(kW) > 1
    (physics/src/fluid/surface_lid.rs) against the same solver column, and a warning says so."""
    args = ("impedance", FIG9, "--grid", "10x6", "--json", "--set", "fluid.model=unsteady",
            "--set", "sheet.density=1876 kg/m^3", "--set", "solver.inertia=true")
    release = run_magsheet(*args)
    lid = run_magsheet(*args, "--set", "fluid.surface=rigid-lid")
    assert np.allclose(lid["normal_impedance_im"], release["normal_impedance_im"], rtol=1e-12)
    assert lid["rod_impedance_im"][0] > release["rod_impedance_im"][0]
    assert any("rigid-lid" in w and "pressure-release" in w for w in lid["warnings"]), lid


@pytest.mark.parametrize("args, named", [
    (("--set", "magnetization.profile=uniform"), "--wavelength"),
    (("--grid", "0x4"), "--grid"),
    (("--harmonics", "2", "--frequencies", "40"), "--harmonics"),
    (("--wavelength", "-1 mm"), "--wavelength"),
])
def test_bad_options_are_refused_naming_them(magsheet_bin, args, named):
    import subprocess
    proc = subprocess.run([str(magsheet_bin), "impedance", str(FIG9), *args],
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode != 0 and named in proc.stderr, proc.stderr
