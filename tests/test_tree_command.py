"""`btverify tree`: the expanded tree as an outline, through `btverify.cli.main`."""

from btverify.cli import main

TWO_TREES = """<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence name="top">
      <SubTree ID="Child" name="sub" in_val="{x}" msg="hello"/>
      <Script code="y := 1"/>
      <Beep/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="Child">
    <ScriptCondition name="check" code="in_val == msg" _skipIf="y"/>
  </BehaviorTree>
</root>
"""


def outline(tmp_path, capsys, text, *extra):
    path = tmp_path / "tree.xml"
    path.write_text(text)
    assert main(["tree", str(path), *extra]) == 0
    return str(path), capsys.readouterr().out.splitlines()


def test_outline_shows_kind_id_name_uid_place_and_ports(tmp_path, capsys):
    path, lines = outline(tmp_path, capsys, TWO_TREES)
    assert lines[0].startswith("Main  (format 4")
    assert lines[1] == f'  Sequence "top"  control  uid=1  {path}:3:5'
    assert lines[2] == f'    SubTree "sub" -> Child  subtree  uid=2  {path}:4:7'
    assert lines[3] == '        remap: in_val <- {x}; msg = "hello"'
    assert lines[4] == f'      ScriptCondition "check"  condition  uid=3  scope=2  {path}:10:5'
    assert lines[5] == '          ports: code="in_val == msg"'
    assert lines[6] == '          conditions: _skipIf="y"'
    assert lines[7] == f"    Script  action  uid=4  {path}:5:7"
    assert lines[8] == '        ports: code="y := 1"'
    assert lines[9] == f"    Beep  action (assumed)  uid=5  {path}:6:7"


def test_main_tree_option_picks_the_tree(tmp_path, capsys):
    _, lines = outline(tmp_path, capsys, TWO_TREES, "--main-tree", "Child")
    assert lines[0].startswith("Child  (format 4")
    assert "uid=1" in lines[1] and "ScriptCondition" in lines[1]


def test_unknown_main_tree_is_bad_input(tmp_path, capsys):
    path = tmp_path / "tree.xml"
    path.write_text(TWO_TREES)
    assert main(["tree", str(path), "--main-tree", "Nope"]) == 2
    assert "Nope" in capsys.readouterr().err
