"""Model-checking engines and the queries they answer.

An engine takes a query over a `TransitionSystem` and returns an `EngineResult`. Two
kinds of query cover every property the property language produces:

`SafetyQuery(system, bad, monitor, monitor_init, monitor_next)`
    Is a state where `bad` holds reachable? `bad` is an expression over the system's
    state variables and the monitor variables. The monitor variables (`StateVar`s) are
    extra state the property needs (past-time operators, bounded counters): each has a
    constant `monitor_init` value (its value before the first tick) and a
    `monitor_next` expression over the system's state variables *after* the tick and the
    monitor variables *before* it. `bad` is checked after every tick, on the new system
    state and the new monitor values; the state before the first tick is not checked.
    The answer is a shortest counterexample (fewest ticks).

`BuchiQuery(system, automaton, fairness, monitor, monitor_init, monitor_next)`
    Does the system have an infinite run accepted by `automaton`, a generalized Büchi
    automaton (`Automaton`) over the system's states, on which every `fairness`
    expression holds infinitely often? Monitor variables are as in `SafetyQuery`; the
    guards and the fairness expressions read them as `bad` does. The automaton reads,
    at position i, the state after tick i+1: it starts in one of `initial` before the first tick and takes an
    edge `(src, guard, dst)` whose guard holds in the new state at every tick. A run is
    accepted when it visits some state of every set in `accepting` infinitely often (no
    sets: every infinite run is accepted) and each fairness expression (over the
    system's state variables; NuSMV's JUSTICE) holds at infinitely many positions.
    Properties are checked by searching the product of the system with the automaton of
    the negated property; fairness assumptions G F p may be given either as part of the
    automaton or, much cheaper (the automaton does not have to count them), as `p` in
    `fairness`. An accepted run is a violation.

`EngineResult`
    `verdict` (HOLDS, VIOLATED, UNKNOWN), `trace` for VIOLATED: one `Step` per tick,
    `Step.inputs` the input values chosen in that tick and `Step.state` the state after
    it (names -> bool/int/enum string, over the full system, sliced variables included);
    `trace_init` the state before the first tick. A lasso (`loop_start` not None) means the
    run `trace[0:loop_start]` followed by `trace[loop_start:]` repeated forever: the tick
    after the last step leads back to the state of `trace[loop_start]`. `reason` says why
    a verdict is UNKNOWN and what was covered. `engine` names the engine that decided,
    `method` how ("breadth-first search", "bmc", "k-induction", "pdr", ...),
    `statistics` what it counted (by name: "states", "transitions", "depth", "k",
    "frames", "invariant size", ...), `slice` what the cone of influence kept, and
    `certificate`, for a proof that has one, the `engines.smt.certificate.Certificate`.

`Limits(max_states, timeout_s)` bound a search: reaching one gives UNKNOWN, never HOLDS.
`progress(states, depth, rate)`, if given, is called about once a second during long
searches.

`Session()` lets queries over one system share work: an engine keeps in it what it
derived from the system alone (for the explicit engine: the generated successor function
of each slice and the successors of the states it explored), so a second property over
the same slice costs only its own monitors and automaton. A session assumes the systems
it sees are not changed afterwards (they are frozen dataclasses over interned
expressions).
"""

from __future__ import annotations

import enum
from dataclasses import dataclass, field
from typing import Callable, Mapping, Sequence

from btverify.ir.query import Automaton, BuchiQuery, Query, SafetyQuery

__all__ = ["Automaton", "BuchiQuery", "Query", "SafetyQuery"]


class Verdict(enum.Enum):
    HOLDS = "HOLDS"
    VIOLATED = "VIOLATED"
    UNKNOWN = "UNKNOWN"




@dataclass(frozen=True, slots=True)
class Limits:
    """`max_states`: stop after exploring that many (product) states; `timeout_s`: stop
    after that many seconds. None: no limit."""

    max_states: int | None = None
    timeout_s: float | None = None


@dataclass(frozen=True, slots=True)
class Step:
    inputs: Mapping[str, object]
    state: Mapping[str, object]


@dataclass(frozen=True, slots=True)
class SliceSummary:
    """How many state variables and inputs the cone of influence of a query kept, and
    how many it removed (`constants`: state variables that never change, replaced by
    their value). `queries`: how many queries the cone is of (an engine that slices once
    for all the session's queries over a system reports their common cone)."""

    kept_state: int
    kept_inputs: int
    removed_state: int
    removed_inputs: int
    constants: int
    queries: int = 1

    @classmethod
    def of(cls, cut, queries: int = 1) -> "SliceSummary":
        """The summary of a `btverify.ir.coi.Slice` made for `queries` queries."""
        kept = cut.system
        return cls(len(kept.state_vars), len(kept.inputs), len(cut.removed_state),
                   len(cut.removed_inputs), len(cut.constants), queries)

    def describe(self) -> str:
        affected = ("the property" if self.queries == 1 else
                    f"any of the run's {self.queries} queries (its properties, built-in "
                    "checks and vacuity probes share one slice)")
        return (f"kept {self.kept_state} state variables and {self.kept_inputs} inputs; "
                f"removed {self.removed_state} state variables, "
                f"{self.removed_inputs} inputs and {self.constants} constants "
                f"that cannot affect {affected}")


@dataclass
class EngineResult:
    verdict: Verdict
    trace: list[Step] = field(default_factory=list)
    trace_init: Mapping[str, object] | None = None
    loop_start: int | None = None
    seconds: float = 0.0
    reason: str = ""
    engine: str = ""
    method: str = ""
    statistics: dict[str, int | float] = field(default_factory=dict)
    slice: SliceSummary | None = None
    certificate: object = None

    def describe_method(self) -> str:
        """`engine (method, statistic=value, ...)`: which engine decided and how."""
        shown = ", ".join(f"{k}={v}" for k, v in self.statistics.items()
                          if k in _SHOWN_STATISTICS)
        detail = ", ".join(p for p in (self.method, shown) if p)
        return f"{self.engine} ({detail})" if detail else self.engine


_SHOWN_STATISTICS = ("k", "frames", "invariant size", "reachable", "diameter", "depth")


Progress = Callable[[int, int, float], None]


class Session:
    """Work shared by the queries of one run, by engine (see the module docstring).
    `queries`, if given, are the queries the session will be asked: an engine may
    prepare for all of them at once (the explicit engine slices a system by the cone of
    influence of all the session's queries over it, so that they share one core)."""

    def __init__(self, queries: Sequence[Query] = ()):
        self.queries = tuple(queries)
        self.store: dict[str, object] = {}


def check(query: Query, limits: Limits = Limits(), progress: Progress | None = None,
          engine: str = "explicit", session: Session | None = None) -> EngineResult:
    """Answer `query` with the engine registered as `engine` (`engines.registry`)."""
    from btverify.engines.registry import engine_named
    return engine_named(engine).run(query, limits, progress, session)
