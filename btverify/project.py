"""A project's btverify settings for its trees: the `[tool.btverify]` table of the
nearest `pyproject.toml` above a tree, and what the command line adds to it.

Keys read here (paths relative to the `pyproject.toml`):

* `models = ["palette.xml", ...]`: `<TreeNodesModel>` palettes (Nav2's
  `nav2_tree_nodes.xml`, a Groot palette) whose node models every tree of the project
  gets, as if its file included them (`--models FILE`);
* `search_path = ["objectives", ...]`: folders holding the files that define SubTrees
  a tree uses but neither defines nor includes (MoveIt Pro's objectives folders;
  `--search-path DIR`);
* `lint = { ignore = ["rule-id", ...] }`: lint rules whose findings are suppressed for
  every tree of the project (`btverify.lint.suppress`).

`specs`, `trees` and `properties` of the same table are read by `btverify.spec.discover`
and `btverify.batch`. A setting of the wrong type is an `InputError` at its place in
the `pyproject.toml`; a file or folder that does not exist is one too.
"""

from __future__ import annotations

import os
import tomllib
from dataclasses import dataclass

from btverify.errors import InputError
from btverify.spec.positions import locate
from btverify.userfile import read_bytes


@dataclass(frozen=True)
class TreeSources:
    """Where a tree's node models and SubTrees come from besides its own file and its
    includes: palette files (`models`) and SubTree folders (`search_path`), earlier
    ones first."""

    models: tuple[str, ...] = ()
    search_path: tuple[str, ...] = ()


@dataclass(frozen=True)
class Settings:
    """The `[tool.btverify]` settings that apply to one tree; `pyproject` None when no
    `pyproject.toml` above the tree has the table."""

    sources: TreeSources = TreeSources()
    lint_ignore: tuple[str, ...] = ()
    pyproject: str | None = None


def settings_for(tree_path: str) -> Settings:
    """The settings of the nearest `pyproject.toml` above `tree_path` (none: empty)."""
    pyproject = _nearest_pyproject(os.path.dirname(os.path.abspath(tree_path)))
    return Settings() if pyproject is None else _read(pyproject)


def sources_for(tree_path: str, models: tuple[str, ...] = (),
                search_path: tuple[str, ...] = ()) -> TreeSources:
    """The command line's `models` and `search_path` (checked to exist), then the
    project's, for the tree at `tree_path`."""
    for path in models:
        if not os.path.isfile(path):
            raise InputError(f"palette file not found: {path}",
                             hint="--models names a file with a <TreeNodesModel>")
    for path in search_path:
        if not os.path.isdir(path):
            raise InputError(f"search-path folder not found: {path}",
                             hint="--search-path names a folder of tree files")
    project = settings_for(tree_path).sources
    return TreeSources(tuple(dict.fromkeys(models + project.models)),
                       tuple(dict.fromkeys(search_path + project.search_path)))


def _nearest_pyproject(directory: str) -> str | None:
    while True:
        candidate = os.path.join(directory, "pyproject.toml")
        if os.path.isfile(candidate):
            return candidate
        parent = os.path.dirname(directory)
        if parent == directory:
            return None
        directory = parent


def _read(pyproject: str) -> Settings:
    try:
        text = read_bytes(pyproject, "pyproject.toml").decode("utf-8")
        data = tomllib.loads(text)
    except (InputError, UnicodeDecodeError, tomllib.TOMLDecodeError, RecursionError,
            ValueError):
        return Settings()  # not ours to judge: only a usable btverify table counts
    table = data.get("tool", {}).get("btverify") if isinstance(data.get("tool"), dict) \
        else None
    if not isinstance(table, dict):
        return Settings()
    reader = _Table(pyproject, text, table)
    sources = TreeSources(reader.paths("models", os.path.isfile, "palette file"),
                          reader.paths("search_path", os.path.isdir, "search-path folder"))
    return Settings(sources, reader.lint_ignore(), pyproject)


class _Table:
    """Typed access to `[tool.btverify]`, errors at the key's place."""

    def __init__(self, pyproject: str, text: str, table: dict):
        self.pyproject = pyproject
        self.text = text
        self.table = table
        self.root = os.path.dirname(pyproject)

    def where(self, *path):
        return locate(self.text, self.pyproject).value(("tool", "btverify") + path)

    def strings(self, value, path: tuple, example: str) -> tuple[str, ...]:
        if not isinstance(value, list) or not all(isinstance(v, str) for v in value):
            raise InputError(f"[tool.btverify] {'.'.join(path)} must be an array of "
                             "strings", self.where(*path), hint=f"write {example}")
        return tuple(value)

    def paths(self, key: str, exists, what: str) -> tuple[str, ...]:
        if key not in self.table:
            return ()
        found = []
        for index, relative in enumerate(self.strings(self.table[key], (key,),
                                                      f'{key} = ["path", ...]')):
            path = os.path.normpath(os.path.join(self.root, relative))
            if not exists(path):
                raise InputError(f"{what} not found: {path}", self.where(key, index),
                                 hint=f"[tool.btverify] {key} is relative to "
                                      f"{self.pyproject}")
            found.append(path)
        return tuple(found)

    def lint_ignore(self) -> tuple[str, ...]:
        section = self.table.get("lint")
        if section is None:
            return ()
        if not isinstance(section, dict):
            raise InputError("[tool.btverify] lint must be a table", self.where("lint"),
                             hint='write lint = { ignore = ["rule-id"] }')
        if "ignore" not in section:
            return ()
        return self.strings(section["ignore"], ("lint", "ignore"),
                            'ignore = ["missing-port"]')
