"""`btverify.loader.load`: notations, attributes, format versions, models, main tree."""

from pathlib import Path

import pytest

from btverify.document import NodeKind
from btverify.errors import InputError
from btverify.loader import load


def write(tmp_path: Path, name: str, text: str) -> Path:
    path = tmp_path / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def test_compact_and_explicit_notations_give_the_same_nodes(tmp_path):
    compact = write(tmp_path, "a.xml", """<root BTCPP_format="4">
  <BehaviorTree ID="T">
    <Sequence name="s">
      <Inverter><IsOpen/></Inverter>
      <MoveTo goal="{g}"/>
    </Sequence>
  </BehaviorTree>
</root>""")
    explicit = write(tmp_path, "b.xml", """<root BTCPP_format="4">
  <BehaviorTree ID="T">
    <Control ID="Sequence" name="s">
      <Decorator ID="Inverter"><Condition ID="IsOpen"/></Decorator>
      <Action ID="MoveTo" goal="{g}"/>
    </Control>
  </BehaviorTree>
</root>""")
    a, b = load(compact).trees["T"].root, load(explicit).trees["T"].root
    for x, y in zip(a.walk(), b.walk()):
        assert (x.id, x.name, x.ports) == (y.id, y.name, y.ports)
    assert [n.kind for n in b.walk()] == [NodeKind.CONTROL, NodeKind.DECORATOR,
                                          NodeKind.CONDITION, NodeKind.ACTION]
    assert [n.kind for n in a.walk()] == [None] * 4
    assert [n.tag for n in b.walk()] == ["Control", "Decorator", "Condition", "Action"]


def test_attributes_split_into_ports_conditions_metadata(tmp_path):
    path = write(tmp_path, "t.xml", """<root BTCPP_format="4">
  <BehaviorTree ID="T" _description="main">
    <MoveTo name="m" goal="{g}" _skipIf="done" _post="n += 1" _uid="7" _collapsed="true"
            speed="0.5"/>
  </BehaviorTree>
</root>""")
    node = load(path).trees["T"].root
    assert node.ports == (("goal", "{g}"), ("speed", "0.5"))
    assert node.conditions == (("_skipIf", "done"), ("_post", "n += 1"))
    assert node.metadata == (("_uid", "7"), ("_collapsed", "true"))
    assert node.location.line == 3 and node.location.column == 5


def test_format_from_attribute_inferred_and_forced(tmp_path):
    v3 = write(tmp_path, "v3.xml", """<root main_tree_to_execute="M">
  <BehaviorTree ID="M"><SequenceStar><A/></SequenceStar></BehaviorTree></root>""")
    doc = load(v3)
    assert doc.format_version == 3 and doc.format_source.startswith("inferred")
    assert any(n.rule == "format-inferred" and "SequenceStar" in n.message for n in doc.notes)
    assert load(v3, force_version=4).format_version == 4
    assert load(v3, force_version=4).format_source == "forced"
    v4 = write(tmp_path, "v4.xml", """<root>
  <BehaviorTree ID="M"><Script code="x := 1"/></BehaviorTree></root>""")
    assert load(v4).format_version == 4
    threshold = write(tmp_path, "par.xml", """<root>
  <BehaviorTree ID="M"><Parallel success_threshold="1"><A/></Parallel></BehaviorTree></root>""")
    assert load(threshold).format_version == 3
    declared = write(tmp_path, "d.xml", """<root BTCPP_format="3">
  <BehaviorTree ID="M"><Script code="x := 1"/></BehaviorTree></root>""")
    assert (load(declared).format_version, load(declared).format_source) == (3, "attribute")


def test_main_tree_single_named_or_ambiguous(tmp_path):
    one = write(tmp_path, "one.xml", '<root BTCPP_format="4"><BehaviorTree ID="X"><A/></BehaviorTree></root>')
    assert load(one).main_tree == "X"
    two = write(tmp_path, "two.xml", """<root BTCPP_format="4">
  <BehaviorTree ID="X"><A/></BehaviorTree><BehaviorTree ID="Y"><A/></BehaviorTree></root>""")
    assert load(two).main_tree is None
    assert list(load(two).trees) == ["X", "Y"]
    named = write(tmp_path, "named.xml", """<root BTCPP_format="4" main_tree_to_execute="Y">
  <BehaviorTree ID="X"><A/></BehaviorTree><BehaviorTree ID="Y"><A/></BehaviorTree></root>""")
    assert load(named).main_tree == "Y"


def test_models_groot1_groot2_and_subtree(tmp_path):
    path = write(tmp_path, "m.xml", """<root BTCPP_format="4">
  <BehaviorTree ID="X"><A/></BehaviorTree>
  <TreeNodesModel>
    <Action ID="A"><input_port name="goal">where to go</input_port>
      <output_port name="result"/></Action>
    <Condition ID="C"><input_port name="t" type="double" default="0.5"/></Condition>
    <SubTree ID="S"><inout_port name="k" default="{k}"/></SubTree>
  </TreeNodesModel>
</root>""")
    models = load(path).models
    assert models["A"].kind is NodeKind.ACTION
    assert [(p.name, p.direction, p.description) for p in models["A"].ports] == [
        ("goal", "input", "where to go"), ("result", "output", None)]
    assert (models["C"].ports[0].type, models["C"].ports[0].default) == ("double", "0.5")
    assert models["S"].kind is NodeKind.SUBTREE and models["S"].ports[0].direction == "inout"
    assert models["C"].location.line == 6


def test_includes_are_relative_to_the_including_file(tmp_path):
    write(tmp_path, "sub/leaf.xml", """<root BTCPP_format="4">
  <BehaviorTree ID="Leaf"><A/></BehaviorTree></root>""")
    write(tmp_path, "sub/mid.xml", """<root BTCPP_format="4"><include path="leaf.xml"/>
  <BehaviorTree ID="Mid"><SubTree ID="Leaf"/></BehaviorTree></root>""")
    top = write(tmp_path, "top.xml", """<root BTCPP_format="4" main_tree_to_execute="Top">
  <include path="sub/mid.xml"/>
  <BehaviorTree ID="Top"><SubTree ID="Mid"/></BehaviorTree></root>""")
    doc = load(top)
    assert list(doc.trees) == ["Leaf", "Mid", "Top"]
    assert [Path(f).name for f in doc.files] == ["top.xml", "mid.xml", "leaf.xml"]
    assert doc.trees["Leaf"].location.file.endswith("leaf.xml")


def test_missing_include_names_the_include_line(tmp_path):
    path = write(tmp_path, "t.xml", """<root BTCPP_format="4">

  <include path="nowhere.xml"/>
  <BehaviorTree ID="X"><A/></BehaviorTree></root>""")
    with pytest.raises(InputError) as error:
        load(path)
    assert error.value.location.line == 3 and error.value.rule == "include-missing"
    assert "nowhere.xml" in error.value.message


def test_ros_pkg_include_is_skipped_with_a_warning(tmp_path):
    path = write(tmp_path, "t.xml", """<root BTCPP_format="4">
  <include ros_pkg="my_pkg" path="trees/x.xml"/>
  <BehaviorTree ID="X"><A/></BehaviorTree></root>""")
    notes = [n for n in load(path).notes if n.rule == "include-ros-pkg"]
    assert len(notes) == 1 and "my_pkg" in notes[0].message and notes[0].location.line == 2


def test_btproj_reads_includes_and_models(tmp_path):
    write(tmp_path, "trees/main.xml", """<root BTCPP_format="4">
  <BehaviorTree ID="Main"><Go/></BehaviorTree></root>""")
    project = write(tmp_path, "project.btproj", """<?xml version="1.0" encoding="UTF-8"?>
<root BTCPP_format="4" project_name="P">
  <include path="trees/main.xml"/>
  <TreeNodesModel><Action ID="Go"/></TreeNodesModel>
</root>""")
    doc = load(project)
    assert list(doc.trees) == ["Main"] and doc.main_tree == "Main"
    assert doc.models["Go"].kind is NodeKind.ACTION


def test_deep_tree_loads_without_recursion(tmp_path):
    depth = 900
    body = "<Inverter>" * depth + "<A/>" + "</Inverter>" * depth
    path = write(tmp_path, "deep.xml", f'<root BTCPP_format="4"><BehaviorTree ID="D">{body}'
                 "</BehaviorTree></root>")
    nodes = list(load(path).trees["D"].root.walk())
    assert len(nodes) == depth + 1 and nodes[-1].id == "A"


def test_explicit_tag_without_id_is_an_input_error(tmp_path):
    path = write(tmp_path, "t.xml", """<root BTCPP_format="4">
  <BehaviorTree ID="X">
    <Action name="a"/></BehaviorTree></root>""")
    with pytest.raises(InputError) as error:
        load(path)
    assert error.value.location.line == 3 and "ID" in error.value.message


def test_redefined_and_anonymous_trees(tmp_path):
    path = write(tmp_path, "t.xml", """<root BTCPP_format="4" main_tree_to_execute="X">
  <BehaviorTree ID="X"><A/></BehaviorTree>
  <BehaviorTree ID="X"><B/></BehaviorTree>
  <BehaviorTree><C/></BehaviorTree></root>""")
    doc = load(path)
    assert doc.trees["X"].root.id == "B" and doc.trees["BehaviorTree_0"].root.id == "C"
    redefined = [n for n in doc.notes if n.rule == "tree-redefined"]
    assert len(redefined) == 1 and redefined[0].location.line == 3


def test_included_file_of_another_format_is_noted(tmp_path):
    write(tmp_path, "old.xml", '<root BTCPP_format="3"><BehaviorTree ID="Old"><A/></BehaviorTree></root>')
    top = write(tmp_path, "top.xml", """<root BTCPP_format="4" main_tree_to_execute="Old">
  <include path="old.xml"/></root>""")
    doc = load(top)
    assert doc.format_version == 4
    assert [n.rule for n in doc.notes] == ["format-mismatch"]
