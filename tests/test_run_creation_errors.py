"""`btverify run` on a tree the engine cannot build: the trace says so at stage "create".

docs/semantics/FORMAT.md: a run whose tree cannot be built writes its trace with
`error: {stage: "create", type, message}` (here with the XML `location` too) and no
ticks, and `run` exits 1 (the engine threw), not 2 (bad input). Each case is first shown
to fail at creation in the real engine (behaviortreepy).
"""

from __future__ import annotations

import json

import pytest

from btcpp_oracle import run_btcpp
from btverify.cli import main

BEEP = {"kind": "sync_action", "returns": "SUCCESS"}
UNBUILDABLE = {
    "a SubTree naming no tree of the document":
        '<Sequence><SubTree ID="Nope"/></Sequence>',
    "a port the leaf's registration does not declare":
        '<Sequence><Beep level="3"/></Sequence>',
    "a port declared only in the TreeNodesModel":
        '<Sequence><Beep level="3"/></Sequence>'
        '</BehaviorTree><TreeNodesModel><Action ID="Beep"><input_port name="level"/>'
        '</Action></TreeNodesModel><BehaviorTree ID="Other"><AlwaysSuccess/>',
}


def document(body: str) -> str:
    return (f'<root BTCPP_format="4" main_tree_to_execute="Main">\n'
            f'<BehaviorTree ID="Main">{body}</BehaviorTree>\n</root>\n')


def run(tmp_path, xml: str, *options: str) -> int:
    tree = tmp_path / "tree.xml"
    tree.write_text(xml)
    scenario = tmp_path / "scenario.json"
    scenario.write_text(json.dumps({"ticks": 2, "leaves": {"Beep": BEEP}}))
    return main(["run", str(tree), "--scenario", str(scenario), *options])


@pytest.mark.parametrize("body", UNBUILDABLE.values(), ids=UNBUILDABLE.keys())
def test_a_tree_the_engine_cannot_build_is_a_creation_error(body, tmp_path, capsys):
    xml = document(body)
    assert run_btcpp(xml, {"Beep": BEEP}, 1).create_error is not None
    assert run(tmp_path, xml, "--format", "json") == 1
    trace = json.loads(capsys.readouterr().out)
    assert trace["error"]["stage"] == "create"
    assert trace["error"]["type"] == "RuntimeError"
    assert trace["error"]["location"].startswith(str(tmp_path / "tree.xml") + ":2:")
    assert "ticks" not in trace


def test_the_text_report_says_the_tree_could_not_be_built_and_where(tmp_path, capsys):
    assert run(tmp_path, document(UNBUILDABLE["a SubTree naming no tree of the document"])) == 1
    out = capsys.readouterr().out
    assert "the tree could not be built" in out and "Nope" in out
    assert f"(at {tmp_path / 'tree.xml'}:2:" in out


def test_a_leaf_without_ports_builds_and_runs(tmp_path, capsys):
    xml = document('<Sequence><Beep name="b" _skipIf="false"/></Sequence>')
    assert run_btcpp(xml, {"Beep": BEEP}, 1).create_error is None
    assert run(tmp_path, xml, "--format", "json") == 0
    trace = json.loads(capsys.readouterr().out)
    assert "error" not in trace and [tick["root"] for tick in trace["ticks"]] == ["SUCCESS"] * 2
