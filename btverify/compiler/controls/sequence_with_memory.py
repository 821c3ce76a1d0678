"""SequenceWithMemory (BT.CPP src/controls/sequence_with_memory_node.cpp).

Like AsyncSequence (it yields after every synchronous SUCCESS), but a FAILURE resets
only the children from the failed one onwards and keeps the index, so the next
activation resumes at the failed child; halting resets the children and keeps the index.
SKIPPED is counted across ticks (BT.CPP's `skipped_count_`, reset when the node starts
from IDLE and when a pass reaches the last child): the result after the last child is
SKIPPED when that count equals the number of children. A node that returned SKIPPED
stays RUNNING, and a new all-skipped pass returns SKIPPED again.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.instance import Instance
from btverify.ir.expr import Expr


class SequenceWithMemoryCompiler(NodeCompiler):
    source = "src/controls/sequence_with_memory_node.cpp"

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.int_state(inst, "index", len(inst.children) - 1, "current child")
        if any(c.may_skip(child) for child in inst.children):
            c.int_state(inst, "skipped", len(inst.children) + 1, "children skipped")

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        n = len(inst.children)
        index = f"index.{inst.uid}"
        skipped = f"skipped.{inst.uid}"
        tracks_skips = skipped in c.state_vars
        if tracks_skips:
            c.set(skipped, m.const(0), m.and_(g, c.is_(c.status(inst), "IDLE")))
        c.set_status(inst, c.S("RUNNING"), g)
        start = c.get(index)
        at = m.FALSE
        outcomes: list[tuple[Expr, Expr]] = []
        new_index: list[tuple[Expr, Expr]] = []
        for i, child in enumerate(inst.children):
            at = m.or_(m.and_(g, m.eq(start, m.const(i))), at)
            before = c.status(child)
            result = c.tick(child, at)
            if tracks_skips:
                count = c.get(skipped)
                more = m.ite(m.lt(count, m.const(n + 1)), m.add(count, m.const(1)), count)
                c.set(skipped, more, m.and_(at, c.is_(result, "SKIPPED")))
            running = m.and_(at, c.is_(result, "RUNNING"))
            failed = m.and_(at, c.is_(result, "FAILURE"))
            for later in inst.children[i:]:
                c.reset(later, failed)
            outcomes += [(running, c.S("RUNNING")), (failed, c.S("FAILURE"))]
            new_index += [(running, m.const(i)), (failed, m.const(i))]
            passed = m.and_(at, c.is_(result, "SUCCESS"))
            if i < n - 1:
                yields = m.and_(passed, c.is_(before, "IDLE"))
                outcomes.append((yields, c.S("RUNNING")))
                new_index.append((yields, m.const(i + 1)))
                passed = m.and_(passed, m.not_(yields))
            at = m.or_(passed, m.and_(at, c.is_(result, "SKIPPED")))
        done = m.ite(m.eq(c.get(skipped), m.const(n)), c.S("SKIPPED"), c.S("SUCCESS")) \
            if tracks_skips else c.S("SUCCESS")
        c.set(index, m.ite_chain(new_index, m.const(0)), m.or_(at, *(k for k, _ in new_index)))
        if tracks_skips:
            c.set(skipped, m.const(0), at)
        c.reset_children(inst, at)
        return m.ite_chain(outcomes, done)

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        c.reset_children(inst, g)


SEQUENCE_WITH_MEMORY = SequenceWithMemoryCompiler()
