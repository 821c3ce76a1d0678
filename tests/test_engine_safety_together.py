"""Safety queries without monitors over one system, asked in one `Session`, are
answered by one breadth-first search of their shared core: each gets the verdict, the
states and depth, and the counterexample that its own search over that core gives, on
random trees (every builtin and the Nav2 pack), with and without a state limit; a
query asked under another state limit than the one the shared search ran with gets
its own search; a shared search cut by its budget runs again for the next query."""

from __future__ import annotations

import pytest
from hypothesis import HealthCheck, event, given, settings, strategies as st

from btverify.compiler import compile_tree
from btverify.compiler.context import STATUS
from btverify.engines import Limits, SafetyQuery, Session, Verdict, explicit
from btverify.errors import InputError
from btverify.expand import expand
from btverify.loader import load
from test_engine_layered_image import _compiled
from ts_strategies import cases, environment

STATUSES = ("IDLE", "RUNNING", "SUCCESS", "FAILURE")
DELAYED = """<root BTCPP_format="4" main_tree_to_execute="Main">
  <BehaviorTree ID="Main">
    <Sequence>
      <AlwaysSuccess/>
      <Delay delay_msec="1000"><AlwaysSuccess/></Delay>
    </Sequence>
  </BehaviorTree>
</root>"""
SETTINGS = settings(max_examples=25, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.function_scoped_fixture])


def _queries(comp, picks: list[int]) -> list[SafetyQuery]:
    m = comp.manager
    nodes = comp.tree.nodes
    return [SafetyQuery(comp.system, m.eq(comp.status(nodes[p % len(nodes)]),
                                          m.const(STATUSES[p % 4], STATUS)))
            for p in picks]


def _answer(result):
    figures = {k: v for k, v in result.statistics.items() if k != "transitions"}
    return result.verdict, figures, result.trace, result.trace_init


def _not_together(*_args):
    """Each query its own search (over the session's shared core)."""
    return None


def _searches(patch) -> list[int]:
    """Patch `_Search.reach_labels` to count its calls; the list of the label counts."""
    calls: list[int] = []
    original = explicit._Search.reach_labels

    def counted(self, count):
        calls.append(count)
        return original(self, count)

    patch.setattr(explicit._Search, "reach_labels", counted)
    return calls


@SETTINGS
@given(case=cases(max_depth=3, nav2=True),
       picks=st.lists(st.integers(0, 1000), min_size=2, max_size=5),
       most=st.sampled_from((None, 3, 12)))
def test_safety_queries_searched_together_get_their_own_answers(case, picks, most,
                                                                tmp_path):
    try:
        comp = _compiled(case, tmp_path)
    except InputError as refused:
        assert "can not be converted" in refused.message, refused
        return
    queries = _queries(comp, picks)
    limits = Limits(max_states=most, timeout_s=30)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(explicit, "_searched_together", _not_together)
        alone_session = Session(queries)
        alone = [_answer(explicit.check(q, limits, session=alone_session)) for q in queries]
    session = Session(queries)
    with pytest.MonkeyPatch.context() as patch:
        calls = _searches(patch)
        together = [_answer(explicit.check(q, limits, session=session)) for q in queries]
    assert together == alone
    if not any(verdict is Verdict.UNKNOWN for verdict, *_ in together):
        assert calls == [len(queries)]
    event(", ".join(sorted({verdict.value for verdict, *_ in together})))


def test_a_query_under_another_state_limit_is_searched_alone(tmp_path):
    path = tmp_path / "tree.xml"
    path.write_text(DELAYED)
    comp = compile_tree(expand(load(str(path))), environment({}))
    queries = _queries(comp, [3, 7])
    session = Session(queries)
    first = explicit.check(queries[0], Limits(), session=session)
    assert first.verdict is Verdict.HOLDS
    with pytest.MonkeyPatch.context() as patch:
        calls = _searches(patch)
        limited = explicit.check(queries[1], Limits(max_states=2), session=session)
    assert calls == [1]
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(explicit, "_searched_together", _not_together)
        own = explicit.check(queries[1], Limits(max_states=2), session=Session(queries))
    assert _answer(limited) == _answer(own)
    assert limited.verdict is Verdict.UNKNOWN


def test_a_shared_search_cut_by_its_budget_runs_again_for_the_next_query(tmp_path):
    """The first query's shared search stops at its state limit; the next query, under
    no limit, runs it again and it answers every query, so the third asks nothing."""
    path = tmp_path / "tree.xml"
    path.write_text(DELAYED)
    comp = compile_tree(expand(load(str(path))), environment({}))
    queries = _queries(comp, [3, 7, 11])
    session = Session(queries)
    with pytest.MonkeyPatch.context() as patch:
        calls = _searches(patch)
        cut = explicit.check(queries[0], Limits(max_states=2), session=session)
        assert calls == [3, 1] and cut.verdict is Verdict.UNKNOWN  # shared, then its own
        answers = [explicit.check(q, Limits(), session=session) for q in queries[1:]]
        assert calls == [3, 1, 3]  # the shared search again, for both
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(explicit, "_searched_together", _not_together)
        alone = Session(queries)
        assert [_answer(a) for a in answers] == \
            [_answer(explicit.check(q, Limits(), session=alone)) for q in queries[1:]]
