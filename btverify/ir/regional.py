"""The successor function of a large system that evaluates only the part of the tick a
state touches.

`compile_regional(system)` generates

    successors(state, limits, deadline=None, most=None)
        -> list[tuple[bytes, tuple[int, ...]]]

the distinct successors of `state`, each with the least input valuation that leads
there (lexicographically by code, in the system's order), the list ordered by those
valuations: exactly the enumeration's (`codegen.compile_system`) successors reduced to
the first valuation of each, as the explicit engine's core lists them. The system has no
labels. Past `most` evaluated paths it raises `TooManyPaths`, past `deadline`
`DeadlineReached`.

Why. The enumeration computes every next-state function for every input valuation: on
a tree of n nodes each successor costs the whole tick, though one tick of a
Sequence/Fallback tree touches the path to its running leaf and little else.

Statements. A next-state function is rewritten as statements on a copy of the state,
each reading only the state before the tick and the inputs: `ite(c, a, e)` is "write
e, then if c write a" (or "write a, then if not c write e": either is exact; the branch
that goes on towards the variable's own value is taken as the one written first),
`or(x1, .., rest)` of a boolean is "write rest, then if x_k write True", `and` alike with
False, and a chain that ends at the variable itself ends without a write (the copy
already holds it). Statements run in the order of the uids of the nodes they come from
(creation order: an argument before its user), so a variable's writes run innermost
first and the last one standing is the outermost case that holds, as in the function.
Statements of different variables need no order: they write different bytes.

Blocks. An *atom* is a boolean node that is not a conjunction (a comparison, a
variable, a disjunction, a negation). A condition implies atoms by its syntax alone
(`_Implied`): a conjunction those of its conjuncts, a disjunction itself and those
common to all its disjuncts, and so on; a write "if not c" acts only where what c false
implies holds, a conjunct of the input constraint rejects a path only where what its
failure implies holds. A statement is nested under `if A:` blocks, one per atom A its
action implies, the atoms most statements share outermost; at each level it joins the
last block of that atom unless an item after that block writes its variable (it would
then run before that earlier write), so consecutive or independent statements share
blocks, and a block whose atom is false, where every statement inside would do
nothing, is skipped whole: on a tree, the subtrees a state does not tick. A block
holding only one block is that block, a block holding one statement that statement (it
tests its own condition), and blocks nested deeper than `_DEEPEST` give up their
statements to the block above (each still tests its condition). Nothing relies on the
compiler's shape: any nesting is exact, the atoms only decide how much is skipped.

Inputs are read on demand (`codegen.compile_on_demand`): the function is evaluated once
per path of the inputs' decision tree, an input held at its code from its first read
when its guard holds, released when the paths below it are done; the least valuation of
a successor is the least of its paths' (an input no value on a path reads is at code 0).

Locals. A node used by several statements (or by several nodes) and larger than
`_COPY_UP_TO` operators is a *local*: a function `fN(X, K)` that computes it at its first
use on a path and remembers it in the path's dict `K` (`X` holds the state `S` and the
path's reader `R` of the inputs, which remembers each input read in `C`); a smaller one
is copied into each user. So
only what the path's statements and tests actually reach is evaluated, and each node at
most once per path. A local reading others calls them: a system whose locals nest
deeper than `_MOST_NESTED` calls gets no regional function (`compile_regional` returns
None), and Python's recursion limit is raised to what the system needs. State-only
values are not shared between paths (systems with few paths per state are the ones
this function is for).
"""

from __future__ import annotations

import operator
import sys
import time
from collections import Counter
from dataclasses import dataclass, field

from btverify.ir.codegen import (
    CompiledSystem, DeadlineReached, TooManyPaths, _BACKTRACK, _CHECK_EVERY, _Generator,
    _conjuncts, _reader, _runtime, width,
)
from btverify.ir.expr import BOOL, Expr, IntSort, Op, postorder, sort_size
from btverify.ir.system import TransitionSystem

_COPY_UP_TO = 3
"""Operators of a node used several times that is copied into each user rather than
called (a call costs about as much as evaluating this many operators)."""

_MOST_NESTED = 50_000
"""Most locals whose first evaluations may be under way at once: each is a Python
call. The interpreter's recursion limit is raised to that depth plus `_ENGINE_FRAMES`
when it is lower (never lowered); since Python 3.11 a call between Python functions
takes no C stack, so the limit is only a count."""

_ENGINE_FRAMES = 1000
"""Frames left for the caller of a successor function."""

_PIECE = 2000
"""Functions compiled at once (the compiler's syntax tree of a whole large system would
take gigabytes)."""

_DEEPEST = 48
"""Most nested `if` blocks (CPython's tokenizer allows 100 indentation levels)."""


def compile_regional(system: TransitionSystem) -> CompiledSystem | None:
    """The regional successor function of `system` (see the module docstring); None
    when its locals would call each other more than `_MOST_NESTED` deep."""
    generator = _Regional(system)
    if generator.nesting > _MOST_NESTED:
        return None
    needed = generator.nesting + _ENGINE_FRAMES
    if sys.getrecursionlimit() < needed:
        sys.setrecursionlimit(needed)
    namespace: dict = {"clock": time.perf_counter, "DeadlineReached": DeadlineReached,
                       "TooManyPaths": TooManyPaths, "reader": _lazy_reader(system),
                       "least_codes": operator.itemgetter(1)}
    pieces = []
    for piece in generator.pieces():  # one at a time: a compiler's tree is large
        exec(compile(piece, "<btverify regional successors>", "exec"), namespace)
        pieces.append(piece)
    source = "".join(pieces)
    limits = [sort_size(i.sort) - 1 for i in system.inputs]
    return CompiledSystem(system, namespace["successors"], limits, source)


# --------------------------------------------------------------------------- statements

@dataclass(frozen=True)
class _Write:
    """`new[var] := value`, when `condition` holds (is false, when `negated`); always,
    when `condition` is None."""

    var: int
    value: Expr
    condition: Expr | None
    negated: bool
    time: int


@dataclass(frozen=True)
class _Check:
    """A conjunct of the input constraint: the path is rejected where it is false."""

    conjunct: Expr
    time: int


@dataclass
class _Block:
    """`if atom:` around `items` (statements and blocks, in order)."""

    atom: Expr | None
    items: list = field(default_factory=list)


def _writes(k: int, var: Expr, nxt: Expr) -> list[_Write]:
    """The statements of state variable `k` (see the module docstring), outermost first."""
    bit = var.support
    out: list[_Write] = []
    e = nxt
    while e is not var:
        if e.op is Op.ITE:
            c, then, other = e.args
            if then.support & bit and not other.support & bit:
                out.append(_Write(k, other, c, True, e.uid))
                e = then
            else:
                out.append(_Write(k, then, c, False, e.uid))
                e = other
            continue
        if e.sort is BOOL and (e.op is Op.OR or e.op is Op.AND):
            rest = [a for a in e.args if a.support & bit]
            if len(rest) == 1:
                value = e.manager.const(e.op is Op.OR, BOOL)
                out += [_Write(k, value, a, e.op is Op.AND, e.uid)
                        for a in e.args if a is not rest[0]]
                e = rest[0]
                continue
        out.append(_Write(k, e, None, False, e.uid))
        break
    return out


# --------------------------------------------------------------------------- blocks

class _Implied:
    """The *atoms* each boolean node under some conditions implies by its syntax alone
    (`true[uid]`), and those its being false implies (`false[uid]`), as frozensets of
    uids: an atom is a node that is not a conjunction (a comparison, a variable, a
    disjunction, a negation); a conjunction implies the atoms of its conjuncts, a
    disjunction itself and the atoms common to all its disjuncts (a boolean `ite`:
    common to both branches), `not y` itself and what y false implies. y false implies:
    for `not z`, what z implies; for `or`, what any disjunct false implies; for `and`,
    what every conjunct false implies; for `ite`, what both branches false imply."""

    def __init__(self, conditions: list[Expr]):
        self.true: dict[int, frozenset[int]] = {}
        self.false: dict[int, frozenset[int]] = {}
        self.nodes: dict[int, Expr] = {}
        for node in postorder(conditions):
            if node.sort is BOOL and node.op is not Op.CONST:
                self._add(node)

    def _add(self, node: Expr) -> None:
        op, args = node.op, node.args
        true, false = self.true, self.false
        if op is Op.AND:
            implied = frozenset().union(*(true[a.uid] for a in args))
            falsity = frozenset.intersection(*(false[a.uid] for a in args))
        elif op is Op.OR:
            implied = frozenset.intersection(*(true[a.uid] for a in args)) | {node.uid}
            falsity = frozenset().union(*(false[a.uid] for a in args))
        elif op is Op.ITE:
            implied = (true[args[1].uid] & true[args[2].uid]) | {node.uid}
            falsity = false[args[1].uid] & false[args[2].uid]
        elif op is Op.NOT:
            implied = false[args[0].uid] | {node.uid}
            falsity = true[args[0].uid]
        else:
            implied, falsity = frozenset((node.uid,)), frozenset()
        true[node.uid] = implied
        false[node.uid] = falsity
        self.nodes[node.uid] = node

    def atoms(self, statement) -> frozenset[int]:
        """The atoms that hold whenever `statement` acts."""
        if isinstance(statement, _Check):
            atoms = self.false[statement.conjunct.uid]
        elif statement.condition is None or statement.condition.op is Op.CONST:
            atoms = frozenset()
        elif statement.negated:
            atoms = self.false[statement.condition.uid]
        else:
            atoms = self.true[statement.condition.uid]
        return atoms


def _blocks(statements: list, implied: _Implied) -> _Block:
    """The statements (in order) nested under the atoms their action implies, then
    simplified (see the module docstring): the writes of each variable keep their
    order, the rest may move."""
    atoms = [implied.atoms(s) for s in statements]
    counts = Counter(uid for held in atoms for uid in held)
    root = _Block(None)
    joinable: dict[int, dict[int, int]] = {id(root): {}}  # block -> atom uid -> index
    written: dict[int, dict[int, int]] = {id(root): {}}  # block -> var -> last index
    nestings: dict[frozenset[int], list[int]] = {}  # many statements share their atoms
    for statement, held in zip(statements, atoms):
        var = statement.var if isinstance(statement, _Write) else -1
        block = root
        nesting = nestings.get(held)
        if nesting is None:
            nesting = nestings[held] = sorted(held, key=lambda uid: (-counts[uid], uid))
        for uid in nesting:
            blocks, writes = joinable[id(block)], written[id(block)]
            at = blocks.get(uid, -1)
            if at < 0 or writes.get(var, -1) > at:
                at = len(block.items)
                inner = _Block(implied.nodes[uid])
                block.items.append(inner)
                joinable[id(inner)], written[id(inner)] = {}, {}
                blocks[uid] = at
            writes[var] = at
            block = block.items[at]
        written[id(block)][var] = len(block.items)
        block.items.append(statement)
    _simplify(root)
    return root


def _simplify(root: _Block) -> None:
    """Blocks of one block become that block, blocks of one statement that statement,
    blocks deeper than `_DEEPEST` their statements (iteratively: trees are deep)."""
    stack = [(root, 0)]
    while stack:
        block, depth = stack.pop()
        items = []
        for item in block.items:
            while isinstance(item, _Block) and len(item.items) == 1:
                item = item.items[0]
            if isinstance(item, _Block) and depth >= _DEEPEST:
                items += _statements(item)
                continue
            items.append(item)
            if isinstance(item, _Block):
                stack.append((item, depth + 1))
        block.items = items


def _statements(block: _Block) -> list:
    """The statements under `block`, in order."""
    out, stack = [], [iter(block.items)]
    while stack:
        item = next(stack[-1], None)
        if item is None:
            stack.pop()
        elif isinstance(item, _Block):
            stack.append(iter(item.items))
        else:
            out.append(item)
    return out


# --------------------------------------------------------------------------- code

class _Regional(_Generator):
    """The code of `compile_regional`: one function per local, evaluated at its first
    use on a path and remembered for the rest of it; statements in blocks."""

    def __init__(self, system: TransitionSystem):  # not the parent's: its roots differ
        self.system = system
        self.labels: list[Expr] = []
        self.lazy = False
        self.nexts = [system.next[v.name] for v in system.state_vars]
        self.constraint = _conjuncts(system.input_constraint)
        self.guards = [i.guard for i in system.inputs]
        m = system.manager
        self.states = {m.var(v.name, v.sort).uid: k for k, v in enumerate(system.state_vars)}
        self.inputs = {m.var(i.name, i.sort).uid: k for k, i in enumerate(system.inputs)}
        self.names: dict[int, str] = {}
        self.offsets_ = self.offsets()
        statements: list = [_Check(c, c.uid) for c in self.constraint]
        for k, v in enumerate(system.state_vars):
            statements += _writes(k, m.var(v.name, v.sort), self.nexts[k])
        statements.sort(key=_time)
        conditions = [s.condition for s in statements
                      if isinstance(s, _Write) and s.condition is not None]
        self.root = _blocks(statements, _Implied(conditions + self.constraint))
        roots = self._roots()
        self.order = postorder(roots)
        self.local = self._locals(roots)
        self.local.update(g.uid for g in self.guards
                          if g.op is not Op.CONST and g.op is not Op.VAR)
        self.defined: set[int] = set()
        self.reads: set[str] = set()
        """What the code emitted since the last function began reads: "S" the state,
        "R" an input."""
        self.nesting = self._nesting()

    def _roots(self) -> list[Expr]:
        """What the items evaluate (atoms, conditions, values, conjuncts) and the
        inputs' guards."""
        roots: list[Expr] = list(self.guards)
        stack = [self.root]
        while stack:
            block = stack.pop()
            for item in block.items:
                if isinstance(item, _Block):
                    roots.append(item.atom)
                    stack.append(item)
                else:
                    roots += _evaluated(item)
        return roots

    def _locals(self, roots: list[Expr]) -> set[int]:
        """Nodes used more than once (by nodes or items), but those cheaper to copy
        into each user than to call (`_COPIED_SIZE` operators at most)."""
        uses: dict[int, int] = {}
        for node in self.order:
            for a in node.args:
                uses[a.uid] = uses.get(a.uid, 0) + 1
        for r in roots:
            uses[r.uid] = uses.get(r.uid, 0) + 1
        size: dict[int, int] = {}
        local: set[int] = set()
        for node in self.order:
            if node.op is Op.CONST or node.op is Op.VAR:
                size[node.uid] = 0
                continue
            size[node.uid] = 1 + sum(size[a.uid] for a in node.args)
            if uses.get(node.uid, 0) > 1 and size[node.uid] > _COPY_UP_TO:
                local.add(node.uid)
                size[node.uid] = 0
        return local

    def _nesting(self) -> int:
        """The longest chain of locals whose evaluation calls the next one."""
        depth: dict[int, int] = {}
        for node in self.order:
            inner = max((depth[a.uid] for a in node.args), default=0)
            if node.op is Op.VAR:
                k = self.inputs.get(node.uid)
                if k is not None and not self.guards[k].is_false:
                    inner = depth.get(self.guards[k].uid, 0)
            depth[node.uid] = inner + (node.uid in self.local)
        return max(depth.values(), default=0)

    # ---- references
    def is_leaf(self, node: Expr) -> bool:
        return (node.op is Op.CONST or node.op is Op.VAR or node.uid in self.local
                or node.uid in self.defined)

    def ref(self, node: Expr) -> str:
        if node.op is Op.CONST:
            return super().ref(node)
        if node.op is Op.VAR:
            k = self.states.get(node.uid)
            return self._state(k) if k is not None else self._input(self.inputs[node.uid])
        if node.uid in self.defined:
            return self.names[node.uid]
        return f"f{node.uid}(X, K)"

    def _state(self, k: int) -> str:
        self.reads.add("S")
        sort, at = self.system.state_vars[k].sort, self.offsets_[k]
        w = width(sort)
        code = f"S[{at}]" if w == 1 else f"int.from_bytes(S[{at}:{at + w}], 'little')"
        if isinstance(sort, IntSort) and sort.low != 0:
            return f"({code} + {sort.low})"
        return f"({code} == 1)" if sort is BOOL else code

    def _input(self, k: int) -> str:
        guard = self.guards[k]
        sort = self.system.inputs[k].sort
        if guard.is_false:
            return repr(_runtime(sort, sort.values()[0]))
        self.reads.add("R")
        return f"R({k}, {self.ref(guard)})"

    def code(self, e: Expr, lines: list[str], pad: str) -> str:
        return self.ref(e) if self.is_leaf(e) else self.inline(e, lines, pad)

    # ---- the functions
    def pieces(self):
        """The source, in pieces of about `_PIECE` functions: the locals' functions,
        then `successors`."""
        lines: list[str] = []
        functions = 0
        for node in self.order:
            if node.uid in self.local:
                lines += self.function(node)
                functions += 1
                if functions % _PIECE == 0:
                    yield "\n".join(lines) + "\n"
                    lines = []
        lines += self.successors()
        yield "\n".join(lines) + "\n"

    def function(self, node: Expr) -> list[str]:
        """`fN(X, K)`: local N's value, remembered in `K` (the path's known values)
        for the rest of the path; `X` is (S, R): the state and the path's reader of
        the inputs, unpacked as far as the body reads them."""
        self.defined = set()
        self.reads = set()
        lines = [f"def f{node.uid}(X, K):",
                 f"    if {node.uid} in K: return K[{node.uid}]"]
        value = self.inline(node, lines, "    ")
        unpacked = {frozenset(): [], frozenset("S"): ["    S = X[0]"],
                    frozenset("R"): ["    R = X[1]"], frozenset("SR"): ["    S, R = X"]}
        lines[2:2] = unpacked[frozenset(self.reads)]
        lines += [f"    K[{node.uid}] = v = {value}", "    return v"]
        return lines

    def successors(self) -> list[str]:
        count = len(self.system.inputs)
        lines = ["def successors(S, limits, deadline=None, most=None):",
                 "    out = {}",
                 f"    ch = [0] * {count}",
                 f"    held = [False] * {count}",
                 "    trail = []",
                 "    count = 0",
                 "    while True:",
                 "        K = {}",
                 f"        C = [None] * {count}",
                 "        R = reader(ch, held, trail, C)",
                 "        X = (S, R)",
                 "        new = bytearray(S)",
                 "        while True:"]
        self.emit_block(self.root, " " * 12, lines)
        lines += ["            " + line for line in _FOUND.splitlines()]
        # `most` bounds the paths (this one is path count + 1), not the successors
        lines.append("        if most is not None and count + 1 >= most: raise TooManyPaths()")
        backtrack = _BACKTRACK.format(every=_CHECK_EVERY,
                                      done="return sorted(out.items(), key=least_codes)")
        lines += ["        " + line for line in backtrack.splitlines()]
        return lines

    def emit_block(self, root: _Block, pad: str, lines: list[str]) -> None:
        """The items of `root` and of the blocks within, iteratively."""
        stack = [(iter(root.items), pad)]
        while stack:
            items, pad = stack[-1]
            item = next(items, None)
            if item is None:
                stack.pop()
                continue
            self.defined = set()
            if isinstance(item, _Block):
                lines.append(f"{pad}if {self.code(item.atom, lines, pad)}:")
                stack.append((iter(item.items), pad + "    "))
            elif isinstance(item, _Check):
                lines.append(f"{pad}if not {self.code(item.conjunct, lines, pad)}: break")
            else:
                lines.append(pad + self.write(item, lines, pad))

    def write(self, w: _Write, lines: list[str], pad: str) -> str:
        """The line of one write."""
        v = self.system.state_vars[w.var]
        value = self.code(w.value, lines, pad)
        if isinstance(v.sort, IntSort) and v.sort.low != 0:
            value = f"({value}) - {v.sort.low}"
        at, size = self.offsets_[w.var], width(v.sort)
        target = (f"new[{at}] = {value}" if size == 1 else
                  f"new[{at}:{at + size}] = ({value}).to_bytes({size}, 'little')")
        if w.condition is None:
            return target
        test = self.code(w.condition, lines, pad)
        return f"if {'not ' if w.negated else ''}{test}: {target}"


def _lazy_reader(system: TransitionSystem):
    """`reader(ch, held, trail, chosen)`: the function `read(k, active)` of one path:
    input k's value, read at the first call (`active`: its guard) and remembered in
    `chosen[k]` for the rest of the path."""
    first = _reader(system)

    def reader(ch: list, held: list, trail: list, chosen: list):
        read = first(ch, held, trail)

        def remembered(k: int, active: bool):
            value = chosen[k]
            if value is None:
                chosen[k] = value = read(k, active)
            return value
        return remembered
    return reader


def _time(statement) -> int:
    return statement.time


def _evaluated(item) -> list[Expr]:
    """The expressions a statement evaluates."""
    if isinstance(item, _Check):
        return [item.conjunct]
    return [item.value] if item.condition is None else [item.condition, item.value]


_FOUND = """\
key = bytes(new)
codes = tuple(ch)
known = out.get(key)
if known is None:
    out[key] = codes
elif codes < known:
    out[key] = codes
break"""
"""The successor of the path evaluated, with the least codes reaching it so far."""

