"""The abstract syntax of BehaviorTree.CPP v4 scripts (and of the SPEC dialect).

Follows the node kinds of BT.CPP `include/behaviortree_cpp/scripting/operators.hpp`
(`ExprLiteral`, `ExprName`, `ExprUnaryArithmetic`, `ExprBinaryArithmetic`,
`ExprComparison`, `ExprIf`, `ExprAssignment`), plus `Call`, which only the SPEC dialect
produces. Nodes are frozen dataclasses: immutable, hashable, and compared by structure.
`offset` (0-based character index of the node's first character in the parsed text) is
carried for messages but takes no part in equality or hashing, so two parses of the same
expression at different places are equal.

Evaluation lives elsewhere (`btverify.script.evaluator` concretely; the compiler
symbolically): this module only says what a script *is*.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Union

UNARY_OPERATORS = ("-", "!", "~")
"""`-` negate, `!` logical not, `~` bitwise complement (BT.CPP `ExprUnaryArithmetic`)."""

ARITHMETIC_OPERATORS = ("+", "-", "*", "/")
BITWISE_OPERATORS = ("&", "|", "^")
CONCAT_OPERATOR = ".."
LOGICAL_OPERATORS = ("&&", "||")
BINARY_OPERATORS = ARITHMETIC_OPERATORS + BITWISE_OPERATORS + (CONCAT_OPERATOR,) + LOGICAL_OPERATORS
"""Operators of `Binary` (BT.CPP `ExprBinaryArithmetic`)."""

COMPARISON_OPERATORS = ("==", "!=", "<", ">", "<=", ">=")
"""Operators of `Comparison` (BT.CPP `ExprComparison`)."""

ASSIGNMENT_OPERATORS = (":=", "=", "+=", "-=", "*=", "/=")
"""Operators of `Assign` (BT.CPP `ExprAssignment`)."""


@dataclass(frozen=True)
class Literal:
    """A constant: an integer, a real, a string, or `true` / `false`."""

    value: int | float | str | bool
    offset: int = field(default=0, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Name:
    """A blackboard key (`key`), or `@key` (`root=True`: the root blackboard's `key`).

    In a script a name may also be a registered enum value; which one it is is decided
    when evaluating, as in BT.CPP. In the SPEC dialect `key` may be dotted
    (`world.moving`).
    """

    key: str
    root: bool = False
    offset: int = field(default=0, compare=False, hash=False, repr=False)

    @property
    def spelling(self) -> str:
        """The name as written (and as BT.CPP prints it): `@key` or `key`."""
        return "@" + self.key if self.root else self.key


@dataclass(frozen=True)
class Unary:
    """`op operand`, with `op` one of `UNARY_OPERATORS`."""

    op: str
    operand: Expr
    offset: int = field(default=0, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Binary:
    """`left op right`, with `op` one of `BINARY_OPERATORS` (`btverify.script.parser`
    says how chains group)."""

    op: str
    left: Expr
    right: Expr
    offset: int = field(default=0, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Comparison:
    """A chain `operands[0] ops[0] operands[1] ops[1] ...` (`len(operands) == len(ops) + 1`).

    As in BT.CPP, `a < b < c` means `a < b` and `b < c`; a single comparison is a chain
    of one operator.
    """

    ops: tuple[str, ...]
    operands: tuple[Expr, ...]
    offset: int = field(default=0, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Ternary:
    """`condition ? then : otherwise`."""

    condition: Expr
    then: Expr
    otherwise: Expr
    offset: int = field(default=0, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Assign:
    """`target op value`, with `op` one of `ASSIGNMENT_OPERATORS`.

    The grammar accepts any operand on the left, as BT.CPP's does; a target that is not a
    `Name` is a run-time error (`Assignment left operand not a blackboard entry`).
    """

    target: Expr
    op: str
    value: Expr
    offset: int = field(default=0, compare=False, hash=False, repr=False)


@dataclass(frozen=True)
class Call:
    """`name(args...)`: an atom of the SPEC dialect (`running(GoTo)`), never of a script."""

    name: str
    args: tuple[Expr, ...]
    offset: int = field(default=0, compare=False, hash=False, repr=False)


Expr = Union[Literal, Name, Unary, Binary, Comparison, Ternary, Assign, Call]
"""Any expression node."""


@dataclass(frozen=True)
class Program:
    """The statements of a script, separated by `;` in the source, run in order."""

    statements: tuple[Expr, ...]
    offset: int = field(default=0, compare=False, hash=False, repr=False)


Node = Union[Expr, Program]
"""Any syntax-tree node."""


def children(node: Node) -> tuple[Node, ...]:
    """The direct sub-nodes of `node`, in source order."""
    if isinstance(node, (Literal, Name)):
        return ()
    if isinstance(node, Unary):
        return (node.operand,)
    if isinstance(node, Binary):
        return (node.left, node.right)
    if isinstance(node, Comparison):
        return node.operands
    if isinstance(node, Ternary):
        return (node.condition, node.then, node.otherwise)
    if isinstance(node, Assign):
        return (node.target, node.value)
    if isinstance(node, Call):
        return node.args
    if isinstance(node, Program):
        return node.statements
    raise TypeError(f"not a script syntax node: {node!r}")
