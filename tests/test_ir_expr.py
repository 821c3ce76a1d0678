"""Hash-consing and simplification of IR expressions."""

from btverify.ir.expr import (
    BOOL, EnumSort, ExprManager, IntSort, evaluate, free_vars, substitute_all,
)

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


def test_equality_folds_through_ites_whose_branches_are_both_ites():
    """A status that is never RUNNING on either side of an `ite` (a result chosen of
    SUCCESS or FAILURE, or the state's status read as IDLE when it says RUNNING) is
    never RUNNING: the equality folds to false; with one side that may be RUNNING it
    does not, and means what it says."""
    m = ExprManager()
    status = EnumSort("st", ("IDLE", "RUNNING", "SUCCESS", "FAILURE"))
    g, ok = m.var("g", BOOL), m.var("ok", BOOL)
    x = m.var("x", status)
    RUNNING, IDLE = m.const("RUNNING", status), m.const("IDLE", status)
    result = m.ite(ok, m.const("SUCCESS", status), m.const("FAILURE", status))
    clamped = m.ite(m.eq(x, RUNNING), IDLE, x)
    assert m.eq(m.ite(g, result, clamped), RUNNING).is_false
    maybe = m.eq(m.ite(g, result, m.ite(ok, x, IDLE)), RUNNING)
    assert not maybe.is_false
    assert evaluate(maybe, {"g": False, "ok": True, "x": "RUNNING"}) is True
    assert evaluate(maybe, {"g": True, "ok": True, "x": "RUNNING"}) is False


def test_intervals_decide_comparisons_and_overflow():
    m = ExprManager()
    i = m.var("i", IntSort(0, 3))
    assert m.lt(i, m.const(4)).is_true
    bumped = m.add(i, m.const(1))
    assert bumped.sort == IntSort(1, 4)
    fits = m.in_range(bumped, IntSort(0, 3))
    assert not fits.is_true and evaluate(fits, {"i": 3}) is False


def test_equality_through_a_long_chain_needs_no_recursion():
    """`eq` pushed through 5000 nested `ite`s (a Sequence's result chain is as long as
    its children), then checked on every branch of the chain and on its default."""
    m = ExprManager()
    x = m.var("x", STATUS)
    conds = [m.var(f"c{k}", BOOL) for k in range(5000)]
    chain = m.ite_chain([(c, m.const(STATUS.values_[k % 3], STATUS))
                         for k, c in enumerate(conds)], x)
    running = m.eq(chain, m.const("RUNNING", STATUS))
    assert running.op.value != "eq"
    for k in (0, 1, 4999):
        values = {c.value: j == k for j, c in enumerate(conds)}
        assert evaluate(running, {**values, "x": "IDLE"}) is (STATUS.values_[k % 3] == "RUNNING")
    nothing = {c.value: False for c in conds}
    assert evaluate(running, {**nothing, "x": "RUNNING"}) is True
    assert evaluate(running, {**nothing, "x": "IDLE"}) is False


def test_support_masks_give_free_variables_and_substitution():
    m = ExprManager()
    a, b, c = m.var("a", BOOL), m.var("b", BOOL), m.var("c", BOOL)
    e = m.or_(m.and_(a, b), m.not_(c))
    assert free_vars(e) == {a, b, c}
    assert e.support & m.mask(["b"]) and not m.and_(a, c).support & m.mask(["b"])
    shared = m.and_(a, b)
    first, second, untouched = substitute_all([e, m.ite(c, shared, a), c], {"b": m.TRUE})
    assert first is m.or_(a, m.not_(c)) and second is a and untouched is c
