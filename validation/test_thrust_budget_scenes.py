"""The thrust budget closes on every shipped dynamics scene with the water's inertia.

Every scene of scenes/ that `magsheet run` integrates (a [sheet] and a [solver] with `periods`;
sweep files, with their [grid], and statics scenes, without periods, are left out) is run with
`--set fluid.model=unsteady` (and a density where the scene has none) at a small size: 16
elements, 2 periods, the default start-up. `thrust_budget_N` must exist and its parts must add
up to its `total` (the held frame's mean thrust from the frame's reactions, or zero for a free
swimmer) within 1 % of the largest part: `closure <= 1e-2`.

Why that tolerance can be asserted on a coarse, unperiodic run: the rod's momentum balance
(internal forces telescope away, src/analysis/thrust_budget.rs) holds at every instant of the
discrete solution, so the closure measures only the trapezoidal mean of the sub-sampled loads
and the solver's residual, not the resolution or periodicity (measured 2.6e-9 to 1.7e-6 on the
14 scenes but the free submerged Fig. 10 sheet, 3.5e-5; 12 s of CPU in all). 1 % is the
requirement on the budget; a load the dynamics applies but the budget leaves out (or counts
twice) moves the closure by that load's share of the largest part.
"""

from __future__ import annotations

import tomllib
from pathlib import Path

import pytest

SCENES = Path(__file__).resolve().parent.parent / "scenes"
# The under-water sheets' density when a scene has none (scenes/run_submerged_inertia.toml).
DENSITY = "2000 kg/m^3"
ELEMENTS = 16
PERIODS = 2
CLOSURE = 1e-2


def dynamics_scenes() -> list[Path]:
    found = []
    for path in sorted(SCENES.glob("*.toml")):
        with open(path, "rb") as f:
            scene = tomllib.load(f)
        if "sheet" in scene and "periods" in scene.get("solver", {}) and "grid" not in scene:
            found.append(path)
    return found


def test_the_shipped_dynamics_scenes_are_found():
    names = {p.name for p in dynamics_scenes()}
    # The seed's sheets and the path-following and mill scenes must all be covered.
    for expected in ("run_floating_fig9.toml", "run_floating_table1.toml",
                     "run_underwater_clamped.toml", "run_underwater_fig12.toml",
                     "track_ut.toml", "mill_figS5.toml"):
        assert expected in names, (expected, sorted(names))
    assert {p.name for p in SCENES.glob("run_*.toml")} <= names


@pytest.mark.parametrize("path", dynamics_scenes(), ids=lambda p: p.stem)
def test_thrust_budget_closes_with_the_unsteady_fluid(run_magsheet, report, path):
    with open(path, "rb") as f:
        scene = tomllib.load(f)
    sets = ["fluid.model=unsteady", f"solver.elements={ELEMENTS}", f"solver.periods={PERIODS}"]
    if "density" not in scene["sheet"]:
        sets.append(f"sheet.density={DENSITY}")
    args = ["run", path, "--json", "-q"]
    for s in sets:
        args += ["--set", s]
    d = run_magsheet(*args, timeout=600.0)
    budget = d["thrust_budget_N"]
    assert budget is not None, f"{path.name}: no thrust budget"
    parts = {k: v for k, v in budget.items()
             if k not in ("total", "sum_of_parts", "closure", "direction")}
    # The unsteady fluid's own parts, not a massless model's single `fluid` load.
    for key in ("oscillatory_normal", "steady_drag"):
        assert key in parts, (path.name, sorted(parts))
    assert "fluid" not in parts, (path.name, sorted(parts))
    # The budget's own closure, and the same from its parts and the frame's thrust (thrust_N,
    # from the reactions) recomputed here: the sum is the parts', the total the held frame's
    # thrust along the budget's direction or zero.
    direction = budget["direction"]
    total = 0.0 if d["thrust_N"] is None else (
        d["thrust_N"][0] * direction[0] + d["thrust_N"][1] * direction[1])
    largest = max(abs(v) for v in parts.values())
    closure = abs(sum(parts.values()) - total) / largest
    report(f"{path.name} thrust budget closure", closure, CLOSURE)
    assert closure <= CLOSURE, (path.name, budget)
    assert budget["closure"] <= CLOSURE, (path.name, budget)
