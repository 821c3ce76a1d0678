"""Rendering a `Report` (`btverify.report.model`) and writing it where asked.

`RENDERERS` maps a `--format` name to a function `Report -> str`; a new format (junit,
sarif) is one more module and one more entry. `write(text, path)` refuses to overwrite
a file that is not a previous btverify report.
"""

from __future__ import annotations

import json as _json
import os

from btverify.document import Location
from btverify.errors import InputError
from btverify.report import json, text
from btverify.report.model import PropertyResult, Report

RENDERERS = {"text": text.render, "json": json.render}


def is_previous_report(path: str) -> bool:
    """Whether the file at `path` is a report btverify wrote (text or json)."""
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


def write(content: str, path: str) -> None:
    """Write a report to `path`, replacing only a previous btverify report."""
    if os.path.exists(path) and not is_previous_report(path):
        raise InputError(f"{path} exists and is not a btverify report; not overwriting it",
                         Location(path, 1), hint="choose another --output file, or remove this one first")
    try:
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(content)
    except OSError as error:
        raise InputError(f"cannot write the report to {path}: {error.strerror}",
                         hint="choose an --output file in an existing, writable "
                              "directory") from None


__all__ = ["RENDERERS", "PropertyResult", "Report", "is_previous_report", "write"]
