"""Parse a property: LTL operators layered on the script language's expression parser.

Binding, loosest first (as in Spot and most LTL tools):

    <->   ->   ||   &&   U W R S   prefix (! X G F Y O H, G[<=n], F[<=n])   atom

`->` and the binary temporal operators associate to the right, `<->`, `||`, `&&` to the
left. An atom is `true`, `false`, a parenthesised formula, or a state expression read
by `btverify.script.parser.ExpressionParser` at comparison level (`x + 1 > 2`,
`status(n) == FAILURE`, `running(GoTo)`, `sensor.face`); `&&`, `||` and `!` inside a
parenthesised state expression are lifted into formula operators, so that the formula
tree alone carries the boolean structure. The operator letters (`X G F Y O H U W R S`)
are reserved: they cannot name blackboard entries in a property.

Errors are `ScriptSyntaxError`s (`InputError`s) at the file:line:col of the character at
fault, given the `Source` the formula was written in.
"""

from __future__ import annotations

from btverify.document import Location
from btverify.properties import ast
from btverify.script import ast as script
from btverify.script.errors import ScriptSyntaxError
from btverify.script.lexer import Dialect, TokenKind
from btverify.script.parser import MAX_NESTING, ExpressionParser, Precedence, TokenStream

EXTRA_OPERATORS = ("->", "<->", "[", "]")
_UNARY_LETTERS = frozenset(ast.UNARY_TEMPORAL)
_BINARY_LETTERS = frozenset(ast.BINARY_TEMPORAL)
RESERVED = _UNARY_LETTERS | _BINARY_LETTERS
MAX_DEPTH = MAX_NESTING
"""Deepest nesting of formula operators and parentheses accepted, state expressions
included (the parsers recurse per level, and share this budget)."""
MAX_BOUND = 60
"""Largest `n` of `G[<=n]`/`F[<=n]`: each unfolds into 2n+1 levels (see `MAX_HEIGHT`)."""
MAX_HEIGHT = 128
"""Deepest a formula may be once its bounded operators are unfolded (`G[<=n]`/`F[<=n]`
count as the 2n+1 levels of `p && X (p && X ...)`), chains of `&&`/`||` and the
operators of its state expressions included: the translations walk formulas
recursively."""
MAX_UNFOLDED_SIZE = 20_000
"""Most nodes a formula may have once its bounded operators are unfolded (nested bounds
multiply: `F[<=9] F[<=9] p` unfolds into 10 x 10 copies of p)."""


def parse_formula(text: str, location: Location | None = None) -> ast.Formula:
    """The formula `text` (written at `location`). Raises `ScriptSyntaxError`."""
    stream = TokenStream.of(text, Dialect.SPEC, extra_operators=EXTRA_OPERATORS,
                            location=location)
    parser = _FormulaParser(stream)
    if stream.at_end():
        raise stream.error("empty formula")
    formula = parser.equivalence()
    if not stream.at_end():
        raise stream.error(f"unexpected {stream.peek().describe()} after the formula")
    _check_translatable(formula, stream)
    return formula


def _check_translatable(formula: ast.Formula, stream: TokenStream) -> None:
    """Refuse a past operator over a future formula, and a formula past `MAX_HEIGHT` or
    `MAX_UNFOLDED_SIZE` once unfolded, at the innermost operator at fault."""
    height: dict[int, int] = {}
    size: dict[int, int] = {}
    future: dict[int, bool] = {}
    for node in _postorder(formula):
        below = ast.children(node)
        future[id(node)] = ast.is_future_operator(node) or any(
            future[id(child)] for child in below)
        if ast.is_past_operator(node) and any(future[id(child)] for child in below):
            raise ScriptSyntaxError(
                f"the past operator {node.op} cannot apply to a formula with future "
                "operators (X, G, F, U, W, R)", stream.text, node.offset, stream.location,
                hint="past operators (Y, O, H, S) look back from the current tick; "
                     "put the future operator outside")
        h = max((height[id(child)] for child in below), default=0) + 1
        n = sum(size[id(child)] for child in below) + 1
        if isinstance(node, ast.Atom):
            h = _expression_height(node.expr)
        elif isinstance(node, ast.Unary) and node.bound is not None:
            h += 2 * node.bound
            n = (node.bound + 1) * n + node.bound
        height[id(node)], size[id(node)] = h, n
        if h > MAX_HEIGHT or n > MAX_UNFOLDED_SIZE:
            what = (f"nests {h} levels deep, more than the {MAX_HEIGHT}" if h > MAX_HEIGHT
                    else f"has {n} nodes, more than the {MAX_UNFOLDED_SIZE}")
            raise ScriptSyntaxError(
                f"this formula {what} btverify translates (G[<=n] and F[<=n] count as "
                "the 2n+1 levels of the X chain they stand for)", stream.text, node.offset, stream.location,
                hint="use smaller bounds (G[<=n] and F[<=n] stand for n nested X), or "
                     "split the formula into several properties")


def _postorder(formula: ast.Formula) -> list[ast.Formula]:
    order, stack = [], [(formula, False)]
    while stack:
        node, expanded = stack.pop()
        if expanded:
            order.append(node)
        else:
            stack.append((node, True))
            stack.extend((child, False) for child in ast.children(node))
    return order


def _expression_height(expr: script.Expr) -> int:
    deepest, stack = 0, [(expr, 1)]
    while stack:
        node, depth = stack.pop()
        deepest = max(deepest, depth)
        stack.extend((child, depth + 1) for child in script.children(node))
    return deepest


class _FormulaParser:
    def __init__(self, stream: TokenStream):
        self.stream = stream
        self.expressions = ExpressionParser(stream, Dialect.SPEC)
        self.depth = 0

    def deeper(self, parse):
        if self.depth >= MAX_DEPTH:
            raise self.stream.error(f"formula nested more than {MAX_DEPTH} levels deep")
        self.depth += 1
        try:
            return parse()
        finally:
            self.depth -= 1

    def equivalence(self) -> ast.Formula:
        left = self.implication()
        while self.stream.at_operator("<->"):
            self.stream.next()
            left = ast.Binary(ast.IFF, left, self.implication(), left.offset)
        return left

    def implication(self) -> ast.Formula:
        left = self.disjunction()
        if not self.stream.at_operator("->"):
            return left
        self.stream.next()
        return ast.Binary(ast.IMPLIES, left, self.deeper(self.implication), left.offset)

    def disjunction(self) -> ast.Formula:
        left = self.conjunction()
        while self.stream.at_operator("||"):
            self.stream.next()
            left = ast.Binary(ast.OR, left, self.conjunction(), left.offset)
        return left

    def conjunction(self) -> ast.Formula:
        left = self.temporal_binary()
        while self.stream.at_operator("&&"):
            self.stream.next()
            left = ast.Binary(ast.AND, left, self.temporal_binary(), left.offset)
        return left

    def temporal_binary(self) -> ast.Formula:
        left = self.prefixed()
        token = self.stream.peek()
        if token.kind is TokenKind.NAME and token.text in _BINARY_LETTERS:
            self.stream.next()
            right = self.deeper(self.temporal_binary)
            return ast.Binary(token.text, left, right, left.offset)
        return left

    def prefixed(self) -> ast.Formula:
        stream = self.stream
        token = stream.peek()
        if token.is_operator("!"):
            stream.next()
            return ast.Unary(ast.NOT, self.deeper(self.prefixed), None, token.offset)
        if token.kind is TokenKind.NAME and token.text in _UNARY_LETTERS:
            stream.next()
            bound = self.bound(token) if stream.at_operator("[") else None
            return ast.Unary(token.text, self.deeper(self.prefixed), bound, token.offset)
        if token.kind is TokenKind.NAME and token.text in _BINARY_LETTERS:
            raise stream.error(f"`{token.text}` is a binary operator: it needs an operand "
                               "on its left")
        return self.atom()

    def bound(self, operator) -> int:
        stream = self.stream
        opening = stream.expect("[")
        if operator.text not in ast.BOUNDED:
            raise stream.error(f"only G and F take a bound, not {operator.text}", opening)
        stream.expect("<=")
        number = stream.peek()
        if number.kind is not TokenKind.INT or not 0 <= number.value <= MAX_BOUND:
            raise stream.error(f"expected a number of ticks (0..{MAX_BOUND}), found "
                               f"{number.describe()}")
        stream.next()
        stream.expect("]")
        return number.value

    def atom(self) -> ast.Formula:
        stream = self.stream
        token = stream.peek()
        if token.kind is TokenKind.BOOL and not _continues_expression(stream.peek(1)):
            stream.next()
            return ast.Const(token.value, token.offset)
        if token.is_operator("("):
            start = stream.position
            self.expressions.nesting = self.depth  # one budget for both parsers
            try:
                expr = self.expressions.parse_expression(Precedence.COMPARISON)
            except ScriptSyntaxError:
                stream.position = start
            else:
                if _ends_atom(stream.peek()) and _operator_in(expr) is None:
                    return self.lift(expr)
                stream.position = start
            stream.next()
            inner = self.deeper(self.equivalence)
            stream.expect(")")
            return inner
        self.expressions.nesting = self.depth
        expr = self.expressions.parse_expression(Precedence.COMPARISON)
        return self.lift(expr)

    def lift(self, expr: script.Expr) -> ast.Formula:
        """Boolean structure of a state expression as formula operators, the rest atoms."""
        if isinstance(expr, script.Binary) and expr.op in ("&&", "||"):
            op = ast.AND if expr.op == "&&" else ast.OR
            return ast.Binary(op, self.lift(expr.left), self.lift(expr.right), expr.offset)
        if isinstance(expr, script.Unary) and expr.op == "!":
            return ast.Unary(ast.NOT, self.lift(expr.operand), None, expr.offset)
        if isinstance(expr, script.Literal) and isinstance(expr.value, bool):
            return ast.Const(expr.value, expr.offset)
        operator = _operator_in(expr)
        if operator is not None:
            letter, offset = operator
            raise ScriptSyntaxError(f"`{letter}` is a temporal operator, which a state "
                                    "expression cannot contain", self.stream.text, offset,
                                    self.stream.location,
                                    hint="move the operator outside the comparison")
        return ast.Atom(expr, expr.offset)


def _continues_expression(token) -> bool:
    """True when `token` after a literal makes it part of a comparison or arithmetic."""
    return token.kind is TokenKind.OPERATOR and token.text not in (
        "&&", "||", "->", "<->", ")", "]")


def _ends_atom(token) -> bool:
    """Whether a state expression may stop before `token` in a formula."""
    if token.kind is TokenKind.END:
        return True
    if token.kind is TokenKind.NAME:
        return token.text in _BINARY_LETTERS
    return token.is_operator("&&", "||", "->", "<->", ")")


def _operator_in(expr: script.Expr) -> tuple[str, int] | None:
    """The first operator letter `expr` uses as a name or as a function (`Y (p)` reads
    as a call to the expression parser), with its offset; None when there is none."""
    for node in _script_nodes(expr):
        if isinstance(node, script.Name) and not node.root and node.key in RESERVED:
            return node.key, node.offset
        if isinstance(node, script.Call) and node.name in RESERVED:
            return node.name, node.offset
    return None


def _script_nodes(expr: script.Expr):
    stack = [expr]
    while stack:
        node = stack.pop()
        yield node
        stack.extend(script.children(node))
