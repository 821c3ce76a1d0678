"""Rendering a `Report` (`btverify.report.model`) and writing it where asked.

`RENDERERS` maps a `--format` name to a function `Report -> str`; a new format (junit,
sarif) is one more module and one more entry. `write(text, path)` refuses to overwrite
a file that is not a previous btverify report.
"""

from __future__ import annotations

import json as _json
import os

from btverify.outputfile import check_replaceable, write_output
from btverify.report import json, text
from btverify.report.model import PropertyResult, Report

RENDERERS = {"text": text.render, "json": json.render}


def is_previous_report(path: str) -> bool:
    """Whether the regular file at `path` is a report btverify wrote (text or json)."""
    if not os.path.isfile(path) or os.path.islink(path):
        return False
    try:
        with open(path, encoding="utf-8") as handle:
            content = handle.read(1 << 20)
    except (OSError, UnicodeDecodeError):
        return False
    if content.startswith(text.MARKER):
        return True
    try:
        data = _json.loads(content)
    except ValueError:
        return False
    return isinstance(data, dict) and data.get("format") == json.REPORT_FORMAT


_HINT = "choose another --output file, or remove this one first"


def check_output(path: str) -> None:
    """Refuse `path` as a report file before any work, as `write` would."""
    check_replaceable(path, is_previous_report, "report", _HINT)


def write(content: str, path: str) -> None:
    """Write a report to `path` atomically, replacing only a previous btverify report,
    never through a symbolic link."""
    write_output(path, content, is_previous_report, "report", _HINT)


__all__ = ["RENDERERS", "PropertyResult", "Report", "check_output", "is_previous_report",
           "write"]
