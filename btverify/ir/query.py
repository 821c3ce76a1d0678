"""The questions an engine answers about a `TransitionSystem`: `SafetyQuery` (is a bad
state reachable?) and `BuchiQuery` (is there an accepted infinite run?), with the
`Automaton` a Büchi query composes with the system. What each field means is stated in
`btverify.engines`, which answers them; the property language (`btverify.properties`)
builds them without depending on any engine.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

from btverify.ir.expr import Expr
from btverify.ir.system import StateVar, TransitionSystem


@dataclass(frozen=True)
class SafetyQuery:
    system: TransitionSystem
    bad: Expr
    monitor: tuple[StateVar, ...] = ()
    monitor_init: Mapping[str, Expr] = field(default_factory=dict)
    monitor_next: Mapping[str, Expr] = field(default_factory=dict)


@dataclass(frozen=True)
class Automaton:
    """A generalized Büchi automaton whose edge guards are expressions over the state
    variables of the system it is composed with. States are any hashable labels."""

    states: tuple
    initial: tuple
    edges: tuple[tuple[object, Expr, object], ...]
    accepting: tuple[frozenset, ...] = ()


@dataclass(frozen=True)
class BuchiQuery:
    system: TransitionSystem
    automaton: Automaton
    fairness: tuple[Expr, ...] = ()
    monitor: tuple[StateVar, ...] = ()
    monitor_init: Mapping[str, Expr] = field(default_factory=dict)
    monitor_next: Mapping[str, Expr] = field(default_factory=dict)


Query = SafetyQuery | BuchiQuery
