"""Building the running tree from an `InstanceTree`, as BT.CPP's `createTree` does
(src/xml_parsing.cpp `createNodeFromXML`, `recursivelyCreateSubtree`).

In uid order: every SubTree instance opens a blackboard scope linked to its parent's
(remappings, `_autoremap`, literals written as strings into the child scope); every
node gets its manifest (the 4.8.2 catalogue for builtins, the `<TreeNodesModel>` for
custom nodes), its XML ports are checked against it, and each port remapped to a
blackboard key declares that entry (a strongly typed entry of another type is an
error, unless it is a string). Failures raise `CreationError` with BT.CPP's message.
"""

from __future__ import annotations

from typing import Mapping

from btverify import nodes
from btverify.convert import checked_at_creation
from btverify.document import Document, NodeKind, PortDeclaration
from btverify.executor.blackboard import Blackboard
from btverify.executor.errors import CreationError, EngineError
from btverify.executor.leaves import LeafFactory
from btverify.executor.node import NodeContext, TreeNode
from btverify.executor.registry import BUILTIN_NODES
from btverify.executor.runtime import Runtime
from btverify.executor.types import (
    STRING_TYPE, ConversionError, from_string, is_strongly_typed,
)
from btverify.instance import Instance, InstanceTree
from btverify.pointer import remapped_key, skips_creation_check


def manifest_of(document: Document,
                instance: Instance) -> Mapping[str, PortDeclaration] | None:
    """The ports BT.CPP knows for this node, or None (custom node without a model)."""
    spec = _node_type(document, instance)
    if spec is not None and instance.kind is not NodeKind.SUBTREE:
        return {port.name: port for port in spec.ports}
    model = document.models.get(instance.id)
    if model is not None and instance.kind is not NodeKind.SUBTREE:
        return {port.name: port for port in model.ports}
    return None


def _node_type(document: Document, instance: Instance) -> nodes.NodeType | None:
    return nodes.engine_type(instance.id, document.format_version, document.models)


def _constructor(document: Document, instance: Instance):
    spec = _node_type(document, instance)
    return spec.executor_class() if spec is not None and spec.executor is not None else None


class TreeBuilder:
    """Builds the `TreeNode`s of one `InstanceTree` (use `build`)."""

    def __init__(self, tree: InstanceTree, leaves: LeafFactory, runtime: Runtime,
                 root_blackboard: Blackboard):
        self.tree = tree
        self.leaves = leaves
        self.runtime = runtime
        self.scopes: dict[int, Blackboard] = {0: root_blackboard}

    def build(self) -> list[TreeNode]:
        """Every node, by uid order (index uid - 1), children linked."""
        nodes: dict[int, TreeNode] = {}
        for instance in self.tree.root.walk():
            try:
                nodes[instance.uid] = self.node(instance)
            except EngineError as error:
                raise CreationError(error.message, error.kind, instance.path,
                                    instance.node.location) from None
        for instance in self.tree.root.walk():
            nodes[instance.uid].children = [nodes[child.uid] for child in instance.children]
        return [nodes[uid] for uid in sorted(nodes)]

    def node(self, instance: Instance) -> TreeNode:
        blackboard = self.scopes[instance.scope]
        if instance.kind is NodeKind.SUBTREE:
            self.open_scope(instance, blackboard)
            context = NodeContext(self.runtime, blackboard, dict(instance.node.ports), None)
            return BUILTIN_NODES["SubTree"](instance, context)
        self.check_children(instance)
        manifest = manifest_of(self.tree.document, instance)
        ports = dict(instance.node.ports)
        if manifest is not None:
            self.check_ports(instance, manifest)
        self.declare_entries(ports, manifest or {}, blackboard)
        context = NodeContext(self.runtime, blackboard, ports, manifest)
        constructor = (_constructor(self.tree.document, instance)
                       or self.leaves.get(instance.id))
        if constructor is None:
            raise CreationError(
                f"Error at line {instance.node.location.line}: -> Node not recognized: "
                f"{instance.id}", path=instance.path, location=instance.node.location)
        return constructor(instance, context)

    def open_scope(self, instance: Instance, parent: Blackboard) -> None:
        remapping = instance.remapping
        scope = Blackboard(parent, dict(remapping.links) if remapping else {},
                           autoremap=False)
        for key, value in (remapping.literals if remapping else ()):
            scope.set(key, value, STRING_TYPE)
        scope.autoremap = bool(remapping and remapping.autoremap)
        self.scopes[instance.uid] = scope

    def check_children(self, instance: Instance) -> None:
        """BT.CPP `VerifyXML`: decorators have one child, controls at least one, leaves
        none (the line is that of the element; BT.CPP counts lines of its re-printed
        XML, which is the same for a file written one element per line). A custom node
        of no declared kind is not told it may not have children."""
        node = instance.node
        count = len(node.children)
        known = (_constructor(self.tree.document, instance) is not None
                 or instance.id in self.leaves)
        if not known:
            return
        if instance.kind is NodeKind.DECORATOR and count != 1:
            problem = "must have exactly 1 child"
        elif instance.kind is NodeKind.CONTROL and count == 0:
            problem = "must have 1 or more children"
        elif instance.kind in (NodeKind.ACTION, NodeKind.CONDITION) and count \
                and self.declared(instance):
            problem = "must not have any child"
        else:
            return
        raise CreationError(f"Error at line {node.location.line}: -> The node "
                            f"'{instance.id}' {problem}", path=instance.path,
                            location=node.location)

    def declared(self, instance: Instance) -> bool:
        """Whether the node's kind is known (builtin or in `<TreeNodesModel>`): BT.CPP
        takes it from the registration, which for an undeclared custom node with
        children must be a control or decorator (run as havoc)."""
        return instance.id in BUILTIN_NODES or instance.id in self.tree.document.models

    @staticmethod
    def check_ports(instance: Instance, manifest: Mapping[str, PortDeclaration]) -> None:
        """Every XML port is in the manifest, and a literal of a strongly typed port
        converts to its type (`convertFromString`, as `createNodeFromXML` tries it)."""
        for name, raw in instance.node.ports:
            info = manifest.get(name)
            if info is None:
                raise CreationError(
                    f"a port with name [{name}] is found in the XML (<{instance.node.tag}>, "
                    f"line {instance.node.location.line}) but not in the providedPorts() "
                    "of its registered node type.",
                    path=instance.path, location=instance.node.location)
            if skips_creation_check(raw) or not checked_at_creation(info.type):
                continue
            try:
                from_string(raw, info.type)
            except ConversionError:
                raise CreationError(
                    f"The port with name \"{name}\" and value \"{raw}\" can not be "
                    f"converted to {info.type}", kind="BT::LogicError",
                    path=instance.path, location=instance.node.location) from None

    @staticmethod
    def declare_entries(ports: Mapping[str, str], manifest: Mapping[str, PortDeclaration],
                        blackboard: Blackboard) -> None:
        for name, raw in ports.items():
            key = remapped_key(name, raw)
            if key is None:
                continue
            info = manifest.get(name)
            port_type = info.type if info is not None else None
            existing = blackboard.get_entry(key)
            if existing is None:
                blackboard.create_entry(key, port_type)
                continue
            if (is_strongly_typed(existing.declared) and is_strongly_typed(port_type)
                    and existing.declared != port_type and existing.declared != STRING_TYPE):
                raise CreationError(
                    f"The creation of the tree failed because the port [{key}] was "
                    f"initially created with type [{existing.declared}] and, later type "
                    f"[{port_type}] was used somewhere else.")


def check_portless_leaf(instance: Instance) -> None:
    """The `CreationError` of a leaf registered with no ports (as the binding registers a
    scenario's leaves) that the XML gives a port."""
    TreeBuilder.check_ports(instance, {})
