"""The syntax of properties: LTL over ticks, with past and bounded operators.

A formula is an immutable tree. Its leaves are `Atom`s (an expression of the SPEC
dialect of the script language, `btverify.script.ast`: a comparison, a call such as
`running(GoTo)`, a name) and the constants `TRUE`/`FALSE`; its inner nodes are `Unary`
and `Binary` operators named by the constants below. Nodes compare and hash by
structure (`offset`, the 0-based character where a node starts in the formula text, is
carried for messages only), so equal subformulas are one key in a dict: the translations
rely on that to share monitors and automaton states.

Position i of a run is the state after tick i+1. Future operators look at positions
>= i, past ones at positions <= i; `Y` at position 0 is false.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Iterator, Union

from btverify.script import ast as script
from btverify.script.unparse import unparse

NOT = "!"
NEXT = "X"          # X p: p at the next position
GLOBALLY = "G"      # G p, G[<=n] p (positions i..i+n)
FINALLY = "F"       # F p, F[<=n] p
YESTERDAY = "Y"     # Y p: p at the previous position (false at position 0)
ONCE = "O"          # O p: p at some position <= i
HISTORICALLY = "H"  # H p: p at every position <= i

AND = "&&"
OR = "||"
IMPLIES = "->"
IFF = "<->"
UNTIL = "U"         # p U q: q eventually, p until then
WEAK_UNTIL = "W"    # p W q: p U q, or p forever
RELEASE = "R"       # p R q: q until and including when p (or forever)
SINCE = "S"         # p S q: q at some position <= i, p ever since

UNARY_TEMPORAL = (NEXT, GLOBALLY, FINALLY, YESTERDAY, ONCE, HISTORICALLY)
BOUNDED = (GLOBALLY, FINALLY)
BINARY_TEMPORAL = (UNTIL, WEAK_UNTIL, RELEASE, SINCE)
PAST_UNARY = (YESTERDAY, ONCE, HISTORICALLY)


@dataclass(frozen=True)
class Const:
    value: bool
    offset: int = field(default=0, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Atom:
    """A state predicate: a boolean expression of the SPEC dialect."""

    expr: script.Expr
    offset: int = field(default=0, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Unary:
    """`op operand`; `bound` n for `G[<=n]` / `F[<=n]`, else None."""

    op: str
    operand: Formula
    bound: int | None = None
    offset: int = field(default=0, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Binary:
    op: str
    left: Formula
    right: Formula
    offset: int = field(default=0, compare=False, hash=False, repr=False)


Formula = Union[Const, Atom, Unary, Binary]
TRUE = Const(True)
FALSE = Const(False)


def children(formula: Formula) -> tuple[Formula, ...]:
    if isinstance(formula, Unary):
        return (formula.operand,)
    if isinstance(formula, Binary):
        return (formula.left, formula.right)
    return ()


def walk(formula: Formula) -> Iterator[Formula]:
    """Every node, pre-order."""
    stack = [formula]
    while stack:
        node = stack.pop()
        yield node
        stack.extend(reversed(children(node)))


def is_past_operator(formula: Formula) -> bool:
    return ((isinstance(formula, Unary) and formula.op in PAST_UNARY)
            or (isinstance(formula, Binary) and formula.op == SINCE))


def is_future_operator(formula: Formula) -> bool:
    return ((isinstance(formula, Unary) and formula.op in (NEXT, GLOBALLY, FINALLY))
            or (isinstance(formula, Binary) and formula.op in (UNTIL, WEAK_UNTIL, RELEASE)))


def is_past(formula: Formula) -> bool:
    """No future operator anywhere: the value at i depends on positions <= i only."""
    return not any(is_future_operator(node) for node in walk(formula))


def to_text(formula: Formula) -> str:
    """A fully parenthesised rendering (atoms as their source-like text)."""
    if isinstance(formula, Const):
        return "true" if formula.value else "false"
    if isinstance(formula, Atom):
        return unparse(formula.expr)
    if isinstance(formula, Unary):
        bound = f"[<={formula.bound}]" if formula.bound is not None else ""
        return f"{formula.op}{bound} {_wrapped(formula.operand)}" if formula.op != NOT \
            else f"!{_wrapped(formula.operand)}"
    return f"{_wrapped(formula.left)} {formula.op} {_wrapped(formula.right)}"


def _wrapped(formula: Formula) -> str:
    text = to_text(formula)
    return text if isinstance(formula, (Const, Atom)) else f"({text})"
