"""Atoms of the property language as IR expressions over a compiled tree.

`AtomCompiler(compilation, source)(atom)` turns one `Atom` of a formula written at
`source` into a boolean `Expr` over the state variables of the compiled tree; the
observations the atoms read (`Compilation.needed_by`) are declared by a compilation
`observing` them, made once every atom of a run is compiled:

    running(n)  ticked(n)  started(n)  halted(n)    status(n)  returned(n)  returned(n, S)
    sensor.x    world.x    key / @key (blackboard, root scope)    run.ended
    literals, unary - and !, + - *, && ||, comparison chains, c ? a : b

A bare name or string compared with a status or an enum is a constant of that sort
(`status(n) == FAILURE`, `username == 'alice'`); a string the domain does not list is an
error rather than a silent "some other string". Every error is an `InputError` at the
file:line:col of the offending name in the spec.

Two string values of different domains (`username == name`) are equal iff they are the
same string, decided string by string (`btverify.compiler.strings.equal_texts`). An
atom's truth must never be a free choice, so where the abstraction cannot decide (the
`<other>` of one domain against a string the other lists, or against another
`<other>`) the comparison is refused with a hint to fix the spec. The compiler makes the
first case impossible for blackboard entries the spec's formulas compare: their open
domains list each other's strings (`btverify.compiler.compared`); the second remains
where both domains are open, and closing one of them (`open = false`) decides it.

`absent`: names that may name no node (a mutant removed the node): a node so named is
never ticked: `running` and the events are false, `status` IDLE, `returned` NONE.
"""

from __future__ import annotations

from dataclasses import dataclass

from btverify.compiler.context import RETURNED, STATUS
from btverify.compiler.strings import cases_of, equal_texts, is_open, listed
from btverify.compiler.variables import EVENT_KINDS, Entry
from btverify.errors import InputError
from btverify.ir.expr import BoolSort, EnumSort, Expr, IntSort
from btverify.properties import ast
from btverify.script import ast as script
from btverify.script.errors import location_at
from btverify.spec.model import Source

FUNCTIONS = ("running", "status", "returned") + EVENT_KINDS


@dataclass(frozen=True)
class _Symbol:
    """A bare name or string whose meaning depends on what it is compared with."""

    text: str
    node: script.Expr


class AtomCompiler:
    def __init__(self, compilation, source: Source, absent: frozenset[str] = frozenset()):
        self.compilation = compilation
        self.source = source
        self.absent = absent
        self.m = compilation.manager
        self.nodes: list = []
        """Instances the atoms named, in order of first mention."""

    def __call__(self, atom: ast.Atom) -> Expr:
        value = self.value(atom.expr)
        if isinstance(value, _Symbol):
            value = self.blackboard(value)
        if not isinstance(value.sort, BoolSort):
            raise self.error(atom.expr, f"`{ast.to_text(atom)}` is not a condition "
                                        f"(it is of type {value.sort})",
                             hint="compare it with something, e.g. `x > 0`")
        return value

    # -- places -----------------------------------------------------------------------

    def at(self, node: script.Expr):
        return location_at(self.source.text, node.offset, self.source.location)

    def error(self, node: script.Expr, message: str, hint: str | None = None) -> InputError:
        return InputError(message, self.at(node), hint=hint)

    # -- values -----------------------------------------------------------------------

    def value(self, node: script.Expr) -> Expr | _Symbol:
        m = self.m
        if isinstance(node, script.Literal):
            if isinstance(node.value, bool) or isinstance(node.value, int):
                return m.const(node.value)
            if isinstance(node.value, str):
                return _Symbol(node.value, node)
            raise self.error(node, "real numbers are not supported in properties",
                             hint="integers are bounded by the spec's domains")
        if isinstance(node, script.Name):
            return self.name(node)
        if isinstance(node, script.Call):
            return self.call(node)
        if isinstance(node, script.Unary):
            operand = self.concrete(node.operand)
            if node.op == "-" and isinstance(operand.sort, IntSort):
                return m.neg(operand)
            if node.op == "!" and isinstance(operand.sort, BoolSort):
                return m.not_(operand)
            raise self.error(node, f"`{node.op}` cannot apply to a value of type "
                                   f"{operand.sort}")
        if isinstance(node, script.Binary):
            left, right = self.concrete(node.left), self.concrete(node.right)
            if node.op in ("&&", "||") and _both(left, right, BoolSort):
                return m.and_(left, right) if node.op == "&&" else m.or_(left, right)
            arithmetic = {"+": m.add, "-": m.sub, "*": m.mul}
            if node.op in arithmetic and _both(left, right, IntSort):
                return arithmetic[node.op](left, right)
            raise self.error(node, f"`{node.op}` is not supported here on {left.sort} "
                                   f"and {right.sort}")
        if isinstance(node, script.Comparison):
            pairs = []
            for op, a, b in zip(node.ops, node.operands, node.operands[1:]):
                pairs.append(self.compare(op, a, b))
            return m.and_(*pairs)
        if isinstance(node, script.Ternary):
            condition = self.concrete(node.condition)
            then, otherwise = self.value(node.then), self.value(node.otherwise)
            then, otherwise = self.unify(then, otherwise, node)
            if not isinstance(condition.sort, BoolSort):
                raise self.error(node.condition, "the condition of `?` must be a condition")
            return m.ite(condition, then, otherwise)
        raise self.error(node, "an assignment cannot appear in a property",
                         hint="write `==` to compare")

    def concrete(self, node: script.Expr) -> Expr:
        value = self.value(node)
        return self.blackboard(value) if isinstance(value, _Symbol) else value

    def name(self, node: script.Name) -> Expr | _Symbol:
        head, dot, rest = node.key.partition(".")
        if dot and head == "sensor":
            return self.compilation.sensor(rest, self.at(node))
        if dot and head == "world":
            return self.compilation.world(rest, self.at(node))
        if node.key == "run.ended":
            return self.compilation.ended(self.at(node))
        if dot:
            raise self.error(node, f"unknown name `{node.key}`",
                             hint="dotted names are `sensor.NAME`, `world.NAME` and "
                                  "`run.ended`")
        if node.root:
            return self.compilation.blackboard("@" + node.key, 0, self.at(node))
        return _Symbol(node.key, node)

    def blackboard(self, symbol: _Symbol) -> Expr:
        if isinstance(symbol.node, script.Literal):
            raise self.error(symbol.node, f"the string '{symbol.text}' must be compared "
                                          "with something")
        return self.compilation.blackboard(symbol.text, 0, self.at(symbol.node))

    def call(self, node: script.Call) -> Expr:
        if node.name not in FUNCTIONS:
            raise self.error(node, f"unknown function `{node.name}`",
                             hint="atoms: " + ", ".join(f"{f}(node)" for f in FUNCTIONS))
        arity = (1, 2) if node.name == "returned" else (1,)
        if len(node.args) not in arity:
            raise self.error(node, f"`{node.name}` takes {' or '.join(map(str, arity))} "
                                   f"argument{'s' if arity != (1,) else ''}")
        inst = self.node(node.args[0])
        c, m = self.compilation, self.m
        if inst is None:
            return self.never_ticked(node)
        if node.name == "running":
            return m.eq(c.status(inst), m.const("RUNNING", STATUS))
        if node.name == "status":
            return c.status(inst)
        if node.name in EVENT_KINDS:
            return c.event(node.name, inst)
        returned = c.returned(inst)
        if len(node.args) == 1:
            return returned
        return m.eq(returned, self.constant(node.args[1], RETURNED))

    def never_ticked(self, node: script.Call) -> Expr:
        """What `node` (a call on an absent node) is: that of a node never ticked."""
        m = self.m
        if node.name == "status":
            return m.const("IDLE", STATUS)
        if node.name in ("running",) + EVENT_KINDS:
            return m.FALSE
        if len(node.args) == 1:
            return m.const("NONE", RETURNED)
        return m.eq(m.const("NONE", RETURNED), self.constant(node.args[1], RETURNED))

    def node(self, arg: script.Expr):
        """The instance `arg` names; None for a name of `absent` that names no node."""
        if isinstance(arg, script.Name) and not arg.root:
            text = arg.key
        elif isinstance(arg, script.Literal) and isinstance(arg.value, str):
            text = arg.value
        else:
            raise self.error(arg, "expected a node name or path",
                             hint="write the name, or the path as a string: 'Main/Seq/Go'")
        if text in self.absent and not self.compilation.names_a_node(text):
            return None
        inst = self.compilation.resolve_node(text, self.at(arg))
        if inst not in self.nodes:
            self.nodes.append(inst)
        return inst

    def node_named(self, text: str, location) -> str | None:
        """Resolve a name from a property's `nodes` list. Those names only say what to
        point at in a report, so one that names no node (or several) is not fatal: the
        message is returned, for the report's notes."""
        try:
            inst = self.compilation.resolve_node(text, location)
        except InputError as error:
            return f"{location}: `nodes`: {error.message}"
        if inst not in self.nodes:
            self.nodes.append(inst)
        return None

    # -- typing -----------------------------------------------------------------------

    def constant(self, node: script.Expr, sort: EnumSort) -> Expr:
        text = node.key if isinstance(node, script.Name) else getattr(node, "value", None)
        if not isinstance(text, str) or text not in sort.values_:
            shown = [v for v in sort.values_ if not v.startswith("<")]
            raise self.error(node, f"expected one of {', '.join(shown)}")
        return self.m.const(text, sort)

    def unify(self, a, b, node: script.Expr) -> tuple[Expr, Expr]:
        """Two operands of one comparison (or `?` branches) as expressions of one sort."""
        a, b = self.resolve(a, b, node)
        if not _comparable(a, b):
            raise self.error(node, f"cannot compare {a.sort} with {b.sort}")
        return a, b

    def resolve(self, a, b, node: script.Expr) -> tuple[Expr, Expr]:
        """Two operands of one comparison (or `?` branches) as expressions: a bare name
        or string meeting an enum is its constant where the enum lists it, else a bare
        name is a blackboard entry."""
        if isinstance(a, _Symbol) and isinstance(b, _Symbol):
            if isinstance(a.node, script.Name):
                a = self.blackboard(a)
            elif isinstance(b.node, script.Name):
                b = self.blackboard(b)
            else:
                raise self.error(node, "cannot compare two string constants")
        if isinstance(a, _Symbol):
            b_expr, a_expr = self.resolve(b, a, node)
            return a_expr, b_expr
        if isinstance(b, _Symbol):
            if isinstance(a.sort, EnumSort):
                if b.text in a.sort.values_:
                    return a, self.m.const(b.text, a.sort)
                shown = ", ".join(v for v in a.sort.values_ if not v.startswith("<"))
                if isinstance(b.node, script.Literal):
                    raise self.error(b.node, f"'{b.text}' is not a value this can take "
                                             f"({shown})",
                                     hint="add it to the domain's `values` in the spec")
                try:
                    return a, self.blackboard(b)
                except InputError:
                    raise self.error(b.node, f"`{b.text}` is neither a value this can "
                                             f"take ({shown}) nor a blackboard entry of "
                                             "the tree") from None
            b = self.blackboard(b)
        return a, b

    def strings_equal(self, a: Expr, b: Expr, node: script.Expr) -> Expr:
        """Bool: two strings of different domains are the same string; an InputError
        where the abstraction cannot decide it for some pair of their values."""
        m = self.m
        equal = []
        for ca, ta in cases_of(m, a):
            for cb, tb in cases_of(m, b):
                same = equal_texts(ta, tb)
                if same is None:
                    raise self._undecided(a, b, node)
                if same:
                    equal.append(m.and_(ca, cb))
        return m.or_(*equal)

    def _undecided(self, a: Expr, b: Expr, node: script.Expr) -> InputError:
        names = [self.display(v) for v in (a, b)]
        union = list(listed(a.sort)) + [v for v in listed(b.sort) if v not in listed(a.sort)]
        values = "values = [" + ", ".join(f'"{v}"' for v in union) + "]"
        if is_open(a.sort) and is_open(b.sort):
            why = (f"both can hold a string their domains do not list (<other>), and "
                   "the verifier cannot tell whether two such strings are equal")
            hint = (f"close one of the domains in the spec, listing every string it "
                    f"can hold: [blackboard.{names[0]}] type = \"enum\", {values}, "
                    "open = false")
        else:
            opened = names[0] if is_open(a.sort) else names[1]
            why = (f"{opened} can hold a string its domain does not list (<other>), "
                   "which may be one the other domain lists")
            hint = f"list the same strings in both domains: {values}"
        return self.error(node, f"cannot compare {names[0]} with {names[1]} exactly: "
                                f"{why}", hint=hint)

    def display(self, value: Expr) -> str:
        """The spec's name of a string value: its entry's (`username`) when its sort is
        an entry's domain, else the name of its sort (`world.mode`)."""
        entries = [Entry(0, key) for key in self.compilation.env.blackboard_domains]
        entries += [v for v in self.compilation.variables if isinstance(v, Entry)]
        return {e.name: e.suffix for e in entries}.get(value.sort.name, value.sort.name)

    def compare(self, op: str, left: script.Expr, right: script.Expr) -> Expr:
        a, b = self.resolve(self.value(left), self.value(right), left)
        m = self.m
        if op in ("==", "!=") and _two_string_domains(a, b):
            equal = self.strings_equal(a, b, left)
            return equal if op == "==" else m.not_(equal)
        if not _comparable(a, b):
            raise self.error(left, f"cannot compare {a.sort} with {b.sort}")
        if op in ("==", "!="):
            equal = m.eq(a, b)
            return equal if op == "==" else m.not_(equal)
        if not _both(a, b, IntSort):
            raise self.error(left, f"`{op}` compares numbers, not {a.sort} and {b.sort}")
        return {"<": m.lt, "<=": m.le, ">": m.gt, ">=": m.ge}[op](a, b)


def _two_string_domains(a: Expr, b: Expr) -> bool:
    return a.sort != b.sort and all(isinstance(v.sort, EnumSort)
                                    and v.sort not in (STATUS, RETURNED) for v in (a, b))


def _both(a: Expr, b: Expr, kind: type) -> bool:
    return isinstance(a.sort, kind) and isinstance(b.sort, kind)


def _comparable(a: Expr, b: Expr) -> bool:
    return _both(a, b, IntSort) or a.sort == b.sort
