"""Type stub of magsheet's compiled extension (python/src/lib.rs). Use the wrappers in
``magsheet`` (``magsheet.Scene``, ``magsheet.run``, ...); these are their thin Rust ends."""
from typing import Any, Dict, List, Optional, Sequence, Tuple

__version__: str

class Scene:
    """A validated scene (SI units inside)."""
    @staticmethod
    def from_text(text: str, origin: str) -> Scene: ...
    @staticmethod
    def from_file(path: str) -> Scene: ...
    @staticmethod
    def from_values(pairs: Sequence[Tuple[str, Any]], origin: str) -> Scene: ...
    @staticmethod
    def builtin_default() -> Scene: ...
    def with_values(self, pairs: Sequence[Tuple[str, Any]]) -> Scene: ...
    def to_toml(self) -> str: ...
    def resolved_json(self) -> str: ...
    @property
    def origin(self) -> str: ...
    @property
    def ignored_keys(self) -> List[str]: ...
    @property
    def warnings(self) -> List[str]:
        """The scene's warnings (plain numbers outside a key's plausible range), each
        prefixed with the scene's origin."""
        ...

def run(scene: Scene, output: Optional[str], force: bool, command_line: str,
        progress: bool) -> Dict[str, Any]:
    """Keys: summary (JSON text, its own "warnings" inside), warnings (of the setup), frames,
    nodes, and float64 bytes time, field_angle, x, z, theta (frames x nodes, row-major), s,
    node_vx, node_vz (frames x nodes), centroid_x, centroid_z, centroid_vx, centroid_vz
    (frames) and, for a sheet on a fixed frame, frame_force_x, frame_force_z (frames)."""
    ...

def statics(scene: Scene, output: Optional[str], force: bool, command_line: str) -> str:
    """The ``magsheet statics --json --shapes`` text."""
    ...

def sweep(scene: Scene, grid: Sequence[Tuple[str, Sequence[Any]]], jobs: int) -> str:
    """JSON array of the points' outcomes, in index order."""
    ...

def quantity_si(key: str, value: Any) -> Optional[Tuple[float, str]]:
    """A swept value of the dotted key in SI units and the unit's symbol ("" for a count);
    None for a key that is not a quantity or count, or a value that does not parse."""
    ...
