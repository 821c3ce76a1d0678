"""SetBlackboard (BT.CPP include/behaviortree_cpp/actions/set_blackboard_node.h; ports
`output_key`, `value`).

`output_key` names the destination entry (a literal key, `@key` for the root's).
A literal `value` is written (typed by the destination's domain) and the result is
SUCCESS. `value="{src}"` copies the source entry: a source that does not exist is a
run-time error ("Can't find the port referred by [value]"); a source without a value
gives FAILURE, after creating the destination (empty) if it did not exist.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.entries import PRESENCE, pointer_key
from btverify.compiler.scripts import Text
from btverify.errors import InputError
from btverify.instance import Instance
from btverify.ir.expr import Expr


class SetBlackboardLeaf(NodeCompiler):
    source = "include/behaviortree_cpp/actions/set_blackboard_node.h"

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        key = inst.node.port("output_key")
        value = inst.node.port("value")
        if key is None or value is None:
            raise InputError("SetBlackboard needs the ports output_key and value",
                             inst.node.location)
        if pointer_key(key) is not None:
            raise InputError(f"SetBlackboard output_key=\"{key}\": the verifier needs the "
                             "key written literally", inst.node.location,
                             hint=f"write output_key=\"{pointer_key(key)}\"")
        s, e = c.scripts, c.scripts.entries
        destination = s.target(inst, key)
        if isinstance(destination, Text):
            raise InputError(f"SetBlackboard output_key=\"{key}\" is remapped to a literal",
                             inst.node.location)
        e.variable(destination, inst.node.location)
        source_key = pointer_key(value)
        if source_key is None:
            s.assign(destination, Text(value), g, inst.node.location)
            return c.S("SUCCESS")
        source = s.target(inst, value)
        if isinstance(source, Text):
            s.assign(destination, source, g, inst.node.location)
            return c.S("SUCCESS")
        source_var = e.variable(source, inst.node.location)
        c.error("Can't find the port referred by [value]",
                m.and_(g, e.is_(source, "absent")), inst.node.location)
        empty = m.and_(g, e.is_(source, "empty"))
        presence = e.presence_name(destination)
        if presence in c.state_vars:
            c.set(presence, m.const("empty", PRESENCE),
                  m.and_(empty, e.is_(destination, "absent")))
        copies = m.and_(g, e.is_(source, "set"))
        s.assign(destination, c.get(source_var.value), copies, inst.node.location)
        return m.ite(empty, c.S("FAILURE"), c.S("SUCCESS"))


SET_BLACKBOARD = SetBlackboardLeaf()
