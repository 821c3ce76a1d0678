"""Palettes (`--models`) and SubTree search paths (`--search-path`), from the command
line and from `[tool.btverify]`: what the loader adds to a tree's own files."""

import os

import pytest

from btverify.check import Options, verify
from btverify.cli import main
from btverify.errors import InputError
from btverify.expand import expand
from btverify.loader import load
from btverify.project import TreeSources, settings_for

DATA = os.path.join(os.path.dirname(__file__), "data", "moveit_pro")
OBJECTIVE = os.path.join(DATA, "hangar_sim", "objectives", "segment_image_from_point.xml")
BASE_OBJECTIVES = os.path.join(DATA, "picknik_ur_base_config", "objectives")
SPEC = os.path.join(DATA, "segment_image_from_point.toml")

USES_CUSTOM = """<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence><Fetch item="cup"/><Place/></Sequence>
  </BehaviorTree>
  <TreeNodesModel><Action ID="Place"><input_port name="where"/></Action></TreeNodesModel>
</root>
"""
PALETTE = """<root BTCPP_format="4">
  <TreeNodesModel>
    <Action ID="Fetch"><input_port name="item"/><output_port name="found"/></Action>
    <Condition ID="Place"/>
  </TreeNodesModel>
</root>
"""
CALLER = """<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main"><Sequence><SubTree ID="Child"/></Sequence></BehaviorTree>
</root>
"""
CHILD = """<root BTCPP_format="4">
  <BehaviorTree ID="Child"><SubTree ID="Grandchild"/></BehaviorTree>
</root>
"""
GRANDCHILD = """<root BTCPP_format="4">
  <BehaviorTree ID="Grandchild"><AlwaysSuccess/></BehaviorTree>
</root>
"""


def write(path, text):
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return str(path)


def test_moveit_pro_objective_checks_with_its_subtree_from_the_search_path():
    report = verify(OBJECTIVE, SPEC, Options(search_path=(BASE_OBJECTIVES,)))
    assert [r.verdict.value for r in report.results] == ["HOLDS"]
    assert report.havoc == ()
    assert any(f.endswith("segment_image_from_point_subtree.xml") for f in
               load(OBJECTIVE, sources=TreeSources(search_path=(BASE_OBJECTIVES,))).files)


def test_moveit_pro_objective_without_the_search_path_names_the_option():
    with pytest.raises(InputError) as raised:
        verify(OBJECTIVE, SPEC)
    assert "Segment Image from Point Subtree" in raised.value.message
    assert "--search-path" in raised.value.hint


def test_check_command_takes_the_search_path(capsys):
    code = main(["check", OBJECTIVE, "--spec", SPEC, "--search-path", BASE_OBJECTIVES,
                 "--no-cache"])
    assert code == 0
    assert "HOLDS     mask_after_points" in capsys.readouterr().out


def test_search_path_loads_subtrees_of_found_files_too(tmp_path):
    tree = write(tmp_path / "app" / "main.xml", CALLER)
    write(tmp_path / "lib" / "a_child.xml", CHILD)
    write(tmp_path / "lib" / "b_grandchild.xml", GRANDCHILD)
    write(tmp_path / "lib" / "unrelated.xml", GRANDCHILD.replace("Grandchild", "Other"))
    document = load(tree, sources=TreeSources(search_path=(str(tmp_path / "lib"),)))
    assert set(document.trees) == {"Main", "Child", "Grandchild"}
    assert document.main_tree == "Main"
    assert len(expand(document).nodes) == 4


def test_first_folder_of_the_search_path_wins(tmp_path):
    tree = write(tmp_path / "main.xml", CHILD)
    first = write(tmp_path / "one" / "g.xml", GRANDCHILD)
    write(tmp_path / "two" / "g.xml", GRANDCHILD.replace("AlwaysSuccess", "AlwaysFailure"))
    document = load(tree, sources=TreeSources(
        search_path=(str(tmp_path / "one"), str(tmp_path / "two"))))
    assert document.trees["Grandchild"].root.id == "AlwaysSuccess"
    assert first in document.files


def test_unreadable_file_in_the_search_path_is_skipped_with_a_note(tmp_path):
    tree = write(tmp_path / "main.xml", CHILD)
    write(tmp_path / "lib" / "a_broken.xml", "<root><BehaviorTree ID=")
    write(tmp_path / "lib" / "b.xml", GRANDCHILD)
    document = load(tree, sources=TreeSources(search_path=(str(tmp_path / "lib"),)))
    assert "Grandchild" in document.trees
    assert any(note.rule == "search-path" and "a_broken.xml" in note.message
               for note in document.notes)


def test_palette_declares_nodes_the_tree_does_not(tmp_path):
    tree = write(tmp_path / "t.xml", USES_CUSTOM)
    palette = write(tmp_path / "palette.xml", PALETTE)
    document = load(tree, sources=TreeSources(models=(palette,)))
    assert [p.name for p in document.models["Fetch"].ports] == ["item", "found"]
    assert document.models["Place"].kind.value == "Action"
    assert palette in document.files
    assert "Main" in document.trees and len(document.trees) == 1


def test_palette_without_tree_nodes_model_is_refused(tmp_path):
    tree = write(tmp_path / "t.xml", USES_CUSTOM)
    palette = write(tmp_path / "palette.xml", GRANDCHILD)
    with pytest.raises(InputError) as raised:
        load(tree, sources=TreeSources(models=(palette,)))
    assert raised.value.location.file == palette
    assert "TreeNodesModel" in raised.value.message


def test_pyproject_settings_apply_to_trees_below_it(tmp_path):
    write(tmp_path / "pyproject.toml",
          '[tool.btverify]\nmodels = ["palette.xml"]\nsearch_path = ["lib"]\n')
    write(tmp_path / "palette.xml", PALETTE)
    write(tmp_path / "lib" / "g.xml", GRANDCHILD)
    tree = write(tmp_path / "trees" / "main.xml",
                 CHILD.replace('<SubTree ID="Grandchild"/>',
                               '<Sequence><SubTree ID="Grandchild"/><Fetch/></Sequence>'))
    document = load(tree)
    assert "Grandchild" in document.trees and "Fetch" in document.models


def test_pyproject_setting_of_the_wrong_type_is_an_error_at_its_line(tmp_path):
    write(tmp_path / "pyproject.toml", '[project]\nname = "x"\n\n[tool.btverify]\n'
                                       'search_path = "lib"\n')
    tree = write(tmp_path / "main.xml", GRANDCHILD)
    with pytest.raises(InputError) as raised:
        settings_for(tree)
    assert raised.value.location.line == 5
    assert "array of strings" in raised.value.message


def test_pyproject_folder_that_does_not_exist_is_an_error(tmp_path):
    write(tmp_path / "pyproject.toml", '[tool.btverify]\nsearch_path = ["nowhere"]\n')
    tree = write(tmp_path / "main.xml", GRANDCHILD)
    with pytest.raises(InputError) as raised:
        load(tree)
    assert raised.value.location.line == 2 and "nowhere" in raised.value.message


def test_missing_command_line_folder_exits_2(tmp_path, capsys):
    tree = write(tmp_path / "main.xml", GRANDCHILD)
    assert main(["tree", tree, "--search-path", str(tmp_path / "nowhere")]) == 2
    assert "search-path folder not found" in capsys.readouterr().err


def test_tree_and_lint_commands_take_the_search_path(capsys):
    assert main(["tree", OBJECTIVE, "--search-path", BASE_OBJECTIVES]) == 0
    assert "PublishMask2D" in capsys.readouterr().out
    assert main(["lint", OBJECTIVE, "--search-path", BASE_OBJECTIVES]) == 0
    assert "[subtree-unknown]" not in capsys.readouterr().out


def test_mutants_of_a_tree_and_of_its_search_path_subtree_are_checked():
    from btverify.mutate import campaign

    found = campaign([OBJECTIVE], SPEC, limit=4, workers=1,
                     sources=((), (BASE_OBJECTIVES,)))[0]
    files = {os.path.basename(m.file) for m in found.mutants}
    assert files == {"segment_image_from_point.xml", "segment_image_from_point_subtree.xml"}
    assert all("not a tree of this document" not in o.message for o in found.outcomes)
    assert {o.status for o in found.outcomes} & {"survived", "killed", "equivalent"}


def test_cached_result_is_dropped_when_a_palette_changes(tmp_path):
    from btverify.batch import check_all, targets

    tree = write(tmp_path / "t.xml", USES_CUSTOM)
    palette = write(tmp_path / "palette.xml", PALETTE)
    spec = write(tmp_path / "s.toml", '[property.p]\nformula = "G true"\n')
    options = Options(models=(palette,), builtin_checks=False)
    cache = str(tmp_path / "cache")
    plan = targets([tree], spec, ())
    assert check_all(plan, options, 1, cache).cached == ()
    assert check_all(plan, options, 1, cache).cached == (tree,)
    write(tmp_path / "palette.xml", PALETTE.replace('name="found"', 'name="lost"'))
    assert check_all(plan, options, 1, cache).cached == ()
