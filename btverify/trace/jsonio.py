"""Traces as JSON (format `btverify-trace`, version 2), written and read back.

`to_json(trace, relative_to)` writes every path (tree, spec, sources, nodes) relative to
the directory `relative_to` (the trace file's directory), so that a trace moved with the
files it names, or read from another working directory, still finds them; each source
carries its content (`text`, or `base64` when it is not UTF-8) and its SHA-256.

`read_trace(path, variables)` reads a trace file and validates every field it uses: a
file that is not a trace, a field of the wrong type, an outcome that is not one, a source
whose content does not match its hash, or more ticks than `MAX_TRACE_TICKS`; given
`variables` (trace -> the `VariableTable` of its compiled tree,
`btverify.trace.variables.variables_of`), also a state key that names no variable of the
tree (`status.²`) or a value its variable cannot take (a status that is not one). Each is
an InputError at the file:line:col of the offending text; the trace returned then
carries the table's meanings (`Trace.meanings`). The relative paths are resolved against
the trace file.
"""

from __future__ import annotations

import base64
import binascii
import json
import os
import re
from dataclasses import dataclass, replace
from typing import Any, Callable, Mapping

from btverify.compiler.controls.havoc import NOTHING as HAVOC_NOTHING
from btverify.compiler.controls.havoc import RESULTS as HAVOC_RESULTS
from btverify.compiler.controls.havoc import tick_name
from btverify.compiler.variables import (
    EntryPresence, ErrorFlag, NodeEvent, NodeReturned, NodeStatus, Variable, VariableTable,
)
from btverify.document import Location
from btverify.errors import InputError
from btverify.trace.model import (
    ROLES, InstanceRef, NodeRef, SourceFile, Trace, TraceStep, Variable, sha256,
)
from btverify.userfile import MAX_INPUT_BYTES, read_json

TRACE_FORMAT = "btverify-trace"
TRACE_VERSION = 2
MAX_TRACE_TICKS = 100_000
"""The longest trace `show` and `replay` read (a counterexample is a shortest path: real
ones are far shorter)."""
MAX_TRACE_BYTES = 4 * MAX_INPUT_BYTES
"""A trace embeds its tree and spec, each up to `MAX_INPUT_BYTES`."""

STATUSES = ("IDLE", "RUNNING", "SUCCESS", "FAILURE")
OUTCOMES = ("RUNNING", "SUCCESS", "FAILURE")
RETURNED = ("NONE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED")
PRESENCE = ("absent", "empty", "set")
_UID = re.compile(r"[1-9][0-9]{0,8}\Z")
_HAVOC_TICK = re.compile(re.escape(tick_name(0)).replace("0", "[0-9]{1,4}"))
_HINT = "traces are written by `btverify check --trace-dir DIR`; write it again rather " \
        "than editing it"


def _relative(path: str, base: str | None) -> str:
    if base is None or not path:
        return path
    return os.path.relpath(os.path.abspath(path), os.path.abspath(base)).replace(os.sep, "/")


def _source_json(source: SourceFile, base: str | None) -> dict:
    entry = {"role": source.role, "path": _relative(source.path, base),
             "sha256": source.digest}
    try:
        entry["text"] = source.content.decode("utf-8")
    except UnicodeDecodeError:
        entry["base64"] = base64.b64encode(source.content).decode("ascii")
    return entry


def to_json(trace: Trace, relative_to: str | None = None) -> dict[str, Any]:
    """The JSON object of `trace`; paths relative to the directory `relative_to` (None:
    as the trace names them)."""
    def rel(path: str) -> str:
        return _relative(path, relative_to)

    return {
        "format": TRACE_FORMAT, "version": TRACE_VERSION,
        "property": trace.property, "formula": trace.formula, "kind": trace.kind,
        "tree": rel(trace.tree), "spec": rel(trace.spec), "main_tree": trace.main_tree,
        "loop_start": trace.loop_start,
        "sources": [_source_json(s, relative_to) for s in trace.sources],
        "variables": [{"name": v.name, "label": v.label, "group": v.group}
                      for v in trace.variables],
        "nodes": [{"path": n.path, "id": n.id, "file": rel(n.location.file),
                   "line": n.location.line, "column": n.location.column, "xml": n.xml}
                  for n in trace.nodes],
        "instances": [{"uid": i.uid, "parent": i.parent, "path": i.path, "id": i.id,
                       "name": i.name, "kind": i.kind, "file": rel(i.location.file),
                       "line": i.location.line, "column": i.location.column,
                       "ports": dict(i.ports)}
                      for i in trace.instances],
        "initial": dict(trace.initial),
        "steps": [{"tick": s.tick, "inputs": dict(s.inputs), "state": dict(s.state)}
                  for s in trace.steps],
        "replay": dict(trace.replay),
    }


def dumps(trace: Trace, relative_to: str | None = None) -> str:
    return json.dumps(to_json(trace, relative_to), indent=1, ensure_ascii=False) + "\n"


# -- reading -------------------------------------------------------------------------


@dataclass(frozen=True)
class _Text:
    """The raw text of a trace file, to place an error at the text it is about."""

    path: str
    raw: str

    def at(self, *needles: str) -> Location:
        """Where the first of `needles` (JSON strings, tried as written and escaped)
        first occurs; the start of the file when none does."""
        for needle in needles:
            for form in (json.dumps(needle, ensure_ascii=False), json.dumps(needle)):
                offset = self.raw.find(form)
                if offset >= 0:
                    line = self.raw.count("\n", 0, offset) + 1
                    column = offset - (self.raw.rfind("\n", 0, offset) + 1) + 1
                    return Location(self.path, line, column)
        return Location(self.path, 1, 1)


@dataclass(frozen=True)
class _Field:
    """A JSON object of a trace file, read with the type each field must have."""

    value: Mapping[str, Any]
    name: str
    text: _Text

    def error(self, key: str, problem: str, *near: str) -> InputError:
        dotted = f"{self.name}.{key}" if self.name else key
        return InputError(f"malformed trace file: `{dotted}` {problem}",
                          self.text.at(*near, key), hint=_HINT)

    def get(self, key: str, kind: type | tuple[type, ...], optional: bool = False) -> Any:
        if key not in self.value or (optional and self.value[key] is None):
            if optional:
                return None
            raise self.error(key, "is missing")
        value = self.value[key]
        kinds = kind if isinstance(kind, tuple) else (kind,)
        if isinstance(value, bool) or not isinstance(value, kinds):
            raise self.error(key, f"must be {' or '.join(_JSON_TYPES[k] for k in kinds)}")
        return value

    def items(self, key: str, optional: bool = False) -> list[_Field]:
        """The objects of the array at `key`."""
        values = self.get(key, list, optional) or []
        fields = []
        for index, item in enumerate(values):
            name = f"{self.name + '.' if self.name else ''}{key}[{index}]"
            if not isinstance(item, dict):
                raise InputError(f"malformed trace file: `{name}` must be an object",
                                 self.text.at(key), hint=_HINT)
            fields.append(_Field(item, name, self.text))
        return fields


_JSON_TYPES = {str: "a string", int: "an integer", dict: "an object", list: "an array"}


def _check_state(state: Mapping[str, Any], where: _Field, key: str) -> None:
    """Every value of a state is a string, a number, a boolean or null."""
    for name, value in state.items():
        if value is not None and not isinstance(value, (str, int, float, bool)):
            raise where.error(key, f"has `{name}` = {json.dumps(value)}: a value is a "
                              "string, a number or a boolean", name)


def _check_meanings(state: Mapping[str, Any], table: VariableTable, where: _Field,
                    key: str) -> None:
    """Every name of a state is a variable of the compiled tree, with a value it takes."""
    for name, value in state.items():
        meaning = table.meaning(name)
        problem = ("it names no variable of the trace's tree (no node of the tree has "
                   "that uid, or no entry, world variable or sensor has that name)"
                   if meaning is None else _value_problem(meaning, value))
        if problem:
            raise where.error(key, f"has `{name}` = {json.dumps(value)}: {problem}", name)


def _value_problem(meaning: Variable, value: Any) -> str:
    if isinstance(meaning, NodeStatus) and value not in STATUSES:
        return f"a status is one of {', '.join(STATUSES)}"
    if isinstance(meaning, NodeEvent) and not isinstance(value, bool):
        return "an event is true or false"
    if isinstance(meaning, NodeReturned) and value not in RETURNED:
        return f"a result is one of {', '.join(RETURNED)}"
    if isinstance(meaning, EntryPresence) and value not in PRESENCE:
        return f"a presence is one of {', '.join(PRESENCE)}"
    if meaning == ErrorFlag() and not isinstance(value, bool):
        return "the error flag is true or false"
    return ""


def _check_choice(choice: _Field) -> None:
    choice.get("sensors", dict, optional=True)
    choice.get("writes", dict, optional=True)
    outcomes = choice.get("outcomes", dict, optional=True) or {}
    for uid, answers in outcomes.items():
        if not _UID.match(uid):
            raise choice.error("outcomes", f"is keyed by `{uid}`, not a node uid", uid)
        if not isinstance(answers, list) or not answers or not all(
                _is_answer(answer) for answer in answers):
            raise choice.error("outcomes", f"gives node {uid} {json.dumps(answers)}: each "
                               f"node needs a list of answers ({', '.join(OUTCOMES)}, "
                               "a havoc node's choices, true or false for a reading)", uid)


def _is_answer(answer: object) -> bool:
    """A choice the compiled system makes for a node: a leaf's outcome, a havoc node's
    child ("none", "tick N"), halt (a boolean) or result (SKIPPED too), a reading."""
    if isinstance(answer, bool):
        return True
    return isinstance(answer, str) and (answer in HAVOC_RESULTS or answer == HAVOC_NOTHING
                                        or _HAVOC_TICK.fullmatch(answer) is not None)


def _sources(top: _Field, base: str) -> tuple[SourceFile, ...]:
    sources: list[SourceFile] = []
    seen: set[str] = set()
    for entry in top.items("sources"):
        role = entry.get("role", str)
        if role not in ROLES:
            raise entry.error("role", f"is `{role}`, not one of {', '.join(ROLES)}", role)
        path, digest = entry.get("path", str), entry.get("sha256", str)
        text, encoded = entry.get("text", str, True), entry.get("base64", str, True)
        if text is not None:
            content = text.encode("utf-8")
        elif encoded is not None:
            try:
                content = base64.b64decode(encoded, validate=True)
            except (binascii.Error, ValueError):
                raise entry.error("base64", "is not base64") from None
        else:
            raise entry.error("text", "is missing (and there is no `base64`)")
        if sha256(content) != digest:
            raise entry.error("sha256", f"does not match the content of {path}: the trace "
                              "was edited", digest)
        if not path or os.path.isabs(path) or path in seen:
            raise entry.error("path", f"is {json.dumps(path)}: each source has its own path, "
                              "relative to the trace file", path)
        seen.add(path)
        sources.append(SourceFile(role, _resolved(path, base), content, digest))
    for role, named in (("tree", top.value.get("tree")), ("spec", top.value.get("spec"))):
        if [s.role for s in sources].count(role) != 1 or next(
                s.path for s in sources if s.role == role) != _resolved(str(named), base):
            raise top.error("sources", f"must record the trace's {role} once, at the path "
                            f"its `{role}` field names")
    return tuple(sources)


def _resolved(path: str, base: str) -> str:
    return os.path.normpath(os.path.join(base, path)) if path else path


def from_json(data: Any, path: str, raw: str = "",
              variables: Callable[[Trace], VariableTable] | None = None) -> Trace:
    """Read a trace object of the file `path` (whose text is `raw`); `variables`: see
    the module docstring."""
    text = _Text(path, raw)
    where = Location(path, 1, 1)
    if not isinstance(data, dict) or data.get("format") != TRACE_FORMAT:
        raise InputError("not a btverify trace file", where,
                         hint="traces are written by `btverify check --trace-dir DIR`")
    version = data.get("version")
    if version != TRACE_VERSION or isinstance(version, bool):
        raise InputError(f"trace format version {json.dumps(version)} is not supported "
                         f"(this btverify reads version {TRACE_VERSION})", text.at("version"),
                         hint="write the trace again with this btverify")
    base = os.path.dirname(path)
    top = _Field(data, "", text)
    raw_steps = top.items("steps")
    if not raw_steps:
        raise top.error("steps", "lists no tick")
    if len(raw_steps) > MAX_TRACE_TICKS:
        raise top.error("steps", f"lists {len(raw_steps)} ticks, more than the "
                        f"{MAX_TRACE_TICKS} a trace may have")
    steps = []
    for index, step in enumerate(raw_steps):
        tick = step.get("tick", int)
        if tick != index + 1:
            raise step.error("tick", f"is {tick}; the ticks of a trace are 1, 2, 3, ...")
        state = step.get("state", dict)
        _check_state(state, step, "state")
        steps.append(TraceStep(tick, step.get("inputs", dict), state))
    initial = top.get("initial", dict)
    _check_state(initial, top, "initial")
    loop_start = top.get("loop_start", int, optional=True)
    if loop_start is not None and not 0 <= loop_start < len(steps):
        raise top.error("loop_start", f"is {loop_start}, not the index of a step")
    replay = _Field(top.get("replay", dict), "replay", text)
    choices = replay.items("choices")
    if len(choices) != len(steps):
        raise replay.error("choices", f"lists {len(choices)} ticks, the trace {len(steps)}")
    for choice in choices:
        _check_choice(choice)
    havoc = replay.get("havoc", list, optional=True) or []
    if not all(isinstance(node_id, str) for node_id in havoc):
        raise replay.error("havoc", "must list node IDs")
    trace = Trace(
        property=top.get("property", str), formula=top.get("formula", str),
        tree=_resolved(top.get("tree", str), base), spec=_resolved(top.get("spec", str), base),
        main_tree=top.get("main_tree", str), kind=top.get("kind", str),
        initial=initial, steps=tuple(steps),
        variables=tuple(Variable(v.get("name", str), v.get("label", str),
                                 v.get("group", str)) for v in top.items("variables")),
        nodes=tuple(NodeRef(n.get("path", str), n.get("id", str),
                            Location(_resolved(n.get("file", str), base), n.get("line", int),
                                     n.get("column", int)), n.get("xml", str))
                    for n in top.items("nodes")),
        loop_start=loop_start, replay=replay.value, sources=_sources(top, base),
        instances=_instances(top, base))
    return trace if variables is None else _bound(trace, variables(trace), top, raw_steps)


def _bound(trace: Trace, table: VariableTable, top: _Field, raw_steps: list[_Field]
           ) -> Trace:
    """`trace` with the meanings of its state names, each checked against `table`."""
    _check_meanings(trace.initial, table, top, "initial")
    for step, raw in zip(trace.steps, raw_steps):
        _check_meanings(step.state, table, raw, "state")
    names = {name for step in trace.steps for name in step.state} | set(trace.initial)
    return replace(trace, meanings={name: table.meaning(name) for name in names})


def _instances(top: _Field, base: str) -> tuple[InstanceRef, ...]:
    instances = []
    for entry in top.items("instances", optional=True):
        uid, parent = entry.get("uid", int), entry.get("parent", int)
        if uid != len(instances) + 1:
            raise entry.error("uid", f"is {uid}; instances are listed by uid 1, 2, 3, ...")
        if not 0 <= parent < uid or (parent == 0) != (uid == 1):
            raise entry.error("parent", f"is {parent}, not the uid of an earlier instance")
        ports = entry.get("ports", dict)
        if not all(isinstance(value, str) for value in ports.values()):
            raise entry.error("ports", "must map port names to strings")
        instances.append(InstanceRef(
            uid, parent, entry.get("path", str), entry.get("id", str), entry.get("name", str),
            entry.get("kind", str), Location(_resolved(entry.get("file", str), base),
                                             entry.get("line", int), entry.get("column", int)),
            tuple(ports.items())))
    return tuple(instances)


def read_trace(path: str, variables: Callable[[Trace], VariableTable] | None = None
               ) -> Trace:
    data, text = read_json(path, "trace", limit=MAX_TRACE_BYTES,
                           hint="traces are written by `btverify check --trace-dir DIR`")
    return from_json(data, path, text, variables)


def is_trace_file(path: str) -> bool:
    """Whether the file at `path` is a trace btverify wrote (any version)."""
    try:
        data, _ = read_json(path, "trace", limit=MAX_TRACE_BYTES)
    except InputError:
        return False
    return isinstance(data, dict) and data.get("format") == TRACE_FORMAT
