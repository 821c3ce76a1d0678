"""LTL to generalized Büchi automata: the tableau of Gerth, Peled, Vardi and Wolper
("Simple on-the-fly automatic verification of linear temporal logic", PSTV 1995).

`automaton(formula, literal)` builds an `btverify.ir.query.Automaton` accepting exactly
the runs on which `formula` holds at position 0. The formula is first put in negation
normal form over `U`, `R`, `X`, `&&`, `||` and *literals*: maximal subformulas without
future operators (state predicates and past formulas), which `literal` turns into IR
expressions over one state (past formulas via monitors, `btverify.properties.past`).
Bounded operators unfold into `X` chains (`F[<=n] p = p || X F[<=n-1] p`).

Tableau nodes become automaton states. The automaton starts in `INITIAL` before the
first tick; entering a node reads the new state, so every edge into a node is guarded by
the conjunction of the node's literals. A node whose literals contradict each other (the
IR simplifies their conjunction to false) is dropped. Each `a U b` in the closure gives
an acceptance set: the nodes that do not promise `a U b` or already have `b`. The
result is then `reduce`d: useless states pruned, equivalent states merged.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from btverify.ir.query import Automaton
from btverify.ir.expr import Expr, ExprManager
from btverify.properties import ast

INITIAL = "init"


# -- negation normal form ----------------------------------------------------------------


@dataclass(frozen=True)
class Literal:
    """A maximal subformula without future operators, possibly negated."""

    formula: ast.Formula
    positive: bool = True


@dataclass(frozen=True)
class Op:
    """An NNF operator node: `&&`, `||`, `X`, `U`, `R` (`args` one or two)."""

    op: str
    args: tuple


NnfFormula = Literal | Op
TRUE = Literal(ast.TRUE)
FALSE = Literal(ast.FALSE)


def nnf(formula: ast.Formula, positive: bool = True) -> NnfFormula:
    """`formula` (negated when not `positive`) in negation normal form."""
    if ast.is_past(formula):
        if isinstance(formula, ast.Const):
            return TRUE if formula.value == positive else FALSE
        return Literal(formula, positive)
    if isinstance(formula, ast.Unary):
        operand = formula.operand
        if formula.op == ast.NOT:
            return nnf(operand, not positive)
        if formula.op == ast.NEXT:
            return Op(ast.NEXT, (nnf(operand, positive),))
        if formula.bound is not None:
            return nnf(_unfold(formula), positive)
        if formula.op == ast.GLOBALLY:
            return (Op(ast.RELEASE, (FALSE, nnf(operand, True))) if positive
                    else Op(ast.UNTIL, (TRUE, nnf(operand, False))))
        if formula.op == ast.FINALLY:
            return (Op(ast.UNTIL, (TRUE, nnf(operand, True))) if positive
                    else Op(ast.RELEASE, (FALSE, nnf(operand, False))))
        raise ValueError(f"past operator over a future formula: {ast.to_text(formula)}")
    left, right, op = formula.left, formula.right, formula.op
    if op == ast.AND or op == ast.OR:
        join = op if positive else (ast.OR if op == ast.AND else ast.AND)
        return Op(join, (nnf(left, positive), nnf(right, positive)))
    if op == ast.IMPLIES:
        return nnf(ast.Binary(ast.OR, ast.Unary(ast.NOT, left), right), positive)
    if op == ast.IFF:
        both = ast.Binary(ast.AND, left, right)
        neither = ast.Binary(ast.AND, ast.Unary(ast.NOT, left), ast.Unary(ast.NOT, right))
        return nnf(ast.Binary(ast.OR, both, neither), positive)
    if op == ast.UNTIL:
        return (Op(ast.UNTIL, (nnf(left, True), nnf(right, True))) if positive
                else Op(ast.RELEASE, (nnf(left, False), nnf(right, False))))
    if op == ast.RELEASE:
        return (Op(ast.RELEASE, (nnf(left, True), nnf(right, True))) if positive
                else Op(ast.UNTIL, (nnf(left, False), nnf(right, False))))
    if op == ast.WEAK_UNTIL:  # a W b = b R (a || b)
        return nnf(ast.Binary(ast.RELEASE, right, ast.Binary(ast.OR, left, right)), positive)
    raise ValueError(f"past operator over a future formula: {ast.to_text(formula)}")


def _unfold(formula: ast.Unary) -> ast.Formula:
    """`F[<=n] p` as `p || X (p || X ...)`, `G[<=n] p` with `&&`."""
    join = ast.OR if formula.op == ast.FINALLY else ast.AND
    result = formula.operand
    for _ in range(formula.bound):
        result = ast.Binary(join, formula.operand, ast.Unary(ast.NEXT, result))
    return result


# -- the tableau --------------------------------------------------------------------------


@dataclass
class _Node:
    incoming: set
    new: list
    old: frozenset = frozenset()
    next: frozenset = frozenset()
    name: int = -1
    guard: Expr | None = field(default=None)


def automaton(formula: ast.Formula, manager: ExprManager,
              literal: Callable[[ast.Formula], Expr]) -> Automaton:
    """The generalized Büchi automaton of `formula`; `literal(f)` is the IR expression of
    a formula without future operators at the current position."""
    root = nnf(formula)
    guards: dict[Literal, Expr] = {}

    def guard_of(lit: Literal) -> Expr:
        if lit not in guards:
            value = literal(lit.formula)
            guards[lit] = value if lit.positive else manager.not_(value)
        return guards[lit]

    done: dict[tuple[frozenset, frozenset], _Node] = {}
    work = [_Node({INITIAL}, [root])]
    while work:
        node = work.pop()
        if not node.new:
            key = (node.old, node.next)
            twin = done.get(key)
            if twin is not None:
                twin.incoming |= node.incoming
                continue
            node.name = len(done)
            done[key] = node
            work.append(_Node({node.name}, list(node.next)))
            continue
        eta = node.new.pop()
        if eta in node.old:
            work.append(node)
            continue
        old = node.old | {eta}
        if isinstance(eta, Literal):
            literals = [guard_of(x) for x in old if isinstance(x, Literal)]
            if manager.and_(*literals).is_false:
                continue
            work.append(_Node(node.incoming, node.new, old, node.next))
        elif eta.op == ast.AND:
            work.append(_Node(node.incoming, node.new + list(eta.args), old, node.next))
        elif eta.op == ast.NEXT:
            work.append(_Node(node.incoming, node.new, old, node.next | {eta.args[0]}))
        else:
            a, b = eta.args
            if eta.op == ast.OR:
                first, second = [a], [b]
                first_next = frozenset()
            elif eta.op == ast.UNTIL:
                first, second = [a], [b]
                first_next = frozenset({eta})
            else:  # RELEASE
                first, second = [b], [a, b]
                first_next = frozenset({eta})
            work.append(_Node(set(node.incoming), node.new + first, old,
                              node.next | first_next))
            work.append(_Node(set(node.incoming), node.new + second, old, node.next))

    nodes = list(done.values())
    edges = []
    for node in nodes:
        node.guard = manager.and_(*(guard_of(x) for x in node.old if isinstance(x, Literal)))
        for source in sorted(node.incoming, key=str):
            edges.append((source, node.guard, node.name))
    untils = sorted({x for node in nodes for x in node.old
                     if isinstance(x, Op) and x.op == ast.UNTIL}, key=repr)
    accepting = tuple(
        frozenset(node.name for node in nodes if u not in node.old or u.args[1] in node.old)
        for u in untils)
    states = (INITIAL,) + tuple(node.name for node in nodes)
    return reduce(Automaton(states=states, initial=(INITIAL,), edges=tuple(edges),
                            accepting=accepting))


# -- reduction ------------------------------------------------------------------------------


def reduce(aut: Automaton) -> Automaton:
    """A smaller automaton with the same language.

    1. Prune the states from which no accepting cycle can be reached (no accepted run
       goes through them).
    2. Merge states that read the same guard, belong to the same acceptance sets and
       have successors in the same merged states (the coarsest such partition, by
       refinement). Every edge into a state carries that state's guard, so merged states
       have identical futures.
    """
    useful = _useful_states(aut)
    edges = [(src, guard, dst) for src, guard, dst in aut.edges
             if src in useful and dst in useful]
    states = [q for q in aut.states if q in useful or q in aut.initial]
    guard_of = {dst: guard for _, guard, dst in edges}
    successors = {q: set() for q in states}
    for src, _, dst in edges:
        successors[src].add(dst)
    label = {q: (q in aut.initial, guard_of[q].uid if q in guard_of else None,
                 tuple(q in acc for acc in aut.accepting)) for q in states}
    block = _refine(states, label, successors)
    merged_edges = sorted({(block[src], dst_block, guard)
                           for src, guard, dst in edges
                           for dst_block in (block[dst],)}, key=lambda e: (e[0], e[1]))
    return Automaton(
        states=tuple(sorted(set(block.values()))),
        initial=tuple(sorted({block[q] for q in aut.initial})),
        edges=tuple((src, guard, dst) for src, dst, guard in merged_edges),
        accepting=tuple(frozenset(block[q] for q in acc if q in block)
                        for acc in aut.accepting))


def _refine(states: list, label: dict, successors: dict) -> dict:
    """The coarsest partition refining `label` in which merged states have successors
    in the same blocks; block numbers follow the order of `states`."""
    block = _number(states, lambda q: label[q])
    while True:
        refined = _number(states, lambda q: (block[q],
                                             frozenset(block[s] for s in successors[q])))
        if len(set(refined.values())) == len(set(block.values())):
            return refined
        block = refined


def _number(states: list, key) -> dict:
    ids: dict = {}
    return {q: ids.setdefault(key(q), len(ids)) for q in states}


def _useful_states(aut: Automaton) -> set:
    """States from which a run can reach a cycle meeting every acceptance set
    (networkx is imported here: only properties with a liveness part need it)."""
    import networkx as nx

    graph = nx.DiGraph()
    graph.add_nodes_from(aut.states)
    graph.add_edges_from((src, dst) for src, _, dst in aut.edges)
    good = set()
    for component in nx.strongly_connected_components(graph):
        cyclic = len(component) > 1 or any(graph.has_edge(q, q) for q in component)
        if cyclic and all(component & acc for acc in aut.accepting):
            good |= component
    useful = set(good)
    for q in good:
        useful |= nx.ancestors(graph, q)
    return useful
