"""The scene format from the command line: `magsheet init` writes a scene that `check` reads back
to the same values, `check` prints resolved values with units and sources, `--set` changes keys
(with units) on run/statics/check, misspelled keys and values get a did-you-mean, implausible
plain numbers a warning naming the key, the value and the likely unit, and every shipped scene
validates against docs/scene.schema.json.

References are independent of the code under test: the values written in the shipped scene
files (converted by hand to SI), and the `jsonschema` package for the schema.
"""

from __future__ import annotations

import json
import subprocess
import tomllib
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
EXAMPLES = ["default", "floating", "submerged", "underwater-frame", "cantilever"]


def mag(bin_, *args, cwd=None, ok=True):
    p = subprocess.run([str(bin_), *map(str, args)], capture_output=True, text=True,
                       cwd=cwd, timeout=300)
    if ok:
        assert p.returncode == 0, f"{args}: exit {p.returncode}\n{p.stderr}"
    return p


def resolved(bin_, scene, *extra):
    return json.loads(mag(bin_, "check", scene, "--json", *extra).stdout)


@pytest.mark.parametrize("name", EXAMPLES)
def test_init_round_trips_through_check(magsheet_bin, tmp_path, name):
    out = tmp_path / f"{name}.toml"
    mag(magsheet_bin, "init", "--example", name, "-o", out)
    text = out.read_text()
    # Every key of the schema is described in the file (but the experiment sections [path] and
    # [mill], which only `magsheet track` / `magsheet mill` read: see scenes/track_ut.toml and
    # scenes/mill_figS5.toml).
    schema = json.loads((REPO / "docs" / "scene.schema.json").read_text())
    for sec, spec in schema["properties"].items():
        if sec in ("path", "mill"):
            continue
        assert f"[{sec}]" in text
        for key in spec["properties"]:
            assert f"\n# {key} (" in text, (sec, key)
    # A second write is refused without --force, allowed with it.
    again = mag(magsheet_bin, "init", "--example", name, "-o", out, ok=False)
    assert again.returncode != 0 and "--force" in again.stderr
    mag(magsheet_bin, "init", "--example", name, "-o", out, "--force")
    assert not list(tmp_path.glob("*.partial")) and not list(tmp_path.glob("*.lock"))
    if name == "default":
        return
    shipped = {"floating": "run_floating_table1", "submerged": "run_submerged_fig10",
               "underwater-frame": "run_underwater_fig12", "cantilever": "cantilever_fig10"}[name]
    a = resolved(magsheet_bin, out)["resolved"]
    b = resolved(magsheet_bin, REPO / "scenes" / f"{shipped}.toml")["resolved"]
    a.pop("origin"), b.pop("origin")
    assert a == b


def test_check_prints_values_units_and_sources(magsheet_bin):
    scene = REPO / "scenes" / "run_floating_table1.toml"
    given = tomllib.loads(scene.read_text())
    j = resolved(magsheet_bin, scene)
    keys = {k["key"]: k for k in j["keys"]}
    # As written in the file, converted by hand: 4.59 mm, 9 mT, 0.165 MPa.
    assert given["sheet"]["length"] == "4.59 mm"
    assert keys["sheet.length"]["source"] == "file"
    assert keys["sheet.length"]["si"] == pytest.approx(4.59e-3, rel=1e-15)
    assert keys["sheet.length"]["unit"] == "m"
    assert keys["field.magnitude"]["si"] == pytest.approx(9e-3, rel=1e-15)
    assert keys["sheet.youngs_modulus"]["si"] == pytest.approx(0.165e6, rel=1e-15)
    # Defaults the file leaves out, with their values.
    assert keys["solver.tolerance"]["source"] == "default" and keys["solver.tolerance"]["si"] == 1e-10
    assert keys["environment.fluid_density"]["si"] == 1000.0
    assert keys["environment.surface_tension"]["si"] == pytest.approx(0.072)
    assert keys["magnetization.wavelength"]["source"] == "not set"
    assert j["resolved"]["magnetization"]["wavelength_m"] == pytest.approx(4.59e-3)
    assert j["warnings"] == []
    text = mag(magsheet_bin, "check", scene).stdout
    assert "valid scene" in text and "= 0.00459 m" in text and "default" in text


def test_set_changes_keys_with_units(magsheet_bin, tmp_path):
    scene = REPO / "scenes" / "run_floating_table1.toml"
    j = resolved(magsheet_bin, scene, "--set", "solver.periods=2", "--set", "field.magnitude=4 mT",
                 "--set", "boundary.kind=pinned")
    assert j["resolved"]["solver"]["periods"] == 2
    assert j["resolved"]["field"]["magnitude_t"] == pytest.approx(4e-3, rel=1e-15)
    assert j["resolved"]["boundary"]["kind"] == "pinned"
    # `run --set solver.periods=2` runs two periods (the issue: `run --periods 2` was refused).
    short = tmp_path / "short.toml"
    short.write_text(scene.read_text().replace("elements = 64", "elements = 16"))
    out = tmp_path / "short.h5"
    mag(magsheet_bin, "run", short, "--set", "solver.periods=2", "-o", out, "--quiet")
    import h5py
    with h5py.File(out, "r") as f:
        time = f["frames/time"][:]
    # 2 periods of the 40 Hz field at 10 frames a period: 21 frames, the last at 2 T = 0.05 s.
    assert len(time) == 21 and time[-1] == pytest.approx(2 / 40, rel=1e-12)
    bad = mag(magsheet_bin, "statics", short, "--set", "solver.period=2", ok=False)
    assert bad.returncode != 0
    assert "solver.period" in bad.stderr and "did you mean `solver.periods`" in bad.stderr


@pytest.mark.parametrize("old,new,expect", [
    ("[sheet]", "[sheet]\nlenght = 1", "did you mean `sheet.length`"),
    ("[solver]", "[solvr]", "did you mean `[solver]`"),
    ('kind = "rotating"', 'kind = "rotatng"', 'did you mean "rotating"'),
    ('medium = "on-water"', 'medium = "onwater"', 'did you mean "on-water"'),
])
def test_did_you_mean(magsheet_bin, tmp_path, old, new, expect):
    text = (REPO / "scenes" / "run_floating_table1.toml").read_text()
    assert old in text
    (tmp_path / "typo.toml").write_text(text.replace(old, new, 1))
    p = mag(magsheet_bin, "check", tmp_path / "typo.toml", ok=False)
    assert p.returncode != 0 and "typo.toml" in p.stderr and expect in p.stderr, p.stderr


@pytest.mark.parametrize("old,new,key,unit", [
    ('magnitude = "9 mT"', "magnitude = 9", "field.magnitude", '"9 mT"'),
    ('length = "4.59 mm"', "length = 4.59", "sheet.length", '"4.59 mm"'),
    ('youngs_modulus = "0.165 MPa"', "youngs_modulus = 0.165", "sheet.youngs_modulus",
     '"0.165 MPa"'),
    ('viscosity = "1 cSt"', "viscosity = 1", "environment.viscosity", '"1 cSt"'),
])
def test_implausible_plain_numbers_warn(magsheet_bin, tmp_path, old, new, key, unit):
    text = (REPO / "scenes" / "run_floating_table1.toml").read_text()
    assert old in text
    (tmp_path / "plain.toml").write_text(text.replace(old, new, 1))
    p = mag(magsheet_bin, "check", tmp_path / "plain.toml", "--json")
    warnings = json.loads(p.stdout)["warnings"]
    assert len(warnings) == 1, warnings
    assert key in warnings[0] and f"did you mean {unit}" in warnings[0], warnings
    assert "warning:" in p.stderr and key in p.stderr


def test_shipped_scenes_have_no_warnings(magsheet_bin):
    for scene in sorted((REPO / "scenes").glob("*.toml")):
        if scene.name.startswith("sweep_"):
            continue
        p = mag(magsheet_bin, "check", scene)
        assert "warning" not in p.stderr, (scene.name, p.stderr)


def test_shipped_scenes_validate_against_the_schema(magsheet_bin):
    import jsonschema
    schema = json.loads((REPO / "docs" / "scene.schema.json").read_text())
    jsonschema.Draft202012Validator.check_schema(schema)
    # The committed schema is what the binary generates.
    assert json.loads(mag(magsheet_bin, "schema").stdout) == schema
    validator = jsonschema.Draft202012Validator(schema)
    scenes = [s for s in sorted((REPO / "scenes").glob("*.toml")) if not s.name.startswith("sweep_")]
    assert len(scenes) >= 10
    for scene in scenes:
        errors = list(validator.iter_errors(tomllib.loads(scene.read_text())))
        assert not errors, (scene.name, [e.message for e in errors])
    # And it refuses what the parser refuses: an unknown key, a bad unit, a bad enum value.
    base = tomllib.loads(scenes[0].read_text())
    for section, key, value in [("sheet", "lenght", 1.0), ("field", "magnitude", "9 mm"),
                                ("boundary", "kind", "glued")]:
        bad = json.loads(json.dumps(base))
        bad.setdefault(section, {})[key] = value
        assert list(validator.iter_errors(bad)), (section, key, value)


def test_sweep_set_wins_over_the_sweep_file(magsheet_bin, tmp_path):
    import h5py
    scene = (REPO / "scenes" / "run_floating_table1.toml").read_text()
    (tmp_path / "sc.toml").write_text(scene.replace("elements = 64", "elements = 16"))
    (tmp_path / "sw.toml").write_text('scene = "sc.toml"\n[grid]\n"field.frequency" = ["20 Hz", '
                                      '"40 Hz"]\n[solver]\nperiods = 3\n')
    mag(magsheet_bin, "sweep", "sw.toml", "-o", "sw.h5", "--no-plots", "--quiet", "--set",
        "solver.periods=2", "--set", "field.magnitude=5 mT", cwd=tmp_path)
    with h5py.File(tmp_path / "sw.h5", "r") as f:
        r = json.loads(f["provenance/resolved_parameters"][()])
    assert r["field"]["magnitude_t"] == pytest.approx(5e-3, rel=1e-15)
    assert r["solver"]["periods"] == 2
