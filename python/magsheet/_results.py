"""Results as Python objects: :class:`Run` (a dynamics run), :class:`Statics` (equilibrium
shapes over the field directions) and sweep tables. Pure Python and numpy, shared by the
compiled runs and :func:`magsheet.load`."""
from __future__ import annotations

import math
from typing import Any, Callable, Dict, List, Optional, Tuple, Union

import numpy as np


#: SI units of the arrays of a :class:`Run` (``Run.units``).
RUN_UNITS: Dict[str, str] = {
    "time": "s", "field_angle": "rad", "s": "m", "x": "m", "z": "m", "theta": "rad",
    "node_vx": "m/s", "node_vz": "m/s", "vx": "m/s", "vz": "m/s", "centroid": "m",
    "frame_force": "N",
}


class Run:
    """A dynamics run: its summary (the numbers of ``magsheet run --json``) and its frames.

    Attributes
    ----------
    summary : dict
        The whole ``--json`` object of ``magsheet run`` (SI units; keys end in their unit).
    time : numpy.ndarray, shape (F,)
        Frame times, s.
    field_angle : numpy.ndarray, shape (F,)
        Direction of the applied field at each frame, rad from +x towards +z.
    x, z : numpy.ndarray, shape (F, N)
        Node positions, m.
    theta : numpy.ndarray, shape (F, N)
        Tangent angle at each node (mean of the adjacent segments), rad.
    s : numpy.ndarray, shape (N,)
        Arc length of the nodes from the s = 0 end, m.
    node_vx, node_vz : numpy.ndarray, shape (F, N), or None
        Node velocities, m/s (``/frames/vx``, ``vz``).
    vx, vz : numpy.ndarray, shape (F,), or None
        Velocity of the centroid (the trapezoid mean of the nodes, as ``centroid``) at each
        frame, m/s: the same mean of the node velocities, so exact, not a difference of frames
        (``/analysis/centroid_vx``, ``centroid_vz``; None for a file written before they were,
        or an unfinished one).
    centroid : numpy.ndarray, shape (F, 2), or None
        Centroid (x, z) of the centreline at each frame, m (``/analysis/centroid_x``, ``_z``).
    frame_force : numpy.ndarray, shape (F, 2), or None
        Force (Fx, Fz) of the sheet on its fixed frame at each frame, N (framed sheets only).
    units : dict
        The SI unit of each array above, by name (``run.units["vx"] == "m/s"``).
    provenance : dict
        Where the run came from: ``scene_origin``, ``program_version``, ``command_line`` (and,
        from a file, everything of ``/provenance``).
    output : str or None
        The complete HDF5 result file, when one was written (or read).
    warnings : list of str
        What the scene, the setup and the analysis want the user to know (each raised as a
        :class:`magsheet.MagsheetWarning` by :func:`magsheet.run`; a loaded run keeps its
        summary's).

    The arrays are writeable numpy arrays owned by the run (``run.x -= run.x[0]`` works).
    :meth:`last_period` gives the run over its last field period, :meth:`to_xarray` an
    ``xarray.Dataset``.
    """

    def __init__(self, summary: Optional[Dict[str, Any]], time: np.ndarray,
                 field_angle: np.ndarray, x: np.ndarray, z: np.ndarray, theta: np.ndarray,
                 s: np.ndarray, output: Optional[str] = None,
                 warnings: Optional[List[str]] = None, complete: bool = True,
                 motion: Optional[Dict[str, Optional[np.ndarray]]] = None,
                 provenance: Optional[Dict[str, Any]] = None):
        self.summary = summary
        self.time = time
        self.field_angle = field_angle
        self.x = x
        self.z = z
        self.theta = theta
        self.s = s
        motion = motion or {}
        self.node_vx = motion.get("node_vx")
        self.node_vz = motion.get("node_vz")
        self.vx = motion.get("vx")
        self.vz = motion.get("vz")
        self.centroid = motion.get("centroid")
        self.frame_force = motion.get("frame_force")
        self.units = dict(RUN_UNITS)
        self.provenance: Dict[str, Any] = dict(provenance or {})
        self.output = output
        self.complete = complete
        self.warnings = (list(warnings) if warnings is not None
                         else list((summary or {}).get("warnings", [])))

    def _get(self, key: str) -> Any:
        if self.summary is None:
            raise ValueError(
                f"{self.output}: an unfinished run has no summary (only its frames); "
                "continue it with `magsheet run --restart`")
        return self.summary[key]

    def last_period(self) -> "Run":
        """This run restricted to its last full field period: the frames with ``time >=
        time[-1] - period`` (both ends of the period included, so frames_per_period + 1 of them),
        every per-frame array sliced alike (``s`` and the summary, which already describes the
        last period, unchanged). A new :class:`Run` with copies of the arrays. Raises
        ValueError for an unfinished run (no summary, so no period) or one shorter than a
        period."""
        period = self.period
        if self.time.size == 0 or self.time[-1] - self.time[0] < period * (1 - 1e-9):
            raise ValueError(
                f"{self.output or 'this run'}: {self.time.size} frames over "
                f"{self.time[-1] - self.time[0] if self.time.size else 0:.6g} s, shorter than "
                f"one field period ({period:.6g} s)")
        # Frame times are multiples of the frame interval up to round-off: a relative margin of
        # 1e-9 of a period keeps the frame at the period's start.
        keep = self.time >= self.time[-1] - period * (1 + 1e-9)

        def cut(a: Optional[np.ndarray]) -> Optional[np.ndarray]:
            return None if a is None else a[keep].copy()

        motion = {name: cut(getattr(self, name)) for name in (
            "node_vx", "node_vz", "vx", "vz", "centroid", "frame_force")}
        return Run(self.summary, cut(self.time), cut(self.field_angle), cut(self.x),
                   cut(self.z), cut(self.theta), self.s.copy(), output=self.output,
                   warnings=self.warnings, complete=self.complete, motion=motion,
                   provenance=self.provenance)

    def to_xarray(self) -> Any:
        """The frames as an ``xarray.Dataset`` with dimensions ``time`` and ``s`` (coordinates
        in s and m), one variable per array (``x``, ``z``, ``theta``, ``node_vx``, ...,
        ``vx``, ``vz``, ``centroid_x``, ``centroid_z``, ``frame_force_x``, ...), each with its
        SI ``units`` attribute, and the provenance in the dataset's attributes (``scene``,
        ``scene_origin``, ``magsheet_version``, ``command_line``, ``source_file``). Needs
        xarray: ``pip install "magsheet[xarray]"``."""
        from ._xarray import run_dataset
        return run_dataset(self)

    @property
    def swim_velocity(self) -> np.ndarray:
        """Mean velocity of the centre of mass over the last field period, (vx, vz), m/s."""
        return np.asarray(self._get("swim_velocity_m_s"), dtype=float)

    @property
    def swim_speed(self) -> float:
        """Mean speed along the sheet's mean axis over the last period, m/s (positive towards
        the s = L end)."""
        return float(self._get("swim_speed_m_s"))

    @property
    def thrust(self) -> Optional[np.ndarray]:
        """Mean force of the fluid on a fixed frame over the last period, (Fx, Fz), N; None for a
        free swimmer."""
        t = self._get("thrust_N")
        return None if t is None else np.asarray(t, dtype=float)

    @property
    def twc(self) -> Dict[str, Any]:
        """Travelling-wave coefficient of the last period: R_nor, epsilon, psi, R_e_m, vectors."""
        return self._get("twc")

    @property
    def regime(self) -> Dict[str, Any]:
        """Regime numbers: Reynolds, frequency Reynolds, sperm and magnetoelastic numbers."""
        return self._get("regime")

    @property
    def solver_stats(self) -> Dict[str, Any]:
        """IDA counters (steps, residual and Jacobian evaluations, ...) and the wall time, s."""
        return self._get("solver")

    @property
    def period(self) -> float:
        """Field period, s."""
        return float(self._get("period_s"))

    def __repr__(self) -> str:
        f, n = self.x.shape if self.x.ndim == 2 else (0, 0)
        speed = f"{self.swim_speed:.6g} m/s" if self.summary else "unfinished"
        return f"<magsheet.Run {f} frames x {n} nodes, swim speed {speed}>"


class Statics:
    """Equilibrium shapes for every field direction of a scene and their TWC analysis (the
    numbers of ``magsheet statics --json --shapes``).

    Attributes
    ----------
    summary : dict
        The whole ``--json`` object (frames, ``twc``, ``solver``, ``ignored_keys``).
    field_angle : numpy.ndarray, shape (K,)
        Field directions, rad.
    s, x, w : numpy.ndarray, shape (K, N)
        Arc length, horizontal position and vertical deflection of the nodes per direction, m.
    peak_to_peak, twc_r, twc_phase : numpy.ndarray, shape (K,)
        max w - min w (m), TWC vector length (m) and phase (rad) per direction.
    twc : dict
        R_nor, epsilon, psi, R_e_m, ... of the sweep.
    """

    def __init__(self, summary: Dict[str, Any], output: Optional[str] = None,
                 s: Optional[np.ndarray] = None, x: Optional[np.ndarray] = None,
                 w: Optional[np.ndarray] = None):
        frames = summary["frames"]
        self.summary = summary
        self.output = output
        self.field_angle = np.array([f["field_angle_rad"] for f in frames], dtype=float)
        self.peak_to_peak = np.array([f["peak_to_peak_m"] for f in frames], dtype=float)
        self.twc_r = np.array([f["R_m"] for f in frames], dtype=float)
        self.twc_phase = np.array([f["phase_rad"] for f in frames], dtype=float)
        shape = lambda key, given: given if given is not None else np.array(  # noqa: E731
            [f[key] for f in frames], dtype=float)
        self.s = shape("s_m", s)
        self.x = shape("x_m", x)
        self.w = shape("w_m", w)

    @property
    def twc(self) -> Dict[str, Any]:
        return self.summary["twc"]

    @property
    def solver_stats(self) -> Dict[str, Any]:
        return self.summary["solver"]

    def __repr__(self) -> str:
        return (f"<magsheet.Statics {len(self.field_angle)} directions, "
                f"R_nor {self.twc['R_nor']:.4g}>")


#: (dotted key, value as given) -> (SI number, SI unit) or None: ``magsheet._magsheet.quantity_si``.
ToSi = Callable[[str, Any], Optional[Tuple[float, str]]]


def _number(x: Any) -> float:
    """A numeric column's entry: NaN for a missing value."""
    return math.nan if x is None else x


def _swept_values(points: List[Dict[str, Any]], key: str,
                  to_si: Optional[ToSi]) -> Tuple[Optional[List[float]], str]:
    """The SI numbers of ``key``'s value at each point (NaN for a value without one, such as a
    word) and their unit; (None, "") when no value of the key has an SI number (a choice such
    as ``fluid.model``, or no ``to_si``)."""
    if to_si is None:
        return None, ""
    numbers: List[float] = []
    unit = ""
    for p in points:
        given = p["values"].get(key)
        si = None if given is None else to_si(key, given)
        numbers.append(math.nan if si is None else float(si[0]))
        unit = unit or ("" if si is None else si[1])
    if all(math.isnan(x) for x in numbers):
        return None, ""
    return numbers, unit


def _sort_key(row: Dict[str, Any], keys: List[str], numeric: Dict[str, bool],
              rank: Dict[str, Dict[str, int]]) -> Tuple[Any, ...]:
    """Rows sort by the swept keys in order: a numeric key by its SI number (NaN last), any
    other by the order its values first appear in the points (the grid's order)."""
    out: List[Any] = []
    for k in keys:
        if numeric[k]:
            x = row[k]
            out.append((1, 0.0) if math.isnan(x) else (0, x))
        else:
            out.append((0, rank[k][repr(row[k])]))
    return tuple(out)


def sweep_rows(points: List[Dict[str, Any]], keys: List[str],
               to_si: Optional[ToSi] = None) -> Tuple[List[Dict[str, Any]], Dict[str, str]]:
    """One flat dict per sweep point and the SI units of the swept keys, sorted numerically by
    the swept keys (in order; ``index`` keeps each point's number): ``index``, each swept key
    (its SI number, NaN for a value without one, with ``<key>_unit`` and the value as given in
    ``<key> (given)``; a key none of whose values has an SI number keeps the values as given),
    then the columns of the sweep's CSV file, NaN for a missing number."""
    si_columns = {k: _swept_values(points, k, to_si) for k in keys}
    units = {k: unit for k, (numbers, unit) in si_columns.items() if numbers is not None}
    rows = []
    for i, p in enumerate(points):
        row: Dict[str, Any] = {"index": p["index"]}
        for k in keys:
            given = p["values"].get(k)
            numbers = si_columns[k][0]
            if numbers is None:
                row[k] = given
            else:
                row[k] = numbers[i]
                row[f"{k}_unit"] = units[k]
                row[f"{k} (given)"] = given
        thrust = p.get("thrust_N") or [None, None]
        row.update({name: _number(p.get(name)) for name in (
            "frequency_hz", "viscosity_m2_s", "dynamic_viscosity_pa_s", "swim_speed_m_s")})
        row.update({
            "thrust_x_n": _number(thrust[0]),
            "thrust_z_n": _number(thrust[1]),
            "periodic_from_period": _number(p.get("periodic_from_period")),
            "r_nor": _number(p.get("r_nor")),
            "steps": _number(p.get("steps")),
            "wall_s": _number(p.get("wall_s")),
            "error": p.get("error"),
            "warnings": p.get("warnings", []),
        })
        rows.append(row)
    numeric = {k: si_columns[k][0] is not None for k in keys}
    rank: Dict[str, Dict[str, int]] = {k: {} for k in keys}
    for row in rows:
        for k in keys:
            rank[k].setdefault(repr(row[k]), len(rank[k]))
    rows.sort(key=lambda r: _sort_key(r, keys, numeric, rank))
    return rows, units


#: What :func:`as_table` can return: ``"frame"`` (pandas), ``"records"`` (list of dicts),
#: ``"xarray"`` (one dimension per swept key).
TABLE_KINDS = ("frame", "records", "xarray")


def table_kind(as_: Optional[str], as_frame: Optional[bool]) -> str:
    """The table kind asked for by ``as_`` or the older ``as_frame`` (False: ``"records"``)."""
    if as_ is not None and as_ not in TABLE_KINDS:
        raise ValueError(f"as_={as_!r}: expected one of {', '.join(map(repr, TABLE_KINDS))}")
    if as_frame is not None and as_ is not None and (as_ == "frame") != bool(as_frame):
        raise ValueError(f"as_={as_!r} and as_frame={as_frame!r} ask for different tables: "
                         "give one of them")
    if as_ is not None:
        return as_
    return "records" if as_frame is False else "frame"


def as_table(table: Tuple[List[Dict[str, Any]], Dict[str, str]], kind: str,
             keys: Optional[List[str]] = None) -> Union[List[Dict[str, Any]], Any]:
    """The rows of :func:`sweep_rows` as a pandas DataFrame (``kind="frame"``, the units in
    ``frame.attrs["units"]``), a list of dicts (``"records"``, each with the units under
    ``"units"``) or an ``xarray.Dataset`` with one dimension per swept key in ``keys``
    (``"xarray"``). Without pandas (or xarray) it raises ImportError naming the extra to
    install, never a list in place of a DataFrame."""
    rows, units = table
    if kind == "records":
        return [dict(r, units=dict(units)) for r in rows]
    if kind == "xarray":
        from ._xarray import sweep_dataset
        return sweep_dataset(rows, units, list(keys or []))
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError(
            "magsheet's sweep tables are pandas DataFrames: install pandas (pip install "
            "\"magsheet[dataframe]\" or pip install pandas), or pass as_frame=False for a list "
            "of dicts") from e
    frame = pd.DataFrame(rows)
    frame.attrs["units"] = dict(units)
    return frame


class FileResult:
    """A result file of a kind without frames (``track``, ``flow``, ``response``): its
    datasets as writeable numpy arrays, by name, with their units.

    Attributes
    ----------
    kind : str
        The file's ``run_kind``.
    data : dict of numpy.ndarray
        Every numeric dataset of the kind's group (see the subclass), by name.
    units : dict of str
        The ``units`` attribute of each dataset of ``data``.
    summary : dict or None
        ``/analysis/summary`` (JSON), when the file has one.
    provenance : dict
        ``/provenance``: the scene text and origin, the program version, the command line.
    output : str
        The file read.

    ``result.name`` is ``result.data["name"]`` for every dataset name.
    """

    def __init__(self, kind: str, data: Dict[str, np.ndarray], units: Dict[str, str],
                 summary: Optional[Dict[str, Any]], output: str,
                 provenance: Optional[Dict[str, Any]] = None):
        self.kind = kind
        self.data = data
        self.units = units
        self.summary = summary
        self.output = output
        self.provenance: Dict[str, Any] = dict(provenance or {})

    def __getattr__(self, name: str) -> Any:
        data = self.__dict__.get("data", {})
        if name in data:
            return data[name]
        raise AttributeError(f"{type(self).__name__} from {self.__dict__.get('output')} has no "
                             f"{name!r} (datasets: {', '.join(sorted(data))})")

    def __repr__(self) -> str:
        return f"<magsheet.{type(self).__name__} {self.output}: {', '.join(sorted(self.data))}>"


class Track(FileResult):
    """A path-following result (``magsheet track -o``): ``data`` holds ``/analysis/track``
    (``time``, ``x``, ``y``, ``heading``, ``speed``, ``deviation``, ``segment_start``) and, with
    the prefix ``speed_table_``, ``/analysis/speed_table`` (``speed_table_field``, ...)."""


class Flow(FileResult):
    """A flow-field result (``magsheet flow -o``): ``data`` holds ``/flow`` (``points``,
    ``first_axis``, ``second_axis``, ``time``, ``velocity``, ``mean_velocity``, ``mean_ux``,
    ``source_position``, ``source_force``, ``source_blob``); ``summary`` is
    ``/flow/definition``."""


class Response(FileResult):
    """A frequency response (``magsheet response -o``): ``data`` holds
    ``/analysis/response`` (``frequency``, ``tip_amplitude``, ``tip_phase``, ``periodic``,
    ``periods``, ``shape_repeat_error``, ``steps``, ``wall_time``), one value per drive
    frequency; ``summary`` is the ``--json`` object (resonance, quality factor, peak)."""
