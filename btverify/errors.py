"""Errors a user can act on.

Every problem with what a user wrote (XML, spec, property, scenario, command line) is an
`InputError`: it names the place (file:line:col when known), says what is wrong, and
what to do. The CLI prints it as `file:line:col: error: message` and exits with code 2;
it never shows a traceback for one. An `InternalError` is our bug (for instance, a
counterexample the executor does not reproduce): reported as such, exit code 4.
"""

from __future__ import annotations

from btverify.document import Location


class InputError(Exception):
    """Bad input: `location` (may be None), `message`, optional `hint` on what to do."""

    def __init__(self, message: str, location: Location | None = None,
                 hint: str | None = None, rule: str | None = None):
        super().__init__(message)
        self.message = message
        self.location = location
        self.hint = hint
        self.rule = rule

    def __str__(self) -> str:
        where = f"{self.location}: " if self.location else ""
        text = f"{where}error: {self.message}"
        if self.rule:
            text += f" [{self.rule}]"
        if self.hint:
            text += f"\n  hint: {self.hint}"
        return text


class InternalError(Exception):
    """A btverify bug: two engines disagree, or an invariant broke."""


_BIDI_AND_SEPARATORS = frozenset(
    "\u061c\u200e\u200f\u2028\u2029\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069"
    "\ufeff")


def printable(text: str) -> str:
    """`text` safe to print on a terminal: control characters other than newline and tab
    become `\\xNN`, C1 controls, bidirectional overrides and line separators `\\uNNNN`,
    so a file name, a port value or an option cannot move the cursor, change colours or
    reorder what the reader sees. JSON stays JSON: its encoder never emits a raw control
    character, and `\\uNNNN` is a JSON escape."""
    if text.isprintable() or all(c.isprintable() or c in "\n\t" for c in text):
        return text
    out = []
    for char in text:
        code = ord(char)
        if char in "\n\t":
            out.append(char)
        elif code < 0x20 or code == 0x7f:
            out.append(f"\\x{code:02x}")
        elif 0x80 <= code < 0xa0 or char in _BIDI_AND_SEPARATORS:
            out.append(f"\\u{code:04x}")
        else:
            out.append(char)
    return "".join(out)
