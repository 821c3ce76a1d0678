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
from btverify.script.parser import ExpressionParser, Precedence, TokenStream

EXTRA_OPERATORS = ("->", "<->", "[", "]")
_UNARY_LETTERS = frozenset(ast.UNARY_TEMPORAL)
_BINARY_LETTERS = frozenset(ast.BINARY_TEMPORAL)
RESERVED = _UNARY_LETTERS | _BINARY_LETTERS
MAX_DEPTH = 200
"""Deepest nesting of formula operators accepted (the parser recurses per level)."""
MAX_BOUND = 10_000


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
    return formula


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
            try:
                expr = self.expressions.parse_expression(Precedence.COMPARISON)
            except ScriptSyntaxError:
                stream.position = start
            else:
                if _ends_atom(stream.peek()):
                    return self.lift(expr)
                stream.position = start
            stream.next()
            inner = self.deeper(self.equivalence)
            stream.expect(")")
            return inner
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
        for node in _script_nodes(expr):
            if isinstance(node, script.Name) and not node.root and node.key in RESERVED:
                raise ScriptSyntaxError(f"`{node.key}` is a temporal operator, which a "
                                        "state expression cannot contain", self.stream.text,
                                        node.offset, self.stream.location,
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


def _script_nodes(expr: script.Expr):
    stack = [expr]
    while stack:
        node = stack.pop()
        yield node
        stack.extend(script.children(node))
