"""Custom leaves: a spec's `LeafModel`, or havoc when the spec has none.

Conditions and sync actions (BT.CPP ConditionNode, SyncActionNode) choose an outcome
each tick among the model's outcomes whose `when` holds; when none holds, FAILURE.
Async actions (StatefulActionNode, src/action_node.cpp): ticked IDLE they run
`onStart`, ticked RUNNING `onRunning`, ticked while still holding SUCCESS/FAILURE they
return it without running anything. Each of `onStart`/`onRunning` chooses to continue
(RUNNING) or complete with an outcome: completing needs at least `running.low` RUNNING
ticks behind it, continuing is impossible after `running.high` of them (unbounded: always
possible), and an action none of whose outcomes is enabled keeps RUNNING; the `when`
conditions are evaluated only when completing is possible (so only then can reading
them be a run-time error). Effects:
`on_start` when started, `on_running` at each `onRunning`, `on_success`/`on_failure` on
completion (after the `writes` to output ports), `on_halted` when halted while RUNNING.
The model's expressions and scripts read the leaf's own input ports as `port.<name>`.

The choice is one input per tick of the leaf (`choice.<uid>`), read under the leaf's
tick guard. Where the `when` conditions never enable SUCCESS and FAILURE together
(`btverify.compiler.exclusive`: e.g. `sensor.x` and `!sensor.x`), the outcome is a
function of what they read, not a choice: a condition or sync action returns SUCCESS
exactly when SUCCESS is enabled. The two forms allow the same outcomes in every state;
the function form has one input and one constraint fewer. Async actions keep their
three-way choice, since `Compilation.choices` reads an outcome off its choice input.
A havoc leaf is an async action (Action kind) or a condition (Condition kind) with every
outcome possible at any time and arbitrary values on its output ports.
`btverify.leafmodels` executes the same rules on the reference executor.
"""

from __future__ import annotations

from btverify.compiler.context import NodeCompiler, TickContext
from btverify.compiler.exclusive import never_both
from btverify.compiler.variables import Choice, PortWrite
from btverify.instance import Instance
from btverify.ir.expr import EnumSort, Expr
from btverify.spec.model import Duration, LeafModel, Outcome

SYNC_CHOICE = EnumSort("choice_sync", ("SUCCESS", "FAILURE"))
ASYNC_CHOICE = EnumSort("choice_async", ("RUNNING", "SUCCESS", "FAILURE"))


class ModelLeaf(NodeCompiler):
    """A leaf following `model`; `outputs` are the output ports (name -> port text)
    and what each writes (None: any value of the entry's domain)."""

    source = "src/action_node.cpp, src/condition_node.cpp"

    def __init__(self, model: LeafModel, outputs: dict[str, object]):
        self.model = model
        self.outputs = outputs

    @property
    def asynchronous(self) -> bool:
        return self.model.kind == "async_action"

    def duration(self) -> Duration:
        return self.model.running or Duration(1, None)

    def counter_cap(self) -> int:
        d = self.duration()
        if d.high is not None:
            return d.high
        return d.low if d.low >= 2 else 0

    def declare(self, c: TickContext, inst: Instance) -> None:
        if self.asynchronous and self.counter_cap():
            c.int_state(inst, "running_ticks", self.counter_cap(), "ticks RUNNING")

    def outcomes(self) -> tuple[Outcome, ...]:
        return self.model.outcomes or (Outcome("SUCCESS"), Outcome("FAILURE"))

    def enabled(self, c: TickContext, inst: Instance, g: Expr) -> dict[str, Expr]:
        """Which completions the model allows, its `when` conditions evaluated under `g`
        in the model's order; a status already enabled does not evaluate its later
        conditions (so cannot fail on them), as `btverify.leafmodels` does."""
        m = c.m
        enabled = {"SUCCESS": m.FALSE, "FAILURE": m.FALSE}
        for outcome in self.outcomes():
            if outcome.when is None:
                holds = m.TRUE
            else:
                asks = m.and_(g, m.not_(enabled[outcome.status]))
                with c.scripts.leaf_ports(inst):
                    holds = c.scripts.condition_source(inst.scope, outcome.when, asks)
            enabled[outcome.status] = m.or_(enabled[outcome.status], holds)
        return enabled

    def effect(self, c: TickContext, inst: Instance, name: str, g: Expr) -> None:
        script = self.model.effects.get(name)
        if script is not None and not g.is_false:
            with c.scripts.leaf_ports(inst):
                c.scripts.run_source(inst.scope, script, g)

    def write_outputs(self, c: TickContext, inst: Instance, g: Expr) -> None:
        if g.is_false:
            return
        for port, (text, value) in self.outputs.items():
            entry = c.scripts.port_entry(inst, text)
            if entry is None:
                continue
            if value is None:
                sort = c.scripts.entries.variable(entry, inst.node.location).sort
                written = c.input(PortWrite(inst.uid, port), sort,
                                  f"value {inst.path} writes to {port}", g)
            else:
                with c.scripts.leaf_ports(inst):
                    written = c.scripts.value_source(inst.scope, value, g)
            c.scripts.stores.cpp_store(entry, written,
                                       c.scripts.written_type(inst, port, written),
                                       c.scripts.is_local(inst, text, entry), g,
                                       inst.node.location)

    def tick(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        if self.asynchronous:
            return self.tick_async(c, inst, g)
        return self.tick_sync(c, inst, g)

    def choose(self, c: TickContext, inst: Instance, sort: EnumSort, g: Expr,
               allowed: dict[str, Expr]) -> Expr:
        """The leaf's choice in this tick: a constant when only one is ever allowed."""
        m = c.m
        possible = [v for v in sort.values_ if not allowed.get(v, m.FALSE).is_false]
        if len(possible) == 1 and allowed[possible[0]].is_true:
            return m.const(possible[0], sort)
        choice = c.input(Choice(inst.uid), sort, f"outcome of {inst.path}", g)
        c.require(m.implies(g, m.and_(*(
            m.implies(m.eq(choice, m.const(v, sort)), allowed.get(v, m.FALSE))
            for v in sort.values_))))
        return choice

    def determined(self, c: TickContext, enabled: dict[str, Expr]) -> Expr | None:
        """The completion status as a function of what the `when` conditions read
        (SUCCESS where SUCCESS is enabled, else FAILURE), when SUCCESS and FAILURE are
        never enabled together; None when they may be (then a choice decides)."""
        success, failure = enabled["SUCCESS"], enabled["FAILURE"]
        if success.is_true or failure.is_true or not never_both(success, failure):
            return None
        return c.m.ite(enabled["SUCCESS"], c.S("SUCCESS"), c.S("FAILURE"))

    def tick_sync(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        enabled = self.enabled(c, inst, g)
        result = self.determined(c, enabled)
        if result is None:
            none = m.not_(m.or_(*enabled.values()))
            allowed = {"SUCCESS": enabled["SUCCESS"],
                       "FAILURE": m.or_(enabled["FAILURE"], none)}
            choice = self.choose(c, inst, SYNC_CHOICE, g, allowed)
            result = m.ite(m.eq(choice, m.const("SUCCESS", SYNC_CHOICE)),
                           c.S("SUCCESS"), c.S("FAILURE"))
        self.complete(c, inst, g, result)
        return result

    def complete(self, c: TickContext, inst: Instance, g: Expr, result: Expr) -> None:
        m = c.m
        done = m.and_(g, c.is_(result, "SUCCESS", "FAILURE"))
        self.write_outputs(c, inst, done)
        self.effect(c, inst, "on_success", m.and_(g, c.is_(result, "SUCCESS")))
        self.effect(c, inst, "on_failure", m.and_(g, c.is_(result, "FAILURE")))

    def tick_async(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        status = c.status(inst)
        starting = m.and_(g, c.is_(status, "IDLE"))
        continuing = m.and_(g, c.is_(status, "RUNNING"))
        acting = m.or_(starting, continuing)
        self.effect(c, inst, "on_start", starting)
        self.effect(c, inst, "on_running", continuing)
        d = self.duration()
        counter = f"running_ticks.{inst.uid}"
        cap = self.counter_cap()
        so_far = m.ite(starting, m.const(0), c.get(counter)) if cap else \
            m.ite(starting, m.const(0), m.const(1))
        may_complete = m.le(m.const(d.low), so_far)
        may_continue = m.TRUE if d.high is None else m.lt(so_far, m.const(d.high))
        enabled = self.enabled(c, inst, m.and_(acting, may_complete))
        finishing = {s: m.and_(may_complete, e) for s, e in enabled.items()}
        allowed = {"RUNNING": m.or_(may_continue, m.not_(m.or_(*finishing.values()))),
                   **finishing}
        choice = self.choose(c, inst, ASYNC_CHOICE, acting, allowed)
        chosen = m.ite_chain([(m.eq(choice, m.const(v, ASYNC_CHOICE)), c.S(v))
                              for v in ("RUNNING", "SUCCESS")], c.S("FAILURE"))
        result = m.ite(acting, chosen, status)
        if cap:
            more = m.ite(m.lt(so_far, m.const(cap)), m.add(so_far, m.const(1)), so_far)
            c.set(counter, m.ite(c.is_(result, "RUNNING"), more, m.const(0)), acting)
        self.complete(c, inst, acting, result)
        return result

    def halt(self, c: TickContext, inst: Instance, g: Expr) -> None:
        if not self.asynchronous:
            return
        m = c.m
        self.effect(c, inst, "on_halted", m.and_(g, c.is_(c.status(inst), "RUNNING")))
        if self.counter_cap():
            c.set(f"running_ticks.{inst.uid}", m.const(0), g)


def havoc_model(inst: Instance) -> LeafModel:
    """The model of a custom node the spec does not describe."""
    kind = "condition" if inst.kind.value == "Condition" else "async_action"
    return LeafModel(inst.id, kind, inst.node.location,
                     outcomes=(Outcome("SUCCESS"), Outcome("FAILURE")),
                     running=Duration(0, None) if kind == "async_action" else None)
