"""magsheet's small-deflection statics against the scikit-fem references (statics issue item 7).

Each case writes a scene, runs ``magsheet statics SCENE --json --shapes`` (CONTRACTS.md 7) and
compares every field direction's w(s) with the reference evaluated at magsheet's nodes:
error = max |w - w_ref| / max |w_ref|, required below 1e-6.

Both sides are converged: the references by mesh doubling (Beam.converged, estimate < 1e-9);
magsheet (O(h^4) scheme) at 1000 elements, and the error of magsheet at 500 elements is printed
beside it to show that it is converged too.

Fields are chosen small (magnetoelastic number A M B L^2 / EI ~ 1e-3) so that the terms the
linear references drop are below 1e-7 relative: they keep the follower couple's first-order
term c(s) w' and drop O(w'^2); on water they linearise sin/cos(theta_t) (O(theta_t^2)).
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from reference_beams import (Beam, FloatingSheet, floating_sheet, magnetic_couple,
                             relative_error)

TOL = 1e-6
ELEMENTS = 1000

TABLE1 = dict(length=4.59e-3, width=1.31e-3, thickness=0.106e-3, youngs_modulus=0.165e6,
              magnetization=45e3)
FIG10 = dict(length=2.20e-3, width=0.66e-3, thickness=0.03e-3, youngs_modulus=0.165e6,
             magnetization=45e3)


def scene_text(sheet, field_t, angles, medium, boundary, extra_boundary="", elements=ELEMENTS):
    return f"""
[sheet]
length = {sheet['length']}
width = {sheet['width']}
thickness = {sheet['thickness']}
youngs_modulus = {sheet['youngs_modulus']}

[magnetization]
profile = "sinusoidal"
magnitude = {sheet['magnetization']}

[field]
kind = "constant"
magnitude = {field_t}
angle = 0.0
angles = {angles}

[environment]
medium = "{medium}"
meniscus = "seed-linear"

[boundary]
kind = "{boundary}"
{extra_boundary}

[solver]
elements = {elements}
tolerance = 1e-10
large_deflection = false
statics_method = "newton"
"""


def run_statics(run_magsheet, tmp_path, text, name):
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    out = run_magsheet("statics", path, "--json", "--shapes")
    assert out["frames"], "no frames"
    for f in out["frames"]:
        for key in ("field_angle_rad", "s_m", "w_m"):
            assert key in f, f"frame lacks {key}: {sorted(f)}"
    return out


def couple_args(sheet, field_t, angle):
    area_m = sheet["width"] * sheet["thickness"] * sheet["magnetization"]
    return magnetic_couple(area_m, field_t, angle, sheet["length"], follower=True)


def ei_of(sheet):
    return sheet["youngs_modulus"] * sheet["width"] * sheet["thickness"] ** 3 / 12


def compare(report, label, frames, frames_coarse, reference_for):
    worst = 0.0
    for f, fc in zip(frames, frames_coarse):
        ref = reference_for(f)
        s = np.asarray(f["s_m"])
        w_ref = ref.w_at(s)
        err = relative_error(np.asarray(f["w_m"]), w_ref)
        err_c = relative_error(np.asarray(fc["w_m"]), ref.w_at(np.asarray(fc["s_m"])))
        report(f"{label} at {np.degrees(f['field_angle_rad']):.0f} deg "
               f"(magsheet {ELEMENTS // 2} el.: {err_c:.1e})", err, TOL)
        worst = max(worst, err)
    assert worst < TOL, f"{label}: worst error {worst:.3e}"


def both(run_magsheet, tmp_path, name, **kw):
    fine = run_statics(run_magsheet, tmp_path, scene_text(**kw), name)
    coarse = run_statics(run_magsheet, tmp_path, scene_text(elements=ELEMENTS // 2, **kw),
                         name + "_coarse")
    return fine["frames"], coarse["frames"]


@pytest.mark.parametrize("kind", ["pinned", "clamped"])
def test_framed_sheet_span_equals_length(run_magsheet, tmp_path, report, kind):
    sheet, field_t = FIG10, 1e-7
    frames, coarse = both(run_magsheet, tmp_path, kind, sheet=sheet, field_t=field_t,
                          angles=4, medium="submerged", boundary=kind,
                          extra_boundary=f'frame_span = {sheet["length"]}\nframe = "fixed"')

    def ref(f):
        beam = Beam(length=sheet["length"], ei=ei_of(sheet), left=kind, right=kind,
                    **couple_args(sheet, field_t, f["field_angle_rad"]))
        return beam.converged()[0]

    compare(report, f"{kind}-{kind} sheet", frames, coarse, ref)


def test_submerged_free_sheet_held(run_magsheet, tmp_path, report):
    """Free sheet under water with its orientation held: a uniform holding couple takes the net
    torque; w measured from the mean line (int w = int w (s - L/2) = 0), as magsheet's doc says."""
    sheet, field_t = FIG10, 1e-7
    frames, coarse = both(run_magsheet, tmp_path, "held", sheet=sheet, field_t=field_t,
                          angles=6, medium="submerged", boundary="free",
                          extra_boundary='orientation = "held"')

    def ref(f):
        beam = Beam(length=sheet["length"], ei=ei_of(sheet), holding_couple=True, gauge="mean",
                    **couple_args(sheet, field_t, f["field_angle_rad"]))
        return beam.converged()[0]

    compare(report, "submerged free sheet (held)", frames, coarse, ref)


def test_submerged_free_sheet_torque_balance(run_magsheet, tmp_path, report):
    """Free sheet that turns until the net torque vanishes. The reference finds the rigid
    rotation b0 itself: the net torque int A M B sin(phi - b0 - k s - w'(s)) ds of the linear
    follower solution for the effective field angle phi - b0, root-found near magsheet's b0;
    then the shapes are compared. For lambda = L the torque is second order in B and its roots
    are spaced by about pi/2, so a bracket of +-0.3 rad around magsheet's value is unambiguous."""
    sheet, field_t = FIG10, 1e-7
    frames, coarse = both(run_magsheet, tmp_path, "torque", sheet=sheet, field_t=field_t,
                          angles=4, medium="submerged", boundary="free",
                          extra_boundary='orientation = "torque-balance"')
    L = sheet["length"]
    area_m = sheet["width"] * sheet["thickness"] * sheet["magnetization"]
    k = 2 * np.pi / L
    xs = np.linspace(0, L, 4001)

    def beam_for(eff):
        return Beam(length=L, ei=ei_of(sheet), gauge="mean",
                    **couple_args(sheet, field_t, eff))

    def torque(eff):
        sol = beam_for(eff).solve(128)
        slope = np.interp(xs, sol.s, sol.slope)
        m = area_m * field_t * np.sin(eff - k * xs - slope)
        return np.trapezoid(m, xs)

    refs = {}
    for f in frames:
        b0 = f["rotation_rad"]
        phi = f["field_angle_rad"]
        eff = brentq(torque, phi - b0 - 0.3, phi - b0 + 0.3, xtol=1e-14)
        b0_ref = phi - eff
        err_b0 = abs(np.angle(np.exp(1j * (b0 - b0_ref))))
        report(f"torque-balance rotation at {np.degrees(phi):.0f} deg (rad)", err_b0, 1e-4)
        assert err_b0 < 1e-4
        refs[phi] = beam_for(eff).converged()[0]

    compare(report, "submerged free sheet (torque balance)", frames, coarse,
            lambda f: refs[f["field_angle_rad"]])


def test_floating_sheet_small_field(run_magsheet, tmp_path, report):
    """The linearised floating sheet (tension gamma W, foundation rho g W + 2 gamma b, end
    springs gamma W b, constant meniscus forces from Eq. 16's intercept)."""
    sheet, field_t = TABLE1, 1e-5
    frames, coarse = both(run_magsheet, tmp_path, "floating", sheet=sheet, field_t=field_t,
                          angles=10, medium="on-water", boundary="free")

    def ref(f):
        p = FloatingSheet(field=field_t, field_angle=f["field_angle_rad"], **sheet)
        return floating_sheet(p).converged()[0]

    compare(report, "floating sheet", frames, coarse, ref)
