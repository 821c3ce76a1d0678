"""Nav2's default navigate-to-pose tree, as Nav2 ships it (trees/nav2/, main and Humble),
checks with the Nav2 pack and its spec: every property holds on both versions, every
property is the catch of a mutant of the main tree in trees/mutants/ (whose violation
tests/test_mutants.py checks), and the trigger of every implication happens."""

from __future__ import annotations

import pathlib
import tomllib

import pytest

from btverify.check import Options, verify
from btverify.engines import Verdict
from btverify.spec.load import load as load_spec

ROOT = pathlib.Path(__file__).resolve().parent.parent
TREE = ROOT / "trees" / "nav2" / "navigate_to_pose_w_replanning_and_recovery.xml"
SPEC = ROOT / "properties" / "nav2" / "navigate_to_pose.toml"
HUMBLE_TREE = TREE.with_name("navigate_to_pose_w_replanning_and_recovery_humble.xml")
HUMBLE_SPEC = SPEC.with_name("navigate_to_pose_humble.toml")
CONSISTENT_TREE = TREE.with_name(
    "nav_to_pose_with_consistent_replanning_and_if_path_becomes_invalid.xml")
CONSISTENT_SPEC = SPEC.with_name("consistent_replanning.toml")
CONSISTENT_HUMBLE_TREE = CONSISTENT_TREE.with_name(CONSISTENT_TREE.stem + "_humble.xml")
CONSISTENT_HUMBLE_SPEC = SPEC.with_name("consistent_replanning_humble.toml")
MUTANTS = tomllib.loads((ROOT / "trees" / "mutants" / "MUTANTS.toml").read_text("utf-8"))


@pytest.mark.parametrize("tree,spec", [
    (TREE, SPEC), (HUMBLE_TREE, HUMBLE_SPEC), (CONSISTENT_TREE, CONSISTENT_SPEC),
    (CONSISTENT_HUMBLE_TREE, CONSISTENT_HUMBLE_SPEC)],
    ids=["main", "humble", "consistent-main", "consistent-humble"])
def test_every_property_holds_on_nav2s_tree(tree, spec):
    report = verify(str(tree), str(spec), Options())
    verdicts = {r.name: r.verdict for r in report.results}
    assert len(verdicts) >= 3
    assert set(verdicts.values()) == {Verdict.HOLDS}, verdicts


@pytest.mark.parametrize("spec", [SPEC, CONSISTENT_SPEC], ids=["main", "consistent"])
def test_every_property_is_the_catch_of_a_mutant(spec):
    caught = {entry["property"] for entry in MUTANTS.values()
              if ROOT / entry["spec"] == spec}
    assert set(load_spec(str(spec)).properties) == caught


def test_the_triggers_happen(tmp_path):
    probe = tmp_path / "triggers.toml"
    probe.write_text(f"import = [{str(SPEC)!r}]\n"
                     "[property.starts_moving_never]\n"
                     "formula = 'G !(world.moving && !(Y world.moving))'\n"
                     "[property.goal_update_never]\n"
                     "formula = 'G !sensor.goal_updated'\n"
                     "[property.recovers_never]\n"
                     "formula = 'G !world.recovering'\n", encoding="utf-8")
    report = verify(str(TREE), str(probe), Options(properties=(
        "starts_moving_never", "goal_update_never", "recovers_never")))
    assert {r.verdict for r in report.results} == {Verdict.VIOLATED}
