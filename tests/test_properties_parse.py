"""Parsing properties: precedence, atoms, bounds, and errors at the spec's line:col."""

from __future__ import annotations

import pytest

from btverify.document import Location
from btverify.errors import InputError
from btverify.properties import ast
from btverify.properties.parser import parse_formula
from btverify.script import ast as script


def text(formula: str) -> str:
    return ast.to_text(parse_formula(formula))


@pytest.mark.parametrize("formula,expected", [
    ("G p -> F q", "(G p) -> (F q)"),
    ("a -> b -> c", "a -> (b -> c)"),
    ("a <-> b <-> c", "(a <-> b) <-> c"),
    ("a || b && c", "a || (b && c)"),
    ("a U b && c", "(a U b) && c"),
    ("a U b U c", "a U (b U c)"),
    ("!a U b", "(!a) U b"),
    ("G F !p", "G (F (!p))"),
    ("X X p", "X (X p)"),
    ("F[<=3] p", "F[<=3] p"),
    ("G[<= 0] (p W q)", "G[<=0] (p W q)"),
    ("H (a S b) || Y c || O d", "((H (a S b)) || (Y c)) || (O d)"),
    ("(a && b) R c", "(a && b) R c"),
    ("(x + 1) > 2 U y", "x + 1 > 2 U y"),
    ("G(p)", "G p"),
    ("true -> false", "true -> false"),
])
def test_precedence(formula, expected):
    assert text(formula) == expected


def test_atoms_keep_the_script_expressions():
    formula = parse_formula("G (status(Go) == FAILURE -> returned(Go, SUCCESS))")
    body = formula.operand
    left, right = body.left, body.right
    assert isinstance(left, ast.Atom) and isinstance(left.expr, script.Comparison)
    call = left.expr.operands[0]
    assert call == script.Call("status", (script.Name("Go"),))
    assert right.expr == script.Call("returned", (script.Name("Go"), script.Name("SUCCESS")))
    dotted = parse_formula("sensor.face && world.moving")
    assert dotted.left.expr == script.Name("sensor.face")


def test_boolean_structure_inside_parentheses_is_lifted():
    formula = parse_formula("(a && !b) U c")
    assert formula.left == ast.Binary(ast.AND, ast.Atom(script.Name("a")),
                                      ast.Unary(ast.NOT, ast.Atom(script.Name("b"))))


@pytest.mark.parametrize("letter", sorted(ast.UNARY_TEMPORAL))
def test_a_unary_operator_before_parentheses_inside_a_group_is_an_operator(letter):
    assert parse_formula(f"({letter} (p))") == parse_formula(f"{letter} p")
    assert parse_formula(f"G (({letter} (p)) -> q)") == parse_formula(f"G (({letter} p) -> q)")
    assert parse_formula(f"(q && {letter} (p))") == parse_formula(f"q && {letter} p")


def test_an_operator_letter_used_as_a_function_in_a_comparison_is_refused():
    with pytest.raises(InputError, match="`Y` is a temporal operator") as raised:
        parse_formula("(x > Y (p))")
    assert raised.value.location.column == 6


def test_equal_formulas_are_equal_wherever_written():
    assert parse_formula("G (p -> F q)") == parse_formula("G(p->F  q)")
    assert hash(parse_formula("a U b")) == hash(parse_formula("(a) U (b)"))


@pytest.mark.parametrize("formula,column,words", [
    ("G", 2, "expected operand"),
    ("p U", 4, "expected operand"),
    ("U p", 1, "binary operator"),
    ("F[<=x] p", 5, "number of ticks"),
    ("X[<=2] p", 2, "only G and F"),
    ("F[3] p", 3, "expected '<='"),
    ("(p -> q", 8, "expected ')'"),
    ("p q", 3, "unexpected 'q'"),
    ("x == G", 6, "temporal operator"),
    ("", 1, "empty formula"),
    ("p && $", 6, ""),
])
def test_errors_point_at_the_spec_column(formula, column, words):
    where = Location("spec.toml", 7, 12)
    with pytest.raises(InputError) as info:
        parse_formula(formula, where)
    assert info.value.location == Location("spec.toml", 7, 12 + column - 1), str(info.value)
    assert words in info.value.message
