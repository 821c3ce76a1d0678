"""The SMT engine on hand-made transition systems whose verdicts are known, and the
`auto` portfolio's rules."""

from __future__ import annotations

import dataclasses
import time

import pytest
import z3

from btverify.engines import (
    Automaton, BuchiQuery, EngineResult, Limits, SafetyQuery, Verdict, check, portfolio,
)
from btverify.engines import explicit
from btverify.engines.smt.bmc import SafetyBmc
from btverify.engines.smt.symbolic import symbolic
from btverify.errors import InternalError
from btverify.ir.expr import BOOL, ExprManager, IntSort
from btverify.ir.system import InputVar, StateVar, TransitionSystem


def counter(high: int, low: int = 0):
    """x counts up by 0 or 1 each tick (input `step`), saturating at `high`."""
    m = ExprManager()
    sort = IntSort(low, high)
    x = m.var("x", sort)
    step = m.var("step", BOOL)
    nxt = m.ite(m.and_(step, m.lt(x, m.const(high))), m.add(x, m.const(1)), x)
    system = TransitionSystem(m, (StateVar("x", sort),),
                              (InputVar("step", BOOL, "step", m.TRUE),),
                              {"x": m.const(low)}, {"x": nxt}, m.TRUE)
    return m, system, x


def test_the_engine_finds_a_shortest_counterexample():
    m, system, x = counter(7)
    result = check(SafetyQuery(system, m.eq(x, m.const(5))), engine="smt")
    assert result.verdict is Verdict.VIOLATED and result.method == "reachable states"
    assert [s.state["x"] for s in result.trace] == [1, 2, 3, 4, 5]
    assert result.trace_init == {"x": 0}


def test_bmc_finds_a_violation_at_the_first_depth_it_exists():
    m, system, x = counter(7)
    bmc = SafetyBmc(symbolic(SafetyQuery(system, m.eq(x, m.const(5))), "bitvec"))
    answers = [bmc.extend() for _ in range(5)]
    assert answers == [z3.unsat] * 4 + [z3.sat]


def test_a_counter_far_beyond_one_byte_is_handled():
    """x in 0..100000: the violation needs 70000 ticks, beyond any BMC here, but
    x < 0 is proved at once; nothing is limited to 256 values."""
    m, system, x = counter(100_000)
    result = check(SafetyQuery(system, m.lt(x, m.const(0))), engine="smt")
    assert result.verdict is Verdict.HOLDS


def test_a_property_needing_an_invariant_is_proved_by_pdr_or_induction():
    """x steps by 2 from 0 within 0..9: x == 5 is never reached; the step case fails
    for small k from x = 3, so an invariant (x even) or deep k is needed."""
    m = ExprManager()
    sort = IntSort(0, 9)
    x = m.var("x", sort)
    step = m.var("step", BOOL)
    nxt = m.ite(m.and_(step, m.lt(x, m.const(8))), m.add(x, m.const(2)), x)
    system = TransitionSystem(m, (StateVar("x", sort),),
                              (InputVar("step", BOOL, "step", m.TRUE),),
                              {"x": m.const(0)}, {"x": nxt}, m.TRUE)
    result = check(SafetyQuery(system, m.eq(x, m.const(5))), engine="smt")
    assert result.verdict is Verdict.HOLDS
    assert result.certificate is not None


def test_lasso_counterexample_to_a_liveness_property():
    m, system, x = counter(5)
    never = m.not_(m.eq(x, m.const(3)))
    automaton = Automaton(("q",), ("q",), (("q", never, "q"),), (frozenset({"q"}),))
    result = check(BuchiQuery(system, automaton), engine="smt")
    assert result.verdict is Verdict.VIOLATED and result.loop_start is not None
    assert all(s.state["x"] != 3 for s in result.trace)
    last, looped = result.trace[-1].state["x"], result.trace[result.loop_start].state["x"]
    assert looped in (last, min(last + 1, 5))  # one tick leads back into the loop


def test_liveness_under_fairness_is_proved():
    """F x == 3 under G F step: the counter steps infinitely often, so it gets there."""
    m, system, x = counter(5)
    never = m.not_(m.eq(x, m.const(3)))
    automaton = Automaton(("q",), ("q",), (("q", never, "q"),), (frozenset({"q"}),))
    stepped = m.var("stepped", BOOL)
    observed = TransitionSystem(m, system.state_vars + (StateVar("stepped", BOOL),),
                                system.inputs, {"x": m.const(0), "stepped": m.FALSE},
                                {**system.next, "stepped": m.var("step", BOOL)}, m.TRUE)
    result = check(BuchiQuery(observed, automaton, (stepped,)), engine="smt")
    assert result.verdict is Verdict.HOLDS
    assert result.method.startswith("liveness-to-safety")


def test_a_timeout_gives_unknown_never_holds():
    m, system, x = counter(100_000)
    result = check(SafetyQuery(system, m.eq(x, m.const(90_000))), Limits(timeout_s=0.5),
                   engine="smt")
    assert result.verdict is Verdict.UNKNOWN
    assert "timeout" in result.reason or "unknown" in result.reason


def test_auto_names_the_engine_that_decided():
    m, system, x = counter(7)
    result = check(SafetyQuery(system, m.eq(x, m.const(5))), engine="auto")
    assert result.verdict is Verdict.VIOLATED
    assert result.engine in ("explicit", "smt")


def test_auto_stops_the_explicit_engine_where_it_is_once_smt_has_decided(monkeypatch):
    """The explicit engine, made to spin after its head start without ever calling its
    progress callback (as inside the listing of one state's millions of successors),
    is stopped where it is as soon as the SMT engine has found the violation."""
    m, system, x = counter(7)
    finished = []

    def spinning(query, limits, progress=None, session=None):
        if limits.timeout_s is not None and limits.timeout_s <= portfolio.HEAD_START_S:
            return EngineResult(Verdict.UNKNOWN, engine="explicit", reason="head start")
        until = time.monotonic() + 300
        while time.monotonic() < until:
            pass
        finished.append(True)
        return EngineResult(Verdict.UNKNOWN, engine="explicit", reason="spun")

    monkeypatch.setattr(explicit, "check", spinning)
    monkeypatch.setattr(portfolio, "_cores", lambda: 2)
    result = check(SafetyQuery(system, m.eq(x, m.const(5))), Limits(timeout_s=600),
                   engine="auto")
    assert result.verdict is Verdict.VIOLATED and result.engine == "smt"
    assert not finished


def test_engines_that_disagree_are_an_internal_error():
    holds = EngineResult(Verdict.HOLDS, engine="explicit")
    violated = EngineResult(Verdict.VIOLATED, engine="smt")
    with pytest.raises(InternalError, match="explicit says HOLDS.*smt says VIOLATED"):
        portfolio._combined(holds, violated)
    unknown = EngineResult(Verdict.UNKNOWN, engine="explicit", reason="limit")
    assert portfolio._combined(unknown, violated) is violated


def _counter_with_flag(high: int):
    """x counts up (input `step`) to `high`; `done` is set on the tick x reaches it,
    `seen` on the tick after."""
    m = ExprManager()
    sort = IntSort(0, high)
    x, done, step = m.var("x", sort), m.var("done", BOOL), m.var("step", BOOL)
    up = m.and_(step, m.lt(x, m.const(high)))
    system = TransitionSystem(
        m, (StateVar("x", sort), StateVar("done", BOOL), StateVar("seen", BOOL)),
        (InputVar("step", BOOL, "step", m.TRUE),),
        {"x": m.const(0), "done": m.FALSE, "seen": m.FALSE},
        {"x": m.ite(up, m.add(x, m.const(1)), x),
         "done": m.or_(done, m.and_(up, m.eq(x, m.const(high - 1)))),
         "seen": done}, m.TRUE)
    return m, system, x, done


def test_a_long_counter_is_proved_by_intervals_with_a_certificate_that_checks():
    """seen -> x = 10000 needs the counter's value only at its end, and is not
    1-inductive (a state with done and x < 10000 steps into its violation): the
    reachable keys with x as an interval prove it without 10000 states; the invariant
    is accepted by the certificate checker, and the invariant `true` in its place is
    rejected."""
    from btverify.engines.smt import certificate
    m, system, x, done = _counter_with_flag(10_000)
    seen = m.var("seen", BOOL)
    result = check(SafetyQuery(system, m.and_(seen, m.lt(x, m.const(10_000)))),
                   Limits(timeout_s=120), engine="smt")
    assert result.verdict is Verdict.HOLDS
    assert result.method == "reachable states, counters as intervals"
    assert result.statistics["reachable"] < 10
    certificate.check(result.certificate)
    head = result.certificate.text.split("(define-fun invariant ", 1)[0]
    signature = result.certificate.text.split("(define-fun invariant ", 1)[1].split(" Bool\n")[0]
    weakened = dataclasses.replace(
        result.certificate, text=head + f"(define-fun invariant {signature} Bool\n  true)\n")
    with pytest.raises(certificate.Rejected, match="safety"):
        certificate.check(weakened)
    not_inductive = dataclasses.replace(
        result.certificate, text=head + f"(define-fun invariant {signature} Bool\n  (not done))\n")
    with pytest.raises(certificate.Rejected, match="consecution"):
        certificate.check(not_inductive)


def test_a_reachable_bad_state_beyond_the_intervals_is_found_exactly():
    """!done is violated (after 20 ticks): the boxes are too coarse to say so, the exact
    search finds the shortest run."""
    m, system, x, done = _counter_with_flag(20)
    result = check(SafetyQuery(system, done), Limits(timeout_s=120), engine="smt")
    assert result.verdict is Verdict.VIOLATED and result.method == "reachable states"
    assert [s.state["x"] for s in result.trace] == list(range(1, 21))
