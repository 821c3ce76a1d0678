"""The builtin node table of BehaviorTree.CPP, for each format version.

The entries are the `NodeType`s of the registry's BT.CPP packs (`btverify.nodes`); this
module keeps the questions only BT.CPP's own history answers (replacements of v3 IDs,
renamed ports). The tables are data, beside this module:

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

from btverify.nodes import btcpp
from btverify.nodes.registry import FORMAT_VERSIONS, builtin, builtins
from btverify.document import PortDeclaration
from btverify.nodes.types import NodeType

BuiltinSpec = NodeType
"""A builtin is the registry's record of its kind."""

__all__ = ["FORMAT_VERSIONS", "BuiltinSpec", "builtin", "builtins", "port",
           "replacement", "renamed_port"]


def port(spec: NodeType, name: str) -> PortDeclaration | None:
    """The port `name` of `spec`, or None if it declares no such port."""
    return spec.port(name)


def replacement(node_id: str) -> str | None:
    """The v4 ID that replaces a v3-only or legacy v3 ID, else None."""
    spec = builtin(node_id, 3)
    if spec is not None and spec.replaced_by is not None:
        return spec.replaced_by
    return btcpp.data(3)["legacy_ids"].get(node_id)


def renamed_port(node_id: str, port_name: str) -> str | None:
    """What v4 calls the v3 port `port_name` of `node_id`, else None."""
    return btcpp.data(3)["port_renames"].get(node_id, {}).get(port_name)
