"""Vacuity: a property that holds only because what it speaks about never happens.

A proof of `G (p -> q)` says nothing when `p` never happens. `Probes(compilation,
formula)` lists, for one property, the questions that would show its proof vacuous,
each a query on the same compiled system (answered in the same `engines.Session`):

* its *triggers*: for every implication `p -> q` that the property requires at every
  position (`G (p -> q)`, also under conjunctions and nested `G`), with `p` a past
  formula, the trigger is unreachable iff `G !p` holds (a safety query);
* its *nodes*: a node one of its atoms names (`running(n)`, `started(n)`, ...) that is
  never ticked, iff `G !ticked(n)` holds;
* its *slice*: the cone of influence of the property's own query keeps no state
  variable of the tree, so the verdict does not depend on the tree at all.

Only a probe that HOLDS makes the property vacuous; a probe stopped by a limit proves
nothing and is not reported. The probes' atoms are compiled when `Probes` is made; their
queries are over a system that declares the observations they read
(`Compilation.observing`).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

from btverify import engines
from btverify.engines import explicit
from btverify.ir.coi import cone_of_influence
from btverify.properties import ast
from btverify.compiler.atoms import AtomCompiler
from btverify.properties.translate import query_for
from btverify.report.model import PropertyResult
from btverify.script import ast as script
from btverify.spec.model import Source


@dataclass(frozen=True)
class _Never:
    """`G !what`: if it holds, the property is vacuous for `reason`."""

    reason: str
    formula: ast.Formula


def triggers(formula: ast.Formula) -> list[ast.Formula]:
    """The past antecedents `p` of the implications `p -> q` that `formula` requires
    at every position."""
    if isinstance(formula, ast.Unary) and formula.op == ast.GLOBALLY and formula.bound is None:
        return _required(formula.operand)
    if isinstance(formula, ast.Binary) and formula.op == ast.AND:
        return triggers(formula.left) + triggers(formula.right)
    return []


def _required(formula: ast.Formula) -> list[ast.Formula]:
    """Antecedents of implications that hold at each position where `formula` holds."""
    if isinstance(formula, ast.Binary) and formula.op == ast.IMPLIES:
        return [formula.left] if ast.is_past(formula.left) else []
    if isinstance(formula, ast.Binary) and formula.op == ast.AND:
        return _required(formula.left) + _required(formula.right)
    if isinstance(formula, ast.Unary) and formula.op == ast.GLOBALLY and formula.bound is None:
        return _required(formula.operand)
    return []


def _never(what: ast.Formula) -> ast.Formula:
    return ast.Unary(ast.GLOBALLY, ast.Unary(ast.NOT, what))


class Probes:
    """The vacuity probes of one property (`formula`, written at `source`)."""

    def __init__(self, compilation, source: Source, formula: ast.Formula):
        compiler = AtomCompiler(compilation, source)
        self.atoms = {a: compiler(a) for a in ast.walk(formula) if isinstance(a, ast.Atom)}
        nevers = [_Never(f"its trigger `{ast.to_text(p)}` never happens "
                         f"(`{ast.to_text(_never(p))}` holds)", _never(p))
                  for p in dict.fromkeys(triggers(formula))]
        for inst in compiler.nodes:
            ticked = ast.Atom(_ticked_call(inst.path))
            self.atoms[ticked] = compilation.event("ticked", inst)
            nevers.append(_Never(f"node {inst.path} ({inst.node.location}) is never ticked",
                                 _never(ticked)))
        self.nevers = tuple(nevers)
        self._queries: list | None = None

    def queries(self, system) -> list:
        """The probes' queries over `system`, which declares the observations of
        `atoms`; made on the first call."""
        if self._queries is None:
            self._queries = [query_for(system, never.formula, [], self.atoms.__getitem__).query
                             for never in self.nevers]
        return self._queries

    def judge(self, result: PropertyResult, query: engines.Query,
              session: engines.Session, limits: engines.Limits) -> PropertyResult:
        """`result` with the reasons it is vacuous, if it HOLDS and any probe does."""
        if result.verdict is not engines.Verdict.HOLDS:
            return result
        reasons = []
        if not cone_of_influence(query.system, _targets(query)).system.state_vars:
            reasons.append("its slice keeps no state variable: it holds whatever the "
                           "tree does")
        for never, probe in zip(self.nevers, self.queries(query.system)):
            answer = explicit.check(probe, limits, None, session, trace=False)
            if answer.verdict is engines.Verdict.HOLDS:
                reasons.append(never.reason)
        return replace(result, vacuous=tuple(reasons)) if reasons else result


def _ticked_call(path: str) -> script.Call:
    return script.Call("ticked", (script.Literal(path),))


def _targets(query: engines.Query) -> list:
    if isinstance(query, engines.SafetyQuery):
        labels = [query.bad]
    else:
        labels = [guard for _, guard, _ in query.automaton.edges] + list(query.fairness)
    return labels + list(query.monitor_next.values())
