"""Sensor samples are enumerated only where they matter (`btverify.ir.relevance`).

On random transition systems with copies of their always-active inputs (at every state)
and on random trees (every builtin and the Nav2 pack; at the reachable states explored,
with inputs frozen by `limits` too), the enumeration with the conditions, its skipped
items filled in, lists exactly the valuations and successors of the plain enumeration;
where an input's relevance condition is false, changing the input alone changes no
root it covers (at random valuations, reachable or not); and the explicit engine gives
the same verdicts, statistics and counterexamples with and without the conditions."""

from __future__ import annotations

import itertools
import random
from collections import deque

import pytest
from hypothesis import HealthCheck, event, given, settings, strategies as st

from btverify.compiler.variables import SensorObserved
from btverify.engines import Automaton, BuchiQuery, Limits, SafetyQuery, check, explicit
from btverify.errors import InputError
from btverify.ir.codegen import TooManyPaths, _conjuncts, compile_system
from btverify.ir.expr import BOOL, ExprManager, evaluate_all, postorder, sort_size
from btverify.ir import relevance as relevance_module
from btverify.ir.relevance import Samples, _Stability, relevance
from btverify.ir.system import InputVar, StateVar, TransitionSystem
from test_engine_layered_image import _compiled, _query, assert_same_answer
from test_ir_codegen import systems
from ts_strategies import cases

EXPLORED = 40
"""Reachable states compared per drawn tree."""
MOST = 1 << 15
"""Input valuations beyond which a drawn state is not compared."""
VALUATIONS = 30
"""Random valuations at which each condition is checked."""

SETTINGS = settings(max_examples=25, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.function_scoped_fixture])


def _system(case, tmp_path):
    try:
        return _compiled(case, tmp_path)
    except InputError as refused:
        assert "can not be converted" in refused.message, refused
        return None


def _roots(system, x):
    copies = {v.name for v in system.state_vars if system.next[v.name] is x}
    return ([system.next[v.name] for v in system.state_vars if v.name not in copies]
            + [i.guard for i in system.inputs] + _conjuncts(system.input_constraint))


@SETTINGS
@given(case=cases(max_depth=3, nav2=True), seed=st.integers(0, 1 << 30))
def test_where_an_input_is_not_relevant_no_root_depends_on_it(case, seed, tmp_path):
    comp = _system(case, tmp_path)
    if comp is None:
        return
    irrelevant = _irrelevant_valuations_checked(comp.system, random.Random(seed), VALUATIONS)
    event("some input irrelevant somewhere" if irrelevant else "every input relevant")


@st.composite
def sampled_systems(draw):
    """A random system (`test_ir_codegen.systems`) with a copy of each of some of its
    always-active inputs among its state variables, read by no one (a sample output)."""
    system, _labels = draw(systems())
    m = system.manager
    copies = [StateVar(f"copy.{i.name}", i.sort) for i in system.inputs
              if i.guard.is_true and draw(st.booleans())]
    nexts = {**system.next, **{v.name: m.var(v.name[5:], v.sort) for v in copies}}
    init = {**system.init, **{v.name: m.const(v.sort.values()[0], v.sort) for v in copies}}
    return TransitionSystem(m, system.state_vars + tuple(copies), system.inputs, init,
                            nexts, system.input_constraint)


@settings(max_examples=200, deadline=None)
@given(system=sampled_systems())
def test_skipping_irrelevant_samples_lists_every_valuation_of_every_state(system):
    samples = Samples(system)
    plain = compile_system(system)
    skipping = compile_system(system, relevance=samples.relevance)
    skipped = 0
    for codes in itertools.product(*(range(sort_size(v.sort)) for v in system.state_vars)):
        state = bytes(codes)
        expected = plain.successors(state, plain.limits)
        found = skipping.successors(state, skipping.limits)
        skipped += len(expected) - len(found)
        assert _valuations(samples.filled(found)) == _valuations(expected)
    event("valuations skipped" if skipped else "no valuation skipped")


@settings(max_examples=300, deadline=None)
@given(system=sampled_systems(), seed=st.integers(0, 1 << 30))
def test_where_a_drawn_systems_input_is_not_relevant_no_root_depends_on_it(system, seed):
    assert _irrelevant_valuations_checked(system, random.Random(seed), 200) >= 0


@settings(max_examples=200, deadline=None)
@given(system=sampled_systems(), seed=st.integers(0, 1 << 30))
def test_a_node_told_stable_has_that_value_whatever_the_input(system, seed):
    """`_Stability.stably(node, value, depth)`, the stability the open paths rest on:
    where it holds, the boolean node is `value` for every value of x (three levels
    deep, beyond what the analysis uses)."""
    m, draw = system.manager, random.Random(seed)
    roots = list(system.next.values()) + _conjuncts(system.input_constraint)
    nodes = [n for n in postorder(roots) if n.sort == BOOL]
    for i in system.inputs:
        x = m.var(i.name, i.sort)
        stability = _Stability(x.support, 3)
        told = [(n, value, stability.stably(n, value, 3)) for n in nodes
                for value in (False, True)]
        for _ in range(20):
            values = {v.name: draw.choice(v.sort.values()) for v in system.state_vars}
            values.update((j.name, draw.choice(j.sort.values())) for j in system.inputs)
            holds = evaluate_all([t for _, _, t in told], values)
            for (node, value, _), stable in zip(told, holds):
                if stable:
                    for other in i.sort.values():
                        assert evaluate_all([node], {**values, i.name: other})[0] == value


def test_stability_of_each_operator_holds_at_every_valuation():
    """Every shape the stability is told for (negation, conjunction, disjunction, an
    `ite` with a condition that reads x or not), at every valuation of x, s, t."""
    m = ExprManager()
    x, s, t = (m.var(n, BOOL) for n in ("x", "s", "t"))
    shapes = [m.ite(s, x, t), m.ite(s, t, x), m.ite(x, s, t), m.ite(s, m.and_(x, t), t),
              m.not_(m.ite(s, x, t)), m.and_(s, m.or_(x, t)), m.or_(m.not_(s), m.and_(x, t)),
              m.ite(s, m.or_(x, t), m.and_(x, t)), m.not_(m.and_(t, m.not_(m.or_(x, s))))]
    stability = _Stability(x.support, 3)
    for shape in shapes:
        for node in postorder([shape]):
            if node.sort != BOOL:
                continue
            for value in (False, True):
                told = stability.stably(node, value, 3)
                for s_value, t_value, x_value in itertools.product((False, True), repeat=3):
                    at = {"s": s_value, "t": t_value}
                    if evaluate_all([told], {**at, "x": x_value})[0]:
                        assert {evaluate_all([node], {**at, "x": v})[0]
                                for v in (False, True)} == {value}, (node, value, at)


def _two_samples_system(constraint=None):
    """Sensors a, b (always active, copied into `seen.a`, `seen.b`), a state variable
    s, and `both` = a and b: at a = 0 the value of b does not matter, nor at b = 0 that
    of a, yet at a = b = 1 both do."""
    m = ExprManager()
    a, b, s = m.var("a", BOOL), m.var("b", BOOL), m.var("s", BOOL)
    variables = tuple(StateVar(n, BOOL) for n in ("s", "both", "seen.a", "seen.b"))
    nexts = {"s": s, "both": m.and_(a, b), "seen.a": a, "seen.b": b}
    return TransitionSystem(
        m, variables, (InputVar("a", BOOL, "a", m.TRUE), InputVar("b", BOOL, "b", m.TRUE)),
        {n: m.FALSE for n in nexts}, nexts,
        m.TRUE if constraint is None else constraint(m, a, b, s))


def _all_listed(system) -> int:
    """Compare both enumerations at every state; the items skipped."""
    samples = Samples(system)
    plain = compile_system(system)
    skipping = compile_system(system, relevance=samples.relevance)
    skipped = 0
    for codes in itertools.product(*(range(sort_size(v.sort)) for v in system.state_vars)):
        expected = plain.successors(bytes(codes), plain.limits)
        found = skipping.successors(bytes(codes), skipping.limits)
        skipped += len(expected) - len(found)
        assert _valuations(samples.filled(found)) == _valuations(expected)
    return skipped


def test_an_input_skipped_under_another_inputs_first_value_makes_that_one_matter():
    """Under a = 0, b is skipped (both = 0 whatever b is), and a, checked only at
    b = 0 where it does not matter either, must still be enumerated: at b = 1 it does."""
    assert _all_listed(_two_samples_system()) > 0


def test_a_valuation_a_conjunct_rejects_makes_the_inputs_it_reads_matter():
    """With s, the constraint `a or not s` rejects a = 0 before any valuation of the
    tick is complete: a must still be enumerated, a = 1 is allowed."""
    def constraint(m, a, b, s):
        return m.or_(a, m.not_(s))
    system = _two_samples_system(constraint)
    assert _all_listed(system) > 0
    with_s = compile_system(system, relevance=Samples(system).relevance)
    state = bytes((1, 0, 0, 0))
    assert sorted(codes for _t, _b, codes, _a in with_s.successors(state, with_s.limits)) \
        == [(1, 0), (1, 1)]


def _irrelevant_valuations_checked(system, draw: random.Random, count: int) -> int:
    """At `count` random valuations, per input: where its condition is false, every
    root has the same value whatever the input is; the valuations where it was."""
    m = system.manager
    irrelevant = 0
    for i in system.inputs:
        x = m.var(i.name, i.sort)
        roots = _roots(system, x)
        condition = relevance(roots, x)
        for _ in range(count):
            values = {v.name: draw.choice(v.sort.values()) for v in system.state_vars}
            values.update((j.name, draw.choice(j.sort.values())) for j in system.inputs)
            if evaluate_all([condition], values)[0]:
                continue
            irrelevant += 1
            expected = evaluate_all(roots, values)
            for value in i.sort.values():
                assert evaluate_all(roots, {**values, i.name: value}) == expected, i.name
    return irrelevant


def _valuations(found) -> list[tuple[bytes, tuple]]:
    return sorted((successor, codes) for successor, _bits, codes, _active in found)


def _compare_reachable(system, frozen: set[int]) -> int:
    """Both enumerations at up to `EXPLORED` states, breadth-first from the initial
    states; the items the conditions let the enumeration skip."""
    samples = Samples(system)
    plain = compile_system(system)
    skipping = compile_system(system, relevance=samples.relevance)
    limits = [0 if k in frozen else top for k, top in enumerate(plain.limits)]
    seen = set(plain.initial_states())
    queue = deque(seen)
    compared = skipped = 0
    while queue and compared < EXPLORED:
        state = queue.popleft()
        try:
            expected = plain.successors(state, limits, None, MOST)
        except TooManyPaths:
            continue
        found = skipping.successors(state, limits, None, MOST)
        skipped += len(expected) - len(found)
        assert _valuations(samples.filled(found)) == _valuations(expected)
        compared += 1
        for successor, *_ in expected:
            if successor not in seen:
                seen.add(successor)
                queue.append(successor)
    return skipped


@SETTINGS
@given(case=cases(max_depth=3, nav2=True), frozen=st.sets(st.integers(0, 30), max_size=3))
def test_the_enumeration_skipping_irrelevant_samples_lists_every_valuation(case, frozen,
                                                                           tmp_path):
    comp = _system(case, tmp_path)
    if comp is None:
        return
    skipped = _compare_reachable(comp.system, frozen)
    event("valuations skipped" if skipped else "no valuation skipped")


def _without_relevance(self, system):
    self.relevance = {}


def _sensing_query(comp, shape: str, picks: list[int], sensor: str):
    """A query of `test_engine_layered_image` whose label also reads the last sample of
    `sensor` (so its copy is a label's, and the filled-in values count)."""
    comp = comp.observing([SensorObserved(name) for name in comp.env.sensors])
    m = comp.manager
    sample = comp.sensor(sensor)
    seen = sample if sample.sort == BOOL else m.eq(sample, m.const(1, sample.sort))
    query = _query(comp, shape, picks)
    if shape == "safety":
        return SafetyQuery(query.system, m.and_(query.bad, seen))
    (source, waiting, target), = query.automaton.edges
    return BuchiQuery(query.system, Automaton(
        query.automaton.states, query.automaton.initial,
        ((source, m.and_(waiting, m.not_(seen)), target),), query.automaton.accepting))


@SETTINGS
@given(case=cases(max_depth=3, nav2=True), shape=st.sampled_from(("safety", "liveness")),
       picks=st.lists(st.integers(0, 1000), min_size=1, max_size=1),
       sensor=st.sampled_from(("f", "n")))
def test_explicit_engine_answers_the_same_skipping_irrelevant_samples(case, shape, picks,
                                                                      sensor, tmp_path):
    comp = _system(case, tmp_path)
    if comp is None:
        return
    query = _sensing_query(comp, shape, picks, sensor)
    limits = Limits(timeout_s=20)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(explicit, "_RELEVANCE_FROM", 1)  # from the first state
        skipping = check(query, limits, engine="explicit")
        patch.setattr(explicit.Samples, "__init__", _without_relevance)
        plain = check(query, limits, engine="explicit")
    assert_same_answer(skipping, plain)
    event(f"{shape}: {plain.verdict.value}")


def test_a_system_past_the_analysis_bound_enumerates_every_sample(monkeypatch):
    """Past `_MOST_WORK` no input gets a condition, so none is skipped."""
    system = _two_samples_system()
    assert Samples(system).relevance
    monkeypatch.setattr(relevance_module, "_MOST_WORK", 0)
    assert Samples(system).relevance == {}
    assert _all_listed(system) == 0
