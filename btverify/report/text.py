"""The human-readable report: per tree a verdict line per property, then each
counterexample; a combined summary when the run checked several trees."""

from __future__ import annotations

from btverify.engines import Verdict
from btverify.report.formats import FORMATS, RenderOptions, Renderer
from btverify.report.model import PropertyResult, Report, RunReport
from btverify.trace.timeline import describe

MARKER = "btverify check report"
"""The first words of every text report (how `--output` recognises a previous one)."""


RUN_MODELS = {"forever": "the root restarts each time it completes",
              "once": "the run ends when the root completes"}

def render_tree(report: Report, cached: bool = False) -> list[str]:
    origin = ", from the cache" if cached else ""
    lines = [f"{MARKER}: {report.tree} (tree {report.main_tree}, spec {report.spec}"
             f"{origin})",
             f"  model: {report.state_variables} state variables, {report.inputs} inputs",
             f"  tick mode: {report.tick_mode}",
             f"  run model: {report.run_model} ({RUN_MODELS[report.run_model]})"]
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
    if report.coverage is not None:
        lines.extend(_coverage(report.coverage))
    lines.append("")
    lines.append(_summary(list(report.verdicts), report.seconds))
    return lines


def render(run: RunReport, options: RenderOptions = RenderOptions()) -> str:
    lines: list[str] = []
    for report in run.reports:
        if lines:
            lines.append("")
        lines.extend(render_tree(report, report.tree in run.cached))
    for failure in run.failures:
        if lines:
            lines.append("")
        where = f"{failure.location}: " if failure.location else ""
        lines.append(f"{MARKER}: {failure.tree} not checked")
        lines.append(f"  {where}error: {failure.message}")
        if failure.hint:
            lines.append(f"  hint: {failure.hint}")
    if len(run.reports) + len(run.failures) > 1:
        lines.append("")
        lines.append(f"all {len(run.reports) + len(run.failures)} trees: "
                     + _summary([r for _, r in run.results], run.seconds)
                     + (f", {len(run.failures)} not checked" if run.failures else ""))
    return "\n".join(lines) + "\n"


def _summary(results: list[PropertyResult], seconds: float) -> str:
    counts = {v: sum(r.verdict is v for r in results) for v in Verdict}
    vacuous = sum(bool(r.vacuous) for r in results)
    return (f"{counts[Verdict.HOLDS]} hold{f' ({vacuous} vacuous)' if vacuous else ''}, "
            f"{counts[Verdict.VIOLATED]} violated, "
            f"{counts[Verdict.UNKNOWN]} unknown ({seconds:.2f}s)")


def _coverage(coverage) -> list[str]:
    lines = ["", f"coverage: {coverage.goals} goals, {len(coverage.findings)} never reached"]
    lines += [f"{f.location}: {f.severity}: {f.message} [{f.rule}]" for f in coverage.findings]
    lines += [f"undecided (a limit was reached): {goal}" for goal in coverage.undecided]
    return lines


def _headline(result: PropertyResult) -> str:
    counted = [f"{result.states} states"] if result.engine.startswith("explicit") else []
    stats = ", ".join([result.kind, result.engine, *counted, f"{result.seconds:.2f}s"])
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


def recognises(content: str) -> bool:
    return content.startswith(MARKER)


RENDERER = Renderer("text", FORMATS["text"].summary, render, recognises)
