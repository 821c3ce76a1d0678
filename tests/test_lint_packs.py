"""Lint that knows the node packs and the spec: ports Nav2 fills are not missing, the
spec's node semantics declare nodes, what check refuses or over-approximates is said,
rules can be suppressed, and `--fail-on` sets the exit code."""

import json
import os

import pytest

from btverify.cli import main
from btverify.lint import lint
from btverify.loader import load
from btverify.project import TreeSources
from btverify.spec.load import load as load_spec

ROOT = os.path.join(os.path.dirname(__file__), "..")
CORPUS = os.path.join(os.path.dirname(__file__), "corpus")
NAV2_TREES = {
    os.path.join(ROOT, "trees", "nav2", "navigate_to_pose_w_replanning_and_recovery.xml"):
        os.path.join(CORPUS, "ros-navigation__navigation2@HEAD", "nav2_behavior_tree",
                     "nav2_tree_nodes.xml"),
    os.path.join(ROOT, "trees", "nav2",
                 "navigate_to_pose_w_replanning_and_recovery_humble.xml"):
        os.path.join(CORPUS, "ros-navigation__navigation2@humble", "nav2_behavior_tree",
                     "nav2_tree_nodes.xml"),
}

OWN_PALETTE = """<root BTCPP_format="4">
  <BehaviorTree ID="Main"><Sequence><Spin/><Lift/></Sequence></BehaviorTree>
  <TreeNodesModel>
    <Action ID="Spin"><input_port name="spin_dist"/><input_port name="server_name"/></Action>
    <Action ID="Lift"><input_port name="server_name"/></Action>
  </TreeNodesModel>
</root>
"""
WARNS = """<root BTCPP_format="4">
  <BehaviorTree ID="Main"><Sequence><Mystery/><AlwaysSuccess/></Sequence></BehaviorTree>
</root>
"""
CUSTOM = """<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence>
      <TryHarder attempts="2"><Plan/><Clear/></TryHarder>
      <Decorator ID="Guard"><Plan/></Decorator>
    </Sequence>
  </BehaviorTree>
</root>
"""
CUSTOM_SPEC = """
[nodes.TryHarder]
behaves_as = "RecoveryNode"
ports = { attempts = "number_of_retries" }

[nodes.Guard]
behaves_as = "ForceSuccess"

[leaves.Plan]
kind = "sync_action"

[leaves.Clear]
kind = "sync_action"
"""


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return str(path)


def rules_of(findings):
    return [f.rule for f in findings]


@pytest.mark.parametrize("tree", sorted(NAV2_TREES))
def test_nav2_reference_tree_with_its_palette_has_no_missing_port(tree):
    document = load(tree, sources=TreeSources(models=(NAV2_TREES[tree],)))
    findings = lint(document)
    assert "FollowPath" in document.models
    assert "missing-port" not in rules_of(findings)
    assert "unwritten-key" not in rules_of(findings)


def test_ports_nav2_fills_are_known_only_for_nav2_nodes(tmp_path):
    findings = lint(load(write(tmp_path / "t.xml", OWN_PALETTE)))
    missing = sorted(f.message for f in findings if f.rule == "missing-port")
    assert missing == ["'Lift' needs input port 'server_name'",
                       "'Spin' needs input port 'spin_dist'"]


def test_spec_nodes_are_declared_by_their_target(tmp_path):
    tree = write(tmp_path / "t.xml", CUSTOM)
    env = load_spec(write(tmp_path / "s.toml", CUSTOM_SPEC))
    findings = lint(load(tree), env)
    assert [f for f in findings if f.severity != "note"] == []
    assert "havoc-node" not in rules_of(findings)


def test_spec_node_with_an_unmapped_port_is_an_unknown_port(tmp_path):
    tree = write(tmp_path / "t.xml", CUSTOM.replace('attempts="2"', 'tries="2"'))
    env = load_spec(write(tmp_path / "s.toml", CUSTOM_SPEC))
    findings = lint(load(tree), env)
    unknown = [f for f in findings if f.rule == "unknown-port"]
    assert len(unknown) == 1 and unknown[0].severity == "error"
    assert "attempts" in unknown[0].message


def test_lint_says_what_check_refuses(tmp_path):
    tree = write(tmp_path / "t.xml", CUSTOM)
    env = load_spec(write(tmp_path / "s.toml", CUSTOM_SPEC.replace(
        'behaves_as = "ForceSuccess"', 'behaves_as = "Sequence"')))
    refused = [f for f in lint(load(tree), env) if f.rule == "check-refuses"]
    assert len(refused) == 1 and "decorator" in refused[0].message
    assert refused[0].location.file.endswith("s.toml")
    childless = write(tmp_path / "c.xml", """<root BTCPP_format="4">
  <BehaviorTree ID="Main"><Control ID="Shuffle"/></BehaviorTree>
</root>""")
    assert "check-refuses" in rules_of(lint(load(childless)))


def test_declared_havoc_is_noted_as_the_specs_choice(tmp_path):
    tree = write(tmp_path / "t.xml", CUSTOM)
    env = load_spec(write(tmp_path / "s.toml", CUSTOM_SPEC.replace(
        'behaves_as = "ForceSuccess"', "havoc = true")))
    notes = [f for f in lint(load(tree), env) if f.rule == "havoc-node"]
    assert len(notes) == 1 and "as the spec says" in notes[0].message


def test_comment_suppresses_rules_in_its_file(tmp_path, capsys):
    tree = write(tmp_path / "t.xml", WARNS.replace(
        "<root BTCPP_format=\"4\">",
        "<root BTCPP_format=\"4\">\n<!-- btverify-lint: ignore unknown-node, no-such-rule -->"))
    assert main(["lint", tree, "--format", "json"]) == 0
    findings = json.loads(capsys.readouterr().out)["findings"]
    assert [f["rule"] for f in findings] == ["lint-ignore"]
    assert "no-such-rule" in findings[0]["message"] and findings[0]["line"] == 2


def test_ignore_option_and_pyproject_suppress_everywhere(tmp_path, capsys):
    tree = write(tmp_path / "trees" / "t.xml", WARNS)
    assert main(["lint", tree, "--fail-on", "warning", "--ignore", "unknown-node"]) == 0
    write(tmp_path / "pyproject.toml", '[tool.btverify]\nlint = { ignore = ["unknown-node"] }\n')
    assert main(["lint", tree, "--fail-on", "warning"]) == 0
    assert "[unknown-node]" not in capsys.readouterr().out


def test_unknown_rule_to_ignore_is_bad_input(tmp_path, capsys):
    tree = write(tmp_path / "t.xml", WARNS)
    assert main(["lint", tree, "--ignore", "unknown-nodes"]) == 2
    assert "unknown-nodes" in capsys.readouterr().err


def test_fail_on_warning_fails_on_a_warning_only(tmp_path, capsys):
    tree = write(tmp_path / "t.xml", WARNS)
    assert main(["lint", tree]) == 0
    assert main(["lint", tree, "--fail-on", "warning"]) == 1
    assert main(["lint", tree, "--fail-on", "error"]) == 0


def test_nav2_default_trees_with_the_palette_miss_only_what_nav2_logs_as_missing():
    folder = os.path.join(CORPUS, "ros-navigation__navigation2@HEAD", "nav2_bt_navigator",
                          "behavior_trees")
    palette = NAV2_TREES[sorted(NAV2_TREES)[0]]
    missing = set()
    for name in sorted(os.listdir(folder)):
        document = load(os.path.join(folder, name), sources=TreeSources(models=(palette,)))
        missing |= {f.message for f in lint(document) if f.rule == "missing-port"}
    # remove_passed_goals_action.cpp: RCLCPP_ERROR_ONCE "Missing [input_waypoint_statuses]"
    assert missing == {"'RemovePassedGoals' needs input port 'input_waypoint_statuses'"}
