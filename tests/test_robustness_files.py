"""Hostile scenario and trace files, and file names that are not files: `run`, `show` and
`replay` answer each with exit code 2 and an error placed in the file, never a traceback.

Traces are written by `check --trace-dir` on a small tree, then tampered with field by
field; scenarios start from a valid one. Hypothesis replaces any value of either with a
random JSON value.
"""

from __future__ import annotations

import contextlib
import copy
import io
import json
import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from btverify import userfile
from btverify.cli import main

DATA = Path(__file__).resolve().parent / "data" / "robustness"
TREE = DATA / "patrol.xml"
SPEC = DATA / "patrol.toml"
EXIT_INPUT_ERROR = 2

SCENARIO = {"ticks": 3, "leaves": {
    "IsPathClear": {"kind": "condition", "per_tick": ["SUCCESS", "FAILURE"]},
    "MoveTo": {"kind": "stateful_action", "episodes": [{"running": 1, "result": "SUCCESS"}],
               "instances": {"Move": {"episodes": [{"running": 2, "result": "FAILURE"}]}}}}}


def refused(capsys, argv: list[str], file: Path | str) -> str:
    """Run the CLI; it must exit 2 with an error placed in `file`. The message."""
    code = main(argv)
    err = capsys.readouterr().err
    assert "Traceback" not in err and "internal error" not in err, err
    assert code == EXIT_INPUT_ERROR, err
    assert re.match(rf"{re.escape(str(file))}:\d+(:\d+)?: error: ", err), err
    return err


def quietly(argv: list[str]) -> tuple[int, str]:
    err = io.StringIO()
    with contextlib.redirect_stderr(err), contextlib.redirect_stdout(io.StringIO()):
        code = main(argv)
    return code, err.getvalue()


@pytest.fixture(scope="module")
def traces(tmp_path_factory) -> dict[str, dict]:
    """The two counterexamples of the patrol spec: a finite one and a lasso."""
    directory = tmp_path_factory.mktemp("traces")
    code, err = quietly(["check", str(TREE), "--spec", str(SPEC), "--trace-dir",
                         str(directory), "--property", "keeps_moving", "--property",
                         "stops_eventually_unfair"])
    assert code == 1, err
    return {path.stem: json.loads(path.read_text(encoding="utf-8"))
            for path in directory.glob("*.json")}


# -- scenarios --------------------------------------------------------------------------


def with_(**fields) -> dict:
    scenario = copy.deepcopy(SCENARIO)
    scenario.update(fields)
    return scenario


def leaf(**fields) -> dict:
    return with_(leaves={**SCENARIO["leaves"], "MoveTo": fields})


BAD_SCENARIOS = [
    ("not an object", []),
    ("unknown field", with_(tick=3)),
    ("negative ticks", with_(ticks=-5)),
    ("real ticks", with_(ticks=2.5)),
    ("boolean ticks", with_(ticks=True)),
    ("endless ticks", with_(ticks=10 ** 12)),
    ("unknown tick mode", with_(tick_mode="twice")),
    ("negative period", with_(tick_period_ms=-100)),
    ("period a word", with_(tick_period_ms="fast")),
    ("sleeps a list", with_(sleep_before_ms=[1])),
    ("sleep keyed by a word", with_(sleep_before_ms={"x": 1})),
    ("sleep at tick 0", with_(sleep_before_ms={"0": 1})),
    ("blackboard a string", with_(blackboard="x")),
    ("blackboard object value", with_(blackboard={"x": {"a": 1}})),
    ("updates a string", with_(blackboard_updates="x")),
    ("update a list", with_(blackboard_updates={"1": [1]})),
    ("leaves a list", with_(leaves=[1])),
    ("leaf a number", with_(leaves={"MoveTo": 5})),
    ("unknown leaf kind", leaf(kind="robot")),
    ("unknown status", leaf(kind="sync_action", returns="MAYBE")),
    ("results a string", leaf(kind="sync_action", results="SUCCESS")),
    ("episodes a string", leaf(kind="stateful_action", episodes="x")),
    ("running a word", leaf(kind="stateful_action", episodes=[{"running": "a"}])),
    ("running negative", leaf(kind="stateful_action", episodes=[{"running": -1}])),
    ("default running a word", leaf(kind="stateful_action", default={"running": "a"})),
    ("instances a list", leaf(kind="sync_action", instances=[1])),
    ("instance a number", leaf(kind="sync_action", instances={"Move": 5})),
    ("instance with a bad status", leaf(kind="sync_action", instances={"Move": {
        "returns": "NOPE"}})),
    ("set a list", leaf(kind="sync_action", returns={"status": "SUCCESS", "set": [1]})),
    ("main tree a number", with_(main_tree=5)),
    ("purpose an object", with_(purpose={"a": 1})),
]


@pytest.mark.parametrize("scenario", [s for _, s in BAD_SCENARIOS],
                         ids=[name for name, _ in BAD_SCENARIOS])
def test_a_bad_scenario_is_an_input_error(tmp_path, capsys, scenario):
    path = tmp_path / "s.json"
    path.write_text(json.dumps(scenario), encoding="utf-8")
    refused(capsys, ["run", str(TREE), "--scenario", str(path)], path)


@pytest.mark.parametrize("text", ["{", "", "[" * 100_000 + "]" * 100_000,
                                  '{"ticks": 1' + "0" * 5000 + "}",
                                  '{"ticks": 1, "tick_period_ms": NaN}'],
                         ids=["truncated", "empty", "deep", "huge number", "NaN"])
def test_a_scenario_that_is_not_json(tmp_path, capsys, text):
    path = tmp_path / "s.json"
    path.write_text(text, encoding="utf-8")
    refused(capsys, ["run", str(TREE), "--scenario", str(path)], path)


def test_the_valid_scenario_runs(tmp_path, capsys):
    """The cases above are broken versions of a scenario that works."""
    path = tmp_path / "s.json"
    path.write_text(json.dumps(SCENARIO), encoding="utf-8")
    assert main(["run", str(TREE), "--scenario", str(path)]) == 0
    assert "tick 3" in capsys.readouterr().out


@pytest.mark.parametrize("ticks", ["-3", "x", "1000000000"])
def test_a_bad_ticks_option_is_a_usage_error(tmp_path, capsys, ticks):
    path = tmp_path / "s.json"
    path.write_text(json.dumps(SCENARIO), encoding="utf-8")
    with pytest.raises(SystemExit) as exit_:
        main(["run", str(TREE), "--scenario", str(path), "--ticks", ticks])
    assert exit_.value.code == EXIT_INPUT_ERROR
    assert "--ticks" in capsys.readouterr().err


json_values = st.recursive(
    st.none() | st.booleans() | st.integers(min_value=-10 ** 20, max_value=10 ** 20)
    | st.floats(allow_nan=False) | st.text(max_size=8)
    | st.sampled_from(["SUCCESS", "FAILURE", "RUNNING", "condition", "stateful_action"]),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(st.text(max_size=5), inner,
                                                                   max_size=3),
    max_leaves=6)


def paths_of(value, prefix=()) -> list[tuple]:
    """Every key path into a JSON value."""
    found = [prefix]
    if isinstance(value, dict):
        for key, item in value.items():
            found += paths_of(item, prefix + (key,))
    elif isinstance(value, list):
        for index, item in enumerate(value):
            found += paths_of(item, prefix + (index,))
    return found


def replaced(value, path: tuple, new):
    if not path:
        return new
    value = copy.deepcopy(value)
    holder = value
    for key in path[:-1]:
        holder = holder[key]
    holder[path[-1]] = new
    return value


@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(data=st.data())
def test_a_mutated_scenario_runs_or_is_an_input_error(tmp_path_factory, data):
    path = data.draw(st.sampled_from(paths_of(SCENARIO)))
    scenario = replaced(SCENARIO, path, data.draw(json_values))
    file = tmp_path_factory.mktemp("s") / "s.json"
    file.write_text(json.dumps(scenario), encoding="utf-8")
    code, err = quietly(["run", str(TREE), "--scenario", str(file)])
    assert "internal error" not in err and "Traceback" not in err, err
    assert code in (0, 1, 2)
    if code == EXIT_INPUT_ERROR:
        assert err.startswith(f"{file}:") or err.startswith(f"{TREE}:"), err


# -- traces -----------------------------------------------------------------------------


def tampered(trace: dict, **fields) -> dict:
    trace = copy.deepcopy(trace)
    trace.update(fields)
    return trace


def with_state(trace: dict, name: str, value) -> dict:
    return tampered(trace, steps=[dict(step, state={**step["state"], name: value})
                                  for step in trace["steps"]])


BAD_TRACES = [
    ("not a trace", lambda t: {"steps": []}),
    ("newer version", lambda t: tampered(t, version=3)),
    ("older version", lambda t: tampered(t, version=1)),
    ("version a string", lambda t: tampered(t, version="1")),
    ("no steps", lambda t: {k: v for k, v in t.items() if k != "steps"}),
    ("steps empty", lambda t: tampered(t, steps=[], replay={"choices": []})),
    ("steps a string", lambda t: tampered(t, steps="x")),
    ("step a number", lambda t: tampered(t, steps=[1])),
    ("tick a word", lambda t: tampered(t, steps=[dict(s, tick="x") for s in t["steps"]])),
    ("inputs a list", lambda t: tampered(t, steps=[dict(s, inputs=[]) for s in t["steps"]])),
    ("variables a string", lambda t: tampered(t, variables="x")),
    ("variable without label", lambda t: tampered(t, variables=[{"name": "x"}])),
    ("node line a word", lambda t: tampered(t, nodes=[{"path": "a", "id": "b", "file": "f",
                                                       "line": "x", "column": 1, "xml": ""}])),
    ("loop start a word", lambda t: tampered(t, loop_start="x")),
    ("loop start past the end", lambda t: tampered(t, loop_start=99)),
    ("loop start negative", lambda t: tampered(t, loop_start=-1)),
    ("initial a list", lambda t: tampered(t, initial=[1])),
    ("tree a number", lambda t: tampered(t, tree=5)),
    ("replay a string", lambda t: tampered(t, replay="x")),
    ("choices a string", lambda t: tampered(t, replay={"choices": "x"})),
    ("choice a number", lambda t: tampered(t, replay={"choices": [1, 2]})),
    ("outcomes keyed by a word", lambda t: tampered(
        t, replay={"choices": [{"outcomes": {"x": ["SUCCESS"]}}, {}]})),
    ("sensors a list", lambda t: tampered(t, replay={"choices": [{"sensors": [1]}, {}]})),
    ("havoc a number", lambda t: tampered(t, replay={**t["replay"], "havoc": 5})),
    ("status keyed by a superscript", lambda t: with_state(t, "status.²", "IDLE")),
    ("status a word", lambda t: with_state(t, "status.3", "BANANA")),
    ("event a string", lambda t: with_state(t, "obs.started.3", "yes")),
    ("outcome a word", lambda t: with_outcome(t, "BANANA")),
    ("outcome an empty list", lambda t: with_outcome(t, [])),
    ("outcome IDLE", lambda t: with_outcome(t, ["IDLE"])),
    ("ticks out of order", lambda t: tampered(t, steps=[dict(s, tick=9) for s in t["steps"]])),
    ("fewer choices than ticks", lambda t: tampered(t, replay={**t["replay"], "choices": []})),
    ("source edited, hash kept", lambda t: tampered(t, sources=[
        dict(s, text=s["text"] + " ") for s in t["sources"]])),
    ("source role unknown", lambda t: tampered(t, sources=[
        dict(s, role="other") for s in t["sources"]])),
    ("no sources", lambda t: {k: v for k, v in t.items() if k != "sources"}),
]


def with_outcome(trace: dict, answers) -> dict:
    choices = copy.deepcopy(trace["replay"]["choices"])
    choices[0]["outcomes"] = {"3": answers}
    return tampered(trace, replay={**trace["replay"], "choices": choices})


@pytest.mark.parametrize("command", ["show", "replay"])
@pytest.mark.parametrize("tamper", [f for _, f in BAD_TRACES],
                         ids=[name for name, _ in BAD_TRACES])
def test_a_tampered_trace_is_an_input_error(tmp_path, capsys, traces, command, tamper):
    path = tmp_path / "t.json"
    path.write_text(json.dumps(tamper(traces["keeps_moving"])), encoding="utf-8")
    refused(capsys, [command, str(path)], path)


def test_a_tampered_key_is_placed_at_its_line_and_column(tmp_path, capsys, traces):
    path = tmp_path / "t.json"
    path.write_text(json.dumps(with_state(traces["keeps_moving"], "status.²", "IDLE"),
                               indent=1, ensure_ascii=False), encoding="utf-8")
    err = refused(capsys, ["replay", str(path)], path)
    lines = path.read_text(encoding="utf-8").splitlines()
    line, column = map(int, re.match(rf"{re.escape(str(path))}:(\d+):(\d+):", err).groups())
    assert lines[line - 1][column - 1:].startswith('"status.²"')


def test_a_duplicate_key_is_an_input_error(tmp_path, capsys, traces):
    path = tmp_path / "t.json"
    text = json.dumps(traces["keeps_moving"])
    path.write_text(text.replace('"kind": ', '"kind": "safety", "kind": ', 1), encoding="utf-8")
    assert "appears twice" in refused(capsys, ["show", str(path)], path)


def test_a_trace_longer_than_the_bound_is_refused(tmp_path, capsys, traces):
    from btverify.trace.jsonio import MAX_TRACE_TICKS
    trace = traces["keeps_moving"]
    step = trace["steps"][0]
    many = tampered(trace, steps=[dict(step, tick=k + 1) for k in range(MAX_TRACE_TICKS + 1)])
    path = tmp_path / "t.json"
    path.write_text(json.dumps(many), encoding="utf-8")
    for command in ("show", "replay"):
        assert "more than the" in refused(capsys, [command, str(path)], path)


def test_a_trace_naming_a_node_the_tree_lacks(tmp_path, capsys, traces):
    path = tmp_path / "t.json"
    path.write_text(json.dumps(with_state(traces["keeps_moving"], "status.99", "IDLE")),
                    encoding="utf-8")
    assert "no node of the tree has that uid" in refused(capsys, ["replay", str(path)],
                                                         path)


def recorded_tree_replaced(trace: dict, old: str, new: str) -> dict:
    """The trace with its copy of the tree edited and its hash made to match."""
    from btverify.trace.model import sha256
    sources = []
    for source in trace["sources"]:
        if source["role"] == "tree":
            text = source["text"].replace(old, new)
            source = dict(source, text=text, sha256=sha256(text.encode("utf-8")))
        sources.append(source)
    return tampered(trace, sources=sources)


def test_a_recorded_tree_whose_node_changed_kind_is_an_input_error(tmp_path, capsys, traces):
    path = tmp_path / "t.json"
    edited = recorded_tree_replaced(traces["keeps_moving"], '<MoveTo name="Move"/>',
                                    '<Sequence name="Move"/>')
    path.write_text(json.dumps(edited), encoding="utf-8")
    code = main(["replay", "--recorded", str(path)])
    err = capsys.readouterr().err
    assert code == EXIT_INPUT_ERROR and "internal error" not in err, err
    assert re.match(r"\S+:\d+:\d+: error: the trace does not match its tree", err), err


def test_a_recorded_leaf_that_changed_kind_does_not_reproduce(tmp_path, capsys, traces):
    path = tmp_path / "t.json"
    edited = recorded_tree_replaced(traces["keeps_moving"], '<MoveTo name="Move"/>',
                                    '<IsPathClear name="Move"/>')
    path.write_text(json.dumps(edited), encoding="utf-8")
    assert main(["replay", "--recorded", str(path)]) == 1
    assert "its model allows only SUCCESS" in capsys.readouterr().out
