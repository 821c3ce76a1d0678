"""A team's own node kinds given semantics by the spec (`[nodes.NODE_ID]`).

`with_custom_semantics(tree, env)` returns the instance tree in which every instance of
a node ID the spec says `behaves_as` a builtin or pack node *is* an instance of that
node: its ID is the target's and its ports are renamed by the spec's `ports` mapping, so
that the executor (replay, creation checks), the compiler and everything downstream
give it exactly the target's semantics. Its uid, path, instance name (the `name`
attribute; an unnamed node is shown by the target's ID) and place in the file stay the
tree's. A node the spec declares `havoc = true` is left as it is: it is the havoc node
an undescribed custom node already is (a sound over-approximation), stated on purpose.

Where the spec and the tree disagree, `InputError`: at the spec's entry when the node's
declared kind (its XML tag or `<TreeNodesModel>` entry) or its number of children does
not fit the target, at the XML node when a port, once renamed, is none of the target's.
"""

from __future__ import annotations

from dataclasses import replace

from btverify.document import Node, NodeKind
from btverify.errors import InputError
from btverify.instance import Instance, InstanceTree
from btverify.nodes.registry import behaviour_target
from btverify.nodes.types import NodeType
from btverify.spec.model import CustomNode, Environment


def with_custom_semantics(tree: InstanceTree, env: Environment) -> InstanceTree:
    """`tree` with the spec's `behaves_as` nodes turned into their targets."""
    custom = {node_id: entry for node_id, entry in env.custom_nodes.items()
              if any(inst.id == node_id and inst.kind is not NodeKind.SUBTREE
                     for inst in tree.nodes)}
    if not custom:
        return tree
    for inst in tree.nodes:
        entry = custom.get(inst.id)
        if entry is not None and inst.kind is not NodeKind.SUBTREE:
            _check_declared_kind(tree, inst, entry)
    if not any(entry.behaves_as for entry in custom.values()):
        return tree
    rebuilt: dict[int, Instance] = {}
    for inst in reversed(tree.nodes):
        entry = custom.get(inst.id) if inst.kind is not NodeKind.SUBTREE else None
        children = tuple(rebuilt[child.uid] for child in inst.children)
        if entry is not None and entry.behaves_as:
            target = _target(tree, inst, entry)
            rebuilt[inst.uid] = replace(inst, node=_renamed(inst, entry, target),
                                        kind=target.kind, children=children)
        else:
            rebuilt[inst.uid] = replace(inst, children=children)
    nodes = tuple(rebuilt[inst.uid] for inst in tree.nodes)
    return InstanceTree(tree.document, tree.main_tree, rebuilt[tree.root.uid], nodes)


def _declared_kind(tree: InstanceTree, inst: Instance) -> NodeKind | None:
    """The kind the tree states for the node: its explicit tag, else its model."""
    if inst.node.kind is not None:
        return inst.node.kind
    model = tree.document.models.get(inst.id)
    return model.kind if model is not None else None


def _check_declared_kind(tree: InstanceTree, inst: Instance, entry: CustomNode) -> None:
    declared = _declared_kind(tree, inst)
    said = entry.kind
    if declared is not None and said is not None and declared.value.lower() != said:
        raise InputError(f"[nodes.{entry.node_id}] says kind = \"{said}\", but the tree "
                         f"declares {entry.node_id} a {declared.value.lower()} "
                         f"(at {inst.node.location})", entry.location,
                         hint="make the spec's kind that of the tree")


def _target(tree: InstanceTree, inst: Instance, entry: CustomNode) -> NodeType:
    version = tree.document.format_version
    target = behaviour_target(entry.behaves_as, version)
    where = f"{entry.node_id} at {inst.node.location}"
    if target is None:
        raise InputError(f"[nodes.{entry.node_id}] behaves_as `{entry.behaves_as}`, which "
                         f"BehaviorTree.CPP format {version} files do not have ({where})",
                         entry.location, hint="name a node of this format's packs")
    declared = _declared_kind(tree, inst)
    if declared is not None and declared is not target.kind:
        raise InputError(f"[nodes.{entry.node_id}] behaves_as `{target.id}`, a "
                         f"{target.kind.value.lower()}, but the tree declares "
                         f"{where} a {declared.value.lower()}", entry.location,
                         hint=f"behave as a {declared.value.lower()}, or fix the tree's "
                              "declaration")
    count = len(inst.children)
    high = target.max_children
    if count < target.min_children or (high is not None and count > high):
        wanted = (f"{target.min_children}" if high == target.min_children else
                  f"{target.min_children} or more" if high is None else
                  f"{target.min_children} to {high}")
        raise InputError(f"[nodes.{entry.node_id}] behaves_as `{target.id}`, which takes "
                         f"{wanted} children; {where} has {count}", entry.location,
                         hint="behave as a node that takes this many children")
    return target


def _renamed(inst: Instance, entry: CustomNode, target: NodeType) -> Node:
    known = {port.name for port in target.ports}
    ports = []
    for name, value in inst.node.ports:
        theirs = entry.ports.get(name, name)
        if theirs not in known:
            raise InputError(
                f"port `{name}` of {entry.node_id} is no port of `{target.id}` (its ports: "
                f"{', '.join(sorted(known)) or 'none'})", inst.node.location,
                hint=f"map it in the spec's [nodes.{entry.node_id}] ports "
                     f"(at {entry.location}), e.g. ports = {{ {name} = \"...\" }}")
        ports.append((theirs, value))
    tag = target.id if inst.node.kind is None else inst.node.tag
    return replace(inst.node, tag=tag, id=target.id, ports=tuple(ports))
