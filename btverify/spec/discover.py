"""Which spec file belongs to a tree.

`find_spec(tree_path, explicit)` follows the order of `docs/spec-format.md`:

1. `explicit` (the `--spec` option), if given;
2. the nearest `pyproject.toml` above the tree whose `[tool.btverify] specs` table maps
   the tree (path relative to that `pyproject.toml`) to a spec;
3. `properties/<tree stem>.toml` in the tree's directory or any directory above it, up
   to the project root (the first directory holding `pyproject.toml` or `.git`).

No spec found is an `InputError` that lists where btverify looked.
"""

from __future__ import annotations

import os
import tomllib

from btverify.errors import InputError
from btverify.spec.positions import locate
from btverify.userfile import read_bytes


def find_spec(tree_path: str, explicit: str | None = None) -> str:
    """The path of the spec for the tree at `tree_path`."""
    if explicit is not None:
        if not os.path.isfile(explicit):
            raise InputError(f"spec file not found: {explicit}", hint="check the --spec path")
        return explicit
    tree = os.path.abspath(tree_path)
    looked: list[str] = []
    for directory in _ancestors(os.path.dirname(tree)):
        pyproject = os.path.join(directory, "pyproject.toml")
        if os.path.isfile(pyproject):
            mapped = _mapped_spec(pyproject, tree)
            if mapped is not None:
                return mapped
            looked.append(f"{pyproject} [tool.btverify] specs")
            break
    stem = os.path.splitext(os.path.basename(tree))[0]
    for directory in _ancestors(os.path.dirname(tree)):
        candidate = os.path.join(directory, "properties", f"{stem}.toml")
        if os.path.isfile(candidate):
            return os.path.relpath(candidate)
        looked.append(candidate)
        if _is_project_root(directory):
            break
    raise InputError(f"no spec found for {tree_path}",
                     hint="give one with --spec FILE; looked in: " + ", ".join(looked))


def _ancestors(directory: str):
    while True:
        yield directory
        parent = os.path.dirname(directory)
        if parent == directory:
            return
        directory = parent


def _is_project_root(directory: str) -> bool:
    return any(os.path.exists(os.path.join(directory, marker))
               for marker in ("pyproject.toml", ".git"))


def _mapped_spec(pyproject: str, tree: str) -> str | None:
    """The spec `pyproject`'s `[tool.btverify] specs` maps `tree` to, if any."""
    try:
        text = read_bytes(pyproject, "pyproject.toml").decode("utf-8")
        data = tomllib.loads(text)
    except (InputError, UnicodeDecodeError, tomllib.TOMLDecodeError, RecursionError,
            ValueError):
        return None  # not ours to judge: only a usable btverify table counts
    tool = data.get("tool")
    if not isinstance(tool, dict) or "btverify" not in tool:
        return None
    positions = locate(text, pyproject)
    table = tool["btverify"]
    if not isinstance(table, dict):
        raise InputError(f"[tool.btverify] must be a table, found {_kind(table)}",
                         positions.value(("tool", "btverify")),
                         hint="write [tool.btverify] then specs = { \"tree.xml\" = "
                              "\"spec.toml\" }")
    specs = table.get("specs")
    if specs is None:
        return None
    if not isinstance(specs, dict):
        raise InputError(f"[tool.btverify] specs must be a table from tree files to spec "
                         f"files, found {_kind(specs)}",
                         positions.value(("tool", "btverify", "specs")),
                         hint="write specs = { \"trees/a.xml\" = \"properties/a.toml\" }")
    root = os.path.dirname(pyproject)
    for tree_key, spec in specs.items():
        if os.path.normpath(os.path.join(root, tree_key)) == tree:
            where = positions.value(("tool", "btverify", "specs", tree_key))
            if not isinstance(spec, str):
                raise InputError(f"[tool.btverify] specs: the spec of {tree_key} must be "
                                 "a file name", where)
            path = os.path.join(root, spec)
            if not os.path.isfile(path):
                raise InputError(f"spec file not found: {path}", where,
                                 hint=f"[tool.btverify] specs maps {tree_key} to it")
            return os.path.relpath(path)
    return None


def _kind(value: object) -> str:
    names = {bool: "a boolean", int: "an integer", float: "a number", str: "a string",
             list: "an array"}
    return names.get(type(value), type(value).__name__)
