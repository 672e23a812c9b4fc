"""PyElastica 1.0.0 on the matched inertial problem of scenes/run_submerged_inertia.toml.

The submerged Fig. 10 sheet (2.20 x 0.66 x 0.03 mm, E = 0.165 MPa, density 2000 kg/m^3,
magnetization 45 kA/m rotating with s at one turn per length), free, in a 0.4 mT field rotating
ccw at 10 Hz, with the resistive-force drag xi_n = 4.0664e-3, xi_t = 3.0059e-3 Pa s, from rest,
3 periods. Prints one JSON line: the centroid velocity over period 3 (trapezoid mean of the
nodes, as magsheet's summary), the wall and CPU time of the time loop (after a short warm-up
that compiles PyElastica's numba kernels), the number of steps.

The Cosserat rod (round section in PyElastica) is matched to the sheet where the sheet's
physics lives: the radius gives the sheet's area (mass per length rho W T), its bend matrix and
the segments' rotational inertia are the sheet's (E W T^3 / 12, rho W T^3 / 12), stretch and
shear keep PyElastica's E A and
G A = E A / 3 (Poisson 0.5): strains ~3e-4 under the magnetic couple, so the rod is inextensible
and unshearable to about the accuracy compared (magsheet's Kirchhoff rod neglects the
rotational inertia, of relative size T^2 k^2 / 12 ~ 6e-4 for the sheet's wavenumbers k). Drag per node: -(xi_t (v.t) t + xi_n (v - (v.t) t)) on
the node's dual length (h/2 at the ends), t the mean tangent of the adjacent elements; magnetic
couple per element A M |B| sin(angle(B) - theta - 2 pi s / L), s at the element's middle,
applied in the element's material frame. Position Verlet, fixed step `--dt`.

Two sections: `--section sheet` (above: the sheet's rotational inertia; Verlet's step is then
bounded by a segment's shear-rotation oscillation, 1 / omega_s = 1.7e-6 s whatever the mesh)
and `--section round` (PyElastica's own inertia of the round section, rho A^2 / (4 pi), 21 times
the sheet's: the step is bounded by the stretch waves only, h / c with c = sqrt(E / rho), so it
grows with h, at the price of a model difference of about 1.2e-3 in the velocity).

    python bench/pyelastica_peer.py --elements 50 --dt 1e-5 [--section round]   # one run, JSON
    python bench/pyelastica_peer.py compare [--repeat 3]   # both sides' cheapest runs at <= 0.15 %
                                                           # error, alternated: bench/pyelastica_peer.csv
    python bench/pyelastica_peer.py scan    # the settings searched for them: bench/pyelastica_scan.csv

Run it with a Python that has PyElastica 1.0.0 (bench/.venv, see README); magsheet is
MAGSHEET_BIN or target/release/magsheet.
"""
import argparse
import csv
import datetime
import json
import math
import os
import resource
import statistics
import subprocess
import time

import numba
import numpy as np
import elastica as ea

# PyElastica refuses bending stiffnesses and moments of inertia below 2.2e-12 (its absolute
# tolerance): the run is in millimetres, milliseconds and milligrams. Then a pressure of 1 Pa
# is 1e-3, a force of 1 N is 1e3, a viscous drag of 1 Pa s is 1 and a velocity of 1 m/s is 1.
L, W, T = 2.20, 0.66, 0.03  # mm
E, RHO = 0.165e6 * 1e-3, 2000.0 * 1e-3  # mg/(mm ms^2), mg/mm^3
B0, FREQ = 0.4e-3, 10.0 * 1e-3  # T, 1/ms
# A M (area times magnetization, N/T) in force units per tesla.
AM = (0.66e-3 * 0.03e-3) * 45e3 * 1e3
XI_N, XI_T = 4.0664e-3, 3.0059e-3  # Pa s = mg/(mm ms)
PERIOD = 1.0 / FREQ  # ms
NPER = 3


class Sim(ea.BaseSystemCollection, ea.Forcing):
    pass


@numba.njit(cache=True)
def _drag(tangents, velocity, dual, forces):
    n = tangents.shape[1]
    for k in range(n + 1):
        tx = tz = 0.0
        if k > 0:
            tx += tangents[0, k - 1]
            tz += tangents[2, k - 1]
        if k < n:
            tx += tangents[0, k]
            tz += tangents[2, k]
        norm = np.sqrt(tx * tx + tz * tz)
        tx /= norm
        tz /= norm
        vx, vy, vz = velocity[0, k], velocity[1, k], velocity[2, k]
        vt = vx * tx + vz * tz
        forces[0, k] -= dual[k] * (XI_T * vt * tx + XI_N * (vx - vt * tx))
        forces[1, k] -= dual[k] * XI_N * vy
        forces[2, k] -= dual[k] * (XI_T * vt * tz + XI_N * (vz - vt * tz))


@numba.njit(cache=True)
def _couple(tangents, directors, material, am_h, bx, bz, torques):
    for j in range(tangents.shape[1]):
        phi = np.arctan2(tangents[2, j], tangents[0, j]) + material[j]
        tau = am_h * (bz * np.cos(phi) - bx * np.sin(phi))
        # Positive tau turns x towards z: about -y; into the element's material frame.
        for i in range(3):
            torques[i, j] -= directors[i, 1, j] * tau


class SheetLoads(ea.NoForces):
    """RFT drag on the nodes and the magnetic couple on the elements (x-z plane)."""

    def __init__(self, n):
        super().__init__()
        h = L / n
        self.h = h
        self.dual = np.full(n + 1, h)
        self.dual[0] = self.dual[-1] = 0.5 * h
        self.material = 2.0 * np.pi * (np.arange(n) + 0.5) * h / L

    def apply_forces(self, system, time=0.0):
        _drag(system.tangents, system.velocity_collection, self.dual, system.external_forces)

    def apply_torques(self, system, time=0.0):
        a = 2.0 * np.pi * FREQ * time
        _couple(
            system.tangents,
            system.director_collection,
            self.material,
            AM * self.h,
            B0 * np.cos(a),
            B0 * np.sin(a),
            system.external_torques,
        )


def build(n, section="sheet"):
    radius = np.sqrt(W * T / np.pi)
    rod = ea.CosseratRod.straight_rod(
        n,
        np.zeros(3),
        np.array([1.0, 0.0, 0.0]),
        np.array([0.0, 0.0, 1.0]),
        L,
        radius,
        RHO,
        youngs_modulus=E,
    )
    # The sheet's bending stiffness and (section "sheet") rotational inertia about both bending
    # axes (the motion bends about d2). The round section's inertia, rho A^2 / (4 pi), is 21
    # times the sheet's: kept (section "round"), it moves the period-3 velocity by about 1.2e-3.
    i_sheet = W * T**3 / 12.0
    rod.bend_matrix[0, 0, :] = E * i_sheet
    rod.bend_matrix[1, 1, :] = E * i_sheet
    h = L / n
    for k in range(n if section == "sheet" else 0):
        j = rod.mass_second_moment_of_inertia[:, :, k].copy()
        j[0, 0] = j[1, 1] = RHO * i_sheet * h
        rod.mass_second_moment_of_inertia[:, :, k] = j
        rod.inv_mass_second_moment_of_inertia[:, :, k] = np.linalg.inv(j)
    sim = Sim()
    sim.append(rod)
    sim.add_forcing_to(rod).using(SheetLoads, n)
    sim.finalize()
    return sim, rod


def centroid(rod):
    x = rod.position_collection
    n = x.shape[1] - 1
    return (x[:, 1:n].sum(axis=1) + 0.5 * (x[:, 0] + x[:, n])) / n


def run(n, dt, section="sheet"):
    """One run of `n` elements at the step `dt` (s, rounded to a whole number per period)."""
    steps_per_period = int(round(PERIOD / (dt * 1e3)))
    dt = PERIOD / steps_per_period
    # Warm-up: numba compiles the kernels on the first steps.
    sim, rod = build(n, section)
    stepper = ea.PositionVerlet()
    t = np.float64(0.0)
    for _ in range(5):
        t = stepper.step(sim, t, np.float64(dt))
    sim, rod = build(n, section)
    stepper = ea.PositionVerlet()
    t = np.float64(0.0)
    start, start_cpu = time.perf_counter(), time.process_time()
    c2 = None
    for period in range(NPER):
        for _ in range(steps_per_period):
            t = stepper.step(sim, t, np.float64(dt))
        if period == NPER - 2:
            c2 = centroid(rod)
    wall, cpu = time.perf_counter() - start, time.process_time() - start_cpu
    c3 = centroid(rod)
    v = (c3 - c2) / PERIOD
    finite = bool(np.all(np.isfinite(rod.position_collection)))
    return {
        "elements": n,
        "section": section,
        "dt": dt * 1e-3,
        "steps": 3 * steps_per_period,
        "velocity_m_s": [float(v[0]), float(v[2])],
        "wall_s": wall,
        "cpu_s": cpu,
        "finite": finite,
    }


# --- Both sides on one machine: `compare` and `scan` -----------------------------------------

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SCENE = os.path.join(ROOT, "scenes", "run_submerged_inertia.toml")
BIN = os.environ.get("MAGSHEET_BIN", os.path.join(ROOT, "target", "release", "magsheet"))
# Stretch-wave speed c, m/s.
WAVE_SPEED = math.sqrt(0.165e6 / 2000.0)
# The shear-rotation oscillation of a segment with the sheet's inertia: 1 / omega_s, s
# (omega_s^2 = alpha_c G A / (rho I), alpha_c = 27/28, G = E / 3, I = W T^3 / 12).
SHEAR_ROTATION = 1.0 / math.sqrt(27.0 / 28.0 * 0.165e6 / 3.0 * 12.0 / (2000.0 * 0.03e-3**2))
# The error compared at (0.15 %), and the largest time error (against the same mesh at a tight
# tolerance) of a run counted as converged.
TARGET = 1.5e-3
TIME_TARGET = 1.5e-4


def largest_stable_step(elements, section):
    """Position Verlet's step on this mesh, found by trial: 0.99 h / c with the round section
    (1.05 h / c blows up at 90 elements); with the sheet's inertia the smaller of 0.8 h / c and
    1 / omega_s (1.43 / omega_s blew up at 100 elements; at 140 elements, where the two bounds
    meet, 1 / omega_s = 0.96 h / c blew up and 0.8 h / c runs)."""
    h = 2.20e-3 / elements
    if section == "sheet":
        return min(0.8 * h / WAVE_SPEED, SHEAR_ROTATION)
    return 0.99 * h / WAVE_SPEED


# The configurations compared (chosen by `scan`, README "Rod inertia: the integrator"): each
# side's cheapest run at or below TARGET, and PyElastica with the sheet's inertia (matched
# physics, its step held by the shear-rotation bound).
PEER_CHEAPEST = {"elements": 86, "section": "round", "dt": largest_stable_step(86, "round")}
PEER_SHEET = {"elements": 100, "section": "sheet", "dt": largest_stable_step(100, "sheet")}
MAGSHEET_CHEAPEST = {"elements": 88, "method": "radau5", "rtol": 1e-2}
MAGSHEET_BDF = {"elements": 88, "method": "bdf", "rtol": 1e-7}


def error(v):
    """|v - v_ref| / |v_ref| of the period-3 velocity (um/s) against the converged reference."""
    from work_precision import V_REF

    return math.hypot(v[0] - V_REF[0], v[1] - V_REF[1]) / math.hypot(*V_REF)


def time_error(v, tight):
    from work_precision import V_REF

    return math.hypot(v[0] - tight[0], v[1] - tight[1]) / math.hypot(*V_REF)


def magsheet(elements, method, rtol):
    """One magsheet process on the matched scene (no output file, JSON summary): its CPU time
    (user + system of the whole process: parsing, set-up, start and the run) and the
    integration's own wall time."""
    args = [BIN, "run", SCENE, "--json", "-q"]
    for key, value in (("elements", elements), ("method", f'"{method}"'), ("rtol", rtol)):
        args += ["--set", f"solver.{key}={value}"]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run(args, capture_output=True, text=True, check=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    d = json.loads(out.stdout)
    return {
        "velocity_um_s": [c * 1e6 for c in d["swim_velocity_m_s"]],
        "steps": d["solver"]["steps"],
        "cpu_s": after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime,
        "wall_s": d["solver"]["wall_s"],
    }


def peer(elements, section, dt):
    r = run(elements, dt, section)
    return {
        "velocity_um_s": [c * 1e6 for c in r["velocity_m_s"]] if r["finite"] else [math.nan] * 2,
        "steps": r["steps"],
        "cpu_s": r["cpu_s"],
        "wall_s": r["wall_s"],
    }


FIELDS = ["date_utc", "load_1min", "side", "role", "elements", "setting", "steps", "vx_um_s",
          "vz_um_s", "error", "time_error", "cpu_s", "wall_s"]


def row(side, role, config, result, tight=None):
    """A CSV row; `tight`: the velocity of the same mesh at a tight tolerance, whose distance
    (relative to |v_ref|) is the run's time error."""
    if side == "magsheet":
        setting = f"{config['method']} rtol {config['rtol']:g}"
    else:
        setting = f"{config['section']} section, dt {config['dt']:.4e} s"
    return {
        "date_utc": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M"),
        "load_1min": f"{os.getloadavg()[0]:.1f}",
        "side": side,
        "role": role,
        "elements": config["elements"],
        "setting": setting,
        "steps": result["steps"],
        "vx_um_s": f"{result['velocity_um_s'][0]:.4f}",
        "vz_um_s": f"{result['velocity_um_s'][1]:.4f}",
        "error": f"{error(result['velocity_um_s']):.3e}",
        "time_error": f"{time_error(result['velocity_um_s'], tight):.1e}" if tight else "",
        "cpu_s": f"{result['cpu_s']:.3f}",
        "wall_s": f"{result['wall_s']:.3f}",
    }


def write(name, rows):
    with open(os.path.join(HERE, name), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        w.writeheader()
        w.writerows(rows)
    print(f"wrote bench/{name}")


def compare(repeat):
    """Each side's cheapest run (and PyElastica with the sheet's inertia, magsheet with BDF),
    alternated `repeat` times in one sitting; magsheet's cheapest three times in each (a 0.1 s
    run is the one a burst of the machine's other jobs can double). Prints the CPU ratios of
    the medians and of the minima over all sittings (the other jobs only add time)."""
    rows = []
    for _ in range(repeat):
        rows.append(row("pyelastica", "cheapest", PEER_CHEAPEST, peer(**PEER_CHEAPEST)))
        for _ in range(3):
            rows.append(row("magsheet", "cheapest", MAGSHEET_CHEAPEST,
                            magsheet(**MAGSHEET_CHEAPEST)))
        rows.append(row("pyelastica", "sheet inertia", PEER_SHEET, peer(**PEER_SHEET)))
        rows.append(row("magsheet", "bdf", MAGSHEET_BDF, magsheet(**MAGSHEET_BDF)))
        for r in rows[-6:]:
            print(json.dumps(r), flush=True)
    write("pyelastica_peer.csv", rows)

    def cpu(side, role):
        return sorted(float(r["cpu_s"]) for r in rows if (r["side"], r["role"]) == (side, role))

    base = cpu("magsheet", "cheapest")
    for role in ("cheapest", "sheet inertia"):
        peer_cpu = cpu("pyelastica", role)
        print(f"PyElastica {role} / magsheet's cheapest, CPU: medians "
              f"{statistics.median(peer_cpu) / statistics.median(base):.1f}x, minima "
              f"{peer_cpu[0] / base[0]:.1f}x")


def scan():
    """The settings searched: PyElastica over elements (both sections, each at its largest
    stable step), magsheet over elements x method x rtol; one run each."""
    rows = []
    peers = [(n, "round") for n in (50, 70, 80, 86, 90, 100, 140)]
    peers += [(n, "sheet") for n in (70, 90, 100, 140)]
    for n, section in peers:
        cfg = {"elements": n, "section": section, "dt": largest_stable_step(n, section)}
        rows.append(row("pyelastica", "scan", cfg, peer(**cfg)))
        print(json.dumps(rows[-1]), flush=True)
    # Each mesh and method from its tightest tolerance: that run's velocity is the time
    # error's reference for the looser ones (a run whose time error cancels part of the mesh's
    # is not counted as converged).
    grid = [(n, "radau5", (1e-6, 1e-3, 1e-2, 1e-1)) for n in (80, 84, 88, 96)]
    grid += [(n, "bdf", (1e-7, 1e-6, 1e-5, 1e-4)) for n in (84, 88, 96, 128)]
    for n, method, rtols in grid:
        tight = None
        for rtol in rtols:
            cfg = {"elements": n, "method": method, "rtol": rtol}
            result = magsheet(**cfg)
            rows.append(row("magsheet", "scan", cfg, result, tight))
            tight = tight or result["velocity_um_s"]
            print(json.dumps(rows[-1]), flush=True)
    write("pyelastica_scan.csv", rows)
    for side in ("pyelastica", "magsheet"):
        ok = [r for r in rows if r["side"] == side and float(r["error"]) <= TARGET
              and float(r["time_error"] or 0.0) <= TIME_TARGET]
        print(f"{side}, the three cheapest at <= {TARGET:.2%}:")
        for r in sorted(ok, key=lambda r: float(r["cpu_s"]))[:3]:
            print(f"  {r['elements']} elements, {r['setting']}: error {r['error']}, "
                  f"{r['cpu_s']} s CPU")

if __name__ == "__main__":
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("what", nargs="?", choices=["compare", "scan"], help="both sides (see above)")
    p.add_argument("--elements", type=int)
    p.add_argument("--dt", type=float)
    p.add_argument("--section", choices=["sheet", "round"], default="sheet")
    p.add_argument("--repeat", type=int, default=3)
    a = p.parse_args()
    if a.what == "compare":
        compare(a.repeat)
    elif a.what == "scan":
        scan()
    elif a.elements and a.dt:
        print(json.dumps(run(a.elements, a.dt, a.section)))
    else:
        p.error("give compare, scan, or --elements and --dt")
