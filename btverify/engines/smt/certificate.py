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
every tick (consecution) and excludes `bad` (safety). The other kinds name a `key`, the
state variables (by index) that determine the future, and first check that it does: a
state with the key of one that moves to x' can move to x' too (trans(x,i,x') and
key(x) = key(y) -> trans(y,i,x')), so a run repeating a key can be shortened. Kind
"k-inductive" (from k-induction, with `k`): no bad position among 1..k (base) and no
path of k+1 states of distinct keys whose first k are good ends in a bad one (step).
Kind "diameter" (bounded model checking to the completeness threshold, `k`): no bad
position among 1..k and no path from the initial state of k ticks with distinct keys. `check_text` re-checks either
with a fresh Z3 context; the checks are built from the definitions alone, so nothing the
engine concluded is trusted.
"""

from __future__ import annotations

from dataclasses import dataclass

import z3

from btverify.engines.smt.symbolic import Symbolic

KINDS = ("inductive", "k-inductive", "diameter")


@dataclass(frozen=True)
class Certificate:
    """`text`: the SMT-LIB definitions; `kind` and `k` as in the module docstring;
    `state`, `inputs`: the parameters (SMT-LIB name, SMT-LIB sort) of x and i; `key`
    the indices of the key's state parameters."""

    kind: str
    k: int
    text: str
    state: tuple[tuple[str, str], ...]
    inputs: tuple[tuple[str, str], ...]
    key: tuple[int, ...] = ()

    @classmethod
    def inductive(cls, sym: Symbolic, invariant: z3.BoolRef) -> "Certificate":
        return cls._of(sym, "inductive", 1, invariant)

    @classmethod
    def bounded(cls, sym: Symbolic, kind: str, k: int) -> "Certificate":
        """A "k-inductive" or "diameter" certificate."""
        return cls._of(sym, kind, k, None)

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
        key = tuple(names.index(n) for n in sym.key) if invariant is None else ()
        return cls(kind, k, "".join(defs), _params(cur), _params(inp), key)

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


def check(certificate: Certificate) -> None:
    """Re-check a certificate (see the module docstring) with fresh solvers; raise
    `Rejected` when a check fails or the text is not well-formed SMT-LIB."""
    kind, k = certificate.kind, certificate.k
    if kind not in KINDS or not isinstance(k, int) or isinstance(k, bool) or k < 1:
        raise Rejected(f"unknown certificate kind {kind!r} or bad k {k!r}")
    checker = _Checker(certificate)
    if kind == "inductive":
        checker.inductive()
        return
    checker.key_determines_future()
    if kind == "k-inductive":
        checker.k_inductive(k)
    else:
        checker.diameter(k)


class _Checker:
    def __init__(self, certificate: Certificate):
        self.text = certificate.text
        self.state = [tuple(p) for p in certificate.state]
        self.inputs = [tuple(p) for p in certificate.inputs]
        self.key = list(certificate.key)
        if any(not isinstance(j, int) or not 0 <= j < len(self.state) for j in self.key):
            raise Rejected("the key names a state variable the certificate does not have")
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

    def _same_key(self, s: list[str], t: list[str]) -> str:
        return "(and " + " ".join(f"(= {s[j]} {t[j]})" for j in self.key) + " true)"

    def _distinct(self, states: list[list[str]]) -> list[str]:
        return [f"(not {self._same_key(s, t)})"
                for j, s in enumerate(states) for t in states[j + 1:]]

    def key_determines_future(self) -> None:
        states, facts = self._path(1, "key")
        other = self._vars(self.state, "key y")
        inputs = [n for n in (f"|cert key i0 {j}|" for j in range(len(self.inputs)))]
        self._unsat("the key determines the future",
                    facts + [self._app("bounds", other), self._same_key(states[0], other),
                             f"(not {self._app('trans', other, inputs, states[1])})"])

    def _base(self, k: int) -> None:
        states, facts = self._path(k, "base")
        bad_somewhere = "(or " + " ".join(self._app("bad", s) for s in states[1:]) + ")"
        self._unsat(f"base case up to {k}", [self._app("init", states[0])] + facts +
                    [bad_somewhere])

    def k_inductive(self, k: int) -> None:
        self._base(k)
        states, facts = self._path(k, "step")
        good = [f"(not {self._app('bad', s)})" for s in states[:-1]]
        self._unsat(f"step case at {k}", facts + good + self._distinct(states) +
                    [self._app("bad", states[-1])])

    def diameter(self, k: int) -> None:
        self._base(k)
        states, facts = self._path(k, "diameter")
        self._unsat(f"no simple path of {k} ticks", [self._app("init", states[0])] +
                    facts + self._distinct(states))
