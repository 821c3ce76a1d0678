"""The symbolic tick: one root tick of BehaviorTree.CPP executed over expressions.

`TickContext` plays the role of the executor's runtime, with every value an `Expr` over
the state before the tick and the inputs chosen during it. Node models (`controls`,
`decorators`, `actions`, `leaves`) run their BT.CPP algorithm against it. Control flow
that depends on symbolic values is expressed with *guards*: a node is ticked "under" a
boolean expression `g` saying when that tick happens, and every write it makes is
`cur[x] := ite(g, new, cur[x])`. At the end of the tick `cur` holds the next-state
function of every state variable.

`execute_tick` is BT.CPP's `TreeNode::executeTick` (src/tree_node.cpp): pre-condition
scripts, `tick()`, post-condition scripts, storing the status (never SKIPPED). `reset`
and `halt` follow docs/semantics/SEMANTICS.md §0: resetting a RUNNING node halts it first (depth first,
children in index order), a completed node is just set IDLE.

Events of the tick are recorded per instance (`ticked`, `started`, `halted`, the last
`returned` status); the compiler turns them into observation variables only when a
property asks for them.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from typing import Callable

from btverify import catalogue
from btverify.convert import ConversionError, integer_from_string
from btverify.document import Location, NodeKind
from btverify.errors import InputError
from btverify.instance import Instance
from btverify.ir.expr import BOOL, EnumSort, Expr, ExprManager, IntSort, Sort
from btverify.ir.system import InputVar, StateVar
from btverify.compiler.variables import Internal, NodeMemory, NodeStatus, Variable
from btverify.pointer import is_pointer

STATUS = EnumSort("status", ("IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED"))
"""Status held by a node (never SKIPPED) and result of a tick (never IDLE): one sort, so
that storing a result as the status needs no conversion."""

RETURNED = EnumSort("returned", ("NONE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED"))
"""What a node returned in a tick; NONE when it was not ticked."""


@dataclass
class Events:
    """What happened to one instance during the tick (expressions, FALSE by default)."""

    ticked: Expr
    started: Expr
    halted: Expr
    returned: Expr  # of sort STATUS; meaningful where `ticked` holds


ERROR_KINDS = ("runtime", "range")


@dataclass
class ErrorSite:
    """A run-time error and the condition (over the state before the tick and the
    tick's inputs) under which it happens in this tick. `kind` "runtime": BT.CPP throws
    there (the tick aborts); "range": an integer leaves the range the spec gives it, a
    limit of the abstraction that BT.CPP does not share; `variable` is then the state
    variable that would leave its domain."""

    message: str
    location: Location | None
    condition: Expr
    kind: str = "runtime"
    variable: str | None = None


class NodeCompiler:
    """The symbolic model of one node kind. `declare` creates the node's memory (state
    variables), `tick` runs its `tick()` under a guard and returns its result (sort
    STATUS), `halt` clears its memory and resets what it owns (the generic part of
    halting, status IDLE and `_onHalted`, is `TickContext.halt`). A kind whose `halt()`
    leaves its own status alone (`halt_resets_status` False) is set IDLE only by the
    reset that follows a halt."""

    source = ""
    halt_resets_status = True

    def declare(self, c: "TickContext", inst: Instance) -> None:
        pass

    def tick(self, c: "TickContext", inst: Instance, g: Expr) -> Expr:
        raise NotImplementedError

    def halt(self, c: "TickContext", inst: Instance, g: Expr) -> None:
        c.reset_children(inst, g)


class TickContext:
    """Declarations (state variables, inputs, constraints) and the symbolic store of one
    tick. `models(inst)` gives the `NodeCompiler` of an instance; `meanings` holds the
    descriptor (`btverify.compiler.variables`) of every variable declared, by name."""

    def __init__(self, manager: ExprManager, models: Callable[[Instance], NodeCompiler],
                 calm: frozenset[int] = frozenset(),
                 skippable: frozenset[int] = frozenset()):
        self.m = manager
        self.models = models
        self.calm = calm
        self.skippable = skippable
        self.state_vars: dict[str, StateVar] = {}
        self.init: dict[str, Expr] = {}
        self.cur: dict[str, Expr] = {}
        self.inputs: list[InputVar] = []
        self.constraints: list[Expr] = []
        self.events: dict[int, Events] = {}
        self.errors: list[ErrorSite] = []
        self.meanings: dict[str, Variable] = {}
        self.scripts: "object | None" = None  # a ScriptCompiler factory, set by the compiler
        self._statuses = {v: manager.const(v, STATUS) for v in STATUS.values()}

    # ---- declarations
    def state(self, meaning: Variable | str, sort: Sort, label: str, init=None,
              location: Location | None = None) -> Expr:
        """Declare the state variable `meaning` stands for (a bare name: an `Internal`
        one); `init` a Python value, or None for any value."""
        if isinstance(meaning, str):
            meaning = Internal(meaning)
        name = meaning.name
        if name in self.state_vars:
            raise ValueError(f"state variable {name} declared twice")
        self.meanings[name] = meaning
        self.state_vars[name] = StateVar(name, sort, label, location)
        var = self.m.var(name, sort)
        if init is not None:
            self.init[name] = self.m.const(init, sort)
        self.cur[name] = var
        return var

    def input(self, meaning: Variable | str, sort: Sort, label: str, guard: Expr) -> Expr:
        """A new input variable, read under `guard`: the first of `meaning` (a bare name:
        an `Internal` one) not yet declared, numbered by `index`."""
        if isinstance(meaning, str):
            meaning = Internal(meaning)
        while self.m.lookup(meaning.name) is not None:
            meaning = replace(meaning, index=meaning.index + 1)
        name = meaning.name
        var = self.m.var(name, sort)
        self.meanings[name] = meaning
        self.inputs.append(InputVar(name, sort, label, guard))
        return var

    def require(self, constraint: Expr) -> None:
        """Add a conjunct to the input constraint (write it as `guard -> ...`)."""
        if not constraint.is_true:
            self.constraints.append(constraint)

    def error(self, message: str, condition: Expr, location: Location | None,
              kind: str = "runtime", variable: str | None = None) -> None:
        """Record an error site, in the order the tick reaches it (the first site whose
        condition holds is the error the tick raises)."""
        if kind not in ERROR_KINDS:
            raise ValueError(f"error kind {kind!r} is not one of {ERROR_KINDS}")
        if not condition.is_false:
            self.errors.append(ErrorSite(message, location, condition, kind, variable))

    # ---- the store
    def get(self, name: str) -> Expr:
        return self.cur[name]

    def set(self, name: str, value: Expr, g: Expr) -> None:
        self.cur[name] = self.m.ite(g, value, self.cur[name])

    def S(self, status: str) -> Expr:
        """The STATUS constant `status`."""
        return self._statuses[status]

    def is_(self, value: Expr, *statuses: str) -> Expr:
        if len(statuses) == 1:
            return self.m.eq(value, self._statuses[statuses[0]])
        return self.m.or_(*(self.m.eq(value, self._statuses[s]) for s in statuses))

    def may_skip(self, inst: Instance) -> bool:
        """Whether `inst` may return SKIPPED (`compiler.skipping`)."""
        return inst.uid in self.skippable

    def status(self, inst: Instance) -> Expr:
        return self.cur[NodeStatus(inst.uid).name]

    def set_status(self, inst: Instance, status: Expr, g: Expr) -> None:
        self.set(NodeStatus(inst.uid).name, status, g)

    def int_state(self, inst: Instance, what: str, high: int, label: str,
                  init: int = 0) -> str:
        """Declare a per-instance counter (`NodeMemory` `what`) in 0..high, initially
        `init`; its name."""
        name = NodeMemory(inst.uid, what).name
        self.state(NodeMemory(inst.uid, what), IntSort(0, max(high, 0)),
                   f"{label} of {inst.path}", init, inst.node.location)
        return name

    def bool_state(self, inst: Instance, what: str, label: str, init: bool = False) -> str:
        """Declare a per-instance flag (`NodeMemory` `what`), initially `init`; its name."""
        name = NodeMemory(inst.uid, what).name
        self.state(NodeMemory(inst.uid, what), BOOL, f"{label} of {inst.path}", init,
                   inst.node.location)
        return name

    # ---- ticking, resetting, halting
    def declare_tree(self, root: Instance) -> None:
        """Declare every instance's status and memory. The status of a `calm` instance
        (one its compiler has shown never RUNNING) is read as IDLE in a state that says
        RUNNING: such a state is unreachable, and reading it so lets every halt of the
        instance, asked only while it is RUNNING, fold to nothing."""
        m = self.m
        for inst in root.walk():
            status = self.state(NodeStatus(inst.uid), STATUS, f"status of {inst.path}",
                                "IDLE", inst.node.location)
            if inst.uid in self.calm:
                self.cur[NodeStatus(inst.uid).name] = m.ite(
                    m.eq(status, self.S("RUNNING")), self.S("IDLE"), status)
            f = self.m.FALSE
            self.events[inst.uid] = Events(f, f, f, self.S("IDLE"))
            self.models(inst).declare(self, inst)

    def tick(self, inst: Instance, g: Expr) -> Expr:
        """`executeTick()` of `inst` under `g`; returns its result (sort STATUS). As
        `DecoratorNode::executeTick` does, a decorator's completed child is then set IDLE."""
        if g.is_false:
            return self.S("SKIPPED")
        m = self.m
        ev = self.events[inst.uid]
        before = self.status(inst)
        ev.ticked = m.or_(ev.ticked, g)
        ev.started = m.or_(ev.started, m.and_(g, m.eq(before, self.S("IDLE"))))
        conditions = self.scripts.conditions(inst) if self.scripts else None
        if conditions is None:
            result = self.models(inst).tick(self, inst, g)
        else:
            result = conditions.execute(self, inst, g)
        self.set_status(inst, result, m.and_(g, m.not_(self.is_(result, "SKIPPED"))))
        if inst.kind in (NodeKind.DECORATOR, NodeKind.SUBTREE) and inst.children:
            child = inst.children[0]
            done = m.and_(g, self.is_(self.status(child), "SUCCESS", "FAILURE"))
            self.set_status(child, self.S("IDLE"), done)
        ev.returned = m.ite(g, result, ev.returned)
        return result

    def tick_body(self, inst: Instance, g: Expr) -> Expr:
        """`tick()` alone (for the pre/post-condition wrapper)."""
        return self.models(inst).tick(self, inst, g)

    def reset(self, inst: Instance, g: Expr) -> None:
        """`resetChild`: halt if RUNNING, then IDLE."""
        if g.is_false:
            return
        running = self.m.and_(g, self.is_(self.status(inst), "RUNNING"))
        self.halt(inst, running)
        self.set_status(inst, self.S("IDLE"), g)

    def reset_children(self, inst: Instance, g: Expr) -> None:
        for child in inst.children:
            self.reset(child, g)

    def halt(self, inst: Instance, g: Expr) -> None:
        """`haltNode`: the node's own halt, status IDLE, then its `_onHalted` script.
        Recorded as a halt event only when the node was RUNNING."""
        if g.is_false:
            return
        m = self.m
        ev = self.events[inst.uid]
        was_running = m.and_(g, self.is_(self.status(inst), "RUNNING"))
        ev.halted = m.or_(ev.halted, was_running)
        model = self.models(inst)
        model.halt(self, inst, g)
        if model.halt_resets_status:
            self.set_status(inst, self.S("IDLE"), g)
        if self.scripts:
            self.scripts.on_halted(self, inst, g)


def literal_int(inst: Instance, port: str, default: int | None) -> int:
    """An integer port that must be a literal for verification (`num_cycles="3"`), read
    as BT.CPP's `convertFromString` of the port's type (`btverify.convert`); a literal
    it refuses is the engine's creation error."""
    text = inst.node.port(port)
    if text is None:
        if default is None:
            raise InputError(f"{inst.id} needs the port {port}", inst.node.location)
        return default
    spec = catalogue.builtin(inst.id, 4)
    cpp_type = next((p.type for p in spec.ports if p.name == port), "int") if spec else "int"
    try:
        return integer_from_string(text, cpp_type)
    except ConversionError:
        if is_pointer(text):
            raise InputError(f"{inst.id}: port {port}=\"{text}\" must be an integer literal "
                             "for verification", inst.node.location,
                             hint="blackboard references in this port are not supported "
                                  "by the compiler") from None
        raise InputError(f"The port with name \"{port}\" and value \"{text}\" can not be "
                         f"converted to {cpp_type}", inst.node.location,
                         hint="BehaviorTree.CPP refuses to create this tree") from None
