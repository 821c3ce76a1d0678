"""Tokens of BT.CPP scripts, following the lexy grammar of BT.CPP 4.8
(`include/behaviortree_cpp/scripting/any_types.hpp` and `operators.hpp`).

What the grammar implies, and this lexer reproduces:

* whitespace is blanks, newlines and a backslash before a newline;
* a name starts with a letter, `_`, `@` or a Unicode XID_Start character and goes on with
  XID_Continue characters (the SPEC dialect also joins `a.b` into one dotted name);
* `true` and `false` are matched as literals *before* names and without a word boundary,
  so `trueval` is the literal `true` followed by the name `val` (a syntax error later);
* integers are decimal or `0x` hexadecimal, reals need digits on both sides of the point
  or an exponent (`1.5`, `2e3`); a number directly followed by `.`, a letter or `_` is an
  `invalid suffix` (so `1..2` is an error, `1 .. 2` a concatenation);
* strings are `'...'` or `"..."` of ASCII characters, without escapes;
* operators are matched longest first (`+=` before `+`, `..` before `.`).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass

from btverify.document import Location
from btverify.script.errors import ScriptSyntaxError

INT64_MIN = -(2**63)
INT64_MAX = 2**63 - 1

MAX_SCRIPT_LENGTH = 65_536
"""Longest script or expression text accepted, in characters (real ones are a line or
two); a longer one is a syntax error at the first character past the bound."""


class Dialect(enum.Enum):
    """SCRIPT: BT.CPP scripts exactly. SPEC: also dotted names and calls `f(x, ...)`."""

    SCRIPT = "script"
    SPEC = "spec"


class TokenKind(enum.Enum):
    INT = "integer"
    REAL = "real"
    STRING = "string"
    BOOL = "boolean"
    NAME = "name"
    OPERATOR = "operator"
    END = "end of text"


@dataclass(frozen=True)
class Token:
    """One token: `text` as written, `value` for literals and names, `offset`..`end`."""

    kind: TokenKind
    text: str
    value: object
    offset: int
    end: int

    def is_operator(self, *texts: str) -> bool:
        return self.kind is TokenKind.OPERATOR and self.text in texts

    def describe(self) -> str:
        return "end of text" if self.kind is TokenKind.END else repr(self.text)


OPERATORS = (
    ":=", "+=", "-=", "*=", "/=", "==", "!=", "<=", ">=", "&&", "||", "..",
    "=", "<", ">", "&", "|", "^", "~", "!", "+", "-", "*", "/", "?", ":",
    "(", ")", ";", ",",
)
"""Every operator and punctuation string of the script language (`,` serves calls)."""

_BLANKS = " \t\n"
_DIGITS = "0123456789"
_HEX_DIGITS = "0123456789abcdefABCDEF"


def _is_name_start(ch: str) -> bool:
    return ch == "@" or ch == "_" or ch.isidentifier()


def _is_name_continue(ch: str) -> bool:
    return ("a" + ch).isidentifier()


def _is_suffix(ch: str) -> bool:
    return ch == "." or ch == "_" or ("a" <= ch.lower() <= "z")


class _Lexer:
    def __init__(self, text: str, dialect: Dialect, operators: tuple[str, ...],
                 location: Location | None):
        self.text = text
        self.dialect = dialect
        self.operators = tuple(sorted(operators, key=len, reverse=True))
        self.location = location
        self.pos = 0

    def error(self, message: str, offset: int) -> ScriptSyntaxError:
        return ScriptSyntaxError(message, self.text, offset, self.location)

    def char(self, offset: int) -> str:
        return self.text[offset] if offset < len(self.text) else ""

    def skip_whitespace(self) -> None:
        text = self.text
        while self.pos < len(text):
            ch = text[self.pos]
            if ch in _BLANKS:
                self.pos += 1
            elif text.startswith("\r\n", self.pos) or text.startswith("\\\n", self.pos):
                self.pos += 2
            elif text.startswith("\\\r\n", self.pos):
                self.pos += 3
            else:
                return

    def tokens(self) -> list[Token]:
        out: list[Token] = []
        while True:
            self.skip_whitespace()
            if self.pos >= len(self.text):
                out.append(Token(TokenKind.END, "", None, self.pos, self.pos))
                return out
            out.append(self.token())

    def token(self) -> Token:
        start = self.pos
        ch = self.text[start]
        if ch in _DIGITS:
            return self.number()
        if ch in "'\"":
            return self.string()
        for word, value in (("true", True), ("false", False)):
            if self.text.startswith(word, start):
                self.pos = start + len(word)
                return Token(TokenKind.BOOL, word, value, start, self.pos)
        if _is_name_start(ch):
            return self.name()
        for op in self.operators:
            if self.text.startswith(op, start):
                self.pos = start + len(op)
                return Token(TokenKind.OPERATOR, op, None, start, self.pos)
        raise self.error(f"unexpected character {ch!r}", start)

    def name(self) -> Token:
        start = self.pos
        end = start + 1
        while end < len(self.text) and _is_name_continue(self.text[end]):
            end += 1
        if self.dialect is Dialect.SPEC:
            while (self.char(end) == "." and self.char(end + 1) not in ("", ".", "@")
                   and _is_name_start(self.char(end + 1))):
                end += 2
                while end < len(self.text) and _is_name_continue(self.text[end]):
                    end += 1
        self.pos = end
        text = self.text[start:end]
        return Token(TokenKind.NAME, text, text, start, end)

    def digits(self, offset: int, alphabet: str) -> int:
        while self.char(offset) and self.char(offset) in alphabet:
            offset += 1
        return offset

    def number(self) -> Token:
        start = self.pos
        text = self.text
        if text.startswith(("0x", "0X"), start):
            end = self.digits(start + 2, _HEX_DIGITS)
            if end == start + 2:
                raise self.error("expected a hexadecimal digit", end)
            return self.integer(start, end, int(text[start + 2:end], 16))
        end = self.digits(start, _DIGITS)
        real_end = None
        if self.char(end) == "." and self.char(end + 1) in tuple(_DIGITS):
            real_end = self.digits(end + 1, _DIGITS)
            real_end = self.exponent(real_end) or real_end
        else:
            real_end = self.exponent(end)
        if real_end is None:
            significant = text[start:end].lstrip("0") or "0"
            value = int(significant) if len(significant) <= 19 else INT64_MAX + 1
            return self.integer(start, end, value)
        if _is_suffix(self.char(real_end)):
            raise self.error("invalid suffix on double literal", real_end)
        self.pos = real_end
        return Token(TokenKind.REAL, text[start:real_end], float(text[start:real_end]),
                     start, real_end)

    def exponent(self, offset: int) -> int | None:
        """The end of an exponent (`e`, optional sign, digits) at `offset`, if there is one."""
        if self.char(offset) not in ("e", "E"):
            return None
        digits_at = offset + 1 + (self.char(offset + 1) in ("+", "-"))
        end = self.digits(digits_at, _DIGITS)
        return end if end > digits_at else None

    def integer(self, start: int, end: int, value: int) -> Token:
        if _is_suffix(self.char(end)):
            raise self.error("invalid suffix on integer literal", end)
        if value > INT64_MAX:
            raise self.error("integer overflow", start)
        self.pos = end
        return Token(TokenKind.INT, self.text[start:end], value, start, end)

    def string(self) -> Token:
        start = self.pos
        quote = self.text[start]
        close = self.text.find(quote, start + 1)
        if close < 0:
            raise self.error(f"missing closing {quote}", len(self.text))
        body = self.text[start + 1:close]
        for i, ch in enumerate(body):
            if ord(ch) > 127:
                raise self.error("expected an ASCII character in a string literal",
                                 start + 1 + i)
        self.pos = close + 1
        return Token(TokenKind.STRING, self.text[start:self.pos], body, start, self.pos)


def tokenize(text: str, dialect: Dialect = Dialect.SCRIPT, *,
             extra_operators: tuple[str, ...] = (), location: Location | None = None
             ) -> list[Token]:
    """The tokens of `text`, ending with one `END` token.

    `extra_operators` adds operator strings (the property language adds `->`, `<->`,
    `[`, `]`); they are matched longest-first together with `OPERATORS`.
    Raises `ScriptSyntaxError` at the first character that starts no token.
    """
    lexer = _Lexer(text, dialect, OPERATORS + tuple(extra_operators), location)
    if len(text) > MAX_SCRIPT_LENGTH:
        raise lexer.error(f"longer than {MAX_SCRIPT_LENGTH} characters", MAX_SCRIPT_LENGTH)
    return lexer.tokens()
