"""The property translations against a brute-force LTL evaluator on lasso words.

A lasso `prefix loop^ω` over atoms p, q, r. The reference evaluator computes every
subformula at every position directly from the definitions (fixpoints on the lasso for
U and R, direct look-back for past operators). Past operators make a position's value
depend on how many times the loop has run, so the word is first unrolled until past
values repeat (the evaluator itself checks that they did).
"""

from __future__ import annotations

import networkx as nx
from hypothesis import given, settings, strategies as st

from btverify.ir.expr import BOOL, ExprManager, evaluate
from btverify.properties import ast
from btverify.properties.buchi import automaton
from btverify.properties.parser import parse_formula
from btverify.properties.past import PastEncoder
from btverify.properties.safety import bad_formula
from btverify.script import ast as script

ATOMS = ("p", "q", "r")


# -- brute force --------------------------------------------------------------------------


class Lasso:
    """Positions 0..n-1; after n-1 comes `loop_start`."""

    def __init__(self, word: list[dict[str, bool]], loop_start: int):
        self.word = word
        self.loop_start = loop_start
        self.n = len(word)

    def succ(self, i: int) -> int:
        return i + 1 if i + 1 < self.n else self.loop_start

    def unrolled(self, times: int) -> "Lasso":
        loop = self.word[self.loop_start:]
        return Lasso(self.word + loop * times, self.loop_start + len(loop) * times)


def evaluate_on(formula: ast.Formula, lasso: Lasso) -> list[bool]:
    """The value of `formula` at every position of `lasso`."""
    n, succ = lasso.n, lasso.succ
    if isinstance(formula, ast.Const):
        return [formula.value] * n
    if isinstance(formula, ast.Atom):
        return [w[formula.expr.key] for w in lasso.word]
    if isinstance(formula, ast.Unary):
        a = evaluate_on(formula.operand, lasso)
        op, bound = formula.op, formula.bound
        if op == ast.NOT:
            return [not x for x in a]
        if op == ast.NEXT:
            return [a[succ(i)] for i in range(n)]
        if op in ast.BOUNDED and bound is not None:
            values = []
            for i in range(n):
                window, j = [], i
                for _ in range(bound + 1):
                    window.append(a[j])
                    j = succ(j)
                values.append(any(window) if op == ast.FINALLY else all(window))
            return values
        if op == ast.GLOBALLY:
            return _release([False] * n, a, lasso)
        if op == ast.FINALLY:
            return _until([True] * n, a, lasso)
        if op == ast.YESTERDAY:
            return [i > 0 and a[i - 1] for i in range(n)]
        if op == ast.ONCE:
            return [any(a[:i + 1]) for i in range(n)]
        if op == ast.HISTORICALLY:
            return [all(a[:i + 1]) for i in range(n)]
    a, b = evaluate_on(formula.left, lasso), evaluate_on(formula.right, lasso)
    op = formula.op
    if op == ast.AND:
        return [x and y for x, y in zip(a, b)]
    if op == ast.OR:
        return [x or y for x, y in zip(a, b)]
    if op == ast.IMPLIES:
        return [not x or y for x, y in zip(a, b)]
    if op == ast.IFF:
        return [x == y for x, y in zip(a, b)]
    if op == ast.UNTIL:
        return _until(a, b, lasso)
    if op == ast.RELEASE:
        return _release(a, b, lasso)
    if op == ast.WEAK_UNTIL:
        until, globally = _until(a, b, lasso), _release([False] * n, a, lasso)
        return [x or y for x, y in zip(until, globally)]
    assert op == ast.SINCE
    return [any(b[k] and all(a[k + 1:i + 1]) for k in range(i + 1)) for i in range(n)]


def _until(a, b, lasso):
    value = [False] * lasso.n
    for _ in range(lasso.n + 1):
        value = [b[i] or (a[i] and value[lasso.succ(i)]) for i in range(lasso.n)]
    return value


def _release(a, b, lasso):
    value = [True] * lasso.n
    for _ in range(lasso.n + 1):
        value = [b[i] and (a[i] or value[lasso.succ(i)]) for i in range(lasso.n)]
    return value


def stable_unrolling(formula: ast.Formula, lasso: Lasso) -> Lasso:
    """`lasso` unrolled until one more unrolling changes no value on the loop."""
    times = 0
    while True:
        current = lasso.unrolled(times)
        longer = lasso.unrolled(times + 1)
        loop = len(lasso.word) - lasso.loop_start
        values = evaluate_on(formula, current)
        more = evaluate_on(formula, longer)
        if values[current.loop_start:] == more[longer.loop_start:][:loop] and \
                all(evaluate_on(sub, current)[current.loop_start:]
                    == evaluate_on(sub, longer)[longer.loop_start:][:loop]
                    for sub in ast.walk(formula)):
            return current
        times += 1


# -- the translations on a lasso ------------------------------------------------------------


def make_encoder():
    manager = ExprManager()
    atom = lambda node: manager.var(node.expr.key, BOOL)  # noqa: E731
    return manager, PastEncoder(manager, atom)


def monitor_trace(encoder: PastEncoder, lasso: Lasso) -> list[dict]:
    """Valuations of atoms and monitors along the (unrolled) word."""
    monitors = encoder.monitors()
    before = {name: expr.value for name, expr in monitors.init.items()}
    trace = []
    for w in lasso.word:
        after = {**w, **before}
        new = {v.name: evaluate(monitors.next[v.name], after) for v in monitors.variables}
        trace.append({**w, **new})
        before = new
    return trace


def accepts(aut, trace: list[dict], lasso: Lasso) -> bool:
    """Whether the automaton has an accepting run on the lasso."""
    graph = nx.DiGraph()
    frontier = [(q, -1) for q in aut.initial]
    seen = set(frontier)
    by_source = {}
    for src, guard, dst in aut.edges:
        by_source.setdefault(src, []).append((guard, dst))
    while frontier:
        state, pos = frontier.pop()
        nxt = 0 if pos == -1 else lasso.succ(pos)
        for guard, dst in by_source.get(state, ()):
            if evaluate(guard, trace[nxt]):
                target = (dst, nxt)
                graph.add_edge((state, pos), target)
                if target not in seen:
                    seen.add(target)
                    frontier.append(target)
    for component in nx.strongly_connected_components(graph):
        sub = graph.subgraph(component)
        if sub.number_of_edges() == 0:
            continue
        states = {s for s, _ in component}
        if all(states & acc for acc in aut.accepting):
            return True
    return False


# -- strategies ----------------------------------------------------------------------------


def atoms():
    return st.sampled_from([ast.Atom(script.Name(a)) for a in ATOMS])


def formulas(past: bool):
    unary = [ast.NOT, ast.NEXT, ast.GLOBALLY, ast.FINALLY]
    binary = [ast.AND, ast.OR, ast.IMPLIES, ast.IFF, ast.UNTIL, ast.WEAK_UNTIL, ast.RELEASE]
    if past:
        unary += [ast.YESTERDAY, ast.ONCE, ast.HISTORICALLY]
        binary += [ast.SINCE]

    def extend(children):
        bounded = st.builds(lambda op, n, f: ast.Unary(op, f, n),
                            st.sampled_from(ast.BOUNDED), st.integers(0, 2), children)
        return st.one_of(
            st.builds(lambda op, f: ast.Unary(op, f), st.sampled_from(unary), children),
            bounded,
            st.builds(lambda op, a, b: ast.Binary(op, a, b), st.sampled_from(binary),
                      children, children))
    return st.recursive(atoms(), extend, max_leaves=6)


def future_over_past(formula: ast.Formula) -> bool:
    """No future operator below a past one (the translations' fragment)."""
    for node in ast.walk(formula):
        if ast.is_past_operator(node) and not ast.is_past(node):
            return False
    return True


lassos = st.integers(1, 4).flatmap(
    lambda n: st.tuples(
        st.lists(st.fixed_dictionaries({a: st.booleans() for a in ATOMS}),
                 min_size=n, max_size=n),
        st.integers(0, n - 1)).map(lambda t: Lasso(t[0], t[1])))


# -- properties -------------------------------------------------------------------------------


@settings(max_examples=300, deadline=None)
@given(formulas(past=False), lassos)
def test_future_automaton_matches_brute_force(formula, lasso):
    manager, encoder = make_encoder()
    aut = automaton(formula, manager, encoder.now)
    expected = evaluate_on(formula, lasso)[0]
    assert accepts(aut, monitor_trace(encoder, lasso), lasso) == expected


@settings(max_examples=200, deadline=None)
@given(formulas(past=True).filter(future_over_past), lassos)
def test_automaton_with_past_monitors_matches_brute_force(formula, lasso):
    manager, encoder = make_encoder()
    aut = automaton(formula, manager, encoder.now)
    unrolled = stable_unrolling(formula, lasso)
    expected = evaluate_on(formula, unrolled)[0]
    assert accepts(aut, monitor_trace(encoder, unrolled), unrolled) == expected


def safety_candidates():
    bounded_future = st.recursive(
        formulas(past=True).filter(ast.is_past),
        lambda children: st.one_of(
            st.builds(lambda f: ast.Unary(ast.NEXT, f), children),
            st.builds(lambda op, n, f: ast.Unary(op, f, n), st.sampled_from(ast.BOUNDED),
                      st.integers(0, 2), children),
            st.builds(lambda f: ast.Unary(ast.NOT, f), children),
            st.builds(lambda op, a, b: ast.Binary(op, a, b),
                      st.sampled_from([ast.AND, ast.OR, ast.IMPLIES]), children, children)),
        max_leaves=4)
    return st.one_of(bounded_future.map(lambda f: ast.Unary(ast.GLOBALLY, f)),
                     bounded_future)


@settings(max_examples=200, deadline=None)
@given(safety_candidates(), lassos)
def test_safety_bad_states_match_brute_force(formula, lasso):
    bad = bad_formula(formula)
    assert bad is not None and ast.is_past(bad)
    manager, encoder = make_encoder()
    bad_expr = encoder.now(bad)
    unrolled = stable_unrolling(bad, lasso)
    trace = monitor_trace(encoder, unrolled)
    found = any(evaluate(bad_expr, state) for state in trace)
    assert found == (not evaluate_on(formula, unrolled)[0])


def test_liveness_is_not_mistaken_for_safety():
    assert bad_formula(parse_formula("G (p -> F q)")) is None
    assert bad_formula(parse_formula("p U q")) is None
    assert bad_formula(parse_formula("G (p -> F[<=3] q) && G !r")) is not None


def test_acceptance_sets_come_from_untils():
    manager, encoder = make_encoder()
    assert automaton(parse_formula("G p"), manager, encoder.now).accepting == ()
    assert len(automaton(parse_formula("G F p && F q"), manager, encoder.now).accepting) == 2


def _word(*letters: str) -> list[dict[str, bool]]:
    return [{a: a in letter for a in ATOMS} for letter in letters]


CASES = [
    # formula, prefix+loop letters, loop start, holds
    ("G F p", ("", "p"), 0, True),
    ("G F p", ("p", ""), 1, False),
    ("F G p", ("", "p"), 1, True),
    ("F G p", ("p", ""), 0, False),
    ("G (p -> F q)", ("p", "", "q"), 0, True),
    ("G (p -> F q)", ("q", "p", ""), 1, False),
    ("p U q", ("p", "p", "q"), 2, True),
    ("p U q", ("p",), 0, False),
    ("p W q", ("p",), 0, True),
    ("G (q -> Y p)", ("p", "q", ""), 2, True),
    ("G (q -> Y p)", ("q",), 0, False),
    ("G (q -> (p S r))", ("r", "p", "pq", ""), 3, True),
    ("G (q -> (p S r))", ("r", "", "q", ""), 3, False),
    ("G F p && G F q", ("p", "q"), 0, True),
    ("G F p && G F q", ("p", "q", "p"), 2, False),
]


def test_known_formulas_on_known_lassos():
    for text, letters, loop_start, holds in CASES:
        formula = parse_formula(text)
        lasso = Lasso(_word(*letters), loop_start)
        assert evaluate_on(formula, stable_unrolling(formula, lasso))[0] == holds, text
        manager, encoder = make_encoder()
        aut = automaton(formula, manager, encoder.now)
        unrolled = stable_unrolling(formula, lasso)
        assert accepts(aut, monitor_trace(encoder, unrolled), unrolled) == holds, text


def test_bounded_obligations_are_decided_as_early_as_possible():
    """`G (p -> G[<=3] q)` fails as soon as q fails, not three ticks after p."""
    bad = bad_formula(parse_formula("G (p -> G[<=3] q)"))
    manager, encoder = make_encoder()
    bad_expr = encoder.now(bad)
    lasso = Lasso(_word("pq", "", "q", "q", "q"), 4)
    trace = monitor_trace(encoder, lasso)
    assert [evaluate(bad_expr, state) for state in trace].index(True) == 1
