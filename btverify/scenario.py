"""The conformance scenario and trace formats (docs/semantics/FORMAT.md), and running
a scenario on the reference executor.

`load_scenario(path)` reads and checks a scenario (`InputError` on bad input);
`run_scenario(tree_path, scenario)` builds the tree as BT.CPP 4.8.2 would (every file
with the 4.8 node table), runs the steps and returns the trace as a JSON-ready dict in
exactly the golden traces' shape. Values keep their type inside the executor; the trace
renders them as the behaviortreepy binding shows them (a bool as 0/1).
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from typing import Mapping

from btverify import __version__
from btverify.document import Document, Location, NodeKind
from btverify.errors import InputError
from btverify.executor import (
    BUILTIN_NODES, SCRIPTED_CHOICES, Blackboard, Callback, Clock, CreationError,
    EngineError, Executor, StatusChange, TickRecord, check_portless_leaf,
    check_scripted_leaves, is_condition, scripted_leaves,
)
from btverify.expand import expand
from btverify.loader import load
from btverify.project import TreeSources
from btverify.script.values import EMPTY
from btverify.userfile import read_json

ENGINE = {"btverify": __version__, "model_of": "BT.CPP 4.8.2"}


@dataclass(frozen=True)
class Scenario:
    """A parsed scenario; see docs/semantics/FORMAT.md for each field."""

    path: str
    purpose: str = ""
    main_tree: str | None = None
    ticks: int = 1
    tick_mode: str = "exactly_once"
    tick_period_ms: float = 0.0
    sleep_before_ms: Mapping[int, float] = field(default_factory=dict)
    stop_when_done: bool = False
    halt_at_end: bool = False
    blackboard: Mapping[str, object] = field(default_factory=dict)
    blackboard_updates: Mapping[int, Mapping[str, object]] = field(default_factory=dict)
    leaves: Mapping[str, Mapping] = field(default_factory=dict)

    def delay_before(self, step: int) -> float:
        """Virtual milliseconds that pass before step `step` (1-based)."""
        return self.sleep_before_ms.get(step, self.tick_period_ms if step > 1 else 0.0)


def load_scenario(path: str) -> Scenario:
    raw, _ = read_json(path, "scenario")
    return parse_scenario(raw, path)


SCENARIO_KEYS = ("purpose", "main_tree", "ticks", "tick_mode", "tick_period_ms",
                 "sleep_before_ms", "stop_when_done", "halt_at_end", "timing_sensitive",
                 "blackboard", "blackboard_updates", "leaves")
TICK_MODES = ("exactly_once", "once")
MAX_TICKS = 100_000
"""Most steps a scenario may run: far more than any test needs, few enough to end."""

_FORMAT_HINT = "see the scenario format in docs/semantics/FORMAT.md"


def parse_scenario(raw: object, path: str = "<scenario>") -> Scenario:
    """Check the JSON value of a scenario, field by field; errors name the field."""
    where = Location(path, 1)

    def fail(message: str) -> InputError:
        return InputError(message, where, hint=_FORMAT_HINT)

    def field_of(key: str, kinds: tuple[type, ...], description: str, default: object):
        value = raw.get(key, default)
        if value is default:
            return value
        if isinstance(value, bool) != (bool in kinds) or not isinstance(value, kinds):
            raise fail(f"`{key}` must be {description}, not {json.dumps(value)[:60]}")
        return value

    def tick_number(key: str, text: str) -> int:
        try:
            step = int(text)
        except ValueError:
            raise fail(f"`{key}` is keyed by tick numbers, not {text!r}") from None
        if not 1 <= step <= MAX_TICKS:
            raise fail(f"`{key}`: tick {step} is not between 1 and {MAX_TICKS}")
        return step

    def milliseconds(key: str, value: object) -> float:
        if isinstance(value, bool) or not isinstance(value, (int, float)) \
                or not 0 <= value < float("inf"):
            raise fail(f"`{key}` must be a number of milliseconds >= 0, not "
                       f"{json.dumps(value)[:60]}")
        return float(value)

    if not isinstance(raw, dict):
        raise fail("a scenario is a JSON object")
    for key in raw:
        if key not in SCENARIO_KEYS:
            raise fail(f"unknown scenario field `{key}`")
    mode = field_of("tick_mode", (str,), f"one of {', '.join(TICK_MODES)}", "exactly_once")
    if mode not in TICK_MODES:
        raise fail(f"`tick_mode` must be one of {', '.join(TICK_MODES)}, not {mode!r}")
    ticks = field_of("ticks", (int,), "a number of ticks", 1)
    if not 0 <= ticks <= MAX_TICKS:
        raise fail(f"`ticks` must be between 0 and {MAX_TICKS}, not {ticks}")
    sleeps = field_of("sleep_before_ms", (dict,), "an object {tick: milliseconds}", {})
    board = field_of("blackboard", (dict,), "an object {key: value}", {})
    updates = field_of("blackboard_updates", (dict,), "an object {tick: {key: value}}", {})
    for step, update in updates.items():
        if not isinstance(update, dict):
            raise fail(f"`blackboard_updates` of tick {step} must be an object {{key: value}}")
    for key, value in list(board.items()) + [
            item for update in updates.values() for item in update.items()]:
        if value is not None and not isinstance(value, (bool, int, float, str)):
            raise fail(f"blackboard value of {key!r} must be a number, a boolean, a string "
                       f"or null, not {json.dumps(value)[:60]}")
    leaves = field_of("leaves", (dict,), "an object {node ID: leaf}", {})
    _check_leaves(leaves, fail)
    for key in ("stop_when_done", "halt_at_end", "timing_sensitive"):
        field_of(key, (bool,), "true or false", False)
    return Scenario(
        path=path, purpose=field_of("purpose", (str,), "a string", ""),
        main_tree=field_of("main_tree", (str,), "a BehaviorTree ID", None), ticks=ticks,
        tick_mode=mode,
        tick_period_ms=milliseconds("tick_period_ms", raw.get("tick_period_ms", 0)),
        sleep_before_ms={tick_number("sleep_before_ms", k): milliseconds("sleep_before_ms", v)
                         for k, v in sleeps.items()},
        stop_when_done=raw.get("stop_when_done", False),
        halt_at_end=raw.get("halt_at_end", False), blackboard=board,
        blackboard_updates={tick_number("blackboard_updates", k): v
                            for k, v in updates.items()},
        leaves=leaves)


def _check_leaves(leaves: Mapping[str, object], fail) -> None:
    """The JSON shape of every leaf and instance override, then what the executor's
    scripted leaves check (`btverify.executor.scripted`), so that a bad leaf is reported
    when the scenario is read, not when the tree is built."""
    for node_id, leaf in leaves.items():
        where = f"leaves.{node_id}"
        if not isinstance(leaf, dict):
            raise fail(f"`{where}` must be an object with a `kind`")
        overrides = leaf.get("instances", {})
        if not isinstance(overrides, dict) or not all(
                isinstance(override, dict) for override in overrides.values()):
            raise fail(f"`{where}.instances` must be an object {{instance: leaf}}")
        for name, spec in [("", leaf)] + [(f".instances.{k}", v) for k, v in overrides.items()]:
            for key in SCRIPTED_CHOICES:
                if key in spec and key != "returns" and not isinstance(spec[key], list):
                    raise fail(f"`{where}{name}.{key}` must be an array")
            episodes = list(spec.get("episodes", ())) + [spec.get("default")]
            for episode in episodes:
                if isinstance(episode, dict):
                    running = episode.get("running", 0)
                elif isinstance(episode, int):
                    running = episode
                else:
                    continue  # a status name, or no episode: the executor's check says
                if isinstance(running, bool) or not isinstance(running, int) or running < 0:
                    raise fail(f"`{where}{name}`: an episode's `running` must be a number "
                               f"of ticks >= 0, not {json.dumps(running)[:60]}")
    try:
        check_scripted_leaves(leaves)
    except InputError as error:
        raise fail(error.message) from None


def render_value(value: object) -> object:
    """A blackboard value as the binding reads it back (bool -> 0/1, no value -> null)."""
    if value is EMPTY or value is None:
        return None
    if isinstance(value, bool):
        return int(value)
    if isinstance(value, (int, float, str)):
        return value
    return str(value)


def render_blackboard(values: Mapping[str, object]) -> dict:
    return {key: render_value(value) for key, value in sorted(values.items())}


def _write_all(blackboard: Blackboard, values: Mapping[str, object]) -> list[str]:
    """Write (or, for None, unset) each value; the refused writes as "key: message"."""
    errors = []
    for key, value in values.items():
        try:
            if value is None:
                blackboard.unset(key)
            else:
                blackboard.set(key, value)
        except EngineError as error:
            errors.append(f"{key}: {error.message}")
    return errors


class TraceRenderer:
    """Names nodes by trace key and renders events, statuses and records."""

    def __init__(self, executor: Executor):
        self.executor = executor
        paths = [node.path for node in executor.nodes]
        self.keys = {node.uid: (node.path if paths.count(node.path) == 1
                                else f"{node.path}#{node.uid}")
                     for node in executor.nodes}

    def nodes(self) -> list[dict]:
        out = []
        positions = {self.executor.tree.root.uid: "0"}
        for instance in self.executor.tree.root.walk():
            for index, child in enumerate(instance.children):
                positions[child.uid] = f"{positions[instance.uid]}.{index}"
        parents = {child.uid: instance.uid for instance in self.executor.tree.root.walk()
                   for child in instance.children}
        for node in self.executor.nodes:
            instance = node.instance
            entry = {"key": self.keys[node.uid], "uid": node.uid, "path": node.path,
                     "name": node.name, "id": instance.id, "kind": self.kind(node),
                     "pos": positions[node.uid], "tree": instance.tree_id,
                     "parent": parents.get(node.uid),
                     "children": [child.uid for child in instance.children]}
            ports = self.ports(node)
            if ports:
                entry["ports"] = ports
            if instance.node.conditions:
                entry["conditions"] = dict(instance.node.conditions)
            out.append(entry)
        return out

    @staticmethod
    def ports(node) -> dict:
        """XML port values, and the manifest's defaults of inputs the XML leaves out
        (what BT.CPP stores in the node's configuration); `_autoremap` is no port."""
        ports = {name: value for name, value in node.instance.node.ports
                 if not name.startswith("_")}
        for name, info in (node.manifest or {}).items():
            if info.direction != "output" and info.default is not None:
                ports.setdefault(name, info.default)
        return ports

    @staticmethod
    def kind(node) -> str:
        if is_condition(node):
            return "Condition"
        return node.instance.kind.value

    def event(self, event) -> str:
        key = self.keys[event.uid]
        if isinstance(event, StatusChange):
            return f"{key} {event.old.value}->{event.new.value}"
        return self.callback(event)

    def callback(self, event: Callback) -> str:
        text = f"{self.keys[event.uid]} {event.name}()"
        if event.result is not None:
            text += f"={event.result.value}"
        if event.written:
            written = {key: value for key, value in event.written}
            text += " set " + json.dumps(written, sort_keys=True)
        if event.write_errors:
            text += " set_errors " + json.dumps(list(event.write_errors))
        return text

    def statuses(self, record: TickRecord) -> dict:
        return {self.keys[uid]: status.value for uid, status in sorted(record.statuses.items())}


def build(document: Document, scenario: Scenario, root_blackboard: Blackboard) -> Executor:
    """The executor of `document` with the scenario's leaves, or the `CreationError`
    BT.CPP's `createTree` throws: a SubTree or main tree that the document does not define
    (and the other refusals of `expand`), a port on a scenario leaf (registered, as the
    binding registers them, with no ports), and what the executor's builder refuses."""
    try:
        tree = expand(document, scenario.main_tree)
    except InputError as error:
        raise CreationError(error.message, location=error.location) from None
    for instance in tree.root.walk():
        if instance.id in scenario.leaves and instance.id not in BUILTIN_NODES \
                and instance.kind is not NodeKind.SUBTREE:
            check_portless_leaf(instance)
    return Executor(tree, scripted_leaves(scenario.leaves), Clock(), root_blackboard)


def run_scenario(tree_path: str, scenario: Scenario, ticks: int | None = None,
                 sources: TreeSources | None = None) -> dict:
    """Run `scenario` on the tree in `tree_path` (with `sources`, `btverify.loader`);
    the trace (docs/semantics/FORMAT.md) as a dict."""
    trace: dict = {"engine": ENGINE, "tree_file": os.path.basename(tree_path),
                   "scenario_file": os.path.basename(scenario.path),
                   "tick_mode": scenario.tick_mode}
    if scenario.purpose:
        trace["purpose"] = scenario.purpose
    root_blackboard = Blackboard()
    errors = _write_all(root_blackboard, scenario.blackboard)
    if errors:
        trace["blackboard_errors"] = errors
    document = load(tree_path, force_version=4, sources=sources)
    try:
        executor = build(document, scenario, root_blackboard)
    except CreationError as error:
        trace["error"] = {"stage": "create", "type": error.type, "message": error.message}
        if error.location is not None:
            trace["error"]["location"] = str(error.location)
        return trace
    tree = executor.tree
    trace["main_tree"] = tree.main_tree
    renderer = TraceRenderer(executor)
    trace["nodes"] = renderer.nodes()
    trace["initial_blackboard"] = render_blackboard(root_blackboard.snapshot())
    trace["ticks"] = []
    seen_scopes: dict[str, int] = {}
    failed = False
    for step in range(1, (ticks if ticks is not None else scenario.ticks) + 1):
        executor.advance(scenario.delay_before(step))
        entry: dict = {"tick": step}
        if step in scenario.blackboard_updates:
            entry["blackboard_updates"] = scenario.blackboard_updates[step]
            errors = _write_all(root_blackboard, scenario.blackboard_updates[step])
            if errors:
                entry["blackboard_update_errors"] = errors
        record = executor.tick(scenario.tick_mode)
        if record.events_before:
            entry["events_before_tick"] = [renderer.event(e) for e in record.events_before]
        entry["root"] = record.root.value if record.root is not None else None
        if record.error is not None:
            entry["error"] = {"type": record.error.type, "message": record.error.message}
        entry["callbacks"] = [renderer.callback(e) for e in record.callbacks]
        entry["events"] = [renderer.event(e) for e in record.events]
        entry["status"] = renderer.statuses(record)
        entry["blackboard"] = render_blackboard(record.blackboard)
        _note_scopes(executor, record, seen_scopes)
        if seen_scopes:
            entry["subtree_blackboards"] = {
                path: render_blackboard(executor.blackboard(uid).snapshot())
                for path, uid in sorted(seen_scopes.items())}
        trace["ticks"].append(entry)
        if record.error is not None:
            failed = True
            break
        if scenario.stop_when_done and record.root is not None and record.root.completed:
            break
    if scenario.halt_at_end and not failed:
        record = executor.halt()
        halt = {"callbacks": [renderer.callback(e) for e in record.callbacks],
                "events": [renderer.event(e) for e in record.events],
                "status": renderer.statuses(record),
                "blackboard": render_blackboard(record.blackboard)}
        if record.events_before:
            halt["events_before_halt"] = [renderer.event(e) for e in record.events_before]
        if record.error is not None:
            halt["error"] = {"type": record.error.type, "message": record.error.message}
        trace["halt"] = halt
    return trace


def _note_scopes(executor: Executor, record: TickRecord, seen: dict[str, int]) -> None:
    """SubTree scopes holding a custom leaf that got tick()/onStart() (what the golden
    traces can see), by SubTree path."""
    for event in record.callbacks:
        if event.name not in ("tick", "onStart") or "/" not in event.path:
            continue
        prefix = event.path.rsplit("/", 1)[0]
        scope = executor.node(event.uid).instance.scope
        if scope:
            seen.setdefault(prefix, scope)
