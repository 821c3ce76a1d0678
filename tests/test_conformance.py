"""The reference executor reproduces every golden trace of BehaviorTree.CPP 4.8.2.

Each case in tests/conformance/ (and v3/) is run with `btverify.scenario.run_scenario`
and compared with the recorded trace, tick by tick: the root result, the error, the
leaf callbacks in order, every event in order (including those between ticks), every
node's status, the root and SubTree blackboards; for `halt_at_end`, the halt as well;
for trees BT.CPP refuses to build, the creation error. Timing-sensitive cases run on the
virtual clock with the scenario's periods and pauses.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from btverify.scenario import load_scenario, run_scenario

HERE = Path(__file__).parent / "conformance"
CASES = sorted((HERE / "cases").glob("*.xml")) + sorted((HERE / "v3").glob("*.xml"))
NODE_FIELDS = ("key", "uid", "path", "name", "id", "kind", "pos", "tree", "parent",
               "children", "ports", "conditions")
TICK_FIELDS = ("tick", "blackboard_updates", "blackboard_update_errors",
               "events_before_tick", "root", "error", "callbacks", "events", "status",
               "blackboard", "subtree_blackboards")
HALT_FIELDS = ("callbacks", "events", "status", "blackboard", "error")


def scenario_of(tree: Path) -> Path:
    if tree.parent.name == "v3":
        return tree.parent / "v3.scenario.json"
    return tree.with_suffix(".scenario.json")


def pick(mapping: dict, fields: tuple[str, ...]) -> dict:
    return {field: mapping[field] for field in fields if field in mapping}


@pytest.fixture(scope="module", params=CASES, ids=[case.stem for case in CASES])
def case(request):
    tree = request.param
    golden = json.loads(tree.with_suffix(".trace.json").read_text())
    ours = run_scenario(str(tree), load_scenario(str(scenario_of(tree))))
    return golden, ours


def test_there_are_cases():
    assert len(CASES) >= 76


def test_creation(case):
    golden, ours = case
    if "nodes" not in golden:
        assert pick(ours.get("error", {}), tuple(golden["error"])) == golden["error"]
        assert "ticks" not in ours
    else:
        assert "error" not in ours
        assert [pick(n, NODE_FIELDS) for n in ours["nodes"]] == \
            [pick(n, NODE_FIELDS) for n in golden["nodes"]]
        assert ours["initial_blackboard"] == golden["initial_blackboard"]
        assert ours["main_tree"] == golden["main_tree"]


def test_ticks(case):
    golden, ours = case
    assert len(ours.get("ticks", ())) == len(golden.get("ticks", ()))
    for mine, theirs in zip(ours.get("ticks", ()), golden.get("ticks", ())):
        assert pick(mine, TICK_FIELDS) == pick(theirs, TICK_FIELDS), f"tick {theirs['tick']}"


def test_halt(case):
    golden, ours = case
    assert ("halt" in ours) == ("halt" in golden)
    if "halt" in golden:
        assert pick(ours["halt"], HALT_FIELDS) == pick(golden["halt"], HALT_FIELDS)
