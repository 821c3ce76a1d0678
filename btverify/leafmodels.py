"""Leaf models made executable: spec `LeafModel`s as leaves of the reference executor.

`model_leaves(env, world, oracle)` returns a `LeafFactory` for `btverify.executor`: every
custom node ID with a model (and, through `havoc`, any other ID) becomes a leaf that
follows the same rules as the compiler (`btverify.compiler.actions.models`):

* condition / sync action: each tick, the `oracle` picks an outcome among those whose
  `when` holds (FAILURE when none does);
* async action: `onStart`/`onRunning` let the oracle choose RUNNING or an outcome,
  within the model's duration (completing needs `running.low` RUNNING ticks behind it,
  continuing is refused after `running.high`); with no outcome enabled it keeps RUNNING;
* effects: `on_start`, `on_running`, `on_success`/`on_failure` (after the `writes` to
  output ports), `on_halted`; scripts run on the node's blackboard and on `world`, a
  plain dict (`world.x` in a script), read sensors from the oracle (`sensor.x`) and
  the node's input ports (`port.x`: a literal string, or the `{key}` entry);
  a script error (reading an entry that does not exist, ...) is a run-time error of the
  tick (`TickError`), as the compiler's error flag says;
* a node without a model (havoc) writes any value to each of its output ports when it
  completes, as the compiler's havoc leaf does.

The `Oracle` decides everything nondeterministic, per tick: `sensor(name)` gives the
sample of the current tick, `outcome(instance, allowed)` picks one of `allowed`
(statuses as strings, in the order SUCCESS, FAILURE, or RUNNING, SUCCESS, FAILURE), and
`write(instance, port)` the value of an output port written with any value. Replaying
a counterexample means answering from its `choices`.
"""

from __future__ import annotations

from typing import Mapping, Protocol, Sequence

from btverify.executor import (
    BlackboardEnvironment, ConditionNode, LeafFactory, NodeContext, SimpleActionNode,
    StatefulActionNode, Status, havoc_node, runtime_error,
)
from btverify.instance import Instance
from btverify.pointer import remapped_key
from btverify.script.errors import ScriptRuntimeError
from btverify.script.evaluator import evaluate, evaluate_condition
from btverify.script.types import Entry
from btverify.script.values import EMPTY
from btverify.spec.model import Duration, Environment, LeafModel, Outcome, Source


class Oracle(Protocol):
    def sensor(self, name: str) -> object: ...

    def outcome(self, instance: Instance, allowed: Sequence[str]) -> str: ...

    def write(self, instance: Instance, port: str) -> object: ...


class _Environment:
    """What a model's scripts see: `sensor.x` from the oracle, `world.x` in the world
    dict, other names on the node's blackboard scope, as a script node sees them."""

    def __init__(self, node, world: dict, oracle: Oracle):
        self.node = node
        self.board = BlackboardEnvironment(node.blackboard)
        self.world = world
        self.oracle = oracle

    def entry(self, key: str, root: bool = False) -> Entry | None:
        if key.startswith("sensor."):
            return Entry(self.oracle.sensor(key[len("sensor."):]))
        if key.startswith("world."):
            name = key[len("world."):]
            return Entry(self.world[name]) if name in self.world else None
        if key.startswith("port."):
            return self._port(key[len("port."):])
        return self.board.entry(key, root)

    def _port(self, port: str) -> Entry | None:
        """`port.x`: the leaf's port `x`, a literal string or its `{key}` entry."""
        text = self.node.instance.node.port(port)
        if text is None:
            raise ScriptRuntimeError(f"the node has no port [{port}]")
        key = remapped_key(port, text)
        if key is None:
            return Entry(text)
        return self.board.entry(key.lstrip("@"), key.startswith("@"))

    def store(self, key: str, root: bool, entry: Entry) -> None:
        if key.startswith("world."):
            self.world[key[len("world."):]] = entry.value
            return
        self.board.store(key, root, entry)

    def enum_value(self, name: str) -> int | None:
        return None


class _ModelBehaviour:
    """The rules shared by the three leaf classes below."""

    model: LeafModel
    world: dict
    oracle: Oracle
    instance: Instance
    havoc: bool = False  # no model: writes any value to every output port

    def _env(self) -> _Environment:
        return _Environment(self, self.world, self.oracle)

    def _outcomes(self) -> tuple[Outcome, ...]:
        return self.model.outcomes or (Outcome("SUCCESS"), Outcome("FAILURE"))

    def _enabled(self) -> list[str]:
        enabled = []
        for outcome in self._outcomes():
            if outcome.status in enabled:
                continue
            if outcome.when is None or _run(lambda: evaluate_condition(outcome.when.tree,
                                                                          self._env())):
                enabled.append(outcome.status)
        return [s for s in ("SUCCESS", "FAILURE") if s in enabled]

    def _effect(self, name: str) -> None:
        script: Source | None = self.model.effects.get(name)
        if script is not None:
            _run(lambda: evaluate(script.tree, self._env()))

    def _writes(self) -> dict[str, Source | None]:
        """Output port -> value written on completion (None: any value). A node without
        a model writes every output port, as the compiler's havoc leaf does: ports its
        `<TreeNodesModel>` declares output/inout, or with no model every `{key}` port."""
        if not self.havoc:
            return {port: value for port, value in self.model.writes.items()
                    if self.instance.node.port(port) is not None}
        if self.manifest is None:
            return {port: None for port, text in self.instance.node.ports
                    if remapped_key(port, text) is not None}
        return {port: None for port, _ in self.instance.node.ports
                if port in self.manifest
                and self.manifest[port].direction in ("output", "inout")}

    def _complete(self, status: str) -> Status:
        for port, value in self._writes().items():
            written = (self.oracle.write(self.instance, port) if value is None
                       else self._value_written(value))
            self.set_output(port, written)
        self._effect("on_success" if status == "SUCCESS" else "on_failure")
        return Status[status]

    def _value_written(self, value: Source) -> object:
        """The value of a `writes` expression. One that reads an entry existing without
        a value (declared by a port, never written) is a run-time error, as the
        compiler's read of it is, not an empty write."""
        written = _run(lambda: evaluate(value.tree, self._env()))
        if written is EMPTY:
            raise runtime_error(f"the blackboard entry [{value.text}] has no value "
                                "(it is not initialized)")
        return written

    def _sync_tick(self) -> Status:
        allowed = self._enabled() or ["FAILURE"]
        return self._complete(self.oracle.outcome(self.instance, allowed))


def _run(evaluation):
    """Evaluate a model's expression or script: a script error (an entry that does not
    exist, ...) is the run-time error of the tick it happens in, as in the compiler."""
    try:
        return evaluation()
    except ScriptRuntimeError as error:
        raise runtime_error(error.message) from None


class ModelCondition(_ModelBehaviour, ConditionNode):
    def tick(self) -> Status:
        return self._sync_tick()


class ModelSyncAction(_ModelBehaviour, SimpleActionNode):
    def tick(self) -> Status:
        return self._sync_tick()


class ModelAsyncAction(_ModelBehaviour, StatefulActionNode):
    running_ticks = 0

    def _decide(self, so_far: int) -> Status:
        d: Duration = self.model.running or Duration(1, None)
        finishing = self._enabled() if so_far >= d.low else []
        may_continue = d.high is None or so_far < d.high
        allowed = (["RUNNING"] if may_continue or not finishing else []) + finishing
        choice = self.oracle.outcome(self.instance, allowed)
        if choice == "RUNNING":
            self.running_ticks = so_far + 1
            return Status.RUNNING
        self.running_ticks = 0
        return self._complete(choice)

    def on_start(self) -> Status:
        self._effect("on_start")
        return self._decide(0)

    def on_running(self) -> Status:
        self._effect("on_running")
        return self._decide(max(self.running_ticks, 1))

    def on_halted(self) -> None:
        self._effect("on_halted")
        self.running_ticks = 0


def havoc(instance: Instance) -> LeafModel:
    """The model of an undescribed custom node (as the compiler's `havoc_model`)."""
    from btverify.compiler.actions.models import havoc_model
    return havoc_model(instance)


def model_leaves(env: Environment, world: dict, oracle: Oracle,
                 ids: Sequence[str] = ()) -> LeafFactory:
    """Executor leaves for every model of `env`, plus havoc nodes for `ids` (custom node
    IDs without a model: leaves, or havoc controls for instances with children,
    `btverify.executor.controls.havoc`). `world` is updated in place by the effects."""
    factory = LeafFactory(oracle=oracle)

    def constructor(model: LeafModel | None):
        def build(instance: Instance, context: NodeContext):
            if model is None and instance.children:
                return havoc_node(instance, context, oracle)
            leaf_model = model or havoc(instance)
            cls = {"condition": ModelCondition, "sync_action": ModelSyncAction,
                   "async_action": ModelAsyncAction}[leaf_model.kind]
            node = cls(instance, context)
            node.model, node.world, node.oracle, node.instance = leaf_model, world, oracle, instance
            node.havoc = model is None
            return node
        return build

    for node_id, model in env.leaves.items():
        factory.register(node_id, constructor(model))
    for node_id in ids:
        if node_id not in env.leaves:
            factory.register(node_id, constructor(None))
    return factory


def initial_world(env: Environment) -> dict:
    """World variables at their initial values."""
    return {name: var.initial for name, var in env.world.items()}


class ScriptedOracle:
    """An oracle answering from a list of per-tick choices, as `Compilation.choices`
    gives them (`{"sensors": {...}, "outcomes": {uid: [..]}, "writes": {...}}`); call
    `next_tick()` before each tick. Missing answers default to the first allowed value
    and the sensor domain's first value (what the compiler fixes for inputs that do not
    matter)."""

    def __init__(self, ticks: Sequence[Mapping], defaults: Mapping[str, object]):
        self.ticks = list(ticks)
        self.defaults = dict(defaults)
        self.index = -1
        self._used: dict[int, int] = {}

    def next_tick(self) -> None:
        self.index += 1
        self._used = {}

    def _now(self) -> Mapping:
        return self.ticks[self.index] if 0 <= self.index < len(self.ticks) else {}

    def sensor(self, name: str) -> object:
        return self._now().get("sensors", {}).get(name, self.defaults.get(name))

    def outcome(self, instance: Instance, allowed: Sequence[str]) -> str:
        answers = self._now().get("outcomes", {}).get(instance.uid, [])
        k = self._used.get(instance.uid, 0)
        self._used[instance.uid] = k + 1
        answer = answers[k] if k < len(answers) else None
        return answer if answer in allowed else allowed[0]

    def write(self, instance: Instance, port: str) -> object:
        return self._now().get("writes", {}).get(f"{instance.uid}.{port}")
