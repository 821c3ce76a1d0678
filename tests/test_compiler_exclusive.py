"""`btverify.compiler.exclusive.never_both`: exact on finite domains, False past its
budget."""

from __future__ import annotations

from btverify.compiler.exclusive import never_both
from btverify.ir.expr import BOOL, EnumSort, ExprManager, IntSort

COLOUR = EnumSort("colour", ("red", "green", "blue"))


def test_complementary_guards_never_hold_together():
    m = ExprManager()
    x, d = m.var("x", BOOL), m.var("d", IntSort(0, 9))
    assert never_both(x, m.not_(x))
    assert never_both(m.lt(d, m.const(5)), m.ge(d, m.const(5)))
    c = m.var("c", COLOUR)
    red = m.eq(c, m.const("red", COLOUR))
    assert never_both(red, m.and_(m.not_(red), x))
    assert never_both(red, m.or_(m.eq(c, m.const("green", COLOUR)),
                                 m.eq(c, m.const("blue", COLOUR))))


def test_overlapping_guards_may_hold_together():
    m = ExprManager()
    x, y, d = m.var("x", BOOL), m.var("y", BOOL), m.var("d", IntSort(0, 9))
    assert not never_both(x, y)
    assert not never_both(m.lt(d, m.const(5)), m.le(m.const(4), d))
    assert not never_both(m.TRUE, m.TRUE)


def test_exclusivity_that_needs_a_case_split_is_found():
    m = ExprManager()
    x, y = m.var("x", BOOL), m.var("y", BOOL)
    d = m.var("d", IntSort(0, 3))
    a = m.and_(m.or_(x, y), m.lt(d, m.const(2)))
    b = m.and_(m.or_(x, y), m.le(m.const(2), d))
    assert never_both(a, b)


def test_past_its_budget_it_does_not_claim_exclusivity():
    m = ExprManager()
    bits = [m.var(f"b{k}", BOOL) for k in range(12)]
    a = m.and_(*bits[:6], m.lt(m.var("d", IntSort(0, 9)), m.const(5)))
    b = m.and_(*bits[6:], m.le(m.const(5), m.var("d", IntSort(0, 9))))
    assert never_both(a, b)
    assert not never_both(a, b, budget=3)
