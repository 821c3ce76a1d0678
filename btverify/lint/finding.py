"""What a lint rule reports: a `Finding`, and the `Rule` it belongs to."""

from __future__ import annotations

from dataclasses import dataclass

from btverify.document import Location

SEVERITIES = ("error", "warning", "note")


@dataclass(frozen=True, slots=True, order=True)
class Finding:
    """One problem at one place. `severity` is "error", "warning" or "note"; `rule` the
    id of the rule that found it; `hint` what to do about it, when there is something."""

    location: Location
    severity: str
    message: str
    rule: str
    hint: str | None = None

    def __post_init__(self) -> None:
        if self.severity not in SEVERITIES:
            raise ValueError(f"severity must be one of {SEVERITIES}, not {self.severity!r}")


@dataclass(frozen=True, slots=True)
class Rule:
    """A lint rule: its id (as printed in `[brackets]`), one sentence on what it checks,
    and the severity of its findings when nothing makes them more or less certain."""

    id: str
    summary: str
    severity: str
