"""Where traces are written: only over a previous trace, atomically, never through a link
(`btverify.outputfile`), with paths relative to the trace file."""

from __future__ import annotations

import os

from btverify.outputfile import check_replaceable, write_output
from btverify.trace.jsonio import dumps, is_trace_file
from btverify.trace.model import Trace

_HINT = "choose another --trace-dir, or move this file away"


def check_writable(path: str) -> None:
    """Refuse `path` as a trace file unless it is absent or a previous trace."""
    check_replaceable(path, is_trace_file, "trace", _HINT)


def write_trace(trace: Trace, path: str) -> None:
    """Write `trace` to `path`, replacing only a previous trace."""
    write_output(path, dumps(trace, relative_to=os.path.dirname(path) or "."),
                 is_trace_file, "trace", _HINT)
