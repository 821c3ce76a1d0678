"""Scripts, ports and the blackboard, evaluated symbolically.

`ScriptCompiler` translates the AST of `btverify.script` (BT.CPP scripts, leaf-model
`when`/`writes` expressions and effects) into IR expressions over the symbolic store of a
`TickContext`, and resolves blackboard keys through SubTree remapping.

Abstraction (DESIGN.md): every blackboard entry, world variable and sensor has a finite
domain from the spec: Bool, a bounded Int, or an Enum of strings (plus "<other>", standing
for every other string, when the domain is open). A string literal is typed by what it
meets: compared with or stored into an enum it is that enum's constant ("<other>" if it
is not listed), into an int it is parsed. Strings built by `..` and by a choice
between strings are `btverify.compiler.strings.Strings`. Values of two string domains
meet string by string (`btverify.compiler.strings`): `<other>` of one domain is known
not to be a string that domain lists, and nothing more; where that does not decide an
equality, or which value of the destination a stored string is, an input decides it.
Storing an integer outside its range, or a string a closed domain does not list, is
reported (`TickContext.error`, kind "range": a limit of the abstraction, not an error
of BT.CPP) and leaves the entry unchanged. What the abstraction cannot express (reals,
`/`, `..` of a number, bitwise operators) is an `InputError` at the script's location.

Blackboard keys: `@key` is the root's `key`; inside a SubTree a key follows the
instance's remapping (`port="{key}"` links to the parent, `_autoremap` shares keys not
starting with `_`, a literal remapping is a string constant), else it is local to the
SubTree. Entry variables are `bb.<key>` (root) and `bb.<scope>.<key>`; whether an entry
exists and holds a value, and reading one that does not (a run-time error), is
`btverify.compiler.entries`.

Sensors are read through `read_sensor`, which records the guard under which each sensor
is read in this tick; the compiler turns that into the sensor input's guard.

Pre- and post-condition attributes (`_failureIf` ... `_post`, docs/semantics/SEMANTICS.md §5) are the
`Conditions` wrapper around a node's `tick()`.
"""

from __future__ import annotations

import math
from contextlib import contextmanager
from dataclasses import dataclass

from btverify.compiler.context import TickContext
from btverify.convert import cases_match, stod, stoi
from btverify.compiler.domains import OTHER, domain_sort, value_of
from btverify.compiler.literals import check_port_literals
from btverify.compiler.parsed import ParsedScripts
from btverify.compiler.stores import Stores
from btverify.compiler.strings import (
    OUTSIDE, Strings, cases_of, choice, concat, equal_texts, listed, stored_candidates,
)
from btverify.compiler.dynamic import (
    nonzero, string_number_compared, strings_ordered, truth,
)
from btverify.compiler.entries import (
    HELD, Entries, EntryKey, entries_created_by_ports,
)
from btverify.document import Location
from btverify.errors import InputError
from btverify.executor import manifest_of
from btverify.instance import Instance, InstanceTree
from btverify.ir.expr import BOOL, BoolSort, EnumSort, Expr, IntSort, Sort
from btverify.pointer import pointer_key, remapped_key
from btverify.script import ast
from btverify.spec.model import Environment, Source

__all__ = ["OTHER", "ScriptCompiler", "Text", "domain_sort", "value_of"]


@dataclass(frozen=True)
class Text:
    """A string literal whose sort is not known yet."""

    text: str


def integer_spellings(case_text: str) -> set[int]:
    """The integers whose decimal text may match `case_text` in a Switch: its `stoi`
    value and the integers next to its `stod` value."""
    found = set()
    if stoi(case_text) is not None:
        found.add(stoi(case_text))
    real = stod(case_text)
    if real is not None and math.isfinite(real):
        found.update({math.floor(real), math.ceil(real)})
    return found


def numeric_text(text: str) -> bool:
    """Whether a Switch reads `text` as a number (then other strings may match it)."""
    return stoi(text) is not None or stod(text) is not None


def _location(base: Location | None, text: str, offset: int) -> Location | None:
    if base is None:
        return None
    before = text[:offset]
    line = before.count("\n")
    column = offset - (before.rfind("\n") + 1) if line else base.column + offset
    return Location(base.file, base.line + line, column)


class ScriptCompiler:
    """Symbolic scripts for one compilation (one tree, one environment)."""

    def __init__(self, c: TickContext, tree: InstanceTree, env: Environment,
                 parsed: ParsedScripts):
        check_port_literals(tree)
        self.c = c
        self.tree = tree
        self.env = env
        self.sensor_reads: dict[str, Expr] = {}
        self.subtrees = {inst.uid: inst for inst in tree.nodes if inst.remapping is not None}
        self.parsed = parsed
        self._conditions: dict[int, Expr] = {}  # id of a Ternary node -> its condition
        self.previous = None  # sensor name -> Expr of its previous sample, in constraints
        self.ports_of: Instance | None = None  # the leaf whose `port.x` a model script reads
        removable = {target for inst in tree.nodes if inst.id == "UnsetBlackboard"
                     and (target := self.local_entry(inst, inst.node.port("key") or ""))}
        clearable = {target for inst in tree.nodes if inst.id == "SetBlackboard"
                     and isinstance(target := self.target(inst, inst.node.port("output_key")
                                                          or ""), tuple)}
        port_types = frozenset(self._output_types(tree))
        self.entries = Entries(
            c, env, entries_created_by_ports(tree.nodes, self.resolve, self.port_type),
            removable, clearable, port_types)
        self.stores = Stores(self)

    def _output_types(self, tree: InstanceTree):
        """The declared C++ types of the output and inout ports the tree uses."""
        for inst in tree.nodes:
            manifest = manifest_of(tree.document, inst)
            for port, _ in inst.node.ports:
                info = manifest.get(port) if manifest is not None else None
                if info is not None and info.type is not None and info.direction != "input":
                    yield info.type

    def port_type(self, inst: Instance, port: str) -> str | None:
        """The C++ type BT.CPP gives port `port` of `inst`, None when untyped: the ports
        the executor builds the node with (`btverify.executor.manifest_of`: its node
        type of the registry, BT.CPP builtin or pack, else the document's model)."""
        manifest = manifest_of(self.tree.document, inst)
        info = manifest.get(port) if manifest is not None else None
        return info.type if info is not None else None

    # ---- names
    def resolve(self, scope: int, key: str, root: bool, where: Location | None):
        """The entry (scope, key) a key of `scope` stands for, or a `Text` literal."""
        if root:
            return 0, key
        while scope != 0:
            sub = self.subtrees.get(scope)
            if sub is None:
                break
            remap = sub.remapping
            links = dict(remap.links)
            literals = dict(remap.literals)
            if key in links:
                key, scope = links[key], sub.scope
            elif key in literals:
                return Text(literals[key])
            elif remap.autoremap and not key.startswith("_"):
                scope = sub.scope
            else:
                break
        return scope, key

    def local_entry(self, inst: Instance, key: str) -> EntryKey | None:
        """The entry `Blackboard::unset(key)` removes from the scope of `inst`: only a
        local one (BT.CPP's unset follows neither remapping nor `@`), None otherwise."""
        if key.startswith("@") or pointer_key(key) is not None:
            return None
        target = self.resolve(inst.scope, key, False, inst.node.location)
        if isinstance(target, Text):
            raise InputError(f"UnsetBlackboard of \"{key}\", which this SubTree remaps "
                             "to a literal, is not supported by the verifier",
                             inst.node.location, hint="remap the key to an entry instead")
        return target if target == (inst.scope, key) else None

    def is_local(self, inst: Instance, key_text: str, entry: EntryKey) -> bool:
        """Whether the key a port of `inst` names is in the node's own scope (BT.CPP's
        `set` finds it in its local storage) rather than reached through remapping."""
        key = pointer_key(key_text) or key_text.strip()
        return key.startswith("@") or entry == (inst.scope, key)

    def written_type(self, inst: Instance, port: str, value) -> str:
        """The C++ type `setOutput` of port `port` of `inst` writes `value` with: the
        port's declared type when it has one (the executor's `set_output`), else the
        value's (`cpp_type_of`)."""
        return self.port_type(inst, port) or self.cpp_type_of(value)

    def cpp_type_of(self, value) -> str:
        """The C++ type `set_output` writes a leaf model's value with (a Python bool,
        int or str in the executor)."""
        if self.is_string(value):
            return "std::string"
        return "bool" if isinstance(value.sort, BoolSort) else "int"

    def is_string(self, value) -> bool:
        return cases_of(self.c.m, value) is not None

    def target(self, inst: Instance, key_text: str):
        """The entry a key written in a port of `inst` names (`{key}`, `@key` or bare),
        or a `Text` for a key remapped to a literal."""
        key = pointer_key(key_text) or key_text.strip()
        return self.resolve(inst.scope, key.lstrip("@"), key.startswith("@"),
                            inst.node.location)

    def read_name(self, scope: int, name: ast.Name, g: Expr, where: Location | None):
        key = name.key
        if key.startswith("sensor."):
            return self.read_sensor(key[len("sensor."):], g, where)
        if key.startswith("world."):
            return self.c.get(self.world(key[len("world."):], where))
        if key.startswith("port."):
            return self.read_port(key[len("port."):], g, where)
        target = self.resolve(scope, key, name.root, where)
        if isinstance(target, Text):
            return target
        return self.entries.read(target, g, where)

    @contextmanager
    def leaf_ports(self, inst: Instance):
        """Within: `port.x` reads the ports of `inst`."""
        outer, self.ports_of = self.ports_of, inst
        try:
            yield
        finally:
            self.ports_of = outer

    def read_port(self, port: str, g: Expr, where: Location | None):
        """`port.x` in a leaf model's script: the value of input port `x` of the leaf
        (`ports_of`), a literal string as a `Text`, a `{key}` as that entry of the leaf's
        scope is read by a script (a run-time error when it holds no value)."""
        inst = self.ports_of
        if inst is None:
            raise InputError(f"port.{port}: only a leaf model's scripts read ports", where)
        text = inst.node.port(port)
        if text is None:
            raise InputError(f"port.{port}: {inst.path} has no port \"{port}\"", where,
                             hint=f"its ports: {', '.join(p for p, _ in inst.node.ports) or 'none'}")
        key = remapped_key(port, text)
        if key is None:
            return Text(text)
        target = self.resolve(inst.scope, key.lstrip("@"), key.startswith("@"), where)
        if isinstance(target, Text):
            return target
        return self.entries.read(target, g, where)

    def world(self, name: str, where: Location | None) -> str:
        if name not in self.env.world:
            raise InputError(f"unknown world variable \"{name}\"", where,
                             hint=f"declared: {', '.join(sorted(self.env.world)) or 'none'}")
        return f"world.{name}"

    def read_sensor(self, name: str, g: Expr, where: Location | None) -> Expr:
        sensor = self.env.sensors.get(name)
        if sensor is None:
            raise InputError(f"unknown sensor \"{name}\"", where,
                             hint=f"declared: {', '.join(sorted(self.env.sensors)) or 'none'}")
        m = self.c.m
        self.sensor_reads[name] = m.or_(self.sensor_reads.get(name, m.FALSE), g)
        return m.var(f"sensor.{name}", domain_sort(f"sensor.{name}", sensor.domain))

    # ---- ports
    def port_reading(self, inst: Instance, text: str) -> tuple[object, Expr]:
        """`getInput` of a port of `inst`: its value (`Text` for a literal) and when it
        can be read (a `{key}` entry that holds a value). Never an error: the caller
        decides what an unreadable port means."""
        key = pointer_key(text)
        if key is None:
            return Text(text), self.c.m.TRUE
        target = self.resolve(inst.scope, key.lstrip("@"), key.startswith("@"),
                              inst.node.location)
        if isinstance(target, Text):
            return target, self.c.m.TRUE
        var = self.entries.variable(target, inst.node.location)
        return self.c.get(var.value), self.entries.is_(target, "set")

    def port_entry(self, inst: Instance, text: str) -> EntryKey | None:
        """The entry an output port `{key}` writes, None for a literal."""
        key = pointer_key(text)
        if key is None:
            return None
        target = self.resolve(inst.scope, key.lstrip("@"), key.startswith("@"),
                              inst.node.location)
        if isinstance(target, Text):
            return None
        self.entries.variable(target, inst.node.location)
        return target

    def matches(self, value, case_text: str, g: Expr, where: Location | None) -> Expr:
        """Switch matching (under `g`) of a port value against `case_i`: BT.CPP's
        `CheckStringEquality` (`btverify.convert.cases_match`) of the value as the
        string port reads it. `<other>` of an open domain stands for strings that may
        match the case (one equal to it if it is not listed, and every spelling of its
        number): an input decides."""
        m = self.c.m
        if isinstance(value, Text):
            return m.const(cases_match(value.text, case_text))
        if isinstance(value.sort, BoolSort):
            return m.ite(value, m.const(cases_match("1", case_text)),
                         m.const(cases_match("0", case_text)))
        if isinstance(value.sort, IntSort):
            hits = [v for v in integer_spellings(case_text)
                    if value.sort.low <= v <= value.sort.high and cases_match(str(v), case_text)]
            return m.or_(*(m.eq(value, m.const(v)) for v in hits))
        sort = value.sort
        hits = [m.eq(value, m.const(v, sort)) for v in listed(sort) if cases_match(v, case_text)]
        if OTHER in sort.values_ and (numeric_text(case_text) or case_text not in listed(sort)):
            hits.append(self.unknown_equality(value, f"a string matching case '{case_text}'",
                                              g, where))
        return m.or_(*hits)

    # ---- coercion
    def coerce(self, value, sort: Sort, where: Location | None) -> Expr:
        """`value` as a value of `sort` where no string leaves a domain: a literal the
        enum `sort` can hold, a number or truth value converted (a string domain into
        another is `stored`)."""
        m = self.c.m
        if isinstance(value, Text):
            if isinstance(sort, EnumSort) and (value.text in listed(sort)
                                               or OTHER in sort.values_):
                return m.const(value_of(sort, value.text), sort)
            if isinstance(sort, BoolSort):
                text = value.text.strip().lower()
                if text in ("true", "1", "false", "0"):
                    return m.const(text in ("true", "1"))
            if isinstance(sort, IntSort):
                try:
                    return m.const(int(float(value.text.strip())))
                except ValueError:
                    pass
            raise InputError(f"the string '{value.text}' cannot be a value of {sort}", where)
        if isinstance(sort, BoolSort) and isinstance(value.sort, IntSort):
            return m.not_(m.eq(value, m.const(0)))
        if isinstance(sort, IntSort) and isinstance(value.sort, BoolSort):
            return m.ite(value, m.const(1), m.const(0))
        if isinstance(value, Strings) or (isinstance(sort, EnumSort) and value.sort != sort):
            shown = "a string built by a script" if isinstance(value, Strings) \
                else f"a value of {value.sort}"
            raise InputError(f"{shown} cannot be a value of {sort} here", where)
        return value

    def stored(self, value, sort: Sort, g: Expr, where: Location | None) -> tuple[Expr, Expr]:
        """`value` as a value of `sort` when stored under `g`, and the condition under
        which it fits the domain: an integer in range (0 or 1 for a bool entry, which
        BT.CPP lets hold any integer), a string the domain holds (an open domain holds
        every string, a closed one those it lists)."""
        m = self.c.m
        if isinstance(sort, EnumSort):
            if isinstance(value, Expr) and value.sort == sort:
                return value, m.TRUE
            cases = cases_of(m, value)
            if cases is None:
                raise InputError(f"a value of {value.sort} cannot be stored in {sort}", where)
            return self.stored_strings(cases, sort, g)
        if isinstance(sort, BoolSort) and isinstance(value, Expr) \
                and isinstance(value.sort, IntSort):
            return m.eq(value, m.const(1)), m.or_(m.eq(value, m.const(0)),
                                                  m.eq(value, m.const(1)))
        stored = self.coerce(value, sort, where)
        return stored, m.in_range(stored, sort) if isinstance(sort, IntSort) else m.TRUE

    def stored_strings(self, cases, sort: EnumSort, g: Expr) -> tuple[Expr, Expr]:
        """String cases stored under `g` into the enum `sort`: each string as the value
        of `sort` it is, where the abstraction lost it (`<other>` of another domain, a
        string built from one) any value it may be (an input read in that case), and
        the condition under which it fits `sort`."""
        m = self.c.m
        values, fits = [], []
        for condition, text in cases:
            candidates = stored_candidates(text, sort)
            held = [v for v in candidates if v != OUTSIDE]
            guard = m.and_(g, condition)
            if len(candidates) == 1 or guard.is_false:
                value = m.const(held[0] if held else sort.values_[0], sort)
                fit = m.const(bool(held)) if len(candidates) == 1 else m.TRUE
            else:
                choice_sort = sort if tuple(candidates) == sort.values_ else \
                    EnumSort(f"{sort.name} (a string stored from <other>)", candidates)
                var = self.c.input("unknown", choice_sort, "which string the <other> "
                                   f"stored into {sort.name} is", guard)
                if choice_sort == sort:
                    value, fit = var, m.TRUE
                else:
                    value = m.ite_chain([(m.eq(var, m.const(v, choice_sort)), m.const(v, sort))
                                         for v in held[:-1]],
                                        m.const(held[-1] if held else sort.values_[0], sort))
                    fit = m.not_(m.eq(var, m.const(OUTSIDE, choice_sort))) \
                        if OUTSIDE in candidates else m.TRUE
            values.append((condition, value))
            fits.append((condition, fit))
        if not values:
            return m.const(sort.values_[0], sort), m.TRUE
        return (m.ite_chain(values[:-1], values[-1][1]), m.ite_chain(fits[:-1], fits[-1][1]))

    def leaves_domain(self, name: str, sort: Sort) -> str:
        """The message of a value `name` (an integer or a string) cannot hold."""
        if isinstance(sort, IntSort):
            return f"{name} leaves its range {sort.low}..{sort.high}"
        if isinstance(sort, BoolSort):
            return f"{name} would hold an integer other than 0 or 1 (its domain is bool)"
        return (f"{name} would hold a string its closed domain does not list "
                f"({', '.join(listed(sort))})")

    def assign(self, entry: EntryKey, value, g: Expr, where: Location | None) -> Expr:
        """Store `value` into `entry` under `g`. A value outside the entry's domain (an
        integer out of range, a string a closed domain does not list) is reported (an
        error of the abstraction, not of BT.CPP) and leaves it unchanged."""
        m = self.c.m
        var = self.entries.variable(entry, where)
        stored, fits = self.stored(value, var.sort, g, where)
        if not fits.is_true:
            self.c.error(self.leaves_domain(var.value, var.sort), m.and_(g, m.not_(fits)),
                         where, kind="range", variable=var.value)
        self.entries.write(entry, stored, m.and_(g, fits))
        return stored

    # ---- expressions
    def parse(self, text: str, where: Location | None, statements: bool):
        return self.parsed.parse(text, where, statements)

    def run(self, scope: int, text: str, g: Expr, where: Location | None):
        """Run a script of the tree under `g`; returns the value of its last statement."""
        return self.run_program(scope, self.parse(text, where, statements=True), g, text,
                                where)

    def run_source(self, scope: int, source: Source, g: Expr):
        """Run a spec script (parsed by the spec loader) under `g`."""
        return self.run_program(scope, source.tree, g, source.text, source.location)

    def run_program(self, scope: int, program, g: Expr, text: str, where: Location | None):
        """Run the parsed script `program` (of `text`) under `g`; returns the value of
        its last statement."""
        value = self.c.m.TRUE
        for statement in program.statements:
            value = self.expr(scope, statement, g, text, where)
        return value

    def run_condition(self, inst: Instance, text: str, g: Expr) -> Expr:
        """A script as a condition: its last statement's value, `cast<bool>()`."""
        where = inst.node.location
        program = self.parse(text, where, statements=True)
        value = self.run(inst.scope, text, g, where)
        last = program.statements[-1] if program.statements else None
        return self.truth(inst.scope, last, value, g, where)

    def condition(self, scope: int, text: str, g: Expr, where: Location | None) -> Expr:
        tree = self.parse(text, where, statements=False)
        return self.truth(scope, tree, self.expr(scope, tree, g, text, where), g, where)

    def condition_source(self, scope: int, source: Source, g: Expr) -> Expr:
        """A spec expression (parsed by the spec loader) as a condition under `g`."""
        tree, where = source.tree, source.location
        return self.truth(scope, tree, self.expr(scope, tree, g, source.text, where), g, where)

    def truth(self, scope: int, node, value, g: Expr, where: Location | None) -> Expr:
        """`cast<bool>()` of the value of `node` (`btverify.compiler.dynamic.truth`)."""
        cases = cases_of(self.c.m, value)
        held = None if cases is not None or node is None else self.held_type(scope, node)
        return truth(self.c, value, held, g, where, cases)

    def held_type(self, scope: int, node) -> Expr | None:
        """The C++ type (sort `HELD`) of the value of `node` as BT.CPP types it: an
        integer literal is a `long`, `true`/`false` an `int`, operator results are
        doubles, a name has its entry's type; None where it is a double."""
        m = self.c.m
        if isinstance(node, ast.Literal):
            if isinstance(node.value, str):
                return m.const("std::string", HELD)
            return m.const("int" if isinstance(node.value, bool) else "long", HELD)
        if isinstance(node, ast.Name):
            key = node.key
            if key.split(".")[0] in ("sensor", "world", "port"):
                return m.const("int", HELD)
            target = self.resolve(scope, key, node.root, None)
            return m.const("std::string", HELD) if isinstance(target, Text) \
                else self.entries.held(target)
        if isinstance(node, ast.Assign) and isinstance(node.target, ast.Name) \
                and node.target.key.split(".")[0] not in ("sensor", "world"):
            target = self.resolve(scope, node.target.key, node.target.root, None)
            return None if isinstance(target, Text) else self.entries.held(target)
        if isinstance(node, ast.Ternary) and id(node) in self._conditions:
            then, other = self.held_type(scope, node.then), self.held_type(scope, node.otherwise)
            if then is None and other is None:
                return None
            double = m.const("double", HELD)
            return m.ite(self._conditions[id(node)], then or double, other or double)
        return None

    def value(self, scope: int, text: str, g: Expr, where: Location | None):
        return self.expr(scope, self.parse(text, where, statements=False), g, text, where)

    def value_source(self, scope: int, source: Source, g: Expr):
        """The value of a spec expression (parsed by the spec loader) under `g`."""
        return self.expr(scope, source.tree, g, source.text, source.location)

    def expr(self, scope: int, node, g: Expr, text: str, where: Location | None):
        m = self.c.m
        at = _location(where, text, getattr(node, "offset", 0))
        if isinstance(node, ast.Literal):
            if isinstance(node.value, bool):
                return m.const(node.value)
            if isinstance(node.value, int):
                return m.const(node.value)
            if isinstance(node.value, str):
                return Text(node.value)
            raise InputError(f"real numbers ({node.value}) are not supported by the verifier",
                             at, hint="use integers in scripts and leaf models")
        if isinstance(node, ast.Name):
            return self.read_name(scope, node, g, at)
        if isinstance(node, ast.Unary):
            operand = self.expr(scope, node.operand, g, text, where)
            if node.op == "!":
                if cases_of(m, operand) is not None:
                    self.c.error("Invalid operator for std::string", g, at)
                    return m.FALSE
                return m.not_(nonzero(self.c, operand, g, at))
            if node.op == "-":
                return m.neg(self.coerce(operand, IntSort(0, 0), at))
            raise InputError(f"operator {node.op} is not supported by the verifier", at)
        if isinstance(node, ast.Binary):
            left = self.expr(scope, node.left, g, text, where)
            if node.op in ("&&", "||"):
                right = self.expr(scope, node.right, g, text, where)
                pair = (self.logic_operand(scope, node.left, left, g, at),
                        self.logic_operand(scope, node.right, right, g, at))
                return m.and_(*pair) if node.op == "&&" else m.or_(*pair)
            right = self.expr(scope, node.right, g, text, where)
            if node.op == "..":
                return concat(m, self.string_cases(left, at), self.string_cases(right, at))
            if node.op in ("+", "-", "*"):
                a, b = self.int_operand(left, at), self.int_operand(right, at)
                return {"+": m.add, "-": m.sub, "*": m.mul}[node.op](a, b)
            raise InputError(f"operator {node.op} is not supported by the verifier", at,
                             hint="the verifier handles + - * on bounded integers")
        if isinstance(node, ast.Comparison):
            operands = [self.expr(scope, o, g, text, where) for o in node.operands]
            return m.and_(*(self.compare(op, a, b, g, at)
                            for op, a, b in zip(node.ops, operands, operands[1:])))
        if isinstance(node, ast.Ternary):
            tested = self.expr(scope, node.condition, g, text, where)
            cond = nonzero(self.c, tested, g, at, cases_of(m, tested))
            self._conditions[id(node)] = cond
            then = self.expr(scope, node.then, m.and_(g, cond), text, where)
            other = self.expr(scope, node.otherwise, m.and_(g, m.not_(cond)), text, where)
            strings = (cases_of(m, then), cases_of(m, other))
            one_sort = all(isinstance(v, Expr) for v in (then, other)) \
                and then.sort == other.sort
            if None not in strings and not one_sort:
                return choice(m, cond, *strings)
            then, other = self.unify(then, other, at)
            return m.ite(cond, then, other)
        if isinstance(node, ast.Assign):
            return self.assignment(scope, node, g, text, where, at)
        if isinstance(node, ast.Call) and node.name == "prev" and self.previous is not None:
            if len(node.args) == 1 and isinstance(node.args[0], ast.Name) \
                    and node.args[0].key.startswith("sensor."):
                return self.previous(node.args[0].key[len("sensor."):], at)
            raise InputError("prev() takes one sensor: prev(sensor.x)", at)
        raise InputError("this expression is not supported by the verifier here", at)

    def logic_operand(self, scope: int, node, value, g: Expr, where: Location | None) -> Expr:
        """An operand of `&&` / `||`: a string is "Operation not permitted", a number
        must be castable to bool (`truth`, with the operators' own message)."""
        m = self.c.m
        if cases_of(m, value) is not None:
            self.c.error("Operation not permitted", g, where)
            return m.FALSE
        return truth(self.c, value, self.held_type(scope, node), g, where,
                     refused="Logic operators are not allowed if one of the operands is "
                             "not castable to bool")

    def string_cases(self, value, where: Location | None):
        cases = cases_of(self.c.m, value)
        if cases is None:
            raise InputError("the verifier concatenates strings only", where,
                             hint="both operands of .. must be strings")
        return cases

    def int_operand(self, value, where: Location | None) -> Expr:
        if isinstance(value, Text) or not isinstance(value.sort, IntSort):
            return self.coerce(value, IntSort(0, 0), where)
        return value

    def unify(self, a, b, where: Location | None) -> tuple[Expr, Expr]:
        if isinstance(a, Text) and isinstance(b, Text):
            raise InputError("a choice between two strings needs a typed context", where)
        if isinstance(a, Text):
            return self.coerce(a, b.sort, where), b
        if isinstance(b, Text):
            return a, self.coerce(b, a.sort, where)
        if isinstance(a.sort, IntSort) or isinstance(b.sort, IntSort):
            return self.int_operand(a, where), self.int_operand(b, where)
        return a, b

    def compare(self, op: str, a, b, g: Expr, where: Location | None) -> Expr:
        """`a op b` read under `g`. Two strings are equal when their abstract values are
        equal and listed; where `<other>` meets a string it may stand for (an unlisted
        constant, or another `<other>`), equality is unknown: an input decides it. Two
        strings are ordered as strings, a string and a number as doubles
        (`btverify.compiler.dynamic`)."""
        m = self.c.m
        a_cases, b_cases = cases_of(m, a), cases_of(m, b)
        if (a_cases is None) != (b_cases is None):
            return string_number_compared(self.c, op, a_cases or b_cases,
                                          b if a_cases is not None else a,
                                          a_cases is not None, g, where)
        if a_cases is not None and op not in ("==", "!="):
            return strings_ordered(self.c, op, a_cases, b_cases, g, where)
        if isinstance(a, Text) and isinstance(b, Text):
            return m.const((a.text == b.text) == (op == "=="))
        two_domains = all(isinstance(v, Expr) and isinstance(v.sort, EnumSort)
                          for v in (a, b)) and a.sort != b.sort
        if isinstance(a, Strings) or isinstance(b, Strings) or two_domains:
            same = self.strings_equal(self.string_cases(a, where),
                                      self.string_cases(b, where), g, where)
            return same if op == "==" else m.not_(same)
        if op in ("==", "!="):
            if isinstance(a, Text) or isinstance(b, Text):
                typed, text = (a, b) if isinstance(b, Text) else (b, a)
                if isinstance(typed.sort, EnumSort) and text.text not in typed.sort.values_:
                    same = m.FALSE
                    if OTHER in typed.sort.values_:
                        same = self.unknown_equality(typed, f"'{text.text}'", g, where)
                    return same if op == "==" else m.not_(same)
            a, b = self.unify(a, b, where)
            same = m.eq(a, b)
            if isinstance(a.sort, EnumSort) and OTHER in a.sort.values_:
                listed = m.not_(m.eq(a, m.const(OTHER, a.sort)))
                same = m.and_(same, m.or_(listed,
                                          self.unknown_equality(a, "another <other>", g, where)))
            return same if op == "==" else m.not_(same)
        a, b = self.int_operand(a, where), self.int_operand(b, where)
        return {"<": m.lt, "<=": m.le, ">": m.gt, ">=": m.ge}[op](a, b)

    def strings_equal(self, a, b, g: Expr, where: Location | None) -> Expr:
        """Equality of two string case splits; where the abstraction cannot tell
        (`equal_texts`), an input."""
        m = self.c.m
        line = f" at line {where.line}" if where is not None else ""
        equal = []
        for ca, ta in a:
            for cb, tb in b:
                both = m.and_(ca, cb)
                if both.is_false:
                    continue
                known = equal_texts(ta, tb)
                if known is not None:
                    equal.append(m.and_(both, m.const(known)))
                else:
                    unknown = self.c.input("unknown", BOOL, "whether a string the "
                                           f"abstraction lost is equal{line}", m.and_(g, both))
                    equal.append(m.and_(both, unknown))
        return m.or_(*equal)

    def unknown_equality(self, value: Expr, what: str, g: Expr, where: Location | None) -> Expr:
        """Bool: `value` is `<other>` and the string it stands for equals `what`, which
        the abstraction does not know: an input (`unknown.<n>`) read when `value` is
        `<other>` under `g`."""
        m = self.c.m
        other = m.eq(value, m.const(OTHER, value.sort))
        if m.and_(g, other).is_false:
            return m.FALSE
        line = f" at line {where.line}" if where is not None else ""
        unknown = self.c.input("unknown", BOOL, f"whether the <other> string equals {what}{line}",
                               m.and_(g, other))
        return m.and_(other, unknown)

    def assignment(self, scope: int, node: ast.Assign, g: Expr, text: str,
                   where: Location | None, at: Location | None):
        """`x := v` creates the entry; `x = v` needs it to exist; `x += v` (and `-=`,
        `*=`) needs a value in it (BT.CPP script_parser / operators.hpp)."""
        m = self.c.m
        if not isinstance(node.target, ast.Name):
            raise InputError("the left side of an assignment must be a name", at)
        key = node.target.key
        if node.op == "/=":
            raise InputError("operator /= is not supported by the verifier", at)
        if key.startswith("sensor."):
            raise InputError("a script cannot assign a sensor", at)
        if key.startswith("world."):
            name = self.world(key[len("world."):], at)
            value = self.expr(scope, node.value, g, text, where)
            if node.op in ("+=", "-=", "*="):
                value = self.expr_arith(node.op[0], self.c.get(name), value, at)
            return self.assign_world(name, value, g, at)
        target = self.resolve(scope, key, node.target.root, at)
        if isinstance(target, Text):
            raise InputError(f"\"{key}\" is remapped to a literal and cannot be assigned", at)
        self.entries.variable(target, at)
        if node.op != ":=":
            self.c.error(f"The blackboard entry [{key}] doesn't exist, yet",
                         m.and_(g, self.entries.is_(target, "absent")), at)
        value = self.expr(scope, node.value, g, text, where)
        held = self.held_type(scope, node.value)
        if node.op in ("+=", "-=", "*="):
            current = self.entries.read(target, g, at)
            value = self.expr_arith(node.op[0], current, value, at)
        self.stores.script_store(target, value, held, g, at, key)
        return self.c.get(self.entries.variable(target, at).value)

    def assign_world(self, name: str, value, g: Expr, where: Location | None) -> Expr:
        """A leaf effect on a world variable (out of range: reported, left unchanged)."""
        m = self.c.m
        sort = self.c.state_vars[name].sort
        stored, fits = self.stored(value, sort, g, where)
        if not fits.is_true:
            self.c.error(self.leaves_domain(name, sort), m.and_(g, m.not_(fits)), where,
                         kind="range", variable=name)
        self.c.set(name, stored, m.and_(g, fits))
        return stored

    def expr_arith(self, op: str, a, b, where: Location | None) -> Expr:
        m = self.c.m
        a, b = self.int_operand(a, where), self.int_operand(b, where)
        return {"+": m.add, "-": m.sub, "*": m.mul}[op](a, b)

    # ---- pre/post conditions
    def conditions(self, inst: Instance) -> "Conditions | None":
        if not inst.node.conditions:
            return None
        return Conditions(self, dict(inst.node.conditions))

    def on_halted(self, c: TickContext, inst: Instance, g: Expr) -> None:
        script = inst.node.condition("_onHalted")
        if script is not None:
            self.run(inst.scope, script, g, inst.node.location)


class Conditions:
    """`TreeNode::executeTick` with pre-condition scripts (`_failureIf`, `_successIf`,
    `_skipIf` when IDLE; `_while` when IDLE or RUNNING) and post-condition scripts
    (`_onSuccess`/`_onFailure`, then `_post`), as in BT.CPP src/tree_node.cpp."""

    def __init__(self, scripts: ScriptCompiler, attributes: dict[str, str]):
        self.s = scripts
        self.attributes = attributes

    def execute(self, c: TickContext, inst: Instance, g: Expr) -> Expr:
        m = c.m
        where = inst.node.location
        idle = m.and_(g, c.is_(c.status(inst), "IDLE"))
        decided = m.FALSE
        outcomes: list[tuple[Expr, Expr]] = []
        for attribute, status in (("_failureIf", "FAILURE"), ("_successIf", "SUCCESS"),
                                  ("_skipIf", "SKIPPED")):
            script = self.attributes.get(attribute)
            if script is None:
                continue
            asks = m.and_(idle, m.not_(decided))
            holds = m.and_(asks, self.s.run_condition(inst, script, asks))
            outcomes.append((holds, c.S(status)))
            decided = m.or_(decided, holds)
        script = self.attributes.get("_while")
        if script is not None:
            asks = m.and_(g, m.not_(decided), c.is_(c.status(inst), "IDLE", "RUNNING"))
            fails = m.and_(asks, m.not_(self.s.run_condition(inst, script, asks)))
            c.halt(inst, m.and_(fails, c.is_(c.status(inst), "RUNNING")))
            outcomes.append((fails, c.S("SKIPPED")))
            decided = m.or_(decided, fails)
        body = m.and_(g, m.not_(decided))
        result = m.ite_chain(outcomes, c.tick_body(inst, body))
        for attribute, status in (("_onSuccess", "SUCCESS"), ("_onFailure", "FAILURE")):
            script = self.attributes.get(attribute)
            if script is not None:
                self.s.run(inst.scope, script, m.and_(g, c.is_(result, status)), where)
        script = self.attributes.get("_post")
        if script is not None:
            self.s.run(inst.scope, script, m.and_(g, c.is_(result, "SUCCESS", "FAILURE")), where)
        return result
