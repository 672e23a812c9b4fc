"""Results as ``xarray.Dataset`` objects (the optional extra ``magsheet[xarray]``): a run's frames
with dimensions ``time`` and ``s``, a sweep with one dimension per swept key."""
from __future__ import annotations

import math
import os
from typing import Any, Dict, List

import numpy as np


def import_xarray() -> Any:
    """xarray, or an ImportError saying how to install it."""
    try:
        import xarray
    except ImportError as e:
        raise ImportError(
            "this needs xarray, an optional extra of magsheet: pip install \"magsheet[xarray]\" "
            "(or pip install xarray)") from e
    return xarray


#: Per-frame variables of a run's Dataset: name -> (Run attribute, column or None, dims,
#: unit key of ``Run.units``, description).
_RUN_VARIABLES = {
    "field_angle": ("field_angle", None, ("time",), "field_angle",
                    "direction of the applied field, from +x towards +z"),
    "x": ("x", None, ("time", "s"), "x", "horizontal position of each node"),
    "z": ("z", None, ("time", "s"), "z", "vertical position of each node"),
    "theta": ("theta", None, ("time", "s"), "theta", "tangent angle of each node"),
    "node_vx": ("node_vx", None, ("time", "s"), "node_vx", "horizontal velocity of each node"),
    "node_vz": ("node_vz", None, ("time", "s"), "node_vz", "vertical velocity of each node"),
    "vx": ("vx", None, ("time",), "vx", "horizontal velocity of the centroid"),
    "vz": ("vz", None, ("time",), "vz", "vertical velocity of the centroid"),
    "centroid_x": ("centroid", 0, ("time",), "centroid", "centroid of the centreline, x"),
    "centroid_z": ("centroid", 1, ("time",), "centroid", "centroid of the centreline, z"),
    "frame_force_x": ("frame_force", 0, ("time",), "frame_force",
                      "force of the sheet on its fixed frame, x (thrust)"),
    "frame_force_z": ("frame_force", 1, ("time",), "frame_force",
                      "force of the sheet on its fixed frame, z"),
}


def _scene_name(origin: str) -> str:
    """The scene's name as the library gives it: the file stem of its origin."""
    stem = os.path.splitext(os.path.basename(origin))[0]
    return stem or origin


def run_dataset(run: Any) -> Any:
    """:meth:`magsheet.Run.to_xarray`."""
    xr = import_xarray()
    units = run.units
    coords = {
        "time": ("time", run.time, {"units": units["time"], "long_name": "time of the frame"}),
        "s": ("s", run.s, {"units": units["s"],
                           "long_name": "arc length of the nodes from the s = 0 end"}),
    }
    data_vars = {}
    for name, (attr, column, dims, unit, description) in _RUN_VARIABLES.items():
        values = getattr(run, attr)
        if values is None:
            continue
        if column is not None:
            values = values[:, column]
        data_vars[name] = (dims, values, {"units": units[unit], "long_name": description})
    prov = run.provenance
    origin = str(prov.get("scene_origin", ""))
    attrs = {
        "scene": _scene_name(origin) if origin else "",
        "scene_origin": origin,
        "magsheet_version": str(prov.get("program_version", "")),
        "command_line": str(prov.get("command_line", "")),
        "source_file": run.output or "",
        "complete": int(bool(run.complete)),
    }
    if run.summary is not None:
        attrs["period_s"] = run.period
        attrs["swim_speed_m_s"] = run.swim_speed
    return xr.Dataset(data_vars, coords=coords, attrs=attrs)


#: Numeric per-point columns of a sweep row and their units.
_SWEEP_COLUMNS = {
    "swim_speed_m_s": "m/s", "thrust_x_n": "N", "thrust_z_n": "N", "frequency_hz": "Hz",
    "viscosity_m2_s": "m^2/s", "dynamic_viscosity_pa_s": "Pa*s", "periodic_from_period": "1",
    "r_nor": "1", "steps": "1", "wall_s": "s", "index": "1",
}


def _coordinate(rows: List[Dict[str, Any]], key: str) -> List[Any]:
    """The distinct values of ``key`` in the rows' order (rows are sorted by the swept keys)."""
    seen: List[Any] = []
    for r in rows:
        v = r[key]
        if not any(_same(v, w) for w in seen):
            seen.append(v)
    return seen


def _same(a: Any, b: Any) -> bool:
    if isinstance(a, float) and isinstance(b, float) and math.isnan(a) and math.isnan(b):
        return True
    return bool(a == b)


def sweep_dataset(rows: List[Dict[str, Any]], units: Dict[str, str], keys: List[str]) -> Any:
    """A sweep's rows (:func:`magsheet._results.sweep_rows`) as an ``xarray.Dataset``: one
    dimension per swept key (coordinates: the SI numbers, or the values as given for a key
    without them, with ``units``; the values as given in ``<key> (given)`` along it), one
    variable per numeric column over every dimension (NaN where the grid has no point), and
    ``error`` (text, "" for none)."""
    xr = import_xarray()
    coords: Dict[str, Any] = {}
    axes = []
    for k in keys:
        values = _coordinate(rows, k)
        axes.append(values)
        attrs = {"units": units[k]} if k in units else {}
        coords[k] = (k, np.asarray(values, dtype=float if k in units else object), attrs)
        if f"{k} (given)" in rows[0]:
            given = [next(r[f"{k} (given)"] for r in rows if _same(r[k], v)) for v in values]
            coords[f"{k} (given)"] = (k, np.asarray([str(g) for g in given], dtype=object))
    shape = tuple(len(a) for a in axes)
    numbers = {name: np.full(shape, np.nan) for name in _SWEEP_COLUMNS}
    errors = np.full(shape, "", dtype=object)
    filled = np.zeros(shape, dtype=bool)
    for r in rows:
        at = tuple(next(i for i, v in enumerate(a) if _same(r[k], v)) for k, a in zip(keys, axes))
        if filled[at]:
            raise ValueError(
                f"sweep points {r['index']} and another have the same swept values "
                f"({', '.join(f'{k} = {r[k]!r}' for k in keys)}): a Dataset needs one point per "
                "grid cell; use the DataFrame (as_=\"frame\")")
        filled[at] = True
        for name in _SWEEP_COLUMNS:
            numbers[name][at] = r[name]
        errors[at] = r["error"] or ""
    data_vars = {name: (tuple(keys), numbers[name], {"units": unit})
                 for name, unit in _SWEEP_COLUMNS.items()}
    data_vars["error"] = (tuple(keys), errors)
    return xr.Dataset(data_vars, coords=coords)
