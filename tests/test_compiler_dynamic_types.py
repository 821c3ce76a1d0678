"""BT.CPP's dynamic types in the compiled system, against the executor tick by tick
(`run_case`): strings compared with numbers and bools, strings and integers used as
conditions (their run-time errors included), and the C++ type each entry holds
(`btverify.compiler.entries`, `btverify.compiler.stores`, `btverify.compiler.dynamic`).
Every rule here was checked on the real engine by `tests/test_executor_conversions.py`
and `tests/test_script_btcpp.py`."""

from __future__ import annotations

import dataclasses
import random

import pytest

from btverify.compiler import compile_tree
from btverify.compiler.variables import NodeReturned
from btverify.errors import InputError
from btverify.spec.model import EnumDomain
from test_compiler_entries import returned, tree_of
from test_ts_vs_executor import ConcreteSystem, run_case
from ts_strategies import environment

STRINGS = ("a", "42", " 7", "true", "1e1", "1.5", "")


def run_env(tmp_path, main: str, s0: str, *subtrees: str, ticks: int = 1):
    """States of the system along a path and how the executor's runs ended, with `s0`
    a closed domain of `STRINGS` starting at `s0`."""
    tree = tree_of(tmp_path, main, *subtrees)
    base = environment({})
    env = dataclasses.replace(
        base, blackboard={**base.blackboard, "s0": s0},
        blackboard_domains={**base.blackboard_domains, "s0": EnumDomain(STRINGS, open=False)})
    comp = compile_tree(tree, env, [NodeReturned(inst.uid) for inst in tree.nodes])
    concrete = ConcreteSystem(comp.system, comp.context.constraints)
    state, states = concrete.initial(), []
    for _ in range(ticks):
        state = concrete.step(state, random.Random(0))[0]
        states.append(state)
    endings = {run_case(tree, env, [seed] * ticks) for seed in range(3)}
    return comp, states, endings


CONDITIONS = ["s0 == 42", "s0 != 42", "s0 &lt; 5", "s0 &gt;= 5", "s0 &lt; '5'", "s0 &gt; 'a'",
              "s0 == i0", "s0 == true", "s0 != false", "s0", "!s0", "s0 ? true : false",
              "(s0 == 42) &amp;&amp; true"]


@pytest.mark.parametrize("stored", STRINGS)
@pytest.mark.parametrize("condition", CONDITIONS)
def test_strings_compared_with_numbers_and_used_as_conditions_agree(tmp_path, stored,
                                                                   condition):
    comp, states, endings = run_env(tmp_path, f'<ScriptCondition code="{condition}"/>', stored)
    assert len(endings) == 1
    assert states[0].get("error", False) == (endings == {"error"})


@pytest.mark.parametrize("script,ending", [
    ("i0 := 1", "end"), ("i0 := 2", "error"), ("i1 := 3 - 2", "end"),
    ("i1 := i0 + 2", "end"), ("i1 := 2", "error"), ("i1 := 2; i1 := i1 - 1", "end"),
])
def test_an_integer_condition_is_refused_unless_zero_or_one_a_double_is_not(
        tmp_path, script, ending):
    key = script.split()[0]
    comp, states, endings = run_env(
        tmp_path, f'<Sequence><Script code="{script}"/><ScriptCondition code="{key}"/>'
                  '</Sequence>', "a")
    assert endings == {ending}
    assert states[0].get("error", False) == (ending == "error")


def test_a_string_set_into_an_entry_written_from_outside_leaves_it_without_value(tmp_path):
    comp, states, endings = run_env(tmp_path, """
    <Sequence>
      <SetBlackboard output_key="s0" value="42"/>
      <Switch2 variable="{s0}" case_1="42" case_2="a">
        <AlwaysSuccess name="one"/><AlwaysSuccess name="two"/><AlwaysSuccess name="default"/>
      </Switch2>
    </Sequence>""", "a")
    assert states[0]["presence.s0"] == "empty"
    assert returned(comp, states[0], "default") == "SUCCESS"
    assert endings == {"end"}


def test_a_second_string_set_into_that_entry_throws(tmp_path):
    comp, states, endings = run_env(tmp_path, """
    <Sequence>
      <SetBlackboard output_key="s0" value="42"/>
      <SetBlackboard output_key="s0" value="a"/>
    </Sequence>""", "a")
    assert states[0]["error"] is True
    assert endings == {"error"}


@pytest.mark.parametrize("script,ending", [("u0 := 0", "error"), ("u0 := i0", "end"),
                                           ("u0 := i0 + 1", "error")])
def test_copying_a_value_into_an_int_entry_needs_the_same_cpp_type(tmp_path, script, ending):
    """i0 is an int from outside; a script's long (or double) copied into it by
    SetBlackboard throws, a copy of an int does not."""
    comp, states, endings = run_env(tmp_path, f"""
    <Sequence>
      <Script code="{script}"/>
      <SetBlackboard output_key="i0" value="{{u0}}"/>
    </Sequence>""", "a")
    assert endings == {ending}
    assert states[0].get("error", False) == (ending == "error")


def test_copying_a_long_through_a_subtree_remapping_into_an_int_entry_throws(tmp_path):
    comp, states, endings = run_env(
        tmp_path,
        '<Sequence><Script code="u0 := 0"/><SubTree ID="Sub0" i0="{i0}" i1="{u0}"/></Sequence>',
        "a", '<SetBlackboard output_key="i0" value="{i1}"/>')
    assert states[0]["error"] is True
    assert endings == {"error"}


@pytest.mark.parametrize("text,ending", [("5", "end"), ("1e1", "end"), (" 5", "error"),
                                         ("+5", "error"), ("5abc", "end"), ("0x5", "end"),
                                         ("abc", "error")])
def test_a_string_stored_into_an_int_entry_is_read_as_from_chars(tmp_path, text, ending):
    comp, states, endings = run_env(tmp_path, f"""
    <Sequence>
      <Script code="i0 := '{text}'"/>
      <SetBlackboard output_key="i0" value="{text}"/>
    </Sequence>""", "a")
    assert endings == {ending}
    if ending == "end":
        assert states[0]["bb.i0"] == int(text[0])


def test_set_blackboard_copying_an_untyped_entry_onto_itself_succeeds_and_empties_it(tmp_path):
    """The source held a value when SetBlackboard looked, so it returns SUCCESS; the
    write then went through parseString of an AnyTypeAllowed entry: no value."""
    comp, states, endings = run_env(tmp_path, '<SetBlackboard output_key="s0" value="{s0}"/>',
                                    "a")
    assert returned(comp, states[0]) == "SUCCESS"
    assert states[0]["presence.s0"] == "empty"
    assert endings == {"end"}


def test_an_integer_other_than_zero_or_one_stored_into_a_bool_entry_leaves_its_domain(tmp_path):
    """BT.CPP keeps the integer 2 in a bool entry (docs/semantics/SEMANTICS.md §9); the spec's Bool domain
    cannot hold it: the abstraction's range error, never a silent `true`."""
    comp, states, endings = run_env(tmp_path, '<Script code="b0 := 2"/>', "a")
    assert endings == {"range"}
    comp, states, endings = run_env(tmp_path, '<Script code="b0 := 1"/>', "a")
    assert states[0]["bb.b0"] is True and endings == {"end"}


@pytest.mark.parametrize("code", ["0 &lt; 0 / 0", "i0 &gt;= 1.5", "i0 / 2 == 0"])
def test_reals_and_division_are_refused_so_nan_never_reaches_a_comparison(tmp_path, code):
    """The compiler has no reals: a script that could make a NaN or an infinity (whose
    comparisons the executor follows, `test_script_btcpp`) is refused, never
    approximated."""
    tree = tree_of(tmp_path, f'<ScriptCondition code="{code}"/>')
    with pytest.raises(InputError, match="not supported"):
        compile_tree(tree, environment({}))
