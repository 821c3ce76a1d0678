"""Sensor samples as inputs: one sample per tick, however many leaves read it, in an
order where every input's guard reads only earlier inputs."""

from __future__ import annotations

from btverify.engines import Verdict
from check_helpers import check_files, result

TWO_SENSORS = """
[sensors.s1]
type = "bool"
[sensors.s2]
type = "bool"
[leaves.Reads1]
kind = "condition"
outcomes = { SUCCESS = "sensor.s1", FAILURE = "!sensor.s1" }
[leaves.Reads2]
kind = "condition"
outcomes = { SUCCESS = "sensor.s2", FAILURE = "!sensor.s2" }
[property.second_only_after_first]
formula = "G (ticked(c2) -> sensor.s1)"
[property.second_is_reached]
formula = "G !ticked(c2)"
"""


def test_two_conditions_reading_one_sensor_in_a_sequence_share_its_sample(tmp_path):
    report = check_files(tmp_path, """
    <Sequence>
      <Reads1 name="c1"/>
      <Reads1 name="c2"/>
    </Sequence>""", TWO_SENSORS)
    assert result(report, "second_only_after_first").verdict is Verdict.HOLDS
    reached = result(report, "second_is_reached")
    assert reached.verdict is Verdict.VIOLATED
    assert reached.trace.steps[0].inputs["sensor.s1"] is True


def test_sensors_whose_reads_guard_each_other_are_all_sampled(tmp_path):
    report = check_files(tmp_path, """
    <Sequence>
      <Reads2 name="c0"/>
      <Reads1 name="c1"/>
      <Reads2 name="c2"/>
    </Sequence>""", TWO_SENSORS.replace(
        "G (ticked(c2) -> sensor.s1)", "G (ticked(c2) -> sensor.s1 && sensor.s2)"))
    assert result(report, "second_only_after_first").verdict is Verdict.HOLDS
    assert result(report, "second_is_reached").verdict is Verdict.VIOLATED
