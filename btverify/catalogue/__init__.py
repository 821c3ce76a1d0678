"""The builtin node table of BehaviorTree.CPP, for each format version: one source of truth.

The tables are data, beside this module:

* `builtins_v4.json`: BT.CPP 4.8.2, recorded from the factory manifests of the real engine
  (behaviortreepy 0.1.4); `tests/test_catalogue.py` checks it entry by entry against that
  recording.
* `builtins_v3.json`: BT.CPP 3.8, hand-written from its `src/bt_factory.cpp` registrations
  and each node's `providedPorts()`. It also holds `legacy_ids` (IDs older 3.x releases
  registered and 3.8 no longer does, such as the `RetryUntilSuccesful` misspelling) and
  `port_renames` (v3 port names and what v4 calls them).

A v3-only ID names its v4 successor in `replaced_by` (SequenceStar -> SequenceWithMemory,
SubTreePlus -> SubTree, BlackboardCheckInt -> Precondition, ...).

Children counts (`min_children`, `max_children`) count children of the *instantiated*
node: leaves 0, decorators 1, a SubTree 1 (the root of the tree it refers to; in the XML
a `<SubTree>` element has no child elements), controls at least 1, IfThenElse and
WhileDoElse 2 or 3, SwitchN exactly N+1. `max_children` None means unbounded.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from functools import cache
from importlib import resources
from types import MappingProxyType
from typing import Mapping

from btverify.document import NodeKind

FORMAT_VERSIONS = (3, 4)


@dataclass(frozen=True)
class PortSpec:
    """A port a builtin declares in `providedPorts()`.

    `direction` is "input", "output" or "inout"; `type` is the C++ type BT.CPP reports
    (None when the port is untyped); `default` is the default value as a string, None
    when there is none. `required`: an input or inout port with no default that the
    node's `tick()` cannot do without (BT.CPP itself has no such flag; the data marks
    the ports a node reads only if present, such as Switch cases, `"optional": true`).
    """

    name: str
    direction: str
    type: str | None
    default: str | None
    description: str
    required: bool = False


@dataclass(frozen=True)
class BuiltinSpec:
    """One builtin node type of one BT.CPP version.

    `versions` is every format version in which this ID is builtin; `replaced_by` is the
    v4 ID for a v3-only ID (None otherwise); `source` the BT.CPP source file whose
    behaviour the node follows.
    """

    id: str
    kind: NodeKind
    ports: tuple[PortSpec, ...]
    min_children: int
    max_children: int | None
    versions: frozenset[int]
    replaced_by: str | None
    source: str


def builtin(node_id: str, version: int) -> BuiltinSpec | None:
    """The builtin `node_id` of format `version`, or None if it is not builtin there."""
    return builtins(version).get(node_id)


def builtins(version: int) -> Mapping[str, BuiltinSpec]:
    """Every builtin of format `version` (3 or 4), by ID."""
    if version not in FORMAT_VERSIONS:
        raise ValueError(f"unknown BT.CPP format version {version!r}; expected 3 or 4")
    return _tables()[version]


def port(spec: BuiltinSpec, name: str) -> PortSpec | None:
    """The port `name` of `spec`, or None if it declares no such port."""
    for candidate in spec.ports:
        if candidate.name == name:
            return candidate
    return None


def replacement(node_id: str) -> str | None:
    """The v4 ID that replaces a v3-only or legacy v3 ID, else None."""
    spec = builtin(node_id, 3)
    if spec is not None and spec.replaced_by is not None:
        return spec.replaced_by
    return _v3_data()["legacy_ids"].get(node_id)


def renamed_port(node_id: str, port_name: str) -> str | None:
    """What v4 calls the v3 port `port_name` of `node_id`, else None."""
    return _v3_data()["port_renames"].get(node_id, {}).get(port_name)


@cache
def _raw(version: int) -> dict:
    text = resources.files(__package__).joinpath(f"builtins_v{version}.json").read_text(
        encoding="utf-8")
    return json.loads(text)


def _v3_data() -> dict:
    return _raw(3)


def _port(entry: dict) -> PortSpec:
    required = (entry["direction"] in ("input", "inout") and "default" not in entry
                and not entry.get("optional", False))
    return PortSpec(name=entry["name"], direction=entry["direction"], type=entry.get("type"),
                    default=entry.get("default"), description=entry.get("description", ""),
                    required=required)


@cache
def _tables() -> dict[int, Mapping[str, BuiltinSpec]]:
    ids_by_version = {v: {n["id"] for n in _raw(v)["nodes"]} for v in FORMAT_VERSIONS}
    tables = {}
    for version in FORMAT_VERSIONS:
        table = {}
        for entry in _raw(version)["nodes"]:
            low, high = entry["children"]
            table[entry["id"]] = BuiltinSpec(
                id=entry["id"],
                kind=NodeKind(entry["kind"]),
                ports=tuple(_port(p) for p in entry["ports"]),
                min_children=low,
                max_children=high,
                versions=frozenset(v for v in FORMAT_VERSIONS
                                   if entry["id"] in ids_by_version[v]),
                replaced_by=entry.get("replaced_by"),
                source=entry["source"],
            )
        tables[version] = MappingProxyType(table)
    return tables
