"""Hostile spec files through `btverify check`: every one is exit code 2 with a message
that starts with the spec's `file:line`, never a traceback or an internal error.

Hand-written cases cover each key of docs/spec-format.md with a wrong type, an
out-of-range value and a broken reference; hypothesis then replaces the values of the
documented example, of the shipped `properties/*.toml` and of a small checked spec with
random TOML values, and cuts those files at random places.
"""

from __future__ import annotations

import contextlib
import io
import json
import re
import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from btverify.cli import main
from btverify.errors import InputError
from btverify.spec.load import load

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data" / "robustness"
TREE = DATA / "patrol.xml"
SPEC = (DATA / "patrol.toml").read_text(encoding="utf-8")
EXIT_INPUT_ERROR = 2


def refused(capsys, argv: list[str], file: Path) -> str:
    """Run the CLI; it must exit 2 with an error placed in `file`. The message."""
    code = main(argv)
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error" not in err, err
    assert code == EXIT_INPUT_ERROR, err
    assert re.match(rf"{re.escape(str(file))}:\d+(:\d+)?: error: ", err), err
    return err


def check(spec: Path, *extra: str) -> list[str]:
    return ["check", str(TREE), "--spec", str(spec), "--max-states", "5000", *extra]


# -- hand-written cases: (name, text, line of the error) --------------------------------

SECTION = "[sensors.x]\n"
LEAF = "[leaves.A]\n"
CASES = [
    ("toml syntax", "a = = 1", 1),
    ("string for a table", 'sensors = "x"', 1),
    ("string for a sensor", '[sensors]\nclear = "bool"', 2),
    ("range is a string", SECTION + 'type = "int"\nrange = "0..3"', 3),
    ("range of three", SECTION + 'type = "int"\nrange = [1, 2, 3]', 3),
    ("range reversed", SECTION + 'type = "int"\nrange = [5, 1]', 3),
    ("range of reals", SECTION + 'type = "int"\nrange = [0.5, 2]', 3),
    ("range past int64", SECTION + 'type = "int"\nrange = [0, 9223372036854775807]', 3),
    ("range of the whole int64", SECTION
     + 'type = "int"\nrange = [-9223372036854775808, 9223372036854775807]', 3),
    ("empty enum", SECTION + 'type = "enum"\nvalues = []', 3),
    ("duplicate enum value", SECTION + 'type = "enum"\nvalues = ["a", "b", "a"]', 3),
    ("enum of integers", SECTION + 'type = "enum"\nvalues = [1, 2]', 3),
    ("unknown type", SECTION + 'type = "float"', 2),
    ("type is a number", SECTION + "type = 5", 2),
    ("no type", SECTION + "initial = true", 1),
    ("open is a string", SECTION + 'type = "enum"\nvalues = ["a"]\nopen = "yes"', 4),
    ("initial outside a closed enum",
     '[world.x]\ntype = "enum"\nvalues = ["a"]\nopen = false\ninitial = "b"', 5),
    ("initial outside the range", '[world.x]\ntype = "int"\nrange = [0, 3]\ninitial = 7', 4),
    ("initial of the wrong type", '[world.x]\ntype = "bool"\ninitial = 7', 3),
    ("world variable without initial", '[world.x]\ntype = "bool"', 1),
    ("unknown change rule", SECTION + 'type = "bool"\nchange = "often"', 3),
    ("change and constraint", SECTION + 'type = "bool"\nchange = "any"\n'
     'constraint = "sensor.x"', 3),
    ("constraint syntax", SECTION + 'type = "bool"\nconstraint = "(("', 3),
    ("unknown leaf kind", LEAF + 'kind = "thing"', 2),
    ("leaf kind is a number", LEAF + "kind = 3", 2),
    ("leaf is a string", '[leaves]\nA = "condition"', 2),
    ("running reversed", LEAF + 'kind = "async_action"\nrunning = [5, 1]', 3),
    ("running negative", LEAF + 'kind = "async_action"\nrunning = [-1, 1]', 3),
    ("running a word", LEAF + 'kind = "async_action"\nrunning = "long"', 3),
    ("running from infinity", LEAF + 'kind = "async_action"\nrunning = ["inf", 1]', 3),
    ("running on a condition", LEAF + 'kind = "condition"\nrunning = [1, 2]', 3),
    ("no outcome", LEAF + 'kind = "condition"\noutcomes = []', 3),
    ("outcomes a number", LEAF + 'kind = "condition"\noutcomes = 5', 3),
    ("RUNNING as an outcome", LEAF + 'kind = "condition"\noutcomes = ["RUNNING"]', 3),
    ("an outcome twice", LEAF + 'kind = "condition"\noutcomes = ["SUCCESS", "SUCCESS"]', 3),
    ("guard a number", LEAF + 'kind = "condition"\noutcomes = { SUCCESS = 5 }', 3),
    ("guard syntax", LEAF + 'kind = "condition"\noutcomes = { SUCCESS = "(((" }', 3),
    ("writes a number", LEAF + 'kind = "sync_action"\nwrites = 5', 3),
    ("effect syntax", LEAF + 'kind = "sync_action"\non_success = "x :=="', 3),
    ("negative tick period", "tick_period_ms = -5", 1),
    ("zero tick period", "tick_period_ms = 0", 1),
    ("real tick period", "tick_period_ms = 1.5", 1),
    ("import of a missing file", 'import = ["nowhere.toml"]', 1),
    ("import of a directory", 'import = ["."]', 1),
    ("import of an empty name", 'import = [""]', 1),
    ("import of a NUL name", 'import = ["a\\u0000b"]', 1),
    ("import of a device", 'import = ["/dev/zero"]', 1),
    ("import not a list", 'import = "lib.toml"', 1),
    ("blackboard integer without range", "[blackboard]\nx = 1", 2),
    ("blackboard real", "[blackboard]\nx = 1.5", 2),
    ("blackboard date", "[blackboard]\nx = 1979-05-27", 2),
    ("blackboard initial outside", '[blackboard.x]\ntype = "int"\nrange = [0, 1]\ninitial = 5',
     4),
    ("property without formula", '[property.p]\nsentence = "x"', 1),
    ("property with a bad name", '[property."a b"]\nformula = "true"', 1),
    ("unknown assumption", '[property.p]\nformula = "true"\nassumptions = ["zz"]', 3),
    ("unknown top-level key", "tick_period = 100", 1),
    ("arrays nested 5000 deep", "x = " + "[" * 5000 + "]" * 5000, 1),
    ("tables nested 3000 deep", "x = " + "{a=" * 3000 + "1" + "}" * 3000, 1),
    ("byte order mark", "\ufefftick_period_ms = 100", 1),
    ("guard 3000 operators deep", LEAF + 'kind = "condition"\noutcomes = { SUCCESS = "'
     + " && ".join(["true"] * 3000) + '" }', 3),
    ("effect 3000 operators deep", LEAF + 'kind = "sync_action"\non_success = "x = '
     + " + ".join(["1"] * 3000) + '"', 3),
]


@pytest.mark.parametrize("text, line", [(t, n) for _, t, n in CASES],
                         ids=[name for name, _, _ in CASES])
def test_a_broken_spec_is_an_error_at_its_line(tmp_path, capsys, text, line):
    spec = tmp_path / "spec.toml"
    spec.write_text(text + "\n", encoding="utf-8")
    err = refused(capsys, check(spec), spec)
    assert err.startswith(f"{spec}:{line}:"), err


def test_a_spec_that_is_not_utf8(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_bytes(b'tick_period_ms = 100\nx = "\xff\xfe"\n')
    assert refused(capsys, check(spec), spec).startswith(f"{spec}:2:")


def test_an_import_cycle_names_the_files(tmp_path, capsys):
    (tmp_path / "a.toml").write_text('import = ["b.toml"]\n', encoding="utf-8")
    (tmp_path / "b.toml").write_text('import = ["a.toml"]\n', encoding="utf-8")
    err = refused(capsys, check(tmp_path / "a.toml"), tmp_path / "b.toml")
    assert "a.toml -> b.toml -> a.toml" in err


def test_a_name_defined_in_two_files(tmp_path, capsys):
    (tmp_path / "lib.toml").write_text('[sensors.clear]\ntype = "bool"\n', encoding="utf-8")
    spec = tmp_path / "spec.toml"
    spec.write_text('import = ["lib.toml"]\n' + SPEC, encoding="utf-8")
    assert "defined twice" in refused(capsys, check(spec), spec)


def test_a_huge_spec_is_refused_before_it_is_parsed(tmp_path, capsys):
    spec = tmp_path / "spec.toml"
    spec.write_text("# padding\n" * 2_000_000, encoding="utf-8")
    assert "larger than" in refused(capsys, check(spec), spec)


# -- generated cases --------------------------------------------------------------------


def _documented_specs() -> list[tuple[str, str]]:
    doc = (ROOT / "docs" / "spec-format.md").read_text(encoding="utf-8")
    blocks = re.findall(r"```toml\n(.*?)```", doc, flags=re.S)
    shipped = sorted((ROOT / "properties").glob("*.toml"))
    return ([(f"spec-format.md block {i}", block) for i, block in enumerate(blocks)]
            + [(path.name, path.read_text(encoding="utf-8")) for path in shipped]
            + [("patrol.toml", SPEC)])


DOCUMENTED = _documented_specs()
VALUE_LINE = re.compile(r"^(\s*[A-Za-z0-9_.\"-]+\s*=\s*)(.+)$", re.M)

toml_scalars = st.one_of(
    st.booleans().map(lambda b: "true" if b else "false"),
    st.integers(min_value=-(2 ** 63), max_value=2 ** 63 - 1).map(str),
    st.sampled_from(["0", "-1", "1.5", "inf", "nan", "1979-05-27", "[]", "{}", '""', '" "',
                     '"inf"', '"unbounded"', '"SUCCESS"', '"RUNNING"', '"bool"', '"int"',
                     '"enum"', '"condition"', '"async_action"', '"G F true"', '"(("',
                     '"sensor.nope"', '"world.moving + 1"', '"F[<=-1] true"',
                     '"G[<=100000] true"', '"running(Nope)"', '"x = 1"', '[5, 1]',
                     '[0, 9223372036854775807]', '["a", "a"]', '[1, "inf"]', '{ SUCCESS = 1 }',
                     '{ type = "int" }', '["nowhere.toml"]', '"/dev/zero"']),
    st.text(alphabet=st.characters(blacklist_categories=("Cs",)), max_size=12).map(json.dumps),
)


@st.composite
def mutated_spec(draw, sources: list[tuple[str, str]]) -> str:
    """One of `sources` with some of its values replaced, or cut somewhere."""
    name, text = draw(st.sampled_from(sources))
    values = list(VALUE_LINE.finditer(text))
    if values and draw(st.booleans()):
        chosen = draw(st.lists(st.sampled_from(values), min_size=1, max_size=3, unique_by=id))
        for match in sorted(chosen, key=lambda m: m.start(), reverse=True):
            text = text[:match.start(2)] + draw(toml_scalars) + text[match.end(2):]
        return text
    cut = draw(st.integers(min_value=0, max_value=len(text)))
    return text[:cut] + draw(st.sampled_from(["", "\n[", "\n[x", "\n=", '\n"', "\n]]"]))


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(text=mutated_spec(DOCUMENTED))
def test_a_mutated_documented_spec_loads_or_is_an_input_error(tmp_path_factory, text):
    spec = tmp_path_factory.mktemp("spec") / "spec.toml"
    spec.write_text(text, encoding="utf-8")
    try:
        load(spec)
    except InputError as error:
        assert error.location is not None and error.location.file.startswith(
            str(spec.parent)), str(error)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(text=mutated_spec([("patrol.toml", SPEC)]))
def test_a_mutated_spec_never_breaks_check(tmp_path_factory, text):
    spec = tmp_path_factory.mktemp("spec") / "spec.toml"
    spec.write_text(text, encoding="utf-8")
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(check(spec, "--timeout", "2"))
    assert "internal error" not in err.getvalue() and "Traceback" not in err.getvalue(), \
        err.getvalue()
    assert code in (0, 1, 2, 3)
    if code == EXIT_INPUT_ERROR:
        assert re.match(r"\S+:\d+(:\d+)?: error: ", err.getvalue()), err.getvalue()


def test_the_documented_specs_parse_as_toml():
    """The generator starts from valid files (else it would only test TOML syntax)."""
    for name, text in DOCUMENTED:
        tomllib.loads(text)


def test_an_expression_within_the_height_limit_is_compiled(tmp_path, capsys):
    guard = " && ".join(["sensor.clear"] * 250)
    spec = tmp_path / "spec.toml"
    spec.write_text(SPEC.replace('SUCCESS = "sensor.clear"', f'SUCCESS = "{guard}"'),
                    encoding="utf-8")
    code = main(check(spec, "--property", "keeps_moving"))
    assert code == 1, capsys.readouterr().err


@pytest.mark.parametrize("pyproject", ["x = " + "[" * 5000 + "]" * 5000, "[tool.btverify]\n="],
                         ids=["nested 5000 deep", "broken"])
def test_a_hostile_pyproject_does_not_stop_discovery(tmp_path, capsys, pyproject):
    """A pyproject.toml that is not usable is not btverify's to judge: discovery goes on
    to properties/<tree>.toml."""
    (tmp_path / "pyproject.toml").write_text(pyproject, encoding="utf-8")
    (tmp_path / "properties").mkdir()
    (tmp_path / "properties" / "patrol.toml").write_text(SPEC, encoding="utf-8")
    tree = tmp_path / "patrol.xml"
    tree.write_text(TREE.read_text(encoding="utf-8"), encoding="utf-8")
    code = main(["check", str(tree), "--property", "keeps_moving"])
    assert code == 1, capsys.readouterr().err
