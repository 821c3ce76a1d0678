"""Suppressing lint rules: for one file, by a comment in it, and for a project or a run.

* `<!-- btverify-lint: ignore missing-port, unknown-node -->` anywhere in an XML file
  drops the findings of those rules located in that file (not in the files it
  includes; give each its own comment);
* `[tool.btverify] lint = { ignore = [...] }` (`btverify.project`) and `--ignore RULE`
  drop them everywhere.

A rule id that lint does not know is an `InputError` on the command line or in
`pyproject.toml`, and a warning (`lint-ignore`) at the comment that names it.
"""

from __future__ import annotations

import re
from typing import Iterable, Mapping

from btverify.document import Location
from btverify.errors import InputError
from btverify.lint.finding import Finding, Rule
from btverify.userfile import read_bytes

LINT_IGNORE = Rule("lint-ignore", "suppression naming a rule lint does not know", "warning")

_COMMENT = re.compile(rb"<!--\s*btverify-lint:\s*ignore\b(.*?)-->", re.S)
_SEPARATORS = re.compile(r"[\s,]+")


def checked(ignore: Iterable[str], rules: Mapping[str, Rule], where: str) -> set[str]:
    """`ignore`, every id a rule of `rules`; `where` says where they were written."""
    ignore = set(ignore)
    unknown = sorted(ignore - set(rules))
    if unknown:
        raise InputError(f"{where} names unknown lint rule(s): {', '.join(unknown)}",
                         hint="rules: " + ", ".join(sorted(rules)))
    return ignore


def filtered(findings: Iterable[Finding], everywhere: set[str], files: Iterable[str],
             rules: Mapping[str, Rule]) -> list[Finding]:
    """`findings` without the suppressed ones, plus a `lint-ignore` warning for each
    unknown rule a comment of `files` names."""
    per_file: dict[str, set[str]] = {}
    kept: list[Finding] = []
    for path in dict.fromkeys(files):
        ignored, problems = _comments(path, rules)
        per_file[path] = ignored
        kept.extend(problems)
    for finding in findings:
        rule = finding.rule
        if rule in everywhere or rule in per_file.get(finding.location.file, ()):
            continue
        kept.append(finding)
    return sorted(kept, key=lambda f: (f.location, f.rule, f.message))


def _comments(path: str, rules: Mapping[str, Rule]) -> tuple[set[str], list[Finding]]:
    try:
        raw = read_bytes(path, "tree file")
    except InputError:
        return set(), []
    ignored: set[str] = set()
    problems = []
    for match in _COMMENT.finditer(raw):
        line = raw.count(b"\n", 0, match.start()) + 1
        names = [n for n in _SEPARATORS.split(match.group(1).decode("utf-8", "replace"))
                 if n]
        for name in names:
            if name in rules:
                ignored.add(name)
            else:
                problems.append(Finding(Location(path, line), "warning",
                                        f"btverify-lint: ignore names '{name}', which is "
                                        "no lint rule", LINT_IGNORE.id,
                                        hint="rules: " + ", ".join(sorted(rules))))
        if not names:
            problems.append(Finding(Location(path, line), "warning",
                                    "btverify-lint: ignore names no rule", LINT_IGNORE.id,
                                    hint="write <!-- btverify-lint: ignore RULE, ... -->"))
    return ignored, problems
