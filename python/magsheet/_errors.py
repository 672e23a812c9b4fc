"""Exceptions of magsheet. Each carries the library's message, which names the key and the file
(or the scene's origin) concerned."""


class MagsheetError(Exception):
    """Base class of magsheet's errors."""


class SceneError(MagsheetError, ValueError):
    """A scene (or a sweep grid) that cannot be used: unknown key, missing key, wrong unit,
    wrong type, unphysical value, physics the dynamics does not have."""


class RunError(MagsheetError, RuntimeError):
    """A solve that failed: IDA gave up, Newton diverged, a run too short to summarize."""


class Cancelled(RunError):
    """A solve stopped by a cancellation: ``Simulation.cancel()``, or Ctrl-C reaching a run in
    another thread than the main one (the main thread's own solve raises KeyboardInterrupt)."""


class OutputError(MagsheetError, OSError):
    """A result file that cannot be written (it exists: pass ``force=True``) or read."""


for _cls in (MagsheetError, SceneError, RunError, Cancelled, OutputError):
    _cls.__module__ = "magsheet"
