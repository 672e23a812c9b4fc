"""The cost of the water's inertia: CPU time, steps and cost per step of the massless run
(`[fluid] model = "rft"`, no inertia) and of the unsteady-fluid run (`[fluid] model =
"unsteady"`, `[solver] inertia = true`, `[sheet] density`) under IDA's BDF and Radau IIA, on the Fig. 9 and Table 1 swimmers (32 elements, 20
periods) and the Fig. 12 free frame (32 elements, one period), rtol 1e-6.

Binaries are alternated run by run (old, new, old, new, ... for each case), so that a change of
the machine's load hits both alike; CPU is the child's user + system time. Each row counts the
steps, residual and Jacobian evaluations and LU factorizations (`linear_setups`: IDA's linear
solver setups, Radau's factorized pairs of stage systems; blank from a binary that does not
report them). With `--reference-rtol` each scene is first run once at that tolerance (the last
binary, Radau for the unsteady fluid) and every row gets its swimming speed's relative error
against that run of the same fluid model.

    python bench/unsteady_cost.py [--bin LABEL=PATH ...] [--repeat 2] [--only fig9] [--csv F]
                                  [--reference-rtol 1e-9]
        # default: one binary, MAGSHEET_BIN or target/release/magsheet; appends each run to F
"""
import argparse
import csv
import json
import os
import resource
import subprocess

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DEFAULT_BIN = os.environ.get("MAGSHEET_BIN", os.path.join(ROOT, "target", "release", "magsheet"))

# (label, scene, density, elements, periods)
SCENES = [
    ("fig9", "run_floating_fig9.toml", "1876 kg/m^3", 32, 20),
    ("table1", "run_floating_table1.toml", "1876 kg/m^3", 32, 20),
    ("fig12", "run_underwater_fig12.toml", "2000 kg/m^3", 32, 1),
]
# (label, extra --set values)
RUNS = [
    ("massless", []),
    ("unsteady bdf", ["solver.method=bdf"]),
    ("unsteady radau5", ["solver.method=radau5"]),
]


def sets_for(density, elements, periods, run_label, extra, rtol):
    sets = [f"solver.elements={elements}", f"solver.periods={periods}", f"solver.rtol={rtol}"]
    if run_label == "massless":
        sets += ["fluid.model=rft"]
    else:
        sets += ["fluid.model=unsteady", f"sheet.density={density}", "solver.inertia=true"]
    return sets + extra


def run_summary(binary, scene, sets):
    """One `magsheet run SCENE --json` with the `--set` values: its summary and the child's CPU
    seconds (user + system)."""
    args = [binary, "run", os.path.join(ROOT, "scenes", scene), "--json", "-q"]
    for s in sets:
        args += ["--set", s]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run(args, check=True, capture_output=True, text=True).stdout
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return json.loads(out), cpu


def run_once(binary, scene, sets):
    summary, cpu = run_summary(binary, scene, sets)
    s = summary["solver"]
    return {
        "steps": s["steps"],
        "residual_evals": s["residual_evals"],
        "jacobian_evals": s["jacobian_evals"],
        "linear_setups": s.get("linear_setups", ""),
        "newton_iters": s.get("nonlinear_iters", ""),
        "cpu_s": round(cpu, 3),
        "wall_s": round(s["wall_s"], 3),
        "us_per_step": round(1e6 * cpu / max(s["steps"], 1), 1),
        "speed_body_lengths_s": summary["swim_speed_body_lengths_s"],
        # The loose-tolerance start-up periods before the run (README "Periodic from the first
        # periods"), blank without them; their CPU is inside cpu_s, their steps are not in steps.
        "start_up_periods": (summary.get("start_up") or {}).get("periods", ""),
        "start_up_steps": (summary.get("start_up") or {}).get("steps", ""),
        "start_up_wall_s": round((summary.get("start_up") or {}).get("wall_s", 0.0), 3),
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bin", action="append", default=[], help="LABEL=PATH, repeatable")
    parser.add_argument("--repeat", type=int, default=1)
    parser.add_argument("--rtol", type=float, default=1e-6)
    parser.add_argument("--only", default="", help="run only cases whose label contains this")
    parser.add_argument("--csv", default="", help="append the rows to this CSV file")
    parser.add_argument("--reference-rtol", type=float, default=0.0,
                        help="add each speed's error against a run at this tolerance")
    args = parser.parse_args()
    binaries = [b.split("=", 1) for b in args.bin] or [["this", DEFAULT_BIN]]
    load = os.getloadavg()[0]
    for label, scene, density, elements, periods in SCENES:
        references = {}
        for run_label, extra in RUNS:
            case = f"{label} {run_label}"
            if args.only and args.only not in case:
                continue
            sets = sets_for(density, elements, periods, run_label, extra, args.rtol)
            model = run_label.split()[0]
            if args.reference_rtol > 0.0 and model not in references:
                tight = sets_for(density, elements, periods, run_label, ["solver.method=radau5"]
                                 if model == "unsteady" else [], args.reference_rtol)
                references[model] = run_once(binaries[-1][1], scene, tight)
                print(f"{label} {model} reference at rtol {args.reference_rtol:g}: "
                      f"{references[model]}", flush=True)
            for repeat in range(args.repeat):
                for bin_label, path in binaries:
                    rec = {"case": case, "binary": bin_label, "repeat": repeat,
                           "rtol": args.rtol, "load_1min": round(os.getloadavg()[0], 1)}
                    rec.update(run_once(path, scene, sets))
                    if model in references:
                        want = references[model]["speed_body_lengths_s"]
                        rec["speed_error"] = abs(rec["speed_body_lengths_s"] / want - 1.0)
                    print(", ".join(f"{k} {v}" for k, v in rec.items()), flush=True)
                    if args.csv:
                        append_row(args.csv, rec)
    print(f"load average at the start {load:.1f}")


def append_row(path, rec):
    """Appends one run to the CSV at `path` (with a header if the file is new)."""
    new = not os.path.exists(path)
    with open(path, "a", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rec))
        if new:
            writer.writeheader()
        writer.writerow(rec)


if __name__ == "__main__":
    main()
