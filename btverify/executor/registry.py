"""The node classes of the reference executor, by registration ID: BT.CPP 4.8.2's
builtins (src/bt_factory.cpp), as the registry's `btcpp48` pack names them.

v3-only IDs (SequenceStar, SubTreePlus, BlackboardCheckInt, ...) are absent, as they
are from the 4.8 factory: a v4 tree that uses them fails to build, as it does in BT.CPP;
in a v3 file, `btverify.nodes.engine_type` gives such an ID its v4 successor's class
(SequenceStar runs as SequenceWithMemory, as the compiler models it; BlackboardCheck*
have none and fail to build). Nodes of the extension packs (Nav2) are found there too.
"""

from __future__ import annotations

from types import MappingProxyType

from btverify import nodes

BUILTIN_NODES = MappingProxyType({node_id: node_type.executor_class()
                                  for node_id, node_type in nodes.builtins(4).items()})
