"""Replaying executor runs on the real engine (behaviortreepy, via `tests/btcpp_oracle.py`).

A run of the executor with model leaves becomes a scenario for the real engine: each
custom leaf instance returns, call by call, what it returned on the executor (the
scenario `results` format; the campaign's leaves write no entries). `differences` runs
it and compares every tick: root result or error, every status change and leaf callback
in order, and the root blackboard. Equal observations mean that every property over
statuses, events and entries has the same value on both engines.
"""

from __future__ import annotations

import os
import pickle

import btcpp_oracle
from btcpp_oracle import run_btcpp
from btverify.leafmodels import ScriptedOracle
from .explore import Step, _start_with, run_scripted_tick, sensor_values

CUSTOM_DECLARED = {"Check": "Condition", "Act": "Action", "Job": "Action", "Free": "Action"}
"""The custom IDs of `trees.MODELS_XML`, as declared there."""

SCENARIO_KIND = {"condition": "condition", "sync_action": "sync_action",
                 "async_action": "stateful_action"}


def leaf_scenario(tree, env, path: list[Step]) -> dict:
    """The scenario `leaves` that make the real engine's custom leaves repeat `path`."""
    kinds = {node_id: (_kind(env, node_id, declared), []) for node_id, declared in
             CUSTOM_DECLARED.items()}
    for inst in tree.nodes:
        if inst.id in kinds:
            kinds[inst.id][1].append(inst.name)
    calls: dict[str, list[tuple[str, str]]] = {}
    for step in path:
        for name, callback, result in step.callbacks:
            calls.setdefault(name, []).append((callback, result))
    leaves = {}
    for node_id, (kind, names) in kinds.items():
        scenario_kind = SCENARIO_KIND[kind]
        instances = {}
        for name in names:
            if name in calls:
                instances[name] = (_episodes(calls[name]) if scenario_kind == "stateful_action"
                                   else {"results": [r for _, r in calls[name]]})
        leaves[node_id] = {"kind": scenario_kind, "returns": "FAILURE",
                           "instances": instances}
    return leaves


def _episodes(calls: list[tuple[str, str]]) -> dict:
    """A stateful leaf's calls as scenario episodes: each onStart begins one, RUNNING
    returns count, a result or a halt ends it."""
    episodes: list[dict] = []
    for callback, result in calls:
        if callback == "onStart":
            episodes.append({"running": 0, "result": "SUCCESS"})
        if callback == "onHalted" or not episodes:
            continue
        if result == "RUNNING":
            episodes[-1]["running"] += 1
        elif callback in ("onStart", "onRunning"):
            episodes[-1]["result"] = result
    return {"episodes": episodes or [{"running": 0, "result": "FAILURE"}]}


def _kind(env, node_id: str, declared: str) -> str:
    """The leaf kind the executor gives `node_id`: its model's, or the havoc leaf's."""
    model = env.leaves.get(node_id)
    if model is not None:
        return model.kind
    return "condition" if declared == "Condition" else "async_action"


def differences(xml: str, tree, env, path: list[Step]) -> str | None:
    """None when the real engine shows what the executor showed along `path`; else
    the first difference, for a person."""
    run = isolated_run(xml, leaf_scenario(tree, env, path), len(path), dict(env.blackboard))
    if run is None:
        return "the real engine aborted the process during the run"
    if run.create_error is not None:
        return f"the real engine cannot build the tree: {run.create_error}"
    for tick, (ours, theirs) in enumerate(zip(path, run.steps), start=1):
        if (ours.error is None) != (theirs.error is None):
            return (f"tick {tick}: executor error {ours.error!r}, real engine error "
                    f"{theirs.error!r}")
        if ours.root != theirs.root:
            return f"tick {tick}: root {ours.root} here, {theirs.root} in BT.CPP"
        if ours.events != theirs.events:
            return f"tick {tick}: events {ours.events} here, {theirs.events} in BT.CPP"
        if ours.blackboard != theirs.blackboard:
            return (f"tick {tick}: blackboard {ours.blackboard} here, {theirs.blackboard} "
                    "in BT.CPP")
    if len(run.steps) != len(path):
        return f"the real engine ran {len(run.steps)} ticks, the executor {len(path)}"
    return None


class _KeepingFactory:
    """A factory whose trees are kept alive (in `kept`) until the process ends."""

    def __init__(self, factory, kept: list):
        self._factory, self._kept = factory, kept

    def __getattr__(self, name):
        return getattr(self._factory, name)

    def create_tree_from_text(self, *args):
        tree = self._factory.create_tree_from_text(*args)
        self._kept.append(tree)
        return tree


def isolated_run(xml: str, leaves: dict, ticks: int, blackboard: dict):
    """`run_btcpp` in a forked child that never destroys the tree, or None when the
    child died. BT.CPP's `Tree::~Tree` halts every node, which runs every `_onHalted`
    script, IDLE nodes' too; one that throws there terminates the process
    (`std::terminate`). That is not a tick, so it is not compared; the child exits
    without running destructors, and dying during the ticks is told apart."""
    read_end, write_end = os.pipe()
    pid = os.fork()
    if pid == 0:
        os.close(read_end)
        kept: list = []
        factory = btcpp_oracle._Recorder.factory
        btcpp_oracle._Recorder.factory = lambda self: _KeepingFactory(factory(self), kept)
        data = b""
        try:
            data = pickle.dumps(run_btcpp(xml, leaves, ticks, blackboard=blackboard))
        finally:
            with os.fdopen(write_end, "wb") as out:
                out.write(data)
            os._exit(0)
    os.close(write_end)
    with os.fdopen(read_end, "rb") as source:
        data = source.read()
    os.waitpid(pid, 0)
    return pickle.loads(data) if data else None


def replay_trace(tree, env, trace, entries, havoc_ids) -> list[Step]:
    """The executor's run along a btverify counterexample (a lasso's loop twice)."""
    choices = [dict(view) for view in trace.replay.get("choices") or []]
    for view in choices:
        view["outcomes"] = {int(uid): list(answers)
                            for uid, answers in (view.get("outcomes") or {}).items()}
    if trace.is_lasso:
        choices += choices[trace.loop_start:]
    defaults = {name: values[0] for name, values in sensor_values(env).items()}
    oracle = ScriptedOracle(choices, defaults)
    state = _start_with(tree, env, havoc_ids, oracle)
    steps = []
    for index in range(len(choices)):
        oracle.next_tick()
        step = run_scripted_tick(state, index == 0, env.tick_period_ms, tuple(env.sensors),
                                 entries)
        steps.append(step)
        if step.error is not None:
            break
    return steps
