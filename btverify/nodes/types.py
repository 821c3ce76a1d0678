"""The record of one node kind: `NodeType`, with its ports (`PortDeclaration`), where its two
implementations live (`Implementation`), and when it may return SKIPPED (`Skipping`).

A `NodeType` is immutable and complete: its registration ID and kind, its ports with
defaults, how many children it takes, the reference-executor class and the compiler
model that give it semantics, the source file (BT.CPP or Nav2, with the commit) both
follow, when it may skip, and what it can return (for lint). Implementations are named
by module and attribute and imported on first use, so that reading the registry (lint,
expansion) does not import the compiler, and the compiler's modules may read the
registry without an import cycle.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from typing import Callable

from btverify.document import NodeKind, PortDeclaration

StatusSet = frozenset
"""A set of the statuses "SUCCESS", "FAILURE", "RUNNING", "SKIPPED"."""


@dataclass(frozen=True)
class Implementation:
    """An attribute of a module, imported when first needed; `key` indexes it when the
    attribute is a table (the compiler's `SWITCHES`)."""

    module: str
    attribute: str
    key: str | None = None

    def load(self) -> object:
        value = getattr(importlib.import_module(self.module), self.attribute)
        return value if self.key is None else value[self.key]


@dataclass(frozen=True)
class Skipping:
    """When a node of this kind may return SKIPPED, besides its own `_skipIf`/`_while`.

    `always`: the kind returns SKIPPED by itself (RunOnce, SkipUnlessUpdated). `port`:
    it does when this port is the literal SKIPPED (Precondition `else`, Loop `if_empty`).
    `absorbs`: a SKIPPED child never makes it return SKIPPED (KeepRunningUntilFailure
    turns it into RUNNING, PersistentSequence moves on and returns SUCCESS); otherwise a
    node with children may pass a child's SKIPPED on.
    """

    always: bool = False
    port: str | None = None
    absorbs: bool = False


OutcomeRule = Callable[[list[StatusSet]], StatusSet]
"""What a node returns given what each of its children can return (lint's analysis)."""


@dataclass(frozen=True)
class NodeType:
    """One node kind of one pack. `compiler` names a `NodeCompiler` instance, or a class
    taking the tick period when `timed`. `outcomes` None: any status. `advances`: for a
    control that ticks its next child only after this status of the previous one
    ("SUCCESS" for sequences, "FAILURE" for fallbacks), else None. `versions`: the
    BT.CPP format versions whose factory registers this ID (BT.CPP packs), `replaced_by`
    the v4 ID of a v3-only ID. `unsupported`: why btverify has no semantics for this
    kind (then `executor` and `compiler` are None)."""

    id: str
    kind: NodeKind
    ports: tuple[PortDeclaration, ...]
    min_children: int
    max_children: int | None
    source: str
    pack: str
    executor: Implementation | None
    compiler: Implementation | None
    timed: bool = False
    skipping: Skipping = field(default_factory=Skipping)
    outcomes: OutcomeRule | None = None
    advances: str | None = None
    versions: frozenset[int] = frozenset()
    replaced_by: str | None = None
    unsupported: str = ""

    def port(self, name: str) -> PortDeclaration | None:
        for candidate in self.ports:
            if candidate.name == name:
                return candidate
        return None

    def executor_class(self) -> type:
        return self.executor.load()

    def node_compiler(self, tick_period_ms: int):
        """The compiler model of this kind (built with the tick period when timed)."""
        model = self.compiler.load()
        return model(tick_period_ms) if self.timed else model
