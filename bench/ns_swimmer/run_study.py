"""Thrust of a swimming sheet with prescribed kinematics, towed in 2-D Navier-Stokes (FreeFem++).

Usage:
  python3 run_study.py run KINEMATICS.csv WORKDIR --speeds 0.07,0.139,0.21 --study-speed 0.139
                       [--jobs 5] [--periods 8] [--study-periods 8]
                       [--mesh h=0.02,h1=0.06,h2=0.25,h3=4.0] [--stiff 0] [--steps 32]
  python3 run_study.py table KINEMATICS.csv WORKDIR OUT.csv [--study-speed 0.139] [--steps 32]

`run` converts the kinematics (kinematics.py's CSV) to towed_swimmer.edp's input and runs, side
by side (--jobs), the base case at every speed (non-dimensional: L = 1, 1/f = 1) and at the
study speed a finer mesh (every element size / 1.5) and a halved time step. `table` reads their
force logs and writes OUT.csv (header below). Speeds are non-dimensional, U / (L f).
`--mesh` sets the base mesh (towed_swimmer.edp's -h, -h1, -h2, -h3; the defaults are the Fig. 9
study's), `--stiff` the mesh extension's stiffening exponent (towed_swimmer.edp's -stiff; the
Table 1 study's 1 keeps its larger heave from inverting cells); `--study-periods` the length of
the finer-mesh and halved-step runs (default: --periods), which are compared with the base at
their last period. `--steps` is the base case's time steps per period (the halved-step run takes
twice as many); `table` needs the value the runs were made with to cut the force logs into periods.

The periodic state. Each run starts from the steady flow past the straight body at its speed and
ramps the deformation in over the first period; the period-mean force of period p, over the
steps t in (p - 1, p], is tabulated for the last period reached. After the start-up the period
means m_p approach their limit geometrically: the changes d_p = m_p - m_(p-1) follow
d_(p+1) = r d_p with a decay ratio |r| < 1 (single ratios of 0.45-0.7 in the Fig. 9 runs; fitted
0.7-0.94 in the 12-period Table 1 runs at 32 steps per period), so the last period N still lacks the series' tail

    m_inf - m_N = d_N (r + r^2 + ...) = d_N r / (1 - r).

`remainder` fits r by least squares through the origin to the pairs (d_p, d_(p+1)) of the last
WINDOW changes (from d_4 on: d_2 and d_3 are the ramp's and the start-up's), with the standard
error s_r of that slope from the pairs' scatter about it; `periodic_change` is d_N r / (1 - r)
and `periodic_bound` the largest |d_N r' / (1 - r')| for r' in [r - 2 s_r, r + 2 s_r] (r/(1-r)
grows with r, so an end of the interval). When r + 2 s_r >= 1 the data do not show the means
settling: the bound is infinite, and so is the row's uncertainty, rather than the finite number
a single ratio near 1 gave (d r / (1 - r) -> inf as r -> 1, while r >= 1 fell back to d alone).
Runs with fewer than MIN_PAIRS pairs have no scatter to judge r by: infinite too.
Mesh and time-step changes are compared at the same period of the two runs (the last both
reached): the start-up transient is the same flow in both.
"""
import csv
import os
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
BASE = {"h": 0.02, "h1": 0.06, "h2": 0.25, "h3": 4.0}
REFINE = 1.5
WINDOW = 6  # the last changes of the period means fitted for the decay ratio (module doc)
START_CHANGES = 2  # changes d_2 and d_3 are the ramp's and the start-up's, not the decay
MIN_PAIRS = 3  # fewer (d_p, d_(p+1)) pairs leave no scatter to judge the ratio by


def read_kinematics(path):
    head, rows = {}, []
    with open(path) as fh:
        for line in fh:
            if line.startswith("#"):
                if " = " in line:
                    k, v = line[1:].split(" = ", 1)
                    head[k.strip()] = v.strip()
            elif not line.startswith("station"):
                rows.append(line.strip().split(","))
    return head, rows


def write_freefem_kinematics(path, out):
    """The kinematics in towed_swimmer.edp's units (lengths / L) and layout."""
    head, rows = read_kinematics(path)
    length = float(head["length_m"])
    m, k = int(head["stations"]), int(head["harmonics"])
    c = np.zeros((m, 3, k + 1, 2))
    s = np.zeros(m)
    index = {"x": 0, "z": 1, "theta": 2}
    for j, sm, q, n, a, b in rows:
        scale = 1.0 if q == "theta" else 1.0 / length
        s[int(j)] = float(sm) / length
        c[int(j), index[q], int(n)] = [float(a) * scale, float(b) * scale]
    with open(out, "w") as fh:
        fh.write(f"{m} {k}\n")
        for j in range(m):
            fh.write(f"{s[j]:.12e} " + " ".join(f"{v:.12e}" for v in c[j].ravel()) + "\n")
    return head


def scales(head):
    length, freq = float(head["length_m"]), float(head["frequency_hz"])
    nu = float(head["kinematic_viscosity_m2_s"])
    rho = float(head["fluid_density_kg_m3"])
    return {"L": length, "f": freq, "nu_nd": nu / (length ** 2 * freq), "rho": rho,
            "b_nd": float(head["thickness_m"]) / length,
            "force": rho * length ** 3 * freq ** 2}  # N/m per non-dimensional force


def cases(speeds, study, periods, base, study_periods, steps=32):
    out = []
    for u in speeds:
        out.append((f"U{u}_base", u, dict(base), steps, periods))
    out.append((f"U{study}_dt", study, dict(base), 2 * steps, study_periods))
    out.append((f"U{study}_mesh", study, {k: v / REFINE for k, v in base.items()}, steps,
                study_periods))
    return out


def run(kin, work, speeds, study, jobs, periods, base, stiff, study_periods, steps=32):
    os.makedirs(work, exist_ok=True)
    head = write_freefem_kinematics(kin, os.path.join(work, "kinematics.txt"))
    sc = scales(head)

    def one(case):
        tag, u, mesh, steps, per = case
        args = ["FreeFem++", "-nw", "-v", "0", os.path.join(HERE, "towed_swimmer.edp"),
                "-kin", "kinematics.txt", "-U", str(u), "-nu", str(sc["nu_nd"]),
                "-b", str(sc["b_nd"]), "-steps", str(steps), "-periods", str(per),
                "-out", f"force_{tag}.txt"]
        for k, v in mesh.items():
            args += [f"-{k}", str(v)]
        if stiff:
            args += ["-stiff", str(stiff)]
        t0 = time.time()
        with open(os.path.join(work, f"log_{tag}.txt"), "w") as log:
            subprocess.run(args, cwd=work, stdout=log, stderr=subprocess.STDOUT, check=True)
        print(tag, f"{time.time() - t0:.0f} s", flush=True)

    with ThreadPoolExecutor(max_workers=jobs) as pool:
        list(pool.map(one, cases(speeds, study, periods, base, study_periods, steps)))


def period_means(path, steps):
    """Period means, per completed period, of the thrust -F_x in the residual form, in the
    traction form, and the traction's pressure and viscous parts. A run still going may have
    written its last line in part: only whole lines (five numbers) count."""
    with open(path) as fh:
        lines = [f for f in (line.split() for line in fh if not line.startswith("#")) if len(f) == 5]
    d = np.array(lines, dtype=float).reshape(-1, 5)
    full = len(d) // steps if d.shape[1] == 5 else 0
    return [-d[: full * steps, c].reshape(full, steps).mean(axis=1) for c in (1, 2, 3, 4)]


def remainder(means):
    """What the last period's mean still lacks from the periodic state (module doc): the signed
    estimate d_N r / (1 - r), its bound over the decay ratio's r +- 2 s_r, r and s_r."""
    changes = np.diff(means)[START_CHANGES:][-WINDOW:]
    if len(changes) < MIN_PAIRS + 1:
        return np.nan, np.inf, np.nan, np.nan
    x, y = changes[:-1], changes[1:]
    if x @ x == 0:  # periodic to the last digit
        return 0.0, 0.0, 0.0, 0.0
    r = float(x @ y / (x @ x))
    s_r = float(np.sqrt(np.sum((y - r * x) ** 2) / (len(x) - 1) / (x @ x)))
    last = changes[-1]
    estimate = last * r / (1 - r) if r < 1 else np.inf * np.sign(last)
    lo, hi = r - 2 * s_r, r + 2 * s_r
    bound = np.inf if hi >= 1 else max(abs(last * lo / (1 - lo)), abs(last * hi / (1 - hi)))
    return estimate, bound, r, s_r


def run_log(work, tag):
    """A run's log; FreeFem++ writes it out at the run's end, so a run stopped before (or still
    going) leaves it empty: then log_TAG_steady.txt, the output of towed_swimmer.edp with
    -periods 0 at the same speed and mesh (the steady start and the mesh alone), stands in."""
    path = os.path.join(work, f"log_{tag}.txt")
    steady = os.path.join(work, f"log_{tag}_steady.txt")
    if np.isnan(log_number(path, "Fx")) and os.path.exists(steady):
        return steady
    return path


def log_number(path, key):
    with open(path) as fh:
        for line in fh:
            f = line.split()
            if key in f:
                return float(f[f.index(key) + 1])
    return float("nan")


def table(kin, work, out, study, steps_per_period=32):
    head, _ = read_kinematics(kin)
    sc = scales(head)
    runs = {}
    for name in sorted(os.listdir(work)):
        if name.startswith("force_") and name.endswith(".txt"):
            tag = name[len("force_"):-len(".txt")]
            steps = 2 * steps_per_period if tag.endswith("_dt") else steps_per_period
            means = period_means(os.path.join(work, name), steps)
            if len(means[0]):
                runs[tag] = means
    base = {tag: v for tag, v in runs.items() if tag.endswith("_base")}
    st = f"U{study}"
    # the study: mesh and time step against the base at the same period (module doc)
    rel = {}
    for kind in ("mesh", "dt"):
        fine = runs.get(f"{st}_{kind}")
        if fine is None or len(fine[0]) == 0:
            continue
        p = min(len(fine[0]), len(base[f"{st}_base"][0]))
        rel[kind] = ([fine[c][p - 1] - base[f"{st}_base"][c][p - 1] for c in (0, 2)], p)
    rows = []
    for tag, (res, tra, pres, visc) in sorted(base.items(), key=lambda kv: float(kv[0][1:].split("_")[0])):
        u = float(tag[1:].split("_")[0])
        log = run_log(work, tag)
        steady = log_number(log, "Fx")  # the straight body's steady drag at this speed
        study_steady = log_number(run_log(work, f"{st}_base"), "Fx")
        scale = steady / study_steady  # study changes scaled with the drag at this speed
        mesh_change, mesh_p = (np.array(rel["mesh"][0]) * scale if "mesh" in rel else [np.nan] * 2)
        dt_change, dt_p = (np.array(rel["dt"][0]) * scale if "dt" in rel else [np.nan] * 2)
        periodic_change, periodic_bound, ratio, ratio_error = remainder(res)
        periodic_bound_p = remainder(pres)[1]
        unc = np.nanmax(np.abs([mesh_change, dt_change, periodic_bound]))
        unc_p = np.nanmax(np.abs([mesh_p, dt_p, periodic_bound_p]))
        triangles = log_number(log, "triangles")
        body_edge = log_number(log, "min_body_edge")  # the base mesh's element size along the body
        delta = np.sqrt(2 * sc["nu_nd"] / (2 * np.pi))
        rows.append({
            "U_m_s": u * sc["L"] * sc["f"],
            "U_body_lengths_s": u * sc["f"],
            "thrust_N_per_m": res[-1] * sc["force"],
            "thrust_uncertainty_N_per_m": unc * sc["force"],
            "mesh_change_N_per_m": mesh_change * sc["force"],
            "dt_change_N_per_m": dt_change * sc["force"],
            "periodic_change_N_per_m": periodic_change * sc["force"],
            "periodic_bound_N_per_m": periodic_bound * sc["force"],
            "decay_ratio": ratio,
            "decay_ratio_error": ratio_error,
            "thrust_traction_N_per_m": tra[-1] * sc["force"],
            "pressure_thrust_N_per_m": pres[-1] * sc["force"],
            "pressure_thrust_uncertainty_N_per_m": unc_p * sc["force"],
            "viscous_thrust_N_per_m": visc[-1] * sc["force"],
            "straight_drag_N_per_m": steady * sc["force"],
            "period": len(res),
            "triangles": int(triangles) if np.isfinite(triangles) else "",
            "cells_per_stokes_layer": delta / body_edge,
            "Re_L": u / sc["nu_nd"],
        })
    with open(out, "w", newline="") as fh:
        version = subprocess.run(["FreeFem++", "-nw", "-v", "0"], capture_output=True,
                                 text=True).stdout.splitlines()[0]
        study_text = ", ".join([f"{k} at period {v[1]}" for k, v in rel.items()]
                               + [f"{k}: no full period, nan" for k in ("mesh", "dt") if k not in rel])
        fh.write(
            "# Period-mean force per width on a swimming sheet with prescribed kinematics, towed at U,\n"
            f"# 2-D Navier-Stokes (bench/ns_swimmer/run_study.py, towed_swimmer.edp, {version}, "
            f"{time.strftime('%Y-%m-%d')}),\n"
            f"# kinematics {os.path.basename(kin)} (from {head['source']}: {head['scene']}), liquid on both faces,\n"
            f"# nu {head['kinematic_viscosity_m2_s']} m^2/s, rho {head['fluid_density_kg_m3']} kg/m^3, "
            f"thickness {head['thickness_m']} m.\n"
            "# thrust_N_per_m: -F_x, the mean force along the swimming direction over the last period reached\n"
            "#   ('period'), from the discrete momentum residual on the body; thrust_traction_N_per_m the same from\n"
            "#   the wall traction integral, pressure_ and viscous_thrust its two parts (their sum);\n"
            "#   straight_drag_N_per_m the steady drag (+) of the straight body at U (the run's start).\n"
            "# mesh_change / dt_change: finer mesh (sizes / 1.5) and halved time step minus the base at the same\n"
            f"#   period, run at U = {study} L f ({study_text}), scaled to each U by straight_drag;\n"
            "#   periodic_change: what the period means still lack, the last change d continued geometrically,\n"
            "#   d r / (1 - r), at the decay_ratio r fitted to the last changes (decay_ratio_error its standard\n"
            "#   error from their scatter); periodic_bound: the largest |d r' / (1 - r')| for r' within r +- 2 errors\n"
            "#   (inf if that reaches 1: not shown to settle); thrust_uncertainty: the largest magnitude of\n"
            "#   mesh_change, dt_change and periodic_bound (pressure_thrust_uncertainty: the same for the pressure part).\n"
            f"# time steps per period: {steps_per_period} (base and finer mesh), {2 * steps_per_period} (halved step).\n"
            "# cells_per_stokes_layer: sqrt(2 nu / omega) / the element size along the body (P2: two nodes per cell).\n")
        w = csv.DictWriter(fh, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    for r in rows:
        print(r)


def mesh_option(text):
    """The base mesh: BASE with the sizes given as "h=0.01,h1=0.03" replaced."""
    mesh = dict(BASE)
    for item in filter(None, text.split(",")):
        key, value = item.split("=")
        if key not in BASE:
            sys.exit(f"--mesh: unknown size {key!r} (one of {', '.join(BASE)})")
        mesh[key] = float(value)
    return mesh


def option(name, default):
    return sys.argv[sys.argv.index(name) + 1] if name in sys.argv else default


if __name__ == "__main__":
    mode = sys.argv[1]
    study_speed = float(option("--study-speed", "0.139087"))
    if mode == "run":
        periods = int(option("--periods", "8"))
        run(sys.argv[2], sys.argv[3], [float(v) for v in option("--speeds", "").split(",")],
            study_speed, int(option("--jobs", "5")), periods,
            mesh_option(option("--mesh", "")), float(option("--stiff", "0")),
            int(option("--study-periods", str(periods))), int(option("--steps", "32")))
    elif mode == "table":
        table(sys.argv[2], sys.argv[3], sys.argv[4], study_speed, int(option("--steps", "32")))
    else:
        sys.exit(__doc__)
