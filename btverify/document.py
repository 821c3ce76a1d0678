"""The immutable syntax tree of a BehaviorTree.CPP XML document.

Everything downstream (lint, expansion, executor, compiler) reads these objects and
never the XML. A `Node` is exactly what the XML element says, normalised across the
compact (`<Sequence>`) and explicit (`<Control ID="Sequence">`) notations, with the
place it came from. Nodes are frozen and hashable, so a tree can be used as a cache
key and walked without defensive copies.

Attribute classes follow BehaviorTree.CPP 4.8 `xml_parsing.cpp`:

* `ports`       every attribute that is not `ID`, `name`, a pre/post condition
                (`_skipIf` ...), or editor metadata; SubTree remapping attributes
                (`in="{x}"`, `_autoremap`) are ports of the SubTree node;
* `conditions`  `_failureIf _successIf _skipIf _while _onSuccess _onFailure _onHalted
                _post`, in the order they were written;
* `metadata`    attributes Groot/Groot2 add (`_description`, `_collapsed`, `_uid`, ...),
                kept so that nothing a user wrote is lost, ignored by the semantics.
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Iterator, Mapping


@dataclass(frozen=True, slots=True, order=True)
class Location:
    """A position in a source file; `line` and `column` are 1-based."""

    file: str
    line: int
    column: int = 1

    def __str__(self) -> str:
        return f"{self.file}:{self.line}:{self.column}"


class NodeKind(enum.Enum):
    """BehaviorTree.CPP `NodeType`, as the catalogue or a TreeNodesModel declares it."""

    ACTION = "Action"
    CONDITION = "Condition"
    CONTROL = "Control"
    DECORATOR = "Decorator"
    SUBTREE = "SubTree"


CONDITION_ATTRIBUTES = (
    "_failureIf", "_successIf", "_skipIf", "_while",
    "_onSuccess", "_onFailure", "_onHalted", "_post",
)
"""Pre-conditions (first four) and post-conditions, in BT.CPP's evaluation order."""


@dataclass(frozen=True, slots=True)
class Node:
    """One element of a `<BehaviorTree>`.

    `id` is the registration ID (`Sequence`, `MoveBase`, or the tree ID a `<SubTree>`
    refers to); `tag` is the element name as written (`Sequence`, `Action`, `SubTree`,
    ...). `kind` is the kind the explicit notation states (`<Action ID=..>`), else None:
    the catalogue or a TreeNodesModel resolves it.
    """

    tag: str
    id: str
    name: str | None
    location: Location
    kind: NodeKind | None = None
    ports: tuple[tuple[str, str], ...] = ()
    conditions: tuple[tuple[str, str], ...] = ()
    metadata: tuple[tuple[str, str], ...] = ()
    children: tuple["Node", ...] = ()

    @property
    def display_name(self) -> str:
        """The `name` attribute, else the ID (what BT.CPP shows and uses in paths)."""
        return self.name if self.name else self.id

    def port(self, name: str, default: str | None = None) -> str | None:
        for key, value in self.ports:
            if key == name:
                return value
        return default

    def condition(self, name: str) -> str | None:
        for key, value in self.conditions:
            if key == name:
                return value
        return None

    def walk(self) -> Iterator["Node"]:
        """Pre-order, iteratively (trees of depth in the hundreds must not recurse)."""
        stack = [self]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(node.children))


@dataclass(frozen=True, slots=True)
class PortDeclaration:
    """A port a node type declares, whoever declares it: a `<TreeNodesModel>` (or a
    SubTree's model), a node kind's `providedPorts()` in the registry (`btverify.nodes`),
    a spec's `behaves_as` node (its target's ports under its own names).

    `direction` is "input", "output" or "inout"; `type` the C++ type (None: untyped);
    `default` the default value as a string (None: none). `required` and `filled` are
    what the registry knows and a model does not say (False there): `required`, an input
    the node's `tick()` cannot do without (BT.CPP has no such flag; ports a node reads
    only if present are not required); `filled`, a port the application fills when the
    tree leaves it out (Nav2 reads `goal`, `server_timeout`, frames... from its
    parameters or bt_navigator's blackboard), so leaving it out is not a mistake.
    """

    name: str
    direction: str
    type: str | None = None
    default: str | None = None
    description: str | None = None
    required: bool = False
    filled: bool = False


@dataclass(frozen=True, slots=True)
class NodeModel:
    """A node type declared in `<TreeNodesModel>` (Groot 1, Groot2, or a .btproj)."""

    id: str
    kind: NodeKind
    ports: tuple[PortDeclaration, ...]
    location: Location


@dataclass(frozen=True, slots=True)
class TreeDef:
    """One `<BehaviorTree ID=..>`; `root` is its single child element."""

    id: str
    root: Node | None
    location: Location


@dataclass(frozen=True, slots=True)
class Note:
    """Something the loader did or assumed that the user should know (a repair, an
    inferred format version), with where it applies."""

    location: Location
    severity: str  # "warning" | "note"
    message: str
    rule: str


@dataclass(frozen=True)
class Document:
    """A loaded file with everything it includes.

    `format_version` is 3 or 4; `format_source` says how it was decided
    ("attribute", "inferred: ...", "forced"). `trees` and `models` are in file order,
    includes merged in. `main_tree` is the ID BT.CPP would execute, or None when the
    file does not determine it (several trees, no `main_tree_to_execute`).
    """

    path: str
    format_version: int
    format_source: str
    trees: Mapping[str, TreeDef]
    models: Mapping[str, NodeModel]
    main_tree: str | None
    notes: tuple[Note, ...] = ()
    files: tuple[str, ...] = field(default=())
