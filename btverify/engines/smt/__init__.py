"""The SMT engine: Z3 on the symbolic system of a query (`engines.smt.symbolic`).

A safety query is first taken one tick deep (a violation in the first tick, or a
property that is 1-inductive: a few solver calls, where listing the reachable states
may take long), then by the reachability search (`reach`), then depth by depth.
Depth by depth (`_deepen`): bounded model checking (`bmc`; for a Büchi query, of
lassos) finds a shortest counterexample; the completeness threshold (`diameter`), the
k-induction step case (`induction`) and, in growing time slices, Spacer (`pdr`) try to
prove the property, for a Büchi query on its liveness-to-safety system (`l2s`). A proof
carries its `certificate`.

Every Z3 call gets the time left (`Limits.timeout_s`); a timeout or an `unknown` answer
is UNKNOWN, never HOLDS. `Limits.max_states` bounds only the reachability search. Counterexamples are runs
of the slice, rebuilt on the full system by `engines.rebuild`.
"""

from __future__ import annotations

import copy
import time

import z3

from btverify.engines import (
    BuchiQuery, EngineResult, Limits, Progress, Query, Session, SliceSummary, Verdict,
)
from btverify.engines.rebuild import RebuildTimeout, SliceMove, rebuild
from btverify.engines.smt.bmc import LassoBmc, SafetyBmc
from btverify.engines.smt.certificate import Certificate
from btverify.engines.smt.diameter import Diameter
from btverify.engines.smt.induction import KInduction
from btverify.engines.smt.l2s import liveness_to_safety
from btverify.engines.smt.pdr import spacer
from btverify.engines.smt.reach import Reachability
from btverify.engines.smt.symbolic import Symbolic, symbolic
from btverify.engines.smt.trace import slice_run
from btverify.ir.expr import IntSort

ENCODING = "bitvec"
"""The encoding of finite sorts (`engines.smt.encoding`); `benchmarks/` measures both."""

_INDUCTION_AT = frozenset([1, 2, 3, 4, 6, 8] + [2 ** j for j in range(4, 20)]
                          + [3 * 2 ** j for j in range(2, 20)])
"""The depths at which the k-induction step case is asked (it is costly when it fails)."""

_PDR_FROM = 8
_PDR_EVERY = 8
_PDR_SLICE_S = 2.0
"""Spacer first runs after depth `_PDR_FROM`, then every `_PDR_EVERY` depths, for
`_PDR_SLICE_S` seconds doubling each time (a Spacer that gave up is not an answer)."""


_FIRST_TICK_SHARE = 0.1
"""The share of the time left that the first tick of a safety query may take."""

_REACH_STATES = 20_000
_REACH_SHARE = 0.7
_WIDE = 16
"""`_reachability` bounds: states found, share of the time left, and the number of
values above which a variable is first abstracted."""


class _Unknown(Exception):
    """Z3 gave up or the time ran out: the verdict is UNKNOWN, with this reason."""


class _Clock:
    """The run's deadline, and how many states the reachability search may find: the
    caller's `max_states` when it gives one (a state bound it set for the run), else
    `_REACH_STATES`; without a deadline that bound is all that ends the search before
    the depth-first methods get their turn."""

    def __init__(self, limits: Limits):
        self.start = time.perf_counter()
        self.deadline = None if limits.timeout_s is None else self.start + limits.timeout_s
        self.reach_states = min(_REACH_STATES, limits.max_states or _REACH_STATES)

    def sliced(self, share: float) -> "_Clock":
        """This clock with its deadline at `share` of the time left (none without one)."""
        left = self.left()
        out = copy.copy(self)
        out.deadline = None if left is None else time.perf_counter() + share * left
        return out

    def left(self) -> float | None:
        if self.deadline is None:
            return None
        left = self.deadline - time.perf_counter()
        if left <= 0:
            raise _Unknown("timeout reached")
        return left


def check(query: Query, limits: Limits = Limits(), progress: Progress | None = None,
          session: Session | None = None) -> EngineResult:
    clock = _Clock(limits)
    sym = symbolic(query, ENCODING)
    result = EngineResult(Verdict.UNKNOWN, engine="smt", slice=SliceSummary.of(sym.cut))
    try:
        if isinstance(query, BuchiQuery):
            _liveness(query, sym, clock, result)
        else:
            _safety(query, sym, clock, result)
    except (_Unknown, RebuildTimeout) as stop:
        result.verdict = Verdict.UNKNOWN
        result.trace, result.trace_init, result.loop_start = [], None, None
        result.reason = f"{stop or 'timeout reached'}; {_covered(result)}"
    result.seconds = time.perf_counter() - clock.start
    return result


def _covered(result: EngineResult) -> str:
    depth = result.statistics.get("depth", 0)
    return f"no counterexample of up to {depth} ticks"


def _answer(answer, solver_reason) -> bool:
    """True for sat, False for unsat; `_Unknown` for unknown."""
    if answer == z3.unknown:
        raise _Unknown(f"Z3 answered unknown ({solver_reason()})")
    return answer == z3.sat


def _safety(query: Query, sym: Symbolic, clock: _Clock, result: EngineResult) -> None:
    if _first_tick(query, sym, clock, result) or _reachability(query, sym, clock, result):
        return
    _deepen(query, sym, SafetyBmc(sym), clock, result, "")


def _first_tick(query: Query, sym: Symbolic, clock: _Clock, result: EngineResult) -> bool:
    """`_deepen` to depth 1 within `_FIRST_TICK_SHARE` of the time left; False when that
    did not decide (Z3's unknown or the slice's end, in the search or in rebuilding a
    counterexample, included: the other methods go on)."""
    try:
        return _deepen(query, sym, SafetyBmc(sym), clock.sliced(_FIRST_TICK_SHARE), result,
                       "", until=1)
    except (_Unknown, RebuildTimeout):
        return False


def _reachability(query: Query, sym: Symbolic, clock: _Clock, result: EngineResult) -> bool:
    """Decide by enumerating the reachable states (`reach`), first with the integer
    variables of more than `_WIDE` values as intervals, then exactly, within `clock.reach_states` states and
    `_REACH_SHARE` of the time left; False when that did not decide."""
    left = clock.left()
    budget = None if left is None else time.perf_counter() + _REACH_SHARE * left

    def seconds_left():
        if budget is None:
            return None
        return max(min(budget - time.perf_counter(), clock.left()), 0.001)

    sorts = dict(sym.state)
    wide = frozenset(n for n in sym.key
                     if isinstance(sorts[n], IntSort) and _size(sorts[n]) > _WIDE)
    for boxed in ([wide] if wide else []) + [frozenset()]:
        outcome = Reachability(sym, boxed).run(clock.reach_states, seconds_left)
        if outcome.status == "proved":
            method = "reachable states" + (", counters as intervals" if boxed else "")
            _proved(result, method, {"reachable": outcome.states, "depth": outcome.depth},
                    Certificate.inductive(sym, outcome.invariant))
            return True
        if outcome.status == "violated":
            kept = sym.cut.system
            start = {v.name: outcome.run[0][1][v.name] for v in kept.state_vars}
            moves = [SliceMove({i.name: inputs[i.name] for i in kept.inputs},
                               {v.name: after[v.name] for v in kept.state_vars})
                     for inputs, after in outcome.run[1:]]
            _violated(query, sym, start, moves, None, result, clock, "reachable states")
            result.statistics.update(reachable=outcome.states, depth=outcome.depth)
            return True
        if outcome.status != "coarse":
            return False
    return False


def _size(sort: IntSort) -> int:
    return sort.high - sort.low + 1


def _liveness(query: BuchiQuery, sym: Symbolic, clock: _Clock, result: EngineResult) -> None:
    _deepen(query, liveness_to_safety(sym), LassoBmc(sym), clock, result,
            "liveness-to-safety ")


def _deepen(query: Query, safety: Symbolic, bmc, clock: _Clock, result: EngineResult,
            prefix: str, until: int | None = None) -> bool:
    """Depth by depth: a counterexample (`bmc`), the completeness threshold
    (`diameter`) and the k-induction step case of `safety`; from `_PDR_FROM` on, Spacer
    in rounds of growing time slices between depths. For a Büchi query `bmc` searches
    lassos and `safety` is its liveness-to-safety system, whose bad positions up to a
    depth are exactly the lassos closing by then. True once decided; False at depth
    `until` undecided."""
    diameter, step = Diameter(safety), KInduction(safety)
    pdr_slice = _PDR_SLICE_S
    while True:
        if _answer(bmc.extend(clock.left()), bmc.reason_unknown):
            start, moves = slice_run(bmc.frames, bmc.model, bmc.depth)
            _violated(query, bmc.sym, start, moves, getattr(bmc, "loop_start", None),
                      result, clock, "lasso bmc" if prefix else "bmc")
            result.statistics["depth"] = bmc.depth
            return True
        depth = result.statistics["depth"] = bmc.depth
        while diameter.length < depth:
            if not _answer(diameter.extend(clock.left()), diameter.solver.reason_unknown):
                _proved(result, prefix + "bmc to the diameter", {"diameter": depth},
                        Certificate.bounded(safety, "diameter", depth))
                return True
        while step.k < depth - 1:
            step.grow()
        if step.k < depth and depth in _INDUCTION_AT:
            if not _answer(step.step(clock.left()), step.solver.reason_unknown):
                _proved(result, prefix + "k-induction", {"k": depth},
                        Certificate.bounded(safety, "k-inductive", depth))
                return True
        if depth >= _PDR_FROM and depth % _PDR_EVERY == 0:
            left = clock.left()
            outcome = spacer(safety, pdr_slice if left is None else min(pdr_slice, left))
            pdr_slice *= 2
            if outcome.answer == z3.unsat:
                _proved(result, prefix + "pdr",
                        {"frames": outcome.proof.frames, "invariant size": outcome.proof.size},
                        Certificate.inductive(safety, outcome.proof.invariant))
                return True
        if until is not None and depth >= until:
            return False


def _proved(result: EngineResult, method: str, statistics: dict, certificate) -> None:
    result.verdict, result.method = Verdict.HOLDS, method
    result.statistics.update(statistics)
    result.certificate = certificate


def _violated(query: Query, sym: Symbolic, start: dict, moves: list[SliceMove],
              loop_start: int | None, result: EngineResult, clock: _Clock,
              method: str) -> None:
    left = clock.left()
    deadline = None if left is None else time.perf_counter() + left
    result.trace_init, result.trace, result.loop_start = rebuild(
        query.system, sym.cut.system, start, moves, loop_start, deadline)
    result.verdict, result.method = Verdict.VIOLATED, method
