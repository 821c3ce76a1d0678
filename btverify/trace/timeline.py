"""The text timeline of a trace: one row per variable, one column per tick, a value
printed only where it changes (`.` where it stays the same), events as `*`, the loop of
a lasso marked."""

from __future__ import annotations

from typing import Any

from btverify.trace.model import GROUPS, Trace


def show_value(value: Any) -> str:
    if value is None:
        return "-"
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def timeline(trace: Trace) -> str:
    """The trace as a table: a row per variable, a column per tick."""
    ticks = [str(step.tick) for step in trace.steps]
    if trace.is_lasso:
        ticks[trace.loop_start] = "↻" + ticks[trace.loop_start]
    rows: list[tuple[str, list[str]]] = []
    ordered = sorted(trace.variables, key=lambda v: GROUPS.index(v.group)
                     if v.group in GROUPS else len(GROUPS))
    for var in ordered:
        cells, last = [], trace.initial.get(var.name) if var.group != "input" else None
        for index, step in enumerate(trace.steps):
            source = step.inputs if var.group == "input" else step.state
            value = source.get(var.name)
            changed = index == 0 or value != last or var.group in ("input", "event")
            if var.group == "event":
                cells.append("*" if value else "")
            else:
                cells.append(show_value(value) if changed else ".")
            last = value
        rows.append((f"{var.group}: {var.label}", cells))
    width = max([len("tick")] + [len(label) for label, _ in rows])
    columns = [max([len(ticks[i])] + [len(cells[i]) for _, cells in rows])
               for i in range(len(ticks))]
    lines = [" ".join(["tick".ljust(width)] + [t.rjust(w) for t, w in zip(ticks, columns)])]
    for label, cells in rows:
        lines.append(" ".join([label.ljust(width)]
                              + [c.rjust(w) for c, w in zip(cells, columns)]).rstrip())
    if trace.is_lasso:
        first = trace.steps[trace.loop_start].tick
        lines.append(f"(ticks {first}..{trace.steps[-1].tick} repeat forever: "
                     f"after tick {trace.steps[-1].tick} comes tick {first} again)")
    return "\n".join(lines)


def describe(trace: Trace) -> str:
    """Heading, timeline, and the XML lines of the nodes involved."""
    shape = ("a lasso: a prefix, then a loop repeated forever" if trace.is_lasso
             else f"{len(trace.steps)} ticks")
    parts = [f"counterexample to {trace.property} ({shape})", timeline(trace)]
    if trace.nodes:
        parts.append("nodes involved:")
        parts.extend(f"  {n.location}: {n.xml.strip() or n.id}  [{n.path}]"
                     for n in trace.nodes)
    return "\n".join(parts)
