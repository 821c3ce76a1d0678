"""Counterexamples: what a violating run did, tick by tick.

A `Trace` is self-contained: the tree and spec it comes from, the property, every tick's
choices (`inputs`: sensor samples, leaf outcomes) and the state after it, the variables
worth showing (with a label and a group: status, event, blackboard, world, sensor,
input), the XML nodes involved, and for a lasso the tick where the loop starts. It is
written as JSON (`to_json`/`from_json`, format `btverify-trace` version 1) so that
`btverify replay` and `btverify show` work from the file alone, and so that other
exports (an HTML timeline, Groot2's .btlog) can be produced from it later.

`timeline(trace)` is the text table: one row per variable, one column per tick, a value
printed only where it changes (`.` where it stays the same), the loop marked.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Mapping

from btverify.document import Location
from btverify.errors import InputError

TRACE_FORMAT = "btverify-trace"
TRACE_VERSION = 1

GROUPS = ("input", "sensor", "status", "event", "blackboard", "world", "monitor")
"""Variable groups, in the order a timeline shows them."""


@dataclass(frozen=True)
class Variable:
    """A variable shown in a trace: its name in the transition system, a label for
    humans, and its group (one of `GROUPS`)."""

    name: str
    label: str
    group: str


@dataclass(frozen=True)
class NodeRef:
    """An XML node a trace is about: its path, ID, where it is, and its source line."""

    path: str
    id: str
    location: Location
    xml: str = ""


@dataclass(frozen=True)
class TraceStep:
    """Tick `tick` (1-based): the choices made during it and the state after it."""

    tick: int
    inputs: Mapping[str, Any]
    state: Mapping[str, Any]


@dataclass(frozen=True)
class Trace:
    property: str
    formula: str
    tree: str
    spec: str
    main_tree: str
    kind: str
    initial: Mapping[str, Any]
    steps: tuple[TraceStep, ...]
    variables: tuple[Variable, ...]
    nodes: tuple[NodeRef, ...] = ()
    loop_start: int | None = None
    replay: Mapping[str, Any] = field(default_factory=dict)
    """What the executor needs to re-run the trace (per-tick oracle answers)."""

    @property
    def is_lasso(self) -> bool:
        return self.loop_start is not None

    def to_json(self) -> dict[str, Any]:
        return {
            "format": TRACE_FORMAT, "version": TRACE_VERSION,
            "property": self.property, "formula": self.formula, "kind": self.kind,
            "tree": self.tree, "spec": self.spec, "main_tree": self.main_tree,
            "loop_start": self.loop_start,
            "variables": [{"name": v.name, "label": v.label, "group": v.group}
                          for v in self.variables],
            "nodes": [{"path": n.path, "id": n.id, "file": n.location.file,
                       "line": n.location.line, "column": n.location.column, "xml": n.xml}
                      for n in self.nodes],
            "initial": dict(self.initial),
            "steps": [{"tick": s.tick, "inputs": dict(s.inputs), "state": dict(s.state)}
                      for s in self.steps],
            "replay": dict(self.replay),
        }

    @staticmethod
    def from_json(data: Any, path: str) -> Trace:
        """Read a trace written by `to_json`; a file that is not one is an InputError."""
        where = Location(path, 1)
        if not isinstance(data, dict) or data.get("format") != TRACE_FORMAT:
            raise InputError("not a btverify trace file", where,
                             hint="traces are written by `btverify check --trace-dir DIR`")
        if data.get("version") != TRACE_VERSION:
            raise InputError(f"trace format version {data.get('version')} is not supported "
                             f"(this btverify reads version {TRACE_VERSION})", where)
        try:
            return Trace(
                property=data["property"], formula=data["formula"], tree=data["tree"],
                spec=data["spec"], main_tree=data["main_tree"], kind=data["kind"],
                initial=data["initial"],
                steps=tuple(TraceStep(s["tick"], s["inputs"], s["state"])
                            for s in data["steps"]),
                variables=tuple(Variable(v["name"], v["label"], v["group"])
                                for v in data["variables"]),
                nodes=tuple(NodeRef(n["path"], n["id"],
                                    Location(n["file"], n["line"], n["column"]), n["xml"])
                            for n in data["nodes"]),
                loop_start=data["loop_start"], replay=data.get("replay", {}))
        except (KeyError, TypeError) as error:
            raise InputError(f"malformed trace file: missing or invalid {error}", where) \
                from None


def read_trace(path: str) -> Trace:
    try:
        with open(path, encoding="utf-8") as handle:
            data = json.load(handle)
    except OSError as error:
        raise InputError(f"cannot read trace {path}: {error.strerror}") from None
    except (UnicodeDecodeError, json.JSONDecodeError) as error:
        raise InputError(f"not a JSON trace file: {error}", Location(path, 1)) from None
    return Trace.from_json(data, path)


def write_trace(trace: Trace, path: str) -> None:
    with open(path, "w", encoding="utf-8") as handle:
        json.dump(trace.to_json(), handle, indent=1)
        handle.write("\n")


# -- the text timeline ------------------------------------------------------------------


def _show(value: Any) -> str:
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
                cells.append(_show(value) if changed else ".")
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
