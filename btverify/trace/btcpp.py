"""Replay on BehaviorTree.CPP 4.8.2 itself, through `behaviortreepy` (the optional
extra `btverify[btcpp]`): `btverify replay TRACE --engine btcpp`.

The trace is first re-run on the reference executor (`btverify.trace.replay`), which
records what every custom leaf did: each callback (`tick`, `onStart`, `onRunning`,
`onHalted`), its result and the blackboard entries it wrote. The tree file is then
built by BT.CPP's own factory, with each custom leaf ID registered as the node class the
spec's model gives it (condition, sync action, stateful action) and answering, per
instance uid, with exactly those recorded results and writes. What BT.CPP does with
them, the status of every node, is what is compared: BT.CPP's FileLogger2 log of the run
(`btverify.trace.btlog` reads it) must show the same status changes, in the same order,
as the executor, and every tick must return the same root status; a leaf called with a
callback other than the recorded one, or more often, is a difference too.

Controls and decorators BT.CPP 4.8.2 does not have (Nav2's, the spec's havoc controls,
a misspelled ID) are refused before BT.CPP is asked (`not_in_btcpp`): BT.CPP builds such a
tree only with the plugin library that registers them, and behaviortreepy cannot stand
in for one from Python: its factory registers leaves and simple decorators only, and a
simple decorator (BT.CPP's SimpleDecoratorNode) ticks its child before its callback, so
a node that decides whether to tick its child (RateController) cannot be one.

World variables and sensor samples exist only in the spec's models, not in BT.CPP; they
are fixed by the recorded leaf behaviour. Delay, Timeout and Sleep run on BT.CPP's wall
clock: when one of them runs in the trace, the ticks are spaced by the spec's tick period
in real time (BT.CPP's time is then a little later than the executor's virtual time,
never earlier; a difference would be reported, never hidden).
"""

from __future__ import annotations

import os
import tempfile
import time
from collections import deque
from dataclasses import dataclass

from lxml import etree

from btverify.document import CONDITION_ATTRIBUTES, Location
from btverify.errors import InputError
from btverify.executor import Callback, ConditionNode, StatefulActionNode, StatusChange
from btverify.nodes import registry
from btverify.trace.btlog import decode
from btverify.trace.model import InstanceRef, Trace
from btverify.trace.replay import ReplayOutcome, start_run, tick_run
from btverify.userfile import read_bytes

TIMED = ("Delay", "Timeout", "Sleep")


@dataclass(frozen=True)
class _Call:
    name: str
    result: str | None
    written: tuple[tuple[str, object], ...]


def _engine():
    try:
        import behaviortreepy
    except ImportError:
        raise InputError("replaying on BehaviorTree.CPP needs behaviortreepy",
                         hint="pip install 'btverify[btcpp]'") from None
    return behaviortreepy


def _executor_run(trace: Trace, tree, env):
    """(per uid the recorded callbacks, the status changes, root results, node kinds)."""
    run = start_run(trace, tree, env)
    calls: dict[int, deque[_Call]] = {}
    changes, roots = [], []
    for index in range(len(trace.steps)):
        record = tick_run(run, index)
        for event in (*record.events_before, *record.events):
            if isinstance(event, Callback):
                calls.setdefault(event.uid, deque()).append(
                    _Call(event.name, event.result.name if event.result else None,
                          event.written))
            elif isinstance(event, StatusChange):
                changes.append((index + 1, event.uid, event.new.name))
        roots.append(None if record.root is None else record.root.name)
        if record.error is not None or trace.steps[index].state.get("ended") is True:
            break
    kinds = {}
    for node in run.executor.nodes:
        if isinstance(node, StatefulActionNode):
            kinds[node.uid] = "stateful"
        elif isinstance(node, ConditionNode):
            kinds[node.uid] = "condition"
        elif not node.children and node.instance.id in _custom_ids(env, trace):
            kinds[node.uid] = "action"
    return calls, changes, roots, kinds


def _custom_ids(env, trace: Trace) -> set[str]:
    return set(env.leaves) | set(trace.replay.get("havoc") or ())


class _Leaves:
    """The custom leaves as BT.CPP callbacks answering from the recorded calls."""

    def __init__(self, bt, calls: dict[int, deque[_Call]]):
        self.bt, self.calls = bt, calls
        self.problem = ""

    def answer(self, node, callback: str):
        queue = self.calls.get(node.uid())
        expected = queue.popleft() if queue else None
        if expected is None or expected.name != callback:
            if not self.problem:
                said = f"{expected.name}()" if expected else "nothing more"
                self.problem = (f"BT.CPP called {node.full_path()} {callback}(), the "
                                f"executor recorded {said}")
            return self.bt.NodeStatus.FAILURE
        for key, value in expected.written:
            _write(node.config().blackboard, key, value)
        return getattr(self.bt.NodeStatus, expected.result) if expected.result else None

    def register(self, factory, node_id: str, kind: str) -> None:
        if kind == "stateful":
            factory.register_simple_stateful_action(
                node_id, lambda n: self.answer(n, "onStart"),
                lambda n: self.answer(n, "onRunning"),
                lambda n: self.answer(n, "onHalted"))
        elif kind == "condition":
            factory.register_simple_condition(node_id, lambda n: self.answer(n, "tick"))
        else:
            factory.register_simple_action(node_id, lambda n: self.answer(n, "tick"))


def _write(blackboard, key: str, value) -> None:
    if isinstance(value, bool):
        blackboard.set_bool(key, value)
    elif isinstance(value, int):
        blackboard.set_int(key, value)
    elif isinstance(value, float):
        blackboard.set_double(key, value)
    else:
        blackboard.set_string(key, str(value))


def not_in_btcpp(trace: Trace) -> tuple[InstanceRef, ...]:
    """The instances of the trace's tree that are a control node or decorator (a node
    with children) of no BehaviorTree.CPP 4.8.2 builtin ID: what behaviortreepy cannot
    build."""
    parents = {i.parent for i in trace.instances}
    return tuple(i for i in trace.instances if i.kind != "SubTree"
                 and (i.uid in parents or i.kind in ("Control", "Decorator"))
                 and registry.builtin(i.id, 4) is None)


def _refuse_unbuildable(trace: Trace) -> None:
    missing = not_in_btcpp(trace)
    if not missing:
        return
    nav2 = registry.pack("nav2")
    ids = list(dict.fromkeys(i.id for i in missing))
    ours, others = [i for i in ids if i in nav2], [i for i in ids if i not in nav2]
    named = "; ".join(([f"Nav2's {', '.join(ours)}"] if ours else [])
                      + ([", ".join(others)] if others else []))
    raise InputError(
        "cannot replay on BehaviorTree.CPP: the tree uses control nodes or decorators "
        f"that BehaviorTree.CPP 4.8.2 does not have ({named}); BT.CPP builds the "
        "tree only with the plugin library that registers them, and behaviortreepy "
        "registers leaves and simple decorators only (the trace reproduces on the "
        "reference executor, which models these nodes)", missing[0].location,
        hint="replay it with --engine executor; on BehaviorTree.CPP, in the application "
             "that loads the plugin (Nav2's bt_navigator for Nav2 nodes)")


def replay_on_btcpp(trace: Trace, tree, env) -> ReplayOutcome:
    """Re-run `trace` on BehaviorTree.CPP (its recorded tree, expanded as `tree`, with
    spec `env`) and compare its status changes with the reference executor's. A tree
    with a control node or decorator BT.CPP does not have is an `InputError` at that
    node (`not_in_btcpp`)."""
    _refuse_unbuildable(trace)
    bt = _engine()
    executor_run = _executor_run(trace, tree, env)
    outcome = _attempt(bt, trace, env, executor_run)
    for _ in range(TIMED_ATTEMPTS - 1 if _timed(trace, executor_run) else 0):
        if outcome.reproduced:
            break
        outcome = _attempt(bt, trace, env, executor_run)
    return outcome


def _timed(trace: Trace, executor_run) -> bool:
    """Whether a node with a timer changes status in the executor's run."""
    timed_uids = {i.uid for i in trace.instances if i.id in TIMED}
    _, expected, _, _ = executor_run
    return any(uid in timed_uids for _, uid, _ in expected)


TIMED_ATTEMPTS = 3
"""Runs of a trace whose tree has timers (Delay, Timeout, Sleep) before it is called not
reproduced. BT.CPP's timers run on wall-clock time in their own thread: on a loaded
machine a timer due at a tick's boundary can fire just after that tick, one run in
many; a disagreement of the semantics shows in every run."""


def _attempt(bt, trace: Trace, env, executor_run) -> ReplayOutcome:
    """One run of the trace on BT.CPP, compared with the executor's run (`_executor_run`:
    the leaves' recorded calls, the status changes, the root's results, leaf kinds)."""
    calls, expected, roots, kinds = executor_run
    timed = _timed(trace, executor_run)
    leaves = _Leaves(bt, calls)
    by_id = {}
    for instance in trace.instances:
        if instance.uid in kinds:
            by_id.setdefault(instance.id, kinds[instance.uid])
    board = bt.Blackboard.create()
    for key, value in env.blackboard.items():
        _write(board, key, value)
    with tempfile.TemporaryDirectory(prefix="btverify-btcpp-") as directory:
        log_path = os.path.join(directory, "run.btlog")
        copy = portless_copies(trace, os.path.join(directory, "files"),
                               _custom_ids(env, trace))
        engine_tree = _build(bt, leaves, by_id, copy, trace.main_tree, board,
                             shown_as=trace.tree)
        logger = bt.FileLogger(engine_tree, log_path)
        actual_roots = _tick_all(bt, engine_tree, len(roots), env.tick_period_ms, timed)
        time.sleep(0.05)  # FileLogger2 writes from its own thread every 10 ms
        logger.flush()
        del logger
        with open(log_path, "rb") as handle:
            log = decode(handle.read())
    problem = leaves.problem
    del engine_tree  # BT.CPP halts the tree as it destroys it: not part of the trace
    if problem:
        return ReplayOutcome(False, "?", problem)
    return _compare(expected, [(c.uid, c.status) for c in log.transitions], roots,
                    actual_roots)


_KEPT = {"name", "ID", *CONDITION_ATTRIBUTES}


def portless_copies(trace: Trace, directory: str, custom: set[str]) -> str:
    """The trace's recorded tree and includes written under `directory` with the port
    attributes of the custom leaves removed (the recorded leaves answer without them,
    and the binding cannot declare ports); the path of the tree's copy."""
    absolute = [os.path.abspath(s.path) for s in trace.sources]
    root = os.path.commonpath([os.path.dirname(p) for p in absolute])
    tree_copy = ""
    parser = etree.XMLParser(resolve_entities=False, no_network=True, huge_tree=False)
    for source, path in zip(trace.sources, absolute):
        target = os.path.join(directory, os.path.relpath(path, root))
        os.makedirs(os.path.dirname(target), exist_ok=True)
        content = source.content
        if source.role in ("tree", "include"):
            document = etree.fromstring(content, parser)
            for element in document.iter():
                node_id = element.get("ID") if element.tag in ("Action", "Condition") \
                    else element.tag
                if node_id in custom:
                    for attribute in list(element.attrib):
                        if attribute not in _KEPT:
                            del element.attrib[attribute]
            content = etree.tostring(document, encoding="UTF-8", xml_declaration=True)
        with open(target, "wb") as handle:
            handle.write(content)
        if source.path == trace.tree:
            tree_copy = target
    return tree_copy


def _build(bt, leaves: _Leaves, kinds: dict[str, str], tree_path: str, main_tree: str,
           board, *, shown_as: str | None = None):
    """The tree of the file, built by BT.CPP with the recorded leaves. The binding takes
    the XML as text, and BT.CPP resolves the text's relative `<include>`s against the
    working directory of the factory's creation: the file's directory. BT.CPP's refusal
    is an `InputError` at `shown_as` (the file the user knows), else at `tree_path`."""
    text = read_bytes(tree_path, "tree").decode("utf-8", "replace")
    previous = os.getcwd()
    try:
        os.chdir(os.path.dirname(os.path.abspath(tree_path)))
        factory = bt.BehaviorTreeFactory()
        for node_id, kind in kinds.items():
            leaves.register(factory, node_id, kind)
        factory.register_behavior_tree_from_text(text)
        return factory.create_tree(main_tree, board)
    except Exception as error:  # BT.CPP refuses to build the tree: its message
        raise InputError(f"BehaviorTree.CPP cannot build the tree: {error}",
                         Location(shown_as or tree_path, 1, 1)) from None
    finally:
        os.chdir(previous)


def _tick_all(bt, engine_tree, ticks: int, period_ms: float, timed: bool) -> list:
    names = {bt.NodeStatus.RUNNING: "RUNNING", bt.NodeStatus.SUCCESS: "SUCCESS",
             bt.NodeStatus.FAILURE: "FAILURE", bt.NodeStatus.IDLE: "IDLE",
             bt.NodeStatus.SKIPPED: "SKIPPED"}
    results = []
    for index in range(ticks):
        if index and timed:
            time.sleep(period_ms / 1000)
        try:
            results.append(names[engine_tree.tick_exactly_once()])
        except Exception:  # the engine threw: the executor's run ends in an error too
            results.append(None)
            break
    return results


def _compare(expected: list, actual: list, roots: list, actual_roots: list
             ) -> ReplayOutcome:
    for index, (tick, uid, status) in enumerate(expected):
        if index >= len(actual):
            return ReplayOutcome(False, tick, f"BT.CPP logged no change where the executor "
                                              f"sets node {uid} to {status}")
        if actual[index] != (uid, status):
            return ReplayOutcome(False, tick, f"BT.CPP sets node {actual[index][0]} to "
                                              f"{actual[index][1]}, the executor node "
                                              f"{uid} to {status}")
    if len(actual) > len(expected):
        uid, status = actual[len(expected)]
        return ReplayOutcome(False, len(roots), f"BT.CPP also sets node {uid} to {status}")
    for tick, (mine, theirs) in enumerate(zip(roots, actual_roots), 1):
        if mine != theirs:
            return ReplayOutcome(False, tick, f"the root returns {theirs} on BT.CPP, "
                                              f"{mine} on the executor")
    return ReplayOutcome(True)
