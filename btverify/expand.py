"""`expand(document) -> InstanceTree`: the tree BehaviorTree.CPP instantiates.

Follows BT.CPP 4.8 `XMLParser::PImpl::recursivelyCreateSubtree` and `createNodeFromXML`
(`src/xml_parsing.cpp`), without recursion:

* uids count from 1 in pre-order, each SubTree's tree inlined where the SubTree is;
* a node's path is `<prefix><instance name>`, with `::<uid>` appended when the instance
  name equals the registration ID (the instance name is the `name` attribute, else the
  ID); a SubTree instance's own prefix is `<parent prefix><name>/`, or
  `<parent prefix><tree ID>::<uid>/` when it has no `name`;
* every SubTree instance opens a blackboard scope (its uid) and carries a `Remapping`:
  v4 files as BT.CPP 4.8 builds it (`{key}`, `{=}`, literals, `_autoremap`, defaults of
  the SubTree's `<TreeNodesModel>` ports, a model port with no default and no remapping
  being an error as in BT.CPP); v3 files as BT.CPP 3.8 did (`<SubTree>` attributes name
  parent keys as written, `__shared_blackboard`; `<SubTreePlus>` like v4 with
  `__autoremap`).

Kinds: a SubTree element is a SUBTREE; else the registry's node of the file's version
(`btverify.nodes.resolve`: BT.CPP builtins, then pack nodes such as Nav2's); else the
node's `<TreeNodesModel>` entry; else the explicit tag (`<Condition ID=..>`).
A compact custom node with no model (`<IsDoorOpen/>`) has no stated kind: it becomes an
ACTION, the kind that over-approximates it (an action may do what a condition does and
more), and lint reports the missing model.
"""

from __future__ import annotations

from dataclasses import dataclass

from btverify import nodes
from btverify.document import Document, Location, Node, NodeKind
from btverify.errors import InputError
from btverify.instance import Instance, InstanceTree, Remapping
from btverify.limits import Budget
from btverify.pointer import pointer_key

SUBTREE_TAGS = ("SubTree", "SubTreePlus")

MAX_INSTANCES = 100_000
"""Most node instances an expanded tree may have (SubTrees inlined). Counted on the
trees before anything is expanded, so a SubTree used twice by each of 30 nested trees
(2^30 instances) is refused at once."""

MAX_INSTANCE_DEPTH = 2_000
"""Deepest nesting of an expanded tree, SubTrees included (a file alone is bounded by
`xmlsafe.MAX_DEPTH`); the executor and the compiler recurse along it."""

_CHECK_EVERY = 4096

_TRUE = ("true", "True", "TRUE", "1")
_FALSE = ("false", "False", "FALSE", "0")


def expand(document: Document, main_tree: str | None = None,
           budget: Budget | None = None) -> InstanceTree:
    """Instantiate `main_tree` (default: the document's main tree) with every SubTree
    inlined. Unknown or recursive SubTrees, unusable remappings and a tree larger than
    `MAX_INSTANCES` or deeper than `MAX_INSTANCE_DEPTH` are `InputError`s; `budget` is
    checked while instances are made."""
    tree_id = main_tree or document.main_tree
    if tree_id is None:
        names = ", ".join(document.trees) or "none"
        raise InputError(f"which tree is the main tree? The file has {len(document.trees)} "
                         f"trees ({names}) and no main_tree_to_execute",
                         Location(document.path, 1), rule="main-tree",
                         hint="add main_tree_to_execute=\"...\" to <root>, or name the tree")
    if tree_id not in document.trees:
        raise InputError(f"there is no tree \"{tree_id}\" (trees: {', '.join(document.trees)})",
                         Location(document.path, 1), rule="main-tree")
    _check_size(document, tree_id)
    return _Expansion(document, budget).run(tree_id)


@dataclass(frozen=True)
class _Size:
    """What one tree expands to: its number of instances and its depth."""

    instances: int
    depth: int


def _check_size(document: Document, tree_id: str) -> None:
    """Refuse, before expanding, a main tree whose expansion is too large or too deep.
    Trees are measured once each, callees first, without recursion; a SubTree cycle or
    an unknown tree is left to the expansion, which reports it at its place."""
    sizes: dict[str, _Size] = {}
    pending = [tree_id]
    open_trees: set[str] = set()
    while pending:
        current = pending[-1]
        if current in sizes:
            pending.pop()
            continue
        tree = document.trees.get(current)
        calls = _subtree_calls(tree.root) if tree is not None and tree.root else []
        waiting = [c.id for c, _ in calls if c.id not in sizes and c.id in document.trees
                   and c.id not in open_trees]
        if waiting and current not in open_trees:
            open_trees.add(current)
            pending.extend(waiting)
            continue
        pending.pop()
        open_trees.discard(current)
        sizes[current] = _measure(document, tree.root if tree else None, calls, sizes)
    size = sizes[tree_id]
    where = document.trees[tree_id].location
    if size.instances > MAX_INSTANCES:
        raise InputError(f"tree \"{tree_id}\" expands to {size.instances} node instances "
                         f"(SubTrees inlined), more than the {MAX_INSTANCES} accepted",
                         where, rule="tree-too-large",
                         hint="a SubTree used several times by trees that are themselves "
                         "used several times multiplies; check the tree with a smaller "
                         "main tree (--main-tree)")
    if size.depth > MAX_INSTANCE_DEPTH:
        raise InputError(f"tree \"{tree_id}\" nests {size.depth} levels deep with its "
                         f"SubTrees inlined, more than the {MAX_INSTANCE_DEPTH} accepted",
                         where, rule="tree-too-deep",
                         hint="SubTrees inside SubTrees add their depths; flatten the "
                         "nesting, or check a smaller main tree (--main-tree)")


def _subtree_calls(root: Node) -> list[tuple[Node, int]]:
    """The SubTree elements under `root` with their depth (root: 1), in any order."""
    calls = []
    stack = [(root, 1)]
    while stack:
        node, depth = stack.pop()
        if node.tag in SUBTREE_TAGS and node.kind is NodeKind.SUBTREE:
            calls.append((node, depth))
        stack.extend((child, depth + 1) for child in node.children)
    return calls


def _measure(document: Document, root: Node | None, calls: list[tuple[Node, int]],
             sizes: dict[str, _Size]) -> _Size:
    if root is None:
        return _Size(0, 0)
    own, depth, stack = 0, 0, [(root, 1)]
    while stack:
        node, level = stack.pop()
        own += 1
        depth = max(depth, level)
        stack.extend((child, level + 1) for child in node.children)
    instances = own
    for call, level in calls:
        inner = sizes.get(call.id)
        if inner is not None:
            instances += inner.instances
            depth = max(depth, level + inner.depth)
    return _Size(instances, depth)


@dataclass
class _Slot:
    """An instance before its children exist; `parent` indexes the slot list."""

    uid: int
    path: str
    node: Node
    kind: NodeKind
    tree_id: str
    scope: int
    parent: int
    remapping: Remapping | None = None


@dataclass(frozen=True)
class _Context:
    """Where a node is being instantiated: the path prefix of its tree instance, that
    instance's path, the tree, the blackboard scope, and the SubTree IDs around it."""

    prefix: str
    tree_path: str
    tree_id: str
    scope: int
    chain: tuple[str, ...]


class _Expansion:
    def __init__(self, document: Document, budget: Budget | None):
        self.document = document
        self.version = document.format_version
        self.budget = budget

    def run(self, tree_id: str) -> InstanceTree:
        slots: list[_Slot] = []
        stack = [(self.tree_root(tree_id, None), -1, _Context("", "", tree_id, 0, (tree_id,)))]
        while stack:
            node, parent, context = stack.pop()
            uid = len(slots) + 1
            if self.budget is not None and uid % _CHECK_EVERY == 0:
                self.budget.check()
            instance_name = node.name if node.name is not None else node.id
            path = context.prefix + instance_name
            if instance_name == node.id:
                path += f"::{uid}"
            kind = self.kind(node)
            slot = _Slot(uid, path, node, kind, context.tree_id, context.scope, parent)
            slots.append(slot)
            index = len(slots) - 1
            if kind is NodeKind.SUBTREE:
                slot.remapping = self.remapping(node)
                stack.append((self.tree_root(node.id, node, context.chain), index,
                              self.subtree_context(node, uid, context)))
            else:
                stack.extend((child, index, context) for child in reversed(node.children))
        return InstanceTree(self.document, tree_id, *self.build(slots))

    def tree_root(self, tree_id: str, at: Node | None, chain: tuple[str, ...] = ()) -> Node:
        tree = self.document.trees.get(tree_id)
        if tree is None:
            raise InputError(f"SubTree refers to \"{tree_id}\", which is not a tree of this "
                             f"document (trees: {', '.join(self.document.trees)})",
                             at.location, rule="subtree-unknown",
                             hint="define <BehaviorTree ID=\"...\">, <include> its file, or "
                                  "name its folder with --search-path DIR")
        if tree_id in chain:
            cycle = " -> ".join(chain[chain.index(tree_id):] + (tree_id,))
            raise InputError(f"SubTree recursion: {cycle}", at.location, rule="subtree-recursion",
                             hint="a tree cannot contain itself; BehaviorTree.CPP would never "
                             "finish building it")
        if tree.root is None:
            raise InputError(f"<BehaviorTree ID=\"{tree_id}\"> has no child node",
                             tree.location, rule="xml-structure")
        return tree.root

    @staticmethod
    def subtree_context(node: Node, uid: int, outer: _Context) -> _Context:
        tree_path = outer.tree_path + "/" if outer.tree_path else ""
        tree_path += node.name if node.name is not None else f"{node.id}::{uid}"
        return _Context(tree_path + "/", tree_path, node.id, uid, outer.chain + (node.id,))

    def kind(self, node: Node) -> NodeKind:
        if node.tag in SUBTREE_TAGS and node.kind is NodeKind.SUBTREE:
            return NodeKind.SUBTREE
        spec = nodes.resolve(node.id, self.version, self.document.models)
        if spec is not None:
            return spec.kind
        model = self.document.models.get(node.id)
        if model is not None and model.kind is not NodeKind.SUBTREE:
            return model.kind
        return node.kind or NodeKind.ACTION

    def remapping(self, node: Node) -> Remapping:
        if self.version == 3:
            return self.v3_remapping(node) if node.tag == "SubTree" else self.v4_remapping(node)
        return self.v4_remapping(node)

    def v4_remapping(self, node: Node) -> Remapping:
        """BT.CPP 4.8 (and 3.8 `<SubTreePlus>`, whose `__autoremap` is `_autoremap`)."""
        autoremap = False
        given: dict[str, str] = {}
        for key, value in node.ports:
            if key in ("_autoremap", "__autoremap"):
                autoremap = _boolean(value, key, node)
                continue
            given[key] = f"{{{key}}}" if value == "{=}" else value
        model = self.document.models.get(node.id)
        if model is not None and model.kind is NodeKind.SUBTREE and not autoremap:
            for port in model.ports:
                if port.name in given:
                    continue
                if not port.default:
                    raise InputError(
                        f"the <TreeNodesModel> of SubTree \"{node.id}\" declares port "
                        f"[{port.name}] without a default, and this SubTree does not remap it",
                        node.location, rule="subtree-port-missing",
                        hint=f"add {port.name}=\"{{...}}\" here, or a default in the model "
                        f"({model.location})")
                given[port.name] = port.default
        links, literals = [], []
        for key, value in given.items():
            pointer = pointer_key(value)
            if pointer is not None:
                links.append((key, pointer))
            else:
                literals.append((key, value))
        return Remapping(tuple(links), tuple(literals), autoremap)

    @staticmethod
    def v3_remapping(node: Node) -> Remapping:
        """BT.CPP 3.8 `<SubTree>`: each attribute `port="key"` links the child's `port` to
        the parent's entry named exactly `key`, as written."""
        shared = False
        links = []
        for key, value in node.ports:
            if key == "__shared_blackboard":
                shared = _boolean(value, key, node)
            else:
                links.append((key, value))
        return Remapping(links=tuple(links), shared_blackboard=shared)

    @staticmethod
    def build(slots: list[_Slot]) -> tuple[Instance, tuple[Instance, ...]]:
        """Instances from the last slot to the first, so that children exist first."""
        children: list[list[Instance]] = [[] for _ in slots]
        instances: list[Instance | None] = [None] * len(slots)
        for index in range(len(slots) - 1, -1, -1):
            slot = slots[index]
            instance = Instance(uid=slot.uid, path=slot.path, node=slot.node, kind=slot.kind,
                                tree_id=slot.tree_id, scope=slot.scope,
                                children=tuple(reversed(children[index])),
                                remapping=slot.remapping)
            instances[index] = instance
            if slot.parent >= 0:
                children[slot.parent].append(instance)
        return instances[0], tuple(instances)


def _boolean(value: str, key: str, node: Node) -> bool:
    if value in _TRUE:
        return True
    if value in _FALSE:
        return False
    raise InputError(f"{key}=\"{value}\" is not a boolean", node.location, rule="xml-value",
                     hint="write true or false")
