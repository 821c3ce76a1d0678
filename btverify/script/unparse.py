"""Script syntax trees back to text that parses to the same tree.

Sub-expressions are parenthesised wherever the grammar needs it (a looser operator
inside a tighter one, a second operator group inside an operand, a comparison inside a
comparison, right-nested chains) and nowhere else.
"""

from __future__ import annotations

from btverify.script import ast
from btverify.script.parser import Precedence

_OPERAND_LEVEL = {"..": 1, "+": 1, "-": 1, "*": 2, "/": 2, "|": 1, "^": 1, "&": 2}
_GROUP = {"..": "concat", "+": "math", "-": "math", "*": "math", "/": "math",
          "|": "bit", "^": "bit", "&": "bit"}
_PREFIX_GROUP = {"-": "math", "!": "bit", "~": "bit"}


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
    if isinstance(node, (ast.Binary, ast.Unary)):
        return Precedence.OPERAND
    return Precedence.ATOM


def _group(node: ast.Node) -> str | None:
    if isinstance(node, ast.Binary) and node.op in _GROUP:
        return _GROUP[node.op]
    if isinstance(node, ast.Unary):
        return _PREFIX_GROUP[node.op]
    return None


def unparse(node: ast.Node) -> str:
    """Text for `node`; `parse_script`/`parse_expression` of it gives `node` back."""
    if isinstance(node, ast.Program):
        return "; ".join(unparse(statement) for statement in node.statements)
    return _Unparser().text(node)


class _Unparser:
    def wrap(self, node: ast.Node, minimum: Precedence) -> str:
        text = self.text(node)
        return f"({text})" if _precedence(node) < minimum else text

    def operand(self, node: ast.Node, group: str, level: int) -> str:
        """`node` as an operand, within one operator group, of an operator at `level`."""
        own = _group(node)
        if own is None:
            return self.wrap(node, Precedence.OPERAND)
        if own != group:
            return f"({self.text(node)})"
        if isinstance(node, ast.Binary) and _OPERAND_LEVEL[node.op] < level:
            return f"({self.text(node)})"
        return self.text(node)

    def text(self, node: ast.Node) -> str:
        if isinstance(node, ast.Literal):
            return _literal(node.value)
        if isinstance(node, ast.Name):
            return node.spelling
        if isinstance(node, ast.Unary):
            inner = node.operand
            own = _group(inner)
            if own is not None and (own != _PREFIX_GROUP[node.op] or isinstance(inner, ast.Binary)):
                return f"{node.op}({self.text(inner)})"
            body = self.wrap(inner, Precedence.ATOM) if own is None else self.text(inner)
            return node.op + body
        if isinstance(node, ast.Binary):
            return self.binary(node)
        if isinstance(node, ast.Comparison):
            parts = [self.wrap(node.operands[0], Precedence.OPERAND)]
            for op, operand in zip(node.ops, node.operands[1:]):
                parts += [op, self.wrap(operand, Precedence.OPERAND)]
            return " ".join(parts)
        if isinstance(node, ast.Ternary):
            return (f"{self.wrap(node.condition, Precedence.LOGICAL)} ? "
                    f"{self.text(node.then)} : {self.wrap(node.otherwise, Precedence.LOGICAL)}")
        if isinstance(node, ast.Assign):
            return (f"{self.wrap(node.target, Precedence.CONDITIONAL)} {node.op} "
                    f"{self.wrap(node.value, Precedence.CONDITIONAL)}")
        if isinstance(node, ast.Call):
            args = ", ".join(self.wrap(arg, Precedence.CONDITIONAL) for arg in node.args)
            return f"{node.name}({args})"
        raise TypeError(f"not a script syntax node: {node!r}")

    def binary(self, node: ast.Binary) -> str:
        level_ops = _same_level(node.op)
        spine = [node]
        leftmost = node.left
        while isinstance(leftmost, ast.Binary) and leftmost.op in level_ops:
            spine.append(leftmost)
            leftmost = leftmost.left
        if node.op in ast.LOGICAL_OPERATORS:
            parts = [self.wrap(leftmost, Precedence.COMPARISON)]
            for step in reversed(spine):
                parts += [step.op, self.wrap(step.right, Precedence.COMPARISON)]
            return " ".join(parts)
        group, level = _GROUP[node.op], _OPERAND_LEVEL[node.op]
        parts = [self.operand(leftmost, group, level)]
        for step in reversed(spine):
            parts += [step.op, self.operand(step.right, group, level + 1)]
        return " ".join(parts)


def _same_level(op: str) -> tuple[str, ...]:
    if op in ast.LOGICAL_OPERATORS:
        return ast.LOGICAL_OPERATORS
    return tuple(other for other, level in _OPERAND_LEVEL.items()
                 if level == _OPERAND_LEVEL[op] and _GROUP[other] == _GROUP[op])
