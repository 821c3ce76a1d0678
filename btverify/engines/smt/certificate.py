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
    system: str = "safety"
    """"safety", or "liveness-to-safety" for the reduction of a Büchi query."""

    @classmethod
    def inductive(cls, sym: Symbolic, invariant: z3.BoolRef) -> "Certificate":
        return cls._of(sym, "inductive", 1, invariant)

    @classmethod
    def bounded(cls, sym: Symbolic, kind: str, k: int) -> "Certificate":
        """A "k-inductive" or "diameter" certificate."""
        return cls._of(sym, kind, k, None)

    @classmethod
    def about(cls, sym: Symbolic, prefix: str = "") -> "Certificate":
        """The definitions of `sym` alone, their names prefixed (to compare a
        certificate's with: `same_system`)."""
        return cls._of(sym, "k-inductive", 1, None, prefix)

    @classmethod
    def _of(cls, sym: Symbolic, kind: str, k: int, invariant, prefix: str = ""
            ) -> "Certificate":
        names = [n for n, _ in sym.state]
        cur = [sym.cur[n] for n in names]
        nxt = [sym.nxt[n] for n in names]
        inp = list(sym.inp.values())
        defs = [
            _define(prefix + "init", cur, sym.init),
            _define(prefix + "bounds", cur, z3.And(*sym.state_bounds(sym.cur))),
            _define(prefix + "input-bounds", inp, z3.And(*sym.input_bounds(sym.inp))),
            _define(prefix + "trans", cur + inp + nxt, sym.trans),
            _define(prefix + "bad", cur, sym.bad),
        ]
        if invariant is not None:
            defs.append(_define("invariant", cur, invariant))
        key = tuple(names.index(n) for n in sym.key) if invariant is None else ()
        return cls(kind, k, "".join(defs), _params(cur), _params(inp), key, sym.reduction)

    def definitions(self) -> str:
        """The definitions other than the invariant: what the proof is about."""
        return self.text.split("(define-fun invariant ", 1)[0]


_CURRENT = "current-"


def same_system(certificate: Certificate, sym: Symbolic) -> None:
    """Raise `Rejected` unless the certificate's init, bounds, trans and bad are
    equivalent to those of `sym` (decided by a fresh solver, parameters matched by name,
    so the order of variables does not matter)."""
    current = Certificate.about(sym, _CURRENT)
    if sorted(certificate.state) != sorted(current.state) or \
            sorted(certificate.inputs) != sorted(current.inputs):
        raise Rejected("its variables are not those of the system btverify compiles")
    checker = _Checker(certificate)
    checker.text = certificate.definitions() + current.text
    state = checker._vars(certificate.state, "same x")
    inputs = checker._vars(certificate.inputs, "same i")
    after = checker._vars(certificate.state, "same y")
    by_name = {}
    for params, names in ((certificate.state, state), (certificate.inputs, inputs)):
        by_name.update((p[0], n) for p, n in zip(params, names))
    primed = dict(zip((p[0] for p in certificate.state), after))

    def args(params, table):
        return [table[p[0]] for p in params]

    mine = {"x": args(certificate.state, by_name), "i": args(certificate.inputs, by_name),
            "y": args(certificate.state, primed)}
    theirs = {"x": args(current.state, by_name), "i": args(current.inputs, by_name),
              "y": args(current.state, primed)}
    for name, groups in (("init", "x"), ("bounds", "x"), ("input-bounds", "i"),
                         ("trans", "xiy"), ("bad", "x")):
        a = checker._app(name, *(mine[g] for g in groups))
        b = checker._app(_CURRENT + name, *(theirs[g] for g in groups))
        checker._unsat(f"its {name} is not the compiled system's", [f"(not (= {a} {b}))"])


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


# --------------------------------------------------------------------------- files

FORMAT = "btverify-certificate-1"


def save(certificate: Certificate, directory: str, name: str, about: dict) -> str:
    """Write `name.smt2` (the definitions) and `name.json` (kind, k, parameters, key and
    `about`: which tree, spec and property) into `directory`, each through a temporary
    file renamed into place; returns the JSON file's path."""
    import json
    import os
    os.makedirs(directory, exist_ok=True)
    smt = os.path.join(directory, f"{name}.smt2")
    manifest = os.path.join(directory, f"{name}.json")
    for path, mark in ((smt, _SMT_MARK), (manifest, f'"format": "{FORMAT}"')):
        _refuse_foreign(path, mark)
    header = (f"{_SMT_MARK} ({certificate.kind}, k = {certificate.k}) of "
              f"{about.get('property', name)}: see {name}.json and `btverify certify`\n")
    _write(smt, header + certificate.text)
    _write(manifest, json.dumps({
        "format": FORMAT, "kind": certificate.kind, "k": certificate.k,
        "definitions": f"{name}.smt2", "state": [list(p) for p in certificate.state],
        "inputs": [list(p) for p in certificate.inputs], "key": list(certificate.key),
        "system": certificate.system,
        **about}, indent=2) + "\n")
    return manifest


_SMT_MARK = "; btverify certificate"


def _refuse_foreign(path: str, mark: str) -> None:
    """An `InputError` when `path` exists and is not a certificate file (`mark` is in
    the first 4 kB of every one): a user's file is never replaced."""
    import os
    from btverify.errors import InputError
    if not os.path.lexists(path):
        return
    try:
        with open(path, encoding="utf-8", errors="replace") as handle:
            start = handle.read(4096) if os.path.isfile(path) and not os.path.islink(path) \
                else ""
    except OSError:
        start = ""
    if mark not in start:
        raise InputError(f"{path} exists and is not a btverify certificate; not replacing it",
                         hint="give --certificate a directory of certificates, or a new one")


def _write(path: str, text: str) -> None:
    import os
    import tempfile
    folder = os.path.dirname(path) or "."
    handle, temporary = tempfile.mkstemp(dir=folder, prefix=".btverify-", suffix=".tmp")
    try:
        with os.fdopen(handle, "w", encoding="utf-8") as out:
            out.write(text)
        os.replace(temporary, path)
    except BaseException:
        os.unlink(temporary)
        raise


def load(manifest: dict, definitions: str) -> Certificate:
    """The certificate a manifest (parsed JSON) and its definitions' text describe;
    `Rejected` when the manifest is not one."""
    try:
        if manifest.get("format") != FORMAT:
            raise Rejected(f"not a {FORMAT} manifest")
        return Certificate(manifest["kind"], manifest["k"], definitions,
                           tuple(_pair(p) for p in manifest["state"]),
                           tuple(_pair(p) for p in manifest["inputs"]),
                           tuple(manifest.get("key", ())), str(manifest.get("system")))
    except (KeyError, TypeError, AttributeError):
        raise Rejected("the manifest lacks kind, k, state or inputs") from None


def _pair(item) -> tuple[str, str]:
    if not (isinstance(item, list) and len(item) == 2 and all(isinstance(x, str) for x in item)):
        raise Rejected(f"a parameter is not a [name, sort] pair: {item!r}")
    return item[0], item[1]
