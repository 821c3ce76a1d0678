"""Runtime verification: `btverify monitor LOG --spec S [--tree T]`.

`monitor(log, spec, ...) -> MonitorReport` reads a recorded run (a FileLogger2 `.btlog`,
`btverify.monitor.btlog`, or Nav2's `behavior_tree_log` in a rosbag2,
`btverify.monitor.rosbag`), cuts it into ticks (`btverify.monitor.recording`), and
evaluates every property of the spec that a log can show (`btverify.monitor.evaluate`):
the first tick where one fails, with a timeline of its nodes like a counterexample's,
or that it held for the whole log, or why it cannot be monitored.

The tree is `--tree`, else the spec's `tree`, else (a `.btlog`) the XML the logger
stored; node names in the properties are resolved in it as `btverify check` resolves
them, and a log whose stored XML numbers nodes differently is refused.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass

from btverify.trace.build import source_line
from btverify.trace.model import NodeRef, Trace, TraceStep, Variable
from btverify.trace.timeline import timeline
from btverify.document import Location
from btverify.errors import InputError
from btverify.expand import expand
from btverify.instance import InstanceTree
from btverify.loader import load
from btverify.custom_nodes import with_custom_semantics
from btverify.monitor.btlog import read_btlog
from btverify.monitor.evaluate import Evaluator, NotMonitorable, first_violation, observe
from btverify.monitor.recording import Recording, ticks
from btverify.monitor.rosbag import TOPIC, read_rosbag
from btverify.properties import ast
from btverify.properties.safety import bad_formula
from btverify.script import ast as script
from btverify.spec.load import load as load_spec


@dataclass(frozen=True)
class Monitored:
    """One property on the log: `violated_at` the first failing tick (None: none),
    `reason` why it is not monitorable (then nothing else is set)."""

    name: str
    formula: str
    location: Location
    violated_at: int | None = None
    reason: str = ""
    timeline: str = ""


@dataclass(frozen=True)
class MonitorReport:
    log: str
    format: str
    spec: str
    tree: str
    ticks: int
    period_ms: int
    results: tuple[Monitored, ...]

    @property
    def exit_code(self) -> int:
        """1 if a property is violated in the log, else 0."""
        return 1 if any(r.violated_at for r in self.results) else 0


def read_log(path: str, topic: str = TOPIC) -> Recording:
    if path.endswith(".btlog"):
        return read_btlog(path)
    if os.path.isdir(path) or path.endswith((".mcap", ".db3")):
        return read_rosbag(path, topic)
    raise InputError(f"{path}: not a log btverify reads", Location(path, 1),
                     hint="a FileLogger2 .btlog file, or a rosbag2 (directory, .mcap, .db3)")


def monitor(log: str, spec: str, tree: str | None = None, topic: str = TOPIC,
            period_ms: int | None = None) -> MonitorReport:
    env = load_spec(spec)
    recording = read_log(log, topic)
    tree_path, instances = _tree(recording, env, tree)
    period = period_ms or env.tick_period_ms
    observed = observe(_with_uids(ticks(recording, period), instances, recording),
                       instances.root.uid)
    resolve = _resolver(instances)
    results = []
    for prop in env.properties.values():
        formula = prop.formula.tree
        base = dict(name=prop.name, formula=prop.formula.text, location=prop.formula.location)
        bad = bad_formula(formula)
        evaluator = Evaluator(resolve)
        try:
            if bad is None:
                raise NotMonitorable("a liveness property: no finite log violates it")
            evaluator.check(formula)
        except NotMonitorable as why:
            results.append(Monitored(**base, reason=str(why)))
            continue
        tick = first_violation(bad, evaluator, observed)
        shown = _timeline(prop.name, prop.formula.text, evaluator, formula, observed[:tick],
                          instances, log, spec) if tick else ""
        results.append(Monitored(**base, violated_at=tick, timeline=shown))
    return MonitorReport(log, recording.format, spec, tree_path, len(observed), period,
                         tuple(results))


def _tree(recording: Recording, env, tree: str | None) -> tuple[str, InstanceTree]:
    path = tree or (os.path.join(os.path.dirname(env.path), env.tree) if env.tree else None)
    if path is not None:
        instances = with_custom_semantics(expand(load(path), env.main_tree), env)
        if recording.tree_xml is not None:
            _same_numbering(recording, instances)
        return path, instances
    if recording.tree_xml is None:
        raise InputError(f"{recording.path}: a {recording.format} log does not hold the "
                         "tree", hint="give the tree with --tree, or `tree` in the spec")
    with tempfile.TemporaryDirectory() as directory:
        stored = os.path.join(directory, "logged_tree.xml")
        with open(stored, "wb") as handle:
            handle.write(recording.tree_xml)
        document = load(stored)
        return recording.path, expand(document, next(iter(document.trees)))


def _same_numbering(recording: Recording, instances: InstanceTree) -> None:
    from btverify.xmlsafe import parse_bytes

    logged = parse_bytes(recording.tree_xml, recording.path).root
    for element in logged.iter():
        uid = element.get("_uid") if isinstance(element.tag, str) else None
        if uid is None or not uid.isdigit():
            continue
        name = element.get("name") or element.get("ID") or element.tag
        number = int(uid)
        inst = instances.nodes[number - 1] if 0 < number <= len(instances.nodes) else None
        if inst is None or inst.name != name:
            raise InputError(f"{recording.path}: node {number} of the log is {name!r}, "
                             f"but {inst.name if inst else 'no node'!r} in the tree",
                             Location(recording.path, 1),
                             hint="give the tree the log was recorded from (--tree)")


def _with_uids(all_ticks, instances: InstanceTree, recording: Recording):
    """Changes without a uid (old Nav2 logs) get the uid of the node of their name."""
    by_name: dict[str, list[int]] = {}
    for inst in instances.nodes:
        by_name.setdefault(inst.name, []).append(inst.uid)
    fixed = []
    for changes in all_ticks:
        out = []
        for change in changes:
            if change.uid == 0:
                uids = by_name.get(change.name, [])
                if len(uids) != 1:
                    raise InputError(f"{recording.path}: the log names node {change.name!r} "
                                     f"without a uid, and the tree has {len(uids)} of that "
                                     "name", Location(recording.path, 1))
                change = type(change)(change.time_us, uids[0], change.status, change.name)
            out.append(change)
        fixed.append(tuple(out))
    return fixed


def _resolver(instances: InstanceTree):
    """Node text -> uid, by path, else unique `name`, else unique display name (the
    rules of `btverify check`)."""
    def resolve(text: str, where) -> int:
        exact = [i for i in instances.nodes if i.path == text]
        named = exact or [i for i in instances.nodes if i.node.name == text] or \
            [i for i in instances.nodes if i.name == text]
        if len(named) != 1:
            raise NotMonitorable(f"\"{text}\" names {len(named)} nodes of the tree")
        return named[0].uid
    return resolve


def _timeline(name, formula_text, evaluator, formula, observed, instances, log, spec) -> str:
    """The ticks up to the violation, as a counterexample's timeline of the property's
    nodes."""
    uids = []
    for node in ast.walk(formula):
        if isinstance(node, ast.Atom):
            for call in _calls(node.expr):
                uid = evaluator.resolve(Evaluator._node_text(call.args[0]), call)
                if uid not in uids:
                    uids.append(uid)
    variables, steps = [], []
    for uid in uids:
        inst = instances.nodes[uid - 1]
        variables += [Variable(f"status.{uid}", f"status of {inst.path}", "status"),
                      Variable(f"returned.{uid}", f"{inst.path} returned", "status"),
                      Variable(f"started.{uid}", f"{inst.path} started", "event"),
                      Variable(f"halted.{uid}", f"{inst.path} halted", "event")]
    for k, tick in enumerate(observed):
        state = {}
        for uid in uids:
            state[f"status.{uid}"] = tick.status.get(uid, "IDLE")
            state[f"returned.{uid}"] = tick.returned.get(uid, "-")
            state[f"started.{uid}"] = uid in tick.started
            state[f"halted.{uid}"] = uid in tick.halted
        steps.append(TraceStep(k + 1, {}, state))
    initial = {f"status.{uid}": "IDLE" for uid in uids}
    nodes = tuple(NodeRef(i.path, i.id, i.node.location, source_line(i.node.location))
                  for i in (instances.nodes[u - 1] for u in uids))
    trace = Trace(name, formula_text, log, spec, instances.main_tree, "safety", initial,
                  tuple(steps), tuple(variables), nodes)
    return timeline(trace)


def _calls(expr):
    stack = [expr]
    while stack:
        node = stack.pop()
        if isinstance(node, script.Call):
            yield node
        elif isinstance(node, script.Comparison):
            stack.extend(node.operands)
        elif isinstance(node, script.Unary):
            stack.append(node.operand)
        elif isinstance(node, script.Binary):
            stack.extend((node.left, node.right))
