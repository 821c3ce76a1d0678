"""Unbounded safety proofs by IC3/PDR: Z3's Spacer on the constrained Horn clauses of
a symbolic system.

    Reach(x')  <-  init(x) & T(x, i, x')              (position 1)
    Reach(x')  <-  Reach(x) & T(x, i, x')
    false      <-  Reach(x) & bad(x)

(with the bounds of every state and input variable in each body). Unsatisfiable: the
property holds, and Spacer's interpretation of `Reach` is an inductive invariant
(`Proof.invariant`, over the templates' `cur` terms); satisfiable: a bad position is
reachable (the engine then finds the shortest counterexample by bounded model checking);
unknown: Spacer gave up or ran out of time.
"""

from __future__ import annotations

from dataclasses import dataclass

import z3

from btverify.engines.smt.symbolic import Symbolic


@dataclass(frozen=True)
class Proof:
    invariant: z3.BoolRef
    frames: int
    size: int


@dataclass(frozen=True)
class Outcome:
    answer: z3.CheckSatResult
    proof: Proof | None = None
    reason: str = ""


def spacer(sym: Symbolic, timeout_s: float | None = None) -> Outcome:
    names = [n for n, _ in sym.state]
    domain = [sym.encoding.z3_sort(s) for _, s in sym.state]
    reach = z3.Function("Reach", *domain, z3.BoolSort())
    fp = z3.Fixedpoint()
    fp.set(engine="spacer")
    if timeout_s is not None:
        fp.set(timeout=max(1, int(timeout_s * 1000)))
    fp.register_relation(reach)
    cur = [sym.cur[n] for n in names]
    nxt = [sym.nxt[n] for n in names]
    fp.declare_var(*cur, *nxt, *sym.inp.values())
    step = [sym.trans, *sym.input_bounds(sym.inp), *sym.state_bounds(sym.nxt)]
    fp.rule(reach(*nxt), [sym.init, *sym.state_bounds(sym.cur), *step])
    fp.rule(reach(*nxt), [reach(*cur), *step])
    try:
        answer = fp.query(z3.And(reach(*cur), sym.bad))
    except z3.Z3Exception as error:  # Spacer reports its timeout as "canceled"
        return Outcome(z3.unknown, reason=str(error.value.decode(errors="replace")
                                              if isinstance(error.value, bytes) else error))
    if answer == z3.unsat:
        cover = fp.get_cover_delta(-1, reach)
        invariant = z3.substitute_vars(cover, *cur)
        return Outcome(answer, Proof(invariant, fp.get_num_levels(reach),
                                     len(_conjuncts(invariant))))
    return Outcome(answer, reason=fp.reason_unknown() if answer == z3.unknown else "")


def _conjuncts(formula: z3.BoolRef) -> list[z3.BoolRef]:
    return list(formula.children()) if z3.is_and(formula) else [formula]
