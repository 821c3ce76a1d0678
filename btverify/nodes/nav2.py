"""The Nav2 packs: `nav2` (Nav2 main, BT.CPP 4) and `nav2_humble` (Nav2 Humble, BT.CPP
3.8), the control nodes and decorators of ros-navigation/navigation2
nav2_behavior_tree/plugins/ (main at d64b6164, humble at 4cefd255; the commits are in
`btverify.executor.nav2`). Ports are those of each node's `providedPorts()`.

Humble differs from main only in how a few nodes treat SKIPPED, a status BT.CPP 3.8 does
not have, except RoundRobin, whose Humble version moves on after a SUCCESS and always
wraps around (`RoundRobinHumble`); NonblockingSequence is not in Humble.

Not in these packs yet (no semantics in btverify): PersistentSequence,
PauseResumeController, DistanceController, SpeedController, GoalUpdater,
GoalUpdatedController, PathLongerOnApproach. A tree using them gets what a custom node
gets (its `<TreeNodesModel>` declaration, no compiled model).
"""

from __future__ import annotations

from functools import cache
from types import MappingProxyType
from typing import Mapping

from btverify.document import NodeKind
from btverify.nodes import outcomes as o
from btverify.nodes.types import Implementation, NodeType, PortSpec, Skipping

_PLUGINS = "nav2_behavior_tree/plugins/"


def _entry(node_id: str, kind: NodeKind, file: str, module: str, executor: str,
           compiler: str, **fields) -> dict:
    """The fields of one Nav2 `NodeType` but its pack: `module` names both the executor
    file (btverify/executor/nav2/) and the compiler file (btverify/compiler/nav2/)."""
    children = (1, 1) if kind is NodeKind.DECORATOR else (1, None)
    low, high = fields.pop("children", children)
    return dict(id=node_id, kind=kind, ports=fields.pop("ports", ()), min_children=low,
                max_children=high, source=_PLUGINS + file,
                executor=Implementation(f"btverify.executor.nav2.{module}", executor),
                compiler=Implementation(f"btverify.compiler.nav2.{module}", compiler),
                **fields)


_CONTROL, _DECORATOR = NodeKind.CONTROL, NodeKind.DECORATOR

_RETRIES = PortSpec("number_of_retries", "input", "int", "1", "Number of retries")
_WRAP = PortSpec("wrap_around", "input", "bool", "false",
                 "Enable wrap-around to first child after last child fails")
_HZ = PortSpec("hz", "input", "double", "10.0", "Rate")

_MAIN = (
    _entry("PipelineSequence", _CONTROL, "control/pipeline_sequence.cpp",
           "pipeline_sequence", "PipelineSequence", "PIPELINE_SEQUENCE"),
    _entry("RecoveryNode", _CONTROL, "control/recovery_node.cpp", "recovery_node",
           "RecoveryNode", "RECOVERY_NODE", children=(2, 2), ports=(_RETRIES,)),
    _entry("RoundRobin", _CONTROL, "control/round_robin_node.cpp", "round_robin",
           "RoundRobin", "ROUND_ROBIN", ports=(_WRAP,)),
    _entry("NonblockingSequence", _CONTROL, "control/nonblocking_sequence.cpp",
           "nonblocking_sequence", "NonblockingSequence", "NONBLOCKING_SEQUENCE",
           skipping=Skipping(absorbs=True)),
    _entry("RateController", _DECORATOR, "decorator/rate_controller.cpp", "rate_controller",
           "RateController", "RATE_CONTROLLER", ports=(_HZ,), timed=True,
           outcomes=lambda children: children[0] | {o.RUNNING}),
    _entry("SingleTrigger", _DECORATOR, "decorator/single_trigger_node.cpp",
           "single_trigger", "SingleTrigger", "SINGLE_TRIGGER",
           outcomes=lambda children: children[0] | {o.FAILURE}),
)

_HUMBLE_ONLY = {
    "RoundRobin": _entry("RoundRobin", _CONTROL, "control/round_robin_node.cpp",
                         "round_robin", "RoundRobinHumble", "ROUND_ROBIN_HUMBLE",
                         skipping=Skipping(absorbs=True)),
}
_NOT_IN_HUMBLE = ("NonblockingSequence",)


@cache
def pack(version: int) -> Mapping[str, NodeType]:
    """`nav2` for format 4, `nav2_humble` for format 3, by ID."""
    name = "nav2" if version == 4 else "nav2_humble"
    table = {}
    for fields in _MAIN:
        node_id = fields["id"]
        if version == 3 and node_id in _NOT_IN_HUMBLE:
            continue
        chosen = _HUMBLE_ONLY.get(node_id, fields) if version == 3 else fields
        table[node_id] = NodeType(pack=name, **chosen)
    return MappingProxyType(table)
