"""Concrete evaluation: the values, types and error texts of BT.CPP 4.8.2.

Expected values come from the golden traces recorded with the real engine (the case
named in each test: script_types, script_errors, script_assign_type_error,
blackboard_type_rules, set_unset_blackboard) and from BT.CPP's `operators.hpp`.
"""

from __future__ import annotations

import math

import pytest

from btverify.script import (
    EMPTY, Entry, MappingEnvironment, ScriptRuntimeError, assign, evaluate,
    evaluate_condition, parse_expression, parse_script, write_from_outside,
)


def run(code: str, env: MappingEnvironment | None = None) -> MappingEnvironment:
    env = env or MappingEnvironment()
    evaluate(parse_script(code), env)
    return env


def error_of(code: str, env: MappingEnvironment | None = None) -> ScriptRuntimeError:
    with pytest.raises(ScriptRuntimeError) as caught:
        run(code, env)
    return caught.value


def typed(values: dict) -> dict:
    return {key: (type(value).__name__, value) for key, value in values.items()}


def test_script_types_case():
    env = run("i := 3; d := 2.5; s := 'txt'; b := true; sum := 1 + 2; neg := -4; "
              "div := 7 / 2; cat := 'a' .. 'b'; cmp := 3 > 2; "
              "tern := (i > 2) ? 'big' : 'small'")
    run("i += 1; s += '!'; bits := 6 & 3", env)
    assert typed(env.values()) == typed({
        "i": 4, "d": 2.5, "s": "txt!", "b": 1, "sum": 3.0, "neg": -4.0, "div": 3.5,
        "cat": "ab", "cmp": 1.0, "tern": "big", "bits": 2.0})
    assert evaluate_condition(parse_script("i == 4 && s == 'txt!'"), env) is True
    assert evaluate_condition(parse_script("d > 3"), env) is False


def test_script_errors_case_string_plus_number():
    env = MappingEnvironment({"lit": Entry("42", "std::string", "std::string")})
    error = error_of("lit_plus := lit + 1", env)
    assert error.engine_message("lit_plus := lit + 1") == (
        "Error in script [lit_plus := lit + 1]\nOperation not permitted")
    # `:=` created the entry before the right-hand side failed
    assert env.values() == {"lit": "42", "lit_plus": EMPTY}


def test_script_assign_type_error_case():
    env = run("x := 'text'")
    error = error_of("x := 3", env)
    assert error.engine_message("x := 3") == (
        "Error in script [x := 3]\nError assigning a value to entry [x] with type "
        "[std::string]. \nThe right operand has type [long] and can't be converted to "
        "[std::string]")
    assert env.values() == {"x": "text"}


def test_blackboard_type_rules_case_script_part():
    env = MappingEnvironment({"n": Entry(1, "int", "int"), "s": Entry("text", "std::string")})
    run("n_copy := n; n := n + 0.0; half := n / 2", env)
    assert typed(env.values()) == typed({"n": 1, "s": "text", "n_copy": 1, "half": 0.5})
    assert env.entry("n_copy").type_name == "int"


def test_blackboard_type_rules_case_outside_writes():
    n = write_from_outside("n", None, 1, "int")
    s = write_from_outside("s", None, "text", "std::string")
    n = write_from_outside("n", n, "5", "std::string")
    assert (n.value, n.type_name) == (5, "int")
    s = write_from_outside("s", s, 3, "int")
    assert (s.value, s.declared) == (3, "int")
    with pytest.raises(ScriptRuntimeError, match=r"Can't convert string \[abc\] to integer"):
        write_from_outside("n", n, "abc", "std::string")
    with pytest.raises(ScriptRuntimeError, match="once declared"):
        write_from_outside("n", n, 2.5, "double")
    with pytest.raises(ScriptRuntimeError, match=r"Can't convert string \[again\]"):
        write_from_outside("s", s, "again", "std::string")
    assert write_from_outside("n", n, 2.0, "double").value == 2
    assert write_from_outside("d", write_from_outside("d", None, 1.5, "double"),
                              3, "int").value == 3.0


def test_set_unset_blackboard_case_string_equals_number():
    env = MappingEnvironment({"lit": Entry("42", "std::string")})
    run("lit_is_42 := (lit == 42); lit_is_str := (lit == '42')", env)
    assert env.values()["lit_is_42"] == 1.0
    assert env.values()["lit_is_str"] == 1.0


@pytest.mark.parametrize("code, message, in_script", [
    ("x := y", "Variable not found: y", True),
    ("x := @y", "Variable not found: @y", True),
    ("x := x + 1", "The left operand of the operator [+] is not initialized", True),
    ("x = 1", "The blackboard entry [x] doesn't exist, yet.\nIf you want to create a new "
              "one, use the operator [:=] instead of [=]", True),
    ("x += 1", "The blackboard entry [x] doesn't exist, yet.\nIf you want to create a new "
               "one, use the operator [:=] instead of [=]", True),
    ("1 := 2", "Assignment left operand not a blackboard entry", True),
    ("x := -'a'", "Invalid operator for std::string", True),
    ("x := 2.5 & 1", "Binary operators are not allowed if one of the operands is not an "
                     "integer", True),
    ("x := 2 && 1", "Logic operators are not allowed if one of the operands is not "
                    "castable to bool", True),
    ("x := 'a' - 'b'", "Operation not permitted", True),
    ("x := 1 .. 2", "The right operand of the operator [:=] is not initialized", True),
    ("x := 'a'; x += 1", "This Assignment operator can't be used with a non-numeric type", True),
    ("x := 'a'; x -= 'b'", "Operator not supported for strings", True),
    ("i := 1; i := 2.5", "Error assigning a value to entry [i] with type [long]. \nThe right "
                         "operand has type [double] and can't be converted to [long]", True),
    ("x := 'abc' == 1", "Any failed string to number conversion", False),
    ("x := 'a' ? 1 : 2", "Any failed string to number conversion", False),
    ("x := 1; x += 0.5", "Invalid floating point to integer conversion", False),
    ("x := 1; x += 'a'", "Any::copyInto fails", False),
    ("x := 1; x := 'abc'", "Any failed string to number conversion", False),
    ("x := 9007199254740993 + 0", "Loss of precision when converting a large integer number "
                                  "to floating point:9007199254740993", False),
])
def test_runtime_errors_carry_btcpp_messages(code, message, in_script):
    error = error_of(code)
    assert error.message == message
    assert error.in_script is in_script


def test_unary_operators_give_doubles():
    env = run("a := -4; b := !0; c := ~5; d := ~2.5; e := !0.5; f := --4")
    assert typed(env.values()) == typed({"a": -4.0, "b": 1.0, "c": -6.0, "d": -3.0,
                                         "e": 0.0, "f": 4.0})


def test_logical_operators_evaluate_both_sides():
    # no short-circuit: the right side's error surfaces although the left decides
    assert error_of("x := 1 || y").message == "Variable not found: y"
    assert run("x := 0.5 && 1").values()["x"] == 1.0


def test_comparison_chains_and_tolerance():
    env = run("a := 1 < 2 < 3; b := 1 < 2 > 0 == 1; c := 1 == 1.00000001; "
              "d := 'a' < 'b'; e := 'true' == 1; g := ' 42x' == 42")
    assert env.values() == {"a": 1.0, "b": 0.0, "c": 1.0, "d": 1.0, "e": 1.0, "g": 1.0}


def test_chain_stops_at_the_first_false_comparison():
    assert run("x := 2 < 1 < y").values()["x"] == 0.0


def test_concatenation_and_string_plus():
    env = run("a := 'x' .. 1; b := 1.5 .. ''; c := 'p' + 'q'; d := 'n'; d += 1 .. ''")
    assert env.values() == {"a": "x1", "b": "1.500000", "c": "pq", "d": "n1"}


def test_division_by_zero_follows_ieee():
    env = run("a := 7 / 0; b := -7 / 0; c := 0 / 0")
    assert env.values()["a"] == math.inf and env.values()["b"] == -math.inf
    assert math.isnan(env.values()["c"])


def test_assignment_keeps_the_entry_type():
    env = run("i := 1; i := 2.0; i += 1; d := 1.0; d := 2")
    assert typed(env.values()) == typed({"i": 3, "d": 2.0})
    # a numeric string into a script-made number entry makes it a double
    assert typed(run("x := 1; x := '5'").values()) == typed({"x": 5.0})


def test_ternary_picks_a_branch_and_assignment_value():
    env = run("x := 1 ? y := 2 : 3; z := (w := 3) + 1")
    assert typed(env.values()) == typed({"x": 2, "y": 2, "z": 4.0, "w": 3})


def test_enums_come_before_keys_and_are_doubles():
    env = MappingEnvironment({"RUNNING": Entry(7)}, enums={"RUNNING": 1, "BLUE": 2})
    assert evaluate(parse_expression("RUNNING"), env) == 1.0
    assert evaluate(parse_expression("'BLUE' == 2"), env) == 1.0


def test_root_names_reach_the_root_environment():
    root = MappingEnvironment({"r": 5})
    child = MappingEnvironment(root=root)
    run("@r += 1; local := @r", child)
    assert root.values() == {"r": 6} and child.values() == {"local": 6}


def test_condition_casts_like_btcpp():
    assert evaluate_condition(parse_script("0.5"), MappingEnvironment()) is True
    for code, message in (("2", "Implicit casting to bool is not allowed"),
                          ("-1", "Value is negative and can't be converted to unsigned"),
                          ("'1'", "[Any::convert]: no known safe conversion between "
                                  "[std::string] and [bool]"),
                          ("1 .. 2", "Any::cast failed because it is empty")):
        with pytest.raises(ScriptRuntimeError) as caught:
            evaluate_condition(parse_script(code), MappingEnvironment())
        assert caught.value.message == message


def test_program_value_is_the_last_statement():
    assert evaluate(parse_script("a := 1; a + 1"), MappingEnvironment()) == 2.0
    assert evaluate(parse_script(""), MappingEnvironment()) is EMPTY


def test_assign_into_declared_entries_uses_the_converter():
    entry = Entry(1, "int", "int")
    assert assign("n", entry, "5") == Entry(5, "int", "int")
    with pytest.raises(ScriptRuntimeError, match=r"Can't convert string \[true\] to integer"):
        assign("n", entry, "true")
    flag = Entry(1, "bool", "bool")
    assert assign("b", flag, "true").value == 1
    with pytest.raises(ScriptRuntimeError, match="invalid bool conversion"):
        assign("b", flag, "3")


def test_deep_chains_evaluate_without_recursion():
    assert evaluate(parse_expression(" + ".join(["1"] * 5000)), MappingEnvironment()) == 5000.0
