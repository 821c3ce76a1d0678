"""The explicit engine within its limits: the deadline holds inside the enumeration of a
state's inputs, and what it cannot encode is UNKNOWN with the reason, never a crash."""

from __future__ import annotations

import time

from btverify.engines import Automaton, BuchiQuery, Limits, SafetyQuery, Verdict, check
from btverify.ir.expr import BOOL, ExprManager
from btverify.ir.system import InputVar, StateVar, TransitionSystem


def many_inputs(count: int):
    """`x` becomes the conjunction of `count` free boolean inputs or stays true while one
    `seen_k` is, `seen_k` records input k: 2^count valuations per state, each to its own
    successor (no reading of inputs on demand can spare one)."""
    m = ExprManager()
    ins = [m.var(f"in{k}", BOOL) for k in range(count)]
    x = m.var("x", BOOL)
    seen = [m.var(f"seen{k}", BOOL) for k in range(count)]
    inputs = tuple(InputVar(f"in{k}", BOOL, f"input {k}", m.TRUE) for k in range(count))
    state = (StateVar("x", BOOL),) + tuple(StateVar(f"seen{k}", BOOL) for k in range(count))
    system = TransitionSystem(m, state, inputs,
                              {v.name: m.FALSE for v in state},
                              {"x": m.or_(m.and_(*ins), m.and_(x, m.or_(*seen))),
                               **{f"seen{k}": i for k, i in enumerate(ins)}},
                              m.TRUE)
    return m, system, x, seen


def test_the_deadline_stops_the_enumeration_of_one_state_s_inputs():
    m, system, x, bits = many_inputs(24)
    bad = m.and_(x, m.not_(m.or_(*bits)))  # unreachable, and reads every input
    started = time.perf_counter()
    result = check(SafetyQuery(system, bad), Limits(timeout_s=0.5), engine="explicit")
    assert result.verdict is Verdict.UNKNOWN
    assert "timeout" in result.reason
    assert time.perf_counter() - started < 10  # 2^24 valuations would take minutes


def test_an_automaton_of_more_than_255_states_is_unknown_not_a_crash():
    m, system, x, _ = many_inputs(1)
    states = tuple(range(300))
    edges = tuple((q, m.TRUE, q + 1) for q in states[:-1]) + ((299, m.TRUE, 299),)
    automaton = Automaton(states, (0,), edges, (frozenset({299}),))
    result = check(BuchiQuery(system, automaton), engine="explicit")
    assert result.verdict is Verdict.UNKNOWN
    assert "300 states" in result.reason
