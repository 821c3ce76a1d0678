"""Atoms of the property language as IR expressions over a compiled tree.

`AtomCompiler(compilation, source)(atom)` turns one `Atom` of a formula written at
`source` into a boolean `Expr` over the state variables of `compilation.system`:

    running(n)  ticked(n)  started(n)  halted(n)    status(n)  returned(n)  returned(n, S)
    sensor.x    world.x    key / @key (blackboard, root scope)
    literals, unary - and !, + - *, && ||, comparison chains, c ? a : b

A bare name or string compared with a status or an enum is a constant of that sort
(`status(n) == FAILURE`, `username == 'alice'`); a string the domain does not list is an
error rather than a silent "some other string". Every error is an `InputError` at the
file:line:col of the offending name in the spec.
"""

from __future__ import annotations

from dataclasses import dataclass

from btverify.compiler.context import RETURNED, STATUS
from btverify.errors import InputError
from btverify.ir.expr import BoolSort, EnumSort, Expr, IntSort
from btverify.properties import ast
from btverify.script import ast as script
from btverify.script.errors import location_at
from btverify.spec.model import Source

EVENTS = ("ticked", "started", "halted")
FUNCTIONS = ("running", "status", "returned") + EVENTS


@dataclass(frozen=True)
class _Symbol:
    """A bare name or string whose meaning depends on what it is compared with."""

    text: str
    node: script.Expr


class AtomCompiler:
    def __init__(self, compilation, source: Source):
        self.compilation = compilation
        self.source = source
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
        if dot:
            raise self.error(node, f"unknown name `{node.key}`",
                             hint="dotted names are `sensor.NAME` and `world.NAME`")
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
        if node.name == "running":
            return m.eq(c.status(inst), m.const("RUNNING", STATUS))
        if node.name == "status":
            return c.status(inst)
        if node.name in EVENTS:
            return c.event(node.name, inst)
        returned = c.returned(inst)
        if len(node.args) == 1:
            return returned
        return m.eq(returned, self.constant(node.args[1], RETURNED))

    def node(self, arg: script.Expr):
        if isinstance(arg, script.Name) and not arg.root:
            text = arg.key
        elif isinstance(arg, script.Literal) and isinstance(arg.value, str):
            text = arg.value
        else:
            raise self.error(arg, "expected a node name or path",
                             hint="write the name, or the path as a string: 'Main/Seq/Go'")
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
        if isinstance(a, _Symbol) and isinstance(b, _Symbol):
            if isinstance(a.node, script.Name):
                a = self.blackboard(a)
            elif isinstance(b.node, script.Name):
                b = self.blackboard(b)
            else:
                raise self.error(node, "cannot compare two string constants")
        if isinstance(a, _Symbol):
            b_expr, a_expr = self.unify(b, a, node)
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
        if not _comparable(a, b):
            raise self.error(node, f"cannot compare {a.sort} with {b.sort}")
        return a, b

    def compare(self, op: str, left: script.Expr, right: script.Expr) -> Expr:
        a, b = self.unify(self.value(left), self.value(right), left)
        m = self.m
        if op in ("==", "!="):
            equal = m.eq(a, b)
            return equal if op == "==" else m.not_(equal)
        if not _both(a, b, IntSort):
            raise self.error(left, f"`{op}` compares numbers, not {a.sort} and {b.sort}")
        return {"<": m.lt, "<=": m.le, ">": m.gt, ">=": m.ge}[op](a, b)


def _both(a: Expr, b: Expr, kind: type) -> bool:
    return isinstance(a.sort, kind) and isinstance(b.sort, kind)


def _comparable(a: Expr, b: Expr) -> bool:
    return _both(a, b, IntSort) or a.sort == b.sort
