"""SetBlackboard (BT.CPP include/behaviortree_cpp/actions/set_blackboard_node.h; ports
`output_key`, `value`).

`output_key` names the destination entry (a literal key, `@key` for the root's).
A literal `value` is a string; `value="{src}"` copies the source entry: a source that does
not exist is a run-time error ("Can't find the port referred by [value]"); a missing
destination is first created with the source's declared type; a source without a value
gives FAILURE. The value is written with `set<BT::Any>` after the destination's
`parseString` of a string (`btverify.compiler.stores`), and the result is SUCCESS.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.entries import HELD
from btverify.compiler.scripts import Text
from btverify.errors import InputError
from btverify.instance import Instance
from btverify.pointer import pointer_key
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
        where = inst.node.location
        e.variable(destination, where)
        local = s.is_local(inst, key, destination)
        source = s.target(inst, value) if pointer_key(value) is not None else Text(value)
        if isinstance(source, Text):
            self.write_string(c, destination, source, None, local, g, where)
            return c.S("SUCCESS")
        e.variable(source, where)
        c.error("Can't find the port referred by [value]",
                m.and_(g, e.is_(source, "absent")), where)
        found = m.and_(g, m.not_(e.is_(source, "absent")))
        fails = m.and_(g, e.is_(source, "empty"))
        created = m.and_(found, e.is_(destination, "absent"))
        if not created.is_false:
            e.clear(destination, created)
            e.set_types(destination, m.const("none", HELD), created, e.declared(source))
        copies = m.and_(found, e.is_(source, "set"))
        copied = c.get(e.variable(source, where).value)
        if s.is_string(copied):
            self.write_string(c, destination, copied, e.held(source), local, copies, where)
        else:
            s.stores.any_store(destination, copied, e.held(source), local, copies, where)
        return m.ite(fails, c.S("FAILURE"), c.S("SUCCESS"))

    @staticmethod
    def write_string(c: TickContext, destination, text, held, local: bool, g: Expr,
                     where) -> None:
        """A string written into `destination`: through its `parseString` when it exists
        and is not a string entry, then `set<BT::Any>`."""
        m, s, e = c.m, c.scripts, c.scripts.entries
        held = held if held is not None else m.const("std::string", HELD)
        parsed = m.and_(g, m.not_(e.is_(destination, "absent")),
                        m.not_(s.stores.declared_is(destination, "std::string")))
        if not parsed.is_false:
            for condition, value, value_held in s.stores.parse_into(destination, text,
                                                                     parsed, where):
                s.stores.any_store(destination, value, value_held, local, condition, where)
        s.stores.any_store(destination, text, held, local, m.and_(g, m.not_(parsed)), where)


SET_BLACKBOARD = SetBlackboardLeaf()
