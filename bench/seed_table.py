"""The seed's sheets with the default unsteady model and each of its variants: swim speed (or a
held frame's thrust), the thrust budget, the regime numbers and the cost, and the README's tables
from them.

    python bench/seed_table.py run [--elements 32] [--periods 20] [--viscosity "1 cSt"]
                                   [--only SUBSTRING] [--variants V,..] [--timeout S] [--jobs 1]
                                                      # appends bench/seed_table.jsonl
    python bench/seed_table.py table [--elements 32]  # Markdown tables and sentences from it

Each run is one `magsheet run SCENE --json -q` of a shipped scene with a `--set` list: the
sheet's own (the unsteady model and a density for the scenes shipped massless), the variant's,
and the common settings (elements, periods, rtol 1e-6, 1 cSt). A new variant is one line in
VARIANTS. CPU is the run's user + system time (os.wait4), which a loaded machine does not
inflate as it does the wall time. Needs MAGSHEET_BIN or target/release/magsheet, Python >= 3.11.
"""
import argparse
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
import tomllib
from concurrent.futures import ThreadPoolExecutor

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SINK = os.path.join(HERE, "seed_table.jsonl")
BIN = os.environ.get("MAGSHEET_BIN", os.path.join(ROOT, "target", "release", "magsheet"))

# The shipped scenes of the seed's sheets run with the water's inertia: (label, scene, --set).
# The seed gives no density; 1876 kg/m^3 is the project's value for the Table 1 elastomer (as
# shipped in the floating scenes), 2000 kg/m^3 that of the thinner under-water sheets
# (scenes/run_submerged_inertia.toml, bench/inertia_table.py).
UNDER_WATER = ["fluid.model=unsteady", "sheet.density=2000 kg/m^3"]
SHEETS = [
    ("Fig. 9 swimmer, on water (1876 kg/m^3)", "run_floating_fig9.toml", []),
    ("Table 1 sheet, on water (1876 kg/m^3)", "run_floating_table1.toml", []),
    ("Fig. 11 held frame, submerged (2000 kg/m^3)", "run_underwater_clamped.toml", UNDER_WATER),
    ("Fig. 12 free frame, submerged (2000 kg/m^3)", "run_underwater_fig12.toml", UNDER_WATER),
]
# The default unsteady model and one change each: (label, --set).
VARIANTS = [
    ("default", []),
    ("suction off", ["fluid.leading_edge_suction=false"]),
    ("Stokes steady drag", ["fluid.steady_drag=stokes"]),
    ("wave-thinned drag", ["fluid.steady_drag=wave-thinned"]),
    ("strip law", ["fluid.finite_width=false"]),
    ("massless RFT", ["fluid.model=rft", "solver.inertia=false"]),
]
DEFAULT_VISCOSITY = "1 cSt"
RTOL = 1e-6
# Budget parts in the order of the README's table: (key, column head).
PARTS = [
    ("reactive_trailing_edge", "TE"),
    ("reactive_leading_edge", "LE"),
    ("leading_edge_suction", "suction"),
    ("reactive_interior", "interior"),
    ("oscillatory_normal", "normal"),
    ("oscillatory_tangential", "tang. osc."),
    ("steady_drag", "steady drag"),
    ("interface", "interface"),
    ("body_inertia", "body inertia"),
    ("frame_drag", "frame drag"),
    ("fluid", "fluid (RFT)"),
]
UNITS = {"mm": 1e-3, "um": 1e-6, "m": 1.0, "Hz": 1.0, "cSt": 1e-6, "m^2/s": 1.0}


def si(value: str) -> float:
    number, unit = value.split()
    return float(number) * UNITS[unit]


def regime(scene_path: str, viscosity: str, speed: float | None) -> dict:
    """Re_w = omega W^2 / (4 nu), kW = 2 pi W / L (one magnetization wavelength on the sheet) and
    U L / nu of the swim speed (None for a held frame)."""
    with open(scene_path, "rb") as f:
        scene = tomllib.load(f)
    length, width = si(scene["sheet"]["length"]), si(scene["sheet"]["width"])
    omega = 2 * math.pi * si(scene["field"]["frequency"])
    nu = si(viscosity)
    return {"Re_w": omega * width**2 / (4 * nu), "kW": 2 * math.pi * width / length,
            "UL_nu": None if speed is None else abs(speed) * length / nu}


def measured(cmd, timeout):
    """Runs `cmd`: (exit code or None when stopped by `timeout`, stdout, stderr, CPU s, wall s)."""
    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        start = time.monotonic()
        proc = subprocess.Popen(cmd, stdout=out, stderr=err, text=True)
        code = None
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                code = os.waitstatus_to_exitcode(status)
                break
            if timeout and time.monotonic() - start > timeout:
                os.kill(proc.pid, signal.SIGKILL)
                pid, status, usage = os.wait4(proc.pid, 0)
                break
            time.sleep(0.5)
        proc.returncode = code if code is not None else -signal.SIGKILL
        wall = time.monotonic() - start
        out.seek(0)
        err.seek(0)
        return code, out.read(), err.read(), usage.ru_utime + usage.ru_stime, wall


def run_one(args, label, scene, sheet_sets, variant, variant_sets, elements):
    path = os.path.join(ROOT, "scenes", scene)
    sets = sheet_sets + variant_sets + [
        f"solver.elements={elements}", f"solver.periods={args.periods}",
        f"solver.rtol={RTOL}", f"environment.viscosity={args.viscosity}"]
    cmd = [BIN, "run", path, "--json", "-q"]
    for s in sets:
        cmd += ["--set", s]
    rec = {"sheet": label, "scene": scene, "variant": variant, "sets": sets,
           "elements": elements, "periods": args.periods, "viscosity": args.viscosity}
    code, stdout, stderr, rec["cpu_s"], rec["wall_s"] = measured(cmd, args.timeout)
    if code is None:
        rec["failed"] = f"not finished in {args.timeout:.0f} s (stopped by --timeout)"
        return rec
    if code != 0:
        rec["failed"] = stderr.strip()[-600:]
        return rec
    d = json.loads(stdout)
    held = d["thrust_N"] is not None
    speed = None if held else d["swim_speed_m_s"]
    rec.update(
        speed_m_s=speed,
        body_lengths_s=None if held else d["swim_speed_body_lengths_s"],
        thrust_N=d["thrust_N"],
        budget_N=d["thrust_budget_N"],
        periodic_from=d["periodic_from_period"],
        periodicity=d["periodicity"],
        steps=d["total_cost"]["steps"],
        warnings=d["warnings"],
        **regime(path, args.viscosity, speed))
    return rec


def jobs(args):
    wanted = args.variants.split(",") if args.variants else None
    for label, scene, sheet_sets in SHEETS:
        for variant, variant_sets in VARIANTS:
            if wanted and variant not in wanted:
                continue
            if args.only and args.only not in f"{label} | {variant}":
                continue
            yield label, scene, sheet_sets, variant, variant_sets, args.elements


def run(args):
    def one(job):
        rec = run_one(args, *job)
        print(json.dumps(rec), flush=True)
        with open(SINK, "a") as f:
            f.write(json.dumps(rec) + "\n")

    with ThreadPoolExecutor(max_workers=args.jobs) as pool:
        list(pool.map(one, list(jobs(args))))


def latest():
    """The last record of each (sheet, variant, elements, viscosity)."""
    rows = {}
    with open(SINK) as f:
        for line in f:
            r = json.loads(line)
            r.setdefault("viscosity", DEFAULT_VISCOSITY)
            rows[(r["sheet"], r["variant"], r["elements"], r["viscosity"])] = r
    return rows


def short(label: str) -> str:
    return label.split(",")[0]


def result(r, with_mm_s=False) -> str:
    """A run's result: speed along the mean axis in body lengths/s (and mm/s; negative: towards
    s = 0, against the wave), or the held frame's mean thrust (x, z) in nN."""
    if r is None:
        return ""
    if "failed" in r:
        return "failed"
    unsettled = "" if r["periodic_from"] is not None else ", not periodic"
    if r["thrust_N"] is not None:
        t = r["thrust_N"]
        return f"({t[0] * 1e9:+.0f}, {t[1] * 1e9:+.0f}) nN{unsettled}"
    if with_mm_s:
        return f"{r['body_lengths_s']:+.2f} ({r['speed_m_s'] * 1e3:+.2f} mm/s{unsettled})"
    return f"{r['body_lengths_s']:+.2f}" + (" (not periodic)" if unsettled else "")


def speed_table(rows):
    """Speed (or thrust) of each sheet with each variant, with the default run's regime numbers."""
    names = [v for v, _ in VARIANTS]
    print(f"| sheet (density) | {' | '.join(names)} | U L / nu | Re_w | kW |")
    print("|---|" + "---|" * (len(names) + 3))
    for label, _, _ in SHEETS:
        cells = [result(rows.get((label, v)), with_mm_s=v == "default") for v in names]
        d = rows.get((label, "default"), {})
        ul = f"{d['UL_nu']:.0f}" if d.get("UL_nu") is not None else "held"
        re_w = f"{d['Re_w']:.0f}" if "Re_w" in d else ""
        kw = f"{d['kW']:.1f}" if "kW" in d else ""
        print(f"| {label} | {' | '.join(cells)} | {ul} | {re_w} | {kw} |")


def budget_table(rows):
    """The budget's parts of every run (a column only for a part of 0.5 nN or more somewhere)."""
    used = [(k, h) for k, h in PARTS
            if any(r.get("budget_N") and "fluid" not in r["budget_N"]
                   and abs(r["budget_N"].get(k, 0.0)) >= 0.5e-9 for r in rows.values())]
    print(f"| sheet | variant | {' | '.join(h for _, h in used)} | total | closure |")
    print("|---|---|" + "---|" * (len(used) + 2))
    for label, _, _ in SHEETS:
        for variant, _ in VARIANTS:
            r = rows.get((label, variant))
            # A massless run's budget is its whole fluid load against the interface's: no rows.
            if r is None or not r.get("budget_N") or "fluid" in r["budget_N"]:
                continue
            b = r["budget_N"]
            cells = [f"{b[k] * 1e9:+.1f}" if k in b else "" for k, _ in used]
            print(f"| {short(label)} | {variant} | {' | '.join(cells)} | "
                  f"{b['total'] * 1e9:+.1f} | {b['closure']:.1e} |")


def attribution(rows):
    """Which loads push each sheet forward, in nN and % of the forward loads' sum."""
    heads = dict(PARTS) | {"leading_edge_net": "LE + suction"}
    for label, _, _ in SHEETS:
        r = rows.get((label, "default"))
        if r is None or not r.get("budget_N"):
            continue
        b = r["budget_N"]
        # The leading edge's end term and its suction as one load: with the suction on (the
        # default) they cancel exactly, so neither pushes the sheet.
        edge = b.get("reactive_leading_edge", 0.0) + b.get("leading_edge_suction", 0.0)
        parts = [(k, b[k]) for k, _ in PARTS
                 if k in b and k not in ("reactive_leading_edge", "leading_edge_suction")]
        parts.append(("leading_edge_net", edge))
        push = sum(v for _, v in parts if v > 0)

        def listed(sign):
            kept = sorted((kv for kv in parts if sign * kv[1] >= 0.005 * push),
                          key=lambda kv: -abs(kv[1]))
            return ", ".join(f"{heads[k]} {v * 1e9:+.1f} nN ({100 * abs(v) / push:.0f} %)"
                             for k, v in kept)

        print(f"- {short(label)}: forward {push * 1e9:.1f} nN from {listed(1)}; "
              f"against: {listed(-1)}; total {b['total'] * 1e9:+.1f} nN, "
              f"closure {b['closure']:.1e}")


def cost_table(rows):
    print("| sheet | variant | elements | nu | periodic from | steps | CPU (s) | wall (s) |")
    print("|---|---|---|---|---|---|---|---|")
    for (label, variant, n, nu), r in rows.items():
        head = f"| {short(label)} | {variant} | {n} | {nu} |"
        if "failed" in r:
            print(f"{head} failed: {r['failed'][-80:]} | | {r['cpu_s']:.0f} | {r['wall_s']:.0f} |")
            continue
        print(f"{head} {r['periodic_from']} | {r['steps']} | {r['cpu_s']:.1f} | {r['wall_s']:.1f} |")


def table(args):
    every = latest()
    rows = {(s, v): r for (s, v, n, nu), r in every.items()
            if n == args.elements and nu == args.viscosity}
    print(f"Speed, body lengths/s (mm/s), or a held frame's thrust; {args.elements} elements, "
          f"{args.viscosity}:\n")
    speed_table(rows)
    print("\nThe thrust budget, nN (forward positive):\n")
    budget_table(rows)
    print("\nWhat pushes each sheet (default model):\n")
    attribution(rows)
    print("\nThe default model at other element counts and viscosities:\n")
    for (label, variant, n, nu), r in every.items():
        if variant == "default" and (n, nu) != (args.elements, args.viscosity):
            print(f"- {short(label)}, {n} elements, {nu}: {result(r, with_mm_s=True)}, "
                  f"U L / nu {r.get('UL_nu') or 0:.0f}, periodic from {r.get('periodic_from')}")
    print("\nCost:\n")
    cost_table(every)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = p.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("--elements", type=int, default=32)
    r.add_argument("--periods", type=int, default=20)
    r.add_argument("--viscosity", default=DEFAULT_VISCOSITY)
    r.add_argument("--only", default="", help="substring of 'sheet | variant'")
    r.add_argument("--variants", default="",
                   help="comma-separated subset of " + ",".join(v for v, _ in VARIANTS))
    r.add_argument("--timeout", type=float, default=None,
                   help="wall seconds per run; a run stopped by it is recorded as not finished")
    r.add_argument("--jobs", type=int, default=1, help="runs at once")
    t = sub.add_parser("table")
    t.add_argument("--elements", type=int, default=32)
    t.add_argument("--viscosity", default=DEFAULT_VISCOSITY)
    args = p.parse_args()
    {"run": run, "table": table}[args.cmd](args)


if __name__ == "__main__":
    sys.exit(main())
