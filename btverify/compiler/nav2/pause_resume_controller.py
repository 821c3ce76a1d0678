"""PauseResumeController (Nav2 nav2_behavior_tree/plugins/control/
pause_resume_controller.cpp, main d64b6164): the executor's
`btverify.executor.nav2.pause_resume_controller`, symbolically. `state.<uid>` is the
state between ticks, numbered as the child it ticks (RESUMED 0, PAUSED 1, ON_PAUSE 2,
ON_RESUME 3; the requested states last only within a tick); the service calls are
readings (`readings`), in the executor's order."""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.nav2.readings import reading
from btverify.executor.nav2.pause_resume_controller import (
    NEXT, ON_PAUSE, ON_RESUME, PAUSE_CALL, PAUSED, RESUME_CALL, RESUMED,
)
from btverify.instance import Instance
from btverify.ir.expr import Expr


class PauseResumeControllerCompiler(NodeCompiler):
    source = "nav2_behavior_tree/plugins/control/pause_resume_controller.cpp"

    def declare(self, c: TickContext, inst: Instance) -> None:
        c.int_state(inst, "state", ON_RESUME, "pause/resume state")

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        count = len(inst.children)
        if count < 1 or count > 4:
            c.error("PauseNode must have at least one and at most four children "
                    f"(currently has {count})", g, inst.node.location)
            return c.S("FAILURE")
        state = f"state.{inst.uid}"
        c.set(state, m.const(RESUMED), m.and_(g, c.is_(c.status(inst), "IDLE")))
        c.set_status(inst, c.S("RUNNING"), g)
        self._serve_calls(c, inst, g)
        now = c.get(state)
        outcomes: list[tuple[Expr, Expr]] = []
        for index in range(4):
            active = m.and_(g, m.eq(now, m.const(index)))
            if index >= count:
                c.set(state, m.const(NEXT[index]), active)
                outcomes.append((active, c.S("RUNNING")))
                continue
            result = c.tick(inst.children[index], active)
            done = m.and_(active, c.is_(result, "SUCCESS", "SKIPPED"))
            if index != RESUMED:
                c.set(state, m.const(NEXT[index]), done)
            outcomes += [(m.and_(active, c.is_(result, "RUNNING")), c.S("RUNNING")),
                         (m.and_(active, c.is_(result, "FAILURE")), c.S("FAILURE")),
                         (done, c.S("SUCCESS" if index == RESUMED else "RUNNING"))]
        return m.ite_chain(outcomes, c.S("RUNNING"))

    @staticmethod
    def _serve_calls(c: TickContext, inst: Instance, g: Expr) -> None:
        m = c.m
        state = f"state.{inst.uid}"
        paused = m.and_(g, m.eq(c.get(state), m.const(PAUSED)))
        resumes = m.and_(paused, reading(c, inst, RESUME_CALL, paused))
        still_paused = m.and_(paused, m.not_(resumes))
        pauses = m.and_(g, reading(c, inst, PAUSE_CALL, g), m.not_(still_paused))
        c.reset_children(inst, m.or_(resumes, pauses))
        c.set(state, m.const(ON_RESUME), resumes)
        c.set(state, m.const(ON_PAUSE), pauses)

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        c.set(f"state.{inst.uid}", c.m.const(RESUMED), g)
        c.reset_children(inst, g)


PAUSE_RESUME_CONTROLLER = PauseResumeControllerCompiler()
