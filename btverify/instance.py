"""The instantiated tree: what BehaviorTree.CPP builds from a Document.

`btverify.expand.expand(document)` turns the main tree into an `InstanceTree`: SubTrees
inlined, each node with the uid and full path BehaviorTree.CPP 4.8 gives it
(`TreeNode::UID()`, `TreeNode::fullPath()`), its resolved kind, and the blackboard scope
it reads and writes. Executor and compiler both consume this, never the raw Document.

Blackboard scopes: the root tree is scope 0; every SubTree instance opens a new scope
whose id is the SubTree node's uid. A SubTree instance carries its remapping rules, as
BehaviorTree.CPP applies them for the file's format version.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator

from btverify.document import Document, Node, NodeKind


@dataclass(frozen=True, slots=True)
class Remapping:
    """How a SubTree instance links its child blackboard to its parent's.

    `links`: child key -> parent key (`port="{key}"`, `port="{=}"`, and with
    `_autoremap` every key not starting with `_`, which `autoremap` records).
    `literals`: child key -> string value written into the child blackboard.
    A key written `@key` (v4) anywhere always means the root blackboard's `key`;
    that is resolved where keys are looked up, not here.
    """

    links: tuple[tuple[str, str], ...] = ()
    literals: tuple[tuple[str, str], ...] = ()
    autoremap: bool = False
    shared_blackboard: bool = False
    """v3 only: `__shared_blackboard="true"` says the SubTree uses its parent's blackboard
    itself (BT.CPP 3.8). BT.CPP 4.8 ignores the attribute and isolates the SubTree
    (docs/semantics/SEMANTICS.md §8); the consumer chooses which behaviour it follows."""


@dataclass(frozen=True, slots=True)
class Instance:
    """One node of the instantiated tree."""

    uid: int
    path: str
    node: Node
    kind: NodeKind
    tree_id: str
    scope: int
    children: tuple["Instance", ...] = ()
    remapping: Remapping | None = None  # SubTree instances only

    def __hash__(self) -> int:
        """By uid and path: the generated hash would walk the whole subtree (its
        children and their nodes), which made every cache keyed by an instance
        quadratic in the depth of the tree."""
        return hash((self.uid, self.path))

    @property
    def id(self) -> str:
        return self.node.id

    @property
    def name(self) -> str:
        return self.node.display_name

    def walk(self) -> Iterator["Instance"]:
        """Pre-order (uid order), iteratively."""
        stack = [self]
        while stack:
            inst = stack.pop()
            yield inst
            stack.extend(reversed(inst.children))


@dataclass(frozen=True)
class InstanceTree:
    """The main tree, expanded. `nodes[uid - 1]` is the instance with that uid."""

    document: Document
    main_tree: str
    root: Instance
    nodes: tuple[Instance, ...]

    def by_uid(self, uid: int) -> Instance:
        return self.nodes[uid - 1]
