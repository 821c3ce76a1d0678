"""RunOnce (BT.CPP include/behaviortree_cpp/decorators/run_once_node.h).

Ticks its child until it completes once; from then on it never ticks the child again
and returns SKIPPED (`then_skip` true, the default) or the stored result. The memory
survives root restarts and halts.
"""

from __future__ import annotations

from btverify.compiler.context import STATUS, NodeCompiler, TickContext
from btverify.compiler.variables import NodeMemory
from btverify.instance import Instance
from btverify.ir.expr import Expr


def then_skip(inst: Instance) -> bool:
    return (inst.node.port("then_skip") or "true").strip().lower() not in ("false", "0")


class RunOnceCompiler(NodeCompiler):
    source = "include/behaviortree_cpp/decorators/run_once_node.h"

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.bool_state(inst, "already_ticked", "child completed once")
        if not then_skip(inst):
            c.state(NodeMemory(inst.uid, "returned_status"), STATUS,
                    f"stored result of {inst.path}", "IDLE", inst.node.location)

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        done_name = f"already_ticked.{inst.uid}"
        done = c.get(done_name)
        fresh = m.and_(g, m.not_(done))
        c.set_status(inst, c.S("RUNNING"), fresh)
        result = c.tick(inst.children[0], fresh)
        completed = m.and_(fresh, c.is_(result, "SUCCESS", "FAILURE"))
        stored = c.S("SKIPPED")
        if not then_skip(inst):
            stored = c.get(f"returned_status.{inst.uid}")
            c.set(f"returned_status.{inst.uid}", result, completed)
        c.set(done_name, m.TRUE, completed)
        return m.ite(done, stored, result)


RUN_ONCE = RunOnceCompiler()
