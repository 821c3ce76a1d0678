"""String values built by scripts: `a .. b` and `c ? 'x' : 'y'` over the abstract
string domains.

A `Strings` value is a finite case split: (condition, text) pairs whose conditions are
disjoint and cover the cases where the value exists, `text` None where the string is
unknown (built from an `<other>`). A concatenation of known strings is known; with an
unknown part it is unknown. Consumers decide what an unknown string means soundly
(`ScriptCompiler`: an equality with it is an input, storing it stores any value of the
destination's domain).
"""

from __future__ import annotations

from dataclasses import dataclass

from btverify.compiler.domains import OTHER
from btverify.ir.expr import EnumSort, Expr, ExprManager


@dataclass(frozen=True)
class Strings:
    """A string chosen by conditions; `text` None: a string the abstraction lost."""

    cases: tuple[tuple[Expr, str | None], ...]


def cases_of(m: ExprManager, value) -> tuple[tuple[Expr, str | None], ...] | None:
    """The cases of a string-valued operand (a `Text`-like object with `.text`, an enum
    expression, a `Strings`), None when `value` is not a string."""
    if isinstance(value, Strings):
        return value.cases
    if isinstance(value, Expr):
        if not isinstance(value.sort, EnumSort):
            return None
        return tuple((m.eq(value, m.const(v, value.sort)), None if v == OTHER else v)
                     for v in value.sort.values_)
    text = getattr(value, "text", None)
    return None if text is None else ((m.TRUE, text),)


def concat(m: ExprManager, left, right) -> Strings:
    """`left .. right` (both string cases)."""
    cases = []
    for c1, t1 in left:
        for c2, t2 in right:
            both = m.and_(c1, c2)
            if not both.is_false:
                cases.append((both, None if t1 is None or t2 is None else t1 + t2))
    return Strings(tuple(cases))


def choice(m: ExprManager, condition: Expr, then, otherwise) -> Strings:
    """`condition ? then : otherwise` (both string cases)."""
    cases = [(m.and_(condition, c), t) for c, t in then]
    cases += [(m.and_(m.not_(condition), c), t) for c, t in otherwise]
    return Strings(tuple((c, t) for c, t in cases if not c.is_false))
