"""Repeat (BT.CPP src/decorators/repeat_node.cpp; port `num_cycles`), and the looping
machinery RetryUntilSuccessful shares (`btverify.compiler.decorators.retry`, BT.CPP
src/decorators/retry_node.cpp).

Both loop within one tick. A counted result (SUCCESS for Repeat, FAILURE for Retry)
increments the counter and resets the child; if cycles remain and the child completed
synchronously (it was IDLE when ticked) the node yields RUNNING, if it completed after
running the next cycle starts in the same tick. So the child is ticked at most twice per
tick: the second time it starts from IDLE, and either yields or finishes. The other
completed result clears the counter and is returned; RUNNING is returned; SKIPPED resets
the child and is returned (the counter is kept). No cycles left: counter 0, the counted
result (SUCCESS for Repeat, FAILURE for Retry). Halt clears the counter. A count of -1
means forever (no counter in the state); any other negative count, no cycle
(`btverify.counts`).
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext, literal_int
from btverify.counts import counted_cycles, loops_forever
from btverify.instance import Instance
from btverify.ir.expr import Expr


class LoopingDecorator(NodeCompiler):
    def __init__(self, port: str, counted: str, source: str):
        self.port = port
        self.counted = counted
        self.other = "FAILURE" if counted == "SUCCESS" else "SUCCESS"
        self.source = source

    def limit(self, inst: Instance) -> int | None:
        """The number of cycles, None for forever (`btverify.counts`)."""
        value = literal_int(inst, self.port, None)
        return None if loops_forever(value) else counted_cycles(value)

    def declare(self, c: TickContext, inst: Instance) -> None:
        if self.limit(inst) is not None:
            c.int_state(inst, "count", self.limit(inst), f"{self.port} counter")

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        limit = self.limit(inst)
        counter = f"count.{inst.uid}"
        child = inst.children[0]

        def more() -> Expr:
            return m.TRUE if limit is None else m.lt(c.get(counter), m.const(limit))

        c.set_status(inst, c.S("RUNNING"), g)
        outcomes: list[tuple[Expr, Expr]] = []
        at = m.and_(g, more())
        finished = m.and_(g, m.not_(more()))
        for _ in range(2):
            before = c.status(child)
            result = c.tick(child, at)
            counted = m.and_(at, c.is_(result, self.counted))
            other = m.and_(at, c.is_(result, self.other))
            skipped = m.and_(at, c.is_(result, "SKIPPED"))
            if limit is not None:
                c.set(counter, m.add(c.get(counter), m.const(1)), counted)
                c.set(counter, m.const(0), other)
            c.reset(child, m.or_(counted, other, skipped))
            again = m.and_(counted, more())
            yields = m.and_(again, c.is_(before, "IDLE"))
            outcomes += [(other, c.S(self.other)), (skipped, c.S("SKIPPED")),
                         (m.and_(at, c.is_(result, "RUNNING")), c.S("RUNNING")),
                         (yields, c.S("RUNNING"))]
            finished = m.or_(finished, m.and_(counted, m.not_(more())))
            at = m.and_(again, m.not_(yields))
        if limit is not None:
            c.set(counter, m.const(0), finished)
        return m.ite_chain(outcomes, c.S(self.counted))

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        if self.limit(inst) is not None:
            c.set(f"count.{inst.uid}", c.m.const(0), g)
        c.reset_children(inst, g)


REPEAT = LoopingDecorator("num_cycles", "SUCCESS", "src/decorators/repeat_node.cpp")
