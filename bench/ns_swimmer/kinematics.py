"""The prescribed kinematics of a magsheet swimmer for the 2-D Navier-Stokes case (towed_swimmer.edp).

Usage: python3 kinematics.py RUN.h5 OUT.csv [--harmonics 8] [--stations 65]

Reads the last period of a magsheet dynamics result (docs/hdf5.md: /frames/time, x, z, theta,
/mesh/s, /provenance/resolved_parameters) and writes the centreline over that period in the body
frame as Fourier coefficients in time at stations along the sheet.

The body frame: it translates with the period-mean velocity V of the node centroid and does not
turn; its x axis points against V (from the leading edge s = 0 to the trailing edge s = L, the
direction the water streams past a swimmer held at its mean speed), its z axis is x turned by
+90 degrees (a proper rotation of the lab's x-z plane). Its origin puts the period- and
s-mean of the centreline at (L/2, 0), so the straight reference sheet is 0 <= x <= L, z = 0.
Everything the swimmer does besides its mean translation (deformation, heave, pitch, surge)
stays in the shapes.

In the body frame, with t measured from the start of the last period and omega = 2 pi f,
    q(s, t) = a_0(s) + sum_{n=1}^{K} [a_n(s) cos(n omega t) + b_n(s) sin(n omega t)]
for q = x, z (m) and theta (rad, the tangent angle from the body x axis towards z). The
coefficients come from the FFT of the frames of the last period (frames_per_period samples, the
closing frame excluded) and are resampled from the rod's nodes to `--stations` equally spaced
stations by a cubic spline in s (a not-a-knot spline of each coefficient: the same as splining
every sample). The file states the truncation: the largest dropped harmonic's amplitude.

Output (CSV, '#' header lines): the run's parameters as '# key = value' lines, then columns
station, s_m, quantity (x, z or theta), harmonic n, a_n, b_n (b_0 = 0).
"""
import json
import sys

import h5py
import numpy as np
from scipy.interpolate import CubicSpline


def option(name, default):
    return type(default)(sys.argv[sys.argv.index(name) + 1]) if name in sys.argv else default


def last_period(path):
    with h5py.File(path, "r") as f:
        params = json.loads(f["provenance/resolved_parameters"][()])
        params["command_line"] = f["provenance"].attrs["command_line"]
        count = int(f.attrs["frame_count"])
        fr = {k: f["frames"][k][:count] for k in ("time", "x", "z", "theta")}
        s = f["mesh/s"][()]
    per = params["solver"]["frames_per_period"]
    freq = params["field"]["program"]["frequency_hz"]
    t = fr["time"]
    if count < per + 1:
        sys.exit(f"{path}: {count} frames, fewer than one period ({per} + 1)")
    dt = np.diff(t[-per - 1:])
    if np.max(np.abs(dt * per * freq - 1.0)) > 1e-6:
        sys.exit(f"{path}: the last period's frames are not equally spaced at 1 / ({per} f)")
    sl = slice(count - per - 1, count)
    return params, s, {k: v[sl] for k, v in fr.items()}, per, freq


def body_frame(s, fr, per, freq):
    """Positions and angles of the last period in the body frame (module doc)."""
    t = fr["time"] - fr["time"][0]
    cx, cz = fr["x"].mean(axis=1), fr["z"].mean(axis=1)
    period = 1.0 / freq
    v = np.array([cx[-1] - cx[0], cz[-1] - cz[0]]) / period
    ex = -v / np.linalg.norm(v)
    ez = np.array([-ex[1], ex[0]])
    rx = fr["x"] - cx[0] - v[0] * t[:, None]
    rz = fr["z"] - cz[0] - v[1] * t[:, None]
    bx = rx * ex[0] + rz * ex[1]
    bz = rx * ez[0] + rz * ez[1]
    keep = slice(0, per)  # the closing frame repeats the first one a period later
    bx, bz = bx[keep], bz[keep]
    bx += s.mean() - bx.mean()
    bz -= bz.mean()
    th = np.unwrap(fr["theta"][keep] - np.arctan2(ex[1], ex[0]), axis=0)
    th -= 2 * np.pi * np.round(th.mean() / (2 * np.pi))
    return {"x": bx, "z": bz, "theta": th}, v, ex


def fourier(samples, harmonics):
    """a_n, b_n (n = 0..K) of each column of `samples` (rows: equally spaced over one period)."""
    n = samples.shape[0]
    c = np.fft.rfft(samples, axis=0) / n
    a = 2 * c.real
    b = -2 * c.imag
    a[0] /= 2
    if n % 2 == 0:
        a[n // 2] /= 2
    dropped = np.hypot(a[harmonics + 1:], b[harmonics + 1:]).max() if harmonics + 1 < len(a) else 0.0
    return a[: harmonics + 1], b[: harmonics + 1], dropped


def main():
    src, out = sys.argv[1], sys.argv[2]
    harmonics = option("--harmonics", 8)
    stations = option("--stations", 65)
    params, s, fr, per, freq = last_period(src)
    shapes, v, ex = body_frame(s, fr, per, freq)
    st = np.linspace(s[0], s[-1], stations)
    rows, dropped = [], {}
    for q, samples in shapes.items():
        a, b, drop = fourier(samples, harmonics)
        dropped[q] = drop
        sa, sb = CubicSpline(s, a, axis=1)(st), CubicSpline(s, b, axis=1)(st)
        for j in range(stations):
            for n in range(harmonics + 1):
                rows.append(f"{j},{st[j]:.9e},{q},{n},{sa[n, j]:.9e},{sb[n, j]:.9e}")
    sheet, env = params["sheet"], params["environment"]
    head = {
        "source": src.split("/")[-1],
        "scene": params["origin"],
        "command_line": params["command_line"],
        "length_m": sheet["length_m"],
        "width_m": sheet["width_m"],
        "thickness_m": sheet["thickness_m"],
        "frequency_hz": freq,
        "kinematic_viscosity_m2_s": env["viscosity_m2_s"],
        "fluid_density_kg_m3": env["fluid_density_kg_m3"],
        "medium": env["medium"],
        "wavelength_m": params["magnetization"]["wavelength_m"],
        "model_swim_speed_m_s": float(np.linalg.norm(v)),
        "swim_direction_lab": f"{-ex[0]:.9f} {-ex[1]:.9f}",
        "harmonics": harmonics,
        "stations": stations,
        "frames_in_period": per,
        "largest_dropped_harmonic_x_m": dropped["x"],
        "largest_dropped_harmonic_z_m": dropped["z"],
        "largest_dropped_harmonic_theta_rad": dropped["theta"],
    }
    with open(out, "w") as fh:
        fh.write("# Body-frame centreline of a magsheet swimmer over its last period (bench/ns_swimmer/kinematics.py):\n"
                 "# q(s, t) = a_0 + sum_n a_n cos(n 2 pi f t) + b_n sin(n 2 pi f t), q = x, z (m), theta (rad);\n"
                 "# x from the leading edge (s = 0) to the trailing edge, against the swimming direction.\n")
        for k, val in head.items():
            fh.write(f"# {k} = {val}\n")
        fh.write("station,s_m,quantity,harmonic,a,b\n")
        fh.write("\n".join(rows) + "\n")
    print(json.dumps(head))


if __name__ == "__main__":
    main()
