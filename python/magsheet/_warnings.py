"""Warnings of magsheet: what the CLI prints as ``warning: ...`` for a run, raised with
:func:`warnings.warn` as a :class:`MagsheetWarning` (one subclass per kind) and kept in the
result's ``warnings`` list.

The library hands its warnings over as text; :func:`warning_class` files each under its kind by
the phrase its producer writes (the table :data:`KINDS`; a message no phrase matches is a plain
:class:`MagsheetWarning`, so none is lost), and :func:`python_spelling` rewrites the scene-file
and command-line spellings in it into the Python ones: ``[fluid] model = "unsteady"`` becomes
``with_(**{"fluid.model": "unsteady"})``, ``[solver] periods`` becomes ``"solver.periods"``,
``--force`` becomes ``force=True``.
"""
from __future__ import annotations

import re
import warnings
from typing import Iterable, List, Sequence, Tuple, Type


class MagsheetWarning(UserWarning):
    """Base class of magsheet's warnings."""


class UnitsWarning(MagsheetWarning):
    """A plain number read in SI units lies outside the key's plausible range (``9`` for
    ``field.magnitude`` is 9 T: did you mean ``"9 mT"``?)."""


class RegimeWarning(MagsheetWarning):
    """The run is outside the range of its physics: outside Stokes flow without the water's
    inertia, rod inertia without the water's, RFT coefficients of a stubby body, Sader's strip
    law on a short blade or a large amplitude."""


class PeriodicityWarning(MagsheetWarning):
    """The motion did not become periodic within the periods run: the last period, which the
    summary reports, still carries the start-up transient."""


class FitQualityWarning(MagsheetWarning):
    """A fit the model rests on is poor: the unsteady fluid's memory kernel, a resonance fit."""


class SolverWarning(MagsheetWarning):
    """The solver's settings or its start: a tolerance below round-off, consistent initial
    conditions solved directly, the Stokeslet surface coarser than the rod."""


#: (phrase, class): the first phrase contained in a message decides its kind.
KINDS: Sequence[Tuple[str, Type[MagsheetWarning]]] = (
    ("(a plain number is SI)", UnitsWarning),
    ("outside Stokes flow", RegimeWarning),
    ("outside the strip law's range", RegimeWarning),
    ("moves the sheet's mass but not the water's", RegimeWarning),
    ("coefficients are outside their range", RegimeWarning),
    ("not periodic", PeriodicityWarning),
    ("memory kernel fits", FitQualityWarning),
    ("fitted resonance", FitQualityWarning),
    ("below round-off", SolverWarning),
    ("IDACalcIC", SolverWarning),
    ("rod nodes but the Stokeslet surface", SolverWarning),
)


def warning_class(message: str) -> Type[MagsheetWarning]:
    """The kind of a library warning (:data:`KINDS`), :class:`MagsheetWarning` when unknown."""
    for phrase, cls in KINDS:
        if phrase in message:
            return cls
    return MagsheetWarning


_SET = re.compile(r'\[(\w+)\] (\w+) = ("[^"]*"|[^\s,;)]+)')
_KEY = re.compile(r"\[(\w+)\] (\w+)")
_FLAGS = (("--force", "force=True"),
          ("run more periods", 'run more periods (with_(**{"solver.periods": ...}))'))


def python_spelling(message: str) -> str:
    """``message`` with the scene-file and CLI spellings replaced by the Python API's."""
    python_value = {"true": "True", "false": "False"}
    text = _SET.sub(
        lambda m: f'with_(**{{"{m[1]}.{m[2]}": {python_value.get(m[3], m[3])}}})', message)
    text = _KEY.sub(lambda m: f'"{m[1]}.{m[2]}"', text)
    for cli, python in _FLAGS:
        text = text.replace(cli, python)
    return text


def emit(messages: Iterable[str], stacklevel: int = 3) -> List[str]:
    """Raises each message (in Python's spelling) as its kind of :class:`MagsheetWarning` and
    returns them, in order, without repeats."""
    out: List[str] = []
    for message in messages:
        text = python_spelling(message)
        if text in out:
            continue
        out.append(text)
        warnings.warn(text, warning_class(text), stacklevel=stacklevel)
    return out


for _cls in (MagsheetWarning, UnitsWarning, RegimeWarning, PeriodicityWarning,
             FitQualityWarning, SolverWarning):
    _cls.__module__ = "magsheet"
