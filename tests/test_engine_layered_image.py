"""The layered image of a state (`btverify.ir.image`) is the enumeration's list of
successors: on random trees (every builtin and the Nav2 pack), at every reachable state
explored, the same distinct (successor, label bits) in the same order, each with the
same first input valuation; with inputs frozen by `limits` too. The explicit engine
gives the same verdicts, statistics and counterexamples whichever of the two computes
its successors. On a tree where a RecoveryNode retries synchronous conditions within
one tick (Nav2's through-poses tree with one outer retry), the two agree on every
reachable state."""

from __future__ import annotations

import pathlib
from collections import deque

import pytest
from hypothesis import HealthCheck, event, given, settings, strategies as st

from btverify.compiler import compile_tree
from btverify.compiler.context import STATUS
from btverify.engines import Automaton, BuchiQuery, Limits, SafetyQuery, check, explicit
from btverify.errors import InputError
from btverify.expand import expand
from btverify.ir.codegen import TooManyPaths, compile_system
from btverify.ir.image import compile_image
from btverify.loader import load
from btverify.spec.load import load as load_spec
from ts_strategies import cases

ROOT = pathlib.Path(__file__).resolve().parent.parent
STATUSES = ("IDLE", "RUNNING", "SUCCESS", "FAILURE")
EXPLORED = 40
"""Reachable states compared per drawn tree."""
MOST = 1 << 15
"""Input valuations beyond which a drawn state is not compared (the enumeration walks
them all)."""

SETTINGS = settings(max_examples=25, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.function_scoped_fixture])


def _compiled(case, tmp_path):
    path = tmp_path / "tree.xml"
    path.write_text(case.xml)
    return compile_tree(expand(load(str(path))), case.env)


def _first_of_each(found) -> list[tuple[bytes, int, tuple]]:
    """The enumeration's items reduced to the first valuation of each (successor,
    bits), in their order."""
    first: dict[tuple[bytes, int], tuple] = {}
    for successor, bits, codes, _active in found:
        first.setdefault((successor, bits), codes)
    return [(successor, bits, codes) for (successor, bits), codes in first.items()]


def _labels(comp, picks: list[int]):
    m = comp.manager
    nodes = comp.tree.nodes
    return [m.eq(comp.status(nodes[p % len(nodes)]), m.const(STATUSES[p % 4], STATUS))
            for p in picks]


def _compare_reachable(system, labels, frozen: set[int], explored: int = EXPLORED) -> int:
    """Compare both functions on up to `explored` states, breadth-first from the
    initial states; the states compared."""
    enumerated = compile_system(system, labels)
    layered = compile_image(system, labels)
    limits = [0 if k in frozen else top for k, top in enumerate(enumerated.limits)]
    width = len(enumerated.initial_states()[0]) if system.state_vars else 0
    seen = set(enumerated.initial_states())
    queue = deque(seen)
    compared = 0
    while queue and compared < explored:
        state = queue.popleft()
        try:
            expected = _first_of_each(enumerated.successors(state, limits, None, MOST))
        except TooManyPaths:
            continue
        assert layered.successors(state, limits) == expected
        compared += 1
        for successor, _bits, _codes in expected:
            assert len(successor) == width
            if successor not in seen:
                seen.add(successor)
                queue.append(successor)
    return compared


@SETTINGS
@given(case=cases(max_depth=3, nav2=True),
       picks=st.lists(st.integers(0, 1000), min_size=0, max_size=3),
       frozen=st.sets(st.integers(0, 30), max_size=3))
def test_layered_image_lists_the_enumerations_successors(case, picks, frozen, tmp_path):
    try:
        comp = _compiled(case, tmp_path)
    except InputError as refused:
        assert "can not be converted" in refused.message, refused
        event("refused at creation")
        return
    compared = _compare_reachable(comp.system, _labels(comp, picks), frozen)
    event(f"compared {EXPLORED} states" if compared == EXPLORED else
          f"compared fewer than {EXPLORED} states")


def _query(comp, shape: str, picks: list[int]):
    m = comp.manager
    never = m.not_(comp.error())
    status = _labels(comp, picks)
    if shape == "safety":
        return SafetyQuery(comp.system, m.and_(status[0], never))
    waiting = m.and_(m.not_(status[0]), never)
    return BuchiQuery(comp.system, Automaton(("q",), ("q",), (("q", waiting, "q"),),
                                             (frozenset({"q"}),)))


def assert_same_answer(result, expected) -> None:
    """The same verdict, statistics and counterexample."""
    assert result.verdict is expected.verdict
    assert result.statistics == expected.statistics
    assert result.trace == expected.trace
    assert result.trace_init == expected.trace_init
    assert result.loop_start == expected.loop_start


def _always_layered(self, state):
    raise TooManyPaths()


@SETTINGS
@given(case=cases(max_depth=3, nav2=True), shape=st.sampled_from(("safety", "liveness")),
       picks=st.lists(st.integers(0, 1000), min_size=1, max_size=1))
def test_explicit_engine_answers_the_same_by_layers(case, shape, picks, tmp_path):
    try:
        comp = _compiled(case, tmp_path)
    except InputError as refused:
        assert "can not be converted" in refused.message, refused
        return
    query = _query(comp, shape, picks)
    limits = Limits(timeout_s=20)
    enumerated = check(query, limits, engine="explicit")
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(explicit._CoreSuccessors, "_enumerated", _always_layered)
        layered = check(query, limits, engine="explicit")
    assert_same_answer(layered, enumerated)
    event(f"{shape}: {enumerated.verdict.value}")


def test_a_tick_of_synchronous_retries_has_the_same_successors_by_layers(tmp_path):
    """Nav2's through-poses tree with the outer RecoveryNode at one retry: each state
    has thousands of input valuations, the layers a few partial ticks each."""
    source = ROOT / "trees" / "nav2" / "navigate_through_poses_w_replanning_and_recovery.xml"
    tree = tmp_path / "one_retry.xml"
    tree.write_text(source.read_text("utf-8").replace(
        'number_of_retries="6" name="NavigateRecovery"',
        'number_of_retries="1" name="NavigateRecovery"'), "utf-8")
    env = load_spec(str(ROOT / "properties" / "nav2" / "through_poses.toml"))
    comp = compile_tree(expand(load(str(tree))), env)
    labels = [comp.world("moving"), comp.world("recovering")]
    assert _compare_reachable(comp.system, labels, set(), explored=12) == 12
