"""One round of the check-level differential test: `check_case(case, workdir)`.

`btverify.check.verify` decides each of the case's properties; then
* every HOLDS of a safety property: the bounded exhaustive search on the reference
  executor (`explore`, all leaf outcomes and sensor values in every tick, `DEPTH` ticks)
  must find no run that falsifies it; where the case runs in the real engine, the
  search's runs (`ENGINE_RUNS` of its final runs, evenly spread) must show the same on
  behaviortreepy as on the executor, so that no violation exists there either;
* every VIOLATED: the counterexample, replayed on the executor from its choices, must
  run (no error) and, for a safety property, falsify the formula at its last tick, as
  our own monitor evaluates it; where the case runs in the real engine, the same run
  must show the same there;
* an `InternalError` of btverify (an unreplayable counterexample, a crash) is a finding;
  an `InputError` (btverify refusing the case) is counted, not judged.

A lasso counterexample (liveness) must also satisfy its assumptions and falsify the
formula on prefix·loop^ω (`formulas.holds_on_lasso`). A liveness HOLDS is not refuted
by a bounded search (a counterexample is infinite); the runs of the tree are still
compared with the real engine through the safety properties' search of the same case.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field

from btverify.check import Options, verify
from btverify.compiler.domains import domain_sort
from btverify.engines import Verdict
from btverify.errors import InputError, InternalError
from btverify.expand import expand
from btverify.limits import LimitReached
from btverify.loader import load
from btverify.spec.load import load as load_spec
from .engine_replay import differences, replay_trace
from .explore import explore
from .formulas import PastMonitor, holds_on_lasso, is_past, render, sensors_of
from .trees import ENTRIES, Case

DEPTH = 6
ENGINE_RUNS = 12
MAX_LAYER = 200
"""Most distinct executor states kept per tick; beyond it the search stops there and
the case counts as searched to that depth (never as searched to DEPTH)."""
SEARCH_STATES = 1500
"""Most ticks the executor search runs for one case (a havoc control multiplies them):
past it the search stops, and the case counts as searched to the ticks it completed."""
HAVOC_IDS = ("Free", "Mystery", "Enigma")
CHECK_ENGINE = "explicit"
CHECK_TIMEOUT_S = 5.0
"""The engine and time limit of one case's `check` (all its properties). A property it
leaves UNKNOWN (a case that times out: all of them) is counted, never judged."""


@dataclass
class Outcome:
    """What one case gave: verdicts per property, what was checked, what was wrong."""

    seed: int
    verdicts: dict[str, str] = field(default_factory=dict)
    built_in: dict[str, str] = field(default_factory=dict)
    """Verdicts of checks btverify adds by itself (never throws, ...): not judged here."""
    refused: str | None = None
    timed_out: bool = False
    searched_depth: int = 0
    engine_runs: int = 0
    findings: list[str] = field(default_factory=list)

    @property
    def pairs(self) -> int:
        return len(self.verdicts)


def _monitor_of(formula):
    """The past monitor of `G φ` (φ past), or None for other shapes."""
    if formula.op == "G" and is_past(formula.args[0]):
        return PastMonitor(formula.args[0])
    return None


def check_case(case: Case, workdir: str, depth: int = DEPTH,
               engine_runs: int = ENGINE_RUNS) -> Outcome:
    outcome = Outcome(case.seed)
    tree_path = os.path.join(workdir, f"case{case.seed}.xml")
    spec_path = os.path.join(workdir, f"case{case.seed}.toml")
    with open(tree_path, "w") as out:
        out.write(case.xml)
    with open(spec_path, "w") as out:
        out.write(case.spec)
    try:
        report = verify(tree_path, spec_path, Options(
            engine=CHECK_ENGINE, max_states=200_000, timeout_s=CHECK_TIMEOUT_S))
    except LimitReached:
        outcome.timed_out = True
        outcome.verdicts = {name: "UNKNOWN" for name, _, _ in case.properties}
        return outcome
    except InputError as error:
        outcome.refused = str(error).splitlines()[0]
        return outcome
    except InternalError as error:
        outcome.findings.append(f"btverify internal error: {error}")
        return outcome
    except Exception as error:  # a crash of btverify on valid input: exit 4 for a user
        outcome.findings.append(f"btverify crashed: {type(error).__name__}: {error}")
        return outcome
    env = load_spec(spec_path)
    tree = expand(load(tree_path), env.main_tree)
    formulas = {name: formula for name, formula, _ in case.properties}
    entries = {key: domain_sort(f"bb.{key}", env.blackboard_domains[key]).values()[0]
               for key in ENTRIES if key in env.blackboard_domains}
    lengths = {}
    for result in report.results:
        if result.name not in formulas:
            outcome.built_in[result.name] = result.verdict.name
            continue
        outcome.verdicts[result.name] = result.verdict.name
        if result.verdict is Verdict.VIOLATED:
            lengths[result.name] = len(result.trace.steps)
            _judge_violation(case, tree, env, result, formulas[result.name], entries, outcome)
    searched = [(name, verdict, _monitor_of(formulas[name]))
                for name, verdict in outcome.verdicts.items()
                if verdict in ("HOLDS", "VIOLATED")]
    searched = [item for item in searched if item[2] is not None]
    sensors = sorted(set().union(set(), *(sensors_of(formulas[name])
                                          for name, _, _ in searched)))
    search = explore(tree, env, [monitor for _, _, monitor in searched], depth, sensors,
                     entries, HAVOC_IDS, max_layer=MAX_LAYER, max_states=SEARCH_STATES)
    outcome.searched_depth = search.depth
    for k, (name, verdict, _) in enumerate(searched):
        path = search.violations.get(k)
        if verdict == "HOLDS" and path is not None:
            outcome.findings.append(
                f"wrong HOLDS: {name} = {render(formulas[name])} is false at tick "
                f"{len(path)} of an executor run (choices per tick "
                f"{[s.choices for s in path]}; events {[s.events for s in path]})")
        shortest = lengths.get(name)
        if verdict == "VIOLATED" and path is None and shortest is not None \
                and shortest <= search.depth and not search.truncated:
            outcome.findings.append(
                f"VIOLATED {name} = {render(formulas[name])} with a {shortest}-tick "
                f"counterexample, and the executor search to {search.depth} ticks finds "
                "no run that falsifies it")
    if case.real_engine:
        stride = max(1, len(search.finals) // engine_runs)
        for path in search.finals[::stride][:engine_runs]:
            outcome.engine_runs += 1
            difference = differences(case.xml, tree, env, path)
            if difference is not None:
                outcome.findings.append(
                    f"executor and BT.CPP disagree on a run explored for the HOLDS "
                    f"verdicts: {difference}; choices per tick {[s.choices for s in path]}")
                break
    return outcome


def _judge_violation(case, tree, env, result, formula, entries, outcome) -> None:
    trace = result.trace
    steps = replay_trace(tree, env, trace, entries, HAVOC_IDS)
    where = f"VIOLATED {result.name} = {render(formula)}"
    if any(step.error is not None for step in steps):
        outcome.findings.append(f"{where}: the counterexample raises on the executor: "
                                f"{steps[-1].error}")
        return
    if trace.is_lasso:
        _judge_lasso(case, result, formula, steps, trace, outcome, where)
    monitor = _monitor_of(formula)
    if monitor is not None and not trace.is_lasso:
        state, value = None, True
        for step in steps:
            state, value = monitor.step(state, step.observation)
        if value:
            outcome.findings.append(f"{where}: the formula is not false at the last tick "
                                    f"of the counterexample ({len(steps)} ticks)")
    if case.real_engine:
        outcome.engine_runs += 1
        difference = differences(case.xml, tree, env, steps)
        if difference is not None:
            outcome.findings.append(f"{where}: the counterexample does not replay on "
                                    f"BT.CPP: {difference}")


def _judge_lasso(case, result, formula, steps, trace, outcome, where) -> None:
    """A lasso must satisfy the assumptions it was checked under and falsify the
    formula, evaluated on prefix·loop^ω by `holds_on_lasso`."""
    start, length = trace.loop_start, len(trace.steps)
    prefix = [step.observation for step in steps[:start]]
    loop = [step.observation for step in steps[start:length]]
    assumptions = dict(case.assumptions)
    for name in result.assumptions:
        if holds_on_lasso(assumptions[name], prefix, loop) is False:
            outcome.findings.append(f"{where}: the lasso violates assumption {name} = "
                                    f"{render(assumptions[name])}")
    if holds_on_lasso(formula, prefix, loop) is True:
        outcome.findings.append(f"{where}: the formula holds on the lasso "
                                f"(prefix {start} ticks, loop {length - start})")
