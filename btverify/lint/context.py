"""What lint knows about a document: every node with its tree, and each node's declaration.

A node's *declaration* is what says which ports and how many children it may have. It
comes, first match wins, from the spec's `[nodes.ID] behaves_as` (the target's ports
under this node's names, `btverify.custom_nodes`), the node registry
(`btverify.nodes.resolve`: a BT.CPP builtin of the document's format version, or a pack
node such as Nav2's that the file's `<TreeNodesModel>` does not redeclare with another
kind), a `<TreeNodesModel>` entry, or a leaf model of the spec. A node none of these declares is an unknown custom node: rules
that need its declaration say nothing about it.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from functools import cached_property
from typing import Iterator

from btverify import nodes
from btverify.document import Document, Node, NodeKind, PortDeclaration, TreeDef
from btverify.spec.model import Environment


_LEAF_MODEL_KINDS = {"condition": NodeKind.CONDITION, "sync_action": NodeKind.ACTION,
                     "async_action": NodeKind.ACTION}


REGISTRY_ORIGINS = frozenset({"builtin", "pack", "spec node"})
"""Origins of declarations whose ports say `required` and `filled`: the registry's (and
a spec node's, which are its target's); a model's ports do not say."""


@dataclass(frozen=True, slots=True)
class Declaration:
    """A node type as lint sees it. `origin` is "builtin", "pack" (a registry pack
    beyond BT.CPP's), "spec node" (`[nodes.ID] behaves_as`), "TreeNodesModel" or "leaf
    model"; `ports` is None when the origin
    does not list ports (a leaf model), so that no port is called unknown on its
    account. `builtin` is the registry's entry for builtins and pack nodes."""

    id: str
    kind: NodeKind
    origin: str
    ports: tuple[PortDeclaration, ...] | None
    min_children: int
    max_children: int | None
    builtin: nodes.NodeType | None = None

    def port(self, name: str) -> PortDeclaration | None:
        for candidate in self.ports or ():
            if candidate.name == name:
                return candidate
        return None


def is_subtree(node: Node) -> bool:
    """A `<SubTree ID=..>` element (or v3 `<SubTreePlus ID=..>`): its `id` names a tree."""
    return node.kind is NodeKind.SUBTREE


def registration_id(node: Node) -> str:
    """The ID BT.CPP looks up in its factory: the element name for a SubTree element,
    else the node's ID."""
    return node.tag if is_subtree(node) else node.id


def _children_for(kind: NodeKind) -> tuple[int, int | None]:
    if kind in (NodeKind.ACTION, NodeKind.CONDITION):
        return 0, 0
    if kind in (NodeKind.DECORATOR, NodeKind.SUBTREE):
        return 1, 1
    return 1, None


@dataclass(frozen=True)
class LintContext:
    """The document being linted and, optionally, the spec whose leaf models it uses."""

    document: Document
    environment: Environment | None = None

    @property
    def version(self) -> int:
        return self.document.format_version

    def nodes(self) -> Iterator[tuple[TreeDef, Node]]:
        """Every node of every tree, trees in file order, nodes in pre-order."""
        for tree in self.document.trees.values():
            if tree.root is not None:
                for node in tree.root.walk():
                    yield tree, node

    def parents(self) -> Iterator[tuple[TreeDef, Node]]:
        """Every node that has child elements."""
        return ((tree, node) for tree, node in self.nodes() if node.children)

    def declaration(self, node: Node) -> Declaration | None:
        return self._declarations.get(registration_id(node))

    @cached_property
    def _declarations(self) -> dict[str, Declaration]:
        table: dict[str, Declaration] = {}
        if self.environment is not None:
            for leaf in self.environment.leaves.values():
                table[leaf.node_id] = Declaration(
                    id=leaf.node_id, kind=_LEAF_MODEL_KINDS.get(leaf.kind, NodeKind.ACTION),
                    origin="leaf model", ports=None, min_children=0, max_children=0)
        for model in self.document.models.values():
            if model.kind is NodeKind.SUBTREE:
                continue  # a SubTree's model declares the tree's ports, not a node type
            low, high = _children_for(model.kind)
            table[model.id] = Declaration(
                id=model.id, kind=model.kind, origin="TreeNodesModel",
                ports=model.ports,
                min_children=low, max_children=high)
        for spec in self._registry_types():
            table[spec.id] = Declaration(
                id=spec.id, kind=spec.kind,
                origin="builtin" if spec.id in nodes.builtins(self.version) else "pack",
                ports=spec.ports,
                min_children=spec.min_children, max_children=spec.max_children,
                builtin=spec)
        table.update(self._spec_nodes())
        return table

    def _spec_nodes(self) -> dict[str, Declaration]:
        """The spec's `behaves_as` nodes, declared as their target under their names."""
        found = {}
        for entry in (self.environment.custom_nodes.values() if self.environment else ()):
            target = (nodes.behaviour_target(entry.behaves_as, self.version)
                      if entry.behaves_as else None)
            if target is None:
                continue
            theirs = {target_port: mine for mine, target_port in entry.ports.items()}
            found[entry.node_id] = Declaration(
                id=entry.node_id, kind=target.kind, origin="spec node",
                ports=tuple(dataclasses.replace(p, name=theirs.get(p.name, p.name))
                            for p in target.ports),
                min_children=target.min_children, max_children=target.max_children)
        return found

    def _registry_types(self) -> Iterator[nodes.NodeType]:
        """The builtins of the version and the pack nodes the document uses (entries
        without BT.CPP `versions`; not the legacy v3 IDs, which BT.CPP 3.8 no longer
        registers: lint names their successor)."""
        builtins = nodes.builtins(self.version)
        yield from builtins.values()
        for node_id in sorted({node.id for _, node in self.nodes()} - set(builtins)):
            spec = nodes.resolve(node_id, self.version, self.document.models)
            if spec is not None and not spec.versions:
                yield spec
