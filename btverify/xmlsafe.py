"""Hardened, tinyxml2-lenient reading of one XML file.

BehaviorTree.CPP parses its XML with tinyxml2, which accepts text that is not
well-formed XML: a bare `&` or `<` inside an attribute value (Script code such as
`A > -B && c < 3`), `--` inside a comment (`<!------->` banners), text before the root
element. Files like that ship in real projects and BT.CPP runs them, so btverify must
read them too. This module makes one pass over the text (`_Scanner`) that

* rejects what must never reach an XML parser: a DOCTYPE (so no entity can be declared,
  let alone expanded: no billion laughs, no external entity reading /etc/passwd), a file
  larger than `MAX_BYTES`, nesting deeper than `MAX_DEPTH`, NUL bytes, bytes that are not
  text in the declared encoding, an empty file;
* repairs what tinyxml2 accepts, recording one `Note(rule="xml-repaired")` per repair
  with its line; repairs never add or remove a newline, so lines stay exact;
* records the line and column of every start tag.

The repaired text is then parsed by lxml with entity resolution, DTD loading and
network access disabled. `huge_tree=True` only lifts libxml2's fixed depth limit of 256
(real trees are deeper); the scanner has already bounded size and depth and excluded
every DTD, so no entity exists for the parser to expand. Whatever the repairs do not
cover is rejected with lxml's message, line and column.
"""

from __future__ import annotations

import bisect
import codecs
import re
from dataclasses import dataclass
from pathlib import Path

from lxml import etree

from btverify.document import Location, Note
from btverify.errors import InputError
from btverify.userfile import read_bytes

MAX_BYTES = 16 * 1024 * 1024
"""Largest file accepted (the largest real tree we know is 1.6 MB)."""

MAX_DEPTH = 1000
"""Deepest element nesting accepted."""

MAX_ELEMENTS = 100_000
"""Most elements in one file (the largest real tree we know has about 3000)."""

MAX_CHILDREN = 10_000
"""Most child elements of one element."""

MAX_ATTRIBUTES = 1_000
"""Most attributes of one element."""

MAX_TAG_CHARS = 1024 * 1024
"""Longest start tag, attributes included (a script of `script.lexer.MAX_SCRIPT_LENGTH`
characters fits many times)."""

MAX_NUMBER_DIGITS = 4300
"""Longest run of digits an attribute may hold: Python's own limit for converting text
to an integer (`sys.get_int_max_str_digits`); no BehaviorTree.CPP number has as many."""

MAX_REPAIR_NOTES = 100
"""Repairs noted one by one per file; beyond, one note counts the rest."""

REPAIR_RULE = "xml-repaired"

_REFERENCE = re.compile(r"(&(?:amp|lt|gt|quot|apos|#[0-9]+|#x[0-9A-Fa-f]+);)")
_ATTRIBUTE_NAME = re.compile(r"[^\s=]+\s*=")
_LONG_DIGITS = re.compile(r"[0-9]{%d,}" % (MAX_NUMBER_DIGITS + 1))
_START_TAG = re.compile(r"""<([^\s/>!?"'=<]+)((?:[^>"']+|"[^"]*"|'[^']*')*+)>""")
"""A start tag: its name, then everything up to the first `>` outside quotes (ending
with `/` for an empty element). Possessive, so that a long tag costs linear time."""
_QUOTED = re.compile(r""""[^"]*"|'[^']*'""")
_DECLARED_ENCODING = re.compile(rb"""^\s*<\?xml[^>]*?encoding\s*=\s*["']([A-Za-z0-9._\-]+)["']""")


@dataclass(frozen=True)
class ParsedXml:
    """One parsed file: the lxml root element, what was repaired, and where each element
    starts. `location(element)` is where the element's start tag begins (line and column,
    1-based, as tinyxml2 counts lines; lxml's own `sourceline` is the line where a start
    tag ends)."""

    path: str
    root: etree._Element
    notes: tuple[Note, ...]
    _positions: dict

    def location(self, element: etree._Element) -> Location:
        line, column = self._positions.get(element, (element.sourceline or 1, 1))
        return Location(self.path, line, column)


def parse_file(path: str | Path, referenced_at: Location | None = None) -> ParsedXml:
    """Read and parse `path`; every problem is an `InputError` naming file:line:col.
    A file that cannot be read is reported at `referenced_at` (an `<include>`) if given."""
    name = str(path)
    data = read_bytes(name, "XML file", MAX_BYTES, referenced_at=referenced_at,
                      oversize_rule="xml-too-large",
                      hint="include paths are relative to the including file"
                      if referenced_at else None)
    return parse_bytes(data, name)


def parse_bytes(data: bytes, path: str) -> ParsedXml:
    """Parse `data` (the content of `path`, which is only used in messages)."""
    if len(data) > MAX_BYTES:
        raise InputError(f"file is {len(data)} bytes, more than the {MAX_BYTES} accepted",
                         Location(path, 1), rule="xml-too-large")
    text = _decode(data, path)
    scan = _Scanner(text, path)
    repaired = scan.run()
    parser = etree.XMLParser(resolve_entities=False, no_network=True, load_dtd=False,
                             dtd_validation=False, huge_tree=True, remove_blank_text=False)
    try:
        root = etree.fromstring(repaired.encode("utf-8"), parser)
    except etree.XMLSyntaxError as error:
        line, column = error.position if error.position else (error.lineno or 1, 1)
        message = error.msg.split(", line ")[0] if error.msg else "malformed XML"
        raise InputError(f"malformed XML: {message}", Location(path, max(line, 1), max(column, 1)),
                         hint="fix the XML here (btverify already accepts the tinyxml2 leniencies "
                         "BehaviorTree.CPP relies on: bare & and < in values, -- in comments)",
                         rule="xml-malformed") from None
    elements = [el for el in root.iter() if isinstance(el.tag, str)]
    positions = {}
    if len(elements) == len(scan.start_tags):
        for element, (name, line, column) in zip(elements, scan.start_tags):
            if element.tag == name:
                positions[element] = (line, column)
    return ParsedXml(path, root, tuple(scan.notes), positions)


def _decode(data: bytes, path: str) -> str:
    """The text of `data`: UTF-16 with a BOM, the declared encoding, else UTF-8.
    A NUL or a byte sequence that is not text in that encoding is refused at its line."""
    if not data.strip():
        raise InputError("empty file: expected a <root> element", Location(path, 1),
                         rule="xml-empty")
    encoding = "utf-8-sig"
    declared = _DECLARED_ENCODING.match(data)
    if data.startswith((codecs.BOM_UTF16_LE, codecs.BOM_UTF16_BE)):
        encoding = "utf-16"
    elif declared:
        encoding = _declared_encoding(declared.group(1).decode("ascii"), path)
    try:
        text = data.decode(encoding)
    except UnicodeDecodeError as error:
        nul = data.find(b"\x00", 0, error.start)
        if nul < 0:
            line = data.count(b"\n", 0, error.start) + 1
            raise InputError(f"byte 0x{data[error.start]:02x} is not "
                             f"{encoding.replace('-sig', '')} text (a binary file?)",
                             Location(path, line), rule="xml-binary") from None
        text = data[:nul].decode(encoding, errors="replace") + "\x00"
    except (UnicodeError, ValueError, TypeError) as error:
        raise InputError(f"the file cannot be read as {encoding} text: {error}",
                         Location(path, 1, 1), rule="xml-encoding",
                         hint="save the file as UTF-8 (what BehaviorTree.CPP reads)") from None
    if declared and not text.lstrip("\ufeff \t\r\n").startswith("<?xml"):
        raise InputError(f"encoding {encoding!r} does not read this file's own XML "
                         "declaration back: it is not the file's encoding",
                         Location(path, 1, 1), rule="xml-encoding",
                         hint="save the file as UTF-8 (what BehaviorTree.CPP reads)")
    if "\x00" in text:
        raise InputError("NUL character: this is a binary file, not XML",
                         Location(path, text.count("\n", 0, text.index("\x00")) + 1),
                         rule="xml-binary")
    return text


def _declared_encoding(name: str, path: str) -> str:
    """The codec of a declared encoding; one Python does not know, or knows as a
    transform of bytes (`rot13`, `base64`, `zlib`) rather than a text encoding, is
    refused at 1:1."""
    try:
        info = codecs.lookup(name)
    except LookupError:
        raise InputError(f"unknown encoding {name!r}", Location(path, 1, 1),
                         rule="xml-encoding") from None
    if not getattr(info, "_is_text_encoding", True) or info.name == "undefined":
        raise InputError(f"encoding {name!r} is not a text encoding", Location(path, 1, 1),
                         rule="xml-encoding",
                         hint="declare encoding=\"UTF-8\" (what BehaviorTree.CPP reads)")
    return "utf-8-sig" if info.name == "utf-8" else info.name


def _blank(text: str) -> str:
    """`text` with every character but newlines replaced by a space."""
    return re.sub(r"[^\n]", " ", text)


class _Scanner:
    """One pass over the text: bounds, DTD rejection, tinyxml2 repairs, tag positions."""

    def __init__(self, text: str, path: str):
        self.text = text
        self.path = path
        self.newlines = [m.start() for m in re.finditer("\n", text)]
        self.notes: list[Note] = []
        self.start_tags: list[tuple[str, int, int]] = []  # name, line, column
        self.out: list[str] = []
        self.depth = 0
        self.root_seen = False
        self.root_closed = False
        self.children = [0]
        self.repairs_unnoted = 0

    def position(self, offset: int) -> tuple[int, int]:
        index = bisect.bisect_left(self.newlines, offset)
        line_start = self.newlines[index - 1] + 1 if index else 0
        return index + 1, offset - line_start + 1

    def location(self, offset: int) -> Location:
        return Location(self.path, *self.position(offset))

    def repaired(self, offset: int, message: str) -> None:
        """Note a repair at `offset`; past `MAX_REPAIR_NOTES`, only count it."""
        if len(self.notes) < MAX_REPAIR_NOTES:
            self.notes.append(Note(self.location(offset), "warning",
                                   f"{message} (tinyxml2, BehaviorTree.CPP's parser, "
                                   "accepts it)", REPAIR_RULE))
        else:
            self.repairs_unnoted += 1

    def run(self) -> str:
        text = self.text
        i = 0
        n = len(text)
        while i < n:
            j = text.find("<", i)
            end = n if j < 0 else j
            if end > i:
                self.character_data(i, end)
            if j < 0:
                break
            i = self.markup(j)
        if self.repairs_unnoted:
            self.notes.append(Note(Location(self.path, 1, 1), "warning",
                                   f"{self.repairs_unnoted} more repairs like those above "
                                   "are not listed", REPAIR_RULE))
        return "".join(self.out)

    def character_data(self, start: int, end: int) -> None:
        chunk = self.text[start:end]
        outside_root = not self.root_seen or self.root_closed
        if outside_root:
            if chunk.strip():
                first = start + len(chunk) - len(chunk.lstrip())
                where = "before" if not self.root_seen else "after"
                self.repaired(first, f"text {where} the root element ignored")
            self.out.append(_blank(chunk))
            return
        self.out.append(self.escape_ampersands(chunk, start, "text"))

    def escape_ampersands(self, chunk: str, offset: int, where: str) -> str:
        """`chunk` with every `&` that starts no predefined or character reference
        escaped, as tinyxml2 reads it."""
        if "&" not in chunk:
            return chunk
        message = f"unescaped '&' in {where} read as '&amp;'"
        pieces = _REFERENCE.split(chunk)  # references at the odd indices
        position = offset
        for index, piece in enumerate(pieces):
            if index % 2 == 0 and "&" in piece:
                self.note_ampersands(piece, position, message)
                pieces[index] = piece.replace("&", "&amp;")
            position += len(piece)
        return "".join(pieces)

    def note_ampersands(self, piece: str, offset: int, message: str) -> None:
        found = piece.find("&")
        while found >= 0 and len(self.notes) < MAX_REPAIR_NOTES:
            self.repaired(offset + found, message)
            found = piece.find("&", found + 1)
        if found >= 0:
            self.repairs_unnoted += piece.count("&", found)

    def markup(self, j: int) -> int:
        """Handle the markup starting at `j` (a '<'); return the offset after it."""
        text = self.text
        if text.startswith("<!--", j):
            return self.comment(j)
        if text.startswith("<![CDATA[", j):
            close = text.find("]]>", j)
            stop = len(text) if close < 0 else close + 3
            self.out.append(text[j:stop])
            return stop
        if text.startswith("<!", j):
            raise InputError("DTDs and entity declarations are not accepted",
                             self.location(j),
                             hint="BehaviorTree files never need one; remove the <!DOCTYPE ...>",
                             rule="xml-dtd")
        if text.startswith("<?", j):
            close = text.find("?>", j)
            stop = len(text) if close < 0 else close + 2
            piece = text[j:stop]
            if re.match(r"<\?xml[\s?]", piece):
                if text[:j].strip() or self.root_seen:
                    raise InputError("XML declaration not at the start of the file",
                                     self.location(j), rule="xml-malformed")
                piece = _blank(piece)  # the text is decoded already
            self.out.append(piece)
            return stop
        if text.startswith("</", j):
            close = text.find(">", j)
            stop = len(text) if close < 0 else close + 1
            self.depth -= 1
            if len(self.children) > 1:
                self.children.pop()
            if self.depth == 0:
                self.root_closed = True
            self.out.append(text[j:stop])
            return stop
        match = _START_TAG.match(text, j)
        if not match:
            self.out.append(text[j:])  # let the parser report it
            return len(text)
        self.start_tag(j, match)
        return match.end()

    def comment(self, j: int) -> int:
        text = self.text
        close = text.find("-->", j + 4)
        if close < 0:
            raise InputError("comment '<!--' is never closed", self.location(j),
                             rule="xml-malformed")
        body = text[j + 4:close]
        if "--" in body or body.endswith("-"):
            self.repaired(j, "'--' inside a comment")
            body = _blank(body)
        self.out.append("<!--" + body + "-->")
        return close + 3

    def start_tag(self, j: int, match: re.Match) -> None:
        if self.root_closed:
            self.out.append(self.text[j:match.end()])  # a second root: the parser rejects it
            return
        self.root_seen = True
        self.start_tags.append((match.group(1), *self.position(j)))
        attributes = match.group(2)
        closing = "/" if attributes.endswith("/") else ""
        attributes = attributes[:len(attributes) - len(closing)]
        self.within_bounds(j, attributes)
        offset = match.start(2)

        def repair_value(value: re.Match) -> str:
            quoted = value.group(0)
            inner = quoted[1:-1]
            if "<" in inner:
                self.repaired(offset + value.start(), "unescaped '<' in attribute value read as '&lt;'")
                inner = inner.replace("<", "&lt;")
            inner = self.escape_ampersands(inner, offset + value.start() + 1, "attribute value")
            return quoted[0] + inner + quoted[-1]

        fixed = _QUOTED.sub(repair_value, attributes) if ("<" in attributes or "&" in attributes) \
            else attributes
        self.out.append(f"<{match.group(1)}{fixed}{closing}>")
        if not closing:
            self.depth += 1
            self.children.append(0)
            if self.depth > MAX_DEPTH:
                raise InputError(f"elements nested more than {MAX_DEPTH} deep",
                                 self.location(j), hint="no behaviour tree is this deep; "
                                 "is the file generated by a runaway program?",
                                 rule="xml-too-deep")

    def within_bounds(self, j: int, attributes: str) -> None:
        """Refuse the start tag at `j` when the file, its parent or the tag itself holds
        more than the bounds allow."""
        if len(self.start_tags) > MAX_ELEMENTS:
            raise InputError(f"more than {MAX_ELEMENTS} elements in one file",
                             self.location(j), rule="xml-too-large",
                             hint="is the file generated by a runaway program?")
        self.children[-1] += 1
        if self.children[-1] > MAX_CHILDREN:
            raise InputError(f"more than {MAX_CHILDREN} child elements in one element",
                             self.location(j), rule="xml-too-large",
                             hint="split the children over several SubTrees")
        if len(attributes) > MAX_TAG_CHARS:
            raise InputError(f"start tag longer than {MAX_TAG_CHARS} characters",
                             self.location(j), rule="xml-too-large",
                             hint="is the file generated by a runaway program?")
        if len(attributes) > MAX_NUMBER_DIGITS and _LONG_DIGITS.search(attributes):
            raise InputError(f"a number of more than {MAX_NUMBER_DIGITS} digits in an "
                             "attribute", self.location(j), rule="xml-value",
                             hint="BehaviorTree.CPP numbers have at most 20 digits")
        if attributes.count("=") > MAX_ATTRIBUTES and \
                len(_ATTRIBUTE_NAME.findall(_QUOTED.sub("", attributes))) > MAX_ATTRIBUTES:
            raise InputError(f"more than {MAX_ATTRIBUTES} attributes in one element",
                             self.location(j), rule="xml-too-large",
                             hint="a node has a few ports; is the file generated by a "
                             "runaway program?")
