"""The travelling-wave impedance of the seed's sheets from the cross-section reference
(validation/reference_strip_wave.py, scikit-fem) against the rod's law and the 3-D solver.

    python bench/strip_wave_fem.py [--impedance-dir DIR] [--refine 0.35] [--part all|seed|checks]
                                                              # writes bench/strip_wave_fem.csv

For each sheet (Fig. 9, Table 1, the Fig. 11/12 sheet) it runs `magsheet impedance SCENE
--harmonics 4 --json --set fluid.model=unsteady --set sheet.density=.. --set
solver.inertia=true` (or reads DIR/imp_SCENE.json written by that command), takes kW and Re_w of
each harmonic from it, solves the infinitely long strip at the same (kW, Re_w) and writes, per
row, the damping ratio C_d = Re Z / Re Z_strip and the added-mass ratio C_m = Im Z / Im Z_strip
of the FEM, of the rod (rod_impedance / strip_impedance of the command: the C_d table's bilinear
interpolation times the strip; its added mass the fitted kernel's, 0.92-1.0 of the strip's) and
of the 3-D sheet (its middle half). Ratios make the floating sheets' factor 1/2 cancel. Rows
with kind "check" are the k = 0 strip against Sader, kind "refine" the refinement study at the
Fig. 9 drive, kind "plane" the width difference against the plane sheet. Takes about 20 min on
the loaded 2-core machine; `--part seed` and `--part checks --append` share it between two
processes. The three "refine" rows of the Fig. 11/12 fourth harmonic (kW 24, Re_w 1108) in the
stored CSV come from separate `reference_strip_wave.solve` runs at s = 0.25, 0.35, 0.5 (this
script does not write them).
"""
import argparse
import csv
import json
import os
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
BIN = os.environ.get("MAGSHEET_BIN", os.path.join(ROOT, "target", "release", "magsheet"))
sys.path.insert(0, os.path.join(ROOT, "validation"))
from reference_strip_wave import StripWave, richardson, solve  # noqa: E402

SHEETS = (("fig9", "run_floating_fig9", 1876), ("table1", "run_floating_table1", 1876),
          ("fig11_12", "run_underwater_fig12", 2000))
FIG9_DRIVE = (2.88686892492035, 45.396013844372504)  # kW, Re_w of `magsheet impedance` on Fig. 9
FIELDS = ("kind", "sheet", "harmonic", "kW", "Re_w", "refine", "fem_Cd", "fem_Cm", "rod_Cd",
          "rod_Cm", "solver3d_Cd", "solver3d_Cm", "reference_re", "reference_im")


def impedance_json(scene, density, directory):
    if directory:
        with open(os.path.join(directory, f"imp_{scene}.json")) as f:
            return json.load(f)
    out = subprocess.run([BIN, "impedance", os.path.join(ROOT, "scenes", scene + ".toml"),
                          "--harmonics", "4", "--json", "--set", "fluid.model=unsteady",
                          "--set", f"sheet.density={density} kg/m^3",
                          "--set", "solver.inertia=true"], capture_output=True, text=True,
                         check=True)
    return json.loads(out.stdout)


def fem_row(kind, sheet, harmonic, kw, re, refine, extra=None):
    wave = StripWave(kw, re)
    z, zs = solve(wave, refine).impedance, wave.sader_strip()
    row = dict(kind=kind, sheet=sheet, harmonic=harmonic, kW=kw, Re_w=re, refine=refine,
               fem_Cd=z.real / zs.real, fem_Cm=z.imag / zs.imag)
    row.update(extra or {})
    print(row, flush=True)
    return row


def seed_rows(directory, refine):
    rows = []
    for label, scene, density in SHEETS:
        d = impedance_json(scene, density, directory)
        for n in range(4):
            sr, si = d["strip_impedance_re"][n], d["strip_impedance_im"][n]
            extra = dict(rod_Cd=d["rod_impedance_re"][n] / sr, rod_Cm=d["rod_impedance_im"][n] / si,
                         solver3d_Cd=d["damping_ratio"][n], solver3d_Cm=d["added_mass_ratio"][n])
            rows.append(fem_row("seed", label, n + 1, d["kappa"][n], d["reynolds_w"][n], refine,
                                extra))
    return rows


def check_rows(refine, fig9_drive):
    rows = []
    for re in (10.0, 100.0, 1000.0):          # k = 0: Sader's strip (ratios 1)
        rows.append(fem_row("check", "strip_k0", 0, 0.0, re, refine,
                            dict(reference_re=1.0, reference_im=1.0)))
    kw, re = fig9_drive
    fine = [fem_row("refine", "fig9", 1, kw, re, s) for s in (0.25, 0.35, 0.5)]
    (p_re, lim_re, err_re), (p_im, lim_im, err_im) = richardson(
        [r["fem_Cd"] + 1j * r["fem_Cm"] for r in fine], ratio=np.sqrt(2))
    print(f"refinement: C_d order {p_re:.2f} limit {lim_re:.5f} +- {err_re:.1e}; "
          f"C_m order {p_im:.2f} limit {lim_im:.5f} +- {err_im:.1e}", flush=True)
    rows += fine
    rows.append(dict(kind="extrapolated", sheet="fig9", harmonic=1, kW=kw, Re_w=re,
                     fem_Cd=lim_re, fem_Cm=lim_im, reference_re=p_re, reference_im=p_im))
    # two strips, W and 2 W, at the Fig. 11/12 second harmonic: Z(2W) - Z(W) = W Z_plane
    wave = StripWave(12.0, 554.0)
    diff = solve(wave, refine, width=2.0).impedance - solve(wave, refine).impedance
    plane = wave.plane_sheet()
    rows.append(dict(kind="plane", sheet="width_difference", harmonic=0, kW=12.0, Re_w=554.0,
                     refine=refine, fem_Cd=diff.real / plane.real, fem_Cm=diff.imag / plane.imag,
                     reference_re=1.0, reference_im=1.0))
    print(rows[-1], flush=True)
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--impedance-dir", help="read imp_SCENE.json there instead of running magsheet")
    ap.add_argument("--refine", type=float, default=0.35)
    ap.add_argument("--out", default=os.path.join(HERE, "strip_wave_fem.csv"))
    ap.add_argument("--part", choices=("all", "seed", "checks"), default="all",
                    help="seed rows, check rows or both (two processes may share the work)")
    ap.add_argument("--append", action="store_true", help="append to --out, no header")
    args = ap.parse_args()
    rows = seed_rows(args.impedance_dir, args.refine) if args.part != "checks" else []
    if args.part != "seed":
        rows += check_rows(args.refine, FIG9_DRIVE)
    with open(args.out, "a" if args.append else "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS)
        if not args.append:
            w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})


if __name__ == "__main__":
    main()
