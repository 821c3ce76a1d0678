"""Mutation operators: plausible one-place mistakes in a behaviour tree's XML.

`mutants(tree_path, main_tree=None) -> list[Mutant]` loads the tree (and what it
includes) as `btverify check` does, then applies every operator to every element of a
`<BehaviorTree>` that the main tree instantiates. Each mutant changes one file at one
place; its `location` is the changed element in the original file.

| operator | what it does |
|---|---|
| `swap-control` | Sequence <-> Fallback, a control <-> its reactive variant, Sequence <-> SequenceWithMemory |
| `parallel-threshold` | a Parallel's `success_count` / `failure_count` (ParallelAll's `max_failures`) one more or one less, within 1..children |
| `retry-count` | RetryUntilSuccessful `num_attempts`, Repeat `num_cycles`: one more, one less (>= 1); infinite (-1) becomes 1 |
| `duration` | Delay `delay_msec`, Timeout and Sleep `msec`: doubled, halved |
| `drop-child` | a child of a control with several children removed |
| `drop-decorator` | a decorator replaced by its child |
| `reorder-children` | two adjacent children of a control swapped |
| `negate-condition` | a condition wrapped in an Inverter |
| `guard` | a `_skipIf` / `_while` / `_successIf` / `_failureIf` guard negated, or removed |
| `subtree-remap` | one remapped port of a SubTree removed, or `_autoremap` switched off |
| `script` | in a script (`code`, guards, `_onSuccess` ...), an integer one more or one less, a boolean negated, an operator swapped (`==` `!=`, `<` `<=`, `>` `>=`, `&&` `||`, `+` `-`) |

Files are read with `btverify.xmlsafe` (hardened; tinyxml2's leniencies repaired) and
written back by lxml, so a mutant file is well-formed XML; `diff` compares it with the
original as lxml writes it, so it shows the mutation only.
"""

from __future__ import annotations

import copy
import difflib
import os
from dataclasses import dataclass
from typing import Callable, Iterator

from lxml import etree

from btverify.document import Location, NodeKind
from btverify.expand import expand
from btverify.loader import load
from btverify.mutate.names import OPERATORS
from btverify.project import TreeSources
from btverify.script import ScriptSyntaxError, TokenKind, tokenize
from btverify.xmlsafe import parse_file

CONTROL_SWAPS = {
    "Sequence": ("Fallback", "ReactiveSequence", "SequenceWithMemory"),
    "Fallback": ("Sequence", "ReactiveFallback"),
    "ReactiveSequence": ("Sequence", "ReactiveFallback"),
    "ReactiveFallback": ("Fallback", "ReactiveSequence"),
    "SequenceWithMemory": ("Sequence",),
}
THRESHOLDS = {"Parallel": ("success_count", "failure_count"), "ParallelAll": ("max_failures",)}
COUNTS = {"RetryUntilSuccessful": "num_attempts", "Repeat": "num_cycles"}
DURATIONS = {"Delay": "delay_msec", "Timeout": "msec", "Sleep": "msec"}
GUARDS = ("_skipIf", "_while", "_successIf", "_failureIf")
SCRIPT_ATTRIBUTES = {"Script": ("code",), "ScriptCondition": ("code",),
                     "Precondition": ("if",)}
SCRIPT_CONDITIONS = GUARDS + ("_onSuccess", "_onFailure", "_onHalted", "_post")
OPERATOR_SWAPS = {"==": "!=", "!=": "==", "<": "<=", "<=": "<", ">": ">=", ">=": ">",
                  "&&": "||", "||": "&&", "+": "-", "-": "+"}


@dataclass(frozen=True)
class Mutant:
    """One mutation: `file` (a file of the tree) gets `text` instead of its content."""

    id: str
    operator: str
    description: str
    location: Location
    file: str
    text: str
    diff: str


@dataclass(frozen=True)
class _Site:
    """An element of a file that the main tree instantiates, and its node kind."""

    index: int
    kind: NodeKind
    location: Location


_Edit = Callable[[etree._Element], None]


def mutants(tree_path: str, main_tree: str | None = None,
            operators: tuple[str, ...] = OPERATORS,
            sources: TreeSources | None = None) -> list[Mutant]:
    document = load(tree_path, sources=sources)
    tree = expand(document, main_tree)
    kinds = {(i.node.location.file, i.node.location.line, i.node.location.column): i.kind
             for i in tree.nodes}
    found: list[Mutant] = []
    for path in document.files:
        parsed = parse_file(path)
        original = _text(parsed.root)
        elements = list(parsed.root.iter())
        for index, element in enumerate(elements):
            where = parsed.location(element)
            kind = kinds.get((where.file, where.line, where.column))
            if kind is None or not isinstance(element.tag, str):
                continue
            site = _Site(index, kind, where)
            for operator, description, edit in _edits(element, site):
                if operator not in operators:
                    continue
                text = _mutated(parsed.root, index, edit)
                if text == original:
                    continue
                found.append(Mutant(f"M{len(found) + 1}", operator, description, where, path,
                                    text, _diff(original, text, path)))
    return found


def _text(root: etree._Element) -> str:
    return ('<?xml version="1.0" encoding="UTF-8"?>\n'
            + etree.tostring(root.getroottree(), encoding="unicode") + "\n")


def _mutated(root: etree._Element, index: int, edit: _Edit) -> str:
    clone = copy.deepcopy(root.getroottree()).getroot()
    edit(list(clone.iter())[index])
    return _text(clone)


def _diff(before: str, after: str, path: str) -> str:
    name = os.path.relpath(path)
    return "".join(difflib.unified_diff(before.splitlines(True), after.splitlines(True),
                                        f"a/{name}", f"b/{name}", n=1))


def _node_children(element: etree._Element) -> list[etree._Element]:
    return [c for c in element if isinstance(c.tag, str)]


def _label(element: etree._Element) -> str:
    name = element.get("name")
    return f'{element.tag} "{name}"' if name else element.tag


# --------------------------------------------------------------------------- operators

def _edits(element: etree._Element, site: _Site) -> Iterator[tuple[str, str, _Edit]]:
    tag, label = element.tag, _label(element)
    for other in CONTROL_SWAPS.get(tag, ()):
        yield "swap-control", f"{label} -> {other}", _set_tag(other)
    children = _node_children(element)
    for attribute in THRESHOLDS.get(tag, ()):
        for value in _int_variants(element.get(attribute), 1, len(children)):
            yield ("parallel-threshold", f"{label}: {attribute} {element.get(attribute)} -> "
                   f"{value}", _set(attribute, str(value)))
    if tag in COUNTS:
        attribute = COUNTS[tag]
        for value in _count_variants(element.get(attribute)):
            yield ("retry-count", f"{label}: {attribute} {element.get(attribute)} -> {value}",
                   _set(attribute, str(value)))
    if tag in DURATIONS:
        attribute = DURATIONS[tag]
        for value in _duration_variants(element.get(attribute)):
            yield ("duration", f"{label}: {attribute} {element.get(attribute)} -> {value}",
                   _set(attribute, str(value)))
    if site.kind is NodeKind.CONTROL and len(children) >= 2:
        for k, child in enumerate(children):
            yield ("drop-child", f"{label}: child {k + 1} ({_label(child)}) removed",
                   _drop_child(k))
        for k in range(len(children) - 1):
            yield ("reorder-children", f"{label}: children {k + 1} ({_label(children[k])}) "
                   f"and {k + 2} ({_label(children[k + 1])}) swapped", _swap_children(k))
    if site.kind is NodeKind.DECORATOR and len(children) == 1:
        yield "drop-decorator", f"{label} removed (its child kept)", _unwrap
    if site.kind is NodeKind.CONDITION:
        yield "negate-condition", f"{label} wrapped in an Inverter", _invert
    for attribute in GUARDS:
        text = element.get(attribute)
        if text is not None:
            yield ("guard", f"{label}: {attribute} negated", _set(attribute, f"!({text})"))
            yield "guard", f"{label}: {attribute} removed", _remove(attribute)
    if site.kind is NodeKind.SUBTREE:
        yield from _remap_edits(element, label)
    yield from _script_edits(element, label)


def _set_tag(tag: str) -> _Edit:
    def edit(element):
        element.tag = tag
    return edit


def _set(attribute: str, value: str) -> _Edit:
    def edit(element):
        element.set(attribute, value)
    return edit


def _remove(attribute: str) -> _Edit:
    def edit(element):
        del element.attrib[attribute]
    return edit


def _drop_child(k: int) -> _Edit:
    def edit(element):
        element.remove(_node_children(element)[k])
    return edit


def _swap_children(k: int) -> _Edit:
    """The two node elements change places; the comments and whitespace around them
    stay where they are."""
    def edit(element):
        first, second = _node_children(element)[k:k + 2]
        tails = first.tail, second.tail
        mark = etree.Element("mark")
        second.addprevious(mark)
        first.addprevious(second)
        mark.addprevious(first)
        element.remove(mark)
        second.tail, first.tail = tails
    return edit


def _unwrap(element: etree._Element) -> None:
    (child,) = _node_children(element)
    child.tail = element.tail
    element.addprevious(child)
    element.getparent().remove(element)


def _invert(element: etree._Element) -> None:
    wrapper = etree.Element("Inverter")
    wrapper.tail = element.tail
    element.addprevious(wrapper)
    element.tail = None
    wrapper.append(element)


def _int(text: str | None) -> int | None:
    try:
        return int(text) if text is not None else None
    except ValueError:
        return None


def _int_variants(text: str | None, low: int, high: int) -> list[int]:
    value = _int(text)
    if value is None:
        return []
    return [v for v in (value - 1, value + 1) if low <= v <= high]


def _count_variants(text: str | None) -> list[int]:
    value = _int(text)
    if value is None:
        return []
    return [1] if value < 0 else [v for v in (value + 1, value - 1) if v >= 1]


def _duration_variants(text: str | None) -> list[int]:
    value = _int(text)
    if value is None or value <= 0:
        return []
    return list(dict.fromkeys(v for v in (value * 2, value // 2) if v != value))


def _remap_edits(element: etree._Element, label: str):
    for attribute, value in element.attrib.items():
        if attribute in ("ID", "name") or attribute.startswith("_"):
            continue
        yield "subtree-remap", f"{label}: port {attribute}={value!r} removed", _remove(attribute)
    if element.get("_autoremap", "").lower() == "true":
        yield "subtree-remap", f"{label}: _autoremap switched off", _set("_autoremap", "false")


def _script_edits(element: etree._Element, label: str):
    attributes = SCRIPT_ATTRIBUTES.get(element.tag, ()) + SCRIPT_CONDITIONS
    for attribute in attributes:
        text = element.get(attribute)
        if text is None:
            continue
        for what, new in _script_variants(text):
            yield "script", f"{label}: {attribute} {what}", _set(attribute, new)


def _script_variants(text: str) -> Iterator[tuple[str, str]]:
    """(what changed, the new script) for each one-token change of `text`."""
    try:
        tokens = tokenize(text)
    except ScriptSyntaxError:
        return
    for token in tokens:
        if token.kind is TokenKind.INT:
            for value in (token.value + 1, token.value - 1):
                yield (f"constant {token.text} -> {value}",
                       text[:token.offset] + str(value) + text[token.end:])
        elif token.kind is TokenKind.BOOL:
            flipped = "false" if token.value else "true"
            yield (f"constant {token.text} -> {flipped}",
                   text[:token.offset] + flipped + text[token.end:])
        elif token.kind is TokenKind.OPERATOR and token.text in OPERATOR_SWAPS:
            other = OPERATOR_SWAPS[token.text]
            yield (f"operator {token.text} -> {other}",
                   text[:token.offset] + other + text[token.end:])
