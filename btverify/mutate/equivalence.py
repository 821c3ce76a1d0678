"""Equivalent mutants: no observable difference from the original tree.

A mutant that no property catches may still behave differently (the suite is weak) or
not at all (the mutant is *equivalent*: no property could catch it). `equivalent(a, b)`
decides the second by a bisimulation check of the two compiled trees:

* *observations*, per state: every world variable, every root blackboard entry, and for
  every node (leaves, controls, decorators, SubTrees; by its name, by its path when
  names repeat) its status, what it returned in the last tick and whether it was halted
  (`btverify.compiler` observation variables): what the node atoms of a property
  (`running`, `status`, `returned`, `ticked`, `started`, `halted`) read. Inputs (sensor
  samples, leaf outcomes) are hidden: their effect is seen through what the leaves
  return and do;
* each tree is reduced to the cone of influence of its observations and its reachable
  state graph explored (the generated successor function, `btverify.ir.codegen`);
* the two graphs are strongly bisimilar when a partition refinement of their disjoint
  union, started from "same observations", puts each initial state of one in a block
  with an initial state of the other.

Bisimilar systems have the same runs of observations, so every property over them (LTL
with past, under any fairness over observations) has the same verdict on both: the
mutant is equivalent. Not bisimilar does not prove a difference a property can see, so
such a mutant is reported as *surviving* (the safe side). Different observation names
(a leaf dropped or renamed), or a graph larger than `max_states`, also give "not shown
equivalent".
"""

from __future__ import annotations

from collections import Counter, deque
from dataclasses import dataclass

from btverify.compiler.variables import Entry
from btverify.ir.codegen import compile_system, decode
from btverify.ir.coi import cone_of_influence
from btverify.ir.expr import Op

MAX_STATES = 200_000


@dataclass(frozen=True)
class Graph:
    """A reachable state graph: `labels[s]` the observations of state s (in the order
    of `keys`), `successors[s]` its successor states, `initial` the initial states."""

    keys: tuple
    labels: tuple[tuple, ...]
    successors: tuple[tuple[int, ...], ...]
    initial: tuple[int, ...]


def observations(compilation) -> dict[tuple, object]:
    """key -> expression of every observation (over the system of a compilation
    observing what they read, `Compilation.needed_by`)."""
    nodes = [i for i in compilation.tree.nodes if i.uid in compilation.context.events]
    names = Counter(i.name for i in nodes)
    found = {}
    for inst in nodes:
        name = inst.name if names[inst.name] == 1 else inst.path
        found[("status", name)] = compilation.status(inst)
        found[("returned", name)] = compilation.returned(inst)
        found[("halted", name)] = compilation.event("halted", inst)
    for name in compilation.env.world:
        found[("world", name)] = compilation.world(name)
    for var in compilation.system.state_vars:
        entry = compilation.variables[var.name]
        if isinstance(entry, Entry) and entry.scope == 0:
            found[("blackboard", entry.key)] = compilation.manager.var(var.name, var.sort)
    return found


def graph(compilation, max_states: int = MAX_STATES) -> Graph | None:
    """The observed reachable graph of a compiled tree, None beyond `max_states`."""
    observed = observations(compilation)
    keys = tuple(sorted(observed, key=repr))
    system = compilation.observing(compilation.needed_by(observed.values())).system
    cut = cone_of_influence(system, [observed[k] for k in keys]).system
    compiled = compile_system(cut)
    position = {v.name: k for k, v in enumerate(cut.state_vars)}
    readers = []
    for key in keys:
        expr = observed[key]
        name = expr.value if expr.op is Op.VAR else None
        if name in position:
            sort = cut.state_vars[position[name]].sort
            readers.append((position[name], sort))
        else:
            readers.append((None, _constant(system, expr)))
    index: dict[bytes, int] = {}
    order: list[bytes] = []
    successors: list[tuple[int, ...]] = []
    queue = deque()
    for state in compiled.initial_states():
        if state not in index:
            index[state] = len(order)
            order.append(state)
            queue.append(state)
    while queue:
        state = queue.popleft()
        nexts = []
        for target, *_ in compiled.successors(state, compiled.limits):
            if target not in index:
                if len(order) >= max_states:
                    return None
                index[target] = len(order)
                order.append(target)
                queue.append(target)
            nexts.append(index[target])
        successors.append(tuple(sorted(set(nexts))))
    labels = tuple(tuple(decode(sort, s[k]) if k is not None else sort
                         for k, sort in readers) for s in order)
    return Graph(keys, labels, tuple(successors),
                 tuple(index[s] for s in dict.fromkeys(compiled.initial_states())))


def _constant(system, expr):
    """The value of an observation the cone of influence found constant."""
    if expr.op is Op.CONST:
        return expr.value
    init = system.init.get(expr.value)
    return init.value if init is not None else None


def bisimilar(a: Graph, b: Graph) -> bool:
    """Whether every initial state of each graph is bisimilar to one of the other."""
    if a.keys != b.keys:
        return False
    offset = len(a.labels)
    successors = list(a.successors) + [tuple(t + offset for t in s) for s in b.successors]
    labels = list(a.labels) + list(b.labels)
    block = _numbered(labels)
    count = len(set(block))
    while True:
        block = _numbered([(block[s], frozenset(block[t] for t in successors[s]))
                           for s in range(len(labels))])
        refined = len(set(block))
        if refined == count:
            break
        count = refined
    return ({block[s] for s in a.initial} == {block[s + offset] for s in b.initial})


def _numbered(signatures: list) -> list[int]:
    numbers: dict = {}
    return [numbers.setdefault(sig, len(numbers)) for sig in signatures]
