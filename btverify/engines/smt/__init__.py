"""The SMT engine: Z3 on the symbolic system of a query (`engines.smt.symbolic`).

Safety: bounded model checking (`bmc`) and the k-induction step case (`induction`)
alternate for k = 1 .. `_INDUCTION_DEPTH`: a bad position at depth k is a shortest
counterexample, a step case that holds at k a proof. Then Spacer (`pdr`) looks for an
inductive invariant; when it finds the property violated, bounded model checking goes
on until it reaches the (shortest) counterexample.

Büchi: lasso-shaped bounded model checking (`bmc.LassoBmc`) up to `_LASSO_DEPTH`, then
the liveness-to-safety system (`l2s`) is proved by k-induction or Spacer; a violation
found there is again found as a shortest lasso by bounded model checking.

Every Z3 call gets the time left (`Limits.timeout_s`); a timeout or an `unknown` answer
is UNKNOWN, never HOLDS. `Limits.max_states` does not apply. Counterexamples are runs
of the slice, rebuilt on the full system by `engines.rebuild`.
"""

from __future__ import annotations

import time

import z3

from btverify.engines import (
    BuchiQuery, EngineResult, Limits, Progress, Query, Session, SliceSummary, Verdict,
)
from btverify.engines.rebuild import RebuildTimeout, rebuild
from btverify.engines.smt.bmc import LassoBmc, SafetyBmc
from btverify.engines.smt.certificate import Certificate
from btverify.engines.smt.induction import KInduction
from btverify.engines.smt.l2s import liveness_to_safety
from btverify.engines.smt.pdr import spacer
from btverify.engines.smt.symbolic import Symbolic, symbolic
from btverify.engines.smt.trace import slice_run

ENCODING = "bitvec"
"""The encoding of finite sorts (`engines.smt.encoding`); `benchmarks/` measures both."""

_INDUCTION_DEPTH = 8
_LASSO_DEPTH = 8


class _Unknown(Exception):
    """Z3 gave up or the time ran out: the verdict is UNKNOWN, with this reason."""


class _Clock:
    def __init__(self, limits: Limits):
        self.start = time.perf_counter()
        self.deadline = None if limits.timeout_s is None else self.start + limits.timeout_s

    def left(self) -> float | None:
        if self.deadline is None:
            return None
        left = self.deadline - time.perf_counter()
        if left <= 0:
            raise _Unknown(f"timeout reached")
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
    bmc = SafetyBmc(sym)
    step = KInduction(sym)
    for k in range(1, _INDUCTION_DEPTH + 1):
        if _answer(bmc.extend(clock.left()), bmc.reason_unknown):
            return _violated(query, bmc, None, result, clock, "bmc")
        result.statistics["depth"] = k
        if not _answer(step.step(clock.left()), step.solver.reason_unknown):
            result.verdict, result.method = Verdict.HOLDS, "k-induction"
            result.statistics["k"] = k
            result.certificate = Certificate.k_inductive(sym, k)
            return None
    _prove_or_search(query, sym, bmc, clock, result, "pdr")


def _prove_or_search(query, sym: Symbolic, bmc, clock: _Clock, result: EngineResult,
                     method: str, proved: Symbolic | None = None) -> None:
    """Spacer on `proved` (default `sym`); if it finds a violation, `bmc` goes deeper
    until it has the counterexample."""
    outcome = spacer(proved or sym, clock.left())
    if outcome.answer == z3.unknown:
        raise _Unknown(f"Spacer answered unknown ({outcome.reason})")
    if outcome.answer == z3.unsat:
        result.verdict, result.method = Verdict.HOLDS, method
        result.statistics.update({"frames": outcome.proof.frames,
                                  "invariant size": outcome.proof.size})
        result.certificate = Certificate.inductive(proved or sym, outcome.proof.invariant)
        return
    while not _answer(bmc.extend(clock.left()), bmc.reason_unknown):
        result.statistics["depth"] = bmc.depth
    _violated(query, bmc, getattr(bmc, "loop_start", None), result, clock, "bmc")


def _liveness(query: BuchiQuery, sym: Symbolic, clock: _Clock, result: EngineResult) -> None:
    lasso = LassoBmc(sym)
    for d in range(1, _LASSO_DEPTH + 1):
        if _answer(lasso.extend(clock.left()), lasso.reason_unknown):
            return _violated(query, lasso, lasso.loop_start, result, clock, "lasso bmc")
        result.statistics["depth"] = d
    safety = liveness_to_safety(sym)
    step = KInduction(safety)
    for k in range(1, _INDUCTION_DEPTH + 1):
        if not _answer(step.step(clock.left()), step.solver.reason_unknown):
            result.verdict, result.method = Verdict.HOLDS, "liveness-to-safety k-induction"
            result.statistics["k"] = k
            result.certificate = Certificate.k_inductive(safety, k)
            return None
    _prove_or_search(query, sym, lasso, clock, result, "liveness-to-safety pdr", safety)


def _violated(query: Query, bmc, loop_start: int | None, result: EngineResult,
              clock: _Clock, method: str) -> None:
    start, moves = slice_run(bmc.frames, bmc.model, bmc.depth)
    left = clock.left()
    deadline = None if left is None else time.perf_counter() + left
    result.trace_init, result.trace, result.loop_start = rebuild(
        query.system, bmc.sym.cut.system, start, moves, loop_start, deadline)
    result.verdict, result.method = Verdict.VIOLATED, method
    result.statistics["depth"] = bmc.depth
