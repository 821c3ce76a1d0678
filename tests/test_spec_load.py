"""Spec loading: the documented example, every error with its file:line:col, imports,
and spec discovery."""

from __future__ import annotations

import re
import textwrap
from pathlib import Path

import pytest

from btverify.errors import InputError
from btverify.spec.discover import find_spec
from btverify.spec.load import load
from btverify.spec.model import BoolDomain, Duration, EnumDomain, IntDomain

DOC = Path(__file__).resolve().parent.parent / "docs" / "spec-format.md"


def write(directory: Path, name: str, text: str) -> Path:
    path = directory / name
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(textwrap.dedent(text).lstrip("\n"), encoding="utf-8")
    return path


def error_of(path: Path) -> InputError:
    with pytest.raises(InputError) as info:
        load(path)
    return info.value


def test_the_documented_example_loads(tmp_path):
    library, spec = re.findall(r"```toml\n(.*?)```", DOC.read_text(), re.S)[:2]
    write(tmp_path, "ari_nodes.toml", library)
    env = load(write(tmp_path, "look_for_user.toml", spec))
    assert env.files == (str(tmp_path / "ari_nodes.toml"), str(tmp_path / "look_for_user.toml"))
    assert env.tick_period_ms == 100 and env.main_tree == "LookForUser"
    assert env.sensors["battery"].domain == IntDomain(0, 3)
    assert env.sensors["recognised_user"].domain == EnumDomain(("alice", "bob"), True)
    assert env.sensors["face_detected"].initial is False
    assert env.sensors["docked_signal"].constraint.text == \
        "sensor.docked_signal == prev(sensor.docked_signal)"
    assert env.world["screen"].domain == EnumDomain(("none", "menu", "login"), False)
    goto = env.leaves["GoToPOIAction"]
    assert goto.kind == "async_action" and goto.running == Duration(1, None)
    assert set(goto.effects) == {"on_start", "on_success", "on_failure", "on_halted"}
    assert env.leaves["TTSAction"].running == Duration(1, 3)
    dock = env.leaves["DockAction"].outcomes
    assert [o.status for o in dock] == ["SUCCESS", "FAILURE"]
    assert dock[0].when is None and dock[1].when.text == "sensor.battery == 0"
    assert env.leaves["SelectPoiAction"].writes == {"POIgoal": None}
    assert env.leaves["ShapesFaceIdentifConditional"].writes["username"].text == \
        "sensor.recognised_user"
    assert env.blackboard == {"ListPois": "PointA;PointB;PointC", "attempts": 0}
    assert env.blackboard_domains["attempts"] == IntDomain(0, 5)
    assert "username" in env.blackboard_domains and "username" not in env.blackboard
    assert env.properties["right_user"].assumptions == ()
    assert env.properties["stops_for_face"].assumptions is None
    assert env.properties["returns_to_dock"].nodes == ("Dock",)


def test_expression_sources_point_at_their_first_character(tmp_path):
    path = write(tmp_path, "s.toml", """
        [leaves.Check]
        kind = "condition"
        outcomes = { SUCCESS = "sensor.x", FAILURE = "!sensor.x" }
        """)
    when = load(path).leaves["Check"].outcomes[1].when
    line = path.read_text().splitlines()[2]
    assert when.location.line == 3
    assert line[when.location.column - 1:].startswith("!sensor.x")


BAD_SPECS = [
    # (text, line, column, words in the message or hint); a string value's position is
    # that of its first character of content
    ('tick_period_ms = 100\nsensor = 1\n', 2, 1, "did you mean `sensors`"),
    ('[sensors.x]\ntype = "bool"\nintial = true\n', 3, 1, "did you mean `initial`"),
    ('[sensors.x]\ntype = "boolean"\n', 2, 9, "unknown type `boolean`"),
    ('[sensors.x]\ntype = "int"\n', 1, 1, "needs `range"),
    ('[sensors.x]\ntype = "int"\nrange = [3, 1]\n', 3, 9, "low <= high"),
    ('[sensors.x]\nvalues = ["a", "a"]\n', 2, 17, "listed twice"),
    ('[sensors.x]\ntype = "bool"\ninitial = 3\n', 3, 11, "true or false"),
    ('[world.w]\ntype = "bool"\n', 1, 1, "missing `initial`"),
    ('[world.w]\nrange = [0, 3]\ninitial = 7\n', 3, 11, "outside the range"),
    ('[world.w]\nvalues = ["a"]\nopen = false\ninitial = "b"\n', 4, 12, "not one of"),
    ('[leaves.A]\nkind = "action"\n', 2, 9, "unknown leaf kind"),
    ('[leaves.A]\noutcomes = ["SUCCESS"]\n', 1, 1, "missing `kind`"),
    ('[leaves.A]\nkind = "condition"\noutcomes = ["SUCESS"]\n', 3, 14,
     "did you mean `SUCCESS`"),
    ('[leaves.A]\nkind = "sync_action"\noutcomes = ["RUNNING"]\n', 3, 14,
     "RUNNING is not an outcome"),
    ('[leaves.A]\nkind = "condition"\nrunning = [1, 2]\n', 3, 1, "only to async actions"),
    ('[leaves.A]\nkind = "async_action"\nrunning = [3, 1]\n', 3, 11, "0 <= low <= high"),
    ('[leaves.A]\nkind = "async_action"\nrunning = [1, "forever"]\n', 3, 16,
     'an integer or "inf"'),
    ('[leaves.A]\nkind = "condition"\noutcomes = { SUCCESS = 3 }\n', 3, 24,
     "guard of SUCCESS"),
    ('[leaves.A]\nkind = "condition"\non_succes = "x = 1"\n', 3, 1, "`on_success`"),
    ('[leaves.A]\nkind = "condition"\nwrites = { out = "" }\n', 3, 19, "is empty"),
    ('[blackboard]\nn = 3\n', 2, 5, "give its range"),
    ('[property.p]\nsentence = "x"\n', 1, 1, "missing `formula`"),
    ('[property.p]\nformula = "G x"\nassumptions = ["fair"]\n', 3, 17,
     "unknown assumption `fair`"),
    ('[assume.a]\nformula = "G F x"\n[property.p]\nformula = "G x"\nassumptions = ["A"]\n',
     5, 17, "did you mean `a`"),
    ('[sensors."bad name"]\ntype = "bool"\n', 1, 1, "not a valid sensor name"),
    ('tick_period_ms = 0\n', 1, 18, "must be positive"),
    ('[sensors.x]\ntype = "bool"\nchange = "stable"\nconstraint = "true"\n', 3, 1,
     "either `change` or `constraint`"),
    ('[sensors.x\ntype = "bool"\n', 1, 11, "invalid TOML"),
]


@pytest.mark.parametrize("text,line,column,words", BAD_SPECS)
def test_each_error_names_its_place(tmp_path, text, line, column, words):
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    error = error_of(path)
    assert (error.location.file, error.location.line, error.location.column) == \
        (str(path), line, column), str(error)
    assert words in str(error)


def test_imports_are_relative_and_merged_first(tmp_path):
    write(tmp_path, "lib/nodes.toml", """
        tick_period_ms = 50
        [sensors.s]
        type = "bool"
        """)
    spec = write(tmp_path, "specs/tree.toml", """
        import = ["../lib/nodes.toml"]
        tick_period_ms = 50
        [property.p]
        formula = "G sensor.s"
        """)
    env = load(spec)
    assert env.tick_period_ms == 50 and set(env.sensors) == {"s"}
    assert env.files[0].endswith("nodes.toml")


def test_diamond_import_loads_each_file_once(tmp_path):
    write(tmp_path, "base.toml", '[sensors.s]\ntype = "bool"\n')
    write(tmp_path, "a.toml", 'import = ["base.toml"]\n')
    write(tmp_path, "b.toml", 'import = ["base.toml"]\n')
    env = load(write(tmp_path, "top.toml", 'import = ["a.toml", "b.toml"]\n'))
    assert len(env.files) == 4 and set(env.sensors) == {"s"}


def test_import_cycle_is_reported_at_the_import(tmp_path):
    write(tmp_path, "a.toml", 'import = ["b.toml"]\n')
    b = write(tmp_path, "b.toml", 'tick_period_ms = 100\nimport = ["a.toml"]\n')
    error = error_of(tmp_path / "a.toml")
    assert "import cycle: a.toml -> b.toml -> a.toml" in error.message
    assert (error.location.file, error.location.line, error.location.column) == \
        (str(b), 2, 12)


def test_conflicting_definitions_name_both_places(tmp_path):
    write(tmp_path, "lib.toml", '[sensors.s]\ntype = "bool"\n')
    top = write(tmp_path, "top.toml", 'import = ["lib.toml"]\n[sensors.s]\ntype = "bool"\n')
    error = error_of(top)
    assert "sensor `s` is defined twice" in error.message
    assert error.location.line == 2 and "lib.toml:1" in error.hint


def test_conflicting_tick_periods(tmp_path):
    write(tmp_path, "lib.toml", "tick_period_ms = 100\n")
    top = write(tmp_path, "top.toml", 'import = ["lib.toml"]\ntick_period_ms = 50\n')
    assert "is 50 here but 100" in error_of(top).message


def test_missing_import(tmp_path):
    top = write(tmp_path, "top.toml", 'import = ["nowhere.toml"]\n')
    error = error_of(top)
    assert "cannot read spec file" in error.message and error.location.line == 1


def test_discovery_prefers_explicit_then_pyproject_then_properties_dir(tmp_path):
    tree = write(tmp_path, "trees/x.xml", "<root/>")
    conventional = write(tmp_path, "properties/x.toml", "")
    write(tmp_path, ".git/HEAD", "")
    assert Path(find_spec(str(tree))).resolve() == conventional.resolve()
    mapped = write(tmp_path, "specs/custom.toml", "")
    write(tmp_path, "pyproject.toml",
          '[tool.btverify]\nspecs = { "trees/x.xml" = "specs/custom.toml" }\n')
    assert Path(find_spec(str(tree))).resolve() == mapped.resolve()
    assert find_spec(str(tree), str(conventional)) == str(conventional)


def test_discovery_failure_says_where_it_looked(tmp_path):
    tree = write(tmp_path, "trees/y.xml", "<root/>")
    write(tmp_path, ".git/HEAD", "")
    with pytest.raises(InputError) as info:
        find_spec(str(tree))
    assert "--spec" in info.value.hint and "properties/y.toml" in info.value.hint


def test_pyproject_mapping_to_a_missing_file_points_at_the_entry(tmp_path):
    tree = write(tmp_path, "trees/z.xml", "<root/>")
    pyproject = write(tmp_path, "pyproject.toml",
                      '[tool.btverify]\nspecs = { "trees/z.xml" = "gone.toml" }\n')
    with pytest.raises(InputError) as info:
        find_spec(str(tree))
    assert info.value.location.file == str(pyproject) and info.value.location.line == 2


def test_bool_domains_and_blackboard_inference(tmp_path):
    env = load(write(tmp_path, "s.toml", '[blackboard]\nflag = true\nname = "bob"\n'))
    assert env.blackboard_domains == {"flag": BoolDomain(),
                                      "name": EnumDomain(("bob",), True)}


@pytest.mark.parametrize("text,line,column", [
    ('[leaves.A]\nkind = "condition"\noutcomes = { SUCCESS = "sensor.x &&" }\n', 3, 36),
    ('[leaves.A]\nkind = "async_action"\non_start = "world.x = = 1"\n', 3, 23),
    ('[sensors.s]\ntype = "bool"\nconstraint = "sensor.s == (prev(sensor.s)"\n', 3, 42),
    ('[property.p]\nformula = "G (p -> F)"\n', 2, 21),
    ('[assume.a]\nformula = "G F F[<=x] p"\n', 2, 20),
])
def test_expression_syntax_errors_are_reported_at_load(tmp_path, text, line, column):
    path = tmp_path / "bad.toml"
    path.write_text(text, encoding="utf-8")
    error = error_of(path)
    assert (error.location.line, error.location.column) == (line, column), str(error)
