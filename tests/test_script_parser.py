"""The script parser: precedence, BT.CPP's grammar quirks, errors with columns, the SPEC
dialect, the `ExpressionParser` hook, and unparse/parse round trips."""

from __future__ import annotations

import pytest
from hypothesis import given, settings

from btverify.document import Location
from btverify.errors import InputError
from btverify.script import (
    Assign, Binary, Call, Comparison, Dialect, ExpressionParser, Literal, Name, Precedence,
    Program, ScriptSyntaxError, Ternary, TokenStream, Unary, names_read,
    names_written, parse_expression, parse_script, unparse,
)
from btverify.script.parser import MAX_NESTING

from script_strategies import expressions, programs


def n(key: str) -> Name:
    return Name(key)


def test_literals():
    assert parse_expression("42") == Literal(42)
    assert parse_expression("0x1F") == Literal(31)
    assert parse_expression("2.5") == Literal(2.5)
    assert parse_expression("1e3") == Literal(1000.0)
    assert parse_expression("'txt'") == Literal("txt")
    assert parse_expression('"it\'s"') == Literal("it's")
    assert parse_expression("true") == Literal(True)
    assert parse_expression("+5") == Literal(5)
    assert type(parse_expression("+5").value) is int
    assert parse_expression("-4") == Unary("-", Literal(4))


def test_names():
    assert parse_expression("@key") == Name("key", root=True)
    assert parse_expression("_a1") == n("_a1")
    assert parse_expression("é") == n("é")


def test_arithmetic_precedence_and_grouping_from_the_right():
    """BT.CPP 4.8.2 groups `+ -` and `* /` chains from the right (`1 - 2 + 3` is -4 in the
    engine), the bitwise ones from the left."""
    assert parse_expression("1 + 2 * 3") == Binary("+", Literal(1),
                                                   Binary("*", Literal(2), Literal(3)))
    assert parse_expression("a - b - c") == Binary("-", n("a"), Binary("-", n("b"), n("c")))
    assert parse_expression("a * b / c - d") == Binary(
        "-", Binary("*", n("a"), Binary("/", n("b"), n("c"))), n("d"))
    assert parse_expression("a | b ^ c") == Binary("^", Binary("|", n("a"), n("b")), n("c"))
    assert parse_expression("-a * b") == Binary("*", Unary("-", n("a")), n("b"))
    assert parse_expression("--4") == Unary("-", Unary("-", Literal(4)))


def test_logical_operators_share_one_level():
    # BT.CPP: `||` and `&&` are one left-associative level.
    assert parse_expression("a || b && c") == Binary(
        "&&", Binary("||", n("a"), n("b")), n("c"))


def test_comparisons_chain():
    assert parse_expression("a < b <= c") == Comparison(("<", "<="), (n("a"), n("b"), n("c")))
    assert parse_expression("a == 1 && b") == Binary(
        "&&", Comparison(("==",), (n("a"), Literal(1))), n("b"))


def test_bitwise_and_concat():
    assert parse_expression("a | b & c") == Binary("|", n("a"), Binary("&", n("b"), n("c")))
    assert parse_expression("!a & ~b") == Binary("&", Unary("!", n("a")), Unary("~", n("b")))
    assert parse_expression("'a' .. b .. 1") == Binary(
        "..", Binary("..", Literal("a"), n("b")), Literal(1))


def test_ternary_and_assignment():
    assert parse_expression("x := c ? 1 : 2") == Assign(
        n("x"), ":=", Ternary(n("c"), Literal(1), Literal(2)))
    # the middle branch is a whole expression, assignments included
    assert parse_expression("c ? y := 2 : 3") == Ternary(
        n("c"), Assign(n("y"), ":=", Literal(2)), Literal(3))
    assert parse_expression("(y := 3) + 1") == Binary(
        "+", Assign(n("y"), ":=", Literal(3)), Literal(1))
    for op in (":=", "=", "+=", "-=", "*=", "/="):
        assert parse_expression(f"x {op} 1") == Assign(n("x"), op, Literal(1))


def test_statements():
    assert parse_script("") == Program(())
    assert parse_script("a := 1; b := a\n + 1") == Program((
        Assign(n("a"), ":=", Literal(1)),
        Assign(n("b"), ":=", Binary("+", n("a"), Literal(1)))))


@pytest.mark.parametrize("text, column, words", [
    ("x := 1 + 2 & 3", 12, "cannot be mixed"),
    ("x := -1 .. 'a'", 9, "cannot be mixed"),
    ("x := !1 == -1", 12, "cannot be mixed"),
    ("x := -1 ? 1 : !1", 15, "cannot be mixed"),
    ("x := 1 ? 2 : 3 ? 4 : 5", 16, "cannot be chained"),
    ("x := y := 1", 8, "cannot be chained"),
    ("x := 1;", 7, "trailing separator"),
    ("x:=1;;y:=2", 6, "expected operand"),
    ("x := 1 \n y := 2", 2, "expected ';'"),
    ("x := trueval", 10, "expected ';'"),
    ("x := 2.", 7, "invalid suffix"),
    ("x := 1..2", 7, "invalid suffix"),
    ("x := 1.5e", 9, "invalid suffix"),
    ("x := 0x", 8, "hexadecimal"),
    ("x := 'é'", 7, "ASCII"),
    ("x := 'open", 11, "closing"),
    ("x := $", 6, "unexpected character"),
    ("x := +-2", 6, "expected operand"),
    (" ", 2, "empty script"),
])
def test_syntax_errors_point_at_the_column(text, column, words):
    with pytest.raises(ScriptSyntaxError) as caught:
        parse_script(text, Location("tree.xml", 7, 1))
    assert words in caught.value.message
    assert caught.value.location.column == column
    assert caught.value.location.file == "tree.xml"
    assert isinstance(caught.value, InputError)


def test_error_location_is_offset_from_the_attribute_and_multiline_aware():
    with pytest.raises(ScriptSyntaxError) as caught:
        parse_script("x := 1 +", Location("t.xml", 3, 20))
    assert (caught.value.location.line, caught.value.location.column) == (3, 28)
    with pytest.raises(ScriptSyntaxError) as caught:
        parse_script("a := 1;\n  b := ;", Location("t.xml", 3, 20))
    assert (caught.value.location.line, caught.value.location.column) == (4, 8)


def test_parentheses_reset_the_operator_group():
    assert parse_expression("(1 + 2) & 3") == Binary(
        "&", Binary("+", Literal(1), Literal(2)), Literal(3))
    assert parse_expression("c ? -1 : 2") == Ternary(n("c"), Unary("-", Literal(1)), Literal(2))


def test_nesting_limit_is_an_input_error():
    deep = "(" * (MAX_NESTING + 1) + "1" + ")" * (MAX_NESTING + 1)
    with pytest.raises(ScriptSyntaxError, match="nested"):
        parse_expression(deep)
    ok = "(" * MAX_NESTING + "1" + ")" * MAX_NESTING
    assert parse_expression(ok) == Literal(1)


def test_long_chains_do_not_recurse():
    expr = parse_expression(" + ".join(["1"] * 5000))
    assert isinstance(expr, Binary) and expr.op == "+"
    assert unparse(expr).count("+") == 4999


def test_spec_dialect_dotted_names_and_calls():
    assert parse_expression("world.moving && !sensor.face", dialect=Dialect.SPEC) == Binary(
        "&&", n("world.moving"), Unary("!", n("sensor.face")))
    assert parse_expression("returned(nav, SUCCESS)", dialect=Dialect.SPEC) == Call(
        "returned", (n("nav"), n("SUCCESS")))
    assert parse_expression("running(GoTo)", dialect=Dialect.SPEC) == Call(
        "running", (n("GoTo"),))
    # `..` stays concatenation, and scripts keep the BT.CPP grammar
    assert parse_expression("a .. b", dialect=Dialect.SPEC) == Binary("..", n("a"), n("b"))
    with pytest.raises(ScriptSyntaxError):
        parse_expression("world.moving")
    with pytest.raises(ScriptSyntaxError):
        parse_expression("f(x)")


def test_expression_parser_stops_at_tokens_it_does_not_know():
    stream = TokenStream.of("x > 1 -> G y == 2", Dialect.SPEC, extra_operators=("->",))
    parser = ExpressionParser(stream, Dialect.SPEC)
    left = parser.parse_expression(Precedence.CONDITIONAL)
    assert left == Comparison((">",), (n("x"), Literal(1)))
    stream.expect("->")
    assert stream.next().text == "G"
    right = parser.parse_expression(Precedence.CONDITIONAL)
    assert right == Comparison(("==",), (n("y"), Literal(2)))
    assert stream.at_end()


def test_expression_parser_precedence_floor():
    stream = TokenStream.of("a + 1 == b")
    parser = ExpressionParser(stream)
    assert parser.parse_expression(Precedence.OPERAND) == Binary("+", n("a"), Literal(1))
    assert stream.at_operator("==")


def test_offsets_point_into_the_text_and_do_not_affect_equality():
    program = parse_script("aa := 1;  bb := aa + cc")
    second = program.statements[1]
    assert second.value.right.offset == len("aa := 1;  bb := aa + ")
    assert second == parse_expression("bb := aa + cc")


def test_names_read_and_written():
    program = parse_script("x := y + 1; z += x; @r = w ? q : 2")
    assert names_written(program) == {n("x"), n("z"), Name("r", True)}
    assert names_read(program) == {n("y"), n("z"), n("x"), n("w"), n("q")}


def test_unparse_examples():
    for text in ("x := (1 + 2) & 3", "(a - b) - c", "a - b - c", "(a + b) * c", "!a == (-b)",
                 "a / b * c", "(a / b) * c", "a | (b ^ c)", "a | b ^ c",
                 "c ? y := 2 : 3", "(x := 1) + 2", "a || (b || c)", "-(a + b)", "-(!a)",
                 "(a < b) == c", "@k .. 'x'"):
        assert unparse(parse_expression(text)) == text


@settings(max_examples=300, deadline=None)
@given(expressions)
def test_unparse_then_parse_gives_the_same_expression(expr):
    assert parse_expression(unparse(expr)) == expr


@settings(max_examples=200, deadline=None)
@given(programs)
def test_unparse_then_parse_gives_the_same_program(program):
    assert parse_script(unparse(program)) == program
