"""The studies of the CLI from Python (magsheet.response, track, mill, flow, convergence) against
`magsheet <command> --json` on small, fast cases.

Reference: the CLI's own JSON of the same scene. Both call the same library function and build
the JSON with the same function, so every number must agree to REL = 1e-12 relative (float for
float in practice; the margin only absorbs a last-bit difference in a printed decimal). Wall
times are left out of the comparison: they are measurements of two different runs. Each test
sets the fluid model it relies on explicitly, so a change of the scenes' default does not move
it.
"""
from __future__ import annotations

import re
import subprocess
from pathlib import Path

import numpy as np
import pytest
from python_cases import REL, TRACK_PATH, json_differences

REPO = Path(__file__).resolve().parent.parent

# The package: a failure, not a skip, when it cannot be imported (as the binding tests).
from test_python_bindings import magsheet  # noqa: E402


def _without_wall(j):
    if isinstance(j, dict):
        return {k: _without_wall(v) for k, v in j.items() if k != "wall_s"}
    if isinstance(j, list):
        return [_without_wall(v) for v in j]
    return j


def _same(py_json, cli_json):
    diff = json_differences(_without_wall(py_json), _without_wall(cli_json))
    assert not diff, diff[:10]


def _scene_file(tmp_path, name, scene) -> Path:
    path = tmp_path / name
    path.write_text(scene.to_toml())
    return path


def test_response_equals_cli_json(tmp_path, run_magsheet):
    scene = magsheet.Scene.from_toml(REPO / "scenes" / "cantilever_fig10.toml").with_(
        **{"solver.elements": 8, "fluid.model": "unsteady"})
    path = _scene_file(tmp_path, "cantilever.toml", scene)
    cli = run_magsheet("response", path, "--frequencies", "30,40,50,60", "--periods", "3",
                       "--json")
    # 3 periods are too few to be periodic: the warning path is exercised too.
    with pytest.warns(magsheet.PeriodicityWarning, match="not periodic after 3 periods"):
        r = magsheet.response(magsheet.Scene.from_toml(path), [30, "40 Hz", 50.0, "0.06 kHz"],
                              periods=3, jobs=2)
    assert isinstance(r, magsheet.ResponseResult)
    _same(r.summary, cli)
    assert np.array_equal(r.frequency, [30.0, 40.0, 50.0, 60.0])
    assert np.allclose(r.tip_amplitude, cli["tip_amplitude_m"], rtol=REL, atol=0)
    assert r.periodic.dtype == bool and not r.periodic.any()
    # four frequencies: the oscillator is fitted
    assert r.resonance == pytest.approx(cli["resonance_Hz"], rel=REL)
    assert r.quality_factor == pytest.approx(cli["quality_factor"], rel=REL)
    assert r.units["tip_amplitude"] == "m" and len(r.warnings) == 4
    with pytest.raises(magsheet.SceneError, match="not a frequency"):
        magsheet.response(scene, ["fast"], periods=3)
    with pytest.raises(magsheet.SceneError, match="oscillating"):
        magsheet.response(magsheet.Scene.default(), [40], periods=3)




def test_response_outside_its_fluid_models_range_raises_regime_warnings(tmp_path, run_magsheet):
    # The cantilever at 40 Hz, Re_w = omega W^2 / (4 nu) = 27.4: the massless RFT is outside
    # Stokes flow; the unsteady fluid on a 1 mm blade (L/W = 1.52) outside the strip law's range.
    # Each is raised as a RegimeWarning and kept in ``warnings``, as the CLI's --json has it.
    base = magsheet.Scene.from_toml(REPO / "scenes" / "cantilever_fig10.toml")
    cases = [({"fluid.model": "rft"}, "outside Stokes flow: Re_w = omega W^2/(4 nu) = 2.737e1"),
             ({"sheet.length": "1 mm"}, "outside the strip law's range")]
    for change, said in cases:
        scene = base.with_(**{"solver.elements": 8, **change})
        with pytest.warns(magsheet.RegimeWarning, match=re.escape(said)):
            r = magsheet.response(scene, [40], periods=3)
        path = _scene_file(tmp_path, "cantilever.toml", scene)
        cli = run_magsheet("response", path, "--frequencies", "40", "--periods", "3", "--json")
        assert any(said in w for w in r.warnings) and any(said in w for w in cli["warnings"])


def test_track_equals_cli_json(tmp_path, run_magsheet):
    ut = (REPO / "scenes" / "track_ut.toml").read_text().split("[path]")[0]
    path = tmp_path / "track.toml"
    path.write_text(ut + TRACK_PATH)
    scene = magsheet.Scene.from_toml(path).with_(
        **{"solver.elements": 16, "solver.periods": 3, "fluid.model": "rft"})
    path = _scene_file(tmp_path, "track_small.toml", scene)
    cli = run_magsheet("track", path, "--json")
    t = magsheet.track(magsheet.Scene.from_toml(path))
    assert isinstance(t, magsheet.TrackResult)
    _same(t.summary, cli)
    assert t.completed and t.time_to_complete == pytest.approx(cli["time_to_complete_s"], rel=REL)
    assert t.x.shape == t.time.shape == (len(cli["time_s"]),)
    assert np.allclose(t.speed_table["speed"], [r["speed_m_s"] for r in
                                                cli["speed_table"]["rows"]], rtol=REL, atol=0)
    with pytest.raises(magsheet.SceneError, match=r"no \[path\] section"):
        magsheet.track(magsheet.Scene.default())


def test_mill_equals_cli_json(tmp_path, run_magsheet):
    scene = magsheet.Scene.from_toml(REPO / "scenes" / "mill_figS5.toml").with_(
        **{"mill.frequencies": ["10 Hz", "20 Hz"], "solver.elements": 16, "solver.periods": 3,
           "fluid.model": "rft"})
    path = _scene_file(tmp_path, "mill.toml", scene)
    cli = run_magsheet("mill", path, "--json")
    m = magsheet.mill(magsheet.Scene.from_toml(path))
    assert isinstance(m, magsheet.MillResult)
    _same(m.summary, cli)
    assert m.drag_parts.shape == (2, 3) and m.sense == "ccw"
    assert np.allclose(m.angular_velocity, cli["angular_velocity_rad_s"], rtol=REL, atol=0)
    with pytest.raises(magsheet.SceneError, match=r"no \[mill\] section"):
        magsheet.mill(magsheet.Scene.default())


def test_flow_equals_cli_json(tmp_path, run_magsheet, magsheet_bin):
    subprocess.run([str(magsheet_bin), "run", REPO / "scenes" / "flow_underwater_fig13.toml",
                    "--set", "fluid.model=stokeslet", "--set", "fluid.grid=8x4",
                    "--set", "solver.elements=8", "--set", "solver.periods=1",
                    "--set", "solver.frames_per_period=8", "-o", tmp_path / "st.h5"],
                   check=True, capture_output=True)
    run = tmp_path / "st.h5"
    cli = run_magsheet("flow", run, "--plane", "y=0", "--x", "-1mm:3mm:3", "--z", "-1mm:1mm:3",
                       "--json")
    f = magsheet.flow(str(run), "y=0", x="-1mm:3mm:3", z="-1mm:1mm:3")
    assert isinstance(f, magsheet.FlowResult)
    _same(f.summary, cli)
    assert f.frames == 8 and f.axes == ["x", "z"] and f.profile.shape == (3,)
    assert f.mean_ux == pytest.approx(cli["mean_ux_m_s"], rel=REL)
    with pytest.raises(magsheet.SceneError, match="--z LOW:HIGH:COUNT is needed"):
        magsheet.flow(run, "y=0", x="-1mm:3mm:3")
    with pytest.raises(magsheet.OutputError):
        magsheet.flow(tmp_path / "absent.h5", "y=0", x="0:1mm:3", z="0:1mm:3")


def test_convergence_equals_cli_json(tmp_path, run_magsheet):
    scene = magsheet.Scene.from_toml(REPO / "scenes" / "run_floating_table1.toml").with_(
        **{"solver.elements": 8, "fluid.model": "rft"})
    path = _scene_file(tmp_path, "conv.toml", scene)
    cli = run_magsheet("convergence", path, "--periods", "0.5", "--json")
    c = magsheet.convergence(magsheet.Scene.from_toml(path), periods=0.5)
    assert isinstance(c, magsheet.ConvergenceResult)
    _same(c.summary, cli)
    assert c.fluid == "rft" and c.quantity == "swim_speed"
    assert len(c.series) == len(cli["rows"]) and c.elements.dtype == np.int64
    assert c.order_elements == pytest.approx(cli["order_elements"], rel=REL)
    both = magsheet.convergence(magsheet.Scene.from_toml(path), fluids=["rft", "rft"],
                                periods=0.5)
    assert isinstance(both, list) and len(both) == 2
    _same(both[1].summary, cli)
    with pytest.raises(magsheet.SceneError, match="positive number of field periods"):
        magsheet.convergence(scene, periods=0)
