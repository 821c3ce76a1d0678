"""SkipUnlessUpdated and WaitValueUpdate (BT.CPP src/decorators/updated_decorator.cpp,
`EntryUpdatedDecorator`; port `entry`, a key with or without braces).

While the child is RUNNING it is ticked again. Otherwise, when the entry exists and was
written since the node last looked (`btverify.compiler.entries`, watchers), the child is
ticked; if not, the result is SKIPPED (SkipUnlessUpdated) or RUNNING (WaitValueUpdate)
without ticking it. The node does not set itself RUNNING first. BT.CPP's `halt` only
forgets that the child was running: it neither halts nor resets the child, nor the node
itself (`halt_resets_status` False: only the reset that follows sets it IDLE), so a
RUNNING child is left RUNNING and later resumed.
"""

from __future__ import annotations

from btverify.compiler.actions.was_entry_updated import watched_entry
from btverify.compiler.context import NodeCompiler, TickContext
from btverify.instance import Instance
from btverify.ir.expr import Expr


class EntryUpdatedCompiler(NodeCompiler):
    source = "src/decorators/updated_decorator.cpp"
    halt_resets_status = False

    def __init__(self, if_not_updated: str):
        self.if_not_updated = if_not_updated

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.scripts.entries.watch(inst, watched_entry(c, inst))
        c.bool_state(inst, "child_running", "child running")

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        flag = f"child_running.{inst.uid}"
        running = c.get(flag)
        updated = c.scripts.entries.look(inst, m.and_(g, m.not_(running)))
        ticks = m.and_(g, m.or_(running, updated))
        result = c.tick(inst.children[0], ticks)
        c.set(flag, c.is_(result, "RUNNING"), ticks)
        return m.ite(ticks, result, c.S(self.if_not_updated))

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        c.set(f"child_running.{inst.uid}", c.m.FALSE, g)


SKIP_UNLESS_UPDATED = EntryUpdatedCompiler("SKIPPED")
WAIT_VALUE_UPDATE = EntryUpdatedCompiler("RUNNING")
