"""The human-readable report: a verdict line per property, then each counterexample."""

from __future__ import annotations

from btverify.counterexample import describe
from btverify.engines import Verdict
from btverify.report.model import PropertyResult, Report

MARKER = "btverify check report"
"""The first words of every text report (how `--output` recognises a previous one)."""


def render(report: Report) -> str:
    lines = [f"{MARKER}: {report.tree} (tree {report.main_tree}, spec {report.spec})",
             f"  model: {report.state_variables} state variables, {report.inputs} inputs",
             f"  tick mode: {report.tick_mode}"]
    if report.havoc:
        lines.append("  havoc (no model: a leaf has any outcome, a node with children ticks "
                     "and halts any of them in any order and returns any status): "
                     + ", ".join(f"{n.path} [{n.id}] at {n.location}" for n in report.havoc))
    lines.extend(f"  note: {note}" for note in report.notes)
    lines.append("")
    for result in report.verdicts:
        lines.append(_headline(result))
    for result in report.verdicts:
        if result.trace is not None:
            lines.append("")
            lines.append(f"{result.name}: {result.sentence or result.formula}")
            lines.append(f"  {result.location}: {result.formula}")
            lines.append(describe(result.trace))
            ending = result.trace.replay.get("ends_with")
            if ending:
                lines.append(f"tick {result.trace.steps[-1].tick} raises: "
                             f"{ending['message']}; the run ends there (the values shown "
                             "for that tick are not checked)")
            if result.trace_file:
                lines.append(f"trace written to {result.trace_file}")
    summary = {v: sum(r.verdict is v for r in report.verdicts) for v in Verdict}
    lines.append("")
    lines.append(f"{summary[Verdict.HOLDS]} hold, {summary[Verdict.VIOLATED]} violated, "
                 f"{summary[Verdict.UNKNOWN]} unknown ({report.seconds:.2f}s)")
    return "\n".join(lines) + "\n"


def _headline(result: PropertyResult) -> str:
    stats = (f"{result.kind}, {result.engine}, {result.states} states, "
             f"{result.seconds:.2f}s")
    line = f"{result.verdict.value:<9} {result.name}  ({stats})"
    if result.assumptions:
        line += f"\n          under: {', '.join(result.assumptions)}"
    if result.verdict is Verdict.UNKNOWN and result.reason:
        line += f"\n          why unknown: {result.reason}"
    if result.sliced:
        line += f"\n          sliced: {result.sliced}"
    return line
