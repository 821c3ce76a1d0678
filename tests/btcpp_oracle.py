"""Our driver of behaviortreepy (the real BehaviorTree.CPP 4.8.2) for differential tests.

`run_btcpp(xml, leaves, ticks, ...)` builds the tree in the real engine with scripted
custom leaves (the scenario `leaves` format, through `btverify.executor.scripted`, so
that both engines get the very same leaf behaviour) and returns what the binding lets
us observe, per step: the root result or the exception text, every event in order
(status changes as `name OLD->NEW`, leaf callbacks as `name onStart()=RUNNING`), and
the root blackboard as the binding reads it back.

How events are observed: a `StdCoutLogger` prints every status change synchronously to
file descriptor 1, which is redirected to a temporary file while the tree runs; the
leaf callbacks write marker lines into the same descriptor, so the file holds the exact
interleaving. Node names must be unique in the tree (the logger prints names).
"""

from __future__ import annotations

import ctypes
import os
import re
import sys
import tempfile
from dataclasses import dataclass, field

import behaviortreepy as bt

from btverify.executor.scripted import leaf_script, spec_for

STATUS = {bt.NodeStatus.IDLE: "IDLE", bt.NodeStatus.RUNNING: "RUNNING",
          bt.NodeStatus.SUCCESS: "SUCCESS", bt.NodeStatus.FAILURE: "FAILURE",
          bt.NodeStatus.SKIPPED: "SKIPPED"}
BY_NAME = {name: status for status, name in STATUS.items()}
_ANSI = re.compile(r"\x1b\[[0-9;]*m")
_TRANSITION = re.compile(r"^\[[0-9.]+\]: (.*) (\w+) -> (\w+)$")
_MARK = "@@"
_libc = ctypes.CDLL(None)


@dataclass
class Step:
    root: str | None
    error: str | None
    events: list[str] = field(default_factory=list)
    blackboard: dict = field(default_factory=dict)


@dataclass
class Run:
    create_error: str | None = None
    steps: list[Step] = field(default_factory=list)
    halt: Step | None = None


def read_entry(blackboard, key):
    """An entry's value as the binding shows it: str, int (bools too), float or None."""
    try:
        text = blackboard.get_string(key)
    except Exception:
        return None
    try:
        blackboard.get_bool(key)
    except Exception as error:
        if any(word in str(error) for word in ("std::string", "SimpleString", "basic_string")):
            return text
    if re.fullmatch(r"-?[0-9]+", text):
        return int(text)
    try:
        return blackboard.get_double(key)
    except Exception:
        return text


def dump(blackboard) -> dict:
    return {key: read_entry(blackboard, key) for key in sorted(blackboard.get_keys())}


def write(blackboard, key, value) -> None:
    if isinstance(value, bool):
        blackboard.set_bool(key, value)
    elif isinstance(value, int):
        blackboard.set_int(key, value)
    elif isinstance(value, float):
        blackboard.set_double(key, value)
    else:
        blackboard.set_string(key, value)


class _Recorder:
    """Writes marker lines into fd 1 while the tree runs; holds the leaf scripts."""

    def __init__(self, leaves: dict):
        self.leaves = leaves
        self.scripts = {}
        self.step = 0
        self.errors: list[str] = []

    def mark(self, text: str) -> None:
        _libc.fflush(None)
        os.write(1, (_MARK + text + "\n").encode())

    def script(self, node, leaf_id):
        if node.uid() not in self.scripts:
            spec = spec_for(self.leaves[leaf_id], node.name(), node.full_path())
            self.scripts[node.uid()] = leaf_script(spec, leaf_id)
        return self.scripts[node.uid()]

    def result(self, node, callback: str, result) -> object:
        for key, value in result.writes:
            try:
                write(node.config().blackboard, key, value)
            except Exception as error:  # a refused write: reported, as the harness does
                self.errors.append(f"{key}: {error}")
        self.mark(f"{node.name()} {callback}()={result.status.value}")
        return BY_NAME[result.status.value]

    def factory(self) -> "bt.BehaviorTreeFactory":
        factory = bt.BehaviorTreeFactory()
        for leaf_id, spec in self.leaves.items():
            if spec["kind"] == "condition":
                factory.register_simple_condition(leaf_id, self._tick(leaf_id))
            elif spec["kind"] == "sync_action":
                factory.register_simple_action(leaf_id, self._tick(leaf_id))
            else:
                factory.register_simple_stateful_action(leaf_id, *self._stateful(leaf_id))
        return factory

    def _tick(self, leaf_id):
        def tick(node):
            return self.result(node, "tick", self.script(node, leaf_id).next_result(self.step))
        return tick

    def _stateful(self, leaf_id):
        def on_start(node):
            return self.result(node, "onStart", self.script(node, leaf_id).on_start(self.step))

        def on_running(node):
            return self.result(node, "onRunning",
                               self.script(node, leaf_id).on_running(self.step))

        def on_halted(node):
            self.script(node, leaf_id).on_halted()
            self.mark(f"{node.name()} onHalted()")
        return on_start, on_running, on_halted


def run_btcpp(xml: str, leaves: dict, ticks: int, mode: str = "exactly_once",
              blackboard: dict | None = None, halt_at_end: bool = False) -> Run:
    recorder = _Recorder(leaves)
    factory = recorder.factory()
    root_blackboard = bt.Blackboard.create()
    for key, value in (blackboard or {}).items():
        write(root_blackboard, key, value)
    run = Run()
    with tempfile.TemporaryFile() as capture:
        sys.stdout.flush()
        _libc.fflush(None)
        saved = os.dup(1)
        os.dup2(capture.fileno(), 1)
        try:
            try:
                tree = factory.create_tree_from_text(xml, root_blackboard)
            except Exception as error:
                run.create_error = str(error)
                return run
            logger = bt.StdCoutLogger(tree)
            outcomes = []
            for step in range(1, ticks + 1):
                recorder.step = step
                recorder.mark("STEP")
                try:
                    result = tree.tick_once() if mode == "once" else tree.tick_exactly_once()
                    outcomes.append((STATUS[result], None, dump(root_blackboard)))
                except Exception as error:
                    outcomes.append((None, str(error), dump(root_blackboard)))
                    break
            if halt_at_end and outcomes and outcomes[-1][1] is None:
                recorder.mark("HALT")
                tree.halt_tree()
                outcomes.append(("halt", None, dump(root_blackboard)))
            logger.flush()
            _libc.fflush(None)
            recorder.mark("END")
            del logger
            del tree
        finally:
            _libc.fflush(None)
            os.dup2(saved, 1)
            os.close(saved)
        capture.seek(0)
        lines = capture.read().decode("utf-8", "replace").splitlines()
    blocks: list[list[str]] = []
    for raw in lines:
        line = _ANSI.sub("", raw)
        if line.startswith(_MARK):
            text = line[len(_MARK):]
            if text in ("STEP", "HALT", "END"):
                blocks.append([])
            elif blocks:
                blocks[-1].append(text)
            continue
        match = _TRANSITION.match(line)
        if match and blocks:
            blocks[-1].append(f"{match.group(1).rstrip()} {match.group(2)}->{match.group(3)}")
    for (root, error, board), events in zip(outcomes, blocks):
        step = Step(root if root != "halt" else None, error, events, board)
        if root == "halt":
            run.halt = step
        else:
            run.steps.append(step)
    if recorder.errors:
        raise AssertionError(f"leaf writes refused in BT.CPP: {recorder.errors}")
    return run
