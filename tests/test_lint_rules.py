"""Each lint rule fires on a minimal bad tree and stays silent on the good variant."""

import textwrap

import pytest

from btverify.document import Location
from btverify.lint import lint
from btverify.loader import load
from btverify.spec.model import Environment, LeafModel, Outcome


def lint_xml(tmp_path, body, version=4, models="", root_attributes=None, spec=None):
    attributes = root_attributes if root_attributes is not None else f'BTCPP_format="{version}"'
    text = f"<root {attributes}>\n{textwrap.dedent(body)}\n{models}</root>\n"
    path = tmp_path / "tree.xml"
    path.write_text(text)
    return lint(load(path), spec)


def rules(findings, rule=None):
    return [f for f in findings if rule is None or f.rule == rule]


def environment(**fields):
    """A spec environment with nothing in it but `fields`."""
    empty = dict(path="s.toml", tree=None, main_tree=None, tick_period_ms=100, blackboard={},
                 blackboard_domains={}, sensors={}, world={}, leaves={}, assumptions={},
                 properties={})
    return Environment(**(empty | fields))


def single_tree(inner):
    return f'<BehaviorTree ID="Main">\n{inner}\n</BehaviorTree>'


# unknown-node / v3-node --------------------------------------------------------------

def test_unknown_custom_node_is_a_warning_once_per_id(tmp_path):
    findings = lint_xml(tmp_path, single_tree(
        "<Sequence><DoThing/><DoThing/><AlwaysSuccess/></Sequence>"))
    unknown = rules(findings, "unknown-node")
    assert len(unknown) == 1
    assert unknown[0].severity == "warning"
    assert "DoThing" in unknown[0].message and "1 more time" in unknown[0].message


def test_misspelt_builtin_is_an_error_with_a_suggestion(tmp_path):
    findings = lint_xml(tmp_path, single_tree("<Sequnce><AlwaysSuccess/></Sequnce>"))
    [finding] = rules(findings, "unknown-node")
    assert finding.severity == "error"
    assert finding.hint == "did you mean 'Sequence'?"
    assert finding.location.line == 3


def test_declared_nodes_are_known(tmp_path):
    models = ('<TreeNodesModel><Action ID="DoThing"/></TreeNodesModel>\n')
    findings = lint_xml(tmp_path, single_tree("<Sequence><DoThing/></Sequence>"),
                        models=models)
    assert rules(findings, "unknown-node") == []


def test_leaf_model_makes_an_id_known(tmp_path):
    leaf = LeafModel(node_id="DoThing", kind="sync_action", location=Location("s.toml", 1))
    findings = lint_xml(tmp_path, single_tree("<DoThing/>"),
                        spec=environment(leaves={"DoThing": leaf}))
    assert rules(findings, "unknown-node") == []


def test_v3_node_in_v4_file_names_its_replacement(tmp_path):
    findings = lint_xml(tmp_path, single_tree(
        "<SequenceStar><AlwaysSuccess/></SequenceStar>"))
    [finding] = rules(findings, "v3-node")
    assert finding.severity == "error"
    assert finding.hint == "use 'SequenceWithMemory'"


def test_v3_node_in_v3_file_is_fine(tmp_path):
    findings = lint_xml(tmp_path, single_tree(
        "<SequenceStar><AlwaysSuccess/></SequenceStar>"), version=3)
    assert rules(findings, "v3-node") == [] and rules(findings, "unknown-node") == []


def test_v4_builtin_in_v3_file_points_at_the_version(tmp_path):
    findings = lint_xml(tmp_path, single_tree('<Script code="x := 1"/>'), version=3)
    [finding] = rules(findings, "unknown-node")
    assert finding.severity == "error" and "BT.CPP 4 builtin" in finding.message


# child-count --------------------------------------------------------------------------

@pytest.mark.parametrize("inner, good", [
    ("<Inverter><AlwaysSuccess/><AlwaysFailure/></Inverter>", False),
    ("<Inverter><AlwaysSuccess/></Inverter>", True),
    ("<Sequence/>", False),
    ("<AlwaysSuccess><AlwaysFailure/></AlwaysSuccess>", False),
    ("<IfThenElse><AlwaysSuccess/></IfThenElse>", False),
    ("<IfThenElse><AlwaysSuccess/><AlwaysSuccess/><AlwaysFailure/></IfThenElse>", True),
    ('<Switch2 variable="{v}" case_1="a" case_2="b"><AlwaysSuccess/><AlwaysSuccess/>'
     "</Switch2>", False),
    ('<Switch2 variable="{v}" case_1="a" case_2="b"><AlwaysSuccess/><AlwaysSuccess/>'
     "<AlwaysSuccess/></Switch2>", True),
])
def test_child_count(tmp_path, inner, good):
    findings = rules(lint_xml(tmp_path, single_tree(inner)), "child-count")
    assert (findings == []) is good
    assert all(f.severity == "error" for f in findings)


def test_subtree_element_with_children(tmp_path):
    body = single_tree('<SubTree ID="Sub"><AlwaysSuccess/></SubTree>') + \
        '\n<BehaviorTree ID="Sub"><AlwaysSuccess/></BehaviorTree>'
    findings = lint_xml(tmp_path, body, root_attributes='BTCPP_format="4" '
                                                        'main_tree_to_execute="Main"')
    [finding] = rules(findings, "child-count")
    assert "no child elements" in finding.message


# ports --------------------------------------------------------------------------------

def test_unknown_port_on_builtin_is_an_error(tmp_path):
    findings = lint_xml(tmp_path, single_tree(
        '<Repeat num_cycles="2" times="3"><AlwaysSuccess/></Repeat>'))
    [finding] = rules(findings, "unknown-port")
    assert finding.severity == "error" and "'times'" in finding.message


def test_unknown_port_on_model_is_a_warning(tmp_path):
    models = ('<TreeNodesModel><Action ID="Go"><input_port name="goal"/></Action>'
              '</TreeNodesModel>\n')
    findings = lint_xml(tmp_path, single_tree('<Go goal="a" speed="3"/>'), models=models)
    [finding] = rules(findings, "unknown-port")
    assert finding.severity == "warning"


def test_v3_port_in_v4_file(tmp_path):
    findings = lint_xml(tmp_path, single_tree(
        '<Parallel success_threshold="1"><AlwaysSuccess/></Parallel>'))
    [finding] = rules(findings, "v3-port")
    assert finding.hint == "use 'success_count'"
    assert rules(findings, "unknown-port") == []


def test_missing_required_port(tmp_path):
    bad = rules(lint_xml(tmp_path, single_tree("<Repeat><AlwaysSuccess/></Repeat>")),
                "missing-port")
    assert [f.severity for f in bad] == ["error"] and "num_cycles" in bad[0].message
    good = lint_xml(tmp_path, single_tree('<Repeat num_cycles="{n}"><AlwaysSuccess/></Repeat>'))
    assert rules(good, "missing-port") == []


def test_optional_ports_are_not_required(tmp_path):
    findings = lint_xml(tmp_path, single_tree(
        "<Parallel><AlwaysSuccess/></Parallel>"))
    assert rules(findings, "missing-port") == []


@pytest.mark.parametrize("inner, problem", [
    ('<Repeat num_cycles="three"><AlwaysSuccess/></Repeat>', "not an integer"),
    ('<Repeat num_cycles="+2"><AlwaysSuccess/></Repeat>', "not an integer"),
    ('<Delay delay_msec="-5"><AlwaysSuccess/></Delay>', "out of range"),
    ('<RunOnce then_skip="yes"><AlwaysSuccess/></RunOnce>', "not a bool"),
    ('<Precondition if="true" else="DONE"><AlwaysSuccess/></Precondition>',
     "not a NodeStatus"),
])
def test_port_type_errors(tmp_path, inner, problem):
    [finding] = rules(lint_xml(tmp_path, single_tree(inner)), "port-type")
    assert problem in finding.message and finding.severity == "error"


@pytest.mark.parametrize("inner", [
    '<Repeat num_cycles="-1"><AlwaysSuccess/></Repeat>',
    '<Repeat num_cycles="{n}"><AlwaysSuccess/></Repeat>',
    '<Delay delay_msec="0x10"><AlwaysSuccess/></Delay>',
    '<RunOnce then_skip="False"><AlwaysSuccess/></RunOnce>',
    '<Precondition if="a &gt; 1" else="SKIPPED"><AlwaysSuccess/></Precondition>',
])
def test_port_type_accepts_what_btcpp_converts(tmp_path, inner):
    assert rules(lint_xml(tmp_path, single_tree(inner)), "port-type") == []


def test_v3_integers_read_a_leading_number(tmp_path):
    findings = lint_xml(tmp_path, single_tree(
        '<Repeat num_cycles="3 times"><AlwaysSuccess/></Repeat>'), version=3)
    assert rules(findings, "port-type") == []


# script-syntax ------------------------------------------------------------------------

def test_script_that_does_not_parse(tmp_path):
    findings = lint_xml(tmp_path, single_tree('<Script code="x := := 1"/>'))
    [finding] = rules(findings, "script-syntax")
    assert finding.severity == "error" and "code=" in finding.message
    good = lint_xml(tmp_path, single_tree('<Script code="x := 1"/>'))
    assert rules(good, "script-syntax") == []


def test_condition_attribute_that_does_not_parse(tmp_path):
    findings = lint_xml(tmp_path, single_tree('<AlwaysSuccess _skipIf="a &lt;"/>'))
    assert [f.rule for f in rules(findings, "script-syntax")] == ["script-syntax"]


# trees --------------------------------------------------------------------------------

TWO_TREES = '<BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>\n' \
            '<BehaviorTree ID="B"><AlwaysSuccess/></BehaviorTree>'


def test_ambiguous_main_tree(tmp_path):
    findings = lint_xml(tmp_path, TWO_TREES)
    [finding] = rules(findings, "main-tree")
    assert finding.severity == "warning"
    named = lint_xml(tmp_path, TWO_TREES,
                     root_attributes='BTCPP_format="4" main_tree_to_execute="A"')
    assert rules(named, "main-tree") == []


def test_unknown_subtree_and_typo(tmp_path):
    body = single_tree('<Sequence><SubTree ID="Elsewhere"/><SubTree ID="Helpr"/></Sequence>') + \
        '\n<BehaviorTree ID="Helper"><AlwaysSuccess/></BehaviorTree>'
    findings = rules(lint_xml(tmp_path, body, root_attributes='BTCPP_format="4" '
                                                             'main_tree_to_execute="Main"'),
                     "unknown-subtree")
    assert [f.severity for f in findings] == ["warning", "error"]
    assert findings[1].hint == "did you mean 'Helper'?"


def test_recursive_subtree(tmp_path):
    body = '<BehaviorTree ID="A"><SubTree ID="B"/></BehaviorTree>\n' \
           '<BehaviorTree ID="B"><Sequence><SubTree ID="A"/></Sequence></BehaviorTree>'
    findings = lint_xml(tmp_path, body,
                        root_attributes='BTCPP_format="4" main_tree_to_execute="A"')
    [finding] = rules(findings, "recursive-subtree")
    assert finding.location.line == 3


def test_duplicate_tree_ids_are_reported(tmp_path):
    body = '<BehaviorTree ID="A"><AlwaysSuccess/></BehaviorTree>\n' \
           '<BehaviorTree ID="A"><AlwaysFailure/></BehaviorTree>'
    findings = lint_xml(tmp_path, body,
                        root_attributes='BTCPP_format="4" main_tree_to_execute="A"')
    [finding] = rules(findings, "tree-redefined")
    assert finding.location.line == 3


def test_loader_notes_become_findings(tmp_path):
    findings = lint_xml(tmp_path, single_tree("<AlwaysSuccess/>"), root_attributes="")
    assert [f.severity for f in rules(findings, "format-inferred")] == ["note"]


# unreachable-child --------------------------------------------------------------------

@pytest.mark.parametrize("inner, unreachable_line", [
    ("<Fallback>\n<AlwaysSuccess/>\n<AlwaysFailure/>\n</Fallback>", 5),
    ("<Sequence>\n<AlwaysFailure/>\n<AlwaysSuccess/>\n</Sequence>", 5),
    ("<Sequence>\n<Inverter><AlwaysSuccess/></Inverter>\n<Work/>\n</Sequence>", 5),
    ('<ReactiveFallback>\n<ForceSuccess><ScriptCondition code="a"/></ForceSuccess>\n<Work/>\n'
     "</ReactiveFallback>", 5),
    ("<IfThenElse>\n<AlwaysFailure/>\n<Work/>\n<Work/>\n</IfThenElse>", 5),
])
def test_unreachable_child(tmp_path, inner, unreachable_line):
    [finding] = rules(lint_xml(tmp_path, single_tree(inner)), "unreachable-child")
    assert finding.location.line == unreachable_line
    assert finding.severity == "warning"


@pytest.mark.parametrize("inner", [
    "<Fallback>\n<AlwaysFailure/>\n<AlwaysSuccess/>\n</Fallback>",
    "<Sequence>\n<Work/>\n<AlwaysSuccess/>\n</Sequence>",
    '<Fallback>\n<AlwaysSuccess _skipIf="s"/>\n<Work/>\n</Fallback>',
    "<Fallback>\n<ForceSuccess><Work/></ForceSuccess>\n<Work/>\n</Fallback>",
])
def test_reachable_children(tmp_path, inner):
    assert rules(lint_xml(tmp_path, single_tree(inner)), "unreachable-child") == []


def test_unreachable_through_a_subtree(tmp_path):
    body = single_tree("<Fallback>\n<SubTree ID=\"Ok\"/>\n<Work/>\n</Fallback>") + \
        '\n<BehaviorTree ID="Ok"><ForceSuccess><AlwaysFailure/></ForceSuccess></BehaviorTree>'
    findings = lint_xml(tmp_path, body, root_attributes='BTCPP_format="4" '
                                                        'main_tree_to_execute="Main"')
    [finding] = rules(findings, "unreachable-child")
    assert finding.location.line == 5


def test_leaf_model_outcomes_decide_reachability(tmp_path):
    leaf = LeafModel(node_id="Check", kind="condition", location=Location("s.toml", 1),
                     outcomes=(Outcome("SUCCESS"),))
    findings = lint_xml(tmp_path, single_tree("<Fallback>\n<Check/>\n<Work/>\n</Fallback>"),
                        spec=environment(leaves={"Check": leaf}))
    assert len(rules(findings, "unreachable-child")) == 1


# unwritten-key ------------------------------------------------------------------------

def test_key_read_but_never_written(tmp_path):
    findings = lint_xml(tmp_path, single_tree('<ScriptCondition code="ready == true"/>'))
    [finding] = rules(findings, "unwritten-key")
    assert finding.severity == "warning" and "'ready'" in finding.message


@pytest.mark.parametrize("inner", [
    '<Sequence><Script code="ready := true"/><ScriptCondition code="ready"/></Sequence>',
    '<Sequence><SetBlackboard output_key="n" value="3"/>'
    '<Repeat num_cycles="{n}"><AlwaysSuccess/></Repeat></Sequence>',
    '<Sequence><Producer out="{n}"/><Repeat num_cycles="{n}"><AlwaysSuccess/></Repeat>'
    "</Sequence>",
    '<AlwaysSuccess _skipIf="done" _onSuccess="done := true"/>',
])
def test_keys_written_somewhere(tmp_path, inner):
    assert rules(lint_xml(tmp_path, single_tree(inner)), "unwritten-key") == []


def test_key_written_by_a_literal_remapping(tmp_path):
    body = single_tree('<SubTree ID="Sub" goal="kitchen"/>') + \
        '\n<BehaviorTree ID="Sub"><ScriptCondition code="goal == \'kitchen\'"/></BehaviorTree>'
    attributes = 'BTCPP_format="4" main_tree_to_execute="Main"'
    assert rules(lint_xml(tmp_path, body, root_attributes=attributes), "unwritten-key") == []


def test_key_read_through_remapping_names_the_parent_key(tmp_path):
    body = single_tree('<SubTree ID="Sub" goal="{target}"/>') + \
        '\n<BehaviorTree ID="Sub"><ScriptCondition code="goal == 1"/></BehaviorTree>'
    attributes = 'BTCPP_format="4" main_tree_to_execute="Main"'
    [finding] = rules(lint_xml(tmp_path, body, root_attributes=attributes), "unwritten-key")
    assert "'target'" in finding.message and "'goal'" in finding.message


def test_isolated_subtree_does_not_see_parent_keys(tmp_path):
    body = single_tree('<Sequence><Script code="x := 1"/><SubTree ID="Sub"/></Sequence>') + \
        '\n<BehaviorTree ID="Sub"><ScriptCondition code="x == 1"/></BehaviorTree>'
    attributes = 'BTCPP_format="4" main_tree_to_execute="Main"'
    findings = rules(lint_xml(tmp_path, body, root_attributes=attributes), "unwritten-key")
    assert len(findings) == 1
    autoremapped = body.replace('<SubTree ID="Sub"/>', '<SubTree ID="Sub" _autoremap="true"/>')
    assert rules(lint_xml(tmp_path, autoremapped, root_attributes=attributes),
                 "unwritten-key") == []


def test_spec_initial_blackboard_counts_as_written(tmp_path):
    findings = lint_xml(tmp_path, single_tree('<ScriptCondition code="ready"/>'),
                        spec=environment(blackboard={"ready": True}))
    assert rules(findings, "unwritten-key") == []


# a clean tree --------------------------------------------------------------------------

def test_clean_tree_has_no_findings(tmp_path):
    body = single_tree(
        '<Sequence>\n<Script code="n := 2"/>\n'
        '<Repeat num_cycles="{n}"><AlwaysSuccess/></Repeat>\n</Sequence>')
    assert lint_xml(tmp_path, body) == ()


def test_deep_trees_do_not_recurse(tmp_path):
    depth = 899  # odd: the inverted AlwaysFailure always succeeds
    inner = "<Inverter>" * depth + "<AlwaysFailure/>" + "</Inverter>" * depth
    body = single_tree(f"<Fallback>{inner}<Work/></Fallback>")
    findings = lint_xml(tmp_path, body)
    [finding] = rules(findings, "unreachable-child")
    assert "can only return SUCCESS" in finding.message
