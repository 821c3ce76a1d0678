"""Which properties are safety properties, and their bad states as past formulas.

A property is checked as a safety property (a reachability query with a shortest
counterexample) when it is a conjunction of terms of two shapes:

* `G φ` with φ *bounded-future*: built from past formulas with `!`, `&&`, `||`, `->`,
  `<->`, `X`, `F[<=n]` and `G[<=n]`;
* φ bounded-future, alone (a statement about the first position).

A bounded-future φ of future depth d (how far ahead it looks) is decided d positions
later, so it is rewritten into a past formula read d positions late, `shift(φ, d)`:
`(shift(φ, d))_j = φ_{j-d}` for j >= d. Then `G φ` is violated exactly when, at some
position j, `Y^d true && !shift(φ, d)` holds (`Y^d true`: at least d ticks have passed),
and φ alone when that happens at j = d. φ is first split into the conjunction of its
`obligations`, each with its own depth, so that a violation is reported at the first
position where it is certain. `bad_formula` returns that past formula;
`btverify.properties.past` turns it into monitors.
"""

from __future__ import annotations

from btverify.properties import ast


def is_bounded_future(formula: ast.Formula) -> bool:
    """Built from past formulas with boolean operators, X, F[<=n] and G[<=n]."""
    if ast.is_past(formula):
        return True
    if isinstance(formula, ast.Unary):
        if formula.op == ast.NOT or formula.op == ast.NEXT or (
                formula.op in ast.BOUNDED and formula.bound is not None):
            return is_bounded_future(formula.operand)
        return False
    if isinstance(formula, ast.Binary) and formula.op in (ast.AND, ast.OR, ast.IMPLIES,
                                                          ast.IFF):
        return is_bounded_future(formula.left) and is_bounded_future(formula.right)
    return False


def depth(formula: ast.Formula) -> int:
    """How many positions ahead a bounded-future formula looks."""
    if ast.is_past(formula):
        return 0
    if isinstance(formula, ast.Unary):
        inner = depth(formula.operand)
        if formula.op == ast.NEXT:
            return inner + 1
        return inner + (formula.bound or 0)
    return max(depth(formula.left), depth(formula.right))


def yesterday(formula: ast.Formula, times: int) -> ast.Formula:
    for _ in range(times):
        formula = ast.Unary(ast.YESTERDAY, formula)
    return formula


def shift(formula: ast.Formula, delay: int) -> ast.Formula:
    """A past formula whose value at j is `formula`'s at j - delay (delay >= depth)."""
    if ast.is_past(formula):
        return yesterday(formula, delay)
    if isinstance(formula, ast.Unary):
        if formula.op == ast.NOT:
            return ast.Unary(ast.NOT, shift(formula.operand, delay))
        if formula.op == ast.NEXT:
            return shift(formula.operand, delay - 1)
        terms = [shift(formula.operand, delay - k) for k in range(formula.bound + 1)]
        op = ast.OR if formula.op == ast.FINALLY else ast.AND
        return _join(op, terms)
    return ast.Binary(formula.op, shift(formula.left, delay), shift(formula.right, delay))


def _join(op: str, terms: list[ast.Formula]) -> ast.Formula:
    result = terms[0]
    for term in terms[1:]:
        result = ast.Binary(op, result, term)
    return result


def conjuncts(formula: ast.Formula) -> list[ast.Formula]:
    if isinstance(formula, ast.Binary) and formula.op == ast.AND:
        return conjuncts(formula.left) + conjuncts(formula.right)
    return [formula]


def obligations(formula: ast.Formula) -> list[ast.Formula]:
    """Bounded-future formulas whose conjunction is `formula`, split so that each looks
    no further ahead than it must: `p -> G[<=n] q` becomes `p -> q`, `p -> X q`, ...
    `p -> X^n q`, each decided as soon as its own last position is seen (which is what
    makes the counterexample of `G (p -> G[<=n] q)` stop at the first position where q
    fails, not n ticks after p)."""
    if ast.is_past(formula):
        return [formula]
    if isinstance(formula, ast.Binary) and formula.op == ast.AND:
        return obligations(formula.left) + obligations(formula.right)
    if isinstance(formula, ast.Binary) and formula.op == ast.IMPLIES:
        return [ast.Binary(ast.IMPLIES, formula.left, term)
                for term in obligations(formula.right)]
    if isinstance(formula, ast.Unary) and formula.op == ast.NEXT:
        return [ast.Unary(ast.NEXT, term) for term in obligations(formula.operand)]
    if isinstance(formula, ast.Unary) and formula.op == ast.GLOBALLY \
            and formula.bound is not None:
        terms = obligations(formula.operand)
        return [_next(term, k) for k in range(formula.bound + 1) for term in terms]
    return [formula]


def _next(formula: ast.Formula, times: int) -> ast.Formula:
    for _ in range(times):
        formula = ast.Unary(ast.NEXT, formula)
    return formula


def bad_formula(formula: ast.Formula) -> ast.Formula | None:
    """A past formula that holds at some position of a run iff the run violates
    `formula`, or None when `formula` is not of the safety shapes above."""
    bad_terms = []
    for term in conjuncts(formula):
        always = (isinstance(term, ast.Unary) and term.op == ast.GLOBALLY
                  and term.bound is None)
        body = term.operand if always else term
        if not is_bounded_future(body):
            return None
        for obligation in obligations(body):
            d = depth(obligation)
            when = yesterday(ast.TRUE, d)
            if not always:
                when = ast.Binary(ast.AND, when, ast.Unary(ast.NOT, yesterday(ast.TRUE, d + 1)))
            bad_terms.append(ast.Binary(ast.AND, when,
                                        ast.Unary(ast.NOT, shift(obligation, d))))
    return _join(ast.OR, bad_terms)
