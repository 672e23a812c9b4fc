"""One headline test per shipped scene in scenes/ (as scikit-fem checks each of its examples).

Each test loads the scene file as shipped, runs the command the README uses for it through the
release binary (``$MAGSHEET_BIN``, see conftest.py) and checks two things:

1. **The README states what the scene gives.** The README section "The shipped scenes' headline
   numbers" has one row per scene; its "headline" cell holds ``name = value unit`` pairs
   separated by ``;``. The test reads those numbers from README.md and asserts the simulation
   reproduces each to half a unit of its last printed digit (the simulations are deterministic,
   so the README's value is the result rounded: a scene that stops parsing, or whose result
   drifts, or a README edited without rerunning, fails).
2. **The number is right**, against the best independent reference there is, named and
   tolerance-justified per scene below: the seed's Table 1 / Sec. 3.1.4 values, scikit-fem's
   frequency-domain cantilever (validation/reference_sader.py), an exact scaling law of Stokes
   flow, or a finer run made here (Richardson extrapolation from 64 and 128 elements; the
   work-precision table of the README gives the 64-element errors, 3e-4 to 6e-4 in the speed).
   Where only the README's own value exists, the test says which validation test backs it.

Budget: the whole file runs in about 5 minutes (4.6 measured) on the loaded 2-core machine (the longest,
``run_floating_inertia``, about 85 s as shipped: its headline is that it does not settle within
its 6 periods, which a shorter run cannot show). The overrides: on the scenes shipped with the unsteady
fluid a second, massless run (``MASSLESS``: ``--set fluid.model=rft --set solver.periods=6``;
``run_underwater_fig12``'s at 16 elements and 3 periods, the resolution its README number was
made at) whose numbers the Stokes-flow references check; their unsteady run is checked against
the same scene run from rest for 40 periods. Every scene in scenes/ must have a test here (``test_every_shipped_scene_has_a_headline``).
"""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

from reference_sader import Blade, Cantilever, CantileverFE

REPO = Path(__file__).resolve().parent.parent
SCENES = REPO / "scenes"
README = REPO / "README.md"
SECTION = "### The shipped scenes' headline numbers"

UNITS = {"": 1.0, "mm/s": 1e-3, "um/s": 1e-6, "um": 1e-6, "N": 1.0, "nN": 1e-9,
         "rad/s": 1.0, "rad": 1.0, "s": 1.0, "mm": 1e-3}
PAIR = re.compile(r"^\s*(?P<name>[^=]+?)\s*=\s*(?P<num>[-+]?\d+(?:\.(?P<frac>\d+))?"
                  r"(?:e(?P<exp>[-+]?\d+))?)\s*(?P<unit>[A-Za-z/]*)\s*$")


def readme_rows() -> dict[str, str]:
    """scene file name -> headline cell of the README's table."""
    text = README.read_text()
    assert SECTION in text, f"README.md has no section {SECTION!r}"
    body = text.split(SECTION, 1)[1].split("\n#", 1)[0]
    rows = {}
    for line in body.splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) >= 4 and cells[0].startswith("`") and cells[0].endswith(".toml`"):
            rows[cells[0].strip("`")] = cells[2]
    return rows


def readme_headline(scene: str) -> dict[str, tuple[float, float]]:
    """The README's headline numbers of a scene: name -> (SI value, half a unit of the last
    printed digit in SI)."""
    rows = readme_rows()
    assert scene in rows, f"README table has no row for {scene}"
    out = {}
    for pair in rows[scene].split(";"):
        m = PAIR.match(pair)
        assert m, f"{scene}: cannot read {pair!r} as `name = value unit`"
        unit = m["unit"]
        assert unit in UNITS, f"{scene}: unknown unit {unit!r}"
        digits = len(m["frac"] or "")
        exp = int(m["exp"] or 0)
        half_unit = 0.5 * 10.0 ** (exp - digits) * UNITS[unit]
        out[m["name"]] = (float(m["num"]) * UNITS[unit], half_unit)
    return out


def check_readme(scene: str, simulated: dict[str, float], report) -> None:
    """Every README number of the scene is the simulated one to its printed digits, and the test
    computed every number the README names."""
    stated = readme_headline(scene)
    assert set(stated) == set(simulated), (scene, sorted(stated), sorted(simulated))
    for name, (value, half_unit) in stated.items():
        err = abs(simulated[name] - value)
        report(f"{scene} {name}: |simulated - README| (SI)", err, half_unit)
        assert err <= half_unit * (1 + 1e-9), \
            f"{scene}: {name} simulated {simulated[name]:.6g}, README {value:.6g}"


def rel(a: float, b: float) -> float:
    return abs(a / b - 1.0)


def scene(name: str) -> Path:
    path = SCENES / name
    assert path.is_file(), path
    return path


def statics(run_magsheet, name, *sets):
    args = ["statics", scene(name), "--json"]
    for s in sets:
        args += ["--set", s]
    return run_magsheet(*args)


def run(run_magsheet, name, *sets):
    args = ["run", scene(name), "--json"]
    for s in sets:
        args += ["--set", s]
    return run_magsheet(*args, timeout=1200.0)


def richardson(run_magsheet, name, coarse: float, *sets,
               key=lambda d: d["swim_speed_m_s"]) -> float:
    """Second-order Richardson extrapolation of a 64-element quantity with the 128-element run
    of the same scene (observed orders 2.05 to 2.10 in h, README "Work precision")."""
    fine = key(run(run_magsheet, name, *sets, "solver.elements=128"))
    return fine + (fine - coarse) / 3.0


# The massless model of a scene shipped with the unsteady fluid: RFT, no inertia, over the 6
# periods its massless numbers were made with (it repeats from period 3).
MASSLESS = ("fluid.model=rft", "solver.periods=6")


def against_run_from_rest(run_magsheet, report, name: str, u: float, tolerance: float) -> None:
    """The shipped unsteady run (warm start, the scene's periods) against the same scene run from rest
    for 40 periods: the periodic state must not depend on how the run starts, and what is left
    of the warm run's transient must be below `tolerance`."""
    ref = run(run_magsheet, name, "solver.warm_start=false",
              "solver.periods=40")["swim_speed_m_s"]
    report(f"{name} U (unsteady) vs 40 periods from rest (rel)", rel(u, ref), tolerance)
    assert rel(u, ref) < tolerance


# ---------------------------------------------------------------------------------------------
# statics


def test_floating_table1(run_magsheet, report):
    t = statics(run_magsheet, "floating_table1.toml")["twc"]
    check_readme("floating_table1.toml", {"R_nor": t["R_nor"], "epsilon": t["epsilon"],
                                          "psi": t["psi"]}, report)
    # Seed Table 1, "onwater swimmer, water surface, sim.": 0.047, 0.932; tolerances those of
    # tests/validation/statics_seed.rs (10 % on R_nor, 0.05 on epsilon). The seed's psi (0.093) is not
    # asserted: its shapes are not given, and ours (0.146) differs by the phase-step spread.
    report("floating_table1 R_nor vs seed Table 1 (rel)", rel(t["R_nor"], 0.047), 0.1)
    report("floating_table1 epsilon vs seed Table 1", abs(t["epsilon"] - 0.932), 0.05)
    assert rel(t["R_nor"], 0.047) < 0.1 and abs(t["epsilon"] - 0.932) < 0.05


def test_fig7(run_magsheet, report):
    out = statics(run_magsheet, "fig7.toml")
    p2p = [f["peak_to_peak_m"] for f in out["frames"]]
    assert len(p2p) == 8
    mean = float(np.mean(p2p))
    check_readme("fig7.toml", {"mean peak-to-peak": mean}, report)
    # Seed 3.1.4 (Fig. 7, 10 mT, 8 directions): the peak-to-peak deformation "is around 500 um";
    # asked within 20 % as tests/validation/statics_seed.rs does (the seed gives one significant digit).
    report("fig7 mean peak-to-peak vs seed 500 um (rel)", rel(mean, 500e-6), 0.2)
    assert rel(mean, 500e-6) < 0.2


def test_submerged_fig10(run_magsheet, report):
    held = statics(run_magsheet, "submerged_fig10.toml")["twc"]
    tangent = statics(run_magsheet, "submerged_fig10.toml",
                      "boundary.orientation=start-tangent")["twc"]
    check_readme("submerged_fig10.toml", {
        "R_nor": held["R_nor"], "epsilon": held["epsilon"], "psi": held["psi"],
        "R_nor (start-tangent)": tangent["R_nor"], "epsilon (start-tangent)": tangent["epsilon"],
        "psi (start-tangent)": tangent["psi"]}, report)
    # The held shapes themselves are checked against scikit-fem's free submerged beam to 1e-6
    # (test_statics_vs_skfem.py). The seed's row ("onwater swimmer, under water, sim.": 0.087,
    # 0.744, 1.035) is its Algorithm 1 read literally, our start-tangent reading; tolerances
    # those of tests/validation/statics_table1_readings.rs (20 % R_nor, 0.1 epsilon, 0.1 psi: the seed gives
    # neither its resolution nor its tolerance).
    report("submerged_fig10 start-tangent R_nor vs seed (rel)", rel(tangent["R_nor"], 0.087), 0.2)
    report("submerged_fig10 start-tangent epsilon vs seed", abs(tangent["epsilon"] - 0.744), 0.1)
    report("submerged_fig10 start-tangent psi vs seed", abs(tangent["psi"] - 1.035), 0.1)
    assert rel(tangent["R_nor"], 0.087) < 0.2
    assert abs(tangent["epsilon"] - 0.744) < 0.1 and abs(tangent["psi"] - 1.035) < 0.1


def test_underwater_fig11(run_magsheet, report):
    t = statics(run_magsheet, "underwater_fig11.toml")["twc"]
    check_readme("underwater_fig11.toml", {"R_e": t["R_e_m"], "R_nor": t["R_nor"],
                                           "epsilon": t["epsilon"]}, report)
    # The seed draws this pinned-pinned sheet in Fig. 11 (c-l) without numbers; the reference is
    # the same scene at twice the elements (200; measured 100 -> 200: 3e-5 in R_e). Second order
    # in h, so the 100-element error is a third of that difference; asked within 1e-3.
    fine = statics(run_magsheet, "underwater_fig11.toml", "solver.elements=200")["twc"]
    for k in ("R_e_m", "R_nor", "epsilon"):
        report(f"underwater_fig11 {k} vs 200 elements (rel)", rel(t[k], fine[k]), 1e-3)
        assert rel(t[k], fine[k]) < 1e-3


def test_underwater_fig11_clamped(run_magsheet, report):
    t = statics(run_magsheet, "underwater_fig11_clamped.toml")["twc"]
    check_readme("underwater_fig11_clamped.toml", {"R_e": t["R_e_m"], "R_nor": t["R_nor"],
                                                   "epsilon": t["epsilon"]}, report)
    # Seed Table 1, "underwater swimmer, under water, exp." and Fig. 11 (m): R_e 166 um, R_nor
    # 0.075, epsilon 0.937; tolerances those of tests/validation/statics_table1_readings.rs (the span was
    # chosen for R_e, asked to 3 %; epsilon is a prediction, within 0.06). psi (0.781) is the
    # experiment's phase lag, which statics cannot give: not asserted.
    report("underwater_fig11_clamped R_e vs seed 166 um (rel)", rel(t["R_e_m"], 166e-6), 0.03)
    report("underwater_fig11_clamped epsilon vs seed", abs(t["epsilon"] - 0.937), 0.06)
    assert rel(t["R_e_m"], 166e-6) < 0.03 and rel(t["R_nor"], 0.075) < 0.03
    assert abs(t["epsilon"] - 0.937) < 0.06


# ---------------------------------------------------------------------------------------------
# dynamics (magsheet run), RFT, massless


def test_run_floating_table1(run_magsheet, report):
    shipped = run(run_magsheet, "run_floating_table1.toml")
    assert shipped["fluid_model"] == "unsteady" and shipped["periodic_from_period"] is not None
    d = run(run_magsheet, "run_floating_table1.toml", *MASSLESS)
    assert d["fluid_model"] == "rft"
    u = d["swim_speed_m_s"]
    check_readme("run_floating_table1.toml", {"U": shipped["swim_speed_m_s"], "U (rft)": u,
                                              "R_nor (rft)": d["twc"]["R_nor"]}, report)
    # Unsteady: the warm start's start-up periods settle the heave oscillation that rings for
    # about 8 periods from a massless start (README "Periodic from the first periods"): 20 run
    # periods against 40 from rest measured 3.6e-5 apart (2.05e-3 without the start-up); asked
    # within 1e-3, a few periods' remaining transient from rest.
    against_run_from_rest(run_magsheet, report, "run_floating_table1.toml",
                          shipped["swim_speed_m_s"], 1e-3)
    # Massless, finer run: Richardson from 64/128 elements (the README's work-precision study
    # gives -3.080647 mm/s from 128/256 and a 64-element speed error of 4.3e-4); within 1e-3.
    ref = richardson(run_magsheet, "run_floating_table1.toml", u, *MASSLESS)
    report("run_floating_table1 U (rft) vs Richardson 64/128 (rel)", rel(u, ref), 1e-3)
    assert rel(u, ref) < 1e-3
    assert d["periodic_from_period"] is not None


def test_run_floating_3cst(run_magsheet, report):
    d = run(run_magsheet, "run_floating_3cst.toml")
    u = d["swim_speed_m_s"]
    check_readme("run_floating_3cst.toml", {"U": u}, report)
    # Stokes flow with the shape locked to the field (Mn = 55, Sp = 1.8 at 1 cSt): the sheet moves
    # as a wave of fixed shape, so the speed does not depend on the viscosity. Reference: the
    # same sheet at 1 cSt (run_floating_table1.toml). The README's sweep measures the distance per
    # period at 1, 2, 3 cSt to 76.98 +- 0.03 um (4e-4); asked within 1e-3.
    u1 = run(run_magsheet, "run_floating_table1.toml", *MASSLESS)["swim_speed_m_s"]
    report("run_floating_3cst U vs 1 cSt (rel)", rel(u, u1), 1e-3)
    assert rel(u, u1) < 1e-3


def speed_against_richardson(run_magsheet, report, name: str, tolerance: float,
                             rest_tolerance: float) -> tuple[float, float]:
    """Run the scene as shipped (64 elements, unsteady) and massless, check their README speeds,
    the unsteady speed against the run from rest and the massless one against the Richardson
    extrapolation with the 128-element run; (unsteady, massless) speeds."""
    shipped = run(run_magsheet, name)
    assert shipped["fluid_model"] == "unsteady"
    us = shipped["swim_speed_m_s"]
    u = run(run_magsheet, name, *MASSLESS)["swim_speed_m_s"]
    check_readme(name, {"U": us, "U (rft)": u}, report)
    against_run_from_rest(run_magsheet, report, name, us, rest_tolerance)
    ref = richardson(run_magsheet, name, u, *MASSLESS)
    report(f"{name} U (rft) vs Richardson 64/128 (rel)", rel(u, ref), tolerance)
    assert rel(u, ref) < tolerance
    return us, u


def test_run_floating_fig9(run_magsheet, report):
    # Massless: measured 64-element error 5.6e-4, asked within 1e-3.
    # Unsteady: 20 warm-started periods against 40 from rest measured 2.1e-6 apart (8.5e-5
    # without the start-up periods); asked within 1e-3, the size of a few periods' remaining
    # transient from rest (it decays by about 0.7 per period, README "The warm start").
    speed_against_richardson(run_magsheet, report, "run_floating_fig9.toml", 1e-3, 1e-3)


def test_run_floating_steering(run_magsheet, report):
    # Massless: measured 64-element error 3.4e-4, asked within 1e-3. The steering field (2 mT
    # along x) turns the sheet but slows it little: within 1 % of the sheet without it
    # (run_floating_table1.toml; measured 0.48 %).
    # Unsteady: 20 warm periods against 40 from rest measured 3.7e-5 apart (2.3e-3 without the
    # start-up periods, as on run_floating_table1.toml); asked within 1e-3.
    _, u = speed_against_richardson(run_magsheet, report, "run_floating_steering.toml", 1e-3,
                                    1e-3)
    u0 = run(run_magsheet, "run_floating_table1.toml", *MASSLESS)["swim_speed_m_s"]
    assert 0 < u / u0 < 1 and rel(u, u0) < 0.01


def test_run_submerged_fig10(run_magsheet, report):
    d = run(run_magsheet, "run_submerged_fig10.toml")
    w = d["rotation_rate_rad_s"]
    check_readme("run_submerged_fig10.toml", {"rotation rate": w}, report)
    # Free in the plane, the submerged sheet turns as it swims and is never periodic (README,
    # "What inertia changes"); its speed is indicative only, its rotation rate is the headline.
    # Richardson 64/128 elements: measured 64-element error 1.8e-3, asked within 3e-3.
    assert d["periodic_from_period"] is None
    ref = richardson(run_magsheet, "run_submerged_fig10.toml", w,
                     key=lambda r: r["rotation_rate_rad_s"])
    report("run_submerged_fig10 rotation vs Richardson 64/128 (rel)", rel(w, ref), 3e-3)
    assert rel(w, ref) < 3e-3


def test_run_underwater_clamped(run_magsheet, report):
    d = run(run_magsheet, "run_underwater_clamped.toml")
    thrust = d["thrust_N"][0]
    check_readme("run_underwater_clamped.toml", {"thrust": thrust}, report)
    # Finer runs recorded in the README's work-precision study (128/256 elements, rtol 1e-9,
    # Richardson: 3.584571e-9 N); the framed sheet's thrust converges non-monotonically, "trust it
    # to about 0.2 % at 64 elements": asked within 0.5 % (measured 0.19 %). A live 256-element
    # run would cost minutes.
    report("run_underwater_clamped thrust vs README Richardson (rel)", rel(thrust, 3.584571e-9),
           5e-3)
    assert rel(thrust, 3.584571e-9) < 5e-3


def test_run_underwater_3cst(run_magsheet, report):
    d = run(run_magsheet, "run_underwater_3cst.toml")
    thrust = d["thrust_N"][0]
    check_readme("run_underwater_3cst.toml", {"thrust": thrust}, report)
    # Stokes flow: the force is linear in the viscosity at a fixed shape, and the shape of the
    # clamped sheet is set by the field (Mn large): three times the 1 cSt thrust. Measured
    # 2.9994 (2e-4: the shape moves slightly with Sp); asked within 1e-3.
    t1 = run(run_magsheet, "run_underwater_clamped.toml")["thrust_N"][0]
    report("run_underwater_3cst thrust / (3 x 1 cSt) (rel)", rel(thrust, 3 * t1), 1e-3)
    assert rel(thrust, 3 * t1) < 1e-3


def test_run_underwater_fig12(run_magsheet, report):
    name = "run_underwater_fig12.toml"
    shipped = run(run_magsheet, name)
    assert shipped["fluid_model"] == "unsteady" and shipped["periodic_from_period"] is not None
    us = shipped["swim_speed_m_s"]
    # Massless at the resolution its README number was made at (16 elements, 3 periods).
    d = run(run_magsheet, name, "fluid.model=rft", "solver.elements=16", "solver.periods=3")
    assert d["fluid_model"] == "rft"
    u = d["swim_speed_m_s"]
    check_readme(name, {"U": us, "U (rft, 16 elements, 3 periods)": u}, report)
    # Unsteady: 4 periods after the start-up against 40 from rest measured 1.9e-4 apart (the
    # run from rest periodic from period 12); asked within 1e-3, a few periods' remaining
    # transient from rest (it decays by about 0.67 per period, README "Periodic sooner"). The
    # water's inertia swims the frame against its wave, towards -x: asserted.
    against_run_from_rest(run_magsheet, report, name, us, 1e-3)
    assert us < 0
    # Massless: the free frame's speed is T_0 / (C + R) of the held frame's thrust within 5 %
    # (measured 0.3 %) in tests/validation/dynamics_frame.rs, which backs this README value. RFT
    # (xi_n < xi_t at L/a = 4.2) moves the frame with its wave, towards +x: asserted.
    assert u > 0


# ---------------------------------------------------------------------------------------------
# dynamics with inertia


def test_run_submerged_inertia(run_magsheet, report):
    d = run(run_magsheet, "run_submerged_inertia.toml")
    vx, vz = d["swim_velocity_m_s"]
    check_readme("run_submerged_inertia.toml", {"v_x": vx, "v_z": vz}, report)
    # The README's reference ("Rod inertia: the integrator"): BDF2 at rtol 1e-8 on 64/128/256
    # elements, Richardson (-137.346, -110.608) um/s. The 32-element error is measured 1.0e-2 (of
    # |v|) at rtol 1e-4 and 1e-5; asked within 2e-2.
    ref = np.array([-137.346e-6, -110.608e-6])
    err = float(np.linalg.norm(np.array([vx, vz]) - ref) / np.linalg.norm(ref))
    report("run_submerged_inertia velocity vs 256-element Richardson (rel)", err, 2e-2)
    assert err < 2e-2


def test_run_floating_inertia(run_magsheet, report):
    d = run(run_magsheet, "run_floating_inertia.toml")
    # The README's statement (Limits): with the composite's density and no water inertia, the
    # floating sheet's inertia is about 30 times its Stokes drag at 40 Hz and the motion does not
    # settle in 6 periods. The ratio from the scene's own values: rho A omega / xi_n.
    rho, w, t, length = 1876.0, 1.31e-3, 0.106e-3, 4.59e-3
    mu = 1e-3
    a = w / 4
    xi_n = 0.5 * 4 * math.pi * mu / (math.log(length / a) + 0.5)   # half-space RFT on water
    ratio = rho * w * t * 2 * math.pi * 40 / xi_n
    assert 20 < ratio < 40, ratio
    # The swim speed over the 6th period is a transient's, so only the README's value backs it.
    assert d["periodic_from_period"] is None
    check_readme("run_floating_inertia.toml", {"U (period 6)": d["swim_speed_m_s"]}, report)


# ---------------------------------------------------------------------------------------------
# the unsteady fluid: frequency response


def test_cantilever_fig10(run_magsheet, report):
    out = run_magsheet("response", scene("cantilever_fig10.toml"), "--frequencies", "45",
                       "--json", timeout=1200.0)
    amp, phase = out["tip_amplitude_m"][0], out["tip_phase_rad"][0]
    check_readme("cantilever_fig10.toml", {"tip amplitude": amp, "phase": phase}, report)
    # Reference: the scikit-fem Hermite cantilever in the frequency domain with Sader's blade
    # impedance (reference_sader.py), the scene's values as shipped: 2.20 x 0.66 x 0.03 mm,
    # 50 MPa, 2000 kg/m^3, 45 kA/m, 0.1 mT along +z at 45 Hz, water. Tolerances those of
    # test_cantilever_response.py: 3 % amplitude, 0.05 rad phase (measured 0.47 %, 3.9e-3 rad).
    beam = Cantilever(length=2.20e-3, width=0.66e-3, thickness=0.03e-3, youngs_modulus=50e6,
                      density=2000.0, magnetization=45e3, field=1e-4, field_angle=math.pi / 2,
                      blade=Blade(0.66e-3, 1000.0, 1e-6))
    z = CantileverFE(beam, 64).tip(45.0)
    report("cantilever_fig10 amplitude vs scikit-fem/Sader (rel)", rel(amp, abs(z)), 0.03)
    report("cantilever_fig10 phase vs scikit-fem/Sader (rad)", abs(phase - np.angle(z)), 0.05)
    assert rel(amp, abs(z)) < 0.03 and abs(phase - np.angle(z)) < 0.05


# ---------------------------------------------------------------------------------------------
# studies: sweep, track, mill


def sweep(run_magsheet, name, tmp_path):
    return run_magsheet("sweep", scene(name), "--json", "-o", tmp_path / "sweep.h5",
                        timeout=1200.0)


def test_sweep_floating(run_magsheet, report, tmp_path):
    pts = sweep(run_magsheet, "sweep_floating.toml", tmp_path)
    assert len(pts) == 36 and all(p["error"] is None for p in pts)
    at = {(p["values"]["environment.viscosity"], p["values"]["field.frequency"]):
          p["swim_speed_m_s"] for p in pts}
    per_period = [p["swim_speed_m_s"] / float(p["values"]["field.frequency"].split()[0])
                  for p in pts]
    check_readme("sweep_floating.toml", {"U(1 Hz, 1 cSt)": at[("1 cSt", "1 Hz")],
                                         "U(200 Hz, 1 cSt)": at[("1 cSt", "200 Hz")]}, report)
    # Stokes flow with the shape locked to the field: the distance per period is the same at every
    # frequency and viscosity. Reference: the 40 Hz, 1 cSt speed extrapolated from 128/256
    # elements in the README's work-precision study, -3.080647e-3 m/s / 40 Hz = 77.016 um; the
    # sweep's points are 64-element runs (error 4.3e-4 at 40 Hz; the worst point, 1 Hz at 1 cSt,
    # measured 1.0e-3 off), asked within 2e-3 at every point.
    ref = -3.080647e-3 / 40
    worst = max(rel(d, ref) for d in per_period)
    report("sweep_floating distance per period vs converged 77.016 um (worst rel)", worst, 2e-3)
    assert worst < 2e-3


def test_sweep_underwater(run_magsheet, report, tmp_path):
    pts = sweep(run_magsheet, "sweep_underwater.toml", tmp_path)
    assert len(pts) == 36 and all(p["error"] is None for p in pts)
    at = {(p["values"]["environment.viscosity"], p["values"]["field.frequency"]):
          p["thrust_N"][0] for p in pts}
    check_readme("sweep_underwater.toml", {"thrust(1 cSt, 2 Hz)": at[("1 cSt", "2 Hz")],
                                           "thrust(1 cSt, 40 Hz)": at[("1 cSt", "40 Hz")]},
                 report)
    # Stokes flow without inertia: time scaled by omega, the massless rod sees mu and omega only
    # as mu * omega, so swapping them gives the same problem (exact up to the integration
    # tolerance, rtol 1e-6): thrust(2 cSt, f) = thrust(1 cSt, 2 f) wherever both are in the grid.
    pairs = [(f, g) for f, g in [("1 Hz", "2 Hz"), ("5 Hz", "10 Hz"), ("10 Hz", "20 Hz"),
                                 ("20 Hz", "40 Hz"), ("30 Hz", "60 Hz"), ("40 Hz", "80 Hz"),
                                 ("100 Hz", "200 Hz")]]
    worst = max(rel(at[("2 cSt", f)], at[("1 cSt", g)]) for f, g in pairs)
    report("sweep_underwater thrust(2 cSt, f) vs thrust(1 cSt, 2f) (worst rel)", worst, 1e-6)
    assert worst < 1e-6


def test_track_ut(run_magsheet, report, tmp_path):
    out = run_magsheet("track", scene("track_ut.toml"), "--json", timeout=1200.0)
    assert out["completed"]
    u10 = [r for r in out["speed_table"]["rows"] if abs(r["field_T"] - 0.010) < 1e-9][0]
    check_readme("track_ut.toml", {"time to complete": out["time_to_complete_s"],
                                   "mean deviation": out["mean_deviation_m"],
                                   "U(10 mT)": u10["speed_m_s"]}, report)
    # The table's 10 mT speed (unsteady, 32 elements, 8 periods, 2 mT steering field) against
    # `magsheet run` of the same sheet at the shipped 64 elements and 20 periods without the
    # steering field (run_floating_fig9.toml): measured 0.64 % apart; asked within 1 %.
    u = run(run_magsheet, "run_floating_fig9.toml")["swim_speed_m_s"]
    report("track_ut U(10 mT) vs magsheet run 64 elements (rel)", rel(u10["speed_m_s"], u), 1e-2)
    assert rel(u10["speed_m_s"], u) < 1e-2


def test_mill_figs5(run_magsheet, report):
    out = run_magsheet("mill", scene("mill_figS5.toml"), "--json", timeout=1200.0)
    f = list(out["frequencies_Hz"])
    thrust, omega, periods = out["thrust_N"], out["angular_velocity_rad_s"], out["periods"]
    i40 = f.index(40.0)
    check_readme("mill_figS5.toml", {"thrust(40 Hz)": thrust[i40],
                                     "Omega(40 Hz)": omega[i40]}, report)
    # With the water's inertia each frequency's held swimmer rings down from the massless start
    # and its run ends at the first period whose every frame repeats the one before (periods 3
    # to 14 of the cap 24: every frequency periodic). The reference: the same swimmer run by
    # `magsheet run` for the whole 24 periods, where the ring-down (a factor 0.6 a period at
    # 40 Hz) has left a shape repeat of 7e-6. Measured 5.7e-4 apart at 40 Hz: the mill's run
    # stopped at period 14 with a shape repeat of 6.2e-4, and a transient shrinking by r = 0.6 a
    # period still has r / (1 - r) = 1.5 times its last change to go; asked within 2e-3.
    assert all(p < 24 for p in periods), periods
    ref = run(run_magsheet, "mill_figS5.toml", "field.frequency=40 Hz",
              "solver.periods=24")["thrust_N"][0]
    report("mill thrust(40 Hz) vs a 24-period run (rel)", rel(thrust[i40], ref), 2e-3)
    assert rel(thrust[i40], ref) < 2e-3
    # The thrust pushes against the wave, so the beam turns clockwise in a ccw field at every
    # frequency (README "The two-swimmer mill"; the reversal with the sense is
    # tests/integration/study_track_mill.rs).
    assert all(o < 0 for o in omega) and out["sense"] == "ccw"


def test_flow_underwater_fig13(run_magsheet, report, tmp_path):
    import h5py

    run_file, flow_file = tmp_path / "fig13.h5", tmp_path / "fig13_flow.h5"
    d = run_magsheet("run", scene("flow_underwater_fig13.toml"), "--json", "-o", run_file)
    flow = run_magsheet("flow", run_file, "--plane", "y=0", "--x", "-2mm:4.2mm:63",
                        "--z", "-2mm:2mm:41", "-o", flow_file, "--json")
    thrust = d["thrust_N"][0]
    check_readme("flow_underwater_fig13.toml", {"thrust": thrust,
                                                "mean u_x": flow["mean_ux_m_s"]}, report)
    # Momentum: over a period the sheet's mean force on the fluid is minus the mean force on its
    # frame (periodic momentum, no net magnetic force in a uniform field). The flow's point forces
    # are solved anew at each stored shape and averaged over 20 frames, the run's thrust is an
    # exact impulse with a reused mobility: measured 0.3 % apart; asked within 1 %. The flow
    # itself is checked in validation/test_flow.py (reversal, direction, far field).
    with h5py.File(flow_file) as f:
        on_fluid = f["flow/source_force"][:].sum(axis=1).mean(axis=0)[0]
    report("flow_underwater_fig13 mean force on the fluid vs -thrust (rel)",
           rel(on_fluid, -thrust), 1e-2)
    assert rel(on_fluid, -thrust) < 1e-2


def test_every_shipped_scene_has_a_headline():
    shipped = {p.name for p in SCENES.glob("*.toml")}
    tested = {n.removeprefix("test_") for n in globals() if n.startswith("test_")}
    in_readme = set(readme_rows())
    assert shipped == in_readme, (sorted(shipped - in_readme), sorted(in_readme - shipped))
    missing = {s for s in shipped if s.removesuffix(".toml").lower() not in tested}
    assert not missing, f"scenes without a headline test: {sorted(missing)}"
