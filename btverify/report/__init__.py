"""Rendering a `RunReport` (`btverify.report.model`) and writing it where asked.

`FORMATS` (`btverify.report.formats`) maps a `--format` name to its module, whose
`Renderer` `renderer(name)` gives; a new format is one more module registered there. `write(text, path)` refuses to overwrite a
file that no renderer recognises as one of its reports, and never writes through a
symbolic link (`btverify.outputfile`).
"""

from __future__ import annotations

import os

from btverify.outputfile import check_replaceable, write_output
from btverify.report.formats import FORMATS, RenderOptions, Renderer, renderer
from btverify.report.model import PropertyResult, Report, RunReport

_HINT = "choose another --output file, or remove this one first"


def is_previous_report(path: str) -> bool:
    """Whether the regular file at `path` is a report btverify wrote (any format)."""
    if not os.path.isfile(path) or os.path.islink(path):
        return False
    try:
        with open(path, encoding="utf-8") as handle:
            content = handle.read(64 << 20)
    except (OSError, UnicodeDecodeError):
        return False
    return any(f.renderer().recognises(content) for f in FORMATS.values())


def check_output(path: str) -> None:
    """Refuse `path` as a report file before any work, as `write` would."""
    check_replaceable(path, is_previous_report, "report", _HINT)


def write(content: str, path: str) -> None:
    """Write a report to `path` atomically, replacing only a previous btverify report,
    never through a symbolic link."""
    write_output(path, content, is_previous_report, "report", _HINT)


__all__ = ["FORMATS", "PropertyResult", "RenderOptions", "Renderer", "Report", "RunReport",
           "check_output", "is_previous_report", "renderer", "write"]
