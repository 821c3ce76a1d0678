"""Leaves driven by a scenario's `leaves` section (docs/semantics/FORMAT.md "Scenario format").

Each custom node ID has a `kind` (condition, sync_action, stateful_action) and one way
of choosing results, kept per instance (uid):

* `returns`: always this result; `results`: the k-th call returns item k;
* `per_tick`: a call made during step t returns item t, whatever the callback;
* `episodes` (stateful): each onStart begins the next episode `{running: N, result: S,
  set: {...}}`: RUNNING N times (onStart counts as the first), then S; a halt abandons
  the episode;
* after a list ends: `default` if given, else the last item;
* `instances`: overrides keyed by instance name or full path.

A result is a status name or `{"status": S, "set": {key: value}}`; `set` is written on
the node's own blackboard when that result is returned. Conditions and sync actions are
BT.CPP's `SimpleConditionNode` / `SimpleActionNode`, stateful ones `StatefulActionNode`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

from btverify.errors import InputError
from btverify.executor.leaves import (
    ConditionNode, LeafFactory, LeafNode, SimpleActionNode, StatefulActionNode,
)
from btverify.executor.status import Status

KINDS = ("condition", "sync_action", "stateful_action")
SCRIPTED_CHOICES = ("per_tick", "results", "episodes", "returns")


@dataclass(frozen=True)
class Result:
    status: Status
    writes: tuple[tuple[str, object], ...] = ()


@dataclass(frozen=True)
class Episode:
    running: int
    result: Result


@dataclass
class LeafScript:
    """The choice of results of one leaf instance, with its counters."""

    kind: str
    per_tick: list[Result] | None = None
    results: list[Result] | None = None
    episodes: list[Episode] | None = None
    default: Result | Episode | None = None
    calls: int = 0
    episode_index: int = -1
    episode: Episode | None = None
    running_left: int = 0

    def next_result(self, step: int) -> Result:
        """A condition's or sync action's call (or any call with `per_tick`)."""
        self.calls += 1
        if self.per_tick is not None:
            return _pick(self.per_tick, step - 1, self.default) or Result(Status.SUCCESS)
        return _pick(self.results, self.calls - 1, self.default) or Result(Status.SUCCESS)

    def on_start(self, step: int) -> Result:
        if self.per_tick is not None:
            return self.next_result(step)
        self.calls += 1
        self.episode_index += 1
        self.episode = (_pick(self.episodes, self.episode_index, self.default)
                        or Episode(0, Result(Status.SUCCESS)))
        self.running_left = self.episode.running
        return self._step()

    def on_running(self, step: int) -> Result:
        if self.per_tick is not None:
            return self.next_result(step)
        self.calls += 1
        if self.episode is None:
            return Result(Status.FAILURE)
        return self._step()

    def on_halted(self) -> None:
        self.episode = None
        self.running_left = 0

    def _step(self) -> Result:
        if self.running_left > 0:
            self.running_left -= 1
            return Result(Status.RUNNING)
        return self.episode.result


def _pick(items, index, default):
    if items and 0 <= index < len(items):
        return items[index]
    if default is not None:
        return default
    return items[-1] if items else None


def parse_result(raw: object, where: str) -> Result:
    if isinstance(raw, str):
        raw = {"status": raw}
    if not isinstance(raw, dict) or not isinstance(raw.get("status"), str):
        raise InputError(f"{where}: a result is a status name or "
                         f'{{"status": ..., "set": {{...}}}}, not {raw!r}')
    try:
        status = Status(raw["status"].upper())
    except ValueError:
        raise InputError(f"{where}: unknown status {raw['status']!r}",
                         hint="use SUCCESS, FAILURE, RUNNING or SKIPPED") from None
    writes = raw.get("set") or {}
    if not isinstance(writes, dict):
        raise InputError(f"{where}: `set` must be an object of key: value")
    return Result(status, tuple(writes.items()))


def parse_episode(raw: object, where: str) -> Episode:
    if isinstance(raw, str):
        return Episode(0, parse_result(raw, where))
    if isinstance(raw, int) and not isinstance(raw, bool):
        return Episode(raw, Result(Status.SUCCESS))
    if not isinstance(raw, dict):
        raise InputError(f"{where}: an episode is {{\"running\": N, \"result\": S}}")
    result = parse_result({"status": raw.get("result", "SUCCESS"), "set": raw.get("set")},
                          where)
    return Episode(int(raw.get("running", 0)), result)


def leaf_script(spec: Mapping, where: str) -> LeafScript:
    """The `LeafScript` of one (already instance-merged) leaf spec."""
    kind = spec["kind"]
    script = LeafScript(kind)
    if "per_tick" in spec:
        script.per_tick = [parse_result(item, where) for item in spec["per_tick"]]
        if "default" in spec:
            script.default = parse_result(spec["default"], where)
    elif kind == "stateful_action":
        raw = spec.get("episodes")
        if raw is None:
            raw = [spec.get("returns", {"running": 0, "result": "SUCCESS"})]
        script.episodes = [parse_episode(item, where) for item in raw]
        if "default" in spec:
            script.default = parse_episode(spec["default"], where)
    else:
        raw = spec["results"] if "results" in spec else [spec.get("returns", "SUCCESS")]
        script.results = [parse_result(item, where) for item in raw]
        if "default" in spec:
            script.default = parse_result(spec["default"], where)
    return script


def spec_for(spec: Mapping, name: str, path: str) -> dict:
    """The leaf spec with the `instances` override for this instance applied."""
    merged = {key: value for key, value in spec.items() if key != "instances"}
    overrides = spec.get("instances") or {}
    override = overrides.get(path) or overrides.get(name)
    if override:
        if any(key in override for key in SCRIPTED_CHOICES + ("default",)):
            for key in SCRIPTED_CHOICES:
                merged.pop(key, None)
        merged.update(override)
        merged["kind"] = spec["kind"]
    return merged


class _Scripted:
    """Mixin: the instance's `LeafScript` and the writes of a result."""

    def _setup(self, spec: Mapping) -> None:
        self.script = leaf_script(spec_for(spec, self.name, self.path),
                                  f"leaves.{self.instance.id}")

    def _apply(self: LeafNode, result: Result) -> Status:
        for key, value in result.writes:
            self.write(key, value)
        return result.status


class ScriptedCondition(_Scripted, ConditionNode):
    def tick(self) -> Status:
        return self._apply(self.script.next_result(self.runtime.tick_number))


class ScriptedSyncAction(_Scripted, SimpleActionNode):
    def tick(self) -> Status:
        return self._apply(self.script.next_result(self.runtime.tick_number))


class ScriptedStatefulAction(_Scripted, StatefulActionNode):
    def on_start(self) -> Status:
        return self._apply(self.script.on_start(self.runtime.tick_number))

    def on_running(self) -> Status:
        return self._apply(self.script.on_running(self.runtime.tick_number))

    def on_halted(self) -> None:
        self.script.on_halted()


_CLASSES = {"condition": ScriptedCondition, "sync_action": ScriptedSyncAction,
            "stateful_action": ScriptedStatefulAction}


def scripted_leaves(leaves: Mapping[str, Mapping]) -> LeafFactory:
    """A `LeafFactory` for a scenario's `leaves` section (validated here)."""
    factory = LeafFactory()
    for node_id, spec in leaves.items():
        if not isinstance(spec, Mapping) or spec.get("kind") not in KINDS:
            raise InputError(f"leaves.{node_id}: `kind` must be one of {', '.join(KINDS)}")
        leaf_script(spec_for(spec, "", ""), f"leaves.{node_id}")
        factory.register(node_id, _constructor(_CLASSES[spec["kind"]], spec))
    return factory


def _constructor(cls, spec):
    def construct(instance, context):
        node = cls(instance, context)
        node._setup(spec)
        return node
    return construct


def check_scripted_leaves(leaves: Mapping) -> None:
    """Raise the `InputError` of the first leaf of a scenario's `leaves` section, or of
    one of its `instances` overrides, that does not describe a scripted leaf."""
    scripted_leaves(leaves)
    for node_id, leaf in leaves.items():
        for name in leaf.get("instances", {}):
            leaf_script(spec_for(leaf, name, name), f"leaves.{node_id}.instances.{name}")
