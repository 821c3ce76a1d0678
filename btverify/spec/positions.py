"""Where each key and value of a TOML file stands.

`tomllib` parses TOML into plain dicts and forgets positions, but every spec error must
name `file:line:col`. `locate(text, file)` scans text that `tomllib` has already
accepted and maps each key path to the place of its key and of its value:

    ("sensors", "face", "type")   key `type` in `[sensors.face]`
    ("leaves", "X", "outcomes", 1) the second element of an array
    ("check", 0, "name")           a key in the first `[[check]]` array table

The value position of a string is that of its first character of content (after the
quotes), so a column inside an expression maps to a column of the file. Because the
input is known to be valid TOML, the scanner only needs to find structure, not judge it.
"""

from __future__ import annotations

import bisect
import tomllib
from dataclasses import dataclass, field

from btverify.document import Location

Path = tuple[str | int, ...]

_BARE_KEY = frozenset("ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789_-")
_SCALAR_END = frozenset(",]}#\n\r")


@dataclass
class Positions:
    """Key and value locations of one file, by key path."""

    file: str
    keys: dict[Path, Location] = field(default_factory=dict)
    values: dict[Path, Location] = field(default_factory=dict)

    def key(self, path: Path) -> Location:
        """Where the key of `path` is written (or the nearest enclosing one)."""
        return self._nearest(self.keys, path)

    def value(self, path: Path) -> Location:
        """Where the value of `path` starts (or its key, or an enclosing place)."""
        if path in self.values:
            return self.values[path]
        return self._nearest(self.keys, path)

    def _nearest(self, table: dict[Path, Location], path: Path) -> Location:
        for end in range(len(path), 0, -1):
            found = table.get(path[:end]) or self.values.get(path[:end])
            if found is not None:
                return found
        return Location(self.file, 1, 1)


def locate(text: str, file: str) -> Positions:
    """Scan valid TOML `text` (as read from `file`) into `Positions`."""
    scanner = _Scanner(text, file)
    scanner.document()
    return scanner.positions


class _Scanner:
    def __init__(self, text: str, file: str):
        self.text = text
        self.pos = 0
        self.positions = Positions(file)
        self._line_starts = [0] + [i + 1 for i, ch in enumerate(text) if ch == "\n"]
        self._array_tables: dict[Path, int] = {}

    # -- positions ------------------------------------------------------------------

    def location(self, pos: int) -> Location:
        line = bisect.bisect_right(self._line_starts, pos)
        return Location(self.positions.file, line, pos - self._line_starts[line - 1] + 1)

    def peek(self, count: int = 1) -> str:
        return self.text[self.pos:self.pos + count]

    def skip_blank(self, newlines: bool) -> None:
        """Skip spaces, comments and (if `newlines`) line breaks."""
        while self.pos < len(self.text):
            ch = self.text[self.pos]
            if ch in " \t" or (newlines and ch in "\r\n"):
                self.pos += 1
            elif ch == "#":
                end = self.text.find("\n", self.pos)
                self.pos = len(self.text) if end < 0 else end
            else:
                return

    # -- structure --------------------------------------------------------------------

    def document(self) -> None:
        table: Path = ()
        while True:
            self.skip_blank(newlines=True)
            if self.pos >= len(self.text):
                return
            start = self.pos
            if self.peek(2) == "[[":
                self.pos += 2
                table = self.array_table_header(start)
            elif self.peek() == "[":
                self.pos += 1
                table = self.table_header(start)
            else:
                self.key_value(table)

    def table_header(self, start: int) -> Path:
        self.skip_blank(newlines=False)
        path, _ = self.dotted_key()
        self.skip_blank(newlines=False)
        self.pos += 1  # ]
        self.positions.keys.setdefault(path, self.location(start))
        return path

    def array_table_header(self, start: int) -> Path:
        self.skip_blank(newlines=False)
        parts, _ = self.dotted_key()
        self.skip_blank(newlines=False)
        self.pos += 2  # ]]
        index = self._array_tables.get(parts, 0)
        self._array_tables[parts] = index + 1
        path = parts + (index,)
        self.positions.keys.setdefault(parts, self.location(start))
        self.positions.keys[path] = self.location(start)
        return path

    def key_value(self, table: Path) -> None:
        parts, key_start = self.dotted_key()
        path = table + parts
        self.positions.keys[path] = self.location(key_start)
        self.skip_blank(newlines=False)
        self.pos += 1  # =
        self.skip_blank(newlines=False)
        self.value(path)

    def dotted_key(self) -> tuple[Path, int]:
        parts: list[str] = []
        first = self.pos
        while True:
            self.skip_blank(newlines=False)
            parts.append(self.simple_key())
            self.skip_blank(newlines=False)
            if self.peek() != ".":
                return tuple(parts), first
            self.pos += 1

    def simple_key(self) -> str:
        ch = self.peek()
        if ch in "\"'":
            value, _ = self.string()
            return value
        start = self.pos
        while self.pos < len(self.text) and self.text[self.pos] in _BARE_KEY:
            self.pos += 1
        return self.text[start:self.pos]

    # -- values -----------------------------------------------------------------------

    def value(self, path: Path) -> None:
        ch = self.peek()
        if ch in "\"'":
            _, content_start = self.string()
            self.positions.values[path] = self.location(content_start)
        elif ch == "[":
            self.positions.values[path] = self.location(self.pos)
            self.pos += 1
            self.array(path)
        elif ch == "{":
            self.positions.values[path] = self.location(self.pos)
            self.pos += 1
            self.inline_table(path)
        else:
            self.positions.values[path] = self.location(self.pos)
            while self.pos < len(self.text) and self.text[self.pos] not in _SCALAR_END:
                self.pos += 1

    def array(self, path: Path) -> None:
        index = 0
        while True:
            self.skip_blank(newlines=True)
            if self.peek() == "]":
                self.pos += 1
                return
            self.value(path + (index,))
            index += 1
            self.skip_blank(newlines=True)
            if self.peek() == ",":
                self.pos += 1

    def inline_table(self, path: Path) -> None:
        while True:
            self.skip_blank(newlines=False)
            if self.peek() == "}":
                self.pos += 1
                return
            self.key_value(path)
            self.skip_blank(newlines=False)
            if self.peek() == ",":
                self.pos += 1

    def string(self) -> tuple[str, int]:
        """Consume a string; return its raw content and where the content starts."""
        quote = self.peek()
        if self.peek(3) == quote * 3:
            self.pos += 3
            if self.peek() == "\n":
                self.pos += 1
            elif self.peek(2) == "\r\n":
                self.pos += 2
            start = self.pos
            end = self._find_close(quote * 3, escapes=quote == '"')
            while self.text[end + 3:end + 4] == quote:  # up to two quotes end the content
                end += 1
            self.pos = end + 3
            return self.text[start:end], start
        self.pos += 1
        start = self.pos
        end = self._find_close(quote, escapes=quote == '"')
        self.pos = end + 1
        return _unescape_key(self.text[start:end]) if quote == '"' else self.text[start:end], start

    def _find_close(self, closing: str, escapes: bool) -> int:
        """Where `closing` ends the string begun at `pos` (one not escaped by an odd
        number of backslashes, in a basic string)."""
        pos = self.pos
        while True:
            found = self.text.find(closing, pos)
            if found < 0:
                raise IndexError("unterminated string")  # tomllib has refused it already
            backslashes = 0
            while escapes and found - backslashes > pos and \
                    self.text[found - backslashes - 1] == "\\":
                backslashes += 1
            if backslashes % 2 == 0:
                return found
            pos = found + 1


def _unescape_key(raw: str) -> str:
    """The value of a basic string used as a key (escapes are rare in keys)."""
    if "\\" not in raw:
        return raw
    return tomllib.loads(f'k = "{raw}"')["k"]
