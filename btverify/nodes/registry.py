"""Which `NodeType` declares a node: the one resolver every consumer uses.

A node of a file of BT.CPP format `version` is declared, first match wins, by

1. a BehaviorTree.CPP builtin of that version (`btcpp48` / `btcpp38`, with the legacy
   v3 IDs), which no `<TreeNodesModel>` can redefine (BT.CPP refuses to register a
   builtin ID twice);
2. a node of an extension pack of that version (`nav2` for format 4, `nav2_humble` for
   format 3), unless the file's `<TreeNodesModel>` declares that ID with another kind:
   then it is the team's own node of the same name, not the pack's.

Anything else is a custom node, declared (if at all) by its `<TreeNodesModel>` entry.
The executor is BT.CPP 4.8.2 (`engine_type`): its builtins are those of 4.8 whatever the
file's format, while extension packs follow the file's format (a v3 file is a Humble
tree).
"""

from __future__ import annotations

from typing import Callable, Mapping

from btverify.document import NodeKind, NodeModel
from btverify.nodes import btcpp, nav2
from btverify.nodes.types import NodeType

FORMAT_VERSIONS = btcpp.FORMAT_VERSIONS


def builtins(version: int) -> Mapping[str, NodeType]:
    """The BT.CPP builtins of format `version` (3 or 4), by ID."""
    if version not in FORMAT_VERSIONS:
        raise ValueError(f"unknown BT.CPP format version {version!r}; expected 3 or 4")
    return btcpp.pack(version)


def builtin(node_id: str, version: int) -> NodeType | None:
    """The BT.CPP builtin `node_id` of format `version`, or None."""
    return builtins(version).get(node_id)


def extension_packs(version: int) -> tuple[Mapping[str, NodeType], ...]:
    """The non-BT.CPP packs that apply to files of format `version`."""
    return (nav2.pack(version),)


PACKS: Mapping[str, Callable[[], Mapping[str, NodeType]]] = {
    "btcpp48": lambda: btcpp.pack(4), "btcpp38": lambda: btcpp.pack(3),
    "nav2": lambda: nav2.pack(4), "nav2_humble": lambda: nav2.pack(3),
}
"""Every pack by name (a function returning its table, built on first use)."""


def pack(name: str) -> Mapping[str, NodeType]:
    """The pack called `name` (one of `PACKS`), by ID."""
    return PACKS[name]()


def resolve(node_id: str, version: int,
            models: Mapping[str, NodeModel] | None = None) -> NodeType | None:
    """The `NodeType` that declares `node_id` in a file of format `version` whose
    `<TreeNodesModel>` entries are `models`; None for a custom node."""
    found = builtin(node_id, version)
    if found is None and version == 3:
        found = btcpp.legacy_aliases().get(node_id)
    return found if found is not None else _extension(node_id, version, models)


def engine_type(node_id: str, version: int,
                models: Mapping[str, NodeModel] | None = None) -> NodeType | None:
    """What the reference executor (BT.CPP 4.8.2) builds for `node_id` in a file of
    format `version`: a 4.8 builtin; in a v3 file, a v3-only ID runs as its v4
    successor (SequenceStar as SequenceWithMemory), as the compiler models it; else an
    extension pack node of that format."""
    found = builtin(node_id, 4)
    if found is None and version == 3:
        found = builtin(node_id, 3) or btcpp.legacy_aliases().get(node_id)
    return found if found is not None else _extension(node_id, version, models)


def _extension(node_id: str, version: int,
               models: Mapping[str, NodeModel] | None) -> NodeType | None:
    model = (models or {}).get(node_id)
    for table in extension_packs(version):
        found = table.get(node_id)
        if found is not None and (model is None or model.kind is found.kind
                                  or model.kind is NodeKind.SUBTREE):
            return found
    return None


def behaviour_targets(node_id: str) -> tuple[NodeType, ...]:
    """Every entry of every pack a spec's `behaves_as = "node_id"` may mean (one per pack
    that has the ID with semantics; which one applies depends on the tree's format,
    `behaviour_target`)."""
    found = [table[node_id] for name in PACKS for table in (pack(name),)
             if node_id in table]
    if not found and node_id in btcpp.legacy_aliases():
        found = [btcpp.legacy_aliases()[node_id]]
    return tuple(entry for entry in found if _behaviour(entry))


def behaviour_names() -> tuple[str, ...]:
    """The IDs `behaves_as` may name, sorted."""
    return tuple(sorted({node_id for name in PACKS for node_id, entry in pack(name).items()
                         if _behaviour(entry)}))


def behaviour_target(node_id: str, version: int) -> NodeType | None:
    """The entry `behaves_as = "node_id"` means in a file of format `version`: a BT.CPP
    builtin of that version, else a node of its extension packs."""
    found = resolve(node_id, version)
    return found if found is not None and _behaviour(found) else None


def _behaviour(entry: NodeType) -> bool:
    """Whether a custom node may take this entry's semantics: a node kind with a compiler
    model (not a SubTree, which names a tree rather than a behaviour)."""
    return entry.compiler is not None and entry.kind is not NodeKind.SUBTREE
