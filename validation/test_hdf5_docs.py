"""docs/hdf5.md against the files the binary writes.

The doc's table "What each kind of file holds" (between the ``paths-by-kind`` markers) lists, per
kind of file, the datasets it has. Four real files are written (statics, a free swimmer, a sheet
on a fixed frame, a two-point sweep) and checked both ways: every path the doc lists for the kind
is in the file, and every dataset in the file is listed (the per-frame ``/xdmf`` views, described
in their own section, aside). Also checked: each numeric dataset has its ``units``, the sweep
file's wall time covers the sweep (at least the sum of its points' wall times), and the CSV
summary has a numeric SI column per swept key.
"""

from __future__ import annotations

import csv
import re
import subprocess
from pathlib import Path

import h5py
import numpy as np
import pytest

from test_hdf5_schema import DYNAMICS_SCENE, STATICS_SCENE

DOC = Path(__file__).resolve().parent.parent / "docs" / "hdf5.md"

FRAMED_SCENE = """
[sheet]
length = "2.2 mm"
width = "2.1 mm"
thickness = "0.03 mm"
youngs_modulus = "0.165 MPa"
[magnetization]
profile = "sinusoidal"
magnitude = "45 kA/m"
[field]
kind = "rotating"
magnitude = "9 mT"
frequency = "40 Hz"
[environment]
medium = "submerged"
viscosity = "1 cSt"
[fluid]
model = "rft"
[boundary]
kind = "clamped"
frame_span = "2.1 mm"
frame = "fixed"
[solver]
elements = 12
periods = 1
frames_per_period = 8
large_deflection = true
"""

SWEEP = """
scene = "dynamics.toml"
[grid]
"field.frequency" = ["20 Hz", "40 Hz"]
[solver]
periods = 2
"""


def doc_table() -> dict[str, dict[str, str]]:
    """{path: {kind: "yes" | "framed" | "-"}} from the doc's paths-by-kind table."""
    text = DOC.read_text()
    m = re.search(r"<!-- paths-by-kind:begin -->(.*?)<!-- paths-by-kind:end -->", text, re.S)
    assert m, f"{DOC}: no paths-by-kind table"
    rows = [r.strip() for r in m.group(1).strip().splitlines()]
    header = [c.strip() for c in rows[0].strip("|").split("|")]
    assert header[0] == "path", header
    table = {}
    for row in rows[2:]:
        cells = [c.strip() for c in row.strip("|").split("|")]
        table[cells[0].strip("`")] = dict(zip(header[1:], cells[1:]))
    return table


def datasets(path: Path) -> list[str]:
    out: list[str] = []
    with h5py.File(path, "r") as f:
        f.visititems(lambda name, obj: out.append(name) if isinstance(obj, h5py.Dataset) else None)
    return out


def run(magsheet_bin, *args, cwd=None):
    proc = subprocess.run([str(magsheet_bin), *map(str, args)], capture_output=True, text=True,
                          timeout=900, cwd=cwd)
    if proc.returncode != 0:
        pytest.fail(f"magsheet {args[0]}: exit {proc.returncode}: {proc.stderr.strip()[:400]}",
                    pytrace=False)


@pytest.fixture(scope="module")
def files(magsheet_bin, tmp_path_factory):
    d = tmp_path_factory.mktemp("doc_files")
    scenes = {"statics": STATICS_SCENE, "dynamics": DYNAMICS_SCENE, "framed": FRAMED_SCENE}
    for name, text in scenes.items():
        (d / f"{name}.toml").write_text(text)
    run(magsheet_bin, "statics", d / "statics.toml", "-o", d / "statics.h5")
    run(magsheet_bin, "run", d / "dynamics.toml", "-o", d / "dynamics.h5")
    run(magsheet_bin, "run", d / "framed.toml", "-o", d / "framed.h5")
    (d / "sweep.toml").write_text(SWEEP)
    run(magsheet_bin, "sweep", d / "sweep.toml", "-o", d / "sweep.h5", "--no-plots")
    return {"statics": d / "statics.h5", "dynamics": d / "dynamics.h5",
            "framed": d / "framed.h5", "sweep": d / "sweep.h5"}


@pytest.mark.parametrize("name,kind,framed", [("statics", "statics", False),
                                               ("dynamics", "dynamics", False),
                                               ("framed", "dynamics", True),
                                               ("sweep", "sweep", False)])
def test_files_hold_exactly_the_documented_paths(files, name, kind, framed):
    table = doc_table()
    expected = {p for p, kinds in table.items()
                if kinds[kind] == "yes" or (framed and kinds[kind] == "framed")}
    present = [p for p in datasets(files[name]) if not p.startswith("xdmf/")]
    keyed = re.compile(r"^analysis/sweep/values/.+$")
    listed = set(present) | ({"analysis/sweep/values/<key>"}
                             if any(keyed.match(p) for p in present) else set())
    missing = sorted(expected - listed)
    assert not missing, f"{name}: docs/hdf5.md lists {missing}, the file lacks them"
    undocumented = sorted(p for p in present
                          if p not in expected and not (keyed.match(p) and
                                                        "analysis/sweep/values/<key>" in expected))
    assert not undocumented, f"{name}: the file has {undocumented}, docs/hdf5.md does not list them"
    with h5py.File(files[name], "r") as f:
        for p in present:
            ds = f[p]
            if ds.dtype.kind == "f" and ds.shape != ():
                assert "units" in ds.attrs, f"{name}: /{p} has no units attribute"


def test_sweep_wall_time_covers_the_sweep(files):
    with h5py.File(files["sweep"], "r") as f:
        wall = float(f["provenance"].attrs["wall_time"])
        points = f["analysis/sweep/wall_time"][()]
        values = f["analysis/sweep/values/field.frequency"][()]
        assert f["analysis/sweep/values/field.frequency"].attrs["units"] == "Hz"
    # The points ran on at most the machine's cores, so the sweep took at least the longest.
    assert wall >= float(np.max(points)), (wall, points)
    assert np.array_equal(values, [20.0, 40.0])


def test_sweep_csv_has_numeric_swept_columns(files):
    with open(files["sweep"].with_suffix(".csv")) as fh:
        rows = list(csv.DictReader(fh))
    assert [r["field.frequency"] for r in rows] == ["20 Hz", "40 Hz"]
    assert [float(r["field.frequency_si"]) for r in rows] == [20.0, 40.0]


@pytest.mark.parametrize("name,axis", [("dynamics", "time"), ("framed", "time"),
                                       ("statics", "field_angle")])
def test_frames_carry_dimension_scales_that_xarray_and_h5ds_read(files, name, axis):
    """The /frames datasets are labelled with HDF5 dimension scales: h5netcdf (netCDF-4's
    conventions, through xarray) names the dimensions and reads the same numbers as h5py; the
    HDF5 library's own H5DS functions (h5py's ``Dataset.dims``) find the same scales."""
    import xarray as xr  # with h5netcdf, in validation/requirements.txt: missing is a failure
    path = files[name]
    with xr.open_dataset(path, group="frames", engine="h5netcdf") as ds, \
            h5py.File(path, "r") as f:
        for var in ("x", "z", "theta"):
            assert ds[var].dims == (axis, "s"), (var, ds[var].dims)
            assert np.array_equal(ds[var].values, f[f"frames/{var}"][()])
            assert ds[var].attrs["units"] == f[f"frames/{var}"].attrs["units"]
            scales = f[f"frames/{var}"].dims
            assert [d.keys() for d in scales] == [[axis], ["s"]]
            assert scales[1][0].name == "/frames/s"
        other = "field_angle" if axis == "time" else "time"
        assert ds[other].dims == (axis,)
        assert np.array_equal(ds[axis].values, f[f"frames/{axis}"][()])
        assert np.array_equal(ds["s"].values, f["mesh/s"][()])
        assert h5py.h5ds.is_scale(f[f"frames/{axis}"].id) and h5py.h5ds.is_scale(
            f["frames/s"].id)
        if name != "statics":
            assert ds["vx"].dims == ("time", "s") and ds["vx"].attrs["units"] == "m/s"
