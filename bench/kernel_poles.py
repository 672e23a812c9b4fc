"""What the unsteady fluid's runs see of the memory kernel's pole grid and band: swim speed,
period-mean rotation rate, steps, CPU and CPU per step of the Fig. 9, Table 1, Fig. 12 and
Fig. 10 scenes (32 elements, rtol 1e-6) per `[fluid] poles_per_decade` and, for Fig. 10, per
band low end (`[fluid] band`), under IDA's BDF and Radau IIA (`solver.method=radau5`).
The poles each kernel keeps (the memory states per node and direction) are printed by
`cargo run --release --example kernel_poles -- SCENE` (the fits are the runs' own).

One run at a time; CPU is the child's user + system time. Each run is appended to the CSV
(`--csv`): bench/kernel_poles.csv holds the README's pole table (load average 7-9),
bench/kernel_poles_fig10_band.csv its Fig. 10 band table (rotation to 5 digits, no CPU).

    python bench/kernel_poles.py [--only fig9] [--poles 2,3,4,6,12] [--methods bdf,radau5]
                                 [--lows 5,10,20,40] [--set KEY=VALUE ...] [--csv F]
        # the README's band table: --only fig10 --poles 3 --methods bdf --lows 5,10,20,40
        #   [--set solver.periods=60] [--set fluid.finite_width=false]
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from unsteady_cost import append_row, run_summary  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DEFAULT_BIN = os.environ.get("MAGSHEET_BIN", os.path.join(ROOT, "target", "release", "magsheet"))

# (label, scene, extra --set values): the scenes as shipped but at 32 elements.
SCENES = [
    ("fig9", "run_floating_fig9.toml", []),
    ("table1", "run_floating_table1.toml", []),
    ("fig12", "run_underwater_fig12.toml", []),
    ("fig10", "run_submerged_fig10.toml",
     ["fluid.model=unsteady", "sheet.density=2000 kg/m^3", "solver.inertia=true",
      "solver.periods=30"]),
]


def run_once(binary, scene, sets):
    summary, cpu = run_summary(binary, scene, sets)
    s = summary["solver"]
    return {
        "steps": s["steps"],
        "cpu_s": round(cpu, 3),
        "us_per_step": round(1e6 * cpu / max(s["steps"], 1), 1),
        "speed_mm_s": 1e3 * summary["swim_speed_m_s"],
        "rotation_rate_rad_s": summary["rotation_rate_rad_s"],
        "periodic_from": summary["periodic_from_period"],
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bin", default=DEFAULT_BIN)
    parser.add_argument("--only", default="", help="run only scenes whose label contains this")
    parser.add_argument("--poles", default="2,3,4,6,12")
    parser.add_argument("--methods", default="bdf,radau5")
    parser.add_argument("--lows", default="", help="Fig. 10 only: band low ends, Hz")
    parser.add_argument("--set", action="append", default=[], dest="extra",
                        help="one more --set value for every run (e.g. solver.periods=60)")
    parser.add_argument("--csv", default="")
    args = parser.parse_args()
    for label, scene, extra in SCENES:
        if args.only and args.only not in label:
            continue
        lows = [None] + [float(x) for x in args.lows.split(",") if x]
        for low in lows:
            for method in args.methods.split(","):
                for poles in [int(p) for p in args.poles.split(",")]:
                    sets = extra + args.extra + ["solver.elements=32", f"solver.method={method}",
                                    f"fluid.poles_per_decade={poles}"]
                    if low is not None:  # the high end kept at 40 f of the 40 Hz drive
                        sets.append(f"fluid.band=[{low}, 1600]")
                    rec = {"scene": label, "method": method, "poles_per_decade": poles,
                           "band_low_hz": low or "", "load_1min": round(os.getloadavg()[0], 1)}
                    rec.update(run_once(args.bin, scene, sets))
                    print(", ".join(f"{k} {v}" for k, v in rec.items()), flush=True)
                    if args.csv:
                        append_row(args.csv, rec)


if __name__ == "__main__":
    main()
