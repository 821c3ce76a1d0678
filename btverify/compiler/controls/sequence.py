"""Sequence and AsyncSequence (BT.CPP src/controls/sequence_node.cpp).

Ticks children from the remembered index; a RUNNING child stops the tick (the index
stays on it), a FAILURE resets every child and the index, SUCCESS or SKIPPED moves on.
AsyncSequence yields (returns RUNNING) after a child completed synchronously with
SUCCESS while children remain. After the last child: reset, SKIPPED if every child was
skipped in this activation, else SUCCESS. "Every child skipped" is set when the node is
ticked while IDLE and starts true (BT.CPP's constructor sets `all_skipped_(true)`): a
node whose status a pre-condition set, ticked again without a reset, keeps it.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.instance import Instance
from btverify.ir.expr import Expr


class SequenceCompiler(NodeCompiler):
    source = "src/controls/sequence_node.cpp"

    def __init__(self, asynchronous: bool, moves_on: str = "SUCCESS", stops_on: str = "FAILURE"):
        self.asynchronous = asynchronous
        self.moves_on = moves_on  # the child result that moves on
        self.stops_on = stops_on  # the child result that ends the activation early

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.int_state(inst, "index", len(inst.children) - 1, "current child")
        if any(c.may_skip(child) for child in inst.children):
            c.bool_state(inst, "all_skipped", "all children skipped", init=True)

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        n = len(inst.children)
        index = f"index.{inst.uid}"
        skipped = f"all_skipped.{inst.uid}"
        tracks_skips = skipped in c.state_vars
        if tracks_skips:
            c.set(skipped, m.TRUE, m.and_(g, c.is_(c.status(inst), "IDLE")))
        c.set_status(inst, c.S("RUNNING"), g)
        start = c.get(index)
        at = m.FALSE
        outcomes: list[tuple[Expr, Expr]] = []
        new_index: list[tuple[Expr, Expr]] = []
        finish = []
        for i, child in enumerate(inst.children):
            at = m.or_(m.and_(g, m.eq(start, m.const(i))), at)
            before = c.status(child)
            result = c.tick(child, at)
            if tracks_skips:  # BT.CPP's skipped_count_ counts children passed by SKIPPED:
                # a RUNNING child is not passed yet, so it leaves the count alone
                c.set(skipped, m.and_(c.get(skipped), c.is_(result, "SKIPPED")),
                      m.and_(at, m.not_(c.is_(result, "RUNNING"))))
            running = m.and_(at, c.is_(result, "RUNNING"))
            stop = m.and_(at, c.is_(result, self.stops_on))
            outcomes += [(running, c.S("RUNNING")), (stop, c.S(self.stops_on))]
            new_index.append((running, m.const(i)))
            finish.append(stop)
            passed = m.and_(at, c.is_(result, self.moves_on))
            if self.asynchronous and i < n - 1:
                yields = m.and_(passed, c.is_(before, "IDLE"))
                outcomes.append((yields, c.S("RUNNING")))
                new_index.append((yields, m.const(i + 1)))
                passed = m.and_(passed, m.not_(yields))
            at = m.or_(passed, m.and_(at, c.is_(result, "SKIPPED")))
        finish.append(at)
        done = c.S("SUCCESS" if self.moves_on == "SUCCESS" else "FAILURE")
        last = m.ite(c.get(skipped), c.S("SKIPPED"), done) if tracks_skips else done
        outcomes.append((at, last))
        ended = m.or_(*finish)
        c.set(index, m.ite_chain(new_index, m.const(0)), m.or_(ended, *(k for k, _ in new_index)))
        c.reset_children(inst, ended)
        return m.ite_chain(outcomes[:-1], last)

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        c.set(f"index.{inst.uid}", c.m.const(0), g)
        c.reset_children(inst, g)


SEQUENCE = SequenceCompiler(asynchronous=False)
ASYNC_SEQUENCE = SequenceCompiler(asynchronous=True)
