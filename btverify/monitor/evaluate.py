"""Evaluating properties on a recorded run, tick by tick.

A log of status changes shows, for each tick and node (matched by uid):

* `status(n)`, `running(n)`: the status after the tick (the last change, else the one
  before). As in the model, the root is IDLE after a tick in which it completed;
* `started(n)`: a change to RUNNING, SUCCESS or FAILURE from a status other than
  RUNNING (the node was ticked while not running);
* `halted(n)`: a change from RUNNING straight to IDLE;
* `returned(n) == S` for S in SUCCESS, FAILURE, SKIPPED: its last change to RUNNING,
  SUCCESS, FAILURE or SKIPPED in the tick was to S.

What a log cannot show makes a property *not monitorable*, with the reason: `ticked(n)`
and `returned(n)` compared with RUNNING or NONE (a running node ticked again changes
nothing, so leaves no trace), world variables, sensors and blackboard entries (not in
the log), and liveness properties (no finite log violates them). A safety property is
monitored by its bad-prefix past formula (`btverify.properties.safety`, as the model
checker searches for it): the first tick where it holds is the violation, the tick at
which the model checker's counterexample for the same run ends.
"""

from __future__ import annotations

from dataclasses import dataclass

from btverify.errors import InternalError
from btverify.monitor.recording import Change
from btverify.properties import ast
from btverify.script import ast as script

OBSERVED_RETURNS = ("SUCCESS", "FAILURE", "SKIPPED")
STATUS_NAMES = ("IDLE", "RUNNING", "SUCCESS", "FAILURE", "SKIPPED")


class NotMonitorable(Exception):
    """The reason a property cannot be evaluated on a log."""


@dataclass(frozen=True)
class Observed:
    """What one tick of a log shows (see the module docstring), by node uid."""

    status: dict
    started: frozenset
    halted: frozenset
    returned: dict


def observe(ticks: list[tuple[Change, ...]], root_uid: int) -> list[Observed]:
    status: dict[int, str] = {}
    observed = []
    for changes in ticks:
        started, halted, returned = set(), set(), {}
        for change in changes:
            before = status.get(change.uid, "IDLE")
            if change.status in ("RUNNING", "SUCCESS", "FAILURE") and before != "RUNNING":
                started.add(change.uid)
            if change.status == "IDLE" and before == "RUNNING":
                halted.add(change.uid)
            if change.status != "IDLE":
                returned[change.uid] = change.status
            status[change.uid] = change.status
        after = dict(status)
        if after.get(root_uid) in ("SUCCESS", "FAILURE"):
            after[root_uid] = "IDLE"
            status[root_uid] = "IDLE"
        observed.append(Observed(after, frozenset(started), frozenset(halted), returned))
    return observed


class Evaluator:
    """The atoms of one property over the observed ticks; `resolve(text, expr)` gives
    the uid of the node a property names."""

    def __init__(self, resolve):
        self.resolve = resolve

    # -- monitorability -------------------------------------------------------------

    def check(self, formula: ast.Formula) -> None:
        for node in ast.walk(formula):
            if isinstance(node, ast.Atom):
                self._check(node.expr)

    def _check(self, expr: script.Expr) -> None:
        if isinstance(expr, script.Call):
            if expr.name == "ticked":
                raise NotMonitorable("ticked(...): a node ticked again while running "
                                     "changes no status, so a log does not show it")
            if expr.name == "returned" and len(expr.args) == 2:
                self._returned_constant(expr.args[1])
            self.resolve(self._node_text(expr.args[0]), expr)
            return
        if isinstance(expr, script.Comparison):
            for op, left, right in zip(expr.ops, expr.operands, expr.operands[1:]):
                if op not in ("==", "!="):
                    raise NotMonitorable(f"the comparison {op}: a log has statuses only")
                for a, b in ((left, right), (right, left)):
                    if isinstance(a, script.Call) and a.name == "returned" and len(a.args) == 1:
                        self._returned_constant(b)
            for operand in expr.operands:
                self._check(operand)
            return
        if isinstance(expr, script.Unary) and expr.op == "!":
            self._check(expr.operand)
            return
        if isinstance(expr, script.Binary) and expr.op in ("&&", "||"):
            self._check(expr.left)
            self._check(expr.right)
            return
        if isinstance(expr, script.Name) and expr.key in STATUS_NAMES:
            return
        if isinstance(expr, script.Literal) and isinstance(expr.value, bool):
            return
        if isinstance(expr, script.Name):
            raise NotMonitorable(f"it reads {expr.key}, which a log of node statuses does "
                                 "not record")
        raise NotMonitorable("an expression a log of node statuses cannot evaluate")

    @staticmethod
    def _returned_constant(expr: script.Expr) -> None:
        text = expr.key if isinstance(expr, script.Name) else getattr(expr, "value", None)
        if text not in OBSERVED_RETURNS:
            raise NotMonitorable(f"returned(...) == {text}: a node that keeps running, or "
                                 "is not ticked, leaves no trace in a log")

    @staticmethod
    def _node_text(arg: script.Expr) -> str:
        if isinstance(arg, script.Name):
            return arg.key
        if isinstance(arg, script.Literal) and isinstance(arg.value, str):
            return arg.value
        raise NotMonitorable("a node argument that is not a name or path")

    # -- values ---------------------------------------------------------------------

    def value(self, expr: script.Expr, tick: Observed):
        if isinstance(expr, script.Call):
            uid = self.resolve(self._node_text(expr.args[0]), expr)
            if expr.name == "running":
                return tick.status.get(uid, "IDLE") == "RUNNING"
            if expr.name == "status":
                return tick.status.get(uid, "IDLE")
            if expr.name == "started":
                return uid in tick.started
            if expr.name == "halted":
                return uid in tick.halted
            returned = tick.returned.get(uid)
            if len(expr.args) == 2:
                return returned == self.value(expr.args[1], tick)
            return returned
        if isinstance(expr, script.Comparison):
            values = [self.value(o, tick) for o in expr.operands]
            return all((a == b) == (op == "==")
                       for op, a, b in zip(expr.ops, values, values[1:]))
        if isinstance(expr, script.Unary):
            return not self.value(expr.operand, tick)
        if isinstance(expr, script.Binary):
            left = self.value(expr.left, tick)
            if expr.op == "&&":
                return left and self.value(expr.right, tick)
            return left or self.value(expr.right, tick)
        if isinstance(expr, script.Name):
            return expr.key
        return expr.value


def first_violation(bad: ast.Formula, evaluator: Evaluator,
                    observed: list[Observed]) -> int | None:
    """The first tick (1-based) at which the past formula `bad` holds, if any."""
    order = _postorder(bad)
    previous: dict = {}
    for index, tick in enumerate(observed):
        now: dict = {}
        for node in order:
            now[node] = _step(node, now, previous, index, evaluator, tick)
        if now[bad]:
            return index + 1
        previous = now
    return None


def _step(node, now, previous, index, evaluator, tick) -> bool:
    if isinstance(node, ast.Const):
        return node.value
    if isinstance(node, ast.Atom):
        return bool(evaluator.value(node.expr, tick))
    if isinstance(node, ast.Unary):
        operand = now[node.operand]
        if node.op == ast.NOT:
            return not operand
        if node.op == ast.YESTERDAY:
            return index > 0 and previous[node.operand]
        if node.op == ast.ONCE:
            return operand or (index > 0 and previous[node])
        if node.op == ast.HISTORICALLY:
            return operand and (index == 0 or previous[node])
    if isinstance(node, ast.Binary):
        left, right = now[node.left], now[node.right]
        if node.op == ast.AND:
            return left and right
        if node.op == ast.OR:
            return left or right
        if node.op == ast.IMPLIES:
            return (not left) or right
        if node.op == ast.IFF:
            return left == right
        if node.op == ast.SINCE:
            return right or (left and index > 0 and previous[node])
    raise InternalError(f"`{ast.to_text(node)}` is not a past formula")


def _postorder(formula: ast.Formula) -> list:
    seen, order, stack = set(), [], [(formula, False)]
    while stack:
        node, done = stack.pop()
        if done:
            if node not in seen:
                seen.add(node)
                order.append(node)
            continue
        stack.append((node, True))
        stack.extend((child, False) for child in reversed(ast.children(node)))
    return order
