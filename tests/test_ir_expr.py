"""Hash-consing and simplification of IR expressions."""

from btverify.ir.expr import BOOL, EnumSort, ExprManager, IntSort, evaluate, free_vars

STATUS = EnumSort("s", ("IDLE", "RUNNING", "SUCCESS"))


def test_same_structure_is_the_same_object():
    m = ExprManager()
    a, b = m.var("a", BOOL), m.var("b", BOOL)
    assert m.and_(a, b) is m.and_(b, a)
    assert m.ite(a, b, m.not_(b)) is m.ite(a, b, m.not_(b))


def test_boolean_identities():
    m = ExprManager()
    a = m.var("a", BOOL)
    assert m.and_(a, m.not_(a)).is_false
    assert m.or_(a, m.TRUE).is_true
    assert m.not_(m.not_(a)) is a
    assert m.ite(a, a, a) is a


def test_equality_is_pushed_through_constant_branches():
    m = ExprManager()
    g = m.var("g", BOOL)
    x = m.var("x", STATUS)
    chosen = m.ite(g, m.const("SUCCESS", STATUS), x)
    running = m.eq(chosen, m.const("RUNNING", STATUS))
    assert free_vars(running) == {g, x}
    assert evaluate(running, {"g": False, "x": "RUNNING"}) is True
    assert evaluate(running, {"g": True, "x": "RUNNING"}) is False


def test_intervals_decide_comparisons_and_overflow():
    m = ExprManager()
    i = m.var("i", IntSort(0, 3))
    assert m.lt(i, m.const(4)).is_true
    bumped = m.add(i, m.const(1))
    assert bumped.sort == IntSort(1, 4)
    fits = m.in_range(bumped, IntSort(0, 3))
    assert not fits.is_true and evaluate(fits, {"i": 3}) is False
