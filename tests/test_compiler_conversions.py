"""The compiler reads port literals, counts and Switch cases with the executor's rules
(`btverify.convert`, `btverify.counts`): each test compiles a small tree, checks what
the system says, and that the executor agrees tick by tick (`run`, from
`test_compiler_entries`); a literal BT.CPP refuses at creation is an `InputError`
with the engine's message."""

from __future__ import annotations

import dataclasses
import random

import pytest

from btverify.compiler import compile_tree
from btverify.compiler.variables import NodeReturned
from btverify.errors import InputError
from btverify.spec.model import EnumDomain
from test_compiler_entries import returned, run, tree_of
from test_ts_vs_executor import ConcreteSystem, run_case
from ts_strategies import environment


@pytest.mark.parametrize("count", ["-2", "-7"])
def test_negative_repeat_counts_other_than_minus_one_run_no_cycle(tmp_path, count):
    comp, states, endings = run(tmp_path, f"""
    <Repeat num_cycles="{count}"><Script name="body" code="i0 := i0 + 1"/></Repeat>""",
                                ticks=2)
    assert [returned(comp, s) for s in states] == ["SUCCESS", "SUCCESS"]
    assert [returned(comp, s, "body") for s in states] == ["NONE", "NONE"]
    assert endings == {"end"}


def test_negative_retry_counts_other_than_minus_one_run_no_attempt(tmp_path):
    comp, states, endings = run(tmp_path, """
    <RetryUntilSuccessful num_attempts="-2"><AlwaysSuccess name="body"/>
    </RetryUntilSuccessful>""", ticks=2)
    assert [returned(comp, s) for s in states] == ["FAILURE", "FAILURE"]
    assert endings == {"end"}


def test_repeat_minus_one_still_loops_forever(tmp_path):
    comp, states, endings = run(tmp_path, """
    <Repeat num_cycles="-1"><Script code="i0 := 1"/></Repeat>""", ticks=2)
    assert [returned(comp, s) for s in states] == ["RUNNING", "RUNNING"]
    assert endings == {"end"}


@pytest.mark.parametrize("literal,cycles", [("1_0", 1), ("3abc", 3), ("3.0", 3), ("0x3", 0),
                                            ("1e1", 1), ("-0", 0)])
def test_integer_port_literals_are_read_as_from_chars(tmp_path, literal, cycles):
    comp, states, endings = run(tmp_path, f"""
    <Repeat num_cycles="{literal}"><Script code="i0 := i0 + 1"/></Repeat>""", ticks=1)
    assert states[0].get("bb.i0", 0) == min(cycles, 1)
    assert returned(comp, states[0]) == ("RUNNING" if cycles > 1 else "SUCCESS")
    assert endings == {"end"}


@pytest.mark.parametrize("body", [
    '<Repeat num_cycles=" 3"><AlwaysSuccess/></Repeat>',
    '<Repeat num_cycles="+3"><AlwaysSuccess/></Repeat>',
    '<Parallel success_count=" 1"><AlwaysSuccess/></Parallel>',
    '<Timeout msec="-5"><AlwaysSuccess/></Timeout>',
    '<Sleep msec="-5"/>',
    '<LoopInt queue="1;;2" value="{i1}"><AlwaysSuccess/></LoopInt>',
])
def test_port_literals_the_engine_cannot_convert_are_refused(tmp_path, body):
    tree = tree_of(tmp_path, body)
    with pytest.raises(InputError, match="can not be converted") as raised:
        compile_tree(tree, environment({}))
    assert "refuses to create" in raised.value.hint


def test_parallel_threshold_below_minus_children_is_clamped_to_zero(tmp_path):
    """failure_count=-4 with 2 children is 0: the first completed child decides."""
    comp, states, endings = run(tmp_path, """
    <Parallel failure_count="-4">
      <ScriptCondition code="false"/>
      <Script name="second" code="i0 := 1"/>
    </Parallel>""", ticks=2)
    assert [returned(comp, s) for s in states] == ["FAILURE", "FAILURE"]
    assert returned(comp, states[0], "second") == "NONE"
    assert endings == {"end"}


def run_with_strings(tmp_path, main: str, strings: tuple[str, ...], ticks: int = 1):
    """`run`, with `s0` a closed domain of `strings` starting at the first one."""
    tree = tree_of(tmp_path, main)
    base = environment({})
    env = dataclasses.replace(
        base, blackboard={**base.blackboard, "s0": strings[0]},
        blackboard_domains={**base.blackboard_domains, "s0": EnumDomain(strings, open=False)})
    comp = compile_tree(tree, env, [NodeReturned(inst.uid) for inst in tree.nodes])
    concrete = ConcreteSystem(comp.system, comp.context.constraints)
    state, states = concrete.initial(), []
    for _ in range(ticks):
        state = concrete.step(state, random.Random(0))[0]
        states.append(state)
    endings = {run_case(tree, env, [seed] * ticks) for seed in range(3)}
    return comp, states, endings


@pytest.mark.parametrize("stored,case,selected", [
    ("01", "1", "one"), ("1", " 1", "one"), ("1.0", "1", "one"), ("10", "1e1", "one"),
    ("-0", "0", "one"), ("1abc", "1", "one"), ("0x10", "16", "one"), ("1", "2", "default"),
    ("x", "X", "default"), ("nan", "nan", "one"), ("inf", "INF", "default"),
])
def test_switch_cases_match_as_strings_then_integers_then_reals(tmp_path, stored, case,
                                                               selected):
    comp, states, endings = run_with_strings(tmp_path, f"""
    <Switch2 variable="{{s0}}" case_1="{case}" case_2="zzz">
      <AlwaysSuccess name="one"/>
      <AlwaysSuccess name="two"/>
      <AlwaysSuccess name="default"/>
    </Switch2>""", (stored, "zzz"))
    assert returned(comp, states[0], selected) == "SUCCESS"
    assert endings == {"end"}


def test_switch_on_an_int_entry_matches_its_decimal_text(tmp_path):
    comp, states, endings = run(tmp_path, """
    <Sequence>
      <Script code="i1 := 3"/>
      <Switch2 variable="{i1}" case_1="3.0" case_2="03">
        <AlwaysSuccess name="one"/>
        <AlwaysSuccess name="two"/>
        <AlwaysSuccess name="default"/>
      </Switch2>
    </Sequence>""", ticks=1)
    assert returned(comp, states[0], "one") == "SUCCESS"
    assert endings == {"end"}


@pytest.mark.parametrize("body", [
    '<RunOnce then_skip="yes"><AlwaysSuccess/></RunOnce>',
    '<LoopBool queue="true;yes" value="{b0}"><AlwaysSuccess/></LoopBool>',
    '<Delay delay_msec="-1"><AlwaysSuccess/></Delay>',
])
def test_every_port_literal_the_engine_cannot_convert_is_refused(tmp_path, body):
    """The same creation check as the executor's (`btverify.compiler.literals`)."""
    tree = tree_of(tmp_path, body)
    with pytest.raises(InputError, match="can not be converted") as raised:
        compile_tree(tree, environment({}))
    assert raised.value.location.line > 0


@pytest.mark.parametrize("then_skip,second", [("True", "SKIPPED"), ("0", "SUCCESS")])
def test_run_once_reads_then_skip_as_convert_from_string(tmp_path, then_skip, second):
    comp, states, endings = run(tmp_path, f"""
    <RunOnce then_skip="{then_skip}"><AlwaysSuccess/></RunOnce>""", ticks=2)
    assert [returned(comp, s) for s in states] == ["SUCCESS", second]
    assert endings == {"end"}
