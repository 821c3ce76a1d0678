"""The explicit and the SMT engine give the same verdict on random trees, specs and
properties wherever both finish, and every counterexample of either replays on the
reference executor.

Trees and specs come from `tests/ts_strategies.py` (every builtin node); a property is
drawn over the compiled tree: a node never has some status, a world variable never has
some value, a node never starts right after another one was running (a monitor), a node
eventually succeeds (optionally under the fairness "some node is not running infinitely
often"), or a node succeeds infinitely often. Each engine gets `TIMEOUT_S` seconds; an
UNKNOWN is not compared. The suite runs `EXAMPLES` derandomized examples; a campaign
runs more: `BTVERIFY_DIFFERENTIAL_EXAMPLES=2000 .venv/bin/python -m pytest
tests/test_smt_differential.py` (then with a random seed, `--hypothesis-seed=N`).
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import os

from hypothesis import HealthCheck, event, given, settings, strategies as st

from btverify.compiler import compile_tree
from btverify.compiler.context import STATUS
from btverify.compiler.variables import NodeEvent
from btverify.trace.build import build_trace
from btverify.trace.replay import replay
from btverify.engines import Automaton, BuchiQuery, Limits, SafetyQuery, Verdict, check
from btverify.errors import InputError
from btverify.expand import expand
from btverify.ir.expr import BOOL
from btverify.ir.system import StateVar
from btverify.loader import load
from btverify.properties.translate import LIVENESS, SAFETY, Translation
from ts_strategies import cases

EXAMPLES = int(os.environ.get("BTVERIFY_DIFFERENTIAL_EXAMPLES", "12"))
TIMEOUT_S = 20.0
STATUSES = ("IDLE", "RUNNING", "SUCCESS", "FAILURE")
SHAPES = ("never status", "never world", "monitor", "eventually", "fair eventually",
          "infinitely often")


def _query(comp, shape: str, picks: list[int]):
    """The query of a drawn property shape, and its kind. Runs stop being searched at a
    run-time error of the tree (the error flag stays set once raised): `check` reports
    those as findings of their own, and the executor stops there."""
    query, kind = _drawn(comp, shape, picks)
    m = comp.manager
    fine = m.not_(comp.error())
    if kind == SAFETY:
        return SafetyQuery(query.system, m.and_(query.bad, fine), query.monitor,
                           query.monitor_init, query.monitor_next), kind
    a = query.automaton
    edges = tuple((src, m.and_(guard, fine), dst) for src, guard, dst in a.edges)
    return BuchiQuery(query.system, Automaton(a.states, a.initial, edges, a.accepting),
                      query.fairness), kind


def _drawn(comp, shape: str, picks: list[int]):
    m = comp.manager
    nodes = comp.tree.nodes
    node = nodes[picks[0] % len(nodes)]
    other = nodes[picks[1] % len(nodes)]
    is_ = lambda inst, s: m.eq(comp.status(inst), m.const(s, STATUS))  # noqa: E731
    if shape == "never status":
        return SafetyQuery(comp.system, is_(node, STATUSES[picks[2] % 4])), SAFETY
    if shape == "never world":
        w = comp.world("w")
        return SafetyQuery(comp.system, m.eq(w, m.const(picks[2] % 4, w.sort))), SAFETY
    if shape == "monitor":
        started = comp.event("started", node)
        was = m.var("monitor.was_running", BOOL)
        monitor = (StateVar("monitor.was_running", BOOL),)
        return SafetyQuery(comp.system, m.and_(started, was), monitor,
                           {"monitor.was_running": m.FALSE},
                           {"monitor.was_running": is_(other, "RUNNING")}), SAFETY
    if shape in ("eventually", "fair eventually"):
        waiting = m.not_(is_(node, "SUCCESS"))
        automaton = Automaton(("q",), ("q",), (("q", waiting, "q"),), (frozenset({"q"}),))
        fairness = (m.not_(is_(other, "RUNNING")),) if shape == "fair eventually" else ()
        return BuchiQuery(comp.system, automaton, fairness), LIVENESS
    never = m.not_(is_(node, "SUCCESS"))
    automaton = Automaton(("a", "b"), ("a",),
                          (("a", m.TRUE, "a"), ("a", never, "b"), ("b", never, "b")),
                          (frozenset({"b"}),))
    return BuchiQuery(comp.system, automaton), LIVENESS


def _replays(comp, env, tree_path: str, result, query, kind) -> None:
    """The counterexample replays on the executor. The drawn spec exists only in memory:
    the trace records a file standing for it (traces carry copies of their sources)."""
    spec = Path(tree_path).with_suffix(".generated.toml")
    spec.write_text("# the drawn environment of tests/test_smt_differential.py\n")
    comp = dataclasses.replace(comp, env=dataclasses.replace(comp.env, path=str(spec), files=()))
    translation = Translation(kind, query, None, tuple(v.name for v in query.monitor))
    trace = build_trace(comp, result, translation, [], property_name="drawn",
                        formula="drawn", tree_path=tree_path, spec_path=str(spec))
    outcome = replay(trace, comp.tree, env)
    assert outcome.reproduced, (result.engine, outcome.tick, outcome.difference)


@settings(max_examples=EXAMPLES, deadline=None, derandomize=EXAMPLES <= 12,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture,
                                 HealthCheck.data_too_large])
@given(case=cases(max_depth=2), shape=st.sampled_from(SHAPES),
       picks=st.lists(st.integers(0, 1000), min_size=3, max_size=3))
def test_engines_agree_and_their_counterexamples_replay(case, shape, picks, tmp_path):
    path = tmp_path / "tree.xml"
    path.write_text(case.xml)
    try:
        comp = compile_tree(expand(load(str(path))), case.env)
        comp = comp.observing(NodeEvent(inst.uid, "started") for inst in comp.tree.nodes)
    except InputError as refused:  # a literal BT.CPP refuses at creation: no system
        assert "can not be converted" in refused.message, refused
        event("refused at creation")
        return
    query, kind = _query(comp, shape, picks)
    results = {engine: check(query, Limits(timeout_s=TIMEOUT_S), engine=engine)
               for engine in ("explicit", "smt")}
    verdicts = {e: r.verdict for e, r in results.items()}
    if Verdict.UNKNOWN not in verdicts.values():
        assert verdicts["explicit"] is verdicts["smt"], (shape, verdicts, case.xml)
    for result in results.values():
        if result.verdict is Verdict.VIOLATED:
            _replays(comp, case.env, str(path), result, query, kind)
    event(f"{shape}: " + ", ".join(f"{e} {v.value}" for e, v in verdicts.items()))
