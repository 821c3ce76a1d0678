"""String values over the abstract string domains: what is known of a string, when two
strings are equal, and which value of a domain a string is.

A `Strings` value is a finite case split: (condition, text) pairs whose conditions are
disjoint and cover the cases where the value exists. `text` is a `str` where the string
is known, an `Unknown` where the abstraction lost it: the `<other>` of a domain (known
only not to be one of the strings the domain lists), or a string built from one by `..`.
A concatenation of known strings is known; with an unknown part it is `Unknown()`.

Consumers decide what an unknown string means soundly (`ScriptCompiler`): an equality
`equal_texts` cannot decide is an input; storing an unknown string into a domain stores
any value `stored_candidates` allows (an input), and may leave a closed domain.
"""

from __future__ import annotations

from dataclasses import dataclass

from btverify.compiler.domains import OTHER
from btverify.ir.expr import EnumSort, Expr, ExprManager

OUTSIDE = "<outside>"
"""The candidate "a string the closed destination domain does not list"."""


@dataclass(frozen=True)
class Unknown:
    """A string the abstraction lost, known only not to be one of `excluded`."""

    excluded: frozenset[str] = frozenset()


Text = str | Unknown


@dataclass(frozen=True)
class Strings:
    """A string chosen by conditions."""

    cases: tuple[tuple[Expr, Text], ...]


def listed(sort: EnumSort) -> tuple[str, ...]:
    """The strings an enum sort lists (without `<other>`)."""
    return tuple(v for v in sort.values_ if v != OTHER)


def is_open(sort: EnumSort) -> bool:
    return OTHER in sort.values_


def text_of(sort: EnumSort, value: str) -> Text:
    """What a value of `sort` says of the string: itself, or for `<other>` an `Unknown`
    excluding the listed strings."""
    return Unknown(frozenset(listed(sort))) if value == OTHER else value


def cases_of(m: ExprManager, value) -> tuple[tuple[Expr, Text], ...] | None:
    """The cases of a string-valued operand (a `Text`-like object with `.text`, an enum
    expression, a `Strings`), None when `value` is not a string."""
    if isinstance(value, Strings):
        return value.cases
    if isinstance(value, Expr):
        if not isinstance(value.sort, EnumSort):
            return None
        return tuple((m.eq(value, m.const(v, value.sort)), text_of(value.sort, v))
                     for v in value.sort.values_)
    text = getattr(value, "text", None)
    return None if text is None else ((m.TRUE, text),)


def equal_texts(a: Text, b: Text) -> bool | None:
    """Whether two strings are equal: True/False where the abstraction knows, None where
    it does not (an unknown string against one it does not exclude, or two unknowns)."""
    if isinstance(a, str) and isinstance(b, str):
        return a == b
    if isinstance(a, Unknown) and isinstance(b, Unknown):
        return None
    known, unknown = (a, b) if isinstance(a, str) else (b, a)
    return False if known in unknown.excluded else None


def stored_candidates(text: Text, sort: EnumSort) -> tuple[str, ...]:
    """The values of `sort` the string `text` may be, `OUTSIDE` among them where it may
    be a string a closed `sort` does not list (storing it leaves the domain)."""
    if isinstance(text, str):
        if text in sort.values_ and text != OTHER:
            return (text,)
        return (OTHER,) if is_open(sort) else (OUTSIDE,)
    candidates = tuple(v for v in listed(sort) if v not in text.excluded)
    return candidates + ((OTHER,) if is_open(sort) else (OUTSIDE,))


def concat(m: ExprManager, left, right) -> Strings:
    """`left .. right` (both string cases)."""
    cases = []
    for c1, t1 in left:
        for c2, t2 in right:
            both = m.and_(c1, c2)
            if not both.is_false:
                known = isinstance(t1, str) and isinstance(t2, str)
                cases.append((both, t1 + t2 if known else Unknown()))
    return Strings(tuple(cases))


def choice(m: ExprManager, condition: Expr, then, otherwise) -> Strings:
    """`condition ? then : otherwise` (both string cases)."""
    cases = [(m.and_(condition, c), t) for c, t in then]
    cases += [(m.and_(m.not_(condition), c), t) for c, t in otherwise]
    return Strings(tuple((c, t) for c, t in cases if not c.is_false))
