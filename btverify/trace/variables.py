"""What a state variable of a trace stands for, read from its name.

The compiler names its state variables `status.<uid>`, `obs.<event>.<uid>` (event:
ticked, started, halted, returned), `obs.sensor.<name>`, `world.<name>`,
`bb.[<scope>.]<key>` and `presence.[<scope>.]<key>` (scope: the uid of the SubTree
instance, absent for the root blackboard) and `error`; anything else is internal to the
model (node memories, monitors). This is the one place a trace's names are read."""

from __future__ import annotations

import re
from dataclasses import dataclass

_UID = re.compile(r"[1-9][0-9]{0,8}\Z")
_NODE_EVENTS = ("ticked", "started", "halted", "returned")


@dataclass(frozen=True)
class StateName:
    """`kind`: status, ticked, started, halted, returned, sensor, world, entry, presence,
    error or internal. `uid` for node variables, `scope`/`key` for entries, `key` for
    world variables and sensors; `suffix` is the name after its first dot."""

    kind: str
    uid: int | None = None
    scope: int = 0
    key: str = ""
    suffix: str = ""


def parse_state_name(name: str) -> StateName:
    head, _, rest = name.partition(".")
    if head == "status" and _UID.match(rest):
        return StateName("status", uid=int(rest), suffix=rest)
    if head == "obs":
        kind, _, tail = rest.partition(".")
        if kind in _NODE_EVENTS and _UID.match(tail):
            return StateName(kind, uid=int(tail), suffix=rest)
        if kind == "sensor" and tail:
            return StateName("sensor", key=tail, suffix=rest)
    if head == "world" and rest:
        return StateName("world", key=rest, suffix=rest)
    if head in ("bb", "presence") and rest:
        scope, _, key = rest.partition(".")
        kind = "entry" if head == "bb" else "presence"
        if _UID.match(scope) and key:
            return StateName(kind, scope=int(scope), key=key, suffix=rest)
        return StateName(kind, key=rest, suffix=rest)
    if name == "error":
        return StateName("error")
    return StateName("internal", suffix=rest)
