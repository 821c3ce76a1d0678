"""`btverify tree TREE.xml [--main-tree ID] [--version 3|4]`: what btverify understood.

Prints the expanded main tree as an indented outline, one instance per line:

    Sequence "top"  control  uid=1  trees/a.xml:3:5
      ports: ...
      SubTree "sub" -> Child  subtree  uid=2  scope=2  trees/a.xml:4:7
        remap: in_val <- {x}; msg = "hello"

kind (`(assumed)` when nothing declares it), registration ID, instance name (when it
differs from the ID), uid, the blackboard
scope when it is not the root's, the place in the file, then the node's ports and
pre/post-conditions, and for a SubTree its remapping. Nothing here is checked: that is
`btverify lint`.
"""

from __future__ import annotations

import argparse
import sys

from btverify.commands import sources
from btverify.document import Document, NodeKind
from btverify.instance import Instance, InstanceTree

HELP = "print the expanded tree as btverify reads it (kinds, IDs, ports, uids, places)"

INDENT = "  "


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("tree", metavar="TREE.xml", help="the file to show")
    parser.add_argument("--main-tree", metavar="ID",
                        help="the tree to expand (default: the file's main tree)")
    parser.add_argument("--version", type=int, choices=(3, 4), dest="format_version",
                        help="read the file as this BT.CPP format, whatever it says")
    sources.add_arguments(parser)


def run(args: argparse.Namespace) -> int:
    from btverify.expand import expand
    from btverify.loader import load

    document = load(args.tree, force_version=args.format_version,
                    sources=sources.of(args, args.tree))
    tree = expand(document, args.main_tree)
    sys.stdout.write(render(tree))
    return 0


def render(tree: InstanceTree) -> str:
    document = tree.document
    lines = [f"{tree.main_tree}  (format {document.format_version}: "
             f"{document.format_source}; {len(tree.nodes)} nodes)"]
    stack: list[tuple[Instance, int]] = [(tree.root, 1)]
    while stack:
        instance, depth = stack.pop()
        lines.extend(INDENT * depth + line for line in _describe(instance, document))
        stack.extend((child, depth + 1) for child in reversed(instance.children))
    return "\n".join(lines) + "\n"


def _kind(instance: Instance, document: Document) -> str:
    """The kind, marked `(assumed)` when nothing declares it (an unmodelled custom node
    is read as an action, which over-approximates a condition)."""
    from btverify import catalogue, nodes

    kind = instance.kind.value.lower()
    node = instance.node
    declared = (instance.kind is NodeKind.SUBTREE or node.kind is not None
                or nodes.resolve(node.id, document.format_version, document.models) is not None
                or catalogue.replacement(node.id) is not None
                or node.id in document.models)
    return kind if declared else f"{kind} (assumed)"


def _describe(instance: Instance, document: Document) -> list[str]:
    node = instance.node
    head = node.tag if instance.kind is NodeKind.SUBTREE else node.id
    if node.name is not None and node.name != head:
        head += f' "{node.name}"'
    if instance.kind is NodeKind.SUBTREE:
        head += f" -> {node.id}"
    parts = [head, _kind(instance, document), f"uid={instance.uid}"]
    if instance.scope:
        parts.append(f"scope={instance.scope}")
    parts.append(str(node.location))
    lines = ["  ".join(parts)]
    detail = INDENT + INDENT
    if node.ports and instance.kind is not NodeKind.SUBTREE:
        lines.append(detail + "ports: " + ", ".join(f'{k}="{v}"' for k, v in node.ports))
    if node.conditions:
        lines.append(detail + "conditions: "
                     + ", ".join(f'{k}="{v}"' for k, v in node.conditions))
    if instance.remapping is not None:
        lines.append(detail + "remap: " + _remapping(instance))
    return lines


def _remapping(instance: Instance) -> str:
    remapping = instance.remapping
    parts = [f"{child} <- {{{parent}}}" for child, parent in remapping.links]
    parts += [f'{child} = "{value}"' for child, value in remapping.literals]
    if remapping.autoremap:
        parts.append("_autoremap")
    if remapping.shared_blackboard:
        parts.append("__shared_blackboard")
    return "; ".join(parts) if parts else "(none: an isolated blackboard)"
