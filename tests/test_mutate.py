"""Mutation testing (`btverify mutate`, `btverify.mutate`): the operators, the scores,
survivors as findings, equivalent mutants apart, local and Dask runs."""

from __future__ import annotations

import json
import pathlib

from lxml import etree

from benchmarks.family import spec_toml, tree_xml
from btverify.cli import main
from btverify.mutate import campaign
from btverify.mutate.operators import mutants

ROOT = pathlib.Path(__file__).resolve().parent.parent

PROPERTIES = {
    "stops_for_face": "G ((Y world.navigating) && sensor.face -> !world.navigating)",
    "undocks_first": "G (started(goto_1) -> !world.docked)",
}


def family(tmp_path, properties=PROPERTIES) -> tuple[str, str]:
    tmp_path.mkdir(parents=True, exist_ok=True)
    tree, spec = tmp_path / "patrol.xml", tmp_path / "patrol.toml"
    tree.write_text(tree_xml(2, 0))
    spec.write_text(spec_toml(0) + "".join(
        f"\n[property.{name}]\nformula = {formula!r}\n" for name, formula in properties.items()))
    return str(tree), str(spec)


def by_description(found) -> dict:
    return {m.description: m for m in found}


# --------------------------------------------------------------------------- operators

OPERATOR_TREE = """<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="Top">
      <Script name="Init" code="n := 3; ok := n &gt; 2"/>
      <Parallel name="Both" success_count="1" failure_count="2">
        <RetryUntilSuccessful name="Again" num_attempts="3">
          <ScriptCondition name="Check" code="ok == true" _skipIf="n == 0"/>
        </RetryUntilSuccessful>
        <Delay name="Wait" delay_msec="400"><AlwaysSuccess name="Go"/></Delay>
      </Parallel>
      <SubTree ID="Sub" value="{n}"/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Sub">
    <ScriptCondition name="Positive" code="value &gt; 0"/>
  </BehaviorTree>
</root>
"""


def test_each_operator_makes_its_one_change(tmp_path):
    tree = tmp_path / "ops.xml"
    tree.write_text(OPERATOR_TREE)
    found = by_description(mutants(str(tree)))
    expected = {
        'Sequence "Top" -> Fallback': ("swap-control", '<Fallback name="Top">'),
        'Sequence "Top" -> ReactiveSequence': ("swap-control", '<ReactiveSequence name="Top">'),
        'Parallel "Both": success_count 1 -> 2': ("parallel-threshold", 'success_count="2"'),
        'Parallel "Both": failure_count 2 -> 1': ("parallel-threshold", 'failure_count="1"'),
        'RetryUntilSuccessful "Again": num_attempts 3 -> 4': ("retry-count", 'num_attempts="4"'),
        'Delay "Wait": delay_msec 400 -> 200': ("duration", 'delay_msec="200"'),
        'Delay "Wait" removed (its child kept)': ("drop-decorator", None),
        'ScriptCondition "Check" wrapped in an Inverter': ("negate-condition", "<Inverter>"),
        'ScriptCondition "Check": _skipIf negated': ("guard", '_skipIf="!(n == 0)"'),
        'ScriptCondition "Check": _skipIf removed': ("guard", None),
        "SubTree: port value='{n}' removed": ("subtree-remap", None),
        'Script "Init": code operator > -> >=': ("script", 'code="n := 3; ok := n &gt;= 2"'),
        'Script "Init": code constant 3 -> 4': ("script", 'code="n := 4; ok := n &gt; 2"'),
        'ScriptCondition "Check": code constant true -> false': ("script", 'ok == false'),
        'Sequence "Top": child 2 (Parallel "Both") removed': ("drop-child", None),
    }
    for description, (operator, text) in expected.items():
        mutant = found[description]
        assert mutant.operator == operator
        assert mutant.location.file == str(tree)
        changed = [line[1:] for line in mutant.diff.splitlines()
                   if line.startswith("+") and not line.startswith("+++")]
        if text is not None:
            assert any(text in line for line in changed), (description, mutant.diff)
        etree.fromstring(mutant.text.encode())
    swap = found['Parallel "Both": children 1 (RetryUntilSuccessful "Again") and 2 '
                 '(Delay "Wait") swapped']
    order = [e.get("name") for e in etree.fromstring(swap.text.encode()).iter("Delay",
                                                                             "RetryUntilSuccessful")]
    assert order == ["Wait", "Again"]
    assert all('Sub"' not in m.description or m.operator != "swap-control" for m in found.values())


def test_reordering_children_only_moves_lines():
    tree = ROOT / "trees" / "look_for_user.xml"
    reordered = mutants(str(tree), operators=("reorder-children",))
    assert reordered
    for mutant in reordered:
        removed = sorted(line[1:] for line in mutant.diff.splitlines()
                         if line.startswith("-") and not line.startswith("---"))
        added = sorted(line[1:] for line in mutant.diff.splitlines()
                       if line.startswith("+") and not line.startswith("+++"))
        assert removed == added, mutant.description


def test_mutants_of_an_included_file_point_at_that_file():
    found = mutants(str(ROOT / "trees" / "look_for_user.xml"))
    shared = [m for m in found if m.location.file.endswith("shapes_common.xml")]
    assert shared and all(m.file.endswith("shapes_common.xml") for m in shared)


# --------------------------------------------------------------------------- scores

def test_a_suite_missing_a_property_lets_its_mutants_survive(tmp_path):
    tree, spec = family(tmp_path)
    (full,) = campaign([tree], spec, workers=1)
    only_undock = {o.mutant for o in full.outcomes if o.killed_by == ("undocks_first",)}
    assert only_undock
    assert full.score("undocks_first")[0] >= len(only_undock)
    reduced = {"stops_for_face": PROPERTIES["stops_for_face"]}
    (weaker,) = campaign([tree], family(tmp_path / "weaker", reduced)[1], workers=1)
    status = {o.mutant: o.status for o in weaker.outcomes}
    assert {status[m] for m in only_undock} == {"survived"}
    killed, scored = weaker.suite_score()
    assert killed < full.suite_score()[0] and scored >= full.suite_score()[1]


def test_a_property_sees_a_node_the_mutant_removed_as_never_ticked(tmp_path):
    tree, spec = family(tmp_path, {
        "moves_on": "G (returned(undock, SUCCESS) -> started(goto_1))",
        "undocks_first": PROPERTIES["undocks_first"]})
    (result,) = campaign([tree], spec, operators=("drop-child",), workers=1,
                         equivalence=False)
    outcome = {m.description: o for m, o in zip(result.mutants, result.outcomes)}[
        'Sequence "route": child 2 (GoTo "goto_1") removed']
    assert (outcome.status, outcome.killed_by) == ("killed", ("moves_on",))
    assert "invalid" not in {o.status for o in result.outcomes}


THROWING_TREE = """<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence name="Top">
      <Script name="Init" code="ready := true"/>
      <ScriptCondition name="Ready" code="ready == true"/>
    </Sequence>
  </BehaviorTree>
</root>
"""


def test_a_mutant_that_makes_the_tree_throw_is_killed_by_the_builtin_check(tmp_path, capsys):
    tree, spec = tmp_path / "throws.xml", tmp_path / "throws.toml"
    tree.write_text(THROWING_TREE)
    spec.write_text('tick_period_ms = 100\n[blackboard]\nready = { type = "bool" }\n'
                    '[property.ready_ends]\n'
                    'formula = "G F !running(Top)"\n')
    (result,) = campaign([str(tree)], str(spec), operators=("drop-child",), workers=1,
                         equivalence=False)
    outcome = {m.description: o for m, o in zip(result.mutants, result.outcomes)}[
        'Sequence "Top": child 1 (Script "Init") removed']
    assert (outcome.status, outcome.killed_by) == ("killed", ("never_throws",))
    assert result.score("never_throws")[0] == 1 and result.score("ready_ends")[0] == 0
    main(["mutate", str(tree), "--spec", str(spec), "--workers", "1",
          "--operator", "drop-child", "--no-equivalence"])
    assert "never_throws (built-in)" in capsys.readouterr().out


EQUIVALENCE_TREE = """<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence name="Top">
      <GoTo name="go"/>
      <FaceSeen name="face"/>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel><Action ID="GoTo"/><Condition ID="FaceSeen"/></TreeNodesModel>
</root>
"""


def test_a_mutant_without_observable_difference_is_set_apart(tmp_path):
    tree, spec = tmp_path / "eq.xml", tmp_path / "eq.toml"
    tree.write_text(EQUIVALENCE_TREE)
    spec.write_text(spec_toml(0) + '\n[property.trivial]\nformula = "G (world.docked || !world.docked)"\n')
    (result,) = campaign([str(tree)], str(spec), operators=("swap-control",), workers=1)
    status = {m.description: o.status for m, o in zip(result.mutants, result.outcomes)}
    assert status['Sequence "Top" -> ReactiveSequence'] == "equivalent"
    assert status['Sequence "Top" -> Fallback'] == "survived"


def test_a_mutant_that_changes_only_what_a_control_returns_is_not_equivalent(tmp_path):
    tree, spec = tmp_path / "ctl.xml", tmp_path / "ctl.toml"
    tree.write_text('<root BTCPP_format="4"><BehaviorTree ID="Main">'
                    '<ForceSuccess name="Top"><FaceSeen name="face"/></ForceSuccess>'
                    '</BehaviorTree><TreeNodesModel><Condition ID="FaceSeen"/>'
                    '</TreeNodesModel></root>')
    spec.write_text(spec_toml(0) + '\n[property.calm]\nformula = "G !halted(face)"\n')
    (result,) = campaign([str(tree)], str(spec), operators=("drop-decorator",), workers=1)
    assert [(m.description, o.status) for m, o in zip(result.mutants, result.outcomes)] == \
        [('ForceSuccess "Top" removed (its child kept)', "survived")]


def test_the_command_reports_survivors_as_findings(tmp_path, capsys):
    tree, spec = family(tmp_path, {"stops_for_face": PROPERTIES["stops_for_face"]})
    args = ["mutate", tree, "--spec", spec, "--workers", "1", "--operator", "reorder-children"]
    assert main(args) == 1
    text = capsys.readouterr().out
    assert "surviving mutants" in text and "[mutant-survives]" in text
    assert main(args + ["--format", "json"]) == 1
    (report,) = json.loads(capsys.readouterr().out)["trees"]
    survivors = [m for m in report["mutants"] if m["status"] == "survived"]
    assert survivors and all(m["diff"].startswith("--- a/") for m in survivors)
    assert main(args + ["--format", "sarif"]) == 1
    results = json.loads(capsys.readouterr().out)["runs"][0]["results"]
    assert {(r["ruleId"], r["locations"][0]["physicalLocation"]["region"]["startLine"])
            for r in results} == {("mutant-survives", m["line"]) for m in survivors}


def test_a_mutant_stopped_by_its_time_limit_is_unknown_and_the_campaign_goes_on(tmp_path):
    tree, spec = family(tmp_path)
    (result,) = campaign([tree], spec, operators=("drop-child",), workers=1,
                         timeout_s=1e-6)
    assert result.outcomes and {o.status for o in result.outcomes} == {"unknown"}
    assert all("time limit" in o.message for o in result.outcomes)


def test_the_report_never_replaces_a_file_it_did_not_write(tmp_path, capsys):
    tree, spec = family(tmp_path, {"stops_for_face": PROPERTIES["stops_for_face"]})
    args = ["mutate", tree, "--spec", spec, "--workers", "1", "--operator", "retry-count"]
    notes, link = tmp_path / "notes.txt", tmp_path / "report.txt"
    notes.write_text("mine")
    link.symlink_to(notes)
    for target in (notes, link):
        assert main(args + ["--output", str(target)]) == 2
        assert "not" in capsys.readouterr().err
    assert notes.read_text() == "mine"
    report = tmp_path / "mutate.txt"
    assert main(args + ["--output", str(report)]) == 0
    assert main(args + ["--output", str(report), "--format", "json"]) == 0
    assert json.loads(report.read_text())["format"] == "btverify-mutate"
    to_report = tmp_path / "to_report.txt"
    to_report.symlink_to(report)
    assert main(args + ["--output", str(to_report)]) == 2
    assert "symbolic link" in capsys.readouterr().err


def test_local_processes_give_the_same_outcomes_as_one_process(tmp_path):
    tree, spec = family(tmp_path)
    (serial,) = campaign([tree], spec, operators=("drop-child",), workers=1)
    (parallel,) = campaign([tree], spec, operators=("drop-child",), workers=2)
    assert serial.outcomes and [(o.mutant, o.status, o.killed_by) for o in serial.outcomes] == \
        [(o.mutant, o.status, o.killed_by) for o in parallel.outcomes]


def repository_trees() -> dict[str, str | None]:
    """Every tree of the repository that btverify checks, with its spec: the SHAPES
    trees (their specs found by name) and Nav2's trees (the spec that names each), not
    the hand-written mutants of trees/mutants/."""
    import tomllib

    trees: dict[str, str | None] = {
        str(p): None for p in [*ROOT.glob("trees/*.xml"), *ROOT.glob("trees/paper/*.xml")]}
    for spec in sorted(ROOT.glob("properties/nav2/*.toml")):
        named = tomllib.loads(spec.read_text("utf-8")).get("tree")
        tree = (spec.parent / named).resolve() if named else None
        if tree is not None and tree.is_file():
            trees[str(tree)] = str(spec)
    return dict(sorted(trees.items()))


def test_a_campaign_over_every_tree_of_the_repository_on_a_dask_cluster():
    """One mutant per tree, each check bounded by 30 s (two Nav2 mutants take minutes:
    UNKNOWN); the mutants decided both on Dask and in one process agree."""
    import distributed

    trees = repository_trees()
    nav2 = set(ROOT.glob("trees/nav2/*.xml"))
    assert {pathlib.Path(t) for t in trees} >= nav2 and len(trees) == 4 + len(nav2)
    specs = {t: s for t, s in trees.items() if s}
    options = dict(operators=("swap-control",), limit=1, equivalence=False, specs=specs,
                   timeout_s=30)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        on_dask = campaign(list(trees), scheduler=cluster.scheduler_address, **options)
    local = campaign(list(trees), workers=1, **options)
    assert [c.tree for c in on_dask] == list(trees)
    assert all(len(c.outcomes) == 1 for c in on_dask + local)
    pairs = [(d.outcomes[0], o.outcomes[0]) for d, o in zip(on_dask, local)]
    assert {d.status for d, _ in pairs} <= {"killed", "survived", "unknown"}
    decided = [(d, o) for d, o in pairs if "unknown" not in (d.status, o.status)]
    assert len(decided) >= len(pairs) // 2
    assert [(d.mutant, d.status, d.killed_by) for d, _ in decided] == \
        [(o.mutant, o.status, o.killed_by) for _, o in decided]
