"""The explicit-state engine: exhaustive exploration of the reachable states.

A query is explored on the cone of influence (`btverify.ir.coi`) of its labels and
monitor updates. Its state variables are split (`_Core`) into *drivers*, which the
next tick reads, and *outputs* (observations of the tick that only the labels and
monitors read); a search state is the drivers and the monitors (for Büchi, followed by
the fairness bits and one byte of automaton state, starting in a pre-initial state and
paired with every edge out of it whose guard label is set). One generated function
(`btverify.ir.codegen.compile_on_demand`) gives the distinct successors of a search
state, the label bits of each (`bad` for safety; the automaton's edge guards then the
fairness expressions for Büchi) and the input codes of one transition to it; it reads
the inputs on demand, so an input the query does not need in a state (a sensor sample
no label reads there) is not enumerated. Nothing is kept across the queries of a
`Session`.

Safety: breadth-first search gives a shortest path to a `bad` state. The safety
queries of a `Session` without monitors over one system have the core's states as
their search states: the first one asked searches for all of them at once
(`_searched_together`), each label's answer the path and figures its own search would
have found, since the states are explored in the same order. Büchi: a product
state's *marks* are the accepting sets of its automaton state and the fairness
expressions true in its state; the reachable graph is stored (state ids, successor
lists), its strongly connected components computed (iterative Tarjan), and a component
that is non-trivial and carries every mark yields a lasso: a shortest path to it, then
a cycle through each mark.

Counterexamples are rebuilt on the full system (`btverify.engines.rebuild`), so traces
show every variable and every input that mattered. States are `bytes`, each kept
variable in as many bytes as its values need (`btverify.ir.codegen`), the automaton
state in one byte (an automaton of more than 255 states is UNKNOWN here, for the smt
engine). Reaching `Limits` gives UNKNOWN; the deadline is also checked inside the
enumeration of a state's inputs and while a counterexample is rebuilt.
"""

from __future__ import annotations

import sys
import time
from collections import deque
from dataclasses import dataclass
from operator import itemgetter

from btverify.engines import (
    Automaton, BuchiQuery, EngineResult, Limits, Progress, Query, SafetyQuery, Session,
    SliceSummary, Verdict,
)
from btverify.engines.rebuild import RebuildTimeout, SliceMove, rebuild
from btverify.errors import InternalError
from btverify.ir.codegen import (
    CompiledSystem, DeadlineReached, TooManyPaths, compile_on_demand, compile_system, decode,
    state_bytes, unpack,
)
from btverify.ir.coi import Slice, cone_of_influence
from btverify.ir.image import compile_image
from btverify.ir.regional import compile_regional
from btverify.ir.relevance import Samples
from btverify.ir.expr import Expr, evaluate_all, free_vars, sort_size, substitute_all
from btverify.ir.system import StateVar, TransitionSystem

_PROGRESS_EVERY_S = 1.0

_METHOD = {True: "breadth-first search", False: "strongly connected components"}



class _Budget:
    def __init__(self, limits: Limits, progress: Progress | None):
        self.limits = limits
        self.progress = progress
        self.start = time.perf_counter()
        self.last_report = self.start
        self.exceeded = ""
        self.deadline = None if limits.timeout_s is None else self.start + limits.timeout_s

    def check(self, states: int, depth: int) -> bool:
        """False (and `exceeded` set) once a limit is reached."""
        now = time.perf_counter()
        if self.limits.max_states is not None and states >= self.limits.max_states:
            self.exceeded = f"state limit {self.limits.max_states} reached"
        elif self.limits.timeout_s is not None and now - self.start >= self.limits.timeout_s:
            self.exceeded = f"timeout of {self.limits.timeout_s} s reached"
        if self.progress is not None and now - self.last_report >= _PROGRESS_EVERY_S:
            self.progress(states, depth, states / max(now - self.start, 1e-9))
            self.last_report = now
        return not self.exceeded

    @property
    def seconds(self) -> float:
        return time.perf_counter() - self.start


def check(query: Query, limits: Limits = Limits(), progress: Progress | None = None,
          session: Session | None = None, *, trace: bool = True) -> EngineResult:
    """The explicit engine's answer to `query`; with `trace=False` a violation comes
    without its counterexample (for callers that need the verdict only: the vacuity
    probes), so none is rebuilt."""
    if isinstance(query, SafetyQuery):
        product = None
        labels = [query.bad]
    elif isinstance(query, BuchiQuery):
        product = _product(query.automaton, len(query.fairness))
        labels = product.guards + list(query.fairness)
    else:
        raise TypeError(f"not a query: {query!r}")
    budget = _Budget(limits, progress)
    updates = [query.monitor_next[v.name] for v in query.monitor]
    cut = cone_of_influence(query.system, labels + updates + _shared(session, query))
    on_demand = _free_choices(cut.system) > _ON_DEMAND_FROM
    sharing = max(1, sum(1 for other in session.queries if other.system is query.system))
    if on_demand:
        cut = cone_of_influence(query.system, labels + updates)
        sharing = 1
    result = EngineResult(Verdict.HOLDS, engine="explicit", method=_METHOD[product is None],
                          slice=SliceSummary.of(cut, sharing))
    too_large = _too_large(cut, query, product, limits)
    if too_large:
        result.verdict, result.reason = Verdict.UNKNOWN, too_large
        result.seconds = budget.seconds
        return result
    targets = list(cut.targets)
    if on_demand:
        core = _Core(cut.system)
        successors = _OnDemand(core, query.monitor, query.monitor_init,
                               targets[len(labels):], targets[:len(labels)], budget.deadline,
                               limits.max_states)
    else:
        core = _core(session or Session(), query.system, cut)
        core.deadline = budget.deadline
        core.most = limits.max_states
        successors = _Enumerated(core, query.monitor, query.monitor_init,
                                 targets[len(labels):], targets[:len(labels)])
    search = _Search(core, successors, budget)
    try:
        way = product
        if product is None and not on_demand and not query.monitor:
            way = _searched_together(session, query, cut, core, budget, limits)
            if way is not None:
                search.adopt(way)
        _search(query, core, search, way, budget, result, trace)
    except (DeadlineReached, RebuildTimeout):
        budget.exceeded = f"timeout of {limits.timeout_s} s reached"
        result.verdict, result.trace, result.trace_init = Verdict.HOLDS, [], None
    except TooManyPaths:
        budget.exceeded = (f"state limit {limits.max_states} reached while listing the "
                           "successors of one state")
        result.verdict, result.trace, result.trace_init = Verdict.HOLDS, [], None
    result.statistics = {"states": search.states, "transitions": search.transitions,
                         "depth": search.depth, "bytes per state": search.bytes_per_state()}
    if result.verdict is Verdict.HOLDS and budget.exceeded:
        result.verdict = Verdict.UNKNOWN
        result.reason = (f"{budget.exceeded} after {search.states} states, depth "
                         f"{search.depth}; no violation among them")
    result.seconds = budget.seconds
    return result


def _search(query: Query, core: "_Core", search: "_Search", way, budget: _Budget,
            result: EngineResult, trace: bool) -> None:
    """Search (`way`: None for a safety query, its `_Product` for a Büchi one, or the
    `_Reached` of a safety query already searched), and for a violation rebuild the
    counterexample into `result` (when `trace`)."""
    product = way if isinstance(way, _Product) else None
    if isinstance(way, _Reached):
        path, loop_start = way.path, None
    elif product is None:
        path = search.reach_bad()
        loop_start = None
    else:
        path, loop_start = search.fair_lasso(product)
    if path is not None and not trace:
        result.verdict = Verdict.VIOLATED
    elif path is not None:
        steps = search.safety_steps(path) if product is None else \
            search.lasso_steps(path, product)
        result.trace_init, result.trace, result.loop_start = rebuild(
            query.system, core.system, core.decode(path[0][:core.width]),
            steps, loop_start, budget.deadline)
        result.verdict = Verdict.VIOLATED


_MAX_INITIAL_STATES = 1_000_000
_AUTOMATON_STATES = 255
"""Most automaton states: one byte holds them and the pre-initial state."""


def _too_large(cut: Slice, query: Query, product, limits: Limits) -> str:
    """Why the explicit engine cannot take this query ("" when it can): it encodes the
    automaton state in one byte, and it enumerates the initial states."""
    if product is not None and product.pre > _AUTOMATON_STATES:
        return (f"the property's automaton has {product.pre} states; the explicit engine "
                f"encodes the automaton state in one byte (at most {_AUTOMATON_STATES})")
    initial = 1
    for v in cut.system.state_vars:
        if v.name not in cut.system.init:
            initial *= sort_size(v.sort)
    bound = min(limits.max_states or _MAX_INITIAL_STATES, _MAX_INITIAL_STATES)
    if initial > bound:
        return f"{initial} initial states, more than the {bound} the search may explore"
    return ""


# --------------------------------------------------------------------------- parts

class _Core:
    """The slice's state variables split into *drivers*, read by some next-state
    function, guard or constraint of the slice, and *outputs*, read only by the
    query's labels and monitors (observations of the tick: a sensor sample, a node
    started). A search state holds the drivers only: two states that differ in outputs
    alone have the same successors. `system` is the slice with the drivers first."""

    def __init__(self, cut: TransitionSystem):
        read = cut.input_constraint.support
        for e in cut.next.values():
            read |= e.support
        for i in cut.inputs:
            read |= i.guard.support
        drivers = tuple(v for v in cut.state_vars if cut.var(v.name).support & read)
        driving = {v.name for v in drivers}
        outputs = tuple(v for v in cut.state_vars if v.name not in driving)
        self.system = TransitionSystem(cut.manager, drivers + outputs, cut.inputs, cut.init,
                                       cut.next, cut.input_constraint)
        self.drivers = drivers
        self.width = state_bytes([v.sort for v in drivers])

    def decode(self, state: bytes) -> dict:
        """The drivers of a search state, by name."""
        return {v.name: decode(v.sort, c)
                for v, c in zip(self.drivers, unpack([v.sort for v in self.drivers], state))}

    def move(self, state: bytes, codes: tuple) -> SliceMove:
        """The transition of the slice from a search state with these input codes (an
        input whose guard is false at code 0, its first value)."""
        values = self.decode(state)
        chosen = {i.name: decode(i.sort, c) for i, c in zip(self.system.inputs, codes)}
        values.update(chosen)
        variables = self.system.state_vars
        after = evaluate_all([self.system.next[v.name] for v in variables], values)
        return SliceMove(chosen, {v.name: a for v, a in zip(variables, after)})


_ON_DEMAND_FROM = 64
"""Queries whose slice (with the session's other queries) has always-active inputs
(guard true) of more valuations than this are searched on their own slice, with inputs
read on demand (`_OnDemand`); the others enumerate their inputs
(`_Enumerated`), whose evaluation reuses what the earlier inputs computed and whose
core successors a `Session` shares between queries."""


def _free_choices(cut: TransitionSystem) -> int:
    """The valuations of the inputs of `cut` whose guard is true."""
    count = 1
    for i in cut.inputs:
        if i.guard.is_true:
            count *= sort_size(i.sort)
    return count


class _OnDemand:
    """Successors of search states (drivers then monitors) by one on-demand function
    (`compile_on_demand`): each distinct successor with the bits of `labels` (over
    the slice's variables and the monitors after the tick) and the input codes of one
    transition to it."""

    def __init__(self, core: _Core, monitor: tuple[StateVar, ...], monitor_init,
                 updates: list[Expr], labels: list[Expr], deadline: float | None,
                 most: int | None = None):
        system = core.system
        m = system.manager
        after = {v.name: system.next[v.name] for v in system.state_vars}
        monitors_after = substitute_all(updates, after)
        after.update((v.name, e) for v, e in zip(monitor, monitors_after))
        nexts = {v.name: system.next[v.name] for v in core.drivers}
        nexts.update((v.name, e) for v, e in zip(monitor, monitors_after))
        init = {v.name: system.init[v.name] for v in core.drivers if v.name in system.init}
        search = TransitionSystem(m, core.drivers + tuple(monitor), system.inputs,
                                  {**init, **monitor_init}, nexts, system.input_constraint)
        self.compiled = compile_on_demand(search, substitute_all(labels, after))
        self.core = core
        self.deadline = deadline
        self.most = most

    def initial_states(self) -> list[bytes]:
        return self.compiled.initial_states()

    def observed(self, state: bytes) -> list[tuple[bytes, int]]:
        compiled = self.compiled
        return [(u, bits) for u, bits, _ in
                compiled.successors(state, compiled.limits, self.deadline, self.most)]

    def moves(self, here: bytes, there: bytes):
        """The (move of the slice, label bits) of transitions from `here` to `there`."""
        compiled = self.compiled
        for u, bits, codes in compiled.successors(here, compiled.limits, self.deadline):
            if u == there:
                yield self.core.move(here[:self.core.width], codes), bits


class _CoreSuccessors(_Core):
    """A `_Core` with the generated enumeration of its slice's successors (for a slice
    of `_REGIONAL_FROM` state variables or more with few sensor samples, the regional
    function of `btverify.ir.regional`, which lists the same successors evaluating
    only what the tick touches), and the distinct successors (next drivers and
    outputs, input codes) of the states expanded so far, kept for the session's next
    query over the same slice. A state with
    `_LAYERED_FROM` input valuations or more has its successors from the slice's
    layered image (`btverify.ir.image`) instead: the same list, without walking every
    valuation. Once the layers took less CPU time for such a state than its first
    `_LAYERED_FROM` valuations had, every later state goes to the layers directly.
    From its `_RELEVANCE_FROM`th state, a core enumerates its sensor samples only
    where they matter (`btverify.ir.relevance`), the skipped valuations filled in: the
    same list."""

    def __init__(self, cut: TransitionSystem):
        super().__init__(cut)
        system = self.system
        self._order = None
        self._unpermuted = _same
        """Input codes of the compiled order in the slice's order (the compiled
        order can put the sensors last)."""
        self.samples: Samples | None = None
        self.regional = (compile_regional(system)
                         if len(system.state_vars) >= _REGIONAL_FROM
                         and _free_choices(system) <= _REGIONAL_FREE_CHOICES else None)
        if self.regional is not None:
            self.compiled = self.regional
        else:
            self._order = _sensors_last(system)
            if self._order is not None:
                inverse = [0] * len(self._order)
                for at, k in enumerate(self._order):
                    inverse[k] = at
                self._unpermuted = itemgetter(*inverse)
                system = TransitionSystem(
                    system.manager, system.state_vars,
                    tuple(system.inputs[k] for k in self._order),
                    system.init, system.next, system.input_constraint)
            self.compiled = compile_system(system)
        self.enumerated = 0
        self.layers: CompiledSystem | None = None
        self.layered_only = False
        self._pad = bytes(state_bytes([v.sort for v in self.system.state_vars]) - self.width)
        self.known: dict[bytes, list[tuple[bytes, tuple]]] = {}
        self.cached = 0
        self.deadline: float | None = None
        self.most: int | None = None
        """The most entries a layer of `layers` may have (`TooManyPaths` beyond)."""

    def successors(self, state: bytes) -> list[tuple[bytes, tuple]]:
        known = self.known.get(state)
        if known is not None:
            return known
        if self.layered_only:
            known = self._layered(state)
        else:
            started = time.process_time()
            try:
                known = self._enumerated(state)
            except TooManyPaths:
                enumerating = time.process_time() - started
                if self.layers is None:
                    self.layers = compile_image(self.system)
                started = time.process_time()
                known = self._layered(state)
                self.layered_only = time.process_time() - started < enumerating
        if self.cached < _CACHED_TRANSITIONS:
            self.known[state] = known
            self.cached += len(known)
        return known

    def _layered(self, state: bytes) -> list[tuple[bytes, tuple]]:
        layers = self.layers
        return [(t, codes) for t, _, codes in
                layers.successors(state + self._pad, layers.limits, self.deadline,
                                  self.most)]

    def _enumerated(self, state: bytes) -> list[tuple[bytes, tuple]]:
        """The distinct successors of `state` by the enumeration, each with its first
        input valuation in the slice's order; `TooManyPaths` past `_LAYERED_FROM`
        valuations (paths, for the regional function)."""
        self.enumerated += 1
        if self.enumerated == _RELEVANCE_FROM and self.regional is None:
            self.samples = Samples(self.compiled.system)
            if self.samples.relevance:
                self.compiled = compile_system(self.compiled.system,
                                               relevance=self.samples.relevance)
        compiled = self.compiled
        found = compiled.successors(state + self._pad, compiled.limits, self.deadline,
                                    _LAYERED_FROM)
        if self.regional is not None:  # already distinct, in order, with their codes
            return found
        skipping = self.samples is not None and self.samples.relevance
        if skipping:
            found = self.samples.filled(found)
        if self._order is not None or skipping:  # filled items come out of order
            unpermuted = self._unpermuted
            found = sorted(((t, unpermuted(codes)) for t, _, codes, _ in found),
                           key=_by_codes)
        else:
            found = [(t, codes) for t, _, codes, _ in found]
        distinct: dict[bytes, tuple[bytes, tuple]] = {}
        for t, codes in found:
            if t not in distinct:
                distinct[t] = (t, codes)
        return list(distinct.values())


def _same(codes: tuple) -> tuple:
    return codes


def _by_codes(item: tuple[bytes, tuple]) -> tuple:
    return item[1]


def _sensors_last(system: TransitionSystem) -> list[int] | None:
    """An order of the inputs for the enumeration with the always-active ones (guard
    true: sensor samples) and the inputs whose guard reads one of them last, each
    group in the system's order (so a guard still reads earlier inputs only); None
    when that is the system's order. The odometer grows the last input first and
    recomputes what follows the input that changed: with the sensors last, a sensor's
    next value recomputes only what reads the sensors. Every valuation is enumerated
    either way, once; sorted by their codes in the system's order they come out as
    the system's order would enumerate them."""
    inputs = system.inputs
    late: set[str] = set()
    for i in inputs:
        if i.guard.is_true or (late and any(v.value in late for v in free_vars(i.guard))):
            late.add(i.name)
    order = ([k for k, i in enumerate(inputs) if i.name not in late]
             + [k for k, i in enumerate(inputs) if i.name in late])
    return None if order == list(range(len(inputs))) else order


_LAYERED_FROM = 4096
"""Input valuations of one state from which a core computes its successors by layers
(`btverify.ir.image`; None: never). The layers cost the distinct partial ticks after
each input, not the valuations: far less where a tick retries (Nav2's through-poses
tree), but more where a state has few valuations and the slice many inputs (twenty
times more on the generated 500-node tree, 1.5 to 2 times on the SHAPES trees; see
benchmarks/README.md)."""

_REGIONAL_FROM = 2000
"""State variables of a core from which its successors come from the regional function
(`btverify.ir.regional`): its code takes about twice as long to generate as the
enumeration's, and each successor costs what the tick touches rather than the whole
tick. On the generated Sequence/Fallback trees (benchmarks/large_trees.py): at 1,221
variables 2.9 s of generation and 0.2 s of search against 1.3 s and 1.2 s; at 4,905
variables 13.9 s and 1.3 s against 6.0 s and 21.6 s."""

_REGIONAL_FREE_CHOICES = 8
"""Most valuations of the always-active inputs (sensor samples) of a core taking the
regional function: it evaluates each path of the inputs from the start, where the
enumeration recomputes only what follows the input that changed (on the SHAPES
look-for-user tree at 50 ms, about 20 paths per state, the regional function took 2.7
times as long)."""

_RELEVANCE_FROM = 300
"""States a core enumerates before it computes where its sensor samples matter
(`btverify.ir.relevance.Samples`) and enumerates them only there: the analysis and its
code take about 0.4 s on the SHAPES trees, which a core of a few hundred states does
not win back (on the look-for-user tree at 50 ms, 2,655 states, the valuations go from
54,301 to about 23,000)."""

_CACHED_TRANSITIONS = 2_000_000
"""At most this many core transitions are kept in a session (beyond, successors are
computed again when needed)."""


def _targets(query: Query) -> list[Expr]:
    """What a query reads of its system's state: its labels and monitor updates."""
    if isinstance(query, SafetyQuery):
        labels = [query.bad]
    else:
        labels = [guard for _, guard, _ in query.automaton.edges] + list(query.fairness)
    return labels + list(query.monitor_next.values())


def _shared(session: Session | None, query: Query) -> list[Expr]:
    """The targets of the session's queries over the system of `query`."""
    if session is None:
        return []
    return [t for other in session.queries if other.system is query.system
            for t in _targets(other)]


def _core(session: Session, system: TransitionSystem, cut: Slice) -> _CoreSuccessors:
    """The session's core of `cut` (a slice of `system`), made on first use."""
    cores = session.store.setdefault("explicit cores", {})
    key = (id(system), tuple(v.name for v in cut.system.state_vars),
           tuple(i.name for i in cut.system.inputs))
    entry = cores.get(key)
    if entry is None or entry[0] is not system:
        entry = cores[key] = (system, _CoreSuccessors(cut.system))
    return entry[1]


def _searched_together(session: Session | None, query: SafetyQuery, cut: Slice,
                       core: "_CoreSuccessors", budget: _Budget,
                       limits: Limits) -> "_Reached | None":
    """The answer to a safety query without monitors from one breadth-first search of
    `core` for every such query of the session over the same system (their search
    states are the core's states, so one search with all their labels finds what
    each would, in the same order). The first of them asked runs it, within its
    budget, and again the next one not answered while a search ran out of budget;
    None when it did not decide this query (the budget ran out, or the query is not
    one of the session's) or decided it under another state limit."""
    if session is None:
        return None
    answers = session.store.setdefault("explicit answers searched together", {})
    searched = session.store.setdefault("explicit systems searched together", {})
    entry = answers.get(id(query))
    if entry is None or entry[0] is not query:
        if searched.get(id(query.system)) is query.system:
            return None
        group = [q for q in session.queries if isinstance(q, SafetyQuery)
                 and q.system is query.system and not q.monitor]
        if not any(q is query for q in group):
            return None
        shared = cone_of_influence(query.system, [q.bad for q in group]
                                   + _shared(session, query))
        if _names(shared.system) != _names(cut.system):
            searched[id(query.system)] = query.system
            return None
        labels = list(shared.targets[:len(group)])
        search = _Search(core, _Enumerated(core, (), {}, [], labels), budget)
        found = search.reach_labels(len(group))
        for q, reached in zip(group, found):
            if reached is not None:
                answers[id(q)] = (q, reached, limits.max_states)
        if all(reached is not None for reached in found):
            searched[id(query.system)] = query.system
        entry = answers.get(id(query))
        if entry is None:
            return None
    _, reached, most = entry
    return reached if most == limits.max_states else None


def _names(system: TransitionSystem) -> tuple[tuple[str, ...], tuple[str, ...]]:
    return (tuple(v.name for v in system.state_vars), tuple(i.name for i in system.inputs))


class _Enumerated:
    """Successors of search states by the core's enumeration, each core successor
    passed through the *observer*: a system without inputs over the core variables
    (fixed) and the monitors, whose one successor of `new core state + monitors
    before` is `new core state + monitors after`, with the labels evaluated on it."""

    def __init__(self, core: _CoreSuccessors, monitor: tuple[StateVar, ...], monitor_init,
                 updates: list[Expr], labels: list[Expr]):
        system = core.system
        m = system.manager
        nexts = {v.name: m.var(v.name, v.sort) for v in system.state_vars}
        nexts.update((v.name, update) for v, update in zip(monitor, updates))
        observer = TransitionSystem(m, system.state_vars + tuple(monitor), (),
                                    {**system.init, **monitor_init}, nexts, m.TRUE)
        self.observer = compile_system(observer, labels)
        self.core = core
        self.outputs = state_bytes([v.sort for v in system.state_vars])
        self.seen: dict[bytes, dict[bytes, tuple[bytes, int]]] = {}
        self.cached = 0

    def initial_states(self) -> list[bytes]:
        width, outputs = self.core.width, self.outputs
        return list(dict.fromkeys(s[:width] + s[outputs:]
                                  for s in self.observer.initial_states()))

    def observed(self, state: bytes) -> list[tuple[bytes, int]]:
        """Each core successor observed once per monitor valuation (many states share
        successors; at most `_CACHED_TRANSITIONS` are kept)."""
        width, outputs, observe = self.core.width, self.outputs, self.observer.successors
        monitors = state[width:]
        seen = self.seen.get(monitors)
        if seen is None:
            seen = self.seen[monitors] = {}
        out = []
        for t, _codes in self.core.successors(state[:width]):
            item = seen.get(t)
            if item is None:
                u, bits, _, _ = observe(t + monitors, ())[0]
                item = (u[:width] + u[outputs:], bits)
                if self.cached < _CACHED_TRANSITIONS:
                    seen[t] = item
                    self.cached += 1
            out.append(item)
        return list(dict.fromkeys(out))

    def moves(self, here: bytes, there: bytes):
        """The (move of the slice, label bits) of transitions from `here` to `there`."""
        width, outputs, observe = self.core.width, self.outputs, self.observer.successors
        monitors = here[width:]
        decode_state = self.core.compiled.decode_state
        inputs = self.core.system.inputs
        for t, codes in self.core.successors(here[:width]):
            u, bits, _, _ = observe(t + monitors, ())[0]
            if u[:width] + u[outputs:] == there:
                yield SliceMove({i.name: decode(i.sort, c) for i, c in zip(inputs, codes)},
                                decode_state(t)), bits


@dataclass(frozen=True)
class _Product:
    """The automaton side of a Büchi search: edge guards are labels of the system's
    new state (`guards`, followed by the `fairness` labels), `edges[q]` lists (guard
    index, destination) out of state q (state `pre` = before the first tick),
    `accepting[q]` the bit mask of the accepting sets q belongs to; marks are the
    `sets` accepting bits followed by the `fairness` bits."""

    guards: list[Expr]
    edges: list[list[tuple[int, int]]]
    accepting: list[int]
    pre: int
    sets: int
    fairness: int


def _product(automaton: Automaton, fairness: int) -> _Product:
    index = {q: k for k, q in enumerate(automaton.states)}
    pre = len(automaton.states)
    guards: list[Expr] = []
    guard_index: dict[int, int] = {}
    edges: list[list[tuple[int, int]]] = [[] for _ in range(pre + 1)]
    for src, guard, dst in automaton.edges:
        if guard.uid not in guard_index:
            guard_index[guard.uid] = len(guards)
            guards.append(guard)
        edge = (guard_index[guard.uid], index[dst])
        edges[index[src]].append(edge)
        if src in automaton.initial:
            edges[pre].append(edge)
    accepting = [0] * (pre + 1)
    for bit, members in enumerate(automaton.accepting):
        for q in members:
            accepting[index[q]] |= 1 << bit
    sets = max(len(automaton.accepting), 1)
    if not automaton.accepting:
        accepting = [1] * pre + [0]
    return _Product(guards, edges, accepting, pre, sets, fairness)


# --------------------------------------------------------------------------- search

@dataclass(frozen=True)
class _Reached:
    """A breadth-first search's answer for one label: a shortest path to a transition
    carrying it (None: no reachable transition does) and the search's figures then."""

    path: list[bytes] | None
    states: int
    transitions: int
    depth: int
    sample: bytes | None


class _Search:
    """One query's exploration: search states are drivers + monitors (+ for Büchi the
    fairness bits and the automaton state), successors those of `successors`."""

    def __init__(self, core: _Core, successors, budget: _Budget):
        self.core = core
        self.successors = successors
        self.width = core.width
        self.budget = budget
        self.all_labels = 1
        self.states = 0
        self.transitions = 0
        self.depth = 0
        self.sample: bytes | None = None

    def bytes_per_state(self) -> float:
        return float(sys.getsizeof(self.sample)) if self.sample is not None else 0.0

    def _observed(self, state: bytes) -> list[tuple[bytes, int]]:
        """The distinct successors of a search state (drivers + monitors), each with
        its label bits."""
        return self.successors.observed(state)

    def _moves(self, here: bytes, there: bytes):
        return self.successors.moves(here, there)

    def safety_steps(self, path: list[bytes]) -> list[SliceMove]:
        """A move of the slice for each step of a path found by `reach_bad`, the last
        one labelled."""
        last = len(path) - 2
        return [next(move for move, bits in self._moves(here, there) if bits or k < last)
                for k, (here, there) in enumerate(zip(path, path[1:]))]

    def lasso_steps(self, path: list[bytes], product: _Product) -> list[SliceMove]:
        """A move of the slice for each step of a lasso found by `fair_lasso`: to the
        next product state's search state and fairness bits, along an automaton edge
        whose guard it sets."""
        guard_count = len(product.guards)
        fair_width = (product.fairness + 7) // 8
        steps = []
        for here, there in zip(path, path[1:]):
            guards = [g for g, dst in product.edges[here[-1]] if dst == there[-1]]
            fair = there[len(there) - 1 - fair_width:-1]
            steps.append(next(
                move for move, bits in self._moves(here[:-1 - fair_width],
                                                   there[:-1 - fair_width])
                if (bits >> guard_count).to_bytes(fair_width, "little") == fair
                and any(bits >> g & 1 for g in guards)))
        return steps

    def _initial(self) -> list[bytes]:
        return self.successors.initial_states()

    def reach_bad(self) -> list[bytes] | None:
        """Breadth-first: a shortest path (initial state first) whose last transition
        is labelled."""
        reached = self.reach_labels(1)[0]
        if reached is None:
            return None
        self.adopt(reached)
        return reached.path

    def adopt(self, reached: "_Reached") -> None:
        """Take the figures of a search that decided this query."""
        self.states, self.transitions, self.depth = \
            reached.states, reached.transitions, reached.depth
        self.sample = reached.sample

    def reach_labels(self, count: int) -> list["_Reached | None"]:
        """Breadth-first, for each of `count` label bits: a shortest path whose last
        transition carries it, with the figures of the search when it was found (those
        of a search for that label alone, which stops there: the states are explored
        in the same order), or no path and the figures of the whole reachable graph;
        None for the labels still open when the budget runs out (the figures so far
        are then this search's)."""
        parent: dict[bytes, bytes | None] = {}
        frontier = []
        for s in self._initial():
            parent[s] = None
            frontier.append(s)
        self.sample = sample = frontier[0] if frontier else None
        reached: list[_Reached | None] = [None] * count
        open_bits = (1 << count) - 1
        budget = self.budget
        transitions = 0
        while frontier and open_bits:
            self.depth += 1
            following = []
            for s in frontier:
                for t, bits in self._observed(s):
                    transitions += 1
                    hit = bits & open_bits
                    if hit:  # t forgets the outputs the labels may read
                        new = t not in parent
                        parent.setdefault(t, s)
                        path = _path(parent, s) + [t]
                        for k in range(count):
                            if hit >> k & 1:
                                reached[k] = _Reached(path, len(parent), transitions,
                                                      self.depth, sample)
                        open_bits &= ~hit
                        if new:
                            following.append(t)
                        if not open_bits:
                            break
                    elif t not in parent:
                        parent[t] = s
                        following.append(t)
                if not open_bits:
                    break
                if not budget.check(len(parent), self.depth):
                    self.states, self.transitions = len(parent), transitions
                    return reached
            frontier = following
        self.states, self.transitions = len(parent), transitions
        if open_bits:
            self.depth -= 1
            for k in range(count):
                if open_bits >> k & 1:
                    reached[k] = _Reached(None, len(parent), transitions, self.depth, sample)
        return reached

    def fair_lasso(self, product: _Product) -> tuple[list[bytes] | None, int | None]:
        """The reachable product graph, its SCCs, and a lasso through a fair one. A
        product state is an observed state, the fairness expressions true in it (the
        core state forgets the outputs they may read) and one byte of automaton state.
        The successors of an observed state are computed once, whatever it is paired
        with."""
        out_edges, accepting = product.edges, product.accepting
        sets, guard_count = product.sets, len(product.guards)
        self.all_labels = (1 << (sets + product.fairness)) - 1
        fair_width = (product.fairness + 7) // 8
        ids: dict[bytes, int] = {}
        states: list[bytes] = []
        labels: list[int] = []
        edges: list[list[int]] = []
        parent: list[int] = []
        queue = deque()
        for s in (s + bytes(fair_width) + bytes([product.pre]) for s in self._initial()):
            if s not in ids:
                ids[s] = len(states)
                states.append(s)
                labels.append(0)
                edges.append([])
                parent.append(-1)
                queue.append((s, 0))
        self.sample = states[0] if states else None
        budget = self.budget
        observed: dict[bytes, list[tuple[bytes, int, int]]] = {}
        steps: dict[tuple[int, int], tuple[tuple[bytes, int], ...]] = {}
        suffix = [bytes([q]) for q in range(product.pre + 1)]
        transitions = 0
        while queue:
            s, depth = queue.popleft()
            self.depth = max(self.depth, depth)
            here = ids[s]
            out = edges[here]
            q = s[-1]
            system_state = s[:-1 - fair_width]
            following = observed.get(system_state)
            if following is None:
                following = observed[system_state] = [
                    (t + (bits >> guard_count).to_bytes(fair_width, "little"), bits,
                     (bits >> guard_count) << sets)
                    for t, bits in self._observed(system_state)]
            for t, bits, fair in following:
                step = steps.get((q, bits))
                if step is None:
                    step = steps[q, bits] = tuple((suffix[dst], dst) for guard, dst
                                                  in out_edges[q] if bits >> guard & 1)
                transitions += len(step)
                for tail, dst in step:
                    u = t + tail
                    k = ids.get(u)
                    if k is None:
                        k = len(states)
                        ids[u] = k
                        states.append(u)
                        labels.append(accepting[dst] | fair)
                        edges.append([])
                        parent.append(here)
                        queue.append((u, depth + 1))
                    out.append(k)
            if not budget.check(len(states), self.depth):
                self.transitions = transitions
                self.states = len(states)
                return None, None
        self.transitions = transitions
        self.states = len(states)
        for component in _tarjan(edges):
            members = set(component)
            if len(component) == 1 and component[0] not in edges[component[0]]:
                continue
            covered = 0
            for k in component:
                covered |= labels[k]
            if covered & self.all_labels != self.all_labels:
                continue
            return self._lasso(states, labels, edges, parent, members)
        return None, None

    def _lasso(self, states, labels, edges, parent, members) -> tuple[list[bytes], int]:
        entry = min(members)  # ids are in breadth-first order: the shallowest member
        prefix = []
        k = entry
        while k != -1:
            prefix.append(k)
            k = parent[k]
        prefix.reverse()
        cycle: list[int] = []
        at = entry
        for bit in range(self.all_labels.bit_length()):
            target = {k for k in members if labels[k] >> bit & 1}
            if at in target:
                continue
            piece = _bfs(edges, at, target, members)
            cycle += piece
            at = piece[-1]
        cycle += _bfs(edges, at, {entry}, members)
        ordered = prefix + cycle
        return [states[k] for k in ordered], len(prefix) - 1


def _bfs(edges, start: int, targets: set[int], within: set[int]) -> list[int]:
    """Shortest non-empty path start -> a target inside `within` (excluding start)."""
    back = {start: -1}
    queue = deque([start])
    while queue:
        k = queue.popleft()
        for t in edges[k]:
            if t not in within:
                continue
            if t in targets:
                path = [t]
                while k != start:
                    path.append(k)
                    k = back[k]
                path.reverse()
                return path
            if t not in back:
                back[t] = k
                queue.append(t)
    raise InternalError("no path inside a strongly connected component")


def _path(parent: dict[bytes, bytes | None], end: bytes) -> list[bytes]:
    path = [end]
    while parent[path[-1]] is not None:
        path.append(parent[path[-1]])
    path.reverse()
    return path


def _tarjan(edges: list[list[int]]):
    """Strongly connected components of a graph of int nodes, iteratively."""
    n = len(edges)
    index = [-1] * n
    low = [0] * n
    on_stack = [False] * n
    stack: list[int] = []
    counter = 0
    for root in range(n):
        if index[root] != -1:
            continue
        work = [(root, 0)]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack[root] = True
        while work:
            v, i = work[-1]
            if i < len(edges[v]):
                work[-1] = (v, i + 1)
                w = edges[v][i]
                if index[w] == -1:
                    index[w] = low[w] = counter
                    counter += 1
                    stack.append(w)
                    on_stack[w] = True
                    work.append((w, 0))
                elif on_stack[w]:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                u = work[-1][0]
                low[u] = min(low[u], low[v])
            if low[v] == index[v]:
                component = []
                while True:
                    w = stack.pop()
                    on_stack[w] = False
                    component.append(w)
                    if w == v:
                        break
                yield component
