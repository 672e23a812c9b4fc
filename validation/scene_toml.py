"""Writing a scene back to TOML: the dict ``tomllib`` reads from a scene file (values with units
stay the strings they were, "4.59 mm"), one ``[table]`` per key, for scripts that vary a shipped
scene and run it."""

from __future__ import annotations


def toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (int, float)):
        return repr(v)
    return '"' + str(v).replace('"', '\\"') + '"'


def dumps(scene: dict) -> str:
    lines = []
    for table, keys in scene.items():
        lines.append(f"[{table}]")
        lines += [f"{k} = {toml_value(v)}" for k, v in keys.items()]
        lines.append("")
    return "\n".join(lines)
