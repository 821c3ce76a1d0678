"""Differential test: the reference executor against the real BehaviorTree.CPP 4.8.2.

Hypothesis generates random trees over every builtin node the executor models (except
the wall-clock ones with non-zero times, whose outcome depends on real time: `Sleep` and
`Timeout` appear with msec=0, `Delay` not at all), with port literals BT.CPP reads in
its own way (" 3", "+3", "1_0", "3abc", "0x3", "1e1", "-2", thresholds below -children,
Switch cases " 1" / "1.0" / "01", Loop items "1;;2"), scripts mixing types, NaN, strings
stored into int entries, with pre/post-condition scripts, a
SubTree with remapping or `_autoremap`, scripted custom leaves of the three kinds, and a
random number of steps in either tick mode, optionally followed by `halt_tree()`. Both
engines run them (the real one through `tests/btcpp_oracle.py`); per step the root
result or the exception text, every status change and leaf callback in order, and the
root blackboard must be the same.
"""

from __future__ import annotations

import os
import tempfile
from xml.sax.saxutils import quoteattr

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from btverify.executor import Callback, Clock, Executor, StatusChange, scripted_leaves
from btverify.executor.blackboard import Blackboard
from btverify.expand import expand
from btverify.loader import load
from btverify.scenario import render_blackboard

pytest.importorskip("behaviortreepy",
                    reason="behaviortreepy (the BT.CPP 4.8.2 binding) is the oracle")
from btcpp_oracle import run_btcpp  # noqa: E402  (needs behaviortreepy)

STATUSES = st.sampled_from(["SUCCESS", "FAILURE"])
INT_KEYS = ("x", "y", "z", "h", "v")
SCRIPTS = ("x := x + 1", "y := x * 2", "x += 1; y := y - 1", "z := (x > 1) ? 5 : 7",
           "s := 'a' .. x", "y := x / 2", "x := 0", "q := q + 1", "x := 'text'",
           "y := x .. 1", "x := '1e1'", "y := ' 5'", "u := 5", "u := x + 0.5",
           "n := 0 / 0 < 1")
CONDITIONS = ("x < 3", "x >= 1", "y == 2", "x > 0 && y < 4", "x != 2", "true", "false",
              "0 < 0 / 0", "x >= 1 / 0", "mode == 1", "mode < '2'", "mode", "x")
"""Some conditions compare a string with a number, use a string or an integer as a
condition, or meet NaN and infinity: BT.CPP's dynamic rules and their errors."""
POST = ("z := 5", "h := 1", "r := 'done'")
"""Post-condition scripts that cannot fail: BT.CPP halts the tree again when it is
destroyed, and a throwing `_onHalted` there aborts the whole process."""


@st.composite
def leaf(draw):
    choice = draw(st.sampled_from([
        "Cond", "Act", "Job", "Job", "AlwaysSuccess", "AlwaysFailure", "Script",
        "ScriptCondition", "SetBlackboard", "UnsetBlackboard", "WasEntryUpdated", "Sleep"]))
    attrs: dict[str, str] = {}
    if choice == "Script":
        attrs["code"] = draw(st.sampled_from(SCRIPTS))
    elif choice == "ScriptCondition":
        attrs["code"] = draw(st.sampled_from(CONDITIONS))
    elif choice == "SetBlackboard":
        attrs.update(draw(st.sampled_from([
            {"output_key": "y", "value": "{x}"}, {"output_key": "w", "value": "5"},
            {"output_key": "x", "value": "1e1"}, {"output_key": "x", "value": " 5"},
            {"output_key": "x", "value": "5abc"}, {"output_key": "mode", "value": "2"},
            {"output_key": "x", "value": "{u}"}, {"output_key": "y", "value": "{mode}"}])))
    elif choice == "UnsetBlackboard":
        attrs["key"] = draw(st.sampled_from(["y", "w"]))
    elif choice == "WasEntryUpdated":
        attrs["entry"] = draw(st.sampled_from(["x", "y", "{z}"]))
    elif choice == "Sleep":
        attrs["msec"] = "0"
    return (choice, attrs, [])


DECORATORS = {
    "Inverter": [{}], "ForceSuccess": [{}], "ForceFailure": [{}],
    "KeepRunningUntilFailure": [{}],
    "Repeat": [{"num_cycles": n} for n in ("0", "1", "2", "3", "-2", "1_0", "3abc", "0x3",
                                           "1e1", "-0", " 3", "+3")],
    "RetryUntilSuccessful": [{"num_attempts": n} for n in ("1", "2", "3", "-2", "-0", "2.0",
                                                          "1e1", "+3")],
    "RunOnce": [{}, {"then_skip": "false"}, {"then_skip": "True"}, {"then_skip": "yes"}],
    "Precondition": [{"if": c, "else": e} for c in ("x < 3", "y == 0")
                     for e in ("FAILURE", "SUCCESS", "SKIPPED")],
    "SkipUnlessUpdated": [{"entry": "x"}, {"entry": "{y}"}],
    "WaitValueUpdate": [{"entry": "x"}],
    "LoopInt": [{"queue": "1;2", "value": "{v}"}, {"queue": "3", "value": "{v}",
                                                   "if_empty": "FAILURE"},
                {"queue": "1;;2", "value": "{v}"}, {"queue": "2x;1;", "value": "{v}"}],
    "LoopString": [{"queue": "a;b", "value": "{t}"}],
    "LoopDouble": [{"queue": "0.5;1.5", "value": "{d}"}, {"queue": "1e1;0x1p1", "value": "{d}"}],
    "LoopBool": [{"queue": "true;false", "value": "{b}"}],
    "Timeout": [{"msec": "0"}],
}

CONTROLS = {
    "Sequence": [{}], "Fallback": [{}], "AsyncSequence": [{}], "AsyncFallback": [{}],
    "ReactiveSequence": [{}], "ReactiveFallback": [{}], "SequenceWithMemory": [{}],
    "Parallel": [{}, {"success_count": "1"}, {"success_count": "2", "failure_count": "2"},
                 {"failure_count": "-1"}, {"failure_count": "-4"}, {"success_count": "-5"},
                 {"failure_count": "0"}, {"success_count": " 1"}],
    "ParallelAll": [{}, {"max_failures": "2"}, {"max_failures": "-1"}, {"max_failures": "-4"},
                    {"max_failures": "0"}],
}
SWITCH_CASES = ("1", " 1", "1.0", "01", "1e0", "0x1", "-0")
"""Case literals that match `mode` as strings, as `std::stoi` or as `std::stod` reads them."""
FIXED_ARITY = {"IfThenElse": (2, 3), "WhileDoElse": (2, 3), "Switch2": (3, 3),
               "Switch3": (4, 4)}


def node(depth: int):
    if depth == 0:
        return leaf()
    return st.one_of(leaf(), decorator(depth), control(depth))


@st.composite
def decorator(draw, depth):
    tag = draw(st.sampled_from(sorted(DECORATORS)))
    return (tag, dict(draw(st.sampled_from(DECORATORS[tag]))), [draw(node(depth - 1))])


@st.composite
def control(draw, depth):
    tag = draw(st.sampled_from(sorted(CONTROLS) + sorted(FIXED_ARITY)))
    if tag in FIXED_ARITY:
        low, high = FIXED_ARITY[tag]
        count = draw(st.integers(low, high))
        attrs = {}
        if tag.startswith("Switch"):
            attrs = {"variable": "{mode}", "case_1": draw(st.sampled_from(SWITCH_CASES)),
                     "case_2": "2", "case_3": " 3"}
            if tag == "Switch2":
                del attrs["case_3"]
    else:
        count = draw(st.integers(1, 3))
        attrs = dict(draw(st.sampled_from(CONTROLS[tag])))
    return (tag, attrs, [draw(node(depth - 1)) for _ in range(count)])


@st.composite
def with_conditions(draw, tree):
    """Add pre/post-condition attributes to some nodes, in place (returns the tree)."""
    tag, attrs, children = tree
    if draw(st.integers(0, 5)) == 0:
        attribute = draw(st.sampled_from(["_skipIf", "_failureIf", "_successIf", "_while"]))
        attrs[attribute] = draw(st.sampled_from(CONDITIONS))
    if draw(st.integers(0, 5)) == 0:
        attribute = draw(st.sampled_from(["_onSuccess", "_onFailure", "_post", "_onHalted"]))
        attrs[attribute] = draw(st.sampled_from(POST))
    for child in children:
        draw(with_conditions(child))
    return tree


def render(tree, names, subtree_call) -> str:
    tag, attrs, children = tree
    if tag == "SUBTREE":
        return subtree_call + "\n"
    names.append(f"n{len(names) + 1}")
    text = "".join(f" {key}={quoteattr(value)}" for key, value in attrs.items())
    if not children:
        return f'<{tag} name="{names[-1]}"{text}/>\n'
    inner = "".join(render(child, names, subtree_call) for child in children)
    return f'<{tag} name="{names[-1]}"{text}>\n{inner}</{tag}>\n'


def attach_subtree(tree, where: int):
    """Replace the `where`-th leaf (pre-order) by a SubTree call."""
    counter = [0]

    def visit(node):
        tag, attrs, children = node
        if not children and tag not in CONTROLS and tag not in FIXED_ARITY:
            counter[0] += 1
            if counter[0] == where:
                return ("SUBTREE", {}, [])
        return (tag, attrs, [visit(child) for child in children])
    return visit(tree)


@st.composite
def scenarios(draw):
    main = draw(with_conditions(draw(node(3))))
    sub = draw(with_conditions(draw(node(2))))
    use_subtree = draw(st.booleans())
    if use_subtree:
        main = attach_subtree(main, draw(st.integers(1, 4)))
    call = draw(st.sampled_from(['<SubTree ID="Sub" name="sub" x="{x}" y="{y}"/>',
                                 '<SubTree ID="Sub" name="sub" _autoremap="true"/>',
                                 '<SubTree ID="Sub" name="sub" x="{x}" v="7"/>']))
    names: list[str] = []
    body = render(main, names, call)
    xml = ('<root BTCPP_format="4" main_tree_to_execute="Main">\n'
           f'<BehaviorTree ID="Main">\n{body}</BehaviorTree>\n')
    if use_subtree and call in body:
        xml += f'<BehaviorTree ID="Sub">\n{render(sub, names, call)}</BehaviorTree>\n'
    xml += "</root>\n"
    instances = {}
    for name in names:
        instances[name] = {
            "results": draw(st.lists(STATUSES, min_size=1, max_size=4)),
            "episodes": draw(st.lists(st.fixed_dictionaries(
                {"running": st.integers(0, 2), "result": STATUSES}), min_size=1, max_size=3)),
        }
    writes = st.one_of(st.none(), st.fixed_dictionaries({"x": st.integers(0, 4)}))
    leaves = {
        "Cond": {"kind": "condition", "results": ["SUCCESS"],
                 "instances": {n: {"results": i["results"]} for n, i in instances.items()}},
        "Act": {"kind": "sync_action", "results": ["SUCCESS"],
                "instances": {n: {"results": [
                    {"status": s, "set": draw(writes)} for s in i["results"]]}
                    for n, i in instances.items()}},
        "Job": {"kind": "stateful_action", "episodes": [{"running": 1, "result": "SUCCESS"}],
                "instances": {n: {"episodes": i["episodes"]} for n, i in instances.items()}},
    }
    for spec in leaves.values():
        for override in spec["instances"].values():
            for item in override.get("results", ()):
                if isinstance(item, dict) and item["set"] is None:
                    del item["set"]
    blackboard = {"x": draw(st.integers(0, 3)), "y": 0, "z": 0, "h": 0, "v": 0,
                  "mode": draw(st.sampled_from(["1", "2", "3", "01", " 2", "3.0", "1e0", "x"]))}
    return {"xml": xml, "leaves": leaves, "blackboard": blackboard,
            "ticks": draw(st.integers(1, 8)),
            "mode": draw(st.sampled_from(["exactly_once", "once"])),
            "halt": draw(st.booleans())}


def run_ours(case) -> dict:
    handle, path = tempfile.mkstemp(suffix=".xml")
    with os.fdopen(handle, "w") as out:
        out.write(case["xml"])
    try:
        board = Blackboard()
        for key, value in case["blackboard"].items():
            board.set(key, value)
        tree = expand(load(path, force_version=4))
        executor = Executor(tree, scripted_leaves(case["leaves"]), Clock(), board)
    except Exception as error:  # CreationError: compared with BT.CPP's
        return {"create_error": getattr(error, "message", str(error)), "steps": []}
    finally:
        os.remove(path)

    def name(uid):
        return executor.node(uid).name

    def events(record):
        out = []
        for event in record.events:
            if isinstance(event, StatusChange):
                out.append(f"{name(event.uid)} {event.old.value}->{event.new.value}")
            elif isinstance(event, Callback):
                result = f"={event.result.value}" if event.result is not None else ""
                out.append(f"{name(event.uid)} {event.name}(){result}")
        return out

    steps = []
    for _ in range(case["ticks"]):
        record = executor.tick(case["mode"])
        steps.append({"root": record.root.value if record.root else None,
                      "error": record.error.message if record.error else None,
                      "events": events(record),
                      "blackboard": render_blackboard(record.blackboard)})
        if record.error:
            break
    halt = None
    if case["halt"] and not steps[-1]["error"]:
        record = executor.halt()
        halt = {"events": events(record), "blackboard": render_blackboard(record.blackboard)}
    return {"create_error": None, "steps": steps, "halt": halt}


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scenarios())
def test_executor_agrees_with_btcpp(case):
    theirs = run_btcpp(case["xml"], case["leaves"], case["ticks"], case["mode"],
                       case["blackboard"], case["halt"])
    ours = run_ours(case)
    assert ours["create_error"] == theirs.create_error, case["xml"]
    if theirs.create_error is not None:
        return
    assert len(ours["steps"]) == len(theirs.steps), case["xml"]
    for index, (mine, real) in enumerate(zip(ours["steps"], theirs.steps), start=1):
        assert mine["error"] == real.error, (index, case["xml"])
        assert mine["root"] == real.root, (index, case["xml"])
        assert mine["events"] == real.events, (index, case["xml"])
        assert mine["blackboard"] == real.blackboard, (index, case["xml"])
    if theirs.halt is not None:
        assert ours["halt"]["events"] == theirs.halt.events, case["xml"]
        assert ours["halt"]["blackboard"] == theirs.halt.blackboard, case["xml"]
