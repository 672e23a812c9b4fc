"""Shared pytest fixtures for magsheet's validation suite.

* ``magsheet_bin``: path of the magsheet binary. Taken from the environment variable
  ``MAGSHEET_BIN``; otherwise ``<repo>/target/release/magsheet``, else
  ``<repo>/target/debug/magsheet``. A missing binary is a test FAILURE with a message saying how
  to build it, never a silent skip.
* ``run_magsheet``: runs the binary with arguments, fails with its stderr when it exits non-zero,
  and returns the parsed JSON of stdout when asked.
* ``report``: ``report(name, error, tolerance)`` records a measured error. Every recorded error is
  printed in the terminal summary ("validation errors"), so the numbers appear even under
  ``pytest -q`` (where ordinary prints are captured).
"""

from __future__ import annotations

import json
import os
import subprocess
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent

_MEASURED: list[tuple[str, str, float, float]] = []


def _find_binary() -> Path:
    env = os.environ.get("MAGSHEET_BIN")
    if env:
        path = Path(env)
        if not path.is_file():
            pytest.fail(f"MAGSHEET_BIN={env} does not exist: build it with "
                        f"`cargo build --release --bin magsheet`", pytrace=False)
        return path
    for profile in ("release", "debug"):
        path = REPO / "target" / profile / "magsheet"
        if path.is_file():
            return path
    pytest.fail("magsheet binary not found: set MAGSHEET_BIN or run "
                "`cargo build --release --bin magsheet` (looked in target/release and target/debug)",
                pytrace=False)


@pytest.fixture(scope="session")
def magsheet_bin() -> Path:
    return _find_binary()


@pytest.fixture
def run_magsheet(magsheet_bin):
    def run(*args, parse_json: bool = True, timeout: float = 600.0):
        cmd = [str(magsheet_bin), *map(str, args)]
        proc = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout)
        if proc.returncode != 0:
            pytest.fail(f"`{' '.join(cmd)}` exited {proc.returncode}\nstderr:\n{proc.stderr}",
                        pytrace=False)
        if not parse_json:
            return proc.stdout
        try:
            return json.loads(proc.stdout)
        except json.JSONDecodeError as exc:
            pytest.fail(f"`{' '.join(cmd)}` printed no valid JSON ({exc}):\n{proc.stdout[:2000]}",
                        pytrace=False)
    return run


@pytest.fixture
def report(request):
    def record(name: str, error: float, tolerance: float) -> float:
        line = f"{request.node.nodeid}: {name}: error {error:.3e} (tolerance {tolerance:.1e})"
        print(line)
        _MEASURED.append((request.node.nodeid, name, float(error), float(tolerance)))
        return error
    return record


def pytest_terminal_summary(terminalreporter):
    if not _MEASURED:
        return
    terminalreporter.section("validation errors")
    for nodeid, name, err, tol in _MEASURED:
        flag = "ok " if err <= tol else "BAD"
        terminalreporter.write_line(f"{flag} {err:.3e} <= {tol:.1e}  {name}  [{nodeid}]")
