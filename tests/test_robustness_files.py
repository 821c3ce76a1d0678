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
    ("newer version", lambda t: tampered(t, version=2)),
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
]


@pytest.mark.parametrize("command", ["show", "replay"])
@pytest.mark.parametrize("tamper", [f for _, f in BAD_TRACES],
                         ids=[name for name, _ in BAD_TRACES])
def test_a_tampered_trace_is_an_input_error(tmp_path, capsys, traces, command, tamper):
    path = tmp_path / "t.json"
    path.write_text(json.dumps(tamper(traces["keeps_moving"])), encoding="utf-8")
    refused(capsys, [command, str(path)], path)


def test_a_trace_naming_a_node_the_tree_lacks(tmp_path, capsys, traces):
    path = tmp_path / "t.json"
    path.write_text(json.dumps(with_state(traces["keeps_moving"], "status.99", "IDLE")),
                    encoding="utf-8")
    assert "no node of the tree has that uid" in refused(capsys, ["replay", str(path)], TREE)


def test_a_tampered_state_does_not_reproduce(tmp_path, capsys, traces):
    path = tmp_path / "t.json"
    path.write_text(json.dumps(with_state(traces["keeps_moving"], "status.3", "SUCCESS")),
                    encoding="utf-8")
    assert main(["replay", str(path)]) == 1
    assert "NOT reproduced" in capsys.readouterr().out


@pytest.mark.parametrize("name", ["keeps_moving", "stops_eventually_unfair"])
def test_the_untampered_traces_show_and_replay(tmp_path, capsys, traces, name):
    path = tmp_path / "t.json"
    path.write_text(json.dumps(traces[name]), encoding="utf-8")
    assert main(["show", str(path)]) == 0
    assert main(["replay", str(path)]) == 0
    assert "reproduced" in capsys.readouterr().out


@settings(max_examples=120, deadline=None, suppress_health_check=[
    HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_a_mutated_trace_shows_replays_or_is_an_input_error(tmp_path_factory, traces, data):
    trace = traces[data.draw(st.sampled_from(sorted(traces)))]
    path = data.draw(st.sampled_from(paths_of(trace)))
    file = tmp_path_factory.mktemp("t") / "t.json"
    file.write_text(json.dumps(replaced(trace, path, data.draw(json_values))),
                    encoding="utf-8")
    for command in ("show", "replay"):
        code, err = quietly([command, str(file)])
        assert "internal error" not in err and "Traceback" not in err, err
        assert code in (0, 1, 2)
        if code == EXIT_INPUT_ERROR:
            assert re.match(r"\S+:\d+:\d+: error: ", err), err


# -- names that are not readable files --------------------------------------------------


def commands_reading(path: str, scenario: Path) -> list[list[str]]:
    return [["check", path, "--spec", str(SPEC)], ["check", str(TREE), "--spec", path],
            ["tree", path], ["run", path, "--scenario", str(scenario)],
            ["run", str(TREE), "--scenario", path], ["show", path], ["replay", path]]


@pytest.mark.parametrize("kind", ["missing", "directory", "device"])
def test_a_name_that_is_no_readable_file(tmp_path, capsys, kind):
    scenario = tmp_path / "s.json"
    scenario.write_text(json.dumps(SCENARIO), encoding="utf-8")
    path = {"missing": str(tmp_path / "absent"), "directory": str(tmp_path),
            "device": "/dev/zero"}[kind]
    for argv in commands_reading(path, scenario):
        code = main(argv)
        err = capsys.readouterr().err
        assert code == EXIT_INPUT_ERROR and "internal error" not in err, (argv, err)
        assert path in err, (argv, err)


def test_an_unreadable_file(tmp_path, capsys, monkeypatch):
    """chmod 000 does not stop root, so the refusal of the operating system is staged."""
    def refuse(*args, **kwargs):
        raise PermissionError(13, "Permission denied")
    monkeypatch.setattr(userfile, "open", refuse, raising=False)
    scenario = tmp_path / "s.json"
    scenario.write_text("{}", encoding="utf-8")
    err = refused(capsys, ["run", str(TREE), "--scenario", str(scenario)], scenario)
    assert "Permission denied" in err
    refused(capsys, ["tree", str(TREE)], TREE)
    refused(capsys, ["check", str(TREE), "--spec", str(SPEC)], SPEC)


def test_a_file_over_the_limit_is_refused(tmp_path, capsys):
    path = tmp_path / "s.json"
    path.write_text(json.dumps(SCENARIO) + " " * userfile.MAX_INPUT_BYTES, encoding="utf-8")
    assert "larger than" in refused(capsys, ["run", str(TREE), "--scenario", str(path)], path)


# -- where check writes -----------------------------------------------------------------


def checking(*extra: str) -> list[str]:
    return ["check", str(TREE), "--spec", str(SPEC), "--property", "keeps_moving", *extra]


def test_output_never_replaces_a_file_of_the_user(tmp_path, capsys):
    notes = tmp_path / "notes.txt"
    notes.write_text("my notes\n", encoding="utf-8")
    refused(capsys, checking("--output", str(notes)), notes)
    assert notes.read_text(encoding="utf-8") == "my notes\n"


def test_output_replaces_a_previous_report(tmp_path, capsys):
    report = tmp_path / "report.txt"
    assert main(checking("--output", str(report))) == 1
    first = report.read_text(encoding="utf-8")
    assert main(checking("--output", str(report))) == 1
    assert report.read_text(encoding="utf-8").splitlines()[0] == first.splitlines()[0]


@pytest.mark.parametrize("where", ["missing/report.txt", "."])
def test_output_where_no_file_can_be_written(tmp_path, capsys, where):
    assert main(checking("--output", str(tmp_path / where))) == EXIT_INPUT_ERROR
    err = capsys.readouterr().err
    assert "internal error" not in err and str(tmp_path) in err


def test_trace_dir_never_replaces_a_file_of_the_user(tmp_path, capsys):
    mine = tmp_path / "keeps_moving.json"
    mine.write_text("my data\n", encoding="utf-8")
    err = refused(capsys, checking("--trace-dir", str(tmp_path)), mine)
    assert "not overwriting" in err and mine.read_text(encoding="utf-8") == "my data\n"


def test_trace_dir_replaces_a_previous_trace(tmp_path):
    assert main(checking("--trace-dir", str(tmp_path))) == 1
    assert main(checking("--trace-dir", str(tmp_path))) == 1
    assert json.loads((tmp_path / "keeps_moving.json").read_text())["format"] == "btverify-trace"


@pytest.mark.parametrize("where", ["a_file", "a_file/sub"])
def test_trace_dir_that_cannot_be_a_directory(tmp_path, capsys, where):
    (tmp_path / "a_file").write_text("x", encoding="utf-8")
    assert main(checking("--trace-dir", str(tmp_path / where))) == EXIT_INPUT_ERROR
    err = capsys.readouterr().err
    assert "internal error" not in err and "trace directory" in err
    assert (tmp_path / "a_file").read_text(encoding="utf-8") == "x"
