"""GoalUpdatedController (Nav2 nav2_behavior_tree/plugins/decorator/
goal_updated_controller.cpp, main d64b6164; Humble 4cefd255 is the same without SKIPPED).

Ticks its child when the node starts from IDLE, while the child is RUNNING, and in a
tick in which bt_navigator's `goal` or `goals` entry differs from the last one the node
saw (a reading of the robot, `readings`, asked only when it decides: the child not
RUNNING and the node not starting); otherwise it returns RUNNING without ticking it.
The child's status is returned. No memory survives a tick (Nav2's `goal_was_updated_`
is consumed in the tick that sets it). Halt: DecoratorNode::halt (no override).
"""

from __future__ import annotations

from btverify.executor.nav2.readings import ReadingGate

QUESTION = "the goal was updated"


class GoalUpdatedController(ReadingGate):
    question = QUESTION
