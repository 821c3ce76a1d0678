"""The human-readable report: a verdict line per property, then each counterexample."""

from __future__ import annotations

from btverify.counterexample import describe
from btverify.engines import Verdict
from btverify.report.model import PropertyResult, Report

MARKER = "btverify check report"
"""The first words of every text report (how `--output` recognises a previous one)."""


def render(report: Report) -> str:
    lines = [f"{MARKER}: {report.tree} (tree {report.main_tree}, spec {report.spec})",
             f"  model: {report.state_variables} state variables, {report.inputs} inputs"]
    if report.havoc:
        lines.append("  havoc (no leaf model, any outcome): "
                     + ", ".join(f"{n.path} [{n.id}] at {n.location}" for n in report.havoc))
    lines.extend(f"  note: {note}" for note in report.notes)
    lines.append("")
    for result in report.results:
        lines.append(_headline(result))
    for result in report.results:
        if result.trace is not None:
            lines.append("")
            lines.append(f"{result.name}: {result.sentence or result.formula}")
            lines.append(f"  {result.location}: {result.formula}")
            lines.append(describe(result.trace))
            if result.trace_file:
                lines.append(f"trace written to {result.trace_file}")
    if report.coverage is not None:
        lines.extend(_coverage(report.coverage))
    summary = {v: sum(r.verdict is v for r in report.results) for v in Verdict}
    lines.append("")
    vacuous = sum(bool(r.vacuous) for r in report.results)
    lines.append(f"{summary[Verdict.HOLDS]} hold{f' ({vacuous} vacuous)' if vacuous else ''}, "
                 f"{summary[Verdict.VIOLATED]} violated, "
                 f"{summary[Verdict.UNKNOWN]} unknown ({report.seconds:.2f}s)")
    return "\n".join(lines) + "\n"


def _coverage(coverage) -> list[str]:
    lines = ["", f"coverage: {coverage.goals} goals, {len(coverage.findings)} never reached"]
    lines += [f"{f.location}: {f.severity}: {f.message} [{f.rule}]" for f in coverage.findings]
    lines += [f"undecided (a limit was reached): {goal}" for goal in coverage.undecided]
    return lines


def _headline(result: PropertyResult) -> str:
    stats = (f"{result.kind}, {result.engine}, {result.states} states, "
             f"{result.seconds:.2f}s")
    verdict = "HOLDS (vacuous)" if result.vacuous else result.verdict.value
    line = f"{verdict:<9} {result.name}  ({stats})"
    for reason in result.vacuous:
        line += f"\n          vacuous: {reason}"
    if result.assumptions:
        line += f"\n          under: {', '.join(result.assumptions)}"
    if result.verdict is Verdict.UNKNOWN and result.reason:
        line += f"\n          why unknown: {result.reason}"
    if result.sliced:
        line += f"\n          sliced: {result.sliced}"
    return line
