"""WasEntryUpdated (BT.CPP src/actions/updated_action.cpp; port `entry`, a key with or
without braces): SUCCESS when the entry exists and was written since this node last
looked (`btverify.compiler.entries`, watchers), else FAILURE."""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.scripts import Text
from btverify.errors import InputError
from btverify.instance import Instance
from btverify.ir.expr import Expr


def watched_entry(c: TickContext, inst: Instance):
    """The entry named by the `entry` port of a watching node (braces optional)."""
    text = inst.node.port("entry")
    if not text:
        raise InputError(f"{inst.id} needs the port entry", inst.node.location)
    target = c.scripts.target(inst, text)
    if isinstance(target, Text):
        raise InputError(f"{inst.id} entry=\"{text}\" is remapped to a literal",
                         inst.node.location)
    return target


class WasEntryUpdatedLeaf(NodeCompiler):
    source = "src/actions/updated_action.cpp"

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.scripts.entries.watch(inst, watched_entry(c, inst))

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        updated = c.scripts.entries.look(inst, g)
        return c.m.ite(updated, c.S("SUCCESS"), c.S("FAILURE"))


WAS_ENTRY_UPDATED = WasEntryUpdatedLeaf()
