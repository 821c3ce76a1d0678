"""The checks every `btverify check` decides besides the spec's properties.

* `never_throws`: no tick raises a run-time error (BT.CPP throws an exception there:
  a script error, a failed conversion, an `IfThenElse` whose condition returned SKIPPED,
  ...; the error sites of kind "runtime" of the compiled tree);
* `stays_in_range`: no value leaves the range (or closed string domain) its spec
  declares (sites of kind "range"). BT.CPP has no such limit: it is the abstraction's,
  and a run that would leave it cannot be followed further.

Both are safety queries over the compiled system's `error` variables, reported like any
property (`Compilation.error`). A counterexample ends with the tick that raises; its
trace carries an `ends_with` record (the error, its XML location, and for a range the variable and what
it allows) that `check_ending` compares with the reference executor on replay: the
executor must raise in that tick, or hold a value outside the range after it. The state
the compiler shows after that tick is not compared, since the tick did not complete.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Mapping, Sequence

from btverify.compiler.context import ErrorSite
from btverify.compiler.variables import Entry, Variable, World
from btverify.document import Location
from btverify.engines import SafetyQuery
from btverify.ir.expr import IntSort, evaluate
from btverify.ir.system import default_value
from btverify.properties import ast
from btverify.properties.translate import SAFETY, Translation


@dataclass(frozen=True)
class BuiltinCheck:
    """A built-in check: its name in reports, the error-site kinds it forbids, and the
    sentence a report shows."""

    name: str
    kinds: tuple[str, ...]
    sentence: str


NEVER_THROWS = BuiltinCheck(
    "never_throws", ("runtime",),
    "The tree never throws a run-time error (BT.CPP would raise an exception).")
STAYS_IN_RANGE = BuiltinCheck(
    "stays_in_range", ("range",),
    "Every blackboard entry and world variable stays within the range its spec declares.")
CHECKS = (NEVER_THROWS, STAYS_IN_RANGE)


def translation(compilation, check: BuiltinCheck) -> Translation:
    """The safety query "no state after a tick that raised an error of `check`'s kinds";
    its searched formula is TRUE, the bad states being given in the IR directly."""
    bad = compilation.error(check.kinds)
    return Translation(SAFETY, SafetyQuery(compilation.system, bad), ast.TRUE, ())


def site_reached(compilation, before: Mapping[str, Any],
                 inputs: Mapping[str, Any]) -> ErrorSite | None:
    """The error site a tick raises, from the state before it and its inputs (an input
    not given takes its default value): the first site whose condition holds."""
    values = dict(before)
    values.update((i.name, inputs.get(i.name, default_value(i.sort)))
                  for i in compilation.system.inputs)
    return next((site for site in compilation.error_sites
                 if evaluate(site.condition, values)), None)


def ending(compilation, site: ErrorSite) -> dict:
    """The `ends_with` record of a trace whose last tick reaches `site` (JSON)."""
    record: dict[str, Any] = {"kind": site.kind, "message": site.message}
    if site.location is not None:
        record.update(file=site.location.file, line=site.location.line,
                      column=site.location.column)
    if site.variable is not None:
        sort = compilation.system.declaration(site.variable).sort
        record["variable"] = site.variable
        if isinstance(sort, IntSort):
            record["range"] = [sort.low, sort.high]
        else:
            record["values"] = list(sort.values())
    return record


def location_of(record: Mapping[str, Any]) -> Location | None:
    if "file" not in record:
        return None
    return Location(record["file"], record.get("line", 0), record.get("column", 0))


def check_ending(record: Mapping[str, Any], error, board, world: Mapping[str, Any],
                 variable: Variable | None, passed: Sequence[Any] = ()) -> str:
    """How the executor's last tick differs from the trace's `ends_with` record ("" when
    it agrees): `error` is what the executor raised in that tick (or None), `board` its
    root blackboard, `world` the world variables, `variable` what the record's
    `variable` stands for (from the compilation's `VariableTable`), `passed` the values
    it held during the tick (`ending_value` after each node's tick or halt): a value
    leaves its domain when it does so at any moment of the tick, as the compiled system
    cuts the run at the write."""
    if record.get("kind") == "runtime":
        if error is None:
            return f"the trace ends with the error \"{record.get('message')}\"; " \
                   "the executor raised none"
        return ""
    value = _value(variable, board, world)
    if value is _UNKNOWN:
        return ""
    if all(_inside(record, seen) for seen in [*passed, value] if seen is not _UNKNOWN):
        return (f"the trace ends with {record.get('variable')} leaving its domain; "
                f"the executor holds {value!r}, which is inside it")
    return ""


def ending_value(variable: Variable | None, board, world: Mapping[str, Any]):
    """The executor's value of `variable`, the variable of an `ends_with` record
    (`_UNKNOWN` for a runtime record or an entry of a SubTree scope)."""
    return _value(variable, board, world)


def _inside(record: Mapping[str, Any], value) -> bool:
    if "range" in record:
        low, high = record["range"]
        return isinstance(value, int) and not isinstance(value, bool) and low <= value <= high
    return value in record.get("values", ())


_UNKNOWN = object()


def _value(variable: Variable | None, board, world: Mapping[str, Any]):
    """The executor's value of a world variable or a root blackboard entry; `_UNKNOWN`
    for entries of SubTree scopes and anything else."""
    if isinstance(variable, World):
        return world.get(variable.world, _UNKNOWN)
    if isinstance(variable, Entry) and variable.scope == 0:
        entry = board.get_entry(variable.key)
        return _UNKNOWN if entry is None else entry.value
    return _UNKNOWN
