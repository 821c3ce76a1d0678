"""The node registry: one immutable `NodeType` per node kind, grouped in packs.

Packs: `btcpp48` (BT.CPP 4.8.2 builtins) and `btcpp38` (BT.CPP 3.8, v3-only IDs as
aliases of their v4 successors), in `btverify.nodes.btcpp`; `nav2` (Nav2 main, BT.CPP 4)
and `nav2_humble` (Nav2 Humble, BT.CPP 3.8), in `btverify.nodes.nav2`. Everything that
needs to know what a node kind is (expansion, the executor's builder, the compiler,
lint, `btverify tree`) asks `resolve`; adding a node kind is one entry in a pack and its
two implementation files (an executor class, a compiler model).
"""

from btverify.nodes.registry import (
    PACKS, behaviour_names, behaviour_target, behaviour_targets, builtin, builtins,
    engine_type, extension_packs, pack, resolve,
)
from btverify.nodes.types import Implementation, NodeType, Skipping

__all__ = ["PACKS", "Implementation", "NodeType", "Skipping",
           "behaviour_names", "behaviour_target", "behaviour_targets", "builtin",
           "builtins", "engine_type", "extension_packs", "pack", "resolve"]
