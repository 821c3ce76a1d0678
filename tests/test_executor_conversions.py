"""How BT.CPP 4.8.2 reads port literals and strings, on the executor and the real
engine (behaviortreepy): each test runs small trees in both and compares every step
(root result or error text, events, root blackboard) and the creation error.

The rules are `btverify.convert` (convertFromString, Switch's CheckStringEquality) and
`btverify.counts` (Parallel thresholds, Repeat/Retry counts); see their docstrings.
"""

from __future__ import annotations

import pytest

pytest.importorskip("behaviortreepy", reason="behaviortreepy (BT.CPP 4.8.2) is the oracle")

from btcpp_oracle import run_btcpp  # noqa: E402
from test_differential_btcpp import run_ours  # noqa: E402

LITERALS = (" 3", "+3", "1_0", "3abc", "3.0", "0x3", "1e1", "-2", "-0", "-1", "", "abc",
            "99999999999", "2147483647", "-3")
"""Integer port literals: blanks, signs, separators, trailing text, other bases."""


def agree(body: str, blackboard: dict | None = None, ticks: int = 2) -> dict:
    """Run `body` (the main tree) in both engines; assert they agree; BT.CPP's run."""
    xml = f'<root BTCPP_format="4"><BehaviorTree ID="Main">{body}</BehaviorTree></root>'
    case = {"xml": xml, "leaves": {}, "blackboard": dict(blackboard or {}), "ticks": ticks,
            "mode": "exactly_once", "halt": False}
    theirs = run_btcpp(xml, {}, ticks, blackboard=case["blackboard"])
    ours = run_ours(case)
    assert ours["create_error"] == theirs.create_error, body
    if theirs.create_error is None:
        seen = [(s["root"], s["error"], s["events"], s["blackboard"]) for s in ours["steps"]]
        real = [(s.root, s.error, s.events, s.blackboard) for s in theirs.steps]
        assert seen == real, body
    return {"create_error": theirs.create_error, "steps": theirs.steps}


@pytest.mark.parametrize("literal", LITERALS)
def test_integer_port_literals_are_read_as_from_chars(literal):
    agree(f'<Repeat num_cycles="{literal}"><Script code="x := x + 1"/></Repeat>', {"x": 0})
    agree(f'<RetryUntilSuccessful num_attempts="{literal}">'
          '<ScriptCondition code="x := x + 1; false"/></RetryUntilSuccessful>', {"x": 0})


@pytest.mark.parametrize("body", [
    '<Repeat num_cycles=" 3"><AlwaysSuccess/></Repeat>',
    '<Parallel success_count=" 1"><AlwaysSuccess/></Parallel>',
    '<RunOnce then_skip="yes"><AlwaysSuccess/></RunOnce>',
    '<Timeout msec="-5"><AlwaysSuccess/></Timeout>',
    '<Sleep msec="-5"/>',
    '<LoopInt queue="1;;2" value="{v}"><AlwaysSuccess/></LoopInt>',
    '<LoopBool queue="true;yes" value="{v}"><AlwaysSuccess/></LoopBool>',
])
def test_port_literals_the_engine_cannot_convert_stop_the_tree_at_creation(body):
    assert "can not be converted" in agree(body)["create_error"]


@pytest.mark.parametrize("body", [
    '<Sleep msec="0abc"/>',
    '<LoopInt queue="1;2;" value="{v}"><Script code="r := v"/></LoopInt>',
    '<LoopInt queue="1;2.5x;3" value="{v}"><Script code="r := v"/></LoopInt>',
    '<LoopString queue="a;;b" value="{v}"><Script code="r := v"/></LoopString>',
    '<RunOnce then_skip="True"><AlwaysSuccess/></RunOnce>',
])
def test_port_literals_with_trailing_text_or_empty_items_run_as_the_engine_reads_them(body):
    assert agree(body, ticks=3)["create_error"] is None


@pytest.mark.parametrize("count", ["-2", "-5"])
def test_negative_repeat_and_retry_counts_other_than_minus_one_run_no_cycle(count):
    run = agree(f'<Repeat num_cycles="{count}"><Script code="x := x + 1"/></Repeat>', {"x": 0})
    assert [s.root for s in run["steps"]] == ["SUCCESS", "SUCCESS"]
    run = agree(f'<RetryUntilSuccessful num_attempts="{count}">'
                '<Script code="x := x + 1"/></RetryUntilSuccessful>', {"x": 0})
    assert [s.root for s in run["steps"]] == ["FAILURE", "FAILURE"]


@pytest.mark.parametrize("port,value", [("failure_count", "-4"), ("success_count", "-4"),
                                        ("failure_count", "-3"), ("success_count", "0")])
def test_parallel_thresholds_below_minus_children_are_clamped_to_zero(port, value):
    agree(f'<Parallel {port}="{value}"><ScriptCondition code="false"/>'
          '<Script code="r := 1"/></Parallel>')
    agree(f'<ParallelAll max_failures="{value}"><ScriptCondition code="false"/>'
          '<Script code="r := 1"/></ParallelAll>')


SWITCH_PAIRS = [(" 1", "1"), ("+1", "1"), ("01", "1"), ("1.0", "1"), ("10", "1e1"),
                ("-0", "0"), ("1abc", "1"), ("2.9", "2"), ("2 ", "2"), (".5", "0.5"),
                ("X", "x"), ("x ", "x"), ("0x10", "16"), ("0x1p3", "8"), ("nan", "NaN"),
                ("inf", "INF"), ("1e400", "1e400x"), ("4294967297", "1"), ("1e-310", "0"),
                ("0x1p-1074", "0"), ("1.0000001", "1"), ("", "0"), ("true", "1")]
"""(variable, case): equal strings, stoi-equal, stod-equal within FLT_EPSILON, or not."""


@pytest.mark.parametrize("variable,case", SWITCH_PAIRS)
def test_switch_cases_match_as_strings_then_integers_then_reals(variable, case):
    agree(f'<Switch2 variable="{{s}}" case_1="{case}" case_2="zzz"><Script code="r := 1"/>'
          '<Script code="r := 2"/><Script code="r := 3"/></Switch2>', {"s": variable}, ticks=1)


@pytest.mark.parametrize("text", ["1e1", " 5", "+5", "5abc", "0x5", "-0", "abc",
                                  "99999999999", "2.9"])
def test_strings_stored_into_typed_entries_are_converted_as_the_engine_does(text):
    agree(f'<SetBlackboard output_key="x" value="{text}"/>', {"x": 0})
    agree(f'<Script code="x := \'{text}\'"/>', {"x": 0})
    agree(f'<Script code="f := \'{text}\'"/>', {"f": 1.5})
    agree(f'<Script code="b := \'{text}\'"/>', {"b": True})


def test_sequence_with_memory_returns_skipped_again_when_re_ticked_after_skipping():
    """Returning SKIPPED leaves it RUNNING; BT.CPP resets `skipped_count_` at the end of
    each pass, so the next all-skipped pass is SKIPPED again and the Parallel waits."""
    run = agree('<Parallel success_count="2" failure_count="2"><SequenceWithMemory>'
                '<AlwaysSuccess _skipIf="true"/></SequenceWithMemory>'
                '<Script code="r := 1"/></Parallel>', {"x": 0}, ticks=3)
    assert [s.root for s in run["steps"]] == ["RUNNING"] * 3


@pytest.mark.parametrize("before,blackboard", [
    ("", {"s": "a"}), ("<Script code=\"s := 'z'\"/>", {}), ("", {"x": 1}),
    ("<Script code=\"x := 1\"/>", {}), ('<WasEntryUpdated entry="{s}"/>', {}),
    ("<Script code=\"t := 'z'\"/><SetBlackboard output_key=\"s\" value=\"{t}\"/>", {}),
])
@pytest.mark.parametrize("value", ["b", "7", "{s}", "{x}"])
def test_set_blackboard_writes_with_the_stored_type_of_the_entry(before, blackboard, value):
    """SetBlackboard is `set<BT::Any>`: a string into an AnyTypeAllowed entry (set from
    outside or by a script) leaves no value, the next one throws; a script's long into
    an int entry throws; a typed entry converts."""
    for key in ("s", "x", "n"):
        agree(f'<Sequence>{before}<SetBlackboard output_key="{key}" value="{value}"/>'
              f'<SetBlackboard output_key="{key}" value="{value}"/>'
              f'<Switch2 variable="{{{key}}}" case_1="b" case_2="7"><Script code="r := 1"/>'
              '<Script code="r := 2"/><Script code="r := 3"/></Switch2></Sequence>',
              blackboard, ticks=1)


def test_a_scripts_long_copied_into_an_int_entry_is_a_type_error():
    run = agree('<Sequence><Script code="u := 5"/><SetBlackboard output_key="x" '
                'value="{u}"/></Sequence>', {"x": 0}, ticks=1)
    assert "once declared, the type of a port shall not change" in run["steps"][0].error
