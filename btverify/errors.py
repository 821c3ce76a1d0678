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
