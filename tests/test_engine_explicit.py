"""The explicit engine on hand-made transition systems whose verdicts are known."""

from __future__ import annotations

import itertools

from btverify.engines import Automaton, BuchiQuery, Limits, SafetyQuery, Verdict, check
from btverify.ir.expr import BOOL, ExprManager, IntSort, evaluate
from btverify.ir.system import InputVar, StateVar, TransitionSystem


def counter_system(high: int = 7):
    """x counts up by 0 or 1 each tick (input `step`), saturating at `high`."""
    m = ExprManager()
    sort = IntSort(0, high)
    x = m.var("x", sort)
    step = m.var("step", BOOL)
    nxt = m.ite(m.and_(step, m.lt(x, m.const(high))), m.add(x, m.const(1)), x)
    system = TransitionSystem(m, (StateVar("x", sort),), (InputVar("step", BOOL, "step", m.TRUE),),
                              {"x": m.const(0)}, {"x": nxt}, m.TRUE)
    return m, system, x


def test_shortest_counterexample_to_a_safety_property():
    m, system, x = counter_system()
    result = check(SafetyQuery(system, m.eq(x, m.const(5))))
    assert result.verdict is Verdict.VIOLATED
    assert len(result.trace) == 5
    assert [s.state["x"] for s in result.trace] == [1, 2, 3, 4, 5]
    assert all(s.inputs["step"] is True for s in result.trace)


def test_a_verdict_asked_without_its_trace_is_the_same_verdict():
    """`trace=False` (the vacuity probes) answers VIOLATED after the same search, with
    no counterexample rebuilt."""
    from btverify.engines import Session, explicit
    m, system, x = counter_system()
    with_trace = explicit.check(SafetyQuery(system, m.eq(x, m.const(5))), session=Session())
    bare = explicit.check(SafetyQuery(system, m.eq(x, m.const(5))), session=Session(),
                          trace=False)
    assert bare.verdict is with_trace.verdict is Verdict.VIOLATED
    assert bare.trace == [] and with_trace.trace
    assert bare.statistics == with_trace.statistics
    held = explicit.check(SafetyQuery(system, m.lt(m.const(7), x)), session=Session(),
                          trace=False)
    assert held.verdict is Verdict.HOLDS


def test_safety_holds_when_the_bad_state_is_unreachable():
    """x moves by 2 from 0 within 0..4: x == 1 is never reached, 3 states are."""
    m = ExprManager()
    sort = IntSort(0, 4)
    x = m.var("x", sort)
    step = m.var("step", BOOL)
    nxt = m.ite(m.and_(step, m.lt(x, m.const(3))), m.add(x, m.const(2)), x)
    system = TransitionSystem(m, (StateVar("x", sort),), (InputVar("step", BOOL, "step", m.TRUE),),
                              {"x": m.const(0)}, {"x": nxt}, m.TRUE)
    result = check(SafetyQuery(system, m.eq(x, m.const(1))))
    assert result.verdict is Verdict.HOLDS
    assert result.statistics["states"] == 3


def test_monitor_sees_the_new_state():
    """bad: x == 2 when x was 1 at the previous position. `is_one` reads the new state,
    `was_one` the monitor's value before the tick, so it lags one position."""
    m, system, x = counter_system()
    is_one, was_one = m.var("is_one", BOOL), m.var("was_one", BOOL)
    query = SafetyQuery(system, m.and_(was_one, m.eq(x, m.const(2))),
                        (StateVar("is_one", BOOL), StateVar("was_one", BOOL)),
                        {"is_one": m.FALSE, "was_one": m.FALSE},
                        {"is_one": m.eq(x, m.const(1)), "was_one": is_one})
    result = check(query)
    assert result.verdict is Verdict.VIOLATED
    assert [s.state["x"] for s in result.trace] == [1, 2]


def test_state_limit_gives_unknown():
    m, system, x = counter_system(7)
    result = check(SafetyQuery(system, m.eq(x, m.const(7))), Limits(max_states=3))
    assert result.verdict is Verdict.UNKNOWN
    assert "state limit" in result.reason


def test_liveness_violation_needs_a_loop():
    """F x == 3 fails: the counter may stop forever before 3."""
    m, system, x = counter_system(5)
    never = m.not_(m.eq(x, m.const(3)))
    automaton = Automaton(("q",), ("q",), (("q", never, "q"),), (frozenset({"q"}),))
    result = check(BuchiQuery(system, automaton))
    assert result.verdict is Verdict.VIOLATED
    assert result.loop_start is not None
    assert result.trace[result.loop_start:]
    assert all(s.state["x"] != 3 for s in result.trace)


def test_liveness_holds_only_under_fairness():
    """F x == 3 under the fairness G F step (the counter steps infinitely often):
    the negated property with the assumption as a generalised Büchi automaton with two
    accepting sets has no accepted run, while without the assumption it has one."""
    m, system, x = counter_system(5)
    step_now = m.var("stepped", BOOL)
    nexts = dict(system.next)
    nexts["stepped"] = m.var("step", BOOL)
    observed = TransitionSystem(m, system.state_vars + (StateVar("stepped", BOOL),),
                                system.inputs, {"x": m.const(0), "stepped": m.FALSE},
                                nexts, m.TRUE)
    never = m.not_(m.eq(x, m.const(3)))
    fair = Automaton(("a", "b"), ("a",),
                     (("a", m.and_(never, m.not_(step_now)), "a"),
                      ("a", m.and_(never, step_now), "b"),
                      ("b", m.and_(never, m.not_(step_now)), "a"),
                      ("b", m.and_(never, step_now), "b")),
                     (frozenset({"b"}),))
    unfair = Automaton(("a",), ("a",), (("a", never, "a"),), (frozenset({"a"}),))
    assert check(BuchiQuery(observed, fair)).verdict is Verdict.HOLDS
    assert check(BuchiQuery(observed, unfair)).verdict is Verdict.VIOLATED


def test_cone_of_influence_removes_unrelated_variables():
    m, system, x = counter_system(3)
    y = m.var("y", BOOL)
    flip = m.var("flip", BOOL)
    bigger = TransitionSystem(m, system.state_vars + (StateVar("y", BOOL),),
                              system.inputs + (InputVar("flip", BOOL, "flip", m.TRUE),),
                              {"x": m.const(0), "y": m.FALSE},
                              {**system.next, "y": m.ite(flip, m.not_(y), y)}, m.TRUE)
    result = check(SafetyQuery(bigger, m.eq(x, m.const(2))))
    assert result.verdict is Verdict.VIOLATED
    assert "removed 1 state variables, 1 inputs" in result.slice.describe()
    assert "y" in result.trace[-1].state


def test_fairness_expressions_are_justice_constraints():
    """G F stepped as a fairness expression instead of automaton states: F x == 3 holds
    under it; F x == 6 (beyond the counter's range) is violated by a lasso whose loop
    steps at least once (the counter saturates at 5 and keeps stepping)."""
    m, system, x = counter_system(5)
    step_now = m.var("stepped", BOOL)
    nexts = dict(system.next)
    nexts["stepped"] = m.var("step", BOOL)
    observed = TransitionSystem(m, system.state_vars + (StateVar("stepped", BOOL),),
                                system.inputs, {"x": m.const(0), "stepped": m.FALSE},
                                nexts, m.TRUE)

    def never(value):
        avoid = m.not_(m.eq(x, m.const(value)))
        return Automaton(("q",), ("q",), (("q", avoid, "q"),), (frozenset({"q"}),))

    assert check(BuchiQuery(observed, never(3), (step_now,))).verdict is Verdict.HOLDS
    assert check(BuchiQuery(observed, never(3))).verdict is Verdict.VIOLATED
    result = check(BuchiQuery(observed, never(6), (step_now,)))
    assert result.verdict is Verdict.VIOLATED
    loop = result.trace[result.loop_start:]
    assert any(s.state["stepped"] for s in loop)
    _assert_lasso(observed, result)


def _assert_lasso(system, result):
    """Every step of the trace is a transition of `system` (its inputs given), and some
    input valuation leads from the last state back to the state at the loop start."""
    def step(state, inputs):
        values = {**state, **inputs}
        return {v.name: evaluate(system.next[v.name], values) for v in system.state_vars}

    state = result.trace_init
    for s in result.trace:
        assert step(state, s.inputs) == s.state
        state = s.state
    back = result.trace[result.loop_start].state
    choices = [dict(zip([i.name for i in system.inputs], values))
               for values in itertools.product(*(i.sort.values() for i in system.inputs))]
    assert any(step(state, inputs) == back for inputs in choices)


def test_every_fairness_expression_must_recur():
    """Two fairness expressions that cannot both hold infinitely often (the counter
    only grows): no fair run, so even `true` forever is not violated."""
    m, system, x = counter_system(3)
    low, high = m.lt(x, m.const(2)), m.eq(x, m.const(3))
    anything = Automaton(("q",), ("q",), (("q", m.TRUE, "q"),), (frozenset({"q"}),))
    assert check(BuchiQuery(system, anything, (low,))).verdict is Verdict.VIOLATED
    assert check(BuchiQuery(system, anything, (high,))).verdict is Verdict.VIOLATED
    assert check(BuchiQuery(system, anything, (low, high))).verdict is Verdict.HOLDS
