"""Liveness to safety (Biere, Artho, Schuppan, "Liveness checking as safety checking",
FMICS 2002): a Büchi query's symbolic system as a safety system whose bad positions are
exactly the closings of accepted lassos.

The state is extended with a copy of the original state's key (`Symbolic.key`), `saved` (a copy was taken),
and one `seen` flag per mark plus one for "a tick has passed since the copy". Each tick
may take the copy (input `save`, at most once): the new state is copied and every flag
cleared; afterwards each flag records its mark on every new state. Bad: saved, the state
equals its copy, and every flag is set, i.e. the run came back to the copied state
having visited every mark on the way: an accepted lasso. So the Büchi query has no
accepted run exactly when the safety system has no bad position, which k-induction or
PDR can prove.
"""

from __future__ import annotations

import z3

from btverify.engines.smt.symbolic import Symbolic
from btverify.ir.expr import BOOL

_SAVED = "l2s saved"
_SAVE = "l2s save"


def _copy(name: str) -> str:
    return f"l2s copy {name}"


def _seen(j: int) -> str:
    return f"l2s seen {j}"


def liveness_to_safety(sym: Symbolic) -> Symbolic:
    enc = sym.encoding
    marks = list(sym.marks) + [z3.BoolVal(True)]
    sorts = dict(sym.state)
    extra = [(_copy(n), sorts[n]) for n in sym.key] + [(_SAVED, BOOL)] + \
        [(_seen(j), BOOL) for j in range(len(marks))]
    state = sym.state + extra
    cur = {**sym.cur, **{n: enc.declare(n, s) for n, s in extra}}
    nxt = {**sym.nxt, **{n: enc.declare(n + "'", s) for n, s in extra}}
    inp = {**sym.inp, _SAVE: z3.Bool(_SAVE)}
    saving = z3.And(z3.Not(cur[_SAVED]), inp[_SAVE])
    parts = [sym.trans, nxt[_SAVED] == z3.Or(cur[_SAVED], inp[_SAVE])]
    parts += [nxt[_copy(n)] == z3.If(saving, sym.nxt[n], cur[_copy(n)]) for n in sym.key]
    on_new = [z3.substitute(mark, *((sym.cur[n], sym.nxt[n]) for n, _ in sym.state))
              for mark in marks]
    parts += [nxt[_seen(j)] == z3.If(saving, False, z3.And(cur[_SAVED],
                                                          z3.Or(cur[_seen(j)], mark)))
              for j, mark in enumerate(on_new)]
    init = z3.And(sym.init, z3.Not(cur[_SAVED]),
                  *(z3.Not(cur[_seen(j)]) for j in range(len(marks))))
    bad = z3.And(cur[_SAVED], *(cur[n] == cur[_copy(n)] for n in sym.key),
                 *(cur[_seen(j)] for j in range(len(marks))))
    return Symbolic(sym.cut, enc, state, sym.inputs + [(_SAVE, BOOL)], cur, nxt, inp,
                    init, z3.And(*parts), bad=bad, key=sym.key + [n for n, _ in extra],
                    reduction="liveness-to-safety")
