#!/usr/bin/env python3
"""Is a held sheet's motion periodic? Runs of one scene, each examined period by period.

    python bench/held_periodicity.py run NAME [--scene S] [--set KEY=VALUE ...] [--dir D]
    python bench/held_periodicity.py show D/NAME.h5 [...]
    python bench/held_periodicity.py diverge A.h5 B.h5

`run` makes one `magsheet run SCENE --json -q -o D/NAME.h5` (default scene
scenes/run_underwater_clamped.toml), records its CPU time (the child's user + system time),
its solver counts and its periodicity verdict in D/NAME.json, then prints what `show` prints.
`show` reads the frames of a result file and prints, from its own measures (not the program's):

- per period p: the shape repeat e_p = max over the period's frames of |r_i(t) - r_i(t - T)|
  (max over nodes i) divided by the sheet's largest node excursion over the last period; the
  mid-node's height at the period's start (a stroboscopic section: a periodic
  motion gives one point, a subharmonic of order m gives m points, chaos a scatter); the
  period-mean force on the frame (x, z) by the trapezoid rule over the frames (it needs many
  frames a period: the force has high harmonics; at 200 a period it matched the program's
  last-period thrust to 1 %, at 20 a period it was off by several uN);
- the mean of those period means from period --mean-from on, with its standard error
  (the periods taken as independent: an estimate of a chaotic motion's long-time mean force);
- the spectrum of the mid-node's height over the last K periods (K = --spectrum-periods):
  the fraction of its variance at the drive's harmonics (frequencies n f), at half-harmonics
  ((n + 1/2) f: a period doubling) and elsewhere (a quasi-periodic or chaotic part), and the
  frequency of its strongest line off the harmonics (resolution f / K).
`diverge` compares two runs of the same sheet (say rtol 1e-6 and 1e-8) frame by frame: per
period, the largest distance between their nodes over the period's frames divided by A's
largest node excursion over its last period. Two runs of a periodic (stable) motion stay
apart by their integration errors; of a chaotic one, the gap grows by a factor a period until
it is the size of the motion.

The samples are `frames_per_period` frames a period (set 20 or more for a spectrum up to the
10th harmonic).

The README's table ("The held Fig. 11 sheet at 9 mT is chaotic") comes from runs such as

    python bench/held_periodicity.py run b9 --set fluid.model=unsteady \
        --set "sheet.density=2000 kg/m^3" --set solver.method=radau5 --set solver.elements=32 \
        --set solver.periods=20 --set solver.frames_per_period=20 --set "field.magnitude=9 mT"

(one field a run; add --set solver.rtol=1e-8 for the second run of `diverge`).
"""
import argparse
import json
import os
import resource
import subprocess
import sys
import time

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BIN = os.environ.get("MAGSHEET_BIN", os.path.join(ROOT, "target", "release", "magsheet"))
SCENE = os.path.join(ROOT, "scenes", "run_underwater_clamped.toml")


def run(args):
    os.makedirs(args.dir, exist_ok=True)
    out = os.path.join(args.dir, args.name + ".h5")
    cmd = [BIN, "run", args.scene, "--json", "-q", "--force", "-o", out]
    for s in args.set or []:
        cmd += ["--set", s]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.monotonic()
    proc = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.monotonic() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    if proc.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({proc.returncode}): {proc.stderr.strip()[-800:]}")
    d = json.loads(proc.stdout)
    rec = {"name": args.name, "sets": args.set or [], "cpu_s": round(cpu, 2),
           "wall_s": round(wall, 1), "thrust_N": d.get("thrust_N"),
           "periodic_from": d.get("periodic_from_period"), "periodicity": d.get("periodicity"),
           "total_cost": d.get("total_cost"), "solver": d.get("solver"),
           "warnings": d.get("warnings")}
    with open(os.path.join(args.dir, args.name + ".json"), "w") as f:
        json.dump(rec, f, indent=1)
    print(json.dumps({k: rec[k] for k in ("name", "sets", "cpu_s", "wall_s", "thrust_N",
                                          "periodic_from", "periodicity")}))
    show_one(out, args.spectrum_periods, args.frequency, args.mean_from)


def spectrum_fractions(signal, samples_per_period, periods):
    """Variance fractions of `signal` (the last `periods` whole periods) at n f, (n + 1/2) f
    and elsewhere; f is bin `periods` of the FFT of those periods' samples."""
    y = np.asarray(signal[-periods * samples_per_period:], dtype=float)
    y = y - y.mean()
    power = np.abs(np.fft.rfft(y)) ** 2
    power[0] = 0.0
    total = power.sum()
    if total == 0.0:
        return 0.0, 0.0, 0.0, 0.0
    bins = np.arange(power.size)
    at_harmonic = bins % periods == 0
    at_half = (bins % periods == periods // 2) if periods % 2 == 0 else np.zeros_like(at_harmonic)
    harmonic, half = power[at_harmonic].sum(), power[at_half].sum()
    other = np.where(at_harmonic, 0.0, power)
    strongest = bins[np.argmax(other)] / periods
    return harmonic / total, half / total, (total - harmonic - half) / total, strongest


def show_one(path, spectrum_periods, frequency, mean_from):
    with h5py.File(path, "r") as f:
        count = int(f.attrs["frame_count"])
        t = f["frames/time"][:count]
        x = f["frames/x"][:count]
        z = f["frames/z"][:count]
        force = np.stack([f["analysis/frame_force_x"][:count],
                          f["analysis/frame_force_z"][:count]], axis=1)
    period = 1.0 / frequency
    spp = int(round(period / np.median(np.diff(t))))
    periods = (count - 1) // spp
    mid = z.shape[1] // 2
    last = slice(count - 1 - spp, count)
    excursion = np.max(np.hypot(x[last] - x[last][0], z[last] - z[last][0]))
    print(f"{path}: {count} frames, {spp} a period, {periods} periods, "
          f"largest excursion over the last period {excursion * 1e6:.1f} um")
    print(" p  shape_repeat  z_mid_at_start(um)  Fx_mean(uN)  Fz_mean(uN)")
    means = []
    for p in range(1, periods + 1):
        a, b = (p - 1) * spp, p * spp
        rep = np.nan
        if p > 1:
            d = np.hypot(x[a + 1:b + 1] - x[a + 1 - spp:b + 1 - spp],
                         z[a + 1:b + 1] - z[a + 1 - spp:b + 1 - spp])
            rep = d.max() / excursion
        mean = np.trapezoid(force[a:b + 1], t[a:b + 1], axis=0) / (t[b] - t[a])
        means.append(mean)
        print(f"{p:2d}  {rep:11.2e}  {z[a, mid] * 1e6:+10.2f}  {mean[0] * 1e6:+10.4f}  "
              f"{mean[1] * 1e6:+10.4f}")
    tail = np.array(means[mean_from - 1:])
    if len(tail) >= 2:
        mu, se = tail.mean(axis=0), tail.std(axis=0, ddof=1) / np.sqrt(len(tail))
        print(f"mean force over periods {mean_from}-{periods}: ({mu[0] * 1e6:+.3f} +- "
              f"{se[0] * 1e6:.3f}, {mu[1] * 1e6:+.3f} +- {se[1] * 1e6:.3f}) uN")
    k = min(spectrum_periods, periods - 1)
    if k >= 2:
        h, half, rest, strongest = spectrum_fractions(z[1:, mid], spp, k)
        print(f"mid-node height over the last {k} periods: variance at n f {h:.4f}, "
              f"at (n + 1/2) f {half:.2e}, elsewhere {rest:.2e}; its strongest line off the "
              f"harmonics at {strongest:.3f} f")


def read_positions(path):
    with h5py.File(path, "r") as f:
        count = int(f.attrs["frame_count"])
        return f["frames/time"][:count], f["frames/x"][:count], f["frames/z"][:count]


def diverge(a_path, b_path, frequency):
    t, xa, za = read_positions(a_path)
    tb, xb, zb = read_positions(b_path)
    count = min(len(t), len(tb))
    if not np.allclose(t[:count], tb[:count], rtol=0, atol=1e-12) or xa.shape[1] != xb.shape[1]:
        sys.exit("the two runs do not share their frame times and node count")
    spp = int(round(1.0 / frequency / np.median(np.diff(t))))
    last = slice(count - 1 - spp, count)
    excursion = np.max(np.hypot(xa[last] - xa[last][0], za[last] - za[last][0]))
    print(f"{a_path} against {b_path}: largest node distance over each period / excursion")
    for p in range(1, (count - 1) // spp + 1):
        a, b = (p - 1) * spp + 1, p * spp + 1
        gap = np.hypot(xa[a:b] - xb[a:b], za[a:b] - zb[a:b]).max() / excursion
        print(f"{p:2d}  {gap:.2e}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    r = sub.add_parser("run")
    r.add_argument("name")
    r.add_argument("--scene", default=SCENE)
    r.add_argument("--set", action="append")
    r.add_argument("--dir", default="/tmp/held_periodicity")
    r.add_argument("--spectrum-periods", type=int, default=8)
    s = sub.add_parser("show")
    s.add_argument("files", nargs="+")
    s.add_argument("--spectrum-periods", type=int, default=8)
    for p in (r, s):
        p.add_argument("--frequency", type=float, default=40.0, help="the field's, Hz")
        p.add_argument("--mean-from", type=int, default=5, help="first period of the mean force")
    v = sub.add_parser("diverge")
    v.add_argument("a")
    v.add_argument("b")
    v.add_argument("--frequency", type=float, default=40.0, help="the field's, Hz")
    args = ap.parse_args()
    if args.cmd == "run":
        run(args)
    elif args.cmd == "diverge":
        diverge(args.a, args.b, args.frequency)
    else:
        for p in args.files:
            show_one(p, args.spectrum_periods, args.frequency, args.mean_from)


if __name__ == "__main__":
    main()
