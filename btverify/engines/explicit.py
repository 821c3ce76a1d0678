"""The explicit-state engine: exhaustive exploration of the reachable states.

Both kinds of query become one transition system with boolean *labels* on its states:

* safety: the system plus the monitor variables (whose next-state functions read the
  system's new state, so the system's next-state functions are substituted in), one
  label `bad`; breadth-first search gives a shortest path to a bad state;
* Büchi: the synchronous product of the system with the automaton: the system's labels
  are the edge guards and the fairness expressions (evaluated on the new system
  state), a product state is a system state plus one byte of automaton state (starting
  in a pre-initial state), and its successors pair each system successor with every
  edge out of the automaton state whose guard label is set. A product state's *marks*
  are the accepting sets of its automaton state and the fairness expressions true in
  its system state. The reachable graph is stored (state ids, successor lists), its
  strongly connected components computed (iterative Tarjan), and a component that is
  non-trivial and carries every mark yields a lasso: a shortest path to it, then a
  cycle through each mark.

Before exploring, the cone of influence of the labels is computed (`btverify.ir.coi`)
and the slice compiled to Python (`btverify.ir.codegen`). Counterexamples are rebuilt
on the full system, so traces show every variable and every input that mattered.
States are `bytes`, one byte per kept variable. Reaching `Limits` gives UNKNOWN.
"""

from __future__ import annotations

import sys
import time
from collections import deque
from dataclasses import dataclass

from btverify.engines import (
    Automaton, BuchiQuery, EngineResult, Limits, Progress, Query, SafetyQuery, Step, Verdict,
)
from btverify.errors import InternalError
from btverify.ir.codegen import CompiledSystem, compile_system
from btverify.ir.coi import cone_of_influence
from btverify.ir.expr import Expr, IntSort, substitute
from btverify.ir.system import InputVar, StateVar, TransitionSystem

_PROGRESS_EVERY_S = 1.0


class _Budget:
    def __init__(self, limits: Limits, progress: Progress | None):
        self.limits = limits
        self.progress = progress
        self.start = time.perf_counter()
        self.last_report = self.start
        self.exceeded = ""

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


def check(query: Query, limits: Limits = Limits(), progress: Progress | None = None) -> EngineResult:
    product = None
    if isinstance(query, SafetyQuery):
        full, labels, hidden = _safety_system(query)
    elif isinstance(query, BuchiQuery):
        product = _product(query.automaton, len(query.fairness))
        full, labels, hidden = query.system, product.guards + list(query.fairness), set()
    else:
        raise TypeError(f"not a query: {query!r}")
    budget = _Budget(limits, progress)
    cut = cone_of_influence(full, labels)
    compiled = compile_system(cut.system, cut.targets)
    search = _Search(compiled, budget)
    if product is None:
        path = search.reach_bad()
        loop_start = None
    else:
        path, loop_start = search.fair_lasso(product)
        if path is not None:
            path = [state[:-1] for state in path]
    result = EngineResult(Verdict.HOLDS, states_explored=search.states,
                          transitions=search.transitions, max_depth=search.depth,
                          sliced=cut.describe(), engine="explicit",
                          bytes_per_state=search.bytes_per_state())
    if path is not None:
        result.verdict = Verdict.VIOLATED
        result.trace_init, result.trace, result.loop_start = \
            _rebuild(full, compiled, path, hidden, loop_start)
    elif budget.exceeded:
        result.verdict = Verdict.UNKNOWN
        result.reason = (f"{budget.exceeded} after {search.states} states, depth "
                         f"{search.depth}; no violation among them")
    result.seconds = budget.seconds
    return result


# --------------------------------------------------------------------------- systems

def _safety_system(query: SafetyQuery) -> tuple[TransitionSystem, list[Expr], set[str]]:
    system = query.system
    if not query.monitor:
        return system, [query.bad], set()
    new_state = dict(system.next)
    nexts = dict(system.next)
    for v in query.monitor:
        nexts[v.name] = substitute(query.monitor_next[v.name], new_state)
    init = dict(system.init)
    init.update(query.monitor_init)
    combined = TransitionSystem(system.manager, system.state_vars + tuple(query.monitor),
                                system.inputs, init, nexts, system.input_constraint)
    return combined, [query.bad], {v.name for v in query.monitor}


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

class _Search:
    def __init__(self, compiled: CompiledSystem, budget: _Budget):
        self.compiled = compiled
        self.budget = budget
        self.all_labels = 1
        self.states = 0
        self.transitions = 0
        self.depth = 0
        self.sample: bytes | None = None

    def bytes_per_state(self) -> float:
        return float(sys.getsizeof(self.sample)) if self.sample is not None else 0.0

    def reach_bad(self) -> list[bytes] | None:
        """Breadth-first: a shortest path (initial state first) to a labelled state."""
        successors, limits = self.compiled.successors, self.compiled.limits
        parent: dict[bytes, bytes | None] = {}
        frontier = []
        for s in self.compiled.initial_states():
            parent[s] = None
            frontier.append(s)
        self.sample = frontier[0] if frontier else None
        budget = self.budget
        while frontier:
            self.depth += 1
            following = []
            for s in frontier:
                for t, bad in successors(s, limits):
                    self.transitions += 1
                    if t in parent:
                        if bad and parent[t] is None:  # an initial state, now a position
                            self.states = len(parent)
                            return _path(parent, s) + [t]
                        continue
                    parent[t] = s
                    if bad:
                        self.states = len(parent)
                        return _path(parent, t)
                    following.append(t)
                if not budget.check(len(parent), self.depth):
                    self.states = len(parent)
                    return None
            frontier = following
        self.states = len(parent)
        self.depth -= 1
        return None

    def fair_lasso(self, product: _Product) -> tuple[list[bytes] | None, int | None]:
        """The reachable product graph (system state bytes + one byte of automaton
        state), its SCCs, and a lasso through a fair one. The successors of a system
        state are computed once, whatever the automaton states it is paired with."""
        successors, limits = self.compiled.successors, self.compiled.limits
        out_edges, accepting = product.edges, product.accepting
        sets, guard_count = product.sets, len(product.guards)
        self.all_labels = (1 << (sets + product.fairness)) - 1
        ids: dict[bytes, int] = {}
        states: list[bytes] = []
        labels: list[int] = []
        edges: list[list[int]] = []
        parent: list[int] = []
        queue = deque()
        for s in (s + bytes([product.pre]) for s in self.compiled.initial_states()):
            if s not in ids:
                ids[s] = len(states)
                states.append(s)
                labels.append(0)
                edges.append([])
                parent.append(-1)
                queue.append((s, 0))
        self.sample = states[0] if states else None
        budget = self.budget
        system_successors: dict[bytes, list[tuple[bytes, int]]] = {}
        while queue:
            s, depth = queue.popleft()
            self.depth = max(self.depth, depth)
            here = ids[s]
            out = edges[here]
            moves = out_edges[s[-1]]
            system_state = s[:-1]
            following = system_successors.get(system_state)
            if following is None:
                following = successors(system_state, limits)
                system_successors[system_state] = following
            for t, bits in following:
                fair = bits >> guard_count << sets
                for guard, dst in moves:
                    if not bits >> guard & 1:
                        continue
                    self.transitions += 1
                    u = t + bytes([dst])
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
                self.states = len(states)
                return None, None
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


# --------------------------------------------------------------------------- traces

def _rebuild(full: TransitionSystem, sliced: CompiledSystem, path: list[bytes],
             hidden: set[str], loop_start: int | None = None):
    """The path of sliced states as a trace of the full system: at each step, a full
    successor agreeing with the next sliced state (inputs outside the slice first held at
    their first value, then enumerated if that does not fit).

    For a lasso (`loop_start` indexes the trace, see `EngineResult`), the variables
    outside the slice need not be back at their values when the sliced loop closes: the
    loop is followed again until a full state recurs at the same place in it, and the
    trace and its loop start are those of the full lasso. Returns (initial state,
    steps, loop start)."""
    compiled = compile_system(full, with_inputs=True)
    positions = [k for k, v in enumerate(full.state_vars)
                 if sliced.system.is_state_var(v.name)]
    kept_inputs = {i.name for i in sliced.system.inputs}
    frozen = [limit if i.name in kept_inputs else 0
              for i, limit in zip(full.inputs, compiled.limits)]

    def project(state: bytes) -> bytes:
        return bytes(state[k] for k in positions)

    def follow(state: bytes, wanted: bytes):
        for limits in (frozen, compiled.limits):
            for t, _bits, codes, active in compiled.successors(state, limits):
                if project(t) == wanted:
                    return t, codes, active
        raise InternalError("counterexample: the full system cannot follow the slice")

    start = next((s for s in compiled.initial_states() if project(s) == path[0]), None)
    if start is None:
        raise InternalError("counterexample: no initial state of the full system fits")
    wanted = path[1:]
    loop = wanted[loop_start:] if loop_start is not None else []
    seen: dict[tuple[int, bytes], int] = {}
    state = start
    taken = []
    while True:
        index = len(taken)
        if loop_start is not None and index >= loop_start:
            place = (index - loop_start) % len(loop)
            if (place, state) in seen:  # from here on, the steps from there repeat
                loop_start = seen[place, state]
                break
            seen[place, state] = index
            target = loop[place]
        elif index < len(wanted):
            target = wanted[index]
        else:
            break
        state, codes, active = follow(state, target)
        taken.append((state, codes, active))
    steps = []
    for state, codes, active in taken:
        inputs = {k: v for k, v in compiled.decode_inputs(codes, active).items()
                  if k not in hidden}
        values = {k: v for k, v in compiled.decode_state(state).items() if k not in hidden}
        steps.append(Step(inputs, values))
    initial = {k: v for k, v in compiled.decode_state(start).items() if k not in hidden}
    return initial, steps, loop_start
