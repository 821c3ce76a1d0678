"""The regional successor function (`btverify.ir.regional`) lists the enumeration's
successors: on random trees (every builtin and the Nav2 pack), at every reachable state
explored, the same distinct successors in the same order, each with the same least
input valuation; with inputs frozen by `limits` too. The explicit engine gives the same
verdicts, statistics and counterexamples whichever of the two computes its successors.
On a generated Sequence/Fallback tree a state's path evaluates a small part of the
tick, and a system whose locals nest deeper than the bound gets no regional function."""

from __future__ import annotations

from collections import deque

import pytest
from hypothesis import HealthCheck, event, given, settings, strategies as st

from btverify.compiler import compile_tree
from btverify.engines import Limits, check, explicit
from btverify.errors import InputError
from btverify.expand import expand
from btverify.ir import regional
from btverify.ir.codegen import TooManyPaths, compile_system
from btverify.ir.expr import BOOL, ExprManager, IntSort
from btverify.ir.regional import compile_regional
from btverify.ir.system import InputVar, StateVar, TransitionSystem
from btverify.loader import load
from test_engine_layered_image import _compiled, _query
from ts_strategies import cases

EXPLORED = 40
"""Reachable states compared per drawn tree."""
MOST = 1 << 15
"""Input valuations beyond which a drawn state is not compared."""

SETTINGS = settings(max_examples=25, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.function_scoped_fixture])


def _first_of_each(found) -> list[tuple[bytes, tuple]]:
    """The enumeration's items reduced to the first valuation of each successor."""
    first: dict[bytes, tuple] = {}
    for successor, _bits, codes, _active in found:
        first.setdefault(successor, codes)
    return list(first.items())


def _compare_reachable(system, frozen: set[int], explored: int = EXPLORED) -> int:
    """Compare both functions on up to `explored` states, breadth-first from the
    initial states; the states compared."""
    enumerated = compile_system(system)
    by_region = compile_regional(system)
    assert by_region is not None
    limits = [0 if k in frozen else top for k, top in enumerate(enumerated.limits)]
    seen = set(enumerated.initial_states())
    queue = deque(seen)
    compared = 0
    while queue and compared < explored:
        state = queue.popleft()
        try:
            expected = _first_of_each(enumerated.successors(state, limits, None, MOST))
        except TooManyPaths:
            continue
        assert by_region.successors(state, limits) == expected
        compared += 1
        for successor, _codes in expected:
            if successor not in seen:
                seen.add(successor)
                queue.append(successor)
    return compared


@SETTINGS
@given(case=cases(max_depth=3, nav2=True),
       frozen=st.sets(st.integers(0, 30), max_size=3))
def test_regional_function_lists_the_enumerations_successors(case, frozen, tmp_path):
    try:
        comp = _compiled(case, tmp_path)
    except InputError as refused:
        assert "can not be converted" in refused.message, refused
        event("refused at creation")
        return
    compared = _compare_reachable(comp.system, frozen)
    event(f"compared {EXPLORED} states" if compared == EXPLORED else
          f"compared fewer than {EXPLORED} states")


@SETTINGS
@given(case=cases(max_depth=3, nav2=True), shape=st.sampled_from(("safety", "liveness")),
       picks=st.lists(st.integers(0, 1000), min_size=1, max_size=1))
def test_explicit_engine_answers_the_same_by_regions(case, shape, picks, tmp_path):
    try:
        comp = _compiled(case, tmp_path)
    except InputError as refused:
        assert "can not be converted" in refused.message, refused
        return
    query = _query(comp, shape, picks)
    limits = Limits(timeout_s=20)
    enumerated = check(query, limits, engine="explicit")
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(explicit, "_REGIONAL_FROM", 0)
        by_region = check(query, limits, engine="explicit")
    assert by_region.verdict is enumerated.verdict
    assert by_region.statistics == enumerated.statistics
    assert by_region.trace == enumerated.trace
    assert by_region.trace_init == enumerated.trace_init
    assert by_region.loop_start == enumerated.loop_start
    event(f"{shape}: {enumerated.verdict.value}")


def _large_tree(tmp_path) -> TransitionSystem:
    """A generated Sequence/Fallback tree of 200 nodes (`benchmarks/generated.py`
    builds the same shape at the benchmarks' sizes)."""
    counter = [0]

    def node(level: int, budget: int) -> str:
        counter[0] += 1
        if budget <= 1:
            return f'<Leaf{counter[0] % 3} name="leaf_{counter[0]}"/>'
        kind = "Sequence" if level % 2 == 0 else "Fallback"
        share = (budget - 1) // 4
        parts = [node(level + 1, share + (1 if k < (budget - 1) % 4 else 0))
                 for k in range(4)]
        return f'<{kind} name="n{counter[0]}">{"".join(parts)}</{kind}>'

    tree = tmp_path / "large.xml"
    tree.write_text('<root BTCPP_format="4" main_tree_to_execute="Large">'
                    f'<BehaviorTree ID="Large">{node(0, 200)}</BehaviorTree>'
                    '<TreeNodesModel>' + "".join(f'<Action ID="Leaf{k}"/>' for k in range(3))
                    + '</TreeNodesModel></root>')
    spec = tmp_path / "large.toml"
    spec.write_text("tick_period_ms = 100\n" + "".join(
        f'\n[leaves.Leaf{k}]\nkind = "async_action"\nrunning = [1, "inf"]\n'
        f'outcomes = ["SUCCESS", "FAILURE"]\n' for k in range(3)))
    from btverify.spec.load import load as load_spec
    return compile_tree(expand(load(str(tree))), load_spec(str(spec))).system


def test_a_path_evaluates_what_the_tick_touches(tmp_path):
    """On every reachable state of a large tree the regional function agrees with the
    enumeration, and its paths evaluate a fifth of its locals or fewer: the blocks of
    subtrees the state does not tick are skipped whole."""
    system = _large_tree(tmp_path)
    evaluated: list[dict] = []
    generator = regional._Regional(system)
    total = len(generator.local)
    source = "".join(generator.pieces()).replace(
        "        while True:\n",
        "        while True:\n            tally.append(K)\n", 1)
    namespace = {"reader": regional._lazy_reader(system), "least_codes": lambda x: x[1],
                 "TooManyPaths": TooManyPaths, "tally": evaluated, "clock": None}
    exec(compile(source, "<regional under test>", "exec"), namespace)
    enumerated = compile_system(system)
    seen = set(enumerated.initial_states())
    queue = deque(seen)
    while queue:
        state = queue.popleft()
        expected = _first_of_each(enumerated.successors(state, enumerated.limits))
        evaluated.clear()
        assert namespace["successors"](state, enumerated.limits) == expected
        assert evaluated and all(len(known) <= total // 5 for known in evaluated)
        for successor, _codes in expected:
            if successor not in seen:
                seen.add(successor)
                queue.append(successor)
    assert len(seen) > 100


def test_a_system_whose_locals_nest_too_deep_gets_no_regional_function(monkeypatch):
    """The parity of forty inputs: each partial parity is read twice by the next one,
    so each is a local calling the one before it."""
    m = ExprManager()
    x = m.var("x", BOOL)
    parity = x
    inputs = []
    for k in range(40):
        flip = m.var(f"flip{k}", BOOL)
        inputs.append(InputVar(f"flip{k}", BOOL, "", m.TRUE))
        parity = m.or_(m.and_(flip, m.not_(parity)), m.and_(m.not_(flip), parity))
    system = TransitionSystem(m, (StateVar("x", BOOL),), tuple(inputs),
                              {"x": m.FALSE}, {"x": parity}, m.TRUE)
    assert regional._Regional(system).nesting >= 39
    assert compile_regional(system) is not None
    monkeypatch.setattr(regional, "_MOST_NESTED", 38)
    assert compile_regional(system) is None


def test_blocks_nested_past_the_bound_still_list_the_enumerations_successors():
    """Sixty counters, the k-th set when the first k inputs hold (each input guarded by
    the one before): every write implies one more atom than the last, so the blocks
    nest sixty deep, past `_DEEPEST`, and the deepest give up their writes."""
    m = ExprManager()
    sort = IntSort(0, 1)
    count = 60
    inputs, nexts, held = [], {}, m.TRUE
    for k in range(count):
        flag = m.var(f"i{k}", BOOL)
        inputs.append(InputVar(f"i{k}", BOOL, "", held if k else m.TRUE))
        held = m.and_(held, flag)
        nexts[f"x{k}"] = m.ite(held, m.const(1, sort), m.var(f"x{k}", sort))
    system = TransitionSystem(m, tuple(StateVar(f"x{k}", sort) for k in range(count)),
                              tuple(inputs), {f"x{k}": m.const(0, sort) for k in range(count)},
                              nexts, m.TRUE)
    generator = regional._Regional(system)
    depth, stack = 0, [(generator.root, 0)]
    while stack:
        block, at = stack.pop()
        depth = max(depth, at)
        stack += [(item, at + 1) for item in block.items if isinstance(item, regional._Block)]
    assert depth == regional._DEEPEST
    assert _compare_reachable(system, set(), explored=count + 1) == count + 1
