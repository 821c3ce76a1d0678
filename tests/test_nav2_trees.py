"""Nav2's default trees, as Nav2 ships them (trees/nav2/: navigate-to-pose, consistent
replanning, follow-point and goal patience, main and Humble; bounds check, the docking
application example; through-poses, main and Humble; routing), check with the Nav2 pack and their specs in properties/nav2/:
every property holds, every property of a spec with mutants is the catch of one
in trees/mutants/ (whose violation tests/test_mutants.py checks), and the triggers of
the navigate-to-pose properties happen."""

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


OTHER_SPECS = {name: SPEC.with_name(f"{name}.toml") for name in (
    "follow_point", "follow_point_humble", "goal_patience", "goal_patience_humble",
    "bounds_check", "docking", "through_poses_humble", "through_poses", "routing")}
WITH_MUTANTS = ("goal_patience", "goal_patience_humble", "bounds_check", "docking",
                "follow_point", "follow_point_humble", "through_poses_humble",
                "through_poses", "routing")


def tree_of(spec: pathlib.Path) -> pathlib.Path:
    """The tree a spec names (`tree`, relative to the spec file)."""
    return (spec.parent / tomllib.loads(spec.read_text("utf-8"))["tree"]).resolve()


@pytest.mark.parametrize("tree,spec", [
    (TREE, SPEC), (HUMBLE_TREE, HUMBLE_SPEC), (CONSISTENT_TREE, CONSISTENT_SPEC),
    (CONSISTENT_HUMBLE_TREE, CONSISTENT_HUMBLE_SPEC),
    *((tree_of(spec), spec) for spec in OTHER_SPECS.values())],
    ids=["main", "humble", "consistent-main", "consistent-humble", *OTHER_SPECS])
def test_every_property_holds_on_nav2s_tree_and_not_vacuously(tree, spec):
    report = verify(str(tree), str(spec), Options())
    verdicts = {r.name: r.verdict for r in report.results}
    stated = set(load_spec(str(spec)).properties)
    assert len(stated) >= 3
    assert set(verdicts.values()) == {Verdict.HOLDS}, verdicts
    vacuous = {r.name: r.vacuous for r in report.results if r.name in stated and r.vacuous}
    assert not vacuous
    assert not [note for note in report.notes if "vacuity not decided" in note.message]


@pytest.mark.parametrize("spec", [SPEC, HUMBLE_SPEC, CONSISTENT_SPEC, CONSISTENT_HUMBLE_SPEC, *(
    OTHER_SPECS[name] for name in WITH_MUTANTS)],
    ids=["main", "humble", "consistent", "consistent-humble", *WITH_MUTANTS])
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
