"""magsheet result files against their documented schema (docs/hdf5.md, format version 1),
read with h5py, and the XDMF sidecar read with meshio's time-series reader.

The files come from both magsheet commands that write results: ``statics SCENE -o FILE`` and
``run SCENE -o FILE`` (each test runs for both). A command that fails is a test failure with its own message.
"""

from __future__ import annotations

import json
import subprocess

import h5py
import meshio
import numpy as np
import pytest

STATICS_SCENE = """
[sheet]
length = "4.59 mm"
width = "1.31 mm"
thickness = "0.106 mm"
youngs_modulus = "0.165 MPa"
[magnetization]
profile = "sinusoidal"
magnitude = "45 kA/m"
[field]
kind = "constant"
magnitude = "9 mT"
angle = 0.0
angles = 4
[environment]
medium = "on-water"
[solver]
elements = 100
"""

DYNAMICS_SCENE = STATICS_SCENE.replace('kind = "constant"', 'kind = "rotating"\nfrequency = "40 Hz"') \
    .replace("elements = 100", "elements = 20\nperiods = 1\nframes_per_period = 10") \
    + '\n[fluid]\nmodel = "rft"\n'


def _try(magsheet_bin, args):
    return subprocess.run([str(magsheet_bin), *map(str, args)], capture_output=True, text=True,
                          timeout=900)


@pytest.fixture(params=["statics", "dynamics"])
def result_file(request, magsheet_bin, tmp_path):
    """One file per writing command: ``statics -o`` and ``run -o`` (both are checked)."""
    kind = request.param
    scene, cmd = {"statics": (STATICS_SCENE, "statics"), "dynamics": (DYNAMICS_SCENE, "run")}[kind]
    scene_path = tmp_path / f"{kind}.toml"
    scene_path.write_text(scene)
    out = tmp_path / f"{kind}.h5"
    proc = _try(magsheet_bin, [cmd, scene_path, "-o", out])
    if proc.returncode != 0:
        pytest.fail(f"magsheet {cmd} -o: exit {proc.returncode}: {proc.stderr.strip()[:300]}",
                    pytrace=False)
    assert out.is_file(), f"`magsheet {cmd} -o {out}` exited 0 but wrote no file"
    return kind, out


def test_hdf5_layout(result_file, report):
    kind, path = result_file
    assert not path.with_name(path.name + ".partial").exists(), "a .partial file was left"
    with h5py.File(path, "r") as f:
        a = f.attrs
        assert a["format"] == "magsheet-result"
        assert int(a["format_version"]) == 1
        assert a["run_kind"] == kind
        assert a["frame_axis"] == {"statics": "field_angle", "dynamics": "time"}[kind]
        assert bool(a["complete"]) is True
        prov = f["provenance"]
        for key in ("program", "program_version", "git_commit", "start_time", "start_time_unix",
                    "wall_time", "command_line", "scene_origin"):
            assert key in prov.attrs, f"provenance lacks {key}"
        assert prov.attrs["program"] == "magsheet"
        assert float(prov.attrs["wall_time"]) >= 0
        scene_text = prov["scene_text"][()]
        scene_text = scene_text.decode() if isinstance(scene_text, bytes) else scene_text
        assert "[sheet]" in scene_text
        resolved = prov["resolved_parameters"][()]
        resolved = json.loads(resolved.decode() if isinstance(resolved, bytes) else resolved)
        assert isinstance(resolved, dict) and "sheet" in resolved, "resolved_parameters"

        s = f["mesh/s"][:]
        n = s.size
        assert f["mesh/s"].attrs["units"] == "m"
        assert s[0] == 0.0 and abs(s[-1] - 4.59e-3) < 1e-12 and np.all(np.diff(s) > 0)
        seg = f["mesh/segments"][:]
        assert seg.shape == (n - 1, 2) and np.array_equal(seg[:, 1] - seg[:, 0], np.ones(n - 1))

        frames = f["frames"]
        count = int(a["frame_count"])
        for name, units in (("time", "s"), ("field_angle", "rad"), ("x", "m"), ("z", "m"),
                            ("theta", "rad")):
            ds = frames[name]
            assert ds.dtype == np.float64, f"{name}: {ds.dtype}"
            assert ds.attrs["units"] == units, f"{name} units {ds.attrs['units']}"
            assert ds.shape[0] == count
            if name in ("x", "z", "theta"):
                assert ds.shape == (count, n)
        x, z = frames["x"][:], frames["z"][:]
        if kind == "statics" and not resolved["solver"]["large_deflection"]:
            # Euler-Bernoulli convention (seed Eqs. 7-14): the deflection w(s) is stored over the
            # material coordinate, x = s exactly; segment lengths then exceed ds by ~ w'^2/2.
            err = float(np.max(np.abs(x - s[None, :])))
            report(f"{kind} file: small-deflection x equals s", err, 0.0)
            assert err == 0.0
        else:
            # geometrically exact shapes: the polyline's segment lengths are the arc-length
            # steps (inextensible sheet), to the discretisation level
            seglen = np.hypot(np.diff(x, axis=1), np.diff(z, axis=1))
            err = float(np.max(np.abs(seglen - np.diff(s)[None, :])) / np.max(np.diff(s)))
            report(f"{kind} file: segment length vs mesh spacing (relative)", err, 1e-2)
            assert err < 1e-2
        if kind == "statics":
            ang = frames["field_angle"][:]
            assert np.allclose(ang, np.arange(count) * 2 * np.pi / count, atol=1e-12)


def test_xdmf_sidecar_reads_with_meshio(result_file, report):
    """The sidecar draws the sheet as a ribbon: 2N nodes (edge 0 at y = -W/2, edge 1 at +W/2),
    N-1 quads; every frame's positions equal /frames exactly (they are virtual datasets into it)."""
    kind, path = result_file
    xdmf = path.with_name(path.name + ".xdmf")
    assert xdmf.is_file(), f"no XDMF sidecar {xdmf}"
    with h5py.File(path, "r") as f:
        x, z, theta = f["frames/x"][:], f["frames/z"][:], f["frames/theta"][:]
        count, n = x.shape
        for name in f["xdmf"]:
            assert f["xdmf"][name].is_virtual, f"/xdmf/{name} is a copy, not a virtual dataset"
        resolved = f["provenance/resolved_parameters"][()]
        resolved = json.loads(resolved.decode() if isinstance(resolved, bytes) else resolved)
    # The scene's width (1.31 mm) as the file resolved it; the writer halves it.
    half_width = 0.5 * resolved["sheet"]["width_m"]
    assert abs(half_width - 0.655e-3) < 1e-15
    with meshio.xdmf.TimeSeriesReader(str(xdmf)) as r:
        points, cells = r.read_points_cells()
        assert cells[0].type == "quad" and cells[0].data.shape == (n - 1, 4)
        assert np.array_equal(points[:n, 1], np.full(n, -half_width))
        assert np.array_equal(points[n:, 1], np.full(n, half_width))
        assert r.num_steps == count
        worst = 0.0
        for k in range(r.num_steps):
            _, point_data, _ = r.read_data(k)
            pos, th = point_data["position"], point_data["theta"]
            for edge in (slice(0, n), slice(n, 2 * n)):
                worst = max(worst, float(np.max(np.abs(pos[edge, 0] - x[k]))),
                            float(np.max(np.abs(pos[edge, 2] - z[k]))),
                            float(np.max(np.abs(th[edge] - theta[k]))))
    report(f"{kind} XDMF (meshio) positions vs /frames (m)", worst, 0.0)
    assert worst == 0.0


def test_xdmf_sidecar_reads_with_vtk(result_file, report):
    """VTK's XDMF reader (the one ParaView uses) reads every frame exactly, with no error or
    warning in its output window, as an unstructured grid of N-1 quads."""
    import vtk
    from vtk.util.numpy_support import vtk_to_numpy

    kind, path = result_file
    with h5py.File(path, "r") as f:
        x, z = f["frames/x"][:], f["frames/z"][:]
        count, n = x.shape
    messages = vtk.vtkStringOutputWindow()
    vtk.vtkOutputWindow.SetInstance(messages)
    reader = vtk.vtkXdmfReader()
    reader.SetFileName(str(path.with_name(path.name + ".xdmf")))
    reader.UpdateInformation()
    times = reader.GetOutputInformation(0).Get(vtk.vtkStreamingDemandDrivenPipeline.TIME_STEPS())
    assert times is not None and len(times) == count
    worst = 0.0
    for k, t in enumerate(times):
        reader.UpdateTimeStep(t)
        grid = reader.GetOutputDataObject(0)
        assert grid.GetNumberOfPoints() == 2 * n and grid.GetNumberOfCells() == n - 1
        pts = vtk_to_numpy(grid.GetPoints().GetData())
        for edge in (slice(0, n), slice(n, 2 * n)):
            worst = max(worst, float(np.max(np.abs(pts[edge, 0] - x[k]))),
                        float(np.max(np.abs(pts[edge, 2] - z[k]))))
    assert messages.GetOutput() == "", messages.GetOutput()
    report(f"{kind} XDMF (VTK) positions vs /frames (m)", worst, 0.0)
    assert worst == 0.0
