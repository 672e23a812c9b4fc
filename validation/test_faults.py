"""Fault suite: the release binary under concurrent writers, signals, kills, full disks and
absurd sizes. Every case asserts that nothing under a final name is corrupt (a final name either
does not exist or opens as a complete result) and that nothing finished is lost (frames flushed
before a kill, sweep points finished before an interrupt, are still there and are reused).

Timing: long runs are a 3000-period dynamics scene (about 12 s on a quiet machine; 300 periods
finished within the 2 s the kill tests wait once the solver got faster) stopped after a second
or two;
sweeps are 12 short points (about 5 s on two threads). The suite takes about two minutes, half
of it the extreme-value fuzz of every scene key.
"""

from __future__ import annotations

import json
import os
import re
import select
import shutil
import signal
import socket
import stat
import subprocess
import time
from pathlib import Path

import h5py
import numpy as np
import pytest

REPO = Path(__file__).resolve().parent.parent
# The floating Table 1 sheet, massless (RFT): the faults tested here are the runs' and files',
# not the fluid's, and a massless period costs a few milliseconds (the shipped scene carries the
# unsteady fluid).
SCENE = (REPO / "scenes" / "run_floating_table1.toml").read_text().replace(
    'model = "unsteady"', 'model = "rft"')

SWEEP = """scene = "scene.toml"
[grid]
"field.frequency" = ["10 Hz", "20 Hz", "30 Hz", "40 Hz", "50 Hz", "60 Hz"]
"environment.viscosity" = ["1 cSt", "2 cSt"]
[solver]
periods = 3
frames_per_period = 10
"""


def scene_with_periods(periods: int) -> str:
    assert "periods = 20" in SCENE
    return SCENE.replace("periods = 20", f"periods = {periods}")


@pytest.fixture
def work(tmp_path):
    (tmp_path / "long.toml").write_text(scene_with_periods(3000))
    (tmp_path / "short.toml").write_text(scene_with_periods(2))
    (tmp_path / "scene.toml").write_text(SCENE)
    (tmp_path / "sw.toml").write_text(SWEEP)
    return tmp_path


def start(magsheet_bin, *args, cwd):
    return subprocess.Popen([str(magsheet_bin), *map(str, args)], cwd=cwd,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def wait_for(path: Path, timeout: float = 20.0):
    end = time.monotonic() + timeout
    while not path.exists():
        assert time.monotonic() < end, f"{path} never appeared"
        time.sleep(0.02)


def assert_final_sound(path: Path):
    """A final name is either absent or a complete, readable result."""
    if not path.exists():
        return
    with h5py.File(path, "r") as f:
        assert f.attrs["complete"], f"{path} is under its final name but not complete"
        if "frames" in f and "time" in f["frames"]:
            n = int(f.attrs["frame_count"])
            assert f["frames/x"].shape[0] == n
            assert np.all(np.isfinite(f["frames/x"][:]))


def frames_of(path: Path):
    with h5py.File(path, "r") as f:
        return int(f.attrs["frame_count"]), f["frames/time"][: int(f.attrs["frame_count"])]


def test_second_writer_is_refused_before_touching_anything(magsheet_bin, work):
    # The first writer runs 400 periods (about 1.6 s on a quiet machine): long enough that the
    # second one meets its lock (a 2-period run could finish before the second one started).
    (work / "writer.toml").write_text(scene_with_periods(400))
    a = start(magsheet_bin, "run", "writer.toml", "-o", "out.h5", "--force", cwd=work)
    wait_for(work / "out.h5.lock")
    b = subprocess.run([str(magsheet_bin), "run", "short.toml", "-o", "out.h5", "--force"],
                       cwd=work, capture_output=True, text=True, timeout=60)
    assert b.returncode == 1, b.stderr
    assert "another process is writing out.h5" in b.stderr
    out, err = a.communicate(timeout=120)
    assert a.returncode == 0, err
    assert_final_sound(work / "out.h5")
    with h5py.File(work / "out.h5", "r") as f:
        assert f.attrs["complete"] and f.attrs["frame_count"] == 4001
    assert not (work / "out.h5.lock").exists()


@pytest.mark.parametrize("args", [["table1"], ["run", "--json"], ["meniscus"]])
def test_stdout_write_error_is_an_error_not_a_panic(magsheet_bin, work, args):
    with open("/dev/full", "w") as full:
        p = subprocess.run([str(magsheet_bin), *args], cwd=work, stdout=full,
                           stderr=subprocess.PIPE, text=True, timeout=120)
    assert p.returncode == 1, p.stderr
    assert "cannot write the results to standard output" in p.stderr
    assert "No space left on device" in p.stderr
    assert "panicked" not in p.stderr


@pytest.mark.parametrize("sig,status", [(signal.SIGINT, 130), (signal.SIGTERM, 143),
                                        (signal.SIGHUP, 129)])
def test_signal_stops_run_with_its_status_and_keeps_frames(magsheet_bin, work, sig, status):
    p = start(magsheet_bin, "run", "long.toml", "-o", "out.h5", cwd=work)
    wait_for(work / "out.h5.partial")
    time.sleep(1.0)
    p.send_signal(sig)
    _, err = p.communicate(timeout=60)
    assert p.returncode == status, err
    assert not (work / "out.h5").exists()
    with h5py.File(work / "out.h5.partial", "r") as f:
        assert not f.attrs["complete"]
        assert "interrupted" in f.attrs["incomplete_reason"]
        n = int(f.attrs["frame_count"])
        assert n >= 2 and f["frames/x"].shape[0] == n  # nothing computed is dropped on a signal


@pytest.mark.parametrize("gap", [0.0, 0.002, 0.005, 0.05])
def test_second_signal_during_cleanup_leaves_a_readable_partial(magsheet_bin, work, gap):
    p = start(magsheet_bin, "run", "long.toml", "-o", "out.h5", cwd=work)
    wait_for(work / "out.h5.partial")
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    time.sleep(gap)
    p.send_signal(signal.SIGINT)
    p.communicate(timeout=60)
    assert p.returncode == 130
    assert not (work / "out.h5").exists()
    n, t = frames_of(work / "out.h5.partial")
    assert n >= 2 and np.all(np.diff(t) > 0)
    with h5py.File(work / "out.h5.partial", "r") as f:
        assert np.all(np.isfinite(f["frames/x"][:n]))


def test_sigkill_then_restart_continues_from_the_last_whole_frame(magsheet_bin, work):
    p = start(magsheet_bin, "run", "long.toml", "-o", "out.h5", cwd=work)
    wait_for(work / "out.h5.partial")
    time.sleep(2.0)
    p.kill()
    p.communicate(timeout=30)
    partial = work / "out.h5.partial"
    n, t = frames_of(partial)
    # Flushed at least every 0.5 s of wall time: about 1.5 s of the 2 s run are on disk.
    assert n >= 10
    with h5py.File(partial, "r") as f:
        assert np.all(np.isfinite(f["frames/x"][:n]))
    r = subprocess.run([str(magsheet_bin), "run", "--restart", str(partial), "short.toml", "-o",
                        "r.h5"], cwd=work, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    with h5py.File(work / "r.h5", "r") as f:
        assert f.attrs["complete"]
        assert f["frames/time"][0] == t[-1]


def _pwrites(magsheet_bin, work) -> int:
    """The writes (pwrite64) of an uninterrupted short run, as strace counts them."""
    log = work / "strace.log"
    subprocess.run(["strace", "-f", "-o", str(log), "-e", "trace=pwrite64", str(magsheet_bin),
                    "run", "-q", "--force", "short.toml", "-o", "full.h5"], cwd=work,
                   capture_output=True, timeout=120, check=True)
    return sum(1 for line in log.read_text().splitlines() if "pwrite64(" in line)


@pytest.mark.skipif(shutil.which("strace") is None, reason="needs strace (kill at a given write)")
def test_sigkill_at_every_third_write_leaves_nothing_unreadable(magsheet_bin, work):
    # strace kills the run on entering its n-th write of the result file: every moment a flush
    # can be cut (HDF5 writes a flush as several pieces: superblock, root group, heaps, B-trees).
    # A `.partial` made and flushed in place was unreadable after a kill inside its first flush
    # (superblock only: "cut short"; no root attribute `format`) and inside the last one
    # (links past the end of the file). What must be left: nothing under the final name but a
    # complete result; a `.partial`, when there is one, opened by `inspect` with the frames of
    # the uninterrupted run; the scratch `<final>.partial.partial` holds no frame of its own.
    total = _pwrites(magsheet_bin, work)
    with h5py.File(work / "full.h5", "r") as f:
        reference = f["frames/time"][:]
    left = {"partial": 0, "final": 0, "nothing": 0}
    for n in range(1, total + 1, 3):
        for p in work.glob("k.h5*"):
            p.unlink()
        subprocess.run(["strace", "-f", "-o", "/dev/null", "-e", "trace=pwrite64", "-e",
                        f"inject=pwrite64:signal=SIGKILL:when={n}", str(magsheet_bin), "run",
                        "-q", "--force", "short.toml", "-o", "k.h5"], cwd=work,
                       capture_output=True, timeout=120)
        assert_final_sound(work / "k.h5")
        partial = work / "k.h5.partial"
        if (work / "k.h5").exists():
            left["final"] += 1
        elif not partial.exists():
            left["nothing"] += 1
            continue
        else:
            left["partial"] += 1
        if not partial.exists():
            continue
        r = subprocess.run([str(magsheet_bin), "inspect", "--json", str(partial)], cwd=work,
                           capture_output=True, text=True, timeout=60)
        assert r.returncode == 0, f"killed at write {n} of {total}: {r.stderr}"
        count = json.loads(r.stdout)["frame_count"]
        assert count >= 1, f"killed at write {n}: a .partial without frames"
        _, t = frames_of(partial)
        assert np.array_equal(t, reference[:count]), f"killed at write {n}"
    # Both kinds of moment were hit: before the first frame (nothing but the scratch file) and
    # after it (a .partial). A kill on entering a write never comes after the final rename,
    # which follows the last one.
    assert left["partial"] > 0 and left["nothing"] > 0 and left["final"] == 0, left


def test_restart_skips_a_torn_tail(magsheet_bin, work):
    # What a kill left in an older file: the datasets grown by one frame whose data never
    # reached the disk (time set, positions zero) and the frame count covering it.
    p = start(magsheet_bin, "run", "long.toml", "-o", "out.h5", cwd=work)
    wait_for(work / "out.h5.partial")
    time.sleep(1.0)
    p.send_signal(signal.SIGINT)
    p.communicate(timeout=60)
    partial = work / "out.h5.partial"
    n, t = frames_of(partial)
    with h5py.File(partial, "r+") as f:
        for name in ("time", "field_angle"):
            f["frames"][name].resize((n + 1,))
        f["frames/time"][n] = t[-1] + 0.0025
        # Every per-node dataset is grown, as a kill during a frame write leaves them (dynamics
        # files also store the node velocities vx, vz).
        for name in [n for n in ("x", "z", "theta", "vx", "vz") if n in f["frames"]]:
            ds = f["frames"][name]
            ds.resize((n + 1, ds.shape[1]))
            ds[n, :] = 0.0
        f.attrs["frame_count"] = np.uint64(n + 1)
    r = subprocess.run([str(magsheet_bin), "run", "--restart", str(partial), "short.toml", "-o",
                        "r.h5"], cwd=work, capture_output=True, text=True, timeout=120)
    assert r.returncode == 0, r.stderr
    assert "skipped 1 torn frame" in r.stderr
    with h5py.File(work / "r.h5", "r") as f:
        assert f["frames/time"][0] == t[-1]


def sweep_points(path: Path):
    with h5py.File(path, "r") as f:
        return {int(i): float(v) for i, v in zip(f["analysis/sweep/index"][:],
                                                 f["analysis/sweep/swim_speed"][:])}


def recorded(path: Path) -> int:
    with h5py.File(path, "r") as f:
        return f["analysis/sweep_done"].shape[0] if "analysis/sweep_done" in f else 0


def csv_rows(path: Path) -> int:
    return max(0, len(path.read_text().splitlines()) - 1) if path.exists() else 0


@pytest.fixture(scope="module")
def full_sweep(magsheet_bin, tmp_path_factory):
    """The uninterrupted sweep: the reference the resumed ones must reproduce."""
    d = tmp_path_factory.mktemp("full")
    (d / "scene.toml").write_text(SCENE)
    (d / "sw.toml").write_text(SWEEP)
    p = subprocess.run([str(magsheet_bin), "sweep", "sw.toml", "-o", "sw.h5", "--no-plots",
                        "--jobs", "2"], cwd=d, capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    return sweep_points(d / "sw.h5")


@pytest.mark.parametrize("how", ["SIGINT", "SIGKILL"])
def test_interrupted_sweep_keeps_its_points_and_resumes(magsheet_bin, work, full_sweep, how):
    p = start(magsheet_bin, "sweep", "sw.toml", "-o", "sw.h5", "--no-plots", "--jobs", "2",
              cwd=work)
    csv_partial = work / "sw.csv.partial"
    end = time.monotonic() + 60
    while csv_rows(csv_partial) < 3:
        assert time.monotonic() < end and p.poll() is None, "sweep made no progress"
        time.sleep(0.02)
    if how == "SIGINT":
        p.send_signal(signal.SIGINT)
    else:
        p.kill()
    _, err = p.communicate(timeout=60)
    assert p.returncode == (130 if how == "SIGINT" else -9), err
    assert not (work / "sw.h5").exists() and not (work / "sw.csv").exists()
    kept = recorded(work / "sw.h5.partial")
    assert kept >= 3 and kept < 12  # every point whose CSV row was written is in the file
    if how == "SIGINT":
        with h5py.File(work / "sw.h5.partial", "r") as f:
            assert not f.attrs["complete"] and "interrupted" in f.attrs["incomplete_reason"]
    r = subprocess.run([str(magsheet_bin), "sweep", "sw.toml", "-o", "sw.h5", "--no-plots",
                        "--jobs", "2", "--resume"], cwd=work, capture_output=True, text=True,
                       timeout=300)
    assert r.returncode == 0, r.stderr
    assert f"{12 - kept} of 12 points ({kept} done before, resumed)" in r.stderr
    assert_final_sound(work / "sw.h5")
    # Every point is there once, with the very numbers of the uninterrupted sweep.
    assert sweep_points(work / "sw.h5") == full_sweep
    assert csv_rows(work / "sw.csv") == 12 and not csv_partial.exists()


def test_resume_refuses_another_sweep(magsheet_bin, work):
    p = start(magsheet_bin, "sweep", "sw.toml", "-o", "sw.h5", "--no-plots", "--jobs", "2",
              cwd=work)
    while csv_rows(work / "sw.csv.partial") < 1:
        assert p.poll() is None
        time.sleep(0.02)
    p.send_signal(signal.SIGINT)
    p.communicate(timeout=60)
    (work / "sw.toml").write_text(SWEEP.replace("periods = 3", "periods = 4"))
    r = subprocess.run([str(magsheet_bin), "sweep", "sw.toml", "-o", "sw.h5", "--resume"],
                       cwd=work, capture_output=True, text=True, timeout=60)
    assert r.returncode == 1
    assert "holds another sweep" in r.stderr
    assert recorded(work / "sw.h5.partial") >= 1  # the refused resume did not touch it


def refused(magsheet_bin, cwd, *args, timeout=30):
    """Runs a command that must be refused at once: exit 1 (2 for the parser), one clear error,
    no panic, no output file."""
    p = subprocess.run([str(magsheet_bin), *map(str, args)], cwd=cwd, capture_output=True,
                       text=True, timeout=timeout)
    assert p.returncode in (1, 2), (args, p.returncode, p.stderr)
    assert "panicked" not in p.stderr and "memory allocation" not in p.stderr, p.stderr
    return p.stderr


@pytest.mark.parametrize("key,value,named", [
    ("elements", "200000", "`solver.elements` = 200000 needs about 31.360 TB"),
    ("elements", "1000000000", "`solver.elements` = 1000000000"),
])
def test_huge_scene_is_refused_before_allocation(magsheet_bin, work, key, value, named):
    (work / "big.toml").write_text(SCENE.replace("elements = 64", f"{key} = {value}"))
    for cmd in (["run", "big.toml"], ["statics", "big.toml"]):
        err = refused(magsheet_bin, work, *cmd)
        assert "big.toml" in err and named in err and "--max-memory" in err


def physical_memory() -> float:
    with open("/proc/meminfo") as f:
        return next(float(l.split()[1]) * 1024 for l in f if l.startswith("MemTotal:"))


@pytest.mark.parametrize("cmd", [["run"], ["response", "--frequencies", "50"]])
def test_huge_unsteady_cantilever_is_refused_in_a_second(magsheet_bin, work, cmd):
    # The unsteady fluid's memory states widen the band (10 + S unknowns a node): 200000
    # elements asked for 5 GB in one allocation, grew past 19 GB and was killed by the kernel,
    # while the scene-level estimate (7 unknowns a node) let it through.
    (work / "cantilever.toml").write_text((REPO / "scenes" / "cantilever_fig10.toml").read_text())
    args = [cmd[0], "cantilever.toml", *cmd[1:], "--set", "solver.elements=200000"]
    started = time.monotonic()
    err = refused(magsheet_bin, work, "--max-memory", "4GB", *args, timeout=20)
    assert time.monotonic() - started < 1.0 + 1.0  # a second, plus a loaded machine's margin
    assert "cantilever.toml: `solver.elements` = 200000 needs about" in err, err
    assert "unsteady fluid" in err and "set by --max-memory" in err, err
    value, unit = re.search(r"needs about ([\d.]+) ([kMGTPE]?B)", err).groups()
    needs = float(value) * 1000.0 ** "BkMGTPE".index(unit[0] if len(unit) == 2 else "B")
    # Without --max-memory the limit is 80 % of this machine's memory (README "Limits").
    if needs > 0.8 * physical_memory():
        err = refused(magsheet_bin, work, *args, timeout=20)
        assert "`solver.elements` = 200000" in err and "of this machine's" in err, err


def test_million_point_sweep_says_so_at_once_and_stops_on_sigint(magsheet_bin, work):
    # 10^6 points: validating their scenes takes minutes; it printed nothing and ignored SIGINT.
    values = ", ".join(f'"{k} Hz"' for k in range(1, 1001))
    viscosities = ", ".join(f'"{1 + k / 1000} cSt"' for k in range(1000))
    (work / "million.toml").write_text(f'scene = "scene.toml"\n[grid]\n"field.frequency" = '
                                       f'[{values}]\n"environment.viscosity" = [{viscosities}]\n')
    # No memory limit: the points' 16 GB estimate would refuse it on a smaller machine.
    p = start(magsheet_bin, "--max-memory", "none", "sweep", "million.toml", "--jobs", "2",
              cwd=work)
    ready, _, _ = select.select([p.stderr], [], [], 2.0)  # a second, plus a loaded machine's
    assert ready, "nothing said within 2 s"
    line = p.stderr.readline()
    assert "validating the scenes of 1000000 points" in line, line
    p.send_signal(signal.SIGINT)
    sent = time.monotonic()
    _, err = p.communicate(timeout=30)
    assert time.monotonic() - sent < 1.0 + 1.0, "SIGINT took more than 2 s"
    assert p.returncode == 130, err
    assert "interrupted while validating the points' scenes" in err, err
    assert not list(work.glob("million*.h5*")) and not list(work.glob("million*.csv*"))


def test_huge_stokeslet_grid_and_sweep_are_refused(magsheet_bin, work):
    text = SCENE.replace('model = "rft"', 'model = "stokeslet"\ngrid = [2000, 2000]')
    (work / "stokes.toml").write_text(text)
    err = refused(magsheet_bin, work, "run", "stokes.toml")
    assert "`fluid.grid` = [2000, 2000]" in err
    values = ", ".join(f'"{k} Hz"' for k in range(1, 1001))
    (work / "huge_sweep.toml").write_text(
        f'scene = "scene.toml"\n[grid]\n"field.frequency" = [{values}]\n'
        f'"environment.viscosity" = [{values.replace("Hz", "cSt")}]\n'
        f'"sheet.width" = [{values.replace("Hz", "um")}]\n')
    err = refused(magsheet_bin, work, "sweep", "huge_sweep.toml")
    assert "`[grid]` = 1000000000 points" in err
    assert not list(work.glob("huge_sweep*.h5*"))


@pytest.mark.parametrize("args,named", [
    (["meniscus", "--points", "1000000000"], "`--points` = 1000000000"),
    (["mesh", "--length", "1mm", "--width", "1mm", "--grid", "100000x100000", "-o", "m.msh"],
     "`--grid` = 100000x100000"),
    (["field", "--cells", "1000000000", "--model", "dipoles"], "`--cells` = 1000000000"),
    (["field", "--nx", "100000", "--ny", "100000"], "`--nx x --ny` = 100000 x 100000"),
    (["compare-fluids", "--grid", "2000x2000"], "`--grid` = 2000x2000"),
    (["sweep", "sw.toml", "--jobs", "100000"], "--jobs 100000 is more than"),
])
def test_huge_options_are_refused(magsheet_bin, work, args, named):
    err = refused(magsheet_bin, work, *args)
    assert named in err
    assert not (work / "m.msh").exists()


def test_max_memory_overrides_the_limit(magsheet_bin, work):
    # The default scene fits the machine but not 1 kB.
    err = refused(magsheet_bin, work, "--max-memory", "1kB", "run")
    assert "set by --max-memory" in err
    assert "parsecs" in refused(magsheet_bin, work, "run", "--max-memory", "4parsecs")


@pytest.mark.parametrize("args,named", [
    (["meniscus", "--surface-tension", "0"], "--surface-tension 0: must be a positive"),
    (["meniscus", "--gravity", "0"], "--gravity 0: must be a positive"),
    (["meniscus", "--density", "inf"], "--density inf: must be a positive"),
    (["meniscus", "--points", "-1"], "invalid value '-1' for '--points"),
    (["convergence", "scene.toml", "--periods", "0"], "--periods 0: must be a positive"),
    (["compare-fluids", "--nodes", "0"], "--nodes 0: the centreline needs at least 3 nodes"),
    (["compare-fluids", "--viscosity", "-0.001"], "--viscosity -0.001: must be a positive"),
    # A negative quantity reaches the option's own check (clap said "unexpected argument").
    (["field", "--height", "-1mm"], "--height = -1mm: must be a length >= 0"),
    (["mesh", "--length", "-1mm", "--width", "1mm", "--grid", "4x4", "-o", "m.msh"], "-1mm"),
    # A newline cut the value there silently.
    (["check", "scene.toml", "--set", "field.magnitude=9 mT\nx"],
     "control character '\\n' at byte 20"),
])
def test_nonsense_options_are_refused(magsheet_bin, work, args, named):
    assert named in refused(magsheet_bin, work, *args)


@pytest.mark.parametrize("old,new,named", [
    ("rtol = 1e-6", "rtol = 1e300", "`solver.rtol` = 1e300: must be at most 0.1"),
    ("rtol = 1e-6", "rtol = 1e-6\natol = 0.5", "`solver.atol` = 5e-1: must be at most 0.1"),
    ("frames_per_period = 10", "frames_per_period = 1", "`solver.frames_per_period` = 1"),
    ('length = "4.59 mm"', 'length = "4.59 mm', "line 4, column "),
])
def test_nonsense_scenes_are_refused_with_key_or_line(magsheet_bin, work, old, new, named):
    assert old in SCENE
    (work / "bad.toml").write_text(SCENE.replace(old, new, 1))
    err = refused(magsheet_bin, work, "run", "bad.toml")
    assert "bad.toml" in err and named in err, err


def test_mesh_of_another_length_names_both_lengths_the_right_way_round(magsheet_bin, work):
    # The 2.2 mm under-water mesh given to the 4.59 mm floating sheet (before: the message called
    # the scene's length the centreline's and the mesh's the sheet's).
    mesh = REPO / "meshes" / "underwater_32x8.msh"
    assert 'model = "rft"' in SCENE
    (work / "bad.toml").write_text(
        SCENE.replace('model = "rft"', f'model = "stokeslet"\nmesh = "{mesh}"', 1))
    err = refused(magsheet_bin, work, "run", "bad.toml")
    assert "fluid.mesh" in err or "mesh" in err, err
    assert "surface mesh spans 0.0022 m in x" in err and "sheet is 0.00459 m long" in err, err


@pytest.mark.parametrize("old,new,named", [
    # a density 1e12 times too small: IDA's Newton fails at t ~ 2e-17 s
    ('"2000 kg/m^3"', '"1e-9 kg/m^3"', "check [sheet] density"),
    # a modulus 6e6 times too large: the first bending mode rings at 22 kHz, mxstep is hit
    ('"0.165 MPa"', '"1e12 Pa"', "check [sheet] youngs_modulus"),
])
def test_solver_failure_names_the_scene_quantity_behind_it(magsheet_bin, work, old, new, named):
    scene = (REPO / "scenes" / "run_submerged_inertia.toml").read_text()
    assert old in scene
    (work / "bad.toml").write_text(scene.replace(old, new, 1))
    p = subprocess.run([str(magsheet_bin), "run", "bad.toml"], cwd=work, capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 1, p.stderr
    assert "IDA failed" in p.stderr and "hint: time scales of this scene" in p.stderr, p.stderr
    assert named in p.stderr, p.stderr


def test_modulus_of_a_constant_displacement_record_is_refused(magsheet_bin, work):
    # Force rising while the displacement stays put: no stiffness can be read off it (before:
    # "E = -49.96 MPa, R^2 = 0.0000").
    rows = "\n".join(f"1e-4,{(k * k) * 1e-6:e}" for k in range(1, 41))
    (work / "const.csv").write_text(rows + "\n")
    err = refused(magsheet_bin, work, "modulus", "const.csv", "--span", "3mm", "--width",
                  "1.38mm", "--thickness", "0.134mm")
    assert "carries no information on the stiffness" in err and "constant displacement" in err


def test_sigint_stops_a_command_started_with_sigint_ignored(magsheet_bin, work):
    # A shell starts background jobs with SIGINT ignored; `field` on a large map (tens of
    # seconds) must still stop at once with status 130, writing nothing.
    p = subprocess.Popen([str(magsheet_bin), "field", "--nx", "1500", "--ny", "1500", "--png",
                          "map.png"], cwd=work, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_IGN))
    time.sleep(1.0)
    assert p.poll() is None, "the map finished too soon to test the interrupt"
    p.send_signal(signal.SIGINT)
    p.communicate(timeout=10)
    assert p.returncode == 130
    assert not (work / "map.png").exists()


# --- Outputs are regular files or nothing -------------------------------------------------------

def make_node(path: Path, kind: str):
    """A non-regular file at `path`: a FIFO, a character device like /dev/null (major 1, minor 3:
    needs root, which the CI container is), a unix socket or a directory."""
    if kind == "FIFO":
        os.mkfifo(path)
    elif kind == "character device":
        os.mknod(path, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    elif kind == "socket":
        s = socket.socket(socket.AF_UNIX)
        s.bind(str(path))
        s.close()
    else:
        path.mkdir()


def node_kind(path: Path) -> str:
    mode = path.lstat().st_mode
    return {stat.S_ISFIFO(mode): "FIFO", stat.S_ISCHR(mode): "character device",
            stat.S_ISSOCK(mode): "socket", stat.S_ISDIR(mode): "directory"}.get(True, "other")


# Every command that writes, with the node as its output (NODE) or as one of its outputs.
WRITERS = [
    ["init", "-o", "NODE"],
    ["schema", "-o", "NODE"],
    ["run", "short.toml", "-o", "NODE"],
    ["statics", "scene.toml", "-o", "NODE"],
    ["sweep", "sw.toml", "-o", "NODE"],
    ["field", "--nx", "5", "--ny", "5", "--cells", "10", "--png", "NODE"],
    ["field", "--nx", "5", "--ny", "5", "--cells", "10", "--csv", "NODE"],
    ["mesh", "--length", "1mm", "--width", "1mm", "--grid", "4x4", "-o", "NODE"],
    ["response", "cantilever.toml", "--frequencies", "50,60", "--png", "NODE"],
    ["response", "cantilever.toml", "--frequencies", "50,60", "-o", "NODE"],
    ["convergence", "scene.toml", "--plot", "NODE"],
    ["track", "track.toml", "-o", "NODE"],
    ["mill", "mill.toml", "--png", "NODE"],
    ["merge", "NODE", "shard.h5"],
    # The outputs are checked before the run file is read (none here); the negative grid
    # bounds are option values, not options.
    ["flow", "none.h5", "--plane", "y=0", "--x", "-1mm:3mm:5", "--z", "-1mm:1mm:5", "-o", "NODE"],
    ["flow", "none.h5", "--plane", "y=0", "--x", "-1mm:3mm:5", "--z", "-1mm:1mm:5", "--png",
     "NODE"],
]


@pytest.mark.parametrize("kind", ["FIFO", "character device"])
@pytest.mark.parametrize("force", [False, True])
@pytest.mark.parametrize("args", WRITERS, ids=lambda a: " ".join(a[:2]))
def test_an_output_that_is_not_a_regular_file_is_refused(magsheet_bin, work, args, force, kind):
    for name, scene in [("cantilever", "cantilever_fig10"), ("track", "track_ut"),
                        ("mill", "mill_figS5")]:
        (work / f"{name}.toml").write_text((REPO / "scenes" / f"{scene}.toml").read_text())
    node = work / "node"
    make_node(node, kind)
    cmd = [a.replace("NODE", "node") for a in args] + (["--force"] if force else [])
    err = refused(magsheet_bin, work, *cmd, timeout=20)
    assert "node" in err and f"is a {kind}" in err and "not a regular file" in err, err
    assert node_kind(node) == kind, "the node was replaced"
    assert not list(work.glob("node.*")), "no .partial or .lock left beside the node"


@pytest.mark.parametrize("kind", ["FIFO", "character device"])
def test_statics_plot_directory_that_is_a_node_is_refused_before_the_sweep(magsheet_bin, work,
                                                                          kind):
    # Was "error: File exists (os error 17)" after the whole sweep, naming nothing.
    make_node(work / "node", kind)
    err = refused(magsheet_bin, work, "statics", "scene.toml", "--plot", "node", "--force")
    assert "--plot node: is a " + kind + ", not a directory" in err, err
    assert node_kind(work / "node") == kind


@pytest.mark.parametrize("kind", ["socket", "directory"])
def test_init_refuses_a_socket_or_a_directory(magsheet_bin, work, kind):
    node = work / "node"
    make_node(node, kind)
    err = refused(magsheet_bin, work, "init", "-o", "node", "--force")
    assert f"is a {kind}" in err, err
    assert node_kind(node) == kind


def test_track_figures_and_the_svg_twin_are_checked(magsheet_bin, work):
    (work / "track.toml").write_text((REPO / "scenes" / "track_ut.toml").read_text())
    make_node(work / "t_speed.svg", "FIFO")
    err = refused(magsheet_bin, work, "track", "track.toml", "--png", "t", "--force")
    assert "t_speed.svg" in err and "is a FIFO" in err, err
    assert node_kind(work / "t_speed.svg") == "FIFO"
    assert not (work / "t_path.png").exists()


# --- One lock per final name --------------------------------------------------------------------

# Every other spelling of a running run's output, its temporary file, lock or sidecar: the
# reserved names are refused by name, the final name (however spelt) by its lock.
RESERVED = ["out.h5.partial", "./out.h5.partial", "sub/../out.h5.partial", "ABS/out.h5.partial",
            "link/out.h5.partial", "out.h5.lock", "out.h5.xdmf", "out.h5.partial.xdmf"]
SAME_FINAL = ["./out.h5", "sub/../out.h5", "ABS/out.h5", "link/out.h5"]


def test_every_name_of_a_running_output_is_refused_and_the_run_keeps_every_frame(magsheet_bin,
                                                                                 work):
    # One writer for all twelve names (a writer each took a run of its own): 1200 periods, a few
    # seconds, still running after the refusals (checked, so the test cannot pass vacuously).
    (work / "mid.toml").write_text(scene_with_periods(1200))
    (work / "sub").mkdir()
    (work / "link").symlink_to(work)
    a = start(magsheet_bin, "run", "mid.toml", "-o", "out.h5", cwd=work)
    wait_for(work / "out.h5.partial")
    for name in RESERVED + SAME_FINAL:
        name = name.replace("ABS", str(work))
        err = refused(magsheet_bin, work, "run", "short.toml", "-o", name, "--force")
        expected = "reserved" if name.endswith((".partial", ".lock", ".xdmf")) else \
            "another process is writing"
        assert name in err and expected in err, (name, err)
    assert a.poll() is None, "the writer ended before every name was tried: lengthen it"
    out, err = a.communicate(timeout=300)
    assert a.returncode == 0, err
    assert_final_sound(work / "out.h5")
    summary = json.loads(subprocess.run([str(magsheet_bin), "inspect", "out.h5", "--json"],
                                        cwd=work, capture_output=True, text=True,
                                        check=True).stdout)
    assert summary["frame_count"] == 1200 * 10 + 1, summary  # every frame, 10 per period
    assert not (work / "out.h5.partial").exists() and not (work / "out.h5.lock").exists()


def test_reserved_suffixes_are_refused_for_text_outputs_too(magsheet_bin, work):
    for name in ("scene.toml.partial", "scene.toml.lock"):
        err = refused(magsheet_bin, work, "init", "-o", name)
        assert "reserved" in err and name in err, err
        assert not (work / name).exists()


# --- Sizes bounded before they are spent --------------------------------------------------------

@pytest.mark.parametrize("args,named", [
    (["response", "cantilever.toml", "--frequencies", "50,60", "--jobs", "100000"],
     "--jobs 100000 is more than"),
    (["sweep", "sw.toml", "--jobs", "100000"], "--jobs 100000 is more than"),
    (["response", "cantilever.toml", "--frequencies", "10:20:1000000000"],
     "--frequencies \"10:20:1000000000\": 1000000000 frequencies"),
    (["response", "cantilever.toml", "--frequencies", ",".join(["50"] * 20000)],
     "20000 frequencies"),
])
def test_thread_and_frequency_counts_are_bounded(magsheet_bin, work, args, named):
    (work / "cantilever.toml").write_text((REPO / "scenes" / "cantilever_fig10.toml").read_text())
    err = refused(magsheet_bin, work, *args, timeout=20)
    assert named in err, err


def test_track_camera_steps_are_bounded_before_the_speed_table(magsheet_bin, work):
    text = (REPO / "scenes" / "track_ut.toml").read_text()
    assert 'camera_rate = "60 Hz"' in text
    (work / "fast.toml").write_text(text.replace('camera_rate = "60 Hz"', 'camera_rate = "1e12 Hz"'))
    for cmd in (["check", "fast.toml"], ["track", "fast.toml"]):
        err = refused(magsheet_bin, work, *cmd, timeout=20)
        assert "fast.toml" in err and "`path.camera_rate`" in err and "readings" in err, err


@pytest.mark.parametrize("key,value,why", [
    # The U-T path needs 3.65 s on the unsteady fluid (README): 3.4 s ends it on its last
    # segment (3.1 s is the least the fastest speed allows, below which it is refused up front).
    ("path.max_time", "3.4 s", "path.max_time = 3.4 s reached on segment 6 of 6"),
    # A workspace around the waypoints with 1 um to spare: the corners' 0.15 mm deviation
    # leaves it.
    ("path.workspace", '[["-0.001 mm", "-0.001 mm"], ["10.001 mm", "6.001 mm"]]',
     "the swimmer left the workspace at t = "),
])
def test_track_fails_when_it_leaves_the_workspace_or_passes_max_time(magsheet_bin, work, key,
                                                                      value, why):
    (work / "track.toml").write_text((REPO / "scenes" / "track_ut.toml").read_text())
    p = subprocess.run([str(magsheet_bin), "track", "track.toml", "--set",
                        f"{key}={value}"], cwd=work, capture_output=True, text=True, timeout=120)
    assert p.returncode == 1, p.stderr
    assert why in p.stderr and "panicked" not in p.stderr, p.stderr
    assert "path completed" not in p.stdout + p.stderr


def test_mill_warns_outside_the_range_its_fluid_model_holds(magsheet_bin, work):
    # At 1 GHz the RFT swimmer (the scene's massless model) runs at omega L^2 / nu ~ 3e10: `run`
    # warned "outside Stokes flow", the mill (built on the same runs) printed its table without
    # a word.
    (work / "mill.toml").write_text((REPO / "scenes" / "mill_figS5.toml").read_text())
    p = subprocess.run([str(magsheet_bin), "mill", "mill.toml", "--set", "fluid.model=rft",
                        "--set", 'mill.frequencies=["1e9 Hz"]'], cwd=work, capture_output=True,
                       text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert "warning: 1000000000 Hz: outside Stokes flow" in p.stderr, p.stderr


def test_response_warns_outside_the_range_its_fluid_model_holds(magsheet_bin, work):
    # The cantilever (W = 0.66 mm, in water) at 40 Hz: Re_w = omega W^2 / (4 nu) = 27.4. With
    # the massless RFT that is far outside Stokes flow; with the unsteady fluid on a 1 mm blade
    # (L/W = 1.52) Sader's strip law is outside its range. `response` printed its table and
    # --json without a word on either; `run` warns the first.
    scene = (REPO / "scenes" / "cantilever_fig10.toml").read_text()
    (work / "cantilever.toml").write_text(scene)
    cases = [(["--set", "fluid.model=rft"], "40 Hz: outside Stokes flow: Re_w = omega W^2/(4 nu) = 2.737e1"),
             (["--set", "sheet.length=1 mm"], "outside the strip law's range: Sader's load on a "
              "blade needs it long against its width (L/W >> 1), here L/W = 1.52")]
    for args, said in cases:
        p = subprocess.run([str(magsheet_bin), "response", "cantilever.toml", "--set",
                            "solver.elements=8", *args, "--frequencies", "40", "--periods", "3",
                            "--json"], cwd=work, capture_output=True, text=True, timeout=120)
        assert p.returncode == 0, p.stderr
        assert f"warning: {said}" in p.stderr, p.stderr
        assert any(said in w for w in json.loads(p.stdout)["warnings"]), p.stdout
    # The shipped scene (L/W = 3.33, Re_w 27, tip amplitudes of micrometres) is inside: no
    # regime word.
    p = subprocess.run([str(magsheet_bin), "response", "cantilever.toml", "--set",
                        "solver.elements=8", "--frequencies", "40", "--periods", "3"], cwd=work,
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0 and "strip law" not in p.stderr and "Stokes" not in p.stderr, p.stderr


def test_track_with_fewer_readings_than_its_max_time_needs_is_refused(magsheet_bin, work):
    # 1e-3 Hz: one reading every 1000 s against max_time = 600 s. The controller's first command
    # ran 1000 s, past max_time and off the workspace, and the track reported "path completed".
    text = (REPO / "scenes" / "track_ut.toml").read_text()
    (work / "slow.toml").write_text(text.replace('camera_rate = "60 Hz"', 'camera_rate = "1e-3 Hz"'))
    for cmd in (["check", "slow.toml"], ["track", "slow.toml"]):
        err = refused(magsheet_bin, work, *cmd, timeout=20)
        assert "`path.camera_rate`" in err and "fewer than 10 readings" in err, err


# --- No panic from any input --------------------------------------------------------------------

EXTREMES = [0.0, 1e-300, 1e300, float("nan"), float("inf"), -1.0]
# One base scene per kind of physics the numeric keys feed: the floating RFT swimmer, the
# unsteady-fluid cantilever, the under-water sheet on its frame.
FUZZ_BASES = ["run_floating_table1.toml", "cantilever_fig10.toml", "run_underwater_clamped.toml"]


def numeric_scene_keys(magsheet_bin) -> list[tuple[str, str]]:
    """Every (section, key) whose value the scene schema types as a number (or a number with a
    unit), read from `magsheet schema`, so a new key is fuzzed without editing this list."""
    schema = json.loads(subprocess.run([str(magsheet_bin), "schema"], capture_output=True,
                                       text=True, check=True).stdout)
    keys = []
    for section, table in schema["properties"].items():
        for key, spec in table.get("properties", {}).items():
            types = [spec.get("type")] + [a.get("type") for a in spec.get("anyOf", [])]
            if "number" in types or "integer" in types:
                keys.append((section, key))
    return keys


def toml_text(scene: dict) -> str:
    def value(v):
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, (int, float)):
            return repr(v)
        return json.dumps(v)
    return "\n".join(f"[{t}]\n" + "".join(f"{k} = {value(v)}\n" for k, v in keys.items())
                     for t, keys in scene.items())


def fuzzed_scenes(magsheet_bin):
    """(name, text) of every base scene with one numeric key set to one extreme value, the run
    kept short: 8 elements, a fifth of a period (3 frames), unless the key fuzzed is that one."""
    import tomllib
    keys = numeric_scene_keys(magsheet_bin)
    assert len(keys) > 30 and ("environment", "fluid_density") in keys, keys
    for base in FUZZ_BASES:
        scene = tomllib.loads((REPO / "scenes" / base).read_text())
        if base == "run_floating_table1.toml":
            scene["fluid"]["model"] = "rft"   # the massless swimmer; the cantilever is unsteady
        solver = scene.setdefault("solver", {})
        solver.update(elements=8, periods=0.2, frames_per_period=3)
        for section, key in keys:
            for v in EXTREMES:
                s = json.loads(json.dumps(scene))
                s.setdefault(section, {})[key] = as_integer(v) if key in INTEGER_KEYS else v
                yield f"{base}:{section}.{key}={v!r}", toml_text(s)


INTEGER_KEYS = {"elements", "frames_per_period", "angles", "max_order", "seed", "speed_levels"}


def as_integer(v: float):
    """An integer key's extreme: 0, -1 and the largest TOML integer for 1e300; the rest stay
    floats (a type error the scene reader must name)."""
    if v in (0.0, -1.0):
        return int(v)
    return 2**63 - 1 if v == 1e300 else v


def no_panic(magsheet_bin, cwd, name, *args, timeout):
    """None when the command ended without a panic and, refused, named the fuzzed key (its bare
    name at least: a refusal for another key it conflicts with names that one and this one,
    "`boundary.frame_span` ... longer than the sheet (length ...)"); else what went wrong."""
    try:
        p = subprocess.run([str(magsheet_bin), *args], cwd=cwd, capture_output=True, text=True,
                           timeout=timeout)
    except subprocess.TimeoutExpired:
        return f"{name}: {' '.join(args[:1])} still running after {timeout} s"
    if p.returncode == 101 or "panicked" in p.stderr:
        return f"{name}: {args[0]} exit {p.returncode}: {p.stderr.strip().splitlines()[:2]}"
    key = name.partition(":")[2].partition("=")[0].partition(".")[2]
    if args[0] == "check" and p.returncode != 0 and key not in p.stderr:
        return f"{name}: check refused it without naming `{key}`: {p.stderr.strip()[:200]}"
    return None


# The unsteady cantilever's runs take about a second each even at a fifth of a period (its
# memory kernel and stiff start-up), so on that base only the keys of the sections it feeds the
# water's load from are run; every case is checked, and both other bases run every case.
SLOW_BASE_RUN_SECTIONS = {"cantilever_fig10.toml": ("environment.", "fluid.")}


def runs_case(name: str) -> bool:
    base, _, key = name.partition(":")
    sections = SLOW_BASE_RUN_SECTIONS.get(base)
    return sections is None or key.startswith(sections)


def test_extreme_values_of_every_numeric_key_never_panic(magsheet_bin, tmp_path):
    """`check` on every (base scene, key, extreme); `run` on the same set but the slow base's
    other sections (each run a fifth of a period on 8 elements, refused at once or done in about
    a second). No exit 101, no "panicked", none still running after 20 s, and every refusal of
    `check` names the key."""
    from concurrent.futures import ThreadPoolExecutor
    cases = list(fuzzed_scenes(magsheet_bin))
    for i, (_, text) in enumerate(cases):
        (tmp_path / f"f{i}.toml").write_text(text)

    def one(i):
        name = cases[i][0]
        return (no_panic(magsheet_bin, tmp_path, name, "check", f"f{i}.toml", timeout=20)
                or (runs_case(name)
                    and no_panic(magsheet_bin, tmp_path, name, "run", f"f{i}.toml", timeout=20)))
    with ThreadPoolExecutor(max_workers=2) as pool:
        faults = [f for f in pool.map(one, range(len(cases))) if f]
    assert not faults, f"{len(faults)} of {len(cases)} cases:\n" + "\n".join(faults)


@pytest.mark.parametrize("old,new,named", [
    ('medium = "submerged"', 'medium = "submerged"\nfluid_density = 1e300',
     "`environment.fluid_density"),
    ('model = "unsteady"', 'model = "unsteady"\nband = [1e-300, 1e300]', "`fluid.band`"),
    ('width = "0.66 mm"', "width = 1e-300", "sheet.width"),
])
def test_unsteady_fluid_keys_out_of_range_are_refused_with_the_key(magsheet_bin, work, old, new,
                                                                   named):
    # Panicked before: "Matrix slicing out of bounds" (1e300), "capacity overflow" (the band),
    # "bessel_k_scaled needs Re z > 0" (a zero frequency Reynolds number).
    text = (REPO / "scenes" / "cantilever_fig10.toml").read_text()
    assert old in text
    (work / "u.toml").write_text(text.replace(old, new, 1))
    err = refused(magsheet_bin, work, "run", "u.toml", "--set", "solver.periods=0.2")
    assert "u.toml" in err and named in err and 'model = "unsteady"' in err, err
