"""Replay: re-run a trace on the reference executor and compare everything it records.

The spec's leaf models (`btverify.leafmodels`) answer from the trace's choices; every
tick, every state variable the trace records whose meaning the executor can observe is
compared, by what it stands for (`btverify.trace.variables`): node statuses, the events ticked / started /
halted and what each node returned, blackboard entries (presence and value), world
variables, sensor samples and the run-time error flag; a trace that ends with an error
(`ends_with`, `btverify.builtin_checks`) is compared on its last tick by that error. A choice the models refuse (an
outcome the node cannot return then) is a difference too. A lasso's loop is run twice,
so that going round it again is checked as well.

Internal variables of the model (node memories, monitor states) have no counterpart on
the executor and are not compared; the values `<other>` (any string outside an entry's
enumerated domain) match any string.

`replay_files(trace)` first compares the files the trace was found on with those now on
disk (paths resolved against the trace file): a changed file is reported as `changed`,
never as reproduced; missing files are replaced by the trace's recorded copies.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass
from typing import Any, Mapping, Sequence

from btverify.builtin_checks import check_ending, ending_value
from btverify.compiler.domains import OTHER
from btverify.compiler.scripts import domain_sort
from btverify.compiler.variables import (
    Entry, EntryPresence, NodeEvent, NodeReturned, NodeStatus, SensorObserved, SensorSample,
    Variable, VariableTable, World,
)
from btverify.document import Location
from btverify.errors import InputError
from btverify.executor import Blackboard, CreationError, EventObserver, Executor
from btverify.expand import expand
from btverify.leafmodels import ScriptedOracle, initial_world, model_leaves
from btverify.loader import load as load_tree, recorded_sources
from btverify.custom_nodes import with_custom_semantics
from btverify.script.values import EMPTY
from btverify.spec.load import load as load_spec
from btverify.trace.model import SourceFile, Trace, sha256
from btverify.trace.timeline import show_value
from btverify.trace.variables import compiled_variables


@dataclass(frozen=True)
class ReplayOutcome:
    """`reproduced`, else the first tick (1-based) where the executor differs and how.
    `changed`: the source files that differ from the trace's copies (then nothing was
    replayed); `from_copies`: the trace's recorded copies were replayed."""

    reproduced: bool
    tick: int | str = 0
    difference: str = ""
    changed: tuple[str, ...] = ()
    from_copies: bool = False


def replay_files(trace: Trace, recorded: bool = False, engine: str = "executor"
                 ) -> ReplayOutcome:
    """Replay `trace` on the files it names, or on its recorded copies when `recorded`
    is set or the files are gone. A file that differs from its copy is `changed`.
    `engine`: "executor" (the reference executor) or "btcpp": the executor first (the
    trace must reproduce there), then BehaviorTree.CPP (`btverify.trace.btcpp`)."""
    states = {source.path: _disk_state(source) for source in trace.sources}
    changed = tuple(path for path, state in states.items() if state == "changed")
    if not trace.sources:
        raise InputError("the trace records none of the files it was found on",
                         Location(trace.tree, 1, 1), hint="write it again with btverify check")
    if changed and not recorded:
        return ReplayOutcome(False, difference="changed since the trace was written: "
                             + ", ".join(changed), changed=changed)
    if recorded or "missing" in states.values():
        with tempfile.TemporaryDirectory(prefix="btverify-replay-") as directory:
            paths = _materialise(trace.sources, directory)
            outcome = _on(engine, trace, paths.get(trace.tree), paths.get(trace.spec),
                          [paths[s.path] for s in trace.sources if s.role == "include"])
        return ReplayOutcome(outcome.reproduced, outcome.tick, outcome.difference,
                             from_copies=True)
    return _on(engine, trace, trace.tree, trace.spec,
               [s.path for s in trace.sources if s.role == "include"])


def _on(engine: str, trace: Trace, tree_path: str | None, spec_path: str | None,
        includes: list[str]) -> ReplayOutcome:
    tree, env = _loaded(trace, tree_path, spec_path, includes)
    outcome = replay(trace, tree, env)
    if engine == "btcpp" and outcome.reproduced:
        from btverify.trace.btcpp import replay_on_btcpp
        return replay_on_btcpp(trace, tree, env)
    return outcome


def _disk_state(source: SourceFile) -> str:
    try:
        with open(source.path, "rb") as handle:
            content = handle.read(len(source.content) + 1)
    except OSError:
        return "missing"
    return "same" if sha256(content) == source.digest else "changed"


def _materialise(sources: Sequence[SourceFile], directory: str) -> dict[str, str]:
    """Write the copies under `directory`, keeping their relative layout."""
    absolute = [os.path.abspath(s.path) for s in sources]
    root = os.path.commonpath([os.path.dirname(p) for p in absolute])
    paths = {}
    for source, path in zip(sources, absolute):
        target = os.path.join(directory, os.path.relpath(path, root))
        os.makedirs(os.path.dirname(target), exist_ok=True)
        with open(target, "wb") as handle:
            handle.write(source.content)
        paths[source.path] = target
    return paths


def _loaded(trace: Trace, tree_path: str | None, spec_path: str | None,
            includes: list[str]) -> tuple:
    """(expanded tree, spec) of the files at these paths; `includes`, the other files
    the tree was read from, give its palettes and search path
    (`btverify.loader.recorded_sources`)."""
    if tree_path is None or spec_path is None:
        raise InputError("the trace does not record its tree and spec among its sources",
                         Location(trace.tree, 1, 1), hint="write it again with btverify check")
    env = load_spec(spec_path)
    document = load_tree(tree_path, sources=recorded_sources(includes))
    return with_custom_semantics(expand(document, trace.main_tree), env), env


def loaded_from_copies(trace: Trace, directory: str) -> tuple:
    """(expanded tree, spec) of the trace's recorded copies, written under `directory`."""
    paths = _materialise(trace.sources, directory)
    return _loaded(trace, paths.get(trace.tree), paths.get(trace.spec),
                   [paths[s.path] for s in trace.sources if s.role == "include"])


@dataclass
class ExecutorRun:
    """The executor set up to re-run a trace, and what it is compared through."""

    executor: Executor
    oracle: "_AuditedOracle"
    world: dict
    board: Blackboard
    observer: EventObserver
    steps: list
    period_ms: float


def start_run(trace: Trace, tree, env) -> ExecutorRun:
    steps = list(trace.steps)
    choices = [_choices_from_json(c) for c in trace.replay.get("choices") or []]
    if len(choices) != len(steps):
        raise InputError("the trace has no replay data for every tick",
                         Location(trace.tree, 1, 1), hint="write traces with btverify check")
    if trace.is_lasso:
        steps += steps[trace.loop_start:]
        choices += choices[trace.loop_start:]
    defaults = {name: domain_sort(SensorSample(name).name, sensor.domain).values()[0]
                for name, sensor in env.sensors.items()}
    oracle = _AuditedOracle(choices, defaults)
    world = initial_world(env)
    board = Blackboard()
    for key, value in env.blackboard.items():
        board.set(key, value)
    leaves = model_leaves(env, world, oracle, tuple(trace.replay.get("havoc") or ()))
    try:
        executor = Executor(tree, leaves, blackboard=board)
    except CreationError as error:
        raise InputError(f"the trace does not match its tree: the executor cannot build "
                         f"it ({error})", Location(trace.tree, 1, 1),
                         hint="was the tree changed since the trace was written?") from None
    return ExecutorRun(executor, oracle, world, board, EventObserver(executor), steps,
                       env.tick_period_ms)


def tick_run(run: ExecutorRun, index: int):
    """Tick `index` of `run`. Its events include what the clock's advance to it did (a
    Timeout's timer halting its child), as the compiled system counts them."""
    run.observer.clear()
    if index:
        run.executor.advance(run.period_ms)
    run.oracle.next_tick()
    return run.executor.tick()


def records(trace: Trace, tree, env) -> list[tuple[float, Any]]:
    """(virtual time in ms, `TickRecord`) of each tick of `trace` on the executor, the
    loop of a lasso once (what the trace shows), up to the first tick that raises."""
    run = start_run(trace, tree, env)
    result = []
    for index in range(len(trace.steps)):
        record = tick_run(run, index)
        result.append((run.executor.clock.now_ms, record))
        if record.error is not None:
            break
    return result


def replay(trace: Trace, tree=None, env=None) -> ReplayOutcome:
    """Re-run `trace` on `tree` with the spec `env` (both default to the trace's files,
    as `replay_files`), comparing every tick with what the trace records; the meanings
    of its names are the trace's own, else those of `tree` compiled in `env`."""
    if tree is None or env is None:
        return replay_files(trace)
    names = _names(trace, trace.meanings or compiled_variables(trace, tree, env))
    run = start_run(trace, tree, env)
    for index, step in enumerate(run.steps):
        ending = trace.replay.get("ends_with") if index == len(run.steps) - 1 else None
        passed: list = []
        variable = names.get(ending.get("variable") or "") if ending is not None else None
        if ending is not None:
            run.observer.after_node = lambda: passed.append(
                ending_value(variable, run.board, run.world))
        record = tick_run(run, index)
        run.observer.after_node = None
        tick = step.tick if index < len(trace.steps) else f"{step.tick} (second time round)"
        if run.oracle.refused:
            return ReplayOutcome(False, tick, run.oracle.refused)
        if ending is not None:
            difference = check_ending(ending, record.error, run.board, run.world, variable,
                                      passed)
            return ReplayOutcome(not difference, tick, difference)
        expected_error = step.state.get("error")
        if record.error is not None:
            if expected_error is True:
                return ReplayOutcome(True)
            return ReplayOutcome(False, tick, f"the executor raised: {record.error}")
        if expected_error is True:
            return ReplayOutcome(False, tick, "the trace records a run-time error, the "
                                              "executor raised none")
        view = _ExecutorView(run.executor, run.world, run.observer, run.oracle)
        difference = _difference(step.state, names, view)
        if difference:
            return ReplayOutcome(False, tick, difference)
        if step.state.get("ended") is True:
            break  # run model "once": the root completed, the later steps repeat this one
    return ReplayOutcome(True)


def _names(trace: Trace, table: Mapping[str, Variable] | VariableTable
           ) -> dict[str, Variable]:
    """What each state name of the trace (and its `ends_with` variable) stands for; an
    InputError for a name that is no variable of the tree."""
    meaning = table.meaning if isinstance(table, VariableTable) else table.get
    names = {}
    ending = (trace.replay.get("ends_with") or {}).get("variable")
    for name in [n for step in trace.steps for n in step.state] + ([ending] if ending else []):
        if name not in names:
            names[name] = meaning(name)
            if names[name] is None:
                raise InputError(f"the trace does not match its tree: it shows `{name}`, "
                                 "which is no variable of the tree (no node of the tree "
                                 "has that uid, or no entry, world variable or sensor has "
                                 "that name)", Location(trace.tree, 1, 1),
                                 hint="was the tree changed since the trace was written?")
    return names


class _AuditedOracle(ScriptedOracle):
    """A `ScriptedOracle` that notes the first answer of the trace the models refuse."""

    def __init__(self, ticks, defaults):
        super().__init__(ticks, defaults)
        self.refused = ""

    def outcome(self, instance, allowed):
        answers = self._now().get("outcomes", {}).get(instance.uid, [])
        k = self._used.get(instance.uid, 0)
        if k < len(answers) and answers[k] not in allowed and not self.refused:
            self.refused = (f"the trace has {instance.path} return {answers[k]}; its model "
                            f"allows only {', '.join(allowed)} there")
        return super().outcome(instance, allowed)


@dataclass(frozen=True)
class _ExecutorView:
    executor: Executor
    world: Mapping[str, Any]
    observer: EventObserver
    oracle: ScriptedOracle

    def value(self, meaning: Variable) -> tuple[bool, Any]:
        """(whether the executor has a counterpart, its value) of a state variable."""
        if isinstance(meaning, NodeStatus):
            return True, self.executor.status(meaning.uid).name
        if isinstance(meaning, NodeEvent):
            return True, meaning.uid in getattr(self.observer, meaning.kind)
        if isinstance(meaning, NodeReturned):
            return True, self.observer.returned.get(meaning.uid, "NONE")
        if isinstance(meaning, World):
            return True, self.world.get(meaning.world)
        if isinstance(meaning, SensorObserved):
            return True, self.oracle.sensor(meaning.sensor)
        if isinstance(meaning, (Entry, EntryPresence)):
            entry = self.executor.blackboard(meaning.scope).storage.get(meaning.key)
            presence = ("absent" if entry is None else
                        "empty" if entry.value is EMPTY else "set")
            if isinstance(meaning, EntryPresence):
                return True, presence
            return presence == "set", None if entry is None else entry.value
        return False, None


def _difference(state: Mapping[str, Any], names: Mapping[str, Variable],
                view: _ExecutorView) -> str:
    for name, expected in state.items():
        meaning = names[name]
        if isinstance(meaning, Entry) and state.get(
                EntryPresence(meaning.scope, meaning.key).name, "set") != "set":
            continue
        comparable, actual = view.value(meaning)
        if comparable and not same_value(expected, actual):
            return (f"{name} is {show_value(actual)} on the executor, "
                    f"{show_value(expected)} in the trace")
    return ""


def same_value(expected: Any, actual: Any) -> bool:
    """Whether the executor's `actual` is the trace's `expected` value."""
    if expected == OTHER:
        return isinstance(actual, str)
    if isinstance(expected, str) or isinstance(actual, str):
        return expected == actual
    if isinstance(expected, bool):
        return actual in (0, 1) and not isinstance(actual, float) and bool(actual) is expected
    if expected is None or actual is None:
        return expected is actual
    return float(actual) == float(expected)


def _choices_from_json(view: Mapping[str, Any]) -> dict:
    """`Compilation.choices` as it was before JSON turned its uid keys into strings."""
    return {"sensors": dict(view.get("sensors") or {}),
            "outcomes": {int(uid): list(answers)
                         for uid, answers in (view.get("outcomes") or {}).items()},
            "writes": dict(view.get("writes") or {})}
