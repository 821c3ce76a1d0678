"""Blackboard pointers in port values, as BehaviorTree.CPP 4.8.2 reads them
(`src/tree_node.cpp`: `TreeNode::isBlackboardPointer`, `stripBlackboardPointer`,
`getRemappedKey`); the one reading of `{key}` of the loader, expansion, executor,
compiler and lint.

A value is a pointer when, without the spaces (only ' ', not tabs or newlines) before
and after it, it has at least three characters, the first `{` and the last `}`; the key
is everything between the braces, spaces inside included (`{ a }` points at ` a `).
"""

from __future__ import annotations


def pointer_key(text: str) -> str | None:
    """The key `text` points at (`stripBlackboardPointer`); None when it is no pointer."""
    stripped = text.strip(" ")
    if len(stripped) >= 3 and stripped[0] == "{" and stripped[-1] == "}":
        return stripped[1:-1]
    return None


def is_pointer(text: str) -> bool:
    """`isBlackboardPointer`: `text` names a blackboard entry (`{key}`)."""
    return pointer_key(text) is not None


def remapped_key(port_name: str, text: str) -> str | None:
    """`getRemappedKey`: the entry a port with value `text` reads or writes: the port's
    own name for `{=}` and `=`, the key of a pointer, None for a literal."""
    if text in ("{=}", "="):
        return port_name
    return pointer_key(text)


def skips_creation_check(raw: str) -> bool:
    """Whether `createNodeFromXML` (`src/xml_parsing.cpp`) takes a port value for a
    pointer and does not try to convert it when the tree is created: its own test, with
    no spaces stripped (`{key}`, at least 3 characters)."""
    return len(raw) >= 3 and raw[0] == "{" and raw[-1] == "}"
