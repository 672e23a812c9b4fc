"""magsheet's IDA dynamics against a scikit-fem beam solved in time: a small-amplitude free-free
sheet fully submerged in a viscous liquid, driven by the rotating field's couple on its sinusoidal
magnetization (model and scheme: reference_dynamic_beam.py).

Why free-free and not clamped-clamped at span = L: magsheet's rod is inextensible, and an
inextensible rod whose ends are held at the distance L of its own length cannot deflect at all
(any w != 0 shortens the chord by int w_s^2 / 2); magsheet refuses that start (singular consistent
initial conditions). The linear Euler-Bernoulli clamped-clamped beam is the extensible one, a
different problem. The free sheet has no such constraint: its rigid modes are fixed by the drag,
in both models alike.

Setup: the Table 1 sheet (4.59 x 1.31 x 0.106 mm, 0.165 MPa, 45 kA/m, lambda = L) in a field of
0.05 mT rotating ccw at 40 Hz, switched on at t = 0 on the flat sheet; isotropic drag
xi_n = xi_t = 0.3 Pa*s (a viscous liquid; omega xi_n / (EI k^4) ~ 1 for k = 2 pi / L, so drag
and bending both matter). Isotropic drag makes f = -xi v exact, so the only differences between
the models are (a) the geometric nonlinearity, O(theta^2) relative, theta_max = 0.016 here, and
(b) discretization: magsheet's staggered scheme is second order in h (the reference's Hermite
elements are fourth order and its BDF2 step is checked by halving dt).

Measure: max over the frames t = T/10 .. 2 T and the nodes of |z_magsheet - w_ref|, relative to
max |w_ref|.
"""

from __future__ import annotations

from functools import lru_cache

import h5py
import numpy as np
import pytest

from reference_dynamic_beam import DrivenFreeBeam, rotating_field

LENGTH, WIDTH, THICK, YOUNG, MAG = 4.59e-3, 1.31e-3, 0.106e-3, 0.165e6, 45e3
FREQ, XI = 40.0, 0.3
PERIOD = 1 / FREQ
REF_ELEMENTS = 64           # Hermite: nodal error ~ h^4, negligible here
FRAMES = np.arange(21) * PERIOD / 10

SCENE = """
[sheet]
length = "4.59 mm"
width = "1.31 mm"
thickness = "0.106 mm"
youngs_modulus = "0.165 MPa"
[magnetization]
profile = "sinusoidal"
magnitude = "45 kA/m"
[field]
kind = "rotating"
magnitude = "{b} T"
frequency = "40 Hz"
sense = "ccw"
[environment]
medium = "submerged"
[fluid]
model = "rft"
drag_normal = "0.3 Pa*s"
drag_tangential = "0.3 Pa*s"
[boundary]
kind = "free"
[solver]
elements = {n}
rtol = 1e-9
atol = 1e-14
periods = 2
frames_per_period = 10
"""


def beam(b: float) -> DrivenFreeBeam:
    return DrivenFreeBeam(length=LENGTH, ei=YOUNG * WIDTH * THICK**3 / 12, xi_n=XI,
                          area_m=WIDTH * THICK * MAG, wavelength=LENGTH,
                          field=rotating_field(b, FREQ))


@lru_cache(maxsize=None)
def reference(b: float, steps_per_period: int = 2000) -> np.ndarray:
    s, w = beam(b).solve(REF_ELEMENTS, PERIOD / steps_per_period, FRAMES)
    return w


def magsheet_z(run_magsheet, tmp_path, b: float, elements: int) -> np.ndarray:
    """z of magsheet's frames at the reference's nodes (every elements/64-th node)."""
    scene = tmp_path / f"beam_{elements}_{b:g}.toml"
    scene.write_text(SCENE.format(b=b, n=elements))
    out = tmp_path / f"beam_{elements}_{b:g}.h5"
    run_magsheet("run", scene, "-o", out, "--force", "--json")
    with h5py.File(out, "r") as f:
        t = f["frames/time"][:]
        z = f["frames/z"][:]
        s = f["mesh/s"][:]
    assert np.allclose(t, FRAMES, rtol=0, atol=1e-12 * PERIOD), t
    step = elements // REF_ELEMENTS
    assert np.allclose(s[::step], np.linspace(0, LENGTH, REF_ELEMENTS + 1), atol=1e-15)
    return z[:, ::step]


def rel(a: np.ndarray, ref: np.ndarray) -> float:
    return float(np.max(np.abs(a[1:] - ref[1:])) / np.max(np.abs(ref)))


def test_reference_time_step_is_converged(report):
    """BDF2 of the reference: the differences to the dt = T/2000 solution from T/500 and T/1000
    fall by 5 = (1 - 1/16) / (1/4 - 1/16) for a second-order scheme; the error of T/2000 is then
    about |w_1000 - w_2000| / 3, which must be far below the magsheet tolerances (1e-3)."""
    w500, w1000, w2000 = (reference(5e-5, n) for n in (500, 1000, 2000))
    d500, d1000 = rel(w500, w2000), rel(w1000, w2000)
    report("reference BDF2 |w(T/500) - w(T/2000)| / max|w|", d500, 1e-3)
    report("reference BDF2 |w(T/1000) - w(T/2000)| / max|w|", d1000, 1e-4)
    ratio = d500 / d1000
    print(f"dt-halving ratio {ratio:.2f} (second order: 5); error of dt = T/2000 ~ {d1000 / 3:.2e}")
    assert 4.0 < ratio < 6.0
    assert d1000 / 3 < 1e-5


def test_reference_quasi_static_limit_matches_static_beam(report):
    """The reference integrator against the (separately validated) static scikit-fem beam: a
    constant field, dead couple (no follower part), after many relaxation times the elastic shape
    (rigid part removed) equals the static free-beam solution of reference_beams.py."""
    from reference_beams import Beam, magnetic_couple, remove_rigid

    b, angle = 5e-5, 0.7
    ei = YOUNG * WIDTH * THICK**3 / 12
    am = WIDTH * THICK * MAG
    relax = XI * LENGTH**4 / (ei * 4.730**4)           # slowest free-free bending mode
    t_end = 30 * relax                                   # its amplitude e^-30 by then
    dyn = DrivenFreeBeam(LENGTH, ei, XI, am, LENGTH,
                         field=lambda t: (b * np.cos(angle), b * np.sin(angle)), follower=False)
    s, w = dyn.solve(REF_ELEMENTS, t_end / 4000, np.array([t_end]))
    static = Beam(length=LENGTH, ei=ei,
                  **magnetic_couple(am, b, angle, LENGTH, follower=False)).solve(REF_ELEMENTS)
    ws = remove_rigid(static.s, static.w)
    err = float(np.max(np.abs(remove_rigid(s, w[0]) - ws)) / np.max(np.abs(ws)))
    report("reference dynamics -> statics (constant field, 30 relaxation times)", err, 1e-6)
    assert err < 1e-6


def test_magsheet_dynamics_vs_skfem_beam(run_magsheet, tmp_path, report):
    b = 5e-5
    ref = reference(b)
    z64 = magsheet_z(run_magsheet, tmp_path, b, 64)
    z128 = magsheet_z(run_magsheet, tmp_path, b, 128)
    e64, e128 = rel(z64, ref), rel(z128, ref)
    theta_max = float(np.max(np.abs(np.diff(ref, axis=1))) / (LENGTH / REF_ELEMENTS))
    # Richardson extrapolation of magsheet's second-order scheme: what remains is the
    # nonlinearity (and the reference's ~3e-6 time error)
    rich = rel((4 * z128 - z64) / 3, ref)
    order = np.log2(e64 / e128)
    per_frame = [float(np.max(np.abs(z128[k] - ref[k])) / np.max(np.abs(ref))) for k in (2, 5, 10, 15, 20)]
    print("t/T = 0.2, 0.5, 1, 1.5, 2: 128-element error", ", ".join(f"{e:.2e}" for e in per_frame))
    print(f"theta_max = {theta_max:.4f}, theta_max^2 = {theta_max**2:.2e}, observed order {order:.2f}")
    # 64 elements: C (h/L)^2 with C ~ 7.5 (measured) -> 1.8e-3; 128: 4.6e-4; plus O(theta^2)
    # ~ 2.6e-4 at most: tolerances 4e-3 and 1e-3.
    report("magsheet (64 elements) vs scikit-fem beam, max |z - w| / max |w|", e64, 4e-3)
    report("magsheet (128 elements) vs scikit-fem beam, max |z - w| / max |w|", e128, 1e-3)
    # what is left after removing the h^2 error must be below the nonlinearity's size theta^2
    report("magsheet Richardson (64, 128) vs scikit-fem beam", rich, theta_max**2)
    assert e64 < 4e-3 and e128 < 1e-3
    assert 1.7 < order < 2.3, f"observed order {order}"
    assert rich < theta_max**2
    # The comparison discriminates: the opposite sign of d tau/ds is off by 2, and dropping the
    # follower part of the couple (c w_s, O(theta) relative) is off by far more than the
    # tolerance -- magsheet's couple follows the slope as the reference's does.
    flipped = rel(z128, -ref)
    _, w_dead = DrivenFreeBeam(**{**beam(b).__dict__, "follower": False}).solve(
        REF_ELEMENTS, PERIOD / 2000, FRAMES)
    dead = rel(z128, w_dead)
    print(f"against the opposite sign: {flipped:.2f}; against the dead-couple model: {dead:.2e}")
    assert flipped > 1.5
    assert dead > 10 * e128


def test_remaining_gap_is_the_quadratic_nonlinearity(run_magsheet, tmp_path, report):
    """Halving the field halves theta: the Richardson-extrapolated gap (the part of the error
    that is not discretization) must fall by about 4 if it is the O(theta^2) nonlinearity."""
    gaps = []
    for b in (5e-5, 2.5e-5):
        ref = reference(b)
        z64 = magsheet_z(run_magsheet, tmp_path, b, 64)
        z128 = magsheet_z(run_magsheet, tmp_path, b, 128)
        gaps.append(rel((4 * z128 - z64) / 3, ref))
    ratio = gaps[0] / gaps[1]
    print(f"Richardson gap {gaps[0]:.2e} at 0.05 mT, {gaps[1]:.2e} at 0.025 mT: ratio {ratio:.2f}")
    report("nonlinear gap ratio when B halves, |ratio - 4|", abs(ratio - 4), 1.0)
    assert 3.0 < ratio < 5.0
