"""A team's own control nodes and decorators given semantics by the spec
(`[nodes.ID] behaves_as`, or `havoc = true`): validated when the spec is loaded and when
it meets the tree, and checked exactly as the node it behaves as."""

import pytest

from btverify.check import Options, verify
from btverify.errors import InputError
from btverify.spec.load import load as load_spec

LEAVES = """
[sensors.blocked]
type = "bool"

[sensors.charged]
type = "bool"

[leaves.Navigate]
kind = "async_action"
running = [0, 2]
outcomes = { SUCCESS = "!sensor.blocked", FAILURE = "sensor.blocked" }

[leaves.Clear]
kind = "sync_action"
outcomes = ["SUCCESS", "FAILURE"]

[leaves.IsCharged]
kind = "condition"
outcomes = { SUCCESS = "sensor.charged", FAILURE = "!sensor.charged" }

[leaves.Dock]
kind = "async_action"
running = [1, 2]
outcomes = ["SUCCESS"]
"""

PROPERTIES = """
[property.no_dock_while_charged]
formula = "G (started(Dock) -> !sensor.charged)"

[property.dock_never_runs]
formula = "G !running(Dock)"

[property.clear_only_after_failure]
formula = "G (ticked(Clear) -> returned(Navigate, FAILURE))"

[property.navigate_never_halted]
formula = "G !halted(Navigate)"

[property.root_never_fails]
formula = "G !returned(root, FAILURE)"
"""

TREE = """<root BTCPP_format="{version}" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="root">
      <{fallback} name="charge">
        <IsCharged/>
        <Dock name="Dock"/>
      </{fallback}>
      <{recovery} name="recovery" {retries}="2">
        <Navigate name="Navigate"/>
        <Clear name="Clear"/>
      </{recovery}>
    </Sequence>
  </BehaviorTree>
  {models}
</root>
"""

CUSTOM_MODELS = """<TreeNodesModel>
    <Control ID="ChargeFirst"/>
    <Control ID="TryHarder"><input_port name="attempts"/></Control>
  </TreeNodesModel>"""

CUSTOM_NODES = """
[nodes.ChargeFirst]
behaves_as = "ReactiveFallback"
kind = "control"

[nodes.TryHarder]
behaves_as = "RecoveryNode"
ports = { attempts = "number_of_retries" }
"""


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def verdicts(tree, spec):
    report = verify(tree, spec, Options(builtin_checks=False))
    return {r.name: r.verdict.value for r in report.results}


@pytest.mark.parametrize("version", [4, 3])
def test_custom_nodes_give_the_verdicts_of_the_nodes_they_behave_as(tmp_path, version):
    real = write(tmp_path, "real.xml", TREE.format(
        version=version, fallback="ReactiveFallback", recovery="RecoveryNode",
        retries="number_of_retries", models=""))
    custom = write(tmp_path, "custom.xml", TREE.format(
        version=version, fallback="ChargeFirst", recovery="TryHarder", retries="attempts",
        models=CUSTOM_MODELS))
    real_spec = write(tmp_path, "real.toml", LEAVES + PROPERTIES)
    custom_spec = write(tmp_path, "custom.toml", LEAVES + CUSTOM_NODES + PROPERTIES)
    expected = verdicts(real, real_spec)
    assert set(expected.values()) == {"HOLDS", "VIOLATED"}
    assert verdicts(custom, custom_spec) == expected


def test_custom_node_without_semantics_is_havoc_and_weaker(tmp_path):
    tree = write(tmp_path, "t.xml", TREE.format(
        version=4, fallback="ChargeFirst", recovery="TryHarder", retries="attempts",
        models=CUSTOM_MODELS))
    exact = write(tmp_path, "exact.toml", LEAVES + CUSTOM_NODES + PROPERTIES)
    havoc = write(tmp_path, "havoc.toml", LEAVES + PROPERTIES + """
[nodes.ChargeFirst]
havoc = true

[nodes.TryHarder]
havoc = true
""")
    report = verify(tree, havoc, Options(builtin_checks=False))
    assert {n.id for n in report.havoc} == {"ChargeFirst", "TryHarder"}
    with_havoc = {r.name: r.verdict.value for r in report.results}
    with_exact = verdicts(tree, exact)
    assert with_exact["no_dock_while_charged"] == "HOLDS"
    assert with_havoc["no_dock_while_charged"] == "VIOLATED"
    assert all(with_havoc[name] == "VIOLATED" for name, v in with_exact.items()
               if v == "VIOLATED")


def spec_error(tmp_path, text):
    path = write(tmp_path, "s.toml", text)
    with pytest.raises(InputError) as raised:
        load_spec(path)
    return raised.value


def test_unknown_target_is_an_error_at_its_line_with_a_suggestion(tmp_path):
    error = spec_error(tmp_path, '[nodes.Mine]\nbehaves_as = "ReactiveFalback"\n')
    assert error.location.line == 2
    assert "ReactiveFallback" in error.hint


def test_target_port_that_does_not_exist_is_an_error(tmp_path):
    error = spec_error(tmp_path, '[nodes.Mine]\nbehaves_as = "RecoveryNode"\n'
                                 'ports = { tries = "number_of_retry" }\n')
    assert error.location.line == 3
    assert "number_of_retries" in error.hint


def test_kind_that_differs_from_the_target_is_an_error(tmp_path):
    error = spec_error(tmp_path, '[nodes.Mine]\nbehaves_as = "Inverter"\nkind = "control"\n')
    assert error.location.line == 2 and "decorator" in error.message


def test_builtin_cannot_be_redefined(tmp_path):
    error = spec_error(tmp_path, '[nodes.Sequence]\nbehaves_as = "Fallback"\n')
    assert error.location.line == 1 and "builtin" in error.message


def test_entry_needs_behaves_as_or_havoc(tmp_path):
    error = spec_error(tmp_path, '[nodes.Mine]\nkind = "control"\n')
    assert "behaves_as" in error.message
    error = spec_error(tmp_path, '[nodes.Mine]\nhavoc = true\nbehaves_as = "Fallback"\n')
    assert error.location.line == 3


def test_leaf_model_and_node_semantics_for_one_id_conflict(tmp_path):
    error = spec_error(tmp_path, '[nodes.Mine]\nhavoc = true\n\n[leaves.Mine]\n'
                                 'kind = "condition"\n')
    assert error.location.line == 1 and "both" in error.message


def test_tree_declaring_another_kind_is_an_error_at_the_spec(tmp_path):
    tree = write(tmp_path, "t.xml", """<root BTCPP_format="4">
  <BehaviorTree ID="Main"><Decorator ID="Mine"><AlwaysSuccess/></Decorator></BehaviorTree>
</root>""")
    spec = write(tmp_path, "s.toml", '[nodes.Mine]\nbehaves_as = "Fallback"\n')
    with pytest.raises(InputError) as raised:
        verify(tree, spec)
    assert raised.value.location.file == spec and raised.value.location.line == 1
    assert "decorator" in raised.value.message


def test_wrong_number_of_children_is_an_error_at_the_spec(tmp_path):
    tree = write(tmp_path, "t.xml", """<root BTCPP_format="4">
  <BehaviorTree ID="Main"><Mine><AlwaysSuccess/></Mine></BehaviorTree>
</root>""")
    spec = write(tmp_path, "s.toml", '[nodes.Mine]\nbehaves_as = "RecoveryNode"\n')
    with pytest.raises(InputError) as raised:
        verify(tree, spec)
    assert raised.value.location.file == spec
    assert "2 children" in raised.value.message


def test_unmapped_port_is_an_error_at_the_tree_node(tmp_path):
    tree = write(tmp_path, "t.xml", """<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Mine tries="3"><AlwaysSuccess/><AlwaysFailure/></Mine>
  </BehaviorTree>
</root>""")
    spec = write(tmp_path, "s.toml", '[nodes.Mine]\nbehaves_as = "RecoveryNode"\n')
    with pytest.raises(InputError) as raised:
        verify(tree, spec)
    assert raised.value.location.file == tree and raised.value.location.line == 3
    assert "tries" in raised.value.message and "ports" in raised.value.hint


def test_target_missing_from_the_files_format_is_an_error(tmp_path):
    tree = write(tmp_path, "t.xml", """<root BTCPP_format="3" main_tree_to_execute="Main">
  <BehaviorTree ID="Main"><Mine><AlwaysSuccess/></Mine></BehaviorTree>
</root>""")
    spec = write(tmp_path, "s.toml", '[nodes.Mine]\nbehaves_as = "NonblockingSequence"\n')
    with pytest.raises(InputError) as raised:
        verify(tree, spec)
    assert raised.value.location.file == spec and "format 3" in raised.value.message
