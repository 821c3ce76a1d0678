"""Precedence-climbing parser of BT.CPP scripts, after the lexy grammar of BT.CPP 4.8
(`include/behaviortree_cpp/scripting/operators.hpp`, `BT::Grammar::Expression`).

From the loosest to the tightest binding (`Precedence`):

1. assignment `:= = += -= *= /=`: not associative (`a := b := 1` is an error);
2. conditional `c ? e : f`: not associative; `e` is any expression, `f` a logical one;
3. logical `||` and `&&`: ONE level, left-associative (`a || b && c` is `(a || b) && c`);
4. comparison `== != < > <= >=`: a chain (`a < b < c`) -> one `Comparison`;
5. an operand of a comparison: arithmetic (`+ -` over `* /` over prefix `-`), bitwise
   (`| ^` over `&` over prefix `! ~`) or concatenation (`..`). BT.CPP 4.8.2 groups a
   chain of `+ -`, and one of `* /`, from the right: `1 - 2 + 3` is `1 - (2 + 3)`, -4,
   and `12 / 3 * 2` is 2 (recorded from the engine: `tests/test_script_btcpp.py`); the
   bitwise and concatenation chains from the left;
6. an atom: `( expression )`, `true`/`false`, a name, a number or a string (a `+`
   directly before a number is part of the literal: `+5` is the integer 5).

The three groups of level 5 do not mix: BT.CPP (lexy's `dsl::groups`) commits a whole
expression to the group of the first such operator it meets, and any operator of another
group is an error ("operator cannot be mixed with previous operators") until a new
expression starts: inside parentheses, in the middle branch of `?:`, or at the next
statement. So `1 + 2 & 3`, `-x .. 'a'`, `!a == -b` and `-1 ? 1 : !1` are errors, while
`(1 + 2) & 3` and `c ? -1 : 2` are not.

Chains of one level are parsed by loops, so long chains do not recurse; parentheses do,
and are limited to `MAX_NESTING` levels.
"""

from __future__ import annotations

import enum

from btverify.document import Location
from btverify.script import ast
from btverify.script.errors import ScriptSyntaxError
from btverify.script.lexer import Dialect, Token, TokenKind, tokenize

MAX_NESTING = 64

MAX_STATEMENTS = 4_096
"""Most statements in one script."""
"""Deepest nesting of parentheses (and `?` branches) accepted."""


class Precedence(enum.IntEnum):
    """Binding levels, loosest first; see `ExpressionParser.parse_expression`."""

    ASSIGNMENT = 1
    CONDITIONAL = 2
    LOGICAL = 3
    COMPARISON = 4
    OPERAND = 5
    ATOM = 6


class _Group(enum.Enum):
    ARITHMETIC = "arithmetic"
    BITWISE = "bitwise"
    CONCAT = "concatenation"


_BINARY_LEVEL = {
    "+": (_Group.ARITHMETIC, 1), "-": (_Group.ARITHMETIC, 1),
    "*": (_Group.ARITHMETIC, 2), "/": (_Group.ARITHMETIC, 2),
    "|": (_Group.BITWISE, 1), "^": (_Group.BITWISE, 1), "&": (_Group.BITWISE, 2),
    "..": (_Group.CONCAT, 1),
}
_PREFIX_GROUP = {"-": _Group.ARITHMETIC, "!": _Group.BITWISE, "~": _Group.BITWISE}
_FROM_THE_RIGHT = frozenset({"+", "-", "*", "/"})
"""The binary operators whose chains BT.CPP groups from the right."""


class TokenStream:
    """A cursor over tokens; `position` can be saved and restored for backtracking."""

    def __init__(self, text: str, tokens: list[Token], location: Location | None = None):
        self.text = text
        self.tokens = tokens
        self.location = location
        self.position = 0

    @classmethod
    def of(cls, text: str, dialect: Dialect = Dialect.SCRIPT, *,
           extra_operators: tuple[str, ...] = (), location: Location | None = None
           ) -> TokenStream:
        """Tokenize `text` (see `lexer.tokenize`) into a new stream."""
        tokens = tokenize(text, dialect, extra_operators=extra_operators, location=location)
        return cls(text, tokens, location)

    def peek(self, ahead: int = 0) -> Token:
        return self.tokens[min(self.position + ahead, len(self.tokens) - 1)]

    def next(self) -> Token:
        token = self.peek()
        self.position = min(self.position + 1, len(self.tokens) - 1)
        return token

    def at_operator(self, *texts: str) -> bool:
        return self.peek().is_operator(*texts)

    def at_end(self) -> bool:
        return self.peek().kind is TokenKind.END

    def error(self, message: str, token: Token | None = None) -> ScriptSyntaxError:
        token = token or self.peek()
        return ScriptSyntaxError(message, self.text, token.offset, self.location)

    def expect(self, text: str) -> Token:
        if not self.at_operator(text):
            raise self.error(f"expected {text!r}, found {self.peek().describe()}")
        return self.next()


class ExpressionParser:
    """Parses expressions from a `TokenStream`, leaving it at the first token not used.

    `parse_expression(min_precedence)` reads the longest expression whose operators bind
    at least as tightly as `min_precedence` and stops, without error, before any token it
    does not continue an expression with (an unknown operator, `)`, `;`, END ...). That
    is the hook for languages built on this one. A property parser that adds `->` below
    everything, for instance, reads its operands through this parser:

        stream = TokenStream.of("x > 1 -> y == 2", Dialect.SPEC, extra_operators=("->",))
        exprs = ExpressionParser(stream, Dialect.SPEC)
        left = exprs.parse_expression(Precedence.CONDITIONAL)   # x > 1; stops at '->'
        stream.expect("->")
        right = exprs.parse_expression(Precedence.CONDITIONAL)  # y == 2

    The stream's `position` is a plain index, so a caller may also save it, try, and
    restore it. `parse_atom` reads one atom (Precedence.ATOM).
    """

    def __init__(self, stream: TokenStream, dialect: Dialect = Dialect.SCRIPT):
        self.stream = stream
        self.dialect = dialect
        self.nesting = 0
        self.groups: list[_Group | None] = [None]

    # -- entry points ---------------------------------------------------------------

    def parse_expression(self, min_precedence: Precedence = Precedence.ASSIGNMENT) -> ast.Expr:
        """One expression binding at least as tightly as `min_precedence`, starting a new
        operator-group context (see the module docstring)."""
        level = {
            Precedence.ASSIGNMENT: self.parse_assignment,
            Precedence.CONDITIONAL: self.parse_conditional,
            Precedence.LOGICAL: self.parse_logical,
            Precedence.COMPARISON: self.parse_comparison,
            Precedence.OPERAND: self.parse_operand,
            Precedence.ATOM: self.parse_atom,
        }[Precedence(min_precedence)]
        return self.in_new_context(level)

    def parse_statements(self) -> ast.Program:
        """`expression (';' expression)*` up to the end of the text.

        An empty text is the empty program (BT.CPP accepts `code=""`); a text of only
        whitespace is refused, as BT.CPP refuses it (`Empty Script`).
        """
        stream = self.stream
        start = stream.peek().offset
        statements: list[ast.Expr] = []
        if stream.at_end():
            if stream.text:
                raise stream.error("empty script (only whitespace)")
            return ast.Program((), start)
        while True:
            if len(statements) == MAX_STATEMENTS:
                raise stream.error(f"more than {MAX_STATEMENTS} statements in one script")
            statements.append(self.in_new_context(self.parse_assignment))
            if stream.at_end():
                return ast.Program(tuple(statements), start)
            if not stream.at_operator(";"):
                raise stream.error(f"expected ';', found {stream.peek().describe()}")
            separator = stream.next()
            if stream.at_end():
                raise stream.error("unexpected trailing separator ';'", separator)

    # -- levels ---------------------------------------------------------------------

    def parse_assignment(self) -> ast.Expr:
        stream = self.stream
        target = self.parse_conditional()
        if not stream.at_operator(*ast.ASSIGNMENT_OPERATORS):
            return target
        op = stream.next()
        value = self.parse_conditional()
        if stream.at_operator(*ast.ASSIGNMENT_OPERATORS):
            raise stream.error("assignment operators cannot be chained")
        return ast.Assign(target, op.text, value, _offset(target))

    def parse_conditional(self) -> ast.Expr:
        stream = self.stream
        condition = self.parse_logical()
        if not stream.at_operator("?"):
            return condition
        question = stream.next()
        then = self.nested(self.parse_assignment, question)
        stream.expect(":")
        otherwise = self.parse_logical()
        if stream.at_operator("?"):
            raise stream.error("the conditional operator cannot be chained: "
                               "add parentheses")
        return ast.Ternary(condition, then, otherwise, _offset(condition))

    def parse_logical(self) -> ast.Expr:
        stream = self.stream
        left = self.parse_comparison()
        while stream.at_operator(*ast.LOGICAL_OPERATORS):
            op = stream.next()
            left = ast.Binary(op.text, left, self.parse_comparison(), _offset(left))
        return left

    def parse_comparison(self) -> ast.Expr:
        stream = self.stream
        first = self.parse_operand()
        operands, ops = [first], []
        while stream.at_operator(*ast.COMPARISON_OPERATORS):
            ops.append(stream.next().text)
            operands.append(self.parse_operand())
        if not ops:
            return first
        return ast.Comparison(tuple(ops), tuple(operands), _offset(first))

    def parse_operand(self) -> ast.Expr:
        """An operand of a comparison: operators of one group only (module docstring)."""
        return _GroupParser(self).parse(1)

    def commit(self, token: Token, group: _Group) -> None:
        """Record that the current expression uses an operator of `group`."""
        current = self.groups[-1]
        if current is None:
            self.groups[-1] = group
        elif current is not group:
            raise self.stream.error(
                f"operator {token.text!r} cannot be mixed with previous "
                f"{current.value} operators: add parentheses", token)

    def in_new_context(self, parse):
        self.groups.append(None)
        try:
            return parse()
        finally:
            self.groups.pop()

    def parse_atom(self) -> ast.Expr:
        stream = self.stream
        token = stream.peek()
        if token.is_operator("("):
            stream.next()
            inner = self.nested(self.parse_assignment, token)
            stream.expect(")")
            return inner
        if token.kind in (TokenKind.INT, TokenKind.REAL, TokenKind.STRING, TokenKind.BOOL):
            stream.next()
            return ast.Literal(token.value, token.offset)
        if token.is_operator("+"):
            number = stream.peek(1)
            if (number.kind in (TokenKind.INT, TokenKind.REAL) and number.offset == token.end
                    and not number.text.lower().startswith("0x")):
                stream.next()
                stream.next()
                return ast.Literal(number.value, token.offset)
        if token.kind is TokenKind.NAME:
            stream.next()
            if self.dialect is Dialect.SPEC and stream.at_operator("("):
                return self.call(token)
            if token.text.startswith("@"):
                if len(token.text) == 1:
                    raise stream.error("expected a key name after '@'", token)
                return ast.Name(token.text[1:], True, token.offset)
            return ast.Name(token.text, False, token.offset)
        raise stream.error(f"expected operand, found {token.describe()}")

    def call(self, name: Token) -> ast.Call:
        stream = self.stream
        opening = stream.expect("(")
        args: list[ast.Expr] = []
        if not stream.at_operator(")"):
            args.append(self.nested(self.parse_conditional, opening))
            while stream.at_operator(","):
                stream.next()
                args.append(self.nested(self.parse_conditional, opening))
        stream.expect(")")
        return ast.Call(name.text, tuple(args), name.offset)

    def nested(self, parse, opening: Token) -> ast.Expr:
        """Run `parse` one nesting level deeper (parentheses, `?` branches, call args)."""
        if self.nesting >= MAX_NESTING:
            raise self.stream.error(f"expression nested more than {MAX_NESTING} levels deep",
                                    opening)
        self.nesting += 1
        try:
            return self.in_new_context(parse)
        finally:
            self.nesting -= 1


class _GroupParser:
    """One comparison operand, by precedence climbing over the level-5 operators."""

    def __init__(self, parser: ExpressionParser):
        self.parser = parser
        self.stream = parser.stream
        self.commit = parser.commit

    def at_binary(self, min_level: int) -> tuple[Token, int] | None:
        token = self.stream.peek()
        if token.kind is not TokenKind.OPERATOR or token.text not in _BINARY_LEVEL:
            return None
        group, level = _BINARY_LEVEL[token.text]
        if level < min_level:
            return None
        return token, level

    def parse(self, min_level: int) -> ast.Expr:
        left = self.prefixed()
        while (found := self.at_binary(min_level)) is not None:
            token, level = found
            if token.text in _FROM_THE_RIGHT:
                left = self.from_the_right(left, level)
                continue
            self.commit(token, _BINARY_LEVEL[token.text][0])
            self.stream.next()
            right = self.parse(level + 1)
            left = ast.Binary(token.text, left, right, _offset(left))
        return left

    def from_the_right(self, first: ast.Expr, level: int) -> ast.Expr:
        """`first op a op b ...`, the operators of one `level`, grouped from the right
        (`first op (a op b)`), by a loop: a long chain does not recurse."""
        operands, operators = [first], []
        while (found := self.at_binary(level)) is not None and found[1] == level:
            token = found[0]
            self.commit(token, _BINARY_LEVEL[token.text][0])
            self.stream.next()
            operators.append(token.text)
            operands.append(self.parse(level + 1))
        grouped = operands[-1]
        for op, operand in zip(reversed(operators), reversed(operands[:-1])):
            grouped = ast.Binary(op, operand, grouped, _offset(operand))
        return grouped

    def prefixed(self) -> ast.Expr:
        stream = self.stream
        prefixes: list[Token] = []
        while stream.at_operator(*_PREFIX_GROUP):
            token = stream.next()
            self.commit(token, _PREFIX_GROUP[token.text])
            prefixes.append(token)
        operand = self.parser.parse_atom()
        for token in reversed(prefixes):
            operand = ast.Unary(token.text, operand, token.offset)
        return operand


def _offset(node: ast.Expr) -> int:
    return node.offset


def parse_script(text: str, location: Location | None = None,
                 dialect: Dialect = Dialect.SCRIPT) -> ast.Program:
    """Parse a whole script (statements separated by `;`). Raises `ScriptSyntaxError`."""
    stream = TokenStream.of(text, dialect, location=location)
    return ExpressionParser(stream, dialect).parse_statements()


def parse_expression(text: str, location: Location | None = None,
                     dialect: Dialect = Dialect.SCRIPT) -> ast.Expr:
    """Parse exactly one expression (an assignment is one). Raises `ScriptSyntaxError`."""
    stream = TokenStream.of(text, dialect, location=location)
    expr = ExpressionParser(stream, dialect).parse_expression()
    if not stream.at_end():
        raise stream.error(f"unexpected {stream.peek().describe()} after the expression")
    return expr
