"""The progress line of `btverify check` on a terminal.

`Progress.for_stream(stream)` is active only when `stream` is a terminal: a CI log
without a TTY, a pipe or a file never sees it, and it is written to stderr, never into a
report. One line, redrawn in place: the tree (i of n), the property (k of m), and the
states, depth and rate of the search under way (about once a second), else those of the
last property done; cleared when the run ends.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass, field
from typing import TextIO

from btverify.report.model import PropertyResult


@dataclass
class Progress:
    stream: TextIO | None
    trees: int = 1
    tree: int = 0
    name: str = ""
    last: str = field(default="")
    _current: str = ""
    _width: int = 0

    @staticmethod
    def for_stream(stream: TextIO | None = None) -> Progress:
        """Active on `stream` (default: the current stderr) when it is a terminal."""
        stream = sys.stderr if stream is None else stream
        try:
            terminal = stream.isatty()
        except (AttributeError, ValueError):
            terminal = False
        return Progress(stream if terminal else None)

    @property
    def active(self) -> bool:
        return self.stream is not None

    def start_tree(self, index: int, total: int, name: str) -> None:
        self.tree, self.trees, self.name = index, total, name
        self._draw(f"tree {index + 1} of {total}: {name}")

    def trees_done(self, done: int, total: int) -> None:
        self._draw(f"{done} of {total} trees checked")

    def property(self, done: int, total: int, name: str,
                 result: PropertyResult | None) -> None:
        """`btverify.check.Options.progress`: before a property (`result` None, `done`
        properties finished) and after it (`done` counts it); either way the line
        numbers the property `name` itself."""
        if result is not None:
            rate = result.states / result.seconds if result.seconds > 0 else 0.0
            self.last = (f"last: {result.verdict.value} {result.states} states, depth "
                         f"{result.depth}, {rate:,.0f} states/s")
        where = f"tree {self.tree + 1} of {self.trees}, " if self.trees > 1 else ""
        number = done if result is not None else min(done + 1, total)
        self._current = f"{where}property {number} of {total}: {name}"
        self._draw(self._current + (f"  ({self.last})" if self.last else ""))

    def searching(self, states: int, depth: int, rate: float) -> None:
        """`btverify.check.Options.search_progress`: the search under way."""
        self._draw(f"{self._current}  (searching: {states:,} states, depth {depth}, "
                   f"{rate:,.0f} states/s)")

    def _draw(self, text: str) -> None:
        if self.stream is None:
            return
        line = text[:200]
        self.stream.write("\r" + line.ljust(self._width))
        self.stream.flush()
        self._width = len(line)

    def clear(self) -> None:
        if self.stream is not None and self._width:
            self.stream.write("\r" + " " * self._width + "\r")
            self.stream.flush()
            self._width = 0
