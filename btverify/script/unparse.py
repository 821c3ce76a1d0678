"""Script syntax trees back to text that parses to the same tree.

Parentheses go where the grammar needs them: a looser operator inside a tighter one, a
chain nested against its grouping (a left-nested `+ -` or `* /` chain, a right-nested
chain of the other operators), a comparison inside a comparison, and any operator of a second
operator group within one expression (BT.CPP lets one expression use only one of the
arithmetic, bitwise and concatenation groups; see `btverify.script.parser`). Text is
produced left to right, tracking the group the expression has committed to, as the
parser does.
"""

from __future__ import annotations

from btverify.script import ast
from btverify.script.parser import _FROM_THE_RIGHT, Precedence

_LEVEL = {"..": 1, "+": 1, "-": 1, "*": 2, "/": 2, "|": 1, "^": 1, "&": 2}
_GROUP = {"..": "concat", "+": "math", "-": "math", "*": "math", "/": "math",
          "|": "bit", "^": "bit", "&": "bit"}
_PREFIX_GROUP = {"-": "math", "!": "bit", "~": "bit"}


def unparse(node: ast.Node) -> str:
    """Text for `node`; `parse_script`/`parse_expression` of it gives `node` back.

    Literals print as the parser reads them; a negative number literal (which the
    parser never produces) would print as a negation.
    """
    if isinstance(node, ast.Program):
        return "; ".join(_Unparser().text(statement) for statement in node.statements)
    return _Unparser().text(node)


def _literal(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value + '"' if "'" in value else "'" + value + "'"
    if isinstance(value, float):
        text = repr(value)
        return text if ("." in text or "e" in text) else text + ".0"
    return str(value)


def _precedence(node: ast.Node) -> Precedence:
    if isinstance(node, ast.Assign):
        return Precedence.ASSIGNMENT
    if isinstance(node, ast.Ternary):
        return Precedence.CONDITIONAL
    if isinstance(node, ast.Binary) and node.op in ast.LOGICAL_OPERATORS:
        return Precedence.LOGICAL
    if isinstance(node, ast.Comparison):
        return Precedence.COMPARISON
    if isinstance(node, ast.Binary):
        return Precedence.OPERAND
    if isinstance(node, ast.Unary):
        return Precedence.OPERAND
    return Precedence.ATOM


def _group(node: ast.Node) -> str | None:
    if isinstance(node, ast.Binary):
        return _GROUP.get(node.op)
    if isinstance(node, ast.Unary):
        return _PREFIX_GROUP[node.op]
    return None


class _Unparser:
    def __init__(self):
        self.group: str | None = None

    def fresh(self, node: ast.Node) -> str:
        """`node` as the start of a new expression (inside parentheses or `? ... :`)."""
        saved, self.group = self.group, None
        try:
            return self.text(node)
        finally:
            self.group = saved

    def at(self, node: ast.Node, minimum: Precedence, level: int = 0) -> str:
        """`node` where the grammar expects `minimum` (and, in an operand, `level`)."""
        needs_parentheses = _precedence(node) < minimum
        group = _group(node)
        if group is not None and self.group not in (None, group):
            needs_parentheses = True
        if (isinstance(node, ast.Binary) and node.op in _LEVEL and minimum == Precedence.OPERAND
                and _LEVEL[node.op] < level):
            needs_parentheses = True
        return f"({self.fresh(node)})" if needs_parentheses else self.text(node)

    def text(self, node: ast.Node) -> str:
        group = _group(node)
        if group is not None:
            self.group = group
        if isinstance(node, ast.Literal):
            return _literal(node.value)
        if isinstance(node, ast.Name):
            return node.spelling
        if isinstance(node, ast.Unary):
            inner = node.operand
            if isinstance(inner, ast.Unary):
                return node.op + self.at(inner, Precedence.OPERAND)
            return node.op + self.at(inner, Precedence.ATOM)
        if isinstance(node, ast.Binary):
            return self.binary(node)
        if isinstance(node, ast.Comparison):
            parts = [self.at(node.operands[0], Precedence.OPERAND)]
            for op, operand in zip(node.ops, node.operands[1:]):
                parts += [op, self.at(operand, Precedence.OPERAND)]
            return " ".join(parts)
        if isinstance(node, ast.Ternary):
            condition = self.at(node.condition, Precedence.LOGICAL)
            then = self.fresh(node.then)
            return f"{condition} ? {then} : {self.at(node.otherwise, Precedence.LOGICAL)}"
        if isinstance(node, ast.Assign):
            target = self.at(node.target, Precedence.CONDITIONAL)
            return f"{target} {node.op} {self.at(node.value, Precedence.CONDITIONAL)}"
        if isinstance(node, ast.Call):
            args = ", ".join(self.fresh(arg) if _precedence(arg) >= Precedence.CONDITIONAL
                             else f"({self.fresh(arg)})" for arg in node.args)
            return f"{node.name}({args})"
        raise TypeError(f"not a script syntax node: {node!r}")

    def binary(self, node: ast.Binary) -> str:
        """A chain of one level, written without recursion along it: from the right for
        the operators the parser groups so (`+ - * /`), else from the left."""
        same_level = (ast.LOGICAL_OPERATORS if node.op in ast.LOGICAL_OPERATORS else
                      tuple(op for op in _LEVEL
                            if _LEVEL[op] == _LEVEL[node.op] and _GROUP[op] == _GROUP[node.op]))
        if node.op in _FROM_THE_RIGHT:
            return self.right_chain(node, same_level)
        spine = [node]
        leftmost = node.left
        while isinstance(leftmost, ast.Binary) and leftmost.op in same_level:
            spine.append(leftmost)
            leftmost = leftmost.left
        if node.op in ast.LOGICAL_OPERATORS:
            parts = [self.at(leftmost, Precedence.COMPARISON)]
            for step in reversed(spine):
                parts += [step.op, self.at(step.right, Precedence.COMPARISON)]
            return " ".join(parts)
        level = _LEVEL[node.op]
        parts = [self.at(leftmost, Precedence.OPERAND, level)]
        for step in reversed(spine):
            parts += [step.op, self.at(step.right, Precedence.OPERAND, level + 1)]
        return " ".join(parts)

    def right_chain(self, node: ast.Binary, same_level: tuple[str, ...]) -> str:
        level = _LEVEL[node.op]
        parts = []
        while isinstance(node, ast.Binary) and node.op in same_level:
            parts += [self.at(node.left, Precedence.OPERAND, level + 1), node.op]
            node = node.right
        parts.append(self.at(node, Precedence.OPERAND, level))
        return " ".join(parts)
