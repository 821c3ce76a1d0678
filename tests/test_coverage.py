"""Coverage (`btverify check --coverage`, `btverify.coverage`): what no run the spec
allows ever does, as findings at the file:line of the node or entry."""

from __future__ import annotations

import json
import pathlib

from btverify.check import Options, verify
from btverify.cli import main

ROOT = pathlib.Path(__file__).resolve().parent.parent
LOOK_SPEC = str(ROOT / "properties" / "look_for_user.toml")

DEAD_BRANCH = """<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Fallback name="Top">
      <AlwaysSuccess name="Done"/>
      <Sequence name="Dead">
        <SetBlackboard value="2" output_key="x"/>
      </Sequence>
    </Fallback>
  </BehaviorTree>
</root>
"""
DEAD_SPEC = 'tick_period_ms = 100\n[blackboard]\nx = { type = "int", range = [0, 3], initial = 1 }\n'


def findings(tree: str, spec: str, rule: str) -> list:
    report = verify(tree, spec, Options(properties=("stops_for_face",), coverage=True)
                    if spec == LOOK_SPEC else Options(coverage=True))
    assert report.coverage.undecided == ()
    return [f for f in report.coverage.findings if f.rule == rule]


def test_the_paper_parallels_never_tick_their_face_branches_again():
    again = findings(str(ROOT / "trees/paper/look_for_user.xml"), LOOK_SPEC,
                     "never-ticked-again")
    search = [f for f in again if "Parallel SearchForFace" in f.message]
    assert [(pathlib.Path(f.location.file).name, f.location.line) for f in search] == \
        [("look_for_user.xml", 36)]
    assert "WatchForFace" in search[0].message
    identify = [f for f in again if "Parallel IdentifyUser" in f.message]
    assert (pathlib.Path(identify[0].location.file).name, identify[0].location.line) == \
        ("look_for_user.xml", 78)
    assert "RecogniseFace" in identify[0].message


def test_the_corrected_parallel_ticks_every_branch_again():
    assert findings(str(ROOT / "trees/look_for_user.xml"), LOOK_SPEC,
                    "never-ticked-again") == []


def test_a_dead_branch_and_the_entry_only_it_writes(tmp_path):
    tree, spec = tmp_path / "dead.xml", tmp_path / "dead.toml"
    tree.write_text(DEAD_BRANCH)
    spec.write_text(DEAD_SPEC)
    never = findings(str(tree), str(spec), "never-ticked")
    assert [(f.location.line, f.severity) for f in never] == [(5, "warning")]
    assert "Dead" in never[0].message
    written = findings(str(tree), str(spec), "never-written")
    assert len(written) == 1 and "entry x" in written[0].message
    returns = findings(str(tree), str(spec), "never-returns")
    assert [(f.location.line, f.message.split()[-1]) for f in returns] == [(3, "FAILURE")]


def test_coverage_is_in_the_json_report(tmp_path, capsys):
    tree, spec = tmp_path / "dead.xml", tmp_path / "dead.toml"
    tree.write_text(DEAD_BRANCH)
    spec.write_text(DEAD_SPEC)
    assert main(["check", str(tree), "--spec", str(spec), "--coverage",
                 "--format", "json"]) == 0
    (report,) = json.loads(capsys.readouterr().out)["trees"]
    rules = {(f["rule"], f["line"]) for f in report["coverage"]["findings"]}
    assert ("never-ticked", 5) in rules
    assert main(["check", str(tree), "--spec", str(spec), "--format", "json"]) == 0
    assert json.loads(capsys.readouterr().out)["trees"][0]["coverage"] is None
