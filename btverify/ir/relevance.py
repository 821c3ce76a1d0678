"""When an input can matter: the relevance condition of an input of a system.

`relevance(roots, x)` is a boolean expression over the variables the roots read such
that, at any valuation v of them where it is false, every root takes the same value
at v and at v with `x` changed to any other value. The explicit engine's enumeration
(`codegen.compile_system(relevance=...)`) uses it to enumerate a sensor sample only
where the tick reads it: `Samples` gives each always-active input of a system its
condition over every next-state function, guard and constraint conjunct except the
sample outputs that copy the input (and each conjunct's own, for the valuations it
rejects), and fills in what an item where the input was left out stands for.

The condition is the disjunction, over the occurrences of `x`, of the conditions under
which the path from a root to it is *open*, built top-down from the roots (open
always): the condition of an `ite` is open where the `ite` is, its first branch where
the condition also holds, its other where it does not; an argument of `and` is open
where no other argument is *stably false* (false whatever `x` is), of `or` where none
is stably true; the arguments of the other operators where the node is. Stability is
told by syntax, `_DEPTH` levels deep (a negation is no level): a node that does not
read `x` is stably false where it is false; a conjunction where one of its arguments
is, a disjunction where all are; an `ite` where both branches are, or, when its
condition does not read `x`, where the branch it selects is; a negation where its
argument is stably true; and dually; a node past the depth never. (Deeper stability
was measured and not kept: on the SHAPES look-for-user tree at 50 ms, 3 levels skip
no more valuations than 1, since what escapes the analysis there are paths whose
moves cancel out, `a or b` with a and b both moving. The same disjunction built
bottom-up, one condition per node shared by every root, was measured too: as many
valuations skipped, but each condition evaluated costs about twice as much, a node of
its own per node reading `x`.)

Why it is exact enough to be sound. Say a node *moves* at v when changing `x` alone
changes its value. A root that moves is open. A node that moves and is open has an
argument that moves and is open: an `ite` whose condition moves opens its condition;
one whose condition stays takes the branch its condition selects at v, which moves
and is open; an `and` that moves has no stably false argument (it would be false
throughout), so every argument is open, and one of them moves (else the node would
stay); `or` alike; the other operators open every argument. Following moving open
nodes down ends at `x`, open: so where the condition is false no root moves.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import product
from typing import Mapping, Sequence

from btverify.ir.codegen import _conjuncts, offsets, width
from btverify.ir.expr import BOOL, Expr, Op, postorder, sort_size
from btverify.ir.system import TransitionSystem


_DEPTH = 1
"""Levels of syntax the stability of an argument is told by."""


def relevance(roots: Sequence[Expr], x: Expr, stability: "_Stability | None" = None
              ) -> Expr:
    """The condition (see the module docstring) under which some of `roots` depends on
    the variable `x`: false where every root has the same value whatever `x` is.
    `stability` (a `_Stability` of `x`) shares what it knows between calls for one x."""
    m = x.manager
    reading = x.support
    stability = stability or _Stability(reading, _DEPTH)
    roots = [r for r in roots if r.support & reading]
    opened: dict[int, Expr] = {r.uid: m.TRUE for r in roots}
    for node in reversed(postorder(roots)):
        condition = opened.get(node.uid)
        if condition is None or node.op is Op.VAR or not node.support & reading:
            continue
        for k, arg in enumerate(node.args):
            if arg.support & reading:
                path = m.and_(condition, stability.opens(node, k))
                earlier = opened.get(arg.uid)
                opened[arg.uid] = path if earlier is None else m.or_(earlier, path)
    return opened.get(x.uid, m.FALSE)


@dataclass(frozen=True)
class Relevance:
    """Where an input of a system matters: `condition` for a valuation of the tick
    (over every root of the system but the input's copies), `rejecting[uid]` for the
    constraint conjunct of that uid (reading the input) failing."""

    condition: Expr
    rejecting: Mapping[int, Expr]


class Samples:
    """The always-active inputs of a system (guard true: sensor samples) whose values
    the enumeration may leave out where they do not matter, with their conditions
    (`relevance`, for `codegen.compile_system(relevance=...)`), and the filling in of
    what such an item stands for (`filled`). The *copies* of an input are the state
    variables of its sort whose next value is the input itself (the sample outputs);
    its condition covers every other next-state function, every guard and every
    constraint conjunct, so an item where it is inactive stands for one item per value
    of it, the same but for the copies and its code."""

    def __init__(self, system: TransitionSystem):
        m = system.manager
        placed = {v.name: (at, width(v.sort)) for v, at in
                  zip(system.state_vars, offsets([v.sort for v in system.state_vars]))}
        conjuncts = _conjuncts(system.input_constraint)
        self.relevance: dict[int, Relevance] = {}
        self.copies: dict[int, tuple[tuple[int, int], ...]] = {}
        self.sizes: dict[int, int] = {}
        self._fillings: dict[tuple, list] = {}
        if _work(system, conjuncts) > _MOST_WORK:
            return
        for k, i in enumerate(system.inputs):
            if not i.guard.is_true:
                continue
            x = m.var(i.name, i.sort)
            copies = [v.name for v in system.state_vars
                      if system.next[v.name] is x and v.sort == i.sort]
            roots = [system.next[v.name] for v in system.state_vars if v.name not in copies]
            roots += [j.guard for j in system.inputs] + conjuncts
            stability = _Stability(x.support, _DEPTH)
            condition = relevance(roots, x, stability)
            if not condition.is_true:
                self.relevance[k] = Relevance(condition, {
                    c.uid: relevance([c], x, stability) for c in conjuncts
                    if c.support & x.support})
                self.copies[k] = tuple(placed[name] for name in copies)
                self.sizes[k] = sort_size(i.sort)

    def filled(self, items: list[tuple]) -> list[tuple]:
        """The items of the enumeration with each one where such an input is inactive
        replaced by one per value of it (its code and its copies set to it)."""
        out = []
        fillings = self._fillings
        for item in items:
            active = item[3]
            filling = fillings.get(active)
            if filling is None:
                filling = fillings[active] = self._filling(active)
            if not filling:
                out.append(item)
                continue
            successor, bits, codes = item[0], item[1], item[2]
            for writes, chosen in filling:
                state = successor
                for at, end, raw in writes:
                    state = state[:at] + raw + state[end:]
                out.append((state, bits, tuple(c if new is None else new
                                               for c, new in zip(codes, chosen)), active))
        return out

    def _filling(self, active: tuple) -> list[tuple[tuple, tuple]]:
        """For an item with these inputs active: per valuation of the inputs it leaves
        out, the writes to its copies (offset, end, bytes) and the new code of each
        input (None: kept)."""
        free = [k for k in self.relevance if not active[k]]
        if not free:
            return []
        out = []
        for values in product(*(range(self.sizes[k]) for k in free)):
            writes, chosen = [], [None] * len(active)
            for k, value in zip(free, values):
                chosen[k] = value
                writes += [(at, at + width, value.to_bytes(width, "little"))
                           for at, width in self.copies[k]]
            out.append((tuple(writes), tuple(chosen)))
        return out


_MOST_WORK = 1_000_000
"""Node visits the analysis of a system may take, about (nodes of the next-state
functions, guards and conjuncts) x (1 + conjuncts reading the input) summed over its
always-active inputs; beyond, no input gets a condition and all are enumerated. The
SHAPES look-for-user core at 50 ms: 58,708, analysed in about 0.2 s."""


def _work(system: TransitionSystem, conjuncts: list[Expr]) -> int:
    """The estimate `_MOST_WORK` bounds."""
    m = system.manager
    sampled = [m.var(i.name, i.sort).support for i in system.inputs if i.guard.is_true]
    if not sampled:
        return 0
    nodes = len(postorder(list(system.next.values()) + [i.guard for i in system.inputs]
                          + conjuncts))
    return sum(nodes * (1 + sum(1 for c in conjuncts if c.support & x)) for x in sampled)


class _Stability:
    """Where a boolean node keeps one value whatever the variables of `reading` are
    (`stably`, told by syntax `depth` levels deep, a negation being no level), and
    where the step from a node to an argument is open (`opens`, which rests on it);
    both remembered per node."""

    def __init__(self, reading: int, depth: int):
        self.reading = reading
        self.depth = depth
        self.known: dict[tuple[int, bool, int], Expr] = {}
        self.opened: dict[tuple[int, int], Expr] = {}

    def opens(self, node: Expr, k: int) -> Expr:
        """Where argument `k` of `node` is open, given that `node` is."""
        key = (node.uid, k)
        opened = self.opened.get(key)
        if opened is None:
            opened = self.opened[key] = self._opens(node, k)
        return opened

    def _opens(self, node: Expr, k: int) -> Expr:
        m = node.manager
        args = node.args
        if node.op is Op.ITE:
            return m.TRUE if k == 0 else args[0] if k == 1 else m.not_(args[0])
        if node.op is Op.AND or node.op is Op.OR:
            closing = node.op is Op.OR  # the value of an argument that decides the node
            return m.and_(*(m.not_(self.stably(a, closing, self.depth))
                            for j, a in enumerate(args) if j != k))
        return m.TRUE

    def stably(self, node: Expr, value: bool, depth: int) -> Expr:
        """A condition under which `node` is `value` whatever `reading` is (false
        where it cannot tell)."""
        m = node.manager
        if not node.support & self.reading:
            return node if value else m.not_(node)
        if depth == 0 or node.sort is not BOOL or node.op is Op.VAR:
            return m.FALSE
        key = (node.uid, value, depth)
        known = self.known.get(key)
        if known is None:
            known = self.known[key] = self._stably(node, value, depth)
        return known

    def _stably(self, node: Expr, value: bool, depth: int) -> Expr:
        m = node.manager
        args = node.args
        if node.op is Op.NOT:
            return self.stably(args[0], not value, depth)
        below = depth - 1
        if node.op is Op.AND or node.op is Op.OR:
            parts = [self.stably(a, value, below) for a in args]
            return m.or_(*parts) if (node.op is Op.AND) != value else m.and_(*parts)
        if node.op is Op.ITE:
            c, then, otherwise = args
            both = m.and_(self.stably(then, value, below), self.stably(otherwise, value, below))
            if c.support & self.reading:
                return both
            return m.or_(m.and_(c, self.stably(then, value, below)),
                         m.and_(m.not_(c), self.stably(otherwise, value, below)), both)
        return m.FALSE
