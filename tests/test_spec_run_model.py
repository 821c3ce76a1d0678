"""The run model of the spec (`[run] model`): "forever" (the application restarts the
root each time it completes, the default) or "once" (one run per goal: the run ends
when the root completes, and `run.ended` says so)."""

import json
import os

import jsonschema
import pytest

from btverify.check import Options, verify
from btverify.errors import InputError
from btverify.report import renderer
from btverify.report.formats import RenderOptions
from btverify.report.model import RunReport
from btverify.spec.load import load as load_spec
from btverify.trace.jsonio import read_trace
from btverify.trace.replay import replay_files

SCHEMA = os.path.join(os.path.dirname(__file__), "..", "schemas",
                      "btverify-report-2.schema.json")

TREE = """<root BTCPP_format="4">
  <BehaviorTree ID="Main">
    <Sequence name="root">
      <Plan name="Plan"/>
      <Drive name="Drive"/>
    </Sequence>
  </BehaviorTree>
</root>
"""

LEAVES = """
[leaves.Plan]
kind = "sync_action"
outcomes = ["SUCCESS", "FAILURE"]

[leaves.Drive]
kind = "async_action"
running = [0, 2]
outcomes = ["SUCCESS", "FAILURE"]
"""

PROPERTIES = """
[property.plans_once]
formula = "G (started(Plan) -> X G !started(Plan))"

[property.drive_follows_plan]
formula = "G (started(Drive) -> O returned(Plan, SUCCESS))"
"""

ENDING = """
[property.run_ends]
formula = "F run.ended"

[property.ends_driving]
formula = "G (run.ended -> O returned(Drive, SUCCESS))"
"""


def write(tmp_path, name, text):
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def check(tmp_path, spec_text, **options):
    tree = write(tmp_path, "t.xml", TREE)
    spec = write(tmp_path, "s.toml", spec_text)
    return verify(tree, spec, Options(builtin_checks=False, **options))


def verdicts(report):
    return {r.name: r.verdict.value for r in report.results}


def test_default_run_model_restarts_the_root(tmp_path):
    report = check(tmp_path, LEAVES + PROPERTIES)
    assert report.run_model == "forever"
    assert verdicts(report) == {"plans_once": "VIOLATED", "drive_follows_plan": "HOLDS"}


def test_once_ticks_nothing_after_the_root_completes(tmp_path):
    report = check(tmp_path, '[run]\nmodel = "once"\n' + LEAVES + PROPERTIES + ENDING)
    assert report.run_model == "once"
    assert verdicts(report) == {"plans_once": "HOLDS", "drive_follows_plan": "HOLDS",
                                "run_ends": "HOLDS", "ends_driving": "VIOLATED"}


def test_counterexample_of_a_finished_run_replays_on_the_executor(tmp_path):
    traces = tmp_path / "traces"
    check(tmp_path, '[run]\nmodel = "once"\n' + LEAVES + ENDING,
          trace_dir=str(traces), properties=("ends_driving",))
    trace = read_trace(str(traces / "ends_driving.json"))
    assert trace.steps[-1].state["ended"] is True
    assert replay_files(trace).reproduced


def test_ended_needs_the_once_model(tmp_path):
    with pytest.raises(InputError) as raised:
        check(tmp_path, LEAVES + ENDING)
    assert "run.ended" in raised.value.message
    assert 'model = "once"' in raised.value.hint


def test_unknown_run_model_is_an_error_at_its_line(tmp_path):
    spec = write(tmp_path, "s.toml", '[run]\nmodel = "onse"\n')
    with pytest.raises(InputError) as raised:
        load_spec(spec)
    assert raised.value.location.line == 2 and "once" in raised.value.hint


def test_reports_say_which_run_model_was_used(tmp_path):
    report = check(tmp_path, '[run]\nmodel = "once"\n' + LEAVES + PROPERTIES)
    run = RunReport((report,))
    text = renderer("text").render(run, RenderOptions())
    assert "run model: once (the run ends when the root completes)" in text
    data = json.loads(renderer("json").render(run, RenderOptions()))
    with open(SCHEMA) as handle:
        jsonschema.validate(data, json.load(handle))
    assert data["trees"][0]["run_model"] == "once"
