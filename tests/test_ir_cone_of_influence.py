"""The cone of influence keeps everything a kept expression reads: a slice is itself a
well-formed transition system (`TransitionSystem.check`)."""

from btverify.ir.coi import cone_of_influence
from btverify.ir.expr import BOOL, ExprManager
from btverify.ir.system import InputVar, StateVar, TransitionSystem


def test_a_constraint_conjunct_keeps_the_input_it_links_to_a_kept_variable():
    """`touch` is read by no next-state expression, only by a constraint conjunct with the
    state variable `docked`; a slice that keeps `docked` must keep `touch` too."""
    m = ExprManager()
    docked, moving = m.var("docked", BOOL), m.var("moving", BOOL)
    touch = m.var("touch", BOOL)
    system = TransitionSystem(
        m, (StateVar("docked", BOOL), StateVar("moving", BOOL)),
        (InputVar("touch", BOOL, "a sensor sample", m.TRUE),),
        {"docked": m.TRUE, "moving": m.FALSE},
        {"docked": m.not_(moving), "moving": docked},
        m.or_(m.not_(docked), m.not_(touch)))
    sliced = cone_of_influence(system, [docked]).system
    assert {v.name for v in sliced.state_vars} == {"docked", "moving"}
    assert [i.name for i in sliced.inputs] == ["touch"]


def test_a_slice_drops_what_no_target_reads():
    m = ExprManager()
    a, b = m.var("a", BOOL), m.var("b", BOOL)
    system = TransitionSystem(
        m, (StateVar("a", BOOL), StateVar("b", BOOL)),
        (InputVar("i", BOOL, "an input", m.TRUE),),
        {"a": m.FALSE, "b": m.FALSE},
        {"a": m.not_(a), "b": m.var("i", BOOL)}, m.TRUE)
    sliced = cone_of_influence(system, [a]).system
    assert [v.name for v in sliced.state_vars] == ["a"] and sliced.inputs == ()


def _dead_end_system():
    """`a` toggles; `err` is set by the input `i`; the constraint `!err` (read by no
    target) makes every state with `err` a dead end."""
    m = ExprManager()
    a, err = m.var("a", BOOL), m.var("err", BOOL)
    return m, TransitionSystem(
        m, (StateVar("a", BOOL), StateVar("err", BOOL)),
        (InputVar("i", BOOL, "an input", m.TRUE),),
        {"a": m.FALSE, "err": m.FALSE},
        {"a": m.not_(a), "err": m.var("i", BOOL)}, m.not_(err))


def test_a_dead_end_condition_is_kept_with_what_it_reads():
    """A slice of `a` without `!err` would go on from the states where the full system
    stops: it keeps the conjunct, `err` and the input that sets it."""
    m, system = _dead_end_system()
    sliced = cone_of_influence(system, [m.var("a", BOOL)]).system
    assert {v.name for v in sliced.state_vars} == {"a", "err"}
    assert [i.name for i in sliced.inputs] == ["i"]
    assert sliced.input_constraint is m.not_(m.var("err", BOOL))


def test_a_dead_end_condition_alone_keeps_nothing():
    """A target that reads no variable needs no state: the dead ends do not matter."""
    m, system = _dead_end_system()
    sliced = cone_of_influence(system, [m.TRUE]).system
    assert sliced.state_vars == () and sliced.inputs == ()
