"""Input ports a Nav2 node does without: Nav2 fills them when the tree leaves them out.

Nav2's palette (`nav2_tree_nodes.xml`) declares these ports without a default, so a
palette alone would make lint call each one missing; Nav2's sources say otherwise
(ros-navigation/navigation2 at a3a97043, `nav2_behavior_tree/`):

* every action node (`include/nav2_behavior_tree/bt_action_node.hpp`, and the cancel
  nodes of `bt_cancel_action_node.hpp`) takes `server_name` only if given (else the
  action name it was registered with) and `server_timeout` with `getInputOrBlackboard`
  (bt_navigator's blackboard entry); every service node (`bt_service_node.hpp`) does
  the same with `service_name` and `server_timeout`;
* `goal` / `goals` of the goal-update conditions and decorators come from the blackboard
  (`getInputOrBlackboard`, `condition/goal_updated_condition.cpp`,
  `condition/globally_updated_goal_condition.cpp`, `decorator/goal_updated_controller.cpp`,
  `decorator/speed_controller.cpp`);
* `global_frame` / `robot_base_frame` come from the port or the node's parameter
  (`deconflictPortAndParamFrame`, e.g. `condition/is_goal_nearby_condition.cpp`,
  `action/get_current_pose_action.cpp`, `decorator/distance_controller.cpp`);
* the ports `PORTS` lists per node are read with `getInput` and a fallback when absent
  (`action/compute_path_to_pose_action.cpp`, `action/follow_path_action.cpp`,
  `action/compute_route_action.cpp`, `decorator/goal_updater_node.cpp`, ...), or have a
  default in the C++ `providedPorts()` that
  the palette does not state (`time_allowance`, Humble).

bt_navigator writes `NAVIGATOR_ENTRIES` to the root blackboard before it ticks a tree
(`include/nav2_behavior_tree/bt_action_server_impl.hpp`; the goal, path and waypoint
entries under their default parameter names, `nav2_bt_navigator/src/navigators/`), so
a Nav2 tree reading them reads entries that are set.
"""

from __future__ import annotations

ACTION_NODES = frozenset({
    "BackUp", "DriveOnHeading", "Spin", "Wait", "AssistedTeleop", "ComputePathToPose",
    "ComputePathThroughPoses", "ComputeRoute", "ComputeAndTrackRoute", "SmoothPath",
    "FollowPath", "FollowObject", "NavigateToPose", "NavigateThroughPoses", "DockRobot",
    "UndockRobot", "CancelControl", "CancelBackUp", "CancelDriveOnHeading", "CancelSpin",
    "CancelAssistedTeleop", "CancelWait", "CancelComputeAndTrackRoute", "CancelFollowObject",
})
"""Nav2's `BtActionNode`s and `BtCancelActionNode`s."""

SERVICE_NODES = frozenset({
    "ClearEntireCostmap", "ClearCostmapExceptRegion", "ClearCostmapAroundRobot",
    "ClearCostmapAroundPose", "RemoveInCollisionGoals", "ReinitializeGlobalLocalization",
    "ToggleCollisionMonitor", "CheckPoseOccupancy", "ValidatePath",
})
"""Nav2's `BtServiceNode`s."""

_ACTION_PORTS = frozenset({"server_name", "server_timeout", "cancel_timeout"})
_SERVICE_PORTS = frozenset({"service_name", "server_timeout"})
_FRAMES = frozenset({"global_frame", "robot_base_frame"})
_CLEARING = frozenset({"plugins"})  # action/clear_costmap_service.cpp
_GOALS = frozenset({"goal", "goals"})

PORTS: dict[str, frozenset[str]] = {
    "ComputePathToPose": frozenset({"start", "use_start", "viapoints"}),
    "ComputePathThroughPoses": frozenset({"start"}),
    "FollowPath": frozenset({"goal_checker_id", "progress_checker_id", "path_handler_id"}),
    "ClearEntireCostmap": _CLEARING, "ClearCostmapExceptRegion": _CLEARING,
    "ClearCostmapAroundRobot": _CLEARING, "ClearCostmapAroundPose": _CLEARING,
    "GoalUpdated": _GOALS, "GlobalUpdatedGoal": _GOALS,
    "GoalUpdatedController": _GOALS, "SpeedController": _GOALS,
    "GoalUpdater": frozenset({"input_goal", "input_goals"}),
    "ComputeRoute": frozenset({"start", "start_id", "goal_id"}),
    "IsGoalNearby": _FRAMES, "ArePosesNear": _FRAMES, "GetCurrentPose": _FRAMES,
    "DistanceController": _FRAMES, "RemovePassedGoals": _FRAMES,
    "TruncatePathLocal": _FRAMES | {"pose"},
    "WouldAControllerRecoveryHelp": frozenset({"error_codes_to_check"}),
    "WouldAPlannerRecoveryHelp": frozenset({"error_codes_to_check"}),
    "WouldASmootherRecoveryHelp": frozenset({"error_codes_to_check"}),
    "WouldARouteRecoveryHelp": frozenset({"error_codes_to_check"}),
    "BackUp": frozenset({"time_allowance"}), "Spin": frozenset({"time_allowance"}),
    "DriveOnHeading": frozenset({"time_allowance"}),
}
"""Per node ID, the other ports it does without (see the module's sources)."""


def filled_by_nav2(node_id: str, port: str) -> bool:
    """Whether Nav2's node `node_id` runs without its input port `port` in the XML."""
    if node_id in ACTION_NODES and port in _ACTION_PORTS:
        return True
    if node_id in SERVICE_NODES and port in _SERVICE_PORTS:
        return True
    return port in PORTS.get(node_id, ())


NAVIGATOR_ENTRIES = frozenset({
    "node", "server_timeout", "cancel_timeout", "bt_loop_duration",
    "wait_for_service_timeout", "number_recoveries", "goal", "goals", "path",
    "waypoint_statuses",
})
"""Root blackboard entries bt_navigator sets before the first tick."""


def nav2_nodes() -> frozenset[str]:
    """The Nav2 node IDs this module knows: a tree using one is a Nav2 tree."""
    return ACTION_NODES | SERVICE_NODES | frozenset(PORTS)
