"""Results as Python objects: :class:`Run` (a dynamics run), :class:`Statics` (equilibrium
shapes over the field directions) and sweep tables. Pure Python and numpy, shared by the
compiled runs and :func:`magsheet.load`."""
from __future__ import annotations

from typing import Any, Dict, List, Optional, Union

import numpy as np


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
    output : str or None
        The complete HDF5 result file, when one was written (or read).
    warnings : list of str
        What the setup and the analysis want the user to know.
    """

    def __init__(self, summary: Optional[Dict[str, Any]], time: np.ndarray,
                 field_angle: np.ndarray, x: np.ndarray, z: np.ndarray, theta: np.ndarray,
                 s: np.ndarray, output: Optional[str] = None,
                 warnings: Optional[List[str]] = None, complete: bool = True):
        self.summary = summary
        self.time = time
        self.field_angle = field_angle
        self.x = x
        self.z = z
        self.theta = theta
        self.s = s
        self.output = output
        self.complete = complete
        self.warnings = list(warnings or []) + list((summary or {}).get("warnings", []))

    def _get(self, key: str) -> Any:
        if self.summary is None:
            raise ValueError(
                f"{self.output}: an unfinished run has no summary (only its frames); "
                "continue it with `magsheet run --restart`")
        return self.summary[key]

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


def sweep_rows(points: List[Dict[str, Any]], keys: List[str]) -> List[Dict[str, Any]]:
    """One flat dict per sweep point: ``index``, each swept key (its value as given), then the
    columns of the sweep's CSV file."""
    rows = []
    for p in points:
        row: Dict[str, Any] = {"index": p["index"]}
        for k in keys:
            row[k] = p["values"].get(k)
        thrust = p.get("thrust_N")
        row.update({
            "frequency_hz": p.get("frequency_hz"),
            "viscosity_m2_s": p.get("viscosity_m2_s"),
            "dynamic_viscosity_pa_s": p.get("dynamic_viscosity_pa_s"),
            "swim_speed_m_s": p.get("swim_speed_m_s"),
            "thrust_x_n": None if thrust is None else thrust[0],
            "thrust_z_n": None if thrust is None else thrust[1],
            "periodic_from_period": p.get("periodic_from_period"),
            "r_nor": p.get("r_nor"),
            "steps": p.get("steps"),
            "wall_s": p.get("wall_s"),
            "error": p.get("error"),
            "warnings": p.get("warnings", []),
        })
        rows.append(row)
    return rows


def as_table(rows: List[Dict[str, Any]], as_frame: Optional[bool]) -> Union[List[Dict[str, Any]], Any]:
    """``rows`` as a pandas DataFrame when pandas is importable (or ``as_frame`` is True), else
    the list itself."""
    if as_frame is False:
        return rows
    try:
        import pandas as pd
    except ImportError:
        if as_frame:
            raise
        return rows
    return pd.DataFrame(rows)
