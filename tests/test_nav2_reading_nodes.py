"""Nav2's decorators that take readings of the robot, on the reference executor, tick by
tick, as their sources say (ros-navigation/navigation2 nav2_behavior_tree/plugins/
decorator/, main d64b6164, humble 4cefd255): DistanceController, SpeedController,
GoalUpdatedController, PathLongerOnApproach, GoalUpdater.

The robot's readings are answered by a `Robot` oracle from the answers the test queues
(a question asked with no answer queued is a failure of the test: the node asked where
its source reads nothing that decides)."""

from __future__ import annotations

import pytest

from btverify.executor import Executor, LeafFactory
from btverify.expand import expand
from btverify.loader import load
from test_nav2_nodes import Children, dummies, ticks


class Robot:
    """Answers each node's readings in order (`answers`), and the goal GoalUpdater
    receives (`goal`)."""

    def __init__(self):
        self.answers: list[bool] = []
        self.asked = 0
        self.goal: object = "received"

    def queue(self, *answers: bool) -> None:
        self.answers.extend(answers)

    def outcome(self, instance, allowed):
        assert allowed == [False, True]
        assert self.answers, f"{instance.path} asked a reading no answer was queued for"
        self.asked += 1
        return self.answers.pop(0)

    def write(self, instance, port):
        return self.goal

    def sensor(self, name):
        raise AssertionError("no sensor here")


def run(tmp_path, body: str, children: Children, robot: Robot, version: int = 4):
    path = tmp_path / "tree.xml"
    path.write_text(f'<root BTCPP_format="{version}" main_tree_to_execute="Main">'
                    f'<BehaviorTree ID="Main">{body}</BehaviorTree></root>')
    factory = LeafFactory({"Dummy": children.factory().get("Dummy")}, oracle=robot)
    return Executor(expand(load(str(path))), factory)


def tick(executor) -> str:
    record = executor.tick()
    assert record.error is None, record.error.message
    return record.root.name


def all_answered(robot: Robot) -> bool:
    return not robot.answers


# ------------------------------------------------------------ PathLongerOnApproach

def test_path_longer_on_approach_succeeds_without_ticking_when_the_path_is_not_longer(
        tmp_path):
    kids, robot = Children(a="RUNNING"), Robot()
    ex = run(tmp_path, f"<PathLongerOnApproach>{dummies('a')}</PathLongerOnApproach>",
             kids, robot)
    robot.queue(False)
    assert tick(ex) == "SUCCESS" and kids.take() == [] and all_answered(robot)


def test_path_longer_on_approach_ticks_the_child_and_resets_it_when_it_completes(tmp_path):
    kids, robot = Children(a="RUNNING"), Robot()
    ex = run(tmp_path, f"<PathLongerOnApproach>{dummies('a')}</PathLongerOnApproach>",
             kids, robot)
    robot.queue(True)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a")
    kids.set(a="FAILURE")
    robot.queue(True)
    assert tick(ex) == "FAILURE" and kids.take() == ticks("a")
    assert ex.root.children[0].status.name == "IDLE"


def test_path_longer_on_approach_leaves_a_running_child_running_when_the_path_is_fine(
        tmp_path):
    """The source returns SUCCESS without halting the child it ticked before."""
    kids, robot = Children(a="RUNNING"), Robot()
    ex = run(tmp_path, f"<PathLongerOnApproach>{dummies('a')}</PathLongerOnApproach>",
             kids, robot)
    robot.queue(True, False)
    assert tick(ex) == "RUNNING"
    assert tick(ex) == "SUCCESS" and kids.take() == ticks("a")
    assert ex.root.children[0].status.name == "RUNNING"


# ------------------------------------------------------------ GoalUpdatedController

def test_goal_updated_controller_ticks_at_start_and_then_only_for_a_new_goal(tmp_path):
    kids, robot = Children(a="SUCCESS"), Robot()
    body = f"<Sequence><GoalUpdatedController>{dummies('a')}</GoalUpdatedController>" \
           f"{dummies('b')}</Sequence>"
    kids.set(b="RUNNING")
    ex = run(tmp_path, body, kids, robot)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b")
    assert robot.asked == 0
    ex2 = run(tmp_path, f"<GoalUpdatedController>{dummies('a')}</GoalUpdatedController>",
              kids, robot)
    kids.set(a="RUNNING")
    assert tick(ex2) == "RUNNING" and kids.take() == ticks("a")
    kids.set(a="SUCCESS")
    assert tick(ex2) == "SUCCESS" and kids.take() == ticks("a") and robot.asked == 0


def test_goal_updated_controller_waits_for_a_goal_update(tmp_path):
    """Its status after SUCCESS is not IDLE (PipelineSequence leaves it), so the next
    tick is no new start."""
    kids, robot = Children(a="SUCCESS", b="RUNNING"), Robot()
    body = f"<PipelineSequence><GoalUpdatedController>{dummies('a')}" \
           f"</GoalUpdatedController>{dummies('b')}</PipelineSequence>"
    ex = run(tmp_path, body, kids, robot)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b")
    robot.queue(False)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("b") and all_answered(robot)
    robot.queue(True)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b") and all_answered(robot)


# ------------------------------------------------------------ SpeedController

def test_speed_controller_ticks_at_start_while_running_and_when_the_period_passed(tmp_path):
    kids, robot = Children(a="SUCCESS", b="RUNNING"), Robot()
    body = f"<PipelineSequence><SpeedController>{dummies('a')}</SpeedController>" \
           f"{dummies('b')}</PipelineSequence>"
    ex = run(tmp_path, body, kids, robot)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b")
    robot.queue(False)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("b")
    robot.queue(True)
    kids.set(a="RUNNING")
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b")
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b") and all_answered(robot)


def test_speed_controller_refuses_a_rate_of_zero(tmp_path):
    from btverify.executor.errors import CreationError
    with pytest.raises(CreationError, match="rate <= 0.0"):
        run(tmp_path, f'<SpeedController max_rate="0">{dummies("a")}</SpeedController>',
            Children(a="SUCCESS"), Robot())


# ------------------------------------------------------------ DistanceController

def test_distance_controller_ticks_when_the_distance_is_travelled(tmp_path):
    kids, robot = Children(a="SUCCESS", b="RUNNING"), Robot()
    body = f"<PipelineSequence><DistanceController>{dummies('a')}</DistanceController>" \
           f"{dummies('b')}</PipelineSequence>"
    ex = run(tmp_path, body, kids, robot)
    robot.queue(True, True, True)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b") and all_answered(robot)
    robot.queue(True, False)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("b") and all_answered(robot)
    robot.queue(True, True, True)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a", "b") and all_answered(robot)


def test_distance_controller_fails_without_the_robots_pose(tmp_path):
    kids, robot = Children(a="SUCCESS"), Robot()
    ex = run(tmp_path, f"<DistanceController>{dummies('a')}</DistanceController>", kids,
             robot)
    robot.queue(False)
    assert tick(ex) == "FAILURE" and kids.take() == [] and all_answered(robot)
    robot.queue(True, True, False)
    assert tick(ex) == "FAILURE" and kids.take() == ticks("a") and all_answered(robot)


def test_distance_controller_halt_rearms_the_first_tick(tmp_path):
    kids, robot = Children(a="RUNNING"), Robot()
    ex = run(tmp_path, f"<DistanceController>{dummies('a')}</DistanceController>", kids,
             robot)
    robot.queue(True, True)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a")
    ex.halt()
    assert ("halt", "a") in kids.take()
    robot.queue(True, True)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("a") and all_answered(robot)


# ------------------------------------------------------------ GoalUpdater

def test_goal_updater_writes_the_received_goal_before_ticking_the_child(tmp_path):
    kids, robot = Children(a="SUCCESS"), Robot()
    body = f'<GoalUpdater input_goal="{{goal}}" output_goal="{{updated}}">{dummies("a")}' \
           "</GoalUpdater>"
    ex = run(tmp_path, body, kids, robot)
    robot.goal = "new pose"
    assert tick(ex) == "SUCCESS" and kids.take() == ticks("a")
    assert ex.blackboard().snapshot().get("updated") == "new pose"


def test_goal_updater_humble_has_no_goals_output(tmp_path):
    kids, robot = Children(a="SUCCESS"), Robot()
    body = f'<GoalUpdater output_goal="{{updated}}" output_goals="{{many}}">' \
           f'{dummies("a")}</GoalUpdater>'
    main = run(tmp_path, body, kids, robot)
    assert tick(main) == "SUCCESS"
    assert main.blackboard().snapshot().get("many") == "received"
    from btverify.executor.errors import CreationError
    with pytest.raises(CreationError, match="output_goals"):
        run(tmp_path, body, kids, robot, version=3)
    humble = run(tmp_path, body.replace(' output_goals="{many}"', ""), kids, robot, version=3)
    assert tick(humble) == "SUCCESS"
    assert humble.blackboard().snapshot().get("updated") == "received"


# ------------------------------------------------------------ PauseResumeController

def pause_resume(*names: str) -> str:
    return f"<PauseResumeController>{dummies(*names)}</PauseResumeController>"


def test_pause_resume_controller_runs_the_resumed_child_until_it_succeeds(tmp_path):
    kids, robot = Children(r="RUNNING", p="RUNNING"), Robot()
    ex = run(tmp_path, pause_resume("r", "p"), kids, robot)
    robot.queue(False)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("r") and all_answered(robot)
    kids.set(r="SUCCESS")
    robot.queue(False)
    assert tick(ex) == "SUCCESS" and kids.take() == ticks("r") and all_answered(robot)


def test_pause_resume_controller_pauses_and_resumes_through_its_event_children(tmp_path):
    """As Nav2's test_pause_resume_controller: a pause call halts the RESUMED child and
    runs ON_PAUSE to completion, then PAUSED; a resume call runs ON_RESUME, then
    RESUMED again. A resume call is asked only while PAUSED."""
    kids, robot = Children(r="RUNNING", p="RUNNING", on_p="SUCCESS", on_r="SUCCESS"), Robot()
    ex = run(tmp_path, pause_resume("r", "p", "on_p", "on_r"), kids, robot)
    robot.queue(False)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("r")
    robot.queue(True)
    assert tick(ex) == "RUNNING" and kids.take() == [("halt", "r"), ("tick", "on_p")]
    robot.queue(False, False)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("p")
    robot.queue(True, False)
    assert tick(ex) == "RUNNING" and kids.take() == [("halt", "p"), ("tick", "on_r")]
    robot.queue(False)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("r") and all_answered(robot)


def test_pause_resume_controller_refuses_a_pause_while_paused(tmp_path):
    kids, robot = Children(r="RUNNING", p="RUNNING"), Robot()
    ex = run(tmp_path, pause_resume("r", "p"), kids, robot)
    robot.queue(True)
    assert tick(ex) == "RUNNING" and kids.take() == [] and ex.root.state == 1
    robot.queue(False, True)
    assert tick(ex) == "RUNNING" and kids.take() == ticks("p") and all_answered(robot)


def test_pause_resume_controller_fails_with_a_failing_child_and_halt_resumes(tmp_path):
    kids, robot = Children(r="RUNNING", p="FAILURE"), Robot()
    ex = run(tmp_path, pause_resume("r", "p"), kids, robot)
    robot.queue(True)
    assert tick(ex) == "RUNNING"
    robot.queue(False, False)
    assert tick(ex) == "FAILURE" and ex.root.state == 1
    ex.halt()
    assert ex.root.state == 0


def test_pause_resume_controller_needs_one_to_four_children(tmp_path):
    kids, robot = Children(a="SUCCESS"), Robot()
    ex = run(tmp_path, pause_resume("a", "a", "a", "a", "a"), kids, robot)
    record = ex.tick()
    assert record.error is not None and "at most four children" in record.error.message
