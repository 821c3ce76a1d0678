"""The seed paper's two trees (trees/idle.xml, trees/look_for_user.xml).

Two kinds of evidence:

* the real engine (BehaviorTree.CPP 4.8.2 through `behaviortreepy`) accepts every tree of
  the example (corrected, paper and mutants) and, with stub leaves standing for the ARI
  robot, runs the corrected trees through the scenarios the paper describes;
* `btverify check` proves every property of their specs (exit 0), and finds the
  paper's versions (trees/paper/) violating the properties the correction repairs.

The binding cannot declare ports for custom leaves, and BT.CPP rejects an attribute that
is not a declared port, so the engine runs a copy of each file whose custom leaves keep
only their `name`; their data flow (username, POIgoal, ListPois) goes through blackboard
writes made by the stubs, exactly the keys the ports are remapped to.
"""

from __future__ import annotations

import dataclasses
import pathlib
import subprocess
import sys

import pytest
from lxml import etree

from btverify.check import Options, verify
from btverify.engines import Verdict

ROOT = pathlib.Path(__file__).resolve().parent.parent
TREES = ROOT / "trees"
PROPERTIES = ROOT / "properties"

EXAMPLE_TREES = sorted(
    p for p in TREES.rglob("*.xml")
    if p.parent.name not in ("subtrees", "nav2") and not p.name.startswith("nav2_")
)
"""The SHAPES trees and their mutants (Nav2's trees need Nav2's plugins, which the real
engine's binding does not have: tests/test_nav2_trees.py)."""
CUSTOM_KINDS = ("Action", "Condition")


# --------------------------------------------------------------------------- engine copy

def custom_leaf_ids(document: etree._ElementTree) -> set[str]:
    """IDs declared as Action/Condition in the file's <TreeNodesModel>."""
    return {
        model.get("ID")
        for model in document.getroot().iterfind("TreeNodesModel/*")
        if model.tag in CUSTOM_KINDS
    }


def copy_for_engine(tree: pathlib.Path, destination: pathlib.Path) -> pathlib.Path:
    """Copy `tree` and the files it includes under `destination`, keeping their relative
    layout, with every custom leaf stripped down to its `name`. Returns the new path."""
    copied = destination / tree.relative_to(TREES)
    copied.parent.mkdir(parents=True, exist_ok=True)
    document = etree.parse(str(tree))
    custom = custom_leaf_ids(document)
    for element in document.getroot().iter():
        if element.tag in custom:
            for attribute in list(element.attrib):
                if attribute != "name":
                    del element.attrib[attribute]
    document.write(str(copied), xml_declaration=True, encoding="UTF-8")
    for include in document.getroot().iterfind("include"):
        copy_for_engine((tree.parent / include.get("path")).resolve(), destination)
    return copied


# --------------------------------------------------------------------------- stub robot

@dataclasses.dataclass
class Robot:
    """What the stub leaves see at each tick (1-based) and what they did.

    `face(t)`, `interaction(t)`: sensor values; `identity(t)`: the name the recogniser
    outputs, or None when it recognises nobody. Async actions run for `action_ticks`
    ticks (onStart counts as the first) and succeed. `events` records (tick, node name,
    callback) for every leaf call.
    """

    face: callable
    interaction: callable
    identity: callable
    action_ticks: int = 2
    tick: int = 0
    events: list = dataclasses.field(default_factory=list)
    _remaining: dict = dataclasses.field(default_factory=dict)

    def started(self, name: str) -> list[int]:
        return [t for t, n, cb in self.events if n == name and cb == "onStart"]

    def called(self, name: str) -> list[int]:
        return [t for t, n, _ in self.events if n == name]

    def factory(self):
        import behaviortreepy as bt

        ok, failed, running = bt.NodeStatus.SUCCESS, bt.NodeStatus.FAILURE, bt.NodeStatus.RUNNING

        def condition(reading):
            def tick(node):
                self.events.append((self.tick, node.name(), "tick"))
                return ok if reading(node) else failed
            return tick

        def recognise(node):
            who = self.identity(self.tick)
            if who is not None:
                node.config().blackboard.set_string("username", who)
            return who is not None

        def select_poi(node):
            self.events.append((self.tick, node.name(), "tick"))
            board = node.config().blackboard
            pois = [p for p in board.get_string("ListPois").split(";") if p]
            if not pois:
                return failed
            board.set_string("POIgoal", pois[0])
            board.set_string("ListPois", ";".join(pois[1:]))
            return ok

        def on_start(node):
            self.events.append((self.tick, node.name(), "onStart"))
            self._remaining[node.uid()] = self.action_ticks - 1
            return on_running(node, record=False)

        def on_running(node, record=True):
            if record:
                self.events.append((self.tick, node.name(), "onRunning"))
            if self._remaining[node.uid()] > 0:
                self._remaining[node.uid()] -= 1
                return running
            return ok

        def on_halted(node):
            self.events.append((self.tick, node.name(), "onHalted"))

        def web(node):
            self.events.append((self.tick, node.name(), "tick"))
            return ok

        factory = bt.BehaviorTreeFactory()
        factory.register_simple_condition("ShapesFaceConditional", condition(lambda n: self.face(self.tick)))
        factory.register_simple_condition("InteractionStatusConditional",
                                          condition(lambda n: self.interaction(self.tick)))
        factory.register_simple_condition("ShapesFaceIdentifConditional", condition(recognise))
        factory.register_simple_action("SelectPoiAction", select_poi)
        factory.register_simple_action("GoToWebAction", web)
        for action in ("TTSAction", "GoToPOIAction", "UndockAction", "DockAction"):
            factory.register_simple_stateful_action(action, on_start, on_running, on_halted)
        return factory

    def run(self, tree_file: pathlib.Path, blackboard: dict[str, str], ticks: int) -> str:
        """Tick the tree (tickExactlyOnce) until it completes or `ticks` ticks; return the
        last root status."""
        import behaviortreepy as bt

        board = bt.Blackboard.create()
        for key, value in blackboard.items():
            board.set_string(key, value)
        tree = self.factory().create_tree_from_file(str(tree_file), board)
        status = None
        for self.tick in range(1, ticks + 1):
            status = tree.tick_exactly_once()
            if status in (bt.NodeStatus.SUCCESS, bt.NodeStatus.FAILURE):
                break
        tree.halt_tree()
        return bt.to_string(status)


REMINDER = {"name": "Sara", "text": "Time for your medication", "ListPois": "PointA;PointB;PointC"}


@pytest.fixture
def engine_trees(tmp_path):
    pytest.importorskip("behaviortreepy", reason="the real BT.CPP engine (behaviortreepy==0.1.4) is not installed")
    return lambda tree: copy_for_engine(tree, tmp_path)


# --------------------------------------------------------------------------- the engine accepts them

@pytest.mark.parametrize("tree", EXAMPLE_TREES, ids=lambda p: str(p.relative_to(TREES)))
def test_the_real_engine_builds_every_tree_of_the_example(engine_trees, tree):
    robot = Robot(face=lambda t: False, interaction=lambda t: False, identity=lambda t: None)
    robot.run(engine_trees(tree), REMINDER, ticks=3)
    assert robot.events, "no leaf was ever ticked"


# --------------------------------------------------------------------------- look for user

def test_nobody_found_visits_every_point_then_docks(engine_trees):
    robot = Robot(face=lambda t: False, interaction=lambda t: False, identity=lambda t: None)
    status = robot.run(engine_trees(TREES / "look_for_user.xml"), REMINDER, ticks=60)
    assert status == "SUCCESS"
    assert len(robot.started("Undock")) == 1
    assert len(robot.started("GoToPoi")) == 3
    assert len(robot.started("SayTheName")) == 3
    assert robot.started("DockWithoutUser")
    assert not robot.called("ShowReminder") and not robot.started("SayHello")


def test_the_target_user_met_on_the_way_gets_the_reminder_and_the_robot_docks(engine_trees):
    robot = Robot(face=lambda t: t >= 5, interaction=lambda t: t < 20,
                  identity=lambda t: "Sara" if t >= 5 else None, action_ticks=3)
    status = robot.run(engine_trees(TREES / "look_for_user.xml"), REMINDER, ticks=60)
    assert status == "SUCCESS"
    first_face = min(t for t in robot.called("FaceDetected") if robot.face(t))
    halts = [t for t, n, cb in robot.events if n == "GoToPoi" and cb == "onHalted"]
    assert halts and halts[0] == first_face, "navigation must be halted in the tick the face is seen"
    assert robot.called("ShowReminder") and robot.started("SayReminder")
    assert not robot.called("AskToAuthenticate")
    assert robot.started("SayGoodbye")[0] < robot.started("DockAfterInteraction")[0]
    assert not robot.started("DockWithoutUser")


def test_another_user_is_asked_to_log_in_and_never_sees_the_reminder(engine_trees):
    robot = Robot(face=lambda t: t >= 6, interaction=lambda t: t < 20,
                  identity=lambda t: "Maria" if t >= 6 else None)
    status = robot.run(engine_trees(TREES / "look_for_user.xml"), REMINDER, ticks=60)
    assert status == "SUCCESS"
    assert robot.called("AskToAuthenticate")
    assert not robot.called("ShowReminder") and not robot.started("SayReminder")
    assert robot.started("DockAfterInteraction")


# --------------------------------------------------------------------------- idle

def test_idle_wakes_up_shows_the_apps_menu_and_goes_back_to_sleep(engine_trees):
    robot = Robot(face=lambda t: 4 <= t < 15, interaction=lambda t: 4 <= t < 15,
                  identity=lambda t: "Sara" if 4 <= t < 15 else None)
    robot.run(engine_trees(TREES / "idle.xml"), {}, ticks=30)
    sleeps = robot.started("GoToSleep")
    assert robot.started("WakeUp")
    menu = robot.called("ShowAppsMenu")
    assert menu and not robot.called("ShowLoginPage")
    assert any(t > menu[0] for t in sleeps), "the robot must go back to sleep after the interaction"
    assert not any(menu[0] < t < 15 for t in sleeps), "no sleeping while the interaction lasts"


def test_idle_keeps_sleeping_without_interaction(engine_trees):
    robot = Robot(face=lambda t: False, interaction=lambda t: False, identity=lambda t: None)
    robot.run(engine_trees(TREES / "idle.xml"), {}, ticks=20)
    assert robot.started("GoToSleep")
    assert not robot.started("WakeUp")


# --------------------------------------------------------------------------- btverify check

def btverify(*arguments: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "btverify", *arguments],
                          cwd=ROOT, capture_output=True, text=True, timeout=600)


@pytest.mark.parametrize("stem", ["idle", "look_for_user"])
def test_every_property_of_the_corrected_tree_holds(stem):
    result = btverify("check", f"trees/{stem}.xml", "--spec", f"properties/{stem}.toml")
    assert result.returncode == 0, result.stdout + result.stderr


# The finding on the paper's version (docs/example-shapes.md): its face branches look
# once, so a face that appears a tick late is never seen.
PAPER_VIOLATES = {
    "idle": ["proceeds_on_face"],
    "look_for_user": ["stops_for_face", "target_gets_reminder"],
}


@pytest.mark.parametrize("stem", sorted(PAPER_VIOLATES))
def test_the_paper_trees_violate_what_the_fix_repairs(stem):
    report = verify(str(TREES / "paper" / f"{stem}.xml"), str(PROPERTIES / f"{stem}.toml"),
                    Options(properties=tuple(PAPER_VIOLATES[stem])))
    assert {r.name: r.verdict for r in report.results} == \
        {name: Verdict.VIOLATED for name in PAPER_VIOLATES[stem]}
