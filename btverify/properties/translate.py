"""From a property to the query an engine answers.

`query_for(system, formula, assumptions, atom)`:

* a safety property (`btverify.properties.safety`) becomes a `SafetyQuery`: its bad
  states as a past formula, the past formula as monitors. Fairness assumptions are not
  used: they constrain only infinite behaviour, and a bad prefix is a violation as soon as
  it is reachable (a spec whose assumptions rule out some finite prefixes is outside what
  `assume` is for);
* any other property becomes a `BuchiQuery`: the generalized Büchi automaton of
  `assumptions && !property`, with the monitors of its past subformulas. An accepted
  run is a fair run that violates the property.

`alive` (TRUE by default) says that the run is still going in a state: the compiled tree
gives `!error`, since the tick that throws ends the run. A safety property is judged on
the states before the throw only; a Büchi run cannot pass a state without successors,
and `alive` is also given as a fairness condition (true on every state of such a run),
so that the engine's cone of influence keeps what makes those states dead ends.

`atom(a)` is the IR expression of an atom (`btverify.compiler.atoms` builds it from a
compiled tree); the translation itself knows nothing about trees.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

from btverify.ir.query import BuchiQuery, Query, SafetyQuery
from btverify.ir.expr import Expr
from btverify.ir.system import TransitionSystem
from btverify.properties import ast
from btverify.properties.buchi import automaton
from btverify.properties.past import PastEncoder
from btverify.properties.safety import bad_formula

SAFETY = "safety"
LIVENESS = "liveness"


@dataclass(frozen=True)
class Translation:
    """The query, its kind (SAFETY or LIVENESS), and the formula it searches for: the
    bad-state past formula, or `assumptions && !property`."""

    kind: str
    query: Query
    searched: ast.Formula
    monitor_names: tuple[str, ...]


def query_for(system: TransitionSystem, formula: ast.Formula,
              assumptions: Sequence[ast.Formula],
              atom: Callable[[ast.Atom], Expr], alive: Expr | None = None) -> Translation:
    encoder = PastEncoder(system.manager, atom)
    bad = bad_formula(formula)
    if bad is not None:
        bad_expr = encoder.now(bad)
        if alive is not None:
            bad_expr = system.manager.and_(bad_expr, alive)
        monitors = encoder.monitors()
        query = SafetyQuery(system, bad_expr, monitors.variables, monitors.init,
                            monitors.next)
        return Translation(SAFETY, query, bad, tuple(v.name for v in monitors.variables))
    searched: ast.Formula = ast.Unary(ast.NOT, formula)
    for assumption in reversed(assumptions):
        searched = ast.Binary(ast.AND, assumption, searched)
    aut = automaton(searched, system.manager, encoder.now)
    monitors = encoder.monitors()
    fairness = (alive,) if alive is not None and not alive.is_true else ()
    query = BuchiQuery(system, aut, fairness=fairness, monitor=monitors.variables,
                       monitor_init=monitors.init, monitor_next=monitors.next)
    return Translation(LIVENESS, query, searched, tuple(v.name for v in monitors.variables))
