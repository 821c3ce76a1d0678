"""Trees: SubTrees that name no tree, trees that include themselves, and which tree is main.

A SubTree may name a tree the application registers from another file, so an unknown
one is a warning, unless its name is close to a tree of this file.
BT.CPP 4 instantiates `main_tree_to_execute`, or the only tree of a file with one; with
several trees and no `main_tree_to_execute`, `createTreeFromFile` refuses the file, so
btverify needs `--main-tree`. A tree reachable from itself through SubTrees would be
instantiated forever.
"""

from __future__ import annotations

import difflib
from typing import Iterator

from btverify.document import Location
from btverify.lint.context import LintContext, is_subtree
from btverify.lint.finding import Finding, Rule

UNKNOWN_SUBTREE = Rule("unknown-subtree", "SubTree naming a tree that the file does not define",
                       "warning")
RECURSIVE_SUBTREE = Rule("recursive-subtree", "tree that contains itself through SubTrees",
                         "error")
MAIN_TREE = Rule("main-tree", "main tree missing or ambiguous", "warning")
RULES = (UNKNOWN_SUBTREE, RECURSIVE_SUBTREE, MAIN_TREE)


def check(context: LintContext) -> Iterator[Finding]:
    yield from _unknown_subtrees(context)
    yield from _recursion(context)
    yield from _main_tree(context)


def _subtree_nodes(tree):
    if tree.root is None:
        return []
    return [node for node in tree.root.walk() if is_subtree(node)]


def _unknown_subtrees(context: LintContext) -> Iterator[Finding]:
    """An error when the name is close to a tree of the file (a typo); else a warning,
    since an application may register the tree from another file."""
    trees = context.document.trees
    for tree in trees.values():
        for node in _subtree_nodes(tree):
            if node.id in trees:
                continue
            close = difflib.get_close_matches(node.id, list(trees), n=1, cutoff=0.8)
            if close:
                yield Finding(node.location, "error",
                              f"SubTree '{node.id}' names no tree of this file",
                              UNKNOWN_SUBTREE.id, hint=f"did you mean '{close[0]}'?")
            else:
                yield Finding(node.location, "warning",
                              f"SubTree '{node.id}' names no tree of this file (trees: "
                              f"{', '.join(trees)}); btverify cannot expand it",
                              UNKNOWN_SUBTREE.id,
                              hint="<include> the file that defines it")


def _recursion(context: LintContext) -> Iterator[Finding]:
    """One finding per SubTree node that closes a cycle (depth-first, iterative)."""
    trees = context.document.trees
    calls = {tid: [n for n in _subtree_nodes(t) if n.id in trees] for tid, t in trees.items()}
    done: set[str] = set()
    for start in trees:
        if start in done:
            continue
        on_path = {start}
        stack = [(start, iter(calls[start]))]
        while stack:
            tree_id, pending = stack[-1]
            node = next(pending, None)
            if node is None:
                stack.pop()
                on_path.discard(tree_id)
                done.add(tree_id)
                continue
            if node.id in on_path:
                yield Finding(node.location, "error",
                              f"tree '{node.id}' contains itself through this SubTree",
                              RECURSIVE_SUBTREE.id)
            elif node.id not in done:
                on_path.add(node.id)
                stack.append((node.id, iter(calls[node.id])))


def _main_tree(context: LintContext) -> Iterator[Finding]:
    document = context.document
    trees = document.trees
    if document.main_tree is not None and document.main_tree not in trees:
        first = next(iter(trees.values()), None)
        location = first.location if first else _file_start(document)
        yield Finding(location, "error",
                      f"main_tree_to_execute names '{document.main_tree}', which is not a "
                      f"tree of this file", MAIN_TREE.id)
    elif document.main_tree is None and len(trees) > 1:
        first = next(iter(trees.values()))
        yield Finding(first.location, "warning",
                      f"{len(trees)} trees and no main_tree_to_execute: BT.CPP cannot tell "
                      "which one to run", MAIN_TREE.id,
                      hint="add main_tree_to_execute=\"...\" to <root> or pass --main-tree")
    elif not trees:
        what = "only node models" if document.models else "nothing to check"
        yield Finding(_file_start(document), "note",
                      f"the file has no <BehaviorTree>: {what}", MAIN_TREE.id)


def _file_start(document) -> Location:
    return Location(document.path, 1, 1)
