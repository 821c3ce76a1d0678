"""Past operators as monitor variables.

A past subformula's value at position i depends on positions <= i only, so a few
boolean state variables carried along the run compute it exactly. `PastEncoder` gives
each past operator node P (`Y`, `O`, `H`, `S`) a monitor variable `V_P` that holds P's
value at the current position, and each operand φ of a `Y` a variable `W_φ` that holds
φ's value (so that at the next position `Y φ` can read it). Monitor variables start with
the value the recurrences need "before position 0":

    (Y φ)_i = W_φ before the tick            W_φ starts false, then φ_i
                                             (V_φ itself when φ is Y, O or S)
    (O φ)_i = φ_i || (O φ)_{i-1}             V starts false
    (H φ)_i = φ_i && (H φ)_{i-1}             V starts true
    (φ S ψ)_i = ψ_i || (φ_i && (φ S ψ)_{i-1})   V starts false

Two readings of a formula come out, matching `btverify.ir.query.SafetyQuery`:

* `now(f)`: f at the current position, over the state after the tick and the monitor
  variables' *new* values (what `bad` and automaton guards read);
* `update(f)`: the same value, over the state after the tick and the monitors' values
  *before* the tick (what `monitor_next` expressions read).

Atoms (state predicates) are turned into IR expressions by the `atom` function given to
the encoder; the encoder owns only the temporal part.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Mapping

from btverify.ir.expr import BOOL, Expr, ExprManager
from btverify.ir.system import StateVar
from btverify.properties import ast


@dataclass(frozen=True)
class Monitors:
    """Monitor variables, their initial values, and their updates (`update` reading)."""

    variables: tuple[StateVar, ...]
    init: Mapping[str, Expr]
    next: Mapping[str, Expr]


class PastEncoder:
    """Translates formulas without future operators into IR, allocating monitors."""

    def __init__(self, manager: ExprManager, atom: Callable[[ast.Atom], Expr],
                 prefix: str = "monitor"):
        self.manager = manager
        self.atom = atom
        self.prefix = prefix
        self._vars: dict[tuple[str, ast.Formula], StateVar] = {}
        self._init: dict[str, Expr] = {}
        self._next: dict[str, Expr] = {}
        self._now: dict[ast.Formula, Expr] = {}
        self._update: dict[ast.Formula, Expr] = {}

    def monitors(self) -> Monitors:
        return Monitors(tuple(self._vars.values()), dict(self._init), dict(self._next))

    # -- the two readings -------------------------------------------------------------

    def now(self, formula: ast.Formula) -> Expr:
        """`formula` at the current position, monitors read after the tick."""
        return self._translate(formula, self._now, self._monitor_now)

    def update(self, formula: ast.Formula) -> Expr:
        """`formula` at the current position, monitors read before the tick."""
        return self._translate(formula, self._update, self._monitor_update)

    def _translate(self, formula: ast.Formula, memo: dict, past_node) -> Expr:
        m = self.manager
        for node in _postorder(formula):
            if node in memo:
                continue
            if isinstance(node, ast.Const):
                memo[node] = m.const(node.value)
            elif isinstance(node, ast.Atom):
                memo[node] = self.atom(node)
            elif ast.is_past_operator(node):
                memo[node] = past_node(node)
            elif isinstance(node, ast.Unary) and node.op == ast.NOT:
                memo[node] = m.not_(memo[node.operand])
            elif isinstance(node, ast.Binary) and node.op in _BOOLEAN:
                memo[node] = _BOOLEAN[node.op](m, memo[node.left], memo[node.right])
            else:
                raise ValueError(f"not a past formula: {ast.to_text(formula)}")
        return memo[formula]

    # -- monitor variables ------------------------------------------------------------

    def _variable(self, key: ast.Formula, role: str, init: bool) -> StateVar:
        var = self._vars.get((role, key))
        if var is None:
            name = f"{self.prefix}.{len(self._vars)}"
            var = StateVar(name, BOOL, f"{role} {ast.to_text(key)}")
            self._vars[(role, key)] = var
            self._init[name] = self.manager.const(init)
            self._next[name] = self._recurrence(key, role, var)
        return var

    def _recurrence(self, node: ast.Formula, role: str, var: StateVar) -> Expr:
        """The update of a monitor variable, over the monitors before the tick."""
        m = self.manager
        if role == "value of":
            return self.update(node)
        before = m.var(var.name, BOOL)
        if node.op == ast.YESTERDAY:
            operand = node.operand
            if ast.is_past_operator(operand) and operand.op != ast.HISTORICALLY:
                held = self._variable(operand, "past", False)  # already starts false
            else:
                held = self._variable(operand, "value of", False)
            return m.var(held.name, BOOL)
        if node.op == ast.ONCE:
            return m.or_(self.update(node.operand), before)
        if node.op == ast.HISTORICALLY:
            return m.and_(self.update(node.operand), before)
        return m.or_(self.update(node.right), m.and_(self.update(node.left), before))

    def _monitor_now(self, node: ast.Formula) -> Expr:
        var = self._variable(node, "past", node.op == ast.HISTORICALLY)
        return self.manager.var(var.name, BOOL)

    def _monitor_update(self, node: ast.Formula) -> Expr:
        var = self._variable(node, "past", node.op == ast.HISTORICALLY)
        return self._next[var.name]


_BOOLEAN = {
    ast.AND: lambda m, a, b: m.and_(a, b),
    ast.OR: lambda m, a, b: m.or_(a, b),
    ast.IMPLIES: lambda m, a, b: m.implies(a, b),
    ast.IFF: lambda m, a, b: m.iff(a, b),
}


def _postorder(formula: ast.Formula) -> list[ast.Formula]:
    order, stack, seen = [], [(formula, False)], set()
    while stack:
        node, expanded = stack.pop()
        if expanded:
            order.append(node)
        elif node not in seen:
            seen.add(node)
            stack.append((node, True))
            stack.extend((child, False) for child in reversed(ast.children(node)))
    return order
