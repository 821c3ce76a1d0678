"""The Nav2 packs: `nav2` (Nav2 main, BT.CPP 4) and `nav2_humble` (Nav2 Humble, BT.CPP
3.8), the control nodes and decorators of ros-navigation/navigation2
nav2_behavior_tree/plugins/ (main at d64b6164, humble at 4cefd255; the commits are in
`btverify.executor.nav2`). Ports are those of each node's `providedPorts()`.

Humble differs from main only in how a few nodes treat SKIPPED, a status BT.CPP 3.8 does
not have, except RoundRobin, whose Humble version moves on after a SUCCESS and always
wraps around (`RoundRobinHumble`); NonblockingSequence and
PauseResumeController are not in Humble.

DistanceController, SpeedController, GoalUpdatedController and PathLongerOnApproach
take readings of the robot (`btverify.executor.nav2.readings`); GoalUpdater writes the
goal it received, any value (Humble: `output_goal` only, `GoalUpdaterHumble`).

PauseResumeController (main only) serves its pause and resume services as readings.

PersistentSequence (main only) keeps its place in the blackboard entry its
`current_child_idx` port names (read and written as an `int`).
"""

from __future__ import annotations

from functools import cache
from types import MappingProxyType
from typing import Mapping

from btverify.document import NodeKind, PortDeclaration
from btverify.nodes import outcomes as o
from btverify.nodes.types import Implementation, NodeType, Skipping

_PLUGINS = "nav2_behavior_tree/plugins/"


def _entry(node_id: str, kind: NodeKind, file: str, module: str, executor: str,
           compiler: str, **fields) -> dict:
    """The fields of one Nav2 `NodeType` but its pack: `module` names both the executor
    file (btverify/executor/nav2/) and the compiler file (btverify/compiler/nav2/),
    unless `compiler_module` names another compiler file."""
    children = (1, 1) if kind is NodeKind.DECORATOR else (1, None)
    low, high = fields.pop("children", children)
    compiler_module = fields.pop("compiler_module", module)
    return dict(id=node_id, kind=kind, ports=fields.pop("ports", ()), min_children=low,
                max_children=high, source=_PLUGINS + file,
                executor=Implementation(f"btverify.executor.nav2.{module}", executor),
                compiler=Implementation(f"btverify.compiler.nav2.{compiler_module}",
                                        compiler),
                **fields)


_CONTROL, _DECORATOR = NodeKind.CONTROL, NodeKind.DECORATOR

_RETRIES = PortDeclaration("number_of_retries", "input", "int", "1", "Number of retries")
_WRAP = PortDeclaration("wrap_around", "input", "bool", "false",
                        "Enable wrap-around to first child after last child fails")
_CHILD_INDEX = PortDeclaration("current_child_idx", "inout", "int", None,
                               "The index of the current child")
_HZ = PortDeclaration("hz", "input", "double", "10.0", "Rate")
_PAUSE_RESUME = (PortDeclaration("pause_service_name", "input", "std::string", None,
                                 "Name of the service to pause"),
                 PortDeclaration("resume_service_name", "input", "std::string", None,
                                 "Name of the service to resume"))
_GOALS = (PortDeclaration("goals", "input", "nav_msgs::msg::Goals", None,
                          "Vector of navigation goals", filled=True),
          PortDeclaration("goal", "input", "geometry_msgs::msg::PoseStamped", None,
                          "Navigation goal", filled=True))
_DISTANCE = (PortDeclaration("distance", "input", "double", "1.0", "Distance"),
             PortDeclaration("global_frame", "input", "std::string", None, "Global frame",
                             filled=True),
             PortDeclaration("robot_base_frame", "input", "std::string", None,
                             "Robot base frame", filled=True))
_SPEED = (PortDeclaration("min_rate", "input", "double", "0.1", "Minimum rate"),
          PortDeclaration("max_rate", "input", "double", "1.0", "Maximum rate"),
          PortDeclaration("min_speed", "input", "double", "0.0", "Minimum speed"),
          PortDeclaration("max_speed", "input", "double", "0.5", "Maximum speed")) + _GOALS
_APPROACH = (PortDeclaration("path", "input", "nav_msgs::msg::Path", None, "Planned Path"),
             PortDeclaration("prox_len", "input", "double", "3.0",
                             "Proximity length (m) for the path to be longer on approach"),
             PortDeclaration("length_factor", "input", "double", "2.0",
                             "Length multiplication factor to check if the path is "
                             "significantly longer"))
_GOAL_IN = PortDeclaration("input_goal", "input", "geometry_msgs::msg::PoseStamped", None,
                           "Original Goal")
_GOAL_OUT = PortDeclaration("output_goal", "output", "geometry_msgs::msg::PoseStamped", None,
                            "Received Goal by subscription")
_UPDATER = (_GOAL_IN, PortDeclaration("input_goals", "input", "nav_msgs::msg::Goals", None,
                                      "Original Goals"),
            _GOAL_OUT, PortDeclaration("output_goals", "output", "nav_msgs::msg::Goals", None,
                                       "Received Goals by subscription"))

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
    _entry("PauseResumeController", _CONTROL, "control/pause_resume_controller.cpp",
           "pause_resume_controller", "PauseResumeController", "PAUSE_RESUME_CONTROLLER",
           children=(1, None), ports=_PAUSE_RESUME,
           outcomes=lambda children: frozenset().union(*children) - {o.SKIPPED}
           | {o.RUNNING, o.SUCCESS}),
    _entry("PersistentSequence", _CONTROL, "control/persistent_sequence.cpp",
           "persistent_sequence", "PersistentSequence", "PERSISTENT_SEQUENCE",
           ports=(_CHILD_INDEX,), skipping=Skipping(absorbs=True),
           outcomes=lambda children: frozenset().union(*children) - {o.SKIPPED}
           | {o.SUCCESS}),
    _entry("RateController", _DECORATOR, "decorator/rate_controller.cpp", "rate_controller",
           "RateController", "RATE_CONTROLLER", ports=(_HZ,), timed=True,
           outcomes=lambda children: children[0] | {o.RUNNING}),
    _entry("SingleTrigger", _DECORATOR, "decorator/single_trigger_node.cpp",
           "single_trigger", "SingleTrigger", "SINGLE_TRIGGER",
           outcomes=lambda children: children[0] | {o.FAILURE}),
    _entry("DistanceController", _DECORATOR, "decorator/distance_controller.cpp",
           "distance_controller", "DistanceController", "DISTANCE_CONTROLLER",
           ports=_DISTANCE, outcomes=lambda children: children[0] | {o.RUNNING, o.FAILURE}),
    _entry("SpeedController", _DECORATOR, "decorator/speed_controller.cpp",
           "speed_controller", "SpeedController", "SPEED_CONTROLLER", ports=_SPEED,
           compiler_module="goal_updated_controller",
           outcomes=lambda children: children[0] | {o.RUNNING}),
    _entry("GoalUpdatedController", _DECORATOR, "decorator/goal_updated_controller.cpp",
           "goal_updated_controller", "GoalUpdatedController", "GOAL_UPDATED_CONTROLLER",
           ports=_GOALS, outcomes=lambda children: children[0] | {o.RUNNING}),
    _entry("PathLongerOnApproach", _DECORATOR, "decorator/path_longer_on_approach.cpp",
           "path_longer_on_approach", "PathLongerOnApproach", "PATH_LONGER_ON_APPROACH",
           ports=_APPROACH, outcomes=lambda children: children[0] | {o.SUCCESS}),
    _entry("GoalUpdater", _DECORATOR, "decorator/goal_updater_node.cpp", "goal_updater",
           "GoalUpdater", "GOAL_UPDATER", ports=_UPDATER),
)

_HUMBLE_ONLY = {
    "RoundRobin": _entry("RoundRobin", _CONTROL, "control/round_robin_node.cpp",
                         "round_robin", "RoundRobinHumble", "ROUND_ROBIN_HUMBLE",
                         skipping=Skipping(absorbs=True)),
    "GoalUpdater": _entry("GoalUpdater", _DECORATOR, "decorator/goal_updater_node.cpp",
                          "goal_updater", "GoalUpdaterHumble", "GOAL_UPDATER_HUMBLE",
                          ports=(_GOAL_IN, _GOAL_OUT)),
}
_NOT_IN_HUMBLE = ("NonblockingSequence", "PauseResumeController", "PersistentSequence")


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
