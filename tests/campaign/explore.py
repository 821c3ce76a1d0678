"""Bounded exhaustive search on the reference executor, independent of the compiler.

`explore(tree, env, monitors, depth)` runs the tree on `btverify.executor` with the
spec's leaf models (`btverify.leafmodels`) and branches, in every tick, on every choice
the environment has: each sensor's value when it is first read (and, for the sensors a
property mentions, at the end of the tick), and each leaf's outcome among those its model
allows. Runs are explored breadth first, tick by tick, to `depth` ticks; two runs that
reach the same executor state (every node's own fields, every blackboard scope, the
world, the clock) and the same monitor states in the same tick are merged, which only
loses runs that behave alike. A run that throws ends at that tick (the tick is not a
position of the run). Every state is a deep copy of executor, world and oracle, so a run
continues exactly where its prefix left it.

For each past monitor the search returns the shortest run it found on which the formula
is false at some position, with what each tick showed, for the report and for
replaying on the real engine.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass, field
from enum import Enum
from types import MappingProxyType
from typing import Mapping

from btverify.compiler.domains import domain_sort
from btverify.document import NodeKind
from btverify.executor import Blackboard, Callback, Executor, StatusChange
from btverify.leafmodels import initial_world, model_leaves
from btverify.scenario import render_blackboard
from btverify.script.values import EMPTY
from .formulas import Observation, PastMonitor

_PRIMITIVE = (int, float, str, bool, type(None), Enum)


class BranchOracle:
    """Answers the leaf models from a vector of choice indices for the current tick
    (0 past its end), recording the number of alternatives at every choice point."""

    def __init__(self, sensor_values: dict[str, list]):
        self.sensor_values = sensor_values
        self.begin([])

    def begin(self, vector: list[int]) -> None:
        self.vector, self.position, self.arities = vector, 0, []
        self.sensors: dict[str, object] = {}

    def _choose(self, count: int) -> int:
        index = self.vector[self.position] if self.position < len(self.vector) else 0
        self.arities.append(count)
        self.position += 1
        return index

    def sensor(self, name: str) -> object:
        if name not in self.sensors:
            values = self.sensor_values[name]
            self.sensors[name] = values[self._choose(len(values))]
        return self.sensors[name]

    def outcome(self, instance, allowed) -> str:
        return allowed[self._choose(len(allowed))]

    def write(self, instance, port):
        raise AssertionError(f"{instance.path}: the campaign's leaves write no port")

    def used(self) -> list[int]:
        return [self.vector[k] if k < len(self.vector) else 0
                for k in range(len(self.arities))]


def next_vector(used: list[int], arities: list[int]) -> list[int] | None:
    """The next choice vector in depth-first order after `used`, or None."""
    for k in range(len(used) - 1, -1, -1):
        if used[k] + 1 < arities[k]:
            return used[:k] + [used[k] + 1]
    return None


class Probe:
    """What each node did in the current tick: ticked, started (ticked while IDLE),
    halted while RUNNING, and what it returned last (as `test_ts_vs_executor` records)."""

    def __init__(self):
        self.clear()

    def clear(self) -> None:
        self.ticked: set[int] = set()
        self.started: set[int] = set()
        self.halted: set[int] = set()
        self.returned: dict[int, str] = {}


class _TickProbe:
    def __init__(self, node, probe: Probe):
        self.node, self.probe = node, probe

    def __call__(self):
        node = self.node
        self.probe.ticked.add(node.uid)
        if node.status.name == "IDLE":
            self.probe.started.add(node.uid)
        result = type(node).execute_tick(node)
        self.probe.returned[node.uid] = result.name
        return result


class _HaltProbe:
    def __init__(self, node, probe: Probe):
        self.node, self.probe = node, probe

    def __call__(self):
        node = self.node
        if node.status.name == "RUNNING":
            self.probe.halted.add(node.uid)
        type(node).halt_node(node)


@dataclass
class Step:
    """One tick of a run: the choices made, what the executor showed, and the
    observation the properties read."""

    choices: list[int]
    root: str | None
    error: str | None
    events: list[str]
    blackboard: dict
    callbacks: list[tuple[str, str, str]]
    """(node name, callback, result) in call order."""
    observation: Observation | None


@dataclass
class Search:
    depth: int
    states: int = 0
    runs_merged: int = 0
    truncated: bool = False
    violations: dict[int, list[Step]] = field(default_factory=dict)
    finals: list[list[Step]] = field(default_factory=list)


def _reachable_immutables(*roots) -> dict[int, object]:
    """id -> object for everything reachable from the frozen tree and spec, so that deep
    copies of a running executor share them."""
    seen: dict[int, object] = {}
    stack = list(roots)
    while stack:
        item = stack.pop()
        if id(item) in seen or isinstance(item, _PRIMITIVE):
            continue
        seen[id(item)] = item
        if isinstance(item, dict):
            stack.extend(item.keys())
            stack.extend(item.values())
        elif isinstance(item, (list, tuple, set, frozenset)):
            stack.extend(item)
        elif hasattr(item, "__dict__"):
            stack.extend(vars(item).values())
        elif hasattr(item, "__slots__"):
            stack.extend(getattr(item, s) for s in item.__slots__ if hasattr(item, s))
    return seen


_OPAQUE = object()


def _canonical(value):
    """A hashable form of a primitive or a container of primitives; `_OPAQUE` for the
    rest (references to other nodes, blackboards, the runtime: fingerprinted apart)."""
    if isinstance(value, _PRIMITIVE):
        return value
    if isinstance(value, (list, tuple)):
        items = tuple(_canonical(item) for item in value)
        return _OPAQUE if _OPAQUE in items else ("seq", items)
    if isinstance(value, (set, frozenset)):
        items = [_canonical(item) for item in value]
        return _OPAQUE if _OPAQUE in items else ("set", tuple(sorted(items, key=repr)))
    return _OPAQUE


def _fingerprint(executor: Executor, scopes: list[int], world: dict) -> tuple:
    nodes = tuple(tuple(sorted((key, form) for key, value in vars(node).items()
                               if (form := _canonical(value)) is not _OPAQUE))
                  for node in executor.nodes)
    boards = tuple(tuple(sorted((key, entry.declared, repr(entry.value), entry.cpp_type,
                                 entry.sequence_id)
                                for key, entry in executor.blackboard(scope).storage.items()))
                   for scope in scopes)
    clock = executor.clock
    timers = tuple(sorted((deadline, getattr(callback, "__self__", None).uid
                           if hasattr(callback, "__self__") else None)
                          for deadline, timer_id, callback in clock._queue
                          if timer_id not in clock._cancelled))
    return nodes, boards, tuple(sorted(world.items())), timers, \
        executor.runtime.wake_up_pending


def sensor_values(env) -> dict[str, list]:
    return {name: list(domain_sort(f"sensor.{name}", sensor.domain).values())
            for name, sensor in env.sensors.items()}


def _start(tree, env, havoc_ids):
    return _start_with(tree, env, havoc_ids, BranchOracle(sensor_values(env)))


def _start_with(tree, env, havoc_ids, oracle):
    """(executor, world, oracle, probe) at the start, every node probed."""
    world = initial_world(env)
    board = Blackboard()
    for key, value in env.blackboard.items():
        board.set(key, value)
    executor = Executor(tree, model_leaves(env, world, oracle, havoc_ids), blackboard=board)
    probe = Probe()
    for node in executor.nodes:
        node.execute_tick = _TickProbe(node, probe)
        node.halt_node = _HaltProbe(node, probe)
    return executor, world, oracle, probe


def _read(entry, unset):
    """An entry's value as a property reads it: `unset` when it has none."""
    return unset if entry is None or entry.value is EMPTY else entry.value


def observe(executor: Executor, probe: Probe, world: dict, sensors: dict,
            entries: Mapping[str, object]) -> Observation:
    """What the tick showed; `entries` maps each root entry the properties read to the
    value they read while it is absent or without a value (btverify reads the first
    value of its domain then, `btverify.compiler.entries`)."""
    name = {node.uid: node.name for node in executor.nodes}
    storage = executor.blackboard(0).storage
    return Observation(
        status={node.name: node.status.name for node in executor.nodes},
        ticked=frozenset(name[uid] for uid in probe.ticked),
        started=frozenset(name[uid] for uid in probe.started),
        halted=frozenset(name[uid] for uid in probe.halted),
        returned={name[uid]: status for uid, status in probe.returned.items()},
        entries={key: _read(storage.get(key), unset) for key, unset in entries.items()},
        world=dict(world), sensors=dict(sensors))


def describe_events(executor: Executor, events) -> list[str]:
    """Events as `tests/btcpp_oracle.py` shows the real engine's (names, not keys)."""
    out = []
    for event in events:
        name = executor.node(event.uid).name
        if isinstance(event, StatusChange):
            out.append(f"{name} {event.old.value}->{event.new.value}")
        elif isinstance(event, Callback):
            result = f"={event.result.value}" if event.result is not None else ""
            out.append(f"{name} {event.name}(){result}")
    return out


def _tick(state, first: bool, period: float, sensors, entries) -> Step:
    executor, world, oracle, probe = state
    probe.clear()
    if not first:
        executor.advance(period)
    record = executor.tick()
    sampled = {name: oracle.sensor(name) for name in sensors}
    observation = None
    if record.error is None:
        observation = observe(executor, probe, world, sampled, entries)
    callbacks = [(executor.node(e.uid).name, e.name, e.result.value if e.result else "")
                 for e in record.callbacks]
    return Step([], record.root.value if record.root else None,
                record.error.message if record.error else None,
                describe_events(executor, list(record.events_before) + list(record.events)),
                render_blackboard(record.blackboard), callbacks, observation)


def run_tick(state, vector, first: bool, period: float, extra_sensors, entries):
    """Tick `state` (a BranchOracle's) with `vector`; the Step and the arities seen."""
    oracle = state[2]
    oracle.begin(vector)
    step = _tick(state, first, period, extra_sensors, entries)
    step.choices = oracle.used()
    return step, list(oracle.arities)


def run_scripted_tick(state, first: bool, period: float, sensors, entries) -> Step:
    """Tick `state` whose oracle is a `ScriptedOracle` already moved to this tick."""
    return _tick(state, first, period, sensors, entries)


def explore(tree, env, monitors: list[PastMonitor], depth: int, extra_sensors=(),
            entries: Mapping[str, object] = MappingProxyType({}), havoc_ids=(),
            max_layer: int = 400,
            max_states: int | None = None) -> Search:
    """The search to `depth` ticks; it stops early (`truncated`, `depth` the ticks
    searched completely) when a tick keeps more than `max_layer` distinct states or
    the ticks run exceed `max_states`. Violations found before it stopped are real."""
    search = Search(depth)
    start = _start(tree, env, havoc_ids)
    memo = _reachable_immutables(tree, env)
    scopes = [0] + [inst.uid for inst in tree.nodes if inst.kind is NodeKind.SUBTREE]
    layer = [(start, tuple(None for _ in monitors), [])]
    for tick in range(depth):
        following: dict[tuple, tuple] = {}
        for state, monitor_states, path in layer:
            vector: list[int] | None = []
            while vector is not None:
                if max_states is not None and search.states >= max_states:
                    search.truncated, search.depth = True, tick
                    search.finals = [path for _, _, path in layer]
                    return search
                copied = copy.deepcopy(state, dict(memo))
                step, arities = run_tick(copied, vector, tick == 0, env.tick_period_ms,
                                         extra_sensors, entries)
                vector = next_vector(step.choices, arities)
                search.states += 1
                if step.observation is None:
                    continue
                new_states = []
                for k, monitor in enumerate(monitors):
                    value_state, value = monitor.step(monitor_states[k], step.observation)
                    new_states.append(value_state)
                    if not value and k not in search.violations:
                        search.violations[k] = path + [step]
                key = (_fingerprint(copied[0], scopes, copied[1]), tuple(new_states))
                if key in following:
                    search.runs_merged += 1
                    continue
                following[key] = (copied, tuple(new_states), path + [step])
        layer = list(following.values())
        if len(layer) > max_layer:
            search.truncated = True
            search.depth = tick + 1
            break
    search.finals = [path for _, _, path in layer]
    return search
