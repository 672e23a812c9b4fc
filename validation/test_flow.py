"""`magsheet flow`: the fluid velocity around a Stokeslet swimmer (the seed's PIV picture, Fig. 13).

The shipped example `scenes/flow_underwater_fig13.toml` (the Fig. 11 sheet clamped in a fixed
frame, Stokeslets on its surface) is run twice, with the field turning ccw (as shipped) and cw
(`--set field.sense=cw`), and its flow evaluated on the sheet's mid-plane y = 0. Three checks
with answers known without magsheet:

* **Reversal.** Turning the field the other way mirrors the motion about the sheet's middle
  (x -> L - x), so on a plane symmetric about the middle the period-mean u_x changes sign with
  the same size. The discrete problem has the same symmetry (symmetric grid and mesh); what is
  left is the solver's tolerance (rtol 1e-5, a few 1e-4 measured): 1 % allowed.
* **Direction.** A sheet held in place pushes the fluid the way its wave travels (Taylor 1951:
  a free sheet swims against its wave). The wave's direction is read off the stored shapes
  independently of any flow: the phase of the first time harmonic of z(s, t) grows along s for a
  wave travelling towards +x.
* **Far field.** Far from a body, Stokes flow is the Stokeslet of the net force on the fluid:
  u = (I/r + d d/r^3) F / (8 pi mu), here written in numpy. Over a period the sheet's mean force
  on the fluid is minus the mean force on the frame that `magsheet run` reports (the sheet's
  momentum is periodic, the magnetic body force of a uniform field is zero), so the period-mean
  far field must be the Stokeslet of minus the run's thrust. The next term (force dipole) falls
  off as L/r (measured 1e-2 in all at r >= 20 mm, 3e-4 beyond 40 mm); the run's thrust and the
  flow's force
  differ by 0.3 % (the run reuses its mobility while the shape moves less than its geometry
  tolerance, and the flow's period mean is a 20-frame rectangle rule, the run's an exact
  impulse). 2 % allowed at r >= 20 mm.
"""

from __future__ import annotations

import json
import subprocess

import h5py
import numpy as np
import pytest

from conftest import REPO

SCENE = REPO / "scenes" / "flow_underwater_fig13.toml"
FREQUENCY = 40.0  # Hz, the scene's field frequency
MU = 1e-3  # Pa s, water at 1 cSt
CENTRE = 1.05e-3  # m, the middle of the 2.1 mm frame span (x of the sheet's midpoint)


def _run(binary, *args):
    proc = subprocess.run([str(binary), *map(str, args)], capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, f"magsheet {' '.join(map(str, args))}: {proc.stderr}"
    return proc.stdout


@pytest.fixture(scope="module")
def runs(magsheet_bin, tmp_path_factory):
    """Both senses: run JSON, run file, flow JSON and flow file on y = 0."""
    out = {}
    d = tmp_path_factory.mktemp("flow")
    for sense in ("ccw", "cw"):
        run_file = d / f"{sense}.h5"
        run = json.loads(_run(magsheet_bin, "run", SCENE, "--set", f"field.sense={sense}",
                              "-o", run_file, "--json"))
        flow_file = d / f"{sense}_flow.h5"
        flow = json.loads(_run(magsheet_bin, "flow", run_file, "--plane", "y=0",
                               "--x", "-2mm:4.2mm:63", "--z", "-2mm:2mm:41",
                               "-o", flow_file, "--json"))
        out[sense] = (run, run_file, flow, flow_file)
    return out


def test_mean_flow_reverses_with_the_field_sense(runs, report):
    ccw, cw = runs["ccw"][2]["mean_ux_m_s"], runs["cw"][2]["mean_ux_m_s"]
    assert ccw * cw < 0
    err = abs(ccw + cw) / abs(ccw)
    report("flow: mean u_x, ccw + cw relative to ccw", err, 1e-2)
    assert err < 1e-2, (ccw, cw)


def _wave_direction(run_file):
    """+1 when the shapes' wave travels towards +x, -1 towards -x (module doc)."""
    with h5py.File(run_file) as f:
        t, z, s = f["frames/time"][:], f["frames/z"][:], f["mesh/s"][:]
    last = t > t[-1] - 1.0 / FREQUENCY + 1e-9
    harmonic = (z[last] * np.exp(2j * np.pi * FREQUENCY * t[last])[:, None]).sum(axis=0)
    slope = np.polyfit(s, np.unwrap(np.angle(harmonic)), 1)[0]
    return np.sign(slope)


def test_mean_flow_goes_the_way_the_wave_travels(runs):
    for sense in ("ccw", "cw"):
        _, run_file, flow, _ = runs[sense]
        assert np.sign(flow["mean_ux_m_s"]) == _wave_direction(run_file), sense


def test_far_field_is_the_stokeslet_of_the_frame_force(runs, magsheet_bin, tmp_path, report):
    run, run_file, _, _ = runs["ccw"]
    force = -np.array([run["thrust_N"][0], 0.0, run["thrust_N"][1]])
    far = tmp_path / "far.h5"
    _run(magsheet_bin, "flow", run_file, "--plane", "y=0", "--x", "-60mm:60mm:7",
         "--z", "-60mm:60mm:7", "-o", far)
    with h5py.File(far) as f:
        points = f["flow/points"][:].reshape(-1, 3)
        mean = f["flow/mean_velocity"][:].reshape(-1, 3)
    worst = 0.0
    for p, u in zip(points, mean):
        d = p - np.array([CENTRE, 0.0, 0.0])
        r = np.linalg.norm(d)
        if r < 20e-3:
            continue
        stokeslet = (np.eye(3) / r + np.outer(d, d) / r**3) @ force / (8 * np.pi * MU)
        worst = max(worst, np.linalg.norm(u - stokeslet) / np.linalg.norm(stokeslet))
    report("flow: far field against the Stokeslet of -thrust (r >= 20 mm)", worst, 2e-2)
    assert worst < 2e-2


def test_flow_file_holds_what_docs_say(runs):
    _, _, flow, flow_file = runs["ccw"]
    with h5py.File(flow_file) as f:
        assert f.attrs["run_kind"] == "flow"
        frames = f["flow/time"].shape[0]
        assert frames == flow["frames"] == 20
        assert f["flow/velocity"].shape == (frames, 41, 63, 3)
        assert f["flow/mean_velocity"].shape == (41, 63, 3)
        assert f["flow/mean_velocity"].attrs["units"] == "m/s"
        # The stored mean is the mean of the stored frames.
        np.testing.assert_allclose(f["flow/velocity"][:].mean(axis=0), f["flow/mean_velocity"][:],
                                   rtol=1e-12, atol=1e-15)


def test_flow_refuses_what_it_cannot_evaluate(magsheet_bin, tmp_path):
    def refused(*args):
        proc = subprocess.run([str(magsheet_bin), *map(str, args)], capture_output=True,
                              text=True, timeout=600)
        assert proc.returncode != 0
        return proc.stderr

    rft = tmp_path / "rft.h5"
    _run(magsheet_bin, "run", SCENE, "--set", "fluid.model=rft", "--set", "solver.periods=1",
         "-o", rft)
    assert 'model is "rft"' in refused("flow", rft, "--plane", "y=0", "--x", "0:1mm:3",
                                       "--z", "0:1mm:3")
    assert "--plane" in refused("flow", rft, "--plane", "w=0", "--x", "0:1mm:3", "--z", "0:1mm:3")
    assert "LOW < HIGH" in refused("flow", rft, "--plane", "y=0", "--x", "1mm:0:3",
                                   "--z", "0:1mm:3")
    assert "--z" in refused("flow", rft, "--plane", "y=0", "--x", "0:1mm:3")
