"""Work-precision of magsheet against PyElastica 1.0.0 on the matched inertial problem
(scenes/run_submerged_inertia.toml; bench/pyelastica_peer.py is the same sheet in PyElastica).

Error: |v - v_ref| / |v_ref| of the centroid velocity over period 3, v_ref the converged
reference below. Wall time: the time loop only (magsheet's `wall_s` of the integration,
PyElastica's stepping loop after numba compiled its kernels). Each run is one process, run one
after another on the same machine.

    python bench/work_precision.py magsheet   # magsheet over elements x rtol (needs MAGSHEET_BIN
                                              # or target/release/magsheet)
    python bench/work_precision.py peer       # PyElastica over elements at its stable step
    python bench/work_precision.py table      # both tables from the JSON lines in bench/out/
    python bench/work_precision.py reference  # recompute the reference (minutes)

Run `peer` with the venv that has PyElastica (bench/.venv, see README); the others need only
the standard library.
"""
import json
import math
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
OUT = os.path.join(HERE, "out")
SCENE = os.path.join(ROOT, "scenes", "run_submerged_inertia.toml")
BIN = os.environ.get("MAGSHEET_BIN", os.path.join(ROOT, "target", "release", "magsheet"))

# Converged reference, um/s: Richardson extrapolation (second order in h, observed ratio 4.0 of
# successive differences in v_z from 64, 128, 256 elements) of magsheet with Radau IIA at rtol
# 1e-7: 128: (-137.3561, -110.7076), 256: (-137.3404, -110.6251) (`reference` below). Time
# error: at 64 elements rtol 1e-7 and 1e-9 agree to 6e-7 relative. The earlier BDF2 reference
# (rtol 1e-8, (-137.34586, -110.60822)) is 8.5e-5 from it: BDF2's time error at rtol 1e-8 (its
# 256-element run is 7.5e-5 from Radau's).
V_REF = (-137.33517, -110.59760)

MAGSHEET_RUNS = [(n, r) for n in (16, 32, 64, 128) for r in (1e-3, 1e-4, 1e-5)]
# PyElastica's position Verlet is stable below two bounds: the stretch waves, dt < h / c with
# c = sqrt(E / rho), and the shear-rotation oscillation of a segment, dt < 2 / omega_s with
# omega_s^2 = alpha_c G A / (rho I) (alpha_c = 27/28, G = E/3, I = W T^3 / 12). The runs take
# 0.8 h / c and 1 / omega_s, whichever is smaller.
PEER_ELEMENTS = (20, 30, 50, 70, 100)


def error(v):
    return math.hypot(v[0] - V_REF[0], v[1] - V_REF[1]) / math.hypot(*V_REF)


def magsheet(n, rtol, max_order=None, periods=3, method="bdf"):
    text = open(SCENE).read()
    text = re.sub(r"elements = \d+", f"elements = {n}", text)
    text = re.sub(r"rtol = [0-9.e-]+", f"rtol = {rtol:e}", text)
    text = re.sub(r"periods = \d+", f"periods = {periods}", text)
    if max_order:
        text += f"max_order = {max_order}\n"
    text += f'method = "{method}"\n'
    path = os.path.join(OUT, f"scene_{n}_{rtol:e}_{max_order}_{method}.toml")
    with open(path, "w") as f:
        f.write(text)
    out = subprocess.run([BIN, "run", path, "--json"], capture_output=True, text=True)
    if out.returncode != 0:
        return {"elements": n, "rtol": rtol, "failed": out.stderr.strip()[-300:]}
    d = json.loads(out.stdout)
    v = [c * 1e6 for c in d["swim_velocity_m_s"]]
    return {
        "elements": n,
        "rtol": rtol,
        "max_order": max_order,
        "velocity_um_s": v,
        "steps": d["solver"]["steps"],
        "wall_s": d["solver"]["wall_s"],
    }


def peer(n):
    h = 2.20e-3 / n
    e, rho, w, t = 0.165e6, 2000.0, 0.66e-3, 0.03e-3
    omega_s = math.sqrt(27.0 / 28.0 * e / 3.0 * w * t / (rho * w * t**3 / 12.0))
    dt = min(0.8 * h / math.sqrt(e / rho), 1.0 / omega_s)
    py = os.path.join(HERE, ".venv", "bin", "python")
    out = subprocess.run(
        [py, os.path.join(HERE, "pyelastica_peer.py"), "--elements", str(n), "--dt", f"{dt:e}"],
        capture_output=True,
        text=True,
    )
    if out.returncode != 0:
        return {"elements": n, "failed": out.stderr.strip()[-300:]}
    d = json.loads(out.stdout.strip().splitlines()[-1])
    d["velocity_um_s"] = [c * 1e6 for c in d.pop("velocity_m_s")]
    return d


def append(name, rec):
    with open(os.path.join(OUT, name), "a") as f:
        f.write(json.dumps(rec) + "\n")
    print(json.dumps(rec), flush=True)


def load(name):
    path = os.path.join(OUT, name)
    if not os.path.exists(path):
        return []
    return [json.loads(line) for line in open(path) if line.strip()]


def cheapest_below(runs, target):
    ok = [r for r in runs if "velocity_um_s" in r and error(r["velocity_um_s"]) <= target]
    return min(ok, key=lambda r: r["wall_s"]) if ok else None


def table():
    ms, pe = load("magsheet.jsonl"), load("peer.jsonl")
    print("magsheet (BDF2):")
    print(f"{'elements':>8} {'rtol':>8} {'error':>9} {'steps':>7} {'wall s':>8}")
    for r in ms:
        if "velocity_um_s" in r:
            print(f"{r['elements']:>8} {r['rtol']:>8.0e} {error(r['velocity_um_s']):>9.2e} "
                  f"{r['steps']:>7} {r['wall_s']:>8.3f}")
    print("PyElastica 1.0.0 (position Verlet):")
    print(f"{'elements':>8} {'dt s':>9} {'error':>9} {'steps':>7} {'wall s':>8}")
    for r in pe:
        if "velocity_um_s" in r:
            print(f"{r['elements']:>8} {r['dt']:>9.2e} {error(r['velocity_um_s']):>9.2e} "
                  f"{r['steps']:>7} {r['wall_s']:>8.3f}")
    print("cheapest run at or below each error:")
    for target in (1e-2, 1e-3):
        a, b = cheapest_below(ms, target), cheapest_below(pe, target)
        ratio = f"{b['wall_s'] / a['wall_s']:.1f}x" if a and b else "n/a"
        fmt = lambda r, k: f"{r['elements']} el, {k} {r[k]:.0e}: {r['wall_s']:.3f} s" if r else "none"
        print(f"  {target:.0e}: magsheet {fmt(a, 'rtol')}; PyElastica {fmt(b, 'dt')}; ratio {ratio}")


def main():
    os.makedirs(OUT, exist_ok=True)
    what = sys.argv[1] if len(sys.argv) > 1 else "table"
    if what == "magsheet":
        for n, r in MAGSHEET_RUNS:
            append("magsheet.jsonl", magsheet(n, r))
    elif what == "peer":
        for n in PEER_ELEMENTS:
            append("peer.jsonl", peer(n))
    elif what == "reference":
        for n in (64, 128, 256):
            append("reference.jsonl", magsheet(n, 1e-7, method="radau5"))
    table()


if __name__ == "__main__":
    start = time.time()
    main()
    print(f"({time.time() - start:.0f} s)", file=sys.stderr)
