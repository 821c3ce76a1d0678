"""Concrete evaluation of scripts, faithful to BT.CPP 4.8.2.

Follows the `evaluate` methods of `include/behaviortree_cpp/scripting/operators.hpp`,
and the behaviour of BT.CPP 4.8.2 as observed through behaviortreepy where that differs:

* integer literals are integers; every operator result is a double: `+ - * /`, the
  bitwise operators, `&&`/`||`, comparisons (1.0 or 0.0), unary `- ! ~`;
* `&&` and `||` evaluate both sides (no short-circuit); an integer operand must be 0
  or 1 (`2 && 1` is an error), a double is true when non-zero;
* `a < b < c` is `a < b and b < c`, stopping at the first false comparison; doubles are
  equal within `FLT_EPSILON`; `a < b` is `!(a >= b)` (and so on), so any ordering with
  a NaN holds; a string compared with a number is read as a number;
* `..` joins strings, and a string with a number (doubles as `%f`); two numbers give
  the empty value; `+` also joins two strings;
* the condition of `?:` is cast to a double (a string is parsed: `'a' ? 1 : 2` fails);
* a name is first looked up among the enum values (giving a double), then on the
  blackboard; `x := ...` creates `x` (empty) before evaluating the right-hand side;
* storing follows `btverify.script.types.assign` / `copy_into`;
* a script's value is the value of its last statement.

Errors raise `ScriptRuntimeError` with BT.CPP's message.
"""

from __future__ import annotations

import math
from typing import Protocol, runtime_checkable

from btverify.script import ast
from btverify.script.errors import ScriptRuntimeError
from btverify.script.types import Entry, assign, copy_into, string_to_number
from btverify.script.values import (
    EMPTY, INT64_MAX, INT64_MIN, MaybeValue, cpp_type_of, is_number, is_string,
    to_bool, to_double, to_int64, to_string,
)

FLT_EPSILON = 1.1920928955078125e-07
"""`std::numeric_limits<float>::epsilon()`: the tolerance of `==` between doubles."""


@runtime_checkable
class ScriptEnvironment(Protocol):
    """What a script sees: the blackboard (as `Entry`s) and the registered enums.

    `entry(key, root)` is the entry `key` of the node's blackboard (of the root
    blackboard when `root`, i.e. `@key`), or None when there is none. `store` creates or
    replaces an entry. `enum_value(name)` is the value of a registered scripting enum,
    or None. An environment for the SPEC dialect may also define
    `call(name, args) -> value` for `Call` atoms.
    """

    def entry(self, key: str, root: bool) -> Entry | None: ...

    def store(self, key: str, root: bool, entry: Entry) -> None: ...

    def enum_value(self, name: str) -> int | None: ...


class MappingEnvironment:
    """A `ScriptEnvironment` over plain dicts (tests, the REPL, simple callers).

    `entries` maps keys to `Entry`s (or to plain values, taken as entries of the
    value's type); `root` is the environment `@key` refers to (default: this one).
    """

    def __init__(self, entries: dict | None = None, enums: dict[str, int] | None = None,
                 root: MappingEnvironment | None = None):
        self.entries: dict[str, Entry] = {
            key: value if isinstance(value, Entry) else Entry(value)
            for key, value in (entries or {}).items()
        }
        self.enums = dict(enums or {})
        self.root = root

    def _target(self, root: bool) -> MappingEnvironment:
        return (self.root or self) if root else self

    def entry(self, key: str, root: bool = False) -> Entry | None:
        return self._target(root).entries.get(key)

    def store(self, key: str, root: bool, entry: Entry) -> None:
        self._target(root).entries[key] = entry

    def enum_value(self, name: str) -> int | None:
        return self.enums.get(name)

    def values(self) -> dict[str, MaybeValue]:
        """Every entry's value, by key."""
        return {key: entry.value for key, entry in self.entries.items()}


def _not_initialized(side: str, op: str) -> ScriptRuntimeError:
    return ScriptRuntimeError(f"The {side} operand of the operator [{op}] is not initialized")


def _divide(left: float, right: float) -> float:
    if right != 0.0:
        return left / right
    if left == 0.0 or math.isnan(left):
        return math.nan
    return math.copysign(math.inf, left) * math.copysign(1.0, right)


def _same(left, right) -> bool:
    if isinstance(left, float):
        return abs(left - right) <= FLT_EPSILON
    return left == right


_COMPARE = {
    "==": _same,
    "!=": lambda left, right: not _same(left, right),
    "<": lambda left, right: not left >= right,
    ">": lambda left, right: not left <= right,
    "<=": lambda left, right: not left > right,
    ">=": lambda left, right: not left < right,
}
"""`ExprComparison`'s `SwitchImpl`: each ordering is the negation of its opposite, so a
NaN operand makes `<`, `>`, `<=` and `>=` all hold; `==` is `IsSame` (within
FLT_EPSILON for doubles, hence `inf == inf` is false)."""

_ARITHMETIC = {
    "+": lambda left, right: left + right,
    "-": lambda left, right: left - right,
    "*": lambda left, right: left * right,
    "/": _divide,
}

_BITWISE = {
    "&": lambda left, right: left & right,
    "|": lambda left, right: left | right,
    "^": lambda left, right: left ^ right,
}

Typed = tuple[MaybeValue, "str | None"]
"""A value with the C++ type BT.CPP gives it (None: the type the value implies)."""


class _Evaluator:
    def __init__(self, env: ScriptEnvironment):
        self.env = env
        self.dispatch = {
            ast.Literal: self.literal, ast.Name: self.name, ast.Unary: self.unary,
            ast.Binary: self.binary, ast.Comparison: self.comparison,
            ast.Ternary: self.ternary, ast.Assign: self.assignment, ast.Call: self.call,
            ast.Program: self.program,
        }

    def eval(self, node: ast.Node) -> Typed:
        try:
            handler = self.dispatch[type(node)]
        except KeyError:
            raise TypeError(f"not a script syntax node: {node!r}") from None
        return handler(node)

    def literal(self, node: ast.Literal) -> Typed:
        value = node.value
        if isinstance(value, bool):
            return int(value), "int"
        return value, None

    def name(self, node: ast.Name) -> Typed:
        if not node.root:
            number = self.env.enum_value(node.key)
            if number is not None:
                return float(number), "double"
        entry = self.env.entry(node.key, node.root)
        if entry is None:
            raise ScriptRuntimeError(f"Variable not found: {node.spelling}")
        value = entry.value
        return (int(value) if isinstance(value, bool) else value), entry.type_name

    def unary(self, node: ast.Unary) -> Typed:
        chain = []
        while isinstance(node, ast.Unary):
            chain.append(node.op)
            node = node.operand
        value = self.eval(node)[0]
        for op in reversed(chain):
            value = self.apply_unary(op, value)
        return value, None

    @staticmethod
    def apply_unary(op: str, value: MaybeValue) -> float:
        if is_number(value):
            number = to_double(value)
            if op == "-":
                return -number
            if op == "!":
                return float(number == 0.0)
            if number > float(INT64_MAX) or number < float(INT64_MIN):
                raise ScriptRuntimeError("Number out of range for bitwise operation")
            truncated = INT64_MIN if math.isnan(number) else int(number)
            return float(~(INT64_MIN if truncated > INT64_MAX else truncated))
        if is_string(value):
            raise ScriptRuntimeError("Invalid operator for std::string")
        raise ScriptRuntimeError("ExprUnaryArithmetic: undefined")

    def binary(self, node: ast.Binary) -> Typed:
        """Both operands, left first, then the operator, for binary nodes nested either
        way (`+ -` and `* /` chains group from the right), by an explicit stack: chains
        of thousands of operators do not recurse."""
        values: list[MaybeValue] = []
        stack: list[tuple[ast.Expr, bool]] = [(node, False)]
        while stack:
            current, operands_done = stack.pop()
            if operands_done:
                right = values.pop()
                values.append(self.apply_binary(current.op, values.pop(), right))
            elif isinstance(current, ast.Binary):
                stack += [(current, True), (current.right, False), (current.left, False)]
            else:
                values.append(self.eval(current)[0])
        return values[0], None

    @staticmethod
    def apply_binary(op: str, left: MaybeValue, right: MaybeValue) -> MaybeValue:
        if left is EMPTY:
            raise _not_initialized("left", op)
        if right is EMPTY:
            raise _not_initialized("right", op)
        if is_number(left) and is_number(right):
            left_number, right_number = to_double(left), to_double(right)
            if op in _ARITHMETIC:
                return _ARITHMETIC[op](left_number, right_number)
            if op in _BITWISE:
                try:
                    left_int, right_int = to_int64(left), to_int64(right)
                except ScriptRuntimeError:
                    raise ScriptRuntimeError("Binary operators are not allowed if one of "
                                             "the operands is not an integer") from None
                return float(_BITWISE[op](left_int, right_int))
            if op in ast.LOGICAL_OPERATORS:
                try:
                    left_bool, right_bool = to_bool(left), to_bool(right)
                except ScriptRuntimeError:
                    raise ScriptRuntimeError("Logic operators are not allowed if one of the "
                                             "operands is not castable to bool") from None
                return float(left_bool or right_bool if op == "||" else left_bool and right_bool)
            return EMPTY
        if is_string(left) and is_string(right) and op == "+":
            return left + right
        if op == ".." and (is_string(left) or is_string(right)):
            return to_string(left) + to_string(right)
        raise ScriptRuntimeError("Operation not permitted")

    def comparison(self, node: ast.Comparison) -> Typed:
        left = self.eval(node.operands[0])[0]
        for op, operand in zip(node.ops, node.operands[1:]):
            right = self.eval(operand)[0]
            if left is EMPTY:
                raise _not_initialized("left", op)
            if right is EMPTY:
                raise _not_initialized("right", op)
            if is_string(left) and is_string(right):
                holds = _COMPARE[op](left, right)
            else:
                holds = _COMPARE[op](self.as_number(left), self.as_number(right))
            if not holds:
                return 0.0, None
            left = right
        return 1.0, None

    def as_number(self, value: MaybeValue) -> float:
        if is_string(value):
            return string_to_number(value, self.env.enum_value)
        return to_double(value)

    def ternary(self, node: ast.Ternary) -> Typed:
        condition = self.eval(node.condition)[0]
        # BT.CPP tests `isType<SimpleString>()`, which a string value never is (its type
        # is std::string): every condition goes through `cast<double>()`.
        holds = to_double(condition) != 0.0
        return self.eval(node.then if holds else node.otherwise)

    def assignment(self, node: ast.Assign) -> Typed:
        target = node.target
        if not isinstance(target, ast.Name):
            raise ScriptRuntimeError("Assignment left operand not a blackboard entry")
        env, key, root = self.env, target.key, target.root
        if env.entry(key, root) is None:
            if node.op != ":=":
                raise ScriptRuntimeError(
                    f"The blackboard entry [{target.spelling}] doesn't exist, yet.\n"
                    "If you want to create a new one, use the operator [:=] instead of [=]")
            env.store(key, root, Entry(EMPTY))
        value, value_type = self.eval(node.value)
        entry = env.entry(key, root) or Entry(EMPTY)
        if node.op in (":=", "="):
            stored = assign(target.spelling, entry, value, value_type, node.op,
                            env.enum_value)
        else:
            stored = self.compound(node.op, entry, value)
        env.store(key, root, stored)
        return stored.value, stored.type_name

    @staticmethod
    def compound(op: str, entry: Entry, value: MaybeValue) -> Entry:
        if value is EMPTY:
            raise _not_initialized("right", op)
        held = entry.value
        if held is EMPTY:
            raise _not_initialized("left", op)
        if is_number(value):
            if not is_number(held):
                raise ScriptRuntimeError("This Assignment operator can't be used "
                                         "with a non-numeric type")
            result = _ARITHMETIC[op[0]](to_double(held), to_double(value))
            return copy_into(entry, result, "double")
        if op != "+=":
            raise ScriptRuntimeError("Operator not supported for strings")
        return copy_into(entry, to_string(held) + value, "std::string")

    def call(self, node: ast.Call) -> Typed:
        handler = getattr(self.env, "call", None)
        if handler is None:
            raise ScriptRuntimeError(f"cannot evaluate {node.name}(...) here: "
                                     "calls belong to specifications")
        args = tuple(self.eval(arg)[0] for arg in node.args)
        value = handler(node.name, args)
        return value, cpp_type_of(value)

    def program(self, node: ast.Program) -> Typed:
        result: Typed = (EMPTY, None)
        for statement in node.statements:
            result = self.eval(statement)
        return result


def evaluate(node: ast.Node, env: ScriptEnvironment) -> MaybeValue:
    """The value of an expression or script (its last statement; EMPTY when it has none).

    Assignments write into `env`. Raises `ScriptRuntimeError` as BT.CPP would.
    """
    return _Evaluator(env).eval(node)[0]


def evaluate_condition(node: ast.Node, env: ScriptEnvironment) -> bool:
    """`evaluate`, then BT.CPP's `cast<bool>()` (ScriptCondition, `_skipIf`, ...)."""
    return to_bool(evaluate(node, env))
