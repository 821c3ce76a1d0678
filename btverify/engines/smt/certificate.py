"""Proof certificates in SMT-LIB 2, and their independent re-checking.

A certificate is the symbolic system a proof is about and what proves it, as SMT-LIB 2
definitions over the extended state (`engines.smt.symbolic`), each a function of the
state (`x`), the inputs of a tick (`i`) or both and the next state (`x'`):

    (define-fun init (x) Bool ...)          the state before the first tick
    (define-fun bounds (x) Bool ...)        the ranges of the state variables
    (define-fun input-bounds (i) Bool ...)  the ranges of the inputs
    (define-fun trans (x i x') Bool ...)    one tick
    (define-fun bad (x) Bool ...)           checked at every position after the first tick
    (define-fun invariant (x) Bool ...)     kind "inductive" only

Kind "inductive" (from PDR): `invariant` holds at position 1 (initiation: init(x) &
bounds(x) & trans(x,i,x') & input-bounds(i) & bounds(x') -> invariant(x')), is kept by
every tick (consecution) and excludes `bad` (safety). Kind "k-inductive" (from
k-induction, with `k`): no bad position among 1..k (base) and no path of k+1 distinct
states whose first k are good ends in a bad one (step). `check_text` re-checks either
with a fresh Z3 context; the checks are built from the definitions alone, so nothing the
engine concluded is trusted.
"""

from __future__ import annotations

from dataclasses import dataclass

import z3

from btverify.engines.smt.symbolic import Symbolic

KINDS = ("inductive", "k-inductive")


@dataclass(frozen=True)
class Certificate:
    """`text`: the SMT-LIB definitions; `kind` and `k` as in the module docstring;
    `state`, `inputs`: the parameters (SMT-LIB name, SMT-LIB sort) of x and i."""

    kind: str
    k: int
    text: str
    state: tuple[tuple[str, str], ...]
    inputs: tuple[tuple[str, str], ...]

    @classmethod
    def inductive(cls, sym: Symbolic, invariant: z3.BoolRef) -> "Certificate":
        return cls._of(sym, "inductive", 1, invariant)

    @classmethod
    def k_inductive(cls, sym: Symbolic, k: int) -> "Certificate":
        return cls._of(sym, "k-inductive", k, None)

    @classmethod
    def _of(cls, sym: Symbolic, kind: str, k: int, invariant) -> "Certificate":
        names = [n for n, _ in sym.state]
        cur = [sym.cur[n] for n in names]
        nxt = [sym.nxt[n] for n in names]
        inp = list(sym.inp.values())
        defs = [
            _define("init", cur, sym.init),
            _define("bounds", cur, z3.And(*sym.state_bounds(sym.cur))),
            _define("input-bounds", inp, z3.And(*sym.input_bounds(sym.inp))),
            _define("trans", cur + inp + nxt, sym.trans),
            _define("bad", cur, sym.bad),
        ]
        if invariant is not None:
            defs.append(_define("invariant", cur, invariant))
        return cls(kind, k, "".join(defs), _params(cur), _params(inp))

    def definitions(self) -> str:
        """The definitions other than the invariant: what the proof is about."""
        return self.text.split("(define-fun invariant ", 1)[0]


def _params(terms) -> tuple[tuple[str, str], ...]:
    return tuple((t.sexpr(), t.sort().sexpr()) for t in terms)


def _define(name: str, params, body: z3.ExprRef) -> str:
    signature = " ".join(f"({t.sexpr()} {t.sort().sexpr()})" for t in params)
    return f"(define-fun {name} ({signature}) Bool\n  {body.sexpr()})\n"


# --------------------------------------------------------------------------- checking

class Rejected(Exception):
    """A certificate that does not prove what it claims; the message says which check
    failed."""


def check_text(kind: str, k: int, text: str, state, inputs) -> None:
    """Re-check a certificate (see the module docstring) with a fresh solver; raise
    `Rejected` when a check fails or the text is not well-formed SMT-LIB."""
    if kind not in KINDS or not isinstance(k, int) or k < 1:
        raise Rejected(f"unknown certificate kind {kind!r} or bad k {k!r}")
    checker = _Checker(text, state, inputs)
    if kind == "inductive":
        checker.inductive()
    else:
        checker.k_inductive(k)


class _Checker:
    def __init__(self, text: str, state, inputs):
        self.text = text
        self.state = [tuple(p) for p in state]
        self.inputs = [tuple(p) for p in inputs]
        self.declared: list[str] = []

    def _vars(self, params, tag: str) -> list[str]:
        names = []
        for k, (_name, sort) in enumerate(params):
            name = f"|cert {tag} {k}|"
            self.declared.append(f"(declare-const {name} {sort})")
            names.append(name)
        return names

    def _app(self, function: str, *groups: list[str]) -> str:
        args = " ".join(a for g in groups for a in g)
        return f"({function} {args})" if args else f"({function})"

    def _unsat(self, what: str, assertions: list[str]) -> None:
        ctx = z3.Context()
        script = self.text + "\n".join(self.declared) + "\n" + "\n".join(
            f"(assert {a})" for a in assertions)
        try:
            formulas = z3.parse_smt2_string(script, ctx=ctx)
        except z3.Z3Exception as error:
            raise Rejected(f"{what}: not well-formed SMT-LIB ({error})") from None
        solver = z3.Solver(ctx=ctx)
        solver.add(formulas)
        answer = solver.check()
        if answer != z3.unsat:
            raise Rejected(f"{what} does not hold (Z3: {answer})")

    def _path(self, length: int, tag: str) -> tuple[list[list[str]], list[str]]:
        """`length` + 1 states and the ticks between them, within bounds."""
        self.declared = []
        states = [self._vars(self.state, f"{tag} x{j}") for j in range(length + 1)]
        facts = [self._app("bounds", s) for s in states]
        for j in range(length):
            i = self._vars(self.inputs, f"{tag} i{j}")
            facts += [self._app("input-bounds", i),
                      self._app("trans", states[j], i, states[j + 1])]
        return states, facts

    def inductive(self) -> None:
        states, facts = self._path(1, "init")
        self._unsat("initiation", [self._app("init", states[0])] + facts +
                    [f"(not {self._app('invariant', states[1])})"])
        states, facts = self._path(1, "step")
        self._unsat("consecution", [self._app("invariant", states[0])] + facts +
                    [f"(not {self._app('invariant', states[1])})"])
        self.declared = []
        x = self._vars(self.state, "safe")
        self._unsat("safety", [self._app("invariant", x), self._app("bounds", x),
                               self._app("bad", x)])

    def k_inductive(self, k: int) -> None:
        states, facts = self._path(k, "base")
        bad_somewhere = "(or " + " ".join(self._app("bad", s) for s in states[1:]) + ")"
        self._unsat(f"base case up to {k}", [self._app("init", states[0])] + facts +
                    [bad_somewhere])
        states, facts = self._path(k, "step")
        good = [f"(not {self._app('bad', s)})" for s in states[:-1]]
        distinct = [f"(not (and {' '.join(f'(= {a} {b})' for a, b in zip(s, t))}))"
                    if s else "false"
                    for j, s in enumerate(states) for t in states[j + 1:]]
        self._unsat(f"step case at {k}", facts + good + distinct +
                    [self._app("bad", states[-1])])
