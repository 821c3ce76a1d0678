"""BT.CPP's dynamic typing of script values, over the compiler's abstract values.

BT.CPP 4.8.2 (include/behaviortree_cpp/scripting/operators.hpp, utils/safe_any.hpp)
decides at run time what a value means from its C++ type; the compiler's values are a
`BOOL` or bounded `IntSort` expression (a number), or string cases
(`btverify.compiler.strings.cases_of`: a `Text`, an enum expression, a `Strings`).
The rules, as `btverify.script.evaluator` has them (the executor, checked against the
engine):

* comparing a string with a number reads the string with `StringToDouble` (`true` 1,
  `false` 0, else `std::stod`; no number: "Any failed string to number conversion"),
  then compares doubles: `a < b` is `!(a >= b)` (so a NaN makes every ordering hold),
  `==` is within FLT_EPSILON;
* two strings compare as strings (`strcmp`);
* a value as a condition (`cast<bool>`): a string is refused; a negative number is
  refused; an integer (`int`, `long`, `bool`) other than 0 or 1 is refused; a double is
  true when non-zero.

A string the abstraction lost (`Unknown`) may read as any number or as none: where that
decides something, an input of the system decides it (and may be the run-time error).
"""

from __future__ import annotations

import math

from btverify.compiler.context import TickContext
from btverify.compiler.strings import Unknown
from btverify.convert import FLT_EPSILON, stod
from btverify.document import Location
from btverify.ir.expr import BOOL, BoolSort, Expr, IntSort

NOT_A_NUMBER = "Any failed string to number conversion"
NOT_A_BOOL = "[Any::convert]: no known safe conversion between [std::string] and [bool]"
NEGATIVE = "Value is negative and can't be converted to unsigned"
NOT_ZERO_OR_ONE = "Implicit casting to bool is not allowed"
INTEGER_HELD = ("int", "long", "bool")
"""C++ types `cast<bool>` treats as integers (anything else numeric is a double)."""

_MIRROR = {"<": ">", ">": "<", "<=": ">=", ">=": "<=", "==": "==", "!=": "!="}


def string_to_number(text: str) -> float | None:
    """BT.CPP `StringToDouble` (no scripting enums in verified trees), None where it
    throws."""
    if text == "true":
        return 1.0
    if text == "false":
        return 0.0
    return stod(text)


def as_integer(m, number: Expr) -> Expr:
    """A number as an integer expression (a bool is 0 or 1)."""
    if isinstance(number.sort, BoolSort):
        return m.ite(number, m.const(1), m.const(0))
    return number


def real_compared(m, op: str, real: float, number: Expr, real_on_left: bool) -> Expr:
    """`real op number` (or `number op real`) as BT.CPP compares doubles, `number` an
    integer or bool expression."""
    if real_on_left:
        op = _MIRROR[op]
    x = as_integer(m, number)
    if math.isnan(real):
        return m.const(op != "==")
    if op in ("==", "!="):
        nearest = round(real) if math.isfinite(real) else None
        same = m.FALSE
        if nearest is not None and abs(nearest - real) <= FLT_EPSILON:
            same = _equals(m, x, nearest)
        return same if op == "==" else m.not_(same)
    if math.isinf(real):
        above = real > 0
        return m.const(above if op in ("<", "<=") else not above)
    low, high = math.floor(real), math.ceil(real)
    bound = {"<": high, ">=": high, "<=": low, ">": low}[op]
    sort = x.sort
    if isinstance(sort, IntSort):
        bound = min(max(bound, sort.low - 1), sort.high + 1)
    compare = {"<": m.lt, ">=": m.ge, "<=": m.le, ">": m.gt}[op]
    return compare(x, m.const(bound))


def _equals(m, x: Expr, value: int) -> Expr:
    sort = x.sort
    if isinstance(sort, IntSort) and not sort.low <= value <= sort.high:
        return m.FALSE
    return m.eq(x, m.const(value))


def lost_input(c: TickContext, what: str, g: Expr, where: Location | None) -> Expr:
    """A BOOL input, read under `g`, for what the abstraction does not know."""
    line = f" at line {where.line}" if where is not None else ""
    return c.input("unknown", BOOL, f"{what}{line}", g)


def string_number_compared(c: TickContext, op: str, cases, number: Expr,
                           string_on_left: bool, g: Expr, where: Location | None) -> Expr:
    """`string op number` (or mirrored) under `g`: each string case read as a number
    (its run-time error where it is none), then compared as doubles."""
    m = c.m
    holds = []
    for condition, text in cases:
        guard = m.and_(g, condition)
        if guard.is_false:
            continue
        if isinstance(text, Unknown):
            c.error(NOT_A_NUMBER, m.and_(guard, lost_input(
                c, "whether a string the abstraction lost is not a number", guard, where)),
                where)
            holds.append(m.and_(condition, lost_input(
                c, f"whether a string the abstraction lost compares {op} a number",
                guard, where)))
            continue
        real = string_to_number(text)
        if real is None:
            c.error(NOT_A_NUMBER, guard, where)
            continue
        holds.append(m.and_(condition, real_compared(m, op, real, number, string_on_left)))
    return m.or_(*holds)


def strings_ordered(c: TickContext, op: str, left, right, g: Expr,
                    where: Location | None) -> Expr:
    """`left op right` for an ordering `op` between two string case splits (`strcmp`;
    a lost string against anything: an input)."""
    m = c.m
    python_op = {"<": str.__lt__, ">": str.__gt__, "<=": str.__le__, ">=": str.__ge__}[op]
    holds = []
    for c1, t1 in left:
        for c2, t2 in right:
            both = m.and_(c1, c2)
            if m.and_(g, both).is_false:
                continue
            if isinstance(t1, str) and isinstance(t2, str):
                holds.append(m.and_(both, m.const(python_op(t1, t2))))
            else:
                holds.append(m.and_(both, lost_input(
                    c, f"whether a string the abstraction lost compares {op}",
                    m.and_(g, both), where)))
    return m.or_(*holds)


def truth(c: TickContext, value, held: Expr | None, g: Expr, where: Location | None,
          cases=None, refused: str | None = None) -> Expr:
    """`cast<bool>()` of a value under `g` (ScriptCondition, `_skipIf`, ...): its
    run-time errors, and whether it holds. `held` is the value's C++ type (sort
    `HELD`), None for a double; `cases` its string cases when it is a string;
    `refused` replaces the message of a number that cannot be a bool (`&&`, `||`)."""
    m = c.m
    if cases is not None:
        c.error(NOT_A_BOOL, g, where)
        return m.FALSE
    if isinstance(value.sort, BoolSort):
        return value
    c.error(refused or NEGATIVE, m.and_(g, m.lt(value, m.const(0))), where)
    if held is not None:
        integer = m.or_(*(m.eq(held, m.const(t, held.sort)) for t in INTEGER_HELD))
        c.error(refused or NOT_ZERO_OR_ONE, m.and_(g, integer, m.gt(value, m.const(1))),
                where)
    return m.not_(m.eq(value, m.const(0)))


def nonzero(c: TickContext, value, g: Expr, where: Location | None, cases=None) -> Expr:
    """`cast<double>() != 0` (the condition of `?:`): a string is read by `std::stod`."""
    m = c.m
    if cases is None:
        return value if isinstance(value.sort, BoolSort) else m.not_(m.eq(value, m.const(0)))
    holds = []
    for condition, text in cases:
        guard = m.and_(g, condition)
        if guard.is_false:
            continue
        if isinstance(text, Unknown):
            c.error(NOT_A_NUMBER, m.and_(guard, lost_input(
                c, "whether a string the abstraction lost is not a number", guard, where)),
                where)
            holds.append(m.and_(condition, lost_input(
                c, "whether a string the abstraction lost is a non-zero number", guard,
                where)))
            continue
        real = stod(text)
        if real is None:
            c.error(NOT_A_NUMBER, guard, where)
        elif real != 0.0:
            holds.append(condition)
    return m.or_(*holds)
