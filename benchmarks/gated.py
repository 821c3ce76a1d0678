"""The family variant that slicing cannot shrink: every sensor gates a step.

    ReactiveSequence
      Fallback
        Parallel success_count=1 failure_count=1
          Inverter(KeepRunningUntilFailure(Inverter(FaceSeen)))
          ForceFailure(Sequence[Undock, Step_1 .. Step_N])
        Dock

with Step_j = Sequence[Sensor_i for every i with (i - 1) mod N = j - 1, GoTo_j]: sensor i
gates step (i - 1) mod N + 1 (a step without sensors is its GoTo alone). The spec is the
family's (`family.spec_toml`).

Properties (`queries`):
  gated     no GoTo starts in a tick where one of its sensors read false: it reads every
            sensor (each is observed, so every tick enumerates 2^K samples) and holds;
  deep      GoTo_N never starts after all of its sensors read true: violated, at depth
            N + 1 at least (Undock and every GoTo take a tick or more).
"""

from __future__ import annotations

from pathlib import Path

from benchmarks.family import spec_toml


def gates(n: int, k: int) -> dict[int, list[int]]:
    """The sensors gating each step 1..N."""
    return {j: [i for i in range(1, k + 1) if (i - 1) % n == j - 1] for j in range(1, n + 1)}


def tree_xml(n: int, k: int) -> str:
    steps = []
    for j, sensors in gates(n, k).items():
        goto = f'<GoTo name="goto_{j}"/>'
        if sensors:
            inner = "".join(f'<Sensor{i} name="sensor_{i}"/>' for i in sensors)
            steps.append(f'              <Sequence name="step_{j}">{inner}{goto}</Sequence>\n')
        else:
            steps.append(f"              {goto}\n")
    models = "".join(f'    <Condition ID="Sensor{i}"/>\n' for i in range(1, k + 1))
    return f"""<root BTCPP_format="4" main_tree_to_execute="Patrol">
  <BehaviorTree ID="Patrol">
    <ReactiveSequence name="root">
      <Fallback name="mission">
        <Parallel name="watch" success_count="1" failure_count="1">
          <Inverter name="wait_face">
            <KeepRunningUntilFailure>
              <Inverter><FaceSeen name="face_seen"/></Inverter>
            </KeepRunningUntilFailure>
          </Inverter>
          <ForceFailure name="navigation">
            <Sequence name="route">
              <Undock name="undock"/>
{"".join(steps)}            </Sequence>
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


def write(directory: Path, n: int, k: int) -> tuple[Path, Path]:
    directory.mkdir(parents=True, exist_ok=True)
    tree = directory / f"gated_n{n}_k{k}.xml"
    spec = directory / f"gated_k{k}.toml"
    tree.write_text(tree_xml(n, k))
    spec.write_text(spec_toml(k))
    return tree, spec


def queries(comp, n: int, k: int) -> dict:
    """The `gated` and `deep` safety queries of a compiled member."""
    from btverify.engines import SafetyQuery
    m = comp.manager
    reads = {i: comp.sensor(f"s{i}") for i in range(1, k + 1)}
    started = {j: comp.event("started", comp.resolve_node(f"goto_{j}"))
               for j in range(1, n + 1)}
    steps = gates(n, k)
    gated = m.or_(*(m.and_(started[j], m.not_(reads[i]))
                    for j, sensors in steps.items() for i in sensors))
    deep = m.and_(started[n], *(reads[i] for i in steps[n]))
    system = comp.observing(comp.needed_by([gated, deep])).system
    return {"gated": SafetyQuery(system, gated), "deep": SafetyQuery(system, deep)}
