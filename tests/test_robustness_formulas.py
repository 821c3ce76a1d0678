"""Hostile property formulas: each is exit code 2 at the spec's `file:line:col`, never a
traceback, a recursion error or a translation that does not end.

Hand-written cases cover syntax, unknown names, type errors and the limits of the
parser (nesting, bounds, unfolded size); hypothesis feeds token soup to the parser, and
formulas at the limits go through the whole of `check`.
"""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from btverify.cli import main
from btverify.errors import InputError
from btverify.properties import parser
from btverify.properties.parser import parse_formula
from btverify.spec.load import load

DATA = Path(__file__).resolve().parent / "data" / "robustness"
TREE = DATA / "patrol.xml"
BASE = (DATA / "patrol.toml").read_text(encoding="utf-8").split("[assume.move_ends]")[0]
EXIT_INPUT_ERROR = 2


def spec_with(tmp_path: Path, formula: str) -> tuple[Path, int]:
    """A spec whose one property is `formula`; the line the formula is on."""
    spec = tmp_path / "spec.toml"
    spec.write_text(BASE + "\n[property.p]\nformula = '''" + formula + "'''\n",
                    encoding="utf-8")
    line = spec.read_text(encoding="utf-8").count("\n")
    return spec, line


def refused(capsys, spec: Path, line: int) -> str:
    code = main(["check", str(TREE), "--spec", str(spec), "--max-states", "20000"])
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error" not in err, err
    assert code == EXIT_INPUT_ERROR, err
    assert re.match(rf"{re.escape(str(spec))}:{line}:\d+: error: ", err), err
    return err


BAD_FORMULAS = {
    "token soup": ") ( && || -> G F",
    "operators only": "G G G",
    "unclosed": "G (sensor.clear",
    "closed twice": "G sensor.clear)",
    "unknown node": "G running(Nope)",
    "unknown sensor": "G sensor.nope",
    "unknown world variable": "G world.nope",
    "unknown blackboard entry": "G nope",
    "unknown function": "G foo(Move)",
    "bool plus int": "G (world.moving + 1)",
    "bool plus int compared": "G (world.moving + 1 > 0)",
    "negative bound": "F[<=-1] world.moving",
    "bound past int64": "F[<=100000000000000000000] world.moving",
    "bound past the limit": f"F[<={parser.MAX_BOUND + 1}] world.moving",
    "bound a string": "F[<='a'] world.moving",
    "bound on X": "X[<=3] world.moving",
    "1000 parentheses": "(" * 1000 + "true" + ")" * 1000,
    "1000 negations": "!" * 1000 + "true",
    "1000 G": "G " * 1000 + "true",
    "5000 conjuncts": " && ".join(["world.moving"] * 5000),
    "1000 implications": " -> ".join(["world.moving"] * 1000),
    "1000 untils": " U ".join(["world.moving"] * 1000),
    "1000 parentheses in an expression": "(" * 1000 + "1" + ")" * 1000 + " > 0",
    "5000 additions": "+".join(["1"] * 5000) + " > 0",
    "3000 minus signs": "-" * 3000 + "1 > 0",
    "nested bounds unfolding too deep": "G (F[<=50] F[<=50] F[<=50] world.moving)",
    "nested bounds unfolding too wide": "G (G[<=9] G[<=9] G[<=9] G[<=9] world.moving)",
    "real number": "G (1.5 > 0)",
    "assignment": "G (world.moving = true)",
    "two strings": "G ('a' == 'b')",
    "unknown status": "G (status(Move) == WHATEVER)",
    "status as a number": "G (status(Move) > 1)",
    "returned with three arguments": "G returned(Move, SUCCESS, 3)",
    "returned an unknown status": "G returned(Move, BANANA)",
    "running of nothing": "G running()",
    "running of a number": "G running(5)",
    "blank": "   ",
    "unicode arrow": "G (sensor.clear → world.moving)",
    "branches of two types": "G (sensor.clear ? 1 : true)",
    "bool against int": "G (sensor.clear == 1)",
    "reserved letter": "G (X == 1)",
    "huge literal": "G (99999999999999999999999999 > 0)",
    "division by zero": "G ((1 / 0) > 0)",
    "bit operators": "G ((1 & 2) > 0)",
    "concatenation": "G (('a' .. 'b') == 'ab')",
    "minus a bool": "G (-world.moving)",
    "not a number": "G (!1)",
    "past over future": "G (H (F world.moving))",
}


@pytest.mark.parametrize("formula", list(BAD_FORMULAS.values()), ids=list(BAD_FORMULAS))
def test_a_bad_formula_is_an_error_at_its_line(tmp_path, capsys, formula):
    spec, line = spec_with(tmp_path, formula)
    refused(capsys, spec, line)


@pytest.mark.parametrize("formula, verdicts", [
    (f"G (started(Move) -> F[<={parser.MAX_BOUND - 3}] !world.moving)", (0, 1, 3)),
    (f"G (started(Move) -> G[<={parser.MAX_BOUND - 3}] world.moving)", (1,)),
    ("G F (world.moving && F[<=30] !world.moving)", (0, 1, 3)),
    (" && ".join(["world.moving"] * (parser.MAX_HEIGHT - 1)), (1,)),
    ("G (" + " || ".join(["world.moving", "!world.moving"] * 60) + ")", (0,)),
    ("+".join(["1"] * (parser.MAX_HEIGHT - 2)) + " > 0", (0,)),
])
def test_a_formula_within_the_limits_is_checked(tmp_path, capsys, formula, verdicts):
    spec, _ = spec_with(tmp_path, formula)
    code = main(["check", str(TREE), "--spec", str(spec), "--max-states", "3000",
                 "--timeout", "20"])
    err = capsys.readouterr().err
    assert "internal error" not in err and code in verdicts, err


def test_the_nesting_limit_is_shared_with_state_expressions():
    """Parentheses of the formula and of a state expression inside it count together."""
    half = parser.MAX_DEPTH // 2
    parse_formula("(" * half + "world.moving" + ")" * half)
    with pytest.raises(InputError, match="nested more than"):
        parse_formula("G " * half + "(" * half + "(1 + 1) > 0" + ")" * half)


TOKENS = ["G", "F", "X", "Y", "O", "H", "U", "W", "R", "S", "!", "&&", "||", "->", "<->",
          "(", ")", "[", "]", "<=", "==", "!=", "<", ">", "+", "-", "*", "/", "?", ":", ",",
          "=", "true", "false", "0", "1", "-1", "99999999999999999999", "'a'", "\"b\"",
          "sensor.clear", "world.moving", "running(Move)", "status(Move)", "started(Move)",
          "returned(Move, SUCCESS)", "SUCCESS", "Move", "x", "@x", "F[<=3]", "G[<=2]",
          "G[<=60]", ".", "..", "&", "|", "^", "~", "#", "'", "\\", "→", "\x00"]


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.sampled_from(TOKENS), max_size=25), st.booleans())
def test_token_soup_parses_or_is_a_syntax_error(tokens, spaced):
    text = (" " if spaced else "").join(tokens)
    try:
        parse_formula(text)
    except InputError as error:
        assert error.location is not None


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(st.sampled_from(TOKENS), min_size=1, max_size=12))
def test_token_soup_never_breaks_check(tmp_path_factory, tokens):
    spec, _ = spec_with(tmp_path_factory.mktemp("spec"), " ".join(tokens).replace("'''", ""))
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(["check", str(TREE), "--spec", str(spec), "--timeout", "5"])
    assert "internal error" not in err.getvalue(), err.getvalue()
    assert code in (0, 1, 2, 3)
    if code == EXIT_INPUT_ERROR:
        assert err.getvalue().startswith(f"{spec}:"), err.getvalue()


def test_spec_loading_refuses_a_formula_past_the_limits(tmp_path):
    """The limits apply when the spec is read, before any tree is compiled."""
    spec, line = spec_with(tmp_path, "G (F[<=50] F[<=50] world.moving)")
    with pytest.raises(InputError) as error:
        load(spec)
    assert error.value.location.line == line and "levels deep" in error.value.message
