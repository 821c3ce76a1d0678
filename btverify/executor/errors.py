"""What the engine throws: while building the tree, or during a tick.

BT.CPP reports these as C++ exceptions (`BT::RuntimeError`, `BT::LogicError`,
`std::logic_error`); the binding turns every one into a Python `RuntimeError`, which is
the `type` the golden traces show. `message` is BT.CPP's own text, so that a trace can be
compared with the real engine's; `path` and `location` say which node threw.
"""

from __future__ import annotations

from btverify.document import Location


class EngineError(Exception):
    """An exception BT.CPP would raise; `kind` is the C++ class (for people)."""

    type = "RuntimeError"

    def __init__(self, message: str, kind: str = "BT::RuntimeError",
                 path: str | None = None, location: Location | None = None):
        super().__init__(message)
        self.message = message
        self.kind = kind
        self.path = path
        self.location = location

    def located(self, path: str, location: Location | None) -> "EngineError":
        """Attach the node that threw, unless an inner node already did."""
        if self.path is None:
            self.path = path
            self.location = location
        return self

    def describe(self) -> str:
        """`message`, then where: for a person reading a report."""
        where = ""
        if self.path is not None:
            where = f" (node {self.path}"
            where += f" at {self.location})" if self.location else ")"
        return f"{self.message}{where}"


class TickError(EngineError):
    """Thrown inside a tick: the tick aborts, statuses stay as they were (docs/semantics/SEMANTICS.md §1.5)."""


class CreationError(EngineError):
    """Thrown while building the tree (`createTree`): nothing runs."""


def logic_error(message: str) -> TickError:
    return TickError(message, kind="BT::LogicError")


def runtime_error(message: str) -> TickError:
    return TickError(message, kind="BT::RuntimeError")
