"""Blackboard entries that are read but that nothing in the tree writes.

Works on the instantiated tree (`btverify.expand`), so that each key is resolved to the
blackboard it lives in: through SubTree remappings (`port="{parent_key}"`, `_autoremap`,
v3 `__shared_blackboard`) up to the scope that owns it, `@key` to the root.

Reads: `{key}` values of input ports, keys named in scripts (`btverify.lint.scripts`, `btverify.script.sites`).
Writes: `{key}` values of output and inout ports, SetBlackboard's `output_key`, script
assignments, literal SubTree remappings (`port="42"` sets the child's entry), and the
spec's initial blackboard, and in a Nav2 tree the entries bt_navigator sets
(`btverify.lint.filled_ports`). A `{key}` on a port lint knows nothing about (an unknown
custom node, an undeclared port) counts as a write, since it may be an output.

A key nothing writes may still be set by the application before the first tick, or by a
custom node in C++: so this is a warning that says so, never an error.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterator

from btverify.document import Location, NodeKind
from btverify.errors import InputError
from btverify.expand import expand
from btverify.instance import Instance, InstanceTree, Remapping
from btverify.lint.context import LintContext, is_subtree
from btverify.lint.filled_ports import NAVIGATOR_ENTRIES, nav2_nodes
from btverify.lint.finding import Finding, Rule
from btverify.lint.outcomes import canonical_id
from btverify.lint.scripts import names, parse
from btverify.script.sites import scripts_of
from btverify.pointer import remapped_key
from btverify.script.errors import ScriptSyntaxError

UNWRITTEN_KEY = Rule("unwritten-key", "blackboard entry read that nothing in the tree writes",
                     "warning")
RULES = (UNWRITTEN_KEY,)

ROOT_SCOPE = 0


@dataclass(frozen=True, slots=True)
class _Read:
    scope: int
    key: str
    location: Location
    how: str
    local_key: str


def check(context: LintContext) -> Iterator[Finding]:
    seen: set[tuple[Location, str]] = set()
    for tree in _instantiated_trees(context):
        for read in _unwritten_reads(context, tree):
            if (read.location, read.key) in seen:
                continue
            seen.add((read.location, read.key))
            alias = (f" (as '{read.local_key}' here, through SubTree remapping)"
                     if read.local_key != read.key else "")
            yield Finding(read.location, "warning",
                          f"blackboard entry '{read.key}'{alias} is read ({read.how}) but "
                          "nothing in the tree writes it", UNWRITTEN_KEY.id,
                          hint="it must be set before the first tick, or by a custom node "
                               "lint cannot see; else write it (SetBlackboard, a Script, an "
                               "output port)")


def _instantiated_trees(context: LintContext) -> Iterator[InstanceTree]:
    """The main tree; with none named, every tree no SubTree refers to. A tree that
    cannot be expanded is skipped: other rules report why."""
    document = context.document
    if document.main_tree is not None:
        mains = [document.main_tree]
    else:
        referenced = {node.id for _, node in context.nodes() if is_subtree(node)}
        mains = [tree_id for tree_id in document.trees if tree_id not in referenced]
    for tree_id in mains:
        try:
            yield expand(document, tree_id)
        except InputError:
            continue


class _Scopes:
    """Resolves a key used in a scope to (owning scope, key there)."""

    def __init__(self, tree: InstanceTree):
        self.parent: dict[int, int] = {}
        self.remapping: dict[int, Remapping] = {}
        for instance in tree.nodes:
            if instance.kind is NodeKind.SUBTREE and instance.remapping is not None:
                self.parent[instance.uid] = instance.scope
                self.remapping[instance.uid] = instance.remapping

    def resolve(self, scope: int, key: str) -> tuple[int, str]:
        for _ in range(len(self.parent) + 1):
            if key.startswith("@"):
                return ROOT_SCOPE, key[1:]
            if scope == ROOT_SCOPE:
                return scope, key
            remapping = self.remapping[scope]
            links = dict(remapping.links)
            if key in links:
                scope, key = self.parent[scope], links[key]
            elif key in dict(remapping.literals):
                return scope, key
            elif remapping.shared_blackboard or (remapping.autoremap
                                                 and not key.startswith("_")):
                scope = self.parent[scope]
            else:
                return scope, key
        return scope, key



def _unwritten_reads(context: LintContext, tree: InstanceTree) -> list[_Read]:
    scopes = _Scopes(tree)
    written: set[tuple[int, str]] = set()
    reads: list[_Read] = []
    if context.environment is not None:
        written.update((ROOT_SCOPE, key) for key in context.environment.blackboard)
    if any(instance.id in nav2_nodes() for instance in tree.nodes):
        written.update((ROOT_SCOPE, key) for key in NAVIGATOR_ENTRIES)
    for instance in tree.nodes:
        for scope, key, is_write, how in _accesses(context, instance):
            resolved = scopes.resolve(scope, key)
            if is_write:
                written.add(resolved)
            else:
                reads.append(_Read(*resolved, instance.node.location, how, key))
    return [read for read in reads if (read.scope, read.key) not in written]


def _accesses(context: LintContext, instance: Instance) -> Iterator[tuple[int, str, bool, str]]:
    """(scope, key, is_write, how) for each blackboard access `instance` makes."""
    node, scope = instance.node, instance.scope
    if instance.kind is NodeKind.SUBTREE:
        for key, _ in instance.remapping.literals if instance.remapping else ():
            yield instance.uid, key, True, "remapping"
        return
    node_id = canonical_id(node, context.version)
    declaration = context.declaration(node)
    script_ports = {attribute for attribute, _ in scripts_of(node, node_id, context.version)}
    for name, value in node.ports:
        if name in script_ports:
            continue
        if node_id == "SetBlackboard" and name == "output_key":
            yield scope, remapped_key(name, value) or value, True, "SetBlackboard"
            continue
        key = remapped_key(name, value)
        if key is None:
            continue
        declared = declaration.port(name) if declaration is not None else None
        if declared is None or declared.direction in ("output", "inout"):
            yield scope, key, True, f"port {name}"
        else:
            yield scope, key, False, f"input port '{name}'"
    for attribute, text in scripts_of(node, node_id, context.version):
        try:
            read, written = names(parse(text))
        except ScriptSyntaxError:
            continue
        for key in written:
            yield scope, key, True, attribute
        for key in read:
            yield scope, key, False, f"script {attribute}"
