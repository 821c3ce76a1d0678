"""The scalable benchmark family: a robot that navigates N waypoints, watching K sensors.

    ReactiveSequence
      Sequence: ForceSuccess(Sensor_i), i = 1..K      (K conditions re-read every tick)
      Fallback
        Parallel success_count=1 failure_count=1
          Inverter(KeepRunningUntilFailure(Inverter(FaceSeen)))
                                                       (RUNNING until a face is seen)
          ForceFailure(Sequence[Undock, GoTo_1 .. GoTo_N])
        Dock

`FaceSeen` is a condition on `sensor.face`; the decorators around it make a branch that
stays RUNNING while no face is seen and succeeds in the tick one is. Undock, GoTo_i and Dock are async actions of
nondeterministic duration (1 or more ticks, unbounded) and outcome; GoTo sets
`world.navigating` while it runs. A face ends the Parallel with SUCCESS, halting the
navigation; a failed or completed navigation ends it with FAILURE and the robot docks.

Properties:
  safety    the robot is no longer navigating in a tick in which it sees a face after a
            tick in which it was navigating:
            G ((Y world.navigating) && sensor.face -> !world.navigating), as a monitor;
  liveness  eventually a face is found or the robot is docked again:
            F(face_found | docked), under the fairness "no action runs forever"
            (for each action a: G F !running(a)).
"""

from __future__ import annotations

from pathlib import Path

SPEC = """\
tick_period_ms = 100

[sensors.face]
type = "bool"

{sensor_tables}
[world.navigating]
type = "bool"
initial = false

[world.docked]
type = "bool"
initial = true

[world.face_found]
type = "bool"
initial = false

[leaves.FaceSeen]
kind = "condition"
outcomes = {{ SUCCESS = "sensor.face", FAILURE = "!sensor.face" }}
on_success = "world.face_found = true"

[leaves.Undock]
kind = "async_action"
running = [1, "inf"]
outcomes = ["SUCCESS", "FAILURE"]
on_success = "world.docked = false"

[leaves.GoTo]
kind = "async_action"
running = [1, "inf"]
outcomes = ["SUCCESS", "FAILURE"]
on_start = "world.navigating = true"
on_success = "world.navigating = false"
on_failure = "world.navigating = false"
on_halted = "world.navigating = false"

[leaves.Dock]
kind = "async_action"
running = [1, "inf"]
outcomes = ["SUCCESS", "FAILURE"]
on_success = "world.docked = true"
{sensor_leaves}"""

SENSOR_TABLE = """[sensors.s{i}]
type = "bool"
"""

SENSOR_LEAF = """
[leaves.Sensor{i}]
kind = "condition"
outcomes = {{ SUCCESS = "sensor.s{i}", FAILURE = "!sensor.s{i}" }}
"""


def tree_xml(n: int, k: int) -> str:
    """The XML of the family member with N waypoints and K sensor conditions."""
    sensors = "".join(f'          <ForceSuccess><Sensor{i} name="sensor_{i}"/></ForceSuccess>\n'
                      for i in range(1, k + 1))
    sensing = f"        <Sequence name=\"sensing\">\n{sensors}        </Sequence>\n" if k else ""
    gotos = "".join(f'              <GoTo name="goto_{i}"/>\n' for i in range(1, n + 1))
    models = "".join(f'    <Condition ID="Sensor{i}"/>\n' for i in range(1, k + 1))
    return f"""<root BTCPP_format="4" main_tree_to_execute="Patrol">
  <BehaviorTree ID="Patrol">
    <ReactiveSequence name="root">
{sensing}      <Fallback name="mission">
        <Parallel name="watch" success_count="1" failure_count="1">
          <Inverter name="wait_face">
            <KeepRunningUntilFailure>
              <Inverter><FaceSeen name="face_seen"/></Inverter>
            </KeepRunningUntilFailure>
          </Inverter>
          <ForceFailure name="navigation">
            <Sequence name="route">
              <Undock name="undock"/>
{gotos}            </Sequence>
          </ForceFailure>
        </Parallel>
        <Dock name="dock"/>
      </Fallback>
    </ReactiveSequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Condition ID="FaceSeen"/>
    <Action ID="Undock"/>
    <Action ID="GoTo"/>
    <Action ID="Dock"/>
{models}  </TreeNodesModel>
</root>
"""


def spec_toml(k: int) -> str:
    return SPEC.format(
        sensor_tables="".join(SENSOR_TABLE.format(i=i) for i in range(1, k + 1)),
        sensor_leaves="".join(SENSOR_LEAF.format(i=i) for i in range(1, k + 1)))


def write(directory: Path, n: int, k: int) -> tuple[Path, Path]:
    """Write the tree and spec of (N, K) under `directory`; returns their paths."""
    directory.mkdir(parents=True, exist_ok=True)
    tree = directory / f"patrol_n{n}_k{k}.xml"
    spec = directory / f"patrol_k{k}.toml"
    tree.write_text(tree_xml(n, k))
    spec.write_text(spec_toml(k))
    return tree, spec
