"""Read a spec file (TOML) into an `Environment`.

`load(path)` parses the file with `tomllib` (never evaluating anything), merges its
imports depth-first (each file once; a cycle or a name defined in two files is an
error, except that a spec may define again what a library of `btverify.library`,
imported as `btverify:NAME`, defines), and checks every key against the format of `docs/spec-format.md`. Every problem
is an `InputError` at the `file:line:col` of the offending key or value; a misspelt key
comes with the key that was probably meant. Expressions and scripts are kept as
`Source`s, positioned at their first character, with their parse trees: they are parsed
here once, so that a syntax error is reported when the spec is loaded (its meaning is
checked by the compiler and the property checker, which know the tree, from the parse
tree kept in the `Source`).
"""

from __future__ import annotations

import difflib
import os
import re
import tomllib
from dataclasses import dataclass
from typing import Any, Callable, Iterable

from btverify import library, nodes
from btverify.document import Location, NodeKind
from btverify.errors import InputError
from btverify.spec.model import (
    Assumption, BoolDomain, CustomNode, Domain, Duration, EnumDomain, Environment, IntDomain,
    LeafModel, Outcome, PropertySpec, Sensor, Source, Value, WorldVariable,
)
from btverify.script import ast as script_ast
from btverify.script.errors import ScriptSyntaxError
from btverify.spec.positions import Path, Positions, locate
from btverify.userfile import read_bytes

DEFAULT_TICK_PERIOD_MS = 100

TOP_LEVEL_KEYS = ("import", "tree", "main_tree", "tick_period_ms", "sensors", "world",
                  "leaves", "nodes", "blackboard", "assume", "property", "run")
DOMAIN_KEYS = ("type", "range", "values", "open")
SENSOR_KEYS = DOMAIN_KEYS + ("initial", "change", "constraint", "description")
WORLD_KEYS = DOMAIN_KEYS + ("initial", "description")
BLACKBOARD_KEYS = DOMAIN_KEYS + ("initial", "description")
LEAF_KINDS = ("condition", "sync_action", "async_action")
COMPLETION_EFFECTS = ("on_success", "on_failure")
ASYNC_EFFECTS = ("on_start", "on_running", "on_halted")
LEAF_KEYS = ("kind", "outcomes", "running", "writes", "description",
             *ASYNC_EFFECTS, *COMPLETION_EFFECTS)
OUTCOME_STATUSES = ("SUCCESS", "FAILURE")
ASSUME_KEYS = ("formula", "description")
PROPERTY_KEYS = ("formula", "sentence", "nodes", "assumptions")
RUN_KEYS = ("model",)
RUN_MODELS = ("forever", "once")
DEFAULT_RUN_MODEL = "forever"
NODE_KEYS = ("behaves_as", "ports", "havoc", "kind", "description")
NODE_KINDS = {"control": NodeKind.CONTROL, "decorator": NodeKind.DECORATOR,
              "action": NodeKind.ACTION, "condition": NodeKind.CONDITION}
SENSOR_CHANGES = ("any", "stable")

MAX_EXPRESSION_HEIGHT = 256
"""Deepest syntax tree of a spec expression or script, operator chains included
(`a && b && ...` is one level per operator): the compiler walks them recursively."""
MAX_INT_DOMAIN = 1 << 16
"""Most values an int domain may have: btverify enumerates domains (the explicit engine
explores at most 256 values per variable), so a wider range is a mistake, not a model."""

MAX_ENUM_VALUES = MAX_INT_DOMAIN
"""Most values an enum domain may list (like an int range)."""
MAX_PROPERTIES = 1_000
"""Most properties (and, separately, assumptions) in a spec with its imports."""
MAX_IMPORT_DEPTH = 64
"""Longest chain of imports (a imports b imports c ...)."""
MAX_SPEC_FILES = 1_000
"""Most spec files one spec may bring in through its imports."""
MAX_SUGGESTION_CHOICES = 1_000
"""A did-you-mean search looks through at most this many names (it is quadratic)."""
MAX_SPEC_VALUES = 100_000
"""Most values (strings, numbers, booleans, arrays, tables) in one spec file; counted
before the file is scanned for the positions of its keys."""
INT_RANGE = (-(1 << 63), (1 << 63) - 1)
"""Integers a spec may write: BehaviorTree.CPP stores numbers in 64 bits at most."""

_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_LONG_NUMBER = re.compile(r"[0-9_]{4000,}")


def load(path: str | os.PathLike[str]) -> Environment:
    """Load the spec at `path` with everything it imports."""
    files = _read_with_imports(os.fspath(path))
    builder = _Builder(files[-1].path)
    for spec_file in files:
        builder.add(spec_file)
    return builder.build(tuple(f.path for f in files))


# -- reading ---------------------------------------------------------------------------


@dataclass(frozen=True)
class _File:
    path: str
    data: dict[str, Any]
    positions: Positions


def _read(path: str, referenced_at: Location | None) -> _File:
    raw = read_bytes(path, "spec file", referenced_at=referenced_at,
                     hint="check the path (imports are relative to the importing file)")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as error:
        line = raw[:error.start].count(b"\n") + 1
        raise InputError("the spec file is not valid UTF-8", Location(path, line))
    try:
        data = tomllib.loads(text)
        _within_value_count(data, path)
        positions = locate(text, path)
    except tomllib.TOMLDecodeError as error:
        raise _toml_error(path, str(error)) from None
    except ValueError:  # an integer of more digits than Python converts
        raise _long_number_error(text, path) from None
    except RecursionError:  # both tomllib and the scanner recurse per nesting level
        raise InputError("the spec nests arrays or inline tables too deeply",
                         Location(path, 1), hint="a spec needs a few levels at most") from None
    return _File(path, data, positions)


def _toml_error(path: str, message: str) -> InputError:
    match = re.search(r"\s*\(at line (\d+), column (\d+)\)", message)
    if match is None:
        match = re.search(r"\s*\(at end of document\)", message)
        return InputError(f"invalid TOML: {message[:match.start()] if match else message}",
                          Location(path, 1))
    return InputError(f"invalid TOML: {message[:match.start()]}",
                      Location(path, int(match.group(1)), int(match.group(2))))


def _within_value_count(data: dict, path: str) -> None:
    count, stack = 0, [data]
    while stack:
        value = stack.pop()
        count += 1
        if count > MAX_SPEC_VALUES:
            raise InputError(f"the spec holds more than {MAX_SPEC_VALUES} values",
                             Location(path, 1, 1),
                             hint="a spec is an abstraction: keep only the values that matter")
        if isinstance(value, dict):
            stack.extend(value.values())
        elif isinstance(value, list):
            stack.extend(value)


def _long_number_error(text: str, path: str) -> InputError:
    match = _LONG_NUMBER.search(text)
    offset = match.start() if match else 0
    line = text.count("\n", 0, offset) + 1
    column = offset - (text.rfind("\n", 0, offset) + 1) + 1
    return InputError("an integer of more than 4300 digits", Location(path, line, column),
                      hint=f"spec integers lie within {INT_RANGE[0]}..{INT_RANGE[1]}")


@dataclass
class _Visit:
    """A spec file being read: its imports not yet visited, and the chain to it."""

    path: str
    real: str
    spec_file: _File
    imports: list[tuple[str, Location]]
    chain: tuple[str, ...]


def _import_target(importer: str, item) -> str:
    """The file an `import` item names: `btverify:NAME`, a library shipped with
    btverify (`btverify.library`), else a path relative to the importing file."""
    if item.value.startswith(library.PREFIX):
        name = item.value[len(library.PREFIX):]
        found = library.path_of(name)
        if found is None:
            raise item.error(f"btverify has no library `{name}`",
                             hint=f"libraries: {', '.join(library.names())}")
        return found
    return os.path.normpath(os.path.join(os.path.dirname(importer), item.value))


def _read_with_imports(path: str) -> list[_File]:
    """Files in merge order: every import before the file that imports it. Depth-first
    with an explicit stack; a chain longer than `MAX_IMPORT_DEPTH` or more than
    `MAX_SPEC_FILES` files is an error at the import that goes too far."""
    order: list[_File] = []
    done: set[str] = set()
    stack = [_open_visit(path, None, ())]
    while stack:
        visit = stack[-1]
        if not visit.imports:
            stack.pop()
            done.add(visit.real)
            order.append(visit.spec_file)
            continue
        target, where = visit.imports.pop(0)
        real = os.path.realpath(target)
        chain = visit.chain + (visit.real,)
        if real in chain:
            cycle = " -> ".join(os.path.basename(p) for p in chain[chain.index(real):])
            raise InputError(f"import cycle: {cycle} -> {os.path.basename(target)}",
                             where, hint="remove one of these imports")
        if real in done:
            continue
        if len(chain) >= MAX_IMPORT_DEPTH:
            raise InputError(f"imports nested more than {MAX_IMPORT_DEPTH} files deep", where,
                             hint="import the shared files from one place instead of "
                             "chaining them")
        if len(done) + len(stack) >= MAX_SPEC_FILES:
            raise InputError(f"more than {MAX_SPEC_FILES} spec files imported", where)
        stack.append(_open_visit(target, where, chain))
    return order


def _open_visit(path: str, referenced_at: Location | None, chain: tuple[str, ...]) -> _Visit:
    spec_file = _read(path, referenced_at)
    imports = []
    entry = _Entry(spec_file, ()).optional("import")
    if entry is not None:
        for item in entry.items_of(str, "a file name"):
            if "\0" in item.value:
                raise item.error("a file name cannot contain a NUL character")
            imports.append((_import_target(path, item), item.location))
    return _Visit(path, os.path.realpath(path), spec_file, imports, chain)


# -- typed access with positions -------------------------------------------------------


_TYPE_NAMES = {bool: "a boolean", int: "an integer", str: "a string", list: "an array",
               dict: "a table", float: "a number"}


def _type_name(value: Any) -> str:
    return _TYPE_NAMES.get(type(value), type(value).__name__)


@dataclass(frozen=True)
class _Entry:
    """One value of a spec file, with its key path (for error positions)."""

    file: _File
    path: Path

    @property
    def value(self) -> Any:
        value: Any = self.file.data
        for part in self.path:
            value = value[part]
        return value

    @property
    def location(self) -> Location:
        return self.file.positions.value(self.path)

    @property
    def key_location(self) -> Location:
        return self.file.positions.key(self.path)

    @property
    def dotted(self) -> str:
        return ".".join(str(p) if isinstance(p, str) else f"[{p}]" for p in self.path)

    def error(self, message: str, hint: str | None = None, at_key: bool = False) -> InputError:
        return InputError(message, self.key_location if at_key else self.location, hint=hint)

    def child(self, key: str | int) -> _Entry:
        return _Entry(self.file, self.path + (key,))

    def optional(self, key: str) -> _Entry | None:
        return self.child(key) if key in self.value else None

    def required(self, key: str, what: str) -> _Entry:
        if key not in self.value:
            raise self.error(f"{self.dotted or 'the spec'}: missing `{key}` ({what})",
                             at_key=True)
        return self.child(key)

    def expect(self, kind: type | tuple[type, ...], description: str) -> Any:
        value = self.value
        kinds = kind if isinstance(kind, tuple) else (kind,)
        if isinstance(value, bool) and bool not in kinds:
            ok = False
        else:
            ok = isinstance(value, kinds)
        if not ok:
            raise self.error(f"`{self.dotted}` must be {description}, "
                             f"found {_type_name(value)}")
        if isinstance(value, int) and not INT_RANGE[0] <= value <= INT_RANGE[1]:
            raise self.error(f"`{self.dotted}` is outside the 64-bit integers",
                             hint=f"spec integers lie within {INT_RANGE[0]}..{INT_RANGE[1]}")
        return value

    def table(self, allowed: Iterable[str], what: str) -> dict[str, _Entry]:
        """The entries of a table whose keys must be among `allowed`."""
        self.expect(dict, f"a table ({what})")
        allowed = tuple(allowed)
        for key in self.value:
            if key not in allowed:
                raise self.child(key).error(
                    f"unknown key `{key}` in {what}", at_key=True,
                    hint=_did_you_mean(key, allowed))
        return {key: self.child(key) for key in self.value}

    def named_tables(self, what: str) -> dict[str, _Entry]:
        """A table of named sub-tables (`[sensors.NAME]`); names must be identifiers."""
        self.expect(dict, f"a table of {what}")
        entries = {}
        for name in self.value:
            entry = self.child(name)
            if not _NAME.match(name):
                raise entry.error(f"`{name}` is not a valid {what} name", at_key=True,
                                  hint="use letters, digits and `_`, not starting with a digit")
            entries[name] = entry
        return entries

    def items_of(self, kind: type, description: str) -> list[_Entry]:
        self.expect(list, f"an array of {description}s")
        items = [self.child(i) for i in range(len(self.value))]
        for item in items:
            item.expect(kind, description)
        return items

    def source(self, syntax: Callable[[str, Location], Source]) -> Source:
        """A string parsed by `syntax` (`_expression`, `_script` or `Source.formula`)."""
        text = self.expect(str, "a string (an expression or script)")
        if not text.strip():
            raise self.error(f"`{self.dotted}` is empty")
        return syntax(text, self.location)


def _expression(text: str, where: Location) -> Source:
    source = Source.expression(text, where)
    _within_height(source.tree, text, where)
    return source


def _script(text: str, where: Location) -> Source:
    source = Source.script(text, where)
    _within_height(source.tree, text, where)
    return source


def _within_height(tree: script_ast.Node, text: str, where: Location) -> script_ast.Node:
    """`tree`, unless it is deeper than `MAX_EXPRESSION_HEIGHT` (an error at the innermost
    node past the limit)."""
    height: dict[int, int] = {}
    stack = [(tree, False)]
    while stack:
        node, expanded = stack.pop()
        below = script_ast.children(node)
        if not expanded:
            stack.append((node, True))
            stack.extend((child, False) for child in below)
            continue
        height[id(node)] = 1 + max((height[id(child)] for child in below), default=0)
        if height[id(node)] > MAX_EXPRESSION_HEIGHT:
            raise ScriptSyntaxError(
                f"expression more than {MAX_EXPRESSION_HEIGHT} operators deep", text,
                node.offset, where, hint="split it, e.g. into several leaf models")
    return tree


def _did_you_mean(word: str, choices: Iterable[str]) -> str:
    choices = tuple(choices)
    if len(choices) > MAX_SUGGESTION_CHOICES:
        return f"it is none of the {len(choices)} names allowed here"
    folded = {choice.lower(): choice for choice in choices}
    close = difflib.get_close_matches(word.lower(), folded, n=1, cutoff=0.6)
    if close:
        return f"did you mean `{folded[close[0]]}`?"
    return "expected one of: " + ", ".join(f"`{c}`" for c in choices)


# -- domains and values ----------------------------------------------------------------


def _domain(fields: dict[str, _Entry], owner: _Entry) -> Domain:
    """The domain written with `type`/`range`/`values`/`open`."""
    if "type" in fields:
        type_entry = fields["type"]
        kind = type_entry.expect(str, "a string")
        if kind not in ("bool", "int", "enum"):
            raise type_entry.error(f"unknown type `{kind}`",
                                   hint=_did_you_mean(kind, ("bool", "int", "enum")))
    elif "values" in fields:
        kind = "enum"
    elif "range" in fields:
        kind = "int"
    else:
        raise owner.error(f"`{owner.dotted}` needs a `type` (\"bool\", \"int\" or \"enum\")",
                          at_key=True)
    extra = {"bool": ("range", "values", "open"), "int": ("values", "open"),
             "enum": ("range",)}[kind]
    for key in extra:
        if key in fields:
            raise fields[key].error(f"`{key}` does not apply to type `{kind}`", at_key=True)
    if kind == "bool":
        return BoolDomain()
    if kind == "int":
        if "range" not in fields:
            raise owner.error(f"`{owner.dotted}` of type int needs `range = [low, high]`",
                              at_key=True)
        bounds = fields["range"].items_of(int, "integer")
        if len(bounds) != 2 or bounds[0].value > bounds[1].value:
            raise fields["range"].error("`range` must be `[low, high]` with low <= high")
        low, high = bounds[0].value, bounds[1].value
        if high - low + 1 > MAX_INT_DOMAIN:
            raise fields["range"].error(
                f"`range` has {high - low + 1} values, more than the {MAX_INT_DOMAIN} "
                "a domain may have",
                hint="a domain is an abstraction: keep only the values that matter "
                     "(e.g. battery levels 0..3, not percents)")
        return IntDomain(low, high)
    if "values" not in fields:
        raise owner.error(f"`{owner.dotted}` of type enum needs `values = [...]`",
                          at_key=True)
    if isinstance(fields["values"].value, list) and \
            len(fields["values"].value) > MAX_ENUM_VALUES:
        raise fields["values"].error(f"`values` lists {len(fields['values'].value)} values, "
                                     f"more than the {MAX_ENUM_VALUES} a domain may have")
    items = fields["values"].items_of(str, "string")
    values = tuple(item.value for item in items)
    if not values:
        raise fields["values"].error("`values` must list at least one string")
    seen: set[str] = set()
    for item in items:
        if item.value in seen:
            raise item.error(f"`{item.value}` is listed twice")
        seen.add(item.value)
    is_open = fields["open"].expect(bool, "true or false") if "open" in fields else True
    return EnumDomain(values, is_open)


def _value(entry: _Entry, domain: Domain) -> Value:
    """`entry`'s value, which must belong to `domain`."""
    value = entry.value
    if isinstance(domain, BoolDomain):
        return entry.expect(bool, "true or false")
    if isinstance(domain, IntDomain):
        entry.expect(int, "an integer")
        if not domain.low <= value <= domain.high:
            raise entry.error(f"{value} is outside the range [{domain.low}, {domain.high}]")
        return value
    entry.expect(str, "a string")
    if not domain.open and value not in domain.values:
        raise entry.error(f"`{value}` is not one of the values of this enum",
                          hint=_did_you_mean(value, domain.values))
    return value


# -- building the environment ----------------------------------------------------------


class _Builder:
    """Accumulates the merged contents of a spec and its imports."""

    def __init__(self, path: str):
        self.path = path
        self.tree: str | None = None
        self.main_tree: str | None = None
        self.tick_period: tuple[int, Location] | None = None
        self.blackboard: dict[str, Value] = {}
        self.blackboard_domains: dict[str, Domain] = {}
        self.sensors: dict[str, Sensor] = {}
        self.world: dict[str, WorldVariable] = {}
        self.leaves: dict[str, LeafModel] = {}
        self.custom_nodes: dict[str, CustomNode] = {}
        self.run_model = DEFAULT_RUN_MODEL
        self.assumptions: dict[str, Assumption] = {}
        self.properties: dict[str, PropertySpec] = {}
        self.defined: dict[tuple[str, str], Location] = {}
        self.assumption_uses: list[tuple[_Entry, str]] = []

    def add(self, spec_file: _File) -> None:
        top = _Entry(spec_file, ())
        sections: dict[str, Callable[[_Entry], None]] = {
            "tree": self._tree, "main_tree": self._main_tree,
            "tick_period_ms": self._tick_period, "sensors": self._sensors,
            "world": self._world, "leaves": self._leaves, "nodes": self._nodes,
            "blackboard": self._blackboard, "run": self._run,
            "assume": self._assume, "property": self._property,
        }
        for key, entry in top.table(TOP_LEVEL_KEYS, "a spec file").items():
            if key in sections:
                sections[key](entry)

    def build(self, files: tuple[str, ...]) -> Environment:
        for node_id, custom in self.custom_nodes.items():
            if node_id in self.leaves:
                raise InputError(f"`{node_id}` has both a leaf model and [nodes.{node_id}]",
                                 custom.location,
                                 hint=f"keep one: the leaf model is at "
                                      f"{self.leaves[node_id].location}")
        for item, name in self.assumption_uses:
            if name not in self.assumptions:
                raise item.error(f"unknown assumption `{name}`",
                                 hint=_did_you_mean(name, self.assumptions) if self.assumptions
                                 else "declare it under [assume.NAME]")
        return Environment(
            path=self.path, tree=self.tree, main_tree=self.main_tree,
            tick_period_ms=self.tick_period[0] if self.tick_period else DEFAULT_TICK_PERIOD_MS,
            blackboard=self.blackboard, blackboard_domains=self.blackboard_domains,
            sensors=self.sensors, world=self.world, leaves=self.leaves,
            assumptions=self.assumptions, properties=self.properties, files=files,
            custom_nodes=self.custom_nodes, run_model=self.run_model)

    def _define(self, section: str, name: str, entry: _Entry) -> None:
        """Record a definition; a second one anywhere is a conflict, except over a
        definition of a shipped library, which the importing spec may replace."""
        key = (section, name)
        if key in self.defined and not library.is_library_file(self.defined[key].file):
            raise entry.error(f"{section} `{name}` is defined twice", at_key=True,
                              hint=f"first defined at {self.defined[key]}")
        self.defined[key] = entry.key_location

    # -- top-level scalars -------------------------------------------------------------

    def _tree(self, entry: _Entry) -> None:
        self._define("setting", "tree", entry)
        relative = entry.expect(str, "a file name")
        self.tree = os.path.normpath(os.path.join(os.path.dirname(entry.file.path), relative))

    def _main_tree(self, entry: _Entry) -> None:
        self._define("setting", "main_tree", entry)
        self.main_tree = entry.expect(str, "a BehaviorTree ID")

    def _tick_period(self, entry: _Entry) -> None:
        period = entry.expect(int, "an integer (milliseconds)")
        if period <= 0:
            raise entry.error("`tick_period_ms` must be positive")
        if self.tick_period and self.tick_period[0] != period \
                and not library.is_library_file(self.tick_period[1].file):
            raise entry.error(f"`tick_period_ms` is {period} here but {self.tick_period[0]} "
                              f"at {self.tick_period[1]}", at_key=True)
        self.tick_period = (period, entry.key_location)

    # -- sections ----------------------------------------------------------------------

    def _sensors(self, section: _Entry) -> None:
        for name, entry in section.named_tables("sensor").items():
            self._define("sensor", name, entry)
            fields = entry.table(SENSOR_KEYS, f"sensor `{name}`")
            domain = _domain(fields, entry)
            initial = _value(fields["initial"], domain) if "initial" in fields else None
            constraint = None
            if "constraint" in fields and "change" in fields:
                raise fields["change"].error("give either `change` or `constraint`, not both",
                                             at_key=True)
            if "constraint" in fields:
                constraint = fields["constraint"].source(_expression)
            elif "change" in fields:
                change = fields["change"].expect(str, "a string")
                if change not in SENSOR_CHANGES:
                    raise fields["change"].error(f"unknown change rule `{change}`",
                                                 hint=_did_you_mean(change, SENSOR_CHANGES))
                if change == "stable":
                    constraint = Source.expression(f"sensor.{name} == prev(sensor.{name})",
                                                   fields["change"].location)
            self.sensors[name] = Sensor(name, domain, entry.key_location, initial, constraint)

    def _world(self, section: _Entry) -> None:
        for name, entry in section.named_tables("world variable").items():
            self._define("world variable", name, entry)
            fields = entry.table(WORLD_KEYS, f"world variable `{name}`")
            domain = _domain(fields, entry)
            initial = _value(entry.required("initial", "its value when the tree starts"),
                             domain)
            self.world[name] = WorldVariable(name, domain, initial, entry.key_location)

    def _blackboard(self, section: _Entry) -> None:
        section.expect(dict, "a table of blackboard entries")
        for key in section.value:
            entry = section.child(key)
            self._define("blackboard entry", key, entry)
            value = entry.value
            if isinstance(value, dict):
                fields = entry.table(BLACKBOARD_KEYS, f"blackboard entry `{key}`")
                domain = _domain(fields, entry)
                self.blackboard_domains[key] = domain
                if "initial" in fields:
                    self.blackboard[key] = _value(fields["initial"], domain)
            elif isinstance(value, bool):
                self.blackboard_domains[key] = BoolDomain()
                self.blackboard[key] = value
            elif isinstance(value, str):
                self.blackboard_domains[key] = EnumDomain((value,), open=True)
                self.blackboard[key] = value
            elif isinstance(value, int):
                raise entry.error(f"blackboard entry `{key}` is an integer: give its range",
                                  hint=f"{key} = {{ type = \"int\", range = [low, high], "
                                       f"initial = {value} }}")
            else:
                raise entry.error(f"blackboard entry `{key}` must be a string, a boolean "
                                  f"or a table, found {_type_name(value)}")

    def _leaves(self, section: _Entry) -> None:
        section.expect(dict, "a table of leaf models")
        for node_id in section.value:
            entry = section.child(node_id)
            self._define("leaf model", node_id, entry)
            self.leaves[node_id] = _leaf(node_id, entry)

    def _run(self, section: _Entry) -> None:
        fields = section.table(RUN_KEYS, "[run]")
        if "model" in fields:
            entry = fields["model"]
            self._define("setting", "run.model", entry)
            model = entry.expect(str, "a string")
            if model not in RUN_MODELS:
                raise entry.error(f"unknown run model `{model}`",
                                  hint=_did_you_mean(model, RUN_MODELS))
            self.run_model = model

    def _nodes(self, section: _Entry) -> None:
        section.expect(dict, "a table of node semantics")
        for node_id in section.value:
            entry = section.child(node_id)
            self._define("node semantics", node_id, entry)
            self.custom_nodes[node_id] = _custom_node(node_id, entry)

    def _assume(self, section: _Entry) -> None:
        for name, entry in section.named_tables("assumption").items():
            self._define("assumption", name, entry)
            _within_count(self.assumptions, "assumptions", entry)
            entry.table(ASSUME_KEYS, f"assumption `{name}`")
            formula = entry.required("formula", "an LTL formula").source(Source.formula)
            self.assumptions[name] = Assumption(name, formula, entry.key_location)

    def _property(self, section: _Entry) -> None:
        for name, entry in section.named_tables("property").items():
            self._define("property", name, entry)
            _within_count(self.properties, "properties", entry)
            fields = entry.table(PROPERTY_KEYS, f"property `{name}`")
            formula = entry.required("formula", "an LTL formula").source(Source.formula)
            sentence = fields["sentence"].expect(str, "a string") if "sentence" in fields else ""
            nodes = ()
            if "nodes" in fields:
                nodes = tuple(item.value for item in
                              fields["nodes"].items_of(str, "node name or path"))
            assumptions = None
            if "assumptions" in fields:
                items = fields["assumptions"].items_of(str, "assumption name")
                self.assumption_uses.extend((item, item.value) for item in items)
                assumptions = tuple(item.value for item in items)
            self.properties[name] = PropertySpec(name, sentence, formula, entry.key_location,
                                                 nodes, assumptions)


def _within_count(defined: dict, what: str, entry: _Entry) -> None:
    if len(defined) >= MAX_PROPERTIES:
        raise entry.error(f"more than {MAX_PROPERTIES} {what} in one spec", at_key=True,
                          hint="split them over several specs")


def _leaf(node_id: str, entry: _Entry) -> LeafModel:
    fields = entry.table(LEAF_KEYS, f"leaf model `{node_id}`")
    kind_entry = entry.required("kind", "condition, sync_action or async_action")
    kind = kind_entry.expect(str, "a string")
    if kind not in LEAF_KINDS:
        raise kind_entry.error(f"unknown leaf kind `{kind}`",
                               hint=_did_you_mean(kind, LEAF_KINDS))
    if kind != "async_action":
        for key in ("running", *ASYNC_EFFECTS):
            if key in fields:
                raise fields[key].error(f"`{key}` applies only to async actions; "
                                        f"`{node_id}` is a {kind}", at_key=True)
    outcomes = (_outcomes(fields["outcomes"], kind) if "outcomes" in fields
                else tuple(Outcome(status) for status in OUTCOME_STATUSES))
    running = None
    if kind == "async_action":
        running = _duration(fields["running"]) if "running" in fields else Duration(1, None)
    writes = _writes(fields["writes"]) if "writes" in fields else {}
    effects = {key: fields[key].source(_script)
               for key in (*ASYNC_EFFECTS, *COMPLETION_EFFECTS) if key in fields}
    description = (fields["description"].expect(str, "a string")
                   if "description" in fields else "")
    return LeafModel(node_id, kind, entry.key_location, outcomes, running, writes, effects,
                     description)


def _status(entry: _Entry, status: str, kind: str, at_key: bool = False) -> str:
    if status in OUTCOME_STATUSES:
        return status
    if status == "RUNNING":
        hint = ("an async action's RUNNING ticks are given by `running = [low, high]`"
                if kind == "async_action" else f"a {kind} completes in the tick it is ticked")
        raise entry.error("RUNNING is not an outcome", hint=hint, at_key=at_key)
    raise entry.error(f"unknown status `{status}`", at_key=at_key,
                      hint=_did_you_mean(status, OUTCOME_STATUSES))


def _outcomes(entry: _Entry, kind: str) -> tuple[Outcome, ...]:
    value = entry.value
    outcomes: list[Outcome] = []
    if isinstance(value, list):
        for item in entry.items_of(str, "status"):
            status = _status(item, item.value, kind)
            if any(o.status == status for o in outcomes):
                raise item.error(f"{status} is listed twice")
            outcomes.append(Outcome(status))
    elif isinstance(value, dict):
        for status in value:
            guard = entry.child(status)
            _status(guard, status, kind, at_key=True)
            if guard.value is True:
                outcomes.append(Outcome(status))
            elif isinstance(guard.value, str):
                outcomes.append(Outcome(status, guard.source(_expression)))
            else:
                raise guard.error(f"the guard of {status} must be an expression or `true`, "
                                  f"found {_type_name(guard.value)}",
                                  hint="leave the outcome out if it is never possible")
    else:
        raise entry.error("`outcomes` must be a list of statuses or a table "
                          f"{{ STATUS = \"when\" }}, found {_type_name(value)}")
    if not outcomes:
        raise entry.error("a leaf model needs at least one outcome")
    return tuple(outcomes)


def _duration(entry: _Entry) -> Duration:
    value = entry.value
    if value == "unbounded":
        return Duration(1, None)
    usage = 'write `[low, high]`, `[low, "inf"]` or `"unbounded"`'
    if not isinstance(value, list) or len(value) != 2:
        raise entry.error("`running` must be a range of ticks", hint=usage)
    low = entry.child(0).expect(int, "an integer")
    high_entry = entry.child(1)
    high = None if high_entry.value == "inf" else high_entry.expect(int, 'an integer or "inf"')
    if low < 0 or (high is not None and high < low):
        raise entry.error("`running` must be `[low, high]` with 0 <= low <= high", hint=usage)
    return Duration(low, high)


def _writes(entry: _Entry) -> dict[str, Source | None]:
    value = entry.value
    if isinstance(value, list):
        return {item.value: None for item in entry.items_of(str, "port name")}
    if isinstance(value, dict):
        return {port: entry.child(port).source(_expression) for port in value}
    raise entry.error("`writes` must be a list of ports or a table { PORT = \"value\" }, "
                      f"found {_type_name(value)}")


def _custom_node(node_id: str, entry: _Entry) -> CustomNode:
    """`[nodes.NODE_ID]`: `behaves_as` a builtin or pack node (with `ports` mapping this
    node's ports to that node's), or `havoc = true`."""
    fields = entry.table(NODE_KEYS, f"node `{node_id}`")
    if nodes.builtin(node_id, 4) is not None or nodes.builtin(node_id, 3) is not None:
        raise entry.error(f"`{node_id}` is a BehaviorTree.CPP builtin; its semantics are "
                          "BT.CPP's", at_key=True,
                          hint="[nodes.ID] describes a node kind of your own")
    kind = None
    if "kind" in fields:
        kind = fields["kind"].expect(str, "a string")
        if kind not in NODE_KINDS:
            raise fields["kind"].error(f"unknown node kind `{kind}`",
                                       hint=_did_you_mean(kind, NODE_KINDS))
    description = (fields["description"].expect(str, "a string")
                   if "description" in fields else "")
    if "havoc" in fields:
        return _havoc_node(node_id, entry, fields, kind, description)
    if "behaves_as" not in fields:
        raise entry.error(f"[nodes.{node_id}] needs `behaves_as = \"NODE\"` or "
                          "`havoc = true`", at_key=True,
                          hint="behaves_as names a BT.CPP or Nav2 node whose semantics "
                               "this node has")
    target_entry = fields["behaves_as"]
    target = target_entry.expect(str, "a node ID")
    entries = nodes.behaviour_targets(target)
    if not entries:
        raise target_entry.error(f"`{target}` is no builtin or pack node btverify models",
                                 hint=_did_you_mean(target, nodes.behaviour_names()))
    target_kind = entries[0].kind
    if kind is not None and NODE_KINDS[kind] is not target_kind:
        raise target_entry.error(f"`{target}` is a {target_kind.value.lower()}, but "
                                 f"[nodes.{node_id}] says kind = \"{kind}\"",
                                 hint="behave as a node of the same kind")
    ports = _port_mapping(fields["ports"], target, entries) if "ports" in fields else {}
    return CustomNode(node_id, entry.key_location, target, ports, False, kind, description)


def _havoc_node(node_id: str, entry: _Entry, fields: dict[str, _Entry], kind: str | None,
                description: str) -> CustomNode:
    if fields["havoc"].expect(bool, "true") is not True:
        raise fields["havoc"].error("`havoc = false` says nothing",
                                    hint="give `behaves_as`, or leave the entry out")
    for key in ("behaves_as", "ports"):
        if key in fields:
            raise fields[key].error(f"`{key}` does not go with `havoc = true`", at_key=True,
                                    hint="a havoc node has no other node's semantics")
    return CustomNode(node_id, entry.key_location, None, {}, True, kind, description)


def _port_mapping(entry: _Entry, target: str, entries) -> dict[str, str]:
    """`ports = { THIS_NODE_PORT = "TARGET_PORT" }`, each target port once and a port of
    the target (in some version of it)."""
    entry.expect(dict, "a table { THIS_NODE_PORT = \"TARGET_PORT\" }")
    known = sorted({port.name for node_type in entries for port in node_type.ports})
    mapping: dict[str, str] = {}
    for name in entry.value:
        item = entry.child(name)
        theirs = item.expect(str, f"a port name of {target}")
        if theirs not in known:
            raise item.error(f"`{target}` has no port `{theirs}`",
                             hint=_did_you_mean(theirs, known) if known
                             else f"{target} has no ports")
        if theirs in mapping.values():
            raise item.error(f"port `{theirs}` of {target} is mapped twice")
        mapping[name] = theirs
    return mapping
