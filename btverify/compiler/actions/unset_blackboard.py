"""UnsetBlackboard (BT.CPP include/behaviortree_cpp/actions/unset_blackboard_node.h;
port `key`): removes the entry `key` from the node's own scope and returns SUCCESS.
BT.CPP's `Blackboard::unset` follows neither remapping nor `@`: a key that the scope
forwards to its parent (a `{key}` remapping, `_autoremap`) or an `@key` removes
nothing. The removed entry is absent (`btverify.compiler.entries`)."""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.errors import InputError
from btverify.instance import Instance
from btverify.ir.expr import Expr
from btverify.pointer import is_pointer


class UnsetBlackboardLeaf(NodeCompiler):
    source = "include/behaviortree_cpp/actions/unset_blackboard_node.h"

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        key = inst.node.port("key")
        if key is None:
            raise InputError("UnsetBlackboard needs the port key", inst.node.location)
        entry = c.scripts.local_entry(inst, key.strip())
        if is_pointer(key):
            raise InputError(f"UnsetBlackboard key=\"{key}\": the verifier needs the key "
                             "written literally", inst.node.location)
        if entry is not None:
            c.scripts.entries.remove(entry, g, inst.node.location)
        return c.S("SUCCESS")


UNSET_BLACKBOARD = UnsetBlackboardLeaf()
