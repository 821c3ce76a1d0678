"""`btverify.expand`: SubTree remapping per format version, kinds, errors, paths."""

from pathlib import Path

import pytest

from btverify.document import NodeKind
from btverify.errors import InputError
from btverify.expand import expand
from btverify.instance import Remapping
from btverify.loader import load


def expanded(tmp_path: Path, text: str, main_tree: str | None = None):
    path = tmp_path / "t.xml"
    path.write_text(text, encoding="utf-8")
    return expand(load(path), main_tree)


def subtree(tree, path):
    return next(i for i in tree.nodes if i.path == path)


def test_v4_links_literals_equals_and_model_defaults(tmp_path):
    tree = expanded(tmp_path, """<root BTCPP_format="4" main_tree_to_execute="M">
  <BehaviorTree ID="M">
    <SubTree ID="S" name="s" goal="{target}" mode="fast" speed="{=}" pad=" {p} "/>
  </BehaviorTree>
  <BehaviorTree ID="S"><A/></BehaviorTree>
  <TreeNodesModel>
    <SubTree ID="S"><input_port name="goal"/><input_port name="retries" default="3"/>
      <output_port name="out" default="{result}"/></SubTree>
  </TreeNodesModel>
</root>""")
    remap = subtree(tree, "s").remapping
    assert dict(remap.links) == {"goal": "target", "speed": "speed", "pad": "p", "out": "result"}
    assert dict(remap.literals) == {"mode": "fast", "retries": "3"}
    assert remap.autoremap is False and remap.shared_blackboard is False


def test_v4_autoremap_skips_model_defaults(tmp_path):
    tree = expanded(tmp_path, """<root BTCPP_format="4" main_tree_to_execute="M">
  <BehaviorTree ID="M"><SubTree ID="S" _autoremap="true" x="{y}"/></BehaviorTree>
  <BehaviorTree ID="S"><A/></BehaviorTree>
  <TreeNodesModel><SubTree ID="S"><input_port name="need"/></SubTree></TreeNodesModel>
</root>""")
    assert tree.nodes[0].remapping == Remapping(links=(("x", "y"),), autoremap=True)


def test_v4_model_port_without_default_must_be_remapped(tmp_path):
    with pytest.raises(InputError) as error:
        expanded(tmp_path, """<root BTCPP_format="4" main_tree_to_execute="M">
  <BehaviorTree ID="M">
    <SubTree ID="S"/></BehaviorTree>
  <BehaviorTree ID="S"><A/></BehaviorTree>
  <TreeNodesModel><SubTree ID="S"><input_port name="need"/></SubTree></TreeNodesModel>
</root>""")
    assert error.value.rule == "subtree-port-missing" and error.value.location.line == 3
    assert "[need]" in error.value.message


def test_v3_subtree_names_parent_keys_and_shares_blackboard(tmp_path):
    tree = expanded(tmp_path, """<root main_tree_to_execute="M">
  <BehaviorTree ID="M"><Sequence>
    <SubTree ID="S" name="a" target="move_goal"/>
    <SubTree ID="S" name="b" __shared_blackboard="true"/>
    <SubTreePlus ID="S" name="c" __autoremap="true" k="{v}" lit="1"/>
  </Sequence></BehaviorTree>
  <BehaviorTree ID="S"><SequenceStar><A/></SequenceStar></BehaviorTree>
</root>""")
    assert tree.document.format_version == 3
    assert subtree(tree, "a").remapping == Remapping(links=(("target", "move_goal"),))
    assert subtree(tree, "b").remapping == Remapping(shared_blackboard=True)
    assert subtree(tree, "c").remapping == Remapping(links=(("k", "v"),), literals=(("lit", "1"),),
                                                     autoremap=True)
    assert subtree(tree, "c").kind is NodeKind.SUBTREE


def test_v4_ignores_v3_subtree_switches(tmp_path):
    tree = expanded(tmp_path, """<root BTCPP_format="4">
  <BehaviorTree ID="M"><SubTree ID="S" __shared_blackboard="true"/></BehaviorTree>
  <BehaviorTree ID="S"><A/></BehaviorTree></root>""", "M")
    assert tree.nodes[0].remapping == Remapping()
    assert tree.nodes[0].node.metadata == (("__shared_blackboard", "true"),)


def test_recursion_reports_the_chain(tmp_path):
    with pytest.raises(InputError) as error:
        expanded(tmp_path, """<root BTCPP_format="4" main_tree_to_execute="A">
  <BehaviorTree ID="A"><SubTree ID="B"/></BehaviorTree>
  <BehaviorTree ID="B"><Sequence><X/>
    <SubTree ID="A"/></Sequence></BehaviorTree>
</root>""")
    assert error.value.rule == "subtree-recursion" and "A -> B -> A" in error.value.message
    assert error.value.location.line == 4


def test_unknown_subtree_is_an_error_at_its_line(tmp_path):
    with pytest.raises(InputError) as error:
        expanded(tmp_path, """<root BTCPP_format="4">
  <BehaviorTree ID="A"><Sequence>
    <SubTree ID="Nowhere"/></Sequence></BehaviorTree></root>""")
    assert error.value.rule == "subtree-unknown" and error.value.location.line == 3
    assert "Nowhere" in error.value.message


def test_ambiguous_main_tree_needs_a_choice(tmp_path):
    text = """<root BTCPP_format="4">
  <BehaviorTree ID="A"><X/></BehaviorTree><BehaviorTree ID="B"><Y/></BehaviorTree></root>"""
    with pytest.raises(InputError) as error:
        expanded(tmp_path, text)
    assert error.value.rule == "main-tree" and "A, B" in error.value.message
    assert expanded(tmp_path, text, "B").root.id == "Y"


def test_kinds_from_catalogue_model_tag_or_action(tmp_path):
    tree = expanded(tmp_path, """<root BTCPP_format="4">
  <BehaviorTree ID="M"><Sequence>
    <IsReady/><Condition ID="Seen"/><Unmodelled/><Action ID="Sequence"/>
    <Inverter><AlwaysSuccess/></Inverter>
  </Sequence></BehaviorTree>
  <TreeNodesModel><Condition ID="IsReady"/></TreeNodesModel>
</root>""")
    kinds = {i.id + str(i.uid): i.kind for i in tree.nodes}
    assert kinds == {"Sequence1": NodeKind.CONTROL, "IsReady2": NodeKind.CONDITION,
                     "Seen3": NodeKind.CONDITION, "Unmodelled4": NodeKind.ACTION,
                     "Sequence5": NodeKind.CONTROL, "Inverter6": NodeKind.DECORATOR,
                     "AlwaysSuccess7": NodeKind.ACTION}


def test_paths_follow_fullpath_rules(tmp_path):
    tree = expanded(tmp_path, """<root BTCPP_format="4" main_tree_to_execute="M">
  <BehaviorTree ID="M"><Sequence>
    <SubTree ID="S"/>
    <SubTree ID="S" name="S"/>
    <SubTree ID="S" name="named"/>
  </Sequence></BehaviorTree>
  <BehaviorTree ID="S"><Act name="Act"/></BehaviorTree>
</root>""")
    assert [i.path for i in tree.nodes] == [
        "Sequence::1", "S::2", "S::2/Act::3", "S::4", "S/Act::5", "named", "named/Act::7"]
    assert [i.scope for i in tree.nodes] == [0, 0, 2, 0, 4, 0, 6]


def test_deep_expansion_without_recursion(tmp_path):
    depth = 900
    body = "<Inverter>" * depth + "<SubTree ID='Leaf'/>" + "</Inverter>" * depth
    tree = expanded(tmp_path, f"""<root BTCPP_format="4" main_tree_to_execute="D">
  <BehaviorTree ID="D">{body}</BehaviorTree><BehaviorTree ID="Leaf"><A/></BehaviorTree></root>""")
    assert len(tree.nodes) == depth + 2
    assert tree.nodes[-1].path == f"Leaf::{depth + 1}/A::{depth + 2}"
