"""What each variable of a compiled tree stands for.

Every state variable and input a compilation declares has a frozen descriptor saying what
it is about: a node's status, memory or observed event, a blackboard entry (scope, key)
and its bookkeeping, a world variable, a sensor sample, a leaf's choice, a port write,
the error flags. Its `name` is the variable's name in the IR, in reports and in trace
files; names are made here, from descriptors, and never read back: a consumer that needs
to know what a name stands for asks the compilation's `VariableTable`.

`group` is the timeline group of a trace (`btverify.trace.model.GROUPS`) for what a
timeline shows, None for what it leaves out (node memories, bookkeeping).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterable, Iterator, Mapping

EVENT_KINDS = ("ticked", "started", "halted")
"""The events of a node in one tick that properties observe."""


@dataclass(frozen=True)
class Variable:
    """What a variable stands for. Subclasses give `name` and `group`."""

    @property
    def name(self) -> str:
        raise NotImplementedError

    @property
    def group(self) -> str | None:
        return None


@dataclass(frozen=True)
class OfNode(Variable):
    """About the node instance of uid `uid`."""

    uid: int


@dataclass(frozen=True)
class NodeStatus(OfNode):
    """The status of a node after the tick."""

    @property
    def name(self) -> str:
        return f"status.{self.uid}"

    @property
    def group(self) -> str:
        return "status"


@dataclass(frozen=True)
class NodeMemory(OfNode):
    """A member of a node's model (`what`: index, count, timer, ...)."""

    what: str

    @property
    def name(self) -> str:
        return f"{self.what}.{self.uid}"


@dataclass(frozen=True)
class NodeEvent(OfNode):
    """Observed: the node was ticked / started / halted while RUNNING in the last tick."""

    kind: str

    def __post_init__(self):
        if self.kind not in EVENT_KINDS:
            raise ValueError(f"unknown event {self.kind!r}; events: {', '.join(EVENT_KINDS)}")

    @property
    def name(self) -> str:
        return f"obs.{self.kind}.{self.uid}"

    @property
    def group(self) -> str:
        return "event"


@dataclass(frozen=True)
class NodeReturned(OfNode):
    """Observed: what the node returned in the last tick (NONE if not ticked)."""

    @property
    def name(self) -> str:
        return f"obs.returned.{self.uid}"

    @property
    def group(self) -> str:
        return "status"


@dataclass(frozen=True)
class _OfEntry(Variable):
    """About the blackboard entry `key` of `scope` (0: the root blackboard, else the
    uid of the SubTree instance that owns it)."""

    scope: int
    key: str

    @property
    def suffix(self) -> str:
        return self.key if self.scope == 0 else f"{self.scope}.{self.key}"


@dataclass(frozen=True)
class Entry(_OfEntry):
    """The value of a blackboard entry."""

    @property
    def name(self) -> str:
        return f"bb.{self.suffix}"

    @property
    def group(self) -> str:
        return "blackboard"


@dataclass(frozen=True)
class EntryPresence(_OfEntry):
    """Whether a blackboard entry is absent, empty or set."""

    @property
    def name(self) -> str:
        return f"presence.{self.suffix}"


@dataclass(frozen=True)
class EntryHeld(_OfEntry):
    """The C++ type of the value an entry holds."""

    @property
    def name(self) -> str:
        return f"held.{self.suffix}"


@dataclass(frozen=True)
class EntryDeclared(_OfEntry):
    """The C++ type an entry was declared with."""

    @property
    def name(self) -> str:
        return f"declared.{self.suffix}"


@dataclass(frozen=True)
class World(Variable):
    """A world variable of the spec."""

    world: str

    @property
    def name(self) -> str:
        return f"world.{self.world}"

    @property
    def group(self) -> str:
        return "world"


@dataclass(frozen=True)
class SensorSample(Variable):
    """Input: the sample of a sensor in one tick."""

    sensor: str

    @property
    def name(self) -> str:
        return f"sensor.{self.sensor}"

    @property
    def group(self) -> str:
        return "input"


@dataclass(frozen=True)
class SensorObserved(Variable):
    """Observed: the sample of a sensor in the last tick, for a property."""

    sensor: str

    @property
    def name(self) -> str:
        return f"obs.sensor.{self.sensor}"

    @property
    def group(self) -> str:
        return "sensor"

    @property
    def sample(self) -> SensorSample:
        return SensorSample(self.sensor)


@dataclass(frozen=True)
class PreviousSample(Variable):
    """The sample of a constrained sensor in the previous tick."""

    sensor: str

    @property
    def name(self) -> str:
        return f"prev.sensor.{self.sensor}"


@dataclass(frozen=True)
class FirstTick(Variable):
    """No tick has happened yet."""

    @property
    def name(self) -> str:
        return "first_tick"


@dataclass(frozen=True)
class ErrorFlag(Variable):
    """The last tick raised an error (of `kind`, when given)."""

    kind: str | None = None

    @property
    def name(self) -> str:
        return "error" if self.kind is None else f"error.{self.kind}"

    @property
    def group(self) -> str | None:
        return "error" if self.kind is None else None


@dataclass(frozen=True)
class RunEnded(Variable):
    """The root has completed in this tick or before: the run is over (run model
    "once")."""

    @property
    def name(self) -> str:
        return "ended"


@dataclass(frozen=True)
class _Numbered(Variable):
    """An input that a tick may create several times: the `index`th of its stem."""

    index: int = field(default=1, kw_only=True)

    @property
    def stem(self) -> str:
        raise NotImplementedError

    @property
    def name(self) -> str:
        return self.stem if self.index == 1 else f"{self.stem}#{self.index}"

    @property
    def group(self) -> str:
        return "input"


@dataclass(frozen=True)
class Choice(_Numbered):
    """Input: a choice of a node in the tick (a leaf's outcome, a havoc control's)."""

    uid: int

    @property
    def stem(self) -> str:
        return f"choice.{self.uid}"


@dataclass(frozen=True)
class PortWrite(_Numbered):
    """Input: the value a leaf without a model writes to an output port."""

    uid: int
    port: str

    @property
    def stem(self) -> str:
        return f"write.{self.uid}.{self.port}"


@dataclass(frozen=True)
class Internal(_Numbered):
    """Any other variable of the model (leaf-model counters, stored results, an
    undecided string comparison), named by its `text`."""

    text: str

    @property
    def stem(self) -> str:
        return self.text

    @property
    def group(self) -> str | None:
        return None


@dataclass(frozen=True)
class VariableTable:
    """The descriptor of every variable of one compilation, by name, in declaration
    order; `possible` adds the observations a property could ask for (each node's
    events and result, each sensor's sample) that this compilation did not declare."""

    by_name: Mapping[str, Variable]
    possible: Mapping[str, Variable] = field(default_factory=dict)

    @staticmethod
    def of(declared: Iterable[Variable], possible: Iterable[Variable] = ()) -> "VariableTable":
        table = {v.name: v for v in declared}
        return VariableTable(table, {v.name: v for v in possible if v.name not in table})

    def __getitem__(self, name: str) -> Variable:
        return self.by_name[name]

    def __contains__(self, name: object) -> bool:
        return name in self.by_name

    def __iter__(self) -> Iterator[Variable]:
        return iter(self.by_name.values())

    def __len__(self) -> int:
        return len(self.by_name)

    def meaning(self, name: str) -> Variable | None:
        """What `name` stands for, declared or a possible observation; None if neither."""
        return self.by_name.get(name) or self.possible.get(name)
