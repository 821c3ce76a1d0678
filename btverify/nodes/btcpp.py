"""The BehaviorTree.CPP packs: `btcpp48` (BT.CPP 4.8.2) and `btcpp38` (BT.CPP 3.8).

Ports, kinds, children counts and sources are the data files of `btverify.catalogue`
(`builtins_v4.json` recorded from the real engine, `builtins_v3.json` from the 3.8
sources); this module adds to each ID what gives it semantics. A v3 ID runs as its v4
successor (an alias: SequenceStar is SequenceWithMemory, SubTreePlus is SubTree, the
legacy misspelling RetryUntilSuccesful is RetryUntilSuccessful); the v3 BlackboardCheck*
decorators have no semantics here (`unsupported`).
"""

from __future__ import annotations

import json
from dataclasses import replace
from functools import cache
from importlib import resources
from types import MappingProxyType
from typing import Mapping

from btverify.document import NodeKind
from btverify.nodes import outcomes as o
from btverify.document import PortDeclaration
from btverify.nodes.types import Implementation, NodeType, Skipping

_X = "btverify.executor."
_C = "btverify.compiler."


def _impl(executor: tuple[str, str], compiler: tuple, **extra) -> dict:
    """`executor` (module under btverify.executor, class), `compiler` (module under
    btverify.compiler, attribute[, key]), and the other fields of the entry."""
    return dict(executor=Implementation(_X + executor[0], executor[1]),
                compiler=Implementation(_C + compiler[0], *compiler[1:]), **extra)


_SEQ = dict(outcomes=o.chain(o.SUCCESS), advances=o.SUCCESS)
_FALL = dict(outcomes=o.chain(o.FAILURE), advances=o.FAILURE)

SEMANTICS: Mapping[str, dict] = MappingProxyType({
    "AlwaysFailure": _impl(("actions.always", "AlwaysFailure"),
                           ("actions.always", "ALWAYS_FAILURE"),
                           outcomes=o.fixed(o.FAILURE)),
    "AlwaysSuccess": _impl(("actions.always", "AlwaysSuccess"),
                           ("actions.always", "ALWAYS_SUCCESS"),
                           outcomes=o.fixed(o.SUCCESS)),
    "Script": _impl(("actions.script", "Script"), ("actions.script", "SCRIPT"),
                    outcomes=o.fixed(o.SUCCESS)),
    "ScriptCondition": _impl(("actions.script_condition", "ScriptCondition"),
                             ("actions.script_condition", "SCRIPT_CONDITION"),
                             outcomes=o.fixed(o.SUCCESS, o.FAILURE)),
    "SetBlackboard": _impl(("actions.set_blackboard", "SetBlackboard"),
                           ("actions.set_blackboard", "SET_BLACKBOARD"),
                           outcomes=o.fixed(o.SUCCESS)),
    "UnsetBlackboard": _impl(("actions.unset_blackboard", "UnsetBlackboard"),
                             ("actions.unset_blackboard", "UNSET_BLACKBOARD"),
                             outcomes=o.fixed(o.SUCCESS)),
    "WasEntryUpdated": _impl(("actions.was_entry_updated", "WasEntryUpdated"),
                             ("actions.was_entry_updated", "WAS_ENTRY_UPDATED"),
                             outcomes=o.fixed(o.SUCCESS, o.FAILURE)),
    "Sleep": _impl(("actions.sleep", "Sleep"), ("actions.sleep", "SleepLeaf"), timed=True,
                   outcomes=o.fixed(o.SUCCESS, o.RUNNING)),
    "Sequence": _impl(("controls.sequence", "Sequence"),
                      ("controls.sequence", "SEQUENCE"), **_SEQ),
    "AsyncSequence": _impl(("controls.sequence", "AsyncSequence"),
                           ("controls.sequence", "ASYNC_SEQUENCE"), **_SEQ),
    "SequenceWithMemory": _impl(("controls.sequence_with_memory", "SequenceWithMemory"),
                                ("controls.sequence_with_memory", "SEQUENCE_WITH_MEMORY"), **_SEQ),
    "ReactiveSequence": _impl(("controls.reactive_sequence", "ReactiveSequence"),
                              ("controls.reactive_sequence", "REACTIVE_SEQUENCE"), **_SEQ),
    "Fallback": _impl(("controls.fallback", "Fallback"),
                      ("controls.fallback", "FALLBACK"), **_FALL),
    "AsyncFallback": _impl(("controls.fallback", "AsyncFallback"),
                           ("controls.fallback", "ASYNC_FALLBACK"), **_FALL),
    "ReactiveFallback": _impl(("controls.reactive_fallback", "ReactiveFallback"),
                              ("controls.reactive_fallback", "REACTIVE_FALLBACK"), **_FALL),
    "Parallel": _impl(("controls.parallel", "Parallel"), ("controls.parallel", "PARALLEL")),
    "ParallelAll": _impl(("controls.parallel_all", "ParallelAll"),
                         ("controls.parallel_all", "PARALLEL_ALL")),
    "IfThenElse": _impl(("controls.if_then_else", "IfThenElse"),
                        ("controls.if_then_else", "IF_THEN_ELSE")),
    "WhileDoElse": _impl(("controls.while_do_else", "WhileDoElse"),
                         ("controls.while_do_else", "WHILE_DO_ELSE")),
    **{f"Switch{n}": _impl(("controls.switch", f"Switch{n}"),
                             ("controls.switch", "SWITCHES", f"Switch{n}"))
       for n in range(2, 7)},
    "Inverter": _impl(("decorators.inverter", "Inverter"), ("decorators.inverter", "INVERTER"),
                      outcomes=o.INVERTED),
    "ForceSuccess": _impl(("decorators.force_result", "ForceSuccess"),
                          ("decorators.force_result", "FORCE_SUCCESS"),
                          outcomes=o.mapped({o.FAILURE: o.SUCCESS})),
    "ForceFailure": _impl(("decorators.force_result", "ForceFailure"),
                          ("decorators.force_result", "FORCE_FAILURE"),
                          outcomes=o.mapped({o.SUCCESS: o.FAILURE})),
    "KeepRunningUntilFailure": _impl(
        ("decorators.keep_running_until_failure", "KeepRunningUntilFailure"),
        ("decorators.keep_running_until_failure", "KEEP_RUNNING_UNTIL_FAILURE"),
        skipping=Skipping(absorbs=True), outcomes=o.mapped({o.SUCCESS: o.RUNNING})),
    "Repeat": _impl(("decorators.repeat", "Repeat"), ("decorators.repeat", "REPEAT")),
    "RetryUntilSuccessful": _impl(("decorators.retry", "RetryUntilSuccessful"),
                                  ("decorators.retry", "RETRY")),
    "RunOnce": _impl(("decorators.run_once", "RunOnce"), ("decorators.run_once", "RUN_ONCE"),
                     skipping=Skipping(always=True)),
    "Precondition": _impl(("decorators.precondition", "Precondition"),
                          ("decorators.precondition", "PRECONDITION"),
                          skipping=Skipping(port="else")),
    **{f"Loop{t}": _impl(("decorators.loop", f"Loop{t}"),
                         ("decorators.loop", "LOOPS", f"Loop{t}"),
                         skipping=Skipping(port="if_empty"))
       for t in ("Bool", "Double", "Int", "String")},
    "SkipUnlessUpdated": _impl(("decorators.entry_updated", "SkipUnlessUpdated"),
                               ("decorators.entry_updated", "SKIP_UNLESS_UPDATED"),
                               skipping=Skipping(always=True)),
    "WaitValueUpdate": _impl(("decorators.entry_updated", "WaitValueUpdate"),
                             ("decorators.entry_updated", "WAIT_VALUE_UPDATE"),
                             skipping=Skipping(absorbs=True)),
    "Delay": _impl(("decorators.delay", "Delay"),
                   ("decorators.delay", "DelayCompiler"), timed=True,
                   outcomes=lambda children: children[0] | {o.RUNNING}),
    "Timeout": _impl(("decorators.timeout", "Timeout"), ("decorators.timeout", "TimeoutCompiler"),
                     timed=True, outcomes=lambda children: children[0] | {o.FAILURE}),
    "SubTree": _impl(("decorators.subtree", "SubTree"), ("decorators.subtree", "SUBTREE")),
})
"""v4 ID -> the fields of its `NodeType` that the data files do not hold."""

UNSUPPORTED_V3 = ("BlackboardCheckBool", "BlackboardCheckDouble", "BlackboardCheckInt",
                  "BlackboardCheckString")
FORMAT_VERSIONS = (3, 4)
PACK_NAMES = {4: "btcpp48", 3: "btcpp38"}


@cache
def data(version: int) -> dict:
    """The data file of format `version` (`btverify/catalogue/builtins_v<version>.json`)."""
    text = resources.files("btverify.catalogue").joinpath(
        f"builtins_v{version}.json").read_text(encoding="utf-8")
    return json.loads(text)


def _port(entry: dict) -> PortDeclaration:
    required = (entry["direction"] in ("input", "inout") and "default" not in entry
                and not entry.get("optional", False))
    return PortDeclaration(name=entry["name"], direction=entry["direction"],
                           type=entry.get("type"), default=entry.get("default"),
                           description=entry.get("description", ""), required=required)


@cache
def pack(version: int) -> Mapping[str, NodeType]:
    """The BT.CPP pack of format `version`, by ID: what its factory registers."""
    ids = {v: {n["id"] for n in data(v)["nodes"]} for v in FORMAT_VERSIONS}
    table: dict[str, NodeType] = {}
    for entry in data(version)["nodes"]:
        node_id = entry["id"]
        semantics_id = entry.get("replaced_by") or node_id
        semantics = ({} if node_id in UNSUPPORTED_V3 else SEMANTICS[semantics_id])
        low, high = entry["children"]
        table[node_id] = NodeType(
            id=node_id, kind=NodeKind(entry["kind"]),
            ports=tuple(_port(p) for p in entry["ports"]),
            min_children=low, max_children=high, source=entry["source"],
            pack=PACK_NAMES[version],
            **_defaults(semantics, node_id),
            versions=frozenset(v for v in FORMAT_VERSIONS if node_id in ids[v]),
            replaced_by=entry.get("replaced_by"))
    return MappingProxyType(table)


@cache
def legacy_aliases() -> Mapping[str, NodeType]:
    """IDs older 3.x releases registered and 3.8 no longer does (RetryUntilSuccesful),
    each as the node 3.8 replaced it by."""
    return MappingProxyType({legacy: _alias(pack(3)[successor], legacy)
                             for legacy, successor in data(3)["legacy_ids"].items()})


def _defaults(semantics: dict, node_id: str) -> dict:
    if semantics:
        return dict(semantics)
    return dict(executor=None, compiler=None,
                unsupported=f"{node_id} is BT.CPP 3.8 only and btverify has no model of it; "
                            "BT.CPP 4 replaces it by Precondition")


def _alias(successor: NodeType, node_id: str) -> NodeType:
    return replace(successor, id=node_id, versions=frozenset({3}),
                   replaced_by=successor.id)
