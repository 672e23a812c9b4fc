"""Plot the towed swimmer's mean force per width against the tow speed: the 2-D Navier-Stokes
points (swimmer_thrust_fig9.csv, with their uncertainty) and the unsteady model's 2-D limit
(the CSV `cargo run --release --example towed_sheet_model -- KINEMATICS.csv --csv MODEL.csv`
writes), with the self-propelled speeds where each crosses zero.

With `--thinned THINNED.csv` (the same example with `--wave-thinned`) the 2-D limit with the
boundary-layer thinning of the normal motion is drawn too.

Usage: python3 plot.py NS.csv MODEL.csv OUT.png [--model-speed M_S --length M --thinned THINNED.csv]
                       [--sheet "Fig. 9 swimmer"] [--parts-title TEXT] [--label-x 0.53]

`--label-x`: where the list of self-propelled speeds starts, as a fraction of the left panel's
width (move it off the dotted line of the 3-D model's speed).
"""
import io
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np


def load(path):
    """A CSV with '#' header lines (genfromtxt would take the first of them for the names)."""
    with open(path) as fh:
        lines = [line for line in fh if not line.startswith("#")]
    return np.genfromtxt(io.StringIO("".join(lines)), delimiter=",", names=True)


def zero(u, f):
    """Linear interpolation of the first sign change of f(u)."""
    for i in range(len(u) - 1):
        if f[i] * f[i + 1] <= 0:
            return u[i] - f[i] * (u[i + 1] - u[i]) / (f[i + 1] - f[i])
    return np.nan


ns, model = load(sys.argv[1]), load(sys.argv[2])
out = sys.argv[3]
length = float(sys.argv[sys.argv.index("--length") + 1]) if "--length" in sys.argv else 1.85e-3
u3d = float(sys.argv[sys.argv.index("--model-speed") + 1]) if "--model-speed" in sys.argv else None
thinned = load(sys.argv[sys.argv.index("--thinned") + 1]) if "--thinned" in sys.argv else None
sheet = sys.argv[sys.argv.index("--sheet") + 1] if "--sheet" in sys.argv else "Fig. 9 swimmer"
parts_title = (sys.argv[sys.argv.index("--parts-title") + 1] if "--parts-title" in sys.argv else
               "pressure thrust agrees at low U; the viscous drag is larger"
               + ("\n(the wave-thinned drag closes it at high U only)" if thinned is not None else ""))
label_x = float(sys.argv[sys.argv.index("--label-x") + 1]) if "--label-x" in sys.argv else 0.53
mm = 1e3
fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.8))
ax.axhline(0, color="0.6", lw=0.8)
# rows whose periodic state is not shown (infinite uncertainty) are drawn open, without a bar,
# and left out of the self-propelled speed
settled = np.isfinite(ns["thrust_uncertainty_N_per_m"]) & np.isfinite(ns["pressure_thrust_uncertainty_N_per_m"])
open_rows = ns[~settled]
ns = ns[settled]
ax.errorbar(ns["U_m_s"] * mm, ns["thrust_N_per_m"] * 1e6, yerr=ns["thrust_uncertainty_N_per_m"] * 1e6,
            fmt="o", color="C0", capsize=4, label="2-D Navier-Stokes (FreeFem++), last period")
if len(open_rows):
    ax.plot(open_rows["U_m_s"] * mm, open_rows["thrust_N_per_m"] * 1e6, "o", mfc="none", color="C0",
            label="Navier-Stokes, not settled (period " + ", ".join(str(int(p)) for p in open_rows["period"]) + ")")
ax.plot(model["U_m_s"] * mm, model["total_N_per_m"] * 1e6, "-", color="C1",
        label="unsteady model, 2-D limit (no reactive load)")
with_te = model["total_N_per_m"] + model["reactive_trailing_edge_at_width"]
ax.plot(model["U_m_s"] * mm, with_te * 1e6, "--", color="C1", alpha=0.6,
        label="2-D limit + Lighthill's trailing-edge term at W")
u_ns = zero(ns["U_m_s"], ns["thrust_N_per_m"])
u_mod = zero(model["U_m_s"], model["total_N_per_m"])
marks = [(u_ns, "C0", "Navier-Stokes"), (u_mod, "C1", "2-D limit")]
if thinned is not None:
    ax.plot(thinned["U_m_s"] * mm, thinned["total_N_per_m"] * 1e6, "-.", color="C3",
            label="2-D limit, wave-thinned drag")
    marks.append((zero(thinned["U_m_s"], thinned["total_N_per_m"]), "C3", "2-D limit, wave-thinned"))
# the self-propelled speeds: markers on the zero line, their values listed in the free upper right
ax.text(label_x, 0.95, "U* (markers: zero mean force)", transform=ax.transAxes, fontsize=8.5, va="top")
for i, (u, c, name) in enumerate(marks):
    if np.isfinite(u):
        ax.plot(u * mm, 0, "v", color=c, ms=9)
    text = f"{name}: {u * mm:.2f} mm/s" if np.isfinite(u) else f"{name}: no zero in range"
    ax.text(label_x, 0.89 - 0.06 * i, text, transform=ax.transAxes, color=c, fontsize=8.5, va="top")
if u3d:
    ax.axvline(u3d * mm, color="0.4", ls=":", lw=1)
    ax.text(label_x, 0.89 - 0.06 * len(marks), f"3-D model run (dotted): {u3d * mm:.2f} mm/s",
            transform=ax.transAxes, fontsize=8.5, va="top", color="0.3")
ax.set_xlabel("tow speed U (mm/s)")
ax.set_ylabel("mean force along the swimming direction (uN per m width)\nthrust positive")
ax.set_title(f"{sheet}'s kinematics, towed in 2-D (L = {length * mm:.2f} mm, 40 Hz, 1 cSt)", fontsize=10)
secax = ax.secondary_xaxis("top", functions=(lambda x: x / (length * mm), lambda x: x * length * mm))
secax.set_xlabel("body lengths per second")
ax.legend(fontsize=8, loc="lower left")
# the parts: the normal (pressure) load's thrust and the viscous (tangential) drag
normal = model["normal_damping"] + model["normal_added_mass"] + model["normal_steady"]
drag = model["tangential_oscillatory"] + model["steady_drag"]
bx.axhline(0, color="0.6", lw=0.8)
bx.errorbar(ns["U_m_s"] * mm, ns["pressure_thrust_N_per_m"] * 1e6,
            yerr=ns["pressure_thrust_uncertainty_N_per_m"] * 1e6, fmt="o", color="C0", capsize=4,
            label="NS: pressure")
bx.plot(ns["U_m_s"] * mm, ns["viscous_thrust_N_per_m"] * 1e6, "s", color="C2", label="NS: viscous")
bx.plot(ns["U_m_s"] * mm, -ns["straight_drag_N_per_m"] * 1e6, "x", color="0.4", ms=8,
        label="NS: the straight body's steady drag")
bx.plot(model["U_m_s"] * mm, normal * 1e6, "-", color="C0", label="2-D limit: normal load")
bx.plot(model["U_m_s"] * mm, drag * 1e6, "-", color="C2", label="2-D limit: tangential (boundary-layer drag)")
if thinned is not None:
    bx.plot(thinned["U_m_s"] * mm, (thinned["tangential_oscillatory"] + thinned["steady_drag"]) * 1e6, "-.",
            color="C3", label="2-D limit: tangential, wave-thinned drag")
bx.set_xlabel("tow speed U (mm/s)")
bx.set_ylabel("its parts (uN per m width)")
bx.set_title(parts_title, fontsize=10)
bx.legend(fontsize=8, loc="lower left")
fig.tight_layout()
fig.savefig(out, dpi=130)
print(f"U* NS {u_ns:.4e} m/s, 2-D limit {u_mod:.4e} m/s")
