"""Counterexamples: what a violating run did, tick by tick.

A `Trace` is self-contained: the tree and spec it comes from, the property, every tick's
choices (`inputs`: sensor samples, leaf outcomes) and the state after it, the variables
worth showing (with a label and a group: status, event, blackboard, world, sensor,
input), the XML nodes involved, and for a lasso the tick where the loop starts. It is
written as JSON (`to_json`/`from_json`, format `btverify-trace` version 1) so that
`btverify replay` and `btverify show` work from the file alone, and so that other
exports (an HTML timeline, Groot2's .btlog) can be produced from it later.

`timeline(trace)` is the text table: one row per variable, one column per tick, a value
printed only where it changes (`.` where it stays the same), the loop marked.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Any, Mapping

from btverify.builtin_checks import check_ending
from btverify.document import Location
from btverify.compiler.scripts import domain_sort
from btverify.errors import InputError
from btverify.executor import Blackboard, Executor
from btverify.expand import expand
from btverify.ir.expr import evaluate
from btverify.ir.system import default_value
from btverify.leafmodels import ScriptedOracle, initial_world, model_leaves
from btverify.loader import load as load_tree
from btverify.spec.load import load as load_spec
from btverify.userfile import read_bytes

TRACE_FORMAT = "btverify-trace"
TRACE_VERSION = 1

GROUPS = ("input", "sensor", "status", "event", "blackboard", "world", "monitor")
"""Variable groups, in the order a timeline shows them."""


@dataclass(frozen=True)
class Variable:
    """A variable shown in a trace: its name in the transition system, a label for
    humans, and its group (one of `GROUPS`)."""

    name: str
    label: str
    group: str


@dataclass(frozen=True)
class NodeRef:
    """An XML node a trace is about: its path, ID, where it is, and its source line."""

    path: str
    id: str
    location: Location
    xml: str = ""


@dataclass(frozen=True)
class TraceStep:
    """Tick `tick` (1-based): the choices made during it and the state after it."""

    tick: int
    inputs: Mapping[str, Any]
    state: Mapping[str, Any]


@dataclass(frozen=True)
class Trace:
    property: str
    formula: str
    tree: str
    spec: str
    main_tree: str
    kind: str
    initial: Mapping[str, Any]
    steps: tuple[TraceStep, ...]
    variables: tuple[Variable, ...]
    nodes: tuple[NodeRef, ...] = ()
    loop_start: int | None = None
    replay: Mapping[str, Any] = field(default_factory=dict)
    """What the executor needs to re-run the trace (per-tick oracle answers)."""

    @property
    def is_lasso(self) -> bool:
        return self.loop_start is not None

    def to_json(self) -> dict[str, Any]:
        return {
            "format": TRACE_FORMAT, "version": TRACE_VERSION,
            "property": self.property, "formula": self.formula, "kind": self.kind,
            "tree": self.tree, "spec": self.spec, "main_tree": self.main_tree,
            "loop_start": self.loop_start,
            "variables": [{"name": v.name, "label": v.label, "group": v.group}
                          for v in self.variables],
            "nodes": [{"path": n.path, "id": n.id, "file": n.location.file,
                       "line": n.location.line, "column": n.location.column, "xml": n.xml}
                      for n in self.nodes],
            "initial": dict(self.initial),
            "steps": [{"tick": s.tick, "inputs": dict(s.inputs), "state": dict(s.state)}
                      for s in self.steps],
            "replay": dict(self.replay),
        }

    @staticmethod
    def from_json(data: Any, path: str) -> Trace:
        """Read a trace written by `to_json`; a file that is not one, or one whose fields
        do not have the types `to_json` writes, is an InputError."""
        where = Location(path, 1)
        if not isinstance(data, dict) or data.get("format") != TRACE_FORMAT:
            raise InputError("not a btverify trace file", where,
                             hint="traces are written by `btverify check --trace-dir DIR`")
        version = data.get("version")
        if version != TRACE_VERSION or isinstance(version, bool):
            raise InputError(f"trace format version {json.dumps(version)} is not supported "
                             f"(this btverify reads version {TRACE_VERSION})", where)
        top = _Field(data, "", where)
        steps = tuple(TraceStep(step.get("tick", int), step.get("inputs", dict),
                                step.get("state", dict))
                      for step in top.items("steps"))
        if not steps:
            raise top.error("steps", "lists no tick")
        loop_start = top.get("loop_start", int, optional=True)
        if loop_start is not None and not 0 <= loop_start < len(steps):
            raise top.error("loop_start", f"is {loop_start}, not the index of a step")
        replay = _Field(top.get("replay", dict, optional=True) or {}, "replay", where)
        for choice in replay.items("choices", optional=True):
            choice.get("sensors", dict, optional=True)
            choice.get("writes", dict, optional=True)
            outcomes = choice.get("outcomes", dict, optional=True) or {}
            for uid, answers in outcomes.items():
                if not uid.isdigit() or not isinstance(answers, list) or not all(
                        isinstance(answer, str) for answer in answers):
                    raise choice.error("outcomes", "must map node uids to lists of statuses")
        havoc = replay.get("havoc", list, optional=True) or []
        if not all(isinstance(node_id, str) for node_id in havoc):
            raise replay.error("havoc", "must list node IDs")
        return Trace(
            property=top.get("property", str), formula=top.get("formula", str),
            tree=top.get("tree", str), spec=top.get("spec", str),
            main_tree=top.get("main_tree", str), kind=top.get("kind", str),
            initial=top.get("initial", dict), steps=steps,
            variables=tuple(Variable(v.get("name", str), v.get("label", str),
                                     v.get("group", str)) for v in top.items("variables")),
            nodes=tuple(NodeRef(n.get("path", str), n.get("id", str),
                                Location(n.get("file", str), n.get("line", int),
                                         n.get("column", int)), n.get("xml", str))
                        for n in top.items("nodes")),
            loop_start=loop_start, replay=replay.value)


@dataclass(frozen=True)
class _Field:
    """A JSON object of a trace file, read with the type each field must have."""

    value: Mapping[str, Any]
    name: str
    where: Location

    def error(self, key: str, problem: str) -> InputError:
        dotted = f"{self.name}.{key}" if self.name else key
        return InputError(f"malformed trace file: `{dotted}` {problem}", self.where,
                          hint="traces are written by `btverify check --trace-dir DIR`; "
                               "write it again rather than editing it")

    def get(self, key: str, kind: type, optional: bool = False) -> Any:
        if key not in self.value or (optional and self.value[key] is None):
            if optional:
                return None
            raise self.error(key, "is missing")
        value = self.value[key]
        if isinstance(value, bool) or not isinstance(value, kind):
            raise self.error(key, f"must be {_JSON_TYPES[kind]}")
        return value

    def items(self, key: str, optional: bool = False) -> list[_Field]:
        """The objects of the array at `key`."""
        values = self.get(key, list, optional) or []
        fields = []
        for index, item in enumerate(values):
            name = f"{self.name + '.' if self.name else ''}{key}[{index}]"
            if not isinstance(item, dict):
                raise InputError(f"malformed trace file: `{name}` must be an object",
                                 self.where)
            fields.append(_Field(item, name, self.where))
        return fields


_JSON_TYPES = {str: "a string", int: "an integer", dict: "an object", list: "an array"}


def read_trace(path: str) -> Trace:
    raw = read_bytes(path, "trace", hint="traces are written by `btverify check --trace-dir DIR`")
    try:
        data = json.loads(raw.decode("utf-8"))
    except UnicodeDecodeError:
        raise InputError("not a JSON trace file: it is not valid UTF-8",
                         Location(path, 1)) from None
    except json.JSONDecodeError as error:
        raise InputError(f"not a JSON trace file: {error.msg}",
                         Location(path, error.lineno, error.colno)) from None
    except RecursionError:
        raise InputError("not a btverify trace file: it nests arrays or objects too deeply",
                         Location(path, 1)) from None
    except ValueError as error:  # a number of more digits than Python converts
        raise InputError(f"not a JSON trace file: {error}", Location(path, 1)) from None
    return Trace.from_json(data, path)


def is_previous_trace(path: str) -> bool:
    """Whether the file at `path` is a trace btverify wrote (any version)."""
    try:
        data = json.loads(read_bytes(path, "trace"))
    except (InputError, ValueError, RecursionError):
        return False
    return isinstance(data, dict) and data.get("format") == TRACE_FORMAT


def check_writable(path: str) -> None:
    """Refuse `path` as a trace file unless it is absent or a previous trace."""
    if os.path.lexists(path) and not is_previous_trace(path):
        raise InputError(f"{path} exists and is not a btverify trace; not overwriting it",
                         Location(path, 1), hint="choose another --trace-dir, or move this file away")


def write_trace(trace: Trace, path: str) -> None:
    """Write `trace` to `path`, replacing only a previous trace."""
    check_writable(path)
    try:
        with open(path, "w", encoding="utf-8") as handle:
            json.dump(trace.to_json(), handle, indent=1)
            handle.write("\n")
    except OSError as error:
        raise InputError(f"cannot write the trace {path}: {error.strerror}") from None


# -- the text timeline ------------------------------------------------------------------


def _show(value: Any) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def timeline(trace: Trace) -> str:
    """The trace as a table: a row per variable, a column per tick."""
    ticks = [str(step.tick) for step in trace.steps]
    if trace.is_lasso:
        ticks[trace.loop_start] = "↻" + ticks[trace.loop_start]
    rows: list[tuple[str, list[str]]] = []
    ordered = sorted(trace.variables, key=lambda v: GROUPS.index(v.group)
                     if v.group in GROUPS else len(GROUPS))
    for var in ordered:
        cells, last = [], trace.initial.get(var.name) if var.group != "input" else None
        for index, step in enumerate(trace.steps):
            source = step.inputs if var.group == "input" else step.state
            value = source.get(var.name)
            changed = index == 0 or value != last or var.group in ("input", "event")
            if var.group == "event":
                cells.append("*" if value else "")
            else:
                cells.append(_show(value) if changed else ".")
            last = value
        rows.append((f"{var.group}: {var.label}", cells))
    width = max([len("tick")] + [len(label) for label, _ in rows])
    columns = [max([len(ticks[i])] + [len(cells[i]) for _, cells in rows])
               for i in range(len(ticks))]
    lines = [" ".join(["tick".ljust(width)] + [t.rjust(w) for t, w in zip(ticks, columns)])]
    for label, cells in rows:
        lines.append(" ".join([label.ljust(width)]
                              + [c.rjust(w) for c, w in zip(cells, columns)]).rstrip())
    if trace.is_lasso:
        first = trace.steps[trace.loop_start].tick
        lines.append(f"(ticks {first}..{trace.steps[-1].tick} repeat forever: "
                     f"after tick {trace.steps[-1].tick} comes tick {first} again)")
    return "\n".join(lines)


def describe(trace: Trace) -> str:
    """Heading, timeline, and the XML lines of the nodes involved."""
    shape = ("a lasso: a prefix, then a loop repeated forever" if trace.is_lasso
             else f"{len(trace.steps)} ticks")
    parts = [f"counterexample to {trace.property} ({shape})", timeline(trace)]
    if trace.nodes:
        parts.append("nodes involved:")
        parts.extend(f"  {n.location}: {n.xml.strip() or n.id}  [{n.path}]"
                     for n in trace.nodes)
    return "\n".join(parts)


# -- building a trace from an engine result ---------------------------------------------------


_EVENT_KINDS = ("ticked", "started", "halted")


def _group(name: str) -> str | None:
    """The timeline group of a state variable of a compiled tree (None: internal)."""
    head, _, rest = name.partition(".")
    if head == "status":
        return "status"
    if head == "bb":
        return "blackboard"
    if head == "world":
        return "world"
    if head == "obs":
        kind = rest.partition(".")[0]
        if kind == "sensor":
            return "sensor"
        return "event" if kind in _EVENT_KINDS else "status"
    return None


def build_trace(compilation, result, translation, nodes, *, property_name: str,
                formula: str, tree_path: str, spec_path: str) -> Trace:
    """The `Trace` of a VIOLATED engine result on `compilation`.

    Shown: the statuses of `nodes` (the property's) and of every leaf whose status
    changes, every observation the property reads, the world and blackboard variables
    that change, and the inputs that mattered (an input the engine did not report, or
    whose guard is false in a tick, is shown as `-`). Monitor variables and node
    memories are left out.
    """
    system = translation.query.system
    hidden = set(translation.monitor_names)
    initial = {k: v for k, v in result.trace_init.items() if k not in hidden}
    steps: list[TraceStep] = []
    before = dict(result.trace_init)
    for index, step in enumerate(result.trace):
        chosen = {i.name: step.inputs.get(i.name, default_value(i.sort))
                  for i in system.inputs}
        known = {**before, **chosen}
        inputs = {i.name: (step.inputs[i.name]
                           if i.name in step.inputs and evaluate(i.guard, known) else None)
                  for i in system.inputs}
        state = {k: v for k, v in step.state.items() if k not in hidden}
        steps.append(TraceStep(index + 1, inputs, state))
        before = dict(step.state)
    relevant = {f"status.{inst.uid}" for inst in nodes}
    leaves = {f"status.{inst.uid}" for inst in compilation.tree.nodes if not inst.children}
    variables = []
    for var in system.state_vars:
        group = _group(var.name)
        if group is None or var.name in hidden:
            continue
        changes = any(s.state.get(var.name) != initial.get(var.name) for s in steps)
        if (var.name in relevant or var.name.startswith("obs.")
                or (changes and (group in ("world", "blackboard") or var.name in leaves))):
            variables.append(Variable(var.name, var.label or var.name, group))
    observed = {v.name for v in variables}
    for var in system.inputs:
        if f"obs.{var.name}" in observed:  # a sensor sample the property reads: shown once
            continue
        if any(s.inputs.get(var.name) is not None for s in steps):
            variables.append(Variable(var.name, var.label or var.name, "input"))
    choices = []
    before = dict(result.trace_init)
    for step in result.trace:
        view = compilation.choices(before, step.inputs)
        choices.append(_json_keys(view))
        before = dict(step.state)
    return Trace(
        property=property_name, formula=formula, tree=tree_path, spec=spec_path,
        main_tree=compilation.tree.main_tree, kind=translation.kind, initial=initial,
        steps=tuple(steps), variables=tuple(variables),
        nodes=tuple(_node_ref(inst) for inst in nodes), loop_start=result.loop_start,
        replay={"choices": choices,
                "havoc": sorted({inst.id for inst in compilation.havoc_nodes})})


def _json_keys(value):
    if isinstance(value, dict):
        return {str(k): _json_keys(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_json_keys(v) for v in value]
    return value


def _node_ref(inst) -> NodeRef:
    return NodeRef(inst.path, inst.id, inst.node.location, source_line(inst.node.location))


def source_line(location: Location) -> str:
    """The text of the line `location` points at ("" when the file cannot be read)."""
    try:
        with open(location.file, encoding="utf-8", errors="replace") as handle:
            for number, line in enumerate(handle, 1):
                if number == location.line:
                    return line.strip()
    except OSError:
        return ""
    return ""


# -- replay on the reference executor --------------------------------------------------------


@dataclass(frozen=True)
class ReplayOutcome:
    """`reproduced`, else the first tick (1-based) where the executor differs and how."""

    reproduced: bool
    tick: int | str = 0
    difference: str = ""


def replay(trace: Trace, tree=None, env=None) -> ReplayOutcome:
    """Re-run `trace` on the reference executor, the spec's leaf models
    (`btverify.leafmodels`) answering from the trace's choices, and compare every tick's
    node statuses and world variables with the trace; a trace that ends with an error
    (`ends_with`, `btverify.builtin_checks`) is compared on its last tick by that error.
    A lasso's loop is run twice, so
    that going round it again is checked too. `tree` and `env` default to loading the
    trace's files again (what `btverify replay` does)."""
    if tree is None or env is None:
        env = load_spec(trace.spec)
        tree = expand(load_tree(trace.tree), trace.main_tree)
    steps = list(trace.steps)
    choices = [_choices_from_json(c) for c in trace.replay.get("choices") or []]
    if len(choices) != len(steps):
        raise InputError("the trace has no replay data for every tick",
                         Location(trace.tree, 1), hint="write traces with btverify check")
    if trace.is_lasso:
        steps += steps[trace.loop_start:]
        choices += choices[trace.loop_start:]
    defaults = {name: domain_sort(f"sensor.{name}", sensor.domain).values()[0]
                for name, sensor in env.sensors.items()}
    oracle = ScriptedOracle(choices, defaults)
    world = initial_world(env)
    board = Blackboard()
    for key, value in env.blackboard.items():
        board.set(key, value)
    leaves = model_leaves(env, world, oracle, tuple(trace.replay.get("havoc") or ()))
    executor = Executor(tree, leaves, blackboard=board)
    _check_nodes(trace, {node.uid for node in executor.nodes})
    for index, step in enumerate(steps):
        if index:
            executor.advance(env.tick_period_ms)
        oracle.next_tick()
        record = executor.tick()
        tick = step.tick if index < len(trace.steps) else f"{step.tick} (second time round)"
        ending = trace.replay.get("ends_with") if index == len(steps) - 1 else None
        if ending is not None:
            difference = check_ending(ending, record.error, board, world)
            return ReplayOutcome(not difference, tick, difference)
        if record.error is not None:
            return ReplayOutcome(False, tick, f"the executor raised: {record.error}")
        difference = _difference(step.state, executor, world)
        if difference:
            return ReplayOutcome(False, tick, difference)
    return ReplayOutcome(True)


def _check_nodes(trace: Trace, uids: set[int]) -> None:
    """Every node status the trace shows is of a node of the tree."""
    for step in trace.steps:
        for name in step.state:
            head, _, uid = name.partition(".")
            if head == "status" and not (uid.isdigit() and int(uid) in uids):
                raise InputError(f"the trace does not match its tree: it shows `{name}`, "
                                 "and no node of the tree has that uid",
                                 Location(trace.tree, 1),
                                 hint="was the tree changed since the trace was written?")


def _choices_from_json(view: Mapping[str, Any]) -> dict:
    """`Compilation.choices` as it was before JSON turned its uid keys into strings."""
    return {"sensors": dict(view.get("sensors") or {}),
            "outcomes": {int(uid): list(answers)
                         for uid, answers in (view.get("outcomes") or {}).items()},
            "writes": dict(view.get("writes") or {})}


def _difference(state: Mapping[str, Any], executor, world: Mapping[str, Any]) -> str:
    for name, expected in state.items():
        head, _, rest = name.partition(".")
        if head == "status":
            actual = executor.status(int(rest)).name
        elif head == "world":
            actual = world.get(rest)
        else:
            continue
        if actual != expected:
            return f"{name} is {_show(actual)} on the executor, {_show(expected)} in the trace"
    return ""
