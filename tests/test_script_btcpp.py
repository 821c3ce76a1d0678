"""Differential test: btverify's script evaluator against BehaviorTree.CPP 4.8.2.

Random scripts run in the real engine (behaviortreepy) as `<Script code=.../>` followed
by a `<ScriptCondition>`, and in `btverify.script.evaluate` on the same initial
blackboard. The outcome (status, or the exact error text) and the blackboard after the
tick must agree. Random token sequences must be accepted or rejected by both parsers.
"""

from __future__ import annotations

import math
from xml.sax.saxutils import quoteattr

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from btverify.script import ast
from btverify.script import (
    EMPTY, Entry, MappingEnvironment, ScriptRuntimeError, ScriptSyntaxError,
    evaluate, evaluate_condition, parse_script, unparse, write_from_outside,
)

from script_strategies import expressions, programs

bt = pytest.importorskip("behaviortreepy", reason="behaviortreepy (BT.CPP 4.8.2) is the oracle")

from btcpp_oracle import read_entry  # noqa: E402  (needs the binding)

INITIAL = {"a": ("int", 3), "f": ("double", 1.5), "s": ("std::string", "42"),
           "b": ("bool", True)}
"""The blackboard both engines start from: key -> (C++ type, value)."""

_SETTERS = {"int": "set_int", "double": "set_double", "std::string": "set_string",
            "bool": "set_bool"}



def run_engine(code: str, condition: str):
    """(outcome, blackboard) from BT.CPP; outcome is a status name, or the error text."""
    xml = ('<root BTCPP_format="4"><BehaviorTree ID="Main"><Sequence>'
           f'<Script code={quoteattr(code)}/><ScriptCondition code={quoteattr(condition)}/>'
           '</Sequence></BehaviorTree></root>')
    blackboard = bt.Blackboard.create()
    for key, (cpp_type, value) in INITIAL.items():
        getattr(blackboard, _SETTERS[cpp_type])(key, value)
    tree = bt.BehaviorTreeFactory().create_tree_from_text(xml, blackboard)
    try:
        outcome = bt.to_string(tree.tick_exactly_once())
    except Exception as error:
        outcome = str(error)
    return outcome, {key: read_entry(blackboard, key) for key in blackboard.get_keys()}


def _shown(value):
    """A btverify value as the binding would show it."""
    return None if value is EMPTY else value


def run_btverify(code: str, condition: str):
    env = MappingEnvironment({key: Entry(int(value) if cpp_type == "bool" else value,
                                         cpp_type, cpp_type)
                              for key, (cpp_type, value) in INITIAL.items()})
    try:
        evaluate(parse_script(code), env)
    except ScriptRuntimeError as error:
        outcome = error.engine_message(code)
    else:
        try:
            holds = evaluate_condition(parse_script(condition), env)
            outcome = "SUCCESS" if holds else "FAILURE"
        except ScriptRuntimeError as error:
            outcome = error.engine_message(condition)
    return outcome, {key: _shown(value) for key, value in env.values().items()}


def _same_blackboard(ours: dict, theirs: dict) -> bool:
    if ours.keys() != theirs.keys():
        return False
    for key, value in ours.items():
        other = theirs[key]
        if isinstance(value, float) and isinstance(other, float):
            if not (value == other or (math.isnan(value) and math.isnan(other))):
                return False
        elif type(value) is not type(other) or value != other:
            return False
    return True


def check(code: str, condition: str) -> None:
    theirs = run_engine(code, condition)
    ours = run_btverify(code, condition)
    assert ours[0] == theirs[0], f"outcome of {code!r} / {condition!r}"
    assert _same_blackboard(ours[1], theirs[1]), (
        f"blackboard after {code!r}: ours {ours[1]} BT.CPP {theirs[1]}")


@pytest.mark.parametrize("code", [
    "x := 1 .. 2", "a := '5'; f := '2'", "b := 'true'", "a += 0.5", "a := a + 0.0",
    "s := 3", "s += 1", "s += 'z'", "a += 'z'", "n := n + 1", "a = 1; z = 2",
    "n := 2 && 1", "n := 0.5 && 1", "n := ~2.5", "n := 'abc' == 1", "n := '' ? 1 : 2",
    "n := 7 / 0; m := 0 / 0", "n := 1 < 2 > 0 == 1", "n := 1.5 .. ''", "@a := 4; n := @a",
    "n := 9007199254740993 + 0", "n := 2.5 & 1", "n := (m := 3) + 1", "1 := 2",
    "f := 'abc'", "f := '2.5x'", "b := '3'", "b := 'True'", "a := 'abc'", "a := '5.5'",
    "a := 'true'", "b := 7", "b := b + 1", "n := 'a' ? 1 : 2", "n := '42' ? 1 : 2",
    "n := 1 - 2 + 3", "n := 12 / 3 * 2", "n := 1 - 2 * 3 - 4 / 2 - 1",
    "n := 0 + '' + (0 & 0.5)", "n := 1 | 2 ^ 3", "n := (1 - 2) - 3",
])
def test_known_corner_cases_agree(code):
    check(code, "true")


@settings(max_examples=250, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(programs, expressions)
def test_random_scripts_agree(program, condition):
    check(unparse(program), unparse(condition))


_TOKENS = ["a", "@a", "1", "2.5", "0x1F", "'q'", "true", "+", "-", "*", "/", "..", "&",
           "|", "^", "&&", "||", "!", "~", "==", "<", ">=", "?", ":", ":=", "=", "+=",
           "(", ")", ";", " "]


def _engine_accepts(code: str) -> bool:
    xml = (f'<root BTCPP_format="4"><BehaviorTree ID="Main"><Script code={quoteattr(code)}/>'
           '</BehaviorTree></root>')
    try:
        bt.BehaviorTreeFactory().create_tree_from_text(xml, bt.Blackboard.create())
    except Exception:
        return False
    return True


@settings(max_examples=300, deadline=None)
@given(st.lists(st.sampled_from(_TOKENS), min_size=1, max_size=7).map(" ".join))
def test_parsers_accept_the_same_scripts(code):
    try:
        parse_script(code)
        ours = True
    except ScriptSyntaxError:
        ours = False
    assert ours == _engine_accepts(code), code


_CPP_TYPE = {bool: "bool", int: "int", float: "double", str: "std::string"}
_OUTSIDE_VALUES = [1, 0, 5, 1.5, 2.0, True, False, "5", "abc", "2.5", "true", "x", ""]


def _setter(value):
    return _SETTERS[_CPP_TYPE[type(value)]]


_UNEXPLAINED = pytest.mark.xfail(
    strict=True, reason="known gap: BT.CPP refuses set<bool>(false) into an int entry "
                        "although it accepts set<bool>(true); rule not understood yet")


@pytest.mark.parametrize("first, second", [
    pytest.param(first, second, marks=_UNEXPLAINED)
    if type(first) is int and first == 1 and second is False else (first, second)
    for first in (1, 1.5, True, "text", "5") for second in _OUTSIDE_VALUES])
def test_outside_writes_agree(first, second):
    blackboard = bt.Blackboard.create()
    getattr(blackboard, _setter(first))("k", first)
    try:
        getattr(blackboard, _setter(second))("k", second)
        theirs_ok = True
    except Exception:
        theirs_ok = False
    theirs = read_entry(blackboard, "k")

    entry = write_from_outside("k", None, first, _CPP_TYPE[type(first)])
    try:
        entry = write_from_outside("k", entry, second, _CPP_TYPE[type(second)])
        ours_ok = True
    except ScriptRuntimeError:
        ours_ok = False
    ours = int(entry.value) if isinstance(entry.value, bool) else entry.value
    assert (ours_ok, type(ours), ours) == (theirs_ok, type(theirs), theirs)


_SPECIAL_DOUBLES = {"nan": "(0 / 0)", "inf": "(1 / 0)", "-inf": "(-1 / 0)", "zero": "0",
                    "one": "1.0", "minus_zero": "(-0.0)"}


@pytest.mark.parametrize("op", ast.COMPARISON_OPERATORS)
@pytest.mark.parametrize("left", sorted(_SPECIAL_DOUBLES))
@pytest.mark.parametrize("right", sorted(_SPECIAL_DOUBLES))
def test_comparisons_of_nan_and_infinities_agree(op, left, right):
    """BT.CPP's `a < b` is `!(a >= b)`: every ordering with a NaN holds; `inf == inf`
    fails (IsSame subtracts)."""
    check("n := 0", f"{_SPECIAL_DOUBLES[left]} {op} {_SPECIAL_DOUBLES[right]}")
