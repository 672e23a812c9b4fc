"""What inertia changes for the seed's sheets: each shipped scene run massless (Stokes flow,
the scene as shipped), with the body's inertia only (`[solver] inertia = true`, `[sheet]
density`) and with the body's and the water's inertia (`[fluid] model = "unsteady"`), at 1 and
3 cSt; swim speed (or the thrust on a held frame), TWC of the last period, wall time.

    python bench/inertia_table.py run [--elements 32] [--only SUBSTRING] [--models M,..] [--timeout S]
                                                                          # appends bench/out/inertia_table.jsonl
    python bench/inertia_table.py table                                   # Markdown table from it

Needs MAGSHEET_BIN or target/release/magsheet and Python >= 3.11 (tomllib). Each run is one
`magsheet run --json` of a temporary scene written from the shipped one; runs go one after
another. Each row records the integration's wall time (`solver.wall_s`), the CPU of the whole
command (user + system of the child: start-up included), the run's steps and the start-up's, and
the CPU per step (whole-command CPU over all steps, start-up steps included).
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import tomllib

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
OUT = os.path.join(HERE, "out")
BIN = os.environ.get("MAGSHEET_BIN", os.path.join(ROOT, "target", "release", "magsheet"))
sys.path.insert(0, os.path.join(ROOT, "validation"))
import scene_toml  # noqa: E402

# (label, scene, density). The seed gives no density; 1876 kg/m^3 is the project's value for the
# Table 1 elastomer (scenes/run_floating_inertia.toml), 2000 kg/m^3 that of the thinner sheets
# (scenes/run_submerged_inertia.toml).
CASES = [
    ("Table 1 floating, 9 mT 40 Hz", "run_floating_table1.toml", "1876 kg/m^3"),
    ("Fig. 9 floating, 10 mT 40 Hz", "run_floating_fig9.toml", "1876 kg/m^3"),
    ("Fig. 10 submerged, 0.4 mT 40 Hz", "run_submerged_fig10.toml", "2000 kg/m^3"),
    ("Fig. 11 held frame, 9 mT 40 Hz", "run_underwater_clamped.toml", "2000 kg/m^3"),
    ("Fig. 12 free frame, 11.5 mT 40 Hz", "run_underwater_fig12.toml", "2000 kg/m^3"),
]
MODELS = ["massless", "body", "body+water"]
VISCOSITIES = ["1 cSt", "3 cSt"]
# Periods per model: the massless rod is periodic within 2-3 periods; with inertia the start-up
# transient of the rod's own modes; the unsteady fluid's slowest memory pole (f/20) needs about 20.
PERIODS = {"massless": 6, "body": 16, "body+water": 20}


def scene_for(path, density, model, viscosity, elements):
    with open(os.path.join(ROOT, "scenes", path), "rb") as f:
        scene = tomllib.load(f)
    scene["environment"]["viscosity"] = viscosity
    scene["solver"]["elements"] = elements
    scene["solver"]["periods"] = PERIODS[model]
    # The seed scenes are shipped with the unsteady fluid: each model is set here.
    scene["fluid"]["model"] = "rft"
    scene["solver"]["inertia"] = False
    if model != "massless":
        scene["sheet"]["density"] = density
        scene["solver"]["inertia"] = True
    if model == "body+water":
        scene["fluid"]["model"] = "unsteady"
    return scene


def run(args):
    os.makedirs(OUT, exist_ok=True)
    sink = os.path.join(OUT, "inertia_table.jsonl")
    for label, path, density in CASES:
        for viscosity in VISCOSITIES:
            for model in MODELS:
                key = f"{label} | {viscosity} | {model}"
                if args.only and args.only not in key:
                    continue
                if args.models and model not in args.models.split(","):
                    continue
                scene = scene_for(path, density, model, viscosity, args.elements)
                tmp = os.path.join(OUT, "inertia_scene.toml")
                with open(tmp, "w") as f:
                    f.write(scene_toml.dumps(scene))
                rec = {"case": label, "viscosity": viscosity, "model": model,
                       "elements": args.elements, "periods": PERIODS[model]}
                before = resource.getrusage(resource.RUSAGE_CHILDREN)
                try:
                    proc = subprocess.run([BIN, "run", tmp, "--json", "-q"], capture_output=True,
                                          text=True, timeout=args.timeout)
                except subprocess.TimeoutExpired:
                    proc = None
                    rec["failed"] = f"not finished in {args.timeout:.0f} s (stopped by --timeout)"
                if proc is None:
                    pass
                elif proc.returncode != 0:
                    rec["failed"] = proc.stderr.strip()[-400:]
                else:
                    after = resource.getrusage(resource.RUSAGE_CHILDREN)
                    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
                    d = json.loads(proc.stdout)
                    start_steps = (d.get("start_up") or {}).get("steps", 0)
                    all_steps = d["solver"]["steps"] + start_steps
                    rec.update(cpu_s=round(cpu, 3), start_up_steps=start_steps,
                               us_per_step=round(1e6 * cpu / max(all_steps, 1), 1),
                               load_1min=round(os.getloadavg()[0], 1))
                    rec.update(
                        speed_m_s=d["swim_speed_m_s"],
                        velocity_m_s=d["swim_velocity_m_s"],
                        body_lengths_s=d["swim_speed_body_lengths_s"],
                        thrust_N=d["thrust_N"],
                        periodic_from=d["periodic_from_period"],
                        R_nor=d["twc"]["R_nor"], epsilon=d["twc"]["epsilon"],
                        psi=d["twc"]["psi"],
                        steps=d["solver"]["steps"], wall_s=d["solver"]["wall_s"],
                        warnings=d["warnings"])
                print(json.dumps(rec), flush=True)
                with open(sink, "a") as f:
                    f.write(json.dumps(rec) + "\n")


def table(_args):
    rows = {}
    with open(os.path.join(OUT, "inertia_table.jsonl")) as f:
        for line in f:
            r = json.loads(line)
            rows[(r["case"], r["viscosity"], r["model"], r["elements"])] = r   # last run wins
    print("| case | nu | model | speed (body lengths/s) or thrust | R_nor | epsilon | periodic from "
          "| steps (+ start-up) | CPU (s) | us / step | wall (s) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for (case, nu, model, n), r in rows.items():
        if "failed" in r:
            print(f"| {case} | {nu} | {model} | failed: {r['failed'][-80:]} | | | | | | | |")
            continue
        if r["thrust_N"] is not None:
            what = f"thrust ({r['thrust_N'][0] * 1e9:+.2f}, {r['thrust_N'][1] * 1e9:+.2f}) nN"
        else:
            what = f"{r['body_lengths_s']:+.3f} ({r['speed_m_s'] * 1e3:+.3f} mm/s)"
        print(f"| {case} | {nu} | {model} ({n} el.) | {what} | {r['R_nor']:.4f} | "
              f"{r['epsilon']:.3f} | {r['periodic_from']} | {r['steps']} (+ {r.get('start_up_steps', 0)}) | "
              f"{r.get('cpu_s', float('nan')):.2f} | {r.get('us_per_step', float('nan')):.0f} | "
              f"{r['wall_s']:.1f} |")


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--elements", type=int, default=32)
    r.add_argument("--only", default="")
    r.add_argument("--models", default="", help="comma-separated subset of " + ",".join(MODELS))
    r.add_argument("--timeout", type=float, default=None,
                   help="wall seconds per run; a run stopped by it is recorded as not finished")
    sub.add_parser("table")
    args = p.parse_args()
    {"run": run, "table": table}[args.cmd](args)


if __name__ == "__main__":
    main()
