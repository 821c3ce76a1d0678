"""The trace model: what a violating run did, tick by tick, and what it was found on.

A `Trace` is self-contained: the files it comes from (`sources`: the tree, its includes,
the spec and its imports, each with its content and SHA-256), the property, every tick's
choices (`inputs`: sensor samples, leaf outcomes) and the state after it, the variables
worth showing (with a label and a group: status, event, blackboard, world, sensor,
input), the XML nodes involved, and for a lasso the tick where the loop starts. Objects
are frozen; every other module of `btverify.trace` and every report format reads them.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from typing import Any, Mapping

from btverify.document import Location

GROUPS = ("input", "sensor", "status", "event", "blackboard", "world", "error", "monitor")
"""Variable groups, in the order a timeline shows them."""

ROLES = ("tree", "include", "spec", "import")
"""What a source file of a trace is to the run that found it."""


def sha256(content: bytes) -> str:
    return hashlib.sha256(content).hexdigest()


@dataclass(frozen=True)
class SourceFile:
    """A file the trace was found on: its `role` (one of `ROLES`), its path (as the run
    named it; in a trace file, relative to the trace file), its content and hash."""

    role: str
    path: str
    content: bytes
    digest: str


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
class InstanceRef:
    """A node instance of the checked tree: its uid (BT.CPP's, 1 = root), its parent's
    uid (0 for the root), path, registration ID, name, kind (`NodeKind` value) and where
    it is written. What exports (SARIF code flows, HTML, Groot2 logs) draw the tree from."""

    uid: int
    parent: int
    path: str
    id: str
    name: str
    kind: str
    location: Location
    ports: tuple[tuple[str, str], ...] = ()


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
    sources: tuple[SourceFile, ...] = ()
    instances: tuple[InstanceRef, ...] = ()
    meanings: Mapping[str, Any] = field(default_factory=dict, compare=False, repr=False)
    """What each state name stands for (`btverify.compiler.variables`, from the
    compilation's table); not written to files: empty for a trace read without its
    compiled tree (`btverify.trace.variables`)."""

    @property
    def is_lasso(self) -> bool:
        return self.loop_start is not None
